//! An RM3 power matrix (issue 15): `hydrofmu sweep` of resources/cases/rm3_irregular.toml (own
//! `rm3.h5`, PTO damper 1.2e6 N·s/m, JONSWAP γ 3.3, seed 1, 100 s ramp) over a 5 × 5 grid of
//! Hs ∈ {1, 1.5, 2, 2.5, 3} m and Tp ∈ {6, 8, 10, 12, 14} s, 20-minute records after the ramp
//! and the sweep's 50 s transient (duration 1350 s, dt 0.02 s, statistics over 150–1350 s),
//! against the frequency-domain power of the same coefficients and PTO
//! (`hydrofmu_host::frequency_domain`, checked against the hand-written oracle in
//! tests/frequency_domain.rs):
//!
//! - P_ens = Σ_c ½ c ω_c² |û_c|² a_c², the expected mean power of the sea state (the ensemble
//!   mean over random phases);
//! - P_win, the mean over the run's own window of c·u(t)², u(t) = Σ_c Re(û_c a_c e^{i(ω_c t+φ_c)})
//!   the steady-state PTO velocity with the run's own phases φ_c: what one 20-minute record of
//!   this seed holds, cross terms of the components included.
//!
//! The time domain must match P_win within 0.5 % (what is left is the model's: the radiation
//! kernel's truncation, the time step, the ramp's transient at the window's start; measured
//! ≤ 0.03 %). |P_win/P_ens − 1| is the statistical error of one 20-minute record (the
//! components' cross terms do not average out over 1200 s, which is not a multiple of the
//! grid's 1000 s repeat period): measured up to 5.3 % over the grid (at Tp 8 s); the time
//! domain must match P_ens within that error plus the 0.5 %. The model is linear, so each Tp column scales as Hs² (1e-4). And the annual
//! energy over a scatter diagram of the grid: within the cells' largest error of the
//! frequency-domain one.

use hydrofmu_host::case::Limits;
use hydrofmu_host::frequency_domain::FrequencyDomain;
use hydrofmu_host::sweep::{self, grid, plots, scatter, stats, SweepOptions};
use hydrofmu_verification::{project_root, resource};

const C: f64 = 1.2e6;
const HS: [f64; 5] = [1.0, 1.5, 2.0, 2.5, 3.0];
const TP: [f64; 5] = [6.0, 8.0, 10.0, 12.0, 14.0];
const DT: f64 = 0.02;
const DURATION: f64 = 1350.0;
/// Ramp 100 s + the sweep's default transient 50 s.
const WINDOW_START: f64 = 150.0;

