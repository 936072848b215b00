//! The `hydrofmu` command. `hydrofmu --help` lists the subcommands; every error is printed as
//! `error: <message>` on stderr with exit code 1, except a run stopped by SIGINT or SIGTERM:
//! 130 or 143 ([`hydrofmu_host::interrupt`]).

use clap::{Parser, Subcommand};
use hydrofmu::bem::irf::{IrfOptions, RadiationIrf};
use hydrofmu::bem::BemData;
use hydrofmu_host::{case, output, package, run};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Time-domain hydrodynamics for wave energy converters and floating wind: run case files,
/// package BEM coefficients as an FMI 2.0 co-simulation FMU, inspect coefficient files.
#[derive(Parser, Debug)]
#[command(name = "hydrofmu", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Largest number of time steps (duration / dt) a case may take [default: 1e9].
    #[arg(long, global = true, value_name = "N")]
    max_steps: Option<f64>,
    /// Largest estimated size, in GiB, of the tables a case or a coefficient file sets
    /// (radiation kernels and their history, wave components, dense added mass) [default: 8].
    #[arg(long, global = true, value_name = "GIB")]
    max_memory: Option<f64>,
}

/// The size limits of this command ([`case::limits`]): the defaults or `--max-steps`,
/// `--max-memory`; set once in [`dispatch`].
static LIMITS: std::sync::OnceLock<case::Limits> = std::sync::OnceLock::new();

