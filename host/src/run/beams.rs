//! `[[beams]]` into beam meshes ([`crate::fea::Beam`]) and the welds of their ends (fixed joints
//! to the ground or a body), after the lines' joints in the system's joint list, and the
//! hydrodynamic loads of beams in the water.

use crate::case::beams::BeamSpec;
use crate::case::{LoadedCase, GROUND};
use crate::fea::{Beam, BeamLoads, BeamSection, MorisonCoefficients, Water};
use crate::mbd::{Attachment, Joint, JointType, Load, RigidBody};
use nalgebra::Vector3;
use std::sync::Arc;

/// The beams of the case, their end welds (base before top, beam after beam) and per beam the
/// index of each end's weld in that list.
pub fn build_beams(
    case: &LoadedCase,
    bodies: &[RigidBody],
    first_beam: usize,
) -> (Vec<Beam>, Vec<Joint>, Vec<[Option<usize>; 2]>) {
    let mut beams = Vec::new();
    let mut joints = Vec::new();
    let mut welds = Vec::new();
    for (k, b) in case.case.beams.iter().enumerate() {
        let (axis, up) = b.axis_and_up();
        let (start, end) = (Vector3::from(b.start), Vector3::from(b.end));
        let beam = Beam::straight(
            b.name.clone(),
            start,
            end,
            Vector3::from(up),
            b.n_elements,
            |s| section(b, s),
        );
        let last = beam.n_nodes() - 1;
        let mut ends = [None, None];
        for (end_index, (key, spec, node, p)) in
            [("base", &b.base, 0, start), ("top", &b.top, last, end)]
                .into_iter()
                .enumerate()
        {
            let Some(e) = spec else { continue };
            ends[end_index] = Some(joints.len());
            let other = if e.body == GROUND {
                Attachment::Ground(p)
            } else {
                let i = bodies
                    .iter()
                    .position(|x| x.name == e.body)
                    .expect("validated body name");
                Attachment::Body {
                    body: i,
                    s: p - bodies[i].equilibrium,
                }
            };
            joints.push(Joint::between(
                format!("{}.{key}", b.name),
                JointType::Fixed,
                Attachment::BeamNode {
                    beam: first_beam + k,
                    node,
                },
                other,
                Vector3::from(axis),
            ));
        }
        beams.push(beam);
        welds.push(ends);
    }
    (beams, joints, welds)
}

/// The element section at s (the stations interpolated, module docs of [`crate::case::beams`]).
fn section(b: &BeamSpec, s: f64) -> BeamSection {
    let st = b.station_at(s);
    BeamSection {
        mass_per_length: st.mass_per_length,
        torsional_inertia: st.torsional_inertia,
        ea: st.ea,
        eiy: st.eiy,
        eiz: st.eiz,
        gj: st.gj,
        damping: b.damping,
        elastic_center: st.elastic_center.unwrap_or([0.0; 2]),
        mass_center: st.mass_center.unwrap_or([0.0; 2]),
        eiyz: st.eiyz.unwrap_or(0.0),
    }
}

/// The buoyancy and Morison loads of the beams with a diameter (`beams` built from the case's
/// `[[beams]]`, in order), each element's diameter at its mid-point.
pub fn beam_loads(case: &LoadedCase, beams: &[Beam], water: &Arc<Water>) -> Vec<Box<dyn Load>> {
    let mut out: Vec<Box<dyn Load>> = Vec::new();
    for (k, (b, beam)) in case.case.beams.iter().zip(beams).enumerate() {
        let n = beam.elements.len();
        let diameters: Option<Vec<f64>> = (0..n)
            .map(|e| b.station_at((e as f64 + 0.5) / n as f64).diameter)
            .collect();
        if let Some(diameters) = diameters {
            let morison = MorisonCoefficients {
                cdn: b.cdn,
                cdt: b.cdt,
                can: b.can,
                cat: b.cat,
            };
            out.push(Box::new(BeamLoads::new(
                k,
                water.clone(),
                diameters,
                morison,
            )));
        }
    }
    out
}
