//! ESRI ASCII grids (`.asc`).
//!
//! Header (keys case-insensitive, one `key value` per line): `ncols`, `nrows`, `xllcorner` or
//! `xllcenter`, `yllcorner` or `yllcenter`, `cellsize` (or `dx` and `dy`, as GDAL writes for
//! non-square cells), optional `NODATA_value`; then `nrows` rows of `ncols` values, the first
//! row the northernmost. Cell centres are the grid's nodes, so with `xllcorner` the first node
//! is at `xllcorner + cellsize / 2`. Values equal to `NODATA_value` (or NaN) are no-data.
//!
//! Writing uses `xllcenter`/`yllcenter` (node positions exactly, no half-cell shift to round),
//! `cellsize` when dx = dy and `dx`/`dy` otherwise, `NODATA_value -9999` (or another value that no
//! node holds), and Rust's shortest round-trip decimal form, so a grid reads back bit for bit.

use std::fmt::Write as _;
use std::path::Path;

use super::{BathymetryError, CoordinateSystem, Grid, GridSpec};

/// The text of an ESRI ASCII grid.
pub(crate) fn ascii_grid_text(grid: &Grid) -> String {
    let mut nodata = -9999.0f64;
    while grid
        .valid
        .iter()
        .zip(grid.elevation_m.iter())
        .any(|(v, z)| *v && *z == nodata)
    {
        nodata = nodata * 10.0 - 9.0;
    }
    let mut s = String::new();
    let _ = writeln!(s, "ncols {}", grid.nx());
    let _ = writeln!(s, "nrows {}", grid.ny());
    let _ = writeln!(s, "xllcenter {}", grid.x0_m);
    let _ = writeln!(s, "yllcenter {}", grid.y0_m);
    if grid.dx_m == grid.dy_m {
        let _ = writeln!(s, "cellsize {}", grid.dx_m);
    } else {
        let _ = writeln!(s, "dx {}", grid.dx_m);
        let _ = writeln!(s, "dy {}", grid.dy_m);
    }
    let _ = writeln!(s, "NODATA_value {nodata}");
    for j in (0..grid.ny()).rev() {
        for i in 0..grid.nx() {
            if i > 0 {
                s.push(' ');
            }
            match grid.get(j, i) {
                Some(z) => {
                    let _ = write!(s, "{z}");
                }
                None => {
                    let _ = write!(s, "{nodata}");
                }
            }
        }
        s.push('\n');
    }
    s
}

