//! Orchestration: run the stages that exist for a validated [`Pipeline`], in order, and say
//! which are still missing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{Pipeline, PipelineError, SiteSource};
use crate::bathymetry::{self, GridAttributes, GridParams, GriddingMethod};

/// The stages of the chain that `surfbreak run` does not run yet, with the issue that builds them.
pub const MISSING_STAGES: &[(&str, u32)] = &[
    ("refraction, peak and orthogonals for the swell matrix", 9),
    ("beach profile per scenario", 9),
    ("SPH wave train over each profile", 6),
    ("free surface and barrel fit per scenario", 9),
    (
        "comparison with the field barrel table (summary.csv, report)",
        9,
    ),
];

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// The gridded site written to the output directory.
    pub grid_path: PathBuf,
    /// Grid columns and rows.
    pub grid_shape: (usize, usize),
    /// No-data nodes of the site grid.
    pub nodata_cells: usize,
    /// Number of swell scenarios in the matrix.
    pub scenarios: usize,
    /// Stages run, with their wall time in seconds.
    pub stages_run: Vec<(String, f64)>,
    /// Stages not built yet (name, issue).
    pub stages_missing: Vec<(String, u32)>,
}

/// Run the pipeline into `out_dir`.
pub fn run_pipeline(pipeline: &Pipeline, out_dir: &Path) -> Result<RunSummary, PipelineError> {
    let t0 = Instant::now();
    let stage = |e: crate::Error| PipelineError::Stage {
        stage: "bathymetry".into(),
        source: Box::new(e),
    };
    let (grid, attrs) = match &pipeline.site {
        SiteSource::Soundings {
            path,
            cell_m,
            method,
        } => {
            let soundings = bathymetry::read_soundings(path).map_err(|e| stage(e.into()))?;
            let method = match method.as_str() {
                "natural" => GriddingMethod::Natural,
                "idw" => GriddingMethod::Idw,
                _ => GriddingMethod::Linear,
            };
            let params = GridParams {
                cell_m: *cell_m,
                method,
                ..GridParams::default()
            };
            let g = bathymetry::grid_soundings(&soundings, &params).map_err(|e| stage(e.into()))?;
            let attrs = GridAttributes {
                title: format!("site grid for {}", pipeline.path.display()),
                source: format!(
                    "{} gridded by surfbreak ({})",
                    path.display(),
                    method.name()
                ),
                history: format!(
                    "{} interpolated, {} extrapolated, {} no-data nodes",
                    g.report.interpolated_cells, g.report.extrapolated_cells, g.report.nodata_cells
                ),
            };
            (g.grid, attrs)
        }
        SiteSource::Grid(path) => {
            let g = bathymetry::read_grid(path).map_err(|e| stage(e.into()))?;
            let attrs = GridAttributes {
                title: format!("site grid for {}", pipeline.path.display()),
                source: format!("read from {}", path.display()),
                history: String::new(),
            };
            (g, attrs)
        }
    };
    let grid_path = out_dir.join("site").join("grid.nc");
    bathymetry::write_grid(&grid_path, &grid, &attrs).map_err(|e| stage(e.into()))?;
    Ok(RunSummary {
        grid_path,
        grid_shape: (grid.nx(), grid.ny()),
        nodata_cells: grid.nodata_count(),
        scenarios: pipeline.swells.len(),
        stages_run: vec![("bathymetry".into(), t0.elapsed().as_secs_f64())],
        stages_missing: MISSING_STAGES
            .iter()
            .map(|(s, i)| (s.to_string(), *i))
            .collect(),
    })
}