/// [`case::load_with_limits`] with this command's limits.
fn load_case(path: &Path) -> Result<case::LoadedCase, case::CaseError> {
    case::load_with_limits(path, LIMITS.get().copied().unwrap_or_default())
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a case file: writes DIR/NAME.csv, DIR/NAME.h5 and DIR/NAME.png (NAME = the case file
    /// stem). Until it ends normally the rows go to DIR/NAME.incomplete.csv and .h5, which a run
    /// stopped early (an error, Ctrl-C: exit 130, SIGTERM: 143) keeps, marked incomplete.
    Run {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder, created if missing.
        #[arg(long, short = 'o', default_value = "out")]
        out: PathBuf,
        /// No progress bar and no summary (errors are still printed).
        #[arg(long, short = 'q')]
        quiet: bool,
        /// Print where the wall time went (set-up, time steps, completing the files) on stderr.
        #[arg(long)]
        timings: bool,
        /// Continue the run of this case in DIR from DIR/NAME.checkpoint (written with [output]
        /// checkpoint_every): the results are those of a run never stopped, bit for bit. DIR is
        /// also the output folder.
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
    },
    /// Run a case over the product of parameter values on all cores, into one table:
    /// DIR/NAME_sweep.csv and DIR/NAME_sweep.h5 (a row per run: its values, statistics and
    /// status); when only waves.period varies, the RAO plot DIR/NAME_rao.png (amplitude and
    /// phase, the case's frequency-domain solution overlaid); over waves.Hs × waves.Tp with a
    /// <pto>.power:mean statistic, the power matrix DIR/NAME_power_matrix.png and, with
    /// --scatter, the annual energy.
    Sweep {
        /// The case file (TOML).
        case: PathBuf,
        /// KEY=start:stop:step or KEY=v1,v2,…; KEY dotted into the case (waves.period,
        /// ptos.0.damping). Repeat for a grid (the product; the first slowest).
        #[arg(long, required = true, value_name = "KEY=SPEC")]
        vary: Vec<String>,
        /// COLUMN:STAT, STAT one of mean, std, max, min, significant, amplitude, phase
        /// (sphere.z:amplitude, pto.power:mean). Repeat for more.
        #[arg(long, required = true, value_name = "COLUMN:STAT")]
        stat: Vec<String>,
        /// Output folder, created if missing.
        #[arg(long, short = 'o', default_value = "out")]
        out: PathBuf,
        /// Worker threads [default: all cores].
        #[arg(long, short = 'j')]
        jobs: Option<usize>,
        /// Seconds skipped after the wave ramp before the statistics [default: 50].
        #[arg(long)]
        transient: Option<f64>,
        /// No progress line.
        #[arg(long, short = 'q')]
        quiet: bool,
        /// A scatter diagram (CSV: a first row `Hs\Tp, Tp_1, …`, then `Hs_i, n_i1, …`: the
        /// occurrence of each sea state) for the annual energy of a power-matrix sweep.
        #[arg(long, value_name = "FILE")]
        scatter: Option<PathBuf>,
    },
    /// Check a case file (schema, values, referenced files) without running it.
    Check {
        /// The case file (TOML).
        case: PathBuf,
    },
    /// Static equilibrium of a moored case: the bodies free with the lines, from their reference
    /// points. Prints each body's pose, each line's end tensions and the 6×6 mooring stiffness
    /// at the equilibrium, and draws the line shapes (x–z) into DIR/NAME_static.png.
    Static {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder for the picture, created if missing.
        #[arg(long, short = 'o', default_value = "out")]
        out: PathBuf,
    },
    /// Package a BEM coefficient file into an FMI 2.0 co-simulation FMU.
    Fmu {
        /// The coefficient file (BEMIO .h5 or Capytaine .nc).
        bem_file: PathBuf,
        /// The .fmu to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
    },
    /// Inspect BEM coefficient files.
    Bem {
        #[command(subcommand)]
        command: BemCommand,
    },
}

#[derive(Subcommand, Debug)]
enum BemCommand {
    /// Print a summary of a coefficient file.
    ///
    /// Code, ρ, g, depth; per body name, cg, displaced volume and K_hs33; frequency range and
    /// count; headings (deg); the A∞ diagonal; whether the file has IRFs; all reader warnings.
    Info {
        /// The coefficient file (BEMIO .h5 or Capytaine .nc).
        file: PathBuf,
    },
    /// Compute the radiation impulse response K(t) and write it as CSV.
    ///
    /// K(t) = (2/π) ∫ B(ω) cos(ωt) dω on t = 0, dt, ..., duration. Columns: `time`, then `K_i_j`
    /// for every pair i, j (1-based global dof, 6·(body−1) + dof) whose K is not identically zero.
    Irf {
        /// The coefficient file (BEMIO .h5 or Capytaine .nc).
        file: PathBuf,
        /// IRF duration T_irf (s).
        #[arg(
            long,
            default_value_t = IrfOptions::default().radiation_duration,
            allow_negative_numbers = true
        )]
        duration: f64,
        /// IRF time step (s).
        #[arg(
            long,
            default_value_t = IrfOptions::default().radiation_dt,
            allow_negative_numbers = true
        )]
        dt: f64,
        /// The CSV file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
    },
    /// Convert a coefficient file to a BEMIO .h5 (current MATLAB-writer layout), with IRFs.
    ///
    /// Reads any supported input (BEMIO .h5, Capytaine .nc, WAMIT .out with its .1, .3/.2 and
    /// .hst), computes the impulse responses the input lacks (default IRF options: radiation
    /// 0..20 s at 0.01 s, excitation −30..30 s at 0.05 s) and writes normalized coefficients
    /// (÷ρ, ÷ρω, ÷ρg, `scaled` = 0). Reader warnings are printed.
    Convert {
        /// The input coefficient file (.h5, .nc or WAMIT .out).
        input: PathBuf,
        /// The BEMIO .h5 to write (overwritten).
        #[arg(long, short = 'o')]
        output: PathBuf,
        /// Recompute the radiation IRF on this step (s), replacing the input's.
        #[arg(long)]
        irf_dt: Option<f64>,
        /// Recompute the radiation IRF over this duration (s), replacing the input's.
        #[arg(long)]
        irf_duration: Option<f64>,
        /// Write no radiation IRF (a run then computes K(t) on its own step).
        #[arg(long, conflicts_with_all = ["irf_dt", "irf_duration"])]
        no_irf: bool,
    },
    /// Fit the state-space radiation model and report it: order and R² per kernel.
    ///
    /// Uses the file's radiation IRF (or the default computed one) and the criterion of
    /// `[hydro] radiation = "state_space"`: R² ≥ 0.9999 per kernel, or an RMS residual below 1e-3
    /// of the diagonal kernels' peaks for tiny cross terms (order 0 = represented by zero).
    Fit {
        /// The coefficient file (.h5, .nc or WAMIT .out).
        file: PathBuf,
    },
}

