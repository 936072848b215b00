//! THE variable table of a HydroFMU for N bodies (docs/contracts.md, "FMU contract").
//!
//! | name | type | causality / variability / initial | start |
//! |---|---|---|---|
//! | `body[i].position[k]`, k = 1..6 | Real | input / continuous / — | cg of body i; 0, 0, 0 |
//! | `body[i].velocity[k]` | Real | input / continuous / — | 0 |
//! | `body[i].acceleration[k]` | Real | input / continuous / — | 0 |
//! | `body[i].force[k]` | Real | output / continuous / calculated | — |
//! | `body[i].force_hydrostatic[k]` | Real | output / continuous / calculated | — |
//! | `body[i].force_radiation[k]` | Real | output / continuous / calculated | — |
//! | `body[i].force_excitation[k]` | Real | output / continuous / calculated | — |
//! | `added_mass[r,c]`, r, c = 1..6N | Real | output / continuous / calculated (1) | — |
//! | `wave.elevation` | Real | output / continuous / calculated (1) | — |
//! | `wave.type` | Integer | parameter / fixed / exact | 0 |
//! | `wave.spectrum` | Integer | parameter / fixed / exact | 0 |
//! | `wave.seed` | Integer | parameter / fixed / exact | 1 |
//! | `wave.n_frequencies` | Integer | parameter / fixed / exact | 1000 |
//! | `wave.height` | Real | parameter / fixed / exact | 1 m |
//! | `wave.period` | Real | parameter / fixed / exact | 8 s |
//! | `wave.Hs` | Real | parameter / fixed / exact | 2 m |
//! | `wave.Tp` | Real | parameter / fixed / exact | 12 s |
//! | `wave.gamma` | Real | parameter / fixed / exact | 3.3 |
//! | `wave.direction` | Real | parameter / fixed / exact | 0 deg |
//! | `wave.ramp` | Real | parameter / fixed / exact | 0 s |
//! | `added_mass_in_force` | Boolean | parameter / fixed / exact | false |
//! | `bem_file` | String | parameter / fixed / exact | the packaged file name |
//! | `wave.elevation_file` (2) | String | parameter / fixed / exact | "" |
//! | `radiation.method` (2) | Integer | parameter / fixed / exact | 0 |
//! | `body[i].force_viscous[k]` (2) | Real | output / continuous / calculated | — |
//! | `viscous.members` (2) | String | parameter / fixed / exact | "" |
//! | `viscous.stretching` (2) | Integer | parameter / fixed / exact | 0 |
//! | `body[i].quadratic_drag[r,c]`, r, c = 1..6 (2) | Real | parameter / fixed / exact | 0 |
//! | `body[i].quadratic_drag_point[k]`, k = 1..3 (2) | Real | parameter / fixed / exact | cg_i |
//! | `body[i].quadratic_drag_relative` (2) | Boolean | parameter / fixed / exact | true |
//!
//! (1) with `dependencies=""` in the ModelStructure. (2) extension of the contract. cg_i: the
//! reference point of body i ([`BodyInfo::cg`]).
//!
//! `wave.elevation_file` is an extension of the contract: for `wave.type = 3` (imported
//! elevation) it names a text file inside `resources/` with lines `t eta` or `t : eta`.
//! `radiation.method` is an extension too: 0 = convolution (eq. 10, the default), 1 = the fitted
//! state-space realization. It is an Integer enumeration (this crate writes no FMI
//! `<TypeDefinitions>`), with min/max 0/1 in the XML; other values are refused with fmi2Error.
//!
//! The viscous loads (`hydrofmu::forces::viscous`, the floating-wind issue) are extensions as
//! well: `body[i].quadratic_drag[r,c]` is the 6×6 quadratic drag matrix B of body i (HydroDyn's
//! `AddBQuad`, F_r = −Σ_c B_rc |V_c| V_c on the velocity relative to the water) about the point
//! `body[i].quadratic_drag_point[k]` (world, at equilibrium; default the reference point), on the
//! twist relative to the water unless `body[i].quadratic_drag_relative` is false (then on the
//! body's own twist, as HydroDyn's `AddBQuad` and WEC-Sim's `quadDrag`), `viscous.members`
//! the Morison members as text (records `body x1 y1 z1 x2 y2 z2 D Cd [AxCd1 AxCd2 [strip]]`
//! separated by `;` or new lines), `viscous.stretching` the water kinematics above the mean
//! level (0 none, 1 vertical, 2 Wheeler), and `body[i].force_viscous[k]` their force, which
//! `body[i].force` includes.
//!
//! Value references (unique over all types; the XML lists the variables in this order):
//!
//! ```text
//! parameters            1 ..= 17              (Param order below; 18..99 reserved)
//! wave.elevation        100                   (101..999 reserved for scalar outputs)
//! body[i] quantity g, k 1000 + 100·(i−1) + 10·g + (k−1)   g = 0 position, 1 velocity,
//!                       2 acceleration, 3 force, 4 force_hydrostatic, 5 force_radiation,
//!                       6 force_excitation, 7 force_viscous (8..9 reserved)
//! added_mass[r,c]       100_000_000 + 6N·(r−1) + (c−1)
//! body[i].quadratic_drag[r,c]  200_000_000 + 36·(i−1) + 6·(r−1) + (c−1)
//! body[i].quadratic_drag_point[k]  300_000_000 + 3·(i−1) + (k−1)
//! body[i].quadratic_drag_relative  400_000_000 + (i−1)
//! ```
//!
//! Indices inside [`VarId`] are 0-based; names are 1-based.

/// Most components `wave.n_frequencies` may ask for: 20 000, twenty times the default 1000 (the
/// excitation sum and its table grow with it; a real sea state needs a few hundred to a few
/// thousand). A larger value is fmi2Error, not an allocation that aborts the importer.
pub const MAX_WAVE_FREQUENCIES: i32 = 20_000;

/// Shortest `wave.period` / `wave.Tp` accepted (s): 0.1 s, ω = 63 rad/s (a 1.6 cm deep-water
/// wave, far above any coefficient file's frequencies). Shorter periods make the wave number
/// ω²/g overflow (T = 1e-300 s gives NaN forces).
pub const MIN_WAVE_PERIOD: f64 = 0.1;

/// Longest `wave.period` / `wave.Tp` accepted (s): 10 000 s, ω = 6.3e-4 rad/s.
pub const MAX_WAVE_PERIOD: f64 = 1.0e4;

/// Largest `wave.height` / `wave.Hs` accepted (m): 100 m, above any recorded sea state (the
/// largest measured single waves are ~30 m); linear theory is long invalid there, but the
/// forces stay finite.
pub const MAX_WAVE_HEIGHT: f64 = 100.0;

/// Largest JONSWAP `wave.gamma` accepted: 100 (real seas: 1–7).
pub const MAX_WAVE_GAMMA: f64 = 100.0;

