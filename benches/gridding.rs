//! Gridding 100,000 scattered soundings onto a 500 x 500 grid, for each method.
//!
//! `cargo bench --bench gridding`. The soundings are uniform random (SplitMix64, seed 1) over
//! a 5 km square with a Gaussian shoal on a plane slope; building the input is outside the
//! timing, building the triangulation and the kd-tree is inside it (it is part of gridding).
//! Measured 2026-12-14 on the shared 2-core development machine (load 5-9), criterion medians:
//! linear 0.50 s, natural neighbour 0.74 s, IDW (12 neighbours) 0.99 s per 250,000-node grid.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use surfbreak::bathymetry::{
    Bounds, GridParams, GriddingMethod, Sounding, SoundingParams, Soundings, SplitMix64,
    grid_soundings,
};

fn soundings(n: usize) -> Soundings {
    let mut rng = SplitMix64::new(1);
    let pts = (0..n)
        .map(|_| {
            let (x, y) = (5000.0 * rng.uniform(), 5000.0 * rng.uniform());
            let r2 = (x - 2500.0).powi(2) + (y - 2500.0).powi(2);
            Sounding {
                x_m: x,
                y_m: y,
                elevation_m: -10.0 + 0.002 * x + 4.0 * (-r2 / (2.0 * 500.0f64.powi(2))).exp(),
            }
        })
        .collect();
    Soundings::try_new(pts, &SoundingParams::default()).expect("valid soundings")
}

fn bench(c: &mut Criterion) {
    let s = soundings(100_000);
    let mut g = c.benchmark_group("gridding_100k_soundings_500x500");
    g.sample_size(10);
    for method in [
        GriddingMethod::Linear,
        GriddingMethod::Natural,
        GriddingMethod::Idw,
    ] {
        let params = GridParams {
            // 500 nodes over 0..4990 m at 10 m.
            cell_m: 10.0,
            method,
            bounds: Some(Bounds::try_new(0.0, 0.0, 4990.0, 4990.0).unwrap()),
            ..GridParams::default()
        };
        let r = grid_soundings(&s, &params).unwrap().report;
        assert_eq!((r.nx, r.ny), (500, 500));
        eprintln!(
            "{}: {} interpolated, {} no-data ({} outside hull, {} sparse)",
            method.name(),
            r.interpolated_cells,
            r.nodata_cells,
            r.outside_hull_cells,
            r.sparse_cells
        );
        g.bench_function(method.name(), |b| {
            b.iter(|| grid_soundings(black_box(&s), black_box(&params)).unwrap())
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotters backend needs system fonts, which a fresh machine lacks.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
