//! Radiation memory force by convolution of the impulse response with the velocity history
//! (paper eq. 10):
//!
//!   F_rad(t) = −∫₀^{T_irf} K(τ) q̇(t − τ) dτ.
//!
//! The −A∞ q̈ part of the radiation force is NOT here: A∞ goes into the solver's mass
//! matrix.
//!
//! Discretization. K is sampled on τ_m = m·Δ, m = 0..M−1 (Δ = the IRF step, M·Δ ≈ T_irf)
//! and the integral is the trapezoid rule on that grid:
//!   F_i(t) = −Σ_m w_m Σ_j K_ij(τ_m) q̇_j(t − τ_m),  w_0 = w_{M−1} = Δ/2, else Δ.
//! History. q̇ is known at the committed communication points t_c (any, variable, spacing); the
//! velocity history is their piecewise-linear interpolant (plus the current, uncommitted input at
//! t). It is kept as samples on the absolute grid g_j = j·Δ in a ring buffer of M entries —
//! memory is bounded by the IRF length, never by the run length. q̇(t − τ_m) between two grid
//! samples is linearly interpolated; when t is itself a multiple of Δ (fixed step = Δ) no
//! interpolation happens and the sum is the plain discrete convolution. Before the first commit the
//! body is at rest (q̇ = 0 for t < t_0).
//! Fast path. When t is on the grid and every earlier grid sample is committed (fixed step = Δ,
//! the common case), the sum splits into the current term w_0 K(0) q̇(t) and the committed
//! past Σ_{m≥1}, which is the same for every evaluation at that t (Newton iterations, repeated
//! FMU Get): the past is computed once per (t, history) as two contiguous dot products over the
//! ring — stored newest-first, slot(j) = (−j) mod M — and cached.
//! Blocks. The committed pasts of [`LANES`] = 16 consecutive steps, grid indices j₀..j₀+15 with
//! j₀ a multiple of 16, split into the lags that reach before j₀ and the few after it:
//!   Σ_{s≥1} k_s q̇(j − s) = P_{j−j₀} + Σ_{s=1}^{j−j₀} k_s q̇(j − s),
//!   P_b = Σ_{s>b} k_s q̇(j₀ + b − s)    (samples before j₀ only).
//! The sixteen P_b of a kernel are summed in one pass over it when its block is first needed
//! ([`crate::dot::lag_lanes`]): each kernel sample is read once per 16 steps instead of once per
//! step, so the kernels of a WEC farm (369 of 400 samples for the 3 × 3 array, 1.2 MB, more than
//! the core's cache) stream from memory once per block. Both parts are pure functions of the ring
//! and j, whenever they are computed (a restored history replays bit for bit).
//! Sparsity. B(ω) is positive semi-definite, so |B_ij| ≤ √(B_ii B_jj) and, by
//! Cauchy–Schwarz, |K_ij(t)| ≤ √(K_ii(0) K_jj(0)): a cross kernel is bounded by the diagonal
//! ones. Skipped are (1) pairs whose kernel is negligible against that bound — max_τ |K_ij| ≤
//! 1e-12·√(max|K_ii|·max|K_jj|), a scale-free test (a symmetric body decouples most pairs) —
//! and (2) every pair in the row or column of a dead dof, one whose own kernel is ≤
//! [`DEAD_DOF`] = 1e-12 of the largest diagonal kernel of the same body and kind (translations,
//! rotations): it radiates nothing, the bound makes its cross kernels zero, and what a file holds
//! there is solver noise (the yaw row of an axisymmetric body: 1e-23 against 1e6 for roll in
//! sphere.h5, with cross "kernels" of 1e-10).
//! The rest are stored pre-weighted and contiguous per pair.

use crate::bem::irf::{IrfOptions, RadiationIrf};
use crate::bem::BemData;
use crate::dot::{dot, lag_lanes, LANES};

/// The largest grid index |j| the history uses (2^53, where f64 times stop resolving unit
/// steps); [`Radiation::grid_index`] clamps to it and a restored history beyond it is refused.
const MAX_GRID_INDEX: i64 = 1 << 53;

/// Radiation model choices (defaults stated on each field).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RadiationOptions {
    /// Recompute K(t) from B(ω) with these length/step settings. Default `None`: use the file's
    /// IRF when it has one, else compute it with [`IrfOptions::default`].
    pub irf: Option<IrfOptions>,
    /// Relative rest threshold for skipping motion dofs ([`REST_RELATIVE`] is the value the host
    /// uses). Default 0: only the absolute [`REST_VELOCITY`] — what the FMU keeps, because the
    /// skip state is not part of a saved [`RadiationHistory`] and a restore must replay bit for
    /// bit.
    pub rest_relative: f64,
}

/// Errors of the radiation convolution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RadiationError {
    /// The force was asked for at a time before the last committed one (the history cannot be
    /// evaluated backwards; restore a saved [`RadiationHistory`] instead).
    #[error("radiation force requested at t = {t} before the last committed time {committed}")]
    TimeBeforeHistory {
        /// The requested time (s).
        t: f64,
        /// The last committed time t_c (s).
        committed: f64,
    },
    /// A commit at a time that is not finite or earlier than the last committed one.
    #[error(
        "radiation history needs a time that is finite and increasing; \
         got t = {t} after {committed}"
    )]
    BadCommit {
        /// The time of the refused commit (s).
        t: f64,
        /// The last committed time t_c (s).
        committed: f64,
    },
    /// Invalid radiation options or a history that does not fit the model (the message says
    /// which).
    #[error("{0}")]
    Options(String),
}

/// A snapshot of the radiation history (the only time-dependent state of the hydrodynamics):
/// what [`Radiation::history`] returns and [`Radiation::set_history`] restores, for FMU
/// state save/restore and serialization. Fields are public so that a serializer can write them;
/// `set_history` checks that they fit the convolution they are restored into.
#[derive(Clone, Debug, PartialEq)]
pub struct RadiationHistory {
    /// Number of dof 6N.
    pub n: usize,
    /// IRF length M (ring size).
    pub m: usize,
    /// IRF step Δ (s) — checked on restore so a history is never replayed on another grid.
    pub dt: f64,
    /// Ring buffer `hist[d * m + slot]`, n·m values.
    pub hist: Vec<f64>,
    /// Absolute grid index of the newest stored sample.
    pub last_grid: Option<i64>,
    /// Last committed time t_c (s; −∞ before the first commit).
    pub t_c: f64,
    /// Velocity committed at `t_c` (n values, m/s and rad/s, world frame).
    pub v_c: Vec<f64>,
    /// Whether any commit has happened (before it the bodies count as at rest, q̇ = 0).
    pub committed_once: bool,
    /// Mode states x_k of the state-space realization, (re, im) per mode, when the model uses
    /// `radiation.method = state_space` (then `t_c`, `v_c`, `committed_once` are the
    /// realization's and the ring is unused); empty for the convolution.
    pub state_space: Vec<f64>,
}

