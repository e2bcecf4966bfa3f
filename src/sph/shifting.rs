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
//! `n = -grad C0 / |grad C0|` from the plain gradient `grad C0 = sum_b V_b grad_a W_ab` and the
//! divergence of position `div r_a` (2 inside the fluid in 2D, about 1 on a flat surface), the
//! normal part is scaled by `s = clamp((div r - 1.8) / (1.95 - 1.8), 0, 1)`; particles with
//! `div r < 0.5` (spray) are not shifted.
//!
//! That band is thinner than the kernel's reach: on a flat surface at h = 2 dp the third row
//! down has div r 1.94 (s = 0.9) and a concentration gradient of 0.04 / h pointing into the
//! fluid from the kernel's truncation alone (at 2.5 dp the fourth row: 1.97, 0.015 / h), so
//! it is pushed towards the surface at every step. With `shifting_surface = region` (the
//! default, [`crate::sph::SphParams::shifting_region`]; `div-r` is the band alone, as in
//! sessions 3-7) every particle within 2h of a surface particle
//! (`div r < 1.5`) keeps only its tangential shift (the free-surface region of Sun et al.
//! 2017). A shift is capped at 0.2 dp. Still water has `|u| = 0` and is never shifted.
//! By default velocities and densities are not re-interpolated to the new positions (the
//! shift per step is a small fraction of dp). With `shifting_correction = taylor`
//! ([`crate::sph::SphParams::shifting_taylor`]) they are carried to the new position to first
//! order, `phi_a += dr_a . grad phi_a` for phi = u, w, rho (Xu, Stansby and Laurence 2009,
//! eq. 23), with the gradients of the step's last evaluation over the fluid neighbours,
//! `grad phi_a = sum_b V_b (phi_b - phi_a) grad_a W_ab`: without it a particle shifted across
//! a velocity gradient keeps a velocity that is not the flow's there.
//!
//! Measured (session 8) on the periodic cnoidal channel (`cnoidal-channel`, one wavelength,
//! H/h 0.4, 20 per depth, inviscid, 1 thread; the columns as in its module doc: decay %/s,
//! the samples' range, the per-period minimum, the rms of the crest-height pattern fixed in
//! x, % of the height; then the change of the water's gravitational energy over 7.5 s, J/m,
//! of a wave holding about 32 J/m):
//!
//! | shifting | h/dp | decay | samples | per period | pattern | celerity | gravitational |
//! |---|---|---|---|---|---|---|---|
//! | none | 2 | -1.68 | [0.871, 1.015] | 0.927 | 0.8 | -0.06 % | -3.2 |
//! | A = 2, div-r | 2 | -1.32 | [0.887, 1.031] | 0.965 | 2.7 | +0.37 % | +12.4 |
//! | A = 2, div-r, Taylor | 2 | -1.14 | [0.887, 1.033] | 0.972 | 2.7 | +0.50 % | +12.6 |
//! | A = 2, region | 2 | -1.68 | [0.867, 1.009] | 0.938 | 1.2 | -0.05 % | +1.2 |
//! | A = 2, region, Taylor | 2 | -1.71 | [0.873, 1.011] | 0.935 | 0.8 | -0.06 % | +0.9 |
//! | none | 2.5 | -1.22 | [0.877, 1.046] | 0.966 | 1.5 | -0.07 % | -1.8 |
//! | A = 2, div-r | 2.5 | -0.83 | [0.905, 1.013] | 0.978 | 2.2 | +0.48 % | +15.4 |
//! | A = 2, div-r, Taylor | 2.5 | -0.63 | [0.907, 1.015] | 0.988 | 2.4 | +0.71 % | +15.7 |
//! | A = 2, region | 2.5 | -1.12 | [0.877, 1.030] | 0.968 | 1.5 | -0.03 % | -0.9 |
//!
//! With the div-r band the rows below the surface are pumped up into it (the water's
//! centre of mass rises 2-2.6 mm, booked as negative dissipation): the crest stands higher
//! above the still-water level it is measured from, the wave runs faster, and the crest
//! pattern doubles, which sessions 6 and 7 read as shifting slowing the decay. With the
//! region the wave is what it is without shifting (decay, pattern, celerity), with less
//! sample jitter at h = 2 dp (1.9 % against 2.6 %); the Taylor correction changes little
//! either way.
//!
//! Energy: the shift moves particles without a force, so its change of gravitational energy,
//! `-sum m g . dr`, is booked with the dissipated energy (`energy.csv`), with the Taylor
//! correction's change of kinetic and compressive energy, and the balance
//! `E + dissipated - W_walls` stays closed.

