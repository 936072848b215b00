//! Dof owners and the matrix sink.
//!
//! The system's unknowns are owned by **dof owners**: a rigid body owns 6 (world-frame
//! translation and rotation increments), a finite-element mesh owns those of its nodes (each node
//! with its own increment on its own manifold: R³ × R³ for an ANCF cable node, R³ × SO(3) for a
//! beam node). An owner keeps its state (q, v), its step-start configuration q_n, its own mass
//! matrix and its own forces (gravity, gyroscopic, internal elastic and damping forces).
//!
//! Everything else is a **contributor** ([`super::load::Load`]s, [`super::joint::Joint`]s) that
//! reads the owners' state through a [`View`] and writes generalized forces into the global
//! vector and Newton-matrix entries into a [`Sink`], scaled by the integrator's [`Krm`] factors —
//! the structure of Chrono's `ChPhysicsItem` / `ChKRMBlock`:
//!
//!   H = m·M + r·R + k·K,   M = −∂Q/∂a,  R = −∂Q/∂v,  K = −∂Q/∂q,
//!
//! with (m, r, k) = (1, hγc_a, h²βc_a) in a generalized-α step, (1, 0, 0) for the consistent
//! initial accelerations and (0, 0, 1) in a static solve. Every contributor also declares the
//! entries it can ever write ([`Sink`] patterns), so the sparse matrix has a structure fixed at
//! set-up and only its values change.

use super::body::{RigidBody, Twist};
use crate::fea::{Beam, Cable};

/// The integrator's factors of the Newton matrix H = m·M + r·R + k·K (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Krm {
    /// Factor of the stiffness K = −∂Q/∂q.
    pub k: f64,
    /// Factor of the damping R = −∂Q/∂v.
    pub r: f64,
    /// Factor of the mass M = −∂Q/∂a.
    pub m: f64,
}

/// Where contributors write Newton-matrix entries (duplicates are summed).
pub trait Sink {
    /// Adds `v` at (row `r`, column `c`); a zero `v` may be skipped.
    fn add(&mut self, r: usize, c: usize, v: f64);
    /// Adds scale·B at (r0, c0) for the dense block B (`rows` × `cols`, row-major with row
    /// stride `stride`), each entry as `scale * b` (one call per block instead of per entry).
    #[allow(clippy::too_many_arguments)]
    fn add_block(
        &mut self,
        r0: usize,
        c0: usize,
        rows: usize,
        cols: usize,
        b: &[f64],
        stride: usize,
        scale: f64,
    ) {
        for i in 0..rows {
            for j in 0..cols {
                self.add(r0 + i, c0 + j, scale * b[i * stride + j]);
            }
        }
    }
}

/// Collects the structural pattern: every (row, column) a contributor can ever write, whatever
/// the values (zeros kept).
#[derive(Default)]
pub struct Pattern {
    /// The entries (duplicates allowed).
    pub entries: Vec<(usize, usize)>,
}

impl Pattern {
    /// Every entry of the dense block rows × cols.
    pub fn block(
        &mut self,
        rows: impl Iterator<Item = usize> + Clone,
        cols: impl Iterator<Item = usize> + Clone,
    ) {
        for r in rows {
            for c in cols.clone() {
                self.entries.push((r, c));
            }
        }
    }
}

/// Something that owns degrees of freedom (module docs).
pub trait DofOwner {
    /// Number of dof owned (0 when fixed).
    fn n_dof(&self) -> usize;
    /// Remembers the current configuration as the step start q_n.
    fn begin_step(&mut self);
    /// Sets the trial state q = q_n ⊕ dq (the increment on the owner's manifold) and v.
    fn set_trial(&mut self, dq: &[f64], v: &[f64]);
    /// The velocities (n_dof) into `out`.
    fn velocity(&self, out: &mut [f64]);
    /// Adds m·M (its own mass matrix at the current state) with the owner's first dof at `o`.
    fn add_mass(&self, o: usize, m: f64, sink: &mut dyn Sink);
    /// out −= M a with the owner's own mass matrix (the residual's inertia term; by blocks,
    /// without forming M, in every step).
    fn subtract_mass_times(&self, a: &[f64], out: &mut [f64]);
    /// Adds the owner's own generalized forces (gravity, gyroscopic, internal) into `out`.
    fn own_forces(&self, gravity: f64, out: &mut [f64]);
    /// Adds k·K + r·R of the own forces (internal elastic and damping forces of a mesh; a rigid
    /// body's gyroscopic term is left out of the iteration matrix).
    fn add_own_tangent(&self, _o: usize, _f: Krm, _sink: &mut dyn Sink) {}
    /// The entries the owner's mass and tangent can ever take, its first dof at `o`.
    fn pattern(&self, o: usize, out: &mut Pattern);
}

impl DofOwner for RigidBody {
    /// 6, or 0 when fixed or prescribed.
    fn n_dof(&self) -> usize {
        if self.fixed || self.prescribed.is_some() {
            0
        } else {
            6
        }
    }

