//! Issue 8: resection, projection and rectification (BRIEF section 8), and the synthetic field
//! campaign in `data/field/`.

use std::path::Path;

use nalgebra::Vector3;
use surfbreak::photogrammetry::collinearity::wrap_angle;
use surfbreak::photogrammetry::field_campaign::{
    self, CameraOption, CampaignSpec, PointKind, SplitMix64,
};
use surfbreak::photogrammetry::rectify::Orthogonal;
use surfbreak::photogrammetry::resect::POOR_CONDITION;
use surfbreak::photogrammetry::{
    Camera, ControlPoint, Pose, ResectParams, RobustLoss, Surface, pnp, rectify_point, resect,
};

use crate::util;

/// A synthetic scene: camera, true pose and control points (noise-free pixels).
struct Scene {
    camera: Camera,
    pose: Pose,
    world: Vec<[f64; 3]>,
}

impl Scene {
    /// Good geometry: a 2000 x 1500 px camera with f = 1400 px, points spread in depth
    /// (25-70 m) and over the whole frame.
    fn good(n: usize, rng: &mut SplitMix64) -> Self {
        let camera = Camera::new(2000.0, 1500.0, 1400.0);
        let pose = Pose::from_degrees([10.0, 20.0, 15.0], -70.0, 3.0, 172.0);
        let mut world = Vec::new();
        while world.len() < n {
            let u = rng.range(80.0, 1920.0);
            let v = rng.range(80.0, 1420.0);
            let depth = rng.range(25.0, 70.0);
            world.push(unproject(&camera, &pose, [u, v], depth));
        }
        Self {
            camera,
            pose,
            world,
        }
    }

    /// The study's narrow-band geometry: the 200 mm camera on the tripod looking south over
    /// the break, control points on the beach-and-dune band 480-1120 m away.
    fn narrow_band(n: usize, rng: &mut SplitMix64) -> Self {
        let camera = field_campaign::study_camera();
        let c = Vector3::new(2000.0, 5000.0, 2.5);
        let pose = Pose::looking_at(c, Vector3::new(2007.0, 4580.0, 2.0)).unwrap();
        let mut world = Vec::new();
        while world.len() < n {
            let a = rng.uniform();
            let range = 480.0 + 640.0 * a;
            let b = (182.0 - 2.0 * a + rng.range(-0.8, 0.8)).to_radians();
            let land = rng.range(0.0, 40.0);
            let z = 0.3
                + 0.06 * land
                + if land > 25.0 {
                    0.22 * (land - 25.0)
                } else {
                    0.0
                };
            let p = [c.x + range * b.sin() - land, c.y + range * b.cos(), z];
            let px = pixel(&camera, &pose, &p);
            // 20 px inside the frame, so that pixel noise cannot push a point out of it.
            if px.is_some_and(|q| {
                q[0] > 20.0
                    && q[0] < camera.width_px - 20.0
                    && q[1] > 20.0
                    && q[1] < camera.height_px - 20.0
            }) {
                world.push(p);
            }
        }
        Self {
            camera,
            pose,
            world,
        }
    }

    /// Control points with Gaussian pixel noise.
    fn observe(&self, sigma_px: f64, rng: &mut SplitMix64) -> Vec<ControlPoint> {
        self.world
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let p = pixel(&self.camera, &self.pose, w).unwrap();
                ControlPoint {
                    id: format!("P{i}"),
                    pixel: [
                        p[0] + sigma_px * rng.normal(),
                        p[1] + sigma_px * rng.normal(),
                    ],
                    world_m: *w,
                }
            })
            .collect()
    }
}

fn pixel(camera: &Camera, pose: &Pose, w: &[f64; 3]) -> Option<[f64; 2]> {
    pose.project(&Vector3::from(*w), camera.focal_px)
        .map(|xy| camera.ideal_to_pixel(xy))
}

fn unproject(camera: &Camera, pose: &Pose, px: [f64; 2], depth: f64) -> [f64; 3] {
    let xy = camera.pixel_to_ideal(px[0], px[1]).unwrap();
    let d = pose.ray_direction(xy, camera.focal_px);
    let view = pose.view_direction();
    let p = pose.position_m + d * (depth / d.dot(&view));
    [p.x, p.y, p.z]
}

