//! A piston wavemaker (issue 6; BRIEF section 6): a vertical wall of dynamic boundary
//! particles from the bed to above the highest crest, moved as a rigid body by Goring's (1978)
//! method: the paddle moves with the depth-averaged velocity of the target wave at its own
//! position, `dX/dt = r(t) c eta(X, t) / (h + eta(X, t))` (the implicit equation of
//! [`crate::waves::goring`], for any [`WaveKinematics`] wave: solitary, cnoidal or
//! stream-function), integrated here by classical RK4 on a fine time grid and interpolated by
//! cubic Hermite splines (position and velocity consistent and continuous).
//!
//! # Ramp
//!
//! A periodic train cannot start at full amplitude from still water: the paddle would jump to
//! a finite speed (an impulsive start, a spurious bore). The velocity is therefore multiplied
//! by the ramp `r(t) = (1 - cos(pi t / T_r)) / 2` for `t < T_r`, 1 after (continuous velocity and
//! acceleration at both ends). `T_r` of one to two periods is usual. Its effect: the crests
//! made during the ramp are lower than the target and not of permanent form, and the front of
//! the train (which also disperses, being a wave front on still water) is not cnoidal. Only the
//! crests made after the ramp, and behind the front of the train, are permanent (BRIEF
//! section 6: only interior crests are); the `cnoidal-tank` case leaves every crest made at the
//! paddle before `T_r + T` out of its statistics. For a solitary wave no ramp is needed
//! (ramp 0): the paddle starts while the target wave is still far upstream, where its velocity
//! is negligible ([`lead_time_s`]).
//!
//! # Drift
//!
//! For a wave with zero mean mass flux in the fixed frame (`MeanCurrent::MassTransport(0)`, the
//! closed flume), the paddle conserves the volume behind the wave exactly and oscillates
//! without drift once the ramp is over; the ramp itself leaves a small offset of the mean
//! position (a fraction of the stroke), which [`Piston::face_range_m`] includes.
//!
//! # Usage
//!
//! ```ignore
//! let drive = PistonDrive { x_wave_m: 0.0, t_shift_s: 0.0, ramp_s: 2.0 * period, duration_s: t_end, dt_s: period / 400.0 };
//! let wall = PistonWall { x_face_m: 0.0, bed_m: 0.0, top_m: depth + 2.0 * crest, still_level_m: depth };
//! let mut piston = Piston::new(&wave, &drive, wall)?;
//! piston.check_fits(-0.5, damping_start)?;
//! let group = piston.add_to(&mut bound, &params, &eos, &mut motions);
//! // include piston.particle_range_x_m(&params) in the world's domain
//! ```

use super::{add_wall_line, hydrostatic_density, wall_layers};
use crate::sph::boundary::BoundaryMotion;
use crate::sph::{ParticleSet, SphError, SphParams, Tait};
use crate::waves::WaveKinematics;

/// The ramp factor `r(t) = (1 - cos(pi t / T_r)) / 2` for `0 <= t < T_r`, 1 after (0 before
/// t = 0); `ramp_s <= 0` means no ramp (r = 1 for t >= 0).
pub fn ramp(t_s: f64, ramp_s: f64) -> f64 {
    if t_s < 0.0 {
        0.0
    } else if ramp_s <= 0.0 || t_s >= ramp_s {
        1.0
    } else {
        0.5 * (1.0 - (std::f64::consts::PI * t_s / ramp_s).cos())
    }
}

/// How the paddle follows its target wave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonDrive {
    /// The wave-frame x (coordinates of [`crate::waves`]) of the piston's fluid face at t = 0,
    /// m: the paddle at displacement X sees the wave at `x_wave_m + X`.
    pub x_wave_m: f64,
    /// The paddle at time t sees the wave at time `t + t_shift_s`, s (a negative shift keeps a
    /// solitary crest upstream at the start, see [`lead_time_s`]).
    pub t_shift_s: f64,
    /// Ramp duration T_r, s (0: none); see the module doc.
    pub ramp_s: f64,
    /// Duration of the motion, s (sampled every `dt_s` up to the first sample at or after it;
    /// the paddle holds still after that; take the run's end time).
    pub duration_s: f64,
    /// Integration (and interpolation) step, s: T/400 keeps the RK4 and Hermite errors below
    /// 1e-6 of the stroke for tank waves.
    pub dt_s: f64,
}

