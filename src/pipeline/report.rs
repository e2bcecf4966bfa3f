//! The Markdown report of a study (`DIR/report.md`): run, stage times, the swells' breaking,
//! the SPH scenarios' barrels against the field table and Mead and Black (BRIEF eq. 28),
//! failed scenarios with their diagnosis, the stability matrix when one was run, the figures.

use std::fmt::Write as _;
use std::path::Path;

use super::figures::Figure;
use super::run::Study;
use super::summary::{Range, SummaryRow};

fn f(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "–".into(),
    }
}

fn b(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "yes",
        Some(false) => "no",
        None => "–",
    }
}

fn range_of(rows: &[SummaryRow], get: impl Fn(&SummaryRow) -> Option<f64>) -> String {
    let v: Vec<f64> = rows
        .iter()
        .filter_map(&get)
        .filter(|x| x.is_finite())
        .collect();
    match Range::of(&v) {
        Some(r) => format!("{:.3} | {:.3} | {:.3} | {}", r.min, r.mean, r.max, v.len()),
        None => "– | – | – | 0".into(),
    }
}

/// The report text. Tables escape `|` in diagnoses.
pub fn report_markdown(out: &Path, study: &Study, figures: &[Figure]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# surfbreak study: {}\n", study.pipeline.display());
    let _ = writeln!(
        s,
        "Preset **{}**; site grid {} x {} nodes at {} m ({} no-data); {} of {} swells break on the grid; \
         {} scenario(s) in this output{}; wall time {:.1} s.\n",
        study.fidelity.name(),
        study.grid_shape.0,
        study.grid_shape.1,
        study.cell_m,
        study.nodata_cells,
        study.breaking_swells,
        study.scenarios_all.len(),
        study.rows.len(),
        study
            .shard
            .map(|(i, n)| format!(" (shard {i}/{n})"))
            .unwrap_or_default(),
        study.wall_s
    );
    match study.mean_peak_m {
        Some((x, y)) => {
            let _ = writeln!(
                s,
                "Mean breaking peak (BRIEF section 3): x = {x:.1} m, y = {y:.1} m.\n"
            );
        }
        None => {
            let _ = writeln!(s, "No swell breaks on the grid: no mean peak.\n");
        }
    }
    let _ = writeln!(
        s,
        "## Stages\n\n| stage | wall time (s) | computed | from cache |\n|---|---|---|---|"
    );
    for st in &study.stages {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {} |",
            st.stage, st.wall_s, st.computed, st.cached
        );
    }
    let _ = writeln!(
        s,
        "\n## Breaking of the swells (all scenarios of this output)\n\n| quantity | min | mean | max | scenarios |\n|---|---|---|---|---|"
    );
    for (name, get) in [
        (
            "peak depth (m)",
            (|r: &SummaryRow| r.peak_depth_m) as fn(&SummaryRow) -> Option<f64>,
        ),
        ("wave height at the peak H_b (m)", |r| r.peak_wave_height_m),
        ("orthogonal length (m)", |r| r.orthogonal_length_m),
        ("mean peak along the orthogonal, s (m)", |r| r.peak_s_m),
        ("seabed gradient at the break, G of 1:G", |r| {
            r.break_gradient
        }),
        ("Iribarren number xi_b (BRIEF eq. 7)", |r| r.iribarren),
        ("Mead and Black l/w (BRIEF eq. 28)", |r| {
            r.mead_black_l_over_w
        }),
    ] {
        let _ = writeln!(s, "| {name} | {} |", range_of(&study.rows, get));
    }
    let mut types: Vec<(String, usize)> = Vec::new();
    for r in &study.rows {
        let t = if r.breaker_type.is_empty() {
            "–".to_string()
        } else {
            r.breaker_type.clone()
        };
        match types.iter_mut().find(|x| x.0 == t) {
            Some(x) => x.1 += 1,
            None => types.push((t, 1)),
        }
    }
    let _ = writeln!(
        s,
        "\nBreaker types from the Iribarren bands: {}.\n",
        types
            .iter()
            .map(|(t, n)| format!("{t} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    );

    let _ = writeln!(s, "## Field barrels\n");
    match &study.field {
        Some(fs) => {
            let _ = writeln!(
                s,
                "Table `{}`: {} barrels; l/w {:.2} (range {:.2}-{:.2}), theta {:.1} deg (range {:.1}-{:.1}), H {:.2} m (range {:.2}-{:.2}). \
                 BRIEF section 7's field mean: l/w 3.31, theta 47 deg.\n",
                fs.path.display(),
                fs.barrels.len(),
                fs.l_over_w.mean,
                fs.l_over_w.min,
                fs.l_over_w.max,
                fs.theta_deg.mean,
                fs.theta_deg.min,
                fs.theta_deg.max,
                fs.height_m.mean,
                fs.height_m.min,
                fs.height_m.max
            );
        }
        None => {
            let _ = writeln!(
                s,
                "No field table in the pipeline (`[field] table`): no comparison.\n"
            );
        }
    }

    let _ = writeln!(
        s,
        "## SPH scenarios: simulated barrels against the field and Mead and Black\n\n\
         Mead and Black's regression is a reference, not a truth (BRIEF section 7). \
         Agreement: the part of the fitted loop near a barrel point and the part of the points \
         near the loop (a fit is kept at 0.8 and 0.85 or more, docs/barrel.md). \
         l/w range: over the barrel and the checks of it that pass (the same frame with the \
         colour grid half a cell off, the frames before and after), with how many passed.\n\n\
         | scenario | status | H_b sim (m) | l (m) | w (m) | theta (deg) | l/w | l/w range (checks) | agreement (loop, points) | l/w in field range | theta in field range | field l/w mean | Mead-Black l/w (G) | runtime (s) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let sph: Vec<&SummaryRow> = study.rows.iter().filter(|r| r.sph == "run").collect();
    for r in &sph {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {}, {} | {} | {} | {} | {} ({}) | {:.1} |",
            r.scenario,
            r.status,
            f(r.sim_height_m, 2),
            f(r.sim_l_m, 2),
            f(r.sim_w_m, 2),
            f(r.sim_theta_deg, 1),
            f(r.sim_l_over_w, 2),
            match (r.sim_l_over_w_lo, r.sim_l_over_w_hi, r.sim_l_over_w_checks) {
                (Some(lo), Some(hi), Some(n)) => format!("{lo:.2} to {hi:.2} ({n} of 3)"),
                _ => "–".into(),
            },
            f(r.sim_loop_covered, 2),
            f(r.sim_points_on_loop, 2),
            b(r.sim_l_over_w_in_field_range),
            b(r.sim_theta_in_field_range),
            f(r.field_l_over_w_mean, 2),
            f(r.mead_black_l_over_w, 2),
            f(r.break_gradient, 0),
            r.runtime_s
        );
    }
    if sph.is_empty() {
        let _ = writeln!(s, "| (none in this output) | | | | | | | | | | | | | |");
    }
    let failed: Vec<&SummaryRow> = study.rows.iter().filter(|r| r.status == "failed").collect();
    let _ = writeln!(s, "\n## Failed scenarios\n");
    if failed.is_empty() {
        let _ = writeln!(s, "None.\n");
    } else {
        let _ = writeln!(s, "| scenario | diagnosis |\n|---|---|");
        for r in failed {
            let _ = writeln!(
                s,
                "| {} | {} |",
                r.scenario,
                r.diagnosis.replace('|', "\\|")
            );
        }
        let _ = writeln!(s);
    }
    if let Ok(t) = std::fs::read_to_string(out.join("stability.md")) {
        let _ = writeln!(s, "## Stability at the extremes\n\n{t}");
    }
    let _ = writeln!(s, "## Figures\n");
    for fig in figures {
        match &fig.missing {
            None => {
                let _ = writeln!(s, "![{}]({})\n\n*{}*\n", fig.file, fig.file, fig.caption);
            }
            Some(why) => {
                let _ = writeln!(s, "- `{}` not drawn: {}\n", fig.file, why);
            }
        }
    }
    let _ = writeln!(
        s,
        "Every scenario's row is in `summary.csv`; its stage outputs in `<scenario>/`."
    );
    s
}
