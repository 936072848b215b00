//! The Newton step in joint coordinates, for systems whose joints lock every rotation (bodies on
//! prismatic joints to the ground, to fixed bodies or to each other: the heaving sphere, RM3's
//! float on its heaving spar).
//!
//! Then every admissible acceleration is a = N s̈, where the columns of N (n × k, k = n − m)
//! span the null space of Φ_q and have no rotation components. Because no body ever rotates,
//! the translation part of Φ_q — the only part N meets — is constant, Φ is linear in the
//! translations, and Φ_q N = 0 holds for the whole run: positions stay on the constraints (to
//! round-off, which the caller checks once per step, at convergence, falling back to the full
//! solve past the tolerance) without the multipliers. The Newton
//! equations of the generalized-α step (see [`super::integrator`]) projected onto N are
//!
//!   S Δs̈ = Nᵀ r,   S = Nᵀ H N,   H = M + A∞ + hγc_a C + h²βc_a K  (n × n),   r = Q − M a,
//!
//! with Δa = N Δs̈: a k × k system (1 × 1 for the sphere) instead of the (n + m)² saddle point;
//! its LU is kept for the second iterate of a step, as the full solve keeps its factors.
//! The same a_{n+1} solves the full system, whose multipliers then follow from its first block
//! row, Φ_qᵀ λ = r − H Δa (=: f, which lies in the range of Φ_qᵀ since Nᵀ f = 0):
//!
//!   (Φ_q Φ_qᵀ) λ = Φ_q f      (Cholesky; Φ_q has full row rank m),
//!
//! so the joint reactions are those of the full solve (which carry the error of its last Newton
//! update: 2e-7 of the peak for RM3, `tests/joint_coordinates.rs`).
//!
//! Built from Φ_q at the initial state: N from the eigenvectors of Φ_qᵀΦ_q with eigenvalues
//! ≤ [`NULL_TOLERANCE`] × the largest; accepted only when rank Φ_q = m (no redundant joints)
//! and every rotation entry of N is ≤ [`ROTATION_TOLERANCE`] (those are then set to exactly
//! zero, so the orientations stay bit-for-bit constant); entries ≤ [`ROTATION_TOLERANCE`] of
//! translations are cleared the same way (round-off of the eigen solver).

use super::error::SolverError;
use super::linsolve::{factor_dense, substitute};
use super::owner::Sink;
use nalgebra::{DMatrix, SymmetricEigen};

/// Eigenvalues of Φ_qᵀΦ_q at most this fraction of the largest span the null space.
pub const NULL_TOLERANCE: f64 = 1e-10;
/// Largest |rotation entry| of a null-space vector (unit length) treated as zero.
pub const ROTATION_TOLERANCE: f64 = 1e-12;

/// Null-space basis, the projected system and its scratch.
pub struct Reduced {
    /// Unknowns n (6 per free body).
    pub n: usize,
    /// Constraint rows m.
    pub m: usize,
    /// Joint coordinates k = n − m.
    pub k: usize,
    /// N, n × k row-major.
    pub basis: Vec<f64>,
    /// H, n × n row-major (assembled by the caller, see [`Reduced::begin`]).
    pub h: Vec<f64>,
    /// The nonzero entries (dof, value) of each column of N (one per coordinate for a body on
    /// one heave joint), and the dof any column touches.
    columns: Vec<Vec<(usize, f64)>>,
    touched: Vec<usize>,
    /// LU factors of S = NᵀHN (k × k), its pivots, and whether they are current.
    factors: Vec<f64>,
    piv: Vec<usize>,
    factored: bool,
    rho: Vec<f64>,
    y_k: Vec<f64>,
    f: Vec<f64>,
    /// Φ_q Φ_qᵀ factor (m × m lower Cholesky), the Φ_q it belongs to (kept while Φ_q is
    /// bit-identical: the usual case, as nothing rotates), and scratch.
    chol: Vec<f64>,
    chol_jac: Vec<f64>,
    y: Vec<f64>,
}

