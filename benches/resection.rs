//! Resection of one frame of the synthetic field campaign (13 control points, the study's
//! narrow-band geometry), without a guess: DLT and EPnP starts, Levenberg-Marquardt through
//! argmin, covariance and conditioning. Also the orientation-only resection and EPnP alone.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use surfbreak::photogrammetry::field_campaign::{CampaignSpec, generate};
use surfbreak::photogrammetry::{ResectParams, pnp, resect};

fn bench(c: &mut Criterion) {
    let campaign = generate(&CampaignSpec::default());
    let frame = &campaign.frames[0];
    let cam = &campaign.camera;
    let n = frame.gcps.len();
    c.bench_function(&format!("resect_field_frame_{n}gcp"), |b| {
        b.iter(|| {
            resect(
                cam,
                std::hint::black_box(&frame.gcps),
                &ResectParams::default(),
            )
            .unwrap()
        })
    });
    let fixed = ResectParams {
        fixed_position_m: Some(campaign.position_estimate_m),
        ..Default::default()
    };
    c.bench_function(&format!("resect_orientation_only_{n}gcp"), |b| {
        b.iter(|| resect(cam, std::hint::black_box(&frame.gcps), &fixed).unwrap())
    });
    let world: Vec<Vector3<f64>> = frame
        .gcps
        .iter()
        .map(|g| Vector3::from(g.world_m))
        .collect();
    let image: Vec<[f64; 2]> = frame
        .gcps
        .iter()
        .map(|g| cam.pixel_to_ideal(g.pixel[0], g.pixel[1]).unwrap())
        .collect();
    c.bench_function(&format!("epnp_{n}gcp"), |b| {
        b.iter(|| pnp::epnp(std::hint::black_box(&world), &image, cam.focal_px).unwrap())
    });
}

criterion_group! {
    name = benches;
    // Criterion's plots need system fonts that a fresh machine lacks.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
