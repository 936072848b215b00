//! `hydrofmu bem fit` reports the state-space fit of every kernel of the project's own sphere
//! (resources/bem/sphere.h5): the heave kernel K[3,3] reaches R² ≥ 0.9999.

use std::process::Command;

#[test]
fn test_cli_bem_fit_reports_orders_and_r2() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5");
    let out = Command::new(env!("CARGO_BIN_EXE_hydrofmu"))
        .args(["bem", "fit"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("K[3,3]"))
        .unwrap_or_else(|| panic!("no K[3,3] line in:\n{text}"));
    let r2: f64 = line.split_whitespace().last().unwrap().parse().unwrap();
    assert!(r2 >= 0.9999, "{line}");
    // a missing file is an error naming it, exit code 1
    let bad = Command::new(env!("CARGO_BIN_EXE_hydrofmu"))
        .args(["bem", "fit", "no_such.h5"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no_such.h5"));
}
