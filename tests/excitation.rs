//! Wave excitation (paper eqs. 12–18) on the IEA OES Task 10 sphere of
//! ../shared/reference/bem/bemio/sphere_wamit.h5, against the frequency-domain definition
//! F = Re{X(ω) a e^{i(ωt − k x)}}.

use hydrofmu::bem::BemData;
use hydrofmu::forces::Excitation;
use hydrofmu::waves::{wavenumber, Ramp, Spectrum, WaveField, WaveSpec};
use hydrofmu_verification::{fit_harmonic, reference_file};
use num_complex::Complex64;
use std::f64::consts::PI;

fn sphere(test: &str) -> Option<BemData> {
    reference_file(test, "bem/bemio/sphere_wamit.h5").map(|f| BemData::read(f).unwrap())
}

fn x_interp(d: &BemData, dof: usize, w: f64) -> Complex64 {
    let (i, s) = d.omega_bracket(w);
    d.excitation[[dof, 0, i]] * (1.0 - s) + d.excitation[[dof, 0, i + 1]] * s
}

/// Samples the excitation force of dof `dof` over `periods` whole periods after `t0`.
fn sample(
    exc: &mut Excitation,
    waves: &WaveField,
    q: &[f64],
    dof: usize,
    omega: f64,
    t0: f64,
    periods: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = q.len();
    let mut f = vec![0.0; n];
    let (mut ts, mut fs) = (vec![], vec![]);
    let steps = 400 * periods as usize;
    let dt = periods * 2.0 * PI / omega / steps as f64;
    for s in 0..steps {
        let t = t0 + s as f64 * dt;
        exc.force(waves, t, q, &mut f);
        ts.push(t);
        fs.push(f[dof]);
    }
    (ts, fs)
}

/// Regular wave on a fixed body: excitation amplitude = |X(ω)|·H/2 (to 1e-9: the definition, with
/// X linearly interpolated between the file's frequencies), and the phase equals arg X.
#[test]
fn test_excitation_regular_amplitude_and_phase() {
    let Some(d) = sphere("test_excitation_regular_amplitude_and_phase") else {
        return;
    };
    let q0: Vec<f64> = vec![0.0, 0.0, -2.0, 0.0, 0.0, 0.0];
    for (omega, height) in [(1.0, 2.0), (0.6283, 1.5), (2.0944, 0.354)] {
        let waves = WaveField::new(
            WaveSpec::Regular {
                height,
                period: 2.0 * PI / omega,
                direction: 0.0,
            },
            Ramp::none(),
            d.water_depth,
            d.g,
        )
        .unwrap();
        let mut exc = Excitation::new(&d, &waves, None).unwrap();
        for dof in [0usize, 2, 4] {
            let (ts, fs) = sample(&mut exc, &waves, &q0, dof, omega, 3.0, 3.0);
            let (amp, ph) = fit_harmonic(&ts, &fs, omega);
            let x = x_interp(&d, dof, omega);
            let want = x.norm() * height / 2.0;
            assert!(
                (amp - want).abs() <= 1e-9 * want.max(1.0),
                "ω {omega} dof {dof}: {amp} vs {want}"
            );
            let dph = (ph - x.arg() + PI).rem_euclid(2.0 * PI) - PI;
            assert!(
                dph.abs() < 1e-6,
                "ω {omega} dof {dof}: phase {ph} vs {}",
                x.arg()
            );
        }
    }
}

/// Moving the body by Δx along the wave direction delays the excitation by k·Δx (k from the
/// finite-depth dispersion relation at the file's 200 m depth).
#[test]
fn test_excitation_phase_shift_with_position() {
    let Some(d) = sphere("test_excitation_phase_shift_with_position") else {
        return;
    };
    let omega = 0.9;
    let waves = WaveField::new(
        WaveSpec::Regular {
            height: 1.0,
            period: 2.0 * PI / omega,
            direction: 0.0,
        },
        Ramp::none(),
        d.water_depth,
        d.g,
    )
    .unwrap();
    let mut exc = Excitation::new(&d, &waves, None).unwrap();
    let k = wavenumber(omega, d.water_depth, d.g);
    let mut at = |dx: f64| {
        let q = vec![dx, 0.0, -2.0, 0.0, 0.0, 0.0];
        let (ts, fs) = sample(&mut exc, &waves, &q, 2, omega, 0.0, 2.0);
        fit_harmonic(&ts, &fs, omega)
    };
    let (a0, p0) = at(0.0);
    for dx in [3.0, 10.0, 25.0] {
        let (a1, p1) = at(dx);
        assert!((a1 - a0).abs() < 1e-9 * a0);
        let dph = (p1 - (p0 - k * dx) + PI).rem_euclid(2.0 * PI) - PI;
        assert!(
            dph.abs() < 1e-6,
            "Δx = {dx}: phase shift {} vs −k·Δx = {}",
            p1 - p0,
            -k * dx
        );
    }
    // a transverse displacement does not change anything for a wave toward +x
    let (ay, py) = {
        let q = vec![0.0, 7.0, -2.0, 0.0, 0.0, 0.0];
        let (ts, fs) = sample(&mut exc, &waves, &q, 2, omega, 0.0, 2.0);
        fit_harmonic(&ts, &fs, omega)
    };
    assert!((ay - a0).abs() < 1e-9 * a0 && (py - p0).abs() < 1e-9);
}

