//! The gradient-deficient ANCF cable element (Gerstmayr & Shabana 2006; Chrono's
//! `ChElementCableANCF` is the same element): two nodes, each with its position r and slope
//! r′ = ∂r/∂x (x the unstretched arc length), 12 dof e = (r_a, r′_a, r_b, r′_b).
//!
//! Interpolation with the cubic Hermite functions of ξ = x/L ∈ [0, 1]:
//!
//! ```text
//! r(x) = S₁ r_a + S₂ r′_a + S₃ r_b + S₄ r′_b,
//! S₁ = 1 − 3ξ² + 2ξ³,  S₂ = L(ξ − 2ξ² + ξ³),  S₃ = 3ξ² − 2ξ³,  S₄ = L(ξ³ − ξ²).
//! ```
//!
//! Strain energy U = ½ ∫₀ᴸ EA ε² dx + ½ ∫₀ᴸ EI r_xx·r_xx dx:
//! - axial strain ε of the stretch λ = |r_x|: engineering ε = λ − 1 (the law of MoorDyn and of
//!   the elastic catenary, T = EA ε, the default) or Green ε = ½(λ² − 1) (Chrono's). The axial
//!   force T = EA ε ∂ε/∂λ acts along r_x: ∂U_a/∂r_x = f(λ) r_x with f = EA ε ε_λ / λ. A chain
//!   (EI = 0) carries no compression: f = 0 for λ < 1 (as MoorDyn's segments).
//! - bending with the curvature r_xx (Berzeri & Shabana 2000's simplified model: exact for an
//!   inextensible line, where |r_xx| is the curvature; an error O(ε) in the bending stiffness of
//!   a stretched one); its stiffness is the constant Euler–Bernoulli matrix (EI/L³)[12 6L −12 6L;
//!   6L 4L² −6L 2L²; −12 −6L 12 −6L; 6L 2L² −6L 4L²] ⊗ I₃, which is also objective (zero for
//!   any straight line, invariant under rotations).
//!
//! Internal (strain-rate) damping: the axial force c ε̇ ∂ε/∂λ, c = BA (N·s) per unit strain rate,
//! MoorDyn's `BA`.
//!
//! Generalized forces Q = −∂U/∂e − (damping), evaluated with 5-point Gauss quadrature along the
//! element (the axial integrand is not polynomial; 5 points integrate degree 9 exactly), and the
//! analytic tangents for Newton:
//!
//! ```text
//! K = −∂Q/∂e = ∫ S_xᵀ [f I + (f′/λ) r_x r_xᵀ] S_x dx + K_bend,
//! R = −∂Q/∂ė = ∫ S_xᵀ c (∂ε/∂r_x)(∂ε/∂r_x)ᵀ S_x dx,
//! ```
//!
//! with the damping force's dependence on the configuration in K too (−∂/∂e of c ε̇ ∂ε/∂r_x at
//! the current rate: Newton's iterations stall in a 2-cycle without it where a line moves fast,
//! at its touchdown). The consistent mass
//! matrix ∫ m Sᵀ S dx = (mL/420)[156 22L 54 −13L; 22L 4L² 13L −3L²; 54 13L 156 −22L;
//! −13L −3L² −22L 4L²] ⊗ I₃ is constant.

/// The axial strain measure (module docs). Default: engineering.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StrainMeasure {
    /// ε = λ − 1: T = EA (λ − 1), MoorDyn's and the elastic catenary's law.
    #[default]
    Engineering,
    /// ε = ½(λ² − 1) (Green–Lagrange): Chrono's ANCF cable.
    Green,
}

/// Section properties of a cable (per unit unstretched length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableSection {
    /// Mass per unit length in air (kg/m).
    pub mass_per_length: f64,
    /// Volume-equivalent (hydrodynamic) diameter (m).
    pub diameter: f64,
    /// Axial stiffness EA (N).
    pub ea: f64,
    /// Bending stiffness EI (N·m²); 0 for a chain or a wire rope.
    pub ei: f64,
    /// Internal axial damping BA (N·s per unit strain rate), ≥ 0.
    pub damping: f64,
    /// The axial strain measure.
    pub strain: StrainMeasure,
}

