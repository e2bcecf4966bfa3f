//! `solitary-tank`: a solitary wave propagating along the study's flat tank (BRIEF sections 4
//! and 6: 0.3 m deep, 14 m long), started from Grimshaw's third-order solution (surface,
//! velocities and pressure; REFERENCES.md 3.3) on particles that follow the surface
//! ([`super::surface_fill`]). Writes `crest.csv` (`t_s, crest_x_m, crest_height_m`) and reports
//! the celerity from a straight-line fit of the crest position, the height retained against
//! the distance travelled, and the third-order celerity it should match. The crest is read
//! from the water's volume ([`super::crest::volume_profile`]), not the top particles.
//!
//! `lattice = still | square` (default `still`, [`super::surface_fill::Lattice`]). Measured
//! at 10 per depth over 30 depths (session 6, 1 thread, ~1 min each), celerity error / height
//! retained: H/h 0.2 `square` +0.86 % / 0.945, `still` +0.93 % / 0.955; H/h 0.4 `square`
//! -0.06 % / 0.917, `still` +0.07 % / 0.926. (With the top-particle crest of before, `square`
//! read 0.938 and 0.922: a column laid out for still water reads the crest 3 mm low once the
//! wave stretches it, so the `still` lattice read low from the first sample, and `square`
//! only after its first depths of travel.)
//!
//! `generation = initial | piston` (default `initial`): with `piston` the tank starts still and
//! its left wall is a Goring piston ([`super::wavemaker`]) that makes the same third-order wave
//! (no ramp; the paddle starts while the target crest is still upstream, where its elevation
//! is 1e-3 of the crest's). The crest is then tracked from the time the target crest has
//! passed the paddle's final position by two depths; the rows before are not written.
//!
//! # Viscosity (inviscid by default)
//!
//! The case runs without artificial viscosity (`alpha = 0`), as the cnoidal cases do since
//! session 28 ([`super::cnoidal_tank`], "Viscosity": there the wave cases' alpha = 0.01 was
//! the train's decay); `--set viscosity=0.01` gives the old default back. Measured at 10 per
//! depth over 30 depths (session 29, CLI, 1 thread, the ignored tests' settings; about 1 min
//! each, 1.6 min with the piston), height retained and celerity against third order,
//! inviscid against alpha = 0.01: H/h 0.2 0.992, +0.63 % (0.975, +0.64 %); H/h 0.4 0.964,
//! -0.21 % (0.942, -0.24 %); with `generation = piston` H/h 0.2 0.996, +0.43 %, H/h 0.4
//! 0.971, +0.03 %. At 10 depths (the default suite's coarse check) 0.991 against 0.986.

use super::crest::{crest, line_fit, volume_profile};
use super::surface_fill::{Lattice, lattice_columns, push_columns};
use super::{Built, CaseKeys, CaseProbe, CaseSpec, domain_around, finish_ids, sound_speed, tank};
use crate::sph::world::Container;
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};
use crate::waves::{SolitaryOrder, SolitaryWave, WaveKinematics};

/// The case's registration.
pub(super) const SPEC: CaseSpec = CaseSpec {
    name: "solitary-tank",
    keys: &[
        "depth_m",
        "alpha",
        "tank_length_m",
        "crest_x_m",
        "travel_depths",
        "generation",
        "lattice",
    ],
    defaults,
    build,
};

fn defaults(p: &mut SphParams) {
    // 15 particles over the 0.3 m depth (H = 3 dp at H/h = 0.2) with h = 2 dp: over 30 depths
    // celerity +0.9 % above third order and 95.8 % of the height kept (10 per depth: +0.8 %,
    // 93.8 %; session 3, tests/sph_profile.rs); t_end_s is set from the travel in `build`
    p.dp_m = 0.02;
    p.output_every_s = 0.05;
    p.t_end_s = 0.0;
    // h = 2 dp and a free-slip bed (see `super::wave_defaults`)
    super::wave_defaults(p);
    // inviscid, as the cnoidal cases since session 28 (module docs, "Viscosity")
    p.alpha = 0.0;
}

/// Crest tracking of a solitary wave.
#[derive(Debug, Clone, PartialEq)]
pub struct SolitaryProbe {
    /// Still-water depth, m.
    pub depth_m: f64,
    /// The wave it was started with.
    pub wave_height_m: f64,
    /// Third-order celerity, m/s.
    pub celerity_theory_m_s: f64,
    /// Parabola window around the crest, m.
    pub window_m: f64,
    /// Tank inner length, m.
    pub length_m: f64,
    /// No crest rows before this time, s (the piston's wave is still forming; 0 otherwise).
    pub start_s: f64,
}

