//! Camera resection, projection and rectification with the collinearity equations
//! (BRIEF section 8, eq. 29-30).
//!
//! Filled by issue 8.

mod error;

pub use error::PhotogrammetryError;
