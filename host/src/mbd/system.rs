//! The assembled multibody system and its time step.

use super::body::{Pose, RigidBody, Twist};
use super::integrator::GeneralizedAlpha;
use super::item::DofItem;
use super::joint::{Joint, Row};
use super::linsolve::SparseSystem;
use super::reduced::Reduced;
use super::rotation::cardan_xyz;
use std::cell::Cell;
use super::pto::{Pto, PtoState};
use crate::coupling::{HydroCoupling, HydroOut};

/// The (BEM body, dof offset) pairs of every two hydrodynamic bodies that own dof: the blocks
/// of A∞ that enter the mass matrix (fixed bodies own none, so their rows and columns drop out).
fn free_hydro_pairs<'a>(body_of_bem: &'a [usize], offsets: &'a [Option<usize>]) -> impl Iterator<Item = (usize, usize, usize, usize)> + 'a {
    let free = move || body_of_bem.iter().enumerate().filter_map(move |(b, &s)| offsets[s].map(|o| (b, o)));
    free().flat_map(move |(bi, oi)| free().map(move |(bj, oj)| (bi, oi, bj, oj)))
}

/// Newton statistics of one step.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepReport {
    pub iterations: usize,
    pub constraint_error: f64,
}

/// Bodies, joints, PTOs and the hydrodynamics, with the integrator state.
pub struct System {
    pub bodies: Vec<RigidBody>,
    pub joints: Vec<Joint>,
    pub ptos: Vec<Pto>,
    pub gravity: f64,
    pub hydro: Option<Box<dyn HydroCoupling>>,
    /// For each BEM body (0-based), the system body that carries it.
    pub body_of_bem: Vec<usize>,
    pub scheme: GeneralizedAlpha,
    /// Newton tolerance (position increments, m or rad; constraint violation).
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Step in joint coordinates when the joints lock every rotation ([`super::reduced`]);
    /// default true. False forces the full saddle-point solve (tests compare the two).
    pub joint_coordinates: bool,
    // --- derived layout
    offsets: Vec<Option<usize>>,
    n: usize,
    m: usize,
    // --- integrator state
    pub t: f64,
    a: Vec<f64>,
    abar: Vec<f64>,
    lambda: Vec<f64>,
    // --- scratch
    poses_n: Vec<Pose>,
    twists_n: Vec<Twist>,
    rows: Vec<Row>,
    q_bem: Vec<f64>,
    v_bem: Vec<f64>,
    pub hydro_out: HydroOut,
    pub pto_states: Vec<PtoState>,
    q_vec: Vec<f64>,
    rhs: Vec<f64>,
    lin: SparseSystem,
    initialized: bool,
    poses: Vec<Pose>,
    twists: Vec<Twist>,
    a_n: Vec<f64>,
    abar_n: Vec<f64>,
    abar1: Vec<f64>,
    x: Vec<f64>,
    /// The joint-coordinate form, built at initialization when it applies.
    reduced: Option<Reduced>,
    /// Per body: the Cardan angles of its orientation and the quaternion (bits) they belong to
    /// ([`System::body_coordinates`]).
    angles: Vec<Cell<([u64; 4], [f64; 3])>>,
    jac: Vec<f64>,
    /// The converged accelerations of the two steps before the last, a_{n−1} and a_{n−2}, how
    /// many of them are valid, and the step they were taken with ([`System::step`]'s predictor).
    a_prev: [Vec<f64>; 2],
    prev_count: usize,
    prev_h: f64,
}

