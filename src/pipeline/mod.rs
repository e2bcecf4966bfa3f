//! The whole chain per swell scenario, driven by a pipeline TOML file (issue 9).
//!
//! Built so far: reading and validating the pipeline file ([`Pipeline`]). The orchestration
//! runs the stages that exist and lists those still missing.

pub mod config;
mod error;
pub mod run;

pub use config::{Pipeline, SiteSource, Swell};
pub use error::PipelineError;
pub use run::{RunSummary, run_pipeline};
