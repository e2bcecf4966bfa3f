//! `surfbreak sph` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak sph`.
#[derive(Debug, Args)]
pub struct SphArgs {
    /// A case file (CASE.toml); or use --case.
    pub case_file: Option<PathBuf>,
    /// A built-in case: hydrostatic, elliptic-drop, dambreak, seiche, solitary-tank,
    /// cnoidal-tank, plane-beach, synolakis, profile.
    #[arg(long)]
    pub case: Option<String>,
    /// Override a case parameter, KEY=VALUE (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue from a checkpoint.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// Run without output and report speed.
    #[arg(long)]
    pub bench: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak sph`.
pub fn run(_args: SphArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("sph", 5))
}
