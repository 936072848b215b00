//! Water particle kinematics of the linear (Airy) wave field: velocity and acceleration at a
//! point and time, for Morison loads on mooring lines and platform members.
//!
//! For each component (a, ω, k, φ) of the field, with θ = ω t − k s + φ, s = x cos β + y
//! sin β, η_i = a cos θ and water depth h (finite):
//!
//! ```text
//! u_h = a ω C(z) cos θ          (along the direction of travel (cos β, sin β))
//! w   = −a ω S(z) sin θ
//! ∂u_h/∂t = −a ω² C(z) sin θ,   ∂w/∂t = −a ω² S(z) cos θ,
//! C(z) = cosh k(z + h) / sinh kh,   S(z) = sinh k(z + h) / sinh kh,
//! ```
//!
//! and C = S = e^{kz} in infinite depth; k from ω² = g k tanh kh (the field's components). These
//! satisfy continuity (∂u_h/∂s + ∂w/∂z = 0), the linear kinematic surface condition
//! w = ∂η/∂t at z = 0, and w = 0 on the bed. The sum over components is multiplied by the
//! field's ramp r(t) (as the elevation and the excitation; the ramp's own time derivative is left
//! out of ∂/∂t, which is exact once t ≥ T_r). The accelerations are the local ones ∂u/∂t
//! (linear theory: the convective part is second order).
//!
//! Above the mean level the linear expressions are extrapolations; [`Stretching`] says what is
//! used there: nothing (HydroDyn's default `WaveStMod = 0`: zero above z = 0), the z = 0 value
//! (vertical stretching, `WaveStMod = 1`), or Wheeler's stretching (`WaveStMod = 3`), which
//! evaluates the expressions at z′ = (z − η) h / (h + η) (z′ = z − η in infinite depth)
//! for z ≤ η. Points above the instantaneous surface η see no water in the three.

use super::{WaveField, WaveSpec};

/// What the kinematics above the mean water level are (module docs). Default [`Stretching::None`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stretching {
    /// Zero above z = 0 (HydroDyn `WaveStMod = 0`).
    #[default]
    None,
    /// The z = 0 value from z = 0 up to η (HydroDyn `WaveStMod = 1`).
    Vertical,
    /// Wheeler: the expressions at z′ = (z − η) h/(h + η) for z ≤ η
    /// (HydroDyn `WaveStMod = 3`).
    Wheeler,
}

/// Water velocity (m/s) and local acceleration ∂u/∂t (m/s²), world frame, z up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// u (m/s).
    pub velocity: [f64; 3],
    /// ∂u/∂t (m/s²).
    pub acceleration: [f64; 3],
}

/// k z below which a component's depth factors (≤ 2 e^{kz}) are taken as zero.
const DECAYED: f64 = -30.0;

/// (C, S) of the module docs at depth z (≤ 0 or stretched) for wavenumber k: finite depth h
/// written with decaying exponentials so that large kh does not overflow,
/// C = e^{kz} (1 + e^{−2k(z+h)}) / (1 − e^{−2kh}),
/// S = e^{kz} (1 − e^{−2k(z+h)}) / (1 − e^{−2kh}).
#[inline]
fn depth_factors(k: f64, z: f64, depth: Option<f64>) -> (f64, f64) {
    let e = (k * z).exp();
    match depth {
        None => (e, e),
        Some(h) => {
            let zb = (z + h).max(0.0);
            let d = -(-2.0 * k * h).exp_m1(); // 1 − e^{−2kh}, accurate for small kh too
            let b = (-2.0 * k * zb).exp();
            if d <= 0.0 {
                return (0.0, 0.0);
            }
            // e^{kz}(1 ± e^{−2k(z+h)}) with e^{kz} e^{−2k(z+h)} = e^{−kz−2kh}; for
            // z ≈ −h both terms are O(e^{−kh}), so use the product form throughout
            (e * (1.0 + b) / d, e * (1.0 - b) / d)
        }
    }
}

