//! Errors of the bathymetry stage.

use std::path::PathBuf;

/// Errors of the bathymetry stage: reading, writing, gridding, cropping.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BathymetryError {
    /// A value in an input file is malformed or out of range.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// 1-based line number, when it is known.
        line: Option<usize>,
        /// What was wrong and what was expected (names the column or field).
        message: String,
    },
    /// An argument is out of range or malformed; the message names it.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The option or field at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// An I/O error on a named path.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Writing the output failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl crate::ErrorClass for BathymetryError {
    fn is_bad_input(&self) -> bool {
        match self {
            BathymetryError::BadFile { .. } | BathymetryError::InvalidInput { .. } => true,
            BathymetryError::Io { source, .. } => source.kind() == std::io::ErrorKind::NotFound,
            BathymetryError::Output(e) => crate::ErrorClass::is_bad_input(e),
        }
    }
}

impl BathymetryError {
    /// Shorthand for [`BathymetryError::InvalidInput`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        BathymetryError::InvalidInput {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Shorthand for [`BathymetryError::BadFile`].
    pub fn bad_file(
        path: impl Into<PathBuf>,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        BathymetryError::BadFile {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
}
