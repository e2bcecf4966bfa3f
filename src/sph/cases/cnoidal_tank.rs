//! `cnoidal-tank`: a cnoidal train in the study's flat tank (BRIEF sections 4 and 6: 0.3 m
//! deep, 14 m long, L = 2 m, H/h = 0.2 ... 0.6).
//!
//! # The wave and its reference
//!
//! The study's trains have k h of about 0.94 and Ursell numbers of 9-27, outside the range of
//! cnoidal theory (BRIEF section 6), so the kinematics and the reference celerity are those of
//! the Fourier stream-function wave ([`StreamFunctionWave`], Rienecker and Fenton 1981) for the
//! same H, L and mean depth h, with **no net mass flux** (`MeanCurrent::MassTransport(0)`):
//! the tank is closed, so no mean flow can cross it. z in the tank is measured from the bed;
//! the mean water level is z = h.
//!
//! # Generation (`generation = initial | piston`)
//!
//! * `initial` (default): the train fills the tank at t = 0 (surface, velocities and pressure
//!   of the stream-function solution on particles that follow the surface,
//!   [`super::surface_fill`]), and the left wall is a Goring piston ([`super::wavemaker`])
//!   that continues the same train from t = 0 without a ramp (it moves with the depth-averaged
//!   velocity the train already has there), so no disturbance starts at the wall. Every crest
//!   is of permanent form from the start; only the initial adjustment of the discrete state
//!   (the first period is left out of the statistics) and the two ends are not.
//!   A relaxation zone over the first `relaxation_wavelengths` (default 1) wavelengths
//!   ([`crate::sph::RelaxationZone`], rate 5 omega at the paddle, falling as the square of the
//!   distance to 0 at the zone's end) relaxes the fluid's velocity to the stream function's:
//!   the piston alone moves the whole depth at one speed, and at k h = 0.94 the train it makes
//!   carries free waves (its crests beat every ~1.8 m) and comes out 8-9 % low at 40 particles
//!   per depth (12 % at 8 per depth, test `issue_6_relaxation_zone_makes_the_crests_the_piston_
//!   makes_too_low`); with the zone the crests it makes are as high as those that stood in the
//!   tank. `relaxation_wavelengths = 0` leaves the piston alone.
//!   The far end (`far_end`, next section) is, by default for this generation, a wall that
//!   moves with the train behind a zone that relaxes to it, so the tank is a window on an
//!   endless train.
//! * `piston`: still water and the piston with a cosine ramp over `ramp_periods` periods
//!   (default 2), without a relaxation zone unless `relaxation_wavelengths` asks for one (its
//!   target then ramps with the piston). The crests made during the ramp and the front of the train are not
//!   permanent: only crests made more than one period after the ramp count, and the run is
//!   longer (about `ramp + x_lo / c + (1 + periods) T`).
//!
//! `initial` is the default because it gives interior crests of permanent form from the
//! first period, in the 14 m tank and in the least simulated time (6 periods instead of ~10);
//! `piston` is there to verify the wavemaker the `profile` case uses.
//!
//! # The far end (`far_end = train | damping`)
//!
//! * `train` (the default for `initial`): the far wall is a second Goring piston for the same
//!   train at x = `tank_length_m` (it moves with the train's depth-averaged velocity there, so
//!   the train's mass flux leaves through it), behind a relaxation zone over the last
//!   `damping_wavelengths` (default 1.5) wavelengths that relaxes the velocity to the stream
//!   function's (rate `damping_rate` omega at the wall, default 5, falling as the square of the
//!   distance to 0 at the zone's start). The train runs to the wall untapered. What the zone
//!   corrects is only the SPH wave's departure from the theory, so the end sends back almost
//!   nothing: at 20 particles per depth the RMS change of the surface over x 6-10.5 m in the
//!   first 3.3 s against a 20 m tank is 0.18 mm (session 24), against 0.98 mm with `damping`.
//! * `damping` (the only choice for `piston`): the study's absorber, a
//!   [`crate::sph::DampingZone`] (rate `damping_rate` omega at the fixed far wall) over the last
//!   `damping_wavelengths` wavelengths. Absorbing the train is not neutral: the zone
//!   sends a disturbance back up the tank at about the group velocity, 2-3 mm at 20 per depth
//!   (RMS 0.98 mm, the figure above), which at 40 per depth makes each interior crest dip by
//!   5-7 % (session 23). Neither a gentler nor a longer zone removes it (half the rate: 1.09 mm;
//!   half the rate over 3 wavelengths: 1.06 mm), although a linear long-wave model of the zone
//!   gives reflections of 1.2 % at the default and 0.15 % at half the rate, so it is not the
//!   zone's linear reflection (a reading, not measured: the mean flow and level that
//!   absorbing the train's momentum flux sets up in the zone). With `initial_taper = damping` (the default) the initial train's
//!   elevation, dynamic pressure and fixed-frame stream function psi (so the velocity: `f u`,
//!   `f w - f' psi`, free of divergence) are weighted by a half cosine f from 1 at the start of
//!   the zone to 0 at the end wall; with `steady` by the amplitude a linear wave keeps in the
//!   zone, exp(-int r / (2 c_g) dx) rescaled to 0 at the wall (0.93 mm); with `none` the train
//!   runs to the wall and the zone, stopping the train it holds at t = 0, sends a long wave up
//!   the tank (1.41 mm; at 40 per depth each crest dips by up to 10 %, session 23).
//!
//! # The lattice (`lattice`, `pack`, `pack_surface`)
//!
//! As the channel's ([`super::cnoidal_channel`], whose module docs give what each was
//! measured to change there): `lattice = still` (default) or `square` lays the columns;
//! `pack = N` (default 0) packs them for N passes ([`super::surface_fill::Packing`]) against
//! a ghost layer above the surface (`pack_surface = ghosts`, default) or with the shifting's
//! surface band (`band`), with the bed, the paddle and the far wall held where they stand at
//! t = 0, and the initial state is then read at the packed positions (test
//! `issue_6_cnoidal_tank_packing_evens_the_lattice_and_keeps_the_walls`: at 10 per depth and
//! H/h 0.4, 1,000 passes take the 0.1 m bins' mean nearest-neighbour spacing from 0.80-0.98 dp
//! to 0.97-1.04 dp). A particle that packing would move out of the tank is an error.
//!
//! # Viscosity (inviscid by default)
//!
//! The case runs without artificial viscosity (`alpha = 0`; delta-SPH's density diffusion
//! and the renormalised gradients of [`super::wave_defaults`] keep it stable: at 20 per depth,
//! H/h 0.4, clustering 0.04 % of pairs, no droplet reset, no particle through a wall), as the
//! channel's check does. The wave cases' alpha = 0.01 (a kinematic viscosity `alpha c0 h / 8`,
//! 7.6e-4 m^2/s at 20 per depth) was the tank's decay: fitting each used crest's record with
//! a trend and one sinusoid (session 28, H/h 0.4, 1 thread), the height fell by 1.3-1.6 % per
//! second of travel at 20 per depth (h = 2.5 dp, packed) and 0.9-1.1 %/s at 40 (h = 2 dp),
//! against 0.15-0.4 %/s inviscid at 20 per depth (H/h 0.2: 0.5-0.8 %/s); the per-period means
//! end at 0.991 (H/h 0.4) and 0.985 (H/h 0.2) against 0.961 and 0.967. `--set viscosity=0.01`
//! gives the old default back. Inviscid at 30 per depth with h = 2.5 dp and `pack = 1000`
//! (the check, tests/sph_waves.rs) the interior crests stay within [0.982, 1.013]
//! (H/h 0.2) and [0.963, 1.018] (H/h 0.4) of their start; what remains is the modulation
//! below (1.4-1.8 % at H/h 0.4).
//!
//! # Which crests are used (BRIEF section 6: only interior crests are permanent)
//!
//! The far end's zone covers the last `damping_wavelengths` (default 1.5) wavelengths, from
//! `x_damp`. The interior region is
//! `[x_lo, x_hi] = [max(L, relaxation zone), x_damp - L/2]`: a wavelength away from the paddle
//! (its evanescent near field, and the vertical structure of the flow that a piston does not
//! reproduce), past the relaxation zone, and half a wavelength before the far end's zone. Every
//! crest is tracked (crests are the highest point of each run of surface columns that rises above half
//! the theoretical crest elevation and ends under the still-water level, refined by a parabola over the top 10 % of the wave
//! height); a crest's samples are used when it is in the interior region within the analysis
//! window `[t_a, t_a + periods T]` (`t_a` = T for `initial`, after the first post-ramp crest has
//! reached `x_lo` for `piston`), and the crest is used when it has at least one period of such
//! samples (and, for `piston`, was made more than a period after the ramp).
//!
//! # Outputs
//!
//! `crest.csv` (`t_s, crest_x_m, crest_height_m`, CONTRACT.md): the used crest with the longest
//! track, over its used samples; `crests.csv`: every crest at every output (`t_s, crest_id,
//! crest_x_m, crest_height_m, used`); `crest_tracks.csv`: one row per crest (`crest_id, t_first_s,
//! t_last_s, x_first_m, x_last_m, samples_used, celerity_m_s, height_start_m, height_end_m, used`;
//! the celerity and heights empty for a crest with fewer than three used samples).
//! The crest height is the crest elevation above the still-water level. JSON:
//! `celerity_m_s` (pooled straight-line fit of position against time over the used crests,
//! one intercept per crest), `celerity_theory_m_s` (stream function), `celerity_error`,
//! `crest_height_period_ratio_min/max` (each crest's mean height over each whole period of its
//! used samples over that of its first period: the decay without the sample jitter),
//! `crest_height_ratio_min/max` (every used sample's height over its crest's height at its start,
//! the mean of its first three used samples), `relaxation_zone_m` (`[paddle end, zone end]` or
//! null), `far_end` (`train` or `damping`), `crest_height_theory_m`, `crest_height_mean_m`
//! (mean over used samples), `crests_tracked`, `crests_used`, `generation`, `period_s`,
//! `wavelength_m`, `paddle_stroke_m`.
//!
//! `harmonics.csv` (`t_s, a1_m, ..., a4_m, phase2_deg, ..., phase4_deg`): the surface's
//! first four harmonics over `harmonics_window_m` (the interior cut to whole wavelengths, or
//! the channel's period) at every output, amplitudes and phases relative to the first
//! harmonic's ([`super::crest::surface_harmonics`]); JSON `harmonics_theory_m` (the stream
//! function's), `harmonic_amplitude_ratio` (`[min, max]` of each amplitude over the theory's
//! over the analysis window) and `harmonic_phase_deg` (`[min, max]` of each relative phase,
//! n = 2..4). A wave of permanent form keeps its relative phases at 0; a free harmonic
//! (released where the wave is made, or where the numerical wave is not the theory's) beats
//! with the bound one and swings the phase, by up to asin(r) for a free part r times the
//! bound one. Because the initial train is the same in every wavelength, what it releases
//! is too, and every crest of the interior sees the beat at once: in the study's tank at 30
//! per depth (H/h 0.4, session 25) the third harmonic's phase swings by +-10 degrees
//! (a part ~0.17 of it, ~0.7 mm) with a period of 1.3 s, and the crest heights dip by 2-3 %
//! together on it. Sessions 25-27 read this as the beat of a free third harmonic,
//! `(L/3) / (c - c_3)` = 1.24 s (linear speed c_3 = 1.02 m/s against c = 1.55 m/s). Session
//! 28 measured the period instead: the rotating part of the complex A_3 turns at 4.6-4.8
//! rad/s relative to the first harmonic (1.30-1.36 s; a free third harmonic: 5.0 rad/s), and
//! A_2's too at 20 per depth (4.4 rad/s, where a free second harmonic would turn at 2.1);
//! a sinusoid fitted to each crest's record has a period of 1.36-1.39 s at 20 per depth and
//! 1.27-1.41 s at 40, at or above the wave period T = 1.29 s. That is what a crest meets riding
//! a pattern of one cycle per wavelength fixed in the water, or drifting forward with the surface
//! water at ~0.1 m/s, the pattern [`super::cnoidal_channel`]'s module docs describe (its
//! period-mean level's hump, sessions 6-16), rather than a free harmonic. Its amplitude grows
//! over the run, and is larger without viscosity (3.1-4.0 % inviscid at 20 per depth, H/h 0.4,
//! against 1.5-2.0 % with alpha = 0.01; 0.8-1.2 % at 40 per depth with it).
//!
//! Session 29 measured the pattern in the frames (`docs/analysis/harmonic_pattern.py`): the
//! wave's local first harmonic, demodulated over one period at each 5 dp column of x 2-10 m,
//! varies by one cycle per wavelength, 1.0-1.1 % (0.55 mm) at 30 per depth from 3.75 s on
//! (0.3 % at t = 0, the noise floor), with the second and third harmonics varying by 5 and
//! 10-13 % of theirs; its phase moves forward at 0.15 m/s, so a crest meets it every
//! `L / (c - v)` = 1.43 s, the crests' modulation period; the period-mean level has no such
//! part (under 0.13 mm). A free wave cannot make the first harmonic's amplitude vary once
//! per wavelength; docs/verification.md has the other runs.

