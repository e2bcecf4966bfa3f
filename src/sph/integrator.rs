//! Time integration (REFERENCES.md 5.7).
//!
//! Symplectic (DualSPHysics `ComputeSymplecticPre/Corr`, the default), with `F^n, D^n`
//! evaluated at the start of the step:
//! predictor `v' = v + dt/2 F^n`, `r' = r + dt/2 v`, `rho' = rho + dt/2 D^n`; corrector with
//! `F', D'` at the half step: `v^{n+1} = v + dt F'`, `r^{n+1} = r + dt/2 (v + v^{n+1})`,
//! `rho^{n+1} = rho (2 - eps)/(2 + eps)`, `eps = -D'/rho' dt`.
//!
//! Predictor-corrector (the study's, Monaghan's variant reusing the last corrector
//! derivative): predictor with the last derivatives, one evaluation at the half step,
//! corrector to the half step, then extrapolation `y^{n+1} = 2 y^{n+1/2} - y^n`.
//!
//! After the integrator, droplets (fluid particles with no fluid neighbour at the last
//! evaluation) lose their tension ([`crate::sph::droplets`]), then shifting, damping and
//! Shepard apply. The time step is the CFL step of [`crate::sph::timestep`]; particles are reordered by cell
//! at the start of every step. After a step, the state is checked (NaN, density range,
//! escape, step collapse); on failure the last good state is restored and a
//! [`SphError::Diverged`] names the particles.

use super::params::{BoundaryKind, IntegratorKind};
use super::timestep::{cfl_step, preferred_step};
use super::{DivergenceKind, SphError, SphWorld};

impl SphWorld {
    /// One time step of the configured integrator.
    pub fn step(&mut self) -> Result<(), SphError> {
        let (t0, step0, diss0, dt0) = (self.t_s, self.step, self.dissipated_j, self.dt_s);
        let (work0, drops0) = (self.wall_work_j, self.droplet_resets);
        self.sort();
        self.fluid.save_state();
        self.bound.save_state();
        let res = match self.params.integrator {
            IntegratorKind::Symplectic => self.step_symplectic(),
            IntegratorKind::PredictorCorrector => self.step_predictor_corrector(),
        };
        let res = res.and_then(|dt| {
            self.dissipated_j += self.apply_droplet_floor();
            self.dissipated_j += self.apply_shifting(dt);
            self.apply_settling();
            self.apply_damping(dt);
            self.apply_relaxation(t0 + dt, dt);
            self.step += 1;
            self.t_s += dt;
            self.dt_s = dt;
            if self.params.shepard_every > 0
                && self.step.is_multiple_of(self.params.shepard_every as u64)
            {
                self.shepard();
            }
            self.check_state()
        });
        if let Err(e) = res {
            // keep the last good state (the start of this step), report the failed one
            self.fluid.restore_state();
            self.bound.restore_state();
            self.t_s = t0;
            self.step = step0;
            self.dissipated_j = diss0;
            self.wall_work_j = work0;
            self.droplet_resets = drops0;
            self.dt_s = dt0;
            return Err(match e {
                SphError::Diverged {
                    kind,
                    count,
                    particles,
                    ..
                } => SphError::Diverged {
                    step: step0,
                    t_s: t0,
                    kind,
                    count,
                    particles,
                },
                other => other,
            });
        }
        Ok(())
    }

    fn dt_from(&self, s: super::world::EvalSummary) -> Result<f64, SphError> {
        let c = &self.consts;
        let dt = cfl_step(self.params.cfl, c.h, c.eos.c0, s.a_max, s.sig_max, s.v_max);
        let pref = preferred_step(self.params.cfl, c.h, c.eos.c0);
        if dt.is_nan() || dt < pref / 16.0 {
            // name the particles with the largest accelerations
            let mut idx: Vec<usize> = (0..self.fluid.len()).collect();
            let a2 = |i: usize| self.fluid.ax[i].powi(2) + self.fluid.az[i].powi(2);
            idx.sort_by(|&a, &b| a2(b).total_cmp(&a2(a)));
            idx.truncate(20);
            return Err(SphError::Diverged {
                step: self.step,
                t_s: self.t_s,
                kind: DivergenceKind::StepCollapsed {
                    dt_s: dt,
                    preferred_s: pref,
                },
                count: idx.len(),
                particles: idx.iter().map(|&i| self.fluid.state(i, true)).collect(),
            });
        }
        Ok(dt)
    }

    fn clamp_bound_density(&mut self) {
        // DBC: wall particles never go below rho0 (REFERENCES.md 5.6, DualSPHysics)
        let r0 = self.params.rho0_kg_m3;
        if self.consts.boundary == BoundaryKind::Dynamic {
            for r in self.bound.rho.iter_mut() {
                if *r < r0 {
                    *r = r0;
                }
            }
        }
    }

