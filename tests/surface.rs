//! Issue 7: free surface from particles (colour field + marching squares), overturning, the
//! barrel cavity and `surfbreak surface`.
//!
//! Truth: analytic fluid regions (a still tank, a sinusoid, an overturning jet made of a
//! circular arc, an air pocket shaped as Longuet-Higgins' loop) sampled as particles on a square
//! lattice of spacing dp (a particle wherever a lattice cell centre is inside the region), with
//! boundary particles for the bed and walls as the SPH stage writes them. The issue's
//! acceptance figure: extracted free-surface vertices within dp/2 of the region's boundary.

use geo::{
    BooleanOps, Buffer, Contains, Coord, Distance, Euclidean, LineString, MultiPolygon, Point,
    Polygon, Translate,
};
use surfbreak::barrel::{BarrelFitParams, LonguetHigginsCubic, MU_LOOP, fit_barrel};
use surfbreak::surface::vtk::{ParticleFrame, format_frame};
use surfbreak::surface::{SurfaceParams, extract_surface, measure};

use crate::util;

/// Lattice cell centres inside `region` within the box, spacing `dp`.
fn lattice_inside(region: &MultiPolygon<f64>, x1: f64, z1: f64, dp: f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let nx = (x1 / dp).round() as usize;
    let nz = (z1 / dp).round() as usize;
    for k in 0..nz {
        for i in 0..nx {
            let p = [(i as f64 + 0.5) * dp, (k as f64 + 0.5) * dp];
            if region.contains(&Point::new(p[0], p[1])) {
                out.push(p);
            }
        }
    }
    out
}

/// Three rows of bed particles below z = 0 and three columns of wall particles outside
/// x = 0 and x = length, up to `height`.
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

/// Largest distance from a free-surface vertex to the region's boundary, in units of dp.
fn worst_error(surface: &surfbreak::surface::FreeSurface, region: &MultiPolygon<f64>) -> f64 {
    let rings: Vec<&LineString<f64>> = region
        .0
        .iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
        .collect();
    let mut worst: f64 = 0.0;
    let mut at = [0.0, 0.0];
    let mut n = 0;
    for l in &surface.lines {
        for p in &l.points {
            let q = Point::new(p[0], p[1]);
            let d = rings
                .iter()
                .map(|r| Euclidean.distance(&q, *r))
                .fold(f64::INFINITY, f64::min);
            if d > worst {
                worst = d;
                at = *p;
            }
            n += 1;
        }
    }
    assert!(n > 0, "no free-surface vertices");
    eprintln!("worst vertex at {at:?}");
    worst / surface.dp_m
}

fn graph_region(f: impl Fn(f64) -> f64, x1: f64) -> Polygon<f64> {
    let mut c = vec![Coord { x: 0.0, y: 0.0 }, Coord { x: x1, y: 0.0 }];
    let n = 2000;
    for i in (0..=n).rev() {
        let x = x1 * i as f64 / n as f64;
        c.push(Coord { x, y: f(x) });
    }
    Polygon::new(LineString::new(c), vec![])
}

fn params() -> SurfaceParams {
    SurfaceParams::default()
}

#[test]
fn issue_7_still_tank_surface_is_flat_and_not_overturned() {
    let dp = 0.02;
    let (l, d) = (1.0, 0.3);
    let region = MultiPolygon(vec![graph_region(|_| d, l)]);
    let fluid = lattice_inside(&region, l, 0.5, dp);
    let boundary = tank_boundary(l, 0.5, dp);
    let s = extract_surface(&fluid, &boundary, dp, &params()).unwrap();
    let e = worst_error(&s, &region);
    eprintln!("still tank: worst error {e:.3} dp");
    assert!(e <= 0.5, "{e} dp");
    // The free surface spans the tank (within the wall clearance) and nothing is overturned.
    let xs: Vec<f64> = s
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p[0]))
        .collect();
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
    assert!(xmin < 3.0 * dp && xmax > l - 3.0 * dp, "{xmin} {xmax}");
    let m = measure(&s, &params()).unwrap();
    assert!(m.overturning.is_none() && m.cavity.is_none());
    assert!((m.crest[1] - d).abs() < 0.5 * dp && m.wave_height_m < 0.5 * dp);
}

