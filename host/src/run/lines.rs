//! The mooring lines of a case: each `[[lines]]` entry becomes a cable ([`crate::fea::Cable`],
//! its ANCF elements), two pins (spherical joints from its end nodes to the ground or a body
//! point: `<line>.end_a`, `<line>.end_b`) and its distributed loads ([`crate::fea::LineLoads`]:
//! buoyancy, seabed, Morison in the case's water).
//!
//! The initial shape is the elastic catenary between the ends ([`crate::fea::catenary`]; the
//! static solve then finds the finite-element equilibrium), or a straight line where no catenary
//! exists (a buoyant line, a vertical one).

use crate::case::{LineEnd, LoadedCase, GROUND};
use crate::fea::catenary::Catenary;
use crate::fea::{Cable, CableSection, LineLoads, MorisonCoefficients, Seabed, StrainMeasure, Water};
use crate::mbd::{Attachment, Joint, JointType, Load, RigidBody};
use nalgebra::Vector3;
use std::sync::Arc;

/// The water and seabed the lines are in (resolved from `[environment]`, `[seabed]` and the BEM
/// file).
pub struct LineEnvironment {
    /// Density (kg/m³), gravity (m/s²).
    pub rho: f64,
    pub gravity: f64,
    /// Water depth (m), `None` = infinite.
    pub depth: Option<f64>,
    /// True when `[environment] water_depth = "infinite"` was given (lines may then float free
    /// of any seabed).
    pub infinite_on_purpose: bool,
    /// The water (with the case's wave field) and the seabed parameters.
    pub water: Arc<Water>,
    pub seabed: crate::case::SeabedSpec,
}

/// What re-placing a line needs ([`reshape_lines`]): its submerged weight per length and
/// whether its anchor rests on the seabed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Submerged weight w = (m − ρA) g (N/m).
    pub weight: f64,
    /// End A lies on the seabed (the catenary may rest on it).
    pub on_seabed: bool,
}

/// The lines built for the system.
#[derive(Default)]
pub struct BuiltLines {
    /// One cable per line, in case order.
    pub cables: Vec<Cable>,
    /// Two pins per line: end A (node 0), end B (last node).
    pub joints: Vec<Joint>,
    /// One [`LineLoads`] per line.
    pub loads: Vec<Box<dyn Load>>,
    /// The line names.
    pub names: Vec<String>,
    /// Per line, what [`reshape_lines`] needs.
    pub placements: Vec<Placement>,
}

/// The world position of a joint side at the current state.
fn side_position(att: &Attachment, bodies: &[RigidBody]) -> Option<Vector3<f64>> {
    match att {
        Attachment::Ground(p) => Some(*p),
        Attachment::Body { body, s } => Some(bodies[*body].pose.point(s)),
        Attachment::CableNode { .. } | Attachment::BeamNode { .. } => None,
    }
}

/// Re-places every line (its nodes, at rest) on the catenary between where its two pins now
/// are — after the bodies were moved (a decay's initial offset from the moored equilibrium), so
/// that the static solve starts from a good shape that satisfies the joints.
pub fn reshape_lines(system: &mut crate::mbd::System, placements: &[Placement]) {
    for (k, pl) in placements.iter().enumerate() {
        let n = system.cables[k].n_elements();
        let mut ends = [None, None];
        for j in &system.joints {
            if let Attachment::CableNode { cable, node } = j.a {
                if cable == k && (node == 0 || node == n) {
                    ends[(node == n) as usize] = side_position(&j.b, &system.bodies);
                }
            }
        }
        let (Some(pa), Some(pb)) = (ends[0], ends[1]) else { continue };
        let c = &system.cables[k];
        let place = initial_shape(pa, pb, c.length(), pl.weight, c.section.ea, pl.on_seabed);
        let fresh = Cable::new(c.name.clone(), c.section, n, c.length(), place);
        let c = &mut system.cables[k];
        c.q.copy_from_slice(&fresh.q);
        c.v.iter_mut().for_each(|v| *v = 0.0);
    }
}

/// Largest strain a line may need to reach between its ends at the start (5 %, far beyond any
/// chain or rope): a line shorter than its span by more is refused.
pub const MAX_INITIAL_STRAIN: f64 = 0.05;

fn err(case: &LoadedCase, msg: impl std::fmt::Display) -> String {
    format!("{}: {msg}", case.path.display())
}

/// The attachment of a line end and its world position at the bodies' initial poses.
fn end_attachment(end: &LineEnd, bodies: &[RigidBody]) -> (Attachment, Vector3<f64>) {
    let p = Vector3::from(end.point);
    if end.body == GROUND {
        return (Attachment::Ground(p), p);
    }
    let i = bodies.iter().position(|b| b.name == end.body).expect("validated body name");
    let s = p - bodies[i].equilibrium;
    (Attachment::Body { body: i, s }, bodies[i].pose.point(&s))
}

