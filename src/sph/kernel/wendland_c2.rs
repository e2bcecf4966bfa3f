//! Wendland C2 kernel (Wendland 1995), the default (REFERENCES.md 5.1).

use super::Kernel;

/// Wendland C2 in 2D: `W = a_D (1 - q/2)^4 (2q + 1)`, `a_D = 7/(4 pi h^2)`, `q = r/h <= 2`;
/// `(1/r) dW/dr = -5 a_D / h^2 (1 - q/2)^3`.
#[derive(Debug, Clone, Copy)]
pub struct WendlandC2 {
    h: f64,
    inv_h: f64,
    a_d: f64,
    f_coef: f64,
}

impl Kernel for WendlandC2 {
    fn with_h(h_m: f64) -> Self {
        let a_d = 7.0 / (4.0 * std::f64::consts::PI * h_m * h_m);
        Self {
            h: h_m,
            inv_h: 1.0 / h_m,
            a_d,
            f_coef: -5.0 * a_d / (h_m * h_m),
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
        let s = 1.0 - 0.5 * q;
        let s2 = s * s;
        self.a_d * s2 * s2 * (2.0 * q + 1.0)
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        let s = 1.0 - 0.5 * r * self.inv_h;
        if s <= 0.0 {
            return 0.0;
        }
        self.f_coef * s * s * s
    }
}