impl CaseProbe for SolitaryProbe {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        Some(("crest.csv", "t_s,crest_x_m,crest_height_m"))
    }

    fn observe(&self, w: &SphWorld) -> Option<Vec<f64>> {
        if w.t_s < self.start_s {
            return None;
        }
        // the surface from the water's volume, not the top particles: a column laid out for
        // still water reads a crest low by (dz - dp) / 2 when the wave stretches it (3 mm of
        // the 60 mm crest at 10 per depth, H/h 0.2), so the top-particle height of a wave that
        // starts on a square lattice falls by that much in its first depths of travel
        let prof = volume_profile(w, 0.0, self.length_m, w.params.dp_m, 0.0, None);
        let (x, z) = crest(&prof, self.window_m)?;
        Some(vec![w.t_s, x, z - self.depth_m])
    }

    fn scalars(
        &self,
        _w: &SphWorld,
        rows: &[Vec<f64>],
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut m = serde_json::Map::new();
        m.insert(
            "celerity_theory_m_s".into(),
            self.celerity_theory_m_s.into(),
        );
        m.insert("wave_height_m".into(), self.wave_height_m.into());
        let s = crest_summary(rows, self.depth_m);
        for (k, v) in [
            ("celerity_m_s", s.celerity_m_s),
            ("initial_height_m", s.initial_height_m),
            ("final_height_m", s.final_height_m),
            ("height_retained", s.height_retained),
            ("travel_depths", s.travel_depths),
        ] {
            m.insert(
                k.into(),
                v.filter(|x| x.is_finite())
                    .map(serde_json::Value::from)
                    .unwrap_or(serde_json::Value::Null),
            );
        }
        if let (Some(c), true) = (s.celerity_m_s, self.celerity_theory_m_s > 0.0) {
            m.insert(
                "celerity_error".into(),
                (c / self.celerity_theory_m_s - 1.0).into(),
            );
        }
        m
    }
}

/// What a crest track says about a propagating wave.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CrestSummary {
    /// Celerity from a straight-line fit of crest position against time, m/s, over the rows
    /// after the crest has moved two depths (the start-up adjustment is left out).
    pub celerity_m_s: Option<f64>,
    /// Crest height at the start (mean of the first three rows), m.
    pub initial_height_m: Option<f64>,
    /// Crest height at the end (mean of the last three rows), m.
    pub final_height_m: Option<f64>,
    /// final / initial height.
    pub height_retained: Option<f64>,
    /// Distance travelled by the crest over the depth.
    pub travel_depths: Option<f64>,
}

/// Summarise crest rows `[t_s, crest_x_m, crest_height_m]`.
pub fn crest_summary(rows: &[Vec<f64>], depth_m: f64) -> CrestSummary {
    let mut s = CrestSummary::default();
    if rows.len() < 4 {
        return s;
    }
    let x0 = rows[0][1];
    let fit: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r[1] - x0 > 2.0 * depth_m)
        .map(|r| (r[0], r[1]))
        .collect();
    s.celerity_m_s = line_fit(&fit).map(|(_, b)| b);
    let n = rows.len().min(6) / 2;
    let h0 = rows[..n].iter().map(|r| r[2]).sum::<f64>() / n as f64;
    let h1 = rows[rows.len() - n..].iter().map(|r| r[2]).sum::<f64>() / n as f64;
    s.initial_height_m = Some(h0);
    s.final_height_m = Some(h1);
    s.height_retained = Some(h1 / h0);
    s.travel_depths = Some((rows[rows.len() - 1][1] - x0) / depth_m);
    s
}

