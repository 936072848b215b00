//! A beam (a tower, a blade): a mesh of corotational beam elements
//! ([`super::corotational_beam`]) that owns its nodes. Node i has 6 dof, its position xᵢ and
//! its rotation Rᵢ from the reference configuration (R³ × SO(3): the increment is x ← xₙ + δx,
//! R ← exp(\[δφ\]×) Rₙ with δφ a world spin, as for a rigid body), numbered node after node from
//! the first (the base): element k couples the 12 consecutive dof 6k … 6k + 11, so the beam's
//! matrix is banded (half-bandwidth 11).
//!
//! Its own forces are the elements' elastic and damping forces, their weight as consistent
//! nodal loads, and point masses at nodes (their weight); the mass is the elements' consistent
//! mass plus the point masses. A body welded to a node is a fixed joint
//! ([`crate::mbd::Attachment::BeamNode`]).

use super::corotational_beam::{BeamElement, BeamSection, ElementState};
use super::PARALLEL_PART;
use crate::mbd::owner::{DofOwner, Krm, Pattern, Sink};
use crate::mbd::rotation::rotate_world;
use crate::mbd::worker::{split_mut, Balance, Scratch};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// A beam mesh (module docs).
#[derive(Clone, Debug)]
pub struct Beam {
    /// Name (output column prefix).
    pub name: String,
    /// Element k between nodes k and k + 1, at reference.
    pub elements: Vec<BeamElement>,
    /// Node positions (m).
    pub x: Vec<Vector3<f64>>,
    /// Node rotations from the reference configuration.
    pub rot: Vec<UnitQuaternion<f64>>,
    /// Node velocities (v, ω world), 6 per node.
    pub v: Vec<f64>,
    /// Point masses (node, kg).
    pub point_masses: Vec<(usize, f64)>,
    x_n: Vec<Vector3<f64>>,
    rot_n: Vec<UnitQuaternion<f64>>,
    /// Where the element loops of the own forces and of M a are split between the cores.
    split_forces: Balance,
    split_mass: Balance,
    /// The elements' 12 forces or M a entries of a shared loop (kept: no allocation per iterate).
    scratch: Scratch<[f64; 12]>,
}

impl Beam {
    /// A straight beam from `a` to `b` of `n_elements` equal elements, its local y axis the part
    /// of `up` normal to the axis, with the section of each element given at the element's
    /// mid-point by `section(s)` (s ∈ [0, 1] from `a`), at rest and unstrained.
    pub fn straight(
        name: impl Into<String>,
        a: Vector3<f64>,
        b: Vector3<f64>,
        up: Vector3<f64>,
        n_elements: usize,
        section: impl Fn(f64) -> BeamSection,
    ) -> Beam {
        let n = n_elements.max(1);
        let x: Vec<Vector3<f64>> = (0..=n)
            .map(|i| a + (b - a) * (i as f64 / n as f64))
            .collect();
        let elements = (0..n)
            .map(|k| BeamElement::new(x[k], x[k + 1], up, section((k as f64 + 0.5) / n as f64)))
            .collect();
        let rot = vec![UnitQuaternion::identity(); n + 1];
        Beam {
            name: name.into(),
            elements,
            v: vec![0.0; 6 * (n + 1)],
            point_masses: Vec::new(),
            x_n: x.clone(),
            rot_n: rot.clone(),
            x,
            rot,
            split_forces: Balance::new(),
            split_mass: Balance::new(),
            scratch: Scratch::new(),
        }
    }

    /// A beam through the nodes `points` (a curved beam: element k a straight element from
    /// points\[k\] to points\[k + 1\]), each element's local y axis the part of `up` normal to it,
    /// its section `section(s)` at its mid-point (s ∈ [0, 1] the fraction of the node count),
    /// at rest and unstrained.
    pub fn through(
        name: impl Into<String>,
        points: Vec<Vector3<f64>>,
        up: Vector3<f64>,
        section: impl Fn(f64) -> BeamSection,
    ) -> Beam {
        let n = points.len() - 1;
        let elements = (0..n)
            .map(|k| {
                BeamElement::new(
                    points[k],
                    points[k + 1],
                    up,
                    section((k as f64 + 0.5) / n as f64),
                )
            })
            .collect();
        let rot = vec![UnitQuaternion::identity(); n + 1];
        Beam {
            name: name.into(),
            elements,
            v: vec![0.0; 6 * (n + 1)],
            point_masses: Vec::new(),
            x_n: points.clone(),
            rot_n: rot.clone(),
            x: points,
            rot,
            split_forces: Balance::new(),
            split_mass: Balance::new(),
            scratch: Scratch::new(),
        }
    }

