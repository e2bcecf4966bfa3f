//! Breaking detection on a beach or a profile (BRIEF sections 3, 5 and 7; issue 6): per output
//! the crest, the still-water depth under it, the steepest front face, the overturning test of
//! the [`crate::surface`] module, the shoreline and run-up, and the bed-layer ratio
//! ([`super::bed_layer`]); at the end the breaking point, breaker type and maximum run-up.
//!
//! Definitions (waves travel towards +x, the still water level is `still_level_m`, the bed is
//! the sampled `z_b(x)`, piecewise linear):
//!
//! - **Crest**: the highest column top (top fluid particle + dp/2 on columns one spacing wide),
//!   refined by a parabola within `crest_window_m` ([`super::crest`]); when the tracker has a
//!   [`CrestPath`], from the path's first time on only columns within its window count (a
//!   train's analysed crest, which need not be the highest one). Crest height is measured
//!   **above the still water level** (for a solitary wave the trough is the still level).
//!   Crest depth is the still-water depth `still_level - z_b(x_crest)` under it.
//! - **Front slope**: the largest drop of the column tops over two spacings shoreward of the
//!   crest, `(z_k - z_{k+2}) / (2 dp)`, over columns at least two spacings deep, down to where
//!   the surface is back under a fifth of the crest height (so the swash tongue's edge does not
//!   count).
//! - **Overturning**: [`crate::surface::measure`] on the colour-field surface of the fluid from
//!   `surface_back_m` behind the crest shoreward (up to `surface_ahead_m` ahead of it): a run of vertical lines each crossing the
//!   surface three or more times over at least `min_lip_dp` (3) spacings. **Air under the lip**:
//!   the surface module finds a barrel cavity (open: the lip tip over the face below it;
//!   closed: an enclosed air pocket at least 4 dp^2).
//! - **Shoreline**: walking shoreward along the bed from `shore_start_x_m` in bins one spacing
//!   wide, a bin is wet when a fluid particle lies within [`WET_DP`] (2.5) spacings over the
//!   bed (dynamic boundary particles hold the water about 1.6 dp off the bed face); the
//!   shoreline is the shoreward-most particle of the last wet bin before a dry gap of more than
//!   [`SHORE_GAP_DP`] (12) bins; wet particles beyond such a gap are droplets and are ignored.
//!   The gap is wide because the thin swash tongue of these runs is a chain of clumps of two
//!   or three particles up to ~10 spacings apart (seen at d/10 in the `synolakis` case), not a
//!   continuous film. **Run-up** is the bed elevation at the shoreline above the still level.
//! - **Break point**: the first output, while the crest is over water (crest depth > 0), where
//!   the surface overturns **with an open lip** (cavity 1: the outer surface line folds back
//!   over at least `min_lip_dp` spacings, the lip tip over the face below it). A closed air
//!   pocket alone (cavity 2) is not taken as overturning: voids between the sheets of surface
//!   particles make such pockets inside an unbroken crest (measured on the 1:15 beach at
//!   h/dp 32: pockets flagged on and off from 2.56 s at front slopes 0.8-1.3, the real lip at
//!   2.98 s at front slope 4.5). The output interval must therefore be short against the
//!   plunge (a lip that opens and touches down between two outputs is seen only as a pocket);
//!   when no open lip is ever seen, the first such output where the front face is
//!   steeper than [`FRONT_SLOPE_BREAK`] (45 degrees: steeper than any steady wave's face, whose
//!   limit is 30 degrees at Stokes' 120-degree crest). `break_height_m` is the crest height
//!   above still water there, `break_depth_m` the still-water depth under the crest.
//!   `peak_*` is the highest crest over water up to and including the break point (its time,
//!   x, depth and height): the breaking wave height as a lab record reads it, since at the
//!   first overturning frame the crest is already falling forward.
//! - **Breaker type**: `plunging` when an open overturning lip is seen while the crest is over
//!   water; `spilling` when the wave breaks otherwise; `surging` when no break
//!   is detected but the water runs up the beach; `none` otherwise. For comparison the
//!   Iribarren number (BRIEF eq. 7, with the period a solitary wave takes to pass a point,
//!   `2 L / c` with `L` its H/20 half length) and its band, and Grilli et al.'s (1997) slope
//!   parameter `S0 = 1.521 tan(beta) / sqrt(H/h)` with their bands (recalled, not checked
//!   against the paper: spilling < 0.025 < plunging < 0.30 < surging < 0.37 < no breaking).

use super::bed_layer::bed_layer;
use super::crest::crest;
use crate::sph::SphWorld;
use crate::surface::{SurfaceParams, extract_surface, measure};
use crate::waves::breaking::{BreakerType, iribarren};

/// Front slope (dz/dx) taken as breaking when the surface never overturns (45 degrees).
pub const FRONT_SLOPE_BREAK: f64 = 1.0;

/// A fluid particle this many spacings or less over the bed wets it (the swash tongue of a
/// dynamic-boundary run rides about 1.6 spacings over the bed face).
pub const WET_DP: f64 = 2.5;

/// A dry gap of more than this many one-spacing bins ends the swash tongue (module docs).
pub const SHORE_GAP_DP: usize = 12;

/// CSV header of a breaking row (the first three columns are `crest.csv`'s, CONTRACT.md).
pub const BREAKING_HEADER: &str = "t_s,crest_x_m,crest_height_m,crest_depth_m,front_slope,overturned,lip_length_m,cavity,shoreline_x_m,runup_m,bed_u_m_s,column_u_m_s,bed_layer_ratio";

/// Column indices of a breaking row.
pub mod col {
    /// Time, s.
    pub const T: usize = 0;
    /// Crest x, m.
    pub const CREST_X: usize = 1;
    /// Crest height above still water, m.
    pub const CREST_H: usize = 2;
    /// Still-water depth under the crest, m.
    pub const CREST_DEPTH: usize = 3;
    /// Steepest front slope dz/dx.
    pub const FRONT_SLOPE: usize = 4;
    /// 1 when the surface overturns, else 0.
    pub const OVERTURNED: usize = 5;
    /// Horizontal extent of the overturned part, m (0 when none).
    pub const LIP: usize = 6;
    /// 0 no cavity, 1 open cavity under a lip, 2 closed air pocket.
    pub const CAVITY: usize = 7;
    /// Shoreline x, m.
    pub const SHORE_X: usize = 8;
    /// Run-up (bed elevation at the shoreline above still water), m.
    pub const RUNUP: usize = 9;
    /// Bed-layer mean u, m/s (NaN when not defined).
    pub const BED_U: usize = 10;
    /// Depth-averaged u of the crest column, m/s (NaN when not defined).
    pub const COLUMN_U: usize = 11;
    /// Bed-layer ratio (NaN when not defined).
    pub const RATIO: usize = 12;
    /// Number of columns.
    pub const N: usize = 13;
}