fn centre_error(a: &Pose, b: &Pose) -> f64 {
    (a.position_m - b.position_m).norm()
}

#[test]
fn resection_recovers_noise_free_pose_exactly() {
    let mut rng = SplitMix64::new(1);
    for scene in [Scene::good(8, &mut rng), Scene::narrow_band(12, &mut rng)] {
        let gcps = scene.observe(0.0, &mut rng);
        let r = resect(&scene.camera, &gcps, &ResectParams::default()).unwrap();
        // Noise-free data: the least-squares optimum is the truth to rounding; 1e-6 m is far
        // above double-precision rounding at these ranges yet far below any real error.
        assert!(centre_error(&r.pose, &scene.pose) < 1e-6, "{:?}", r.pose);
        assert!((r.pose.rotation() - scene.pose.rotation()).norm() < 1e-9);
        assert!(r.rms_px < 1e-6);
    }
}

#[test]
fn orientation_only_with_three_points() {
    let mut rng = SplitMix64::new(2);
    let scene = Scene::good(3, &mut rng);
    let gcps = scene.observe(0.0, &mut rng);
    let c = scene.pose.position_m;
    let params = ResectParams {
        fixed_position_m: Some([c.x, c.y, c.z]),
        ..Default::default()
    };
    let r = resect(&scene.camera, &gcps, &params).unwrap();
    assert!((r.pose.rotation() - scene.pose.rotation()).norm() < 1e-10);
    assert!(r.fixed_position);
    assert!(r.warnings.iter().any(|w| w.starts_with("too_few_points")));
}

/// Camera-centre error of the resection and of EPnP (the standard PnP solution), over
/// `trials` noisy realisations of one configuration: root-mean-square values, m.
fn compare_with_epnp(good: bool, n: usize, sigma: f64, trials: usize, seed: u64) -> (f64, f64) {
    let mut rng = SplitMix64::new(seed);
    let (mut e_ours, mut e_pnp) = (0.0, 0.0);
    for _ in 0..trials {
        let scene = if good {
            Scene::good(n, &mut rng)
        } else {
            Scene::narrow_band(n, &mut rng)
        };
        let gcps = scene.observe(sigma, &mut rng);
        let r = resect(&scene.camera, &gcps, &ResectParams::default()).unwrap();
        let world: Vec<Vector3<f64>> = gcps.iter().map(|g| Vector3::from(g.world_m)).collect();
        let image: Vec<[f64; 2]> = gcps
            .iter()
            .map(|g| scene.camera.pixel_to_ideal(g.pixel[0], g.pixel[1]).unwrap())
            .collect();
        let p = pnp::epnp(&world, &image, scene.camera.focal_px).unwrap();
        e_ours += centre_error(&r.pose, &scene.pose).powi(2);
        e_pnp += centre_error(&p, &scene.pose).powi(2);
    }
    (
        (e_ours / trials as f64).sqrt(),
        (e_pnp / trials as f64).sqrt(),
    )
}

#[test]
fn camera_centre_no_worse_than_epnp() {
    // Pixel noise 0.5-2 px, 6-40 control points, good and the study's poor geometry. The
    // resection is the maximum-likelihood estimate under Gaussian noise, EPnP an algebraic one:
    // on the same data the resection's rms centre error must not exceed EPnP's. The 2 %
    // allowance covers the sampling noise of a near-tie (both estimates are computed from the
    // same noisy points, so their errors are strongly correlated).
    for &(good, n, sigma) in &[
        (true, 6, 0.5),
        (true, 12, 2.0),
        (true, 40, 1.0),
        (false, 6, 1.0),
        (false, 15, 0.5),
        (false, 40, 2.0),
    ] {
        let (ours, epnp) = compare_with_epnp(good, n, sigma, 25, 100 + n as u64);
        eprintln!("good={good} n={n} sigma={sigma}: resection {ours:.4} m, EPnP {epnp:.4} m");
        assert!(
            ours <= 1.02 * epnp,
            "good={good} n={n} sigma={sigma}: resection {ours} m vs EPnP {epnp} m"
        );
    }
}

