//! Power take-offs and springs between two bodies (or a body and the ground).
//!
//! Translational, along a unit axis e fixed in body 1 (world for the ground), acting between the
//! points p1 (on body 1) and p2 (on body 2) that coincide or are given at equilibrium:
//!   x = (p2 − p1)·e − x0,  ẋ = (ṗ2 − ṗ1)·e,  F = −k x − c ẋ  (+ tables F_x(x) + F_v(ẋ)),
//! applied as +F e at p2 on body 2 and −F e at p1 on body 1. With the row j_k = (e, (R_k s_k) × e)
//! (the same primitive as the joints), ẋ = j2·V2 − j1·V1 and the generalized forces are
//! ±j_kᵀ F. Rotational, about e: θ = the rotation angle of R2 R1ᵀ about e,
//! ω = (ω2 − ω1)·e, M = −k θ − c ω, ±M e on body 2/body 1.
//! Power absorbed by the PTO (output `<pto>.power`): P = −F ẋ (or −M ω); for a pure damper
//! P = c ẋ² ≥ 0.

use super::body::{RigidBody, Twist};
use super::error::SolverError;
use super::load::Load;
use super::owner::{Krm, Pattern, Sink, View};
use nalgebra::{UnitQuaternion, Vector3};

/// The force law of a PTO (case file `[[ptos]]`: `type = "linear"`/`"rotational"` → `Linear`,
/// `type = "table"` → `Table`).
#[derive(Clone, Debug, PartialEq)]
pub enum PtoLaw {
    /// F = −k x − c ẋ.
    Linear {
        /// k (N/m; N·m/rad for a rotational PTO), key `stiffness`, default 0.
        stiffness: f64,
        /// c (N·s/m; N·m·s/rad for a rotational PTO), key `damping`, default 0.
        damping: f64,
    },
    /// F = F_x(x) + F_v(ẋ) by linear interpolation in the tables (held at the ends).
    Table {
        /// F_x: rows [x (m), F (N)] with increasing x, key `force_table`; empty = 0.
        force: Vec<[f64; 2]>,
        /// F_v: rows [ẋ (m/s), F (N)] with increasing ẋ, key `velocity_table`; empty = 0.
        velocity: Vec<[f64; 2]>,
    },
}

/// A power take-off (or spring/damper) between two bodies or a body and the ground, built from
/// a case file's `[[ptos]]` entry (module docs for the kinematics and sign conventions).
#[derive(Clone, Debug)]
pub struct Pto {
    /// Name (`name`, default `pto<k>`); output columns `<name>.power`, `.force`, `.stroke`,
    /// `.rate`.
    pub name: String,
    /// True for a rotational PTO (angle θ about the axis, moment M) instead of a translational
    /// one (stroke x along the axis, force F).
    pub rotational: bool,
    /// The force law.
    pub law: PtoLaw,
    /// Side 1: (body index or None = ground, point offset from the CG (or absolute for ground)).
    /// Points in m, world axes at equilibrium.
    pub a: (Option<usize>, Vector3<f64>),
    /// Side 2, as `a`: the force +F e acts here.
    pub b: (Option<usize>, Vector3<f64>),
    /// Axis at equilibrium (unit), attached to body 1.
    pub axis: Vector3<f64>,
    /// Stroke at equilibrium x0 (so x = 0 there).
    pub x0: f64,
}

/// Kinematics and force of one PTO at one state.
#[derive(Clone, Copy, Debug, Default)]
pub struct PtoState {
    /// Stroke x = (p2 − p1)·e − x0 (m), or angle θ (rad) for a rotational PTO.
    pub x: f64,
    /// Rate ẋ (m/s), or ω (rad/s).
    pub xdot: f64,
    /// Force F on body 2 along e (N), or moment M about e (N·m); −F on body 1.
    pub force: f64,
    /// Absorbed power P = −F ẋ (W); ≥ 0 for a pure damper.
    pub power: f64,
    /// Row j_1 of side a: ẋ contribution with respect to (v, ω) of body 1 (world frame).
    pub ja: [f64; 6],
    /// Row j_2 of side b, as `ja` for body 2; ẋ = j2·V2 − j1·V1.
    pub jb: [f64; 6],
}

fn table(t: &[[f64; 2]], x: f64) -> f64 {
    if t.is_empty() {
        return 0.0;
    }
    if x <= t[0][0] {
        return t[0][1];
    }
    let n = t.len();
    if x >= t[n - 1][0] {
        return t[n - 1][1];
    }
    let i = t.partition_point(|r| r[0] <= x) - 1;
    let s = (x - t[i][0]) / (t[i + 1][0] - t[i][0]);
    t[i][1] + s * (t[i + 1][1] - t[i][1])
}

impl Pto {
    fn side(
        side: &(Option<usize>, Vector3<f64>),
        bodies: &[RigidBody],
    ) -> (
        Vector3<f64>,
        Vector3<f64>,
        Vector3<f64>,
        UnitQuaternion<f64>,
        Twist,
    ) {
        match side.0 {
            Some(i) => {
                let (pose, twist) = (&bodies[i].pose, &bodies[i].twist);
                let lever = pose.q * side.1;
                (
                    pose.r + lever,
                    lever,
                    twist.point_velocity(&lever),
                    pose.q,
                    *twist,
                )
            }
            None => (
                side.1,
                Vector3::zeros(),
                Vector3::zeros(),
                UnitQuaternion::identity(),
                Twist::default(),
            ),
        }
    }

