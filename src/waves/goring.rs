//! Goring's (1978) piston wavemaker (BRIEF section 6): the paddle moves with the depth-averaged
//! velocity of the target wave evaluated at the paddle's own position,
//! `dX/dt = c eta(X, t) / (h + eta(X, t))`, an implicit equation for X(t).
//!
//! * Solitary wave (REFERENCES.md 3.4; Goring 1978, Guizien and Barthelemy 2002): with Goring's
//!   Boussinesq wave `eta = H sech^2(k (c t - X))`, `k = sqrt(3H/(4h^3))`, `c = sqrt(g(h+H))`,
//!   the equation integrates exactly to `X = (H/(k h)) tanh(k (c (t - t0) - X))`, stroke
//!   `S = 2H/(k h) = sqrt(16 H h / 3)`, duration `(2/(k c)) (3.80 + H/h)` (tanh from -0.999 to
//!   0.999), `t0 = (3.8/k + H/(k h))/c`. X(t) is solved per time by Newton's method on a
//!   monotone function (unique root).
//! * Any permanent wave (cnoidal, stream function): [`paddle_trajectory`] integrates the same ODE
//!   with classical RK4 from a given X(0), for any [`WaveKinematics`]. For a periodic wave whose
//!   elevation has zero mean this gives an oscillation without drift. The first crest made this
//!   way is not cnoidal; only interior crests are (BRIEF section 6).

use super::error::check_relative_height;
use super::{WaveKinematics, WavesError};
use crate::GRAVITY_M_S2;

/// tanh argument at which the solitary paddle motion starts and stops: artanh(0.999) rounded to
/// 3.80 as in Goring (1978) and REFERENCES.md 3.4.
pub const GORING_THETA_C: f64 = 3.80;

/// Goring's solitary-wave paddle motion.
#[derive(Debug, Clone, PartialEq)]
pub struct SolitaryPaddle {
    /// Target height H, m.
    pub height_m: f64,
    /// Depth at the paddle h, m.
    pub depth_m: f64,
    /// k = sqrt(3H/(4h^3)), 1/m.
    pub k_per_m: f64,
    /// Boussinesq celerity c = sqrt(g(h+H)), m/s.
    pub celerity_m_s: f64,
    /// Stroke S = sqrt(16 H h / 3), m: the paddle moves from -S/2 to +S/2.
    pub stroke_m: f64,
    /// Duration of the motion (tanh argument from -3.80 to 3.80), s.
    pub duration_s: f64,
    /// Time of the paddle's mid stroke (X = 0, peak speed), s.
    pub t0_s: f64,
}

impl SolitaryPaddle {
    /// Paddle motion for a solitary wave of height H (m) on depth h (m).
    pub fn new(height_m: f64, depth_m: f64) -> Result<Self, WavesError> {
        check_relative_height(height_m, depth_m)?;
        let k = (3.0 * height_m / (4.0 * depth_m.powi(3))).sqrt();
        let c = (GRAVITY_M_S2 * (depth_m + height_m)).sqrt();
        let eps = height_m / depth_m;
        Ok(Self {
            height_m,
            depth_m,
            k_per_m: k,
            celerity_m_s: c,
            stroke_m: (16.0 * height_m * depth_m / 3.0).sqrt(),
            duration_s: 2.0 / (k * c) * (GORING_THETA_C + eps),
            t0_s: (GORING_THETA_C / k + eps / k) / c,
        })
    }

    /// Paddle position X(t), m (0 at mid stroke), from the implicit equation.
    pub fn position_m(&self, t_s: f64) -> f64 {
        let a = self.height_m / (self.k_per_m * self.depth_m); // S/2
        let k = self.k_per_m;
        let ct = self.celerity_m_s * (t_s - self.t0_s);
        // f(X) = X - a tanh(k (ct - X)) is increasing in X; root in [-a, a].
        let mut x = a * (k * ct).tanh();
        for _ in 0..60 {
            let th = (k * (ct - x)).tanh();
            let f = x - a * th;
            let df = 1.0 + a * k * (1.0 - th * th);
            let dx = f / df;
            x = (x - dx).clamp(-a, a);
            if dx.abs() <= 1e-15 * a {
                break;
            }
        }
        x
    }

    /// Paddle velocity dX/dt = c eta/(h + eta) at the paddle, m/s.
    pub fn velocity_m_s(&self, t_s: f64) -> f64 {
        let x = self.position_m(t_s);
        let arg = self.k_per_m * (self.celerity_m_s * (t_s - self.t0_s) - x);
        let s = if arg.abs() > 350.0 {
            0.0
        } else {
            1.0 / arg.cosh()
        };
        let eta = self.height_m * s * s;
        self.celerity_m_s * eta / (self.depth_m + eta)
    }

    /// Peak paddle speed c H / (h + H), m/s (at t0).
    pub fn peak_speed_m_s(&self) -> f64 {
        self.celerity_m_s * self.height_m / (self.depth_m + self.height_m)
    }
}

/// One sample of a paddle trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaddleSample {
    /// Time, s.
    pub t_s: f64,
    /// Paddle position, m.
    pub x_m: f64,
    /// Paddle velocity, m/s.
    pub u_m_s: f64,
}

/// A sampled paddle trajectory with its stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct PaddleTrajectory {
    /// Samples at equal time steps from t = 0.
    pub samples: Vec<PaddleSample>,
    /// Stroke: max X - min X over the samples, m.
    pub stroke_m: f64,
    /// Duration: time of the last sample, s.
    pub duration_s: f64,
}

/// Goring's paddle for any permanent wave: integrate `dX/dt = c eta(X,t)/(h + eta(X,t))` by RK4
/// from X(0) = `x0_m` over `duration_s` with `steps` equal steps. Use a step well below the period
/// (for example T/200: RK4's error then is far below a millimetre for tank waves).
pub fn paddle_trajectory<W: WaveKinematics + ?Sized>(
    wave: &W,
    x0_m: f64,
    duration_s: f64,
    steps: usize,
) -> Result<PaddleTrajectory, WavesError> {
    super::error::check_positive("duration_s", duration_s)?;
    if steps == 0 {
        return Err(WavesError::InvalidInput {
            field: "steps".into(),
            message: "must be at least 1".into(),
        });
    }
    let dt = duration_s / steps as f64;
    let f = |t: f64, x: f64| wave.depth_averaged_velocity(x, t);
    let mut samples = Vec::with_capacity(steps + 1);
    if !x0_m.is_finite() {
        return Err(WavesError::InvalidInput {
            field: "x0_m".into(),
            message: format!("start position must be finite, got {x0_m}"),
        });
    }
    let (mut t, mut x) = (0.0f64, x0_m);
    samples.push(PaddleSample {
        t_s: 0.0,
        x_m: x0_m,
        u_m_s: f(0.0, x0_m),
    });
    for i in 0..steps {
        let k1 = f(t, x);
        let k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1);
        let k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2);
        let k4 = f(t + dt, x + dt * k3);
        x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        t = (i + 1) as f64 * dt;
        samples.push(PaddleSample {
            t_s: t,
            x_m: x,
            u_m_s: f(t, x),
        });
    }
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.x_m), hi.max(s.x_m))
        });
    Ok(PaddleTrajectory {
        stroke_m: hi - lo,
        duration_s: t,
        samples,
    })
}
