//! `hydrofmu static CASE.toml`: the moored equilibrium of a case on its own — the bodies free,
//! from their reference points, with the lines — and what a mooring engineer reads off it: each
//! body's equilibrium pose, each line's end tensions and fairlead force components, the 6 × 6
//! mooring stiffness of each moored body at that pose, and a picture of the line shapes (x–z).
//!
//! The mooring stiffness is the lines' part only (the hydrostatics are the BEM file's K_hs):
//! K_ij = −∂F_i/∂q_j of the lines' force and moment on the body about its CG, by central
//! differences of held static solves with the body displaced by ±[`STIFFNESS_STEP`] (m) in
//! translation and ±[`STIFFNESS_STEP`]/10 (rad) in rotation — MoorPy's and MAP's "linearized
//! mooring stiffness".

use crate::case::LoadedCase;
use crate::mbd::{StaticOptions, System};
use std::path::{Path, PathBuf};

/// Translation step of the stiffness differences (m); rotations use a tenth of it (rad).
pub const STIFFNESS_STEP: f64 = 0.01;

/// One line's end forces at the equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct LineEnds {
    /// Line name.
    pub name: String,
    /// Tension at end A (the anchor) (N).
    pub tension_a: f64,
    /// Tension at end B (the fairlead) (N).
    pub tension_b: f64,
    /// The line's force on its end-B attachment (N, world x, y, z): its pull on the fairlead.
    pub fairlead_force: [f64; 3],
}

/// What [`static_case`] found.
#[derive(Clone, Debug)]
pub struct StaticSummary {
    /// Per body: name, equilibrium (x, y, z, roll, pitch, yaw) of its CG and the displacement
    /// from its reference point.
    pub bodies: Vec<(String, [f64; 6], [f64; 6])>,
    /// Per line, its end forces.
    pub lines: Vec<LineEnds>,
    /// Per moored body: name and the 6 × 6 mooring stiffness (N/m, N/rad, N·m/m, N·m/rad).
    pub stiffness: Vec<(String, [[f64; 6]; 6])>,
    /// Newton iterations of the equilibrium.
    pub iterations: usize,
    /// The PNG of the line shapes.
    pub png: PathBuf,
}

/// The lines' force and moment on body `b` (about its CG): the sum of its pins' reactions on it.
fn line_force_on(sys: &System, b: usize) -> [f64; 6] {
    let mut f = [0.0; 6];
    for (j, joint) in sys.joints.iter().enumerate() {
        if joint.a.is_point_only() && joint.b.body() == Some(b) {
            let r = sys.joint_reaction(j);
            for d in 0..6 {
                f[d] += r[d];
            }
        }
    }
    f
}

/// One beam's node positions and rotations, as saved by [`Snapshot`].
type BeamNodes = (
    Vec<nalgebra::Vector3<f64>>,
    Vec<nalgebra::UnitQuaternion<f64>>,
);

/// Saves and restores the owners' static state around a perturbation.
struct Snapshot {
    poses: Vec<crate::mbd::Pose>,
    cables: Vec<Vec<f64>>,
    beams: Vec<BeamNodes>,
}

impl Snapshot {
    fn take(sys: &System) -> Snapshot {
        Snapshot {
            poses: sys.bodies.iter().map(|b| b.pose).collect(),
            cables: sys.cables.iter().map(|c| c.q.clone()).collect(),
            beams: sys
                .beams
                .iter()
                .map(|b| (b.x.clone(), b.rot.clone()))
                .collect(),
        }
    }
    fn restore(&self, sys: &mut System) {
        for (b, p) in sys.bodies.iter_mut().zip(&self.poses) {
            b.pose = *p;
        }
        for (c, q) in sys.cables.iter_mut().zip(&self.cables) {
            c.q.copy_from_slice(q);
        }
        for (b, (x, r)) in sys.beams.iter_mut().zip(&self.beams) {
            b.x.copy_from_slice(x);
            b.rot.copy_from_slice(r);
        }
    }
}

/// Solves the moored equilibrium of `case` (module docs) and draws the line shapes into
/// `out_dir/<case>_static.png`.
pub fn static_case(case: &LoadedCase, out_dir: &Path) -> Result<StaticSummary, String> {
    if case.case.lines.is_empty() {
        return Err(format!(
            "{}: the case has no [[lines]]: nothing to settle (hydrofmu static finds a moored \
             equilibrium)",
            case.path.display()
        ));
    }
    let mut built = crate::run::build(case, out_dir)?;
    let n_user = built.n_user_joints();
    let sys = &mut built.system;
    let st = case.case.statics.clone().unwrap_or_default();
    // from the reference points, bodies free
    for b in sys.bodies.iter_mut() {
        b.pose = crate::mbd::Pose {
            r: b.equilibrium,
            q: nalgebra::UnitQuaternion::identity(),
        };
        b.twist = Default::default();
    }
    let held = StaticOptions {
        tolerance: st.tolerance,
        max_iterations: st.max_iterations,
        hold_bodies: true,
    };
    let free = StaticOptions {
        hold_bodies: false,
        ..held
    };
    let err = |e: crate::mbd::SolverError| format!("{}: [statics]: {e}", case.path.display());
    sys.solve_static(&held).map_err(err)?;
    let report = sys.solve_static(&free).map_err(err)?;
    let bodies = body_positions(sys);
    let lines = line_ends(sys, n_user);
    let stiffness = mooring_stiffness(sys, &held, &err)?;
    let (xs, series) = line_shapes(sys);
    std::fs::create_dir_all(out_dir).map_err(|e| {
        format!(
            "{}: cannot create the output folder: {e}",
            out_dir.display()
        )
    })?;
    let png = out_dir.join(format!("{}_static.png", case.name));
    // the x axis sorted within each line already; lines are drawn as separate segments
    crate::plot::plot_png(
        &png,
        &format!("{}: static line shapes", case.name),
        "x (m)",
        &xs,
        &series,
    )?;
    Ok(StaticSummary {
        bodies,
        lines,
        stiffness,
        iterations: report.iterations,
        png,
    })
}

