//! Kinematic joints as holonomic constraints Φ(q) = 0 between two bodies (or a body and the
//! ground), with their Jacobians Φ_q with respect to the world-frame increments (δr, δθ) of each
//! body. Built from three primitives, each exact at position level:
//!
//! - point coincidence  p2 − p1 = 0, p_k = r_k + R_k s_k:  ∂p_k = δr_k − [R_k s_k]× δθ_k;
//! - perpendicular directions  u1 · w2 = 0 (u1 fixed in body 1, w2 in body 2):
//!   ∂(u1·w2) = δθ1·(u1 × w2) + δθ2·(w2 × u1);
//! - point on a plane  d · u1 = 0, d = p2 − p1:
//!   ∂(d·u1) = u1·∂p2 − u1·∂p1 + δθ1·(u1 × d),  u·∂p_k = u·δr_k + δθ_k·((R_k s_k) × u).
//!
//! | type | rows | primitives |
//! |---|---|---|
//! | spherical | 3 | point |
//! | revolute (axis a) | 5 | point + a1⊥b2 + a1⊥c2 |
//! | prismatic (axis a) | 5 | a1⊥b2 + a1⊥c2 + b1⊥c2 (no relative rotation) + d·b1 + d·c1 |
//! | fixed | 6 | point + a1⊥b2 + a1⊥c2 + b1⊥c2 |
//! | planar (normal n) | 3 | d·n1 + n1⊥b2 + n1⊥c2 |
//!
//! (a, b, c) is an orthonormal frame completing the axis, attached to each body at equilibrium;
//! a driven joint ([`Joint::drive`], a blade's pitch bearing) attaches side b's frame turned back
//! by the drive angle about a, so its rows hold with side b turned by that angle.

use super::owner::View;
use super::rotation::complete_frame;
use nalgebra::{UnitQuaternion, Vector3};

/// The kind of a joint (case file `[[joints]]` `type`); the rows of each are in the module docs'
/// table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    /// `"fixed"`: no relative motion (6 rows).
    Fixed,
    /// `"revolute"`: rotation about the axis only (5 rows).
    Revolute,
    /// `"prismatic"`: translation along the axis only (5 rows).
    Prismatic,
    /// `"spherical"`: the two points coincide, rotation free (3 rows).
    Spherical,
    /// `"planar"`: the point of side b stays in the plane of normal n through side a, rotation
    /// only about n (3 rows).
    Planar,
}

impl JointType {
    /// Number of constraint equations.
    pub fn rows(self) -> usize {
        match self {
            JointType::Fixed => 6,
            JointType::Revolute | JointType::Prismatic => 5,
            JointType::Spherical | JointType::Planar => 3,
        }
    }
}

/// What one side of a joint (or a line end) is attached to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attachment {
    /// The fixed world frame at an absolute point (m).
    Ground(Vector3<f64>),
    /// A material point of a rigid body: body index and the point's offset from the CG (world
    /// axes at equilibrium).
    Body {
        /// Body index into the system's bodies.
        body: usize,
        /// Offset of the point from the CG (m, world axes at equilibrium).
        s: Vector3<f64>,
    },
    /// A node of a cable (its position; a cable node has no orientation, so it only takes
    /// spherical joints).
    CableNode {
        /// Cable index into the system's cables.
        cable: usize,
        /// Node index along the cable (0 = end A).
        node: usize,
    },
    /// A node of a beam: its position and rotation (from the reference configuration), so it
    /// takes every joint type — a fixed joint welds a body to it.
    BeamNode {
        /// Beam index into the system's beams.
        beam: usize,
        /// Node index along the beam (0 = the first).
        node: usize,
    },
}

/// The global dof a side's Jacobian (δr, δθ) acts on: the first translation dof and the first
/// rotation dof, `None` where the side has none (the ground, a fixed body).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SideDofs {
    /// First of the three translation dof.
    pub trans: Option<usize>,
    /// First of the three rotation dof.
    pub rot: Option<usize>,
}

impl SideDofs {
    /// The global dof of Jacobian entry d (0..3 translation, 3..6 rotation), if any.
    #[inline]
    pub fn dof(&self, d: usize) -> Option<usize> {
        if d < 3 {
            self.trans.map(|o| o + d)
        } else {
            self.rot.map(|o| o + d - 3)
        }
    }
}

impl Attachment {
    /// The body index, for a body attachment.
    pub fn body(&self) -> Option<usize> {
        match self {
            Attachment::Body { body, .. } => Some(*body),
            _ => None,
        }
    }

    /// True for an attachment with no orientation (a cable node).
    pub fn is_point_only(&self) -> bool {
        matches!(self, Attachment::CableNode { .. })
    }

