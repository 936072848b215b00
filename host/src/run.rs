//! Running a case: the case file is turned into a [`System`] (bodies, joints, PTOs, hydro
//! coupling) and integrated over `[simulation] duration` with steps of `dt`; each step's state is
//! streamed to a sink (the CSV/HDF5 writers, or memory for tests).
//!
//! Output columns (`<b>` = body name, `<j>` joint name, `<p>` PTO name), in this order:
//! `time`; per body `<b>.x,<b>.y,<b>.z,<b>.rx,<b>.ry,<b>.rz` (CG position, Cardan XYZ angles, rad);
//! per body `<b>.vx,<b>.vy,<b>.vz,<b>.wx,<b>.wy,<b>.wz` (world, m/s and rad/s);
//! per hydro body `<b>.F_hs[k]`, `<b>.F_rad[k]`, `<b>.F_exc[k]`, k = 1..6 (N, N·m, about the CG);
//! per PTO `<p>.power` (absorbed, W), `<p>.force` (on body 2, N or N·m), `<p>.stroke`, `<p>.rate`;
//! per joint `<j>.Fx,<j>.Fy,<j>.Fz,<j>.Mx,<j>.My,<j>.Mz` (reaction on body 2, or on body 1 when
//! body 2 is the ground; moment about that body's CG); `eta` (wave elevation at the origin, m).
//! Hydro columns are those of the last Newton iterate of each step (converged to the tolerance).

use crate::case::{Coupling, JointKind, LoadedCase, PtoKind, SpectrumName, WaveKind};
use crate::coupling::direct::DirectHydro;
use crate::coupling::load::HydroLoad;
use crate::coupling::HydroCoupling;
use crate::mbd::rotation::from_cardan_xyz;
use crate::mbd::{Joint, JointType, Load, Pose, Pto, PtoLaw, PtoLoad, RigidBody, System, Twist};
use hydrofmu::bem::irf::IrfOptions;
use hydrofmu::bem::BemData;
use hydrofmu::model::{HydroModel, HydroModelOptions};
use hydrofmu::waves::{Ramp, Spectrum, WaveField, WaveSpec};
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub mod beams;
pub mod lines;
pub mod turbine;

/// What a run produced.
#[derive(Clone, Debug, Default)]
pub struct RunSummary {
    pub steps: usize,
    pub newton_iterations: usize,
    pub wall_seconds: f64,
    /// Phases of `wall_seconds`: reading the case's files and building the system; the time
    /// steps (the output thread writes alongside); completing the files after the last step.
    pub setup_seconds: f64,
    pub integration_seconds: f64,
    pub completion_seconds: f64,
    /// The full solve's phases within the time steps ([`crate::mbd::system::Profile`]).
    pub profile: crate::mbd::system::Profile,
    pub csv: PathBuf,
    pub h5: PathBuf,
    pub png: Option<PathBuf>,
    /// `<case>_lines.png`: the lines' end tensions, when the case has lines.
    pub lines_png: Option<PathBuf>,
    /// `<case>_spectra.png`: the response spectra of an irregular sea ([`crate::spectra`]).
    pub spectra_png: Option<PathBuf>,
    pub warnings: Vec<String>,
}

/// A recorded run in memory (tests).
#[derive(Clone, Debug, Default)]
pub struct Recording {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    pub newton_iterations: usize,
    pub warnings: Vec<String>,
}

impl Recording {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// A case built into a system, with its column names.
pub struct Built {
    pub system: System,
    pub columns: Vec<String>,
    pub plot_columns: Vec<usize>,
    pub warnings: Vec<String>,
    pub duration: f64,
    pub dt: f64,
    /// The case's own joints (reaction columns); the lines' end pins follow them.
    n_user_joints: usize,
    /// HDF5-only fields: per line its node positions and element tensions.
    pub fields: Vec<crate::output::Field>,
    /// Per beam, the joint index of its base and top welds (after the lines' pins).
    beam_welds: Vec<[Option<usize>; 2]>,
}

fn err(case: &LoadedCase, msg: impl std::fmt::Display) -> String {
    format!("{}: {msg}", case.path.display())
}

fn read_elevation_file(path: &Path) -> Result<(Vec<f64>, Vec<f64>), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read the elevation file: {e}", path.display()))?;
    let (mut t, mut eta) = (Vec::new(), Vec::new());
    for (ln, line) in text.lines().enumerate() {
        let vals: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ':' || c == ',')
            .filter(|s| !s.is_empty())
            .collect();
        if vals.is_empty() || vals[0].starts_with('#') {
            continue;
        }
        let parsed: Result<Vec<f64>, _> = vals.iter().map(|s| s.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == 2 => {
                t.push(v[0]);
                eta.push(v[1]);
            }
            _ if t.is_empty() => continue, // header lines before the data
            _ => {
                return Err(format!(
                    "{}: line {}: expected `t eta` (two numbers), got {line:?}",
                    path.display(),
                    ln + 1
                ))
            }
        }
    }
    Ok((t, eta))
}

pub use crate::case::expand_env;

/// The warning for diagonal kernels `bad` (dof, fraction of the peak left over the last 10 %) of
/// a K(t) cut at `t_end` before it has decayed ([`hydrofmu::bem::irf::RadiationIrf::undecayed`]).
fn undecayed_warning(path: &Path, bad: &[(usize, f64)], t_end: f64) -> Option<String> {
    const DOF: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let &(i, r) = bad.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    Some(format!(
        "{}: the radiation kernel K(t) has not decayed by t = {} s on {} diagonal dof(s) (worst: body {} {}, \
         still {:.0} % of its peak over the last 10 %): the cut kernel can add energy and a free decay may grow; \
         set [hydro] irf_duration longer",
        path.display(),
        t_end,
        bad.len(),
        i / 6 + 1,
        DOF[i % 6],
        100.0 * r
    ))
}

/// A copy of `d` without its coefficient arrays (A(ω), B(ω), X(ω), the IRFs; A∞ is kept).
fn without_coefficients(d: &BemData) -> BemData {
    BemData {
        source: d.source.clone(),
        code: d.code.clone(),
        rho: d.rho,
        g: d.g,
        water_depth: d.water_depth,
        omega: Vec::new(),
        headings: d.headings.clone(),
        bodies: d.bodies.clone(),
        added_mass: ndarray::Array3::zeros((0, 0, 0)),
        added_mass_inf: d.added_mass_inf.clone(),
        radiation_damping: ndarray::Array3::zeros((0, 0, 0)),
        excitation: ndarray::Array3::zeros((0, 0, 0)),
        radiation_irf: None,
        excitation_irf: None,
        warnings: Vec::new(),
    }
}

