//! The case's `[[ptos]]` as power take-offs: linear or rotational spring-dampers and force
//! tables between two bodies or a body and the ground.

use super::err;
use super::joints::find_body;
use crate::case::{LoadedCase, PtoKind};
use crate::mbd::{Pto, PtoLaw, RigidBody};
use nalgebra::Vector3;

/// The PTOs of `[[ptos]]` in file order, their attachment points relative to the bodies' CGs at
/// equilibrium.
pub(super) fn build_ptos(case: &LoadedCase, bodies: &[RigidBody]) -> Result<Vec<Pto>, String> {
    let c = &case.case;
    let find = |name: &str, what: &str| find_body(case, name, what);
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
    Ok(ptos)
}
