//! CF NetCDF grids: `elevation(y, x)` in metres, positive up, on coordinate variables `x`, `y`.
//!
//! The reader accepts files written by other tools:
//! - the data variable is the first 2D numeric variable named (case-insensitively) one of
//!   [`ELEVATION_NAMES`], or else one whose `standard_name` is a CF sea-floor depth or altitude;
//! - its sign follows the `positive` attribute (`up` or `down`); without one, a variable whose
//!   name or `standard_name` says depth is positive down, anything else positive up;
//! - CF decoding (`_FillValue`, `missing_value`, `valid_min`/`valid_max`/`valid_range`,
//!   `scale_factor`/`add_offset`) as [`NcVar::decoded`]; stored as byte, short, int, float or
//!   double; classic CDF-1/2/5 or NetCDF-4 files;
//! - dimensions in either order ((y, x) or (x, y)), axes ascending or descending (the [`Grid`]
//!   is always stored ascending), which must be uniformly spaced (an error names the axis);
//! - coordinates in metres (or km), or geographic latitude/longitude (`units` degrees_north /
//!   degrees_east, `standard_name` latitude / longitude, or names lat/lon with degree units),
//!   which are projected to local metres by [`super::geographic`] with the projection stated in
//!   `crs.projection_note`.

use std::path::Path;

use ndarray::Array2;

use super::geographic::{GeographicGrid, project_geographic};
use super::{BathymetryError, CoordinateSystem, Grid, GridAttributes, GridSpec};
use crate::io::netcdf::{
    Backend, CfVar, NcAttr, NcDataset, NcFileFormat, NcKind, NcVar, NetcdfError, cf_grid_dataset,
    read_netcdf_with, write_netcdf_with,
};

/// Names of an elevation or depth variable, in order of preference (matched case-insensitively).
pub const ELEVATION_NAMES: &[&str] = &[
    "elevation",
    "depth",
    "z",
    "band1",
    "topo",
    "bathymetry",
    "bathy",
    "elev",
    "topography",
    "height",
    "altitude",
    "dem",
];

/// CF standard names of an elevation (positive up) or depth (positive down).
const STANDARD_NAMES: &[&str] = &[
    "sea_floor_depth_below_geoid",
    "sea_floor_depth_below_sea_surface",
    "sea_floor_depth_below_mean_sea_level",
    "sea_floor_depth_below_reference_ellipsoid",
    "sea_floor_depth",
    "depth",
    "altitude",
    "surface_altitude",
    "height_above_mean_sea_level",
    "height_above_geoid",
    "height_above_reference_ellipsoid",
    "bedrock_altitude",
];

pub(crate) fn from_netcdf(e: NetcdfError) -> BathymetryError {
    match e {
        NetcdfError::BadFile { path, message } => BathymetryError::BadFile {
            path,
            line: None,
            message,
        },
        NetcdfError::Io { path, message } => BathymetryError::Io {
            path,
            source: std::io::Error::other(message),
        },
        NetcdfError::Output(o) => BathymetryError::Output(o),
    }
}

fn lower(s: Option<&str>) -> String {
    s.unwrap_or_default().trim().to_ascii_lowercase()
}

/// What a coordinate variable measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AxisKind {
    X,
    Y,
    Lon,
    Lat,
    Unknown,
}

fn axis_kind(v: &NcVar) -> AxisKind {
    let units = lower(v.attr_text("units"));
    let std = lower(v.attr_text("standard_name"));
    let axis = lower(v.attr_text("axis"));
    let name = v.name.to_ascii_lowercase();
    let degrees = units.starts_with("degree");
    if std == "longitude"
        || matches!(
            units.as_str(),
            "degrees_east" | "degree_east" | "degrees_e" | "degree_e" | "degreese" | "degreee"
        )
        || (degrees && matches!(name.as_str(), "lon" | "long" | "longitude"))
    {
        return AxisKind::Lon;
    }
    if std == "latitude"
        || matches!(
            units.as_str(),
            "degrees_north" | "degree_north" | "degrees_n" | "degree_n" | "degreesn" | "degreen"
        )
        || (degrees && matches!(name.as_str(), "lat" | "latitude"))
    {
        return AxisKind::Lat;
    }
    if axis == "x"
        || std == "projection_x_coordinate"
        || matches!(name.as_str(), "x" | "x_m" | "easting" | "east" | "xc")
    {
        return AxisKind::X;
    }
    if axis == "y"
        || std == "projection_y_coordinate"
        || matches!(name.as_str(), "y" | "y_m" | "northing" | "north" | "yc")
    {
        return AxisKind::Y;
    }
    AxisKind::Unknown
}

