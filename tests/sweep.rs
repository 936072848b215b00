//! `hydrofmu sweep` (issue 15 item 2): the IEA OES Task 10 sphere (own `resources/bem/sphere.h5`,
//! the PTO of `resources/cases/sphere_regular_1.toml`) swept over the periods of the 10 Task 10
//! regular waves (`sphere_regular_{1..10}.toml`), 200 s each at dt 0.01, statistics over
//! 50–200 s (the default 50 s transient; the cases have no ramp).
//!
//! References: (1) the 10 single runs of the same cases — the sweep's amplitudes, phases and
//! powers must equal theirs bit for bit (a sweep run is the same computation); (2) the
//! frequency-domain RAO of the same coefficients and PTO with the radiation of the kernel the
//! run convolves (`response_of_kernel`): amplitude within 1 % (the bound; the harmonic
//! fit over 150 s of a steady state leaves ~1e-4) and phase within 1°.

use hydrofmu::bem::irf::{IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use hydrofmu_host::case::{parse, Limits};
use hydrofmu_host::run::run_in_memory;
use hydrofmu_host::sweep::{self, grid, stats, SweepOptions};
use hydrofmu_verification::frequency_domain::{response_of_kernel, rigid_mass};
use hydrofmu_verification::{project_root, resource};
use std::path::PathBuf;

/// PTO damping of sphere_regular_1.toml (N·s/m).
const PTO_DAMPING: f64 = 398736.034;

/// The periods of the 10 Task 10 regular-wave cases (s).
fn task10_periods() -> Vec<f64> {
    (1..=10)
        .map(|k| {
            let p = project_root().join(format!("resources/cases/sphere_regular_{k}.toml"));
            let text = std::fs::read_to_string(p).unwrap();
            let line = text.lines().find(|l| l.starts_with("period = ")).unwrap();
            line["period = ".len()..].trim().parse().unwrap()
        })
        .collect()
}

/// sphere_regular_1.toml for 200 s with its coefficient path absolute, written to a temp file;
/// `period` replaced when given (a single run's case).
fn case_file(tag: &str, period: Option<f64>) -> PathBuf {
    let src = project_root().join("resources/cases/sphere_regular_1.toml");
    let mut text = std::fs::read_to_string(src)
        .unwrap()
        .replace(
            "bem = \"../bem/sphere.h5\"",
            &format!(
                "bem = {:?}",
                resource("bem/sphere.h5").display().to_string()
            ),
        )
        .replace("duration = 600.0", "duration = 200.0");
    if let Some(p) = period {
        text = text.replace("period = 3.000000000563211", &format!("period = {p:?}"));
    }
    let dir = std::env::temp_dir().join(format!("hydrofmu-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{tag}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn specs() -> Vec<stats::StatSpec> {
    ["sphere.z:amplitude", "sphere.z:phase", "pto.power:mean"]
        .iter()
        .map(|s| stats::parse_stat(s).unwrap())
        .collect()
}

/// The sweep equals the single runs bit for bit and the frequency-domain RAO within 1 %.
#[test]
fn test_sweep_sphere_task10_periods() {
    let periods = task10_periods();
    let list = periods
        .iter()
        .map(|p| format!("{p:?}"))
        .collect::<Vec<_>>()
        .join(",");
    let axes = vec![grid::parse_vary(&format!("waves.period={list}")).unwrap()];
    let file = case_file("sweep", None);
    let cases = sweep::prepare(&file, &axes, Limits::default()).unwrap();
    let opts = SweepOptions {
        jobs: 2,
        ..Default::default()
    };
    let s = sweep::run_sweep(axes, cases, specs(), &opts);
    assert!(s.failures().is_empty(), "{:?}", s.failures());
    let d = BemData::read(resource("bem/sphere.h5")).unwrap();
    let irf = RadiationIrf::compute(
        &d,
        &IrfOptions {
            radiation_dt: 0.01,
            ..IrfOptions::default()
        },
    );
    let mass = [rigid_mass(261.8e3, [2.618e6; 3])];
    let mut g = vec![vec![0.0]; 6];
    g[2][0] = 1.0;
    let (k_q, c_q) = (vec![vec![0.0]], vec![vec![PTO_DAMPING]]);
    for (k, &p) in periods.iter().enumerate() {
        let got = s.runs[k].stats.as_ref().unwrap();
        // (1) the single run of the same case
        let single_file = case_file(&format!("single_{k}"), Some(p));
        let text = std::fs::read_to_string(&single_file).unwrap();
        let single = parse(&text, &single_file).unwrap();
        let rec = run_in_memory(&single).unwrap();
        let (t, z, pw) = (
            rec.column("time").unwrap(),
            rec.column("sphere.z").unwrap(),
            rec.column("pto.power").unwrap(),
        );
        let omega = 2.0 * std::f64::consts::PI / p;
        let one = |stat, y: &[f64]| stats::compute(stat, &t, y, 50.0, Some(omega)).unwrap();
        let want = [
            one(stats::Stat::Amplitude, &z),
            one(stats::Stat::Phase, &z),
            one(stats::Stat::Mean, &pw),
        ];
        for (a, b) in got.iter().zip(&want) {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "T = {p}: sweep {a} vs single run {b}"
            );
        }
        // (2) the frequency-domain RAO
        let q = response_of_kernel(&d, &irf, omega, 0, &mass, &g, &k_q, &c_q)[0];
        let rao = got[0] / (0.5 * 0.354);
        let (e, dphi) = (
            rao / q.norm() - 1.0,
            (got[1] - q.arg().to_degrees() + 540.0) % 360.0 - 180.0,
        );
        eprintln!(
            "T = {p:7.4} s: RAO {rao:.5} (frequency domain {:.5}, {:+.3} %), phase {:8.3}° \
             ({:+.3}°), mean power {:.4e} W",
            q.norm(),
            100.0 * e,
            got[1],
            dphi,
            got[2]
        );
        assert!(e.abs() <= 0.01, "T = {p}: RAO off by {:.3} %", 100.0 * e);
        assert!(dphi.abs() <= 1.0, "T = {p}: phase off by {dphi:.3}°");
    }
    // the RAO plot: amplitude over phase, the case's frequency-domain curve with the runs
    let fd = hydrofmu_host::frequency_domain::FrequencyDomain::of_case(&single_case(None)).unwrap();
    let png = sweep::plots::rao_png(&s, Some(&fd), 0.354)
        .unwrap()
        .unwrap();
    let info = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    assert_eq!((info.info().width, info.info().height), (1000, 1000));
}

/// The case of `case_file` (loaded as a single run's).
fn single_case(period: Option<f64>) -> hydrofmu_host::case::LoadedCase {
    let f = case_file("fd", period);
    parse(&std::fs::read_to_string(&f).unwrap(), &f).unwrap()
}

/// Bad input is refused before any run, naming the key or value; a run that fails is a row of
/// the table with its error, the others kept.
#[test]
fn test_sweep_bad_input() {
    let file = case_file("bad", None);
    let prep = |arg: &str| {
        let axes = vec![grid::parse_vary(arg).unwrap()];
        sweep::prepare(&file, &axes, Limits::default()).map(|_| ())
    };
    let e = prep("waves.perod=3,4").unwrap_err();
    assert!(e.contains("perod") && e.contains("waves.perod = 3"), "{e}");
    let e = prep("waves.period=fast").unwrap_err();
    assert!(e.contains("waves.period = fast"), "{e}");
    let e = prep("ptos.2.damping=1,2").unwrap_err();
    assert!(e.contains("index 2 is out of range"), "{e}");
    let e = grid::parse_vary("waves.period=1:5:0").unwrap_err();
    assert!(e.contains("step 0"), "{e}");
    // 200 s runs and a 20 s one, whose statistics window (t ≥ 50 s) is empty
    let axes = vec![grid::parse_vary("simulation.duration=200.0,20.0").unwrap()];
    let cases = sweep::prepare(&file, &axes, Limits::default()).unwrap();
    let s = sweep::run_sweep(axes, cases, specs(), &SweepOptions::default());
    let f = s.failures();
    assert_eq!(f.len(), 1, "{f:?}");
    assert!(f[0].1.contains("simulation.duration = 20") && f[0].2.contains("0 samples"));
    assert!(s.runs[0].stats.is_ok());
    let csv = s.csv();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.lines().nth(2).unwrap().contains("samples"), "{csv}");
}
