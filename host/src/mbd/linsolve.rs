//! The linear solve of each Newton iteration.
//!
//! Large systems (n > [`DENSE_MAX`]) use faer's sparse LU (partial pivoting, which the
//! saddle-point matrix [[H, Φ_qᵀ], [Φ_q, 0]] needs) on a **structural pattern fixed at set-up**
//! ([`SparseSystem::set_pattern`]: every entry any contributor can ever write, zeros kept, plus
//! the diagonal): the compressed-column structure and the symbolic factorization (fill-reducing
//! column order, elimination tree) are computed once; each assembly writes the values in place
//! and each solve is a numeric refactorization only. The factors are reused while the values
//! are bit-identical (a linear system with a fixed step: then nothing is refactored).
//!
//! Small systems (n ≤ [`DENSE_MAX`] = 96 unknowns, e.g. a few bodies and their joints) skip the
//! sparse machinery — symbolic analysis and indexing cost far more than the factorization
//! there — and use a dense LU with partial pivoting, P A = L U, in reused buffers:
//! for k = 0..n: pivot p = argmax_{i≥k} |a_ik|, swap rows k and p, l_ik = a_ik / a_kk,
//! a_ij −= l_ik a_kj (i, j > k); then L y = P b, U x = y. Reuse: a matrix that differs from the
//! factored one by at most [`REUSE_TOLERANCE`] = 1e-12 of its largest entry (round-off of
//! pose-dependent joint Jacobians between Newton iterations) keeps the factors — Newton then
//! converges to the same residual tolerance with a Jacobian exact to 1e-12.

use super::error::SolverError;
use super::owner::Sink;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};

/// Largest system solved with the dense LU.
pub const DENSE_MAX: usize = 96;
/// Dense path: largest change (relative to the largest entry) for which the factors are kept.
pub const REUSE_TOLERANCE: f64 = 1e-12;

/// The assembled matrix and its factors (dense or sparse, module docs).
#[derive(Default)]
pub struct SparseSystem {
    /// Dense path: the matrix being assembled (row-major), its LU factors, the pivots, and
    /// whether `factors` belong to a matrix equal to `dense`.
    dense: Vec<f64>,
    factors: Vec<f64>,
    dense_copy: Vec<f64>,
    /// Largest |entry| of `dense_copy` (the reuse test's scale).
    dense_scale: f64,
    piv: Vec<usize>,
    dense_valid: bool,
    y: Vec<f64>,
    n: usize,
    /// Sparse path: the fixed compressed-column structure (sorted rows per column), the values
    /// being assembled, the symbolic factorization, the values the current factors belong to.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    symbolic: Option<SymbolicLu<usize>>,
    factored_values: Vec<f64>,
    lu: Option<Lu<usize, f64>>,
    /// The first entry written outside the pattern since [`SparseSystem::begin`] (a bug in a
    /// contributor's pattern; the next solve reports it).
    outside: Option<(usize, usize)>,
}

impl SparseSystem {
    /// Fixes the structure of the n × n matrix: `entries` (duplicates allowed) and the whole
    /// diagonal. For n > [`DENSE_MAX`] this builds the compressed columns and the symbolic
    /// factorization once; the dense path needs no structure.
    pub fn set_pattern(&mut self, n: usize, entries: &[(usize, usize)]) -> Result<(), SolverError> {
        self.n = n;
        self.lu = None;
        self.symbolic = None;
        self.dense_valid = false;
        self.col_ptr.clear();
        self.row_idx.clear();
        if n <= DENSE_MAX {
            return Ok(());
        }
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(r, c) in entries {
            if r >= n || c >= n {
                return Err(SolverError::Input(format!(
                    "matrix pattern entry ({r}, {c}) outside the {n} × {n} system"
                )));
            }
            cols[c].push(r);
        }
        for (c, rows) in cols.iter_mut().enumerate() {
            rows.push(c);
            rows.sort_unstable();
            rows.dedup();
        }
        self.col_ptr.push(0);
        for rows in &cols {
            self.row_idx.extend_from_slice(rows);
            self.col_ptr.push(self.row_idx.len());
        }
        self.values = vec![0.0; self.row_idx.len()];
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        self.symbolic =
            Some(SymbolicLu::try_new(sym).map_err(|e| {
                SolverError::Input(format!("symbolic LU of the system matrix: {e:?}"))
            })?);
        Ok(())
    }