    /// The global dof of this side in the current layout.
    pub fn dofs(&self, view: &View) -> SideDofs {
        match self {
            Attachment::Ground(_) => SideDofs::default(),
            Attachment::Body { body, .. } => match view.layout.body(*body) {
                Some(o) => SideDofs {
                    trans: Some(o),
                    rot: Some(o + 3),
                },
                None => SideDofs::default(),
            },
            Attachment::CableNode { cable, node } => SideDofs {
                trans: Some(view.layout.cable(*cable) + 6 * node),
                rot: None,
            },
            Attachment::BeamNode { beam, node } => {
                let o = view.layout.beam(*beam) + 6 * node;
                SideDofs {
                    trans: Some(o),
                    rot: Some(o + 3),
                }
            }
        }
    }
}

/// A joint between `a` (body 1) and `b` (body 2).
#[derive(Clone, Debug)]
pub struct Joint {
    /// Joint name (case file `[[joints]] name`, default `joint<k>`, or generated for a turbine's
    /// shaft), used in messages and the reaction output columns.
    pub name: String,
    /// The joint type (which constraint rows).
    pub kind: JointType,
    /// Side a (body 1): the frame's reference side.
    pub a: Attachment,
    /// Side b (body 2).
    pub b: Attachment,
    /// Frame (axis, b, c) at equilibrium.
    pub frame: [Vector3<f64>; 3],
    /// A driven joint: side b turned by this angle about the axis relative to side a (rad,
    /// right-handed; set from outside, e.g. a blade's pitch), so its constraints hold at
    /// R_b = R_a Rot(axis, angle) instead of R_b = R_a. Default none (0).
    pub drive: Option<std::sync::Arc<Drive>>,
}

/// The angle of a driven joint ([`Joint::drive`]), shared with what sets it.
#[derive(Debug, Default)]
pub struct Drive(std::sync::atomic::AtomicU64);

impl Drive {
    /// The angle (rad).
    pub fn get(&self) -> f64 {
        f64::from_bits(self.0.load(std::sync::atomic::Ordering::Relaxed))
    }
    /// Sets the angle (rad).
    pub fn set(&self, angle: f64) {
        self.0
            .store(angle.to_bits(), std::sync::atomic::Ordering::Relaxed)
    }
}

/// A constraint row: value and Jacobians with respect to (δr, δθ) of side a and side b.
#[derive(Clone, Copy, Debug, Default)]
pub struct Row {
    /// Φ: the constraint violation (m for point rows, dimensionless for direction rows).
    pub value: f64,
    /// ∂Φ/∂(δr, δθ) of side a (world frame).
    pub ja: [f64; 6],
    /// ∂Φ/∂(δr, δθ) of side b (world frame).
    pub jb: [f64; 6],
}

fn v6(a: Vector3<f64>, b: Vector3<f64>) -> [f64; 6] {
    [a.x, a.y, a.z, b.x, b.y, b.z]
}

/// Current geometry of one side: point p, its lever R s, and the rotation R.
struct Geo {
    p: Vector3<f64>,
    lever: Vector3<f64>,
    rot: UnitQuaternion<f64>,
}

fn geo(side: &Attachment, view: &View) -> Geo {
    match side {
        Attachment::Body { body, s } => {
            let pose = &view.bodies[*body].pose;
            let lever = pose.q * s;
            Geo {
                p: pose.r + lever,
                lever,
                rot: pose.q,
            }
        }
        Attachment::Ground(p) => Geo {
            p: *p,
            lever: Vector3::zeros(),
            rot: UnitQuaternion::identity(),
        },
        Attachment::CableNode { cable, node } => Geo {
            p: Vector3::from(view.cables[*cable].node_position(*node)),
            lever: Vector3::zeros(),
            rot: UnitQuaternion::identity(),
        },
        Attachment::BeamNode { beam, node } => {
            let b = &view.beams[*beam];
            Geo {
                p: b.x[*node],
                lever: Vector3::zeros(),
                rot: b.rot[*node],
            }
        }
    }
}

impl Joint {
    /// Builds a joint at equilibrium: `point` (world) and `axis` (world, any length) — the axis is
    /// ignored by spherical joints and optional (default z) for fixed ones. A side is a body
    /// (index, its CG at equilibrium) or the ground (`None`).
    pub fn new(
        name: String,
        kind: JointType,
        a: Option<(usize, Vector3<f64>)>,
        b: Option<(usize, Vector3<f64>)>,
        point: Vector3<f64>,
        axis: Vector3<f64>,
    ) -> Joint {
        let side = |s: Option<(usize, Vector3<f64>)>| match s {
            Some((i, cg)) => Attachment::Body {
                body: i,
                s: point - cg,
            },
            None => Attachment::Ground(point),
        };
        Joint::between(name, kind, side(a), side(b), axis)
    }

