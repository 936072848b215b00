//! Case-file sections of the environment and the mooring lines: `[environment]`, `[seabed]`,
//! `[[line_types]]`, `[[lines]]` and `[statics]`, with their defaults and validation. The keys
//! are those of docs/contracts.md's host contract ("Flexible bodies, lines and turbines"); the
//! line-type keys follow MoorDyn's line-type table (MoorDyn's `Cd`, `CdAx`, `Ca`, `CaAx` are
//! `Cdn`, `Cdt`, `Can`, `Cat` here; its `BA/-zeta` is `damping`).
//!
//! Validation (beyond the types), each error naming the section, the entry and the key:
//! - `[environment]`: water_depth finite > 0 or "infinite"; rho finite > 0; gravity finite ≥ 0
//!   (and equal to `[simulation] gravity` when both are given);
//! - `[seabed]`: stiffness, damping, friction finite ≥ 0; friction_velocity finite > 0;
//! - `[[line_types]]`: a unique, non-empty name; diameter, mass_per_length, EA finite > 0; EI
//!   finite ≥ 0; damping finite (< 0 = −ζ, a damping ratio as MoorDyn's `BA/-zeta`); drag and
//!   added-mass coefficients finite ≥ 0;
//! - `[[lines]]`: a unique name (also among bodies, joints and PTOs: it prefixes columns), a
//!   `type` among the line types, length finite > 0, n_elements ≥ 1, each end's `body` "ground"
//!   or a body name and its `point` finite; `clump_weights` in increasing `at` strictly inside
//!   the line, mass and volume finite ≥ 0, n_elements at least one per stretch. Checks that
//!   need the water depth (an anchor on the seabed, no end below it, a line long enough for its
//!   ends) are made when the case is built.

use super::{non_negative, positive};
use serde::Deserialize;

/// A water depth: metres or "infinite".
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Depth {
    /// Finite depth (m).
    Value(f64),
    /// Infinite depth (no seabed).
    Infinite,
}

impl<'de> Deserialize<'de> for Depth {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        super::number_or_word(
            d,
            "a depth in metres or \"infinite\"",
            "infinite",
            Depth::Value,
            Depth::Infinite,
        )
    }
}

/// Wave kinematics above the mean level for the lines' Morison loads.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum StretchingName {
    /// Zero above z = 0 (HydroDyn's `WaveStMod = 0`). Default.
    #[default]
    None,
    /// The z = 0 values up to the surface.
    Vertical,
    /// Wheeler stretching.
    Wheeler,
}

/// `[environment]`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Water depth (m) or "infinite". Default: the BEM file's (lines with an anchor then need a
    /// finite one).
    pub water_depth: Option<Depth>,
    /// Water density ρ (kg/m³). Default: the BEM file's, else 1025.
    pub rho: Option<f64>,
    /// Gravitational acceleration (m/s²). Default: `[simulation] gravity`, the BEM file's g,
    /// else 9.81.
    pub gravity: Option<f64>,
    /// Wave kinematics above the mean level for line loads. Default "none".
    pub wave_stretching: Option<StretchingName>,
    /// Whether the lines see the waves (their particle kinematics in the Morison loads, the
    /// surface elevation in their buoyancy). Default true; false is MoorDyn's `WaterKin = 0`
    /// (its default: lines in still water, as the IEA 15 MW semi's deck runs them).
    pub lines_in_waves: Option<bool>,
}

/// `[seabed]` (defaults: MoorDyn's values in the OC4 and VolturnUS-S decks, no friction).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeabedSpec {
    /// Normal stiffness per unit line diameter and length (Pa/m = N/m³). Default 3e6.
    #[serde(default = "default_seabed_stiffness")]
    pub stiffness: f64,
    /// Normal damping (Pa·s/m). Default 3e5.
    #[serde(default = "default_seabed_damping")]
    pub damping: f64,
    /// Friction coefficient μ (dimensionless). Default 0.
    #[serde(default)]
    pub friction: f64,
    /// Velocity below which the friction is regularized (viscous) (m/s). Default 0.01.
    #[serde(default = "default_friction_velocity")]
    pub friction_velocity: f64,
}

