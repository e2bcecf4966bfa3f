//! Particle shifting (Fickian): keeps the particle distribution near-uniform where the flow
//! strains it, so that rows pulled apart under a steepening wave front do not open into voids
//! (the "strands" a wave front showed on the 1:15 beach without it, session 3).
//!
//! After each step, fluid particle `a` moves by (Lind et al. 2012, eq. 15; the diffusion
//! coefficient of Skillen et al. 2013, `D = A h |u_a| dt`, as in DualSPHysics):
//!
//! `dr_a = -D grad C_a`, `grad C_a = sum_b V_b (1 + R (W_ab / W(dp))^4) grad_a W_ab`,
//!
//! with R = 0.2 (the anti-pairing term of Sun et al. 2017, delta+-SPH) and fluid and wall
//! particles as neighbours (walls count as fluid, so nothing is shifted into them). At the
//! free surface only the tangential part is kept (Lind et al. 2012): with the outward normal
//! `n = -grad C0 / |grad C0|` from the plain gradient `grad C0 = sum_b V_b grad_a W_ab` and the divergence of position `div r_a` (2 inside the fluid in 2D,
//! about 1 on a flat surface), the normal part is scaled by
//! `s = clamp((div r - 1.5) / (1.9 - 1.5), 0, 1)`; particles with `div r < 0.5` (spray) are not
//! shifted. A shift is capped at 0.2 dp. Still water has `|u| = 0` and is never shifted.
//! Velocities and densities are not re-interpolated to the new positions (the shift per step
//! is a small fraction of dp).
//!
//! Energy: the shift moves particles without a force, so its change of gravitational energy,
//! `-sum m g . dr`, is booked with the dissipated energy (`energy.csv`), and the balance
//! `E + dissipated - W_walls` stays closed.

use super::SphWorld;

/// Upper end of the surface band of `div r` (below it the normal shift is scaled down).
const DIV_R_FULL: f64 = 1.95;
/// Lower end: at and below it only the tangential shift is kept.
const DIV_R_SURFACE: f64 = 1.8;
/// Below this `div r` a particle is spray and is not shifted.
const DIV_R_SPRAY: f64 = 0.5;
/// Largest shift per step, in dp.
const MAX_SHIFT_DP: f64 = 0.2;

/// The shift of one particle from its concentration gradient, divergence of position and
/// speed (m); see the module doc.
#[allow(clippy::too_many_arguments)]
pub fn shift_of(
    gc: [f64; 2],
    gn: [f64; 2],
    div_r: f64,
    speed_m_s: f64,
    coef: f64,
    h_m: f64,
    dt_s: f64,
    dp_m: f64,
) -> [f64; 2] {
    if div_r < DIV_R_SPRAY || speed_m_s == 0.0 {
        return [0.0, 0.0];
    }
    let d = coef * h_m * speed_m_s * dt_s;
    let s = ((div_r - DIV_R_SURFACE) / (DIV_R_FULL - DIV_R_SURFACE)).clamp(0.0, 1.0);
    let mut dr = [-d * gc[0], -d * gc[1]];
    let g = (gn[0] * gn[0] + gn[1] * gn[1]).sqrt();
    if s < 1.0 && g > 0.0 {
        // remove (1 - s) of the normal part
        let n = [-gn[0] / g, -gn[1] / g];
        let dn = dr[0] * n[0] + dr[1] * n[1];
        dr = [dr[0] - (1.0 - s) * dn * n[0], dr[1] - (1.0 - s) * dn * n[1]];
    }
    let m = (dr[0] * dr[0] + dr[1] * dr[1]).sqrt();
    let cap = MAX_SHIFT_DP * dp_m;
    if m > cap {
        dr = [dr[0] * cap / m, dr[1] * cap / m];
    }
    dr
}

