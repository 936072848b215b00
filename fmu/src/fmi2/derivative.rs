//! `fmi2GetDirectionalDerivative` for the force outputs with respect to the position and
//! velocity inputs:
//!
//!   dv_unknown = J · dv_known,   J_ij = ∂F_i/∂u_j,
//!   F ∈ {force, force_hydrostatic, force_radiation, force_excitation, force_viscous},
//!   u ∈ {position, velocity}.
//!
//! How each column J_:j is obtained from the pure [`crate::model::HydroModel::evaluate`] at the
//! current (history, t, q, v, a):
//! - velocity inputs: the forces are affine in q̇ (the convolution is linear in the velocity
//!   samples, the current input included), so J_:j = F(u + e_j) − F(u) with a unit step — exact
//!   up to rounding;
//! - position inputs: hydrostatics is affine (−K_hs) and radiation does not depend on q, so
//!   the same unit step is exact for them; the excitation of regular/irregular waves depends on
//!   the horizontal position x, y through the phase k·Δx — nonlinear — so for x and y the
//!   excitation column is the central difference (F(q + δe_j) − F(q − δe_j)) / 2δ with
//!   δ = 1e-4 m (truncation error ≈ (kδ)²/6 relative: < 4e-8 for k ≤ 15 rad/m, i.e.
//!   ω ≤ 12 rad/s in deep water; rounding ≈ ε|F|/δ). Other position dofs do not enter the
//!   excitation;
//! - the viscous loads (quadratic drag, Morison members) are not affine: their velocity column
//!   is the analytic −R of [`crate::forces::viscous`] (R = −∂F/∂V of the body, at the
//!   current state), their position column the same central difference (the water kinematics at the
//!   body's points and the members' submergence and lever arms depend on all six).
//!
//! Accelerations (only in `force` with `added_mass_in_force`) are not offered as knowns.

use super::instance::{Instance, Lifecycle};
use crate::model::HydroForces;
use model_description::{BodyGroup, VarId};

/// Central-difference step for the horizontal-position dependence of the excitation (m).
pub const POSITION_STEP: f64 = 1e-4;

/// The unknowns of a call: (force group, 6·body + dof) each.
type Unknowns = Vec<(BodyGroup, usize)>;
/// The knowns of a call: (input group, 6·body + dof, dof) each.
type Knowns = Vec<(BodyGroup, usize, usize)>;

fn component(f: &HydroForces, g: BodyGroup) -> &[f64] {
    match g {
        BodyGroup::Force => &f.total,
        BodyGroup::ForceHydrostatic => &f.hydrostatic,
        BodyGroup::ForceRadiation => &f.radiation,
        BodyGroup::ForceExcitation => &f.excitation,
        BodyGroup::ForceViscous => &f.viscous,
        _ => unreachable!("unknowns are force outputs"),
    }
}

/// The central-difference evaluations of one position column: `fp_*` at q + δe_j, the
/// `minus` forces (passed apart) at q − δe_j; `exc`/`viscous` say which parts to replace.
struct Central<'a> {
    exc: bool,
    viscous: bool,
    fp_exc: &'a [f64],
    fp_visc: &'a [f64],
}

/// Replaces the (nonlinear) excitation and/or viscous parts of the unit-step column `plus` of a
/// position input by the central difference, and corrects the total accordingly.
fn replace_position_column(
    plus: &mut HydroForces,
    base: &HydroForces,
    minus: &HydroForces,
    c: Central,
    n: usize,
) {
    let (central_exc, viscous, fp_exc, fp_visc) = (c.exc, c.viscous, c.fp_exc, c.fp_visc);
    for i in 0..n {
        // replace the (nonlinear) parts of the unit-step column
        if central_exc {
            let d_exc = (fp_exc[i] - minus.excitation[i]) / (2.0 * POSITION_STEP);
            let unit_exc = plus.excitation[i] - base.excitation[i];
            plus.excitation[i] = base.excitation[i] + d_exc;
            plus.total[i] += d_exc - unit_exc;
        }
        if viscous {
            let d_visc = (fp_visc[i] - minus.viscous[i]) / (2.0 * POSITION_STEP);
            let unit_visc = plus.viscous[i] - base.viscous[i];
            plus.viscous[i] = base.viscous[i] + d_visc;
            plus.total[i] += d_visc - unit_visc;
        }
    }
}

/// Replaces the viscous part of the unit-step column `plus` of velocity input `j` (dof `dof`)
/// by the analytic −R of its body, and corrects the total accordingly.
fn replace_velocity_column(
    plus: &mut HydroForces,
    base: &HydroForces,
    damping: &[[[f64; 6]; 6]],
    j: usize,
    dof: usize,
    n: usize,
) {
    let b = j / 6;
    for i in 0..n {
        let d_visc = if i / 6 == b {
            -damping[b][i % 6][dof]
        } else {
            0.0
        };
        let unit_visc = plus.viscous[i] - base.viscous[i];
        plus.viscous[i] = base.viscous[i] + d_visc;
        plus.total[i] += d_visc - unit_visc;
    }
}