use crate::naming::is_structured_name;
use crate::units::{added_mass_unit, dof_unit, quadratic_drag_unit};
use crate::{global_dof, DOF_PER_BODY};

/// Largest supported number of bodies (keeps the value-reference blocks apart).
pub const MAX_BODIES: usize = 1000;

const PARAM_BASE: u32 = 1;
const WAVE_ELEVATION_VR: u32 = 100;
const BODY_BASE: u32 = 1000;
const BODY_STRIDE: u32 = 100;
const GROUP_STRIDE: u32 = 10;
const ADDED_MASS_BASE: u32 = 100_000_000;
/// Above the largest added-mass reference (100_000_000 + (6·MAX_BODIES)² = 136_000_000).
const QUADRATIC_DRAG_BASE: u32 = 200_000_000;
const QUADRATIC_DRAG_POINT_BASE: u32 = 300_000_000;
const QUADRATIC_DRAG_RELATIVE_BASE: u32 = 400_000_000;

/// FMI scalar types: the element inside a `ScalarVariable` and the `fmi2Get*`/`fmi2Set*`
/// family that reaches the variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// `<Real>` (`fmi2Real` = f64): kinematics, forces, added mass, Real parameters, drag.
    Real,
    /// `<Integer>` (`fmi2Integer` = i32): the enumerations and counts among the parameters
    /// (`wave.type`, `wave.spectrum`, `wave.seed`, `wave.n_frequencies`, `radiation.method`,
    /// `viscous.stretching`).
    Integer,
    /// `<Boolean>` (`fmi2Boolean`): `added_mass_in_force`, `body[i].quadratic_drag_relative`.
    Boolean,
    /// `<String>` (`fmi2String`): `bem_file`, `wave.elevation_file`, `viscous.members`.
    String,
}

impl ScalarType {
    /// The XML element name.
    pub fn xml_name(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        }
    }
}

/// FMI 2.0 causality (the subset HydroFMU uses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// `causality="parameter"`: set by the importer before initialization (always with
    /// variability `fixed`, initial `exact`): [`Param`] and the per-body quadratic drag entries.
    Parameter,
    /// `causality="input"`: `body[i].position|velocity|acceleration[k]`, set at every
    /// communication point (variability `continuous`, no `initial`).
    Input,
    /// `causality="output"`: forces, `wave.elevation` and `added_mass[r,c]`, computed by the FMU
    /// (variability `continuous`, initial `calculated`).
    Output,
}

impl Causality {
    /// The value of the XML `causality` attribute (`"parameter"`, `"input"`, `"output"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI 2.0 variability (the subset HydroFMU uses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    /// `variability="fixed"`: constant after initialization; every parameter.
    Fixed,
    /// `variability="continuous"`: may change at any communication point; every input and output.
    Continuous,
}

impl Variability {
    /// The value of the XML `variability` attribute (`"fixed"`, `"continuous"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` (the subset HydroFMU uses; inputs carry none, as the standard requires).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// `initial="exact"`: the `start` value is the initial value; every parameter.
    Exact,
    /// `initial="calculated"`: computed by the FMU, no `start`; every output.
    Calculated,
}

impl Initial {
    /// The value of the XML `initial` attribute (`"exact"`, `"calculated"`).
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value (the `start` attribute of the type element), of the variable's
/// [`ScalarType`]. Outputs have none; the defaults are [`Param::default_start`], 0 for the
/// kinematic inputs except the position of the reference point (the cg), 0 for the quadratic
/// drag matrix, the cg for its point, true for `quadratic_drag_relative`.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// Start of a Real variable, in the variable's unit (written in Rust's shortest round-trip
    /// form).
    Real(f64),
    /// Start of an Integer variable.
    Integer(i32),
    /// Start of a Boolean variable (written `true`/`false`).
    Boolean(bool),
    /// Start of a String variable (written as is, XML-escaped by the writer).
    String(String),
}

impl Start {
    /// The value as written in the XML `start` attribute (Reals in Rust's shortest round-trip
    /// form, which is a valid xs:double).
    pub fn to_xml(&self) -> String {
        match self {
            Start::Real(x) => format!("{x:?}"),
            Start::Integer(i) => i.to_string(),
            Start::Boolean(b) => b.to_string(),
            Start::String(s) => s.clone(),
        }
    }
}

/// The parameters, in value-reference order (`wave.type` = 1, …, `wave.elevation_file` = 14,
/// `radiation.method` = 15, `viscous.members` = 16, `viscous.stretching` = 17). New parameters
/// are appended: value references never move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Param {
    /// `wave.type` (Integer): 0 still water, 1 regular, 2 irregular, 3 imported elevation.
    /// Default 0.
    WaveType,
    /// `wave.height` (Real, m): regular wave height H. Default 1 m.
    WaveHeight,
    /// `wave.period` (Real, s): regular wave period. Default 8 s.
    WavePeriod,
    /// `wave.Hs` (Real, m): significant wave height. Default 2 m.
    WaveHs,
    /// `wave.Tp` (Real, s): peak period. Default 12 s.
    WaveTp,
    /// `wave.spectrum` (Integer): 0 Pierson–Moskowitz, 1 JONSWAP. Default 0.
    WaveSpectrum,
    /// `wave.gamma` (Real): JONSWAP peak enhancement γ ≥ 1. Default 3.3.
    WaveGamma,
    /// `wave.seed` (Integer ≥ 0): random-phase seed. Default 1.
    WaveSeed,
    /// `wave.n_frequencies` (Integer ≥ 2): irregular-sea components. Default 1000.
    WaveNFrequencies,
    /// `wave.direction` (Real, deg): direction of travel, 0 = toward +x. Default 0.
    WaveDirection,
    /// `wave.ramp` (Real, s): cosine ramp duration. Default 0 (no ramp).
    WaveRamp,
    /// `added_mass_in_force` (Boolean): include −A∞ q̈ in `body[i].force`. Default false.
    AddedMassInForce,
    /// `bem_file` (String): coefficient file name inside `resources/`. Default: the packaged file.
    BemFile,
    /// `wave.elevation_file` (String, extension): elevation record inside `resources/` for
    /// `wave.type = 3`, lines `t eta` or `t : eta`. Default "" (none).
    WaveElevationFile,
    /// `radiation.method` (Integer, extension): 0 convolution (eq. 10), 1 state space (fitted
    /// modal realization of K(t)). Default 0.
    RadiationMethod,
    /// `viscous.members` (String, extension): Morison drag members, records
    /// `body x1 y1 z1 x2 y2 z2 D Cd [AxCd1 AxCd2 [strip]]` (1-based body, ends in m at
    /// equilibrium, diameter m, transverse and end axial drag coefficients, strip length m;
    /// defaults 0, 0, 1 m) separated by `;` or new lines. Default "" (none).
    ViscousMembers,
    /// `viscous.stretching` (Integer, extension): water kinematics above the mean level for the
    /// viscous loads: 0 none (zero above z = 0), 1 vertical, 2 Wheeler. Default 0.
    ViscousStretching,
}