/// The coefficients for the case's water density (`[environment] rho`), bodies' displaced
/// volumes (`displaced_volume`) and centres of gravity (a hydro body's `cg` below or above the
/// file's reference point moves the coefficients there, [`BemData::move_reference_point`]). True
/// when anything changed.
fn adapt_coefficients(case: &LoadedCase, data: &mut BemData) -> Result<bool, String> {
    let c = &case.case;
    let mut changed = false;
    if let Some(rho) = c.environment.as_ref().and_then(|e| e.rho) {
        if rho != data.rho {
            let d = std::mem::replace(data, without_coefficients(data));
            *data = d
                .with_density(rho)
                .map_err(|e| err(case, format!("[environment] rho: {e}")))?;
            changed = true;
        }
    }
    for b in &c.bodies {
        if let (Some(i), Some(v)) = (b.bem_body, b.displaced_volume) {
            if i >= 1 && i <= data.n_bodies() && data.bodies[i - 1].disp_vol != v {
                data.bodies[i - 1].disp_vol = v;
                changed = true;
            }
        }
    }
    for (k, b) in c.bodies.iter().enumerate() {
        let (Some(i), Some(cg)) = (b.bem_body, b.cg) else {
            continue;
        };
        if i == 0 || i > data.n_bodies() {
            continue; // reported with the body
        }
        if data.bodies[i - 1].cg != cg {
            data.move_reference_point(i - 1, cg).map_err(|e| {
                err(
                    case,
                    format!("[[bodies]] #{} ({}) `cg` = {cg:?}: {e}", k + 1, b.name),
                )
            })?;
            changed = true;
        }
    }
    Ok(changed)
}

/// The viscous loads of the case for the hydro model: per BEM body its `quadratic_drag` about
/// the coefficient file's own reference point `file_refs` (HydroDyn's `AddBQuad` is about the
/// WAMIT reference point; it stays there when the coefficients move to the body's `cg`), and
/// the `[[members]]` (on BEM body indices).
fn viscous_options(
    case: &LoadedCase,
    data: &BemData,
    file_refs: &[[f64; 3]],
) -> (
    Vec<Option<hydrofmu::forces::viscous::QuadraticDrag>>,
    Vec<hydrofmu::forces::viscous::Member>,
) {
    let c = &case.case;
    let mut quadratic = vec![None; data.n_bodies()];
    for b in &c.bodies {
        if let (Some(i), Some(q)) = (b.bem_body, &b.quadratic_drag) {
            if i >= 1 && i <= data.n_bodies() {
                let relative = b.quadratic_drag_relative.unwrap_or(true);
                quadratic[i - 1] = Some(hydrofmu::forces::viscous::QuadraticDrag {
                    matrix: q.matrix(),
                    point: Some(file_refs[i - 1]),
                    relative,
                });
            }
        }
    }
    let members = c
        .members
        .iter()
        .filter_map(|m| {
            let bem = c.bodies.iter().find(|b| b.name == m.body)?.bem_body?;
            Some(hydrofmu::forces::viscous::Member {
                body: bem - 1,
                ends: [m.end1, m.end2],
                diameter: m.diameter,
                cd: m.cd,
                axial_cd: m.axial_cd,
                strip_length: m.strip_length,
            })
        })
        .collect();
    (quadratic, members)
}

/// The wave description of `[waves]` (the elevation file read for `type = "elevation"`).
fn wave_spec(case: &LoadedCase) -> Result<WaveSpec, String> {
    let w = &case.case.waves;
    let dir = w.direction.unwrap_or(0.0).to_radians();
    Ok(match w.kind {
        WaveKind::Still => WaveSpec::Still,
        WaveKind::Regular => WaveSpec::Regular {
            height: w.height.unwrap_or(0.0),
            period: w.period.unwrap_or(0.0),
            direction: dir,
        },
        WaveKind::Irregular => WaveSpec::Irregular {
            spectrum: match w.spectrum.unwrap_or(SpectrumName::PM) {
                SpectrumName::PM => Spectrum::PiersonMoskowitz,
                SpectrumName::JONSWAP => Spectrum::Jonswap {
                    gamma: w.gamma.unwrap_or(hydrofmu::waves::DEFAULT_JONSWAP_GAMMA),
                },
            },
            hs: w.hs.unwrap_or(0.0),
            tp: w.tp.unwrap_or(0.0),
            direction: dir,
            seed: w.seed.unwrap_or(1),
            n_frequencies: w
                .n_frequencies
                .unwrap_or(hydrofmu::waves::DEFAULT_N_FREQUENCIES),
            omega_min: w.omega_min.unwrap_or(hydrofmu::waves::DEFAULT_OMEGA_MIN),
            omega_max: w.omega_max.unwrap_or(hydrofmu::waves::DEFAULT_OMEGA_MAX),
        },
        WaveKind::Elevation => {
            let f = w
                .file
                .as_ref()
                .ok_or_else(|| err(case, "[waves] type = \"elevation\" needs `file`"))?;
            let (times, eta) = read_elevation_file(
                &case
                    .resolve_file(f)
                    .map_err(|e| err(case, format!("[waves] file: {e}")))?,
            )?;
            WaveSpec::Elevation {
                times,
                eta,
                direction: dir,
            }
        }
    })
}

