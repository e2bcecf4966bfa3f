//! The free surface as the 0.5 contour of a smoothed colour field (marching squares).
//!
//! Each fluid particle carries its area `dp^2`; the colour field on a fine grid is the kernel sum
//! `c(x) = sum_j dp^2 W(|x - x_j|, h_c)` with the Wendland C2 kernel
//! (`W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1)`, `q = r/h`, support `2h`; REFERENCES.md 5.1).
//! `c` is about 1 inside the fluid and 0 outside; on a flat surface of a regular lattice the
//! half level lies half a spacing above the top row of particles, which is where the fluid
//! the particles stand for ends. The `c = 1/2` contour (marching squares, `contour` crate, with
//! linear interpolation along cell edges) gives closed rings: the outline of each water body
//! and, inside it, the outline of each enclosed air pocket, so overturned lips and closed
//! barrels appear as they are. Vertices closer than `wall_clearance_dp * dp` to a boundary
//! particle lie against the bed or a wall and are not free surface; the free parts of each
//! ring are the free-surface polylines.
//!
//! The grid's nodes lie on whole multiples of its cell from x = z = 0, not at an offset from
//! the particles, so a frame clipped to a window (the crest window of [`super::run`]'s callers)
//! gives the whole frame's field at every node farther than the kernel's support from the cut.

use contour::ContourBuilder;
use geo::{Area, LineString};
use serde::{Deserialize, Serialize};

use super::SurfaceError;

/// Settings of the free-surface extraction. `Default` gives the documented defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceParams {
    /// Smoothing length of the colour kernel in particle spacings, `h_c / dp`. Default 1.3.
    pub smoothing_dp: f64,
    /// Grid spacing of the colour field in particle spacings. Default 1/3.
    pub cell_dp: f64,
    /// Contour level of the colour field. Default 0.5.
    pub level: f64,
    /// A contour vertex nearer than this many spacings to a boundary particle lies against a
    /// wall or the bed, not on the free surface. Default 1.5.
    pub wall_clearance_dp: f64,
    /// Shortest overhang (horizontal extent of the overturned part) that counts as an
    /// overturning, in particle spacings. Default 3.
    pub min_lip_dp: f64,
    /// Smallest enclosed air pocket (in dp^2) that counts as a closed barrel; smaller closed
    /// rings of air, and water drops smaller than `min_lip_dp^2` dp^2, are ignored. Default 4.
    pub min_pocket_dp2: f64,
    /// Bin width of the study's method (highest particle per bin), m. Default 0.1.
    pub bin_m: f64,
}

impl Default for SurfaceParams {
    fn default() -> Self {
        Self {
            smoothing_dp: 1.3,
            cell_dp: 1.0 / 3.0,
            level: 0.5,
            wall_clearance_dp: 1.5,
            min_lip_dp: 3.0,
            min_pocket_dp2: 4.0,
            bin_m: 0.1,
        }
    }
}

impl SurfaceParams {
    fn validate(&self) -> Result<(), SurfaceError> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SurfaceError::InvalidInput {
                    field: name.into(),
                    message: format!("expected a positive number, got {v}"),
                })
            }
        };
        pos("smoothing_dp", self.smoothing_dp)?;
        pos("cell_dp", self.cell_dp)?;
        pos("level", self.level)?;
        pos("wall_clearance_dp", self.wall_clearance_dp)?;
        pos("min_lip_dp", self.min_lip_dp)?;
        pos("min_pocket_dp2", self.min_pocket_dp2)?;
        pos("bin_m", self.bin_m)
    }
}

/// One closed contour ring of the colour field.
#[derive(Debug, Clone, PartialEq)]
pub struct Ring {
    /// The closed ring (first vertex repeated last), m.
    pub line: LineString<f64>,
    /// `true` for the outline of an air pocket inside water, `false` for a water body's outline.
    pub hole: bool,
    /// Enclosed area, m^2 (positive).
    pub area_m2: f64,
    /// Per vertex of `line`: `true` where it is free surface (away from boundaries).
    pub free: Vec<bool>,
}

/// A free-surface polyline: a free part of a ring, or a whole ring that touches no boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceLine {
    /// Vertices `(x, z)`, m (a closed line repeats its first vertex last).
    pub points: Vec<[f64; 2]>,
    /// Whether the line is a whole closed ring.
    pub closed: bool,
    /// Whether it bounds an air pocket (water outside it).
    pub hole: bool,
    /// Area enclosed by the ring it came from, m^2.
    pub ring_area_m2: f64,
}

