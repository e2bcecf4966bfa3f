//! Run parameters of the SPH solver: plain, documented data with `Default` as the only source
//! of defaults (STYLE.md B, habit 1). Choices the study compared are enums.

use serde::{Deserialize, Serialize};

/// The smoothing kernel (BRIEF eq. 15-18).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// Wendland C2 (default): no pairing instability, smooth, cheap.
    WendlandC2,
    /// Cubic spline (BRIEF eq. 15), prone to pairing below q = 2/3.
    CubicSpline,
    /// Cubic spline with the Thomas-Couchman gradient (BRIEF eq. 16).
    CubicSplineTc,
    /// The study's monotonic-gradient kernel (BRIEF eq. 17-18).
    Vaughan,
}

/// The time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Symplectic position-Verlet of DualSPHysics (REFERENCES.md 5.7), default.
    Symplectic,
    /// The study's predictor-corrector (Monaghan's variant reusing the last derivative).
    PredictorCorrector,
}

/// The wall model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryKind {
    /// Dynamic boundary particles (Crespo et al. 2007), several layers, default.
    Dynamic,
    /// One row of ghost points with a Lennard-Jones repulsion (BRIEF eq. 20).
    GhostLj,
    /// Monaghan-Kos normal/tangential boundary force (BRIEF eq. 21).
    NormalTangential,
}

/// How the dynamic boundary particles of fixed walls get their pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallPressure {
    /// Density by the continuity equation with the fluid neighbours (Crespo et al. 2007, the
    /// DualSPHysics DBC). Default.
    Continuity,
    /// Pressure extrapolated from the fluid neighbours with the hydrostatic correction (Adami,
    /// Hu and Adams 2012, eq. 27), density from it through the equation of state: no memory
    /// of the initial state ([`crate::sph::equations::rates::wall_pressure_extrapolated`]).
    Extrapolated,
}

/// The viscosity model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViscosityKind {
    /// Monaghan artificial viscosity (BRIEF eq. 11), coefficient `alpha`.
    Artificial,
    /// Laminar viscosity `nu_m2_s` (Lo and Shao 2002) plus SPS turbulence (Dalrymple and Rogers 2006).
    LaminarSps,
}

/// Density diffusion (delta-SPH family, REFERENCES.md 5.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DensityDiffusion {
    /// None (the study's scheme).
    None,
    /// Molteni and Colagrossi (2009).
    MolteniColagrossi,
    /// Fourtakas et al. (2019), hydrostatic part removed; boundary neighbours left out of the
    /// sum (DualSPHysics DDT=3). Default.
    Fourtakas,
    /// Antuono et al. (2010), the delta-SPH of Antuono, Colagrossi, Marrone and Molteni: the
    /// Molteni-Colagrossi term less the renormalised density gradients of the pair's two
    /// particles, so that any linear density field (the hydrostatic one, and the wave's own
    /// to first order) diffuses nowhere, at the free surface as inside (the renormalisation
    /// corrects the kernel's truncation there); fluid neighbours only, as Fourtakas. Costs one
    /// more neighbour pass per rate evaluation ([`crate::sph::equations::pairs`]).
    Antuono,
}

