//! Issue 2: gridding scattered soundings, the soundings reader, `surfbreak grid`, and the
//! default (synthetic) site in `data/`.

use std::path::{Path, PathBuf};

use surfbreak::bathymetry::{
    Bounds, GridParams, Gridded, GriddingMethod, Sounding, SoundingParams, Soundings, SplitMix64,
    SyntheticDelta, grid_soundings, read_soundings,
};

use crate::util;

// ---------------------------------------------------------------------------------------------
// Analytic surface: a Gaussian shoal on a plane slope.
// ---------------------------------------------------------------------------------------------

/// Shoal height, m.
const A_M: f64 = 4.0;
/// Shoal radius (standard deviation), m.
const SIGMA_M: f64 = 80.0;
/// Shoal centre, m.
const C_M: (f64, f64) = (500.0, 500.0);
/// Lattice spacing of the soundings, m.
const S_M: f64 = 20.0;
/// Jitter of each coordinate, as a fraction of the spacing (uniform in [-J, J] s).
const J: f64 = 0.3;

fn truth(x: f64, y: f64) -> f64 {
    let r2 = (x - C_M.0).powi(2) + (y - C_M.1).powi(2);
    -10.0 + 0.01 * x + A_M * (-r2 / (2.0 * SIGMA_M * SIGMA_M)).exp()
}

fn truth_gradient(x: f64, y: f64) -> (f64, f64) {
    let (dx, dy) = (x - C_M.0, y - C_M.1);
    let g = A_M * (-(dx * dx + dy * dy) / (2.0 * SIGMA_M * SIGMA_M)).exp();
    (
        0.01 - g * dx / (SIGMA_M * SIGMA_M),
        -g * dy / (SIGMA_M * SIGMA_M),
    )
}

/// Spectral norm of the Hessian of the shoal at radius rho from its centre (the plane adds
/// nothing): with g = A exp(-rho^2 / 2 sigma^2), the Hessian's eigenvalues are
/// (g / sigma^2)(rho^2 / sigma^2 - 1) (radial) and -g / sigma^2 (tangential).
fn hessian_norm(rho: f64) -> f64 {
    let s2 = SIGMA_M * SIGMA_M;
    let g = A_M * (-rho * rho / (2.0 * s2)).exp();
    g / s2 * (rho * rho / s2 - 1.0).abs().max(1.0)
}

/// Sup of the Hessian norm over the disc of radius `r` about (x, y): the radial profile
/// sampled finely over the disc's range of rho, with 1 % headroom for the sampling (the
/// profile changes by far less than 1 % between samples 0.25 m apart).
fn hessian_sup(x: f64, y: f64, r: f64) -> f64 {
    let rho = (x - C_M.0).hypot(y - C_M.1);
    let (lo, hi) = ((rho - r).max(0.0), rho + r);
    let n = ((hi - lo) / 0.25).ceil() as usize + 1;
    (0..=n)
        .map(|k| hessian_norm(lo + (hi - lo) * k as f64 / n as f64))
        .fold(0.0, f64::max)
        * 1.01
}

/// Soundings on a 20 m lattice over [10, 990]^2, each coordinate jittered by up to 0.3
/// spacings, optionally without those within `hole` = (x, y, radius) and with noise.
fn lattice(hole: Option<(f64, f64, f64)>, f: impl Fn(f64, f64) -> f64) -> Vec<Sounding> {
    let mut rng = SplitMix64::new(42);
    let n = (1000.0 / S_M) as usize;
    let mut out = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let x = S_M * (i as f64 + 0.5) + J * S_M * (2.0 * rng.uniform() - 1.0);
            let y = S_M * (j as f64 + 0.5) + J * S_M * (2.0 * rng.uniform() - 1.0);
            if let Some((hx, hy, hr)) = hole
                && (x - hx).hypot(y - hy) < hr
            {
                continue;
            }
            out.push(Sounding {
                x_m: x,
                y_m: y,
                elevation_m: f(x, y),
            });
        }
    }
    out
}

fn grid(points: Vec<Sounding>, method: GriddingMethod) -> Gridded {
    let s = Soundings::try_new(points, &SoundingParams::default()).unwrap();
    let params = GridParams {
        cell_m: 10.0,
        method,
        bounds: Some(Bounds::try_new(0.0, 0.0, 1000.0, 1000.0).unwrap()),
        ..GridParams::default()
    };
    grid_soundings(&s, &params).unwrap()
}

