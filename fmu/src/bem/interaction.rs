//! Hydrodynamic interaction between bodies in the radiation coefficients, and its removal.
//!
//! A multi-body BEM run couples every pair of bodies: the force on body i from the motion of
//! body j (i ≠ j) is in the off-diagonal 6×6 blocks of A(ω), A∞, B(ω) and K(t). WEC-Sim drops
//! them unless `simu.b2b = 1` (its default is 0): each body then radiates as if alone, while
//! the excitation (diffraction among the bodies included) is kept as the array's BEM run gave
//! it. [`BemData::without_body_interaction`] does the same, so a run compares with WEC-Sim's:
//!
//! ```text
//! A_ij(ω) = A∞_ij = B_ij(ω) = K_ij(t) = 0   for body(i) ≠ body(j),
//! ```
//!
//! i, j the 6N dof, body(i) = ⌊i/6⌋; the excitation X(ω, β), the hydrostatics and the
//! excitation IRF are unchanged.

use super::BemData;

impl BemData {
    /// Zeroes the radiation coefficients between different bodies (module docs): A(ω), A∞, B(ω)
    /// and the radiation K(t) when present. True when any of them was non-zero.
    pub fn without_body_interaction(&mut self) -> bool {
        let n = self.n_dof();
        let cross = |i: usize, j: usize| i / 6 != j / 6;
        let mut changed = false;
        let mut clear = |v: &mut f64| {
            changed |= *v != 0.0;
            *v = 0.0;
        };
        for ((_, i, j), v) in self.added_mass.indexed_iter_mut() {
            if cross(i, j) {
                clear(v);
            }
        }
        for ((_, i, j), v) in self.radiation_damping.indexed_iter_mut() {
            if cross(i, j) {
                clear(v);
            }
        }
        for ((i, j), v) in self.added_mass_inf.indexed_iter_mut() {
            if cross(i, j) {
                clear(v);
            }
        }
        if let Some(k) = self.radiation_irf.as_mut() {
            for ((_, i, j), v) in k.k.indexed_iter_mut() {
                if i < n && j < n && cross(i, j) {
                    clear(v);
                }
            }
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use crate::bem::BemData;
    use std::path::PathBuf;

    /// The project's RM3 file (float and spar): the cross blocks go to zero, everything else is
    /// bit for bit the file's; a second call changes nothing.
    #[test]
    fn test_without_body_interaction_zeroes_only_the_cross_blocks() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../resources/bem/rm3.h5");
        let full = BemData::read(&path).unwrap();
        let mut iso = full.clone();
        assert!(iso.without_body_interaction(), "RM3's bodies interact");
        let n = full.n_dof();
        assert_eq!(n, 12);
        let peak_cross = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i / 6 != j / 6)
            .map(|(i, j)| full.added_mass_inf[[i, j]].abs())
            .fold(0.0, f64::max);
        assert!(
            peak_cross > 1e3,
            "a test that can fail: A∞ cross {peak_cross}"
        );
        for i in 0..n {
            for j in 0..n {
                let same = i / 6 == j / 6;
                let keep = |a: f64, b: f64| if same { a == b } else { b == 0.0 };
                assert!(keep(
                    full.added_mass_inf[[i, j]],
                    iso.added_mass_inf[[i, j]]
                ));
                for w in 0..full.omega.len() {
                    assert!(keep(full.added_mass[[w, i, j]], iso.added_mass[[w, i, j]]));
                    assert!(keep(
                        full.radiation_damping[[w, i, j]],
                        iso.radiation_damping[[w, i, j]]
                    ));
                }
                if let (Some(a), Some(b)) = (&full.radiation_irf, &iso.radiation_irf) {
                    for s in 0..a.t.len() {
                        assert!(keep(a.k[[s, i, j]], b.k[[s, i, j]]));
                    }
                }
            }
        }
        assert_eq!(full.excitation, iso.excitation, "the excitation is kept");
        assert!(!iso.without_body_interaction());
    }
}
