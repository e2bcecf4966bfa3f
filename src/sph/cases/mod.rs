//! Built-in cases (BRIEF section 5; CONTRACT.md `surfbreak sph`) and the geometry helpers
//! they are built from (also the API issue 6 builds wavemakers and beaches with).

pub mod bed_layer;
pub mod breaking;
pub mod crest;
mod dambreak;
mod elliptic_drop;
mod hydrostatic;
mod profile_case;
mod seiche;
mod solitary_tank;
pub mod streamline_lattice;
pub mod surface_fill;
// issue 6, h-cnoidal: piston wavemaker and the cnoidal-tank case

// issue 6, beaches (breaking detection, plane beach, Synolakis, bed layer)
pub mod cnoidal_channel;
pub mod cnoidal_tank;
pub mod plane_beach;
pub mod synolakis;
pub mod wavemaker;

pub use dambreak::{
    MARTIN_MOYCE_SQUARE, MARTIN_MOYCE_SQUARE_HEIGHT, column_height_m as dambreak_column_height_m,
    front_m as dambreak_front_m,
};
pub use hydrostatic::pressure_error as hydrostatic_pressure_error;
pub use profile_case::{ProfileLine, ProfileProbe, ProfileSetup};
pub use seiche::{
    linear_period as seiche_linear_period, period_from_rows as seiche_period_from_rows,
};
pub use solitary_tank::{CrestSummary, SolitaryProbe, crest_summary as solitary_tank_summary};

use super::params::{BoundaryKind, SphParams};
use super::{ParticleSet, SphError, SphWorld, Tait};

/// Names of the built-in cases this module builds, in [`CASE_TABLE`] order.
pub fn case_names() -> Vec<&'static str> {
    CASE_TABLE.iter().map(|c| c.name).collect()
}

/// What a case measures at each output and reports at the end. Rows are the run's state
/// (kept in checkpoints), so a probe keeps no state of its own: everything it reports is a
/// function of the world and the rows.
pub trait CaseProbe: Send + Sync + std::fmt::Debug {
    /// Diagnostic file name and CSV header (with units) of this case (CONTRACT.md), if any.
    fn diag_file(&self) -> Option<(&'static str, &'static str)>;
    /// The probe's row for the current state (first value `t_s`), matching the header.
    fn observe(&self, w: &SphWorld) -> Option<Vec<f64>>;
    /// The case's scalars for the JSON summary from the final world and the probe rows.
    fn scalars(
        &self,
        w: &SphWorld,
        rows: &[Vec<f64>],
    ) -> serde_json::Map<String, serde_json::Value>;
    /// Extra output files written at the end of a run with an output directory (name,
    /// contents); none by default.
    fn extra_files(&self, _w: &SphWorld, _rows: &[Vec<f64>]) -> Vec<(String, String)> {
        Vec::new()
    }
    /// The probe as `Any`, so that callers can read a known probe's fields.
    fn as_any(&self) -> &dyn std::any::Any;
}

/// The probes of the core cases (issue 5).
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    /// Still water in a tank: hydrostatic pressure error (scalar only).
    Hydrostatic {
        /// Still-water level, m.
        eta_m: f64,
        /// Number of particle layers.
        layers: usize,
    },
    /// Elliptic drop: semi-major axis `b = sqrt(<z^2>/<z^2>_0)` (exact for the affine flow of
    /// the drop, BRIEF eq. 22, whatever the lattice).
    EllipticDrop {
        /// Mean z^2 at t = 0, m^2.
        z2_0: f64,
    },
    /// Dam break: surge front from the back wall and residual column height at it
    /// (`front.csv`: `t_s,front_m,column_height_m`).
    DamBreak {
        /// Column side a, m.
        a_m: f64,
    },
    /// Seiche: horizontal centre of mass minus L/2, whose zero crossings give the period.
    Seiche {
        /// Basin length L, m.
        length_m: f64,
        /// Depth, m.
        depth_m: f64,
    },
}

