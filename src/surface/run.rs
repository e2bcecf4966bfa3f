//! A whole SPH run: the free surface of every frame, the crest track, the first overturning
//! and the barrel.
//!
//! **Which frame's barrel.** From the first overturned frame on, through the consecutive frames
//! that stay overturned: the first frame whose cavity is closed (the jet has touched down and
//! the whole loop is surface), otherwise the last of those frames with an open cavity (the most
//! developed lip before the run ends or the lip collapses). Its barrel points (see
//! [`super::analysis`]) are fitted with [`crate::barrel::fit_barrel`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::SurfaceError;
use super::analysis::{FrameMeasures, measure};
use super::colour::{SurfaceLine, SurfaceParams, bin_surface, extract_surface};
use super::vtk::{ParticleFrame, list_frames, read_frame};
use crate::barrel::{BarrelFit, BarrelFitParams, fit_barrel};

/// How the free surface is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SurfaceMethod {
    /// Colour field and marching squares (sees overturning). Default.
    #[default]
    Contour,
    /// The study's method: the highest particle in each bin (never sees overturning).
    Bins,
}

/// The surface and measures of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameResult {
    /// Frame number (from the file name).
    pub frame: u32,
    /// Time, s.
    pub t_s: f64,
    /// Free-surface polylines.
    pub lines: Vec<SurfaceLine>,
    /// Measures; `None` when the frame has no surface.
    pub measures: Option<FrameMeasures>,
}

/// The result of [`analyse_run`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunAnalysis {
    /// Every frame in order.
    pub frames: Vec<FrameResult>,
    /// Index into `frames` of the first overturned frame.
    pub first_overturning: Option<usize>,
    /// Index into `frames` of the frame whose barrel was fitted.
    pub barrel_frame: Option<usize>,
    /// The fitted barrel.
    pub barrel: Option<BarrelFit>,
    /// Why no barrel was fitted although the wave overturned (e.g. the fit failed).
    pub barrel_note: Option<String>,
}

/// Surface and measures of one frame.
pub fn analyse_frame(
    number: u32,
    frame: &ParticleFrame,
    method: SurfaceMethod,
    params: &SurfaceParams,
) -> Result<FrameResult, SurfaceError> {
    let fluid = frame.fluid();
    let (lines, measures) = match method {
        SurfaceMethod::Contour => {
            let s = extract_surface(&fluid, &frame.boundary(), frame.dp_m, params)?;
            let m = measure(&s, params);
            (s.lines, m)
        }
        SurfaceMethod::Bins => {
            let pts = bin_surface(&fluid, params.bin_m);
            let line = SurfaceLine {
                points: pts,
                closed: false,
                hole: false,
                ring_area_m2: 0.0,
            };
            let s = super::colour::FreeSurface {
                rings: Vec::new(),
                lines: vec![line],
                dp_m: frame.dp_m,
            };
            let m = measure(&s, params);
            (s.lines, m)
        }
    };
    Ok(FrameResult {
        frame: number,
        t_s: frame.t_s,
        lines,
        measures,
    })
}

/// Analyse frames already in memory (`(number, frame)` in time order).
pub fn analyse_frames(
    frames: impl IntoIterator<Item = Result<(u32, ParticleFrame), SurfaceError>>,
    method: SurfaceMethod,
    params: &SurfaceParams,
    fit: &BarrelFitParams,
) -> Result<RunAnalysis, SurfaceError> {
    let mut out = Vec::new();
    for f in frames {
        let (n, frame) = f?;
        out.push(analyse_frame(n, &frame, method, params)?);
    }
    let overturned = |f: &FrameResult| f.measures.as_ref().is_some_and(|m| m.overturning.is_some());
    let first = out.iter().position(overturned);
    let mut barrel_frame = None;
    if let Some(f0) = first {
        let mut last_open = None;
        for (i, f) in out.iter().enumerate().skip(f0) {
            if !overturned(f) {
                break;
            }
            if let Some(c) = f.measures.as_ref().and_then(|m| m.cavity.as_ref()) {
                if c.closed {
                    barrel_frame = Some(i);
                    break;
                }
                if c.points.len() >= 5 {
                    last_open = Some(i);
                }
            }
        }
        barrel_frame = barrel_frame.or(last_open);
    }
    let mut barrel = None;
    let mut barrel_note = None;
    if let Some(i) = barrel_frame {
        let pts = &out[i]
            .measures
            .as_ref()
            .and_then(|m| m.cavity.as_ref())
            .map(|c| c.points.clone())
            .unwrap_or_default();
        match fit_barrel(pts, fit) {
            Ok(b) => barrel = Some(b),
            Err(e) => barrel_note = Some(format!("frame {}: {e}", out[i].frame)),
        }
    } else if first.is_some() {
        barrel_note = Some("the wave overturned but no barrel cavity was found".into());
    }
    Ok(RunAnalysis {
        frames: out,
        first_overturning: first,
        barrel_frame,
        barrel,
        barrel_note,
    })
}

/// Analyse every frame of the run directory `run_dir` (`run_dir/frames/frame_NNNNN.vtk`).
pub fn analyse_run(
    run_dir: &Path,
    method: SurfaceMethod,
    params: &SurfaceParams,
    fit: &BarrelFitParams,
) -> Result<RunAnalysis, SurfaceError> {
    let files = list_frames(run_dir)?;
    analyse_frames(
        files
            .into_iter()
            .map(|(n, p)| read_frame(&p).map(|f| (n, f))),
        method,
        params,
        fit,
    )
}
