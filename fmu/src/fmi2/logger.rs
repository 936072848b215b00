//! The importer's logger, wrapped.
//!
//! - The FMI logger is printf-style: every message is formatted in Rust, `%` is escaped as `%%`
//!   and no variadic argument is passed. Interior NUL bytes become `?`.
//! - Errors (`fmi2Error`, `fmi2Fatal`) are always reported; other messages only when debug
//!   logging is on (`loggingOn` of `fmi2Instantiate` / `fmi2SetDebugLogging`) and their category
//!   is enabled.
//! - Categories are those of modelDescription.xml's `LogCategories`
//!   ([`model_description::xml::LOG_CATEGORIES`]).

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, Fmi2Status};
use model_description::xml::LOG_CATEGORIES;
use std::ffi::CString;

/// Log category of fmi2Error/fmi2Fatal messages (always passed on).
pub const CAT_ERROR: &str = "logStatusError";
/// Log category of fmi2Warning messages.
pub const CAT_WARNING: &str = "logStatusWarning";
/// Log category of the call trace ([`Logger::call`]).
pub const CAT_CALLS: &str = "logCalls";
/// Log category that enables all others in fmi2SetDebugLogging.
pub const CAT_ALL: &str = "logAll";

/// The importer's logger callback, environment and instance name, plus the debug-logging switch.
pub struct Logger {
    callback: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    /// Enabled categories, in `LOG_CATEGORIES` order.
    enabled: Vec<bool>,
}

/// `s` as a C string with `%` doubled and NULs replaced.
pub fn escape(s: &str) -> CString {
    let e = s.replace('%', "%%").replace('\0', "?");
    CString::new(e).expect("NULs were replaced")
}

impl Logger {
    /// A logger for instance `instance_name` calling `callback(env, …)`; all categories enabled,
    /// debug logging as `logging_on` (fmi2Instantiate's `loggingOn`). `None` logs nothing.
    pub fn new(
        callback: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            env,
            instance_name: escape(instance_name),
            logging_on,
            enabled: vec![true; LOG_CATEGORIES.len()],
        }
    }

    /// `fmi2SetDebugLogging`: `categories` empty = all categories. Unknown names are an error
    /// (nothing changed) naming the category.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        let mut enabled = vec![categories.is_empty(); LOG_CATEGORIES.len()];
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => enabled[i] = true,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "fmi2SetDebugLogging: unknown log category {c:?} (known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        if enabled.last() == Some(&true) {
            // logAll enables everything
            enabled.iter_mut().for_each(|e| *e = true);
        }
        self.logging_on = on;
        self.enabled = enabled;
        Ok(())
    }

    /// Would a message of this status and category be passed on?
    pub fn wants(&self, status: Fmi2Status, category: &str) -> bool {
        if status >= Fmi2Status::Error {
            return true;
        }
        self.logging_on
            && LOG_CATEGORIES
                .iter()
                .position(|(n, _)| *n == category)
                .is_some_and(|i| self.enabled[i])
    }

    /// Passes `message` on when [`Logger::wants`] says so.
    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if !self.wants(status, category) {
            return;
        }
        self.emit(status, category, message);
    }

    /// Passes `message` on unconditionally.
    pub fn emit(&self, status: Fmi2Status, category: &str, message: &str) {
        let Some(cb) = self.callback else { return };
        let cat = escape(category);
        let msg = escape(message);
        // SAFETY: the importer gave us this callback for exactly this use; all strings are
        // NUL-terminated and live across the call; no variadic argument is passed and the
        // message contains no unescaped conversion specifier.
        unsafe {
            cb(
                self.env,
                self.instance_name.as_ptr(),
                status,
                cat.as_ptr(),
                msg.as_ptr(),
            )
        };
    }

    /// An fmi2Error message (category `logStatusError`), always passed on.
    pub fn error(&self, message: &str) {
        self.emit(Fmi2Status::Error, CAT_ERROR, message);
    }

    /// An fmi2Warning message (category `logStatusWarning`), passed on with debug logging on.
    pub fn warning(&self, message: &str) {
        self.log(Fmi2Status::Warning, CAT_WARNING, message);
    }

    /// A call trace line (category `logCalls`).
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.wants(Fmi2Status::OK, CAT_CALLS) {
            self.emit(Fmi2Status::OK, CAT_CALLS, &message());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `%` is doubled so a printf-style logger prints it literally; NULs cannot truncate.
    #[test]
    fn test_logger_escape() {
        assert_eq!(escape("100% of %s").to_str().unwrap(), "100%% of %%s");
        assert_eq!(escape("a\0b").to_str().unwrap(), "a?b");
    }

    /// Errors always pass; others only with logging on and the category enabled.
    #[test]
    fn test_logger_filter() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "x", false);
        assert!(l.wants(Fmi2Status::Error, CAT_ERROR));
        assert!(!l.wants(Fmi2Status::OK, CAT_CALLS));
        l.set_debug_logging(true, &[CAT_WARNING.to_string()])
            .unwrap();
        assert!(l.wants(Fmi2Status::Warning, CAT_WARNING));
        assert!(!l.wants(Fmi2Status::OK, CAT_CALLS));
        l.set_debug_logging(true, &[]).unwrap();
        assert!(l.wants(Fmi2Status::OK, CAT_CALLS));
        let e = l
            .set_debug_logging(true, &["nope".to_string()])
            .unwrap_err();
        assert!(e.contains("\"nope\""), "{e}");
    }
}
