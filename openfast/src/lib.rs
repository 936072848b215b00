//! `libhydrofmu_openfast.so`: HydroFMU as OpenFAST's platform-load module, through OpenFAST's
//! OrcaFlex interface (`CompMooring = 4`). OpenFAST loads the library named in that interface's
//! input file and calls, with gfortran's `BIND(C)` convention (every argument by reference):
//!
//! ```c
//! void OrcaFlexUserPtfmLdInitialise(float *DT, float *TMax);
//! void OrcaFlexUserPtfmLd(float X[6], float XD[6], float *ZTime, char *DirRoot,
//!                         float PtfmAM[6][6] /* Fortran order */, float PtfmFt[6]);
//! void OrcaFlexUserPtfmLdFinalise(void);
//! ```
//!
//! The first force call reads `<DirRoot>.hydrofmu.toml` ([`config`]) and builds the run
//! ([`plugin`]); each call returns A∞ and the platform force without −A∞ q̈ (OpenFAST applies
//! it). A thin adapter: the physics is the host's and the hydro core's.
//!
//! Errors: the interface has no status argument and OpenFAST checks nothing it gets back, so an
//! error (a missing or bad file, an unknown key, a non-finite input, a solver failure, a panic)
//! is written to `<DirRoot>.hydrofmu.log` and to stderr (OpenFAST's console), and the call
//! returns zero loads (NaN-free) — then, with `[openfast] on_error = "exit"`, the process ends
//! with status 1, which is the only failure OpenFAST's caller can see. No panic crosses the C
//! boundary. One run per process (the interface passes no handle; OpenFAST loads it once).

pub mod config;
pub mod log;
pub mod plugin;

use config::{OnError, Start};
use std::cell::RefCell;
use std::ffi::{c_char, CStr};

/// The process's one run (module docs).
struct State {
    dt: Option<f64>,
    tmax: Option<f64>,
    plugin: Option<plugin::Plugin>,
    log: Option<log::Log>,
    /// The first error; zero loads from then on.
    failed: Option<String>,
}

thread_local! {
    // OpenFAST calls from its one thread; the run's loads (trait objects of the host) stay on it
    static STATE: RefCell<State> = const {
        RefCell::new(State {
            dt: None,
            tmax: None,
            plugin: None,
            log: None,
            failed: None,
        })
    };
}

/// Runs `f` on the process's run state.
fn with_state<R>(f: impl FnOnce(&mut State) -> R) -> R {
    STATE.with(|s| f(&mut s.borrow_mut()))
}

/// The message of a caught panic.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}

/// The shortest decimal that rounds to `v` (OpenFAST's DT = 0.025 arrives as the f32
/// 0.0250000004; its input file said 0.025).
fn decimal(v: f32) -> Option<f64> {
    v.to_string().parse().ok()
}

/// OpenFAST's time t = n·DT from the f32 it passes: ZTime's spacing is 1.2e-4 s at t = 2000 s,
/// so the call times are put back on the step grid when ZTime is within its own rounding (plus
/// 1e-6 DT) of a grid point; otherwise ZTime as given.
fn snap(t: f32, dt: Option<f64>) -> f64 {
    let tf = t as f64;
    let Some(dt) = dt else { return tf };
    let n = (tf / dt).round();
    let grid = n * dt;
    let tol = (t.abs() * f32::EPSILON) as f64 + 1e-6 * dt;
    if (grid - tf).abs() <= tol {
        grid
    } else {
        tf
    }
}

/// OpenFAST's time step and run length, before the first force call.
///
/// # Safety
/// `dt` and `tmax` are null or point to a float each (OpenFAST passes them by reference).
#[no_mangle]
#[allow(non_snake_case)] // reason: the name OpenFAST looks up
pub unsafe extern "C" fn OrcaFlexUserPtfmLdInitialise(dt: *const f32, tmax: *const f32) {
    let _ = std::panic::catch_unwind(|| {
        with_state(|s| {
            // SAFETY: null-checked; the caller passes pointers to floats.
            s.dt = unsafe { dt.as_ref() }
                .and_then(|v| decimal(*v))
                .filter(|v| *v > 0.0);
            // SAFETY: as above.
            s.tmax = unsafe { tmax.as_ref() }.and_then(|v| decimal(*v));
            s.plugin = None;
            s.log = None;
            s.failed = None;
        })
    });
}

