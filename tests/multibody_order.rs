//! A∞ with its full body-to-body blocks in the mass matrix, for bodies listed in any order and with
//! fixed bodies present (the situations of HydroChrono issues #25 and #40). Reference coefficients:
//! ../shared/reference/bem/bemio/rm3_layout2015.h5 (RM3 float + spar, 12×12 A∞ with coupling
//! blocks); masses and CGs from ../shared/reference/README.md (rm3/).

use hydrofmu_host::case::parse;
use hydrofmu_host::run::run_in_memory;
use hydrofmu_verification::reference_file;

const FLOAT: &str = "[[bodies]]\nname = \"float\"\nbem_body = 1\nmass = 725834.0\ninertia = \
                     [20907301.0, 21306090.66, 37085481.11]\ninitial_offset = [0.0, 0.0, 0.1, 0.0, \
                     0.0, 0.0]\n";
const SPAR: &str = "[[bodies]]\nname = \"spar\"\nbem_body = 2\nmass = 886691.0\ninertia = \
                    [94419614.57, 94407091.24, 28542224.82]\n";

fn case(bem: &std::path::Path, bodies: &str, spar_joint: &str) -> String {
    format!(
        "[simulation]\nduration = 20.0\ndt = 0.02\n[hydro]\nbem = {:?}\n{bodies}\n\
         [[joints]]\nname = \"float_heave\"\ntype = \"prismatic\"\nbody1 = \"ground\"\nbody2 = \
         \"float\"\naxis = [0.0, 0.0, 1.0]\n{spar_joint}",
        bem.display().to_string()
    )
}

const SPAR_HEAVE: &str = "[[joints]]\nname = \"spar_heave\"\ntype = \"prismatic\"\nbody1 = \
                          \"ground\"\nbody2 = \"spar\"\naxis = [0.0, 0.0, 1.0]\n";

fn run(text: &str, name: &str) -> hydrofmu_host::run::Recording {
    let dir = std::env::temp_dir().join(format!("hydrofmu-order-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let c = parse(text, &path).unwrap();
    run_in_memory(&c).unwrap()
}

/// Listing the spar before the float changes nothing (to round-off), and the spar moves although
/// only the float was displaced: the off-diagonal A∞ blocks (and K(t) blocks) couple them.
#[test]
fn test_multibody_order_does_not_matter() {
    let Some(bem) = reference_file(
        "test_multibody_order_does_not_matter",
        "bem/bemio/rm3_layout2015.h5",
    ) else {
        return;
    };
    let a = run(
        &case(&bem, &format!("{FLOAT}{SPAR}"), SPAR_HEAVE),
        "float_first",
    );
    let b = run(
        &case(&bem, &format!("{SPAR}{FLOAT}"), SPAR_HEAVE),
        "spar_first",
    );
    let (fa, fb) = (a.column("float.z").unwrap(), b.column("float.z").unwrap());
    let (sa, sb) = (a.column("spar.z").unwrap(), b.column("spar.z").unwrap());
    let worst = fa
        .iter()
        .zip(&fb)
        .chain(sa.iter().zip(&sb))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "RM3 body order: max |Δz| = {worst:.3e} m; spar heave range {:.4} m",
        sa.iter().cloned().fold(f64::MIN, f64::max) - sa.iter().cloned().fold(f64::MAX, f64::min)
    );
    assert!(worst < 1e-10, "{worst}");
    // the spar's own weight/buoyancy imbalance (886 691 kg vs ρV = 881 826 kg) moves it too, so
    // compare with the float left at rest: the difference is the hydrodynamic coupling
    let rest = run(
        &case(
            &bem,
            &format!(
                "{}{SPAR}",
                FLOAT.replace("0.1, 0.0, 0.0, 0.0]", "0.0, 0.0, 0.0, 0.0]")
            ),
            SPAR_HEAVE,
        ),
        "float_at_rest",
    );
    let sr = rest.column("spar.z").unwrap();
    let coupling = sa
        .iter()
        .zip(&sr)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!("spar heave caused by the float's 0.1 m offset: {coupling:.3e} m");
    assert!(
        coupling > 1e-4,
        "the spar is driven through the coupling blocks: {coupling}"
    );
}

/// A fixed spar (owns no dof) next to a moving float: the float decays, the spar stays exactly
/// at its equilibrium, and the float's motion differs from the free-spar run (the coupling to a
/// moving spar is gone).
#[test]
fn test_multibody_fixed_body_present() {
    let Some(bem) = reference_file(
        "test_multibody_fixed_body_present",
        "bem/bemio/rm3_layout2015.h5",
    ) else {
        return;
    };
    let fixed = run(
        &case(&bem, &format!("{SPAR}fixed = true\n{FLOAT}"), ""),
        "spar_fixed",
    );
    let free = run(
        &case(&bem, &format!("{FLOAT}{SPAR}"), SPAR_HEAVE),
        "spar_free",
    );
    let sz = fixed.column("spar.z").unwrap();
    assert!(
        sz.iter().all(|z| *z == -21.29),
        "fixed spar stays at its CG"
    );
    let (f1, f2) = (
        fixed.column("float.z").unwrap(),
        free.column("float.z").unwrap(),
    );
    let diff = f1
        .iter()
        .zip(&f2)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        diff > 1e-5,
        "float motion depends on whether the spar can move: {diff}"
    );
    // the float still decays toward its equilibrium −0.72 m
    let last = *f1.last().unwrap();
    assert!((last + 0.72).abs() < 0.1);
}