/// Largest empty circle of the jittered lattice, m.
///
/// A point c inside the lattice region lies in a lattice cell whose four corners are each
/// moved by at most J s in x and in y, i.e. by at most sqrt(2) J s. The nearest unjittered
/// corner is at most sqrt(2) s / 2 away (the cell centre), so some sounding lies within
/// R = sqrt(2) (s/2 + J s) = 22.6 m of c. Hence no circle of radius > R centred in the region
/// is empty, and by the empty-circle property of Delaunay triangles every triangle that holds
/// a node at least R inside the region has a circumradius <= R (a larger empty circumcircle
/// through the node would contain an empty circle of radius R centred within R of the node).
fn r_max() -> f64 {
    std::f64::consts::SQRT_2 * (0.5 + J) * S_M
}

/// Nodes far enough inside the lattice region for `r_max` to hold: s/2 (the lattice's edge)
/// plus R plus 2 m of slack.
fn interior(x: f64, y: f64) -> bool {
    let m = 0.5 * S_M + r_max() + 2.0;
    x >= m && x <= 1000.0 - m && y >= m && y <= 1000.0 - m
}

/// The interpolation error bounds used below (for a node x with the circumradius bound R):
///
/// Any interpolant of the form F(x) = sum_i w_i f(x_i) with w_i >= 0, sum w_i = 1 has, by
/// Taylor's theorem about x, the error
///   F(x) - f(x) = grad f(x) . (sum_i w_i x_i - x) + sum_i w_i (1/2) d_i^T H(xi_i) d_i,
/// d_i = x_i - x, so |F - f| <= |grad f(x)| |xbar - x| + (1/2) M sum_i w_i |d_i|^2 with M the
/// sup of the Hessian's norm over the points involved.
///
/// - Linear (barycentric) weights reproduce x (xbar = x). With c the circumcentre,
///   sum_i w_i |d_i|^2 = sum_i w_i |x_i - c|^2 - |x - c|^2 = R_T^2 - |x - c|^2 <= R^2, so
///   |e| <= (1/2) M R^2. (In 1D, R = h/2 gives the familiar h^2 |f''| / 8; this is Waldron's
///   bound, SIAM J. Numer. Anal. 35, 1998.) The triangle lies within 2R of x, so M is the sup
///   over the disc of radius 2R.
/// - Sibson (natural-neighbour) weights also reproduce x (linear precision, Sibson 1981). A
///   natural neighbour x_i lies on the empty circumcircle (radius <= R) of a Delaunay triangle
///   whose circle holds x, so |d_i| <= 2R and |e| <= (1/2) M (2R)^2 = 2 M R^2.
/// - IDW weights do not reproduce x: the first term stays, so the bound needs xbar and the
///   neighbour distances, computed here by brute force over all soundings (an independent
///   neighbour search).
///
/// With R = 22.6 m and M up to A / sigma^2 = 6.25e-4 /m at the shoal's crest, the linear bound
/// there is 0.16 m; on the plane slope alone all three methods are exact or, for IDW, limited by
/// the slope times |xbar - x|.
fn check_method(method: GriddingMethod) -> (f64, f64) {
    let pts = lattice(None, truth);
    let g = grid(pts.clone(), method);
    let r = r_max();
    let (mut se, mut sb, mut n) = (0.0, 0.0, 0usize);
    for j in 0..g.grid.ny() {
        for i in 0..g.grid.nx() {
            let (x, y) = (g.grid.x(i), g.grid.y(j));
            if !interior(x, y) {
                continue;
            }
            let z = g
                .grid
                .get(j, i)
                .unwrap_or_else(|| panic!("interior node ({x}, {y}) is no-data"));
            let e = (z - truth(x, y)).abs();
            let bound = match method {
                GriddingMethod::Linear => 0.5 * hessian_sup(x, y, 2.0 * r) * r * r,
                GriddingMethod::Natural => 2.0 * hessian_sup(x, y, 2.0 * r) * r * r,
                GriddingMethod::Idw => {
                    // The k = 12 nearest soundings by brute force, weights 1/d^2.
                    let mut d: Vec<(f64, usize)> = pts
                        .iter()
                        .enumerate()
                        .map(|(k, p)| ((p.x_m - x).hypot(p.y_m - y), k))
                        .collect();
                    d.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let nn = &d[..12];
                    let sw: f64 = nn.iter().map(|(di, _)| 1.0 / (di * di)).sum();
                    let (mut bx, mut by, mut s2) = (0.0, 0.0, 0.0);
                    for &(di, k) in nn {
                        let w = 1.0 / (di * di) / sw;
                        bx += w * (pts[k].x_m - x);
                        by += w * (pts[k].y_m - y);
                        s2 += w * di * di;
                    }
                    let (gx, gy) = truth_gradient(x, y);
                    let rk = nn[11].0;
                    (gx * bx + gy * by).abs() + 0.5 * hessian_sup(x, y, rk) * s2
                }
            };
            assert!(
                e <= bound + 1e-9,
                "{method:?} at ({x}, {y}): error {e:.4} m > bound {bound:.4} m"
            );
            se += e * e;
            sb += bound * bound;
            n += 1;
        }
    }
    ((se / n as f64).sqrt(), (sb / n as f64).sqrt())
}

