//! Rectification: the world point where the ray through an image point meets a horizontal
//! plane `z = const`, or the vertical surface through an orthogonal polyline (the study's
//! choice, BRIEF section 8), with its uncertainty propagated from the pose covariance and the
//! pixel noise.
//!
//! The ray is `X(t) = C + t d`, `d = M^T (x, y, -f)` (inverting BRIEF eq. 29). On the vertical
//! surface, each polyline segment `P_a P_b` is a vertical strip; the ray's horizontal part is
//! intersected with every segment and the nearest intersection in front of the camera (smallest
//! t > 0) is kept.
//!
//! Uncertainty: parametrise the surface by two coordinates q (plane: x, y; vertical strip:
//! distance along the segment and z). The intersection satisfies `F(q, p) = x(X(q); p) - x_obs
//! = 0` (BRIEF eq. 29), so to first order `dq = F_q^-1 (dx_obs - J_p dp)` with
//! `F_q = (d x / d X)(d X / d q)`, and
//! `Cov_q = F_q^-1 (J_p Sigma_p J_p^T + sigma_px^2 I) F_q^-T`. The Jacobian of the lens
//! undistortion is taken as the identity for the pixel noise.

use std::path::Path;

use nalgebra::{Matrix2, Matrix3, SMatrix, Vector3};

use super::PhotogrammetryError;
use super::camera::Camera;
use super::collinearity::Pose;
use crate::io::Table;

/// An orthogonal polyline in plan: `s_m` along it and `(x, y)` vertices (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Orthogonal {
    /// Distance along the orthogonal at each vertex, m (increasing shoreward).
    pub s_m: Vec<f64>,
    /// Vertices `[x, y]`, m.
    pub xy_m: Vec<[f64; 2]>,
}

impl Orthogonal {
    /// Read `s_m, x_m, y_m[, depth_m]` (CONTRACT.md, as written by `refract` and `profile`).
    pub fn read(path: &Path) -> Result<Self, crate::Error> {
        let t = Table::read(path)?;
        let cs = t.require(&["s_m", "s"])?;
        let cx = t.require(&["x_m", "x"])?;
        let cy = t.require(&["y_m", "y"])?;
        let mut s_m = Vec::with_capacity(t.len());
        let mut xy_m = Vec::with_capacity(t.len());
        for r in 0..t.len() {
            let s = t.f64(r, cs)?;
            if let Some(&prev) = s_m.last()
                && s <= prev
            {
                return Err(t
                    .error_at(
                        r,
                        format!("s_m must increase along the orthogonal ({s} after {prev})"),
                    )
                    .into());
            }
            s_m.push(s);
            xy_m.push([t.f64(r, cx)?, t.f64(r, cy)?]);
        }
        if s_m.len() < 2 {
            return Err(PhotogrammetryError::invalid(
                path.display().to_string(),
                "an orthogonal needs at least 2 vertices",
            )
            .into());
        }
        Ok(Self { s_m, xy_m })
    }

    /// The plan position at distance `s` (linear between vertices, clamped to the ends).
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let k = self
            .s_m
            .partition_point(|v| *v < s)
            .clamp(1, self.s_m.len() - 1);
        let (s0, s1) = (self.s_m[k - 1], self.s_m[k]);
        let f = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
        let (a, b) = (self.xy_m[k - 1], self.xy_m[k]);
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    }

    /// Unit horizontal direction of travel (increasing s) at distance `s`.
    pub fn direction_at(&self, s: f64) -> [f64; 2] {
        let k = self
            .s_m
            .partition_point(|v| *v < s)
            .clamp(1, self.s_m.len() - 1);
        let (a, b) = (self.xy_m[k - 1], self.xy_m[k]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        [dx / l, dy / l]
    }
}

/// The surface to rectify onto.
#[derive(Debug, Clone, PartialEq)]
pub enum Surface {
    /// The horizontal plane `z = z_m`.
    Plane {
        /// Height of the plane, m.
        z_m: f64,
    },
    /// The vertical surface through an orthogonal polyline.
    Orthogonal(Orthogonal),
}

/// A rectified point with its uncertainty.
#[derive(Debug, Clone, PartialEq)]
pub struct Rectified {
    /// World position `[x, y, z]`, m.
    pub world_m: [f64; 3],
    /// Distance along the orthogonal (vertical-surface case), m.
    pub s_m: Option<f64>,
    /// Covariance of the world position, m^2.
    pub covariance_m2: Matrix3<f64>,
    /// Standard deviation of `s_m`, m.
    pub sigma_s_m: Option<f64>,
    /// Distance from the camera centre to the point, m.
    pub range_m: f64,
}

impl Rectified {
    /// Standard deviations of x, y, z, m.
    pub fn sigma_m(&self) -> [f64; 3] {
        std::array::from_fn(|k| self.covariance_m2[(k, k)].max(0.0).sqrt())
    }
}

