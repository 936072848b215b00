//! Static equilibrium of the system (the lines' catenary shapes, a moored body's offset) by
//! Newton's method on the same assembly as the dynamics, with velocities and accelerations zero:
//!
//! ```text
//! [[K, Φ_qᵀ], [Φ_q, 0]] [Δq; Δλ] = [Q(q) − Φ_qᵀ λ; −Φ(q)],   K = −∂Q/∂q,
//! ```
//!
//! Q the owners' own forces and the loads in their static form (still water: no wave excitation,
//! no radiation memory, no wave kinematics). The increments are applied on each owner's manifold
//! (q ← q ⊕ α Δq) with a backtracking step α ∈ {1, ½, ¼, …} that keeps the force residual from
//! growing (the contact of a line with the seabed and its slack parts make the problem
//! non-smooth) or passes Deuflhard's natural monotonicity test: the simplified correction
//! Δ̄ = H⁻¹ r(q ⊕ α Δq) with the same factors contracts, max|Δ̄| ≤ (1 − α/2) max|Δq| — the
//! affine-invariant test that accepts a beam's Newton steps, whose additive position update
//! stretches the stiff axis (the force residual grows) while the deformation converges. Bodies
//! can be held at their poses (the lines settle around them: the state
//! before a decay test) or free. Converged when the update max |α Δq| and the constraint
//! violation are below the tolerance.

use super::super::error::SolverError;
use super::super::joint::{Attachment, JointType, Row};
use super::super::owner::{DofOwner, Krm, View};
use super::System;

/// Settings of [`System::solve_static`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticOptions {
    /// Tolerance on the position update (m, or rad; slopes are dimensionless) and on |Φ|.
    /// Default 1e-8.
    pub tolerance: f64,
    /// Newton iteration limit. Default 200.
    pub max_iterations: usize,
    /// Hold the rigid bodies at their current poses (only the meshes move). Default true.
    pub hold_bodies: bool,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            tolerance: 1e-8,
            max_iterations: 200,
            hold_bodies: true,
        }
    }
}

/// What a static solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StaticReport {
    /// Newton iterations taken.
    pub iterations: usize,
    /// Largest force residual at the end (N or N·m).
    pub residual: f64,
}

impl System {
    /// The largest |residual| over the free (not held) dof: forces, not the constraint rows.
    fn static_force_residual(&self, held: &[bool]) -> f64 {
        let n = self.layout.n;
        self.rhs[..n]
            .iter()
            .zip(held)
            .filter(|(_, &h)| !h)
            .fold(0.0f64, |m, (r, _)| m.max(r.abs()))
    }

    /// Evaluates the static residual at the current state into `self.rhs` (held dof zeroed).
    fn static_residual(&mut self, held: &[bool]) -> Result<(), SolverError> {
        self.evaluate(self.t)?;
        self.residual(1.0, true);
        for (r, &h) in self.rhs.iter_mut().zip(held) {
            if h {
                *r = 0.0;
            }
        }
        Ok(())
    }

    /// Deuflhard's natural monotonicity test for the step α Δq just taken (module docs), with
    /// the current factors and `self.rhs` the residual at the new state.
    fn natural_monotonicity(&mut self, dq: &[f64], alpha: f64) -> Result<bool, SolverError> {
        let n = self.layout.n;
        let mut xb = self.rhs.clone();
        if !self.lin.solve_with_last_factors(&mut xb)? {
            return Ok(false);
        }
        let full = dq[..n].iter().fold(0.0f64, |w, v| w.max(v.abs()));
        let simplified = xb[..n].iter().fold(0.0f64, |w, v| w.max(v.abs()));
        Ok(simplified.is_finite() && simplified <= (1.0 - 0.5 * alpha) * full)
    }

