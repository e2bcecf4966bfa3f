//! CF NetCDF files of 2D fields on a regular x/y grid (used by every stage that writes fields).
//!
//! A pure-Rust path (netcdf-reader / netcdf-writer) is always built; the `netcdf-c` feature
//! adds the georust binding to the reference C library. Filled by issue 2.

use std::path::{Path, PathBuf};

use ndarray::ArrayView2;

/// Errors reading or writing NetCDF.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NetcdfError {
    /// The file's content is not what a CF grid needs; the message names the variable or attribute.
    #[error("{}: {message}", path.display())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Reading or writing failed below the format level.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error, as text.
        message: String,
    },
    /// Writing the output failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl crate::ErrorClass for NetcdfError {
    fn is_bad_input(&self) -> bool {
        match self {
            NetcdfError::BadFile { .. } => true,
            NetcdfError::Io { .. } => false,
            NetcdfError::Output(e) => crate::ErrorClass::is_bad_input(e),
        }
    }
}

/// One 2D data variable `name(y, x)` of a CF file.
#[derive(Debug, Clone)]
pub struct CfVar<'a> {
    /// Variable name, e.g. `wave_height`.
    pub name: &'a str,
    /// CF `units`, e.g. `m`, `degree`, `rad m-1`, `1`.
    pub units: &'a str,
    /// CF `long_name`.
    pub long_name: &'a str,
    /// CF `standard_name`, where one exists.
    pub standard_name: Option<&'a str>,
    /// Values, shape (ny, nx); non-finite values are written as `_FillValue`.
    pub data: ArrayView2<'a, f64>,
}

/// Write `vars` on the grid `x_m` (nx) by `y_m` (ny) as a CF-1.8 NetCDF file, atomically.
/// `global` are extra global attributes (`title`, `source`, `history`, `comment`, ...).
pub fn write_cf_grid(
    path: &Path,
    x_m: &[f64],
    y_m: &[f64],
    vars: &[CfVar<'_>],
    global: &[(&str, &str)],
) -> Result<(), NetcdfError> {
    let _ = (x_m, y_m, vars, global);
    Err(NetcdfError::Io {
        path: path.to_path_buf(),
        message: "NetCDF writing is not implemented yet (issue 2)".into(),
    })
}
