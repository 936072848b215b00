//! Radiation memory force by a state-space (modal) realization of the impulse response.
//!
//! Each non-negligible kernel K_ij(t) is fitted by a sum of damped exponentials (Prony's form,
//! poles from the eigenvalues of an ERA / Hankel-SVD realization of the sampled kernel):
//!
//!   K_ij(t) ≈ Σ_k Re{c_k e^{p_k t}},   Re p_k < 0,
//!
//! so that the convolution of eq. 10 becomes, exactly for the fitted kernel,
//!
//!   F_i(t) = −Σ_j Σ_k Re{c_k x_k(t)},   ẋ_k = p_k x_k + q̇_j(t)
//!
//! — no truncation at T_irf, and O(order) work per step instead of O(M). Time discretization:
//! with q̇ linear between the committed point (t_c, u0) and now (t, u1), h = t − t_c, the update
//! is exact for any (variable) h:
//!   x(t) = e^{ph} x(t_c) + u0 I0 + (u1 − u0)/h · I1,
//!   I0 = (e^{ph} − 1)/p,  I1 = (e^{ph} − 1 − ph)/p²  (series for |ph| < 1e-4).
//! Evaluation: x(t) is affine in the current velocity, so the force at a pending time is
//!   F_i(t) = f0_i − Σ_k Re{c_k I1/h} u1_j,
//!   f0_i = −Σ_k Re{c_k (e^{ph} x(t_c) + (I0 − I1/h) u0)},
//! computed once per (committed state, h) and cached: the Newton iterations and repeated FMU Gets
//! at one t then cost one term per coupled dof pair, not one per mode.
//! Order selection: the smallest ERA order from 2 up to [`MAX_ORDER`] whose fit reaches
//! R² ≥ [`R2_TARGET`] = 0.9999 on the sampled kernel (far stricter than WEC-Sim's default 0.95),
//! or — for kernels too small for R² to be meaningful (cross couplings, the yaw of an
//! axisymmetric body) — an RMS residual below [`ABS_TOLERANCE`]·√(S_i S_j), S_i = max|K_ii|
//! floored at 1 % of the largest diagonal peak of the same dof kind (translation or rotation;
//! see `kind_scales`); residues by linear least squares on all samples;
//! unstable poles are discarded. The order reported counts real states (2 per complex pair).
//! A kernel that no order up to [`MAX_ORDER`] fits to that criterion is not approximated more
//! loosely: [`fit_partition`] lists it as [`Unfitted`] and the model convolves it exactly
//! (`HydroModel`'s hybrid). In a single body every kernel fits; in a WEC array the body-to-body
//! kernels are delayed, dispersive wave trains (frequency ω arrives at t ≈ 2ωd/g over a spacing
//! d in deep water) that a few damped exponentials cannot follow — 32 of the 96 fitted-or-not
//! kernels of the 2 × 1 sphere array (30 m), 1745 of 2708 of the 3 × 3.

use crate::bem::irf::RadiationIrf;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Fit quality required of every kernel: R² ≥ 0.9999 — or, for a kernel too small for R² to
/// mean anything, an RMS residual below [`ABS_TOLERANCE`] of the geometric mean of the two dofs'
/// scales (their diagonal kernels' peaks, floored at [`SCALE_FLOOR`] of their kind's largest).
pub const R2_TARGET: f64 = 0.9999;
/// Absolute criterion for small kernels (see [`R2_TARGET`]).
pub const ABS_TOLERANCE: f64 = 1e-3;
/// Largest number of real states tried per kernel.
pub const MAX_ORDER: usize = 24;
/// Hankel matrix size used by ERA (samples are decimated to about 2 × this many).
const HANKEL: usize = 80;

/// The fit of one kernel K_ij.
#[derive(Clone, Debug)]
pub struct KernelFit {
    /// Force dof i of K_ij (0-based over the 6N dof; 0 from the single-kernel fits).
    pub i: usize,
    /// Motion dof j of K_ij (0-based over the 6N dof; 0 from the single-kernel fits).
    pub j: usize,
    /// Number of real states (2 per complex pole pair, 1 per real pole).
    pub order: usize,
    /// Coefficient of determination of the fit on the sampled kernel.
    pub r2: f64,
    /// Poles p_k (1/s; one per complex pair, Im p ≥ 0, Re p < 0).
    pub poles: Vec<Complex64>,
    /// Residues c_k, one per pole, in the unit of K_ij (force or moment per displacement: N/m,
    /// N/rad, N or N·m/rad), so that K_ij(t) ≈ Σ_k Re{c_k e^{p_k t}} ([`KernelFit::eval`]).
    pub residues: Vec<Complex64>,
}

