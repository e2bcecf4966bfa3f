//! Longuet-Higgins' parametric cubic (BRIEF eq. 27), placed by a rotation and a translation.
//!
//! In the curve's own frame (X along the loop's axis, Y across it):
//!
//! ```text
//! X(mu) = a (3 mu^2 - 1/3),    Y(mu) = b (-mu^3 + 2 mu)          (BRIEF eq. 27)
//! ```
//!
//! The loop is the part `mu in [-sqrt 2, sqrt 2]`. It starts and ends at the crossing point
//! `(17a/3, 0)` (both ends of the loop meet there), passes through the rounded end `(-a/3, 0)` at
//! `mu = 0`, is `l = 6a` long along its axis and `w = 2 (4/3) sqrt(2/3) b` wide (the extreme
//! `|Y|` is reached at `mu = ±sqrt(2/3)`). Changing the sign of `b` gives the same point set
//! (`X` is even and `Y` odd in `mu`), so fits report `a, b > 0`.
//!
//! The placed curve is `C(mu) = (x0, z0) + R(phi) (X(mu), Y(mu))`, with `R(phi)` the rotation by
//! `phi` counter-clockwise from the +x axis (x shoreward, z up). With `a > 0` the direction `phi`
//! points along the axis from the rounded end to the crossing point.

/// `w / b` for the loop: `2 (4/3) sqrt(2/3)` = 2.1773 (BRIEF section 7).
pub const WIDTH_OVER_B: f64 = 2.0 * (4.0 / 3.0) * 0.816_496_580_927_726;

/// `l / a` for the loop: 6 (BRIEF section 7).
pub const LENGTH_OVER_A: f64 = 6.0;

/// The parameter at the loop's ends, `sqrt 2` (both ends meet at the crossing point).
pub const MU_LOOP: f64 = std::f64::consts::SQRT_2;

/// Longuet-Higgins' cubic placed in the x-z plane (BRIEF eq. 27).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LonguetHigginsCubic {
    /// Scale along the axis, m (`l = 6a`).
    pub a_m: f64,
    /// Scale across the axis, m (`w = 2.1773 b`).
    pub b_m: f64,
    /// Direction of the curve frame's X axis, radians counter-clockwise from +x.
    pub phi_rad: f64,
    /// x of the curve frame's origin (a/3 from the rounded end, on the axis), m.
    pub x0_m: f64,
    /// z of the curve frame's origin, m.
    pub z0_m: f64,
}

/// `X/a` of BRIEF eq. 27.
#[inline]
pub fn fx(mu: f64) -> f64 {
    3.0 * mu * mu - 1.0 / 3.0
}

/// `Y/b` of BRIEF eq. 27.
#[inline]
pub fn fy(mu: f64) -> f64 {
    mu * (2.0 - mu * mu)
}

impl LonguetHigginsCubic {
    /// The point in the curve's own frame (X along the axis, Y across), m.
    #[inline]
    pub fn local(&self, mu: f64) -> [f64; 2] {
        [self.a_m * fx(mu), self.b_m * fy(mu)]
    }

    /// The placed point `C(mu)` in the x-z plane, m.
    #[inline]
    pub fn point(&self, mu: f64) -> [f64; 2] {
        let [x, y] = self.local(mu);
        let (s, c) = self.phi_rad.sin_cos();
        [self.x0_m + x * c - y * s, self.z0_m + x * s + y * c]
    }

    /// The loop's crossing point, `(17a/3, 0)` in the curve frame, placed, m.
    pub fn crossing(&self) -> [f64; 2] {
        self.point(MU_LOOP)
    }

    /// The loop's rounded end, `(-a/3, 0)` in the curve frame (`mu = 0`), placed, m.
    pub fn rounded_end(&self) -> [f64; 2] {
        self.point(0.0)
    }

    /// Length of the loop along its axis, `6|a|`, m.
    pub fn length_m(&self) -> f64 {
        LENGTH_OVER_A * self.a_m.abs()
    }

    /// Full width of the loop, `2 (4/3) sqrt(2/3) |b|`, m.
    pub fn width_m(&self) -> f64 {
        WIDTH_OVER_B * self.b_m.abs()
    }

    /// `n` points evenly spaced in `mu` over `[mu_lo, mu_hi]`.
    pub fn sample(&self, mu_lo: f64, mu_hi: f64, n: usize) -> Vec<[f64; 2]> {
        match n {
            0 => Vec::new(),
            1 => vec![self.point(mu_lo)],
            _ => (0..n)
                .map(|i| self.point(mu_lo + (mu_hi - mu_lo) * i as f64 / (n - 1) as f64))
                .collect(),
        }
    }

    /// The parameter of the curve point nearest to `p` with `mu` in `[-mu_max, mu_max]`, found by
    /// sampling `samples` values evenly and refining the best with safeguarded Newton steps on
    /// the squared distance (bisection inside the bracket of neighbouring samples when a Newton
    /// step leaves it). Returns `(mu, squared distance)`.
    pub fn nearest_mu(&self, p: [f64; 2], mu_max: f64, samples: usize) -> (f64, f64) {
        let (s, c) = self.phi_rad.sin_cos();
        let dx = p[0] - self.x0_m;
        let dz = p[1] - self.z0_m;
        // The point in the curve frame.
        let qx = dx * c + dz * s;
        let qy = -dx * s + dz * c;
        nearest_mu_local(self.a_m, self.b_m, qx, qy, mu_max, samples)
    }
}

