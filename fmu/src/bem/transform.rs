//! Transformations of a coefficient set: another water density, another reference point.
//!
//! **Density.** Every coefficient is ρ times a non-dimensional one (BEMIO stores them ÷ρ,
//! ÷ρω,
//! ÷ρg), so a file computed (or normalized) with ρ₀ serves any ρ: A, A∞, B, K(t), K_hs, X
//! and
//! the excitation IRF are scaled by ρ/ρ₀ ([`BemData::with_density`]; WEC-Sim's `simu.rho`).
//!
//! **Reference point.** Coefficients about a point O of a body are moved to a point G = O + r
//! (the body's centre of gravity, when the BEM run had its origin elsewhere) with the rigid-body
//! map of small motions ξ_O = T ξ_G and of forces f_G = Tᵀ f_O,
//!
//! ```text
//! T = [[I, [r]×], [0, I]]   (u_O = u_G + r × θ),
//! A_G = Tᵀ A_O T (and A∞, B, K(t)),   X_G = Tᵀ X_O (and the excitation IRF),
//! K_hs,G = Tᵀ K_hs,O T + ΔK,   ΔK₄₄ = ΔK₅₅ = −ρgV r_z,  ΔK₄₆ = ρgV r_x,
//! ΔK₅₆ = ρgV r_y,
//! ```
//!
//! ΔK the change of the buoyancy's moment arm: the constant buoyancy ρgV acts at the reference
//! point in the force model (docs/architecture.md, eq. 9), so the restoring about G must carry the
//! moment of ρgV ẑ about G as the body rotates, −(θ × r) × ρgV ẑ. Only vertical moves
//! (r_x =
//! r_y = 0) keep the buoyancy without a constant moment about the new point, so horizontal ones
//! are refused ([`BemData::move_reference_point`]).

use super::{BemData, BemError};
use ndarray::{Array2, Axis};

impl BemData {
    /// The coefficients for water of density `rho` (module docs). `rho` finite and > 0.
    pub fn with_density(mut self, rho: f64) -> Result<BemData, BemError> {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(BemError::invalid(
                &self.source,
                "rho",
                format!("the water density must be finite and > 0, got {rho}"),
            ));
        }
        let s = rho / self.rho;
        if s == 1.0 {
            return Ok(self);
        }
        self.added_mass.mapv_inplace(|v| v * s);
        self.added_mass_inf.mapv_inplace(|v| v * s);
        self.radiation_damping.mapv_inplace(|v| v * s);
        self.excitation.mapv_inplace(|v| v * s);
        for b in &mut self.bodies {
            b.k_hs.mapv_inplace(|v| v * s);
        }
        if let Some(k) = &mut self.radiation_irf {
            k.k.mapv_inplace(|v| v * s);
        }
        if let Some(k) = &mut self.excitation_irf {
            k.k.mapv_inplace(|v| v * s);
        }
        self.rho = rho;
        Ok(self)
    }

    /// Moves body `b`'s reference point (its `cg`) to `point` (world, at equilibrium), with the
    /// transformation of the module docs. Only vertical moves: a horizontal one is an error.
    pub fn move_reference_point(&mut self, b: usize, point: [f64; 3]) -> Result<(), BemError> {
        let old = self.bodies[b].cg;
        let r = [point[0] - old[0], point[1] - old[1], point[2] - old[2]];
        if r == [0.0; 3] {
            return Ok(());
        }
        if r[0].abs() > 1e-9 || r[1].abs() > 1e-9 {
            return Err(BemError::invalid(
                &self.source,
                format!("body{}/properties/cg", b + 1),
                format!(
                    "the reference point {old:?} can only be moved vertically (to {point:?}: a \
                    horizontal move would give the buoyancy a moment arm)"
                ),
            ));
        }
        let n = self.n_dof();
        let o = 6 * b;
        let t = shift_matrix(n, o, r);
        congruence_radiation(self, &t);
        shift_moments(self, o, r);
        // hydrostatics: congruence on the body's block, then the buoyancy-arm change
        let body = &mut self.bodies[b];
        let t6 = t.slice(ndarray::s![o..o + 6, o..o + 6]).to_owned();
        let mut k = t6.t().dot(&body.k_hs).dot(&t6);
        let rgv = self.rho * self.g * body.disp_vol;
        k[[3, 3]] -= rgv * r[2];
        k[[4, 4]] -= rgv * r[2];
        k[[3, 5]] += rgv * r[0];
        k[[4, 5]] += rgv * r[1];
        body.k_hs = k;
        body.cg = point;
        self.warnings.push(format!(
            "{}: body {} ({}): coefficients moved from the file's reference point {old:?} to \
                {point:?}",
            self.source.display(),
            b + 1,
            body.name
        ));
        Ok(())
    }
}

