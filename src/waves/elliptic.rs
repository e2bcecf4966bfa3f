//! Jacobi elliptic functions sn, cn, dn and the complete elliptic integrals K(m), E(m), in the
//! parameter m = k^2 (k the modulus), as cnoidal theory needs them (BRIEF eq. 25).
//!
//! * sn, cn, dn: descending Landen transformation / arithmetic-geometric mean (Abramowitz and
//!   Stegun 16.4; DLMF 22.20), up to 16 AGM levels, without the `tanh` shortcut near m = 1.
//!   dn is computed as `sqrt(m1 + m cn^2)`, which has no cancellation anywhere (both terms are
//!   non-negative), so `dn^2 + m sn^2 = 1` holds to rounding.
//! * K, E: Carlson's symmetric integrals (crate `ellip`), K = R_F(0, m1, 1),
//!   E = R_F(0, m1, 1) - (m/3) R_D(0, m1, 1) (DLMF 19.25.1), with the complementary parameter
//!   m1 = 1 - m as the argument, so values within 1e-15 of m = 1 keep full precision.
//!
//! Every function has a `_m1` twin that takes m1 = 1 - m directly: use it when m is within
//! about 1e-8 of 1, where `1 - m` computed in floating point has lost digits.

use super::WavesError;

/// sn, cn and dn at one argument.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobi {
    /// sn(u | m).
    pub sn: f64,
    /// cn(u | m).
    pub cn: f64,
    /// dn(u | m).
    pub dn: f64,
}

fn check_m(m: f64) -> Result<(), WavesError> {
    if m.is_finite() && (0.0..=1.0).contains(&m) {
        Ok(())
    } else {
        Err(WavesError::InvalidInput {
            field: "m".into(),
            message: format!("elliptic parameter must lie in [0, 1], got {m}"),
        })
    }
}

fn check_m1(m1: f64) -> Result<(), WavesError> {
    if m1.is_finite() && (0.0..=1.0).contains(&m1) {
        Ok(())
    } else {
        Err(WavesError::InvalidInput {
            field: "m1".into(),
            message: format!("complementary parameter 1 - m must lie in [0, 1], got {m1}"),
        })
    }
}

/// Jacobi sn, cn, dn of (u | m), m in [0, 1].
pub fn jacobi(u: f64, m: f64) -> Result<Jacobi, WavesError> {
    check_m(m)?;
    Ok(jacobi_checked(u, m, 1.0 - m))
}

/// Jacobi sn, cn, dn of (u | m) with the complementary parameter m1 = 1 - m given directly,
/// m1 in [0, 1] (accurate for m1 down to 1e-300).
pub fn jacobi_m1(u: f64, m1: f64) -> Result<Jacobi, WavesError> {
    check_m1(m1)?;
    Ok(jacobi_checked(u, 1.0 - m1, m1))
}

/// sn, cn, dn for already-validated (m, m1) with m + m1 = 1 (the caller keeps both accurate).
pub(crate) fn jacobi_checked(u: f64, m: f64, m1: f64) -> Jacobi {
    if !u.is_finite() {
        return Jacobi {
            sn: f64::NAN,
            cn: f64::NAN,
            dn: f64::NAN,
        };
    }
    if m == 0.0 {
        let (s, c) = u.sin_cos();
        return Jacobi {
            sn: s,
            cn: c,
            dn: 1.0,
        };
    }
    if m1 == 0.0 {
        // m = 1 exactly: sn = tanh, cn = dn = sech.
        let sech = 1.0 / u.cosh();
        return Jacobi {
            sn: u.tanh(),
            cn: sech,
            dn: sech,
        };
    }
    const LEVELS: usize = 16;
    let mut a = [0.0f64; LEVELS + 1];
    let mut c = [0.0f64; LEVELS + 1];
    a[0] = 1.0;
    let mut b = m1.sqrt();
    c[0] = m.sqrt();
    let mut n = 0;
    while n < LEVELS {
        let an = a[n];
        if c[n].abs() <= f64::EPSILON * an {
            break;
        }
        a[n + 1] = 0.5 * (an + b);
        c[n + 1] = 0.5 * (an - b);
        b = (an * b).sqrt();
        n += 1;
    }
    // phi_N = 2^N a_N u, then phi_{n-1} = (phi_n + asin(c_n/a_n sin phi_n)) / 2.
    let mut phi = (1u64 << n) as f64 * a[n] * u;
    for k in (1..=n).rev() {
        let s = (c[k] / a[k] * phi.sin()).clamp(-1.0, 1.0);
        phi = 0.5 * (phi + s.asin());
    }
    let (sn, cn) = phi.sin_cos();
    let dn = (m1 + m * cn * cn).sqrt();
    Jacobi { sn, cn, dn }
}

/// Complete elliptic integral of the first kind K(m), m in [0, 1] (infinite at m = 1).
pub fn ellipk(m: f64) -> Result<f64, WavesError> {
    check_m(m)?;
    Ok(ellipk_checked(1.0 - m))
}

/// K from the complementary parameter m1 = 1 - m (accurate for m1 down to 1e-300).
pub fn ellipk_m1(m1: f64) -> Result<f64, WavesError> {
    check_m1(m1)?;
    Ok(ellipk_checked(m1))
}

/// Complete elliptic integral of the second kind E(m), m in [0, 1] (E(1) = 1).
pub fn ellipe(m: f64) -> Result<f64, WavesError> {
    check_m(m)?;
    Ok(ellipke_checked(m, 1.0 - m).1)
}

/// E from the complementary parameter m1 = 1 - m.
pub fn ellipe_m1(m1: f64) -> Result<f64, WavesError> {
    check_m1(m1)?;
    Ok(ellipke_checked(1.0 - m1, m1).1)
}

pub(crate) fn ellipk_checked(m1: f64) -> f64 {
    if m1 == 0.0 {
        return f64::INFINITY;
    }
    ellip::elliprf(0.0, m1, 1.0).unwrap_or(f64::NAN)
}

/// (K, E) for validated (m, m1), m + m1 = 1.
pub(crate) fn ellipke_checked(m: f64, m1: f64) -> (f64, f64) {
    if m1 == 0.0 {
        return (f64::INFINITY, 1.0);
    }
    if m == 0.0 {
        return (std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
    }
    // Valid arguments (m1 > 0): the crate's checks cannot fail here.
    let rf = ellip::elliprf(0.0, m1, 1.0).unwrap_or(f64::NAN);
    let rd = ellip::elliprd(0.0, m1, 1.0).unwrap_or(f64::NAN);
    (rf, rf - m / 3.0 * rd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_limits_are_trig_and_hyperbolic() {
        let j = jacobi(0.7, 0.0).unwrap();
        assert_eq!(j.sn, 0.7f64.sin());
        let j = jacobi(0.7, 1.0).unwrap();
        assert_eq!(j.sn, 0.7f64.tanh());
        assert!(jacobi(0.1, 1.5).is_err());
        assert!(jacobi(0.1, -0.1).is_err());
        assert!(ellipk(f64::NAN).is_err());
        assert_eq!(ellipk(1.0).unwrap(), f64::INFINITY);
        assert_eq!(ellipe(1.0).unwrap(), 1.0);
    }
}
