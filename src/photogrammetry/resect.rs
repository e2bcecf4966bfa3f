//! Space resection: the camera's position and orientation from ground control points, by
//! least squares on the reprojection error of the collinearity equations (BRIEF eq. 29-30),
//! with the conditioning of the solution reported, not hidden (BRIEF section 8).
//!
//! Steps:
//! 1. a starting pose: from `[guess]` (position and a look-at point) when given, otherwise the
//!    better (by reprojection error) of the DLT and EPnP ([`pnp`] module); with the
//!    position fixed, the orientation from the bearings (SVD);
//! 2. Levenberg-Marquardt ([`lm`](super::lm), run by argmin's `Executor`) on the image
//!    residuals in pixels, optionally inside an iteratively re-weighted loop with Huber or
//!    Cauchy weights (robust to a few misidentified points);
//! 3. the covariance `sigma0^2 (J^T W J)^-1`, `sigma0^2 = sum w r^2 / (2n - p)`, the standard
//!    deviations of the parameters, the condition number, and the direction of weakest
//!    determination (the eigenvector of `J^T J` with the smallest eigenvalue) in words.
//!
//! Conditioning is measured in *scene units*: the angle columns of J are divided by the mean
//! control-point range R, so a unit step in every parameter moves the scene by about one metre
//! (1 m of camera position, or R rad^-1 of rotation). The condition number is
//! `sqrt(lambda_max / lambda_min)` of that scaled `J^T J` (the 2-norm condition number of the
//! scaled J).

use std::collections::HashSet;

use argmin::core::{Executor, Jacobian, Operator, State};
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector3};

use super::PhotogrammetryError;
use super::camera::{Camera, PoseGuess};
use super::collinearity::Pose;
use super::lm::LevenbergMarquardt;
use super::pnp;

/// A ground control point: its identifier, its observed pixel and its surveyed position.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlPoint {
    /// Identifier (unique within a frame).
    pub id: String,
    /// Observed pixel `[u, v]` (u right, v down, origin the top-left pixel corner).
    pub pixel: [f64; 2],
    /// World position (x east, y north, z up), m.
    pub world_m: [f64; 3],
}

/// Robust loss for the re-weighted least squares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RobustLoss {
    /// Plain least squares (the maximum-likelihood estimate under Gaussian pixel noise).
    #[default]
    None,
    /// Huber's loss, threshold 1.345 sigma (95 % efficiency under Gaussian noise).
    Huber,
    /// Cauchy's loss, threshold 2.385 sigma (95 % efficiency).
    Cauchy,
}

/// Options of [`resect`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResectParams {
    /// Robust loss (default none).
    pub robust: RobustLoss,
    /// Scale of the pixel noise for the robust weights, px; default estimated from the
    /// residuals (median residual length / 1.1774, the Rayleigh median).
    pub robust_scale_px: Option<f64>,
    /// Fix the camera centre here (m) and solve the orientation only (at least 3 points).
    pub fixed_position_m: Option<[f64; 3]>,
    /// Standard deviation of the fixed position in x, y, z (m), propagated into the
    /// orientation's covariance (default: the position is taken as exact).
    pub fixed_position_sigma_m: Option<[f64; 3]>,
    /// Starting pose (default: the solver finds it).
    pub guess: Option<PoseGuess>,
}

/// The direction in parameter space that the control points determine worst.
#[derive(Debug, Clone, PartialEq)]
pub struct WeakestDirection {
    /// Unit vector in scene units over (x, y, z, omega, phi, kappa): metres of camera motion,
    /// and radians times the mean control-point range.
    pub vector: [f64; 6],
    /// Share of the direction that is camera position (sum of the squared position parts).
    pub position_share: f64,
    /// The position part projected on the camera's axes: along the line of sight, sideways
    /// (image x) and image-vertical, as components of the unit vector.
    pub camera_axes: [f64; 3],
    /// Standard deviation along the direction, scene metres (`sigma0 / sqrt(lambda_min)`).
    pub sigma_m: f64,
    /// The direction in words.
    pub description: String,
}