/// The ramp scales the force: r(T_r/2) = 1/2 (WEC-Sim's cosine ramp).
#[test]
fn test_excitation_ramp() {
    let Some(d) = sphere("test_excitation_ramp") else {
        return;
    };
    let omega = 1.0;
    let spec = WaveSpec::Regular {
        height: 1.0,
        period: 2.0 * PI / omega,
        direction: 0.0,
    };
    let plain = WaveField::new(spec.clone(), Ramp::none(), d.water_depth, d.g).unwrap();
    let ramped = WaveField::new(spec, Ramp::new(20.0), d.water_depth, d.g).unwrap();
    let mut e1 = Excitation::new(&d, &plain, None).unwrap();
    let mut e2 = Excitation::new(&d, &ramped, None).unwrap();
    let q = vec![0.0, 0.0, -2.0, 0.0, 0.0, 0.0];
    let (mut f1, mut f2) = (vec![0.0; 6], vec![0.0; 6]);
    for (t, r) in [(0.0, 0.0), (10.0, 0.5), (20.0, 1.0), (33.3, 1.0)] {
        e1.force(&plain, t, &q, &mut f1);
        e2.force(&ramped, t, &q, &mut f2);
        assert!(
            (f2[2] - r * f1[2]).abs() <= 1e-9 * f1[2].abs().max(1.0),
            "t {t}: {} vs {}",
            f2[2],
            r * f1[2]
        );
    }
}

/// Imported elevation (eq. 12): a regular wave given as a sampled record, convolved with the
/// excitation IRF, reproduces Re{X a e^{iωt}} within 2 % in amplitude away from the record's ends
/// (trapezoid on the 0.05 s kernel and its ±30 s truncation).
#[test]
fn test_excitation_imported_elevation_convolution() {
    let Some(d) = sphere("test_excitation_imported_elevation_convolution") else {
        return;
    };
    let q = vec![0.0, 0.0, -2.0, 0.0, 0.0, 0.0];
    for omega in [0.6, 1.0, 1.6] {
        let a = 0.7;
        let times: Vec<f64> = (0..=20_000).map(|i| i as f64 * 0.015).collect();
        let eta: Vec<f64> = times.iter().map(|t| a * (omega * t).cos()).collect();
        let waves = WaveField::new(
            WaveSpec::Elevation {
                times,
                eta,
                direction: 0.0,
            },
            Ramp::none(),
            d.water_depth,
            d.g,
        )
        .unwrap();
        let mut exc = Excitation::new(&d, &waves, None).unwrap();
        let (ts, fs) = sample(&mut exc, &waves, &q, 2, omega, 100.0, 5.0);
        let (amp, ph) = fit_harmonic(&ts, &fs, omega);
        let x = x_interp(&d, 2, omega);
        let want = x.norm() * a;
        eprintln!(
            "imported ω = {omega}: amplitude {amp:.1} vs |X|a = {want:.1} ({:.3} %), phase {ph:.4} \
             vs {:.4}",
            100.0 * (amp / want - 1.0),
            x.arg()
        );
        assert!((amp - want).abs() < 0.02 * want);
        let dph = (ph - x.arg() + PI).rem_euclid(2.0 * PI) - PI;
        assert!(dph.abs() < 0.02);
    }
}

/// Irregular waves: the same seed gives the same force; the force variance equals the spectral
/// sum Σ |X(ω_i)|² a_i²/2 (sampled over the 1000 s repeat period of the default grid, 1 %).
#[test]
fn test_excitation_irregular_reproducible_and_spectral() {
    let Some(d) = sphere("test_excitation_irregular_reproducible_and_spectral") else {
        return;
    };
    let spec = WaveSpec::irregular(Spectrum::PiersonMoskowitz, 2.0, 12.0, 0.0, 1);
    let w1 = WaveField::new(spec.clone(), Ramp::none(), d.water_depth, d.g).unwrap();
    let w2 = WaveField::new(spec, Ramp::none(), d.water_depth, d.g).unwrap();
    let mut e1 = Excitation::new(&d, &w1, None).unwrap();
    let mut e2 = Excitation::new(&d, &w2, None).unwrap();
    let q = vec![0.0, 0.0, -2.0, 0.0, 0.0, 0.0];
    let (mut f1, mut f2) = (vec![0.0; 6], vec![0.0; 6]);
    let mut sum2 = 0.0;
    let mut sum = 0.0;
    let n = 10_000;
    for s in 0..n {
        let t = s as f64 * 0.1;
        e1.force(&w1, t, &q, &mut f1);
        e2.force(&w2, t, &q, &mut f2);
        assert_eq!(f1, f2);
        sum += f1[2];
        sum2 += f1[2] * f1[2];
    }
    let var = sum2 / n as f64 - (sum / n as f64).powi(2);
    let spectral: f64 = w1
        .components()
        .iter()
        .map(|c| (x_interp(&d, 2, c.omega).norm() * c.amplitude).powi(2) / 2.0)
        .sum();
    eprintln!("irregular F3 variance {var:.4e} vs spectral {spectral:.4e}");
    assert!((var - spectral).abs() < 0.01 * spectral);
}

/// A wave direction the file does not cover is an error naming the file and the headings.
#[test]
fn test_excitation_heading_out_of_range() {
    let Some(d) = sphere("test_excitation_heading_out_of_range") else {
        return;
    };
    let waves = WaveField::new(
        WaveSpec::Regular {
            height: 1.0,
            period: 8.0,
            direction: 30f64.to_radians(),
        },
        Ramp::none(),
        d.water_depth,
        d.g,
    )
    .unwrap();
    let e = Excitation::new(&d, &waves, None).unwrap_err().to_string();
    assert!(
        e.contains("sphere_wamit.h5") && e.contains("30.000°") && e.contains("(0.000°)"),
        "{e}"
    );
}
