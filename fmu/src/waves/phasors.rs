//! The unit phasors E_c(t) = e^{iω_c t} of all wave components, advanced by recurrence instead
//! of one sin/cos per component per evaluation.
//!
//! For a step h from the time t_p of the previous call,
//!
//!   E_c(t_p + h) = E_c(t_p) · R_c,   R_c = e^{iω_c h_0} · e^{iω_c δ},   δ = h − h_0,
//!
//! where h_0 is the step the rotations R_c were computed for (one sin/cos per component, again
//! only when the step changes by more than `|ω_max δ| > 1e-6`). For the small residual δ (a
//! clock that is t0 + n·h in floating point has steps that differ from h in the last bits) the
//! factor e^{iω_c δ} is its Taylor series 1 + iωδ − (ωδ)²/2, whose error (ωδ)³/6 ≤
//! 2e-19. Floating-point differences of nearby times are exact (Sterbenz), so the steps telescope
//! and the recurrence tracks t itself; each complex product adds ~1e-16 relative rounding, so the
//! phasors are re-synchronized exactly (E_c = e^{iω_c t}, one sin/cos each) every
//! [`RESYNC_EVERY`] = 1000 steps, bounding the drift to ~1e-13. A call at the same t returns the
//! cached phasors; a call at an earlier time, or the first call, re-synchronizes.

/// Steps between exact re-synchronizations (see the module docs).
pub const RESYNC_EVERY: usize = 1000;

/// Largest |ω_max δ| corrected by the Taylor factor; beyond it the rotations are recomputed.
const MAX_CORRECTION: f64 = 1e-6;

/// e^{iω_c t} for a fixed set of frequencies ω_c, at a sequence of times.
#[derive(Clone, Debug)]
pub struct Phasors {
    omega: Vec<f64>,
    omega_max: f64,
    /// Re, Im of E_c at `t`.
    re: Vec<f64>,
    im: Vec<f64>,
    t: f64,
    valid: bool,
    /// Rotation R_c = e^{iω_c h0} for the step `h0` (NaN: none yet).
    rot_re: Vec<f64>,
    rot_im: Vec<f64>,
    h0: f64,
    since_sync: usize,
}

impl Phasors {
    /// Phasors of the frequencies `omega` (rad/s, any sign and order), not yet synchronized: the
    /// first [`Phasors::at`] computes E_c(t) exactly.
    pub fn new(omega: Vec<f64>) -> Self {
        let n = omega.len();
        let omega_max = omega.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        Phasors {
            omega,
            omega_max,
            re: vec![1.0; n],
            im: vec![0.0; n],
            t: f64::NAN,
            valid: false,
            rot_re: vec![1.0; n],
            rot_im: vec![0.0; n],
            h0: f64::NAN,
            since_sync: 0,
        }
    }

    /// Number of components (frequencies).
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// The frequencies ω_c (rad/s).
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// True when there are no components.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// E_c(t) exactly: one sin/cos per component.
    fn sync(&mut self, t: f64) {
        for ((w, re), im) in self.omega.iter().zip(&mut self.re).zip(&mut self.im) {
            let (s, c) = (w * t).sin_cos();
            *re = c;
            *im = s;
        }
        self.t = t;
        self.valid = true;
        self.since_sync = 0;
    }

    /// Back to the state of [`Phasors::new`]: the next [`Phasors::at`] synchronizes exactly and
    /// the step after it computes fresh rotations. A run continued from a checkpoint and the run
    /// that wrote it both call this at the checkpoint, so their phasors agree bit for bit.
    pub fn reset(&mut self) {
        self.re.iter_mut().for_each(|x| *x = 1.0);
        self.im.iter_mut().for_each(|x| *x = 0.0);
        self.rot_re.iter_mut().for_each(|x| *x = 1.0);
        self.rot_im.iter_mut().for_each(|x| *x = 0.0);
        self.t = f64::NAN;
        self.valid = false;
        self.h0 = f64::NAN;
        self.since_sync = 0;
    }

