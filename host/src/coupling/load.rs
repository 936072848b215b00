//! The hydrodynamic coupling as a load of the multibody system: the bodies' positions (x, y, z,
//! Cardan angles) and world velocities in, the force F_hs + F_rad + F_exc out; A∞ (6N × 6N, with
//! its body-to-body blocks) is its mass block and the hydrostatic stiffness its K block:
//!
//!   M = A∞,   K = K_hs (per body),   R = R_visc  (the radiation memory is explicit).
//!
//! With viscous loads (quadratic drag, Morison members) R = their linearized damping. Output
//! columns per hydro body `<b>.F_hs[k]`, `<b>.F_rad[k]`, `<b>.F_exc[k]` (k = 1..6) and, with
//! viscous loads, `<b>.F_visc[k]`, the components of the last evaluation; the wave elevation at
//! the origin is [`HydroLoad::elevation`].

use super::{HydroCoupling, HydroOut};
use crate::mbd::error::SolverError;
use crate::mbd::load::Load;
use crate::mbd::owner::{Krm, Pattern, Sink, View};

/// A [`HydroCoupling`] acting on the system's bodies (module docs).
pub struct HydroLoad {
    /// The coupling (direct library or FMU).
    pub coupling: Box<dyn HydroCoupling>,
    /// For each BEM body (0-based), the system body that carries it.
    pub body_of_bem: Vec<usize>,
    /// The components of the last evaluation (6N each) and η at the origin.
    pub out: HydroOut,
    q_bem: Vec<f64>,
    v_bem: Vec<f64>,
    /// Output column prefixes (the body names, per BEM body).
    names: Vec<String>,
}

/// The (BEM body, dof offset) pairs of every two hydrodynamic bodies that own dof: the blocks
/// of A∞ that enter the mass matrix (fixed bodies own none, so their rows and columns drop out).
fn free_hydro_pairs<'a>(
    body_of_bem: &'a [usize],
    view: &'a View<'a>,
) -> impl Iterator<Item = (usize, usize, usize, usize)> + 'a {
    let free = move || {
        body_of_bem
            .iter()
            .enumerate()
            .filter_map(move |(b, &s)| view.layout.body(s).map(|o| (b, o)))
    };
    free().flat_map(move |(bi, oi)| free().map(move |(bj, oj)| (bi, oi, bj, oj)))
}

impl HydroLoad {
    /// The coupling acting on the bodies `body_of_bem[b]`, named `names[b]` in the outputs.
    pub fn new(
        coupling: Box<dyn HydroCoupling>,
        body_of_bem: Vec<usize>,
        names: Vec<String>,
    ) -> HydroLoad {
        let nb = coupling.n_bodies();
        HydroLoad {
            coupling,
            body_of_bem,
            out: HydroOut::zeros(6 * nb),
            q_bem: vec![0.0; 6 * nb],
            v_bem: vec![0.0; 6 * nb],
            names,
        }
    }

    /// Wave elevation at the origin at the last evaluation (m).
    pub fn elevation(&self) -> f64 {
        self.out.elevation
    }

    /// Positions (x, y, z, Cardan angles) and world velocities of every BEM body into
    /// `q_bem`, `v_bem`.
    fn fill_inputs(&mut self, view: &View) {
        for (bb, &sb) in self.body_of_bem.iter().enumerate() {
            let b = &view.bodies[sb];
            self.q_bem[6 * bb..6 * bb + 6].copy_from_slice(&b.coordinates());
            self.v_bem[6 * bb..6 * bb + 6].copy_from_slice(&b.twist.to_array());
        }
    }
}

impl Load for HydroLoad {
    fn save_state(&mut self, w: &mut crate::checkpoint::StateWriter) -> Result<(), String> {
        self.coupling.save_state(w)
    }

    fn restore_state(&mut self, r: &mut crate::checkpoint::StateReader) -> Result<(), String> {
        self.coupling.restore_state(r)
    }

