//! The synthetic field photo campaign of `data/field/` (BRIEF sections 7-8), its rectification
//! with the study's three camera options, and the field barrel table.
//!
//! The campaign is generated, not measured: a camera like the study's (35 mm film, 200 mm
//! lens, negatives scanned at 2400 dpi, principal point at the frame centre) on a 2 m tripod
//! standing 0.5 m above MHW, looking roughly south over the break; 47 surveyed control points
//! along a narrow beach-and-dune band beyond the break, 9-15 of them visible per frame; and
//! twelve breaking-wave sequences whose crest, trough and barrel points come from 3D barrels
//! (Longuet-Higgins' cubic, BRIEF eq. 27) placed in the vertical plane of the typical
//! orthogonal, with sizes from the study's field table (BRIEF section 7), projected through the
//! true camera (BRIEF eq. 29-30) and perturbed with Gaussian pixel noise. Everything comes from
//! [`generate`] with a fixed seed (SplitMix64 and Box-Muller), so `cargo run --example
//! make_field_campaign` rewrites `data/field/` bit for bit.
//!
//! Each sequence has two frames: `a`, the wave at breaking, with its crest and the trough in
//! front (the wave height H), and `b`, a moment later, with the barrel outline (waves 1-9) or
//! only the crest (waves 10-12 closed out without a measurable barrel).
//!
//! The study's three camera options ([`CameraOption`]): every frame resected freely; every
//! frame's orientation resected with the camera fixed at the mean of the free positions; and
//! with the camera fixed at an independently estimated position (the study's fallback).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Vector3;

use super::PhotogrammetryError;
use super::camera::Camera;
use super::collinearity::Pose;
use super::rectify::{Orthogonal, Surface, rectify_point};
use super::resect::{ControlPoint, ResectParams, Resection, resect};

pub use crate::rng::SplitMix64;

/// One row of the study's field barrel table (BRIEF section 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldBarrel {
    /// Wave number (1-9).
    pub wave: usize,
    /// Wave height at breaking, m.
    pub height_m: f64,
    /// Barrel width w, m.
    pub width_m: f64,
    /// Barrel length l, m.
    pub length_m: f64,
    /// Vortex angle, deg.
    pub theta_deg: f64,
}

/// The study's nine rectified field barrels at Whangamata (BRIEF section 7 table).
pub const FIELD_TABLE: [FieldBarrel; 9] = [
    FieldBarrel {
        wave: 1,
        height_m: 1.98,
        width_m: 0.58,
        length_m: 1.74,
        theta_deg: 46.0,
    },
    FieldBarrel {
        wave: 2,
        height_m: 1.50,
        width_m: 0.42,
        length_m: 1.71,
        theta_deg: 44.0,
    },
    FieldBarrel {
        wave: 3,
        height_m: 1.40,
        width_m: 0.58,
        length_m: 1.47,
        theta_deg: 55.0,
    },
    FieldBarrel {
        wave: 4,
        height_m: 1.81,
        width_m: 0.47,
        length_m: 1.58,
        theta_deg: 48.0,
    },
    FieldBarrel {
        wave: 5,
        height_m: 1.91,
        width_m: 0.52,
        length_m: 1.99,
        theta_deg: 43.0,
    },
    FieldBarrel {
        wave: 6,
        height_m: 1.63,
        width_m: 0.54,
        length_m: 1.90,
        theta_deg: 45.0,
    },
    FieldBarrel {
        wave: 7,
        height_m: 1.63,
        width_m: 0.53,
        length_m: 1.51,
        theta_deg: 51.0,
    },
    FieldBarrel {
        wave: 8,
        height_m: 1.76,
        width_m: 0.62,
        length_m: 2.32,
        theta_deg: 36.0,
    },
    FieldBarrel {
        wave: 9,
        height_m: 1.78,
        width_m: 0.30,
        length_m: 0.89,
        theta_deg: 58.0,
    },
];

/// Heights of the three synthetic sequences without a measurable barrel (waves 10-12), m.
pub const CLOSEOUT_HEIGHTS_M: [f64; 3] = [1.55, 1.86, 1.47];

/// Full width of the cubic's loop per unit b: `2 (4/3) sqrt(2/3)` (BRIEF section 7).
pub fn loop_width_factor() -> f64 {
    2.0 * (4.0 / 3.0) * (2.0f64 / 3.0).sqrt()
}

/// Settings of the synthetic campaign; [`Default`] is the committed `data/field/`.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSpec {
    /// PRNG seed.
    pub seed: u64,
    /// True camera centre (site grid, m): x east, y north, z up (MHW = 0).
    pub camera_position_m: [f64; 3],
    /// Standard deviation of the digitised control-point pixels, px.
    pub gcp_sigma_px: f64,
    /// Standard deviation of the digitised wave-feature pixels, px.
    pub point_sigma_px: f64,
    /// Error of the independently estimated camera position (x, y, z), m: the "fixed,
    /// estimated position" option uses the true position plus this.
    pub estimate_error_m: [f64; 3],
    /// Stated standard deviation of that estimate (x, y, z), m.
    pub estimate_sigma_m: [f64; 3],
    /// Points digitised along each barrel outline.
    pub barrel_points: usize,
}

