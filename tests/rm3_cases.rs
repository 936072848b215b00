//! RM3 two-body point absorber (float + spar/plate, PTO between them) cases of resources/cases/
//! run by the host: the float heave decay against WEC-Sim's and HydroChrono's records
//! (../shared/reference/timeseries/rm3), the regular wave against the coupled frequency-domain
//! two-body solution, and each body's excitation against its own BEM phase.
//!
//! BEM data: the WAMIT RM3 run WEC-Sim and OpenFAST use (../shared/reference/bem/wamit/rm3), the
//! data both references were computed from, and the project's own resources/bem/rm3.h5
//! (Capytaine 3.0.0, resources/bem/rm3.py).

use hydrofmu::bem::BemData;
use hydrofmu_host::case::LoadedCase;
use hydrofmu_host::run::run_in_memory;
use hydrofmu_verification::frequency_domain::{body_motion, response, rigid_mass};
use hydrofmu_verification::{
    fit_harmonic, interp, load_edited_case, read_table, reference_file, resource, rms_relative,
};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

// ../shared/reference/README.md, rm3/ (the masses 725 834 and 886 691 kg are ρV of the WAMIT
// run; the cases use mass = "equilibrium")
const I_FLOAT: [f64; 3] = [20_907_301.0, 21_306_090.66, 37_085_481.11];
const I_SPAR: [f64; 3] = [94_419_614.57, 94_407_091.24, 28_542_224.82];
const Z_FLOAT: f64 = -0.72;
const Z_SPAR: f64 = -21.29;
const PTO_DAMPING: f64 = 1.2e6;

fn case(name: &str, bem: &Path, dt: f64) -> LoadedCase {
    load_edited_case(name, |text| {
        text.replace(
            "bem = \"../bem/rm3.h5\"",
            &format!("bem = {:?}\nirf_dt = {dt}", bem.display().to_string()),
        )
        .replace("dt = 0.01\n", &format!("dt = {dt}\n"))
    })
}

fn bem_files(test: &str) -> Vec<(&'static str, PathBuf)> {
    let mut v = Vec::new();
    if let Some(p) = reference_file(test, "bem/wamit/rm3/rm3.out") {
        v.push(("WAMIT rm3.out", p));
    }
    let own = resource("bem/rm3.h5");
    assert!(
        own.exists(),
        "{} is committed with the project",
        own.display()
    );
    v.push(("own rm3.h5", own));
    v
}

