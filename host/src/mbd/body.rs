//! A rigid body: pose on R³ × SO(3) (position of the CG and a unit quaternion), world-frame
//! velocities, mass and inertia. Positions and velocities are separate types; increments are
//! applied on the manifold (see [`super::rotation::rotate_world`]).

use super::rotation::{cardan_xyz, rotate_world};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::cell::Cell;

/// Pose: CG position (world, m) and orientation relative to the equilibrium orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// CG position (m, world frame: z up, origin at the still-water level).
    pub r: Vector3<f64>,
    /// Orientation: the rotation from the equilibrium orientation (body axes = world axes there)
    /// to the current one, as a unit quaternion.
    pub q: UnitQuaternion<f64>,
}

impl Pose {
    /// The pose after the world-frame increment (Δr, Δθ): r + Δr, exp(\[Δθ\]×) R.
    pub fn incremented(&self, d: &[f64]) -> Pose {
        Pose {
            r: self.r + Vector3::new(d[0], d[1], d[2]),
            q: rotate_world(&self.q, &Vector3::new(d[3], d[4], d[5])),
        }
    }

    /// (x, y, z, roll, pitch, yaw): the CG position and Cardan XYZ angles.
    pub fn coordinates(&self) -> [f64; 6] {
        let a = cardan_xyz(&self.q);
        [self.r.x, self.r.y, self.r.z, a[0], a[1], a[2]]
    }

    /// World position of a material point given by its offset `s` (world, at equilibrium) from
    /// the CG.
    pub fn point(&self, s: &Vector3<f64>) -> Vector3<f64> {
        self.r + self.q * s
    }
}

/// Twist: linear velocity of the CG and angular velocity, both in the world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Linear velocity of the CG (m/s, world frame).
    pub v: Vector3<f64>,
    /// Angular velocity ω (rad/s, world frame).
    pub w: Vector3<f64>,
}

impl Twist {
    /// The twist from (v_x, v_y, v_z, ω_x, ω_y, ω_z) in the first six entries of `x` (m/s,
    /// rad/s, world frame); panics if `x` is shorter than 6.
    pub fn from_slice(x: &[f64]) -> Twist {
        Twist {
            v: Vector3::new(x[0], x[1], x[2]),
            w: Vector3::new(x[3], x[4], x[5]),
        }
    }
    /// (v_x, v_y, v_z, ω_x, ω_y, ω_z) (m/s, rad/s, world frame), the order of a body's dof.
    pub fn to_array(&self) -> [f64; 6] {
        [self.v.x, self.v.y, self.v.z, self.w.x, self.w.y, self.w.z]
    }
    /// Velocity of the material point at world offset `p` from the CG: v + ω × p.
    pub fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(p)
    }
}

/// A motion imposed on a body: it owns no dof and moves as told ([`Harmonic`] from a case file,
/// or a [`Track`] that an outside code sets step by step: the OpenFAST plugin's platform).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Prescribed {
    /// A harmonic motion about equilibrium.
    Harmonic(Harmonic),
    /// A cubic Hermite track between two states.
    Track(Track),
}

impl Prescribed {
    /// The pose (about equilibrium `cg`) and twist at time t.
    pub fn at(&self, cg: &Vector3<f64>, t: f64) -> (Pose, Twist) {
        let (q, v) = match self {
            Prescribed::Harmonic(h) => h.displacement(t),
            Prescribed::Track(k) => k.displacement(t),
        };
        let rot = super::rotation::from_cardan_xyz([q[3], q[4], q[5]]);
        (
            Pose {
                r: cg + Vector3::new(q[0], q[1], q[2]),
                q: rot,
            },
            Twist::from_slice(&v),
        )
    }

    /// The second derivative q̈(t).
    pub fn acceleration(&self, t: f64) -> [f64; 6] {
        match self {
            Prescribed::Harmonic(h) => h.acceleration(t),
            Prescribed::Track(k) => k.acceleration(t),
        }
    }

    /// The driving angular frequency 2π / period of a harmonic motion; 0 for a track.
    pub fn omega(&self) -> f64 {
        match self {
            Prescribed::Harmonic(h) => 2.0 * std::f64::consts::PI / h.period,
            Prescribed::Track(_) => 0.0,
        }
    }
}