impl CaseProbe for Probe {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        match self {
            Probe::Hydrostatic { .. } => None,
            Probe::EllipticDrop { .. } => Some(("axes.csv", "t_s,semi_major_m")),
            Probe::DamBreak { .. } => Some(("front.csv", "t_s,front_m,column_height_m")),
            Probe::Seiche { .. } => Some(("seiche.csv", "t_s,centre_offset_m")),
        }
    }

    fn observe(&self, w: &SphWorld) -> Option<Vec<f64>> {
        let f = &w.fluid;
        let n = f.len() as f64;
        match *self {
            Probe::Hydrostatic { .. } => None,
            Probe::EllipticDrop { z2_0 } => {
                let z2 = f.z.iter().map(|z| z * z).sum::<f64>() / n;
                Some(vec![w.t_s, (z2 / z2_0).sqrt()])
            }
            Probe::DamBreak { a_m } => Some(vec![
                w.t_s,
                dambreak::front_m(w, a_m),
                dambreak::column_height_m(w),
            ]),
            Probe::Seiche { length_m, .. } => {
                let xc = f.x.iter().sum::<f64>() / n;
                Some(vec![w.t_s, xc - 0.5 * length_m])
            }
        }
    }

    fn scalars(
        &self,
        w: &SphWorld,
        rows: &[Vec<f64>],
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        match *self {
            Probe::Hydrostatic { eta_m, .. } => {
                m.insert(
                    "pressure_error_max".into(),
                    hydrostatic::pressure_error(w, eta_m).into(),
                );
            }
            Probe::EllipticDrop { .. } => {
                if let Some(r) = rows.last() {
                    m.insert("semi_major_m".into(), r[1].into());
                }
            }
            Probe::DamBreak { .. } => {
                if let Some(r) = rows.last() {
                    m.insert("front_m".into(), r[1].into());
                    m.insert("column_height_m".into(), r[2].into());
                }
            }
            Probe::Seiche { length_m, depth_m } => {
                let rows2: Vec<[f64; 2]> = rows.iter().map(|r| [r[0], r[1]]).collect();
                m.insert(
                    "period_s".into(),
                    seiche::period_from_rows(&rows2)
                        .map(serde_json::Value::from)
                        .unwrap_or(serde_json::Value::Null),
                );
                m.insert(
                    "linear_period_s".into(),
                    seiche::linear_period(length_m, depth_m).into(),
                );
            }
        }
        m
    }
}

/// A built case: the world plus what to measure.
#[derive(Debug)]
pub struct Case {
    /// Case name.
    pub name: String,
    /// The overrides it was built with (`KEY=VALUE`), in order (kept in checkpoints).
    pub overrides: Vec<(String, String)>,
    /// The world.
    pub world: SphWorld,
    /// The probe.
    pub probe: Box<dyn CaseProbe>,
}

impl Case {
    /// Diagnostic file name and CSV header of this case (CONTRACT.md), if any.
    pub fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        self.probe.diag_file()
    }

    /// The probe's row for the current state (first value `t_s`).
    pub fn observe(&self) -> Option<Vec<f64>> {
        self.probe.observe(&self.world)
    }

    /// The case's scalars for the JSON summary, from its probe rows.
    pub fn scalars(&self, rows: &[Vec<f64>]) -> serde_json::Map<String, serde_json::Value> {
        self.probe.scalars(&self.world, rows)
    }
}

/// The case keys given with `--set` (those a case declares in its [`CaseSpec`]).
#[derive(Debug, Clone, Default)]
pub struct CaseKeys {
    keys: Vec<(String, String)>,
}

impl CaseKeys {
    /// The raw value of `key` (the last one given), if any.
    pub fn raw(&self, key: &str) -> Option<&str> {
        self.keys
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// A positive number, or `default` when the key is not given.
    pub fn positive(&self, key: &str, default: f64) -> Result<f64, SphError> {
        match self.raw(key) {
            None => Ok(default),
            Some(v) => v
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| {
                    SphError::invalid(key, format!("expected a positive number, got {v:?}"))
                }),
        }
    }

