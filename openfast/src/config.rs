//! The plugin's input: a HydroFMU case file found from OpenFAST's `DirRoot`,
//! `<DirRoot>.hydrofmu.toml` (the OrcaFlex interface input file's `DirRoot`, relative to that
//! file). It is an ordinary host case (`[hydro]`, `[waves]`, `[[bodies]]`, `[[line_types]]`,
//! `[[lines]]`, `[seabed]`, `[environment]`, …: the README and `host/src/case.rs` list the keys)
//! with one more table, `[openfast]`:
//!
//! | key | default | meaning |
//! |---|---|---|
//! | `platform` | the first body with `bem_body` | the body OpenFAST's platform motion drives |
//! | `reference_point` | `[0, 0, 0]` | OpenFAST's platform reference point (ElastoDyn `PtfmRefzt` on z), m |
//! | `on_error` | `"zeros"` | after an error: `"zeros"` returns zero loads for the rest of the run, `"exit"` ends the process with status 1 |
//!
//! The plugin then sets on the platform body: `external_motion = true`, `cg` = the reference
//! point (the coefficients move there from the file's reference point; the loads are about it),
//! `initial_offset` and `initial_velocity` = OpenFAST's platform state at its first call. The
//! body's mass and inertia are ElastoDyn's business and are not needed. `[simulation] dt` (default
//! OpenFAST's DT) is the longest sub-step of the lines and the radiation memory inside one of
//! OpenFAST's steps; `[simulation] duration` defaults to OpenFAST's TMax.

use std::path::{Path, PathBuf};

/// What to do after an error (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnError {
    /// Zero loads for the rest of the run (the error in the log and on stderr).
    Zeros,
    /// End the process with status 1 after logging the error.
    Exit,
}

/// The `[openfast]` table (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The driven body's name.
    pub platform: String,
    /// OpenFAST's platform reference point (m).
    pub reference_point: [f64; 3],
    /// What to do after an error.
    pub on_error: OnError,
}

/// `<DirRoot>.hydrofmu.toml`.
pub fn config_path(dir_root: &str) -> PathBuf {
    PathBuf::from(format!("{dir_root}.hydrofmu.toml"))
}

/// `<DirRoot>.hydrofmu.log`.
pub fn log_path(dir_root: &str) -> PathBuf {
    PathBuf::from(format!("{dir_root}.hydrofmu.log"))
}

/// `<DirRoot>.hydrofmu.csv`: the record of every call ([`crate::plugin::Plugin::record_to`]).
pub fn record_path(dir_root: &str) -> PathBuf {
    PathBuf::from(format!("{dir_root}.hydrofmu.csv"))
}

/// The `on_error` of a config file, read on its own (so that an error anywhere else still
/// follows it); `Zeros` when the file or the key cannot be read.
pub fn on_error_of(path: &Path) -> OnError {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let table: toml::Table = text.parse().unwrap_or_default();
    match table
        .get("openfast")
        .and_then(|o| o.get("on_error"))
        .and_then(|v| v.as_str())
    {
        Some("exit") => OnError::Exit,
        _ => OnError::Zeros,
    }
}

/// The platform's state at OpenFAST's first call and the run's DT and TMax: what the plugin
/// writes into the case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    /// Displacement of the reference point (m) and small rotation angles (rad).
    pub x: [f64; 6],
    /// Velocity (m/s) and angular velocity (rad/s).
    pub xd: [f64; 6],
    /// OpenFAST's time step (s), if it called `OrcaFlexUserPtfmLdInitialise`.
    pub dt: Option<f64>,
    /// OpenFAST's TMax (s), if known.
    pub tmax: Option<f64>,
}

fn key_err(path: &Path, key: &str, expected: &str) -> String {
    format!("{}: [openfast] {key}: expected {expected}", path.display())
}

