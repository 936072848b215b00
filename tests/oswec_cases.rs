//! OSWEC (flap hinged to a fixed base, 10.9 m water) cases of resources/cases/ run by the host:
//! the 10° pitch decay against WEC-Sim's and HydroChrono's records
//! (../shared/reference/timeseries/oswec), and the 16 regular waves of HydroChrono's OSWEC set
//! against the frequency-domain response of the hinged flap from the same BEM file.
//!
//! BEM data: WEC-Sim and HydroChrono ran a WAMIT file that is not in the reference folder. The
//! closest coefficients here are Capytaine's (bem/capytaine/oswec, Capytaine 2.3.1) and the
//! project's own resources/bem/oswec.h5 (Capytaine 3.0.0, resources/bem/oswec.py). The test
//! tolerances say what that difference costs.

use hydrofmu::bem::irf::{IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use hydrofmu_host::case::LoadedCase;
use hydrofmu_host::run::run_in_memory;
use hydrofmu_verification::frequency_domain::{response, response_of_kernel, rigid_mass};
use hydrofmu_verification::{
    fit_harmonic, interp, load_edited_case, read_table, reference_file, resource, rms_relative,
};
use std::path::{Path, PathBuf};

const MASS: f64 = 127_000.0; // kg, flap (../shared/reference/README.md, oswec/)
const I_PITCH: f64 = 1.85e6; // kg·m², about the CG
const Z_CG: f64 = -3.9;
const Z_HINGE: f64 = -8.9;

/// Loads `resources/cases/<name>` with `bem` replaced and `dt` (and the IRF step) set.
fn case(name: &str, bem: &Path, dt: f64) -> LoadedCase {
    load_edited_case(name, |text| {
        text.replace(
            "bem = \"../bem/oswec.h5\"",
            &format!("bem = {:?}\nirf_dt = {dt}", bem.display().to_string()),
        )
        .replace("dt = 0.01\n", &format!("dt = {dt}\n"))
    })
}

/// The BEM files to run: the reference Capytaine file and the project's own (when generated).
fn bem_files(test: &str) -> Vec<(&'static str, PathBuf)> {
    let mut v = Vec::new();
    if let Some(p) = reference_file(test, "bem/capytaine/oswec/oswec_hydrodynamics.nc") {
        v.push(("reference Capytaine 2.3.1", p));
    }
    let own = resource("bem/oswec.h5");
    assert!(
        own.exists(),
        "{} is committed with the project",
        own.display()
    );
    v.push(("own oswec.h5", own));
    v
}

fn zero_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&i| y[i - 1] > 0.0 && y[i] <= 0.0)
        .map(|i| t[i - 1] - y[i - 1] * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))
        .collect()
}

fn positive_peaks(y: &[f64]) -> Vec<f64> {
    (1..y.len() - 1)
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1] && y[i] > 0.0)
        .map(|i| y[i])
        .collect()
}

/// Flap rotation about the hinge as one generalized coordinate θ: the flap's CG moves by
/// θ(z_cg − z_hinge) in surge, so G = [z_cg − z_h, 0, 0, 0, 1, 0] for the flap and 0 for the
/// fixed base. Geometric stiffness of the net buoyancy (ρgV − mg) acting at the CG, 5 m above
/// the hinge: K_geo = (ρgV − mg)(z_cg − z_h) (restoring for a buoyant flap).
fn hinge_model(d: &BemData) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = 6 * d.bodies.len();
    let mut g = vec![vec![0.0]; n];
    g[0][0] = Z_CG - Z_HINGE;
    g[4][0] = 1.0;
    let k_geo = (d.rho * d.g * d.bodies[0].disp_vol - MASS * d.g) * (Z_CG - Z_HINGE);
    (g, vec![vec![k_geo]])
}

fn masses(d: &BemData) -> Vec<[[f64; 6]; 6]> {
    let mut m = vec![[[0.0; 6]; 6]; d.bodies.len()];
    m[0] = rigid_mass(MASS, [I_PITCH; 3]);
    m
}

