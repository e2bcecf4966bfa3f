//! Errors of the `sph` stage.

use std::fmt;

/// The state of one particle, for divergence reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleState {
    /// Stable particle id (as in the VTK frames).
    pub id: u32,
    /// Whether it is a fluid particle (else a boundary particle).
    pub fluid: bool,
    /// Position x, m.
    pub x_m: f64,
    /// Position z, m.
    pub z_m: f64,
    /// Velocity u, m/s.
    pub u_m_s: f64,
    /// Velocity w, m/s.
    pub w_m_s: f64,
    /// Density, kg/m^3.
    pub rho_kg_m3: f64,
}

impl fmt::Display for ParticleState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {}: x={:.6e} m z={:.6e} m u={:.4e} m/s w={:.4e} m/s rho={:.6e} kg/m3",
            if self.fluid { "fluid" } else { "boundary" },
            self.id,
            self.x_m,
            self.z_m,
            self.u_m_s,
            self.w_m_s,
            self.rho_kg_m3
        )
    }
}

/// Why a run was declared diverged.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DivergenceKind {
    /// A position, velocity or density is not finite.
    NotFinite,
    /// A density left the accepted range of the equation of state.
    DensityOutOfRange {
        /// Lowest accepted density, kg/m^3.
        min_kg_m3: f64,
        /// Highest accepted density, kg/m^3.
        max_kg_m3: f64,
    },
    /// A particle left the computational domain.
    Escaped,
    /// The time step fell below 1/16 of the preferred (acoustic) step.
    StepCollapsed {
        /// The step the CFL condition asked for, s.
        dt_s: f64,
        /// The preferred step cfl h / c0, s.
        preferred_s: f64,
    },
}

impl fmt::Display for DivergenceKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DivergenceKind::NotFinite => write!(f, "non-finite state (NaN or infinity)"),
            DivergenceKind::DensityOutOfRange {
                min_kg_m3,
                max_kg_m3,
            } => write!(
                f,
                "density outside the equation of state's range [{min_kg_m3}, {max_kg_m3}] kg/m3"
            ),
            DivergenceKind::Escaped => write!(f, "particles left the domain"),
            DivergenceKind::StepCollapsed { dt_s, preferred_s } => write!(
                f,
                "time step collapsed to {dt_s:.3e} s (< 1/16 of the preferred {preferred_s:.3e} s)"
            ),
        }
    }
}

/// Errors of the `sph` stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SphError {
    /// An input value is out of range or malformed; the message names the field.
    #[error("{field}: {message}")]
    InvalidInput {
        /// The file, field or option at fault.
        field: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// The run diverged; the state before the failed step is kept by the caller.
    #[error("SPH run diverged at step {step}, t = {t_s:.6e} s: {kind}; offending particles ({count} in all):\n{}", .particles.iter().map(|p| format!("  {p}")).collect::<Vec<_>>().join("\n"))]
    Diverged {
        /// The step that failed.
        step: u64,
        /// Simulated time at the start of that step, s.
        t_s: f64,
        /// Why.
        kind: DivergenceKind,
        /// How many particles were at fault.
        count: usize,
        /// Up to 20 of them, with their state after the failed step.
        particles: Vec<ParticleState>,
    },
    /// A checkpoint file could not be read or does not fit this build.
    #[error("{path}: bad checkpoint: {message}")]
    Checkpoint {
        /// The checkpoint file.
        path: String,
        /// What was wrong.
        message: String,
    },
    /// Writing an output failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl SphError {
    /// An [`SphError::InvalidInput`] for `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SphError::InvalidInput {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl crate::ErrorClass for SphError {
    fn is_bad_input(&self) -> bool {
        match self {
            SphError::InvalidInput { .. } | SphError::Checkpoint { .. } => true,
            SphError::Output(e) => e.is_bad_input(),
            SphError::Diverged { .. } => false,
        }
    }
}
