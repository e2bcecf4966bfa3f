//! `surfbreak tradeoff`: each fidelity preset's runtime against its error, on the verification
//! cases that exist and on the default scene (issue 9).
//!
//! Per preset the SPH verification cases run at a resolution tied to the preset's
//! `particles_per_height` n: `dp = L / (2 n)` with L the case's characteristic length (seiche
//! depth 0.5 m, dam-break column 57.15 mm, drop radius 1 m, tank and beach depth 0.3 m), with
//! the preset's kernel, smoothing length over spacing (`h_over_dp`) and CFL: the preset's
//! choices are what is measured.
//!
//! | case | metric | reference |
//! |---|---|---|
//! | `seiche` | period (a celerity: c = 2L/T) | full linear dispersion (BRIEF eq. 1, 23) |
//! | `dambreak` | surge front, worst over 1 <= T <= T_end | Martin and Moyce (1952), square column |
//! | `elliptic-drop` | semi-major axis at t_end | the exact ODE, BRIEF eq. 22 (RK4) |
//! | `solitary-tank` | celerity, height retention ([`solitary_rows`]) | third-order celerity (BRIEF section 6); 1 |
//! | `plane-beach` | break point as H_b/h_b ([`plane_beach_row`]) | the SPM (1984) breaker index of solitary waves on slopes |
//! | default scene | mean peak vs the finest preset run; barrel l/w vs the field mean | the fine preset; the field table |
//! | rectification | barrel shape rms error | the synthetic campaign's truth (`data/field/rectified/summary.csv`) |
//!
//! A case that is not built or not selected (`--case`), or a metric that cannot be measured,
//! is a row with status `not available` and the reason; a run that gives no number is
//! `failed` with the reason: nothing is faked.
//!
//! Cost (session 8, release, full time scale, `--fidelity draft --fidelity standard
//! --no-scene`, 195 s in all): draft 13 s (seiche 1.9, solitary 2.3, plane beach 8.4),
//! standard 182 s (seiche 12.9, solitary 34.7, plane beach 133). Earlier (session 5), release,
//! one thread, a shared 2-core machine, `--time-scale 0.05 --no-scene`:
//! draft about 30 s, standard about 5.5 min (the plane beach 257 s of it); fine about five
//! times the standard. At full time scale on 2 threads (session 5): the verification cases
//! take 12 s (draft), 190 s (standard) and 1,070 s (fine: the plane beach at h/dp 32 759 s of
//! it); the default scene 35 s (draft) and 692 s (standard), the fine scene about an hour.
//!
//! The whole table (session 30, the ignored `issue_9_tradeoff_table_and_pareto_plot`, one
//! thread, 5,507 s; error against the reference, runtime in wall seconds):
//!
//! | preset | seiche | dam break | drop | solitary celerity, kept | 1:15 H_b/h_b (ref 3.07) | scene: peak shift, barrel l/w (field 3.33) |
//! |---|---|---|---|---|---|---|
//! | draft | no sloshing (failed) | 26.8 % | 0.28 % | +0.74 %, 0.975 | no break (surging) | 5.22 m; D70 does not break (27 s) |
//! | standard | 3.2 % | 2.6 % | 0.022 % | +0.83 %, 0.987 | 3.58 (16.9 %) | 1.48 m; D90 3.31 (0.5 %) (557 s) |
//! | fine | 2.5 % | 8.4 % | 0.064 % | +0.87 %, 0.982 | 4.28 (39.5 %) | reference; D70 overturns, no barrel (3,632 s) |
//!
//! The scene's SPH scenario is the one whose peak lies nearest the mean peak, which moves
//! with the preset's refraction grid: draft and fine pick the 70 degree swell, standard the
//! 90 degree one. Fine's D70 overturns with its nearest frame (40.60 s) covering 0.14 of its
//! loop, one frame tried, so its row has no barrel (docs/barrel.md's fine l/w 2.76 is D90's).

use std::path::Path;
use std::time::Instant;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Fidelity, Pipeline, PipelineError, Preset, RunOptions, run_pipeline};
use crate::output::write_atomic;
use crate::sph::{RunOptions as SphRunOptions, build_case};

/// One measurement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TradeoffRow {
    /// Preset (or `all` when the measurement does not depend on it).
    pub preset: String,
    /// Case.
    pub case: String,
    /// What is measured.
    pub metric: String,
    /// Measured value.
    pub value: Option<f64>,
    /// Reference value.
    pub reference: Option<f64>,
    /// Relative error |value - reference| / |reference| (or the metric's own error measure).
    pub error: Option<f64>,
    /// Wall time, s.
    pub runtime_s: Option<f64>,
    /// `measured`, `failed` or `not available`.
    pub status: String,
    /// Resolution and notes.
    pub note: String,
}

