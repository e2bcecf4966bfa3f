//! Gridding scattered soundings onto a regular [`Grid`] (BRIEF section 2).
//!
//! Three interpolants, all on the same Delaunay triangulation of the soundings (spade):
//! - [`GriddingMethod::Linear`] (default): linear (barycentric) interpolation in the
//!   Delaunay triangle that holds the node;
//! - [`GriddingMethod::Natural`]: Sibson's natural-neighbour interpolation;
//! - [`GriddingMethod::Idw`]: inverse-distance weighting of the `k` nearest soundings
//!   (kiddo kd-tree), `w_i = 1 / d_i^p`.
//!
//! # Where there are no data
//!
//! The study's gridding package filled a 3-4 m deep channel with 0 m where soundings were
//! sparse (BRIEF section 2). Here a node gets a value only where the data support it, and the
//! rule is the same for every method (only the value at supported nodes depends on the method):
//! - a node outside the convex hull of the soundings is **outside**;
//! - a node inside a Delaunay triangle with an edge longer than `max_edge_m` is **sparse**:
//!   the triangle bridges a gap in the survey wider than the survey's own spacing allows.
//!   By default `max_edge_m = max_edge_factor * median Delaunay edge length` (factor 4). The
//!   median edge length is the survey's typical spacing: for a uniform scatter it is about the
//!   mean spacing, and for boat lines (soundings every few metres along lines tens of metres
//!   apart) each triangle has one short along-line edge and two long cross-line edges, so the
//!   median is the line spacing. Four spacings keeps every ordinary triangle and cuts
//!   triangles across holes of more than about four line spacings;
//! - unsupported nodes stay **no-data**, except that nodes within `extrapolate_m` of the
//!   nearest sounding are **extrapolated** by inverse-distance weighting of the nearest
//!   soundings (a weighted mean of data: it never invents values outside their range) and
//!   counted as such in [`GriddingReport::extrapolated_cells`]. `extrapolate_m` is 0 by
//!   default: nothing is extrapolated unless asked.
//!
//! Rows are computed in parallel with rayon; each node's value is a function of its position
//! and the (immutable) triangulation only, so results are bit-identical for any thread count.

use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use spade::{
    DelaunayTriangulation, HasPosition, HierarchyHintGenerator, Point2, PositionInTriangulation,
    Triangulation,
};

use super::{BathymetryError, Bounds, CoordinateSystem, Grid, GridSpec, Soundings};

/// The most nodes a gridded result may have (5e7 nodes: about 0.5 GB with its mask); larger
/// requests are refused as bad input before any work is done.
pub const MAX_GRID_NODES: usize = 50_000_000;

/// How values are interpolated at supported nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GriddingMethod {
    /// Linear interpolation on the Delaunay triangulation (default).
    #[default]
    Linear,
    /// Sibson natural-neighbour interpolation.
    Natural,
    /// Inverse-distance weighting of the nearest soundings.
    Idw,
}

impl GriddingMethod {
    /// The CLI name: `linear`, `natural` or `idw`.
    pub fn name(&self) -> &'static str {
        match self {
            GriddingMethod::Linear => "linear",
            GriddingMethod::Natural => "natural",
            GriddingMethod::Idw => "idw",
        }
    }
}

/// Parameters of [`grid_soundings`]. `Default` is the only source of defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridParams {
    /// Node spacing in x and y, m (default 10).
    pub cell_m: f64,
    /// Interpolant (default [`GriddingMethod::Linear`]).
    pub method: GriddingMethod,
    /// Grid extent; nodes at `xmin + i cell` up to `xmax` (and the same in y). Default `None`:
    /// the soundings' bounding box, with the first node on a multiple of `cell_m`.
    pub bounds: Option<Bounds>,
    /// Longest Delaunay edge a supported triangle may have, m. Default `None`:
    /// `max_edge_factor` times the median Delaunay edge length.
    pub max_edge_m: Option<f64>,
    /// Multiple of the median Delaunay edge length used when `max_edge_m` is `None`
    /// (default 4; see the module docs).
    pub max_edge_factor: f64,
    /// Unsupported nodes within this distance of the nearest sounding are extrapolated by IDW
    /// instead of being left no-data, m (default 0: no extrapolation).
    pub extrapolate_m: f64,
    /// IDW power `p` in `w = 1 / d^p` (default 2).
    pub idw_power: f64,
    /// Number of nearest soundings IDW uses (default 12).
    pub idw_neighbours: usize,
}

