//! Free surface from SPH particles: colour field, marching squares, overturning (BRIEF section 7).
//!
//! Filled by issue 7.

mod error;

pub use error::SurfaceError;
