//! Grid file formats (issue 2, item 5): round trips, NetCDF interop with files written by
//! Python netCDF4 (tests/fixtures/make_netcdf_fixtures.py), bad input, atomic writes and
//! `surfbreak sample`.
//!
//! Tests whose name contains `netcdf` run again under `--features netcdf-c` (.ci/run), where
//! [`Backend::all`] also holds the netCDF-C library; each of them loops over every backend.

use std::path::{Path, PathBuf};

use surfbreak::bathymetry::{
    CoordinateSystem, Grid, GridAttributes, GridSpec, read_grid, read_netcdf_grid, write_grid,
    write_netcdf_grid,
};
use surfbreak::io::netcdf::{
    Backend, CfVar, CfWriteOptions, NcFileFormat, NcKind, read_netcdf_with, write_cf_grid_with,
};

use crate::util;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// The analytic surface of make_netcdf_fixtures.py, m (positive up).
fn f(x: f64, y: f64) -> f64 {
    -8.0 + 0.02 * x - 0.01 * y
        + 3.0 * (-((x - 150.0).powi(2) + (y - 90.0).powi(2)) / (2.0 * 40.0f64.powi(2))).exp()
}

/// A test grid with irrational-looking values (so the text formats must keep all digits),
/// non-square cells, a non-round origin and a few no-data nodes.
fn test_grid() -> Grid {
    let spec = GridSpec {
        x0_m: 1234.567,
        y0_m: -98.765_432_1,
        dx_m: 2.5,
        dy_m: 1.0 / 3.0,
        nx: 7,
        ny: 5,
    };
    let crs = CoordinateSystem {
        name: "local metres (synthetic test)".into(),
        projection_note: None,
    };
    let mut g = Grid::from_fn(spec, crs, |x, y| Some((x * 0.001).sin() * 7.0 + y / 3.0));
    g.set(0, 0, None);
    g.set(2, 3, None);
    g.set(4, 6, None);
    g
}

fn attrs() -> GridAttributes {
    GridAttributes {
        title: "test grid (SYNTHETIC)".into(),
        source: "tests/bathymetry_io.rs: analytic function, not a survey".into(),
        history: "made by the test".into(),
    }
}

fn assert_same_grid(a: &Grid, b: &Grid, what: &str) {
    assert_eq!((a.nx(), a.ny()), (b.nx(), b.ny()), "{what}: shape");
    assert_eq!((a.x0_m, a.y0_m), (b.x0_m, b.y0_m), "{what}: origin");
    assert_eq!((a.dx_m, a.dy_m), (b.dx_m, b.dy_m), "{what}: spacing");
    assert_eq!(a.valid, b.valid, "{what}: mask");
    for j in 0..a.ny() {
        for i in 0..a.nx() {
            assert_eq!(a.get(j, i), b.get(j, i), "{what}: node ({j}, {i})");
        }
    }
}

#[test]
fn ascii_grid_round_trip_is_bit_exact() {
    let d = util::temp_dir("asc-rt");
    let g = test_grid();
    // dx != dy: written with dx/dy.
    let p = d.join("g.asc");
    write_grid(&p, &g, &attrs()).unwrap();
    assert_same_grid(&g, &read_grid(&p).unwrap(), "asc dx/dy");
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(
        text.starts_with("ncols 7\nnrows 5\nxllcenter 1234.567\n"),
        "{text}"
    );
    // Square cells: written with cellsize.
    let mut sq = g.clone();
    sq.dy_m = 2.5;
    write_grid(&p, &sq, &attrs()).unwrap();
    assert!(
        std::fs::read_to_string(&p)
            .unwrap()
            .contains("cellsize 2.5")
    );
    assert_same_grid(&sq, &read_grid(&p).unwrap(), "asc cellsize");
}

#[test]
fn ascii_grid_reads_corner_registration_and_north_first_rows() {
    let d = util::temp_dir("asc-corner");
    let p = d.join("c.asc");
    // z = x + 10 y at cell centres; xllcorner 0 => first centre at 5.
    std::fs::write(
        &p,
        "NCOLS 2\nNROWS 3\nXLLCORNER 0\nYLLCORNER 100\nCELLSIZE 10\nNODATA_VALUE -1\n\
         1255 1265\n1155 -1\n1055 1065\n",
    )
    .unwrap();
    let g = read_grid(&p).unwrap();
    assert_eq!((g.x0_m, g.y0_m, g.dx_m), (5.0, 105.0, 10.0));
    for j in 0..3 {
        for i in 0..2 {
            let expect = g.x(i) + 10.0 * g.y(j);
            if (j, i) == (1, 1) {
                assert_eq!(g.get(j, i), None);
            } else {
                assert_eq!(g.get(j, i), Some(expect), "({j},{i})");
            }
        }
    }
}