    /// A finite number (any sign), or `default` when the key is not given.
    pub fn number(&self, key: &str, default: f64) -> Result<f64, SphError> {
        match self.raw(key) {
            None => Ok(default),
            Some(v) => v
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| SphError::invalid(key, format!("expected a number, got {v:?}"))),
        }
    }

    /// A string value that must be given.
    pub fn required(&self, key: &str) -> Result<&str, SphError> {
        self.raw(key)
            .ok_or_else(|| SphError::invalid(key, "required for this case (--set KEY=VALUE)"))
    }
}

/// What a case builder returns: the world and its probe.
pub type Built = (SphWorld, Box<dyn CaseProbe>);

/// One built-in case: its name, its own `--set` keys, its solver defaults and its builder.
pub struct CaseSpec {
    /// Case name (CONTRACT.md).
    pub name: &'static str,
    /// The case's own keys.
    pub keys: &'static [&'static str],
    /// Solver defaults of the case (before the overrides).
    pub defaults: fn(&mut SphParams),
    /// Build the world from the parameters (overrides applied) and the case keys.
    pub build: fn(SphParams, &CaseKeys) -> Result<Built, SphError>,
}

fn boxed(r: Result<(SphWorld, Probe), SphError>) -> Result<Built, SphError> {
    r.map(|(w, p)| (w, Box::new(p) as Box<dyn CaseProbe>))
}

/// Every built-in case.
pub const CASE_TABLE: &[CaseSpec] = &[
    CaseSpec {
        name: "hydrostatic",
        keys: &["length_m", "depth_m"],
        defaults: hydrostatic::defaults,
        build: |p, k| {
            boxed(hydrostatic::build(
                p,
                k.positive("length_m", 1.0)?,
                k.positive("depth_m", 0.5)?,
            ))
        },
    },
    CaseSpec {
        name: "elliptic-drop",
        keys: &["radius_m", "a0_per_s"],
        defaults: elliptic_drop::defaults,
        build: |p, k| {
            boxed(elliptic_drop::build(
                p,
                k.positive("radius_m", 1.0)?,
                k.positive("a0_per_s", 100.0)?,
            ))
        },
    },
    CaseSpec {
        name: "dambreak",
        keys: &["width_m", "height_ratio", "tank_length_m"],
        defaults: dambreak::defaults,
        build: |p, k| {
            let a = k.positive("width_m", 0.05715)?;
            boxed(dambreak::build(
                p,
                a,
                k.positive("height_ratio", 1.0)?,
                k.positive("tank_length_m", 6.0 * a)?,
            ))
        },
    },
    CaseSpec {
        name: "seiche",
        keys: &["length_m", "depth_m", "amplitude_m"],
        defaults: seiche::defaults,
        build: |p, k| {
            boxed(seiche::build(
                p,
                k.positive("length_m", 2.0)?,
                k.positive("depth_m", 0.5)?,
                k.positive("amplitude_m", 0.02)?,
            ))
        },
    },
    solitary_tank::SPEC,
    profile_case::SPEC,
    plane_beach::SPEC,
    synolakis::SPEC,
    // issue 6, h-cnoidal
    cnoidal_tank::SPEC,
    cnoidal_channel::SPEC,
];

/// Build a built-in case with `KEY=VALUE` overrides (solver keys of
/// [`SphParams::set`] and the case's own keys). Unknown keys are an error naming the key.
pub fn build_case(name: &str, overrides: &[(String, String)]) -> Result<Case, SphError> {
    let spec = CASE_TABLE.iter().find(|c| c.name == name).ok_or_else(|| {
        SphError::invalid(
            "case",
            format!(
                "unknown or not yet built case {name:?}; built-in cases here: {}",
                case_names().join(", ")
            ),
        )
    })?;
    let mut params = SphParams::default();
    (spec.defaults)(&mut params);
    let mut keys = CaseKeys::default();
    for (k, v) in overrides {
        if spec.keys.contains(&k.as_str()) {
            keys.keys.push((k.clone(), v.clone()));
        } else if !params.set(k, v)? {
            return Err(SphError::invalid(
                k.clone(),
                format!(
                    "unknown key for case {name}; case keys: {}; solver keys: dp_m, t_end_s, kernel, integrator, boundary, viscosity, threads, alpha, nu_m2_s, density_diffusion, delta, xsph, shepard_every, mach, c0_m_s, cfl, h_over_dp, output_every_s, settling_steps, max_steps, ...",
                    spec.keys.join(", ")
                ),
            ));
        }
    }
    let (world, probe) = (spec.build)(params, &keys)?;
    Ok(Case {
        name: name.to_string(),
        overrides: overrides.to_vec(),
        world,
        probe,
    })
}