impl Param {
    /// Every parameter in value-reference order: `ALL[i]` has value reference `1 + i`.
    pub const ALL: [Param; 17] = [
        Param::WaveType,
        Param::WaveHeight,
        Param::WavePeriod,
        Param::WaveHs,
        Param::WaveTp,
        Param::WaveSpectrum,
        Param::WaveGamma,
        Param::WaveSeed,
        Param::WaveNFrequencies,
        Param::WaveDirection,
        Param::WaveRamp,
        Param::AddedMassInForce,
        Param::BemFile,
        Param::WaveElevationFile,
        Param::RadiationMethod,
        Param::ViscousMembers,
        Param::ViscousStretching,
    ];

    /// The variable name (as in the XML and in the case files of the host), e.g. `wave.Hs`.
    pub fn name(self) -> &'static str {
        match self {
            Param::WaveType => "wave.type",
            Param::WaveHeight => "wave.height",
            Param::WavePeriod => "wave.period",
            Param::WaveHs => "wave.Hs",
            Param::WaveTp => "wave.Tp",
            Param::WaveSpectrum => "wave.spectrum",
            Param::WaveGamma => "wave.gamma",
            Param::WaveSeed => "wave.seed",
            Param::WaveNFrequencies => "wave.n_frequencies",
            Param::WaveDirection => "wave.direction",
            Param::WaveRamp => "wave.ramp",
            Param::AddedMassInForce => "added_mass_in_force",
            Param::BemFile => "bem_file",
            Param::WaveElevationFile => "wave.elevation_file",
            Param::RadiationMethod => "radiation.method",
            Param::ViscousMembers => "viscous.members",
            Param::ViscousStretching => "viscous.stretching",
        }
    }

    /// The FMI type: Integer for the enumerations, seed and component count, Boolean for
    /// `added_mass_in_force`, String for the file names and `viscous.members`, Real otherwise.
    pub fn scalar_type(self) -> ScalarType {
        match self {
            Param::WaveType
            | Param::WaveSpectrum
            | Param::WaveSeed
            | Param::WaveNFrequencies
            | Param::RadiationMethod
            | Param::ViscousStretching => ScalarType::Integer,
            Param::AddedMassInForce => ScalarType::Boolean,
            Param::BemFile | Param::WaveElevationFile | Param::ViscousMembers => ScalarType::String,
            _ => ScalarType::Real,
        }
    }

    /// Default (start) value; `bem_file` is the packaged file's name.
    pub fn default_start(self, bem_file: &str) -> Start {
        match self {
            Param::WaveType => Start::Integer(0),
            Param::WaveHeight => Start::Real(1.0),
            Param::WavePeriod => Start::Real(8.0),
            Param::WaveHs => Start::Real(2.0),
            Param::WaveTp => Start::Real(12.0),
            Param::WaveSpectrum => Start::Integer(0),
            Param::WaveGamma => Start::Real(3.3),
            Param::WaveSeed => Start::Integer(1),
            Param::WaveNFrequencies => Start::Integer(1000),
            Param::WaveDirection => Start::Real(0.0),
            Param::WaveRamp => Start::Real(0.0),
            Param::AddedMassInForce => Start::Boolean(false),
            Param::BemFile => Start::String(bem_file.to_string()),
            Param::WaveElevationFile => Start::String(String::new()),
            Param::RadiationMethod => Start::Integer(0),
            Param::ViscousMembers => Start::String(String::new()),
            Param::ViscousStretching => Start::Integer(0),
        }
    }

    /// The `unit` attribute: m for the wave heights, s for the periods and the ramp, deg for the
    /// direction, none for the dimensionless, Integer, Boolean and String parameters.
    pub fn unit(self) -> Option<&'static str> {
        match self {
            Param::WaveHeight | Param::WaveHs => Some("m"),
            Param::WavePeriod | Param::WaveTp | Param::WaveRamp => Some("s"),
            Param::WaveDirection => Some("deg"),
            _ => None,
        }
    }

    /// Inclusive range written as `min`/`max` (the binary checks it too; strict positivity of
    /// heights and periods is checked by the binary only).
    pub fn range(self) -> (Option<f64>, Option<f64>) {
        match self {
            Param::WaveType => (Some(0.0), Some(3.0)),
            Param::WaveSpectrum | Param::RadiationMethod => (Some(0.0), Some(1.0)),
            Param::ViscousStretching => (Some(0.0), Some(2.0)),
            Param::WaveSeed => (Some(0.0), None),
            Param::WaveNFrequencies => (Some(2.0), Some(MAX_WAVE_FREQUENCIES as f64)),
            Param::WaveGamma => (Some(1.0), Some(MAX_WAVE_GAMMA)),
            Param::WaveHeight | Param::WaveHs => (Some(0.0), Some(MAX_WAVE_HEIGHT)),
            Param::WavePeriod | Param::WaveTp => (Some(MIN_WAVE_PERIOD), Some(MAX_WAVE_PERIOD)),
            Param::WaveRamp => (Some(0.0), None),
            _ => (None, None),
        }
    }

    /// The `description` attribute of the parameter in the XML.
    pub fn description(self) -> &'static str {
        match self {
            Param::WaveType => {
                "wave kind: 0 still water, 1 regular, 2 irregular, 3 imported elevation \
                 (wave.elevation_file)"
            }
            Param::WaveHeight => "regular wave height H (crest to trough)",
            Param::WavePeriod => "regular wave period",
            Param::WaveHs => "irregular sea: significant wave height",
            Param::WaveTp => "irregular sea: peak period",
            Param::WaveSpectrum => "irregular sea spectrum: 0 Pierson-Moskowitz, 1 JONSWAP",
            Param::WaveGamma => "JONSWAP peak-enhancement factor (>= 1)",
            Param::WaveSeed => "irregular sea: seed of the random phases",
            Param::WaveNFrequencies => "irregular sea: number of components, 0.001-1 Hz",
            Param::WaveDirection => {
                "direction of wave travel, 0 = toward +x, counter-clockwise from above"
            }
            Param::WaveRamp => "duration of the cosine start-up ramp of the waves (0 = none)",
            Param::AddedMassInForce => {
                "include -Ainf*acceleration in body[i].force (for importers without an \
                 added-mass matrix)"
            }
            Param::BemFile => "hydrodynamic coefficient file inside resources/",
            Param::WaveElevationFile => {
                "wave.type = 3: elevation record inside resources/, lines 't eta' or 't : eta' \
                 (HydroFMU extension)"
            }
            Param::RadiationMethod => {
                "radiation memory force: 0 convolution of K(t) with the velocity history \
                 (default), 1 fitted state-space realization of K(t) (HydroFMU extension)"
            }
            Param::ViscousMembers => {
                "Morison drag members: records 'body x1 y1 z1 x2 y2 z2 D Cd [AxCd1 AxCd2 \
                 [strip]]' separated by ';' or new lines (1-based body; ends in m, world, at \
                 equilibrium; strip length default 1 m) (HydroFMU extension)"
            }
            Param::ViscousStretching => {
                "water kinematics above the mean level for the viscous loads: 0 none, \
                 1 vertical, 2 Wheeler (HydroFMU extension)"
            }
        }
    }

    fn index(self) -> u32 {
        Param::ALL.iter().position(|p| *p == self).unwrap() as u32
    }
}

