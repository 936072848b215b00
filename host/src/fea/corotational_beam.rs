//! The corotational 3-D Euler–Bernoulli beam element (Crisfield 1990; Battini & Pacoste 2002):
//! two nodes, each with a position xᵢ and a rotation Rᵢ (6 dof: δx and a world spin δφ, R ←
//! exp(\[δφ\]×) R), for towers and blades. The large motion is carried by an element frame that
//! follows the nodes; in it the element is the small-strain linear beam.
//!
//! ```text
//! element frame:   e₁ = (x₂ − x₁)/ℓ,  p = ½ (Tᵢ ê₂ summed over the nodes),
//!                  e₃ = e₁ × p/|e₁ × p|,  e₂ = e₃ × e₁
//!                  (Tᵢ = Rᵢ E₀ the node's material frame, E₀ the element frame at reference)
//! deformations:    u = ℓ − ℓ₀,  θ̄ᵢ = log(Eᵀ Tᵢ)
//!                  (torsion θ̄ₓ, bending θ̄_y, θ̄_z in the element frame)
//! local forces:    N = EA u/ℓ₀,  T = GJ (θ̄₂ₓ − θ̄₁ₓ)/ℓ₀,
//!                  (M₁, M₂)_z = EI_z/ℓ₀ [[4, 2], [2, 4]] (θ̄₁_z, θ̄₂_z), the same in y with EI_y
//!                  (a centred section; offsets below)
//! generalized:     Q = −Bᵀ s,  s = K_l d,  d = (u, θ̄₁, θ̄₂),  B = ∂d/∂q (exact, by dual numbers)
//! damping:         Q_d = −β Bᵀ K_l B q̇   (stiffness-proportional, β in s)
//! tangent:         K = Bᵀ K_l B + Σⱼ sⱼ ∂²dⱼ/∂q²
//!                  (the geometric part by forward differences of B),
//!                  R = β Bᵀ K_l B
//! ```
//!
//! **Offsets** (a blade's sections): the elastic (tension) centre at (y_e, z_e) and the mass
//! centre at (y_m, z_m) from the reference axis, in the local frame. With the curvatures of the
//! local Hermite deflection, κ_z = v″ and κ_y = −w″ (so that ∫ κ dx = θ̄₂ − θ̄₁), the strain of the
//! elastic centre is ε₀ − y_e κ_z + z_e κ_y (ε₀ = u/ℓ₀ of the reference axis) and
//!
//! ```text
//! U = ½ ∫ [EA (ε₀ − y_e κ_z + z_e κ_y)² + EI_y κ_y² + EI_z κ_z² + GJ κ_x²] dx
//! ```
//!
//! (EI about the elastic centre, principal axes along the local ones; the shear centre is taken
//! on the reference axis): K_l gains the couplings EA z_e, −EA y_e between u and the bending
//! rotations, and the bending terms about the reference axis EI_y + EA z_e², EI_z + EA y_e², −EA
//! y_e z_e. Principal axes turned from the local ones (a blade's structural twist) add the
//! product EI_yz = ∫E y z dA to that last term: U gains −EI_yz κ_y κ_z (with EI_y = ∫E z² dA,
//! EI_z = ∫E y² dA about the elastic centre). The mass centre makes the kinetic energy
//! ½ ∫ [m |ẋ + ω × r_m|² + ρI_p ω_x²] dx (ρI_p
//! about the mass centre): the consistent mass is then integrated from it with the element's
//! interpolation (linear u and θ_x, Hermite v, w with θ_z = v′, θ_y = −w′; 5 Gauss points, exact
//! for these polynomials), and the weight acting at the mass centre adds the distributed moment
//! r_m × (−m g ẑ), lumped half to each node.
//!
//! A rigid motion leaves d = 0 (no strain). The mass is the consistent one of the linear
//! element (Hermite bending, linear axial and torsion) turned into the current element frame,
//! M = G M_l Gᵀ, G = diag(E, E, E, E); the velocity terms of a moving frame are left out
//! (Crisfield's approximation: exact for the linear vibration about any pose).