impl Default for CampaignSpec {
    fn default() -> Self {
        Self {
            seed: 20050214,
            camera_position_m: [2000.0, 5000.0, 2.5],
            gcp_sigma_px: 1.5,
            point_sigma_px: 1.5,
            estimate_error_m: [1.8, -1.2, 0.4],
            estimate_sigma_m: [2.0, 2.0, 0.5],
            barrel_points: 24,
        }
    }
}

/// What a digitised wave point marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PointKind {
    /// The top of the crest.
    Crest,
    /// The trough in front of the wave.
    Trough,
    /// A point on the barrel's outline.
    Barrel,
}

impl PointKind {
    /// Name used in the CSV files.
    pub fn name(self) -> &'static str {
        match self {
            PointKind::Crest => "crest",
            PointKind::Trough => "trough",
            PointKind::Barrel => "barrel",
        }
    }
}

/// A digitised image point with the world point it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct ImagePoint {
    /// Identifier, e.g. `w03b_barrel07`.
    pub id: String,
    /// What it marks.
    pub kind: PointKind,
    /// Observed pixel (with noise).
    pub pixel: [f64; 2],
    /// The generating world point, m.
    pub truth_m: [f64; 3],
    /// Its distance along the orthogonal, m.
    pub truth_s_m: f64,
}

/// One photograph.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Name, e.g. `w03a`.
    pub name: String,
    /// Wave sequence (1-12).
    pub wave: usize,
    /// The true pose.
    pub true_pose: Pose,
    /// The control points digitised in this frame.
    pub gcps: Vec<ControlPoint>,
    /// The digitised wave points.
    pub points: Vec<ImagePoint>,
}

/// The generating wave of one sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveTruth {
    /// Sequence number (1-12).
    pub wave: usize,
    /// Distance along the orthogonal of the breaking crest, m.
    pub break_s_m: f64,
    /// Wave height, m.
    pub height_m: f64,
    /// Crest elevation, m.
    pub crest_z_m: f64,
    /// Trough elevation, m.
    pub trough_z_m: f64,
    /// The barrel, when there is one: (a, b, theta_deg, crossing-point s, crossing-point z).
    pub barrel: Option<BarrelTruth>,
}

/// A generating barrel: BRIEF eq. 27 rotated by theta and placed at its crossing point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrelTruth {
    /// The cubic's a, m (l = 6a).
    pub a_m: f64,
    /// The cubic's b, m (w = 2.177 b).
    pub b_m: f64,
    /// Acute angle of the loop's axis with the horizontal, deg.
    pub theta_deg: f64,
    /// Crossing point, along the orthogonal, m.
    pub x0_m: f64,
    /// Crossing point elevation, m.
    pub z0_m: f64,
}

impl BarrelTruth {
    /// The point of the loop at parameter mu in [-sqrt 2, sqrt 2], as (s, z). The axis runs
    /// from the rounded end (mu = 0, forward and down, where the jet lands) to the crossing
    /// point (mu = +-sqrt 2, up and seaward, where the lip leaves the crest), at theta below the
    /// horizontal going shoreward.
    pub fn point(&self, mu: f64) -> [f64; 2] {
        let xl = self.a_m * (3.0 * mu * mu - 1.0 / 3.0) - 17.0 * self.a_m / 3.0; // crossing at 0
        let yl = self.b_m * (-mu * mu * mu + 2.0 * mu);
        // Local axis e = direction from the crossing point to the rounded end's side: local
        // x increases toward the crossing point, so the rounded end is at negative local x.
        // World axis (rounded end -> crossing) = (-cos theta, +sin theta).
        let t = self.theta_deg.to_radians();
        let (ex, ez) = (-t.cos(), t.sin());
        let (nx, nz) = (-ez, ex);
        [self.x0_m + xl * ex + yl * nx, self.z0_m + xl * ez + yl * nz]
    }

    /// Loop length l = 6a, m.
    pub fn length_m(&self) -> f64 {
        6.0 * self.a_m
    }

    /// Loop width w = 2.177 b, m.
    pub fn width_m(&self) -> f64 {
        loop_width_factor() * self.b_m
    }
}

/// The whole synthetic campaign.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The settings it was made from.
    pub spec: CampaignSpec,
    /// The camera (interior orientation).
    pub camera: Camera,
    /// The 47 surveyed control points `(id, [x, y, z])`.
    pub survey: Vec<(String, [f64; 3])>,
    /// The typical orthogonal (with depth along it, m, positive down).
    pub orthogonal: Orthogonal,
    /// Depth along the orthogonal at its vertices, m.
    pub orthogonal_depth_m: Vec<f64>,
    /// The generating waves.
    pub waves: Vec<WaveTruth>,
    /// The photographs.
    pub frames: Vec<Frame>,
    /// The independently estimated camera position (the study's fallback), m.
    pub position_estimate_m: [f64; 3],
}

/// 35 mm frame 36 x 24 mm scanned at 2400 dpi: pixel pitch 25.4 / 2400 mm.
pub const PIXEL_PITCH_MM: f64 = 25.4 / 2400.0;
/// Focal length of the study's lens, mm.
pub const FOCAL_MM: f64 = 200.0;

/// The study's camera: 3402 x 2268 px (36 x 24 mm at 2400 dpi), f = 200 mm = 18897.6 px.
pub fn study_camera() -> Camera {
    let w = (36.0 / PIXEL_PITCH_MM).round();
    let h = (24.0 / PIXEL_PITCH_MM).round();
    Camera::new(w, h, FOCAL_MM / PIXEL_PITCH_MM)
}