use super::crest::{crest, volume_profile};
use super::surface_fill::{Lattice, Packing, lattice_columns, push_columns};
use super::wavemaker::{Piston, PistonDrive, PistonWall};
use super::{
    Built, CaseKeys, CaseProbe, CaseSpec, add_wall_line, finish_ids, hydrostatic_density,
    sound_speed, wall_layers,
};
use crate::sph::boundary::BoundaryMotion;
use crate::sph::world::Container;
use crate::sph::{DampingZone, ParticleSet, RelaxationZone, SphError, SphParams, SphWorld, Tait};
use crate::waves::streamfunction::WaveLength;
use crate::waves::{MeanCurrent, StreamFunctionParams, StreamFunctionWave, WaveKinematics};

/// The case's registration.
pub(super) const SPEC: CaseSpec = CaseSpec {
    name: "cnoidal-tank",
    keys: &[
        "depth_m",
        "alpha",
        "wavelength_m",
        "tank_length_m",
        "generation",
        "periods",
        "damping_wavelengths",
        "damping_rate",
        "ramp_periods",
        "lattice",
        "initial_taper",
        "relaxation_wavelengths",
        "far_end",
        "pack",
        "pack_surface",
    ],
    defaults,
    build,
};

fn defaults(p: &mut SphParams) {
    // 20 particles over the 0.3 m depth (H = 4 dp at H/h = 0.2); see the resolution table in
    // the issue-6 report. t_end_s is set from the wave in `build` unless overridden.
    p.dp_m = 0.015;
    p.output_every_s = 0.05;
    p.t_end_s = 0.0;
    // h = 2 dp and a free-slip bed (see `super::wave_defaults`)
    super::wave_defaults(p);
    // inviscid (delta-SPH only), as the channel's check: the artificial viscosity's alpha =
    // 0.01 took 1.3-1.6 % of the crest height per second of travel at 20 per depth and
    // 0.9-1.1 %/s at 40, against 0.15-0.8 %/s without (session 28, module docs)
    p.alpha = 0.0;
}