/// The wave and beach a breaker is compared with (for the Iribarren number and Grilli's S0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BreakerReference {
    /// Beach slope tan(beta).
    pub slope: f64,
    /// Offshore wave height, m.
    pub wave_height_m: f64,
    /// Offshore depth, m.
    pub depth_m: f64,
    /// Wave period for the Iribarren number, s.
    pub period_s: f64,
}

/// Breaking detection for a case (see the module docs). Holds no run state: everything is a
/// function of the world (per output) and the rows (at the end).
#[derive(Debug, Clone, PartialEq)]
pub struct BreakingTracker {
    /// Still water level, m.
    pub still_level_m: f64,
    /// The bed `(x, z)`, m, sorted by x (linear in between, constant beyond the ends).
    pub bed: Vec<(f64, f64)>,
    /// Crest search range `[x0, x1]`, m.
    pub crest_range_m: (f64, f64),
    /// Parabola window of the crest refinement, m.
    pub crest_window_m: f64,
    /// The surface is extracted from this far behind the crest shoreward, m.
    pub surface_back_m: f64,
    /// ... up to this far ahead of the crest, m (`INFINITY`: to the end of the water). A
    /// train's tracker stops half a wavelength ahead, so that the crest ahead breaking on the
    /// beach is not taken for this crest's overturning.
    pub surface_ahead_m: f64,
    /// Where the shoreline walk starts (a point always under water), m.
    pub shore_start_x_m: f64,
    /// Half width of the bed-layer column under the crest, m.
    pub bed_layer_half_width_m: f64,
    /// Free-surface settings of the overturning test.
    pub surface: SurfaceParams,
    /// The wave and beach for the Iribarren number, if known.
    pub reference: Option<BreakerReference>,
    /// The predicted path of the crest being analysed: from its first time on, the crest is
    /// searched only in the path's window (a train's tracker would otherwise take the highest
    /// crest in the range, which on a profile can be the crest ahead).
    pub crest_path: Option<CrestPath>,
}

/// A crest's predicted position over time, with the half width of the window it is searched in
/// (each sample `(t_s, x_m, half_width_m)`, increasing in time; linear in between), used from
/// `start_s` on.
#[derive(Debug, Clone, PartialEq)]
pub struct CrestPath {
    /// The window applies from this time on, s.
    pub start_s: f64,
    /// Samples `(t_s, x_m, half_width_m)`.
    pub samples: Vec<(f64, f64, f64)>,
}

impl CrestPath {
    /// The search window `[x0, x1]` at `t_s`, m, or `None` before `start_s`. Before the first
    /// sample the first window is used, after the last sample the last one.
    pub fn window_at(&self, t_s: f64) -> Option<(f64, f64)> {
        let first = self.samples.first()?;
        if t_s < self.start_s {
            return None;
        }
        if t_s <= first.0 {
            return Some((first.1 - first.2, first.1 + first.2));
        }
        let (x, w) = match self.samples.windows(2).find(|p| p[1].0 >= t_s) {
            Some(p) => {
                let f = (t_s - p[0].0) / (p[1].0 - p[0].0).max(1e-300);
                (
                    p[0].1 + f * (p[1].1 - p[0].1),
                    p[0].2 + f * (p[1].2 - p[0].2),
                )
            }
            None => {
                let l = self.samples.last()?;
                (l.1, l.2)
            }
        };
        Some((x - w, x + w))
    }
}

/// One frame's breaking measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameBreaking {
    /// Crest x, m.
    pub crest_x_m: f64,
    /// Crest height above still water, m.
    pub crest_height_m: f64,
    /// Still-water depth under the crest, m.
    pub crest_depth_m: f64,
    /// Steepest front slope dz/dx.
    pub front_slope: f64,
    /// Overturned part, horizontal extent, m, if any.
    pub lip_length_m: Option<f64>,
    /// 0 none, 1 open cavity, 2 closed air pocket.
    pub cavity: u8,
    /// Shoreline x, m.
    pub shoreline_x_m: f64,
    /// Run-up, m.
    pub runup_m: f64,
}

impl BreakingTracker {
    /// The bed elevation at `x_m`, m.
    pub fn bed_at(&self, x_m: f64) -> f64 {
        bed_at(&self.bed, x_m)
    }

    /// Measure one frame from fluid points `[x, z]` and boundary points (m), spacing `dp_m`.
    pub fn measure_points(
        &self,
        fluid: &[[f64; 2]],
        boundary: &[[f64; 2]],
        dp_m: f64,
    ) -> Option<FrameBreaking> {
        self.measure_points_in(self.crest_range_m, fluid, boundary, dp_m)
    }

    /// The crest search range at `t_s`: the crest path's window within `crest_range_m` once the
    /// path has started, else `crest_range_m`.
    pub fn crest_range_at(&self, t_s: f64) -> (f64, f64) {
        let (a, b) = self.crest_range_m;
        match self.crest_path.as_ref().and_then(|p| p.window_at(t_s)) {
            Some((x0, x1)) if x0.max(a) < x1.min(b) => (x0.max(a), x1.min(b)),
            _ => (a, b),
        }
    }