/// Depth (m, positive down) of the study's typical profile at distance s (BRIEF section 3):
/// 8.5 m at the seaward end, 1:320 to s = 279 m, 1:22 to the break zone at s = 400 m, 1:77
/// beyond, continuing up the beach face (negative depth).
pub fn profile_depth_m(s: f64) -> f64 {
    let d1 = 8.5 - 279.0 / 320.0;
    if s <= 279.0 {
        8.5 - s / 320.0
    } else if s <= 400.0 {
        d1 - (s - 279.0) / 22.0
    } else {
        d1 - 121.0 / 22.0 - (s - 400.0) / 77.0
    }
}

fn make_orthogonal(camera_c: &Vector3<f64>) -> (Orthogonal, Vec<f64>) {
    // Heading (direction of travel, clockwise from north) turns from 255 to 268 deg; s = 400 m
    // lies 420 m from the camera at bearing 179 deg.
    let heading = |s: f64| (255.0 + 13.0 * s / 640.0_f64).to_radians();
    let ds = 10.0;
    let n = 65; // s = 0 ... 640 m
    let mut rel = vec![[0.0, 0.0]; n];
    for k in 1..n {
        let h = heading((k as f64 - 0.5) * ds);
        rel[k] = [rel[k - 1][0] + ds * h.sin(), rel[k - 1][1] + ds * h.cos()];
    }
    let b = 179.0f64.to_radians();
    let anchor = [camera_c.x + 420.0 * b.sin(), camera_c.y + 420.0 * b.cos()];
    let k400 = 40;
    let xy: Vec<[f64; 2]> = rel
        .iter()
        .map(|p| {
            [
                anchor[0] + p[0] - rel[k400][0],
                anchor[1] + p[1] - rel[k400][1],
            ]
        })
        .collect();
    let s: Vec<f64> = (0..n).map(|k| k as f64 * ds).collect();
    let depth = s.iter().map(|v| profile_depth_m(*v)).collect();
    (Orthogonal { s_m: s, xy_m: xy }, depth)
}

