//! Wave-theory speed: the stream-function solve that an SPH initial state needs, cnoidal m from
//! (H, T, h), and the elliptic functions. Run with `cargo bench --bench waves`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use surfbreak::waves::WaveKinematics;
use surfbreak::waves::cnoidal::{CnoidalTheory, CnoidalWave};
use surfbreak::waves::elliptic::jacobi;
use surfbreak::waves::streamfunction::{
    MeanCurrent, StreamFunctionParams, StreamFunctionWave, WaveLength,
};

fn bench(c: &mut Criterion) {
    c.bench_function("streamfunction_whangamata_auto_modes", |b| {
        b.iter(|| {
            StreamFunctionWave::solve(
                black_box(2.1),
                8.5,
                WaveLength::Period(13.3),
                MeanCurrent::Eulerian(0.0),
                &StreamFunctionParams::default(),
            )
            .unwrap()
        })
    });
    c.bench_function("streamfunction_tank_alpha_0_6_l_2m", |b| {
        b.iter(|| {
            StreamFunctionWave::solve(
                black_box(0.18),
                0.3,
                WaveLength::Wavelength(2.0),
                MeanCurrent::MassTransport(0.0),
                &StreamFunctionParams::default(),
            )
            .unwrap()
        })
    });
    let w = StreamFunctionWave::solve(
        0.18,
        0.3,
        WaveLength::Wavelength(2.0),
        MeanCurrent::MassTransport(0.0),
        &StreamFunctionParams::default(),
    )
    .unwrap();
    c.bench_function("streamfunction_velocity_1k_points", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for i in 0..1000 {
                let x = 2.0 * i as f64 / 1000.0;
                s += w.velocity(black_box(x), -0.1, 0.0).0;
            }
            s
        })
    });
    c.bench_function("cnoidal_first_order_solve_m", |b| {
        b.iter(|| {
            CnoidalWave::new(
                black_box(2.1),
                13.3,
                8.5,
                CnoidalTheory::FirstOrder,
                MeanCurrent::Eulerian(0.0),
            )
            .unwrap()
        })
    });
    c.bench_function("jacobi_sn_cn_dn", |b| {
        b.iter(|| jacobi(black_box(1.7), black_box(0.999)).unwrap())
    });
}

criterion_group! {
    name = benches;
    // Criterion's plots need system fonts that a fresh machine lacks.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
