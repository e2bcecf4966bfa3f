//! `surfbreak sph` (CONTRACT.md, stage commands).

use std::path::PathBuf;

use clap::Args;
use surfbreak::sph::{self, run::RunOptions};

use super::CliError;
use super::common::print_json;

/// Arguments of `surfbreak sph`.
#[derive(Debug, Args)]
pub struct SphArgs {
    /// A case file (CASE.toml: `case = "NAME"` and a `[set]` table of KEY = value); or use --case.
    pub case_file: Option<PathBuf>,
    /// A built-in case: hydrostatic, elliptic-drop, dambreak, seiche, solitary-tank,
    /// cnoidal-tank, cnoidal-channel (periodic), plane-beach, synolakis, profile.
    #[arg(long)]
    pub case: Option<String>,
    /// Override a case parameter, KEY=VALUE (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue from a checkpoint.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// Run without output and report speed.
    #[arg(long)]
    pub bench: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

fn parse_sets(sets: &[String]) -> Result<Vec<(String, String)>, CliError> {
    sets.iter()
        .map(|s| {
            s.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .filter(|(k, _)| !k.is_empty())
                .ok_or_else(|| CliError::input(format!("--set {s:?}: expected KEY=VALUE")))
        })
        .collect()
}

fn read_case_file(path: &PathBuf) -> Result<(String, Vec<(String, String)>), CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    let mut name = None;
    let mut sets = Vec::new();
    for (k, v) in &table {
        match (k.as_str(), v) {
            ("case", toml::Value::String(s)) => name = Some(s.clone()),
            ("set", toml::Value::Table(t)) => {
                for (sk, sv) in t {
                    let val = match sv {
                        toml::Value::String(s) => s.clone(),
                        toml::Value::Integer(i) => i.to_string(),
                        toml::Value::Float(f) => f.to_string(),
                        toml::Value::Boolean(b) => b.to_string(),
                        _ => {
                            return Err(CliError::input(format!(
                                "{}: set.{sk}: expected a string or a number",
                                path.display()
                            )));
                        }
                    };
                    sets.push((sk.clone(), val));
                }
            }
            _ => {
                return Err(CliError::input(format!(
                    "{}: unknown key {k:?}; expected `case = \"NAME\"` and a [set] table",
                    path.display()
                )));
            }
        }
    }
    let name = name
        .ok_or_else(|| CliError::input(format!("{}: missing `case = \"NAME\"`", path.display())))?;
    Ok((name, sets))
}

/// `surfbreak sph`.
pub fn run(args: SphArgs) -> Result<(), CliError> {
    let cli_sets = parse_sets(&args.set)?;
    let (mut case, resume) = if let Some(ck) = &args.resume {
        let (case, rs) = sph::run::resume_case(ck, &cli_sets)?;
        (case, Some(rs))
    } else {
        let (name, mut sets) = match (&args.case_file, &args.case) {
            (Some(f), None) => read_case_file(f)?,
            (None, Some(c)) => (c.clone(), Vec::new()),
            (Some(_), Some(_)) => {
                return Err(CliError::input("give either CASE.toml or --case, not both"));
            }
            (None, None) => {
                return Err(CliError::input("sph: give --case NAME or a CASE.toml file"));
            }
        };
        sets.extend(cli_sets);
        if args.bench && !sets.iter().any(|(k, _)| k == "max_steps") {
            // a benchmark measures speed: a fixed number of full steps, no output
            sets.push(("max_steps".into(), "200".into()));
        }
        (sph::build_case(&name, &sets)?, None)
    };
    let out = if args.bench {
        None
    } else {
        Some(
            args.out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out").join(&case.name)),
        )
    };
    let opts = RunOptions {
        out_dir: out.clone(),
        progress: !args.bench,
    };
    let summary = sph::run(&mut case, &opts, resume)?;
    if args.json {
        let mut m = serde_json::Map::new();
        m.insert("case".into(), case.name.clone().into());
        m.insert("particles".into(), summary.particles.into());
        m.insert(
            "boundary_particles".into(),
            summary.boundary_particles.into(),
        );
        m.insert("steps".into(), summary.steps.into());
        m.insert("wall_s".into(), summary.wall_s.into());
        m.insert(
            "particle_steps_per_s".into(),
            summary.particle_steps_per_s.into(),
        );
        m.insert("t_s".into(), summary.t_s.into());
        // what a step costs: particle-steps compare across integrators (and codes) only at
        // the same number of rate evaluations per step
        m.insert("evaluations".into(), case.world.evaluations.into());
        if let Some(c) = summary.cpu_s {
            m.insert("cpu_s".into(), c.into());
            if c > 0.0 {
                let ps = summary.particles as f64 * summary.steps as f64 / c;
                m.insert("particle_steps_per_cpu_s".into(), ps.into());
            }
        }
        m.insert("dp_m".into(), case.world.params.dp_m.into());
        m.insert("c0_m_s".into(), case.world.consts.eos.c0.into());
        if case.world.consts.lj_d > 0.0 {
            // the ghost walls' strength D, given or derived (BRIEF eq. 20)
            m.insert("lj_strength_m2_s2".into(), case.world.consts.lj_d.into());
        }
        // particle-steps at which a droplet's tension was released (sph::droplets)
        m.insert("droplet_resets".into(), case.world.droplet_resets.into());
        for (k, v) in summary.scalars {
            m.insert(k, v);
        }
        print_json(&serde_json::Value::Object(m))?;
    } else {
        eprintln!(
            "{}: {} fluid + {} boundary particles, {} steps to t = {:.6} s in {:.2} s ({:.3e} particle-steps/s){}",
            case.name,
            summary.particles,
            summary.boundary_particles,
            summary.steps,
            summary.t_s,
            summary.wall_s,
            summary.particle_steps_per_s,
            out.map(|o| format!(", output in {}", o.display()))
                .unwrap_or_default()
        );
        eprintln!("  droplet_resets = {}", case.world.droplet_resets);
        for (k, v) in summary.scalars {
            eprintln!("  {k} = {v}");
        }
    }
    Ok(())
}