/// A committed velocity with |q̇| ≤ 1e-20 (m/s or rad/s) counts as rest for skipping a motion
/// dof's kernels in the committed past: constrained dofs of a jointed body carry round-off
/// velocities (~1e-32 in the sphere decay) that would otherwise keep every kernel active. The
/// dropped contribution is ≤ 1e-20·Σ_m |w_m K_ij(τ_m)| — below 1e-13 N for K ~ 1e6 N/(m·s)
/// over 20 s — so the force is unchanged to far below round-off of the forces themselves.
pub const REST_VELOCITY: f64 = 1e-20;

/// The host's relative rest threshold ([`RadiationOptions::rest_relative`]; the FMU keeps 0): a
/// committed velocity with |q̇_d| ≤ 1e-10 · max_k |q̇_k| (the largest committed over the last
/// one to two IRF lengths, any dof) also counts as rest: a joint holds its locked dofs only to
/// round-off of the moving ones — in the 3-hour RM3 run (heave-only float and spar, heave up to
/// 1.4 m/s) the pitch rates carry 1e-18 to 9e-14 rad/s, which kept every pitch kernel convolving;
/// against one commit's fastest dof a calm instant (both heaves near zero) still let them through.
/// Dropped: ≤ 1e-10·max|q̇|·Σ_m |w_m K_ij(τ_m)| per force, and since |K_ij| ≤ √(K_ii(0)
/// K_jj(0)) (module docs) that is ≤ 1e-10·√(K_jj(0)/K_kk(0)) of the force the fastest dof k
/// drives: below 1e-8 for a body up to 100 m long (rotational/translational kernels ~ L² ≤ 1e4).
pub const REST_RELATIVE: f64 = 1e-10;

/// A dof whose diagonal kernel peak is at most this fraction of the largest diagonal peak of
/// its body's dofs of the same kind (translations 0–2, rotations 3–5) is dead (module docs).
pub const DEAD_DOF: f64 = 1e-12;

/// One active kernel K_ij, pre-multiplied by −w_m.
#[derive(Clone, Debug)]
struct Kernel {
    i: usize,
    j: usize,
    /// −w_0 K_ij(0), the current sample's weight (= k[0], kept beside i and j: the fast path
    /// reads it for every kernel at every evaluation).
    k0: f64,
    /// −w_m K_ij(τ_m), m = 0..M−1.
    k: Vec<f64>,
}

/// The block sums of [`Radiation::committed_past`] (module docs, Blocks): per kernel the
/// [`LANES`] sums P_b of the block that starts at grid index `start[kernel]`, and per motion dof
/// the history of that block laid forward in time. Derived from the ring alone; `epoch`
/// ([`Radiation::epoch`]) tells when a restore or reset made them stale.
#[derive(Clone, Debug, Default)]
struct Blocks {
    /// P_b of kernel n at `sums[n * LANES + b]`.
    sums: Vec<f64>,
    /// The block start j₀ each kernel's sums are for (i64::MIN: none).
    start: Vec<i64>,
    /// Per dof d, `line[d * (M + LANES − 1) + x]` = q̇_d(j₀ − M + x) for x < M (0 where the ring
    /// no longer holds it: only lanes already past need those), +0.0 for x ≥ M (the future).
    line: Vec<f64>,
    /// The block start each dof's line is for (i64::MIN: none).
    line_start: Vec<i64>,
    /// The [`Radiation::epoch`] all of the above belong to.
    epoch: u64,
}

/// Radiation convolution state for N bodies.
#[derive(Clone, Debug)]
pub struct Radiation {
    n: usize,
    dt: f64,
    m: usize,
    kernels: Vec<Kernel>,
    /// Which dof appear as a motion (column) in some active kernel.
    used_dof: Vec<bool>,
    /// Ring buffer of velocity samples on the grid, `hist[j * (ring) + slot]`: per dof contiguous.
    hist: Vec<f64>,
    /// Absolute grid index of the newest stored sample (None before the first commit).
    last_grid: Option<i64>,
    /// Last committed time and velocity.
    t_c: f64,
    v_c: Vec<f64>,
    committed_once: bool,
    /// Scratch: u[j·M + m] = q̇_j(t − τ_m).
    scratch: Vec<f64>,
    /// Scratch of the general path: the motion dofs at rest over the window.
    at_rest: Vec<bool>,
    /// Fast path: the committed past per force dof, valid for `past_key` = (grid index,
    /// history generation).
    past: Vec<f64>,
    past_key: Option<(i64, u64)>,
    /// Bumped by every change of the history (commit, restore, reset).
    generation: u64,
    /// Bumped by every change of the history other than appending commits (restore, reset):
    /// the samples the block sums read stay what they were until then.
    epoch: u64,
    /// The block sums of the fast path (module docs, Blocks).
    blocks: Blocks,
    /// Per dof: the newest grid index whose committed velocity is not at rest ([`REST_VELOCITY`],
    /// [`REST_RELATIVE`]) (None: never).
    last_nonzero: Vec<Option<i64>>,
    /// Largest committed |q̇| (any dof) in the current block of M grid points and in the block
    /// before it, and the current block's index: the "fastest dof" of [`REST_RELATIVE`] is taken
    /// over at least the last IRF length, not one commit (a calm instant must not re-activate
    /// the locked dofs' kernels for a whole IRF window).
    peak_block: (i64, f64, f64),
    /// [`RadiationOptions::rest_relative`].
    rest_relative: f64,
    /// The grid index of the first commit while the ring held only +0.0 before it (built or
    /// [`Radiation::reset`]): the grid points before it are +0.0 in the ring for as long as
    /// they are in the window ([`Radiation::committed_past`]). None: before the first commit,
    /// or after [`Radiation::set_history`] (any ring).
    zero_before: Option<i64>,
    /// The ring holds only +0.0 and nothing is committed (built or reset).
    ring_clean: bool,
}

