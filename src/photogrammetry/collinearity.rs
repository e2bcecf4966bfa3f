//! The collinearity equations (BRIEF eq. 29) with the rotation matrix of BRIEF eq. 30, and
//! their analytic Jacobians with respect to the six exterior-orientation parameters and to the
//! world point.
//!
//! With `d = X - C` (world point minus camera centre) and `c = M d` (camera coordinates),
//! BRIEF eq. 29 reads `x = x_p - f c_1 / c_3`, `y = y_p - f c_2 / c_3`; here x, y are taken
//! relative to the principal point (`x_p = y_p = 0`). The camera looks along its `-z` axis, so
//! a point is in front of the camera when `c_3 < 0`.
//!
//! `M = R(kappa) R(phi) R(omega)` with the elements of BRIEF eq. 30, including the corrected
//! `m21 = -cos(phi) sin(kappa)` (the study printed `-sin(phi) cos(kappa)`).
//!
//! Note on the study's quoted angles: with x east, y north, z up and eq. 30, the pose
//! `(omega, phi, kappa) = (90, 0, 180)` deg looks *north* with the image turned upside down;
//! the upright south-looking pose the study describes is `(-90, 0, 180)`, the same rotation as
//! `(90, 180, 0)`. [`Pose::canonical`] maps every triple to one with `phi` in [-90, 90].

use nalgebra::{Matrix3, SMatrix, Vector3};

/// Exterior orientation: camera centre and the three angles of BRIEF eq. 30.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Camera centre (XC, YC, ZC), m.
    pub position_m: Vector3<f64>,
    /// Rotation about the x axis, rad.
    pub omega_rad: f64,
    /// Rotation about the once-rotated y axis, rad.
    pub phi_rad: f64,
    /// Rotation about the twice-rotated z axis, rad.
    pub kappa_rad: f64,
}

/// 2x6 Jacobian of the image coordinates with respect to (XC, YC, ZC, omega, phi, kappa).
pub type PoseJacobian = SMatrix<f64, 2, 6>;

/// `R(omega)`, `R(phi)`, `R(kappa)` of BRIEF eq. 30 and their derivatives.
fn factors(omega: f64, phi: f64, kappa: f64) -> [(Matrix3<f64>, Matrix3<f64>); 3] {
    let (so, co) = omega.sin_cos();
    let (sp, cp) = phi.sin_cos();
    let (sk, ck) = kappa.sin_cos();
    let r_o = Matrix3::new(1.0, 0.0, 0.0, 0.0, co, so, 0.0, -so, co);
    let d_o = Matrix3::new(0.0, 0.0, 0.0, 0.0, -so, co, 0.0, -co, -so);
    let r_p = Matrix3::new(cp, 0.0, -sp, 0.0, 1.0, 0.0, sp, 0.0, cp);
    let d_p = Matrix3::new(-sp, 0.0, -cp, 0.0, 0.0, 0.0, cp, 0.0, -sp);
    let r_k = Matrix3::new(ck, sk, 0.0, -sk, ck, 0.0, 0.0, 0.0, 1.0);
    let d_k = Matrix3::new(-sk, ck, 0.0, -ck, -sk, 0.0, 0.0, 0.0, 0.0);
    [(r_o, d_o), (r_p, d_p), (r_k, d_k)]
}

/// The rotation matrix M of BRIEF eq. 30 (world to camera).
pub fn rotation_matrix(omega_rad: f64, phi_rad: f64, kappa_rad: f64) -> Matrix3<f64> {
    let [(r_o, _), (r_p, _), (r_k, _)] = factors(omega_rad, phi_rad, kappa_rad);
    r_k * r_p * r_o
}

/// M and its derivatives with respect to omega, phi and kappa.
pub fn rotation_with_derivatives(
    omega_rad: f64,
    phi_rad: f64,
    kappa_rad: f64,
) -> (Matrix3<f64>, [Matrix3<f64>; 3]) {
    let [(r_o, d_o), (r_p, d_p), (r_k, d_k)] = factors(omega_rad, phi_rad, kappa_rad);
    (
        r_k * r_p * r_o,
        [r_k * r_p * d_o, r_k * d_p * r_o, d_k * r_p * r_o],
    )
}

/// Angles (omega, phi, kappa) of a rotation matrix, phi in [-pi/2, pi/2] (the inverse of
/// BRIEF eq. 30: `m31 = sin phi`, `m32 / m33 = -tan omega`, `m21 / m11 = -tan kappa`).
pub fn angles_from_matrix(m: &Matrix3<f64>) -> (f64, f64, f64) {
    let phi = m[(2, 0)].clamp(-1.0, 1.0).asin();
    let omega = (-m[(2, 1)]).atan2(m[(2, 2)]);
    let kappa = (-m[(1, 0)]).atan2(m[(0, 0)]);
    (omega, phi, kappa)
}

