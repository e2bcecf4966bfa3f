//! The 2D beach profile along a wave orthogonal (BRIEF section 3).
//!
//! - [`extract_profile`]: depth along a polyline (the orthogonal, seaward end first) resampled
//!   at a fixed spacing, extended along its last direction over the beach face above water.
//! - [`fit_sections`]: a piecewise-linear fit that reports the slope sections (the study's
//!   profiles showed about 1:320, 1:22 and 1:77).
//! - [`BeachProfile::local_slope`]: the orthogonal seabed gradient at a point (the break), for
//!   Mead and Black's regression (BRIEF eq. 28).
//! - [`BeachProfile::crop`]: the part a simulation needs, from a seaward depth to beyond the
//!   run-up limit.

mod error;
mod sections;

pub use error::ProfileError;
pub use sections::{SlopeSection, fit_sections};

use crate::bathymetry::Grid;

/// One profile point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Distance along the profile from its seaward end, m.
    pub s_m: f64,
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Water depth, m (negative above the water line).
    pub depth_m: f64,
}

/// Knobs of profile extraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileParams {
    /// Resampling spacing, m (> 0).
    pub spacing_m: f64,
    /// How far above the water level the beach face is followed, m. Default 3.
    pub beach_face_rise_m: f64,
    /// The longest beach-face extension, m. Default 500.
    pub max_beach_face_m: f64,
}

impl ProfileParams {
    /// Default parameters for a spacing.
    pub fn with_spacing(spacing_m: f64) -> Self {
        Self {
            spacing_m,
            beach_face_rise_m: 3.0,
            max_beach_face_m: 500.0,
        }
    }
}

/// A beach profile: depth against distance along an orthogonal.
#[derive(Debug, Clone, PartialEq)]
pub struct BeachProfile {
    /// Points, seaward end first, s increasing shoreward.
    pub points: Vec<ProfilePoint>,
    /// Water level the depths refer to (m above the grid datum).
    pub water_level_m: f64,
    /// Distance of the shoreline (first zero crossing of the depth shoreward), m.
    pub shoreline_s_m: Option<f64>,
}

impl BeachProfile {
    /// Length, m.
    pub fn length_m(&self) -> f64 {
        match (self.points.first(), self.points.last()) {
            (Some(a), Some(b)) => b.s_m - a.s_m,
            _ => 0.0,
        }
    }

    /// Deepest depth, m.
    pub fn max_depth_m(&self) -> f64 {
        self.points
            .iter()
            .map(|p| p.depth_m)
            .fold(f64::NAN, f64::max)
    }

    /// CSV `s_m,x_m,y_m,depth_m` (CONTRACT.md).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("s_m,x_m,y_m,depth_m\n");
        for p in &self.points {
            s.push_str(&format!("{},{},{},{}\n", p.s_m, p.x_m, p.y_m, p.depth_m));
        }
        s
    }

    /// Depth at distance s by linear interpolation, `None` outside.
    pub fn depth_at(&self, s_m: f64) -> Option<f64> {
        let pts = &self.points;
        if pts.is_empty() || s_m < pts[0].s_m || s_m > pts[pts.len() - 1].s_m {
            return None;
        }
        let k = pts
            .partition_point(|p| p.s_m <= s_m)
            .clamp(1, pts.len() - 1);
        let (a, b) = (pts[k - 1], pts[k]);
        if b.s_m == a.s_m {
            return Some(a.depth_m);
        }
        let t = (s_m - a.s_m) / (b.s_m - a.s_m);
        Some(a.depth_m + t * (b.depth_m - a.depth_m))
    }

    /// Distance along the profile of the point nearest to (x, y), m.
    pub fn nearest_s(&self, x_m: f64, y_m: f64) -> Option<f64> {
        self.points
            .iter()
            .min_by(|a, b| {
                let da = (a.x_m - x_m).hypot(a.y_m - y_m);
                let db = (b.x_m - x_m).hypot(b.y_m - y_m);
                da.total_cmp(&db)
            })
            .map(|p| p.s_m)
    }

    /// Orthogonal seabed slope at s (rise of the bed per metre shoreward, positive on a beach):
    /// the least-squares slope of the depth over `s +- half_window_m`. `None` with fewer than
    /// two points in the window.
    pub fn local_slope(&self, s_m: f64, half_window_m: f64) -> Option<f64> {
        let (mut n, mut ss, mut sd, mut sss, mut ssd) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in &self.points {
            if (p.s_m - s_m).abs() <= half_window_m {
                n += 1.0;
                ss += p.s_m;
                sd += p.depth_m;
                sss += p.s_m * p.s_m;
                ssd += p.s_m * p.depth_m;
            }
        }
        let den = n * sss - ss * ss;
        if n < 2.0 || den.abs() < 1e-12 {
            return None;
        }
        Some(-(n * ssd - ss * sd) / den)
    }

    /// The part of the profile a simulation needs: from the most shoreward point where the depth
    /// is still at least `seaward_depth_m` (where the incident wave is specified) to the first
    /// point above the water line that is `landward_rise_m` above the water level (beyond the
    /// run-up limit), or the end.
    pub fn crop(
        &self,
        seaward_depth_m: f64,
        landward_rise_m: f64,
    ) -> Result<BeachProfile, ProfileError> {
        let Some(i0) = self
            .points
            .iter()
            .rposition(|p| p.depth_m >= seaward_depth_m)
        else {
            return Err(ProfileError::invalid(
                "--seaward-depth",
                format!(
                    "the profile is nowhere {seaward_depth_m} m deep (deepest {:.2} m)",
                    self.max_depth_m()
                ),
            ));
        };
        let i1 = self.points[i0..]
            .iter()
            .position(|p| p.depth_m <= -landward_rise_m)
            .map_or(self.points.len() - 1, |k| i0 + k);
        Ok(BeachProfile {
            points: self.points[i0..=i1].to_vec(),
            water_level_m: self.water_level_m,
            shoreline_s_m: self.shoreline_s_m,
        })
    }
}