impl SphWorld {
    /// Shift the fluid particles after a step of `dt_s` with the rates of the step's last
    /// evaluation; returns the energy to book as dissipated, minus the gravitational energy the
    /// shift added (J per metre of width).
    pub(crate) fn apply_shifting(&mut self, dt_s: f64) -> f64 {
        let coef = self.params.shifting;
        if coef <= 0.0 {
            return 0.0;
        }
        let (h, dp, m, g) = (
            self.consts.h,
            self.consts.dp,
            self.consts.mass,
            self.consts.g,
        );
        let mut de_pot = 0.0;
        for i in 0..self.fluid.len() {
            let r = &self.rates[i];
            let f = &mut self.fluid;
            let speed = (f.u[i] * f.u[i] + f.w[i] * f.w[i]).sqrt();
            let dr = shift_of(
                [r.gc_x, r.gc_z],
                [r.gn_x, r.gn_z],
                r.div_r,
                speed,
                coef,
                h,
                dt_s,
                dp,
            );
            f.x[i] += dr[0];
            f.z[i] += dr[1];
            de_pot -= m * (g[0] * dr[0] + g[1] * dr[1]);
        }
        -de_pot
    }
}

impl SphWorld {
    /// Particle packing before a run: `iterations` passes of the shifting displacement alone
    /// (the module's `dr = -D grad C`, the surface and spray rules included, no flow), with a
    /// fixed `D = d_over_h2 h^2` per pass, on the current positions and fixed walls. It
    /// evens out the spacing a laid-out lattice has (columns stretched under a crest,
    /// dislocations where a column's count changes) while the free surface keeps its shape
    /// (only tangential shifts there). Velocities and densities are left as they were: the
    /// caller re-reads them at the new positions. Returns the largest shift of the last pass,
    /// m.
    pub fn pack(&mut self, iterations: usize, d_over_h2: f64) -> f64 {
        let keep = self.consts.shift;
        self.consts.shift = true;
        let (h, dp) = (self.consts.h, self.consts.dp);
        let mut last = 0.0f64;
        for _ in 0..iterations {
            self.sort();
            self.eval();
            last = 0.0;
            for i in 0..self.fluid.len() {
                let r = &self.rates[i];
                let dr = shift_of(
                    [r.gc_x, r.gc_z],
                    [r.gn_x, r.gn_z],
                    r.div_r,
                    1.0,
                    1.0,
                    h,
                    d_over_h2 * h,
                    dp,
                );
                self.fluid.x[i] += dr[0];
                self.fluid.z[i] += dr[1];
                last = last.max(dr[0].hypot(dr[1]));
            }
        }
        self.consts.shift = keep;
        last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 0.02;
    const DP: f64 = 0.01;

    #[test]
    fn interior_particles_move_down_the_concentration_gradient() {
        // D = A h |u| dt = 2 * 0.02 * 1 * 1e-3 = 4e-5 m^2; dr = -D grad C
        let dr = shift_of([10.0, -5.0], [10.0, -5.0], 2.0, 1.0, 2.0, H, 1e-3, DP);
        assert!(
            (dr[0] + 4e-4).abs() < 1e-15 && (dr[1] - 2e-4).abs() < 1e-15,
            "{dr:?}"
        );
    }

    #[test]
    fn surface_particles_keep_only_the_tangential_shift() {
        // flat surface: plain gradient points down (into the fluid), outward normal +z
        let gn = [0.0, -50.0];
        let gc = [3.0, -40.0];
        let dr = shift_of(gc, gn, 1.0, 1.0, 2.0, H, 1e-3, DP);
        assert_eq!(dr[1], 0.0, "{dr:?}");
        assert!((dr[0] + 4e-5 * 3.0).abs() < 1e-15, "{dr:?}");
        // half way through the surface band, half the normal part
        let mid = 0.5 * (DIV_R_SURFACE + DIV_R_FULL);
        let dr = shift_of(gc, gn, mid, 1.0, 2.0, H, 1e-3, DP);
        assert!((dr[1] - 0.5 * 4e-5 * 40.0).abs() < 1e-12, "{dr:?}");
    }

    #[test]
    fn spray_and_still_water_are_not_shifted_and_shifts_are_capped() {
        assert_eq!(
            shift_of([1.0, 1.0], [1.0, 1.0], 0.3, 1.0, 2.0, H, 1e-3, DP),
            [0.0; 2]
        );
        assert_eq!(
            shift_of([1.0, 1.0], [1.0, 1.0], 2.0, 0.0, 2.0, H, 1e-3, DP),
            [0.0; 2]
        );
        let dr = shift_of([1e6, 0.0], [1e6, 0.0], 2.0, 1.0, 2.0, H, 1e-3, DP);
        assert!((dr[0] + MAX_SHIFT_DP * DP).abs() < 1e-15, "{dr:?}");
    }
}
