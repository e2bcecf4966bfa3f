//! The run driver: steps a [`Case`] to its end time, writing outputs on a schedule
//! (frames, energy.csv, diagnostics.csv, the case's diagnostic file, a checkpoint), with an
//! optional progress bar. On divergence it writes the last good frame and a report.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::cases::Case;
use super::checkpoint::{self, RunState};
use super::diagnostics::diagnostics;
use super::energy::{EnergyRow, energy};
use super::{SphError, vtk};

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output directory; `None` writes nothing (benchmarks).
    pub out_dir: Option<PathBuf>,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// What a run reports.
#[derive(Debug, Clone, Default)]
pub struct RunSummary {
    /// Fluid particles.
    pub particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Steps taken in this invocation.
    pub steps: u64,
    /// Wall-clock time of the stepping, s.
    pub wall_s: f64,
    /// Fluid particles times steps per wall-clock second.
    pub particle_steps_per_s: f64,
    /// CPU time of the process during the stepping (all threads), s; `None` where
    /// `/proc/self/stat` is not available. On a shared machine this, not `wall_s`, measures the
    /// code's speed.
    pub cpu_s: Option<f64>,
    /// Final simulated time, s.
    pub t_s: f64,
    /// Accumulated outputs (also what was written).
    pub state: RunState,
    /// The case's scalars.
    pub scalars: serde_json::Map<String, serde_json::Value>,
}

fn csv_text(header: &str, rows: impl Iterator<Item = Vec<f64>>) -> String {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        // a value that is not defined (e.g. no bed layer under the crest) is an empty field,
        // never NaN in a table
        let line: Vec<String> = r
            .iter()
            .map(|v| {
                if v.is_finite() {
                    format!("{v:e}")
                } else {
                    String::new()
                }
            })
            .collect();
        let _ = writeln!(s, "{}", line.join(","));
    }
    s
}

/// Record one output (tables, and files when `out` is set).
fn output(case: &Case, rs: &mut RunState, out: Option<&Path>) -> Result<(), SphError> {
    let w = &case.world;
    rs.energy.push(energy(w).values());
    let d = diagnostics(w);
    rs.diag.push([
        w.t_s,
        d.clustering_fraction,
        d.rho_min_kg_m3,
        d.rho_max_kg_m3,
        d.penetrated as f64,
    ]);
    if let Some(r) = case.observe() {
        rs.probe.push(r);
    }
    let k = rs.n_out;
    rs.n_out += 1;
    if let Some(dir) = out {
        vtk::write_frame(&dir.join("frames").join(format!("frame_{k:05}.vtk")), w)?;
        write_tables(case, rs, dir)?;
        checkpoint::write(
            &dir.join("checkpoint.bin"),
            &case.name,
            &case.overrides,
            w,
            rs,
        )?;
    }
    Ok(())
}

fn write_tables(case: &Case, rs: &RunState, dir: &Path) -> Result<(), SphError> {
    crate::output::write_atomic(
        dir.join("energy.csv"),
        csv_text(EnergyRow::HEADER, rs.energy.iter().map(|r| r.to_vec())).as_bytes(),
    )?;
    crate::output::write_atomic(
        dir.join("diagnostics.csv"),
        csv_text(
            "t_s,clustering_fraction,rho_min_kg_m3,rho_max_kg_m3,penetrated",
            rs.diag.iter().map(|r| r.to_vec()),
        )
        .as_bytes(),
    )?;
    if let Some((name, header)) = case.diag_file() {
        crate::output::write_atomic(
            dir.join(name),
            csv_text(header, rs.probe.iter().cloned()).as_bytes(),
        )?;
    }
    for (name, text) in case.probe.extra_files(&case.world, &rs.probe) {
        crate::output::write_atomic(dir.join(name), text.as_bytes())?;
    }
    Ok(())
}

