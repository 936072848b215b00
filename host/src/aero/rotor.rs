//! A rotor's steady aerodynamic performance from blade-element momentum ([`super::bem`]) at
//! each blade node, in steady wind with a power-law shear U(z) = U_hub (z/z_hub)^α (CCBlade's
//! geometry, which the IEA 15 MW performance tables come from):
//!
//! - the shaft axis n points downwind, tilted by τ (the rotor plane's top leans downwind, as
//!   for tower clearance): n = (cos τ, 0, −sin τ); the blade at azimuth ψ (0 = up) has the
//!   in-plane radial direction e_r(ψ) and the tangential direction of its motion e_t(ψ);
//! - the blade axis is coned upwind by c, s = cos c e_r − sin c n, with its out-of-plane
//!   direction x_c = cos c n + sin c e_r; the node at span ℓ from the root (r = R_hub + ℓ along
//!   the blade) with the prebend κ(r) (positive downwind) sits at p = r s + κ x_c from the rotor
//!   apex, at ρ = p·e_r from the axis, and moves with Ω ρ e_t;
//! - its element plane is normal to the local blade axis s + κ′ x_c: the inflow normal to it
//!   (along x_l ∝ x_c − κ′ s) and in it, V_x = (V_w − Ω × p)·x_l,
//!   V_y = −(V_w − Ω × p)·e_t;
//! - thrust and torque per unit span dT = N′ (x_l·n), dQ = T′ ρ, integrated over r by the
//!   trapezoidal rule on the nodes (no load at the hub and tip nodes, F = 0 there), summed
//!   over the blades and averaged over `azimuths` rotor positions;
//! - coefficients on the swept area A = π R_s², R_s = R cos c + κ_tip sin c:
//!   C_P = Q Ω/(½ρA U³), C_T = T/(½ρA U²), C_Q = Q/(½ρA U² R_s), U the hub-height speed.
//!
//! Not modelled here (AeroDyn options left out): a skewed-wake correction (its `SkewMod`;
//! CCBlade has none either), tower shadow and drag, in-plane sweep (BlSwpAC), dynamic inflow
//! and unsteady airfoil aerodynamics.

use super::bem::{
    solve_section, solve_section_near, with_axial_induction, BemOptions, Section, SectionSolution,
};
use super::polar::Polar;
use super::skew::Skew;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// One blade node: span from the root (m), out-of-plane offset (prebend, positive downwind, m),
/// chord (m), twist (rad), airfoil (index into the rotor's polars).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BladeStation {
    /// Span ℓ from the blade root along the coned blade axis (m; 0 at the root, r = R_hub + ℓ).
    pub span: f64,
    /// Out-of-plane offset κ of the aerodynamic centre along x_c (prebend, m, positive
    /// downwind; AeroDyn's BlCrvAC).
    pub curve: f64,
    /// Chord c (m, > 0).
    pub chord: f64,
    /// Aerodynamic twist (rad, positive toward feather; θ = twist + pitch).
    pub twist: f64,
    /// The station's airfoil: an index into [`Rotor::polars`] (0-based).
    pub airfoil: usize,
}

/// The rotor (module docs).
#[derive(Clone, Debug)]
pub struct Rotor {
    /// Number of blades B, equally spaced in azimuth.
    pub blades: usize,
    /// Hub radius R_hub along the blade axis from the apex (m): where the blade root sits.
    pub r_hub: f64,
    /// Tip radius R along the blade axis from the apex (m; the blade's length is R − R_hub).
    pub r_tip: f64,
    /// Cone angle c (rad, tips upwind).
    pub cone: f64,
    /// Shaft tilt τ (rad, positive with the rotor plane's top leaning downwind).
    pub tilt: f64,
    /// The aerodynamic stations of one blade, root to tip (span increasing from 0).
    pub stations: Vec<BladeStation>,
    /// The airfoils' polars, indexed by [`BladeStation::airfoil`].
    pub polars: Vec<Polar>,
    /// The BEM switches (AeroDyn's, [`BemOptions`]).
    pub options: BemOptions,
}

/// The steady wind: hub-height speed (m/s) along +x, hub height (m) and shear exponent α.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyWind {
    /// Hub-height wind speed U_hub (m/s), along +x (downwind).
    pub speed: f64,
    /// Hub height z_hub (m) above the ground or the mean sea level, the shear's reference.
    pub hub_height: f64,
    /// Power-law shear exponent α (dimensionless; 0 for uniform wind).
    pub shear: f64,
}

