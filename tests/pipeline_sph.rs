//! Issue 9: the SPH stage of the pipeline. The `profile` case is built on another branch, so
//! the surface and barrel part is tested on synthetic particle frames (an air pocket shaped as
//! Longuet-Higgins' loop, BRIEF eq. 27, in still water) and the resume path on an interrupted
//! run of an existing case (the dam break).

use geo::{BooleanOps, Contains, Coord, LineString, MultiPolygon, Point, Polygon};
use surfbreak::barrel::{BarrelFitParams, LonguetHigginsCubic, MU_LOOP};
use surfbreak::pipeline::SummaryRow;
use surfbreak::pipeline::cache::Cache;
use surfbreak::pipeline::run::fill_sim;
use surfbreak::pipeline::sph_stage::{SphInputs, analyse_frames, run_sph};
use surfbreak::pipeline::summary::read_field_table;
use surfbreak::surface::SurfaceParams;
use surfbreak::surface::vtk::{ParticleFrame, format_frame};

use crate::util;

fn lattice_inside(region: &MultiPolygon<f64>, x1: f64, z1: f64, dp: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for k in 0..(z1 / dp).round() as usize {
        for i in 0..(x1 / dp).round() as usize {
            let p = [(i as f64 + 0.5) * dp, (k as f64 + 0.5) * dp];
            if region.contains(&Point::new(p[0], p[1])) {
                out.push(p);
            }
        }
    }
    out
}

/// Three rows of bed particles and three columns of wall particles, as the SPH stage writes.
fn tank_boundary(length: f64, height: f64, dp: f64) -> Vec<[f64; 2]> {
    let mut b = Vec::new();
    let nx = (length / dp).round() as i64;
    let nz = (height / dp).round() as i64;
    for r in 0..3 {
        let z = -(r as f64 + 0.5) * dp;
        for i in -3..nx + 3 {
            b.push([(i as f64 + 0.5) * dp, z]);
        }
        for k in 0..nz {
            let z = (k as f64 + 0.5) * dp;
            b.push([-(r as f64 + 0.5) * dp, z]);
            b.push([length + (r as f64 + 0.5) * dp, z]);
        }
    }
    b
}

fn water(depth: f64) -> Polygon<f64> {
    Polygon::new(
        LineString::new(vec![
            Coord { x: 0.0, y: 0.0 },
            Coord { x: 2.0, y: 0.0 },
            Coord { x: 2.0, y: depth },
            Coord { x: 0.0, y: depth },
        ]),
        vec![],
    )
}

fn write_frame(dir: &std::path::Path, n: u32, t: f64, fluid: &[[f64; 2]], dp: f64) {
    let boundary = tank_boundary(2.0, 0.8, dp);
    let mut positions = fluid.to_vec();
    positions.extend_from_slice(&boundary);
    let mut kind = vec![0; fluid.len()];
    kind.extend(std::iter::repeat_n(1, boundary.len()));
    let f = ParticleFrame {
        t_s: t,
        step: n as u64 * 100,
        dp_m: dp,
        h_m: 1.3 * dp,
        positions,
        kind,
    };
    std::fs::create_dir_all(dir.join("frames")).unwrap();
    std::fs::write(
        dir.join(format!("frames/frame_{n:05}.vtk")),
        format_frame(&f),
    )
    .unwrap();
}

