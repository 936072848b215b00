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

use crate::case::{LoadedCase, SpectrumName, WaveKind};
use crate::coupling::load::HydroLoad;
use crate::coupling::HydroCoupling;
use crate::mbd::rotation::from_cardan_xyz;
use crate::mbd::{Joint, Load, Pose, Pto, PtoLoad, RigidBody, System, Twist};
use hydrofmu::waves::{Spectrum, WaveSpec};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub mod beams;
mod bodies;
mod columns;
pub mod external;
pub(crate) mod hydro;
mod joints;
pub mod lines;
mod ptos;
pub mod turbine;
mod water;

/// What a run produced.
#[derive(Clone, Debug, Default)]
pub struct RunSummary {
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Wall-clock time of the whole run (s).
    pub wall_seconds: f64,
    /// Phases of `wall_seconds`: reading the case's files and building the system; the time
    /// steps (the output thread writes alongside); completing the files after the last step.
    pub setup_seconds: f64,
    /// Wall-clock time of the time steps (s).
    pub integration_seconds: f64,
    /// Wall-clock time completing the files after the last step (s).
    pub completion_seconds: f64,
    /// The full solve's phases within the time steps ([`crate::mbd::system::Profile`]).
    pub profile: crate::mbd::system::Profile,
    /// `<case>.csv`: the output columns, one row per written step.
    pub csv: PathBuf,
    /// `<case>.h5`: the same columns and the lines' fields.
    pub h5: PathBuf,
    /// `<case>.png`: the plot of the main response, unless `[output] plot = false`.
    pub png: Option<PathBuf>,
    /// `<case>_lines.png`: the lines' end tensions, when the case has lines.
    pub lines_png: Option<PathBuf>,
    /// `<case>_spectra.png`: the response spectra of an irregular sea ([`crate::spectra`]).
    pub spectra_png: Option<PathBuf>,
    /// A resumed run: the simulated time it continued from ([`RunOptions::resume`]).
    pub resumed_from: Option<f64>,
    /// Warnings of the set-up and the run (also printed).
    pub warnings: Vec<String>,
}

