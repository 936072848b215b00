//! A body driven from outside, one interval at a time (the platform of the OpenFAST plugin,
//! crate `hydrofmu-openfast`): the outside code gives the body's state (q₁, q̇₁) at its next time
//! t₁; the system (the mooring lines, the hydrodynamics' memory) is integrated from t₀ to t₁ on
//! equal sub-steps h ≤ `h_max` while the body follows the cubic Hermite track between the two
//! states ([`crate::mbd::Track`]); then the loads on the body at t₁ are read back:
//!
//!   F = F_hydro + Σ_lines (−Φ_qᵀλ)_body + F_spring,
//!
//! each about the body's reference point (its `cg`), world frame. F_hydro excludes −A∞ q̈ (the
//! outside code applies A∞, [`Built::added_mass_of`]).

use super::Built;
use crate::coupling::load::HydroLoad;
use crate::mbd::{Attachment, Prescribed, Track};

/// The loads on a driven body at the system's time (module docs), N and N·m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyLoads {
    /// Hydrostatic + radiation + excitation + viscous, without −A∞ q̈.
    pub hydro: [f64; 6],
    /// The mooring lines' end pins on the body.
    pub lines: [f64; 6],
    /// The body's `linear_damping` and `linear_stiffness` (a linearized mooring).
    pub springs: [f64; 6],
}

impl BodyLoads {
    /// The sum of the three.
    pub fn total(&self) -> [f64; 6] {
        std::array::from_fn(|d| self.hydro[d] + self.lines[d] + self.springs[d])
    }
}

impl Built {
    /// The index of the body named `name` whose motion is set from outside
    /// (`external_motion = true`), or an error naming what is there.
    pub fn driven_body(&self, name: &str) -> Result<usize, String> {
        let bodies = &self.system.bodies;
        let i = bodies.iter().position(|b| b.name == name).ok_or_else(|| {
            let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
            format!("no body named {name:?} (the case has {names:?})")
        })?;
        match bodies[i].prescribed {
            Some(Prescribed::Track(_)) => Ok(i),
            _ => Err(format!(
                "body {name:?} is not driven from outside (`external_motion = true`)"
            )),
        }
    }

    /// Integrates to `t1` with the driven `body` arriving at displacement `q1` (from its
    /// equilibrium: x, y, z, Cardan angles) with rate `v1` (world velocity and angular
    /// velocity), on ⌈(t1 − t)/h_max⌉ equal sub-steps; then evaluates the loads at t1. At
    /// t1 = t it only moves the body there and evaluates (a first call at t = 0 moves it before
    /// [`crate::mbd::System::initialize`], which the caller runs once). Returns the number of
    /// sub-steps. `t1 < t` is refused.
    pub fn drive_to(
        &mut self,
        body: usize,
        t1: f64,
        q1: [f64; 6],
        v1: [f64; 6],
        h_max: f64,
    ) -> Result<usize, String> {
        let sys = &mut self.system;
        let t0 = sys.t;
        let span = t1 - t0;
        if !(span >= -1e-12 * t1.abs().max(1.0)) || !span.is_finite() {
            return Err(format!("time {t1} s is before the system's time {t0} s"));
        }
        let Some(Prescribed::Track(track)) = sys.bodies[body].prescribed else {
            return Err(format!(
                "body {} is not driven from outside",
                sys.bodies[body].name
            ));
        };
        let n = if span <= 1e-12 * t1.abs().max(1.0) {
            0
        } else {
            ((span / h_max) - 1e-9).ceil().max(1.0) as usize
        };
        let next = if n == 0 {
            Track::hold(t0, q1, v1)
        } else {
            track.then(t1, q1, v1)
        };
        sys.bodies[body].prescribed = Some(Prescribed::Track(next));
        if n == 0 {
            sys.bodies[body].follow(t0);
        }
        let h = span / n.max(1) as f64;
        for k in 0..n {
            sys.commit_hydro(h).map_err(|e| e.to_string())?;
            sys.step(h).map_err(|e| e.to_string())?;
            if k + 1 == n {
                // the last sub-step lands on t1 exactly
                sys.t = t1;
            }
        }
        sys.refresh_outputs().map_err(|e| e.to_string())?;
        Ok(n)
    }

    /// The loads on `body` at the last evaluation (module docs).
    pub fn body_loads(&self, body: usize) -> BodyLoads {
        let sys = &self.system;
        let mut out = BodyLoads::default();
        if let Some(h) = sys.load::<HydroLoad>() {
            if let Some(bb) = h.body_of_bem.iter().position(|&s| s == body) {
                out.hydro.copy_from_slice(&h.out.total[6 * bb..6 * bb + 6]);
            }
        }
        for (j, joint) in sys.joints.iter().enumerate() {
            let on_body =
                |a: &Attachment| matches!(a, Attachment::Body { body: b, .. } if *b == body);
            // a pin between a line's node (side a) and the body (side b)
            if matches!(joint.a, Attachment::CableNode { .. }) && on_body(&joint.b) {
                let r = sys.joint_reaction(j);
                (0..6).for_each(|d| out.lines[d] += r[d]);
            }
        }
        let b = &sys.bodies[body];
        let spring = crate::mbd::spring::BodySpring {
            body,
            damping: b.linear_damping,
            stiffness: b.linear_stiffness,
        };
        out.springs = spring.force(b);
        out
    }

    /// A∞ (6×6, about the body's reference point) of a hydrodynamic `body`, `None` for a body
    /// without hydrodynamics.
    pub fn added_mass_of(&self, body: usize) -> Option<[[f64; 6]; 6]> {
        let h = self.system.load::<HydroLoad>()?;
        let bb = h.body_of_bem.iter().position(|&s| s == body)?;
        let am = h.coupling.added_mass();
        Some(std::array::from_fn(|r| {
            std::array::from_fn(|c| am[[6 * bb + r, 6 * bb + c]])
        }))
    }
}
