//! Viscous loads on the bodies, which potential flow leaves out: a quadratic drag matrix and
//! Morison drag on slender members (strip theory), on the body's velocity relative to the water.
//!
//! **Quadratic drag** (HydroDyn's `AddBQuad`, WEC-Sim's `quadDrag` in matrix form), about the
//! reference point, with V_rel the body's twist minus the water velocity at the reference point
//! (translations; the water does not rotate):
//!
//! ```text
//! F_i = −Σ_j B_ij |V_rel,j| V_rel,j,      R_ij = −∂F_i/∂V_j = 2 B_ij |V_rel,j|.
//! ```
//!
//! The matrix may be given about another point p of the body ([`QuadraticDrag::point`],
//! HydroDyn's platform reference point when the body's reference point is its centre of mass):
//! with the lever l = R (p − r) turning with the body, V_rel is the twist at p, (v + ω × l −
//! u_w(p), ω), the force F_p acts there, and about the reference point F = F_p,
//! M = M_p + l × F_p; so R = Tᵀ R_p T with T = [[I, −\[l\]×], [0, I]] (the twist at p is
//! T V).
//!
//! With [`QuadraticDrag::relative`] false the matrix acts on the body's own twist at p, without
//! the water's velocity: HydroDyn's `AddBQuad` does that (`qdot` of the WAMIT mesh in
//! `HydroDyn_CalcOutput`), and so does WEC-Sim's `quadDrag`.
//!
//! **Members** (HydroDyn's Morison members with `PropPot = TRUE`: the potential flow gives their
//! inertia, the members their drag): a cylinder of diameter D from p₁ to p₂ (fixed in the
//! body), cut into strips of length ≤ `strip_length`; on each submerged strip centre p (below the
//! instantaneous surface η), with unit axis a, the relative velocity u = u_w(p) − (v + ω × (p
//! − r)) and its part normal to the axis u_n = u − (u·a) a,
//!
//! ```text
//! f = ½ ρ C_d D |u_n| u_n Δl      (per strip),
//! ```
//!
//! and at each end with an axial drag coefficient (a heave plate, HydroDyn's joint `AxCd`), on
//! the end's area A = π D²/4 and the axial relative velocity u_a = (u·a) a,
//! f = ½ ρ C_a,x A |u_a| u_a. Each f acts at its point: F += f, M += (p − r) × f about the
//! reference point r. Its damping Jacobian per point, mapped to the body's twist by
//! J = [I, −[p − r]×] (the point's velocity J V): R += Jᵀ D J with
//! D = ½ ρ C_d D Δl |u_n| (P_n + ûₙûₙᵀ) (P_n = I − a aᵀ) for a strip and
//! ρ C_a,x A |u_a| a aᵀ for an end.

use crate::waves::{Stretching, WaveField};

/// A slender member of a body (module docs). Points in world coordinates at the body's
/// equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// Body index (0-based).
    pub body: usize,
    /// End points p₁, p₂ (m, world, at equilibrium).
    pub ends: [[f64; 3]; 2],
    /// Diameter D (m).
    pub diameter: f64,
    /// Transverse drag coefficient C_d.
    pub cd: f64,
    /// Axial drag coefficient at end 1 and end 2 (on π D²/4; 0 = none).
    pub axial_cd: [f64; 2],
    /// Largest strip length (m). HydroDyn's `MDivSize`; default 1 m.
    pub strip_length: f64,
}

/// A quadratic drag matrix (module docs) and the point it is about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticDrag {
    /// B (6×6): force and moment about `point` per squared relative twist component.
    pub matrix: [[f64; 6]; 6],
    /// The point (m, world, at equilibrium) the matrix is about. Default `None` = the body's
    /// reference point.
    pub point: Option<[f64; 3]>,
    /// On the twist relative to the water (true, the default) or on the body's own twist
    /// (false: HydroDyn's `AddBQuad`, WEC-Sim's `quadDrag`).
    pub relative: bool,
}

/// One drag point of a member, in the body's frame at equilibrium.
#[derive(Clone, Copy, Debug)]
struct DragPoint {
    body: usize,
    /// Offset from the body's reference point at equilibrium (m).
    offset: [f64; 3],
    /// Unit axis at equilibrium.
    axis: [f64; 3],
    /// ½ ρ C_d D Δl (normal drag) and ½ ρ C_a,x A (axial drag).
    normal: f64,
    axial: f64,
}