/// RM3 float heave decay from +0.1 m, no PTO (resources/cases/rm3_decay.toml), against
/// HydroChrono (hc_ref_rm3_decay.txt, 40 s, dt 0.01) and WEC-Sim (wecsim_rm3_decay.txt, 300 s,
/// dt 0.06); RMS-relative error of the displacements z − z_eq.
/// Bounds: vs HydroChrono float ≤ 2 % (its criterion), spar ≤ 3 % (the spar moves only 6 mm, so
/// the same absolute error is a larger relative one); vs WEC-Sim float ≤ 3 %, spar ≤ 8 %: the two
/// references differ from each other by 2.2 % (float) and 7.1 % (spar) over their common 40 s,
/// and WEC-Sim's 0.06 s step is the coarsest. Own Capytaine data (other mesh than WAMIT's, mass =
/// "equilibrium"): float ≤ 2 %, spar ≤ 10 % vs HydroChrono's 40 s (measured 0.74 % and 6.5 %);
/// over WEC-Sim's 300 s the spar is not compared: once the float has settled, the spar's residual
/// 6 mm → 0 slow oscillation (37 s period) is dominated by the 0.1 mm the references' spar sinks
/// (it is 3 kg heavier than ρV), which the equilibrium mass removes.
#[test]
fn test_rm3_decay_matches_wecsim_and_hydrochrono() {
    let t = "test_rm3_decay_matches_wecsim_and_hydrochrono";
    let Some(hc) = reference_file(t, "timeseries/rm3/hc_ref_rm3_decay.txt") else {
        return;
    };
    let Some(ws) = reference_file(t, "timeseries/rm3/wecsim_rm3_decay.txt") else {
        return;
    };
    let (hc, ws) = (read_table(&hc), read_table(&ws));
    for (label, bem) in bem_files(t) {
        let mut c = case("rm3_decay.toml", &bem, 0.01);
        if label.starts_with("WAMIT") {
            // the references' own masses (ρV of the WAMIT run to 3e-6; the 3 kg the spar is
            // heavier than ρV moves it by 0.1 mm — 2 % of its 6 mm decay — so they matter here)
            use hydrofmu_host::case::Mass;
            c.case.bodies[0].mass = Some(Mass::Value(725_834.0));
            c.case.bodies[1].mass = Some(Mass::Value(886_691.0));
        }
        c.case.simulation.duration = 300.0;
        let rec = run_in_memory(&c).unwrap();
        let time = rec.column("time").unwrap();
        let fz = rec.column("float.z").unwrap();
        let sz = rec.column("spar.z").unwrap();
        assert!((fz[0] - (Z_FLOAT + 0.1)).abs() < 1e-12);
        let err = |rows: &[Vec<f64>], col: usize, ours: &[f64], eq: f64| {
            let (a, b): (Vec<f64>, Vec<f64>) = rows
                .iter()
                .filter(|r| r[0] <= 300.0)
                .map(|r| (interp(&time, ours, r[0]) - eq, r[col] - eq))
                .unzip();
            rms_relative(&a, &b)
        };
        let (hf, hs) = (err(&hc, 1, &fz, Z_FLOAT), err(&hc, 2, &sz, Z_SPAR));
        let (wf, wsp) = (err(&ws, 1, &fz, Z_FLOAT), err(&ws, 2, &sz, Z_SPAR));
        eprintln!(
            "RM3 decay, {label}: RMS-relative vs HydroChrono (40 s) float {:.2} %, spar {:.2} %; \
             vs WEC-Sim (300 s) float {:.2} %, spar {:.2} %",
            100.0 * hf,
            100.0 * hs,
            100.0 * wf,
            100.0 * wsp
        );
        if label.starts_with("WAMIT") {
            assert!(
                hf <= 0.02 && hs <= 0.03,
                "{label} vs HydroChrono: float {hf}, spar {hs}"
            );
            assert!(
                wf <= 0.03 && wsp <= 0.08,
                "{label} vs WEC-Sim: float {wf}, spar {wsp}"
            );
        } else {
            assert!(
                hf <= 0.02 && hs <= 0.10,
                "{label} vs HydroChrono: float {hf}, spar {hs}"
            );
        }
    }
}

/// `rm3_model`'s (G, K, C_q, M): the 12×2 map from q to the two bodies' dofs, the 2×2
/// generalized stiffness and damping, and the two bodies' 6×6 mass matrices.
type Rm3Model = (
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<[[f64; 6]; 6]>,
);

/// The joint kinematics of the RM3 cases linearized: q = [spar heave z_s, float stroke s]; the
/// spar slides along z on the ground, the float along z on the spar: float heave = z_s + s,
/// spar heave = z_s, every other dof 0. Generalized PTO damping c on s. (No geometric stiffness:
/// nothing rotates.)
fn rm3_model(d: &BemData) -> Rm3Model {
    let mut g = vec![vec![0.0; 2]; 12];
    g[8][0] = 1.0;
    g[2][0] = 1.0;
    g[2][1] = 1.0;
    let k = vec![vec![0.0; 2]; 2];
    let mut c = vec![vec![0.0; 2]; 2];
    c[1][1] = PTO_DAMPING;
    // the cases' masses are "equilibrium" = ρV
    let m = |b: usize| d.rho * d.bodies[b].disp_vol;
    (
        g,
        k,
        c,
        vec![rigid_mass(m(0), I_FLOAT), rigid_mass(m(1), I_SPAR)],
    )
}

/// The regular wave's ω (rad/s) and amplitude a (m) of case `c`.
fn regular_wave(c: &LoadedCase) -> (f64, f64) {
    let w = &c.case.waves;
    (2.0 * PI / w.period.unwrap(), 0.5 * w.height.unwrap())
}

