//! Loads: generalized forces Q(t, q, v) with their Jacobians, and the output columns each one
//! contributes (written by the same code that computes them).
//!
//! One list of loads holds everything that is not an owner's own force or a constraint: the
//! hydrodynamics (with A∞ as its mass block), PTOs, bodies' extra linear damping and stiffness,
//! mooring-line loads (buoyancy, seabed, Morison), rotor aerodynamics. The system sums them in
//! list order, so the order fixes the floating-point sums.
//!
//! A load writes k·K + r·R + m·M (see [`super::owner`]) of its own force into the Newton matrix;
//! a load with a mass block (A∞, the added mass of a line) also subtracts M a from the residual
//! in [`Load::subtract_inertia`] — the force it reports in [`Load::evaluate`] excludes −M a.

use super::error::SolverError;
use super::owner::{Krm, Pattern, Sink, View};
use crate::checkpoint::{StateReader, StateWriter};

/// A force contributor (module docs).
pub trait Load {
    /// Evaluates the load at time t and the owners' current state; adds its generalized forces
    /// into `q` (global dof) and keeps what its output columns report.
    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError>;
    /// rhs −= M a for a load with a mass block (default: none).
    fn subtract_inertia(&self, _view: &View, _a: &[f64], _rhs: &mut [f64]) {}
    /// Adds k·K + r·R + m·M at the state of the last [`Load::evaluate`].
    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink);
    /// The entries [`Load::tangent`] can ever write.
    fn pattern(&self, view: &View, out: &mut Pattern);
    /// Commits the state at time t to the load's history and advances it to t + h (the radiation
    /// memory; a controller's step). Default: nothing.
    fn commit(&mut self, _view: &View, _t: f64, _h: f64) -> Result<(), SolverError> {
        Ok(())
    }
    /// Writes the load's time-dependent state into a checkpoint ([`crate::checkpoint`]) and
    /// restarts whatever depends on the sequence of evaluation times rather than on the state,
    /// so that both sides of a checkpoint compute the same bits. Default: a load whose forces
    /// depend on (t, the owners' state) alone writes nothing.
    fn save_state(&mut self, _w: &mut StateWriter) -> Result<(), String> {
        Ok(())
    }
    /// Restores what [`Load::save_state`] wrote, into a load built from the same case.
    fn restore_state(&mut self, _r: &mut StateReader) -> Result<(), String> {
        Ok(())
    }
    /// The names of the output columns this load writes.
    fn columns(&self, _out: &mut Vec<String>) {}
    /// Appends the values of [`Load::columns`] at the last evaluation.
    fn write(&self, _out: &mut Vec<f64>) {}
    /// Lets a caller reach the concrete load (e.g. the hydrodynamics for its elevation output).
    fn as_any(&self) -> &dyn std::any::Any;
}