use super::dual::{cross, dot, normalized, Dual, V3};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Section properties of a beam element (uniform over the element).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamSection {
    /// Mass per unit length ρA (kg/m).
    pub mass_per_length: f64,
    /// Rotary inertia about the axis per unit length ρI_p (kg·m), > 0 (torsional inertia).
    pub torsional_inertia: f64,
    /// Axial stiffness EA (N).
    pub ea: f64,
    /// Bending stiffness about the element's local y axis EI_y (N·m²), resisting deflection
    /// along z.
    pub eiy: f64,
    /// Bending stiffness about the element's local z axis EI_z (N·m²), resisting deflection
    /// along y.
    pub eiz: f64,
    /// Torsional stiffness GJ (N·m²).
    pub gj: f64,
    /// Stiffness-proportional damping β (s): Q_d = −β K q̇ of the elastic forces. Default 0.
    pub damping: f64,
    /// Offset (y, z) of the elastic (tension) centre from the reference axis in the local
    /// frame (m); EI_y, EI_z are about it (module docs). Default 0.
    pub elastic_center: [f64; 2],
    /// Offset (y, z) of the mass centre from the reference axis in the local frame (m);
    /// `torsional_inertia` is about it (module docs). Default 0.
    pub mass_center: [f64; 2],
    /// Product of the bending stiffness ∫E y z dA about the elastic centre in the local axes
    /// (N·m²): nonzero when the section's principal axes are turned from the local ones (a
    /// blade's structural twist; module docs). Default 0.
    pub eiyz: f64,
}

/// One element at reference: length ℓ₀, frame E₀ (columns e₁ along the axis, e₂, e₃) and
/// section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamElement {
    /// Reference length ℓ₀ (m), > 0.
    pub l0: f64,
    /// Reference frame E₀ (columns e₁ along the axis from node 1 to node 2, e₂, e₃; world
    /// axes).
    pub e0: Matrix3<f64>,
    /// Section properties.
    pub section: BeamSection,
}

/// The 12 element dof: node 1 (δx, δφ), node 2 (δx, δφ).
pub type D = Dual<12>;

/// The node states of one element: positions and material frames Tᵢ = Rᵢ E₀.
#[derive(Clone, Copy, Debug)]
pub struct ElementState {
    /// Positions of node 1 and node 2 (m, world frame).
    pub x: [Vector3<f64>; 2],
    /// Material frames Tᵢ = Rᵢ E₀ of node 1 and node 2 (columns in world axes).
    pub t: [Matrix3<f64>; 2],
}

fn dvec(v: &Vector3<f64>, first: usize) -> V3<12> {
    [
        D::variable(v.x, first),
        D::variable(v.y, first + 1),
        D::variable(v.z, first + 2),
    ]
}

/// T + \[δφ\]× T with δφ the dual directions `first`..`first`+3 (the first-order rotation).
fn dframe(t: &Matrix3<f64>, first: usize) -> [[D; 3]; 3] {
    let mut out = [[D::constant(0.0); 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            let mut x = D::constant(t[(r, c)]);
            // ([δφ]× T)_rc = Σ_k ε_{r k l}... = (δφ × T_col c)_r
            let col = [t[(0, c)], t[(1, c)], t[(2, c)]];
            // (δφ × col)_r: r=0: δφ1 col2 − δφ2 col1; r=1: δφ2 col0 − δφ0 col2;
            // r=2: δφ0 col1 − δφ1 col0
            let (a, b, ca, cb) = match r {
                0 => (1, 2, col[2], col[1]),
                1 => (2, 0, col[0], col[2]),
                _ => (0, 1, col[1], col[0]),
            };
            x.d[first + a] += ca;
            x.d[first + b] -= cb;
            out[r][c] = x;
        }
    }
    out
}

/// log of a rotation matrix as its axis-angle vector θ: w = ½ (R − Rᵀ)^∨, c = ½ (tr R − 1),
/// θ = atan2(|w|, c) w/|w| (the series 1 + |w|²/6 + 3|w|⁴/40 of θ/|w| below |w|² = 1e-8).
fn log_rotation(r: &[[D; 3]; 3]) -> V3<12> {
    let w = [
        (r[2][1] - r[1][2]) * 0.5,
        (r[0][2] - r[2][0]) * 0.5,
        (r[1][0] - r[0][1]) * 0.5,
    ];
    let c = (r[0][0] + r[1][1] + r[2][2] + (-1.0)) * 0.5;
    let s2 = dot(&w, &w);
    let f = if s2.v < 1e-8 && c.v > 0.0 {
        // θ/sin θ with sin θ = |w|: 1 + s²/6 + 3 s⁴/40
        s2 * (1.0 / 6.0) + s2 * s2 * (3.0 / 40.0) + 1.0
    } else {
        let s = s2.sqrt();
        s.atan2(c) / s
    };
    [w[0] * f, w[1] * f, w[2] * f]
}