/// The result of a resection.
#[derive(Debug, Clone)]
pub struct Resection {
    /// The estimated pose (angles canonical: phi in [-90, 90] deg).
    pub pose: Pose,
    /// Covariance of (x, y, z, omega, phi, kappa), m and rad.
    pub covariance: SMatrix<f64, 6, 6>,
    /// Standard deviations of (x, y, z, omega, phi, kappa), m and rad.
    pub sigma: [f64; 6],
    /// Root-mean-square reprojection error per coordinate, px.
    pub rms_px: f64,
    /// sigma0, the a-posteriori standard deviation of one image coordinate, px.
    pub sigma0_px: f64,
    /// Number of control points used.
    pub n_points: usize,
    /// Whether the position was fixed.
    pub fixed_position: bool,
    /// Condition number of the scaled normal matrix (see the module docs).
    pub condition_number: f64,
    /// The worst-determined direction.
    pub weakest: WeakestDirection,
    /// Warnings: `code: message`, e.g. `poorly_conditioned: ...`.
    pub warnings: Vec<String>,
    /// Image residuals (observed - projected) per point, px (u, v).
    pub residuals_px: Vec<[f64; 2]>,
    /// Robust weight of each point (1 without a robust loss).
    pub weights: Vec<f64>,
    /// How the starting pose was found (`guess`, `dlt`, `epnp`, `bearings`).
    pub start: String,
    /// Levenberg-Marquardt iterations (summed over re-weighting passes).
    pub iterations: u64,
}

/// Condition number above which the resection is flagged as poorly conditioned: ten times
/// what control points spread over the frame and in depth give (6-10 for 6-40 points with a
/// 70 deg lens at 25-70 m); the study's narrow band gives 200-1000.
pub const POOR_CONDITION: f64 = 100.0;

/// The least-squares problem handed to argmin: weighted image residuals.
struct Reprojection<'a> {
    world: &'a [Vector3<f64>],
    image: &'a [[f64; 2]],
    sqrt_w: &'a [f64],
    focal_px: f64,
    fixed: Option<Vector3<f64>>,
}

impl Reprojection<'_> {
    fn pose(&self, p: &DVector<f64>) -> Pose {
        match self.fixed {
            Some(c) => Pose {
                position_m: c,
                omega_rad: p[0],
                phi_rad: p[1],
                kappa_rad: p[2],
            },
            None => Pose::from_params(p.as_slice()),
        }
    }
    fn n_params(&self) -> usize {
        if self.fixed.is_some() { 3 } else { 6 }
    }
}

impl Operator for Reprojection<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, p: &DVector<f64>) -> Result<DVector<f64>, argmin::core::Error> {
        let pose = self.pose(p);
        let mut r = DVector::zeros(2 * self.world.len());
        for (i, w) in self.world.iter().enumerate() {
            let Some(xy) = pose.project(w, self.focal_px) else {
                return Err(anyhow::anyhow!("control point {i} behind the camera"));
            };
            r[2 * i] = self.sqrt_w[i] * (self.image[i][0] - xy[0]);
            r[2 * i + 1] = self.sqrt_w[i] * (self.image[i][1] - xy[1]);
        }
        Ok(r)
    }
}

impl Jacobian for Reprojection<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(&self, p: &DVector<f64>) -> Result<DMatrix<f64>, argmin::core::Error> {
        let pose = self.pose(p);
        let np = self.n_params();
        let off = 6 - np;
        let mut j = DMatrix::zeros(2 * self.world.len(), np);
        for (i, w) in self.world.iter().enumerate() {
            let (_, jp, _) = pose
                .project_with_jacobian(w, self.focal_px)
                .ok_or_else(|| anyhow::anyhow!("control point {i} behind the camera"))?;
            for k in 0..np {
                // Residual = observed - projected.
                j[(2 * i, k)] = -self.sqrt_w[i] * jp[(0, k + off)];
                j[(2 * i + 1, k)] = -self.sqrt_w[i] * jp[(1, k + off)];
            }
        }
        Ok(j)
    }
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> PhotogrammetryError {
    PhotogrammetryError::invalid(field, message)
}

