//! `surfbreak grid` (CONTRACT.md, stage commands).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use surfbreak::bathymetry::{self, Bounds, GridAttributes, GridParams, GriddingMethod};

use super::CliError;
use super::common::print_json;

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

impl From<MethodArg> for GriddingMethod {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Linear => GriddingMethod::Linear,
            MethodArg::Natural => GriddingMethod::Natural,
            MethodArg::Idw => GriddingMethod::Idw,
        }
    }
}

/// Arguments of `surfbreak grid`.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// Soundings CSV with a header `x,y` and `elevation` (z up) or `depth` (positive down).
    #[arg(long, value_name = "FILE.csv")]
    pub soundings: PathBuf,
    /// Cell size, m.
    #[arg(long, value_name = "METRES", allow_hyphen_values = true)]
    pub cell: f64,
    /// Interpolation method.
    #[arg(long, value_enum, default_value = "linear")]
    pub method: MethodArg,
    /// Grid extent XMIN,YMIN,XMAX,YMAX in metres (default: the soundings' extent).
    #[arg(long, value_name = "XMIN,YMIN,XMAX,YMAX", allow_hyphen_values = true)]
    pub bounds: Option<String>,
    /// Longest Delaunay edge, m, of a triangle whose nodes get values; nodes in longer
    /// triangles are no-data (default: 4 times the median edge length).
    #[arg(long, value_name = "METRES")]
    pub max_edge: Option<f64>,
    /// Fill no-data nodes within this distance of a sounding by inverse-distance weighting,
    /// m, and count them as extrapolated (default 0: no extrapolation).
    #[arg(long, value_name = "METRES", default_value_t = 0.0)]
    pub extrapolate: f64,
    /// Output grid; the format follows the extension: .nc, .asc or .csv.
    #[arg(long, value_name = "GRID")]
    pub out: PathBuf,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The grid formats `write_grid` knows, by extension (CONTRACT.md).
const GRID_EXTENSIONS: [&str; 3] = ["nc", "asc", "csv"];

/// Refuse an unknown output extension before any work is done.
fn check_extension(path: &Path) -> Result<(), CliError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if GRID_EXTENSIONS.contains(&ext) {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "--out {}: unknown output extension {ext:?}; expected .nc, .asc or .csv",
            path.display()
        )))
    }
}

/// `surfbreak grid`.
pub fn grid(args: GridArgs) -> Result<(), CliError> {
    // Everything that can be checked without the soundings is checked first.
    check_extension(&args.out)?;
    let bounds = args.bounds.as_deref().map(Bounds::parse).transpose()?;
    let params = GridParams {
        cell_m: args.cell,
        method: args.method.into(),
        bounds,
        max_edge_m: args.max_edge,
        extrapolate_m: args.extrapolate,
        ..GridParams::default()
    };
    params.validate()?;
    if let Some(b) = bounds {
        // The size check needs only the bounds.
        params.grid_spec(&b)?;
    }

    let soundings = bathymetry::read_soundings(&args.soundings)?;
    eprintln!(
        "{}: {} soundings ({} duplicate readings merged)",
        args.soundings.display(),
        soundings.len(),
        soundings.merged_duplicates()
    );
    let gridded = bathymetry::grid_soundings(&soundings, &params)?;
    let r = &gridded.report;
    eprintln!(
        "{} x {} nodes at {} m ({}): {} interpolated, {} extrapolated, {} no-data ({} outside the soundings' hull, {} in triangles with an edge over {:.1} m; median edge {:.1} m)",
        r.nx,
        r.ny,
        r.cell_m,
        r.method.name(),
        r.interpolated_cells,
        r.extrapolated_cells,
        r.nodata_cells,
        r.outside_hull_cells,
        r.sparse_cells,
        r.max_edge_m,
        r.median_edge_m
    );
    let attrs = GridAttributes {
        title: format!("Bathymetry gridded from {}", args.soundings.display()),
        source: format!(
            "surfbreak grid --method {} --cell {} from {} soundings",
            r.method.name(),
            r.cell_m,
            r.soundings
        ),
        history: format!(
            "{} interpolated, {} extrapolated (within {} m of a sounding), {} no-data nodes; no-data outside the soundings' convex hull and in Delaunay triangles with an edge longer than {:.3} m",
            r.interpolated_cells,
            r.extrapolated_cells,
            params.extrapolate_m,
            r.nodata_cells,
            r.max_edge_m
        ),
    };
    bathymetry::write_grid(&args.out, &gridded.grid, &attrs)?;
    if args.json {
        print_json(&serde_json::json!({
            "nx": r.nx,
            "ny": r.ny,
            "cell_m": r.cell_m,
            "nodata_cells": r.nodata_cells,
            "extrapolated_cells": r.extrapolated_cells,
            "interpolated_cells": r.interpolated_cells,
            "outside_hull_cells": r.outside_hull_cells,
            "sparse_cells": r.sparse_cells,
            "max_edge_m": r.max_edge_m,
            "median_edge_m": r.median_edge_m,
            "soundings": r.soundings,
            "merged_duplicates": soundings.merged_duplicates(),
            "method": r.method.name(),
            "x0_m": gridded.grid.x0_m,
            "y0_m": gridded.grid.y0_m,
            "out": args.out.display().to_string(),
        }))?;
    }
    Ok(())
}