fn build(params: SphParams, k: &CaseKeys) -> Result<Built, SphError> {
    let depth = k.positive("depth_m", 0.3)?;
    let alpha = k.positive("alpha", 0.2)?;
    if alpha >= 0.78 {
        return Err(SphError::invalid(
            "alpha",
            format!("H/h = {alpha} is above McCowan's limit 0.78 for a solitary wave"),
        ));
    }
    let length = k.positive("tank_length_m", 14.0)?;
    let wave = SolitaryWave::new(alpha * depth, depth, SolitaryOrder::Third)
        .map_err(|e| SphError::invalid("alpha", e.to_string()))?;
    let half = wave.half_length_m();
    let xc = k.positive("crest_x_m", 1.2 * half)?;
    let travel = k.positive("travel_depths", 30.0)?;
    if xc + travel * depth > length {
        return Err(SphError::invalid(
            "travel_depths",
            format!("the crest would leave the {length} m tank: start {xc:.2} m + {travel} depths"),
        ));
    }
    let piston_gen = match k.raw("generation").map(str::trim) {
        None | Some("initial") => false,
        Some("piston") => true,
        Some(v) => {
            return Err(SphError::invalid(
                "generation",
                format!("expected initial or piston, got {v:?}"),
            ));
        }
    };
    // piston: the target crest reaches the paddle's start x = 0 at t = lead
    let lead = if piston_gen {
        super::wavemaker::lead_time_s(&wave, 1e-3)
    } else {
        0.0
    };
    let mut params = params;
    if params.t_end_s <= 0.0 {
        params.t_end_s =
            lead + (if piston_gen { xc } else { 0.0 } + travel * depth) / wave.celerity_m_s;
    }
    let dp = params.dp_m;
    let g = -params.gravity_m_s2[1];
    // Mach 0.1 on the long-wave speed of the crest, sqrt(g (h + H))
    let c0 = sound_speed(&params, (g * (depth + wave.height_m)).sqrt());
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let mut fluid = ParticleSet::default();
    let rho0 = eos.rho0;
    let lattice = Lattice::from_keys(k, Lattice::Still)?;
    let cols = lattice_columns(
        lattice,
        0.0,
        length,
        dp,
        |_| 0.0,
        |x| {
            if piston_gen {
                depth
            } else {
                depth + wave.eta(x - xc, 0.0)
            }
        },
        depth,
    );
    push_columns(&mut fluid, &cols, |x, z| {
        if piston_gen {
            return (0.0, 0.0, super::hydrostatic_density(&eos, g, depth, z));
        }
        let (u, w) = wave.velocity(x - xc, z - depth, 0.0);
        let p = rho0 * wave.pressure_over_density(x - xc, z - depth, 0.0);
        (u, w, eos.density(p.max(0.0)))
    });
    let mut bound = ParticleSet::default();
    tank(
        &mut bound,
        &params,
        &eos,
        length,
        depth + 2.0 * wave.height_m + 4.0 * dp,
        depth,
    );
    // wall densities hydrostatic under the local surface
    for i in 0..bound.len() {
        let eta = if piston_gen {
            depth
        } else {
            depth + wave.eta(bound.x[i] - xc, 0.0)
        };
        bound.rho[i] = super::hydrostatic_density(&eos, g, eta, bound.z[i]).max(rho0);
    }
    let mut motions: Vec<Box<dyn crate::sph::BoundaryMotion>> = Vec::new();
    let mut start_s = 0.0;
    if piston_gen {
        // the fixed left wall (x < 0 above the bed) is replaced by the piston; Goring's
        // solitary paddle only moves forward, over the bed that extends to x = 0
        let mut kept = ParticleSet::default();
        for i in 0..bound.len() {
            if !(bound.x[i] < 0.0 && bound.z[i] > 0.0) {
                kept.push_boundary(
                    0,
                    bound.x[i],
                    bound.z[i],
                    bound.rho[i],
                    [bound.nx[i], bound.nz[i]],
                    0,
                );
            }
        }
        bound = kept;
        let drive = super::wavemaker::PistonDrive {
            x_wave_m: 0.0,
            t_shift_s: -lead,
            ramp_s: 0.0,
            duration_s: params.t_end_s + 1.0,
            dt_s: 1e-3 * lead.max(0.1),
        };
        let mut piston = super::wavemaker::Piston::new(
            &wave,
            &drive,
            super::wavemaker::PistonWall {
                x_face_m: 0.0,
                bed_m: 0.0,
                top_m: depth + 2.0 * wave.height_m + 4.0 * dp,
                still_level_m: depth,
            },
        )?;
        piston.check_fits(0.0 - 1e-9, 0.5 * length)?;
        piston.add_to(&mut bound, &params, &eos, &mut motions);
        start_s = lead + (piston.face_range_m().1 + 2.0 * depth) / wave.celerity_m_s;
    }
    finish_ids(&fluid, &mut bound);
    let dom = domain_around(&fluid, &bound, 4.0 * params.h_m(), depth);
    let mut w = SphWorld::new(params, fluid, bound, dom, c0, motions)?;
    w.container = Some(Container {
        x_min: 0.0,
        x_max: length,
        z_min: 0.0,
    });
    let probe = SolitaryProbe {
        depth_m: depth,
        wave_height_m: wave.height_m,
        celerity_theory_m_s: wave.celerity_m_s,
        // the top 5 % of the crest (sech^2(0.22) = 0.953)
        window_m: 0.1 * half,
        length_m: length,
        start_s,
    };
    Ok((w, Box::new(probe)))
}