impl Radiation {
    /// Builds the convolution from a BEM data set (see [`RadiationOptions`]).
    pub fn new(bem: &BemData, opts: &RadiationOptions) -> Result<Self, RadiationError> {
        let irf = RadiationIrf::resolve(bem, opts.irf.as_ref()).map_err(RadiationError::Options)?;
        let mut r = Self::from_irf(&irf, bem.n_dof());
        r.rest_relative = opts.rest_relative;
        Ok(r)
    }

    /// Sets the relative rest threshold ([`RadiationOptions::rest_relative`]).
    pub fn set_rest_relative(&mut self, r: f64) {
        self.rest_relative = r;
    }

    /// Builds the convolution from an impulse response on a uniform grid starting at 0.
    pub fn from_irf(irf: &RadiationIrf, n: usize) -> Self {
        Self::from_irf_pairs(irf, n, None)
    }

    /// [`Radiation::from_irf`] restricted to the kernels (i, j) of `only` (all when None): the
    /// convolution part of a hybrid model, whose other kernels a state space represents.
    pub fn from_irf_pairs(irf: &RadiationIrf, n: usize, only: Option<&[(usize, usize)]>) -> Self {
        let m = irf.t.len();
        let dt = irf.dt();
        let peak = |i: usize, j: usize| (0..m).map(|s| irf.k[[s, i, j]].abs()).fold(0.0, f64::max);
        let diag: Vec<f64> = (0..n).map(|i| peak(i, i)).collect();
        // dead dofs: compared with the same body's translations (0–2) or rotations (3–5)
        let dead: Vec<bool> = (0..n)
            .map(|i| {
                let kind = i - i % 3;
                let largest = diag[kind..(kind + 3).min(n)]
                    .iter()
                    .fold(0.0f64, |a, &b| a.max(b));
                diag[i] <= DEAD_DOF * largest
            })
            .collect();
        let mut kernels = Vec::new();
        let mut used_dof = vec![false; n];
        for i in 0..n {
            for j in 0..n {
                let p = peak(i, j);
                let scale = (diag[i] * diag[j]).sqrt();
                if p == 0.0 || p <= 1e-12 * scale || dead[i] || dead[j] {
                    continue;
                }
                if only.is_some_and(|o| !o.contains(&(i, j))) {
                    continue;
                }
                let k: Vec<f64> = (0..m)
                    .map(|s| {
                        let w = if s == 0 || s == m - 1 { 0.5 * dt } else { dt };
                        -w * irf.k[[s, i, j]]
                    })
                    .collect();
                kernels.push(Kernel { i, j, k0: k[0], k });
                used_dof[j] = true;
            }
        }
        Radiation {
            n,
            dt,
            m,
            kernels,
            used_dof,
            hist: vec![0.0; n * m],
            last_grid: None,
            t_c: f64::NEG_INFINITY,
            v_c: vec![0.0; n],
            committed_once: false,
            scratch: vec![0.0; n * m],
            at_rest: vec![false; n],
            past: vec![0.0; n],
            past_key: None,
            generation: 0,
            epoch: 0,
            blocks: Blocks::default(),
            last_nonzero: vec![None; n],
            peak_block: (i64::MIN, 0.0, 0.0),
            rest_relative: 0.0,
            zero_before: None,
            ring_clean: true,
        }
    }

    /// IRF step Δ (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Number of IRF samples M.
    pub fn len(&self) -> usize {
        self.m
    }
    /// True when there is no active kernel (the force is identically zero).
    pub fn is_empty(&self) -> bool {
        self.kernels.is_empty()
    }
    /// Number of active (non-negligible) dof pairs.
    pub fn active_pairs(&self) -> usize {
        self.kernels.len()
    }
    /// Last committed time (−∞ before the first commit).
    pub fn committed_time(&self) -> f64 {
        self.t_c
    }

    /// Grid index of time t: nearest integer when within 1e-9 of it, else floor.
    fn grid_floor(&self, t: f64) -> i64 {
        self.grid_index(t).0
    }

    /// [`Radiation::grid_floor`] and whether t is on the grid (within the same relative 1e-9):
    /// times accumulated as t += h drift from j·Δ by ~1e-9 grid units after 10⁵ steps, so an
    /// absolute test sent long runs through the general (interpolating, unskipped) path.
    ///
    /// Indices are clamped to ±[`MAX_GRID_INDEX`]: beyond 2^53 grid steps f64 times no longer
    /// tell neighbouring grid points apart, and the index arithmetic (j − last, j + M) stays far
    /// from i64 overflow for any finite t (the fmu_state/fmi_sequence fuzzers reached it with
    /// t/Δ ≈ 1e300 and with crafted states).
    fn grid_index(&self, t: f64) -> (i64, bool) {
        let x = t / self.dt;
        let r = x.round();
        let (j, on) = if (x - r).abs() < 1e-9 * r.abs().max(1.0) {
            (r as i64, true)
        } else {
            (x.floor() as i64, false)
        };
        (j.clamp(-MAX_GRID_INDEX, MAX_GRID_INDEX), on)
    }

    /// Ring slot of grid index j, newest-first: slot(j) = (−j) mod M, so that q̇(t − sΔ) for
    /// s = 1, 2, … walks the ring forward.
    fn slot(&self, j: i64) -> usize {
        (-j).rem_euclid(self.m as i64) as usize
    }