/// Check control points before a resection: enough of them, unique ids, finite values, every
/// pixel inside the frame, and (with a guess or a fixed position) every point in front.
pub fn validate_control_points(
    camera: &Camera,
    gcps: &[ControlPoint],
    params: &ResectParams,
) -> Result<(), PhotogrammetryError> {
    let need = if params.fixed_position_m.is_some() {
        3
    } else {
        6
    };
    if gcps.len() < need {
        let what = if need == 3 {
            "an orientation-only resection (fixed position)"
        } else {
            "a full resection (position and orientation)"
        };
        return Err(invalid(
            "gcp",
            format!(
                "{} control points; {what} needs at least {need}",
                gcps.len()
            ),
        ));
    }
    let mut seen = HashSet::new();
    for g in gcps {
        if !seen.insert(g.id.as_str()) {
            return Err(invalid(format!("gcp id {:?}", g.id), "duplicate id"));
        }
        if !g.pixel.iter().chain(&g.world_m).all(|v| v.is_finite()) {
            return Err(invalid(format!("gcp {:?}", g.id), "non-finite coordinate"));
        }
        if !camera.in_frame(g.pixel[0], g.pixel[1]) {
            return Err(invalid(
                format!("gcp {:?}", g.id),
                format!(
                    "pixel ({}, {}) lies outside the {} x {} px frame",
                    g.pixel[0], g.pixel[1], camera.width_px, camera.height_px
                ),
            ));
        }
    }
    let centre_and_view = match (params.fixed_position_m, params.guess) {
        (Some(c), Some(g)) => Some((
            Vector3::from(c),
            Vector3::from(g.look_at_m) - Vector3::from(c),
        )),
        (None, Some(g)) => Some((
            Vector3::from(g.position_m),
            Vector3::from(g.look_at_m) - Vector3::from(g.position_m),
        )),
        _ => None,
    };
    if let Some((c, view)) = centre_and_view {
        for g in gcps {
            if (Vector3::from(g.world_m) - c).dot(&view) <= 0.0 {
                return Err(invalid(
                    format!("gcp {:?}", g.id),
                    "lies behind the camera (of the guessed position and look-at point)",
                ));
            }
        }
    }
    Ok(())
}

fn robust_weights(res: &[[f64; 2]], loss: RobustLoss, scale: Option<f64>) -> Vec<f64> {
    let norms: Vec<f64> = res.iter().map(|r| r[0].hypot(r[1])).collect();
    let s = match scale {
        Some(s) => s,
        None => {
            let mut sorted = norms.clone();
            sorted.sort_by(f64::total_cmp);
            let m = sorted.len();
            let med = if m % 2 == 1 {
                sorted[m / 2]
            } else {
                0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
            };
            // Median of a Rayleigh variable is sigma sqrt(2 ln 2) = 1.1774 sigma.
            (med / 1.1774).max(1e-6)
        }
    };
    norms
        .iter()
        .map(|&r| match loss {
            RobustLoss::None => 1.0,
            RobustLoss::Huber => {
                let k = 1.345 * s;
                if r <= k { 1.0 } else { k / r }
            }
            RobustLoss::Cauchy => {
                let k = 2.385 * s;
                1.0 / (1.0 + (r / k).powi(2))
            }
        })
        .collect()
}

/// Run Levenberg-Marquardt from `start` with fixed weights; the refined pose and iterations.
fn refine(
    world: &[Vector3<f64>],
    image: &[[f64; 2]],
    weights: &[f64],
    focal_px: f64,
    fixed: Option<Vector3<f64>>,
    start: &Pose,
) -> Result<(Pose, u64), PhotogrammetryError> {
    let sqrt_w: Vec<f64> = weights.iter().map(|w| w.sqrt()).collect();
    let problem = Reprojection {
        world,
        image,
        sqrt_w: &sqrt_w,
        focal_px,
        fixed,
    };
    let p0 = match fixed {
        Some(_) => DVector::from_vec(vec![start.omega_rad, start.phi_rad, start.kappa_rad]),
        None => DVector::from_row_slice(&start.to_params()),
    };
    let res = Executor::new(problem, LevenbergMarquardt::default())
        .configure(|s| s.param(p0).max_iters(200))
        .run()
        .map_err(|e| PhotogrammetryError::Failed(format!("resection failed: {e}")))?;
    let iters = res.state().get_iter();
    let best = res
        .state()
        .get_best_param()
        .cloned()
        .ok_or_else(|| PhotogrammetryError::Failed("resection: no solution".into()))?;
    let pose = match fixed {
        Some(c) => Pose {
            position_m: c,
            omega_rad: best[0],
            phi_rad: best[1],
            kappa_rad: best[2],
        },
        None => Pose::from_params(best.as_slice()),
    };
    Ok((pose, iters))
}

