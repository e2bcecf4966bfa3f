//! Breaking criteria: McCowan (BRIEF eq. 5), slope-dependent breaker indices (eq. 6a, 6b), the
//! Iribarren number and breaker types (eq. 7), breaker-height estimates, and the Synolakis
//! non-breaking criterion for solitary waves on a plane beach (eq. 26).

use super::WavesError;
use super::dispersion::deep_water_wavelength;
use super::error::check_positive;
use crate::GRAVITY_M_S2;

/// McCowan's breaker index H_b/h_b (BRIEF eq. 5).
pub const MCCOWAN_GAMMA: f64 = 0.78;

/// Iribarren number `xi = s / sqrt(H / L0)` (BRIEF eq. 7), s the bed slope (tan beta, e.g.
/// 1/22), H the wave height (m), L0 = g T^2 / (2 pi) the deep-water wavelength.
pub fn iribarren(slope: f64, height_m: f64, period_s: f64) -> Result<f64, WavesError> {
    check_positive("slope", slope)?;
    check_positive("height_m", height_m)?;
    check_positive("period_s", period_s)?;
    Ok(slope / (height_m / deep_water_wavelength(period_s)).sqrt())
}

/// Breaker type from the Iribarren number's rough bands (BRIEF section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BreakerType {
    /// xi < 0.4.
    Spilling,
    /// 0.4 <= xi <= 2.
    Plunging,
    /// xi > 2.
    CollapsingSurging,
}

impl BreakerType {
    /// The band of an Iribarren number: < 0.4 spilling, 0.4-2 plunging, > 2 collapsing/surging.
    pub fn from_iribarren(xi: f64) -> Self {
        if xi < 0.4 {
            BreakerType::Spilling
        } else if xi <= 2.0 {
            BreakerType::Plunging
        } else {
            BreakerType::CollapsingSurging
        }
    }

    /// Name as written in `summary.csv` (`spilling`, `plunging`, `collapsing-surging`).
    pub fn name(self) -> &'static str {
        match self {
            BreakerType::Spilling => "spilling",
            BreakerType::Plunging => "plunging",
            BreakerType::CollapsingSurging => "collapsing-surging",
        }
    }
}

/// Breaker index gamma_b = H_b/h_b from the Iribarren number at breaking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BreakerIndex {
    /// McCowan: 0.78 whatever the slope (BRIEF eq. 5).
    McCowan,
    /// `1.1 xi_b^(1/6)` (BRIEF eq. 6a).
    Eq6a,
    /// `1.2 xi_b^0.27` (BRIEF eq. 6b).
    Eq6b,
    /// A fixed value.
    Fixed(f64),
}

impl BreakerIndex {
    /// gamma_b for an Iribarren number xi_b (ignored by `McCowan` and `Fixed`).
    pub fn gamma(self, xi_b: f64) -> f64 {
        match self {
            BreakerIndex::McCowan => MCCOWAN_GAMMA,
            BreakerIndex::Eq6a => 1.1 * xi_b.powf(1.0 / 6.0),
            BreakerIndex::Eq6b => 1.2 * xi_b.powf(0.27),
            BreakerIndex::Fixed(g) => g,
        }
    }
}

/// Does a wave of height H (m) break in depth h (m) by breaker index gamma? (H/h > gamma.)
pub fn is_breaking(height_m: f64, depth_m: f64, gamma: f64) -> bool {
    depth_m <= 0.0 || height_m / depth_m > gamma
}

/// Depth at which a wave of height H breaks by breaker index gamma, h_b = H/gamma, m.
pub fn breaking_depth_m(height_m: f64, gamma: f64) -> f64 {
    height_m / gamma
}

/// Komar and Gaughan (1972) breaker height from deep-water height H0 (m) and period T (s):
/// `H_b = 0.39 g^(1/5) (T H0^2)^(2/5)` (linear shoaling with McCowan breaking, calibrated
/// on laboratory and field data), m.
pub fn komar_gaughan_breaker_height_m(
    deep_height_m: f64,
    period_s: f64,
) -> Result<f64, WavesError> {
    check_positive("height_m", deep_height_m)?;
    check_positive("period_s", period_s)?;
    Ok(0.39 * GRAVITY_M_S2.powf(0.2) * (period_s * deep_height_m * deep_height_m).powf(0.4))
}