/// Solver defaults shared by the wave cases (`solitary-tank`, `cnoidal-tank`, `plane-beach`,
/// `synolakis`, `profile`), set before the case's own defaults and the user's `--set`.
///
/// - `h_over_dp = 2`: with the core default h = 1.5 dp the Wendland support ends exactly at
///   the lattice's third axial neighbours (2h = 3 dp), so the kernel sums jump as the lattice
///   strains under a wave, and the continuity equation turns the strain into a spurious
///   pressure of the order of the wave's own (its weight grows with c0^2). Measured on the
///   solitary wave H/h = 0.2 at 10 particles per depth (session 3, centroid of eta^2 against
///   third-order theory for the current height): h = 1.5 dp +6.2 % too fast, 90 % of the
///   height over 10 depths; 1.75 dp +1.0 %, 96.9 %; 2 dp +0.9 %, 96.8 %; 2.25 dp -0.1 %,
///   96.9 %. Over 30 depths 1.75 dp keeps only 88.3 % at H/h = 0.4 and 2 dp keeps 92.2 %.
///   The price is 1.8 times the pairs of 1.5 dp.
/// - no particle shifting ([`crate::sph::shifting`], `shifting = 2` turns it on; these
///   measurements are of the old div-r surface band, which pumped water up into the surface
///   layer, session 8): measured on
///   the solitary wave (10 per depth, 10 depths) it moved the celerity error from +0.5 % to
///   +1.0 % and the height kept from 96.8 % to 95.8 %; on the 1:15 beach at 20 per depth it
///   closed the voids inside the front but not the sheets that peel off its surface layers,
///   and the break point did not change (x 7.06 against 7.09 m). With the free-surface region
///   (session 8, 1:15 beach, H/h 0.3, 20 per depth, outputs every 0.04 s, 1 thread): the
///   surface folds over at x 7.60 m (2.96 s, lip 0.055 m) as it does without shifting (x
///   7.58 m, 2.96 s, lip 0.055 m), but no output sees the lip tip over the face (no open
///   cavity; also with outputs every 0.01 s: folded at 2.95-2.96 s, no cavity), so the break
///   rule falls back to the front slope: x 7.15 m, H_b/h_b 1.94 (0.01 s outputs: 6.89 m,
///   1.39), spilling, against 3.58, plunging, without shifting (the same at either
///   interval); the bed-layer ratio reaches 1.28 at some output (1.03 without), at 1.3 times
///   the CPU time. Shifting keeps the lip on the face; it stays off for the beaches.
/// - density range 0.7-1.3 rho0 before a run counts as diverged (DualSPHysics' `RhopOutMin/Max`
///   700/1300): the thin swash tongue on a beach stretches single particles below 0.8 rho0
///   (measured, session 3: one swash particle at 799 kg/m^3 stopped the default site's draft
///   run at 35 s) without anything diverging.
/// - `visco_bound_factor = 0`, a free-slip bed: the artificial viscosity (~100 times water's)
///   on wall pairs would act as a laminar boundary layer that takes ~20 % of a solitary wave's
///   height in 30 depths (Keulegan 1948).
/// - `gradient_correction = renormalised` at weight [`WAVE_GRADIENT_CORRECTION_WEIGHT`] (0.5),
///   with the option's eigenvalue floor and wall taper (session 20; `--set
///   gradient_correction=none` gives the plain scheme back, 1/1.7 of the CPU time). Where the
///   free surface cuts the kernel the plain continuity reads a divergence-free flow as
///   compressing (0.20-0.28 of the strain rate in the top rows, session 18), which lowers
///   crests as they travel. Measured under it against plain (sessions 18-19, CLI runs of the
///   verification tests' settings): cnoidal channel H/h 0.4 crest samples [0.975, 1.007]
///   against [0.945, 1.020] (the band is 5 %), H/h 0.2 [0.981, 1.012] against [0.962,
///   1.006]; solitary tank 94.2 / 97.5 % of H/h 0.4 / 0.2 kept over 30 depths against 92.6 /
///   95.5 % (both with alpha 0.01; inviscid since session 29: 96.4 / 99.2 %); Synolakis d/20
///   RMS 0.0117 / 0.0252 d at t* 15 / 20 against 0.0138 / 0.0264; the
///   1:15 train and the default site's realistic train plunge as before (lip x 5.103 against
///   5.075 m, 125.5 against 127.8 m). The pipeline's fidelity presets keep the plain
///   scheme: under this one the default study's barrel fit fails ([`crate::pipeline::fidelity`]).
pub fn wave_defaults(p: &mut SphParams) {
    p.h_over_dp = 2.0;
    p.rho_min_ratio = 0.7;
    p.rho_max_ratio = 1.3;
    p.visco_bound_factor = 0.0;
    p.gradient_correction = true;
    p.gradient_correction_weight = WAVE_GRADIENT_CORRECTION_WEIGHT;
}

