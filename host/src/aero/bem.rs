//! Blade-element momentum at one blade section, by Ning's residual (Ning 2014, "A simple
//! solution method for the blade element momentum equations with guaranteed convergence"): the
//! inflow angle φ is the root of
//!
//! ```text
//! R(φ) = sin φ / (1 − a(φ)) − cos φ (1 − k′(φ)) / λ_r   (φ > 0: momentum and Buhl)
//! R(φ) = sin φ (1 − k(φ)) − cos φ (1 − k′(φ)) / λ_r      (φ < 0: propeller brake)
//! ```
//!
//! with λ_r = V_y/V_x, the local speed ratio of the velocities normal to the rotor plane (V_x,
//! positive downwind) and in it (V_y, the blade's speed into the air), and a, k, k′ of
//! [`super::induction`] with C_l, C_d at α = φ − θ (θ = twist + pitch) and the loss factor of
//! [`super::losses`]. A root lies in (0, π/2] for a turbine section; else in [−π/4, 0) or in
//! [π/2, π) (Ning's brackets, searched in that order), found by Brent's method
//! ([`super::root`]). The loads per unit span follow from the relative speed
//! W² = (V_x (1 − a))² + (V_y (1 + a′))²: normal to the rotor plane N′ = ½ ρ W² c c_n,
//! tangential (driving the rotor) T′ = ½ ρ W² c c_t.
//!
//! Options as AeroDyn's (defaults: all on, the IEA 15 MW deck's): `TipLoss`, `HubLoss`,
//! `TanInd` (a′), `AIDrag` and `TIDrag` (C_d in k and k′), `SkewMod = 2` (Pitt & Peters,
//! applied by the rotor loads of a run, [`super::skew`]). A section at or beyond the tip or the
//! hub with that loss on (F = 0 there) carries no load; a section with V_x ≤ 0 or V_y ≤ 0 (flow
//! from behind, or a blade moving backwards through it) takes no induction (a = a′ = 0,
//! φ = atan2(V_x, V_y)).

use super::induction::induction;
use super::losses::prandtl;
use super::polar::Polar;
use super::root::brent;
use std::f64::consts::PI;

/// AeroDyn's BEM switches (module docs). Default: all true.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BemOptions {
    /// Prandtl's tip loss F_tip ([`super::losses`]; AeroDyn's `TipLoss`, default true).
    pub tip_loss: bool,
    /// Prandtl's hub loss F_hub ([`super::losses`]; AeroDyn's `HubLoss`, default true).
    pub hub_loss: bool,
    /// The tangential induction a′ (AeroDyn's `TanInd`, default true; false: a′ = 0).
    pub tangential_induction: bool,
    /// C_d in the axial induction's c_n = C_l cos φ + C_d sin φ (AeroDyn's `AIDrag`, default
    /// true; the loads always include it).
    pub drag_in_axial_induction: bool,
    /// C_d in the tangential induction's c_t = C_l sin φ − C_d cos φ (AeroDyn's `TIDrag`,
    /// default true; the loads always include it).
    pub drag_in_tangential_induction: bool,
    /// Pitt & Peters' skewed-wake correction in a run's rotor loads ([`super::skew`]; the steady
    /// [`super::rotor::Rotor::performance`], CCBlade's model, leaves it out).
    pub skewed_wake: bool,
}

impl Default for BemOptions {
    fn default() -> Self {
        BemOptions {
            tip_loss: true,
            hub_loss: true,
            tangential_induction: true,
            drag_in_axial_induction: true,
            drag_in_tangential_induction: true,
            skewed_wake: true,
        }
    }
}

/// The section's loads with its axial induction replaced by `a` (a′ and F kept): the inflow
/// angle φ = atan2(V_x (1 − a), V_y (1 + a′)) and the loads at it (a skewed-wake correction).
pub fn with_axial_induction(
    sec: &Section,
    polar: &Polar,
    vx: f64,
    vy: f64,
    rho: f64,
    sol: &SectionSolution,
    a: f64,
) -> SectionSolution {
    let phi = (vx * (1.0 - a)).atan2(vy * (1.0 + sol.ap));
    section_loads(sec, polar, vx, vy, rho, phi, a, sol.ap, sol.f)
}

/// One section of a rotor of `blades` blades with tip and hub radii `r_tip`, `r_hub`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Radius along the blade from the rotor axis (m).
    pub r: f64,
    /// Chord (m).
    pub chord: f64,
    /// θ = twist + pitch (rad, positive toward feather: a larger θ lowers α = φ − θ).
    pub theta: f64,
    /// The rotor's number of blades B (a count, as f64 for the solidity and the losses).
    pub blades: f64,
    /// The rotor's tip radius R from the rotor axis (m), for the tip loss.
    pub r_tip: f64,
    /// The rotor's hub radius R_hub from the rotor axis (m), for the hub loss.
    pub r_hub: f64,
}

