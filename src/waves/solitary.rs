//! Solitary waves, first order (Boussinesq / KdV, BRIEF eq. 24) and third order (Grimshaw 1971).
//!
//! With ε = H/h, X = x - c t (crest at x = c t), Y = (z + h)/h the height above the bed over h:
//!
//! * First order (REFERENCES.md 3.1): `eta = H sech^2(k X)`, `k = sqrt(3H/(4h^3))`,
//!   `c = sqrt(g (h + H))`, `u = sqrt(gh) ε sech^2(kX)`,
//!   `w = sqrt(3gh) ε^(3/2) Y sech^2(kX) tanh(kX)`; hydrostatic pressure `p = rho g (eta - z)`.
//! * Third order (Grimshaw 1971, J. Fluid Mech. 46, 611-622; coefficients as verified in
//!   REFERENCES.md 3.3, whose w includes the `sqrt(3ε) Y tanh` factor that OpenFOAM's lacks):
//!   `c^2/(gh) = 1 + ε - ε^2/20 - 3ε^3/70`, surface and velocities as series in ε with
//!   s = sech(αX/h), q = tanh(αX/h), α = sqrt(3ε/4)(1 - 5ε/8 + 71ε^2/128). Pressure from
//!   Bernoulli's equation in the frame of the wave, where the flow is steady:
//!   `p/rho = g(-z) + c^2/2 - ((u - c)^2 + w^2)/2` (zero far ahead at the surface).
//!
//! The study compared its SPH waves with `c = sqrt(gh/(1 - ε))`, which overestimates the true
//! celerity (BRIEF section 6); nothing here uses that form.

use super::error::check_relative_height;
use super::{WaveKinematics, WaveWarning, WavesError};
use crate::GRAVITY_M_S2;

/// McCowan's limit H/h for a solitary wave (BRIEF eq. 5).
pub const MCCOWAN_LIMIT: f64 = 0.78;

/// Order of the solitary-wave theory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolitaryOrder {
    /// Boussinesq / KdV first order (REFERENCES.md 3.1).
    First,
    /// Grimshaw (1971) third order (REFERENCES.md 3.3).
    Third,
}

impl SolitaryOrder {
    /// From the integer order used on the command line (1 or 3).
    pub fn from_order(order: u32) -> Result<Self, WavesError> {
        match order {
            1 => Ok(SolitaryOrder::First),
            3 => Ok(SolitaryOrder::Third),
            _ => Err(WavesError::InvalidInput {
                field: "order".into(),
                message: format!("solitary-wave order must be 1 or 3, got {order}"),
            }),
        }
    }
}

/// A solitary wave of height H on depth h.
#[derive(Debug, Clone, PartialEq)]
pub struct SolitaryWave {
    /// Wave height H above the undisturbed level, m.
    pub height_m: f64,
    /// Undisturbed depth h, m.
    pub depth_m: f64,
    /// Theory order.
    pub order: SolitaryOrder,
    /// Celerity c, m/s (first order sqrt(g(h+H)); third order Grimshaw).
    pub celerity_m_s: f64,
    /// Decay rate of the sech^2 profile, 1/m (first order k = sqrt(3H/(4h^3)); third order α/h).
    pub decay_per_m: f64,
    /// Warnings (for example H/h above McCowan's limit).
    pub warnings: Vec<WaveWarning>,
}

impl SolitaryWave {
    /// A solitary wave of height H (m) on depth h (m), 0 < H/h < 1.
    pub fn new(height_m: f64, depth_m: f64, order: SolitaryOrder) -> Result<Self, WavesError> {
        check_relative_height(height_m, depth_m)?;
        let eps = height_m / depth_m;
        let gh = GRAVITY_M_S2 * depth_m;
        let (c, decay) = match order {
            SolitaryOrder::First => (
                (GRAVITY_M_S2 * (depth_m + height_m)).sqrt(),
                (3.0 * height_m / (4.0 * depth_m.powi(3))).sqrt(),
            ),
            SolitaryOrder::Third => (
                (gh * third_order_celerity_squared(eps)).sqrt(),
                (0.75 * eps).sqrt() * (1.0 - 5.0 / 8.0 * eps + 71.0 / 128.0 * eps * eps) / depth_m,
            ),
        };
        let mut warnings = Vec::new();
        if eps > MCCOWAN_LIMIT {
            warnings.push(WaveWarning::AboveBreakingLimit {
                relative_height: eps,
                limit: MCCOWAN_LIMIT,
            });
        }
        Ok(Self {
            height_m,
            depth_m,
            order,
            celerity_m_s: c,
            decay_per_m: decay,
            warnings,
        })
    }

    /// H/h.
    pub fn relative_height(&self) -> f64 {
        self.height_m / self.depth_m
    }