/// Run `case` to `params.t_end_s` (or `max_steps`), continuing from `resume` when given.
pub fn run(
    case: &mut Case,
    opts: &RunOptions,
    resume: Option<RunState>,
) -> Result<RunSummary, SphError> {
    let out = opts.out_dir.as_deref();
    let mut rs = resume.unwrap_or_default();
    let every = case.world.params.output_every_s;
    let t_end = case.world.params.t_end_s;
    let max_steps = case.world.params.max_steps;
    if rs.n_out == 0 {
        output(case, &mut rs, out)?;
    }
    let bar = if opts.progress {
        let b = indicatif::ProgressBar::with_draw_target(
            Some(1000),
            indicatif::ProgressDrawTarget::stderr(),
        );
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} t = {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let n = case.world.n_fluid();
    let start = Instant::now();
    let cpu0 = process_cpu_s();
    let mut steps = 0u64;
    while case.world.t_s < t_end && (max_steps == 0 || steps < max_steps) {
        if let Err(e) = case.world.step() {
            if let Some(dir) = out {
                // the world holds the last good state
                let _ = vtk::write_frame(&dir.join("frames").join("last_good.vtk"), &case.world);
                let _ = crate::output::write_atomic(
                    dir.join("divergence.txt"),
                    format!("{e}\n").as_bytes(),
                );
            }
            if let Some(b) = &bar {
                b.abandon();
            }
            return Err(e);
        }
        steps += 1;
        // outputs on the schedule t_k = k * every (a relative 1e-9 slack so that an end time on
        // the schedule gets its output in the loop)
        if case.world.t_s >= every * rs.n_out as f64 * (1.0 - 1e-9) {
            output(case, &mut rs, out)?;
        }
        if let Some(b) = &bar
            && steps.is_multiple_of(20)
        {
            let el = start.elapsed().as_secs_f64();
            b.set_position(((case.world.t_s / t_end) * 1000.0) as u64);
            b.set_message(format!(
                "{:.4} s of {:.4} s, {:.0} steps/s",
                case.world.t_s,
                t_end,
                steps as f64 / el.max(1e-9)
            ));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu_s = match (cpu0, process_cpu_s()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // an end off the output schedule: keep a checkpoint of the final state, but add no rows,
    // so that a run resumed from it writes exactly what an uninterrupted run writes
    let last_t = rs.energy.last().map(|r| r[0]).unwrap_or(f64::NAN);
    if last_t != case.world.t_s
        && let Some(dir) = out
    {
        checkpoint::write(
            &dir.join("checkpoint.bin"),
            &case.name,
            &case.overrides,
            &case.world,
            &rs,
        )?;
    }
    let mut probe_rows = rs.probe.clone();
    if last_t != case.world.t_s
        && let Some(r) = case.observe()
    {
        probe_rows.push(r);
    }
    let scalars = case.scalars(&probe_rows);
    Ok(RunSummary {
        particles: n,
        boundary_particles: case.world.bound.len(),
        steps,
        wall_s: wall,
        particle_steps_per_s: if wall > 0.0 {
            n as f64 * steps as f64 / wall
        } else {
            0.0
        },
        cpu_s,
        t_s: case.world.t_s,
        state: rs,
        scalars,
    })
}

/// Rebuild the case of a checkpoint (with `extra` overrides after the stored ones) and load
/// its state.
pub fn resume_case(path: &Path, extra: &[(String, String)]) -> Result<(Case, RunState), SphError> {
    let (name, mut overrides, bytes) = checkpoint::read_header(path)?;
    overrides.extend_from_slice(extra);
    let mut case = super::cases::build_case(&name, &overrides)?;
    let rs = checkpoint::restore(path, &bytes, &mut case.world)?;
    Ok((case, rs))
}

/// User + system CPU time of this process, s, from `/proc/self/stat` (Linux; clock ticks of
/// 1/100 s, the kernel's USER_HZ on every mainstream Linux build).
pub fn process_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // fields after the parenthesised command name; utime and stime are fields 14 and 15
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ut: f64 = f.get(11)?.parse().ok()?;
    let st: f64 = f.get(12)?.parse().ok()?;
    Some((ut + st) / 100.0)
}