impl Default for SeabedSpec {
    fn default() -> Self {
        SeabedSpec {
            stiffness: default_seabed_stiffness(),
            damping: default_seabed_damping(),
            friction: 0.0,
            friction_velocity: default_friction_velocity(),
        }
    }
}

fn default_seabed_stiffness() -> f64 {
    crate::fea::seabed::DEFAULT_STIFFNESS
}
fn default_seabed_damping() -> f64 {
    crate::fea::seabed::DEFAULT_DAMPING
}
fn default_friction_velocity() -> f64 {
    crate::fea::seabed::DEFAULT_FRICTION_VELOCITY
}

/// The axial strain measure of a line type.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum StrainName {
    /// ε = λ − 1 (MoorDyn, the elastic catenary). Default.
    #[default]
    Engineering,
    /// Green–Lagrange ε = ½(λ² − 1) (Chrono's ANCF cable).
    Green,
}

/// `[[line_types]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LineTypeSpec {
    /// Name `[[lines]] type` refers to.
    pub name: String,
    /// Volume-equivalent diameter (m).
    pub diameter: f64,
    /// Mass per unit length in air (kg/m).
    pub mass_per_length: f64,
    /// Axial stiffness (N).
    #[serde(rename = "EA")]
    pub ea: f64,
    /// Bending stiffness (N·m²). Default 0 (a chain: no compression either).
    #[serde(rename = "EI", default)]
    pub ei: f64,
    /// Internal axial damping BA (N·s); negative: −ζ, the damping ratio of a segment's axial
    /// mode, BA = ζ (L/N) √(EA m) (MoorDyn's convention). Default 0.
    #[serde(default)]
    pub damping: f64,
    /// Normal drag coefficient (on the diameter). Default 0.
    #[serde(rename = "Cdn", default)]
    pub cdn: f64,
    /// Tangential drag coefficient (on the surface π d). Default 0.
    #[serde(rename = "Cdt", default)]
    pub cdt: f64,
    /// Normal added-mass coefficient. Default 0.
    #[serde(rename = "Can", default)]
    pub can: f64,
    /// Tangential added-mass coefficient. Default 0.
    #[serde(rename = "Cat", default)]
    pub cat: f64,
    /// Axial strain measure. Default "engineering".
    #[serde(default)]
    pub strain: StrainName,
}

/// A line end: a body name or "ground", and the point (world, m, at equilibrium).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LineEnd {
    /// "ground" or a body name.
    pub body: String,
    /// The attachment point (world, m, with the bodies at equilibrium).
    pub point: [f64; 3],
}

/// `[[lines]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    /// Name (output columns `<name>.tension_a`, `<name>.tension_b`).
    pub name: String,
    /// A `[[line_types]]` name.
    #[serde(rename = "type")]
    pub line_type: String,
    /// Unstretched length (m).
    pub length: f64,
    /// Number of elements (≥ 1).
    pub n_elements: usize,
    /// End A: the anchor (MoorDyn's naming).
    pub end_a: LineEnd,
    /// End B: the fairlead.
    pub end_b: LineEnd,
    /// Clump weights and buoys on the line (MoorDyn's points along a line). Default none.
    #[serde(default)]
    pub clump_weights: Vec<ClumpSpec>,
}

/// One `[[lines]] clump_weights` entry: a point mass and displaced volume at a node of the line
/// (the mesh puts a node there), its weight m g down and its buoyancy ρ g V up while below the
/// free surface. A buoy is a clump with ρV > m. No drag or added mass of its own (the line's
/// Morison loads act on the line only).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ClumpSpec {
    /// Unstretched arc length from end A (m), strictly between 0 and the line's length.
    pub at: f64,
    /// Mass in air (kg). Default 0.
    #[serde(default)]
    pub mass: f64,
    /// Displaced volume (m³). Default 0.
    #[serde(default)]
    pub volume: f64,
}

