//! Morison loads on a slender line, per unit unstretched length, with t the unit tangent, the
//! normal projector P_n = I − t tᵀ and P_t = t tᵀ, the relative velocity u = u_w − ṙ of the water
//! (u_w from the wave kinematics) and its normal and tangential parts u_n = P_n u, u_t = P_t u
//! (MoorDyn's formulation, Hall & Goupee 2015):
//!
//! ```text
//! drag:            f_d = ½ ρ d C_dn |u_n| u_n + ½ ρ π d C_dt |u_t| u_t,
//! fluid inertia:   f_a = ρ A [(1 + C_an) P_n + (1 + C_at) P_t] a_w,
//! added mass:      −ρ A (C_an P_n + C_at P_t) r̈           (A = π d²/4),
//! ```
//!
//! the tangential drag acting on the surface π d (MoorDyn's `CdAx`), the fluid inertia term the
//! Froude–Krylov plus the added-mass reaction of the accelerating water. Only where the line is
//! submerged. Jacobians: the added mass is a mass block M = ρ A (C_an P_n + C_at P_t); the drag's
//! R = −∂f_d/∂ṙ = ½ ρ d C_dn |u_n| (P_n + ûₙûₙᵀ) + ρ π d C_dt |u_t| P_t.

use std::f64::consts::PI;

/// Morison coefficients of a line type (MoorDyn's Cd, CdAx, Ca, CaAx).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MorisonCoefficients {
    /// Normal drag coefficient C_dn.
    pub cdn: f64,
    /// Tangential drag coefficient C_dt (on the surface π d).
    pub cdt: f64,
    /// Normal added-mass coefficient C_an.
    pub can: f64,
    /// Tangential added-mass coefficient C_at.
    pub cat: f64,
}

/// The Morison force per unit length and its Jacobians at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MorisonPoint {
    /// Drag and fluid-inertia force per unit length (N/m).
    pub force: [f64; 3],
    /// R = −∂f/∂ṙ (3 × 3, N·s/m²).
    pub damping: [[f64; 3]; 3],
    /// The added-mass block M (3 × 3, kg/m).
    pub added_mass: [[f64; 3]; 3],
}

/// The force per unit length of [`MorisonCoefficients::point`] alone, without the Jacobians
/// (the step's iterations need the force; the Jacobians only when the matrix is assembled), and
/// the relative-velocity parts the Jacobians are made of.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MorisonForce {
    /// Drag and fluid-inertia force per unit length (N/m).
    pub force: [f64; 3],
    /// Unit tangent t (world frame).
    pub tangent: [f64; 3],
    /// Normal relative velocity u_n = P_n (u_w − ṙ) (m/s, world frame).
    pub normal_velocity: [f64; 3],
    /// |u_t|, the tangential relative speed (m/s, ≥ 0).
    pub axial_speed: f64,
}

impl MorisonCoefficients {
    /// The force of [`MorisonCoefficients::point`] (the same arithmetic), and what
    /// [`MorisonCoefficients::jacobians`] needs.
    #[inline]
    pub fn force(
        &self,
        rho: f64,
        d: f64,
        t: [f64; 3],
        v: [f64; 3],
        uw: [f64; 3],
        aw: [f64; 3],
    ) -> MorisonForce {
        let area = PI * d * d / 4.0;
        let u = [uw[0] - v[0], uw[1] - v[1], uw[2] - v[2]];
        let ut_s = u[0] * t[0] + u[1] * t[1] + u[2] * t[2];
        let ut = [ut_s * t[0], ut_s * t[1], ut_s * t[2]];
        let un = [u[0] - ut[0], u[1] - ut[1], u[2] - ut[2]];
        let un_mag = (un[0] * un[0] + un[1] * un[1] + un[2] * un[2]).sqrt();
        let ut_mag = ut_s.abs();
        let cn = 0.5 * rho * d * self.cdn;
        let ct = 0.5 * rho * PI * d * self.cdt;
        let at_s = aw[0] * t[0] + aw[1] * t[1] + aw[2] * t[2];
        let mut f = [0.0; 3];
        for a in 0..3 {
            let an = aw[a] - at_s * t[a];
            f[a] = cn * un_mag * un[a]
                + ct * ut_mag * ut[a]
                + rho * area * ((1.0 + self.can) * an + (1.0 + self.cat) * at_s * t[a]);
        }
        MorisonForce {
            force: f,
            tangent: t,
            normal_velocity: un,
            axial_speed: ut_mag,
        }
    }