/// The converged state of a section and its loads per unit span.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SectionSolution {
    /// Inflow angle φ (rad): the angle of the relative flow W out of the rotor plane.
    pub phi: f64,
    /// Angle of attack α = φ − θ (rad).
    pub alpha: f64,
    /// Axial induction a (the relative slowing of V_x at the rotor).
    pub a: f64,
    /// Tangential induction a′ (0 with `tangential_induction` off).
    pub ap: f64,
    /// Loss factor F = F_tip F_hub (1 without losses; 0 at a section without load).
    pub f: f64,
    /// Lift coefficient C_l at α (the airfoil's polar).
    pub cl: f64,
    /// Drag coefficient C_d at α.
    pub cd: f64,
    /// Pitching-moment coefficient C_m at α (about the quarter chord).
    pub cm: f64,
    /// Relative speed W (m/s).
    pub w: f64,
    /// Normal (thrust) force per unit span N′ (N/m, along V_x: normal to the element's plane,
    /// downwind positive).
    pub np: f64,
    /// Tangential (torque) force per unit span T′ (N/m, positive driving the rotor).
    pub tp: f64,
}

/// φ's root-finding tolerance (rad).
pub const PHI_TOLERANCE: f64 = 1e-10;

/// R(φ) of the module docs, with the induction it implies (None where F = 0).
fn residual(
    phi: f64,
    sec: &Section,
    polar: &Polar,
    vx: f64,
    vy: f64,
    o: &BemOptions,
) -> (f64, Option<(f64, f64, f64)>) {
    let sigma = sec.blades * sec.chord / (2.0 * PI * sec.r);
    let c = polar.at(phi - sec.theta);
    let (s, co) = phi.sin_cos();
    let cn = c.cl * co
        + if o.drag_in_axial_induction {
            c.cd * s
        } else {
            0.0
        };
    let ct = c.cl * s
        - if o.drag_in_tangential_induction {
            c.cd * co
        } else {
            0.0
        };
    let f = prandtl(
        sec.blades, sec.r, sec.r_tip, sec.r_hub, phi, o.tip_loss, o.hub_loss,
    );
    if !(f > 0.0) {
        return (f64::NAN, None);
    }
    let ind = induction(phi, sigma, cn, ct, f);
    let kp = if o.tangential_induction { ind.kp } else { 0.0 };
    let lambda = vy / vx;
    let r = if phi > 0.0 {
        s / (1.0 - ind.a) - co * (1.0 - kp) / lambda
    } else {
        s * (1.0 - ind.k) - co * (1.0 - kp) / lambda
    };
    (r, Some((ind.a, kp / (1.0 - kp), f)))
}

/// Half-width of the bracket around a previous solution's φ that [`solve_section_near`] tries
/// first (rad).
pub const NEAR_BRACKET: f64 = 0.03;

/// [`solve_section`] started near `guess`, the section's φ at the last time step: Brent's
/// method on [guess − δ, guess + δ] (δ = [`NEAR_BRACKET`], within (0, π/2)) when R changes
/// sign there — a few residual evaluations instead of a dozen on a slowly changing inflow —
/// else the full search. The root found is within the tolerance of the full search's (the same root
/// while R has one root in (0, π/2), the turbine case).
pub fn solve_section_near(
    sec: &Section,
    polar: &Polar,
    vx: f64,
    vy: f64,
    rho: f64,
    o: &BemOptions,
    guess: f64,
) -> SectionSolution {
    let eps = 1e-6;
    let usable = vx > 0.0
        && vy > 0.0
        && guess > eps
        && guess < PI / 2.0
        && !((o.hub_loss && sec.r <= sec.r_hub) || (o.tip_loss && sec.r >= sec.r_tip));
    if usable {
        let (lo, hi) = (
            (guess - NEAR_BRACKET).max(eps),
            (guess + NEAR_BRACKET).min(PI / 2.0),
        );
        let f = |phi: f64| residual(phi, sec, polar, vx, vy, o).0;
        // brent refuses a bracket without a sign change (None): then the full search
        if let Some(phi) = brent(f, lo, hi, PHI_TOLERANCE, 200) {
            if let (_, Some((a, ap, fl))) = residual(phi, sec, polar, vx, vy, o) {
                return section_loads(sec, polar, vx, vy, rho, phi, a, ap, fl);
            }
        }
    }
    solve_section(sec, polar, vx, vy, rho, o)
}

