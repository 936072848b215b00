//! F3OF (floating base + fore and aft flaps, 200 m water, ρ 1025) decay tests DT1–DT3 of
//! resources/cases/ against the NumWEC/WEC3 code comparison (InWave, ProteusDS, WaveDyn, WEC-Sim:
//! ../shared/reference/timeseries/f3of/numwec) and HydroChrono's records (hc_ref_f3of_*.txt).
//!
//! No F3OF coefficient file is in the reference folder, so every run uses the project's own
//! resources/bem/f3of.h5 (Capytaine 3.0.0, resources/bem/f3of.py); the codes each used their own
//! BEM data. So the tests measure the spread between the codes and assert that this project falls
//! inside it, rather than a 2 % match to one of them.
//!
//! Setups (see the case files): NumWEC DT1/DT2 free the base in surge, heave and pitch with the
//! flaps locked; HydroChrono's DT1 lets the base surge only and its DT2 pitch only (about the base
//! CG), flaps locked; DT3 holds the base fixed in both. The HydroChrono comparisons rerun the cases
//! with HydroChrono's constraints.

use hydrofmu_host::case::{load, JointKind, LoadedCase};
use hydrofmu_host::run::{run_in_memory, Recording};
use hydrofmu_verification::{
    interp, project_root, read_table, reference_dir, resource, rms_relative,
};
use std::path::Path;

const CODES: [&str; 4] = ["INW", "PDS", "WDN", "WSM"];

fn case(name: &str) -> LoadedCase {
    let bem = resource("bem/f3of.h5");
    assert!(
        bem.exists(),
        "{} is committed with the project",
        bem.display()
    );
    load(&project_root().join("resources/cases").join(name)).unwrap()
}

/// A NumWEC record (t, y) of `code` for `what` (e.g. "DT1_SURGE"); None when the file is absent.
fn numwec(dir: &Path, code: &str, what: &str) -> Option<(Vec<f64>, Vec<f64>)> {
    let p = dir.join(format!("{code}/DT1-3/{code}_F3OF_{what}.dat"));
    if !p.exists() {
        return None;
    }
    Some(
        read_table(&p)
            .iter()
            .filter(|r| r.len() >= 2)
            .map(|r| (r[0], r[1]))
            .unzip(),
    )
}

/// Mean zero-up-crossing period over the first `n` cycles.
fn period(t: &[f64], y: &[f64], n: usize) -> f64 {
    let m = y.iter().sum::<f64>() / y.len() as f64;
    let z: Vec<f64> = (1..y.len())
        .filter(|&i| y[i - 1] - m <= 0.0 && y[i] - m > 0.0)
        .map(|i| t[i - 1] + (m - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]))
        .collect();
    assert!(z.len() > n, "fewer than {n} cycles");
    (z[n] - z[0]) / n as f64
}

/// Spread of the codes and where `ours` lies: each series on the grid 0…`until` (step 0.1 s), the
/// mean of the codes, every code's RMS-relative distance to that mean, and ours. Returns (largest
/// code distance, ours).
fn spread(
    label: &str,
    codes: &[(&str, Vec<f64>, Vec<f64>)],
    ours: (&[f64], &[f64]),
    until: f64,
) -> (f64, f64) {
    let grid: Vec<f64> = (0..=(until / 0.1).round() as usize)
        .map(|i| i as f64 * 0.1)
        .collect();
    let on = |t: &[f64], y: &[f64]| grid.iter().map(|&x| interp(t, y, x)).collect::<Vec<f64>>();
    let series: Vec<Vec<f64>> = codes.iter().map(|(_, t, y)| on(t, y)).collect();
    let mean: Vec<f64> = (0..grid.len())
        .map(|i| series.iter().map(|s| s[i]).sum::<f64>() / series.len() as f64)
        .collect();
    let mut worst: f64 = 0.0;
    let mut line = String::new();
    for ((name, _, _), s) in codes.iter().zip(&series) {
        let e = rms_relative(s, &mean);
        worst = worst.max(e);
        line += &format!(" {name} {:.1} %", 100.0 * e);
    }
    let e = rms_relative(&on(ours.0, ours.1), &mean);
    eprintln!(
        "{label}: RMS-relative distance to the codes' mean over {until} s:{line}; HydroFMU {:.1} %",
        100.0 * e
    );
    (worst, e)
}