/// Monte Carlo scatter of the six parameters against the mean reported sigma.
fn monte_carlo_ratio(good: bool, n: usize, sigma: f64, trials: usize) -> [f64; 6] {
    let mut rng = SplitMix64::new(7 + n as u64);
    let scene = if good {
        Scene::good(n, &mut rng)
    } else {
        Scene::narrow_band(n, &mut rng)
    };
    let truth = scene.pose.to_params();
    let mut sq = [0.0; 6];
    let mut reported = [0.0; 6];
    for _ in 0..trials {
        let gcps = scene.observe(sigma, &mut rng);
        let r = resect(&scene.camera, &gcps, &ResectParams::default()).unwrap();
        let p = r.pose.to_params();
        for k in 0..6 {
            let d = if k < 3 {
                p[k] - truth[k]
            } else {
                wrap_angle(p[k] - truth[k])
            };
            sq[k] += d * d;
            reported[k] += r.sigma[k];
        }
    }
    std::array::from_fn(|k| (sq[k] / trials as f64).sqrt() / (reported[k] / trials as f64))
}

#[test]
fn reported_sigma_matches_monte_carlo() {
    // 200 trials: the sampling error of an rms scatter is about 1/sqrt(2 * 200) = 5 %, well
    // inside the factor 1.5 required.
    for &(good, n, sigma) in &[(true, 10, 1.0), (false, 15, 1.0)] {
        let ratio = monte_carlo_ratio(good, n, sigma, 200);
        eprintln!("good={good}: scatter / reported sigma = {ratio:.3?}");
        for (k, r) in ratio.iter().enumerate() {
            assert!(
                (1.0 / 1.5..=1.5).contains(r),
                "good={good} parameter {k}: Monte Carlo / reported = {r}"
            );
        }
    }
}

#[test]
#[ignore = "slow: 2000-trial Monte Carlo; cargo test --release -- --ignored"]
fn reported_sigma_matches_monte_carlo_large() {
    for &(good, n, sigma) in &[
        (true, 6, 2.0),
        (true, 40, 0.5),
        (false, 9, 2.0),
        (false, 40, 1.0),
    ] {
        let ratio = monte_carlo_ratio(good, n, sigma, 2000);
        eprintln!("good={good} n={n} sigma={sigma}: {ratio:.3?}");
        for r in ratio {
            assert!((1.0 / 1.5..=1.5).contains(&r), "{ratio:?}");
        }
    }
}

#[test]
fn robust_loss_resists_a_misidentified_point() {
    let mut rng = SplitMix64::new(11);
    let scene = Scene::good(15, &mut rng);
    let mut gcps = scene.observe(0.5, &mut rng);
    gcps[3].pixel[0] += 60.0; // a control point clicked 60 px off
    let plain = resect(&scene.camera, &gcps, &ResectParams::default()).unwrap();
    let huber = resect(
        &scene.camera,
        &gcps,
        &ResectParams {
            robust: RobustLoss::Huber,
            ..Default::default()
        },
    )
    .unwrap();
    let (ep, eh) = (
        centre_error(&plain.pose, &scene.pose),
        centre_error(&huber.pose, &scene.pose),
    );
    assert!(eh < 0.3 * ep, "huber {eh} m vs plain {ep} m");
    assert!(huber.weights[3] < 0.1);
    assert!(huber.warnings.iter().any(|w| w.starts_with("outliers")));
}

#[test]
fn lens_distortion_round_trip() {
    let mut camera = Camera::new(2000.0, 1500.0, 1400.0);
    camera.k1 = -0.08;
    camera.k2 = 0.01;
    let pose = Pose::from_degrees([0.0, 0.0, 10.0], -75.0, 2.0, 178.0);
    for px in [[100.0, 1300.0], [1000.0, 750.0], [1900.0, 1400.0]] {
        let xy = camera.pixel_to_ideal(px[0], px[1]).unwrap();
        let d = pose.ray_direction(xy, camera.focal_px);
        let t = (0.0 - 10.0) / d.z;
        let w = pose.position_m + d * t;
        let back = camera.ideal_to_pixel(pose.project(&w, camera.focal_px).unwrap());
        assert!((back[0] - px[0]).abs() < 1e-7 && (back[1] - px[1]).abs() < 1e-7);
        let r = rectify_point(&camera, &pose, None, px, 1.0, &Surface::Plane { z_m: 0.0 }).unwrap();
        assert!((Vector3::from(r.world_m) - w).norm() < 1e-6);
    }
}

