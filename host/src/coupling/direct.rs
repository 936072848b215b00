//! `coupling = "direct"`: the `hydrofmu` library called in-process.

use super::{HydroCoupling, HydroOut};
use hydrofmu::model::{HydroForces, HydroModel};
use ndarray::Array2;

/// The hydrodynamics of a [`HydroModel`] evaluated in-process (`coupling = "direct"`), with a
/// reusable force buffer.
pub struct DirectHydro {
    model: HydroModel,
    buf: HydroForces,
}

impl DirectHydro {
    /// Wraps `model` (its history starts as the model's).
    pub fn new(model: HydroModel) -> Self {
        let n = model.n_dof();
        DirectHydro {
            model,
            buf: HydroForces::zeros(n),
        }
    }
    /// The wrapped model (e.g. for its wave elevation and BEM data).
    pub fn model(&self) -> &HydroModel {
        &self.model
    }
}

impl HydroCoupling for DirectHydro {
    fn n_bodies(&self) -> usize {
        self.model.n_bodies()
    }
    fn added_mass(&self) -> &Array2<f64> {
        self.model.added_mass()
    }
    fn equilibrium(&self, b: usize) -> [f64; 6] {
        self.model.equilibrium(b)
    }
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], out: &mut HydroOut) -> Result<(), String> {
        self.model
            .evaluate(t, q, v, None, &mut self.buf)
            .map_err(|e| e.to_string())?;
        out.total.copy_from_slice(&self.buf.total);
        out.hydrostatic.copy_from_slice(&self.buf.hydrostatic);
        out.radiation.copy_from_slice(&self.buf.radiation);
        out.excitation.copy_from_slice(&self.buf.excitation);
        out.viscous.copy_from_slice(&self.buf.viscous);
        out.elevation = self.model.wave_elevation(0.0, 0.0, t);
        Ok(())
    }
    fn commit(&mut self, t: f64, _q: &[f64], v: &[f64], _h: f64) -> Result<(), String> {
        self.model.commit(t, v).map_err(|e| e.to_string())
    }
    fn has_viscous(&self) -> bool {
        self.model.has_viscous()
    }
    fn viscous_damping(&self, b: usize) -> [[f64; 6]; 6] {
        self.model.viscous_damping(b)
    }
    fn stiffness(&self, b: usize) -> [[f64; 6]; 6] {
        let k = &self.model.bem().bodies[b].k_hs;
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] = k[[i, j]];
            }
        }
        m
    }
}