    fn evaluate(&mut self, view: &View, t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        self.fill_inputs(view);
        self.coupling
            .forces(t, &self.q_bem, &self.v_bem, &mut self.out)
            .map_err(SolverError::Load)?;
        // a static solve takes the hydrostatics alone (still water, no radiation memory)
        let f = if view.statics {
            &self.out.hydrostatic
        } else {
            &self.out.total
        };
        for (bb, &sb) in self.body_of_bem.iter().enumerate() {
            if let Some(o) = view.layout.body(sb) {
                for d in 0..6 {
                    q[o + d] += f[6 * bb + d];
                }
            }
        }
        Ok(())
    }

    /// rhs −= A∞ a over the free hydro bodies (each row a slice of the standard-layout A∞).
    fn subtract_inertia(&self, view: &View, a: &[f64], rhs: &mut [f64]) {
        let am = self.coupling.added_mass().as_standard_layout();
        let cols = am.ncols();
        let am = am.as_slice().unwrap_or(&[]);
        for (bi, oi, bj, oj) in free_hydro_pairs(&self.body_of_bem, view) {
            let a = &a[oj..oj + 6];
            for r in 0..6 {
                let row = &am[(6 * bi + r) * cols + 6 * bj..][..6];
                let s: f64 = row.iter().zip(a).map(|(x, y)| x * y).sum();
                rhs[oi + r] -= s;
            }
        }
    }

    /// m·A∞ with its full body-to-body blocks, then k·K_hs per body.
    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let am = self.coupling.added_mass().as_standard_layout();
        let cols = am.ncols();
        let am = am.as_slice().unwrap_or(&[]);
        for (bi, oi, bj, oj) in free_hydro_pairs(&self.body_of_bem, view) {
            sink.add_block(oi, oj, 6, 6, &am[6 * bi * cols + 6 * bj..], cols, f.m);
        }
        for (bi, &si) in self.body_of_bem.iter().enumerate() {
            let Some(oi) = view.layout.body(si) else {
                continue;
            };
            let k = self.coupling.stiffness(bi);
            sink.add_block(oi, oi, 6, 6, k.as_flattened(), 6, f.k);
        }
        if self.coupling.has_viscous() && f.r != 0.0 {
            for (bi, &si) in self.body_of_bem.iter().enumerate() {
                let Some(oi) = view.layout.body(si) else {
                    continue;
                };
                let r = self.coupling.viscous_damping(bi);
                sink.add_block(oi, oi, 6, 6, r.as_flattened(), 6, f.r);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        for (_, oi, _, oj) in free_hydro_pairs(&self.body_of_bem, view) {
            out.block(oi..oi + 6, oj..oj + 6);
        }
    }

    /// Commits the bodies' state at t to the radiation history and advances it to t + h.
    fn commit(&mut self, view: &View, t: f64, h: f64) -> Result<(), SolverError> {
        self.fill_inputs(view);
        self.coupling
            .commit(t, &self.q_bem, &self.v_bem, h)
            .map_err(SolverError::Load)
    }

    /// Per hydro body `F_hs`, `F_rad`, `F_exc` and, with viscous loads, `F_visc`.
    fn columns(&self, out: &mut Vec<String>) {
        let comps: &[&str] = if self.coupling.has_viscous() {
            &["F_hs", "F_rad", "F_exc", "F_visc"]
        } else {
            &["F_hs", "F_rad", "F_exc"]
        };
        for name in &self.names {
            for comp in comps {
                for d in 1..=6 {
                    out.push(format!("{name}.{comp}[{d}]"));
                }
            }
        }
    }

    fn write(&self, out: &mut Vec<f64>) {
        let h = &self.out;
        let viscous = self.coupling.has_viscous();
        for bb in 0..self.body_of_bem.len() {
            out.extend_from_slice(&h.hydrostatic[6 * bb..6 * bb + 6]);
            out.extend_from_slice(&h.radiation[6 * bb..6 * bb + 6]);
            out.extend_from_slice(&h.excitation[6 * bb..6 * bb + 6]);
            if viscous {
                out.extend_from_slice(&h.viscous[6 * bb..6 * bb + 6]);
            }
        }
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