/// Per-body quantities, in value-reference order: group g of body i (0-based) holds the six
/// Real variables `body[i+1].<name>[1..6]` at value references `1000 + 100·i + 10·g + k`,
/// k = 0..5 (surge, sway, heave, roll, pitch, yaw; world frame, about the reference point).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BodyGroup {
    /// g = 0, `position` (input, m / rad): the reference point in the world frame
    /// (start = cg) and the Cardan XYZ angles relative to the equilibrium orientation (start 0).
    Position,
    /// g = 1, `velocity` (input, m/s / rad/s): linear and angular velocity, world frame.
    /// Start 0.
    Velocity,
    /// g = 2, `acceleration` (input, m/s2 / rad/s2): used only when `added_mass_in_force`.
    /// Start 0.
    Acceleration,
    /// g = 3, `force` (output, N / N.m): the total hydrodynamic load (the sum of the groups
    /// below, −A∞ q̈ only when `added_mass_in_force`).
    Force,
    /// g = 4, `force_hydrostatic` (output, N / N.m): buoyancy − K_hs (q − q0).
    ForceHydrostatic,
    /// g = 5, `force_radiation` (output, N / N.m): the radiation memory load (convolution of
    /// K(t) with the velocity history, or its state-space fit).
    ForceRadiation,
    /// g = 6, `force_excitation` (output, N / N.m): the wave excitation load.
    ForceExcitation,
    /// g = 7, `force_viscous` (output, N / N.m): quadratic drag and Morison members
    /// (extension); included in `force`.
    ForceViscous,
}

impl BodyGroup {
    /// Every group in value-reference order: `ALL[g]` is group g (offset `10·g`).
    pub const ALL: [BodyGroup; 8] = [
        BodyGroup::Position,
        BodyGroup::Velocity,
        BodyGroup::Acceleration,
        BodyGroup::Force,
        BodyGroup::ForceHydrostatic,
        BodyGroup::ForceRadiation,
        BodyGroup::ForceExcitation,
        BodyGroup::ForceViscous,
    ];

    /// The member name after `body[i].`.
    pub fn name(self) -> &'static str {
        match self {
            BodyGroup::Position => "position",
            BodyGroup::Velocity => "velocity",
            BodyGroup::Acceleration => "acceleration",
            BodyGroup::Force => "force",
            BodyGroup::ForceHydrostatic => "force_hydrostatic",
            BodyGroup::ForceRadiation => "force_radiation",
            BodyGroup::ForceExcitation => "force_excitation",
            BodyGroup::ForceViscous => "force_viscous",
        }
    }

    /// Whether the group is an FMI input (position, velocity, acceleration); the other groups
    /// are outputs.
    pub fn is_input(self) -> bool {
        matches!(
            self,
            BodyGroup::Position | BodyGroup::Velocity | BodyGroup::Acceleration
        )
    }

    /// Unit of dof k (0-based).
    pub fn unit(self, k: usize) -> &'static str {
        match self {
            BodyGroup::Position => dof_unit(k, "m", "rad"),
            BodyGroup::Velocity => dof_unit(k, "m/s", "rad/s"),
            BodyGroup::Acceleration => dof_unit(k, "m/s2", "rad/s2"),
            _ => dof_unit(k, "N", "N.m"),
        }
    }

    fn index(self) -> u32 {
        BodyGroup::ALL.iter().position(|g| *g == self).unwrap() as u32
    }
}

/// The typed identity of a variable (0-based indices).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarId {
    /// A global parameter (value references 1..=17, see [`Param`]).
    Param(Param),
    /// `wave.elevation` (Real output, m, value reference 100): the wave elevation at the origin,
    /// ramp included; `dependencies=""`.
    WaveElevation,
    /// `body[i].<group>[k]` (Real input or output by [`BodyGroup::is_input`]; value reference
    /// `1000 + 100·body + 10·g + dof`).
    Body {
        /// 0-based body index, 0..N.
        body: usize,
        /// The quantity (position, velocity, …, force_viscous).
        group: BodyGroup,
        /// 0-based dof, 0..6 (surge, sway, heave, roll, pitch, yaw).
        dof: usize,
    },
    /// `added_mass[r,c]` (Real output, kg / kg.m / kg.m2; value reference
    /// `100_000_000 + 6N·row + col`): the infinite-frequency added mass A∞ of the global dof;
    /// `dependencies=""`.
    AddedMass {
        /// 0-based global dof of the force row, `6·body + dof`, 0..6N.
        row: usize,
        /// 0-based global dof of the acceleration column, 0..6N.
        col: usize,
    },
    /// `body[i].quadratic_drag[r,c]` (a Real parameter; indices 0-based).
    /// Value reference `200_000_000 + 36·body + 6·row + col`, unit by
    /// [`quadratic_drag_unit`], start 0.
    QuadraticDrag {
        /// 0-based body index, 0..N.
        body: usize,
        /// 0-based dof of the load, 0..6.
        row: usize,
        /// 0-based dof of the velocity, 0..6.
        col: usize,
    },
    /// `body[i].quadratic_drag_point[k]` (a Real parameter; indices 0-based).
    /// Value reference `300_000_000 + 3·body + dof`, m, world frame at equilibrium, start the cg.
    QuadraticDragPoint {
        /// 0-based body index, 0..N.
        body: usize,
        /// 0-based coordinate, 0..3 (x, y, z).
        dof: usize,
    },
    /// `body[i].quadratic_drag_relative` (a Boolean parameter; index 0-based).
    /// Value reference `400_000_000 + body`, start true.
    QuadraticDragRelative {
        /// 0-based body index, 0..N.
        body: usize,
    },
}

impl VarId {
    /// Value reference of this variable in an FMU with `n_bodies` bodies (see the module docs).
    pub fn value_reference(self, n_bodies: usize) -> u32 {
        match self {
            VarId::Param(p) => PARAM_BASE + p.index(),
            VarId::WaveElevation => WAVE_ELEVATION_VR,
            VarId::Body { body, group, dof } => {
                BODY_BASE + BODY_STRIDE * body as u32 + GROUP_STRIDE * group.index() + dof as u32
            }
            VarId::AddedMass { row, col } => {
                ADDED_MASS_BASE + (DOF_PER_BODY * n_bodies * row + col) as u32
            }
            VarId::QuadraticDrag { body, row, col } => {
                QUADRATIC_DRAG_BASE + (36 * body + 6 * row + col) as u32
            }
            VarId::QuadraticDragPoint { body, dof } => {
                QUADRATIC_DRAG_POINT_BASE + (3 * body + dof) as u32
            }
            VarId::QuadraticDragRelative { body } => QUADRATIC_DRAG_RELATIVE_BASE + body as u32,
        }
    }

