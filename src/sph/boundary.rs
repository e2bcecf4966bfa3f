//! Walls: dynamic boundary particles (Crespo et al. 2007, REFERENCES.md 5.6; the default),
//! the study's ghost Lennard-Jones walls (BRIEF eq. 20) and normal/tangential walls (eq. 21),
//! whose pair forces live in [`crate::sph::equations::rates`], and boundaries that move on a
//! prescribed path (the wavemaker of issue 6).

/// A prescribed motion of a group of boundary particles.
///
/// Each boundary particle keeps its position at t = 0 (`x_ref`, `z_ref`); at time t its
/// position and velocity are given by the motion. Implement it for a piston, a flap (a
/// rotation about a hinge) or any path.
pub trait BoundaryMotion: Send + Sync + std::fmt::Debug {
    /// Position at time `t_s` (s) of the particle whose position at t = 0 is `p0` (m).
    fn position(&self, p0: [f64; 2], t_s: f64) -> [f64; 2];
    /// Velocity at time `t_s` of that particle, m/s.
    fn velocity(&self, p0: [f64; 2], t_s: f64) -> [f64; 2];
}

/// A rigid translation along a path: `p(t) = p0 + d(t)`, `v(t) = d'(t)`.
pub struct Translation {
    displacement: Box<dyn Fn(f64) -> [f64; 2] + Send + Sync>,
    velocity: Box<dyn Fn(f64) -> [f64; 2] + Send + Sync>,
}

impl Translation {
    /// A translation with displacement `d(t)` (m) and its derivative `v(t)` (m/s).
    pub fn new(
        displacement: impl Fn(f64) -> [f64; 2] + Send + Sync + 'static,
        velocity: impl Fn(f64) -> [f64; 2] + Send + Sync + 'static,
    ) -> Self {
        Self {
            displacement: Box::new(displacement),
            velocity: Box::new(velocity),
        }
    }
}

impl std::fmt::Debug for Translation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Translation")
    }
}

impl BoundaryMotion for Translation {
    fn position(&self, p0: [f64; 2], t_s: f64) -> [f64; 2] {
        let d = (self.displacement)(t_s);
        [p0[0] + d[0], p0[1] + d[1]]
    }
    fn velocity(&self, _p0: [f64; 2], t_s: f64) -> [f64; 2] {
        (self.velocity)(t_s)
    }
}

/// A piecewise-linear path through samples `(t_s, x, z)` of the displacement (m) from t = 0,
/// held at the last sample after it; the velocity is the slope of the current segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPath {
    /// Sample times, s, strictly increasing.
    pub t_s: Vec<f64>,
    /// Displacement x at the samples, m.
    pub dx_m: Vec<f64>,
    /// Displacement z at the samples, m.
    pub dz_m: Vec<f64>,
}

impl SampledPath {
    fn segment(&self, t: f64) -> Option<usize> {
        let n = self.t_s.len();
        if n < 2 || t < self.t_s[0] || t >= self.t_s[n - 1] {
            return None;
        }
        Some(
            self.t_s
                .partition_point(|&s| s <= t)
                .saturating_sub(1)
                .min(n - 2),
        )
    }
}

impl BoundaryMotion for SampledPath {
    fn position(&self, p0: [f64; 2], t_s: f64) -> [f64; 2] {
        let n = self.t_s.len();
        if n == 0 {
            return p0;
        }
        let (dx, dz) = match self.segment(t_s) {
            Some(k) => {
                let s = (t_s - self.t_s[k]) / (self.t_s[k + 1] - self.t_s[k]);
                (
                    self.dx_m[k] + s * (self.dx_m[k + 1] - self.dx_m[k]),
                    self.dz_m[k] + s * (self.dz_m[k + 1] - self.dz_m[k]),
                )
            }
            None if t_s < self.t_s[0] => (self.dx_m[0], self.dz_m[0]),
            None => (self.dx_m[n - 1], self.dz_m[n - 1]),
        };
        [p0[0] + dx, p0[1] + dz]
    }
    fn velocity(&self, _p0: [f64; 2], t_s: f64) -> [f64; 2] {
        match self.segment(t_s) {
            Some(k) => {
                let dt = self.t_s[k + 1] - self.t_s[k];
                [
                    (self.dx_m[k + 1] - self.dx_m[k]) / dt,
                    (self.dz_m[k + 1] - self.dz_m[k]) / dt,
                ]
            }
            None => [0.0, 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_path_interpolates_and_holds() {
        let p = SampledPath {
            t_s: vec![0.0, 1.0, 2.0],
            dx_m: vec![0.0, 0.5, 0.5],
            dz_m: vec![0.0, 0.0, 1.0],
        };
        assert_eq!(p.position([1.0, 1.0], 0.5), [1.25, 1.0]);
        assert_eq!(p.velocity([1.0, 1.0], 0.5), [0.5, 0.0]);
        assert_eq!(p.position([1.0, 1.0], 1.5), [1.5, 1.5]);
        assert_eq!(p.position([1.0, 1.0], 5.0), [1.5, 2.0]);
        assert_eq!(p.velocity([1.0, 1.0], 5.0), [0.0, 0.0]);
        let tr = Translation::new(|t| [t * t, 0.0], |t| [2.0 * t, 0.0]);
        assert_eq!(tr.position([0.0, 2.0], 3.0), [9.0, 2.0]);
        assert_eq!(tr.velocity([0.0, 2.0], 3.0), [6.0, 0.0]);
    }
}