/// Runs the regular-wave case `c`: the float's and the spar's heave amplitudes (least squares
/// at ω) and the mean PTO power over the last 10 periods.
fn regular_response(c: &LoadedCase) -> (f64, f64, f64) {
    let (omega, _) = regular_wave(c);
    let rec = run_in_memory(c).unwrap();
    let time = rec.column("time").unwrap();
    let from = time.last().unwrap() - 10.0 * 2.0 * PI / omega;
    let sel: Vec<usize> = (0..time.len()).filter(|&i| time[i] >= from).collect();
    let fit = |col: &str| {
        let y = rec.column(col).unwrap();
        let (tt, yy): (Vec<f64>, Vec<f64>) = sel.iter().map(|&i| (time[i], y[i])).unzip();
        fit_harmonic(&tt, &yy, omega).0
    };
    let p = rec.column("pto.power").unwrap();
    let pm = sel.iter().map(|&i| p[i]).sum::<f64>() / sel.len() as f64;
    (fit("float.z"), fit("spar.z"), pm)
}

/// RM3 in the regular wave of resources/cases/rm3_regular.toml (H 2.5 m, T 8 s, 100 s ramp, PTO
/// 1.2e6 N·s/m): float and spar heave amplitudes and the mean PTO power (least squares / mean over
/// the last 10 periods of 400 s) within 2 % of the coupled frequency-domain solution: the 12×12
/// two-body system (full A(ω), B(ω) with the float–spar blocks, K_hs, X) reduced to the joint
/// coordinates (`rm3_model`), with the PTO; P = ½cω²|ŝ|²a².
#[test]
fn test_rm3_regular_wave_matches_two_body_frequency_domain() {
    let t = "test_rm3_regular_wave_matches_two_body_frequency_domain";
    for (label, bem) in bem_files(t) {
        let c = case("rm3_regular.toml", &bem, 0.02);
        let (omega, a) = regular_wave(&c);
        let (af, asp, pm) = regular_response(&c);
        let d = BemData::read(&bem).unwrap();
        let (g, k, cq, m) = rm3_model(&d);
        let q = response(&d, omega, 0, &m, &g, &k, &cq);
        let x = body_motion(&g, &q);
        let (ff, fs) = (a * x[2].norm(), a * x[8].norm());
        let pth = 0.5 * PTO_DAMPING * omega * omega * (a * q[1].norm()).powi(2);
        eprintln!(
            "RM3 regular wave, {label}: float heave {af:.4} m (FD {ff:.4}, {:+.2} %), spar heave \
             {asp:.4} m (FD {fs:.4}, {:+.2} %), \
             mean PTO power {:.1} kW (FD {:.1} kW, {:+.2} %)",
            100.0 * (af / ff - 1.0),
            100.0 * (asp / fs - 1.0),
            pm.abs() / 1e3,
            pth / 1e3,
            100.0 * (pm.abs() / pth - 1.0)
        );
        assert!((af / ff - 1.0).abs() <= 0.02, "{label}: float {af} vs {ff}");
        assert!(
            (asp / fs - 1.0).abs() <= 0.02,
            "{label}: spar {asp} vs {fs}"
        );
        assert!(
            (pm.abs() / pth - 1.0).abs() <= 0.02,
            "{label}: power {pm} vs {pth}"
        );
    }
}

