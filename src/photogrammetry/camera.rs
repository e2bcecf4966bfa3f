//! The camera's interior orientation: pixels to image-plane coordinates, focal length,
//! principal point and radial lens distortion; and the `CAMERA.toml` file (CONTRACT.md).
//!
//! Pixel coordinates `(u, v)`: u to the right, v down, origin at the top-left corner of the
//! top-left pixel (so the centre of a `W x H` frame is `(W/2, H/2)`). Image-plane coordinates
//! `(x, y)` of the collinearity equations (BRIEF eq. 29) are in pixels, relative to the principal
//! point, with x to the right and y *up*: `x = u - u_p`, `y = v_p - v`.
//!
//! Radial distortion (optional, Brown's model with two terms), on the radius normalised by the
//! focal length, `r^2 = (x_u^2 + y_u^2) / f^2`:
//! `x_d = x_u (1 + k1 r^2 + k2 r^4)`, likewise y. Observed (digitised) pixels are distorted;
//! [`Camera::undistort`] inverts the model by Newton's method on the radius, for rectification.

use std::path::Path;

use serde::Deserialize;

use super::PhotogrammetryError;

/// The camera's interior orientation (all lengths in pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Frame width, px.
    pub width_px: f64,
    /// Frame height, px.
    pub height_px: f64,
    /// Principal distance (focal length), px.
    pub focal_px: f64,
    /// Principal point `[u, v]`, px (default: the frame centre).
    pub principal_px: [f64; 2],
    /// First radial distortion coefficient (dimensionless, on r normalised by f). Default 0.
    pub k1: f64,
    /// Second radial distortion coefficient. Default 0.
    pub k2: f64,
}

/// A rough starting pose from `CAMERA.toml`'s `[guess]` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseGuess {
    /// Approximate camera centre `[x, y, z]`, m.
    pub position_m: [f64; 3],
    /// A world point near the middle of the view `[x, y, z]`, m.
    pub look_at_m: [f64; 3],
}

/// `CAMERA.toml` as written (CONTRACT.md); unknown keys are errors.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCamera {
    /// Frame width, px.
    pub width_px: f64,
    /// Frame height, px.
    pub height_px: f64,
    /// Focal length in pixels (or give `focal_mm` and `pixel_pitch_mm`).
    pub focal_px: Option<f64>,
    /// Focal length in millimetres (needs `pixel_pitch_mm`).
    pub focal_mm: Option<f64>,
    /// Size of one pixel on the film or sensor, mm (e.g. 25.4 / 2400 for a 2400 dpi scan).
    pub pixel_pitch_mm: Option<f64>,
    /// Principal point `[u, v]`, px; default the frame centre.
    pub principal_px: Option<[f64; 2]>,
    /// Radial distortion k1.
    pub k1: Option<f64>,
    /// Radial distortion k2.
    pub k2: Option<f64>,
    /// Optional starting pose.
    pub guess: Option<RawGuess>,
}

/// `[guess]` in `CAMERA.toml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGuess {
    /// Approximate camera centre, m.
    pub position_m: [f64; 3],
    /// A point near the middle of the view, m.
    pub look_at_m: [f64; 3],
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> PhotogrammetryError {
    PhotogrammetryError::InvalidInput {
        field: field.into(),
        message: message.into(),
    }
}