    /// The variable with value reference `vr`, if there is one for `n_bodies` bodies.
    pub fn from_value_reference(vr: u32, n_bodies: usize) -> Option<VarId> {
        let n = DOF_PER_BODY * n_bodies;
        if (PARAM_BASE..PARAM_BASE + Param::ALL.len() as u32).contains(&vr) {
            return Some(VarId::Param(Param::ALL[(vr - PARAM_BASE) as usize]));
        }
        if vr == WAVE_ELEVATION_VR {
            return Some(VarId::WaveElevation);
        }
        if vr >= QUADRATIC_DRAG_RELATIVE_BASE {
            let i = (vr - QUADRATIC_DRAG_RELATIVE_BASE) as usize;
            return (i < n_bodies).then_some(VarId::QuadraticDragRelative { body: i });
        }
        if vr >= QUADRATIC_DRAG_POINT_BASE {
            let i = (vr - QUADRATIC_DRAG_POINT_BASE) as usize;
            return (i < 3 * n_bodies).then_some(VarId::QuadraticDragPoint {
                body: i / 3,
                dof: i % 3,
            });
        }
        if vr >= QUADRATIC_DRAG_BASE {
            let i = (vr - QUADRATIC_DRAG_BASE) as usize;
            return (i < 36 * n_bodies).then_some(VarId::QuadraticDrag {
                body: i / 36,
                row: (i % 36) / 6,
                col: i % 6,
            });
        }
        if vr >= ADDED_MASS_BASE {
            let i = (vr - ADDED_MASS_BASE) as usize;
            return (i < n * n).then(|| VarId::AddedMass {
                row: i / n,
                col: i % n,
            });
        }
        if vr >= BODY_BASE {
            let x = vr - BODY_BASE;
            let body = (x / BODY_STRIDE) as usize;
            let group = ((x % BODY_STRIDE) / GROUP_STRIDE) as usize;
            let dof = (x % GROUP_STRIDE) as usize;
            if body < n_bodies && group < BodyGroup::ALL.len() && dof < DOF_PER_BODY {
                return Some(VarId::Body {
                    body,
                    group: BodyGroup::ALL[group],
                    dof,
                });
            }
        }
        None
    }

    /// The structured name (1-based indices).
    pub fn name(self) -> String {
        match self {
            VarId::Param(p) => p.name().to_string(),
            VarId::WaveElevation => "wave.elevation".to_string(),
            VarId::Body { body, group, dof } => {
                format!("body[{}].{}[{}]", body + 1, group.name(), dof + 1)
            }
            VarId::AddedMass { row, col } => format!("added_mass[{},{}]", row + 1, col + 1),
            VarId::QuadraticDrag { body, row, col } => {
                format!("body[{}].quadratic_drag[{},{}]", body + 1, row + 1, col + 1)
            }
            VarId::QuadraticDragPoint { body, dof } => {
                format!("body[{}].quadratic_drag_point[{}]", body + 1, dof + 1)
            }
            VarId::QuadraticDragRelative { body } => {
                format!("body[{}].quadratic_drag_relative", body + 1)
            }
        }
    }

    /// The FMI type: the parameter's own, Boolean for `quadratic_drag_relative`, Real otherwise.
    pub fn scalar_type(self) -> ScalarType {
        match self {
            VarId::Param(p) => p.scalar_type(),
            VarId::QuadraticDragRelative { .. } => ScalarType::Boolean,
            _ => ScalarType::Real,
        }
    }

    /// The causality: parameter for [`Param`] and the quadratic drag entries, input for the
    /// position, velocity and acceleration groups, output otherwise.
    pub fn causality(self) -> Causality {
        match self {
            VarId::Param(_)
            | VarId::QuadraticDrag { .. }
            | VarId::QuadraticDragPoint { .. }
            | VarId::QuadraticDragRelative { .. } => Causality::Parameter,
            VarId::Body { group, .. } if group.is_input() => Causality::Input,
            _ => Causality::Output,
        }
    }
}

/// One body as the table needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyInfo {
    /// Name from the BEM file (descriptions only).
    pub name: String,
    /// Reference point = equilibrium position (m), the start value of `position[1..3]`.
    pub cg: [f64; 3],
}

/// What the table is built from: the packaged BEM file's name and its bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// File name (no directory) of the coefficient file inside `resources/`.
    pub bem_file: String,
    /// The bodies in file order; body i (0-based) is `body[i+1]` in the names. 1..=[`MAX_BODIES`].
    pub bodies: Vec<BodyInfo>,
}

/// One scalar variable: one `ScalarVariable` element of `ModelVariables`, with its attributes
/// and those of its type element.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// The typed identity the other fields are derived from.
    pub id: VarId,
    /// The structured name ([`VarId::name`], 1-based indices), attribute `name`.
    pub name: String,
    /// The value reference ([`VarId::value_reference`] for the table's N), attribute
    /// `valueReference`; unique over all types.
    pub value_reference: u32,
    /// The type element (`Real`, `Integer`, `Boolean`, `String`).
    pub scalar_type: ScalarType,
    /// Attribute `causality`.
    pub causality: Causality,
    /// Attribute `variability`: fixed for parameters, continuous for inputs and outputs.
    pub variability: Variability,
    /// `None` for inputs (the standard forbids `initial` there).
    pub initial: Option<Initial>,
    /// Attribute `start` of the type element: parameters and inputs; `None` for outputs.
    pub start: Option<Start>,
    /// Attribute `unit` of the type element, one of [`UNITS`](crate::units::UNITS); `None` for
    /// dimensionless and non-Real variables.
    pub unit: Option<&'static str>,
    /// Attribute `min` (inclusive; [`Param::range`]), written as an integer for Integer types.
    pub min: Option<f64>,
    /// Attribute `max` (inclusive; [`Param::range`]), written as an integer for Integer types.
    pub max: Option<f64>,
    /// Attribute `description` (body names from the BEM file included).
    pub description: String,
}

/// The variable table for N bodies, sorted by value reference (= the XML order).
#[derive(Clone, Debug, PartialEq)]
pub struct VariableTable {
    /// Number of bodies N, 1..=[`MAX_BODIES`]; the value references of `added_mass` depend on it.
    pub n_bodies: usize,
    /// Every variable, sorted by increasing value reference (1 + the position is the
    /// `ModelVariables` index of [`VariableTable::index_of`]).
    pub variables: Vec<Variable>,
}