/// `[statics]`: the static equilibrium solved before the dynamics when the case has lines.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StaticsSpec {
    /// Solve it (`hydrofmu run`: the lines settle with the bodies held at their initial poses).
    /// Default true.
    #[serde(default = "crate::case::default_true_pub")]
    pub solve: bool,
    /// Tolerance on the Newton update (m) and the constraint violation. Default 1e-8.
    #[serde(default = "default_static_tolerance")]
    pub tolerance: f64,
    /// Newton iteration limit. Default 200.
    #[serde(default = "default_static_iterations")]
    pub max_iterations: usize,
    /// Find the bodies' free equilibrium with the lines first; the bodies' `initial_offset` then
    /// displaces them from it (a decay test from the moored equilibrium) instead of from their
    /// reference points. Default false.
    #[serde(default)]
    pub equilibrium_first: bool,
}

impl Default for StaticsSpec {
    fn default() -> Self {
        StaticsSpec {
            solve: true,
            tolerance: default_static_tolerance(),
            max_iterations: default_static_iterations(),
            equilibrium_first: false,
        }
    }
}

fn default_static_tolerance() -> f64 {
    1e-8
}
fn default_static_iterations() -> usize {
    200
}

/// Validates the sections of this module (module docs); `bodies` are the body names, `taken`
/// the names already used by bodies, joints and PTOs.
pub fn check(case: &super::Case, bodies: &[&str], taken: &[String]) -> Result<(), String> {
    check_environment(case)?;
    let type_names = check_line_types(case)?;
    check_lines(case, bodies, taken, &type_names)?;
    if let Some(s) = &case.statics {
        positive("[statics] tolerance", s.tolerance)?;
        if s.max_iterations == 0 {
            return Err("[statics] max_iterations = 0: must be ≥ 1".into());
        }
    }
    Ok(())
}

/// `[environment]` and `[seabed]`: positive depth, density, friction velocity; gravity,
/// stiffness, damping, friction ≥ 0; one gravity.
fn check_environment(case: &super::Case) -> Result<(), String> {
    if let Some(e) = &case.environment {
        if let Some(Depth::Value(d)) = e.water_depth {
            positive("[environment] water_depth", d)?;
        }
        if let Some(r) = e.rho {
            positive("[environment] rho", r)?;
        }
        if let Some(g) = e.gravity {
            non_negative("[environment] gravity", g)?;
            if let Some(gs) = case.simulation.gravity {
                if gs != g {
                    return Err(format!(
                        "[environment] gravity = {g} differs from [simulation] \
                     gravity = {gs}: give one"
                    ));
                }
            }
        }
    }
    if let Some(s) = &case.seabed {
        non_negative("[seabed] stiffness", s.stiffness)?;
        non_negative("[seabed] damping", s.damping)?;
        non_negative("[seabed] friction", s.friction)?;
        positive("[seabed] friction_velocity", s.friction_velocity)?;
    }
    Ok(())
}

/// `[[line_types]]`: unique non-empty names, positive diameter, mass, EA, finite damping;
/// returns the names.
fn check_line_types(case: &super::Case) -> Result<Vec<&str>, String> {
    let mut type_names: Vec<&str> = Vec::new();
    for (k, t) in case.line_types.iter().enumerate() {
        let sec = format!("[[line_types]] #{} ({})", k + 1, t.name);
        if t.name.trim().is_empty() {
            return Err(format!("[[line_types]] #{}: name must not be empty", k + 1));
        }
        if type_names.contains(&t.name.as_str()) {
            return Err(format!(
                "{sec}: name = \"{}\" is already used by another line type",
                t.name
            ));
        }
        type_names.push(&t.name);
        positive(&format!("{sec} diameter"), t.diameter)?;
        positive(&format!("{sec} mass_per_length"), t.mass_per_length)?;
        positive(&format!("{sec} EA"), t.ea)?;
        non_negative(&format!("{sec} EI"), t.ei)?;
        if !t.damping.is_finite() {
            return Err(format!(
                "{sec} damping = {}: must be finite (N·s, or < 0 for −ζ)",
                t.damping
            ));
        }
        for (key, v) in [
            ("Cdn", t.cdn),
            ("Cdt", t.cdt),
            ("Can", t.can),
            ("Cat", t.cat),
        ] {
            non_negative(&format!("{sec} {key}"), v)?;
        }
    }
    Ok(type_names)
}