impl RawCamera {
    /// Validate and resolve units; `file` names the source in error messages.
    pub fn resolve(&self, file: &str) -> Result<(Camera, Option<PoseGuess>), PhotogrammetryError> {
        let key = |k: &str| format!("{file}: key `{k}`");
        let positive = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(invalid(
                    key(k),
                    format!("expected a positive number, got {v}"),
                ))
            }
        };
        let width_px = positive("width_px", self.width_px)?;
        let height_px = positive("height_px", self.height_px)?;
        let focal_px = match (self.focal_px, self.focal_mm, self.pixel_pitch_mm) {
            (Some(f), None, _) => positive("focal_px", f)?,
            (None, Some(fmm), Some(pitch)) => {
                positive("focal_mm", fmm)? / positive("pixel_pitch_mm", pitch)?
            }
            (None, Some(_), None) => {
                return Err(invalid(
                    key("pixel_pitch_mm"),
                    "missing: `focal_mm` needs `pixel_pitch_mm` (mm per pixel)",
                ));
            }
            (Some(_), Some(_), _) => {
                return Err(invalid(
                    key("focal_mm"),
                    "give either `focal_px` or `focal_mm`, not both",
                ));
            }
            (None, None, _) => {
                return Err(invalid(
                    key("focal_px"),
                    "missing: give `focal_px`, or `focal_mm` with `pixel_pitch_mm`",
                ));
            }
        };
        let principal_px = match self.principal_px {
            Some(p) => {
                if !(p[0].is_finite() && p[1].is_finite()) {
                    return Err(invalid(key("principal_px"), "expected two finite numbers"));
                }
                p
            }
            None => [width_px / 2.0, height_px / 2.0],
        };
        let finite = |k: &str, v: Option<f64>| match v {
            None => Ok(0.0),
            Some(v) if v.is_finite() => Ok(v),
            Some(v) => Err(invalid(
                key(k),
                format!("expected a finite number, got {v}"),
            )),
        };
        let k1 = finite("k1", self.k1)?;
        let k2 = finite("k2", self.k2)?;
        let guess = match &self.guess {
            None => None,
            Some(g) => {
                if !g
                    .position_m
                    .iter()
                    .chain(&g.look_at_m)
                    .all(|v| v.is_finite())
                {
                    return Err(invalid(key("guess"), "expected finite coordinates"));
                }
                let d: f64 = (0..3)
                    .map(|i| (g.look_at_m[i] - g.position_m[i]).powi(2))
                    .sum();
                if d.sqrt() < 1e-6 {
                    return Err(invalid(
                        key("guess.look_at_m"),
                        "must differ from `guess.position_m`",
                    ));
                }
                Some(PoseGuess {
                    position_m: g.position_m,
                    look_at_m: g.look_at_m,
                })
            }
        };
        Ok((
            Camera {
                width_px,
                height_px,
                focal_px,
                principal_px,
                k1,
                k2,
            },
            guess,
        ))
    }
}

/// Read and validate `CAMERA.toml`. A malformed file is bad input naming the key.
pub fn read_camera(path: &Path) -> Result<(Camera, Option<PoseGuess>), PhotogrammetryError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            invalid(&file, format!("cannot open: {e}"))
        } else {
            PhotogrammetryError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            }
        }
    })?;
    let raw: RawCamera =
        toml::from_str(&text).map_err(|e| invalid(&file, format!("malformed camera file: {e}")))?;
    raw.resolve(&file)
}

impl Camera {
    /// A camera without distortion, principal point at the frame centre.
    pub fn new(width_px: f64, height_px: f64, focal_px: f64) -> Self {
        Self {
            width_px,
            height_px,
            focal_px,
            principal_px: [width_px / 2.0, height_px / 2.0],
            k1: 0.0,
            k2: 0.0,
        }
    }

    /// Whether a pixel lies inside the frame `[0, W] x [0, H]`.
    pub fn in_frame(&self, u: f64, v: f64) -> bool {
        (0.0..=self.width_px).contains(&u) && (0.0..=self.height_px).contains(&v)
    }

    /// Pixel to (distorted) image-plane coordinates, px, y up.
    pub fn pixel_to_image(&self, u: f64, v: f64) -> [f64; 2] {
        [u - self.principal_px[0], self.principal_px[1] - v]
    }

    /// (Distorted) image-plane coordinates to pixel.
    pub fn image_to_pixel(&self, x: f64, y: f64) -> [f64; 2] {
        [x + self.principal_px[0], self.principal_px[1] - y]
    }

    fn has_distortion(&self) -> bool {
        self.k1 != 0.0 || self.k2 != 0.0
    }

