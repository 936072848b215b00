//! A cable (a mooring line): a mesh of ANCF cable elements ([`super::ancf_cable`]) that owns
//! its nodes. Node i has 6 dof, its position rᵢ and slope r′ᵢ (vector space R³ × R³, so the
//! increment is plain addition), numbered node after node from end A (the anchor) to end B (the
//! fairlead): element k couples the 12 consecutive dof 6k … 6k + 11, so the cable's matrix is
//! banded (half-bandwidth 11).
//!
//! Its own forces are the elements' internal forces and the weight in air, −m g ẑ per unit
//! length as consistent nodal loads ∫ m g Sᵢ dx = m g (L/2, L²/12, L/2, −L²/12), plus the weight
//! of point masses (clump weights) at nodes; buoyancy, seabed contact and Morison loads act on it
//! as loads ([`super::line_loads`]).

use super::ancf_cable::{
    internal_forces_with, interpolate, mass_scalar, shape, shape_x, CableSection, GaussShapes,
};
use super::PARALLEL_PART;
use crate::mbd::owner::{DofOwner, Krm, Pattern, Sink};
use crate::mbd::worker::{split_mut, Balance, Scratch};

/// An ANCF cable mesh (module docs).
#[derive(Clone, Debug)]
pub struct Cable {
    /// Name (output column prefix).
    pub name: String,
    /// Section properties (uniform along the cable).
    pub section: CableSection,
    /// Unstretched length of each element (m).
    pub lengths: Vec<f64>,
    /// Node states (rᵢ, r′ᵢ), 6 per node.
    pub q: Vec<f64>,
    /// Node velocities (ṙᵢ, ṙ′ᵢ).
    pub v: Vec<f64>,
    /// Point masses (node, kg) — clump weights.
    pub point_masses: Vec<(usize, f64)>,
    /// Unstretched arc length of each node from end A (m).
    pub arcs: Vec<f64>,
    q_n: Vec<f64>,
    /// Per element, its shape tables at the Gauss points, of `lengths` as built (a cable's
    /// elements keep their lengths).
    gauss: Vec<GaussShapes>,
    /// Where the element loops of the own forces, of M a and of the tangent are split between
    /// the cores.
    split_forces: Balance,
    split_mass: Balance,
    split_tangent: Balance,
    /// The elements' 12 forces or M a entries of a shared loop (kept: no allocation per iterate).
    scratch: Scratch<[f64; 12]>,
}

impl Cable {
    /// A cable of `n_elements` equal elements over the unstretched length `length`, its nodes
    /// placed by `place(s)` = (position, slope) at unstretched arc length s from end A, at rest.
    pub fn new(
        name: impl Into<String>,
        section: CableSection,
        n_elements: usize,
        length: f64,
        place: impl Fn(f64) -> ([f64; 3], [f64; 3]),
    ) -> Cable {
        let l = length / n_elements as f64;
        let arcs: Vec<f64> = (0..=n_elements).map(|i| l * i as f64).collect();
        Cable::with_lengths(name, section, vec![l; n_elements], arcs, place)
    }

    /// A cable with its nodes at the unstretched arc lengths `arcs` from end A (increasing from
    /// 0; at least two), placed by `place` as in [`Cable::new`] — elements of unequal lengths,
    /// e.g. a node where a clump weight sits.
    pub fn with_nodes(
        name: impl Into<String>,
        section: CableSection,
        arcs: &[f64],
        place: impl Fn(f64) -> ([f64; 3], [f64; 3]),
    ) -> Cable {
        let lengths = arcs.windows(2).map(|w| w[1] - w[0]).collect();
        Cable::with_lengths(name, section, lengths, arcs.to_vec(), place)
    }