/// The table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tradeoff {
    /// Every measurement.
    pub rows: Vec<TradeoffRow>,
}

fn row(preset: &str, case: &str, metric: &str) -> TradeoffRow {
    TradeoffRow {
        preset: preset.into(),
        case: case.into(),
        metric: metric.into(),
        value: None,
        reference: None,
        error: None,
        runtime_s: None,
        status: "not available".into(),
        note: String::new(),
    }
}

fn measured(
    mut r: TradeoffRow,
    value: f64,
    reference: f64,
    runtime_s: f64,
    note: String,
) -> TradeoffRow {
    r.value = Some(value);
    r.reference = Some(reference);
    r.error = Some(((value - reference) / reference).abs());
    r.runtime_s = Some(runtime_s);
    r.status = "measured".into();
    r.note = note;
    r
}

/// Exact elliptic-drop semi-major axis b(t) (BRIEF eq. 22 with b(0) = 1, B(0) = 100 1/s), by
/// classical RK4 with 1e-7 s steps (error far below 1e-10).
pub fn drop_semi_major_exact(t_s: f64) -> f64 {
    let f = |y: [f64; 3]| {
        let (aa, a, b) = (y[0], y[1], y[2]);
        [aa * aa * (a * a - b * b) / (a * a + b * b), -aa * a, aa * b]
    };
    let n = (t_s / 1e-7).ceil().max(1.0) as usize;
    let h = t_s / n as f64;
    let mut y = [100.0, 1.0, 1.0];
    for _ in 0..n {
        let k1 = f(y);
        let k2 = f([0, 1, 2].map(|i| y[i] + 0.5 * h * k1[i]));
        let k3 = f([0, 1, 2].map(|i| y[i] + 0.5 * h * k2[i]));
        let k4 = f([0, 1, 2].map(|i| y[i] + h * k3[i]));
        y = [0, 1, 2].map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y[2]
}

/// The solver keys a preset sets on a verification case: the spacing and end time chosen
/// by the caller, the preset's kernel, smoothing length over spacing and CFL factor.
fn sph_keys(p: &Preset, dp: f64, t_end: Option<f64>) -> Vec<(String, String)> {
    let mut k = vec![
        ("dp_m".into(), dp.to_string()),
        ("kernel".into(), p.kernel.into()),
        ("h_over_dp".into(), p.h_over_dp.to_string()),
        ("cfl".into(), p.cfl.to_string()),
    ];
    if let Some(t) = t_end {
        k.push(("t_end_s".into(), t.to_string()));
    }
    k
}

/// [`sph_keys`] for a wave case, with the preset's kernel gradients too (the wave cases
/// default to the renormalised ones, [`crate::sph::cases::wave_defaults`]; the presets set
/// the plain ones, [`super::fidelity`]).
fn wave_keys(p: &Preset, dp: f64) -> Vec<(String, String)> {
    let mut k = sph_keys(p, dp, None);
    k.push(("gradient_correction".into(), p.gradient_correction.into()));
    k
}

fn run_case(
    name: &str,
    keys: &[(String, String)],
) -> Result<(crate::sph::RunSummary, f64), String> {
    let t0 = Instant::now();
    let mut c = build_case(name, keys).map_err(|e| e.to_string())?;
    let s = crate::sph::run(&mut c, &SphRunOptions::default(), None).map_err(|e| e.to_string())?;
    Ok((s, t0.elapsed().as_secs_f64()))
}

fn verification(f: Fidelity, time_scale: f64, cases: &[String]) -> Vec<TradeoffRow> {
    let name = f.name();
    let preset = f.preset();
    let p = &preset;
    let n = p.particles_per_height;
    let mut rows = Vec::new();
    let want = |c: &str| cases.is_empty() || cases.iter().any(|x| x == c);
    for (c, metrics) in CASE_METRICS {
        if !want(c) {
            for m in metrics {
                rows.push(TradeoffRow {
                    note: "case not selected (--case)".into(),
                    ..row(name, c, m)
                });
            }
        }
    }
    // seiche: L = 2 m, h = 0.5 m, a = 0.02 m (the case's defaults)
    if want("seiche") {
        let dp = 0.5 / (2.0 * n);
        // at least 1.25 periods (T = 1.98 s) so that a period can be measured
        let t_end = (4.6 * time_scale).max(2.5);
        let r = row(name, "seiche", "period (celerity 2L/T)");
        rows.push(match run_case("seiche", &sph_keys(p, dp, Some(t_end))) {
            Ok((s, wall)) => match (
                s.scalars.get("period_s").and_then(|v| v.as_f64()),
                s.scalars.get("linear_period_s").and_then(|v| v.as_f64()),
            ) {
                // The particle-mean x of the linear standing wave a cos(pi x / L) starts
                // 2 a L / (pi^2 h) = 16.2 mm off centre; where the start lattice cannot
                // carry the 0.02 m amplitude (dp > 2 a) the offset stays at noise level
                // and the zero crossings are noise: no period then.
                (Some(_), Some(_))
                    if s.state.probe.iter().map(|r| r[1].abs()).fold(0.0, f64::max)
                        < 0.25 * SEICHE_OFFSET_M =>
                {
                    failed(
                        r,
                        Some(wall),
                        format!(
                            "no sloshing: the 0.02 m amplitude is not resolved at dp {dp:.4} m (centre offset at most {:.2e} m against the linear {SEICHE_OFFSET_M:.4} m)",
                            s.state.probe.iter().map(|r| r[1].abs()).fold(0.0, f64::max)
                        ),
                    )
                }
                (Some(p), Some(l)) => measured(
                    r,
                    p,
                    l,
                    wall,
                    format!("dp {dp:.4} m, {} particles", s.particles),
                ),
                _ => TradeoffRow {
                    status: "failed".into(),
                    runtime_s: Some(wall),
                    note: format!("no period measured in {t_end} s (dp {dp:.4} m)"),
                    ..r
                },
            },
            Err(e) => TradeoffRow {
                status: "failed".into(),
                note: e,
                ..r
            },
        });
    }
    // dam break: a = 57.15 mm
    if want("dambreak") {
        let a = 0.05715;
        let g = crate::GRAVITY_M_S2;
        let t_end_nd = (2.5 * time_scale).max(1.5);
        let dp = a / (2.0 * n);
        let r = row(name, "dambreak", "surge front, worst over 1 <= T");
        rows.push(
            match run_case(
                "dambreak",
                &sph_keys(p, dp, Some(t_end_nd * (a / g).sqrt())),
            ) {
                Ok((s, wall)) => {
                    let mm = &crate::sph::cases::MARTIN_MOYCE_SQUARE;
                    let mut worst: Option<(f64, f64, f64)> = None;
                    for p in &s.state.probe {
                        let t = p[0] * (g / a).sqrt();
                        let z = p[1] / a;
                        if t < 1.0 {
                            continue;
                        }
                        if let Some(w) = mm.windows(2).find(|w| w[0].0 <= t && t <= w[1].0) {
                            let zr = w[0].1 + (w[1].1 - w[0].1) * (t - w[0].0) / (w[1].0 - w[0].0);
                            let e = ((z - zr) / zr).abs();
                            if worst.is_none_or(|x| e > ((x.0 - x.1) / x.1).abs()) {
                                worst = Some((z, zr, t));
                            }
                        }
                    }
                    match worst {
                        Some((z, zr, t)) => measured(
                            r,
                            z,
                            zr,
                            wall,
                            format!("dp a/{:.0}, worst at T = {t:.2}", a / dp),
                        ),
                        None => TradeoffRow {
                            status: "failed".into(),
                            runtime_s: Some(wall),
                            note: "no front sample with T >= 1".into(),
                            ..r
                        },
                    }
                }
                Err(e) => TradeoffRow {
                    status: "failed".into(),
                    note: e,
                    ..r
                },
            },
        );
    }
    // elliptic drop: R = 1 m, to 5 ms (scaled)
    if want("elliptic-drop") {
        let dp = 1.0 / (2.0 * n);
        let t_end = 0.005 * time_scale;
        let r = row(name, "elliptic-drop", "semi-major axis at t_end");
        let mut keys = sph_keys(p, dp, Some(t_end));
        // ten outputs, the last at t_end
        keys.push(("output_every_s".into(), (t_end / 10.0).to_string()));
        rows.push(match run_case("elliptic-drop", &keys) {
            Ok((s, wall)) => match s.state.probe.last() {
                Some(p) => measured(
                    r,
                    p[1],
                    drop_semi_major_exact(p[0]),
                    wall,
                    format!("dp {dp:.4} m, t = {} s", p[0]),
                ),
                None => TradeoffRow {
                    status: "failed".into(),
                    runtime_s: Some(wall),
                    note: "no output".into(),
                    ..r
                },
            },
            Err(e) => TradeoffRow {
                status: "failed".into(),
                note: e,
                ..r
            },
        });
    }
    // the wave tank and the beach
    if want("solitary-tank") {
        rows.extend(solitary_rows(name, p, time_scale));
    }
    if want("plane-beach") {
        rows.push(plane_beach_row(name, p));
    }
    // the table's order: by case (the skipped rows were pushed first)
    rows.sort_by_key(|r| CASE_METRICS.iter().position(|c| c.0 == r.case));
    rows
}

/// The verification cases and their metrics, in the table's order.
pub const CASE_METRICS: [(&str, &[&str]); 5] = [
    ("seiche", &["period (celerity 2L/T)"]),
    ("dambreak", &["surge front, worst over 1 <= T"]),
    ("elliptic-drop", &["semi-major axis at t_end"]),
    (
        "solitary-tank",
        &["celerity vs third order", "height retention"],
    ),
    ("plane-beach", &["break point: H_b/h_b vs breaker index"]),
];

/// Initial particle-mean x offset of the tradeoff's seiche (L = 2 m, h = 0.5 m,
/// a = 0.02 m): `2 a L / (pi^2 h)`, m.
pub const SEICHE_OFFSET_M: f64 =
    2.0 * 0.02 * 2.0 / (std::f64::consts::PI * std::f64::consts::PI * 0.5);

fn failed(r: TradeoffRow, runtime_s: Option<f64>, note: String) -> TradeoffRow {
    TradeoffRow {
        status: "failed".into(),
        runtime_s,
        note,
        ..r
    }
}

/// Still-water depth of the tradeoff's wave cases, m (the study's tank, BRIEF section 4).
pub const WAVE_DEPTH_M: f64 = 0.3;

/// H/h of the tradeoff's solitary wave in the flat tank (the `solitary-tank` default).
pub const SOLITARY_ALPHA: f64 = 0.2;

/// H/h and cot(beta) of the tradeoff's plane beach (issue 6's verification beach, 1:15).
pub const BEACH_ALPHA: f64 = 0.3;
/// cot(beta) of the tradeoff's plane beach.
pub const BEACH_COT: f64 = 15.0;

/// Crest travel of the solitary-wave run, in depths: `max(6, 10 time_scale)`. Six depths
/// leave four depths of crest track for the celerity fit after the two depths of start-up
/// adjustment that [`crate::sph::cases::solitary_tank_summary`] leaves out (over four depths
/// the fit is noisy: measured -16 % at h/dp 10 with outputs every 0.05 s, where six depths with outputs
/// every 0.02 s gave -0.5 % and ten +6.8 %, h = 1.5 dp). Ten depths at full scale (not the 30: the fine preset would take many
/// minutes); the h = 1.5 dp celerity error grows with the distance, so the quick look
/// understates it.
pub fn solitary_travel_depths(time_scale: f64) -> f64 {
    (10.0 * time_scale).max(6.0)
}

/// The `solitary-tank` rows of one preset: a Grimshaw third-order solitary wave
/// (H/h = [`SOLITARY_ALPHA`], h = [`WAVE_DEPTH_M`]) at `dp = h / (2 n)` (n the preset's
/// particles per wave height: 5 gives h/dp = 10) with the preset's kernel, h/dp and CFL,
/// over [`solitary_travel_depths`] depths in a tank cropped to the start position plus the
/// travel plus 1.5 half lengths (the H/20 half length: the wave's front stays 1.5 % of its
/// height off the far wall). Two rows from one run:
///
/// - celerity from the straight-line fit of the crest track against the third-order
///   celerity (BRIEF section 6; [`crate::waves::SolitaryWave`]), relative error;
/// - height retention: the final over the initial crest height against 1 (error
///   `|1 - kept|`; the issue-6 target is 90 % kept after 30 depths).
pub fn solitary_rows(name: &str, p: &Preset, time_scale: f64) -> Vec<TradeoffRow> {
    use crate::waves::{SolitaryOrder, SolitaryWave};
    let (h, alpha) = (WAVE_DEPTH_M, SOLITARY_ALPHA);
    let dp = h / (2.0 * p.particles_per_height);
    let travel = solitary_travel_depths(time_scale);
    let rc = row(name, "solitary-tank", "celerity vs third order");
    let rh = row(name, "solitary-tank", "height retention");
    let half = match SolitaryWave::new(alpha * h, h, SolitaryOrder::Third) {
        Ok(w) => w.half_length_m(),
        Err(e) => {
            return vec![
                failed(rc, None, e.to_string()),
                failed(rh, None, e.to_string()),
            ];
        }
    };
    let length = 1.2 * half + travel * h + 1.5 * half;
    let mut keys = wave_keys(p, dp);
    for (k, v) in [
        ("depth_m", h),
        ("alpha", alpha),
        ("travel_depths", travel),
        ("tank_length_m", length),
        // 0.02 s: about 1.2 spacings of crest travel at h/dp 10, so that the line fit
        // averages the crest's jitter of about one spacing over many outputs
        ("output_every_s", 0.02),
    ] {
        keys.push((k.into(), v.to_string()));
    }
    match run_case("solitary-tank", &keys) {
        Ok((s, wall)) => {
            let g = |k: &str| {
                s.scalars
                    .get(k)
                    .and_then(|v| v.as_f64())
                    .filter(|x| x.is_finite())
            };
            let note = format!(
                "H/h {alpha}, h/dp {:.0}, h = {} dp, {} particles, crest travel {:.1} depths in a {length:.2} m tank",
                h / dp,
                p.h_over_dp,
                s.particles,
                g("travel_depths").unwrap_or(f64::NAN),
            );
            let c = match (g("celerity_m_s"), g("celerity_theory_m_s")) {
                (Some(c), Some(ct)) => measured(rc, c, ct, wall, note.clone()),
                _ => failed(
                    rc,
                    Some(wall),
                    format!("no celerity from the crest track ({note})"),
                ),
            };
            let k = match g("height_retained") {
                Some(k) => measured(rh, k, 1.0, wall, format!("{note}; the celerity row's run")),
                None => failed(rh, Some(wall), format!("no crest heights ({note})")),
            };
            vec![c, k]
        }
        Err(e) => vec![failed(rc, None, e.clone()), failed(rh, None, e)],
    }
}

/// Breaker index H_b/h_b of a solitary wave on a plane slope `m = tan(beta)`: the Shore
/// Protection Manual's (1984) fit to tests of single solitary waves on slopes 0.01 to 0.20,
/// `0.75 + 25 m - 112 m^2 + 3870 m^3`, as quoted by the Coastal Engineering Manual
/// (EM 1110-2-1100, Part II-1, on the breaking of solitary waves). H_b is the crest height
/// above still water at breaking and h_b the still-water depth there. The cubic grows fast
/// with m (3.07 at 1:15, 2.22 at 1:19.85): breaking on steep beaches happens close to the
/// shoreline, where the depth is small.
pub fn solitary_breaker_index(m: f64) -> f64 {
    0.75 + 25.0 * m - 112.0 * m * m + 3870.0 * m * m * m
}

/// Grilli, Svendsen and Subramanya's (1997) breaker index `0.841 exp(6.421 S0)` with their
/// slope parameter `S0 = 1.521 tan(beta) / sqrt(H/h)` (recalled, not checked against the
/// paper: a second opinion in the note, not the reference).
pub fn grilli_breaker_index(m: f64, alpha: f64) -> f64 {
    0.841 * (6.421 * 1.521 * m / alpha.sqrt()).exp()
}

/// The `plane-beach` row of one preset: the issue-6 verification beach (h = 0.3 m,
/// H/h = [`BEACH_ALPHA`], 1:[`BEACH_COT`], the case's own layout and duration) at
/// `dp = h / (2 n)` with the preset's kernel, h/dp and CFL, outputs every 0.02 s.
///
/// No analytic break *position* for a solitary wave on a plane beach could be defended from
/// the BRIEF or REFERENCES.md: BRIEF eq. 26 (Synolakis 1987) says only whether the wave breaks
/// (it does here: H/h = 0.3 is far above the threshold), and Grilli et al.'s breaking-depth
/// fit is not in REFERENCES.md. So the row reports the break point as the breaker index
/// H_b/h_b (crest height over still-water depth at the first output where the surface
/// overturns, or else where the front is steeper than 45 degrees; [`crate::sph::cases::breaking`])
/// against [`solitary_breaker_index`] at this slope (3.07), with the break position, the
/// breaker type and Grilli et al.'s index (2.76 here) in the note. The two empirical indices
/// differ by 10 % at this slope, so errors below about 0.1 are within the reference's own
/// uncertainty. Not shortened by the time scale: the wave must reach its break point.
///
/// Measured (session 8, release, shared 2-core machine, `surfbreak tradeoff --fidelity draft
/// --fidelity standard --no-scene`): draft (h/dp 8, h = 2 dp, 1,315 particles) finds no break
/// point over water (the wave surges up the beach; 8 s); standard (h/dp 20, h = 2 dp, 8,226
/// particles) plunges with an overturning lip at H_b/h_b = 3.58 (error 0.17 against 3.07),
/// 0.44 m before the still shoreline, h_b = 0.029 m (133 s). (Session 5, before the wave
/// cases' `still` lattice and the open-lip rule of session 6: draft at h/dp 10, h = 1.5 dp,
/// 1.29; standard 1.73, 0.92 m before the shoreline.) Both fits put the break near
/// H_b/h_b 3; issue 6's acceptance band for this beach, 0.7-1.3, is lower than either and is
/// not used here.
pub fn plane_beach_row(name: &str, p: &Preset) -> TradeoffRow {
    let h = WAVE_DEPTH_M;
    let dp = h / (2.0 * p.particles_per_height);
    let r = row(name, "plane-beach", "break point: H_b/h_b vs breaker index");
    let mut keys = wave_keys(p, dp);
    for (k, v) in [
        ("depth_m", h),
        ("alpha", BEACH_ALPHA),
        ("slope", BEACH_COT),
        ("output_every_s", 0.02),
    ] {
        keys.push((k.into(), v.to_string()));
    }
    let m = 1.0 / BEACH_COT;
    let reference = solitary_breaker_index(m);
    match run_case("plane-beach", &keys) {
        Ok((s, wall)) => {
            let g = |k: &str| {
                s.scalars
                    .get(k)
                    .and_then(|v| v.as_f64())
                    .filter(|x| x.is_finite())
            };
            let t = |k: &str| {
                s.scalars
                    .get(k)
                    .and_then(|v| v.as_str())
                    .unwrap_or("?")
                    .to_string()
            };
            let broke = s.scalars.get("broke").and_then(|v| v.as_bool()) == Some(true);
            let res = format!(
                "h/dp {:.0}, h = {} dp, {} particles",
                h / dp,
                p.h_over_dp,
                s.particles
            );
            match (broke, g("break_height_over_depth")) {
                (true, Some(ratio)) => {
                    let shore = g("shoreline_x_m").unwrap_or(f64::NAN);
                    let x = g("break_x_m").unwrap_or(f64::NAN);
                    measured(
                        r,
                        ratio,
                        reference,
                        wall,
                        format!(
                            "1:{BEACH_COT}, H/h {BEACH_ALPHA}, {res}; reference SPM (1984) via CEM II-1 (Grilli et al. 1997, recalled: {:.2}); \
                             break by {} at x {x:.3} m, {:.3} m before the still shoreline, h_b {:.4} m, H_b {:.4} m; {}",
                            grilli_breaker_index(m, BEACH_ALPHA),
                            t("break_rule"),
                            shore - x,
                            g("break_depth_m").unwrap_or(f64::NAN),
                            g("break_height_m").unwrap_or(f64::NAN),
                            t("breaker_type"),
                        ),
                    )
                }
                _ => failed(
                    r,
                    Some(wall),
                    format!(
                        "no break point over water in {:.2} s ({res}; breaker type {})",
                        s.t_s,
                        t("breaker_type")
                    ),
                ),
            }
        }
        Err(e) => failed(r, None, e),
    }
}

/// Pareto-optimal points (smallest runtime and error): indices of the points no other point
/// beats in both (ties count as not beaten).
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| {
            let (ti, ei) = points[i];
            !points
                .iter()
                .any(|&(t, e)| t <= ti && e <= ei && (t < ti || e < ei))
        })
        .collect()
}

