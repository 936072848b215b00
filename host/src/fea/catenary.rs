//! The elastic catenary with a grounded part (Irvine, *Cable Structures*, 1981; the equations of
//! MAP and MoorPy with no seabed friction): the closed-form static shape of a line of unstretched
//! length L, submerged weight w per unit length (N/m) and axial stiffness EA between an anchor
//! and a fairlead at horizontal distance X and height Z above it.
//!
//! With H the horizontal tension and V the fairlead's vertical force, a line that rests on the
//! seabed over the length L_B = L − V/w (possible when the anchor is on the seabed and V < wL):
//!
//! ```text
//! X = L_B + (H/w) asinh(V/H) + H L/EA,
//! Z = (H/w) (√(1 + (V/H)²) − 1) + V²/(2 EA w),
//! ```
//!
//! and a fully suspended line (V_a = V − wL the anchor's vertical force):
//!
//! ```text
//! X = (H/w) (asinh(V/H) − asinh(V_a/H)) + H L/EA,
//! Z = (H/w) (√(1 + (V/H)²) − √(1 + (V_a/H)²)) + (V L − w L²/2)/EA.
//! ```
//!
//! [`Catenary::solve`] finds (H, V) by Newton's method from the Peyrot–Goulois starting values;
//! [`Catenary::shape`] gives the position and the slope dr/ds at unstretched arc length s from the
//! anchor (the initial shape of a line before the finite-element static solve, and the
//! reference the static solve is checked against).

/// A solved elastic catenary (module docs), in the vertical plane of the line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenary {
    /// Horizontal tension H (N).
    pub h: f64,
    /// Vertical force at the fairlead V (N).
    pub v: f64,
    /// Unstretched length resting on the seabed L_B (m); 0 when suspended.
    pub grounded: f64,
    /// Unstretched length L (m).
    pub length: f64,
    /// Submerged weight per unstretched length w (N/m), > 0.
    pub weight: f64,
    /// Axial stiffness EA (N), > 0.
    pub ea: f64,
}

