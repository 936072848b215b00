//! `coupling = "direct"`: the `hydrofmu` library called in-process.

use super::{HydroCoupling, HydroOut};
use crate::checkpoint::{StateReader, StateWriter};
use hydrofmu::forces::excitation::FastPathState;
use hydrofmu::forces::radiation::RadiationHistory;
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
    /// The radiation history ([`hydrofmu::forces::radiation::RadiationHistory`], every field),
    /// the excitation's step watch and table step ([`FastPathState`]: a resumed run rebuilds
    /// the same fixed-step table, instead of taking the recurrence until it has counted its own
    /// steps) and a restart of the wave phasors' recurrence ([`HydroModel::restart_recurrences`]).
    fn save_state(&mut self, w: &mut StateWriter) -> Result<(), String> {
        let h = self.model.history();
        w.u64(h.n as u64);
        w.u64(h.m as u64);
        w.f64(h.dt);
        w.f64s(&h.hist);
        w.u64(h.last_grid.is_some() as u64);
        w.u64(h.last_grid.unwrap_or(0) as u64);
        w.f64(h.t_c);
        w.f64s(&h.v_c);
        w.u64(h.committed_once as u64);
        w.f64s(&h.state_space);
        save_excitation(w, self.model.excitation_state().as_ref());
        self.model.restart_recurrences();
        Ok(())
    }

    /// Reads what [`DirectHydro::save_state`] wrote; the sizes must be this model's.
    fn restore_state(&mut self, r: &mut StateReader) -> Result<(), String> {
        let mine = self.model.history();
        let (n, m) = (
            r.u64("radiation history dof")?,
            r.u64("radiation history length")?,
        );
        if (n, m) != (mine.n as u64, mine.m as u64) {
            return Err(format!(
                "checkpoint: the radiation history has {n} dof × {m} samples, this case's {} × {} \
                 (was it written by another case?)",
                mine.n, mine.m
            ));
        }
        let dt = r.f64("radiation history step")?;
        let hist = r.f64s("radiation history ring", mine.hist.len())?;
        let has_grid = r.u64("radiation history grid flag")? != 0;
        let grid = r.u64("radiation history grid index")? as i64;
        let t_c = r.f64("radiation history commit time")?;
        let v_c = r.f64s("radiation history committed velocity", mine.v_c.len())?;
        let committed_once = r.u64("radiation history commit flag")? != 0;
        let state_space = r.f64s("radiation state-space states", mine.state_space.len())?;
        let h = RadiationHistory {
            n: mine.n,
            m: mine.m,
            dt,
            hist,
            last_grid: has_grid.then_some(grid),
            t_c,
            v_c,
            committed_once,
            state_space,
        };
        let excitation = read_excitation(r)?;
        self.model
            .set_history(&h)
            .map_err(|e| format!("checkpoint: radiation history: {e}"))?;
        match (excitation, self.model.excitation_state()) {
            (Some(s), Some(_)) => self
                .model
                .restore_excitation_state(&s)
                .map_err(|e| format!("checkpoint: wave excitation: {e}"))?,
            (None, None) => {}
            _ => {
                return Err(
                    "checkpoint: the wave excitation is not of this case's kind (was it \
                            written by another case?)"
                        .into(),
                )
            }
        }
        self.model.restart_recurrences();
        Ok(())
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

/// The excitation's fast-path state ([`FastPathState`]): a presence flag, then the step watch
/// (last step, count, refused step), the table's step (NaN: none) and the table's preparation
/// (flag, time).
fn save_excitation(w: &mut StateWriter, s: Option<&FastPathState>) {
    w.u64(s.is_some() as u64);
    if let Some(s) = s {
        w.f64(s.last_h);
        w.u64(s.same_steps);
        w.f64(s.refused_h);
        w.f64(s.table_step.unwrap_or(f64::NAN));
        w.u64(s.table_tried as u64);
        w.f64(s.table_from);
    }
}

/// Reads what [`save_excitation`] wrote.
fn read_excitation(r: &mut StateReader) -> Result<Option<FastPathState>, String> {
    if r.u64("excitation state flag")? == 0 {
        return Ok(None);
    }
    let last_h = r.f64("excitation step watch: step")?;
    let same_steps = r.u64("excitation step watch: count")?;
    let refused_h = r.f64("excitation step watch: refused step")?;
    let table = r.f64("excitation table step")?;
    let table_tried = r.u64("excitation table flag")? != 0;
    let table_from = r.f64("excitation table time")?;
    let table_ok = table.is_nan() || (table.is_finite() && table > 0.0);
    if !table_ok {
        return Err(format!(
            "checkpoint: excitation table step {table} s: must be a positive time step"
        ));
    }
    Ok(Some(FastPathState {
        last_h,
        same_steps,
        refused_h,
        table_step: (!table.is_nan()).then_some(table),
        table_tried,
        table_from,
    }))
}
