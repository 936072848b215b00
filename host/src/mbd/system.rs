//! The assembled multibody system and its time step.
//!
//! The unknowns are the dof of the owners ([`super::owner::DofOwner`]: rigid bodies, then
//! cables) in the order of the [`Layout`], then the multipliers of the joints' constraint rows.
//! One Newton
//! iteration of the generalized-α step ([`super::integrator`]) evaluates
//!
//!   r = Q − M a − Φ_qᵀ λ,   Q = Σ_owners Q_own + Σ_loads Q_load,
//!   M a = Σ_owners M a + Σ_loads M_load a,
//!
//! and solves [[H, Φ_qᵀ], [Φ_q, 0]] [Δa; Δλ] = [r; −Φ/(h²βc_a)] with H = M + hγc_a R + h²βc_a K
//! assembled from the owners' mass and tangents, the loads' tangents and the joints' rows — in
//! that order, so the floating-point sums are fixed by the lists' order. The sparse structure of
//! the matrix is the union of every contributor's pattern, fixed when the system is initialized.

mod geometric;
mod snapshot;

use super::body::{Prescribed, RigidBody};
use super::error::SolverError;
use super::integrator::GeneralizedAlpha;
use super::joint::{Attachment, Joint, Row, SideDofs};
use super::linsolve::{SparseSystem, DENSE_MAX};
use super::load::Load;
use super::owner::{DofOwner, Krm, Layout, Pattern, Sink, View};
use super::reduced::Reduced;
use super::spring::BodySpring;
use crate::fea::{Beam, Cable};

#[path = "statics.rs"]
pub mod statics;
pub use statics::{StaticOptions, StaticReport};

/// Newton statistics of one step.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepReport {
    /// Newton iterations taken (≥ 1 when the step converged).
    pub iterations: usize,
    /// Largest constraint violation |Φ| at the end of the step (m or rad, as the rows).
    pub constraint_error: f64,
}

/// Modified Newton on large systems: the largest ratio of successive updates with kept factors
/// before they are refreshed.
pub const STALE_CONTRACTION: f64 = 0.25;
/// Modified Newton on large systems: kept factors serve at most this many iterates of a step.
pub const STALE_ITERATES: usize = 6;

/// Where the full solve's time goes (`hydrofmu run --timings`): wall time per phase of the
/// Newton iterations, summed over the run, and the number of fresh factorizations.
#[derive(Clone, Copy, Debug, Default)]
pub struct Profile {
    /// Trial states, loads, element forces and constraint rows (`evaluate`), and the residual.
    pub evaluate: std::time::Duration,
    /// Writing the Newton matrix into the fixed pattern (`assemble`).
    pub assemble: std::time::Duration,
    /// Numeric factorizations with their solves.
    pub factor: std::time::Duration,
    /// Solves with kept factors (modified Newton).
    pub reuse: std::time::Duration,
    /// Newton iterations of the full solve.
    pub iterations: usize,
    /// Fresh numeric factorizations of the full solve.
    pub factorizations: usize,
    /// Steps taken again with fresh factors at every iterate after modified Newton failed.
    pub retries: usize,
    /// The loads' commits (once a step: radiation history, a controller, a rotor's loads).
    pub commit: std::time::Duration,
}

/// The dense linearization of [`System::linearization`].
#[derive(Clone, Debug)]
pub struct Linearization {
    /// Number of dof.
    pub n: usize,
    /// Number of constraint rows.
    pub m: usize,
    /// K = −∂Q/∂q (n × n, row-major; N/m, N/rad, N·m/rad as the dof).
    pub k: Vec<f64>,
    /// R = −∂Q/∂v (n × n, row-major; damping units as the dof).
    pub r: Vec<f64>,
    /// M, the mass matrix (n × n, row-major; kg, kg·m, kg·m²).
    pub mass: Vec<f64>,
    /// Φ_q (m × n, row-major).
    pub jacobian: Vec<f64>,
}

/// A dense n × n sink (entries outside it ignored).
struct DenseSink {
    n: usize,
    values: Vec<f64>,
}

impl Sink for DenseSink {
    fn add(&mut self, r: usize, c: usize, v: f64) {
        if r < self.n && c < self.n {
            self.values[r * self.n + c] += v;
        }
    }
}

/// Bodies, joints and loads, with the integrator state.
pub struct System {
    /// The rigid bodies, owners of the first dof (6 per free body, in this order).
    pub bodies: Vec<RigidBody>,
    /// The cables (mooring lines), owners of their nodes' dof after the bodies'.
    pub cables: Vec<Cable>,
    /// The beams (towers, blades), owners of their nodes' dof after the cables'.
    pub beams: Vec<Beam>,
    /// The kinematic joints, whose constraint rows follow in this order.
    pub joints: Vec<Joint>,
    /// Every force that is not an owner's own: the bodies' linear springs (first, one per body
    /// that has one), then the loads given to [`System::new`] in their order.
    pub loads: Vec<Box<dyn Load>>,
    /// Gravitational acceleration g (m/s², ≥ 0, acting along −z); case file key `gravity`,
    /// default the BEM file's g, else 9.81.
    pub gravity: f64,
    /// The time integrator's coefficients (from ρ∞).
    pub scheme: GeneralizedAlpha,
    /// Newton tolerance (position increments, m or rad; constraint violation).
    pub tolerance: f64,
    /// Newton iterations allowed per step before the step fails (case file key
    /// `max_iterations`, default 20, ≥ 1).
    pub max_iterations: usize,
    /// Step in joint coordinates when the joints lock every rotation ([`super::reduced`]);
    /// default true. False forces the full saddle-point solve (tests compare the two).
    pub joint_coordinates: bool,
    /// True while a static solve runs ([`View::statics`]).
    statics: bool,
    // --- derived layout
    layout: Layout,
    m: usize,
    /// Per joint: the dof of its two sides and its first row.
    joint_dofs: Vec<(SideDofs, SideDofs, usize)>,
    // --- integrator state
    /// Current time (s).
    pub t: f64,
    a: Vec<f64>,
    abar: Vec<f64>,
    lambda: Vec<f64>,
    /// Velocities at the start of the step (all dof).
    v_n: Vec<f64>,
    // --- scratch
    rows: Vec<Row>,
    q_vec: Vec<f64>,
    rhs: Vec<f64>,
    lin: SparseSystem,
    pattern_ready: bool,
    initialized: bool,
    a_n: Vec<f64>,
    abar_n: Vec<f64>,
    abar1: Vec<f64>,
    x: Vec<f64>,
    dq: Vec<f64>,
    v1: Vec<f64>,
    /// The joint-coordinate form, built at initialization when it applies.
    reduced: Option<Reduced>,
    /// Fresh factors at every Newton iterate (the retry of a step whose modified Newton failed).
    fresh_only: bool,
    /// A turning group for modified Newton ([`System::set_turning_group`]).
    turning: Option<Turning>,
    jac: Vec<f64>,
    /// The converged accelerations of the two steps before the last, a_{n−1} and a_{n−2}, how
    /// many of them are valid, and the step they were taken with ([`System::step`]'s predictor).
    a_prev: [Vec<f64>; 2],
    prev_count: usize,
    prev_h: f64,
    /// The step size the current Newton factors belong to (0 = none).
    factored_h: f64,
    /// Sparse systems: the Newton contraction estimate η = θ/(1 − θ) of the last step that
    /// measured one ([`System::newton`]); ∞ = none yet.
    eta: f64,
    /// Where the full solve's time went so far (diagnostics).
    pub profile: Profile,
    /// Whether the steps time their phases into `profile` ([`System::set_phase_timing`]).
    time_phases: bool,
}

