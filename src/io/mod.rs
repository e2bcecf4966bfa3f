//! File formats shared by several stages.

pub mod netcdf;
pub mod table;

pub use netcdf::{
    Backend, CfVar, CfWriteOptions, NcAttr, NcDataset, NcFileFormat, NcKind, NcVar, NetcdfError,
    read_netcdf, read_netcdf_with, write_cf_grid, write_cf_grid_with, write_netcdf,
    write_netcdf_with,
};
pub use table::{Table, TableError};
