//! `[wind]`, `[rotor]` and `[controller]`: a wind turbine's rotor on a rigid body, its
//! aerodynamics ([`crate::aero`]) and its controller ([`crate::control`]).
//!
//! ```toml
//! [wind]
//! type = "steady"             # or "steps": speeds[k] from times[k] on
//! speed = 12.0                # hub-height speed (m/s), along +x
//! reference_height = 150.0    # z_ref of the shear law (m); default the rotor apex height
//! shear_exponent = 0.0        # α of U(z) = U (z/z_ref)^α; default 0
//! air_density = 1.225         # kg/m³; default 1.225
//!
//! [rotor]
//! body = "rotor"              # the rigid body of hub and blades (and the generator's rotor)
//! nacelle = "nacelle"         # the body carrying the shaft bearing, or "ground"
//! apex = [-12.03, 0.0, 150.0] # rotor apex (m, world at reference)
//! shaft_tilt = 6.0            # degrees, the upwind end up; default 0
//! precone = 4.0               # degrees, tips upwind; default 0
//! blades = 3                  # default 3
//! hub_radius = 3.97           # m
//! tip_radius = 120.97         # m
//! blade = "blade_aero.csv"    # aerodynamic stations and airfoils ([`crate::aero::blade_file`])
//! azimuth = 0.0               # blade 1's initial azimuth (degrees, 0 = up); default 0
//! speed = 7.5                 # initial rotor speed (rpm); default 0
//! pitch = 0.0                 # initial collective pitch (degrees); default 0
//! generator_inertia = 1.8e6   # about the high-speed shaft (kg·m²); default 0
//! gearbox_ratio = 1.0         # high-speed / low-speed shaft speed; default 1
//! generator_efficiency = 95.756  # electrical / mechanical power (%); default 100
//! generator_torque = 0.0      # constant HSS torque without a [controller] (N·m); default 0
//! fixed_speed = false         # hold the rotor at `speed` (a stiff speed regulator) instead
//! tip_loss = true             # AeroDyn's TipLoss, HubLoss, TanInd, AIDrag, TIDrag; default true
//! hub_loss = true
//! tangential_induction = true
//! drag_in_induction = true    # both AIDrag and TIDrag
//! skewed_wake = true          # Pitt & Peters' correction (SkewMod = 2); default true
//! structure = "blade_structure.csv"  # the blades' structure ([`crate::fea::blade_structure`]);
//!                             # default none: the rotor body holds the blades' mass
//! rigid = true                # rigid blades (the structure's mass added to the rotor body),
//!                             # or flexible ones: beams `blade<k>` welded to the hub by pitch
//!                             # bearings `<body>.pitch<k>` that turn them by the
//!                             # pitch; default true
//! blade_elements = 10         # beam elements per flexible blade; default 10
//! blade_damping = 0.0         # their stiffness-proportional β (s); default 0
//!
//! [controller]                # a Bladed-style DISCON library, called once per step
//! library = "libdiscon.so"    # `${NAME}` expands an environment variable
//! input = "DISCON.IN"
//! overrides = { LoggingLevel = 0 }   # input values replaced in a copy (`<case>.DISCON.IN` in
//!                                    # the output folder); default none
//! ```
//!
//! The host adds the low-speed shaft: a revolute joint `<body>.shaft` between the rotor body and
//! the nacelle about the shaft axis through the apex; the generator inertia × ratio² to the rotor
//! body's inertia about that axis; the rotor's initial angular velocity (about +shaft axis:
//! clockwise seen from upwind). Validation: the bodies exist and differ, the rotor body is free,
//! radii 0 < hub < tip, angles within ±90°, blades 1–20, blade_elements 1–1000, efficiency
//! in (0,
//! 100], ratio > 0,
//! inertia ≥ 0, the files exist; `[rotor]` needs `[wind]` and `[controller]` needs `[rotor]`.

use serde::Deserialize;
use std::path::PathBuf;

/// `[wind] type`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WindKind {
    /// A constant speed (`speed`).
    Steady,
    /// Piecewise-constant speeds: `speeds[k]` from `times[k]` on.
    Steps,
}