    /// Σ_{s=1}^{M−1} k_s q̇_j(t − sΔ) for every active kernel, accumulated per force dof
    /// into `self.past`, for t = jt·Δ with all earlier grid samples committed.
    ///
    /// Per kernel: P_b of its block (j₀ = 16⌊jt/16⌋, b = jt − j₀; module docs, Blocks), summed
    /// for all 16 steps of the block when first needed there, plus the lags s = 1..b of the
    /// samples committed since j₀, in increasing s from +0.0; the kernel adds P_b + that to its
    /// force dof, kernels in their order. In the first IRF length of a run the lags that reach
    /// back before the history (j₀ + 15 − s < j_first, [`Radiation::zero_before`]), where the ring
    /// holds +0.0, are not summed: the products are ±0 (K is finite) and each of the lane sums
    /// starts at +0 and is never −0 (an IEEE sum is −0 only of two −0), so dropping its last
    /// terms changes no bit — a restored history, which sums them all, gives the same result.
    fn committed_past(&mut self, jt: i64) {
        let m = self.m;
        let width = m + LANES - 1;
        let nk = self.kernels.len();
        if self.blocks.epoch != self.epoch || self.blocks.start.len() != nk {
            self.blocks.sums.resize(nk * LANES, 0.0);
            self.blocks.start.clear();
            self.blocks.start.resize(nk, i64::MIN);
            self.blocks.line.resize(self.n * width, 0.0);
            self.blocks.line_start.clear();
            self.blocks.line_start.resize(self.n, i64::MIN);
            self.blocks.epoch = self.epoch;
        }
        let j0 = jt.div_euclid(LANES as i64) * LANES as i64;
        let b = (jt - j0) as usize;
        // the lags that may be non-zero in some lane: j₀ + 15 − s ≥ the first commit's index
        let s_max = self.zero_before.map_or(m - 1, |jf| {
            (j0 + LANES as i64 - 1 - jf).clamp(0, m as i64 - 1) as usize
        });
        let c = self.slot(jt);
        let c0 = self.slot(j0);
        let recent = b.min(m - 1);
        // the oldest grid index the ring still holds
        let oldest = self.last_grid.map_or(i64::MAX, |lg| lg - m as i64 + 1);
        self.past.iter_mut().for_each(|p| *p = 0.0);
        for (n, k) in self.kernels.iter().enumerate() {
            // a motion dof at rest over the whole IRF window contributes exactly nothing
            if self.last_nonzero[k.j].is_none_or(|l| jt - l > m as i64) {
                continue;
            }
            let h = &self.hist[k.j * m..(k.j + 1) * m];
            if self.blocks.start[n] != j0 {
                let line = &mut self.blocks.line[k.j * width..(k.j + 1) * width];
                if self.blocks.line_start[k.j] != j0 {
                    // q̇(j₀ − M + x): the committed samples before j₀ the ring holds, else 0;
                    // slot(j₀ − M + x) = (slot(j₀) − x) mod M walks the ring backwards
                    let held = (oldest - (j0 - m as i64)).clamp(0, m as i64) as usize;
                    line[..held].iter_mut().for_each(|w| *w = 0.0);
                    line[m..].iter_mut().for_each(|w| *w = 0.0);
                    let mut slot = (c0 + m - held % m) % m;
                    for w in &mut line[held..m] {
                        *w = h[slot];
                        slot = if slot == 0 { m - 1 } else { slot - 1 };
                    }
                    self.blocks.line_start[k.j] = j0;
                }
                let sums = lag_lanes(&k.k, line, m, s_max);
                self.blocks.sums[n * LANES..(n + 1) * LANES].copy_from_slice(&sums);
                self.blocks.start[n] = j0;
            }
            // lags 1..=recent at slots c + s, wrapping once at M
            let mut r = 0.0;
            let unwrapped = recent.min(m - 1 - c);
            for s in 1..=unwrapped {
                r += k.k[s] * h[c + s];
            }
            for s in unwrapped + 1..=recent {
                r += k.k[s] * h[c + s - m];
            }
            self.past[k.i] += self.blocks.sums[n * LANES + b] + r;
        }
        self.past_key = Some((jt, self.generation));
    }

    /// Velocity of dof `d` at grid index `j` (≤ grid index of t), using the current input `v`
    /// at time t for grid points after the last commit.
    #[inline]
    fn grid_value(&self, j: i64, d: usize, t: f64, v: &[f64]) -> f64 {
        match self.last_grid {
            Some(lg) if j <= lg => {
                if lg - j >= self.m as i64 {
                    0.0 // older than the ring holds: beyond T_irf, never needed
                } else {
                    self.hist[d * self.m + self.slot(j)]
                }
            }
            _ => {
                let g = j as f64 * self.dt;
                if !self.committed_once || g < self.t_c {
                    // before any commit: rest
                    if !self.committed_once && g >= t - 1e-12 {
                        return v[d];
                    }
                    return 0.0;
                }
                self.since_commit(g, t, v[d], d)
            }
        }
    }

    /// q̇_d at time g between the last commit (t_c, v_c) and now (t, v): linear in time.
    #[inline]
    fn since_commit(&self, g: f64, t: f64, v: f64, d: usize) -> f64 {
        let span = t - self.t_c;
        if span <= 0.0 {
            v
        } else {
            let s = ((g - self.t_c) / span).clamp(0.0, 1.0);
            self.v_c[d] + s * (v - self.v_c[d])
        }
    }

    /// Paper eq. 10 at time t with the current velocities `v` (6N), written into `out` (6N).
    /// A pure function of (committed history, t, v): calling it many times at one t (Newton
    /// iterations) changes nothing.
    pub fn force(&mut self, t: f64, v: &[f64], out: &mut [f64]) -> Result<(), RadiationError> {
        out[..self.n].iter_mut().for_each(|f| *f = 0.0);
        if self.kernels.is_empty() {
            return Ok(());
        }
        if self.committed_once && t < self.t_c - 1e-12 * self.t_c.abs().max(1.0) {
            return Err(RadiationError::TimeBeforeHistory {
                t,
                committed: self.t_c,
            });
        }
        let (jt, on_grid) = self.grid_index(t);
        if on_grid
            && self.committed_once
            && self.last_grid.is_some_and(|lg| lg == jt - 1 || lg == jt)
        {
            if self.past_key != Some((jt, self.generation)) {
                self.committed_past(jt);
            }
            // the current sample: kernels come ordered by force dof, so each out_i is summed in
            // a register; an input exactly 0 adds ±0 to a sum that starts at +0 and is never −0,
            // so it is skipped without changing a bit
            let mut i = usize::MAX;
            let mut acc = 0.0;
            for k in &self.kernels {
                if k.i != i {
                    if i != usize::MAX {
                        out[i] = acc;
                    }
                    i = k.i;
                    acc = out[i];
                }
                let x = v[k.j];
                if x != 0.0 {
                    acc += k.k0 * x;
                }
            }
            if i != usize::MAX {
                out[i] = acc;
            }
            for (o, p) in out[..self.n].iter_mut().zip(&self.past) {
                *o += p;
            }
            return Ok(());
        }
        self.force_general(t, v, out);
        Ok(())
    }