#[test]
fn issue_7_sinusoid_is_followed_within_half_a_spacing() {
    let dp = 0.02;
    let (l, d, amp, wl) = (2.0, 0.3, 0.05, 1.0);
    // Crests at x = 0.75 and 1.75 m, so a trough (x = 0.25 or 1.25 m) lies seaward of each.
    let eta = move |x: f64| d + amp * (std::f64::consts::TAU * (x - 0.75) / wl).cos();
    let region = MultiPolygon(vec![graph_region(eta, l)]);
    // Columns of particles every dp whose top particle is dp/2 below the surface (so the
    // particles stand for exactly the water under eta; a lattice cut by eta would itself be
    // up to dp/2 off at a flat crest).
    let mut fluid = Vec::new();
    for i in 0..(l / dp).round() as usize {
        let x = (i as f64 + 0.5) * dp;
        let mut z = eta(x) - 0.5 * dp;
        while z > 0.0 {
            fluid.push([x, z]);
            z -= dp;
        }
    }
    let boundary = tank_boundary(l, 0.5, dp);
    // The same surface sampled on a lattice (a particle wherever a cell centre is under eta).
    let lattice = lattice_inside(&region, l, 0.5, dp);
    // The colour grid's nodes lie on whole cells from x = z = 0, so the scene is moved by
    // fractions of a cell to try the particles on the nodes (a quarter of a cell ... ) and
    // between them (no shift: the particles at (k + 1/2) dp are 1.5 cells from a node).
    let cell = params().cell_dp * dp;
    for frac in [0.0, 0.25, 0.5, 0.75] {
        let o = frac * cell;
        let shift = |ps: &[[f64; 2]]| ps.iter().map(|p| [p[0] + o, p[1] + o]).collect::<Vec<_>>();
        let region = region.translate(o, o);
        let boundary = shift(&boundary);
        let s = extract_surface(&shift(&fluid), &boundary, dp, &params()).unwrap();
        let e = worst_error(&s, &region);
        // The lattice is itself up to dp/2 off eta (a crest just above a cell centre leaves
        // the cell out); the extraction may add to that at most what it adds on the columns,
        // which stand for the water exactly.
        let s2 = extract_surface(&shift(&lattice), &boundary, dp, &params()).unwrap();
        let e2 = worst_error(&s2, &region);
        eprintln!("shift {frac} cell: sinusoid worst error {e:.3} dp, on a lattice {e2:.3} dp");
        assert!(e <= 0.25, "shift {frac} cell: {e} dp");
        assert!(e2 <= 0.5 + e, "shift {frac} cell: {e2} dp > 0.5 + {e}");
        let m = measure(&s, &params()).unwrap();
        assert!(m.overturning.is_none());
        // Crest z = d + amp, wave height 2 amp (within the error bound).
        assert!(
            (m.crest[1] - o - (d + amp)).abs() < 0.5 * dp,
            "{:?}",
            m.crest
        );
        assert!(
            (m.wave_height_m - 2.0 * amp).abs() < dp,
            "{}",
            m.wave_height_m
        );
    }
}