use super::SphWorld;

/// Upper end of the surface band of `div r` (below it the normal shift is scaled down).
const DIV_R_FULL: f64 = 1.95;
/// Lower end: at and below it only the tangential shift is kept.
const DIV_R_SURFACE: f64 = 1.8;
/// Below this `div r` a particle is a free-surface particle for the surface region
/// (`shifting_surface = region`): the top row of a flat surface has 1.15-1.18, the second
/// 1.49-1.63 at h = 2-2.5 dp.
const DIV_R_SURFACE_ID: f64 = 1.5;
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
    near_surface: bool,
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
    let s = if near_surface {
        0.0
    } else {
        ((div_r - DIV_R_SURFACE) / (DIV_R_FULL - DIV_R_SURFACE)).clamp(0.0, 1.0)
    };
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
        let taylor = self.consts.shift_taylor;
        let eos = self.consts.eos;
        let near = self.surface_region();
        let mut de_pot = 0.0;
        for (i, &near_i) in near.iter().enumerate() {
            let r = &self.rates[i];
            let f = &mut self.fluid;
            let speed = (f.u[i] * f.u[i] + f.w[i] * f.w[i]).sqrt();
            let dr = shift_of(
                [r.gc_x, r.gc_z],
                [r.gn_x, r.gn_z],
                r.div_r,
                near_i,
                speed,
                coef,
                h,
                dt_s,
                dp,
            );
            f.x[i] += dr[0];
            f.z[i] += dr[1];
            de_pot -= m * (g[0] * dr[0] + g[1] * dr[1]);
            if taylor {
                // phi += dr . grad phi (module doc); the kinetic and compressive energy the
                // correction changes is booked like the gravitational
                let gr = r.grad;
                let (u0, w0, r0) = (f.u[i], f.w[i], f.rho[i]);
                f.u[i] += dr[0] * gr[0][0] + dr[1] * gr[0][1];
                f.w[i] += dr[0] * gr[1][0] + dr[1] * gr[1][1];
                f.rho[i] += dr[0] * gr[2][0] + dr[1] * gr[2][1];
                de_pot += 0.5 * m * (f.u[i] * f.u[i] + f.w[i] * f.w[i] - u0 * u0 - w0 * w0)
                    + m * (eos.energy_per_kg(f.rho[i]) - eos.energy_per_kg(r0));
            }
        }
        if taylor {
            self.update_pressure();
        }
        -de_pot
    }
}

impl SphWorld {
    /// Which fluid particles are in the free-surface region (module doc): with
    /// `shifting_surface = region`, those within the kernel support 2h of a surface particle
    /// (`div r < DIV_R_SURFACE_ID` at the last evaluation), the particle itself included; with
    /// `div-r`, none (the own-`div r` band alone). Uses the last evaluation's rates and the cell
    /// lists of the last sort (the order they were computed in).
    fn surface_region(&self) -> Vec<bool> {
        let n = self.fluid.len();
        if !self.params.shifting_region {
            return vec![false; n];
        }
        let f = &self.fluid;
        let surf: Vec<bool> = self
            .rates
            .iter()
            .map(|r| r.div_r < DIV_R_SURFACE_ID)
            .collect();
        let s2 = self.consts.support2;
        (0..n)
            .map(|i| {
                if surf[i] {
                    return true;
                }
                for (a, e, ox) in self.grid.block(f.cell[i], &self.fstarts) {
                    let hit = (a..e).filter(|&j| surf[j]).any(|j| {
                        let dx = f.x[i] - ox - f.x[j];
                        let dz = f.z[i] - f.z[j];
                        dx * dx + dz * dz < s2
                    });
                    if hit {
                        return true;
                    }
                }
                false
            })
            .collect()
    }

