//! `hydrofmu sweep`: a case run over the product of parameter values, in parallel, into one
//! tidy table (WEC-Sim's MCR batch runs).
//!
//! The grid ([`grid`]): `--vary KEY=SPEC` axes, first axis slowest. Every point's case is built
//! and checked by the case parser before anything runs, so an unknown key or a value of the
//! wrong type stops the sweep at once with the parser's message and the point that has it.
//! The runs ([`run_sweep`]) go to `jobs` worker threads (default: all cores), each run in
//! memory ([`crate::run::run_in_memory`]); its statistics ([`stats`]) are kept and its records
//! dropped, so memory stays flat over any number of runs. A run that fails — or panics — is a
//! row whose status is its error; the other rows are kept. Each run is the same computation as
//! `hydrofmu run` of that point's case: the statistics equal those of single runs bit for bit.

pub mod grid;
pub mod plots;
pub mod scatter;
pub mod stats;
mod table_h5;

use crate::case::{parse_with_limits, Limits, LoadedCase};
use grid::Axis;
use stats::StatSpec;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// How a sweep runs.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Worker threads; 0 = all cores (`std::thread::available_parallelism`). Default 0.
    pub jobs: usize,
    /// Transient skipped after the wave ramp before the statistics (s). Default
    /// [`stats::DEFAULT_TRANSIENT`].
    pub transient: f64,
    /// No progress line on stderr.
    pub quiet: bool,
    /// The size limits every point's case is checked against.
    pub limits: Limits,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            jobs: 0,
            transient: stats::DEFAULT_TRANSIENT,
            quiet: true,
            limits: Limits::default(),
        }
    }
}

/// One run of a sweep.
#[derive(Clone, Debug)]
pub struct SweepRun {
    /// The value index per axis.
    pub point: Vec<usize>,
    /// The statistics, in the order of the `--stat` requests, or why the run failed.
    pub stats: Result<Vec<f64>, String>,
    /// Wall time of the run (s).
    pub seconds: f64,
}

/// A finished sweep: its axes, statistics and runs (in grid order).
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The axes.
    pub axes: Vec<Axis>,
    /// The statistics asked for.
    pub stats: Vec<StatSpec>,
    /// One per grid point.
    pub runs: Vec<SweepRun>,
}