/// A harmonic motion imposed on a body (e.g. a platform driving its fairleads): the
/// displacement from equilibrium (x, y, z, Cardan angles)
///
///   q(t) = offset + amplitude · sin(2π t / period + phase),
///
/// and its time derivative as the twist (small angles: the angle rates are the angular
/// velocity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Mean displacement (m, rad).
    pub offset: [f64; 6],
    /// Amplitude per dof (m, rad).
    pub amplitude: [f64; 6],
    /// Period (s), > 0.
    pub period: f64,
    /// Phase (rad).
    pub phase: f64,
}

impl Harmonic {
    /// The displacement q(t) and its rate.
    pub fn displacement(&self, t: f64) -> ([f64; 6], [f64; 6]) {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let (s, c) = (w * t + self.phase).sin_cos();
        (
            std::array::from_fn(|d| self.offset[d] + self.amplitude[d] * s),
            std::array::from_fn(|d| self.amplitude[d] * w * c),
        )
    }

    /// The second derivative q̈(t) = −amplitude · (2π/period)² · sin(2π t / period + phase).
    pub fn acceleration(&self, t: f64) -> [f64; 6] {
        let w = 2.0 * std::f64::consts::PI / self.period;
        let s = (w * t + self.phase).sin();
        std::array::from_fn(|d| -self.amplitude[d] * w * w * s)
    }
}

/// A motion set from outside, one interval at a time: the displacement from equilibrium (x, y,
/// z, Cardan angles) and its rate given at t0 and t1, and between them the cubic Hermite
/// interpolant (s = (t − t0)/h, h = t1 − t0)
///
///   q(t) = h00(s) q0 + h h10(s) v0 + h01(s) q1 + h h11(s) v1,
///   h00 = 2s³ − 3s² + 1, h10 = s³ − 2s² + s, h01 = −2s³ + 3s², h11 = s³ − s²,
///
/// which matches q and q̇ at both ends; before t0 it holds (q0, v0), after t1 (q1, v1). The
/// angle rates are taken as the angular velocity (small angles, as the OpenFAST interface
/// states its rotations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Start time (s).
    pub t0: f64,
    /// Displacement and rate at t0.
    pub q0: [f64; 6],
    /// Rate at t0.
    pub v0: [f64; 6],
    /// End time (s), ≥ t0.
    pub t1: f64,
    /// Displacement at t1.
    pub q1: [f64; 6],
    /// Rate at t1.
    pub v1: [f64; 6],
}

impl Track {
    /// Holding (q, v) at all times.
    pub fn hold(t: f64, q: [f64; 6], v: [f64; 6]) -> Track {
        Track {
            t0: t,
            q0: q,
            v0: v,
            t1: t,
            q1: q,
            v1: v,
        }
    }

    /// The next interval: from this track's end state to (q1, v1) at t1.
    pub fn then(&self, t1: f64, q1: [f64; 6], v1: [f64; 6]) -> Track {
        Track {
            t0: self.t1,
            q0: self.q1,
            v0: self.v1,
            t1,
            q1,
            v1,
        }
    }

    /// (s, h) of time t, s clamped to [0, 1]; None on a zero-length interval.
    fn local(&self, t: f64) -> Option<(f64, f64)> {
        let h = self.t1 - self.t0;
        (h > 0.0).then(|| (((t - self.t0) / h).clamp(0.0, 1.0), h))
    }

    /// The displacement q(t) and its rate (the derivative of the interpolant).
    pub fn displacement(&self, t: f64) -> ([f64; 6], [f64; 6]) {
        let Some((s, h)) = self.local(t) else {
            return (self.q1, self.v1);
        };
        if t >= self.t1 {
            return (self.q1, self.v1);
        }
        if t <= self.t0 {
            return (self.q0, self.v0);
        }
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        );
        let (q0, v0, q1, v1) = (&self.q0, &self.v0, &self.q1, &self.v1);
        (
            std::array::from_fn(|d| h00 * q0[d] + h * h10 * v0[d] + h01 * q1[d] + h * h11 * v1[d]),
            std::array::from_fn(|d| (d00 * q0[d] + d01 * q1[d]) / h + d10 * v0[d] + d11 * v1[d]),
        )
    }

    /// The second derivative of the interpolant (0 outside the interval).
    pub fn acceleration(&self, t: f64) -> [f64; 6] {
        let Some((s, h)) = self.local(t) else {
            return [0.0; 6];
        };
        let (a00, a10, a01, a11) = (
            12.0 * s - 6.0,
            6.0 * s - 4.0,
            -12.0 * s + 6.0,
            6.0 * s - 2.0,
        );
        let (q0, v0, q1, v1) = (&self.q0, &self.v0, &self.q1, &self.v1);
        std::array::from_fn(|d| {
            (a00 * q0[d] + a01 * q1[d]) / (h * h) + (a10 * v0[d] + a11 * v1[d]) / h
        })
    }
}

