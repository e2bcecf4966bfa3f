//! Issue 9: the stability corners as a pipeline mode; slow end-to-end runs
//! (`cargo test --release -- --ignored pipeline_study`): the
//! default study at the standard preset with its SPH scenario, the tradeoff, and the
//! stability-at-extremes matrix. They need the `profile` SPH case (built on another branch)
//! to pass in full.

use crate::pipeline_run::csv_rows;
use crate::util;

#[test]
fn issue_9_stability_corners_as_a_pipeline_mode_are_listed_in_the_report() {
    // Pipeline mode with the 8 corners (H 0.3 and 4 m, T 4 and 20 s, slopes 1:5 and 1:100),
    // coarse resolution, 20 SPH steps each, on a one-swell study.
    let dir = util::temp_dir("pipeline-stability");
    let root = env!("CARGO_MANIFEST_DIR");
    let p = dir.join("s.toml");
    std::fs::write(
        &p,
        format!(
            "[site]\nsoundings = \"{root}/data/whangamata_soundings.csv\"\n\
             [swells]\nheight_m = [2.0]\nperiod_s = [13.0]\ndirection_deg = [80.0]\n\
             [sph]\nscenarios = \"none\"\n[outputs]\nfigures = false\n\
             [stability]\nrun = true\nmax_steps = 20\n"
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = util::run(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let rows = csv_rows(&std::fs::read_to_string(out.join("stability.csv")).unwrap());
    assert_eq!(rows.len(), 9);
    let h = &rows[0];
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    for r in &rows[1..] {
        // Theory at the seaward depth 2.5 H (H/d = 0.4). The cnoidal parameter lies in (0, 1]
        // (it rounds to 1 in double precision for the most solitary-like train: H 0.3 m, T 20 s
        // on 0.75 m, Ursell number about 5000). Where first-order cnoidal theory has no solution
        // (a short wave), the stream-function wave gives the wavelength: between 0.5 and 1.2
        // deep-water L0 = g T^2 / 2 pi (finite depth shortens it, nonlinearity lengthens it).
        // A wave steeper than the highest steady wave has no solution at all: only H 4 m,
        // T 4 s (H/L0 = 0.16, above the limiting steepness of about 1/7) must say so.
        let (hh, t): (f64, f64) = (
            r[c("height_m")].parse().unwrap(),
            r[c("period_s")].parse().unwrap(),
        );
        let l0 = 9.81 * t * t / (2.0 * std::f64::consts::PI);
        if hh / l0 > 1.0 / 7.0 {
            assert!(r[c("theory")].contains("highest wave"), "{r:?}");
        } else {
            assert_eq!(r[c("theory")], "ok", "{r:?}");
            match r[c("cnoidal_m")].parse::<f64>() {
                Ok(m) => assert!(m > 0.0 && m <= 1.0, "{r:?}"),
                Err(_) => {
                    let l: f64 = r[c("stream_function_l_m")].parse().unwrap();
                    assert!(l > 0.5 * l0 && l < 1.2 * l0, "{r:?}");
                }
            }
        }
        // BRIEF eq. 7 by hand for the row.
        let g: f64 = r[c("slope_g")].parse().unwrap();
        let xi: f64 = r[c("iribarren")].parse().unwrap();
        assert!((xi - (1.0 / g) / (hh / l0).sqrt()).abs() < 1e-12);
        // SPH: finite, or stopped with a diagnosis.
        assert!(
            r[c("sph")] == "finite" || !r[c("diagnosis")].is_empty(),
            "{r:?}"
        );
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Stability at the extremes"));
    assert!(report.contains("| 0.3 | 4 | 1:5 |"), "{report}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[ignore = "slow: 192 set-ups, 50 SPH steps each, about 8 minutes (497 s, session 5)"]
fn issue_9_full_stability_matrix() {
    let dir = util::temp_dir("pipeline-stability-full");
    let cases =
        surfbreak::pipeline::stability::matrix(true, surfbreak::pipeline::Fidelity::Standard);
    assert_eq!(cases.len(), 192);
    let res = surfbreak::pipeline::stability::run_matrix(&cases, &dir, 50).unwrap();
    let finite = res.iter().filter(|r| r.sph == "finite").count();
    eprintln!("stability: {finite} of {} finite", res.len());
    for r in &res {
        assert!(r.sph == "finite" || !r.diagnosis.is_empty(), "{r:?}");
        assert!(r.theory == "ok" || !r.theory.is_empty());
    }
    eprintln!(
        "{}",
        std::fs::read_to_string(dir.join("stability.md")).unwrap()
    );
}

#[test]
#[ignore]
fn issue_9_stability_corners_at_the_fine_resolution() {
    // The 8 corners (H 0.3 and 4 m, T 4 and 20 s, slopes 1:5 and 1:100) at the very fine
    // resolution (24 particles per wave height, up to ~3e5 particles) and both ends of the
    // preset's Mach range, 20 steps each: finite, or a diagnosis. Theory fails exactly where
    // the wave is steeper than the highest steady wave (H 4 m, T 4 s: H/L0 = 0.16 > 1/7).
    use surfbreak::pipeline::stability::{RESOLUTIONS, matrix, run_matrix};
    let dir = util::temp_dir("pipeline-stability-fine");
    let (lo, hi) = surfbreak::pipeline::Fidelity::Standard.preset().mach_range;
    let mut cases = Vec::new();
    for mach in [lo, hi] {
        for mut c in matrix(false, surfbreak::pipeline::Fidelity::Standard) {
            c.particles_per_height = RESOLUTIONS[1];
            c.mach = mach;
            cases.push(c);
        }
    }
    assert_eq!(cases.len(), 16);
    let res = run_matrix(&cases, &dir, 20).unwrap();
    eprintln!(
        "{}",
        std::fs::read_to_string(dir.join("stability.md")).unwrap()
    );
    for r in &res {
        assert!(r.sph == "finite" || !r.diagnosis.is_empty(), "{r:?}");
        let steep =
            r.case.height_m / (9.81 * r.case.period_s.powi(2) / std::f64::consts::TAU) > 1.0 / 7.0;
        assert_eq!(r.theory != "ok", steep, "{r:?}");
        if !steep {
            assert_eq!(r.sph, "finite", "{r:?}");
            assert_eq!(r.steps, 20, "{r:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[ignore = "slow: the default study at draft and standard, about 13 minutes (37 s and 11 min 45 s, session 4)"]
fn issue_9_default_study_end_to_end_at_draft_and_standard() {
    // The whole default study with its SPH scenario; needs the profile case.
    for fidelity in ["draft", "standard"] {
        let dir = util::temp_dir(&format!("pipeline-e2e-{fidelity}"));
        let out = dir.join("out");
        let t0 = std::time::Instant::now();
        let o = util::run(&[
            "run",
            "--out",
            out.to_str().unwrap(),
            "--fidelity",
            fidelity,
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
        eprintln!("{fidelity}: {:.1} s wall", t0.elapsed().as_secs_f64());
        let j = util::json(&o);
        assert_eq!(j["status"]["failed"], 0, "{j}");
        let rows = csv_rows(&std::fs::read_to_string(out.join("summary.csv")).unwrap());
        let h = &rows[0];
        let sph = j["sph_scenarios"][0].as_str().unwrap();
        let r = rows.iter().find(|r| r[0] == sph).unwrap();
        let c = |n: &str| h.iter().position(|x| x == n).unwrap();
        eprintln!(
            "{fidelity}: {sph}: status {}, {}",
            r[c("status")],
            r[c("diagnosis")]
        );
        // a barrel when the wave plunged; otherwise a stated reason
        if r[c("status")] == "ok" {
            let lw: f64 = r[c("sim_l_over_w")].parse().unwrap();
            assert!(lw > 0.5 && lw < 10.0, "{lw}");
            // the range over the barrel's checks holds the barrel (docs/barrel.md step 6)
            let v = |n: &str| r[c(n)].parse::<f64>().unwrap();
            let (lo, hi) = (v("sim_l_over_w_lo"), v("sim_l_over_w_hi"));
            let checks = v("sim_l_over_w_checks");
            eprintln!("{fidelity}: l/w {lw:.3}, {lo:.3} to {hi:.3} over {checks} checks");
            assert!(lo <= lw && lw <= hi && (0.0..=3.0).contains(&checks));
        } else {
            assert!(!r[c("diagnosis")].is_empty());
        }
        // nothing changed: a re-run from the cache
        let t1 = std::time::Instant::now();
        let o = util::run(&[
            "run",
            "--out",
            out.to_str().unwrap(),
            "--fidelity",
            fidelity,
        ]);
        assert_eq!(o.status.code(), Some(0));
        eprintln!("{fidelity}: re-run {:.1} s", t1.elapsed().as_secs_f64());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
#[ignore = "slow: every preset's verification cases and default scene, 92 minutes of one core (session 30; the fine scene alone an hour)"]
fn issue_9_tradeoff_table_and_pareto_plot() {
    let dir = util::temp_dir("pipeline-tradeoff");
    let out = dir.join("t");
    let o = util::run(&["tradeoff", "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let rows = csv_rows(&std::fs::read_to_string(out.join("tradeoff.csv")).unwrap());
    let h = &rows[0];
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    for r in &rows[1..] {
        eprintln!("{}", r.join(" | "));
        if r[c("status")] == "measured" {
            let e: f64 = r[c("error")].parse().unwrap();
            assert!(e.is_finite() && e >= 0.0);
        } else {
            assert!(!r[c("note")].is_empty(), "{r:?}");
        }
    }
    // The seiche period converges with resolution (measured: 8.6 %, 3.2 %, 2.8 % from draft to
    // fine against full linear dispersion when draft had 8 particles per height; at 5 the
    // draft basin cannot carry the 0.02 m amplitude and its row says so).
    let seiche: Vec<f64> = rows[1..]
        .iter()
        .filter(|r| r[c("case")] == "seiche" && r[c("status")] == "measured")
        .map(|r| r[c("error")].parse().unwrap())
        .collect();
    assert!(seiche.len() >= 2, "{seiche:?}");
    assert!(seiche[seiche.len() - 1] <= seiche[0], "{seiche:?}");
    // The solitary wave at h = 2 dp (standard, fine; h/dp 20 and 32) is within the issue-6
    // 2 % of third order over the 10-depth track (h/dp 10 at h = 2 dp gave +0.5 %; inviscid,
    // the case's default since session 29, `tradeoff --no-scene --case solitary-tank`: +0.74,
    // +0.83 and +0.87 % at draft, standard and fine, height kept 0.975, 0.987 and 0.982).
    for r in &rows[1..] {
        if r[c("case")] == "solitary-tank"
            && r[c("metric")] == "celerity vs third order"
            && r[c("preset")] != "draft"
        {
            assert_eq!(r[c("status")], "measured", "{r:?}");
            let e: f64 = r[c("error")].parse().unwrap();
            assert!(e < 0.02, "{r:?}");
        }
    }
    let png = std::fs::read(out.join("pareto.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn issue_9_tradeoff_quick_look_measures_what_exists_and_names_what_does_not() {
    // The draft preset only, verification runs shortened (--time-scale 0.05: the seiche to its
    // 2.5 s minimum, the dam break to T = 1.5, the drop to 0.25 ms), without the default scene
    // (its SPH run takes minutes; the ignored test below runs it) and without the wave cases
    // (tests/pipeline_tradeoff.rs measures them).
    let dir = util::temp_dir("pipeline-tradeoff-quick");
    let out = dir.join("t");
    let o = util::run(&[
        "tradeoff",
        "--fidelity",
        "draft",
        "--time-scale",
        "0.05",
        "--case",
        "seiche",
        "--case",
        "dambreak",
        "--case",
        "elliptic-drop",
        "--no-scene",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let rows = csv_rows(&std::fs::read_to_string(out.join("tradeoff.csv")).unwrap());
    let h = &rows[0];
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    let find = |case: &str| {
        rows[1..]
            .iter()
            .find(|r| r[c("case")] == case)
            .unwrap_or_else(|| panic!("no {case} row"))
    };
    // The elliptic drop against the exact ODE (BRIEF eq. 22): the study's SPH was 0.1-0.9 %
    // off; at 0.25 ms the axis has barely moved, so 1 % is a loose bound on a real number.
    let d = find("elliptic-drop");
    assert_eq!(d[c("status")], "measured", "{d:?}");
    let e: f64 = d[c("error")].parse().unwrap();
    assert!(e < 0.01, "{d:?}");
    let reference: f64 = d[c("reference")].parse().unwrap();
    // The reference is the exact axis (RK4 of eq. 22) at the time of the last output, which
    // the note gives ("t = ... s"): at or just past t_end = 0.25 ms.
    let note = &d[c("note")];
    let t: f64 = note
        .split("t = ")
        .nth(1)
        .and_then(|x| x.trim_end_matches(" s").parse().ok())
        .unwrap_or_else(|| panic!("{note}"));
    assert!((0.00025..0.0004).contains(&t), "{t}");
    let exact = surfbreak::pipeline::tradeoff::drop_semi_major_exact(t);
    assert!((reference - exact).abs() < 1e-12, "{reference} vs {exact}");
    // Cases not run are reported as such, never faked.
    for case in ["solitary-tank", "plane-beach"] {
        let r = find(case);
        assert_eq!(r[c("status")], "not available", "{r:?}");
        assert_eq!(r[c("error")], "", "{r:?}");
        assert!(!r[c("note")].is_empty(), "{r:?}");
    }
    // The draft seiche (dp = 0.05 m) cannot carry the case's 0.02 m amplitude: the basin
    // starts flat and the zero crossings of the centre offset are noise (a "period" of
    // 0.18 s against 1.98 s). It must say so rather than report a 91 % error.
    let s = find("seiche");
    if s[c("status")] == "measured" {
        let e: f64 = s[c("error")].parse().unwrap();
        assert!(e < 0.15, "{s:?}");
    } else {
        assert!(s[c("note")].contains("not resolved"), "{s:?}");
    }
    // The rectification error of the committed campaign: 0.0474 m (data/field/README.md).
    let r = find("rectification (mean_position)");
    assert_eq!(r[c("value")], "0.0474");
    assert_eq!(
        &std::fs::read(out.join("pareto.png")).unwrap()[..4],
        b"\x89PNG"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