impl System {
    /// Builds the system. A body with `linear_damping` or `linear_stiffness` gets a
    /// [`BodySpring`] load, placed before `loads` (the hydrodynamics, PTOs, …).
    pub fn new(
        bodies: Vec<RigidBody>,
        joints: Vec<Joint>,
        loads: Vec<Box<dyn Load>>,
        gravity: f64,
        rho_inf: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> System {
        System::with_cables(
            bodies,
            Vec::new(),
            joints,
            loads,
            gravity,
            rho_inf,
            tolerance,
            max_iterations,
        )
    }

    /// [`System::new`] with cables (their dof after the bodies').
    #[allow(clippy::too_many_arguments)]
    pub fn with_cables(
        bodies: Vec<RigidBody>,
        cables: Vec<Cable>,
        joints: Vec<Joint>,
        loads: Vec<Box<dyn Load>>,
        gravity: f64,
        rho_inf: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> System {
        System::with_meshes(
            bodies,
            cables,
            Vec::new(),
            joints,
            loads,
            gravity,
            rho_inf,
            tolerance,
            max_iterations,
        )
    }

    /// [`System::new`] with cables and beams (their dof after the bodies', cables first).
    #[allow(clippy::too_many_arguments)]
    pub fn with_meshes(
        bodies: Vec<RigidBody>,
        cables: Vec<Cable>,
        beams: Vec<Beam>,
        joints: Vec<Joint>,
        loads: Vec<Box<dyn Load>>,
        gravity: f64,
        rho_inf: f64,
        tolerance: f64,
        max_iterations: usize,
    ) -> System {
        let layout = Layout::new(&bodies, &cables, &beams);
        let n = layout.n;
        let mut all: Vec<Box<dyn Load>> = Vec::with_capacity(loads.len() + bodies.len());
        for (i, b) in bodies.iter().enumerate() {
            if b.linear_damping.is_some() || b.linear_stiffness.is_some() {
                all.push(Box::new(BodySpring {
                    body: i,
                    damping: b.linear_damping,
                    stiffness: b.linear_stiffness,
                }));
            }
        }
        all.extend(loads);
        let m = joints.iter().map(|j| j.rows()).sum();
        let mut sys = System {
            bodies,
            cables,
            beams,
            joints,
            loads: all,
            gravity,
            scheme: GeneralizedAlpha::new(rho_inf),
            tolerance,
            max_iterations,
            joint_coordinates: true,
            statics: false,
            layout,
            m,
            joint_dofs: Vec::new(),
            t: 0.0,
            a: vec![0.0; n],
            abar: vec![0.0; n],
            lambda: vec![0.0; m],
            v_n: vec![0.0; n],
            rows: vec![Row::default(); m],
            q_vec: vec![0.0; n],
            rhs: vec![0.0; n + m],
            lin: SparseSystem::default(),
            pattern_ready: false,
            initialized: false,
            a_n: vec![0.0; n],
            abar_n: vec![0.0; n],
            abar1: vec![0.0; n],
            x: vec![0.0; n + m],
            dq: vec![0.0; n],
            v1: vec![0.0; n],
            reduced: None,
            fresh_only: false,
            turning: None,
            jac: vec![0.0; n * m],
            a_prev: [vec![0.0; n], vec![0.0; n]],
            prev_count: 0,
            prev_h: 0.0,
            factored_h: 0.0,
            profile: Profile::default(),
            time_phases: true,
            eta: f64::INFINITY,
        };
        sys.joint_dofs = sys.compute_joint_dofs();
        sys
    }

    fn view(&self) -> View<'_> {
        View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: self.statics,
        }
    }

    fn compute_joint_dofs(&self) -> Vec<(SideDofs, SideDofs, usize)> {
        let view = self.view();
        let mut k = 0;
        self.joints
            .iter()
            .map(|j| {
                let d = (j.a.dofs(&view), j.b.dofs(&view), k);
                k += j.rows();
                d
            })
            .collect()
    }

    /// Body `i`'s (x, y, z, roll, pitch, yaw) ([`RigidBody::coordinates`]).
    pub fn body_coordinates(&self, i: usize) -> [f64; 6] {
        self.bodies[i].coordinates()
    }

    /// Number of dof and of constraint rows.
    pub fn sizes(&self) -> (usize, usize) {
        (self.layout.n, self.m)
    }

    /// Offset of body `i`'s dof, None when fixed.
    pub fn offset(&self, i: usize) -> Option<usize> {
        self.layout.body(i)
    }

