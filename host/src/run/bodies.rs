//! The case's `[[bodies]]` as rigid bodies: mass properties, the BEM body each one carries,
//! initial pose and twist, extra linear matrices and imposed motions.

use super::err;
use crate::case::{BodySpec, LoadedCase};
use crate::mbd::rotation::from_cardan_xyz;
use crate::mbd::{Pose, RigidBody, Twist};
use hydrofmu::bem::BemData;
use nalgebra::{Matrix3, Vector3};

/// The rigid bodies of `[[bodies]]` in file order, and per BEM body (file order) the index of
/// the case body that carries it. `bem` is the coefficient file of `[hydro]`, if any.
pub(super) fn build_bodies(
    case: &LoadedCase,
    bem: Option<&BemData>,
) -> Result<(Vec<RigidBody>, Vec<usize>), String> {
    let c = &case.case;
    let n_bem = bem.map(|b| b.n_bodies()).unwrap_or(0);
    let mut bodies = Vec::new();
    let mut body_of_bem: Vec<Option<usize>> = vec![None; n_bem];
    for (k, b) in c.bodies.iter().enumerate() {
        let key = |f: &str| format!("[[bodies]] #{} ({}) `{f}`", k + 1, b.name);
        let bem_idx = bem_index(case, k, bem, &mut body_of_bem)?;
        let cg = body_cg(case, &key, b, bem, bem_idx)?;
        let (mass, inertia) = mass_and_inertia(case, &key, b, bem, bem_idx)?;
        bodies.push(rigid_body(b, mass, inertia, cg, bem_idx));
    }
    let mut bem_map = Vec::with_capacity(n_bem);
    for (i, s) in body_of_bem.iter().enumerate() {
        match s {
            Some(k) => bem_map.push(*k),
            None => {
                return Err(err(
                    case,
                    format!(
                    "the BEM file has {n_bem} bodies but none of [[bodies]] has bem_body = {}; \
                     add it (with fixed = true if it does not move)",
                    i + 1
                ),
                ))
            }
        }
    }
    Ok((bodies, bem_map))
}

/// The 0-based BEM body of case body `k` (`bem_body`, 1-based in the file), recorded in
/// `body_of_bem`; an index out of range or already taken is an error.
fn bem_index(
    case: &LoadedCase,
    k: usize,
    bem: Option<&BemData>,
    body_of_bem: &mut [Option<usize>],
) -> Result<Option<usize>, String> {
    let c = &case.case;
    let b = &c.bodies[k];
    let n_bem = body_of_bem.len();
    let key = |f: &str| format!("[[bodies]] #{} ({}) `{f}`", k + 1, b.name);
    Ok(match b.bem_body {
        Some(i) => {
            let data = bem
                .ok_or_else(|| err(case, format!("{} needs a [hydro] section", key("bem_body"))))?;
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
    })
}

/// The body's CG: its `cg`, which for a hydro body must be the BEM file's reference point, else
/// the file's.
fn body_cg(
    case: &LoadedCase,
    key: &dyn Fn(&str) -> String,
    b: &BodySpec,
    bem: Option<&BemData>,
    bem_idx: Option<usize>,
) -> Result<Vector3<f64>, String> {
    Ok(match (b.cg, bem_idx) {
        (Some(cg), Some(i)) => {
            let f = bem.unwrap().bodies[i].cg;
            if (0..3).any(|d| (cg[d] - f[d]).abs() > 1e-6) {
                return Err(err(
                    case,
                    format!(
                        "{} = {cg:?} differs from the BEM file's reference \
                 point {f:?} (the coefficients are about it)",
                        key("cg")
                    ),
                ));
            }
            Vector3::from(cg)
        }
        (Some(cg), None) => Vector3::from(cg),
        (None, Some(i)) => Vector3::from(bem.unwrap().bodies[i].cg),
        (None, None) => {
            return Err(err(
                case,
                format!("{} is required for a body without bem_body", key("cg")),
            ))
        }
    })
}

/// The body's mass (a number, or ρV of its BEM body for "equilibrium") and inertia; both
/// positive for a free body.
fn mass_and_inertia(
    case: &LoadedCase,
    key: &dyn Fn(&str) -> String,
    b: &BodySpec,
    bem: Option<&BemData>,
    bem_idx: Option<usize>,
) -> Result<(f64, Matrix3<f64>), String> {
    let mass = match &b.mass {
        Some(crate::case::Mass::Value(m)) => *m,
        // "equilibrium": ρV (validated: the body has bem_body)
        Some(crate::case::Mass::Equilibrium) => match (bem_idx, bem) {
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
        && !b.external_motion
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
    Ok((mass, inertia))
}

/// The rigid body of `b` with its initial pose (offset from the CG `cg`, rotated about
/// `initial_rotation_point`), twist, linear matrices and imposed motion.
fn rigid_body(
    b: &BodySpec,
    mass: f64,
    inertia: Matrix3<f64>,
    cg: Vector3<f64>,
    bem_idx: Option<usize>,
) -> RigidBody {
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
        body.prescribed = Some(crate::mbd::Prescribed::Harmonic(crate::mbd::Harmonic {
            offset: p.offset,
            amplitude: p.amplitude,
            period: p.period,
            phase: p.phase,
        }));
        body.follow(0.0);
        body.pose_n = body.pose;
    }
    if b.external_motion {
        // held at its initial pose and velocity until the outside code moves it
        // the orientation is the offset's Cardan angles whatever the rotation point
        let q0 = [
            pose.r.x - cg.x,
            pose.r.y - cg.y,
            pose.r.z - cg.z,
            off[3],
            off[4],
            off[5],
        ];
        body.prescribed = Some(crate::mbd::Prescribed::Track(crate::mbd::Track::hold(
            0.0,
            q0,
            twist.to_array(),
        )));
    }
    body
}
