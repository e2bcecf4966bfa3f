//! Weakly compressible SPH in 2D (BRIEF section 4, eq. 8-21).
//!
//! Filled by issues 5 and 6.

mod error;

pub use error::SphError;
