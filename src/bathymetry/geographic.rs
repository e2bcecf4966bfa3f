//! Geographic (latitude/longitude) grids to local projected metres.
//!
//! A grid read in degrees is projected with a transverse Mercator projection on the WGS84
//! ellipsoid about the grid's centre (scale 1 on the central meridian, origin at the centre),
//! using Krüger's series to fourth order in the third flattening n (Karney 2011, "Transverse
//! Mercator with an accuracy of a few nanometers", J. Geodesy 85, eqs. 11-12 and 35-36; the same
//! series as the UTM formulas). Truncating at n^4 leaves errors below 1 mm within several
//! hundred km of the central meridian, far beyond any surf-break grid.
//!
//! The projected lat/lon nodes form a slightly curved mesh, so the grid is then resampled onto a
//! regular metre grid (the largest axis-aligned rectangle inside the projected footprint, with
//! the node spacing of the source grid at its centre) by bilinear interpolation in the source
//! lat/lon grid; no-data propagates as in [`Grid::sample`].

use super::{CoordinateSystem, Grid, GridSpec};

/// WGS84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 inverse flattening.
pub const WGS84_INV_F: f64 = 298.257_223_563;

/// A transverse Mercator projection (WGS84, scale 1 on the central meridian) with its origin
/// at `(lat0, lon0)`: x east and y north in metres, `(0, 0)` at the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransverseMercator {
    lat0_deg: f64,
    lon0_deg: f64,
    /// Northing of the origin in the unshifted projection, m.
    northing0_m: f64,
    a_rect: f64,
    e: f64,
    alpha: [f64; 4],
    beta: [f64; 4],
    delta: [f64; 4],
}

impl TransverseMercator {
    /// The projection about `(lat0_deg, lon0_deg)`.
    pub fn new(lat0_deg: f64, lon0_deg: f64) -> Self {
        let f = 1.0 / WGS84_INV_F;
        let n = f / (2.0 - f);
        let (n2, n3, n4) = (n * n, n * n * n, n * n * n * n);
        // Rectifying radius A (Karney 2011 eq. 14).
        let a_rect = WGS84_A_M / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0);
        let alpha = [
            n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0 + 41.0 * n4 / 180.0,
            13.0 * n2 / 48.0 - 3.0 * n3 / 5.0 + 557.0 * n4 / 1440.0,
            61.0 * n3 / 240.0 - 103.0 * n4 / 140.0,
            49561.0 * n4 / 161_280.0,
        ];
        let beta = [
            n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0 - n4 / 360.0,
            n2 / 48.0 + n3 / 15.0 - 437.0 * n4 / 1440.0,
            17.0 * n3 / 480.0 - 37.0 * n4 / 840.0,
            4397.0 * n4 / 161_280.0,
        ];
        // Conformal latitude chi to geodetic latitude phi.
        let delta = [
            2.0 * n - 2.0 * n2 / 3.0 - 2.0 * n3 + 116.0 * n4 / 45.0,
            7.0 * n2 / 3.0 - 8.0 * n3 / 5.0 - 227.0 * n4 / 45.0,
            56.0 * n3 / 15.0 - 136.0 * n4 / 35.0,
            4279.0 * n4 / 630.0,
        ];
        let e = 2.0 * n.sqrt() / (1.0 + n);
        let mut p = Self {
            lat0_deg,
            lon0_deg,
            northing0_m: 0.0,
            a_rect,
            e,
            alpha,
            beta,
            delta,
        };
        p.northing0_m = p.raw_forward(lat0_deg, lon0_deg).1;
        p
    }

    /// Latitude of the origin, degrees.
    pub fn lat0_deg(&self) -> f64 {
        self.lat0_deg
    }

    /// Longitude of the origin (central meridian), degrees.
    pub fn lon0_deg(&self) -> f64 {
        self.lon0_deg
    }

    fn raw_forward(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let phi = lat_deg.to_radians();
        let lam = (lon_deg - self.lon0_deg).to_radians();
        let s = phi.sin();
        let t = (s.atanh() - self.e * (self.e * s).atanh()).sinh();
        let xi_p = t.atan2(lam.cos());
        let eta_p = (lam.sin() / (1.0 + t * t).sqrt()).atanh();
        let (mut xi, mut eta) = (xi_p, eta_p);
        for (j, a) in self.alpha.iter().enumerate() {
            let k = 2.0 * (j + 1) as f64;
            xi += a * (k * xi_p).sin() * (k * eta_p).cosh();
            eta += a * (k * xi_p).cos() * (k * eta_p).sinh();
        }
        (self.a_rect * eta, self.a_rect * xi)
    }

    /// Geographic (degrees) to local metres (x east, y north).
    pub fn forward(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (x, y) = self.raw_forward(lat_deg, lon_deg);
        (x, y - self.northing0_m)
    }

    /// Local metres to geographic degrees `(lat, lon)`.
    pub fn inverse(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        let xi = (y_m + self.northing0_m) / self.a_rect;
        let eta = x_m / self.a_rect;
        let (mut xi_p, mut eta_p) = (xi, eta);
        for (j, b) in self.beta.iter().enumerate() {
            let k = 2.0 * (j + 1) as f64;
            xi_p -= b * (k * xi).sin() * (k * eta).cosh();
            eta_p -= b * (k * xi).cos() * (k * eta).sinh();
        }
        let chi = (xi_p.sin() / eta_p.cosh()).asin();
        let mut phi = chi;
        for (j, d) in self.delta.iter().enumerate() {
            phi += d * (2.0 * (j + 1) as f64 * chi).sin();
        }
        let lam = eta_p.sinh().atan2(xi_p.cos());
        (phi.to_degrees(), self.lon0_deg + lam.to_degrees())
    }

    /// The PROJ string of this projection.
    pub fn proj_string(&self) -> String {
        format!(
            "+proj=tmerc +lat_0={} +lon_0={} +k=1 +x_0=0 +y_0=0 +ellps=WGS84",
            self.lat0_deg, self.lon0_deg
        )
    }
}