/// Builds the system of a loaded case. `out_dir` receives a packaged FMU for `coupling = "fmu"`
/// when the case names none.
pub fn build(case: &LoadedCase, out_dir: &Path) -> Result<Built, String> {
    let c = &case.case;
    let mut warnings = Vec::new();
    // --- hydrodynamics
    let mut bem: Option<BemData> = None;
    let mut hydro: Option<Box<dyn HydroCoupling>> = None;
    if let Some(h) = &c.hydro {
        let path = case
            .resolve_file(&h.bem)
            .map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
        let mut data = BemData::read(&path).map_err(|e| err(case, format!("[hydro] bem: {e}")))?;
        let file_refs: Vec<[f64; 3]> = data.bodies.iter().map(|b| b.cg).collect();
        let moved = adapt_coefficients(case, &mut data)?;
        if moved && h.coupling == Coupling::Fmu && h.fmu.is_some() {
            return Err(err(case, "[hydro] fmu: a named FMU uses its file's coefficients as they are, but [environment] rho or a body `cg` other than the file's reference point changes them: leave out `fmu` (the host then packages one from the adapted coefficients) or use coupling = \"direct\""));
        }
        warnings.extend(data.warnings.iter().cloned());
        // the file's K(t) on another step than the run's: resampled once onto the run's step, so
        // the convolution runs on its own grid (the fast path) instead of interpolating the
        // history at every evaluation (20× slower; [`RadiationIrf::resampled`] for the accuracy)
        let resampled = h.irf_dt.is_none()
            && h.irf_duration.is_none()
            && data
                .radiation_irf
                .as_ref()
                .is_some_and(|k| !k.on_step(c.simulation.dt));
        if resampled {
            let k = data
                .radiation_irf
                .as_ref()
                .expect("checked")
                .resampled(c.simulation.dt);
            data.radiation_irf = Some(k);
        }
        let w = &c.waves;
        let spec = wave_spec(case)?;
        let field = WaveField::new(
            spec,
            Ramp::new(w.ramp.unwrap_or(0.0)),
            data.water_depth,
            data.g,
        )
        .map_err(|e| err(case, format!("[waves]: {e}")))?;
        // K(t) on the run's own step when it has to be computed anyway (the file holds no IRF): the
        // convolution then runs on the kernel grid, without interpolating the history each step.
        let irf_dt = h.irf_dt.or(if data.radiation_irf.is_none() {
            Some(c.simulation.dt)
        } else {
            None
        });
        let radiation_irf = match (h.irf_duration, irf_dt) {
            (None, None) => None,
            (d, s) => Some(IrfOptions {
                // recomputed on another step: keep the file's IRF length when it has one
                radiation_duration: d
                    .or(data
                        .radiation_irf
                        .as_ref()
                        .and_then(|k| k.t.last().copied()))
                    .unwrap_or(IrfOptions::default().radiation_duration),
                radiation_dt: s.unwrap_or(IrfOptions::default().radiation_dt),
                ..IrfOptions::default()
            }),
        };
        let radiation_method = match h.radiation {
            crate::case::RadiationChoice::Convolution => {
                hydrofmu::model::RadiationMethod::Convolution
            }
            crate::case::RadiationChoice::StateSpace => {
                hydrofmu::model::RadiationMethod::StateSpace
            }
        };
        let (quadratic_drag, members) = viscous_options(case, &data, &file_refs);
        let stretching = match c
            .environment
            .as_ref()
            .and_then(|e| e.wave_stretching)
            .unwrap_or_default()
        {
            crate::case::mooring::StretchingName::None => hydrofmu::waves::Stretching::None,
            crate::case::mooring::StretchingName::Vertical => hydrofmu::waves::Stretching::Vertical,
            crate::case::mooring::StretchingName::Wheeler => hydrofmu::waves::Stretching::Wheeler,
        };
        let opts = HydroModelOptions {
            radiation_irf,
            radiation_method,
            quadratic_drag,
            members,
            stretching,
            ..HydroModelOptions::default()
        };
        // the direct coupling's model takes the coefficient arrays; the rest of the set-up reads
        // only the file's description (bodies, ρ, g, name) from this copy without them
        let header = without_coefficients(&data);
        let mut data = Some(data);
        hydro = Some(match h.coupling {
            Coupling::Direct => {
                // locked dofs' constraint round-off counts as rest (no state restore here)
                let opts = HydroModelOptions {
                    radiation_rest_relative: hydrofmu::forces::radiation::REST_RELATIVE,
                    ..opts
                };
                let model = HydroModel::new(data.take().expect("coefficients"), field, opts)
                    .map_err(|e| err(case, format!("[hydro]: {e}")))?;
                let (bad, t_end) = model.undecayed_kernels();
                warnings.extend(undecayed_warning(&path, bad, t_end));
                Box::new(DirectHydro::new(model))
            }
            Coupling::Fmu => {
                // the kernel the FMU convolves (it computes its own): the same check
                let d = data.as_ref().expect("coefficients");
                let k = hydrofmu::bem::irf::RadiationIrf::resolve(d, opts.radiation_irf.as_ref())
                    .map_err(|e| err(case, format!("[hydro]: {e}")))?;
                warnings.extend(undecayed_warning(
                    &path,
                    &k.undecayed(),
                    k.t.last().copied().unwrap_or(0.0),
                ));
                // an imported elevation travels inside the FMU (it reads only its resources/)
                let elevation = match (&c.waves.kind, &c.waves.file) {
                    (WaveKind::Elevation, Some(f)) => {
                        let p = case
                            .resolve_file(f)
                            .map_err(|e| err(case, format!("[waves] file: {e}")))?;
                        let bytes = std::fs::read(&p)
                            .map_err(|e| err(case, format!("[waves] file {}: {e}", p.display())))?;
                        Some(("elevation_record.txt".to_string(), bytes))
                    }
                    _ => None,
                };
                let fmu = match &h.fmu {
                    Some(p) => {
                        if elevation.is_some() {
                            return Err(err(case, "[hydro] fmu: a named FMU reads `wave.elevation_file` from its own resources/, which hold no record of this case: leave out `fmu` (the host then packages the record with the coefficients) or use coupling = \"direct\""));
                        }
                        if opts.radiation_irf.is_some() {
                            return Err(err(case, "[hydro] fmu: a named FMU computes its own K(t): `irf_duration` and `irf_dt` need the host to package the FMU (leave out `fmu`) or coupling = \"direct\""));
                        }
                        case.resolve_file(p)
                            .map_err(|e| err(case, format!("[hydro] fmu: {e}")))?
                    }
                    None => {
                        std::fs::create_dir_all(out_dir)
                            .map_err(|e| format!("{}: {e}", out_dir.display()))?;
                        let p = out_dir.join(format!("{}.fmu", case.name));
                        // coefficients the case changed (ρ, reference point at `cg`) or a K(t) of
                        // its own (`irf_duration`, `irf_dt`, or resampled onto the run's step):
                        // the FMU gets exactly what the direct
                        // coupling would use, written as BEMIO next to it
                        let source = if moved || resampled || opts.radiation_irf.is_some() {
                            let mut adapted = d.clone();
                            adapted.radiation_irf = Some(k.into_owned());
                            let h5 = out_dir.join(format!("{}_coefficients.h5", case.name));
                            hydrofmu::bem::bemio_write::write(&adapted, &h5).map_err(|e| {
                                err(
                                    case,
                                    format!(
                                        "[hydro] writing the adapted coefficients for the FMU: {e}"
                                    ),
                                )
                            })?;
                            h5
                        } else {
                            path.clone()
                        };
                        crate::package::package_fmu_with(&source, &p, elevation.as_slice())
                            .map_err(|e| err(case, format!("[hydro] packaging the FMU: {e}")))?;
                        p
                    }
                };
                let viscous = crate::coupling::fmu::FmuViscous {
                    quadratic_drag: opts.quadratic_drag.clone(),
                    members: opts.members.clone(),
                    stretching: opts.stretching,
                };
                let resource = elevation.as_ref().map(|(n, _)| n.as_str());
                Box::new(
                    crate::coupling::fmu::FmuHydro::new(
                        &fmu,
                        &c.waves,
                        resource,
                        radiation_method == hydrofmu::model::RadiationMethod::StateSpace,
                        &viscous,
                    )
                    .map_err(|e| err(case, format!("[hydro] fmu {}: {e}", fmu.display())))?,
                )
            }
        });
        bem = Some(data.unwrap_or(header));
    }
    let n_bem = bem.as_ref().map(|b| b.n_bodies()).unwrap_or(0);
    let env = c.environment.clone().unwrap_or_default();
    let gravity = env
        .gravity
        .or(c.simulation.gravity)
        .or(bem.as_ref().map(|b| b.g))
        .unwrap_or(9.81);

    // --- bodies
    let mut bodies = Vec::new();
    let mut body_of_bem: Vec<Option<usize>> = vec![None; n_bem];
    for (k, b) in c.bodies.iter().enumerate() {
        let key = |f: &str| format!("[[bodies]] #{} ({}) `{f}`", k + 1, b.name);
        let bem_idx = match b.bem_body {
            Some(i) => {
                let data = bem.as_ref().ok_or_else(|| {
                    err(case, format!("{} needs a [hydro] section", key("bem_body")))
                })?;
                if i == 0 || i > n_bem {
                    return Err(err(
                        case,
                        format!(
                            "{} = {i} is out of range: {} has {n_bem} bod{} (1-based)",
                            key("bem_body"),
                            data.source.display(),
                            if n_bem == 1 { "y" } else { "ies" }
                        ),
                    ));
                }
                if let Some(prev) = body_of_bem[i - 1] {
                    return Err(err(
                        case,
                        format!(
                            "{} = {i} is already used by body {}",
                            key("bem_body"),
                            c.bodies[prev].name
                        ),
                    ));
                }
                body_of_bem[i - 1] = Some(k);
                Some(i - 1)
            }
            None => None,
        };
        let cg = match (b.cg, bem_idx) {
            (Some(cg), Some(i)) => {
                let f = bem.as_ref().unwrap().bodies[i].cg;
                if (0..3).any(|d| (cg[d] - f[d]).abs() > 1e-6) {
                    return Err(err(case, format!("{} = {cg:?} differs from the BEM file's reference point {f:?} (the coefficients are about it)", key("cg"))));
                }
                Vector3::from(cg)
            }
            (Some(cg), None) => Vector3::from(cg),
            (None, Some(i)) => Vector3::from(bem.as_ref().unwrap().bodies[i].cg),
            (None, None) => {
                return Err(err(
                    case,
                    format!("{} is required for a body without bem_body", key("cg")),
                ))
            }
        };
        let mass = match &b.mass {
            Some(crate::case::Mass::Value(m)) => *m,
            // "equilibrium": ρV (validated: the body has bem_body)
            Some(crate::case::Mass::Equilibrium) => match (bem_idx, bem.as_ref()) {
                (Some(i), Some(d)) => d.rho * d.bodies[i].disp_vol,
                _ => {
                    return Err(err(
                        case,
                        format!("{} = \"equilibrium\" needs `bem_body`", key("mass")),
                    ))
                }
            },
            None => 0.0,
        };
        let inertia = match &b.inertia {
            Some(crate::case::Inertia::Diagonal(d)) => Matrix3::from_diagonal(&Vector3::from(*d)),
            Some(crate::case::Inertia::Full(m)) => Matrix3::from_fn(|r, cc| m[r][cc]),
            None => Matrix3::zeros(),
        };
        if !b.fixed
            && b.prescribed_motion.is_none()
            && (mass <= 0.0 || inertia.diagonal().iter().any(|x| *x <= 0.0))
        {
            return Err(err(
                case,
                format!(
                    "{} and `inertia` must be positive for a free body",
                    key("mass")
                ),
            ));
        }
        let off = b.initial_offset.unwrap_or([0.0; 6]);
        // r0 = p + R (cg − p) + [dx, dy, dz], p = initial_rotation_point (default the CG)
        let pose = if b.fixed {
            Pose {
                r: cg,
                q: nalgebra::UnitQuaternion::identity(),
            }
        } else {
            let q = from_cardan_xyz([off[3], off[4], off[5]]);
            let p = b.initial_rotation_point.map(Vector3::from).unwrap_or(cg);
            Pose {
                r: p + q * (cg - p) + Vector3::new(off[0], off[1], off[2]),
                q,
            }
        };
        let twist = if b.fixed {
            Twist::default()
        } else {
            Twist::from_slice(&b.initial_velocity.unwrap_or([0.0; 6]))
        };
        let mat6 = |m: &Option<crate::case::Matrix6>| {
            m.as_ref().map(|m| match m {
                crate::case::Matrix6::Diagonal(d) => {
                    let mut o = [[0.0; 6]; 6];
                    for i in 0..6 {
                        o[i][i] = d[i];
                    }
                    o
                }
                crate::case::Matrix6::Full(f) => *f,
            })
        };
        let mut body = RigidBody::new(b.name.clone(), mass, inertia, cg);
        body.pose = pose;
        body.pose_n = pose;
        body.twist = twist;
        body.fixed = b.fixed;
        body.bem_body = bem_idx;
        body.linear_damping = mat6(&b.linear_damping);
        body.linear_stiffness = mat6(&b.linear_stiffness);
        if let Some(p) = &b.prescribed_motion {
            body.prescribed = Some(crate::mbd::Prescribed {
                offset: p.offset,
                amplitude: p.amplitude,
                period: p.period,
                phase: p.phase,
            });
            body.follow(0.0);
            body.pose_n = body.pose;
        }
        bodies.push(body);
    }
    let mut bem_map = Vec::with_capacity(n_bem);
    for (i, s) in body_of_bem.iter().enumerate() {
        match s {
            Some(k) => bem_map.push(*k),
            None => {
                return Err(err(
                    case,
                    format!(
                        "the BEM file has {n_bem} bodies but none of [[bodies]] has bem_body = {}; add it (with fixed = true if it does not move)",
                        i + 1
                    ),
                ))
            }
        }
    }
    // the turbine first: rigid blades change the rotor body's mass and CG
    let mut turbine_parts = turbine::build_turbine(case, &mut bodies, c.beams.len(), out_dir)?;
    let find = |name: &str, what: &str| -> Result<Option<usize>, String> {
        if name == "ground" {
            return Ok(None);
        }
        c.bodies
            .iter()
            .position(|b| b.name == name)
            .map(Some)
            .ok_or_else(|| {
                err(
                    case,
                    format!("{what} = {name:?} is not a body name (or \"ground\")"),
                )
            })
    };

    // --- joints
    let mut joints = Vec::new();
    for (k, j) in c.joints.iter().enumerate() {
        let name = j.name.clone().unwrap_or(format!("joint{}", k + 1));
        let a = find(&j.body1, &format!("[[joints]] #{} `body1`", k + 1))?;
        let b = find(&j.body2, &format!("[[joints]] #{} `body2`", k + 1))?;
        if a.is_none() && b.is_none() {
            return Err(err(
                case,
                format!("[[joints]] #{} joins the ground to itself", k + 1),
            ));
        }
        let point = j
            .point
            .map(Vector3::from)
            .unwrap_or_else(|| bodies[b.or(a).unwrap()].equilibrium);
        let kind = match j.kind {
            JointKind::Fixed => JointType::Fixed,
            JointKind::Revolute => JointType::Revolute,
            JointKind::Prismatic => JointType::Prismatic,
            JointKind::Spherical => JointType::Spherical,
            JointKind::Planar => JointType::Planar,
        };
        let axis = match (j.axis, kind) {
            (Some(ax), _) => Vector3::from(ax),
            (None, JointType::Fixed | JointType::Spherical) => Vector3::z(),
            (None, _) => {
                return Err(err(
                    case,
                    format!(
                        "[[joints]] #{} ({name}) `axis` is required for a {:?} joint",
                        k + 1,
                        j.kind
                    ),
                ))
            }
        };
        if axis.norm() == 0.0 || !axis.iter().all(|x| x.is_finite()) {
            return Err(err(
                case,
                format!(
                    "[[joints]] #{} ({name}) `axis` must be a non-zero vector",
                    k + 1
                ),
            ));
        }
        joints.push(Joint::new(
            name,
            kind,
            a.map(|i| (i, bodies[i].equilibrium)),
            b.map(|i| (i, bodies[i].equilibrium)),
            point,
            axis,
        ));
    }

    // --- PTOs
    let mut ptos = Vec::new();
    for (k, p) in c.ptos.iter().enumerate() {
        let name = p.name.clone().unwrap_or(format!("pto{}", k + 1));
        let key = |f: &str| format!("[[ptos]] #{} ({name}) `{f}`", k + 1);
        let a = find(&p.body1, &key("body1"))?;
        let b = find(&p.body2, &key("body2"))?;
        let (p1, p2) = match (p.point1, p.point2, p.point) {
            (Some(p1), Some(p2), _) => (Vector3::from(p1), Vector3::from(p2)),
            (_, _, Some(pt)) => (Vector3::from(pt), Vector3::from(pt)),
            (None, None, None) => {
                let r = bodies[b.or(a).unwrap()].equilibrium;
                (r, r)
            }
            _ => {
                return Err(err(
                    case,
                    format!(
                        "{} and `point2` go together (or give `point` + `axis`)",
                        key("point1")
                    ),
                ))
            }
        };
        let axis = match p.axis {
            Some(ax) => Vector3::from(ax),
            None if (p2 - p1).norm() > 0.0 && p.kind != PtoKind::Rotational => p2 - p1,
            None => {
                return Err(err(
                    case,
                    format!("{} is required (the points coincide)", key("axis")),
                ))
            }
        };
        if axis.norm() == 0.0 {
            return Err(err(
                case,
                format!("{} must be a non-zero vector", key("axis")),
            ));
        }
        let e = axis.normalize();
        let side = |s: Option<usize>, pt: Vector3<f64>| match s {
            Some(i) => (Some(i), pt - bodies[i].equilibrium),
            None => (None, pt),
        };
        let law = match p.kind {
            PtoKind::Linear | PtoKind::Rotational => PtoLaw::Linear {
                stiffness: p.stiffness,
                damping: p.damping,
            },
            PtoKind::Table => PtoLaw::Table {
                force: p.force_table.clone().unwrap_or_default(),
                velocity: p.velocity_table.clone().unwrap_or_default(),
            },
        };
        let rotational = p.kind == PtoKind::Rotational;
        let x0 = if rotational { 0.0 } else { (p2 - p1).dot(&e) };
        ptos.push(Pto {
            name,
            rotational,
            law,
            a: side(a, p1),
            b: side(b, p2),
            axis: e,
            x0,
        });
    }

    // --- a turbine's rotor: its shaft joint after the user's, its load after the PTOs, its
    // flexible blades after the case's beams
    joints.extend(turbine_parts.as_mut().map(|t| t.shaft.clone()));

    // --- loads: the hydrodynamics, then the PTOs, then the turbine (the bodies' linear springs
    // are added first by System::new)
    let mut loads: Vec<Box<dyn Load>> = Vec::new();
    if let Some(h) = hydro {
        let names = bem_map.iter().map(|&sb| bodies[sb].name.clone()).collect();
        loads.push(Box::new(HydroLoad::new(h, bem_map.clone(), names)));
    }
    for p in ptos {
        loads.push(Box::new(PtoLoad::new(p)));
    }
    let mut blades = Vec::new();
    let mut pitch_bearings = Vec::new();
    let mut turbine_hub = None;
    if let Some(t) = turbine_parts {
        loads.push(Box::new(t.load));
        blades = t.blades;
        pitch_bearings = t.pitch_bearings;
        turbine_hub = Some(t.hub);
    }

    // --- mooring lines: cables, their end pins and loads (after the user's joints and loads)
    let n_user_joints = joints.len();
    let mut cables = Vec::new();
    let mut line_names = Vec::new();
    let mut placements = Vec::new();
    // the water of the lines and of beams in it (its waves those of the hydrodynamics)
    let in_water = !c.lines.is_empty()
        || c.beams
            .iter()
            .any(|b| b.stations.iter().any(|st| st.diameter.is_some()));
    let depth = match env.water_depth {
        Some(crate::case::Depth::Value(d)) => Some(d),
        Some(crate::case::Depth::Infinite) => None,
        None => bem.as_ref().and_then(|b| b.water_depth),
    };
    let rho = env.rho.or(bem.as_ref().map(|b| b.rho)).unwrap_or(1025.0);
    let mut water = None;
    if in_water {
        let field = match wave_spec(case)? {
            WaveSpec::Still => None,
            spec => Some(std::sync::Arc::new(
                WaveField::new(spec, Ramp::new(c.waves.ramp.unwrap_or(0.0)), depth, gravity)
                    .map_err(|e| err(case, format!("[waves]: {e}")))?,
            )),
        };
        let stretching = match env.wave_stretching.unwrap_or_default() {
            crate::case::mooring::StretchingName::None => hydrofmu::waves::Stretching::None,
            crate::case::mooring::StretchingName::Vertical => hydrofmu::waves::Stretching::Vertical,
            crate::case::mooring::StretchingName::Wheeler => hydrofmu::waves::Stretching::Wheeler,
        };
        water = Some(std::sync::Arc::new(crate::fea::Water {
            rho,
            depth,
            waves: field,
            stretching,
        }));
    }
    // `[environment] lines_in_waves = false`: the lines in still water (MoorDyn's WaterKin = 0)
    let line_water = match water.clone() {
        Some(w) if env.lines_in_waves == Some(false) => {
            Some(std::sync::Arc::new(crate::fea::Water {
                waves: None,
                ..(*w).clone()
            }))
        }
        w => w,
    };
    if let Some(water) = line_water.filter(|_| !c.lines.is_empty()) {
        let line_env = lines::LineEnvironment {
            rho,
            gravity,
            depth,
            infinite_on_purpose: matches!(env.water_depth, Some(crate::case::Depth::Infinite)),
            water,
            seabed: c.seabed.clone().unwrap_or_default(),
        };
        let built_lines = lines::build_lines(case, &bodies, &line_env)?;
        joints.extend(built_lines.joints);
        loads.extend(built_lines.loads);
        cables = built_lines.cables;
        line_names = built_lines.names;
        placements = built_lines.placements;
    }

    // --- columns
    let mut columns = vec!["time".to_string()];
    for b in &bodies {
        for s in ["x", "y", "z", "rx", "ry", "rz"] {
            columns.push(format!("{}.{s}", b.name));
        }
    }
    for b in &bodies {
        for s in ["vx", "vy", "vz", "wx", "wy", "wz"] {
            columns.push(format!("{}.{s}", b.name));
        }
    }
    for l in &loads {
        l.columns(&mut columns);
    }
    for j in &joints[..n_user_joints] {
        for s in ["Fx", "Fy", "Fz", "Mx", "My", "Mz"] {
            columns.push(format!("{}.{s}", j.name));
        }
    }
    for name in &line_names {
        columns.push(format!("{name}.tension_a"));
        columns.push(format!("{name}.tension_b"));
    }
    // beams: their meshes and end welds after the lines' joints
    let (mut beams, mut beam_joints, mut welds) = beams::build_beams(case, &bodies, 0);
    if let Some(water) = &water {
        loads.extend(beams::beam_loads(case, &beams, water));
    }
    let blade_range = beams.len()..beams.len() + blades.len();
    for (blade, bearing) in blades.into_iter().zip(pitch_bearings) {
        welds.push([Some(beam_joints.len()), None]);
        beam_joints.push(bearing);
        beams.push(blade);
    }
    let beam_welds: Vec<[Option<usize>; 2]> = welds
        .iter()
        .map(|w| w.map(|e| e.map(|i| joints.len() + i)))
        .collect();
    joints.extend(beam_joints);
    for b in &beams {
        for end in ["base", "top"] {
            for s in ["Fx", "Fy", "Fz", "Mx", "My", "Mz"] {
                columns.push(format!("{}.{end}_{s}", b.name));
            }
        }
    }
    columns.push("eta".into());
    let fields: Vec<crate::output::Field> = cables
        .iter()
        .flat_map(|cb: &crate::fea::Cable| {
            [
                crate::output::Field {
                    path: format!("lines/{}/node_positions", cb.name),
                    width: 3 * cb.n_nodes(),
                },
                crate::output::Field {
                    path: format!("lines/{}/element_tension", cb.name),
                    width: cb.n_elements(),
                },
            ]
        })
        .collect();
    // main response for the plot: a turbine's rotor speed, else the first free body's dominant
    // dof (largest initial offset, else heave)
    let mut plot_columns = Vec::new();
    if c.rotor.is_some() {
        // a turbine: its rotor speed, and a floating one its platform's surge and heave (the
        // lines' tensions have their own plot)
        plot_columns.extend(columns.iter().position(|n| n == "rotor.rpm"));
        if let Some((k, _)) = c
            .bodies
            .iter()
            .enumerate()
            .find(|(_, b)| !b.fixed && b.bem_body.is_some())
        {
            plot_columns.extend([1 + 6 * k, 1 + 6 * k + 2]);
        }
    } else if let Some((k, b)) = c.bodies.iter().enumerate().find(|(_, b)| !b.fixed) {
        let off = b.initial_offset.unwrap_or([0.0; 6]);
        let dof = (0..6)
            .max_by(|&i, &j| off[i].abs().partial_cmp(&off[j].abs()).unwrap())
            .filter(|&i| off[i] != 0.0)
            .unwrap_or(2);
        plot_columns.push(1 + 6 * k + dof);
    }

    let s = &c.simulation;
    let mut system = System::with_meshes(
        bodies,
        cables,
        beams,
        joints,
        loads,
        gravity,
        s.rho_inf,
        s.tolerance,
        s.max_iterations,
    );
    carry_initial_offsets(case, &mut system);
    // The initial poses must satisfy the joints: the integrator keeps Φ = 0 from the start and
    // would otherwise jerk the bodies onto the constraint in its first step.
    for (name, phi) in system.joint_violations() {
        if phi > 1e-9 {
            return Err(err(
                case,
                format!(
                    "the initial offsets violate joint {name:?} by {phi:.3e} (m or rad): give each body an offset its joints \
                     allow (a rotation about a hinge needs `initial_rotation_point` = the hinge point)"
                ),
            ));
        }
    }
    // the lines' static equilibrium with the bodies held at their initial poses
    if !c.lines.is_empty() || !c.beams.is_empty() {
        let st = c.statics.clone().unwrap_or_default();
        if st.solve {
            let opts = crate::mbd::StaticOptions {
                tolerance: st.tolerance,
                max_iterations: st.max_iterations,
                hold_bodies: true,
            };
            system.solve_static(&opts).map_err(|e| {
                err(
                    case,
                    format!("[statics]: the lines' static equilibrium: {e}"),
                )
            })?;
            if st.equilibrium_first {
                equilibrium_then_offsets(case, &mut system, &st)?;
                lines::reshape_lines(&mut system, &placements);
                system.solve_static(&opts).map_err(|e| {
                    err(
                        case,
                        format!("[statics]: the lines' static equilibrium at the offsets: {e}"),
                    )
                })?;
            }
        }
    }
    if let Some(hub) = turbine_hub {
        turbine::spin_blades(&mut system, hub, blade_range.clone());
        // flexible blades: kept factors turn with the rotor (a rigid rotor's axisymmetric mass
        // needs nothing)
        if !blade_range.is_empty() {
            system.set_turning_group(hub, blade_range.collect());
        }
    }
    Ok(Built {
        system,
        columns,
        plot_columns,
        warnings,
        duration: s.duration,
        dt: s.dt,
        n_user_joints,
        fields,
        beam_welds,
    })
}

