//! Issue 2/9: `surfbreak run` on the default pipeline runs the stages that exist and names the
//! ones still missing.

use crate::util;

#[test]
fn run_default_pipeline_grids_refracts_and_lists_missing_stages() {
    let dir = util::temp_dir("pipeline-run");
    let out = dir.join("out");
    let o = util::run(&["run", "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert_eq!(j["scenarios"], 120);
    // The study's swell matrix: every swell that reaches the delta breaks somewhere on it.
    let broke = j["breaking_swells"].as_u64().unwrap();
    assert!(broke > 0 && broke <= 120);
    // The mean peak lies on the synthetic site (0-800 m by 0-1400 m).
    let (mx, my) = (
        j["mean_peak_x_m"].as_f64().unwrap(),
        j["mean_peak_y_m"].as_f64().unwrap(),
    );
    assert!(
        (0.0..=800.0).contains(&mx) && (0.0..=1400.0).contains(&my),
        "{mx}, {my}"
    );
    let peaks = std::fs::read_to_string(out.join("refraction/peaks.csv")).unwrap();
    assert_eq!(peaks.lines().filter(|l| !l.starts_with('#')).count(), 121);
    let prof = std::fs::read_to_string(out.join("H1.6_T12_D80/profile.csv")).unwrap();
    assert!(prof.starts_with("s_m,x_m,y_m,depth_m"));
    // The deepest point of the peak profile is on the 8-8.5 m shelf (BRIEF section 3).
    let max_depth = prof
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    assert!((7.5..=8.7).contains(&max_depth), "max depth {max_depth}");
    let missing = j["stages_missing"].as_array().unwrap();
    assert!(!missing.is_empty());
    assert!(util::stderr(&o).contains("not implemented yet"));
    // A bad pipeline file names the key.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[site]\nsoundings = \"x.csv\"\ncel_m = 3\n").unwrap();
    let o = util::run(&["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(util::stderr(&o).contains("cel_m"), "{}", util::stderr(&o));
    std::fs::remove_dir_all(&dir).unwrap();
}