/// Undamped natural frequency of the hinged flap: the root of
///   Re Z(ω) = Gᵀ K_hs G + K_geo − ω² Gᵀ(M + A(ω))G,
/// by bisection (decreasing through the root).
fn natural_frequency(d: &BemData) -> f64 {
    let (g, kq) = hinge_model(d);
    let m = masses(d);
    let k = hydrofmu_verification::frequency_domain::hydrostatic_stiffness(d);
    let re_z = |w: f64| {
        let (a, _, _) = hydrofmu_verification::frequency_domain::coefficients(d, w, 0);
        let mut z = kq[0][0];
        for r in 0..6 {
            for c in 0..6 {
                z += g[r][0] * (k[r][c] - w * w * (m[0][r][c] + a[r][c])) * g[c][0];
            }
        }
        z
    };
    let (mut lo, mut hi) = (0.2, 0.5);
    assert!(
        re_z(lo) > 0.0 && re_z(hi) < 0.0,
        "natural frequency of the flap outside 0.2–0.5 rad/s"
    );
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if re_z(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// OSWEC 10° pitch decay about the hinge (resources/cases/oswec_decay.toml) against WEC-Sim
/// (wecsim_oswec_decay.txt, dt 0.1) and HydroChrono (hc_ref_oswec_decay.txt, dt 0.03).
///
/// What is asserted, and why these bounds:
/// - the small-amplitude decay period (cycles 14–20) equals the frequency-domain natural period of
///   the hinged flap from the same BEM file within 0.3 % (the host's hinge dynamics, A∞ + K(t)
///   and hydrostatics are right);
/// - the period is within 1 % of WEC-Sim's and HydroChrono's (19.21–19.32 s over the first six
///   cycles; they agree with each other to 0.01 %): the BEM files differ — WEC-Sim's WAMIT data
///   is not available — and the natural period follows the pitch added mass;
/// - the successive-peak ratio (the damping) within 3 % of WEC-Sim's;
/// - RMS-relative error over the first two periods (40 s) ≤ 4 %: the 2 % HydroChrono criterion
///   cannot be held over 400 s with other BEM data, because a 0.4 % period difference alone
///   shifts the phase by 0.08 cycles after 20 periods. The 400 s figure is printed.
#[test]
fn test_oswec_decay_matches_wecsim_and_hydrochrono() {
    let t = "test_oswec_decay_matches_wecsim_and_hydrochrono";
    let Some(ws) = reference_file(t, "timeseries/oswec/wecsim_oswec_decay.txt") else {
        return;
    };
    let Some(hc) = reference_file(t, "timeseries/oswec/hc_ref_oswec_decay.txt") else {
        return;
    };
    let ws = read_table(&ws);
    let hc = read_table(&hc);
    let (wt, wy): (Vec<f64>, Vec<f64>) = ws.iter().map(|r| (r[0], r[1])).unzip();
    let (ht, hy): (Vec<f64>, Vec<f64>) = hc.iter().map(|r| (r[0], r[1])).unzip();
    // over the first six cycles (10° → 5°, where the references are compared) and over cycles
    // 14–20 (< 2.5°: the small-amplitude limit the linear frequency domain describes — the
    // hinge's exact geometry lengthens the period by ~0.5 % as the swing decays)
    let cycles = |t: &[f64], y: &[f64], a: usize, b: usize| {
        let z = zero_crossings(t, y);
        (z[b] - z[a]) / (b - a) as f64
    };
    let period = |t: &[f64], y: &[f64]| cycles(t, y, 0, 6);
    let peak_ratio = |y: &[f64]| {
        let p = positive_peaks(y);
        (p[5] / p[0]).powf(1.0 / 5.0)
    };
    let (tw, th) = (period(&wt, &wy), period(&ht, &hy));
    let rw = peak_ratio(&wy);
    eprintln!("WEC-Sim: period {tw:.3} s, peak ratio {rw:.4}; HydroChrono: period {th:.3} s");
    for (label, bem) in bem_files(t) {
        let rec = run_in_memory(&case("oswec_decay.toml", &bem, 0.02)).unwrap();
        let time = rec.column("time").unwrap();
        let ry = rec.column("flap.ry").unwrap();
        assert!((ry[0] - 10f64.to_radians()).abs() < 1e-12, "starts at 10°");
        let d = BemData::read(&bem).unwrap();
        let tn = 2.0 * std::f64::consts::PI / natural_frequency(&d);
        let tp = period(&time, &ry);
        let tl = cycles(&time, &ry, 14, 20);
        let rp = peak_ratio(&ry);
        let window = |reft: &[f64], refy: &[f64], until: f64| {
            let (a, b): (Vec<f64>, Vec<f64>) = reft
                .iter()
                .zip(refy)
                .filter(|(x, _)| **x <= until)
                .map(|(x, y)| (interp(&time, &ry, *x), *y))
                .unzip();
            rms_relative(&a, &b)
        };
        let (e40w, e40h, e400w, e400h) = (
            window(&wt, &wy, 40.0),
            window(&ht, &hy, 40.0),
            window(&wt, &wy, 400.0),
            window(&ht, &hy, 400.0),
        );
        eprintln!(
            "OSWEC decay, {label}: period {tp:.3} s, {tl:.3} s in cycles 14-20 (frequency domain \
             {tn:.3} s), peak ratio {rp:.4}; RMS-relative vs WEC-Sim \
             {:.2} % (40 s) {:.1} % (400 s), vs HydroChrono {:.2} % (40 s) {:.1} % (400 s)",
            100.0 * e40w,
            100.0 * e400w,
            100.0 * e40h,
            100.0 * e400h
        );
        assert!(
            (tl / tn - 1.0).abs() < 0.003,
            "{label}: small-amplitude decay period {tl} vs frequency-domain {tn}"
        );
        assert!(
            (tp / tw - 1.0).abs() < 0.01 && (tp / th - 1.0).abs() < 0.01,
            "{label}: period {tp} vs WEC-Sim {tw}, HydroChrono {th}"
        );
        assert!(
            (rp / rw - 1.0).abs() < 0.03,
            "{label}: peak ratio {rp} vs WEC-Sim {rw}"
        );
        assert!(e40w <= 0.04 && e40h <= 0.04, "{label}: {e40w} {e40h}");
    }
}

/// Steady-state pitch amplitude |θ| of regular wave `i` (resources/cases/oswec_regular_{i}.toml)
/// with the wave height multiplied by `scale`: least squares over the last 10 periods of the
/// 1000 s run (the free transient decays by 0.89 per period near resonance: < 1e-3 of it is left).
/// Returns (ω, a, |θ|).
fn regular_amplitude(bem: &Path, i: usize, dt: f64, scale: f64) -> (f64, f64, f64) {
    let mut c = case(&format!("oswec_regular_{i}.toml"), bem, dt);
    let omega = 2.0 * std::f64::consts::PI / c.case.waves.period.unwrap();
    let h = c.case.waves.height.as_mut().unwrap();
    *h *= scale;
    let a = 0.5 * *h;
    let rec = run_in_memory(&c).unwrap();
    let time = rec.column("time").unwrap();
    let ry = rec.column("flap.ry").unwrap();
    let from = time.last().unwrap() - 10.0 * 2.0 * std::f64::consts::PI / omega;
    let (tt, yy): (Vec<f64>, Vec<f64>) = time
        .iter()
        .zip(&ry)
        .filter(|(x, _)| **x >= from)
        .map(|(x, y)| (*x, *y))
        .unzip();
    (omega, a, fit_harmonic(&tt, &yy, omega).0)
}

/// Runs the 16 waves on two threads; returns (wave, ω, a, |θ|) sorted by wave.
fn all_waves(bem: &Path, dt: f64, scale: f64) -> Vec<(usize, f64, f64, f64)> {
    std::thread::scope(|s| {
        let hs: Vec<_> = (0..2)
            .map(|part| {
                s.spawn(move || {
                    (1..=16usize)
                        .filter(|i| i % 2 == part)
                        .map(|i| {
                            let (w, a, amp) = regular_amplitude(bem, i, dt, scale);
                            (i, w, a, amp)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let mut all: Vec<_> = hs.into_iter().flat_map(|h| h.join().unwrap()).collect();
        all.sort_by_key(|r| r.0);
        all
    })
}

/// The 16 periods of HydroChrono's OSWEC set (ω 1.5708 … 0.2618 rad/s, no PTO): the steady-state
/// pitch response per metre of wave amplitude |Θ|/a of each run against linear frequency-domain
/// theory for the hinged flap (see `hinge_model`), |Θ|/a = |Gᵀ X| / |Z(ω)|:
/// - within 2 % of the frequency-domain response of the time-domain model itself (Z with the
///   A(ω), B(ω) of A∞ and the kernel K(t) the run convolves, `radiation_of_kernel`), at every
///   period: this checks the integrator, the convolution, the hinge and the excitation;
/// - within 2 % of the response with the BEM file's own A(ω), B(ω) where the response is not
///   resonant (|Θ|/a below 4 rad/m), within 5 % near resonance (waves 9–13). Near the undamped
///   flap's resonance (damping ratio ~0.02) the response changes by ~25 % per 1 % of frequency,
///   so the 0.1 % by which A∞ + K(t) (B truncated at the file's last frequency, K at its length)
///   shifts the natural frequency from the file's A(ω) is magnified into a few percent.
///
/// Linear theory is checked in the linear regime: the runs use 1 % of the reference height
/// (a = 1e-4 m). At the reference amplitude 0.01 m the flap swings up to 9° near resonance, where
/// the host's exact geometry (buoyancy lever ∝ cos θ, CG lifting) detunes it: that response is
/// compared with HydroChrono's in `test_oswec_regular_waves_vs_hydrochrono`. dt = 0.05 s (≥ 80
/// steps per period).
#[test]
fn test_oswec_regular_waves_match_frequency_domain() {
    let t = "test_oswec_regular_waves_match_frequency_domain";
    for (label, bem) in bem_files(t) {
        let d = BemData::read(&bem).unwrap();
        let (g, kq) = hinge_model(&d);
        let m = masses(&d);
        // the kernel the runs convolve: irf_dt = 0.05, the file's IRF length or 20 s
        let duration = d
            .radiation_irf
            .as_ref()
            .map(|k| *k.t.last().unwrap())
            .unwrap_or(IrfOptions::default().radiation_duration);
        let irf = RadiationIrf::compute(
            &d,
            &IrfOptions {
                radiation_dt: 0.05,
                radiation_duration: duration,
                ..IrfOptions::default()
            },
        );
        eprintln!(
            "OSWEC regular waves (a = 1e-4 m), {label}:\n  wave  ω (rad/s)  |θ|/a ours (rad/m)  FD \
             of the model   error   FD of the file's A, B   error"
        );
        let (mut worst_k, mut worst_f): (f64, f64) = (0.0, 0.0);
        for (i, omega, a, amp) in all_waves(&bem, 0.05, 0.01) {
            let fk = response_of_kernel(&d, &irf, omega, 0, &m, &g, &kq, &[vec![0.0]])[0].norm();
            let ff = response(&d, omega, 0, &m, &g, &kq, &[vec![0.0]])[0].norm();
            let (ek, ef) = (amp / a / fk - 1.0, amp / a / ff - 1.0);
            worst_k = worst_k.max(ek.abs());
            worst_f = worst_f.max(ef.abs());
            eprintln!(
                "  {i:>4}  {omega:.4}     {:>10.5}        {fk:>10.5}    {:+6.2} %     \
                 {ff:>10.5}          {:+6.2} %",
                amp / a,
                100.0 * ek,
                100.0 * ef
            );
            assert!(
                ek.abs() <= 0.02,
                "{label} wave {i}: |θ|/a {} vs the model's frequency domain {fk}",
                amp / a
            );
            let bound = if ff < 4.0 { 0.02 } else { 0.05 };
            assert!(
                ef.abs() <= bound,
                "{label} wave {i}: |θ|/a {} vs the file's frequency domain {ff}",
                amp / a
            );
        }
        eprintln!(
            "  worst |error|: {:.2} % (model), {:.2} % (file)",
            100.0 * worst_k,
            100.0 * worst_f
        );
    }
}

/// The same 16 waves at HydroChrono's amplitude (0.01 m) with the project's own coefficients,
/// against hc_ref_oswec_reg_waves_{1..16}.txt (same 10-period fit on HydroChrono's last 10
/// periods). Printed per wave with the linear frequency-domain value; asserted within 25 %: away
/// from resonance the two agree to ~1 %, near it (waves 8–13, T 18–20 s) the response of the
/// undamped flap depends steeply on the natural period, which the BEM files put 0.4–1 % apart
/// (WAMIT for HydroChrono; see the decay test).
#[test]
fn test_oswec_regular_waves_vs_hydrochrono() {
    let t = "test_oswec_regular_waves_vs_hydrochrono";
    let Some(dir) = reference_file(t, "timeseries/oswec") else {
        return;
    };
    let (label, bem) = bem_files(t).pop().unwrap();
    let d = BemData::read(&bem).unwrap();
    let (g, kq) = hinge_model(&d);
    let m = masses(&d);
    eprintln!(
        "OSWEC regular waves (a = 0.01 m), {label}:\n  wave  ω (rad/s)  |θ| ours (rad)  linear \
         theory  HydroChrono  ours/HC"
    );
    for (i, omega, a, amp) in all_waves(&bem, 0.05, 1.0) {
        let rows = read_table(&dir.join(format!("hc_ref_oswec_reg_waves_{i}.txt")));
        let rows: Vec<&Vec<f64>> = rows.iter().filter(|r| r.len() >= 2).collect();
        let from = rows.last().unwrap()[0] - 10.0 * 2.0 * std::f64::consts::PI / omega;
        let (tt, yy): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .filter(|r| r[0] >= from)
            .map(|r| (r[0], r[1]))
            .unzip();
        let hc = fit_harmonic(&tt, &yy, omega).0;
        let fd = a * response(&d, omega, 0, &m, &g, &kq, &[vec![0.0]])[0].norm();
        eprintln!(
            "  {i:>4}  {omega:.4}     {amp:.5}        {fd:.5}       {hc:.5}      {:.3}",
            amp / hc
        );
        assert!(
            (amp / hc - 1.0).abs() < 0.25,
            "{label} wave {i}: ours {amp} vs HydroChrono {hc}"
        );
    }
}
