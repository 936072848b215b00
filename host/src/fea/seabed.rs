//! Seabed contact of a line lying on a flat seabed at z = −h (MoorDyn's model, with friction):
//!
//! - normal: a penalty spring and damper on the penetration δ = −h − z > 0, per unit length
//!   f_n = max(0, (k_b p(δ) − c_b ż p′(δ)) d) (no adhesion), k_b (`[seabed] stiffness`, Pa/m =
//!   N/m³ per metre of diameter) and c_b (`damping`, Pa·s/m); MoorDyn's `kbot`, `cbot`. The
//!   spring is smoothed over the first [`CONTACT_SMOOTHING`] of penetration, p(δ) = δ²/(2δ₀) for
//!   δ < δ₀ and δ − δ₀/2 beyond (the damper fades in with p′), and the force's floor at zero
//!   too, f_n = g(raw) with
//!   g(x) = x²/(2ε) below ε = k δ₀ d/2 and x − ε/2 above (continuous stiffness and damping, so
//!   that Newton's iterations do not chatter as points of a line touch down and lift off; it
//!   lowers the seabed by about δ₀ = 2 mm);
//! - friction: a smooth regularization of Coulomb's law on the horizontal velocity v_h,
//!   f_f = −μ f_n v_h / √(|v_h|² + v_s²), μ = `friction` (dimensionless), v_s =
//!   `friction_velocity` (m/s): viscous (μ f_n / v_s) well below v_s, Coulomb (μ f_n) above.
//!
//! Jacobians (per unit length): K_zz = k_b d, R_zz = c_b d while in contact, and the friction's
//! R_h = μ f_n (I − v̂v̂ᵀ |v_h|²/(|v_h|² + v_s²)) / √(|v_h|² + v_s²) on the horizontal block.

/// Seabed parameters (module docs). Defaults: stiffness 3e6 Pa/m and damping 3e5 Pa·s/m
/// (the OC4 and VolturnUS-S MoorDyn inputs), no friction, friction velocity 0.01 m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seabed {
    /// Seabed level z = −depth (m).
    pub depth: f64,
    /// k_b (Pa/m).
    pub stiffness: f64,
    /// c_b (Pa·s/m).
    pub damping: f64,
    /// μ.
    pub friction: f64,
    /// v_s (m/s).
    pub friction_velocity: f64,
}

/// Default seabed stiffness (Pa/m): MoorDyn's `kbot` in the OC4 and VolturnUS-S decks.
pub const DEFAULT_STIFFNESS: f64 = 3.0e6;
/// Default seabed damping (Pa·s/m): MoorDyn's `cbot` in the same decks.
pub const DEFAULT_DAMPING: f64 = 3.0e5;
/// Penetration δ₀ over which the contact stiffness rises from 0 to k_b (m).
pub const CONTACT_SMOOTHING: f64 = 0.002;
/// Default friction regularization velocity (m/s).
pub const DEFAULT_FRICTION_VELOCITY: f64 = 0.01;

/// The contact force per unit length on a point of a line and its Jacobians.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Force per unit length (N/m).
    pub force: [f64; 3],
    /// −∂f/∂z (N/m²), the vertical stiffness.
    pub k_zz: f64,
    /// −∂f/∂ż (N·s/m²).
    pub r_zz: f64,
    /// −∂f_h/∂v_h (2 × 2, N·s/m²).
    pub r_h: [[f64; 2]; 2],
}