    /// Moves the whole beam rigidly: each node to `point(x)`, its rotation turned by `q` (the
    /// rotation of that move), for the current and the step-start states; velocities kept.
    pub fn place_rigidly(
        &mut self,
        point: impl Fn(&Vector3<f64>) -> Vector3<f64>,
        q: UnitQuaternion<f64>,
    ) {
        for (x, r) in self
            .x
            .iter_mut()
            .zip(self.rot.iter_mut())
            .chain(self.x_n.iter_mut().zip(self.rot_n.iter_mut()))
        {
            *x = point(x);
            *r = q * *r;
        }
    }

    /// Element k's K and R (12 × 12 each, [`BeamElement::tangent`]) at the current state.
    pub fn element_tangent(&self, k: usize) -> ([f64; 144], [f64; 144]) {
        self.elements[k].tangent(&self.element_state(k))
    }

    /// Adds k·K + r·R of element k (its tangent `t` from [`Beam::element_tangent`]), the beam's
    /// first dof at `o`.
    pub fn add_element_tangent(
        &self,
        o: usize,
        k: usize,
        f: Krm,
        t: &([f64; 144], [f64; 144]),
        sink: &mut dyn Sink,
    ) {
        let mut b = [0.0; 144];
        for i in 0..144 {
            b[i] = f.k * t.0[i] + f.r * t.1[i];
        }
        sink.add_block(o + 6 * k, o + 6 * k, 12, 12, &b, 12, 1.0);
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.x.len()
    }

    /// Element k's current state.
    pub fn element_state(&self, k: usize) -> ElementState {
        let e0 = self.elements[k].e0;
        ElementState {
            x: [self.x[k], self.x[k + 1]],
            t: [
                self.rot[k].to_rotation_matrix().into_inner() * e0,
                self.rot[k + 1].to_rotation_matrix().into_inner() * e0,
            ],
        }
    }

    /// Element k's current frame E (columns e₁ along the chord, e₂, e₃), without derivatives.
    pub fn element_frame(&self, k: usize) -> Matrix3<f64> {
        let s = self.element_state(k);
        let e1 = (s.x[1] - s.x[0]).normalize();
        let p = (s.t[0].column(1) + s.t[1].column(1)) * 0.5;
        let e3 = e1.cross(&p).normalize();
        let e2 = e3.cross(&e1);
        Matrix3::from_columns(&[e1, e2, e3])
    }

    /// Element k's node velocities (v₁, ω₁, v₂, ω₂).
    fn element_velocity(&self, k: usize) -> [f64; 12] {
        std::array::from_fn(|i| self.v[6 * k + i])
    }

    /// The force and moment (world, N and N·m) the elastic and damping forces of element k
    /// exert on its node `end` (0 or 1), and the element's local section forces s (N, torsion
    /// and bending moments at its nodes).
    pub fn element_end_load(&self, k: usize, end: usize) -> ([f64; 6], [f64; 7]) {
        let mut q = [0.0; 12];
        let s = self.elements[k].internal_forces(
            &self.element_state(k),
            &self.element_velocity(k),
            &mut q,
        );
        (std::array::from_fn(|i| q[6 * end + i]), s)
    }

    /// The end loads at the first node (base) or the last (top): the force and moment the
    /// beam's elastic and damping forces apply to what holds that end (the support, a welded
    /// body, the tower-top mass), in the end element's frame (x along the axis, y and z its
    /// local axes) — OpenFAST's tower-base and tower-top loads (N, N·m).
    pub fn end_section_loads(&self, top: bool) -> [f64; 6] {
        let (k, end) = if top {
            (self.elements.len() - 1, 1)
        } else {
            (0, 0)
        };
        let (f, _) = self.element_end_load(k, end);
        let e = self.element_frame(k);
        let fl = e.transpose() * Vector3::new(f[0], f[1], f[2]);
        let ml = e.transpose() * Vector3::new(f[3], f[4], f[5]);
        [fl.x, fl.y, fl.z, ml.x, ml.y, ml.z]
    }

    /// Strain energy of the elements (J), for tests.
    pub fn strain_energy(&self) -> f64 {
        (0..self.elements.len())
            .map(|k| self.elements[k].strain_energy(&self.element_state(k)))
            .sum()
    }
}

