//! A whole SPH run: the free surface of every frame, the crest track, the first overturning
//! and the barrel.
//!
//! **Which frame's barrel.** From the first overturned frame on, through the consecutive frames
//! that stay overturned: the first frame whose cavity is closed (the jet has touched down and
//! the whole loop is surface), otherwise the last of those frames with an open cavity (the most
//! developed lip before the run ends or the lip collapses). Its barrel points (see
//! [`super::analysis`]) are fitted with [`crate::barrel::fit_barrel`], and the fit is kept only
//! when the loop measures the points rather than extrapolating from them
//! ([`crate::barrel::agreement`]: at least 0.8 of the loop near a point and 0.85 of the points
//! near the loop). Otherwise the open cavities of the same overturning are tried from the last
//! back; when none passes there is no barrel, and the note names the fit nearest to passing.
//! (Session 21: at the standard preset, frames 0.25 s apart, one frame's fit gave l/w 2.38 and
//! its neighbours' 0.63 and 0.48, the last two on shapes the loop does not follow.)
//!
//! **How firm the barrel is** ([`BarrelChecks`]). The kept barrel is measured again three
//! ways, each kept only when it too passes the agreement test: the same frame with the
//! colour grid half a cell off (the particles moved by half a cell in x and z: the
//! extraction's own discretisation), and the overturned frames just before and just after it
//! (the output interval: how fast the measured shape changes between outputs). Their spread is
//! the measurement's uncertainty; a check that fails says the shape is not measurable there.
//! (Session 22, the default study: standard, plain: the grid check 2.387 against 2.349, both
//! neighbours refused; fine, plain: the frame before 2.82 against 2.76.)

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::SurfaceError;
use super::analysis::{FrameMeasures, measure};
use super::colour::{SurfaceLine, SurfaceParams, bin_surface, extract_surface};
use super::vtk::{ParticleFrame, list_frames, read_frame};
use crate::barrel::{
    AGREEMENT_TOLERANCE, BarrelFit, BarrelFitParams, LoopAgreement, MIN_LOOP_COVERED,
    MIN_POINTS_ON_LOOP, fit_barrel, loop_agreement,
};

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

/// The kept barrel measured again ([`analyse_frames`], module docs): l/w of each check whose
/// fit passes the agreement test, `None` where it fails or there is no such frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BarrelChecks {
    /// The same frame with the colour grid half a cell off.
    pub l_over_w_grid_shifted: Option<f64>,
    /// The overturned frame before the barrel's frame (of the same overturning).
    pub l_over_w_previous_frame: Option<f64>,
    /// The overturned frame after it.
    pub l_over_w_next_frame: Option<f64>,
}