    fn step_symplectic(&mut self) -> Result<f64, SphError> {
        let t = self.t_s;
        let s0 = self.eval();
        let dt = self.dt_from(s0)?;
        let hdt = 0.5 * dt;
        // predictor
        {
            let f = &mut self.fluid;
            for i in 0..f.len() {
                f.u[i] = f.u0[i] + hdt * f.ax[i];
                f.w[i] = f.w0[i] + hdt * f.az[i];
                f.x[i] = f.x0[i] + hdt * f.u0[i];
                f.z[i] = f.z0[i] + hdt * f.w0[i];
                f.rho[i] = f.rho0[i] + hdt * f.drho[i];
            }
            let b = &mut self.bound;
            for i in 0..b.len() {
                b.rho[i] = b.rho0[i] + hdt * b.drho[i];
            }
        }
        self.clamp_bound_density();
        self.move_boundaries(t + hdt);
        let s1 = self.eval();
        // corrector
        let xsph = self.params.xsph_eps > 0.0;
        for i in 0..self.fluid.len() {
            let (xs, zs) = if xsph { self.xsph(i) } else { (0.0, 0.0) };
            let f = &mut self.fluid;
            let u = f.u0[i] + dt * f.ax[i];
            let w = f.w0[i] + dt * f.az[i];
            f.x[i] = f.x0[i] + hdt * (f.u0[i] + u) + dt * xs;
            f.z[i] = f.z0[i] + hdt * (f.w0[i] + w) + dt * zs;
            f.u[i] = u;
            f.w[i] = w;
            let eps = -f.drho[i] / f.rho[i] * dt;
            f.rho[i] = f.rho0[i] * (2.0 - eps) / (2.0 + eps);
        }
        {
            let b = &mut self.bound;
            for i in 0..b.len() {
                let eps = -b.drho[i] / b.rho[i] * dt;
                b.rho[i] = b.rho0[i] * (2.0 - eps) / (2.0 + eps);
            }
        }
        self.clamp_bound_density();
        self.move_boundaries(t + dt);
        self.dissipated_j += dt * s1.loss_w;
        self.wall_work_j += dt * s1.wall_power_w;
        Ok(dt)
    }

    fn step_predictor_corrector(&mut self) -> Result<f64, SphError> {
        let t = self.t_s;
        if !self.pc_started {
            self.eval();
            self.pc_started = true;
        }
        let dt = self.dt_from(self.last)?;
        let hdt = 0.5 * dt;
        {
            let f = &mut self.fluid;
            for i in 0..f.len() {
                f.u[i] = f.u0[i] + hdt * f.ax[i];
                f.w[i] = f.w0[i] + hdt * f.az[i];
                f.x[i] = f.x0[i] + hdt * f.u0[i];
                f.z[i] = f.z0[i] + hdt * f.w0[i];
                f.rho[i] = f.rho0[i] + hdt * f.drho[i];
            }
            let b = &mut self.bound;
            for i in 0..b.len() {
                b.rho[i] = b.rho0[i] + hdt * b.drho[i];
            }
        }
        self.clamp_bound_density();
        self.move_boundaries(t + hdt);
        let s1 = self.eval();
        let xsph = self.params.xsph_eps > 0.0;
        for i in 0..self.fluid.len() {
            let (xs, zs) = if xsph { self.xsph(i) } else { (0.0, 0.0) };
            let f = &mut self.fluid;
            let uh = f.u0[i] + hdt * f.ax[i];
            let wh = f.w0[i] + hdt * f.az[i];
            let xh = f.x0[i] + hdt * (uh + xs);
            let zh = f.z0[i] + hdt * (wh + zs);
            let rh = f.rho0[i] + hdt * f.drho[i];
            f.u[i] = 2.0 * uh - f.u0[i];
            f.w[i] = 2.0 * wh - f.w0[i];
            f.x[i] = 2.0 * xh - f.x0[i];
            f.z[i] = 2.0 * zh - f.z0[i];
            f.rho[i] = 2.0 * rh - f.rho0[i];
        }
        {
            let b = &mut self.bound;
            for i in 0..b.len() {
                let rh = b.rho0[i] + hdt * b.drho[i];
                b.rho[i] = 2.0 * rh - b.rho0[i];
            }
        }
        self.clamp_bound_density();
        self.move_boundaries(t + dt);
        self.dissipated_j += dt * s1.loss_w;
        self.wall_work_j += dt * s1.wall_power_w;
        Ok(dt)
    }

    /// VMOSS-like settling (BRIEF section 4): zero horizontal velocities every step and all
    /// velocities every `settling_reset_every` steps during the first `settling_steps` steps.
    fn apply_settling(&mut self) {
        let p = &self.params;
        if (self.step as u32) < p.settling_steps {
            let all = (self.step + 1).is_multiple_of(p.settling_reset_every.max(1) as u64);
            let f = &mut self.fluid;
            f.u.iter_mut().for_each(|u| *u = 0.0);
            if all {
                f.w.iter_mut().for_each(|w| *w = 0.0);
            }
        }
    }
}
