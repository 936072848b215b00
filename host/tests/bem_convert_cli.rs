//! `hydrofmu bem convert` end to end: WAMIT sphere `.out` (bem/wamit/sphere of the shared reference
//! folder) → BEMIO `.h5` with computed IRFs, read back with `hydrofmu::bem::bemio::read`.

use hydrofmu::bem::{bemio, BemData};
use std::path::PathBuf;
use std::process::Command;

fn reference(rel: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("HYDRO_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/reference")
        });
    let dir = if dir.is_relative() {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(dir)
    } else {
        dir
    };
    let p = dir.join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "reference data not found at {} (set HYDRO_REFERENCE_DIR); skipped",
            p.display()
        );
        None
    }
}

/// The written file holds the WAMIT data (A∞33 to 1e-12: only ÷ρ and ×ρ in between) and both IRFs;
/// a missing input fails with exit code 1 and the file named.
#[test]
fn test_bem_convert_cli_wamit_sphere() {
    let Some(out) = reference("bem/wamit/sphere/sphere.out") else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("hydrofmu-bem-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let h5 = dir.join("sphere.h5");
    let r = Command::new(env!("CARGO_BIN_EXE_hydrofmu"))
        .args(["bem", "convert"])
        .arg(&out)
        .arg("-o")
        .arg(&h5)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(
        stderr.contains("cannot be told"),
        "weight-term warning printed: {stderr}"
    );
    let a = BemData::read(&out).unwrap();
    let b = bemio::read(&h5).unwrap();
    assert_eq!(b.code, "WAMIT");
    assert_eq!(b.water_depth, Some(50.0));
    assert_eq!(b.omega.len(), 420);
    assert!(
        (b.added_mass_inf[[2, 2]] - a.added_mass_inf[[2, 2]]).abs()
            <= 1e-12 * a.added_mass_inf[[2, 2]]
    );
    assert!(b.radiation_irf.is_some() && b.excitation_irf.is_some());

    let r = Command::new(env!("CARGO_BIN_EXE_hydrofmu"))
        .args(["bem", "convert"])
        .arg(dir.join("none.out"))
        .arg("-o")
        .arg(&h5)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("none.out"));
    let _ = std::fs::remove_dir_all(&dir);
}
