//! The IEA OES Task 10 sphere cases of resources/cases/ run by the host (multibody + hydro),
//! against HydroChrono's references (../shared/reference/timeseries/sphere) and against
//! frequency-domain theory from the same BEM file.

use hydrofmu::bem::BemData;
use hydrofmu_host::case::{Coupling, LoadedCase};
use hydrofmu_host::run::{run_in_memory, Recording};
use hydrofmu_verification::{
    fit_harmonic, interp, load_edited_case, project_root, read_table, reference_file, rms_relative,
};
use num_complex::Complex64;
use std::path::Path;

const MASS: f64 = 261.8e3;
const Z_EQ: f64 = -2.0;

/// Loads `resources/cases/<name>` with its `bem` replaced by `bem` (a copy of the case file is
/// written to a temporary folder, so the case is validated as a user's would be).
fn case(name: &str, bem: &Path) -> LoadedCase {
    load_edited_case(name, |text| {
        text.replace(
            "bem = \"../bem/sphere.h5\"",
            &format!("bem = {:?}", bem.display().to_string()),
        )
    })
}

fn decay(bem: &Path, dt: f64, coupling: Coupling) -> Recording {
    let mut c = case("sphere_decay.toml", bem);
    c.case.simulation.dt = dt;
    c.case.hydro.as_mut().unwrap().coupling = coupling;
    run_in_memory(&c).unwrap()
}

