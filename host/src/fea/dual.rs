//! Forward-mode dual numbers with N derivative directions, x = v + Σₖ dₖ εₖ (εᵢεⱼ = 0): an
//! expression evaluated on them carries its exact first derivatives along, so the corotational
//! beam gets its deformation gradient B = ∂d/∂q in one pass of the same code that computes d
//! ([`super::corotational_beam`]).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// v + Σₖ dₖ εₖ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// The derivatives along the N directions.
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant (no derivatives).
    #[inline]
    pub fn constant(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }

    /// The variable of direction `k` at value v (∂/∂xₖ = 1).
    #[inline]
    pub fn variable(v: f64, k: usize) -> Self {
        let mut d = [0.0; N];
        d[k] = 1.0;
        Dual { v, d }
    }

    /// f(x) with f(v) = `value` and f′(v) = `slope`: the chain rule.
    #[inline]
    fn chain(self, value: f64, slope: f64) -> Self {
        let mut d = self.d;
        for x in d.iter_mut() {
            *x *= slope;
        }
        Dual { v: value, d }
    }

    /// √x (x > 0).
    #[inline]
    pub fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }

    /// atan2(self, x): d atan2(y, x) = (x dy − y dx)/(x² + y²).
    #[inline]
    pub fn atan2(self, x: Self) -> Self {
        let (y, xv) = (self.v, x.v);
        let r2 = xv * xv + y * y;
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = (xv * self.d[k] - y * x.d[k]) / r2;
        }
        Dual { v: y.atan2(xv), d }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for k in 0..N {
            self.d[k] += o.d[k];
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for k in 0..N {
            self.d[k] -= o.d[k];
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = self.d[k] * o.v + self.v * o.d[k];
        }
        Dual { v: self.v * o.v, d }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = (self.d[k] - q * o.d[k]) * inv;
        }
        Dual { v: q, d }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.chain(-self.v, -1.0)
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        self.chain(self.v * s, s)
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, s: f64) -> Self {
        self.v += s;
        self
    }
}

/// A 3-vector of duals.
pub type V3<const N: usize> = [Dual<N>; 3];

/// The dot product a·b of two dual 3-vectors (value and derivatives by the product rule).
#[inline]
pub fn dot<const N: usize>(a: &V3<N>, b: &V3<N>) -> Dual<N> {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The cross product a × b of two dual 3-vectors (right-handed; derivatives by the product
/// rule).
#[inline]
pub fn cross<const N: usize>(a: &V3<N>, b: &V3<N>) -> V3<N> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a / |a|.
#[inline]
pub fn normalized<const N: usize>(a: &V3<N>) -> V3<N> {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each operation's derivative against a central difference of the same f64 expression.
    #[test]
    fn test_dual_derivatives_match_finite_differences() {
        let f = |x: Dual<2>, y: Dual<2>| ((x * y + x / y).sqrt() - (-y)).atan2(x * 3.0 + 1.0);
        let g = |x: f64, y: f64| ((x * y + x / y).sqrt() + y).atan2(3.0 * x + 1.0);
        let (x, y) = (0.7, 1.3);
        let r = f(Dual::variable(x, 0), Dual::variable(y, 1));
        let h = 1e-6;
        assert!((r.v - g(x, y)).abs() < 1e-15);
        assert!(
            (r.d[0] - (g(x + h, y) - g(x - h, y)) / (2.0 * h)).abs() < 1e-9,
            "{:?}",
            r.d
        );
        assert!(
            (r.d[1] - (g(x, y + h) - g(x, y - h)) / (2.0 * h)).abs() < 1e-9,
            "{:?}",
            r.d
        );
    }
}
