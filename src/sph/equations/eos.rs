//! Tait equation of state, gamma = 7 (BRIEF eq. 9; REFERENCES.md 5.2).

/// `P = B ((rho/rho0)^7 - 1)`, `B = c0^2 rho0 / 7`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    /// Reference density rho0, kg/m^3.
    pub rho0: f64,
    /// Speed of sound at rho0, m/s.
    pub c0: f64,
    /// B = c0^2 rho0 / 7, Pa.
    pub b: f64,
    inv_rho0: f64,
}

impl Tait {
    /// The EOS for reference density `rho0` (kg/m^3) and sound speed `c0` (m/s).
    pub fn new(rho0: f64, c0: f64) -> Self {
        Self {
            rho0,
            c0,
            b: c0 * c0 * rho0 / 7.0,
            inv_rho0: 1.0 / rho0,
        }
    }

    /// Pressure, Pa (gamma = 7 by multiplications).
    #[inline(always)]
    pub fn pressure(&self, rho: f64) -> f64 {
        let r = rho * self.inv_rho0;
        let r2 = r * r;
        let r4 = r2 * r2;
        self.b * (r4 * r2 * r - 1.0)
    }

    /// Density for a pressure (the EOS inverted), kg/m^3: `rho0 (1 + P/B)^(1/7)`.
    pub fn density(&self, p_pa: f64) -> f64 {
        self.rho0 * (1.0 + p_pa / self.b).max(0.0).powf(1.0 / 7.0)
    }

    /// Speed of sound `c0 (rho/rho0)^3`, m/s.
    pub fn sound_speed(&self, rho: f64) -> f64 {
        let r = rho * self.inv_rho0;
        self.c0 * r * r * r
    }

    /// Compressive energy per unit mass, J/kg: the exact integral of `P/rho^2 d rho` from rho0,
    /// `e = B/rho0 ((rho/rho0)^6/6 + rho0/rho - 7/6)`, so that `de/d rho = P/rho^2`.
    pub fn energy_per_kg(&self, rho: f64) -> f64 {
        let r = rho * self.inv_rho0;
        let r3 = r * r * r;
        self.b * self.inv_rho0 * (r3 * r3 / 6.0 + 1.0 / r - 7.0 / 6.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tait_inverse_and_energy_derivative() {
        let eos = Tait::new(1000.0, 20.0);
        for p in [-5e3, 0.0, 1e3, 4e4] {
            let rho = eos.density(p);
            assert!((eos.pressure(rho) - p).abs() < 1e-9 * eos.b, "p={p}");
        }
        // de/drho = P/rho^2 by central difference (step 1e-4 kg/m3: error ~1e-9 relative)
        for rho in [990.0, 1000.0, 1013.0] {
            let e = 1e-4;
            let d = (eos.energy_per_kg(rho + e) - eos.energy_per_kg(rho - e)) / (2.0 * e);
            let want = eos.pressure(rho) / (rho * rho);
            assert!(
                (d - want).abs() < 1e-6 * (1.0 + want.abs()),
                "{d} vs {want}"
            );
        }
        assert_eq!(eos.energy_per_kg(1000.0), 0.0);
        // gamma = 7 multiplications equal powi
        let rho = 1011.3;
        let p = eos.b * ((rho / 1000.0f64).powi(7) - 1.0);
        assert!((eos.pressure(rho) - p).abs() < 1e-12 * eos.b);
    }
}
