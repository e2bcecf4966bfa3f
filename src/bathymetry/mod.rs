//! Gridded bathymetry from survey soundings (BRIEF section 2).
//!
//! - [`Grid`]: a regular grid of elevations (metres, positive up, relative to the datum)
//!   with an explicit no-data mask and a named coordinate system.
//! - Readers and writers for soundings CSV, ESRI ASCII grids, CSV grids and CF NetCDF.
//! - Gridding of scattered soundings (linear on a Delaunay triangulation by default):
//!   [`grid_soundings`], which leaves cells far from data as no-data.
//! - The default site: a synthetic Whangamata-like ebb-tidal delta ([`SyntheticDelta`]).
//!
//! Elevations are z up; depth = water level - elevation (CONTRACT.md).

mod ascii_grid;
mod csv_grid;
mod error;
mod format;
pub mod geographic;
mod grid;
mod gridding;
mod netcdf_grid;
mod site;
mod soundings;

pub use error::BathymetryError;
pub use format::{GridAttributes, GridFormat, read_grid, write_grid};
pub use grid::{Bounds, CoordinateSystem, Grid, GridSpec};
pub use gridding::{
    GridParams, Gridded, GriddingMethod, GriddingReport, MAX_GRID_NODES, grid_soundings,
};
pub use netcdf_grid::{ELEVATION_NAMES, grid_from_dataset, read_netcdf_grid, write_netcdf_grid};
pub use site::{DEFAULT_SITE_COMMAND, SplitMix64, SurveyPlan, SyntheticDelta, soundings_csv};
pub use soundings::{Sounding, SoundingParams, Soundings, read_soundings, read_soundings_with};