/// The time (s) for which a wave's crest must still travel to reach the paddle so that the
/// paddle starts where the wave's elevation is below `fraction` of its crest elevation: the
/// smallest distance d upstream of the crest (searched in steps of 1e-3 of the depth up to
/// 200 depths) with `eta(-d) < fraction eta(0)`, over the celerity. For a solitary wave use
/// `t_shift_s = -lead_time_s(wave, 1e-3)`.
pub fn lead_time_s(wave: &dyn WaveKinematics, fraction: f64) -> f64 {
    let h = wave.depth_m();
    let e0 = wave.eta(0.0, 0.0);
    let step = 1e-3 * h;
    let mut d = 0.0;
    while d < 200.0 * h && wave.eta(-d, 0.0) >= fraction * e0 {
        d += step;
    }
    d / wave.celerity_m_s()
}

/// A paddle trajectory sampled at equal steps from t = 0 (displacement X and velocity dX/dt),
/// interpolated by cubic Hermite splines; after the last sample the paddle holds still.
#[derive(Debug, Clone, PartialEq)]
pub struct PistonMotion {
    /// Sample step, s.
    pub dt_s: f64,
    /// Displacement X from the position at t = 0 at the samples, m (X(0) = 0).
    pub x_m: Vec<f64>,
    /// Velocity dX/dt at the samples, m/s.
    pub u_m_s: Vec<f64>,
}

