//! The regular bathymetry grid: node-registered elevations with a no-data mask.

use ndarray::Array2;

use super::BathymetryError;

/// The coordinate system a grid's x and y are in.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateSystem {
    /// A name for the projected system, e.g. "local metres (synthetic site)" or an EPSG code.
    pub name: String,
    /// How the coordinates were derived when they are not the file's own, e.g. "local
    /// equirectangular projection about lat 37.2 S, lon 175.9 E (WGS84 mean radius)". `None` when
    /// the coordinates are the file's own projected metres.
    pub projection_note: Option<String>,
}

impl Default for CoordinateSystem {
    fn default() -> Self {
        Self {
            name: "local projected metres".into(),
            projection_note: None,
        }
    }
}

/// An axis-aligned rectangle in grid coordinates, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// West edge, m.
    pub xmin_m: f64,
    /// South edge, m.
    pub ymin_m: f64,
    /// East edge, m.
    pub xmax_m: f64,
    /// North edge, m.
    pub ymax_m: f64,
}

impl Bounds {
    /// Validated bounds: finite and with `xmin < xmax`, `ymin < ymax`.
    pub fn try_new(
        xmin_m: f64,
        ymin_m: f64,
        xmax_m: f64,
        ymax_m: f64,
    ) -> Result<Self, BathymetryError> {
        if ![xmin_m, ymin_m, xmax_m, ymax_m]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(BathymetryError::invalid(
                "--bounds",
                "all four values must be finite numbers",
            ));
        }
        if xmin_m >= xmax_m || ymin_m >= ymax_m {
            return Err(BathymetryError::invalid(
                "--bounds",
                format!(
                    "empty or inverted bounds XMIN,YMIN,XMAX,YMAX = {xmin_m},{ymin_m},{xmax_m},{ymax_m}: need XMIN < XMAX and YMIN < YMAX"
                ),
            ));
        }
        Ok(Self {
            xmin_m,
            ymin_m,
            xmax_m,
            ymax_m,
        })
    }

    /// Parse `XMIN,YMIN,XMAX,YMAX`.
    pub fn parse(s: &str) -> Result<Self, BathymetryError> {
        let v: Vec<&str> = s.split(',').map(str::trim).collect();
        if v.len() != 4 {
            return Err(BathymetryError::invalid(
                "--bounds",
                format!("expected XMIN,YMIN,XMAX,YMAX (four numbers), got {s:?}"),
            ));
        }
        let mut n = [0.0; 4];
        for (k, t) in v.iter().enumerate() {
            n[k] = t.parse::<f64>().map_err(|_| {
                BathymetryError::invalid("--bounds", format!("{t:?} is not a number (in {s:?})"))
            })?;
        }
        Self::try_new(n[0], n[1], n[2], n[3])
    }
}

/// The geometry of a regular grid: node `(j, i)` is at `(x0 + i dx, y0 + j dy)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// x of column 0, m.
    pub x0_m: f64,
    /// y of row 0, m.
    pub y0_m: f64,
    /// Column spacing, m (> 0).
    pub dx_m: f64,
    /// Row spacing, m (> 0).
    pub dy_m: f64,
    /// Number of columns.
    pub nx: usize,
    /// Number of rows.
    pub ny: usize,
}

/// A regular, node-registered grid of elevations.
///
/// Node `(j, i)` (row `j`, column `i`) is at `x = x0_m + i dx_m`, `y = y0_m + j dy_m`; rows run
/// south to north (ascending y) and columns west to east whatever the order in the file a grid
/// was read from. Elevations are metres, positive up, relative to the datum (MHW for the default
/// site). `valid[(j, i)]` is false at no-data nodes, whose `elevation_m` value is meaningless
/// (kept at 0) and never used.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// x of column 0, m.
    pub x0_m: f64,
    /// y of row 0, m.
    pub y0_m: f64,
    /// Column spacing, m (> 0).
    pub dx_m: f64,
    /// Row spacing, m (> 0).
    pub dy_m: f64,
    /// Elevations, shape (ny, nx), m positive up.
    pub elevation_m: Array2<f64>,
    /// Data mask, shape (ny, nx): true where the node has data.
    pub valid: Array2<bool>,
    /// The coordinate system of x and y.
    pub crs: CoordinateSystem,
}

