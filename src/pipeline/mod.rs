//! The whole chain per swell scenario, driven by a pipeline TOML file (issue 9).

mod error;

pub use error::PipelineError;
