//! Wave rays by fourth-order Runge-Kutta integration of the ray equations.
//!
//! For a stationary wave without currents the rays are the characteristics of the eikonal
//! equation `|grad S| = k`: with arc length s and the ray angle theta (counter-clockwise from
//! east),
//!
//! `dx/ds = cos(theta)`, `dy/ds = sin(theta)`,
//! `dtheta/ds = (cos(theta) dk/dy - sin(theta) dk/dx) / k`,
//!
//! i.e. `d(k t)/ds = grad k` with t the unit tangent. Over straight parallel contours this
//! conserves `k sin(theta)` along the contours, which is Snell's law (BRIEF eq. 3). The rays
//! bend towards larger k (shallower water). The medium is k at the grid nodes (BRIEF eq. 1),
//! with its gradient by central differences at the nodes; both are interpolated bilinearly, so
//! the right-hand side is continuous.

use super::RefractionField;

/// The wavenumber field that rays travel through.
#[derive(Debug, Clone)]
pub struct RayMedium {
    x0: f64,
    y0: f64,
    dx: f64,
    dy: f64,
    nx: usize,
    ny: usize,
    k: Vec<f64>,
    kx: Vec<f64>,
    ky: Vec<f64>,
    depth: Vec<f64>,
}

/// Why a ray stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RayEnd {
    /// It left the grid; the last point is on the grid edge.
    LeftGrid,
    /// It reached dry land, no-data or depths below the wet limit (the shoreline).
    Shore,
    /// It ran the maximum number of steps.
    MaxSteps,
}

/// One point of a ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayPoint {
    /// Arc length from the start, m (negative when traced backwards).
    pub s_m: f64,
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Direction of travel, rad counter-clockwise from east.
    pub theta_rad: f64,
    /// Wavenumber, rad/m.
    pub k_per_m: f64,
}

/// A traced ray.
#[derive(Debug, Clone, PartialEq)]
pub struct Ray {
    /// Points from the start, one per step.
    pub points: Vec<RayPoint>,
    /// Why it stopped.
    pub end: RayEnd,
}

/// Ray-tracing knobs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayParams {
    /// Step in arc length, m. Default: 0.25 of the smaller grid spacing
    /// (see [`RayParams::for_field`]).
    pub step_m: f64,
    /// Maximum number of steps. Default 100 000.
    pub max_steps: usize,
}

impl RayParams {
    /// Default parameters for a field: a step of a quarter cell.
    pub fn for_field(field: &RefractionField) -> Self {
        Self {
            step_m: 0.25 * field.spec.dx_m.min(field.spec.dy_m),
            max_steps: 100_000,
        }
    }
}

impl RayMedium {
    /// The medium of a refraction field: its wavenumber over the wet nodes.
    pub fn from_field(field: &RefractionField) -> Self {
        let s = field.spec;
        let (nx, ny) = (s.nx, s.ny);
        let k: Vec<f64> = field
            .wavenumber_per_m
            .iter()
            .zip(field.wet.iter())
            .map(|(&k, &w)| if w { k } else { f64::NAN })
            .collect();
        let depth: Vec<f64> = field.depth_m.iter().copied().collect();
        let mut kx = vec![f64::NAN; nx * ny];
        let mut ky = vec![f64::NAN; nx * ny];
        let d = |c: usize, stride: usize, pos: usize, len: usize, h: f64| -> f64 {
            let lo = (pos > 0 && k[c - stride].is_finite()).then(|| k[c - stride]);
            let hi = (pos + 1 < len && k[c + stride].is_finite()).then(|| k[c + stride]);
            match (lo, hi) {
                (Some(a), Some(b)) => (b - a) / (2.0 * h),
                (Some(a), None) => (k[c] - a) / h,
                (None, Some(b)) => (b - k[c]) / h,
                (None, None) => 0.0,
            }
        };
        for j in 0..ny {
            for i in 0..nx {
                let c = j * nx + i;
                if k[c].is_finite() {
                    kx[c] = d(c, 1, i, nx, s.dx_m);
                    ky[c] = d(c, nx, j, ny, s.dy_m);
                }
            }
        }
        Self {
            x0: s.x0_m,
            y0: s.y0_m,
            dx: s.dx_m,
            dy: s.dy_m,
            nx,
            ny,
            k,
            kx,
            ky,
            depth,
        }
    }

    fn inside(&self, x: f64, y: f64) -> bool {
        let fi = (x - self.x0) / self.dx;
        let fj = (y - self.y0) / self.dy;
        let e = 1e-9;
        fi >= -e && fj >= -e && fi <= (self.nx - 1) as f64 + e && fj <= (self.ny - 1) as f64 + e
    }

    /// k and its gradient at (x, y): `None` outside or in a cell with a dry node.
    pub fn sample(&self, x: f64, y: f64) -> Option<(f64, f64, f64)> {
        if !self.inside(x, y) {
            return None;
        }
        let fi = ((x - self.x0) / self.dx).clamp(0.0, (self.nx - 1) as f64);
        let fj = ((y - self.y0) / self.dy).clamp(0.0, (self.ny - 1) as f64);
        let i0 = (fi.floor() as usize).min(self.nx - 2);
        let j0 = (fj.floor() as usize).min(self.ny - 2);
        let (tx, ty) = (fi - i0 as f64, fj - j0 as f64);
        let c = j0 * self.nx + i0;
        let idx = [c, c + 1, c + self.nx, c + self.nx + 1];
        let w = [
            (1.0 - tx) * (1.0 - ty),
            tx * (1.0 - ty),
            (1.0 - tx) * ty,
            tx * ty,
        ];
        let (mut k, mut gx, mut gy) = (0.0, 0.0, 0.0);
        for q in 0..4 {
            let kk = self.k[idx[q]];
            if !kk.is_finite() {
                return None;
            }
            k += w[q] * kk;
            gx += w[q] * self.kx[idx[q]];
            gy += w[q] * self.ky[idx[q]];
        }
        Some((k, gx, gy))
    }

