//! The integration test binary: one module per stage or issue, sharing `util`.

mod util;

mod barrel;
mod cli_contract;
mod surface;
