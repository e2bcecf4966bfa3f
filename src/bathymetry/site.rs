//! The default site: a SYNTHETIC ebb-tidal delta modelled on Whangamata Bar (BRIEF sections
//! 2, 3 and 7), and the simulated survey that produced `data/whangamata_soundings.csv`.
//!
//! Nothing here is field data. The surface is an analytic function ([`SyntheticDelta::elevation_m`])
//! in local projected metres (x east, y north, z up, elevation relative to MHW) over
//! `0 <= x <= 800`, `0 <= y <= 1400` by default, with the open sea to the east (the study's
//! swells came from 60-100 degrees nautical, BRIEF section 3):
//!
//! - an offshore shelf sloping at 1:320, 8.5 m deep at the east edge;
//! - a lobe-shaped delta: elliptical contours centred near the shore on the axis
//!   `y = axis_y_m`, stretched alongshore, so they bulge seaward and refract waves onto the
//!   lobe. Along the axis (the typical orthogonal, from the east edge westward) the bed rises
//!   at 1:320 for 288 m, then at 1:22 (the bar face) for 112 m, then at 1:77 (the bar top) to
//!   the beach: the 1:22/1:77 join is 400 m from the seaward end, where the field waves broke
//!   (BRIEF section 7: 360-440 m), at 2.51 m depth;
//! - beside the delta, a plain nearshore at 1:30;
//! - a channel 3.5-4 m deep (4 m at its thalweg) along `y = channel_y_m`, from the harbour
//!   (the west edge) through the beach and along the delta's southern flank;
//! - a beach face at 1:12 from MHW to a 2.5 m berm, a dune rising at 1:3 to an 8 m crest,
//!   and a 3 m hinterland behind it.
//!
//! The survey ([`SurveyPlan`]) imitates the study's (BRIEF section 2): echo-sounder boat lines
//! kept only where the water is deeper than 1 m below MHW, plus GPS walks along the shoreline
//! (MHW), along the low-water line (0.8 m below MHW), along the channel banks and across the
//! beach and dune; every elevation carries
//! Gaussian noise of 0.05 m from a seeded [`SplitMix64`] generator, so the survey is
//! reproducible bit for bit.

use super::Sounding;

pub use crate::rng::SplitMix64;

/// Geometry of the synthetic ebb-tidal delta. All lengths in metres; slopes as cotangents
/// (`shelf_cot = 320` is a 1:320 slope). `Default` is the default site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyntheticDelta {
    /// x of the east (seaward) edge, where the typical orthogonal starts (default 800). The
    /// domain is `0 <= x <= x_sea_m`.
    pub x_sea_m: f64,
    /// North edge of the domain, `0 <= y <= y_max_m` (default 1400).
    pub y_max_m: f64,
    /// Depth below MHW of the shelf at the east edge (default 8.5, BRIEF section 3).
    pub seaward_depth_m: f64,
    /// Shelf slope, cotangent (default 320).
    pub shelf_cot: f64,
    /// Bar-face slope, cotangent (default 22).
    pub face_cot: f64,
    /// Bar-top slope, cotangent (default 77).
    pub top_cot: f64,
    /// Distance along the axis from the east edge to the shelf/face join (default 288).
    pub toe_s_m: f64,
    /// Distance along the axis from the east edge to the face/top join (default 400).
    pub join_s_m: f64,
    /// y of the lobe's axis, the typical orthogonal (default 700).
    pub axis_y_m: f64,
    /// Alongshore stretch of the lobe's elliptical contours: alongshore / cross-shore semi-axis
    /// (default 1.4).
    pub lobe_stretch: f64,
    /// Cross-shore radius of the face/top join contour about the lobe's centre (default 250):
    /// the centre is at `x = x_sea_m - join_s_m - lobe_join_radius_m`.
    pub lobe_join_radius_m: f64,
    /// x of the MHW shoreline away from the delta (default 200).
    pub shoreline_x_m: f64,
    /// Nearshore slope beside the delta, cotangent (default 30).
    pub nearshore_cot: f64,
    /// Beach-face slope from MHW to the berm, cotangent (default 12).
    pub beach_cot: f64,
    /// Berm (dune toe) elevation above MHW (default 2.5).
    pub berm_m: f64,
    /// Dune-face slope, cotangent (default 3).
    pub dune_cot: f64,
    /// Dune-crest elevation above MHW (default 8).
    pub dune_crest_m: f64,
    /// Width of the flat dune crest (default 20).
    pub dune_crest_width_m: f64,
    /// Slope of the dune's landward side, cotangent (default 6).
    pub dune_back_cot: f64,
    /// Elevation of the land behind the dune (default 3).
    pub hinterland_m: f64,
    /// y of the channel's centreline (default 430).
    pub channel_y_m: f64,
    /// Depth below MHW at the channel's centreline (default 4).
    pub channel_depth_m: f64,
    /// Half-width of the channel bottom (default 40); the bottom shoals parabolically to
    /// `channel_edge_depth_m` there.
    pub channel_half_width_m: f64,
    /// Depth below MHW at the edges of the channel bottom (default 3.5).
    pub channel_edge_depth_m: f64,
    /// Slope of the channel's sides, cotangent (default 8).
    pub channel_side_cot: f64,
}