fn main() -> ExitCode {
    hydrofmu_host::malloc_tuning::apply();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print to stdout and succeed; usage errors exit 1.
            let code = if e.use_stderr() { 1 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    // A panic anywhere below is reported as one line, never as a Rust backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let at = info
            .location()
            .map(|l| format!(" (at {}:{})", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("error: internal error: {msg}{at}");
    }));
    match std::panic::catch_unwind(|| dispatch(cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(msg)) => {
            eprintln!("error: {msg}");
            let stopped = hydrofmu_host::interrupt::requested();
            ExitCode::from(stopped.map_or(1, hydrofmu_host::interrupt::exit_status))
        }
        Err(_) => ExitCode::from(1),
    }
}

fn dispatch(cli: Cli) -> Result<(), String> {
    let d = case::Limits::default();
    let limits = case::Limits {
        max_steps: cli.max_steps.unwrap_or(d.max_steps),
        max_memory_gib: cli.max_memory.unwrap_or(d.max_memory_gib),
    };
    limits.check_self()?;
    let _ = LIMITS.set(limits);
    match cli.command {
        Command::Run {
            case,
            out,
            quiet,
            timings,
            resume,
        } => {
            let opts = run::RunOptions {
                quiet,
                resume: resume.is_some(),
                timings,
            };
            cmd_run(&case, resume.as_deref().unwrap_or(&out), &opts, timings)
        }
        Command::Sweep {
            case,
            vary,
            stat,
            out,
            jobs,
            transient,
            quiet,
            scatter,
        } => {
            let opts = hydrofmu_host::sweep::SweepOptions {
                jobs: jobs.unwrap_or(0),
                transient: transient.unwrap_or(hydrofmu_host::sweep::stats::DEFAULT_TRANSIENT),
                quiet,
                limits,
            };
            cmd_sweep(&case, &vary, &stat, &out, &opts, scatter.as_deref())
        }
        Command::Check { case } => cmd_check(&case),
        Command::Static { case, out } => cmd_static(&case, &out),
        Command::Fmu { bem_file, output } => {
            package::package_fmu(&bem_file, &output)?;
            println!("wrote {}", output.display());
            Ok(())
        }
        Command::Bem {
            command: BemCommand::Info { file },
        } => cmd_bem_info(&file),
        Command::Bem {
            command:
                BemCommand::Irf {
                    file,
                    duration,
                    dt,
                    output,
                },
        } => cmd_bem_irf(&file, duration, dt, &output),
        Command::Bem {
            command:
                BemCommand::Convert {
                    input,
                    output,
                    irf_dt,
                    irf_duration,
                    no_irf,
                },
        } => cmd_bem_convert(&input, &output, irf_dt, irf_duration, no_irf),
        Command::Bem {
            command: BemCommand::Fit { file },
        } => cmd_bem_fit(&file),
    }
}

