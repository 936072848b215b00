//! The moored OC4 DeepCwind semi-submersible of resources/cases/oc4_{surge,pitch}_decay.toml:
//! three ANCF catenary chains (50 elements each, seabed, Morison) on the rigid platform with its
//! BEM hydrodynamics and Morison drag members, in one implicit solve.
//!
//! References and what they check:
//! - the static pretension of each line against the closed-form elastic catenary of its ends at
//!   the moored equilibrium (Irvine 1981; `hydrofmu_host::fea::catenary`): 0.5 %;
//! - each decay's natural period against the frequency-domain theory of the same model: the
//!   surge–pitch pair of (M + A(ω)) q̈ + (K_hs + K_moor) q = 0 with A(ω) of the coefficient file
//!   and K_moor the mooring stiffness of `hydrofmu static` (which the time domain must
//!   reproduce; 2 %, the amplitude dependence of a catenary mooring over a 3 m decay);
//! - the NREL decays of ../shared/reference/timeseries/deepcwind (NREL_LC_42 surge,
//!   NREL_LC_46 pitch; FAST): the pitch period within 3 % (measured 0.1 %). The surge period is
//!   5 % longer than NREL's: the coefficient file's surge added mass at the surge frequency is
//!   8.6e6 kg (its A∞ 6.4e6 kg), and that is right for the OC4 geometry — the project's own
//!   Capytaine run (resources/bem/oc4.h5, tests/oc4_coefficients.rs) gives 8.50e6 kg with the
//!   same rise above A∞, and this case run on it has a period of 114.0 s (113.95 s here). With
//!   A∞ in its place the theory gives NREL's 108 s: NREL's run had less surge added mass at low
//!   frequency, for a reason its inputs in the reference folder do not show (its radiation
//!   memory settings). The peaks' decay, set by the viscous drag, is printed: the
//!   HydroDyn OC4 Morison members give the surge less and the pitch more damping than NREL's
//!   run had (its drag model is not in the reference folder).
//!
//! Runs in the test profile (opt-level 1): 300 s of surge, 120 s of pitch.

use hydrofmu::bem::BemData;
use hydrofmu_host::run::run_in_memory;
use hydrofmu_verification::{load_edited_case, read_table, reference_file};
use num_complex::Complex64;

/// The case with `${HYDRO_REFERENCE_DIR}` resolved and `duration` replaced.
fn case(name: &str, reference: &std::path::Path, duration: f64) -> hydrofmu_host::case::LoadedCase {
    load_edited_case(name, |t| {
        t.replace("${HYDRO_REFERENCE_DIR}", &reference.display().to_string())
            .replace("duration = 1000.0", &format!("duration = {duration}"))
    })
}

/// Times of the downward zero crossings of y − mean (linear interpolation).
fn crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&i| y[i - 1] > 0.0 && y[i] <= 0.0)
        .map(|i| t[i - 1] - y[i - 1] * (t[i] - t[i - 1]) / (y[i] - y[i - 1]))
        .collect()
}

/// Mean period of the record from its downward crossings about `eq`, and the extrema between
/// crossings (|peak| in order).
fn period_and_peaks(t: &[f64], y: &[f64], eq: f64) -> (f64, Vec<f64>) {
    let d: Vec<f64> = y.iter().map(|v| v - eq).collect();
    let c = crossings(t, &d);
    let period = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    let mut peaks = Vec::new();
    let mut best = 0.0f64;
    for i in 1..d.len() {
        if d[i].signum() != d[i - 1].signum() && best != 0.0 {
            peaks.push(best.abs());
            best = 0.0;
        }
        if d[i].abs() > best.abs() {
            best = d[i];
        }
    }
    (period, peaks)
}

