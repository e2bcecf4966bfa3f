//! Closed-form pose estimates for a calibrated camera: the direct linear transform (DLT) and
//! EPnP (Lepetit, Moreno-Noguer and Fua 2009, "EPnP: An accurate O(n) solution to the PnP
//! problem", IJCV 81, 155-166, doi:10.1007/s11263-008-0152-6) with its Gauss-Newton refinement
//! of the null-space coefficients. Both serve as starting points for the resection, and EPnP
//! is the *standard perspective-n-point solution* the resection is compared with.
//!
//! Both work in the computer-vision camera frame (x right, y down, z forward), with normalised
//! coordinates `q = (x / f, -y / f)` from the ideal image-plane coordinates of
//! [`collinearity`](super::collinearity). Its rotation is `R_cv = diag(1, -1, -1) M`.

use nalgebra::{DMatrix, Matrix3, Matrix4, SMatrix, SVector, Vector3};

use super::collinearity::Pose;

const FLIP: Matrix3<f64> = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);

/// Convert a computer-vision pose `X_cv = R X + t` to a photogrammetric [`Pose`].
pub fn pose_from_cv(r: &Matrix3<f64>, t: &Vector3<f64>) -> Pose {
    let c = -(r.transpose() * t);
    Pose::from_matrix(c, &(FLIP * r))
}

/// Normalised computer-vision coordinates of ideal image-plane coordinates.
fn normalised(xy: &[f64; 2], focal_px: f64) -> [f64; 2] {
    [xy[0] / focal_px, -xy[1] / focal_px]
}

/// Sum of squared reprojection errors (px^2) of a pose, from the central projection whether
/// or not a point is in front of the camera (so that a candidate pose with a point behind it
/// is still ranked; the resection rejects such points afterwards).
pub fn reprojection_sse(pose: &Pose, world: &[Vector3<f64>], image: &[[f64; 2]], f: f64) -> f64 {
    let mut s = 0.0;
    for (w, o) in world.iter().zip(image) {
        let c = pose.camera_coords(w);
        if c.z == 0.0 {
            return f64::INFINITY;
        }
        s += (-f * c.x / c.z - o[0]).powi(2) + (-f * c.y / c.z - o[1]).powi(2);
    }
    s
}

