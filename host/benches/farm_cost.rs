//! Benchmark (not a test): the cost per time step of the WEC-farm cases against the number of
//! bodies N (issue 16 item 3), and its plot.
//!
//! Runs `resources/cases/array_{1x1,2x1,2x2,3x3}_irregular.toml` (N = 1, 2, 4, 9 spheres, each
//! on its own PTO, full body-to-body radiation, JONSWAP, dt 0.05 s) in-process for `FARM_SECONDS`
//! of simulated time (default 1150 s, the cases' own duration: 23 000 steps), convolution and
//! state space (whose set-up, the fit of (6N)² kernels, is reported apart), and prints per N the
//! wall time per step and the growth exponent p of cost ∝ N^p (least squares on log–log over
//! N = 2, 4, 9). Writes the plot `farm_cost.png` (µs per step against N, log y, with the N² line
//! through the N = 2 point) into `$FARM_PLOT_DIR` (default the current directory).
//!
//! Run: `cargo bench -p hydrofmu-host --bench farm_cost` (release profile).

use hydrofmu_host::case::{parse, LoadedCase};
use hydrofmu_host::run::run_in_memory;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The case of `layout` for `seconds` s, coefficient path absolute, with `radiation`.
fn case(root: &Path, layout: &str, seconds: f64, radiation: &str) -> LoadedCase {
    let path = root.join(format!("resources/cases/array_{layout}_irregular.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text
        .replace("duration = 1150.0", &format!("duration = {seconds:.1}"))
        .replace(
            "[hydro]\n",
            &format!("[hydro]\nradiation = \"{radiation}\"\n"),
        );
    parse(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

/// Wall time (s) of the set-up alone (a run of one step) and of the whole run.
fn time_run(root: &Path, layout: &str, seconds: f64, radiation: &str) -> (f64, f64, usize) {
    let t0 = Instant::now();
    run_in_memory(&case(root, layout, 0.05, radiation)).unwrap();
    let setup = t0.elapsed().as_secs_f64();
    let c = case(root, layout, seconds, radiation);
    let t0 = Instant::now();
    let rec = run_in_memory(&c).unwrap();
    (setup, t0.elapsed().as_secs_f64(), rec.rows.len())
}

/// Least-squares slope of log y against log x.
fn exponent(x: &[f64], y: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let seconds: f64 = std::env::var("FARM_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1150.0);
    let layouts = [("1x1", 1.0), ("2x1", 2.0), ("2x2", 4.0), ("3x3", 9.0)];
    let ns: Vec<f64> = layouts.iter().map(|l| l.1).collect();
    let mut series = Vec::new();
    println!("farm_cost: {seconds} s of each farm case, dt 0.05 s");
    for radiation in ["convolution", "state_space"] {
        let mut per_step = Vec::new();
        for (layout, n) in layouts {
            let (setup, whole, rows) = time_run(&root, layout, seconds, radiation);
            let steps = (seconds / 0.05).round();
            let us = 1e6 * (whole - setup).max(0.0) / steps;
            println!(
                "  N = {n:>1} ({layout}), {radiation:<11}: set-up {:8.1} ms, {us:7.2} µs per \
                 step ({rows} rows, {:.2} s in all)",
                1e3 * setup,
                whole
            );
            per_step.push(us);
        }
        let p = exponent(&ns[1..], &per_step[1..]);
        println!("  {radiation}: cost per step grows like N^{p:.2} (N = 2, 4, 9)");
        series.push((format!("{radiation} (N^{p:.2})"), per_step));
    }
    let n2 = series[0].1[1] / 4.0;
    series.push((
        "N^2 through N = 2".into(),
        ns.iter().map(|n| n2 * n * n).collect(),
    ));
    let dir = std::env::var_os("FARM_PLOT_DIR").map_or_else(|| PathBuf::from("."), PathBuf::from);
    let png = dir.join("farm_cost.png");
    let bytes = hydrofmu_host::plot::png_bytes_log_y(
        "WEC farm: wall time per step (us, log) against the number of bodies N",
        "N (bodies)",
        &ns,
        &series,
    )
    .unwrap();
    std::fs::write(&png, bytes).unwrap();
    println!("wrote {}", png.display());
}
