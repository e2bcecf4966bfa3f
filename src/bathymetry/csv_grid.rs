//! CSV grids: `x,y,elevation` with one row per node and an empty `elevation` at no-data nodes.
//!
//! Written south to north, west to east, with `#` comment lines first that carry the title,
//! source, history, units and coordinate system (read back by [`read_csv_grid`]). Values use
//! Rust's shortest round-trip decimal form. Reading accepts any row order (and the columns
//! `x`/`x_m`, `y`/`y_m`, `elevation`/`elevation_m`/`z`), and checks that the points form a
//! complete regular grid: evenly spaced distinct x and y values, every node present once.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use super::{BathymetryError, CoordinateSystem, Grid, GridAttributes, GridSpec};
use crate::io::Table;

fn comment(s: &mut String, key: &str, value: &str) {
    for (k, line) in value.lines().enumerate() {
        if k == 0 {
            let _ = writeln!(s, "# {key}: {line}");
        } else {
            let _ = writeln!(s, "#   {line}");
        }
    }
}

/// The text of a CSV grid.
pub(crate) fn csv_grid_text(grid: &Grid, attrs: &GridAttributes) -> String {
    let mut s = String::new();
    for (k, v) in [
        ("title", &attrs.title),
        ("source", &attrs.source),
        ("history", &attrs.history),
    ] {
        if !v.is_empty() {
            comment(&mut s, k, v);
        }
    }
    comment(
        &mut s,
        "units",
        "x, y in metres (x east, y north); elevation in metres, positive up, relative to the datum; empty = no data",
    );
    comment(&mut s, "coordinate_system", &grid.crs.name);
    if let Some(n) = &grid.crs.projection_note {
        comment(&mut s, "projection_note", n);
    }
    let _ = writeln!(
        s,
        "# grid: nx={} ny={} x0_m={} y0_m={} dx_m={} dy_m={}",
        grid.nx(),
        grid.ny(),
        grid.x0_m,
        grid.y0_m,
        grid.dx_m,
        grid.dy_m
    );
    s.push_str("x,y,elevation\n");
    for j in 0..grid.ny() {
        let y = grid.y(j);
        for i in 0..grid.nx() {
            match grid.get(j, i) {
                Some(z) => {
                    let _ = writeln!(s, "{},{y},{z}", grid.x(i));
                }
                None => {
                    let _ = writeln!(s, "{},{y},", grid.x(i));
                }
            }
        }
    }
    s
}

/// The distinct values of a coordinate as a uniform axis `(first, step, count)`, or an error
/// naming the column. Values within `1e-9` of the range are one value.
fn uniform_axis(
    path: &Path,
    name: &str,
    mut v: Vec<f64>,
) -> Result<(f64, f64, usize), BathymetryError> {
    v.sort_by(f64::total_cmp);
    let (lo, hi) = (v[0], v[v.len() - 1]);
    let tol = 1e-9 * (hi - lo).abs().max(lo.abs()).max(hi.abs()).max(1.0);
    let mut distinct: Vec<f64> = Vec::new();
    for x in v {
        if distinct.last().is_none_or(|&d| x - d > tol) {
            distinct.push(x);
        }
    }
    let n = distinct.len();
    if n < 2 {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "column {name}: all points have {name} = {lo}; a grid needs at least two distinct {name} values"
            ),
        ));
    }
    let step = (hi - lo) / (n - 1) as f64;
    for (k, &d) in distinct.iter().enumerate() {
        let expected = lo + k as f64 * step;
        if (d - expected).abs() > 1e-6 * step {
            return Err(BathymetryError::bad_file(
                path,
                None,
                format!(
                    "column {name}: the points do not form a regular grid: the {n} distinct {name} \
                     values from {lo} to {hi} should be evenly spaced by {step}, but value {} is {d} \
                     (expected {expected})",
                    k + 1
                ),
            ));
        }
    }
    Ok((lo, step, n))
}