impl SteadyWind {
    /// The wind velocity at height z (m; the power law, 0 at and below the ground).
    pub fn at(&self, z: f64) -> Vector3<f64> {
        let u = if self.shear == 0.0 {
            self.speed
        } else if z > 0.0 {
            self.speed * (z / self.hub_height).powf(self.shear)
        } else {
            0.0
        };
        Vector3::new(u, 0.0, 0.0)
    }
}

/// Rotor thrust (N), torque (N·m), power (W) and their coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Performance {
    /// Rotor thrust T along the shaft axis n (N, downwind positive).
    pub thrust: f64,
    /// Aerodynamic torque Q about the shaft axis (N·m, positive driving the rotor).
    pub torque: f64,
    /// Aerodynamic power P = Q Ω (W).
    pub power: f64,
    /// Power coefficient C_P = P / (½ρA U³) (module docs).
    pub cp: f64,
    /// Thrust coefficient C_T = T / (½ρA U²).
    pub ct: f64,
    /// Torque coefficient C_Q = Q / (½ρA U² R_s).
    pub cq: f64,
}

impl Rotor {
    /// The rotor's geometry at azimuth ψ: (n, e_r, e_t).
    fn frame(&self, psi: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (st, ct) = self.tilt.sin_cos();
        let n = Vector3::new(ct, 0.0, -st);
        let up = Vector3::new(st, 0.0, ct);
        let side = Vector3::y();
        let (sp, cp) = psi.sin_cos();
        (n, up * cp + side * sp, -up * sp + side * cp)
    }

    /// The BEM solution at every node of the blade at azimuth ψ, for rotor speed Ω (rad/s) and
    /// pitch (rad), with air density ρ.
    pub fn blade_solution(
        &self,
        wind: &SteadyWind,
        omega: f64,
        pitch: f64,
        psi: f64,
        rho: f64,
    ) -> Vec<SectionSolution> {
        let (n, er, et) = self.frame(psi);
        let (s_axis, xc) = self.blade_axes(&n, &er);
        (0..self.stations.len())
            .map(|k| {
                let st = &self.stations[k];
                let (p, xl, _) = self.node_geometry(k, &s_axis, &xc, &n);
                let dist = p.dot(&er);
                let vrel = wind.at(wind.hub_height + p.z) - et * (omega * dist);
                let sec = Section {
                    r: self.r_hub + st.span,
                    chord: st.chord,
                    theta: st.twist + pitch,
                    blades: self.blades as f64,
                    r_tip: self.r_tip,
                    r_hub: self.r_hub,
                };
                solve_section(
                    &sec,
                    &self.polars[st.airfoil],
                    vrel.dot(&xl),
                    -vrel.dot(&et),
                    rho,
                    &self.options,
                )
            })
            .collect()
    }