    /// The general path of [`Radiation::force`]: q̇(t − τ_s) for every s from the history
    /// (interpolated off the grid), then the weighted sums. `out` must be zeroed.
    ///
    /// The grid values g_s = q̇(grid point jt − s) come from the ring as two contiguous runs
    /// (committed points), from the last commit's interpolant for the few points after it, and
    /// are 0 beyond the ring; off the grid u_s = g_s + frac (g_{s−1} − g_s). A motion dof at
    /// rest over the whole window — committed samples, the last commit and the current input, as
    /// the fast path's test — contributes nothing and is skipped.
    fn force_general(&mut self, t: f64, v: &[f64], out: &mut [f64]) {
        let m = self.m;
        let (jt, on_grid) = self.grid_index(t);
        let frac = if on_grid {
            0.0
        } else {
            (t / self.dt - jt as f64).max(0.0)
        };
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut skip = std::mem::take(&mut self.at_rest);
        skip.iter_mut().for_each(|x| *x = false);
        for d in 0..self.n {
            if !self.used_dof[d] {
                continue;
            }
            let window_rest = self.last_nonzero[d].is_none_or(|l| jt - l > m as i64 + 1);
            if window_rest && v[d].abs() <= REST_VELOCITY && self.v_c[d].abs() <= REST_VELOCITY {
                skip[d] = true;
                continue;
            }
            let u = &mut scratch[d * m..(d + 1) * m];
            // g_s for s = 0..m−1 into u: live points (after the last commit) one by one, the
            // committed ones from the ring, nothing older than the ring
            let lg = self.last_grid;
            let live = match lg {
                Some(lg) => (jt - lg).clamp(0, m as i64) as usize,
                None => m,
            };
            for (s, us) in u.iter_mut().enumerate().take(live) {
                *us = self.grid_value(jt - s as i64, d, t, v);
            }
            if let Some(lg) = lg {
                // committed s ∈ [live, last]: grid index jt − s ≥ lg − m + 1
                let last = ((jt - lg) + m as i64 - 1).min(m as i64 - 1);
                let h = &self.hist[d * m..(d + 1) * m];
                let mut s = live;
                while (s as i64) <= last {
                    let slot = self.slot(jt - s as i64);
                    let n = (m - slot).min(last as usize + 1 - s);
                    u[s..s + n].copy_from_slice(&h[slot..slot + n]);
                    s += n;
                }
                let from = (last + 1).max(live as i64) as usize;
                u[from.min(m)..].iter_mut().for_each(|x| *x = 0.0);
            }
            if !on_grid {
                for s in (1..m).rev() {
                    u[s] += frac * (u[s - 1] - u[s]);
                }
            }
            u[0] = v[d];
        }
        for k in &self.kernels {
            if skip[k.j] {
                continue;
            }
            let u = &scratch[k.j * m..(k.j + 1) * m];
            out[k.i] += dot(&k.k, u);
        }
        self.scratch = scratch;
        self.at_rest = skip;
    }