/// Read a CSV grid.
pub(crate) fn read_csv_grid(path: &Path) -> Result<Grid, BathymetryError> {
    let table = Table::read(path).map_err(table_error)?;
    let cx = table.require(&["x", "x_m"]).map_err(table_error)?;
    let cy = table.require(&["y", "y_m"]).map_err(table_error)?;
    let cz = table
        .require(&["elevation", "elevation_m", "z"])
        .map_err(table_error)?;
    if table.len() < 4 {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "{} data rows; a grid needs at least 2 x 2 nodes",
                table.len()
            ),
        ));
    }
    let mut pts = Vec::with_capacity(table.len());
    for r in 0..table.len() {
        let x = table.f64(r, cx).map_err(table_error)?;
        let y = table.f64(r, cy).map_err(table_error)?;
        let z = table.opt_f64(r, cz).map_err(table_error)?;
        pts.push((x, y, z));
    }
    let (x0, dx, nx) = uniform_axis(path, "x", pts.iter().map(|p| p.0).collect())?;
    let (y0, dy, ny) = uniform_axis(path, "y", pts.iter().map(|p| p.1).collect())?;
    let mut crs = CoordinateSystem::default();
    let (mut dx_exact, mut dy_exact) = (None, None);
    if let Ok(text) = std::fs::read_to_string(path) {
        for line in text.lines().take_while(|l| l.trim_start().starts_with('#')) {
            let l = line.trim_start().trim_start_matches('#').trim();
            if let Some(v) = l.strip_prefix("coordinate_system:") {
                crs.name = v.trim().to_string();
            } else if let Some(v) = l.strip_prefix("projection_note:") {
                crs.projection_note = Some(v.trim().to_string());
            } else if let Some(v) = l.strip_prefix("grid:") {
                // surfbreak's own files give the exact spacing: use it when it agrees.
                for kv in v.split_whitespace() {
                    let parsed = |s: &str| s.parse::<f64>().ok();
                    if let Some(s) = kv.strip_prefix("dx_m=") {
                        dx_exact = parsed(s);
                    } else if let Some(s) = kv.strip_prefix("dy_m=") {
                        dy_exact = parsed(s);
                    }
                }
            }
        }
    }
    let agree = |exact: Option<f64>, step: f64| match exact {
        Some(e) if (e - step).abs() <= 1e-9 * step => e,
        _ => step,
    };
    let spec = GridSpec {
        x0_m: x0,
        y0_m: y0,
        dx_m: agree(dx_exact, dx),
        dy_m: agree(dy_exact, dy),
        nx,
        ny,
    };
    let mut grid = Grid::nodata(spec, crs);
    let mut seen: HashMap<(usize, usize), usize> = HashMap::new();
    for (r, &(x, y, z)) in pts.iter().enumerate() {
        let i = ((x - x0) / dx).round() as usize;
        let j = ((y - y0) / dy).round() as usize;
        if let Some(&prev) = seen.get(&(j, i)) {
            return Err(table_error(table.error_at(
                r,
                format!(
                    "node x = {x}, y = {y} is given twice (also on line {}); a grid has one row per node",
                    table.line(prev)
                ),
            )));
        }
        seen.insert((j, i), r);
        grid.set(j, i, z);
    }
    if seen.len() != nx * ny {
        let (j, i) = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (j, i)))
            .find(|k| !seen.contains_key(k))
            .expect("a node is missing");
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "the points do not form a complete regular grid: {} of the {nx} x {ny} nodes are \
                 missing, e.g. x = {}, y = {} (write every node, with an empty elevation where \
                 there is no data)",
                nx * ny - seen.len(),
                grid.x(i),
                grid.y(j)
            ),
        ));
    }
    Ok(grid)
}

fn table_error(e: crate::io::TableError) -> BathymetryError {
    if e.io {
        BathymetryError::Io {
            path: e.path.clone(),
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