/// `[hydro] body_to_body = false` (WEC-Sim's default `simu.b2b = 0`) in the RM3 regular wave,
/// own rm3.h5: float and spar heave amplitudes and the mean PTO power within 2 % of the
/// two-body frequency-domain solution with the float–spar radiation blocks of A(ω), B(ω) zeroed
/// ([`BemData::without_body_interaction`]), the excitation kept. The test discriminates: the
/// interacting solution differs from the isolated one by more than 4 % in the spar's heave
/// (asserted), so a switch that did nothing would fail it.
#[test]
fn test_rm3_regular_wave_without_body_interaction() {
    let bem = resource("bem/rm3.h5");
    let c = load_edited_case("rm3_regular.toml", |text| {
        text.replace(
            "bem = \"../bem/rm3.h5\"",
            &format!(
                "bem = {:?}\nirf_dt = 0.02\nbody_to_body = false",
                bem.display().to_string()
            ),
        )
        .replace("dt = 0.01\n", "dt = 0.02\n")
    });
    let (omega, a) = regular_wave(&c);
    let (af, asp, pm) = regular_response(&c);
    let full = BemData::read(&bem).unwrap();
    let mut iso = full.clone();
    assert!(iso.without_body_interaction());
    let fd = |d: &BemData| {
        let (g, k, cq, m) = rm3_model(d);
        let q = response(d, omega, 0, &m, &g, &k, &cq);
        let x = body_motion(&g, &q);
        let pth = 0.5 * PTO_DAMPING * omega * omega * (a * q[1].norm()).powi(2);
        (a * x[2].norm(), a * x[8].norm(), pth)
    };
    let (ff, fs, pth) = fd(&iso);
    let (_, fs_full, p_full) = fd(&full);
    eprintln!(
        "RM3 regular wave, body_to_body = false: float heave {af:.4} m (FD {ff:.4}, {:+.2} %), \
         spar heave {asp:.4} m (FD {fs:.4}, {:+.2} %; with interaction {fs_full:.4}), mean PTO \
         power {:.1} kW (FD {:.1} kW, {:+.2} %; with interaction {:.1} kW)",
        100.0 * (af / ff - 1.0),
        100.0 * (asp / fs - 1.0),
        pm.abs() / 1e3,
        pth / 1e3,
        100.0 * (pm.abs() / pth - 1.0),
        p_full / 1e3
    );
    assert!(
        (fs_full / fs - 1.0).abs() > 0.04,
        "discriminates: {fs_full} vs {fs}"
    );
    assert!((af / ff - 1.0).abs() <= 0.02, "float {af} vs {ff}");
    assert!((asp / fs - 1.0).abs() <= 0.02, "spar {asp} vs {fs}");
    assert!((pm.abs() / pth - 1.0).abs() <= 0.02, "power {pm} vs {pth}");
}

/// Each body's excitation uses its own phase: in the RM3 regular wave the heave excitation on the
/// float and on the spar (columns float.F_exc[3], spar.F_exc[3], after the ramp) equal
/// Re{X_b,3(ω) a e^{iωt}} with body b's own X — amplitude within 0.5 %, phase within 0.01 rad.
/// The two phases differ by more than 0.5 rad at T = 8 s, so a host that used body 1's phase for
/// every body (HydroChrono's multi-body bug) fails here.
#[test]
fn test_rm3_excitation_uses_each_bodys_own_phase() {
    let t = "test_rm3_excitation_uses_each_bodys_own_phase";
    let Some(bem) = reference_file(t, "bem/wamit/rm3/rm3.out") else {
        return;
    };
    let mut c = case("rm3_regular.toml", &bem, 0.02);
    c.case.simulation.duration = 140.0;
    let omega = 2.0 * PI / c.case.waves.period.unwrap();
    let a = 0.5 * c.case.waves.height.unwrap();
    let rec = run_in_memory(&c).unwrap();
    let time = rec.column("time").unwrap();
    let d = BemData::read(&bem).unwrap();
    let (_, _, x) = hydrofmu_verification::frequency_domain::coefficients(&d, omega, 0);
    let mut phases = Vec::new();
    for (b, name) in [(0usize, "float"), (1, "spar")] {
        let f = rec.column(&format!("{name}.F_exc[3]")).unwrap();
        let (tt, ff): (Vec<f64>, Vec<f64>) = time
            .iter()
            .zip(&f)
            .filter(|(t, _)| **t >= 100.0)
            .map(|(t, f)| (*t, *f))
            .unzip();
        let (amp, ph) = fit_harmonic(&tt, &ff, omega);
        let xb = x[6 * b + 2];
        let dph = (ph - xb.arg() + PI).rem_euclid(2.0 * PI) - PI;
        eprintln!(
            "{name}: heave excitation {amp:.4e} N, phase {ph:.4} rad; BEM |X|a {:.4e} N, phase \
             {:.4} rad",
            xb.norm() * a,
            xb.arg()
        );
        assert!(
            (amp / (xb.norm() * a) - 1.0).abs() < 0.005,
            "{name}: amplitude {amp} vs {}",
            xb.norm() * a
        );
        assert!(
            dph.abs() < 0.01,
            "{name}: phase {ph} vs its own BEM phase {}",
            xb.arg()
        );
        phases.push(xb.arg());
    }
    let sep = ((phases[1] - phases[0] + PI).rem_euclid(2.0 * PI) - PI).abs();
    assert!(
        sep > 0.5,
        "the float's and the spar's excitation phases must differ for this test to discriminate: \
         {sep}"
    );
}

