//! SIGINT and SIGTERM as a request to stop a run cleanly (`hydrofmu run`).
//!
//! [`install`] sets a handler that only records the signal's number in an atomic (the one thing
//! a signal handler may safely do); the time-step loop polls [`requested`] once per step
//! ([`crate::run::Built::integrate_with`]) and stops with an error naming the signal. The output
//! writer then writes every row computed so far, marks the files incomplete
//! ([`crate::output`]) and the command exits with 128 + the signal's number (130 for SIGINT, 143
//! for SIGTERM), the shells' convention for a process ended by a signal.
//!
//! The handler is installed with `SA_RESETHAND`: a second Ctrl-C ends the process at once, as
//! the default action would (the files then hold what the last periodic flush wrote, see
//! [`crate::output`]). Nothing is installed unless [`install`] is called, so a library user (or
//! a test) keeps its own signal dispositions.
//!
//! A library user that handles the signals itself (the Python package: Python's own SIGINT
//! handler raises KeyboardInterrupt) stops one run instead through a stop flag: [`with_stop_flag`]
//! runs a closure with the flag as this thread's stop request, which [`requested`] then reports
//! as SIGINT once set, on this thread only, so the run stops at its next step as after Ctrl-C.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::Arc;

/// The signal received (0: none).
static RECEIVED: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    // async-signal-safe: one atomic store, nothing else
    RECEIVED.store(sig, Ordering::SeqCst);
}

/// Installs the handler for SIGINT and SIGTERM (module docs). Errors name the signal.
pub fn install() -> Result<(), String> {
    for (sig, name) in [(libc::SIGINT, "SIGINT"), (libc::SIGTERM, "SIGTERM")] {
        // SAFETY: `sigaction` is a plain C struct for which all-zero is a valid value (empty
        // mask, no flags); it is fully initialised below before the call.
        let mut act: libc::sigaction = unsafe { std::mem::zeroed() };
        act.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        act.sa_flags = libc::SA_RESETHAND | libc::SA_RESTART;
        // SAFETY: `act.sa_mask` is a valid, owned sigset_t.
        unsafe { libc::sigemptyset(&mut act.sa_mask) };
        // SAFETY: `act` is initialised; the handler is an `extern "C" fn(c_int)` that only
        // performs an atomic store (async-signal-safe); a null old-action pointer is allowed.
        let rc = unsafe { libc::sigaction(sig, &act, std::ptr::null_mut()) };
        if rc != 0 {
            return Err(format!(
                "cannot install the {name} handler: {}",
                std::io::Error::last_os_error()
            ));
        }
    }
    Ok(())
}

thread_local! {
    /// This thread's stop request ([`with_stop_flag`]), if any.
    static STOP: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Runs `f` with `flag` as this thread's stop request (module docs): while `f` runs, a run on
/// this thread stops at its next step once `flag` is set, as after SIGINT. The previous request
/// (if any) is back in place afterwards, also when `f` panics.
pub fn with_stop_flag<R>(flag: Arc<AtomicBool>, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Arc<AtomicBool>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let prev = self.0.take();
            STOP.with(|s| *s.borrow_mut() = prev);
        }
    }
    let _restore = Restore(STOP.with(|s| s.replace(Some(flag))));
    f()
}

/// The signal received since [`install`] (its number), if any; else SIGINT when this thread's
/// stop flag ([`with_stop_flag`]) is set.
pub fn requested() -> Option<i32> {
    match RECEIVED.load(Ordering::Relaxed) {
        0 => STOP
            .with(|s| {
                s.borrow()
                    .as_ref()
                    .is_some_and(|f| f.load(Ordering::Relaxed))
            })
            .then_some(libc::SIGINT),
        s => Some(s),
    }
}

/// The signal's name: "SIGINT", "SIGTERM" or "signal N".
pub fn name(sig: i32) -> String {
    match sig {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// The error that stops a run at simulated time `t` (s) after signal `sig`.
pub fn stop_message(sig: i32, t: f64) -> String {
    format!("interrupted by {} at t = {t:.3} s", name(sig))
}

/// The exit status of a command stopped by signal `sig`: 128 + sig, as a shell reports it.
pub fn exit_status(sig: i32) -> u8 {
    u8::try_from(128 + sig).unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conventional statuses and the message naming the signal.
    #[test]
    fn test_interrupt_status_and_message() {
        assert_eq!(exit_status(libc::SIGINT), 130);
        assert_eq!(exit_status(libc::SIGTERM), 143);
        assert_eq!(
            stop_message(libc::SIGTERM, 2.5),
            "interrupted by SIGTERM at t = 2.500 s"
        );
    }

    /// A stop flag is this thread's request only, reported once set, and gone after the closure
    /// (also after a panic in it).
    #[test]
    fn test_stop_flag_is_per_thread_and_scoped() {
        let flag = Arc::new(AtomicBool::new(false));
        with_stop_flag(flag.clone(), || {
            assert_eq!(requested(), None);
            flag.store(true, Ordering::Relaxed);
            assert_eq!(requested(), Some(libc::SIGINT));
            let other = std::thread::spawn(requested).join().unwrap();
            assert_eq!(other, None, "another thread sees no request");
        });
        assert_eq!(requested(), None);
        let r = std::panic::catch_unwind(|| with_stop_flag(flag.clone(), || panic!("in the run")));
        assert!(r.is_err());
        assert_eq!(requested(), None);
    }
}
