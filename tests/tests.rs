//! The integration test binary: one module per stage or issue, sharing `util`.

mod util;

mod cli_contract;
mod sph;
