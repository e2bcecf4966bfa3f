//! The 2D beach profile along a wave orthogonal (BRIEF section 3).
//!
//! Filled by issue 4.

mod error;

pub use error::ProfileError;
