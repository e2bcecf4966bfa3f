//! Wave theory: linear dispersion (BRIEF eq. 1-2), Jacobi elliptic functions, cnoidal (eq. 25),
//! solitary (eq. 24) and Fourier stream-function waves, Goring's wavemaker and breaking criteria
//! (eq. 5-7, 26).
//!
//! # Coordinates shared by every wave here
//!
//! x is horizontal, in the direction the wave travels; **z is measured upward from the still
//! (mean) water level**, so the bed is at z = -h and the free surface at z = eta(x, t). For the
//! periodic waves (cnoidal, stream function) the mean water level over a wavelength is z = 0 and
//! `h` is the mean depth; for the solitary wave z = 0 is the undisturbed level ahead of the wave.
//! At t = 0 a crest is at x = 0 and the wave moves towards +x with celerity c, so every field
//! depends on x - c t. Velocities are in the fixed (laboratory) frame.
//!
//! Every wave implements [`WaveKinematics`], which is all the SPH initial state needs.

pub mod breaking;
pub mod cnoidal;
pub mod dispersion;
pub mod elliptic;
mod error;
pub mod goring;
pub mod solitary;
pub mod streamfunction;

pub use cnoidal::{CnoidalTheory, CnoidalWave};
pub use dispersion::{LinearWave, linear_wave, wavenumber};
pub use error::WavesError;
pub use solitary::{SolitaryOrder, SolitaryWave};
pub use streamfunction::{MeanCurrent, StreamFunctionParams, StreamFunctionWave};

/// Water density used for pressures when none is given, kg/m^3 (fresh water, as in the tank tests).
pub const WATER_DENSITY_KG_M3: f64 = 1000.0;

/// A warning that a wave lies outside the range where its theory is accurate. The wave is still
/// computed; the caller decides whether to use it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WaveWarning {
    /// H/h is above the breaking limit of the theory (McCowan 0.78, BRIEF eq. 5, for solitary
    /// waves; Fenton's (1990) H_max(L/h) for periodic waves).
    AboveBreakingLimit {
        /// H/h of the wave.
        relative_height: f64,
        /// The limit H/h used.
        limit: f64,
    },
    /// H/h is within 5 % of the highest periodic wave (Fenton's (1990) H_max(L/h)): the solution
    /// exists but is sensitive, and needs many Fourier modes.
    NearBreakingLimit {
        /// H/h of the wave.
        relative_height: f64,
        /// The limit H/h.
        limit: f64,
    },
    /// The Ursell number is small: Stokes (or stream-function) theory applies, not cnoidal.
    UrsellTooSmall {
        /// Ursell number H L^2 / h^3.
        ursell: f64,
        /// The threshold below which this warning is given.
        threshold: f64,
    },
    /// The wave is short for shallow-water theory (k h large).
    DeepWater {
        /// Relative depth k h.
        kh: f64,
    },
    /// The surface pressure between the collocation nodes is not small (Fourier truncation
    /// error of a stream-function solution): more modes are needed for full accuracy.
    SurfaceResidual {
        /// max |p| / (rho g d) on the surface at the midpoints between nodes.
        pressure_over_rho_g_d: f64,
    },
    /// The Fourier series did not decay enough: more modes are needed.
    FourierTail {
        /// |B_N| / max |B_j|.
        ratio: f64,
    },
}

impl std::fmt::Display for WaveWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WaveWarning::AboveBreakingLimit {
                relative_height,
                limit,
            } => write!(
                f,
                "H/h = {relative_height:.4} is above the breaking limit {limit:.4} of the theory"
            ),
            WaveWarning::NearBreakingLimit {
                relative_height,
                limit,
            } => write!(
                f,
                "H/h = {relative_height:.4} is within 5 % of the highest wave H_max/h = {limit:.4}"
            ),
            WaveWarning::UrsellTooSmall { ursell, threshold } => write!(
                f,
                "Ursell number {ursell:.3} < {threshold}: cnoidal theory is inaccurate, use Stokes or the stream-function wave"
            ),
            WaveWarning::DeepWater { kh } => {
                write!(f, "k h = {kh:.3}: too deep for shallow-water theory")
            }
            WaveWarning::SurfaceResidual {
                pressure_over_rho_g_d,
            } => write!(
                f,
                "surface pressure between collocation nodes reaches {pressure_over_rho_g_d:.1e} rho g d: use more modes"
            ),
            WaveWarning::FourierTail { ratio } => write!(
                f,
                "Fourier coefficients decay only to {ratio:.2e} of the largest: use more modes"
            ),
        }
    }
}

/// Kinematics of a permanent-form wave: what an SPH initial state or a wavemaker needs.
///
/// Coordinates as in the module documentation: z upward from the still (mean) water level, bed
/// at z = -h, crest at x = c t.
pub trait WaveKinematics {
    /// Mean (still-water) depth h, m.
    fn depth_m(&self) -> f64;
    /// Phase speed c, m/s.
    fn celerity_m_s(&self) -> f64;
    /// Surface elevation above the mean level, m.
    fn eta(&self, x_m: f64, t_s: f64) -> f64;
    /// Fluid velocity (u, w) in the fixed frame at (x, z), m/s; meaningful for -h <= z <= eta.
    fn velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64);
    /// Kinematic pressure p / rho (gauge, zero at the free surface to the theory's order), m^2/s^2.
    fn pressure_over_density(&self, x_m: f64, z_m: f64, t_s: f64) -> f64;
    /// Gauge pressure, Pa, for a fluid density rho (kg/m^3).
    fn pressure_pa(&self, x_m: f64, z_m: f64, t_s: f64, density_kg_m3: f64) -> f64 {
        density_kg_m3 * self.pressure_over_density(x_m, z_m, t_s)
    }
    /// Depth-averaged horizontal velocity at x, m/s: for a permanent wave c eta / (h + eta) with
    /// eta about the mean level (exact mass conservation in the wave's frame when the mean volume
    /// flux in the fixed frame is zero). Goring's paddle moves with this velocity.
    fn depth_averaged_velocity(&self, x_m: f64, t_s: f64) -> f64 {
        let eta = self.eta(x_m, t_s);
        self.celerity_m_s() * eta / (self.depth_m() + eta)
    }
}
