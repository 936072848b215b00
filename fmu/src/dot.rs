//! The dot product Σ_k a_k b_k of the radiation convolution, the IRF cosine transform and the
//! excitation fast path — the innermost loop of a run.
//!
//! Summation order (fixed, the same on every machine): sixteen partial sums
//! s_l = Σ_{q} a_{16q+l} b_{16q+l}, l = 0..15, over the full blocks of 16; then
//! ((s_l + s_{l+4}) + (s_{l+8} + s_{l+12})) for l = 0..3, then (r_0 + r_1) + (r_2 + r_3), then
//! the tail (k ≥ 16·⌊n/16⌋) added in order. Sixteen independent sums keep the adder
//! pipelines full (four 4-wide vectors), where one running sum would wait on each addition.
//! On x86-64 CPUs with AVX2 (detected at run time) the same operations run on 4-wide vectors —
//! every product and every sum is the same IEEE operation as in the portable loop (no fused
//! multiply-add), so both paths give bit-identical results and a run is reproducible across
//! machines.

/// Σ a_k b_k over the common length of `a` and `b` (see the module docs for the order).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    #[cfg(target_arch = "x86_64")]
    {
        if n >= 16 && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: dot_avx2's only requirement is AVX2 support, checked just above at run
            // time; `a` and `b` are slices of the same length n.
            return unsafe { dot_avx2(a, b) };
        }
    }
    dot_portable(a, b)
}

/// The portable loop (the reference order of the module docs).
pub fn dot_portable(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 16];
    let mut ca = a.chunks_exact(16);
    let mut cb = b.chunks_exact(16);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for l in 0..16 {
            s[l] += x[l] * y[l];
        }
    }
    let r: [f64; 4] = std::array::from_fn(|l| (s[l] + s[l + 4]) + (s[l + 8] + s[l + 12]));
    let mut total = (r[0] + r[1]) + (r[2] + r[3]);
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        total += x * y;
    }
    total
}

/// The AVX2 loop: vector q holds the partial sums s_{4q..4q+3}.
///
/// # Safety
///
/// The CPU must support AVX2 (`is_x86_feature_detected!("avx2")`). Any slices are fine: only the
/// first min(a.len(), b.len()) values are read.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dot_avx2(a: &[f64], b: &[f64]) -> f64 {
    use std::arch::x86_64::*;
    let n = a.len().min(b.len());
    let blocks = n / 16;
    let (pa, pb) = (a.as_ptr(), b.as_ptr());
    let mut v = [_mm256_setzero_pd(); 4];
    for q in 0..blocks {
        for (w, acc) in v.iter_mut().enumerate() {
            let o = 16 * q + 4 * w;
            // SAFETY: o + 3 ≤ 16·blocks − 1 < n ≤ a.len(), so the 4 values a[o..o + 4] are
            // in bounds; loadu has no alignment requirement.
            let x = unsafe { _mm256_loadu_pd(pa.add(o)) };
            // SAFETY: as for `x`: o + 3 < n ≤ b.len().
            let y = unsafe { _mm256_loadu_pd(pb.add(o)) };
            *acc = _mm256_add_pd(*acc, _mm256_mul_pd(x, y));
        }
    }
    // lane l of (v0 + v1) + (v2 + v3) is (s_l + s_{l+4}) + (s_{l+8} + s_{l+12})
    let r = _mm256_add_pd(_mm256_add_pd(v[0], v[1]), _mm256_add_pd(v[2], v[3]));
    let mut lanes = [0.0f64; 4];
    // SAFETY: `lanes` holds 4 f64, the 32 bytes storeu writes (no alignment requirement).
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), r) };
    let mut total = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
    for k in 16 * blocks..n {
        total += a[k] * b[k];
    }
    total
}

/// Lanes of one convolution block: the number of consecutive time steps whose committed pasts
/// [`lag_lanes`] sums in one pass over a kernel.
pub const LANES: usize = 16;

/// The committed pasts of [`LANES`] consecutive steps in one pass over a kernel `k`:
///
///   out_b = Σ_{s=1}^{s_max} k_s · w_{base − s + b},  b = 0..LANES−1,
///
/// with `w` a history laid out forward in time (w_x the sample of grid index x − base + the
/// block's first step; the entries at and after `base` are the block's future, +0.0, so lane b
/// takes only the lags s > b). Each k_s is read once for all lanes, so a kernel longer than the
/// cache streams from memory once per block instead of once per step.
///
/// Summation order (fixed, the same on every machine): per lane two running sums from +0.0, the
/// odd lags s = 1, 3, 5, … in one and the even lags in the other, in increasing s; then
/// out_b = odd_b + even_b. With AVX2 (detected at run time) the lanes run on 4-wide vectors,
/// every product and sum the same IEEE operation as in the portable loop (no fused multiply-add),
/// so both give the same bits.
///
/// Panics when `base < s_max`, `k.len() ≤ s_max` or `w.len() < base + LANES − 1` (a caller's bug;
/// the radiation sizes its buffers for it).
#[inline]
pub fn lag_lanes(k: &[f64], w: &[f64], base: usize, s_max: usize) -> [f64; LANES] {
    assert!(
        base >= s_max && k.len() > s_max && w.len() + 1 >= base + LANES,
        "lag_lanes: base {base}, s_max {s_max}, k {} and w {} values",
        k.len(),
        w.len()
    );
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: lag_lanes_avx2's only requirement is AVX2 support, checked just above at
            // run time; the slice bounds were asserted above and are checked again inside.
            return unsafe { lag_lanes_avx2(k, w, base, s_max) };
        }
    }
    lag_lanes_body(k, w, base, s_max)
}