/// Generate the campaign (deterministic for a given spec).
pub fn generate(spec: &CampaignSpec) -> Campaign {
    let mut rng = SplitMix64::new(spec.seed);
    let camera = study_camera();
    let c = Vector3::from(spec.camera_position_m);
    let (orthogonal, orthogonal_depth_m) = make_orthogonal(&c);

    // 47 control points on the beach-and-dune band beyond the break: along-shore parameter
    // a in [0, 1] (range 480-1120 m, bearing 187.5-171.5 deg: the shore trends south-south-east
    // across the view), landward offset 0-35 m west, elevation from the wet beach (0.3 m) up
    // the dune face (to about 6 m).
    let mut survey = Vec::new();
    for i in 0..47 {
        let a = (i as f64 + rng.range(0.1, 0.9)) / 47.0;
        let range = 760.0 + 160.0 * a;
        let bearing = (187.0 - 15.0 * a).to_radians();
        let land = rng.range(0.0, 35.0);
        let z = 0.3
            + 0.06 * land
            + if land > 20.0 {
                0.25 * (land - 20.0)
            } else {
                0.0
            }
            + rng.range(-0.2, 0.2);
        let x = c.x + range * bearing.sin() - land;
        let y = c.y + range * bearing.cos();
        survey.push((format!("G{:02}", i + 1), [x, y, z]));
    }

    // Waves: 9 barrels from the field table, 3 close-outs.
    let mut waves = Vec::new();
    for wave in 1..=12 {
        let break_s_m = rng.range(360.0, 440.0);
        let height_m = if wave <= 9 {
            FIELD_TABLE[wave - 1].height_m
        } else {
            CLOSEOUT_HEIGHTS_M[wave - 10]
        };
        let crest_z_m = 0.65 * height_m;
        let trough_z_m = -0.35 * height_m;
        let barrel = (wave <= 9).then(|| {
            let t = FIELD_TABLE[wave - 1];
            BarrelTruth {
                a_m: t.length_m / 6.0,
                b_m: t.width_m / loop_width_factor(),
                theta_deg: t.theta_deg,
                x0_m: break_s_m + 0.5,
                z0_m: crest_z_m - 0.08 * height_m,
            }
        });
        waves.push(WaveTruth {
            wave,
            break_s_m,
            height_m,
            crest_z_m,
            trough_z_m,
            barrel,
        });
    }

    let world_at = |s: f64, z: f64| {
        let p = orthogonal.point_at(s);
        Vector3::new(p[0], p[1], z)
    };
    let mut frames = Vec::new();
    for w in &waves {
        for part in ["a", "b"] {
            // Aim a little above the wave so that the control-point band is in view; pan and
            // roll jitter as a hand-held follow of the wave would give.
            let target_s = w.break_s_m + rng.range(-8.0, 8.0);
            let mut target = world_at(target_s, 0.0);
            target.z += rng.range(1.4, 2.4); // tilt up about 0.2-0.3 deg
            let mut pose = Pose::looking_at(c, target).expect("camera and target differ");
            pose.kappa_rad += rng.range(-0.5, 0.5).to_radians();
            let pose = pose.canonical();
            // Control points in the frame (30 px margin); 9-15 of them visible.
            let mut cand: Vec<usize> = (0..survey.len())
                .filter(|&i| {
                    let xw = Vector3::from(survey[i].1);
                    pose.project(&xw, camera.focal_px).is_some_and(|xy| {
                        let px = camera.ideal_to_pixel(xy);
                        px[0] > 30.0
                            && px[0] < camera.width_px - 30.0
                            && px[1] > 30.0
                            && px[1] < camera.height_px - 30.0
                    })
                })
                .collect();
            let k = (9 + (rng.uniform() * 7.0) as usize).min(cand.len());
            // Partial Fisher-Yates shuffle: the first k are visible.
            for j in 0..k {
                let r = j + (rng.uniform() * (cand.len() - j) as f64) as usize;
                let last = cand.len() - 1;
                cand.swap(j, r.min(last));
            }
            let mut vis: Vec<usize> = cand[..k].to_vec();
            vis.sort_unstable();
            let gcps = vis
                .iter()
                .map(|&i| {
                    let xw = Vector3::from(survey[i].1);
                    let xy = pose.project(&xw, camera.focal_px).expect("in front");
                    let px = camera.ideal_to_pixel(xy);
                    ControlPoint {
                        id: survey[i].0.clone(),
                        pixel: [
                            px[0] + spec.gcp_sigma_px * rng.normal(),
                            px[1] + spec.gcp_sigma_px * rng.normal(),
                        ],
                        world_m: survey[i].1,
                    }
                })
                .collect();
            // Wave points.
            let mut pts: Vec<(String, PointKind, f64, f64)> = Vec::new();
            if part == "a" {
                pts.push(("crest".into(), PointKind::Crest, w.break_s_m, w.crest_z_m));
                pts.push((
                    "trough".into(),
                    PointKind::Trough,
                    w.break_s_m + 18.0,
                    w.trough_z_m,
                ));
            } else {
                pts.push((
                    "crest".into(),
                    PointKind::Crest,
                    w.break_s_m - 0.3,
                    w.crest_z_m,
                ));
                if let Some(b) = &w.barrel {
                    let n = spec.barrel_points;
                    let m = 2f64.sqrt();
                    for j in 0..n {
                        let mu = -m + 2.0 * m * (j as f64) / n as f64;
                        let p = b.point(mu);
                        pts.push((format!("barrel{j:02}"), PointKind::Barrel, p[0], p[1]));
                    }
                }
            }
            let name = format!("w{:02}{part}", w.wave);
            let points = pts
                .into_iter()
                .map(|(id, kind, s, z)| {
                    let xw = world_at(s, z);
                    let xy = pose.project(&xw, camera.focal_px).expect("wave in front");
                    let px = camera.ideal_to_pixel(xy);
                    ImagePoint {
                        id: format!("{name}_{id}"),
                        kind,
                        pixel: [
                            px[0] + spec.point_sigma_px * rng.normal(),
                            px[1] + spec.point_sigma_px * rng.normal(),
                        ],
                        truth_m: [xw.x, xw.y, xw.z],
                        truth_s_m: s,
                    }
                })
                .collect();
            frames.push(Frame {
                name,
                wave: w.wave,
                true_pose: pose,
                gcps,
                points,
            });
        }
    }
    let e = spec.estimate_error_m;
    let position_estimate_m = [c.x + e[0], c.y + e[1], c.z + e[2]];
    Campaign {
        spec: spec.clone(),
        camera,
        survey,
        orthogonal,
        orthogonal_depth_m,
        waves,
        frames,
        position_estimate_m,
    }
}

/// The study's three ways of fixing the camera (BRIEF section 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraOption {
    /// Every frame resected freely (position and orientation).
    Free,
    /// Position fixed at the mean of the free per-frame positions; orientation per frame.
    MeanPosition,
    /// Position fixed at the independently estimated position; orientation per frame.
    FixedEstimate,
}

impl CameraOption {
    /// All three, in the study's order.
    pub const ALL: [CameraOption; 3] = [
        CameraOption::Free,
        CameraOption::MeanPosition,
        CameraOption::FixedEstimate,
    ];

    /// Name used for directories and tables.
    pub fn name(self) -> &'static str {
        match self {
            CameraOption::Free => "free",
            CameraOption::MeanPosition => "mean_position",
            CameraOption::FixedEstimate => "fixed_estimate",
        }
    }
}

/// A rectified wave point.
#[derive(Debug, Clone, PartialEq)]
pub struct RectifiedPoint {
    /// Frame name.
    pub frame: String,
    /// Point id.
    pub id: String,
    /// What it marks.
    pub kind: PointKind,
    /// Distance along the orthogonal (x shoreward in the vertical plane), m.
    pub s_m: f64,
    /// Elevation, m.
    pub z_m: f64,
    /// Standard deviation of s, m.
    pub sigma_s_m: f64,
    /// Standard deviation of z, m.
    pub sigma_z_m: f64,
    /// The generating point (s, z), m.
    pub truth: [f64; 2],
}

/// One wave after rectification.
#[derive(Debug, Clone, PartialEq)]
pub struct RectifiedWave {
    /// Sequence number.
    pub wave: usize,
    /// Crest minus trough elevation (frame a), m.
    pub height_m: f64,
    /// Its standard deviation, m (crest and trough errors combined as independent).
    pub sigma_height_m: f64,
    /// The barrel outline in the vertical plane `(x shoreward = s, z)`, m (empty for a
    /// close-out).
    pub barrel: Vec<RectifiedPoint>,
}