impl System {
    /// Builds the system. `body_of_bem[b]` names the system body carrying BEM body b.
    pub fn new(bodies: Vec<RigidBody>, joints: Vec<Joint>, ptos: Vec<Pto>, gravity: f64, hydro: Option<Box<dyn HydroCoupling>>, body_of_bem: Vec<usize>, rho_inf: f64, tolerance: f64, max_iterations: usize) -> System {
        let mut offsets = Vec::with_capacity(bodies.len());
        let mut n = 0;
        for b in &bodies {
            if b.n_dof() > 0 {
                offsets.push(Some(n));
                n += b.n_dof();
            } else {
                offsets.push(None);
            }
        }
        let m = joints.iter().map(|j| j.rows()).sum();
        let nb = hydro.as_ref().map(|h| h.n_bodies()).unwrap_or(0);
        let poses_n: Vec<Pose> = bodies.iter().map(|b| b.pose).collect();
        let poses_len = poses_n.len();
        let twists_n = bodies.iter().map(|b| b.twist).collect();
        System {
            pto_states: vec![PtoState::default(); ptos.len()],
            bodies,
            joints,
            ptos,
            gravity,
            hydro,
            body_of_bem,
            scheme: GeneralizedAlpha::new(rho_inf),
            tolerance,
            max_iterations,
            joint_coordinates: true,
            offsets,
            n,
            m,
            t: 0.0,
            a: vec![0.0; n],
            abar: vec![0.0; n],
            lambda: vec![0.0; m],
            poses_n,
            twists_n,
            rows: vec![Row::default(); m],
            q_bem: vec![0.0; 6 * nb],
            v_bem: vec![0.0; 6 * nb],
            hydro_out: HydroOut::zeros(6 * nb),
            q_vec: vec![0.0; n],
            rhs: vec![0.0; n + m],
            lin: SparseSystem::default(),
            initialized: false,
            poses: Vec::new(),
            twists: Vec::new(),
            a_n: vec![0.0; n],
            abar_n: vec![0.0; n],
            abar1: vec![0.0; n],
            x: vec![0.0; n + m],
            reduced: None,
            jac: vec![0.0; n * m],
            angles: vec![Cell::new(([u64::MAX; 4], [0.0; 3])); poses_len],
            a_prev: [vec![0.0; n], vec![0.0; n]],
            prev_count: 0,
            prev_h: 0.0,
        }
    }

    /// Body `i`'s (x, y, z, roll, pitch, yaw), as [`Pose::coordinates`] (bit-identical): the
    /// angles (a rotation matrix, three atan2/asin) are recomputed only when the orientation
    /// changed since the last call — never for a body that only translates.
    pub fn body_coordinates(&self, i: usize) -> [f64; 6] {
        let p = &self.bodies[i].pose;
        let q = p.q.coords;
        let key = [q.x.to_bits(), q.y.to_bits(), q.z.to_bits(), q.w.to_bits()];
        let (k, a) = self.angles[i].get();
        let a = if k == key {
            a
        } else {
            let a = cardan_xyz(&p.q);
            self.angles[i].set((key, a));
            a
        };
        [p.r.x, p.r.y, p.r.z, a[0], a[1], a[2]]
    }

    /// Number of dof (6 per free body) and of constraint rows.
    pub fn sizes(&self) -> (usize, usize) {
        (self.n, self.m)
    }

    /// Offset of body `i`'s dof, None when fixed.
    pub fn offset(&self, i: usize) -> Option<usize> {
        self.offsets[i]
    }

    /// Lagrange multipliers of joint `j` → the reaction (force, moment about the CG) that the
    /// joint exerts on its second body (or on its first when the second is the ground):
    /// −Φ_qᵀλ restricted to that body.
    pub fn joint_reaction(&self, j: usize) -> [f64; 6] {
        let start: usize = self.joints[..j].iter().map(|x| x.rows()).sum();
        let joint = &self.joints[j];
        let on_b = joint.b.body.is_some();
        let mut out = [0.0; 6];
        for r in 0..joint.rows() {
            let row = &self.rows[start + r];
            let jac = if on_b { &row.jb } else { &row.ja };
            for d in 0..6 {
                out[d] -= jac[d] * self.lambda[start + r];
            }
        }
        out
    }