/// A uniform axis as (first value ascending, step > 0, count, descending in the file).
fn uniform(
    path: &Path,
    var: &NcVar,
    values: &[f64],
) -> Result<(f64, f64, usize, bool), BathymetryError> {
    let name = &var.name;
    let n = values.len();
    // A single row or column: only surfbreak's own files say the spacing.
    if n == 1
        && values[0].is_finite()
        && let Some(s) = var
            .attr_number("spacing_m")
            .filter(|s| s.is_finite() && *s > 0.0)
    {
        return Ok((values[0], s, 1, false));
    }
    if n < 2 {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!("coordinate variable {name:?} has {n} value(s); a grid needs at least 2"),
        ));
    }
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!("coordinate variable {name:?}: value {k} is missing or not finite"),
        ));
    }
    let step = (values[n - 1] - values[0]) / (n - 1) as f64;
    if step == 0.0 {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!("coordinate variable {name:?}: all values are equal"),
        ));
    }
    // Float-stored coordinates carry ~6e-8 relative rounding of their magnitude.
    let mag = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let float_tol = if var.kind == Some(NcKind::Float) {
        4.0 * f64::from(f32::EPSILON) * mag
    } else {
        16.0 * f64::EPSILON * mag
    };
    let tol = 1e-6 * step.abs() + float_tol;
    for (k, &v) in values.iter().enumerate() {
        let expected = values[0] + k as f64 * step;
        if (v - expected).abs() > tol {
            return Err(BathymetryError::bad_file(
                path,
                None,
                format!(
                    "coordinate variable {name:?} (axis of the grid) is not uniformly spaced: \
                     value {k} is {v}, but a uniform axis from {} to {} has {expected} there; \
                     resample it onto a regular grid first",
                    values[0],
                    values[n - 1]
                ),
            ));
        }
    }
    let desc = step < 0.0;
    let first = if desc { values[n - 1] } else { values[0] };
    // surfbreak's own files carry the exact spacing; use it when it agrees with the values.
    let step = match var.attr_number("spacing_m") {
        Some(s) if (s - step.abs()).abs() <= tol => s,
        _ => step.abs(),
    };
    Ok((first, step, n, desc))
}

fn metre_scale(path: &Path, var: &NcVar) -> Result<f64, BathymetryError> {
    match lower(var.attr_text("units")).as_str() {
        "" | "m" | "metre" | "metres" | "meter" | "meters" => Ok(1.0),
        "km" | "kilometre" | "kilometres" | "kilometer" | "kilometers" => Ok(1000.0),
        "cm" => Ok(0.01),
        "mm" => Ok(0.001),
        "ft" | "feet" | "foot" => Ok(0.3048),
        u => Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "variable {:?}: units {u:?} are not a length; expected m (or km, cm, mm, ft)",
                var.name
            ),
        )),
    }
}

fn find_data_var<'a>(path: &Path, ds: &'a NcDataset) -> Result<&'a NcVar, BathymetryError> {
    let numeric = |v: &&NcVar| v.kind.is_some() && !v.dims.is_empty() && v.dims != [v.name.clone()];
    let by_name = ELEVATION_NAMES.iter().find_map(|want| {
        ds.vars
            .iter()
            .filter(numeric)
            .find(|v| v.name.eq_ignore_ascii_case(want))
    });
    let by_std = || {
        ds.vars
            .iter()
            .filter(numeric)
            .find(|v| STANDARD_NAMES.contains(&lower(v.attr_text("standard_name")).as_str()))
    };
    let v = by_name.or_else(by_std).ok_or_else(|| {
        BathymetryError::bad_file(
            path,
            None,
            format!(
                "no elevation variable: expected a 2D variable named elevation, depth, z, Band1, \
                 topo or bathymetry (or with a CF standard_name of a sea-floor depth or altitude); \
                 the file ({}) has: {}",
                if ds.format.is_empty() {
                    "NetCDF"
                } else {
                    &ds.format
                },
                ds.summary()
            ),
        )
    })?;
    if v.dims.len() != 2 {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "variable {:?} has dimensions ({}); expected 2 dimensions (y, x)",
                v.name,
                v.dims.join(", ")
            ),
        ));
    }
    Ok(v)
}

