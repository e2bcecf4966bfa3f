//! Per-frame measures of the free surface: crest, trough, wave height, overturning and the
//! barrel cavity, with the objective rule for which surface points belong to the barrel.
//!
//! Waves travel towards +x (shoreward). All rules use only the extracted polylines:
//!
//! - **Columns.** The surface is probed by vertical lines every grid cell. Crossings are
//!   counted on every free-surface polyline except closed water drops smaller than
//!   `(min_lip_dp dp)^2` and closed air pockets smaller than `min_pocket_dp2 dp^2`.
//! - **Crest**: the highest free-surface vertex. **Trough**: the lowest point of the upper
//!   envelope (highest crossing per column) seaward of the crest (anywhere when the crest is the
//!   most seaward column). **Wave height** `H = z_crest - z_trough`.
//! - **Overturning**: a run of adjacent columns, each crossed at least three times by the
//!   surface (a lip over an air gap over the wave face; a closed air pocket gives three as
//!   well), whose horizontal extent is at least `min_lip_dp` particle spacings.
//! - **Barrel cavity** (only where there is an overturning). *Closed*: the largest air pocket
//!   whose horizontal extent overlaps the overturned columns; its whole ring is the barrel.
//!   *Open*: on the polyline that carries the overturning, oriented so that x increases over the
//!   crest, walk shoreward from the crest to the **lip tip**, the vertex of largest x before the
//!   line turns back by more than `min_lip_dp` spacings; the barrel is the stretch of the
//!   line from the tip along the underside of the lip, round the back of the cavity and down
//!   the wave face, up to the first vertex that, after the line has gone back by more than
//!   `min_lip_dp` spacings, is again at or beyond the tip's x (the point of the face below the
//!   tip), or the end of the line.

use serde::Serialize;

use super::colour::{FreeSurface, SurfaceLine, SurfaceParams};

/// An overturned part of the surface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overturning {
    /// Seaward end of the overturned columns, m.
    pub x_start_m: f64,
    /// Shoreward end of the overturned columns, m.
    pub x_end_m: f64,
    /// `x_end - x_start`, m.
    pub lip_length_m: f64,
    /// Most crossings of one vertical line in this range.
    pub max_crossings: usize,
}

/// The air cavity under an overturned lip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cavity {
    /// `true` when the lip has touched down and the air is enclosed.
    pub closed: bool,
    /// The lip tip `(x, z)` for an open cavity (the pocket's most shoreward point if closed), m.
    pub tip: [f64; 2],
    /// The surface points that belong to the barrel, by the rule in the module docs, m.
    pub points: Vec<[f64; 2]>,
}

/// Measures of one frame's free surface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameMeasures {
    /// Crest `(x, z)`, m.
    pub crest: [f64; 2],
    /// Trough `(x, z)`, m.
    pub trough: [f64; 2],
    /// Crest minus trough elevation, m.
    pub wave_height_m: f64,
    /// The first (most shoreward-reaching, longest) overturned part, if any.
    pub overturning: Option<Overturning>,
    /// The barrel cavity, if there is an overturning.
    pub cavity: Option<Cavity>,
}

fn counted(line: &SurfaceLine, dp: f64, p: &SurfaceParams) -> bool {
    if !line.closed {
        return true;
    }
    if line.hole {
        line.ring_area_m2 >= p.min_pocket_dp2 * dp * dp
    } else {
        line.ring_area_m2 >= (p.min_lip_dp * dp).powi(2)
    }
}

/// z of every crossing of the vertical line at `x` with the polyline (half-open rule, so a
/// vertex exactly on the line is counted once).
fn crossings(points: &[[f64; 2]], x: f64, out: &mut Vec<f64>) {
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a[0] <= x && x < b[0]) || (b[0] <= x && x < a[0]) {
            let t = (x - a[0]) / (b[0] - a[0]);
            out.push(a[1] + t * (b[1] - a[1]));
        }
    }
}