    /// A joint between two attachments whose points coincide at equilibrium, with `axis` (world,
    /// any length; default z when zero).
    pub fn between(
        name: String,
        kind: JointType,
        a: Attachment,
        b: Attachment,
        axis: Vector3<f64>,
    ) -> Joint {
        let ax = if axis.norm() > 0.0 {
            axis.normalize()
        } else {
            Vector3::z()
        };
        let (bb, cc) = complete_frame(&ax);
        Joint {
            name,
            kind,
            a,
            b,
            frame: [ax, bb, cc],
            drive: None,
        }
    }

    /// Number of constraint equations ([`JointType::rows`]).
    pub fn rows(&self) -> usize {
        self.kind.rows()
    }

    /// Evaluates Φ and Φ_q for the current state into `out` (length `rows()`).
    pub fn evaluate(&self, view: &View, out: &mut [Row]) {
        let ga = geo(&self.a, view);
        let gb = geo(&self.b, view);
        let fa: [Vector3<f64>; 3] = [
            ga.rot * self.frame[0],
            ga.rot * self.frame[1],
            ga.rot * self.frame[2],
        ];
        // a driven joint: side b's frame turned back by the angle, fb = R_b Rot(axis, −angle) f
        let rb = match &self.drive {
            Some(d) if d.get() != 0.0 => {
                gb.rot
                    * UnitQuaternion::from_axis_angle(
                        &nalgebra::Unit::new_unchecked(self.frame[0]),
                        -d.get(),
                    )
            }
            _ => gb.rot,
        };
        let fb: [Vector3<f64>; 3] = [rb * self.frame[0], rb * self.frame[1], rb * self.frame[2]];
        let mut k = 0;
        let mut push = |r: Row| {
            out[k] = r;
            k += 1;
        };
        let point = |push: &mut dyn FnMut(Row)| {
            let d = gb.p - ga.p;
            for e in 0..3 {
                let u = Vector3::ith(e, 1.0);
                push(Row {
                    value: d[e],
                    ja: v6(-u, -ga.lever.cross(&u)),
                    jb: v6(u, gb.lever.cross(&u)),
                });
            }
        };
        let perp = |push: &mut dyn FnMut(Row), u1: Vector3<f64>, w2: Vector3<f64>| {
            push(Row {
                value: u1.dot(&w2),
                ja: v6(Vector3::zeros(), u1.cross(&w2)),
                jb: v6(Vector3::zeros(), w2.cross(&u1)),
            });
        };
        let on_plane = |push: &mut dyn FnMut(Row), u1: Vector3<f64>| {
            let d = gb.p - ga.p;
            let ja_rot = -ga.lever.cross(&u1) + u1.cross(&d);
            push(Row {
                value: d.dot(&u1),
                ja: v6(-u1, ja_rot),
                jb: v6(u1, gb.lever.cross(&u1)),
            });
        };
        match self.kind {
            JointType::Spherical => point(&mut push),
            JointType::Revolute => {
                point(&mut push);
                perp(&mut push, fa[0], fb[1]);
                perp(&mut push, fa[0], fb[2]);
            }
            JointType::Prismatic => {
                perp(&mut push, fa[0], fb[1]);
                perp(&mut push, fa[0], fb[2]);
                perp(&mut push, fa[1], fb[2]);
                on_plane(&mut push, fa[1]);
                on_plane(&mut push, fa[2]);
            }
            JointType::Fixed => {
                point(&mut push);
                perp(&mut push, fa[0], fb[1]);
                perp(&mut push, fa[0], fb[2]);
                perp(&mut push, fa[1], fb[2]);
            }
            JointType::Planar => {
                on_plane(&mut push, fa[0]);
                perp(&mut push, fa[0], fb[1]);
                perp(&mut push, fa[0], fb[2]);
            }
        }
        debug_assert_eq!(k, self.rows());
    }
}

#[cfg(test)]
mod tests {
    use super::super::body::{Pose, RigidBody};
    use super::super::owner::Layout;
    use super::*;
    use nalgebra::{Matrix3, UnitQuaternion};

    /// Φ and Φ_q of `j` with the two bodies at `poses`.
    fn rows_at(j: &Joint, poses: &[Pose; 2], cgs: [Vector3<f64>; 2]) -> Vec<Row> {
        let bodies: Vec<RigidBody> = (0..2)
            .map(|i| {
                let mut b = RigidBody::new("b", 1.0, Matrix3::identity(), cgs[i]);
                b.pose = poses[i];
                b
            })
            .collect();
        let layout = Layout::new(&bodies, &[], &[]);
        let view = View {
            bodies: &bodies,
            cables: &[],
            beams: &[],
            layout: &layout,
            gravity: 0.0,
            statics: false,
        };
        let mut rows = vec![Row::default(); j.rows()];
        j.evaluate(&view, &mut rows);
        rows
    }