/// All numerical parameters of an SPH run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SphParams {
    /// Initial particle spacing dp, m. Default 0.01 (cases set their own).
    pub dp_m: f64,
    /// Smoothing length over spacing, h/dp. Default 1.5: with Wendland C2 (support 2h = 3 dp)
    /// about 28 neighbours in 2D; the kernel-gradient moment is 0.997 of its continuum value
    /// there against 0.974 at 1.3 dp (PySPH's reference dam-break ratio), and the seiche
    /// period error doubles at 1.3 dp (-6.3 % against -3.0 % at 25 layers per depth).
    pub h_over_dp: f64,
    /// Kernel. Default Wendland C2.
    pub kernel: KernelKind,
    /// Time integrator. Default symplectic.
    pub integrator: IntegratorKind,
    /// Wall model. Default dynamic boundary particles.
    pub boundary: BoundaryKind,
    /// Pressure of the dynamic boundary particles of fixed walls. Default continuity.
    pub wall_pressure: WallPressure,
    /// Viscosity model. Default artificial.
    pub viscosity: ViscosityKind,
    /// Artificial viscosity coefficient alpha (BRIEF eq. 11). Default 0.01 (DualSPHysics waves).
    pub alpha: f64,
    /// Factor on the artificial viscosity between fluid and wall particles (DualSPHysics
    /// `ViscoBoundFactor`). Default 1. The artificial viscosity stands for ~100 times water's:
    /// on a bed it acts as an unphysical laminar boundary layer that drains waves (Keulegan's
    /// decay), so the wave cases set 0 (a free-slip bed).
    pub visco_bound_factor: f64,
    /// Kinematic viscosity for the laminar model, m^2/s. Default 1e-6 (water).
    pub nu_m2_s: f64,
    /// Quadratic bed-friction coefficient C_f of the fixed walls: a wall shear stress
    /// `tau = rho C_f |u_t| u_t` on the tangential velocity of the water next to them
    /// (the shallow-water bed law, BRIEF section 4's missing bed resistance), spread over the
    /// first particle layers by the wall's kernel volume fraction (see
    /// [`crate::sph::equations::rates`]). Scale: smooth laboratory beds 0.002-0.004
    /// (Blasius), sand 0.005-0.01, reef 0.02-0.1. Moving walls (the paddle) carry none.
    /// Default 0 (off).
    pub bed_friction_cf: f64,
    /// Density diffusion. Default Fourtakas.
    pub density_diffusion: DensityDiffusion,
    /// Density diffusion coefficient delta. Default 0.1.
    pub delta: f64,
    /// Renormalised kernel gradients in the fluid pairs' continuity and pressure force
    /// (Bonet and Lok 1999; [`crate::sph::equations::pairs`]): key `gradient_correction`,
    /// `none` (the default here) or `renormalised` (the wave cases' default,
    /// [`crate::sph::cases::wave_defaults`]).
    pub gradient_correction: bool,
    /// The weight beta of the renormalisation, `L = I + beta (M^-1 - I)` (key
    /// `gradient_correction_weight`, 0 to 1; read only with `gradient_correction =
    /// renormalised`). Default 1 (Bonet and Lok's full correction); the wave cases' 0.5
    /// ([`crate::sph::cases::WAVE_GRADIENT_CORRECTION_WEIGHT`]).
    pub gradient_correction_weight: f64,
    /// The smallest eigenvalue of the moment matrix M that the renormalisation inverts as it
    /// is (key `gradient_correction_floor`, 0 to 1): smaller ones are raised to it, so no
    /// direction's gradient is stretched by more than `1/floor` at full weight. Default 0.5
    /// (a flat free surface's top row, half a support; see
    /// [`crate::sph::equations::pairs`]); 0 inverts M as it is wherever its determinant
    /// allows (session 18's scheme).
    pub gradient_correction_floor: f64,
    /// Next to a wall the weight tapers to zero, `beta (1 - B_a/B_off)` clamped to [0, beta],
    /// with `B_a = sum_wall V_b W_ab` the walls' kernel volume fraction at the particle (1/2 on
    /// the wall's face, 0 beyond 2h of it): key `gradient_correction_wall_fraction` = `B_off`
    /// (positive; default 0.02: plain gradients in the rows within about 1.5 dp of the bed at
    /// h = 1.5 dp, 2.5 dp at h = 2.5 dp; `inf` keeps the full weight at the walls). Why: there
    /// the wall particles complete the support, so the correction is for the free surface
    /// alone where the layer is thinner than the support (a swash), and there its stiffer,
    /// tension-carrying continuity let particles sink into the bed (Synolakis' case, session
    /// 19; [`crate::sph::equations::pairs`]).
    pub gradient_correction_wall_fraction: f64,
    /// Droplets hold no tension: a fluid particle with no fluid neighbour within the kernel
    /// support has its density raised to rho0 whenever it falls below
    /// ([`crate::sph::droplets`]). Default on; `--set droplets=continuity` leaves every density
    /// to the continuity equation.
    pub droplet_floor: bool,
    /// XSPH coefficient epsilon (BRIEF eq. 13); 0 disables. Default 0.
    pub xsph_eps: f64,
    /// Shepard density re-initialisation every this many steps; 0 disables. Default 0.
    pub shepard_every: u32,
    /// Particle shifting coefficient A (Fickian shifting, Lind et al. 2012 with the
    /// velocity-scaled diffusion `D = A h |u| dt` of Skillen et al. 2013; see
    /// [`crate::sph::shifting`]); 0 disables. Default 0.
    pub shifting: f64,
    /// Whether a shifted particle's velocity and density are corrected to its new position by
    /// a first-order Taylor expansion (`phi += dr . grad phi`, Xu, Stansby and Laurence 2009,
    /// eq. 23; [`crate::sph::shifting`]). Key `shifting_correction = none | taylor`. Default
    /// false (none).
    pub shifting_taylor: bool,
    /// Whether every particle within 2h of a free-surface particle shifts only along the
    /// surface (`shifting_surface = region`, Sun et al. 2017's free-surface region) rather than
    /// only those whose own `div r` is low (`div-r`, sessions 3-7; [`crate::sph::shifting`]).
    /// Default true (region): the div-r band lets the truncated rows below the surface be
    /// pushed up into it at every step.
    pub shifting_region: bool,
    /// Reference density rho0, kg/m^3. Default 1000.
    pub rho0_kg_m3: f64,
    /// Mach number target: c0 = v_ref / mach with the case's reference speed. Default 0.1.
    pub mach: f64,
    /// Speed of sound c0, m/s; when set it overrides the Mach target. Default none.
    pub c0_m_s: Option<f64>,
    /// CFL number of the variable time step (REFERENCES.md 5.7). Default 0.2.
    pub cfl: f64,
    /// Gravity (x, z), m/s^2. Default (0, -9.81).
    pub gravity_m_s2: [f64; 2],
    /// End of the run, s of simulated time. Default 1 (cases set their own).
    pub t_end_s: f64,
    /// Interval between outputs (frames, energy rows, checkpoint), s. Default 0.05.
    pub output_every_s: f64,
    /// Worker threads; 0 uses rayon's default (all cores). Default 0.
    pub threads: usize,
    /// VMOSS-like settling: for this many initial steps, zero horizontal velocities every step
    /// and all velocities every `settling_reset_every` steps. Default 0 (no settling needed:
    /// the cases start hydrostatic).
    pub settling_steps: u32,
    /// See `settling_steps`. Default 10.
    pub settling_reset_every: u32,
    /// Lennard-Jones strength D for ghost walls (BRIEF eq. 20), m^2/s^2; 0 means 5 g H with
    /// H the initial water's height (`SphWorld::new`; the JSON reports the value used).
    /// Default 0.
    pub lj_strength_m2_s2: f64,
    /// beta of the normal/tangential wall's approach term (BRIEF eq. 21). Default 1.
    pub nt_beta: f64,
    /// Lowest density accepted, as a fraction of rho0, before the run is declared diverged. Default 0.8.
    pub rho_min_ratio: f64,
    /// Highest density accepted, as a fraction of rho0. Default 1.25.
    pub rho_max_ratio: f64,
    /// Stop after this many steps even before `t_end_s` (0: no limit). Default 0.
    pub max_steps: u64,
}