impl WaveField {
    /// Water velocity and acceleration at (x, y, z) and time t (module docs), `stretching` above
    /// the mean level. Zero in still water, above the instantaneous surface, below the bed, and
    /// for an imported record outside its time span. No allocation.
    pub fn kinematics(&self, x: f64, y: f64, z: f64, t: f64, stretching: Stretching) -> Kinematics {
        let mut out = Kinematics::default();
        if self.components().is_empty() {
            return out;
        }
        if let WaveSpec::Elevation { times, .. } = self.spec() {
            if !(t >= times[0] && t <= times[times.len() - 1]) {
                return out;
            }
        }
        let r = self.ramp().factor(t);
        if r == 0.0 {
            return out;
        }
        let depth = self.depth();
        if let Some(h) = depth {
            if z < -h {
                return out;
            }
        }
        let zeval = if z > 0.0 || stretching == Stretching::Wheeler {
            let eta = self.elevation(x, y, t);
            if z > eta {
                return out; // in the air
            }
            match stretching {
                Stretching::None => return out,
                Stretching::Vertical => 0.0f64.min(z),
                Stretching::Wheeler => match depth {
                    Some(h) => (z - eta) * h / (h + eta),
                    None => z - eta,
                },
            }
        } else {
            z
        };
        let (cb, sb) = (self.direction().cos(), self.direction().sin());
        let s = x * cb + y * sb;
        let (mut uh, mut w, mut ah, mut aw) = (0.0, 0.0, 0.0, 0.0);
        for c in self.components() {
            // a component decayed below e^{−30} ≈ 1e−13 at this depth (C, S ≤ 2 e^{kz})
            // adds nothing: skipped, with its exponentials and sin_cos (the deep nodes of a
            // mooring line in an irregular sea skip most of theirs)
            if c.k * zeval < DECAYED {
                continue;
            }
            let (cz, sz) = depth_factors(c.k, zeval, depth);
            let th = c.omega * t - c.k * s + c.phase;
            let (sin, cos) = th.sin_cos();
            let aw1 = c.amplitude * c.omega;
            let aw2 = aw1 * c.omega;
            uh += aw1 * cz * cos;
            w -= aw1 * sz * sin;
            ah -= aw2 * cz * sin;
            aw -= aw2 * sz * cos;
        }
        out.velocity = [r * uh * cb, r * uh * sb, r * w];
        out.acceleration = [r * ah * cb, r * ah * sb, r * aw];
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Ramp, Spectrum, WaveSpec};
    use super::*;
    use std::f64::consts::PI;

    const G: f64 = 9.81;

    fn regular(depth: Option<f64>, dir: f64) -> WaveField {
        WaveField::new(
            WaveSpec::Regular {
                height: 2.0,
                period: 8.0,
                direction: dir,
            },
            Ramp::none(),
            depth,
            G,
        )
        .unwrap()
    }

    /// Under the crest at t = 0 (θ = 0) of a regular wave, u_h = a ω coth(kh) at z = 0 and
    /// a ω / sinh(kh) at the bed, w = 0; a quarter period later u_h = 0 and w = −a ω (the
    /// surface falls), ∂u_h/∂t = −a ω² coth kh. Closed forms of Airy theory; tolerance
    /// round-off.
    #[test]
    fn test_waves_kinematics_regular_closed_forms() {
        let h = 30.0;
        let f = regular(Some(h), 0.0);
        let c = f.components()[0];
        let (a, w, k) = (c.amplitude, c.omega, c.k);
        let top = f.kinematics(0.0, 0.0, 0.0, 0.0, Stretching::None);
        assert!(
            (top.velocity[0] - a * w / (k * h).tanh()).abs() < 1e-12,
            "{top:?}"
        );
        assert!(top.velocity[2].abs() < 1e-12 && top.velocity[1] == 0.0);
        let bed = f.kinematics(0.0, 0.0, -h, 0.0, Stretching::None);
        assert!(
            (bed.velocity[0] - a * w / (k * h).sinh()).abs() < 1e-12,
            "{bed:?}"
        );
        assert!(bed.velocity[2].abs() < 1e-15, "w = 0 on the bed: {bed:?}");
        let q = f.kinematics(0.0, 0.0, 0.0, 2.0, Stretching::None); // T/4: θ = π/2
        assert!(
            q.velocity[0].abs() < 1e-12 && (q.velocity[2] + a * w).abs() < 1e-12,
            "{q:?}"
        );
        assert!(
            (q.acceleration[0] + a * w * w / (k * h).tanh()).abs() < 1e-12,
            "{q:?}"
        );
        assert_eq!(
            f.kinematics(0.0, 0.0, -h - 1.0, 0.0, Stretching::None),
            Kinematics::default()
        );
    }

