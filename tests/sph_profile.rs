//! Issue 6: the `solitary-tank` and `profile` SPH cases. The verification runs at resolution
//! are `#[ignore]` (`cargo test --release -- --ignored sph_profile`).

use surfbreak::sph::{RunOptions, build_case, run};
use surfbreak::waves::linear_wave;

fn sets(kv: &[(&str, &str)]) -> Vec<(String, String)> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn json_f(m: &serde_json::Map<String, serde_json::Value>, k: &str) -> f64 {
    m.get(k)
        .and_then(|v| v.as_f64())
        .unwrap_or_else(|| panic!("{k} missing or null in {m:?}"))
}

/// A synthetic profile: 8 m deep for 100 m, then a 1:25 beach up to 4 m above water.
fn write_plane_profile(dir: &std::path::Path) -> std::path::PathBuf {
    let p = dir.join("profile.csv");
    let mut s = String::from("s_m,x_m,y_m,depth_m\n");
    for i in 0..=400 {
        let sm = i as f64;
        let d = if sm < 100.0 {
            8.0
        } else {
            8.0 - (sm - 100.0) / 25.0
        };
        s.push_str(&format!("{sm},{sm},0,{d}\n"));
    }
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn issue_6_profile_setup_is_derived_from_the_scene() {
    let dir = crate::util::temp_dir("profile-setup");
    let prof = write_plane_profile(&dir);
    let (h0, t, d0) = (1.5, 10.0, 8.0);
    let c = build_case(
        "profile",
        &sets(&[
            ("profile", prof.to_str().unwrap()),
            ("height_m", "1.5"),
            ("period_s", "10"),
            ("particles_per_height", "4"),
        ]),
    )
    .expect("builds");
    let m = c.scalars(&[]);
    let setup = m["setup"].as_object().expect("setup object").clone();
    // independent: the depth where linearly shoaled H/d first reaches 0.4 on the 1:25 slope
    let cg0 = linear_wave(t, d0).unwrap().group_velocity_m_s;
    let shoaled = |d: f64| h0 * (cg0 / linear_wave(t, d).unwrap().group_velocity_m_s).sqrt();
    let mut d = d0;
    while shoaled(d) / d < 0.4 {
        d -= 0.001;
    }
    let d_s = json_f(&setup, "start_depth_m");
    // the case scans in 0.25 m steps along s: 0.01 m of depth on 1:25
    assert!((d_s - d).abs() < 0.02, "start depth {d_s} vs {d}");
    let h_s = json_f(&setup, "start_height_m");
    assert!((h_s - shoaled(d_s)).abs() < 1e-9);
    // spacing from the height
    assert!((json_f(&setup, "dp_m") - h_s / 4.0).abs() < 1e-12);
    assert!((c.world.params.dp_m - h_s / 4.0).abs() < 1e-12);
    // duration: crest 2 leaves the piston at 1.9 T, travels, and has 0.75 T to break
    let travel = json_f(&setup, "travel_s");
    assert!((c.world.params.t_end_s - (1.9 * t + travel + 0.75 * t)).abs() < 1e-9);
    // the travel time is int dx / sqrt(g d): flat + slope (1:25 from d_s to d_b), analytic
    let s_b = json_f(&setup, "predicted_break_s_m");
    let flat = json_f(&setup, "flat_length_m");
    let d_b = 8.0 - (s_b - 100.0) / 25.0;
    let g = 9.81f64;
    let exact = flat / (g * d_s).sqrt() + 25.0 * 2.0 * (d_s.sqrt() - d_b.sqrt()) / g.sqrt();
    assert!(
        (travel / exact - 1.0).abs() < 0.01,
        "travel {travel} vs {exact}"
    );
    // predicted break where shoaled H/d = 0.78
    assert!((shoaled(d_b) / d_b - 0.78).abs() < 0.02, "H/d at break");
    // the particles fill the water: flat at d_s plus the slope to the shoreline, area / dp^2
    let dp = c.world.params.dp_m;
    let slope_len = d_s * 25.0;
    let area = flat * d_s + 0.5 * slope_len * d_s;
    let n = c.world.n_fluid() as f64;
    assert!(
        (n * dp * dp / area - 1.0).abs() < 0.05,
        "{n} particles for {area} m^2"
    );
    // the analysed crest is followed on its predicted path: the window opens at the analysis
    // start and is centred on the predicted break when the travel time has passed
    let probe = c
        .probe
        .as_any()
        .downcast_ref::<surfbreak::sph::cases::ProfileProbe>()
        .expect("a profile probe");
    let path = probe.tracker.crest_path.as_ref().expect("a crest path");
    let start = json_f(&m, "analysis_start_s");
    assert_eq!(path.start_s, start);
    assert!(probe.tracker.crest_range_at(start - 0.01) == probe.tracker.crest_range_m);
    // from the start on (even before the next path sample) the window, not the whole range
    assert!(probe.tracker.crest_range_at(start + 1e-6) != probe.tracker.crest_range_m);
    let (a, b) = probe.tracker.crest_range_at(1.9 * t + travel);
    let x_b = s_b + json_f(&setup, "x_offset_m");
    assert!(
        ((a + b) / 2.0 - x_b).abs() < 1.0,
        "window {a}..{b}, break at {x_b}"
    );
    // 0.4 local wavelengths sqrt(g d) T each side: neither neighbouring crest inside
    let half = 0.4 * (g * d_b).sqrt() * t;
    assert!(
        ((b - a) / 2.0 - half).abs() < 0.05 * half,
        "{a}..{b} vs {half}"
    );
    // the JSON says why
    assert!(
        setup["start_reason"]
            .as_str()
            .unwrap()
            .contains("start_ratio")
    );
}

#[test]
fn issue_6_profile_bad_input_names_the_key() {
    let e = build_case("profile", &sets(&[("height_m", "2")])).unwrap_err();
    assert!(e.to_string().contains("profile"), "{e}");
    let dir = crate::util::temp_dir("profile-bad");
    let prof = write_plane_profile(&dir);
    // already breaking at the seaward depth
    let e = build_case(
        "profile",
        &sets(&[("profile", prof.to_str().unwrap()), ("height_m", "7")]),
    )
    .unwrap_err();
    assert!(e.to_string().contains("breaking"), "{e}");
    // a missing file names the file
    let o = crate::util::run(&[
        "sph",
        "--case",
        "profile",
        "--set",
        "profile=/nonexistent/profile.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(crate::util::stderr(&o).contains("/nonexistent/profile.csv"));
    // a non-numeric depth names the line
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "s_m,depth_m\n0,8\n1,deep\n").unwrap();
    let e = build_case("profile", &sets(&[("profile", bad.to_str().unwrap())])).unwrap_err();
    assert!(e.to_string().contains("line 3"), "{e}");
}

/// Coarse solitary wave (10 particles per depth, 10 depths of travel, the wave cases' h = 2 dp):
/// measured (session 3) celerity +0.5 % above third order, 96.8 % of the height kept (with
/// h = 1.5 dp it was +7.1 % and 90 %); session 29, inviscid and renormalised (the default):
/// +0.47 %, 99.15 % (alpha = 0.01: 98.6 %). The bounds, 2 % and 94 %, are the issue's
/// celerity band and a margin of about half session 3's loss for particle noise.
#[test]
fn issue_6_solitary_tank_coarse() {
    let mut c = build_case(
        "solitary-tank",
        &sets(&[
            ("dp_m", "0.03"),
            ("travel_depths", "10"),
            ("output_every_s", "0.05"),
        ]),
    )
    .expect("builds");
    let s = run(&mut c, &RunOptions::default(), None).expect("runs");
    let cth = json_f(&s.scalars, "celerity_theory_m_s");
    let cs = json_f(&s.scalars, "celerity_m_s");
    let kept = json_f(&s.scalars, "height_retained");
    eprintln!("coarse solitary: c = {cs:.4} (theory {cth:.4}), height kept {kept:.4}");
    assert!((cs / cth - 1.0).abs() < 0.02, "celerity {cs} vs {cth}");
    assert!(kept > 0.94 && kept < 1.02, "height kept {kept}");
    // crest.csv rows: the crest moves forward at every output
    let rows = &s.state.probe;
    assert!(rows.windows(2).all(|w| w[1][1] > w[0][1]), "crest track");
    assert!(json_f(&s.scalars, "travel_depths") > 9.0);
}

/// The issue's solitary-wave check over 30 depths at `dp` (h = 2 dp). Measured (session 3,
/// release, 1 thread): H/h 0.2: 10 particles per depth celerity +0.8 %, 93.8 % kept (64 s);
/// 15 per depth +0.9 %, 95.8 %. H/h 0.4: 10 per depth -0.1 %, 92.2 % (69 s); 15 per depth
/// -0.3 %, 93.4 %. The height kept grows with resolution; the tests run 10 per depth.
/// Session 6 (the crest from the water's volume, the `still` lattice by default): H/h 0.2
/// +0.93 %, 95.5 %; H/h 0.4 +0.07 %, 92.6 % (`square`: 94.5 % and 91.7 %).
fn solitary_verification(alpha: &str, dp: &str) {
    let mut c = build_case(
        "solitary-tank",
        &sets(&[("alpha", alpha), ("dp_m", dp), ("threads", "1")]),
    )
    .expect("builds");
    let s = run(&mut c, &RunOptions::default(), None).expect("runs");
    let cth = json_f(&s.scalars, "celerity_theory_m_s");
    let cs = json_f(&s.scalars, "celerity_m_s");
    let kept = json_f(&s.scalars, "height_retained");
    eprintln!("solitary H/h {alpha}: c = {cs:.4} (theory {cth:.4}), height kept {kept:.4}");
    // issue 6: >= 90 % after 30 depths, celerity within 2 % of third order (session 29, the
    // inviscid default: H/h 0.2 kept 0.9917, c +0.63 %; 0.4 kept 0.9641, c -0.21 %; session
    // 20 with alpha = 0.01: 0.9754, +0.64 %; 0.9416, -0.24 %)
    assert!(json_f(&s.scalars, "travel_depths") >= 29.0);
    assert!(kept >= 0.9, "height kept {kept}");
    assert!((cs / cth - 1.0).abs() <= 0.02, "celerity {cs} vs {cth}");
}

#[test]
#[ignore = "slow: 4,800 particles over 4.8 s, about 1 minute; cargo test --release -- --ignored sph_profile"]
fn issue_6_solitary_tank_0_2() {
    solitary_verification("0.2", "0.03");
}

#[test]
#[ignore = "slow: 5,000 particles over 4.2 s, about 1 minute; cargo test --release -- --ignored sph_profile"]
fn issue_6_solitary_tank_0_4() {
    solitary_verification("0.4", "0.03");
}

/// The default site's profile through the breaking peak of the scenario nearest the study's
/// realistic train (the pipeline's `H2.0_T13_D90` at the standard preset's 1 m profile spacing,
/// made here by `surfbreak run` with `scenarios = "none"`), written to `dir`.
fn default_site_profile(dir: &std::path::Path) -> std::path::PathBuf {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/pipelines/whangamata.toml"))
        .unwrap()
        .replace("\"../data/", &format!("\"{root}/data/"))
        .replace("scenarios = \"nearest\"", "scenarios = \"none\"");
    assert!(text.contains("scenarios = \"none\""));
    let p = dir.join("whangamata.toml");
    std::fs::write(&p, text).unwrap();
    let out = dir.join("out");
    let o = crate::util::run(&[
        "run",
        p.to_str().unwrap(),
        "--fidelity",
        "standard",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", crate::util::stderr(&o));
    out.join("H2.0_T13_D90").join("profile.csv")
}

/// Issue 6: the default site's profile with the study's realistic train (H = 2.1 m,
/// T = 13.3 s at 8.5 m, BRIEF section 6) breaks with an overturning lip over air, which the
/// study never achieved, and without toothpaste jets (bed layer <= 1.2 times the column's
/// depth-averaged velocity under the crest up to the break). Run at the standard preset's
/// set-up (10 particles per height, h = 2 dp, CFL 0.3, output every 0.25 s). Measured:
/// session 5, plunging at x 112.7 m, t 41.0 s, H_b/h_b 0.70, bed layer 0.95; session 6 (only
/// an open lip counts), plunging at x 127.8 m, t 43.0 s, H_b/h_b 0.87, bed layer 0.95 (688 s):
/// the frame at 41.0 s had three crossings but no open lip; the open lip comes 2 s and 15 m
/// later. Session 20, the wave cases' renormalised default, as the test: plunging at x
/// 124.6 m, t 43.0 s, H_b/h_b 0.71, bed layer 0.92.
#[test]
#[ignore = "slow: 16,000 particles over 50 s of a 13.3 s train, about 12 minutes on 2 threads; cargo test --release -- --ignored sph_profile"]
fn issue_6_profile_realistic_train_plunges_on_the_default_site() {
    let dir = crate::util::temp_dir("profile-realistic");
    let prof = default_site_profile(&dir);
    let mut c = build_case(
        "profile",
        &sets(&[
            ("profile", prof.to_str().unwrap()),
            ("height_m", "2.1"),
            ("period_s", "13.3"),
            ("seaward_depth_m", "8.5"),
            ("particles_per_height", "10"),
            ("output_every_s", "0.25"),
            ("cfl", "0.3"),
            ("h_over_dp", "2"),
        ]),
    )
    .expect("builds");
    let s = run(&mut c, &RunOptions::default(), None).expect("runs");
    let m = &s.scalars;
    eprintln!(
        "realistic train: {} by {:?} at x {:?} m, t {:?} s, H_b/h_b {:?}, bed layer {:?}",
        m["breaker_type"],
        m["break_rule"],
        m["break_x_m"],
        m["break_t_s"],
        m["break_height_over_depth"],
        m["bed_layer_ratio_max"]
    );
    assert_eq!(m["broke"], true);
    assert_eq!(m["break_rule"], "overturning");
    assert_eq!(m["breaker_type"], "plunging", "an overturning lip over air");
    let ratio = json_f(m, "bed_layer_ratio_max");
    assert!(ratio <= 1.2, "bed layer {ratio} of the column velocity");
    // the analysed crest (not the one ahead): it breaks after the analysis window opens, inside
    // the window of its predicted path (a first version of the path opened 0.02 s late, and
    // the row in that gap saw the ramp crest break at 154.8 m, 33.75 s)
    let tb = json_f(m, "break_t_s");
    assert!(tb >= json_f(m, "analysis_start_s"));
    let probe = c
        .probe
        .as_any()
        .downcast_ref::<surfbreak::sph::cases::ProfileProbe>()
        .unwrap();
    let (a, b) = probe.tracker.crest_range_at(tb);
    let xb = json_f(m, "break_x_m");
    assert!(
        (a..=b).contains(&xb) && (a, b) != probe.tracker.crest_range_m,
        "break at {xb} m outside the path's window {a}..{b} at {tb} s"
    );
}

/// Issue 6's resolution study of the profile case, on the issue's case: the study's realistic
/// train (H 2.1 m, T 13.3 s at 8.5 m) over the default site's `H2.0_T13_D90` profile at 6, 8
/// and 10 particles per height, with the other keys of the realistic-train test above (h = 2 dp,
/// CFL 0.3, outputs every 0.25 s, in which the crest moves ~1.6 m; break = the first output
/// with an open lip over the analysed crest). Measured (session 11, this configuration as CLI
/// runs, 1 thread each, two at a time; continuity walls, the case's default):
///
/// | per height | particles | dp (m) | break t (s) | break x (m) | h_b (m) | H_b (m) | H_b/h_b | peak H/h | bed layer | CPU |
/// |---|---|---|---|---|---|---|---|---|---|---|
/// | 6 | 5,696 | 0.381 | 44.25 | 136.4 | 2.30 | 1.67 | 0.73 | 0.89 | 0.98 | 303 s |
/// | 8 | 10,134 | 0.285 | 43.50 | 131.0 | 2.41 | 1.85 | 0.77 | 0.95 | 0.91 | 963 s |
/// | 10 | 15,840 | 0.228 | 43.00 | 127.8 | 2.45 | 2.13 | 0.87 | 0.93 | 0.95 | 1,548 s |
/// | 12 | 22,814 | 0.190 | 42.75 | 126.6 | 2.47 | 2.16 | 0.87 | 0.94 | 0.94 | 3,093 s |
///
/// The break point converges (steps 5.5, 3.2 and 1.1 m; Richardson limit from 8, 10, 12
/// ~126.0 m, 10 per height within 1.8 m = 1.4 % of it), and so do the break depth (steps 0.11,
/// 0.05, 0.02 m) and height (0.18, 0.29, 0.03 m; H_b/h_b 0.73, 0.77, 0.87, 0.87; the lip is
/// read once per output, while the crest grows fast just before it opens). The test runs 6, 8
/// and 10 (12 costs twice 10). No droplet was reset in any of them
/// (`sph::droplets`: on these walls no particle leaves the water below rho0). The pipeline's
/// H 2.0 m, T 13 s scenario (session 5, before only an open lip counted as a break) moved
/// 7.4, 3.2 and 1.3 m from 6 to 8, 10 and 12 per height. The test asserts that the steps in
/// position and depth shrink and that 8 to 10 moves the break by less than 2.5 outputs of
/// travel (4 m). Session 20, the wave cases' renormalised default, as the test: break x
/// 130.8, 127.3, 124.6 m (steps 3.5, 2.7 m), depth 2.409, 2.462, 2.503 m (steps 0.053,
/// 0.041 m), all plunging: passes.
#[test]
#[ignore = "slow: 6, 8 and 10 particles per height on the default site's profile, about 25 minutes on 2 threads; cargo test --release -- --ignored sph_profile"]
fn issue_6_profile_resolution_study_converges() {
    let dir = crate::util::temp_dir("profile-resolution");
    let prof = default_site_profile(&dir);
    let mut xs = Vec::new();
    let mut depths = Vec::new();
    for n in ["6", "8", "10"] {
        let mut c = build_case(
            "profile",
            &sets(&[
                ("profile", prof.to_str().unwrap()),
                ("height_m", "2.1"),
                ("period_s", "13.3"),
                ("seaward_depth_m", "8.5"),
                ("particles_per_height", n),
                ("output_every_s", "0.25"),
                ("cfl", "0.3"),
                ("h_over_dp", "2"),
            ]),
        )
        .expect("builds");
        let s = run(&mut c, &RunOptions::default(), None).expect("runs");
        let m = &s.scalars;
        eprintln!(
            "{n} per height: {} at x {:?} m, t {:?} s, depth {:?} m, peak H/h {:?}",
            m["breaker_type"],
            m["break_x_m"],
            m["break_t_s"],
            m["break_depth_m"],
            m["peak_height_over_depth"]
        );
        assert_eq!(m["break_rule"], "overturning", "{n}: {m:?}");
        assert_eq!(m["breaker_type"], "plunging", "{n}: {m:?}");
        // the analysed crest's break: inside its path's window
        let probe = c
            .probe
            .as_any()
            .downcast_ref::<surfbreak::sph::cases::ProfileProbe>()
            .unwrap();
        let (a, b) = probe.tracker.crest_range_at(json_f(m, "break_t_s"));
        assert!((a..=b).contains(&json_f(m, "break_x_m")), "{n}: {a}..{b}");
        xs.push(json_f(m, "break_x_m"));
        depths.push(json_f(m, "break_depth_m"));
    }
    let (d1, d2) = ((xs[0] - xs[1]).abs(), (xs[1] - xs[2]).abs());
    assert!(d2 < d1, "break x {xs:?}: the steps do not shrink");
    assert!(
        d2 < 4.0,
        "break x {xs:?}: 8 to 10 per height moves it {d2} m"
    );
    let (e1, e2) = ((depths[0] - depths[1]).abs(), (depths[1] - depths[2]).abs());
    assert!(e2 < e1, "break depth {depths:?}: the steps do not shrink");
}