/// Rectify one observed pixel. `pose_cov` is the 6x6 covariance of (x, y, z, omega, phi,
/// kappa) in m and rad (None: the pose is taken as exact); `pixel_sigma_px` the standard
/// deviation of each pixel coordinate. Fails (bad input) when the pixel is outside the frame,
/// and (computation) when the ray does not meet the surface in front of the camera.
pub fn rectify_point(
    camera: &Camera,
    pose: &Pose,
    pose_cov: Option<&SMatrix<f64, 6, 6>>,
    pixel: [f64; 2],
    pixel_sigma_px: f64,
    surface: &Surface,
) -> Result<Rectified, PhotogrammetryError> {
    if !camera.in_frame(pixel[0], pixel[1]) {
        return Err(PhotogrammetryError::invalid(
            "image point",
            format!(
                "pixel ({}, {}) lies outside the {} x {} px frame",
                pixel[0], pixel[1], camera.width_px, camera.height_px
            ),
        ));
    }
    let xy = camera.pixel_to_ideal(pixel[0], pixel[1]).ok_or_else(|| {
        PhotogrammetryError::invalid(
            "image point",
            "outside the invertible range of the lens distortion model",
        )
    })?;
    let c = pose.position_m;
    let d = pose.ray_direction(xy, camera.focal_px);
    let no_hit = || {
        PhotogrammetryError::Failed(format!(
            "the ray through pixel ({}, {}) does not meet the surface in front of the camera",
            pixel[0], pixel[1]
        ))
    };
    // (world point, tangents dX/dq, s and ds/dq0 for the orthogonal).
    let (x, t, s_info): (Vector3<f64>, SMatrix<f64, 3, 2>, Option<(f64, f64)>) = match surface {
        Surface::Plane { z_m } => {
            if d.z.abs() < 1e-15 {
                return Err(no_hit());
            }
            let t = (z_m - c.z) / d.z;
            if t <= 0.0 {
                return Err(no_hit());
            }
            let tan = SMatrix::<f64, 3, 2>::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
            (c + d * t, tan, None)
        }
        Surface::Orthogonal(o) => {
            let mut best: Option<(f64, usize, f64)> = None;
            for k in 1..o.xy_m.len() {
                let (a, b) = (o.xy_m[k - 1], o.xy_m[k]);
                let e = [b[0] - a[0], b[1] - a[1]];
                // c + t d = a + tau e  (horizontal components).
                let det = d.x * (-e[1]) - d.y * (-e[0]);
                if det.abs() < 1e-15 * e[0].hypot(e[1]) {
                    continue;
                }
                let rx = a[0] - c.x;
                let ry = a[1] - c.y;
                let t = (rx * (-e[1]) - ry * (-e[0])) / det;
                let tau = (d.x * ry - d.y * rx) / det;
                if t > 0.0
                    && (-1e-12..=1.0 + 1e-12).contains(&tau)
                    && best.is_none_or(|bb| t < bb.0)
                {
                    best = Some((t, k, tau.clamp(0.0, 1.0)));
                }
            }
            let (tt, k, tau) = best.ok_or_else(no_hit)?;
            let (a, b) = (o.xy_m[k - 1], o.xy_m[k]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let e = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
            let tan = SMatrix::<f64, 3, 2>::new(e[0], 0.0, e[1], 0.0, 0.0, 1.0);
            let ds = (o.s_m[k] - o.s_m[k - 1]) / len;
            let s = o.s_m[k - 1] + tau * (o.s_m[k] - o.s_m[k - 1]);
            let mut p = c + d * tt;
            // Put the point exactly on the segment's vertical plane.
            p.x = a[0] + tau * (b[0] - a[0]);
            p.y = a[1] + tau * (b[1] - a[1]);
            (p, tan, Some((s, ds)))
        }
    };
    let (_, jp, jx) = pose
        .project_with_jacobian(&x, camera.focal_px)
        .ok_or_else(no_hit)?;
    let fq: Matrix2<f64> = jx * t;
    let a = fq.try_inverse().ok_or_else(|| {
        PhotogrammetryError::Failed(format!(
            "pixel ({}, {}): the ray grazes the surface (singular intersection)",
            pixel[0], pixel[1]
        ))
    })?;
    let mut obs_cov = Matrix2::identity() * pixel_sigma_px * pixel_sigma_px;
    if let Some(sp) = pose_cov {
        obs_cov += jp * sp * jp.transpose();
    }
    let cov_q = a * obs_cov * a.transpose();
    let cov_x = t * cov_q * t.transpose();
    Ok(Rectified {
        world_m: [x.x, x.y, x.z],
        s_m: s_info.map(|(s, _)| s),
        covariance_m2: cov_x,
        sigma_s_m: s_info.map(|(_, ds)| cov_q[(0, 0)].max(0.0).sqrt() * ds.abs()),
        range_m: (x - c).norm(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_and_orthogonal_round_trip() {
        let cam = Camera::new(3402.0, 2268.0, 18897.6);
        let pose = Pose::from_degrees([0.0, 0.0, 2.5], -90.3, 0.4, 179.2);
        let o = Orthogonal {
            s_m: vec![0.0, 300.0, 600.0],
            xy_m: vec![[250.0, -420.0], [-50.0, -400.0], [-350.0, -450.0]],
        };
        for (surf, p) in [
            (Surface::Plane { z_m: 0.3 }, Vector3::new(5.0, -400.0, 0.3)),
            (
                Surface::Orthogonal(o.clone()),
                Vector3::new(10.0, -404.0, 1.2),
            ),
        ] {
            let xy = pose.project(&p, cam.focal_px).unwrap();
            let px = cam.ideal_to_pixel(xy);
            let r = rectify_point(&cam, &pose, None, px, 1.0, &surf).unwrap();
            let e = (Vector3::from(r.world_m) - p).norm();
            assert!(e < 1e-6, "{surf:?}: {e}");
        }
    }
}