fn cmd_static(path: &Path, out: &Path) -> Result<(), String> {
    let case = load_case(path).map_err(|e| e.to_string())?;
    let s = hydrofmu_host::statics_report::static_case(&case, out)?;
    println!(
        "{}: static equilibrium in {} Newton iterations",
        path.display(),
        s.iterations
    );
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9}   (CG: m; angles: deg)",
        "body", "x", "y", "z", "roll", "pitch", "yaw"
    );
    for (name, c, d) in &s.bodies {
        println!(
            "{name:<16} {:>10.4} {:>10.4} {:>10.4} {:>9.4} {:>9.4} {:>9.4}",
            c[0],
            c[1],
            c[2],
            c[3].to_degrees(),
            c[4].to_degrees(),
            c[5].to_degrees()
        );
        println!(
            "{:<16} {:>10.4} {:>10.4} {:>10.4}   (displacement from the reference point)",
            "", d[0], d[1], d[2]
        );
    }
    println!(
        "{:<16} {:>14} {:>14} {:>14} {:>14} {:>14}",
        "line", "tension A (N)", "tension B (N)", "pull Fx (N)", "pull Fy (N)", "pull Fz (N)"
    );
    for l in &s.lines {
        println!(
            "{:<16} {:>14.1} {:>14.1} {:>14.1} {:>14.1} {:>14.1}",
            l.name,
            l.tension_a,
            l.tension_b,
            l.fairlead_force[0],
            l.fairlead_force[1],
            l.fairlead_force[2]
        );
    }
    for (name, k) in &s.stiffness {
        println!(
            "mooring stiffness of {name} about its CG (N/m, N/rad; N·m/m, N·m/rad), rows F, \
             columns q:"
        );
        for row in k {
            println!(
                "  {}",
                row.iter()
                    .map(|v| format!("{v:>12.4e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
    }
    println!("wrote {}", s.png.display());
    Ok(())
}

fn cmd_bem_fit(file: &Path) -> Result<(), String> {
    let mut d = BemData::read(file).map_err(|e| e.to_string())?;
    d.ensure_irfs();
    let irf = d.radiation_irf.as_ref().expect("ensured");
    let part = hydrofmu::forces::state_space::fit_partition(irf, d.n_dof());
    let fits = &part.fits;
    println!(
        "{}: state-space radiation, {} kernels fitted, {} convolved (no fit meets the criterion)",
        file.display(),
        fits.len(),
        part.unfitted.len()
    );
    println!(
        "accepted at R² ≥ {} (\"R²\"), or at an RMS residual ≤ {} of the dof kind's kernel scale \
         (\"abs\"; order 0 = the kernel is below that bound)",
        hydrofmu::forces::state_space::R2_TARGET,
        hydrofmu::forces::state_space::ABS_TOLERANCE
    );
    println!("{:>8} {:>6} {:>4} {:>10}", "kernel", "order", "by", "R²");
    for f in fits {
        let by = if f.r2 >= hydrofmu::forces::state_space::R2_TARGET {
            "R²"
        } else {
            "abs"
        };
        println!(
            "{:>8} {:>6} {:>4} {:>10.6}",
            format!("K[{},{}]", f.i + 1, f.j + 1),
            f.order,
            by,
            f.r2
        );
    }
    for u in &part.unfitted {
        println!(
            "{:>8} {:>6} {:>4}   {}",
            format!("K[{},{}]", u.i + 1, u.j + 1),
            "-",
            "conv",
            u.reason
        );
    }
    println!(
        "total states: {}{}",
        fits.iter().map(|f| f.order).sum::<usize>(),
        if part.unfitted.is_empty() {
            String::new()
        } else {
            format!(
                "; radiation = \"state_space\" convolves the {} kernels marked conv",
                part.unfitted.len()
            )
        }
    );
    Ok(())
}

fn cmd_sweep(
    case_file: &Path,
    vary: &[String],
    stat: &[String],
    out: &Path,
    opts: &hydrofmu_host::sweep::SweepOptions,
    scatter: Option<&Path>,
) -> Result<(), String> {
    use hydrofmu_host::sweep::{self, plots};
    let axes = vary
        .iter()
        .map(|v| sweep::grid::parse_vary(v))
        .collect::<Result<Vec<_>, _>>()?;
    let specs = stat
        .iter()
        .map(|s| sweep::stats::parse_stat(s))
        .collect::<Result<Vec<_>, _>>()?;
    if !(opts.transient >= 0.0 && opts.transient.is_finite()) {
        return Err(format!(
            "--transient {}: expected seconds ≥ 0",
            opts.transient
        ));
    }
    // the scatter diagram is read before anything runs: a bad file stops the sweep at once
    let scatter = scatter.map(sweep::scatter::read_scatter).transpose()?;
    let cases = sweep::prepare(case_file, &axes, opts.limits)?;
    let height = cases[0].1.case.waves.height.unwrap_or(f64::NAN);
    let varied: Vec<_> = axes.iter().filter(|a| a.values.len() > 1).collect();
    let rao_sweep = matches!(varied[..], [a] if a.key == "waves.period");
    let fd = if rao_sweep {
        hydrofmu_host::frequency_domain::FrequencyDomain::of_case(&cases[0].1)
            .map_err(|e| eprintln!("warning: the RAO plot has no frequency-domain curve: {e}"))
            .ok()
    } else {
        None
    };
    let n = cases.len();
    let t0 = std::time::Instant::now();
    let s = sweep::run_sweep(axes, cases, specs, opts);
    std::fs::create_dir_all(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    let stem = case_file
        .file_stem()
        .map_or("case".into(), |s| s.to_string_lossy().into_owned());
    let table = out.join(format!("{stem}_sweep.csv"));
    std::fs::write(&table, s.csv()).map_err(|e| format!("{}: {e}", table.display()))?;
    let h5 = out.join(format!("{stem}_sweep.h5"));
    let text = std::fs::read_to_string(case_file).unwrap_or_default();
    s.write_h5(&h5, &text)?;
    println!(
        "{n} runs in {:.2} s; wrote {} and {}",
        t0.elapsed().as_secs_f64(),
        table.display(),
        h5.display()
    );
    if let Some(png) = plots::rao_png(&s, fd.as_ref(), height) {
        let path = out.join(format!("{stem}_rao.png"));
        std::fs::write(&path, png?).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    write_power_matrices(&s, out, &stem, scatter.as_ref())?;
    let failed = s.failures();
    for (k, point, e) in &failed {
        eprintln!("run {k} ({point}) failed: {e}");
    }
    if failed.len() == n {
        return Err(format!("all {n} runs failed (the table names each error)"));
    }
    Ok(())
}

/// The power matrices of a sweep over Hs × Tp (`DIR/NAME_power_matrix.png`, with the column in
/// the name when there are several) and, with a scatter diagram, their annual energy.
fn write_power_matrices(
    s: &hydrofmu_host::sweep::Sweep,
    out: &Path,
    stem: &str,
    scatter: Option<&hydrofmu_host::sweep::scatter::Scatter>,
) -> Result<(), String> {
    use hydrofmu_host::sweep::{plots, scatter as sc};
    let matrices = plots::power_matrices(s);
    if matrices.is_empty() && scatter.is_some() {
        return Err(
            "--scatter: the annual energy needs a sweep that varies waves.Hs and waves.Tp (and \
             nothing else) with a <pto>.power:mean statistic"
                .into(),
        );
    }
    let several = matrices.len() > 1;
    for m in &matrices {
        let aep = scatter
            .map(|d| sc::annual_energy(d, &m.hs, &m.tp, &m.power))
            .transpose()?;
        let line = aep.as_ref().map(|a| {
            format!(
                "annual energy {:.1} MWh/year ({} sea states, mean {:.1} kW)",
                a.energy / 1e6,
                a.states,
                a.mean_power / 1e3
            )
        });
        let name = if several {
            format!("{stem}_power_matrix_{}.png", m.column.replace('.', "_"))
        } else {
            format!("{stem}_power_matrix.png")
        };
        let path = out.join(name);
        let png = plots::power_matrix_png(m, line.as_deref())?;
        std::fs::write(&path, png).map_err(|e| format!("{}: {e}", path.display()))?;
        match &line {
            Some(l) => println!("{}: {l}; wrote {}", m.column, path.display()),
            None => println!("wrote {}", path.display()),
        }
    }
    Ok(())
}

fn cmd_run(
    case_file: &Path,
    out: &Path,
    opts: &run::RunOptions,
    timings: bool,
) -> Result<(), String> {
    // the run's heap on huge pages, one arena for it and its writer thread (malloc_tuning)
    hydrofmu_host::malloc_tuning::huge_heap_one_arena();
    // SIGINT / SIGTERM stop the run at the next step, the rows so far kept (`interrupt`)
    hydrofmu_host::interrupt::install()?;
    let loaded = load_case(case_file).map_err(|e| e.to_string())?;
    let quiet = opts.quiet;
    let s = run::run_case_with(&loaded, out, opts)?;
    if timings {
        eprintln!(
            "timings: set-up {:.2} ms, time steps {:.2} ms, completing the files {:.2} ms, total \
             {:.2} ms",
            1e3 * s.setup_seconds,
            1e3 * s.integration_seconds,
            1e3 * s.completion_seconds,
            1e3 * s.wall_seconds
        );
        let p = &s.profile;
        if p.iterations > 0 {
            eprintln!(
                "timings: in the steps, {} Newton iterations: loads, elements and residual {:.2} \
                 ms; matrix assembly {:.2} ms and factorization {:.2} ms ({} factorizations); \
                 solves with kept factors {:.2} ms; the loads' once-a-step work (radiation \
                 history, a controller's call, a rotor's aerodynamics) {:.2} ms{}",
                p.iterations,
                1e3 * p.evaluate.as_secs_f64(),
                1e3 * p.assemble.as_secs_f64(),
                1e3 * p.factor.as_secs_f64(),
                p.factorizations,
                1e3 * p.reuse.as_secs_f64(),
                1e3 * p.commit.as_secs_f64(),
                if p.retries > 0 {
                    format!("; {} steps retried with fresh factors", p.retries)
                } else {
                    String::new()
                }
            );
        }
    }
    for w in &s.warnings {
        eprintln!("warning: {w}");
    }
    if !quiet {
        let mut files = vec![s.csv.display().to_string(), s.h5.display().to_string()];
        if let Some(p) = &s.png {
            files.push(p.display().to_string());
        }
        if let Some(p) = &s.lines_png {
            files.push(p.display().to_string());
        }
        if let Some(p) = &s.spectra_png {
            files.push(p.display().to_string());
        }
        if let Some(t) = s.resumed_from {
            println!("{}: resumed from the checkpoint at t = {t} s", loaded.name);
        }
        println!(
            "{}: {} steps ({} Newton iterations, {:.2} per step) in {:.3} s wall time; wrote {}.",
            loaded.name,
            s.steps,
            s.newton_iterations,
            s.newton_iterations as f64 / s.steps.max(1) as f64,
            s.wall_seconds,
            files.join(", ")
        );
    }
    Ok(())
}

fn cmd_check(case_file: &Path) -> Result<(), String> {
    let l = load_case(case_file).map_err(|e| e.to_string())?;
    // build the system too: reads the BEM file, checks bodies against it and the joints at t = 0
    let built = run::build(&l, &std::env::temp_dir())?;
    for w in &built.warnings {
        eprintln!("warning: {w}");
    }
    let c = &l.case;
    println!(
        "{}: ok ({} bodies, {} joints, {} PTOs; {} s at dt = {} s, {} steps)",
        case_file.display(),
        c.bodies.len(),
        c.joints.len(),
        c.ptos.len(),
        c.simulation.duration,
        c.simulation.dt,
        (c.simulation.duration / c.simulation.dt).round()
    );
    Ok(())
}

fn fmt_vec(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:.6e}")).collect();
    format!("[{}]", s.join(", "))
}

fn cmd_bem_info(file: &Path) -> Result<(), String> {
    let d = BemData::read(file).map_err(|e| e.to_string())?;
    let mut o = String::new();
    bem_info_header(&mut o, file, &d);
    bem_info_tables(&mut o, &d);
    print!("{o}");
    Ok(())
}

/// `bem info`'s first part: the file, code, ρ, g, depth, bodies, frequencies and headings.
fn bem_info_header(o: &mut String, file: &Path, d: &BemData) {
    use std::fmt::Write as _;
    let _ = writeln!(o, "file:        {}", file.display());
    let _ = writeln!(
        o,
        "code:        {}",
        if d.code.is_empty() {
            "(unknown)"
        } else {
            &d.code
        }
    );
    let _ = writeln!(o, "rho:         {} kg/m³", d.rho);
    let _ = writeln!(o, "g:           {} m/s²", d.g);
    let _ = writeln!(
        o,
        "water depth: {}",
        d.water_depth
            .map(|h| format!("{h} m"))
            .unwrap_or_else(|| "infinite".into())
    );
    let _ = writeln!(o, "bodies:      {}", d.n_bodies());
    for (i, b) in d.bodies.iter().enumerate() {
        let _ = writeln!(
            o,
            "  {} {:?}: cg = [{}, {}, {}] m, disp_vol = {} m³, K_hs33 = {:.6e} N/m",
            i + 1,
            b.name,
            b.cg[0],
            b.cg[1],
            b.cg[2],
            b.disp_vol,
            b.k_hs[[2, 2]]
        );
    }
    let (w0, w1) = (
        d.omega.first().copied().unwrap_or(f64::NAN),
        d.omega.last().copied().unwrap_or(f64::NAN),
    );
    let _ = writeln!(
        o,
        "frequencies: {} from {w0:.6} to {w1:.6} rad/s (periods {:.3} to {:.3} s)",
        d.omega.len(),
        2.0 * std::f64::consts::PI / w1,
        2.0 * std::f64::consts::PI / w0
    );
    let hd: Vec<String> = d
        .headings
        .iter()
        .map(|h| format!("{}", (h.to_degrees() * 1e9).round() / 1e9))
        .collect();
    let _ = writeln!(
        o,
        "headings:    {} ({} deg)",
        d.headings.len(),
        hd.join(", ")
    );
}

/// `bem info`'s second part: the A∞ diagonals, the impulse responses in the file and the
/// warnings.
fn bem_info_tables(o: &mut String, d: &BemData) {
    use std::fmt::Write as _;
    let _ = writeln!(o, "A∞ diagonal (kg, kg·m²):");
    for (i, b) in d.bodies.iter().enumerate() {
        let diag: Vec<f64> = (0..6)
            .map(|k| d.added_mass_inf[[6 * i + k, 6 * i + k]])
            .collect();
        let _ = writeln!(o, "  {} {:?}: {}", i + 1, b.name, fmt_vec(&diag));
    }
    match &d.radiation_irf {
        Some(k) => {
            let _ = writeln!(
                o,
                "radiation IRF:  in the file ({} samples, dt = {} s, T = {} s)",
                k.t.len(),
                k.dt(),
                k.t.last().unwrap_or(&0.0)
            );
        }
        None => {
            let _ = writeln!(
                o,
                "radiation IRF:  not in the file (computed from B(ω) when needed)"
            );
        }
    }
    match &d.excitation_irf {
        Some(k) => {
            let _ = writeln!(
                o,
                "excitation IRF: in the file ({} samples, t = {} .. {} s)",
                k.t.len(),
                k.t.first().unwrap_or(&0.0),
                k.t.last().unwrap_or(&0.0)
            );
        }
        None => {
            let _ = writeln!(
                o,
                "excitation IRF: not in the file (computed from X(ω) when needed)"
            );
        }
    }
    if d.warnings.is_empty() {
        let _ = writeln!(o, "warnings:    none");
    } else {
        let _ = writeln!(o, "warnings:    {}", d.warnings.len());
        for w in &d.warnings {
            let _ = writeln!(o, "  - {w}");
        }
    }
}

fn cmd_bem_irf(file: &Path, duration: f64, dt: f64, out: &Path) -> Result<(), String> {
    let opts = IrfOptions {
        radiation_duration: duration,
        radiation_dt: dt,
        ..IrfOptions::default()
    };
    opts.validate()
        .map_err(|e| format!("--duration {duration} --dt {dt}: {e}"))?;
    let d = BemData::read(file).map_err(|e| e.to_string())?;
    check_irf_size("--duration / --dt", duration / dt, &d)?;
    let irf = RadiationIrf::compute(&d, &opts);
    if irf.t.len() < 2 {
        return Err(format!(
            "--duration {duration} --dt {dt}: gives {} samples of K(t); give a duration of at \
             least two steps",
            irf.t.len()
        ));
    }
    let n = d.n_dof();
    let pairs: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .filter(|&(i, j)| (0..irf.t.len()).any(|m| irf.k[[m, i, j]] != 0.0))
        .collect();
    if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
    }
    let f =
        std::fs::File::create(out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    let mut w = std::io::BufWriter::new(f);
    let e = |e: std::io::Error| format!("{}: {e}", out.display());
    let mut header = vec!["time".to_string()];
    header.extend(pairs.iter().map(|(i, j)| format!("K_{}_{}", i + 1, j + 1)));
    writeln!(w, "{}", header.join(",")).map_err(e)?;
    for (m, t) in irf.t.iter().enumerate() {
        output::write_value(&mut w, *t).map_err(e)?;
        for &(i, j) in &pairs {
            w.write_all(b",").map_err(e)?;
            output::write_value(&mut w, irf.k[[m, i, j]]).map_err(e)?;
        }
        w.write_all(b"\n").map_err(e)?;
    }
    w.flush().map_err(e)?;
    println!(
        "wrote {} ({} samples, {} non-zero pairs of {} dof)",
        out.display(),
        irf.t.len(),
        pairs.len(),
        n
    );
    Ok(())
}

/// Checks a K(t) of `samples` samples for the file `d`'s bodies against `--max-memory`
/// ([`case::limits`]) before it is computed; `what` names the flags that set it.
fn check_irf_size(what: &str, samples: f64, d: &BemData) -> Result<(), String> {
    let sizes = case::limits::Sizes {
        kernel_samples: samples,
        hydro_bodies: d.n_bodies() as f64,
        ..Default::default()
    };
    LIMITS
        .get()
        .copied()
        .unwrap_or_default()
        .check_memory(what, &sizes)
}

fn cmd_bem_convert(
    input: &Path,
    out: &Path,
    irf_dt: Option<f64>,
    irf_duration: Option<f64>,
    no_irf: bool,
) -> Result<(), String> {
    let mut d = BemData::read(input).map_err(|e| e.to_string())?;
    if irf_dt.is_some() || irf_duration.is_some() {
        let def = IrfOptions::default();
        let opts = IrfOptions {
            radiation_dt: irf_dt.unwrap_or(def.radiation_dt),
            radiation_duration: irf_duration
                .or(d.radiation_irf.as_ref().and_then(|k| k.t.last().copied()))
                .unwrap_or(def.radiation_duration),
            ..def
        };
        opts.validate()
            .map_err(|e| format!("--irf-dt/--irf-duration: {e}"))?;
        check_irf_size(
            "--irf-dt / --irf-duration",
            opts.radiation_duration / opts.radiation_dt,
            &d,
        )?;
        d.radiation_irf = Some(RadiationIrf::compute(&d, &opts));
    }
    let had = (
        d.radiation_irf.is_some() && irf_dt.is_none() && irf_duration.is_none(),
        d.excitation_irf.is_some(),
    );
    d.ensure_irfs();
    if no_irf {
        d.radiation_irf = None;
    }
    for w in &d.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?;
    }
    hydrofmu::bem::bemio_write::write(&d, out).map_err(|e| e.to_string())?;
    let src = |h: bool| if h { "from the input" } else { "computed" };
    println!(
        "wrote {} ({} bodies, {} frequencies, {} headings; radiation IRF {}, excitation IRF {})",
        out.display(),
        d.n_bodies(),
        d.omega.len(),
        d.headings.len(),
        if no_irf {
            "left out".to_string()
        } else {
            format!(
                "{} ({} samples at {} s)",
                src(had.0),
                d.radiation_irf.as_ref().map_or(0, |k| k.t.len()),
                d.radiation_irf.as_ref().map_or(0.0, |k| k.dt())
            )
        },
        src(had.1)
    );
    Ok(())
}
