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
    /// Fewer points than the five unknowns of the cubic.
    #[error("barrel points: {found} given, at least 5 are needed to fit the cubic")]
    TooFewPoints {
        /// How many points were given.
        found: usize,
    },
    /// The points cannot define a loop (all identical or all on one line).
    #[error("barrel points: {message}")]
    Degenerate {
        /// What is wrong with the point set.
        message: String,
    },
    /// The fit itself failed (solver error or non-finite result).
    #[error("barrel fit failed: {message}")]
    Failed {
        /// What went wrong.
        message: String,
    },
}

impl crate::ErrorClass for BarrelError {
    fn is_bad_input(&self) -> bool {
        matches!(
            self,
            BarrelError::InvalidInput { .. }
                | BarrelError::TooFewPoints { .. }
                | BarrelError::Degenerate { .. }
        )
    }
}