    /// Stroke, rate, force (on body 2, along/about e), absorbed power and the rows j_a, j_b.
    pub fn evaluate(&self, bodies: &[RigidBody]) -> PtoState {
        let (pa, la, va, qa, ta) = Self::side(&self.a, bodies);
        let (pb, lb, vb, qb, tb) = Self::side(&self.b, bodies);
        let e = qa * self.axis;
        let (x, xdot, ja, jb) = if self.rotational {
            let rel = qb * qa.inverse();
            let v = rel.quaternion().imag();
            let theta = 2.0 * v.dot(&e).atan2(rel.quaternion().w);
            let w = (tb.w - ta.w).dot(&e);
            let z = Vector3::zeros();
            (
                theta - self.x0,
                w,
                [z.x, z.y, z.z, e.x, e.y, e.z],
                [z.x, z.y, z.z, e.x, e.y, e.z],
            )
        } else {
            let x = (pb - pa).dot(&e);
            let xdot = (vb - va).dot(&e);
            let ra = la.cross(&e);
            let rb = lb.cross(&e);
            (
                x - self.x0,
                xdot,
                [e.x, e.y, e.z, ra.x, ra.y, ra.z],
                [e.x, e.y, e.z, rb.x, rb.y, rb.z],
            )
        };
        let force = match &self.law {
            PtoLaw::Linear { stiffness, damping } => -stiffness * x - damping * xdot,
            PtoLaw::Table { force, velocity } => table(force, x) + table(velocity, xdot),
        };
        PtoState {
            x,
            xdot,
            force,
            power: -force * xdot,
            ja,
            jb,
        }
    }

    /// Linear stiffness and damping for the iteration matrix (tables: their local slopes).
    pub fn tangent(&self, st: &PtoState) -> (f64, f64) {
        match &self.law {
            PtoLaw::Linear { stiffness, damping } => (*stiffness, *damping),
            PtoLaw::Table { force, velocity } => {
                let slope = |t: &[[f64; 2]], x: f64| {
                    let h = 1e-6 * (1.0 + x.abs());
                    -(table(t, x + h) - table(t, x - h)) / (2.0 * h)
                };
                (
                    slope(force, st.x).max(0.0),
                    slope(velocity, st.xdot).max(0.0),
                )
            }
        }
    }
}

/// A PTO as a load of the system: the generalized forces ±j_kᵀ F on its two bodies and the
/// tangent (k·k_pto + r·c_pto) jᵀ j; output columns `<p>.power`, `<p>.force`, `<p>.stroke`,
/// `<p>.rate`.
pub struct PtoLoad {
    /// The PTO.
    pub pto: Pto,
    /// Its kinematics and force at the last evaluation.
    pub state: PtoState,
}

impl PtoLoad {
    /// The load of `pto` (state zero until evaluated).
    pub fn new(pto: Pto) -> PtoLoad {
        PtoLoad {
            pto,
            state: PtoState::default(),
        }
    }
}

impl Load for PtoLoad {
    fn evaluate(&mut self, view: &View, _t: f64, q: &mut [f64]) -> Result<(), SolverError> {
        let st = self.pto.evaluate(view.bodies);
        if let Some(o) = self.pto.a.0.and_then(|i| view.layout.body(i)) {
            for d in 0..6 {
                q[o + d] -= st.ja[d] * st.force;
            }
        }
        if let Some(o) = self.pto.b.0.and_then(|i| view.layout.body(i)) {
            for d in 0..6 {
                q[o + d] += st.jb[d] * st.force;
            }
        }
        self.state = st;
        Ok(())
    }

    fn tangent(&self, view: &View, f: Krm, sink: &mut dyn Sink) {
        let st = &self.state;
        let (k, c) = self.pto.tangent(st);
        let w = f.k * k + f.r * c;
        if w == 0.0 {
            return;
        }
        let sides = [(self.pto.a.0, -1.0, st.ja), (self.pto.b.0, 1.0, st.jb)];
        for (bi, si, ji) in sides {
            let Some(oi) = bi.and_then(|i| view.layout.body(i)) else {
                continue;
            };
            for (bj, sj, jj) in sides {
                let Some(oj) = bj.and_then(|i| view.layout.body(i)) else {
                    continue;
                };
                let mut local = [0.0; 36];
                for r in 0..6 {
                    for c2 in 0..6 {
                        local[r * 6 + c2] = w * si * sj * ji[r] * jj[c2];
                    }
                }
                sink.add_block(oi, oj, 6, 6, &local, 6, 1.0);
            }
        }
    }

    fn pattern(&self, view: &View, out: &mut Pattern) {
        let offsets: Vec<usize> = [self.pto.a.0, self.pto.b.0]
            .iter()
            .filter_map(|b| b.and_then(|i| view.layout.body(i)))
            .collect();
        for &oi in &offsets {
            for &oj in &offsets {
                out.block(oi..oi + 6, oj..oj + 6);
            }
        }
    }

    fn columns(&self, out: &mut Vec<String>) {
        for s in ["power", "force", "stroke", "rate"] {
            out.push(format!("{}.{s}", self.pto.name));
        }
    }

    fn write(&self, out: &mut Vec<f64>) {
        let st = &self.state;
        out.extend_from_slice(&[st.power, st.force, st.x, st.xdot]);
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