impl DofOwner for Beam {
    fn n_dof(&self) -> usize {
        6 * self.x.len()
    }

    fn begin_step(&mut self) {
        self.x_n.copy_from_slice(&self.x);
        self.rot_n.copy_from_slice(&self.rot);
    }

    /// x = xₙ + δx, R = exp(\[δφ\]×) Rₙ per node; v = v.
    fn set_trial(&mut self, dq: &[f64], v: &[f64]) {
        for i in 0..self.x.len() {
            let d = &dq[6 * i..6 * i + 6];
            self.x[i] = self.x_n[i] + Vector3::new(d[0], d[1], d[2]);
            self.rot[i] = if d[3] == 0.0 && d[4] == 0.0 && d[5] == 0.0 {
                self.rot_n[i]
            } else {
                rotate_world(&self.rot_n[i], &Vector3::new(d[3], d[4], d[5]))
            };
        }
        let n = self.v.len();
        self.v.copy_from_slice(&v[..n]);
    }

    fn velocity(&self, out: &mut [f64]) {
        out[..self.v.len()].copy_from_slice(&self.v);
    }

    /// The elements' consistent mass in their current frames, and the point masses.
    fn add_mass(&self, o: usize, m: f64, sink: &mut dyn Sink) {
        if m == 0.0 {
            return;
        }
        for (k, el) in self.elements.iter().enumerate() {
            let block = el.mass(&self.element_frame(k));
            sink.add_block(o + 6 * k, o + 6 * k, 12, 12, &block, 12, m);
        }
        super::point_mass::add_mass(&self.point_masses, o, m, sink);
    }

    /// Each element's M a on both cores ([`crate::mbd::worker`]), subtracted in element order:
    /// the same bits as one by one.
    fn subtract_mass_times(&self, a: &[f64], out: &mut [f64]) {
        self.scratch.with(self.elements.len(), [0.0; 12], |ma| {
            split_mut(ma, PARALLEL_PART, &self.split_mass, |first, part| {
                for (i, s) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let block = self.elements[k].mass(&self.element_frame(k));
                    let base = 6 * k;
                    for (i, s) in s.iter_mut().enumerate() {
                        *s = (0..12).map(|j| block[i * 12 + j] * a[base + j]).sum();
                    }
                }
            });
            for (k, s) in ma.iter().enumerate() {
                for (o, s) in out[6 * k..6 * k + 12].iter_mut().zip(s) {
                    *o -= s;
                }
            }
        });
        super::point_mass::subtract_mass_times(&self.point_masses, a, out);
    }

    /// Elastic and damping forces and the weight of the elements and point masses (the moving
    /// frame's velocity terms of the inertia left out, module docs of the element).
    /// Each element's forces are summed into its own 12 slots on both cores
    /// ([`crate::mbd::worker`]), then added into `out` in element order.
    fn own_forces(&self, gravity: f64, out: &mut [f64]) {
        self.scratch.with(self.elements.len(), [0.0; 12], |fe| {
            split_mut(fe, PARALLEL_PART, &self.split_forces, |first, part| {
                for (i, qe) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let el = &self.elements[k];
                    let st = self.element_state(k);
                    el.internal_forces(&st, &self.element_velocity(k), qe);
                    if gravity != 0.0 {
                        let e1 = (st.x[1] - st.x[0]).normalize();
                        el.weight(gravity, &e1, qe);
                        if el.section.mass_center != [0.0, 0.0] {
                            el.weight_offset_moment(gravity, &self.element_frame(k), qe);
                        }
                    }
                }
            });
            for (k, f) in fe.iter().enumerate() {
                for (x, v) in out[6 * k..6 * k + 12].iter_mut().zip(f) {
                    *x += v;
                }
            }
        });
        super::point_mass::add_weight(&self.point_masses, gravity, out);
    }

    /// k·K + r·R of the elastic and damping forces (the weight's moment terms, which turn with
    /// the element axis, are left out of the iteration matrix).
    fn add_own_tangent(&self, o: usize, f: Krm, sink: &mut dyn Sink) {
        if f.k == 0.0 && f.r == 0.0 {
            return;
        }
        for k in 0..self.elements.len() {
            self.add_element_tangent(o, k, f, &self.element_tangent(k), sink);
        }
    }

    fn pattern(&self, o: usize, out: &mut Pattern) {
        for k in 0..self.elements.len() {
            out.block(o + 6 * k..o + 6 * k + 12, o + 6 * k..o + 6 * k + 12);
        }
    }
}
