//! Issue 6, beaches: the `plane-beach` and `synolakis` cases, breaking detection and the
//! bed-layer diagnostic. Fast checks of the set-ups and one coarse run in the default suite;
//! the issue's verification runs are `#[ignore]`
//! (`cargo test --release --test integration -- --ignored sph_beaches`).

use surfbreak::sph::cases::ProfileProbe;
use surfbreak::sph::cases::breaking::{BreakingSummary, col};
use surfbreak::sph::cases::plane_beach::BeachProbe;
use surfbreak::sph::cases::synolakis::{SynolakisProbe, lab_runup_over_d};
use surfbreak::sph::{Case, RunOptions, build_case, run};
use surfbreak::waves::{SolitaryOrder, SolitaryWave};

fn case(name: &str, kv: &[(&str, &str)]) -> Case {
    let kv: Vec<(String, String)> = kv
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    build_case(name, &kv).expect("case builds")
}

fn beach_probe(c: &Case) -> BeachProbe {
    if let Some(p) = c.probe.as_any().downcast_ref::<BeachProbe>() {
        return p.clone();
    }
    synolakis_probe(c).beach
}

/// Run a case without output or progress bar.
fn run_quiet(c: &mut Case) -> surfbreak::sph::RunSummary {
    run(
        c,
        &RunOptions {
            out_dir: None,
            progress: false,
        },
        None,
    )
    .expect("run")
}

/// Run a case without output; its probe rows and breaking summary.
fn run_case(
    c: &mut Case,
) -> (
    Vec<Vec<f64>>,
    BreakingSummary,
    serde_json::Map<String, serde_json::Value>,
) {
    let s = run_quiet(c);
    let p = beach_probe(c);
    let rows = s.state.probe.clone();
    let sum = p.tracker.summary(&rows);
    (rows, sum, s.scalars)
}

#[test]
fn plane_beach_starts_with_the_wave_and_still_shoreline_it_was_built_with() {
    let c = case("plane-beach", &[]);
    let p = beach_probe(&c);
    let (h, alpha, cot) = (0.3, 0.3, 15.0);
    let wave = SolitaryWave::new(alpha * h, h, SolitaryOrder::Third).unwrap();
    let half = wave.half_length_m();
    // layout of the module docs: crest 1.2 L from the wall, toe L further, shore h cot beyond
    assert!((p.toe_x_m - 2.2 * half).abs() < 1e-9);
    assert!((p.shore_x_m - (p.toe_x_m + h * cot)).abs() < 1e-9);
    let dp = c.world.params.dp_m;
    assert_eq!(dp, 0.02);
    // the particles stand for the still water (flat + beach triangle) plus the wave's volume
    // (the integral of the wave's surface over the bed, 1 mm steps), each dp^2
    let n = c.world.fluid.len() as f64;
    let still = h * p.toe_x_m + 0.5 * h * h * cot;
    let mut excess = 0.0;
    let xc = 1.2 * half;
    let mut x = 0.0;
    while x < p.shore_x_m {
        use surfbreak::waves::WaveKinematics;
        let bed = ((x - p.toe_x_m) / cot).max(0.0);
        let d = (h + wave.eta(x - xc, 0.0) - bed).max(0.0);
        excess += (d - (h - bed).max(0.0)) * 1e-3;
        x += 1e-3;
    }
    let area = still + excess;
    // columns shallower than dp/2 near the shoreline are left empty (a wedge of ~dp^2 cot / 8)
    // and the common column stretch is within dp / L: 1 % covers both
    assert!(
        (n * dp * dp / area - 1.0).abs() < 0.01,
        "{} vs {area}",
        n * dp * dp
    );
    // the first row: the crest, still depth h under it, no overturning, the still shoreline
    // (below), no run-up. The tracker reads column tops (top particle + dp/2); on the default
    // `still` lattice the crest column holds round(h/dp) = 15 particles over h + H, so its top
    // particle is dz/2 = (h + H)/30 under the surface and the crest reads H - (dz - dp)/2
    // (3 mm low here), to 1.5 mm (the crest parabola between columns)
    let r = p.tracker.row(&c.world);
    let dz = (h + wave.height_m) / (h / dp).round();
    let expected = wave.height_m - 0.5 * (dz - dp);
    assert!((r[col::CREST_H] - expected).abs() < 1.5e-3, "{r:?}");
    assert!((r[col::CREST_X] - xc).abs() < 2.0 * dp, "{r:?}");
    assert!((r[col::CREST_DEPTH] - h).abs() < 1e-9);
    assert_eq!(r[col::OVERTURNED], 0.0);
    // the last filled column holds between dp/2 and dp of water, so the still shoreline's
    // last particle is dp/2 to dp (times cot beta along x) short of the still shoreline
    let short = p.shore_x_m - r[col::SHORE_X];
    assert!(short > 0.0 && short <= dp * cot, "{r:?}");
    assert!(r[col::RUNUP] < 0.0 && r[col::RUNUP] >= -dp, "{r:?}");
    // under the crest the solitary wave's column is nearly uniform (third order: the bed
    // velocity is below the depth average by ~ alpha^2 / 2 ... within 10 %)
    assert!((r[col::RATIO] - 1.0).abs() < 0.1, "{r:?}");
    // Grilli's S0 for 1:15 and H/h = 0.3 is 0.185: plunging
    let s = p.tracker.summary(&[r]);
    assert_eq!(s.s0_breaker_type, Some("plunging"));
    assert!(!s.broke);
}