/// `[wind]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// `type`: "steady" or "steps"; required.
    #[serde(rename = "type")]
    pub kind: WindKind,
    /// Hub-height speed of a steady wind (m/s).
    pub speed: Option<f64>,
    /// Steps: the times (s, increasing) from which `speeds` hold.
    pub times: Option<Vec<f64>>,
    /// Steps: the hub-height speeds (m/s, ≥ 0), one per `times` entry.
    pub speeds: Option<Vec<f64>>,
    /// Default: the rotor apex height.
    pub reference_height: Option<f64>,
    /// Default 0.
    #[serde(default)]
    pub shear_exponent: f64,
    /// Default 1.225 kg/m³.
    #[serde(default = "default_air_density")]
    pub air_density: f64,
}

fn default_air_density() -> f64 {
    1.225
}
fn default_blades() -> usize {
    3
}
fn one() -> f64 {
    1.0
}
fn hundred() -> f64 {
    100.0
}
fn yes() -> bool {
    true
}

/// `[rotor]` (module docs for the defaults).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    /// `body`: the rigid body of hub and blades (and the generator's rotor); required.
    pub body: String,
    /// `nacelle`: the body carrying the shaft bearing, or "ground"; required.
    pub nacelle: String,
    /// `apex`: the rotor apex (m, world at reference); required.
    pub apex: [f64; 3],
    /// `shaft_tilt`: shaft tilt (degrees, the upwind end up). Default 0.
    #[serde(default)]
    pub shaft_tilt: f64,
    /// `precone`: blade precone (degrees, tips upwind). Default 0.
    #[serde(default)]
    pub precone: f64,
    /// `blades`: number of blades, 1–20. Default 3.
    #[serde(default = "default_blades")]
    pub blades: usize,
    /// `hub_radius`: hub radius (m, > 0); required.
    pub hub_radius: f64,
    /// `tip_radius`: tip radius (m, > hub_radius); required.
    pub tip_radius: f64,
    /// `blade`: the aerodynamic stations and airfoils ([`crate::aero::blade_file`]),
    /// relative to the case file; required.
    pub blade: PathBuf,
    /// `azimuth`: blade 1's initial azimuth (degrees, 0 = up). Default 0.
    #[serde(default)]
    pub azimuth: f64,
    /// `speed`: initial rotor speed (rpm). Default 0.
    #[serde(default)]
    pub speed: f64,
    /// `pitch`: initial collective pitch (degrees). Default 0.
    #[serde(default)]
    pub pitch: f64,
    /// `generator_inertia`: about the high-speed shaft (kg·m², ≥ 0). Default 0.
    #[serde(default)]
    pub generator_inertia: f64,
    /// `gearbox_ratio`: high-speed / low-speed shaft speed (> 0). Default 1.
    #[serde(default = "one")]
    pub gearbox_ratio: f64,
    /// `generator_efficiency`: electrical / mechanical power (%, in (0, 100]). Default 100.
    #[serde(default = "hundred")]
    pub generator_efficiency: f64,
    /// `generator_torque`: constant HSS torque without a `[controller]` (N·m). Default 0.
    #[serde(default)]
    pub generator_torque: f64,
    /// `fixed_speed`: hold the rotor at `speed` (a stiff speed regulator). Default false.
    #[serde(default)]
    pub fixed_speed: bool,
    /// `tip_loss`: Prandtl tip loss (AeroDyn's TipLoss). Default true.
    #[serde(default = "yes")]
    pub tip_loss: bool,
    /// `hub_loss`: Prandtl hub loss (AeroDyn's HubLoss). Default true.
    #[serde(default = "yes")]
    pub hub_loss: bool,
    /// `tangential_induction`: AeroDyn's TanInd. Default true.
    #[serde(default = "yes")]
    pub tangential_induction: bool,
    /// `drag_in_induction`: drag in the induction (AeroDyn's AIDrag and TIDrag). Default true.
    #[serde(default = "yes")]
    pub drag_in_induction: bool,
    /// Pitt & Peters' skewed-wake correction (AeroDyn's SkewMod = 2). Default true.
    #[serde(default = "yes")]
    pub skewed_wake: bool,
    /// The blades' structure ([`crate::fea::blade_structure`]): their mass in a rigid rotor, or
    /// their beams. Default none (the rotor body's mass is the whole rotor's).
    pub structure: Option<PathBuf>,
    /// Rigid blades (their structure's mass lumped into the rotor body) or flexible ones (beams
    /// welded to the hub through pitch bearings). Default true.
    #[serde(default = "yes")]
    pub rigid: bool,
    /// Beam elements per flexible blade. Default 10.
    #[serde(default = "ten")]
    pub blade_elements: usize,
    /// Stiffness-proportional damping β of the flexible blades (s). Default 0.
    #[serde(default)]
    pub blade_damping: f64,
}

