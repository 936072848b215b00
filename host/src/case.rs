//! Case files (TOML): the schema, its defaults, and validation with errors that name the key and
//! the file. Minimum keys are fixed by ARCHITECTURE.md ("Host contract"); everything else is an
//! extension documented here. Unknown keys are an error.
//!
//! [`load`] reads a file, [`parse`] parses text; both validate ([`LoadedCase::validate`]). Every
//! error is a [`CaseError`] whose text starts with the file and names the key or the value, e.g.
//! `cases/x.toml: unknown key `masss` in [[bodies]] #1 (expected one of name, ...) (line 7,
//! column 1)` or `cases/x.toml: [simulation] dt = 0: must be a finite number > 0`.
//!
//! Validation rules (beyond the types):
//! - `[simulation]`: duration, dt finite > 0, dt ≤ duration; 0 ≤ rho_inf ≤ 1; tolerance > 0;
//!   max_iterations ≥ 1; gravity finite ≥ 0.
//! - `[hydro]`: required when a body has `bem_body`; `bem` (and `fmu`) must exist; irf_duration,
//!   irf_dt > 0 with irf_dt ≤ irf_duration. File keys may use `${NAME}` environment references
//!   ([`expand_env`]) and are relative to the case file.
//! - `[waves]`: regular needs height, period > 0; irregular needs Hs, Tp > 0; elevation needs an
//!   existing `file`; gamma > 0; ramp ≥ 0; n_frequencies ≥ 1; 0 < omega_min < omega_max.
//! - `[[bodies]]`: at least one; names non-empty, unique (also among joint and PTO names), not
//!   "ground", without commas/quotes/line breaks; a free body needs mass > 0 and an inertia
//!   (positive diagonal, or a symmetric positive-definite 3×3); bem_body ≥ 1 and unique; `cg`
//!   required without bem_body; a fixed body has zero initial_velocity; linear_damping /
//!   linear_stiffness finite (a diagonal ≥ 0).
//! - `[[joints]]`: body1/body2 are body names or "ground", not both ground, not the same body;
//!   revolute, prismatic and planar need a non-zero `axis`.
//! - `[[ptos]]`: body references as for joints; linear and table need point1 + point2 (distinct)
//!   or point + axis (not both forms); rotational needs `axis`; stiffness, damping finite ≥ 0;
//!   table needs force_table and/or velocity_table with a strictly increasing first column (and
//!   only table PTOs may have tables).
//! - `[output]`: every ≥ 1.

use serde::Deserialize;
use std::path::{Path, PathBuf};

pub mod beams;
pub mod members;
pub mod mooring;
pub mod turbine;
pub use members::MemberSpec;
pub use mooring::{Depth, Environment, LineEnd, LineSpec, LineTypeSpec, SeabedSpec, StaticsSpec};

/// A whole case file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub simulation: Simulation,
    pub hydro: Option<Hydro>,
    #[serde(default)]
    pub waves: Waves,
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    #[serde(default)]
    pub ptos: Vec<PtoSpec>,
    /// `[environment]`: water depth, density, gravity ([`mooring`]).
    pub environment: Option<Environment>,
    /// `[seabed]` ([`mooring`]).
    pub seabed: Option<SeabedSpec>,
    /// `[[line_types]]` ([`mooring`]).
    #[serde(default)]
    pub line_types: Vec<LineTypeSpec>,
    /// `[[lines]]`: mooring lines as ANCF cables ([`mooring`]).
    #[serde(default)]
    pub lines: Vec<LineSpec>,
    /// `[statics]` ([`mooring`]).
    pub statics: Option<StaticsSpec>,
    /// `[[members]]`: Morison drag members on BEM bodies ([`members`]).
    #[serde(default)]
    pub members: Vec<MemberSpec>,
    /// `[[beams]]`: flexible beams, towers and blades ([`beams`]).
    #[serde(default)]
    pub beams: Vec<beams::BeamSpec>,
    /// `[wind]`: the free wind of a turbine's rotor ([`turbine`]).
    pub wind: Option<turbine::WindSpec>,
    /// `[rotor]`: a rotor on a rigid body, with its aerodynamics and generator ([`turbine`]).
    pub rotor: Option<turbine::RotorSpec>,
    /// `[controller]`: a DISCON library driving the rotor's pitch and torque ([`turbine`]).
    pub controller: Option<turbine::ControllerSpec>,
    #[serde(default)]
    pub output: OutputSpec,
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time (s), required.
    pub duration: f64,
    /// Time step (s), required.
    pub dt: f64,
    /// Spectral radius at infinite frequency of the generalized-α integrator, 0 ≤ ρ∞ ≤ 1
    /// (1 = no numerical dissipation). Default 0.9.
    #[serde(default = "default_rho_inf")]
    pub rho_inf: f64,
    /// Newton tolerance on the scaled residual. Default 1e-10.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Newton iteration limit per step. Default 20.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Gravitational acceleration (m/s²). Default: the BEM file's g, else 9.81.
    pub gravity: Option<f64>,
}

pub fn default_rho_inf() -> f64 {
    0.9
}
pub fn default_tolerance() -> f64 {
    1e-10
}
pub fn default_max_iterations() -> usize {
    20
}

/// `[hydro]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Hydro {
    /// BEM coefficient file, relative to the case file.
    pub bem: PathBuf,
    /// "direct" (in-process library, default) or "fmu" (import a packaged .fmu).
    #[serde(default)]
    pub coupling: Coupling,
    /// For `coupling = "fmu"`: the .fmu to import, relative to the case file. Default: one is
    /// packaged from `bem` into the output folder.
    pub fmu: Option<PathBuf>,
    /// Radiation IRF duration (s) to recompute K(t) from B(ω). Default: the file's IRF.
    pub irf_duration: Option<f64>,
    /// Radiation IRF step (s) to recompute K(t) from B(ω). Default: the file's IRF; when the file
    /// has none, K(t) is computed at the simulation step `dt`. When K(t) is recomputed, its
    /// length is `irf_duration`, else the file's IRF length, else 20 s.
    pub irf_dt: Option<f64>,
    /// Radiation force: "convolution" (eq. 10, default) or "state_space" (fitted modal
    /// realization, R² ≥ 0.995 per kernel; `coupling = "direct"` only).
    #[serde(default)]
    pub radiation: RadiationChoice,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum RadiationChoice {
    #[default]
    Convolution,
    StateSpace,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    #[default]
    Direct,
    Fmu,
}

