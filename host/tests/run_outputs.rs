//! `hydrofmu run`'s files: CSV, HDF5 and the PNG of the main response (drawn on the integrator's
//! thread while the writer thread completes the other two), and no PNG with `plot = false`.

use hydrofmu_host::case::load;
use hydrofmu_host::run::run_case;

fn case(dir: &std::path::Path, name: &str, extra: &str) -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("resources/cases/sphere_decay.toml"))
        .unwrap()
        .replace("../bem/", &format!("{}/resources/bem/", root.display()))
        .replace("duration = 40.0", "duration = 2.0");
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, format!("{text}\n{extra}")).unwrap();
    p
}

#[test]
fn test_run_writes_csv_h5_and_png() {
    let dir = std::env::temp_dir().join(format!("hydrofmu-run-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    // a previous result of the same name is replaced, the old PNG included
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("with_plot.png"), b"old").unwrap();
    // plots of an earlier run of the name that this one does not draw are removed
    std::fs::write(out.join("with_plot_lines.png"), b"old").unwrap();
    std::fs::write(out.join("with_plot_spectra.png"), b"old").unwrap();
    let s = run_case(&load(&case(&dir, "with_plot", "")).unwrap(), &out, true).unwrap();
    assert!(!out.join("with_plot_lines.png").exists());
    assert!(!out.join("with_plot_spectra.png").exists());
    assert_eq!(s.steps, 200);
    let png = std::fs::read(s.png.as_ref().expect("a plot")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 1000);
    let rows = std::fs::read_to_string(&s.csv).unwrap().lines().count();
    assert_eq!(rows, 202, "header + 201 rows");
    assert!(s.h5.exists());
    assert!(
        std::fs::read_dir(&out).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with('.')),
        "no hidden leftovers"
    );

    let s = run_case(
        &load(&case(&dir, "no_plot", "[output]\nplot = false\n")).unwrap(),
        &out,
        true,
    )
    .unwrap();
    assert!(s.png.is_none());
    assert!(!out.join("no_plot.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// An irregular sea also gets `<case>_spectra.png` (η with its target spectrum, the body's
/// surge, heave and pitch); still water (a decay) does not.
#[test]
fn test_run_writes_the_spectra_of_an_irregular_sea() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::temp_dir().join(format!("hydrofmu-run-spectra-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root.join("resources/cases/sphere_irregular.toml"))
        .unwrap()
        .replace("../bem/", &format!("{}/resources/bem/", root.display()))
        .replace("duration = 600.0", "duration = 200.0")
        .replace("dt = 0.01", "dt = 0.05");
    let p = dir.join("irr.toml");
    std::fs::write(&p, text).unwrap();
    let out = dir.join("out");
    let s = run_case(&load(&p).unwrap(), &out, true).unwrap();
    assert_eq!(
        s.spectra_png.as_deref(),
        Some(out.join("irr_spectra.png").as_path())
    );
    let png = std::fs::read(out.join("irr_spectra.png")).expect("the spectra plot");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 1000);
    let s = run_case(&load(&case(&dir, "decay", "")).unwrap(), &out, true).unwrap();
    assert!(s.spectra_png.is_none() && !out.join("decay_spectra.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