fn ten() -> usize {
    10
}

/// `[controller]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// `library`: the DISCON shared library (`${NAME}` expanded, relative to the case file);
    /// required.
    pub library: PathBuf,
    /// `input`: the controller's input file (DISCON.IN), relative to the case file; required.
    pub input: PathBuf,
    /// Values of the input file replaced in a copy written to the output folder
    /// ([`crate::control::discon_input`]). Default none (the file is passed as it is).
    #[serde(default)]
    pub overrides: std::collections::BTreeMap<String, crate::control::discon_input::Value>,
}

/// The most blades a rotor may have, and beam elements a flexible blade (bounds checked before
/// anything is built from them).
pub const MAX_BLADES: usize = 20;
/// The most beam elements of a flexible blade.
pub const MAX_BLADE_ELEMENTS: usize = 1000;

/// Validates `[wind]`, `[rotor]`, `[controller]` (module docs) but for the files (checked by the
/// caller, relative to the case file).
pub fn check(case: &super::Case) -> Result<(), String> {
    if let Some(w) = &case.wind {
        check_wind(w)?;
    }
    if case.controller.is_some() && case.rotor.is_none() {
        return Err("[controller] needs a [rotor]".into());
    }
    let Some(r) = &case.rotor else { return Ok(()) };
    if case.wind.is_none() {
        return Err("[rotor] needs a [wind] section (type = \"steady\", speed = …)".into());
    }
    let body = case
        .bodies
        .iter()
        .find(|b| b.name == r.body)
        .ok_or_else(|| format!("[rotor] body = {:?} is not a body", r.body))?;
    if body.fixed || body.prescribed_motion.is_some() {
        return Err(format!(
            "[rotor] body = {:?}: the rotor body must be free (not fixed or prescribed)",
            r.body
        ));
    }
    if r.nacelle == r.body
        || (r.nacelle != super::GROUND && !case.bodies.iter().any(|b| b.name == r.nacelle))
    {
        return Err(format!(
            "[rotor] nacelle = {:?} must be another body or \"ground\"",
            r.nacelle
        ));
    }
    check_rotor_geometry(r)?;
    check_rotor_settings(case, r)
}

/// Validates `[wind]` (module docs).
fn check_wind(w: &WindSpec) -> Result<(), String> {
    let pos = |k: &str, v: f64| super::positive(&format!("[wind] {k}"), v);
    match w.kind {
        WindKind::Steady => {
            let u = w
                .speed
                .ok_or("[wind] type = \"steady\" needs `speed` (m/s)")?;
            super::non_negative("[wind] speed", u)?;
            if w.times.is_some() || w.speeds.is_some() {
                return Err("[wind] times / speeds go with type = \"steps\"".into());
            }
        }
        WindKind::Steps => {
            let (t, s) = (
                w.times
                    .as_ref()
                    .ok_or("[wind] type = \"steps\" needs `times` (s)")?,
                w.speeds
                    .as_ref()
                    .ok_or("[wind] type = \"steps\" needs `speeds` (m/s)")?,
            );
            if t.is_empty() || t.len() != s.len() {
                return Err(format!(
                    "[wind] times ({}) and speeds ({}) must be non-empty and of one length",
                    t.len(),
                    s.len()
                ));
            }
            if !t.iter().all(|x| x.is_finite()) || t.windows(2).any(|p| !(p[1] > p[0])) {
                return Err(format!(
                    "[wind] times = {t:?} must be finite and increase strictly"
                ));
            }
            for &u in s {
                super::non_negative("[wind] speeds", u)?;
            }
            if w.speed.is_some() {
                return Err("[wind] speed goes with type = \"steady\" (steps use `speeds`)".into());
            }
        }
    }
    if let Some(z) = w.reference_height {
        pos("reference_height", z)?;
    }
    if !w.shear_exponent.is_finite() {
        return Err(format!(
            "[wind] shear_exponent = {}: must be finite",
            w.shear_exponent
        ));
    }
    pos("air_density", w.air_density)?;
    Ok(())
}