/// One body's quadratic drag as [`ViscousDrag`] keeps it: B (6×6), the offset (m, world, at
/// equilibrium) of its point from the reference point (`None`: at the reference point), and
/// whether it acts on the twist relative to the water.
type BodyQuadratic = ([[f64; 6]; 6], Option<[f64; 3]>, bool);

/// The viscous loads of all bodies (module docs), with the state of their last evaluation (the
/// damping Jacobian is formed from it only when asked: a step's iterations need the force, the
/// matrix only when it is assembled).
#[derive(Clone, Debug)]
pub struct ViscousDrag {
    /// Per body: the quadratic drag matrix B (6×6), if any, the offset of its point from the
    /// reference point at equilibrium (`None`: at the reference point), and whether it acts on
    /// the velocity relative to the water.
    quadratic: Vec<Option<BodyQuadratic>>,
    points: Vec<DragPoint>,
    stretching: Stretching,
    /// (t, q, v) of the last [`ViscousDrag::force`].
    last: (f64, Vec<f64>, Vec<f64>),
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// R = Rx(φ) Ry(θ) Rz(ψ) of Cardan angles (the convention of the body positions).
fn rotation(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    let (sa, ca) = roll.sin_cos();
    let (sb, cb) = pitch.sin_cos();
    let (sc, cc) = yaw.sin_cos();
    [
        [cb * cc, -cb * sc, sb],
        [ca * sc + sa * sb * cc, ca * cc - sa * sb * sc, -sa * cb],
        [sa * sc - ca * sb * cc, sa * cc + ca * sb * sc, ca * cb],
    ]
}

#[inline]
fn rotate(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

impl ViscousDrag {
    /// The drag of `n_bodies` bodies with reference points `refs` (equilibrium, world), quadratic
    /// drag matrices `quadratic` (per body, `None` = none) and `members`, in water of density
    /// `rho`; `stretching` for the kinematics of points above the mean level.
    pub fn new(
        refs: &[[f64; 3]],
        quadratic: Vec<Option<QuadraticDrag>>,
        members: &[Member],
        rho: f64,
        stretching: Stretching,
    ) -> ViscousDrag {
        let n = refs.len();
        let mut quadratic: Vec<Option<BodyQuadratic>> = quadratic
            .iter()
            .zip(refs)
            .map(|(q, r)| {
                q.map(|q| {
                    (
                        q.matrix,
                        q.point
                            .map(|p| [p[0] - r[0], p[1] - r[1], p[2] - r[2]])
                            .filter(|o| *o != [0.0; 3]),
                        q.relative,
                    )
                })
            })
            .collect();
        let mut points = Vec::new();
        for m in members {
            let r = refs[m.body];
            let [p1, p2] = m.ends;
            let d = [p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]];
            let len = dot(d, d).sqrt();
            if len == 0.0 {
                continue;
            }
            let axis = [d[0] / len, d[1] / len, d[2] / len];
            let strips = (len / m.strip_length.max(1e-6)).ceil().max(1.0) as usize;
            let dl = len / strips as f64;
            for k in 0..strips {
                let s = (k as f64 + 0.5) * dl;
                let p = [
                    p1[0] + axis[0] * s,
                    p1[1] + axis[1] * s,
                    p1[2] + axis[2] * s,
                ];
                points.push(DragPoint {
                    body: m.body,
                    offset: [p[0] - r[0], p[1] - r[1], p[2] - r[2]],
                    axis,
                    normal: 0.5 * rho * m.cd * m.diameter * dl,
                    axial: 0.0,
                });
            }
            let area = std::f64::consts::PI * m.diameter * m.diameter / 4.0;
            for (e, p) in [(0, p1), (1, p2)] {
                if m.axial_cd[e] > 0.0 {
                    points.push(DragPoint {
                        body: m.body,
                        offset: [p[0] - r[0], p[1] - r[1], p[2] - r[2]],
                        axis,
                        normal: 0.0,
                        axial: 0.5 * rho * m.axial_cd[e] * area,
                    });
                }
            }
        }
        quadratic.resize(n, None);
        ViscousDrag {
            quadratic,
            points,
            stretching,
            last: (0.0, vec![0.0; 6 * n], vec![0.0; 6 * n]),
        }
    }

    /// True when no body has any viscous load.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty() && self.quadratic.iter().all(|q| q.is_none())
    }