/// `[waves]`. Defaults: still water.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Waves {
    #[serde(rename = "type", default)]
    pub kind: WaveKind,
    /// Regular: wave height H (m).
    pub height: Option<f64>,
    /// Regular: period (s).
    pub period: Option<f64>,
    /// Irregular: significant wave height (m).
    #[serde(rename = "Hs")]
    pub hs: Option<f64>,
    /// Irregular: peak period (s).
    #[serde(rename = "Tp")]
    pub tp: Option<f64>,
    /// Irregular: "PM" (default) or "JONSWAP".
    pub spectrum: Option<SpectrumName>,
    /// JONSWAP γ. Default 3.3.
    pub gamma: Option<f64>,
    /// Irregular: phase seed. Default 1.
    pub seed: Option<u64>,
    /// Wave direction (deg, toward +x at 0). Default 0.
    pub direction: Option<f64>,
    /// Ramp duration (s). Default 0 (none).
    pub ramp: Option<f64>,
    /// Elevation: the file with `t eta` (or `t : eta`) lines, relative to the case file.
    pub file: Option<PathBuf>,
    /// Irregular: number of components. Default 1000.
    pub n_frequencies: Option<usize>,
    /// Irregular: lowest component frequency (rad/s). Default 2π·0.001.
    pub omega_min: Option<f64>,
    /// Irregular: highest component frequency (rad/s). Default 2π·1.
    pub omega_max: Option<f64>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WaveKind {
    #[default]
    Still,
    Regular,
    Irregular,
    Elevation,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum SpectrumName {
    #[serde(alias = "pm", alias = "PiersonMoskowitz")]
    PM,
    #[serde(alias = "jonswap", alias = "Jonswap")]
    JONSWAP,
}

/// A 3×3 inertia given as its diagonal [Ixx, Iyy, Izz] or as a full matrix (kg·m², about the CG,
/// world axes at the initial orientation).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Inertia {
    Diagonal([f64; 3]),
    Full([[f64; 3]; 3]),
}

/// A body mass: a number (kg) or "equilibrium" (WEC-Sim's `mass = 'equilibrium'`): ρV of the BEM
/// file's displaced volume, so the body floats at its reference point whatever the mesh's volume
/// error (only for a body with `bem_body`).
#[derive(Clone, Debug, PartialEq)]
pub enum Mass {
    Value(f64),
    Equilibrium,
}

impl<'de> Deserialize<'de> for Mass {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        number_or_word(
            d,
            "a number (kg) or \"equilibrium\"",
            "equilibrium",
            Mass::Value,
            Mass::Equilibrium,
        )
    }
}

/// A TOML value that is a number (→ `number(v)`) or the one string `word` (→ `named`), with
/// `expecting` the message for anything else.
pub(crate) fn number_or_word<'de, D: serde::Deserializer<'de>, T>(
    d: D,
    expecting: &'static str,
    word: &'static str,
    number: fn(f64) -> T,
    named: T,
) -> Result<T, D::Error> {
    struct V<T> {
        expecting: &'static str,
        word: &'static str,
        number: fn(f64) -> T,
        named: T,
    }
    impl<T> serde::de::Visitor<'_> for V<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str(self.expecting)
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<T, E> {
            Ok((self.number)(v))
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<T, E> {
            Ok((self.number)(v as f64))
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
            if v == self.word {
                Ok(self.named)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
            }
        }
    }
    d.deserialize_any(V {
        expecting,
        word,
        number,
        named,
    })
}

/// A 6×6 matrix given as its diagonal (6 values) or in full (6 rows of 6).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Matrix6 {
    Diagonal([f64; 6]),
    Full([[f64; 6]; 6]),
}

/// `[[bodies]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Body name (CSV column prefix; joints and PTOs refer to it). Required, unique, not "ground".
    pub name: String,
    /// 1-based body index in the BEM file. Default: no hydrodynamics on this body.
    pub bem_body: Option<usize>,
    /// Mass (kg) or "equilibrium" (ρV of the BEM file, a body with `bem_body` only); required
    /// for a free body.
    pub mass: Option<Mass>,
    /// Inertia about the CG (kg·m²).
    pub inertia: Option<Inertia>,
    /// Centre of gravity = body reference point at equilibrium (m). Default: the BEM file's `cg`
    /// for a hydro body; required otherwise. For a hydro body it must equal the file's `cg`.
    pub cg: Option<[f64; 3]>,
    /// Initial displacement from equilibrium [dx, dy, dz, rx, ry, rz] (m, rad). Default 0. The
    /// rotation (Cardan XYZ angles) turns the body about `initial_rotation_point`, then the
    /// translation is added.
    pub initial_offset: Option<[f64; 6]>,
    /// Point (world, m, in the equilibrium configuration) the initial rotation turns the body about,
    /// e.g. a hinge: r0 = p + R (cg − p) + [dx, dy, dz]. Default: the CG (the rotation leaves the
    /// CG in place).
    pub initial_rotation_point: Option<[f64; 3]>,
    /// Initial velocity [vx, vy, vz, wx, wy, wz] (m/s, rad/s, world). Default 0.
    pub initial_velocity: Option<[f64; 6]>,
    /// Welded to the ground (no dof). Default false.
    #[serde(default)]
    pub fixed: bool,
    /// Extra linear damping matrix (6×6 or its diagonal), F = −C q̇ (viscous, mooring). Default 0.
    pub linear_damping: Option<Matrix6>,
    /// Extra linear stiffness matrix (6×6 or its diagonal), F = −K (q − q_eq) (mooring). Default 0.
    pub linear_stiffness: Option<Matrix6>,
    /// Quadratic drag matrix (6×6 or its diagonal), F_i = −Σ_j B_ij |V_j| V_j on the velocity
    /// relative to the water (HydroDyn's `AddBQuad`; a body with `bem_body` only), about the
    /// coefficient file's reference point of the body (as HydroDyn's, about the WAMIT reference
    /// point: it stays there when `cg` moves the coefficients). Default none.
    pub quadratic_drag: Option<Matrix6>,
    /// Whether `quadratic_drag` acts on the velocity relative to the water (true) or on the
    /// body's own velocity (false: what HydroDyn's `AddBQuad` and WEC-Sim's `quadDrag` do).
    /// Default true.
    pub quadratic_drag_relative: Option<bool>,
    /// Displaced volume at equilibrium (m³) for the buoyancy ρgV, instead of the BEM file's
    /// (HydroDyn's `PtfmVol0`, when the file's mesh volume is off). Default: the file's.
    pub displaced_volume: Option<f64>,
    /// An imposed motion: the body owns no dof and moves as q(t) = offset + amplitude ·
    /// sin(2π t/period + phase) from its equilibrium (a platform driving its fairleads, a forced
    /// oscillation). Default none.
    pub prescribed_motion: Option<PrescribedMotion>,
}

