//! The project's own OC4 DeepCwind coefficients, `resources/bem/oc4.h5` (Capytaine,
//! resources/bem/oc4.py: the published column geometry, depth 200 m, lids), against the WAMIT
//! file of ../shared/reference/bem/bemio/deepcwind_oc4.h5 (both with ρ = 1025, about the
//! waterline origin). Tolerances are the differences the README's table reports, with margin:
//! - surge added mass at the surge natural frequency (0.055–0.06 rad/s) within 2 % (measured
//!   −1.2 %), and the rise A11(ω → 0) − A11(∞) within 5 % (2.20e6 vs 2.16e6 kg): the reference's
//!   low-frequency A11 is that of the geometry, not an artefact (issue 12's surge period);
//! - A∞ 11 within 3 % (−2.2 %), heave A33 at 0.2 rad/s within 5 % (−3.2 %: the heave plates'
//!   terms are 3–9 % below WAMIT's with meshes converging from both sides);
//! - the hydrostatics: the exact immersed volume of the geometry 13 556.8 m³ (0.1 %) against the
//!   reference mesh's 13 496.4 m³ (0.5 %), C33 within 1.5 % (+0.8 %);
//! - no negative diagonal damping beyond 0.1 % of its peak in our file (the lids), where the
//!   reference has some at its irregular frequencies.

use hydrofmu::bem::BemData;
use hydrofmu_verification::{reference_file, resource};

fn a(b: &BemData, w: f64, i: usize, j: usize) -> f64 {
    let (k, s) = b.omega_bracket(w);
    b.added_mass[[k, i, j]] * (1.0 - s) + b.added_mass[[k + 1, i, j]] * s
}

#[test]
fn test_oc4_own_coefficients_against_wamit() {
    let Some(r) = reference_file(
        "test_oc4_own_coefficients_against_wamit",
        "bem/bemio/deepcwind_oc4.h5",
    ) else {
        return;
    };
    let own = BemData::read(resource("bem/oc4.h5")).unwrap();
    let wamit = BemData::read(r).unwrap().with_density(1025.0).unwrap();
    assert_eq!(own.rho, 1025.0);
    let rel = |x: f64, y: f64| (x - y) / y;
    let (o, w) = (a(&own, 0.058, 0, 0), a(&wamit, 0.058, 0, 0));
    let rise = (
        a(&own, 0.04, 0, 0) - own.added_mass_inf[[0, 0]],
        a(&wamit, 0.04, 0, 0) - wamit.added_mass_inf[[0, 0]],
    );
    let (a33o, a33w) = (a(&own, 0.2, 2, 2), a(&wamit, 0.2, 2, 2));
    let (vo, vw) = (own.bodies[0].disp_vol, wamit.bodies[0].disp_vol);
    let (c33o, c33w) = (own.bodies[0].k_hs[[2, 2]], wamit.bodies[0].k_hs[[2, 2]]);
    eprintln!(
        "A11(0.058 rad/s): ours {o:.4e} kg, WAMIT {w:.4e} kg ({:+.2} %); A11(0.04) − A∞: {:.4e} vs \
         {:.4e} ({:+.2} %)",
        100.0 * rel(o, w),
        rise.0,
        rise.1,
        100.0 * rel(rise.0, rise.1)
    );
    eprintln!(
        "A∞11 {:.4e} vs {:.4e} ({:+.2} %); A33(0.2) {a33o:.4e} vs {a33w:.4e} ({:+.2} %); V {vo:.1} \
         vs {vw:.1} m³; C33 {c33o:.4e} vs {c33w:.4e} ({:+.2} %)",
        own.added_mass_inf[[0, 0]],
        wamit.added_mass_inf[[0, 0]],
        100.0 * rel(own.added_mass_inf[[0, 0]], wamit.added_mass_inf[[0, 0]]),
        100.0 * rel(a33o, a33w),
        100.0 * rel(c33o, c33w)
    );
    assert!(rel(o, w).abs() < 0.02 && rel(rise.0, rise.1).abs() < 0.05);
    assert!(
        rel(own.added_mass_inf[[0, 0]], wamit.added_mass_inf[[0, 0]]).abs() < 0.03
            && rel(a33o, a33w).abs() < 0.05
    );
    assert!((vo - 13_556.8).abs() < 1e-3 * 13_556.8 && (vw - 13_496.4).abs() < 5e-3 * 13_496.4);
    assert!(rel(c33o, c33w).abs() < 0.015);
    let n = own.omega.len();
    for d in 0..6 {
        let peak = (0..n)
            .map(|k| own.radiation_damping[[k, d, d]].abs())
            .fold(0.0f64, f64::max);
        let worst = (0..n)
            .map(|k| own.radiation_damping[[k, d, d]])
            .fold(f64::INFINITY, f64::min);
        assert!(worst > -1e-3 * peak, "dof {d}: B {worst} of a peak {peak}");
    }
}