/// T: identity except body b's block (rows and columns `o..o + 6`) [[I, [r]×], [0, I]].
fn shift_matrix(n: usize, o: usize, r: [f64; 3]) -> Array2<f64> {
    let mut t = Array2::<f64>::eye(n);
    let skew = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
    for i in 0..3 {
        for j in 0..3 {
            t[[o + i, o + 3 + j]] = skew[i][j];
        }
    }
    t
}

/// A(ω), B(ω), A∞ and K_rad(t) ← Tᵀ·M·T.
fn congruence_radiation(data: &mut BemData, t: &Array2<f64>) {
    let tt = t.t().to_owned();
    let congruence = |m: &Array2<f64>| tt.dot(m).dot(t);
    for mut slice in data.added_mass.axis_iter_mut(Axis(0)) {
        let m = congruence(&slice.to_owned());
        slice.assign(&m);
    }
    for mut slice in data.radiation_damping.axis_iter_mut(Axis(0)) {
        let m = congruence(&slice.to_owned());
        slice.assign(&m);
    }
    data.added_mass_inf = congruence(&data.added_mass_inf);
    if let Some(k) = &mut data.radiation_irf {
        for mut slice in k.k.axis_iter_mut(Axis(0)) {
            let m = congruence(&slice.to_owned());
            slice.assign(&m);
        }
    }
}