    /// Body `b`'s R = −∂F/∂V (6×6) at the state of the last [`ViscousDrag::force`] (`waves`
    /// the same field).
    pub fn damping(&self, waves: Option<&WaveField>, b: usize) -> [[f64; 6]; 6] {
        let (t, q, v) = (&self.last.0, &self.last.1, &self.last.2);
        let n = q.len();
        let mut scratch = vec![0.0; n];
        let mut jac = vec![[[0.0; 6]; 6]; n / 6];
        self.evaluate(waves, *t, q, v, &mut scratch, Some(&mut jac));
        jac[b]
    }

    /// The viscous force and moment on each body about its reference point (into `out`, 6N,
    /// overwritten) at time t, positions `q` (x, y, z, Cardan angles per body) and twists `v`
    /// (world frame); `waves` for the water kinematics (`None` or still water: none).
    pub fn force(
        &mut self,
        waves: Option<&WaveField>,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
    ) {
        self.last.0 = t;
        self.last.1.clear();
        self.last.1.extend_from_slice(q);
        self.last.2.clear();
        self.last.2.extend_from_slice(v);
        self.evaluate(waves, t, q, v, out, None);
    }

    /// The force into `out` and, with `jac`, each body's damping Jacobian.
    fn evaluate(
        &self,
        waves: Option<&WaveField>,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
        mut jac: Option<&mut Vec<[[f64; 6]; 6]>>,
    ) {
        out.iter_mut().for_each(|x| *x = 0.0);
        let still = waves.is_none_or(|w| w.is_still());
        let e = Eval {
            waves,
            still,
            t,
            q,
            v,
        };
        self.quadratic_loads(&e, out, jac.as_deref_mut());
        if self.points.is_empty() {
            return;
        }
        let rots: Vec<[[f64; 3]; 3]> = (0..q.len() / 6)
            .map(|b| rotation(q[6 * b + 3], q[6 * b + 4], q[6 * b + 5]))
            .collect();
        for p in &self.points {
            self.point_load(&e, p, &rots[p.body], out, jac.as_deref_mut());
        }
    }

    /// Every body's quadratic drag (module docs) added to `out` and, with `jac`, to its damping
    /// Jacobian.
    fn quadratic_loads(
        &self,
        e: &Eval<'_>,
        out: &mut [f64],
        mut jac: Option<&mut Vec<[[f64; 6]; 6]>>,
    ) {
        let Eval {
            waves,
            still,
            t,
            q,
            v,
        } = *e;
        for (b, qd) in self.quadratic.iter().enumerate() {
            let Some((bq, offset, relative)) = qd else {
                continue;
            };
            let waves = if *relative { waves } else { None };
            let still = still || !*relative;
            if let Some(o) = offset {
                self.quadratic_at_point(b, bq, *o, waves, t, q, v, out, jac.as_deref_mut());
                continue;
            }
            let mut vr = [0.0; 6];
            vr.copy_from_slice(&v[6 * b..6 * b + 6]);
            if !still {
                let k = waves.expect("waves").kinematics(
                    q[6 * b],
                    q[6 * b + 1],
                    q[6 * b + 2],
                    t,
                    self.stretching,
                );
                for d in 0..3 {
                    vr[d] -= k.velocity[d];
                }
            }
            for i in 0..6 {
                for j in 0..6 {
                    out[6 * b + i] -= bq[i][j] * vr[j].abs() * vr[j];
                    if let Some(jac) = jac.as_mut() {
                        jac[b][i][j] += 2.0 * bq[i][j] * vr[j].abs();
                    }
                }
            }
        }
    }