/// Reads the `[openfast]` table out of `table` (and removes it).
fn take_options(path: &Path, table: &mut toml::Table) -> Result<Options, String> {
    let mut o = Options {
        platform: String::new(),
        reference_point: [0.0; 3],
        on_error: OnError::Zeros,
    };
    let Some(section) = table.remove("openfast") else {
        return Ok(o);
    };
    let toml::Value::Table(section) = section else {
        return Err(key_err(path, "", "a table"));
    };
    for (k, v) in section {
        match k.as_str() {
            "platform" => {
                o.platform = v
                    .as_str()
                    .ok_or_else(|| key_err(path, "platform", "a body name (string)"))?
                    .to_string()
            }
            "reference_point" => {
                let a = v.as_array().filter(|a| a.len() == 3);
                let p: Option<Vec<f64>> = a.map(|a| {
                    a.iter()
                        .filter_map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                        .filter(|x| x.is_finite())
                        .collect()
                });
                match p {
                    Some(p) if p.len() == 3 => o.reference_point = [p[0], p[1], p[2]],
                    _ => {
                        return Err(key_err(
                            path,
                            "reference_point",
                            "[x, y, z] of three finite numbers (m)",
                        ))
                    }
                }
            }
            "on_error" => {
                o.on_error = match v.as_str() {
                    Some("zeros") => OnError::Zeros,
                    Some("exit") => OnError::Exit,
                    _ => return Err(key_err(path, "on_error", "\"zeros\" or \"exit\"")),
                }
            }
            other => {
                return Err(format!(
                    "{}: [openfast] unknown key {other:?} (known: platform, reference_point, \
                     on_error)",
                    path.display()
                ))
            }
        }
    }
    Ok(o)
}

/// Sets on the platform body what the plugin owns (module docs); returns its name.
fn drive_platform(
    path: &Path,
    table: &mut toml::Table,
    o: &Options,
    start: &Start,
) -> Result<String, String> {
    let bodies = table
        .get_mut("bodies")
        .and_then(|b| b.as_array_mut())
        .ok_or_else(|| {
            format!(
                "{}: no [[bodies]]: the platform must be one",
                path.display()
            )
        })?;
    let name_of = |b: &toml::Value| b.get("name").and_then(|n| n.as_str()).map(str::to_string);
    let k = if o.platform.is_empty() {
        bodies.iter().position(|b| b.get("bem_body").is_some())
    } else {
        bodies
            .iter()
            .position(|b| name_of(b).as_deref() == Some(&o.platform))
    }
    .ok_or_else(|| {
        let names: Vec<String> = bodies.iter().filter_map(name_of).collect();
        if o.platform.is_empty() {
            format!(
                "{}: no body with `bem_body` to drive (bodies {names:?}); name one in \
                 [openfast] platform",
                path.display()
            )
        } else {
            format!(
                "{}: [openfast] platform = {:?}: no such body (bodies {names:?})",
                path.display(),
                o.platform
            )
        }
    })?;
    let body = bodies[k]
        .as_table_mut()
        .ok_or_else(|| format!("{}: [[bodies]] #{} is not a table", path.display(), k + 1))?;
    let floats = |v: &[f64]| toml::Value::Array(v.iter().map(|&x| toml::Value::Float(x)).collect());
    for key in ["prescribed_motion", "initial_rotation_point", "fixed"] {
        body.remove(key);
    }
    body.insert("external_motion".into(), toml::Value::Boolean(true));
    body.insert("cg".into(), floats(&o.reference_point));
    body.insert("initial_offset".into(), floats(&start.x));
    body.insert("initial_velocity".into(), floats(&start.xd));
    Ok(name_of(&bodies[k]).unwrap_or_default())
}

/// `[simulation] dt` and `duration` from OpenFAST where the file leaves them out.
fn fill_simulation(table: &mut toml::Table, start: &Start) {
    let sim = table
        .entry("simulation")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    if let Some(sim) = sim.as_table_mut() {
        if let (false, Some(dt)) = (sim.contains_key("dt"), start.dt) {
            sim.insert("dt".into(), toml::Value::Float(dt));
        }
        if !sim.contains_key("duration") {
            let d = start.tmax.filter(|t| *t > 0.0).unwrap_or(1.0);
            sim.insert("duration".into(), toml::Value::Float(d));
        }
    }
}

/// The case text the host parses and the plugin's options, from the config file at `path`.
pub fn read(path: &Path, start: &Start) -> Result<(String, Options), String> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        format!(
            "{}: cannot read the plugin's case file ({e}); it is found from the OrcaFlex \
             interface file's DirRoot as <DirRoot>.hydrofmu.toml",
            path.display()
        )
    })?;
    let mut table: toml::Table = text
        .parse()
        .map_err(|e| format!("{}: not TOML: {e}", path.display()))?;
    let mut o = take_options(path, &mut table)?;
    o.platform = drive_platform(path, &mut table, &o, start)?;
    fill_simulation(&mut table, start);
    let case = toml::to_string(&table).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((case, o))
}