/// RM3 in the irregular sea state of resources/cases/rm3_irregular.toml (Hs 2.5 m, Tp 8 s,
/// JONSWAP γ 3.3, PTO 1.2e6 N·s/m): the standard deviation of the float's and the spar's heave
/// over one repeat period of the component grid (1000 s, after the 100 s ramp and 50 s of
/// transients) within 2 % of the spectral prediction σ² = Σ |x̂_b(ω_i)|² a_i²/2 of the two-body
/// frequency-domain solution over the run's own components; the mean PTO power within 2 % of
/// Σ ½cω_i²|ŝ_i|²a_i². (2 %: over one repeat period the cross terms of the components cancel up to
/// the ramp and the transient at the window's start; measured 0.03 %.)
#[test]
fn test_rm3_irregular_statistics_match_frequency_domain() {
    let t = "test_rm3_irregular_statistics_match_frequency_domain";
    let Some(bem) = reference_file(t, "bem/wamit/rm3/rm3.out") else {
        return;
    };
    let mut c = case("rm3_irregular.toml", &bem, 0.02);
    c.case.simulation.duration = 1150.0;
    let rec = run_in_memory(&c).unwrap();
    let time = rec.column("time").unwrap();
    let sel: Vec<usize> = (0..time.len())
        .filter(|&i| time[i] > 150.0 && time[i] <= 1150.0)
        .collect();
    let std = |col: &str| {
        let y = rec.column(col).unwrap();
        let m = sel.iter().map(|&i| y[i]).sum::<f64>() / sel.len() as f64;
        (sel.iter().map(|&i| (y[i] - m).powi(2)).sum::<f64>() / sel.len() as f64).sqrt()
    };
    let p = rec.column("pto.power").unwrap();
    let pm = sel.iter().map(|&i| p[i]).sum::<f64>() / sel.len() as f64;
    let d = BemData::read(&bem).unwrap();
    let (g, k, cq, m) = rm3_model(&d);
    let w = &c.case.waves;
    let spec = hydrofmu::waves::WaveSpec::irregular(
        hydrofmu::waves::Spectrum::Jonswap {
            gamma: w.gamma.unwrap(),
        },
        w.hs.unwrap(),
        w.tp.unwrap(),
        0.0,
        w.seed.unwrap(),
    );
    let field =
        hydrofmu::waves::WaveField::new(spec, hydrofmu::waves::Ramp::none(), d.water_depth, d.g)
            .unwrap();
    let (mut vf, mut vs, mut pw) = (0.0, 0.0, 0.0);
    for comp in field.components() {
        let q = response(&d, comp.omega, 0, &m, &g, &k, &cq);
        let x = body_motion(&g, &q);
        vf += (x[2].norm() * comp.amplitude).powi(2) / 2.0;
        vs += (x[8].norm() * comp.amplitude).powi(2) / 2.0;
        pw += 0.5 * PTO_DAMPING * (comp.omega * q[1].norm() * comp.amplitude).powi(2);
    }
    let (sf, ss) = (std("float.z"), std("spar.z"));
    eprintln!(
        "RM3 irregular: std float heave {sf:.4} m (spectral {:.4}, {:+.2} %), spar {ss:.4} m \
         (spectral {:.4}, {:+.2} %), \
         mean PTO power {:.1} kW (spectral {:.1} kW, {:+.2} %)",
        vf.sqrt(),
        100.0 * (sf / vf.sqrt() - 1.0),
        vs.sqrt(),
        100.0 * (ss / vs.sqrt() - 1.0),
        pm.abs() / 1e3,
        pw / 1e3,
        100.0 * (pm.abs() / pw - 1.0)
    );
    assert!((sf / vf.sqrt() - 1.0).abs() <= 0.02 && (ss / vs.sqrt() - 1.0).abs() <= 0.02);
    assert!((pm.abs() / pw - 1.0).abs() <= 0.02);
}
