//! Cubic spline kernel (Monaghan and Lattanzio 1985), BRIEF eq. 15.

use super::Kernel;

/// Cubic spline in 2D, `C = 10/(7 pi h^2)`:
/// `W = C (1 - 1.5 q^2 + 0.75 q^3)` for `q <= 1`, `C/4 (2 - q)^3` for `1 < q <= 2`.
#[derive(Debug, Clone, Copy)]
pub struct CubicSpline {
    pub(crate) h: f64,
    pub(crate) inv_h: f64,
    pub(crate) c: f64,
}

impl Kernel for CubicSpline {
    fn with_h(h_m: f64) -> Self {
        Self {
            h: h_m,
            inv_h: 1.0 / h_m,
            c: 10.0 / (7.0 * std::f64::consts::PI * h_m * h_m),
        }
    }
    fn h(&self) -> f64 {
        self.h
    }
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q <= 1.0 {
            self.c * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let s = 2.0 - q;
            0.25 * self.c * s * s * s
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // dW/dr = C/h (-3 q + 2.25 q^2) for q <= 1, -0.75 C/h (2 - q)^2 for 1 < q < 2
        let q = r * self.inv_h;
        let dwdq = if q <= 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            let s = 2.0 - q;
            -0.75 * s * s
        } else {
            return 0.0;
        };
        self.c * self.inv_h * dwdq / r
    }
}
