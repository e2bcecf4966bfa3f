//! File formats shared by several stages.

pub mod netcdf;
pub mod table;

pub use netcdf::{CfVar, NetcdfError, write_cf_grid};
pub use table::{Table, TableError};
