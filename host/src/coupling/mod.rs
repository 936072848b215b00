//! Hydrodynamic coupling: one trait, two implementations — [`direct::DirectHydro`] (the
//! `hydrofmu` library in-process) and [`fmu::FmuHydro`] (a packaged `.fmu` driven through the
//! FMI 2.0 CS contract). Both follow the FMU call semantics, so they give the same trajectories:
//! `forces(t, …)` is a pure function of (committed history, t, inputs) and may be called many
//! times per step (Newton iterations); `commit(t, q, v, h)` appends the inputs at t to the history
//! and advances to t + h (for the FMU: Set inputs, fmi2DoStep(t, h)).

pub mod direct;
pub mod fmu;
pub mod fmu_log;
pub mod load;

use ndarray::Array2;

/// Hydro force components for all BEM bodies, 6N each (global dof order of the BEM file):
/// per body (F_x, F_y, F_z, M_x, M_y, M_z) in N and N·m, world frame, about the body's
/// reference point, positive in the direction of the dof.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HydroOut {
    /// The sum hydrostatic + radiation + excitation (+ viscous) the bodies receive.
    pub total: Vec<f64>,
    /// Hydrostatic restoring force and moment (buoyancy against weight, linear or nonlinear as
    /// the model is set up).
    pub hydrostatic: Vec<f64>,
    /// Radiation force: the memory convolution of the impulse response (or its state-space
    /// form), without the A∞ term (which is in the mass matrix).
    pub radiation: Vec<f64>,
    /// Wave excitation force (Froude–Krylov + diffraction).
    pub excitation: Vec<f64>,
    /// Quadratic drag and Morison members (zero without them, and through the FMU).
    pub viscous: Vec<f64>,
    /// Wave elevation at the origin (m).
    pub elevation: f64,
}

impl HydroOut {
    /// All components zero, each of length `n` (= 6N) and elevation 0.
    pub fn zeros(n: usize) -> Self {
        HydroOut {
            total: vec![0.0; n],
            hydrostatic: vec![0.0; n],
            radiation: vec![0.0; n],
            excitation: vec![0.0; n],
            viscous: vec![0.0; n],
            elevation: 0.0,
        }
    }
}

/// What the multibody solver needs from a hydrodynamics provider.
pub trait HydroCoupling {
    /// Number of BEM bodies N.
    fn n_bodies(&self) -> usize;
    /// A∞ (6N×6N) for the mass matrix.
    fn added_mass(&self) -> &Array2<f64>;
    /// Equilibrium position (cg, zero angles) of BEM body `b` (0-based).
    fn equilibrium(&self, b: usize) -> [f64; 6];
    /// Forces at time t for positions `q` and velocities `v` (6N each). Pure.
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut HydroOut) -> Result<(), String>;
    /// Commits the inputs at time t and advances to t + h.
    fn commit(&mut self, t: f64, q: &[f64], v: &[f64], h: f64) -> Result<(), String>;
    /// Linear hydrostatic stiffness blocks (6×6 per body) for the iteration matrix.
    fn stiffness(&self, b: usize) -> [[f64; 6]; 6];
    /// True when the forces include viscous loads (their output columns are written).
    fn has_viscous(&self) -> bool {
        false
    }
    /// Writes the coupling's time-dependent state into a checkpoint ([`crate::checkpoint`]);
    /// default: refused (an imported FMU's state is not in the checkpoint format yet).
    fn save_state(&mut self, _w: &mut crate::checkpoint::StateWriter) -> Result<(), String> {
        Err(
            "checkpoints need [hydro] coupling = \"direct\" (an imported FMU's state is not \
             saved yet)"
                .into(),
        )
    }
    /// Restores what [`HydroCoupling::save_state`] wrote; default: refused, as there.
    fn restore_state(&mut self, _r: &mut crate::checkpoint::StateReader) -> Result<(), String> {
        Err("checkpoints need [hydro] coupling = \"direct\"".into())
    }
    /// The viscous loads' damping R = −∂F/∂V (6×6) of BEM body `b` at the last
    /// [`HydroCoupling::forces`], for the iteration matrix. Default zero.
    fn viscous_damping(&self, _b: usize) -> [[f64; 6]; 6] {
        [[0.0; 6]; 6]
    }
}
