//! Errors of the `photogrammetry` stage.

use std::path::PathBuf;

/// Errors of the `photogrammetry` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PhotogrammetryError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A file could not be read for a reason other than its content (permissions, I/O).
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        message: String,
    },
    /// The computation failed: a singular system, no convergence, no intersection.
    #[error("{0}")]
    Failed(String),
}

impl crate::ErrorClass for PhotogrammetryError {
    fn is_bad_input(&self) -> bool {
        matches!(self, PhotogrammetryError::InvalidInput { .. })
    }
}

impl PhotogrammetryError {
    /// Shorthand for [`PhotogrammetryError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        PhotogrammetryError::InvalidInput {
            field: field.into(),
            message: message.into(),
        }
    }
}