impl Catenary {
    /// (X, Z) of the module docs for (H, V), with seabed contact allowed when `seabed`.
    fn ends(h: f64, v: f64, l: f64, w: f64, ea: f64, seabed: bool) -> (f64, f64, f64) {
        if seabed && v < w * l {
            let v = v.max(0.0);
            let lb = l - v / w;
            let x = lb + h / w * (v / h).asinh() + h * l / ea;
            let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - 1.0) + v * v / (2.0 * ea * w);
            (x, z, lb)
        } else {
            let va = v - w * l;
            let x = h / w * ((v / h).asinh() - (va / h).asinh()) + h * l / ea;
            let z = h / w * ((1.0 + (v / h).powi(2)).sqrt() - (1.0 + (va / h).powi(2)).sqrt())
                + (v * l - w * l * l / 2.0) / ea;
            (x, z, 0.0)
        }
    }

    /// Solves for (H, V) given the fairlead's horizontal distance `x` > 0 and height `z` above
    /// the anchor, the unstretched length, the submerged weight per length w > 0 and EA;
    /// `seabed`: the anchor lies on the seabed, so the line may rest on it. Errors name what is
    /// impossible (a line too short to reach even stretched, no convergence).
    pub fn solve(
        x: f64,
        z: f64,
        length: f64,
        w: f64,
        ea: f64,
        seabed: bool,
    ) -> Result<Catenary, String> {
        if !(x > 0.0 && length > 0.0 && w > 0.0 && ea > 0.0 && z.is_finite()) {
            return Err(format!(
                "catenary: needs a horizontal span > 0 (got {x}), a length > 0 ({length}), a \
                 submerged weight > 0 ({w} N/m) and EA > 0 ({ea} N)"
            ));
        }
        let chord = (x * x + z * z).sqrt();
        // Peyrot & Goulois starting values
        let l0 = if length * length > chord * chord {
            (3.0 * ((length * length - z * z) / (x * x) - 1.0)).sqrt()
        } else {
            0.2
        };
        let l0 = if l0.is_finite() && l0 > 1e-3 { l0 } else { 0.2 };
        let mut h = (w * x / (2.0 * l0)).abs().max(1e-6 * w * length);
        let mut v = w / 2.0 * (z / l0.tanh() + length);
        let scale = chord.max(1.0);
        for _ in 0..200 {
            let (fx, fz, _) = Catenary::ends(h, v, length, w, ea, seabed);
            let (rx, rz) = (fx - x, fz - z);
            if rx.abs().max(rz.abs()) < 1e-12 * scale {
                let (_, _, lb) = Catenary::ends(h, v, length, w, ea, seabed);
                return Ok(Catenary {
                    h,
                    v,
                    grounded: lb,
                    length,
                    weight: w,
                    ea,
                });
            }
            // numerical Jacobian (the kink at V = wL is handled by the damped update)
            let (dh, dv) = (
                1e-7 * h.max(1.0),
                1e-7 * v.abs().max(w * length * 1e-3).max(1.0),
            );
            let (xh, zh, _) = Catenary::ends(h + dh, v, length, w, ea, seabed);
            let (xv, zv, _) = Catenary::ends(h, v + dv, length, w, ea, seabed);
            let (a, b, c, d) = (
                (xh - fx) / dh,
                (xv - fx) / dv,
                (zh - fz) / dh,
                (zv - fz) / dv,
            );
            let det = a * d - b * c;
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let mut sh = -(d * rx - b * rz) / det;
            let mut sv = -(-c * rx + a * rz) / det;
            // keep H > 0: at most halve it per iteration
            if h + sh < 0.5 * h {
                let f = 0.5 * h / -sh;
                sh *= f;
                sv *= f;
            }
            h += sh;
            v += sv;
        }
        Err(format!(
            "catenary: no static shape found for a {length} m line spanning {x} m horizontally \
             and {z} m vertically (too short, or too taut for EA = {ea} N)"
        ))
    }

    /// The fairlead tension √(H² + V²) (N).
    pub fn fairlead_tension(&self) -> f64 {
        (self.h * self.h + self.v * self.v).sqrt()
    }

    /// Horizontal distance from the anchor to the touchdown point (m), 0 when suspended.
    pub fn touchdown(&self) -> f64 {
        self.grounded * (1.0 + self.h / self.ea)
    }

    /// (horizontal, vertical) position relative to the anchor and the slope (dx/ds, dz/ds) at
    /// unstretched arc length s ∈ [0, L] from the anchor.
    pub fn shape(&self, s: f64) -> ([f64; 2], [f64; 2]) {
        let (h, w, ea, lb) = (self.h, self.weight, self.ea, self.grounded);
        if lb > 0.0 {
            if s <= lb {
                return ([s * (1.0 + h / ea), 0.0], [1.0 + h / ea, 0.0]);
            }
            let sig = s - lb;
            let vs = w * sig;
            let t = (h * h + vs * vs).sqrt();
            let x = lb * (1.0 + h / ea) + h / w * (vs / h).asinh() + h * sig / ea;
            let z = h / w * ((1.0 + (vs / h).powi(2)).sqrt() - 1.0) + w * sig * sig / (2.0 * ea);
            ([x, z], [h / t + h / ea, vs / t + vs / ea])
        } else {
            let va = self.v - w * self.length;
            let vs = va + w * s;
            let t = (h * h + vs * vs).sqrt();
            let x = h / w * ((vs / h).asinh() - (va / h).asinh()) + h * s / ea;
            let z = h / w * ((1.0 + (vs / h).powi(2)).sqrt() - (1.0 + (va / h).powi(2)).sqrt())
                + (va * s + w * s * s / 2.0) / ea;
            ([x, z], [h / t + h / ea, vs / t + vs / ea])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The solution reproduces its own ends (X, Z) through the shape at s = L, the slope is the
    /// derivative of the shape (central differences), and the inextensible, fully suspended
    /// limit matches the classical catenary z = a(cosh(x/a) − 1) with a = H/w.
    #[test]
    fn test_fea_catenary_consistent_shape() {
        let (w, ea) = (1066.0, 7.536e8);
        for &(x, z, l, seabed) in &[
            (796.7, 186.0, 835.35, true),
            (700.0, 186.0, 835.35, true),
            (600.0, 300.0, 700.0, false),
        ] {
            let c = Catenary::solve(x, z, l, w, ea, seabed).unwrap();
            let ([xe, ze], _) = c.shape(l);
            assert!(
                (xe - x).abs() < 1e-8 * x && (ze - z).abs() < 1e-8 * x,
                "{c:?}: end ({xe}, {ze}) vs ({x}, {z})"
            );
            for s in [0.1 * l, 0.5 * l, 0.93 * l] {
                let e = 1e-4;
                let (p, d) = (c.shape(s + e).0, c.shape(s - e).0);
                let slope = c.shape(s).1;
                for k in 0..2 {
                    assert!(
                        ((p[k] - d[k]) / (2.0 * e) - slope[k]).abs() < 1e-6,
                        "slope at {s}"
                    );
                }
            }
            assert!((c.v - w * (l - c.grounded)).abs() < 1e-6 * c.v || c.grounded == 0.0);
        }
        // inextensible, suspended: z at the fairlead end from the anchor at the catenary's vertex
        let c = Catenary::solve(100.0, 60.0, 150.0, 10.0, 1e15, true).unwrap();
        let a = c.h / 10.0;
        let ([x, z], _) = c.shape(150.0);
        assert!(c.grounded > 0.0);
        let xs = x - c.grounded;
        assert!(
            (z - a * ((xs / a).cosh() - 1.0)).abs() < 1e-6,
            "{z} vs {}",
            a * ((xs / a).cosh() - 1.0)
        );
        assert!(
            Catenary::solve(100.0, 60.0, 100.0, 10.0, 1e15, true).is_err(),
            "an inextensible line shorter than the chord"
        );
    }
}