/// X and K_e: forces f_G = Tᵀ f_O, for body b (rows `o..o + 6`) only the moments change.
fn shift_moments(data: &mut BemData, o: usize, r: [f64; 3]) {
    // forces f_G = Tᵀ f_O: only body b's moments change, M_G = M_O − r × F_O
    let moment_shift = |f: &mut [f64; 6]| {
        let (fx, fy, fz) = (f[0], f[1], f[2]);
        f[3] -= r[1] * fz - r[2] * fy;
        f[4] -= r[2] * fx - r[0] * fz;
        f[5] -= r[0] * fy - r[1] * fx;
    };
    let (nb, nw) = (data.excitation.shape()[1], data.excitation.shape()[2]);
    for h in 0..nb {
        for w in 0..nw {
            let mut re = [0.0; 6];
            let mut im = [0.0; 6];
            for d in 0..6 {
                re[d] = data.excitation[[o + d, h, w]].re;
                im[d] = data.excitation[[o + d, h, w]].im;
            }
            moment_shift(&mut re);
            moment_shift(&mut im);
            for d in 3..6 {
                data.excitation[[o + d, h, w]] = num_complex::Complex64::new(re[d], im[d]);
            }
        }
    }
    if let Some(k) = &mut data.excitation_irf {
        let (nt, nh) = (k.k.shape()[0], k.k.shape()[2]);
        for i in 0..nt {
            for h in 0..nh {
                let mut f = [0.0; 6];
                for d in 0..6 {
                    f[d] = k.k[[i, o + d, h]];
                }
                moment_shift(&mut f);
                for d in 3..6 {
                    k.k[[i, o + d, h]] = f[d];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::BemBody;
    use super::*;
    use ndarray::Array3;
    use num_complex::Complex64;

    /// A one-body set with A = diag-dominant, X nonzero, K_hs of a floating cylinder.
    fn data() -> BemData {
        let n = 6;
        let mut a = Array3::<f64>::zeros((2, n, n));
        for w in 0..2 {
            for i in 0..n {
                for j in 0..n {
                    a[[w, i, j]] = if i == j {
                        10.0 + i as f64 + w as f64
                    } else {
                        0.1 * (i + 2 * j) as f64
                    };
                }
            }
        }
        let mut k = Array2::<f64>::zeros((6, 6));
        k[[2, 2]] = 5.0;
        k[[3, 3]] = -2.0;
        k[[4, 4]] = -2.0;
        let x = Array3::from_shape_fn((6, 1, 2), |(d, _, w)| {
            Complex64::new(1.0 + d as f64, 0.5 * w as f64 - 0.2 * d as f64)
        });
        BemData {
            source: "t.h5".into(),
            code: "test".into(),
            rho: 1000.0,
            g: 9.81,
            water_depth: None,
            omega: vec![0.5, 1.0],
            headings: vec![0.0],
            bodies: vec![BemBody {
                name: "b".into(),
                cg: [0.0, 0.0, 0.0],
                cb: Some([0.0, 0.0, -3.0]),
                disp_vol: 2.0,
                k_hs: k,
            }],
            added_mass: a.clone(),
            added_mass_inf: a.index_axis(Axis(0), 1).to_owned(),
            radiation_damping: a * 0.3,
            excitation: x,
            radiation_irf: None,
            excitation_irf: None,
            warnings: Vec::new(),
        }
    }

    /// The density scales every coefficient by ρ/ρ₀; moving the reference point there and back
    /// restores the coefficients; the pitch restoring about a point z_g below gains −ρgV z_g
    /// (the
    /// buoyancy arm ρgV(z_b − z_g) of the textbook C55); the surge–pitch added-mass coupling
    /// follows A15,G = A15,O − z_g A11 (the rigid map); a horizontal move is refused.
    #[test]
    fn test_bem_transform_density_and_reference_point() {
        let d = data().with_density(1025.0).unwrap();
        assert!(
            (d.added_mass[[0, 2, 2]] - 12.0 * 1.025).abs() < 1e-12
                && (d.bodies[0].k_hs[[2, 2]] - 5.0 * 1.025).abs() < 1e-12
        );
        let mut m = data();
        let zg = -4.0;
        m.move_reference_point(0, [0.0, 0.0, zg]).unwrap();
        let o = data();
        let rgv = 1000.0 * 9.81 * 2.0;
        assert!((m.bodies[0].k_hs[[4, 4]] - (o.bodies[0].k_hs[[4, 4]] - rgv * zg)).abs() < 1e-9);
        assert_eq!(m.bodies[0].k_hs[[2, 2]], 5.0);
        // u_O,x = u_G,x − z_g θ_y: A_G,04 = A_O,04 − z_g A_O,00
        let a = &o.added_mass_inf;
        assert!((m.added_mass_inf[[0, 4]] - (a[[0, 4]] - zg * a[[0, 0]])).abs() < 1e-12);
        // the pitch moment of a surge force about a point below: M_G,y = M_O,y − r_z F_x
        let x = o.excitation[[0, 0, 1]];
        assert!((m.excitation[[4, 0, 1]] - (o.excitation[[4, 0, 1]] - x * zg)).norm() < 1e-12);
        m.move_reference_point(0, [0.0, 0.0, 0.0]).unwrap();
        for (p, q) in m.added_mass.iter().zip(o.added_mass.iter()) {
            assert!((p - q).abs() < 1e-12);
        }
        for (p, q) in m.bodies[0].k_hs.iter().zip(o.bodies[0].k_hs.iter()) {
            assert!((p - q).abs() < 1e-9);
        }
        assert!(m.move_reference_point(0, [1.0, 0.0, 0.0]).is_err());
    }
}
