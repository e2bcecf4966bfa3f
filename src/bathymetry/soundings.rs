//! Survey soundings: scattered `(x, y, elevation)` points read from CSV and validated for
//! gridding (BRIEF section 2).
//!
//! A soundings CSV has a header with `x`, `y` and either `elevation` (metres, z up, relative
//! to the datum) or `depth` (metres, positive down, relative to the datum: elevation = -depth)
//! (CONTRACT.md, `surfbreak grid`). `x_m`, `y_m`, `elevation_m`, `z`, `z_m` and `depth_m` are
//! accepted as synonyms; lines starting with `#` are comments.
//!
//! Validation ([`Soundings::try_new`], [`read_soundings`]):
//! - every coordinate and elevation must be a finite number;
//! - soundings closer together horizontally than [`SoundingParams::duplicate_xy_m`] are one
//!   point measured twice: they are merged (averaged) when their elevations agree within
//!   [`SoundingParams::duplicate_z_m`], and rejected as conflicting otherwise;
//! - at least 3 distinct soundings are needed, and they must not all lie on one line (to within
//!   `duplicate_xy_m`): a triangulation needs an area.

use std::collections::HashMap;
use std::path::Path;

use super::{BathymetryError, Bounds};
use crate::io::{Table, TableError};

/// One sounding: a horizontal position and the bed elevation there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sounding {
    /// x (east), m.
    pub x_m: f64,
    /// y (north), m.
    pub y_m: f64,
    /// Bed elevation, m, positive up, relative to the datum (MHW for the default site).
    pub elevation_m: f64,
}

/// Tolerances used to validate soundings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoundingParams {
    /// Soundings closer together horizontally than this are the same point, m (default 0.05).
    ///
    /// 0.05 m is the horizontal accuracy of the study's RTK GPS (BRIEF section 2): two
    /// positions closer than that cannot be told apart, so they are two readings of one point.
    /// The same distance is the collinearity tolerance.
    pub duplicate_xy_m: f64,
    /// Readings of one point that differ by more than this conflict, m (default 0.15).
    ///
    /// Each reading carries about 0.05 m of error (RTK GPS and echo sounder, BRIEF section 2),
    /// so the difference of two independent readings has a standard deviation of
    /// sqrt(2) * 0.05 = 0.07 m; 0.15 m is about two of those. Readings within it are averaged.
    pub duplicate_z_m: f64,
}

impl Default for SoundingParams {
    fn default() -> Self {
        Self {
            duplicate_xy_m: 0.05,
            duplicate_z_m: 0.15,
        }
    }
}

/// Validated soundings: finite, at least 3 distinct points, not collinear, duplicates merged.
#[derive(Debug, Clone, PartialEq)]
pub struct Soundings {
    points: Vec<Sounding>,
    merged: usize,
}

impl Soundings {
    /// Validate soundings held in memory; errors name the sounding by its 0-based index
    /// (field `soundings[i]`).
    pub fn try_new(
        points: Vec<Sounding>,
        params: &SoundingParams,
    ) -> Result<Self, BathymetryError> {
        validate(&points, params, |at, message| {
            let field = match at {
                Some(i) => format!("soundings[{i}]"),
                None => "soundings".to_string(),
            };
            BathymetryError::invalid(field, message)
        })
    }

    /// The soundings, duplicates merged, in the order of their first reading.
    pub fn points(&self) -> &[Sounding] {
        &self.points
    }

    /// Number of distinct soundings.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false for validated soundings (kept for API symmetry with `len`).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// How many readings were merged into another one as duplicates.
    pub fn merged_duplicates(&self) -> usize {
        self.merged
    }

    /// The bounding box of the soundings (non-degenerate: they are not collinear).
    pub fn extent(&self) -> Bounds {
        let mut b = Bounds {
            xmin_m: f64::INFINITY,
            ymin_m: f64::INFINITY,
            xmax_m: f64::NEG_INFINITY,
            ymax_m: f64::NEG_INFINITY,
        };
        for p in &self.points {
            b.xmin_m = b.xmin_m.min(p.x_m);
            b.ymin_m = b.ymin_m.min(p.y_m);
            b.xmax_m = b.xmax_m.max(p.x_m);
            b.ymax_m = b.ymax_m.max(p.y_m);
        }
        b
    }
}

/// Read and validate a soundings CSV with the default [`SoundingParams`].
pub fn read_soundings(path: &Path) -> Result<Soundings, BathymetryError> {
    read_soundings_with(path, &SoundingParams::default())
}

/// Read and validate a soundings CSV. Errors name the file, the line and the column.
pub fn read_soundings_with(
    path: &Path,
    params: &SoundingParams,
) -> Result<Soundings, BathymetryError> {
    let table = Table::read(path).map_err(table_error)?;
    let (points, lines) = parse_table(&table)?;
    validate(&points, params, |at, message| {
        BathymetryError::bad_file(path, at.map(|i| lines[i]), message)
    })
}

