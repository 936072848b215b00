//! Ctrl-C during a run: [`interruptible`] runs the work on a thread of its own and waits for it
//! with the GIL released, checking Python's signals every [`POLL`]; on KeyboardInterrupt (or any
//! exception a signal handler raises) it sets the run's [`StopFlag`], which the time-step loop
//! reads as SIGINT ([`hydrofmu_host::interrupt::with_stop_flag`]), waits the step or so the run
//! takes to stop, and raises the exception. Without this the GIL-free run held Ctrl-C until it
//! ended: Python only runs its signal handlers in the main thread, between bytecodes.

use hydrofmu_host::interrupt;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// How often a waiting call checks Python's signals: the longest a Ctrl-C waits before the run
/// is told to stop.
pub const POLL: Duration = Duration::from_millis(20);

/// The stack of the thread a run goes on: 8 MiB, the main thread's on Linux (Python's threads
/// get the same by default), not the 2 MiB of a Rust thread, so that a run's stack (a
/// controller library's Fortran frames among it) has the room it has on the calling thread.
const RUN_STACK: usize = 8 << 20;

/// A request to stop runs: shared by the runs of a local sweep, set by the one that sees
/// Ctrl-C (or by Python code) so that every run stops at its next time step.
#[pyclass(module = "hydrofmu._core", frozen)]
#[derive(Default)]
pub struct StopFlag {
    flag: Arc<AtomicBool>,
}

#[pymethods]
impl StopFlag {
    #[new]
    fn new() -> Self {
        StopFlag::default()
    }

    /// Asks every run holding this flag to stop at its next time step (its error then reads
    /// "interrupted by SIGINT at t = …").
    fn set(&self) {
        self.flag.store(true, Ordering::SeqCst);
    }

    /// True once [`StopFlag::set`] was called (here or by a run that saw Ctrl-C).
    fn is_set(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }
}

/// The result slot the run's thread fills and the waiting thread watches.
struct Slot<T> {
    value: Mutex<Option<std::thread::Result<T>>>,
    ready: Condvar,
}

/// Runs `f` on a thread of its own with `stop` (or a flag of its own) as its stop request, and
/// waits for it, the GIL released (module docs). Returns what `f` returns; a panic in `f` goes
/// on in the caller; a Python exception from a signal handler is raised once `f` has stopped.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    stop: Option<&StopFlag>,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let flag = stop.map_or_else(Arc::default, |s| s.flag.clone());
    let slot = Slot {
        value: Mutex::new(None),
        ready: Condvar::new(),
    };
    std::thread::scope(|s| {
        let run_flag = flag.clone();
        let slot = &slot;
        std::thread::Builder::new()
            .name("hydrofmu-run".into())
            .stack_size(RUN_STACK)
            .spawn_scoped(s, move || {
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    interrupt::with_stop_flag(run_flag, f)
                }));
                *slot.value.lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                slot.ready.notify_all();
            })
            .map_err(|e| crate::module::error(format!("cannot start the run's thread: {e}")))?;
        let wait = |timeout: Option<Duration>| {
            py.detach(|| {
                let mut v = slot.value.lock().unwrap_or_else(|e| e.into_inner());
                loop {
                    if let Some(r) = v.take() {
                        return Some(r);
                    }
                    match timeout {
                        Some(t) => {
                            let (g, to) = slot
                                .ready
                                .wait_timeout(v, t)
                                .unwrap_or_else(|e| e.into_inner());
                            v = g;
                            if to.timed_out() {
                                return v.take();
                            }
                        }
                        None => v = slot.ready.wait(v).unwrap_or_else(|e| e.into_inner()),
                    }
                }
            })
        };
        let done = loop {
            if let Some(r) = wait(Some(POLL)) {
                break r;
            }
            if let Err(e) = py.check_signals() {
                flag.store(true, Ordering::SeqCst);
                // the run stops at its next step (its own error is superseded by `e`)
                let _ = wait(None);
                return Err(e);
            }
        };
        match done {
            Ok(v) => Ok(v),
            Err(p) => std::panic::resume_unwind(p),
        }
    })
}