/// The renormalisation weight beta of the wave cases ([`wave_defaults`]): half of Bonet and
/// Lok's correction. Chosen on the cnoidal channel at H/h 0.4 (session 18): the plain
/// scheme's free-surface continuity bias lowers the crest, the full correction raises it
/// (1.12 of the start by 4.7 s), 0.25 and 0.5 both keep the interior crests within the
/// issue's 5 % band ([0.962, 1.010] and [0.980, 1.007]), 0.75 does not ([0.949, 1.135]).
pub const WAVE_GRADIENT_CORRECTION_WEIGHT: f64 = 0.5;

/// The speed of sound for a case: `c0_m_s` when set, else `v_ref / mach`.
pub fn sound_speed(params: &SphParams, v_ref_m_s: f64) -> f64 {
    params.c0_m_s.unwrap_or(v_ref_m_s / params.mach)
}

/// Density of still water at height `z` below the level `eta` (m): `rho g (eta - z)` inverted
/// through the EOS (rho0 above the level).
pub fn hydrostatic_density(eos: &Tait, g_m_s2: f64, eta_m: f64, z_m: f64) -> f64 {
    if z_m >= eta_m {
        eos.rho0
    } else {
        eos.density(eos.rho0 * g_m_s2 * (eta_m - z_m))
    }
}

/// Fill `[x0, x1] x [z0, z1]` with fluid on a square lattice of spacing dp (particles at
/// `(i + 1/2) dp` from the corner), with density `rho(x, z)`; ids follow the set's length.
pub fn fill_rect(
    set: &mut ParticleSet,
    x0: f64,
    x1: f64,
    z0: f64,
    z1: f64,
    dp: f64,
    rho: impl Fn(f64, f64) -> f64,
) {
    let nx = ((x1 - x0) / dp + 1e-9).floor() as usize;
    let nz = ((z1 - z0) / dp + 1e-9).floor() as usize;
    for j in 0..nz {
        for i in 0..nx {
            let x = x0 + (i as f64 + 0.5) * dp;
            let z = z0 + (j as f64 + 0.5) * dp;
            let id = set.len() as u32;
            set.push_fluid(id, x, z, 0.0, 0.0, rho(x, z));
        }
    }
}

/// Set fluid velocities and densities from kinematics `(x, z) -> (u, w, p)` (m/s, m/s, Pa):
/// the density is the pressure inverted through the EOS, so the initial state carries no
/// spurious acoustic energy.
pub fn set_kinematics(set: &mut ParticleSet, eos: &Tait, f: impl Fn(f64, f64) -> (f64, f64, f64)) {
    for i in 0..set.len() {
        let (u, w, p) = f(set.x[i], set.z[i]);
        set.u[i] = u;
        set.w[i] = w;
        set.rho[i] = eos.density(p);
    }
}

