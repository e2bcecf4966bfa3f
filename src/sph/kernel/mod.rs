//! SPH kernels in 2D (support radius 2h), BRIEF eq. 15-18 and REFERENCES.md section 5.1.
//!
//! A kernel gives `W(r)` and the gradient factor `F(r) = (1/r) dW/dr`, so that
//! `grad_a W_ab = F(r_ab) r_ab` (pointing from a to b since `F <= 0`). The force loops call
//! [`Kernel::grad_factor`] only, monomorphised on the kernel type, so the default kernel's
//! inner loop has no dispatch.

mod cubic_spline;
mod cubic_spline_tc;
mod vaughan;
mod wendland_c2;

pub use cubic_spline::CubicSpline;
pub use cubic_spline_tc::CubicSplineTc;
pub use vaughan::Vaughan;
pub use wendland_c2::WendlandC2;

/// A radially symmetric 2D smoothing kernel with support radius `2h`.
pub trait Kernel: Copy + Send + Sync + std::fmt::Debug {
    /// The kernel for smoothing length `h_m` (metres).
    fn with_h(h_m: f64) -> Self;
    /// The smoothing length h, m.
    fn h(&self) -> f64;
    /// `W(r)`, 1/m^2.
    fn w(&self, r: f64) -> f64;
    /// `(1/r) dW/dr`, 1/m^4 (non-positive; used as `grad_a W = F r_ab`). `r > 0`.
    fn grad_factor(&self, r: f64) -> f64;
    /// Support radius `2h`, m.
    fn support(&self) -> f64 {
        2.0 * self.h()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integral of W over the plane by the midpoint rule in r (2 pi r W(r) dr), 200k intervals:
    /// the rule's error is O(dr^2) ~ 1e-10 for these piecewise-smooth kernels.
    fn integral<K: Kernel>(k: &K) -> f64 {
        let n = 200_000;
        let dr = k.support() / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * std::f64::consts::PI * r * k.w(r) * dr
            })
            .sum()
    }

    /// `F(r) = W'(r)/r` against a central difference of `W` (step 1e-6 h: error ~1e-12 relative).
    /// Thomas-Couchman is excluded: its gradient is deliberately not W's derivative for q < 2/3.
    fn check_gradient<K: Kernel>(k: &K) {
        let h = k.h();
        for i in 1..200 {
            let r = i as f64 * 0.01 * h;
            let e = 1e-6 * h;
            let dw = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            let f = k.grad_factor(r) * r;
            assert!(
                (dw - f).abs() <= 1e-6 * (1.0 + dw.abs()) * k.w(0.0),
                "{k:?} r={r} dW/dr={dw} F r={f}"
            );
        }
    }

    #[test]
    fn kernel_integrates_to_one() {
        // REFERENCES.md 5.1 (normalisations verified numerically there); BRIEF eq. 18 for Vaughan.
        for h in [0.013, 1.0, 2.5] {
            for (name, v) in [
                ("wendland", integral(&WendlandC2::with_h(h))),
                ("cubic", integral(&CubicSpline::with_h(h))),
                ("cubic-tc", integral(&CubicSplineTc::with_h(h))),
                ("vaughan", integral(&Vaughan::with_h(h))),
            ] {
                assert!((v - 1.0).abs() < 1e-6, "{name} h={h}: integral {v}");
            }
        }
    }

    #[test]
    fn kernel_gradient_is_derivative_of_w() {
        check_gradient(&WendlandC2::with_h(0.7));
        check_gradient(&CubicSpline::with_h(0.7));
        check_gradient(&Vaughan::with_h(0.7));
    }

    #[test]
    fn kernel_vanishes_at_support_and_gradient_nonpositive() {
        let h = 0.3;
        type Eval<'a> = Box<dyn Fn(f64) -> (f64, f64) + 'a>;
        let ks: [Eval<'_>; 4] = [
            Box::new(|r| {
                (
                    WendlandC2::with_h(h).w(r),
                    WendlandC2::with_h(h).grad_factor(r),
                )
            }),
            Box::new(|r| {
                (
                    CubicSpline::with_h(h).w(r),
                    CubicSpline::with_h(h).grad_factor(r),
                )
            }),
            Box::new(|r| {
                (
                    CubicSplineTc::with_h(h).w(r),
                    CubicSplineTc::with_h(h).grad_factor(r),
                )
            }),
            Box::new(|r| (Vaughan::with_h(h).w(r), Vaughan::with_h(h).grad_factor(r))),
        ];
        for k in ks.iter() {
            let (w, f) = k(2.0 * h);
            assert!(w.abs() < 1e-15 && f.abs() < 1e-12);
            let (w, f) = k(2.5 * h);
            assert!(w == 0.0 && f == 0.0);
            for i in 1..100 {
                let (_, f) = k(i as f64 * 0.02 * h);
                assert!(f <= 0.0);
            }
        }
    }

    #[test]
    fn thomas_couchman_gradient_is_held_below_two_thirds() {
        // BRIEF eq. 16: dW/dq = -C for q < 2/3 (the cubic's value at q = 2/3).
        let h = 1.0;
        let k = CubicSplineTc::with_h(h);
        let c = 10.0 / (7.0 * std::f64::consts::PI);
        for q in [0.05, 0.3, 0.6] {
            let dwdr = k.grad_factor(q * h) * q * h;
            assert!((dwdr + c).abs() < 1e-12, "q={q}: {dwdr}");
        }
        // above 2/3 it equals the cubic spline
        let cs = CubicSpline::with_h(h);
        assert_eq!(k.grad_factor(1.3), cs.grad_factor(1.3));
    }

    #[test]
    fn vaughan_gradient_is_monotonic() {
        // BRIEF eq. 17: unlike the cubic spline (dW/dr -> 0 as r -> 0, which lets pairs merge),
        // the study's kernel has dW/dr < 0 on the whole open support, the origin's side included.
        let k = Vaughan::with_h(1.0);
        for i in 1..199 {
            let r = i as f64 * 0.01;
            assert!(k.grad_factor(r) * r < 0.0, "r={r}");
        }
    }
}