impl State {
    /// Logs an error (and on stderr, the first one), then exits when the run asks for it.
    fn fail(&mut self, msg: String, on_error: OnError) {
        if let Some(l) = self.log.as_mut() {
            l.line(&format!("ERROR: {msg}"));
        }
        if self.failed.is_none() {
            let where_ = self
                .log
                .as_ref()
                .map(|l| format!(" (log: {})", l.path.display()))
                .unwrap_or_default();
            eprintln!(
                "\n** HydroFMU plugin ERROR{where_}: {msg}\n** HydroFMU returns zero platform \
                 loads from now on.\n"
            );
            self.failed = Some(msg);
        }
        if on_error == OnError::Exit {
            eprintln!("** HydroFMU plugin: [openfast] on_error = \"exit\": ending the process");
            std::process::exit(1);
        }
    }

    /// The loads of one call (builds the run at the first).
    fn loads(
        &mut self,
        t: f64,
        x: [f64; 6],
        xd: [f64; 6],
        dir_root: &str,
    ) -> Result<plugin::Loads, String> {
        if self.plugin.is_none() {
            let path = config::config_path(dir_root);
            let mut log = log::Log::create(&config::log_path(dir_root));
            log.line(&format!(
                "HydroFMU {} OpenFAST plugin; case {}; OpenFAST DT {:?} s, TMax {:?} s",
                env!("CARGO_PKG_VERSION"),
                path.display(),
                self.dt,
                self.tmax
            ));
            self.log = Some(log);
            let start = Start {
                x,
                xd,
                dt: self.dt,
                tmax: self.tmax,
            };
            let (mut p, warnings) = plugin::Plugin::open(&path, &start, t)?;
            p.record_to(&config::record_path(dir_root))?;
            let log = self.log.as_mut().expect("set above");
            for w in warnings {
                log.line(&format!("warning: {w}"));
            }
            log.line(&format!(
                "platform {:?} (body {}), reference point {:?}, sub-step <= {} s, at t = {t} s \
                 X = {x:?}",
                p.options.platform,
                p.body() + 1,
                p.options.reference_point,
                p.substep()
            ));
            self.plugin = Some(p);
        }
        let p = self.plugin.as_mut().expect("built above");
        p.call(t, x, xd)
    }
}