    /// Station k's section at collective pitch `pitch` (rad) and its BEM solution in the inflow
    /// (V_x, V_y), air density rho, corrected for the rotor's `skew` on the blade of radial
    /// direction `er` when given and the option is on ([`super::skew`]). `phis` remembers the
    /// stations' inflow angles (uncorrected) from one time step to the next: with an entry at
    /// `slot` the root search starts near it ([`super::bem::solve_section_near`]) and updates it,
    /// else a full search appends one.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve_station(
        &self,
        k: usize,
        vx: f64,
        vy: f64,
        pitch: f64,
        rho: f64,
        phis: &mut Vec<f64>,
        slot: usize,
        skew: Option<(&Skew, &Vector3<f64>)>,
    ) -> (Section, SectionSolution) {
        let st = &self.stations[k];
        let sec = Section {
            r: self.r_hub + st.span,
            chord: st.chord,
            theta: st.twist + pitch,
            blades: self.blades as f64,
            r_tip: self.r_tip,
            r_hub: self.r_hub,
        };
        let polar = &self.polars[st.airfoil];
        let sol = if slot < phis.len() {
            let s = solve_section_near(&sec, polar, vx, vy, rho, &self.options, phis[slot]);
            phis[slot] = s.phi;
            s
        } else {
            let s = solve_section(&sec, polar, vx, vy, rho, &self.options);
            phis.push(s.phi);
            s
        };
        match skew {
            Some((sk, er)) if self.options.skewed_wake && sol.np != 0.0 => {
                let a = sk.corrected(sol.a, sec.r / self.r_tip, er);
                (sec, with_axial_induction(&sec, polar, vx, vy, rho, &sol, a))
            }
            _ => (sec, sol),
        }
    }

    /// The stations' trapezoidal weights (m): half the spans to their neighbours, so that
    /// Σ w_k f_k is the trapezoidal rule over the blade (the rule of [`Rotor::performance`]).
    pub(crate) fn station_weights(&self) -> Vec<f64> {
        let st = &self.stations;
        (0..st.len())
            .map(|k| {
                let lo = if k > 0 {
                    st[k].span - st[k - 1].span
                } else {
                    0.0
                };
                let hi = if k + 1 < st.len() {
                    st[k + 1].span - st[k].span
                } else {
                    0.0
                };
                0.5 * (lo + hi)
            })
            .collect()
    }

    /// The geometry of a rotor turning about +n (clockwise seen from upwind; the rotor loads of
    /// a run, [`super::rotor_load`] and [`super::blade_load`]): the shaft axis n, the blade's
    /// radial direction e_r = cos ψ u + sin ψ (n × u) (u the upward normal to n, ψ = 0 up) and
    /// its direction of motion e_t = n × e_r, for blade b of blade 1 at azimuth ψ₁
    /// (ψ = ψ₁ + 2π b / B).
    pub(crate) fn turning_frame(
        &self,
        azimuth: f64,
        b: usize,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (st, ct) = self.tilt.sin_cos();
        let n = Vector3::new(ct, 0.0, -st);
        let up = Vector3::new(st, 0.0, ct);
        let psi = azimuth + 2.0 * PI * b as f64 / self.blades as f64;
        let er = up * psi.cos() + n.cross(&up) * psi.sin();
        (n, er, n.cross(&er))
    }

    /// The coned blade axis s and its out-of-plane direction x_c (module docs).
    pub(crate) fn blade_axes(
        &self,
        n: &Vector3<f64>,
        er: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (sc, cc) = self.cone.sin_cos();
        (er * cc - n * sc, n * cc + er * sc)
    }

    /// Node k's position p, element normal x_l and x_l·n (module docs); the prebend's slope κ′
    /// by differences between the neighbouring nodes.
    pub(crate) fn node_geometry(
        &self,
        k: usize,
        s_axis: &Vector3<f64>,
        xc: &Vector3<f64>,
        n: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, f64) {
        let st = &self.stations;
        let r = self.r_hub + st[k].span;
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(st.len() - 1));
        let slope = if hi > lo {
            (st[hi].curve - st[lo].curve) / (st[hi].span - st[lo].span)
        } else {
            0.0
        };
        let p = s_axis * r + xc * st[k].curve;
        let xl = (xc - s_axis * slope).normalize();
        let xn = xl.dot(n);
        (p, xl, xn)
    }

    /// The steady performance (module docs) averaged over `azimuths` rotor positions.
    pub fn performance(
        &self,
        wind: &SteadyWind,
        omega: f64,
        pitch: f64,
        rho: f64,
        azimuths: usize,
    ) -> Performance {
        let (mut thrust, mut torque) = (0.0, 0.0);
        let n_az = azimuths.max(1);
        for j in 0..n_az {
            for b in 0..self.blades {
                let psi = 2.0
                    * PI
                    * (j as f64 / (n_az * self.blades) as f64 + b as f64 / self.blades as f64);
                let sol = self.blade_solution(wind, omega, pitch, psi, rho);
                let (n, er, _) = self.frame(psi);
                let (s_axis, xc) = self.blade_axes(&n, &er);
                // thrust and torque per unit span at each node
                let per: Vec<(f64, f64)> = (0..self.stations.len())
                    .map(|k| {
                        let (p, _, xn) = self.node_geometry(k, &s_axis, &xc, &n);
                        (sol[k].np * xn, sol[k].tp * p.dot(&er))
                    })
                    .collect();
                for k in 1..self.stations.len() {
                    let ds = self.stations[k].span - self.stations[k - 1].span;
                    thrust += 0.5 * ds * (per[k - 1].0 + per[k].0);
                    torque += 0.5 * ds * (per[k - 1].1 + per[k].1);
                }
            }
        }
        thrust /= n_az as f64;
        torque /= n_az as f64;
        let (sc, cc) = self.cone.sin_cos();
        let rr = self.r_tip * cc + self.stations.last().map_or(0.0, |s| s.curve) * sc;
        let q = 0.5 * rho * wind.speed * wind.speed * PI * rr * rr;
        let power = torque * omega;
        Performance {
            thrust,
            torque,
            power,
            cp: power / (q * wind.speed),
            ct: thrust / q,
            cq: torque / (q * rr),
        }
    }
}