impl Seabed {
    /// The contact of a point at height `z` moving with `v`, on a line of diameter `d`: zero
    /// above the seabed.
    pub fn contact(&self, z: f64, v: [f64; 3], d: f64) -> Contact {
        let pen = -self.depth - z;
        if pen <= 0.0 {
            return Contact::default();
        }
        let d0 = CONTACT_SMOOTHING;
        let (p, dp, ddp) = if pen < d0 {
            (pen * pen / (2.0 * d0), pen / d0, 1.0 / d0)
        } else {
            (pen - 0.5 * d0, 1.0, 0.0)
        };
        // the damping enters with the spring's smoothing factor p′(δ), so that the force is
        // continuous where a moving point reaches the seabed
        let raw = (self.stiffness * p - self.damping * v[2] * dp) * d;
        if raw <= 0.0 {
            return Contact::default();
        }
        // no adhesion, smoothly: f_n = g(raw) with g(x) = x²/(2ε) below ε = k δ₀ d / 2, x − ε/2
        // above (the damping of a point lifting off fades out instead of switching off)
        let eps = 0.5 * self.stiffness * d0 * d;
        let (fn_raw, dg) = if raw < eps {
            (raw * raw / (2.0 * eps), raw / eps)
        } else {
            (raw - 0.5 * eps, 1.0)
        };
        let k_zz = dg * (self.stiffness * dp - self.damping * v[2] * ddp) * d;
        let mut c = Contact {
            force: [0.0, 0.0, fn_raw],
            k_zz,
            r_zz: dg * self.damping * dp * d,
            r_h: [[0.0; 2]; 2],
        };
        if self.friction > 0.0 {
            let vs2 = self.friction_velocity * self.friction_velocity;
            let v2 = v[0] * v[0] + v[1] * v[1];
            let root = (v2 + vs2).sqrt();
            let g = self.friction * fn_raw / root;
            c.force[0] = -g * v[0];
            c.force[1] = -g * v[1];
            let inv = 1.0 / (v2 + vs2);
            for a in 0..2 {
                for b in 0..2 {
                    c.r_h[a][b] = g * ((a == b) as u8 as f64 - v[a] * v[b] * inv);
                }
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Above the seabed nothing; in contact f_n = k (δ − δ₀/2) d, and the smoothed spring below
    /// δ₀; friction saturates at μ f_n when sliding
    /// fast and is viscous (μ f_n / v_s) when slow; the Jacobians match central differences.
    #[test]
    fn test_fea_seabed_contact_and_friction() {
        let s = Seabed {
            depth: 200.0,
            stiffness: 3e6,
            damping: 3e5,
            friction: 0.5,
            friction_velocity: 0.01,
        };
        let d = 0.1;
        assert_eq!(s.contact(-199.0, [1.0, 0.0, 0.0], d), Contact::default());
        let c = s.contact(-200.01, [0.0, 0.0, 0.0], d);
        let eps = 0.5 * 3e6 * CONTACT_SMOOTHING * d;
        assert!(
            (c.force[2] - (3e6 * (0.01 - CONTACT_SMOOTHING / 2.0) * d - eps / 2.0)).abs() < 1e-6
        );
        // continuous at the surface even for a point moving down fast
        assert!(s.contact(-200.0 - 1e-12, [0.0, 0.0, -1.0], d).force[2] < 1e-3);
        let fast = s.contact(-200.01, [10.0, 0.0, 0.0], d);
        assert!((fast.force[0] + 0.5 * fast.force[2]).abs() < 1e-4 * fast.force[2]);
        let slow = s.contact(-200.01, [1e-5, 0.0, 0.0], d);
        assert!((slow.force[0] + 0.5 * slow.force[2] * 1e-5 / 0.01).abs() < 1e-6 * slow.force[2]);
        // Jacobians, in the full contact and in the smoothed bands
        for (z, vz) in [(-200.02, 0.001), (-200.0005, 0.0), (-200.003, 0.05)] {
            let v = [0.004, -0.003, vz];
            let c = s.contact(z, v, d);
            let e = 1e-8;
            let kz =
                -(s.contact(z + e, v, d).force[2] - s.contact(z - e, v, d).force[2]) / (2.0 * e);
            assert!(
                (kz - c.k_zz).abs() < 1e-5 * c.k_zz.max(1.0),
                "z {z}: k {kz} vs {}",
                c.k_zz
            );
            let (mut vp, mut vm) = (v, v);
            vp[2] += e;
            vm[2] -= e;
            let rz = -(s.contact(z, vp, d).force[2] - s.contact(z, vm, d).force[2]) / (2.0 * e);
            assert!(
                (rz - c.r_zz).abs() < 1e-5 * c.r_zz.max(1.0),
                "z {z}: r {rz} vs {}",
                c.r_zz
            );
        }
        let (z, v) = (-200.02, [0.004, -0.003, 0.001]);
        let c = s.contact(z, v, d);
        let e = 1e-7;
        for a in 0..2 {
            for b in 0..2 {
                let (mut vp, mut vm) = (v, v);
                vp[b] += e;
                vm[b] -= e;
                let fd = -(s.contact(z, vp, d).force[a] - s.contact(z, vm, d).force[a]) / (2.0 * e);
                assert!(
                    (fd - c.r_h[a][b]).abs() < 1e-5 * c.r_h[0][0],
                    "r_h[{a}][{b}] {fd} vs {}",
                    c.r_h[a][b]
                );
            }
        }
    }
}