/// Depth along the polyline `line` (x, y; seaward end first) at `spacing_m`, then along the
/// last direction over the beach face until the bed is `beach_face_rise_m` above the water
/// level, the grid ends or no-data is met. Points on no-data are left out.
///
/// Errors (bad input): spacing not > 0, a polyline with fewer than two distinct points, or a
/// polyline with no point on the grid's data.
pub fn extract_profile(
    grid: &Grid,
    line: &[(f64, f64)],
    water_level_m: f64,
    params: &ProfileParams,
) -> Result<BeachProfile, ProfileError> {
    let sp = params.spacing_m;
    if !(sp.is_finite() && sp > 0.0) {
        return Err(ProfileError::invalid(
            "--spacing",
            format!("must be a finite number > 0 m, got {sp}"),
        ));
    }
    if !water_level_m.is_finite() {
        return Err(ProfileError::invalid("--tide", "must be a finite number"));
    }
    // Cumulative length.
    let mut cum = Vec::with_capacity(line.len());
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(line.len());
    for &(x, y) in line {
        if let Some(&(px, py)) = pts.last() {
            let d = (x - px).hypot(y - py);
            if d <= 1e-12 {
                continue;
            }
            cum.push(cum.last().copied().unwrap_or(0.0) + d);
        } else {
            cum.push(0.0);
        }
        pts.push((x, y));
    }
    if pts.len() < 2 {
        return Err(ProfileError::invalid(
            "--orthogonal",
            "needs at least two distinct points",
        ));
    }
    let total = *cum.last().expect("non-empty");
    let mut out = Vec::new();
    let push = |out: &mut Vec<ProfilePoint>, s: f64, x: f64, y: f64| {
        if let Some(z) = grid.sample(x, y) {
            out.push(ProfilePoint {
                s_m: s,
                x_m: x,
                y_m: y,
                depth_m: water_level_m - z,
            });
        }
    };
    let nstep = (total / sp).floor() as usize;
    let mut seg = 0;
    for q in 0..=nstep {
        let s = q as f64 * sp;
        while seg + 2 < cum.len() && cum[seg + 1] < s {
            seg += 1;
        }
        let t = ((s - cum[seg]) / (cum[seg + 1] - cum[seg])).clamp(0.0, 1.0);
        let (a, b) = (pts[seg], pts[seg + 1]);
        push(&mut out, s, a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
    }
    // Beach face: continue along the direction of the last stretch of the line (at least one
    // spacing long, for a stable direction).
    let end = pts[pts.len() - 1];
    let back_s = (total - sp.max(1e-9)).max(0.0);
    let kb = cum
        .partition_point(|&c| c <= back_s)
        .clamp(1, cum.len() - 1);
    let tb = ((back_s - cum[kb - 1]) / (cum[kb] - cum[kb - 1])).clamp(0.0, 1.0);
    let back = (
        pts[kb - 1].0 + tb * (pts[kb].0 - pts[kb - 1].0),
        pts[kb - 1].1 + tb * (pts[kb].1 - pts[kb - 1].1),
    );
    let (ex, ey) = (end.0 - back.0, end.1 - back.1);
    let el = ex.hypot(ey);
    let mut s_last = nstep as f64 * sp;
    if el > 0.0 {
        let (ux, uy) = (ex / el, ey / el);
        let rise_reached = |out: &Vec<ProfilePoint>| {
            out.last()
                .is_some_and(|p| p.depth_m <= -params.beach_face_rise_m)
        };
        if !rise_reached(&out) {
            let mut s = s_last + sp;
            while s - total <= params.max_beach_face_m {
                let d = s - total;
                let (x, y) = (end.0 + d * ux, end.1 + d * uy);
                if grid.sample(x, y).is_none() {
                    break;
                }
                push(&mut out, s, x, y);
                s_last = s;
                if rise_reached(&out) {
                    break;
                }
                s += sp;
            }
        }
    }
    let _ = s_last;
    if out.is_empty() {
        return Err(ProfileError::invalid(
            "--orthogonal",
            "no point of the line lies on the grid's data",
        ));
    }
    let shoreline_s_m = out.windows(2).find_map(|w| {
        (w[0].depth_m > 0.0 && w[1].depth_m <= 0.0).then(|| {
            let t = w[0].depth_m / (w[0].depth_m - w[1].depth_m);
            w[0].s_m + t * (w[1].s_m - w[0].s_m)
        })
    });
    Ok(BeachProfile {
        points: out,
        water_level_m,
        shoreline_s_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bathymetry::{CoordinateSystem, GridSpec};

    fn beach() -> Grid {
        // z = -8 + x / 50 (1:50 beach, shoreline at x = 400 for level 0), valid everywhere.
        let spec = GridSpec {
            x0_m: 0.0,
            y0_m: 0.0,
            dx_m: 10.0,
            dy_m: 10.0,
            nx: 61,
            ny: 11,
        };
        Grid::from_fn(spec, CoordinateSystem::default(), |x, _| {
            Some(-8.0 + x / 50.0)
        })
    }

    #[test]
    fn profile_follows_a_plane_beach_and_its_face() {
        let g = beach();
        let line = [(0.0, 50.0), (200.0, 50.0), (395.0, 50.0)];
        let p = extract_profile(&g, &line, 0.0, &ProfileParams::with_spacing(5.0)).unwrap();
        // Depth exact on a plane (bilinear is exact), spacing 5 m.
        for q in &p.points {
            assert!((q.depth_m - (8.0 - q.x_m / 50.0)).abs() < 1e-9, "{q:?}");
        }
        assert!((p.points[1].s_m - 5.0).abs() < 1e-12);
        // Beach face extended until the bed is 3 m above the water: x = 550.
        let last = p.points.last().unwrap();
        assert!((last.x_m - 550.0).abs() < 5.0 + 1e-9, "{last:?}");
        assert!(last.depth_m <= -3.0);
        // Shoreline at x = 400 (s = 400).
        assert!((p.shoreline_s_m.unwrap() - 400.0).abs() < 1e-6);
        // Local slope 1:50 anywhere.
        assert!((p.local_slope(200.0, 20.0).unwrap() - 0.02).abs() < 1e-12);
        // Crop from 6 m deep (x = 100) to 1 m above the water (x = 450).
        let c = p.crop(6.0, 1.0).unwrap();
        assert!((c.points[0].x_m - 100.0).abs() < 1e-9);
        assert!((c.points.last().unwrap().x_m - 450.0).abs() < 1e-9);
        assert!(p.crop(20.0, 1.0).is_err());
        assert!(extract_profile(&g, &line, 0.0, &ProfileParams::with_spacing(0.0)).is_err());
        assert!(
            extract_profile(&g, &[(1.0, 1.0)], 0.0, &ProfileParams::with_spacing(1.0)).is_err()
        );
    }
}