    /// The drag on one member point `p` of body `p.body` (rotation `rot`; module docs), added to
    /// `out` and, with `jac`, to the body's damping Jacobian. Nothing above the surface η.
    fn point_load(
        &self,
        e: &Eval<'_>,
        p: &DragPoint,
        rot: &[[f64; 3]; 3],
        out: &mut [f64],
        jac: Option<&mut Vec<[[f64; 6]; 6]>>,
    ) {
        let Eval {
            waves,
            still,
            t,
            q,
            v,
        } = *e;
        let b = p.body;
        let lever = rotate(rot, p.offset);
        let pos = [
            q[6 * b] + lever[0],
            q[6 * b + 1] + lever[1],
            q[6 * b + 2] + lever[2],
        ];
        let (mut uw, eta) = (
            [0.0; 3],
            if still {
                0.0
            } else {
                waves.expect("waves").elevation(pos[0], pos[1], t)
            },
        );
        if pos[2] > eta {
            return; // above the water
        }
        if !still {
            uw = waves
                .expect("waves")
                .kinematics(pos[0], pos[1], pos[2], t, self.stretching)
                .velocity;
        }
        let vb = [v[6 * b], v[6 * b + 1], v[6 * b + 2]];
        let wb = [v[6 * b + 3], v[6 * b + 4], v[6 * b + 5]];
        let wxl = cross(wb, lever);
        let u = [
            uw[0] - vb[0] - wxl[0],
            uw[1] - vb[1] - wxl[1],
            uw[2] - vb[2] - wxl[2],
        ];
        let a = rotate(rot, p.axis);
        let (f, dmat) = point_drag(p, u, a, jac.is_some());
        let mom = cross(lever, f);
        for d in 0..3 {
            out[6 * b + d] += f[d];
            out[6 * b + 3 + d] += mom[d];
        }
        let Some(jac) = jac else { return };
        add_point_jacobian(&mut jac[b], lever, &dmat);
    }
}

/// What one evaluation of [`ViscousDrag`] reads: the wave field (`None`: no water motion),
/// whether the water is still, the time t (s), positions `q` and twists `v` (6N, world frame).
#[derive(Clone, Copy)]
struct Eval<'a> {
    waves: Option<&'a WaveField>,
    still: bool,
    t: f64,
    q: &'a [f64],
    v: &'a [f64],
}

/// The drag force f (N) of point `p` on the relative water velocity `u` (m/s) with the member's
/// unit axis `a` (world), and, when `with_jac`, its 3×3 damping D = −∂f/∂(point velocity).
fn point_drag(
    p: &DragPoint,
    u: [f64; 3],
    a: [f64; 3],
    with_jac: bool,
) -> ([f64; 3], [[f64; 3]; 3]) {
    let ua = dot(u, a);
    let (mut f, mut dmat) = ([0.0; 3], [[0.0; 3]; 3]);
    if p.normal > 0.0 {
        let un = [u[0] - ua * a[0], u[1] - ua * a[1], u[2] - ua * a[2]];
        let m = dot(un, un).sqrt();
        for i in 0..3 {
            f[i] += p.normal * m * un[i];
        }
        if with_jac {
            for i in 0..3 {
                for j in 0..3 {
                    let pn = (i == j) as u8 as f64 - a[i] * a[j];
                    let nn = if m > 0.0 { un[i] * un[j] / m } else { 0.0 };
                    dmat[i][j] += p.normal * (m * pn + nn);
                }
            }
        }
    }
    if p.axial > 0.0 {
        for i in 0..3 {
            f[i] += p.axial * ua.abs() * ua * a[i];
            if with_jac {
                for j in 0..3 {
                    dmat[i][j] += 2.0 * p.axial * ua.abs() * a[i] * a[j];
                }
            }
        }
    }
    (f, dmat)
}

/// Adds a point's damping `dmat` (3×3, on the point velocity) at lever `lever` (m, world) to its
/// body's 6×6 Jacobian `jac`: R += Jᵀ D J.
fn add_point_jacobian(jac: &mut [[f64; 6]; 6], lever: [f64; 3], dmat: &[[f64; 3]; 3]) {
    // R += Jᵀ D J, J = [I, −[l]×]: the point velocity v + ω × l = v − l × ω
    let skew = [
        [0.0, -lever[2], lever[1]],
        [lever[2], 0.0, -lever[0]],
        [-lever[1], lever[0], 0.0],
    ];
    let mut j = [[0.0; 6]; 3];
    for r in 0..3 {
        j[r][r] = 1.0;
        for c in 0..3 {
            j[r][3 + c] = -skew[r][c];
        }
    }
    let mut dj = [[0.0; 6]; 3];
    for r in 0..3 {
        for c in 0..6 {
            dj[r][c] = (0..3).map(|k| dmat[r][k] * j[k][c]).sum();
        }
    }
    for r in 0..6 {
        for c in 0..6 {
            jac[r][c] += (0..3).map(|k| j[k][r] * dj[k][c]).sum::<f64>();
        }
    }
}