/// A recorded run in memory (tests).
#[derive(Clone, Debug, Default)]
pub struct Recording {
    /// The column names (module docs).
    pub columns: Vec<String>,
    /// One row per step (with `time` first).
    pub rows: Vec<Vec<f64>>,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Warnings of the set-up and the run.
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
    /// The multibody system, at its initial state.
    pub system: System,
    /// The output column names (module docs).
    pub columns: Vec<String>,
    /// Indices into `columns` of the plotted responses.
    pub plot_columns: Vec<usize>,
    /// Warnings of the set-up.
    pub warnings: Vec<String>,
    /// `[simulation] duration` (s).
    pub duration: f64,
    /// `[simulation] dt` (s).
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

/// The wave description of `[waves]` (the elevation file read for `type = "elevation"`).
pub(crate) fn wave_spec(case: &LoadedCase) -> Result<WaveSpec, String> {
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
    let (bem, hydro) = hydro::build_hydro(case, out_dir, &mut warnings)?;
    let env = c.environment.clone().unwrap_or_default();
    let gravity = env
        .gravity
        .or(c.simulation.gravity)
        .or(bem.as_ref().map(|b| b.g))
        .unwrap_or(9.81);

    // --- bodies
    let (mut bodies, bem_map) = bodies::build_bodies(case, bem.as_ref())?;
    // the turbine first: rigid blades change the rotor body's mass and CG
    let mut turbine_parts = turbine::build_turbine(case, &mut bodies, c.beams.len(), out_dir)?;

    // --- joints
    let mut joints = joints::build_joints(case, &bodies)?;

    // --- PTOs
    let ptos = ptos::build_ptos(case, &bodies)?;

    // --- a turbine's rotor: its shaft joint after the user's, its load after the PTOs, its
    // flexible blades after the case's beams
    joints.extend(turbine_parts.as_mut().map(|t| t.shaft.clone()));

    let (loads, blades, pitch_bearings, turbine_hub) =
        assemble_loads(hydro, &bem_map, &bodies, ptos, turbine_parts);
    let mut loads = loads;

    // --- mooring lines: cables, their end pins and loads (after the user's joints and loads)
    let n_user_joints = joints.len();
    let (water, depth, rho) = water::build_water(case, &env, bem.as_ref(), gravity)?;
    let built_lines = water::build_lines_in(case, &env, &bodies, &water, (depth, rho, gravity))?;
    joints.extend(built_lines.joints);
    loads.extend(built_lines.loads);
    let cables = built_lines.cables;
    let line_names = built_lines.names;
    let placements = built_lines.placements;

    // --- columns
    let mut columns =
        columns::state_columns(&bodies, &loads, &joints[..n_user_joints], &line_names);
    let parts = (&mut joints, &mut loads, &mut columns);
    let (beams, beam_welds, blade_range) =
        attach_beams(case, &bodies, &water, (blades, pitch_bearings), parts);
    columns.push("eta".into());
    let fields = columns::line_fields(&cables);
    let plot_columns = columns::plot_columns(case, &columns);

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
    settle(case, &mut system, &placements)?;
    check_checkpoints(case, &mut system)?;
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

/// The loads: the hydrodynamics, then the PTOs, then the turbine (the bodies' linear springs
/// are added first by System::new); and the turbine's flexible blades, pitch bearings and hub.
#[allow(clippy::type_complexity)]
// reason: one tuple of what the turbine hands on, taken apart at once by the caller
fn assemble_loads(
    hydro: Option<Box<dyn HydroCoupling>>,
    bem_map: &[usize],
    bodies: &[RigidBody],
    ptos: Vec<Pto>,
    turbine_parts: Option<turbine::Turbine>,
) -> (
    Vec<Box<dyn Load>>,
    Vec<crate::fea::Beam>,
    Vec<Joint>,
    Option<usize>,
) {
    let mut loads: Vec<Box<dyn Load>> = Vec::new();
    if let Some(h) = hydro {
        let names = bem_map.iter().map(|&sb| bodies[sb].name.clone()).collect();
        loads.push(Box::new(HydroLoad::new(h, bem_map.to_vec(), names)));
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
    (loads, blades, pitch_bearings, turbine_hub)
}

/// Beams: their meshes and end welds after the lines' joints, their loads in the water, the
/// turbine's flexible blades (`blades`: beams and pitch bearings) after them, and their end
/// columns. Returns the beams, per beam its weld joints, and the blades' range among the beams.
fn attach_beams(
    case: &LoadedCase,
    bodies: &[RigidBody],
    water: &Option<std::sync::Arc<crate::fea::Water>>,
    (blades, pitch_bearings): (Vec<crate::fea::Beam>, Vec<Joint>),
    (joints, loads, columns): (&mut Vec<Joint>, &mut Vec<Box<dyn Load>>, &mut Vec<String>),
) -> (
    Vec<crate::fea::Beam>,
    Vec<[Option<usize>; 2]>,
    std::ops::Range<usize>,
) {
    let (mut beams, mut beam_joints, mut welds) = beams::build_beams(case, bodies, 0);
    if let Some(water) = water {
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
    (beams, beam_welds, blade_range)
}

/// The initial poses must satisfy the joints; then the lines' static equilibrium (`[statics]`).
fn settle(
    case: &LoadedCase,
    system: &mut System,
    placements: &[lines::Placement],
) -> Result<(), String> {
    let c = &case.case;
    // The initial poses must satisfy the joints: the integrator keeps Φ = 0 from the start and
    // would otherwise jerk the bodies onto the constraint in its first step.
    for (name, phi) in system.joint_violations() {
        if phi > 1e-9 {
            return Err(err(
                case,
                format!(
                    "the initial offsets violate joint {name:?} by {phi:.3e} (m or rad): give \
                     each body an offset its joints \
                     allow (a rotation about a hinge needs `initial_rotation_point` = the hinge \
                      point)"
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
                equilibrium_then_offsets(case, system, &st)?;
                lines::reshape_lines(system, placements);
                system.solve_static(&opts).map_err(|e| {
                    err(
                        case,
                        format!("[statics]: the lines' static equilibrium at the offsets: {e}"),
                    )
                })?;
            }
        }
    }
    Ok(())
}

/// `[output] checkpoint_every`: refused at once for a case the checkpoint format does not cover
/// (lines, beams, a turbine, an imported FMU), not at the first checkpoint. The trial save
/// happens before the run starts, when it changes nothing (no factors kept, no recurrence run).
fn check_checkpoints(case: &LoadedCase, system: &mut System) -> Result<(), String> {
    let Some(s) = case.case.output.checkpoint_every else {
        return Ok(());
    };
    system
        .save_state(&mut crate::checkpoint::StateWriter::new())
        .map_err(|e| err(case, format!("[output] checkpoint_every = {s}: {e}")))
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

    /// A checkpoint of the run after `steps_done` completed steps ([`crate::checkpoint`],
    /// [`System::save_state`]): the run's step, duration and column count to check it against on
    /// restore, the steps done, then the system's state. Writing it drops the kept Newton
    /// factors and restarts the wave recurrence, as a restore does.
    pub fn save_checkpoint(&mut self, steps_done: u64) -> Result<Vec<u8>, String> {
        let mut w = crate::checkpoint::StateWriter::new();
        w.f64(self.dt);
        w.f64(self.duration);
        w.u64(self.columns.len() as u64);
        w.u64(steps_done);
        self.system.save_state(&mut w)?;
        Ok(w.finish())
    }

    /// Restores a checkpoint written by [`Built::save_checkpoint`] of the same case into this
    /// freshly built run (initialized here at t = 0 first, as a run starts); returns the steps
    /// done. A checkpoint of another case (step, duration, columns, bodies or sizes) is refused.
    pub fn restore_checkpoint(&mut self, bytes: &[u8]) -> Result<u64, String> {
        let mut r = crate::checkpoint::StateReader::new(bytes)?;
        let (dt, duration) = (r.f64("time step")?, r.f64("duration")?);
        let columns = r.u64("column count")?;
        if dt.to_bits() != self.dt.to_bits()
            || duration.to_bits() != self.duration.to_bits()
            || columns != self.columns.len() as u64
        {
            return Err(format!(
                "checkpoint: written by a run of dt = {dt} s, duration = {duration} s and {columns} \
                 columns; this case has dt = {} s, duration = {} s and {} columns",
                self.dt,
                self.duration,
                self.columns.len()
            ));
        }
        let steps_done = r.u64("steps done")?;
        self.system.initialize(0.0)?;
        self.system.restore_state(&mut r)?;
        r.finish()?;
        Ok(steps_done)
    }

    /// [`Built::integrate`]; with `fields`, each row carries the field values after the columns
    /// ([`Built::field_values`]).
    pub fn integrate_with(
        &mut self,
        every: usize,
        fields: bool,
        mut sink: impl FnMut(&[f64], f64) -> Result<(), String>,
    ) -> Result<usize, String> {
        let plan = Plan {
            every,
            fields,
            checkpoint_steps: None,
            resume_at: None,
        };
        self.integrate_plan(&plan, |ev| match ev {
            RunEvent::Row(r, t) => sink(r, t),
            RunEvent::Checkpoint { .. } => Ok(()),
        })
    }

    /// Integrates as `plan` says, handing `sink` each output row and checkpoint. From t = 0 (the
    /// first row written first) or, with `plan.resume_at = (steps, rows)`, from the state a
    /// [`Built::restore_checkpoint`] put in place after that many steps and rows. A checkpoint
    /// follows every `checkpoint_steps`-th step (after that step's row), except the last step.
    pub fn integrate_plan(
        &mut self,
        plan: &Plan,
        mut sink: impl FnMut(RunEvent) -> Result<(), String>,
    ) -> Result<usize, String> {
        let steps = (self.duration / self.dt).round().max(1.0) as u64;
        let every = plan.every.max(1) as u64;
        let mut row = Vec::with_capacity(self.columns.len());
        let (start, mut rows) = match plan.resume_at {
            Some(at) => at,
            None => {
                self.system.initialize(0.0)?;
                self.full_row(plan.fields, &mut row);
                sink(RunEvent::Row(&row, 0.0))?;
                (0, 1)
            }
        };
        let mut iters = 0;
        for k in start..steps {
            // SIGINT / SIGTERM (`hydrofmu run`): stop here, the rows so far are kept
            if let Some(sig) = crate::interrupt::requested() {
                return Err(crate::interrupt::stop_message(sig, self.system.t));
            }
            self.system.commit_hydro(self.dt)?;
            let rep = self.system.step(self.dt)?;
            iters += rep.iterations;
            if (k + 1) % every == 0 || k + 1 == steps {
                self.full_row(plan.fields, &mut row);
                sink(RunEvent::Row(&row, self.system.t))?;
                rows += 1;
            }
            if plan
                .checkpoint_steps
                .is_some_and(|n| (k + 1) % n.max(1) == 0 && k + 1 < steps)
            {
                let bytes = self.save_checkpoint(k + 1)?;
                sink(RunEvent::Checkpoint {
                    t: self.system.t,
                    rows,
                    bytes,
                })?;
            }
        }
        Ok(iters)
    }

    /// The output row of the current state, with the field values when `fields`.
    fn full_row(&self, fields: bool, row: &mut Vec<f64>) {
        self.row(row);
        if fields {
            self.field_values(row);
        }
    }
}

/// How [`Built::integrate_plan`] runs.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// Write every n-th step's row (and the first and last).
    pub every: usize,
    /// Rows carry the field values after the columns ([`Built::field_values`]).
    pub fields: bool,
    /// A checkpoint after every n-th step (`[output] checkpoint_every` in steps).
    pub checkpoint_steps: Option<u64>,
    /// Continue a restored run: (steps done, output rows written).
    pub resume_at: Option<(u64, u64)>,
}

/// What [`Built::integrate_plan`] hands its sink.
#[derive(Debug)]
pub enum RunEvent<'a> {
    /// An output row and its time.
    Row(&'a [f64], f64),
    /// A checkpoint ([`Built::save_checkpoint`]) at time `t`, after `rows` output rows.
    Checkpoint {
        /// The simulated time of the checkpoint.
        t: f64,
        /// The output rows written before it.
        rows: u64,
        /// The solver state.
        bytes: Vec<u8>,
    },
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
        // a Recording has no profile: the steps read no clock
        built.system.set_phase_timing(false);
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

/// What the run's plots are drawn from, fed row by row on the integrator's thread: the main
/// plot's columns (decimated), the lines' end tensions in kN (decimated, `<case>_lines.png`),
/// and, in an irregular sea, every row of η and the first hydro body's surge, heave and pitch
/// after the spectra's skip (`<case>_spectra.png`). Empty when `[output] plot = false`.
struct PlotFeeds {
    plot_columns: Vec<usize>,
    decimator: crate::output::Decimator,
    tension_columns: Vec<usize>,
    tensions: crate::output::Decimator,
    spectra: Option<SpectraColumns>,
    spectra_rows: Vec<Vec<f64>>,
}

impl PlotFeeds {
    fn new(case: &LoadedCase, built: &Built) -> PlotFeeds {
        let plot_columns = if case.case.output.plot {
            built.plot_columns.clone()
        } else {
            Vec::new()
        };
        let decimator =
            crate::output::Decimator::new(plot_columns.len(), crate::output::PLOT_MAX_POINTS / 2);
        // with lines, a second plot of their end tensions (kN): `<case>_lines.png`
        let tension_columns: Vec<usize> = if case.case.output.plot {
            (0..built.columns.len())
                .filter(|&i| {
                    built.columns[i].ends_with(".tension_a")
                        || built.columns[i].ends_with(".tension_b")
                })
                .collect()
        } else {
            Vec::new()
        };
        let tensions = crate::output::Decimator::new(
            tension_columns.len(),
            crate::output::PLOT_MAX_POINTS / 2,
        );
        // an irregular sea: every row of η and the first hydro body's surge, heave and pitch for
        // `<case>_spectra.png`
        let spectra = spectra_columns(case, &built.columns);
        let spectra_rows: Vec<Vec<f64>> =
            vec![Vec::new(); spectra.as_ref().map_or(0, |s| s.columns.len())];
        PlotFeeds {
            plot_columns,
            decimator,
            tension_columns,
            tensions,
            spectra,
            spectra_rows,
        }
    }

    /// Feeds one output row (r[0] is the time).
    fn push(&mut self, r: &[f64]) {
        if !self.plot_columns.is_empty() {
            self.decimator
                .push(r[0], self.plot_columns.iter().map(|&c| r[c]));
        }
        if !self.tension_columns.is_empty() {
            self.tensions
                .push(r[0], self.tension_columns.iter().map(|&c| 1e-3 * r[c]));
        }
        if let Some(s) = &self.spectra {
            if r[0] >= s.options.skip {
                for (v, &(c, scale)) in self.spectra_rows.iter_mut().zip(&s.columns) {
                    v.push(scale * r[c]);
                }
            }
        }
    }
}

/// The run's PNG files: each path, with its bytes when that plot is drawn.
struct Pngs {
    main: (PathBuf, Option<Vec<u8>>),
    lines: (PathBuf, Option<Vec<u8>>),
    spectra: (PathBuf, Option<Vec<u8>>),
}

impl Pngs {
    /// Draws the plots (on the integrator's thread, while the writer completes the files).
    fn draw(
        case: &LoadedCase,
        columns: &[String],
        feeds: PlotFeeds,
        out_dir: &Path,
    ) -> Result<Pngs, String> {
        let png_path = out_dir.join(format!("{}.png", case.name));
        let png = main_plot(
            case,
            columns,
            &feeds.plot_columns,
            &feeds.decimator,
            &png_path,
        )?;
        let lines_png_path = out_dir.join(format!("{}_lines.png", case.name));
        let lines_png = lines_plot(
            case,
            columns,
            &feeds.tension_columns,
            &feeds.tensions,
            &lines_png_path,
        )?;
        let spectra_png_path = out_dir.join(format!("{}_spectra.png", case.name));
        let spectra_png = spectra_plot(
            case,
            feeds.spectra.as_ref(),
            feeds.spectra_rows,
            &spectra_png_path,
        )?;
        Ok(Pngs {
            main: (png_path, png),
            lines: (lines_png_path, lines_png),
            spectra: (spectra_png_path, spectra_png),
        })
    }

    /// Writes the drawn plots; called once the writer has replaced the previous results (it
    /// renames an old PNG aside). Each is written to a hidden `.<name>.part-<pid>` and renamed
    /// over its name, so a plot is never left half written; a lines or spectra plot of an
    /// earlier run of the same name that this run does not draw is removed (it would no longer
    /// match the results beside it).
    fn write(&self) -> Result<(), String> {
        for (path, bytes) in [&self.main, &self.lines, &self.spectra] {
            match bytes {
                Some(bytes) => write_atomically(path, bytes)
                    .map_err(|e| format!("{}: cannot write the plot: {e}", path.display()))?,
                None => match std::fs::remove_file(path) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        return Err(format!(
                            "{}: cannot remove the plot of an earlier run: {e}",
                            path.display()
                        ))
                    }
                    _ => {}
                },
            }
        }
        Ok(())
    }

    /// The path of a drawn plot.
    fn path(p: &(PathBuf, Option<Vec<u8>>)) -> Option<PathBuf> {
        p.1.as_ref().map(|_| p.0.clone())
    }
}

/// Writes `bytes` to the hidden `.<name>.part-<pid>` beside `path` and renames it over `path`
/// (the temporary file is removed if either step fails).
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let part = path.with_file_name(format!(".{name}.part-{}", std::process::id()));
    let done = std::fs::write(&part, bytes).and_then(|()| std::fs::rename(&part, path));
    if done.is_err() {
        let _ = std::fs::remove_file(&part);
    }
    done
}

/// Runs a case and writes `out_dir/<case>.csv`, `.h5` and `.png` (and `<case>_lines.png`, the
/// line tensions, when it has lines).
pub fn run_case(case: &LoadedCase, out_dir: &Path, quiet: bool) -> Result<RunSummary, String> {
    run_case_with(
        case,
        out_dir,
        &RunOptions {
            quiet,
            ..RunOptions::default()
        },
    )
}

/// How [`run_case_with`] runs.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// No progress bar.
    pub quiet: bool,
    /// Continue from `out_dir/<case>.checkpoint` ([`crate::resume`]) instead of from t = 0.
    pub resume: bool,
    /// Time the phases of the steps ([`RunSummary::profile`]'s durations,
    /// [`System::set_phase_timing`]); without it they stay zero and the steps read no clock.
    pub timings: bool,
}

/// A resumed run's start: the restored state's steps and rows, the rows to copy, and the
/// simulated time it continues from.
struct Resumed {
    at: (u64, u64),
    replay: crate::resume::Replay,
    t: f64,
}

/// [`run_case`], resumed from a checkpoint with `opts.resume` ([`crate::resume`]): the
/// checkpoint and its rows are read under the output lock, the rows copied to the new files and
/// the plots, and the solver continues from the checkpoint's state. With `[output]
/// checkpoint_every` a checkpoint follows every that many seconds of simulated time; a run that
/// ends normally deletes it, a new run deletes a stale one.
pub fn run_case_with(
    case: &LoadedCase,
    out_dir: &Path,
    opts: &RunOptions,
) -> Result<RunSummary, String> {
    let start = Instant::now();
    let mut built = build(case, out_dir)?;
    built.system.set_phase_timing(opts.timings);
    let setup = start.elapsed().as_secs_f64();
    let mut feeds = PlotFeeds::new(case, &built);
    let lock = crate::output::Output::lock(out_dir, &case.name)?;
    let ck_path = crate::resume::checkpoint_path(out_dir, &case.name);
    let resumed = if opts.resume {
        Some(resume_start(case, out_dir, &mut built)?)
    } else {
        // an earlier run's checkpoint and copied rows no longer match what this run writes
        crate::resume::remove_if_present(&ck_path)?;
        crate::resume::remove_if_present(&crate::resume::source_path(out_dir, &case.name))?;
        None
    };
    // the files are opened on the writer thread while the first steps run; the plot is drawn
    // here, on this thread, after the last step while the writer completes the files
    let mut out = start_output(case, out_dir, &built, lock, resumed.as_ref(), &mut feeds)?;
    let mut progress = crate::progress::Progress::new(built.duration, opts.quiet);
    let plan = Plan {
        every: case.case.output.every,
        fields: !built.fields.is_empty(),
        // `[output] checkpoint_every` in whole steps, at least one
        checkpoint_steps: case
            .case
            .output
            .checkpoint_every
            .map(|s| ((s / built.dt).round() as u64).max(1)),
        resume_at: resumed.as_ref().map(|r| r.at),
    };
    let resumed_from = resumed.map(|r| r.t);
    let integrated = built.integrate_plan(&plan, |ev| match ev {
        RunEvent::Row(r, t) => {
            progress.update(t);
            feeds.push(r);
            out.write_row(r)
        }
        RunEvent::Checkpoint { rows, bytes, .. } => {
            let contents = crate::resume::encode(&case.text, rows, &bytes);
            out.checkpoint(&ck_path, contents, rows as usize)
        }
    });
    let iters = match integrated {
        Ok(i) => i,
        // a run stopped early keeps every row it computed, marked incomplete (crate::output),
        // and its last checkpoint
        Err(e) => return Err(out.abandon(&e)),
    };
    progress.finish();
    let integrated = start.elapsed().as_secs_f64();
    let closing = out.close()?;
    let pngs = Pngs::draw(case, &built.columns, feeds, out_dir)?;
    let summary = closing.join()?;
    pngs.write()?;
    // the results stand complete: the checkpoint has nothing left to resume
    crate::resume::remove_if_present(&ck_path)?;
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
        png: Pngs::path(&pngs.main),
        lines_png: Pngs::path(&pngs.lines),
        spectra_png: Pngs::path(&pngs.spectra),
        resumed_from,
        warnings: built
            .warnings
            .iter()
            .chain(&summary.warnings)
            .cloned()
            .collect(),
    })
}