impl Default for SphParams {
    fn default() -> Self {
        Self {
            dp_m: 0.01,
            h_over_dp: 1.5,
            kernel: KernelKind::WendlandC2,
            integrator: IntegratorKind::Symplectic,
            boundary: BoundaryKind::Dynamic,
            wall_pressure: WallPressure::Continuity,
            viscosity: ViscosityKind::Artificial,
            alpha: 0.01,
            visco_bound_factor: 1.0,
            nu_m2_s: 1e-6,
            bed_friction_cf: 0.0,
            density_diffusion: DensityDiffusion::Fourtakas,
            delta: 0.1,
            gradient_correction: false,
            gradient_correction_weight: 1.0,
            gradient_correction_floor: 0.5,
            gradient_correction_wall_fraction: 0.02,
            droplet_floor: true,
            xsph_eps: 0.0,
            shepard_every: 0,
            shifting: 0.0,
            shifting_taylor: false,
            shifting_region: true,
            rho0_kg_m3: 1000.0,
            mach: 0.1,
            c0_m_s: None,
            cfl: 0.2,
            gravity_m_s2: [0.0, -crate::GRAVITY_M_S2],
            t_end_s: 1.0,
            output_every_s: 0.05,
            threads: 0,
            settling_steps: 0,
            settling_reset_every: 10,
            lj_strength_m2_s2: 0.0,
            nt_beta: 1.0,
            rho_min_ratio: 0.8,
            rho_max_ratio: 1.25,
            max_steps: 0,
        }
    }
}