/// Read an ESRI ASCII grid.
pub(crate) fn read_ascii_grid(path: &Path) -> Result<Grid, BathymetryError> {
    let text = std::fs::read_to_string(path).map_err(|source| BathymetryError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_ascii_grid(path, &text)
}

fn parse_ascii_grid(path: &Path, text: &str) -> Result<Grid, BathymetryError> {
    let err = |line: usize, m: String| BathymetryError::bad_file(path, Some(line), m);
    let lines: Vec<&str> = text.lines().collect();
    let mut header: Vec<(String, String, usize)> = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let l = lines[k].trim();
        if l.is_empty() {
            k += 1;
            continue;
        }
        let mut it = l.split_whitespace();
        let key = it.next().unwrap_or_default();
        if key.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
            || key.eq_ignore_ascii_case("nan")
        {
            break;
        }
        let value = it
            .next()
            .ok_or_else(|| err(k + 1, format!("header field {key:?} has no value")))?;
        if it.next().is_some() {
            return Err(err(
                k + 1,
                format!("header line should be `{key} VALUE`, got {l:?}"),
            ));
        }
        let key = key.to_ascii_lowercase();
        if header.iter().any(|(h, _, _)| *h == key) {
            return Err(err(k + 1, format!("header field {key:?} given twice")));
        }
        header.push((key, value.to_string(), k + 1));
        k += 1;
    }
    let known = [
        "ncols",
        "nrows",
        "xllcorner",
        "xllcenter",
        "yllcorner",
        "yllcenter",
        "cellsize",
        "dx",
        "dy",
        "nodata_value",
    ];
    if let Some((key, _, line)) = header.iter().find(|(h, _, _)| !known.contains(&h.as_str())) {
        return Err(err(
            *line,
            format!(
                "unknown header field {key:?}; an ESRI ASCII grid header has ncols, nrows, \
                 xllcorner|xllcenter, yllcorner|yllcenter, cellsize (or dx, dy), NODATA_value"
            ),
        ));
    }
    let first_data_line = k + 1;
    let get = |key: &str| header.iter().find(|(h, _, _)| h == key);
    let number = |key: &str| -> Result<Option<f64>, BathymetryError> {
        match get(key) {
            None => Ok(None),
            Some((_, v, line)) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(err(
                    *line,
                    format!("header field {key}: expected a finite number, got {v:?}"),
                )),
            },
        }
    };
    let count = |key: &str| -> Result<usize, BathymetryError> {
        match get(key) {
            None => Err(BathymetryError::bad_file(
                path,
                None,
                format!("missing header field {key} (ESRI ASCII grid)"),
            )),
            Some((_, v, line)) => match v.parse::<usize>() {
                Ok(n) if n > 0 => Ok(n),
                _ => Err(err(
                    *line,
                    format!("header field {key}: expected a positive integer, got {v:?}"),
                )),
            },
        }
    };
    let ncols = count("ncols")?;
    let nrows = count("nrows")?;
    let (dx, dy) = match (number("cellsize")?, number("dx")?, number("dy")?) {
        (Some(c), None, None) => (c, c),
        (None, Some(dx), Some(dy)) => (dx, dy),
        (None, Some(_), None) | (None, None, Some(_)) => {
            return Err(BathymetryError::bad_file(
                path,
                None,
                "header has only one of dx, dy: give both, or cellsize",
            ));
        }
        (None, None, None) => {
            return Err(BathymetryError::bad_file(
                path,
                None,
                "missing header field cellsize (or dx and dy)",
            ));
        }
        _ => {
            return Err(BathymetryError::bad_file(
                path,
                None,
                "header has both cellsize and dx/dy: give one",
            ));
        }
    };
    for (key, v) in [("cellsize/dx", dx), ("cellsize/dy", dy)] {
        if v <= 0.0 {
            let line = get("cellsize").or(get("dx")).map(|h| h.2);
            return Err(BathymetryError::bad_file(
                path,
                line,
                format!("header field {key}: the cell size must be positive, got {v}"),
            ));
        }
    }
    let origin = |center: &str, corner: &str, half: f64| -> Result<f64, BathymetryError> {
        match (number(center)?, number(corner)?) {
            (Some(c), None) => Ok(c),
            (None, Some(c)) => Ok(c + half),
            (Some(_), Some(_)) => Err(BathymetryError::bad_file(
                path,
                None,
                format!("header has both {center} and {corner}: give one"),
            )),
            (None, None) => Err(BathymetryError::bad_file(
                path,
                None,
                format!("missing header field {corner} (or {center})"),
            )),
        }
    };
    let x0 = origin("xllcenter", "xllcorner", 0.5 * dx)?;
    let y0 = origin("yllcenter", "yllcorner", 0.5 * dy)?;
    let nodata = number("nodata_value")?;

    let spec = GridSpec {
        x0_m: x0,
        y0_m: y0,
        dx_m: dx,
        dy_m: dy,
        nx: ncols,
        ny: nrows,
    };
    let mut grid = Grid::nodata(spec, CoordinateSystem::default());
    let total = ncols * nrows;
    let mut n = 0usize;
    for (li, line) in lines.iter().enumerate().skip(k) {
        for tok in line.split_whitespace() {
            let v: f64 = tok.parse().map_err(|_| {
                err(
                    li + 1,
                    format!("expected a number (grid value), got {tok:?}"),
                )
            })?;
            if v.is_infinite() {
                return Err(err(li + 1, format!("grid value {tok:?} is infinite")));
            }
            if n >= total {
                return Err(err(
                    li + 1,
                    format!("more values than ncols x nrows = {ncols} x {nrows} = {total}"),
                ));
            }
            let (row, col) = (n / ncols, n % ncols);
            let j = nrows - 1 - row;
            let z = if v.is_nan() || Some(v) == nodata {
                None
            } else {
                Some(v)
            };
            grid.set(j, col, z);
            n += 1;
        }
    }
    if n < total {
        return Err(BathymetryError::bad_file(
            path,
            Some(first_data_line),
            format!("{n} grid values, but ncols x nrows = {ncols} x {nrows} = {total} are needed"),
        ));
    }
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_registration_shifts_half_a_cell_and_rows_run_north_to_south() {
        let t = "ncols 3\nnrows 2\nxllcorner 100\nyllcorner 200\ncellsize 10\nNODATA_value -9999\n\
                 1 2 3\n4 -9999 6\n";
        let g = parse_ascii_grid(Path::new("t.asc"), t).unwrap();
        assert_eq!((g.x0_m, g.y0_m, g.dx_m, g.dy_m), (105.0, 205.0, 10.0, 10.0));
        // First file row is the north row j = 1.
        assert_eq!(g.get(1, 0), Some(1.0));
        assert_eq!(g.get(0, 0), Some(4.0));
        assert_eq!(g.get(0, 1), None);
        assert_eq!(g.nodata_count(), 1);
    }
}
