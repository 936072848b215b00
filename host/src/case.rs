//! Case files (TOML): the schema, its defaults, and validation with errors that name the key and
//! the file. Minimum keys are fixed by docs/contracts.md ("Host contract"); everything else is an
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
pub mod bodies;
mod checks;
pub mod hydro;
pub mod joints;
pub mod limits;
pub mod members;
mod messages;
pub mod mooring;
pub mod output;
pub mod ptos;
pub mod simulation;
pub mod turbine;
pub mod waves;
pub use bodies::{BodySpec, Inertia, Mass, Matrix6, PrescribedMotion};
pub(crate) use checks::{non_negative, number_or_word, positive};
pub use hydro::{Coupling, Hydro, RadiationChoice};
pub use joints::{JointKind, JointSpec};
pub use limits::Limits;
pub use members::MemberSpec;
use messages::{schema_message, syntax_message};
pub use mooring::{Depth, Environment, LineEnd, LineSpec, LineTypeSpec, SeabedSpec, StaticsSpec};
pub use output::{default_true_pub, OutputSpec};
pub use ptos::{PtoKind, PtoSpec};
pub use simulation::{default_max_iterations, default_rho_inf, default_tolerance, Simulation};
pub use waves::{SpectrumName, WaveKind, Waves};

/// A whole case file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// `[simulation]`: duration, step and solver settings; required.
    pub simulation: Simulation,
    /// `[hydro]`: the BEM coefficients and the coupling; required when a body has `bem_body`.
    pub hydro: Option<Hydro>,
    /// `[waves]`: the sea state. Default still water.
    #[serde(default)]
    pub waves: Waves,
    /// `[[bodies]]`: the rigid bodies; at least one.
    pub bodies: Vec<BodySpec>,
    /// `[[joints]]`: joints between bodies or to the ground. Default none.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    /// `[[ptos]]`: power take-offs. Default none.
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
    /// `[output]`: what is written and how often. Default every step, with plots.
    #[serde(default)]
    pub output: OutputSpec,
}

/// A case-file error: names the file and the key (or the value) at fault.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseError {
    /// The case file (as given to [`load`] or [`parse`]).
    pub file: PathBuf,
    /// What is wrong, naming the section and key or value.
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
    /// The parsed, validated case.
    pub case: Case,
    /// The case file's path; relative paths inside resolve against its folder.
    pub path: PathBuf,
    /// The file's text (copied into the outputs).
    pub text: String,
    /// Case name = the file stem (output file names).
    pub name: String,
    /// The size limits the case was checked against and its run is held to (`--max-steps`,
    /// `--max-memory`; [`limits`]). Default [`Limits::default`].
    pub limits: Limits,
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

/// Reads, parses and validates a case file against the default size limits
/// ([`load_with_limits`]).
pub fn load(path: &Path) -> Result<LoadedCase, CaseError> {
    load_with_limits(path, Limits::default())
}

/// Reads, parses and validates a case file. Every error names the file and the key or value at
/// fault (TOML syntax errors and unknown keys also give line and column); a case above `limits`
/// is refused with its estimate ([`limits`]).
pub fn load_with_limits(path: &Path, limits: Limits) -> Result<LoadedCase, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new(path, format!("cannot read the case file: {e}")))?;
    parse_with_limits(&text, path, limits)
}

/// Parses and validates case `text` as if read from `path` against the default size limits
/// ([`parse_with_limits`]).
pub fn parse(text: &str, path: &Path) -> Result<LoadedCase, CaseError> {
    parse_with_limits(text, path, Limits::default())
}

/// Parses and validates case `text` as if read from `path` (the case name is its file stem and
/// relative paths inside resolve against its folder; files it names must exist), holding it to
/// `limits`.
pub fn parse_with_limits(text: &str, path: &Path, limits: Limits) -> Result<LoadedCase, CaseError> {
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
        limits,
    };
    loaded.validate()?;
    Ok(loaded)
}