    /// (Re E_c(t), Im E_c(t)) for all components (see the module docs for how).
    pub fn at(&mut self, t: f64) -> (&[f64], &[f64]) {
        if !(self.valid && t == self.t) {
            let h = t - self.t;
            if !self.valid || !(h > 0.0) || self.since_sync + 1 >= RESYNC_EVERY {
                self.sync(t);
            } else {
                let delta = h - self.h0;
                if !(self.omega_max * delta.abs() <= MAX_CORRECTION) {
                    // new step: rotations for h (also when h0 is still NaN)
                    for ((w, rr), ri) in self
                        .omega
                        .iter()
                        .zip(&mut self.rot_re)
                        .zip(&mut self.rot_im)
                    {
                        let (s, c) = (w * h).sin_cos();
                        *rr = c;
                        *ri = s;
                    }
                    self.h0 = h;
                    self.rotate(0.0);
                } else {
                    self.rotate(delta);
                }
                self.t = t;
                self.since_sync += 1;
            }
        }
        (&self.re, &self.im)
    }

    /// E ← E · R (· (1 + iωδ − (ωδ)²/2) when δ ≠ 0).
    fn rotate(&mut self, delta: f64) {
        let n = self.re.len();
        if delta == 0.0 {
            for c in 0..n {
                let (a, b) = (self.re[c], self.im[c]);
                let (r, s) = (self.rot_re[c], self.rot_im[c]);
                self.re[c] = a * r - b * s;
                self.im[c] = a * s + b * r;
            }
        } else {
            for c in 0..n {
                let x = self.omega[c] * delta;
                let (cr, ci) = (1.0 - 0.5 * x * x, x);
                let (r0, s0) = (self.rot_re[c], self.rot_im[c]);
                let (r, s) = (r0 * cr - s0 * ci, r0 * ci + s0 * cr);
                let (a, b) = (self.re[c], self.im[c]);
                self.re[c] = a * r - b * s;
                self.im[c] = a * s + b * r;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence equals sin/cos of ω·t within 1e-10 over 3 h at dt 0.01 (1.08 M steps,
    /// time accumulated as t += dt, so the steps differ in their last bits), through a step-size
    /// change (0.01 → 0.0125 s at 5000 s) and a jump back in time. Bound: the recurrence drifts
    /// ≤ ~1e-13 between re-synchronizations; the reference itself rounds its argument ω·t to
    /// half an ulp — 7e-12 at ω·t ≈ 7e4 rad — and so did the last re-synchronization, so
    /// two correct values may differ by ~1.5e-11. A recurrence without the δ correction or without
    /// re-synchronization fails this (the error grows like ω·t·ε·√steps and beyond).
    #[test]
    fn test_waves_phasors_match_sin_cos_over_three_hours() {
        let omega: Vec<f64> = (1..=50).map(|i| 0.13 * i as f64).collect();
        let mut p = Phasors::new(omega.clone());
        let mut t = 0.0f64;
        let mut worst: f64 = 0.0;
        let mut check = |p: &mut Phasors, t: f64| {
            let (re, im) = p.at(t);
            for (c, w) in omega.iter().enumerate() {
                let (s, co) = (w * t).sin_cos();
                worst = worst.max((re[c] - co).abs()).max((im[c] - s).abs());
            }
        };
        let mut k = 0usize;
        while t < 10800.0 {
            if k.is_multiple_of(7) || k < 3000 {
                check(&mut p, t);
            } else {
                p.at(t);
            }
            let dt = if t < 5000.0 { 0.01 } else { 0.0125 };
            t += dt;
            k += 1;
        }
        check(&mut p, 1234.5678); // back in time: re-synchronized
        check(&mut p, 1234.5678 + 0.02);
        eprintln!("worst phasor error over 3 h: {worst:e}");
        assert!(worst < 1e-10, "worst phasor error {worst:e}");
    }
}