/// [`LonguetHigginsCubic::nearest_mu`] for a point `(qx, qy)` already in the curve frame.
pub fn nearest_mu_local(
    a: f64,
    b: f64,
    qx: f64,
    qy: f64,
    mu_max: f64,
    samples: usize,
) -> (f64, f64) {
    let n = samples.clamp(3, MAX_SAMPLES);
    let d2 = |mu: f64| {
        let ex = a * fx(mu) - qx;
        let ey = b * fy(mu) - qy;
        ex * ex + ey * ey
    };
    let step = 2.0 * mu_max / (n - 1) as f64;
    let mut ds = [0.0f64; MAX_SAMPLES];
    for (i, d) in ds.iter_mut().enumerate().take(n) {
        *d = d2(-mu_max + step * i as f64);
    }
    // The sampled local minima; refine the best three (two minima of nearly equal depth can
    // be ordered wrongly by the samples).
    let mut cand = [(f64::INFINITY, 0usize); 3];
    for i in 0..n {
        let left = if i > 0 { ds[i - 1] } else { f64::INFINITY };
        let right = if i + 1 < n { ds[i + 1] } else { f64::INFINITY };
        if ds[i] <= left && ds[i] <= right && ds[i] < cand[2].0 {
            cand[2] = (ds[i], i);
            cand.sort_by(|x, y| x.0.total_cmp(&y.0));
        }
    }
    let h = |mu: f64| {
        let ex = a * fx(mu) - qx;
        let ey = b * fy(mu) - qy;
        let xp = a * 6.0 * mu;
        let yp = b * (2.0 - 3.0 * mu * mu);
        let hv = ex * xp + ey * yp;
        let hp = xp * xp + yp * yp + ex * a * 6.0 + ey * b * (-6.0 * mu);
        (hv, hp)
    };
    let mut best = (f64::NAN, f64::INFINITY);
    for &(dbest, k) in cand.iter().filter(|c| c.0.is_finite()) {
        // h(mu) = (1/2) dD/dmu; Newton on h, kept inside the bracket of neighbouring samples.
        let lo = -mu_max + step * k.saturating_sub(1) as f64;
        let hi = (-mu_max + step * (k + 1) as f64).min(mu_max);
        let mu_k = -mu_max + step * k as f64;
        let mut mu = mu_k;
        for _ in 0..30 {
            let (hv, hp) = h(mu);
            let next = if hp > 0.0 {
                mu - hv / hp
            } else {
                mu - hv.signum() * 0.25 * step
            }
            .clamp(lo, hi);
            let done = (next - mu).abs() <= 1e-13 * (1.0 + mu.abs());
            mu = next;
            if done {
                break;
            }
        }
        let d = d2(mu);
        let (m, d) = if d <= dbest { (mu, d) } else { (mu_k, dbest) };
        if d < best.1 {
            best = (m, d);
        }
    }
    best
}

/// Most samples [`nearest_mu_local`] takes.
pub const MAX_SAMPLES: usize = 256;

#[cfg(test)]
mod tests {
    use super::*;

    fn curve() -> LonguetHigginsCubic {
        LonguetHigginsCubic {
            a_m: 0.7,
            b_m: 0.4,
            phi_rad: 0.6,
            x0_m: 2.0,
            z0_m: -1.0,
        }
    }

    #[test]
    fn loop_geometry_matches_brief_section_7() {
        // Checked numerically, not assumed: the ends of the loop meet at (17a/3, 0).
        let c = LonguetHigginsCubic {
            phi_rad: 0.0,
            x0_m: 0.0,
            z0_m: 0.0,
            ..curve()
        };
        let p = c.local(MU_LOOP);
        let q = c.local(-MU_LOOP);
        assert!((p[0] - 17.0 * 0.7 / 3.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        assert!((q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12);
        // Length and width by brute force over the loop.
        let pts = c.sample(-MU_LOOP, MU_LOOP, 200_001);
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &pts {
            xmin = xmin.min(p[0]);
            xmax = xmax.max(p[0]);
            ymin = ymin.min(p[1]);
            ymax = ymax.max(p[1]);
        }
        assert!((xmax - xmin - 6.0 * 0.7).abs() < 1e-9);
        assert!((ymax - ymin - c.width_m()).abs() < 1e-9);
        assert!((WIDTH_OVER_B - 2.177).abs() < 1e-3);
        // l/w = 2.756 a/b.
        assert!((c.length_m() / c.width_m() / (0.7 / 0.4) - 2.756).abs() < 1e-3);
        // b -> -b gives the same point set.
        let m = LonguetHigginsCubic { b_m: -0.4, ..c };
        for mu in [-1.2, -0.3, 0.5, 1.4] {
            let p = c.point(mu);
            let q = m.point(-mu);
            assert!((p[0] - q[0]).abs() < 1e-12 && (p[1] - q[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn nearest_mu_matches_brute_force() {
        let c = curve();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let fine = c.sample(-MU_LOOP, MU_LOOP, 400_001);
        for _ in 0..200 {
            let p = [2.0 + 6.0 * (rnd() - 0.5), -1.0 + 6.0 * (rnd() - 0.5)];
            let (_, d) = c.nearest_mu(p, MU_LOOP, 48);
            let brute = fine
                .iter()
                .map(|q| (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2))
                .fold(f64::INFINITY, f64::min);
            assert!(
                // Never worse than the fine brute-force search, and not better than its
                // discretisation allows (mu step 7e-6).
                d <= brute + 1e-12 && d >= brute - 1e-8,
                "{p:?}: {d} vs {brute}"
            );
        }
    }
}
