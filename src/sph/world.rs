//! [`SphWorld`]: the particles, the parameters, the cell list and the scratch of one run,
//! with `step` (in [`crate::sph::integrator`]).

use rayon::prelude::*;

use super::boundary::BoundaryMotion;
use super::equations::pairs::{PairCore, PairExtra, all_pairs};
use super::equations::rates::{boundary_drho, fluid_rate, wall_power, wall_pressure_extrapolated};
use super::equations::sps::sps_tau;
use super::equations::{Constants, FluidRate, Tait};
use super::kernel::{CubicSpline, CubicSplineTc, Kernel, Vaughan, WendlandC2};
use super::neighbours::{CellGrid, CellSorter};
use super::params::{
    BoundaryKind, DensityDiffusion, KernelKind, SphParams, ViscosityKind, WallPressure,
};
use super::{DivergenceKind, ParticleSet, SphError};

/// Walls that fluid must not cross: x in `[x_min, x_max]`, z >= `z_min` (m), used by the
/// penetration diagnostic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Container {
    /// Inner face of the left wall, m.
    pub x_min: f64,
    /// Inner face of the right wall, m.
    pub x_max: f64,
    /// Bed, m.
    pub z_min: f64,
}

/// Sums from the last rate evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EvalSummary {
    /// Largest fluid acceleration magnitude, m/s^2.
    pub a_max: f64,
    /// Largest viscous signal speed, m/s.
    pub sig_max: f64,
    /// Largest fluid speed, m/s.
    pub v_max: f64,
    /// Total energy loss rate, W per metre of width.
    pub loss_w: f64,
    /// Wall potential energy (Lennard-Jones walls), J per metre.
    pub wall_pot_j: f64,
    /// Power the (moving) walls deliver to the fluid, W per metre of width.
    pub wall_power_w: f64,
}

/// One SPH simulation: particles, parameters, derived constants, cell list and scratch.
#[derive(Debug)]
pub struct SphWorld {
    /// The parameters (read-only during the run).
    pub params: SphParams,
    /// Fluid particles.
    pub fluid: ParticleSet,
    /// Boundary particles.
    pub bound: ParticleSet,
    /// Motions of the moving boundary groups (group g > 0 uses `motions[g - 1]`).
    pub motions: Vec<Box<dyn BoundaryMotion>>,
    /// Cell grid; it is also the domain: a fluid particle outside it has escaped.
    pub grid: CellGrid,
    /// Walls for the penetration diagnostic.
    pub container: Option<Container>,
    /// Absorbing zones (wave tanks), applied after every step.
    pub damping: Vec<super::DampingZone>,
    /// Generating relaxation zones (wave tanks), applied after every step after the damping.
    pub relaxation: Vec<super::RelaxationZone>,
    /// Derived constants of the rate pass.
    pub consts: Constants,
    /// Simulated time, s.
    pub t_s: f64,
    /// Steps taken.
    pub step: u64,
    /// Energy dissipated so far (artificial, laminar and SPS viscosity, density diffusion),
    /// J per metre.
    pub dissipated_j: f64,
    /// Work done on the fluid by moving boundaries so far, J per metre.
    pub wall_work_j: f64,
    /// Droplet density resets so far (particle-steps, [`crate::sph::droplets`]).
    pub droplet_resets: u64,
    /// Summary of the last evaluation (the predictor-corrector's step uses it).
    pub last: EvalSummary,
    /// Whether the predictor-corrector has its first derivative.
    pub pc_started: bool,
    /// The last step size, s.
    pub dt_s: f64,
    /// Rate evaluations (neighbour passes) made by this process: the symplectic step makes
    /// two, the predictor-corrector one (plus one to start). Not checkpointed.
    pub evaluations: u64,
    pub(crate) fstarts: Vec<u32>,
    pub(crate) bstarts: Vec<u32>,
    sorter: CellSorter,
    pub(crate) rates: Vec<FluidRate>,
    pair_core: Vec<PairCore>,
    pair_extra: Vec<PairExtra>,
    /// The renormalisation matrices of the last evaluation (`gradient_correction =
    /// renormalised`; empty otherwise).
    renorm: Vec<[f64; 3]>,
    brates: Vec<f64>,
    tau: Vec<[f64; 3]>,
    bound_sorted: bool,
    pub(crate) pool: Option<rayon::ThreadPool>,
}

