//! Issue 9: `surfbreak run` on the default pipeline: every column of `summary.csv`, the
//! comparison with the field table, the report and figures, a failing SPH scenario reported
//! with its diagnosis, bad pipeline files exit 2 naming the key.

use crate::util;

/// Split a CSV line (the summary's diagnosis may be quoted).
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    r.records()
        .map(|x| x.unwrap().iter().map(|s| s.to_string()).collect())
        .collect()
}

#[test]
fn issue_9_default_pipeline_writes_every_summary_column_report_and_figures() {
    let dir = util::temp_dir("pipeline-run");
    let out = dir.join("out");
    // The default pipeline file as it is, with a short SPH run (0.02 s of simulated time) so
    // that the test stays fast once the profile case exists; paths made absolute.
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/pipelines/whangamata.toml"))
        .unwrap()
        .replace("\"../data/", &format!("\"{root}/data/"))
        .replace("[sph]\n", "[sph]\nt_end_s = 0.02\n");
    assert!(text.contains("t_end_s = 0.02"));
    let p = dir.join("whangamata.toml");
    std::fs::write(&p, text).unwrap();
    let o = util::run(&[
        "run",
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert_eq!(j["scenarios"], 120);
    assert_eq!(j["rows"], 120);
    assert_eq!(j["fidelity"], "draft");
    // draft preset: 20 m cells over the synthetic site (0-800 m by 0-1400 m)
    assert_eq!(j["cell_m"], 20.0);
    let broke = j["breaking_swells"].as_u64().unwrap();
    assert!(broke > 0 && broke <= 120);
    let (mx, my) = (
        j["mean_peak_x_m"].as_f64().unwrap(),
        j["mean_peak_y_m"].as_f64().unwrap(),
    );
    assert!(
        (0.0..=800.0).contains(&mx) && (0.0..=1400.0).contains(&my),
        "{mx}, {my}"
    );
    // The scenario nearest the study's realistic train (H 2.1 m, T 13.3 s) in the matrix is
    // H = 2.0 m, T = 13 s; one direction of the five.
    let sph = j["sph_scenarios"].as_array().unwrap();
    assert_eq!(sph.len(), 1, "{j}");
    assert!(sph[0].as_str().unwrap().starts_with("H2.0_T13_D"), "{j}");

    let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows = csv_rows(&text);
    assert_eq!(rows.len(), 121);
    let head = &rows[0];
    for c in [
        "scenario",
        "height_m",
        "period_s",
        "direction_deg",
        "tide_m",
        "peak_x_m",
        "peak_y_m",
        "peak_depth_m",
        "iribarren",
        "breaker_type",
        "sim_height_m",
        "sim_l_m",
        "sim_w_m",
        "sim_theta_deg",
        "sim_l_over_w",
        "field_l_over_w_mean",
        "field_l_over_w_min",
        "field_l_over_w_max",
        "runtime_s",
    ] {
        assert!(head.iter().any(|h| h == c), "column {c} missing");
    }
    assert!(!text.to_lowercase().contains("nan"), "NaN written");
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    for r in &rows[1..] {
        assert_eq!(r.len(), head.len());
        // Field columns: the committed mean-position table, l/w 2.4961-4.1213.
        assert_eq!(r[col("field_l_over_w_min")], "2.4961");
        assert_eq!(r[col("field_l_over_w_max")], "4.1213");
        // Iribarren number and its band agree (BRIEF section 3's bands).
        let xi: f64 = r[col("iribarren")].parse().unwrap();
        let band = match xi {
            x if x < 0.4 => "spilling",
            x if x <= 2.0 => "plunging",
            _ => "collapsing-surging",
        };
        assert_eq!(r[col("breaker_type")], band);
        // Mead and Black (BRIEF eq. 28) from the row's own gradient.
        let g: f64 = r[col("break_gradient")].parse().unwrap();
        let mb: f64 = r[col("mead_black_l_over_w")].parse().unwrap();
        assert!((mb - (0.065 * g + 0.821)).abs() < 1e-12);
        // The peak is where H/h reached 0.78 (McCowan, capped): H_b = 0.78 h within rounding.
        let (h, d): (f64, f64) = (
            r[col("peak_wave_height_m")].parse().unwrap(),
            r[col("peak_depth_m")].parse().unwrap(),
        );
        assert!(h <= 0.78 * d + 1e-9, "{h} {d}");
    }
    // The SPH scenario (run here for 0.02 s only, so it cannot break): the row carries a
    // status, and a failure its diagnosis.
    let srow = rows
        .iter()
        .find(|r| r[0] == sph[0].as_str().unwrap())
        .unwrap();
    assert_eq!(srow[col("sph")], "run");
    let st = &srow[col("status")];
    assert!(
        ["ok", "no-barrel", "no-break", "failed"].contains(&st.as_str()),
        "{st}"
    );
    if st == "failed" {
        assert!(srow[col("diagnosis")].contains("sph"), "{srow:?}");
        assert_eq!(srow[col("sim_l_m")], "");
    }
    // The SPH scenario's refraction field as CF NetCDF (classic format: "CDF" magic).
    let nc = std::fs::read(out.join(sph[0].as_str().unwrap()).join("field.nc")).unwrap();
    assert_eq!(&nc[..3], b"CDF");
    let others = rows[1..]
        .iter()
        .filter(|r| r[col("status")] == "profile-only")
        .count();
    assert_eq!(others, 119);

    let prof = std::fs::read_to_string(out.join("H1.6_T12_D80/profile.csv")).unwrap();
    assert!(prof.starts_with("s_m,x_m,y_m,depth_m"));
    // The deepest point of the peak profile is on the 8-8.5 m shelf (BRIEF section 3).
    let max_depth = prof
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    assert!((7.5..=8.7).contains(&max_depth), "max depth {max_depth}");
    // Report and figures (PNG signature).
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for s in [
        "## SPH scenarios",
        "Mead",
        "## Failed scenarios",
        "site_map.png",
    ] {
        assert!(report.contains(s), "report lacks {s}");
    }
    for f in ["site_map.png", "profiles.png", "barrels.png"] {
        let b = std::fs::read(out.join(f)).unwrap();
        assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn issue_9_bad_pipeline_files_and_options_exit_2_naming_the_key() {
    let dir = util::temp_dir("pipeline-bad");
    let out = dir.join("out");
    let soundings = format!(
        "{}/data/whangamata_soundings.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    for (text, key) in [
        (
            "[site]\nsoundings = \"x.csv\"\ncel_m = 3\n".to_string(),
            "cel_m",
        ),
        (
            format!("[site]\nsoundings = \"{soundings}\"\n[sph]\nscenario = \"all\"\n"),
            "scenario",
        ),
        (
            format!("[site]\nsoundings = \"{soundings}\"\n[outputs]\nfigure = true\n"),
            "figure",
        ),
        (
            format!("fidelity = \"ultra\"\n[site]\nsoundings = \"{soundings}\"\n"),
            "fidelity",
        ),
        (
            format!("[site]\nsoundings = \"{soundings}\"\n[sph]\nscenarios = \"some\"\n"),
            "sph.scenarios",
        ),
        (
            format!(
                "[site]\nsoundings = \"{soundings}\"\n[swells]\nheight_m = [-1.0]\nperiod_s = [10.0]\ndirection_deg = [80.0]\n"
            ),
            "swells.height_m",
        ),
        (
            format!("[site]\nsoundings = \"{soundings}\"\n[stability]\nrun = true\nsteps = 3\n"),
            "steps",
        ),
    ] {
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, &text).unwrap();
        let o = util::run(&["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains(key),
            "{key}: {}",
            util::stderr(&o)
        );
    }
    for (args, key) in [
        (vec!["--fidelity", "ultra"], "--fidelity"),
        (vec!["--shard", "3/2"], "--shard"),
        (vec!["--shard", "x"], "--shard"),
        (vec!["--scenario", "H9.9_T1_D0"], "H9.9_T1_D0"),
    ] {
        let mut a = vec!["run", "--out", out.to_str().unwrap()];
        a.extend(args);
        let o = util::run(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains(key),
            "{key}: {}",
            util::stderr(&o)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