/// `[[bodies]] prescribed_motion`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PrescribedMotion {
    /// Mean displacement [dx, dy, dz, rx, ry, rz] (m, rad). Default 0.
    #[serde(default)]
    pub offset: [f64; 6],
    /// Amplitude per dof (m, rad). Default 0.
    #[serde(default)]
    pub amplitude: [f64; 6],
    /// Period (s), required.
    pub period: f64,
    /// Phase (rad). Default 0.
    #[serde(default)]
    pub phase: f64,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    Fixed,
    Revolute,
    Prismatic,
    Spherical,
    Planar,
}

/// `[[joints]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name for the reaction-force columns. Default `joint<k>` (1-based).
    pub name: Option<String>,
    #[serde(rename = "type")]
    pub kind: JointKind,
    /// Body name or "ground".
    pub body1: String,
    /// Body name or "ground".
    pub body2: String,
    /// Joint point (world, m, at equilibrium). Default: body2's reference point.
    pub point: Option<[f64; 3]>,
    /// Joint axis (world, at equilibrium; normalized). Required for revolute, prismatic, planar.
    pub axis: Option<[f64; 3]>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum PtoKind {
    /// Translational spring-damper.
    Linear,
    /// Rotational spring-damper about `axis`.
    Rotational,
    /// Nonlinear force tables F(x) and/or F(ẋ) along `axis` (translational).
    Table,
}

/// `[[ptos]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PtoSpec {
    /// Name for the power/force columns. Default `pto<k>` (1-based).
    pub name: Option<String>,
    #[serde(rename = "type")]
    pub kind: PtoKind,
    /// Body name or "ground".
    pub body1: String,
    /// Body name or "ground".
    pub body2: String,
    /// Attachment on body1 (world, at equilibrium). Use with `point2`, or use `point` + `axis`.
    pub point1: Option<[f64; 3]>,
    /// Attachment on body2 (world, at equilibrium).
    pub point2: Option<[f64; 3]>,
    /// Attachment on both bodies (world, at equilibrium) for `point` + `axis` PTOs.
    pub point: Option<[f64; 3]>,
    /// Line of action (translational) or rotation axis (rotational), world, at equilibrium.
    pub axis: Option<[f64; 3]>,
    /// Stiffness (N/m or N·m/rad). Default 0.
    #[serde(default)]
    pub stiffness: f64,
    /// Damping (N·s/m or N·m·s/rad). Default 0.
    #[serde(default)]
    pub damping: f64,
    /// Table PTO: rows [x, F] (m, N), linear interpolation, held at the ends. Force on body2.
    pub force_table: Option<Vec<[f64; 2]>>,
    /// Table PTO: rows [ẋ, F] (m/s, N), linear interpolation, held at the ends. Force on body2.
    pub velocity_table: Option<Vec<[f64; 2]>>,
}

/// `[output]` (extension).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Write every n-th step. Default 1.
    #[serde(default = "default_every")]
    pub every: usize,
    /// Write the PNG plot. Default true.
    #[serde(default = "default_true")]
    pub plot: bool,
    /// Lines: write the node positions and element tensions to the HDF5 file every n-th
    /// output row. Default 10.
    #[serde(default = "default_fields_every")]
    pub fields_every: usize,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            every: 1,
            plot: true,
            fields_every: default_fields_every(),
        }
    }
}

fn default_every() -> usize {
    1
}
fn default_true() -> bool {
    true
}
/// `true`, for serde defaults of other modules.
pub fn default_true_pub() -> bool {
    true
}
fn default_fields_every() -> usize {
    10
}

/// A case-file error: names the file and the key (or the value) at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseError {
    pub file: PathBuf,
    pub message: String,
}

impl std::fmt::Display for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.file.display(), self.message)
    }
}

impl std::error::Error for CaseError {}

/// A parsed case with the file it came from (paths inside are relative to its folder).
#[derive(Clone, Debug)]
pub struct LoadedCase {
    pub case: Case,
    pub path: PathBuf,
    pub text: String,
    /// Case name = the file stem (output file names).
    pub name: String,
}

impl LoadedCase {
    /// A path from the case file, resolved against the case file's folder.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(p)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers on the schema types.
// ---------------------------------------------------------------------------------------------

impl Inertia {
    /// The full 3×3 matrix (a diagonal input gives diag(Ixx, Iyy, Izz)).
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        match self {
            Inertia::Diagonal(d) => [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
            Inertia::Full(m) => *m,
        }
    }
}

impl Matrix6 {
    /// The full 6×6 matrix (a diagonal input gives a diagonal matrix).
    pub fn matrix(&self) -> [[f64; 6]; 6] {
        match self {
            Matrix6::Diagonal(d) => {
                let mut m = [[0.0; 6]; 6];
                for i in 0..6 {
                    m[i][i] = d[i];
                }
                m
            }
            Matrix6::Full(m) => *m,
        }
    }
}

/// The reserved body name for the fixed world frame in joints and PTOs.
pub const GROUND: &str = "ground";

impl Case {
    /// 0-based index of the body called `name`; `None` for "ground" or an unknown name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        if name == GROUND {
            return None;
        }
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Joint names in file order: `name`, default `joint<k>` (k 1-based).
    pub fn joint_names(&self) -> Vec<String> {
        self.joints
            .iter()
            .enumerate()
            .map(|(k, j)| j.name.clone().unwrap_or_else(|| format!("joint{}", k + 1)))
            .collect()
    }