/// How the initial train is brought to still water over the damping zone
/// (`initial_taper`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Taper {
    /// A half cosine from the zone's start to the end wall (`damping`).
    Cosine,
    /// The steady amplitude of a linear wave in the zone, exp(-int r / (2 c_g) dx)
    /// (`steady`).
    Steady,
    /// No taper (`none`).
    None,
}

/// How the train is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Generation {
    /// The train over the whole tank at t = 0, continued by the piston.
    Initial,
    /// Still water, the piston with a ramp.
    Piston,
}

/// Crest tracking of a cnoidal train (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct CnoidalProbe {
    /// Still-water depth, m.
    pub depth_m: f64,
    /// Wave height, m.
    pub wave_height_m: f64,
    /// Wavelength, m.
    pub wavelength_m: f64,
    /// Period, s.
    pub period_s: f64,
    /// Stream-function celerity, m/s.
    pub celerity_theory_m_s: f64,
    /// Stream-function crest elevation above the mean level, m.
    pub crest_theory_m: f64,
    /// Parabola half window, m.
    pub window_m: f64,
    /// Crests are searched over `[profile_x0_m, tank length]`.
    pub profile_x0_m: f64,
    /// Tank inner length, m.
    pub length_m: f64,
    /// Interior region, m.
    pub interior_m: [f64; 2],
    /// Analysis window, s.
    pub window_s: [f64; 2],
    /// Crests made before this time at the paddle are not used (piston ramp), s.
    pub made_after_s: f64,
    /// The generation.
    pub generation: Generation,
    /// Paddle stroke, m.
    pub stroke_m: f64,
    /// The channel's period along x when the domain is periodic (`cnoidal-channel`), m.
    pub period_m: Option<f64>,
    /// Where the first crest stands at t = 0 in a periodic channel, m (its `phase` L): the
    /// unwrapping window travels with it.
    pub first_crest_x_m: f64,
    /// The stream function's surface harmonics A_1..A_4 (amplitudes of cos(n k X) in eta), m.
    pub harmonics_theory_m: [f64; 4],
}

/// One tracked crest: its samples `(t_s, x_m, height_m)`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CrestTrack {
    /// Samples in time order.
    pub samples: Vec<(f64, f64, f64)>,
    /// Indices into `samples` of the used ones.
    pub used: Vec<usize>,
}

impl CrestTrack {
    /// Whether the crest is used.
    pub fn is_used(&self) -> bool {
        !self.used.is_empty()
    }
}