impl CableSection {
    /// Whether the section carries compression: only with bending stiffness (a chain does not).
    pub fn carries_compression(&self) -> bool {
        self.ei > 0.0
    }

    /// (f, f′) of the module docs at stretch λ: ∂U_a/∂r_x = f r_x, f′ = df/dλ. A chain has
    /// f = 0 for λ < 1; its tangent keeps the taut f′ within [`SLACK_BAND`] of λ = 1, so that a
    /// line placed exactly unstretched (λ = 1 up to round-off) is not left without axial
    /// stiffness by the last bit.
    #[inline]
    fn axial_law(&self, lambda: f64) -> (f64, f64) {
        if lambda < 1.0 && !self.carries_compression() {
            return (
                0.0,
                if lambda > 1.0 - SLACK_BAND {
                    self.ea
                } else {
                    0.0
                },
            );
        }
        match self.strain {
            StrainMeasure::Engineering => {
                (self.ea * (1.0 - 1.0 / lambda), self.ea / (lambda * lambda))
            }
            StrainMeasure::Green => (0.5 * self.ea * (lambda * lambda - 1.0), self.ea * lambda),
        }
    }

    /// Axial force T (N, tension positive) at stretch λ: EA ε ε_λ.
    pub fn tension(&self, lambda: f64) -> f64 {
        self.axial_law(lambda).0 * lambda
    }

    /// ∂ε/∂r_x / r_x (a scalar): 1/λ (engineering) or 1 (Green).
    #[inline]
    fn strain_gradient(&self, lambda: f64) -> f64 {
        match self.strain {
            StrainMeasure::Engineering => 1.0 / lambda,
            StrainMeasure::Green => 1.0,
        }
    }
}

/// Half-width of the band about λ = 1 in which a chain's tangent keeps its axial stiffness
/// (round-off of an unstretched placement; [`CableSection`]).
pub const SLACK_BAND: f64 = 1e-9;

/// Gauss–Legendre points on [0, 1] and their weights (5 points).
pub const GAUSS5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_0, 0.118_463_442_528_094_5),
    (0.230_765_344_947_158_5, 0.239_314_335_249_683_2),
    (0.5, 0.284_444_444_444_444_4),
    (0.769_234_655_052_841_5, 0.239_314_335_249_683_2),
    (0.953_089_922_969_332, 0.118_463_442_528_094_5),
];

/// The Hermite functions S₁..S₄ at ξ for an element of length l.
#[inline]
pub fn shape(xi: f64, l: f64) -> [f64; 4] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
    ]
}

/// ∂S/∂x (x = ξ l).
#[inline]
pub fn shape_x(xi: f64, l: f64) -> [f64; 4] {
    let x2 = xi * xi;
    [
        (-6.0 * xi + 6.0 * x2) / l,
        1.0 - 4.0 * xi + 3.0 * x2,
        (6.0 * xi - 6.0 * x2) / l,
        3.0 * x2 - 2.0 * xi,
    ]
}

/// ∂²S/∂x².
#[inline]
pub fn shape_xx(xi: f64, l: f64) -> [f64; 4] {
    [
        (-6.0 + 12.0 * xi) / (l * l),
        (-4.0 + 6.0 * xi) / l,
        (6.0 - 12.0 * xi) / (l * l),
        (6.0 * xi - 2.0) / l,
    ]
}

/// The Hermite functions S and their derivatives S_x of an element of length l at the points
/// of [`GAUSS5`], and the weights w l: what every evaluation of the element's forces and loads
/// takes, computed once per element ([`super::cable::Cable`] keeps them) by [`shape`] and
/// [`shape_x`] themselves, so the forces are the same to the bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussShapes {
    /// S at each Gauss point.
    pub s: [[f64; 4]; 5],
    /// S_x = ∂S/∂x at each Gauss point.
    pub sx: [[f64; 4]; 5],
    /// w l at each Gauss point (m).
    pub wl: [f64; 5],
}

