//! Cubic spline with the Thomas-Couchman gradient (BRIEF eq. 16).

use super::{CubicSpline, Kernel};

/// The cubic spline whose gradient `dW/dq` is held at its value at `q = 2/3` (`-C`) for
/// `q < 2/3`, so that close pairs still repel (stops pairing). `W` itself is the cubic spline.
#[derive(Debug, Clone, Copy)]
pub struct CubicSplineTc(CubicSpline);

impl Kernel for CubicSplineTc {
    fn with_h(h_m: f64) -> Self {
        Self(CubicSpline::with_h(h_m))
    }
    fn h(&self) -> f64 {
        self.0.h
    }
    #[inline(always)]
    fn w(&self, r: f64) -> f64 {
        self.0.w(r)
    }
    #[inline(always)]
    fn grad_factor(&self, r: f64) -> f64 {
        let q = r * self.0.inv_h;
        if q < 2.0 / 3.0 {
            -self.0.c * self.0.inv_h / r
        } else {
            self.0.grad_factor(r)
        }
    }
}
