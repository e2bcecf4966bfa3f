//! Issue 9, `surfbreak tradeoff`: the wave-case rows (solitary-tank celerity and height
//! retention, plane-beach break point) and the `--case` selection. The plane-beach rows take
//! tens of seconds per preset and are `#[ignore]`
//! (`cargo test --release --test integration -- --ignored pipeline_tradeoff`).

use surfbreak::pipeline::Fidelity;
use surfbreak::pipeline::tradeoff::{
    BEACH_COT, plane_beach_row, solitary_breaker_index, solitary_rows, solitary_travel_depths,
};

use crate::pipeline_run::csv_rows;
use crate::util;

#[test]
fn solitary_rows_measure_celerity_and_height_at_a_coarse_resolution() {
    // A coarse preset: 4 particles per wave height (h/dp = 8 on the 0.3 m tank, H = 2.4 dp),
    // h = 2 dp, CFL 0.3; time scale 0.05 gives the 6-depth minimum (a 2 s run in release).
    let p = surfbreak::pipeline::Preset {
        particles_per_height: 4.0,
        h_over_dp: 2.0,
        cfl: 0.3,
        ..Fidelity::Standard.preset()
    };
    assert_eq!(solitary_travel_depths(0.05), 6.0);
    let rows = solitary_rows("coarse", &p, 0.05);
    assert_eq!(rows.len(), 2, "{rows:?}");
    let (c, k) = (&rows[0], &rows[1]);
    eprintln!(
        "coarse solitary rows: celerity error {:?}, height kept {:?}",
        c.error, k.value
    );
    for r in &rows {
        assert_eq!(r.status, "measured", "{r:?}");
        assert!(
            r.runtime_s.is_some_and(|t| t > 0.0 && t.is_finite()),
            "{r:?}"
        );
        assert!(r.note.contains("h/dp 8"), "{r:?}");
    }
    // The reference is Grimshaw's third-order celerity for H/h = 0.2 on 0.3 m
    // (REFERENCES.md 3.3: c^2 / (g h) = 1 + e - e^2/20 - 3 e^3/70), computed here by hand.
    let e = 0.2f64;
    let c3 = (9.81 * 0.3 * (1.0 + e - e * e / 20.0 - 3.0 * e.powi(3) / 70.0)).sqrt();
    let reference = c.reference.unwrap();
    assert!((reference - c3).abs() < 2e-3 * c3, "{reference} vs {c3}");
    // Celerity: measured -1.0 % at this resolution over 6 depths (+0.4 % over 10; 0.56 % off
    // inviscid, the case's default since session 29); the
    // crest track jitters by about one spacing (0.0375 m) per output, which over the 4-depth
    // fit window (1.2 m, ~30 outputs) gives a slope uncertainty of about 1 %; the h = 2 dp
    // smoothing bias is +0.5 % at h/dp 10 (10 depths). 3 % is about three of those
    // uncertainties; the linear long-wave speed sqrt(g h) (8.6 % below third order) or the
    // h = 1.5 dp bias over a long track (+7 %) would fail it.
    let v = c.value.unwrap();
    assert!(v.is_finite() && v > 0.0);
    let err = c.error.unwrap();
    assert!((err - ((v - reference) / reference).abs()).abs() < 1e-12);
    assert!(err < 0.03, "celerity error {err}: {c:?}");
    // Height retention: measured 0.949 after 6 depths (0.981 inviscid, session 29). The study lost 43-51 % in 37 depths
    // (BRIEF section 4): about 9 % in 6 depths at that rate; the issue-6 target (90 % kept
    // after 30 depths) allows 2 % in 6. 0.90 fails the study's decay rate, with margin for
    // this coarse resolution.
    let kept = k.value.unwrap();
    assert!(kept > 0.9 && kept <= 1.02, "{k:?}");
    assert_eq!(k.reference, Some(1.0));
    assert!((k.error.unwrap() - (1.0 - kept).abs()).abs() < 1e-12);
    assert_eq!(k.runtime_s, c.runtime_s);
}

