//! `plane-beach`: a solitary wave running from constant depth onto a plane beach (BRIEF
//! section 5: slopes 1:7.5 to 1:30; issue 6), with the breaking point, breaker type, run-up and
//! bed-layer ratio of [`super::breaking`].
//!
//! Set-up (x shoreward, z up, still water at z = h): a vertical wall at x = 0, a flat bed
//! z = 0 to the toe, then the beach z = (x - x_toe) / cot(beta) up to `beach_top` over still
//! water, closed by a vertical wall. The bed and walls are dynamic boundary particles
//! ([`super::add_wall_line`] with normals into the water, [`super::wall_layers`] layers). The
//! wave is Grimshaw's third-order solitary wave of H = alpha h (REFERENCES.md 3.3; surface,
//! velocities and pressure from [`crate::waves::SolitaryWave`]) on particles that follow the
//! surface ([`super::surface_fill`]; `lattice = still`, the default, gives every column the
//! still-water count spread over its depth, `square` counts from its own depth: at h/dp 20
//! `still` plunges with an open lip at 2.96 s over 0.029 m of water, as `square` does only at
//! h/dp 32, 2.98 s, 0.025 m; `square` at 20 never shows an open lip), its crest `1.2 L` from the back wall and `L` from the toe
//! (L the H/20 half length, the NTHMP convention, so the wave starts on the flat with 5 % of
//! its height at the toe). The beach rises to `min(R_nb, 1.5 R_b)` over still water, with
//! `R_nb = 2.831 sqrt(cot beta) alpha^(5/4) h` the non-breaking run-up law and
//! `R_b = 1.109 alpha^0.582 h` the breaking-wave fit of Synolakis' 1:19.85 data (REFERENCES.md
//! section 6): the domain is cropped to what the wave needs plus its run-up. The bed is
//! free-slip (`visco_bound_factor = 0`, as in `solitary-tank`), its wall pressure by continuity
//! (the dynamic boundary). The `synolakis` case runs its swash on walls with the pressure
//! extrapolated from the fluid and smooth-bed friction, which its run-up needs (the swash
//! hovers 1.7 dp over continuity walls, out of the friction's reach; `super::synolakis`
//! docs). Here that bed changes the break (session 9, 1:15, H/h 0.3, h/dp 20, outputs every
//! 0.02 s, 1 thread): `wall_pressure = extrapolated` with or without `bed_friction_cf = 0.003`
//! gives no open lip over water; the break is the front passing 45 degrees at 2.62 s, x 7.00 m,
//! H_b/h_b 1.47-1.49, spilling, where the continuity walls plunge with an open lip at 2.96 s,
//! x 7.58 m (3.58). The lip forms within two spacings of the bed (0.029 m of water at
//! dp 0.015 m), where the bed's treatment is not resolved. From h/dp 30 it no longer matters
//! (extrapolated rows: sessions 9-10, frictionless, outputs every 0.02 s, 1 thread at h/dp 20
//! and 30, 2 threads at 40; continuity rows: sessions 6-8, see the ignored
//! `issue_6_plane_beach_1_15_plunges_at_the_breaker_index`; open lip = the first output with
//! the tip over the face, "vertical" = the first output with front slope > 3):
//!
//! | walls | h/dp | particles | open lip: t, x, h_b, H_b/h_b | front vertical: t, x, H_b/h_b | CPU |
//! |---|---|---|---|---|---|
//! | continuity | 20 | | 2.96 s, 7.58 m, 0.029 m, 3.58 | | 371 s |
//! | continuity | 25 | 12,854 | 3.02 s, 7.66 m, 0.023 m, 4.26 | (max slope 2.89 at 3.00 s) | 1,084 s |
//! | continuity | 32 | 21,062 | 3.00 s, 7.67 m, 0.023 m, 4.58 | | 1,353 s |
//! | extrapolated | 20 | | none (spilling: 45 degrees at 2.62 s, 7.00 m, 1.47) | | |
//! | extrapolated | 30 | 18,511 | 3.02 s, 7.68 m, 0.023 m, 4.41 | 2.92 s, 7.52 m, 3.48 | 2,031 s |
//! | extrapolated | 40 | 32,910 | 2.98 s, 7.60 m, 0.028 m, 3.87 | 2.86 s, 7.42 m, 2.95 | stopped at 4.4 s, after the break |
//!
//! The lip opens within 7.58-7.68 m (0.023-0.029 m of still water) on either bed at every
//! resolution that opens it. On the default continuity walls (h/dp 25: session 12, outputs every
//! 0.02 s, 1 thread) it moves 0.08 m shoreward from h/dp 20 to 25 and 0.01 m from 25 to 32
//! (7.58, 7.66, 7.67 m; depth 0.029, 0.023, 0.023 m; H_b 0.104, 0.099, 0.105 m): converged to
//! about 0.01 m, a spacing; the extrapolated bed moves it 0.08 m offshore from h/dp 30 to 40,
//! so it is converged to about 0.1 m (8 spacings at h/dp 30; 1.4 % of the crest's 5.7 m of
//! travel) and 0.005 m of break depth, which is what H_b/h_b's spread reflects. The front turns
//! vertical over 2.95-3.5 times its depth, the solitary-wave index on 1:15 (SPM 1984 via CEM:
//! 3.07; Grilli et al. 1997, recalled: 2.76). The continuity walls stay the default here,
//! the cheaper treatment that opens the lip at h/dp 20. (On the `profile` case's default
//! site the two beds break alike, but the extrapolated bed's run failed later in the swash:
//! `profile_case` docs.)
//!
//! Defaults: h = 0.3 m (the study's tank), alpha = 0.3, cot beta = 15 (the issue's
//! verification beach), dp = h / 15, outputs every 0.04 s (about 3 spacings of crest travel);
//! the run lasts the crest's travel to the still shoreline at the offshore celerity times 1.3
//! (the wave slows as it shoals) plus 10 sqrt(h / g) for the run-up.
//!
//! **A train: `wave = cnoidal`** (session 17). The breaker index the issue asks of this beach
//! (0.7-1.3) is that of periodic waves (BRIEF eq. 5-7: McCowan's 0.78, and `1.1 xi_b^(1/6)`,
//! `1.2 xi_b^0.27` with the Iribarren number of the wave height and the deep-water
//! wavelength), which a solitary wave, with no trough and no L0, does not have: on 1:15 it
//! breaks at ~3 times its depth (above). `wave = cnoidal` runs a stream-function train of H =
//! alpha h at the toe and period `period_s` (default 2.5 s: the study's realistic train, 13.3 s
//! at 8.5 m, at Froude scale in the 0.3 m tank) onto the same beach with the `profile` case's
//! set-up (`build_train_beach`: Goring's piston half a wavelength before the toe, crest 2
//! analysed, dp = H / `particles_per_height`, default 10, outputs every T/40 unless given),
//! and reports the breaker index crest to trough (`break_index`; zero-downcrossing, the
//! crest and the trough behind it) beside eq. 6a and 6b for the simulated H_b. Measured
//! (the 8 and 10 rows' H_b re-read from their break frames with the trough's running median,
//! which came after those runs: without it a column reading a spacing low gave 0.114 m)
//! (CLI, 1 thread, outputs every 0.025 s; xi_0 = 0.69, plunging by BRIEF's bands; the break is
//! the first output with an open lip over the analysed crest):
//!
//! | per height | particles | open lip: t, x | h_b | H_b | H_b/h_b | eq. 6a, 6b | bed layer | CPU |
//! |---|---|---|---|---|---|---|---|---|
//! | 8 | 10,456 | 8.08 s, 5.157 m | 0.100 m | 0.107 m | 1.07 | 1.02, 1.06 | 0.98 | 561 s |
//! | 10 | 16,338 | 8.03 s, 5.075 m | 0.106 m | 0.109 m | 1.03 | 1.02, 1.06 | 0.96 | 1,050 s |
//! | 12 | 23,528 | 8.03 s, 5.098 m | 0.104 m | 0.111 m | 1.06 | 1.02, 1.06 | 0.92 | 1,917 s |
//!
//! The lip opens at the same output from 10 per height on (the crest moves ~0.04 m between
//! outputs), 0.08 m and then 0.02 m apart, and the index stays within 1.03-1.07, within 3 %
//! of eq. 6b and 1-5 % over 6a: converged to an output's travel
//! (tests/sph_beaches.rs, `issue_6_plane_beach_train_resolution_study_converges`).
//!
//! The lip encloses air within 0.2 s (frames at 8.13 and 8.25 s: a jet thrown 0.2 m ahead of
//! the face, touching down on the trough ahead).

