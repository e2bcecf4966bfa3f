//! `surfbreak refract` and `surfbreak profile` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak refract`.
#[derive(Debug, Args)]
pub struct RefractArgs {
    /// Bathymetry grid (.nc, .asc, .csv).
    #[arg(long)]
    pub grid: PathBuf,
    /// Offshore wave height, m.
    #[arg(long)]
    pub height: f64,
    /// Wave period, s.
    #[arg(long)]
    pub period: f64,
    /// Nautical direction the swell comes FROM, degrees clockwise from north.
    #[arg(long)]
    pub direction: f64,
    /// Tide level above the datum, m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub tide: f64,
    /// Breaker index H/h.
    #[arg(long, default_value_t = 0.78)]
    pub gamma: f64,
    /// Trace the orthogonal through X,Y instead of this swell's peak.
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub through: Option<String>,
    /// Points CSV `x,y` to sample the field at.
    #[arg(long)]
    pub probe: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "refraction")]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `surfbreak profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Bathymetry grid (.nc, .asc, .csv).
    #[arg(long)]
    pub grid: PathBuf,
    /// Orthogonal CSV (`s_m, x_m, y_m, depth_m`).
    #[arg(long)]
    pub orthogonal: PathBuf,
    /// Resampling spacing, m.
    #[arg(long)]
    pub spacing: f64,
    /// Output profile CSV.
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak refract`.
pub fn refract(_args: RefractArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("refract", 4))
}

/// `surfbreak profile`.
pub fn profile(_args: ProfileArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("profile", 4))
}