/// Measure every preset on the verification `cases` (names of [`CASE_METRICS`]; empty: all;
/// the others are rows `not available`, "not selected") and on the `scene` pipeline (the
/// default scene; `None` skips it); write `out/tradeoff.csv` and `out/pareto.png`.
pub fn run_tradeoff(
    scene: Option<&Pipeline>,
    presets: &[Fidelity],
    time_scale: f64,
    cases: &[String],
    out: &Path,
) -> Result<Tradeoff, PipelineError> {
    let mut rows = Vec::new();
    let mut scenes = Vec::new();
    for &f in presets {
        eprintln!("tradeoff: {} preset", f.name());
        let v = verification(f, time_scale, cases);
        for r in v.iter().filter(|r| r.status != "not available") {
            eprintln!(
                "tradeoff:   {} {}: {} {:?} against {:?} (error {:?}) in {:.1} s; {}",
                r.case,
                r.metric,
                r.status,
                r.value,
                r.reference,
                r.error,
                r.runtime_s.unwrap_or(0.0),
                r.note
            );
        }
        rows.extend(v);
        let Some(pipeline) = scene else {
            rows.push(TradeoffRow {
                note: "default scene skipped (--no-scene)".into(),
                ..row(f.name(), "default scene", "whole pipeline")
            });
            continue;
        };
        // a fresh cache: the runtime is a computation, not a cache read
        let scene_dir = out.join(format!("scene-{}", f.name()));
        let _ = std::fs::remove_dir_all(scene_dir.join("cache"));
        let t0 = Instant::now();
        let opts = RunOptions {
            out_dir: scene_dir,
            fidelity: Some(f),
            ..Default::default()
        };
        match run_pipeline(pipeline, &opts) {
            Ok(s) => scenes.push((f, s, t0.elapsed().as_secs_f64())),
            Err(e) => rows.push(TradeoffRow {
                status: "failed".into(),
                note: e.to_string(),
                ..row(f.name(), "default scene", "whole pipeline")
            }),
        }
    }
    let finest = scenes
        .iter()
        .max_by_key(|s| s.0)
        .map(|s| (s.0, s.1.mean_peak_m));
    for (f, s, wall) in &scenes {
        let mut r = row(
            f.name(),
            "default scene",
            "mean peak shift from the finest preset (m)",
        );
        match (finest, s.mean_peak_m) {
            (Some((ff, Some(m0))), Some(m)) if ff != *f => {
                r.value = Some((m.0 - m0.0).hypot(m.1 - m0.1));
                r.error = r.value;
                r.reference = Some(0.0);
                r.runtime_s = Some(*wall);
                r.status = "measured".into();
                r.note = format!("against {}; error in metres", ff.name());
            }
            (Some((ff, _)), _) if ff == *f => {
                r.runtime_s = Some(*wall);
                r.note = "this is the finest preset measured (the reference)".into();
            }
            _ => r.note = "no mean peak".into(),
        }
        rows.push(r);
        let mut r = row(f.name(), "default scene", "barrel l/w vs field mean");
        let sim = s.rows.iter().find(|x| x.sim_l_over_w.is_some());
        match (sim, &s.field) {
            (Some(x), Some(fs)) => {
                rows.push(measured(
                    r,
                    x.sim_l_over_w.unwrap_or_default(),
                    fs.l_over_w.mean,
                    *wall,
                    x.scenario.clone(),
                ));
                continue;
            }
            _ => {
                let why: Vec<String> = s
                    .rows
                    .iter()
                    .filter(|x| x.sph == "run")
                    .map(|x| format!("{}: {} {}", x.scenario, x.status, x.diagnosis))
                    .collect();
                r.runtime_s = Some(*wall);
                r.note = if why.is_empty() {
                    "no SPH scenario".into()
                } else {
                    why.join("; ")
                };
            }
        }
        rows.push(r);
    }
    // rectification: independent of the preset
    let rect = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/field/rectified/summary.csv");
    let mut r = row(
        "all",
        "rectification (mean_position)",
        "barrel shape rms error (m)",
    );
    match crate::io::Table::read(&rect) {
        Ok(t) => {
            let (oc, ec) = (t.column("option"), t.column("barrel_shape_rms_error_m"));
            if let (Some(oc), Some(ec)) = (oc, ec)
                && let Some(k) = (0..t.len()).find(|&k| t.text(k, oc) == "mean_position")
                && let Ok(v) = t.f64(k, ec)
            {
                r.value = Some(v);
                r.error = Some(v);
                r.reference = Some(0.0);
                r.status = "measured".into();
                r.note = "from the committed rectification of the synthetic campaign; the presets do not change it; runtime not measured".into();
            } else {
                r.note = format!("{}: no mean_position row", rect.display());
            }
        }
        Err(e) => r.note = e.to_string(),
    }
    rows.push(r);
    let t = Tradeoff { rows };
    write_atomic(out.join("tradeoff.csv"), tradeoff_csv(&t).as_bytes()).map_err(|e| {
        PipelineError::Stage {
            stage: "tradeoff".into(),
            source: Box::new(e.into()),
        }
    })?;
    if let Err(e) = pareto_png(&out.join("pareto.png"), &t) {
        eprintln!("tradeoff: pareto.png not drawn: {e}");
    }
    Ok(t)
}