use super::breaking::{BREAKING_HEADER, BreakerReference, BreakingTracker};
use super::profile_case::{ProfileLine, TrainInputs, build_train};
use super::surface_fill::{Lattice, lattice_columns, push_columns};
use super::{
    Built, CaseKeys, CaseProbe, CaseSpec, add_wall_line, domain_around, finish_ids,
    hydrostatic_density, sound_speed, wall_layers,
};
use crate::sph::world::Container;
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};
use crate::surface::SurfaceParams;
use crate::waves::{SolitaryOrder, SolitaryWave, WaveKinematics};

/// The case's registration.
pub(super) const SPEC: CaseSpec = CaseSpec {
    name: "plane-beach",
    keys: &[
        "depth_m",
        "alpha",
        "slope",
        "toe_distance_m",
        "lattice",
        "wave",
        "period_s",
        "particles_per_height",
        "crest",
    ],
    defaults: plane_defaults,
    build,
};

/// The case's own defaults: the beach cases' solver, with the spacing and output interval
/// left to the wave (`build`: 0.02 m and 0.04 s for the solitary wave, the train's own for
/// `wave = cnoidal`).
fn plane_defaults(p: &mut SphParams) {
    defaults(p);
    p.dp_m = 0.0;
    p.output_every_s = 0.0;
}

