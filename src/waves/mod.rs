//! Wave theory: linear dispersion (BRIEF eq. 1-2), Jacobi elliptic functions, cnoidal (eq. 25),
//! solitary (eq. 24) and stream-function waves, Goring's wavemaker and breaking criteria (eq. 5-7, 26).
//!
//! Filled by issue 3.

pub mod dispersion;
mod error;

pub use dispersion::{LinearWave, linear_wave, wavenumber};
pub use error::WavesError;