/// `tradeoff.csv` text.
pub fn tradeoff_csv(t: &Tradeoff) -> String {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let o = |v: Option<f64>| {
        v.filter(|x| x.is_finite())
            .map(|x| format!("{x}"))
            .unwrap_or_default()
    };
    let _ = w.write_record([
        "preset",
        "case",
        "metric",
        "value",
        "reference",
        "error",
        "runtime_s",
        "status",
        "note",
    ]);
    for r in &t.rows {
        let _ = w.write_record([
            r.preset.clone(),
            r.case.clone(),
            r.metric.clone(),
            o(r.value),
            o(r.reference),
            o(r.error),
            o(r.runtime_s),
            r.status.clone(),
            r.note.clone(),
        ]);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// A colour per metric, distinct on white (no yellow).
fn colour(k: usize) -> RGBAColor {
    const C: [(u8, u8, u8); 10] = [
        (228, 26, 28),
        (55, 126, 184),
        (77, 175, 74),
        (152, 78, 163),
        (255, 127, 0),
        (166, 86, 40),
        (0, 0, 0),
        (0, 150, 150),
        (247, 129, 191),
        (120, 120, 120),
    ];
    let (r, g, b) = C[k % C.len()];
    RGBColor(r, g, b).to_rgba()
}

/// One metric's points: name and (preset, runtime, error).
type Series = (String, Vec<(String, f64, f64)>);

fn pareto_png(path: &Path, t: &Tradeoff) -> Result<(), String> {
    let series: Vec<Series> = {
        let mut s: Vec<Series> = Vec::new();
        for r in &t.rows {
            let (Some(rt), Some(e)) = (r.runtime_s, r.error) else {
                continue;
            };
            if !(rt > 0.0 && e.is_finite()) {
                continue;
            }
            let key = format!("{}: {}", r.case, r.metric);
            let p = (r.preset.clone(), rt, e.max(1e-6));
            match s.iter_mut().find(|x| x.0 == key) {
                Some(x) => x.1.push(p),
                None => s.push((key, vec![p])),
            }
        }
        s
    };
    if series.is_empty() {
        return Err("no measured point".into());
    }
    let (w, h) = (1250u32, 700u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        static REG: std::sync::Once = std::sync::Once::new();
        REG.call_once(|| {
            let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
        });
        let mut draw = || -> Result<(), Box<dyn std::error::Error>> {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE)?;
            // the legend in its own column, so that it never hides a point
            let (root, legend) = root.split_horizontally(w - 400);
            let all = series.iter().flat_map(|s| s.1.iter());
            let (t0, t1) = all
                .clone()
                .fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.1), a.1.max(p.1)));
            let (e0, e1) = all.fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.2), a.1.max(p.2)));
            let mut chart = ChartBuilder::on(&root)
                .caption(
                    "runtime against error per preset (filled: Pareto-optimal within a metric)",
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(
                    (t0 / 2.0..t1 * 2.0).log_scale(),
                    (e0 / 2.0..e1 * 2.0).log_scale(),
                )?;
            chart
                .configure_mesh()
                .x_desc("runtime (s)")
                .y_desc("error (relative; metres for the mean peak)")
                .draw()?;
            for (k, (_, pts)) in series.iter().enumerate() {
                let c = colour(k);
                let mut sorted = pts.clone();
                sorted.sort_by(|a, b| a.1.total_cmp(&b.1));
                chart.draw_series(LineSeries::new(
                    sorted.iter().map(|p| (p.1, p.2)),
                    c.stroke_width(2),
                ))?;
                let front = pareto_front(&pts.iter().map(|p| (p.1, p.2)).collect::<Vec<_>>());
                for (i, p) in pts.iter().enumerate() {
                    let style = if front.contains(&i) {
                        c.filled()
                    } else {
                        c.stroke_width(2)
                    };
                    chart.draw_series(std::iter::once(Circle::new((p.1, p.2), 6, style)))?;
                    chart.draw_series(std::iter::once(Text::new(
                        p.0.clone(),
                        (p.1, p.2),
                        ("sans-serif", 13),
                    )))?;
                }
            }
            for (k, (name, _)) in series.iter().enumerate() {
                let y = 40 + 22 * k as i32;
                let c = colour(k);
                legend.draw(&PathElement::new(vec![(10, y), (34, y)], c.stroke_width(3)))?;
                legend.draw(&Circle::new((22, y), 5, c.filled()))?;
                legend.draw(&Text::new(name.clone(), (42, y - 7), ("sans-serif", 13)))?;
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| e.to_string())?;
    }
    write_atomic(path, &crate::refraction::map::encode_png(&buf, w, h)).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_keeps_the_non_dominated_points() {
        // (runtime, error): (1, 0.1) and (10, 0.01) are optimal; (5, 0.2) is beaten by (1, 0.1);
        // (10, 0.05) by (10, 0.01).
        let p = [(1.0, 0.1), (5.0, 0.2), (10.0, 0.01), (10.0, 0.05)];
        assert_eq!(pareto_front(&p), vec![0, 2]);
    }

    #[test]
    fn exact_drop_matches_the_brief_table() {
        // BRIEF section 5: semi-major axis 1.0831 at 0.8 ms, 1.5948 at 5 ms (4-digit values).
        assert!((drop_semi_major_exact(0.0008) - 1.0831).abs() < 1e-4);
        assert!((drop_semi_major_exact(0.005) - 1.5948).abs() < 1e-4);
    }
}