/// Link the crests of the probe rows (`[t, n, x1, h1, ..., xn, hn]`) into tracks: each crest
/// is matched to the nearest prediction `x_last + c (t - t_last)` of a track seen within the
/// last three outputs, within a quarter wavelength (greedy, closest pairs first); unmatched
/// crests start new tracks. A deterministic function of the rows.
pub fn link_tracks(rows: &[Vec<f64>], celerity_m_s: f64, wavelength_m: f64) -> Vec<CrestTrack> {
    let mut tracks: Vec<CrestTrack> = Vec::new();
    let mut last_seen: Vec<usize> = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        let t = r[0];
        let n = r.get(1).copied().unwrap_or(0.0) as usize;
        let crests: Vec<(f64, f64)> = (0..n)
            .filter_map(|i| Some((*r.get(2 + 2 * i)?, *r.get(3 + 2 * i)?)))
            .collect();
        let mut pairs = Vec::new();
        for (ti, tr) in tracks.iter().enumerate() {
            if k - last_seen[ti] > 3 {
                continue;
            }
            let &(tl, xl, _) = tr.samples.last().expect("tracks are never empty");
            let pred = xl + celerity_m_s * (t - tl);
            for (ci, &(x, _)) in crests.iter().enumerate() {
                let d = (x - pred).abs();
                if d < 0.25 * wavelength_m {
                    pairs.push((d, ti, ci));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut t_done = vec![false; tracks.len()];
        let mut c_done = vec![false; crests.len()];
        for (_, ti, ci) in pairs {
            if t_done[ti] || c_done[ci] {
                continue;
            }
            t_done[ti] = true;
            c_done[ci] = true;
            tracks[ti].samples.push((t, crests[ci].0, crests[ci].1));
            last_seen[ti] = k;
        }
        for (ci, &(x, h)) in crests.iter().enumerate() {
            if !c_done[ci] {
                tracks.push(CrestTrack {
                    samples: vec![(t, x, h)],
                    used: Vec::new(),
                });
                last_seen.push(k);
            }
        }
    }
    tracks
}

/// What the tracks say about the train.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainSummary {
    /// The tracks, with their used samples marked.
    pub tracks: Vec<CrestTrack>,
    /// Pooled straight-line celerity of the used crests, m/s.
    pub celerity_m_s: Option<f64>,
    /// Min and max of height / start height over the used samples.
    pub height_ratio: Option<(f64, f64)>,
    /// Min and max over the used crests of the mean height over each whole period of used
    /// samples, over the mean over the first such period (the decay without the crest's
    /// sample-to-sample jitter).
    pub period_height_ratio: Option<(f64, f64)>,
    /// Mean height over the used samples, m.
    pub height_mean_m: Option<f64>,
    /// Number of used crests.
    pub used: usize,
}

impl CnoidalProbe {
    /// Where the surface harmonics are measured: the channel's whole period, or the tank's
    /// interior cut to whole wavelengths (None under one wavelength).
    pub fn harmonics_window_m(&self) -> Option<[f64; 2]> {
        if let Some(per) = self.period_m {
            return Some([self.profile_x0_m, self.profile_x0_m + per]);
        }
        let [a, b] = self.interior_m;
        let n = ((b - a) / self.wavelength_m + 1e-9).floor();
        (a.is_finite() && n >= 1.0).then_some([a, a + n * self.wavelength_m])
    }

    /// The surface's harmonics n = 1..=4 over [`Self::harmonics_window_m`] (the volume
    /// profile on dp columns, its smoothing undone): `[A_1, phi_1 = 0, A_2, phi_2, ...]`,
    /// amplitudes in m and phases relative to the first harmonic's in degrees
    /// ([`super::crest::surface_harmonics`]).
    pub fn harmonics(&self, w: &SphWorld) -> Option<[f64; 8]> {
        let [a, b] = self.harmonics_window_m()?;
        let dp = w.params.dp_m;
        // columns of exactly (b - a) / n, so that they cover whole wavelengths
        let n = ((b - a) / dp).round().max(1.0);
        let mut prof = volume_profile(w, a, b, (b - a) / n, 0.0, self.period_m);
        // (a bin past b from round-off in the bin count)
        prof.truncate(n as usize);
        if prof.len() != n as usize {
            return None;
        }
        let h =
            super::crest::surface_harmonics(&prof, self.depth_m, self.wavelength_m, 1.5 * dp, 4);
        let mut out = [0.0; 8];
        for (j, (amp, ph)) in h.into_iter().enumerate() {
            out[2 * j] = amp;
            out[2 * j + 1] = ph.to_degrees();
        }
        Some(out)
    }

    /// The harmonics stored after the crests of a probe row, if it has them.
    fn row_harmonics(r: &[f64]) -> Option<&[f64]> {
        let n = r.get(1).copied()? as usize;
        r.get(2 + 2 * n..2 + 2 * n + 8)
    }

    /// Crests of the current surface: `(x_m, height_m)` in x order. In a periodic channel
    /// the profile is continued by half a period at each end, so a crest on the seam is seen
    /// whole; crests are reported at x in `[0, period)`.
    pub fn crests(&self, w: &SphWorld) -> Vec<(f64, f64)> {
        let dp = w.params.dp_m;
        let mut prof = volume_profile(w, self.profile_x0_m, self.length_m, dp, 0.0, self.period_m);
        if let Some(per) = self.period_m {
            let x_mid = self.profile_x0_m + 0.5 * per;
            let mut ext: Vec<(f64, f64)> = prof
                .iter()
                .filter(|p| p.0 >= x_mid)
                .map(|&(x, z)| (x - per, z))
                .collect();
            ext.extend_from_slice(&prof);
            ext.extend(
                prof.iter()
                    .filter(|p| p.0 < x_mid)
                    .map(|&(x, z)| (x + per, z)),
            );
            prof = ext;
        }
        let mut out = self.crests_of(&median3(&prof));
        if let Some(per) = self.period_m {
            let x0 = self.profile_x0_m;
            out.retain(|c| c.0 >= x0 && c.0 < x0 + per);
        }
        out
    }

    /// Crests of a surface profile `(x_m, z_m)` (module doc), after [`median3`].
    fn crests_of(&self, prof: &[(f64, f64)]) -> Vec<(f64, f64)> {
        let thr = self.depth_m + 0.5 * self.crest_theory_m;
        let mut out = Vec::new();
        let mut i = 0;
        while i < prof.len() {
            if prof[i].1 <= thr {
                i += 1;
                continue;
            }
            // a run with hysteresis: it starts above half the crest elevation and ends where
            // the surface falls under the still-water level (the troughs of the train are
            // well below it; the particle-scale jitter of ~0.1 dp cannot split a crest)
            let mut j = i + 1;
            while j < prof.len() && prof[j].1 > self.depth_m {
                j += 1;
            }
            // the parabola over the run's neighbourhood (within the window of its top)
            let top = prof[i..j]
                .iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .expect("runs are not empty")
                .0;
            let near: Vec<(f64, f64)> = prof
                .iter()
                .filter(|(x, _)| (x - top).abs() <= self.window_m)
                .copied()
                .collect();
            if let Some((x, z)) = crest(&near, self.window_m) {
                out.push((x, z - self.depth_m));
            }
            i = j;
        }
        out
    }

    /// Rows with the crests of a periodic channel unwrapped: each crest x is moved by whole
    /// periods into `[x_1 + c t - L/2, x_1 + c t - L/2 + period)` (`x_1` the first crest's
    /// start, `first_crest_x_m`), the window that travels with the train (crest k starts at
    /// `x_1 + k L` in it, so none is near its edges), so tracks stay continuous.
    fn unwrapped(&self, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let Some(per) = self.period_m else {
            return rows.to_vec();
        };
        rows.iter()
            .map(|r| {
                let mut r = r.clone();
                let lo = self.first_crest_x_m + self.celerity_theory_m_s * r[0]
                    - 0.5 * self.wavelength_m;
                let n = r.get(1).copied().unwrap_or(0.0) as usize;
                for k in 0..n {
                    if let Some(x) = r.get_mut(2 + 2 * k) {
                        *x -= per * ((*x - lo) / per).floor();
                    }
                }
                r
            })
            .collect()
    }

    /// Track, select and summarise (module doc).
    pub fn summary(&self, rows: &[Vec<f64>]) -> TrainSummary {
        let rows = &self.unwrapped(rows)[..];
        let mut tracks = link_tracks(rows, self.celerity_theory_m_s, self.wavelength_m);
        let dt_out = if rows.len() > 1 {
            (rows[rows.len() - 1][0] - rows[0][0]) / (rows.len() - 1) as f64
        } else {
            f64::INFINITY
        };
        let min_samples = (self.period_s / dt_out).ceil().max(3.0) as usize;
        let eps = 1e-9;
        for tr in tracks.iter_mut() {
            let &(t0, x0, _) = &tr.samples[0];
            let made = t0 - (x0 - self.profile_x0_m.max(0.0)) / self.celerity_theory_m_s;
            if made < self.made_after_s {
                continue;
            }
            let used: Vec<usize> = tr
                .samples
                .iter()
                .enumerate()
                .filter(|(_, s)| {
                    s.0 >= self.window_s[0] - eps
                        && s.0 <= self.window_s[1] + eps
                        && s.1 >= self.interior_m[0]
                        && s.1 <= self.interior_m[1]
                })
                .map(|(i, _)| i)
                .collect();
            if used.len() >= min_samples {
                tr.used = used;
            }
        }
        let mut s = TrainSummary::default();
        let (mut sxy, mut sxx) = (0.0, 0.0);
        let (mut rmin, mut rmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut hsum, mut hn) = (0.0, 0usize);
        let (mut pmin, mut pmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for tr in tracks.iter().filter(|t| t.is_used()) {
            s.used += 1;
            let pts: Vec<(f64, f64, f64)> = tr.used.iter().map(|&i| tr.samples[i]).collect();
            let n = pts.len() as f64;
            let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
            let mx = pts.iter().map(|p| p.1).sum::<f64>() / n;
            for p in &pts {
                sxy += (p.0 - mt) * (p.1 - mx);
                sxx += (p.0 - mt) * (p.0 - mt);
            }
            let h0 = pts[..3].iter().map(|p| p.2).sum::<f64>() / 3.0;
            // means over whole periods from the first used sample
            let t0 = pts[0].0;
            let t_last = pts[pts.len() - 1].0;
            let whole = ((t_last - t0 + 1e-9) / self.period_s).floor() as usize;
            let means: Vec<f64> = (0..whole)
                .filter_map(|k| {
                    let (a, b) = (
                        t0 + k as f64 * self.period_s,
                        t0 + (k + 1) as f64 * self.period_s,
                    );
                    let v: Vec<f64> = pts
                        .iter()
                        .filter(|p| p.0 >= a - 1e-9 && p.0 < b - 1e-9)
                        .map(|p| p.2)
                        .collect();
                    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                })
                .collect();
            if let Some(&m0) = means.first() {
                for m in &means {
                    pmin = pmin.min(m / m0);
                    pmax = pmax.max(m / m0);
                }
            }
            for p in &pts {
                rmin = rmin.min(p.2 / h0);
                rmax = rmax.max(p.2 / h0);
                hsum += p.2;
                hn += 1;
            }
        }
        if sxx > 0.0 {
            s.celerity_m_s = Some(sxy / sxx);
        }
        if hn > 0 {
            s.height_ratio = Some((rmin, rmax));
            s.height_mean_m = Some(hsum / hn as f64);
        }
        if pmin.is_finite() {
            s.period_height_ratio = Some((pmin, pmax));
        }
        s.tracks = tracks;
        s
    }
}

/// The surface profile with each bin's height replaced by the median of it and its two
/// neighbours. A bin one spacing wide sometimes holds no surface particle, only one that has
/// drifted in from a neighbouring column 1-3 spacings down (measured: 3 dp under its neighbours
/// at a crest of the periodic channel at h/dp 20); such a pit split one crest into two runs,
/// whose tracks then stole each other's samples. The median removes single-bin pits and spikes
/// and changes a smooth surface by at most its curvature over one bin (about 1e-3 of the crest
/// height for these trains).
pub fn median3(prof: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = prof.len();
    (0..n)
        .map(|k| {
            if k == 0 || k + 1 == n {
                return prof[k];
            }
            let (a, b, c) = (prof[k - 1].1, prof[k].1, prof[k + 1].1);
            (prof[k].0, a.max(b).min(a.min(b).max(c)))
        })
        .collect()
}

fn num(v: Option<f64>) -> serde_json::Value {
    v.filter(|x| x.is_finite())
        .map(serde_json::Value::from)
        .unwrap_or(serde_json::Value::Null)
}

impl CaseProbe for CnoidalProbe {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    // crest.csv is written by `extra_files` (it is derived from the tracks of all rows)
    fn diag_file(&self) -> Option<(&'static str, &'static str)> {
        None
    }

    fn observe(&self, w: &SphWorld) -> Option<Vec<f64>> {
        let c = self.crests(w);
        let mut r = Vec::with_capacity(2 + 2 * c.len());
        r.push(w.t_s);
        r.push(c.len() as f64);
        for (x, h) in c {
            r.push(x);
            r.push(h);
        }
        if let Some(hm) = self.harmonics(w) {
            r.extend_from_slice(&hm);
        }
        Some(r)
    }

    fn scalars(
        &self,
        w: &SphWorld,
        rows: &[Vec<f64>],
    ) -> serde_json::Map<String, serde_json::Value> {
        let s = self.summary(rows);
        let mut m = serde_json::Map::new();
        // the generating relaxation zone's extent along x (full rate at the first value), m
        // (its full rate at the paddle, x_end < x_start), and the far end's
        let paddle_zone = w
            .relaxation
            .iter()
            .find(|z| z.profile.x_end_m < z.profile.x_start_m);
        m.insert(
            "relaxation_zone_m".into(),
            paddle_zone.map_or(serde_json::Value::Null, |z| {
                serde_json::json!([z.profile.x_end_m, z.profile.x_start_m])
            }),
        );
        let far_train = w
            .relaxation
            .iter()
            .any(|z| z.profile.x_end_m > z.profile.x_start_m);
        m.insert(
            "far_end".into(),
            if far_train { "train" } else { "damping" }.into(),
        );
        m.insert(
            "generation".into(),
            match self.generation {
                Generation::Initial => "initial",
                Generation::Piston => "piston",
            }
            .into(),
        );
        if let Some(per) = self.period_m {
            m.insert("channel_length_m".into(), per.into());
        }
        m.insert("wave_height_m".into(), self.wave_height_m.into());
        m.insert("wavelength_m".into(), self.wavelength_m.into());
        m.insert("period_s".into(), self.period_s.into());
        m.insert("paddle_stroke_m".into(), self.stroke_m.into());
        m.insert(
            "celerity_theory_m_s".into(),
            self.celerity_theory_m_s.into(),
        );
        m.insert("celerity_m_s".into(), num(s.celerity_m_s));
        m.insert(
            "celerity_error".into(),
            num(s.celerity_m_s.map(|c| c / self.celerity_theory_m_s - 1.0)),
        );
        m.insert(
            "crest_height_ratio_min".into(),
            num(s.height_ratio.map(|r| r.0)),
        );
        m.insert(
            "crest_height_ratio_max".into(),
            num(s.height_ratio.map(|r| r.1)),
        );
        m.insert(
            "crest_height_period_ratio_min".into(),
            num(s.period_height_ratio.map(|r| r.0)),
        );
        m.insert(
            "crest_height_period_ratio_max".into(),
            num(s.period_height_ratio.map(|r| r.1)),
        );
        m.insert("crest_height_theory_m".into(), self.crest_theory_m.into());
        m.insert("crest_height_mean_m".into(), num(s.height_mean_m));
        m.insert("crests_tracked".into(), s.tracks.len().into());
        m.insert("crests_used".into(), s.used.into());
        m.insert(
            "interior_m".into(),
            serde_json::json!([self.interior_m[0], self.interior_m[1]]),
        );
        m.insert(
            "analysis_window_s".into(),
            serde_json::json!([self.window_s[0], self.window_s[1]]),
        );
        // the surface harmonics over the analysis window: each amplitude over the theory's,
        // and each relative phase (a swing is a free harmonic, `crest::surface_harmonics`)
        let mut amp = [[f64::INFINITY, f64::NEG_INFINITY]; 4];
        let mut phase = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        let mut seen = false;
        for r in rows {
            let t = r[0];
            if t < self.window_s[0] - 1e-9 || t > self.window_s[1] + 1e-9 {
                continue;
            }
            let Some(hm) = Self::row_harmonics(r) else {
                continue;
            };
            seen = true;
            for n in 0..4 {
                let q = hm[2 * n] / self.harmonics_theory_m[n];
                amp[n] = [amp[n][0].min(q), amp[n][1].max(q)];
                if n > 0 {
                    let p = hm[2 * n + 1];
                    phase[n - 1] = [phase[n - 1][0].min(p), phase[n - 1][1].max(p)];
                }
            }
        }
        m.insert(
            "harmonics_theory_m".into(),
            serde_json::json!(self.harmonics_theory_m),
        );
        m.insert(
            "harmonics_window_m".into(),
            self.harmonics_window_m()
                .map_or(serde_json::Value::Null, |x| serde_json::json!(x)),
        );
        if seen {
            m.insert("harmonic_amplitude_ratio".into(), serde_json::json!(amp));
            m.insert("harmonic_phase_deg".into(), serde_json::json!(phase));
        } else {
            m.insert("harmonic_amplitude_ratio".into(), serde_json::Value::Null);
            m.insert("harmonic_phase_deg".into(), serde_json::Value::Null);
        }
        m
    }

    fn extra_files(&self, _w: &SphWorld, rows: &[Vec<f64>]) -> Vec<(String, String)> {
        use std::fmt::Write as _;
        let s = self.summary(rows);
        let mut all = String::from("t_s,crest_id,crest_x_m,crest_height_m,used\n");
        let mut per = String::from(
            "crest_id,t_first_s,t_last_s,x_first_m,x_last_m,samples_used,celerity_m_s,height_start_m,height_end_m,used\n",
        );
        let mut long: Option<&CrestTrack> = None;
        let mut lines: Vec<(f64, usize, f64, f64, bool)> = Vec::new();
        for (id, tr) in s.tracks.iter().enumerate() {
            for (k, p) in tr.samples.iter().enumerate() {
                lines.push((p.0, id, p.1, p.2, tr.used.contains(&k)));
            }
            let (f, l) = (tr.samples[0], tr.samples[tr.samples.len() - 1]);
            let used: Vec<(f64, f64)> = tr
                .used
                .iter()
                .map(|&i| (tr.samples[i].0, tr.samples[i].1))
                .collect();
            let c = super::crest::line_fit(&used).map(|(_, b)| b);
            let hs = |v: &[usize]| v.iter().map(|&i| tr.samples[i].2).sum::<f64>() / v.len() as f64;
            let u = &tr.used;
            // a crest with fewer than three used samples has no start or end height, and one
            // without a fit no celerity: those fields are left empty (not NaN)
            let (h0, h1) = if u.len() >= 3 {
                (
                    format!("{:e}", hs(&u[..3])),
                    format!("{:e}", hs(&u[u.len() - 3..])),
                )
            } else {
                (String::new(), String::new())
            };
            let c = c
                .filter(|v| v.is_finite())
                .map_or(String::new(), |v| format!("{v:e}"));
            let _ = writeln!(
                per,
                "{id},{:e},{:e},{:e},{:e},{},{c},{h0},{h1},{}",
                f.0,
                l.0,
                f.1,
                l.1,
                u.len(),
                u8::from(tr.is_used())
            );
            if tr.is_used() && long.is_none_or(|b| tr.used.len() > b.used.len()) {
                long = Some(tr);
            }
        }
        lines.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.total_cmp(&b.2)));
        for (t, id, x, h, u) in lines {
            let _ = writeln!(all, "{t:e},{id},{x:e},{h:e},{}", u8::from(u));
        }
        let mut one = String::from("t_s,crest_x_m,crest_height_m\n");
        if let Some(tr) = long {
            for &i in &tr.used {
                let p = tr.samples[i];
                let _ = writeln!(one, "{:e},{:e},{:e}", p.0, p.1, p.2);
            }
        }
        let mut harm = String::from("t_s,a1_m,a2_m,a3_m,a4_m,phase2_deg,phase3_deg,phase4_deg\n");
        for r in rows {
            if let Some(hm) = Self::row_harmonics(r) {
                let _ = writeln!(
                    harm,
                    "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                    r[0], hm[0], hm[2], hm[4], hm[6], hm[3], hm[5], hm[7]
                );
            }
        }
        vec![
            ("crest.csv".into(), one),
            ("crests.csv".into(), all),
            ("crest_tracks.csv".into(), per),
            ("harmonics.csv".into(), harm),
        ]
    }
}

