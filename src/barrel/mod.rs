//! Longuet-Higgins' cubic fitted to barrel points (BRIEF eq. 27-28).
//!
//! Filled by issue 7.

mod error;

pub use error::BarrelError;