/// The campaign rectified with one camera option.
#[derive(Debug, Clone)]
pub struct CampaignRectification {
    /// The camera option.
    pub option: CameraOption,
    /// Frame names (same order as the campaign's frames).
    pub frames: Vec<String>,
    /// The pose solved for each frame.
    pub poses: Vec<Resection>,
    /// Every rectified point.
    pub points: Vec<RectifiedPoint>,
    /// Per wave: height and barrel points.
    pub waves: Vec<RectifiedWave>,
}

/// Rectify the campaign with one camera option (wave points onto the vertical surface through
/// the orthogonal, with the pose covariance and `spec.point_sigma_px` propagated).
pub fn rectify_campaign(
    campaign: &Campaign,
    option: CameraOption,
) -> Result<CampaignRectification, PhotogrammetryError> {
    let cam = &campaign.camera;
    let free: Vec<Resection> = campaign
        .frames
        .iter()
        .map(|f| resect(cam, &f.gcps, &ResectParams::default()))
        .collect::<Result<_, _>>()?;
    let poses = match option {
        CameraOption::Free => free,
        CameraOption::MeanPosition | CameraOption::FixedEstimate => {
            let (pos, sig) = if option == CameraOption::MeanPosition {
                let n = free.len() as f64;
                let mean = free.iter().map(|r| r.pose.position_m).sum::<Vector3<f64>>() / n;
                // Standard error of the mean from the scatter of the free positions.
                let mut s = [0.0; 3];
                for r in &free {
                    for k in 0..3 {
                        s[k] += (r.pose.position_m[k] - mean[k]).powi(2);
                    }
                }
                let se = s.map(|v| (v / (n - 1.0)).sqrt() / n.sqrt());
                ([mean.x, mean.y, mean.z], se)
            } else {
                (campaign.position_estimate_m, campaign.spec.estimate_sigma_m)
            };
            let params = ResectParams {
                fixed_position_m: Some(pos),
                fixed_position_sigma_m: Some(sig),
                ..Default::default()
            };
            campaign
                .frames
                .iter()
                .map(|f| resect(cam, &f.gcps, &params))
                .collect::<Result<_, _>>()?
        }
    };
    let surface = Surface::Orthogonal(campaign.orthogonal.clone());
    let mut points = Vec::new();
    for (f, r) in campaign.frames.iter().zip(&poses) {
        for p in &f.points {
            let q = rectify_point(
                cam,
                &r.pose,
                Some(&r.covariance),
                p.pixel,
                campaign.spec.point_sigma_px,
                &surface,
            )?;
            let cov = q.covariance_m2;
            points.push(RectifiedPoint {
                frame: f.name.clone(),
                id: p.id.clone(),
                kind: p.kind,
                s_m: q.s_m.unwrap_or(f64::NAN),
                z_m: q.world_m[2],
                sigma_s_m: q.sigma_s_m.unwrap_or(f64::NAN),
                sigma_z_m: cov[(2, 2)].max(0.0).sqrt(),
                truth: [p.truth_s_m, p.truth_m[2]],
            });
        }
    }
    let mut waves = Vec::new();
    for w in &campaign.waves {
        let a = format!("w{:02}a", w.wave);
        let b = format!("w{:02}b", w.wave);
        let find = |frame: &str, kind: PointKind| {
            points
                .iter()
                .find(|p| p.frame == frame && p.kind == kind)
                .cloned()
        };
        let (Some(crest), Some(trough)) = (find(&a, PointKind::Crest), find(&a, PointKind::Trough))
        else {
            return Err(PhotogrammetryError::Failed(format!(
                "wave {}: no crest/trough",
                w.wave
            )));
        };
        let barrel: Vec<RectifiedPoint> = points
            .iter()
            .filter(|p| p.frame == b && p.kind == PointKind::Barrel)
            .cloned()
            .collect();
        waves.push(RectifiedWave {
            wave: w.wave,
            height_m: crest.z_m - trough.z_m,
            sigma_height_m: crest.sigma_z_m.hypot(trough.sigma_z_m),
            barrel,
        });
    }
    Ok(CampaignRectification {
        option,
        frames: campaign.frames.iter().map(|f| f.name.clone()).collect(),
        poses,
        points,
        waves,
    })
}

/// What the barrel table needs from a cubic fit (filled by `barrel::fit_barrel` when wired).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrelMeasure {
    /// Loop length l, m.
    pub length_m: f64,
    /// Loop width w, m.
    pub width_m: f64,
    /// Vortex angle, deg.
    pub theta_deg: f64,
    /// Standard deviations of (l, w, theta), when the fit gives them.
    pub sigma: Option<[f64; 3]>,
}

/// One row of the field barrel table.
#[derive(Debug, Clone, PartialEq)]
pub struct BarrelTableRow {
    /// Wave number.
    pub wave: usize,
    /// Wave height H, m, and its standard deviation.
    pub height_m: (f64, f64),
    /// The fitted barrel.
    pub barrel: BarrelMeasure,
}