/// Coefficient of the solitary-wave non-breaking criterion `alpha < C (tan beta)^(10/9)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SynolakisCoefficient {
    /// C = 0.479, as BRIEF eq. 26 writes it. REFERENCES.md section 6 (from memory of the
    /// literature, unverified) attributes 0.479 to breaking in the backwash (Gjevik and
    /// Pedersen 1981): 0.0173 for a 1:19.85 beach.
    BriefEq26,
    /// C = 0.818: no breaking during run-up (Synolakis 1987, as recalled in REFERENCES.md
    /// section 6): 0.0296 for a 1:19.85 beach, whose laboratory breaking onset was 0.045.
    Synolakis1987Runup,
}

impl SynolakisCoefficient {
    /// The coefficient C.
    pub fn value(self) -> f64 {
        match self {
            SynolakisCoefficient::BriefEq26 => 0.479,
            SynolakisCoefficient::Synolakis1987Runup => 0.818,
        }
    }
}

/// Largest H/h of a solitary wave that does not break on a plane beach of slope tan beta
/// (BRIEF eq. 26): `C (tan beta)^(10/9)`.
pub fn synolakis_limit(
    tan_beta: f64,
    coefficient: SynolakisCoefficient,
) -> Result<f64, WavesError> {
    check_positive("slope", tan_beta)?;
    Ok(coefficient.value() * tan_beta.powf(10.0 / 9.0))
}

/// Fenton's (1990) fit to the highest periodic wave, H_max/h as a function of L/h
/// (Fenton, "Nonlinear wave theories", The Sea vol. 9A, eq. 32; within about 0.5 % of the
/// computed limit of Williams 1981):
/// `(0.141063 r + 0.0095721 r^2 + 0.0077829 r^3) / (1 + 0.0788340 r + 0.0317567 r^2 + 0.0093407 r^3)`,
/// r = L/h. Tends to 0.8261 for long waves and to 0.1412 L/h (H/L = 0.1412) for short ones.
pub fn fenton_max_relative_height(wavelength_over_depth: f64) -> f64 {
    let r = wavelength_over_depth;
    (0.141063 * r + 0.0095721 * r * r + 0.0077829 * r.powi(3))
        / (1.0 + 0.0788340 * r + 0.0317567 * r * r + 0.0093407 * r.powi(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whangamata_iribarren_is_about_0_48() {
        // BRIEF section 3: slope 1:22, H 1.5 m, "L 170 m" -> xi about 0.48. With L0 = 170 m
        // xi = (1/22)/sqrt(1.5/170) = 0.4839; T = 10.44 s gives L0 = 170.2 m.
        let xi = iribarren(1.0 / 22.0, 1.5, 10.44).unwrap();
        assert!((xi - 0.484).abs() < 0.002, "{xi}");
        assert_eq!(BreakerType::from_iribarren(xi), BreakerType::Plunging);
        assert_eq!(BreakerType::from_iribarren(0.3), BreakerType::Spilling);
        assert_eq!(
            BreakerType::from_iribarren(2.5),
            BreakerType::CollapsingSurging
        );
    }

    #[test]
    fn synolakis_limits_for_1_in_19_85() {
        // REFERENCES.md section 6: 0.0296 (0.818) and 0.0173 (0.479) for cot beta = 19.85.
        let s = 1.0 / 19.85;
        let a = synolakis_limit(s, SynolakisCoefficient::Synolakis1987Runup).unwrap();
        let b = synolakis_limit(s, SynolakisCoefficient::BriefEq26).unwrap();
        assert!((a - 0.0296).abs() < 5e-5, "{a}");
        assert!((b - 0.0173).abs() < 5e-5, "{b}");
    }

    #[test]
    fn fenton_limit_ends() {
        // Long-wave limit 0.0077829/0.0093407 = 0.8332 as r -> infinity; short waves H/L -> 0.141.
        assert!((fenton_max_relative_height(1e6) - 0.0077829 / 0.0093407).abs() < 1e-4);
        assert!((fenton_max_relative_height(1e-3) / 1e-3 - 0.141063).abs() < 1e-3);
        assert!((BreakerIndex::Eq6a.gamma(1.0) - 1.1).abs() < 1e-15);
        assert!((BreakerIndex::Eq6b.gamma(1.0) - 1.2).abs() < 1e-15);
    }
}