/// Measure one frame's free surface. `None` when it has no counted polyline.
pub fn measure(surface: &FreeSurface, params: &SurfaceParams) -> Option<FrameMeasures> {
    let dp = surface.dp_m;
    let lines: Vec<&SurfaceLine> = surface
        .lines
        .iter()
        .filter(|l| counted(l, dp, params))
        .collect();
    if lines.is_empty() {
        return None;
    }
    // Crest: the highest vertex.
    let mut crest = [f64::NAN, f64::NEG_INFINITY];
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for l in &lines {
        for p in &l.points {
            if p[1] > crest[1] {
                crest = *p;
            }
            xmin = xmin.min(p[0]);
            xmax = xmax.max(p[0]);
        }
    }
    // Columns.
    let step = params.cell_dp * dp;
    let ncol = ((xmax - xmin) / step).floor() as usize + 1;
    let mut zs = Vec::new();
    let mut envelope: Vec<(f64, f64)> = Vec::with_capacity(ncol);
    let mut counts: Vec<(f64, usize)> = Vec::with_capacity(ncol);
    for k in 0..ncol {
        // Probe at cell centres to stay off vertices.
        let x = xmin + (k as f64 + 0.5) * step;
        if x >= xmax {
            break;
        }
        zs.clear();
        for l in &lines {
            crossings(&l.points, x, &mut zs);
        }
        if let Some(top) = zs.iter().cloned().reduce(f64::max) {
            envelope.push((x, top));
        }
        counts.push((x, zs.len()));
    }
    let seaward: Vec<&(f64, f64)> = envelope.iter().filter(|(x, _)| *x < crest[0]).collect();
    let pool: Vec<&(f64, f64)> = if seaward.is_empty() {
        envelope.iter().collect()
    } else {
        seaward
    };
    let trough = pool
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(x, z)| [*x, *z])
        .unwrap_or(crest);
    // Overturned runs.
    let min_lip = params.min_lip_dp * dp;
    let mut best: Option<Overturning> = None;
    let mut k = 0;
    while k < counts.len() {
        if counts[k].1 >= 3 {
            let s = k;
            let mut mx = 0;
            while k < counts.len() && counts[k].1 >= 3 {
                mx = mx.max(counts[k].1);
                k += 1;
            }
            let x_start = counts[s].0 - 0.5 * step;
            let x_end = counts[k - 1].0 + 0.5 * step;
            let len = x_end - x_start;
            if len >= min_lip && best.as_ref().is_none_or(|b| len > b.lip_length_m) {
                best = Some(Overturning {
                    x_start_m: x_start,
                    x_end_m: x_end,
                    lip_length_m: len,
                    max_crossings: mx,
                });
            }
        } else {
            k += 1;
        }
    }
    let cavity = best.as_ref().and_then(|o| cavity(&lines, o, dp, params));
    Some(FrameMeasures {
        crest,
        trough,
        wave_height_m: crest[1] - trough[1],
        overturning: best,
        cavity,
    })
}

fn x_range(points: &[[f64; 2]]) -> (f64, f64) {
    points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        })
}

fn cavity(
    lines: &[&SurfaceLine],
    o: &Overturning,
    dp: f64,
    params: &SurfaceParams,
) -> Option<Cavity> {
    // Closed: the largest air pocket overlapping the overturned columns.
    let pocket = lines
        .iter()
        .filter(|l| l.closed && l.hole && l.ring_area_m2 >= params.min_pocket_dp2 * dp * dp)
        .filter(|l| {
            let (a, b) = x_range(&l.points);
            b >= o.x_start_m && a <= o.x_end_m
        })
        .max_by(|a, b| a.ring_area_m2.total_cmp(&b.ring_area_m2));
    if let Some(p) = pocket {
        let tip = p
            .points
            .iter()
            .cloned()
            .max_by(|a, b| a[0].total_cmp(&b[0]))
            .unwrap_or([f64::NAN; 2]);
        let n = p.points.len().saturating_sub(1);
        return Some(Cavity {
            closed: true,
            tip,
            points: p.points[..n].to_vec(),
        });
    }
    // Open: the non-hole line with the most vertices inside the overturned columns.
    let line = lines.iter().filter(|l| !l.hole).max_by_key(|l| {
        l.points
            .iter()
            .filter(|p| p[0] >= o.x_start_m && p[0] <= o.x_end_m)
            .count()
    })?;
    let mut pts = line.points.clone();
    if line.closed {
        pts.pop();
    }
    // Orient: x increases through the crest (highest vertex).
    let ic = (0..pts.len()).max_by(|&a, &b| pts[a][1].total_cmp(&pts[b][1]))?;
    if line.closed {
        pts.rotate_left(ic);
        pts.push(pts[0]);
    }
    let ic = (0..pts.len()).max_by(|&a, &b| pts[a][1].total_cmp(&pts[b][1]))?;
    let fwd = |pts: &Vec<[f64; 2]>, i: usize| {
        let a = pts[i.saturating_sub(2)][0];
        let b = pts[(i + 2).min(pts.len() - 1)][0];
        b > a
    };
    let mut ic = ic;
    if !fwd(&pts, ic) {
        pts.reverse();
        ic = pts.len() - 1 - ic;
    }
    let min_lip = params.min_lip_dp * dp;
    // Tip: the running x-maximum from the crest, fixed once x falls back by min_lip.
    let mut itip = ic;
    let mut found = false;
    for i in ic..pts.len() {
        if pts[i][0] > pts[itip][0] {
            itip = i;
        } else if pts[itip][0] - pts[i][0] >= min_lip {
            found = true;
            break;
        }
    }
    if !found {
        return None;
    }
    let xtip = pts[itip][0];
    let mut end = pts.len() - 1;
    let mut gone_back = false;
    for (i, p) in pts.iter().enumerate().skip(itip + 1) {
        if xtip - p[0] >= min_lip {
            gone_back = true;
        } else if gone_back && p[0] >= xtip {
            end = i;
            break;
        }
    }
    Some(Cavity {
        closed: false,
        tip: pts[itip],
        points: pts[itip..=end].to_vec(),
    })
}