/// Build the field barrel table from a rectification, fitting each wave's barrel points
/// `[x shoreward, z]` with `fit` (pass a closure around `barrel::fit_barrel`). Waves without
/// barrel points are skipped; a failed fit is reported with the wave number.
pub fn barrel_table<F, E>(
    rect: &CampaignRectification,
    mut fit: F,
) -> Result<Vec<BarrelTableRow>, PhotogrammetryError>
where
    F: FnMut(&[[f64; 2]]) -> Result<BarrelMeasure, E>,
    E: std::fmt::Display,
{
    let mut rows = Vec::new();
    for w in &rect.waves {
        if w.barrel.is_empty() {
            continue;
        }
        let pts: Vec<[f64; 2]> = w.barrel.iter().map(|p| [p.s_m, p.z_m]).collect();
        let barrel = fit(&pts).map_err(|e| {
            PhotogrammetryError::Failed(format!("wave {}: barrel fit failed: {e}", w.wave))
        })?;
        rows.push(BarrelTableRow {
            wave: w.wave,
            height_m: (w.height_m, w.sigma_height_m),
            barrel,
        });
    }
    Ok(rows)
}

/// The field barrel table with each wave's barrel fitted by Longuet-Higgins' cubic
/// ([`crate::barrel::fit_barrel`], BRIEF eq. 27, default robust fit), with the fit's standard
/// deviations of l, w and theta.
pub fn fit_barrel_table(
    rect: &CampaignRectification,
) -> Result<Vec<BarrelTableRow>, PhotogrammetryError> {
    let params = crate::barrel::BarrelFitParams::default();
    barrel_table(rect, |pts| {
        crate::barrel::fit_barrel(pts, &params).map(|f| BarrelMeasure {
            length_m: f.length_m,
            width_m: f.width_m,
            theta_deg: f.theta_deg,
            sigma: Some([f.sigma.length_m, f.sigma.width_m, f.sigma.theta_deg]),
        })
    })
}

/// The barrel table as CSV: `wave, height_m, sigma_height_m, w_m, l_m, theta_deg, l_over_w,
/// l_over_h, w_over_h` plus the fit's standard deviations when given (ratios' uncertainties by
/// first-order propagation, inputs taken as independent).
pub fn barrel_table_csv(rows: &[BarrelTableRow]) -> String {
    let mut s = String::from(
        "wave,height_m,sigma_height_m,w_m,sigma_w_m,l_m,sigma_l_m,theta_deg,sigma_theta_deg,l_over_w,sigma_l_over_w,l_over_h,sigma_l_over_h,w_over_h,sigma_w_over_h\n",
    );
    for r in rows {
        let (h, sh) = r.height_m;
        let b = r.barrel;
        let [sl, sw, st] = b.sigma.unwrap_or([f64::NAN; 3]);
        let rel = |a: f64, sa: f64, c: f64, sc: f64| {
            (a / c) * ((sa / a).powi(2) + (sc / c).powi(2)).sqrt()
        };
        let _ = writeln!(
            s,
            "{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.2},{:.2},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
            r.wave,
            h,
            sh,
            b.width_m,
            sw,
            b.length_m,
            sl,
            b.theta_deg,
            st,
            b.length_m / b.width_m,
            rel(b.length_m, sl, b.width_m, sw),
            b.length_m / h,
            rel(b.length_m, sl, h, sh),
            b.width_m / h,
            rel(b.width_m, sw, h, sh),
        );
    }
    s.replace("NaN", "")
}

/// Write text to `dir/name` atomically.
fn write(dir: &Path, name: &str, text: &str) -> Result<(), crate::Error> {
    crate::output::write_atomic(dir.join(name), text.as_bytes())?;
    Ok(())
}