const POS_DESC: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

impl VariableTable {
    /// Builds the table. Errors: no body, more than [`MAX_BODIES`], or a file name that is empty,
    /// contains a path separator or is not valid in an XML attribute.
    pub fn new(info: &ModelInfo) -> Result<Self, String> {
        check_model_info(info)?;
        let nb = info.bodies.len();
        let mut vars = Vec::new();
        push_parameters(&mut vars, nb, &info.bem_file);
        vars.push(output(
            VarId::WaveElevation,
            nb,
            Some("m"),
            "wave elevation at the origin (ramp included)".into(),
        ));
        for (b, body) in info.bodies.iter().enumerate() {
            push_body_variables(&mut vars, nb, b, body);
        }
        for (b, body) in info.bodies.iter().enumerate() {
            push_drag_parameters(&mut vars, nb, b, body);
        }
        push_added_mass(&mut vars, nb);
        vars.sort_by_key(|v| v.value_reference);
        Ok(VariableTable {
            n_bodies: nb,
            variables: vars,
        })
    }

    /// Number of dof, 6N.
    pub fn n_dof(&self) -> usize {
        DOF_PER_BODY * self.n_bodies
    }

    /// The variable with value reference `vr`.
    pub fn by_value_reference(&self, vr: u32) -> Option<&Variable> {
        self.variables
            .binary_search_by_key(&vr, |v| v.value_reference)
            .ok()
            .map(|i| &self.variables[i])
    }

    /// 1-based index of the variable in `ModelVariables` (the ModelStructure reference).
    pub fn index_of(&self, id: VarId) -> Option<usize> {
        let vr = id.value_reference(self.n_bodies);
        self.variables
            .binary_search_by_key(&vr, |v| v.value_reference)
            .ok()
            .map(|i| i + 1)
    }

    /// The variable with a given name.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The inputs an output depends on (direct feedthrough at one communication point):
    /// - `force_hydrostatic` of body i: the six positions of body i (K_hs (q − q0));
    /// - `force_radiation`: all velocities (K(0)·q̇(t) is the first term of the convolution and
    ///   K has full body-to-body blocks);
    /// - `force_excitation` of body i: x, y of body i (the phase k·Δx of a regular/irregular
    ///   wave);
    /// - `force`: the union, plus all accelerations (−A∞ q̈ when `added_mass_in_force`);
    /// - `wave.elevation`, `added_mass`: nothing (`dependencies=""`).
    pub fn dependencies(&self, id: VarId) -> Vec<VarId> {
        let nb = self.n_bodies;
        let all = |group: BodyGroup| {
            (0..nb).flat_map(move |b| {
                (0..DOF_PER_BODY).map(move |k| VarId::Body {
                    body: b,
                    group,
                    dof: k,
                })
            })
        };
        let mut deps: Vec<VarId> = match id {
            VarId::Body { body, group, .. } => {
                let own = |g: BodyGroup, ks: std::ops::Range<usize>| {
                    ks.map(move |k| VarId::Body {
                        body,
                        group: g,
                        dof: k,
                    })
                };
                match group {
                    BodyGroup::ForceHydrostatic => own(BodyGroup::Position, 0..6).collect(),
                    BodyGroup::ForceRadiation => all(BodyGroup::Velocity).collect(),
                    BodyGroup::ForceExcitation => own(BodyGroup::Position, 0..2).collect(),
                    BodyGroup::ForceViscous => own(BodyGroup::Position, 0..6)
                        .chain(own(BodyGroup::Velocity, 0..6))
                        .collect(),
                    BodyGroup::Force => own(BodyGroup::Position, 0..6)
                        .chain(all(BodyGroup::Velocity))
                        .chain(all(BodyGroup::Acceleration))
                        .collect(),
                    _ => Vec::new(),
                }
            }
            _ => Vec::new(),
        };
        deps.sort_by_key(|d| d.value_reference(nb));
        deps.dedup();
        deps
    }

    /// Canonical text of the table (one line per variable: every attribute that reaches the
    /// XML), the input of the content GUID.
    pub fn canonical_text(&self) -> String {
        let mut s = format!("hydrofmu-variable-table v1 n_bodies={}\n", self.n_bodies);
        for v in &self.variables {
            s.push_str(&format!(
                "{}|{}|{}|{}|{}|{}|{}|{}|{:?}|{:?}\n",
                v.value_reference,
                v.name,
                v.scalar_type.xml_name(),
                v.causality.as_str(),
                v.variability.as_str(),
                v.initial.map(|i| i.as_str()).unwrap_or("-"),
                v.start
                    .as_ref()
                    .map(|s| s.to_xml())
                    .unwrap_or_else(|| "-".into()),
                v.unit.unwrap_or("-"),
                v.min,
                v.max,
            ));
        }
        s
    }

    /// Self-consistency checks (used by the tests and by the packager before writing):
    /// unique value references and names, structured names, ids that round-trip through
    /// their value references, global dof convention.
    pub fn check(&self) -> Result<(), String> {
        let mut names = std::collections::HashSet::new();
        for (i, v) in self.variables.iter().enumerate() {
            if i > 0 && self.variables[i - 1].value_reference >= v.value_reference {
                return Err(format!(
                    "value reference {} of {} is not increasing/unique",
                    v.value_reference, v.name
                ));
            }
            if !names.insert(v.name.as_str()) {
                return Err(format!("duplicate name {}", v.name));
            }
            if !is_structured_name(&v.name) {
                return Err(format!("{} is not a structured name", v.name));
            }
            if VarId::from_value_reference(v.value_reference, self.n_bodies) != Some(v.id) {
                return Err(format!(
                    "value reference {} does not decode to {}",
                    v.value_reference, v.name
                ));
            }
            if let VarId::Body { body, dof, .. } = v.id {
                debug_assert!(global_dof(body, dof) < self.n_dof());
            }
        }
        Ok(())
    }
}

/// The errors of [`VariableTable::new`]: no body, more than [`MAX_BODIES`], or a BEM file name
/// that is empty, contains a path separator or a control character.
fn check_model_info(info: &ModelInfo) -> Result<(), String> {
    let nb = info.bodies.len();
    if nb == 0 {
        return Err(format!("BEM file {}: defines no body", info.bem_file));
    }
    if nb > MAX_BODIES {
        return Err(format!(
            "BEM file {}: {nb} bodies; an FMU supports at most {MAX_BODIES}",
            info.bem_file
        ));
    }
    if info.bem_file.is_empty()
        || info.bem_file.contains(['/', '\\'])
        || info.bem_file.chars().any(|c| c.is_control())
    {
        return Err(format!(
            "bem_file {:?} must be a plain file name (no directory, no control characters)",
            info.bem_file
        ));
    }
    Ok(())
}