fn weighted_sse(pose: &Pose, world: &[Vector3<f64>], image: &[[f64; 2]], w: &[f64], f: f64) -> f64 {
    let mut s = 0.0;
    for i in 0..world.len() {
        match pose.project(&world[i], f) {
            Some(p) => s += w[i] * ((p[0] - image[i][0]).powi(2) + (p[1] - image[i][1]).powi(2)),
            None => return f64::INFINITY,
        }
    }
    s
}

/// Resect a camera from control points (see the module docs for the method).
pub fn resect(
    camera: &Camera,
    gcps: &[ControlPoint],
    params: &ResectParams,
) -> Result<Resection, PhotogrammetryError> {
    validate_control_points(camera, gcps, params)?;
    let f = camera.focal_px;
    let world: Vec<Vector3<f64>> = gcps.iter().map(|g| Vector3::from(g.world_m)).collect();
    let image: Vec<[f64; 2]> = gcps
        .iter()
        .map(|g| {
            camera
                .pixel_to_ideal(g.pixel[0], g.pixel[1])
                .ok_or_else(|| {
                    invalid(
                        format!("gcp {:?}", g.id),
                        "pixel outside the invertible range of the lens distortion model",
                    )
                })
        })
        .collect::<Result<_, _>>()?;
    let fixed = params.fixed_position_m.map(Vector3::from);
    let n = gcps.len();
    let unit = vec![1.0; n];

    // 1. Starting poses.
    let mut starts: Vec<(String, Pose)> = Vec::new();
    match (fixed, params.guess) {
        (Some(c), Some(g)) => {
            if let Some(p) = Pose::looking_at(c, Vector3::from(g.look_at_m)) {
                starts.push(("guess".into(), p));
            }
            if let Some(p) = pnp::orientation_from_bearings(&c, &world, &image, f) {
                starts.push(("bearings".into(), p));
            }
        }
        (Some(c), None) => {
            if let Some(p) = pnp::orientation_from_bearings(&c, &world, &image, f) {
                starts.push(("bearings".into(), p));
            }
        }
        (None, Some(g)) => {
            if let Some(p) =
                Pose::looking_at(Vector3::from(g.position_m), Vector3::from(g.look_at_m))
            {
                starts.push(("guess".into(), p));
            }
        }
        (None, None) => {
            if let Some(p) = pnp::dlt(&world, &image, f) {
                starts.push(("dlt".into(), p));
            }
            if let Some(p) = pnp::epnp(&world, &image, f) {
                starts.push(("epnp".into(), p));
            }
        }
    }
    if starts.is_empty() {
        return Err(PhotogrammetryError::Failed(
            "resection: no starting pose (control points degenerate, e.g. all in one plane); \
             give a [guess] in the camera file"
                .into(),
        ));
    }

    // 2. Refine each start; keep the lowest cost.
    let mut best: Option<(f64, String, Pose, u64)> = None;
    for (name, start) in &starts {
        let Ok((pose, it)) = refine(&world, &image, &unit, f, fixed, start) else {
            continue;
        };
        let c = weighted_sse(&pose, &world, &image, &unit, f);
        if c.is_finite() && best.as_ref().is_none_or(|b| c < b.0) {
            best = Some((c, name.clone(), pose, it));
        }
    }
    let Some((_, start_name, mut pose, mut iterations)) = best else {
        // No start could be refined: a control point behind every candidate camera is the
        // user's data (wrong coordinates), not a failed computation.
        for (_, start) in &starts {
            if let Some((g, _)) = gcps
                .iter()
                .zip(&world)
                .find(|(_, w)| start.camera_coords(w).z >= 0.0)
            {
                return Err(invalid(
                    format!("gcp {:?}", g.id),
                    "lies behind the camera (of the best pose the other points allow): check its coordinates",
                ));
            }
        }
        return Err(PhotogrammetryError::Failed(
            "resection did not converge from any starting pose".into(),
        ));
    };
    let mut weights = unit.clone();
    if params.robust != RobustLoss::None {
        for _ in 0..20 {
            let res = residuals(&pose, &world, &image, f);
            let w_new = robust_weights(&res, params.robust, params.robust_scale_px);
            let (p_new, it) = refine(&world, &image, &w_new, f, fixed, &pose)?;
            iterations += it;
            let (a, b) = (p_new.to_params(), pose.to_params());
            let change: f64 = (0..6).map(|k| (a[k] - b[k]).abs()).sum();
            pose = p_new;
            weights = w_new;
            if change < 1e-10 {
                break;
            }
        }
    }

    // Every control point must be in front of the solved camera.
    for (g, w) in gcps.iter().zip(&world) {
        if pose.camera_coords(w).z >= 0.0 {
            return Err(invalid(
                format!("gcp {:?}", g.id),
                "lies behind the camera of the best-fitting pose: check its coordinates",
            ));
        }
    }
    pose = pose.canonical();
    let res = residuals(&pose, &world, &image, f);
    finish(
        camera, gcps, &world, pose, res, weights, fixed, params, start_name, iterations,
    )
}

