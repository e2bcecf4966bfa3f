//! Extracting the free surface of a 100,000-particle frame (issue 7): a 20 m x 0.5 m tank at
//! dp = 0.01 m with a sinusoidal surface, plus bed and wall particles; colour field, marching
//! squares and the per-frame measures.

use criterion::{Criterion, criterion_group, criterion_main};
use surfbreak::surface::{SurfaceParams, extract_surface, measure};

fn frame() -> (Vec<[f64; 2]>, Vec<[f64; 2]>, f64) {
    let dp = 0.01;
    let (l, d) = (20.0, 0.5);
    let mut fluid = Vec::new();
    let nx = (l / dp) as usize;
    for i in 0..nx {
        let x = (i as f64 + 0.5) * dp;
        let eta = d + 0.05 * (std::f64::consts::TAU * x / 2.0).sin();
        let mut k = 0;
        loop {
            let z = (k as f64 + 0.5) * dp;
            if z > eta {
                break;
            }
            fluid.push([x, z]);
            k += 1;
        }
    }
    let mut boundary = Vec::new();
    for r in 0..3 {
        for i in 0..nx {
            boundary.push([(i as f64 + 0.5) * dp, -(r as f64 + 0.5) * dp]);
        }
    }
    (fluid, boundary, dp)
}

fn bench(c: &mut Criterion) {
    let (fluid, boundary, dp) = frame();
    eprintln!("surface bench: {} fluid particles", fluid.len());
    let params = SurfaceParams::default();
    let mut g = c.benchmark_group("surface");
    g.sample_size(10);
    g.bench_function("extract_surface_100k", |b| {
        b.iter(|| {
            let s = extract_surface(&fluid, &boundary, dp, &params).unwrap();
            measure(&s, &params).map(|m| m.wave_height_m)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    // Criterion's plots need system fonts that a fresh machine lacks.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