    /// R = −∂f/∂ṙ and the added-mass block M (3 × 3 each) of a point evaluated by
    /// [`MorisonCoefficients::force`].
    pub fn jacobians(&self, rho: f64, d: f64, p: &MorisonForce) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let area = PI * d * d / 4.0;
        let (t, un) = (p.tangent, p.normal_velocity);
        let un_mag = (un[0] * un[0] + un[1] * un[1] + un[2] * un[2]).sqrt();
        let cn = 0.5 * rho * d * self.cdn;
        let ct = 0.5 * rho * PI * d * self.cdt;
        let (mut r, mut m) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        for a in 0..3 {
            for b in 0..3 {
                let tt = t[a] * t[b];
                let pn = (a == b) as u8 as f64 - tt;
                let nn = if un_mag > 0.0 {
                    un[a] * un[b] / un_mag
                } else {
                    0.0
                };
                r[a][b] = cn * (un_mag * pn + nn) + 2.0 * ct * p.axial_speed * tt;
                m[a][b] = rho * area * (self.can * pn + self.cat * tt);
            }
        }
        (r, m)
    }

    /// M a for the added-mass block of a point with unit tangent `t`:
    /// ρA (C_an (a − (a·t) t) + C_at (a·t) t).
    #[inline]
    pub fn added_mass_times(&self, rho: f64, d: f64, t: [f64; 3], a: [f64; 3]) -> [f64; 3] {
        let area = PI * d * d / 4.0;
        let at = a[0] * t[0] + a[1] * t[1] + a[2] * t[2];
        let mut out = [0.0; 3];
        for k in 0..3 {
            out[k] = rho * area * (self.can * (a[k] - at * t[k]) + self.cat * at * t[k]);
        }
        out
    }

    /// The loads of the module docs at a point with unit tangent `t`, velocity `v`, in water of
    /// velocity `uw` and acceleration `aw`, for a line of diameter `d` in water of density `rho`.
    pub fn point(
        &self,
        rho: f64,
        d: f64,
        t: [f64; 3],
        v: [f64; 3],
        uw: [f64; 3],
        aw: [f64; 3],
    ) -> MorisonPoint {
        let f = self.force(rho, d, t, v, uw, aw);
        let (damping, added_mass) = self.jacobians(rho, d, &f);
        MorisonPoint {
            force: f.force,
            damping,
            added_mass,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line along x in a cross flow: the drag is ½ρ d C_dn U² across it and ½ρπd C_dt U² along
    /// it in an axial flow; the water acceleration gives ρA(1+C_an) a_n; the damping Jacobian
    /// matches central differences of the force in the line's velocity (to 1e-6 of its
    /// largest entry: the differences' round-off and truncation).
    #[test]
    fn test_fea_morison_point_loads() {
        let m = MorisonCoefficients {
            cdn: 2.0,
            cdt: 0.4,
            can: 0.8,
            cat: 0.25,
        };
        let (rho, d) = (1025.0, 0.1);
        let t = [1.0, 0.0, 0.0];
        let p = m.point(rho, d, t, [0.0; 3], [0.0, 0.0, 1.5], [0.0; 3]);
        assert!((p.force[2] - 0.5 * rho * d * 2.0 * 1.5 * 1.5).abs() < 1e-9 && p.force[0] == 0.0);
        let p = m.point(rho, d, t, [0.0; 3], [1.5, 0.0, 0.0], [0.0; 3]);
        assert!((p.force[0] - 0.5 * rho * PI * d * 0.4 * 1.5 * 1.5).abs() < 1e-9);
        let p = m.point(rho, d, t, [0.0; 3], [0.0; 3], [0.0, 2.0, 0.0]);
        assert!((p.force[1] - rho * PI * d * d / 4.0 * 1.8 * 2.0).abs() < 1e-9);
        assert!(
            (p.added_mass[1][1] - rho * PI * d * d / 4.0 * 0.8).abs() < 1e-12
                && (p.added_mass[0][0] - rho * PI * d * d / 4.0 * 0.25).abs() < 1e-12
        );
        let t = [0.6, 0.0, 0.8];
        let (v, uw) = ([0.1, -0.3, 0.2], [0.5, 0.2, -0.1]);
        let p = m.point(rho, d, t, v, uw, [0.0; 3]);
        let e = 1e-6;
        let scale = p
            .damping
            .iter()
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        for b in 0..3 {
            let (mut vp, mut vm) = (v, v);
            vp[b] += e;
            vm[b] -= e;
            for a in 0..3 {
                let fd = -(m.point(rho, d, t, vp, uw, [0.0; 3]).force[a]
                    - m.point(rho, d, t, vm, uw, [0.0; 3]).force[a])
                    / (2.0 * e);
                assert!(
                    (fd - p.damping[a][b]).abs() < 1e-6 * scale,
                    "R[{a}][{b}]: {fd} vs {}",
                    p.damping[a][b]
                );
            }
        }
        // the split evaluation gives the same force and Jacobians
        let f = m.force(rho, d, t, v, uw, [0.1, 0.2, -0.3]);
        let full = m.point(rho, d, t, v, uw, [0.1, 0.2, -0.3]);
        let (r, ma) = m.jacobians(rho, d, &f);
        assert_eq!(f.force, full.force);
        assert_eq!((r, ma), (full.damping, full.added_mass));
        let acc = [0.3, -0.1, 0.7];
        let direct: Vec<f64> = (0..3)
            .map(|k| (0..3).map(|j| ma[k][j] * acc[j]).sum())
            .collect();
        let quick = m.added_mass_times(rho, d, t, acc);
        for k in 0..3 {
            assert!((direct[k] - quick[k]).abs() < 1e-12);
        }
    }
}