    /// The fields satisfy continuity ∂u/∂x + ∂v/∂y + ∂w/∂z = 0, the surface condition
    /// w(z = 0) = ∂η/∂t, and a = ∂u/∂t, checked by central differences on a JONSWAP sea
    /// (40 components) at depth 50 m and infinite depth, travelling at 30°. Tolerance: the
    /// differences' truncation error, 1e-6 of the velocity scale.
    #[test]
    fn test_waves_kinematics_satisfy_continuity_and_surface_condition() {
        for depth in [Some(50.0), None] {
            let spec = WaveSpec::Irregular {
                spectrum: Spectrum::Jonswap { gamma: 3.3 },
                hs: 3.0,
                tp: 9.0,
                direction: PI / 6.0,
                seed: 7,
                n_frequencies: 40,
                omega_min: 0.3,
                omega_max: 2.0,
            };
            let f = WaveField::new(spec, Ramp::none(), depth, G).unwrap();
            let st = Stretching::None;
            let e = 1e-4;
            for &(x, y, z, t) in &[
                (3.0, -2.0, -5.0, 11.0),
                (-20.0, 7.0, -0.5, 40.3),
                (0.0, 0.0, -30.0, 3.3),
            ] {
                let k0 = f.kinematics(x, y, z, t, st);
                let ux = (f.kinematics(x + e, y, z, t, st).velocity[0]
                    - f.kinematics(x - e, y, z, t, st).velocity[0])
                    / (2.0 * e);
                let vy = (f.kinematics(x, y + e, z, t, st).velocity[1]
                    - f.kinematics(x, y - e, z, t, st).velocity[1])
                    / (2.0 * e);
                let wz = (f.kinematics(x, y, z + e, t, st).velocity[2]
                    - f.kinematics(x, y, z - e, t, st).velocity[2])
                    / (2.0 * e);
                let scale = k0
                    .velocity
                    .iter()
                    .chain(&k0.acceleration)
                    .fold(1e-3f64, |m, v| m.max(v.abs()));
                assert!(
                    (ux + vy + wz).abs() < 1e-6 * scale,
                    "{depth:?}: divergence {}",
                    ux + vy + wz
                );
                for d in 0..3 {
                    let dt = (f.kinematics(x, y, z, t + e, st).velocity[d]
                        - f.kinematics(x, y, z, t - e, st).velocity[d])
                        / (2.0 * e);
                    assert!(
                        (dt - k0.acceleration[d]).abs() < 1e-6 * scale,
                        "{depth:?}: ∂u{d}/∂t {dt} vs {}",
                        k0.acceleration[d]
                    );
                }
            }
            for &(x, y, t) in &[(3.0, -2.0, 11.0), (-20.0, 7.0, 40.3)] {
                let w0 = f.kinematics(x, y, 0.0, t, st).velocity[2];
                let deta = (f.elevation(x, y, t + e) - f.elevation(x, y, t - e)) / (2.0 * e);
                assert!(
                    (w0 - deta).abs() < 1e-6,
                    "{depth:?}: w(0) {w0} vs dη/dt {deta}"
                );
            }
        }
    }

    /// Deep water: finite depth h = 2000 m gives the infinite-depth kinematics (e^{kz}) to
    /// 1e-12 for a wave of 8 s (kh ≈ 126), and no overflow.
    #[test]
    fn test_waves_kinematics_deep_water_limit() {
        let (fin, inf) = (regular(Some(2000.0), 0.3), regular(None, 0.3));
        for &(z, t) in &[(0.0, 1.0), (-10.0, 2.5), (-60.0, 7.0)] {
            let (a, b) = (
                fin.kinematics(4.0, 1.0, z, t, Stretching::None),
                inf.kinematics(4.0, 1.0, z, t, Stretching::None),
            );
            for d in 0..3 {
                assert!(
                    (a.velocity[d] - b.velocity[d]).abs() < 1e-12
                        && (a.acceleration[d] - b.acceleration[d]).abs() < 1e-12,
                    "{a:?} {b:?}"
                );
            }
        }
    }

    /// Above the mean level: none gives 0, vertical gives the z = 0 values, Wheeler gives at the
    /// surface z = η the linear z = 0 values and at the bed the bed values; above η all are zero.
    #[test]
    fn test_waves_kinematics_stretching() {
        let h = 20.0;
        let f = regular(Some(h), 0.0);
        let t = 0.0; // crest at the origin: η = 1 m
        let eta = f.elevation(0.0, 0.0, t);
        assert!((eta - 1.0).abs() < 1e-12);
        let at0 = f.kinematics(0.0, 0.0, 0.0, t, Stretching::None);
        assert_eq!(
            f.kinematics(0.0, 0.0, 0.5, t, Stretching::None),
            Kinematics::default()
        );
        assert_eq!(f.kinematics(0.0, 0.0, 0.5, t, Stretching::Vertical), at0);
        let wh = f.kinematics(0.0, 0.0, eta, t, Stretching::Wheeler);
        for d in 0..3 {
            assert!((wh.velocity[d] - at0.velocity[d]).abs() < 1e-12);
        }
        let bed = f.kinematics(0.0, 0.0, -h, t, Stretching::Wheeler);
        assert_eq!(bed, f.kinematics(0.0, 0.0, -h, t, Stretching::None));
        for st in [Stretching::None, Stretching::Vertical, Stretching::Wheeler] {
            assert_eq!(
                f.kinematics(0.0, 0.0, eta + 0.01, t, st),
                Kinematics::default()
            );
        }
        // still water: nothing anywhere
        let still = WaveField::new(WaveSpec::Still, Ramp::none(), Some(h), G).unwrap();
        assert_eq!(
            still.kinematics(1.0, 2.0, -3.0, 4.0, Stretching::Wheeler),
            Kinematics::default()
        );
    }
}
