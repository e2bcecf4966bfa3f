//! Linear dispersion (BRIEF eq. 1, 2): `omega^2 = g k tanh(k h)`, phase and group velocity.

use super::WavesError;
use super::error::check_positive;
use crate::GRAVITY_M_S2;

/// A linear (Airy) wave at one depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearWave {
    /// Wavenumber k, rad/m.
    pub k_per_m: f64,
    /// Wavelength L = 2 pi / k, m.
    pub wavelength_m: f64,
    /// Phase speed c = omega / k, m/s.
    pub celerity_m_s: f64,
    /// Group speed cg = c/2 (1 + 2kh / sinh 2kh), m/s (BRIEF eq. 2).
    pub group_velocity_m_s: f64,
    /// Relative depth k h (dimensionless).
    pub kh: f64,
}

/// Solve `y tanh y = x` for y >= 0 (y = kh, x = omega^2 h / g), to full precision.
///
/// Starts from Guo's (2002) explicit approximation and polishes with Newton's method, which
/// converges in a few steps over x from 1e-12 to 1e6 (kh from 1e-6 to 1e6). Both limits are
/// computed without cancellation: for small x the residual is scaled by y, for large y
/// tanh y = 1 exactly in f64.
pub fn solve_kh(x: f64) -> f64 {
    debug_assert!(x >= 0.0 && x.is_finite());
    if x == 0.0 {
        return 0.0;
    }
    // Guo (2002): y ~ x (1 - exp(-x^(5/4)))^(-2/5); exact to 0.75 %.
    let mut y = x * (1.0 - (-x.powf(1.25)).exp()).powf(-0.4);
    if !y.is_finite() || y <= 0.0 {
        y = x.sqrt();
    }
    for _ in 0..50 {
        let t = y.tanh();
        let sech2 = if y > 40.0 {
            0.0
        } else {
            1.0 / y.cosh().powi(2)
        };
        let f = y * t - x;
        let df = t + y * sech2;
        let dy = f / df;
        y -= dy;
        if dy.abs() <= 4.0 * f64::EPSILON * y {
            break;
        }
    }
    y
}

/// Wavenumber k (rad/m) for a period (s) and depth (m), from BRIEF eq. 1.
pub fn wavenumber(period_s: f64, depth_m: f64) -> Result<f64, WavesError> {
    check_positive("period_s", period_s)?;
    check_positive("depth_m", depth_m)?;
    let omega = 2.0 * std::f64::consts::PI / period_s;
    let x = omega * omega * depth_m / GRAVITY_M_S2;
    Ok(solve_kh(x) / depth_m)
}

/// Every linear-wave quantity for a period (s) and depth (m), BRIEF eq. 1 and 2.
pub fn linear_wave(period_s: f64, depth_m: f64) -> Result<LinearWave, WavesError> {
    let k = wavenumber(period_s, depth_m)?;
    let omega = 2.0 * std::f64::consts::PI / period_s;
    let kh = k * depth_m;
    let c = omega / k;
    // 2kh / sinh(2kh): -> 1 as kh -> 0 (sinh is accurate there), -> 0 for large kh.
    let two_kh = 2.0 * kh;
    let ratio = if two_kh > 700.0 {
        0.0
    } else {
        two_kh / two_kh.sinh()
    };
    Ok(LinearWave {
        k_per_m: k,
        wavelength_m: 2.0 * std::f64::consts::PI / k,
        celerity_m_s: c,
        group_velocity_m_s: 0.5 * c * (1.0 + ratio),
        kh,
    })
}

/// Deep-water wavelength L0 = g T^2 / (2 pi), m.
pub fn deep_water_wavelength(period_s: f64) -> f64 {
    GRAVITY_M_S2 * period_s * period_s / (2.0 * std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispersion_residual_is_machine_precision_over_kh_1e_minus_6_to_1e3() {
        for e in -12..=6 {
            for m in [1.0, 2.5, 7.0] {
                let x = m * 10f64.powi(e);
                let y = solve_kh(x);
                let r = (y * y.tanh() - x).abs() / x;
                assert!(r < 1e-14, "x = {x}: y = {y}, relative residual {r}");
            }
        }
    }

    #[test]
    fn dispersion_limits() {
        // Shallow: c -> sqrt(g h), cg -> c. Deep: L -> L0, cg -> c/2.
        let w = linear_wave(1000.0, 1.0).unwrap();
        assert!((w.celerity_m_s / GRAVITY_M_S2.sqrt() - 1.0).abs() < 1e-5);
        assert!((w.group_velocity_m_s / w.celerity_m_s - 1.0).abs() < 1e-5);
        let w = linear_wave(2.0, 1000.0).unwrap();
        assert!((w.wavelength_m / deep_water_wavelength(2.0) - 1.0).abs() < 1e-14);
        assert!((w.group_velocity_m_s / w.celerity_m_s - 0.5).abs() < 1e-14);
        assert!(wavenumber(0.0, 1.0).is_err());
        assert!(wavenumber(1.0, -1.0).is_err());
    }
}
