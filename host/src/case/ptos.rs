//! `[[ptos]]`: power take-offs, linear or rotational spring-dampers and force tables.

use serde::Deserialize;

use super::checks::{axis3, body_pair, finite3, fmt3, increasing_table, non_negative, Names};
use super::Case;

/// `[[ptos]] type`: the PTO's force law.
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
    /// `type`: "linear", "rotational" or "table"; required.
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

/// Checks `[[ptos]]` (see the module doc of [`super`]).
pub(super) fn check(c: &Case, names: &mut Names) -> Result<(), String> {
    for (k, p) in c.ptos.iter().enumerate() {
        let sec = format!("[[ptos]] #{}", k + 1);
        let name = p.name.clone().unwrap_or_else(|| format!("pto{}", k + 1));
        if name.trim().is_empty() || name.contains([',', '"', '\n', '\r']) {
            return Err(format!(
                "{sec}: name = {name:?} must be non-empty without commas, quotes or line breaks"
            ));
        }
        names.claim(&name, format!("{sec} \"{name}\""))?;
        body_pair(c, names, &sec, &p.body1, &p.body2)?;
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
        check_line_of_action(&sec, p, &kind)?;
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
    Ok(())
}

/// The attachment form of a PTO: linear and table need point1 + point2 (distinct) or point +
/// axis (not both forms); rotational needs `axis`. `kind` is its type, lower case.
fn check_line_of_action(sec: &str, p: &PtoSpec, kind: &str) -> Result<(), String> {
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
                                "{sec}: point1 = point2 = {}: the line of action is undefined \
                             (use point + axis)",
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
                    (None, _) => return Err(format!("{sec}: axis is given but point is missing")),
                    (_, None) => return Err(format!("{sec}: point is given but axis is missing")),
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
    Ok(())
}
