//! The study's kernel with a monotonic gradient (BRIEF eq. 17-18).

use super::Kernel;

/// `W = C (2 - q)^3 / ((2/3 + q)(14/3 - q))`, `q = r/h <= 2`, with
/// `1/C = (8/9) pi h^2 (29 + (16/3)(12 ln 2 - 7 ln 7))` (BRIEF eq. 18).
#[derive(Debug, Clone, Copy)]
pub struct Vaughan {
    h: f64,
    inv_h: f64,
    c: f64,
}

impl Vaughan {
    /// The normalisation constant C of BRIEF eq. 18 for smoothing length `h_m`.
    pub fn normalisation(h_m: f64) -> f64 {
        let inv = (8.0 / 9.0)
            * std::f64::consts::PI
            * h_m
            * h_m
            * (29.0 + (16.0 / 3.0) * (12.0 * 2f64.ln() - 7.0 * 7f64.ln()));
        1.0 / inv
    }
}

impl Kernel for Vaughan {
    fn with_h(h_m: f64) -> Self {
        Self {
            h: h_m,
            inv_h: 1.0 / h_m,
            c: Self::normalisation(h_m),
        }
    }
    fn h(&self) -> f64 {
        self.h
    }
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let s = 2.0 - q;
        self.c * s * s * s / ((2.0 / 3.0 + q) * (14.0 / 3.0 - q))
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        // f = s^3 / g, g = (2/3 + q)(14/3 - q), g' = 4 - 2q, s = 2 - q:
        // f' = -s^2 (3 g + s g') / g^2
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let s = 2.0 - q;
        let g = (2.0 / 3.0 + q) * (14.0 / 3.0 - q);
        let dfdq = -s * s * (3.0 * g + s * (4.0 - 2.0 * q)) / (g * g);
        self.c * self.inv_h * dfdq / r
    }
}