/// Solver defaults of the beach cases.
pub(super) fn defaults(p: &mut SphParams) {
    p.dp_m = 0.02;
    p.output_every_s = 0.04;
    p.t_end_s = 0.0;
    // h = 2 dp and a free-slip bed (see `super::wave_defaults`)
    super::wave_defaults(p);
}

/// A beach set-up: still depth, slope, wave, and where things are along x (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct BeachLayout {
    /// Still-water depth offshore, m.
    pub depth_m: f64,
    /// cot(beta).
    pub cot: f64,
    /// H/h.
    pub alpha: f64,
    /// Initial crest x, m.
    pub crest_x_m: f64,
    /// Toe of the beach, m.
    pub toe_x_m: f64,
    /// Beach top over still water, m.
    pub top_above_m: f64,
    /// The initial lattice under the wave.
    pub lattice: Lattice,
}

impl BeachLayout {
    /// The still shoreline x, m.
    pub fn shore_x_m(&self) -> f64 {
        self.toe_x_m + self.depth_m * self.cot
    }
    /// The end of the beach (its top), m.
    pub fn end_x_m(&self) -> f64 {
        self.shore_x_m() + self.top_above_m * self.cot
    }
    /// The bed at x, m.
    pub fn bed(&self, x: f64) -> f64 {
        ((x - self.toe_x_m) / self.cot).clamp(0.0, self.depth_m + self.top_above_m)
    }
}

/// Beach top over still water for a wave alpha on slope 1:cot (module docs), m.
pub(super) fn beach_top_m(depth_m: f64, alpha: f64, cot: f64) -> f64 {
    let nb = 2.831 * cot.sqrt() * alpha.powf(1.25);
    let b = 1.5 * 1.109 * alpha.powf(0.582);
    nb.min(b) * depth_m
}