    /// [`Self::measure_points`] with the crest searched in `range_m` (m) only.
    pub fn measure_points_in(
        &self,
        range_m: (f64, f64),
        fluid: &[[f64; 2]],
        boundary: &[[f64; 2]],
        dp_m: f64,
    ) -> Option<FrameBreaking> {
        let x0 = range_m.0;
        let bin = dp_m;
        let top = column_tops(fluid, range_m, bin);
        let n = top.len();
        let xc = |k: usize| x0 + (k as f64 + 0.5) * bin;
        let prof: Vec<(f64, f64)> = top
            .iter()
            .enumerate()
            .filter(|(_, z)| z.is_finite())
            .map(|(k, z)| (xc(k), z + 0.5 * dp_m))
            .collect();
        let (cx, cz) = crest(&prof, self.crest_window_m)?;
        // a flat top can give the parabola a vertex far off: keep the highest column then
        let zmax = prof.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let (cx, cz) = if cz > zmax + 0.5 * dp_m {
            prof.iter()
                .cloned()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((cx, cz))
        } else {
            (cx, cz)
        };
        let crest_h = cz - self.still_level_m;
        let crest_depth = self.still_level_m - self.bed_at(cx);
        // front slope shoreward of the crest
        let kc = (((cx - x0) / bin).max(0.0) as usize).min(n - 1);
        let mut front: f64 = 0.0;
        let floor = self.still_level_m + 0.2 * crest_h.max(0.0);
        for k in kc..n.saturating_sub(2) {
            let (a, b) = (top[k] + 0.5 * dp_m, top[k + 2] + 0.5 * dp_m);
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            if a < floor {
                break;
            }
            let deep = |k: usize, z: f64| z - self.bed_at(xc(k)) >= 2.0 * dp_m;
            if deep(k, a) && deep(k + 2, b) {
                front = front.max((a - b) / (2.0 * bin));
            }
        }
        // overturning on the surface from surface_back behind the crest
        let xs = cx - self.surface_back_m;
        let xe = cx + self.surface_ahead_m;
        let near: Vec<[f64; 2]> = fluid
            .iter()
            .filter(|p| p[0] >= xs && p[0] <= xe)
            .cloned()
            .collect();
        let walls: Vec<[f64; 2]> = boundary
            .iter()
            .filter(|p| p[0] >= xs - 3.0 * dp_m && p[0] <= xe + 3.0 * dp_m)
            .cloned()
            .collect();
        let (mut lip, mut cavity) = (None, 0u8);
        if let Ok(s) = extract_surface(&near, &walls, dp_m, &self.surface)
            && let Some(m) = measure(&s, &self.surface)
            && let Some(o) = &m.overturning
        {
            lip = Some(o.lip_length_m);
            cavity = match &m.cavity {
                None => 0,
                Some(c) if c.closed => 2,
                Some(_) => 1,
            };
        }
        let (sx, runup) = self.shoreline(fluid, dp_m);
        Some(FrameBreaking {
            crest_x_m: cx,
            crest_height_m: crest_h,
            crest_depth_m: crest_depth,
            front_slope: front,
            lip_length_m: lip,
            cavity,
            shoreline_x_m: sx,
            runup_m: runup,
        })
    }