/// The free surface of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSurface {
    /// Every contour ring (water bodies and air pockets), including parts on boundaries.
    pub rings: Vec<Ring>,
    /// The free-surface polylines.
    pub lines: Vec<SurfaceLine>,
    /// Particle spacing of the frame, m.
    pub dp_m: f64,
}

/// Wendland C2 kernel in 2D (REFERENCES.md 5.1), support `2h`.
#[inline]
fn wendland(r: f64, h: f64) -> f64 {
    let q = r / h;
    if q >= 2.0 {
        0.0
    } else {
        let t = 1.0 - 0.5 * q;
        7.0 / (4.0 * std::f64::consts::PI * h * h) * t * t * t * t * (2.0 * q + 1.0)
    }
}

/// A colour field on a regular grid.
#[derive(Debug, Clone)]
pub struct ColourField {
    /// x of column 0, m.
    pub x0_m: f64,
    /// z of row 0, m.
    pub z0_m: f64,
    /// Grid spacing, m.
    pub cell_m: f64,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub nz: usize,
    /// Values, row-major (`values[i + j nx]` at `(x0 + i cell, z0 + j cell)`).
    pub values: Vec<f64>,
}

/// The colour field of fluid particles of spacing `dp_m` (serial scatter, so the result is the
/// same bit for bit on every run).
pub fn colour_field(
    fluid: &[[f64; 2]],
    dp_m: f64,
    params: &SurfaceParams,
) -> Result<ColourField, SurfaceError> {
    params.validate()?;
    if !(dp_m.is_finite() && dp_m > 0.0) {
        return Err(SurfaceError::InvalidInput {
            field: "dp_m".into(),
            message: format!("expected a positive particle spacing, got {dp_m}"),
        });
    }
    if fluid.is_empty() {
        return Err(SurfaceError::InvalidInput {
            field: "particles".into(),
            message: "the frame has no fluid particles".into(),
        });
    }
    let h = params.smoothing_dp * dp_m;
    let support = 2.0 * h;
    let cell = params.cell_dp * dp_m;
    let (mut xmin, mut xmax, mut zmin, mut zmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in fluid {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(SurfaceError::InvalidInput {
                field: "particles".into(),
                message: format!("non-finite particle position {p:?}"),
            });
        }
        xmin = xmin.min(p[0]);
        xmax = xmax.max(p[0]);
        zmin = zmin.min(p[1]);
        zmax = zmax.max(p[1]);
    }
    let pad = support + 2.0 * cell;
    // Nodes on whole multiples of the cell from x = z = 0, so that the same particles give
    // the same field wherever the frame is clipped (the crest window of `surface::run`).
    let x0 = ((xmin - pad) / cell).floor() * cell;
    let z0 = ((zmin - pad) / cell).floor() * cell;
    let nx = ((xmax + pad - x0) / cell).ceil() as usize + 1;
    let nz = ((zmax + pad - z0) / cell).ceil() as usize + 1;
    if nx.saturating_mul(nz) > 400_000_000 {
        return Err(SurfaceError::InvalidInput {
            field: "particles".into(),
            message: format!(
                "the colour grid would have {nx} x {nz} nodes; the particles spread too far for dp_m = {dp_m}"
            ),
        });
    }
    let mut values = vec![0.0; nx * nz];
    let area = dp_m * dp_m;
    let reach = (support / cell).ceil() as isize;
    for p in fluid {
        let ci = ((p[0] - x0) / cell).round() as isize;
        let cj = ((p[1] - z0) / cell).round() as isize;
        for j in (cj - reach).max(0)..=(cj + reach).min(nz as isize - 1) {
            let dz = z0 + j as f64 * cell - p[1];
            if dz.abs() >= support {
                continue;
            }
            let row = j as usize * nx;
            for i in (ci - reach).max(0)..=(ci + reach).min(nx as isize - 1) {
                let dx = x0 + i as f64 * cell - p[0];
                let r2 = dx * dx + dz * dz;
                if r2 < support * support {
                    values[row + i as usize] += area * wendland(r2.sqrt(), h);
                }
            }
        }
    }
    Ok(ColourField {
        x0_m: x0,
        z0_m: z0,
        cell_m: cell,
        nx,
        nz,
        values,
    })
}