/// Build a beach world with a solitary wave, and its breaking tracker.
pub(super) fn build_beach(
    params: SphParams,
    lay: &BeachLayout,
    wave: &SolitaryWave,
) -> Result<(SphWorld, BreakingTracker), SphError> {
    let dp = params.dp_m;
    let h = lay.depth_m;
    let g = -params.gravity_m_s2[1];
    let c0 = sound_speed(&params, (g * (h + wave.height_m)).sqrt());
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let rho0 = eos.rho0;
    let xc = lay.crest_x_m;
    let mut fluid = ParticleSet::default();
    let cols = lattice_columns(
        lay.lattice,
        0.0,
        lay.shore_x_m(),
        dp,
        |x| lay.bed(x),
        |x| h + wave.eta(x - xc, 0.0),
        h,
    );
    push_columns(&mut fluid, &cols, |x, z| {
        let (u, w) = wave.velocity(x - xc, z - h, 0.0);
        let p = rho0 * wave.pressure_over_density(x - xc, z - h, 0.0);
        (u, w, eos.density(p.max(0.0)))
    });
    if fluid.is_empty() {
        return Err(SphError::invalid(
            "dp_m",
            "no fluid particle fits the depth",
        ));
    }
    let mut bound = ParticleSet::default();
    let nl = wall_layers(&params);
    let ext = nl as f64 * dp;
    let ztop = h + lay.top_above_m;
    let wall_top = h + 2.0 * wave.height_m + 4.0 * dp;
    let rho = |_x: f64, _z: f64| rho0;
    add_wall_line(
        &mut bound,
        [-ext, 0.0],
        [lay.toe_x_m, 0.0],
        [0.0, 1.0],
        nl,
        dp,
        0,
        rho,
    );
    let s = 1.0 / lay.cot;
    let nn = (1.0 + s * s).sqrt();
    add_wall_line(
        &mut bound,
        [lay.toe_x_m, 0.0],
        [lay.end_x_m(), ztop],
        [-s / nn, 1.0 / nn],
        nl,
        dp,
        0,
        rho,
    );
    add_wall_line(
        &mut bound,
        [0.0, 0.0],
        [0.0, wall_top],
        [1.0, 0.0],
        nl,
        dp,
        0,
        rho,
    );
    add_wall_line(
        &mut bound,
        [lay.end_x_m(), ztop + wall_top],
        [lay.end_x_m(), ztop],
        [-1.0, 0.0],
        nl,
        dp,
        0,
        rho,
    );
    // wall densities hydrostatic under the local surface
    for i in 0..bound.len() {
        let eta = h + wave.eta(bound.x[i] - xc, 0.0);
        bound.rho[i] = hydrostatic_density(&eos, g, eta, bound.z[i]).max(rho0);
    }
    finish_ids(&fluid, &mut bound);
    let dom = domain_around(&fluid, &bound, 4.0 * params.h_m(), h + wave.height_m);
    let mut w = SphWorld::new(params, fluid, bound, dom, c0, Vec::new())?;
    w.container = Some(Container {
        x_min: 0.0,
        x_max: lay.end_x_m(),
        z_min: 0.0,
    });
    let tracker = BreakingTracker {
        still_level_m: h,
        bed: vec![(0.0, 0.0), (lay.toe_x_m, 0.0), (lay.end_x_m(), ztop)],
        crest_range_m: (0.0, lay.end_x_m()),
        crest_window_m: 4.0 * dp,
        surface_back_m: 2.0 * h,
        surface_ahead_m: f64::INFINITY,
        shore_start_x_m: lay.toe_x_m,
        bed_layer_half_width_m: dp,
        surface: SurfaceParams::default(),
        reference: Some(BreakerReference {
            slope: s,
            wave_height_m: wave.height_m,
            depth_m: h,
            period_s: 2.0 * wave.half_length_m() / wave.celerity_m_s,
        }),
        crest_path: None,
    };
    Ok((w, tracker))
}

/// The default run time of a beach case (module docs), s.
pub(super) fn beach_t_end(lay: &BeachLayout, wave: &SolitaryWave, g: f64) -> f64 {
    1.3 * (lay.shore_x_m() - lay.crest_x_m) / wave.celerity_m_s + 10.0 * (lay.depth_m / g).sqrt()
}

/// What a beach case measures: breaking rows in `crest.csv` and the breaking scalars.
#[derive(Debug, Clone, PartialEq)]
pub struct BeachProbe {
    /// The breaking detection.
    pub tracker: BreakingTracker,
    /// Offshore depth, m.
    pub depth_m: f64,
    /// Initial wave height, m.
    pub wave_height_m: f64,
    /// cot(beta).
    pub cot_beta: f64,
    /// Toe x, m.
    pub toe_x_m: f64,
    /// Still shoreline x, m.
    pub shore_x_m: f64,
}

impl BeachProbe {
    fn base_scalars(&self, rows: &[Vec<f64>]) -> serde_json::Map<String, serde_json::Value> {
        let mut m = self.tracker.scalars(rows);
        m.insert("depth_m".into(), self.depth_m.into());
        m.insert("wave_height_m".into(), self.wave_height_m.into());
        m.insert("slope".into(), self.cot_beta.into());
        m.insert("toe_x_m".into(), self.toe_x_m.into());
        m.insert("shoreline_x_m".into(), self.shore_x_m.into());
        m
    }
}

impl CaseProbe for BeachProbe {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        Some(("crest.csv", BREAKING_HEADER))
    }

    fn observe(&self, w: &SphWorld) -> Option<Vec<f64>> {
        Some(self.tracker.row(w))
    }

    fn scalars(
        &self,
        _w: &SphWorld,
        rows: &[Vec<f64>],
    ) -> serde_json::Map<String, serde_json::Value> {
        self.base_scalars(rows)
    }
}

