//! The induction factors of a blade element at an inflow angle φ (blade-element momentum, the
//! forms of Ning 2014, as CCBlade's): with the local solidity σ′ = B c/(2π r), the force
//! coefficients normal and tangential to the rotor plane c_n = C_l cos φ + C_d sin φ,
//! c_t = C_l sin φ − C_d cos φ, and the loss factor F,
//!
//! ```text
//! k = σ′ c_n / (4 F sin²φ),   k′ = σ′ c_t / (4 F sin φ cos φ),
//! a = k/(1 + k)                      (momentum, φ > 0, k ≤ 2/3),
//! a from Buhl's empirical C_T(a)     (φ > 0, k > 2/3: the turbulent-wake state),
//! a = k/(k − 1) (k > 1), else 0      (φ < 0: the propeller brake),
//! a′ = k′/(1 − k′).
//! ```
//!
//! Buhl's relation (2005), continuous with the momentum one at a = 0.4,
//! C_T = 8/9 + (4F − 40/9)a + (50/9 − 4F)a², solved for a: with g₁ = 2Fk − (10/9 − F),
//! g₂ = 2Fk − F(4/3 − F), g₃ = 2Fk − (25/9 − 2F), a = (g₁ − √g₂)/g₃
//! (a = 1 − 1/(2√g₂) where g₃ = 0).

/// The induction at one inflow angle: a, a′ and the k, k′ of the module docs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Induction {
    /// Axial induction a (momentum, Buhl or propeller-brake branch of the module docs).
    pub a: f64,
    /// Tangential induction a′ = k′/(1 − k′).
    pub ap: f64,
    /// k = σ′ c_n / (4 F sin²φ).
    pub k: f64,
    /// k′ = σ′ c_t / (4 F sin φ cos φ).
    pub kp: f64,
}

/// The induction factors at φ (module docs) for σ′, c_n, c_t and F (F > 0).
pub fn induction(phi: f64, sigma: f64, cn: f64, ct: f64, f: f64) -> Induction {
    let (s, c) = phi.sin_cos();
    let k = sigma * cn / (4.0 * f * s * s);
    let kp = sigma * ct / (4.0 * f * s * c);
    let a = if phi > 0.0 {
        if k <= 2.0 / 3.0 {
            k / (1.0 + k)
        } else {
            let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
            let g2 = (2.0 * f * k - f * (4.0 / 3.0 - f)).max(0.0);
            let g3 = 2.0 * f * k - (25.0 / 9.0 - 2.0 * f);
            if g3.abs() < 1e-6 {
                1.0 - 1.0 / (2.0 * g2.sqrt())
            } else {
                (g1 - g2.sqrt()) / g3
            }
        }
    } else if k > 1.0 {
        k / (k - 1.0)
    } else {
        0.0
    };
    Induction {
        a,
        ap: kp / (1.0 - kp),
        k,
        kp,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Below the switch the momentum relation C_T = 4a(1 − a)F holds with
    /// C_T = σ′c_n (1 − a)²/sin²φ (the element's thrust); above it Buhl's C_T(a); the two
    /// meet at k = 2/3 (a = 0.4).
    #[test]
    fn test_aero_induction_momentum_and_buhl() {
        let (phi, f) = (0.3f64, 0.9);
        for sigma in [0.01, 0.03, 0.05] {
            let cn = 1.0;
            let ind = induction(phi, sigma, cn, 0.1, f);
            let ct_blade = sigma * cn * (1.0 - ind.a).powi(2) / phi.sin().powi(2);
            if ind.k <= 2.0 / 3.0 {
                assert!(
                    (ct_blade - 4.0 * ind.a * (1.0 - ind.a) * f).abs() < 1e-12,
                    "σ {sigma}: {ct_blade} vs {}",
                    4.0 * ind.a * (1.0 - ind.a) * f
                );
            }
        }
        // Buhl: C_T(a) = 8/9 + (4F − 40/9) a + (50/9 − 4F) a² with C_T = 4Fk(1 − a)²
        let (s, c) = phi.sin_cos();
        for k in [0.8, 1.2, 2.0] {
            let sigma = k * 4.0 * f * s * s;
            let ind = induction(phi, sigma, 1.0, 0.0, f);
            let a = ind.a;
            let ct = 4.0 * f * k * (1.0 - a).powi(2);
            let buhl = 8.0 / 9.0 + (4.0 * f - 40.0 / 9.0) * a + (50.0 / 9.0 - 4.0 * f) * a * a;
            assert!(
                (ct - buhl).abs() < 1e-12 && a > 0.4,
                "k {k}: a {a}, {ct} vs {buhl}"
            );
            let _ = c;
        }
        // continuity at k = 2/3
        let lo = induction(phi, (2.0 / 3.0 - 1e-9) * 4.0 * f * s * s, 1.0, 0.0, f).a;
        let hi = induction(phi, (2.0 / 3.0 + 1e-9) * 4.0 * f * s * s, 1.0, 0.0, f).a;
        assert!(
            (lo - 0.4).abs() < 1e-8 && (hi - lo).abs() < 1e-6,
            "{lo} {hi}"
        );
    }
}