impl Default for SyntheticDelta {
    fn default() -> Self {
        Self {
            x_sea_m: 800.0,
            y_max_m: 1400.0,
            seaward_depth_m: 8.5,
            shelf_cot: 320.0,
            face_cot: 22.0,
            top_cot: 77.0,
            toe_s_m: 288.0,
            join_s_m: 400.0,
            axis_y_m: 700.0,
            lobe_stretch: 1.4,
            lobe_join_radius_m: 250.0,
            shoreline_x_m: 200.0,
            nearshore_cot: 30.0,
            beach_cot: 12.0,
            berm_m: 2.5,
            dune_cot: 3.0,
            dune_crest_m: 8.0,
            dune_crest_width_m: 20.0,
            dune_back_cot: 6.0,
            hinterland_m: 3.0,
            channel_y_m: 430.0,
            channel_depth_m: 4.0,
            channel_half_width_m: 40.0,
            channel_edge_depth_m: 3.5,
            channel_side_cot: 8.0,
        }
    }
}

impl SyntheticDelta {
    /// x of the lobe's centre, m.
    pub fn lobe_centre_x_m(&self) -> f64 {
        self.x_sea_m - self.join_s_m - self.lobe_join_radius_m
    }

    /// Elevation of the shelf/face join on the axis, m (default -7.6).
    pub fn toe_elevation_m(&self) -> f64 {
        -self.seaward_depth_m + self.toe_s_m / self.shelf_cot
    }

    /// Elevation of the face/top join on the axis, m (default -2.509).
    pub fn join_elevation_m(&self) -> f64 {
        self.toe_elevation_m() + (self.join_s_m - self.toe_s_m) / self.face_cot
    }

    /// The land profile (beach face, berm, dune, hinterland) as a function of x alone; it
    /// continues below MHW at the beach-face slope.
    fn land_m(&self, x: f64) -> f64 {
        let x_toe = self.shoreline_x_m - self.berm_m * self.beach_cot;
        if x >= x_toe {
            return (self.shoreline_x_m - x) / self.beach_cot;
        }
        let x_crest = x_toe - (self.dune_crest_m - self.berm_m) * self.dune_cot;
        if x >= x_crest {
            return self.berm_m + (x_toe - x) / self.dune_cot;
        }
        let x_back = x_crest - self.dune_crest_width_m;
        if x >= x_back {
            return self.dune_crest_m;
        }
        (self.dune_crest_m - (x_back - x) / self.dune_back_cot).max(self.hinterland_m)
    }