/// `[[lines]]`: names unique among all columns, a known type, length > 0, ≥ 1 element.
fn check_lines(
    case: &super::Case,
    bodies: &[&str],
    taken: &[String],
    type_names: &[&str],
) -> Result<(), String> {
    let mut line_names: Vec<&str> = Vec::new();
    for (k, l) in case.lines.iter().enumerate() {
        let sec = format!("[[lines]] #{} ({})", k + 1, l.name);
        if l.name.trim().is_empty() || l.name.contains([',', '"', '\n', '\r']) {
            return Err(format!(
                "[[lines]] #{}: name = {:?} must be non-empty without commas, \
             quotes or line breaks",
                k + 1,
                l.name
            ));
        }
        if line_names.contains(&l.name.as_str())
            || taken.iter().any(|t| t == &l.name)
            || l.name == super::GROUND
        {
            return Err(format!(
                "{sec}: name = \"{}\" is already used (names of bodies, joints, \
             PTOs and lines must be unique)",
                l.name
            ));
        }
        line_names.push(&l.name);
        if !type_names.contains(&l.line_type.as_str()) {
            let known = if type_names.is_empty() {
                "none: add a [[line_types]] table".to_string()
            } else {
                type_names.join(", ")
            };
            return Err(format!(
                "{sec}: type = \"{}\" is not a line type (known: {known})",
                l.line_type
            ));
        }
        positive(&format!("{sec} length"), l.length)?;
        if l.n_elements == 0 {
            return Err(format!("{sec} n_elements = 0: must be ≥ 1"));
        }
        check_line_ends(&sec, l, bodies)?;
    }
    Ok(())
}

/// A line's ends (known bodies, finite points, not the same point) and clump weights (ordered
/// along the line, masses and volumes ≥ 0, enough elements).
fn check_line_ends(sec: &str, l: &LineSpec, bodies: &[&str]) -> Result<(), String> {
    for (key, end) in [("end_a", &l.end_a), ("end_b", &l.end_b)] {
        if end.body != super::GROUND && !bodies.contains(&end.body.as_str()) {
            return Err(format!(
                "{sec} {key}.body = \"{}\" is not a body (known: {}, or \"ground\")",
                end.body,
                bodies.join(", ")
            ));
        }
        if !end.point.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "{sec} {key}.point = {:?}: every component must be finite",
                end.point
            ));
        }
    }
    let mut last_at = 0.0;
    for (j, cw) in l.clump_weights.iter().enumerate() {
        let key = format!("{sec} clump_weights #{}", j + 1);
        if !(cw.at.is_finite() && cw.at > last_at && cw.at < l.length) {
            return Err(format!(
                "{key}: at = {} m must lie strictly between {last_at} m (end A or the clump \
                 before) and the line's length {} m, in increasing order (a mass at an end \
                  belongs to the body or anchor there)",
                cw.at, l.length
            ));
        }
        last_at = cw.at;
        non_negative(&format!("{key} mass"), cw.mass)?;
        non_negative(&format!("{key} volume"), cw.volume)?;
    }
    if l.n_elements < l.clump_weights.len() + 1 {
        return Err(format!(
            "{sec} n_elements = {}: a line with {} clump weights needs at least {} \
         elements (one per stretch between them)",
            l.n_elements,
            l.clump_weights.len(),
            l.clump_weights.len() + 1
        ));
    }
    if l.end_a.body == l.end_b.body && l.end_a.point == l.end_b.point {
        return Err(format!(
            "{sec}: end_a and end_b are the same point of the same body"
        ));
    }
    Ok(())
}
