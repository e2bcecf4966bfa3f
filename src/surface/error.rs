//! Errors of the `surface` stage.

use std::path::PathBuf;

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
    /// A particle frame that does not follow the shared VTK format.
    #[error("{}{}: {message}", path.display(), if *line > 0 { format!(", line {line}") } else { String::new() })]
    Frame {
        /// The frame file.
        path: PathBuf,
        /// 1-based line (0 when not known).
        line: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A frame file could not be read (I/O, not its content).
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        message: String,
    },
    /// Contouring failed.
    #[error("marching squares failed: {message}")]
    Contour {
        /// The contour crate's message.
        message: String,
    },
}

impl crate::ErrorClass for SurfaceError {
    fn is_bad_input(&self) -> bool {
        matches!(
            self,
            SurfaceError::InvalidInput { .. } | SurfaceError::Frame { .. }
        )
    }
}