impl ViscousDrag {
    /// Body `b`'s quadratic drag `bq` about the point at `offset` from its reference point
    /// (module docs), added to `out` and, with `jac`, to its damping Jacobian.
    #[allow(clippy::too_many_arguments)]
    fn quadratic_at_point(
        &self,
        b: usize,
        bq: &[[f64; 6]; 6],
        offset: [f64; 3],
        waves: Option<&WaveField>,
        t: f64,
        q: &[f64],
        v: &[f64],
        out: &mut [f64],
        jac: Option<&mut Vec<[[f64; 6]; 6]>>,
    ) {
        let rot = rotation(q[6 * b + 3], q[6 * b + 4], q[6 * b + 5]);
        let l = rotate(&rot, offset);
        let w = [v[6 * b + 3], v[6 * b + 4], v[6 * b + 5]];
        let wxl = cross(w, l);
        let mut vr = [
            v[6 * b] + wxl[0],
            v[6 * b + 1] + wxl[1],
            v[6 * b + 2] + wxl[2],
            w[0],
            w[1],
            w[2],
        ];
        if let Some(wf) = waves.filter(|w| !w.is_still()) {
            let k = wf.kinematics(
                q[6 * b] + l[0],
                q[6 * b + 1] + l[1],
                q[6 * b + 2] + l[2],
                t,
                self.stretching,
            );
            for d in 0..3 {
                vr[d] -= k.velocity[d];
            }
        }
        let mut fp = [0.0; 6];
        for i in 0..6 {
            for j in 0..6 {
                fp[i] -= bq[i][j] * vr[j].abs() * vr[j];
            }
        }
        let m = cross(l, [fp[0], fp[1], fp[2]]);
        for d in 0..3 {
            out[6 * b + d] += fp[d];
            out[6 * b + 3 + d] += fp[3 + d] + m[d];
        }
        let Some(jac) = jac else { return };
        // R = Tᵀ R_p T, T = [[I, −[l]×], [0, I]]
        let mut tm = [[0.0; 6]; 6];
        for i in 0..6 {
            tm[i][i] = 1.0;
        }
        let skew = [[0.0, -l[2], l[1]], [l[2], 0.0, -l[0]], [-l[1], l[0], 0.0]];
        for r in 0..3 {
            for c in 0..3 {
                tm[r][3 + c] = -skew[r][c];
            }
        }
        let mut rt = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                rt[i][j] = (0..6)
                    .map(|k| 2.0 * bq[i][k] * vr[k].abs() * tm[k][j])
                    .sum();
            }
        }
        for i in 0..6 {
            for j in 0..6 {
                jac[b][i][j] += (0..6).map(|k| tm[k][i] * rt[k][j]).sum::<f64>();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R of the last `force` at (q, v) against central differences of the force in v (the
    /// state of that evaluation is what `damping` reads, so it is evaluated there first).
    fn assert_damping_is_the_derivative(vd: &mut ViscousDrag, q: &[f64; 6], v: &[f64; 6]) {
        let mut out = [0.0; 6];
        vd.force(None, 0.0, q, v, &mut out);
        let r = vd.damping(None, 0);
        let scale = r.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
        let e = 1e-6;
        for c in 0..6 {
            let (mut vp, mut vm) = (*v, *v);
            vp[c] += e;
            vm[c] -= e;
            let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
            vd.force(None, 0.0, q, &vp, &mut fp);
            vd.force(None, 0.0, q, &vm, &mut fm);
            for rr in 0..6 {
                let fd = -(fp[rr] - fm[rr]) / (2.0 * e);
                assert!(
                    (fd - r[rr][c]).abs() < 1e-6 * scale,
                    "R[{rr}][{c}] {fd} vs {}",
                    r[rr][c]
                );
            }
        }
    }

    /// A vertical cylinder (D 2 m, 10 m submerged of 12 m) moving in surge at U: the drag is
    /// ½ρC_d D L_sub U² against the motion, its pitch moment about a point at the top is that
    /// force times the arm to the strips' centre; an axial plate at the bottom resists heave with
    /// ½ρC_a,x π D²/4 W²; the damping Jacobian matches central differences of the force.
    #[test]
    fn test_forces_viscous_members_and_quadratic() {
        let rho = 1025.0;
        let m = Member {
            body: 0,
            ends: [[0.0, 0.0, -10.0], [0.0, 0.0, 2.0]],
            diameter: 2.0,
            cd: 0.8,
            axial_cd: [5.0, 0.0],
            strip_length: 0.5,
        };
        let mut vd = ViscousDrag::new(&[[0.0, 0.0, 0.0]], vec![None], &[m], rho, Stretching::None);
        let q = [0.0; 6];
        let mut out = [0.0; 6];
        let u = 1.5;
        vd.force(None, 0.0, &q, &[u, 0.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        let fx = -0.5 * rho * 0.8 * 2.0 * 10.0 * u * u;
        assert!((out[0] - fx).abs() < 1e-9 * fx.abs(), "{out:?}");
        // the strips' centre is 5 m below the reference point:
        // M_y = (−5 ẑ × F x̂)_y = −5 F_x
        assert!((out[4] - (-5.0 * fx)).abs() < 1e-9 * fx.abs(), "{out:?}");
        vd.force(None, 0.0, &q, &[0.0, 0.0, 0.7, 0.0, 0.0, 0.0], &mut out);
        let fz = -0.5 * rho * 5.0 * std::f64::consts::PI * 0.7 * 0.7;
        assert!((out[2] - fz).abs() < 1e-9 * fz.abs(), "{out:?}");
        // Jacobian vs central differences at a general state, with a quadratic drag matrix too
        let mut b = [[0.0; 6]; 6];
        b[0][0] = 1e5;
        b[4][0] = -3e4;
        b[5][5] = 2e6;
        let m = Member {
            body: 0,
            ends: [[1.0, 0.5, -10.0], [0.3, 0.0, 2.0]],
            diameter: 2.0,
            cd: 0.8,
            axial_cd: [5.0, 3.0],
            strip_length: 0.5,
        };
        let mut vd = ViscousDrag::new(
            &[[0.0, 0.0, -1.0]],
            vec![Some(QuadraticDrag {
                matrix: b,
                point: None,
                relative: true,
            })],
            &[m],
            rho,
            Stretching::None,
        );
        let q = [0.1, -0.2, -0.9, 0.02, -0.03, 0.05];
        let v = [0.3, -0.2, 0.4, 0.05, -0.02, 0.03];
        vd.force(None, 0.0, &q, &v, &mut out);
        assert_damping_is_the_derivative(&mut vd, &q, &v);
    }

    /// In a regular wave, the drag relative to the water resists the orbital velocity at its
    /// point (a body at rest feels −B|−u_w|(−u_w)); with `relative = false` (HydroDyn's
    /// `AddBQuad`) a body at rest feels none, and a moving one exactly −B|v|v.
    #[test]
    fn test_forces_viscous_quadratic_relative_or_not() {
        use crate::waves::{Ramp, WaveSpec};
        let waves = WaveField::new(
            WaveSpec::Regular {
                height: 2.0,
                period: 7.5,
                direction: 0.0,
            },
            Ramp::new(0.0),
            None,
            9.81,
        )
        .unwrap();
        let mut b = [[0.0; 6]; 6];
        b[0][0] = 9.23e5;
        b[2][2] = 2.3e6;
        let q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let t = 1.3;
        let k = waves
            .kinematics(0.0, 0.0, 0.0, t, Stretching::None)
            .velocity;
        assert!(k[0].abs() > 0.1 && k[2].abs() > 0.1, "{k:?}");
        for relative in [true, false] {
            let mut vd = ViscousDrag::new(
                &[[0.0; 3]],
                vec![Some(QuadraticDrag {
                    matrix: b,
                    point: None,
                    relative,
                })],
                &[],
                1025.0,
                Stretching::None,
            );
            let mut out = [0.0; 6];
            vd.force(Some(&waves), t, &q, &[0.0; 6], &mut out);
            let want = if relative {
                [b[0][0] * k[0].abs() * k[0], b[2][2] * k[2].abs() * k[2]]
            } else {
                [0.0; 2]
            };
            assert_eq!([out[0], out[2]], want, "relative {relative}");
            vd.force(
                Some(&waves),
                t,
                &q,
                &[0.4, 0.0, -0.2, 0.0, 0.0, 0.0],
                &mut out,
            );
            if !relative {
                assert_eq!([out[0], out[2]], [-b[0][0] * 0.16, b[2][2] * 0.04]);
            }
        }
    }

    /// A quadratic drag matrix about a point 14.4 m above the reference point (HydroDyn's
    /// waterline reference of a semi whose coefficients were moved to its CG): in pure surge at
    /// U the force is −B₁₁U² and the pitch moment about the reference point −B₅₁U²
    /// plus the arm (l × F)_y = 14.4 F_x; pitching at Ω about the reference point moves the point
    /// at 14.4 Ω in surge, resisted there; the point at the reference point gives the plain matrix
    /// bit for bit; the Jacobian matches central differences at a general state.
    #[test]
    fn test_forces_viscous_quadratic_about_a_point() {
        let mut b = [[0.0; 6]; 6];
        b[0][0] = 9.23e5;
        b[0][4] = -8.92e6;
        b[4][0] = -8.92e6;
        b[4][4] = 1.68e10;
        b[2][2] = 2.3e6;
        let (cg, wrp) = ([0.0, 0.0, -14.4], [0.0, 0.0, 0.0]);
        let mut vd = ViscousDrag::new(
            &[cg],
            vec![Some(QuadraticDrag {
                matrix: b,
                point: Some(wrp),
                relative: true,
            })],
            &[],
            1025.0,
            Stretching::None,
        );
        let mut out = [0.0; 6];
        let q = [0.0, 0.0, -14.4, 0.0, 0.0, 0.0];
        let u = 0.8;
        vd.force(None, 0.0, &q, &[u, 0.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        let fx = -b[0][0] * u * u;
        assert!((out[0] - fx).abs() < 1e-12 * fx.abs(), "{out:?}");
        let my = -b[4][0] * u * u + 14.4 * fx;
        assert!((out[4] - my).abs() < 1e-12 * my.abs(), "{out:?}");
        let om = 0.01;
        vd.force(None, 0.0, &q, &[0.0, 0.0, 0.0, 0.0, om, 0.0], &mut out);
        let vp = 14.4 * om; // ω ŷ × 14.4 ẑ = 14.4 ω x̂
        let fx = -b[0][0] * vp * vp - b[0][4] * om * om;
        assert!((out[0] - fx).abs() < 1e-12 * fx.abs(), "{out:?}");
        let my = -b[4][0] * vp * vp - b[4][4] * om * om + 14.4 * fx;
        assert!((out[4] - my).abs() < 1e-9 * my.abs(), "{out:?}");
        // the point at the reference point: the plain path, bit for bit
        let v = [0.3, -0.2, 0.4, 0.05, -0.02, 0.03];
        let q = [0.1, -0.2, -14.3, 0.02, -0.03, 0.05];
        let mut plain = ViscousDrag::new(
            &[cg],
            vec![Some(QuadraticDrag {
                matrix: b,
                point: None,
                relative: true,
            })],
            &[],
            1025.0,
            Stretching::None,
        );
        let mut same = ViscousDrag::new(
            &[cg],
            vec![Some(QuadraticDrag {
                matrix: b,
                point: Some(cg),
                relative: true,
            })],
            &[],
            1025.0,
            Stretching::None,
        );
        let (mut f1, mut f2) = ([0.0; 6], [0.0; 6]);
        plain.force(None, 0.0, &q, &v, &mut f1);
        same.force(None, 0.0, &q, &v, &mut f2);
        assert_eq!(f1, f2);
        vd.force(None, 0.0, &q, &v, &mut out);
        assert_damping_is_the_derivative(&mut vd, &q, &v);
    }
}
