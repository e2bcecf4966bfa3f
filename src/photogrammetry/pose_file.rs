//! The pose JSON: written by `surfbreak resect` (CONTRACT.md keys) and read by `project` and
//! `rectify`.
//!
//! Keys: `x_m, y_m, z_m, omega_deg, phi_deg, kappa_deg, rms_px, sigma` (an object with the
//! standard deviations `x_m, y_m, z_m, omega_deg, phi_deg, kappa_deg`), `condition_number,
//! warnings` (strings `code: message`), and beside them `covariance` (6x6, row-major over
//! x, y, z in m and omega, phi, kappa in rad), `sigma0_px, n_points, fixed_position,
//! weakest_direction, start, iterations, residuals`.

use std::path::Path;

use nalgebra::SMatrix;
use serde::Deserialize;
use serde_json::{Value, json};

use super::PhotogrammetryError;
use super::collinearity::Pose;
use super::resect::{ControlPoint, Resection};

/// The pose JSON of a resection (CONTRACT.md `resect`).
pub fn resection_json(r: &Resection, gcps: &[ControlPoint]) -> Value {
    let p = &r.pose;
    let cov: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..6).map(|j| r.covariance[(i, j)]).collect())
        .collect();
    let residuals: Vec<Value> = gcps
        .iter()
        .zip(&r.residuals_px)
        .zip(&r.weights)
        .map(|((g, res), w)| json!({"id": g.id, "du_px": res[0], "dv_px": res[1], "weight": w}))
        .collect();
    let finite = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "x_m": p.position_m.x,
        "y_m": p.position_m.y,
        "z_m": p.position_m.z,
        "omega_deg": p.omega_rad.to_degrees(),
        "phi_deg": p.phi_rad.to_degrees(),
        "kappa_deg": p.kappa_rad.to_degrees(),
        "rms_px": r.rms_px,
        "sigma": {
            "x_m": r.sigma[0],
            "y_m": r.sigma[1],
            "z_m": r.sigma[2],
            "omega_deg": r.sigma[3].to_degrees(),
            "phi_deg": r.sigma[4].to_degrees(),
            "kappa_deg": r.sigma[5].to_degrees(),
        },
        "condition_number": finite(r.condition_number),
        "warnings": r.warnings,
        "weakest_direction": {
            "vector": r.weakest.vector,
            "parameters": ["x_m", "y_m", "z_m", "omega_scene_m", "phi_scene_m", "kappa_scene_m"],
            "position_share": r.weakest.position_share,
            "camera_axes": {
                "line_of_sight": r.weakest.camera_axes[0],
                "sideways": r.weakest.camera_axes[1],
                "image_vertical": r.weakest.camera_axes[2],
            },
            "sigma_m": finite(r.weakest.sigma_m),
            "description": r.weakest.description,
        },
        "covariance": cov,
        "covariance_units": "x, y, z in m; omega, phi, kappa in rad",
        "sigma0_px": r.sigma0_px,
        "n_points": r.n_points,
        "fixed_position": r.fixed_position,
        "start": r.start,
        "iterations": r.iterations,
        "residuals": residuals,
    })
}

#[derive(Deserialize)]
struct RawPose {
    x_m: f64,
    y_m: f64,
    z_m: f64,
    omega_deg: f64,
    phi_deg: f64,
    kappa_deg: f64,
    covariance: Option<Vec<Vec<f64>>>,
}

/// A pose read from JSON, with its covariance when present.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseRecord {
    /// The pose.
    pub pose: Pose,
    /// 6x6 covariance (m, rad), when the file has one.
    pub covariance: Option<SMatrix<f64, 6, 6>>,
}

/// Parse a pose JSON text; `name` is used in messages.
pub fn parse_pose(text: &str, name: &str) -> Result<PoseRecord, PhotogrammetryError> {
    let raw: RawPose = serde_json::from_str(text)
        .map_err(|e| PhotogrammetryError::invalid(name, format!("malformed pose JSON: {e}")))?;
    let vals = [
        raw.x_m,
        raw.y_m,
        raw.z_m,
        raw.omega_deg,
        raw.phi_deg,
        raw.kappa_deg,
    ];
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(PhotogrammetryError::invalid(name, "non-finite pose value"));
    }
    let covariance = match raw.covariance {
        None => None,
        Some(rows) => {
            if rows.len() != 6 || rows.iter().any(|r| r.len() != 6) {
                return Err(PhotogrammetryError::invalid(
                    format!("{name}: key `covariance`"),
                    "expected a 6x6 array",
                ));
            }
            let m = SMatrix::<f64, 6, 6>::from_fn(|i, j| rows[i][j]);
            if !m.iter().all(|v| v.is_finite()) {
                return Err(PhotogrammetryError::invalid(
                    format!("{name}: key `covariance`"),
                    "non-finite value",
                ));
            }
            Some(m)
        }
    };
    Ok(PoseRecord {
        pose: Pose::from_degrees(
            [raw.x_m, raw.y_m, raw.z_m],
            raw.omega_deg,
            raw.phi_deg,
            raw.kappa_deg,
        ),
        covariance,
    })
}

/// Read a pose JSON file.
pub fn read_pose(path: &Path) -> Result<PoseRecord, PhotogrammetryError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            PhotogrammetryError::invalid(path.display().to_string(), format!("cannot open: {e}"))
        } else {
            PhotogrammetryError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            }
        }
    })?;
    parse_pose(&text, &path.display().to_string())
}