fn columns(rec: &Recording, col: &str, scale: f64) -> (Vec<f64>, Vec<f64>) {
    (
        rec.column("time").unwrap(),
        rec.column(col).unwrap().iter().map(|v| v * scale).collect(),
    )
}

/// HydroChrono's record: column `k` (1 base surge, 2 base pitch, 3 fore flap, 4 aft flap).
fn hydrochrono(file: &str, k: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let p = reference_dir("f3of hydrochrono")?
        .join("timeseries/f3of")
        .join(file);
    Some(read_table(&p).iter().map(|r| (r[0], r[k])).unzip())
}

/// Replaces the base's planar joint by HydroChrono's single-dof joint (`kind` along/about `axis`
/// through the base CG).
fn hydrochrono_base(c: &mut LoadedCase, kind: JointKind, axis: [f64; 3]) {
    let j = c
        .case
        .joints
        .iter_mut()
        .find(|j| j.body2 == "base")
        .unwrap();
    j.kind = kind;
    j.axis = Some(axis);
    j.point = Some([0.0, 0.0, -9.0]);
}

/// DT1, base surge decay from 5 m (NumWEC setup: base planar, flaps locked, surge mooring 1e5 N/m):
/// the surge period within the codes' range (46.2–47.9 s) widened by 2 %, and the RMS-relative
/// distance of our surge record to the codes' mean over 500 s no larger than 1.5× the largest
/// code's (so this project lies inside the spread).
#[test]

fn test_f3of_dt1_surge_decay_inside_numwec_spread() {
    let Some(dir) = reference_dir("test_f3of_dt1_surge_decay_inside_numwec_spread")
        .map(|d| d.join("timeseries/f3of/numwec"))
    else {
        return;
    };
    let rec = run_in_memory(&case("f3of_dt1.toml")).unwrap();
    let (t, x) = columns(&rec, "base.x", 1.0);
    assert!((x[0] - 5.0).abs() < 1e-12);
    let codes: Vec<(&str, Vec<f64>, Vec<f64>)> = CODES
        .iter()
        .filter_map(|c| numwec(&dir, c, "DT1_SURGE").map(|(t, y)| (*c, t, y)))
        .collect();
    let periods: Vec<f64> = codes.iter().map(|(_, t, y)| period(t, y, 4)).collect();
    let ours = period(&t, &x, 4);
    let (lo, hi) = (
        periods.iter().cloned().fold(f64::MAX, f64::min),
        periods.iter().cloned().fold(f64::MIN, f64::max),
    );
    eprintln!("DT1 surge period: codes {periods:.2?} s, HydroFMU {ours:.2} s");
    assert!(
        ours >= 0.98 * lo && ours <= 1.02 * hi,
        "surge period {ours} outside the codes' {lo}–{hi}"
    );
    let (worst, e) = spread("DT1 base surge", &codes, (&t, &x), 500.0);
    assert!(e <= 1.5 * worst, "{e} vs the codes' spread {worst}");
}

/// DT2, base pitch decay from 10° (NumWEC setup): pitch period within the codes' range widened
/// by 2 %, RMS-relative distance to the codes' mean over 100 s (the pitch decays in ~60 s) no
/// larger than 1.5× the largest code's.
#[test]
fn test_f3of_dt2_pitch_decay_inside_numwec_spread() {
    let Some(dir) = reference_dir("test_f3of_dt2_pitch_decay_inside_numwec_spread")
        .map(|d| d.join("timeseries/f3of/numwec"))
    else {
        return;
    };
    let rec = run_in_memory(&case("f3of_dt2.toml")).unwrap();
    let (t, p) = columns(&rec, "base.ry", 180.0 / std::f64::consts::PI);
    assert!((p[0] - 10.0).abs() < 1e-9);
    let codes: Vec<(&str, Vec<f64>, Vec<f64>)> = CODES
        .iter()
        .filter_map(|c| numwec(&dir, c, "DT2_PITCH").map(|(t, y)| (*c, t, y)))
        .collect();
    let periods: Vec<f64> = codes.iter().map(|(_, t, y)| period(t, y, 3)).collect();
    let ours = period(&t, &p, 3);
    let (lo, hi) = (
        periods.iter().cloned().fold(f64::MAX, f64::min),
        periods.iter().cloned().fold(f64::MIN, f64::max),
    );
    eprintln!("DT2 pitch period: codes {periods:.2?} s, HydroFMU {ours:.2} s");
    assert!(
        ours >= 0.98 * lo && ours <= 1.02 * hi,
        "pitch period {ours} outside the codes' {lo}–{hi}"
    );
    let (worst, e) = spread("DT2 base pitch", &codes, (&t, &p), 100.0);
    assert!(e <= 1.5 * worst, "{e} vs the codes' spread {worst}");
}