/// The message of a plane-beach build that must fail.
fn refused(kv: &[(String, String)]) -> String {
    match build_case("plane-beach", kv) {
        Ok(_) => panic!("{kv:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

fn profile_probe(c: &Case) -> ProfileProbe {
    c.probe
        .as_any()
        .downcast_ref::<ProfileProbe>()
        .expect("a train's probe")
        .clone()
}

#[test]
fn plane_beach_train_starts_at_the_toe_on_the_beach_it_was_built_with() {
    // wave = cnoidal: H = 0.3 h at the toe, T = 2.5 s, the profile case's set-up on the plane
    // beach: the start at the toe's depth, a flat half wavelength with the piston, dp = H / 10
    let c = case("plane-beach", &[("wave", "cnoidal")]);
    let p = profile_probe(&c);
    let s = &p.setup;
    assert_eq!(s.start_depth_m, 0.3);
    assert!((s.start_height_m - 0.09).abs() < 1e-12, "{s:?}");
    assert_eq!(s.period_s, 2.5);
    assert!((c.world.params.dp_m - 0.009).abs() < 1e-12);
    assert!((s.flat_length_m - 0.5 * s.wavelength_m).abs() < 1e-12);
    // the bed: flat to the toe, then 1:15 (still shoreline 4.5 m past the toe)
    let t = &p.tracker;
    let toe = s.flat_length_m;
    for (dx, z) in [(-1.0, -0.3), (1.5, -0.2), (4.5, 0.0), (5.0, 1.0 / 30.0)] {
        assert!((t.bed_at(toe + dx) - z).abs() < 1e-9, "bed at toe + {dx}");
    }
    // the Iribarren number on the beach's own slope: (1/15) / sqrt(H / L0), L0 = g T^2/(2 pi)
    let r = t.reference.unwrap();
    assert!((r.slope - 1.0 / 15.0).abs() < 1e-12, "{r:?}");
    let l0 = 9.81 * 2.5f64.powi(2) / (2.0 * std::f64::consts::PI);
    let xi = t.summary(&[]).iribarren.unwrap();
    assert!(
        (xi - (1.0 / 15.0) / (0.09 / l0).sqrt()).abs() < 1e-3,
        "xi {xi}"
    );
    // the stream-function wavelength at 0.3 m for T = 2.5 s, H 0.09 m: longer than the
    // linear one (4.15 m, L = T sqrt(g tanh(kh) / k)) by the amplitude dispersion, shorter
    // than sqrt(g (h + H)) T = 4.89 m
    assert!(s.wavelength_m > 4.15 && s.wavelength_m < 4.89, "{s:?}");
    // keys of the other wave are refused by name
    for (kv, key) in [
        (("toe_distance_m", "1.0"), "toe_distance_m"),
        (("lattice", "square"), "lattice"),
    ] {
        let kv: Vec<(String, String)> = [("wave", "cnoidal"), kv]
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        let e = refused(&kv);
        assert!(e.contains(key), "{e}");
    }
    for key in ["period_s", "particles_per_height", "crest"] {
        let kv = vec![(key.to_string(), "2".to_string())];
        let e = refused(&kv);
        assert!(e.contains(key), "{e}");
    }
    let kv = vec![("wave".to_string(), "stokes".to_string())];
    let e = refused(&kv);
    assert!(e.contains("wave"), "{e}");
}

fn synolakis_probe(c: &Case) -> SynolakisProbe {
    c.probe
        .as_any()
        .downcast_ref::<SynolakisProbe>()
        .expect("a Synolakis probe")
        .clone()
}

#[test]
fn synolakis_starts_at_the_benchmark_crest_and_outputs_at_t_star_15_and_20() {
    let c = case("synolakis", &[]);
    let p = synolakis_probe(&c);
    let d = 0.15;
    let ts = (d / 9.81f64).sqrt();
    assert!((p.t_scale_s / ts - 1.0).abs() < 1e-3);
    // the benchmark's rule (REFERENCES.md section 6: X1 = 19.85 d + L, L the H/20 half length,
    // X1/d = 24.4422 for the first-order wave) with the third-order wave's own half length
    let wave = SolitaryWave::new(0.3 * d, d, SolitaryOrder::Third).unwrap();
    let x1 = 19.85 + wave.half_length_m() / d;
    assert!(x1 > 24.4422 && x1 < 26.0, "{x1}");
    let r = p.beach.tracker.row(&c.world);
    let x1_lab = (p.beach.shore_x_m - r[col::CREST_X]) / d;
    assert!((x1_lab - x1).abs() < 0.15, "{x1_lab} vs {x1}");
    assert!(((p.beach.shore_x_m - p.beach.toe_x_m) / d - 19.85).abs() < 1e-9);
    // the schedule: t* = 15 and 20 are whole numbers of outputs
    let every = c.world.params.output_every_s / p.t_scale_s;
    for t in [15.0, 20.0] {
        let k = t / every;
        assert!((k - k.round()).abs() < 1e-9, "{k}");
    }
    assert!(c.world.params.t_end_s / p.t_scale_s >= 45.0);
    // and the lab run-up it will be compared with
    let lab = lab_runup_over_d(0.3).unwrap();
    assert!((0.53..0.6).contains(&lab), "{lab}");
}

#[test]
fn synolakis_benchmark_initial_state_is_the_nthmp_formula() {
    // `initial = benchmark`: the benchmark's own initial state (REFERENCES.md section 6):
    // eta = H sech^2(gamma (x - X1) / d), gamma = sqrt(3H/(4d)), u = sqrt(g/d) eta (shoreward
    // here), crest at X1/d = 19.85 + arccosh(sqrt 20)/gamma = 24.4422 from the shoreline.
    let d = 0.15;
    let c = case("synolakis", &[("initial", "benchmark"), ("dp_m", "0.0075")]);
    let p = synolakis_probe(&c);
    let gamma = (3.0f64 * 0.3 / 4.0).sqrt();
    let x1 = 19.85 + 20f64.sqrt().acosh() / gamma;
    assert!((x1 - 24.4422).abs() < 1e-4, "{x1}");
    let r = p.beach.tracker.row(&c.world);
    let x1_lab = (p.beach.shore_x_m - r[col::CREST_X]) / d;
    assert!((x1_lab - x1).abs() < 0.15, "{x1_lab} vs {x1}");
    // every fluid particle moves with sqrt(g/d) eta(x), eta from the formula (to the
    // float rounding of the two evaluations)
    let f = &c.world.fluid;
    let mut checked = 0;
    for i in 0..f.len() {
        let xl = (p.beach.shore_x_m - f.x[i]) / d;
        let eta = 0.3 * d / (gamma * (xl - x1)).cosh().powi(2);
        let u = (9.81f64 / d).sqrt() * eta;
        assert!((f.u[i] - u).abs() < 1e-9, "x/d {xl}: u {} vs {u}", f.u[i]);
        checked += (eta > 0.1 * d) as usize;
    }
    assert!(checked > 100, "{checked} particles under the crest");
    // anything else is refused with the key's name
    let Err(e) = build_case("synolakis", &[("initial".into(), "stokes".into())]) else {
        panic!("a bad initial state must be refused");
    };
    assert!(e.to_string().contains("initial"), "{e}");
}

#[test]
fn coarse_steep_beach_breaks_and_runs_up() {
    // h/dp = 8 on a 0.1 m deep, 1:10 beach, H/h = 0.4 started half a length from the toe: a
    // few thousand particles for about 2 s. Even this coarse, the wave must break (front
    // steeper than 45 degrees or overturning) over water at a breaker index in the band of
    // solitary-wave breaking on plane beaches (Grilli et al. 1997: H_b/h_b ~0.8-1.4; the
    // column-top surface at H = 3 dp adds +-dp/2 to H_b and the break depth is that of one
    // output, so 0.6-2.0), and run up a finite, positive height below the non-breaking law
    // R/h = 2.831 sqrt(cot) alpha^(5/4) = 2.85.
    // This coarse run keeps the core's h = 1.5 dp: with the wave cases' h = 2 dp the kernel
    // support (4 dp = 0.05 m) is deeper than the water where this wave should break (~0.04 m),
    // and the front only steepens past 45 degrees one particle from the shoreline (measured,
    // session 3: H_b/h_b 3.3 at 0.012 m); the resolved runs use 2 dp. It keeps the plain
    // gradients too (the `draft` preset's, for its few particles per height): with the wave
    // cases' renormalised default (session 20) the front reaches a slope of 0.83 and the run
    // reads as surging (0.71 at weight 0.25; with the wall taper at 0.05 it breaks, spilling,
    // slope 1.17), against the plain run's 1.07, spilling at H_b/h_b 0.82: at H = 3.2 dp the
    // break flag is decided by the top particle of a column or two.
    let mut c = case(
        "plane-beach",
        &[
            ("depth_m", "0.1"),
            ("alpha", "0.4"),
            ("slope", "10"),
            ("toe_distance_m", "0.3"),
            ("dp_m", "0.0125"),
            ("h_over_dp", "1.5"),
            ("output_every_s", "0.03"),
            ("threads", "1"),
            ("gradient_correction", "none"),
        ],
    );
    let (rows, s, json) = run_case(&mut c);
    assert!(rows.len() > 20);
    assert!(s.broke, "{s:?}");
    let ratio = s.break_ratio().unwrap();
    assert!((0.6..2.0).contains(&ratio), "{s:?}");
    let r = s.max_runup_m.unwrap();
    assert!(r.is_finite() && r > 0.0 && r < 0.285, "{s:?}");
    assert_eq!(json["broke"], serde_json::Value::Bool(true));
    assert!(json["max_runup_m"].as_f64().is_some());
    assert!(json["bed_layer_ratio_max"].as_f64().is_some());
}

// ---------------------------------------------------------------- verification (slow)

/// The issue's plane-beach verification: 1:15, H/h = 0.3, h = 0.3 m at `dp`.
fn plane_beach_15(dp: &str) -> (Vec<Vec<f64>>, BreakingSummary) {
    let mut c = case(
        "plane-beach",
        &[("dp_m", dp), ("threads", "1"), ("output_every_s", "0.02")],
    );
    let (rows, s, json) = run_case(&mut c);
    eprintln!("plane-beach dp = {dp}: {}", serde_json::Value::Object(json));
    (rows, s)
}

#[test]
#[ignore]
fn issue_6_plane_beach_1_15_plunges_at_the_breaker_index() {
    // h/dp = 20 (H = 6 dp). Fails (measured session 3 with h = 2 dp, 8,226 particles, 6 min on
    // 2 threads): the colour-field surface "overturns" at x 7.09 m over 0.062 m of water
    // (H_b/h_b 1.73; BRIEF eq. 6a, 1.1 xi^(1/6), gives 0.97 for xi 0.45), but the frames show
    // that this is a void between the surface layers of the front, which peel off as sheets,
    // not a plunging jet; the front then steepens to a slope of 2.2 at the shoreline. At
    // h/dp = 10 the front only passes 45 degrees at 0.027 m (H_b/h_b 3.4, spilling).
    // Session 6: only an open lip counts as overturning now (breaking.rs), so the void is no
    // longer a break: at h/dp 20 no open lip is seen over water and the break is the front
    // passing 45 degrees at 2.64 s, x 7.02 m, h_b 0.067 m (H_b/h_b 1.49, spilling; 346 s on
    // 1 thread); h/dp 15: 2.72 s, 0.056 m, 1.85; h/dp 32 (session 5's run re-read): the open
    // lip at 2.98 s over 0.025 m of water (H_b/h_b 4.4, plunging), with the front vertical
    // (slope ~3) at 2.86-2.88 s over 0.037-0.040 m and the crest 0.111-0.118 m: H/h 2.8-3.0,
    // the solitary-wave index on 1:15 of the tradeoff's references (SPM 1984 via CEM: 3.07;
    // Grilli et al. 1997, recalled: 2.76). With the `still` initial lattice (the default
    // since session 6; the numbers above are `square`'s) h/dp 20 plunges with an open lip at
    // 2.96 s, x 7.58 m over 0.029 m of water (H_b/h_b 3.58; peak crest 0.112 m over 0.052 m,
    // 2.15; outputs every 0.04 s, 371 s on 1 thread; frames: a lip thrown over the face at 2.96 s, a closed curl at
    // 3.04 s), where `square` needs h/dp 32: it now fails on the band alone. At h/dp 32 on
    // `still` (21,062 particles, 1,353 s): the open lip at 3.00 s, x 7.67 m over 0.023 m
    // (H_b/h_b 4.58): the lip moves 0.09 m from h/dp 20 to 32 (session 12, h/dp 25, 12,854
    // particles, 1,084 s: 3.02 s, 7.66 m over 0.023 m, 4.26). Session 10: on extrapolated
    // walls the lip opens from h/dp 30 (3.02 s, 7.68 m, 4.41; h/dp 40: 2.98 s, 7.60 m, 3.87;
    // the front turns vertical over 3.48 and 2.95 times its depth), so neither bed meets the
    // band (next test; table in cases/plane_beach.rs). Session 17: the band is that of
    // periodic waves (BRIEF eq. 5-6); a train on this beach meets it
    // (`issue_6_plane_beach_1_15_train_plunges_in_the_breaker_index_band`: 1.03). This test
    // stays as the record of the solitary wave's own index. Session 20, the renormalised
    // default, as the test: the open lip at 3.04 s, x 7.63 m over 0.025 m (H_b/h_b 3.59),
    // plunging, bed layer 1.04: fails on the band as before.
    let (_, s) = plane_beach_15("0.015");
    assert!(s.broke, "{s:?}");
    assert_eq!(s.break_rule, Some("overturning"), "{s:?}");
    assert_eq!(s.breaker_type, "plunging", "{s:?}");
    let ratio = s.break_ratio().unwrap();
    assert!((0.7..=1.3).contains(&ratio), "H_b/h_b = {ratio}: {s:?}");
    // no toothpaste jet under the crest up to breaking
    let bl = s.bed_layer_ratio_max.unwrap();
    assert!(bl <= 1.2, "bed layer ratio {bl}");
}

/// The 1:15 beach (H/h 0.3) on the bed the `synolakis` case runs on, walls whose pressure is
/// extrapolated from the fluid (Adami et al. 2012), at h/dp 30: it plunges with an open lip over
/// water, as the default continuity walls do from h/dp 20. At h/dp 20 this bed shows no open
/// lip (the lip forms within two spacings of the bed; cases/plane_beach.rs). Measured as a CLI
/// run of this configuration (session 10, 18,511 particles, 2,031 s on 1 thread): open lip at
/// 3.02 s, x 7.68 m over 0.023 m of water (H_b/h_b 4.41), bed layer 1.12; the continuity walls'
/// lip at h/dp 32 was at 3.00 s, x 7.67 m, and this bed's at h/dp 40 at 2.98 s, x 7.60 m. The
/// break-index band is the other test's (it fails on both beds).
#[test]
#[ignore = "slow: 18,500 particles over 5.7 s, about 35 minutes on 1 thread"]
fn issue_6_plane_beach_1_15_plunges_on_extrapolated_walls() {
    let mut c = case(
        "plane-beach",
        &[
            ("dp_m", "0.01"),
            ("threads", "1"),
            ("output_every_s", "0.02"),
            ("wall_pressure", "extrapolated"),
        ],
    );
    let (_, s, json) = run_case(&mut c);
    eprintln!(
        "plane-beach h/dp 30, extrapolated walls: {}",
        serde_json::Value::Object(json)
    );
    assert!(s.broke, "{s:?}");
    assert_eq!(s.break_rule, Some("overturning"), "{s:?}");
    assert_eq!(s.breaker_type, "plunging", "{s:?}");
    assert!(s.overturned, "{s:?}");
    // over water, before the still shoreline (7.93 m)
    let hb = s.break_depth_m.unwrap();
    assert!(hb > 0.0, "{s:?}");
    let bl = s.bed_layer_ratio_max.unwrap();
    assert!(bl <= 1.2, "bed layer ratio {bl}");
}

/// Run the 1:15 beach with a train (`wave = cnoidal`, H/h 0.3 at the toe, T 2.5 s) at
/// `per_height` particles per height, outputs every 0.025 s (the lip opens and closes within
/// ~0.1 s); its JSON scalars.
fn train_beach_15(
    per_height: &str,
    threads: &str,
) -> (Vec<Vec<f64>>, serde_json::Map<String, serde_json::Value>) {
    let mut c = case(
        "plane-beach",
        &[
            ("wave", "cnoidal"),
            ("particles_per_height", per_height),
            ("output_every_s", "0.025"),
            ("threads", threads),
        ],
    );
    let s = run_quiet(&mut c);
    let m = s.scalars;
    eprintln!(
        "train on 1:15, {per_height} per height: {}",
        serde_json::Value::Object(m.clone())
    );
    // the analysed crest's break, inside its path's window
    let p = profile_probe(&c);
    let (a, b) = p.tracker.crest_range_at(num(&m, "break_t_s"));
    assert!((a..=b).contains(&num(&m, "break_x_m")), "{a}..{b}");
    (s.state.probe, m)
}

fn num(m: &serde_json::Map<String, serde_json::Value>, k: &str) -> f64 {
    m[k].as_f64().unwrap_or_else(|| panic!("{k} = {:?}", m[k]))
}

/// The issue's 1:15 beach at H/h 0.3 with a periodic train, the wave the breaker-index band
/// belongs to (BRIEF eq. 5-7: `gamma_b = H_b/h_b`, 0.78 on a flat bed, `1.1 xi_b^(1/6)` or
/// `1.2 xi_b^0.27` on a slope, with H_b crest to trough; a solitary wave has no trough and no
/// L0, and breaks at ~3 times its depth on this slope: the two tests above). T = 2.5 s is the
/// study's realistic train (13.3 s at 8.5 m) at Froude scale in the 0.3 m tank: xi_0 = 0.69,
/// plunging by BRIEF's bands. Measured (session 17, CLI, 1 thread; 10 per height as this
/// test): the second crest, the first interior one, plunges with an open lip at 8.03 s, x
/// 5.08 m (2.91 m up the slope) over 0.106 m of still water, H_b 0.109 m crest to trough
/// (zero-downcrossing: the crest and the trough behind it), H_b/h_b 1.03, where eq. 6a gives
/// 1.02 and 6b 1.06 for its xi_b 0.63; the lip touches down on the trough ahead and encloses
/// air (a closed pocket from 8.18 s); bed layer 0.96; 16,338 particles, 1,050 s CPU (as this
/// test, on 2 threads: the same run to the digit, 1,100 s sharing the machine). Session 20,
/// the wave cases' renormalised default, as this test: the open lip at 8.025 s, x 5.104 m,
/// H_b/h_b 1.022, plunging, bed layer 0.98: passes. Session 22, the breaking tracker's colour
/// grid on whole cells from the origin, as this test: the open lip at 8.025 s, x 5.1037 m,
/// H_b/h_b 1.0224, plunging: unchanged to four digits, passes (1,826 s, sharing the machine
/// with a 1-thread run).
#[test]
#[ignore = "slow: 16,300 particles over 9.6 s, about 12 minutes on 2 threads (18 sharing them)"]
fn issue_6_plane_beach_1_15_train_plunges_in_the_breaker_index_band() {
    let (rows, m) = train_beach_15("10", "2");
    assert_eq!(m["break_rule"], "overturning", "{m:?}");
    assert_eq!(m["breaker_type"], "plunging", "{m:?}");
    // the lip touches down and encloses air: a closed pocket under the crest within 0.3 s
    // of the open lip (measured: 0.15 s)
    let tb = num(&m, "break_t_s");
    assert!(
        rows.iter()
            .any(|r| r[col::T] > tb && r[col::T] <= tb + 0.3 && r[col::CAVITY] == 2.0),
        "no closed air pocket within 0.3 s of the break at {tb} s"
    );
    assert!(num(&m, "break_depth_m") > 0.0, "over water");
    let gamma = num(&m, "break_index");
    assert!((0.7..=1.3).contains(&gamma), "H_b/h_b = {gamma}");
    let bl = num(&m, "bed_layer_ratio_max");
    assert!(bl <= 1.2, "bed layer ratio {bl}");
}

/// Issue 6's resolution study of the plane beach with the train of the test above: 8, 10 and
/// 12 particles per height (dp 11.25, 9 and 7.5 mm), outputs every 0.025 s (the crest moves
/// ~0.04 m between outputs). Measured (session 17, CLI, 1 thread):
///
/// | per height | particles | open lip: t, x | h_b | H_b | H_b/h_b | CPU |
/// |---|---|---|---|---|---|---|
/// | 8 | 10,456 | 8.075 s, 5.157 m | 0.100 m | 0.107 m | 1.07 | 561 s |
/// | 10 | 16,338 | 8.025 s, 5.075 m | 0.106 m | 0.109 m | 1.03 | 1,050 s |
/// | 12 | 23,528 | 8.025 s, 5.098 m | 0.104 m | 0.111 m | 1.06 | 1,917 s |
///
/// The lip opens at the same output from 10 per height on, 0.08 m and then 0.02 m apart (half
/// an output's travel), and the index stays within 1.03-1.07 (eq. 6a 1.02, 6b 1.06). The test
/// asserts the shrinking step and that 10 to 12 moves the lip by less than an output's
/// travel, with every resolution plunging inside the band. Run as the test (session 17, 2
/// threads, sharing the machine with CI for 13 minutes): passes, the CLI runs to the digit,
/// 3,148 s. Session 20, the wave cases' renormalised default, as the test: lip at 8.075,
/// 8.025, 8.025 s, x 5.171, 5.104, 5.084 m (steps 0.067, 0.020 m), H_b/h_b 1.034, 1.022,
/// 1.022: passes (3,562 s sharing the machine).
#[test]
#[ignore = "slow: 10,500, 16,300 and 23,500 particles over 9.6 s, about 45 minutes on 2 threads"]
fn issue_6_plane_beach_train_resolution_study_converges() {
    let mut xs = Vec::new();
    for n in ["8", "10", "12"] {
        let (_, m) = train_beach_15(n, "2");
        assert_eq!(m["break_rule"], "overturning", "{n}: {m:?}");
        assert_eq!(m["breaker_type"], "plunging", "{n}: {m:?}");
        let gamma = num(&m, "break_index");
        assert!(
            (0.7..=1.3).contains(&gamma),
            "{n} per height: H_b/h_b = {gamma}"
        );
        xs.push(num(&m, "break_x_m"));
    }
    let (d1, d2) = ((xs[1] - xs[0]).abs(), (xs[2] - xs[1]).abs());
    eprintln!("break x {xs:?}: steps {d1:.3}, {d2:.3} m");
    assert!(d2 < d1, "break x {xs:?}: the steps do not shrink");
    assert!(
        d2 < 0.04,
        "break x {xs:?}: 10 to 12 per height moves it {d2} m"
    );
}

#[test]
#[ignore]
fn issue_6_synolakis_profiles_and_runup() {
    // d/20 with h = 1.5 dp (9,196 particles; 533 s CPU on 1 thread, session 9) on the case's
    // bed: wall pressure extrapolated from the fluid and smooth-bed friction C_f 0.003, so
    // that the swash rests on the bed and feels its friction (cases/synolakis.rs, with the
    // resolution table). Run-up is the water's edge (`synolakis::ShoreBand::water_edge`, session 20:
    // the body's shoreward end on the beach; up to session 19 the leading clump's tip,
    // `synolakis::ShoreBand::tongue_tip`, which the numbers below to session 19 are of); the lab
    // R/d = 0.545 is the power-law fit through the breaking lab points (REFERENCES.md 6).
    // Session 20, the wave cases' renormalised default, as this test: 0.0117, 0.0252, R/d
    // 0.4935 (-9.5 %; the tip's 0.539, -1.1 %), bed layer 1.05: the edge's run-up is lowest
    // at this coarsest resolution (0.519 and 0.526 at d/25 and d/30, the next test), and
    // not by chance: with the wall taper at 0.0201 it is 0.4930 (the tip 0.573).
    // Measured, session 9 (RMS of eta/d at t* = 15 and 20, maximum run-up R/d):
    //   d/15: 0.018, 0.023, 0.493 (-9.6 %)
    //   d/20: 0.014, 0.026, 0.526 (-3.6 %)   <- this test
    //   d/25: 0.012, 0.034, 0.538 (-1.3 %)
    //   d/30: 0.011, 0.037, 0.556 (+2.1 %)
    // Session 11, with the droplet rule (sph::droplets, default since): d/20, run as this test:
    // 0.0138, 0.0264, 0.508 (-6.8 %), bed layer 0.98, 865 s sharing the machine; d/25 (CLI):
    // 0.012, 0.034, 0.556 (+2.0 %); session 12 (CLI, 1 thread): d/15 0.018, 0.023, 0.474
    // (-13.1 %); d/30 0.011, 0.037, 0.561 (+2.8 %), 2,880 s; d/35 (dp 0.0043, 2 threads)
    // 0.010, 0.041, 0.575 (+5.4 %). Session 13, each fluid pair evaluated once
    // (sph::equations::pairs: the same scheme, its sums in another order), as this test:
    // 0.0138, 0.0264, 0.528 (-3.1 %), bed layer 0.98: the profiles to three digits, the
    // run-up 3.9 % up from rounding alone (1.0-1.1 % at d/25 and d/30, the convergence test).
    // Session 14 (the pair pass's neighbours collected first, one division per pair): 0.0138,
    // 0.0264, 0.529 (-2.9 %), bed layer 0.98.
    // The run-up settles on the lab's (within 0.526-0.556 d from d/20 to d/30); the t* = 20
    // RMS is the breaking front's lead, which grows with resolution and passes 0.03 d at d/25. On the
    // dynamic boundary's continuity walls (sessions 4-8) the swash rode 1.7 dp over the bed
    // and the run-up rose with resolution without converging (0.18 d at d/10 to 0.80 d at
    // d/30; d/20 passed by crossing the lab value: 0.013, 0.030, 0.533).
    let mut c = case(
        "synolakis",
        &[("dp_m", "0.0075"), ("h_over_dp", "1.5"), ("threads", "1")],
    );
    let (_, s, json) = run_case(&mut c);
    eprintln!("synolakis: {}", serde_json::Value::Object(json.clone()));
    for k in ["rms_t15_over_d", "rms_t20_over_d"] {
        let v = json[k].as_f64().unwrap();
        assert!(v < 0.03, "{k} = {v}");
    }
    let e = json["runup_error"].as_f64().unwrap();
    assert!(e.abs() <= 0.10, "run-up error {e}");
    let bl = s.bed_layer_ratio_max.unwrap();
    assert!(bl <= 1.2, "bed layer ratio {bl}");
}

/// The Synolakis run-up at d/25 and d/30 (h = 1.5 dp, 2 threads; about 37 minutes): each
/// within 10 % of the laboratory's and the two within 5 % of each other (the resolution no
/// longer moves it). With the droplet rule (`sph::droplets`, on by default since session 11),
/// measured on 1 thread (CLI): R/d 0.474, 0.508, 0.556, 0.561 at d/15, d/20, d/25, d/30
/// against the lab's 0.545 (-13.1, -6.8, +2.0, +2.8 %; steps 0.034, 0.048, 0.005 d: the run-up
/// rises with resolution to d/25 and nearly settles there, 0.9 % from d/25 to d/30; d/35, dp
/// 0.0043 m on 2 threads: 0.575, +5.4 %, 2.4 % above d/30). Before the rule
/// (session 9) it was 0.493, 0.526, 0.538, 0.556 and this test ran at d/20 and d/25 (0.5257,
/// 0.5384 as the test, session 10); the rule moved d/20 to 0.508 and d/25 to 0.556, 9.4 %
/// apart, so the pair moved up one resolution (session 12). On the continuity walls it was
/// 0.425, 0.533, 0.701, 0.795 from d/15 (cases/synolakis.rs). As this test (session 13, with
/// each fluid pair evaluated once, `sph::equations::pairs`, which sums in another order):
/// 0.5502 and 0.5551 (+0.9 and +1.8 %, 0.9 % apart; 2,206 s on 2 threads): the rounding-level
/// change moved d/25 by 1.0 % and d/30 by 1.1 % against the CLI runs above, the size of a
/// breaking run's sensitivity to the order of its sums.
///
/// Session 20: the wave cases' default is the renormalised gradients, under which the
/// leading clump's tip, the run-up up to here, is noise (d/25: 0.581 and 0.523 for two runs
/// that differ in a wall taper of 0.02 against 0.0201); the run-up is now the water body's
/// edge (`synolakis::ShoreBand::water_edge`: 0.5131 and 0.5147 for those two runs). As this test: R/d
/// 0.5194 at d/25 and 0.5259 at d/30 (-4.8 and -3.6 %, 1.3 % apart; with d/20's 0.4935 the
/// steps are 0.026 and 0.0065 d); 1,470 s on 2 threads sharing the machine with another
/// test. The plain scheme at d/25 (CLI): 0.5495 (+0.8 %), the tip 0.5499.
#[test]
#[ignore = "slow: two Synolakis runs, 14,400 and 20,700 particles, about 37 minutes on 2 threads"]
fn issue_6_synolakis_runup_converges() {
    let lab = lab_runup_over_d(0.3).unwrap();
    let mut r = Vec::new();
    for dp in ["0.006", "0.005"] {
        let mut c = case(
            "synolakis",
            &[("dp_m", dp), ("h_over_dp", "1.5"), ("threads", "2")],
        );
        let (_, s, _) = run_case(&mut c);
        let ru = s.max_runup_m.unwrap() / 0.15;
        eprintln!("synolakis dp {dp}: R/d {ru:.4} (lab {lab:.4})");
        assert!((ru / lab - 1.0).abs() <= 0.10, "dp {dp}: R/d {ru} vs {lab}");
        r.push(ru);
    }
    assert!(
        (r[1] / r[0] - 1.0).abs() < 0.05,
        "run-up moves with resolution: {r:?}"
    );
}

/// Fluid particles inside the bed at the end of a run: below the top row of wall particles
/// (by a quarter spacing) of their own 1-dp column, seaward of the beach's toe (the back
/// wall's columns left out).
fn inside_the_bed(c: &Case, toe_x_m: f64) -> usize {
    let (f, b) = (&c.world.fluid, &c.world.bound);
    let dp = c.world.params.dp_m;
    let col = |x: f64| (x / dp).floor() as i64;
    let mut top = std::collections::HashMap::new();
    for i in 0..b.len() {
        let t = top.entry(col(b.x[i])).or_insert(f64::NEG_INFINITY);
        *t = b.z[i].max(*t);
    }
    (0..f.len())
        .filter(|&i| f.x[i] > toe_x_m)
        .filter(|&i| {
            top.get(&col(f.x[i]))
                .is_some_and(|&t| f.z[i] < t - 0.25 * dp)
        })
        .count()
}

#[test]
fn issue_6_renormalised_swash_stays_on_the_bed() {
    // Synolakis' wave at d/10 to t = 3.2 s (its swash up the 1:19.85 beach from 2.5 s), the
    // fluid pairs' gradients renormalised at half weight. Session 18's form (no floor under
    // M's eigenvalues, the full weight up to the walls) put swash particles into the bed
    // from 2.8 s (measured at d/10: 5-7 of them by 2.84-3.03 s, falling through; at d/20 the
    // run diverged at 4.47 s) where the film is thinner than the kernel's support: the
    // surface cuts it above and the wall completes it below, and the corrected continuity
    // carries the film's stretching as tension, which pulls its particles into the wall.
    // Tapered to the plain gradient within about 1.5 dp of the walls (`gradient_correction_
    // wall_fraction`, default 0.02), with the stretch capped at 2 (`gradient_correction_floor`
    // 0.5), none enter it (session 19; d/20 and d/25 then run to the end: 0.0117 and 0.0100 d
    // RMS at t* = 15).
    let toe = |c: &Case| synolakis_probe(c).beach.toe_x_m;
    let base = [
        ("dp_m", "0.015"),
        ("t_end_s", "3.2"),
        ("threads", "1"),
        ("gradient_correction", "renormalised"),
        ("gradient_correction_weight", "0.5"),
    ];
    // inside the bed at the end, by the bed's wall particles, and the run's own penetration
    // diagnostic (diagnostics.csv `penetrated`, its most at any output)
    let go = |kv: &[(&str, &str)]| -> (usize, f64) {
        let mut c = case("synolakis", kv);
        let s = run_quiet(&mut c);
        let most = s.state.diag.iter().map(|r| r[4]).fold(0.0, f64::max);
        // the run-up of the water's edge (the body's) is never above the leading clump's
        let run_up = |k: &str| s.scalars[k].as_f64().unwrap();
        let (edge, tip) = (run_up("max_runup_m"), run_up("max_runup_tip_m"));
        eprintln!("{kv:?}: run-up by 3.2 s {edge} m, the leading clump's {tip} m");
        assert!(edge.is_finite() && tip >= edge, "edge {edge}, tip {tip}");
        (inside_the_bed(&c, toe(&c)), most)
    };
    let (n_now, d_now) = go(&base);
    let mut old_kv = base.to_vec();
    old_kv.extend([
        ("gradient_correction_floor", "0"),
        ("gradient_correction_wall_fraction", "inf"),
    ]);
    let (n_old, d_old) = go(&old_kv);
    eprintln!(
        "swash particles inside the bed at 3.2 s: {n_now} (session 18's form: {n_old}); \
         penetrated at most {d_now} ({d_old})"
    );
    assert_eq!(n_now, 0, "inside the bed");
    assert_eq!(d_now, 0.0, "penetrated");
    assert!(n_old >= 3, "session 18's form: {n_old} inside the bed");
    assert!(
        d_old >= 3.0,
        "session 18's form: penetrated at most {d_old}"
    );
}
