//! Errors of the `barrel` stage.

/// Errors of the `barrel` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BarrelError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
}

impl crate::ErrorClass for BarrelError {
    fn is_bad_input(&self) -> bool {
        matches!(self, BarrelError::InvalidInput { .. })
    }
}
