//! Orchestration: the whole chain for a validated [`Pipeline`] (issue 9).
//!
//! 1. The site grid (gridded or read; always recomputed, it takes a fraction of a second) and
//!    its hash.
//! 2. Every swell's refraction field and breaking peak (BRIEF section 3), on all threads, each
//!    cached; the mean peak over the swells that break. Every run and every shard does all
//!    swells: the mean peak, hence every profile, depends on all of them.
//! 3. Per scenario of this run (the `--scenario` names, then the shard's share): the orthogonal
//!    through the mean peak and the beach profile along it with its slope sections (cached,
//!    in parallel); for the scenarios chosen for SPH, the SPH stage and the surface and barrel
//!    stage ([`super::sph_stage`], cached and resumable).
//! 4. The rows of `summary.csv`, compared with the field table and Mead and Black's
//!    regression ([`super::summary`]); `study.json` (what `surfbreak merge` joins), the report
//!    and the figures.
//!
//! A scenario whose stage fails becomes a row with status `failed` and the diagnosis; the
//! other scenarios go on.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::cache::{Cache, InputHash};
use super::sph_stage::{SphInputs, run_sph, run_surface};
use super::summary::{FieldStats, SummaryRow, read_field_table, summary_csv};
use super::{Fidelity, Pipeline, PipelineError, SiteSource, SphSelection, Swell};
use crate::bathymetry::{self, Grid, GridAttributes, GridParams, GriddingMethod};
use crate::output::{OutputError, write_atomic};
use crate::profile::{self, ProfileParams};
use crate::refraction::{self, RefractionParams, rays};
use crate::waves::breaking::{BreakerType, iribarren};

/// How to run a pipeline.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output directory.
    pub out_dir: PathBuf,
    /// Run only these scenarios (empty: all). Named scenarios go through every stage,
    /// SPH included, unless the pipeline's `sph.scenarios` is `"none"`.
    pub scenarios: Vec<String>,
    /// Run shard `i` of `n` (1-based): the scenarios whose matrix index is `i - 1` modulo `n`.
    pub shard: Option<(usize, usize)>,
    /// Fidelity preset overriding the pipeline's.
    pub fidelity: Option<Fidelity>,
    /// Progress bars on stderr.
    pub progress: bool,
}

/// Wall time of one stage in this invocation, with how many items came from the cache.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageTime {
    /// Stage name.
    pub stage: String,
    /// Wall time in this invocation, s.
    pub wall_s: f64,
    /// Items computed.
    pub computed: usize,
    /// Items taken from the cache.
    pub cached: usize,
}

/// Everything a run produced that the summary, the report and `merge` need (`study.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Study {
    /// The pipeline file.
    pub pipeline: PathBuf,
    /// Hash of everything that defines the study (site grid, tide, swell matrix, preset, SPH
    /// selection and keys, field table): shards merge only when theirs are equal.
    pub study_hash: String,
    /// The preset.
    pub fidelity: Fidelity,
    /// Grid columns and rows.
    pub grid_shape: (usize, usize),
    /// Grid cell, m.
    pub cell_m: f64,
    /// No-data nodes.
    pub nodata_cells: usize,
    /// This run's shard, if any.
    pub shard: Option<(usize, usize)>,
    /// Every scenario of the matrix, in order.
    pub scenarios_all: Vec<String>,
    /// Scenarios chosen for SPH (whole matrix).
    pub sph_scenarios: Vec<String>,
    /// Swells that break on the grid.
    pub breaking_swells: usize,
    /// The mean peak (x, y), m.
    pub mean_peak_m: Option<(f64, f64)>,
    /// The rows of this run (its scenarios), in matrix order.
    pub rows: Vec<SummaryRow>,
    /// Stage timings of this invocation.
    pub stages: Vec<StageTime>,
    /// The field table statistics, if a table was given.
    pub field: Option<FieldStats>,
    /// Wall time of this invocation, s.
    pub wall_s: f64,
}

/// Per-scenario profile stage result (`meta.json` of `cache/profile/<hash>/`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileMeta {
    /// Length of the orthogonal, m.
    pub orthogonal_length_m: f64,
    /// Distance of the mean peak along it, m.
    pub peak_s_m: f64,
    /// Slope sections: (start s, end s, G of 1:G).
    pub sections: Vec<(f64, f64, f64)>,
    /// Seabed gradient at the mean peak, G of 1:G.
    pub break_gradient: Option<f64>,
    /// Depth at the seaward end of the profile, m.
    pub seaward_depth_m: f64,
    /// Compute time, s.
    pub wall_s: f64,
}

/// A swell's breaking peak: x, y, depth and wave height (m), or `None`.
pub type PeakNode = Option<(f64, f64, f64, f64)>;

/// What [`sweep_peaks`] returns: the peaks, each failed swell's diagnosis, the number computed.
pub type PeakSweep = (Vec<PeakNode>, Vec<Option<String>>, usize);

/// Half-width of the window of the seabed gradient at the break, m.
pub const GRADIENT_HALF_WINDOW_M: f64 = 20.0;

fn stage_err(stage: &str, e: impl Into<crate::Error>) -> PipelineError {
    PipelineError::Stage {
        stage: stage.into(),
        source: Box::new(e.into()),
    }
}

