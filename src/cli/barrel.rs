//! `surfbreak fit-barrel` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak fit-barrel`.
#[derive(Debug, Args)]
pub struct FitBarrelArgs {
    /// Points CSV `x,z` in a vertical plane (x shoreward, z up).
    #[arg(long)]
    pub points: PathBuf,
    /// Wave height at breaking, m (for l/H and w/H).
    #[arg(long = "wave-height")]
    pub wave_height: Option<f64>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak fit-barrel`.
pub fn fit(_args: FitBarrelArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("fit-barrel", 7))
}