    /// The lowest surface over `range_m` (m), above still water, m: the column tops on the
    /// crest's one-spacing bins, each plus half a spacing as the crest's, through a running
    /// median of five bins; `None` when no fluid point is in the range. Seaward of a train's crest, over a wavelength, it is the
    /// trough behind it, so that the crest's height above it is the wave height H of a
    /// periodic wave (BRIEF eq. 5-6: the breaker index of a train is H_b/h_b with H_b crest
    /// to trough).
    pub fn trough_height_m(
        &self,
        fluid: &[[f64; 2]],
        range_m: (f64, f64),
        dp_m: f64,
    ) -> Option<f64> {
        let (x0, x1) = range_m;
        if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        let top = column_tops(fluid, range_m, dp_m);
        // a running median over 5 occupied bins first: a bin whose top-row particle has
        // drifted into its neighbour reads a spacing or more low (seen 3 dp low on a
        // shoaling train at 8 per height), and one such bin must not be taken for the trough
        let tops: Vec<f64> = top.into_iter().filter(|z| z.is_finite()).collect();
        let median = |w: &[f64]| {
            let mut v = w.to_vec();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let lowest = if tops.len() >= 5 {
            tops.windows(5).map(median).reduce(f64::min)
        } else {
            tops.iter().copied().reduce(f64::min)
        };
        lowest.map(|z| z + 0.5 * dp_m - self.still_level_m)
    }

    /// Shoreline x and run-up (m) of fluid points (see the module docs).
    pub fn shoreline(&self, fluid: &[[f64; 2]], dp_m: f64) -> (f64, f64) {
        let x0 = self.shore_start_x_m;
        let xmax = fluid.iter().map(|p| p[0]).fold(x0, f64::max);
        let n = ((xmax - x0) / dp_m).ceil() as usize + 1;
        // the shoreward-most wet particle of each bin
        let mut wet = vec![f64::NEG_INFINITY; n];
        for p in fluid {
            if p[0] < x0 {
                continue;
            }
            if p[1] - self.bed_at(p[0]) <= WET_DP * dp_m {
                let k = (((p[0] - x0) / dp_m) as usize).min(n - 1);
                wet[k] = wet[k].max(p[0]);
            }
        }
        let mut last = x0;
        let mut gap = 0;
        for &x in &wet {
            if x.is_finite() {
                last = x;
                gap = 0;
            } else {
                gap += 1;
                if gap > SHORE_GAP_DP {
                    break;
                }
            }
        }
        (last, self.bed_at(last) - self.still_level_m)
    }

    /// The breaking row of the world's current state, matching [`BREAKING_HEADER`].
    pub fn row(&self, w: &SphWorld) -> Vec<f64> {
        let f = &w.fluid;
        let pts: Vec<[f64; 2]> = (0..f.len()).map(|i| [f.x[i], f.z[i]]).collect();
        let b = &w.bound;
        let walls: Vec<[f64; 2]> = (0..b.len()).map(|i| [b.x[i], b.z[i]]).collect();
        let dp = w.params.dp_m;
        let mut r = vec![f64::NAN; col::N];
        r[col::T] = w.t_s;
        // the path's window snapped outward to the one-spacing bins of `crest_range_m`, so the
        // column tops are the same bins with or without a path
        let range = snap_to_bins(self.crest_range_at(w.t_s), self.crest_range_m, dp);
        if let Some(m) = self.measure_points_in(range, &pts, &walls, dp) {
            r[col::CREST_X] = m.crest_x_m;
            r[col::CREST_H] = m.crest_height_m;
            r[col::CREST_DEPTH] = m.crest_depth_m;
            r[col::FRONT_SLOPE] = m.front_slope;
            r[col::OVERTURNED] = if m.lip_length_m.is_some() { 1.0 } else { 0.0 };
            r[col::LIP] = m.lip_length_m.unwrap_or(0.0);
            r[col::CAVITY] = m.cavity as f64;
            r[col::SHORE_X] = m.shoreline_x_m;
            r[col::RUNUP] = m.runup_m;
            // 1 % of the long-wave speed of the crest depth: below that the ratio is noise
            let g = -w.params.gravity_m_s2[1];
            let min_u = 0.01 * (g * m.crest_depth_m.max(dp)).sqrt();
            if let Some(bl) = bed_layer(
                &pts,
                &f.u,
                |x| self.bed_at(x),
                m.crest_x_m,
                self.bed_layer_half_width_m,
                dp,
                min_u,
            ) {
                r[col::BED_U] = bl.bed_u_m_s;
                r[col::COLUMN_U] = bl.column_u_m_s;
                r[col::RATIO] = bl.ratio;
            }
        }
        r
    }

    /// The breaking summary of a run's rows.
    pub fn summary(&self, rows: &[Vec<f64>]) -> BreakingSummary {
        fn over(r: &[f64]) -> bool {
            r[col::CREST_DEPTH] > 0.0
        }
        // overturned with an open lip (cavity 1); a closed pocket alone is not (module docs)
        fn open_lip(r: &[f64]) -> bool {
            r[col::OVERTURNED] > 0.5 && (r[col::CAVITY] - 1.0).abs() < 0.5
        }
        let rows_ok: Vec<&[f64]> = rows
            .iter()
            .filter(|r| r.len() >= col::N && r[col::CREST_X].is_finite())
            .map(|r| r.as_slice())
            .collect();
        let first_over = rows_ok.iter().filter(|r| over(r)).find(|r| open_lip(r));
        let (brk, rule) = match first_over {
            Some(r) => (Some(*r), Some("overturning")),
            None => (
                rows_ok
                    .iter()
                    .filter(|r| over(r))
                    .find(|r| r[col::FRONT_SLOPE] >= FRONT_SLOPE_BREAK)
                    .copied(),
                Some("front-slope"),
            ),
        };
        let rule = brk.and(rule);
        let overturned = rows_ok.iter().filter(|r| over(r)).any(|r| open_lip(r));
        // an open lip has air under it by construction (the tip over the face)
        let plunging = overturned;
        let max_runup = rows_ok
            .iter()
            .map(|r| r[col::RUNUP])
            .filter(|x| x.is_finite())
            .reduce(f64::max);
        let initial_runup = rows_ok.first().map(|r| r[col::RUNUP]);
        let break_t = brk.map(|r| r[col::T]);
        // the highest crest over water up to the break point (the breaking wave height of a
        // lab record: the crest at the first overturning frame is already falling forward)
        let peak = brk.and_then(|b| {
            rows_ok
                .iter()
                .filter(|r| over(r) && r[col::T] <= b[col::T] && r[col::CREST_H].is_finite())
                .max_by(|a, b| a[col::CREST_H].total_cmp(&b[col::CREST_H]))
                .copied()
        });
        let ratio_max = |upto: f64| {
            rows_ok
                .iter()
                .filter(|r| r[col::T] <= upto)
                .map(|r| r[col::RATIO])
                .filter(|x| x.is_finite())
                .reduce(f64::max)
        };
        let ran_up = match (max_runup, initial_runup) {
            (Some(m), Some(i)) => m > i,
            _ => false,
        };
        let breaker_type = if plunging {
            "plunging"
        } else if brk.is_some() {
            "spilling"
        } else if ran_up {
            "surging"
        } else {
            "none"
        };
        let (iri, iri_type, s0) = match self.reference {
            Some(r) => {
                let xi = iribarren(r.slope, r.wave_height_m, r.period_s).ok();
                let s0 = 1.521 * r.slope / (r.wave_height_m / r.depth_m).sqrt();
                (
                    xi,
                    xi.map(|x| BreakerType::from_iribarren(x).name()),
                    Some(s0),
                )
            }
            None => (None, None, None),
        };
        BreakingSummary {
            broke: brk.is_some(),
            break_rule: rule,
            break_t_s: break_t,
            break_x_m: brk.map(|r| r[col::CREST_X]),
            break_depth_m: brk.map(|r| r[col::CREST_DEPTH]),
            break_height_m: brk.map(|r| r[col::CREST_H]),
            peak_t_s: peak.map(|r| r[col::T]),
            peak_x_m: peak.map(|r| r[col::CREST_X]),
            peak_depth_m: peak.map(|r| r[col::CREST_DEPTH]),
            peak_height_m: peak.map(|r| r[col::CREST_H]),
            breaker_type,
            overturned,
            max_front_slope: rows_ok
                .iter()
                .filter(|r| over(r))
                .map(|r| r[col::FRONT_SLOPE])
                .reduce(f64::max),
            max_runup_m: max_runup,
            bed_layer_ratio_max: ratio_max(break_t.unwrap_or(f64::INFINITY)),
            bed_layer_ratio_max_all: ratio_max(f64::INFINITY),
            iribarren: iri,
            iribarren_breaker_type: iri_type,
            slope_parameter_s0: s0,
            s0_breaker_type: s0.map(grilli_type),
        }
    }

    /// The JSON scalars of a run's rows (CONTRACT.md `broke`, `break_x_m`, `break_depth_m`,
    /// `break_height_m`, `max_runup_m`, plus `breaker_type`, `overturned`, `bed_layer_ratio_max`
    /// and the comparison numbers; nulls where a value is not defined).
    pub fn scalars(&self, rows: &[Vec<f64>]) -> serde_json::Map<String, serde_json::Value> {
        self.summary(rows).to_json()
    }
}

/// The highest fluid point of each `bin_m`-wide column from `range.0` over `[range.0,
/// range.1)` (`NEG_INFINITY` where a column holds none; the last column takes the remainder).
fn column_tops(fluid: &[[f64; 2]], range: (f64, f64), bin_m: f64) -> Vec<f64> {
    let (x0, x1) = range;
    let n = (((x1 - x0) / bin_m).ceil().max(1.0)) as usize;
    let mut top = vec![f64::NEG_INFINITY; n];
    for p in fluid {
        if p[0] < x0 || p[0] >= x1 {
            continue;
        }
        let k = (((p[0] - x0) / bin_m) as usize).min(n - 1);
        top[k] = top[k].max(p[1]);
    }
    top
}

/// `window` (m) widened to whole bins of width `bin_m` counted from `range.0`, within `range`.
pub fn snap_to_bins(window: (f64, f64), range: (f64, f64), bin_m: f64) -> (f64, f64) {
    let (a0, b0) = range;
    let a = a0 + ((window.0 - a0) / bin_m).floor() * bin_m;
    let b = a0 + ((window.1 - a0) / bin_m).ceil() * bin_m;
    (a.max(a0), b.min(b0))
}

/// Grilli et al.'s (1997) breaker type of a slope parameter S0 (recalled bands).
pub fn grilli_type(s0: f64) -> &'static str {
    if s0 < 0.025 {
        "spilling"
    } else if s0 < 0.30 {
        "plunging"
    } else if s0 < 0.37 {
        "surging"
    } else {
        "none"
    }
}

