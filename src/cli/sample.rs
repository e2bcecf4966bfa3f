//! `surfbreak sample` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak sample`.
#[derive(Debug, Args)]
pub struct SampleArgs {
    /// Grid file: .nc, .asc or .csv.
    #[arg(long, value_name = "GRID")]
    pub grid: PathBuf,
    /// Points CSV with a header `x,y`.
    #[arg(long, value_name = "FILE.csv")]
    pub points: PathBuf,
}

/// `surfbreak sample`.
pub fn sample(_args: SampleArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("sample", 2))
}