/// `key = value, …` of a grid point, for messages.
fn describe(axes: &[Axis], point: &[usize]) -> String {
    axes.iter()
        .zip(point)
        .map(|(a, &i)| format!("{} = {}", a.key, grid::show(&a.values[i])))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The case of every grid point, each checked by the case parser (module docs).
pub fn prepare(
    case_file: &Path,
    axes: &[Axis],
    limits: Limits,
) -> Result<Vec<(Vec<usize>, LoadedCase)>, String> {
    let text = std::fs::read_to_string(case_file)
        .map_err(|e| format!("{}: cannot read the case file: {e}", case_file.display()))?;
    prepare_text(&text, case_file, axes, limits)
}

/// [`prepare`] of the case text `text` as if read from `case_file` (its name and the folder its
/// relative paths resolve against; the file need not exist): a case held in memory, such as the
/// Python package's `Case.from_dict`.
pub fn prepare_text(
    text: &str,
    case_file: &Path,
    axes: &[Axis],
    limits: Limits,
) -> Result<Vec<(Vec<usize>, LoadedCase)>, String> {
    let table: toml::Table = text
        .parse()
        .map_err(|e| format!("{}: not a TOML file: {e}", case_file.display()))?;
    let doc = toml::Value::Table(table);
    let mut out = Vec::new();
    for point in grid::points(axes) {
        let mut d = doc.clone();
        for (a, &i) in axes.iter().zip(&point) {
            grid::set(&mut d, &a.key, &a.values[i])?;
        }
        let varied = toml::to_string(&d).map_err(|e| format!("writing the varied case: {e}"))?;
        let loaded = parse_with_limits(&varied, case_file, limits)
            .map_err(|e| format!("sweep point {}: {e}", describe(axes, &point)))?;
        out.push((point, loaded));
    }
    Ok(out)
}

/// The statistics of one run of `case` (in memory, records dropped): the row of a sweep table,
/// the same numbers for the CLI's threads and for any other driver (the Python package's Dask
/// sweep) that runs a point's case.
pub fn run_stats(
    case: &LoadedCase,
    specs: &[StatSpec],
    transient: f64,
) -> Result<Vec<f64>, String> {
    let rec = crate::run::run_in_memory(case)?;
    recording_stats(case, &rec, specs, transient)
}

/// The statistics [`run_stats`] takes of `rec`, a recorded run of `case` (the Python package's
/// `Case.statistics` of a `Case.run` result).
pub fn recording_stats(
    case: &LoadedCase,
    rec: &crate::run::Recording,
    specs: &[StatSpec],
    transient: f64,
) -> Result<Vec<f64>, String> {
    let w = &case.case.waves;
    let omega = match (w.kind, w.period) {
        (crate::case::waves::WaveKind::Regular, Some(t)) => Some(2.0 * std::f64::consts::PI / t),
        _ => None,
    };
    let t0 = w.ramp.unwrap_or(0.0) + transient;
    let time = rec.column("time").expect("every record has time");
    specs
        .iter()
        .map(|s| {
            let y = rec.column(&s.column).ok_or_else(|| {
                format!(
                    "--stat {}:{}: no column {:?}; the case's columns: {}",
                    s.column,
                    s.stat.name(),
                    s.column,
                    rec.columns.join(", ")
                )
            })?;
            stats::compute(s.stat, &time, &y, t0, omega)
                .map_err(|e| format!("--stat {}:{}: {e}", s.column, s.stat.name()))
        })
        .collect()
}

/// Runs the cases of [`prepare`] on `opts.jobs` threads (module docs).
pub fn run_sweep(
    axes: Vec<Axis>,
    cases: Vec<(Vec<usize>, LoadedCase)>,
    specs: Vec<StatSpec>,
    opts: &SweepOptions,
) -> Sweep {
    let n = cases.len();
    let jobs = if opts.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |j| j.get())
    } else {
        opts.jobs
    }
    .min(n.max(1));
    // several cases at once keep the cores busy themselves: their element loops stay on their
    // own threads (a spinning element worker would only take time from them)
    if jobs > 1 {
        crate::mbd::worker::set_enabled(false);
    }
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<SweepRun>>> = Mutex::new(vec![None; n]);
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let (point, case) = &cases[i];
                let t0 = Instant::now();
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    run_stats(case, &specs, opts.transient)
                }))
                .unwrap_or_else(|p| Err(format!("the run panicked: {}", panic_text(&p))));
                let run = SweepRun {
                    point: point.clone(),
                    stats: r,
                    seconds: t0.elapsed().as_secs_f64(),
                };
                results.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(run);
                let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                if !opts.quiet {
                    let el = start.elapsed().as_secs_f64();
                    let left = el / k as f64 * (n - k) as f64;
                    eprint!("\rsweep: {k}/{n} runs, {el:.1} s, about {left:.0} s left   ");
                }
            });
        }
    });
    if !opts.quiet {
        eprintln!();
    }
    let runs = results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every point ran"))
        .collect();
    Sweep {
        axes,
        stats: specs,
        runs,
    }
}

/// A panic payload's message.
fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Sweep {
    /// The table as CSV: `run`, one column per axis key, one per `COLUMN:STAT`, `status` (`ok`
    /// or the run's error), `seconds`. Statistics print with 17 significant digits (they
    /// round-trip).
    pub fn csv(&self) -> String {
        let mut head = vec!["run".to_string()];
        head.extend(self.axes.iter().map(|a| cell(&a.key)));
        head.extend(
            self.stats
                .iter()
                .map(|s| cell(&format!("{}:{}", s.column, s.stat.name()))),
        );
        head.extend(["status".into(), "seconds".into()]);
        let mut out = head.join(",") + "\n";
        for (k, r) in self.runs.iter().enumerate() {
            let mut row = vec![k.to_string()];
            row.extend(
                self.axes
                    .iter()
                    .zip(&r.point)
                    .map(|(a, &i)| cell(&grid::show(&a.values[i]))),
            );
            match &r.stats {
                Ok(v) => {
                    row.extend(v.iter().map(|x| format!("{x:.16e}")));
                    row.push("ok".into());
                }
                Err(e) => {
                    row.extend(self.stats.iter().map(|_| String::new()));
                    row.push(cell(e));
                }
            }
            row.push(format!("{:.3}", r.seconds));
            out += &(row.join(",") + "\n");
        }
        out
    }

    /// The runs that failed: (run number, its point, the error).
    pub fn failures(&self) -> Vec<(usize, String, &str)> {
        self.runs
            .iter()
            .enumerate()
            .filter_map(|(k, r)| {
                r.stats
                    .as_ref()
                    .err()
                    .map(|e| (k, describe(&self.axes, &r.point), e.as_str()))
            })
            .collect()
    }
}