/// First extremum of `y` after `t0` with |y| above `floor`: (time, value).
fn first_peak(t: &[f64], y: &[f64], t0: f64, floor: f64) -> (f64, f64) {
    (1..y.len() - 1)
        .find(|&i| t[i] > t0 && y[i].abs() > floor && (y[i] - y[i - 1]) * (y[i + 1] - y[i]) <= 0.0)
        .map(|i| (t[i], y[i]))
        .expect("no peak")
}

/// DT3, fore flap released from 10° with the base fixed: the aft flap, at rest at t = 0, moves
/// (its largest swing > 1°: only the radiation coupling blocks K_23(t), A∞_23 can move it) and its
/// first significant peak (|θ| > 0.5°) lies inside the envelope of InWave, ProteusDS and WaveDyn —
/// time within their range ± 10 %, amplitude within their range ± 25 % (the codes' own BEM data
/// differ by that much: their largest aft-flap swings are 5.7–14.8°), and the largest swing no more
/// than 1.25× the codes' largest (a free decay must not grow). WEC-Sim's aft flap record is
/// identically zero (the flap was locked or not written) and its fore flap grows without bound, so
/// it is left out. The fore flap's period within the three codes' range ± 3 %.
#[test]

fn test_f3of_dt3_aft_flap_moves_inside_numwec_envelope() {
    let Some(dir) = reference_dir("test_f3of_dt3_aft_flap_moves_inside_numwec_envelope")
        .map(|d| d.join("timeseries/f3of/numwec"))
    else {
        return;
    };
    let rec = run_in_memory(&case("f3of_dt3.toml")).unwrap();
    let deg = 180.0 / std::f64::consts::PI;
    let (t, fore) = columns(&rec, "flap_fore.ry", deg);
    let (_, aft) = columns(&rec, "flap_aft.ry", deg);
    assert!((fore[0] - 10.0).abs() < 1e-9 && aft[0] == 0.0);
    let swing = aft.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (tp, ap) = first_peak(&t, &aft, 0.0, 0.5);
    let tf = period(&t, &fore, 3);
    let mut env = (f64::MAX, f64::MIN, f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut env_swing: f64 = 0.0;
    for code in ["INW", "PDS", "WDN"] {
        let (ct, ca) = numwec(&dir, code, "DT3_FLAP2").unwrap();
        let (cf_t, cf) = numwec(&dir, code, "DT3_FLAP1").unwrap();
        let (pt, pa) = first_peak(&ct, &ca, 0.0, 0.5);
        let pf = period(&cf_t, &cf, 3);
        eprintln!(
            "DT3 {code}: aft flap first peak {pa:+.2}° at {pt:.1} s, largest swing {:.2}°; fore \
             flap period {pf:.2} s",
            ca.iter().fold(0.0f64, |m, v| m.max(v.abs()))
        );
        env = (
            env.0.min(pt),
            env.1.max(pt),
            env.2.min(pa.abs()),
            env.3.max(pa.abs()),
            env.4.min(pf),
            env.5.max(pf),
        );
        env_swing = env_swing.max(ca.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    }
    eprintln!(
        "DT3 HydroFMU: aft flap first peak {ap:+.2}° at {tp:.1} s, largest swing {swing:.2}°; fore \
         flap period {tf:.2} s"
    );
    if let (Some((ht, hf)), Some((_, ha))) = (
        hydrochrono("hc_ref_f3of_dt3_flap_pitch.txt", 3),
        hydrochrono("hc_ref_f3of_dt3_flap_pitch.txt", 4),
    ) {
        let ha: Vec<f64> = ha.iter().map(|v| v * deg).collect();
        let hf: Vec<f64> = hf.iter().map(|v| v * deg).collect();
        let (hpt, hpa) = first_peak(&ht, &ha, 0.0, 0.5);
        eprintln!(
            "DT3 HydroChrono: aft flap first peak {hpa:+.2}° at {hpt:.1} s; fore flap period {:.2} \
             s",
            period(&ht, &hf, 3)
        );
    }
    assert!(
        swing > 1.0,
        "the aft flap must move through the interaction blocks: {swing}°"
    );
    assert!(
        swing <= 1.25 * env_swing,
        "aft flap largest swing {swing}° above the codes' largest {env_swing}° (+25 %): the free \
         decay must not grow"
    );
    assert!(
        tp >= 0.9 * env.0 && tp <= 1.1 * env.1,
        "aft flap first peak at {tp} s outside {:.1}–{:.1} s",
        env.0,
        env.1
    );
    assert!(
        ap.abs() >= 0.75 * env.2 && ap.abs() <= 1.25 * env.3,
        "aft flap first peak {ap}° outside {:.2}–{:.2}°",
        env.2,
        env.3
    );
    assert!(
        tf >= 0.97 * env.4 && tf <= 1.03 * env.5,
        "fore flap period {tf} outside {:.2}–{:.2}",
        env.4,
        env.5
    );
}

/// The three decays with HydroChrono's constraints (DT1 base surge only, DT2 base pitch only about
/// its CG, DT3 as the case) against HydroChrono's records: period within 3 % and RMS-relative
/// error over the first 1.5 periods ≤ 15 % (HydroChrono ran its own f3of.h5, which is not
/// available; the NumWEC codes' periods spread by 3.5 % and their DT1 records by 34–88 % RMS over
/// 500 s; measured 10.3 % for DT1). The 300 s RMS, where a 1–2 % period difference
/// has accumulated over 6–40 periods, is printed.
#[test]

fn test_f3of_decays_vs_hydrochrono() {
    if reference_dir("test_f3of_decays_vs_hydrochrono").is_none() {
        return;
    }
    let deg = 1.0;
    let mut c1 = case("f3of_dt1.toml");
    hydrochrono_base(&mut c1, JointKind::Prismatic, [1.0, 0.0, 0.0]);
    let mut c2 = case("f3of_dt2.toml");
    hydrochrono_base(&mut c2, JointKind::Revolute, [0.0, 1.0, 0.0]);
    let c3 = case("f3of_dt3.toml");
    for (label, c, file, k, col) in [
        (
            "DT1 base surge",
            c1,
            "hc_ref_f3of_dt1_surge.txt",
            1,
            "base.x",
        ),
        (
            "DT2 base pitch",
            c2,
            "hc_ref_f3of_dt2_pitch.txt",
            2,
            "base.ry",
        ),
        (
            "DT3 fore flap",
            c3.clone(),
            "hc_ref_f3of_dt3_flap_pitch.txt",
            3,
            "flap_fore.ry",
        ),
    ] {
        let mut c = c;
        c.case.simulation.duration = 300.0;
        let rec = run_in_memory(&c).unwrap();
        let (t, y) = columns(&rec, col, deg);
        let (ht, hy) = hydrochrono(file, k).unwrap();
        let ours: Vec<f64> = ht.iter().map(|&x| interp(&t, &y, x)).collect();
        let e = rms_relative(&ours, &hy);
        let (tp, th) = (period(&t, &y, 3), period(&ht, &hy, 3));
        // first 1.5 periods: before a period difference has shifted the phase
        let n1 = ht.partition_point(|x| *x <= 1.5 * th);
        let e1 = rms_relative(&ours[..n1], &hy[..n1]);
        eprintln!(
            "{label} vs HydroChrono: RMS-relative {:.1} % (first 1.5 periods), {:.1} % (300 s); \
             period ours {tp:.2} s, HydroChrono {th:.2} s",
            100.0 * e1,
            100.0 * e
        );
        assert!(
            (tp / th - 1.0).abs() <= 0.03,
            "{label}: period {tp} vs {th}"
        );
        assert!(e1 <= 0.15, "{label}: {e1}");
    }
}

/// The build warns when the kernel it will convolve is cut before it has decayed: the F3OF with a
/// 50 s kernel (the one whose DT3 decay grew to 90°) gets the warning naming `irf_duration`; the
/// shipped case with its 300 s kernel does not.
#[test]
fn test_f3of_undecayed_kernel_is_reported() {
    let mut c = case("f3of_dt3.toml");
    let dir = std::env::temp_dir();
    let w = hydrofmu_host::run::build(&c, &dir).unwrap().warnings;
    assert!(!w.iter().any(|w| w.contains("has not decayed")), "{w:?}");
    c.case.hydro.as_mut().unwrap().irf_duration = Some(50.0);
    let w = hydrofmu_host::run::build(&c, &dir).unwrap().warnings;
    assert!(
        w.iter()
            .any(|w| w.contains("has not decayed by t = 50 s") && w.contains("irf_duration")),
        "{w:?}"
    );
}
