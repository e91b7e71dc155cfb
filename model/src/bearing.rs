//! Rolling bearings of the output shafts (paper eq 18).

use crate::math::powf;

/// One bearing law along one axis, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingLaw {
    /// Stiffness coefficient K, N/m^n.
    pub stiffness: f64,
    /// Exponent n.
    pub exponent: f64,
    /// Clearance b, m (negative: preload p = -b).
    pub clearance: f64,
}

impl BearingLaw {
    /// Eq 18: the reaction A(x) (N, positive for positive x: it acts on the shaft as -A) and
    /// its tangent dA/dx (N/m).
    ///
    /// With clearance b >= 0: A = K sign(x) (|x| - b)^n for |x| > b, zero inside.
    /// With preload p = -b > 0: A = K [(x + p)^n - (p - x)^n], each bracket zero when negative,
    /// which has the finite stiffness 2 n K p^(n-1) at x = 0.
    pub fn reaction(&self, x: f64) -> (f64, f64) {
        let (k, n, b) = (self.stiffness, self.exponent, self.clearance);
        let term = |d: f64| -> (f64, f64) {
            if d > 0.0 {
                let p = powf(d, n - 1.0);
                (k * p * d, k * n * p)
            } else {
                (0.0, 0.0)
            }
        };
        if b >= 0.0 {
            let (f, df) = term(x.abs() - b);
            (f.copysign(x), df)
        } else {
            let p = -b;
            let (f1, d1) = term(x + p);
            let (f2, d2) = term(p - x);
            (f1 - f2, d1 + d2)
        }
    }
}