impl GaussShapes {
    /// The tables of an element of length `l` (m).
    pub fn new(l: f64) -> GaussShapes {
        GaussShapes {
            s: GAUSS5.map(|(xi, _)| shape(xi, l)),
            sx: GAUSS5.map(|(xi, _)| shape_x(xi, l)),
            wl: GAUSS5.map(|(_, w)| w * l),
        }
    }
}

/// Σ_i s_i e_i (a 3-vector) of the element vector e (12) with the weights s (4).
#[inline(always)]
pub fn interpolate(s: &[f64; 4], e: &[f64]) -> [f64; 3] {
    let mut r = [0.0; 3];
    for i in 0..4 {
        for d in 0..3 {
            r[d] += s[i] * e[3 * i + d];
        }
    }
    r
}

/// The 4 × 4 scalar consistent mass (the element mass is it ⊗ I₃).
pub fn mass_scalar(m: f64, l: f64) -> [[f64; 4]; 4] {
    let c = m * l / 420.0;
    [
        [156.0 * c, 22.0 * l * c, 54.0 * c, -13.0 * l * c],
        [
            22.0 * l * c,
            4.0 * l * l * c,
            13.0 * l * c,
            -3.0 * l * l * c,
        ],
        [54.0 * c, 13.0 * l * c, 156.0 * c, -22.0 * l * c],
        [
            -13.0 * l * c,
            -3.0 * l * l * c,
            -22.0 * l * c,
            4.0 * l * l * c,
        ],
    ]
}