#[test]
fn ascii_grid_bad_header_names_the_field() {
    let d = util::temp_dir("asc-bad");
    let p = d.join("b.asc");
    let cases: &[(&str, &[&str])] = &[
        (
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize abc\n1 2\n3 4\n",
            &["cellsize", "line 5", "abc"],
        ),
        (
            "ncols 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n",
            &["missing header field nrows"],
        ),
        (
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n3 4\n",
            &["cellsize", "positive"],
        ),
        (
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3\n",
            &["3 grid values", "2 x 2 = 4"],
        ),
        (
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 x\n",
            &["line 7", "\"x\""],
        ),
        (
            "ncols 2.5\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n",
            &["ncols", "positive integer", "line 1"],
        ),
    ];
    for (text, needles) in cases {
        std::fs::write(&p, text).unwrap();
        let e = read_grid(&p).unwrap_err();
        assert!(surfbreak::ErrorClass::is_bad_input(&e));
        let m = e.to_string();
        assert!(m.contains("b.asc"), "{m}");
        for n in *needles {
            assert!(m.contains(n), "{m:?} should contain {n:?}");
        }
    }
}

#[test]
fn csv_grid_round_trip_and_any_row_order() {
    let d = util::temp_dir("csv-rt");
    let g = test_grid();
    let p = d.join("g.csv");
    write_grid(&p, &g, &attrs()).unwrap();
    let r = read_grid(&p).unwrap();
    // Values, mask, origin and (from the `# grid:` comment) spacing are written in shortest
    // round-trip form: bit-exact.
    assert_same_grid(&g, &r, "csv");
    assert_eq!(r.elevation_m, g.elevation_m);
    assert_eq!(r.crs.name, g.crs.name);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("# title: test grid (SYNTHETIC)"), "{text}");
    // Reversed row order (header first) reads to the same grid.
    let mut lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    let header = lines.remove(0);
    lines.reverse();
    let shuffled = format!("{header}\n{}\n", lines.join("\n"));
    let p2 = d.join("shuffled.csv");
    std::fs::write(&p2, shuffled).unwrap();
    // Without the comments the spacing is (max - min) / (n - 1) of the node coordinates,
    // exact to a few ulp of the coordinates' magnitude.
    let s = read_grid(&p2).unwrap();
    assert_eq!((s.x0_m, s.y0_m), (g.x0_m, g.y0_m));
    assert!((s.dx_m - g.dx_m).abs() <= 4.0 * f64::EPSILON * g.x(6).abs());
    assert!((s.dy_m - g.dy_m).abs() <= 4.0 * f64::EPSILON * g.y(4).abs());
    assert_eq!(s.valid, g.valid);
    assert_eq!(s.elevation_m, g.elevation_m);
}

#[test]
fn csv_grid_irregular_or_incomplete_is_a_clear_error() {
    let d = util::temp_dir("csv-bad");
    let p = d.join("b.csv");
    let cases: &[(&str, &[&str])] = &[
        (
            "x,y,elevation\n0,0,1\n10,0,1\n25,0,1\n0,5,1\n10,5,1\n25,5,1\n",
            &["column x", "regular grid", "evenly spaced"],
        ),
        (
            "x,y,elevation\n0,0,1\n10,0,1\n0,5,1\n",
            &["3 data rows", "2 x 2"],
        ),
        (
            "x,y,elevation\n0,0,1\n10,0,1\n0,5,1\n0,5,2\n",
            &["line 5", "given twice", "line 4"],
        ),
        (
            "x,y,elevation\n0,0,1\n10,0,1\n20,0,1\n0,5,1\n10,5,1\n",
            &["1 of the 3 x 2 nodes are missing", "x = 20, y = 5"],
        ),
        (
            "x,y,elevation\n0,0,1\n10,0,1\n0,5,abc\n10,5,1\n",
            &["line 4", "\"elevation\"", "abc"],
        ),
        ("x,z\n0,1\n", &["missing column \"y\""]),
    ];
    for (text, needles) in cases {
        std::fs::write(&p, text).unwrap();
        let e = read_grid(&p).unwrap_err();
        assert!(surfbreak::ErrorClass::is_bad_input(&e));
        let m = e.to_string();
        assert!(m.contains("b.csv"), "{m}");
        for n in *needles {
            assert!(m.contains(n), "{m:?} should contain {n:?}");
        }
    }
}