#[test]
fn breaker_index_reference_is_the_manual_fit() {
    // CEM II-1 quotes SPM (1984): H_b/d_b = 0.75 + 25 m - 112 m^2 + 3870 m^3; at m = 0.01
    // it is 0.9927 (by hand: 0.75 + 0.25 - 0.0112 + 0.00387; close to the flat-bed 0.78-1.0 range), at 1:15 3.07 (by hand:
    // 0.75 + 1.6667 - 0.4978 + 1.1467).
    assert!((solitary_breaker_index(0.01) - 0.99267).abs() < 1e-5);
    assert!((solitary_breaker_index(1.0 / BEACH_COT) - 3.06556).abs() < 1e-4);
}

#[test]
fn unknown_case_is_bad_input_and_unselected_cases_are_listed() {
    let dir = util::temp_dir("pipeline-tradeoff-case");
    let out = dir.join("t");
    let o = util::run(&[
        "tradeoff",
        "--case",
        "wave-pool",
        "--no-scene",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", util::stderr(&o));
    assert!(util::stderr(&o).contains("--case"), "{}", util::stderr(&o));
    // Only the elliptic drop, shortened to 0.25 ms: every other case is a row saying so.
    // Without the scene the pipeline file is not read (this one does not exist).
    let o = util::run(&[
        "tradeoff",
        "--pipeline",
        dir.join("none.toml").to_str().unwrap(),
        "--fidelity",
        "draft",
        "--case",
        "elliptic-drop",
        "--time-scale",
        "0.05",
        "--no-scene",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let rows = csv_rows(&std::fs::read_to_string(out.join("tradeoff.csv")).unwrap());
    let h = &rows[0];
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    let cases: Vec<&str> = rows[1..].iter().map(|r| r[c("case")].as_str()).collect();
    assert_eq!(
        &cases[..6],
        &[
            "seiche",
            "dambreak",
            "elliptic-drop",
            "solitary-tank",
            "solitary-tank",
            "plane-beach"
        ]
    );
    for r in &rows[1..7] {
        if r[c("case")] == "elliptic-drop" {
            assert_eq!(r[c("status")], "measured", "{r:?}");
        } else {
            assert_eq!(r[c("status")], "not available", "{r:?}");
            assert_eq!(r[c("note")], "case not selected (--case)", "{r:?}");
            assert_eq!(r[c("error")], "");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[ignore]
fn plane_beach_rows_report_the_break_point_per_preset() {
    // The issue-6 beach (1:15, H/h 0.3, h 0.3 m) at the draft and standard resolutions
    // (h/dp 8 and 20; about 10 s and a few minutes in release).
    //
    // Draft puts 2.4 particles in the wave's height: since session 8 (the wave cases' `still`
    // lattice, h = 2 dp) the wave surges up the beach without a break point over water, and
    // the row must say so (a failed row with the breaker type and the runtime), not invent an
    // index. If a later change makes draft break, the row must then be a valid measurement.
    // Standard must break over water.
    for f in [Fidelity::Draft, Fidelity::Standard] {
        let r = plane_beach_row(f.name(), &f.preset());
        eprintln!("{r:?}");
        assert!(r.runtime_s.is_some_and(|t| t > 0.0), "{r:?}");
        if f == Fidelity::Draft && r.status != "measured" {
            assert_eq!(r.status, "failed", "{r:?}");
            assert!(r.value.is_none(), "{r:?}");
            assert!(r.note.contains("no break point over water"), "{r:?}");
            assert!(r.note.contains("h/dp 8"), "{r:?}");
            continue;
        }
        assert_eq!(r.status, "measured", "{r:?}");
        let v = r.value.unwrap();
        // The wave must break over water at a finite index: a crest over a depth between a
        // few spacings and the offshore depth gives H_b/h_b between 0.3 (no growth at all)
        // and ~10.
        assert!(v.is_finite() && v > 0.3 && v < 10.0, "{r:?}");
        assert!((r.reference.unwrap() - solitary_breaker_index(1.0 / 15.0)).abs() < 1e-12);
        assert!(r.note.contains("before the still shoreline"), "{r:?}");
    }
}
