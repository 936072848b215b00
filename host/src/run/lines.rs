//! The mooring lines of a case: each `[[lines]]` entry becomes a cable ([`crate::fea::Cable`],
//! its ANCF elements), two pins (spherical joints from its end nodes to the ground or a body
//! point: `<line>.end_a`, `<line>.end_b`) and its distributed loads ([`crate::fea::LineLoads`]:
//! buoyancy, seabed, Morison in the case's water).
//!
//! The initial shape is the elastic catenary between the ends ([`crate::fea::catenary`]; the
//! static solve then finds the finite-element equilibrium), or a straight line where no catenary
//! exists (a buoyant line, a vertical one).

use crate::case::{LineEnd, LineSpec, LineTypeSpec, LoadedCase, GROUND};
use crate::fea::catenary::Catenary;
use crate::fea::{
    Cable, CableSection, LineLoads, MorisonCoefficients, Seabed, StrainMeasure, Water,
};
use crate::mbd::{Attachment, Joint, JointType, Load, RigidBody};
use nalgebra::Vector3;
use std::sync::Arc;

/// The water and seabed the lines are in (resolved from `[environment]`, `[seabed]` and the BEM
/// file).
pub struct LineEnvironment {
    /// Density (kg/m³), gravity (m/s²).
    pub rho: f64,
    /// Gravitational acceleration (m/s²).
    pub gravity: f64,
    /// Water depth (m), `None` = infinite.
    pub depth: Option<f64>,
    /// True when `[environment] water_depth = "infinite"` was given (lines may then float free
    /// of any seabed).
    pub infinite_on_purpose: bool,
    /// The water (with the case's wave field) and the seabed parameters.
    pub water: Arc<Water>,
    /// `[seabed]`: contact stiffness, damping and friction (defaults when absent).
    pub seabed: crate::case::SeabedSpec,
}

/// A line's initial shape: arc length → (node position, unit tangent).
type Placer = Box<dyn Fn(f64) -> ([f64; 3], [f64; 3])>;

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
        let (Some(pa), Some(pb)) = (ends[0], ends[1]) else {
            continue;
        };
        let c = &mut system.cables[k];
        let place = initial_shape(pa, pb, c.arcs[n], pl.weight, c.section.ea, pl.on_seabed);
        c.place(place);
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
    let i = bodies
        .iter()
        .position(|b| b.name == end.body)
        .expect("validated body name");
    let s = p - bodies[i].equilibrium;
    (Attachment::Body { body: i, s }, bodies[i].pose.point(&s))
}

