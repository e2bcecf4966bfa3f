//! Reading and writing grids by file extension: `.nc` (CF NetCDF), `.asc` (ESRI ASCII grid),
//! `.csv` (`x,y,elevation`).

use std::path::Path;

use super::{BathymetryError, Grid};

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

/// Read a grid; the format follows the extension.
pub fn read_grid(path: &Path) -> Result<Grid, BathymetryError> {
    Err(BathymetryError::invalid(
        path.display().to_string(),
        "reading grids is not implemented yet (issue 2)",
    ))
}

/// Write a grid atomically; the format follows the extension. Fails before touching the
/// target on an unknown extension.
pub fn write_grid(
    path: &Path,
    _grid: &Grid,
    _attrs: &GridAttributes,
) -> Result<(), BathymetryError> {
    Err(BathymetryError::invalid(
        path.display().to_string(),
        "writing grids is not implemented yet (issue 2)",
    ))
}
