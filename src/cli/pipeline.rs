//! `surfbreak run`, `merge` and `tradeoff` (CONTRACT.md, pipeline).

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `surfbreak run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Pipeline file.
    #[arg(default_value = "pipelines/whangamata.toml")]
    pub pipeline: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Run only these scenarios (repeatable).
    #[arg(long)]
    pub scenario: Vec<String>,
    /// Fidelity preset: draft, standard or fine.
    #[arg(long)]
    pub fidelity: Option<String>,
    /// Run shard I of N (1-based), e.g. 2/4.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `surfbreak merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard output directories.
    pub dirs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// Arguments of `surfbreak tradeoff`.
#[derive(Debug, Args)]
pub struct TradeoffArgs {
    /// Output directory.
    #[arg(long, default_value = "tradeoff")]
    pub out: PathBuf,
}

/// `surfbreak run`: the stages that exist, then the list of those still missing.
pub fn run(args: RunArgs) -> Result<(), CliError> {
    if !args.scenario.is_empty() || args.fidelity.is_some() || args.shard.is_some() {
        return Err(CliError::not_implemented(
            "run --scenario/--fidelity/--shard",
            9,
        ));
    }
    let pipeline = surfbreak::pipeline::Pipeline::load(&args.pipeline)?;
    let s = surfbreak::pipeline::run_pipeline(&pipeline, &args.out)?;
    eprintln!(
        "{}: {} swell scenarios; site gridded to {} ({} x {} nodes, {} no-data)",
        args.pipeline.display(),
        s.scenarios,
        s.grid_path.display(),
        s.grid_shape.0,
        s.grid_shape.1,
        s.nodata_cells
    );
    let broke = s.peaks.iter().filter(|p| p.peak.is_some()).count();
    match s.mean_peak_m {
        Some((x, y)) => eprintln!(
            "  {broke} of {} swells break on the grid; mean peak at x = {x:.1} m, y = {y:.1} m",
            s.scenarios
        ),
        None => eprintln!("  no swell breaks on the grid: no peak orthogonals"),
    }
    if let Some(p) = s.profiles.first() {
        let secs: Vec<String> = p.sections.iter().map(|x| format!("1:{:.0}", x.2)).collect();
        eprintln!(
            "  {}: peak orthogonal {:.0} m long, mean peak {:.0} m along it, slope sections {}",
            p.name,
            p.orthogonal_length_m,
            p.peak_s_m,
            secs.join(", ")
        );
    }
    for (stage, secs) in &s.stages_run {
        eprintln!("  done: {stage} ({secs:.2} s)");
    }
    for (stage, issue) in &s.stages_missing {
        eprintln!("  not implemented yet: {stage} (issue {issue})");
    }
    if args.json {
        super::common::print_json(&serde_json::json!({
            "scenarios": s.scenarios,
            "grid": s.grid_path,
            "nx": s.grid_shape.0,
            "ny": s.grid_shape.1,
            "nodata_cells": s.nodata_cells,
            "breaking_swells": broke,
            "mean_peak_x_m": s.mean_peak_m.map(|p| p.0),
            "mean_peak_y_m": s.mean_peak_m.map(|p| p.1),
            "profiles": s.profiles.iter().map(|p| serde_json::json!({
                "scenario": p.name,
                "orthogonal_length_m": p.orthogonal_length_m,
                "peak_s_m": p.peak_s_m,
                "break_gradient": p.break_gradient,
                "sections": p.sections.iter().map(|x| serde_json::json!({"s_start_m": x.0, "s_end_m": x.1, "gradient": x.2})).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "stages_run": s.stages_run.iter().map(|(n, t)| serde_json::json!({"stage": n, "wall_s": t})).collect::<Vec<_>>(),
            "stages_missing": s.stages_missing.iter().map(|(n, i)| serde_json::json!({"stage": n, "issue": i})).collect::<Vec<_>>(),
        }))?;
    }
    Ok(())
}

/// `surfbreak merge`.
pub fn merge(_args: MergeArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("merge", 9))
}

/// `surfbreak tradeoff`.
pub fn tradeoff(_args: TradeoffArgs) -> Result<(), CliError> {
    Err(CliError::not_implemented("tradeoff", 9))
}