#[test]
fn gridding_linear_recovers_a_gaussian_shoal_within_the_derived_bound() {
    let (rms, bound) = check_method(GriddingMethod::Linear);
    eprintln!("linear: RMS error {rms:.4} m, RMS of the bound {bound:.4} m");
    assert!(rms <= bound);
}

#[test]
fn gridding_natural_recovers_a_gaussian_shoal_within_the_derived_bound() {
    let (rms, bound) = check_method(GriddingMethod::Natural);
    eprintln!("natural: RMS error {rms:.4} m, RMS of the bound {bound:.4} m");
    assert!(rms <= bound);
}

#[test]
fn gridding_idw_recovers_a_gaussian_shoal_within_the_derived_bound() {
    let (rms, bound) = check_method(GriddingMethod::Idw);
    eprintln!("idw: RMS error {rms:.4} m, RMS of the bound {bound:.4} m");
    assert!(rms <= bound);
}

#[test]
fn gridding_linear_and_natural_reproduce_a_plane() {
    // Both interpolants have linear precision: on z = -10 + 0.01 x - 0.003 y they are exact up
    // to rounding (values of order 10 m, weights summing to 1: 1e-9 m is generous).
    let plane = |x: f64, y: f64| -10.0 + 0.01 * x - 0.003 * y;
    for method in [GriddingMethod::Linear, GriddingMethod::Natural] {
        let g = grid(lattice(None, plane), method);
        let mut worst: f64 = 0.0;
        for j in 0..g.grid.ny() {
            for i in 0..g.grid.nx() {
                if let Some(z) = g.grid.get(j, i) {
                    worst = worst.max((z - plane(g.grid.x(i), g.grid.y(j))).abs());
                }
            }
        }
        assert!(worst < 1e-9, "{method:?}: {worst}");
    }
}