/// The colour field is the same wherever the frame is cut: a frame clipped to a window gives,
/// inside the window (away from the cut by more than the kernel's support), the values of the
/// whole frame at the same nodes. The crest window of `surface::run` relies on this.
#[test]
fn issue_7_colour_field_does_not_move_with_the_clip() {
    let dp = 0.02;
    let eta = |x: f64| 0.3 + 0.05 * (std::f64::consts::TAU * (x - 0.75)).cos();
    let region = MultiPolygon(vec![graph_region(eta, 2.0)]);
    // Jitter the lattice so that the lowest particle of the clip is not on a lattice row.
    let fluid: Vec<[f64; 2]> = lattice_inside(&region, 2.0, 0.5, dp)
        .into_iter()
        .enumerate()
        .map(|(k, p)| {
            let j = ((k * 7919) % 101) as f64 / 101.0 - 0.5;
            [p[0] + 0.2 * dp * j, p[1] - 0.15 * dp * j]
        })
        .collect();
    let whole = surfbreak::surface::colour_field(&fluid, dp, &params()).unwrap();
    let (xa, xb, za) = (0.613, 1.377, 0.117);
    let clipped: Vec<[f64; 2]> = fluid
        .iter()
        .copied()
        .filter(|p| p[0] > xa && p[0] < xb && p[1] > za)
        .collect();
    let part = surfbreak::surface::colour_field(&clipped, dp, &params()).unwrap();
    let support = 2.0 * params().smoothing_dp * dp;
    let mut compared = 0;
    for j in 0..part.nz {
        for i in 0..part.nx {
            let (x, z) = (
                part.x0_m + i as f64 * part.cell_m,
                part.z0_m + j as f64 * part.cell_m,
            );
            if x < xa + support || x > xb - support || z < za + support {
                continue;
            }
            let wi = ((x - whole.x0_m) / whole.cell_m).round();
            let wj = ((z - whole.z0_m) / whole.cell_m).round();
            // The same node, not a neighbour: the grids coincide.
            assert!(
                (whole.x0_m + wi * whole.cell_m - x).abs() < 1e-9
                    && (whole.z0_m + wj * whole.cell_m - z).abs() < 1e-9,
                "node ({x}, {z}) is not on the whole frame's grid"
            );
            let w = whole.values[wi as usize + wj as usize * whole.nx];
            let p = part.values[i + j * part.nx];
            assert!((w - p).abs() < 1e-12, "({x}, {z}): {w} vs {p}");
            compared += 1;
        }
    }
    assert!(compared > 1000, "{compared} nodes compared");
}

/// A wave body with a steep Gaussian front and a jet: an annular sector of radii 0.08 and
/// 0.14 m about (0.8, 0.40) from 90 degrees down to -10 degrees with a round cap, smoothed by a
/// closing and an opening of radius 1.5 dp so that its boundary has no corner sharper than
/// the contour can follow.
fn jet_region(dp: f64) -> MultiPolygon<f64> {
    let body = graph_region(
        |x| {
            let w = if x <= 0.8 { 0.25 } else { 0.04 };
            0.3 + 0.24 * (-((x - 0.8) / w).powi(2)).exp()
        },
        2.0,
    );
    let (cx, cz, r0, r1) = (0.8, 0.40, 0.08, 0.14);
    let (a0, a1) = (90.0f64.to_radians(), (-10.0f64).to_radians());
    let n = 400;
    let mut c = Vec::new();
    for i in 0..=n {
        let a = a0 + (a1 - a0) * i as f64 / n as f64;
        c.push(Coord {
            x: cx + r1 * a.cos(),
            y: cz + r1 * a.sin(),
        });
    }
    for i in (0..=n).rev() {
        let a = a0 + (a1 - a0) * i as f64 / n as f64;
        c.push(Coord {
            x: cx + r0 * a.cos(),
            y: cz + r0 * a.sin(),
        });
    }
    let sector = Polygon::new(LineString::new(c), vec![]);
    let rm = 0.5 * (r0 + r1);
    let cap_c = (cx + rm * a1.cos(), cz + rm * a1.sin());
    let cap = Polygon::new(
        LineString::new(
            (0..=200)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / 200.0;
                    Coord {
                        x: cap_c.0 + 0.5 * (r1 - r0) * t.cos(),
                        y: cap_c.1 + 0.5 * (r1 - r0) * t.sin(),
                    }
                })
                .collect(),
        ),
        vec![],
    );
    let u = body.union(&sector).union(&cap);
    let r = 1.5 * dp;
    u.buffer(r).buffer(-r).buffer(-r).buffer(r)
}