    /// PTO names in file order: `name`, default `pto<k>` (k 1-based).
    pub fn pto_names(&self) -> Vec<String> {
        self.ptos
            .iter()
            .enumerate()
            .map(|(k, p)| p.name.clone().unwrap_or_else(|| format!("pto{}", k + 1)))
            .collect()
    }
}

/// Expands `${NAME}` environment references in a case-file path (e.g.
/// `${HYDRO_REFERENCE_DIR}/timeseries/...`); an unset variable or an unclosed `${` is an error
/// naming it.
pub fn expand_env(p: &Path) -> Result<PathBuf, String> {
    let s = p.to_string_lossy();
    let mut out = String::new();
    let mut rest: &str = &s;
    while let Some(i) = rest.find("${") {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 2..];
        let j = tail
            .find('}')
            .ok_or_else(|| "unclosed `${` in the path".to_string())?;
        let name = &tail[..j];
        let val = std::env::var(name)
            .map_err(|_| format!("uses the environment variable {name}, which is not set"))?;
        out.push_str(&val);
        rest = &tail[j + 1..];
    }
    out.push_str(rest);
    Ok(PathBuf::from(out))
}

impl LoadedCase {
    /// A file named in the case: `${NAME}` references expanded ([`expand_env`]), then resolved
    /// against the case file's folder ([`LoadedCase::resolve`]). Validation checks every file key
    /// this way (`[hydro] bem`, `[hydro] fmu`, `[waves] file`).
    pub fn resolve_file(&self, p: &Path) -> Result<PathBuf, String> {
        Ok(self.resolve(&expand_env(p)?))
    }
}

impl CaseError {
    /// An error about `file` with `message` (which names the key or the value).
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        CaseError {
            file: file.into(),
            message: message.into(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Loading.
// ---------------------------------------------------------------------------------------------

/// Reads, parses and validates a case file. Every error names the file and the key or value at
/// fault (TOML syntax errors and unknown keys also give line and column).
pub fn load(path: &Path) -> Result<LoadedCase, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new(path, format!("cannot read the case file: {e}")))?;
    parse(&text, path)
}

/// Parses and validates case `text` as if read from `path` (the case name is its file stem and
/// relative paths inside resolve against its folder; files it names must exist).
pub fn parse(text: &str, path: &Path) -> Result<LoadedCase, CaseError> {
    let de = toml::Deserializer::parse(text)
        .map_err(|e| CaseError::new(path, syntax_message(text, &e)))?;
    let case: Case = serde_path_to_error::deserialize(de)
        .map_err(|e| CaseError::new(path, schema_message(text, &e)))?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "case".into());
    let loaded = LoadedCase {
        case,
        path: path.to_path_buf(),
        text: text.to_string(),
        name,
    };
    loaded.validate()?;
    Ok(loaded)
}

/// "line L, column C" (1-based) of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

fn at(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    match span {
        Some(s) => {
            let (l, c) = line_col(text, s.start);
            format!(" (line {l}, column {c})")
        }
        None => String::new(),
    }
}

fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    format!("invalid TOML: {}{}", e.message().trim(), at(text, e.span()))
}

/// Where an error happened, from the serde path: the section (`[simulation]`, `[[bodies]] #2`,
/// `the top level`) and the key inside it (`mass`, `inertia[1]`), if any.
fn split_path(segs: &[&serde_path_to_error::Segment]) -> (String, Option<String>) {
    use serde_path_to_error::Segment;
    let mut i = 0;
    let section = match (segs.first(), segs.get(1)) {
        (Some(Segment::Map { key }), Some(Segment::Seq { index })) => {
            i = 2;
            format!("[[{key}]] #{}", index + 1)
        }
        (Some(Segment::Map { key }), _) if segs.len() > 1 || !is_top_level_key(key) => {
            i = 1;
            format!("[{key}]")
        }
        _ => "at the top level".to_string(),
    };
    let mut key = String::new();
    for s in &segs[i..] {
        match s {
            Segment::Map { key: k } => {
                if !key.is_empty() {
                    key.push('.');
                }
                key.push_str(k);
            }
            Segment::Seq { index } => key.push_str(&format!("[{index}]")),
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    (section, if key.is_empty() { None } else { Some(key) })
}

/// Top-level keys that are plain values rather than tables (none today: every top-level key of
/// a case is a table or an array of tables).
fn is_top_level_key(_key: &str) -> bool {
    false
}

/// serde's ", expected one of `a`, `b`" / ", expected `a` or `b`" / ", there are no fields" →
/// " (expected one of a, b)" / " (expected a or b)" / "".
fn expected_clause(tail: &str) -> String {
    let t = tail.trim_start_matches(',').trim();
    match t.strip_prefix("expected ") {
        Some(x) => format!(" (expected {})", strip_ticks(x)),
        None => String::new(),
    }
}

/// "`a`, `b`, `c`" → "a, b, c".
fn strip_ticks(s: &str) -> String {
    s.replace('`', "")
}

/// Turns a serde/toml schema error into "unknown key `masss` in [[bodies]] #1 (expected one of
/// name, bem_body, ...) (line 7, column 1)" and the like.
fn schema_message(text: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> String {
    let inner = e.inner();
    let msg = inner.message().trim();
    let segs: Vec<&serde_path_to_error::Segment> = e.path().iter().collect();
    let (section, key) = split_path(&segs);
    let loc = at(text, inner.span());
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        // "unknown field `x`, expected one of `a`, `b`" | "..., expected `a`" | "..., there are no fields"
        let (name, tail) = rest.split_once('`').unwrap_or((rest, ""));
        // The unknown key itself is the last path segment; the section is what holds it.
        let ends_with_name =
            matches!(segs.last(), Some(serde_path_to_error::Segment::Map { key }) if key == name);
        let n = if ends_with_name {
            segs.len() - 1
        } else {
            segs.len()
        };
        let (section, _) = split_path(&segs[..n]);
        let expected = expected_clause(tail);
        if section == "at the top level" {
            return format!("unknown key `{name}` at the top level{expected}{loc}");
        }
        return format!("unknown key `{name}` in {section}{expected}{loc}");
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        let full = match &key {
            Some(k) => format!("{k}.{name}"),
            None => name.to_string(),
        };
        if section == "at the top level" {
            return match name {
                "bodies" => format!("missing [[bodies]]: a case needs at least one body{loc}"),
                _ => format!("missing table [{name}]{loc}"),
            };
        }
        return format!("missing key `{full}` in {section}{loc}");
    }
    let key_text = match &key {
        Some(k) => format!("key `{k}` in {section}"),
        None => section.clone(),
    };
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let (value, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let expected = expected_clause(tail);
        return format!("unknown value \"{value}\" for {key_text}{expected}{loc}");
    }
    if msg.contains("untagged enum Inertia") {
        return format!("{key_text}: expected [Ixx, Iyy, Izz] or a 3×3 matrix [[..], [..], [..]] of numbers{loc}");
    }
    if msg.contains("untagged enum Matrix6") {
        return format!("{key_text}: expected 6 numbers (the diagonal) or a 6×6 matrix (6 rows of 6 numbers){loc}");
    }
    format!("{key_text}: {msg}{loc}")
}

// ---------------------------------------------------------------------------------------------
// Semantic validation.
// ---------------------------------------------------------------------------------------------

fn fmt3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Checks one value; `what` is the section + key ("[simulation] dt").
pub(crate) fn positive(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {v}: must be a finite number > 0"))
    }
}

pub(crate) fn non_negative(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{what} = {v}: must be a finite number ≥ 0"))
    }
}

