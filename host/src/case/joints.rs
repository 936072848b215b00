//! `[[joints]]`: kinematic joints between two bodies or a body and the ground.

use serde::Deserialize;

use super::checks::{axis3, body_pair, finite3, Names};
use super::Case;

/// `[[joints]] type`: which relative motions the joint allows.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// "fixed": no relative motion (a weld).
    Fixed,
    /// "revolute": rotation about `axis` only.
    Revolute,
    /// "prismatic": translation along `axis` only.
    Prismatic,
    /// "spherical": rotation about the point only (a ball joint).
    Spherical,
    /// "planar": motion in the plane normal to `axis` (translations in it, rotation about it).
    Planar,
}

/// `[[joints]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name for the reaction-force columns. Default `joint<k>` (1-based).
    pub name: Option<String>,
    /// `type`: "fixed", "revolute", "prismatic", "spherical" or "planar"; required.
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

/// Checks `[[joints]]`: names unique (with the bodies' and PTOs'); body1/body2 are body names or
/// "ground", not both ground, not the same body; revolute, prismatic and planar need a non-zero
/// `axis`.
pub(super) fn check(c: &Case, names: &mut Names) -> Result<(), String> {
    for (k, j) in c.joints.iter().enumerate() {
        let sec = format!("[[joints]] #{}", k + 1);
        let name = j.name.clone().unwrap_or_else(|| format!("joint{}", k + 1));
        if name.trim().is_empty() || name.contains([',', '"', '\n', '\r']) {
            return Err(format!(
                "{sec}: name = {name:?} must be non-empty without commas, quotes or line breaks"
            ));
        }
        names.claim(&name, format!("{sec} \"{name}\""))?;
        body_pair(c, names, &sec, &j.body1, &j.body2)?;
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
    Ok(())
}