/// `[rotor]` apex, angles, blade count, radii: finite, within their ranges.
fn check_rotor_geometry(r: &RotorSpec) -> Result<(), String> {
    if !r.apex.iter().all(|x| x.is_finite()) {
        return Err(format!("[rotor] apex = {:?}: must be finite (m)", r.apex));
    }
    for (k, v) in [
        ("shaft_tilt", r.shaft_tilt),
        ("precone", r.precone),
        ("azimuth", r.azimuth / 4.0),
    ] {
        if !(v.is_finite() && v.abs() < 90.0) {
            return Err(format!(
                "[rotor] {k} = {v}: must be finite and within ±90° (azimuth ±360°)"
            ));
        }
    }
    if !(1..=MAX_BLADES).contains(&r.blades) {
        return Err(format!(
            "[rotor] blades = {}: must be 1 to {MAX_BLADES}",
            r.blades
        ));
    }
    super::positive("[rotor] hub_radius", r.hub_radius)?;
    if !(r.tip_radius.is_finite() && r.tip_radius > r.hub_radius) {
        return Err(format!(
            "[rotor] tip_radius = {}: must be above hub_radius = {} (m)",
            r.tip_radius, r.hub_radius
        ));
    }
    Ok(())
}

/// `[rotor]` initial state, generator, blade structure and speed control.
fn check_rotor_settings(case: &super::Case, r: &RotorSpec) -> Result<(), String> {
    for (k, v) in [
        ("speed", r.speed),
        ("pitch", r.pitch),
        ("generator_torque", r.generator_torque),
    ] {
        if !v.is_finite() {
            return Err(format!("[rotor] {k} = {v}: must be finite"));
        }
    }
    super::non_negative("[rotor] generator_inertia", r.generator_inertia)?;
    super::positive("[rotor] gearbox_ratio", r.gearbox_ratio)?;
    if !(r.generator_efficiency > 0.0 && r.generator_efficiency <= 100.0) {
        return Err(format!(
            "[rotor] generator_efficiency = {}: must be in (0, 100] (%)",
            r.generator_efficiency
        ));
    }
    if !r.rigid && r.structure.is_none() {
        return Err("[rotor] rigid = false needs `structure` (the blades' beam properties)".into());
    }
    if !(1..=MAX_BLADE_ELEMENTS).contains(&r.blade_elements) {
        return Err(format!(
            "[rotor] blade_elements = {}: must be 1 to {MAX_BLADE_ELEMENTS}",
            r.blade_elements
        ));
    }
    super::non_negative("[rotor] blade_damping", r.blade_damping)?;
    if r.fixed_speed && case.controller.is_some() {
        return Err(
            "[rotor] fixed_speed = true holds the speed itself: remove it or the [controller]"
                .into(),
        );
    }
    Ok(())
}

/// Checks the turbine's file keys exist: `[rotor] blade`, `structure`; `[controller] library`,
/// `input`.
pub(super) fn check_files(case: &super::LoadedCase) -> Result<(), String> {
    let c = &case.case;
    if let Some(r) = &c.rotor {
        case.check_file("[rotor] blade", &r.blade)?;
        if let Some(f) = &r.structure {
            case.check_file("[rotor] structure", f)?;
        }
    }
    if let Some(ct) = &c.controller {
        let hint = " (the README's set-up installs ROSCO's libdiscon.so into fmpy_tests/.venv)";
        case.check_file("[controller] library", &ct.library)
            .map_err(|e| format!("{e}{hint}"))?;
        case.check_file("[controller] input", &ct.input)
            .map_err(|e| format!("{e}{hint}"))?;
    }
    Ok(())
}