/// `[statics] equilibrium_first`: the free bodies' static equilibrium with the lines (from the
/// held solution at the initial poses); then each body's `initial_offset` applied from its
/// equilibrium pose (the rotation about `initial_rotation_point` carried along with it); what
/// the offsets would tear off moves rigidly with them ([`carry_joined`]: a turbine on a
/// platform), so that the joints hold at the start.
fn equilibrium_then_offsets(
    case: &LoadedCase,
    system: &mut System,
    st: &crate::case::StaticsSpec,
) -> Result<(), String> {
    let starts: Vec<(Pose, Twist)> = system.bodies.iter().map(|b| (b.pose, b.twist)).collect();
    let opts = crate::mbd::StaticOptions {
        tolerance: st.tolerance,
        max_iterations: st.max_iterations,
        hold_bodies: false,
    };
    system.solve_static(&opts).map_err(|e| {
        err(
            case,
            format!("[statics] equilibrium_first: the moored equilibrium: {e}"),
        )
    })?;
    let moves = offset_moves(case, system);
    for (k, m) in moves.iter().enumerate() {
        let b = &mut system.bodies[k];
        if let Some(m) = m {
            b.pose = Pose {
                r: m.point(&b.pose.r),
                q: m.q * b.pose.q,
            };
        }
        b.twist = starts[k].1;
    }
    carry_joined(system, &moves);
    Ok(())
}

