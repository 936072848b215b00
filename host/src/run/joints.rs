//! The case's `[[joints]]` as kinematic joints between its rigid bodies or the ground.

use super::err;
use crate::case::{JointKind, LoadedCase};
use crate::mbd::{Joint, JointType, RigidBody};
use nalgebra::Vector3;

/// The 0-based body called `name`, `None` for "ground"; `what` names the key for the error.
pub(super) fn find_body(
    case: &LoadedCase,
    name: &str,
    what: &str,
) -> Result<Option<usize>, String> {
    let c = &case.case;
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
}

/// The joints of `[[joints]]` in file order, at the bodies' equilibrium poses.
pub(super) fn build_joints(case: &LoadedCase, bodies: &[RigidBody]) -> Result<Vec<Joint>, String> {
    let c = &case.case;
    let find = |name: &str, what: &str| find_body(case, name, what);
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
    Ok(joints)
}