/// The surface harmonics A_1..A_4 of a stream-function wave (its surface's cosine
/// coefficients over k), m.
pub fn harmonics_theory(wave: &StreamFunctionWave) -> [f64; 4] {
    let mut a = [0.0; 4];
    for (n, an) in a.iter_mut().enumerate() {
        *an = wave.surface_cosines.get(n + 1).copied().unwrap_or(0.0) / wave.k_per_m;
    }
    a
}

/// The stream-function reference wave of the case: H = alpha h, wavelength L, mean depth h,
/// no net mass flux.
pub fn reference_wave(
    depth_m: f64,
    alpha: f64,
    wavelength_m: f64,
) -> Result<StreamFunctionWave, SphError> {
    StreamFunctionWave::solve(
        alpha * depth_m,
        depth_m,
        WaveLength::Wavelength(wavelength_m),
        MeanCurrent::MassTransport(0.0),
        &StreamFunctionParams::default(),
    )
    .map_err(|e| SphError::invalid("alpha", e.to_string()))
}

fn build(params: SphParams, k: &CaseKeys) -> Result<Built, SphError> {
    let depth = k.positive("depth_m", 0.3)?;
    let alpha = k.positive("alpha", 0.2)?;
    let wl = k.positive("wavelength_m", 2.0)?;
    let length = k.positive("tank_length_m", 14.0)?;
    let periods = k.positive("periods", 5.0)?;
    let n_damp = k.positive("damping_wavelengths", 1.5)?;
    // the damping zone's rate at the end wall in wave frequencies, r0 / omega
    let damp_omegas = k.positive("damping_rate", 5.0)?;
    let ramp_periods = k.positive("ramp_periods", 2.0)?;
    let generation = match k.raw("generation").map(str::trim) {
        None | Some("initial") => Generation::Initial,
        Some("piston") => Generation::Piston,
        Some(v) => {
            return Err(SphError::invalid(
                "generation",
                format!("expected initial or piston, got {v:?}"),
            ));
        }
    };
    // a relaxation zone over the first wavelength by default for the initial train; none
    // for `piston`, which is there to verify the bare wavemaker
    let n_relax = k.number(
        "relaxation_wavelengths",
        match generation {
            Generation::Initial => 1.0,
            Generation::Piston => 0.0,
        },
    )?;
    if !(0.0..=3.0).contains(&n_relax) {
        return Err(SphError::invalid(
            "relaxation_wavelengths",
            format!("expected 0 (no relaxation zone) to 3 wavelengths, got {n_relax}"),
        ));
    }
    // the far end: an absorbing zone and a fixed wall (`damping`), or a wall that moves with
    // the train's depth-averaged flow behind a zone that relaxes to the train (`train`)
    let train_end = match k.raw("far_end").map(str::trim) {
        None => generation == Generation::Initial,
        Some("damping") => false,
        Some("train") if generation == Generation::Initial => true,
        Some(v) => {
            return Err(SphError::invalid(
                "far_end",
                format!(
                    "expected damping, or train (with generation = initial, whose train fills the tank), got {v:?}"
                ),
            ));
        }
    };
    let taper = match k.raw("initial_taper").map(str::trim) {
        None if train_end => Taper::None,
        Some(v) if train_end && v != "none" => {
            return Err(SphError::invalid(
                "initial_taper",
                format!(
                    "far_end = train keeps the train up to the far wall: expected none, got {v:?}"
                ),
            ));
        }
        None | Some("damping") => Taper::Cosine,
        Some("steady") => Taper::Steady,
        Some("none") => Taper::None,
        Some(v) => {
            return Err(SphError::invalid(
                "initial_taper",
                format!("expected damping, steady or none, got {v:?}"),
            ));
        }
    };
    let wave = reference_wave(depth, alpha, wl)?;
    let (c, t_p) = (wave.celerity_m_s, wave.period_s);
    let x_damp = length - n_damp * wl;
    let damp_rate = damp_omegas * 2.0 * std::f64::consts::PI / t_p;
    // `steady`: the amplitude a linear wave keeps in the zone, exp(-int r / (2 c_g) dx) with
    // r = r0 s^2: I(s) = r0 l_z s^3 / (6 c_g), rescaled to reach 0 at the end wall
    let lz = length - x_damp;
    let kh = 2.0 * std::f64::consts::PI / wl * depth;
    let c_g = 0.5 * c * (1.0 + 2.0 * kh / (2.0 * kh).sinh());
    let i_end = damp_rate * lz / (6.0 * c_g);
    let e_end = (-i_end).exp();
    // the initial train's weight: 1 up to the damping zone, then to 0 at the end wall by a
    // half cosine (`initial_taper = damping`) or the steady decay (`steady`), or 1 everywhere
    // (`none`)
    let weight = |x: f64| {
        if taper == Taper::None || x <= x_damp {
            return 1.0;
        }
        let s = ((x - x_damp) / lz).min(1.0);
        match taper {
            Taper::Steady => (((-i_end * s * s * s).exp()) - e_end) / (1.0 - e_end),
            _ => 0.5 * (1.0 + (std::f64::consts::PI * s).cos()),
        }
    };
    // d weight / dx, 1/m
    let weight_slope = |x: f64| {
        if taper == Taper::None || x <= x_damp || x >= length {
            return 0.0;
        }
        let s = (x - x_damp) / lz;
        match taper {
            Taper::Steady => -3.0 * i_end * s * s / lz * (-i_end * s * s * s).exp() / (1.0 - e_end),
            _ => -0.5 * std::f64::consts::PI / lz * (std::f64::consts::PI * s).sin(),
        }
    };
    // the fixed-frame stream function at t = 0, psi = int_bed^z u dz' (m^2/s), by 8-point
    // Gauss-Legendre quadrature in z (wave coordinates: bed at -depth)
    let psi = |x: f64, zw: f64| {
        const GL: [(f64, f64); 4] = [
            (0.183_434_642_495_649_8, 0.362_683_783_378_362),
            (0.525_532_409_916_329, 0.313_706_645_877_887_3),
            (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
            (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
        ];
        let (a, b) = (-depth, zw);
        let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
        GL.iter()
            .map(|&(xi, wi)| {
                wi * (wave.velocity(x, m - r * xi, 0.0).0 + wave.velocity(x, m + r * xi, 0.0).0)
            })
            .sum::<f64>()
            * r
    };
    let interior = [wl.max(n_relax * wl), x_damp - 0.5 * wl];
    if interior[1] - interior[0] < 2.0 * wl {
        return Err(SphError::invalid(
            "tank_length_m",
            format!(
                "a {length} m tank with {n_damp} wavelengths of damping leaves an interior of {:.2} m; need at least two wavelengths ({:.2} m)",
                interior[1] - interior[0],
                2.0 * wl
            ),
        ));
    }
    let mut params = params;
    let dp = params.dp_m;
    let g = -params.gravity_m_s2[1];
    let ramp_s = match generation {
        Generation::Initial => 0.0,
        Generation::Piston => ramp_periods * t_p,
    };
    let (t_a, made_after) = match generation {
        Generation::Initial => (t_p, f64::NEG_INFINITY),
        Generation::Piston => {
            let made = ramp_s + t_p;
            (made + interior[0] / c + t_p, made)
        }
    };
    if params.t_end_s <= 0.0 {
        params.t_end_s = t_a + periods * t_p;
    }
    let t_end = params.t_end_s;
    // Mach 0.1 on the long-wave speed of the crest, sqrt(g (h + H))
    let c0 = sound_speed(&params, (g * (depth + wave.height_m)).sqrt());
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let rho0 = eos.rho0;
    // tank coordinates: bed z = 0, mean level z = depth; wave coordinates x = x_tank at t = 0
    let surface = |x: f64| match generation {
        Generation::Initial => depth + weight(x) * wave.eta(x, 0.0),
        Generation::Piston => depth,
    };
    // the initial train's pressure: hydrostatic under the (tapered) surface plus the weighted
    // dynamic part of the stream function's pressure (evaluated at or below its own surface)
    let pressure = |x: f64, z: f64| {
        let f = weight(x);
        if f == 1.0 {
            return rho0 * wave.pressure_over_density(x, z - depth, 0.0);
        }
        let hydro = rho0 * g * (surface(x) - z);
        let zw = z.min(depth + wave.eta(x, 0.0));
        let dynamic = rho0 * wave.pressure_over_density(x, zw - depth, 0.0)
            - rho0 * g * (depth + wave.eta(x, 0.0) - zw);
        hydro + f * dynamic
    };
    let mut fluid = ParticleSet::default();
    // the initial lattice (surface_fill::Lattice; default still, as the channel's)
    let lattice = Lattice::from_keys(k, Lattice::Still)?;
    let cols = lattice_columns(lattice, 0.0, length, dp, |_| 0.0, surface, depth);
    // the initial state at (x, z): (u, w, rho)
    let state = |x: f64, z: f64| match generation {
        Generation::Initial => {
            let (u, w) = wave.velocity(x, z - depth, 0.0);
            let f = weight(x);
            let slope = weight_slope(x);
            // the taper is applied to the fixed-frame stream function, f psi, so the flow
            // keeps no divergence: u f, w f - f' psi (tapering u and w alone leaves a
            // divergence f' u, which the weakly compressible fluid takes as a compression:
            // at 20 per depth a density rate 85 times the lattice's own in the zone)
            let w_extra = if slope != 0.0 {
                -slope * psi(x, z - depth)
            } else {
                0.0
            };
            (f * u, f * w + w_extra, eos.density(pressure(x, z).max(0.0)))
        }
        Generation::Piston => (0.0, 0.0, hydrostatic_density(&eos, g, depth, z)),
    };
    push_columns(&mut fluid, &cols, state);
    let top = depth + 2.0 * wave.crest_m + 4.0 * dp;
    let drive = PistonDrive {
        x_wave_m: 0.0,
        t_shift_s: 0.0,
        ramp_s,
        duration_s: t_end + t_p,
        dt_s: t_p / 400.0,
    };
    let mut piston = Piston::new(
        &wave,
        &drive,
        PistonWall {
            x_face_m: 0.0,
            bed_m: 0.0,
            top_m: top,
            still_level_m: surface(0.0),
        },
    )?;
    piston.check_fits(-wl, interior[0] - 0.25 * wl)?;
    // `far_end = train`: the far wall moves as Goring's piston for the train at x = length
    let mut far_piston = if train_end {
        let far = Piston::new(
            &wave,
            &PistonDrive {
                x_wave_m: length,
                ..drive
            },
            PistonWall {
                x_face_m: length,
                bed_m: 0.0,
                top_m: top,
                still_level_m: surface(length),
            },
        )?;
        far.check_fits(interior[1] + 0.25 * wl, length + wl)?;
        Some(far)
    } else {
        None
    };
    let nl = wall_layers(&params);
    let ext = nl as f64 * dp;
    let (px0, px1) = piston.particle_range_x_m(&params);
    // the largest x of the far wall's particles and of its face, m
    let (far_x_max, far_face_max) = match &far_piston {
        Some(f) => (f.face_range_m().1 + ext, f.face_range_m().1),
        None => (length + ext, length),
    };
    let mut bound = ParticleSet::default();
    // wall densities: for the initial train, the stream function's own pressure at the wall
    // particle (continued analytically below the bed; rho0 above the surface); hydrostatic
    // under the local surface would be ~17 % too high under an H/h = 0.4 crest (the pressure
    // under a crest is below hydrostatic), which kicks the train at t = 0
    let rho_w = |x: f64, z: f64| {
        let xc = x.clamp(0.0, length);
        match generation {
            Generation::Initial if z < surface(xc) => eos.density(pressure(xc, z).max(0.0)),
            _ => hydrostatic_density(&eos, g, surface(xc), z),
        }
    };
    // bed under the paddle's whole travel, and the fixed far wall
    let bed0 = (px0 / dp).floor() * dp - ext;
    let bed1 = ((far_x_max - length) / dp).ceil() * dp + length;
    add_wall_line(
        &mut bound,
        [bed0, 0.0],
        [bed1, 0.0],
        [0.0, 1.0],
        nl,
        dp,
        0,
        rho_w,
    );
    if far_piston.is_none() {
        add_wall_line(
            &mut bound,
            [length, top],
            [length, 0.0],
            [-1.0, 0.0],
            nl,
            dp,
            0,
            rho_w,
        );
    }
    let mut motions: Vec<Box<dyn BoundaryMotion>> = Vec::new();
    piston.add_to(&mut bound, &params, &eos, &mut motions);
    if let Some(far) = far_piston.as_mut() {
        far.add_facing(&mut bound, &params, &eos, &mut motions, -1.0);
    }
    finish_ids(&fluid, &mut bound);
    let margin = 4.0 * params.h_m();
    let dom = [
        bed0.min(px0) - margin,
        bed1.max(px1) + margin,
        -ext - margin,
        top + margin + depth,
    ];
    // particle packing (`pack`, `pack_surface`: as the channel's, module docs there), with
    // the paddle and the far wall held where they stand at t = 0; then the initial state at
    // the packed positions
    let packing = Packing::from_keys(k)?;
    if packing.passes > 0 {
        let at = packing.positions(&params, &fluid, &bound, &cols, dom, c0, None)?;
        for i in 0..fluid.len() {
            let (x, z) = at[fluid.id[i] as usize];
            if !(x > 0.0 && x < length && z > 0.0) {
                return Err(SphError::invalid(
                    "pack",
                    format!(
                        "packing moved fluid particle {} out of the tank, to ({x}, {z}) m",
                        fluid.id[i]
                    ),
                ));
            }
            let (u, ww, rho) = state(x, z);
            fluid.x[i] = x;
            fluid.z[i] = z;
            fluid.u[i] = u;
            fluid.w[i] = ww;
            fluid.rho[i] = rho;
        }
    }
    let mut w = SphWorld::new(params, fluid, bound, dom, c0, motions)?;
    w.container = Some(Container {
        x_min: piston.face_range_m().0,
        x_max: far_face_max,
        z_min: 0.0,
    });
    if !train_end {
        w.damping.push(DampingZone {
            x_start_m: x_damp,
            x_end_m: length,
            rate_per_s: damp_rate,
        });
    }
    if n_relax > 0.0 {
        w.relaxation.push(RelaxationZone {
            profile: DampingZone {
                x_start_m: n_relax * wl,
                x_end_m: 0.0,
                rate_per_s: 5.0 * 2.0 * std::f64::consts::PI / t_p,
            },
            wave: std::sync::Arc::new(wave.clone()),
            mean_level_m: depth,
            ramp_s,
        });
    }
    if train_end {
        w.relaxation.push(RelaxationZone {
            profile: DampingZone {
                x_start_m: x_damp,
                x_end_m: length,
                rate_per_s: damp_rate,
            },
            wave: std::sync::Arc::new(wave.clone()),
            mean_level_m: depth,
            ramp_s: 0.0,
        });
    }
    // parabola window: the distance from the crest where the theory's surface is 10 % of H
    // below the crest
    let mut win = dp;
    while win < 0.25 * wl && wave.crest_m - wave.eta(win, 0.0) < 0.1 * wave.height_m {
        win += 0.1 * dp;
    }
    let probe = CnoidalProbe {
        depth_m: depth,
        wave_height_m: wave.height_m,
        wavelength_m: wl,
        period_s: t_p,
        celerity_theory_m_s: c,
        crest_theory_m: wave.crest_m,
        window_m: win.max(2.0 * dp),
        profile_x0_m: piston.face_range_m().1.max(0.0),
        length_m: length,
        interior_m: interior,
        window_s: [t_a, t_a + periods * t_p],
        made_after_s: made_after,
        generation,
        stroke_m: piston.stroke_m(),
        period_m: None,
        first_crest_x_m: 0.0,
        harmonics_theory_m: harmonics_theory(&wave),
    };
    Ok((w, Box::new(probe)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_link_crests_and_select_interior_ones() {
        // a synthetic train: crests every 2 m moving at 1.7 m/s, outputs every 0.05 s, and a
        // noise-free height 0.04 m; crests enter at x = 0 and leave at 14 m
        let (c, l) = (1.7, 2.0);
        let rows: Vec<Vec<f64>> = (0..=140)
            .map(|k| {
                let t = k as f64 * 0.05;
                let mut r = vec![t, 0.0];
                let mut n = 0;
                for j in -10..10 {
                    let x = j as f64 * l + c * t;
                    if (0.1..13.9).contains(&x) {
                        r.push(x);
                        r.push(0.04 * (1.0 - 0.001 * t));
                        n += 1;
                    }
                }
                r[1] = n as f64;
                r
            })
            .collect();
        let probe = CnoidalProbe {
            depth_m: 0.3,
            wave_height_m: 0.06,
            wavelength_m: l,
            period_s: l / c,
            celerity_theory_m_s: 1.65,
            crest_theory_m: 0.04,
            window_m: 0.1,
            profile_x0_m: 0.0,
            length_m: 14.0,
            interior_m: [2.0, 10.0],
            window_s: [1.0, 7.0],
            made_after_s: f64::NEG_INFINITY,
            generation: Generation::Initial,
            stroke_m: 0.1,
            period_m: None,
            first_crest_x_m: 0.0,
            harmonics_theory_m: [0.0; 4],
        };
        let s = probe.summary(&rows);
        // every crest is one track: 7 in the tank at t = 0, plus one per period (7 s / 1.18 s)
        let expect = 7 + (7.0 * c / l) as usize;
        assert_eq!(s.tracks.len(), expect, "{}", s.tracks.len());
        assert!((s.celerity_m_s.unwrap() - c).abs() < 1e-9);
        // the height decays by 0.1 % per second: over at most 6 s of a track, <= 0.6 %
        let (lo, hi) = s.height_ratio.unwrap();
        assert!(hi <= 1.0 + 1e-3 && lo > 0.993, "{lo} {hi}");
        // per-period means of a height decaying by 0.1 %/s: the k-th period's mean is lower
        // than the first's by 0.001 k T / (1 - ...) ~ 0.1178 % per period (T = 1.1765 s)
        let (plo, phi) = s.period_height_ratio.unwrap();
        assert!((phi - 1.0).abs() < 1e-12, "{phi}");
        assert!(
            plo < 1.0 && plo > 1.0 - 6.0 * 0.001 * probe.period_s,
            "{plo}"
        );
        // used: crests with >= one period (24 samples) inside [2, 10] m within [1, 7] s
        for tr in s.tracks.iter().filter(|t| t.is_used()) {
            for &i in &tr.used {
                let (t, x, _) = tr.samples[i];
                assert!((2.0..=10.0).contains(&x) && (1.0..=7.0).contains(&t));
            }
            assert!(tr.used.len() >= 24);
        }
        assert!(s.used >= 5, "{}", s.used);
    }

    #[test]
    fn a_channel_crest_that_starts_mid_period_stays_one_track() {
        // one crest in a 2 m periodic channel, starting at x = 1 m (phase 0.5), reported
        // wrapped into [0, 2) every 0.05 s for 8 s, moving at the theory's celerity plus a
        // +-1 cm jitter (the crest finder's)
        let (l, c) = (2.0, 1.6);
        let rows: Vec<Vec<f64>> = (0..160)
            .map(|k| {
                let t = 0.05 * k as f64;
                let jitter = 0.01 * ((k % 3) as f64 - 1.0);
                vec![t, 1.0, (1.0 + c * t + jitter).rem_euclid(l), 0.03]
            })
            .collect();
        let probe = |x1: f64| CnoidalProbe {
            depth_m: 0.3,
            wave_height_m: 0.06,
            wavelength_m: l,
            period_s: l / c,
            celerity_theory_m_s: c,
            crest_theory_m: 0.03,
            window_m: 0.1,
            profile_x0_m: 0.0,
            length_m: l,
            interior_m: [f64::NEG_INFINITY, f64::INFINITY],
            window_s: [l / c, 8.0],
            made_after_s: f64::NEG_INFINITY,
            generation: Generation::Initial,
            stroke_m: 0.0,
            period_m: Some(l),
            first_crest_x_m: x1,
            harmonics_theory_m: [0.0; 4],
        };
        let s = probe(1.0).summary(&rows);
        assert_eq!(s.tracks.len(), 1, "{:?}", s.tracks.len());
        assert!((s.celerity_m_s.unwrap() - c).abs() < 1e-3);
        // with the window of a crest starting at 0 the crest rides its edge: the track splits
        let s0 = probe(0.0).summary(&rows);
        assert!(s0.tracks.len() > 1, "{}", s0.tracks.len());
    }

    #[test]
    fn reference_wave_matches_the_study_train() {
        // stream function, H/h = 0.2, L = 2 m, h = 0.3 m: kh = 0.942 and c somewhat above the
        // linear sqrt(g/k tanh kh) = 1.5966 m/s (amplitude dispersion, +1-3 % at H/h = 0.2)
        let w = reference_wave(0.3, 0.2, 2.0).unwrap();
        let k = 2.0 * std::f64::consts::PI / 2.0;
        let lin = (9.81 / k * (k * 0.3f64).tanh()).sqrt();
        assert!((lin - 1.5166).abs() < 1e-3);
        assert!(
            w.celerity_m_s > lin && w.celerity_m_s < 1.04 * lin,
            "{}",
            w.celerity_m_s
        );
        assert!((w.eta(0.0, 0.0) - w.crest_m).abs() < 1e-9);
    }
}