/// Rotation and translation `b = R a + t` best aligning two point sets (Umeyama without scale).
fn absolute_orientation(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> (Matrix3<f64>, Vector3<f64>) {
    let n = a.len() as f64;
    let ca = a.iter().sum::<Vector3<f64>>() / n;
    let cb = b.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (p, q) in a.iter().zip(b) {
        h += (q - cb) * (p - ca).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let d = (u * vt).determinant().signum();
    let r = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * vt;
    (r, cb - r * ca)
}

/// Orientation of a camera at a known centre from at least 2 (better 3) bearings: the
/// rotation best aligning the world directions `X - C` with the image rays (Wahba's problem,
/// solved by SVD).
pub fn orientation_from_bearings(
    centre: &Vector3<f64>,
    world: &[Vector3<f64>],
    image: &[[f64; 2]],
    f: f64,
) -> Option<Pose> {
    let mut h = Matrix3::zeros();
    for (w, o) in world.iter().zip(image) {
        let dw = (w - centre).try_normalize(1e-12)?;
        let q = normalised(o, f);
        let dc = Vector3::new(q[0], q[1], 1.0).normalize();
        h += dc * dw.transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let d = (u * vt).determinant().signum();
    let r = u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * vt;
    Some(Pose::from_matrix(*centre, &(FLIP * r)))
}

/// The DLT: the 3x4 projection matrix by linear least squares on Hartley-normalised points,
/// then the nearest rotation and the centre. Needs at least 6 points not all in one plane.
pub fn dlt(world: &[Vector3<f64>], image: &[[f64; 2]], f: f64) -> Option<Pose> {
    let n = world.len();
    if n < 6 {
        return None;
    }
    let q: Vec<[f64; 2]> = image.iter().map(|o| normalised(o, f)).collect();
    // Normalisation (Hartley): centroid to 0, mean distance sqrt(3) (world), sqrt(2) (image).
    let cw = world.iter().sum::<Vector3<f64>>() / n as f64;
    let sw = world.iter().map(|w| (w - cw).norm()).sum::<f64>() / n as f64 / 3f64.sqrt();
    let ci = [
        q.iter().map(|p| p[0]).sum::<f64>() / n as f64,
        q.iter().map(|p| p[1]).sum::<f64>() / n as f64,
    ];
    let si = q
        .iter()
        .map(|p| ((p[0] - ci[0]).powi(2) + (p[1] - ci[1]).powi(2)).sqrt())
        .sum::<f64>()
        / n as f64
        / 2f64.sqrt();
    if sw <= 0.0 || si <= 0.0 {
        return None;
    }
    let mut a = DMatrix::<f64>::zeros(2 * n, 12);
    for i in 0..n {
        let x = (world[i] - cw) / sw;
        let xh = [x.x, x.y, x.z, 1.0];
        let u = (q[i][0] - ci[0]) / si;
        let v = (q[i][1] - ci[1]) / si;
        for k in 0..4 {
            a[(2 * i, k)] = xh[k];
            a[(2 * i, 8 + k)] = -u * xh[k];
            a[(2 * i + 1, 4 + k)] = xh[k];
            a[(2 * i + 1, 8 + k)] = -v * xh[k];
        }
    }
    let ata = a.transpose() * &a;
    let eig = ata.symmetric_eigen();
    let (imin, _) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))?;
    let h: Vec<f64> = eig.eigenvectors.column(imin).iter().copied().collect();
    let pn = SMatrix::<f64, 3, 4>::from_row_slice(&h);
    // Denormalise: P = Ti^-1 Pn Tw.
    let ti_inv = Matrix3::new(si, 0.0, ci[0], 0.0, si, ci[1], 0.0, 0.0, 1.0);
    let mut tw = Matrix4::identity() / sw;
    tw[(3, 3)] = 1.0;
    for k in 0..3 {
        tw[(k, 3)] = -cw[k] / sw;
    }
    let mut p = ti_inv * pn * tw;
    let mut a3 = p.fixed_view::<3, 3>(0, 0).into_owned();
    if a3.determinant() < 0.0 {
        p = -p;
        a3 = -a3;
    }
    let svd = a3.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let scale = svd.singular_values.mean();
    if scale <= 0.0 || !scale.is_finite() {
        return None;
    }
    let r = u * vt;
    let t = p.column(3).into_owned() / scale;
    let pose = pose_from_cv(&r, &t);
    // Points must be in front; otherwise the configuration is degenerate for the DLT.
    let front = world
        .iter()
        .filter(|w| pose.camera_coords(w).z < 0.0)
        .count();
    (front * 2 > n).then_some(pose)
}

/// EPnP with the Gauss-Newton refinement of the four null-space coefficients (Lepetit et al.
/// 2009, sections 3.3-3.4), choosing the best of the N = 1, 2, 3 initialisations by
/// reprojection error. Needs at least 4 points not all in one plane (near-planar sets work
/// with a loss of accuracy).
pub fn epnp(world: &[Vector3<f64>], image: &[[f64; 2]], f: f64) -> Option<Pose> {
    let n = world.len();
    if n < 4 {
        return None;
    }
    let q: Vec<[f64; 2]> = image.iter().map(|o| normalised(o, f)).collect();
    // Control points: centroid and the principal axes.
    let c0 = world.iter().sum::<Vector3<f64>>() / n as f64;
    let mut cov = Matrix3::zeros();
    for w in world {
        cov += (w - c0) * (w - c0).transpose();
    }
    cov /= n as f64;
    let eig = cov.symmetric_eigen();
    let mut cw = [c0; 4];
    for k in 0..3 {
        let lam = eig.eigenvalues[k].max(0.0).sqrt();
        if lam <= 1e-12 * eig.eigenvalues.amax().sqrt() {
            return None;
        }
        cw[k + 1] = c0 + eig.eigenvectors.column(k) * lam;
    }
    let basis = Matrix3::from_columns(&[cw[1] - c0, cw[2] - c0, cw[3] - c0]);
    let binv = basis.try_inverse()?;
    let alphas: Vec<[f64; 4]> = world
        .iter()
        .map(|w| {
            let a = binv * (w - c0);
            [1.0 - a.x - a.y - a.z, a.x, a.y, a.z]
        })
        .collect();
    let mut m = DMatrix::<f64>::zeros(2 * n, 12);
    for i in 0..n {
        for j in 0..4 {
            let a = alphas[i][j];
            m[(2 * i, 3 * j)] = a;
            m[(2 * i, 3 * j + 2)] = -a * q[i][0];
            m[(2 * i + 1, 3 * j + 1)] = a;
            m[(2 * i + 1, 3 * j + 2)] = -a * q[i][1];
        }
    }
    let mtm = m.transpose() * &m;
    let e = mtm.symmetric_eigen();
    let mut order: Vec<usize> = (0..12).collect();
    order.sort_by(|a, b| e.eigenvalues[*a].total_cmp(&e.eigenvalues[*b]));
    let v: Vec<SVector<f64, 12>> = (0..4)
        .map(|k| SVector::<f64, 12>::from_iterator(e.eigenvectors.column(order[k]).iter().copied()))
        .collect();
    // L (6 x 10) and rho (6) from the distances between control points.
    let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
    let mut l = SMatrix::<f64, 6, 10>::zeros();
    let mut rho = SVector::<f64, 6>::zeros();
    for (r, &(i, j)) in pairs.iter().enumerate() {
        let dv: Vec<Vector3<f64>> = v
            .iter()
            .map(|vk| {
                Vector3::new(
                    vk[3 * i] - vk[3 * j],
                    vk[3 * i + 1] - vk[3 * j + 1],
                    vk[3 * i + 2] - vk[3 * j + 2],
                )
            })
            .collect();
        let row = [
            dv[0].dot(&dv[0]),
            2.0 * dv[0].dot(&dv[1]),
            dv[1].dot(&dv[1]),
            2.0 * dv[0].dot(&dv[2]),
            2.0 * dv[1].dot(&dv[2]),
            dv[2].dot(&dv[2]),
            2.0 * dv[0].dot(&dv[3]),
            2.0 * dv[1].dot(&dv[3]),
            2.0 * dv[2].dot(&dv[3]),
            dv[3].dot(&dv[3]),
        ];
        for (k, x) in row.iter().enumerate() {
            l[(r, k)] = *x;
        }
        rho[r] = (cw[i] - cw[j]).norm_squared();
    }
    let ls = |cols: &[usize]| -> Option<Vec<f64>> {
        let mut a = DMatrix::<f64>::zeros(6, cols.len());
        for (c, &k) in cols.iter().enumerate() {
            for r in 0..6 {
                a[(r, c)] = l[(r, k)];
            }
        }
        let b = nalgebra::DVector::from_column_slice(rho.as_slice());
        let x = a.svd(true, true).solve(&b, 1e-14).ok()?;
        Some(x.iter().copied().collect())
    };
    let mut candidates: Vec<[f64; 4]> = Vec::new();
    if let Some(b) = ls(&[0, 1, 3, 6]) {
        let (b1, s) = if b[0] < 0.0 {
            ((-b[0]).sqrt(), -1.0)
        } else {
            (b[0].sqrt(), 1.0)
        };
        if b1 > 0.0 {
            candidates.push([b1, s * b[1] / b1, s * b[2] / b1, s * b[3] / b1]);
        }
    }
    let two = |b: &[f64]| -> (f64, f64) {
        let (mut b1, b2);
        if b[0] < 0.0 {
            b1 = (-b[0]).sqrt();
            b2 = if b[2] < 0.0 { (-b[2]).sqrt() } else { 0.0 };
        } else {
            b1 = b[0].sqrt();
            b2 = if b[2] > 0.0 { b[2].sqrt() } else { 0.0 };
        }
        if b[1] < 0.0 {
            b1 = -b1;
        }
        (b1, b2)
    };
    if let Some(b) = ls(&[0, 1, 2]) {
        let (b1, b2) = two(&b);
        candidates.push([b1, b2, 0.0, 0.0]);
    }
    if let Some(b) = ls(&[0, 1, 2, 3, 4]) {
        let (b1, b2) = two(&b);
        let b3 = if b1 != 0.0 { b[3] / b1 } else { 0.0 };
        candidates.push([b1, b2, b3, 0.0]);
    }
    let mut best: Option<(f64, Pose)> = None;
    for beta0 in candidates {
        let beta = gauss_newton_betas(&l, &rho, beta0);
        let Some(pose) = pose_from_betas(&beta, &v, &alphas, world) else {
            continue;
        };
        let err = reprojection_sse(&pose, world, image, f);
        if err.is_finite() && best.as_ref().is_none_or(|(e0, _)| err < *e0) {
            best = Some((err, pose));
        }
    }
    best.map(|(_, p)| p)
}

fn beta_products(b: &[f64; 4]) -> [f64; 10] {
    [
        b[0] * b[0],
        b[0] * b[1],
        b[1] * b[1],
        b[0] * b[2],
        b[1] * b[2],
        b[2] * b[2],
        b[0] * b[3],
        b[1] * b[3],
        b[2] * b[3],
        b[3] * b[3],
    ]
}

/// Five Gauss-Newton steps on `sum_r (L_r . products(beta) - rho_r)^2` (Lepetit et al. 2009,
/// eq. 15).
fn gauss_newton_betas(l: &SMatrix<f64, 6, 10>, rho: &SVector<f64, 6>, mut b: [f64; 4]) -> [f64; 4] {
    for _ in 0..5 {
        let mut jac = SMatrix::<f64, 6, 4>::zeros();
        let mut res = SVector::<f64, 6>::zeros();
        let p = beta_products(&b);
        for r in 0..6 {
            let lr = |k: usize| l[(r, k)];
            res[r] = rho[r] - (0..10).map(|k| lr(k) * p[k]).sum::<f64>();
            jac[(r, 0)] = 2.0 * lr(0) * b[0] + lr(1) * b[1] + lr(3) * b[2] + lr(6) * b[3];
            jac[(r, 1)] = lr(1) * b[0] + 2.0 * lr(2) * b[1] + lr(4) * b[2] + lr(7) * b[3];
            jac[(r, 2)] = lr(3) * b[0] + lr(4) * b[1] + 2.0 * lr(5) * b[2] + lr(8) * b[3];
            jac[(r, 3)] = lr(6) * b[0] + lr(7) * b[1] + lr(8) * b[2] + 2.0 * lr(9) * b[3];
        }
        let Some(inv) = (jac.transpose() * jac).try_inverse() else {
            break;
        };
        let d = inv * jac.transpose() * res;
        for k in 0..4 {
            b[k] += d[k];
        }
    }
    b
}

fn pose_from_betas(
    beta: &[f64; 4],
    v: &[SVector<f64, 12>],
    alphas: &[[f64; 4]],
    world: &[Vector3<f64>],
) -> Option<Pose> {
    let mut x = SVector::<f64, 12>::zeros();
    for k in 0..4 {
        x += v[k] * beta[k];
    }
    let cc: Vec<Vector3<f64>> = (0..4)
        .map(|j| Vector3::new(x[3 * j], x[3 * j + 1], x[3 * j + 2]))
        .collect();
    let mut pc: Vec<Vector3<f64>> = alphas
        .iter()
        .map(|a| cc[0] * a[0] + cc[1] * a[1] + cc[2] * a[2] + cc[3] * a[3])
        .collect();
    let zsum: f64 = pc.iter().map(|p| p.z).sum();
    if zsum < 0.0 {
        for p in &mut pc {
            *p = -*p;
        }
    }
    if !pc.iter().all(|p| p.iter().all(|c| c.is_finite())) {
        return None;
    }
    let (r, t) = absolute_orientation(world, &pc);
    Some(pose_from_cv(&r, &t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> (Pose, Vec<Vector3<f64>>, Vec<[f64; 2]>, f64) {
        let pose = Pose::from_degrees([5.0, 3.0, 20.0], -70.0, 6.0, 175.0);
        let f = 1500.0;
        let mut world = Vec::new();
        for i in 0..10 {
            let t = i as f64;
            world.push(Vector3::new(
                -30.0 + 7.0 * t,
                -150.0 - 13.0 * (t * 1.7).sin() - 4.0 * t,
                3.0 * (t * 0.9).cos() + 0.5 * t,
            ));
        }
        let image = world.iter().map(|w| pose.project(w, f).unwrap()).collect();
        (pose, world, image, f)
    }

    #[test]
    fn dlt_and_epnp_exact_on_noise_free_data() {
        let (truth, world, image, f) = scene();
        for pose in [
            dlt(&world, &image, f).unwrap(),
            epnp(&world, &image, f).unwrap(),
        ] {
            assert!(
                (pose.position_m - truth.position_m).norm() < 1e-6,
                "{pose:?}"
            );
            assert!((pose.rotation() - truth.rotation()).norm() < 1e-8);
        }
        let o = orientation_from_bearings(&truth.position_m, &world, &image, f).unwrap();
        assert!((o.rotation() - truth.rotation()).norm() < 1e-10);
    }
}