impl Grid {
    /// A grid of no-data nodes with the given geometry.
    ///
    /// # Panics
    /// If the spacing is not finite and positive or a dimension is zero (a contract violation;
    /// file readers validate before calling this).
    #[track_caller]
    pub fn nodata(spec: GridSpec, crs: CoordinateSystem) -> Self {
        let GridSpec {
            x0_m,
            y0_m,
            dx_m,
            dy_m,
            nx,
            ny,
        } = spec;
        assert!(
            dx_m.is_finite() && dx_m > 0.0 && dy_m.is_finite() && dy_m > 0.0,
            "grid spacing must be positive"
        );
        assert!(nx > 0 && ny > 0, "grid must have at least one node");
        Self {
            x0_m,
            y0_m,
            dx_m,
            dy_m,
            elevation_m: Array2::zeros((ny, nx)),
            valid: Array2::from_elem((ny, nx), false),
            crs,
        }
    }

    /// A grid filled from `f(x, y)`; nodes where `f` returns `None` or a non-finite value are no-data.
    #[track_caller]
    pub fn from_fn(
        spec: GridSpec,
        crs: CoordinateSystem,
        mut f: impl FnMut(f64, f64) -> Option<f64>,
    ) -> Self {
        let mut g = Self::nodata(spec, crs);
        for j in 0..spec.ny {
            for i in 0..spec.nx {
                let (x, y) = (g.x(i), g.y(j));
                g.set(j, i, f(x, y));
            }
        }
        g
    }

    /// The grid's geometry.
    pub fn spec(&self) -> GridSpec {
        GridSpec {
            x0_m: self.x0_m,
            y0_m: self.y0_m,
            dx_m: self.dx_m,
            dy_m: self.dy_m,
            nx: self.nx(),
            ny: self.ny(),
        }
    }

    /// Number of columns.
    pub fn nx(&self) -> usize {
        self.elevation_m.ncols()
    }

    /// Number of rows.
    pub fn ny(&self) -> usize {
        self.elevation_m.nrows()
    }

    /// x of column `i`, m.
    pub fn x(&self, i: usize) -> f64 {
        self.x0_m + i as f64 * self.dx_m
    }

    /// y of row `j`, m.
    pub fn y(&self, j: usize) -> f64 {
        self.y0_m + j as f64 * self.dy_m
    }

    /// The grid's extent (node positions, not cell edges).
    pub fn bounds(&self) -> Bounds {
        Bounds {
            xmin_m: self.x0_m,
            ymin_m: self.y0_m,
            xmax_m: self.x(self.nx() - 1),
            ymax_m: self.y(self.ny() - 1),
        }
    }

    /// Elevation at node `(j, i)`, `None` on no-data or outside.
    pub fn get(&self, j: usize, i: usize) -> Option<f64> {
        match self.valid.get((j, i)) {
            Some(true) => Some(self.elevation_m[(j, i)]),
            _ => None,
        }
    }

    /// Set node `(j, i)`; a non-finite value marks it no-data.
    pub fn set(&mut self, j: usize, i: usize, z_m: Option<f64>) {
        match z_m.filter(|z| z.is_finite()) {
            Some(z) => {
                self.elevation_m[(j, i)] = z;
                self.valid[(j, i)] = true;
            }
            None => {
                self.elevation_m[(j, i)] = 0.0;
                self.valid[(j, i)] = false;
            }
        }
    }

    /// Number of no-data nodes.
    pub fn nodata_count(&self) -> usize {
        self.valid.iter().filter(|v| !**v).count()
    }