fn finite3(what: &str, v: &[f64; 3]) -> Result<(), String> {
    if all_finite(v) {
        Ok(())
    } else {
        Err(format!(
            "{what} = {}: every component must be finite",
            fmt3(v)
        ))
    }
}

/// A direction: finite and non-zero.
fn axis3(what: &str, v: &[f64; 3]) -> Result<(), String> {
    finite3(what, v)?;
    if v.iter().map(|x| x * x).sum::<f64>().sqrt() == 0.0 {
        return Err(format!("{what} = {}: must be a non-zero vector", fmt3(v)));
    }
    Ok(())
}

fn increasing_table(what: &str, rows: &[[f64; 2]]) -> Result<(), String> {
    if rows.is_empty() {
        return Err(format!("{what} is empty: give at least one [x, F] row"));
    }
    for (i, r) in rows.iter().enumerate() {
        if !all_finite(r) {
            return Err(format!(
                "{what} row {} = [{}, {}]: values must be finite",
                i + 1,
                r[0],
                r[1]
            ));
        }
        if i > 0 && r[0] <= rows[i - 1][0] {
            return Err(format!(
                "{what} row {} has x = {} after x = {}: the first column must be strictly increasing",
                i + 1,
                r[0],
                rows[i - 1][0]
            ));
        }
    }
    Ok(())
}

impl LoadedCase {
    /// Semantic checks beyond the schema (see the module doc and each key's doc); the message
    /// names the key and the value at fault, and the error names the file.
    pub fn validate(&self) -> Result<(), CaseError> {
        self.check().map_err(|m| CaseError::new(&self.path, m))
    }

    fn check_file(&self, what: &str, p: &Path) -> Result<(), String> {
        let full = self
            .resolve_file(p)
            .map_err(|e| format!("{what} = \"{}\": {e}", p.display()))?;
        if full.is_file() {
            Ok(())
        } else {
            Err(format!(
                "{what} = \"{}\": file not found (looked for {}, relative to the case file)",
                p.display(),
                full.display()
            ))
        }
    }