/// A regular latitude/longitude grid of elevations, ascending in both axes.
#[derive(Debug, Clone)]
pub struct GeographicGrid {
    /// Longitudes of the columns, degrees east, ascending and uniform.
    pub lon_deg: Vec<f64>,
    /// Latitudes of the rows, degrees north, ascending and uniform.
    pub lat_deg: Vec<f64>,
    /// The grid in degrees as a [`Grid`] (x = longitude, y = latitude), with its mask.
    pub degrees: Grid,
}

/// Project a geographic grid onto a regular local-metre grid (see the module docs). The
/// returned grid's `crs.projection_note` says exactly what was done.
pub fn project_geographic(g: &GeographicGrid, source_name: &str) -> Result<Grid, String> {
    let (nlon, nlat) = (g.lon_deg.len(), g.lat_deg.len());
    if nlon < 2 || nlat < 2 {
        return Err("a geographic grid needs at least 2 longitudes and 2 latitudes".into());
    }
    let (lon_a, lon_b) = (g.lon_deg[0], g.lon_deg[nlon - 1]);
    let (lat_a, lat_b) = (g.lat_deg[0], g.lat_deg[nlat - 1]);
    if !(-90.0..=90.0).contains(&lat_a) || !(-90.0..=90.0).contains(&lat_b) {
        return Err(format!(
            "latitudes {lat_a}..{lat_b} are outside -90..90 degrees"
        ));
    }
    if lon_b - lon_a > 20.0 || lat_b - lat_a > 20.0 {
        return Err(format!(
            "the grid spans {:.3} degrees of longitude by {:.3} of latitude; local projection is \
             limited to 20 degrees (project it yourself for larger areas)",
            lon_b - lon_a,
            lat_b - lat_a
        ));
    }
    let lat0 = 0.5 * (lat_a + lat_b);
    let lon0 = 0.5 * (lon_a + lon_b);
    let tm = TransverseMercator::new(lat0, lon0);
    let dlon = g.degrees.dx_m;
    let dlat = g.degrees.dy_m;
    // Node spacing of the source grid at its centre.
    let dx = tm.forward(lat0, lon0 + dlon).0;
    let dy = tm.forward(lat0 + dlat, lon0).1;
    // The largest axis-aligned rectangle inside the projected footprint.
    let mut xmin = f64::NEG_INFINITY;
    let mut xmax = f64::INFINITY;
    let mut ymin = f64::NEG_INFINITY;
    let mut ymax = f64::INFINITY;
    for &lat in &g.lat_deg {
        xmin = xmin.max(tm.forward(lat, lon_a).0);
        xmax = xmax.min(tm.forward(lat, lon_b).0);
    }
    for &lon in &g.lon_deg {
        ymin = ymin.max(tm.forward(lat_a, lon).1);
        ymax = ymax.min(tm.forward(lat_b, lon).1);
    }
    if !(dx > 0.0 && dy > 0.0 && xmax > xmin && ymax > ymin) {
        return Err("the projected footprint is empty".into());
    }
    let nx = ((xmax - xmin) / dx + 1e-9).floor() as usize + 1;
    let ny = ((ymax - ymin) / dy + 1e-9).floor() as usize + 1;
    // Centre the metre grid in the footprint.
    let x0 = xmin + 0.5 * ((xmax - xmin) - (nx - 1) as f64 * dx);
    let y0 = ymin + 0.5 * ((ymax - ymin) - (ny - 1) as f64 * dy);
    let note = format!(
        "{source_name}: geographic latitude/longitude grid ({nlon} x {nlat} nodes, \
         {dlon:.7} deg x {dlat:.7} deg) projected to local metres with a transverse Mercator \
         projection on the WGS84 ellipsoid about the grid centre (lat {lat0:.6}, lon {lon0:.6}; \
         scale 1; x east, y north, origin at the centre; PROJ: {}), then resampled by bilinear \
         interpolation onto a regular {nx} x {ny} grid of {dx:.3} m x {dy:.3} m inside the \
         projected footprint",
        tm.proj_string()
    );
    let crs = CoordinateSystem {
        name: format!("local transverse Mercator about lat {lat0:.6}, lon {lon0:.6} (WGS84), m"),
        projection_note: Some(note),
    };
    let spec = GridSpec {
        x0_m: x0,
        y0_m: y0,
        dx_m: dx,
        dy_m: dy,
        nx,
        ny,
    };
    Ok(Grid::from_fn(spec, crs, |x, y| {
        let (lat, lon) = tm.inverse(x, y);
        g.degrees.sample(lon, lat)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transverse_mercator_round_trips_and_matches_the_meridian_arc() {
        let tm = TransverseMercator::new(-37.2, 175.9);
        assert_eq!(tm.forward(-37.2, 175.9), (0.0, 0.0));
        for &(lat, lon) in &[(-37.25, 175.85), (-37.1, 176.0), (-36.9, 175.6)] {
            let (x, y) = tm.forward(lat, lon);
            let (la, lo) = tm.inverse(x, y);
            // 1e-9 degree is 0.1 mm.
            assert!(
                (la - lat).abs() < 1e-9 && (lo - lon).abs() < 1e-9,
                "{la} {lo}"
            );
        }
        // On the central meridian y is the meridian arc from lat0: integrate
        // M(phi) = a (1 - e^2) / (1 - e^2 sin^2 phi)^(3/2) with Simpson's rule (independent of
        // the series). 1e-4 m is far below any grid spacing.
        let f = 1.0 / WGS84_INV_F;
        let e2 = f * (2.0 - f);
        let m = |p: f64| WGS84_A_M * (1.0 - e2) / (1.0 - e2 * p.sin().powi(2)).powf(1.5);
        let (p0, p1) = ((-37.2f64).to_radians(), (-36.7f64).to_radians());
        let n = 1000;
        let h = (p1 - p0) / n as f64;
        let mut s = m(p0) + m(p1);
        for k in 1..n {
            s += m(p0 + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let arc = s * h / 3.0;
        let (x, y) = tm.forward(-36.7, 175.9);
        assert!(x.abs() < 1e-9);
        assert!((y - arc).abs() < 1e-4, "{y} vs {arc}");
    }
}
