//! Reading and writing grids by file extension: `.nc` (CF NetCDF), `.asc` (ESRI ASCII grid),
//! `.csv` (`x,y,elevation`).
//!
//! - [`read_grid`] picks the reader from the extension (`.nc`, also `.nc4` and `.cdf`; `.asc`;
//!   `.csv`). The NetCDF reader accepts files written by other tools (see
//!   [`read_netcdf_grid`](super::read_netcdf_grid)); lat/lon grids come back in local metres with
//!   `crs.projection_note` saying how.
//! - [`write_grid`] checks the extension before touching anything, builds the whole file in
//!   memory (or through the NetCDF library at a temporary path) and renames it onto the target
//!   ([`crate::output`]): a failed write never leaves a partial file or clobbers a good one.

use std::path::Path;

use super::{BathymetryError, Grid};
use crate::io::netcdf::{Backend, NcFileFormat};
use crate::output::OutputError;

/// Descriptive attributes written with a grid (NetCDF global attributes, comments in CSV).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GridAttributes {
    /// A title, e.g. "Whangamata-like ebb-tidal delta (SYNTHETIC)".
    pub title: String,
    /// Where the data came from and how it was made.
    pub source: String,
    /// Free-form history / processing notes.
    pub history: String,
}

/// The grid file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridFormat {
    /// CF NetCDF (`.nc`).
    Netcdf,
    /// ESRI ASCII grid (`.asc`).
    EsriAscii,
    /// CSV `x,y,elevation` (`.csv`).
    Csv,
}

const EXPECTED: &str = ".nc, .asc or .csv";

fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

impl GridFormat {
    /// The format a path's extension names (case-insensitive), for reading.
    pub fn for_reading(path: &Path) -> Option<Self> {
        match extension(path).as_str() {
            "nc" | "nc4" | "cdf" | "netcdf" => Some(GridFormat::Netcdf),
            "asc" => Some(GridFormat::EsriAscii),
            "csv" => Some(GridFormat::Csv),
            _ => None,
        }
    }

    /// The format a path's extension names, for writing (`.nc`, `.asc`, `.csv`), or
    /// [`OutputError::UnknownExtension`].
    pub fn for_writing(path: &Path) -> Result<Self, OutputError> {
        match extension(path).as_str() {
            "nc" => Ok(GridFormat::Netcdf),
            "asc" => Ok(GridFormat::EsriAscii),
            "csv" => Ok(GridFormat::Csv),
            ext => Err(OutputError::UnknownExtension {
                path: path.to_path_buf(),
                ext: ext.to_string(),
                expected: EXPECTED.into(),
            }),
        }
    }
}

/// A grid's geometry must be finite with positive spacing, and its mask the shape of its data,
/// before anything is written.
pub(crate) fn check_writable(path: &Path, grid: &Grid) -> Result<(), BathymetryError> {
    let bad =
        |m: String| BathymetryError::invalid(format!("grid written to {}", path.display()), m);
    if !(grid.x0_m.is_finite() && grid.y0_m.is_finite()) {
        return Err(bad(format!(
            "origin ({}, {}) is not finite",
            grid.x0_m, grid.y0_m
        )));
    }
    if !(grid.dx_m.is_finite() && grid.dx_m > 0.0 && grid.dy_m.is_finite() && grid.dy_m > 0.0) {
        return Err(bad(format!(
            "spacing dx = {}, dy = {} must be finite and positive",
            grid.dx_m, grid.dy_m
        )));
    }
    if grid.valid.dim() != grid.elevation_m.dim() || grid.nx() == 0 || grid.ny() == 0 {
        return Err(bad(format!(
            "elevation has shape {:?} and the mask {:?}; both must be the same, non-empty",
            grid.elevation_m.dim(),
            grid.valid.dim()
        )));
    }
    if let Some(((j, i), _)) = grid
        .elevation_m
        .indexed_iter()
        .find(|(k, z)| grid.valid[*k] && !z.is_finite())
    {
        return Err(bad(format!(
            "node (row {j}, column {i}) is marked valid but not finite"
        )));
    }
    Ok(())
}

/// Read a grid; the format follows the extension.
pub fn read_grid(path: &Path) -> Result<Grid, BathymetryError> {
    let format = GridFormat::for_reading(path).ok_or_else(|| {
        BathymetryError::bad_file(
            path,
            None,
            format!(
                "unknown grid extension {:?}; expected {EXPECTED}",
                extension(path)
            ),
        )
    })?;
    match format {
        GridFormat::Netcdf => super::netcdf_grid::read_netcdf_grid(path, Backend::default()),
        GridFormat::EsriAscii => super::ascii_grid::read_ascii_grid(path),
        GridFormat::Csv => super::csv_grid::read_csv_grid(path),
    }
}

/// Write a grid atomically; the format follows the extension. Fails before touching the
/// target on an unknown extension.
pub fn write_grid(path: &Path, grid: &Grid, attrs: &GridAttributes) -> Result<(), BathymetryError> {
    let format = GridFormat::for_writing(path)?;
    check_writable(path, grid)?;
    match format {
        GridFormat::Netcdf => super::netcdf_grid::write_netcdf_grid(
            path,
            grid,
            attrs,
            NcFileFormat::Classic,
            Backend::default(),
        ),
        GridFormat::EsriAscii => {
            let text = super::ascii_grid::ascii_grid_text(grid);
            crate::output::write_atomic(path, text.as_bytes())?;
            Ok(())
        }
        GridFormat::Csv => {
            let text = super::csv_grid::csv_grid_text(grid, attrs);
            crate::output::write_atomic(path, text.as_bytes())?;
            Ok(())
        }
    }
}