/// The global parameters ([`Param::ALL`], value references 1..=17; fixed, exact).
fn push_parameters(vars: &mut Vec<Variable>, nb: usize, bem_file: &str) {
    for p in Param::ALL {
        let (min, max) = p.range();
        vars.push(Variable {
            id: VarId::Param(p),
            name: p.name().to_string(),
            value_reference: VarId::Param(p).value_reference(nb),
            scalar_type: p.scalar_type(),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            start: Some(p.default_start(bem_file)),
            unit: p.unit(),
            min,
            max,
            description: p.description().to_string(),
        });
    }
}

/// The 8 × 6 kinematic inputs and force outputs of body `b` (0-based), group by group.
fn push_body_variables(vars: &mut Vec<Variable>, nb: usize, b: usize, body: &BodyInfo) {
    for group in BodyGroup::ALL {
        for (k, what) in POS_DESC.iter().enumerate() {
            let id = VarId::Body {
                body: b,
                group,
                dof: k,
            };
            let bn = format!("body {} ({})", b + 1, body.name);
            let (desc, start) = body_desc_start(group, k, what, &bn, body);
            let unit = Some(group.unit(k));
            if group.is_input() {
                vars.push(Variable {
                    id,
                    name: id.name(),
                    value_reference: id.value_reference(nb),
                    scalar_type: ScalarType::Real,
                    causality: Causality::Input,
                    variability: Variability::Continuous,
                    initial: None,
                    start,
                    unit,
                    min: None,
                    max: None,
                    description: desc,
                });
            } else {
                vars.push(output(id, nb, unit, desc));
            }
        }
    }
}

/// Description and start value of dof `k` (0-based; `what` its name in [`POS_DESC`]) of `group`
/// for the body named `bn` in the descriptions: starts for the inputs (the cg for the position of
/// the reference point, 0 otherwise), none for the outputs.
fn body_desc_start(
    group: BodyGroup,
    k: usize,
    what: &str,
    bn: &str,
    body: &BodyInfo,
) -> (String, Option<Start>) {
    match group {
        BodyGroup::Position => (
            if k < 3 {
                format!("{bn}: {what} of the reference point, world frame (equilibrium = cg)")
            } else {
                format!("{bn}: {what} angle (Cardan XYZ) relative to the equilibrium orientation")
            },
            Some(Start::Real(if k < 3 { body.cg[k] } else { 0.0 })),
        ),
        BodyGroup::Velocity => (
            format!(
                "{bn}: {} velocity, world frame",
                if k < 3 { "linear" } else { "angular" }
            ),
            Some(Start::Real(0.0)),
        ),
        BodyGroup::Acceleration => (
            format!(
                "{bn}: {} acceleration, world frame; used only when added_mass_in_force",
                if k < 3 { "linear" } else { "angular" }
            ),
            Some(Start::Real(0.0)),
        ),
        BodyGroup::Force => (
            format!(
                "{bn}: total hydrodynamic {} about the reference point, excluding \
                 -Ainf*acceleration unless added_mass_in_force",
                force_word(k)
            ),
            None,
        ),
        BodyGroup::ForceHydrostatic => (
            format!(
                "{bn}: hydrostatic {} (buoyancy - K_hs*(q - q0))",
                force_word(k)
            ),
            None,
        ),
        BodyGroup::ForceRadiation => (
            format!(
                "{bn}: radiation memory {} (convolution of K(t) with the velocity history)",
                force_word(k)
            ),
            None,
        ),
        BodyGroup::ForceExcitation => (format!("{bn}: wave excitation {}", force_word(k)), None),
        BodyGroup::ForceViscous => (
            format!(
                "{bn}: viscous {} (quadratic drag and Morison members on the velocity relative \
                 to the water; in force)",
                force_word(k)
            ),
            None,
        ),
    }
}

/// The viscous-extension parameters of body `b` (0-based): the 6 × 6 quadratic drag matrix, the
/// point it is about and the relative-velocity switch.
fn push_drag_parameters(vars: &mut Vec<Variable>, nb: usize, b: usize, body: &BodyInfo) {
    for r in 0..6 {
        for c in 0..6 {
            let desc = format!(
                "body {} ({}): quadratic drag B[{},{}], {} = -sum_c B[r,c]*|V_c|*V_c on the \
                 velocity relative to the water (HydroDyn AddBQuad; HydroFMU extension)",
                b + 1,
                body.name,
                r + 1,
                c + 1,
                force_word(r)
            );
            vars.push(parameter(
                VarId::QuadraticDrag {
                    body: b,
                    row: r,
                    col: c,
                },
                nb,
                Start::Real(0.0),
                Some(quadratic_drag_unit(r, c)),
                desc,
            ));
        }
    }
    for (k, what) in POS_DESC.iter().take(3).enumerate() {
        let desc = format!(
            "body {} ({}): {what} of the point the quadratic drag matrix is about, world frame \
             at equilibrium (default the reference point; HydroFMU extension)",
            b + 1,
            body.name
        );
        vars.push(parameter(
            VarId::QuadraticDragPoint { body: b, dof: k },
            nb,
            Start::Real(body.cg[k]),
            Some("m"),
            desc,
        ));
    }
    let desc = format!(
        "body {} ({}): quadratic drag on the velocity relative to the water (true) or on the \
         body's own velocity (false: HydroDyn AddBQuad, WEC-Sim quadDrag) (HydroFMU extension)",
        b + 1,
        body.name
    );
    vars.push(parameter(
        VarId::QuadraticDragRelative { body: b },
        nb,
        Start::Boolean(true),
        None,
        desc,
    ));
}

/// The (6N)² infinite-frequency added-mass outputs `added_mass[r,c]`, row by row.
fn push_added_mass(vars: &mut Vec<Variable>, nb: usize) {
    let n = DOF_PER_BODY * nb;
    for r in 0..n {
        for c in 0..n {
            let id = VarId::AddedMass { row: r, col: c };
            vars.push(output(
                id,
                nb,
                Some(added_mass_unit(r, c)),
                format!(
                    "infinite-frequency added mass A_inf[{},{}] (global dof 6*(body-1)+dof)",
                    r + 1,
                    c + 1
                ),
            ));
        }
    }
}

fn force_word(k: usize) -> &'static str {
    if k < 3 {
        ["surge force", "sway force", "heave force"][k]
    } else {
        ["roll moment", "pitch moment", "yaw moment"][k - 3]
    }
}

/// A per-body parameter (fixed, exact) of the viscous extension.
fn parameter(
    id: VarId,
    nb: usize,
    start: Start,
    unit: Option<&'static str>,
    description: String,
) -> Variable {
    Variable {
        id,
        name: id.name(),
        value_reference: id.value_reference(nb),
        scalar_type: id.scalar_type(),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(start),
        unit,
        min: None,
        max: None,
        description,
    }
}

