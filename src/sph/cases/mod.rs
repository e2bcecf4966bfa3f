//! Built-in cases (BRIEF section 5; CONTRACT.md `surfbreak sph`) and the geometry helpers
//! they are built from (also the API issue 6 builds wavemakers and beaches with).

mod dambreak;
mod elliptic_drop;
mod hydrostatic;
mod seiche;

pub use dambreak::{MARTIN_MOYCE_SQUARE, front_m as dambreak_front_m};
pub use hydrostatic::pressure_error as hydrostatic_pressure_error;
pub use seiche::{
    linear_period as seiche_linear_period, period_from_rows as seiche_period_from_rows,
};

use super::params::{BoundaryKind, SphParams};
use super::{ParticleSet, SphError, SphWorld, Tait};

/// Names of the built-in cases this module builds.
pub const CASES: [&str; 4] = ["hydrostatic", "elliptic-drop", "dambreak", "seiche"];

/// What a case measures at each output.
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
    /// Dam break: surge front from the back wall.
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
    pub probe: Probe,
}

impl Case {
    /// Diagnostic file name and CSV header of this case (CONTRACT.md), if any.
    pub fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        match self.probe {
            Probe::Hydrostatic { .. } => None,
            Probe::EllipticDrop { .. } => Some(("axes.csv", "t_s,semi_major_m")),
            Probe::DamBreak { .. } => Some(("front.csv", "t_s,front_m")),
            Probe::Seiche { .. } => Some(("seiche.csv", "t_s,centre_offset_m")),
        }
    }

    /// The probe's row for the current state (`[t_s, value]`).
    pub fn observe(&self) -> Option<[f64; 2]> {
        let w = &self.world;
        let f = &w.fluid;
        let n = f.len() as f64;
        match self.probe {
            Probe::Hydrostatic { .. } => None,
            Probe::EllipticDrop { z2_0 } => {
                let z2 = f.z.iter().map(|z| z * z).sum::<f64>() / n;
                Some([w.t_s, (z2 / z2_0).sqrt()])
            }
            Probe::DamBreak { a_m } => Some([w.t_s, dambreak::front_m(w, a_m)]),
            Probe::Seiche { length_m, .. } => {
                let xc = f.x.iter().sum::<f64>() / n;
                Some([w.t_s, xc - 0.5 * length_m])
            }
        }
    }

    /// The case's scalars for the JSON summary, from its probe rows.
    pub fn scalars(&self, rows: &[[f64; 2]]) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        match self.probe {
            Probe::Hydrostatic { eta_m, .. } => {
                m.insert(
                    "pressure_error_max".into(),
                    hydrostatic::pressure_error(&self.world, eta_m).into(),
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
                }
            }
            Probe::Seiche { length_m, depth_m } => {
                m.insert(
                    "period_s".into(),
                    seiche::period_from_rows(rows)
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

/// Build a built-in case with `KEY=VALUE` overrides (solver keys of
/// [`SphParams::set`] and the case's own keys). Unknown keys are an error naming the key.
pub fn build_case(name: &str, overrides: &[(String, String)]) -> Result<Case, SphError> {
    let mut params = SphParams::default();
    let mut case_keys: Vec<(String, String)> = Vec::new();
    // solver keys after the case's defaults; case keys collected for the builder
    let known_case: &[&str] = match name {
        "hydrostatic" => &["length_m", "depth_m"],
        "elliptic-drop" => &["radius_m", "a0_per_s"],
        "dambreak" => &["width_m", "tank_length_m"],
        "seiche" => &["length_m", "depth_m", "amplitude_m"],
        _ => {
            return Err(SphError::invalid(
                "case",
                format!(
                    "unknown or not yet built case {name:?}; built-in cases here: {}",
                    CASES.join(", ")
                ),
            ));
        }
    };
    match name {
        "hydrostatic" => hydrostatic::defaults(&mut params),
        "elliptic-drop" => elliptic_drop::defaults(&mut params),
        "dambreak" => dambreak::defaults(&mut params),
        _ => seiche::defaults(&mut params),
    }
    for (k, v) in overrides {
        if known_case.contains(&k.as_str()) {
            case_keys.push((k.clone(), v.clone()));
        } else if !params.set(k, v)? {
            return Err(SphError::invalid(
                k.clone(),
                format!(
                    "unknown key for case {name}; case keys: {}; solver keys: dp_m, t_end_s, kernel, integrator, boundary, viscosity, threads, alpha, nu_m2_s, density_diffusion, delta, xsph, shepard_every, mach, c0_m_s, cfl, h_over_dp, output_every_s, settling_steps, max_steps, ...",
                    known_case.join(", ")
                ),
            ));
        }
    }
    let get = |key: &str, default: f64| -> Result<f64, SphError> {
        match case_keys.iter().rev().find(|(k, _)| k == key) {
            None => Ok(default),
            Some((_, v)) => v
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| {
                    SphError::invalid(key, format!("expected a positive number, got {v:?}"))
                }),
        }
    };
    let (world, probe) = match name {
        "hydrostatic" => hydrostatic::build(params, get("length_m", 1.0)?, get("depth_m", 0.5)?)?,
        "elliptic-drop" => {
            elliptic_drop::build(params, get("radius_m", 1.0)?, get("a0_per_s", 100.0)?)?
        }
        "dambreak" => {
            let a = get("width_m", 0.05715)?;
            dambreak::build(params, a, get("tank_length_m", 6.0 * a)?)?
        }
        _ => seiche::build(
            params,
            get("length_m", 2.0)?,
            get("depth_m", 0.5)?,
            get("amplitude_m", 0.02)?,
        )?,
    };
    Ok(Case {
        name: name.to_string(),
        overrides: overrides.to_vec(),
        world,
        probe,
    })
}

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