    /// q ← q_start ⊕ α dq for every owner (velocities zero).
    fn static_move(&mut self, dq: &[f64], alpha: f64) {
        let n = self.layout.n;
        let scaled: Vec<f64> = dq[..n].iter().map(|x| alpha * x).collect();
        let zeros = vec![0.0; n];
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if let Some(o) = self.layout.body(i) {
                b.set_trial(&scaled[o..o + 6], &zeros[o..o + 6]);
            }
        }
        for (o, c) in super::meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            let k = c.n_dof();
            c.set_trial(&scaled[o..o + k], &zeros[o..o + k]);
        }
    }

    /// Moves each cable so that its pinned end nodes are where their pins are (after bodies were
    /// moved): node i at arc length sᵢ shifts by (1 − sᵢ/L) Δ_A + (sᵢ/L) Δ_B, its slope by
    /// (Δ_B − Δ_A)/L, Δ the gaps at the two ends. The shape then starts the static solve from a
    /// state that satisfies the joints (the force residual measures its progress).
    pub fn conform_cables_to_pins(&mut self) {
        let view = View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: true,
        };
        let mut gaps: Vec<[[f64; 3]; 2]> = vec![[[0.0; 3]; 2]; self.cables.len()];
        for (j, &(_, _, k)) in self.joints.iter().zip(&self.joint_dofs) {
            if j.kind != JointType::Spherical {
                continue;
            }
            let Attachment::CableNode { cable, node } = j.a else {
                continue;
            };
            let mut rows = [Row::default(); 3];
            j.evaluate(&view, &mut rows);
            let _ = k;
            let last = self.cables[cable].n_nodes() - 1;
            let end = if node == 0 {
                0
            } else if node == last {
                1
            } else {
                continue;
            };
            // Φ = p_b − p_a: the node must move by +Φ
            gaps[cable][end] = [rows[0].value, rows[1].value, rows[2].value];
        }
        for (c, g) in self.cables.iter_mut().zip(&gaps) {
            if g == &[[0.0; 3]; 2] {
                continue;
            }
            let total = c.length();
            let mut s = 0.0;
            for i in 0..c.n_nodes() {
                let f = s / total;
                for d in 0..3 {
                    c.q[6 * i + d] += (1.0 - f) * g[0][d] + f * g[1][d];
                    c.q[6 * i + 3 + d] += (g[1][d] - g[0][d]) / total;
                }
                if i < c.n_elements() {
                    s += c.lengths[i];
                }
            }
        }
    }

    /// Solves for the static equilibrium from the current state (module docs), after
    /// [`System::conform_cables_to_pins`]. The state is left at the equilibrium, at rest; the next
    /// step re-initializes the accelerations.
    pub fn solve_static(&mut self, opts: &StaticOptions) -> Result<StaticReport, SolverError> {
        if !self.pattern_ready {
            self.set_pattern()?;
        }
        self.conform_cables_to_pins();
        let n = self.layout.n;
        let m = self.m;
        let mut held = vec![false; n + m];
        if opts.hold_bodies {
            for o in self.layout.bodies.iter().flatten() {
                held[*o..*o + 6].iter_mut().for_each(|h| *h = true);
            }
            // a joint between held bodies (or a held body and the ground: a turbine's shaft)
            // has nothing left to constrain: its rows are held too
            for (j, (a, b, first)) in self.joints.iter().zip(&self.joint_dofs) {
                let side_held = |s: &super::SideDofs| {
                    [s.trans, s.rot].iter().all(|o| o.is_none_or(|o| held[o]))
                };
                if side_held(a) && side_held(b) {
                    held[n + first..n + first + j.rows()]
                        .iter_mut()
                        .for_each(|h| *h = true);
                }
            }
        }
        self.statics = true;
        self.initialized = false;
        self.factored_h = 0.0;
        self.a.iter_mut().for_each(|x| *x = 0.0);
        // held bodies keep their initial velocities (a spinning rotor) for the dynamics after
        let twists: Vec<super::super::body::Twist> = self.bodies.iter().map(|b| b.twist).collect();
        for b in self.bodies.iter_mut() {
            b.twist = Default::default();
        }
        for c in self.cables.iter_mut() {
            c.v.iter_mut().for_each(|x| *x = 0.0);
        }
        for b in self.beams.iter_mut() {
            b.v.iter_mut().for_each(|x| *x = 0.0);
        }
        let result = self.static_newton(opts, &held);
        self.statics = false;
        if opts.hold_bodies {
            for (b, t) in self.bodies.iter_mut().zip(twists) {
                b.twist = t;
            }
        }
        // the loads' outputs at the equilibrium in their dynamic form
        self.evaluate(self.t)?;
        result
    }

    /// Newton iterations on K Δq = r (module docs), regularized when needed by the mass:
    /// K + μ M, the implicit form of dynamic relaxation (a pseudo-time step 1/√μ). μ starts at
    /// 0; a singular matrix (a line without tension: no transverse stiffness) or a step that
    /// does not reduce the force residual (beyond its round-off, 1e-10 of the largest force)
    /// raises it (to [`RELAXATION_START`], then ×10), a full step lowers it ÷100 (to 0 below
    /// 1e-6 of the start). Converged only with μ = 0 and a Newton update below the tolerance.
    fn static_newton(
        &mut self,
        opts: &StaticOptions,
        held: &[bool],
    ) -> Result<StaticReport, SolverError> {
        let n = self.layout.n;
        let m = self.m;
        let mut x = vec![0.0; n + m];
        let mut report = StaticReport::default();
        self.static_residual(held)?;
        let mut res = self.static_force_residual(held);
        // the round-off level of the force residual: changes below it are not progress or loss
        let floor = 1e-10 * self.q_vec.iter().fold(res, |m, v| m.max(v.abs()));
        let mut mu = 0.0f64;
        for it in 0..opts.max_iterations.max(1) {
            report.iterations = it + 1;
            if !self.static_update(mu, held, &mut x) {
                if mu >= RELAXATION_LIMIT {
                    return Err(SolverError::Singular {
                        detail: "static equilibrium: a free body or line part without stiffness \
                                 (a body with no mooring in some direction, a slack line)"
                            .into(),
                    });
                }
                mu = raised(mu);
                continue;
            }
            let Some(alpha) = self.static_backtrack(&x, held, &mut res, floor)? else {
                if mu >= RELAXATION_LIMIT {
                    break;
                }
                mu = raised(mu);
                continue;
            };
            let dq = x[..n].iter().fold(0.0f64, |w, v| w.max(v.abs()));
            let phi = self.rows.iter().fold(0.0f64, |w, r| w.max(r.value.abs()));
            report.residual = res;
            if mu == 0.0 && dq <= opts.tolerance && phi <= opts.tolerance {
                return Ok(report);
            }
            if alpha == 1.0 && mu > 0.0 {
                mu = if mu <= 1e-6 * RELAXATION_START {
                    0.0
                } else {
                    mu / 100.0
                };
            }
        }
        Err(SolverError::NotConverged {
            t: self.t,
            update: f64::NAN,
            violation: self.rows.iter().fold(0.0f64, |w, r| w.max(r.value.abs())),
            iterations: report.iterations,
        })
    }

    /// The Newton update of [`System::static_newton`] into `x`: K + μM and the constraint rows
    /// at the current state, the held rows made identity rows. False when the matrix is singular
    /// or the solution inaccurate.
    fn static_update(&mut self, mu: f64, held: &[bool], x: &mut [f64]) -> bool {
        let n = self.layout.n;
        let m = self.m;
        // K + μM and the constraint rows at the current state
        let mut lin = std::mem::take(&mut self.lin);
        lin.begin(n + m);
        self.assemble_into(
            Krm {
                k: 1.0,
                r: 0.0,
                m: mu,
            },
            true,
            &mut lin,
        );
        for (r, &h) in held.iter().enumerate() {
            if h {
                lin.set_identity_row(r);
            }
        }
        x.copy_from_slice(&self.rhs);
        let solved = lin.solve(x).is_ok() && lin.solution_is_accurate(x, &self.rhs);
        self.lin = lin;
        solved
    }

    /// Backtracking along the update `x` (halving the step up to 7 times) to keep the force
    /// residual `res` from growing beyond `floor`: the accepted step length (and `res` set to
    /// the new residual), or `None` with the state put back to the start of the iteration.
    fn static_backtrack(
        &mut self,
        x: &[f64],
        held: &[bool],
        res: &mut f64,
        floor: f64,
    ) -> Result<Option<f64>, SolverError> {
        let n = self.layout.n;
        let m = self.m;
        // backtracking: keep the force residual from growing
        for b in self.bodies.iter_mut() {
            b.begin_step();
        }
        for (_, c) in super::meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            c.begin_step();
        }
        let lambda0 = self.lambda.clone();
        let mut alpha = 1.0;
        for _ in 0..7 {
            self.static_move(x, alpha);
            for r in 0..m {
                self.lambda[r] = lambda0[r] + alpha * x[n + r];
            }
            self.static_residual(held)?;
            let new_res = self.static_force_residual(held);
            if new_res <= *res + floor || self.natural_monotonicity(x, alpha)? {
                *res = new_res;
                return Ok(Some(alpha));
            }
            alpha *= 0.5;
        }
        // back to the start of the iteration, more relaxation
        self.static_move(x, 0.0);
        self.lambda.copy_from_slice(&lambda0);
        self.static_residual(held)?;
        Ok(None)
    }
}

/// The next relaxation factor after a failed iterate: [`RELAXATION_START`] from 0, else ×10.
fn raised(mu: f64) -> f64 {
    if mu == 0.0 {
        RELAXATION_START
    } else {
        10.0 * mu
    }
}

/// First mass factor μ (1/s²) of the relaxation in [`System::solve_static`]: a pseudo-time
/// step of 10 s, about the slowest periods of moored structures.
pub const RELAXATION_START: f64 = 1e-2;
/// Largest μ tried before the static solve gives up (pseudo-time step 1 ms).
pub const RELAXATION_LIMIT: f64 = 1e6;