    /// A driven fixed joint holds (Φ = 0) with side b turned by the drive angle about the axis,
    /// and not without the turn; its Jacobian matches central differences.
    #[test]
    fn test_joint_drive_turns_side_b() {
        let (cg1, cg2) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.2, 0.0));
        let point = Vector3::new(0.5, 0.1, 0.0);
        let axis = Vector3::new(1.0, 0.2, 0.0).normalize();
        let mut j = Joint::new(
            "pitch".into(),
            JointType::Fixed,
            Some((0, cg1)),
            Some((1, cg2)),
            point,
            axis,
        );
        let d = std::sync::Arc::new(Drive::default());
        d.set(0.4);
        j.drive = Some(d);
        let q1 = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.3, 0.2));
        let turn = UnitQuaternion::from_scaled_axis(axis * 0.4);
        // side b turned by 0.4 about the axis (through the point) relative to side a
        let q2 = q1 * turn;
        let p_world = cg1 + q1 * (point - cg1);
        let r2 = p_world - q2 * (point - cg2);
        let poses = [Pose { r: cg1, q: q1 }, Pose { r: r2, q: q2 }];
        let rows = rows_at(&j, &poses, [cg1, cg2]);
        assert!(
            rows.iter().all(|r| r.value.abs() < 1e-12),
            "{:?}",
            rows.iter().map(|r| r.value).collect::<Vec<_>>()
        );
        let unturned = [
            poses[0],
            Pose {
                r: p_world - q1 * (point - cg2),
                q: q1,
            },
        ];
        assert!(rows_at(&j, &unturned, [cg1, cg2])
            .iter()
            .any(|r| r.value.abs() > 0.1));
        let h = 1e-6;
        for d in 0..6 {
            let mut inc = [0.0; 6];
            inc[d] = h;
            let plus = [poses[0], poses[1].incremented(&inc)];
            inc[d] = -h;
            let minus = [poses[0], poses[1].incremented(&inc)];
            let (rp, rm) = (
                rows_at(&j, &plus, [cg1, cg2]),
                rows_at(&j, &minus, [cg1, cg2]),
            );
            for r in 0..6 {
                let fd = (rp[r].value - rm[r].value) / (2.0 * h);
                assert!(
                    (fd - rows[r].jb[d]).abs() < 1e-7,
                    "dof {d} row {r}: {fd} vs {}",
                    rows[r].jb[d]
                );
            }
        }
    }

    /// The Jacobians agree with central differences of Φ for every joint type.
    #[test]
    fn test_joint_jacobians_match_finite_differences() {
        let cg1 = Vector3::new(0.3, -0.2, 1.0);
        let cg2 = Vector3::new(1.0, 0.5, -0.4);
        let base = [
            Pose {
                r: cg1 + Vector3::new(0.01, 0.02, -0.01),
                q: UnitQuaternion::from_scaled_axis(Vector3::new(0.05, -0.02, 0.1)),
            },
            Pose {
                r: cg2 + Vector3::new(-0.03, 0.01, 0.02),
                q: UnitQuaternion::from_scaled_axis(Vector3::new(-0.04, 0.03, 0.02)),
            },
        ];
        for kind in [
            JointType::Fixed,
            JointType::Revolute,
            JointType::Prismatic,
            JointType::Spherical,
            JointType::Planar,
        ] {
            for ground in [false, true] {
                let a = if ground { None } else { Some((0usize, cg1)) };
                let j = Joint::new(
                    "j".into(),
                    kind,
                    a,
                    Some((1, cg2)),
                    Vector3::new(0.5, 0.0, 0.2),
                    Vector3::new(0.2, 1.0, 0.3),
                );
                let rows = rows_at(&j, &base, [cg1, cg2]);
                let h = 1e-6;
                for body in 0..2 {
                    if ground && body == 0 {
                        continue;
                    }
                    for d in 0..6 {
                        let mut inc = [0.0; 6];
                        inc[d] = h;
                        let mut plus = base;
                        plus[body] = base[body].incremented(&inc);
                        inc[d] = -h;
                        let mut minus = base;
                        minus[body] = base[body].incremented(&inc);
                        let (rp, rm) = (
                            rows_at(&j, &plus, [cg1, cg2]),
                            rows_at(&j, &minus, [cg1, cg2]),
                        );
                        for r in 0..j.rows() {
                            let fd = (rp[r].value - rm[r].value) / (2.0 * h);
                            let an = if body == 0 {
                                rows[r].ja[d]
                            } else {
                                rows[r].jb[d]
                            };
                            assert!(
                                (fd - an).abs() < 1e-7,
                                "{kind:?} ground={ground} body {body} dof {d} row {r}: \
                                 fd {fd} vs {an}"
                            );
                        }
                    }
                }
            }
        }
    }
}
