//! Blade-element momentum (`hydrofmu_host::aero`) against momentum theory:
//! - an ideal rotor (no drag, no tip or hub losses, no wake rotation) designed for a = 1/3 at
//!   every radius reaches the Betz optimum C_P = 16/27 (1 − (R_hub/R)²) and C_T = 8/9 (the same
//!   factor) — the momentum relation C_T = 4a(1 − a) of every annulus — within 0.1 % (the
//!   trapezoidal rule on 60 nodes);
//! - loads invariant to the number of azimuth steps in steady uniform wind without tilt (1e-12);
//! - a polar or blade file with bad content: an error naming the file and the line.

use hydrofmu_host::aero::aerodyn_files::{read_airfoil, read_blade};
use hydrofmu_host::aero::{BemOptions, BladeStation, Polar, Rotor, SteadyWind};
use std::f64::consts::PI;

/// A thin airfoil without drag: C_l = 2π sin α cos α… linear enough: 2πα on ±20°, symmetric.
fn inviscid_polar() -> Polar {
    let alpha: Vec<f64> = (-180..=180).map(|d| (d as f64).to_radians()).collect();
    let cl = alpha.iter().map(|a| 2.0 * PI * a.sin() * a.cos()).collect();
    let n = alpha.len();
    Polar::new(alpha, cl, vec![0.0; n], vec![0.0; n]).unwrap()
}

/// The blade that gives a = 1/3, a′ = 0 at λ = 8 with α = 5°: at radius r, tan φ = (2/3)/(λ r/R),
/// k = 1/2 → σ′ = 2 sin²φ/(C_l cos φ), c = 2π r σ′/B, twist φ − α.
fn betz_rotor(lambda: f64, r_tip: f64, r_hub: f64, n: usize) -> Rotor {
    let polar = inviscid_polar();
    let alpha = 5f64.to_radians();
    let cl = polar.at(alpha).cl;
    let stations = (0..n)
        .map(|k| {
            let span = (r_tip - r_hub) * k as f64 / (n - 1) as f64;
            let r = r_hub + span;
            let phi = ((2.0 / 3.0) / (lambda * r / r_tip)).atan();
            let sigma = 2.0 * phi.sin().powi(2) / (cl * phi.cos());
            BladeStation {
                span,
                curve: 0.0,
                chord: 2.0 * PI * r * sigma / 3.0,
                twist: phi - alpha,
                airfoil: 0,
            }
        })
        .collect();
    let options = BemOptions {
        tip_loss: false,
        hub_loss: false,
        tangential_induction: false,
        drag_in_axial_induction: true,
        drag_in_tangential_induction: true,
        skewed_wake: false,
    };
    Rotor {
        blades: 3,
        r_hub,
        r_tip,
        cone: 0.0,
        tilt: 0.0,
        stations,
        polars: vec![polar],
        options,
    }
}

#[test]
fn test_aero_ideal_rotor_reaches_betz() {
    let (lambda, r_tip, r_hub, u) = (8.0, 60.0, 0.6, 10.0);
    let rotor = betz_rotor(lambda, r_tip, r_hub, 60);
    let wind = SteadyWind {
        speed: u,
        hub_height: 100.0,
        shear: 0.0,
    };
    let omega = lambda * u / r_tip;
    // every annulus at a = 1/3
    let sol = rotor.blade_solution(&wind, omega, 0.0, 0.0, 1.225);
    for s in &sol[1..sol.len() - 1] {
        assert!(
            (s.a - 1.0 / 3.0).abs() < 1e-8 && s.ap == 0.0,
            "a {} a′ {}",
            s.a,
            s.ap
        );
    }
    let p = rotor.performance(&wind, omega, 0.0, 1.225, 1);
    let f = 1.0 - (r_hub / r_tip).powi(2);
    let (betz, ct) = (16.0 / 27.0 * f, 8.0 / 9.0 * f);
    eprintln!(
        "ideal rotor: Cp {:.6} vs Betz 16/27·(1 − (R_hub/R)²) = {betz:.6} ({:.4} %), Ct {:.6} vs \
         {ct:.6} ({:.4} %)",
        p.cp,
        100.0 * (p.cp - betz) / betz,
        p.ct,
        100.0 * (p.ct - ct) / ct
    );
    assert!((p.cp - betz).abs() < 1e-3 * betz && (p.ct - ct).abs() < 1e-3 * ct);
}

#[test]
fn test_aero_loads_invariant_to_azimuth_steps() {
    let mut rotor = betz_rotor(7.0, 60.0, 2.0, 30);
    rotor.options = BemOptions::default();
    rotor.cone = 3f64.to_radians();
    let wind = SteadyWind {
        speed: 9.0,
        hub_height: 100.0,
        shear: 0.0,
    };
    let omega = 7.0 * 9.0 / 60.0;
    let one = rotor.performance(&wind, omega, 0.02, 1.225, 1);
    for n in [3, 8, 17] {
        let p = rotor.performance(&wind, omega, 0.02, 1.225, n);
        assert!(
            (p.power - one.power).abs() < 1e-12 * one.power
                && (p.thrust - one.thrust).abs() < 1e-12 * one.thrust,
            "{n} azimuths: {p:?} vs {one:?}"
        );
    }
    // with shear they differ (the check can fail)
    let sheared = SteadyWind { shear: 0.2, ..wind };
    let (a, b) = (
        rotor.performance(&sheared, omega, 0.02, 1.225, 1),
        rotor.performance(&sheared, omega, 0.02, 1.225, 8),
    );
    assert!((a.power - b.power).abs() > 1e-6 * b.power);
}

#[test]
fn test_aero_file_errors_name_the_file_and_line() {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("aero_files");
    std::fs::create_dir_all(&d).unwrap();
    let polar = d.join("polar.dat");
    std::fs::write(
        &polar,
        "! airfoil\n3   NumAlf  - rows\n! Alpha Cl Cd Cm\n-10 -0.8 0.02 0.0\n5 0.6 0.01 0.0\n0 0.1 \
         0.01 0.0\n",
    )
    .unwrap();
    let e = read_airfoil(&polar).unwrap_err();
    assert!(
        e.contains("polar.dat") && e.contains("increase strictly") && e.contains("line 2"),
        "{e}"
    );
    std::fs::write(
        &polar,
        "3   NumAlf\n-10 -0.8 0.02 0.0\n5 x 0.01 0.0\n8 0.9 0.01 0.0\n",
    )
    .unwrap();
    let e = read_airfoil(&polar).unwrap_err();
    assert!(
        e.contains("polar.dat:3") && e.contains("4 finite numbers"),
        "{e}"
    );
    std::fs::write(&polar, "nothing here\n").unwrap();
    assert!(read_airfoil(&polar)
        .unwrap_err()
        .contains("no `NumAlf` line"));
    let blade = d.join("blade.dat");
    std::fs::write(
        &blade,
        "2  NumBlNds\nBlSpn ...\n(m) ...\n0 0 0 0 10 4 1\n50 0 0 0 2 0 1\n",
    )
    .unwrap();
    let e = read_blade(&blade).unwrap_err();
    assert!(
        e.contains("blade.dat:5") && e.contains("BlChord = 0"),
        "{e}"
    );
    std::fs::write(&blade, "2  NumBlNds\nBlSpn ...\n(m) ...\n0 0 0 0 10 4 1\n").unwrap();
    assert!(read_blade(&blade)
        .unwrap_err()
        .contains("2 nodes announced"));
}