    fn begin_step(&mut self) {
        self.pose_n = self.pose;
    }

    /// q = (r_n + Δr, exp(\[Δθ\]×) R_n), v = (v, ω).
    fn set_trial(&mut self, dq: &[f64], v: &[f64]) {
        self.pose = self.pose_n.incremented(dq);
        self.twist = Twist::from_slice(v);
    }

    fn velocity(&self, out: &mut [f64]) {
        out[..6].copy_from_slice(&self.twist.to_array());
    }

    /// M = diag(m I₃, J_w), J_w = R J_b Rᵀ.
    fn add_mass(&self, o: usize, m: f64, sink: &mut dyn Sink) {
        let mut local = [0.0; 36];
        for d in 0..3 {
            local[d * 6 + d] += self.mass;
        }
        let j = self.inertia_world();
        for r in 0..3 {
            for c in 0..3 {
                local[(3 + r) * 6 + 3 + c] += j[(r, c)];
            }
        }
        sink.add_block(o, o, 6, 6, &local, 6, m);
    }

    /// out −= (m a_t, J_w a_r): the same sums as the full 6 × 6 product without its zero blocks
    /// (each row's terms in column order, so the result is bit-identical).
    fn subtract_mass_times(&self, a: &[f64], out: &mut [f64]) {
        // the full product's row r < 3 is m·a_r plus exact zeros
        for d in 0..3 {
            out[d] -= self.mass * a[d];
        }
        if a[3] == 0.0 && a[4] == 0.0 && a[5] == 0.0 {
            return; // J_w · 0
        }
        let j = self.inertia_world();
        for r in 0..3 {
            out[3 + r] -= j[(r, 0)] * a[3] + j[(r, 1)] * a[4] + j[(r, 2)] * a[5];
        }
    }

    /// Q = (0, 0, −m g, −ω × (J_w ω)): weight at the CG as a pure force (buoyancy and its moment
    /// arm are in the hydrostatics) and the gyroscopic moment.
    fn own_forces(&self, gravity: f64, out: &mut [f64]) {
        out[2] -= self.mass * gravity;
        let w = self.twist.w;
        if w.x == 0.0 && w.y == 0.0 && w.z == 0.0 {
            return; // no gyroscopic moment (ω × J ω = 0)
        }
        let jw = self.inertia_world() * w;
        let gyro = -w.cross(&jw);
        for d in 0..3 {
            out[3 + d] += gyro[d];
        }
    }

    fn pattern(&self, o: usize, out: &mut Pattern) {
        out.block(o..o + 6, o..o + 6);
    }
}

/// Where each owner's dof start in the global vectors: the rigid bodies first (6 each, none
/// when fixed), then each cable's nodes, then each beam's (a contiguous, banded block per mesh).
#[derive(Clone, Debug, Default)]
pub struct Layout {
    /// Per rigid body: its first dof, `None` when fixed.
    pub bodies: Vec<Option<usize>>,
    /// Per cable: its first dof.
    pub cables: Vec<usize>,
    /// Per beam: its first dof.
    pub beams: Vec<usize>,
    /// Total number of dof n.
    pub n: usize,
}

impl Layout {
    /// The layout of `bodies`, then `cables`, then `beams`, in order.
    pub fn new(bodies: &[RigidBody], cables: &[Cable], beams: &[Beam]) -> Layout {
        let mut n = 0;
        let mut offsets = Vec::with_capacity(bodies.len());
        for b in bodies {
            let k = b.n_dof();
            offsets.push(if k > 0 { Some(n) } else { None });
            n += k;
        }
        let mut cable_offsets = Vec::with_capacity(cables.len());
        for c in cables {
            cable_offsets.push(n);
            n += c.n_dof();
        }
        let mut beam_offsets = Vec::with_capacity(beams.len());
        for b in beams {
            beam_offsets.push(n);
            n += b.n_dof();
        }
        Layout {
            bodies: offsets,
            cables: cable_offsets,
            beams: beam_offsets,
            n,
        }
    }

    /// The first dof of body `i`, `None` when fixed.
    #[inline]
    pub fn body(&self, i: usize) -> Option<usize> {
        self.bodies[i]
    }

    /// The first dof of cable `i`.
    #[inline]
    pub fn cable(&self, i: usize) -> usize {
        self.cables[i]
    }

    /// The first dof of beam `i`.
    #[inline]
    pub fn beam(&self, i: usize) -> usize {
        self.beams[i]
    }
}

/// What a contributor reads: the owners' current state and where their dof are.
#[derive(Clone, Copy)]
pub struct View<'a> {
    /// The rigid bodies.
    pub bodies: &'a [RigidBody],
    /// The cables (mooring lines).
    pub cables: &'a [Cable],
    /// The beams (towers, blades).
    pub beams: &'a [Beam],
    /// The dof layout.
    pub layout: &'a Layout,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
    /// True in a static solve: loads leave out what depends on time (waves, wave excitation).
    pub statics: bool,
}
