//! The imported FMU's log text, kept for error messages.
//!
//! The `fmi` crate passes every message the FMU logs (its `fmi2CallbackLogger`) to the `log`
//! crate, with module path `logger` and the instance name as target. [`install`] sets a logger
//! that keeps the last [`KEPT`] such messages per thread; [`take`] drains them, so that a failed
//! FMI call is reported with the FMU's own reason ("fmi2DoStep failed: Error; the FMU logged:
//! …") instead of the bare status. Messages of other crates are dropped (the host prints none).

use std::cell::RefCell;
use std::collections::VecDeque;

/// Messages kept per thread (the oldest are dropped first).
pub const KEPT: usize = 8;

thread_local! {
    static MESSAGES: RefCell<VecDeque<String>> = const { RefCell::new(VecDeque::new()) };
}

/// The capturing logger of the module docs.
struct Capture;

impl log::Log for Capture {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }

    fn log(&self, r: &log::Record) {
        if r.module_path() != Some("logger") || r.level() > log::Level::Warn {
            return;
        }
        let text = format!("{}: {}", r.target(), r.args());
        // try_with: a message logged while the thread shuts down is dropped, not a panic
        let _ = MESSAGES.try_with(|m| {
            let mut m = m.borrow_mut();
            if m.len() == KEPT {
                m.pop_front();
            }
            m.push_back(text);
        });
    }

    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

/// Installs the capturing logger once per process (a logger already set by the embedding
/// program is kept, and then [`take`] returns nothing).
pub fn install() {
    if log::set_logger(&CAPTURE).is_ok() {
        log::set_max_level(log::LevelFilter::Warn);
    }
}

/// The messages logged on this thread since the last call, oldest first.
pub fn take() -> Vec<String> {
    MESSAGES
        .try_with(|m| m.borrow_mut().drain(..).collect())
        .unwrap_or_default()
}

/// `what` failed with `status`, followed by what the FMU logged ([`take`]).
pub fn failure(what: &str, status: impl std::fmt::Display) -> String {
    let logged = take();
    if logged.is_empty() {
        format!("{what} failed: {status}")
    } else {
        format!(
            "{what} failed: {status}; the FMU logged: {}",
            logged.join(" | ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record as the fmi crate's C logger bridge builds it (fmi-sys `callback_log`).
    fn fmu_logs(instance: &str, level: log::Level, text: &str) {
        log::logger().log(
            &log::Record::builder()
                .args(format_args!("{text}"))
                .level(level)
                .module_path(Some("logger"))
                .target(instance)
                .build(),
        );
    }

    #[test]
    fn test_fmu_log_failure_carries_the_fmus_text() {
        install();
        let _ = take();
        fmu_logs(
            "hydro",
            log::Level::Error,
            "fmi2DoStep: t + h = inf is not finite",
        );
        fmu_logs("hydro", log::Level::Info, "not kept: below warnings");
        let m = failure("fmi2DoStep", "Error");
        assert_eq!(
            m,
            "fmi2DoStep failed: Error; the FMU logged: hydro: fmi2DoStep: t + h = inf is not finite"
        );
        // drained: the next failure does not repeat it; only the last KEPT are kept
        assert_eq!(failure("fmi2GetReal", "Error"), "fmi2GetReal failed: Error");
        for k in 0..KEPT + 3 {
            fmu_logs("hydro", log::Level::Warn, &format!("w{k}"));
        }
        let kept = take();
        assert_eq!(kept.len(), KEPT);
        assert_eq!(kept[0], "hydro: w3");
    }
}
