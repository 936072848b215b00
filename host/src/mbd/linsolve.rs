//! The sparse linear solve of each Newton iteration: triplets are merged (duplicates summed) into
//! a compressed-column matrix and factored with faer's sparse LU (partial pivoting, which the
//! saddle-point matrix [[H, Φ_qᵀ], [Φ_q, 0]] needs). The symbolic factorization is kept and reused
//! while the sparsity pattern does not change, and the numeric one while the values are
//! bit-identical too (a linear system with a fixed step: then nothing is refactored).

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};

/// Triplet accumulator plus the cached symbolic factorization.
#[derive(Default)]
pub struct SparseSystem {
    n: usize,
    entries: Vec<(usize, usize, f64)>,
    merged: Vec<Triplet<usize, usize, f64>>,
    pattern: Vec<(usize, usize)>,
    symbolic: Option<SymbolicLu<usize>>,
    values: Vec<f64>,
    lu: Option<Lu<usize, f64>>,
}

impl SparseSystem {
    /// Starts a new n×n matrix (keeps the allocations and the symbolic factorization).
    pub fn begin(&mut self, n: usize) {
        if n != self.n {
            self.symbolic = None;
            self.pattern.clear();
            self.lu = None;
        }
        self.n = n;
        self.entries.clear();
    }

    /// Adds `v` at (r, c); duplicates are summed.
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        if v != 0.0 {
            self.entries.push((r, c, v));
        }
    }

    /// Factors the matrix and solves A x = b in place (b ← x).
    pub fn solve(&mut self, b: &mut [f64]) -> Result<(), String> {
        let n = self.n;
        self.entries.sort_unstable_by_key(|e| (e.1, e.0));
        self.merged.clear();
        for &(r, c, v) in &self.entries {
            match self.merged.last_mut() {
                Some(t) if t.row == r && t.col == c => t.val += v,
                _ => self.merged.push(Triplet::new(r, c, v)),
            }
        }
        let same_pattern = self.pattern.len() == self.merged.len() && self.pattern.iter().zip(&self.merged).all(|(p, t)| p.0 == t.row && p.1 == t.col);
        let same_values = same_pattern && self.values.len() == self.merged.len() && self.values.iter().zip(&self.merged).all(|(v, t)| v.to_bits() == t.val.to_bits());
        if same_values {
            if let Some(lu) = &self.lu {
                let rhs = faer::MatMut::from_column_major_slice_mut(b, n, 1);
                lu.solve_in_place(rhs);
                return Ok(());
            }
        }
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &self.merged).map_err(|e| format!("assembling the system matrix: {e:?}"))?;
        if !same_pattern || self.symbolic.is_none() {
            self.symbolic = Some(SymbolicLu::try_new(mat.symbolic()).map_err(|e| format!("symbolic LU: {e:?}"))?);
            self.pattern = self.merged.iter().map(|t| (t.row, t.col)).collect();
        }
        let sym = self.symbolic.clone().expect("symbolic factorization");
        self.lu = None;
        let lu = Lu::try_new_with_symbolic(sym, mat.as_ref()).map_err(|e| format!("the system matrix is singular (check joints and fixed bodies): {e:?}"))?;
        let rhs = faer::MatMut::from_column_major_slice_mut(b, n, 1);
        lu.solve_in_place(rhs);
        self.values.clear();
        self.values.extend(self.merged.iter().map(|t| t.val));
        self.lu = Some(lu);
        if b.iter().any(|x| !x.is_finite()) {
            return Err("the system matrix is singular (a body without mass or inertia, or redundant joints)".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_linsolve_saddle_point() {
        // [[2, 0, 1], [0, 3, 1], [1, 1, 0]] x = [1, 2, 3]
        let mut s = SparseSystem::default();
        for _ in 0..2 {
            s.begin(3);
            s.add(0, 0, 1.0);
            s.add(0, 0, 1.0); // duplicate, summed
            s.add(1, 1, 3.0);
            s.add(0, 2, 1.0);
            s.add(2, 0, 1.0);
            s.add(1, 2, 1.0);
            s.add(2, 1, 1.0);
            let mut b = [1.0, 2.0, 3.0];
            s.solve(&mut b).unwrap();
            let x = b;
            assert!((2.0 * x[0] + x[2] - 1.0).abs() < 1e-12);
            assert!((3.0 * x[1] + x[2] - 2.0).abs() < 1e-12);
            assert!((x[0] + x[1] - 3.0).abs() < 1e-12);
        }
    }
}
