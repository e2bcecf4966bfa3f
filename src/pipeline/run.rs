//! Orchestration: run the stages that exist for a validated [`Pipeline`], in order, and say
//! which are still missing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use super::{Pipeline, PipelineError, SiteSource, Swell};
use crate::bathymetry::{self, Grid, GridAttributes, GridParams, GriddingMethod};
use crate::output::write_atomic;
use crate::profile::{self, ProfileParams};
use crate::refraction::{self, RefractionParams, rays};

/// Spacing of the beach profiles the pipeline extracts along each peak orthogonal, m.
pub const PROFILE_SPACING_M: f64 = 1.0;

/// The breaking peak of one swell (BRIEF section 3), `None` when the swell does not break on
/// the grid.
#[derive(Debug, Clone)]
pub struct SwellPeak {
    /// The scenario.
    pub swell: Swell,
    /// The peak node: x, y, depth and wave height there (m), or `None`.
    pub peak: Option<(f64, f64, f64, f64)>,
}

/// The peak orthogonal of one swell (the ray through the mean peak) and its profile.
#[derive(Debug, Clone)]
pub struct ScenarioProfile {
    /// The scenario name.
    pub name: String,
    /// Length of the orthogonal, m.
    pub orthogonal_length_m: f64,
    /// Distance of the mean peak along it, m.
    pub peak_s_m: f64,
    /// Fitted slope sections: (start s, end s, gradient denominator G of 1:G).
    pub sections: Vec<(f64, f64, f64)>,
    /// Orthogonal seabed gradient at the mean peak as the denominator G of 1:G (BRIEF eq. 28).
    pub break_gradient: Option<f64>,
}

/// The stages of the chain that `surfbreak run` does not run yet, with the issue that builds them.
pub const MISSING_STAGES: &[(&str, u32)] = &[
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
    /// Each swell's breaking peak, in matrix order.
    pub peaks: Vec<SwellPeak>,
    /// The mean peak position (x, y), m, over the swells that break.
    pub mean_peak_m: Option<(f64, f64)>,
    /// Each swell's peak orthogonal and profile (swells whose orthogonal could be traced).
    pub profiles: Vec<ScenarioProfile>,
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
    let mut stages_run = vec![("bathymetry".to_string(), t0.elapsed().as_secs_f64())];

    /* Refraction: every swell's field and breaking peak, in parallel; the mean peak */
    let t1 = Instant::now();
    let peaks = sweep_peaks(&grid, pipeline)?;
    write_atomic(
        out_dir.join("refraction").join("peaks.csv"),
        peaks_csv(&peaks).as_bytes(),
    )
    .map_err(|e| stage(e.into()))?;
    let found: Vec<(f64, f64)> = peaks
        .iter()
        .filter_map(|p| p.peak.map(|q| (q.0, q.1)))
        .collect();
    let mean_peak_m = (!found.is_empty()).then(|| {
        let n = found.len() as f64;
        (
            found.iter().map(|p| p.0).sum::<f64>() / n,
            found.iter().map(|p| p.1).sum::<f64>() / n,
        )
    });
    stages_run.push(("refraction and peaks".into(), t1.elapsed().as_secs_f64()));

    /* Orthogonal through the mean peak and the beach profile along it, per swell */
    let t2 = Instant::now();
    let profiles = match mean_peak_m {
        Some(mp) => peak_profiles(&grid, pipeline, mp, out_dir)?,
        None => Vec::new(),
    };
    stages_run.push((
        "peak orthogonals and profiles".into(),
        t2.elapsed().as_secs_f64(),
    ));

    Ok(RunSummary {
        grid_path,
        grid_shape: (grid.nx(), grid.ny()),
        nodata_cells: grid.nodata_count(),
        scenarios: pipeline.swells.len(),
        peaks,
        mean_peak_m,
        profiles,
        stages_run,
        stages_missing: MISSING_STAGES
            .iter()
            .map(|(s, i)| (s.to_string(), *i))
            .collect(),
    })
}

fn refraction_swell(s: &Swell, tide_m: f64) -> refraction::Swell {
    refraction::Swell {
        height_m: s.height_m,
        period_s: s.period_s,
        direction_deg: s.direction_deg,
        tide_m,
    }
}

fn scenario_error(name: &str, e: impl Into<crate::Error>) -> PipelineError {
    PipelineError::Stage {
        stage: format!("refraction ({name})"),
        source: Box::new(e.into()),
    }
}

