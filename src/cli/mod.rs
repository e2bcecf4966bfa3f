//! Subcommands, one file each. Every handler returns `Result<(), CliError>`.

pub mod common;

mod barrel;
mod grid;
mod photogrammetry;
mod pipeline;
mod refraction;
mod sample;
mod sph;
mod surface;
mod waves;

pub use common::CliError;

use clap::{Parser, Subcommand};

/// surfbreak: how waves break at a real site, from survey soundings to the barrel.
#[derive(Debug, Parser)]
#[command(name = "surfbreak", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run every stage for every scenario of a pipeline file.
    Run(pipeline::RunArgs),
    /// Join the results of sharded pipeline runs.
    Merge(pipeline::MergeArgs),
    /// Measure each fidelity preset's runtime against its error.
    Tradeoff(pipeline::TradeoffArgs),
    /// Grid scattered soundings onto a regular grid.
    Grid(grid::GridArgs),
    /// Sample a grid (bilinear) at points.
    Sample(sample::SampleArgs),
    /// Wave theory: dispersion, cnoidal, stream-function, solitary, elliptic functions.
    #[command(subcommand)]
    Waves(waves::WavesCommand),
    /// Refraction field and the orthogonal through the breaking peak.
    Refract(refraction::RefractArgs),
    /// Depth profile along an orthogonal.
    Profile(refraction::ProfileArgs),
    /// Run an SPH case.
    Sph(sph::SphArgs),
    /// Free surface of each frame of an SPH run.
    Surface(surface::SurfaceArgs),
    /// Fit Longuet-Higgins' cubic to barrel points.
    FitBarrel(barrel::FitBarrelArgs),
    /// Camera resection from ground control points.
    Resect(photogrammetry::ResectArgs),
    /// Project world points into the image.
    Project(photogrammetry::ProjectArgs),
    /// Rectify image points onto a plane or the vertical surface through an orthogonal.
    Rectify(photogrammetry::RectifyArgs),
}

/// Run the parsed command.
pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => pipeline::run(a),
        Command::Merge(a) => pipeline::merge(a),
        Command::Tradeoff(a) => pipeline::tradeoff(a),
        Command::Grid(a) => grid::grid(a),
        Command::Sample(a) => sample::sample(a),
        Command::Waves(c) => waves::run(c),
        Command::Refract(a) => refraction::refract(a),
        Command::Profile(a) => refraction::profile(a),
        Command::Sph(a) => sph::run(a),
        Command::Surface(a) => surface::run(a),
        Command::FitBarrel(a) => barrel::fit(a),
        Command::Resect(a) => photogrammetry::resect(a),
        Command::Project(a) => photogrammetry::project(a),
        Command::Rectify(a) => photogrammetry::rectify(a),
    }
}