impl BeamElement {
    /// The element at reference between `x1` and `x2` with `up` a vector not along the axis
    /// fixing the local y axis (e₂ = the part of `up` normal to e₁).
    pub fn new(
        x1: Vector3<f64>,
        x2: Vector3<f64>,
        up: Vector3<f64>,
        section: BeamSection,
    ) -> BeamElement {
        let d = x2 - x1;
        let l0 = d.norm();
        let e1 = d / l0;
        let e3 = e1.cross(&up).normalize();
        let e2 = e3.cross(&e1);
        BeamElement {
            l0,
            e0: Matrix3::from_columns(&[e1, e2, e3]),
            section,
        }
    }

    /// The deformations d = (u, θ̄₁, θ̄₂) with their gradient B = ∂d/∂q (7 duals over the 12
    /// dof), and the element frame E.
    pub fn deformations(&self, s: &ElementState) -> ([D; 7], [[D; 3]; 3]) {
        let x1 = dvec(&s.x[0], 0);
        let x2 = dvec(&s.x[1], 6);
        let t1 = dframe(&s.t[0], 3);
        let t2 = dframe(&s.t[1], 9);
        let dx = [x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]];
        let l = dot(&dx, &dx).sqrt();
        let e1 = [dx[0] / l, dx[1] / l, dx[2] / l];
        let p = [
            (t1[0][1] + t2[0][1]) * 0.5,
            (t1[1][1] + t2[1][1]) * 0.5,
            (t1[2][1] + t2[2][1]) * 0.5,
        ];
        let e3 = normalized(&cross(&e1, &p));
        let e2 = cross(&e3, &e1);
        let e = [e1, e2, e3]; // e[k] = column k of E
        let mut d = [D::constant(0.0); 7];
        d[0] = l + (-self.l0);
        for (i, t) in [t1, t2].iter().enumerate() {
            // R̄ = Eᵀ T: R̄_rc = e_r · T_col c
            let mut rb = [[D::constant(0.0); 3]; 3];
            for r in 0..3 {
                for c in 0..3 {
                    rb[r][c] = e[r][0] * t[0][c] + e[r][1] * t[1][c] + e[r][2] * t[2][c];
                }
            }
            let th = log_rotation(&rb);
            d[1 + 3 * i..4 + 3 * i].copy_from_slice(&th);
        }
        (d, e)
    }

    /// s = K_l d (the local section forces of the module docs: N, the node torsion and bending
    /// moments).
    pub fn local_forces(&self, d: &[f64; 7]) -> [f64; 7] {
        let sec = &self.section;
        let l = self.l0;
        let (ea, gj, eiy, eiz) = (sec.ea / l, sec.gj / l, sec.eiy / l, sec.eiz / l);
        let [ye, ze] = sec.elastic_center;
        if ye == 0.0 && ze == 0.0 && sec.eiyz == 0.0 {
            return [
                ea * d[0],
                gj * (d[1] - d[4]),
                eiy * (4.0 * d[2] + 2.0 * d[5]),
                eiz * (4.0 * d[3] + 2.0 * d[6]),
                gj * (d[4] - d[1]),
                eiy * (2.0 * d[2] + 4.0 * d[5]),
                eiz * (2.0 * d[3] + 4.0 * d[6]),
            ];
        }
        // an offset elastic centre: the stretch of the reference axis couples with the
        // bending rotations, and the bending stiffnesses about the reference axis gain EA y², EA
        // z² and the product EA y z (module docs)
        let (eiy_r, eiz_r, eyz) = (
            eiy + ea * ze * ze,
            eiz + ea * ye * ye,
            ea * ye * ze + sec.eiyz / l,
        );
        let stretch = d[0] + ze * (d[5] - d[2]) - ye * (d[6] - d[3]); // (EA/ℓ)⁻¹ N
        let (by1, by2) = (4.0 * d[2] + 2.0 * d[5], 2.0 * d[2] + 4.0 * d[5]);
        let (bz1, bz2) = (4.0 * d[3] + 2.0 * d[6], 2.0 * d[3] + 4.0 * d[6]);
        [
            ea * stretch,
            gj * (d[1] - d[4]),
            -ea * ze * d[0] + eiy_r * by1 - eyz * bz1,
            ea * ye * d[0] + eiz_r * bz1 - eyz * by1,
            gj * (d[4] - d[1]),
            ea * ze * d[0] + eiy_r * by2 - eyz * bz2,
            -ea * ye * d[0] + eiz_r * bz2 - eyz * by2,
        ]
    }

    /// Strain energy ½ dᵀ K_l d (J).
    pub fn strain_energy(&self, s: &ElementState) -> f64 {
        let (d, _) = self.deformations(s);
        let dv: [f64; 7] = std::array::from_fn(|k| d[k].v);
        let f = self.local_forces(&dv);
        0.5 * dv.iter().zip(&f).map(|(a, b)| a * b).sum::<f64>()
    }

    /// The elastic and damping generalized forces Q = −Bᵀ (K_l d + β K_l B q̇) into `q` (12),
    /// for node velocities `v` (12: v₁, ω₁, v₂, ω₂); returns the local forces s = K_l d.
    pub fn internal_forces(&self, s: &ElementState, v: &[f64; 12], q: &mut [f64; 12]) -> [f64; 7] {
        let (d, _) = self.deformations(s);
        let dv: [f64; 7] = std::array::from_fn(|k| d[k].v);
        let mut f = self.local_forces(&dv);
        let sf = f;
        if self.section.damping > 0.0 {
            let rate: [f64; 7] = std::array::from_fn(|j| (0..12).map(|k| d[j].d[k] * v[k]).sum());
            let fr = self.local_forces(&rate);
            for j in 0..7 {
                f[j] += self.section.damping * fr[j];
            }
        }
        for k in 0..12 {
            q[k] -= (0..7).map(|j| d[j].d[k] * f[j]).sum::<f64>();
        }
        sf
    }

    /// K = −∂Q/∂q of the elastic forces and R = −∂Q/∂q̇ of the damping (12 × 12 each,
    /// row-major) at state `s` (module docs: the material part exact, the geometric part by
    /// forward differences of B with steps of 1e-6 ℓ₀ and 1e-6 rad: half the cost of central
    /// ones, an O(h) error far below what Newton's contraction notices).
    pub fn tangent(&self, s: &ElementState) -> ([f64; 144], [f64; 144]) {
        let (d, _) = self.deformations(s);
        let dv: [f64; 7] = std::array::from_fn(|k| d[k].v);
        let sf = self.local_forces(&dv);
        let mut k = [0.0; 144];
        let mut r = [0.0; 144];
        // material: Bᵀ K_l B
        for c in 0..12 {
            let col: [f64; 7] = std::array::from_fn(|j| d[j].d[c]);
            let kc = self.local_forces(&col);
            for row in 0..12 {
                let v: f64 = (0..7).map(|j| d[j].d[row] * kc[j]).sum();
                k[row * 12 + c] = v;
                r[row * 12 + c] = self.section.damping * v;
            }
        }
        // geometric: Σⱼ sⱼ ∂Bⱼ/∂q_c by forward differences of B from this state's
        for c in 0..12 {
            let h = if c % 6 < 3 { 1e-6 * self.l0 } else { 1e-6 };
            let mut st = *s;
            let node = c / 6;
            let a = c % 6;
            if a < 3 {
                st.x[node][a] += h;
            } else {
                let mut axis = Vector3::zeros();
                axis[a - 3] = h;
                st.t[node] = Rotation3::new(axis).into_inner() * st.t[node];
            }
            let (dd, _) = self.deformations(&st);
            for row in 0..12 {
                k[row * 12 + c] += (0..7)
                    .map(|j| sf[j] * (dd[j].d[row] - d[j].d[row]) / h)
                    .sum::<f64>();
            }
        }
        (k, r)
    }

    /// The consistent mass (12 × 12, row-major) in the element frame `e` (columns e₁, e₂, e₃):
    /// axial and torsion linear (ρAℓ/6, ρI_pℓ/6 · [[2, 1], [1, 2]]), bending Hermite
    /// (ρAℓ/420 · [[156, 22ℓ, 54, −13ℓ], …] in v–θ_z, the coupling signs flipped in w–θ_y).
    pub fn mass(&self, e: &Matrix3<f64>) -> [f64; 144] {
        let ml = if self.section.mass_center == [0.0, 0.0] {
            self.local_mass()
        } else {
            self.local_mass_with_offset()
        };
        // M = G M_l Gᵀ, G = diag(E, E, E, E)
        let mut tmp = [0.0; 144];
        for i in 0..12 {
            for j in 0..12 {
                // (G M_l)_ij = Σ_k E_{i%3, k} M_l[(i/3)*3 + k, j]
                let (bi, ri) = (i / 3, i % 3);
                tmp[i * 12 + j] = (0..3).map(|k| e[(ri, k)] * ml[(bi * 3 + k) * 12 + j]).sum();
            }
        }
        let mut m = [0.0; 144];
        for i in 0..12 {
            for j in 0..12 {
                let (bj, rj) = (j / 3, j % 3);
                m[i * 12 + j] = (0..3).map(|k| tmp[i * 12 + bj * 3 + k] * e[(rj, k)]).sum();
            }
        }
        m
    }

    /// The local consistent mass of a centred section (local dof per node u v w θx θy θz), in
    /// closed form (see [`BeamElement::mass`]).
    fn local_mass(&self) -> [f64; 144] {
        let sec = &self.section;
        let l = self.l0;
        let a = sec.mass_per_length * l;
        let rx = sec.torsional_inertia * l;
        let mut ml = [0.0; 144];
        let mut set = |i: usize, j: usize, v: f64| {
            ml[i * 12 + j] += v;
            if i != j {
                ml[j * 12 + i] += v;
            }
        };
        // local dof per node: u v w θx θy θz
        set(0, 0, a / 3.0);
        set(6, 6, a / 3.0);
        set(0, 6, a / 6.0);
        set(3, 3, rx / 3.0);
        set(9, 9, rx / 3.0);
        set(3, 9, rx / 6.0);
        let c = a / 420.0;
        // v–θz: (1, 5, 7, 11)
        let hz = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ];
        let iz = [1, 5, 7, 11];
        // w–θy: (2, 4, 8, 10), the coupling terms with the opposite sign
        let iy = [2, 4, 8, 10];
        for p in 0..4 {
            for q in p..4 {
                set(iz[p], iz[q], c * hz[p][q]);
                let sign = if (p % 2) != (q % 2) { -1.0 } else { 1.0 };
                set(iy[p], iy[q], sign * c * hz[p][q]);
            }
        }
        ml
    }

    /// The local consistent mass with the mass centre at r_m = (0, y_m, z_m) (module docs):
    /// M_l = ∫ Nᵀ M_s N dx over the section velocities V = (u̇, v̇, ẇ, θ̇x, θ̇y, θ̇z) = N q̇, with
    /// M_s = [[m I, m S], [m Sᵀ, m SᵀS + diag(ρI_p, 0, 0)]] and S ω = ω × r_m, by 5-point Gauss.
    fn local_mass_with_offset(&self) -> [f64; 144] {
        let sec = &self.section;
        let l = self.l0;
        let (m, ip) = (sec.mass_per_length, sec.torsional_inertia);
        let [ym, zm] = sec.mass_center;
        let sm = [[0.0, zm, -ym], [-zm, 0.0, 0.0], [ym, 0.0, 0.0]];
        let mut ms = [[0.0; 6]; 6];
        for a in 0..3 {
            ms[a][a] = m;
            for b in 0..3 {
                ms[a][3 + b] = m * sm[a][b];
                ms[3 + b][a] = m * sm[a][b];
                ms[3 + a][3 + b] = m * (0..3).map(|k| sm[k][a] * sm[k][b]).sum::<f64>();
            }
        }
        ms[3][3] += ip;
        let mut ml = [0.0; 144];
        for &(xi, w) in &super::ancf_cable::GAUSS5 {
            let (x2, x3) = (xi * xi, xi * xi * xi);
            let h = [
                1.0 - 3.0 * x2 + 2.0 * x3,
                l * (xi - 2.0 * x2 + x3),
                3.0 * x2 - 2.0 * x3,
                l * (x3 - x2),
            ];
            let hx = [
                (-6.0 * xi + 6.0 * x2) / l,
                1.0 - 4.0 * xi + 3.0 * x2,
                (6.0 * xi - 6.0 * x2) / l,
                3.0 * x2 - 2.0 * xi,
            ];
            // N (6 × 12): rows u v w θx θy θz; columns node 1 (u v w θx θy θz), node 2
            let mut n = [[0.0; 12]; 6];
            for (node, lin) in [(0usize, 1.0 - xi), (1, xi)] {
                n[0][6 * node] = lin;
                n[3][6 * node + 3] = lin;
            }
            // v = H₁ v₁ + H₂ θz₁ + H₃ v₂ + H₄ θz₂, θz = v′;
            // w = H₁ w₁ − H₂ θy₁ + H₃ w₂ − H₄ θy₂, θy = −w′
            for (k, (vi, ti)) in [(1usize, 5usize), (7, 11)].into_iter().enumerate() {
                n[1][vi] = h[2 * k];
                n[1][ti] = h[2 * k + 1];
                n[5][vi] = hx[2 * k];
                n[5][ti] = hx[2 * k + 1];
            }
            for (k, (wi, ti)) in [(2usize, 4usize), (8, 10)].into_iter().enumerate() {
                n[2][wi] = h[2 * k];
                n[2][ti] = -h[2 * k + 1];
                n[4][wi] = -hx[2 * k];
                n[4][ti] = hx[2 * k + 1];
            }
            let wl = w * l;
            for i in 0..12 {
                for j in 0..12 {
                    let mut v = 0.0;
                    for a in 0..6 {
                        if n[a][i] == 0.0 {
                            continue;
                        }
                        for b in 0..6 {
                            v += n[a][i] * ms[a][b] * n[b][j];
                        }
                    }
                    ml[i * 12 + j] += wl * v;
                }
            }
        }
        ml
    }

    /// The moment of the weight acting at an offset mass centre, r_m × (−m g ẑ) per length with
    /// r_m = y_m e₂ + z_m e₃ in the current element frame `e`, lumped ℓ₀/2 to each node's
    /// rotation (module docs); nothing for a centred section.
    pub fn weight_offset_moment(&self, gravity: f64, e: &Matrix3<f64>, out: &mut [f64; 12]) {
        let [ym, zm] = self.section.mass_center;
        if ym == 0.0 && zm == 0.0 {
            return;
        }
        let r = e.column(1) * ym + e.column(2) * zm;
        let m = r.cross(&Vector3::new(
            0.0,
            0.0,
            -self.section.mass_per_length * gravity,
        )) * (0.5 * self.l0);
        for a in 0..3 {
            out[3 + a] += m[a];
            out[9 + a] += m[a];
        }
    }

    /// The weight −ρA g ẑ as consistent nodal loads: q ℓ₀/2 at each node and the moments
    /// ±(ℓ₀²/12) e₁ × q (Hermite), into `out` (12); e₁ the current axis.
    pub fn weight(&self, gravity: f64, e1: &Vector3<f64>, out: &mut [f64; 12]) {
        let q = Vector3::new(0.0, 0.0, -self.section.mass_per_length * gravity);
        let m = e1.cross(&q) * (self.l0 * self.l0 / 12.0);
        for a in 0..3 {
            out[a] += 0.5 * self.l0 * q[a];
            out[6 + a] += 0.5 * self.l0 * q[a];
            out[3 + a] += m[a];
            out[9 + a] -= m[a];
        }
    }
}