    /// Starts a new assembly of the n × n matrix (keeps the structure, allocations and factors).
    /// A size other than the pattern's is taken as a new dense system (n ≤ [`DENSE_MAX`]) or
    /// needs [`SparseSystem::set_pattern`] first.
    pub fn begin(&mut self, n: usize) {
        if n != self.n {
            self.n = n;
            self.lu = None;
            self.symbolic = None;
            self.col_ptr.clear();
            self.row_idx.clear();
            self.dense_valid = false;
        }
        self.outside = None;
        if n <= DENSE_MAX {
            self.dense.clear();
            self.dense.resize(n * n, 0.0);
        } else {
            self.values.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    /// Adds `v` at (r, c); duplicates are summed.
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        if v != 0.0 {
            if self.n <= DENSE_MAX {
                self.dense[r * self.n + c] += v;
            } else {
                self.add_sparse(r, c, v);
            }
        }
    }

    /// Replaces row r of the assembled matrix by the identity row (1 on the diagonal): the
    /// unknown r is held (a static solve with bodies held in place).
    pub fn set_identity_row(&mut self, r: usize) {
        let n = self.n;
        if n <= DENSE_MAX {
            self.dense[r * n..(r + 1) * n]
                .iter_mut()
                .for_each(|x| *x = 0.0);
            self.dense[r * n + r] = 1.0;
        } else {
            for c in 0..n {
                let (lo, hi) = (self.col_ptr[c], self.col_ptr[c + 1]);
                if let Ok(k) = self.row_idx[lo..hi].binary_search(&r) {
                    self.values[lo + k] = if c == r { 1.0 } else { 0.0 };
                }
            }
        }
    }

    /// Whether x solves the assembled system A x = b to working accuracy:
    /// ‖A x − b‖∞ ≤ 1e-8 (‖A‖∞ ‖x‖∞ + ‖b‖∞). A numerically singular matrix (a free direction
    /// without stiffness in a static solve) gives finite garbage from the LU; this tells.
    pub fn solution_is_accurate(&self, x: &[f64], b: &[f64]) -> bool {
        let n = self.n;
        let mut ax = vec![0.0; n];
        let mut anorm = 0.0f64;
        if n <= DENSE_MAX {
            for r in 0..n {
                let row = &self.dense[r * n..(r + 1) * n];
                ax[r] = row.iter().zip(x).map(|(a, b)| a * b).sum();
                anorm = anorm.max(row.iter().map(|a| a.abs()).sum());
            }
        } else {
            let mut rowsum = vec![0.0f64; n];
            for c in 0..n {
                for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                    let r = self.row_idx[k];
                    ax[r] += self.values[k] * x[c];
                    rowsum[r] += self.values[k].abs();
                }
            }
            anorm = rowsum.iter().fold(0.0f64, |m, v| m.max(*v));
        }
        let xn = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let bn = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let res = ax
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        res.is_finite() && res <= 1e-8 * (anorm * xn + bn)
    }

    /// The sparse path of [`SparseSystem::add`]: a binary search among column c's rows.
    fn add_sparse(&mut self, r: usize, c: usize, v: f64) {
        if c + 1 < self.col_ptr.len() {
            let (lo, hi) = (self.col_ptr[c], self.col_ptr[c + 1]);
            if let Ok(k) = self.row_idx[lo..hi].binary_search(&r) {
                self.values[lo + k] += v;
                return;
            }
        }
        self.outside.get_or_insert((r, c));
    }