/// A wall along the segment `p0 -> p1` (m) with unit normal `n` pointing into the fluid:
/// `layers` rows of particles at spacing dp, row k at `(k + 1/2) dp` behind the wall face,
/// with density `rho(x, z)` and motion `group` (0 fixed). Ids are assigned later by
/// [`finish_ids`].
#[allow(clippy::too_many_arguments)]
pub fn add_wall_line(
    set: &mut ParticleSet,
    p0: [f64; 2],
    p1: [f64; 2],
    n: [f64; 2],
    layers: usize,
    dp: f64,
    group: u32,
    rho: impl Fn(f64, f64) -> f64,
) {
    let (dx, dz) = (p1[0] - p0[0], p1[1] - p0[1]);
    let len = (dx * dx + dz * dz).sqrt();
    let count = (len / dp).round().max(1.0) as usize;
    let step = len / count as f64;
    let t = [dx / len, dz / len];
    for k in 0..layers {
        let off = (k as f64 + 0.5) * dp;
        for i in 0..count {
            let s = (i as f64 + 0.5) * step;
            let x = p0[0] + s * t[0] - off * n[0];
            let z = p0[1] + s * t[1] - off * n[1];
            set.push_boundary(
                0,
                x,
                z,
                rho(x, z),
                if k == 0 { n } else { [0.0, 0.0] },
                group,
            );
        }
    }
}

/// Number of wall layers for the wall model: enough dynamic layers to fill the support 2h
/// (ceil(2h/dp)); one row for the study's force walls.
pub fn wall_layers(params: &SphParams) -> usize {
    match params.boundary {
        BoundaryKind::Dynamic => ((2.0 * params.h_over_dp) - 1e-9).ceil().max(1.0) as usize,
        _ => 1,
    }
}

/// An open-topped rectangular tank with inner faces x = 0, x = `length`, z = 0 and walls up to
/// `wall_top` (m), with hydrostatic wall densities below the level `eta` (m).
pub fn tank(
    set: &mut ParticleSet,
    params: &SphParams,
    eos: &Tait,
    length: f64,
    wall_top: f64,
    eta: f64,
) {
    let dp = params.dp_m;
    let nl = wall_layers(params);
    let g = -params.gravity_m_s2[1];
    let rho = |_x: f64, z: f64| hydrostatic_density(eos, g, eta, z);
    let ext = nl as f64 * dp;
    add_wall_line(
        set,
        [-ext, 0.0],
        [length + ext, 0.0],
        [0.0, 1.0],
        nl,
        dp,
        0,
        rho,
    );
    add_wall_line(set, [0.0, 0.0], [0.0, wall_top], [1.0, 0.0], nl, dp, 0, rho);
    add_wall_line(
        set,
        [length, wall_top],
        [length, 0.0],
        [-1.0, 0.0],
        nl,
        dp,
        0,
        rho,
    );
}

/// Give boundary particles ids after the fluid's (fluid 0..nf, boundary nf..).
pub fn finish_ids(fluid: &ParticleSet, bound: &mut ParticleSet) {
    let nf = fluid.len() as u32;
    for (i, id) in bound.id.iter_mut().enumerate() {
        *id = nf + i as u32;
    }
}

/// The bounding box of all particles, grown by `margin` on every side and `top` above (m).
pub fn domain_around(fluid: &ParticleSet, bound: &ParticleSet, margin: f64, top: f64) -> [f64; 4] {
    let mut d = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for s in [fluid, bound] {
        for i in 0..s.len() {
            d[0] = d[0].min(s.x[i]);
            d[1] = d[1].max(s.x[i]);
            d[2] = d[2].min(s.z[i]);
            d[3] = d[3].max(s.z[i]);
        }
    }
    [
        d[0] - margin,
        d[1] + margin,
        d[2] - margin,
        d[3] + margin + top,
    ]
}
