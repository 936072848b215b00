//! The system's part of a checkpoint ([`crate::checkpoint`]): the integrator's state and each
//! load's, so that a run continued from it computes the same bits as the run that wrote it.
//!
//! Saved: the time t; per free or moving body its pose (CG position, orientation quaternion) and
//! twist; the generalized-α accelerations a, ā, the multipliers λ, the predictor's history
//! (a_{n−1}, a_{n−2}, its count and step) and the Newton contraction estimate η; then each load
//! in list order ([`super::Load::save_state`]). Not saved, and restarted on both sides instead:
//! the kept Newton factors (the step after a checkpoint factors afresh, in the run that writes
//! it and in the run continued from it) and the wave phasors' recurrence. A checkpoint is
//! therefore not invisible: the run that writes it differs from one without by at most the
//! Newton tolerance at the steps after it (the same for the continued run, bit for bit).
//!
//! Cases with lines, beams or a turning rotor are refused for now (their nodes' states are not
//! in the format yet), as are an imported FMU's hydrodynamics and a wind turbine's controller.

use super::System;
use crate::checkpoint::{StateReader, StateWriter};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

impl System {
    /// Writes the state listed in this file's module docs (`mbd/system/snapshot.rs`) after the
    /// last completed step, then drops the kept factors and restarts the loads' recurrences (as
    /// [`System::restore_state`] does).
    pub fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        self.check_checkpointable()?;
        w.f64(self.t);
        w.u64(self.bodies.len() as u64);
        for b in &self.bodies {
            w.f64s(b.pose.r.as_slice());
            w.f64s(b.pose.q.coords.as_slice());
            w.f64s(&b.twist.to_array());
        }
        w.f64s(&self.a);
        w.f64s(&self.abar);
        w.f64s(&self.lambda);
        w.f64s(&self.a_prev[0]);
        w.f64s(&self.a_prev[1]);
        w.u64(self.prev_count as u64);
        w.f64(self.prev_h);
        w.f64(self.eta);
        for l in self.loads.iter_mut() {
            l.save_state(w)?;
        }
        self.forget_factors();
        Ok(())
    }

    /// Restores what [`System::save_state`] wrote into a system built from the same case and
    /// initialized ([`System::initialize`] at t = 0, as a run starts).
    pub fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        self.check_checkpointable()?;
        if !self.initialized {
            return Err("checkpoint: the system must be initialized before a restore".into());
        }
        let t = r.f64("time")?;
        let nb = r.u64("body count")?;
        if nb != self.bodies.len() as u64 {
            return Err(format!(
                "checkpoint: {nb} bodies, this case has {} (was it written by another case?)",
                self.bodies.len()
            ));
        }
        let mut poses = Vec::with_capacity(self.bodies.len());
        for b in &self.bodies {
            let what = |k: &str| format!("body \"{}\" {k}", b.name);
            let p = r.f64s(&what("position"), 3)?;
            let q = r.f64s(&what("orientation"), 4)?;
            let v = r.f64s(&what("twist"), 6)?;
            poses.push((p, q, v));
        }
        let n = self.layout.n;
        let mut a = Vec::new();
        r.f64s_into("accelerations a", n, &mut a)?;
        let abar = r.f64s("accelerations ā", n)?;
        let lambda = r.f64s("multipliers λ", self.lambda.len())?;
        let p0 = r.f64s("predictor history a(n−1)", n)?;
        let p1 = r.f64s("predictor history a(n−2)", n)?;
        let prev_count = r.u64("predictor count")?;
        let prev_h = r.f64("predictor step")?;
        let eta = r.f64("Newton contraction estimate")?;
        for l in self.loads.iter_mut() {
            l.restore_state(r)?;
        }
        // every record read and checked: only now the state changes
        self.t = t;
        for (b, (p, q, v)) in self.bodies.iter_mut().zip(poses) {
            b.pose.r = Vector3::new(p[0], p[1], p[2]);
            b.pose.q = UnitQuaternion::new_unchecked(Quaternion::new(q[3], q[0], q[1], q[2]));
            b.twist = crate::mbd::body::Twist::from_slice(&v);
        }
        (self.a, self.abar, self.lambda) = (a, abar, lambda);
        self.a_prev = [p0, p1];
        self.prev_count = (prev_count as usize).min(2);
        self.prev_h = prev_h;
        self.eta = eta;
        self.forget_factors();
        Ok(())
    }

    /// Refuses the systems the format does not cover yet (see `mbd/system/snapshot.rs`).
    fn check_checkpointable(&self) -> Result<(), String> {
        if !self.cables.is_empty() || !self.beams.is_empty() || self.turning.is_some() {
            return Err(
                "checkpoints of cases with lines or beams are not supported yet (their \
                        nodes' states are not in the checkpoint format)"
                    .into(),
            );
        }
        Ok(())
    }

    /// The next step factors the Newton matrix afresh (full and joint-coordinate paths).
    fn forget_factors(&mut self) {
        self.factored_h = 0.0;
        if let Some(red) = &mut self.reduced {
            red.forget_factors();
        }
    }
}
