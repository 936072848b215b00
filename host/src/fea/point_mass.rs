//! Point masses at mesh nodes (a clump weight on a line, a lumped mass on a beam): for node i
//! with mass mᵢ and its translation dof at 6i … 6i + 2 of the mesh (cable and beam nodes both
//! have 6 dof, translation first),
//!
//! ```text
//! M += mᵢ I₃,   Q −= mᵢ a  (inertia in the residual),   Q_z −= mᵢ g  (weight).
//! ```

use crate::mbd::owner::Sink;

/// Adds m·mᵢ on the translation diagonal of each node, the mesh's first dof at `o`.
pub fn add_mass(point_masses: &[(usize, f64)], o: usize, m: f64, sink: &mut dyn Sink) {
    for &(i, pm) in point_masses {
        for d in 0..3 {
            sink.add(o + 6 * i + d, o + 6 * i + d, m * pm);
        }
    }
}

/// out −= mᵢ a on each node's translation (mesh-local `a` and `out`).
pub fn subtract_mass_times(point_masses: &[(usize, f64)], a: &[f64], out: &mut [f64]) {
    for &(i, pm) in point_masses {
        for d in 0..3 {
            out[6 * i + d] -= pm * a[6 * i + d];
        }
    }
}

/// out_z −= mᵢ g on each node (mesh-local `out`).
pub fn add_weight(point_masses: &[(usize, f64)], gravity: f64, out: &mut [f64]) {
    for &(i, pm) in point_masses {
        out[6 * i + 2] -= pm * gravity;
    }
}