impl Reduced {
    /// The joint-coordinate form of the constraints with Jacobian `jac` (m × n row-major) when
    /// they lock every rotation; `rotational[i]` marks the rotation dof. None otherwise.
    pub fn new(jac: &[f64], m: usize, n: usize, rotational: &[bool]) -> Option<Reduced> {
        if m == 0
            || m >= n
            || jac.len() != m * n
            || rotational.len() != n
            || jac.iter().any(|x| !x.is_finite())
        {
            return None;
        }
        let j = DMatrix::from_row_slice(m, n, jac);
        let eig = SymmetricEigen::new(j.transpose() * &j);
        let top = eig.eigenvalues.iter().fold(0.0f64, |w, &x| w.max(x.abs()));
        if top <= 0.0 {
            return None;
        }
        let null: Vec<usize> = (0..n)
            .filter(|&i| eig.eigenvalues[i].abs() <= NULL_TOLERANCE * top)
            .collect();
        if null.len() != n - m {
            return None; // redundant joints (rank < m): the full solve reports them
        }
        let k = null.len();
        let mut basis = vec![0.0; n * k];
        for (c, &i) in null.iter().enumerate() {
            for r in 0..n {
                let v = eig.eigenvectors[(r, i)];
                if rotational[r] && v.abs() > ROTATION_TOLERANCE {
                    return None; // a body can rotate: Φ_q changes along the motion
                }
                basis[r * k + c] = if v.abs() <= ROTATION_TOLERANCE {
                    0.0
                } else {
                    v
                };
            }
        }
        let columns: Vec<Vec<(usize, f64)>> = (0..k)
            .map(|c| {
                (0..n)
                    .filter(|&d| basis[d * k + c] != 0.0)
                    .map(|d| (d, basis[d * k + c]))
                    .collect()
            })
            .collect();
        let touched: Vec<usize> = (0..n)
            .filter(|&d| (0..k).any(|c| basis[d * k + c] != 0.0))
            .collect();
        Some(Reduced {
            n,
            m,
            k,
            basis,
            h: vec![0.0; n * n],
            columns,
            touched,
            factors: vec![0.0; k * k],
            piv: (0..k).collect(),
            factored: false,
            rho: vec![0.0; k],
            y_k: vec![0.0; k],
            f: vec![0.0; n],
            chol: vec![0.0; m * m],
            chol_jac: Vec::new(),
            y: vec![0.0; m],
        })
    }

    /// Drops the kept factors of S: the next [`Reduced::solve`] factors afresh (both sides of a
    /// checkpoint do this, so they compute the same bits).
    pub fn forget_factors(&mut self) {
        self.factored = false;
    }

    /// Clears H for a new assembly.
    pub fn begin(&mut self) {
        self.h.iter_mut().for_each(|x| *x = 0.0);
    }

