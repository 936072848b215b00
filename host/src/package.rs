//! Packaging a BEM coefficient file into an FMI 2.0 co-simulation `.fmu`
//! (`hydrofmu fmu BEM -o OUT`).
//!
//! One FMU per coefficient file; the number of bodies N is taken from the file. The archive holds
//!
//! ```text
//! modelDescription.xml                 from model_description (the same table the binary uses)
//! binaries/linux64/hydrofmu.so         the `hydrofmu` cdylib (Cargo names it libhydrofmu.so)
//! resources/<bem file name>            the coefficient file, byte for byte
//! ```
//!
//! The GUID is the content hash of the variable table and the file bytes
//! ([`model_description::content_guid`]); the binary recomputes it at `fmi2Instantiate`, so an
//! archive whose parts do not belong together is refused there with a message.
//!
//! The binary is looked up next to the running executable: `$HYDROFMU_CDYLIB` when set, else
//! `<exe dir>/libhydrofmu.so`, else `<exe dir>/../libhydrofmu.so` (for test and example
//! executables in `target/<profile>/{deps,examples}/`). It must come from the same build as the
//! packager (`cargo build -p hydrofmu -p hydrofmu-host`). It links HDF5 statically, so the FMU
//! runs where no libhdf5 is installed (glibc ≥ 2.34 on the target machine).

use hydrofmu::bem::BemData;
use model_description::{BodyInfo, ModelDescription, ModelInfo, MODEL_IDENTIFIER};
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name Cargo gives the cdylib on Linux.
pub const CDYLIB_NAME: &str = "libhydrofmu.so";

/// Environment variable that overrides where the cdylib is taken from.
pub const CDYLIB_ENV: &str = "HYDROFMU_CDYLIB";

/// Where the packaged binary goes inside the archive.
pub fn binary_path_in_fmu() -> String {
    format!("binaries/linux64/{MODEL_IDENTIFIER}.so")
}

/// Finds `libhydrofmu.so` (see the module docs for the search order).
pub fn find_cdylib() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(CDYLIB_ENV) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("{CDYLIB_ENV} = {} is not a file", p.display()))
        };
    }
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the running executable to find {CDYLIB_NAME}: {e}"))?;
    let dir = exe
        .parent()
        .ok_or_else(|| format!("the executable {} has no parent folder", exe.display()))?;
    let mut tried = Vec::new();
    for d in [Some(dir), dir.parent()].into_iter().flatten() {
        let p = d.join(CDYLIB_NAME);
        if p.is_file() {
            return Ok(p);
        }
        tried.push(p.display().to_string());
    }
    Err(format!(
        "the FMU binary {CDYLIB_NAME} was not found (looked at {}); build it with `cargo build \
         -p hydrofmu` (same profile as this executable) or set {CDYLIB_ENV}",
        tried.join(", ")
    ))
}

/// The model description (table, GUID, XML) for a coefficient file, without writing anything.
pub fn describe(bem_file: &Path) -> Result<(ModelDescription, Vec<u8>), String> {
    let name = bem_file
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| {
            format!(
                "{}: the coefficient file name must be valid UTF-8",
                bem_file.display()
            )
        })?
        .to_string();
    let bytes = std::fs::read(bem_file)
        .map_err(|e| format!("cannot read the BEM file {}: {e}", bem_file.display()))?;
    let bem = BemData::read(bem_file).map_err(|e| {
        format!(
            "the BEM file {} cannot be packaged: {e}",
            bem_file.display()
        )
    })?;
    let info = ModelInfo {
        bem_file: name,
        bodies: bem
            .bodies
            .iter()
            .map(|b| BodyInfo {
                name: b.name.clone(),
                cg: b.cg,
            })
            .collect(),
    };
    let md =
        ModelDescription::new(info, &bytes).map_err(|e| format!("{}: {e}", bem_file.display()))?;
    Ok((md, bytes))
}

/// Writes the FMU for `bem_file` to `out` (parent folders are created; the archive is written
/// to `out` + `.part-<pid>`, fsynced and renamed, so a failed run leaves no half-written
/// `.fmu`, and two packagers of the same `out` never write one file).
pub fn package_fmu(bem_file: &Path, out: &Path) -> Result<(), String> {
    package_fmu_with(bem_file, out, &[])
}