/// Build and hash the site grid.
pub fn site_grid(pipeline: &Pipeline) -> Result<(Grid, GridAttributes, String), PipelineError> {
    let stage = |e: crate::Error| stage_err("bathymetry", e);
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
    let mut h = InputHash::new();
    h.str("grid")
        .f64(grid.x0_m)
        .f64(grid.y0_m)
        .f64(grid.dx_m)
        .f64(grid.dy_m)
        .u64(grid.nx() as u64)
        .u64(grid.ny() as u64);
    for (z, v) in grid.elevation_m.iter().zip(grid.valid.iter()) {
        h.f64(if *v { *z } else { f64::NAN });
    }
    Ok((grid, attrs, h.hex()))
}

fn refraction_swell(s: &Swell, tide_m: f64) -> refraction::Swell {
    refraction::Swell {
        height_m: s.height_m,
        period_s: s.period_s,
        direction_deg: s.direction_deg,
        tide_m,
    }
}

fn swell_hash(stage: &str, grid_hash: &str, s: &Swell, tide_m: f64) -> InputHash {
    let p = RefractionParams::default();
    let mut h = InputHash::new();
    // the algorithm version: 2 = heights from ray tubes, peak on the interpolated breaking
    // line (session 3); bump when the refraction or peak method changes
    h.str(stage)
        .str("refraction-v2")
        .str(grid_hash)
        .f64(s.height_m)
        .f64(s.period_s)
        .f64(s.direction_deg)
        .f64(tide_m)
        .f64(p.gamma)
        .f64(p.min_depth_m)
        .f64(p.caustic_angle_deg)
        .u64(p.peak_edge_margin as u64)
        .f64(p.peak_phase_window_rad);
    h
}

/// Every swell's breaking peak (BRIEF section 3), each cached, on all threads of the current
/// rayon pool; in matrix order whatever the thread count. Returns the peaks, the diagnosis of
/// each swell whose refraction failed (that swell has no peak; the others go on) and how many
/// were computed (not cached).
pub fn sweep_peaks(
    grid: &Grid,
    grid_hash: &str,
    pipeline: &Pipeline,
    cache: &Cache,
) -> Result<PeakSweep, PipelineError> {
    let params = RefractionParams::default();
    let res: Vec<(PeakNode, bool, Option<String>)> = pipeline
        .swells
        .par_iter()
        .map(|s| {
            let hash = swell_hash("peak", grid_hash, s, pipeline.tide_m).hex();
            let mut peak = None;
            let mut failed = None;
            let r = cache.get_or_compute::<PipelineError>("peak", &hash, |w| {
                let field =
                    match refraction::refract(grid, &refraction_swell(s, pipeline.tide_m), &params)
                    {
                        Ok(f) => f,
                        Err(e) => {
                            failed = Some(format!("stage refraction: {e}"));
                            return Err(stage_err(&format!("refraction ({})", s.name), e));
                        }
                    };
                let p = refraction::breaking_peak(&field)
                    .map(|p| (p.x_m, p.y_m, p.depth_m, p.wave_height_m));
                peak = Some(p);
                let json = serde_json::to_string(&p).unwrap_or_default();
                write_atomic(w.join("peak.json"), json.as_bytes())
                    .map_err(|e| stage_err("refraction", e))?;
                Ok(())
            });
            let (dir, cached) = match r {
                Ok(x) => x,
                Err(_) if failed.is_some() => return Ok((None, false, failed)),
                Err(e) => return Err(e),
            };
            let p = match peak {
                Some(p) => p,
                None => {
                    let t = std::fs::read_to_string(dir.join("peak.json")).map_err(|e| {
                        stage_err(
                            "refraction",
                            OutputError::Io {
                                path: dir.clone(),
                                source: e,
                            },
                        )
                    })?;
                    serde_json::from_str(&t).map_err(|e| PipelineError::InvalidInput {
                        field: dir.join("peak.json").display().to_string(),
                        message: format!("corrupt cache entry ({e}); delete the cache directory"),
                    })?
                }
            };
            Ok((p, cached, None))
        })
        .collect::<Result<_, PipelineError>>()?;
    let computed = res.iter().filter(|r| !r.1).count();
    let diag = res.iter().map(|r| r.2.clone()).collect();
    Ok((res.into_iter().map(|r| r.0).collect(), diag, computed))
}

