//! Linear (Airy) dispersion relation: the wavenumber of a wave of angular frequency ω.

/// Wavenumber k (rad/m) of a linear wave of angular frequency `omega` (rad/s) in water of depth
/// `depth` (m; `None` = infinite) under gravity `g` (m/s²), solving
///
/// ```text
/// ω² = g k tanh(k h)
/// ```
///
/// - Infinite depth (`None`, or `Some(∞)`): k = ω²/g.
/// - ω = 0: k = 0. k is even in ω (only ω² enters).
/// - Finite depth: in y = k h the equation is F(y) = y tanh y − α = 0 with α = ω² h / g.
///   Start from Guo's explicit approximation (Guo 2002, max error 0.75 %)
///   y₀ = α (1 − exp(−x^{5/2}))^{−2/5}, x = ω √(h/g) = √α
///   (→ √α in shallow water, → α in deep),
///   then Newton y ← y − F/F′ with F′(y) = tanh y + y (1 − tanh² y)
///   until |Δy| ≤ 4 ε y.
///   F is increasing for y > 0 so the root is unique; from y₀ Newton converges in ≤ 4 steps for
///   all α. For α > 20, tanh(α) rounds to 1 and y = α (deep water) exactly.
///
/// The caller validates h > 0 and g > 0 (see [`super::WaveField::new`]).
pub fn wavenumber(omega: f64, depth: Option<f64>, g: f64) -> f64 {
    let w2 = omega * omega;
    if w2 == 0.0 {
        return 0.0;
    }
    let k_deep = w2 / g;
    let h = match depth {
        Some(h) if h.is_finite() => h,
        _ => return k_deep,
    };
    let alpha = k_deep * h;
    if alpha > 20.0 {
        // tanh(y) == 1.0 in f64 for y ≥ 20 (1 − tanh 20 ≈ 8e−18 < ε/2), so y = α.
        return k_deep;
    }
    let x = alpha.sqrt();
    // 1 − exp(−x^{5/2}) via expm1 so that very shallow water (x → 0) keeps its precision.
    let mut y = alpha / (-(-x.powf(2.5)).exp_m1()).powf(0.4);
    for _ in 0..50 {
        let th = y.tanh();
        let f = y * th - alpha;
        let df = th + y * (1.0 - th * th);
        let dy = f / df;
        y -= dy;
        if dy.abs() <= 4.0 * f64::EPSILON * y {
            break;
        }
    }
    y / h
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn test_waves_dispersion_deep_limit() {
        // Deep water: k = ω²/g exactly for None, and for kh ≫ 1 the finite-depth root tends to
        // it (tanh(kh) − 1 ≈ −2e^{−2kh}, so at kh ≈ 10 the relative difference is
        // < 1e-8).
        for &w in &[0.2, 0.5, 1.0, 2.0, 6.0] {
            assert_eq!(wavenumber(w, None, G), w * w / G);
            assert_eq!(wavenumber(w, Some(f64::INFINITY), G), w * w / G);
            let h = 10.0 / (w * w / G); // kh ≈ 10
            let k = wavenumber(w, Some(h), G);
            assert!(((k - w * w / G) / k).abs() < 1e-8, "w={w} k={k}");
        }
        // Even in ω, zero at ω = 0.
        assert_eq!(wavenumber(0.0, Some(30.0), G), 0.0);
        assert_eq!(wavenumber(0.0, None, G), 0.0);
        assert_eq!(
            wavenumber(-1.3, Some(30.0), G),
            wavenumber(1.3, Some(30.0), G)
        );
    }

    #[test]
    fn test_waves_dispersion_shallow_limit() {
        // Shallow water (kh ≪ 1): phase speed c = ω/k → √(g h); tanh(kh) ≈ kh − (kh)³/3
        // gives c/√(gh) ≈ 1 − (kh)²/6, so at kh ≈ 1e-3 the ratio is within 1e-6 of 1.
        for &h in &[0.5, 5.0, 50.0] {
            let c0 = (G * h).sqrt();
            let k_target: f64 = 1e-3 / h;
            let w = k_target * c0;
            let k = wavenumber(w, Some(h), G);
            let c = w / k;
            assert!((c / c0 - 1.0).abs() < 1e-6, "h={h}: c={c} sqrt(gh)={c0}");
            // And the next term of the expansion: 1 − c/√(gh) ≈ (kh)²/6.
            let kh = k * h;
            assert!(((1.0 - c / c0) / (kh * kh / 6.0) - 1.0).abs() < 1e-3);
        }
        // Extremely shallow: α = 1e-20 must not lose precision (expm1 in the start value).
        let h = 1.0;
        let w = 1e-10 * (G / h).sqrt();
        let k = wavenumber(w, Some(h), G);
        assert!((w / k / (G * h).sqrt() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn test_waves_dispersion_residual() {
        // The root satisfies ω² = g k tanh(kh) to < 1e-12 relative for ω from very long to very
        // short waves and depths from 1 m to 5 km (a Newton solution is good to a few ε).
        let omegas = [0.005, 0.05, 0.2, 0.5, 1.0, 1.5, 2.5, 5.0, 12.0];
        let depths = [1.0, 10.9, 50.0, 200.0, 5000.0];
        for &h in &depths {
            for &w in &omegas {
                let k = wavenumber(w, Some(h), G);
                let res = (G * k * (k * h).tanh() - w * w) / (w * w);
                assert!(res.abs() < 1e-12, "w={w} h={h} k={k} residual={res}");
                assert!(
                    k >= w * w / G * (1.0 - 1e-15),
                    "finite depth k is never below deep-water k"
                );
            }
        }
        // An intermediate-depth value checked against bisection on the same equation.
        let (w, h) = (0.8, 20.0);
        let (mut lo, mut hi) = (0.0_f64, 10.0_f64); // F(0) < 0 < F(10)
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if G * mid * (mid * h).tanh() > w * w {
                hi = mid
            } else {
                lo = mid
            }
        }
        assert!((wavenumber(w, Some(h), G) - 0.5 * (lo + hi)).abs() < 1e-14);
    }
}
