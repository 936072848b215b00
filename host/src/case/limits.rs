//! Size limits of a run: every size a case sets — time steps, radiation-kernel samples, wave
//! components, hydrodynamic bodies — is estimated before anything is allocated, and a case above
//! a limit is refused with the estimate, the limit and the command-line flag that raises it.
//!
//! The memory estimate covers the tables whose size the case's numbers set:
//! - the radiation kernels K(t) and their velocity history, `n_k · (6 n_h)² · 8` and
//!   `n_k · 6 n_h · 8` bytes for `n_k` kernel samples and `n_h` hydrodynamic bodies (every pair
//!   counted: an upper bound, the models drop kernels that are zero);
//! - the wave components, `n_ω · (6 n_h · 16 + 64)` bytes (complex excitation per dof plus the
//!   component's own numbers);
//! - the dense added-mass blocks, `4 · (6 n_h)² · 8` bytes (A∞, the system matrix's dense block
//!   and the factor's copies).
//!
//! Defaults ([`Limits::default`]): 10⁹ time steps (a 3-hour sea state at dt = 0.01 s is
//! 1.08·10⁶) and 8 GiB of estimated tables (the 3-hour RM3 benchmark needs under 10 MiB). Raise
//! them with `hydrofmu run --max-steps N --max-memory GIB` (also on `check`).

/// Default of `--max-steps`: 10⁹ time steps.
pub const DEFAULT_MAX_STEPS: f64 = 1e9;
/// Default of `--max-memory`: 8 GiB of sized tables.
pub const DEFAULT_MAX_MEMORY_GIB: f64 = 8.0;
/// Bytes per GiB.
const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// The limits a run is checked against ([module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest number of time steps, duration / dt. Default [`DEFAULT_MAX_STEPS`].
    pub max_steps: f64,
    /// Largest estimate of the sized tables (GiB). Default [`DEFAULT_MAX_MEMORY_GIB`].
    pub max_memory_gib: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_steps: DEFAULT_MAX_STEPS,
            max_memory_gib: DEFAULT_MAX_MEMORY_GIB,
        }
    }
}

/// The sizes of a run that its limits bound.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sizes {
    /// Radiation-kernel samples n_k (per kernel), 0 when there is no radiation kernel.
    pub kernel_samples: f64,
    /// Wave components n_ω.
    pub wave_components: f64,
    /// Hydrodynamic bodies n_h.
    pub hydro_bodies: f64,
}

impl Sizes {
    /// The memory estimate of the [module docs](self), in bytes.
    pub fn bytes(&self) -> f64 {
        let n = 6.0 * self.hydro_bodies;
        let kernels = self.kernel_samples * (n * n + n) * 8.0;
        let waves = self.wave_components * (n * 16.0 + 64.0);
        let dense = 4.0 * n * n * 8.0;
        kernels + waves + dense
    }
}

impl Limits {
    /// Checks the number of steps of `duration` / `dt`: finite and at most `max_steps`.
    pub fn check_steps(&self, duration: f64, dt: f64) -> Result<(), String> {
        let steps = duration / dt;
        if steps.is_finite() && steps <= self.max_steps {
            return Ok(());
        }
        Err(format!(
            "[simulation] duration = {duration} s at dt = {dt} s is {steps:.3e} time steps, more \
             than the limit of {:.3e} (raise it with --max-steps)",
            self.max_steps
        ))
    }

    /// Checks the memory estimate of `sizes` against `max_memory_gib`; `what` names the keys or
    /// the file that set the sizes (e.g. `[hydro] irf_duration / irf_dt`).
    pub fn check_memory(&self, what: &str, sizes: &Sizes) -> Result<(), String> {
        let gib = sizes.bytes() / GIB;
        if gib.is_finite() && gib <= self.max_memory_gib {
            return Ok(());
        }
        Err(format!(
            "{what}: {:.3e} radiation-kernel samples, {:.3e} wave components and {} hydrodynamic \
             bodies need an estimated {gib:.3e} GiB, more than the limit of {} GiB (raise it with \
             --max-memory)",
            sizes.kernel_samples, sizes.wave_components, sizes.hydro_bodies, self.max_memory_gib
        ))
    }

    /// Checks the flags' own values: finite and > 0.
    pub fn check_self(&self) -> Result<(), String> {
        if !(self.max_steps.is_finite() && self.max_steps >= 1.0) {
            return Err(format!(
                "--max-steps {}: must be a number ≥ 1",
                self.max_steps
            ));
        }
        if !(self.max_memory_gib.is_finite() && self.max_memory_gib > 0.0) {
            return Err(format!(
                "--max-memory {}: must be a number of GiB > 0",
                self.max_memory_gib
            ));
        }
        Ok(())
    }
}

/// The sizes a case's keys set before its BEM file is read: kernel samples when
/// `[hydro] irf_duration` is given (on `irf_dt`, else the run's step), wave components of an
/// irregular sea, and the bodies with `bem_body`. The file's own kernel is checked when read.
pub(super) fn case_sizes(c: &super::Case) -> Sizes {
    let hydro_bodies = c.bodies.iter().filter(|b| b.bem_body.is_some()).count() as f64;
    let kernel_samples = c
        .hydro
        .as_ref()
        .and_then(|h| {
            h.irf_duration
                .map(|d| d / h.irf_dt.unwrap_or(c.simulation.dt))
        })
        .unwrap_or(0.0);
    let wave_components = match c.waves.kind {
        super::WaveKind::Irregular => {
            c.waves
                .n_frequencies
                .unwrap_or(hydrofmu::waves::DEFAULT_N_FREQUENCIES) as f64
        }
        _ => 0.0,
    };
    Sizes {
        kernel_samples,
        wave_components,
        hydro_bodies,
    }
}

/// Checks a case against `limits`: its steps, then the memory of [`case_sizes`].
pub(super) fn check(c: &super::Case, limits: &Limits) -> Result<(), String> {
    limits.check_self()?;
    limits.check_steps(c.simulation.duration, c.simulation.dt)?;
    limits.check_memory(
        "[hydro] irf_duration, [waves] n_frequencies and the [[bodies]] with bem_body",
        &case_sizes(c),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_limits_steps_and_memory() {
        let l = Limits::default();
        assert!(l.check_steps(10800.0, 0.01).is_ok());
        let e = l.check_steps(1e12, 0.01).unwrap_err();
        assert!(
            e.contains("1.000e14 time steps") && e.contains("--max-steps"),
            "{e}"
        );
        assert!(l
            .check_steps(1.0, 5e-324)
            .unwrap_err()
            .contains("inf time steps"));
        // one body, a 20 s kernel at 0.01 s: 2000 · 42 · 8 = 672 kB
        let s = Sizes {
            kernel_samples: 2000.0,
            wave_components: 1000.0,
            hydro_bodies: 1.0,
        };
        assert!(
            (s.bytes() - (2000.0 * 42.0 * 8.0 + 1000.0 * 160.0 + 4.0 * 36.0 * 8.0)).abs() < 1e-6
        );
        assert!(l.check_memory("x", &s).is_ok());
        let big = Sizes {
            kernel_samples: 1e9 / 1e-12,
            ..s
        };
        let e = l.check_memory("[hydro] irf_dt", &big).unwrap_err();
        assert!(
            e.starts_with("[hydro] irf_dt: 1.000e21 radiation-kernel samples"),
            "{e}"
        );
        assert!(
            e.contains("limit of 8 GiB") && e.contains("--max-memory"),
            "{e}"
        );
    }
}