impl Default for GridParams {
    fn default() -> Self {
        Self {
            cell_m: 10.0,
            method: GriddingMethod::Linear,
            bounds: None,
            max_edge_m: None,
            max_edge_factor: 4.0,
            extrapolate_m: 0.0,
            idw_power: 2.0,
            idw_neighbours: 12,
        }
    }
}

impl GridParams {
    /// Check the parameters (not the soundings): errors name the field.
    pub fn validate(&self) -> Result<(), BathymetryError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.cell_m) {
            return Err(BathymetryError::invalid(
                "--cell",
                format!(
                    "cell size must be a positive number of metres, got {}",
                    self.cell_m
                ),
            ));
        }
        if let Some(m) = self.max_edge_m
            && !pos(m)
        {
            return Err(BathymetryError::invalid(
                "max_edge_m",
                format!("must be a positive number of metres, got {m}"),
            ));
        }
        if !pos(self.max_edge_factor) {
            return Err(BathymetryError::invalid(
                "max_edge_factor",
                format!("must be positive, got {}", self.max_edge_factor),
            ));
        }
        if !(self.extrapolate_m.is_finite() && self.extrapolate_m >= 0.0) {
            return Err(BathymetryError::invalid(
                "extrapolate_m",
                format!("must be a distance >= 0 m, got {}", self.extrapolate_m),
            ));
        }
        if !pos(self.idw_power) {
            return Err(BathymetryError::invalid(
                "idw_power",
                format!("must be positive, got {}", self.idw_power),
            ));
        }
        if self.idw_neighbours == 0 {
            return Err(BathymetryError::invalid(
                "idw_neighbours",
                "must be at least 1",
            ));
        }
        Ok(())
    }

    /// The grid geometry for soundings with bounding box `extent` (used when `bounds` is
    /// `None`). Fails on bad parameters or a grid of more than [`MAX_GRID_NODES`] nodes.
    pub fn grid_spec(&self, extent: &Bounds) -> Result<GridSpec, BathymetryError> {
        self.validate()?;
        let c = self.cell_m;
        let b = match self.bounds {
            Some(b) => b,
            None => {
                // First node on a multiple of the cell inside the extent (so grids of one
                // site line up), unless the extent holds no such multiple.
                let snap = |lo: f64, hi: f64| {
                    let s = (lo / c - 1e-9).ceil() * c;
                    if s <= hi { s } else { lo }
                };
                Bounds {
                    xmin_m: snap(extent.xmin_m, extent.xmax_m),
                    ymin_m: snap(extent.ymin_m, extent.ymax_m),
                    xmax_m: extent.xmax_m,
                    ymax_m: extent.ymax_m,
                }
            }
        };
        let count = |lo: f64, hi: f64| ((hi - lo) / c + 1e-9).floor() + 1.0;
        let (nxf, nyf) = (count(b.xmin_m, b.xmax_m), count(b.ymin_m, b.ymax_m));
        if !(nxf >= 1.0 && nyf >= 1.0) || nxf * nyf > MAX_GRID_NODES as f64 {
            return Err(BathymetryError::invalid(
                "--cell",
                format!(
                    "a {c} m cell over {:?} gives {nxf} x {nyf} nodes; at most {MAX_GRID_NODES} are allowed: use a larger --cell or smaller --bounds",
                    b
                ),
            ));
        }
        Ok(GridSpec {
            x0_m: b.xmin_m,
            y0_m: b.ymin_m,
            dx_m: c,
            dy_m: c,
            nx: nxf as usize,
            ny: nyf as usize,
        })
    }
}

/// What gridding did, node by node ("cells" are grid nodes).
#[derive(Debug, Clone, PartialEq)]
pub struct GriddingReport {
    /// Number of columns.
    pub nx: usize,
    /// Number of rows.
    pub ny: usize,
    /// Node spacing, m.
    pub cell_m: f64,
    /// The interpolant used.
    pub method: GriddingMethod,
    /// Distinct soundings used.
    pub soundings: usize,
    /// Nodes interpolated inside supported triangles.
    pub interpolated_cells: usize,
    /// Unsupported nodes filled by extrapolation (within `extrapolate_m` of a sounding).
    pub extrapolated_cells: usize,
    /// No-data nodes (`outside_hull_cells + sparse_cells`).
    pub nodata_cells: usize,
    /// No-data nodes outside the soundings' convex hull.
    pub outside_hull_cells: usize,
    /// No-data nodes inside the hull, in triangles with an edge longer than `max_edge_m`.
    pub sparse_cells: usize,
    /// The edge limit used, m.
    pub max_edge_m: f64,
    /// Median Delaunay edge length of the soundings, m.
    pub median_edge_m: f64,
}