/// The points of a soundings table and the file line of each.
fn parse_table(table: &Table) -> Result<(Vec<Sounding>, Vec<usize>), BathymetryError> {
    let cx = table.require(&["x", "x_m"]).map_err(table_error)?;
    let cy = table.require(&["y", "y_m"]).map_err(table_error)?;
    let elev = ["elevation", "elevation_m", "z", "z_m"]
        .iter()
        .find_map(|n| table.column(n));
    let depth = ["depth", "depth_m"].iter().find_map(|n| table.column(n));
    let (cz, sign) = match (elev, depth) {
        (Some(e), None) => (e, 1.0),
        (None, Some(d)) => (d, -1.0),
        (Some(e), Some(d)) => {
            return Err(BathymetryError::bad_file(
                table.path(),
                Some(1),
                format!(
                    "both an elevation column ({:?}) and a depth column ({:?}): give one of them",
                    table.headers()[e],
                    table.headers()[d]
                ),
            ));
        }
        (None, None) => {
            return Err(BathymetryError::bad_file(
                table.path(),
                Some(1),
                format!(
                    "missing column \"elevation\" (z up) or \"depth\" (positive down); the header has {:?}",
                    table.headers()
                ),
            ));
        }
    };
    let mut points = Vec::with_capacity(table.len());
    let mut lines = Vec::with_capacity(table.len());
    for r in 0..table.len() {
        let x_m = table.f64(r, cx).map_err(table_error)?;
        let y_m = table.f64(r, cy).map_err(table_error)?;
        let z = table.f64(r, cz).map_err(table_error)?;
        // `0.0 - depth`, not `-depth`, so a depth of 0 gives elevation +0.0.
        let elevation_m = if sign < 0.0 { 0.0 - z } else { z };
        points.push(Sounding {
            x_m,
            y_m,
            elevation_m,
        });
        lines.push(table.line(r));
    }
    Ok((points, lines))
}

fn table_error(e: TableError) -> BathymetryError {
    if e.io {
        BathymetryError::Io {
            path: e.path,
            source: std::io::Error::other(e.message),
        }
    } else {
        BathymetryError::BadFile {
            path: e.path,
            line: e.line,
            message: e.message,
        }
    }
}