/// The bodies' `initial_offset`s as moves from their current poses (the rotation about
/// `initial_rotation_point`, moved with the body from its reference); None for no offset.
fn offset_moves(case: &LoadedCase, system: &System) -> Vec<Option<RigidMove>> {
    case.case
        .bodies
        .iter()
        .zip(&system.bodies)
        .map(|(spec, b)| {
            let off = spec
                .initial_offset
                .filter(|o| o.iter().any(|&v| v != 0.0))?;
            if b.fixed {
                return None;
            }
            let q = from_cardan_xyz([off[3], off[4], off[5]]);
            let p = spec
                .initial_rotation_point
                .map(Vector3::from)
                .unwrap_or(b.equilibrium)
                + (b.pose.r - b.equilibrium);
            Some(RigidMove {
                q,
                pivot: p,
                shift: Vector3::new(off[0], off[1], off[2]),
            })
        })
        .collect()
}

/// At the build, with the offset bodies already placed: what their offsets would tear off moves
/// rigidly with them ([`carry_joined`]).
fn carry_initial_offsets(case: &LoadedCase, system: &mut System) {
    let reference: Vec<Pose> = system
        .bodies
        .iter()
        .map(|b| Pose {
            r: b.equilibrium,
            q: nalgebra::UnitQuaternion::identity(),
        })
        .collect();
    let placed: Vec<Pose> = system.bodies.iter().map(|b| b.pose).collect();
    for (b, p) in system.bodies.iter_mut().zip(&reference) {
        b.pose = *p;
    }
    let moves = offset_moves(case, system);
    for (b, p) in system.bodies.iter_mut().zip(&placed) {
        b.pose = *p;
    }
    carry_joined(system, &moves);
}