    /// Bilinear depth at (x, y) over valid nodes, m.
    pub fn depth(&self, x: f64, y: f64) -> Option<f64> {
        if !self.inside(x, y) {
            return None;
        }
        let fi = ((x - self.x0) / self.dx).clamp(0.0, (self.nx - 1) as f64);
        let fj = ((y - self.y0) / self.dy).clamp(0.0, (self.ny - 1) as f64);
        let i0 = (fi.floor() as usize).min(self.nx - 2);
        let j0 = (fj.floor() as usize).min(self.ny - 2);
        let (tx, ty) = (fi - i0 as f64, fj - j0 as f64);
        let c = j0 * self.nx + i0;
        let v = [
            self.depth[c],
            self.depth[c + 1],
            self.depth[c + self.nx],
            self.depth[c + self.nx + 1],
        ];
        let w = [
            (1.0 - tx) * (1.0 - ty),
            tx * (1.0 - ty),
            (1.0 - tx) * ty,
            tx * ty,
        ];
        let mut d = 0.0;
        for q in 0..4 {
            if w[q] == 0.0 {
                continue;
            }
            if !v[q].is_finite() {
                return None;
            }
            d += w[q] * v[q];
        }
        Some(d)
    }

    fn rhs(&self, x: f64, y: f64, th: f64) -> Option<[f64; 3]> {
        let (k, gx, gy) = self.sample(x, y)?;
        let (s, c) = th.sin_cos();
        Some([c, s, (c * gy - s * gx) / k])
    }

    /// Distance along (cos th, sin th) from (x, y) to the grid edge.
    fn distance_to_edge(&self, x: f64, y: f64, th: f64) -> f64 {
        let (s, c) = th.sin_cos();
        let xmax = self.x0 + (self.nx - 1) as f64 * self.dx;
        let ymax = self.y0 + (self.ny - 1) as f64 * self.dy;
        let mut t = f64::INFINITY;
        if c > 0.0 {
            t = t.min((xmax - x) / c);
        } else if c < 0.0 {
            t = t.min((self.x0 - x) / c);
        }
        if s > 0.0 {
            t = t.min((ymax - y) / s);
        } else if s < 0.0 {
            t = t.min((self.y0 - y) / s);
        }
        t.max(0.0)
    }
}

/// Trace a ray from (x, y) in direction `theta_rad` (counter-clockwise from east) with RK4.
///
/// Stops when a stage of the step would sample outside the grid (the last point is then put
/// on the grid edge along the current direction) or in a cell with a dry or no-data node.
/// Returns a ray with at least the start point when the start itself is wet.
pub fn trace_ray(medium: &RayMedium, x: f64, y: f64, theta_rad: f64, params: &RayParams) -> Ray {
    let mut points = Vec::new();
    let Some((k0, _, _)) = medium.sample(x, y) else {
        return Ray {
            points,
            end: if medium.inside(x, y) {
                RayEnd::Shore
            } else {
                RayEnd::LeftGrid
            },
        };
    };
    let h = params.step_m;
    let (mut px, mut py, mut th, mut s) = (x, y, theta_rad, 0.0);
    points.push(RayPoint {
        s_m: 0.0,
        x_m: px,
        y_m: py,
        theta_rad: th,
        k_per_m: k0,
    });
    for _ in 0..params.max_steps {
        let step = (|| {
            let k1 = medium.rhs(px, py, th)?;
            let k2 = medium.rhs(
                px + 0.5 * h * k1[0],
                py + 0.5 * h * k1[1],
                th + 0.5 * h * k1[2],
            )?;
            let k3 = medium.rhs(
                px + 0.5 * h * k2[0],
                py + 0.5 * h * k2[1],
                th + 0.5 * h * k2[2],
            )?;
            let k4 = medium.rhs(px + h * k3[0], py + h * k3[1], th + h * k3[2])?;
            let nxp = px + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            let nyp = py + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
            let nth = th + h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]);
            let (kn, _, _) = medium.sample(nxp, nyp)?;
            Some((nxp, nyp, nth, kn))
        })();
        match step {
            Some((a, b, t, kn)) => {
                px = a;
                py = b;
                th = t;
                s += h;
                points.push(RayPoint {
                    s_m: s,
                    x_m: px,
                    y_m: py,
                    theta_rad: th,
                    k_per_m: kn,
                });
            }
            None => {
                // Near the edge: finish on the edge with a straight partial step when the
                // remaining distance is within one step and the edge is wet there.
                let d = medium.distance_to_edge(px, py, th);
                if d <= 1.01 * h {
                    let (sn, cs) = th.sin_cos();
                    let (ex, ey) = (px + d * cs, py + d * sn);
                    if let Some((ke, _, _)) = medium.sample(ex, ey) {
                        if d > 1e-9 {
                            points.push(RayPoint {
                                s_m: s + d,
                                x_m: ex,
                                y_m: ey,
                                theta_rad: th,
                                k_per_m: ke,
                            });
                        }
                        return Ray {
                            points,
                            end: RayEnd::LeftGrid,
                        };
                    }
                }
                return Ray {
                    points,
                    end: RayEnd::Shore,
                };
            }
        }
    }
    Ray {
        points,
        end: RayEnd::MaxSteps,
    }
}