    /// Fractional column and row of a point, and the lower-left node of its cell, or `None`
    /// outside the grid. A point on the last row or column uses the cell before it.
    fn locate(&self, x_m: f64, y_m: f64) -> Option<(usize, usize, f64, f64)> {
        if !x_m.is_finite() || !y_m.is_finite() {
            return None;
        }
        let fi = (x_m - self.x0_m) / self.dx_m;
        let fj = (y_m - self.y0_m) / self.dy_m;
        let (nx, ny) = (self.nx() as f64, self.ny() as f64);
        // Tolerate round-off at the edges.
        let eps = 1e-9;
        if fi < -eps || fj < -eps || fi > nx - 1.0 + eps || fj > ny - 1.0 + eps {
            return None;
        }
        let fi = fi.clamp(0.0, nx - 1.0);
        let fj = fj.clamp(0.0, ny - 1.0);
        let i0 = (fi.floor() as usize).min(self.nx().saturating_sub(2));
        let j0 = (fj.floor() as usize).min(self.ny().saturating_sub(2));
        Some((i0, j0, fi - i0 as f64, fj - j0 as f64))
    }

    /// Bilinear elevation at `(x, y)`, m.
    ///
    /// `None` outside the grid or when a node that carries weight is no-data (a node whose
    /// bilinear weight is exactly zero is not needed, so points on a valid edge or node next to
    /// no-data still sample).
    pub fn sample(&self, x_m: f64, y_m: f64) -> Option<f64> {
        let (i0, j0, tx, ty) = self.locate(x_m, y_m)?;
        let mut z = 0.0;
        for (dj, wy) in [(0usize, 1.0 - ty), (1, ty)] {
            for (di, wx) in [(0usize, 1.0 - tx), (1, tx)] {
                let w = wx * wy;
                if w == 0.0 {
                    continue;
                }
                let (j, i) = (j0 + dj, i0 + di);
                if j >= self.ny() || i >= self.nx() {
                    // single-row or single-column grid: zero weight by construction
                    continue;
                }
                z += w * self.get(j, i)?;
            }
        }
        Some(z)
    }

    /// Gradient (dz/dx, dz/dy) of the bilinear surface at `(x, y)`, dimensionless.
    /// `None` outside the grid or when any of the cell's four nodes is no-data.
    pub fn gradient(&self, x_m: f64, y_m: f64) -> Option<(f64, f64)> {
        if self.nx() < 2 || self.ny() < 2 {
            return None;
        }
        let (i0, j0, tx, ty) = self.locate(x_m, y_m)?;
        let z00 = self.get(j0, i0)?;
        let z10 = self.get(j0, i0 + 1)?;
        let z01 = self.get(j0 + 1, i0)?;
        let z11 = self.get(j0 + 1, i0 + 1)?;
        let dzdx = ((z10 - z00) * (1.0 - ty) + (z11 - z01) * ty) / self.dx_m;
        let dzdy = ((z01 - z00) * (1.0 - tx) + (z11 - z10) * tx) / self.dy_m;
        Some((dzdx, dzdy))
    }

    /// Bed slope magnitude |grad z| at `(x, y)` (dimensionless, rise over run).
    pub fn slope(&self, x_m: f64, y_m: f64) -> Option<f64> {
        self.gradient(x_m, y_m).map(|(gx, gy)| gx.hypot(gy))
    }