/// A rigid displacement: x ↦ pivot + q (x − pivot) + shift.
#[derive(Clone, Copy, Debug)]
struct RigidMove {
    q: nalgebra::UnitQuaternion<f64>,
    pivot: Vector3<f64>,
    shift: Vector3<f64>,
}

impl RigidMove {
    fn point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.pivot + self.q * (x - self.pivot) + self.shift
    }
}

/// Carries along, rigidly, what the offsets would tear off: while a joint between a moved item
/// (a body with its own `moves` entry, or one carried) and an unmoved free body or beam is
/// violated (by more than 1e-9), the unmoved side gets the moved side's move (a turbine's tower
/// welded to an offset platform, its nacelle, its rotor on the shaft). A joint the offset does
/// not violate carries nothing (a float moved along its prismatic joint with a spar).
fn carry_joined(system: &mut System, moves: &[Option<RigidMove>]) {
    use crate::mbd::Attachment;
    if moves.iter().all(Option::is_none) {
        return;
    }
    let nb = system.bodies.len();
    // per item (bodies, then beams): its move, if moved
    let mut moved: Vec<Option<RigidMove>> = moves.to_vec();
    moved.resize(nb + system.beams.len(), None);
    loop {
        let violations = system.joint_violations();
        let item = |a: &Attachment, bodies: &[RigidBody]| match a {
            Attachment::Body { body, .. }
                if !bodies[*body].fixed && bodies[*body].prescribed.is_none() =>
            {
                Some(*body)
            }
            Attachment::BeamNode { beam, .. } => Some(nb + *beam),
            _ => None,
        };
        let mut carry = Vec::new();
        for (j, (_, phi)) in system.joints.iter().zip(&violations) {
            if *phi <= 1e-9 {
                continue;
            }
            if let (Some(a), Some(b)) = (item(&j.a, &system.bodies), item(&j.b, &system.bodies)) {
                match (moved[a], moved[b]) {
                    (Some(m), None) => carry.push((b, m)),
                    (None, Some(m)) => carry.push((a, m)),
                    _ => {}
                }
            }
        }
        if carry.is_empty() {
            return;
        }
        for (i, m) in carry {
            if moved[i].is_some() {
                continue;
            }
            moved[i] = Some(m);
            if i < nb {
                let b = &mut system.bodies[i];
                b.pose = Pose {
                    r: m.point(&b.pose.r),
                    q: m.q * b.pose.q,
                };
            } else {
                system.beams[i - nb].place_rigidly(|x| m.point(x), m.q);
            }
        }
    }
}