const CHUNK: usize = 256;

impl SphWorld {
    /// A world from particles and parameters. `domain` = `[x_min, x_max, z_min, z_max]` (m)
    /// bounds every particle for the whole run; `c0_m_s` is the speed of sound.
    pub fn new(
        params: SphParams,
        mut fluid: ParticleSet,
        mut bound: ParticleSet,
        domain: [f64; 4],
        c0_m_s: f64,
        motions: Vec<Box<dyn BoundaryMotion>>,
    ) -> Result<Self, SphError> {
        let p = &params;
        if !(p.dp_m > 0.0 && p.h_over_dp > 0.0) {
            return Err(SphError::invalid(
                "dp_m",
                "spacing and h/dp must be positive",
            ));
        }
        if !(c0_m_s > 0.0 && c0_m_s.is_finite()) {
            return Err(SphError::invalid(
                "c0_m_s",
                format!("speed of sound {c0_m_s} must be positive"),
            ));
        }
        if fluid.is_empty() {
            return Err(SphError::invalid("case", "no fluid particles"));
        }
        if let Some(&g) = bound.group.iter().max()
            && g as usize > motions.len()
        {
            return Err(SphError::invalid(
                "motions",
                format!("boundary group {g} has no motion"),
            ));
        }
        let h = p.h_m();
        let grid = CellGrid::new(domain[0], domain[1], domain[2], domain[3], 2.0 * h);
        if grid.cells() > 50_000_000 {
            return Err(SphError::invalid(
                "dp_m",
                "domain too large for this spacing (more than 5e7 cells)",
            ));
        }
        let eos = Tait::new(p.rho0_kg_m3, c0_m_s);
        let gmag = (p.gravity_m_s2[0].powi(2) + p.gravity_m_s2[1].powi(2)).sqrt();
        let lj_d = lennard_jones_strength(p, &fluid, gmag);
        let consts = Constants {
            h,
            dp: p.dp_m,
            support2: 4.0 * h * h,
            eta2: 0.01 * h * h,
            mass: p.rho0_kg_m3 * p.dp_m * p.dp_m,
            eos,
            alpha_c0: if p.viscosity == ViscosityKind::Artificial {
                p.alpha * c0_m_s
            } else {
                0.0
            },
            alpha_c0_bound: if p.viscosity == ViscosityKind::Artificial {
                p.alpha * c0_m_s * p.visco_bound_factor
            } else {
                0.0
            },
            g: p.gravity_m_s2,
            diffusion: p.density_diffusion,
            delta_coef: if p.density_diffusion == DensityDiffusion::None {
                0.0
            } else {
                2.0 * p.delta * h * c0_m_s
            },
            fourtakas_k: p.rho0_kg_m3 * gmag,
            xsph_eps: p.xsph_eps,
            shift: p.shifting > 0.0,
            shift_taylor: p.shifting_taylor,
            w_dp: kernel_w(p.kernel, h, p.dp_m),
            nu: if p.viscosity == ViscosityKind::LaminarSps {
                p.nu_m2_s
            } else {
                0.0
            },
            sps: p.viscosity == ViscosityKind::LaminarSps,
            renormalised: p.gradient_correction,
            renormalisation_weight: p.gradient_correction_weight,
            renormalisation_floor: p.gradient_correction_floor,
            renormalisation_wall_fraction: p.gradient_correction_wall_fraction,
            friction_k: if p.bed_friction_cf > 0.0 {
                p.bed_friction_cf / wall_fraction_length(p.kernel, h, p.dp_m)
            } else {
                0.0
            },
            boundary: p.boundary,
            lj_d,
            nt_beta: p.nt_beta,
        };
        fluid.finish();
        bound.finish();
        let pool = if params.threads == 1 {
            None
        } else {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(params.threads)
                    .build()
                    .map_err(|e| SphError::invalid("threads", e.to_string()))?,
            )
        };
        let nf = fluid.len();
        let nb = bound.len();
        let mut w = Self {
            params,
            fluid,
            bound,
            motions,
            grid,
            container: None,
            damping: Vec::new(),
            relaxation: Vec::new(),
            consts,
            t_s: 0.0,
            step: 0,
            dissipated_j: 0.0,
            wall_work_j: 0.0,
            droplet_resets: 0,
            last: EvalSummary::default(),
            pc_started: false,
            evaluations: 0,
            dt_s: 0.0,
            fstarts: Vec::new(),
            bstarts: Vec::new(),
            sorter: CellSorter::default(),
            rates: vec![FluidRate::default(); nf],
            pair_core: Vec::new(),
            pair_extra: Vec::new(),
            renorm: Vec::new(),
            brates: vec![0.0; nb],
            tau: Vec::new(),
            bound_sorted: false,
            pool,
        };
        w.check_state()?;
        w.sort();
        w.update_pressure();
        Ok(w)
    }

    /// Make the domain periodic in x over `[x_min_m, x_max_m)` (a channel without end walls: a particle leaving one end re-enters at the other,
    /// and pairs across the ends interact through their nearest images). The x extent must
    /// hold at least three kernel supports, and the particles (fluid and boundary) must be
    /// laid out periodically by the caller: spacing that divides the period.
    pub fn with_periodic_x(mut self, x_min_m: f64, x_max_m: f64) -> Result<Self, SphError> {
        let g = &self.grid;
        let (x0, x1) = (x_min_m, x_max_m);
        let grid = super::neighbours::CellGrid::periodic_x(
            x0,
            x1,
            g.z_min,
            g.z_max(),
            2.0 * self.consts.h,
        )
        .ok_or_else(|| {
            SphError::invalid(
                "domain",
                format!(
                    "a periodic domain {:.4} m long must hold at least three kernel supports ({:.4} m)",
                    x1 - x0,
                    6.0 * self.consts.h
                ),
            )
        })?;
        self.grid = grid;
        self.bound_sorted = false;
        self.check_state()?;
        self.sort();
        self.update_pressure();
        Ok(self)
    }

    /// Number of fluid particles.
    pub fn n_fluid(&self) -> usize {
        self.fluid.len()
    }

    /// The equation of state.
    pub fn eos(&self) -> Tait {
        self.consts.eos
    }

    /// Whether any boundary particle moves.
    pub fn has_moving(&self) -> bool {
        !self.motions.is_empty() && self.bound.group.iter().any(|&g| g > 0)
    }

    /// Sort the fluid (and, when they move or on the first call, the boundary) by cell.
    pub fn sort(&mut self) {
        self.sorter
            .sort(&self.grid, &mut self.fluid, &mut self.fstarts);
        if !self.bound_sorted || self.has_moving() {
            self.sorter
                .sort(&self.grid, &mut self.bound, &mut self.bstarts);
            self.bound_sorted = true;
        }
    }

    /// Place moving boundary particles at time `t_s` (positions and velocities).
    pub fn move_boundaries(&mut self, t_s: f64) {
        if self.motions.is_empty() {
            return;
        }
        let b = &mut self.bound;
        for i in 0..b.len() {
            let g = b.group[i] as usize;
            if g == 0 {
                continue;
            }
            let m = &self.motions[g - 1];
            let p0 = [b.x_ref[i], b.z_ref[i]];
            let p = m.position(p0, t_s);
            let v = m.velocity(p0, t_s);
            b.x[i] = p[0];
            b.z[i] = p[1];
            b.u[i] = v[0];
            b.w[i] = v[1];
        }
    }

    /// Pressure and P/rho^2 of every particle from its density.
    pub fn update_pressure(&mut self) {
        let eos = self.consts.eos;
        for s in [&mut self.fluid, &mut self.bound] {
            for i in 0..s.len() {
                let r = s.rho[i];
                let p = eos.pressure(r);
                s.p[i] = p;
                s.pt[i] = p / (r * r);
            }
        }
    }

    /// Evaluate all rates at the current state: fluid accelerations and density rates (into
    /// `fluid.ax/az/drho`), boundary density rates (`bound.drho`). Returns the maxima and sums.
    pub fn eval(&mut self) -> EvalSummary {
        self.evaluations += 1;
        match self.params.kernel {
            KernelKind::WendlandC2 => self.eval_k(&WendlandC2::with_h(self.consts.h)),
            KernelKind::CubicSpline => self.eval_k(&CubicSpline::with_h(self.consts.h)),
            KernelKind::CubicSplineTc => self.eval_k(&CubicSplineTc::with_h(self.consts.h)),
            KernelKind::Vaughan => self.eval_k(&Vaughan::with_h(self.consts.h)),
        }
    }

    fn eval_k<K: Kernel>(&mut self, k: &K) -> EvalSummary {
        self.update_pressure();
        let extrapolated = self.consts.boundary == BoundaryKind::Dynamic
            && self.params.wall_pressure == WallPressure::Extrapolated;
        if extrapolated {
            self.extrapolate_wall_pressure(k);
        }
        let moving = self.has_moving();
        let Self {
            fluid,
            bound,
            grid,
            consts,
            fstarts,
            bstarts,
            rates,
            pair_core,
            pair_extra,
            renorm,
            brates,
            tau,
            pool,
            ..
        } = self;
        let (f, b, grid, c) = (&*fluid, &*bound, &*grid, &*consts);
        let (fs, bs) = (&fstarts[..], &bstarts[..]);
        if c.sps {
            tau.resize(f.len(), [0.0; 3]);
            par_fill(pool.as_ref(), tau, |i| {
                sps_tau(i, k, c.support2, c.mass, c.dp, grid, f, fs)
            });
        } else {
            tau.clear();
        }
        all_pairs(
            pool.as_ref(),
            k,
            c,
            grid,
            f,
            fs,
            b,
            bs,
            &tau[..],
            pair_core,
            pair_extra,
            renorm,
        );
        let (pc, pe, lm) = (&pair_core[..], &pair_extra[..], &renorm[..]);
        par_fill(pool.as_ref(), rates, |i| {
            fluid_rate(i, k, c, grid, f, &pc[i], pe.get(i), lm.get(i), b, bs)
        });
        let dynamic = c.boundary == BoundaryKind::Dynamic;
        if dynamic && !b.is_empty() {
            par_fill(pool.as_ref(), brates, |i| {
                boundary_drho(i, k, c, grid, b, f, fs)
            });
        }
        let wp = if moving {
            wall_power(k, c, grid, b, f, fs, lm)
        } else {
            0.0
        };
        // unpack and reduce in a fixed (serial) order: deterministic for any thread count
        let mut s = EvalSummary::default();
        let m = c.mass;
        for (i, r) in rates.iter().enumerate() {
            fluid.ax[i] = r.ax;
            fluid.az[i] = r.az;
            fluid.drho[i] = r.drho;
            s.a_max = s.a_max.max(r.ax * r.ax + r.az * r.az);
            s.sig_max = s.sig_max.max(r.sig);
            s.v_max = s
                .v_max
                .max(fluid.u[i] * fluid.u[i] + fluid.w[i] * fluid.w[i]);
            s.loss_w += m * r.loss;
            s.wall_pot_j += m * r.pot;
        }
        s.wall_power_w = wp;
        s.a_max = s.a_max.sqrt();
        s.v_max = s.v_max.sqrt();
        if dynamic {
            bound.drho.copy_from_slice(brates);
            if extrapolated {
                // fixed walls take their density from the fluid (extrapolate_wall_pressure)
                for i in 0..bound.len() {
                    if bound.group[i] == 0 {
                        bound.drho[i] = 0.0;
                    }
                }
            }
        } else {
            bound.drho.iter_mut().for_each(|d| *d = 0.0);
        }
        self.last = s;
        s
    }

    /// Fixed walls' pressure and density from the fluid ([`WallPressure::Extrapolated`],
    /// [`crate::sph::equations::rates::wall_pressure_extrapolated`]), clamped at zero (no
    /// tension at a wall: a negative wall pressure would hold the water onto it). Moving walls
    /// keep the continuity density (their acceleration would enter the formula).
    fn extrapolate_wall_pressure<K: Kernel>(&mut self, k: &K) {
        let Self {
            fluid,
            bound,
            grid,
            consts,
            fstarts,
            brates,
            pool,
            ..
        } = self;
        let (f, b, grid, c) = (&*fluid, &*bound, &*grid, &*consts);
        let fs = &fstarts[..];
        par_fill(pool.as_ref(), brates, |i| {
            if b.group[i] != 0 {
                return f64::NAN;
            }
            wall_pressure_extrapolated(i, k, c, grid, b, f, fs).unwrap_or(f64::NAN)
        });
        let eos = c.eos;
        for (i, &p) in brates.iter().enumerate() {
            if p.is_nan() {
                continue;
            }
            let p = p.max(0.0);
            let r = eos.density(p);
            // the integrators advance a wall's density from its start-of-step copy with the
            // (zeroed) rate: the copy takes the value too, which is a function of the fluid's
            // state here, not a state of its own
            bound.rho[i] = r;
            bound.rho0[i] = r;
            bound.p[i] = p;
            bound.pt[i] = p / (r * r);
        }
    }

    /// The XSPH corrections of the last evaluation, m/s (zero when XSPH is off).
    pub(crate) fn xsph(&self, i: usize) -> (f64, f64) {
        let r = &self.rates[i];
        (r.xs_x, r.xs_z)
    }

    /// Shepard re-initialisation of the fluid density, `rho_a = sum m W / sum (m/rho) W`
    /// (fluid neighbours and the particle itself).
    pub fn shepard(&mut self) {
        match self.params.kernel {
            KernelKind::WendlandC2 => self.shepard_k(&WendlandC2::with_h(self.consts.h)),
            KernelKind::CubicSpline => self.shepard_k(&CubicSpline::with_h(self.consts.h)),
            KernelKind::CubicSplineTc => self.shepard_k(&CubicSplineTc::with_h(self.consts.h)),
            KernelKind::Vaughan => self.shepard_k(&Vaughan::with_h(self.consts.h)),
        }
    }

    fn shepard_k<K: Kernel>(&mut self, k: &K) {
        let Self {
            fluid,
            grid,
            consts,
            fstarts,
            pool,
            ..
        } = self;
        let (f, grid, c, fs) = (&*fluid, &*grid, &*consts, &fstarts[..]);
        let mut out = vec![0.0; f.len()];
        par_fill(pool.as_ref(), &mut out, |i| {
            let w0 = k.w(0.0);
            let (mut num, mut den) = (w0, w0 / f.rho[i]);
            for (a, e, ox) in grid.block(f.cell[i], fs) {
                for j in a..e {
                    let r2 = (f.x[i] - ox - f.x[j]).powi(2) + (f.z[i] - f.z[j]).powi(2);
                    if j == i || r2 >= c.support2 {
                        continue;
                    }
                    let w = k.w(r2.sqrt());
                    num += w;
                    den += w / f.rho[j];
                }
            }
            num / den
        });
        fluid.rho.copy_from_slice(&out);
    }

    /// Check the current state; on failure name the offending particles.
    pub fn check_state(&self) -> Result<(), SphError> {
        let rho0 = self.params.rho0_kg_m3;
        let (lo, hi) = (
            self.params.rho_min_ratio * rho0,
            self.params.rho_max_ratio * rho0,
        );
        let mut bad_nan = Vec::new();
        let mut bad_rho = Vec::new();
        let mut bad_out = Vec::new();
        for (set, fluid) in [(&self.fluid, true), (&self.bound, false)] {
            for i in 0..set.len() {
                let fin = set.x[i].is_finite()
                    && set.z[i].is_finite()
                    && set.u[i].is_finite()
                    && set.w[i].is_finite()
                    && set.rho[i].is_finite();
                if !fin {
                    bad_nan.push(set.state(i, fluid));
                } else if set.rho[i] < lo || set.rho[i] > hi {
                    bad_rho.push(set.state(i, fluid));
                } else if !self.grid.contains(set.x[i], set.z[i]) {
                    bad_out.push(set.state(i, fluid));
                }
            }
        }
        let (kind, list) = if !bad_nan.is_empty() {
            (DivergenceKind::NotFinite, bad_nan)
        } else if !bad_rho.is_empty() {
            (
                DivergenceKind::DensityOutOfRange {
                    min_kg_m3: lo,
                    max_kg_m3: hi,
                },
                bad_rho,
            )
        } else if !bad_out.is_empty() {
            (DivergenceKind::Escaped, bad_out)
        } else {
            return Ok(());
        };
        let count = list.len();
        let mut particles = list;
        particles.sort_by_key(|p| p.id);
        particles.truncate(20);
        Err(SphError::Diverged {
            step: self.step,
            t_s: self.t_s,
            kind,
            count,
            particles,
        })
    }
}

