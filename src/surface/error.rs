//! Errors of the `surface` stage.

/// Errors of the `surface` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SurfaceError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
}

impl crate::ErrorClass for SurfaceError {
    fn is_bad_input(&self) -> bool {
        matches!(self, SurfaceError::InvalidInput { .. })
    }
}