fn residuals(pose: &Pose, world: &[Vector3<f64>], image: &[[f64; 2]], f: f64) -> Vec<[f64; 2]> {
    world
        .iter()
        .zip(image)
        .map(|(w, o)| match pose.project(w, f) {
            Some(p) => [o[0] - p[0], o[1] - p[1]],
            None => [f64::INFINITY, f64::INFINITY],
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn finish(
    camera: &Camera,
    gcps: &[ControlPoint],
    world: &[Vector3<f64>],
    pose: Pose,
    res: Vec<[f64; 2]>,
    weights: Vec<f64>,
    fixed: Option<Vector3<f64>>,
    params: &ResectParams,
    start: String,
    iterations: u64,
) -> Result<Resection, PhotogrammetryError> {
    let n = world.len();
    let f = camera.focal_px;
    // Full 2n x 6 Jacobian of the projections (weighted rows).
    let mut j = DMatrix::<f64>::zeros(2 * n, 6);
    for i in 0..n {
        let (_, jp, _) = pose
            .project_with_jacobian(&world[i], f)
            .ok_or_else(|| PhotogrammetryError::Failed("point behind camera".into()))?;
        let sw = weights[i].sqrt();
        for k in 0..6 {
            j[(2 * i, k)] = sw * jp[(0, k)];
            j[(2 * i + 1, k)] = sw * jp[(1, k)];
        }
    }
    let np = if fixed.is_some() { 3 } else { 6 };
    let dof = (2 * n).saturating_sub(np);
    let wsse: f64 = res
        .iter()
        .zip(&weights)
        .map(|(r, w)| w * (r[0] * r[0] + r[1] * r[1]))
        .sum();
    let sse: f64 = res.iter().map(|r| r[0] * r[0] + r[1] * r[1]).sum();
    let rms_px = (sse / (2 * n) as f64).sqrt();
    let sigma0_sq = if dof > 0 { wsse / dof as f64 } else { 0.0 };
    let n_full = j.transpose() * &j;
    let mut cov = SMatrix::<f64, 6, 6>::zeros();
    match fixed {
        None => {
            let inv = n_full.clone().try_inverse().ok_or_else(|| {
                PhotogrammetryError::Failed("resection: singular normal matrix".into())
            })?;
            for a in 0..6 {
                for b in 0..6 {
                    cov[(a, b)] = sigma0_sq * inv[(a, b)];
                }
            }
        }
        Some(_) => {
            // Orientation given the position: N_tt^-1; a position uncertainty Sigma_C enters
            // through d theta / d C = -N_tt^-1 N_tc.
            let ntt = n_full.view((3, 3), (3, 3)).into_owned();
            let ntc = n_full.view((3, 0), (3, 3)).into_owned();
            let inv = ntt.try_inverse().ok_or_else(|| {
                PhotogrammetryError::Failed("orientation: singular normal matrix".into())
            })?;
            let s_tt = &inv * sigma0_sq;
            let sc = params.fixed_position_sigma_m.unwrap_or([0.0; 3]);
            let s_c =
                Matrix3::from_diagonal(&Vector3::new(sc[0] * sc[0], sc[1] * sc[1], sc[2] * sc[2]));
            let a = -(&inv * &ntc);
            let a3 = Matrix3::from_iterator(a.iter().copied());
            let s3 = Matrix3::from_iterator(s_tt.iter().copied());
            let tt = s3 + a3 * s_c * a3.transpose();
            let tc = a3 * s_c;
            for r in 0..3 {
                for c in 0..3 {
                    cov[(r, c)] = s_c[(r, c)];
                    cov[(3 + r, 3 + c)] = tt[(r, c)];
                    cov[(3 + r, c)] = tc[(r, c)];
                    cov[(c, 3 + r)] = tc[(r, c)];
                }
            }
        }
    }
    let sigma: [f64; 6] = std::array::from_fn(|k| cov[(k, k)].max(0.0).sqrt());

    // Conditioning in scene units (module docs).
    let range = world
        .iter()
        .map(|w| (w - pose.position_m).norm())
        .sum::<f64>()
        / n as f64;
    let mut js = j.clone();
    for k in 3..6 {
        for r in 0..2 * n {
            js[(r, k)] /= range;
        }
    }
    let off = 6 - np;
    let jsub = js.columns(off, np).into_owned();
    let eig = (jsub.transpose() * &jsub).symmetric_eigen();
    let (imin, lmin) = eig
        .eigenvalues
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let lmax = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let condition_number = if lmin > 0.0 {
        (lmax / lmin).sqrt()
    } else {
        f64::INFINITY
    };
    let mut vec6 = [0.0; 6];
    for k in 0..np {
        vec6[off + k] = eig.eigenvectors[(k, imin)];
    }
    // Sign: make the largest component positive.
    let big = vec6
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    if big < 0.0 {
        for v in &mut vec6 {
            *v = -*v;
        }
    }
    let weakest = describe_weakest(
        &pose,
        vec6,
        if lmin > 0.0 {
            (sigma0_sq / lmin).sqrt()
        } else {
            f64::INFINITY
        },
    );

    let mut warnings = geometry_warnings(camera, gcps, world, fixed.is_some());
    if condition_number > POOR_CONDITION {
        warnings.push(format!(
            "poorly_conditioned: condition number {condition_number:.3e} (threshold {POOR_CONDITION:.0}); \
             weakest direction: {} (standard deviation {:.3} m along it)",
            weakest.description, weakest.sigma_m
        ));
    }
    let downweighted = weights.iter().filter(|w| **w < 0.5).count();
    if downweighted > 0 {
        warnings.push(format!(
            "outliers: {downweighted} control point(s) down-weighted below 0.5 by the robust loss"
        ));
    }
    Ok(Resection {
        pose,
        covariance: cov,
        sigma,
        rms_px,
        sigma0_px: sigma0_sq.sqrt(),
        n_points: n,
        fixed_position: fixed.is_some(),
        condition_number,
        weakest,
        warnings,
        residuals_px: res.iter().map(|r| [r[0], -r[1]]).collect(),
        weights,
        start,
        iterations,
    })
}

const NAMES: [&str; 6] = ["x (east)", "y (north)", "z (up)", "omega", "phi", "kappa"];

fn describe_weakest(pose: &Pose, v: [f64; 6], sigma_m: f64) -> WeakestDirection {
    let pos = Vector3::new(v[0], v[1], v[2]);
    let position_share = pos.norm_squared();
    let m = pose.rotation();
    let view = pose.view_direction();
    let side = m.row(0).transpose();
    let upi = m.row(1).transpose();
    let camera_axes = [pos.dot(&view), pos.dot(&side), pos.dot(&upi)];
    let mut parts: Vec<(usize, f64)> = v
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, c)| c.abs() >= 0.2)
        .collect();
    parts.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let terms: Vec<String> = parts
        .iter()
        .map(|(k, c)| format!("{:+.2} {}", c, NAMES[*k]))
        .collect();
    let mut description = terms.join(", ");
    if position_share > 0.25 {
        let names = [
            "along the line of sight",
            "sideways",
            "vertically in the image",
        ];
        let (k, c) = camera_axes
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap_or((0, 0.0));
        description.push_str(&format!(
            " (camera centre moving mostly {}: {:.0} % of the position part{})",
            names[k],
            100.0 * c * c / position_share,
            if v[3..].iter().any(|a| a.abs() >= 0.2) {
                ", traded against rotation"
            } else {
                ""
            }
        ));
    } else {
        description.push_str(" (mostly rotation)");
    }
    WeakestDirection {
        vector: v,
        position_share,
        camera_axes,
        sigma_m,
        description,
    }
}

/// Warnings about the control points' layout: too few, nearly collinear or coplanar in the
/// world, a narrow band, clustered in a small part of the frame.
pub fn geometry_warnings(
    camera: &Camera,
    gcps: &[ControlPoint],
    world: &[Vector3<f64>],
    fixed: bool,
) -> Vec<String> {
    let mut w = Vec::new();
    let n = world.len();
    let redundant = if fixed { 6 } else { 9 };
    if n < redundant {
        w.push(format!(
            "too_few_points: {n} control points leave little redundancy (at least {redundant} recommended)"
        ));
    }
    let c = world.iter().sum::<Vector3<f64>>() / n as f64;
    let mut cov = Matrix3::zeros();
    for p in world {
        cov += (p - c) * (p - c).transpose();
    }
    let mut ev: Vec<f64> = cov
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|e| e.max(0.0).sqrt())
        .collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    if ev[0] > 0.0 {
        if ev[1] / ev[0] < 0.05 {
            w.push(format!(
                "collinear: control points lie nearly on a line (spread across it {:.1} % of the spread along it)",
                100.0 * ev[1] / ev[0]
            ));
        } else if ev[1] / ev[0] < 0.15 {
            w.push(format!(
                "narrow_band: control points lie in a narrow band (width {:.1} % of its length)",
                100.0 * ev[1] / ev[0]
            ));
        }
        if ev[2] / ev[0] < 0.02 {
            w.push(format!(
                "coplanar: control points lie nearly in one plane (thickness {:.1} % of their extent)",
                100.0 * ev[2] / ev[0]
            ));
        }
    }
    let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for g in gcps {
        umin = umin.min(g.pixel[0]);
        umax = umax.max(g.pixel[0]);
        vmin = vmin.min(g.pixel[1]);
        vmax = vmax.max(g.pixel[1]);
    }
    let fu = (umax - umin) / camera.width_px;
    let fv = (vmax - vmin) / camera.height_px;
    if fu < 0.33 || fv < 0.33 {
        w.push(format!(
            "clustered: control points span only {:.0} % of the frame width and {:.0} % of its height",
            100.0 * fu,
            100.0 * fv
        ));
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robust_weights_downweight_outliers() {
        let res = vec![
            [0.5, 0.2],
            [-0.3, 0.4],
            [0.1, -0.6],
            [0.4, 0.4],
            [30.0, 0.0],
        ];
        let w = robust_weights(&res, RobustLoss::Huber, None);
        assert!(w[..4].iter().all(|x| *x == 1.0));
        assert!(w[4] < 0.1);
        let w = robust_weights(&res, RobustLoss::Cauchy, Some(1.0));
        assert!(w[4] < 0.01 && w[0] > 0.9);
    }
}
