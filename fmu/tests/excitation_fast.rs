//! The fast irregular-excitation path (phasor recurrence, `fmu/src/forces/excitation.rs`) equals
//! the direct sum of eq. 18 within 1e-9 relative over a 3-hour record at dt 0.01 (1.08 M steps)
//! with a step-size change — the issue's criterion ("results identical to the direct sum within
//! 1e-9 relative"; relative to each dof's peak force, since a zero crossing has no relative error).
//! Data: the project's own sphere (`resources/bem/sphere.h5`) and, when `$HYDRO_REFERENCE_DIR` is
//! set, the two-body RM3 WAMIT run (`bem/wamit/rm3/rm3.out`, 12 dof).

use hydrofmu::bem::BemData;
use hydrofmu::forces::Excitation;
use hydrofmu::waves::{Ramp, Spectrum, WaveField, WaveSpec};
use std::path::{Path, PathBuf};

fn files() -> Vec<PathBuf> {
    let mut v = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/sphere.h5")];
    match std::env::var_os("HYDRO_REFERENCE_DIR") {
        Some(d) => v.push(PathBuf::from(d).join("bem/wamit/rm3/rm3.out")),
        None => eprintln!("HYDRO_REFERENCE_DIR not set: RM3 case skipped"),
    }
    v
}

/// Each body at its CG lowered by 0.3 m and rolled by 0.01 rad: the positions (6 per body)
/// both tests evaluate the excitation at.
fn offset_positions(bem: &BemData) -> Vec<f64> {
    (0..bem.n_bodies())
        .flat_map(|b| {
            let c = bem.bodies[b].cg;
            [c[0], c[1], c[2] - 0.3, 0.01, 0.0, 0.0]
        })
        .collect()
}

/// Asserts |fast − direct| ≤ 1e-9 of the peak for every dof and η (the last entry, n = η) with a
/// nonzero peak, and returns the largest of those ratios.
fn worst_relative(path: &Path, peak: &[f64], worst: &[f64]) -> f64 {
    let n = peak.len() - 1;
    let mut rel_max: f64 = 0.0;
    for i in 0..=n {
        if peak[i] > 0.0 {
            let rel = worst[i] / peak[i];
            rel_max = rel_max.max(rel);
            assert!(
                rel <= 1e-9,
                "{}: dof {} (n = η): fast − direct = {:e}, peak {:e}, relative {rel:e}",
                path.display(),
                i + 1,
                worst[i],
                peak[i]
            );
        }
    }
    rel_max
}

/// The excitation at (t, q) by `force_tabulated` or by `force_direct`, `n` entries.
fn evaluate(
    e: &mut Excitation,
    waves: &WaveField,
    n: usize,
    t: f64,
    q: &[f64],
    tabulated: bool,
) -> Vec<f64> {
    let mut out = vec![0.0; n];
    if tabulated {
        e.force_tabulated(waves, t, q, &mut out);
    } else {
        e.force_direct(waves, t, q, &mut out);
    }
    out
}

/// Asserts tabulated − direct ≤ 1e-9 of each dof's peak and prints the worst ratio.
fn assert_within_peak(path: &Path, peak: &[f64], worst: &[f64]) {
    let n = peak.len();
    for i in 0..n {
        assert!(
            worst[i] <= 1e-9 * peak[i].max(1e-300),
            "{}: dof {i}: {:.3e} of the peak",
            path.display(),
            worst[i] / peak[i]
        );
    }
    eprintln!(
        "{}: tabulated vs direct, worst {:.2e} of the peak",
        path.display(),
        (0..n)
            .filter(|&i| peak[i] > 0.0)
            .map(|i| worst[i] / peak[i])
            .fold(0.0, f64::max)
    );
}

/// Fast vs direct over 3 h: every step is evaluated with the fast path (so the recurrence runs
/// all 1.08 M steps), and compared with the direct sum at every step of the first 3000, of the
/// 2000 after the step change (0.01 → 0.02 s at 5400 s, back to 0.01 at 7200 s) and at every
/// 97th step elsewhere. The fixed-step table (inverse FFT) is built after 100 s of equal steps,
/// for 0.01 and again for 0.02 s, so the recurrence, the table and the table's first-order
/// correction for accumulated times are all compared. Also η(0, 0, t) from the same paths. A body
/// moved horizontally takes the direct path (bit-identical to it).
#[test]
fn test_excitation_fast_equals_direct_sum_over_three_hours() {
    for path in files() {
        let bem = BemData::read(&path).unwrap();
        let spec = WaveSpec::irregular(Spectrum::Jonswap { gamma: 3.3 }, 2.5, 8.0, 0.0, 7);
        let waves = WaveField::new(spec, Ramp::new(20.0), bem.water_depth, bem.g).unwrap();
        let mut fast = Excitation::new(&bem, &waves, None).unwrap();
        let mut direct = fast.clone();
        let n = bem.n_dof();
        let q = offset_positions(&bem);
        let (mut ff, mut fd) = (vec![0.0; n], vec![0.0; n]);
        let mut peak = vec![0.0f64; n + 1];
        let mut worst = vec![0.0f64; n + 1];
        let (mut t, mut k, mut compared) = (0.0f64, 0usize, 0usize);
        let mut since_change = 0usize;
        let mut last_dt = 0.01;
        let mut tables = Vec::new();
        while t <= 10800.0 {
            fast.force(&waves, t, &q, &mut ff);
            let eta_f = fast.elevation_at_origin(&waves, t).unwrap();
            if k < 3000 || since_change < 2000 || k % 97 == 0 {
                direct.force_direct(&waves, t, &q, &mut fd);
                let eta_d = waves.elevation(0.0, 0.0, t);
                for i in 0..n {
                    peak[i] = peak[i].max(fd[i].abs());
                    worst[i] = worst[i].max((ff[i] - fd[i]).abs());
                }
                peak[n] = peak[n].max(eta_d.abs());
                worst[n] = worst[n].max((eta_f - eta_d).abs());
                compared += 1;
            }
            if let Some(h) = fast.table_step() {
                if tables.last() != Some(&h) {
                    tables.push(h);
                }
            }
            let dt = if (5400.0..7200.0).contains(&t) {
                0.02
            } else {
                0.01
            };
            if dt != last_dt {
                since_change = 0;
                last_dt = dt;
            }
            since_change += 1;
            t += dt;
            k += 1;
        }
        let rel_max = worst_relative(&path, &peak, &worst);
        eprintln!(
            "{}: {k} steps, {compared} compared, worst |fast − direct| / peak = {rel_max:e}",
            path.display()
        );
        assert!(peak[2] > 1e4, "the heave excitation must be seen");
        eprintln!("  tables built for steps {tables:?}");
        assert!(
            tables.len() == 3
                && (tables[0] - 0.01).abs() < 1e-12
                && (tables[1] - 0.02).abs() < 1e-12,
            "tables {tables:?}"
        );

        // a body displaced horizontally: the direct path, bit for bit
        let mut qm = q.clone();
        qm[0] += 0.7;
        fast.force(&waves, 100.0, &qm, &mut ff);
        direct.force_direct(&waves, 100.0, &qm, &mut fd);
        assert_eq!(ff[..6], fd[..6]);
    }
}

