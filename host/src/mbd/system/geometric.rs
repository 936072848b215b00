//! The joints' geometric stiffness at a state held at rest: the reactions λ turning with the
//! constraints. With the equation of motion M a + Φ_q(q)ᵀ λ = Q, a motion δq about a state where
//! the joints carry λ adds to K = −∂Q/∂q
//!
//! ```text
//!   K_c = ∂(Φ_q(q)ᵀ λ)/∂q |_λ,    λ: Φ_qᵀ λ = Q(q, 0) in the least-squares sense,
//! ```
//!
//! λ the multipliers that hold the forces at rest (evaluated as in a static solve: hydrostatics,
//! weight, the lines' and springs' static forces; no waves, no radiation memory). The Newton
//! matrix of the time step does not need K_c (it converges without it); a frequency-domain
//! solution does: a hinged flap whose CG swings under the net vertical force ρgV − mg has the
//! stiffness (ρgV − mg)·lever from it alone. K_c is taken by central differences of Φ_qᵀλ over
//! each constrained dof's increment on its owner's manifold, ε = [`GEOMETRIC_EPS`], joint by joint
//! (only the rows of the joints a dof's owner takes part in change).

use super::System;
use crate::mbd::error::SolverError;
use crate::mbd::joint::Row;
use crate::mbd::owner::DofOwner;
use nalgebra::{DMatrix, DVector};

/// Increment of the central differences (m, rad): truncation ~ε²·|Φ'''| and round-off
/// ~1e-16/ε relative, both ≤ 1e-10 of the stiffness.
pub const GEOMETRIC_EPS: f64 = 1e-6;

impl System {
    /// K_c (n × n, row-major) at the current state (module docs). The state is restored after.
    pub fn geometric_stiffness(&mut self) -> Result<Vec<f64>, SolverError> {
        let (n, m) = (self.layout.n, self.m);
        let mut kc = vec![0.0; n * n];
        if m == 0 {
            return Ok(kc);
        }
        let was = self.statics;
        self.statics = true;
        let r = self.evaluate(self.t);
        self.statics = was;
        r?;
        self.fill_jacobian();
        let j = DMatrix::from_row_slice(m, n, &self.jac);
        let q = DVector::from_column_slice(&self.q_vec[..n]);
        let lambda = j
            .transpose()
            .svd(true, true)
            .solve(&q, 1e-12)
            .map_err(|e| SolverError::Input(format!("the joints' reactions at rest: {e}")))?;
        let saved = (self.bodies.clone(), self.cables.clone(), self.beams.clone());
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if self.layout.body(i).is_some() {
                b.begin_step();
            }
        }
        for (_, c) in super::meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            c.begin_step();
        }
        for (ji, &(da, db, k)) in self.joint_dofs.clone().iter().enumerate() {
            let nr = self.joints[ji].rows();
            let mut rows = vec![Row::default(); nr];
            let dofs: Vec<usize> = (0..6)
                .filter_map(|d| da.dof(d))
                .chain((0..6).filter_map(|d| db.dof(d)))
                .collect();
            for &g in &dofs {
                let mut f = [vec![0.0; n], vec![0.0; n]];
                for (s, eps) in [GEOMETRIC_EPS, -GEOMETRIC_EPS].into_iter().enumerate() {
                    self.perturb(g, eps);
                    // a joint's sides may move with g (its owner); its dof map stays fixed
                    self.joints[ji].evaluate(&self.view(), &mut rows);
                    for (r, row) in rows.iter().enumerate() {
                        for (side, jac) in [(da, row.ja), (db, row.jb)] {
                            for d in 0..6 {
                                if let Some(gg) = side.dof(d) {
                                    f[s][gg] += jac[d] * lambda[k + r];
                                }
                            }
                        }
                    }
                    self.perturb(g, 0.0);
                }
                for r in 0..n {
                    kc[r * n + g] += (f[0][r] - f[1][r]) / (2.0 * GEOMETRIC_EPS);
                }
            }
        }
        (self.bodies, self.cables, self.beams) = saved;
        self.evaluate_joints();
        Ok(kc)
    }

    /// Sets the owner of dof `g` to its step-start state incremented by `eps` along that dof
    /// (0: back to the start), its velocity kept.
    fn perturb(&mut self, g: usize, eps: f64) {
        for (i, b) in self.bodies.iter_mut().enumerate() {
            let Some(o) = self.layout.body(i) else {
                continue;
            };
            if (o..o + 6).contains(&g) {
                let mut dq = [0.0; 6];
                dq[g - o] = eps;
                let mut v = [0.0; 6];
                b.velocity(&mut v);
                b.set_trial(&dq, &v);
                return;
            }
        }
        for (o, c) in super::meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            let k = c.n_dof();
            if (o..o + k).contains(&g) {
                let mut dq = vec![0.0; k];
                dq[g - o] = eps;
                let mut v = vec![0.0; k];
                c.velocity(&mut v);
                c.set_trial(&dq, &v);
                return;
            }
        }
    }
}