impl PistonMotion {
    /// Integrate Goring's equation with the ramp (module doc) for `wave` by RK4.
    pub fn goring(wave: &dyn WaveKinematics, drive: &PistonDrive) -> Result<Self, SphError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !ok(drive.duration_s) || !ok(drive.dt_s) {
            return Err(SphError::invalid(
                "wavemaker",
                format!(
                    "duration {} s and step {} s must be positive",
                    drive.duration_s, drive.dt_s
                ),
            ));
        }
        // samples every `dt_s` exactly, to the first at or after `duration_s`: the trajectory
        // does not depend on how long it is asked for, so a run extended from a checkpoint
        // (`--resume` with a later `t_end_s`) moves the wall as the longer run does
        let n = (drive.duration_s / drive.dt_s * (1.0 - 1e-12))
            .ceil()
            .max(1.0) as usize;
        if n > 50_000_000 {
            return Err(SphError::invalid(
                "wavemaker",
                "too many trajectory samples",
            ));
        }
        let dt = drive.dt_s;
        let f = |t: f64, x: f64| {
            ramp(t, drive.ramp_s)
                * wave.depth_averaged_velocity(drive.x_wave_m + x, t + drive.t_shift_s)
        };
        let mut xs = Vec::with_capacity(n + 1);
        let mut us = Vec::with_capacity(n + 1);
        let mut x = 0.0;
        xs.push(0.0);
        us.push(f(0.0, 0.0));
        for i in 0..n {
            let t = i as f64 * dt;
            let k1 = f(t, x);
            let k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1);
            let k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2);
            let k4 = f(t + dt, x + dt * k3);
            x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if !x.is_finite() {
                return Err(SphError::invalid(
                    "wavemaker",
                    "the paddle trajectory is not finite",
                ));
            }
            xs.push(x);
            us.push(f(t + dt, x));
        }
        Ok(Self {
            dt_s: dt,
            x_m: xs,
            u_m_s: us,
        })
    }

    /// Duration of the motion, s.
    pub fn duration_s(&self) -> f64 {
        self.dt_s * (self.x_m.len().saturating_sub(1)) as f64
    }

    fn hermite(&self, t_s: f64) -> (f64, f64) {
        let n = self.x_m.len();
        if n == 0 || t_s <= 0.0 {
            return (
                0.0,
                if n > 0 && t_s == 0.0 {
                    self.u_m_s[0]
                } else {
                    0.0
                },
            );
        }
        let s = t_s / self.dt_s;
        let k = s.floor() as usize;
        if k + 1 >= n {
            return (self.x_m[n - 1], 0.0);
        }
        let h = self.dt_s;
        let tau = s - k as f64;
        let (x0, x1, m0, m1) = (
            self.x_m[k],
            self.x_m[k + 1],
            h * self.u_m_s[k],
            h * self.u_m_s[k + 1],
        );
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let x = (2.0 * t3 - 3.0 * t2 + 1.0) * x0
            + (t3 - 2.0 * t2 + tau) * m0
            + (-2.0 * t3 + 3.0 * t2) * x1
            + (t3 - t2) * m1;
        let dx = ((6.0 * t2 - 6.0 * tau) * x0
            + (3.0 * t2 - 4.0 * tau + 1.0) * m0
            + (-6.0 * t2 + 6.0 * tau) * x1
            + (3.0 * t2 - 2.0 * tau) * m1)
            / h;
        (x, dx)
    }

    /// Displacement X(t), m.
    pub fn displacement_m(&self, t_s: f64) -> f64 {
        self.hermite(t_s).0
    }

    /// Velocity dX/dt, m/s.
    pub fn velocity_m_s(&self, t_s: f64) -> f64 {
        self.hermite(t_s).1
    }

    /// (min X, max X) over the motion, m (the samples; the Hermite interpolant between them
    /// overshoots by O(u dt) at most, far below a particle spacing).
    pub fn range_m(&self) -> (f64, f64) {
        self.x_m
            .iter()
            .fold((0.0f64, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)))
    }

    /// Stroke: max X - min X, m.
    pub fn stroke_m(&self) -> f64 {
        let (lo, hi) = self.range_m();
        hi - lo
    }
}

impl BoundaryMotion for PistonMotion {
    fn position(&self, p0: [f64; 2], t_s: f64) -> [f64; 2] {
        [p0[0] + self.displacement_m(t_s), p0[1]]
    }
    fn velocity(&self, _p0: [f64; 2], t_s: f64) -> [f64; 2] {
        [self.velocity_m_s(t_s), 0.0]
    }
}

/// Where the piston's wall stands at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PistonWall {
    /// x of the wall's fluid face at t = 0, m: where the fluid starts (the fluid's first column
    /// begins here, as at a fixed tank wall).
    pub x_face_m: f64,
    /// Bed level at the piston, m.
    pub bed_m: f64,
    /// Top of the wall, m: above the highest crest (crest elevation plus a margin).
    pub top_m: f64,
    /// Water level at the face at t = 0, m (wall densities are hydrostatic below it).
    pub still_level_m: f64,
}

/// A piston wavemaker: its motion, its wall and (once added) its boundary group.
#[derive(Debug, Clone, PartialEq)]
pub struct Piston {
    /// The paddle trajectory.
    pub motion: PistonMotion,
    /// The wall at t = 0.
    pub wall: PistonWall,
    /// Boundary group of the wall particles (0 until [`Piston::add_to`]).
    pub group: u32,
}

impl Piston {
    /// The piston for `wave` driven as `drive`, standing at `wall` at t = 0.
    pub fn new(
        wave: &dyn WaveKinematics,
        drive: &PistonDrive,
        wall: PistonWall,
    ) -> Result<Self, SphError> {
        if !(wall.top_m > wall.still_level_m && wall.still_level_m > wall.bed_m) {
            return Err(SphError::invalid(
                "wavemaker",
                format!(
                    "the wall must rise from the bed {} m through the water level {} m to its top {} m",
                    wall.bed_m, wall.still_level_m, wall.top_m
                ),
            ));
        }
        Ok(Self {
            motion: PistonMotion::goring(wave, drive)?,
            wall,
            group: 0,
        })
    }