/// The initial node placement: (position, slope) at unstretched arc length s from end A.
fn initial_shape(pa: Vector3<f64>, pb: Vector3<f64>, length: f64, w: f64, ea: f64, on_seabed: bool) -> Box<dyn Fn(f64) -> ([f64; 3], [f64; 3])> {
    let d = pb - pa;
    let horizontal = Vector3::new(d.x, d.y, 0.0);
    let x = horizontal.norm();
    if x > 1e-6 && w > 0.0 {
        let eh = horizontal / x;
        // the catenary from the lower end (the anchor when end A is lower)
        let (low, sign, z) = if d.z >= 0.0 { (pa, 1.0, d.z) } else { (pb, -1.0, -d.z) };
        let seabed = on_seabed && d.z >= 0.0;
        if let Ok(c) = Catenary::solve(x, z, length, w, ea, seabed) {
            let eh = eh * sign;
            return Box::new(move |s| {
                let s_low = if sign > 0.0 { s } else { length - s };
                let ([h, v], [dh, dv]) = c.shape(s_low);
                let r = low + eh * h + Vector3::z() * v;
                let t = (eh * dh + Vector3::z() * dv) * sign;
                ([r.x, r.y, r.z], [t.x, t.y, t.z])
            });
        }
    }
    let t = d / length;
    Box::new(move |s| {
        let r = pa + t * s;
        ([r.x, r.y, r.z], [t.x, t.y, t.z])
    })
}

/// Builds the cables, pins and loads of the case's `[[lines]]` (module docs). Errors name the
/// line, the key and the case file: an anchor not on the seabed, an end below it, lines with an
/// anchor in infinite water, a line too short for its ends.
pub fn build_lines(case: &LoadedCase, bodies: &[RigidBody], env: &LineEnvironment) -> Result<BuiltLines, String> {
    let c = &case.case;
    let mut out = BuiltLines::default();
    for (k, l) in c.lines.iter().enumerate() {
        let sec = format!("[[lines]] #{} ({})", k + 1, l.name);
        let t = c.line_types.iter().find(|t| t.name == l.line_type).expect("validated line type");
        let n = l.n_elements;
        let damping = if t.damping < 0.0 { -t.damping * (l.length / n as f64) * (t.ea * t.mass_per_length).sqrt() } else { t.damping };
        let strain = match t.strain {
            crate::case::mooring::StrainName::Engineering => StrainMeasure::Engineering,
            crate::case::mooring::StrainName::Green => StrainMeasure::Green,
        };
        let section = CableSection { mass_per_length: t.mass_per_length, diameter: t.diameter, ea: t.ea, ei: t.ei, damping, strain };
        let (att_a, pa) = end_attachment(&l.end_a, bodies);
        let (att_b, pb) = end_attachment(&l.end_b, bodies);
        let grounded = [(&l.end_a, "end_a", pa), (&l.end_b, "end_b", pb)];
        match env.depth {
            Some(h) => {
                let tol = 1e-6 * h.max(1.0);
                for (end, key, p) in grounded {
                    if end.body == GROUND && p.z < -h - tol {
                        return Err(err(case, format!("{sec} {key}.point = {:?} is below the seabed at z = {} m ([environment] water_depth = {h})", end.point, -h)));
                    }
                }
                if l.end_a.body == GROUND && (pa.z + h).abs() > tol {
                    return Err(err(
                        case,
                        format!(
                            "{sec} end_a.point = {:?}: end A is the anchor and, with body = \"ground\", must lie on the seabed at z = {} m (it is {:.3} m above it); a line end fixed in the water column is end_b",
                            l.end_a.point,
                            -h,
                            pa.z + h
                        ),
                    ));
                }
            }
            None => {
                if !env.infinite_on_purpose && (l.end_a.body == GROUND || l.end_b.body == GROUND) {
                    return Err(err(
                        case,
                        format!("{sec}: the line is anchored but the water depth is infinite (the BEM file's): give [environment] water_depth (m) for the seabed, or water_depth = \"infinite\" for a line without one"),
                    ));
                }
            }
        }
        let span = (pb - pa).norm();
        if span > l.length * (1.0 + MAX_INITIAL_STRAIN) {
            return Err(err(
                case,
                format!(
                    "{sec} length = {} m is shorter than the {span:.3} m between its ends (strain {:.1} % needed, more than {} %): lengthen the line or move its ends",
                    l.length,
                    100.0 * (span / l.length - 1.0),
                    100.0 * MAX_INITIAL_STRAIN
                ),
            ));
        }
        let w = (t.mass_per_length - env.rho * std::f64::consts::PI * t.diameter * t.diameter / 4.0) * env.gravity;
        let on_seabed = env.depth.is_some_and(|h| l.end_a.body == GROUND && (pa.z + h).abs() <= 1e-6 * h.max(1.0));
        let place = initial_shape(pa, pb, l.length, w, t.ea, on_seabed);
        let cable = Cable::new(l.name.clone(), section, n, l.length, place);
        let cable_index = out.cables.len();
        out.joints.push(Joint::between(format!("{}.end_a", l.name), JointType::Spherical, Attachment::CableNode { cable: cable_index, node: 0 }, att_a, Vector3::z()));
        out.joints.push(Joint::between(format!("{}.end_b", l.name), JointType::Spherical, Attachment::CableNode { cable: cable_index, node: n }, att_b, Vector3::z()));
        let seabed = env.depth.map(|h| Seabed { depth: h, stiffness: env.seabed.stiffness, damping: env.seabed.damping, friction: env.seabed.friction, friction_velocity: env.seabed.friction_velocity });
        let morison = MorisonCoefficients { cdn: t.cdn, cdt: t.cdt, can: t.can, cat: t.cat };
        out.loads.push(Box::new(LineLoads::new(cable_index, env.water.clone(), seabed, morison)));
        out.cables.push(cable);
        out.names.push(l.name.clone());
        out.placements.push(Placement { weight: w, on_seabed });
    }
    Ok(out)
}