/// rm3_irregular.toml with its coefficient file absolute, written to a temp file.
fn case_file() -> std::path::PathBuf {
    let src = project_root().join("resources/cases/rm3_irregular.toml");
    let text = std::fs::read_to_string(src).unwrap().replace(
        "bem = \"../bem/rm3.h5\"",
        &format!("bem = {:?}", resource("bem/rm3.h5").display().to_string()),
    );
    let dir = std::env::temp_dir().join(format!("hydrofmu-pm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rm3_irregular.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// P_ens and P_win of the module docs for a point's case.
fn frequency_domain_power(fd: &FrequencyDomain) -> (f64, f64) {
    let spec = stats::parse_stat("pto.power:mean").unwrap();
    let ens = fd.statistic(&spec).unwrap().unwrap();
    // û_c a_c e^{iφ_c}: the PTO's relative velocity per component
    let u: Vec<(f64, num_complex::Complex64)> = fd
        .components()
        .iter()
        .map(|c| {
            let q = fd.response(c.omega).unwrap();
            let rel = fd.column(&q, c.omega, "float.vz").unwrap()
                - fd.column(&q, c.omega, "spar.vz").unwrap();
            let z = rel * num_complex::Complex64::from_polar(c.amplitude, c.phase);
            (c.omega, num_complex::Complex64::new(z.re, z.im))
        })
        .collect();
    let k0 = (WINDOW_START / DT).round() as usize;
    let k1 = (DURATION / DT).round() as usize;
    let mut sum = 0.0;
    for k in k0..=k1 {
        let t = k as f64 * DT;
        let v: f64 = u
            .iter()
            .map(|(w, z)| z.re * (w * t).cos() - z.im * (w * t).sin())
            .sum();
        sum += C * v * v;
    }
    (ens, sum / (k1 - k0 + 1) as f64)
}

#[test]
fn test_rm3_power_matrix_matches_frequency_domain() {
    let hs = HS.map(|h| format!("{h:?}")).join(",");
    let tp = TP.map(|t| format!("{t:?}")).join(",");
    let axes = vec![
        grid::parse_vary(&format!("waves.Hs={hs}")).unwrap(),
        grid::parse_vary(&format!("waves.Tp={tp}")).unwrap(),
        grid::parse_vary(&format!("simulation.duration={DURATION:?}")).unwrap(),
        grid::parse_vary(&format!("simulation.dt={DT:?}")).unwrap(),
    ];
    let file = case_file();
    let cases = sweep::prepare(&file, &axes, Limits::default()).unwrap();
    let fd: Vec<(f64, f64)> = cases
        .iter()
        .map(|(_, c)| frequency_domain_power(&FrequencyDomain::of_case(c).unwrap()))
        .collect();
    let specs = vec![stats::parse_stat("pto.power:mean").unwrap()];
    let opts = SweepOptions {
        jobs: 2,
        ..Default::default()
    };
    let s = sweep::run_sweep(axes, cases, specs, &opts);
    assert!(s.failures().is_empty(), "{:?}", s.failures());
    let m = plots::power_matrices(&s);
    assert_eq!(m.len(), 1);
    let m = &m[0];
    assert_eq!((m.hs.as_slice(), m.tp.as_slice()), (&HS[..], &TP[..]));
    eprintln!(
        "RM3 power matrix, mean PTO power (kW): time domain / one-record FD / ensemble FD\n  \
         Hs\\Tp {}",
        TP.map(|t| format!("{t:>24}")).join("")
    );
    let mut fd_matrix = vec![vec![0.0; TP.len()]; HS.len()];
    let mut worst: f64 = 0.0;
    for (i, h) in HS.iter().enumerate() {
        let mut line = format!("  {h:>5}");
        for (j, _) in TP.iter().enumerate() {
            let k = i * TP.len() + j;
            let p = m.power[i][j];
            assert_eq!(p, s.runs[k].stats.as_ref().unwrap()[0]);
            let (ens, win) = fd[k];
            fd_matrix[i][j] = ens;
            let model = p / win - 1.0;
            let stat = win / ens - 1.0;
            line += &format!("  {:7.2}/{:7.2}/{:7.2}", p / 1e3, win / 1e3, ens / 1e3);
            assert!(
                model.abs() <= 0.005,
                "Hs {h} Tp {}: time domain {p} W vs one-record FD {win} W ({:+.3} %)",
                TP[j],
                100.0 * model
            );
            assert!(
                (p / ens - 1.0).abs() <= stat.abs() + 0.005,
                "Hs {h} Tp {}: time domain {p} W vs ensemble FD {ens} W, statistical error \
                 {:.3} %",
                TP[j],
                100.0 * stat
            );
            worst = worst.max((p / ens - 1.0).abs());
        }
        eprintln!("{line}");
    }
    // linear: P ∝ Hs² in each Tp column
    let mut scale_err: f64 = 0.0;
    for j in 0..TP.len() {
        for i in 1..HS.len() {
            let r = (m.power[i][j] / HS[i].powi(2)) / (m.power[0][j] / HS[0].powi(2)) - 1.0;
            scale_err = scale_err.max(r.abs());
        }
    }
    eprintln!("P/Hs² within a Tp column: {scale_err:.2e} relative");
    assert!(scale_err <= 1e-4);
    check_annual_energy(m, &fd_matrix, worst);
    let png = plots::power_matrix_png(m, Some("annual energy")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}

/// The annual energy over a scatter diagram of the grid (occurrences made up, in hours), time
/// domain vs frequency domain: a weighted mean of the cells, so within their largest error.
fn check_annual_energy(m: &plots::PowerMatrix, fd_matrix: &[Vec<f64>], worst: f64) {
    let tp = TP.map(|t| format!("{t:?}")).join(",");
    let text = format!(
        "Hs\\Tp, {tp}\n1.0, 100, 400, 600, 300, 50\n1.5, 80, 900, 1200, 500, 90\n\
         2.0, 20, 700, 1500, 700, 100\n2.5, 0, 300, 900, 600, 80\n3.0, 0, 100, 400, 300, 60\n"
    );
    let d = scatter::parse_scatter(&text).unwrap();
    let td = scatter::annual_energy(&d, &m.hs, &m.tp, &m.power).unwrap();
    let fd_aep = scatter::annual_energy(&d, &m.hs, &m.tp, fd_matrix).unwrap();
    eprintln!(
        "annual energy: time domain {:.1} MWh/year, frequency domain {:.1} MWh/year ({:+.2} %; \
         {} sea states)",
        td.energy / 1e6,
        fd_aep.energy / 1e6,
        100.0 * (td.energy / fd_aep.energy - 1.0),
        td.states
    );
    assert_eq!(td.states, 23);
    assert!((td.energy / fd_aep.energy - 1.0).abs() <= worst);
}