    /// The first load of type `T` (e.g. the hydrodynamics), if any.
    pub fn load<T: 'static>(&self) -> Option<&T> {
        self.loads
            .iter()
            .find_map(|l| l.as_any().downcast_ref::<T>())
    }

    /// Lagrange multipliers of joint `j` → the reaction (force, moment about the CG) that the
    /// joint exerts on its second body (or on its first when the second is the ground):
    /// −Φ_qᵀλ restricted to that body.
    pub fn joint_reaction(&self, j: usize) -> [f64; 6] {
        let (_, _, start) = self.joint_dofs[j];
        let joint = &self.joints[j];
        let on_b = joint.b.body().is_some();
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

    /// The force (x, y, z, N) joint `j` exerts on its first side: −Φ_qᵀλ restricted to side a's
    /// translation (for a line's end pin: the force holding the cable's end node).
    pub fn joint_force_on_a(&self, j: usize) -> [f64; 3] {
        let (_, _, start) = self.joint_dofs[j];
        let mut out = [0.0; 3];
        for r in 0..self.joints[j].rows() {
            let row = &self.rows[start + r];
            for d in 0..3 {
                out[d] -= row.ja[d] * self.lambda[start + r];
            }
        }
        out
    }

    /// The force and moment (world, N and N·m, the moment about side a's point) joint `j`
    /// exerts on its first side: −Φ_qᵀλ restricted to side a's translation and rotation (for a
    /// beam's end weld: the reaction on the end node).
    pub fn joint_wrench_on_a(&self, j: usize) -> [f64; 6] {
        let (_, _, start) = self.joint_dofs[j];
        let mut out = [0.0; 6];
        for r in 0..self.joints[j].rows() {
            let row = &self.rows[start + r];
            for d in 0..6 {
                out[d] -= row.ja[d] * self.lambda[start + r];
            }
        }
        out
    }

    /// Largest constraint violation max |Φ| of each joint (name, value) at the current state.
    pub fn joint_violations(&mut self) -> Vec<(String, f64)> {
        self.evaluate_joints();
        self.joints
            .iter()
            .zip(&self.joint_dofs)
            .map(|(j, &(_, _, k))| {
                (
                    j.name.clone(),
                    self.rows[k..k + j.rows()]
                        .iter()
                        .fold(0.0f64, |w, x| w.max(x.value.abs())),
                )
            })
            .collect()
    }

    /// Largest constraint violation |Φ| at the current state.
    pub fn constraint_error(&mut self) -> f64 {
        self.evaluate_joints();
        self.rows.iter().fold(0.0f64, |w, x| w.max(x.value.abs()))
    }

    /// Total mechanical energy ½vᵀMv + m g z (without hydrodynamics), for tests.
    pub fn mechanical_energy(&self) -> f64 {
        self.bodies
            .iter()
            .filter(|b| !b.fixed)
            .map(|b| {
                let jw = b.inertia_world();
                0.5 * b.mass * b.twist.v.norm_squared()
                    + 0.5 * b.twist.w.dot(&(jw * b.twist.w))
                    + b.mass * self.gravity * b.pose.r.z
            })
            .sum()
    }

    /// Generalized forces Q at the current state and time t (into `self.q_vec`) and the
    /// constraint rows (into `self.rows`).
    fn evaluate(&mut self, t: f64) -> Result<(), SolverError> {
        self.evaluate_forces(t)?;
        self.evaluate_joints();
        Ok(())
    }

    /// The constraint rows Φ, Φ_q at the current state (into `self.rows`).
    fn evaluate_joints(&mut self) {
        let view = View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: self.statics,
        };
        for (j, &(_, _, k)) in self.joints.iter().zip(&self.joint_dofs) {
            j.evaluate(&view, &mut self.rows[k..k + j.rows()]);
        }
    }

    /// Q = Σ own forces + Σ loads at the current state and time t, into `self.q_vec`.
    fn evaluate_forces(&mut self, t: f64) -> Result<(), SolverError> {
        self.q_vec.iter_mut().for_each(|x| *x = 0.0);
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.layout.body(i) else {
                continue;
            };
            b.own_forces(self.gravity, &mut self.q_vec[o..o + 6]);
        }
        for (o, c) in meshes(&self.layout, &self.cables, &self.beams) {
            c.own_forces(self.gravity, &mut self.q_vec[o..o + c.n_dof()]);
        }
        let view = View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: self.statics,
        };
        for l in self.loads.iter_mut() {
            l.evaluate(&view, t, &mut self.q_vec)?;
        }
        Ok(())
    }

    /// The structural pattern of the Newton matrix (owners, loads, constraint rows and columns),
    /// given to the linear solver once.
    fn set_pattern(&mut self) -> Result<(), SolverError> {
        let n = self.layout.n;
        for j in &self.joints {
            if (j.a.is_point_only() || j.b.is_point_only())
                && j.kind != super::joint::JointType::Spherical
            {
                return Err(SolverError::Input(format!(
                    "joint {:?}: a cable node has no orientation and takes only a spherical \
                     joint (a pin), not {:?}",
                    j.name, j.kind
                )));
            }
        }
        for j in &self.joints {
            for side in [&j.a, &j.b] {
                if let Attachment::BeamNode { beam, node } = side {
                    match self.beams.get(*beam) {
                        Some(b) if *node < b.n_nodes() => {}
                        _ => {
                            return Err(SolverError::Input(format!(
                                "joint {:?}: beam {beam} node {node} does not exist",
                                j.name
                            )))
                        }
                    }
                }
            }
        }
        let mut p = Pattern::default();
        if n + self.m > DENSE_MAX {
            let view = self.view();
            for (i, b) in self.bodies.iter().enumerate() {
                if let Some(o) = self.layout.body(i) {
                    b.pattern(o, &mut p);
                }
            }
            for (o, c) in meshes(&self.layout, &self.cables, &self.beams) {
                c.pattern(o, &mut p);
            }
            for l in &self.loads {
                l.pattern(&view, &mut p);
            }
            for (j, &(da, db, k)) in self.joints.iter().zip(&self.joint_dofs) {
                for r in 0..j.rows() {
                    for side in [da, db] {
                        for d in 0..6 {
                            if let Some(g) = side.dof(d) {
                                p.entries.push((n + k + r, g));
                                p.entries.push((g, n + k + r));
                            }
                        }
                    }
                }
            }
        }
        self.lin.set_pattern(n + self.m, &p.entries)?;
        self.pattern_ready = true;
        Ok(())
    }

    /// Assembles [[M + cc·R + kk·K, Φ_qᵀ], [Φ_q, 0]] into the sparse system.
    fn assemble(&mut self, cc: f64, kk: f64) {
        let mut lin = std::mem::take(&mut self.lin);
        lin.begin(self.layout.n + self.m);
        self.assemble_into(
            Krm {
                k: kk,
                r: cc,
                m: 1.0,
            },
            true,
            &mut lin,
        );
        self.lin = lin;
    }

    /// The entries (row, column, value) of the Newton matrix [[m·M + r·R + k·K, Φ_qᵀ], [Φ_q, 0]]
    /// (duplicates to be summed), passed to `sink`; the constraint rows and columns only when
    /// `constraints` (the joint-coordinate step needs the n × n block alone).
    fn assemble_into(&self, f: Krm, constraints: bool, sink: &mut dyn Sink) {
        let n = self.layout.n;
        let view = self.view();
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.layout.body(i) else {
                continue;
            };
            b.add_mass(o, f.m, sink);
            b.add_own_tangent(o, f, sink);
        }
        // the beams' element tangents (the costliest part: exact material part, geometric part
        // by differences) computed on every core when there are many; written in the same order
        let parallel = (f.k != 0.0 || f.r != 0.0)
            && self.beams.iter().map(|b| b.elements.len()).sum::<usize>() >= PARALLEL_ELEMENTS;
        let tangents = if parallel {
            Some(beam_tangents(&self.beams))
        } else {
            None
        };
        for (i, (o, c)) in meshes(&self.layout, &self.cables, &self.beams).enumerate() {
            c.add_mass(o, f.m, sink);
            match (&tangents, i.checked_sub(self.cables.len())) {
                (Some(t), Some(b)) => {
                    for (k, tk) in t[b].iter().enumerate() {
                        self.beams[b].add_element_tangent(o, k, f, tk, sink);
                    }
                }
                _ => c.add_own_tangent(o, f, sink),
            }
        }
        for l in &self.loads {
            l.tangent(&view, f, sink);
        }
        if !constraints {
            return;
        }
        for (j, &(da, db, k)) in self.joints.iter().zip(&self.joint_dofs) {
            for r in 0..j.rows() {
                let row = self.rows[k + r];
                for (side, jac) in [(da, row.ja), (db, row.jb)] {
                    for d in 0..6 {
                        let Some(g) = side.dof(d) else { continue };
                        sink.add(n + k + r, g, jac[d]);
                        sink.add(g, n + k + r, jac[d]);
                    }
                }
            }
            if j.kind == super::joint::JointType::Spherical && f.k != 0.0 {
                self.add_pin_stiffness(j, k, f.k, sink);
            }
        }
    }

    /// The geometric stiffness of a pin (a spherical joint) on its body sides: the moment
    /// ±l × λ of its reaction λ (the multipliers of its three point rows) turns with the lever
    /// l = R s, so K = ±∂(l × λ)/∂θ = ±(l λᵀ − (l·λ) I) (+ for side b, − for side a, the signs of
    /// their rows). It makes a moored body's rotation Newton-consistent (a fairlead's tension
    /// times its lever is the mooring's yaw stiffness). The other joints' iteration matrices
    /// leave their constraint curvature out (their rows are exact at position level, Newton
    /// converges to the same state).
    fn add_pin_stiffness(&self, j: &Joint, k: usize, kk: f64, sink: &mut dyn Sink) {
        let lam = nalgebra::Vector3::new(self.lambda[k], self.lambda[k + 1], self.lambda[k + 2]);
        for (att, sign) in [(&j.a, -1.0), (&j.b, 1.0)] {
            let super::joint::Attachment::Body { body, s } = att else {
                continue;
            };
            let Some(o) = self.layout.body(*body) else {
                continue;
            };
            let l = self.bodies[*body].pose.q * s;
            let ld = l.dot(&lam);
            let mut block = [0.0; 9];
            for r in 0..3 {
                for c in 0..3 {
                    block[r * 3 + c] = sign * (l[r] * lam[c] - if r == c { ld } else { 0.0 });
                }
            }
            sink.add_block(o + 3, o + 3, 3, 3, &block, 3, kk);
        }
    }

    /// Residual M a + Φ_qᵀλ − Q into rhs[..n] (negated: rhs = Q − M a − Φ_qᵀλ), constraint rows
    /// −Φ·scale into rhs[n..]. `multipliers` = false leaves out Φ_qᵀλ (the joint-coordinate
    /// step, where λ = 0 during the iterations).
    fn residual(&mut self, scale: f64, multipliers: bool) {
        let n = self.layout.n;
        self.rhs[..n].copy_from_slice(&self.q_vec[..n]);
        // − M a (owners' masses, then the loads' mass blocks: A∞)
        for (i, b) in self.bodies.iter().enumerate() {
            let Some(o) = self.layout.body(i) else {
                continue;
            };
            b.subtract_mass_times(&self.a[o..o + 6], &mut self.rhs[o..o + 6]);
        }
        for (o, c) in meshes(&self.layout, &self.cables, &self.beams) {
            let k = c.n_dof();
            c.subtract_mass_times(&self.a[o..o + k], &mut self.rhs[o..o + k]);
        }
        let view = View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: self.statics,
        };
        for l in &self.loads {
            l.subtract_inertia(&view, &self.a, &mut self.rhs[..n]);
        }
        for (j, &(da, db, k)) in self.joints.iter().zip(&self.joint_dofs) {
            for r in 0..j.rows() {
                let row = &self.rows[k + r];
                if multipliers {
                    for (side, jac) in [(da, &row.ja), (db, &row.jb)] {
                        for d in 0..6 {
                            let Some(g) = side.dof(d) else { continue };
                            self.rhs[g] -= jac[d] * self.lambda[k + r];
                        }
                    }
                }
                self.rhs[n + k + r] = -row.value * scale;
            }
        }
    }

    /// Consistent initial accelerations: solve [[M, Φ_qᵀ], [Φ_q, 0]] [a; λ] = [Q; 0] at t0
    /// (exact for bodies starting at rest; the velocity-product term of Φ̈ is neglected otherwise).
    pub fn initialize(&mut self, t0: f64) -> Result<(), SolverError> {
        self.t = t0;
        for b in self.bodies.iter_mut() {
            b.follow(t0);
        }
        if !self.pattern_ready {
            self.set_pattern()?;
        }
        self.evaluate(t0)?;
        self.a.iter_mut().for_each(|x| *x = 0.0);
        self.lambda.iter_mut().for_each(|x| *x = 0.0);
        let mut x = std::mem::take(&mut self.x);
        self.factored_h = 0.0;
        // (a track that starts at rest needs none of this)
        let moving = self.bodies.iter().any(|b| match b.prescribed {
            Some(Prescribed::Harmonic(_)) => true,
            Some(Prescribed::Track(_)) => b.twist.to_array() != [0.0; 6],
            None => false,
        });
        let solved = if moving {
            // a prescribed body moving at t0: velocities consistent with its motion first, then
            // the accelerations
            self.project_velocities(&mut x)
                .and_then(|_| self.evaluate(t0))
                .and_then(|_| {
                    self.assemble(0.0, 0.0);
                    self.residual(0.0, true);
                    self.add_prescribed_accelerations(t0);
                    x.copy_from_slice(&self.rhs);
                    self.lin.solve(&mut x)
                })
        } else {
            self.assemble(0.0, 0.0);
            self.residual(0.0, true);
            x.copy_from_slice(&self.rhs);
            self.lin.solve(&mut x)
        };
        let n = self.layout.n;
        if solved.is_ok() {
            self.a.copy_from_slice(&x[..n]);
            self.lambda.copy_from_slice(&x[n..]);
        }
        self.x = x;
        solved?;
        self.abar.copy_from_slice(&self.a);
        self.prev_count = 0;
        self.reduced = None;
        if self.joint_coordinates
            && n + self.m <= DENSE_MAX
            && self.cables.is_empty()
            && self.beams.is_empty()
        {
            // only where it is measured to win: small rigid systems (the sphere, RM3)
            self.fill_jacobian();
            let mut rotational = vec![false; n];
            for o in self.layout.bodies.iter().flatten() {
                rotational[o + 3..o + 6].iter_mut().for_each(|x| *x = true);
            }
            self.reduced = Reduced::new(&self.jac, self.m, n, &rotational);
        }
        self.initialized = true;
        Ok(())
    }

    /// The twist (v, ω) of the body a prescribed joint side moves with, if it is one.
    fn prescribed_side(&self, side: &Attachment) -> Option<[f64; 6]> {
        let b = &self.bodies[side.body()?];
        b.prescribed.map(|_| b.twist.to_array())
    }

    /// Consistent initial velocities with prescribed bodies moving at t0 (a line's fairlead
    /// moving with its platform while the line rests on its static shape): the velocity field
    /// of the quasi-static motion, the change Δv that the tangent stiffness carries from the
    /// driven joint sides,
    ///
    ///   [[K + ω_p² M, Φ_qᵀ], [Φ_q, 0]] [Δv; μ] = [0; −(Φ_q v + Φ_t)],
    ///
    /// with Φ_t = J_p · (v_p, ω_p) for each joint side on a prescribed body p, and ω_p = 2π /
    /// the shortest prescribed period (the inertia at the driving frequency keeps a free body
    /// without stiffness regular; as ω_p → 0 the line moves with its static shape). The
    /// M-orthogonal projection (K left out) would instead start the driven node alone, an
    /// impulsive strain rate that the line's internal damping answers with accelerations no
    /// implicit step converges from. Factors that matrix; `x` is scratch of n + m.
    fn project_velocities(&mut self, x: &mut [f64]) -> Result<(), SolverError> {
        let n = self.layout.n;
        let mut v = vec![0.0; n];
        for (i, b) in self.bodies.iter().enumerate() {
            if let Some(o) = self.layout.body(i) {
                b.velocity(&mut v[o..o + 6]);
            }
        }
        for (o, c) in meshes(&self.layout, &self.cables, &self.beams) {
            c.velocity(&mut v[o..o + c.n_dof()]);
        }
        x.iter_mut().for_each(|e| *e = 0.0);
        for (j, &(da, db, k)) in self.joints.iter().zip(&self.joint_dofs) {
            let (pa, pb) = (self.prescribed_side(&j.a), self.prescribed_side(&j.b));
            for r in 0..j.rows() {
                let row = &self.rows[k + r];
                let mut rate = 0.0;
                for (side, jac, p) in [(da, &row.ja, pa), (db, &row.jb, pb)] {
                    for d in 0..6 {
                        match (side.dof(d), p) {
                            (Some(g), _) => rate += jac[d] * v[g],
                            (None, Some(t)) => rate += jac[d] * t[d],
                            _ => {}
                        }
                    }
                }
                x[n + k + r] = -rate;
            }
        }
        let omega = self
            .bodies
            .iter()
            .filter_map(|b| b.prescribed)
            .map(|p| p.omega())
            .fold(0.0, f64::max);
        let mut lin = std::mem::take(&mut self.lin);
        lin.begin(n + self.m);
        self.assemble_into(
            Krm {
                k: 1.0,
                r: 0.0,
                m: omega * omega,
            },
            true,
            &mut lin,
        );
        self.lin = lin;
        self.lin.solve(x)?;
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if let Some(o) = self.layout.body(i) {
                let w: Vec<f64> = (o..o + 6).map(|g| v[g] + x[g]).collect();
                b.begin_step();
                b.set_trial(&[0.0; 6], &w);
            }
        }
        for (o, c) in meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            let k = c.n_dof();
            let w: Vec<f64> = (o..o + k).map(|g| v[g] + x[g]).collect();
            c.begin_step();
            c.set_trial(&vec![0.0; k], &w);
        }
        Ok(())
    }

    /// The prescribed bodies' accelerations in the initial constraint rows:
    /// Φ_q a = −J_p · (a_p, α_p) (the velocity-product terms of Φ̈ neglected, as for free bodies).
    fn add_prescribed_accelerations(&mut self, t: f64) {
        let n = self.layout.n;
        for (j, &(_, _, k)) in self.joints.iter().zip(&self.joint_dofs) {
            for (side, is_a) in [(&j.a, true), (&j.b, false)] {
                let Some(bi) = side.body() else { continue };
                let b = &self.bodies[bi];
                let Some(p) = b.prescribed else { continue };
                let acc = p.acceleration(t);
                for r in 0..j.rows() {
                    let row = &self.rows[k + r];
                    let jac = if is_a { &row.ja } else { &row.jb };
                    self.rhs[n + k + r] -= (0..6).map(|d| jac[d] * acc[d]).sum::<f64>();
                }
            }
        }
    }

    /// True when the steps run in joint coordinates ([`super::reduced`]).
    pub fn uses_joint_coordinates(&self) -> bool {
        self.reduced.is_some()
    }

    /// Φ_q (m × n, row-major) of the current constraint rows into `self.jac`.
    fn fill_jacobian(&mut self) {
        let n = self.layout.n;
        self.jac.iter_mut().for_each(|x| *x = 0.0);
        for (j, &(da, db, k)) in self.joints.iter().zip(&self.joint_dofs) {
            for r in 0..j.rows() {
                let row = &self.rows[k + r];
                for (side, jac) in [(da, &row.ja), (db, &row.jb)] {
                    for d in 0..6 {
                        let Some(g) = side.dof(d) else { continue };
                        self.jac[(k + r) * n + g] += jac[d];
                    }
                }
            }
        }
    }

    /// The dense linearization at the current state: K = −∂Q/∂q, R = −∂Q/∂v and M (n × n each,
    /// row-major) and Φ_q (m × n), for modal analysis (natural periods) and tests.
    pub fn linearization(&mut self) -> Result<Linearization, SolverError> {
        self.evaluate(self.t)?;
        let n = self.layout.n;
        let mut out = Linearization {
            n,
            m: self.m,
            k: vec![0.0; n * n],
            r: vec![0.0; n * n],
            mass: vec![0.0; n * n],
            jacobian: vec![0.0; self.m * n],
        };
        for (f, dst) in [
            (
                Krm {
                    k: 1.0,
                    r: 0.0,
                    m: 0.0,
                },
                0,
            ),
            (
                Krm {
                    k: 0.0,
                    r: 1.0,
                    m: 0.0,
                },
                1,
            ),
            (
                Krm {
                    k: 0.0,
                    r: 0.0,
                    m: 1.0,
                },
                2,
            ),
        ] {
            let mut sink = DenseSink {
                n,
                values: vec![0.0; n * n],
            };
            self.assemble_into(f, false, &mut sink);
            match dst {
                0 => out.k = sink.values,
                1 => out.r = sink.values,
                _ => out.mass = sink.values,
            }
        }
        self.fill_jacobian();
        out.jacobian.copy_from_slice(&self.jac);
        Ok(out)
    }

    /// Where each owner's dof start (rigid bodies, then cables, then beams).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The tangent of load `index` alone at its last evaluation (after [`System::linearization`]
    /// or a step): Σ f.k·K + f.r·R + f.m·M of that load, dense n × n row-major — e.g. a PTO's
    /// damping R_p, whose mean absorbed power in a harmonic motion q̂ e^{iωt} is
    /// ½ ω² Re(q̂ᴴ R_p q̂).
    pub fn load_tangent(&self, index: usize, f: Krm) -> Vec<f64> {
        let n = self.layout.n;
        let mut sink = DenseSink {
            n,
            values: vec![0.0; n * n],
        };
        if let Some(l) = self.loads.get(index) {
            l.tangent(&self.view(), f, &mut sink);
        }
        sink.values
    }

    /// Loads' outputs at the current state (after a step, for outputs).
    pub fn refresh_outputs(&mut self) -> Result<(), SolverError> {
        self.evaluate(self.t)
    }

    /// Whether the steps time their phases into [`System::profile`] (its durations; the counts
    /// are kept either way). On by default; `hydrofmu run` keeps it only with `--timings`: a
    /// clock read costs ≈ 90 ns on this VM and the loads' commits alone take two a step
    /// (0.7 ms of the 40 s sphere decay's 4000 steps).
    pub fn set_phase_timing(&mut self, on: bool) {
        self.time_phases = on;
    }

    /// The time now when the phases are timed ([`System::set_phase_timing`]).
    fn clock(&self) -> Option<std::time::Instant> {
        self.time_phases.then(std::time::Instant::now)
    }

    /// Commits the current state to the loads' histories (the radiation memory) and advances
    /// them to t + h.
    pub fn commit_hydro(&mut self, h: f64) -> Result<(), SolverError> {
        let clock = self.clock();
        let view = View {
            bodies: &self.bodies,
            cables: &self.cables,
            beams: &self.beams,
            layout: &self.layout,
            gravity: self.gravity,
            statics: self.statics,
        };
        for l in self.loads.iter_mut() {
            l.commit(&view, self.t, h)?;
        }
        if let Some(c) = clock {
            self.profile.commit += c.elapsed();
        }
        Ok(())
    }

    /// One generalized-α step of size h (see [`super::integrator`]). The caller commits the
    /// loads' histories at t_n first ([`System::commit_hydro`]).
    pub fn step(&mut self, h: f64) -> Result<StepReport, SolverError> {
        if !self.initialized {
            self.initialize(self.t)?;
        }
        let t1 = self.t + h;
        self.begin_owners_step(t1);
        let mut a_n = std::mem::take(&mut self.a_n);
        let mut abar_n = std::mem::take(&mut self.abar_n);
        let mut abar1 = std::mem::take(&mut self.abar1);
        let mut x = std::mem::take(&mut self.x);
        a_n.copy_from_slice(&self.a);
        abar_n.copy_from_slice(&self.abar);
        self.predict(h, &a_n);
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
        let lambda_n = if self.layout.n + self.m > DENSE_MAX
            || !self.cables.is_empty()
            || !self.beams.is_empty()
        {
            Some(self.lambda.clone())
        } else {
            None
        };
        let a_start = lambda_n.as_ref().map(|_| self.a.clone());
        let result = match result {
            Ok(true) => Ok(()),
            Ok(false) => match self.newton(h, t1, &a_n, &abar_n, &mut abar1, &mut x, &mut report) {
                // modified Newton (kept factors) failed: the step again from its start with fresh
                // factors at every iterate (a fast-turning rotor of beams at a large step)
                Err(_) if lambda_n.is_some() => {
                    self.a.copy_from_slice(a_start.as_ref().expect("saved"));
                    self.lambda
                        .copy_from_slice(lambda_n.as_ref().expect("saved"));
                    self.fresh_only = true;
                    self.profile.retries += 1;
                    let r = self.newton(h, t1, &a_n, &abar_n, &mut abar1, &mut x, &mut report);
                    self.fresh_only = false;
                    r
                }
                r => r,
            },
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

    /// The start of a step to t1 = t_{n+1} for every owner: prescribed bodies moved to t1, the
    /// poses at t_n saved, the velocities v_n gathered.
    fn begin_owners_step(&mut self, t1: f64) {
        for (i, b) in self.bodies.iter_mut().enumerate() {
            // a prescribed body is where its motion puts it at t_{n+1} for the whole step
            b.follow(t1);
            b.begin_step();
            if let Some(o) = self.layout.body(i) {
                b.velocity(&mut self.v_n[o..o + 6]);
            }
        }
        for (o, c) in meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            c.begin_step();
            c.velocity(&mut self.v_n[o..o + c.n_dof()]);
        }
    }

    /// The starting value of a_{n+1}: a_n as it stands, or, after two converged steps of the
    /// same size h, the predictor below (the history restarts when h changes).
    fn predict(&mut self, h: f64, a_n: &[f64]) {
        if self.prev_h != h {
            self.prev_count = 0;
        }
        if self.prev_count >= 2 {
            // predictor: the quadratic through the last three converged accelerations,
            // a_{n+1} ≈ 3a_n − 3a_{n−1} + a_{n−2} (error O(h³ a⁗)); on a smooth motion the first
            // Newton update is then already below the tolerance and the step converges in one
            // iterate instead of two (the starting value a_n is an O(h ȧ) guess)
            let [p1, p2] = &self.a_prev;
            for i in 0..self.layout.n {
                self.a[i] = 3.0 * a_n[i] - 3.0 * p1[i] + p2[i];
            }
        }
    }

    /// The owners' state for the trial a_{n+1} (ā, v and Δq of the generalized-α update, see
    /// [`super::integrator`]); writes ā_{n+1} into `abar1`.
    fn trial_state(&mut self, h: f64, a_n: &[f64], abar_n: &[f64], abar1: &mut [f64]) {
        let s = self.scheme;
        for i in 0..self.layout.n {
            abar1[i] = ((1.0 - s.alpha_f) * self.a[i] + s.alpha_f * a_n[i] - s.alpha_m * abar_n[i])
                / (1.0 - s.alpha_m);
        }
        for i in 0..self.layout.n {
            let v0 = self.v_n[i];
            self.v1[i] = v0 + h * ((1.0 - s.gamma) * abar_n[i] + s.gamma * abar1[i]);
            self.dq[i] = h * v0 + h * h * ((0.5 - s.beta) * abar_n[i] + s.beta * abar1[i]);
        }
        for (i, b) in self.bodies.iter_mut().enumerate() {
            let Some(o) = self.layout.body(i) else {
                continue;
            };
            b.set_trial(&self.dq[o..o + 6], &self.v1[o..o + 6]);
        }
        for (o, c) in meshes_mut(&self.layout, &mut self.cables, &mut self.beams) {
            let k = c.n_dof();
            c.set_trial(&self.dq[o..o + k], &self.v1[o..o + k]);
        }
    }

    /// Newton iterations in joint coordinates ([`super::reduced`]): the same iterates, matrix
    /// reuse and convergence test as [`System::newton`], on S Δs̈ = Nᵀ r with a = N s̈; the
    /// multipliers follow at convergence. Ok(false) when not converged in `max_iterations`.
    #[allow(clippy::too_many_arguments)]
    fn newton_reduced(
        &mut self,
        h: f64,
        t1: f64,
        a_n: &[f64],
        abar_n: &[f64],
        abar1: &mut [f64],
        x: &mut [f64],
        report: &mut StepReport,
    ) -> Result<bool, SolverError> {
        let Some(mut red) = self.reduced.take() else {
            return Ok(false);
        };
        let s = self.scheme;
        let ca = s.c_a();
        let n = self.layout.n;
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
                self.assemble_into(
                    Krm {
                        k: kk,
                        r: cc,
                        m: 1.0,
                    },
                    false,
                    &mut red,
                );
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
                out = red
                    .multipliers(&self.jac, &self.rhs[..n], &x[..n], &mut self.lambda)
                    .map(|_| true);
                break;
            }
        }
        self.reduced = Some(red);
        out
    }

    /// Newton iterations on [a_{n+1}; λ] until the position update and |Φ| are below the
    /// tolerance. Small (dense) systems assemble and factor the iteration matrix at the first
    /// iterate of the step and reuse those factors at the second (simplified Newton: the
    /// residual is exact, only the matrix is that of the first iterate — the converged state
    /// is the same to the tolerance); any further iterate takes a fresh matrix again. Large
    /// (sparse) ones keep factors across steps of the same size while the updates contract by
    /// [`STALE_CONTRACTION`] or better, for at most [`STALE_ITERATES`] iterates of a step.
    #[allow(clippy::too_many_arguments)]
    fn newton(
        &mut self,
        h: f64,
        t1: f64,
        a_n: &[f64],
        abar_n: &[f64],
        abar1: &mut [f64],
        x: &mut [f64],
        report: &mut StepReport,
    ) -> Result<(), SolverError> {
        let s = self.scheme;
        let ca = s.c_a();
        let n = self.layout.n;
        let kk = h * h * s.beta * ca;
        let cc = h * s.gamma * ca;
        // modified Newton across steps (below) for large systems and for any system with finite
        // elements: their tangents, not the factorization, cost the most in a small mesh
        let sparse = n + self.m > DENSE_MAX || !self.cables.is_empty() || !self.beams.is_empty();
        // the last update
        let mut last_da = f64::INFINITY;
        let mut slow = false;
        for it in 0..self.max_iterations.max(1) {
            let clock = self.clock();
            self.trial_state(h, a_n, abar_n, abar1);
            self.evaluate(t1)?;
            self.residual(1.0 / kk, true);
            let phi = self.rows.iter().fold(0.0f64, |w, r| w.max(r.value.abs()));
            x.copy_from_slice(&self.rhs);
            let evaluated = self.clock();
            if let (Some(c), Some(e)) = (clock, evaluated) {
                self.profile.evaluate += e - c;
            }
            self.profile.iterations += 1;
            let refactored = self.newton_solve(h, cc, kk, it, sparse, slow, evaluated, x)?;
            let mut da = 0.0f64;
            for i in 0..n {
                self.a[i] += x[i];
                da = da.max(x[i].abs());
            }
            // a stale matrix (one iterate old or more) that no longer contracts well is
            // refreshed for the next iterate
            slow = !refactored && it > 0 && da > STALE_CONTRACTION * last_da;
            if sparse {
                self.estimate_eta(it, da, last_da);
            }
            last_da = da;
            for r in 0..self.m {
                self.lambda[r] += x[n + r];
            }
            report.iterations = it + 1;
            report.constraint_error = phi;
            // converged when the position change of this update and the constraint violation
            // are below the tolerance; a sparse system also when the remaining error the
            // contraction rate θ predicts, η ‖Δq‖ with η = θ/(1 − θ) (the sum of the further
            // updates of a linearly converging iteration; Hairer & Wanner, Solving ODEs II,
            // IV.8), is — one update a step where the modified Newton contracts well
            let error = da * kk;
            if phi <= self.tolerance
                && (error <= self.tolerance || (sparse && self.eta * error <= self.tolerance))
            {
                return Ok(());
            }
            if it + 1 == self.max_iterations {
                return Err(SolverError::NotConverged {
                    t: t1,
                    update: da * kk,
                    violation: phi,
                    iterations: it + 1,
                });
            }
        }
        Ok(())
    }

    /// The Newton update x of [`System::newton`]'s iterate `it` from the residual in `x`: with
    /// the kept factors where they may serve (module docs of `newton`), else from a freshly
    /// assembled and factored matrix (then true). `evaluated`: when the residual was ready.
    #[allow(clippy::too_many_arguments)]
    fn newton_solve(
        &mut self,
        h: f64,
        cc: f64,
        kk: f64,
        it: usize,
        sparse: bool,
        slow: bool,
        evaluated: Option<std::time::Instant>,
        x: &mut [f64],
    ) -> Result<bool, SolverError> {
        // small (dense) systems: fresh factors at the first iterate, reused at the second;
        // large (sparse: lines, meshes) ones keep their factors across steps of the same
        // size while the iterates contract fast (modified Newton: the residual is exact, the
        // matrix that of an earlier state — the factorization, not the residual, is what a
        // step of hundreds of element dof costs): fresh factors when an update is more
        // than [`STALE_CONTRACTION`] of the one before, or after [`STALE_ITERATES`]
        let reuse = if self.fresh_only {
            false
        } else if sparse {
            self.factored_h == h && !slow && it < STALE_ITERATES
        } else {
            it == 1
        };
        // a turning group (a rotor) has turned by ΔR since the factorization: its blocks of the
        // kept matrix are those of now turned back, H_now ≈ T H_kept Tᵀ (T = ΔR on each of its
        // 3-vectors), so x = T H_kept⁻¹ Tᵀ r
        let turn = if reuse {
            self.turning_since_factorization()
        } else {
            None
        };
        if let Some(dr) = &turn {
            self.turn_blocks(x, &dr.inverse());
        }
        let refactored = !reuse || !self.lin.solve_with_last_factors(x)?;
        if let (Some(dr), false) = (&turn, refactored) {
            self.turn_blocks(x, dr);
        }
        if refactored {
            let start = self.clock();
            self.assemble(cc, kk);
            let assembled = self.clock();
            x.copy_from_slice(&self.rhs);
            self.lin.solve(x)?;
            self.factored_h = h;
            if let Some(t) = &mut self.turning {
                t.at_factorization = self.bodies[t.body].pose.q;
            }
            if let (Some(s), Some(a)) = (start, assembled) {
                self.profile.assemble += a - s;
                self.profile.factor += a.elapsed();
            }
            self.profile.factorizations += 1;
        } else if let Some(e) = evaluated {
            self.profile.reuse += e.elapsed();
        }
        Ok(refactored)
    }

    /// The contraction estimate η = θ/(1 − θ) of a sparse system's modified Newton after the
    /// update `da` of iterate `it` (θ = da / last_da), or at the first iterate the last step's
    /// estimate made more cautious.
    fn estimate_eta(&mut self, it: usize, da: f64, last_da: f64) {
        if it > 0 {
            let theta = da / last_da;
            self.eta = if theta < 1.0 {
                theta / (1.0 - theta)
            } else {
                f64::INFINITY
            };
        } else if self.eta.is_finite() {
            // the last step's estimate, made more cautious (Hairer & Wanner: η₀ =
            // max(η_old, ε)^0.8)
            self.eta = self.eta.max(f64::EPSILON).powf(0.8);
        }
    }
}