/// Fill `out[i] = f(i)` in parallel chunks (or serially without a pool); each element depends
/// only on `i`, so the result is the same for any thread count.
pub(crate) fn par_fill<T: Send, F: Fn(usize) -> T + Sync>(
    pool: Option<&rayon::ThreadPool>,
    out: &mut [T],
    f: F,
) {
    match pool {
        None => {
            for (i, o) in out.iter_mut().enumerate() {
                *o = f(i);
            }
        }
        Some(p) => p.install(|| {
            out.par_chunks_mut(CHUNK).enumerate().for_each(|(ci, ch)| {
                let base = ci * CHUNK;
                for (k, o) in ch.iter_mut().enumerate() {
                    *o = f(base + k);
                }
            })
        }),
    }
}

impl SphWorld {
    /// After a checkpoint was loaded into the arrays: rebuild the cell list (the stable
    /// counting sort of an already sorted set is the identity, so the run continues
    /// bit-for-bit).
    pub(crate) fn resume_sorted(&mut self) {
        self.bound_sorted = false;
        self.sort();
        self.update_pressure();
    }
}

/// [`crate::sph::equations::rates::wall_fraction_length_m`] for kernel `kind`, m.
pub fn wall_fraction_length(kind: KernelKind, h_m: f64, dp_m: f64) -> f64 {
    use crate::sph::equations::rates::wall_fraction_length_m as l;
    match kind {
        KernelKind::WendlandC2 => l(&WendlandC2::with_h(h_m), h_m, dp_m),
        KernelKind::CubicSpline => l(&CubicSpline::with_h(h_m), h_m, dp_m),
        KernelKind::CubicSplineTc => l(&CubicSplineTc::with_h(h_m), h_m, dp_m),
        KernelKind::Vaughan => l(&Vaughan::with_h(h_m), h_m, dp_m),
    }
}

