//! Generalized-α parameters (Chung & Hulbert 1993; on Lie groups: Brüls, Cardona & Arnold 2012)
//! from the spectral radius at infinite frequency ρ∞ ∈ [0, 1]:
//!
//!   α_m = (2ρ∞ − 1)/(ρ∞ + 1),  α_f = ρ∞/(ρ∞ + 1),  γ = ½ + α_f − α_m,  β = ¼(γ + ½)².
//!
//! One step from t_n to t_{n+1} = t_n + h, unknowns a_{n+1} (true acceleration) and λ:
//!   (1 − α_m) ā_{n+1} + α_m ā_n = (1 − α_f) a_{n+1} + α_f a_n,
//!   v_{n+1} = v_n + h[(1 − γ) ā_n + γ ā_{n+1}],
//!   Δq = h v_n + h²[(½ − β) ā_n + β ā_{n+1}],   q_{n+1} = q_n ∘ exp(Δq),
//!   M(q_{n+1}) a_{n+1} + Φ_qᵀ λ = Q(t_{n+1}, q_{n+1}, v_{n+1}),   Φ(q_{n+1}) = 0.
//! Second-order accurate for any ρ∞; ρ∞ = 1 is the trapezoidal rule (no dissipation); the
//! constraints hold exactly at position level (index 3). With c_a = (1 − α_f)/(1 − α_m), the
//! Newton matrix is [[M + hγc_a C + h²βc_a K, Φ_qᵀ], [Φ_q, 0]] with the constraint rows scaled by
//! 1/(h²βc_a).

/// Integrator coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneralizedAlpha {
    /// α_m = (2ρ∞ − 1)/(ρ∞ + 1), the weight of ā_n in the acceleration average; in [−1, ½].
    pub alpha_m: f64,
    /// α_f = ρ∞/(ρ∞ + 1), the weight of a_n in the force average; in [0, ½].
    pub alpha_f: f64,
    /// γ = ½ + α_f − α_m, the velocity-update weight (Newmark γ).
    pub gamma: f64,
    /// β = ¼(γ + ½)², the position-update weight (Newmark β).
    pub beta: f64,
}

impl GeneralizedAlpha {
    /// Coefficients for ρ∞ (clamped to [0, 1]).
    pub fn new(rho_inf: f64) -> Self {
        let r = rho_inf.clamp(0.0, 1.0);
        let alpha_m = (2.0 * r - 1.0) / (r + 1.0);
        let alpha_f = r / (r + 1.0);
        let gamma = 0.5 + alpha_f - alpha_m;
        let beta = 0.25 * (gamma + 0.5).powi(2);
        GeneralizedAlpha {
            alpha_m,
            alpha_f,
            gamma,
            beta,
        }
    }

    /// c_a = ∂ā_{n+1}/∂a_{n+1} = (1 − α_f)/(1 − α_m).
    pub fn c_a(&self) -> f64 {
        (1.0 - self.alpha_f) / (1.0 - self.alpha_m)
    }
}
