//! `[[members]]`: Morison drag members on hydrodynamic bodies ([`hydrofmu::forces::viscous`]),
//! HydroDyn's Morison members with `PropPot = TRUE` (the potential flow gives their inertia, the
//! members their drag).
//!
//! Validation: `body` names a body with `bem_body`; end1 ≠ end2, finite; diameter finite > 0;
//! Cd, axial_Cd finite ≥ 0; strip_length finite > 0.

use serde::Deserialize;

/// `[[members]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MemberSpec {
    /// The body (a name; it needs `bem_body`).
    pub body: String,
    /// End points (world, m, with the body at equilibrium).
    pub end1: [f64; 3],
    /// `end2`: the second end point (world, m, with the body at equilibrium); required.
    pub end2: [f64; 3],
    /// Diameter (m).
    pub diameter: f64,
    /// Transverse drag coefficient. Default 0.
    #[serde(rename = "Cd", default)]
    pub cd: f64,
    /// Axial drag coefficients at end1 and end2, on the end area π D²/4 (a heave plate).
    /// Default [0, 0].
    #[serde(rename = "axial_Cd", default)]
    pub axial_cd: [f64; 2],
    /// Largest strip length (m). Default 1 (HydroDyn's usual `MDivSize`).
    #[serde(default = "default_strip")]
    pub strip_length: f64,
}

fn default_strip() -> f64 {
    1.0
}

/// Validates the members (module docs).
pub fn check(case: &super::Case) -> Result<(), String> {
    for (k, m) in case.members.iter().enumerate() {
        let sec = format!("[[members]] #{}", k + 1);
        match case.bodies.iter().find(|b| b.name == m.body) {
            None => {
                let known: Vec<&str> = case.bodies.iter().map(|b| b.name.as_str()).collect();
                return Err(format!(
                    "{sec}: body = \"{}\" is not a body (known: \
                 {})",
                    m.body,
                    known.join(", ")
                ));
            }
            Some(b) if b.bem_body.is_none() => {
                return Err(format!(
                    "{sec}: body = \"{}\" has no \
             bem_body: members are hydrodynamic loads of a BEM body",
                    m.body
                ))
            }
            _ => {}
        }
        for (key, p) in [("end1", &m.end1), ("end2", &m.end2)] {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(format!(
                    "{sec} {key} = {p:?}: every component must be finite"
                ));
            }
        }
        if m.end1 == m.end2 {
            return Err(format!(
                "{sec}: end1 = end2 = {:?}: a member needs a length",
                m.end1
            ));
        }
        if !(m.diameter.is_finite() && m.diameter > 0.0) {
            return Err(format!(
                "{sec} diameter = {}: must be a finite number > 0",
                m.diameter
            ));
        }
        if !(m.cd.is_finite()
            && m.cd >= 0.0
            && m.axial_cd.iter().all(|x| x.is_finite() && *x >= 0.0))
        {
            return Err(format!(
                "{sec} Cd = {}, axial_Cd = {:?}: must be finite numbers ≥ 0",
                m.cd, m.axial_cd
            ));
        }
        if !(m.strip_length.is_finite() && m.strip_length > 0.0) {
            return Err(format!(
                "{sec} strip_length = {}: must be a finite number > 0",
                m.strip_length
            ));
        }
    }
    Ok(())
}