#[test]
fn netcdf_grid_round_trip_every_backend_and_format() {
    let d = util::temp_dir("nc-rt");
    let g = test_grid();
    let formats = [
        NcFileFormat::Classic,
        NcFileFormat::Netcdf4 { deflate: None },
        NcFileFormat::Netcdf4 { deflate: Some(4) },
    ];
    for w in Backend::all() {
        for (k, format) in formats.iter().enumerate() {
            let p = d.join(format!("g-{}-{k}.nc", w.name().len()));
            write_netcdf_grid(&p, &g, &attrs(), *format, w).unwrap();
            for r in Backend::all() {
                let what = format!("written by {}, {format:?}, read by {}", w.name(), r.name());
                // Stored as double: bit-exact.
                let back = read_netcdf_grid(&p, r).unwrap();
                assert_same_grid(&g, &back, &what);
                assert_eq!(back.crs.name, g.crs.name, "{what}");
                let ds = read_netcdf_with(&p, r).unwrap();
                assert_eq!(ds.global_text("Conventions"), Some("CF-1.8"), "{what}");
                assert_eq!(ds.global_text("title"), Some("test grid (SYNTHETIC)"));
                assert!(ds.global_text("source").unwrap().contains("not a survey"));
                assert_eq!(ds.global_text("history"), Some("made by the test"));
                let e = ds.var("elevation").unwrap();
                assert_eq!(e.dims, ["y", "x"]);
                assert_eq!(e.attr_text("units"), Some("m"));
                assert_eq!(e.attr_text("positive"), Some("up"));
                assert!(e.attr_number("_FillValue").is_some(), "{what}");
                for (c, axis) in [("x", "X"), ("y", "Y")] {
                    let v = ds.var(c).unwrap();
                    assert_eq!(v.attr_text("units"), Some("m"));
                    assert_eq!(v.attr_text("axis"), Some(axis));
                }
                let expected = match format {
                    NcFileFormat::Classic => "CDF-",
                    _ => "NetCDF-4",
                };
                assert!(ds.format.contains(expected), "{what}: {}", ds.format);
            }
        }
    }
}

#[test]
fn netcdf_cf_writer_stores_several_fields_and_fill() {
    let d = util::temp_dir("nc-cf");
    let x = [0.0, 10.0, 20.0];
    let y = [5.0, 15.0];
    let h = ndarray::array![[1.0, 2.0, f64::NAN], [4.0, 5.0, 6.0]];
    let k = ndarray::array![[0.1, 0.2, 0.3], [0.4, f64::INFINITY, 0.6]];
    let vars = [
        CfVar {
            name: "wave_height",
            units: "m",
            long_name: "significant wave height",
            standard_name: Some("sea_surface_wave_significant_height"),
            data: h.view(),
        },
        CfVar {
            name: "wavenumber",
            units: "rad m-1",
            long_name: "wavenumber",
            standard_name: None,
            data: k.view(),
        },
    ];
    for w in Backend::all() {
        for kind in [NcKind::Double, NcKind::Float] {
            let p = d.join("field.nc");
            let opts = CfWriteOptions {
                format: NcFileFormat::Classic,
                data_kind: kind,
                backend: w,
            };
            write_cf_grid_with(&p, &x, &y, &vars, &[("title", "t")], &opts).unwrap();
            for r in Backend::all() {
                let ds = read_netcdf_with(&p, r).unwrap();
                assert_eq!(ds.var("x").unwrap().values.as_deref(), Some(&x[..]));
                let hv = ds.var("wave_height").unwrap();
                assert_eq!(hv.kind, Some(kind));
                assert_eq!(
                    hv.attr_text("standard_name"),
                    Some("sea_surface_wave_significant_height")
                );
                let dh = hv.decoded().unwrap();
                let dk = ds.var("wavenumber").unwrap().decoded().unwrap();
                // Exactly representable in float32 except 0.1.. (float: within f32 rounding).
                let tol = if kind == NcKind::Float { 1e-7 } else { 0.0 };
                for (a, b) in dh.iter().zip(h.iter()).chain(dk.iter().zip(k.iter())) {
                    if b.is_finite() {
                        assert!((a - b).abs() <= tol * b.abs(), "{a} vs {b}");
                    } else {
                        assert!(a.is_nan(), "non-finite must be written as _FillValue");
                    }
                }
            }
        }
    }
    // A shape mismatch is refused before anything is written.
    let bad = [CfVar {
        name: "h",
        units: "m",
        long_name: "h",
        standard_name: None,
        data: h.t(),
    }];
    let p = d.join("bad.nc");
    let e = surfbreak::io::write_cf_grid(&p, &x, &y, &bad, &[]).unwrap_err();
    assert!(e.to_string().contains("shape"), "{e}");
    assert!(!p.exists());
}