/// A body and the beams that turn with it (a rotor's hub and blades), and the body's orientation
/// when the kept factors were made ([`System::set_turning_group`]).
#[derive(Clone, Debug)]
struct Turning {
    body: usize,
    beams: Vec<usize>,
    at_factorization: nalgebra::UnitQuaternion<f64>,
}

impl System {
    /// Declares a body and beams that turn together (a rotor: hub and blades): modified Newton
    /// then turns their blocks of the kept factors with them (the Newton matrix of a rigidly
    /// turned part is the kept one turned, T H Tᵀ), so kept factors survive a turning rotor.
    pub fn set_turning_group(&mut self, body: usize, beams: Vec<usize>) {
        self.turning = Some(Turning {
            body,
            beams,
            at_factorization: self.bodies[body].pose.q,
        });
    }

    /// ΔR = R_now R_factorizationᵀ of the turning group, when it has turned (by more than 1e-9
    /// rad).
    fn turning_since_factorization(&self) -> Option<nalgebra::UnitQuaternion<f64>> {
        let t = self.turning.as_ref()?;
        let dr = self.bodies[t.body].pose.q * t.at_factorization.inverse();
        (dr.angle() > 1e-9).then_some(dr)
    }

    /// x ← T x: the turning group's 3-vector blocks of x (the body's and the beams' nodes'
    /// translations and rotations) turned by `r`.
    fn turn_blocks(&self, x: &mut [f64], r: &nalgebra::UnitQuaternion<f64>) {
        let Some(t) = &self.turning else { return };
        let m = r.to_rotation_matrix();
        let mut turn = |o: usize| {
            let v = m * nalgebra::Vector3::new(x[o], x[o + 1], x[o + 2]);
            x[o..o + 3].copy_from_slice(v.as_slice());
        };
        if let Some(o) = self.layout.body(t.body) {
            turn(o);
            turn(o + 3);
        }
        for &b in &t.beams {
            let o = self.layout.beam(b);
            for k in 0..2 * self.beams[b].n_nodes() {
                turn(o + 3 * k);
            }
        }
    }
}

