//! A progress bar on stderr for long runs.
//!
//! Drawn only when stderr is a terminal and the run is not quiet. Redraws are throttled twice:
//! in simulated time (at most one slow-path check per 0.1 % of the run, so a step costs one
//! floating-point comparison) and in wall time (at most 10 redraws per second).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Number of simulated-time checkpoints over a run (one slow-path check per 0.1 %).
const CHECKPOINTS: f64 = 1000.0;
/// Minimum wall time between two redraws (10 redraws/s at most).
const MIN_REDRAW: Duration = Duration::from_millis(100);
/// Bar width in characters.
const WIDTH: usize = 30;

/// Progress of a simulation from t = 0 to `total_time`, drawn on one stderr line.
///
/// ```no_run
/// let mut p = hydrofmu_host::progress::Progress::new(40.0, false);
/// for k in 0..4000 { p.update(k as f64 * 0.01); }
/// p.finish();
/// ```
pub struct Progress {
    total: f64,
    /// Next simulated time at which the slow path runs; +∞ when disabled.
    next_t: f64,
    /// Simulated-time spacing of checkpoints.
    step: f64,
    start: Instant,
    last_draw: Option<Instant>,
    last_t: f64,
    drawn: bool,
    done: bool,
    enabled: bool,
}

impl Progress {
    /// A bar for a run of `total_time` seconds of simulated time. Nothing is ever drawn when
    /// `quiet` is true, when stderr is not a terminal, or when `total_time` is not > 0.
    pub fn new(total_time: f64, quiet: bool) -> Self {
        let enabled =
            !quiet && std::io::stderr().is_terminal() && total_time.is_finite() && total_time > 0.0;
        Self::with_enabled(total_time, enabled)
    }

    /// As [`Progress::new`] with drawing forced on or off (tests, `--progress` style flags).
    pub fn with_enabled(total_time: f64, enabled: bool) -> Self {
        let step = if total_time.is_finite() && total_time > 0.0 {
            total_time / CHECKPOINTS
        } else {
            f64::INFINITY
        };
        Progress {
            total: total_time,
            next_t: if enabled { 0.0 } else { f64::INFINITY },
            step,
            start: Instant::now(),
            last_draw: None,
            last_t: 0.0,
            drawn: false,
            done: !enabled,
            enabled,
        }
    }

    /// Whether this bar draws anything.
    pub fn is_enabled(&self) -> bool {
        self.enabled
    }

    /// Reports simulated time `t`. Costs one comparison except at the checkpoints.
    #[inline]
    pub fn update(&mut self, t: f64) {
        if t < self.next_t {
            return;
        }
        self.slow_update(t);
    }

    #[cold]
    fn slow_update(&mut self, t: f64) {
        self.last_t = t;
        // The end of the run is always a checkpoint, so `finish` shows the final time.
        self.next_t = (t + self.step).min(self.total * (1.0 - 1e-9));
        let now = Instant::now();
        if self
            .last_draw
            .is_some_and(|d| now.duration_since(d) < MIN_REDRAW)
        {
            return;
        }
        self.last_draw = Some(now);
        self.draw(t, now);
    }

    fn draw(&mut self, t: f64, now: Instant) {
        let line = render_line(t, self.total, now.duration_since(self.start));
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r{line}\x1b[K");
        let _ = err.flush();
        self.drawn = true;
    }

    /// Draws the final state (the last reported time) and ends the line. Idempotent; also run on
    /// drop.
    pub fn finish(&mut self) {
        if self.done {
            return;
        }
        self.done = true;
        self.next_t = f64::INFINITY;
        let t = self.last_t;
        self.draw(t, Instant::now());
        let _ = writeln!(std::io::stderr());
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}

/// "[#########.....................]  30.0 %  t = 12.00 / 40.00 s  elapsed 0:03  left 0:07".
pub fn render_line(t: f64, total: f64, elapsed: Duration) -> String {
    let frac = if total > 0.0 {
        (t / total).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let filled = ((frac * WIDTH as f64).round() as usize).min(WIDTH);
    let bar: String = "#".repeat(filled) + &".".repeat(WIDTH - filled);
    let secs = elapsed.as_secs_f64();
    let left = if frac > 0.0 && frac < 0.9995 {
        Some(secs * (1.0 - frac) / frac)
    } else {
        None
    };
    let mut s = format!(
        "[{bar}] {:5.1} %  t = {t:.2} / {total:.2} s  elapsed {}",
        100.0 * frac,
        clock(secs)
    );
    if let Some(l) = left {
        s.push_str(&format!("  left {}", clock(l)));
    }
    s
}

/// Seconds as m:ss or h:mm:ss.
fn clock(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    let (h, m, s) = (s / 3600, (s / 60) % 60, s % 60);
    if h > 0 {
        format!("{h}:{m:02}:{s:02}")
    } else {
        format!("{m}:{s:02}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_progress_disabled_never_leaves_fast_path() {
        let mut p = Progress::with_enabled(10.0, false);
        assert!(p.next_t.is_infinite());
        for k in 0..1000 {
            p.update(k as f64 * 0.01);
        }
        assert!(!p.drawn);
        assert!(!p.is_enabled());
    }

    #[test]
    fn test_progress_checkpoints_every_tenth_of_a_percent() {
        // Enabled bar: the slow path moves the next checkpoint by total/1000.
        let mut p = Progress::with_enabled(100.0, true);
        p.last_draw = Some(Instant::now()); // throttled: nothing is drawn during the test
        p.update(0.0);
        assert!((p.next_t - 0.1).abs() < 1e-12);
        p.update(0.05); // fast path: below the checkpoint
        assert!((p.next_t - 0.1).abs() < 1e-12);
        p.update(0.5);
        assert!((p.next_t - 0.6).abs() < 1e-12);
        p.update(99.95); // the end is a checkpoint
        assert!(p.next_t < 100.0 && p.next_t > 99.99);
        p.update(100.0);
        assert_eq!(p.last_t, 100.0);
        assert!(!p.drawn);
        p.done = true; // do not print on drop
    }

    #[test]
    fn test_progress_render_line() {
        let l = render_line(12.0, 40.0, Duration::from_secs(3));
        assert!(l.starts_with("[#########....................."), "{l}");
        assert!(l.contains(" 30.0 %"), "{l}");
        assert!(l.contains("t = 12.00 / 40.00 s"), "{l}");
        assert!(l.contains("elapsed 0:03"), "{l}");
        assert!(l.contains("left 0:07"), "{l}");
        let l = render_line(40.0, 40.0, Duration::from_secs(3725));
        assert!(
            l.contains("100.0 %") && l.contains("elapsed 1:02:05") && !l.contains("left"),
            "{l}"
        );
    }
}