    fn with_lengths(
        name: impl Into<String>,
        section: CableSection,
        lengths: Vec<f64>,
        arcs: Vec<f64>,
        place: impl Fn(f64) -> ([f64; 3], [f64; 3]),
    ) -> Cable {
        let mut q = Vec::with_capacity(6 * arcs.len());
        for &s in &arcs {
            let (r, t) = place(s);
            q.extend_from_slice(&r);
            q.extend_from_slice(&t);
        }
        let n = q.len();
        Cable {
            name: name.into(),
            section,
            gauss: lengths.iter().map(|&l| GaussShapes::new(l)).collect(),
            lengths,
            arcs,
            q_n: q.clone(),
            q,
            v: vec![0.0; n],
            point_masses: Vec::new(),
            split_forces: Balance::new(),
            split_mass: Balance::new(),
            split_tangent: Balance::new(),
            scratch: Scratch::new(),
        }
    }

    /// Re-places the nodes, at rest, by `place(s)` at their arc lengths.
    pub fn place(&mut self, place: impl Fn(f64) -> ([f64; 3], [f64; 3])) {
        for (i, &s) in self.arcs.iter().enumerate() {
            let (r, t) = place(s);
            self.q[6 * i..6 * i + 3].copy_from_slice(&r);
            self.q[6 * i + 3..6 * i + 6].copy_from_slice(&t);
        }
        self.v.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.q.len() / 6
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.lengths.len()
    }

    /// Total unstretched length (m).
    pub fn length(&self) -> f64 {
        self.lengths.iter().sum()
    }

    /// Position of node i (m).
    pub fn node_position(&self, i: usize) -> [f64; 3] {
        [self.q[6 * i], self.q[6 * i + 1], self.q[6 * i + 2]]
    }

    /// Element k's 12 dof (r_a, r′_a, r_b, r′_b) and their velocities.
    pub fn element(&self, k: usize) -> (&[f64], &[f64]) {
        (&self.q[6 * k..6 * k + 12], &self.v[6 * k..6 * k + 12])
    }

    /// Position, velocity and tangent r_x of element k at ξ ∈ [0, 1].
    pub fn point(&self, k: usize, xi: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let l = self.lengths[k];
        let (e, ed) = self.element(k);
        let e: &[f64; 12] = e.try_into().expect("12 element dof");
        let ed: &[f64; 12] = ed.try_into().expect("12 element dof");
        let s = shape(xi, l);
        (
            interpolate(&s, e),
            interpolate(&s, ed),
            interpolate(&shape_x(xi, l), e),
        )
    }

    /// Element k's shape tables at its Gauss points.
    #[inline]
    pub fn gauss(&self, k: usize) -> &GaussShapes {
        &self.gauss[k]
    }

    /// [`Cable::point`] at Gauss point `gi` of element k ([`super::ancf_cable::GAUSS5`]), from
    /// the element's tables: the same values.
    #[inline]
    pub fn gauss_point(&self, k: usize, gi: usize) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (e, ed) = self.element(k);
        let e: &[f64; 12] = e.try_into().expect("12 element dof");
        let ed: &[f64; 12] = ed.try_into().expect("12 element dof");
        let g = &self.gauss[k];
        (
            interpolate(&g.s[gi], e),
            interpolate(&g.s[gi], ed),
            interpolate(&g.sx[gi], e),
        )
    }

    /// Axial force T (N) of element k at ξ.
    pub fn tension(&self, k: usize, xi: f64) -> f64 {
        super::ancf_cable::axial_force(&self.section, self.lengths[k], self.element(k).0, xi)
    }

    /// Kinetic energy ½ vᵀ M v (J), for tests.
    pub fn kinetic_energy(&self) -> f64 {
        let mut mv = vec![0.0; self.v.len()];
        self.subtract_mass_times(&self.v, &mut mv);
        -0.5 * mv.iter().zip(&self.v).map(|(a, b)| a * b).sum::<f64>()
    }

    /// Strain energy of the elements (J), by the same quadrature, for tests.
    pub fn strain_energy(&self) -> f64 {
        let sec = &self.section;
        let mut u = 0.0;
        for k in 0..self.n_elements() {
            let l = self.lengths[k];
            let e = self.element(k).0;
            for &(xi, w) in &super::ancf_cable::GAUSS5 {
                let rx = interpolate(&shape_x(xi, l), e);
                let lambda = (rx[0] * rx[0] + rx[1] * rx[1] + rx[2] * rx[2]).sqrt();
                let eps = match sec.strain {
                    super::ancf_cable::StrainMeasure::Engineering => lambda - 1.0,
                    super::ancf_cable::StrainMeasure::Green => 0.5 * (lambda * lambda - 1.0),
                };
                if eps > 0.0 || sec.carries_compression() {
                    u += 0.5 * sec.ea * eps * eps * w * l;
                }
                let rxx = interpolate(&super::ancf_cable::shape_xx(xi, l), e);
                u += 0.5 * sec.ei * (rxx[0] * rxx[0] + rxx[1] * rxx[1] + rxx[2] * rxx[2]) * w * l;
            }
        }
        u
    }

    /// Potential energy of the weight in air, Σ ∫ m g z dx + point masses (J), for tests.
    pub fn gravity_energy(&self, g: f64) -> f64 {
        let m = self.section.mass_per_length;
        let mut u = 0.0;
        for k in 0..self.n_elements() {
            let l = self.lengths[k];
            for &(xi, w) in &super::ancf_cable::GAUSS5 {
                u += m * g * interpolate(&shape(xi, l), self.element(k).0)[2] * w * l;
            }
        }
        u + self
            .point_masses
            .iter()
            .map(|&(i, pm)| pm * g * self.q[6 * i + 2])
            .sum::<f64>()
    }
}

