//! Frequency-domain (linear, steady-state) response of a constrained multibody WEC, the theory the
//! time-domain runs are checked against.
//!
//! Body motions x (6N: surge…yaw of each body's reference point) are written in m generalized
//! coordinates q of the joints, x = G q (G: 6N × m, the linearized joint kinematics). With the
//! BEM coefficients at ω and e^{iωt} amplitudes:
//!
//!   [Gᵀ(−ω²(M + A(ω)) + iωB(ω) + K_hs)G + K_q + iωC_q] q̂ = Gᵀ X(ω, β) a
//!
//! M: rigid-body mass matrices about each reference point (= CG); K_q, C_q: generalized
//! stiffness and damping the BEM matrices do not hold (PTOs, and the geometric stiffness of the
//! constant net vertical force ρgV − mg of a body whose CG swings about a hinge — the host applies
//! buoyancy and weight as constant forces at the CG, see docs/architecture.md "Force model").

use hydrofmu::bem::irf::RadiationIrf;
use hydrofmu::bem::BemData;
use num_complex::Complex64;

/// Rigid-body 6×6 mass matrix about the CG: diag(m, m, m) and the 3×3 inertia.
pub fn rigid_mass(m: f64, inertia: [f64; 3]) -> [[f64; 6]; 6] {
    let mut o = [[0.0; 6]; 6];
    for i in 0..3 {
        o[i][i] = m;
        o[i + 3][i + 3] = inertia[i];
    }
    o
}

/// A(ω), B(ω) (6N × 6N) and X(ω, heading k) (6N), linearly interpolated in ω as the
/// time-domain excitation does.
pub fn coefficients(
    d: &BemData,
    omega: f64,
    heading: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<Complex64>) {
    let (i, s) = d.omega_bracket(omega);
    let n = d.added_mass.shape()[1];
    let lin = |a: f64, b: f64| (1.0 - s) * a + s * b;
    let a = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| lin(d.added_mass[[i, r, c]], d.added_mass[[i + 1, r, c]]))
                .collect()
        })
        .collect();
    let b = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    lin(
                        d.radiation_damping[[i, r, c]],
                        d.radiation_damping[[i + 1, r, c]],
                    )
                })
                .collect()
        })
        .collect();
    let x = (0..n)
        .map(|r| d.excitation[[r, heading, i]] * (1.0 - s) + d.excitation[[r, heading, i + 1]] * s)
        .collect();
    (a, b, x)
}

/// The 6N × 6N hydrostatic stiffness, body blocks on the diagonal.
pub fn hydrostatic_stiffness(d: &BemData) -> Vec<Vec<f64>> {
    let n = 6 * d.bodies.len();
    let mut k = vec![vec![0.0; n]; n];
    for (b, body) in d.bodies.iter().enumerate() {
        for r in 0..6 {
            for c in 0..6 {
                k[6 * b + r][6 * b + c] = body.k_hs[[r, c]];
            }
        }
    }
    k
}

/// The added mass and damping the time-domain radiation model (A∞ in the mass matrix, −∫K q̇)
/// has at ω, from the kernel it convolves:
///   A_K(ω) = A∞ − (1/ω) ∫₀^T K(t) sin ωt dt,  B_K(ω) = ∫₀^T K(t) cos ωt dt
/// (trapezoid over the kernel's samples, as the convolution sums them). They differ from the
/// BEM file's A(ω), B(ω) by the truncations of B at the last frequency and of K at T.
pub fn radiation_of_kernel(
    d: &BemData,
    irf: &RadiationIrf,
    omega: f64,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = irf.k.shape()[1];
    radiation_of_kernel_on(d, irf, omega, &vec![true; n])
}

/// [`radiation_of_kernel`] for the dof pairs (r, c) with `moving[r]` and `moving[c]`; the other
/// entries are 0 (a response in generalized coordinates multiplies them by zero rows of G).
fn radiation_of_kernel_on(
    d: &BemData,
    irf: &RadiationIrf,
    omega: f64,
    moving: &[bool],
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = irf.k.shape()[1];
    let nt = irf.t.len();
    let mut a = vec![vec![0.0; n]; n];
    let mut b = vec![vec![0.0; n]; n];
    for r in 0..n {
        for c in 0..n {
            if !(moving[r] && moving[c]) {
                continue;
            }
            let (mut sa, mut sb) = (0.0, 0.0);
            for m in 0..nt {
                let w = if m == 0 || m == nt - 1 { 0.5 } else { 1.0 }
                    * if m + 1 < nt {
                        irf.t[m + 1] - irf.t[m]
                    } else {
                        irf.t[m] - irf.t[m - 1]
                    };
                let k = irf.k[[m, r, c]];
                sa += w * k * (omega * irf.t[m]).sin();
                sb += w * k * (omega * irf.t[m]).cos();
            }
            a[r][c] = d.added_mass_inf[[r, c]] - sa / omega;
            b[r][c] = sb;
        }
    }
    (a, b)
}