#[test]
fn gridding_leaves_cells_far_from_data_as_nodata() {
    // A hole of radius 150 m in the soundings at (300, 700).
    let (hx, hy, hr) = (300.0, 700.0, 150.0);
    let pts = lattice(Some((hx, hy, hr)), truth);
    let (zmin, zmax) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.elevation_m), b.max(p.elevation_m))
        });
    for method in [
        GriddingMethod::Linear,
        GriddingMethod::Natural,
        GriddingMethod::Idw,
    ] {
        let g = grid(pts.clone(), method);
        let r = &g.report;
        // Every point of a triangle whose edges are all <= L is within L / sqrt(3) of one of
        // its vertices; the vertices are all outside the hole, so a node closer than
        // hr - L / sqrt(3) to the hole's centre lies in a triangle with a longer edge: no-data.
        let inner = hr - r.max_edge_m / 3f64.sqrt();
        // Nodes farther than hr + 2R from the centre (and inside the region) lie in triangles
        // of circumradius <= R (see `r_max`), whose edges (<= 2R = 45 m) are shorter than the
        // limit (4 x the median edge, about 85 m): they have data.
        assert!(2.0 * r_max() < r.max_edge_m, "{r:?}");
        let outer = hr + 2.0 * r_max();
        let (mut hole_nodes, mut edge_nodes) = (0, 0);
        for j in 0..g.grid.ny() {
            for i in 0..g.grid.nx() {
                let (x, y) = (g.grid.x(i), g.grid.y(j));
                let d = (x - hx).hypot(y - hy);
                let z = g.grid.get(j, i);
                if d < inner {
                    assert!(
                        z.is_none(),
                        "{method:?}: node ({x}, {y}) in the hole has {z:?}"
                    );
                    hole_nodes += 1;
                } else if d > outer && interior(x, y) {
                    assert!(
                        z.is_some(),
                        "{method:?}: node ({x}, {y}) near data is no-data"
                    );
                }
                // The soundings start 4 m or more inside [0, 1000]^2: the grid's border is
                // outside their hull.
                if x == 0.0 || y == 0.0 || x == 1000.0 || y == 1000.0 {
                    assert!(z.is_none());
                    edge_nodes += 1;
                }
                // Values are weighted means of data: never outside the data's range (no 0 m
                // invented in a 10 m deep sea).
                if let Some(z) = z {
                    assert!(z >= zmin - 1e-9 && z <= zmax + 1e-9, "{z}");
                }
            }
        }
        assert!(hole_nodes > 100, "{hole_nodes}");
        assert_eq!(r.nodata_cells, g.grid.nodata_count());
        assert_eq!(r.nodata_cells, r.outside_hull_cells + r.sparse_cells);
        assert_eq!(r.interpolated_cells + r.nodata_cells, r.nx * r.ny);
        assert_eq!(r.extrapolated_cells, 0);
        assert!(r.outside_hull_cells >= edge_nodes, "{r:?}");
        assert!(r.sparse_cells >= hole_nodes, "{r:?}");
    }
}

#[test]
fn gridding_extrapolates_only_when_asked_and_counts_it() {
    let pts = lattice(Some((300.0, 700.0, 150.0)), truth);
    let s = Soundings::try_new(pts, &SoundingParams::default()).unwrap();
    let base = GridParams {
        bounds: Some(Bounds::try_new(0.0, 0.0, 1000.0, 1000.0).unwrap()),
        ..GridParams::default()
    };
    let g0 = grid_soundings(&s, &base).unwrap();
    let g1 = grid_soundings(
        &s,
        &GridParams {
            extrapolate_m: 60.0,
            ..base
        },
    )
    .unwrap();
    let (r0, r1) = (&g0.report, &g1.report);
    assert_eq!(r0.extrapolated_cells, 0);
    // The border (outside the hull, within 16 m of a sounding) and the hole's rim (within 60 m)
    // are filled; the hole's centre (150 m from any sounding) is not.
    assert!(r1.extrapolated_cells > 0);
    assert_eq!(r1.extrapolated_cells, r0.nodata_cells - r1.nodata_cells);
    assert_eq!(
        g1.grid.get(70, 30),
        None,
        "hole centre (300, 700) must stay no-data"
    );
    assert!(g1.grid.get(0, 0).is_some());
    // Interpolated nodes are unchanged by the extrapolation option.
    for j in 0..g0.grid.ny() {
        for i in 0..g0.grid.nx() {
            if let Some(z) = g0.grid.get(j, i) {
                assert_eq!(g1.grid.get(j, i).map(f64::to_bits), Some(z.to_bits()));
            }
        }
    }
}