/// Starts the writer thread on the run's files (`lock` held) and, for a resumed run, hands it
/// and the plots the rows before the checkpoint.
fn start_output(
    case: &LoadedCase,
    out_dir: &Path,
    built: &Built,
    lock: crate::output_lock::OutputLock,
    resumed: Option<&Resumed>,
    feeds: &mut PlotFeeds,
) -> Result<crate::output_thread::ThreadedOutput, String> {
    let extras = crate::output_thread::Extras {
        plot_columns: Vec::new(),
        fields: built.fields.clone(),
        fields_every: case.case.output.fields_every,
        resume_source: resumed.map(|_| crate::resume::source_path(out_dir, &case.name)),
    };
    let mut out = crate::output_thread::ThreadedOutput::create_locked(
        lock,
        out_dir,
        &case.name,
        built.columns.clone(),
        &case.text,
        extras,
    )?;
    if let Some(r) = resumed {
        let copied = r.replay.for_each_row(|row| {
            feeds.push(row);
            out.write_row(row)
        });
        if let Err(e) = copied {
            return Err(out.abandon(&e));
        }
    }
    Ok(out)
}

/// Reads the checkpoint of a resumed run (the output lock held), restores it into `built` and
/// opens the rows to copy ([`crate::resume`]).
fn resume_start(case: &LoadedCase, out_dir: &Path, built: &mut Built) -> Result<Resumed, String> {
    let ck = crate::resume::read_checkpoint(out_dir, &case.name, &case.text)?;
    let replay =
        crate::resume::Replay::open(out_dir, &case.name, &built.columns, &case.text, ck.rows)?;
    let ck_path = crate::resume::checkpoint_path(out_dir, &case.name);
    let steps = built
        .restore_checkpoint(&ck.solver)
        .map_err(|e| format!("{}: {e}", ck_path.display()))?;
    Ok(Resumed {
        at: (steps, ck.rows),
        replay,
        t: built.system.t,
    })
}

