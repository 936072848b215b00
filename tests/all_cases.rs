//! Every case file shipped in resources/cases/ loads and builds (schema, values, the BEM file it
//! names, bodies against that file, joints satisfied at t = 0) — what `hydrofmu check` does.
//! Cases that read the reference folder through ${HYDRO_REFERENCE_DIR} are skipped without it,
//! the turbine cases without the set-up's ROSCO.

use hydrofmu_host::case::load;
use hydrofmu_host::run::build;
use hydrofmu_verification::{project_root, reference_dir};

#[test]
fn test_all_cases_build() {
    let dir = project_root().join("resources/cases");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    assert!(
        names.len() >= 30,
        "the sphere, OSWEC, RM3 and F3OF cases: found {}",
        names.len()
    );
    let have_ref = reference_dir("test_all_cases_build").is_some();
    for p in names {
        let text = std::fs::read_to_string(&p).unwrap();
        if text.contains("${HYDRO_REFERENCE_DIR}") && !have_ref {
            continue;
        }
        // the turbine cases' controller comes with the README's set-up (the rosco wheel)
        if text.contains("fmpy_tests/.venv/site/")
            && !project_root()
                .join("fmpy_tests/.venv/site/rosco/lib/libdiscon.so")
                .is_file()
        {
            eprintln!(
                "{}: ROSCO's libdiscon.so is not installed (the README's set-up): skipped",
                p.display()
            );
            continue;
        }
        let c = load(&p).unwrap_or_else(|e| panic!("{e}"));
        build(&c, &std::env::temp_dir()).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
}