impl BarrelChecks {
    /// The l/w of the checks that passed.
    pub fn passed(&self) -> Vec<f64> {
        [
            self.l_over_w_grid_shifted,
            self.l_over_w_previous_frame,
            self.l_over_w_next_frame,
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Smallest and largest l/w over `l_over_w` (the barrel's own) and the checks that passed.
    pub fn range(&self, l_over_w: f64) -> (f64, f64) {
        self.passed()
            .into_iter()
            .fold((l_over_w, l_over_w), |(a, b), v| (a.min(v), b.max(v)))
    }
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
    /// How the fitted loop and its cavity's points agree ([`loop_agreement`]): of the barrel,
    /// or, when no fit passed, of the rejected fit nearest to passing (then `barrel` is
    /// `None` and `barrel_frame` is that fit's frame).
    pub barrel_agreement: Option<LoopAgreement>,
    /// Why no barrel was fitted although the wave overturned (e.g. the fit failed).
    pub barrel_note: Option<String>,
    /// The kept barrel measured again ([`BarrelChecks`]); `None` without a barrel.
    pub barrel_checks: Option<BarrelChecks>,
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
    let overturned = |f: &FrameResult| f.measures.as_ref().is_some_and(|m| m.overturning.is_some());
    let mut out = Vec::new();
    // the particles of the first overturning's frames, for the barrel's grid check
    let mut kept: Vec<(usize, ParticleFrame)> = Vec::new();
    let mut first = None;
    let mut first_ended = false;
    for f in frames {
        let (n, frame) = f?;
        let r = analyse_frame(n, &frame, method, params)?;
        if !first_ended {
            if overturned(&r) {
                first.get_or_insert(out.len());
                kept.push((out.len(), frame));
            } else if first.is_some() {
                first_ended = true;
            }
        }
        out.push(r);
    }
    let cavity_points = |i: usize| -> Vec<[f64; 2]> {
        out[i]
            .measures
            .as_ref()
            .and_then(|m| m.cavity.as_ref())
            .map(|c| c.points.clone())
            .unwrap_or_default()
    };
    // the candidates, in order: the first closed cavity of the first overturning, then its
    // open cavities (of at least 5 points) from the last back
    let mut candidates = Vec::new();
    if let Some(f0) = first {
        let mut open = Vec::new();
        for (i, f) in out.iter().enumerate().skip(f0) {
            if !overturned(f) {
                break;
            }
            if let Some(c) = f.measures.as_ref().and_then(|m| m.cavity.as_ref()) {
                if c.closed {
                    candidates.push(i);
                    break;
                }
                if c.points.len() >= 5 {
                    open.push(i);
                }
            }
        }
        candidates.extend(open.into_iter().rev());
    }
    let mut barrel = None;
    let mut barrel_frame = None;
    let mut barrel_agreement = None;
    let mut barrel_note = None;
    // the best rejected fit: the one nearest to passing
    let score = |g: &LoopAgreement| {
        (g.loop_covered / MIN_LOOP_COVERED).min(g.points_on_loop / MIN_POINTS_ON_LOOP)
    };
    let mut best: Option<(usize, LoopAgreement, BarrelFit)> = None;
    let mut errors = Vec::new();
    for &i in &candidates {
        let pts = cavity_points(i);
        match fit_barrel(&pts, fit) {
            Ok(b) => {
                let g = loop_agreement(&b, &pts);
                if g.passes() {
                    barrel = Some(b);
                    barrel_frame = Some(i);
                    barrel_agreement = Some(g);
                    break;
                }
                if best.as_ref().is_none_or(|(_, h, _)| score(&g) > score(h)) {
                    best = Some((i, g, b));
                }
            }
            Err(e) => errors.push(format!("frame {}: {e}", out[i].frame)),
        }
    }
    if barrel.is_none() && first.is_some() {
        barrel_note = Some(match (&best, candidates.is_empty()) {
            (_, true) => "the wave overturned but no barrel cavity was found".into(),
            (Some((i, g, b)), _) => {
                barrel_frame = Some(*i);
                barrel_agreement = Some(*g);
                format!(
                    "no cavity of the first overturning outlines a loop the cubic measures \
                     (it needs {MIN_LOOP_COVERED} of the loop and {MIN_POINTS_ON_LOOP} of the \
                     points within {AGREEMENT_TOLERANCE} of the loop's smaller dimension of \
                     each other); nearest: frame {} at {:.2} s (l/w {:.2}, theta {:.0} deg), \
                     {:.2} of the loop and {:.2} of the points ({} frames tried{})",
                    out[*i].frame,
                    out[*i].t_s,
                    b.l_over_w,
                    b.theta_deg,
                    g.loop_covered,
                    g.points_on_loop,
                    candidates.len(),
                    if errors.is_empty() {
                        String::new()
                    } else {
                        format!("; {}", errors.join("; "))
                    }
                )
            }
            (None, false) => errors.join("; "),
        });
    }
    let barrel_checks = match (barrel_frame, barrel.is_some()) {
        (Some(i), true) => {
            let passing = |pts: &[[f64; 2]]| -> Option<f64> {
                let b = fit_barrel(pts, fit).ok()?;
                loop_agreement(&b, pts).passes().then_some(b.l_over_w)
            };
            // a neighbour of the same overturning, with a cavity of at least 5 points
            let neighbour = |j: usize| -> Option<f64> {
                let f = out.get(j)?;
                if j < first? || !overturned(f) || kept.iter().all(|(k, _)| *k != j) {
                    return None;
                }
                let pts = cavity_points(j);
                (pts.len() >= 5).then(|| passing(&pts)).flatten()
            };
            let grid_shifted = kept
                .iter()
                .find(|(k, _)| *k == i)
                .filter(|_| method == SurfaceMethod::Contour)
                .and_then(|(_, frame)| {
                    let half = 0.5 * params.cell_dp * frame.dp_m;
                    let mut moved = frame.clone();
                    for p in moved.positions.iter_mut() {
                        p[0] += half;
                        p[1] += half;
                    }
                    let r = analyse_frame(out[i].frame, &moved, method, params).ok()?;
                    let pts = r.measures?.cavity?.points;
                    (pts.len() >= 5).then(|| passing(&pts)).flatten()
                });
            Some(BarrelChecks {
                l_over_w_grid_shifted: grid_shifted,
                l_over_w_previous_frame: i.checked_sub(1).and_then(neighbour),
                l_over_w_next_frame: neighbour(i + 1),
            })
        }
        _ => None,
    };
    Ok(RunAnalysis {
        frames: out,
        first_overturning: first,
        barrel_frame,
        barrel,
        barrel_agreement,
        barrel_note,
        barrel_checks,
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