    /// Largest constraint violation max |Φ| of each joint (name, value) at the current poses.
    pub fn joint_violations(&mut self) -> Vec<(String, f64)> {
        let poses: Vec<Pose> = self.bodies.iter().map(|b| b.pose).collect();
        let mut k = 0;
        let mut out = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let r = j.rows();
            j.evaluate(&poses, &mut self.rows[k..k + r]);
            out.push((j.name.clone(), self.rows[k..k + r].iter().fold(0.0f64, |w, x| w.max(x.value.abs()))));
            k += r;
        }
        out
    }

    /// Largest constraint violation |Φ| at the current poses.
    pub fn constraint_error(&mut self) -> f64 {
        let poses: Vec<Pose> = self.bodies.iter().map(|b| b.pose).collect();
        let mut k = 0;
        let mut worst = 0.0f64;
        for j in &self.joints {
            let r = j.rows();
            j.evaluate(&poses, &mut self.rows[k..k + r]);
            worst = self.rows[k..k + r].iter().fold(worst, |w, x| w.max(x.value.abs()));
            k += r;
        }
        worst
    }

    /// Total mechanical energy ½vᵀMv + m g z (without hydrodynamics), for tests.
    pub fn mechanical_energy(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| !b.fixed)
            .map(|b| {
                let jw = b.inertia_world();
                0.5 * b.mass * b.twist.v.norm_squared() + 0.5 * b.twist.w.dot(&(jw * b.twist.w)) + b.mass * self.gravity * b.pose.r.z
            })
            .sum()
    }

    /// Generalized forces Q at the bodies' current poses/twists and time t (into `self.q_vec`),
    /// the constraint rows (into `self.rows`), and the hydro forces (into `self.hydro_out`).
    fn evaluate(&mut self, t: f64) -> Result<(), String> {
        self.evaluate_forces(t)?;
        self.evaluate_joints();
        Ok(())
    }

    /// The constraint rows Φ, Φ_q at the bodies' current poses (into `self.rows`).
    fn evaluate_joints(&mut self) {
        let poses = std::mem::take(&mut self.poses);
        let mut k = 0;
        for j in &self.joints {
            let r = j.rows();
            j.evaluate(&poses, &mut self.rows[k..k + r]);
            k += r;
        }
        self.poses = poses;
    }

    /// [`System::evaluate`] without the constraint rows (refreshes `self.poses`, which
    /// [`System::evaluate_joints`] reads).
    fn evaluate_forces(&mut self, t: f64) -> Result<(), String> {
        let mut poses = std::mem::take(&mut self.poses);
        let mut twists = std::mem::take(&mut self.twists);
        poses.clear();
        twists.clear();
        poses.extend(self.bodies.iter().map(|b| b.pose));
        twists.extend(self.bodies.iter().map(|b| b.twist));
        self.q_vec.iter_mut().for_each(|x| *x = 0.0);
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.offsets[i] else { continue };
            b.own_forces(self.gravity, &mut self.q_vec[o..o + 6]);
            // extra linear damping / stiffness: F = −C V − K (q − q_eq)
            if b.linear_damping.is_none() && b.linear_stiffness.is_none() {
                continue;
            }
            let disp = if b.linear_stiffness.is_some() { b.displacement() } else { [0.0; 6] };
            let vel = b.twist.to_array();
            for r in 0..6 {
                let mut f = 0.0;
                if let Some(c) = &b.linear_damping {
                    f -= (0..6).map(|c2| c[r][c2] * vel[c2]).sum::<f64>();
                }
                if let Some(k) = &b.linear_stiffness {
                    f -= (0..6).map(|c2| k[r][c2] * disp[c2]).sum::<f64>();
                }
                self.q_vec[o + r] += f;
            }
        }
        // hydrodynamics: positions (x, y, z, Cardan angles) and world velocities of every BEM body
        if self.hydro.is_some() {
            self.fill_hydro_inputs();
        }
        if let Some(h) = self.hydro.as_mut() {
            h.forces(t, &self.q_bem, &self.v_bem, &mut self.hydro_out)?;
            for (bb, &sb) in self.body_of_bem.iter().enumerate() {
                if let Some(o) = self.offsets[sb] {
                    for d in 0..6 {
                        self.q_vec[o + d] += self.hydro_out.total[6 * bb + d];
                    }
                }
            }
        }
        // PTOs: ±j_kᵀ F
        for (p, pto) in self.ptos.iter().enumerate() {
            let st = pto.evaluate(&poses, &twists);
            if let Some(i) = pto.a.0 {
                if let Some(o) = self.offsets[i] {
                    for d in 0..6 {
                        self.q_vec[o + d] -= st.ja[d] * st.force;
                    }
                }
            }
            if let Some(i) = pto.b.0 {
                if let Some(o) = self.offsets[i] {
                    for d in 0..6 {
                        self.q_vec[o + d] += st.jb[d] * st.force;
                    }
                }
            }
            self.pto_states[p] = st;
        }
        self.poses = poses;
        self.twists = twists;
        Ok(())
    }

    /// Assembles [[M + cc·C + kk·K, Φ_qᵀ], [Φ_q, 0]] into the sparse system.
    fn assemble(&mut self, cc: f64, kk: f64) {
        let mut lin = std::mem::take(&mut self.lin);
        lin.begin(self.n + self.m);
        self.assemble_into(cc, kk, true, |r, c, v| lin.add(r, c, v));
        self.lin = lin;
    }

    /// The entries (row, column, value) of the Newton matrix [[M + cc·C + kk·K, Φ_qᵀ], [Φ_q, 0]]
    /// (duplicates to be summed), passed to `add`; the constraint rows and columns only when
    /// `constraints` (the joint-coordinate step needs the n × n block alone).
    fn assemble_into(&self, cc: f64, kk: f64, constraints: bool, mut add: impl FnMut(usize, usize, f64)) {
        let n = self.n;
        // masses
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.offsets[i] else { continue };
            let mut local = [0.0; 36];
            b.mass(&mut local);
            for r in 0..6 {
                for c in 0..6 {
                    add(o + r, o + c, local[r * 6 + c]);
                }
            }
            if let Some(cm) = &b.linear_damping {
                for r in 0..6 {
                    for c in 0..6 {
                        add(o + r, o + c, cc * cm[r][c]);
                    }
                }
            }
            if let Some(km) = &b.linear_stiffness {
                for r in 0..6 {
                    for c in 0..6 {
                        add(o + r, o + c, kk * km[r][c]);
                    }
                }
            }
        }
        // A∞ with its full body-to-body blocks, and the hydrostatic stiffness
        if let Some(h) = self.hydro.as_ref() {
            let am = h.added_mass().as_standard_layout();
            let cols = am.ncols();
            let am = am.as_slice().unwrap_or(&[]);
            for (bi, oi, bj, oj) in free_hydro_pairs(&self.body_of_bem, &self.offsets) {
                for r in 0..6 {
                    let row = &am[(6 * bi + r) * cols + 6 * bj..][..6];
                    for (c, &v) in row.iter().enumerate() {
                        add(oi + r, oj + c, v);
                    }
                }
            }
            for (bi, &si) in self.body_of_bem.iter().enumerate() {
                let Some(oi) = self.offsets[si] else { continue };
                let k = h.stiffness(bi);
                for r in 0..6 {
                    for c in 0..6 {
                        add(oi + r, oi + c, kk * k[r][c]);
                    }
                }
            }
        }
        // PTO tangents: (kk·k + cc·c) jᵀ j over both sides
        for (p, pto) in self.ptos.iter().enumerate() {
            let st = &self.pto_states[p];
            let (k, c) = pto.tangent(st);
            let w = kk * k + cc * c;
            if w == 0.0 {
                continue;
            }
            let sides = [(pto.a.0, -1.0, st.ja), (pto.b.0, 1.0, st.jb)];
            for (bi, si, ji) in sides {
                let Some(oi) = bi.and_then(|i| self.offsets[i]) else { continue };
                for (bj, sj, jj) in sides {
                    let Some(oj) = bj.and_then(|i| self.offsets[i]) else { continue };
                    for r in 0..6 {
                        for c2 in 0..6 {
                            add(oi + r, oj + c2, w * si * sj * ji[r] * jj[c2]);
                        }
                    }
                }
            }
        }
        if !constraints {
            return;
        }
        // constraints
        let mut k = 0;
        for j in &self.joints {
            for r in 0..j.rows() {
                let row = self.rows[k + r];
                for (side, jac) in [(j.a.body, row.ja), (j.b.body, row.jb)] {
                    let Some(o) = side.and_then(|i| self.offsets[i]) else { continue };
                    for d in 0..6 {
                        add(n + k + r, o + d, jac[d]);
                        add(o + d, n + k + r, jac[d]);
                    }
                }
            }
            k += j.rows();
        }
    }

    /// Residual M a + Φ_qᵀλ − Q into rhs[..n] (negated: rhs = Q − M a − Φ_qᵀλ), constraint rows
    /// −Φ·scale into rhs[n..]. `multipliers` = false leaves out Φ_qᵀλ (the joint-coordinate
    /// step, where λ = 0 during the iterations).
    fn residual(&mut self, scale: f64, multipliers: bool) {
        let n = self.n;
        self.rhs[..n].copy_from_slice(&self.q_vec[..n]);
        // − M a (body masses and A∞)
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.offsets[i] else { continue };
            b.subtract_mass_times(&self.a[o..o + 6], &mut self.rhs[o..o + 6]);
        }
        if let Some(h) = self.hydro.as_ref() {
            let am = h.added_mass().as_standard_layout();
            let cols = am.ncols();
            let am = am.as_slice().unwrap_or(&[]);
            for (bi, oi, bj, oj) in free_hydro_pairs(&self.body_of_bem, &self.offsets) {
                let a = &self.a[oj..oj + 6];
                for r in 0..6 {
                    let row = &am[(6 * bi + r) * cols + 6 * bj..][..6];
                    let s: f64 = row.iter().zip(a).map(|(x, y)| x * y).sum();
                    self.rhs[oi + r] -= s;
                }
            }
        }
        let mut k = 0;
        for j in &self.joints {
            for r in 0..j.rows() {
                let row = &self.rows[k + r];
                if multipliers {
                    for (side, jac) in [(j.a.body, &row.ja), (j.b.body, &row.jb)] {
                        let Some(o) = side.and_then(|i| self.offsets[i]) else { continue };
                        for d in 0..6 {
                            self.rhs[o + d] -= jac[d] * self.lambda[k + r];
                        }
                    }
                }
                self.rhs[n + k + r] = -row.value * scale;
            }
            k += j.rows();
        }
    }

    /// Consistent initial accelerations: solve [[M, Φ_qᵀ], [Φ_q, 0]] [a; λ] = [Q; 0] at t0
    /// (exact for bodies starting at rest; the velocity-product term of Φ̈ is neglected otherwise).
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        self.t = t0;
        self.evaluate(t0)?;
        self.a.iter_mut().for_each(|x| *x = 0.0);
        self.lambda.iter_mut().for_each(|x| *x = 0.0);
        self.assemble(0.0, 0.0);
        self.residual(0.0, true);
        let mut x = std::mem::take(&mut self.x);
        x.copy_from_slice(&self.rhs);
        self.lin.solve(&mut x)?;
        self.a.copy_from_slice(&x[..self.n]);
        self.lambda.copy_from_slice(&x[self.n..]);
        self.x = x;
        self.abar.copy_from_slice(&self.a);
        self.prev_count = 0;
        self.reduced = None;
        if self.joint_coordinates {
            self.fill_jacobian();
            let mut rotational = vec![false; self.n];
            for o in self.offsets.iter().flatten() {
                rotational[o + 3..o + 6].iter_mut().for_each(|x| *x = true);
            }
            self.reduced = Reduced::new(&self.jac, self.m, self.n, &rotational);
        }
        self.initialized = true;
        Ok(())
    }

    /// True when the steps run in joint coordinates ([`super::reduced`]).
    pub fn uses_joint_coordinates(&self) -> bool {
        self.reduced.is_some()
    }

    /// Φ_q (m × n, row-major) of the current constraint rows into `self.jac`.
    fn fill_jacobian(&mut self) {
        let n = self.n;
        self.jac.iter_mut().for_each(|x| *x = 0.0);
        let mut k = 0;
        for j in &self.joints {
            for r in 0..j.rows() {
                let row = &self.rows[k + r];
                for (side, jac) in [(j.a.body, &row.ja), (j.b.body, &row.jb)] {
                    let Some(o) = side.and_then(|i| self.offsets[i]) else { continue };
                    for d in 0..6 {
                        self.jac[(k + r) * n + o + d] += jac[d];
                    }
                }
            }
            k += j.rows();
        }
    }

    /// Hydro inputs/outputs and PTO states at the current state (after a step, for outputs).
    pub fn refresh_outputs(&mut self) -> Result<(), String> {
        self.evaluate(self.t)
    }

    /// Positions (x, y, z, Cardan angles) and world velocities of every BEM body into
    /// `q_bem`, `v_bem`.
    fn fill_hydro_inputs(&mut self) {
        for bb in 0..self.body_of_bem.len() {
            let sb = self.body_of_bem[bb];
            let c = self.body_coordinates(sb);
            let v = self.bodies[sb].twist.to_array();
            self.q_bem[6 * bb..6 * bb + 6].copy_from_slice(&c);
            self.v_bem[6 * bb..6 * bb + 6].copy_from_slice(&v);
        }
    }

    /// Commits the current state to the hydrodynamic history and advances it to t + h.
    pub fn commit_hydro(&mut self, h: f64) -> Result<(), String> {
        if self.hydro.is_some() {
            self.fill_hydro_inputs();
        }
        if let Some(hy) = self.hydro.as_mut() {
            hy.commit(self.t, &self.q_bem, &self.v_bem, h)?;
        }
        Ok(())
    }

    /// One generalized-α step of size h (see [`super::integrator`]). The caller commits the
    /// hydrodynamic history at t_n first ([`System::commit_hydro`]).
    pub fn step(&mut self, h: f64) -> Result<StepReport, String> {
        if !self.initialized {
            self.initialize(self.t)?;
        }
        let t1 = self.t + h;
        for (i, b) in self.bodies.iter().enumerate() {
            self.poses_n[i] = b.pose;
            self.twists_n[i] = b.twist;
        }
        let mut a_n = std::mem::take(&mut self.a_n);
        let mut abar_n = std::mem::take(&mut self.abar_n);
        let mut abar1 = std::mem::take(&mut self.abar1);
        let mut x = std::mem::take(&mut self.x);
        a_n.copy_from_slice(&self.a);
        abar_n.copy_from_slice(&self.abar);
        if self.prev_h != h {
            self.prev_count = 0;
        }
        if self.prev_count >= 2 {
            // predictor: the quadratic through the last three converged accelerations,
            // a_{n+1} ≈ 3a_n − 3a_{n−1} + a_{n−2} (error O(h³ a⁗)); on a smooth motion the first
            // Newton update is then already below the tolerance and the step converges in one
            // iterate instead of two (the starting value a_n is an O(h ȧ) guess)
            let [p1, p2] = &self.a_prev;
            for i in 0..self.n {
                self.a[i] = 3.0 * a_n[i] - 3.0 * p1[i] + p2[i];
            }
        }
        let mut report = StepReport::default();
        let mut result = Ok(false);
        if self.reduced.is_some() {
            result = self.newton_reduced(h, t1, &a_n, &abar_n, &mut abar1, &mut x, &mut report);
            if let Ok(false) = result {
                // not converged in joint coordinates (|Φ| drifted past the tolerance, or a
                // strongly nonlinear step): this step takes the full solve from the start
                self.a.copy_from_slice(&a_n);
            }
        }
        let result = match result {
            Ok(true) => Ok(()),
            Ok(false) => self.newton(h, t1, &a_n, &abar_n, &mut abar1, &mut x, &mut report),
            Err(e) => Err(e),
        };
        if result.is_ok() {
            // the final state from the converged a_{n+1}
            self.trial_state(h, &a_n, &abar_n, &mut abar1);
        }
        self.a_n = a_n;
        self.abar_n = abar_n;
        self.x = x;
        if let Err(e) = result {
            self.abar1 = abar1;
            return Err(e);
        }
        self.abar.copy_from_slice(&abar1);
        self.abar1 = abar1;
        self.t = t1;
        // a_n joins the predictor's history
        self.a_prev.swap(0, 1);
        self.a_prev[0].copy_from_slice(&self.a_n);
        self.prev_count = (self.prev_count + 1).min(2);
        self.prev_h = h;
        Ok(report)
    }

    /// Bodies' poses and twists for the trial a_{n+1} (ā, v and Δq of the generalized-α update,
    /// see [`super::integrator`]); writes ā_{n+1} into `abar1`.
    fn trial_state(&mut self, h: f64, a_n: &[f64], abar_n: &[f64], abar1: &mut [f64]) {
        let s = self.scheme;
        for i in 0..self.n {
            abar1[i] = ((1.0 - s.alpha_f) * self.a[i] + s.alpha_f * a_n[i] - s.alpha_m * abar_n[i]) / (1.0 - s.alpha_m);
        }
        for (i, b) in self.bodies.iter_mut().enumerate() {
            let Some(o) = self.offsets[i] else { continue };
            let v0 = self.twists_n[i].to_array();
            let mut v1 = [0.0; 6];
            let mut dq = [0.0; 6];
            for d in 0..6 {
                v1[d] = v0[d] + h * ((1.0 - s.gamma) * abar_n[o + d] + s.gamma * abar1[o + d]);
                dq[d] = h * v0[d] + h * h * ((0.5 - s.beta) * abar_n[o + d] + s.beta * abar1[o + d]);
            }
            b.pose = self.poses_n[i].incremented(&dq);
            b.twist = Twist::from_slice(&v1);
        }
    }

    /// Newton iterations in joint coordinates ([`super::reduced`]): the same iterates, matrix
    /// reuse and convergence test as [`System::newton`], on S Δs̈ = Nᵀ r with a = N s̈; the
    /// multipliers follow at convergence. Ok(false) when not converged in `max_iterations`.
    #[allow(clippy::too_many_arguments)]
    fn newton_reduced(&mut self, h: f64, t1: f64, a_n: &[f64], abar_n: &[f64], abar1: &mut [f64], x: &mut [f64], report: &mut StepReport) -> Result<bool, String> {
        let Some(mut red) = self.reduced.take() else { return Ok(false) };
        let s = self.scheme;
        let ca = s.c_a();
        let n = self.n;
        let kk = h * h * s.beta * ca;
        let cc = h * s.gamma * ca;
        // the multipliers are not unknowns here: r = Q − M a exactly (they are recovered below)
        self.lambda.iter_mut().for_each(|l| *l = 0.0);
        let mut out = Ok(false);
        for it in 0..self.max_iterations.max(1) {
            self.trial_state(h, a_n, abar_n, abar1);
            // the constraint rows only at convergence: nothing here depends on them (Φ_q N = 0)
            if let Err(e) = self.evaluate_forces(t1) {
                out = Err(e);
                break;
            }
            self.residual(1.0 / kk, false);
            let fresh = it != 1;
            if fresh {
                red.begin();
                self.assemble_into(cc, kk, false, |r, c, v| red.add(r, c, v));
            }
            if let Err(e) = red.solve(&self.rhs[..n], &mut x[..n], fresh) {
                out = Err(e);
                break;
            }
            let mut da = 0.0f64;
            for i in 0..n {
                self.a[i] += x[i];
                da = da.max(x[i].abs());
            }
            report.iterations = it + 1;
            if da * kk <= self.tolerance {
                // Φ at this iterate's poses: round-off of the linear constraints; past the
                // tolerance (drift), the step falls back to the full solve
                self.evaluate_joints();
                let phi = self.rows.iter().fold(0.0f64, |w, r| w.max(r.value.abs()));
                report.constraint_error = phi;
                if phi > self.tolerance {
                    break;
                }
                self.fill_jacobian();
                out = red.multipliers(&self.jac, &self.rhs[..n], &x[..n], &mut self.lambda).map(|_| true);
                break;
            }
        }
        self.reduced = Some(red);
        out
    }

    /// Newton iterations on [a_{n+1}; λ] until the position update and |Φ| are below the
    /// tolerance. The iteration matrix is assembled and factored at the first iterate of the
    /// step; the second iterate reuses those factors (simplified Newton: the residual is exact,
    /// only the matrix is that of the first iterate, which differs by the pose change of one
    /// Newton correction — the converged state is the same to the tolerance, and the second
    /// iterate costs no assembly and no factorization); any further iterate, which only a
    /// strongly nonlinear step needs, takes a fresh matrix again.
    #[allow(clippy::too_many_arguments)]
    fn newton(&mut self, h: f64, t1: f64, a_n: &[f64], abar_n: &[f64], abar1: &mut [f64], x: &mut [f64], report: &mut StepReport) -> Result<(), String> {
        let s = self.scheme;
        let ca = s.c_a();
        let n = self.n;
        let kk = h * h * s.beta * ca;
        let cc = h * s.gamma * ca;
        for it in 0..self.max_iterations.max(1) {
            self.trial_state(h, a_n, abar_n, abar1);
            self.evaluate(t1)?;
            self.residual(1.0 / kk, true);
            let phi = self.rows.iter().fold(0.0f64, |w, r| w.max(r.value.abs()));
            x.copy_from_slice(&self.rhs);
            if it != 1 || !self.lin.solve_with_last_factors(x)? {
                self.assemble(cc, kk);
                x.copy_from_slice(&self.rhs);
                self.lin.solve(x)?;
            }
            let mut da = 0.0f64;
            for i in 0..n {
                self.a[i] += x[i];
                da = da.max(x[i].abs());
            }
            for r in 0..self.m {
                self.lambda[r] += x[n + r];
            }
            report.iterations = it + 1;
            report.constraint_error = phi;
            // converged when the position change of this update and the constraint violation
            // are below the tolerance
            if da * kk <= self.tolerance && phi <= self.tolerance {
                return Ok(());
            }
            if it + 1 == self.max_iterations {
                return Err(format!("Newton did not converge at t = {t1}: position update {:.3e}, constraint violation {phi:.3e} after {} iterations (try a smaller dt)", da * kk, it + 1));
            }
        }
        Ok(())
    }
}