/// Check, merge duplicates, check count and collinearity. `err(Some(i), msg)` locates a
/// message at input point `i`.
fn validate(
    points: &[Sounding],
    params: &SoundingParams,
    err: impl Fn(Option<usize>, String) -> BathymetryError,
) -> Result<Soundings, BathymetryError> {
    let tol = params.duplicate_xy_m;
    let ok = tol.is_finite()
        && tol > 0.0
        && params.duplicate_z_m.is_finite()
        && params.duplicate_z_m >= 0.0;
    if !ok {
        return Err(BathymetryError::invalid(
            "SoundingParams",
            format!(
                "tolerances must be finite, duplicate_xy_m > 0 and duplicate_z_m >= 0, got {params:?}"
            ),
        ));
    }
    for (i, p) in points.iter().enumerate() {
        for (name, v) in [("x", p.x_m), ("y", p.y_m), ("elevation", p.elevation_m)] {
            if !v.is_finite() {
                return Err(err(
                    Some(i),
                    format!("{name}: expected a finite number, got {v}"),
                ));
            }
        }
    }

    // Union-find over points closer than `tol`, found through a hash grid of cell `tol`.
    let key = |p: &Sounding| ((p.x_m / tol).floor() as i64, (p.y_m / tol).floor() as i64);
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut parent: Vec<usize> = (0..points.len()).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for (i, p) in points.iter().enumerate() {
        let (kx, ky) = key(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = cells.get(&(kx + dx, ky + dy)) {
                    for &j in list {
                        let q = &points[j];
                        if (p.x_m - q.x_m).hypot(p.y_m - q.y_m) < tol {
                            let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                            // Keep the smallest index as the root: clusters are ordered by
                            // their first reading.
                            let (lo, hi) = (a.min(b), a.max(b));
                            parent[hi] = lo;
                        }
                    }
                }
            }
        }
        cells.entry((kx, ky)).or_default().push(i);
    }
    // Clusters in order of their first member; members in input order.
    let mut cluster_of_root: HashMap<usize, usize> = HashMap::new();
    let mut clusters: Vec<Vec<usize>> = Vec::new();
    for i in 0..points.len() {
        let r = find(&mut parent, i);
        let c = *cluster_of_root.entry(r).or_insert_with(|| {
            clusters.push(Vec::new());
            clusters.len() - 1
        });
        clusters[c].push(i);
    }
    let mut merged = Vec::with_capacity(clusters.len());
    for members in &clusters {
        let (mut lo, mut hi) = (members[0], members[0]);
        for &m in members {
            if points[m].elevation_m < points[lo].elevation_m {
                lo = m;
            }
            if points[m].elevation_m > points[hi].elevation_m {
                hi = m;
            }
        }
        let spread = points[hi].elevation_m - points[lo].elevation_m;
        if spread > params.duplicate_z_m {
            let (a, b) = (lo.min(hi), lo.max(hi));
            let d = (points[a].x_m - points[b].x_m).hypot(points[a].y_m - points[b].y_m);
            return Err(err(
                Some(b),
                format!(
                    "duplicate point with a conflicting elevation: ({}, {}) is {d:.3} m from the sounding at ({}, {}) ({}), closer than {tol} m, but their elevations {} and {} m differ by {spread:.3} m, more than {} m",
                    points[b].x_m,
                    points[b].y_m,
                    points[a].x_m,
                    points[a].y_m,
                    match err(Some(a), String::new()) {
                        BathymetryError::BadFile { line: Some(l), .. } => format!("line {l}"),
                        BathymetryError::InvalidInput { field, .. } => field,
                        _ => "earlier".into(),
                    },
                    points[b].elevation_m,
                    points[a].elevation_m,
                    params.duplicate_z_m
                ),
            ));
        }
        let n = members.len() as f64;
        let mut s = Sounding {
            x_m: 0.0,
            y_m: 0.0,
            elevation_m: 0.0,
        };
        for &m in members {
            s.x_m += points[m].x_m;
            s.y_m += points[m].y_m;
            s.elevation_m += points[m].elevation_m;
        }
        if members.len() == 1 {
            s = points[members[0]];
        } else {
            s.x_m /= n;
            s.y_m /= n;
            s.elevation_m /= n;
        }
        merged.push(s);
    }
    let n_merged = points.len() - merged.len();
    if merged.len() < 3 {
        return Err(err(
            None,
            format!(
                "{} distinct soundings{}; gridding needs at least 3",
                merged.len(),
                if n_merged > 0 {
                    format!(
                        " ({} readings, duplicates within {tol} m merged)",
                        points.len()
                    )
                } else {
                    String::new()
                }
            ),
        ));
    }
    // Collinearity: the farthest point from the first defines a line; all points within `tol`
    // of it means the soundings span no area.
    let p0 = merged[0];
    let far = merged
        .iter()
        .max_by(|a, b| {
            let da = (a.x_m - p0.x_m).hypot(a.y_m - p0.y_m);
            let db = (b.x_m - p0.x_m).hypot(b.y_m - p0.y_m);
            da.total_cmp(&db)
        })
        .copied()
        .unwrap_or(p0);
    let (ux, uy) = (far.x_m - p0.x_m, far.y_m - p0.y_m);
    let len = ux.hypot(uy);
    let off = merged
        .iter()
        .map(|p| ((p.x_m - p0.x_m) * uy - (p.y_m - p0.y_m) * ux).abs() / len)
        .fold(0.0, f64::max);
    if off <= tol {
        return Err(err(
            None,
            format!(
                "all {} soundings lie on one line (within {tol} m) from ({}, {}) to ({}, {}): gridding needs soundings that span an area",
                merged.len(),
                p0.x_m,
                p0.y_m,
                far.x_m,
                far.y_m
            ),
        ));
    }
    Ok(Soundings {
        points: merged,
        merged: n_merged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64, y: f64, z: f64) -> Sounding {
        Sounding {
            x_m: x,
            y_m: y,
            elevation_m: z,
        }
    }

    #[test]
    fn duplicates_merge_or_conflict() {
        let p = SoundingParams::default();
        let ok = Soundings::try_new(
            vec![
                s(0.0, 0.0, -1.0),
                s(10.0, 0.0, -2.0),
                s(0.02, 0.0, -1.1),
                s(0.0, 10.0, -3.0),
            ],
            &p,
        )
        .unwrap();
        assert_eq!(ok.len(), 3);
        assert_eq!(ok.merged_duplicates(), 1);
        assert!((ok.points()[0].elevation_m + 1.05).abs() < 1e-12);
        assert!((ok.points()[0].x_m - 0.01).abs() < 1e-12);
        let e = Soundings::try_new(
            vec![
                s(0.0, 0.0, -1.0),
                s(10.0, 0.0, -2.0),
                s(0.0, 10.0, -3.0),
                s(0.0, 0.03, -1.3),
            ],
            &p,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("soundings[3]") && e.contains("soundings[0]") && e.contains("conflicting"),
            "{e}"
        );
    }

    #[test]
    fn too_few_or_collinear() {
        let p = SoundingParams::default();
        let e = Soundings::try_new(vec![s(0.0, 0.0, 1.0), s(1.0, 0.0, 1.0)], &p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 distinct soundings"), "{e}");
        let line: Vec<_> = (0..10)
            .map(|i| s(i as f64, 2.0 * i as f64 + 0.01 * (i % 2) as f64, 0.0))
            .collect();
        let e = Soundings::try_new(line, &p).unwrap_err().to_string();
        assert!(e.contains("one line"), "{e}");
        let e = Soundings::try_new(
            vec![s(0.0, 0.0, f64::NAN), s(1.0, 0.0, 1.0), s(0.0, 1.0, 1.0)],
            &p,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("soundings[0]") && e.contains("elevation"), "{e}");
    }
}