/// The section's state and loads at the inflow angle φ with inductions a, a′ and loss F.
#[allow(clippy::too_many_arguments)]
fn section_loads(
    sec: &Section,
    polar: &Polar,
    vx: f64,
    vy: f64,
    rho: f64,
    phi: f64,
    a: f64,
    ap: f64,
    f: f64,
) -> SectionSolution {
    let alpha = phi - sec.theta;
    let c = polar.at(alpha);
    let (s, co) = phi.sin_cos();
    let (cn, ct) = (c.cl * co + c.cd * s, c.cl * s - c.cd * co);
    let w2 = (vx * (1.0 - a)).powi(2) + (vy * (1.0 + ap)).powi(2);
    let q = 0.5 * rho * w2 * sec.chord;
    SectionSolution {
        phi,
        alpha,
        a,
        ap,
        f,
        cl: c.cl,
        cd: c.cd,
        cm: c.cm,
        w: w2.sqrt(),
        np: q * cn,
        tp: q * ct,
    }
}

/// Solves the section in the inflow (V_x, V_y) (module docs); air density `rho`.
pub fn solve_section(
    sec: &Section,
    polar: &Polar,
    vx: f64,
    vy: f64,
    rho: f64,
    o: &BemOptions,
) -> SectionSolution {
    let loads =
        |phi: f64, a: f64, ap: f64, f: f64| section_loads(sec, polar, vx, vy, rho, phi, a, ap, f);
    if (o.hub_loss && sec.r <= sec.r_hub) || (o.tip_loss && sec.r >= sec.r_tip) {
        return SectionSolution {
            phi: vx.atan2(vy),
            alpha: vx.atan2(vy) - sec.theta,
            ..Default::default()
        };
    }
    if !(vx > 0.0 && vy > 0.0) {
        return loads(vx.atan2(vy), 0.0, 0.0, 1.0);
    }
    let eps = 1e-6;
    let f = |phi: f64| residual(phi, sec, polar, vx, vy, o).0;
    for (lo, hi) in [(eps, PI / 2.0), (-PI / 4.0, -eps), (PI / 2.0, PI - eps)] {
        if let Some(phi) = brent(f, lo, hi, PHI_TOLERANCE, 200) {
            if let (_, Some((a, ap, fl))) = residual(phi, sec, polar, vx, vy, o) {
                return loads(phi, a, ap, fl);
            }
        }
    }
    // no bracket (a degenerate polar): the section without induction
    loads(vx.atan2(vy), 0.0, 0.0, 1.0)
}

/// ∂(N′, T′)/∂(V_x, V_y) of a solved section with its induced velocities frozen (the
/// frozen-wake linearization: u_x = V_x − a V_x⁰ and u_y = V_y + a′ V_y⁰ move with the
/// inflow, a and a′ held), by central differences of the section loads N′ = ½ρW²c c_n,
/// T′ = ½ρW²c c_t at φ = atan2(u_x, u_y): the aerodynamic damping of a section that moves
/// through the air. Zero for a section without load (beyond the tip or the hub).
pub fn frozen_wake_jacobian(
    sec: &Section,
    polar: &Polar,
    sol: &SectionSolution,
    vx: f64,
    vy: f64,
    rho: f64,
) -> [[f64; 2]; 2] {
    if sol.np == 0.0 && sol.tp == 0.0 {
        return [[0.0; 2]; 2];
    }
    let (ux, uy) = (vx * (1.0 - sol.a), vy * (1.0 + sol.ap));
    let load = |ux: f64, uy: f64| {
        let phi = ux.atan2(uy);
        let c = polar.at(phi - sec.theta);
        let (s, co) = phi.sin_cos();
        let q = 0.5 * rho * (ux * ux + uy * uy) * sec.chord;
        (q * (c.cl * co + c.cd * s), q * (c.cl * s - c.cd * co))
    };
    let h = 1e-4 * (ux * ux + uy * uy).sqrt().max(1.0);
    let (nx1, tx1) = load(ux + h, uy);
    let (nx0, tx0) = load(ux - h, uy);
    let (ny1, ty1) = load(ux, uy + h);
    let (ny0, ty0) = load(ux, uy - h);
    [
        [(nx1 - nx0) / (2.0 * h), (ny1 - ny0) / (2.0 * h)],
        [(tx1 - tx0) / (2.0 * h), (ty1 - ty0) / (2.0 * h)],
    ]
}