    /// Adds v at H(r, c) (entries of the constraint rows and columns, r or c ≥ n, are ignored).
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        if r < self.n && c < self.n {
            self.h[r * self.n + c] += v;
        }
    }

    /// Forms S = NᵀHN from the assembled H and solves S Δs̈ = Nᵀ r, writing Δa = N Δs̈ into
    /// `da` (length n). `fresh` = false reuses the last factors of S when it has any.
    pub fn solve(&mut self, r: &[f64], da: &mut [f64], fresh: bool) -> Result<(), SolverError> {
        let (n, k) = (self.n, self.k);
        if fresh || !self.factored {
            // S_ic = Σ N_di H_de N_ec over the nonzero entries of N
            for i in 0..k {
                for c in 0..k {
                    let mut s = 0.0;
                    for &(d, v) in &self.columns[i] {
                        for &(e, w) in &self.columns[c] {
                            s += v * self.h[d * n + e] * w;
                        }
                    }
                    self.factors[i * k + c] = s;
                }
            }
            let scale = self.factors.iter().fold(0.0f64, |w, x| w.max(x.abs()));
            self.piv.iter_mut().enumerate().for_each(|(i, p)| *p = i);
            self.factored = factor_dense(&mut self.factors, &mut self.piv, k, scale);
            if !self.factored {
                return Err(SolverError::singular());
            }
        }
        for i in 0..k {
            self.rho[i] = self.columns[i].iter().map(|&(d, v)| v * r[d]).sum();
        }
        for i in 0..k {
            self.y_k[i] = self.rho[self.piv[i]];
        }
        substitute(&self.factors, &mut self.y_k, k);
        da[..n].iter_mut().for_each(|x| *x = 0.0);
        for (c, col) in self.columns.iter().enumerate() {
            for &(d, v) in col {
                da[d] += v * self.y_k[c];
            }
        }
        if da[..n].iter().any(|x| !x.is_finite()) {
            return Err(SolverError::singular());
        }
        Ok(())
    }

    /// The multipliers of the converged step: (Φ_q Φ_qᵀ) λ = Φ_q f with f = r − H Δa (`r` the
    /// residual before the last update `da`, which is zero outside the dof N touches); `jac` is
    /// Φ_q (m × n) at the last iterate.
    pub fn multipliers(
        &mut self,
        jac: &[f64],
        r: &[f64],
        da: &[f64],
        lambda: &mut [f64],
    ) -> Result<(), SolverError> {
        let (n, m) = (self.n, self.m);
        for (row, f) in self.f.iter_mut().enumerate() {
            let h = &self.h[row * n..(row + 1) * n];
            let hd: f64 = self.touched.iter().map(|&d| h[d] * da[d]).sum();
            *f = r[row] - hd;
        }
        if self.chol_jac.len() != jac.len()
            || self
                .chol_jac
                .iter()
                .zip(jac)
                .any(|(a, b)| a.to_bits() != b.to_bits())
        {
            self.chol_jac.clear();
            // lower Cholesky of Φ_q Φ_qᵀ: L Lᵀ = G
            for i in 0..m {
                for j in 0..=i {
                    let g: f64 = (0..n).map(|d| jac[i * n + d] * jac[j * n + d]).sum();
                    let s = g
                        - (0..j)
                            .map(|p| self.chol[i * m + p] * self.chol[j * m + p])
                            .sum::<f64>();
                    if i == j {
                        if !(s > 0.0) {
                            return Err(SolverError::Singular {
                                detail: "the joint Jacobian lost full row rank: redundant joints"
                                    .into(),
                            });
                        }
                        self.chol[i * m + i] = s.sqrt();
                    } else {
                        self.chol[i * m + j] = s / self.chol[j * m + j];
                    }
                }
            }
            self.chol_jac.extend_from_slice(jac);
        }
        // L y = Φ_q f, Lᵀ λ = y
        for i in 0..m {
            let b: f64 = jac[i * n..(i + 1) * n]
                .iter()
                .zip(&self.f)
                .map(|(x, y)| x * y)
                .sum();
            let l = &self.chol[i * m..i * m + i];
            let s: f64 = l.iter().zip(&self.y[..i]).map(|(x, y)| x * y).sum();
            self.y[i] = (b - s) / self.chol[i * m + i];
        }
        for i in (0..m).rev() {
            let s: f64 = (i + 1..m).map(|p| self.chol[p * m + i] * lambda[p]).sum();
            lambda[i] = (self.y[i] - s) / self.chol[i * m + i];
        }
        Ok(())
    }
}

impl Sink for Reduced {
    #[inline]
    fn add(&mut self, r: usize, c: usize, v: f64) {
        Reduced::add(self, r, c, v)
    }

