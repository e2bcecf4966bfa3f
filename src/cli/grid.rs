//! `surfbreak grid` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::CliError;

/// Gridding method.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MethodArg {
    /// Linear interpolation on a Delaunay triangulation (default).
    Linear,
    /// Sibson natural-neighbour interpolation.
    Natural,
    /// Inverse-distance weighting.
    Idw,
}

/// Arguments of `surfbreak grid`.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// Soundings CSV with a header `x,y` and `elevation` (z up) or `depth` (positive down).
    #[arg(long, value_name = "FILE.csv")]
    pub soundings: PathBuf,
    /// Cell size, m.
    #[arg(long, value_name = "METRES")]
    pub cell: f64,
    /// Interpolation method.
    #[arg(long, value_enum, default_value = "linear")]
    pub method: MethodArg,
    /// Grid extent XMIN,YMIN,XMAX,YMAX in metres (default: the soundings' extent).
    #[arg(long, value_name = "XMIN,YMIN,XMAX,YMAX", allow_hyphen_values = true)]
    pub bounds: Option<String>,
    /// Output grid; the format follows the extension: .nc, .asc or .csv.
    #[arg(long, value_name = "GRID")]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak grid`.
pub fn grid(_args: GridArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("grid", 2))
}
