//! Natural frequencies of the linearized system about its current state, with its
//! constraints: the generalized eigenvalues ω² of
//!
//! ```text
//! (Nᵀ K N) x = ω² (Nᵀ M N) x,   N a basis of the null space of Φ_q,
//! ```
//!
//! K (symmetrized) and M from [`System::linearization`], N from the eigenvectors of Φ_qᵀΦ_q
//! with eigenvalues ≤ 1e-10 of the largest (dense, faer's self-adjoint eigensolver: for checks
//! and small models).

use super::error::SolverError;
use super::System;
use nalgebra::DMatrix;

impl System {
    /// The natural frequencies ω (rad/s, ascending) of the constrained linearization (module
    /// docs). Err when the constrained mass matrix is not positive definite.
    pub fn natural_frequencies(&mut self) -> Result<Vec<f64>, SolverError> {
        let lin = self.linearization()?;
        let (n, m) = (lin.n, lin.m);
        let k = DMatrix::from_row_slice(n, n, &lin.k);
        let k = (&k + k.transpose()) * 0.5;
        let mass = DMatrix::from_row_slice(n, n, &lin.mass);
        let basis = constraint_basis(n, m, &lin.jacobian)?;
        let kr = basis.transpose() * &k * &basis;
        let mr = basis.transpose() * &mass * &basis;
        let mr = (&mr + mr.transpose()) * 0.5;
        let l = mr
            .cholesky()
            .ok_or_else(|| {
                SolverError::Input(
                    "natural frequencies: the constrained mass matrix is not positive definite"
                        .into(),
                )
            })?
            .l();
        let li = l.try_inverse().ok_or_else(|| {
            SolverError::Input("natural frequencies: singular mass factor".into())
        })?;
        let a = &li * kr * li.transpose();
        let r = a.nrows();
        let a = faer::Mat::<f64>::from_fn(r, r, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
        let ev = a.self_adjoint_eigenvalues(faer::Side::Lower).map_err(|e| {
            SolverError::Input(format!("natural frequencies: the eigenvalues: {e:?}"))
        })?;
        let mut w: Vec<f64> = ev.iter().map(|&x| x.max(0.0).sqrt()).collect();
        w.sort_by(|a, b| a.total_cmp(b));
        Ok(w)
    }
}

/// An orthonormal basis N (n × (n − rank Φ_q)) of the null space of the m × n constraint
/// Jacobian Φ_q (row-major `jacobian`): the eigenvectors of Φ_qᵀΦ_q with eigenvalues ≤ 1e-10
/// of the largest; the identity without constraints (m = 0).
pub fn constraint_basis(n: usize, m: usize, jacobian: &[f64]) -> Result<DMatrix<f64>, SolverError> {
    Ok(if m > 0 {
        // faer's self-adjoint eigensolver (nalgebra's returned NaN eigenvalues for the
        // exactly structured Φ_qᵀΦ_q of a welded body)
        let j = DMatrix::from_row_slice(m, n, jacobian);
        let jtj = j.transpose() * &j;
        let evd = faer::Mat::<f64>::from_fn(n, n, |r, c| jtj[(r, c)])
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|e| {
                SolverError::Input(format!(
                    "the constraint null space (eigenvectors of Φ_qᵀΦ_q): {e:?}"
                ))
            })?;
        let (u, s) = (evd.U(), evd.S().column_vector());
        let top = (0..n).map(|i| s[i]).fold(0.0f64, f64::max);
        let cols: Vec<usize> = (0..n).filter(|&i| s[i] <= 1e-10 * top).collect();
        DMatrix::from_fn(n, cols.len(), |r, c| u[(r, cols[c])])
    } else {
        DMatrix::identity(n, n)
    })
}