    fn check(&self) -> Result<(), String> {
        let c = &self.case;

        // [simulation]
        let s = &c.simulation;
        positive("[simulation] duration", s.duration)?;
        positive("[simulation] dt", s.dt)?;
        if s.dt > s.duration {
            return Err(format!(
                "[simulation] dt = {} is larger than duration = {}",
                s.dt, s.duration
            ));
        }
        if !(s.rho_inf >= 0.0 && s.rho_inf <= 1.0) {
            return Err(format!(
                "[simulation] rho_inf = {}: must be in [0, 1]",
                s.rho_inf
            ));
        }
        positive("[simulation] tolerance", s.tolerance)?;
        if s.max_iterations == 0 {
            return Err("[simulation] max_iterations = 0: must be ≥ 1".into());
        }
        if let Some(g) = s.gravity {
            non_negative("[simulation] gravity", g)?;
        }

        // [hydro]
        let hydro_bodies: Vec<&BodySpec> =
            c.bodies.iter().filter(|b| b.bem_body.is_some()).collect();
        match &c.hydro {
            None => {
                if let Some(b) = hydro_bodies.first() {
                    return Err(format!(
                        "[[bodies]] \"{}\" has bem_body = {} but the case has no [hydro] table (add [hydro] bem = \"file.h5\")",
                        b.name,
                        b.bem_body.unwrap()
                    ));
                }
            }
            Some(h) => {
                self.check_file("[hydro] bem", &h.bem)?;
                if let Some(f) = &h.fmu {
                    self.check_file("[hydro] fmu", f)?;
                }
                if let Some(d) = h.irf_duration {
                    positive("[hydro] irf_duration", d)?;
                }
                if let Some(d) = h.irf_dt {
                    positive("[hydro] irf_dt", d)?;
                }
                if let (Some(d), Some(dt)) = (h.irf_duration, h.irf_dt) {
                    if dt > d {
                        return Err(format!(
                            "[hydro] irf_dt = {dt} is larger than irf_duration = {d}"
                        ));
                    }
                }
            }
        }

        // [waves]
        let w = &c.waves;
        let need = |key: &str, v: Option<f64>| -> Result<(), String> {
            let kind = format!("{:?}", w.kind).to_lowercase();
            match v {
                None => Err(format!("[waves] type = \"{kind}\" needs `{key}`")),
                Some(v) => positive(&format!("[waves] {key}"), v),
            }
        };
        match w.kind {
            WaveKind::Still => {}
            WaveKind::Regular => {
                need("height", w.height)?;
                need("period", w.period)?;
            }
            WaveKind::Irregular => {
                need("Hs", w.hs)?;
                need("Tp", w.tp)?;
            }
            WaveKind::Elevation => match &w.file {
                None => {
                    return Err(
                        "[waves] type = \"elevation\" needs `file` (the elevation time series)"
                            .into(),
                    )
                }
                Some(f) => self.check_file("[waves] file", f)?,
            },
        }
        if let Some(g) = w.gamma {
            positive("[waves] gamma", g)?;
        }
        if let Some(d) = w.direction {
            if !d.is_finite() {
                return Err(format!("[waves] direction = {d}: must be finite"));
            }
        }
        if let Some(r) = w.ramp {
            non_negative("[waves] ramp", r)?;
        }
        if w.n_frequencies == Some(0) {
            return Err("[waves] n_frequencies = 0: must be ≥ 1".into());
        }
        if let Some(v) = w.omega_min {
            positive("[waves] omega_min", v)?;
        }
        if let Some(v) = w.omega_max {
            positive("[waves] omega_max", v)?;
        }
        let (lo, hi) = (
            w.omega_min.unwrap_or(2.0 * std::f64::consts::PI * 0.001),
            w.omega_max.unwrap_or(2.0 * std::f64::consts::PI),
        );
        if lo >= hi {
            return Err(format!(
                "[waves] omega_min = {lo} must be smaller than omega_max = {hi}"
            ));
        }

        // [[bodies]]
        if c.bodies.is_empty() {
            return Err("no [[bodies]]: a case needs at least one body".into());
        }
        // Names shared by bodies, joints and PTOs (they prefix output columns).
        let mut names: Vec<(String, String)> = Vec::new();
        let mut claim = |name: &str, owner: String| -> Result<(), String> {
            if let Some((_, first)) = names.iter().find(|(n, _)| n == name) {
                return Err(format!(
                    "{owner}: name = \"{name}\" is already used by {first} (names must be unique)"
                ));
            }
            names.push((name.to_string(), owner));
            Ok(())
        };
        let mut bem_used: Vec<(usize, String)> = Vec::new();
        for (i, b) in c.bodies.iter().enumerate() {
            let sec = format!("[[bodies]] #{}", i + 1);
            if b.name.trim().is_empty() {
                return Err(format!("{sec}: name = \"{}\" must not be empty", b.name));
            }
            if b.name.eq_ignore_ascii_case(GROUND) {
                return Err(format!(
                    "{sec}: name = \"{}\" is reserved for the fixed world frame",
                    b.name
                ));
            }
            if b.name.contains([',', '"', '\n', '\r']) {
                return Err(format!("{sec}: name = {:?} must not contain commas, quotes or line breaks (it names CSV columns)", b.name));
            }
            let sec = format!("{sec} \"{}\"", b.name);
            claim(&b.name, sec.clone())?;
            if let Some(k) = b.bem_body {
                if k == 0 {
                    return Err(format!(
                        "{sec}: bem_body = 0: body indices in the BEM file are 1-based (≥ 1)"
                    ));
                }
                if let Some((_, other)) = bem_used.iter().find(|(j, _)| *j == k) {
                    return Err(format!("{sec}: bem_body = {k} is already used by {other}"));
                }
                bem_used.push((k, sec.clone()));
            }
            match &b.mass {
                Some(Mass::Value(m)) => positive(&format!("{sec} mass"), *m)?,
                Some(Mass::Equilibrium) => {
                    if b.bem_body.is_none() {
                        return Err(format!("{sec} mass = \"equilibrium\" needs `bem_body` (the mass is ρV of the BEM file's body)"));
                    }
                }
                None if !b.fixed && b.prescribed_motion.is_none() => {
                    return Err(format!(
                        "{sec}: a free body (fixed = false) needs `mass` (kg)"
                    ))
                }
                None => {}
            }
            match &b.inertia {
                None if !b.fixed && b.prescribed_motion.is_none() => return Err(format!("{sec}: a free body (fixed = false) needs `inertia` ([Ixx, Iyy, Izz] or 3×3, kg·m²)")),
                None => {}
                Some(Inertia::Diagonal(d)) => {
                    if !d.iter().all(|x| x.is_finite() && *x > 0.0) {
                        return Err(format!("{sec} inertia = {}: the moments must be finite and > 0", fmt3(d)));
                    }
                }
                Some(Inertia::Full(m)) => {
                    let what = format!("{sec} inertia = [{}, {}, {}]", fmt3(&m[0]), fmt3(&m[1]), fmt3(&m[2]));
                    if !m.iter().all(|r| all_finite(r)) {
                        return Err(format!("{what}: entries must be finite"));
                    }
                    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
                    for r in 0..3 {
                        for q in 0..r {
                            if (m[r][q] - m[q][r]).abs() > 1e-12 * scale {
                                return Err(format!("{what}: not symmetric (row {}, column {} differs from row {}, column {})", r + 1, q + 1, q + 1, r + 1));
                            }
                        }
                    }
                    // Sylvester's criterion: the leading principal minors are positive.
                    let d1 = m[0][0];
                    let d2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
                    let d3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
                    if !(d1 > 0.0 && d2 > 0.0 && d3 > 0.0) {
                        return Err(format!("{what}: not positive definite"));
                    }
                }
            }
            match &b.cg {
                Some(cg) => finite3(&format!("{sec} cg"), cg)?,
                None if b.bem_body.is_none() => {
                    return Err(format!(
                    "{sec}: a body without bem_body needs `cg` ([x, y, z], m; the reference point)"
                ))
                }
                None => {}
            }
            if let Some(v) = &b.initial_offset {
                if !all_finite(v) {
                    return Err(format!(
                        "{sec} initial_offset = {v:?}: every component must be finite"
                    ));
                }
            }
            if let Some(v) = &b.initial_rotation_point {
                finite3(&format!("{sec} initial_rotation_point"), v)?;
            }
            if let Some(v) = &b.initial_velocity {
                if !all_finite(v) {
                    return Err(format!(
                        "{sec} initial_velocity = {v:?}: every component must be finite"
                    ));
                }
                if b.fixed && v.iter().any(|x| *x != 0.0) {
                    return Err(format!(
                        "{sec} initial_velocity = {v:?}: a fixed body cannot move"
                    ));
                }
            }
            for (key, m) in [
                ("linear_damping", &b.linear_damping),
                ("linear_stiffness", &b.linear_stiffness),
            ] {
                match m {
                    None => {}
                    Some(Matrix6::Diagonal(d)) => {
                        if !d.iter().all(|x| x.is_finite() && *x >= 0.0) {
                            return Err(format!(
                                "{sec} {key} = {d:?}: the diagonal must be finite and ≥ 0"
                            ));
                        }
                    }
                    Some(Matrix6::Full(rows)) => {
                        if !rows.iter().all(|r| all_finite(r)) {
                            return Err(format!("{sec} {key}: entries must be finite"));
                        }
                    }
                }
            }
        }

        // Body references shared by joints and PTOs.
        let body_ref = |sec: &str, key: &str, name: &str| -> Result<(), String> {
            if name == GROUND || c.bodies.iter().any(|b| b.name == name) {
                Ok(())
            } else {
                let known: Vec<&str> = c.bodies.iter().map(|b| b.name.as_str()).collect();
                Err(format!(
                    "{sec}: {key} = \"{name}\" is not a body (known: {}, or \"ground\")",
                    known.join(", ")
                ))
            }
        };
        let pair = |sec: &str, b1: &str, b2: &str| -> Result<(), String> {
            body_ref(sec, "body1", b1)?;
            body_ref(sec, "body2", b2)?;
            if b1 == GROUND && b2 == GROUND {
                return Err(format!("{sec}: body1 and body2 are both \"ground\""));
            }
            if b1 == b2 {
                return Err(format!("{sec}: body1 and body2 are the same body \"{b1}\""));
            }
            Ok(())
        };

        // [[joints]]
        for (k, j) in c.joints.iter().enumerate() {
            let sec = format!("[[joints]] #{}", k + 1);
            let name = j.name.clone().unwrap_or_else(|| format!("joint{}", k + 1));
            if name.trim().is_empty() || name.contains([',', '"', '\n', '\r']) {
                return Err(format!("{sec}: name = {name:?} must be non-empty without commas, quotes or line breaks"));
            }
            claim(&name, format!("{sec} \"{name}\""))?;
            pair(&sec, &j.body1, &j.body2)?;
            if let Some(p) = &j.point {
                finite3(&format!("{sec} point"), p)?;
            }
            let kind = format!("{:?}", j.kind).to_lowercase();
            match (&j.axis, j.kind) {
                (Some(a), _) => axis3(&format!("{sec} axis"), a)?,
                (None, JointKind::Revolute | JointKind::Prismatic | JointKind::Planar) => {
                    return Err(format!("{sec}: type = \"{kind}\" needs `axis` ([x, y, z])"))
                }
                (None, _) => {}
            }
        }

        // [[ptos]]
        for (k, p) in c.ptos.iter().enumerate() {
            let sec = format!("[[ptos]] #{}", k + 1);
            let name = p.name.clone().unwrap_or_else(|| format!("pto{}", k + 1));
            if name.trim().is_empty() || name.contains([',', '"', '\n', '\r']) {
                return Err(format!("{sec}: name = {name:?} must be non-empty without commas, quotes or line breaks"));
            }
            claim(&name, format!("{sec} \"{name}\""))?;
            pair(&sec, &p.body1, &p.body2)?;
            for (key, v) in [
                ("point1", &p.point1),
                ("point2", &p.point2),
                ("point", &p.point),
            ] {
                if let Some(v) = v {
                    finite3(&format!("{sec} {key}"), v)?;
                }
            }
            if let Some(a) = &p.axis {
                axis3(&format!("{sec} axis"), a)?;
            }
            let kind = format!("{:?}", p.kind).to_lowercase();
            match p.kind {
                PtoKind::Linear | PtoKind::Table => {
                    let two_points = p.point1.is_some() || p.point2.is_some();
                    let point_axis = p.point.is_some() || p.axis.is_some();
                    if two_points && point_axis {
                        return Err(format!(
                            "{sec}: give either point1 + point2 or point + axis, not both"
                        ));
                    }
                    if two_points {
                        match (&p.point1, &p.point2) {
                            (Some(a), Some(b)) => {
                                if a == b {
                                    return Err(format!(
                                        "{sec}: point1 = point2 = {}: the line of action is undefined (use point + axis)",
                                        fmt3(a)
                                    ));
                                }
                            }
                            (None, _) => {
                                return Err(format!("{sec}: point2 is given but point1 is missing"))
                            }
                            (_, None) => {
                                return Err(format!("{sec}: point1 is given but point2 is missing"))
                            }
                        }
                    } else {
                        match (&p.point, &p.axis) {
                            (Some(_), Some(_)) => {}
                            (None, None) => {
                                return Err(format!(
                                "{sec}: type = \"{kind}\" needs point1 + point2, or point + axis"
                            ))
                            }
                            (None, _) => {
                                return Err(format!("{sec}: axis is given but point is missing"))
                            }
                            (_, None) => {
                                return Err(format!("{sec}: point is given but axis is missing"))
                            }
                        }
                    }
                }
                PtoKind::Rotational => {
                    if p.axis.is_none() {
                        return Err(format!(
                            "{sec}: type = \"rotational\" needs `axis` ([x, y, z])"
                        ));
                    }
                }
            }
            non_negative(&format!("{sec} stiffness"), p.stiffness)?;
            non_negative(&format!("{sec} damping"), p.damping)?;
            if p.kind == PtoKind::Table {
                if p.force_table.is_none() && p.velocity_table.is_none() {
                    return Err(format!(
                        "{sec}: type = \"table\" needs force_table and/or velocity_table"
                    ));
                }
            } else if p.force_table.is_some() || p.velocity_table.is_some() {
                return Err(format!(
                    "{sec}: force_table / velocity_table need type = \"table\" (type = \"{kind}\")"
                ));
            }
            if let Some(t) = &p.force_table {
                increasing_table(&format!("{sec} force_table"), t)?;
            }
            if let Some(t) = &p.velocity_table {
                increasing_table(&format!("{sec} velocity_table"), t)?;
            }
        }

        // [environment], [seabed], [[line_types]], [[lines]], [statics]
        let body_names: Vec<&str> = c.bodies.iter().map(|b| b.name.as_str()).collect();
        let taken: Vec<String> = names.iter().map(|(n, _)| n.clone()).collect();
        mooring::check(c, &body_names, &taken)?;
        members::check(c)?;
        let mut taken_by_all = taken.clone();
        taken_by_all.extend(c.lines.iter().map(|l| l.name.clone()));
        beams::check(c, &body_names, &taken_by_all)?;
        turbine::check(c)?;
        if let Some(r) = &c.rotor {
            self.check_file("[rotor] blade", &r.blade)?;
            if let Some(f) = &r.structure {
                self.check_file("[rotor] structure", f)?;
            }
        }
        if let Some(ct) = &c.controller {
            let hint = " (the README's set-up installs ROSCO's libdiscon.so into fmpy_tests/.venv)";
            self.check_file("[controller] library", &ct.library)
                .map_err(|e| format!("{e}{hint}"))?;
            self.check_file("[controller] input", &ct.input)
                .map_err(|e| format!("{e}{hint}"))?;
        }
        for (i, b) in c.bodies.iter().enumerate() {
            if let Some(p) = &b.prescribed_motion {
                let sec = format!("[[bodies]] #{} \"{}\" prescribed_motion", i + 1, b.name);
                positive(&format!("{sec} period"), p.period)?;
                if !(p.offset.iter().chain(&p.amplitude).all(|x| x.is_finite())
                    && p.phase.is_finite())
                {
                    return Err(format!("{sec}: offset, amplitude and phase must be finite"));
                }
                if b.fixed {
                    return Err(format!(
                        "{sec}: a fixed body cannot move (remove `fixed` or the motion)"
                    ));
                }
            }
            if let Some(v) = b.displaced_volume {
                let sec = format!("[[bodies]] #{} \"{}\" displaced_volume", i + 1, b.name);
                if b.bem_body.is_none() {
                    return Err(format!(
                        "{sec}: needs `bem_body` (it replaces the BEM file's volume)"
                    ));
                }
                positive(&sec, v)?;
            }
            if b.quadratic_drag_relative.is_some() && b.quadratic_drag.is_none() {
                return Err(format!(
                    "[[bodies]] #{} \"{}\" quadratic_drag_relative: needs `quadratic_drag`",
                    i + 1,
                    b.name
                ));
            }
            if let Some(q) = &b.quadratic_drag {
                let sec = format!("[[bodies]] #{} \"{}\" quadratic_drag", i + 1, b.name);
                if b.bem_body.is_none() {
                    return Err(format!("{sec}: needs `bem_body` (a hydrodynamic load)"));
                }
                if !q.matrix().iter().flatten().all(|x| x.is_finite()) {
                    return Err(format!("{sec}: entries must be finite"));
                }
            }
        }

        // [output]
        if c.output.every == 0 {
            return Err("[output] every = 0: must be ≥ 1".into());
        }
        if c.output.fields_every == 0 {
            return Err("[output] fields_every = 0: must be ≥ 1".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[simulation]\nduration = 1.0\ndt = 0.1\n\n[[bodies]]\nname = \"a\"\nmass = 2.0\ninertia = [1.0, 2.0, 3.0]\ncg = [0.0, 0.0, 0.0]\n";

    #[test]
    fn test_case_line_col() {
        let t = "ab\ncd\nef";
        assert_eq!(line_col(t, 0), (1, 1));
        assert_eq!(line_col(t, 4), (2, 2));
        assert_eq!(line_col(t, 6), (3, 1));
        assert_eq!(line_col(t, 100), (3, 3));
    }

    #[test]
    fn test_case_parse_defaults_and_name() {
        let l = parse(BASE, Path::new("some/dir/decay_1m.toml")).unwrap();
        assert_eq!(l.name, "decay_1m");
        let s = &l.case.simulation;
        assert_eq!(
            (s.rho_inf, s.tolerance, s.max_iterations, s.gravity),
            (0.9, 1e-10, 20, None)
        );
        assert_eq!(l.case.waves.kind, WaveKind::Still);
        assert_eq!(
            l.case.output,
            OutputSpec {
                every: 1,
                plot: true,
                fields_every: 10
            }
        );
        assert_eq!(l.resolve(Path::new("x.h5")), Path::new("some/dir/x.h5"));
        assert_eq!(l.resolve(Path::new("/abs/x.h5")), Path::new("/abs/x.h5"));
    }

    #[test]
    fn test_case_unknown_key_message_form() {
        let e = parse(
            &BASE.replace("mass = 2.0", "masss = 2.0"),
            Path::new("cases/x.toml"),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "cases/x.toml: unknown key `masss` in [[bodies]] #1 (expected one of name, bem_body, mass, inertia, cg, \
             initial_offset, initial_rotation_point, initial_velocity, fixed, linear_damping, linear_stiffness, quadratic_drag, quadratic_drag_relative, displaced_volume, prescribed_motion) (line 7, column 1)"
        );
    }

    #[test]
    fn test_case_nested_key_path() {
        // A type error inside an array names the element.
        let e = parse(
            &BASE.replace("cg = [0.0, 0.0, 0.0]", "cg = [0.0, \"x\", 0.0]"),
            Path::new("c.toml"),
        )
        .unwrap_err();
        assert!(e.message.contains("key `cg[1]` in [[bodies]] #1"), "{e}");
    }

    #[test]
    fn test_case_matrix_helpers() {
        assert_eq!(
            Inertia::Diagonal([1.0, 2.0, 3.0]).matrix(),
            [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]
        );
        let m = Matrix6::Diagonal([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).matrix();
        assert_eq!((m[3][3], m[3][4], m[5][5]), (4.0, 0.0, 6.0));
    }

    #[test]
    fn test_case_names_and_indices() {
        let text = format!(
            "{BASE}\n[[joints]]\ntype = \"fixed\"\nbody1 = \"ground\"\nbody2 = \"a\"\n\n[[joints]]\nname = \"weld\"\ntype = \"fixed\"\nbody1 = \"a\"\nbody2 = \"ground\"\n\n[[ptos]]\ntype = \"linear\"\nbody1 = \"ground\"\nbody2 = \"a\"\npoint = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\n"
        );
        let l = parse(&text, Path::new("c.toml")).unwrap();
        assert_eq!(l.case.joint_names(), vec!["joint1", "weld"]);
        assert_eq!(l.case.pto_names(), vec!["pto1"]);
        assert_eq!(l.case.body_index("a"), Some(0));
        assert_eq!(l.case.body_index(GROUND), None);
        assert_eq!(l.case.body_index("b"), None);
    }
}
