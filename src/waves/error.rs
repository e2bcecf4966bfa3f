//! Errors of the `waves` stage.

/// Errors of the `waves` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WavesError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The inputs are valid numbers but no wave of this theory exists for them (for example a
    /// cnoidal period shorter than the theory's minimum at this height and depth).
    #[error("no {theory} wave for these inputs: {message}")]
    NoSolution {
        /// The wave theory asked for.
        theory: String,
        /// Why, and what to use instead.
        message: String,
    },
    /// An iterative solver did not converge; the state at failure is reported.
    #[error(
        "{solver} did not converge: {message} (height step {height_step}/{height_steps}, \
         {iterations} iterations, last correction {last_correction:.3e}, residual {residual:.3e})"
    )]
    NotConverged {
        /// Which solver.
        solver: String,
        /// What went wrong.
        message: String,
        /// The height step at which it failed (1-based).
        height_step: usize,
        /// Number of height steps planned.
        height_steps: usize,
        /// Newton iterations done in the failing step.
        iterations: usize,
        /// Largest absolute Newton correction in the last iteration (dimensionless).
        last_correction: f64,
        /// Largest absolute residual of the equations (dimensionless).
        residual: f64,
    },
}

impl crate::ErrorClass for WavesError {
    fn is_bad_input(&self) -> bool {
        matches!(
            self,
            WavesError::InvalidInput { .. } | WavesError::NoSolution { .. }
        )
    }
}

/// Check that a value is finite and > 0, naming the field otherwise.
pub(crate) fn check_positive(field: &str, v: f64) -> Result<(), WavesError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(WavesError::InvalidInput {
            field: field.into(),
            message: format!("must be a finite number > 0, got {v}"),
        })
    }
}

/// Check that the relative height H/h lies in (0, 1).
pub(crate) fn check_relative_height(height_m: f64, depth_m: f64) -> Result<(), WavesError> {
    check_positive("height_m", height_m)?;
    check_positive("depth_m", depth_m)?;
    if height_m / depth_m >= 1.0 {
        return Err(WavesError::InvalidInput {
            field: "height_m".into(),
            message: format!(
                "H/h = {} must be < 1 (height {height_m} m, depth {depth_m} m)",
                height_m / depth_m
            ),
        });
    }
    Ok(())
}