/// Wrap an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut w = a.rem_euclid(t);
    if w > std::f64::consts::PI {
        w -= t;
    }
    w
}

impl Pose {
    /// A pose from the centre (m) and angles in degrees.
    pub fn from_degrees(
        position_m: [f64; 3],
        omega_deg: f64,
        phi_deg: f64,
        kappa_deg: f64,
    ) -> Self {
        Self {
            position_m: Vector3::from(position_m),
            omega_rad: omega_deg.to_radians(),
            phi_rad: phi_deg.to_radians(),
            kappa_rad: kappa_deg.to_radians(),
        }
    }

    /// The pose from a centre and a world-to-camera rotation M.
    pub fn from_matrix(position_m: Vector3<f64>, m: &Matrix3<f64>) -> Self {
        let (omega_rad, phi_rad, kappa_rad) = angles_from_matrix(m);
        Self {
            position_m,
            omega_rad,
            phi_rad,
            kappa_rad,
        }
    }

    /// A pose at `position` looking at `target`, image upright (camera x axis horizontal).
    pub fn looking_at(position: Vector3<f64>, target: Vector3<f64>) -> Option<Self> {
        let view = (target - position).try_normalize(1e-12)?;
        // Camera axes in world coordinates: z_c = -view, x_c horizontal to the right, y_c up.
        let up = Vector3::z();
        let x_c = view.cross(&up).try_normalize(1e-9)?;
        let y_c = (-view).cross(&x_c);
        let z_c = -view;
        let m = Matrix3::from_rows(&[x_c.transpose(), y_c.transpose(), z_c.transpose()]);
        Some(Self::from_matrix(position, &m))
    }

    /// The world-to-camera rotation M (BRIEF eq. 30).
    pub fn rotation(&self) -> Matrix3<f64> {
        rotation_matrix(self.omega_rad, self.phi_rad, self.kappa_rad)
    }

    /// The same rotation with phi in [-pi/2, pi/2] and omega, kappa in (-pi, pi].
    pub fn canonical(&self) -> Self {
        Self::from_matrix(self.position_m, &self.rotation())
    }

    /// Parameters as `[XC, YC, ZC, omega, phi, kappa]` (m, rad).
    pub fn to_params(&self) -> [f64; 6] {
        [
            self.position_m.x,
            self.position_m.y,
            self.position_m.z,
            self.omega_rad,
            self.phi_rad,
            self.kappa_rad,
        ]
    }

    /// The pose from `[XC, YC, ZC, omega, phi, kappa]`.
    pub fn from_params(p: &[f64]) -> Self {
        Self {
            position_m: Vector3::new(p[0], p[1], p[2]),
            omega_rad: p[3],
            phi_rad: p[4],
            kappa_rad: p[5],
        }
    }

    /// Viewing direction (unit, world), the camera's `-z` axis.
    pub fn view_direction(&self) -> Vector3<f64> {
        -self.rotation().row(2).transpose()
    }

    /// Camera coordinates `c = M (X - C)` of a world point.
    pub fn camera_coords(&self, world: &Vector3<f64>) -> Vector3<f64> {
        self.rotation() * (world - self.position_m)
    }

    /// Ideal image-plane coordinates (px, relative to the principal point, y up) of a world point
    /// (BRIEF eq. 29), or `None` when it is not in front of the camera.
    pub fn project(&self, world: &Vector3<f64>, focal_px: f64) -> Option<[f64; 2]> {
        let c = self.camera_coords(world);
        if c.z >= 0.0 {
            return None;
        }
        Some([-focal_px * c.x / c.z, -focal_px * c.y / c.z])
    }

    /// Image coordinates and their Jacobians with respect to the pose parameters
    /// (XC, YC, ZC, omega, phi, kappa) and to the world point (X, Y, Z), from differentiating
    /// BRIEF eq. 29 with M of eq. 30. `None` behind the camera.
    pub fn project_with_jacobian(
        &self,
        world: &Vector3<f64>,
        focal_px: f64,
    ) -> Option<([f64; 2], PoseJacobian, SMatrix<f64, 2, 3>)> {
        let (m, dm) = rotation_with_derivatives(self.omega_rad, self.phi_rad, self.kappa_rad);
        let d = world - self.position_m;
        let c = m * d;
        if c.z >= 0.0 {
            return None;
        }
        let f = focal_px;
        let x = -f * c.x / c.z;
        let y = -f * c.y / c.z;
        // d x / d c = -f [1/c3, 0, -c1/c3^2]; d y / d c = -f [0, 1/c3, -c2/c3^2].
        let iz = 1.0 / c.z;
        let dxdc = Vector3::new(-f * iz, 0.0, f * c.x * iz * iz);
        let dydc = Vector3::new(0.0, -f * iz, f * c.y * iz * iz);
        let mut jp = PoseJacobian::zeros();
        let mut jx = SMatrix::<f64, 2, 3>::zeros();
        // d c / d X = M; d c / d C = -M.
        for k in 0..3 {
            let col = m.column(k);
            let gx = dxdc.dot(&col);
            let gy = dydc.dot(&col);
            jx[(0, k)] = gx;
            jx[(1, k)] = gy;
            jp[(0, k)] = -gx;
            jp[(1, k)] = -gy;
        }
        for (a, dma) in dm.iter().enumerate() {
            let dc = dma * d;
            jp[(0, 3 + a)] = dxdc.dot(&dc);
            jp[(1, 3 + a)] = dydc.dot(&dc);
        }
        Some(([x, y], jp, jx))
    }