    fn add_block(
        &mut self,
        r0: usize,
        c0: usize,
        rows: usize,
        cols: usize,
        b: &[f64],
        stride: usize,
        scale: f64,
    ) {
        let n = self.n;
        if r0 + rows > n || c0 + cols > n {
            for i in 0..rows {
                for j in 0..cols {
                    self.add(r0 + i, c0 + j, scale * b[i * stride + j]);
                }
            }
            return;
        }
        for i in 0..rows {
            let dst = &mut self.h[(r0 + i) * n + c0..][..cols];
            for (d, &x) in dst.iter_mut().zip(&b[i * stride..i * stride + cols]) {
                *d += scale * x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rotation dof of one body.
    const ROT: [bool; 6] = [false, false, false, true, true, true];
    /// Φ_q of a heave joint (5 × 6): rx, ry, rz locked (perpendicular directions), x and y on
    /// planes (with a lever arm).
    const HEAVE_JAC: [f64; 30] = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, //
        0.0, 0.0, 0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 0.0, 0.0, -1.0, //
        1.0, 0.0, 0.0, 0.0, 0.3, -0.2, //
        0.0, 1.0, 0.0, -0.3, 0.0, 0.5,
    ];

    /// A body on a prismatic joint along z to the ground: the 5 rows lock x, y and the three
    /// rotations, so N = ±e_z exactly; a free rotation (a revolute about z) is refused.
    #[test]
    fn test_reduced_null_space_of_a_heave_joint() {
        let (rot, jac) = (ROT, HEAVE_JAC);
        let red = Reduced::new(&jac, 5, 6, &rot).expect("heave-only joint");
        assert_eq!(red.k, 1);
        let nz: Vec<usize> = (0..6).filter(|&d| red.basis[d] != 0.0).collect();
        assert_eq!(nz, vec![2], "{:?}", red.basis);
        assert!((red.basis[2].abs() - 1.0).abs() < 1e-15);
        // without the z-rotation lock the body may spin about z: refused
        let mut j4 = jac[..12].to_vec();
        j4.extend_from_slice(&jac[18..]);
        assert!(Reduced::new(&j4, 4, 6, &rot).is_none());
        // without the x-plane row instead it may also slide along x: two translations, accepted
        let mut j4 = jac[..18].to_vec();
        j4.extend_from_slice(&jac[24..]);
        let red = Reduced::new(&j4, 4, 6, &rot).expect("x and z slides");
        assert_eq!(red.k, 2);
        assert!((0..12)
            .filter(|i| [3, 4, 5].contains(&(i / 2)))
            .all(|i| red.basis[i] == 0.0));
        // a redundant row (rank 5 with m = 6) is refused too
        let mut j6 = jac.to_vec();
        j6.extend_from_slice(&jac[..6]);
        assert!(Reduced::new(&j6, 6, 6, &rot).is_none());
    }

    /// The projected solve and the multipliers equal the full saddle-point solve
    /// [[H, Φ_qᵀ], [Φ_q, 0]] [Δa; λ] = [r; 0] (dense LU of linsolve) to 1e-12.
    #[test]
    fn test_reduced_solve_equals_saddle_point() {
        let (rot, jac) = (ROT, HEAVE_JAC);
        let mut red = Reduced::new(&jac, 5, 6, &rot).unwrap();
        // a symmetric positive definite H with couplings (mass + added mass + stiffness)
        let mut h = [[0.0; 6]; 6];
        for (r, row) in h.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = if r == c {
                    10.0 + r as f64
                } else {
                    0.5 / (1.0 + (r + c) as f64)
                };
            }
        }
        red.begin();
        for r in 0..6 {
            for c in 0..6 {
                red.add(r, c, h[r][c]);
            }
        }
        red.add(7, 2, 99.0); // a constraint entry: ignored
        let r = [1.0, -2.0, 3.0, 0.5, -0.25, 0.125];
        let mut da = [0.0; 6];
        red.solve(&r, &mut da, true).unwrap();
        let mut lambda = [0.0; 5];
        red.multipliers(&jac, &r, &da, &mut lambda).unwrap();
        // full system
        let mut full = super::super::linsolve::SparseSystem::default();
        full.begin(11);
        for rr in 0..6 {
            for c in 0..6 {
                full.add(rr, c, h[rr][c]);
            }
        }
        for k in 0..5 {
            for d in 0..6 {
                full.add(6 + k, d, jac[k * 6 + d]);
                full.add(d, 6 + k, jac[k * 6 + d]);
            }
        }
        let mut x = [r[0], r[1], r[2], r[3], r[4], r[5], 0.0, 0.0, 0.0, 0.0, 0.0];
        full.solve(&mut x).unwrap();
        for d in 0..6 {
            assert!(
                (da[d] - x[d]).abs() < 1e-12,
                "Δa[{d}] {} vs {}",
                da[d],
                x[d]
            );
        }
        for k in 0..5 {
            assert!(
                (lambda[k] - x[6 + k]).abs() < 1e-12,
                "λ[{k}] {} vs {}",
                lambda[k],
                x[6 + k]
            );
        }
        // a second solve with the kept factors gives the same update
        let mut da2 = [0.0; 6];
        red.solve(&r, &mut da2, false).unwrap();
        assert_eq!(da, da2);
    }
}