/// A breaking summary (see the module docs for each definition).
#[derive(Debug, Clone, PartialEq)]
pub struct BreakingSummary {
    /// Whether a break point was found.
    pub broke: bool,
    /// `overturning` or `front-slope`: which rule found the break point.
    pub break_rule: Option<&'static str>,
    /// Time of the break point, s.
    pub break_t_s: Option<f64>,
    /// Crest x at the break point, m.
    pub break_x_m: Option<f64>,
    /// Still-water depth under the crest at the break point, m.
    pub break_depth_m: Option<f64>,
    /// Crest height above still water at the break point, m.
    pub break_height_m: Option<f64>,
    /// Time of the highest crest over water up to the break point, s.
    pub peak_t_s: Option<f64>,
    /// Its crest x, m.
    pub peak_x_m: Option<f64>,
    /// The still-water depth under it, m.
    pub peak_depth_m: Option<f64>,
    /// Its height above still water, m (the breaking wave height of a lab record).
    pub peak_height_m: Option<f64>,
    /// `plunging`, `spilling`, `surging` or `none`.
    pub breaker_type: &'static str,
    /// Whether the surface overturned with an open lip while the crest was over water (the
    /// module docs: closed pockets alone do not count).
    pub overturned: bool,
    /// Steepest front slope while the crest was over water.
    pub max_front_slope: Option<f64>,
    /// Highest run-up over the rows, m.
    pub max_runup_m: Option<f64>,
    /// Largest bed-layer ratio up to the break point (all rows when there is none).
    pub bed_layer_ratio_max: Option<f64>,
    /// Largest bed-layer ratio over all rows.
    pub bed_layer_ratio_max_all: Option<f64>,
    /// Iribarren number of the reference wave (BRIEF eq. 7).
    pub iribarren: Option<f64>,
    /// Its breaker band.
    pub iribarren_breaker_type: Option<&'static str>,
    /// Grilli's slope parameter S0.
    pub slope_parameter_s0: Option<f64>,
    /// Its breaker band.
    pub s0_breaker_type: Option<&'static str>,
}

impl BreakingSummary {
    /// H_b / h_b at the break point.
    pub fn break_ratio(&self) -> Option<f64> {
        Some(self.break_height_m? / self.break_depth_m?)
    }

    /// As JSON scalars.
    pub fn to_json(&self) -> serde_json::Map<String, serde_json::Value> {
        use serde_json::Value;
        let num = |v: Option<f64>| {
            v.filter(|x| x.is_finite())
                .map(Value::from)
                .unwrap_or(Value::Null)
        };
        let s = |v: Option<&str>| v.map(Value::from).unwrap_or(Value::Null);
        let mut m = serde_json::Map::new();
        m.insert("broke".into(), self.broke.into());
        m.insert("break_rule".into(), s(self.break_rule));
        m.insert("break_t_s".into(), num(self.break_t_s));
        m.insert("break_x_m".into(), num(self.break_x_m));
        m.insert("break_depth_m".into(), num(self.break_depth_m));
        m.insert("break_height_m".into(), num(self.break_height_m));
        m.insert("break_height_over_depth".into(), num(self.break_ratio()));
        m.insert("peak_t_s".into(), num(self.peak_t_s));
        m.insert("peak_x_m".into(), num(self.peak_x_m));
        m.insert("peak_depth_m".into(), num(self.peak_depth_m));
        m.insert("peak_height_m".into(), num(self.peak_height_m));
        m.insert(
            "peak_height_over_depth".into(),
            num(self
                .peak_height_m
                .zip(self.peak_depth_m)
                .map(|(h, d)| h / d)),
        );
        m.insert("breaker_type".into(), self.breaker_type.into());
        m.insert("overturned".into(), self.overturned.into());
        m.insert("max_front_slope".into(), num(self.max_front_slope));
        m.insert("max_runup_m".into(), num(self.max_runup_m));
        m.insert("bed_layer_ratio_max".into(), num(self.bed_layer_ratio_max));
        m.insert(
            "bed_layer_ratio_max_all".into(),
            num(self.bed_layer_ratio_max_all),
        );
        m.insert("iribarren".into(), num(self.iribarren));
        m.insert(
            "iribarren_breaker_type".into(),
            s(self.iribarren_breaker_type),
        );
        m.insert("slope_parameter_s0".into(), num(self.slope_parameter_s0));
        m.insert("s0_breaker_type".into(), s(self.s0_breaker_type));
        m
    }
}

