//! Items that own degrees of freedom. The system assembles its mass matrix, forces and
//! increments over these; a rigid body owns 6 (world-frame translation and rotation increments).
//! Finite elements (beams, cables) implement the same trait with their nodal dof.

use super::body::{Pose, RigidBody, Twist};
use nalgebra::Vector3;

pub trait DofItem {
    /// Number of dof the item owns (0 when fixed).
    fn n_dof(&self) -> usize;
    /// Adds the item's own mass matrix (n_dof × n_dof, row-major) at the current state.
    fn mass(&self, out: &mut [f64]);
    /// Adds the item's own generalized forces (gravity, gyroscopic/internal) at the current state.
    fn own_forces(&self, gravity: f64, out: &mut [f64]);
    /// out −= M a with the item's own mass matrix (the residual's inertia term; by blocks,
    /// without forming M, in every step).
    fn subtract_mass_times(&self, a: &[f64], out: &mut [f64]);
}

impl DofItem for RigidBody {
    fn n_dof(&self) -> usize {
        if self.fixed {
            0
        } else {
            6
        }
    }

    /// M = diag(m I₃, J_w), J_w = R J_b Rᵀ.
    fn mass(&self, out: &mut [f64]) {
        for d in 0..3 {
            out[d * 6 + d] += self.mass;
        }
        let j = self.inertia_world();
        for r in 0..3 {
            for c in 0..3 {
                out[(3 + r) * 6 + 3 + c] += j[(r, c)];
            }
        }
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
}

/// World-frame velocity of a point on a body given its pose/twist, for outputs.
pub fn point_velocity(pose: &Pose, twist: &Twist, s: &Vector3<f64>) -> Vector3<f64> {
    twist.point_velocity(&(pose.q * s))
}