/// The campaign's files, as `(relative path, contents)`, in the layout of `data/field/`.
pub fn campaign_files(c: &Campaign) -> Vec<(String, String)> {
    let mut files = Vec::new();
    let cam = &c.camera;
    files.push((
        "camera.toml".into(),
        format!(
            "# The study's camera (BRIEF section 8): 35 mm film, 200 mm lens, scanned at 2400 dpi.\n\
             # Frame 36 x 24 mm = {:.0} x {:.0} px; principal point at the frame centre (default).\n\
             width_px = {:.0}\nheight_px = {:.0}\nfocal_mm = {FOCAL_MM:.1}\npixel_pitch_mm = {PIXEL_PITCH_MM}\n",
            cam.width_px, cam.height_px, cam.width_px, cam.height_px
        ),
    ));
    let mut s = String::from(
        "# 47 RTK-surveyed control points (synthetic), site grid m, z above MHW\nid,x_m,y_m,z_m\n",
    );
    for (id, p) in &c.survey {
        let _ = writeln!(s, "{id},{:.3},{:.3},{:.3}", p[0], p[1], p[2]);
    }
    files.push(("gcp_survey.csv".into(), s));
    let mut s = String::from(
        "# The typical orthogonal of the synthetic campaign (s increasing shoreward)\ns_m,x_m,y_m,depth_m\n",
    );
    for k in 0..c.orthogonal.s_m.len() {
        let _ = writeln!(
            s,
            "{:.1},{:.3},{:.3},{:.3}",
            c.orthogonal.s_m[k],
            c.orthogonal.xy_m[k][0],
            c.orthogonal.xy_m[k][1],
            c.orthogonal_depth_m[k]
        );
    }
    files.push(("orthogonal.csv".into(), s));
    let e = c.position_estimate_m;
    let se = c.spec.estimate_sigma_m;
    files.push((
        "camera_position_estimate.csv".into(),
        format!(
            "# Independently estimated tripod position (the study's fixed, estimated option)\n\
             x_m,y_m,z_m,sigma_x_m,sigma_y_m,sigma_z_m\n{:.3},{:.3},{:.3},{:.3},{:.3},{:.3}\n",
            e[0], e[1], e[2], se[0], se[1], se[2]
        ),
    ));
    for f in &c.frames {
        let mut s = String::from("id,u_px,v_px,x_m,y_m,z_m\n");
        for g in &f.gcps {
            let _ = writeln!(
                s,
                "{},{:.2},{:.2},{:.3},{:.3},{:.3}",
                g.id, g.pixel[0], g.pixel[1], g.world_m[0], g.world_m[1], g.world_m[2]
            );
        }
        files.push((format!("frames/{}_gcp.csv", f.name), s));
        let mut s = String::from("id,u_px,v_px,kind\n");
        for p in &f.points {
            let _ = writeln!(
                s,
                "{},{:.2},{:.2},{}",
                p.id,
                p.pixel[0],
                p.pixel[1],
                p.kind.name()
            );
        }
        files.push((format!("frames/{}_points.csv", f.name), s));
    }
    // Truth, for checking.
    let mut s = String::from("frame,x_m,y_m,z_m,omega_deg,phi_deg,kappa_deg\n");
    for f in &c.frames {
        let p = &f.true_pose;
        let _ = writeln!(
            s,
            "{},{:.3},{:.3},{:.3},{:.6},{:.6},{:.6}",
            f.name,
            p.position_m.x,
            p.position_m.y,
            p.position_m.z,
            p.omega_rad.to_degrees(),
            p.phi_rad.to_degrees(),
            p.kappa_rad.to_degrees()
        );
    }
    files.push(("truth/poses.csv".into(), s));
    let mut s = String::from(
        "wave,break_s_m,height_m,crest_z_m,trough_z_m,a_m,b_m,theta_deg,x0_m,z0_m,l_m,w_m,l_over_w\n",
    );
    for w in &c.waves {
        let _ = write!(
            s,
            "{},{:.3},{:.3},{:.4},{:.4}",
            w.wave, w.break_s_m, w.height_m, w.crest_z_m, w.trough_z_m
        );
        match &w.barrel {
            Some(b) => {
                let _ = writeln!(
                    s,
                    ",{:.5},{:.5},{:.1},{:.4},{:.4},{:.4},{:.4},{:.4}",
                    b.a_m,
                    b.b_m,
                    b.theta_deg,
                    b.x0_m,
                    b.z0_m,
                    b.length_m(),
                    b.width_m(),
                    b.length_m() / b.width_m()
                );
            }
            None => s.push_str(",,,,,,,,\n"),
        }
    }
    files.push(("truth/waves.csv".into(), s));
    let mut s = String::from("frame,id,kind,x_m,y_m,z_m,s_m\n");
    for f in &c.frames {
        for p in &f.points {
            let _ = writeln!(
                s,
                "{},{},{},{:.4},{:.4},{:.4},{:.4}",
                f.name,
                p.id,
                p.kind.name(),
                p.truth_m[0],
                p.truth_m[1],
                p.truth_m[2],
                p.truth_s_m
            );
        }
    }
    files.push(("truth/points.csv".into(), s));
    files
}

/// The rectification outputs of one option, as `(relative path, contents)` under
/// `rectified/<option>/`.
pub fn rectification_files(r: &CampaignRectification) -> Vec<(String, String)> {
    let dir = format!("rectified/{}", r.option.name());
    let mut files = Vec::new();
    let mut s = String::from("wave,x_m,z_m,sigma_x_m,sigma_z_m\n");
    for w in &r.waves {
        for p in &w.barrel {
            let _ = writeln!(
                s,
                "{},{:.4},{:.4},{:.4},{:.4}",
                w.wave, p.s_m, p.z_m, p.sigma_s_m, p.sigma_z_m
            );
        }
    }
    files.push((format!("{dir}/barrel_points.csv"), s));
    let mut s = String::from("wave,height_m,sigma_height_m,has_barrel\n");
    for w in &r.waves {
        let _ = writeln!(
            s,
            "{},{:.4},{:.4},{}",
            w.wave,
            w.height_m,
            w.sigma_height_m,
            !w.barrel.is_empty()
        );
    }
    files.push((format!("{dir}/wave_heights.csv"), s));
    let mut s = String::from("frame,id,kind,s_m,z_m,sigma_s_m,sigma_z_m,true_s_m,true_z_m\n");
    for p in &r.points {
        let _ = writeln!(
            s,
            "{},{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
            p.frame,
            p.id,
            p.kind.name(),
            p.s_m,
            p.z_m,
            p.sigma_s_m,
            p.sigma_z_m,
            p.truth[0],
            p.truth[1]
        );
    }
    files.push((format!("{dir}/points.csv"), s));
    let mut s = String::from(
        "frame,n_gcp,x_m,y_m,z_m,omega_deg,phi_deg,kappa_deg,sigma_x_m,sigma_y_m,sigma_z_m,rms_px,condition_number\n",
    );
    for (name, p) in r.frames.iter().zip(&r.poses) {
        let _ = writeln!(
            s,
            "{},{},{:.3},{:.3},{:.3},{:.5},{:.5},{:.5},{:.3},{:.3},{:.3},{:.3},{:.4e}",
            name,
            p.n_points,
            p.pose.position_m.x,
            p.pose.position_m.y,
            p.pose.position_m.z,
            p.pose.omega_rad.to_degrees(),
            p.pose.phi_rad.to_degrees(),
            p.pose.kappa_rad.to_degrees(),
            p.sigma[0],
            p.sigma[1],
            p.sigma[2],
            p.rms_px,
            p.condition_number
        );
    }
    files.push((format!("{dir}/poses.csv"), s));
    files
}