/// The 4 × 4 scalar bending stiffness (the element's is it ⊗ I₃).
pub fn bending_scalar(ei: f64, l: f64) -> [[f64; 4]; 4] {
    let c = ei / (l * l * l);
    [
        [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
        [6.0 * l * c, 4.0 * l * l * c, -6.0 * l * c, 2.0 * l * l * c],
        [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
        [6.0 * l * c, 2.0 * l * l * c, -6.0 * l * c, 4.0 * l * l * c],
    ]
}

/// The internal generalized forces of one element (added into `q`, 12) at the configuration
/// `e` and velocity `edot`, and — when `tangent` is given — k·K + r·R added into it (12 × 12,
/// row-major). Returns nothing; see [`axial_force`] for the tension.
pub fn internal_forces(
    sec: &CableSection,
    l: f64,
    e: &[f64],
    edot: &[f64],
    q: &mut [f64],
    tangent: Option<(&mut [f64], f64, f64)>,
) {
    internal_forces_with(sec, l, &GaussShapes::new(l), e, edot, q, tangent);
}

/// [`internal_forces`] with the element's shape tables `gs` (of its length `l`) given.
pub fn internal_forces_with(
    sec: &CableSection,
    l: f64,
    gs: &GaussShapes,
    e: &[f64],
    edot: &[f64],
    q: &mut [f64],
    mut tangent: Option<(&mut [f64], f64, f64)>,
) {
    // fixed-size copies: the loops below unroll without bounds checks
    let e: &[f64; 12] = e[..12].try_into().expect("12 element dof");
    let edot: &[f64; 12] = edot[..12].try_into().expect("12 element dof");
    let q: &mut [f64; 12] = (&mut q[..12]).try_into().expect("12 element forces");
    for (gi, &(_, w)) in GAUSS5.iter().enumerate() {
        let sx = gs.sx[gi];
        let rx = interpolate(&sx, e);
        let rdx = interpolate(&sx, edot);
        let lambda = (rx[0] * rx[0] + rx[1] * rx[1] + rx[2] * rx[2]).sqrt();
        if lambda == 0.0 {
            continue;
        }
        let (f, fp) = sec.axial_law(lambda);
        let g = sec.strain_gradient(lambda); // ∂ε/∂r_x = g r_x
        let rate = g * (rx[0] * rdx[0] + rx[1] * rdx[1] + rx[2] * rdx[2]); // ε̇

        // force on r_x: (f + c ε̇ g) r_x, integrated against S_x
        let coef = (f + sec.damping * rate * g) * w * l;
        for i in 0..4 {
            for d in 0..3 {
                q[3 * i + d] -= coef * sx[i] * rx[d];
            }
        }
        if let Some((t, kf, rf)) = tangent.as_mut() {
            let wl = w * l;
            // ∂/∂r_x of the force on r_x: the elastic (f I + f′/λ r_x r_xᵀ), the damping's rate
            // c g² r_x ṙ_xᵀ·(r-part) and its configuration dependence ∂(c ε̇ g r_x)/∂r_x
            let mut local = [[0.0; 3]; 3];
            let c = sec.damping;
            let rd = rx[0] * rdx[0] + rx[1] * rdx[1] + rx[2] * rdx[2];
            for a in 0..3 {
                for b in 0..3 {
                    let mut kv = fp / lambda * rx[a] * rx[b];
                    if a == b {
                        kv += f;
                    }
                    if c != 0.0 {
                        kv += match sec.strain {
                            // F_d = c (r_x·ṙ_x) r_x
                            StrainMeasure::Green => {
                                c * (rx[a] * rdx[b] + if a == b { rd } else { 0.0 })
                            }
                            // F_d = c (r_x·ṙ_x) r_x / λ²
                            StrainMeasure::Engineering => {
                                let l2 = lambda * lambda;
                                c * (rx[a] * rdx[b] / l2 + if a == b { rd / l2 } else { 0.0 }
                                    - 2.0 * rd / (l2 * l2) * rx[a] * rx[b])
                            }
                        };
                    }
                    local[a][b] = *kf * kv + *rf * c * g * g * rx[a] * rx[b];
                }
            }
            for i in 0..4 {
                for j in 0..4 {
                    let sij = sx[i] * sx[j] * wl;
                    for a in 0..3 {
                        for b in 0..3 {
                            t[(3 * i + a) * 12 + 3 * j + b] += sij * local[a][b];
                        }
                    }
                }
            }
        }
    }
    if sec.ei > 0.0 {
        let kb = bending_scalar(sec.ei, l);
        for i in 0..4 {
            for j in 0..4 {
                for d in 0..3 {
                    q[3 * i + d] -= kb[i][j] * e[3 * j + d];
                }
            }
        }
        if let Some((t, kf, _)) = tangent.as_mut() {
            for i in 0..4 {
                for j in 0..4 {
                    for d in 0..3 {
                        t[(3 * i + d) * 12 + 3 * j + d] += *kf * kb[i][j];
                    }
                }
            }
        }
    }
}

/// The axial force T (N) at ξ of an element (tension positive, without damping).
pub fn axial_force(sec: &CableSection, l: f64, e: &[f64], xi: f64) -> f64 {
    let rx = interpolate(&shape_x(xi, l), e);
    let lambda = (rx[0] * rx[0] + rx[1] * rx[1] + rx[2] * rx[2]).sqrt();
    sec.tension(lambda)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(strain: StrainMeasure, ei: f64) -> CableSection {
        CableSection {
            mass_per_length: 100.0,
            diameter: 0.1,
            ea: 1e7,
            ei,
            damping: 3e4,
            strain,
        }
    }

    /// A bent, stretched, moving element (both strain measures, with and without bending).
    fn state() -> ([f64; 12], [f64; 12]) {
        let e = [
            0.0, 0.0, 0.0, 0.98, 0.1, 0.05, 2.1, 0.3, -0.2, 1.01, -0.05, -0.12,
        ];
        let edot = [
            0.1, -0.2, 0.05, 0.01, 0.02, -0.03, -0.1, 0.3, 0.2, 0.0, 0.01, 0.02,
        ];
        (e, edot)
    }

    /// K = −∂Q/∂e and R = −∂Q/∂ė against central differences of the forces (step 1e-6):
    /// agreement to 1e-6 of the largest entry, the differences' truncation error; both with the
    /// internal damping (K carries its configuration dependence).
    #[test]
    fn test_fea_ancf_tangents_match_finite_differences() {
        for strain in [StrainMeasure::Engineering, StrainMeasure::Green] {
            for ei in [0.0, 5e4] {
                let (e, edot) = state();
                let mut sec = section(strain, ei);
                for (which, kf, rf) in [("K", 1.0, 0.0), ("R", 0.0, 1.0)] {
                    sec.damping = 3e4;
                    let mut t = vec![0.0; 144];
                    let mut q0 = [0.0; 12];
                    internal_forces(&sec, 2.0, &e, &edot, &mut q0, Some((&mut t, kf, rf)));
                    let scale = t.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let h = 1e-6;
                    for j in 0..12 {
                        let (mut ep, mut em, mut vp, mut vm) = (e, e, edot, edot);
                        if which == "K" {
                            ep[j] += h;
                            em[j] -= h;
                        } else {
                            vp[j] += h;
                            vm[j] -= h;
                        }
                        let (mut qp, mut qm) = ([0.0; 12], [0.0; 12]);
                        internal_forces(&sec, 2.0, &ep, &vp, &mut qp, None);
                        internal_forces(&sec, 2.0, &em, &vm, &mut qm, None);
                        for i in 0..12 {
                            let fd = -(qp[i] - qm[i]) / (2.0 * h);
                            let an = t[i * 12 + j];
                            assert!(
                                (fd - an).abs() <= 1e-6 * scale,
                                "{strain:?} EI {ei} {which}[{i}][{j}]: fd {fd} vs {an}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// A straight element stretched by ε along any direction carries T = EA ε (engineering) at
    /// every point, its end forces are ∓T along the line, and a rigid rotation of it changes
    /// neither (no bending strain in a straight line).
    #[test]
    fn test_fea_ancf_straight_stretch_and_rotation() {
        let sec = section(StrainMeasure::Engineering, 2e5);
        let (l, eps) = (3.0, 1e-3);
        for dir in [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [-0.48, 0.6, 0.64]] {
            let s = 1.0 + eps;
            let mut e = [0.0; 12];
            for d in 0..3 {
                e[3 + d] = s * dir[d];
                e[6 + d] = l * s * dir[d];
                e[9 + d] = s * dir[d];
            }
            for xi in [0.0, 0.3, 1.0] {
                assert!((axial_force(&sec, l, &e, xi) - sec.ea * eps).abs() < 1e-6 * sec.ea * eps);
            }
            let mut q = [0.0; 12];
            internal_forces(&sec, l, &e, &[0.0; 12], &mut q, None);
            for d in 0..3 {
                assert!(
                    (q[d] - sec.ea * eps * dir[d]).abs() < 1e-8 * sec.ea * eps,
                    "{q:?}"
                );
                assert!(
                    (q[6 + d] + sec.ea * eps * dir[d]).abs() < 1e-8 * sec.ea * eps,
                    "{q:?}"
                );
                assert!(
                    q[3 + d].abs() < 1e-8 * sec.ea * eps && q[9 + d].abs() < 1e-8 * sec.ea * eps,
                    "no end moments: {q:?}"
                );
            }
        }
        // slack chain: no compression
        let chain = section(StrainMeasure::Engineering, 0.0);
        let mut e = [0.0; 12];
        e[3] = 0.99;
        e[6] = 0.99 * l;
        e[9] = 0.99;
        assert_eq!(axial_force(&chain, l, &e, 0.5), 0.0);
    }

    /// The consistent mass integrates m to m L, and its first moment: Σ M_ij over the position
    /// entries = m L, and the Gauss rule reproduces ∫ m Sᵢ Sⱼ dx.
    #[test]
    fn test_fea_ancf_mass_matches_quadrature() {
        let (m, l) = (7.0, 2.5);
        let ms = mass_scalar(m, l);
        for i in 0..4 {
            for j in 0..4 {
                let quad: f64 = GAUSS5
                    .iter()
                    .map(|&(xi, w)| w * l * m * shape(xi, l)[i] * shape(xi, l)[j])
                    .sum();
                assert!(
                    (quad - ms[i][j]).abs() < 1e-12 * m * l * l * l,
                    "{i}{j}: {quad} vs {}",
                    ms[i][j]
                );
            }
        }
        // a rigid translation (a, 0, a, 0) has kinetic mass m L
        let total = ms[0][0] + ms[0][2] + ms[2][0] + ms[2][2];
        assert!((total - m * l).abs() < 1e-12 * m * l);
    }
}
