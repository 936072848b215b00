//! Case errors found when the case is built against its BEM file: each names the key, the value
//! and the case file (and the BEM file where it applies).

use hydrofmu_host::case::load;
use hydrofmu_host::run::build;
use std::path::PathBuf;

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

fn build_err(name: &str, body: &str) -> Option<(String, PathBuf)> {
    let bem = reference("bem/bemio/sphere_wamit.h5")?;
    let dir = std::env::temp_dir().join(format!("hydrofmu-run-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    let text = format!(
        "[simulation]\nduration = 1.0\ndt = 0.01\n[hydro]\nbem = {:?}\n{body}",
        bem.display().to_string()
    );
    std::fs::write(&path, text).unwrap();
    let case = match load(&path) {
        Ok(c) => c,
        Err(e) => return Some((e.to_string(), path)),
    };
    let e = build(&case, &dir).err().expect("case must be rejected");
    Some((e, path))
}

const SPHERE: &str =
    "[[bodies]]\nname = \"sphere\"\nbem_body = 1\nmass = 261.8e3\ninertia = [1e6, 1e6, 1e6]\n";

#[test]
fn test_run_errors_bem_body_out_of_range() {
    let Some((e, p)) = build_err("range", &SPHERE.replace("bem_body = 1", "bem_body = 3")) else {
        return;
    };
    assert!(
        e.contains(&p.display().to_string())
            && e.contains("bem_body")
            && e.contains('3')
            && e.contains("sphere_wamit.h5"),
        "{e}"
    );
}

/// A `cg` beside the file's reference point (a horizontal move) is refused; a vertical one
/// moves the coefficients (`BemData::move_reference_point`) and is not an error.
#[test]
fn test_run_errors_cg_differs_from_bem() {
    let Some((e, p)) = build_err("cg", &format!("{SPHERE}cg = [0.5, 0.0, -2.0]\n")) else {
        return;
    };
    assert!(
        e.contains(&p.display().to_string())
            && e.contains("`cg`")
            && e.contains("0.5")
            && e.contains("vertically"),
        "{e}"
    );
}

#[test]
fn test_run_errors_bem_body_unassigned() {
    let Some((e, p)) = build_err(
        "unassigned",
        "[[bodies]]\nname = \"buoy\"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ncg = [0.0, 0.0, \
         0.0]\n",
    ) else {
        return;
    };
    assert!(
        e.contains(&p.display().to_string()) && e.contains("bem_body = 1"),
        "{e}"
    );
}

#[test]
fn test_run_errors_joint_axis_required() {
    let Some((e, p)) = build_err(
        "axis",
        &format!(
            "{SPHERE}[[joints]]\ntype = \"revolute\"\nbody1 = \"ground\"\nbody2 = \"sphere\"\n"
        ),
    ) else {
        return;
    };
    assert!(
        e.contains(&p.display().to_string()) && e.contains("axis"),
        "{e}"
    );
}

/// An initial rotation about the CG of a body hinged elsewhere violates the hinge: the build
/// names the joint and points to `initial_rotation_point`; with the hinge as rotation point the
/// same offset builds.
#[test]
fn test_run_errors_initial_offset_violates_joint() {
    let hinge = "[[joints]]\nname = \"hinge\"\ntype = \"revolute\"\nbody1 = \"ground\"\nbody2 = \
                 \"sphere\"\npoint = [0.0, 0.0, -7.0]\naxis = [0.0, 1.0, 0.0]\n";
    let body = format!("{SPHERE}initial_offset = [0.0, 0.0, 0.0, 0.0, 0.1, 0.0]\n{hinge}");
    let Some((e, p)) = build_err("violates", &body) else {
        return;
    };
    assert!(
        e.contains(&p.display().to_string())
            && e.contains("\"hinge\"")
            && e.contains("initial_rotation_point"),
        "{e}"
    );
    let ok = body.replace(
        "initial_offset",
        "initial_rotation_point = [0.0, 0.0, -7.0]\ninitial_offset",
    );
    let dir = std::env::temp_dir().join(format!("hydrofmu-run-errors-{}", std::process::id()));
    let path = dir.join("violates_ok.toml");
    let bem = reference("bem/bemio/sphere_wamit.h5").unwrap();
    std::fs::write(
        &path,
        format!(
            "[simulation]\nduration = 1.0\ndt = 0.01\n[hydro]\nbem = {:?}\n{ok}",
            bem.display().to_string()
        ),
    )
    .unwrap();
    build(&load(&path).unwrap(), &dir).unwrap();
}