/// Piecewise-linear bed through sorted `(x, z)` points, constant beyond the ends.
pub fn bed_at(bed: &[(f64, f64)], x_m: f64) -> f64 {
    match bed.len() {
        0 => 0.0,
        1 => bed[0].1,
        _ => {
            if x_m <= bed[0].0 {
                return bed[0].1;
            }
            let last = bed[bed.len() - 1];
            if x_m >= last.0 {
                return last.1;
            }
            let k = bed.partition_point(|p| p.0 <= x_m);
            let (a, b) = (bed[k - 1], bed[k]);
            a.1 + (b.1 - a.1) * (x_m - a.0) / (b.0 - a.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DP: f64 = 0.02;

    fn tracker() -> BreakingTracker {
        // flat 0.3 m deep to x = 2, then 1:15 up to x = 8
        BreakingTracker {
            still_level_m: 0.3,
            bed: vec![(0.0, 0.0), (2.0, 0.0), (8.0, 0.4)],
            crest_range_m: (0.0, 7.0),
            crest_window_m: 3.0 * DP,
            surface_back_m: 0.6,
            surface_ahead_m: f64::INFINITY,
            shore_start_x_m: 0.5,
            bed_layer_half_width_m: DP,
            surface: SurfaceParams::default(),
            reference: None,
            crest_path: None,
        }
    }

    /// Lattice points of spacing DP inside `inside(x, z)` over the tracker's bed.
    fn fill(t: &BreakingTracker, inside: impl Fn(f64, f64) -> bool) -> Vec<[f64; 2]> {
        let mut p = Vec::new();
        for i in 0..350 {
            for j in 0..40 {
                let x = (i as f64 + 0.5) * DP;
                let z = (j as f64 + 0.5) * DP;
                if z > t.bed_at(x) && inside(x, z) {
                    p.push([x, z]);
                }
            }
        }
        p
    }

    fn bed_points(t: &BreakingTracker) -> Vec<[f64; 2]> {
        // one row of bed particles half a spacing under the bed
        (0..350)
            .map(|i| {
                let x = (i as f64 + 0.5) * DP;
                [x, t.bed_at(x) - 0.5 * DP]
            })
            .collect()
    }

    #[test]
    fn trough_is_the_lowest_surface_behind_the_crest_to_half_a_spacing() {
        // a train eta = 0.04 cos(2 pi x / 1.6) + 0.01 cos(4 pi x / 1.6) over the flat part:
        // crests at x = 0 and 1.6 (eta 0.05), the trough at x = 0.8 (-0.04 + 0.01 = -0.03,
        // the minimum since a >= 4 b); the lattice's top point is within DP under the
        // surface and the measure adds DP/2, so it reads the trough to DP/2
        let t = tracker();
        let k = 2.0 * std::f64::consts::PI / 1.6;
        let eta = |x: f64| 0.04 * (k * x).cos() + 0.01 * (2.0 * k * x).cos();
        let pts = fill(&t, |x, z| z < 0.3 + eta(x));
        let tr = t.trough_height_m(&pts, (0.0, 1.6), DP).unwrap();
        assert!((tr + 0.03).abs() <= 0.5 * DP + 1e-9, "trough {tr}");
        // one column's top three particles gone (a bin reading 3 DP low) does not move it
        let holed: Vec<[f64; 2]> = pts
            .iter()
            .filter(|p| !((p[0] - 0.41).abs() < 0.5 * DP && p[1] > 0.3 + eta(p[0]) - 3.0 * DP))
            .copied()
            .collect();
        assert!(holed.len() + 3 == pts.len());
        let tr2 = t.trough_height_m(&holed, (0.0, 1.6), DP).unwrap();
        assert!(
            (tr2 + 0.03).abs() <= 0.5 * DP + 1e-9,
            "trough {tr2} with a hole"
        );
        // the crest row's height over it is the wave height 0.08, to a spacing
        let m = t
            .measure_points_in((1.2, 2.0), &pts, &bed_points(&t), DP)
            .unwrap();
        assert!(
            (m.crest_height_m - tr - 0.08).abs() <= DP,
            "{m:?}, trough {tr}"
        );
        assert!(t.trough_height_m(&pts, (8.0, 9.0), DP).is_none());
        assert!(t.trough_height_m(&pts, (1.0, 1.0), DP).is_none());
    }

    fn rows_of(t: &BreakingTracker, frames: &[(f64, Vec<[f64; 2]>)]) -> Vec<Vec<f64>> {
        let bed = bed_points(t);
        frames
            .iter()
            .map(|(time, pts)| {
                let m = t.measure_points(pts, &bed, DP).unwrap();
                let mut r = vec![f64::NAN; col::N];
                r[col::T] = *time;
                r[col::CREST_X] = m.crest_x_m;
                r[col::CREST_H] = m.crest_height_m;
                r[col::CREST_DEPTH] = m.crest_depth_m;
                r[col::FRONT_SLOPE] = m.front_slope;
                r[col::OVERTURNED] = m.lip_length_m.map_or(0.0, |_| 1.0);
                r[col::LIP] = m.lip_length_m.unwrap_or(0.0);
                r[col::CAVITY] = m.cavity as f64;
                r[col::SHORE_X] = m.shoreline_x_m;
                r[col::RUNUP] = m.runup_m;
                r
            })
            .collect()
    }

    #[test]
    fn bed_is_piecewise_linear() {
        let t = tracker();
        assert_eq!(t.bed_at(-1.0), 0.0);
        assert!((t.bed_at(5.0) - 0.2).abs() < 1e-12);
        assert_eq!(t.bed_at(9.0), 0.4);
    }

    #[test]
    fn still_water_does_not_break_and_its_shoreline_is_where_the_level_meets_the_bed() {
        let t = tracker();
        let still = fill(&t, |_, z| z < 0.3);
        let m = t.measure_points(&still, &bed_points(&t), DP).unwrap();
        // the lattice's top row is at 0.29 (+ dp/2 = 0.30): crest height within dp/2 of 0
        assert!(m.crest_height_m.abs() < 0.5 * DP, "{m:?}");
        assert!(m.lip_length_m.is_none());
        assert!(m.front_slope < 0.3, "{}", m.front_slope);
        // still shoreline: bed 0.3 at x = 2 + 0.3 * 15 = 6.5; the wet particles (within 2.5 dp
        // over the bed) reach the bed height of the top row, 0.29 -> x = 6.35 (+ a bin)
        assert!((m.shoreline_x_m - 6.35).abs() < 3.0 * DP, "{m:?}");
        assert!(m.runup_m.abs() < 0.02, "{m:?}");
        // an isolated droplet up the beach is ignored
        let mut with_drop = still.clone();
        with_drop.push([6.9, t.bed_at(6.9) + 0.5 * DP]);
        // (13 bins beyond the last wet one at 6.35 + 0.2)
        assert!(6.9 - 6.55 > SHORE_GAP_DP as f64 * DP);
        let m2 = t.measure_points(&with_drop, &bed_points(&t), DP).unwrap();
        assert_eq!(m2.shoreline_x_m, m.shoreline_x_m);
        // a swash tongue of clumps 8 dp apart, 1.6 dp over the bed, is one tongue: its last
        // clump is the shoreline
        let mut tongue = still.clone();
        for k in 1..=5 {
            let x = m.shoreline_x_m + 8.0 * DP * k as f64;
            for _ in 0..3 {
                tongue.push([x, t.bed_at(x) + 1.6 * DP]);
            }
        }
        let m3 = t.measure_points(&tongue, &bed_points(&t), DP).unwrap();
        let x_end = m.shoreline_x_m + 40.0 * DP;
        assert!((m3.shoreline_x_m - x_end).abs() < 1e-9, "{m3:?}");
        assert!((m3.runup_m - (t.bed_at(x_end) - 0.3)).abs() < 1e-9);
        let s = t.summary(&rows_of(&t, &[(0.0, still.clone()), (1.0, still)]));
        assert!(!s.broke);
        assert_eq!(s.breaker_type, "none");
        assert!(!s.overturned);
    }

    #[test]
    fn a_crest_path_keeps_the_tracker_on_its_crest_when_the_one_ahead_is_higher() {
        // two smooth humps on the still level: 0.10 m high at x = 1.0 (the analysed crest) and
        // 0.16 m at x = 3.0 (the crest ahead, higher)
        let hump = |x: f64, x0: f64, a: f64| a * (-((x - x0) / 0.2).powi(2)).exp();
        let two = |x: f64, z: f64| z < 0.3 + hump(x, 1.0, 0.10) + hump(x, 3.0, 0.16);
        let mut t = tracker();
        let pts = fill(&t, two);
        let bed = bed_points(&t);
        // without a path: the highest crest, ahead
        let m = t.measure_points(&pts, &bed, DP).unwrap();
        assert!((m.crest_x_m - 3.0).abs() < DP, "{m:?}");
        // a path used from t = 9.5 s, sampled from t = 10 s: x = 0.5 + 0.5 (t - 10) m, half
        // width 0.8 m
        t.crest_path = Some(CrestPath {
            start_s: 9.5,
            samples: vec![(10.0, 0.5, 0.8), (12.0, 1.5, 0.8)],
        });
        // before the path starts: the whole range; from its start to its first sample, the
        // first sample's window (a row just after the start must not see the whole range)
        assert_eq!(t.crest_range_at(9.0), t.crest_range_m);
        let (a, b) = t.crest_range_at(9.6);
        assert!(
            (a - 0.0).abs() < 1e-12 && (b - 1.3).abs() < 1e-12,
            "{a} {b}"
        );
        // at t = 11 s the window is [1.0 - 0.8, 1.0 + 0.8]: only the analysed hump
        let (a, b) = t.crest_range_at(11.0);
        assert!(
            (a - 0.2).abs() < 1e-12 && (b - 1.8).abs() < 1e-12,
            "{a} {b}"
        );
        let m = t.measure_points_in((a, b), &pts, &bed, DP).unwrap();
        assert!((m.crest_x_m - 1.0).abs() < DP, "{m:?}");
        // lattice tops + dp/2: within dp/2 of the hump's 0.10 m
        assert!((m.crest_height_m - 0.10).abs() < 0.5 * DP, "{m:?}");
        // after the path's end the last window stays; a window outside the range falls back
        assert_eq!(t.crest_range_at(20.0), (0.7, 2.3));
        t.crest_path = Some(CrestPath {
            start_s: 0.0,
            samples: vec![(0.0, 50.0, 1.0)],
        });
        assert_eq!(t.crest_range_at(1.0), t.crest_range_m);
    }

    #[test]
    fn an_overturning_lip_beyond_the_ahead_limit_is_not_this_crests() {
        // the jet of the test below, crest at x ~1.33 m; its lip (x 1.6-1.9) is 0.27-0.57 m
        // ahead of the crest: seen with no limit, not with a 0.2 m limit (the lip is then
        // cut off at x ~1.53, inside the block, whose top stays single-valued)
        let jet = |x: f64, z: f64| {
            z < 0.3
                || (1.2..1.45).contains(&x) && z < 0.47
                || (1.2..1.6).contains(&x) && z < 0.45
                || (1.6..1.9).contains(&x) && (0.38..0.45).contains(&z)
        };
        let mut t = tracker();
        let pts = fill(&t, jet);
        let bed = bed_points(&t);
        assert!(
            t.measure_points(&pts, &bed, DP)
                .unwrap()
                .lip_length_m
                .is_some()
        );
        t.surface_ahead_m = 0.2;
        let m = t.measure_points(&pts, &bed, DP).unwrap();
        assert!(m.lip_length_m.is_none(), "{m:?}");
        assert!((m.crest_height_m - 0.16).abs() < 0.5 * DP, "{m:?}");
    }

    #[test]
    fn an_overturning_jet_breaks_plunging_at_its_crest() {
        let t = tracker();
        // a steep wave: a crest up to 0.47 m at x in [1.2, 1.45], a block up to 0.45 m on to
        // x = 1.6 with a vertical front, and a lip from x = 1.6 to 1.9 between z = 0.38 and
        // 0.45, over air down to the still level
        let jet = |x: f64, z: f64| {
            z < 0.3
                || (1.2..1.45).contains(&x) && z < 0.47
                || (1.2..1.6).contains(&x) && z < 0.45
                || (1.6..1.9).contains(&x) && (0.38..0.45).contains(&z)
        };
        let pts = fill(&t, jet);
        let m = t.measure_points(&pts, &bed_points(&t), DP).unwrap();
        // lattice tops at 0.45 + dp/2 = 0.46 -> 0.16 m over still water
        assert!((m.crest_height_m - 0.16).abs() < 0.5 * DP, "{m:?}");
        let lip = m.lip_length_m.expect("overturning");
        // the surface's colour contour runs ~dp/2 beyond the particles: lip ~0.3 m
        assert!((lip - 0.3).abs() < 4.0 * DP, "{lip}");
        assert_eq!(m.cavity, 1, "an open lip: {m:?}");
        // a steep-fronted but not overturned frame before it (front slope > 1)
        let steep = |x: f64, z: f64| z < 0.3 || (1.2..1.6).contains(&x) && z < 0.45;
        let pre = fill(&t, steep);
        let rows = rows_of(&t, &[(0.0, pre), (0.5, pts)]);
        assert!(rows[0][col::FRONT_SLOPE] > FRONT_SLOPE_BREAK);
        assert_eq!(rows[0][col::OVERTURNED], 0.0);
        let s = t.summary(&rows);
        // the break point is the overturning frame, not the steep one
        assert!(s.broke);
        assert_eq!(s.break_rule, Some("overturning"));
        assert_eq!(s.break_t_s, Some(0.5));
        assert_eq!(s.breaker_type, "plunging");
        assert!((s.break_depth_m.unwrap() - 0.3).abs() < 1e-9);
        assert!((s.break_ratio().unwrap() - 0.16 / 0.3).abs() < 0.05);
        // the steep frame alone breaks by the front-slope rule, spilling
        let s1 = t.summary(&rows[..1]);
        assert_eq!(s1.break_rule, Some("front-slope"));
        assert_eq!(s1.breaker_type, "spilling");
    }

    #[test]
    fn a_void_inside_an_unbroken_crest_is_not_a_break() {
        let t = tracker();
        // a crest block with a vertical front (front slope > 1) and, inside it, an air void
        // 5 x 3 spacings (a closed pocket of 15 dp^2 > min_pocket_dp2): three crossings on the
        // columns over it, as voids between surface particle sheets give
        let void = |x: f64, z: f64| {
            (z < 0.3 || (1.2..1.6).contains(&x) && z < 0.45)
                && !((1.3..1.4).contains(&x) && (0.36..0.42).contains(&z))
        };
        let jet = |x: f64, z: f64| {
            z < 0.3
                || (1.2..1.45).contains(&x) && z < 0.47
                || (1.2..1.6).contains(&x) && z < 0.45
                || (1.6..1.9).contains(&x) && (0.38..0.45).contains(&z)
        };
        let rows = rows_of(&t, &[(0.0, fill(&t, void)), (0.5, fill(&t, jet))]);
        assert_eq!(
            rows[0][col::OVERTURNED],
            1.0,
            "the void gives three crossings"
        );
        assert_eq!(rows[0][col::CAVITY], 2.0, "a closed pocket");
        let s = t.summary(&rows);
        assert_eq!(s.break_rule, Some("overturning"));
        assert_eq!(s.break_t_s, Some(0.5), "the open lip, not the void: {s:?}");
        assert_eq!(s.breaker_type, "plunging");
        // the void frame alone: no overturning; its steep front breaks it by the slope rule
        let s0 = t.summary(&rows[..1]);
        assert!(!s0.overturned);
        assert_eq!(s0.break_rule, Some("front-slope"));
        assert_eq!(s0.breaker_type, "spilling");
    }

    #[test]
    fn the_peak_is_the_highest_crest_up_to_the_break_not_after_it() {
        let t = tracker();
        let hump = |a: f64| move |x: f64, z: f64| z < 0.3 + a * (-((x - 1.3) / 0.3).powi(2)).exp();
        let jet = |x: f64, z: f64| {
            z < 0.3
                || (1.2..1.45).contains(&x) && z < 0.47
                || (1.2..1.6).contains(&x) && z < 0.45
                || (1.6..1.9).contains(&x) && (0.38..0.45).contains(&z)
        };
        let frames = [
            (0.0, fill(&t, hump(0.10))),
            (0.5, fill(&t, hump(0.20))),
            (1.0, fill(&t, jet)),
            (1.5, fill(&t, hump(0.25))),
        ];
        let rows = rows_of(&t, &frames);
        let s = t.summary(&rows);
        assert_eq!(s.break_t_s, Some(1.0));
        // the jet's crest is 0.16 m; the frame before it 0.20 m; the 0.25 m after is not counted
        assert!((s.break_height_m.unwrap() - 0.16).abs() < 0.5 * DP, "{s:?}");
        assert_eq!(s.peak_t_s, Some(0.5));
        assert!((s.peak_height_m.unwrap() - 0.20).abs() < 0.5 * DP, "{s:?}");
        // the lattice tops are quantised to dp: the top row spans the x where the hump is
        // within dp of its height, 1.3 +- 0.3 sqrt(dp / a) = +-0.095 m
        assert!((s.peak_x_m.unwrap() - 1.3).abs() < 0.1, "{s:?}");
        assert!((s.peak_depth_m.unwrap() - 0.3).abs() < 1e-9);
        let j = s.to_json();
        let r = j["peak_height_over_depth"].as_f64().unwrap();
        assert!((r - s.peak_height_m.unwrap() / 0.3).abs() < 1e-12);
        // no break, no peak
        let s0 = t.summary(&rows[..1]);
        assert!(!s0.broke && s0.peak_height_m.is_none());
        assert!(s0.to_json()["peak_height_m"].is_null());
    }

    #[test]
    fn a_window_snaps_outward_to_the_ranges_bins() {
        let (a, b) = snap_to_bins((1.03, 2.01), (0.5, 7.0), 0.1);
        assert!(
            (a - 1.0).abs() < 1e-12 && (b - 2.1).abs() < 1e-12,
            "{a} {b}"
        );
        // bins counted from the range's start, clipped to the range
        assert_eq!(snap_to_bins((0.0, 9.0), (0.5, 7.0), 0.1), (0.5, 7.0));
        let (a, _) = snap_to_bins((0.77, 1.0), (0.52, 7.0), 0.1);
        assert!((a - 0.72).abs() < 1e-12, "{a}");
    }

    #[test]
    fn grilli_bands_and_iribarren() {
        assert_eq!(grilli_type(0.01), "spilling");
        // 1:15, H/h = 0.3: S0 = 1.521 / 15 / sqrt(0.3) = 0.185, plunging
        let s0 = 1.521 / 15.0 / 0.3f64.sqrt();
        assert!((s0 - 0.1851).abs() < 1e-3);
        assert_eq!(grilli_type(s0), "plunging");
        assert_eq!(grilli_type(0.35), "surging");
    }
}