/// The portable loop of [`lag_lanes`] (the reference order of its docs).
#[inline(always)]
pub fn lag_lanes_body(k: &[f64], w: &[f64], base: usize, s_max: usize) -> [f64; LANES] {
    let mut odd = [0.0f64; LANES];
    let mut even = [0.0f64; LANES];
    if s_max > 0 {
        // lag s reads w[base − s .. base − s + LANES]: the windows of this slice, last first
        let mut windows = w[base - s_max..base + LANES - 1].windows(LANES).rev();
        let mut ks = k[1..=s_max].iter();
        while let (Some(&ko), Some(wo)) = (ks.next(), windows.next()) {
            let wo: &[f64; LANES] = wo.try_into().expect("windows of LANES values");
            for b in 0..LANES {
                odd[b] += ko * wo[b];
            }
            let (Some(&ke), Some(we)) = (ks.next(), windows.next()) else {
                break;
            };
            let we: &[f64; LANES] = we.try_into().expect("windows of LANES values");
            for b in 0..LANES {
                even[b] += ke * we[b];
            }
        }
    }
    std::array::from_fn(|b| odd[b] + even[b])
}

/// [`lag_lanes_body`] compiled for AVX2 (the compiler keeps each lane's operations in order:
/// Rust never contracts a product and a sum into a fused multiply-add).
///
/// # Safety
///
/// The CPU must support AVX2 (`is_x86_feature_detected!("avx2")`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn lag_lanes_avx2(k: &[f64], w: &[f64], base: usize, s_max: usize) -> [f64; LANES] {
    lag_lanes_body(k, w, base, s_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dispatched (AVX2 where available) and the portable loop agree bit for bit on random
    /// data of every length 0..200 (all tail lengths, both sides of the 16-block: the same order
    /// of operations), and on integer data (summed exactly in any order) both give the exact
    /// value, so no element is dropped or counted twice.
    #[test]
    fn test_dot_paths_bit_identical_and_exact_on_integers() {
        let mut x = 0x9e3779b97f4a7c15u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in 0..200 {
            let a: Vec<f64> = (0..n).map(|_| rnd() * 1e3).collect();
            let b: Vec<f64> = (0..n).map(|_| rnd() * 1e-2).collect();
            assert_eq!(
                dot(&a, &b).to_bits(),
                dot_portable(&a, &b).to_bits(),
                "n = {n}"
            );
            let ia: Vec<f64> = (0..n).map(|k| (k as f64) - 50.0).collect();
            let ib: Vec<f64> = (0..n).map(|k| (3 * k % 7) as f64).collect();
            let exact: i64 = (0..n as i64).map(|k| (k - 50) * (3 * k % 7)).sum();
            assert_eq!(dot(&ia, &ib), exact as f64, "n = {n}");
        }
        // unequal lengths: the common prefix
        assert_eq!(dot(&[1.0, 2.0, 3.0], &[4.0, 5.0]), 14.0);
    }

    /// [`lag_lanes`]: the dispatched and the portable loop give the same bits, and on integer
    /// data (exact in any order) each lane is its definition — lags s = 1..s_max, the future
    /// (+0.0 from `base` on) dropping the lags s ≤ b — for odd and even s_max and s_max 0.
    #[test]
    fn test_lag_lanes_paths_bit_identical_and_exact_on_integers() {
        let mut x = 0x2545f4914f6cdd1du64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for m in [1usize, 2, 3, 5, 16, 17, 40, 401] {
            let base = m;
            let mut w: Vec<f64> = (0..base + LANES - 1).map(|_| rnd()).collect();
            w[base..].iter_mut().for_each(|v| *v = 0.0);
            let k: Vec<f64> = (0..m).map(|_| rnd() * 1e4).collect();
            for s_max in [0, m / 2, m - 1] {
                let a = lag_lanes(&k, &w, base, s_max);
                let b = lag_lanes_body(&k, &w, base, s_max);
                assert_eq!(
                    a.map(f64::to_bits),
                    b.map(f64::to_bits),
                    "m {m}, s_max {s_max}"
                );
                let wi: Vec<f64> = (0..w.len())
                    .map(|i| if i < base { (i % 11) as f64 - 5.0 } else { 0.0 })
                    .collect();
                let ki: Vec<f64> = (0..m).map(|s| ((7 * s) % 13) as f64 - 6.0).collect();
                let got = lag_lanes(&ki, &wi, base, s_max);
                for (lane, g) in got.iter().enumerate() {
                    let want: f64 = (1..=s_max)
                        .filter(|&s| s > lane)
                        .map(|s| ki[s] * wi[base - s + lane])
                        .sum();
                    assert_eq!(*g, want, "m {m}, s_max {s_max}, lane {lane}");
                }
            }
        }
    }

    /// Against a compensated (Neumaier) sum: relative error at round-off level for a long
    /// convolution-like product (K(τ) decaying, q̇ oscillating).
    #[test]
    fn test_dot_accuracy() {
        let n = 6001;
        let a: Vec<f64> = (0..n)
            .map(|k| (-(k as f64) * 1e-3).exp() * (k as f64 * 0.01).cos())
            .collect();
        let b: Vec<f64> = (0..n).map(|k| (k as f64 * 0.0123).sin()).collect();
        let (mut s, mut c) = (0.0f64, 0.0f64);
        for (x, y) in a.iter().zip(&b) {
            let p = x * y;
            let t = s + p;
            c += if s.abs() >= p.abs() {
                (s - t) + p
            } else {
                (p - t) + s
            };
            s = t;
        }
        let exact = s + c;
        let scale: f64 = a.iter().zip(&b).map(|(x, y)| (x * y).abs()).sum();
        assert!(
            (dot(&a, &b) - exact).abs() <= 1e-14 * scale,
            "{} vs {exact}",
            dot(&a, &b)
        );
    }
}