impl KernelFit {
    /// The fitted kernel at t.
    pub fn eval(&self, t: f64) -> f64 {
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(p, c)| (c * (p * t).exp()).re)
            .sum()
    }
}

/// Share of the per-kind kernel scale below which a dof's own diagonal kernel is not used as
/// its scale (see `kind_scales`).
pub const SCALE_FLOOR: f64 = 1e-2;

/// Scale S_i of dof i for the absolute criterion: its own diagonal kernel's peak max|K_ii|, but
/// at least [`SCALE_FLOOR`] = 1 % of the largest diagonal peak of the same kind (translation,
/// dof 1–3 of a body, or rotation, dof 4–6) over all bodies. Kernels of one kind share their
/// unit; a dof whose radiation is below 1 % of its kind's (the yaw of an axisymmetric body,
/// numerical noise around zero) is measured against that 1 %, not against its own noise.
fn kind_scales(diag: &[f64]) -> Vec<f64> {
    let kind = |i: usize| (i % 6) / 3;
    let mut s = [0.0f64; 2];
    for (i, d) in diag.iter().enumerate() {
        s[kind(i)] = s[kind(i)].max(*d);
    }
    (0..diag.len())
        .map(|i| diag[i].max(SCALE_FLOOR * s[kind(i)]))
        .collect()
}

