//! An airfoil polar: the lift, drag and pitching-moment coefficients of a section against its
//! angle of attack α (one Reynolds number, steady), interpolated linearly in α (AeroDyn's
//! `InterpOrd = 1`) over a table that covers −180° … 180°; an α outside the table is wrapped
//! into it (α − 2π k).

/// A steady polar (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Polar {
    /// Angles of attack (rad), strictly increasing.
    pub alpha: Vec<f64>,
    /// Lift, drag and pitching-moment (about the quarter chord) coefficients.
    pub cl: Vec<f64>,
    /// Drag coefficients C_d, one per angle.
    pub cd: Vec<f64>,
    /// Pitching-moment coefficients C_m about the quarter chord (nose up positive), one per
    /// angle.
    pub cm: Vec<f64>,
}

/// (C_l, C_d, C_m) at one angle of attack.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient C_l (normal to the relative flow).
    pub cl: f64,
    /// Drag coefficient C_d (along the relative flow).
    pub cd: f64,
    /// Pitching-moment coefficient C_m about the quarter chord.
    pub cm: f64,
}

impl Polar {
    /// A polar from its columns; errors say what is wrong (fewer than two rows, lengths that
    /// differ, α not strictly increasing, a value not finite).
    pub fn new(alpha: Vec<f64>, cl: Vec<f64>, cd: Vec<f64>, cm: Vec<f64>) -> Result<Polar, String> {
        if alpha.len() < 2 {
            return Err(format!(
                "a polar needs at least two angles of attack, it has {}",
                alpha.len()
            ));
        }
        if cl.len() != alpha.len() || cd.len() != alpha.len() || cm.len() != alpha.len() {
            return Err(format!(
                "the columns differ in length: α {}, Cl {}, Cd {}, Cm {}",
                alpha.len(),
                cl.len(),
                cd.len(),
                cm.len()
            ));
        }
        for (name, col) in [("alpha", &alpha), ("Cl", &cl), ("Cd", &cd), ("Cm", &cm)] {
            if let Some(i) = col.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "{name} of row {} is {}: every value must be finite",
                    i + 1,
                    col[i]
                ));
            }
        }
        if let Some(i) = alpha.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(format!(
                "alpha must increase strictly: row {} ({}°) is not above row {} ({}°)",
                i + 2,
                alpha[i + 1].to_degrees(),
                i + 1,
                alpha[i].to_degrees()
            ));
        }
        Ok(Polar { alpha, cl, cd, cm })
    }

    /// The coefficients at α (rad), linear between rows; α is first wrapped by multiples
    /// of 2π into [α₀, α₀ + 2π) of the table's first angle α₀, and held at the last row
    /// beyond it.
    pub fn at(&self, alpha: f64) -> Coefficients {
        let a0 = self.alpha[0];
        let two_pi = 2.0 * std::f64::consts::PI;
        let a = if alpha < a0 || alpha >= a0 + two_pi {
            alpha - two_pi * ((alpha - a0) / two_pi).floor()
        } else {
            alpha
        };
        let n = self.alpha.len();
        if a >= self.alpha[n - 1] {
            return Coefficients {
                cl: self.cl[n - 1],
                cd: self.cd[n - 1],
                cm: self.cm[n - 1],
            };
        }
        // the row below a (the table is strictly increasing)
        let i = self
            .alpha
            .partition_point(|&x| x <= a)
            .saturating_sub(1)
            .min(n - 2);
        let f = (a - self.alpha[i]) / (self.alpha[i + 1] - self.alpha[i]);
        let lerp = |c: &[f64]| c[i] + f * (c[i + 1] - c[i]);
        Coefficients {
            cl: lerp(&self.cl),
            cd: lerp(&self.cd),
            cm: lerp(&self.cm),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows are returned at their angles, midpoints are averages, angles wrap by 2π; bad tables
    /// are refused with what is wrong.
    #[test]
    fn test_aero_polar_interpolation_and_errors() {
        let d = |x: f64| x.to_radians();
        let p = Polar::new(
            vec![d(-180.0), d(0.0), d(10.0), d(180.0)],
            vec![0.0, 0.2, 1.2, 0.0],
            vec![0.1, 0.01, 0.02, 0.1],
            vec![0.0, -0.05, -0.06, 0.0],
        )
        .unwrap();
        assert_eq!(p.at(d(10.0)).cl, 1.2);
        assert!((p.at(d(5.0)).cl - 0.7).abs() < 1e-12 && (p.at(d(5.0)).cd - 0.015).abs() < 1e-12);
        assert!((p.at(d(5.0) + 2.0 * std::f64::consts::PI).cl - 0.7).abs() < 1e-12);
        assert!((p.at(d(-355.0)).cl - 0.7).abs() < 1e-12);
        assert!(
            Polar::new(vec![0.0, 0.0], vec![0.0; 2], vec![0.0; 2], vec![0.0; 2])
                .unwrap_err()
                .contains("increase strictly")
        );
        assert!(Polar::new(
            vec![0.0, 1.0],
            vec![0.0, f64::NAN],
            vec![0.0; 2],
            vec![0.0; 2]
        )
        .unwrap_err()
        .contains("Cl of row 2"));
        assert!(Polar::new(vec![0.0], vec![0.0], vec![0.0], vec![0.0])
            .unwrap_err()
            .contains("at least two"));
    }
}