impl DofOwner for Cable {
    fn n_dof(&self) -> usize {
        self.q.len()
    }

    fn begin_step(&mut self) {
        self.q_n.copy_from_slice(&self.q);
    }

    /// q = q_n + dq (a vector space), v = v.
    fn set_trial(&mut self, dq: &[f64], v: &[f64]) {
        for ((q, qn), d) in self.q.iter_mut().zip(&self.q_n).zip(dq) {
            *q = qn + d;
        }
        self.v.copy_from_slice(v);
    }

    fn velocity(&self, out: &mut [f64]) {
        out[..self.v.len()].copy_from_slice(&self.v);
    }

    fn add_mass(&self, o: usize, m: f64, sink: &mut dyn Sink) {
        if m == 0.0 {
            return;
        }
        let mut block = [0.0; 144];
        for (k, &l) in self.lengths.iter().enumerate() {
            let ms = mass_scalar(self.section.mass_per_length, l);
            block.iter_mut().for_each(|x| *x = 0.0);
            for i in 0..4 {
                for j in 0..4 {
                    for d in 0..3 {
                        block[(3 * i + d) * 12 + 3 * j + d] = ms[i][j];
                    }
                }
            }
            sink.add_block(o + 6 * k, o + 6 * k, 12, 12, &block, 12, m);
        }
        super::point_mass::add_mass(&self.point_masses, o, m, sink);
    }