/// The initial node placement: (position, slope) at unstretched arc length s from end A.
fn initial_shape(
    pa: Vector3<f64>,
    pb: Vector3<f64>,
    length: f64,
    w: f64,
    ea: f64,
    on_seabed: bool,
) -> Placer {
    let d = pb - pa;
    let horizontal = Vector3::new(d.x, d.y, 0.0);
    let x = horizontal.norm();
    if x > 1e-6 && w > 0.0 {
        let eh = horizontal / x;
        // the catenary from the lower end (the anchor when end A is lower)
        let (low, sign, z) = if d.z >= 0.0 {
            (pa, 1.0, d.z)
        } else {
            (pb, -1.0, -d.z)
        };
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
pub fn build_lines(
    case: &LoadedCase,
    bodies: &[RigidBody],
    env: &LineEnvironment,
) -> Result<BuiltLines, String> {
    let c = &case.case;
    let mut out = BuiltLines::default();
    for (k, l) in c.lines.iter().enumerate() {
        let sec = format!("[[lines]] #{} ({})", k + 1, l.name);
        let t = c
            .line_types
            .iter()
            .find(|t| t.name == l.line_type)
            .expect("validated line type");
        let n = l.n_elements;
        let section = cable_section(l, t);
        let (att_a, pa) = end_attachment(&l.end_a, bodies);
        let (att_b, pb) = end_attachment(&l.end_b, bodies);
        check_ends(case, &sec, l, (pa, pb), env)?;
        let w = (t.mass_per_length
            - env.rho * std::f64::consts::PI * t.diameter * t.diameter / 4.0)
            * env.gravity;
        let on_seabed = env
            .depth
            .is_some_and(|h| l.end_a.body == GROUND && (pa.z + h).abs() <= 1e-6 * h.max(1.0));
        let place = initial_shape(pa, pb, l.length, w, t.ea, on_seabed);
        let (cable, clump_volumes) = clump_cable(l, section, n, place);
        let cable_index = out.cables.len();
        out.joints.push(Joint::between(
            format!("{}.end_a", l.name),
            JointType::Spherical,
            Attachment::CableNode {
                cable: cable_index,
                node: 0,
            },
            att_a,
            Vector3::z(),
        ));
        out.joints.push(Joint::between(
            format!("{}.end_b", l.name),
            JointType::Spherical,
            Attachment::CableNode {
                cable: cable_index,
                node: n,
            },
            att_b,
            Vector3::z(),
        ));
        let seabed = env.depth.map(|h| Seabed {
            depth: h,
            stiffness: env.seabed.stiffness,
            damping: env.seabed.damping,
            friction: env.seabed.friction,
            friction_velocity: env.seabed.friction_velocity,
        });
        let morison = MorisonCoefficients {
            cdn: t.cdn,
            cdt: t.cdt,
            can: t.can,
            cat: t.cat,
        };
        let mut loads = LineLoads::new(cable_index, env.water.clone(), seabed, morison);
        loads.point_volumes = clump_volumes;
        out.loads.push(Box::new(loads));
        out.cables.push(cable);
        out.names.push(l.name.clone());
        out.placements.push(Placement {
            weight: w,
            on_seabed,
        });
    }
    Ok(out)
}

/// The nodes' arc lengths of a line of `length` with `n` elements and a node at each of
/// `breaks` (increasing, inside the line): the stretches between breaks get elements in
/// proportion to their lengths (at least one each; the stretch with the longest elements takes
/// any one left over, the one with the shortest gives one back), equal within a stretch. A break
/// is its node's arc length exactly.
pub fn node_arcs(length: f64, breaks: &[f64], n: usize) -> Vec<f64> {
    let mut ends = vec![0.0];
    ends.extend_from_slice(breaks);
    ends.push(length);
    let spans: Vec<f64> = ends.windows(2).map(|w| w[1] - w[0]).collect();
    let mut counts: Vec<usize> = spans
        .iter()
        .map(|s| ((n as f64 * s / length).round() as usize).max(1))
        .collect();
    let element = |c: &[usize], j: usize| spans[j] / c[j] as f64;
    while counts.iter().sum::<usize>() < n {
        let j = (0..spans.len())
            .max_by(|&a, &b| element(&counts, a).total_cmp(&element(&counts, b)))
            .expect("a stretch");
        counts[j] += 1;
    }
    while counts.iter().sum::<usize>() > n {
        let j = (0..spans.len())
            .filter(|&j| counts[j] > 1)
            .min_by(|&a, &b| element(&counts, a).total_cmp(&element(&counts, b)))
            .expect("n ≥ stretches (validated)");
        counts[j] -= 1;
    }
    let mut arcs = vec![0.0];
    for (j, &c) in counts.iter().enumerate() {
        for i in 1..c {
            arcs.push(ends[j] + spans[j] * i as f64 / c as f64);
        }
        arcs.push(ends[j + 1]);
    }
    arcs
}

/// The cable section of line `l` of type `t` (a negative damping is −ζ of the element's
/// critical damping).
fn cable_section(l: &LineSpec, t: &LineTypeSpec) -> CableSection {
    let n = l.n_elements;
    let damping = if t.damping < 0.0 {
        -t.damping * (l.length / n as f64) * (t.ea * t.mass_per_length).sqrt()
    } else {
        t.damping
    };
    let strain = match t.strain {
        crate::case::mooring::StrainName::Engineering => StrainMeasure::Engineering,
        crate::case::mooring::StrainName::Green => StrainMeasure::Green,
    };
    CableSection {
        mass_per_length: t.mass_per_length,
        diameter: t.diameter,
        ea: t.ea,
        ei: t.ei,
        damping,
        strain,
    }
}

/// The ends `pa`, `pb` of line `l` against the seabed (an anchor on it, no end below it, a
/// finite depth for an anchored line) and its length (no more than the largest initial strain).
fn check_ends(
    case: &LoadedCase,
    sec: &str,
    l: &LineSpec,
    (pa, pb): (Vector3<f64>, Vector3<f64>),
    env: &LineEnvironment,
) -> Result<(), String> {
    let grounded = [(&l.end_a, "end_a", pa), (&l.end_b, "end_b", pb)];
    match env.depth {
        Some(h) => {
            let tol = 1e-6 * h.max(1.0);
            for (end, key, p) in grounded {
                if end.body == GROUND && p.z < -h - tol {
                    return Err(err(
                        case,
                        format!(
                            "{sec} {key}.point = {:?} is below the \
                     seabed at z = {} m ([environment] water_depth = {h})",
                            end.point, -h
                        ),
                    ));
                }
            }
            if l.end_a.body == GROUND && (pa.z + h).abs() > tol {
                return Err(err(
                    case,
                    format!(
                        "{sec} end_a.point = {:?}: end A is the anchor and, with body = \
                         \"ground\", must lie on the seabed at z = {} m (it is {:.3} m above \
                          it); a line end fixed in the water column is end_b",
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
                    format!(
                        "{sec}: the line is anchored but the water depth is infinite (the \
                     BEM file's): give [environment] water_depth (m) for the seabed, or \
                      water_depth = \"infinite\" for a line without one"
                    ),
                ));
            }
        }
    }
    let span = (pb - pa).norm();
    if span > l.length * (1.0 + MAX_INITIAL_STRAIN) {
        return Err(err(
            case,
            format!(
                "{sec} length = {} m is shorter than the {span:.3} m between its ends (strain \
                 {:.1} % needed, more than {} %): lengthen the line or move its ends",
                l.length,
                100.0 * (span / l.length - 1.0),
                100.0 * MAX_INITIAL_STRAIN
            ),
        ));
    }
    Ok(())
}

/// The cable of line `l` on the initial shape `place`, with a node at each clump weight (their
/// masses on the nodes), and the clumps' (node, volume).
fn clump_cable(
    l: &LineSpec,
    section: CableSection,
    n: usize,
    place: Placer,
) -> (Cable, Vec<(usize, f64)>) {
    let mut cable = if l.clump_weights.is_empty() {
        Cable::new(l.name.clone(), section, n, l.length, place)
    } else {
        let breaks: Vec<f64> = l.clump_weights.iter().map(|c| c.at).collect();
        Cable::with_nodes(
            l.name.clone(),
            section,
            &node_arcs(l.length, &breaks, n),
            place,
        )
    };
    // the clump nodes: node j of the mesh sits at each `at` (node_arcs puts one there)
    let mut clump_volumes = Vec::new();
    for cw in &l.clump_weights {
        let node = cable
            .arcs
            .iter()
            .position(|&s| s == cw.at)
            .expect("a node at each clump");
        if cw.mass > 0.0 {
            cable.point_masses.push((node, cw.mass));
        }
        if cw.volume > 0.0 {
            clump_volumes.push((node, cw.volume));
        }
    }
    (cable, clump_volumes)
}

#[cfg(test)]
mod tests {
    use super::node_arcs;

    /// The nodes fall on the breaks, n elements in all, in proportion to the stretches.
    #[test]
    fn test_run_line_node_arcs() {
        let a = node_arcs(100.0, &[30.0], 10);
        assert_eq!(a.len(), 11);
        assert!(a.contains(&30.0) && a[0] == 0.0 && a[10] == 100.0);
        assert_eq!(a.iter().filter(|&&s| s < 30.0).count(), 3);
        let b = node_arcs(100.0, &[0.5, 99.0], 5);
        assert_eq!(b.len(), 6);
        assert!(b.contains(&0.5) && b.contains(&99.0) && b.windows(2).all(|w| w[1] > w[0]));
    }
}