// ---------------------------------------------------------------------------------------------
// Command line.

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn gcp_csv(gcps: &[ControlPoint]) -> String {
    let mut s = String::from("id,u_px,v_px,x_m,y_m,z_m\n");
    for g in gcps {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            g.id, g.pixel[0], g.pixel[1], g.world_m[0], g.world_m[1], g.world_m[2]
        ));
    }
    s
}

const GOOD_CAMERA: &str = "width_px = 2000\nheight_px = 1500\nfocal_px = 1400.0\n";

#[test]
fn cli_resect_project_rectify_round_trip() {
    let dir = util::temp_dir("photo-roundtrip");
    let mut rng = SplitMix64::new(21);
    let scene = Scene::good(10, &mut rng);
    let cam = write(&dir, "camera.toml", GOOD_CAMERA);
    let gcp = write(&dir, "gcp.csv", &gcp_csv(&scene.observe(0.0, &mut rng)));
    let pose = dir.join("pose.json").display().to_string();
    let o = util::run(&[
        "resect", "--gcp", &gcp, "--camera", &cam, "--out", &pose, "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    for k in [
        "x_m",
        "y_m",
        "z_m",
        "omega_deg",
        "phi_deg",
        "kappa_deg",
        "rms_px",
        "condition_number",
    ] {
        assert!(j[k].is_number(), "{k}: {j}");
    }
    assert!(j["sigma"]["x_m"].is_number() && j["warnings"].is_array());
    assert!((j["x_m"].as_f64().unwrap() - 10.0).abs() < 1e-6);

    // World points on the plane z = 1.5 and on a vertical surface through an orthogonal.
    let mut pts = String::from("id,x_m,y_m,z_m\n");
    let mut truth = Vec::new();
    for i in 0..6 {
        let w = unproject(
            &scene.camera,
            &scene.pose,
            [300.0 + 250.0 * i as f64, 900.0],
            40.0,
        );
        let w = [w[0], w[1], 1.5];
        pts.push_str(&format!("p{i},{},{},{}\n", w[0], w[1], w[2]));
        truth.push(w);
    }
    let pts = write(&dir, "world.csv", &pts);
    let o = util::run(&[
        "project", "--pose", &pose, "--camera", &cam, "--points", &pts,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let proj = util::stdout(&o);
    let mut img = String::from("id,u_px,v_px\n");
    for line in proj.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[6], "1", "{line}");
        img.push_str(&format!("{},{},{}\n", f[0], f[4], f[5]));
    }
    let img = write(&dir, "image.csv", &img);
    let out = dir.join("rect.csv");
    let o = util::run(&[
        "rectify",
        "--pose",
        &pose,
        "--camera",
        &cam,
        "--points",
        &img,
        "--plane-z",
        "1.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    for (line, w) in text.lines().skip(1).zip(&truth) {
        let f: Vec<f64> = line
            .split(',')
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        let e = ((f[0] - w[0]).powi(2) + (f[1] - w[1]).powi(2) + (f[2] - w[2]).powi(2)).sqrt();
        // Noise-free round trip: 1e-6 m (the tolerance).
        assert!(e < 1e-6, "{line}: {e}");
    }

    // Orthogonal: a polyline crossing the view twice; the nearer crossing must be chosen.
    let c = scene.pose.position_m;
    let view = scene.pose.view_direction();
    let side = Vector3::new(-view.y, view.x, 0.0).normalize();
    let h = Vector3::new(view.x, view.y, 0.0).normalize();
    let near = c + h * 30.0;
    let far = c + h * 60.0;
    let ortho = format!(
        "s_m,x_m,y_m,depth_m\n0,{},{},1\n100,{},{},1\n200,{},{},1\n",
        (near - side * 50.0).x,
        (near - side * 50.0).y,
        (near + side * 50.0).x,
        (near + side * 50.0).y,
        (far - side * 50.0).x,
        (far - side * 50.0).y,
    );
    let ortho = write(&dir, "ortho.csv", &ortho);
    let o = Orthogonal::read(Path::new(&ortho)).unwrap();
    let mut img = String::from("id,u_px,v_px\n");
    let mut truth = Vec::new();
    for i in 0..5 {
        let s = 30.0 + 10.0 * i as f64;
        let p = o.point_at(s);
        let w = Vector3::new(p[0], p[1], 0.5 + 0.3 * i as f64);
        let px = pixel(&scene.camera, &scene.pose, &[w.x, w.y, w.z]).unwrap();
        img.push_str(&format!("q{i},{},{}\n", px[0], px[1]));
        truth.push((w, s));
    }
    let img = write(&dir, "image2.csv", &img);
    let o = util::run(&[
        "rectify",
        "--pose",
        &pose,
        "--camera",
        &cam,
        "--points",
        &img,
        "--orthogonal",
        &ortho,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let text = util::stdout(&o);
    assert!(text.starts_with("id,x_m,y_m,z_m,s_m,"), "{text}");
    for (line, (w, s)) in text.lines().skip(1).zip(&truth) {
        let f: Vec<f64> = line
            .split(',')
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        let e = (Vector3::new(f[0], f[1], f[2]) - w).norm();
        assert!(e < 1e-6 && (f[3] - s).abs() < 1e-6, "{line}: {e}");
        assert!(f[4] > 0.0 && f[6] > 0.0, "uncertainty columns: {line}");
    }
}

#[test]
fn cli_bad_input_exits_2() {
    let dir = util::temp_dir("photo-bad");
    let mut rng = SplitMix64::new(31);
    let scene = Scene::good(8, &mut rng);
    let gcps = scene.observe(0.5, &mut rng);
    let cam = write(&dir, "camera.toml", GOOD_CAMERA);
    let run = |gcp: &str, cam: &str, extra: &[&str]| {
        let mut a = vec!["resect", "--gcp", gcp, "--camera", cam, "--json"];
        a.extend_from_slice(extra);
        util::run(&a)
    };
    let check = |o: std::process::Output, what: &str, needle: &str| {
        assert_eq!(o.status.code(), Some(2), "{what}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains(needle),
            "{what}: {}",
            util::stderr(&o)
        );
        assert!(o.stdout.is_empty(), "{what}: stdout not empty");
    };
    let five = write(&dir, "five.csv", &gcp_csv(&gcps[..5]));
    check(run(&five, &cam, &[]), "5 points", "at least 6");
    let two = write(&dir, "two.csv", &gcp_csv(&gcps[..2]));
    let c = scene.pose.position_m;
    let fix = format!("{},{},{}", c.x, c.y, c.z);
    check(
        run(&two, &cam, &["--fix-position", &fix]),
        "2 points fixed",
        "at least 3",
    );
    let mut dup = gcps.clone();
    dup[5].id = dup[2].id.clone();
    let dup = write(&dir, "dup.csv", &gcp_csv(&dup));
    check(run(&dup, &cam, &[]), "duplicate", "duplicate");
    let mut outside = gcps.clone();
    outside[1].pixel = [2100.0, 40.0];
    let outside = write(&dir, "outside.csv", &gcp_csv(&outside));
    check(run(&outside, &cam, &[]), "outside", "outside");
    // A control point behind the camera (mirrored through the camera centre).
    let mut behind = gcps.clone();
    let w = Vector3::from(behind[4].world_m);
    let m = c * 2.0 - w;
    behind[4].world_m = [m.x, m.y, m.z];
    let behind = write(&dir, "behind.csv", &gcp_csv(&behind));
    check(run(&behind, &cam, &[]), "behind", "behind the camera");
    let guess_cam = write(
        &dir,
        "guess.toml",
        &format!(
            "{GOOD_CAMERA}[guess]\nposition_m = [{}, {}, {}]\nlook_at_m = [{}, {}, {}]\n",
            c.x,
            c.y,
            c.z,
            c.x + scene.pose.view_direction().x,
            c.y + scene.pose.view_direction().y,
            c.z + scene.pose.view_direction().z
        ),
    );
    check(
        run(&behind, &guess_cam, &[]),
        "behind (guess)",
        "behind the camera",
    );
    let ok = write(&dir, "ok.csv", &gcp_csv(&gcps));
    let bad_cam = write(
        &dir,
        "bad1.toml",
        "width_px = 2000\nheight_px = 1500\nfocal_px = 1400\nk3 = 0.1\n",
    );
    check(run(&ok, &bad_cam, &[]), "unknown key", "k3");
    let bad_cam = write(
        &dir,
        "bad2.toml",
        "width_px = 2000\nheight_px = \"tall\"\nfocal_px = 1400\n",
    );
    check(run(&ok, &bad_cam, &[]), "wrong type", "height_px");
    let bad_cam = write(
        &dir,
        "bad3.toml",
        "width_px = 2000\nheight_px = 1500\nfocal_mm = 50\n",
    );
    check(run(&ok, &bad_cam, &[]), "missing pitch", "pixel_pitch_mm");
    // A good run still works with the same files.
    let o = run(&ok, &cam, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    // Rectify: an image point outside the frame.
    let pose = write(&dir, "pose.json", &util::stdout(&o));
    let img = write(&dir, "img.csv", "id,u_px,v_px\na,100,100\nb,-5,100\n");
    let o = util::run(&[
        "rectify",
        "--pose",
        &pose,
        "--camera",
        &cam,
        "--points",
        &img,
        "--plane-z",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", util::stderr(&o));
    assert!(util::stderr(&o).contains("line 3") && util::stderr(&o).contains("outside"));
}

#[test]
fn cli_flags_the_narrow_band_as_poorly_conditioned() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/field");
    let cam = root.join("camera.toml");
    let gcp = root.join("frames/w01a_gcp.csv");
    let o = util::run(&[
        "resect",
        "--gcp",
        gcp.to_str().unwrap(),
        "--camera",
        cam.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    let warnings: Vec<&str> = j["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    let poor = warnings
        .iter()
        .find(|w| w.starts_with("poorly_conditioned"))
        .unwrap_or_else(|| panic!("{warnings:?}"));
    assert!(poor.contains("weakest direction"), "{poor}");
    assert!(
        warnings.iter().any(|w| w.starts_with("clustered")),
        "{warnings:?}"
    );
    let wd = &j["weakest_direction"];
    assert!(wd["description"].as_str().unwrap().len() > 10);
    assert_eq!(wd["vector"].as_array().unwrap().len(), 6);
    assert!(j["condition_number"].as_f64().unwrap() > POOR_CONDITION);

    // Good geometry: no such warning.
    let dir = util::temp_dir("photo-good");
    let mut rng = SplitMix64::new(41);
    let scene = Scene::good(12, &mut rng);
    let camf = write(&dir, "camera.toml", GOOD_CAMERA);
    let gcpf = write(&dir, "gcp.csv", &gcp_csv(&scene.observe(1.0, &mut rng)));
    let o = util::run(&["resect", "--gcp", &gcpf, "--camera", &camf, "--json"]);
    let j = util::json(&o);
    assert!(
        j["warnings"].as_array().unwrap().is_empty(),
        "{}",
        j["warnings"]
    );
    assert!(j["condition_number"].as_f64().unwrap() < POOR_CONDITION);
}

// ---------------------------------------------------------------------------------------------
// The synthetic field campaign.

#[test]
fn field_campaign_files_are_the_generator_output() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/field");
    let campaign = field_campaign::generate(&CampaignSpec::default());
    let files = field_campaign::campaign_files(&campaign);
    for (name, text) in &files {
        let committed = std::fs::read_to_string(root.join(name))
            .unwrap_or_else(|e| panic!("data/field/{name}: {e}"));
        assert_eq!(
            &committed, text,
            "data/field/{name} differs from the generator"
        );
    }
    assert_eq!(campaign.survey.len(), 47);
    assert_eq!(campaign.frames.len(), 24);
    for f in &campaign.frames {
        assert!(
            (9..=15).contains(&f.gcps.len()),
            "{}: {} GCPs",
            f.name,
            f.gcps.len()
        );
    }
    // Generating barrels match the study's table: l = 6a, w = 2.177 b.
    for (w, t) in campaign.waves.iter().zip(field_campaign::FIELD_TABLE) {
        let b = w.barrel.unwrap();
        assert!(
            (b.length_m() - t.length_m).abs() < 1e-12 && (b.width_m() - t.width_m).abs() < 1e-12
        );
        assert!((w.height_m - t.height_m).abs() < 1e-12);
        assert!((360.0..=440.0).contains(&w.break_s_m));
    }
    // The barrel loop closes at its crossing point and spans l along the axis.
    let b = campaign.waves[0].barrel.unwrap();
    let m = 2f64.sqrt();
    let (p, q, r) = (b.point(-m), b.point(m), b.point(0.0));
    assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
    assert!(((p[0] - r[0]).hypot(p[1] - r[1]) - b.length_m()).abs() < 1e-12);
}

/// Two CSV texts with the same cells, numbers equal to within 2 units of their last printed
/// digit (the least-squares solutions converge to about 1e-6 of the weakest direction's
/// sigma, so a printed digit can flip between platforms; the generator's own files, which
/// involve no iteration, are compared exactly).
fn same_csv(a: &str, b: &str, name: &str) {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    assert_eq!(la.len(), lb.len(), "{name}: line count");
    for (x, y) in la.iter().zip(&lb) {
        let (fx, fy): (Vec<&str>, Vec<&str>) = (x.split(',').collect(), y.split(',').collect());
        assert_eq!(fx.len(), fy.len(), "{name}: {x} vs {y}");
        for (u, v) in fx.iter().zip(&fy) {
            match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(p), Ok(q)) => {
                    let digits = u.split(['e', 'E']).next().unwrap_or("");
                    let dec = digits.split('.').nth(1).map_or(0, |d| d.len()) as i32;
                    let exp = u
                        .split(['e', 'E'])
                        .nth(1)
                        .and_then(|e| e.parse::<i32>().ok())
                        .unwrap_or(0);
                    let tol = 2.0 * 10f64.powi(exp - dec);
                    assert!((p - q).abs() <= tol, "{name}: {x} vs {y}");
                }
                _ => assert_eq!(u, v, "{name}: {x} vs {y}"),
            }
        }
    }
}

#[test]
fn field_campaign_rectifies_back_within_reported_uncertainty() {
    let campaign = field_campaign::generate(&CampaignSpec::default());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/field");
    let mut summaries = Vec::new();
    for option in CameraOption::ALL {
        let rect = field_campaign::rectify_campaign(&campaign, option).unwrap();
        // The committed rectified files are this computation's output.
        for (name, text) in field_campaign::rectification_files(&rect) {
            let committed = std::fs::read_to_string(root.join(&name)).unwrap();
            same_csv(&committed, &text, &name);
        }
        // The rectified points reproduce the generating points within the reported
        // uncertainty: the rms of the errors in units of their reported sigma (s and z) is
        // within a factor 1.5 of 1, and no point is off by more than 4 sigma. (A per-point
        // 3-sigma test would not be fair: the points of one frame share that frame's pose
        // error, so the 24 frames give only 24 nearly independent draws, and sigma0 itself
        // is estimated from 9-15 points.)
        let mut sum = 0.0;
        for p in &rect.points {
            let es = (p.s_m - p.truth[0]) / p.sigma_s_m;
            let ez = (p.z_m - p.truth[1]) / p.sigma_z_m;
            sum += es * es + ez * ez;
            assert!(
                es.abs() <= 4.0 && ez.abs() <= 4.0,
                "{}: {} normalised error ({es:.2}, {ez:.2})",
                option.name(),
                p.id
            );
        }
        let rms = (sum / (2 * rect.points.len()) as f64).sqrt();
        eprintln!("{}: rms normalised error {rms:.3}", option.name());
        assert!(
            (1.0 / 1.5..=1.5).contains(&rms),
            "{}: rms normalised error {rms}",
            option.name()
        );
        // Wave heights within 3 sigma of the generating heights.
        for w in &rect.waves {
            let t = campaign.waves[w.wave - 1].height_m;
            assert!(
                (w.height_m - t).abs() <= 3.0 * w.sigma_height_m,
                "wave {}: {} vs {t}",
                w.wave,
                w.height_m
            );
            assert_eq!(w.barrel.is_empty(), w.wave > 9);
            assert!(w.barrel.iter().all(|p| p.kind == PointKind::Barrel));
        }
        summaries.push(field_campaign::summarise(&campaign, &rect));
    }
    let committed = std::fs::read_to_string(root.join("rectified/summary.csv")).unwrap();
    same_csv(
        &committed,
        &field_campaign::summary_csv(&summaries),
        "summary.csv",
    );
    // The options differ as in the study: free resection scatters the camera centre by metres
    // or more; the two fixed options do not scatter at all.
    let free = &summaries[0];
    assert!(free.centre_scatter_m.1 > 1.0, "{free:?}");
    assert!(summaries[1].centre_scatter_m.1 < 1e-9 && summaries[2].centre_scatter_m.1 < 1e-9);
    assert!(free.max_condition_number > POOR_CONDITION);
}

#[test]
fn barrel_table_takes_the_fit_as_an_argument() {
    // The cubic fit comes from the `barrel` module; here a stand-in that measures l and w
    // from the generating parameters checks the plumbing (wave order, heights, ratios).
    let campaign = field_campaign::generate(&CampaignSpec::default());
    let rect = field_campaign::rectify_campaign(&campaign, CameraOption::FixedEstimate).unwrap();
    let mut k = 0;
    let rows = field_campaign::barrel_table(&rect, |pts: &[[f64; 2]]| {
        assert_eq!(pts.len(), CampaignSpec::default().barrel_points);
        let t = field_campaign::FIELD_TABLE[k];
        k += 1;
        Ok::<_, String>(field_campaign::BarrelMeasure {
            length_m: t.length_m,
            width_m: t.width_m,
            theta_deg: t.theta_deg,
            sigma: Some([0.05, 0.03, 2.0]),
        })
    })
    .unwrap();
    assert_eq!(rows.len(), 9);
    let csv = field_campaign::barrel_table_csv(&rows);
    let line1: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(line1[0], "1");
    // l/w of wave 1 from the table: 1.74 / 0.58 = 3.0 (the study printed 2.98 from unrounded
    // values).
    assert!(
        (line1[9].parse::<f64>().unwrap() - 3.0).abs() < 1e-3,
        "{csv}"
    );
    let e = field_campaign::barrel_table(&rect, |_: &[[f64; 2]]| {
        Err::<field_campaign::BarrelMeasure, _>("no loop")
    });
    assert!(e.unwrap_err().to_string().contains("wave 1"));
}

#[test]
fn guess_and_fixed_position_with_sigma() {
    let mut rng = SplitMix64::new(51);
    let scene = Scene::narrow_band(12, &mut rng);
    let gcps = scene.observe(1.0, &mut rng);
    // A rough guess (10 m off, looking at the middle of the band) converges to the same
    // optimum as the solver's own start.
    let c = scene.pose.position_m;
    let guess = surfbreak::photogrammetry::PoseGuess {
        position_m: [c.x + 8.0, c.y - 6.0, c.z + 3.0],
        look_at_m: [c.x, c.y - 800.0, 2.0],
    };
    let own = resect(&scene.camera, &gcps, &ResectParams::default()).unwrap();
    let guessed = resect(
        &scene.camera,
        &gcps,
        &ResectParams {
            guess: Some(guess),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(guessed.start, "guess");
    assert!(
        centre_error(&own.pose, &guessed.pose) < 1e-4,
        "{:?} {:?}",
        own.pose,
        guessed.pose
    );

    // CLI: fixed position with a stated uncertainty; it is reported as the position's sigma
    // and widens the orientation's.
    let dir = util::temp_dir("photo-fixed");
    let cam = write(
        &dir,
        "camera.toml",
        &format!(
            "width_px = {}\nheight_px = {}\nfocal_px = {}\n",
            scene.camera.width_px, scene.camera.height_px, scene.camera.focal_px
        ),
    );
    let gcp = write(&dir, "gcp.csv", &gcp_csv(&gcps));
    let fix = format!("{},{},{}", c.x, c.y, c.z);
    let o = util::run(&[
        "resect",
        "--gcp",
        &gcp,
        "--camera",
        &cam,
        "--fix-position",
        &fix,
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let exact = util::json(&o);
    assert_eq!(exact["sigma"]["x_m"].as_f64().unwrap(), 0.0);
    let o = util::run(&[
        "resect",
        "--gcp",
        &gcp,
        "--camera",
        &cam,
        "--fix-position",
        &fix,
        "--position-sigma",
        "2",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert!((j["sigma"]["y_m"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!(
        j["sigma"]["phi_deg"].as_f64().unwrap() > 2.0 * exact["sigma"]["phi_deg"].as_f64().unwrap()
    );
    assert_eq!(j["fixed_position"], true);
}