/// The kernel value W(r) of kind `kind` with smoothing length `h_m`, 1/m^2.
pub fn kernel_w(kind: KernelKind, h_m: f64, r_m: f64) -> f64 {
    match kind {
        KernelKind::WendlandC2 => WendlandC2::with_h(h_m).w(r_m),
        KernelKind::CubicSpline => CubicSpline::with_h(h_m).w(r_m),
        KernelKind::CubicSplineTc => CubicSplineTc::with_h(h_m).w(r_m),
        KernelKind::Vaughan => Vaughan::with_h(h_m).w(r_m),
    }
}

/// Strength D of the study's ghost Lennard-Jones walls (BRIEF eq. 20), m^2/s^2: the
/// `lj_strength_m2_s2` given, or, when it is 0 (the default), `5 g H` with H the initial
/// water's height (the fluid's z extent plus one spacing), inside BRIEF's range gH to 10 gH.
/// Without gravity (the elliptic drop) the scale is the fluid's largest initial speed
/// squared. 0 for the other wall models, which do not use it.
fn lennard_jones_strength(p: &SphParams, fluid: &ParticleSet, gmag_m_s2: f64) -> f64 {
    if p.boundary != BoundaryKind::GhostLj {
        return 0.0;
    }
    if p.lj_strength_m2_s2 > 0.0 {
        return p.lj_strength_m2_s2;
    }
    let (lo, hi) = fluid
        .z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &z| {
            (lo.min(z), hi.max(z))
        });
    let height_m = (hi - lo).max(0.0) + p.dp_m;
    let v2 = fluid
        .u
        .iter()
        .zip(&fluid.w)
        .fold(0.0f64, |m, (u, w)| m.max(u * u + w * w));
    (5.0 * gmag_m_s2 * height_m).max(v2)
}
