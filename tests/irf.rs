//! Impulse responses computed from the frequency data (paper eqs. 11, 13) against the IRFs and
//! A∞ stored in ../shared/reference/bem/bemio/sphere_wamit.h5 (computed there by WAMIT/BEMIO).

use hydrofmu::bem::irf::{
    cos_sin_transform, estimate_added_mass_inf, ExcitationIrf, IrfOptions, RadiationIrf,
};
use hydrofmu::bem::BemData;
use hydrofmu_verification::reference_file;
use std::f64::consts::PI;

fn sphere(test: &str) -> Option<BemData> {
    reference_file(test, "bem/bemio/sphere_wamit.h5").map(|f| BemData::read(f).unwrap())
}

/// Our K33(t) on the file's grid equals the file's within 1 % of K33(0): both are the cosine
/// transform of the same B33(ω) (ours piecewise-linear-exact, BEMIO's trapezoid).
#[test]
fn test_irf_radiation_matches_file() {
    let Some(d) = sphere("test_irf_radiation_matches_file") else {
        return;
    };
    let file = d.radiation_irf.clone().unwrap();
    let ours = RadiationIrf::compute(
        &d,
        &IrfOptions {
            radiation_duration: 15.0,
            radiation_dt: 0.015,
            ..IrfOptions::default()
        },
    );
    assert_eq!(ours.t.len(), file.t.len());
    let k0 = file.k[[0, 2, 2]];
    let worst = (0..file.t.len())
        .map(|m| (ours.k[[m, 2, 2]] - file.k[[m, 2, 2]]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "max |K33 ours − file| = {worst:.1} ({:.3} % of K33(0) = {k0:.1})",
        100.0 * worst / k0
    );
    assert!(worst < 0.01 * k0);
}

/// The cosine transform back of K(t), B(ω) = ∫₀^T K(t) cos(ωt) dt, reproduces B33(ω) inside the
/// frequency range within 2 % of the peak of B33 (residual: truncation of B above 12 rad/s and of
/// K at T = 40 s).
#[test]
fn test_irf_cosine_transform_back_gives_damping() {
    let Some(d) = sphere("test_irf_cosine_transform_back_gives_damping") else {
        return;
    };
    let k = RadiationIrf::compute(
        &d,
        &IrfOptions {
            radiation_duration: 40.0,
            radiation_dt: 0.005,
            ..IrfOptions::default()
        },
    );
    let dt = k.dt();
    let b33: Vec<f64> = (0..d.omega.len())
        .map(|w| d.radiation_damping[[w, 2, 2]])
        .collect();
    let peak = b33.iter().cloned().fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (wi, &w) in d
        .omega
        .iter()
        .enumerate()
        .filter(|(_, w)| **w > 0.2 && **w < 8.0)
    {
        let mut s = 0.0;
        for m in 0..k.t.len() {
            let wt = if m == 0 || m == k.t.len() - 1 {
                0.5 * dt
            } else {
                dt
            };
            s += wt * k.k[[m, 2, 2]] * (w * k.t[m]).cos();
        }
        worst = worst.max((s - b33[wi]).abs() / peak);
    }
    eprintln!("max |B33 back-transform − B33| / peak = {worst:.4}");
    assert!(worst < 0.02);
}

/// A∞ from A(ω), B(ω) by Kramers–Kronig equals WAMIT's A33(∞) within 1 % (truncation of B
/// above 12 rad/s, where B33 < 0.1 % of its peak).
#[test]
fn test_irf_kramers_kronig_added_mass_inf() {
    let Some(d) = sphere("test_irf_kramers_kronig_added_mass_inf") else {
        return;
    };
    let est = estimate_added_mass_inf(&d.omega, &d.added_mass, &d.radiation_damping);
    for (i, j) in [(0, 0), (2, 2)] {
        let r = (est[[i, j]] - d.added_mass_inf[[i, j]]).abs() / d.added_mass_inf[[i, j]];
        eprintln!(
            "A∞[{i},{j}]: estimate {:.1}, file {:.1}, gap {:.3} %",
            est[[i, j]],
            d.added_mass_inf[[i, j]],
            100.0 * r
        );
        assert!(r < 0.01);
    }
}

/// The excitation IRF transforms back to X(ω): ∫ K_e(t) e^{−iωt} dt = X(ω), within 2 % of
/// max|X3| (truncation of the non-causal kernel at ±30 s).
#[test]
fn test_irf_excitation_transform_back() {
    let Some(d) = sphere("test_irf_excitation_transform_back") else {
        return;
    };
    let e = ExcitationIrf::compute(&d, &IrfOptions::default());
    let dt = e.t[1] - e.t[0];
    let xmax = (0..d.omega.len())
        .map(|w| d.excitation[[2, 0, w]].norm())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (wi, &w) in d
        .omega
        .iter()
        .enumerate()
        .filter(|(_, w)| **w > 0.3 && **w < 6.0)
    {
        let (mut re, mut im) = (0.0, 0.0);
        for m in 0..e.t.len() {
            let wt = if m == 0 || m == e.t.len() - 1 {
                0.5 * dt
            } else {
                dt
            };
            re += wt * e.k[[m, 2, 0]] * (w * e.t[m]).cos();
            im -= wt * e.k[[m, 2, 0]] * (w * e.t[m]).sin();
        }
        let x = d.excitation[[2, 0, wi]];
        worst = worst.max(((re - x.re).powi(2) + (im - x.im).powi(2)).sqrt() / xmax);
    }
    eprintln!("max |X3 back-transform − X3| / max|X3| = {worst:.4}");
    assert!(worst < 0.02);
}

/// The Filon-type rule is exact for piecewise-linear data: ∫₀^1 ω cos(ωt) dω = sin t/t + (cos t
/// − 1)/t².
#[test]
fn test_irf_filon_exact_for_linear() {
    let w: Vec<f64> = (0..=3).map(|i| i as f64 / 3.0).collect();
    let f = w.clone();
    for t in [1e-6, 0.01, 1.0, 37.0, 1000.0] {
        let (c, s) = cos_sin_transform(&w, &f, t);
        // closed form; its (cos t − 1)/t² cancels badly for tiny t, where the series 1/2 − t²/8 is
        // used
        let c_ref = if t < 1e-3 {
            0.5 - t * t / 8.0
        } else {
            t.sin() / t + (t.cos() - 1.0) / (t * t)
        };
        let s_ref = -t.cos() / t + t.sin() / (t * t);
        assert!((c - c_ref).abs() < 1e-9, "t = {t}: {c} vs {c_ref}");
        assert!(
            (s - s_ref).abs() < 1e-9 || t < 1e-3,
            "t = {t}: {s} vs {s_ref}"
        );
    }
    let _ = PI;
}
