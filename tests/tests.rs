//! The integration test binary: one module per stage or issue, sharing `util`.

mod util;

mod bathymetry_grid;
mod cli_contract;
