//! Errors of the `pipeline` stage.

/// Errors of the `pipeline` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
}

impl crate::ErrorClass for PipelineError {
    fn is_bad_input(&self) -> bool {
        matches!(self, PipelineError::InvalidInput { .. })
    }
}