fn build(params: SphParams, k: &CaseKeys) -> Result<Built, SphError> {
    let depth = k.positive("depth_m", 0.3)?;
    let alpha = k.positive("alpha", 0.3)?;
    let cot = k.positive("slope", 15.0)?;
    if alpha >= 0.78 {
        return Err(SphError::invalid(
            "alpha",
            format!("H/h = {alpha} is above McCowan's limit 0.78 for a solitary wave"),
        ));
    }
    if !(2.0..=200.0).contains(&cot) {
        return Err(SphError::invalid(
            "slope",
            format!("expected cot(beta) between 2 and 200 (BRIEF: 7.5 to 30), got {cot}"),
        ));
    }
    match k.raw("wave").map(str::trim).unwrap_or("solitary") {
        "solitary" => {}
        "cnoidal" => return build_train_beach(params, k, depth, alpha, cot),
        other => {
            return Err(SphError::invalid(
                "wave",
                format!("expected solitary or cnoidal, got {other:?}"),
            ));
        }
    }
    for key in ["period_s", "particles_per_height", "crest"] {
        if k.raw(key).is_some() {
            return Err(SphError::invalid(
                key,
                "applies to a train (wave = cnoidal), not to the solitary wave",
            ));
        }
    }
    let mut params = params;
    if params.dp_m <= 0.0 {
        params.dp_m = 0.02;
    }
    if params.output_every_s <= 0.0 {
        params.output_every_s = 0.04;
    }
    let wave = SolitaryWave::new(alpha * depth, depth, SolitaryOrder::Third)
        .map_err(|e| SphError::invalid("alpha", e.to_string()))?;
    let half = wave.half_length_m();
    let toe_distance = k.positive("toe_distance_m", half)?;
    let lay = BeachLayout {
        depth_m: depth,
        cot,
        alpha,
        crest_x_m: 1.2 * half,
        toe_x_m: 1.2 * half + toe_distance,
        top_above_m: beach_top_m(depth, alpha, cot),
        lattice: Lattice::from_keys(k, Lattice::Still)?,
    };
    let g = -params.gravity_m_s2[1];
    if params.t_end_s <= 0.0 {
        params.t_end_s = beach_t_end(&lay, &wave, g);
    }
    let (w, tracker) = build_beach(params, &lay, &wave)?;
    let probe = BeachProbe {
        tracker,
        depth_m: depth,
        wave_height_m: wave.height_m,
        cot_beta: cot,
        toe_x_m: lay.toe_x_m,
        shore_x_m: lay.shore_x_m(),
    };
    Ok((w, Box::new(probe)))
}

/// `wave = cnoidal`: a periodic train of H = alpha h at the toe, period `period_s` (default
/// 2.5 s, the study's realistic train, T = 13.3 s at 8.5 m, at Froude scale in the 0.3 m
/// tank: 13.3 sqrt(0.3 / 8.5) = 2.50 s), run onto the beach by the `profile` case's set-up
/// ([`super::profile_case::build_train`]: a flat half wavelength at the toe's depth with
/// Goring's piston at its seaward end, crest `crest` (default 2, the first interior one)
/// analysed, `dp = H / particles_per_height`, default 10, unless `dp_m` is given), on a
/// bed that is the plane beach from the toe up. The breaker index of a train is H_b / h_b
/// with H_b crest to trough (BRIEF eq. 5-6; the profile probe's `break_index`).
fn build_train_beach(
    params: SphParams,
    k: &CaseKeys,
    depth: f64,
    alpha: f64,
    cot: f64,
) -> Result<Built, SphError> {
    for key in ["toe_distance_m", "lattice"] {
        if k.raw(key).is_some() {
            return Err(SphError::invalid(
                key,
                "applies to the solitary wave; a train (wave = cnoidal) starts on its \
                 piston half a wavelength before the toe",
            ));
        }
    }
    // the beach from the toe to well above the train's run-up (the set-up crops it at 1.5
    // times the height over still water)
    let top = depth + 3.0 * alpha * depth;
    let prof = ProfileLine {
        s_m: vec![0.0, (depth + top) * cot],
        depth_m: vec![depth, -top],
    };
    let train = TrainInputs {
        height_m: alpha * depth,
        period_s: k.positive("period_s", 2.5)?,
        seaward_depth_m: depth,
        particles_per_height: k.positive("particles_per_height", 10.0)?,
        start_ratio: None,
        crest: k.positive("crest", 2.0)?.round().max(1.0) as u32,
        runup_rise_m: None,
    };
    build_train(params, &prof, &format!("plane beach 1:{cot}"), &train)
}