    /// Commits the velocity `v` at time t to the history (t ≥ the last committed time). Grid
    /// samples between the previous commit and t are filled by linear interpolation.
    pub fn commit(&mut self, t: f64, v: &[f64]) -> Result<(), RadiationError> {
        if !t.is_finite() || (self.committed_once && t < self.t_c) {
            return Err(RadiationError::BadCommit {
                t,
                committed: self.t_c,
            });
        }
        let jt = self.grid_floor(t);
        let first = match self.last_grid {
            Some(lg) => lg + 1,
            None => jt, // first commit: the grid point at or before t gets v
        };
        if self.last_grid.is_none() && self.ring_clean {
            // the points before the first are +0.0 in the ring (Radiation::committed_past)
            self.zero_before = Some(jt);
        }
        self.ring_clean = false;
        // only the newest M grid points matter
        let first = first.max(jt - self.m as i64 + 1);
        let now = v[..self.n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let block = jt.div_euclid(self.m as i64);
        let (b, cur, prev) = self.peak_block;
        self.peak_block = match block.checked_sub(b) {
            Some(0) => (b, cur.max(now), prev),
            Some(1) => (block, now, cur),
            _ => (block, now, 0.0), // first commit (b = i64::MIN), or a gap of blocks
        };
        let fastest = self.peak_block.1.max(self.peak_block.2);
        let rest = REST_VELOCITY.max(self.rest_relative * fastest);
        for j in first..=jt {
            let g = j as f64 * self.dt;
            let slot = self.slot(j);
            for d in 0..self.n {
                let val = if !self.committed_once {
                    v[d]
                } else {
                    self.since_commit(g, t, v[d], d)
                };
                if val.abs() > rest {
                    self.last_nonzero[d] = Some(self.last_nonzero[d].map_or(j, |l| l.max(j)));
                }
                self.hist[d * self.m + slot] = val;
            }
        }
        if self.last_grid.is_none_or(|lg| jt > lg) {
            self.last_grid = Some(jt);
        }
        self.t_c = t;
        self.v_c.copy_from_slice(&v[..self.n]);
        self.committed_once = true;
        self.generation += 1;
        Ok(())
    }

    /// A copy of the history (see [`RadiationHistory`]).
    pub fn history(&self) -> RadiationHistory {
        RadiationHistory {
            n: self.n,
            m: self.m,
            dt: self.dt,
            hist: self.hist.clone(),
            last_grid: self.last_grid,
            t_c: self.t_c,
            v_c: self.v_c.clone(),
            committed_once: self.committed_once,
            state_space: Vec::new(),
        }
    }

    /// Restores a history taken with [`Radiation::history`] from a convolution of the same
    /// shape (n, M, Δ); afterwards `force` and `commit` behave exactly as they did when the
    /// snapshot was taken. Errors (history unchanged) when the shape differs or a value is not
    /// finite.
    pub fn set_history(&mut self, h: &RadiationHistory) -> Result<(), RadiationError> {
        if h.n != self.n
            || h.m != self.m
            || h.dt.to_bits() != self.dt.to_bits()
            || h.hist.len() != self.n * self.m
            || h.v_c.len() != self.n
        {
            return Err(RadiationError::Options(format!(
                "radiation history of shape (n = {}, M = {}, dt = {}) \
                 does not fit this model (n = {}, M = {}, dt = {})",
                h.n, h.m, h.dt, self.n, self.m, self.dt
            )));
        }
        if !h.hist.iter().chain(&h.v_c).all(|x| x.is_finite())
            || h.t_c.is_nan()
            || (h.committed_once && !h.t_c.is_finite())
        {
            return Err(RadiationError::Options(
                "radiation history holds a non-finite value".into(),
            ));
        }
        if h.last_grid.is_some_and(|lg| lg.abs() > MAX_GRID_INDEX) {
            return Err(RadiationError::Options(format!(
                "radiation history's last grid index {} is outside ±2^53 (MAX_GRID_INDEX)",
                h.last_grid.unwrap_or(0)
            )));
        }
        self.hist.copy_from_slice(&h.hist);
        self.last_grid = h.last_grid;
        self.t_c = h.t_c;
        self.v_c.copy_from_slice(&h.v_c);
        self.committed_once = h.committed_once;
        self.generation += 1;
        self.epoch += 1;
        // a restored ring may hold anything before its first commit: dot products in full
        self.zero_before = None;
        self.ring_clean = false;
        // conservative after a restore: any dof with a non-zero sample counts as moving now, and
        // the relative rest threshold restarts from the next commits
        self.peak_block = (i64::MIN, 0.0, 0.0);
        for d in 0..self.n {
            let moving = self.hist[d * self.m..(d + 1) * self.m]
                .iter()
                .any(|x| x.abs() > REST_VELOCITY);
            self.last_nonzero[d] = if moving { self.last_grid } else { None };
        }
        Ok(())
    }

    /// Forgets the history (body at rest, nothing committed).
    pub fn reset(&mut self) {
        self.hist.iter_mut().for_each(|h| *h = 0.0);
        self.last_grid = None;
        self.t_c = f64::NEG_INFINITY;
        self.v_c.iter_mut().for_each(|h| *h = 0.0);
        self.committed_once = false;
        self.generation += 1;
        self.epoch += 1;
        self.last_nonzero.iter_mut().for_each(|l| *l = None);
        self.peak_block = (i64::MIN, 0.0, 0.0);
        self.zero_before = None;
        self.ring_clean = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array3;

    /// The cached fast path equals the general path to round-off on a random history with a
    /// dense 2-dof kernel, at every step of a fixed-step run (including the ring wrap-around).
    #[test]
    fn test_radiation_fast_path_equals_general_path() {
        let m = 37;
        let dt = 0.1;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
        let k = Array3::from_shape_fn((m, 2, 2), |(s, i, j)| {
            ((s as f64) * 0.3 + (i * 2 + j) as f64).sin() * (-(s as f64) * 0.05).exp()
        });
        let irf = RadiationIrf { t, k };
        let mut rad = Radiation::from_irf(&irf, 2);
        let mut state: u64 = 12345;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for step in 0..200 {
            let tt = step as f64 * dt;
            let v = [rnd(), rnd()];
            let mut fast = [0.0; 2];
            rad.force(tt, &v, &mut fast).unwrap();
            let mut general = [0.0; 2];
            rad.force_general(tt, &v, &mut general);
            for i in 0..2 {
                assert!(
                    (fast[i] - general[i]).abs() <= 1e-12 * (1.0 + general[i].abs()),
                    "step {step}: {fast:?} vs {general:?}"
                );
            }
            // a second evaluation (cached past) gives the same bits
            let mut again = [0.0; 2];
            rad.force(tt, &v, &mut again).unwrap();
            assert_eq!(fast, again);
            rad.commit(tt, &v).unwrap();
        }
    }

    /// Blocks (module docs): a history saved at any step inside a 16-step block and restored
    /// replays the forces of the run it came from bit for bit — into a fresh convolution (its
    /// block sums recomputed from the ring mid-block, the ring no longer holding the block's
    /// oldest samples) and into one that ran another history up to that very step (its block
    /// sums for that block are stale) — for ring lengths below, at and above the lane count, with
    /// a dof starting and stopping (the skip of dofs at rest); every step agrees with the general
    /// path to round-off.
    #[test]
    fn test_radiation_blocks_replay_after_a_restore_mid_block() {
        for m in [3usize, 15, 16, 17, 64, 203] {
            let dt = 0.02;
            let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
            let k = Array3::from_shape_fn((m, 3, 3), |(s, i, j)| {
                ((s as f64) * 0.21 + (i * 3 + j) as f64).cos() * (-(s as f64) * 0.03).exp()
            });
            let irf = RadiationIrf { t, k };
            let mut state: u64 = 77 + m as u64;
            let mut rnd = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let steps = 3 * m + 70;
            // two histories; in each, dof 2 moves only in a burst, so its kernels stop and start
            let runs: Vec<Vec<[f64; 3]>> = (0..2)
                .map(|r| {
                    (0..steps)
                        .map(|s| {
                            let burst = (20 + 5 * r..40).contains(&s);
                            [rnd(), rnd(), if burst { rnd() } else { 0.0 }]
                        })
                        .collect()
                })
                .collect();
            let mut forces = [Vec::new(), Vec::new()];
            let mut saved = [Vec::new(), Vec::new()];
            for r in 0..2 {
                let mut rad = Radiation::from_irf(&irf, 3);
                for (s, v) in runs[r].iter().enumerate() {
                    let tt = s as f64 * dt;
                    let mut f = [0.0; 3];
                    rad.force(tt, v, &mut f).unwrap();
                    let mut g = [0.0; 3];
                    rad.force_general(tt, v, &mut g);
                    for i in 0..3 {
                        assert!(
                            (f[i] - g[i]).abs() <= 1e-12 * (1.0 + g[i].abs()),
                            "M = {m}, step {s}: {f:?} vs {g:?}"
                        );
                    }
                    forces[r].push(f);
                    saved[r].push(rad.history());
                    rad.commit(tt, v).unwrap();
                }
            }
            for from in [1, 5, 16 + 7, 2 * 16 + 15, m + 9] {
                for swap in [false, true] {
                    let mut back = Radiation::from_irf(&irf, 3);
                    if swap {
                        // the other history up to `from`, its force there cached
                        for s in 0..=from {
                            let mut f = [0.0; 3];
                            back.force(s as f64 * dt, &runs[1][s], &mut f).unwrap();
                            if s < from {
                                back.commit(s as f64 * dt, &runs[1][s]).unwrap();
                            }
                        }
                    }
                    back.set_history(&saved[0][from]).unwrap();
                    for s in from..steps {
                        let tt = s as f64 * dt;
                        let mut f = [0.0; 3];
                        back.force(tt, &runs[0][s], &mut f).unwrap();
                        assert_eq!(
                            f.map(f64::to_bits),
                            forces[0][s].map(f64::to_bits),
                            "M = {m}, restored at {from} (swap {swap}), step {s}"
                        );
                        back.commit(tt, &runs[0][s]).unwrap();
                    }
                }
            }
        }
    }

    /// The skipped zero history of a run's first IRF length (`committed_past`) changes no bit:
    /// the same run on a copy that restored the empty history (which takes the dot products in
    /// full) gives the same forces, bit for bit, at every step, through the first and second
    /// IRF lengths, for ring lengths around the 16-term blocks, a first commit off t = 0 and a
    /// kernel with exact zeros and negative values (products −0).
    #[test]
    fn test_radiation_zero_history_skip_changes_no_bit() {
        for m in [5, 16, 17, 31, 32, 33, 47, 100, 201] {
            let dt = 0.05;
            let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
            let k = Array3::from_shape_fn((m, 2, 2), |(s, i, j)| {
                if s % 7 == 3 {
                    0.0
                } else {
                    ((s as f64) * 0.37 + (i * 2 + j) as f64).sin() * (-(s as f64) * 0.02).exp()
                }
            });
            let irf = RadiationIrf { t, k };
            let mut skip = Radiation::from_irf(&irf, 2);
            let mut full = Radiation::from_irf(&irf, 2);
            full.set_history(&skip.history()).unwrap();
            let mut state: u64 = 4242 + m as u64;
            let mut rnd = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            for step in 0..(3 * m) {
                let tt = (step + 3) as f64 * dt;
                let v = [rnd(), if step % 5 == 0 { 0.0 } else { -rnd() }];
                let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
                skip.force(tt, &v, &mut a).unwrap();
                full.force(tt, &v, &mut b).unwrap();
                assert_eq!(
                    a.map(f64::to_bits),
                    b.map(f64::to_bits),
                    "M = {m}, step {step}: {a:?} vs {b:?}"
                );
                skip.commit(tt, &v).unwrap();
                full.commit(tt, &v).unwrap();
            }
        }
    }

    /// The general path (variable steps, off-grid times) against a direct evaluation of its
    /// definition (module docs): grid samples of the piecewise-linear committed history (the first
    /// commit at its own grid point), the interpolant from the last commit to (t, v) after it,
    /// q̇(t − τ_s) linear between grid samples, zero before the history; the trapezoid sum.
    /// Random steps of 0.3–2.3 Δ over several ring lengths, a third dof at rest: to round-off.
    #[test]
    fn test_radiation_general_path_matches_a_direct_sum() {
        let m = 23;
        let dt = 0.1;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
        let k = Array3::from_shape_fn((m, 3, 3), |(s, i, j)| {
            ((s as f64) * 0.4 + (i * 3 + j) as f64).cos() * (-(s as f64) * 0.08).exp()
        });
        let irf = RadiationIrf { t, k: k.clone() };
        let mut rad = Radiation::from_irf(&irf, 3);
        let mut state: u64 = 987;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut commits: Vec<(f64, [f64; 3])> = Vec::new();
        let mut tt = 0.0137;
        for step in 0..150 {
            let v = [rnd() - 0.5, rnd() - 0.5, 0.0];
            // the definition, evaluated directly
            let hist_at = |g: f64, now: f64, vnow: &[f64; 3], d: usize| -> f64 {
                let Some(&(t_last, v_last)) = commits.last() else {
                    return if g >= now - 1e-12 { vnow[d] } else { 0.0 };
                };
                if g > t_last {
                    let s = ((g - t_last) / (now - t_last)).clamp(0.0, 1.0);
                    return v_last[d] + s * (vnow[d] - v_last[d]);
                }
                let first = commits[0];
                let j0 = (first.0 / dt).floor();
                if g < j0 * dt - 1e-12 {
                    return 0.0;
                }
                if g < first.0 {
                    return first.1[d];
                }
                let w = commits
                    .windows(2)
                    .find(|w| g >= w[0].0 && g <= w[1].0)
                    .expect("inside the history");
                let s = (g - w[0].0) / (w[1].0 - w[0].0);
                w[0].1[d] + s * (w[1].1[d] - w[0].1[d])
            };
            let jt = (tt / dt + 1e-9).floor();
            let frac = tt / dt - jt;
            let mut want = [0.0; 3];
            for i in 0..3 {
                for j in 0..3 {
                    for s_ in 0..m {
                        let w = if s_ == 0 || s_ == m - 1 { 0.5 * dt } else { dt };
                        let u = if s_ == 0 {
                            v[j]
                        } else {
                            let lower = hist_at((jt - s_ as f64) * dt, tt, &v, j);
                            let upper = hist_at((jt - s_ as f64 + 1.0) * dt, tt, &v, j);
                            lower + frac * (upper - lower)
                        };
                        want[i] -= w * k[[s_, i, j]] * u;
                    }
                }
            }
            let mut got = [0.0; 3];
            rad.force(tt, &v, &mut got).unwrap();
            for i in 0..3 {
                assert!(
                    (got[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
                    "step {step}, t = {tt}: {got:?} vs {want:?}"
                );
            }
            rad.commit(tt, &v).unwrap();
            commits.push((tt, v));
            tt += dt * (0.3 + 2.0 * rnd());
        }
    }

    /// Sparsity (module docs): an axisymmetric-like 6-dof kernel set — surge/pitch and
    /// sway/roll coupled, heave alone, yaw dead (1e-29 of roll) with noise cross kernels of
    /// 1e-14 of heave, as in sphere.h5 — keeps exactly the 11 physical pairs; the dead dof's
    /// noise is dropped, a weak but live coupling (1e-6 of the bound) is kept.
    #[test]
    fn test_radiation_skips_dead_dofs_and_negligible_pairs() {
        let m = 50;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * 0.1).collect();
        let shape = |s: usize| (-(s as f64) * 0.1).exp();
        let peak: [f64; 6] = [2.8e5, 2.8e5, 9.7e4, 1.1e6, 1.1e6, 1e-23];
        let k = Array3::from_shape_fn((m, 6, 6), |(s, i, j)| {
            let v = match (i, j) {
                _ if i == j => peak[i],
                (0, 4) | (4, 0) | (1, 3) | (3, 1) => 5.5e5,
                (2, 0) | (0, 2) => 1e-6 * (peak[2] * peak[0]).sqrt(),
                (5, _) | (_, 5) => 1e-9,
                _ => 0.0,
            };
            v * shape(s)
        });
        let rad = Radiation::from_irf(&RadiationIrf { t, k }, 6);
        let mut pairs: Vec<(usize, usize)> = rad.kernels.iter().map(|k| (k.i, k.j)).collect();
        pairs.sort();
        assert_eq!(
            pairs,
            vec![
                (0, 0),
                (0, 2),
                (0, 4),
                (1, 1),
                (1, 3),
                (2, 0),
                (2, 2),
                (3, 1),
                (3, 3),
                (4, 0),
                (4, 4)
            ]
        );
        assert!(!rad.used_dof[5]);
    }

    /// Round-off on a locked dof (|q̇| ≤ 1e-10 of the fastest, [`REST_RELATIVE`]) counts as
    /// rest: the committed past is bit-identical to that of the same run with the locked dof
    /// exactly at rest (its kernels skipped), and the force is within 1e-13 relative (round-off of
    /// the two summation orders) of the unskipped general path.
    #[test]
    fn test_radiation_round_off_velocity_counts_as_rest() {
        let m = 200;
        let dt = 0.01;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
        let k = Array3::from_shape_fn((m, 2, 2), |(s, i, j)| {
            [[1e5, 3e4], [3e4, 2e6]][i][j] * (-(s as f64) * 0.02).exp() * ((s as f64) * 0.05).cos()
        });
        let irf = RadiationIrf { t, k };
        let (mut noisy, mut clean) = (Radiation::from_irf(&irf, 2), Radiation::from_irf(&irf, 2));
        let mut fmu_like = Radiation::from_irf(&irf, 2); // rest_relative 0, the FMU's default
        noisy.set_rest_relative(REST_RELATIVE);
        clean.set_rest_relative(REST_RELATIVE);
        for step in 0..500 {
            let tt = step as f64 * dt;
            let heave = (0.7 * tt).cos();
            let v_noisy = [heave, 5e-18 * ((step % 7) as f64 - 3.0)];
            let v_clean = [heave, 0.0];
            let (mut a, mut b, mut g) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            noisy.force(tt, &v_noisy, &mut a).unwrap();
            clean.force(tt, &v_clean, &mut b).unwrap();
            noisy.force_general(tt, &v_noisy, &mut g);
            for i in 0..2 {
                assert!(
                    (a[i] - g[i]).abs() <= 1e-13 * (1.0 + g[i].abs()),
                    "step {step}: {a:?} vs {g:?}"
                );
            }
            // the committed past (all but the current sample) is exactly the clean one
            assert_eq!(noisy.past, clean.past, "step {step}");
            noisy.commit(tt, &v_noisy).unwrap();
            clean.commit(tt, &v_clean).unwrap();
            fmu_like.commit(tt, &v_noisy).unwrap();
        }
        assert!(
            noisy.last_nonzero[1].is_none(),
            "the locked dof never counted as moving"
        );
        assert!(
            fmu_like.last_nonzero[1].is_some(),
            "without the relative threshold (the FMU) it does"
        );
    }

    /// Times accumulated as t += dt (the host's and the FMU's clocks) stay on the fast path for a
    /// long run: after 3·10⁵ steps t differs from j·Δ by far more than 1e-9 grid units
    /// absolute, and the fast path must still be taken (the cached past is keyed at that step) and
    /// agree with the general path.
    #[test]
    fn test_radiation_accumulated_time_stays_on_fast_path() {
        let m = 40;
        let dt = 0.01;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * dt).collect();
        let k = Array3::from_shape_fn((m, 1, 1), |(s, _, _)| (-(s as f64) * 0.1).exp());
        let mut rad = Radiation::from_irf(&RadiationIrf { t, k }, 1);
        let mut tt = 0.0f64;
        let mut worst_drift = 0.0f64;
        for step in 0..300_000u64 {
            let v = [(0.37 * tt).sin()];
            let mut f = [0.0];
            rad.force(tt, &v, &mut f).unwrap();
            if step > 1 {
                assert_eq!(
                    rad.past_key.map(|k| k.0),
                    Some(step as i64),
                    "step {step}: t = {tt} left the fast path"
                );
            }
            if step % 50_000 == 7 {
                let mut g = [0.0];
                rad.force_general(tt, &v, &mut g);
                assert!(
                    (f[0] - g[0]).abs() <= 1e-9 * (1.0 + g[0].abs()),
                    "step {step}: {f:?} vs {g:?}"
                );
            }
            worst_drift = worst_drift.max((tt / dt - step as f64).abs());
            rad.commit(tt, &v).unwrap();
            tt += dt;
        }
        assert!(
            worst_drift > 1e-9,
            "the test must reach a drift the old absolute test refused ({worst_drift:e})"
        );
    }

    /// Fuzz findings fmu_state/fmi_sequence (i64 overflow in `force_general` at 428, 469, 473):
    /// a commit at t = 0, then forces and commits at t = 3.3e299 … 2e300 (t/Δ far beyond i64), at
    /// −1e300 run without overflow, give finite forces, and a restored history whose last grid
    /// index is beyond ±2^53 is refused naming it.
    #[test]
    fn test_radiation_extreme_times_do_not_overflow() {
        let m = 20;
        let t: Vec<f64> = (0..m).map(|i| i as f64 * 0.1).collect();
        let k = Array3::from_shape_fn((m, 1, 1), |(s, _, _)| (-(s as f64) * 0.2).exp());
        let irf = RadiationIrf { t, k };
        let mut rad = Radiation::from_irf(&irf, 1);
        let mut out = [0.0];
        rad.commit(0.0, &[1.0]).unwrap();
        for tt in [3.3e299, 1e300, 2e300] {
            rad.force(tt, &[0.5], &mut out).unwrap();
            assert!(out[0].is_finite(), "{tt}: {}", out[0]);
            let _ = rad.commit(tt, &[0.5]);
        }
        let mut back = Radiation::from_irf(&irf, 1);
        back.force(-1e300, &[0.5], &mut out).unwrap();
        assert!(out[0].is_finite());
        let mut h = rad.history();
        h.last_grid = Some(i64::MAX - 3);
        let e = back
            .set_history(&h)
            .expect_err("a grid index beyond 2^53 must be refused");
        assert!(e.to_string().contains("last grid index"), "{e}");
        h.last_grid = Some(MAX_GRID_INDEX);
        back.set_history(&h).unwrap();
        back.force(3e300, &[0.5], &mut out).unwrap();
        assert!(out[0].is_finite());
    }
}