/// Cells of a uniform hash grid, for "is any boundary particle within r" queries.
struct CellList {
    r: f64,
    cells: std::collections::HashMap<(i64, i64), Vec<[f64; 2]>>,
}

impl CellList {
    fn new(points: &[[f64; 2]], r: f64) -> Self {
        let mut cells: std::collections::HashMap<(i64, i64), Vec<[f64; 2]>> =
            std::collections::HashMap::new();
        for p in points {
            cells
                .entry(((p[0] / r).floor() as i64, (p[1] / r).floor() as i64))
                .or_default()
                .push(*p);
        }
        Self { r, cells }
    }

    fn any_within(&self, p: [f64; 2]) -> bool {
        let (ci, cj) = (
            (p[0] / self.r).floor() as i64,
            (p[1] / self.r).floor() as i64,
        );
        let r2 = self.r * self.r;
        for di in -1..=1 {
            for dj in -1..=1 {
                if let Some(v) = self.cells.get(&(ci + di, cj + dj))
                    && v.iter()
                        .any(|q| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < r2)
                {
                    return true;
                }
            }
        }
        false
    }
}

/// Extract the free surface of fluid particles (spacing `dp_m`); `boundary` are the wall and
/// bed particles (may be empty).
pub fn extract_surface(
    fluid: &[[f64; 2]],
    boundary: &[[f64; 2]],
    dp_m: f64,
    params: &SurfaceParams,
) -> Result<FreeSurface, SurfaceError> {
    let field = colour_field(fluid, dp_m, params)?;
    let rings = contour_rings(&field, params.level)?;
    let walls = CellList::new(boundary, params.wall_clearance_dp * dp_m);
    let mut out_rings = Vec::with_capacity(rings.len());
    let mut lines = Vec::new();
    for (line, hole) in rings {
        let area_m2 = line_area(&line);
        let free: Vec<bool> = line
            .0
            .iter()
            .map(|c| boundary.is_empty() || !walls.any_within([c.x, c.y]))
            .collect();
        split_free(&line, &free, hole, area_m2, &mut lines);
        out_rings.push(Ring {
            line,
            hole,
            area_m2,
            free,
        });
    }
    Ok(FreeSurface {
        rings: out_rings,
        lines,
        dp_m,
    })
}

fn line_area(line: &LineString<f64>) -> f64 {
    geo::Polygon::new(line.clone(), vec![]).unsigned_area()
}

/// The closed rings of the `level` contour: `(ring, is_hole)`.
pub fn contour_rings(
    field: &ColourField,
    level: f64,
) -> Result<Vec<(LineString<f64>, bool)>, SurfaceError> {
    let builder = ContourBuilder::new(field.nx, field.nz, true)
        .x_origin(field.x0_m)
        .y_origin(field.z0_m)
        .x_step(field.cell_m)
        .y_step(field.cell_m);
    let contours =
        builder
            .contours(&field.values, &[level])
            .map_err(|e| SurfaceError::Contour {
                message: format!("{e:?}"),
            })?;
    let mut out = Vec::new();
    for c in contours {
        for poly in c.geometry().0.iter() {
            out.push((poly.exterior().clone(), false));
            for hole in poly.interiors() {
                out.push((hole.clone(), true));
            }
        }
    }
    // The contour crate's rings are placed at grid coordinates offset by half a cell
    // (d3-contour's pixel convention); shift them onto the node positions.
    for (ring, _) in &mut out {
        for c in ring.0.iter_mut() {
            c.x -= 0.5 * field.cell_m;
            c.y -= 0.5 * field.cell_m;
        }
    }
    Ok(out)
}

