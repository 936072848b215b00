//! The case-file parser and its validation (`hydrofmu_host::case::parse`, which runs
//! `LoadedCase::validate`) on arbitrary text, as if read from `resources/cases/fuzz.toml` (so
//! the relative file names of the project's cases resolve). Every input must give `Ok` or a
//! `CaseError`, never a panic, abort or hang. Seeds: resources/cases/*.toml.
#![no_main]

use hydrofmu_fuzz::{repo, seed, seeding, verbose};
use libfuzzer_sys::fuzz_target;

fuzz_target!(
    init: {
        // the project's cases name reference time series as ${HYDRO_REFERENCE_DIR}/...
        if std::env::var_os("HYDRO_REFERENCE_DIR").is_none() {
            if let Some(r) = hydrofmu_fuzz::reference() {
                std::env::set_var("HYDRO_REFERENCE_DIR", r);
            }
        }
        if seeding() {
            let dir = repo().join("resources/cases");
            for e in std::fs::read_dir(&dir).unwrap().flatten() {
                let p = e.path();
                if p.extension().is_some_and(|x| x == "toml") {
                    let name = p.file_name().unwrap().to_string_lossy().into_owned();
                    seed(&name, &std::fs::read(&p).unwrap());
                }
            }
        }
    },
    |data: &[u8]| {
        let Ok(text) = std::str::from_utf8(data) else {
            return;
        };
        let path = repo().join("resources/cases/fuzz.toml");
        let r = hydrofmu_host::case::parse(text, &path);
        verbose(|| format!("case_toml: {:?}", r.as_ref().map(|c| c.name.clone()).map_err(|e| e.message.clone())));
    }
);
