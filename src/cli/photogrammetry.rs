//! `surfbreak resect`, `project` and `rectify` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak resect`.
#[derive(Debug, Args)]
pub struct ResectArgs {
    /// Ground control points CSV `id,u_px,v_px,x_m,y_m,z_m`.
    #[arg(long)]
    pub gcp: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// Fix the camera position at X,Y,Z and solve the orientation only.
    #[arg(
        long = "fix-position",
        value_name = "X,Y,Z",
        allow_hyphen_values = true
    )]
    pub fix_position: Option<String>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `surfbreak project`.
#[derive(Debug, Args)]
pub struct ProjectArgs {
    /// Pose JSON from `resect`.
    #[arg(long)]
    pub pose: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// World points CSV `x_m,y_m,z_m`.
    #[arg(long)]
    pub points: PathBuf,
}

/// Arguments of `surfbreak rectify`.
#[derive(Debug, Args)]
pub struct RectifyArgs {
    /// Pose JSON from `resect`.
    #[arg(long)]
    pub pose: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// Image points CSV `id,u_px,v_px`.
    #[arg(long)]
    pub points: PathBuf,
    /// Rectify onto the horizontal plane z = M.
    #[arg(long = "plane-z", allow_hyphen_values = true)]
    pub plane_z: Option<f64>,
    /// Rectify onto the vertical surface through this orthogonal CSV.
    #[arg(long)]
    pub orthogonal: Option<PathBuf>,
    /// Output CSV (default: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `surfbreak resect`.
pub fn resect(_args: ResectArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("resect", 8))
}

/// `surfbreak project`.
pub fn project(_args: ProjectArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("project", 8))
}

/// `surfbreak rectify`.
pub fn rectify(_args: RectifyArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("rectify", 8))
}