/// Split a ring into its free runs (cyclically), pushing lines of at least two vertices.
fn split_free(
    line: &LineString<f64>,
    free: &[bool],
    hole: bool,
    area: f64,
    out: &mut Vec<SurfaceLine>,
) {
    let pts: Vec<[f64; 2]> = line.0.iter().map(|c| [c.x, c.y]).collect();
    // Closed ring: last == first; work on the distinct vertices.
    let n = if pts.len() > 1 && pts[0] == pts[pts.len() - 1] {
        pts.len() - 1
    } else {
        pts.len()
    };
    if n < 2 {
        return;
    }
    if free[..n].iter().all(|f| *f) {
        let mut p = pts[..n].to_vec();
        p.push(pts[0]);
        out.push(SurfaceLine {
            points: p,
            closed: true,
            hole,
            ring_area_m2: area,
        });
        return;
    }
    // Start just after a non-free vertex so no run wraps around the start.
    let start = (0..n).find(|&i| !free[i]).unwrap_or(0);
    let mut run: Vec<[f64; 2]> = Vec::new();
    for k in 1..=n {
        let i = (start + k) % n;
        if free[i] {
            run.push(pts[i]);
        } else if !run.is_empty() {
            if run.len() >= 2 {
                out.push(SurfaceLine {
                    points: std::mem::take(&mut run),
                    closed: false,
                    hole,
                    ring_area_m2: area,
                });
            }
            run.clear();
        }
    }
    if run.len() >= 2 {
        out.push(SurfaceLine {
            points: run,
            closed: false,
            hole,
            ring_area_m2: area,
        });
    }
}

/// The study's method: the highest fluid particle in each bin of width `bin_m`, as
/// `(bin centre x, particle z)`, m, for the bins that hold particles. It cannot see an
/// overturned lip (one value per bin).
pub fn bin_surface(fluid: &[[f64; 2]], bin_m: f64) -> Vec<[f64; 2]> {
    if fluid.is_empty() || bin_m.is_nan() || bin_m <= 0.0 {
        return Vec::new();
    }
    let xmin = fluid.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let mut bins: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
    for p in fluid {
        let k = ((p[0] - xmin) / bin_m).floor() as i64;
        let e = bins.entry(k).or_insert(f64::NEG_INFINITY);
        *e = e.max(p[1]);
    }
    bins.into_iter()
        .map(|(k, z)| [xmin + (k as f64 + 0.5) * bin_m, z])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_rings_sit_on_node_coordinates() {
        // A linear field v = x (node value equals its x): the 0.5 level must be at x = 0.5
        // exactly with linear interpolation, once the half-cell convention is removed.
        let nx = 6;
        let nz = 5;
        let mut values = vec![0.0; nx * nz];
        for j in 1..nz - 1 {
            for i in 1..nx - 1 {
                values[i + j * nx] = 1.0;
            }
        }
        let field = ColourField {
            x0_m: 10.0,
            z0_m: -2.0,
            cell_m: 0.5,
            nx,
            nz,
            values,
        };
        let rings = contour_rings(&field, 0.5).unwrap();
        assert_eq!(rings.len(), 1);
        let xs: Vec<f64> = rings[0].0.0.iter().map(|c| c.x).collect();
        let zs: Vec<f64> = rings[0].0.0.iter().map(|c| c.y).collect();
        // Nodes with value 1 span columns 1..=4 (x 10.5..12.0), rows 1..=3 (z -1.5..-0.5);
        // the half level is half way to the zero nodes: x 10.25..12.25, z -1.75..-0.25.
        let (xmin, xmax) = (
            xs.iter().cloned().fold(f64::MAX, f64::min),
            xs.iter().cloned().fold(f64::MIN, f64::max),
        );
        let (zmin, zmax) = (
            zs.iter().cloned().fold(f64::MAX, f64::min),
            zs.iter().cloned().fold(f64::MIN, f64::max),
        );
        assert!(
            (xmin - 10.25).abs() < 1e-12 && (xmax - 12.25).abs() < 1e-12,
            "{xmin} {xmax}"
        );
        assert!(
            (zmin + 1.75).abs() < 1e-12 && (zmax + 0.25).abs() < 1e-12,
            "{zmin} {zmax}"
        );
    }

    #[test]
    fn bins_take_the_highest_particle() {
        let p = [[0.0, 1.0], [0.05, 2.0], [0.15, 0.5], [0.31, 3.0]];
        let b = bin_surface(&p, 0.1);
        let want = [[0.05, 2.0], [0.15, 0.5], [0.35, 3.0]];
        assert_eq!(b.len(), 3);
        for (g, w) in b.iter().zip(want) {
            assert!((g[0] - w[0]).abs() < 1e-12 && g[1] == w[1], "{b:?}");
        }
    }
}