    /// The lobe's elevation as a function of its elliptical radius.
    fn lobe_m(&self, x: f64, y: f64) -> f64 {
        let dx = x - self.lobe_centre_x_m();
        let dy = (y - self.axis_y_m) / self.lobe_stretch;
        let r = dx.hypot(dy);
        let r_join = self.lobe_join_radius_m;
        let z_join = self.join_elevation_m();
        if r >= r_join {
            // The bar face; below the toe the shelf takes over (the maximum below).
            z_join - (r - r_join) / self.face_cot
        } else {
            z_join + (r_join - r) / self.top_cot
        }
    }

    /// The channel's cross-section as a function of the distance from its centreline.
    fn channel_m(&self, y: f64) -> f64 {
        let d = (y - self.channel_y_m).abs();
        let hw = self.channel_half_width_m;
        if d <= hw {
            -self.channel_depth_m
                + (self.channel_depth_m - self.channel_edge_depth_m) * (d / hw).powi(2)
        } else {
            -self.channel_edge_depth_m + (d - hw) / self.channel_side_cot
        }
    }

    /// Bed elevation at `(x, y)`, m relative to MHW, positive up: the highest of the shelf,
    /// the nearshore, the land profile and the lobe, cut down by the channel.
    pub fn elevation_m(&self, x_m: f64, y_m: f64) -> f64 {
        let shelf = -self.seaward_depth_m + (self.x_sea_m - x_m) / self.shelf_cot;
        let nearshore = (self.shoreline_x_m - x_m) / self.nearshore_cot;
        let z = shelf
            .max(nearshore)
            .max(self.land_m(x_m))
            .max(self.lobe_m(x_m, y_m));
        z.min(self.channel_m(y_m))
    }

    /// Simulate a survey of this site (see [`SurveyPlan`]). Deterministic for a given plan.
    pub fn survey(&self, plan: &SurveyPlan) -> Vec<Sounding> {
        let mut rng = SplitMix64::new(plan.seed);
        let mut out = Vec::new();
        let mut push = |x: f64, y: f64, z: f64, out: &mut Vec<Sounding>| {
            out.push(Sounding {
                x_m: x,
                y_m: y,
                elevation_m: z + plan.noise_m * rng.gaussian(),
            });
        };
        let wet = |z: f64| z < -plan.min_depth_m;
        // 1. Shore-normal boat lines, east to west.
        let n_lines = (self.y_max_m / plan.line_spacing_m + 1e-9).floor() as usize;
        let n_pings = (self.x_sea_m / plan.ping_spacing_m + 1e-9).floor() as usize;
        for k in 0..=n_lines {
            let y = k as f64 * plan.line_spacing_m;
            for i in 0..=n_pings {
                let x = self.x_sea_m - i as f64 * plan.ping_spacing_m;
                let z = self.elevation_m(x, y);
                if wet(z) {
                    push(x, y, z, &mut out);
                }
            }
        }
        // 2. A line along the channel's thalweg, pings offset half a spacing from the others.
        for i in 0..n_pings {
            let x = self.x_sea_m - (i as f64 + 0.5) * plan.ping_spacing_m;
            let z = self.elevation_m(x, self.channel_y_m);
            if wet(z) {
                push(x, self.channel_y_m, z, &mut out);
            }
        }
        // 3. Shore-parallel tie lines, pings offset half a spacing from the boat lines.
        let n_tie = (self.y_max_m / plan.ping_spacing_m).floor() as usize;
        for &x in &plan.tie_lines_x_m {
            for i in 0..n_tie {
                let y = (i as f64 + 0.5) * plan.ping_spacing_m;
                let z = self.elevation_m(x, y);
                if wet(z) {
                    push(x, y, z, &mut out);
                }
            }
        }
        // 4. GPS walks along the MHW shoreline and, at low tide, along the low-water line: the
        //    first point at or below that level east of the west edge, on rows offset half a
        //    step from the transects.
        let n_walk = (self.y_max_m / plan.walk_step_m).floor() as usize;
        for level in [0.0, plan.low_water_m] {
            for j in 0..n_walk {
                let y = (j as f64 + 0.5) * plan.walk_step_m;
                if let Some(x) =
                    self.first_crossing(|x| self.elevation_m(x, y) - level, 0.0, self.x_sea_m)
                {
                    push(x, y, level, &mut out);
                }
            }
        }
        // 5. GPS walks along both channel banks (MHW) through the harbour mouth.
        let n_bank = (self.shoreline_x_m / plan.walk_step_m).floor() as usize;
        for i in 0..=n_bank {
            let x = i as f64 * plan.walk_step_m;
            for dir in [1.0, -1.0] {
                let g = |d: f64| self.elevation_m(x, self.channel_y_m + dir * d);
                // From the thalweg (wet) outwards to the first dry point.
                if let Some(d) = self.first_crossing(|d| -g(d), 0.0, 300.0) {
                    push(x, self.channel_y_m + dir * d, 0.0, &mut out);
                }
            }
        }
        // 6. GPS transects across the beach and dune, west to east, dry points only.
        let n_tr = (self.y_max_m / plan.transect_spacing_m + 1e-9).floor() as usize;
        let n_step = (self.x_sea_m / plan.transect_step_m).floor() as usize;
        for k in 0..=n_tr {
            let y = k as f64 * plan.transect_spacing_m;
            for i in 0..=n_step {
                let x = i as f64 * plan.transect_step_m;
                let z = self.elevation_m(x, y);
                if z > 0.0 {
                    push(x, y, z, &mut out);
                }
            }
        }
        out
    }