/// Sphere heave decay from +1 m with sphere_wamit.h5 vs hc_ref_sphere_decay.txt over 40 s:
/// RMS-relative error of the displacement z − z_eq ≤ 2 % (HydroChrono's own regression criterion)
/// at dt = 0.015 (the reference's step) and dt = 0.01 (the convolution then interpolates the
/// 0.015 s kernel: variable-dt path). The error is measured on the displacement, not on z, so
/// the −2 m offset does not hide anything.
#[test]
fn test_sphere_decay_matches_hydrochrono() {
    let Some(bem) = reference_file(
        "test_sphere_decay_matches_hydrochrono",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let Some(refp) = reference_file(
        "test_sphere_decay_matches_hydrochrono",
        "timeseries/sphere/hc_ref_sphere_decay.txt",
    ) else {
        return;
    };
    let reft = read_table(&refp);
    let (rt, rz): (Vec<f64>, Vec<f64>) = reft.iter().map(|r| (r[0], r[1] - Z_EQ)).unzip();
    for dt in [0.015, 0.01] {
        let rec = decay(&bem, dt, Coupling::Direct);
        let t = rec.column("time").unwrap();
        let z: Vec<f64> = rec
            .column("sphere.z")
            .unwrap()
            .iter()
            .map(|z| z - Z_EQ)
            .collect();
        let ours: Vec<f64> = rt.iter().map(|&x| interp(&t, &z, x)).collect();
        let e = rms_relative(&ours, &rz);
        eprintln!(
            "sphere decay dt = {dt}: RMS-relative error vs HydroChrono {:.3} % ({} Newton \
             iterations)",
            100.0 * e,
            rec.newton_iterations
        );
        assert!(e <= 0.02, "dt {dt}: {e}");
        assert!((z[0] - 1.0).abs() < 1e-12, "starts 1 m above equilibrium");
    }
}

/// Frequency-domain heave response of the sphere with a PTO damper c:
///   Z/a = X3(ω) / (K33 − ω²(m + A33(ω)) + iω(B33(ω) + c)).
fn rao(d: &BemData, omega: f64, c: f64) -> Complex64 {
    let (i, s) = d.omega_bracket(omega);
    let lin = |a: f64, b: f64| (1.0 - s) * a + s * b;
    let a33 = lin(d.added_mass[[i, 2, 2]], d.added_mass[[i + 1, 2, 2]]);
    let b33 = lin(
        d.radiation_damping[[i, 2, 2]],
        d.radiation_damping[[i + 1, 2, 2]],
    );
    let x3 = d.excitation[[2, 0, i]] * (1.0 - s) + d.excitation[[2, 0, i + 1]] * s;
    let k33 = d.bodies[0].k_hs[[2, 2]];
    x3 / Complex64::new(k33 - omega * omega * (MASS + a33), omega * (b33 + c))
}

/// IEA Task 10 regular-wave table (../shared/reference/README.md): amplitude, ω, PTO damping.
// The ω column is the table's published digits (2π/T rounded to 10 places), not π/k.
#[allow(clippy::approx_constant)]
const WAVES: [(f64, f64, f64); 10] = [
    (0.177, 2.094395102, 398736.034),
    (0.314, 1.570796327, 118149.758),
    (0.380, 1.427996661, 90080.857),
    (0.491, 1.256637061, 161048.558),
    (0.706, 1.047197551, 322292.419),
    (0.961, 0.897597901, 479668.979),
    (1.256, 0.785398163, 633979.761),
    (1.589, 0.698131701, 784083.286),
    (1.962, 0.628318531, 932117.647),
    (2.374, 0.571198664, 1077123.445),
];

/// Each regular wave: steady-state heave amplitude within 2 % of the frequency-domain response
/// from the same file (A(ω), B(ω), X(ω), K_hs, PTO damping) and within 2 % of HydroChrono's file.
/// Run 150 s (the slowest transient decays with τ = 2(m + A)/(B + c) < 10 s), fit over the last
/// 10 whole periods; HydroChrono's amplitude is fitted over its last 10 periods of 600 s.
#[test]
fn test_sphere_regular_waves_match_theory_and_hydrochrono() {
    let Some(bem) = reference_file("test_sphere_regular_waves", "bem/bemio/sphere_wamit.h5") else {
        return;
    };
    let d = BemData::read(&bem).unwrap();
    for (k, &(a, w, c)) in WAVES.iter().enumerate() {
        let mut cs = case(&format!("sphere_regular_{}.toml", k + 1), &bem);
        let period = 2.0 * std::f64::consts::PI / w;
        cs.case.simulation.duration = 150.0;
        let rec = run_in_memory(&cs).unwrap();
        let t = rec.column("time").unwrap();
        let z = rec.column("sphere.z").unwrap();
        let t0 = 150.0 - 10.0 * period;
        let (tt, zz): (Vec<f64>, Vec<f64>) = t
            .iter()
            .zip(&z)
            .filter(|(t, _)| **t >= t0)
            .map(|(a, b)| (*a, *b))
            .unzip();
        let (amp, _) = fit_harmonic(&tt, &zz, w);
        let theory = rao(&d, w, c).norm() * a;
        let Some(hp) = reference_file(
            "test_sphere_regular_waves",
            &format!("timeseries/sphere/hc_ref_sphere_reg_waves_{}.txt", k + 1),
        ) else {
            return;
        };
        let h = read_table(&hp);
        let h = &h[3..]; // the three header rows parse as numbers (wave #, amplitude, ω)
        let th0 = h.last().unwrap()[0] - 10.0 * period;
        let (ht, hz): (Vec<f64>, Vec<f64>) = h
            .iter()
            .filter(|r| r[0] >= th0)
            .map(|r| (r[0], r[1]))
            .unzip();
        let (hamp, _) = fit_harmonic(&ht, &hz, w);
        eprintln!(
            "wave {}: ours {amp:.5} m, theory {theory:.5} m ({:+.3} %), HydroChrono {hamp:.5} m \
             ({:+.3} %)",
            k + 1,
            100.0 * (amp / theory - 1.0),
            100.0 * (amp / hamp - 1.0)
        );
        assert!(
            (amp - theory).abs() <= 0.02 * theory,
            "wave {}: vs theory",
            k + 1
        );
        assert!(
            (amp - hamp).abs() <= 0.02 * hamp,
            "wave {}: vs HydroChrono",
            k + 1
        );
        // the PTO absorbs ½ c ω² |Z|² on average
        let p = rec.column("pto.power").unwrap();
        let pm: f64 = p
            .iter()
            .zip(&t)
            .filter(|(_, t)| **t >= t0)
            .map(|(p, _)| *p)
            .sum::<f64>()
            / tt.len() as f64;
        let pth = 0.5 * c * w * w * amp * amp;
        assert!(
            (pm - pth).abs() < 0.03 * pth,
            "wave {}: mean PTO power {pm} vs {pth}",
            k + 1
        );
    }
}

/// The spectral prediction of the heave standard deviation (m) in the irregular sea of
/// `test_sphere_irregular_heave_statistics` (Hs 2 m, Tp 12 s, PM, seed 1): σ² = Σ |RAO(ω_i)|²
/// a_i²/2 over the wave components.
fn spectral_heave_std(d: &BemData) -> f64 {
    let waves = hydrofmu::waves::WaveField::new(
        hydrofmu::waves::WaveSpec::irregular(
            hydrofmu::waves::Spectrum::PiersonMoskowitz,
            2.0,
            12.0,
            0.0,
            1,
        ),
        hydrofmu::waves::Ramp::none(),
        d.water_depth,
        d.g,
    )
    .unwrap();
    let var: f64 = waves
        .components()
        .iter()
        .map(|c| (rao(d, c.omega, 0.0).norm() * c.amplitude).powi(2) / 2.0)
        .sum();
    var.sqrt()
}

/// Irregular waves (Hs 2, Tp 12, PM, 1000 components, 60 s ramp): the standard deviation of heave
/// over one full repeat period of the component grid (1000 s, after the ramp and transients)
/// within 5 % of the spectral prediction σ² = Σ |RAO(ω_i)|² a_i²/2 (= ∫|RAO|² S dω). HydroChrono's
/// phases cannot be reproduced (std::mt19937), so only statistics compare; its std is printed.
#[test]
fn test_sphere_irregular_heave_statistics() {
    let Some(bem) = reference_file(
        "test_sphere_irregular_heave_statistics",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&bem).unwrap();
    let mut cs = case("sphere_irregular.toml", &bem);
    cs.case.simulation.duration = 1150.0;
    cs.case.simulation.dt = 0.02;
    let rec = run_in_memory(&cs).unwrap();
    let t = rec.column("time").unwrap();
    let z = rec.column("sphere.z").unwrap();
    let zs: Vec<f64> = t
        .iter()
        .zip(&z)
        .filter(|(t, _)| **t > 150.0 && **t <= 1150.0)
        .map(|(_, z)| *z)
        .collect();
    let mean = zs.iter().sum::<f64>() / zs.len() as f64;
    let std = (zs.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / zs.len() as f64).sqrt();
    let pred = spectral_heave_std(&d);
    let hc = reference_file(
        "test_sphere_irregular_heave_statistics",
        "timeseries/sphere/hc_ref_sphere_irreg_waves.txt",
    )
    .map(|p| {
        let r = read_table(&p);
        let v: Vec<f64> = r.iter().filter(|r| r[0] > 100.0).map(|r| r[1]).collect();
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    });
    eprintln!(
        "irregular: std(heave) {std:.4} m, spectral {pred:.4} m ({:+.2} %), HydroChrono (600 s, \
         other phases) {hc:?}",
        100.0 * (std / pred - 1.0)
    );
    assert!((std - pred).abs() <= 0.05 * pred);
    // the spectra of `<case>_spectra.png` (Welch, 8 half-overlapping Hann segments of 204.8 s):
    // η's gives Hs = 4 √(∫S df) within 5 % of the sea state's 2 m (1000 s of one seed), and the
    // heave's equals |RAO|² S_η over the wave band 0.05–0.15 Hz within 5 % (bin by bin the
    // transfer function, summed: the same record on both sides, so only leakage differs)
    let eta: Vec<f64> = t
        .iter()
        .zip(rec.column("eta").unwrap())
        .filter(|(t, _)| **t > 150.0 && **t <= 1150.0)
        .map(|(_, e)| e)
        .collect();
    let len = hydrofmu_host::spectra::segment_length(zs.len(), 4096);
    let (f, pe) = hydrofmu_host::spectra::welch_psd(&eta, 0.02, len).unwrap();
    let (_, pz) = hydrofmu_host::spectra::welch_psd(&zs, 0.02, len).unwrap();
    let df = f[1] - f[0];
    let hs = 4.0 * (pe.iter().sum::<f64>() * df).sqrt();
    let band: Vec<usize> = (0..f.len())
        .filter(|&k| f[k] >= 0.05 && f[k] <= 0.15)
        .collect();
    let heave: f64 = band.iter().map(|&k| pz[k]).sum();
    let transfer: f64 = band
        .iter()
        .map(|&k| rao(&d, 2.0 * std::f64::consts::PI * f[k], 0.0).norm_sqr() * pe[k])
        .sum();
    eprintln!(
        "spectra: Hs from the η PSD {hs:.4} m; heave PSD / |RAO|² S_η over 0.05–0.15 Hz {:.4}",
        heave / transfer
    );
    assert!((hs - 2.0).abs() <= 0.05 * 2.0, "Hs {hs}");
    assert!(
        (heave / transfer - 1.0).abs() <= 0.05,
        "heave {heave} vs |RAO|² S {transfer}"
    );
}

/// `coupling = "fmu"` (the packaged .fmu through the fmi crate) and `coupling = "direct"` give the
/// same decay to 1e-9 m: both follow the FMU call semantics with the same arithmetic.
#[test]
fn test_sphere_fmu_and_direct_agree() {
    let bem = project_root().join("resources/bem/sphere.h5");
    let a = decay(&bem, 0.01, Coupling::Direct);
    let b = decay(&bem, 0.01, Coupling::Fmu);
    let za = a.column("sphere.z").unwrap();
    let zb = b.column("sphere.z").unwrap();
    assert_eq!(za.len(), zb.len());
    let worst = za
        .iter()
        .zip(&zb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!("fmu vs direct: max |Δz| = {worst:.3e} m");
    assert!(worst <= 1e-9);
}

/// `coupling = "fmu"` with imported-elevation waves (it used to fail: the host passed the record's
/// path, the FMU reads only names inside its resources/): the host packages the record with the
/// coefficients, and the heave equals the direct coupling's to 1e-9 m over 100 s (both convolve
/// the same record with the same excitation IRF).
#[test]
fn test_sphere_fmu_imported_elevation_equals_direct() {
    let Some(bem) = reference_file(
        "test_sphere_fmu_imported_elevation_equals_direct",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let run = |coupling: Coupling| {
        let mut cs = case("sphere_elevation.toml", &bem);
        cs.case.simulation.duration = 100.0;
        cs.case.simulation.dt = 0.015;
        cs.case.hydro.as_mut().unwrap().coupling = coupling;
        run_in_memory(&cs).unwrap_or_else(|e| panic!("{coupling:?}: {e}"))
    };
    let (a, b) = (run(Coupling::Direct), run(Coupling::Fmu));
    let (za, zb) = (a.column("sphere.z").unwrap(), b.column("sphere.z").unwrap());
    assert_eq!(za.len(), zb.len());
    let swing = za.iter().fold(0.0f64, |m, z| m.max((z - Z_EQ).abs()));
    let worst = za
        .iter()
        .zip(&zb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "imported elevation, fmu vs direct: max |Δz| = {worst:.3e} m (heave up to {swing:.3} m)"
    );
    assert!(swing > 0.05, "the record moves the sphere");
    assert!(worst <= 1e-9);
}

/// Imported elevation (paper eq. 12): the sphere driven by HydroChrono's eta_import_timeseries.txt
/// (excitation = the record convolved with the file's excitation IRF) against linear superposition
/// in the frequency domain: z − z_eq = Σ Re{RAO(ω_i) a_i e^{i(ω_i t + φ_i)}} over the record's
/// FFT components. RMS-relative error of the heave displacement over 150–450 s (away from the
/// record's ends, where the periodic FFT and the ±62.5 s non-causal kernel disagree) ≤ 5 %.
#[test]
fn test_sphere_imported_elevation_matches_superposition() {
    let Some(bem) = reference_file(
        "test_sphere_imported_elevation",
        "bem/bemio/sphere_wamit.h5",
    ) else {
        return;
    };
    let d = BemData::read(&bem).unwrap();
    let mut cs = case("sphere_elevation.toml", &bem);
    cs.case.simulation.duration = 450.0;
    cs.case.simulation.dt = 0.015;
    let rec = run_in_memory(&cs).unwrap();
    let t = rec.column("time").unwrap();
    let z = rec.column("sphere.z").unwrap();
    let eta_file = hydrofmu_verification::reference_dir("test_sphere_imported_elevation")
        .unwrap()
        .join("timeseries/sphere/eta_import_timeseries.txt");
    let table = read_table(&eta_file);
    let (times, eta): (Vec<f64>, Vec<f64>) = table.iter().map(|r| (r[0], r[1])).unzip();
    let field = hydrofmu::waves::WaveField::new(
        hydrofmu::waves::WaveSpec::Elevation {
            times,
            eta,
            direction: 0.0,
        },
        hydrofmu::waves::Ramp::none(),
        d.water_depth,
        d.g,
    )
    .unwrap();
    let comps: Vec<(f64, Complex64)> = field
        .components()
        .iter()
        .filter(|c| c.amplitude > 0.0 && c.omega > 0.0)
        .map(|c| {
            (
                c.omega,
                rao(&d, c.omega, 0.0) * Complex64::from_polar(c.amplitude, c.phase),
            )
        })
        .collect();
    let (mut ours, mut pred) = (Vec::new(), Vec::new());
    for (k, (&tk, &zk)) in t.iter().zip(&z).enumerate() {
        if tk < 150.0 || k % 10 != 0 {
            continue;
        }
        ours.push(zk - Z_EQ);
        pred.push(
            comps
                .iter()
                .map(|(w, c)| (c * Complex64::from_polar(1.0, w * tk)).re)
                .sum::<f64>(),
        );
    }
    // the weight/buoyancy imbalance (746 N) offsets the mean by ≈ 1 mm; compare fluctuations
    let mo = ours.iter().sum::<f64>() / ours.len() as f64;
    let mp = pred.iter().sum::<f64>() / pred.len() as f64;
    let o: Vec<f64> = ours.iter().map(|x| x - mo).collect();
    let p: Vec<f64> = pred.iter().map(|x| x - mp).collect();
    let e = rms_relative(&o, &p);
    eprintln!(
        "imported elevation: RMS-relative error vs frequency-domain superposition {:.2} % (std \
         {:.4} m)",
        100.0 * e,
        (p.iter().map(|x| x * x).sum::<f64>() / p.len() as f64).sqrt()
    );
    assert!(e <= 0.05, "{e}");
}