/// A gridded surface and what was done to make it.
#[derive(Debug, Clone, PartialEq)]
pub struct Gridded {
    /// The grid; no-data where the soundings do not support a value.
    pub grid: Grid,
    /// Counts of interpolated, extrapolated and no-data nodes.
    pub report: GriddingReport,
}

struct Vtx {
    p: Point2<f64>,
    z: f64,
}

impl HasPosition for Vtx {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// The hierarchy hint generator makes every point location start from a vertex that depends
/// only on the query position (not on earlier queries or threads): reproducible results.
type Tri = DelaunayTriangulation<Vtx, (), (), (), HierarchyHintGenerator<f64>>;

/// One node's outcome.
enum Node {
    Interpolated(f64),
    Extrapolated(f64),
    Outside,
    Sparse,
}

struct Gridder<'a> {
    tri: &'a Tri,
    face_ok: Vec<bool>,
    tree: ImmutableKdTree<f64, 2>,
    z: Vec<f64>,
    params: &'a GridParams,
}

impl Gridder<'_> {
    /// Whether the located position is supported by data.
    fn supported(&self, loc: &PositionInTriangulation) -> Option<bool> {
        match *loc {
            PositionInTriangulation::OnVertex(_) => Some(true),
            PositionInTriangulation::OnFace(f) => Some(self.face_ok[f.index()]),
            PositionInTriangulation::OnEdge(e) => {
                let e = self.tri.directed_edge(e);
                let ok = [e.face(), e.rev().face()]
                    .iter()
                    .any(|f| f.as_inner().is_some_and(|f| self.face_ok[f.fix().index()]));
                Some(ok)
            }
            PositionInTriangulation::OutsideOfConvexHull(_)
            | PositionInTriangulation::NoTriangulation => None,
        }
    }

    fn linear(&self, loc: &PositionInTriangulation, q: Point2<f64>) -> f64 {
        match *loc {
            PositionInTriangulation::OnVertex(v) => self.tri.vertex(v).data().z,
            PositionInTriangulation::OnFace(f) => {
                let f = self.tri.face(f);
                let w = f.barycentric_interpolation(q);
                let v = f.vertices();
                w[0] * v[0].data().z + w[1] * v[1].data().z + w[2] * v[2].data().z
            }
            PositionInTriangulation::OnEdge(e) => {
                let [mut a, mut b] = self.tri.directed_edge(e).vertices();
                // Canonical orientation (lower vertex index first): the same rounding whichever
                // half-edge the walk found.
                if a.fix().index() > b.fix().index() {
                    std::mem::swap(&mut a, &mut b);
                }
                let (pa, pb) = (a.position(), b.position());
                let (ex, ey) = (pb.x - pa.x, pb.y - pa.y);
                let t = ((q.x - pa.x) * ex + (q.y - pa.y) * ey) / (ex * ex + ey * ey);
                a.data().z + t * (b.data().z - a.data().z)
            }
            _ => f64::NAN,
        }
    }

    fn idw(&self, q: Point2<f64>) -> f64 {
        let k = NonZero::new(self.params.idw_neighbours.min(self.z.len()))
            .unwrap_or(NonZero::<usize>::MIN);
        let nn = self
            .tree
            .query(&[q.x, q.y])
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute();
        let half_p = 0.5 * self.params.idw_power;
        let (mut sw, mut swz) = (0.0, 0.0);
        for r in &nn {
            let z = self.z[r.item as usize];
            if r.distance == 0.0 {
                return z;
            }
            let w = 1.0 / r.distance.powf(half_p);
            sw += w;
            swz += w * z;
        }
        swz / sw
    }

    fn nearest_distance(&self, q: Point2<f64>) -> f64 {
        self.tree
            .query(&[q.x, q.y])
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute()
            .distance
            .sqrt()
    }

    fn node(&self, q: Point2<f64>, nn: &spade::NaturalNeighbor<'_, Tri>) -> Node {
        let loc = self.tri.locate(q);
        match self.supported(&loc) {
            Some(true) => {
                let z = match self.params.method {
                    GriddingMethod::Linear => self.linear(&loc, q),
                    GriddingMethod::Natural => nn
                        .interpolate(|v| v.data().z, q)
                        .unwrap_or_else(|| self.linear(&loc, q)),
                    GriddingMethod::Idw => self.idw(q),
                };
                Node::Interpolated(z)
            }
            support => {
                if self.params.extrapolate_m > 0.0
                    && self.nearest_distance(q) <= self.params.extrapolate_m
                {
                    Node::Extrapolated(self.idw(q))
                } else if support.is_none() {
                    Node::Outside
                } else {
                    Node::Sparse
                }
            }
        }
    }
}