    /// Apply radial distortion to ideal image-plane coordinates.
    pub fn distort(&self, xy: [f64; 2]) -> [f64; 2] {
        if !self.has_distortion() {
            return xy;
        }
        let r2 = (xy[0] * xy[0] + xy[1] * xy[1]) / (self.focal_px * self.focal_px);
        let s = 1.0 + self.k1 * r2 + self.k2 * r2 * r2;
        [xy[0] * s, xy[1] * s]
    }

    /// Remove radial distortion from observed image-plane coordinates (Newton's method on the
    /// normalised radius, to 1e-15 relative). `None` when the model is not invertible there
    /// (the distorted radius is not reached by any undistorted radius on the monotonic branch).
    pub fn undistort(&self, xy: [f64; 2]) -> Option<[f64; 2]> {
        if !self.has_distortion() {
            return Some(xy);
        }
        let f = self.focal_px;
        let rd = (xy[0] * xy[0] + xy[1] * xy[1]).sqrt() / f;
        if rd == 0.0 {
            return Some(xy);
        }
        // Solve g(r) = r (1 + k1 r^2 + k2 r^4) - rd = 0.
        let mut r = rd;
        for _ in 0..50 {
            let r2 = r * r;
            let g = r * (1.0 + self.k1 * r2 + self.k2 * r2 * r2) - rd;
            let dg = 1.0 + 3.0 * self.k1 * r2 + 5.0 * self.k2 * r2 * r2;
            if dg <= 0.0 {
                return None;
            }
            let step = g / dg;
            r -= step;
            if step.abs() <= 1e-15 * r.abs().max(1e-300) {
                break;
            }
        }
        let r2 = r * r;
        let g = r * (1.0 + self.k1 * r2 + self.k2 * r2 * r2) - rd;
        if !r.is_finite() || r < 0.0 || g.abs() > 1e-9 * rd.max(1e-12) {
            return None;
        }
        let s = r / rd;
        Some([xy[0] * s, xy[1] * s])
    }

    /// Observed pixel to ideal (undistorted) image-plane coordinates.
    pub fn pixel_to_ideal(&self, u: f64, v: f64) -> Option<[f64; 2]> {
        self.undistort(self.pixel_to_image(u, v))
    }

    /// Ideal image-plane coordinates to the observed (distorted) pixel.
    pub fn ideal_to_pixel(&self, xy: [f64; 2]) -> [f64; 2] {
        let d = self.distort(xy);
        self.image_to_pixel(d[0], d[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distortion_inverts() {
        let mut c = Camera::new(3000.0, 2000.0, 2500.0);
        c.k1 = -0.12;
        c.k2 = 0.03;
        for &(x, y) in &[(0.0, 0.0), (1400.0, -950.0), (-3.0, 700.0), (1499.0, 999.0)] {
            let d = c.distort([x, y]);
            let u = c.undistort(d).unwrap();
            assert!((u[0] - x).abs() < 1e-9 && (u[1] - y).abs() < 1e-9, "{u:?}");
        }
    }

    #[test]
    fn camera_file_units_and_errors() {
        let raw: RawCamera = toml::from_str(
            "width_px = 3402\nheight_px = 2268\nfocal_mm = 200.0\npixel_pitch_mm = 0.01\n",
        )
        .unwrap();
        let (c, g) = raw.resolve("cam").unwrap();
        assert!((c.focal_px - 20000.0).abs() < 1e-9);
        assert_eq!(c.principal_px, [1701.0, 1134.0]);
        assert!(g.is_none());
        let e = toml::from_str::<RawCamera>("width_px = 1\nheight_px = 1\nfocal = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("focal"), "{e}");
        let raw: RawCamera =
            toml::from_str("width_px = 100\nheight_px = 100\nfocal_mm = 20\n").unwrap();
        let e = raw.resolve("cam").unwrap_err().to_string();
        assert!(e.contains("pixel_pitch_mm"), "{e}");
    }
}