/// The platform loads at time `*z_time` (module docs).
///
/// # Safety
/// `x`, `xd` point to 6 floats, `z_time` to one, `dir_root` to a NUL-terminated string,
/// `ptfm_am` to 36 and `ptfm_ft` to 6 writable floats (any may be null: then nothing is read
/// from it, or written to it, and the call fails).
#[no_mangle]
#[allow(non_snake_case)] // reason: the name OpenFAST looks up
pub unsafe extern "C" fn OrcaFlexUserPtfmLd(
    x: *const f32,
    xd: *const f32,
    z_time: *const f32,
    dir_root: *const c_char,
    ptfm_am: *mut f32,
    ptfm_ft: *mut f32,
) {
    // zero loads first: whatever happens below, OpenFAST never reads garbage or NaN
    if !ptfm_am.is_null() {
        // SAFETY: the caller's 36 writable floats.
        unsafe { std::slice::from_raw_parts_mut(ptfm_am, 36) }.fill(0.0);
    }
    if !ptfm_ft.is_null() {
        // SAFETY: the caller's 6 writable floats.
        unsafe { std::slice::from_raw_parts_mut(ptfm_ft, 6) }.fill(0.0);
    }
    let read6 = |p: *const f32| -> Option<[f64; 6]> {
        // SAFETY: null-checked; the caller's 6 floats.
        let s = unsafe { p.as_ref().map(|_| std::slice::from_raw_parts(p, 6)) }?;
        Some(std::array::from_fn(|k| s[k] as f64))
    };
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: null-checked; a NUL-terminated string from OpenFAST.
        let dir = unsafe { dir_root.as_ref().map(|_| CStr::from_ptr(dir_root)) };
        let dir = dir.map(|d| d.to_string_lossy().trim().to_string());
        // SAFETY: null-checked; one float.
        let t = unsafe { z_time.as_ref() }.copied();
        with_state(|s| {
            let t = t.map(|t| snap(t, s.dt));
            if s.failed.is_some() {
                return Ok(None);
            }
            let (Some(x), Some(xd), Some(t), Some(dir), false, false) = (
                read6(x),
                read6(xd),
                t,
                dir,
                ptfm_am.is_null(),
                ptfm_ft.is_null(),
            ) else {
                let msg = "OrcaFlexUserPtfmLd called with a null argument".to_string();
                s.fail(msg, OnError::Zeros);
                return Ok(None);
            };
            let on_error = s
                .plugin
                .as_ref()
                .map(|p| p.options.on_error)
                .unwrap_or_else(|| config::on_error_of(&config::config_path(&dir)));
            match s.loads(t, x, xd, &dir) {
                Ok(l) => Ok(Some(l)),
                Err(e) => {
                    s.fail(e, on_error);
                    Ok(None)
                }
            }
        })
    }));
    let loads = match result {
        Ok(Ok(l)) => l,
        Ok(Err(())) => None,
        Err(p) => {
            let msg = format!("internal error: {}", panic_message(&*p));
            // a panic while the state was borrowed leaves it borrowed no longer (unwound)
            with_state(|s| s.fail(msg, OnError::Zeros));
            None
        }
    };
    if let Some(l) = loads {
        // SAFETY: non-null (checked in the closure); the caller's 36 and 6 writable floats.
        let am = unsafe { std::slice::from_raw_parts_mut(ptfm_am, 36) };
        // SAFETY: as above.
        let ft = unsafe { std::slice::from_raw_parts_mut(ptfm_ft, 6) };
        for c in 0..6 {
            for r in 0..6 {
                // Fortran order: PtfmAM(r, c) at r + 6 c
                am[r + 6 * c] = l.added_mass[r][c] as f32;
            }
            ft[c] = l.force[c] as f32;
        }
    }
}

/// The end of the run: the log's summary; the run dropped.
#[no_mangle]
#[allow(non_snake_case)] // reason: the name OpenFAST looks up
pub extern "C" fn OrcaFlexUserPtfmLdFinalise() {
    let _ = std::panic::catch_unwind(|| {
        with_state(|s| {
            if let (Some(mut p), Some(l)) = (s.plugin.take(), s.log.as_mut()) {
                if let Err(e) = p.finish() {
                    l.line(&format!("ERROR: {e}"));
                }
                l.line(&format!(
                    "finished at t = {} s: {} calls, {} sub-steps, {:.3} s inside the plugin",
                    p.time(),
                    p.calls,
                    p.substeps,
                    p.busy.as_secs_f64()
                ));
            }
            s.log = None;
        })
    });
}

#[cfg(test)]
mod tests {
    use super::{decimal, snap};

    /// OpenFAST's DT as its input file gives it, and the call times put back on the grid n·DT
    /// wherever ZTime's f32 rounding explains the difference (at 2550 s its spacing is 2.4e-4 s).
    #[test]
    fn test_openfast_time_snaps_to_the_step_grid() {
        let dt = decimal(0.025f32).unwrap();
        assert_eq!(dt, 0.025);
        for n in [0u64, 1, 7, 40_000, 102_000] {
            let t = n as f64 * 0.025;
            assert_eq!(snap(t as f32, Some(dt)), t, "n = {n}");
        }
        // a time off the grid by more than its rounding stays as given
        let off = 10.0125f32;
        assert_eq!(snap(off, Some(dt)), off as f64);
        assert_eq!(snap(3.3f32, None), 3.3f32 as f64);
    }
}