/// [`package_fmu`] with further files in `resources/` (name, bytes): e.g. an elevation record
/// that `wave.elevation_file` names. A name must be plain (no directory) and not the BEM file's.
pub fn package_fmu_with(
    bem_file: &Path,
    out: &Path,
    extra: &[(String, Vec<u8>)],
) -> Result<(), String> {
    // the output must not be the input (the zip would replace the coefficients) nor a folder
    if out.is_dir() {
        return Err(format!(
            "-o {}: is a folder; give the .fmu file to write (e.g. {}/{}.fmu)",
            out.display(),
            out.display(),
            bem_file
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("model")
        ));
    }
    if same_file(bem_file, out) {
        return Err(format!(
            "-o {}: is the coefficient file itself; the FMU would overwrite it (name another \
             file, e.g. with the .fmu extension)",
            out.display()
        ));
    }
    let (md, bem_bytes) = describe(bem_file)?;
    for (name, _) in extra {
        if name.is_empty() || name.contains(['/', '\\']) || *name == md.info.bem_file {
            return Err(format!(
                "resources/{name}: must be a plain file name other than the coefficient file's"
            ));
        }
    }
    let lib = find_cdylib()?;
    let so = std::fs::read(&lib)
        .map_err(|e| format!("cannot read the FMU binary {}: {e}", lib.display()))?;
    if !so.starts_with(b"\x7fELF") {
        return Err(format!("{} is not an ELF shared library", lib.display()));
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create the output folder {}: {e}", parent.display()))?;
    }
    let mut part = out.as_os_str().to_owned();
    part.push(format!(".part-{}", std::process::id()));
    let part = PathBuf::from(part);
    let r = write_zip(
        &part,
        &md.to_xml(),
        &so,
        &md.info.bem_file,
        &bem_bytes,
        extra,
    );
    if let Err(e) = r {
        let _ = std::fs::remove_file(&part);
        return Err(format!("writing {}: {e}", out.display()));
    }
    if let Err(e) = std::fs::File::open(&part)
        .and_then(|f| f.sync_all())
        .and_then(|_| std::fs::rename(&part, out))
    {
        let _ = std::fs::remove_file(&part);
        return Err(format!(
            "cannot move {} to {}: {e}",
            part.display(),
            out.display()
        ));
    }
    Ok(())
}

/// Whether `a` and `b` name the same existing file (same device and inode: also through a
/// symbolic or hard link, or a path spelled differently).
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

fn write_zip(
    path: &Path,
    xml: &str,
    so: &[u8],
    bem_name: &str,
    bem: &[u8],
    extra: &[(String, Vec<u8>)],
) -> Result<(), String> {
    use zip::write::SimpleFileOptions;
    let f = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut z = zip::ZipWriter::new(std::io::BufWriter::new(f));
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let entries: [(&str, &[u8], u32); 3] = [
        ("modelDescription.xml", xml.as_bytes(), 0o644),
        (&binary_path_in_fmu(), so, 0o755),
        (&format!("resources/{bem_name}"), bem, 0o644),
    ];
    let extra = extra
        .iter()
        .map(|(n, d)| (format!("resources/{n}"), d.as_slice(), 0o644));
    for (name, data, mode) in entries
        .iter()
        .map(|(n, d, m)| (n.to_string(), *d, *m))
        .chain(extra)
    {
        z.start_file(name.as_str(), opts.unix_permissions(mode))
            .map_err(|e| format!("{name}: {e}"))?;
        z.write_all(data).map_err(|e| format!("{name}: {e}"))?;
    }
    let mut w = z.finish().map_err(|e| e.to_string())?;
    w.flush().map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Error messages name the missing file and the fix.
    #[test]
    fn test_package_errors_name_the_file() {
        let e = package_fmu(Path::new("/nonexistent/x.h5"), Path::new("/tmp/x.fmu")).unwrap_err();
        assert!(e.contains("/nonexistent/x.h5"), "{e}");
        assert_eq!(binary_path_in_fmu(), "binaries/linux64/hydrofmu.so");
    }

    /// `-o` the coefficient file itself, or a folder: refused before anything is written, the
    /// input untouched and no `.part` left behind (issue 17: it used to replace the coefficients
    /// with the zip, and leave `DIR.part`).
    #[test]
    fn test_package_refuses_its_input_and_a_folder() {
        let dir = std::env::temp_dir().join(format!("hydrofmu-package-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bem = dir.join("sphere.h5");
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5"),
            &bem,
        )
        .unwrap();
        let before = std::fs::read(&bem).unwrap();
        let e = package_fmu(&bem, &bem).unwrap_err();
        assert!(e.contains("is the coefficient file itself"), "{e}");
        let e = package_fmu(&bem, &dir.join(".").join("sphere.h5")).unwrap_err();
        assert!(e.contains("is the coefficient file itself"), "{e}");
        // a hard link and a symbolic link to it are the same file
        let hard = dir.join("hard.fmu");
        let soft = dir.join("soft.fmu");
        let _ = std::fs::remove_file(&hard);
        let _ = std::fs::remove_file(&soft);
        std::fs::hard_link(&bem, &hard).unwrap();
        std::os::unix::fs::symlink(&bem, &soft).unwrap();
        for link in [&hard, &soft] {
            let e = package_fmu(&bem, link).unwrap_err();
            assert!(e.contains("is the coefficient file itself"), "{e}");
        }
        std::fs::remove_file(&hard).unwrap();
        std::fs::remove_file(&soft).unwrap();
        assert_eq!(
            std::fs::read(&bem).unwrap(),
            before,
            "the coefficients are untouched"
        );
        let e = package_fmu(&bem, &dir).unwrap_err();
        assert!(e.contains("is a folder") && e.contains("sphere.fmu"), "{e}");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n.to_string_lossy().contains(".part"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
        assert!(!dir.with_extension("part").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