#[test]
fn issue_9_surface_and_barrel_stage_on_synthetic_frames() {
    let dir = util::temp_dir("pipeline-sph-frames");
    let dp = 0.01;
    // frame 0: still water 0.3 m deep; frame 1: 0.6 m of water holding a closed barrel
    write_frame(
        &dir,
        0,
        0.0,
        &lattice_inside(&MultiPolygon(vec![water(0.3)]), 2.0, 0.8, dp),
        dp,
    );
    let cubic = LonguetHigginsCubic {
        a_m: 0.1,
        b_m: 0.09,
        phi_rad: (-35.0f64).to_radians(),
        x0_m: 0.9,
        z0_m: 0.38,
    };
    let air = Polygon::new(
        LineString::new(
            cubic
                .sample(-MU_LOOP, MU_LOOP, 800)
                .into_iter()
                .map(|p| Coord { x: p[0], y: p[1] })
                .collect(),
        ),
        vec![],
    );
    let pocket = water(0.6).difference(&air);
    write_frame(&dir, 1, 0.5, &lattice_inside(&pocket, 2.0, 0.8, dp), dp);

    let so = analyse_frames(
        &dir,
        &SurfaceParams::default(),
        &BarrelFitParams::default(),
        0.0,
        None,
    )
    .unwrap();
    assert_eq!(so.frames, 2);
    assert!(so.broke);
    assert_eq!(so.break_t_s, Some(0.5));
    let b = so.barrel.as_ref().expect("a barrel");
    assert!(b.closed);
    // l = 6a = 0.6 m and w = 2.177 b = 0.196 m; the smoothed contour rounds the loop's wedge
    // over about a smoothing length (1.3 dp of a 0.6 m loop): 5 % (as the surface stage's own
    // test of this pocket), the axis within 2 degrees of the 35 degrees it was drawn at.
    assert!(
        (b.length_m / cubic.length_m() - 1.0).abs() < 0.05,
        "{}",
        b.length_m
    );
    assert!(
        (b.width_m / cubic.width_m() - 1.0).abs() < 0.05,
        "{}",
        b.width_m
    );
    assert!((b.theta_deg - 35.0).abs() < 2.0, "{}", b.theta_deg);
    assert_eq!(so.snapshot_t_s, Some(0.5));
    assert!(!so.snapshot_lines.is_empty());
    // frames before the analysed crest's window (t_min_s) are left out: from 0.25 s only the
    // overturned frame is analysed; from 0.75 s none is, so nothing breaks and no barrel
    let late = analyse_frames(
        &dir,
        &SurfaceParams::default(),
        &BarrelFitParams::default(),
        0.25,
        None,
    )
    .unwrap();
    assert_eq!(late.frames, 1);
    assert_eq!(late.break_t_s, Some(0.5));
    assert_eq!(late.barrel.as_ref().map(|b| b.l_over_w), Some(b.l_over_w));
    let none = analyse_frames(
        &dir,
        &SurfaceParams::default(),
        &BarrelFitParams::default(),
        0.75,
        None,
    )
    .unwrap();
    assert_eq!(none.frames, 0);
    assert!(!none.broke && none.barrel.is_none());
    // a window that follows a crest keeps only the particles around it: from 0.4 m behind
    // x = 0.9 m to 0.6 m ahead the pocket (from x 0.87 to its crossing point at 1.36) is
    // seen whole, and its fit agrees with its points; around x = 0.3 m it is not seen
    let win = |xc: f64, ahead_m: f64| surfbreak::pipeline::sph_stage::CrestWindow {
        track: vec![(0.0, xc), (0.5, xc)],
        back_m: 0.4,
        ahead_m,
    };
    let with = |w| {
        analyse_frames(
            &dir,
            &SurfaceParams::default(),
            &BarrelFitParams::default(),
            0.0,
            Some(&w),
        )
        .unwrap()
    };
    let near = with(win(0.9, 0.6));
    assert!(near.broke, "{:?}", near.note);
    let nb = near.barrel.as_ref().expect("the whole pocket's barrel");
    assert!(
        nb.loop_covered >= 0.8 && nb.points_on_loop >= 0.85,
        "{nb:?}"
    );
    assert!((nb.l_over_w / b.l_over_w - 1.0).abs() < 0.02, "{nb:?}");
    // cut 0.4 m ahead of x = 0.9 m, at x 1.3, the pocket loses its crossing point: the water
    // still overturns, but the cut pocket does not determine a loop, and the stage says so
    // instead of reporting one
    let cut = with(win(0.9, 0.4));
    assert!(cut.broke && cut.barrel.is_none(), "{:?}", cut.barrel);
    let note = cut.note.as_deref().unwrap_or("");
    assert!(note.contains("outlines a loop"), "{note}");
    let away = with(win(0.3, 0.4));
    assert!(!away.broke && away.barrel.is_none());

    let png = dir.join("snapshot.png");
    surfbreak::pipeline::figures::write_snapshot(&png, "synthetic", &so).unwrap();
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");

    // The row: simulated columns from the fit; l/H, w/H with the height given by the case
    // when the surface has none (this pocket lies in flat water).
    let mut row = SummaryRow::default();
    fill_sim(&mut row, &so, Some(1.5), Some(0.9));
    assert_eq!(row.status, "ok");
    assert_eq!(row.sim_l_m, Some(b.length_m));
    assert_eq!(row.sim_l_over_w, Some(b.l_over_w));
    assert!((b.l_over_w - b.length_m / b.width_m).abs() < 1e-9);
    // the agreement of the loop and its points, which kept the fit
    assert_eq!(row.sim_loop_covered, Some(b.loop_covered));
    assert_eq!(row.sim_points_on_loop, Some(b.points_on_loop));
    assert!(b.loop_covered >= 0.8 && b.points_on_loop >= 0.85, "{b:?}");
    // the barrel's checks: the grid half a cell off passes (within 2 %: the surface moves by
    // at most 0.08 dp, tests/surface.rs); the still frame before it did not overturn and
    // no frame follows, so the range is the barrel and the grid check (1 of 3)
    let g = b.l_over_w_grid_shifted.expect("the grid check");
    assert!((g / b.l_over_w - 1.0).abs() < 0.02, "{g}");
    assert_eq!(
        (b.l_over_w_previous_frame, b.l_over_w_next_frame),
        (None, None)
    );
    assert_eq!(row.sim_l_over_w_checks, Some(1));
    assert_eq!(row.sim_l_over_w_lo, Some(b.l_over_w.min(g)));
    assert_eq!(row.sim_l_over_w_hi, Some(b.l_over_w.max(g)));
    // the case's height at breaking is preferred to the frame's crest-to-trough height
    assert_eq!(row.sim_height_m, Some(1.5));
    assert_eq!(row.sim_break_x_m, Some(0.9));
    let h = row.sim_height_m.unwrap();
    assert!((row.sim_l_over_h.unwrap() - b.length_m / h).abs() < 1e-12);
    let field = read_field_table(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/field/rectified/mean_position/barrels.csv"),
    )
    .unwrap();
    row.compare_with_field(Some(&field));
    // l/w of this loop: 2.756 a/b = 3.06, inside the field range 2.50-4.12; theta 35 degrees
    // below the field's smallest (36.84).
    assert_eq!(row.sim_l_over_w_in_field_range, Some(true));
    assert_eq!(row.sim_theta_in_field_range, Some(false));

    // Without overturning: a no-break row, no barrel columns.
    std::fs::remove_file(dir.join("frames/frame_00001.vtk")).unwrap();
    let so = analyse_frames(
        &dir,
        &SurfaceParams::default(),
        &BarrelFitParams::default(),
        0.0,
        None,
    )
    .unwrap();
    let mut row = SummaryRow::default();
    fill_sim(&mut row, &so, None, None);
    assert_eq!(row.status, "no-break");
    assert_eq!(row.sim_broke, Some(false));
    assert_eq!(row.sim_l_m, None);
    assert!(
        row.diagnosis.contains("no overturning"),
        "{}",
        row.diagnosis
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn issue_9_sph_stage_resumes_an_interrupted_run_and_caches_it() {
    let dir = util::temp_dir("pipeline-sph-resume");
    let profile = dir.join("profile.csv");
    std::fs::write(&profile, "s_m,x_m,y_m,depth_m\n0,0,0,8\n100,100,0,0\n").unwrap();
    let inputs = SphInputs {
        profile,
        height_m: 2.0,
        period_s: 13.0,
        seaward_depth_m: 8.0,
        keys: vec![],
    };
    let cache = Cache::new(&dir.join("out"));
    let hash = inputs.hash().unwrap();
    // The uninterrupted reference: the dam break to 0.02 s at 8 particles per column side.
    let a = 0.05715;
    let base = vec![
        ("dp_m".to_string(), format!("{}", a / 8.0)),
        ("t_end_s".to_string(), "0.02".to_string()),
    ];
    let mut c = surfbreak::sph::build_case("dambreak", &base).unwrap();
    let full = surfbreak::sph::run(&mut c, &Default::default(), None).unwrap();
    assert!(full.steps >= 4);
    // An interrupted run in the stage's working directory: stopped after about half the steps.
    let m = full.steps / 2 + 1;
    let mut keys = base.clone();
    keys.push(("max_steps".to_string(), m.to_string()));
    let mut c = surfbreak::sph::build_case("dambreak", &keys).unwrap();
    let opts = surfbreak::sph::RunOptions {
        out_dir: Some(cache.partial_dir("sph", &hash)),
        progress: false,
    };
    let part = surfbreak::sph::run(&mut c, &opts, None).unwrap();
    assert!(part.t_s < 0.02);
    // The stage resumes from the checkpoint (building the profile case instead would fail
    // on this branch) and finishes with the uninterrupted run's numbers, bit for bit.
    let o = run_sph(&cache, &inputs, false).expect("resumed");
    assert!(!o.cached);
    let f = |s: &serde_json::Map<String, serde_json::Value>| s["front_m"].as_f64().unwrap();
    assert_eq!(f(&o.scalars).to_bits(), f(&full.scalars).to_bits());
    assert!(o.run_dir.join("frames/frame_00004.vtk").is_file());
    assert!(cache.get("sph", &hash).is_some());
    let o2 = run_sph(&cache, &inputs, false).unwrap();
    assert!(o2.cached);
    assert_eq!(o2.scalars, o.scalars);
    // A fresh input (another height) builds the profile case: an error here is a diagnosis
    // naming the stage.
    let other = SphInputs {
        height_m: 2.5,
        keys: vec![("t_end_s".to_string(), "0.001".to_string())],
        ..inputs.clone()
    };
    if let Err(d) = run_sph(&cache, &other, false) {
        assert!(d.starts_with("stage sph:"), "{d}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