/// The surge–pitch natural periods of the linear model about the CG: ω² (M + A(ω)) x = K x for
/// x = (surge, pitch), A(ω) interpolated in the file's table (ρ and reference point as the case
/// sets them), iterated to a fixed point ω = ω(A(ω)) for each mode.
fn theory_periods(bem: &BemData, mass: f64, i_yy: f64, k_moor: &[[f64; 6]; 6]) -> [f64; 2] {
    let k = [
        [k_moor[0][0], k_moor[0][4]],
        [k_moor[4][0], bem.bodies[0].k_hs[[4, 4]] + k_moor[4][4]],
    ];
    let mut out = [0.0; 2];
    for (mode, w0) in [(0usize, 0.06f64), (1, 0.2)] {
        let mut w = w0;
        for _ in 0..50 {
            let (i, s) = bem.omega_bracket(w);
            let a = |r: usize, c: usize| {
                bem.added_mass[[i, r, c]] * (1.0 - s) + bem.added_mass[[i + 1, r, c]] * s
            };
            let m = [[mass + a(0, 0), a(0, 4)], [a(4, 0), i_yy + a(4, 4)]];
            // det(K − λ M) = 0 → a λ² + b λ + c = 0
            let qa = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let qb =
                -(k[0][0] * m[1][1] + k[1][1] * m[0][0] - k[0][1] * m[1][0] - k[1][0] * m[0][1]);
            let qc = k[0][0] * k[1][1] - k[0][1] * k[1][0];
            let root = Complex64::new(qb * qb - 4.0 * qa * qc, 0.0).sqrt().re;
            let lam = [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)];
            w = lam[mode].sqrt();
        }
        out[mode] = 2.0 * std::f64::consts::PI / w;
    }
    out
}

/// The moored equilibrium (`hydrofmu static`) of the surge case: each line's fairlead tension
/// equals the elastic catenary of its ends there, and the mooring stiffness it reports.
fn equilibrium(
    test: &str,
) -> Option<(
    hydrofmu_host::statics_report::StaticSummary,
    std::path::PathBuf,
)> {
    let r = hydrofmu_verification::reference_dir(test)?;
    let c = case("oc4_surge_decay.toml", &r, 1000.0);
    let out = std::env::temp_dir().join(format!("hydrofmu-oc4-{}", std::process::id()));
    Some((
        hydrofmu_host::statics_report::static_case(&c, &out).unwrap(),
        r,
    ))
}

/// The platform's lines at the moored equilibrium against Irvine's elastic catenary of the same
/// ends (anchor on the seabed, fairlead where the platform floats): fairlead tension within
/// 0.5 %; lines 1 and 3 (symmetric) equal.
#[test]
fn test_oc4_static_pretension_against_the_catenary() {
    let Some((s, _)) = equilibrium("test_oc4_static_pretension_against_the_catenary") else {
        return;
    };
    let (m, d, ea) = (113.35, 0.0766, 7.536e8);
    let w = (m - 1025.0 * std::f64::consts::PI * d * d / 4.0) * 9.81;
    let c = s.bodies[0].1;
    // fairlead 2 at (−40.868, 0, −14) on the platform, anchor (−837.6, 0, −200); the platform
    // rests at (x, y, z) with no rotation (checked)
    assert!(
        c[3].abs() < 1e-6 && c[4].abs() < 1e-6 && c[5].abs() < 1e-6,
        "{c:?}"
    );
    let dz = c[2] - (-7.53);
    let fair = [-40.868 + c[0], c[1], -14.0 + dz];
    let x = 837.6 - 40.868 - c[0];
    let cat =
        hydrofmu_host::fea::catenary::Catenary::solve(x, fair[2] + 200.0, 835.35, w, ea, true)
            .unwrap();
    let l2 = &s.lines[1];
    let e = (l2.tension_b - cat.fairlead_tension()).abs() / cat.fairlead_tension();
    eprintln!(
        "OC4 equilibrium: platform CG {c:?}; line 2 fairlead tension {:.0} N vs catenary {:.0} N \
         ({:.3} %); lines 1/3 {:.0}/{:.0} N",
        l2.tension_b,
        cat.fairlead_tension(),
        100.0 * e,
        s.lines[0].tension_b,
        s.lines[2].tension_b
    );
    assert!(e < 5e-3, "{e}");
    assert!((s.lines[0].tension_b - s.lines[2].tension_b).abs() < 1e-6 * s.lines[0].tension_b);
    let k = s.stiffness[0].1;
    eprintln!(
        "mooring stiffness: K11 {:.4e} N/m, K33 {:.4e} N/m, K55 {:.4e} N·m/rad, K66 {:.4e} N·m/rad",
        k[0][0], k[2][2], k[4][4], k[5][5]
    );
    assert!(
        k[0][0] > 0.0
            && k[2][2] > 0.0
            && k[4][4] > 0.0
            && k[5][5] > 0.0
            && (k[0][0] - k[1][1]).abs() < 1e-3 * k[0][0]
    );
}

/// Runs `name` for `duration` s and returns (time, the column `col` scaled by `scale`).
fn decay(
    name: &str,
    r: &std::path::Path,
    duration: f64,
    col: &str,
    scale: f64,
) -> (Vec<f64>, Vec<f64>) {
    let rec = run_in_memory(&case(name, r, duration)).unwrap();
    (
        rec.column("time").unwrap(),
        rec.column(col).unwrap().iter().map(|v| v * scale).collect(),
    )
}

