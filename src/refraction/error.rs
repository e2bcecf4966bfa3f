//! Errors of the `refraction` stage.

/// Errors of the `refraction` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RefractionError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The computation could not produce a result (no breaking cell, a degenerate ray, ...).
    #[error("refraction failed: {message}")]
    Failed {
        /// What failed.
        message: String,
    },
    /// Writing an output (map, CSV) failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl RefractionError {
    /// Bad input naming `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidInput {
            field: field.into(),
            message: message.into(),
        }
    }

    /// A failed computation.
    pub fn failed(message: impl Into<String>) -> Self {
        Self::Failed {
            message: message.into(),
        }
    }
}

impl crate::ErrorClass for RefractionError {
    fn is_bad_input(&self) -> bool {
        match self {
            RefractionError::InvalidInput { .. } => true,
            RefractionError::Failed { .. } => false,
            RefractionError::Output(e) => crate::ErrorClass::is_bad_input(e),
        }
    }
}