    /// Stroke, m.
    pub fn stroke_m(&self) -> f64 {
        self.motion.stroke_m()
    }

    /// (min, max) x of the fluid face over the motion, m.
    pub fn face_range_m(&self) -> (f64, f64) {
        let (lo, hi) = self.motion.range_m();
        (self.wall.x_face_m + lo, self.wall.x_face_m + hi)
    }

    /// (min, max) x of the wall particles over the motion, m (for the world's domain).
    pub fn particle_range_x_m(&self, params: &SphParams) -> (f64, f64) {
        let (lo, hi) = self.face_range_m();
        let back = wall_layers(params) as f64 * params.dp_m;
        (lo - back, hi)
    }

    /// Check that the stroke fits the tank: the face must stay within `[x_min_m, x_max_m]`
    /// (for example the end of the bed behind the paddle and the start of the region the case
    /// measures in). A stroke that does not fit is bad input (the wave is too long or high for
    /// the tank).
    pub fn check_fits(&self, x_min_m: f64, x_max_m: f64) -> Result<(), SphError> {
        let (lo, hi) = self.face_range_m();
        if lo < x_min_m || hi > x_max_m {
            return Err(SphError::invalid(
                "wavemaker",
                format!(
                    "the paddle's stroke {:.3} m (face from {lo:.3} m to {hi:.3} m) does not fit in [{x_min_m:.3}, {x_max_m:.3}] m",
                    self.stroke_m()
                ),
            ));
        }
        Ok(())
    }

    /// Add the wall particles (`wall_layers(params)` layers behind the face, from the bed to
    /// the top, hydrostatic densities under `still_level_m`) to `bound` as a new moving group,
    /// and its motion to `motions`. Returns the group id (`motions.len()` after the push).
    pub fn add_to(
        &mut self,
        bound: &mut ParticleSet,
        params: &SphParams,
        eos: &Tait,
        motions: &mut Vec<Box<dyn BoundaryMotion>>,
    ) -> u32 {
        self.add_facing(bound, params, eos, motions, 1.0)
    }

