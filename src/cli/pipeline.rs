//! `surfbreak run`, `merge` and `tradeoff` (CONTRACT.md, pipeline).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Pipeline file.
    #[arg(default_value = "pipelines/whangamata.toml")]
    pub pipeline: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Run only these scenarios (repeatable).
    #[arg(long)]
    pub scenario: Vec<String>,
    /// Fidelity preset: draft, standard or fine.
    #[arg(long)]
    pub fidelity: Option<String>,
    /// Run shard I of N (1-based), e.g. 2/4.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `surfbreak merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard output directories.
    pub dirs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// Arguments of `surfbreak tradeoff`.
#[derive(Debug, Args)]
pub struct TradeoffArgs {
    /// Output directory.
    #[arg(long, default_value = "tradeoff")]
    pub out: PathBuf,
}

/// `surfbreak run`.
pub fn run(_args: RunArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("run", 9))
}

/// `surfbreak merge`.
pub fn merge(_args: MergeArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("merge", 9))
}

/// `surfbreak tradeoff`.
pub fn tradeoff(_args: TradeoffArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("tradeoff", 9))
}
