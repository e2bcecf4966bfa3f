//! Errors of the `profile` stage.

/// Errors of the `profile` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ProfileError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
}

impl ProfileError {
    /// Bad input naming `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidInput {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl crate::ErrorClass for ProfileError {
    fn is_bad_input(&self) -> bool {
        matches!(self, ProfileError::InvalidInput { .. })
    }
}