/// Read a NetCDF grid with a given backend (see the module docs for what is accepted).
pub fn read_netcdf_grid(path: &Path, backend: Backend) -> Result<Grid, BathymetryError> {
    let ds = read_netcdf_with(path, backend).map_err(from_netcdf)?;
    grid_from_dataset(path, &ds)
}

/// Build a grid from a NetCDF dataset already read (see [`read_netcdf_grid`]).
pub fn grid_from_dataset(path: &Path, ds: &NcDataset) -> Result<Grid, BathymetryError> {
    let var = find_data_var(path, ds)?;
    let coord = |dim: &str| -> Result<&NcVar, BathymetryError> {
        ds.vars
            .iter()
            .find(|c| c.name == dim && c.dims.len() == 1 && c.dims[0] == dim && c.kind.is_some())
            .ok_or_else(|| {
                BathymetryError::bad_file(
                    path,
                    None,
                    format!(
                        "dimension {dim:?} of variable {:?} has no coordinate variable {dim}({dim}); \
                         a grid needs its x and y (or lon and lat) coordinates",
                        var.name
                    ),
                )
            })
    };
    let c0 = coord(&var.dims[0])?;
    let c1 = coord(&var.dims[1])?;
    let (k0, k1) = (axis_kind(c0), axis_kind(c1));
    let is_x = |k: AxisKind| matches!(k, AxisKind::X | AxisKind::Lon);
    let is_y = |k: AxisKind| matches!(k, AxisKind::Y | AxisKind::Lat);
    // CF order is (y, x); swap only when the file says so.
    let transposed = is_x(k0) || is_y(k1);
    let (cy, cx, ky, kx) = if transposed {
        (c1, c0, k1, k0)
    } else {
        (c0, c1, k0, k1)
    };
    let geo_x = kx == AxisKind::Lon;
    let geo_y = ky == AxisKind::Lat;
    if geo_x != geo_y {
        return Err(BathymetryError::bad_file(
            path,
            None,
            format!(
                "coordinate variables {:?} and {:?} mix geographic degrees and projected units",
                cx.name, cy.name
            ),
        ));
    }
    let cvals = |c: &NcVar| -> Result<Vec<f64>, BathymetryError> {
        c.decoded().ok_or_else(|| {
            BathymetryError::bad_file(
                path,
                None,
                format!("coordinate {:?} could not be read", c.name),
            )
        })
    };
    let xv = cvals(cx)?;
    let yv = cvals(cy)?;
    let (x0, dx, nx, xdesc) = uniform(path, cx, &xv)?;
    let (y0, dy, ny, ydesc) = uniform(path, cy, &yv)?;

    let data = var.decoded().ok_or_else(|| {
        BathymetryError::bad_file(
            path,
            None,
            format!("variable {:?} could not be read", var.name),
        )
    })?;
    let positive = var
        .attr_text("positive")
        .map(|s| s.trim().to_ascii_lowercase());
    let sign = match positive.as_deref() {
        Some("up") => 1.0,
        Some("down") => -1.0,
        Some(other) => {
            return Err(BathymetryError::bad_file(
                path,
                None,
                format!(
                    "variable {:?}: attribute positive = {other:?}; expected \"up\" or \"down\"",
                    var.name
                ),
            ));
        }
        None => {
            let depthish = var.name.to_ascii_lowercase().contains("depth")
                || lower(var.attr_text("standard_name")).contains("depth");
            if depthish { -1.0 } else { 1.0 }
        }
    };
    let zscale = sign * metre_scale(path, var)?;
    // Element (j, i) in ascending y and x.
    let n1 = var.shape[1];
    let at = |j: usize, i: usize| -> f64 {
        let jf = if ydesc { ny - 1 - j } else { j };
        let i_f = if xdesc { nx - 1 - i } else { i };
        let (a, b) = if transposed { (i_f, jf) } else { (jf, i_f) };
        data[a * n1 + b]
    };
    let mut z = Array2::<f64>::from_elem((ny, nx), f64::NAN);
    for j in 0..ny {
        for i in 0..nx {
            z[(j, i)] = at(j, i) * zscale;
        }
    }
    let fill = |spec: GridSpec, crs: CoordinateSystem| {
        let mut g = Grid::nodata(spec, crs);
        for j in 0..ny {
            for i in 0..nx {
                let v = z[(j, i)];
                g.set(j, i, v.is_finite().then_some(v));
            }
        }
        g
    };
    if geo_x {
        let spec = GridSpec {
            x0_m: x0,
            y0_m: y0,
            dx_m: dx,
            dy_m: dy,
            nx,
            ny,
        };
        let degrees = fill(
            spec,
            CoordinateSystem {
                name: "geographic degrees".into(),
                projection_note: None,
            },
        );
        let geo = GeographicGrid {
            lon_deg: (0..nx).map(|i| degrees.x(i)).collect(),
            lat_deg: (0..ny).map(|j| degrees.y(j)).collect(),
            degrees,
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        return project_geographic(&geo, &name)
            .map_err(|m| BathymetryError::bad_file(path, None, m));
    }
    let sx = metre_scale(path, cx)?;
    let sy = metre_scale(path, cy)?;
    let spec = GridSpec {
        x0_m: x0 * sx,
        y0_m: y0 * sy,
        dx_m: dx * sx,
        dy_m: dy * sy,
        nx,
        ny,
    };
    Ok(fill(spec, crs_of(ds, var)))
}

fn crs_of(ds: &NcDataset, var: &NcVar) -> CoordinateSystem {
    let mut crs = CoordinateSystem::default();
    if let Some(name) = ds.global_text("coordinate_system") {
        crs.name = name.to_string();
    } else if let Some(gm) = var.attr_text("grid_mapping").and_then(|g| ds.var(g.trim())) {
        let text = ["crs_wkt", "spatial_ref", "epsg_code", "grid_mapping_name"]
            .iter()
            .find_map(|a| gm.attr(a))
            .map(|a| match a {
                NcAttr::Text(s) => s.clone(),
                NcAttr::Numbers(_, v) => format!("{v:?}"),
                NcAttr::Other => String::new(),
            });
        if let Some(t) = text {
            crs.name = t;
        }
    }
    crs.projection_note = ds.global_text("projection_note").map(str::to_string);
    crs
}

/// Write a grid as CF-1.8 NetCDF with a chosen format and backend, atomically.
///
/// Coordinate variables `x(x)`, `y(y)` (double, m, `axis`), data `elevation(y, x)` (double, m,
/// `positive = "up"`, `_FillValue` at no-data), global `title`, `source`, `history` from
/// `attrs`, `Conventions = "CF-1.8"`, `coordinate_system` (and `projection_note` when the grid
/// has one) from `grid.crs`.
pub fn write_netcdf_grid(
    path: &Path,
    grid: &Grid,
    attrs: &GridAttributes,
    format: NcFileFormat,
    backend: Backend,
) -> Result<(), BathymetryError> {
    super::format::check_writable(path, grid)?;
    let xs: Vec<f64> = (0..grid.nx()).map(|i| grid.x(i)).collect();
    let ys: Vec<f64> = (0..grid.ny()).map(|j| grid.y(j)).collect();
    let z = Array2::from_shape_fn((grid.ny(), grid.nx()), |(j, i)| {
        grid.get(j, i).unwrap_or(f64::NAN)
    });
    let mut global: Vec<(&str, &str)> = Vec::new();
    for (k, v) in [
        ("title", &attrs.title),
        ("source", &attrs.source),
        ("history", &attrs.history),
    ] {
        if !v.is_empty() {
            global.push((k, v));
        }
    }
    global.push(("coordinate_system", &grid.crs.name));
    if let Some(n) = &grid.crs.projection_note {
        global.push(("projection_note", n));
    }
    global.push((
        "comment",
        "Node-registered regular grid: x and y are node positions in metres (x east, y north); \
         elevation(y, x) is metres above the datum, positive up; depth = water level - elevation.",
    ));
    let vars = [CfVar {
        name: "elevation",
        units: "m",
        long_name: "bed elevation above the datum (positive up)",
        standard_name: None,
        data: z.view(),
    }];
    let mut ds =
        cf_grid_dataset(path, &xs, &ys, &vars, &global, NcKind::Double).map_err(from_netcdf)?;
    if let Some(v) = ds.vars.iter_mut().find(|v| v.name == "elevation") {
        v.attrs.insert(2, ("positive".into(), NcAttr::text("up")));
    }
    // The exact node spacing, so that a reader recovers it bit for bit (the coordinates alone
    // give it to a few ulp).
    for (name, step) in [("x", grid.dx_m), ("y", grid.dy_m)] {
        if let Some(v) = ds.vars.iter_mut().find(|v| v.name == name) {
            v.attrs.push(("spacing_m".into(), NcAttr::double(step)));
        }
    }
    write_netcdf_with(path, &ds, format, backend).map_err(from_netcdf)
}
