//! The output columns of a built case (module docs of [`super`]), its HDF5 fields and the
//! columns of its plot.

use crate::case::LoadedCase;
use crate::mbd::{Joint, Load, RigidBody};

/// The columns of the bodies, the loads, the case's own joints and the lines, after `time`.
pub(super) fn state_columns(
    bodies: &[RigidBody],
    loads: &[Box<dyn Load>],
    user_joints: &[Joint],
    line_names: &[String],
) -> Vec<String> {
    let mut columns = vec!["time".to_string()];
    for b in bodies {
        for s in ["x", "y", "z", "rx", "ry", "rz"] {
            columns.push(format!("{}.{s}", b.name));
        }
    }
    for b in bodies {
        for s in ["vx", "vy", "vz", "wx", "wy", "wz"] {
            columns.push(format!("{}.{s}", b.name));
        }
    }
    for l in loads {
        l.columns(&mut columns);
    }
    for j in user_joints {
        for s in ["Fx", "Fy", "Fz", "Mx", "My", "Mz"] {
            columns.push(format!("{}.{s}", j.name));
        }
    }
    for name in line_names {
        columns.push(format!("{name}.tension_a"));
        columns.push(format!("{name}.tension_b"));
    }
    columns
}

/// The HDF5-only fields of the lines: per line its node positions and element tensions.
pub(super) fn line_fields(cables: &[crate::fea::Cable]) -> Vec<crate::output::Field> {
    cables
        .iter()
        .flat_map(|cb: &crate::fea::Cable| {
            [
                crate::output::Field {
                    path: format!("lines/{}/node_positions", cb.name),
                    width: 3 * cb.n_nodes(),
                },
                crate::output::Field {
                    path: format!("lines/{}/element_tension", cb.name),
                    width: cb.n_elements(),
                },
            ]
        })
        .collect()
}

/// The main response for the plot: a turbine's rotor speed, else the first free body's dominant
/// dof (largest initial offset, else heave); indices into `columns`.
pub(super) fn plot_columns(case: &LoadedCase, columns: &[String]) -> Vec<usize> {
    let c = &case.case;
    let mut plot_columns = Vec::new();
    if c.rotor.is_some() {
        // a turbine: its rotor speed, and a floating one its platform's surge and heave (the
        // lines' tensions have their own plot)
        plot_columns.extend(columns.iter().position(|n| n == "rotor.rpm"));
        if let Some((k, _)) = c
            .bodies
            .iter()
            .enumerate()
            .find(|(_, b)| !b.fixed && b.bem_body.is_some())
        {
            plot_columns.extend([1 + 6 * k, 1 + 6 * k + 2]);
        }
    } else if let Some((k, b)) = c.bodies.iter().enumerate().find(|(_, b)| !b.fixed) {
        let off = b.initial_offset.unwrap_or([0.0; 6]);
        let dof = (0..6)
            .max_by(|&i, &j| off[i].abs().partial_cmp(&off[j].abs()).unwrap())
            .filter(|&i| off[i] != 0.0)
            .unwrap_or(2);
        plot_columns.push(1 + 6 * k + dof);
    }
    plot_columns
}