/// Compare a grid read from a fixture with f(x, y) at every node.
fn check_fixture(g: &Grid, tol: f64, nodata: impl Fn(f64, f64) -> bool, what: &str) {
    let mut worst = 0.0f64;
    for j in 0..g.ny() {
        for i in 0..g.nx() {
            let (x, y) = (g.x(i), g.y(j));
            match g.get(j, i) {
                None => assert!(nodata(x, y), "{what}: unexpected no-data at {x},{y}"),
                Some(z) => {
                    assert!(
                        !nodata(x, y),
                        "{what}: expected no-data at {x},{y}, got {z}"
                    );
                    worst = worst.max((z - f(x, y)).abs());
                }
            }
        }
    }
    assert!(worst <= tol, "{what}: max error {worst} > {tol}");
}

#[test]
fn netcdf_interop_classic_packed_depth_descending_y() {
    for b in Backend::all() {
        let g = read_netcdf_grid(&fixture("classic_depth_packed.nc"), b).unwrap();
        assert_eq!((g.nx(), g.ny()), (31, 21));
        // y was stored 200..0: the grid is ascending from 0.
        assert_eq!((g.x0_m, g.y0_m, g.dx_m, g.dy_m), (0.0, 0.0, 10.0, 10.0));
        // Packing rounds depth to 0.001 m: error <= half a step (plus f64 round-off).
        check_fixture(&g, 0.0005 + 1e-9, |x, y| x >= 250.0 && y >= 150.0, b.name());
        assert_eq!(g.nodata_count(), 36);
    }
}

#[test]
fn netcdf_interop_netcdf4_float_fill_and_missing_descending_x() {
    for b in Backend::all() {
        let g = read_netcdf_grid(&fixture("nc4_elevation_float.nc"), b).unwrap();
        assert_eq!((g.nx(), g.ny(), g.x0_m, g.dx_m), (31, 21, 0.0, 10.0));
        // float32 storage: |f| < 12 m, relative rounding 6e-8 => < 1e-6 m.
        check_fixture(
            &g,
            1e-6,
            |x, y| (x <= 20.0 && y <= 20.0) || x == 100.0,
            b.name(),
        );
        assert_eq!(g.nodata_count(), 9 + 21);
    }
}

#[test]
fn netcdf_interop_cdf5_transposed_int_km() {
    for b in Backend::all() {
        let g = read_netcdf_grid(&fixture("cdf5_topo_transposed.nc"), b).unwrap();
        assert_eq!((g.nx(), g.ny()), (31, 21));
        // Coordinates in km: 0.01 km steps scaled to metres, exact to round-off.
        assert!((g.dx_m - 10.0).abs() < 1e-9 && (g.dy_m - 10.0).abs() < 1e-9);
        // int32 with scale 1e-4: error <= 5e-5 m.
        check_fixture(&g, 5e-5 + 1e-9, |_, _| false, b.name());
    }
}