impl Instance {
    /// The unknowns of a directional derivative as (force group, 6·body + dof); an error for a
    /// value reference that is not a force output.
    fn derivative_unknowns(&self, unknowns: &[u32]) -> Result<Unknowns, String> {
        const CALL: &str = "fmi2GetDirectionalDerivative";
        let mut unk = Vec::new();
        for &vr in unknowns {
            match self.var(vr).map_err(|e| format!("{CALL}: {e}"))? {
                VarId::Body {
                    body,
                    group:
                        g @ (BodyGroup::Force
                        | BodyGroup::ForceHydrostatic
                        | BodyGroup::ForceRadiation
                        | BodyGroup::ForceExcitation
                        | BodyGroup::ForceViscous),
                    dof,
                } => unk.push((g, 6 * body + dof)),
                id => {
                    return Err(format!(
                        "{CALL}: unknown {} (value reference {vr}) is not a force output; \
                         derivatives are provided for body[i].force*[k] only",
                        id.name()
                    ))
                }
            }
        }
        Ok(unk)
    }

    /// The knowns of a directional derivative as (input group, 6·body + dof, dof); an error for
    /// a value reference that is not a position or velocity input.
    fn derivative_knowns(&self, knowns: &[u32]) -> Result<Knowns, String> {
        const CALL: &str = "fmi2GetDirectionalDerivative";
        let mut kn = Vec::new();
        for &vr in knowns {
            match self.var(vr).map_err(|e| format!("{CALL}: {e}"))? {
                VarId::Body {
                    body,
                    group: g @ (BodyGroup::Position | BodyGroup::Velocity),
                    dof,
                } => kn.push((g, 6 * body + dof, dof)),
                id => {
                    return Err(format!(
                        "{CALL}: known {} (value reference {vr}) is not a position or velocity \
                         input; derivatives are provided with respect to body[i].position[k] \
                         and body[i].velocity[k] only",
                        id.name()
                    ))
                }
            }
        }
        Ok(kn)
    }

    /// The checks of a directional derivative call, in this order: lifecycle, unknowns,
    /// knowns, finite `dv_known`; the parsed unknowns and knowns.
    fn derivative_arguments(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
    ) -> Result<(Unknowns, Knowns), String> {
        const CALL: &str = "fmi2GetDirectionalDerivative";
        self.require(
            CALL,
            &[
                Lifecycle::InitializationMode,
                Lifecycle::StepComplete,
                Lifecycle::Terminated,
            ],
        )?;
        let unk = self.derivative_unknowns(unknowns)?;
        let kn = self.derivative_knowns(knowns)?;
        if let Some((j, x)) = dv_known.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(format!("{CALL}: dvKnown[{j}] = {x} is not finite"));
        }
        Ok((unk, kn))
    }

    /// Fills `dv_unknown[i] = Σ_j ∂F(unknown_i)/∂(known_j) · dv_known[j]`.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), String> {
        const CALL: &str = "fmi2GetDirectionalDerivative";
        let (unk, kn) = self.derivative_arguments(unknowns, knowns, dv_known)?;
        self.ensure_model().map_err(|e| format!("{CALL}: {e}"))?;
        let n = self.table.n_dof();
        let t = self.time;
        let (mut q, mut v) = (self.q.clone(), self.v.clone());
        let a = self.a.clone();
        let moving_waves = {
            let m = &self.model.as_ref().expect("built").1;
            !m.waves().is_still() && m.waves().elevation_record().is_none()
        };
        let model = &mut self.model.as_mut().expect("built").1;
        let mut base = HydroForces::zeros(n);
        let mut plus = HydroForces::zeros(n);
        let mut minus = HydroForces::zeros(n);
        let ev = |m: &mut crate::model::HydroModel, q: &[f64], v: &[f64], out: &mut HydroForces| {
            m.evaluate(t, q, v, Some(&a), out)
                .map_err(|e| format!("{CALL}: {e}"))
        };
        ev(model, &q, &v, &mut base)?;
        // R = −∂F_visc/∂V per body at the base state (before other evaluations move it)
        let viscous = model.has_viscous();
        let damping: Vec<[[f64; 6]; 6]> = if viscous {
            (0..n / 6).map(|b| model.viscous_damping(b)).collect()
        } else {
            Vec::new()
        };
        dv_unknown.iter_mut().for_each(|x| *x = 0.0);
        for (&(g, j, dof), &s) in kn.iter().zip(dv_known) {
            if s == 0.0 {
                continue;
            }
            // unit step: exact for everything that is affine in u_j
            match g {
                BodyGroup::Position => {
                    q[j] += 1.0;
                    ev(model, &q, &v, &mut plus)?;
                    q[j] -= 1.0;
                }
                _ => {
                    v[j] += 1.0;
                    ev(model, &q, &v, &mut plus)?;
                    v[j] -= 1.0;
                }
            }
            let central_exc = g == BodyGroup::Position && dof < 2 && moving_waves;
            if central_exc || (g == BodyGroup::Position && viscous) {
                let x0 = q[j];
                q[j] = x0 + POSITION_STEP;
                ev(model, &q, &v, &mut minus)?;
                let (fp_exc, fp_visc) = (minus.excitation.clone(), minus.viscous.clone());
                q[j] = x0 - POSITION_STEP;
                ev(model, &q, &v, &mut minus)?;
                q[j] = x0;
                let central = Central {
                    exc: central_exc,
                    viscous,
                    fp_exc: &fp_exc,
                    fp_visc: &fp_visc,
                };
                replace_position_column(&mut plus, &base, &minus, central, n);
            }
            if g == BodyGroup::Velocity && viscous {
                replace_velocity_column(&mut plus, &base, &damping, j, dof, n);
            }
            for (o, &(ug, i)) in dv_unknown.iter_mut().zip(&unk) {
                let col = component(&plus, ug)[i] - component(&base, ug)[i];
                *o += col * s;
            }
        }
        Ok(())
    }
}