    /// The nodes inside `bounds` (inclusive) as a new grid.
    pub fn crop(&self, bounds: &Bounds) -> Result<Grid, BathymetryError> {
        let b = self.bounds();
        let i0 = ((bounds.xmin_m - self.x0_m) / self.dx_m - 1e-9)
            .ceil()
            .max(0.0) as usize;
        let j0 = ((bounds.ymin_m - self.y0_m) / self.dy_m - 1e-9)
            .ceil()
            .max(0.0) as usize;
        let i1f = ((bounds.xmax_m - self.x0_m) / self.dx_m + 1e-9).floor();
        let j1f = ((bounds.ymax_m - self.y0_m) / self.dy_m + 1e-9).floor();
        if i1f < 0.0 || j1f < 0.0 {
            return Err(BathymetryError::invalid(
                "bounds",
                format!("crop {bounds:?} does not overlap the grid extent {b:?}"),
            ));
        }
        let i1 = (i1f as usize).min(self.nx() - 1);
        let j1 = (j1f as usize).min(self.ny() - 1);
        if i0 > i1 || j0 > j1 {
            return Err(BathymetryError::invalid(
                "bounds",
                format!("crop {bounds:?} holds no grid node of extent {b:?}"),
            ));
        }
        let s = ndarray::s![j0..=j1, i0..=i1];
        Ok(Grid {
            x0_m: self.x(i0),
            y0_m: self.y(j0),
            dx_m: self.dx_m,
            dy_m: self.dy_m,
            elevation_m: self.elevation_m.slice(s).to_owned(),
            valid: self.valid.slice(s).to_owned(),
            crs: self.crs.clone(),
        })
    }

    /// Water depth at node `(j, i)` for a water level (m above datum): `level - z`, `None` on
    /// no-data. Negative on dry land.
    pub fn depth(&self, j: usize, i: usize, water_level_m: f64) -> Option<f64> {
        self.get(j, i).map(|z| water_level_m - z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane() -> Grid {
        // z = 0.5 x - 0.25 y + 1 on a 5 x 4 grid with dx = 2, dy = 3.
        let spec = GridSpec {
            x0_m: 10.0,
            y0_m: 20.0,
            dx_m: 2.0,
            dy_m: 3.0,
            nx: 5,
            ny: 4,
        };
        Grid::from_fn(spec, CoordinateSystem::default(), |x, y| {
            Some(0.5 * x - 0.25 * y + 1.0)
        })
    }

    #[test]
    fn bilinear_is_exact_on_a_plane() {
        let g = plane();
        for &(x, y) in &[(10.0, 20.0), (11.3, 24.7), (18.0, 29.0), (17.99, 28.5)] {
            let z = g.sample(x, y).unwrap();
            assert!(
                (z - (0.5 * x - 0.25 * y + 1.0)).abs() < 1e-12,
                "{x},{y}: {z}"
            );
        }
        assert_eq!(g.sample(9.99, 21.0), None);
        assert_eq!(g.sample(18.01, 21.0), None);
        let (gx, gy) = g.gradient(13.0, 22.0).unwrap();
        assert!((gx - 0.5).abs() < 1e-12 && (gy + 0.25).abs() < 1e-12);
        assert!((g.slope(13.0, 22.0).unwrap() - 0.5f64.hypot(0.25)).abs() < 1e-12);
    }

    #[test]
    fn nodata_is_never_interpolated() {
        let mut g = plane();
        g.set(1, 1, None);
        assert_eq!(g.sample(12.5, 24.0), None);
        assert_eq!(g.gradient(12.5, 24.0), None);
        // Exactly on a valid node next to the hole: zero weight on the hole.
        assert!(g.sample(10.0, 23.0).is_some());
        assert_eq!(g.nodata_count(), 1);
    }

    #[test]
    fn crop_keeps_inner_nodes() {
        let g = plane();
        let c = g
            .crop(&Bounds::try_new(11.0, 20.0, 16.0, 26.0).unwrap())
            .unwrap();
        assert_eq!((c.nx(), c.ny()), (3, 3));
        assert_eq!((c.x0_m, c.y0_m), (12.0, 20.0));
        assert_eq!(c.get(0, 0), g.get(0, 1));
        assert!(
            g.crop(&Bounds::try_new(100.0, 100.0, 200.0, 200.0).unwrap())
                .is_err()
        );
        assert!(Bounds::parse("1,2,0,3").is_err());
        assert!(Bounds::parse("1,2,3").is_err());
        assert!(Bounds::parse("1,2,x,3").is_err());
    }
}