    /// Distance from the crest at which eta falls to H/20 (first-order sech^2 profile), m: the
    /// "effective half length" of the NTHMP benchmarks, `arccosh(sqrt 20) / k`.
    pub fn half_length_m(&self) -> f64 {
        20f64.sqrt().acosh() / self.decay_per_m
    }

    fn sq(&self, x_m: f64, t_s: f64) -> (f64, f64) {
        let arg = self.decay_per_m * (x_m - self.celerity_m_s * t_s);
        // sech^2 and tanh without overflow far from the crest.
        let s = if arg.abs() > 350.0 {
            0.0
        } else {
            1.0 / arg.cosh()
        };
        (s * s, arg.tanh())
    }
}

/// Grimshaw's third-order c^2/(g h) for ε = H/h (REFERENCES.md 3.3).
pub fn third_order_celerity_squared(eps: f64) -> f64 {
    1.0 + eps - eps * eps / 20.0 - 3.0 * eps.powi(3) / 70.0
}

impl WaveKinematics for SolitaryWave {
    fn depth_m(&self) -> f64 {
        self.depth_m
    }
    fn celerity_m_s(&self) -> f64 {
        self.celerity_m_s
    }
    fn eta(&self, x_m: f64, t_s: f64) -> f64 {
        let (s2, q) = self.sq(x_m, t_s);
        let e = self.relative_height();
        match self.order {
            SolitaryOrder::First => self.height_m * s2,
            SolitaryOrder::Third => {
                let q2 = q * q;
                self.depth_m
                    * (e * s2 - 0.75 * e * e * s2 * q2
                        + e.powi(3) * (5.0 / 8.0 * s2 * q2 - 101.0 / 80.0 * s2 * s2 * q2))
            }
        }
    }
    fn velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64) {
        let (s, q) = self.sq(x_m, t_s);
        let e = self.relative_height();
        let sgh = (GRAVITY_M_S2 * self.depth_m).sqrt();
        let y = (z_m + self.depth_m) / self.depth_m;
        match self.order {
            SolitaryOrder::First => (sgh * e * s, (3.0f64).sqrt() * sgh * e.powf(1.5) * y * s * q),
            SolitaryOrder::Third => {
                let (s2, s3) = (s * s, s * s * s);
                let (y2, y4) = (y * y, y.powi(4));
                let u = e * s
                    - e * e * (-0.25 * s + s2 + y2 * (1.5 * s - 2.25 * s2))
                    - e.powi(3)
                        * (19.0 / 40.0 * s + 0.2 * s2 - 1.2 * s3
                            + y2 * (-1.5 * s - 3.75 * s2 + 7.5 * s3)
                            + y4 * (-3.0 / 8.0 * s + 45.0 / 16.0 * s2 - 45.0 / 16.0 * s3));
                let wb = e * s
                    - e * e * (3.0 / 8.0 * s + 2.0 * s2 + y2 * (0.5 * s - 1.5 * s2))
                    - e.powi(3)
                        * (49.0 / 640.0 * s - 17.0 / 20.0 * s2 - 3.6 * s3
                            + y2 * (-13.0 / 16.0 * s - 25.0 / 16.0 * s2 + 7.5 * s3)
                            + y4 * (-3.0 / 40.0 * s + 9.0 / 8.0 * s2 - 27.0 / 16.0 * s3));
                (sgh * u, sgh * (3.0 * e).sqrt() * y * q * wb)
            }
        }
    }
    fn pressure_over_density(&self, x_m: f64, z_m: f64, t_s: f64) -> f64 {
        match self.order {
            SolitaryOrder::First => GRAVITY_M_S2 * (self.eta(x_m, t_s) - z_m),
            SolitaryOrder::Third => {
                let (u, w) = self.velocity(x_m, z_m, t_s);
                let c = self.celerity_m_s;
                -GRAVITY_M_S2 * z_m + 0.5 * c * c - 0.5 * ((u - c).powi(2) + w * w)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solitary_third_order_surface_pressure_is_small() {
        // Bernoulli pressure at the computed surface: zero to O(ε^4) (REFERENCES.md 3.3 gives
        // dynamic residuals of 8.9e-5 at ε = 0.08, in units of g h).
        let w = SolitaryWave::new(0.08, 1.0, SolitaryOrder::Third).unwrap();
        for i in 0..40 {
            let x = -6.0 + 0.3 * i as f64;
            let eta = w.eta(x, 0.0);
            let p = w.pressure_over_density(x, eta, 0.0) / (GRAVITY_M_S2 * 1.0);
            assert!(p.abs() < 3e-4, "x = {x}: p/(rho g h) = {p}");
        }
    }
}
