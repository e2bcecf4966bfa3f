use nalgebra::Vector3;
use surfbreak::photogrammetry::field_campaign::*;
use surfbreak::photogrammetry::*;
fn main() {
    let c = generate(&CampaignSpec::default());
    for f in &c.frames {
        let r = resect(&c.camera, &f.gcps, &ResectParams::default()).unwrap();
        let world: Vec<Vector3<f64>> = f.gcps.iter().map(|g| Vector3::from(g.world_m)).collect();
        let image: Vec<[f64; 2]> = f.gcps.iter().map(|g| c.camera.pixel_to_ideal(g.pixel[0], g.pixel[1]).unwrap()).collect();
        let st = pnp::reprojection_sse(&f.true_pose, &world, &image, c.camera.focal_px);
        let sf = pnp::reprojection_sse(&r.pose, &world, &image, c.camera.focal_px);
        let d = r.pose.position_m - f.true_pose.position_m;
        println!("{} sse true {:.3} found {:.3} dz/sz {:.2} dy/sy {:.2} start {} sigma0 {:.2}", f.name, st, sf, d.z / r.sigma[2], d.y / r.sigma[1], r.start, r.sigma0_px);
    }
}