#[test]
fn issue_7_overturning_jet_is_found_and_followed() {
    let dp = 0.01;
    let region = jet_region(dp);
    let fluid = lattice_inside(&region, 2.0, 0.7, dp);
    let boundary = tank_boundary(2.0, 0.7, dp);
    let s = extract_surface(&fluid, &boundary, dp, &params()).unwrap();
    let e = worst_error(&s, &region);
    eprintln!("jet: worst error {e:.3} dp");
    assert!(e <= 0.5, "{e} dp");
    let m = measure(&s, &params()).unwrap();
    let o = m.overturning.as_ref().expect("the jet overturns");
    eprintln!("jet: {o:?}, crest {:?}", m.crest);
    // The overhang ends at the jet's tip (the cap reaches x = 0.8 + 0.11 cos 10 + 0.03 =
    // 0.9383 m before smoothing) and is many spacings long.
    assert!((o.x_end_m - 0.9383).abs() < 2.0 * dp, "{o:?}");
    assert!(o.lip_length_m > 5.0 * dp);
    let c = m.cavity.as_ref().expect("an open cavity under the lip");
    assert!(!c.closed);
    // The barrel points run from the tip, under the lip and down the face: all lie in the
    // air gap's outline, between the jet's inner arc (radius 0.08 about (0.8, 0.4)) and the
    // face; the tip is the most shoreward point.
    assert!((c.tip[0] - 0.9383).abs() < 2.0 * dp, "{:?}", c.tip);
    assert!(c.points.len() > 20, "{:?} {:?}", c.tip, c.points);
    // (all but the last point, which is the first one back at the tip's x)
    let n = c.points.len();
    assert!(c.points[..n - 1].iter().all(|p| p[0] <= c.tip[0] + 1e-12));
    assert!(c.points[n - 1][0] >= c.tip[0] && c.points[n - 1][1] < c.tip[1]);
    let near_inner_arc = c
        .points
        .iter()
        .filter(|p| (((p[0] - 0.8).powi(2) + (p[1] - 0.4).powi(2)).sqrt() - 0.08).abs() < dp)
        .count();
    assert!(near_inner_arc > 10, "{near_inner_arc}");
}

#[test]
fn issue_7_steep_face_without_overhang_is_not_overturning() {
    // A front steeper than 70 degrees but single-valued: no vertical line crosses it 3 times.
    let dp = 0.01;
    let f = |x: f64| 0.3 + 0.12 * (1.0 - ((x - 1.0) / 0.03).tanh());
    let region = MultiPolygon(vec![graph_region(f, 2.0)]);
    let fluid = lattice_inside(&region, 2.0, 0.7, dp);
    let boundary = tank_boundary(2.0, 0.7, dp);
    let s = extract_surface(&fluid, &boundary, dp, &params()).unwrap();
    assert!(worst_error(&s, &region) <= 0.5);
    let m = measure(&s, &params()).unwrap();
    assert!(m.overturning.is_none(), "{:?}", m.overturning);
}

/// Water up to z = 0.6 m with an air pocket shaped as Longuet-Higgins' loop.
fn pocket_region(c: &LonguetHigginsCubic) -> MultiPolygon<f64> {
    let water = graph_region(|_| 0.6, 2.0);
    let loop_pts: Vec<Coord<f64>> = c
        .sample(-MU_LOOP, MU_LOOP, 800)
        .into_iter()
        .map(|p| Coord { x: p[0], y: p[1] })
        .collect();
    let air = Polygon::new(LineString::new(loop_pts), vec![]);
    water.difference(&air)
}

fn pocket_cubic() -> LonguetHigginsCubic {
    LonguetHigginsCubic {
        a_m: 0.1,
        b_m: 0.09,
        phi_rad: (-35.0f64).to_radians(),
        x0_m: 0.9,
        z0_m: 0.38,
    }
}

#[test]
fn issue_7_closed_barrel_is_a_pocket_and_its_fit_recovers_the_loop() {
    let dp = 0.01;
    let c = pocket_cubic();
    let region = pocket_region(&c);
    let fluid = lattice_inside(&region, 2.0, 0.8, dp);
    let boundary = tank_boundary(2.0, 0.8, dp);
    let s = extract_surface(&fluid, &boundary, dp, &params()).unwrap();
    let m = measure(&s, &params()).unwrap();
    assert!(
        m.overturning.is_some(),
        "a vertical line through the pocket crosses 3 times"
    );
    let cav = m.cavity.as_ref().expect("a closed cavity");
    assert!(cav.closed);
    let fit = fit_barrel(&cav.points, &BarrelFitParams::default()).unwrap();
    eprintln!(
        "pocket fit: l {:.4} w {:.4} theta {:.2}",
        fit.length_m, fit.width_m, fit.theta_deg
    );
    // The loop's crossing point is a wedge that the smoothed contour rounds off over about a
    // smoothing length (1.3 dp = 0.013 m of a 0.6 m loop); width 0.196 m: 5 % and 2 degrees.
    assert!(
        (fit.length_m / c.length_m() - 1.0).abs() < 0.05,
        "{}",
        fit.length_m
    );
    assert!(
        (fit.width_m / c.width_m() - 1.0).abs() < 0.05,
        "{}",
        fit.width_m
    );
    assert!((fit.axis_deg + 35.0).abs() < 2.0, "{}", fit.axis_deg);
}