impl LoadedCase {
    /// Semantic checks beyond the schema (see the module doc and each key's doc); the message
    /// names the key and the value at fault, and the error names the file.
    pub fn validate(&self) -> Result<(), CaseError> {
        self.check().map_err(|m| CaseError::new(&self.path, m))
    }

    /// Checks that the file key `what` names an existing file (`${NAME}` expanded, relative to
    /// the case file).
    fn check_file(&self, what: &str, p: &Path) -> Result<(), String> {
        let full = self
            .resolve_file(p)
            .map_err(|e| format!("{what} = \"{}\": {e}", p.display()))?;
        // metadata, not is_file: a symlink loop or a permission error is named as such, not
        // reported as a missing file
        match std::fs::metadata(&full) {
            Ok(m) if m.is_file() => Ok(()),
            Ok(_) => Err(format!(
                "{what} = \"{}\": {} is not a file (a folder?)",
                p.display(),
                full.display()
            )),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(format!(
                "{what} = \"{}\": file not found (looked for {}, relative to the case file)",
                p.display(),
                full.display()
            )),
            Err(e) => Err(format!(
                "{what} = \"{}\": cannot open {}: {e}",
                p.display(),
                full.display()
            )),
        }
    }

    /// Each section's checks, in the order of their messages' precedence (the first error wins).
    fn check(&self) -> Result<(), String> {
        let c = &self.case;
        simulation::check(&c.simulation)?;
        limits::check(c, &self.limits)?;
        hydro::check(self)?;
        waves::check(self)?;
        let mut names = checks::Names::default();
        bodies::check(c, &mut names)?;
        joints::check(c, &mut names)?;
        ptos::check(c, &mut names)?;

        // [environment], [seabed], [[line_types]], [[lines]], [statics]
        let body_names: Vec<&str> = c.bodies.iter().map(|b| b.name.as_str()).collect();
        let taken: Vec<String> = names.taken();
        mooring::check(c, &body_names, &taken)?;
        members::check(c)?;
        let mut taken_by_all = taken.clone();
        taken_by_all.extend(c.lines.iter().map(|l| l.name.clone()));
        beams::check(c, &body_names, &taken_by_all)?;
        turbine::check(c)?;
        turbine::check_files(self)?;
        bodies::check_loads(c)?;
        output::check(&c.output)
    }
}

#[cfg(test)]
mod tests {
    use super::messages::line_col;
    use super::*;

    const BASE: &str = "[simulation]\nduration = 1.0\ndt = 0.1\n\n[[bodies]]\nname = \"a\"\nmass \
     = 2.0\ninertia = [1.0, 2.0, 3.0]\ncg = [0.0, 0.0, 0.0]\n";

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
                fields_every: 10,
                checkpoint_every: None,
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
            "cases/x.toml: unknown key `masss` in [[bodies]] #1 (expected one of name, bem_body, \
             mass, inertia, cg, \
             initial_offset, initial_rotation_point, initial_velocity, fixed, linear_damping, \
              linear_stiffness, quadratic_drag, quadratic_drag_relative, displaced_volume, \
               prescribed_motion, external_motion) (line 7, column 1)"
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
            "{BASE}\n[[joints]]\ntype = \"fixed\"\nbody1 = \"ground\"\nbody2 = \
             \"a\"\n\n[[joints]]\nname = \"weld\"\ntype = \"fixed\"\nbody1 = \"a\"\nbody2 = \
              \"ground\"\n\n[[ptos]]\ntype = \"linear\"\nbody1 = \"ground\"\nbody2 = \"a\"\npoint \
               = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\n"
        );
        let l = parse(&text, Path::new("c.toml")).unwrap();
        assert_eq!(l.case.joint_names(), vec!["joint1", "weld"]);
        assert_eq!(l.case.pto_names(), vec!["pto1"]);
        assert_eq!(l.case.body_index("a"), Some(0));
        assert_eq!(l.case.body_index(GROUND), None);
        assert_eq!(l.case.body_index("b"), None);
    }
}