#[test]
fn gridding_is_bit_identical_for_any_thread_count() {
    let pts = lattice(None, truth);
    for method in [
        GriddingMethod::Linear,
        GriddingMethod::Natural,
        GriddingMethod::Idw,
    ] {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| grid(pts.clone(), method))
        };
        let (a, b) = (run(1), run(3));
        assert_eq!(a.grid.valid, b.grid.valid);
        let bits = |g: &Gridded| {
            g.grid
                .elevation_m
                .iter()
                .map(|z| z.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b), "{method:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// The soundings reader.
// ---------------------------------------------------------------------------------------------

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn soundings_reader_converts_depth_and_merges_agreeing_duplicates() {
    let d = util::temp_dir("soundings-depth");
    let p = write(
        &d,
        "s.csv",
        "# depth positive down\nx,y,depth\n0,0,3.0\n10,0,2.0\n0,10,1.5\n0.02,0.01,3.1\n",
    );
    let s = read_soundings(&p).unwrap();
    assert_eq!(s.len(), 3);
    assert_eq!(s.merged_duplicates(), 1);
    // Elevation = -depth; the two readings of (0, 0) within 0.05 m averaged: -(3.0 + 3.1)/2.
    assert!((s.points()[0].elevation_m + 3.05).abs() < 1e-12);
    assert_eq!(s.points()[1].elevation_m, -2.0);
    assert_eq!(s.points()[2].elevation_m, -1.5);
}

/// Run `surfbreak grid` on a soundings text; returns (exit code, stderr).
fn grid_cli(name: &str, soundings: &str, extra: &[&str]) -> (Option<i32>, String) {
    let d = util::temp_dir(name);
    let p = write(&d, "s.csv", soundings);
    let out = d.join("out.nc");
    let mut args = vec![
        "grid",
        "--soundings",
        p.to_str().unwrap(),
        "--cell",
        "10",
        "--out",
    ];
    args.push(out.to_str().unwrap());
    args.extend_from_slice(extra);
    let o = util::run(&args);
    (o.status.code(), util::stderr(&o))
}

const GOOD: &str = "x,y,elevation\n0,0,-1\n100,0,-2\n0,100,-3\n100,100,-4\n";

#[test]
fn grid_cli_bad_numbers_exit_2_naming_file_line_and_column() {
    let (code, err) = grid_cli("nan", "x,y,depth\n0,0,1\n10,0,NaN\n0,10,2\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("s.csv")
            && err.contains("line 3")
            && err.contains("\"depth\"")
            && err.contains("NaN"),
        "{err}"
    );
    let (code, err) = grid_cli("text", "# c\nx,y,elevation\n0,0,1\n1O,0,1\n0,10,2\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("s.csv")
            && err.contains("line 4")
            && err.contains("\"x\"")
            && err.contains("1O"),
        "{err}"
    );
}

#[test]
fn grid_cli_missing_columns_exit_2() {
    let (code, err) = grid_cli("nocol", "x,y,height\n0,0,1\n10,0,1\n0,10,2\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("s.csv") && err.contains("elevation") && err.contains("depth"),
        "{err}"
    );
    let (code, err) = grid_cli("noy", "x,north,depth\n0,0,1\n10,0,1\n0,10,2\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("missing column \"y\""), "{err}");
}