/// The PNG of the main response (`<case>.png`), none without plot columns.
fn main_plot(
    case: &LoadedCase,
    columns: &[String],
    plot_columns: &[usize],
    decimator: &crate::output::Decimator,
    png_path: &Path,
) -> Result<Option<Vec<u8>>, String> {
    Ok(if plot_columns.is_empty() {
        None
    } else {
        let (t, vals) = decimator.points();
        let series: Vec<(String, Vec<f64>)> = plot_columns
            .iter()
            .zip(vals)
            .map(|(&c, v)| (columns[c].clone(), v))
            .collect();
        let bytes = crate::plot::png_bytes(&case.name, &format!("{} (s)", columns[0]), &t, &series)
            .map_err(|e| format!("{}: {e}", png_path.display()))?;
        Some(bytes)
    })
}

/// The PNG of the lines' end tensions (`<case>_lines.png`, kN), none without lines.
fn lines_plot(
    case: &LoadedCase,
    columns: &[String],
    tension_columns: &[usize],
    tensions: &crate::output::Decimator,
    lines_png_path: &Path,
) -> Result<Option<Vec<u8>>, String> {
    Ok(if tension_columns.is_empty() {
        None
    } else {
        let (t, vals) = tensions.points();
        let series: Vec<(String, Vec<f64>)> = tension_columns
            .iter()
            .zip(vals)
            .map(|(&c, v)| (format!("{} (kN)", columns[c]), v))
            .collect();
        Some(
            crate::plot::png_bytes(
                &format!("{}: line tensions", case.name),
                &format!("{} (s)", columns[0]),
                &t,
                &series,
            )
            .map_err(|e| format!("{}: {e}", lines_png_path.display()))?,
        )
    })
}

/// The PNG of the response spectra of an irregular sea (`<case>_spectra.png`), none without
/// enough rows (512).
fn spectra_plot(
    case: &LoadedCase,
    spectra: Option<&SpectraColumns>,
    spectra_rows: Vec<Vec<f64>>,
    spectra_png_path: &Path,
) -> Result<Option<Vec<u8>>, String> {
    Ok(match spectra {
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
    })
}
