//! Droplets hold no tension.
//!
//! By the continuity equation (BRIEF eq. 8) a particle's density follows its kernel sum
//! `sum_b m W_ab` up to a constant: `d/dt sum_b m W_ab = sum_b m v_ab . grad_a W_ab`. A particle
//! that leaves the water (a spray droplet, the tip of a thin swash film) loses its neighbours'
//! share of that sum, and its density falls by it, although a droplet in air is at the air's
//! pressure. On walls whose pressure is extrapolated from the fluid and clamped at zero
//! (Adami et al. 2012), nothing pulls it back up: the `profile` case on the default site lost
//! a run at 47.36 s to one particle on the beach top, 1.75 dp over the wall with no fluid
//! neighbour within 2h, at 699.6 kg/m3, below the equation of state's range (session 10).
//!
//! The rule: a fluid particle with no fluid neighbour within the kernel support at the last
//! evaluation of a step (the corrector's, [`crate::sph::equations::rates::FluidRate::lone`])
//! whose density is below the reference `rho0` gets `rho0`, pressure zero. A droplet
//! compressed against a wall keeps its density (it must push off). The tension energy
//! released, `m e(rho)` with the exact Tait integral `e` ([`crate::sph::Tait::energy_per_kg`],
//! `e(rho0) = 0`, `e > 0` below `rho0`), is counted as dissipated, so that the energy budget
//! (`energy.csv`) still closes. DualSPHysics instead removes particles whose density leaves
//! `[RhopOutMin, RhopOutMax]` (700, 1300 kg/m3); this keeps the mass.

use super::SphWorld;

impl SphWorld {
    /// Apply the droplet rule (module doc) after a step, when
    /// [`crate::sph::SphParams::droplet_floor`] is on. Returns the tension energy released, J
    /// per metre of width; counts the resets in [`SphWorld::droplet_resets`].
    pub fn apply_droplet_floor(&mut self) -> f64 {
        if !self.params.droplet_floor {
            return 0.0;
        }
        let rho0 = self.params.rho0_kg_m3;
        let eos = self.consts.eos;
        let m = self.consts.mass;
        let f = &mut self.fluid;
        let mut released = 0.0;
        for (i, r) in self.rates.iter().enumerate().take(f.len()) {
            if r.lone && f.rho[i] < rho0 {
                released += m * eos.energy_per_kg(f.rho[i]);
                f.rho[i] = rho0;
                self.droplet_resets += 1;
            }
        }
        released
    }
}

#[cfg(test)]
mod tests {
    use crate::sph::{ParticleSet, SphParams, SphWorld};

    /// Two fluid particles 3 dp apart (outside each other's support 2h = 3 dp at h = 1.5 dp,
    /// strictly: the pair is at 3.2 dp) and one pair at 1 dp, no gravity, no walls: the lone
    /// particle's density is lifted to rho0 with its tension energy counted as dissipated; the
    /// pair's is left to the continuity equation; a lone particle above rho0 keeps its density.
    fn world(floor: bool, rho_lone: f64) -> SphWorld {
        let dp = 0.01;
        let params = SphParams {
            dp_m: dp,
            gravity_m_s2: [0.0, 0.0],
            droplet_floor: floor,
            t_end_s: 1.0,
            ..SphParams::default()
        };
        let mut fluid = ParticleSet::default();
        fluid.push_fluid(0, 0.0, 0.0, 0.0, 0.0, rho_lone);
        fluid.push_fluid(1, 3.2 * dp, 0.0, 0.0, 0.0, 950.0);
        fluid.push_fluid(2, 4.2 * dp, 0.0, 0.0, 0.0, 950.0);
        SphWorld::new(
            params,
            fluid,
            ParticleSet::default(),
            [-0.1, 0.2, -0.1, 0.1],
            10.0,
            Vec::new(),
        )
        .expect("world")
    }

    /// Total-energy change over one step, J/m.
    fn drift(w: &mut SphWorld) -> f64 {
        let before = crate::sph::energy::energy(w).total_j;
        w.step().expect("step");
        crate::sph::energy::energy(w).total_j - before
    }

