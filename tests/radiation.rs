//! Radiation convolution (paper eq. 10) against frequency-domain theory: for a forced oscillation
//! q = a sin ωt the steady-state memory force must equal
//!   F_rad = −(A(ω) − A∞) q̈ − B(ω) q̇
//! (Cummins 1962 / Ogilvie 1964). Reference coefficients: ../shared/reference/bem/bemio/
//! sphere_wamit.h5 (IEA OES Task 10 sphere, WAMIT), with the file's own IRF (Δ = 0.015 s, 15 s).

use hydrofmu::bem::BemData;
use hydrofmu::forces::{Radiation, RadiationOptions};
use hydrofmu_verification::{fit_harmonic, reference_file};

/// Steady-state heave radiation force amplitude vs theory for one ω, time steps from `next_dt`.
/// Returns (relative amplitude error, phase error in rad).
fn forced_heave(d: &BemData, omega: f64, mut next_dt: impl FnMut() -> f64) -> (f64, f64) {
    let mut rad = Radiation::new(d, &RadiationOptions::default()).unwrap();
    let n = d.n_dof();
    let a = 0.5;
    let period = 2.0 * std::f64::consts::PI / omega;
    // memory length 15 s + 3 periods to settle, then fit over 4 whole periods
    let t_fit0 = 15.0 + 3.0 * period;
    let t_end = t_fit0 + 4.0 * period;
    let (mut ts, mut fs, mut ex) = (vec![], vec![], vec![]);
    let (i, s) = d.omega_bracket(omega);
    let am = (1.0 - s) * d.added_mass[[i, 2, 2]] + s * d.added_mass[[i + 1, 2, 2]]
        - d.added_mass_inf[[2, 2]];
    let b = (1.0 - s) * d.radiation_damping[[i, 2, 2]] + s * d.radiation_damping[[i + 1, 2, 2]];
    let mut v = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut t = 0.0;
    while t < t_end {
        v[2] = a * omega * (omega * t).cos();
        rad.force(t, &v, &mut f).unwrap();
        // evaluating twice at one time must not change anything (Newton iterations)
        let f_again = {
            let mut g = vec![0.0; n];
            rad.force(t, &v, &mut g).unwrap();
            g
        };
        assert_eq!(f, f_again);
        if t >= t_fit0 {
            ts.push(t);
            fs.push(f[2]);
            let qdd = -a * omega * omega * (omega * t).sin();
            ex.push(-am * qdd - b * v[2]);
        }
        rad.commit(t, &v).unwrap();
        t += next_dt();
    }
    let (amp, ph) = fit_harmonic(&ts, &fs, omega);
    let (amp_ref, ph_ref) = fit_harmonic(&ts, &ex, omega);
    let dph = (ph - ph_ref + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
        - std::f64::consts::PI;
    ((amp - amp_ref).abs() / amp_ref, dph.abs())
}

const OMEGAS: [f64; 7] = [0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0];

/// Tolerance 2 % in amplitude (issue #2). Error budget: trapezoid rule on the 0.015 s kernel,
/// O((ωΔ)²/12) < 0.02 %; truncation of K at 15 s; the file's IRF itself was computed by BEMIO from
/// B(ω) on the 240-frequency grid.
#[test]
fn test_radiation_forced_heave_fixed_dt() {
    let Some(f) = reference_file(
        "test_radiation_forced_heave_fixed_dt",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    for &w in &OMEGAS {
        let (ea, ep) = forced_heave(&d, w, || 0.01);
        eprintln!(
            "dt 0.01: ω = {w}: amplitude error {:.3} %, phase error {ep:.4} rad",
            100.0 * ea
        );
        assert!(ea < 0.02, "ω = {w}: amplitude error {ea}");
        assert!(ep < 0.03, "ω = {w}: phase error {ep}");
    }
}

/// Same with a variable step between 0.004 and 0.02 s (interpolated history).
#[test]
fn test_radiation_forced_heave_variable_dt() {
    let Some(f) = reference_file(
        "test_radiation_forced_heave_variable_dt",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    for &w in &OMEGAS {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let (ea, ep) = forced_heave(&d, w, || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            0.004 + 0.016 * ((state >> 11) as f64 / (1u64 << 53) as f64)
        });
        eprintln!(
            "variable dt: ω = {w}: amplitude error {:.3} %, phase error {ep:.4} rad",
            100.0 * ea
        );
        assert!(ea < 0.02, "ω = {w}: amplitude error {ea}");
        assert!(ep < 0.03, "ω = {w}: phase error {ep}");
    }
}

/// With the step equal to the kernel's own Δ the convolution is the plain discrete sum; a step
/// that is a multiple of Δ must give the same steady state as Δ itself (history interpolation
/// exact for a piecewise-linear input).
#[test]
fn test_radiation_history_is_bounded_and_step_independent() {
    let Some(f) = reference_file(
        "test_radiation_history_is_bounded_and_step_independent",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    let rad = Radiation::new(&d, &RadiationOptions::default()).unwrap();
    assert_eq!(rad.len(), 1001, "the ring holds exactly the IRF length");
    // symmetric sphere: surge-pitch and sway-roll couple, heave and yaw do not
    assert!(
        rad.active_pairs() < 36,
        "negligible pairs skipped: {}",
        rad.active_pairs()
    );
    let (e1, _) = forced_heave(&d, 1.0, || 0.015);
    let (e2, _) = forced_heave(&d, 1.0, || 0.03);
    eprintln!("Δ = 0.015: {e1:.5}; 2Δ: {e2:.5}");
    assert!(e1 < 0.01 && e2 < 0.02);
}

/// Evaluation before the last committed time is an error, not a silent wrong answer.
#[test]
fn test_radiation_rejects_time_travel() {
    let Some(f) = reference_file(
        "test_radiation_rejects_time_travel",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&f).unwrap();
    let mut rad = Radiation::new(&d, &RadiationOptions::default()).unwrap();
    let v = vec![0.1; 6];
    let mut out = vec![0.0; 6];
    rad.commit(1.0, &v).unwrap();
    let e = rad.force(0.5, &v, &mut out).unwrap_err();
    assert!(e.to_string().contains("0.5"), "{e}");
    assert!(rad.commit(0.9, &v).is_err());
}
