//! Generating relaxation zones at the wavemaker end of wave tanks (the relaxation zones of
//! Jacobsen, Fuhrman and Fredsøe 2012 and, in SPH, Altomare et al. 2018): inside the zone the
//! fluid velocity is relaxed towards a target wave's,
//! `v <- v_target + (v - v_target) exp(-r s^2 dt)`, with `s` the depth into the zone (0 at its
//! start, 1 at its end, the profile of [`DampingZone`]) and `r` the rate at its end.
//!
//! A piston moves every particle of a depth at the same speed, so a train it makes at an
//! intermediate depth carries free waves besides the target (at the study's k h = 0.94 the
//! free second harmonic beats with the bound one every ~1.8 m, and the crests come out 8-9 %
//! low, session 22); the zone gives the flow the target's vertical structure where the train
//! is made, and it absorbs what comes back from the far end. The piston stays: it carries the
//! train's mass flux through the wall, and the zone's target matches the wall's motion.
//!
//! The target's velocity is taken at the particle, or at the target's surface for a particle
//! above it. The kinetic energy the zone gives the fluid is added to the work done on it
//! (`wall_work_j`), so that energy.csv still closes.

use std::sync::Arc;

use super::world::par_fill;
use super::{DampingZone, SphWorld};
use crate::waves::WaveKinematics;

/// A zone that relaxes the fluid's velocity to a wave's: rate profile `profile` (0 at its
/// `x_start_m`, full at `x_end_m`, either side), target `wave` in the world's coordinates
/// with its mean level at z = `mean_level_m` and its x = the world's x.
#[derive(Clone)]
pub struct RelaxationZone {
    /// Where and how fast the velocity is relaxed.
    pub profile: DampingZone,
    /// The target wave (its z from its mean level, its x the world's).
    pub wave: Arc<dyn WaveKinematics + Send + Sync>,
    /// The world's z of the wave's mean level, m.
    pub mean_level_m: f64,
    /// The target is the wave times the wavemaker's cosine ramp over this time
    /// ([`crate::sph::cases::wavemaker::ramp`]), s; 0 for none.
    pub ramp_s: f64,
}

impl std::fmt::Debug for RelaxationZone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RelaxationZone")
            .field("profile", &self.profile)
            .field("mean_level_m", &self.mean_level_m)
            .field("ramp_s", &self.ramp_s)
            .field("wave_depth_m", &self.wave.depth_m())
            .field("wave_celerity_m_s", &self.wave.celerity_m_s())
            .finish()
    }
}

impl RelaxationZone {
    /// The target velocity (m/s) at world point `(x_m, z_m)` and time `t_s`: the wave's at the
    /// point, or at its surface above it, times the ramp.
    pub fn target_velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64) {
        let a = crate::sph::cases::wavemaker::ramp(t_s, self.ramp_s);
        if a == 0.0 {
            return (0.0, 0.0);
        }
        let eta = self.wave.eta(x_m, t_s);
        let zw = (z_m - self.mean_level_m).min(eta);
        let (u, w) = self.wave.velocity(x_m, zw, t_s);
        (a * u, a * w)
    }
}

impl SphWorld {
    /// Relax the fluid's velocities over a step that ends at `t_end_s` and lasts `dt_s`;
    /// returns the kinetic energy given to the fluid, J per metre of width (also added to
    /// `wall_work_j`).
    pub fn apply_relaxation(&mut self, t_end_s: f64, dt_s: f64) -> f64 {
        if self.relaxation.is_empty() {
            return 0.0;
        }
        let m = self.consts.mass;
        let mut given = 0.0;
        let mut inside: Vec<(usize, f64)> = Vec::new();
        let mut target: Vec<(f64, f64)> = Vec::new();
        for zone in &self.relaxation {
            inside.clear();
            inside.extend((0..self.fluid.len()).filter_map(|i| {
                let r = zone.profile.rate_at(self.fluid.x[i]);
                (r > 0.0).then_some((i, r))
            }));
            // the targets in parallel (each depends only on its particle), applied in order
            target.resize(inside.len(), (0.0, 0.0));
            let (x, z) = (&self.fluid.x, &self.fluid.z);
            par_fill(self.pool.as_ref(), &mut target, |j| {
                let i = inside[j].0;
                zone.target_velocity(x[i], z[i], t_end_s)
            });
            let f = &mut self.fluid;
            for (&(i, r), &(ut, wt)) in inside.iter().zip(&target) {
                let k = (-r * dt_s).exp();
                let e0 = f.u[i] * f.u[i] + f.w[i] * f.w[i];
                f.u[i] = ut + (f.u[i] - ut) * k;
                f.w[i] = wt + (f.w[i] - wt) * k;
                given += 0.5 * m * (f.u[i] * f.u[i] + f.w[i] * f.w[i] - e0);
            }
        }
        self.wall_work_j += given;
        given
    }
}