    /// The first `t` in `[a, b]` where `f` goes from positive to `<= 0` (1 m search steps, then
    /// bisection to 1 mm), or `None` when `f(a) <= 0` or there is no crossing.
    fn first_crossing(&self, f: impl Fn(f64) -> f64, a: f64, b: f64) -> Option<f64> {
        if f(a) <= 0.0 {
            return None;
        }
        let mut t0 = a;
        while t0 < b {
            let t1 = (t0 + 1.0).min(b);
            if f(t1) <= 0.0 {
                let (mut lo, mut hi) = (t0, t1);
                while hi - lo > 1e-3 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return Some(0.5 * (lo + hi));
            }
            t0 = t1;
        }
        None
    }
}

/// How the synthetic site is "surveyed". `Default` made `data/whangamata_soundings.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyPlan {
    /// Spacing of the shore-normal boat lines, m (default 25); lines at y = 0, 25, ... .
    pub line_spacing_m: f64,
    /// Spacing of soundings along boat lines, m (default 5).
    pub ping_spacing_m: f64,
    /// x of the shore-parallel tie lines, m (default 300, 400, 500, 600, 700).
    pub tie_lines_x_m: Vec<f64>,
    /// Soundings are kept only where the water is deeper than this below MHW, m (default 1;
    /// BRIEF section 2).
    pub min_depth_m: f64,
    /// Spacing of GPS points along the shoreline, low-water and channel-bank walks, m
    /// (default 10); the shoreline and low-water walks are at y = 5, 15, ... .
    pub walk_step_m: f64,
    /// Elevation of the low-water line walked with GPS at low tide, m relative to MHW
    /// (default -0.8). It closes most of the gap between the shoreline and the 1 m depth
    /// limit of the boat survey, as the study's extra points along the shallow contours did.
    pub low_water_m: f64,
    /// Spacing of the beach/dune GPS transects, m (default 50); transects at y = 0, 50, ... .
    pub transect_spacing_m: f64,
    /// Spacing of points along a transect, m (default 3).
    pub transect_step_m: f64,
    /// Standard deviation of the Gaussian noise on every elevation, m (default 0.05, the
    /// study's RTK GPS accuracy). Positions are exact.
    pub noise_m: f64,
    /// Seed of the [`SplitMix64`] generator (default 2005).
    pub seed: u64,
}