/// Write files `(relative path, contents)` under `dir`.
pub fn write_files(dir: &Path, files: &[(String, String)]) -> Result<(), crate::Error> {
    for (name, text) in files {
        write(dir, name, text)?;
    }
    Ok(())
}

/// How one camera option did against the truth.
#[derive(Debug, Clone, PartialEq)]
pub struct OptionSummary {
    /// The option.
    pub option: CameraOption,
    /// Smallest and largest distance of a frame's camera centre from the mean of all frames, m.
    pub centre_scatter_m: (f64, f64),
    /// Mean camera centre over the frames, m.
    pub mean_centre_m: [f64; 3],
    /// Distance of the mean centre from the true centre, m.
    pub mean_centre_error_m: f64,
    /// Root-mean-square error of the wave heights, m.
    pub height_rms_error_m: f64,
    /// Root-mean-square distance of the rectified barrel points from the generating points
    /// in the vertical plane, m.
    pub barrel_rms_error_m: f64,
    /// The same after removing each barrel's mean offset: the error of the barrel's shape,
    /// which is what the cubic fit sees, m.
    pub barrel_shape_rms_error_m: f64,
    /// Share of rectified points whose error in s and in z is within 2 reported sigma.
    pub within_2_sigma: f64,
    /// Largest condition number over the frames.
    pub max_condition_number: f64,
}

/// Compare a rectification with the campaign's truth.
pub fn summarise(campaign: &Campaign, rect: &CampaignRectification) -> OptionSummary {
    let n = rect.poses.len() as f64;
    let mean = rect
        .poses
        .iter()
        .map(|r| r.pose.position_m)
        .sum::<Vector3<f64>>()
        / n;
    let d: Vec<f64> = rect
        .poses
        .iter()
        .map(|r| (r.pose.position_m - mean).norm())
        .collect();
    let truth = Vector3::from(campaign.spec.camera_position_m);
    let mut h2 = 0.0;
    for w in &rect.waves {
        let t = &campaign.waves[w.wave - 1];
        h2 += (w.height_m - t.height_m).powi(2);
    }
    let mut b2 = 0.0;
    let mut shape2 = 0.0;
    let mut nb = 0usize;
    for w in &rect.waves {
        if w.barrel.is_empty() {
            continue;
        }
        let m = w.barrel.len() as f64;
        let ms = w.barrel.iter().map(|p| p.s_m - p.truth[0]).sum::<f64>() / m;
        let mz = w.barrel.iter().map(|p| p.z_m - p.truth[1]).sum::<f64>() / m;
        for p in &w.barrel {
            let (es, ez) = (p.s_m - p.truth[0], p.z_m - p.truth[1]);
            b2 += es * es + ez * ez;
            shape2 += (es - ms).powi(2) + (ez - mz).powi(2);
            nb += 1;
        }
    }
    let within = rect
        .points
        .iter()
        .filter(|p| {
            (p.s_m - p.truth[0]).abs() <= 2.0 * p.sigma_s_m
                && (p.z_m - p.truth[1]).abs() <= 2.0 * p.sigma_z_m
        })
        .count() as f64
        / rect.points.len().max(1) as f64;
    OptionSummary {
        option: rect.option,
        centre_scatter_m: (
            d.iter().copied().fold(f64::INFINITY, f64::min),
            d.iter().copied().fold(0.0, f64::max),
        ),
        mean_centre_m: [mean.x, mean.y, mean.z],
        mean_centre_error_m: (mean - truth).norm(),
        height_rms_error_m: (h2 / rect.waves.len().max(1) as f64).sqrt(),
        barrel_rms_error_m: (b2 / nb.max(1) as f64).sqrt(),
        barrel_shape_rms_error_m: (shape2 / nb.max(1) as f64).sqrt(),
        within_2_sigma: within,
        max_condition_number: rect
            .poses
            .iter()
            .map(|r| r.condition_number)
            .fold(0.0, f64::max),
    }
}

/// The comparison of the three options as CSV.
pub fn summary_csv(rows: &[OptionSummary]) -> String {
    let mut s = String::from(
        "option,centre_scatter_min_m,centre_scatter_max_m,mean_x_m,mean_y_m,mean_z_m,mean_centre_error_m,height_rms_error_m,barrel_rms_error_m,barrel_shape_rms_error_m,within_2_sigma,max_condition_number\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.4},{:.4},{:.4},{:.3},{:.3e}",
            r.option.name(),
            r.centre_scatter_m.0,
            r.centre_scatter_m.1,
            r.mean_centre_m[0],
            r.mean_centre_m[1],
            r.mean_centre_m[2],
            r.mean_centre_error_m,
            r.height_rms_error_m,
            r.barrel_rms_error_m,
            r.barrel_shape_rms_error_m,
            r.within_2_sigma,
            r.max_condition_number
        );
    }
    s
}