/// Beam elements in the system from which their tangents are computed on every core.
pub const PARALLEL_ELEMENTS: usize = 16;

/// Where [`beam_tangents`] splits the elements between the cores.
static BEAM_TANGENTS: super::worker::Balance = super::worker::Balance::new();

/// Every beam's element tangents ([`Beam::element_tangent`]), the elements shared between the
/// calling thread and the persistent worker ([`super::worker`]; a scoped thread per core had
/// cost ≈ 55 µs each, at every factorization); the same values as one by one.
fn beam_tangents(beams: &[Beam]) -> Vec<Vec<([f64; 144], [f64; 144])>> {
    let jobs: Vec<(usize, usize)> = beams
        .iter()
        .enumerate()
        .flat_map(|(b, beam)| (0..beam.elements.len()).map(move |k| (b, k)))
        .collect();
    let mut flat = vec![([0.0; 144], [0.0; 144]); jobs.len()];
    super::worker::split_mut(&mut flat, 4, &BEAM_TANGENTS, |first, part| {
        for (o, &(b, k)) in part.iter_mut().zip(&jobs[first..]) {
            *o = beams[b].element_tangent(k);
        }
    });
    let mut it = flat.into_iter();
    beams
        .iter()
        .map(|b| it.by_ref().take(b.elements.len()).collect())
        .collect()
}

/// The meshes (cables, then beams) as dof owners with their first dof.
pub(crate) fn meshes<'a>(
    layout: &'a Layout,
    cables: &'a [Cable],
    beams: &'a [Beam],
) -> impl Iterator<Item = (usize, &'a dyn DofOwner)> + 'a {
    let c = cables
        .iter()
        .enumerate()
        .map(move |(i, c)| (layout.cable(i), c as &dyn DofOwner));
    c.chain(
        beams
            .iter()
            .enumerate()
            .map(move |(i, b)| (layout.beam(i), b as &dyn DofOwner)),
    )
}

/// [`meshes`], mutable.
pub(crate) fn meshes_mut<'a>(
    layout: &'a Layout,
    cables: &'a mut [Cable],
    beams: &'a mut [Beam],
) -> impl Iterator<Item = (usize, &'a mut dyn DofOwner)> + 'a {
    let c = cables
        .iter_mut()
        .enumerate()
        .map(move |(i, c)| (layout.cable(i), c as &mut dyn DofOwner));
    c.chain(
        beams
            .iter_mut()
            .enumerate()
            .map(move |(i, b)| (layout.beam(i), b as &mut dyn DofOwner)),
    )
}