#[test]
fn netcdf_interop_geographic_is_projected_and_says_so() {
    let check = surfbreak::io::Table::read(&fixture("geographic_latlon_check.csv")).unwrap();
    for b in Backend::all() {
        let g = read_netcdf_grid(&fixture("geographic_latlon.nc"), b).unwrap();
        let note = g.crs.projection_note.as_deref().expect("projection note");
        assert!(
            note.contains("transverse Mercator") && note.contains("WGS84"),
            "{note}"
        );
        assert!(note.contains("+proj=tmerc +lat_0=-37.2"), "{note}");
        // 0.0005 deg of lon at 37.2 S is 44.4 m; of lat 55.5 m.
        assert!((g.dx_m - 44.4).abs() < 0.1 && (g.dy_m - 55.5).abs() < 0.1);
        // Reference: pyproj (PROJ 9.5) inverse TM of each check point, then g(lat, lon), which
        // is bilinear in degrees so resampling adds nothing. A 1 mm position error changes z by
        // < 4e-5 m (|grad z| < 0.04); float32 storage adds < 3e-6 m. Tolerance 1e-4 m.
        let mut worst = 0.0f64;
        for r in 0..check.len() {
            let (x, y, z) = (
                check.f64(r, 0).unwrap(),
                check.f64(r, 1).unwrap(),
                check.f64(r, 2).unwrap(),
            );
            let s = g
                .sample(x, y)
                .unwrap_or_else(|| panic!("no value at {x},{y}"));
            worst = worst.max((s - z).abs());
        }
        assert!(worst < 1e-4, "{}: worst {worst}", b.name());
        assert!(check.len() >= 15);
        // The no-data corner (lon > 175.878, lat > -37.192) stays no-data: NE corner.
        let bb = g.bounds();
        assert_eq!(g.sample(bb.xmax_m, bb.ymax_m), None);
        assert!(g.sample(bb.xmin_m, bb.ymin_m).is_some());
    }
}

#[test]
fn netcdf_errors_name_what_was_found() {
    for b in Backend::all() {
        let e = read_netcdf_grid(&fixture("no_elevation.nc"), b).unwrap_err();
        let m = e.to_string();
        assert!(surfbreak::ErrorClass::is_bad_input(&e));
        assert!(
            m.contains("no_elevation.nc")
                && m.contains("no elevation variable")
                && m.contains("temperature(y, x) float"),
            "{m}"
        );
        let m = read_netcdf_grid(&fixture("irregular_x.nc"), b)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("\"x\"")
                && m.contains("not uniformly spaced")
                && m.contains("value 3 is 35"),
            "{m}"
        );
    }
    // Not a NetCDF file at all.
    let d = util::temp_dir("nc-notnc");
    let p = d.join("text.nc");
    std::fs::write(&p, "x,y\n1,2\n").unwrap();
    let m = read_grid(&p).unwrap_err().to_string();
    assert!(m.contains("not a NetCDF file"), "{m}");
}

#[test]
fn unknown_extension_fails_before_touching_anything() {
    let d = util::temp_dir("ext");
    let g = test_grid();
    let p = d.join("out.tif");
    let e = write_grid(&p, &g, &attrs()).unwrap_err();
    let m = e.to_string();
    assert!(surfbreak::ErrorClass::is_bad_input(&e));
    assert!(
        m.contains("out.tif") && m.contains(".nc, .asc or .csv"),
        "{m}"
    );
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
    let e = read_grid(&d.join("in.xyz")).unwrap_err().to_string();
    assert!(
        e.contains("in.xyz") && e.contains("unknown grid extension"),
        "{e}"
    );
}

#[test]
fn failed_grid_write_never_clobbers_an_existing_file() {
    let d = util::temp_dir("clobber");
    let good = test_grid();
    let mut broken = test_grid();
    broken.dx_m = f64::NAN;
    let mut broken2 = test_grid();
    broken2.elevation_m[(1, 1)] = f64::INFINITY;
    for ext in ["nc", "asc", "csv"] {
        let p = d.join(format!("g.{ext}"));
        write_grid(&p, &good, &attrs()).unwrap();
        let before = std::fs::read(&p).unwrap();
        for b in [&broken, &broken2] {
            let e = write_grid(&p, b, &attrs()).unwrap_err();
            assert!(e.to_string().contains(&format!("g.{ext}")), "{e}");
            assert_eq!(std::fs::read(&p).unwrap(), before, "{ext} was clobbered");
        }
    }
    // A rename that fails (the target is a directory) leaves no temporary file behind.
    let dir_target = d.join("dir.nc");
    std::fs::create_dir(&dir_target).unwrap();
    assert!(write_grid(&dir_target, &good, &attrs()).is_err());
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains(".tmp-")),
        "temporary files left: {names:?}"
    );
}

