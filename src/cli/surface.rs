//! `surfbreak surface` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak surface`.
#[derive(Debug, Args)]
pub struct SurfaceArgs {
    /// An SPH run directory (with frames/).
    #[arg(long)]
    pub run: PathBuf,
    /// Output directory (default: the run directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak surface`.
pub fn run(_args: SurfaceArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("surface", 7))
}
