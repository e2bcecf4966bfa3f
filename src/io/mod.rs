//! File formats shared by several stages.

pub mod table;

pub use table::{Table, TableError};