/// Per body: name, coordinates (x, y, z, roll, pitch, yaw) of its CG and the displacement from
/// its reference point ([`StaticSummary::bodies`]).
fn body_positions(sys: &System) -> Vec<(String, [f64; 6], [f64; 6])> {
    sys.bodies
        .iter()
        .map(|b| {
            let c = b.coordinates();
            let eq = b.equilibrium;
            (
                b.name.clone(),
                c,
                [c[0] - eq.x, c[1] - eq.y, c[2] - eq.z, c[3], c[4], c[5]],
            )
        })
        .collect()
}

/// Per line (the cables, pinned by the joints after the `n_user` of the case), its end forces.
fn line_ends(sys: &System, n_user: usize) -> Vec<LineEnds> {
    sys.cables
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let fa = sys.joint_force_on_a(n_user + 2 * k);
            let fb = sys.joint_force_on_a(n_user + 2 * k + 1);
            let norm = |f: [f64; 3]| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            // the pin holds the node with fb; the line pulls its attachment with the opposite
            LineEnds {
                name: c.name.clone(),
                tension_a: norm(fa),
                tension_b: norm(fb),
                fairlead_force: [-fb[0], -fb[1], -fb[2]],
            }
        })
        .collect()
}

/// Per moored body: name and its 6 × 6 mooring stiffness ([`StaticSummary::stiffness`]).
type Stiffness = Vec<(String, [[f64; 6]; 6])>;

/// The mooring stiffness of each body a line ends on, by central differences of the lines'
/// force ([`STIFFNESS_STEP`]) with the bodies held; the state is left at the held equilibrium.
fn mooring_stiffness(
    sys: &mut System,
    held: &StaticOptions,
    err: &impl Fn(crate::mbd::SolverError) -> String,
) -> Result<Stiffness, String> {
    // mooring stiffness of each body a line ends on
    let moored: Vec<usize> = (0..sys.bodies.len())
        .filter(|&b| {
            sys.joints
                .iter()
                .any(|j| j.a.is_point_only() && j.b.body() == Some(b))
                && !sys.bodies[b].fixed
        })
        .collect();
    let snap = Snapshot::take(sys);
    let mut stiffness = Vec::new();
    for &b in &moored {
        let mut k = [[0.0; 6]; 6];
        for d in 0..6 {
            let step = if d < 3 {
                STIFFNESS_STEP
            } else {
                STIFFNESS_STEP / 10.0
            };
            let mut f = [[0.0; 6]; 2];
            for (s, sign) in [(0, 1.0), (1, -1.0)] {
                snap.restore(sys);
                let mut inc = [0.0; 6];
                inc[d] = sign * step;
                let p = sys.bodies[b].pose;
                sys.bodies[b].pose = p.incremented(&inc);
                sys.solve_static(held).map_err(err)?;
                f[s] = line_force_on(sys, b);
            }
            for r in 0..6 {
                k[r][d] = -(f[0][r] - f[1][r]) / (2.0 * step);
            }
        }
        stiffness.push((sys.bodies[b].name.clone(), k));
    }
    snap.restore(sys);
    sys.solve_static(held).map_err(err)?;
    Ok(stiffness)
}

/// Plot series: (name, values), as [`crate::plot::plot_png`] takes them.
type Series = Vec<(String, Vec<f64>)>;

/// The line shapes, x–z, as one x column and a z series per line (NaN outside its stretch).
fn line_shapes(sys: &System) -> (Vec<f64>, Series) {
    // the line shapes, x–z: each line's own stretch of the x axis (NaN elsewhere)
    let mut xs = Vec::new();
    let mut series: Vec<(String, Vec<f64>)> = Vec::new();
    for c in sys.cables.iter() {
        let start = xs.len();
        for e in 0..c.n_elements() {
            for j in 0..10 {
                let (r, _, _) = c.point(e, j as f64 / 10.0);
                xs.push(r[0]);
            }
        }
        xs.push(c.node_position(c.n_nodes() - 1)[0]);
        let mut z = vec![f64::NAN; start];
        for e in 0..c.n_elements() {
            for j in 0..10 {
                z.push(c.point(e, j as f64 / 10.0).0[2]);
            }
        }
        z.push(c.node_position(c.n_nodes() - 1)[2]);
        series.push((c.name.clone(), z));
    }
    let n = xs.len();
    for (_, v) in series.iter_mut() {
        v.resize(n, f64::NAN);
    }
    (xs, series)
}
