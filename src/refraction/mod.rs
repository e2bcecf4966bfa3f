//! Refraction-shoaling field over a grid (eikonal phase, energy flux), wave rays and the
//! breaking peak (BRIEF section 3, eq. 1-5).
//!
//! Filled by issue 4.

mod error;

pub use error::RefractionError;