fn output(id: VarId, nb: usize, unit: Option<&'static str>, description: String) -> Variable {
    Variable {
        id,
        name: id.name(),
        value_reference: id.value_reference(nb),
        scalar_type: ScalarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        start: None,
        unit,
        min: None,
        max: None,
        description,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn info(n: usize) -> ModelInfo {
        ModelInfo {
            bem_file: "sphere.h5".into(),
            bodies: (0..n)
                .map(|b| BodyInfo {
                    name: format!("b{b}"),
                    cg: [b as f64 * 10.0, 0.0, -2.0],
                })
                .collect(),
        }
    }

    /// Counts for N = 1 and 2: 17 parameters and 36 + 3 + 1 drag entries per body, 1 wave output,
    /// 8·6 per body, (6N)² added mass.
    #[test]
    fn test_table_counts() {
        for n in [1usize, 2] {
            let t = VariableTable::new(&info(n)).unwrap();
            let count = |c: Causality| t.variables.iter().filter(|v| v.causality == c).count();
            assert_eq!(count(Causality::Parameter), 17 + 40 * n);
            assert_eq!(count(Causality::Input), 18 * n);
            assert_eq!(count(Causality::Output), 1 + 30 * n + 36 * n * n);
            assert_eq!(t.variables.len(), 17 + 40 * n + 1 + 48 * n + 36 * n * n);
        }
    }

    /// Unique, increasing value references that decode back to their ids; structured names.
    #[test]
    fn test_table_unique_value_references_and_structured_names() {
        for n in [1usize, 2, 3] {
            let t = VariableTable::new(&info(n)).unwrap();
            t.check().unwrap();
            let mut vrs: Vec<_> = t.variables.iter().map(|v| v.value_reference).collect();
            vrs.dedup();
            assert_eq!(vrs.len(), t.variables.len());
        }
        // unknown references decode to nothing
        for vr in [
            0u32,
            18,
            99,
            101,
            999,
            1080,
            1100,
            1079 + 100,
            100_000_000 + 36,
            200_000_036,
            300_000_003,
            400_000_001,
        ] {
            assert_eq!(VarId::from_value_reference(vr, 1), None, "vr {vr}");
        }
    }

    /// The contract names and start values of docs/contracts.md.
    #[test]
    fn test_table_contract_names_and_starts() {
        let t = VariableTable::new(&info(2)).unwrap();
        let p = t.by_name("body[2].position[1]").unwrap();
        assert_eq!(p.start, Some(Start::Real(10.0)));
        assert_eq!(p.causality, Causality::Input);
        assert_eq!(
            t.by_name("body[1].position[3]").unwrap().start,
            Some(Start::Real(-2.0))
        );
        assert_eq!(t.by_name("body[1].position[5]").unwrap().unit, Some("rad"));
        assert_eq!(t.by_name("body[2].force[4]").unwrap().unit, Some("N.m"));
        assert_eq!(t.by_name("added_mass[12,12]").unwrap().unit, Some("kg.m2"));
        assert_eq!(
            t.by_name("wave.type").unwrap().start,
            Some(Start::Integer(0))
        );
        let rm = t.by_name("radiation.method").unwrap();
        assert_eq!(
            (rm.value_reference, rm.start.clone(), rm.min, rm.max),
            (15, Some(Start::Integer(0)), Some(0.0), Some(1.0))
        );
        assert_eq!(
            t.by_name("bem_file").unwrap().start,
            Some(Start::String("sphere.h5".into()))
        );
        for name in [
            "body[1].velocity[6]",
            "body[1].acceleration[1]",
            "body[2].force_hydrostatic[3]",
            "body[2].force_radiation[3]",
            "body[2].force_excitation[3]",
            "wave.elevation",
            "wave.height",
            "wave.period",
            "wave.Hs",
            "wave.Tp",
            "wave.spectrum",
            "wave.gamma",
            "wave.seed",
            "wave.n_frequencies",
            "wave.direction",
            "wave.ramp",
            "added_mass_in_force",
            "wave.elevation_file",
            "radiation.method",
            "body[2].force_viscous[6]",
            "viscous.members",
            "viscous.stretching",
        ] {
            assert!(t.by_name(name).is_some(), "{name} missing");
        }
        assert!(VariableTable::new(&info(0)).is_err());
        assert!(VariableTable::new(&ModelInfo {
            bem_file: "a/b.h5".into(),
            ..info(1)
        })
        .is_err());
    }

    /// The viscous extension per body: drag matrix, its point and the relative-velocity switch.
    #[test]
    fn test_table_quadratic_drag_names_and_starts() {
        let t = VariableTable::new(&info(2)).unwrap();
        let q = t.by_name("body[2].quadratic_drag[5,1]").unwrap();
        assert_eq!(
            (q.value_reference, q.causality, q.start.clone(), q.unit),
            (
                200_000_000 + 36 + 24,
                Causality::Parameter,
                Some(Start::Real(0.0)),
                Some("N.m.s2/m2")
            )
        );
        assert_eq!(
            t.by_name("body[1].quadratic_drag[4,4]").unwrap().unit,
            Some("N.m.s2/rad2")
        );
        assert_eq!(t.by_name("viscous.stretching").unwrap().max, Some(2.0));
        let p = t.by_name("body[2].quadratic_drag_point[1]").unwrap();
        assert_eq!(
            (p.value_reference, p.start.clone()),
            (300_000_003, Some(Start::Real(10.0)))
        );
        let r = t.by_name("body[2].quadratic_drag_relative").unwrap();
        assert_eq!(
            (r.value_reference, r.scalar_type, r.start.clone()),
            (400_000_001, ScalarType::Boolean, Some(Start::Boolean(true)))
        );
    }

    /// ModelStructure dependencies: forces feed through from inputs, A∞ and η from nothing.
    #[test]
    fn test_table_dependencies() {
        let t = VariableTable::new(&info(2)).unwrap();
        let d = t.dependencies(VarId::Body {
            body: 1,
            group: BodyGroup::Force,
            dof: 2,
        });
        assert_eq!(d.len(), 6 + 12 + 12);
        assert!(d.iter().all(|x| x.causality() == Causality::Input));
        assert_eq!(t.dependencies(VarId::AddedMass { row: 0, col: 0 }), vec![]);
        assert_eq!(t.dependencies(VarId::WaveElevation), vec![]);
        assert_eq!(
            t.dependencies(VarId::Body {
                body: 0,
                group: BodyGroup::ForceExcitation,
                dof: 0
            })
            .len(),
            2
        );
        assert_eq!(
            t.dependencies(VarId::Body {
                body: 0,
                group: BodyGroup::ForceRadiation,
                dof: 0
            })
            .len(),
            12
        );
        // the drag of body 1: its own position (water kinematics at its points) and velocity
        let d = t.dependencies(VarId::Body {
            body: 1,
            group: BodyGroup::ForceViscous,
            dof: 0,
        });
        assert_eq!(d.len(), 12);
        assert!(d.iter().all(|x| matches!(x, VarId::Body { body: 1, .. })));
    }
}