impl Built {
    /// The number of the case's own joints; the lines' end pins follow them (two per line, end
    /// A first), then the beams' welds.
    pub fn n_user_joints(&self) -> usize {
        self.n_user_joints
    }

    /// The output row of the current state.
    pub fn row(&self, out: &mut Vec<f64>) {
        let sys = &self.system;
        out.clear();
        out.push(sys.t);
        for i in 0..sys.bodies.len() {
            out.extend_from_slice(&sys.body_coordinates(i));
        }
        for b in &sys.bodies {
            out.extend_from_slice(&b.twist.to_array());
        }
        for l in &sys.loads {
            l.write(out);
        }
        for j in 0..self.n_user_joints {
            out.extend_from_slice(&sys.joint_reaction(j));
        }
        for k in 0..sys.cables.len() {
            for end in 0..2 {
                let f = sys.joint_force_on_a(self.n_user_joints + 2 * k + end);
                out.push((f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt());
            }
        }
        for (b, welds) in sys.beams.iter().zip(&self.beam_welds) {
            for (end, weld) in welds.iter().enumerate() {
                let top = end == 1;
                match weld {
                    // welded: what the beam applies to its holder, the weld's reaction on the
                    // end node reversed (with the node's own weight and inertia), in the end
                    // element's frame
                    Some(j) => {
                        let w = sys.joint_wrench_on_a(*j);
                        let e = b.element_frame(if top { b.elements.len() - 1 } else { 0 });
                        let f = e.transpose() * -Vector3::new(w[0], w[1], w[2]);
                        let m = e.transpose() * -Vector3::new(w[3], w[4], w[5]);
                        out.extend_from_slice(&[f.x, f.y, f.z, m.x, m.y, m.z]);
                    }
                    None => out.extend_from_slice(&b.end_section_loads(top)),
                }
            }
        }
        out.push(
            sys.load::<HydroLoad>()
                .map(|h| h.elevation())
                .unwrap_or(0.0),
        );
    }

    /// Appends the field values of the current state ([`Built::fields`]): per line the node
    /// positions (x, y, z per node) and each element's axial force at its middle.
    pub fn field_values(&self, out: &mut Vec<f64>) {
        for cb in &self.system.cables {
            for i in 0..cb.n_nodes() {
                out.extend_from_slice(&cb.node_position(i));
            }
            for e in 0..cb.n_elements() {
                out.push(cb.tension(e, 0.5));
            }
        }
    }

    /// Integrates the whole case, calling `sink` with every `every`-th row (and the first).
    pub fn integrate(
        &mut self,
        every: usize,
        sink: impl FnMut(&[f64], f64) -> Result<(), String>,
    ) -> Result<usize, String> {
        self.integrate_with(every, false, sink)
    }

    /// [`Built::integrate`]; with `fields`, each row carries the field values after the columns
    /// ([`Built::field_values`]).
    pub fn integrate_with(
        &mut self,
        every: usize,
        fields: bool,
        mut sink: impl FnMut(&[f64], f64) -> Result<(), String>,
    ) -> Result<usize, String> {
        let steps = (self.duration / self.dt).round().max(1.0) as usize;
        let mut row = Vec::with_capacity(self.columns.len());
        self.system.initialize(0.0)?;
        self.row(&mut row);
        if fields {
            self.field_values(&mut row);
        }
        sink(&row, 0.0)?;
        let mut iters = 0;
        for k in 0..steps {
            self.system.commit_hydro(self.dt)?;
            let rep = self.system.step(self.dt)?;
            iters += rep.iterations;
            if (k + 1) % every.max(1) == 0 || k + 1 == steps {
                self.row(&mut row);
                if fields {
                    self.field_values(&mut row);
                }
                sink(&row, self.system.t)?;
            }
        }
        Ok(iters)
    }
}

/// What `<case>_spectra.png` is drawn from ([`crate::spectra`]).
struct SpectraColumns {
    /// (column index, scale) of η and the first hydro body's x, z, ry (ry in degrees).
    columns: Vec<(usize, f64)>,
    names: Vec<String>,
    /// The rows' spacing (s): dt × `[output] every`.
    dt: f64,
    density: hydrofmu::waves::SpectrumDensity,
    options: crate::spectra::SpectraOptions,
}

/// For an irregular sea with plots on: the columns of the spectra plot, and the start of the
/// record it uses: max(ramp, 10 % of the duration).
fn spectra_columns(case: &LoadedCase, columns: &[String]) -> Option<SpectraColumns> {
    let c = &case.case;
    let w = &c.waves;
    if !c.output.plot || w.kind != WaveKind::Irregular {
        return None;
    }
    let spectrum = match w.spectrum.unwrap_or(SpectrumName::PM) {
        SpectrumName::PM => Spectrum::PiersonMoskowitz,
        SpectrumName::JONSWAP => Spectrum::Jonswap {
            gamma: w.gamma.unwrap_or(hydrofmu::waves::DEFAULT_JONSWAP_GAMMA),
        },
    };
    let density =
        hydrofmu::waves::SpectrumDensity::new(spectrum, w.hs.unwrap_or(0.0), w.tp.unwrap_or(0.0))
            .ok()?;
    let mut picked = Vec::new();
    let mut names = Vec::new();
    let mut add = |name: &str, label: String, scale: f64| {
        if let Some(i) = columns.iter().position(|c| c == name) {
            picked.push((i, scale));
            names.push(label);
        }
    };
    add("eta", "eta (m)".into(), 1.0);
    if let Some(b) = c.bodies.iter().find(|b| b.bem_body.is_some()) {
        add(&format!("{}.x", b.name), format!("{}.x (m)", b.name), 1.0);
        add(&format!("{}.z", b.name), format!("{}.z (m)", b.name), 1.0);
        add(
            &format!("{}.ry", b.name),
            format!("{}.ry (deg)", b.name),
            180.0 / std::f64::consts::PI,
        );
    }
    if picked.is_empty() {
        return None;
    }
    let skip = w.ramp.unwrap_or(0.0).max(0.1 * c.simulation.duration);
    Some(SpectraColumns {
        columns: picked,
        names,
        dt: c.simulation.dt * c.output.every as f64,
        density,
        options: crate::spectra::SpectraOptions {
            skip,
            ..Default::default()
        },
    })
}

/// Runs a case in memory (for tests and scripts); every row is kept.
pub fn run_in_memory(case: &LoadedCase) -> Result<Recording, String> {
    // one folder per call: runs in parallel threads keep their files (an FMU, a controller's
    // input copy) apart
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = std::env::temp_dir().join(format!("hydrofmu-run-{}-{n}", std::process::id()));
    let result = (|| {
        let mut built = build(case, &tmp)?;
        let mut rows = Vec::new();
        let every = case.case.output.every;
        let iters = built.integrate(every, |r, _| {
            rows.push(r.to_vec());
            Ok(())
        })?;
        Ok(Recording {
            columns: built.columns.clone(),
            rows,
            newton_iterations: iters,
            warnings: built.warnings.clone(),
        })
    })();
    // the FMU, the controller's files: gone with the run (`built` dropped above)
    let _ = std::fs::remove_dir_all(&tmp);
    result
}

/// Runs a case and writes `out_dir/<case>.csv`, `.h5` and `.png` (and `<case>_lines.png`, the
/// line tensions, when it has lines).
pub fn run_case(case: &LoadedCase, out_dir: &Path, quiet: bool) -> Result<RunSummary, String> {
    let start = Instant::now();
    let mut built = build(case, out_dir)?;
    let setup = start.elapsed().as_secs_f64();
    let plot_columns = if case.case.output.plot {
        built.plot_columns.clone()
    } else {
        Vec::new()
    };
    // the files are opened on the writer thread while the first steps run; the plot is drawn
    // here, on this thread, after the last step while the writer completes the files
    let mut out = crate::output_thread::ThreadedOutput::create_with_fields(
        out_dir,
        &case.name,
        built.columns.clone(),
        &case.text,
        Vec::new(),
        built.fields.clone(),
        case.case.output.fields_every,
    )?;
    let mut decimator =
        crate::output::Decimator::new(plot_columns.len(), crate::output::PLOT_MAX_POINTS / 2);
    // with lines, a second plot of their end tensions (kN): `<case>_lines.png`
    let tension_columns: Vec<usize> = if case.case.output.plot {
        (0..built.columns.len())
            .filter(|&i| {
                built.columns[i].ends_with(".tension_a") || built.columns[i].ends_with(".tension_b")
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut tensions =
        crate::output::Decimator::new(tension_columns.len(), crate::output::PLOT_MAX_POINTS / 2);
    // an irregular sea: every row of η and the first hydro body's surge, heave and pitch for
    // `<case>_spectra.png`
    let spectra = spectra_columns(case, &built.columns);
    let mut spectra_rows: Vec<Vec<f64>> =
        vec![Vec::new(); spectra.as_ref().map_or(0, |s| s.columns.len())];
    let mut progress = crate::progress::Progress::new(built.duration, quiet);
    let every = case.case.output.every;
    let with_fields = !built.fields.is_empty();
    let iters = built.integrate_with(every, with_fields, |r, t| {
        progress.update(t);
        if !plot_columns.is_empty() {
            decimator.push(r[0], plot_columns.iter().map(|&c| r[c]));
        }
        if !tension_columns.is_empty() {
            tensions.push(r[0], tension_columns.iter().map(|&c| 1e-3 * r[c]));
        }
        if let Some(s) = &spectra {
            if r[0] >= s.options.skip {
                for (v, &(c, scale)) in spectra_rows.iter_mut().zip(&s.columns) {
                    v.push(scale * r[c]);
                }
            }
        }
        out.write_row(r)
    })?;
    progress.finish();
    let integrated = start.elapsed().as_secs_f64();
    let closing = out.close()?;
    let png_path = out_dir.join(format!("{}.png", case.name));
    let png = if plot_columns.is_empty() {
        None
    } else {
        let (t, vals) = decimator.points();
        let series: Vec<(String, Vec<f64>)> = plot_columns
            .iter()
            .zip(vals)
            .map(|(&c, v)| (built.columns[c].clone(), v))
            .collect();
        let bytes = crate::plot::png_bytes(
            &case.name,
            &format!("{} (s)", built.columns[0]),
            &t,
            &series,
        )
        .map_err(|e| format!("{}: {e}", png_path.display()))?;
        Some(bytes)
    };
    let lines_png_path = out_dir.join(format!("{}_lines.png", case.name));
    let lines_png = if tension_columns.is_empty() {
        None
    } else {
        let (t, vals) = tensions.points();
        let series: Vec<(String, Vec<f64>)> = tension_columns
            .iter()
            .zip(vals)
            .map(|(&c, v)| (format!("{} (kN)", built.columns[c]), v))
            .collect();
        Some(
            crate::plot::png_bytes(
                &format!("{}: line tensions", case.name),
                &format!("{} (s)", built.columns[0]),
                &t,
                &series,
            )
            .map_err(|e| format!("{}: {e}", lines_png_path.display()))?,
        )
    };
    let spectra_png_path = out_dir.join(format!("{}_spectra.png", case.name));
    let spectra_png = match &spectra {
        Some(s) if spectra_rows.first().is_some_and(|v| v.len() >= 512) => {
            let series: Vec<(String, Vec<f64>)> =
                s.names.iter().cloned().zip(spectra_rows).collect();
            let target = |f: f64| {
                2.0 * std::f64::consts::PI * s.density.density(2.0 * std::f64::consts::PI * f)
            };
            Some(
                crate::spectra::spectra_png(
                    &format!("{}: spectra after {:.0} s", case.name, s.options.skip),
                    s.dt,
                    &series,
                    Some(&target),
                    &s.options,
                )
                .map_err(|e| format!("{}: {e}", spectra_png_path.display()))?,
            )
        }
        _ => None,
    };
    let summary = closing.join()?;
    // written once the writer has replaced the previous results (it renames an old PNG aside)
    if let Some(bytes) = &png {
        std::fs::write(&png_path, bytes)
            .map_err(|e| format!("{}: cannot write the plot: {e}", png_path.display()))?;
    }
    if let Some(bytes) = &lines_png {
        std::fs::write(&lines_png_path, bytes)
            .map_err(|e| format!("{}: cannot write the plot: {e}", lines_png_path.display()))?;
    }
    if let Some(bytes) = &spectra_png {
        std::fs::write(&spectra_png_path, bytes)
            .map_err(|e| format!("{}: cannot write the plot: {e}", spectra_png_path.display()))?;
    }
    let wall = start.elapsed().as_secs_f64();
    let steps = (built.duration / built.dt).round().max(1.0) as usize;
    Ok(RunSummary {
        steps,
        newton_iterations: iters,
        wall_seconds: wall,
        setup_seconds: setup,
        integration_seconds: integrated - setup,
        completion_seconds: wall - integrated,
        profile: built.system.profile,
        csv: out_dir.join(format!("{}.csv", case.name)),
        h5: out_dir.join(format!("{}.h5", case.name)),
        png: png.map(|_| png_path.clone()),
        lines_png: lines_png.map(|_| lines_png_path.clone()),
        spectra_png: spectra_png.map(|_| spectra_png_path.clone()),
        warnings: built
            .warnings
            .iter()
            .chain(&summary.warnings)
            .cloned()
            .collect(),
    })
}