impl Default for SurveyPlan {
    fn default() -> Self {
        Self {
            line_spacing_m: 25.0,
            ping_spacing_m: 5.0,
            tie_lines_x_m: vec![300.0, 400.0, 500.0, 600.0, 700.0],
            min_depth_m: 1.0,
            walk_step_m: 10.0,
            low_water_m: -0.8,
            transect_spacing_m: 50.0,
            transect_step_m: 3.0,
            noise_m: 0.05,
            seed: 2005,
        }
    }
}

/// The command that regenerates the default site's files (`data/README.md`).
pub const DEFAULT_SITE_COMMAND: &str = "cargo run --release --example make_default_site";

impl SyntheticDelta {
    /// The exact text of `data/whangamata_soundings.csv`: the default site surveyed with the
    /// default [`SurveyPlan`].
    pub fn default_soundings_csv() -> String {
        let site = SyntheticDelta::default();
        let plan = SurveyPlan::default();
        let points = site.survey(&plan);
        soundings_csv(
            &points,
            &[
                "SYNTHETIC soundings of a Whangamata-like ebb-tidal delta: NOT field data.",
                "Made by surfbreak::bathymetry::SyntheticDelta::survey with the default SurveyPlan (seed 2005);",
                &format!("regenerate with `{DEFAULT_SITE_COMMAND}` (see data/README.md)."),
                "x, y: local projected metres (x east, y north); elevation: m relative to MHW, positive up.",
            ],
        )
    }
}

/// Soundings as the CSV text committed in `data/` (`x,y,elevation`, x and y to 1 cm,
/// elevation to 1 mm), with `#` comment lines giving units and provenance.
pub fn soundings_csv(points: &[Sounding], comments: &[&str]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(points.len() * 24 + 256);
    for c in comments {
        let _ = writeln!(s, "# {c}");
    }
    s.push_str("x,y,elevation\n");
    for p in points {
        let _ = writeln!(s, "{:.2},{:.2},{:.3}", p.x_m, p.y_m, p.elevation_m);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_reference_and_gaussian_moments() {
        // First outputs of SplitMix64 seeded with 0, from the reference C implementation
        // (Vigna, https://prng.di.unimi.it/splitmix64.c).
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        // Mean 0 and variance 1 within 4 standard errors for n = 20000
        // (se(mean) = 1/sqrt(n) = 0.0071, se(var) = sqrt(2/n) = 0.010).
        let mut r = SplitMix64::new(7);
        let n = 20_000;
        let v: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.029, "{mean}");
        assert!((var - 1.0).abs() < 0.04, "{var}");
    }

    #[test]
    fn profile_along_the_axis_has_the_brief_slopes() {
        let d = SyntheticDelta::default();
        let z = |s: f64| d.elevation_m(d.x_sea_m - s, d.axis_y_m);
        assert!((z(0.0) + 8.5).abs() < 1e-12);
        let slope = |a: f64, b: f64| (z(b) - z(a)) / (b - a);
        assert!((slope(10.0, 280.0) - 1.0 / 320.0).abs() < 1e-12);
        assert!((slope(290.0, 398.0) - 1.0 / 22.0).abs() < 1e-12);
        assert!((slope(402.0, 580.0) - 1.0 / 77.0).abs() < 1e-12);
        // Beach and dune landward of the bar top; the channel 3.5-4 m deep.
        assert!(z(600.0) > 0.0 && z(650.0) > 7.9);
        assert!((d.elevation_m(100.0, d.channel_y_m) + 4.0).abs() < 1e-12);
        assert!((d.elevation_m(100.0, d.channel_y_m + 40.0) + 3.5).abs() < 1e-12);
    }
}