/// Generalized-coordinate amplitudes q̂ per metre of wave amplitude (see the module doc).
/// `mass`: one 6×6 per BEM body (zeros for a fixed body, whose columns in G are zero anyway);
/// `g`: 6N rows × m; `k_q`, `c_q`: m × m.
pub fn response(
    d: &BemData,
    omega: f64,
    heading: usize,
    mass: &[[[f64; 6]; 6]],
    g: &[Vec<f64>],
    k_q: &[Vec<f64>],
    c_q: &[Vec<f64>],
) -> Vec<Complex64> {
    let (a, b, x) = coefficients(d, omega, heading);
    solve(d, omega, &a, &b, &x, mass, g, k_q, c_q)
}

/// [`response`] with the radiation of the time-domain kernel ([`radiation_of_kernel`]) in place
/// of the file's A(ω), B(ω): the steady state the time-domain model itself has.
#[allow(clippy::too_many_arguments)]
pub fn response_of_kernel(
    d: &BemData,
    irf: &RadiationIrf,
    omega: f64,
    heading: usize,
    mass: &[[[f64; 6]; 6]],
    g: &[Vec<f64>],
    k_q: &[Vec<f64>],
    c_q: &[Vec<f64>],
) -> Vec<Complex64> {
    let (_, _, x) = coefficients(d, omega, heading);
    // only the dofs G moves matter (the solve multiplies the others by zero rows of G)
    let moving: Vec<bool> = g.iter().map(|row| row.iter().any(|&v| v != 0.0)).collect();
    let (a, b) = radiation_of_kernel_on(d, irf, omega, &moving);
    solve(d, omega, &a, &b, &x, mass, g, k_q, c_q)
}

#[allow(clippy::too_many_arguments)]
fn solve(
    d: &BemData,
    omega: f64,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
    x: &[Complex64],
    mass: &[[[f64; 6]; 6]],
    g: &[Vec<f64>],
    k_q: &[Vec<f64>],
    c_q: &[Vec<f64>],
) -> Vec<Complex64> {
    let k = hydrostatic_stiffness(d);
    let n = a.len();
    let m = g[0].len();
    assert_eq!(g.len(), n);
    let mut z = vec![vec![Complex64::new(0.0, 0.0); n]; n];
    for r in 0..n {
        for c in 0..n {
            let mm = if r / 6 == c / 6 {
                mass[r / 6][r % 6][c % 6]
            } else {
                0.0
            };
            z[r][c] = Complex64::new(k[r][c] - omega * omega * (mm + a[r][c]), omega * b[r][c]);
        }
    }
    // Gᵀ Z G + K_q + iω C_q and Gᵀ X
    let mut zq = vec![vec![Complex64::new(0.0, 0.0); m]; m];
    let mut fq = vec![Complex64::new(0.0, 0.0); m];
    for p in 0..m {
        for r in 0..n {
            fq[p] += g[r][p] * x[r];
        }
        for q in 0..m {
            let mut s = Complex64::new(k_q[p][q], omega * c_q[p][q]);
            for r in 0..n {
                if g[r][p] == 0.0 {
                    continue;
                }
                for c in 0..n {
                    s += g[r][p] * z[r][c] * g[c][q];
                }
            }
            zq[p][q] = s;
        }
    }
    solve_complex(zq, fq)
}

/// Body motions x̂ = G q̂.
pub fn body_motion(g: &[Vec<f64>], q: &[Complex64]) -> Vec<Complex64> {
    g.iter()
        .map(|row| row.iter().zip(q).map(|(gi, qi)| *gi * *qi).sum())
        .collect()
}

/// Dense complex solve by Gaussian elimination with partial pivoting (small systems).
pub fn solve_complex(mut a: Vec<Vec<Complex64>>, mut b: Vec<Complex64>) -> Vec<Complex64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].norm().partial_cmp(&a[j][c].norm()).unwrap())
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        assert!(a[c][c].norm() > 0.0, "singular frequency-domain system");
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                let v = a[c][k];
                a[r][k] -= f * v;
            }
            let v = b[c];
            b[r] -= f * v;
        }
    }
    let mut x = vec![Complex64::new(0.0, 0.0); n];
    for c in (0..n).rev() {
        let mut s = b[c];
        for k in c + 1..n {
            s -= a[c][k] * x[k];
        }
        x[c] = s / a[c][c];
    }
    x
}