/// A rigid body of the system.
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// Body name from the case file (`[[body]]` `name`), used in output column names.
    pub name: String,
    /// Mass (kg), > 0.
    pub mass: f64,
    /// Inertia about the CG in body axes (= world axes at the equilibrium orientation).
    pub inertia_body: Matrix3<f64>,
    /// Equilibrium pose (CG, identity orientation).
    pub equilibrium: Vector3<f64>,
    /// Current pose (the state being integrated).
    pub pose: Pose,
    /// Current velocities (m/s, rad/s, world frame).
    pub twist: Twist,
    /// Welded to the ground: owns no dof.
    pub fixed: bool,
    /// 0-based body index in the BEM file, if hydrodynamic.
    pub bem_body: Option<usize>,
    /// Extra linear damping C (6×6, world, about the CG): F = −C q̇.
    pub linear_damping: Option<[[f64; 6]; 6]>,
    /// Extra linear stiffness K (6×6): F = −K (q − q_eq).
    pub linear_stiffness: Option<[[f64; 6]; 6]>,
    /// A motion imposed on the body (it then owns no dof and moves as told), `None` = free or
    /// fixed.
    pub prescribed: Option<Prescribed>,
    /// The pose at the start of the step being taken ([`super::owner::DofOwner::begin_step`]).
    pub pose_n: Pose,
    /// The Cardan angles of the orientation and the quaternion (bits) they belong to
    /// ([`RigidBody::coordinates`]).
    angle_cache: Cell<([u64; 4], [f64; 3])>,
}

impl RigidBody {
    /// A free body at rest at its equilibrium `cg` (identity orientation), with no hydrodynamics
    /// and no extra damping or stiffness; set the public fields to change that.
    pub fn new(
        name: impl Into<String>,
        mass: f64,
        inertia_body: Matrix3<f64>,
        cg: Vector3<f64>,
    ) -> RigidBody {
        let pose = Pose {
            r: cg,
            q: UnitQuaternion::identity(),
        };
        RigidBody {
            name: name.into(),
            mass,
            inertia_body,
            equilibrium: cg,
            pose,
            twist: Twist::default(),
            fixed: false,
            bem_body: None,
            linear_damping: None,
            linear_stiffness: None,
            prescribed: None,
            pose_n: pose,
            angle_cache: Cell::new(([u64::MAX; 4], [0.0; 3])),
        }
    }

    /// (x, y, z, roll, pitch, yaw), as [`Pose::coordinates`] (bit-identical): the angles (a
    /// rotation matrix, three atan2/asin) are recomputed only when the orientation changed since
    /// the last call — never for a body that only translates.
    pub fn coordinates(&self) -> [f64; 6] {
        let p = &self.pose;
        let q = p.q.coords;
        let key = [q.x.to_bits(), q.y.to_bits(), q.z.to_bits(), q.w.to_bits()];
        let (k, a) = self.angle_cache.get();
        let a = if k == key {
            a
        } else {
            let a = cardan_xyz(&p.q);
            self.angle_cache.set((key, a));
            a
        };
        [p.r.x, p.r.y, p.r.z, a[0], a[1], a[2]]
    }

    /// Moves a prescribed body to its pose at time t (nothing for the others).
    pub fn follow(&mut self, t: f64) {
        if let Some(p) = self.prescribed {
            let (pose, twist) = p.at(&self.equilibrium, t);
            self.pose = pose;
            self.twist = twist;
        }
    }

    /// World-frame inertia J_w = R J_b Rᵀ.
    pub fn inertia_world(&self) -> Matrix3<f64> {
        let r = self.pose.q.to_rotation_matrix();
        r.matrix() * self.inertia_body * r.matrix().transpose()
    }

    /// Displacement from equilibrium (x − x_eq, y − y_eq, z − z_eq, roll, pitch, yaw).
    pub fn displacement(&self) -> [f64; 6] {
        let c = self.pose.coordinates();
        [
            c[0] - self.equilibrium.x,
            c[1] - self.equilibrium.y,
            c[2] - self.equilibrium.z,
            c[3],
            c[4],
            c[5],
        ]
    }
}