/// Grid soundings onto a regular grid (see the module docs for the no-data rule).
///
/// Errors: bad parameters or a grid too large ([`BathymetryError::InvalidInput`] naming the
/// field), or soundings the triangulation rejects (coordinates beyond about 1e20 m).
pub fn grid_soundings(
    soundings: &Soundings,
    params: &GridParams,
) -> Result<Gridded, BathymetryError> {
    let extent = soundings.extent();
    let spec = params.grid_spec(&extent)?;
    // Work in coordinates relative to the soundings' south-west corner: projected map
    // coordinates (millions of metres) would lose digits in the barycentric weights.
    let (ox, oy) = (extent.xmin_m, extent.ymin_m);
    let pts = soundings.points();
    let verts: Vec<Vtx> = pts
        .iter()
        .map(|p| Vtx {
            p: Point2::new(p.x_m - ox, p.y_m - oy),
            z: p.elevation_m,
        })
        .collect();
    let tri = Tri::bulk_load_stable(verts).map_err(|e| {
        BathymetryError::invalid(
            "soundings",
            format!("cannot triangulate the soundings: {e:?}"),
        )
    })?;

    let mut lengths: Vec<f64> = tri
        .undirected_edges()
        .map(|e| e.length_2().sqrt())
        .collect();
    lengths.sort_unstable_by(f64::total_cmp);
    let n = lengths.len();
    let median_edge_m = if n % 2 == 1 {
        lengths[n / 2]
    } else {
        0.5 * (lengths[n / 2 - 1] + lengths[n / 2])
    };
    let max_edge_m = params
        .max_edge_m
        .unwrap_or(params.max_edge_factor * median_edge_m);
    let max2 = max_edge_m * max_edge_m;
    let mut face_ok = vec![false; tri.num_all_faces()];
    for f in tri.inner_faces() {
        face_ok[f.fix().index()] = f.adjacent_edges().iter().all(|e| e.length_2() <= max2);
    }

    let coords: Vec<[f64; 2]> = pts.iter().map(|p| [p.x_m - ox, p.y_m - oy]).collect();
    let tree = ImmutableKdTree::<f64, 2>::new_from_slice(&coords).map_err(|e| {
        BathymetryError::invalid(
            "soundings",
            format!("cannot build the neighbour index: {e:?}"),
        )
    })?;
    let gridder = Gridder {
        tri: &tri,
        face_ok,
        tree,
        z: pts.iter().map(|p| p.elevation_m).collect(),
        params,
    };

    let mut grid = Grid::nodata(spec, CoordinateSystem::default());
    let xs: Vec<f64> = (0..spec.nx).map(|i| grid.x(i) - ox).collect();
    let rows: Vec<Vec<Node>> = (0..spec.ny)
        .into_par_iter()
        .map(|j| {
            let y = spec.y0_m + j as f64 * spec.dy_m - oy;
            let nn = tri.natural_neighbor();
            xs.iter()
                .map(|&x| gridder.node(Point2::new(x, y), &nn))
                .collect()
        })
        .collect();

    let mut report = GriddingReport {
        nx: spec.nx,
        ny: spec.ny,
        cell_m: params.cell_m,
        method: params.method,
        soundings: pts.len(),
        interpolated_cells: 0,
        extrapolated_cells: 0,
        nodata_cells: 0,
        outside_hull_cells: 0,
        sparse_cells: 0,
        max_edge_m,
        median_edge_m,
    };
    for (j, row) in rows.into_iter().enumerate() {
        for (i, node) in row.into_iter().enumerate() {
            match node {
                Node::Interpolated(z) => {
                    report.interpolated_cells += 1;
                    grid.set(j, i, Some(z));
                }
                Node::Extrapolated(z) => {
                    report.extrapolated_cells += 1;
                    grid.set(j, i, Some(z));
                }
                Node::Outside => report.outside_hull_cells += 1,
                Node::Sparse => report.sparse_cells += 1,
            }
        }
    }
    report.nodata_cells = report.outside_hull_cells + report.sparse_cells;
    debug_assert_eq!(report.nodata_cells, grid.nodata_count());
    Ok(Gridded { grid, report })
}