    /// [`Piston::add_to`] for a wall whose fluid lies on the side `normal_x` (`1.0`: the fluid
    /// at larger x, the wavemaker at a tank's start; `-1.0`: at smaller x, a wall that closes a
    /// tank's far end and moves with the flow there). The layers lie behind the face.
    pub fn add_facing(
        &mut self,
        bound: &mut ParticleSet,
        params: &SphParams,
        eos: &Tait,
        motions: &mut Vec<Box<dyn BoundaryMotion>>,
        normal_x: f64,
    ) -> u32 {
        motions.push(Box::new(self.motion.clone()));
        let group = motions.len() as u32;
        let g = -params.gravity_m_s2[1];
        let eta = self.wall.still_level_m;
        add_wall_line(
            bound,
            [self.wall.x_face_m, self.wall.bed_m],
            [self.wall.x_face_m, self.wall.top_m],
            [normal_x.signum(), 0.0],
            wall_layers(params),
            params.dp_m,
            group,
            |_x, z| hydrostatic_density(eos, g, eta, z),
        );
        self.group = group;
        group
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::goring::SolitaryPaddle;
    use crate::waves::streamfunction::WaveLength;
    use crate::waves::{MeanCurrent, SolitaryOrder, SolitaryWave, StreamFunctionParams};

    #[test]
    fn ramp_is_smooth_and_reaches_one() {
        assert_eq!(ramp(-1.0, 2.0), 0.0);
        assert_eq!(ramp(0.0, 2.0), 0.0);
        assert!((ramp(1.0, 2.0) - 0.5).abs() < 1e-15);
        assert_eq!(ramp(2.0, 2.0), 1.0);
        assert_eq!(ramp(0.3, 0.0), 1.0);
    }

    #[test]
    fn solitary_piston_matches_gorings_closed_form() {
        // Goring's Boussinesq solitary wave: eta = H sech^2(k (x - c t)), k = sqrt(3H/(4h^3)),
        // c = sqrt(g (h + H)); his exact trajectory is SolitaryPaddle (closed form by Newton).
        let (h, hh) = (0.3, 0.06);
        let sp = SolitaryPaddle::new(hh, h).unwrap();
        #[derive(Debug)]
        struct Boussinesq(SolitaryPaddle);
        impl WaveKinematics for Boussinesq {
            fn depth_m(&self) -> f64 {
                self.0.depth_m
            }
            fn celerity_m_s(&self) -> f64 {
                self.0.celerity_m_s
            }
            fn eta(&self, x: f64, t: f64) -> f64 {
                let s = 1.0 / (self.0.k_per_m * (x - self.0.celerity_m_s * t)).cosh();
                self.0.height_m * s * s
            }
            fn velocity(&self, _x: f64, _z: f64, _t: f64) -> (f64, f64) {
                (0.0, 0.0)
            }
            fn pressure_over_density(&self, _x: f64, _z: f64, _t: f64) -> f64 {
                0.0
            }
        }
        let wave = Boussinesq(sp.clone());
        // the closed form starts at X = -S/2 at t = 0 with the crest c t0 - (-S/2)... upstream:
        // in the wave's frame the paddle at t = 0 is at x = -S/2 (nearly), time shift -t0
        let x_start = sp.position_m(0.0);
        let drive = PistonDrive {
            x_wave_m: x_start,
            t_shift_s: -sp.t0_s,
            ramp_s: 0.0,
            duration_s: sp.duration_s,
            dt_s: sp.duration_s / 4000.0,
        };
        let m = PistonMotion::goring(&wave, &drive).unwrap();
        let mut err: f64 = 0.0;
        for i in 0..=200 {
            let t = sp.duration_s * i as f64 / 200.0;
            let exact = sp.position_m(t) - x_start;
            err = err.max((m.displacement_m(t) - exact).abs());
            // velocity from the spline against the closed form's c eta / (h + eta)
            let ue = sp.velocity_m_s(t);
            assert!(
                (m.velocity_m_s(t) - ue).abs() < 1e-5 * sp.peak_speed_m_s() + 1e-9,
                "t = {t}: {} vs {ue}",
                m.velocity_m_s(t)
            );
        }
        // RK4 with 4000 steps and Hermite interpolation: far below a micrometre
        assert!(err < 1e-6 * sp.stroke_m, "max position error {err}");
        // stroke S = sqrt(16 H h / 3) (BRIEF section 6), to the 0.1 % tails left at both ends
        assert!((m.stroke_m() / (16.0 * hh * h / 3.0).sqrt() - 1.0).abs() < 2e-3);
    }

    #[test]
    fn cnoidal_piston_oscillates_without_drift() {
        // the study's train, H/h = 0.4, L = 2 m, closed flume (no net mass flux)
        let (h, l) = (0.3, 2.0);
        let wave = crate::waves::StreamFunctionWave::solve(
            0.4 * h,
            h,
            WaveLength::Wavelength(l),
            MeanCurrent::MassTransport(0.0),
            &StreamFunctionParams::default(),
        )
        .unwrap();
        let t = wave.period_s;
        let drive = PistonDrive {
            x_wave_m: 0.0,
            t_shift_s: 0.0,
            ramp_s: 0.0,
            duration_s: 6.0 * t,
            dt_s: t / 400.0,
        };
        let m = PistonMotion::goring(&wave, &drive).unwrap();
        // no ramp: with phi = X - c t, d phi/dt = U(phi) - c = -c h/(h + eta) is autonomous and
        // phi takes int (h + eta)/(c h) dphi = L/c = T (mean eta = 0) to fall by L, so the
        // paddle is exactly periodic: X(nT) = X(0) = 0 to the integration error
        for k in 1..=6 {
            let xk = m.displacement_m(k as f64 * t);
            assert!(xk.abs() < 1e-6 * m.stroke_m(), "X({k} T) = {xk}");
        }
        // velocity is c eta/(h + eta) at the paddle
        let ts = 0.37 * t;
        let x = m.displacement_m(ts);
        let ue = wave.depth_averaged_velocity(x, ts);
        assert!((m.velocity_m_s(ts) - ue).abs() < 1e-6);
        // the stroke is of the order of the linear shallow-water stroke H L / (2 pi h)
        // (X amplitude (H/2) c / (h omega)); nonlinearity and kh = 0.94 change it by tens of %
        let est = wave.height_m * l / (2.0 * std::f64::consts::PI * h);
        let s = m.stroke_m();
        assert!(s > 0.5 * est && s < 2.0 * est, "stroke {s} vs {est}");
    }

    #[test]
    fn ramp_starts_still_and_the_wall_is_built_hydrostatic() {
        let wave = SolitaryWave::new(0.06, 0.3, SolitaryOrder::Third).unwrap();
        let lead = lead_time_s(&wave, 1e-3);
        // the lead distance is where the elevation first falls under 1e-3 of the crest's,
        // to the search step 3e-4 m; first-order estimate acosh(sqrt(1000)) / k = 1.20 m
        let d = lead * wave.celerity_m_s;
        let e0 = wave.eta(0.0, 0.0);
        assert!(wave.eta(-d, 0.0) < 1e-3 * e0);
        assert!(wave.eta(-(d - 6e-4), 0.0) >= 1e-3 * e0);
        let k = (3.0 * 0.06 / (4.0 * 0.3f64.powi(3))).sqrt();
        assert!((d / (4.146 / k) - 1.0).abs() < 0.1, "{d}");
        let drive = PistonDrive {
            x_wave_m: 0.0,
            t_shift_s: -lead,
            ramp_s: 0.0,
            duration_s: 2.0 * lead,
            dt_s: 1e-3,
        };
        let wall = PistonWall {
            x_face_m: 0.0,
            bed_m: 0.0,
            top_m: 0.45,
            still_level_m: 0.3,
        };
        let mut p = Piston::new(&wave, &drive, wall).unwrap();
        assert!(p.motion.velocity_m_s(0.0) < 1.1e-3 * e0 * wave.celerity_m_s / 0.3);
        let params = SphParams {
            dp_m: 0.02,
            ..SphParams::default()
        };
        let eos = Tait::new(1000.0, 20.0);
        let mut bound = ParticleSet::default();
        let mut motions: Vec<Box<dyn BoundaryMotion>> = Vec::new();
        let g = p.add_to(&mut bound, &params, &eos, &mut motions);
        assert_eq!(g, 1);
        let nl = wall_layers(&params);
        assert_eq!(bound.len(), nl * (0.45f64 / 0.02).round() as usize);
        for i in 0..bound.len() {
            assert_eq!(bound.group[i], 1);
            assert!(bound.x[i] < 0.0 && bound.x[i] > -(nl as f64) * 0.02);
            let p_exp = (1000.0 * 9.81 * (0.3 - bound.z[i])).max(0.0);
            assert!((eos.pressure(bound.rho[i]) - p_exp).abs() < 1e-6 * 3000.0);
        }
        // the motion moves the whole wall rigidly
        let t = drive.duration_s * 0.5;
        let pos = motions[0].position([bound.x[0], bound.z[0]], t);
        assert!((pos[0] - bound.x[0] - p.motion.displacement_m(t)).abs() < 1e-15);
        assert!(p.check_fits(-0.1, 10.0).is_ok());
        assert!(p.check_fits(-0.1, 0.1).is_err());
    }
}