    /// Each element's M a on both cores ([`crate::mbd::worker`]), subtracted in element order:
    /// the same bits as one by one.
    fn subtract_mass_times(&self, a: &[f64], out: &mut [f64]) {
        self.scratch.with(self.lengths.len(), [0.0; 12], |ma| {
            split_mut(ma, PARALLEL_PART, &self.split_mass, |first, part| {
                for (i, s) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let ms = mass_scalar(self.section.mass_per_length, self.lengths[k]);
                    let base = 6 * k;
                    for i in 0..4 {
                        for d in 0..3 {
                            let mut v = 0.0;
                            for j in 0..4 {
                                v += ms[i][j] * a[base + 3 * j + d];
                            }
                            s[3 * i + d] = v;
                        }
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

    /// Each element's internal forces and weight are summed into the element's own 12 slots
    /// (elements shared with the second core, [`crate::mbd::worker`]), then added into `out` in
    /// element order: the same bits however the elements are shared.
    fn own_forces(&self, gravity: f64, out: &mut [f64]) {
        let m = self.section.mass_per_length;
        self.scratch.with(self.lengths.len(), [0.0; 12], |fe| {
            split_mut(fe, PARALLEL_PART, &self.split_forces, |first, part| {
                for (i, f) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let l = self.lengths[k];
                    let (e, ed) = self.element(k);
                    internal_forces_with(&self.section, l, &self.gauss[k], e, ed, f, None);
                    // weight in air: −m g ∫ Sᵢ dx on the z entries
                    let wgt = m * gravity;
                    f[2] -= wgt * l / 2.0;
                    f[5] -= wgt * l * l / 12.0;
                    f[8] -= wgt * l / 2.0;
                    f[11] += wgt * l * l / 12.0;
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

    /// The element tangents on both cores ([`crate::mbd::worker`]), each into its own block,
    /// written into the sink in element order: the same sums as one by one.
    fn add_own_tangent(&self, o: usize, f: Krm, sink: &mut dyn Sink) {
        if f.k == 0.0 && f.r == 0.0 {
            return;
        }
        let mut blocks = vec![[0.0; 144]; self.lengths.len()];
        split_mut(
            &mut blocks,
            PARALLEL_PART,
            &self.split_tangent,
            |first, part| {
                let mut scratch = [0.0; 12];
                for (i, t) in part.iter_mut().enumerate() {
                    let k = first + i;
                    let (e, ed) = self.element(k);
                    internal_forces_with(
                        &self.section,
                        self.lengths[k],
                        &self.gauss[k],
                        e,
                        ed,
                        &mut scratch,
                        Some((t, f.k, f.r)),
                    );
                }
            },
        );
        for (k, t) in blocks.iter().enumerate() {
            sink.add_block(o + 6 * k, o + 6 * k, 12, 12, t, 12, 1.0);
        }
    }

    fn pattern(&self, o: usize, out: &mut Pattern) {
        for k in 0..self.n_elements() {
            out.block(o + 6 * k..o + 6 * k + 12, o + 6 * k..o + 6 * k + 12);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fea::ancf_cable::StrainMeasure;

    /// A sagging, moving 23-element cable (parts of [`PARALLEL_PART`] elements on both cores,
    /// the last one short): its own forces and M a equal, bit for bit, each element's forces
    /// computed alone and summed into the nodes in element order; and a bug in the parts'
    /// element indices would put an element's forces on another element's nodes.
    #[test]
    fn test_cable_shared_element_loops_equal_element_sums() {
        let section = CableSection {
            mass_per_length: 100.0,
            diameter: 0.1,
            ea: 1e7,
            ei: 2e3,
            damping: 3e4,
            strain: StrainMeasure::Engineering,
        };
        let n = 23;
        let mut c = Cable::new("c", section, n, 230.0, |s| {
            let x = s * 0.97;
            (
                [x, 0.1 * s, -0.002 * x * (230.0 - x)],
                [0.97, 0.1, -0.002 * (230.0 - 2.0 * x)],
            )
        });
        for (i, v) in c.v.iter_mut().enumerate() {
            *v = ((i * 7919) % 101) as f64 * 1e-3 - 0.05;
        }
        let dof = c.n_dof();
        let mut got = vec![0.0; dof];
        c.own_forces(9.81, &mut got);
        let mut want = vec![0.0; dof];
        for k in 0..n {
            let mut f = [0.0; 12];
            let l = c.lengths[k];
            let (e, ed) = c.element(k);
            internal_forces_with(&c.section, l, c.gauss(k), e, ed, &mut f, None);
            let wgt = 100.0 * 9.81;
            f[2] -= wgt * l / 2.0;
            f[5] -= wgt * l * l / 12.0;
            f[8] -= wgt * l / 2.0;
            f[11] += wgt * l * l / 12.0;
            for (x, v) in want[6 * k..6 * k + 12].iter_mut().zip(&f) {
                *x += v;
            }
        }
        assert_eq!(got, want);
        // M a: the consistent mass of each element, one by one
        let a: Vec<f64> = (0..dof).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut got = vec![0.0; dof];
        c.subtract_mass_times(&a, &mut got);
        let mut want = vec![0.0; dof];
        for k in 0..n {
            let ms = mass_scalar(100.0, c.lengths[k]);
            for i in 0..4 {
                for d in 0..3 {
                    let mut v = 0.0;
                    for j in 0..4 {
                        v += ms[i][j] * a[6 * k + 3 * j + d];
                    }
                    want[6 * k + 3 * i + d] -= v;
                }
            }
        }
        assert_eq!(got, want);
    }
}