impl SphParams {
    /// Smoothing length h, m.
    pub fn h_m(&self) -> f64 {
        self.h_over_dp * self.dp_m
    }

    /// Apply one `KEY=VALUE` override of the keys every case accepts (CONTRACT.md).
    /// Returns `Ok(false)` when the key is not a solver key (it may be a case key).
    pub fn set(&mut self, key: &str, value: &str) -> Result<bool, super::SphError> {
        use super::SphError;
        let num = |v: &str| -> Result<f64, SphError> {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| SphError::invalid(key, format!("expected a number, got {v:?}")))
        };
        let pos = |v: &str| -> Result<f64, SphError> {
            let x = num(v)?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(SphError::invalid(
                    key,
                    format!("expected a positive number, got {v}"),
                ))
            }
        };
        let nonneg = |v: &str| -> Result<f64, SphError> {
            let x = num(v)?;
            if x >= 0.0 {
                Ok(x)
            } else {
                Err(SphError::invalid(
                    key,
                    format!("expected a number >= 0, got {v}"),
                ))
            }
        };
        let int = |v: &str| -> Result<u64, SphError> {
            v.trim().parse::<u64>().map_err(|_| {
                SphError::invalid(key, format!("expected a whole number >= 0, got {v:?}"))
            })
        };
        let choice = |v: &str, names: &[&str]| -> Result<usize, SphError> {
            names.iter().position(|n| *n == v.trim()).ok_or_else(|| {
                SphError::invalid(
                    key,
                    format!("expected one of {}, got {v:?}", names.join(", ")),
                )
            })
        };
        match key {
            "dp_m" => self.dp_m = pos(value)?,
            "h_over_dp" => self.h_over_dp = pos(value)?,
            "t_end_s" => self.t_end_s = pos(value)?,
            "output_every_s" => self.output_every_s = pos(value)?,
            "kernel" => {
                self.kernel = [
                    KernelKind::WendlandC2,
                    KernelKind::CubicSpline,
                    KernelKind::CubicSplineTc,
                    KernelKind::Vaughan,
                ][choice(
                    value,
                    &["wendland-c2", "cubic-spline", "cubic-spline-tc", "vaughan"],
                )?]
            }
            "integrator" => {
                self.integrator = [
                    IntegratorKind::Symplectic,
                    IntegratorKind::PredictorCorrector,
                ][choice(value, &["symplectic", "predictor-corrector"])?]
            }
            "boundary" => {
                self.boundary = [
                    BoundaryKind::Dynamic,
                    BoundaryKind::GhostLj,
                    BoundaryKind::NormalTangential,
                ][choice(value, &["dynamic", "ghost-lj", "normal-tangential"])?]
            }
            "wall_pressure" => {
                self.wall_pressure = [WallPressure::Continuity, WallPressure::Extrapolated]
                    [choice(value, &["continuity", "extrapolated"])?]
            }
            "viscosity" => {
                // a number is the artificial viscosity's alpha; otherwise a model name
                if let Ok(a) = value.trim().parse::<f64>() {
                    self.viscosity = ViscosityKind::Artificial;
                    self.alpha = nonneg(&a.to_string())?;
                } else {
                    self.viscosity = [ViscosityKind::Artificial, ViscosityKind::LaminarSps]
                        [choice(value, &["artificial", "laminar-sps"])?]
                }
            }
            "alpha" => self.alpha = nonneg(value)?,
            "visco_bound_factor" => self.visco_bound_factor = nonneg(value)?,
            "nu_m2_s" => self.nu_m2_s = nonneg(value)?,
            "bed_friction_cf" => self.bed_friction_cf = nonneg(value)?,
            "density_diffusion" => {
                self.density_diffusion = [
                    DensityDiffusion::None,
                    DensityDiffusion::MolteniColagrossi,
                    DensityDiffusion::Fourtakas,
                    DensityDiffusion::Antuono,
                ][choice(
                    value,
                    &["none", "molteni-colagrossi", "fourtakas", "antuono"],
                )?]
            }
            "delta" => self.delta = nonneg(value)?,
            "gradient_correction" => {
                self.gradient_correction = choice(value, &["none", "renormalised"])? == 1
            }
            "gradient_correction_weight" => {
                let b = nonneg(value)?;
                if b > 1.0 {
                    return Err(SphError::invalid(
                        key,
                        format!("expected a weight from 0 to 1, got {value}"),
                    ));
                }
                self.gradient_correction_weight = b
            }
            "gradient_correction_floor" => {
                let f = nonneg(value)?;
                if f > 1.0 {
                    return Err(SphError::invalid(
                        key,
                        format!("expected an eigenvalue floor from 0 to 1, got {value}"),
                    ));
                }
                self.gradient_correction_floor = f
            }
            "gradient_correction_wall_fraction" => {
                let f: f64 = value.trim().parse().map_err(|_| {
                    SphError::invalid(
                        key,
                        format!("expected a positive number or inf, got {value}"),
                    )
                })?;
                if f.is_nan() || f <= 0.0 {
                    return Err(SphError::invalid(
                        key,
                        format!("expected a positive number or inf, got {value}"),
                    ));
                }
                self.gradient_correction_wall_fraction = f
            }
            "droplets" => self.droplet_floor = choice(value, &["continuity", "floor"])? == 1,
            "xsph" | "xsph_eps" => self.xsph_eps = nonneg(value)?,
            "shepard_every" => self.shepard_every = int(value)? as u32,
            "shifting" => self.shifting = nonneg(value)?,
            "shifting_surface" => self.shifting_region = choice(value, &["div-r", "region"])? == 1,
            "shifting_correction" => {
                self.shifting_taylor = choice(value, &["none", "taylor"])? == 1
            }
            "rho0_kg_m3" => self.rho0_kg_m3 = pos(value)?,
            "mach" => self.mach = pos(value)?,
            "c0_m_s" => self.c0_m_s = Some(pos(value)?),
            "cfl" => {
                let c = pos(value)?;
                if c > 1.0 {
                    return Err(SphError::invalid(
                        key,
                        format!("expected 0 < cfl <= 1, got {c}"),
                    ));
                }
                self.cfl = c
            }
            "gravity_m_s2" => self.gravity_m_s2 = [0.0, -nonneg(value)?],
            "threads" => self.threads = int(value)? as usize,
            "settling_steps" => self.settling_steps = int(value)? as u32,
            "settling_reset_every" => self.settling_reset_every = (int(value)? as u32).max(1),
            "lj_strength_m2_s2" => self.lj_strength_m2_s2 = nonneg(value)?,
            "nt_beta" => self.nt_beta = nonneg(value)?,
            "max_steps" => self.max_steps = int(value)?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_renormalisation_keys_take_their_ranges_and_name_themselves_otherwise() {
        let mut p = SphParams::default();
        assert!(p.set("gradient_correction_floor", "0.3").unwrap());
        assert_eq!(p.gradient_correction_floor, 0.3);
        assert!(p.set("gradient_correction_floor", "0").unwrap());
        assert!(p.set("gradient_correction_wall_fraction", "inf").unwrap());
        assert_eq!(p.gradient_correction_wall_fraction, f64::INFINITY);
        assert!(p.set("gradient_correction_wall_fraction", " 0.05").unwrap());
        assert_eq!(p.gradient_correction_wall_fraction, 0.05);
        for (k, v) in [
            ("gradient_correction_floor", "1.5"),
            ("gradient_correction_floor", "-0.1"),
            ("gradient_correction_wall_fraction", "0"),
            ("gradient_correction_wall_fraction", "-1"),
            ("gradient_correction_wall_fraction", "nan"),
            ("gradient_correction_wall_fraction", "lots"),
            ("gradient_correction_weight", "2"),
        ] {
            let e = p.set(k, v).expect_err(v).to_string();
            assert!(e.contains(k), "{k}={v}: {e}");
        }
    }
}