fn peaks_csv(pipeline: &Pipeline, peaks: &[PeakNode]) -> String {
    let mut s = String::from(
        "# breaking peak of each swell: the point of the breaking line (H/h = gamma) reached first (BRIEF section 3); empty where the swell does not break on the grid\n\
         scenario,height_m,period_s,direction_deg,peak_x_m,peak_y_m,peak_depth_m,peak_wave_height_m\n",
    );
    for (w, p) in pipeline.swells.iter().zip(peaks) {
        let cols = match p {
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

/// The scenarios that go on to SPH (whole matrix, matrix order).
pub fn sph_selection(
    pipeline: &Pipeline,
    peaks: &[PeakNode],
    mean_peak: Option<(f64, f64)>,
) -> Vec<usize> {
    match &pipeline.sph.selection {
        SphSelection::None => Vec::new(),
        SphSelection::All => (0..pipeline.swells.len()).collect(),
        SphSelection::Names(n) => (0..pipeline.swells.len())
            .filter(|&i| n.contains(&pipeline.swells[i].name))
            .collect(),
        SphSelection::Nearest { height_m, period_s } => {
            // nearest in relative height and period; among equals, the direction whose own
            // peak is nearest the mean peak (a swell without a peak last); then matrix order
            let key = |i: usize| {
                let s = &pipeline.swells[i];
                let d = ((s.height_m - height_m) / height_m).abs()
                    + ((s.period_s - period_s) / period_s).abs();
                let dist = match (peaks[i], mean_peak) {
                    (Some(p), Some(m)) => (p.0 - m.0).hypot(p.1 - m.1),
                    _ => f64::INFINITY,
                };
                (d, dist, i)
            };
            (0..pipeline.swells.len())
                .min_by(|&a, &b| {
                    let (ka, kb) = (key(a), key(b));
                    ka.0.total_cmp(&kb.0)
                        .then(ka.1.total_cmp(&kb.1))
                        .then(ka.2.cmp(&kb.2))
                })
                .into_iter()
                .collect()
        }
    }
}

/// The scenarios this invocation runs (indices into the matrix).
pub fn scenarios_to_run(
    pipeline: &Pipeline,
    opts: &RunOptions,
) -> Result<Vec<usize>, PipelineError> {
    for n in &opts.scenarios {
        if !pipeline.swells.iter().any(|s| &s.name == n) {
            return Err(PipelineError::InvalidInput {
                field: "--scenario".into(),
                message: format!(
                    "no scenario named {n:?} in {} (names look like {})",
                    pipeline.path.display(),
                    pipeline.swells[0].name
                ),
            });
        }
    }
    if let Some((i, n)) = opts.shard
        && !(n >= 1 && (1..=n).contains(&i))
    {
        return Err(PipelineError::InvalidInput {
            field: "--shard".into(),
            message: format!("expected I/N with 1 <= I <= N, got {i}/{n}"),
        });
    }
    Ok((0..pipeline.swells.len())
        .filter(|&k| opts.scenarios.is_empty() || opts.scenarios.contains(&pipeline.swells[k].name))
        .filter(|&k| opts.shard.is_none_or(|(i, n)| k % n == i - 1))
        .collect())
}

/// Hash of everything that defines the study.
fn study_hash(pipeline: &Pipeline, grid_hash: &str, field: Option<&FieldStats>) -> String {
    let mut h = InputHash::new();
    h.str("study").str(grid_hash).f64(pipeline.tide_m);
    h.str(pipeline.fidelity.name());
    for s in &pipeline.swells {
        h.str(&s.name)
            .f64(s.height_m)
            .f64(s.period_s)
            .f64(s.direction_deg);
    }
    h.str(&format!("{:?}", pipeline.sph));
    if let Some(f) = field {
        h.str(&serde_json::to_string(&f.barrels).unwrap_or_default());
    }
    h.hex()
}

/// Run the pipeline: every stage, `summary.csv`, `study.json`, the report and the figures.
pub fn run_pipeline(pipeline: &Pipeline, opts: &RunOptions) -> Result<Study, PipelineError> {
    let t0 = Instant::now();
    let mut pipeline = pipeline.clone();
    if let Some(f) = opts.fidelity {
        pipeline.fidelity = f;
        // the preset's cell unless the file gives one (Pipeline keeps the resolved value,
        // so re-resolve from the file when the preset changes)
        if let SiteSource::Soundings { cell_m, .. } = &mut pipeline.site
            && !file_sets_cell(&pipeline.path)
        {
            *cell_m = f.preset().grid_cell_m;
        }
    }
    let pipeline = &pipeline;
    let out = &opts.out_dir;
    let cache = Cache::new(out);
    let run_idx = scenarios_to_run(pipeline, opts)?;
    let field = match &pipeline.field_table {
        Some(p) => Some(read_field_table(p)?),
        None => None,
    };

    /* Site grid */
    let (grid, attrs, grid_hash) = site_grid(pipeline)?;
    bathymetry::write_grid(&out.join("site").join("grid.nc"), &grid, &attrs)
        .map_err(|e| stage_err("bathymetry", e))?;
    let cell_m = grid.dx_m;
    let mut stages = vec![StageTime {
        stage: "site grid".into(),
        wall_s: t0.elapsed().as_secs_f64(),
        computed: 1,
        cached: 0,
    }];

    /* Refraction and peaks of every swell; the mean peak */
    let t1 = Instant::now();
    let (peaks, peak_failures, computed) = sweep_peaks(&grid, &grid_hash, pipeline, &cache)?;
    write_atomic(
        out.join("refraction").join("peaks.csv"),
        peaks_csv(pipeline, &peaks).as_bytes(),
    )
    .map_err(|e| stage_err("refraction", e))?;
    let found: Vec<(f64, f64)> = peaks.iter().filter_map(|p| p.map(|q| (q.0, q.1))).collect();
    let mean_peak_m = (!found.is_empty()).then(|| {
        let n = found.len() as f64;
        (
            found.iter().map(|p| p.0).sum::<f64>() / n,
            found.iter().map(|p| p.1).sum::<f64>() / n,
        )
    });
    stages.push(StageTime {
        stage: "refraction and peaks".into(),
        wall_s: t1.elapsed().as_secs_f64(),
        computed,
        cached: pipeline.swells.len() - computed,
    });
    let mut sph_idx = sph_selection(pipeline, &peaks, mean_peak_m);
    if !opts.scenarios.is_empty() && pipeline.sph.selection != SphSelection::None {
        for &k in &run_idx {
            if !sph_idx.contains(&k) {
                sph_idx.push(k);
            }
        }
        sph_idx.sort_unstable();
    }

    /* Per scenario: orthogonal and profile (parallel) */
    let t2 = Instant::now();
    let preset = pipeline.fidelity.preset();
    let profiles: Vec<Result<(ProfileMeta, bool), String>> = run_idx
        .par_iter()
        .map(|&k| {
            let s = &pipeline.swells[k];
            let Some(mp) = mean_peak_m else {
                return Err("no swell breaks on the grid: no mean peak, no peak orthogonal".into());
            };
            profile_stage(
                &grid,
                &grid_hash,
                pipeline,
                s,
                mp,
                preset.profile_spacing_m,
                &cache,
                out,
            )
        })
        .collect();
    let pc = profiles
        .iter()
        .filter(|p| matches!(p, Ok((_, false))))
        .count();
    stages.push(StageTime {
        stage: "peak orthogonals and profiles".into(),
        wall_s: t2.elapsed().as_secs_f64(),
        computed: pc,
        cached: profiles
            .iter()
            .filter(|p| matches!(p, Ok((_, true))))
            .count(),
    });

    /* Rows; SPH, surface and barrel for the chosen scenarios (one at a time: SPH uses every
    thread) */
    let (mut t_sph, mut t_surf) = (0.0, 0.0);
    let (mut sph_n, mut sph_c, mut surf_n, mut surf_c) = (0, 0, 0, 0);
    let mut rows = Vec::new();
    for (&k, prof) in run_idx.iter().zip(&profiles) {
        let s = &pipeline.swells[k];
        let mut row = SummaryRow {
            scenario: s.name.clone(),
            index: k,
            height_m: s.height_m,
            period_s: s.period_s,
            direction_deg: s.direction_deg,
            tide_m: pipeline.tide_m,
            sph: "not selected".into(),
            status: "profile-only".into(),
            ..Default::default()
        };
        match peaks[k] {
            Some((x, y, d, h)) => {
                row.peak_x_m = Some(x);
                row.peak_y_m = Some(y);
                row.peak_depth_m = Some(d);
                row.peak_wave_height_m = Some(h);
            }
            None => match &peak_failures[k] {
                Some(d) => row.note(d),
                None => row.note("this swell does not break on the grid (no peak of its own)"),
            },
        }
        let meta = match prof {
            Ok((m, _)) => m,
            Err(d) => {
                row.status = "failed".into();
                row.note(d);
                row.compare_with_field(field.as_ref());
                rows.push(row);
                continue;
            }
        };
        row.runtime_s += meta.wall_s;
        row.orthogonal_length_m = Some(meta.orthogonal_length_m);
        row.peak_s_m = Some(meta.peak_s_m);
        row.break_gradient = meta.break_gradient;
        if let (Some(g), Some(h)) = (meta.break_gradient, row.peak_wave_height_m) {
            match iribarren(1.0 / g, h, s.period_s) {
                Ok(xi) => {
                    row.iribarren = row.finite("iribarren", xi);
                    if let Some(xi) = row.iribarren {
                        row.breaker_type = BreakerType::from_iribarren(xi).name().into();
                    }
                }
                Err(e) => row.note(format!("iribarren: {e}")),
            }
        } else if meta.break_gradient.is_none() {
            row.note("no seabed gradient at the mean peak (flat or too few profile points)");
        }
        if sph_idx.contains(&k) {
            row.sph = "run".into();
            if let Err(e) = write_field_nc(&grid, pipeline, s, &out.join(&s.name).join("field.nc"))
            {
                row.note(format!("field.nc not written: {e}"));
            }
            let ts = Instant::now();
            let mut keys = preset.sph_keys();
            if let Some(t) = pipeline.sph.t_end_s {
                keys.push(("t_end_s".into(), t.to_string()));
            }
            keys.extend(pipeline.sph.set.iter().cloned());
            let inputs = SphInputs {
                profile: cache_profile_path(
                    &cache,
                    &grid_hash,
                    pipeline,
                    s,
                    mean_peak_m,
                    preset.profile_spacing_m,
                ),
                height_m: s.height_m,
                period_s: s.period_s,
                seaward_depth_m: meta.seaward_depth_m,
                keys,
            };
            let r = run_sph(&cache, &inputs, opts.progress);
            t_sph += ts.elapsed().as_secs_f64();
            match r {
                Err(d) => {
                    sph_n += 1;
                    row.status = "failed".into();
                    row.note(d);
                }
                Ok(o) => {
                    if o.cached {
                        sph_c += 1;
                    } else {
                        sph_n += 1;
                    }
                    row.runtime_s += o.wall_s;
                    link_run(out, &s.name, &o.run_dir);
                    // the case's scalars, its scene-derived `setup` included
                    let _ = write_atomic(
                        out.join(&s.name).join("sph.json"),
                        serde_json::to_string_pretty(&o.scalars)
                            .unwrap_or_default()
                            .as_bytes(),
                    );
                    let g = |k: &str| o.scalars.get(k).and_then(|v| v.as_f64());
                    row.sim_break_depth_m = g("break_depth_m");
                    let tf = Instant::now();
                    let sr = run_surface(&cache, &o);
                    t_surf += tf.elapsed().as_secs_f64();
                    match sr {
                        Err(d) => {
                            surf_n += 1;
                            row.status = "failed".into();
                            row.note(d);
                        }
                        Ok((so, cached)) => {
                            if cached {
                                surf_c += 1;
                            } else {
                                surf_n += 1;
                            }
                            row.runtime_s += so.wall_s;
                            fill_sim(&mut row, &so, g("break_height_m"), g("break_x_m"));
                            write_surface_outputs(out, &s.name, &so)
                                .map_err(|e| stage_err("surface", e))?;
                        }
                    }
                }
            }
        }
        row.compare_with_field(field.as_ref());
        rows.push(row);
    }
    stages.push(StageTime {
        stage: "SPH".into(),
        wall_s: t_sph,
        computed: sph_n,
        cached: sph_c,
    });
    stages.push(StageTime {
        stage: "free surface and barrel".into(),
        wall_s: t_surf,
        computed: surf_n,
        cached: surf_c,
    });
    let study = Study {
        pipeline: pipeline.path.clone(),
        study_hash: study_hash(pipeline, &grid_hash, field.as_ref()),
        fidelity: pipeline.fidelity,
        grid_shape: (grid.nx(), grid.ny()),
        cell_m,
        nodata_cells: grid.nodata_count(),
        shard: opts.shard,
        scenarios_all: pipeline.swells.iter().map(|s| s.name.clone()).collect(),
        sph_scenarios: sph_idx
            .iter()
            .map(|&k| pipeline.swells[k].name.clone())
            .collect(),
        breaking_swells: found.len(),
        mean_peak_m,
        rows,
        stages,
        field,
        wall_s: 0.0,
    };
    let t3 = Instant::now();
    let mut study = study;
    if pipeline.stability.is_none() {
        // no stale matrix in this run's report
        let _ = std::fs::remove_file(out.join("stability.md"));
    }
    if let Some((full, steps)) = pipeline.stability {
        let ts = Instant::now();
        let cases = super::stability::matrix(full, pipeline.fidelity);
        let n = cases.len();
        super::stability::run_matrix(&cases, out, steps)?;
        study.stages.push(StageTime {
            stage: "stability matrix".into(),
            wall_s: ts.elapsed().as_secs_f64(),
            computed: n,
            cached: 0,
        });
    }
    study.wall_s = t0.elapsed().as_secs_f64();
    write_outputs(out, &study, pipeline.report, pipeline.figures)?;
    study.stages.push(StageTime {
        stage: "summary, report and figures".into(),
        wall_s: t3.elapsed().as_secs_f64(),
        computed: 1,
        cached: 0,
    });
    study.wall_s = t0.elapsed().as_secs_f64();
    write_study(out, &study)?;
    Ok(study)
}

/// Whether the pipeline file sets `site.cell_m` itself.
fn file_sets_cell(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| toml::from_str::<super::config::RawPipeline>(&t).ok())
        .is_some_and(|r| r.site.cell_m.is_some())
}

/// Write `summary.csv`, and the report and figures when asked.
pub fn write_outputs(
    out: &Path,
    study: &Study,
    report: bool,
    figures: bool,
) -> Result<(), PipelineError> {
    write_atomic(out.join("summary.csv"), summary_csv(&study.rows).as_bytes())
        .map_err(|e| stage_err("summary", e))?;
    let figs = if figures {
        super::figures::write_figures(out, study)
    } else {
        Vec::new()
    };
    if report {
        let md = super::report::report_markdown(out, study, &figs);
        write_atomic(out.join("report.md"), md.as_bytes()).map_err(|e| stage_err("report", e))?;
    }
    Ok(())
}

/// Write `study.json`.
pub fn write_study(out: &Path, study: &Study) -> Result<(), PipelineError> {
    let json = serde_json::to_string_pretty(study).map_err(|e| PipelineError::InvalidInput {
        field: "study.json".into(),
        message: e.to_string(),
    })?;
    write_atomic(out.join("study.json"), json.as_bytes()).map_err(|e| stage_err("summary", e))
}

fn profile_hash(
    grid_hash: &str,
    pipeline: &Pipeline,
    s: &Swell,
    mp: (f64, f64),
    spacing: f64,
) -> String {
    let mut h = swell_hash("profile", grid_hash, s, pipeline.tide_m);
    h.f64(mp.0)
        .f64(mp.1)
        .f64(spacing)
        .f64(GRADIENT_HALF_WINDOW_M);
    h.hex()
}

fn cache_profile_path(
    cache: &Cache,
    grid_hash: &str,
    pipeline: &Pipeline,
    s: &Swell,
    mp: Option<(f64, f64)>,
    spacing: f64,
) -> PathBuf {
    let mp = mp.unwrap_or((f64::NAN, f64::NAN));
    let p = cache
        .dir(
            "profile",
            &profile_hash(grid_hash, pipeline, s, mp, spacing),
        )
        .join("profile.csv");
    std::path::absolute(&p).unwrap_or(p)
}

/// The orthogonal through the mean peak, the profile along it with its slope sections and the
/// gradient at the peak; cached; the files are copied to `DIR/<scenario>/`. `Err` is the
/// diagnosis.
#[allow(clippy::too_many_arguments)]
fn profile_stage(
    grid: &Grid,
    grid_hash: &str,
    pipeline: &Pipeline,
    s: &Swell,
    mean_peak: (f64, f64),
    spacing: f64,
    cache: &Cache,
    out: &Path,
) -> Result<(ProfileMeta, bool), String> {
    let hash = profile_hash(grid_hash, pipeline, s, mean_peak, spacing);
    let mut diag = None;
    let r = cache.get_or_compute::<OutputError>("profile", &hash, |w| {
        match compute_profile(grid, pipeline, s, mean_peak, spacing, w) {
            Ok(()) => Ok(()),
            Err(d) => {
                diag = Some(d);
                Err(OutputError::Io {
                    path: w.to_path_buf(),
                    source: std::io::Error::other("profile stage failed"),
                })
            }
        }
    });
    let (dir, cached) = match r {
        Ok(x) => x,
        Err(e) => return Err(diag.unwrap_or_else(|| format!("stage profile: {e}"))),
    };
    let meta: ProfileMeta = std::fs::read_to_string(dir.join("meta.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .ok_or_else(|| format!("stage profile: unreadable cache entry {}", dir.display()))?;
    let sd = out.join(&s.name);
    for f in ["orthogonal.csv", "orthogonal.geojson", "profile.csv"] {
        let bytes = std::fs::read(dir.join(f)).map_err(|e| format!("stage profile: {e}"))?;
        // unchanged files are left alone (no rewrite, no sync: a cached re-run stays quick)
        if std::fs::read(sd.join(f)).ok().as_deref() != Some(bytes.as_slice()) {
            write_atomic(sd.join(f), &bytes).map_err(|e| format!("stage profile: {e}"))?;
        }
    }
    Ok((meta, cached))
}

fn compute_profile(
    grid: &Grid,
    pipeline: &Pipeline,
    s: &Swell,
    (mx, my): (f64, f64),
    spacing: f64,
    w: &Path,
) -> Result<(), String> {
    let t0 = Instant::now();
    let params = RefractionParams::default();
    let field = refraction::refract(grid, &refraction_swell(s, pipeline.tide_m), &params)
        .map_err(|e| format!("stage refraction: {e}"))?;
    let medium = rays::RayMedium::from_field(&field);
    let orth = refraction::orthogonal_through(
        &field,
        &medium,
        mx,
        my,
        &rays::RayParams::for_field(&field),
    )
    .map_err(|e| format!("stage orthogonal: {e}"))?;
    let line: Vec<(f64, f64)> = orth.points.iter().map(|p| (p.x_m, p.y_m)).collect();
    let prof = profile::extract_profile(
        grid,
        &line,
        pipeline.tide_m,
        &ProfileParams::with_spacing(spacing),
    )
    .map_err(|e| format!("stage profile: {e}"))?;
    let wet: Vec<_> = prof.points.iter().filter(|p| p.depth_m > 0.0).collect();
    let sv: Vec<f64> = wet.iter().map(|p| p.s_m).collect();
    let dv: Vec<f64> = wet.iter().map(|p| p.depth_m).collect();
    let min_points = (20.0 / spacing).ceil() as usize;
    let sections = profile::fit_sections(&sv, &dv, 4, min_points, 0.05)
        .iter()
        .map(|x| (x.s_start_m, x.s_end_m, x.gradient_denominator()))
        .collect();
    let peak_s_m = prof.nearest_s(mx, my).unwrap_or(orth.through_s_m);
    let break_gradient = prof
        .local_slope(peak_s_m, GRADIENT_HALF_WINDOW_M)
        .filter(|g| g.is_finite() && *g != 0.0)
        .map(|g| 1.0 / g.abs());
    let seaward_depth_m = prof.points.first().map(|p| p.depth_m).unwrap_or(f64::NAN);
    let e = |e: OutputError| e.to_string();
    write_atomic(w.join("orthogonal.csv"), orth.to_csv().as_bytes()).map_err(e)?;
    let geo = orth.to_geojson(serde_json::json!({
        "scenario": s.name, "through_x_m": mx, "through_y_m": my,
        "description": "peak orthogonal: the wave ray through the mean breaking peak",
    }));
    write_atomic(w.join("orthogonal.geojson"), geo.to_string().as_bytes()).map_err(e)?;
    write_atomic(w.join("profile.csv"), prof.to_csv().as_bytes()).map_err(e)?;
    let meta = ProfileMeta {
        orthogonal_length_m: orth.length_m(),
        peak_s_m,
        sections,
        break_gradient,
        seaward_depth_m,
        wall_s: t0.elapsed().as_secs_f64(),
    };
    write_atomic(
        w.join("meta.json"),
        serde_json::to_string(&meta).unwrap_or_default().as_bytes(),
    )
    .map_err(e)?;
    Ok(())
}

/// Fill the simulated columns from the surface outcome and the case's scalars (`break_height_m`
/// and `break_x_m` preferred where the case reports them).
pub fn fill_sim(
    row: &mut SummaryRow,
    so: &super::sph_stage::SurfaceOutcome,
    case_break_height_m: Option<f64>,
    case_break_x_m: Option<f64>,
) {
    row.sim_broke = Some(so.broke);
    // the case tracks the breaking crest itself (its height at breaking, BRIEF section 7); the
    // surface's crest-to-trough height of the first overturned frame spans every wave in the
    // frame, so it is only the fallback
    row.sim_break_x_m = case_break_x_m.or(so.break_x_m);
    row.sim_height_m = case_break_height_m.or(so.break_height_m);
    match &so.barrel {
        Some(b) => {
            row.status = "ok".into();
            row.sim_l_m = row.finite("sim_l_m", b.length_m);
            row.sim_w_m = row.finite("sim_w_m", b.width_m);
            row.sim_theta_deg = row.finite("sim_theta_deg", b.theta_deg);
            row.sim_l_over_w = row.finite("sim_l_over_w", b.l_over_w);
            row.sim_fit_rms_m = row.finite("sim_fit_rms_m", b.rms_m);
            row.sim_loop_covered = row.finite("sim_loop_covered", b.loop_covered);
            row.sim_points_on_loop = row.finite("sim_points_on_loop", b.points_on_loop);
            let checks = crate::surface::run::BarrelChecks {
                l_over_w_grid_shifted: b.l_over_w_grid_shifted,
                l_over_w_previous_frame: b.l_over_w_previous_frame,
                l_over_w_next_frame: b.l_over_w_next_frame,
            };
            if row.sim_l_over_w.is_some() {
                let (lo, hi) = checks.range(b.l_over_w);
                row.sim_l_over_w_lo = row.finite("sim_l_over_w_lo", lo);
                row.sim_l_over_w_hi = row.finite("sim_l_over_w_hi", hi);
                row.sim_l_over_w_checks = Some(checks.passed().len());
            }
            if let Some(h) = row.sim_height_m.filter(|h| *h > 0.0) {
                row.sim_l_over_h = row.finite("sim_l_over_h", b.length_m / h);
                row.sim_w_over_h = row.finite("sim_w_over_h", b.width_m / h);
            } else {
                row.note("no wave height at breaking: no l/H, w/H");
            }
        }
        None if so.broke => {
            row.status = "no-barrel".into();
            row.note(format!(
                "the wave overturned but no barrel was fitted{}",
                so.note
                    .as_ref()
                    .map(|n| format!(": {n}"))
                    .unwrap_or_default()
            ));
        }
        None => {
            row.status = "no-break".into();
            row.note(format!("no overturning in {} SPH frames", so.frames));
        }
    }
}

fn link_run(out: &Path, scenario: &str, run_dir: &Path) {
    // DIR/<scenario>/sph_run.txt names the run directory (frames, energy.csv, checkpoint.bin)
    // absolute, so that the pointer stays right in a merged output
    let _ = out;
    let abs = std::path::absolute(run_dir).unwrap_or_else(|_| run_dir.to_path_buf());
    let _ = write_atomic(
        out.join(scenario).join("sph_run.txt"),
        format!("{}\n", abs.display()).as_bytes(),
    );
}

fn write_surface_outputs(
    out: &Path,
    scenario: &str,
    so: &super::sph_stage::SurfaceOutcome,
) -> Result<(), OutputError> {
    let d = out.join(scenario);
    let mut s = String::from("t_s,crest_x_m,crest_z_m,wave_height_m\n");
    for r in &so.crest_track {
        s.push_str(&format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]));
    }
    write_atomic(d.join("crest_track.csv"), s.as_bytes())?;
    write_atomic(
        d.join("surface.json"),
        serde_json::to_string(so).unwrap_or_default().as_bytes(),
    )?;
    if let Some(b) = &so.barrel {
        let mut s = String::from("x_m,z_m\n");
        for p in &b.points {
            s.push_str(&format!("{},{}\n", p[0], p[1]));
        }
        write_atomic(d.join("barrel_points.csv"), s.as_bytes())?;
    }
    Ok(())
}

/// Join the outputs of sharded (or `--scenario`) runs of one study into `out`: the same
/// `summary.csv`, report and figures as one run over all their scenarios.
pub fn merge_runs(dirs: &[PathBuf], out: &Path) -> Result<Study, PipelineError> {
    if dirs.is_empty() {
        return Err(PipelineError::InvalidInput {
            field: "merge".into(),
            message: "give at least one run directory".into(),
        });
    }
    let mut studies = Vec::new();
    for d in dirs {
        let p = d.join("study.json");
        let text = std::fs::read_to_string(&p).map_err(|e| PipelineError::InvalidInput {
            field: p.display().to_string(),
            message: format!("cannot read ({e}); is this a `surfbreak run` output directory?"),
        })?;
        let s: Study = serde_json::from_str(&text).map_err(|e| PipelineError::InvalidInput {
            field: p.display().to_string(),
            message: format!("not a study file: {e}"),
        })?;
        studies.push((d.clone(), s));
    }
    let first = &studies[0].1;
    for (d, s) in &studies[1..] {
        if s.study_hash != first.study_hash {
            return Err(PipelineError::InvalidInput {
                field: d.join("study.json").display().to_string(),
                message: format!(
                    "a different study (hash {} vs {} in {}): same pipeline file, preset and inputs required",
                    s.study_hash,
                    first.study_hash,
                    studies[0].0.display()
                ),
            });
        }
    }
    let mut rows: Vec<SummaryRow> = Vec::new();
    for (d, s) in &studies {
        for r in &s.rows {
            if rows.iter().any(|x| x.scenario == r.scenario) {
                return Err(PipelineError::InvalidInput {
                    field: d.display().to_string(),
                    message: format!("scenario {} is in more than one run directory", r.scenario),
                });
            }
            rows.push(r.clone());
        }
    }
    // all shards of one split present
    if let Some((_, n)) = first.shard {
        let have: Vec<usize> = studies
            .iter()
            .filter_map(|(_, s)| s.shard.map(|x| x.0))
            .collect();
        let missing: Vec<String> = (1..=n)
            .filter(|i| !have.contains(i))
            .map(|i| format!("{i}/{n}"))
            .collect();
        if !missing.is_empty() {
            return Err(PipelineError::InvalidInput {
                field: "merge".into(),
                message: format!("shard(s) {} missing", missing.join(", ")),
            });
        }
    }
    rows.sort_by_key(|r| r.index);
    // copy each scenario's directory and the site grid
    let copy = |from: &Path, to: &Path| -> Result<(), PipelineError> {
        let bytes = std::fs::read(from).map_err(|e| {
            stage_err(
                "merge",
                OutputError::Io {
                    path: from.to_path_buf(),
                    source: e,
                },
            )
        })?;
        write_atomic(to, &bytes).map_err(|e| stage_err("merge", e))
    };
    for (d, s) in &studies {
        let same = std::path::absolute(d).ok() == std::path::absolute(out).ok();
        if same {
            continue;
        }
        for r in &s.rows {
            let sd = d.join(&r.scenario);
            if let Ok(rd) = std::fs::read_dir(&sd) {
                for e in rd.flatten() {
                    if e.path().is_file() {
                        copy(&e.path(), &out.join(&r.scenario).join(e.file_name()))?;
                    }
                }
            }
        }
    }
    let (d0, _) = &studies[0];
    if std::path::absolute(d0).ok() != std::path::absolute(out).ok() {
        copy(&d0.join("site/grid.nc"), &out.join("site/grid.nc"))?;
        if d0.join("refraction/peaks.csv").is_file() {
            copy(
                &d0.join("refraction/peaks.csv"),
                &out.join("refraction/peaks.csv"),
            )?;
        }
    }
    let mut stages: Vec<StageTime> = Vec::new();
    for (_, s) in &studies {
        for st in &s.stages {
            match stages.iter_mut().find(|x| x.stage == st.stage) {
                Some(x) => {
                    x.wall_s += st.wall_s;
                    x.computed += st.computed;
                    x.cached += st.cached;
                }
                None => stages.push(st.clone()),
            }
        }
    }
    let study = Study {
        shard: None,
        rows,
        stages,
        wall_s: studies.iter().map(|(_, s)| s.wall_s).sum(),
        ..first.clone()
    };
    write_outputs(out, &study, true, true)?;
    write_study(out, &study)?;
    Ok(study)
}

/// The swell's refraction field as CF NetCDF (`depth`, `wave_height`, `wave_direction`,
/// `wavenumber`, `group_velocity`, `breaking`; CONTRACT.md `refract`), for the SPH scenarios.
fn write_field_nc(grid: &Grid, pipeline: &Pipeline, s: &Swell, path: &Path) -> Result<(), String> {
    use crate::io::{CfVar, write_cf_grid};
    let field = refraction::refract(
        grid,
        &refraction_swell(s, pipeline.tide_m),
        &RefractionParams::default(),
    )
    .map_err(|e| e.to_string())?;
    let sp = field.spec;
    let x: Vec<f64> = (0..sp.nx).map(|i| field.x(i)).collect();
    let y: Vec<f64> = (0..sp.ny).map(|j| field.y(j)).collect();
    let dir = field.wave_direction_deg();
    let brk = ndarray::Array2::from_shape_fn(field.breaking.raw_dim(), |n| {
        if field.wet[n] {
            f64::from(u8::from(field.breaking[n]))
        } else {
            f64::NAN
        }
    });
    let var = |name, units, long_name, standard_name, data| CfVar {
        name,
        units,
        long_name,
        standard_name,
        data,
    };
    let vars = [
        var(
            "depth",
            "m",
            "water depth at the tide level (negative on land)",
            Some("sea_floor_depth_below_sea_surface"),
            field.depth_m.view(),
        ),
        var(
            "wave_height",
            "m",
            "monochromatic wave height (refraction-shoaling, depth-limited breaking)",
            None,
            field.wave_height_m.view(),
        ),
        var(
            "wave_direction",
            "degree",
            "direction the waves come from, clockwise from north",
            Some("sea_surface_wave_from_direction"),
            dir.view(),
        ),
        var(
            "wavenumber",
            "rad m-1",
            "wavenumber from linear dispersion",
            None,
            field.wavenumber_per_m.view(),
        ),
        var(
            "group_velocity",
            "m s-1",
            "group velocity from linear dispersion",
            None,
            field.group_velocity_m_s.view(),
        ),
        var(
            "breaking",
            "1",
            "1 where the transported wave height exceeds gamma times the depth",
            None,
            brk.view(),
        ),
    ];
    let history = format!(
        "surfbreak run {} (scenario {})",
        pipeline.path.display(),
        s.name
    );
    write_cf_grid(
        path,
        &x,
        &y,
        &vars,
        &[
            ("title", "surfbreak refraction-shoaling field"),
            (
                "source",
                "surfbreak pipeline (eikonal fast marching + energy-flux transport)",
            ),
            ("history", &history),
        ],
    )
    .map_err(|e| e.to_string())
}