    /// Solves A x = b in place (b ← x) with the factors of the last [`SparseSystem::solve`],
    /// whatever has been assembled since: the frozen-Jacobian Newton iteration. False (b
    /// unchanged) when there are no factors to use.
    pub fn solve_with_last_factors(&mut self, b: &mut [f64]) -> Result<bool, SolverError> {
        let n = self.n;
        if n <= DENSE_MAX {
            if !self.dense_valid || self.factors.len() != n * n {
                return Ok(false);
            }
            self.substitute_dense(b)?;
            return Ok(true);
        }
        match &self.lu {
            Some(lu) => {
                lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(b, n, 1));
                if b.iter().any(|x| !x.is_finite()) {
                    return Err(SolverError::singular());
                }
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Factors the matrix and solves A x = b in place (b ← x).
    pub fn solve(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let n = self.n;
        if n <= DENSE_MAX {
            return self.solve_dense(b);
        }
        if let Some((r, c)) = self.outside {
            return Err(SolverError::Input(format!(
                "matrix entry ({r}, {c}) written outside the structural pattern (a \
                 contributor's pattern is incomplete)"
            )));
        }
        let Some(sym) = self.symbolic.clone() else {
            return Err(SolverError::Input(format!(
                "the {n} × {n} system has no structural pattern (set_pattern)"
            )));
        };
        let same_values = self.lu.is_some()
            && self.factored_values.len() == self.values.len()
            && self
                .factored_values
                .iter()
                .zip(&self.values)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if !same_values {
            self.lu = None;
            let symref =
                SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
            let mat = SparseColMatRef::new(symref, &self.values);
            let lu = Lu::try_new_with_symbolic(sym, mat).map_err(|_| SolverError::singular())?;
            self.factored_values.clear();
            self.factored_values.extend_from_slice(&self.values);
            self.lu = Some(lu);
        }
        let lu = self.lu.as_ref().expect("factors");
        lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(b, n, 1));
        if b.iter().any(|x| !x.is_finite()) {
            return Err(SolverError::singular());
        }
        Ok(())
    }
}

impl Sink for SparseSystem {
    #[inline]
    fn add(&mut self, r: usize, c: usize, v: f64) {
        SparseSystem::add(self, r, c, v)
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
        if self.n <= DENSE_MAX {
            let n = self.n;
            for i in 0..rows {
                let dst = &mut self.dense[(r0 + i) * n + c0..][..cols];
                for (d, &x) in dst.iter_mut().zip(&b[i * stride..i * stride + cols]) {
                    let v = scale * x;
                    if v != 0.0 {
                        *d += v;
                    }
                }
            }
        } else {
            // column by column: one binary search for the block's first row, then its rows are
            // the consecutive slots after it (each slot still takes its one addition of this
            // call, so the sums are those of entry-by-entry adds); a row missing from the
            // pattern falls back to the search (and is reported)
            for j in 0..cols {
                let c = c0 + j;
                if c + 1 >= self.col_ptr.len() {
                    for i in 0..rows {
                        let v = scale * b[i * stride + j];
                        if v != 0.0 {
                            self.add_sparse(r0 + i, c, v);
                        }
                    }
                    continue;
                }
                let (lo, hi) = (self.col_ptr[c], self.col_ptr[c + 1]);
                let start = lo + self.row_idx[lo..hi].partition_point(|&r| r < r0);
                for i in 0..rows {
                    let v = scale * b[i * stride + j];
                    if v == 0.0 {
                        continue;
                    }
                    let k = start + i;
                    if k < hi && self.row_idx[k] == r0 + i {
                        self.values[k] += v;
                    } else {
                        self.add_sparse(r0 + i, c, v);
                    }
                }
            }
        }
    }
}

impl SparseSystem {
    /// The dense path (see the module docs).
    fn solve_dense(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let n = self.n;
        let reuse = self.dense_valid && self.dense_copy.len() == n * n && {
            let tol = REUSE_TOLERANCE * self.dense_scale;
            self.dense_copy
                .iter()
                .zip(&self.dense)
                .all(|(a, b)| (a - b).abs() <= tol)
        };
        if !reuse {
            self.dense_valid = false;
            self.factors.clear();
            self.factors.extend_from_slice(&self.dense);
            self.dense_copy.clear();
            self.dense_copy.extend_from_slice(&self.dense);
            let scale = self.dense_copy.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            self.dense_scale = scale;
            self.piv.clear();
            self.piv.extend(0..n);
            if !factor_dense(&mut self.factors, &mut self.piv, n, scale) {
                return Err(SolverError::singular());
            }
            self.dense_valid = true;
        }
        self.substitute_dense(b)
    }

    /// y = P b, then L y = y (unit lower), U x = y with the current dense factors.
    fn substitute_dense(&mut self, b: &mut [f64]) -> Result<(), SolverError> {
        let n = self.n;
        self.y.clear();
        self.y.extend(self.piv.iter().map(|&p| b[p]));
        substitute(&self.factors, &mut self.y, n);
        b[..n].copy_from_slice(&self.y[..n]);
        if b.iter().any(|x| !x.is_finite()) {
            return Err(SolverError::singular());
        }
        Ok(())
    }
}

/// LU with partial pivoting of the row-major n×n `a` in place (module docs); `piv` starts as
/// 0..n and ends as the row order. False when a pivot is ≤ 1e-300·max(scale, 1) (singular).
/// On x86-64 CPUs with AVX2 (detected at run time) the same loops are compiled for 4-wide
/// vectors: the same IEEE operations per element (no fused multiply-add), so the factors are
/// bit-identical on every machine — only faster (the 22×22 RM3 system is factored every step).
pub(crate) fn factor_dense(a: &mut [f64], piv: &mut [usize], n: usize, scale: f64) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `factor_dense_avx2`'s only precondition is AVX2 support (its body is
            // safe, bounds-checked code), and the CPU has it (checked just above).
            return unsafe { factor_dense_avx2(a, piv, n, scale) };
        }
    }
    factor_dense_body(a, piv, n, scale)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn factor_dense_avx2(a: &mut [f64], piv: &mut [usize], n: usize, scale: f64) -> bool {
    factor_dense_body(a, piv, n, scale)
}