    #[test]
    fn a_lone_particle_below_rho0_is_lifted_to_it_and_its_tension_energy_is_dissipated() {
        let mut w = world(true, 900.0);
        let e_lone = w.consts.mass * w.consts.eos.energy_per_kg(900.0);
        assert!(e_lone > 0.0);
        let d_on = drift(&mut w);
        // the particles are found by position (the step reorders them by cell)
        let at = |x: f64| {
            (0..3)
                .find(|&i| (w.fluid.x[i] - x).abs() < 1e-3)
                .expect("particle")
        };
        assert_eq!(w.fluid.rho[at(0.0)], 1000.0);
        assert_eq!(w.droplet_resets, 1);
        // the pair attracts (tension) but is not lone: left to the continuity equation
        assert!(w.fluid.rho[at(0.032)] < 1000.0);
        assert!(w.fluid.rho[at(0.042)] < 1000.0);
        // the budget closes as it does without the rule (where the lone particle keeps its
        // energy): the tension energy went to the dissipated column; what is left is the
        // pair's time-integration error, the same in both runs
        let mut off = world(false, 900.0);
        let d_off = drift(&mut off);
        assert!(
            (d_on - d_off).abs() < 1e-12 * e_lone,
            "drift {d_on} J/m with the rule, {d_off} without, against {e_lone}"
        );
        assert!(
            (w.dissipated_j - off.dissipated_j - e_lone).abs() < 1e-12 * e_lone,
            "{} - {} vs {e_lone}",
            w.dissipated_j,
            off.dissipated_j
        );
    }

    #[test]
    fn a_compressed_lone_particle_and_the_rule_switched_off_keep_their_density() {
        let mut w = world(true, 1010.0);
        w.step().expect("step");
        assert!(w.fluid.rho.contains(&1010.0));
        assert_eq!(w.droplet_resets, 0);
        let mut w = world(false, 900.0);
        w.step().expect("step");
        assert!(w.fluid.rho.contains(&900.0));
        assert_eq!(w.droplet_resets, 0);
    }

    /// One fluid particle leaving a fixed wall row upwards (no gravity, walls extrapolated):
    /// without the rule its density falls by the wall's share of its kernel sum, the
    /// continuity equation's `rho_end - rho_start = sum_b m (W_end - W_start)` computed
    /// here independently from the kernel; with it the droplet ends at rho0 and flies
    /// ballistically (no tension, so no force).
    /// Measured: 909.18 kg/m3 against 1000 - 90.82 without the rule.
    #[test]
    fn a_particle_leaving_a_wall_loses_the_walls_kernel_sum_without_the_rule() {
        use crate::sph::kernel::{Kernel, WendlandC2};
        use crate::sph::params::WallPressure;
        let dp = 0.01;
        let (z0, w0) = (1.5 * dp, 2.0);
        let build = |floor: bool| {
            let params = SphParams {
                dp_m: dp,
                gravity_m_s2: [0.0, 0.0],
                droplet_floor: floor,
                wall_pressure: WallPressure::Extrapolated,
                rho_min_ratio: 0.5,
                t_end_s: 1.0,
                ..SphParams::default()
            };
            let mut fluid = ParticleSet::default();
            fluid.push_fluid(0, 0.0, z0, 0.0, w0, 1000.0);
            let mut bound = ParticleSet::default();
            for k in -10..=10 {
                bound.push_boundary(1 + k as u32 + 10, k as f64 * dp, 0.0, 1000.0, [0.0, 1.0], 0);
            }
            SphWorld::new(
                params,
                fluid,
                bound,
                [-0.2, 0.2, -0.1, 0.2],
                10.0,
                Vec::new(),
            )
            .expect("world")
        };
        let k = WendlandC2::with_h(1.5 * dp);
        let m = 1000.0 * dp * dp;
        let share: f64 = (-10..=10)
            .map(|j| k.w(((j as f64 * dp).powi(2) + z0 * z0).sqrt()))
            .sum::<f64>()
            * m;
        assert!(share > 50.0, "{share}");
        for floor in [false, true] {
            let mut w = build(floor);
            // until the particle is past the support (3 dp over the row)
            while w.fluid.z[0] < z0 + 3.5 * dp {
                w.step().expect("step");
            }
            let rho = w.fluid.rho[0];
            if floor {
                assert_eq!(rho, 1000.0);
                // only the predictor's half steps see it below rho0 (measured: 1.9916 m/s)
                let wf = w.fluid.w[0];
                assert!((wf / w0 - 1.0).abs() < 0.01, "w {wf} against {w0}");
                assert!(w.droplet_resets > 0);
            } else {
                let want = 1000.0 - share;
                assert!(
                    (rho - want).abs() < 0.01 * share,
                    "rho {rho} against {want} (share {share})"
                );
                // the tension held it back (measured: 1.794 m/s)
                let wc = w.fluid.w[0];
                assert!(wc < 0.95 * w0, "w {wc} against {w0}");
            }
        }
    }
}