/// z = 0.5 x - 0.25 y + 1: bilinear interpolation is exact on a plane.
fn plane_grid() -> Grid {
    let spec = GridSpec {
        x0_m: 10.0,
        y0_m: 20.0,
        dx_m: 2.0,
        dy_m: 3.0,
        nx: 6,
        ny: 5,
    };
    let mut g = Grid::from_fn(spec, CoordinateSystem::default(), |x, y| {
        Some(0.5 * x - 0.25 * y + 1.0)
    });
    g.set(4, 5, None);
    g
}

fn parse_sample_csv(s: &str) -> Vec<(f64, f64, Option<f64>)> {
    let mut lines = s.lines();
    assert_eq!(lines.next(), Some("x,y,elevation"));
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            assert_eq!(v.len(), 3, "{l}");
            (
                v[0].parse().unwrap(),
                v[1].parse().unwrap(),
                (!v[2].is_empty()).then(|| v[2].parse().unwrap()),
            )
        })
        .collect()
}

#[test]
fn sample_cli_reads_every_format_netcdf_asc_csv() {
    let d = util::temp_dir("sample");
    let g = plane_grid();
    let pts = d.join("pts.csv");
    // Inside; on a node; outside; in the cell next to the no-data node (x 18..20, y 29..32).
    std::fs::write(&pts, "x,y\n11.3,24.7\n14,26\n9.9,25\n19,31\n").unwrap();
    for ext in ["nc", "asc", "csv"] {
        let gp = d.join(format!("g.{ext}"));
        write_grid(&gp, &g, &GridAttributes::default()).unwrap();
        let o = util::run(&[
            "sample",
            "--grid",
            gp.to_str().unwrap(),
            "--points",
            pts.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{ext}: {}", util::stderr(&o));
        let rows = parse_sample_csv(&util::stdout(&o));
        assert_eq!(rows.len(), 4);
        for &(x, y, z) in &rows[..2] {
            let z = z.unwrap();
            assert!(
                (z - (0.5 * x - 0.25 * y + 1.0)).abs() < 1e-12,
                "{ext}: {x},{y}: {z}"
            );
        }
        assert_eq!(rows[2].2, None, "{ext}: outside");
        assert_eq!(rows[3].2, None, "{ext}: no-data");
    }
    // --json: one object, null where there is no value.
    let o = util::run(&[
        "sample",
        "--grid",
        d.join("g.nc").to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success());
    let j = util::json(&o);
    assert_eq!(j["points"].as_array().unwrap().len(), 4);
    assert!(j["points"][2]["elevation"].is_null());
    assert_eq!(j["nx"], 6);
}

#[test]
fn sample_cli_geographic_netcdf_reports_projection_on_stderr() {
    let d = util::temp_dir("sample-geo");
    let pts = d.join("pts.csv");
    std::fs::write(&pts, "x,y\n0,0\n").unwrap();
    let o = util::run(&[
        "sample",
        "--grid",
        fixture("geographic_latlon.nc").to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    assert!(util::stderr(&o).contains("transverse Mercator"));
    let rows = parse_sample_csv(&util::stdout(&o));
    // g(lat0, lon0) = -5 (the check file: -5.00000000002).
    assert!((rows[0].2.unwrap() + 5.0).abs() < 1e-4, "{rows:?}");
}

#[test]
fn sample_cli_bad_points_exit_2_naming_file_and_line() {
    let d = util::temp_dir("sample-bad");
    let gp = d.join("g.asc");
    write_grid(&gp, &plane_grid(), &GridAttributes::default()).unwrap();
    let pts = d.join("pts.csv");
    std::fs::write(&pts, "x,y\n11,24\n12,abc\n").unwrap();
    let o = util::run(&[
        "sample",
        "--grid",
        gp.to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = util::stderr(&o);
    assert!(
        e.contains("pts.csv") && e.contains("line 3") && e.contains("abc"),
        "{e}"
    );
    assert!(util::stdout(&o).is_empty());
    // Missing grid: exit 2 naming it.
    let o = util::run(&[
        "sample",
        "--grid",
        d.join("nope.nc").to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(util::stderr(&o).contains("nope.nc"));
}

mod netcdf_property {
    //! Random grids through every writer, backend and format: the pure-Rust crates are young,
    //! so shapes (including single rows and columns), masks and values are drawn at random.
    use super::*;
    use proptest::prelude::*;

    fn arb_grid() -> impl Strategy<Value = Grid> {
        (
            1usize..24,
            1usize..24,
            -1e6f64..1e6,
            -1e6f64..1e6,
            0.01f64..100.0,
            0.01f64..100.0,
        )
            .prop_flat_map(|(nx, ny, x0, y0, dx, dy)| {
                (
                    Just((nx, ny, x0, y0, dx, dy)),
                    proptest::collection::vec(
                        proptest::option::weighted(0.8, -1e4f64..1e4),
                        nx * ny,
                    ),
                )
            })
            .prop_map(|((nx, ny, x0_m, y0_m, dx_m, dy_m), z)| {
                let spec = GridSpec {
                    x0_m,
                    y0_m,
                    dx_m,
                    dy_m,
                    nx,
                    ny,
                };
                let mut g = Grid::nodata(spec, CoordinateSystem::default());
                for (k, v) in z.into_iter().enumerate() {
                    g.set(k / nx, k % nx, v);
                }
                g
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
        #[test]
        fn netcdf_random_grids_round_trip_bit_exact(g in arb_grid(), nc4 in any::<bool>()) {
            let d = util::temp_dir("nc-prop");
            let p = d.join("g.nc");
            let format = if nc4 {
                NcFileFormat::Netcdf4 { deflate: Some(1) }
            } else {
                NcFileFormat::Classic
            };
            for w in Backend::all() {
                write_netcdf_grid(&p, &g, &GridAttributes::default(), format, w).unwrap();
                for r in Backend::all() {
                    let back = read_netcdf_grid(&p, r).unwrap();
                    prop_assert_eq!(&back.valid, &g.valid);
                    prop_assert_eq!((back.x0_m, back.y0_m, back.dx_m, back.dy_m),
                                    (g.x0_m, g.y0_m, g.dx_m, g.dy_m));
                    for j in 0..g.ny() {
                        for i in 0..g.nx() {
                            prop_assert_eq!(back.get(j, i), g.get(j, i));
                        }
                    }
                }
            }
        }

        #[test]
        fn text_formats_random_grids_round_trip(g in arb_grid()) {
            let d = util::temp_dir("txt-prop");
            // ESRI ASCII keeps everything bit for bit, single rows and columns included.
            let p = d.join("g.asc");
            write_grid(&p, &g, &GridAttributes::default()).unwrap();
            let back = read_grid(&p).unwrap();
            prop_assert_eq!(&back, &g);
            // CSV needs two distinct x and y to see a grid.
            if g.nx() >= 2 && g.ny() >= 2 {
                let p = d.join("g.csv");
                write_grid(&p, &g, &GridAttributes::default()).unwrap();
                let back = read_grid(&p).unwrap();
                prop_assert_eq!(&back.valid, &g.valid);
                prop_assert_eq!((back.x0_m, back.y0_m, back.dx_m, back.dy_m),
                                (g.x0_m, g.y0_m, g.dx_m, g.dy_m));
                for j in 0..g.ny() {
                    for i in 0..g.nx() {
                        prop_assert_eq!(back.get(j, i), g.get(j, i));
                    }
                }
            }
        }
    }
}

#[test]
fn netcdf_large_grid_round_trip_netcdf4_deflate() {
    // 800 x 600 doubles (3.8 MB raw): chunked, deflated HDF5 through every backend.
    let spec = GridSpec {
        x0_m: 0.0,
        y0_m: 0.0,
        dx_m: 5.0,
        dy_m: 5.0,
        nx: 800,
        ny: 600,
    };
    let mut g = Grid::from_fn(spec, CoordinateSystem::default(), |x, y| {
        Some(f(x * 0.1, y * 0.1))
    });
    for i in 0..800 {
        g.set(i % 600, i, None);
    }
    let d = util::temp_dir("nc-large");
    for w in Backend::all() {
        for format in [
            NcFileFormat::Classic,
            NcFileFormat::Netcdf4 { deflate: Some(4) },
        ] {
            let p = d.join("big.nc");
            write_netcdf_grid(&p, &g, &GridAttributes::default(), format, w).unwrap();
            for r in Backend::all() {
                let back = read_netcdf_grid(&p, r).unwrap();
                assert_eq!(back, g, "{} -> {} {format:?}", w.name(), r.name());
            }
        }
    }
}