#[inline(always)]
fn factor_dense_body(a: &mut [f64], piv: &mut [usize], n: usize, scale: f64) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 1e-300 * scale.max(1.0)) {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            piv.swap(k, p);
        }
        let akk = a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] / akk;
            if l == 0.0 {
                continue;
            }
            a[i * n + k] = l;
            let (top, bottom) = a.split_at_mut(i * n);
            let rk = &top[k * n + k + 1..k * n + n];
            let ri = &mut bottom[k + 1..n];
            for (x, y) in ri.iter_mut().zip(rk) {
                *x -= l * y;
            }
        }
    }
    true
}

/// Forward (unit lower L) and back (U) substitution of `y` in place with the packed factors `a`;
/// AVX2 dispatch as in [`factor_dense`] (bit-identical results).
pub(crate) fn substitute(a: &[f64], y: &mut [f64], n: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `substitute_avx2`'s only precondition is AVX2 support (its body is
            // safe, bounds-checked code), and the CPU has it (checked just above).
            return unsafe { substitute_avx2(a, y, n) };
        }
    }
    substitute_body(a, y, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn substitute_avx2(a: &[f64], y: &mut [f64], n: usize) {
    substitute_body(a, y, n)
}

#[inline(always)]
fn substitute_body(a: &[f64], y: &mut [f64], n: usize) {
    for i in 0..n {
        let (done, rest) = y.split_at_mut(i);
        rest[0] -= row_dot(&a[i * n..i * n + i], done);
    }
    for i in (0..n).rev() {
        let (head, solved) = y.split_at_mut(i + 1);
        head[i] = (head[i] - row_dot(&a[i * n + i + 1..(i + 1) * n], solved)) / a[i * n + i];
    }
}

/// Σ a_k b_k of one factor row with four running sums (the substitutions' inner loop; short
/// rows, so no wider blocking).
#[inline(always)]
fn row_dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        t += x * y;
    }
    t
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

    /// The dense path (n ≤ DENSE_MAX) and the sparse LU give the same solution of a random
    /// saddle-point system [[H, Gᵀ], [G, 0]] (zero diagonal block: pivoting needed), to 1e-12
    /// relative, including after a reuse of the factors; a singular matrix is an error.
    #[test]
    fn test_linsolve_dense_equals_sparse() {
        let (nh, m) = (30usize, 8usize);
        let n = nh + m;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut ent = Vec::new();
        for i in 0..nh {
            ent.push((i, i, 10.0 + rnd()));
            for j in 0..nh {
                if (i + 2 * j) % 7 == 0 && i != j {
                    ent.push((i, j, rnd()));
                }
            }
        }
        for r in 0..m {
            for c in 0..nh {
                if (r + c) % 5 == 0 {
                    let v = rnd();
                    ent.push((nh + r, c, v));
                    ent.push((c, nh + r, v));
                }
            }
        }
        let b0: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let mut dense = SparseSystem::default();
        let mut xs = Vec::new();
        for _ in 0..2 {
            dense.begin(n);
            for &(r, c, v) in &ent {
                dense.add(r, c, v);
            }
            let mut x = b0.clone();
            dense.solve(&mut x).unwrap();
            xs.push(x);
        }
        assert_eq!(xs[0], xs[1], "reused factors give the same solution");
        // sparse reference: the same matrix padded beyond DENSE_MAX with an identity block
        let big = DENSE_MAX + 1;
        let mut sparse = SparseSystem::default();
        let mut pattern: Vec<(usize, usize)> = ent.iter().map(|&(r, c, _)| (r, c)).collect();
        pattern.extend((n..n + big).map(|k| (k, k)));
        sparse.set_pattern(n + big, &pattern).unwrap();
        sparse.begin(n + big);
        for &(r, c, v) in &ent {
            sparse.add(r, c, v);
        }
        for k in n..n + big {
            sparse.add(k, k, 1.0);
        }
        let mut xb: Vec<f64> = b0
            .iter()
            .copied()
            .chain(std::iter::repeat_n(0.0, big))
            .collect();
        sparse.solve(&mut xb).unwrap();
        let scale = xb.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            assert!(
                (xs[0][i] - xb[i]).abs() <= 1e-12 * scale,
                "x[{i}]: dense {} sparse {}",
                xs[0][i],
                xb[i]
            );
        }
        let mut s = SparseSystem::default();
        s.begin(2);
        s.add(0, 0, 1.0);
        s.add(1, 0, 1.0);
        assert!(s.solve(&mut [1.0, 2.0]).is_err(), "singular");
    }

    /// The sparse path keeps the structure given at set-up: entries that are zero in one
    /// assembly stay in it (the factorization is numeric only, same solution as with the entry
    /// absent), the diagonal is always there, and a write outside the structure is an error
    /// naming the entry, not a silently wrong matrix.
    #[test]
    fn test_linsolve_fixed_pattern() {
        let n = DENSE_MAX + 4;
        let mut s = SparseSystem::default();
        let pattern: Vec<(usize, usize)> =
            (0..n - 1).flat_map(|i| [(i, i + 1), (i + 1, i)]).collect();
        s.set_pattern(n, &pattern).unwrap();
        for round in 0..3 {
            s.begin(n);
            for i in 0..n {
                s.add(i, i, 4.0 + i as f64);
                if i + 1 < n && round != 1 {
                    s.add(i, i + 1, -1.0);
                    s.add(i + 1, i, -1.0);
                }
            }
            let mut b: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64).collect();
            let b0 = b.clone();
            s.solve(&mut b).unwrap();
            for i in 0..n {
                let off = if round != 1 {
                    (if i > 0 { -b[i - 1] } else { 0.0 })
                        + (if i + 1 < n { -b[i + 1] } else { 0.0 })
                } else {
                    0.0
                };
                let r = (4.0 + i as f64) * b[i] + off - b0[i];
                assert!(r.abs() < 1e-12, "round {round} row {i}: residual {r}");
            }
        }
        s.begin(n);
        s.add(0, 5, 1.0);
        let e = s.solve(&mut vec![0.0; n]).unwrap_err();
        assert!(
            e.to_string()
                .contains("(0, 5) written outside the structural pattern"),
            "{e}"
        );
        assert!(SparseSystem::default().set_pattern(n, &[(n, 0)]).is_err());
    }

    /// The dispatched (AVX2 where available) and the portable LU and substitutions give the same
    /// bits on random systems of 1..40 unknowns, and solve them (residual at round-off).
    #[test]
    fn test_linsolve_dense_paths_bit_identical() {
        let mut state: u64 = 7;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 1..40 {
            let a0: Vec<f64> = (0..n * n)
                .map(|k| rnd() + if k % (n + 1) == 0 { 0.1 } else { 0.0 })
                .collect();
            let b0: Vec<f64> = (0..n).map(|_| rnd()).collect();
            let (mut a1, mut a2) = (a0.clone(), a0.clone());
            let (mut p1, mut p2): (Vec<usize>, Vec<usize>) = ((0..n).collect(), (0..n).collect());
            assert!(factor_dense(&mut a1, &mut p1, n, 1.0));
            assert!(factor_dense_body(&mut a2, &mut p2, n, 1.0));
            assert_eq!(p1, p2);
            assert!(
                a1.iter().zip(&a2).all(|(x, y)| x.to_bits() == y.to_bits()),
                "n = {n}: factors differ"
            );
            let mut y1: Vec<f64> = p1.iter().map(|&p| b0[p]).collect();
            let mut y2 = y1.clone();
            substitute(&a1, &mut y1, n);
            substitute_body(&a2, &mut y2, n);
            assert!(
                y1.iter().zip(&y2).all(|(x, y)| x.to_bits() == y.to_bits()),
                "n = {n}: solutions differ"
            );
            let worst = (0..n)
                .map(|r| ((0..n).map(|c| a0[r * n + c] * y1[c]).sum::<f64>() - b0[r]).abs())
                .fold(0.0, f64::max);
            let size = y1.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            assert!(worst <= 1e-10 * size, "n = {n}: residual {worst}");
        }
    }
}