    /// The world direction (unit) of the ray through ideal image-plane coordinates `xy`.
    pub fn ray_direction(&self, xy: [f64; 2], focal_px: f64) -> Vector3<f64> {
        // Camera coordinates of the ray: c = (x, y, -f) (then -f c1/c3 = x).
        let c = Vector3::new(xy[0], xy[1], -focal_px);
        (self.rotation().transpose() * c).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_matches_brief_eq_30_elementwise() {
        let (o, p, k) = (0.3_f64, -0.4_f64, 2.1_f64);
        let m = rotation_matrix(o, p, k);
        let (so, co, sp, cp, sk, ck) = (o.sin(), o.cos(), p.sin(), p.cos(), k.sin(), k.cos());
        let e = [
            [cp * ck, co * sk + so * sp * ck, so * sk - co * sp * ck],
            [-cp * sk, co * ck - so * sp * sk, so * ck + co * sp * sk],
            [sp, -so * cp, co * cp],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert!((m[(i, j)] - e[i][j]).abs() < 1e-15, "m{}{}", i + 1, j + 1);
            }
        }
        assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-14);
        let (o2, p2, k2) = angles_from_matrix(&m);
        assert!((o2 - o).abs() < 1e-12 && (p2 - p).abs() < 1e-12 && (k2 - k).abs() < 1e-12);
    }

    #[test]
    fn south_looking_upright_pose() {
        // (-90, 0, 180): looks south; east appears on the left, up appears up.
        let pose = Pose::from_degrees([0.0, 0.0, 0.0], -90.0, 0.0, 180.0);
        assert!((pose.view_direction() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
        let east = pose
            .project(&Vector3::new(10.0, -100.0, 0.0), 1000.0)
            .unwrap();
        assert!(east[0] < 0.0);
        let up = pose
            .project(&Vector3::new(0.0, -100.0, 10.0), 1000.0)
            .unwrap();
        assert!(up[1] > 0.0);
        // The study's quoted (90, 0, 180) looks north.
        let north = Pose::from_degrees([0.0, 0.0, 0.0], 90.0, 0.0, 180.0);
        assert!((north.view_direction() - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
        let la = Pose::looking_at(Vector3::zeros(), Vector3::new(0.0, -100.0, 0.0)).unwrap();
        assert!((la.rotation() - pose.rotation()).norm() < 1e-12);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let pose = Pose::from_degrees([12.0, -7.0, 3.0], -84.0, 4.0, 171.0);
        let f = 18897.6;
        let xw = Vector3::new(40.0, -420.0, 1.5);
        let (_, jp, jx) = pose.project_with_jacobian(&xw, f).unwrap();
        let p0 = pose.to_params();
        for k in 0..6 {
            // Central differences: h = 1e-6 m or rad; the truncation error ~ h^2 |x'''| is
            // far below the 1e-6 relative tolerance used.
            let h = 1e-6;
            let mut pp = p0;
            let mut pm = p0;
            pp[k] += h;
            pm[k] -= h;
            let a = Pose::from_params(&pp).project(&xw, f).unwrap();
            let b = Pose::from_params(&pm).project(&xw, f).unwrap();
            for r in 0..2 {
                let fd = (a[r] - b[r]) / (2.0 * h);
                let scale = jp.column(k).amax().max(1e-3);
                assert!(
                    (fd - jp[(r, k)]).abs() < 1e-6 * scale,
                    "param {k} row {r}: {fd} vs {}",
                    jp[(r, k)]
                );
            }
        }
        for k in 0..3 {
            let h = 1e-5;
            let mut a = xw;
            let mut b = xw;
            a[k] += h;
            b[k] -= h;
            let pa = pose.project(&a, f).unwrap();
            let pb = pose.project(&b, f).unwrap();
            for r in 0..2 {
                let fd = (pa[r] - pb[r]) / (2.0 * h);
                assert!(
                    (fd - jx[(r, k)]).abs() < 1e-6 * jx.amax(),
                    "point {k} row {r}"
                );
            }
        }
    }
}