/// `prepare_table(h, from)`, asserting the table is built on h/3 (the default irregular grid is
/// harmonic, and h = 0.015 s does not divide its period).
fn prepare_on_thirds(tab: &mut Excitation, h: f64, from: f64, path: &Path) {
    tab.prepare_table(h, from);
    assert!(
        tab.table_step()
            .is_some_and(|s| (s - h / 3.0).abs() <= 1e-12 * h),
        "{}: the default irregular grid is harmonic: {:?}",
        path.display(),
        tab.table_step()
    );
}

/// The FMU's path (`Excitation::force_tabulated` after `prepare_table(h, from)`): a pure function
/// of (t, q) — the same bits whatever was evaluated before, in any order (what an FMU state
/// restore needs) — equal to the direct sum within 1e-9 of each dof's peak (η within 1e-9 of
/// Hs) on the table's grid after `from`, and bit-identical to the direct sum at and before `from`,
/// off the grid and for a body moved horizontally.
#[test]
fn test_excitation_tabulated_is_pure_and_equals_direct_sum() {
    for path in files() {
        let bem = BemData::read(&path).unwrap();
        let spec = WaveSpec::irregular(Spectrum::Jonswap { gamma: 3.3 }, 2.5, 8.0, 0.0, 3);
        let waves = WaveField::new(spec, Ramp::new(20.0), bem.water_depth, bem.g).unwrap();
        let mut tab = Excitation::new(&bem, &waves, None).unwrap();
        let mut direct = tab.clone();
        let n = bem.n_dof();
        let at_rest = offset_positions(&bem);
        let moved: Vec<f64> = at_rest
            .iter()
            .enumerate()
            .map(|(i, x)| if i % 6 == 0 { x + 0.5 } else { *x })
            .collect();
        // h = 0.015 s does not divide the 1000 s period: the table is built on h/3 = 0.005 s
        let (h, from) = (0.015, 10.0);
        prepare_on_thirds(&mut tab, h, from, &path);
        let eval = |e: &mut Excitation, t: f64, q: &[f64], tabulated: bool| {
            evaluate(e, &waves, n, t, q, tabulated)
        };
        let times: Vec<f64> = (0..4000).map(|k| k as f64 * h).collect();
        let from = times
            .iter()
            .copied()
            .filter(|&t| t <= from)
            .fold(0.0, f64::max); // a grid time
        let mut peak = vec![0.0f64; n];
        let mut worst = vec![0.0f64; n];
        let first: Vec<Vec<f64>> = times
            .iter()
            .map(|&t| eval(&mut tab, t, &at_rest, true))
            .collect();
        for (k, &t) in times.iter().enumerate() {
            let d = eval(&mut direct, t, &at_rest, false);
            if t <= from {
                assert_eq!(
                    first[k],
                    d,
                    "{}: t = {t} ≤ from takes the direct sum",
                    path.display()
                );
                assert_eq!(tab.elevation_tabulated(&waves, t), None);
            } else {
                let eta = tab
                    .elevation_tabulated(&waves, t)
                    .expect("on the grid after `from`");
                let eta_d = waves.elevation(0.0, 0.0, t);
                assert!(
                    (eta - eta_d).abs() <= 1e-9 * 2.5,
                    "η at {t}: {eta} vs {eta_d}"
                );
            }
            for i in 0..n {
                peak[i] = peak[i].max(d[i].abs());
                worst[i] = worst[i].max((first[k][i] - d[i]).abs());
            }
        }
        assert_within_peak(&path, &peak, &worst);
        // pure: backwards, interleaved with off-grid and moved-body evaluations, same bits
        for (k, &t) in times.iter().enumerate().rev().step_by(7) {
            let off = t + 0.3 * h;
            assert_eq!(
                eval(&mut tab, off, &at_rest, true),
                eval(&mut direct, off, &at_rest, false),
                "off the grid: the direct sum"
            );
            assert_eq!(
                eval(&mut tab, t, &moved, true),
                eval(&mut direct, t, &moved, false),
                "a moved body: the direct sum"
            );
            assert_eq!(
                eval(&mut tab, t, &at_rest, true),
                first[k],
                "t = {t}: the same bits in any order"
            );
        }
    }
}