/// Fits every non-negligible kernel of `irf` (same negligibility test as the convolution:
/// max|K_ij| ≤ 1e-12·√(max|K_ii|·max|K_jj|) is skipped). A kernel is accepted at R² ≥
/// [`R2_TARGET`], or when its RMS residual is ≤ [`ABS_TOLERANCE`]·√(S_i S_j) with S the
/// per-kind scale of `kind_scales` (module docs). Errors list every kernel that reaches neither
/// within [`MAX_ORDER`] states.
pub fn fit_all(irf: &RadiationIrf, n: usize) -> Result<Vec<KernelFit>, String> {
    let part = fit_partition(irf, n);
    if !part.unfitted.is_empty() {
        return Err(format!(
            "radiation kernels that cannot be fitted ({} of them): {}; \
             use radiation = \"convolution\"",
            part.unfitted.len(),
            part.unfitted
                .iter()
                .map(|u| format!("K[{},{}]: {}", u.i + 1, u.j + 1, u.reason))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    Ok(part.fits)
}

/// A kernel the state space cannot represent to its criterion, left to the convolution.
#[derive(Clone, Debug)]
pub struct Unfitted {
    /// Force dof i of K_ij (0-based over the 6N dof).
    pub i: usize,
    /// Motion dof j of K_ij (0-based over the 6N dof).
    pub j: usize,
    /// Why: the best fit's R² and RMS residual against the bounds.
    pub reason: String,
}

/// The kernels split into those the state space represents ([`KernelFit`], order 0 for the
/// negligible ones) and those it cannot ([`Unfitted`]), which a hybrid model convolves.
#[derive(Clone, Debug, Default)]
pub struct Partition {
    /// The fitted kernels, row-major in (i, j).
    pub fits: Vec<KernelFit>,
    /// The kernels no order up to [`MAX_ORDER`] fits, row-major in (i, j).
    pub unfitted: Vec<Unfitted>,
}

/// How much further than the criteria a screened kernel must stay to be left unfitted
/// without the full search (see `hopeless`).
const SCREEN_MARGIN: f64 = 2.0;

/// Samples kept by the screening fit of `hopeless` (about 2 × [`HANKEL`] + 1, the samples ERA
/// itself uses).
const SCREEN_SAMPLES: usize = 2 * HANKEL + 1;

/// A kernel whose screening fit — the ERA order search at every other order (2, 4, …, 24) on
/// every `stride`-th sample only (the samples the Hankel matrix is built from), residues by
/// least squares on those — stays [`SCREEN_MARGIN`]× further from both criteria than they
/// allow: best R² < 1 − 2·(1 − [`R2_TARGET`]) and RMS residual > 2·`abs_rms` at every order
/// tried. Such a kernel is left to the convolution without the full search, which on the 3 × 3
/// sphere array took 55 s for its 1745 unfittable kernels. The screen decides cost, never
/// accuracy: a kernel it sends to the convolution is convolved exactly. That it loses no
/// kernel the full search would fit is checked on the project's array files
/// (`test_screen_keeps_every_fittable_kernel`): their fits are those of the full search.
fn hopeless(t: &[f64], y: &[f64], abs_rms: f64) -> bool {
    let stride = (t.len() / SCREEN_SAMPLES).max(1);
    if stride < 4 {
        return false; // short kernels: the full search is cheap
    }
    let ts: Vec<f64> = t.iter().step_by(stride).copied().collect();
    let ys: Vec<f64> = y.iter().step_by(stride).copied().collect();
    let screen_r2 = 1.0 - SCREEN_MARGIN * (1.0 - R2_TARGET);
    // the screen's own RMS bound is the full one's, SCREEN_MARGIN× wider
    search(&ts, &ys, screen_r2, SCREEN_MARGIN * abs_rms, 1).is_err()
}

/// [`fit_all`] without the error: every non-negligible kernel either fitted or listed as
/// [`Unfitted`] (after the screen of `hopeless` or the full order search).
pub fn fit_partition(irf: &RadiationIrf, n: usize) -> Partition {
    let m = irf.t.len();
    let peak = |i: usize, j: usize| (0..m).map(|s| irf.k[[s, i, j]].abs()).fold(0.0, f64::max);
    let diag: Vec<f64> = (0..n).map(|i| peak(i, i)).collect();
    let scale = kind_scales(&diag);
    let mut part = Partition::default();
    for i in 0..n {
        for j in 0..n {
            let p = peak(i, j);
            if p == 0.0 || p <= 1e-12 * (diag[i] * diag[j]).sqrt() {
                continue;
            }
            let y: Vec<f64> = (0..m).map(|s| irf.k[[s, i, j]]).collect();
            let abs = ABS_TOLERANCE * (scale[i] * scale[j]).sqrt();
            // below the bound as a whole: zero states, as `fit_kernel_with` finds after its
            // Hankel SVD (2 of 3 kernels of the 3 × 3 array)
            let rms_y = (y.iter().map(|v| v * v).sum::<f64>() / m as f64).sqrt();
            if rms_y <= abs {
                part.fits.push(KernelFit {
                    i,
                    j,
                    order: 0,
                    r2: 0.0,
                    poles: Vec::new(),
                    residues: Vec::new(),
                });
                continue;
            }
            if hopeless(&irf.t, &y, abs) {
                part.unfitted.push(Unfitted {
                    i,
                    j,
                    reason: format!(
                        "a fit on every {}th sample stays below R² = {:.4} and above an RMS \
                         residual of {:.3e} at every order up to {MAX_ORDER}",
                        (m / SCREEN_SAMPLES).max(1),
                        1.0 - SCREEN_MARGIN * (1.0 - R2_TARGET),
                        SCREEN_MARGIN * abs
                    ),
                });
                continue;
            }
            match fit_kernel_with(&irf.t, &y, R2_TARGET, abs) {
                Ok(fit) => part.fits.push(KernelFit { i, j, ..fit }),
                Err(reason) => part.unfitted.push(Unfitted { i, j, reason }),
            }
        }
    }
    part
}

/// Fits one sampled kernel y(t) (t uniform from 0) to R² ≥ [`R2_TARGET`].
pub fn fit_kernel(t: &[f64], y: &[f64]) -> Result<KernelFit, String> {
    fit_kernel_to(t, y, R2_TARGET)
}

/// Fits one sampled kernel with the smallest order that reaches R² ≥ `target`.
pub fn fit_kernel_to(t: &[f64], y: &[f64], target: f64) -> Result<KernelFit, String> {
    fit_kernel_with(t, y, target, 0.0)
}

/// Fits one sampled kernel with the smallest order that reaches R² ≥ `target` or an RMS
/// residual ≤ `abs_rms`.
pub fn fit_kernel_with(
    t: &[f64],
    y: &[f64],
    target: f64,
    abs_rms: f64,
) -> Result<KernelFit, String> {
    search(t, y, target, abs_rms, 1)
}

/// [`fit_kernel_with`] trying the ERA orders 2, 2 + `order_step`, … up to [`MAX_ORDER`].
fn search(
    t: &[f64],
    y: &[f64],
    target: f64,
    abs_rms: f64,
    order_step: usize,
) -> Result<KernelFit, String> {
    let m = t.len();
    let dt = t[1] - t[0];
    let stride = (m / (2 * HANKEL + 1)).max(1);
    let ys: Vec<f64> = y.iter().step_by(stride).copied().collect();
    let dts = dt * stride as f64;
    let rows = (ys.len() - 1) / 2;
    let h0 = DMatrix::from_fn(rows, rows, |r, c| ys[r + c]);
    let h1 = DMatrix::from_fn(rows, rows, |r, c| ys[r + c + 1]);
    let svd = accurate_svd(h0);
    let u = svd.u.as_ref().ok_or("SVD failed")?;
    let vt = svd.v_t.as_ref().ok_or("SVD failed")?;
    let sv = &svd.singular_values;
    let ss: f64 = y.iter().map(|v| v * v).sum::<f64>() - y.iter().sum::<f64>().powi(2) / m as f64;
    // a kernel whose whole RMS is below the absolute tolerance is represented by zero states
    // (reported with order 0, never silently dropped)
    let rms_y = (y.iter().map(|v| v * v).sum::<f64>() / m as f64).sqrt();
    if abs_rms > 0.0 && rms_y <= abs_rms {
        return Ok(KernelFit {
            i: 0,
            j: 0,
            order: 0,
            r2: 0.0,
            poles: Vec::new(),
            residues: Vec::new(),
        });
    }
    let mut best: Option<KernelFit> = None;
    for r in (2..=MAX_ORDER.min(rows)).step_by(order_step) {
        if sv[r - 1] <= 1e-14 * sv[0] {
            break;
        }
        let poles = era_poles(u, vt, sv, &h1, r, dts);
        if poles.is_empty() {
            continue;
        }
        let Some((residues, r2)) = residues_ls(t, y, &poles, ss) else {
            continue;
        };
        let rms = ((1.0 - r2).max(0.0) * ss / m as f64).sqrt();
        let order = poles.iter().map(|p| if p.im == 0.0 { 1 } else { 2 }).sum();
        let cand = KernelFit {
            i: 0,
            j: 0,
            order,
            r2,
            poles,
            residues,
        };
        let better = best.as_ref().is_none_or(|b| cand.r2 > b.r2);
        if better {
            best = Some(cand);
        }
        if best.as_ref().is_some_and(|b| b.r2 >= target) || (better && rms <= abs_rms) {
            break;
        }
    }
    let ok =
        |b: &KernelFit| b.r2 >= target || ((1.0 - b.r2).max(0.0) * ss / m as f64).sqrt() <= abs_rms;
    match best {
        Some(b) if ok(&b) => Ok(b),
        Some(b) => Err(format!(
            "best fit reaches R² = {:.4} < {target} with {} states \
             (RMS residual {:.3e} > {abs_rms:.3e})",
            b.r2,
            b.order,
            ((1.0 - b.r2).max(0.0) * ss / m as f64).sqrt()
        )),
        None => Err("no stable realization found".into()),
    }
}

/// The stable poles p_k (rad/s; one per complex pair, Im p ≥ 0) of the order-`r` ERA realization
/// from the SVD (`u`, `vt`, `sv`) of the Hankel matrix H0 and the shifted Hankel matrix `h1` of
/// the kernel sampled every `dts` s: the eigenvalues z of A_d, p = ln z / dts.
fn era_poles(
    u: &DMatrix<f64>,
    vt: &DMatrix<f64>,
    sv: &DVector<f64>,
    h1: &DMatrix<f64>,
    r: usize,
    dts: f64,
) -> Vec<Complex64> {
    // ERA: A_d = S^{-1/2} Uᵀ H1 V S^{-1/2}
    let ur = u.columns(0, r);
    let vr = vt.rows(0, r).transpose();
    let sinv = DMatrix::from_diagonal(&DVector::from_iterator(
        r,
        (0..r).map(|k| 1.0 / sv[k].sqrt()),
    ));
    let ad = &sinv * ur.transpose() * h1 * vr * &sinv;
    let eig = ad.complex_eigenvalues();
    let mut poles: Vec<Complex64> = Vec::new();
    for z in eig.iter() {
        let z = Complex64::new(z.re, z.im);
        if z.norm() < 1e-12 || z.im < -1e-12 {
            continue; // keep one of each conjugate pair
        }
        let p = z.ln() / dts;
        if p.re >= 0.0 || !p.re.is_finite() {
            continue; // unstable or non-physical
        }
        let p = if p.im.abs() < 1e-12 {
            Complex64::new(p.re, 0.0)
        } else {
            p
        };
        poles.push(p);
    }
    poles
}

/// SVD converged to round-off. nalgebra's default stopping test (off-diagonal ≤ f64::EPSILON
/// relative) can stop early: on the 83×83 rank-2 Hankel matrix of 3e^{−0.4t}cos(1.3t) sampled
/// at 0.09 s, U Σ Vᵀ then misses H by 7 % (Frobenius), the ERA poles by 10 % and R² stays at
/// 0.998 with the exact order. Iterating until the off-diagonal is 1e-20 relative (it converges
/// quadratically, so this costs a few sweeps more) reconstructs H to 1e-15; should that ever not
/// converge within the iteration cap, the default test is used.
fn accurate_svd(m: DMatrix<f64>) -> nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn> {
    let cap = 200 * m.nrows().max(m.ncols()).max(1);
    match nalgebra::SVD::try_new(m.clone(), true, true, 1e-20, cap) {
        Some(svd) => svd,
        None => m.svd(true, true),
    }
}

/// Least-squares residues for fixed poles: basis e^{σt}cos(ωt), e^{σt}sin(ωt) per complex pole
/// (c = a − i b), e^{σt} per real pole. Returns the residues and R².
fn residues_ls(
    t: &[f64],
    y: &[f64],
    poles: &[Complex64],
    ss: f64,
) -> Option<(Vec<Complex64>, f64)> {
    let ncol: usize = poles.iter().map(|p| if p.im == 0.0 { 1 } else { 2 }).sum();
    let m = t.len();
    // one e^{p t} per (pole, sample), written into its one or two columns
    let mut a = DMatrix::zeros(m, ncol);
    let mut col = 0;
    for p in poles {
        for (r, &tr) in t.iter().enumerate() {
            let e = (p * tr).exp();
            a[(r, col)] = e.re;
            if p.im != 0.0 {
                a[(r, col + 1)] = e.im;
            }
        }
        col += if p.im == 0.0 { 1 } else { 2 };
    }
    let b = DVector::from_column_slice(y);
    let x = accurate_svd(a.clone()).solve(&b, 1e-12).ok()?;
    let res = &a * &x - &b;
    let r2 = 1.0 - res.norm_squared() / ss.max(f64::MIN_POSITIVE);
    let mut out = Vec::with_capacity(poles.len());
    let mut col = 0;
    for p in poles {
        if p.im == 0.0 {
            out.push(Complex64::new(x[col], 0.0));
            col += 1;
        } else {
            out.push(Complex64::new(x[col], -x[col + 1]));
            col += 2;
        }
    }
    Some((out, r2))
}

/// exp(ph), I0 = ∫₀^h e^{p(h−s)} ds, I1 = ∫₀^h s e^{p(h−s)} ds.
#[inline]
fn step_integrals(p: Complex64, h: f64) -> (Complex64, Complex64, Complex64) {
    let z = p * h;
    let e = z.exp();
    if z.norm() < 1e-4 {
        let i0 = h * (1.0 + z / 2.0 + z * z / 6.0);
        let i1 = h * h * (0.5 + z / 6.0 + z * z / 24.0);
        (e, i0, i1)
    } else {
        ((e), (e - 1.0) / p, (e - 1.0 - z) / (p * p))
    }
}

/// One mode: pole, residue, its force dof i, its motion dof j.
#[derive(Clone, Debug)]
struct Mode {
    i: usize,
    j: usize,
    p: Complex64,
    c: Complex64,
}

/// State-space radiation for N bodies (see the module doc).
#[derive(Clone, Debug)]
pub struct StateSpaceRadiation {
    n: usize,
    modes: Vec<Mode>,
    /// Committed mode states x_k(t_c).
    x: Vec<Complex64>,
    t_c: f64,
    v_c: Vec<f64>,
    committed_once: bool,
    fits: Vec<KernelFit>,
    /// (e^{ph}, I0, I1) per mode for the step `cached_h` (fixed steps reuse them).
    coef: Vec<(Complex64, Complex64, Complex64)>,
    cached_h: f64,
    /// Affine force of the pending step (module docs): f0, the gains g per (i, j) pair, valid
    /// for `affine_key` = (h bits, generation).
    f0: Vec<f64>,
    gain: Vec<(usize, usize, f64)>,
    affine_key: Option<(u64, u64)>,
    /// Bumped by every change of the committed state (commit, restore, reset).
    generation: u64,
}

impl StateSpaceRadiation {
    /// Fits every kernel of `irf` (errors name the kernel that cannot be fitted).
    pub fn new(irf: &RadiationIrf, n: usize) -> Result<Self, String> {
        Ok(Self::from_fits(fit_all(irf, n)?, n))
    }

    /// The realization of the kernels `fits` over `n` dof (the others contribute nothing
    /// here: a hybrid model convolves the [`Partition::unfitted`] ones).
    pub fn from_fits(fits: Vec<KernelFit>, n: usize) -> Self {
        let modes: Vec<Mode> = fits
            .iter()
            .flat_map(|f| {
                f.poles.iter().zip(&f.residues).map(move |(p, c)| Mode {
                    i: f.i,
                    j: f.j,
                    p: *p,
                    c: *c,
                })
            })
            .collect();
        let nm = modes.len();
        StateSpaceRadiation {
            n,
            x: vec![Complex64::new(0.0, 0.0); nm],
            modes,
            t_c: f64::NEG_INFINITY,
            v_c: vec![0.0; n],
            committed_once: false,
            fits,
            coef: vec![
                (
                    Complex64::new(0.0, 0.0),
                    Complex64::new(0.0, 0.0),
                    Complex64::new(0.0, 0.0)
                );
                nm
            ],
            cached_h: f64::NAN,
            f0: vec![0.0; n],
            gain: Vec::new(),
            affine_key: None,
            generation: 0,
        }
    }

    /// The kernel fits (order, R² per kernel).
    pub fn fits(&self) -> &[KernelFit] {
        &self.fits
    }

    /// Total number of real states.
    pub fn states(&self) -> usize {
        self.fits.iter().map(|f| f.order).sum()
    }

    /// Step coefficients for h = t − t_c, recomputed only when h changes.
    fn prepare(&mut self, h: f64) {
        if h.to_bits() != self.cached_h.to_bits() {
            for (c, md) in self.coef.iter_mut().zip(&self.modes) {
                *c = step_integrals(md.p, h);
            }
            self.cached_h = h;
        }
    }

    #[inline]
    fn advance(&self, k: usize, h: f64, v: &[f64]) -> Complex64 {
        let md = &self.modes[k];
        if !self.committed_once {
            return Complex64::new(0.0, 0.0);
        }
        if h <= 0.0 {
            return self.x[k];
        }
        let (e, i0, i1) = self.coef[k];
        let u0 = self.v_c[md.j];
        let u1 = v[md.j];
        e * self.x[k] + i0 * u0 + i1 * ((u1 - u0) / h)
    }

    /// F_i = −Σ Re{c_k x_k(t)} with the current velocities `v` (pure; see the module doc).
    pub fn force(&mut self, t: f64, v: &[f64], out: &mut [f64]) -> Result<(), String> {
        if self.committed_once && t < self.t_c - 1e-12 * self.t_c.abs().max(1.0) {
            return Err(format!(
                "radiation force requested at t = {t} before the last committed time {}",
                self.t_c
            ));
        }
        let h = t - self.t_c;
        let key = (h.to_bits(), self.generation);
        if self.affine_key != Some(key) {
            self.affine(h);
            self.affine_key = Some(key);
        }
        out[..self.n].copy_from_slice(&self.f0);
        for &(i, j, g) in &self.gain {
            out[i] += g * v[j];
        }
        Ok(())
    }

    /// f0 and the gains of the force at h = t − t_c (module docs).
    fn affine(&mut self, h: f64) {
        self.f0.iter_mut().for_each(|f| *f = 0.0);
        self.gain.clear();
        if !self.committed_once {
            return; // at rest before the first commit: x = 0
        }
        if h <= 0.0 {
            for (k, md) in self.modes.iter().enumerate() {
                self.f0[md.i] -= (md.c * self.x[k]).re;
            }
            return;
        }
        self.prepare(h);
        for (k, md) in self.modes.iter().enumerate() {
            let (e, i0, i1) = self.coef[k];
            let u0 = self.v_c[md.j];
            self.f0[md.i] -= (md.c * (e * self.x[k] + (i0 - i1 / h) * u0)).re;
            let g = -(md.c * i1).re / h;
            match self.gain.last_mut() {
                Some(last) if last.0 == md.i && last.1 == md.j => last.2 += g,
                _ => self.gain.push((md.i, md.j, g)),
            }
        }
    }

    /// Advances the mode states to t with the velocities `v` and commits them.
    pub fn commit(&mut self, t: f64, v: &[f64]) -> Result<(), String> {
        if !t.is_finite() || (self.committed_once && t < self.t_c) {
            return Err(format!(
                "radiation history needs increasing finite times; got t = {t} after {}",
                self.t_c
            ));
        }
        let h = t - self.t_c;
        if self.committed_once && h > 0.0 {
            self.prepare(h);
        }
        for k in 0..self.modes.len() {
            self.x[k] = self.advance(k, h, v);
        }
        self.t_c = t;
        self.v_c.copy_from_slice(&v[..self.n]);
        self.committed_once = true;
        self.generation += 1;
        Ok(())
    }

    /// The committed state (for FMU state save/restore): mode states as (re, im) pairs, last
    /// commit time, its velocities, committed-once flag.
    pub fn snapshot(&self) -> (Vec<f64>, f64, Vec<f64>, bool) {
        (
            self.x.iter().flat_map(|x| [x.re, x.im]).collect(),
            self.t_c,
            self.v_c.clone(),
            self.committed_once,
        )
    }

    /// Restores a [`StateSpaceRadiation::snapshot`] of a realization fitted to the same kernels;
    /// errors (state unchanged) when the number of modes or dof differs or a value is not finite.
    pub fn restore(
        &mut self,
        x: &[f64],
        t_c: f64,
        v_c: &[f64],
        committed_once: bool,
    ) -> Result<(), String> {
        if x.len() != 2 * self.x.len() || v_c.len() != self.n {
            return Err(format!(
                "state-space radiation state has {} mode values and {} velocities; \
                 this model has {} modes (2 values each) and {} dof",
                x.len(),
                v_c.len(),
                self.x.len(),
                self.n
            ));
        }
        if !x.iter().chain(v_c).all(|v| v.is_finite())
            || t_c.is_nan()
            || (committed_once && !t_c.is_finite())
        {
            return Err("state-space radiation state holds a non-finite value".into());
        }
        for (k, xk) in self.x.iter_mut().enumerate() {
            *xk = Complex64::new(x[2 * k], x[2 * k + 1]);
        }
        self.t_c = t_c;
        self.v_c.copy_from_slice(v_c);
        self.committed_once = committed_once;
        self.generation += 1;
        Ok(())
    }

    /// Forgets the history.
    pub fn reset(&mut self) {
        self.x
            .iter_mut()
            .for_each(|x| *x = Complex64::new(0.0, 0.0));
        self.t_c = f64::NEG_INFINITY;
        self.v_c.iter_mut().for_each(|x| *x = 0.0);
        self.committed_once = false;
        self.generation += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The screen of `hopeless` loses no kernel the full order search fits: on the 2 × 1
    /// sphere array (resources/bem/sphere_array_2x1.h5, K(t) from B(ω) on 0.01 s over 20 s)
    /// every screened kernel also fails the full search, the partition's fits are the full
    /// search's bit for bit, and the screen does send kernels to the convolution (else this
    /// test would check nothing).
    #[test]
    fn test_screen_keeps_every_fittable_kernel() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../resources/bem/sphere_array_2x1.h5");
        let mut d = crate::BemData::read(&path).unwrap();
        d.ensure_irfs();
        let irf = d.radiation_irf.as_ref().unwrap();
        let n = d.n_dof();
        let part = fit_partition(irf, n);
        let m = irf.t.len();
        let peak = |i: usize, j: usize| (0..m).map(|s| irf.k[[s, i, j]].abs()).fold(0.0, f64::max);
        let diag: Vec<f64> = (0..n).map(|i| peak(i, i)).collect();
        let scale = kind_scales(&diag);
        let mut screened = 0;
        for u in &part.unfitted {
            let y: Vec<f64> = (0..m).map(|s| irf.k[[s, u.i, u.j]]).collect();
            let abs = ABS_TOLERANCE * (scale[u.i] * scale[u.j]).sqrt();
            screened += usize::from(hopeless(&irf.t, &y, abs));
            assert!(
                fit_kernel_with(&irf.t, &y, R2_TARGET, abs).is_err(),
                "K[{},{}] was left unfitted but the full search fits it",
                u.i + 1,
                u.j + 1
            );
        }
        for f in &part.fits {
            let y: Vec<f64> = (0..m).map(|s| irf.k[[s, f.i, f.j]]).collect();
            let abs = ABS_TOLERANCE * (scale[f.i] * scale[f.j]).sqrt();
            let full = fit_kernel_with(&irf.t, &y, R2_TARGET, abs).unwrap();
            assert_eq!((full.order, full.r2.to_bits()), (f.order, f.r2.to_bits()));
            assert_eq!(full.poles, f.poles);
            assert_eq!(full.residues, f.residues);
        }
        eprintln!(
            "2x1 array: {} kernels fitted, {} left to the convolution ({screened} by the screen)",
            part.fits.len(),
            part.unfitted.len()
        );
        assert!(screened > 0 && !part.unfitted.is_empty());
    }

    /// A kernel that is exactly a sum of two damped modes is recovered with R² ≈ 1.
    #[test]
    fn test_state_space_recovers_known_modes() {
        let t: Vec<f64> = (0..1001).map(|i| i as f64 * 0.015).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| {
                3.0 * (-0.4 * t).exp() * (1.3 * t).cos() + 1.5 * (-0.9 * t).exp() * (0.5 * t).sin()
            })
            .collect();
        let f = fit_kernel_to(&t, &y, 0.999999).unwrap();
        assert!(f.r2 > 0.999999, "R² = {}", f.r2);
        assert_eq!(f.order, 4, "two complex pairs");
        for (tt, yy) in t.iter().zip(&y).step_by(50) {
            assert!((f.eval(*tt) - yy).abs() < 1e-5, "t {tt}");
        }
    }

    /// The exact step update: for ẋ = p x + u with u linear in time, one step of h equals many
    /// small steps (to round-off), so the realization is independent of the step size.
    #[test]
    fn test_state_space_step_is_exact_for_linear_input() {
        let p = Complex64::new(-0.3, 1.1);
        let u = |t: f64| 0.2 + 0.7 * t;
        let (e, i0, i1) = step_integrals(p, 2.0);
        let big = e * Complex64::new(0.5, -0.2) + i0 * u(0.0) + i1 * ((u(2.0) - u(0.0)) / 2.0);
        let mut x = Complex64::new(0.5, -0.2);
        let n = 2000;
        let h = 2.0 / n as f64;
        for s in 0..n {
            let (e, i0, i1) = step_integrals(p, h);
            let t0 = s as f64 * h;
            x = e * x + i0 * u(t0) + i1 * ((u(t0 + h) - u(t0)) / h);
        }
        assert!((big - x).norm() < 1e-10, "{big} vs {x}");
    }

    /// The cached affine force equals the mode-by-mode sum −Σ_k Re{c_k x_k(t)} with x_k advanced
    /// to t (the definition), for random velocities at fixed and changing steps, before the first
    /// commit (zero), at h = 0 and after a restore — and repeated calls at one t give the same
    /// bits.
    #[test]
    fn test_state_space_affine_force_equals_mode_sum() {
        let dt = 0.015;
        let t: Vec<f64> = (0..1001).map(|i| i as f64 * dt).collect();
        let k = ndarray::Array3::from_shape_fn((t.len(), 2, 2), |(s, i, j)| {
            let tt = s as f64 * dt;
            let a = [[3.0, 0.8], [0.8, 2.0]][i][j];
            a * (-0.4 * tt).exp() * (1.3 * tt).cos() + 0.3 * ((i + j) as f64) * (-0.9 * tt).exp()
        });
        let irf = RadiationIrf { t, k };
        let mut ss = StateSpaceRadiation::new(&irf, 2).unwrap();
        let mode_sum = |ss: &StateSpaceRadiation, tt: f64, v: &[f64]| {
            let h = tt - ss.t_c;
            let mut f = [0.0; 2];
            for (k, md) in ss.modes.iter().enumerate() {
                let x = if !ss.committed_once {
                    Complex64::new(0.0, 0.0)
                } else if h <= 0.0 {
                    ss.x[k]
                } else {
                    let (e, i0, i1) = step_integrals(md.p, h);
                    e * ss.x[k] + i0 * ss.v_c[md.j] + i1 * ((v[md.j] - ss.v_c[md.j]) / h)
                };
                f[md.i] -= (md.c * x).re;
            }
            f
        };
        let mut state: u64 = 99;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut out = [0.0; 2];
        ss.force(0.0, &[1.0, -1.0], &mut out).unwrap();
        assert_eq!(out, [0.0, 0.0], "at rest before the first commit");
        let mut tt = 0.0;
        let mut saved = None;
        for step in 0..300 {
            let h = if step % 7 == 3 { 0.013 } else { 0.01 };
            for _ in 0..3 {
                let v = [rnd(), rnd()];
                ss.force(tt, &v, &mut out).unwrap();
                let want = mode_sum(&ss, tt, &v);
                for i in 0..2 {
                    assert!(
                        (out[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
                        "step {step}: {out:?} vs {want:?}"
                    );
                }
                let mut again = [0.0; 2];
                ss.force(tt, &v, &mut again).unwrap();
                assert_eq!(out, again);
            }
            let v = [rnd(), rnd()];
            ss.commit(tt, &v).unwrap();
            if step == 150 {
                saved = Some(ss.snapshot());
            }
            tt += h;
        }
        // restore an earlier state: the cache must not survive it
        let (x, t_c, v_c, once) = saved.unwrap();
        ss.restore(&x, t_c, &v_c, once).unwrap();
        for tq in [t_c, t_c + 0.01] {
            let v = [0.3, -0.2];
            ss.force(tq, &v, &mut out).unwrap();
            let want = mode_sum(&ss, tq, &v);
            for i in 0..2 {
                assert!(
                    (out[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
                    "after restore at {tq}: {out:?} vs {want:?}"
                );
            }
        }
    }

    /// Regression (nalgebra's default SVD stopping test): a kernel that is exactly one damped
    /// mode, sampled so that ERA decimates it (1001 samples, stride 6), is recovered with the
    /// exact order 2, R² = 1 to 1e-12 and the pole to 1e-9 — the early-stopped SVD gave
    /// R² 0.998.
    #[test]
    fn test_state_space_exact_mode_through_decimation() {
        let t: Vec<f64> = (0..1001).map(|i| i as f64 * 0.015).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 3.0 * (-0.4 * t).exp() * (1.3 * t).cos())
            .collect();
        let f = fit_kernel_to(&t, &y, 0.999999).unwrap();
        assert_eq!(f.order, 2);
        assert!(f.r2 > 1.0 - 1e-12, "R² = {}", f.r2);
        assert!(
            (f.poles[0] - Complex64::new(-0.4, 1.3)).norm() < 1e-9,
            "{:?}",
            f.poles
        );
    }
}