#[test]
fn grid_cli_too_few_collinear_or_conflicting_soundings_exit_2() {
    let (code, err) = grid_cli("few", "x,y,depth\n0,0,1\n10,0,1\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("s.csv") && err.contains("at least 3"), "{err}");
    let (code, err) = grid_cli("line", "x,y,depth\n0,0,1\n10,10,1\n20,20,2\n35,35,2\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("s.csv") && err.contains("one line"), "{err}");
    let (code, err) = grid_cli("dup", "x,y,depth\n0,0,1\n10,0,1\n0,10,2\n0.01,0,1.5\n", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("s.csv")
            && err.contains("line 5")
            && err.contains("line 2")
            && err.contains("conflicting"),
        "{err}"
    );
}

#[test]
fn grid_cli_bad_bounds_cell_or_extension_exit_2_before_reading() {
    // The soundings file does not exist: these errors must come first.
    let d = util::temp_dir("early");
    let missing = d.join("missing.csv");
    let m = missing.to_str().unwrap();
    let out_nc = d.join("g.nc");
    let o = out_nc.to_str().unwrap();
    for (extra, out, what) in [
        (vec!["--cell", "10", "--bounds", "0,0,0,100"], o, "--bounds"),
        (
            vec!["--cell", "10", "--bounds", "100,0,0,100"],
            o,
            "--bounds",
        ),
        (vec!["--cell", "10", "--bounds", "0,0,100"], o, "--bounds"),
        (vec!["--cell", "0"], o, "--cell"),
        (vec!["--cell", "-5"], o, "--cell"),
        (
            vec!["--cell", "0.001", "--bounds", "0,0,100000,100000"],
            o,
            "--cell",
        ),
        (vec!["--cell", "10"], "g.txt", "extension"),
        (vec!["--cell", "10"], "g", "extension"),
    ] {
        let mut args = vec!["grid", "--soundings", m, "--out", out];
        args.extend(extra.iter().copied());
        let r = util::run(&args);
        let err = util::stderr(&r);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(what) && !err.contains("missing.csv"),
            "{args:?}: {err}"
        );
    }
    // And a missing soundings file is bad input too.
    let r = util::run(&["grid", "--soundings", m, "--cell", "10", "--out", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(util::stderr(&r).contains("missing.csv"));
}

#[test]
fn grid_cli_failed_run_leaves_existing_output_untouched() {
    let d = util::temp_dir("noclobber");
    let out = d.join("grid.nc");
    std::fs::write(&out, b"a good grid from an earlier run").unwrap();
    let bad = write(&d, "bad.csv", "x,y,depth\n0,0,1\n10,0,oops\n0,10,2\n");
    let good = write(&d, "good.csv", GOOD);
    for (s, extra) in [(&bad, vec![]), (&good, vec!["--bounds", "5,5,5,50"])] {
        let mut args = vec![
            "grid",
            "--soundings",
            s.to_str().unwrap(),
            "--cell",
            "10",
            "--out",
        ];
        args.push(out.to_str().unwrap());
        args.extend(extra);
        let r = util::run(&args);
        assert_eq!(r.status.code(), Some(2), "{}", util::stderr(&r));
        assert_eq!(
            std::fs::read(&out).unwrap(),
            b"a good grid from an earlier run"
        );
    }
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 3);
}

#[test]
fn grid_cli_writes_every_format_and_reports_json() {
    let d = util::temp_dir("formats");
    let site = repo().join("data/whangamata_soundings.csv");
    for ext in ["nc", "asc", "csv"] {
        let out = d.join(format!("g.{ext}"));
        let r = util::run(&[
            "grid",
            "--soundings",
            site.to_str().unwrap(),
            "--cell",
            "10",
            "--bounds",
            "0,0,800,1400",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(r.status.code(), Some(0), "{}", util::stderr(&r));
        let j = util::json(&r);
        assert_eq!(j["nx"], 81);
        assert_eq!(j["ny"], 141);
        assert_eq!(j["cell_m"], 10.0);
        assert_eq!(j["extrapolated_cells"], 0);
        // The survey covers the whole site (see data/README.md).
        let nodata = j["nodata_cells"].as_u64().unwrap();
        assert_eq!(nodata, 0, "{j}");
        let g = surfbreak::bathymetry::read_grid(&out).unwrap();
        assert_eq!((g.nx(), g.ny()), (81, 141));
        assert_eq!(g.nodata_count() as u64, nodata);
    }
}

// ---------------------------------------------------------------------------------------------
// The default site.
// ---------------------------------------------------------------------------------------------

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn default_site_soundings_are_exactly_what_the_generator_makes() {
    let committed = std::fs::read_to_string(repo().join("data/whangamata_soundings.csv")).unwrap();
    let generated = SyntheticDelta::default_soundings_csv();
    assert!(
        committed == generated,
        "data/whangamata_soundings.csv differs from the generator's output: run `cargo run --release --example make_default_site`"
    );
    assert!(committed.contains("SYNTHETIC"));
}

/// The committed soundings gridded as the generator grids them (10 m, linear, the site's extent).
fn default_site_grid() -> Gridded {
    let s = read_soundings(&repo().join("data/whangamata_soundings.csv")).unwrap();
    let site = SyntheticDelta::default();
    let params = GridParams {
        cell_m: 10.0,
        bounds: Some(Bounds::try_new(0.0, 0.0, site.x_sea_m, site.y_max_m).unwrap()),
        ..GridParams::default()
    };
    grid_soundings(&s, &params).unwrap()
}

#[test]
fn default_site_channel_stays_3_to_4_m_deep_after_gridding() {
    let g = default_site_grid();
    let site = SyntheticDelta::default();
    let j = (site.channel_y_m / 10.0).round() as usize;
    // The channel's bottom (within 30 m of the centreline, analytic depth 3.78-4 m) from the
    // harbour to where it opens onto the nearshore. Gridded depth may differ from the truth by
    // the soundings' noise (0.05 m; 4 sigma = 0.2 m) and the linear interpolation across the
    // parabolic bottom (curvature 2 x 0.5 m / 40^2 = 6.3e-4 /m over triangles of R <= 13 m:
    // (1/2) M R^2 = 0.05 m): within [3.0, 4.25] m, never filled in.
    let mut n = 0;
    for dj in [-3i64, -2, -1, 0, 1, 2, 3] {
        let jj = (j as i64 + dj) as usize;
        for i in 0..=33 {
            let (x, y) = (g.grid.x(i), g.grid.y(jj));
            let depth = g
                .grid
                .depth(jj, i, 0.0)
                .unwrap_or_else(|| panic!("channel node ({x}, {y}) is no-data"));
            let truth = -site.elevation_m(x, y);
            assert!(
                truth > 3.7 && truth <= 4.0 + 1e-12,
                "test set-up: {x},{y}: {truth}"
            );
            assert!(
                (3.0..=4.25).contains(&depth),
                "channel node ({x}, {y}): depth {depth:.3} m (truth {truth:.3} m)"
            );
            n += 1;
        }
    }
    assert_eq!(n, 7 * 34);
}

/// Least-squares line z = zbar + m (x - xbar) through grid row `j` over nodes with x in
/// [x0, x1]: (m, standard error of m for independent node errors of `noise_m`, xbar, zbar).
fn row_fit(g: &Gridded, j: usize, x0: f64, x1: f64, noise_m: f64) -> (f64, f64, f64, f64) {
    let pts: Vec<(f64, f64)> = (0..g.grid.nx())
        .filter(|&i| g.grid.x(i) >= x0 - 1e-9 && g.grid.x(i) <= x1 + 1e-9)
        .map(|i| {
            (
                g.grid.x(i),
                g.grid.get(j, i).expect("profile node is no-data"),
            )
        })
        .collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let mz = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxz: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - mz)).sum();
    (sxz / sxx, noise_m / sxx.sqrt(), mx, mz)
}

#[test]
fn default_site_profile_through_the_bar_has_slopes_1_320_1_22_1_77() {
    let g = default_site_grid();
    let site = SyntheticDelta::default();
    // The typical orthogonal is the lobe's axis y = 700, from the east edge westward. It is a
    // boat line (lines every 25 m from y = 0) with a sounding every 5 m, so every grid node on
    // it deeper than 1 m carries one sounding's value: independent errors of 0.05 m. The
    // least-squares slope then has the standard error 0.05 / sqrt(sum (x - xbar)^2); allow 4 of
    // them. Sections are taken 20 m clear of the joins (two cells) and of the 1 m contour.
    let j = (site.axis_y_m / 10.0).round() as usize;
    let x_sea = site.x_sea_m;
    // The survey (boat lines, low-water, shoreline and dune walks) covers the whole site.
    assert_eq!(g.report.nodata_cells, 0, "{:?}", g.report);
    let east_depth = g.grid.depth(j, g.grid.nx() - 1, 0.0).unwrap();
    assert!(
        (east_depth - 8.5).abs() < 0.2,
        "seaward end {east_depth} m deep"
    );
    let sections = [
        ("shelf", x_sea - 268.0, x_sea - 20.0, 320.0),
        ("bar face", x_sea - 380.0, x_sea - 310.0, 22.0),
        ("bar top", x_sea - 510.0, x_sea - 420.0, 77.0),
    ];
    let mut fits = Vec::new();
    for (name, x0, x1, cot) in sections {
        let (m, se, mx, mz) = row_fit(&g, j, x0, x1, 0.05);
        // dz/dx is negative: the bed deepens eastward.
        let slope = -m;
        eprintln!(
            "{name}: 1:{:.1} (expected 1:{cot}, standard error {:.1} %)",
            1.0 / slope,
            100.0 * se * cot
        );
        assert!(
            (slope - 1.0 / cot).abs() <= 4.0 * se,
            "{name}: slope 1:{:.1}, expected 1:{cot}",
            1.0 / slope
        );
        fits.push((m, mx, mz));
    }
    // Where the fitted face and top lines meet: 400 m from the seaward end by construction;
    // the field waves broke 360-440 m along the orthogonal (BRIEF section 7).
    let ((m1, x1, z1), (m2, x2, z2)) = (fits[1], fits[2]);
    let x_join = (z2 - z1 + m1 * x1 - m2 * x2) / (m1 - m2);
    let s_join = x_sea - x_join;
    eprintln!("face/top join {s_join:.1} m from the seaward end");
    assert!((360.0..=440.0).contains(&s_join), "{s_join}");
}