/// The kept barrel is measured again (`surface::run::BarrelChecks`): the same frame with the
/// colour grid half a cell off, and the overturned frames just before and after it. Frames:
/// still water, the pocket (l/w of the drawn loop 2.756 a/b = 3.06), a rounder pocket (b 0.11
/// instead of 0.09 m: 2.51). The barrel is the first closed cavity, the pocket; no overturned
/// frame comes before it; the one after is measured as itself.
#[test]
fn issue_7_barrel_checks_measure_the_grid_and_the_neighbouring_frames() {
    let dp = 0.01;
    let boundary = tank_boundary(2.0, 0.8, dp);
    let frame = |t: f64, fluid: Vec<[f64; 2]>| {
        let mut positions = fluid.clone();
        positions.extend_from_slice(&boundary);
        let mut kind = vec![0; fluid.len()];
        kind.extend(std::iter::repeat_n(1, boundary.len()));
        ParticleFrame {
            t_s: t,
            step: 0,
            dp_m: dp,
            h_m: 1.3 * dp,
            positions,
            kind,
        }
    };
    let a = pocket_cubic();
    let b = LonguetHigginsCubic { b_m: 0.11, ..a };
    let still = MultiPolygon(vec![graph_region(|_| 0.6, 2.0)]);
    let frames = vec![
        (0, frame(0.0, lattice_inside(&still, 2.0, 0.8, dp))),
        (
            1,
            frame(0.1, lattice_inside(&pocket_region(&a), 2.0, 0.8, dp)),
        ),
        (
            2,
            frame(0.2, lattice_inside(&pocket_region(&b), 2.0, 0.8, dp)),
        ),
    ];
    let res = surfbreak::surface::run::analyse_frames(
        frames.into_iter().map(Ok),
        surfbreak::surface::SurfaceMethod::Contour,
        &params(),
        &BarrelFitParams::default(),
    )
    .unwrap();
    assert_eq!(res.barrel_frame, Some(1));
    let fit = res.barrel.as_ref().expect("the pocket's barrel");
    let k = res.barrel_checks.expect("checks of the kept barrel");
    eprintln!("barrel l/w {:.4}; checks {k:?}", fit.l_over_w);
    // the drawn loops' own l/w, 2.756 a/b (BRIEF eq. 27: l = 6a, w = 2.177 b), to the 5 % the
    // pocket's fit is held to (issue_7_closed_barrel_is_a_pocket_and_its_fit_recovers_the_loop)
    let exact = |c: &LonguetHigginsCubic| c.length_m() / c.width_m();
    assert!(
        (fit.l_over_w / exact(&a) - 1.0).abs() < 0.05,
        "{}",
        fit.l_over_w
    );
    // the grid half a cell off moves the contour by at most 0.08 dp (the sinusoid test), about
    // 0.4 % of the loop's 0.196 m width on each side: within 2 %, and not the same number
    let g = k.l_over_w_grid_shifted.expect("the grid check passes");
    assert!((g / fit.l_over_w - 1.0).abs() < 0.02, "{g}");
    assert_ne!(g, fit.l_over_w);
    assert_eq!(k.l_over_w_previous_frame, None);
    let next = k
        .l_over_w_next_frame
        .expect("the next frame's check passes");
    assert!(
        (next / exact(&b) - 1.0).abs() < 0.05,
        "{next} against {}",
        exact(&b)
    );
    assert_eq!(k.passed().len(), 2);
    let (lo, hi) = k.range(fit.l_over_w);
    assert_eq!(hi, fit.l_over_w.max(g));
    assert_eq!(lo, next);
}

