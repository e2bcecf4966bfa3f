//! The crate-wide error type: one variant per stage, each wrapping that stage's own error.
//!
//! Every error knows whether it was caused by bad input (exit code 2 at the CLI) or by a
//! computation that failed (exit code 1), through [`ErrorClass`].

/// Whether an error is the user's input or a failed computation.
pub trait ErrorClass {
    /// `true` when the error is caused by bad input or usage (CLI exit code 2);
    /// `false` when a computation failed (diverged, singular, I/O trouble: exit code 1).
    fn is_bad_input(&self) -> bool;
}

/// Any error surfbreak's library can return.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Writing an output file failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// A malformed CSV table.
    #[error(transparent)]
    Table(#[from] crate::io::TableError),
    /// A NetCDF file could not be read or written.
    #[error(transparent)]
    Netcdf(#[from] crate::io::NetcdfError),
    /// Bathymetry: reading, writing or gridding.
    #[error(transparent)]
    Bathymetry(#[from] crate::bathymetry::BathymetryError),
    /// Wave theory.
    #[error(transparent)]
    Waves(#[from] crate::waves::WavesError),
    /// Refraction field and orthogonals.
    #[error(transparent)]
    Refraction(#[from] crate::refraction::RefractionError),
    /// Beach profile.
    #[error(transparent)]
    Profile(#[from] crate::profile::ProfileError),
    /// SPH simulation.
    #[error(transparent)]
    Sph(#[from] crate::sph::SphError),
    /// Free-surface extraction.
    #[error(transparent)]
    Surface(#[from] crate::surface::SurfaceError),
    /// Barrel fitting.
    #[error(transparent)]
    Barrel(#[from] crate::barrel::BarrelError),
    /// Photogrammetry.
    #[error(transparent)]
    Photogrammetry(#[from] crate::photogrammetry::PhotogrammetryError),
    /// Pipeline configuration and orchestration.
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::PipelineError),
}

impl ErrorClass for Error {
    fn is_bad_input(&self) -> bool {
        match self {
            Error::Output(e) => e.is_bad_input(),
            Error::Table(e) => e.is_bad_input(),
            Error::Netcdf(e) => e.is_bad_input(),
            Error::Bathymetry(e) => e.is_bad_input(),
            Error::Waves(e) => e.is_bad_input(),
            Error::Refraction(e) => e.is_bad_input(),
            Error::Profile(e) => e.is_bad_input(),
            Error::Sph(e) => e.is_bad_input(),
            Error::Surface(e) => e.is_bad_input(),
            Error::Barrel(e) => e.is_bad_input(),
            Error::Photogrammetry(e) => e.is_bad_input(),
            Error::Pipeline(e) => e.is_bad_input(),
        }
    }
}

/// `Result` with surfbreak's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