/// The current element frame E (columns e₁, e₂, e₃) as f64.
pub fn frame_value(e: &[[D; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| e[c][r].v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section() -> BeamSection {
        BeamSection {
            mass_per_length: 10.0,
            torsional_inertia: 0.2,
            ea: 1e7,
            eiy: 2e5,
            eiz: 3e5,
            gj: 1e5,
            damping: 0.0,
            elastic_center: [0.0; 2],
            mass_center: [0.0; 2],
            eiyz: 0.0,
        }
    }

    fn state(
        el: &BeamElement,
        x1: Vector3<f64>,
        x2: Vector3<f64>,
        r1: Matrix3<f64>,
        r2: Matrix3<f64>,
    ) -> ElementState {
        ElementState {
            x: [x1, x2],
            t: [r1 * el.e0, r2 * el.e0],
        }
    }

    /// A deformed state: displaced nodes and finite nodal rotations.
    fn deformed(el: &BeamElement) -> ElementState {
        state(
            el,
            Vector3::new(0.01, -0.02, 0.03),
            Vector3::new(2.05, 0.3, -0.2),
            Rotation3::new(Vector3::new(0.1, -0.2, 0.15)).into_inner(),
            Rotation3::new(Vector3::new(-0.05, 0.25, 0.3)).into_inner(),
        )
    }

    fn perturbed(s: &ElementState, c: usize, h: f64) -> ElementState {
        let mut st = *s;
        let node = c / 6;
        if c % 6 < 3 {
            st.x[node][c % 6] += h;
        } else {
            let mut axis = Vector3::zeros();
            axis[c % 6 - 3] = h;
            st.t[node] = Rotation3::new(axis).into_inner() * st.t[node];
        }
        st
    }

    /// A section with both offsets, for the checks below.
    fn offset_section() -> BeamSection {
        BeamSection {
            elastic_center: [0.05, -0.08],
            mass_center: [0.03, 0.02],
            ..section()
        }
    }

    /// Q = −∂U/∂q: the forces against central differences of the strain energy (centred and
    /// offset sections).
    #[test]
    fn test_beam_forces_are_the_energy_gradient() {
        for sec in [section(), offset_section()] {
            let el = BeamElement::new(
                Vector3::zeros(),
                Vector3::new(2.0, 0.0, 0.0),
                Vector3::z(),
                sec,
            );
            let s = deformed(&el);
            let mut q = [0.0; 12];
            el.internal_forces(&s, &[0.0; 12], &mut q);
            for c in 0..12 {
                let h = 1e-6;
                let g = (el.strain_energy(&perturbed(&s, c, h))
                    - el.strain_energy(&perturbed(&s, c, -h)))
                    / (2.0 * h);
                let scale = q.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                assert!(
                    (q[c] + g).abs() < 1e-6 * scale,
                    "dof {c}: {} vs {}",
                    q[c],
                    -g
                );
            }
        }
    }

    /// K = −∂Q/∂q against central differences of the forces, at a deformed state (centred and
    /// offset sections).
    #[test]
    fn test_beam_tangent_against_finite_differences() {
        for sec in [section(), offset_section()] {
            let el = BeamElement::new(
                Vector3::zeros(),
                Vector3::new(2.0, 0.0, 0.0),
                Vector3::z(),
                sec,
            );
            let s = deformed(&el);
            let (k, _) = el.tangent(&s);
            let scale = k.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for c in 0..12 {
                let h = 1e-5;
                let (mut qp, mut qm) = ([0.0; 12], [0.0; 12]);
                el.internal_forces(&perturbed(&s, c, h), &[0.0; 12], &mut qp);
                el.internal_forces(&perturbed(&s, c, -h), &[0.0; 12], &mut qm);
                for r in 0..12 {
                    let fd = -(qp[r] - qm[r]) / (2.0 * h);
                    assert!(
                        (k[r * 12 + c] - fd).abs() < 1e-6 * scale,
                        "K[{r},{c}] {} vs {fd}",
                        k[r * 12 + c]
                    );
                }
            }
        }
    }

    /// A rigid motion (a finite rotation of 1.2 rad about a skew axis and a translation) leaves
    /// the element unstrained: d = 0 and Q = 0 to round-off.
    #[test]
    fn test_beam_rigid_motion_gives_no_strain() {
        let el = BeamElement::new(
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(1.5, 3.0, 5.0),
            Vector3::x(),
            section(),
        );
        let rot = Rotation3::new(Vector3::new(0.3, -0.7, 0.9).normalize() * 1.2).into_inner();
        let t = Vector3::new(-4.0, 0.5, 2.0);
        let x1 = rot * Vector3::new(1.0, 2.0, 3.0) + t;
        let x2 = rot * Vector3::new(1.5, 3.0, 5.0) + t;
        let s = state(&el, x1, x2, rot, rot);
        let (d, _) = el.deformations(&s);
        for (k, x) in d.iter().enumerate() {
            assert!(x.v.abs() < 1e-14, "d[{k}] = {}", x.v);
        }
        let mut q = [0.0; 12];
        el.internal_forces(&s, &[0.0; 12], &mut q);
        assert!(q.iter().all(|x| x.abs() < 1e-6), "{q:?}");
    }

    /// The consistent mass reproduces the element's mass ρAℓ for a rigid translation in any
    /// direction and is symmetric.
    #[test]
    fn test_beam_mass_translation_and_symmetry() {
        let el = BeamElement::new(
            Vector3::zeros(),
            Vector3::new(1.0, 1.0, 0.5),
            Vector3::z(),
            section(),
        );
        let m = el.mass(&el.e0);
        for a in 0..3 {
            let mut v = [0.0; 12];
            v[a] = 1.0;
            v[6 + a] = 1.0;
            let ke: f64 = (0..12)
                .map(|i| (0..12).map(|j| v[i] * m[i * 12 + j] * v[j]).sum::<f64>())
                .sum();
            assert!((ke - 10.0 * el.l0).abs() < 1e-10, "{ke}");
        }
        for i in 0..12 {
            for j in 0..12 {
                assert!((m[i * 12 + j] - m[j * 12 + i]).abs() < 1e-12);
            }
        }
    }

    /// With the mass centre offset, a rigid motion (translation V and rotation Ω about the
    /// element's mid-point, in world axes, the nodes' velocities V + Ω × (xᵢ − c) and spins Ω)
    /// has the kinetic energy of the model, ½ ∫ m |V + Ω × (x − c) + Ω × r_m|² dx + ½ ρI_p ℓ
    /// (Ω·e₁)² (every interpolation exact on a rigid motion), within 1e-6 (the midpoint rule of
    /// the check); the centred section's closed form is the quadrature's with r_m = 0.
    #[test]
    fn test_beam_mass_with_offset_rigid_motion_energy() {
        let (x1, x2) = (Vector3::new(0.3, -0.2, 0.1), Vector3::new(1.5, 0.8, 0.4));
        let centred = BeamElement::new(x1, x2, Vector3::z(), section());
        let offset = BeamElement::new(
            x1,
            x2,
            Vector3::z(),
            BeamSection {
                mass_center: [0.12, -0.07],
                ..section()
            },
        );
        let quadrature_centred =
            BeamElement::new(x1, x2, Vector3::z(), section()).local_mass_with_offset();
        let closed = centred.local_mass();
        for i in 0..144 {
            assert!(
                (quadrature_centred[i] - closed[i]).abs() < 1e-12 * 10.0,
                "entry {i}: {} vs {}",
                quadrature_centred[i],
                closed[i]
            );
        }
        let m = offset.mass(&offset.e0);
        let e = offset.e0;
        let rm = e.column(1) * 0.12 + e.column(2) * -0.07;
        let c = (x1 + x2) * 0.5;
        let (vv, om) = (Vector3::new(0.4, -1.1, 0.7), Vector3::new(0.9, 0.3, -0.5));
        let mut qd = [0.0; 12];
        for (i, x) in [x1, x2].iter().enumerate() {
            let v = vv + om.cross(&(x - c));
            qd[6 * i..6 * i + 3].copy_from_slice(v.as_slice());
            qd[6 * i + 3..6 * i + 6].copy_from_slice(om.as_slice());
        }
        let ke: f64 = 0.5
            * (0..12)
                .map(|i| (0..12).map(|j| qd[i] * m[i * 12 + j] * qd[j]).sum::<f64>())
                .sum::<f64>();
        // the model's energy by a fine midpoint rule (the integrand is quadratic in x)
        let (sec, l) = (offset.section, offset.l0);
        let n = 2000;
        let mut exact = 0.5 * sec.torsional_inertia * l * om.dot(&e.column(0)).powi(2);
        for k in 0..n {
            let x = x1 + (x2 - x1) * ((k as f64 + 0.5) / n as f64);
            exact += 0.5
                * sec.mass_per_length
                * (vv + om.cross(&(x - c)) + om.cross(&rm)).norm_squared()
                * l
                / n as f64;
        }
        assert!((ke - exact).abs() < 1e-6 * exact, "{ke} vs {exact}");
        for i in 0..12 {
            for j in 0..12 {
                assert!((m[i * 12 + j] - m[j * 12 + i]).abs() < 1e-12 * 10.0);
            }
        }
    }
}