fn write_frame(
    dir: &std::path::Path,
    n: u32,
    t: f64,
    fluid: &[[f64; 2]],
    boundary: &[[f64; 2]],
    dp: f64,
) {
    let mut positions = fluid.to_vec();
    positions.extend_from_slice(boundary);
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
fn issue_7_surface_command_reports_the_first_overturning_and_the_closed_barrel() {
    let dir = util::temp_dir("surface-run");
    let dp = 0.01;
    let boundary = tank_boundary(2.0, 0.8, dp);
    let still = MultiPolygon(vec![graph_region(|_| 0.3, 2.0)]);
    write_frame(
        &dir,
        0,
        0.0,
        &lattice_inside(&still, 2.0, 0.8, dp),
        &boundary,
        dp,
    );
    write_frame(
        &dir,
        1,
        0.5,
        &lattice_inside(&jet_region(dp), 2.0, 0.8, dp),
        &boundary,
        dp,
    );
    write_frame(
        &dir,
        2,
        1.0,
        &lattice_inside(&pocket_region(&pocket_cubic()), 2.0, 0.8, dp),
        &boundary,
        dp,
    );
    let out = dir.join("out");
    let o = util::run(&[
        "surface",
        "--run",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert_eq!(j["broke"], serde_json::json!(true), "{j}");
    assert_eq!(j["break_t_s"].as_f64(), Some(0.5));
    // break_x_m is the crest of the first overturned frame: the jet's top at x = 0.8 m.
    assert!((j["break_x_m"].as_f64().unwrap() - 0.8).abs() < 0.03, "{j}");
    // The first closed cavity after the overturning is the barrel (frame 2).
    let b = &j["barrel"];
    assert_eq!(b["frame"].as_u64(), Some(2), "{j}");
    assert_eq!(b["cavity"], serde_json::json!("closed"));
    assert!(
        (b["length_m"].as_f64().unwrap() / 0.6 - 1.0).abs() < 0.05,
        "{b}"
    );
    for f in [
        "surface.csv",
        "crest_track.csv",
        "overturning.csv",
        "barrel_points.csv",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let track = std::fs::read_to_string(out.join("crest_track.csv")).unwrap();
    assert!(track.starts_with("frame,t_s,crest_x_m,crest_z_m"));
    assert_eq!(track.lines().count(), 4, "{track}");
    let surf = std::fs::read_to_string(out.join("surface.csv")).unwrap();
    assert!(
        surf.lines()
            .any(|l| l.starts_with("frame,t_s,ring,x_m,z_m"))
    );
}

#[test]
fn issue_7_surface_command_without_breaking_and_bad_runs() {
    let dir = util::temp_dir("surface-still");
    let dp = 0.02;
    let boundary = tank_boundary(1.0, 0.5, dp);
    let still = MultiPolygon(vec![graph_region(|_| 0.3, 1.0)]);
    write_frame(
        &dir,
        0,
        0.0,
        &lattice_inside(&still, 1.0, 0.5, dp),
        &boundary,
        dp,
    );
    let o = util::run(&["surface", "--run", dir.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert_eq!(j["broke"], serde_json::json!(false));
    assert!(j["barrel"].is_null() && j["break_t_s"].is_null());
    // The study's bin method: one value per bin, so never an overturning; crest at the
    // highest particle (z = 0.29 m, the top lattice row).
    let out = dir.join("bins");
    let o = util::run(&[
        "surface",
        "--run",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--method",
        "bins",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    assert_eq!(util::json(&o)["broke"], serde_json::json!(false));
    let track = std::fs::read_to_string(out.join("crest_track.csv")).unwrap();
    let row: Vec<&str> = track.lines().nth(1).unwrap().split(',').collect();
    assert!(
        (row[3].parse::<f64>().unwrap() - 0.29).abs() < 1e-9,
        "{track}"
    );
    let o = util::run(&[
        "surface",
        "--run",
        dir.to_str().unwrap(),
        "--method",
        "nope",
    ]);
    assert_eq!(o.status.code(), Some(2));
    // A directory without frames, and a broken frame: exit 2 with the path named.
    let empty = util::temp_dir("surface-empty");
    let o = util::run(&["surface", "--run", empty.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(util::stderr(&o).contains("frames"), "{}", util::stderr(&o));
    std::fs::create_dir_all(empty.join("frames")).unwrap();
    let o = util::run(&["surface", "--run", empty.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::write(
        empty.join("frames/frame_00000.vtk"),
        "# vtk DataFile Version 3.0\nno title\n",
    )
    .unwrap();
    let o = util::run(&["surface", "--run", empty.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        util::stderr(&o).contains("frame_00000.vtk"),
        "{}",
        util::stderr(&o)
    );
}