    /// Particle packing before a run: `iterations` passes of the shifting displacement alone
    /// (the module's `dr = -D grad C`, the surface and spray rules included, no flow), with a
    /// fixed `D = d_over_h2 h^2` per pass, on the current positions and fixed walls. It
    /// evens out the spacing a laid-out lattice has (columns stretched under a crest,
    /// dislocations where a column's count changes) while the free surface keeps its shape
    /// (only tangential shifts within 2h of it with `shifting_surface = region`, the default;
    /// with the `div-r` band the rows below the surface were packed into it: nearest-neighbour
    /// spacing 0.79 dp 1.5-2.5 dp below the surface at 40 per depth, h = 2.5 dp, session 8). Velocities and densities are left as they were: the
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
            let near = self.surface_region();
            last = 0.0;
            for (i, &near_i) in near.iter().enumerate() {
                let r = &self.rates[i];
                let dr = shift_of(
                    [r.gc_x, r.gc_z],
                    [r.gn_x, r.gn_z],
                    r.div_r,
                    near_i,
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
        let dr = shift_of(
            [10.0, -5.0],
            [10.0, -5.0],
            2.0,
            false,
            1.0,
            2.0,
            H,
            1e-3,
            DP,
        );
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
        let dr = shift_of(gc, gn, 1.0, false, 1.0, 2.0, H, 1e-3, DP);
        assert_eq!(dr[1], 0.0, "{dr:?}");
        assert!((dr[0] + 4e-5 * 3.0).abs() < 1e-15, "{dr:?}");
        // half way through the surface band, half the normal part
        let mid = 0.5 * (DIV_R_SURFACE + DIV_R_FULL);
        let dr = shift_of(gc, gn, mid, false, 1.0, 2.0, H, 1e-3, DP);
        assert!((dr[1] - 0.5 * 4e-5 * 40.0).abs() < 1e-12, "{dr:?}");
    }

    #[test]
    fn spray_and_still_water_are_not_shifted_and_shifts_are_capped() {
        assert_eq!(
            shift_of([1.0, 1.0], [1.0, 1.0], 0.3, false, 1.0, 2.0, H, 1e-3, DP),
            [0.0; 2]
        );
        assert_eq!(
            shift_of([1.0, 1.0], [1.0, 1.0], 2.0, false, 0.0, 2.0, H, 1e-3, DP),
            [0.0; 2]
        );
        let dr = shift_of([1e6, 0.0], [1e6, 0.0], 2.0, false, 1.0, 2.0, H, 1e-3, DP);
        assert!((dr[0] + MAX_SHIFT_DP * DP).abs() < 1e-15, "{dr:?}");
    }

    /// A periodic layer (period 40 dp, depth 16 dp, no gravity, no walls) in the linear
    /// fields u = A z, w = B z, rho = rho0 (1 + C z), positions jittered by up to
    /// `jitter` dp (seeded), shifting 2 with or without the Taylor correction.
    fn shear_layer(jitter: f64, taylor: bool) -> SphWorld {
        use crate::sph::cases::fill_rect;
        let dp = 0.01;
        let (length, depth) = (40.0 * dp, 16.0 * dp);
        let params = crate::sph::SphParams {
            dp_m: dp,
            h_over_dp: 2.0,
            gravity_m_s2: [0.0, 0.0],
            shifting: 2.0,
            shifting_taylor: taylor,
            threads: 1,
            ..crate::sph::SphParams::default()
        };
        let mut fluid = crate::sph::ParticleSet::default();
        fill_rect(&mut fluid, 0.0, length, 0.0, depth, dp, |_, _| 1000.0);
        let mut rng = crate::rng::SplitMix64::new(7);
        for i in 0..fluid.len() {
            fluid.x[i] = (fluid.x[i] + jitter * dp * rng.range(-1.0, 1.0)).rem_euclid(length);
            fluid.z[i] += jitter * dp * rng.range(-1.0, 1.0);
            fluid.u[i] = SHEAR_A * fluid.z[i];
            fluid.w[i] = SHEAR_B * fluid.z[i];
            fluid.rho[i] = 1000.0 * (1.0 + SHEAR_C * fluid.z[i]);
        }
        let bound = crate::sph::ParticleSet::default();
        let dom = [0.0, length, -0.05, depth + 0.05];
        let mut w = SphWorld::new(params, fluid, bound, dom, 20.0, Vec::new())
            .unwrap()
            .with_periodic_x(0.0, length)
            .unwrap();
        w.update_pressure();
        w.sort();
        w.eval();
        w
    }

    const SHEAR_A: f64 = 5.0;
    const SHEAR_B: f64 = -2.0;
    const SHEAR_C: f64 = 0.05;

    /// Fluid particles more than 2h (4 dp) from the layer's top and bottom.
    fn interior(w: &SphWorld) -> Vec<usize> {
        (0..w.fluid.len())
            .filter(|&i| w.fluid.z[i] > 0.045 && w.fluid.z[i] < 0.115)
            .collect()
    }

    #[test]
    fn gradients_of_linear_fields_are_recovered_on_the_lattice() {
        // on the square lattice, sum_b V_b (z_b - z_a) grad_a W_ab = -sum V z_ab^2 F, the
        // kernel-gradient moment: 1 in the continuum, 0.995 on the lattice at h = 2 dp
        // (summed here independently over the lattice offsets), times m / rho_a for the
        // neighbours' volumes m / rho_b (the density field's own variation across the support
        // enters at second order)
        use crate::sph::kernel::{Kernel, WendlandC2};
        let dp = 0.01;
        let k = WendlandC2::with_h(2.0 * dp);
        let mut moment = 0.0;
        for ix in -5i32..=5 {
            for iz in -5i32..=5 {
                let (x, z) = (ix as f64 * dp, iz as f64 * dp);
                let r = x.hypot(z);
                if r > 0.0 && r < 4.0 * dp {
                    moment -= dp * dp * z * z * k.grad_factor(r);
                }
            }
        }
        assert!((moment - 0.9992).abs() < 1e-4, "{moment}");
        let w = shear_layer(0.0, true);
        let ids = interior(&w);
        assert!(ids.len() > 200, "{}", ids.len());
        for &i in &ids {
            let g = w.rates[i].grad;
            let vol = 1000.0 / w.fluid.rho[i];
            for (k, want) in [(0, SHEAR_A), (1, SHEAR_B), (2, 1000.0 * SHEAR_C)] {
                let rel = g[k][1] / (want * moment * vol) - 1.0;
                assert!(rel.abs() < 1e-4, "{k}: {:?} ({rel})", g[k]);
                assert!(g[k][0].abs() < 1e-9 * want.abs(), "{k}: {:?}", g[k]);
            }
        }
    }

    #[test]
    fn taylor_correction_carries_velocity_and_density_with_the_shift() {
        // on a jittered lattice the shift moves particles across the shear: without the
        // correction a particle keeps u(z_old), off the field by A dz; with it the residual is
        // the gradient's error on the jittered lattice only
        let dt = 2e-3;
        let mut worst = [0.0f64; 2];
        let mut moved = 0.0f64;
        for (k, taylor) in [false, true].into_iter().enumerate() {
            let mut w = shear_layer(0.2, taylor);
            let ids = interior(&w);
            let z0: Vec<f64> = ids.iter().map(|&i| w.fluid.z[i]).collect();
            w.apply_shifting(dt);
            let (mut e2, mut d2) = (0.0, 0.0);
            for (&i, z0) in ids.iter().zip(z0) {
                let z = w.fluid.z[i];
                let f = &w.fluid;
                e2 += (f.u[i] - SHEAR_A * z).powi(2)
                    + (f.w[i] - SHEAR_B * z).powi(2)
                    + ((f.rho[i] / 1000.0 - 1.0 - SHEAR_C * z) * SHEAR_A / SHEAR_C).powi(2);
                d2 += (z - z0).powi(2);
            }
            worst[k] = (e2 / ids.len() as f64).sqrt();
            moved = (d2 / ids.len() as f64).sqrt();
        }
        // the shift is a real fraction of dp, and the uncorrected error is the field's change
        // across it; the corrected one is a tenth of it or less
        assert!(moved > 0.01 * 0.01, "rms vertical shift {moved} m");
        assert!(worst[0] > 0.5 * SHEAR_A * moved, "{worst:?} {moved}");
        assert!(worst[1] < 0.1 * worst[0], "{worst:?}");
    }

    #[test]
    fn the_surface_region_is_the_rows_within_the_support_of_a_surface_row() {
        // the layer of `shear_layer` has a free surface at both ends (no walls); at h = 2 dp
        // only the outermost rows have div r < 1.5 (1.18; the next 1.63), and the support 2h
        // = 4 dp reaches three rows in from them (the fourth, exactly 4 dp away, is left out)
        let mut w = shear_layer(0.0, false);
        w.params.shifting_region = false;
        assert!(w.surface_region().iter().all(|&b| !b), "div-r: no region");
        w.params.shifting_region = true;
        let near = w.surface_region();
        let dp = 0.01;
        for (i, &b) in near.iter().enumerate() {
            let row = (w.fluid.z[i] / dp - 0.5).round() as i64;
            if row == 4 || row == 11 {
                continue; // exactly 2h from a surface row: on the support's edge
            }
            let want = row <= 3 || row >= 12;
            assert_eq!(b, want, "row {row}");
        }
        // a particle in the region shifts along the surface only, whatever its own div r
        let dr = shift_of(
            [3.0, -40.0],
            [0.0, -50.0],
            1.99,
            true,
            1.0,
            2.0,
            H,
            1e-3,
            DP,
        );
        assert_eq!(dr[1], 0.0, "{dr:?}");
        assert!((dr[0] + 4e-5 * 3.0).abs() < 1e-15, "{dr:?}");
    }
}