/// Every swell's refraction field and breaking peak (BRIEF section 3), on all threads of the
/// current rayon pool; the order of the result is the matrix order, whatever the thread count.
pub fn sweep_peaks(grid: &Grid, pipeline: &Pipeline) -> Result<Vec<SwellPeak>, PipelineError> {
    let params = RefractionParams::default();
    pipeline
        .swells
        .par_iter()
        .map(|s| {
            let field = refraction::refract(grid, &refraction_swell(s, pipeline.tide_m), &params)
                .map_err(|e| scenario_error(&s.name, e))?;
            let peak = refraction::breaking_peak(&field)
                .map(|p| (p.x_m, p.y_m, p.depth_m, p.wave_height_m));
            Ok(SwellPeak {
                swell: s.clone(),
                peak,
            })
        })
        .collect()
}

fn peaks_csv(peaks: &[SwellPeak]) -> String {
    let mut s = String::from(
        "# breaking peak of each swell: the breaking node reached first (BRIEF section 3); empty where the swell does not break on the grid\n\
         scenario,height_m,period_s,direction_deg,peak_x_m,peak_y_m,peak_depth_m,peak_wave_height_m\n",
    );
    for p in peaks {
        let w = &p.swell;
        let cols = match p.peak {
            Some((x, y, d, h)) => format!("{x},{y},{d},{h}"),
            None => ",,,".into(),
        };
        s.push_str(&format!(
            "{},{},{},{},{cols}\n",
            w.name, w.height_m, w.period_s, w.direction_deg
        ));
    }
    s
}

/// For each swell, the orthogonal through the mean peak (the swell's peak orthogonal), the
/// beach profile along it with its slope sections and the seabed gradient at the peak; writes
/// `DIR/<scenario>/{orthogonal.csv, orthogonal.geojson, profile.csv}`.
fn peak_profiles(
    grid: &Grid,
    pipeline: &Pipeline,
    mean_peak: (f64, f64),
    out_dir: &Path,
) -> Result<Vec<ScenarioProfile>, PipelineError> {
    let params = RefractionParams::default();
    let (mx, my) = mean_peak;
    pipeline
        .swells
        .par_iter()
        .map(|s| {
            let err = |e: crate::Error| scenario_error(&s.name, e);
            let field = refraction::refract(grid, &refraction_swell(s, pipeline.tide_m), &params)
                .map_err(|e| err(e.into()))?;
            let medium = rays::RayMedium::from_field(&field);
            let orth = refraction::orthogonal_through(
                &field,
                &medium,
                mx,
                my,
                &rays::RayParams::for_field(&field),
            )
            .map_err(|e| err(e.into()))?;
            let line: Vec<(f64, f64)> = orth.points.iter().map(|p| (p.x_m, p.y_m)).collect();
            let prof = profile::extract_profile(
                grid,
                &line,
                pipeline.tide_m,
                &ProfileParams::with_spacing(PROFILE_SPACING_M),
            )
            .map_err(|e| err(e.into()))?;
            let wet: Vec<_> = prof.points.iter().filter(|p| p.depth_m > 0.0).collect();
            let sv: Vec<f64> = wet.iter().map(|p| p.s_m).collect();
            let dv: Vec<f64> = wet.iter().map(|p| p.depth_m).collect();
            let min_points = (20.0 / PROFILE_SPACING_M).ceil() as usize;
            let sections = profile::fit_sections(&sv, &dv, 4, min_points, 0.05)
                .iter()
                .map(|x| (x.s_start_m, x.s_end_m, x.gradient_denominator()))
                .collect();
            let peak_s_m = prof.nearest_s(mx, my).unwrap_or(orth.through_s_m);
            let break_gradient = prof
                .local_slope(peak_s_m, 20.0)
                .filter(|g| g.is_finite() && *g != 0.0)
                .map(|g| 1.0 / g.abs());
            let dir = out_dir.join(&s.name);
            write_atomic(dir.join("orthogonal.csv"), orth.to_csv().as_bytes())
                .map_err(|e| err(e.into()))?;
            let geo = orth.to_geojson(serde_json::json!({
                "scenario": s.name, "through_x_m": mx, "through_y_m": my,
                "description": "peak orthogonal: the wave ray through the mean breaking peak",
            }));
            write_atomic(dir.join("orthogonal.geojson"), geo.to_string().as_bytes())
                .map_err(|e| err(e.into()))?;
            write_atomic(dir.join("profile.csv"), prof.to_csv().as_bytes())
                .map_err(|e| err(e.into()))?;
            Ok(ScenarioProfile {
                name: s.name.clone(),
                orthogonal_length_m: orth.length_m(),
                peak_s_m,
                sections,
                break_gradient,
            })
        })
        .collect()
}