/// The coefficient file as the case uses it: ρ 1025, about the CG at z = −7.53.
fn case_bem(r: &std::path::Path) -> BemData {
    let mut b = BemData::read(r.join("bem/bemio/deepcwind_oc4.h5"))
        .unwrap()
        .with_density(1025.0)
        .unwrap();
    b.bodies[0].disp_vol = 13917.0;
    b.move_reference_point(0, [0.0, 0.0, -7.53]).unwrap();
    b
}

#[test]
fn test_oc4_pitch_decay() {
    let test = "test_oc4_pitch_decay";
    let Some((s, r)) = equilibrium(test) else {
        return;
    };
    let nrel = read_table(&reference_file(test, "timeseries/deepcwind/NREL_LC_46.txt").unwrap());
    let (t, pitch) = decay(
        "oc4_pitch_decay.toml",
        &r,
        120.0,
        "platform.ry",
        180.0 / std::f64::consts::PI,
    );
    let (period, peaks) = period_and_peaks(&t, &pitch, 0.0);
    let (nt, np): (Vec<f64>, Vec<f64>) = nrel
        .iter()
        .filter(|row| row[0] <= 120.0)
        .map(|row| (row[0], row[5]))
        .unzip();
    let (nrel_period, nrel_peaks) = period_and_peaks(&nt, &np, 0.0);
    let theory = theory_periods(&case_bem(&r), 1.419625e7, 1.2851e10, &s.stiffness[0].1)[1];
    eprintln!(
        "OC4 pitch: period {period:.2} s, theory {theory:.2} s, NREL {nrel_period:.2} s; peaks \
         (deg) {:?} vs NREL {:?}",
        &peaks[..5.min(peaks.len())],
        &nrel_peaks[..5]
    );
    assert!(
        (period - theory).abs() / theory < 0.02,
        "time domain {period} vs theory {theory}"
    );
    assert!(
        (period - nrel_period).abs() / nrel_period < 0.03,
        "period {period} vs NREL {nrel_period}"
    );
    assert!(
        peaks.len() >= 5 && peaks.windows(2).all(|w| w[1] < w[0]),
        "a decaying oscillation: {peaks:?}"
    );
}

#[test]
fn test_oc4_surge_decay() {
    let test = "test_oc4_surge_decay";
    let Some((s, r)) = equilibrium(test) else {
        return;
    };
    let nrel = read_table(&reference_file(test, "timeseries/deepcwind/NREL_LC_42.txt").unwrap());
    let (t, x) = decay("oc4_surge_decay.toml", &r, 300.0, "platform.x", 1.0);
    let eq = s.bodies[0].1[0];
    let (period, peaks) = period_and_peaks(&t, &x, eq);
    let (nt, nx): (Vec<f64>, Vec<f64>) = nrel
        .iter()
        .filter(|row| row[0] <= 300.0)
        .map(|row| (row[0], row[1]))
        .unzip();
    let (nrel_period, nrel_peaks) = period_and_peaks(&nt, &nx, 0.0);
    let bem = case_bem(&r);
    let theory = theory_periods(&bem, 1.419625e7, 1.2851e10, &s.stiffness[0].1)[0];
    let k11 = s.stiffness[0].1[0][0];
    let with_ainf =
        2.0 * std::f64::consts::PI * ((1.419625e7 + bem.added_mass_inf[[0, 0]]) / k11).sqrt();
    eprintln!(
        "OC4 surge: period {period:.2} s, theory {theory:.2} s (with A∞ alone {with_ainf:.2} s), \
         NREL {nrel_period:.2} s; peaks (m) {:?} vs NREL {:?}",
        &peaks[..5.min(peaks.len())],
        &nrel_peaks[..5]
    );
    assert!(
        (period - theory).abs() / theory < 0.02,
        "time domain {period} vs theory {theory}"
    );
    // the coefficient file's low-frequency surge added mass (module docs): NREL's period is that
    // of A∞ in its place
    assert!(
        (with_ainf - nrel_period).abs() / nrel_period < 0.02,
        "{with_ainf} vs NREL {nrel_period}"
    );
    assert!(
        (period - nrel_period).abs() / nrel_period < 0.06,
        "period {period} vs NREL {nrel_period}"
    );
    assert!(
        peaks.len() >= 5 && peaks.windows(2).all(|w| w[1] < w[0]),
        "a decaying oscillation: {peaks:?}"
    );
}
