//! `cnoidal-channel`: the cnoidal train of [`super::cnoidal_tank`] in a channel periodic in x,
//! `wavelengths` wavelengths long, over a flat bed: no paddle, no absorbing zone, no ends.
//!
//! It checks what the tank checks (issue 6: celerity within 2 % of the stream-function
//! celerity, interior crest heights within 5 % over 5 periods) for the propagation alone: in
//! the tank every crest is within a few wavelengths of the paddle's near field or of the
//! damping zone's partial reflection, and the tank holds 7 wavelengths of water, so a
//! resolution study there costs ~3.5 times the particles of a two-wavelength channel. Here
//! every crest is interior by construction (BRIEF section 6: in a periodic domain the train
//! has no front or back), so the tank's choice of used crests reduces to the analysis window.
//!
//! Set-up (`phase`: the first crest at `phase L`, default 0): the stream-function wave ([`super::cnoidal_tank::reference_wave`], H = alpha h,
//! wavelength L, mean depth h, no net mass flux, which is also the mean flow a closed
//! periodic channel keeps) fills `[0, n L)` at t = 0 on particles that follow the surface
//! ([`super::surface_fill`]), with its velocities and pressure; `lattice = still` (default)
//! gives every column the still-water count `round(h / dp)` spread over its depth (the still
//! lattice displaced by the wave, [`super::surface_fill::columns_counted`]), `lattice =
//! square` counts from each column's own depth (square at t = 0; sessions 4 and 5), `lattice
//! = streamline` lays the steady wave's material lattice ([`super::streamline_lattice`]; needs
//! `pack = 0`; session 16, below). Measured
//! at 40 per depth, H/h 0.2, inviscid (session 6): the crest-height pattern fixed in x that
//! `square` leaves (+-2.5-3 % after the decay is removed, one cycle per wavelength, moving with
//! `phase`) falls to +-1.5-1.9 %, the per-period decay from -3.5 % to -3.0 % over 5 periods,
//! the samples' range from [0.929, 1.016] to [0.938, 1.006]; the bed is
//! [`super::wall_layers`] rows of dynamic boundary particles at the spacing `n L / round(n L /
//! dp)` (so that the lattice is periodic), with the stream function's pressure continued
//! below the bed. The cell list wraps in x ([`crate::sph::SphWorld::with_periodic_x`]).
//! Inviscid by default since session 28, as the tank ([`super::cnoidal_tank`], "Viscosity");
//! measurements below that do not say inviscid were made with the old alpha = 0.01.
//!
//! `pack = N` (default 0): before the run, N passes of particle packing
//! ([`SphWorld::pack`]: the shifting displacement alone) against a ghost layer that continues
//! every column above the surface ([`super::surface_fill::ghost_layer`], 2h deep, in a world of
//! its own), then the theory's velocities and pressure are re-read at the packed positions.
//! Without the ghosts (sessions 7-8: surface particles moving only along the surface) the
//! kernel's truncation at the surface packed the rows below it into it: nearest-neighbour
//! spacing 0.84 dp 0.5-1.5 dp below the surface at 20 per depth, 0.79 dp 1.5-2.5 dp below it at
//! 40 per depth with h = 2.5 dp, against 1.01 and 0.98 dp in the interior; with them 1.01-1.02
//! and 0.97-0.99 dp at every depth. `pack_surface = band` packs the old way (no ghosts, the
//! shifting's own-`div r` band at the surface). On the waves (H/h 0.4, inviscid, session 8):
//! at 40 per depth with h = 2.5 dp the two are the same (decay -0.44 against -0.43 %/s,
//! samples [0.940, 1.007] against [0.946, 1.016], pattern 1.3 against 1.2 %); at 20 per depth
//! the band's lattice does better (decay -1.35 against -1.66 %/s, sample jitter 0.8 against
//! 1.8 %, samples [0.903, 1.013] against [0.855, 1.003]; the ghosts' square columns may lock
//! the top rows into a lattice they leave when released: mirror ghosts moving with the
//! particles would not).
//! The laid lattice is anisotropic where the wave stretches it (nearest-neighbour spacing
//! 0.84 dp under the crest and 0.86 dp under the trough on the still lattice at H/h 0.4);
//! 1,000 passes make it 0.99-1.03 dp in every 0.1 m with the top particles in place to 1 mm.
//! Measured with the band at 20 per depth, H/h 0.4, inviscid (session 7): the crest's sample-to-sample
//! jitter falls from 2.6 % to 0.8 % of the height and the height's decay from 1.68 % to
//! 1.35 % per second; the crest-height pattern fixed in x stays. At 40 per depth with h =
//! 2.5 dp (the settings of the check in tests/sph_waves.rs): H/h 0.2 samples [0.963,
//! 1.005] (passes the 5 % band), H/h 0.4 [0.946, 1.016] (0.4 % short).
//!
//! That pattern (one cycle per wavelength, moving with `phase`: checked at H/h 0.4 with phase
//! 0, 0.25 and 0.5, session 7) is the wave riding a vortical flow the discrete scheme sets up
//! near the surface in the first period (bin-mean vorticity +-0.4-0.6 1/s in the top 0.06 m
//! by t = 0.4 s at 40 per depth, positive where the crest is high) and keeps fixed in the
//! material. Tested at 20 per depth, H/h 0.4, and none removes it (pattern rms over eight
//! 0.25 m bins, after the decay is taken out): the lattice (`pack`: 1.1 %, shifting + pack
//! 3.0 %), the initial transient (velocities held on the theory for 0.3 s: 2.2 %; relaxed onto
//! it with a weight falling over 3 periods: 2.1 % afterwards), the walls' continuity memory
//! (`wall_pressure = extrapolated`: the bed's period-mean pressure pattern of +-150 Pa goes,
//! the crest pattern does not, 2.9 % with shifting), the fluid's continuity memory (Shepard
//! every 20 steps: 2.5 % with shifting; 0.8 % without, session 8), the compressibility (Mach
//! 0.05, session 6; at 20 per depth 1.0 %, session 8), the time step and integrator (CFL 0.1:
//! 0.7 %; predictor-corrector: 0.7 %; session 8). Particle
//! shifting with the old surface band (`shifting_surface = div-r`) enlarged it (0.8 % without,
//! 2.7 % with `shifting = 2`) and seemed to lower the decay: it was pumping the rows below the
//! surface up into it (session 8, [`crate::sph::shifting`]); with the free-surface region (the
//! default now) the run is the unshifted one's (decay, pattern, celerity).
//! Session 15 (H/h 0.4, 50 per depth, h = 2.5 dp, read from the frames): the binned
//! vorticity (2 cm cells) grows with the particle noise everywhere (rms 0.02 to 0.2 1/s at
//! the surface, 0.006 to 0.14 1/s at depth over 7.7 s) and its one-per-wavelength part, ~0.1
//! 1/s, could carry only a ~3 mm/s current; the pattern is rather in the water's volume: the
//! period-mean level, once the mean wave shape is taken out at each crest, has a hump of one
//! cycle per wavelength that grows to 1.3 mm (the crest is 76 mm) over five periods and
//! drifts slowly, with the particles' net momentum zero throughout (tests/sph_waves.rs has
//! the resolution, kernel-width, delta = 0 and two-wavelength runs).
//! Session 16, the test's settings (40 per depth, h = 2.5 dp, `pack = 1000`, `pack_surface =
//! band`, inviscid; samples of the first sample against its [0.946, 1.016]; the pattern's
//! first harmonic per period): none of these moves it.
//!
//! | change | samples (min, max) | pattern per period, % |
//! |---|---|---|
//! | `delta = 0.05` | 0.948, 1.018 | 0.7, 1.7, 2.5, 2.4, 1.8 |
//! | `delta = 0.2` | 0.941, 1.013 | 0.7, 1.8, 2.8, 3.1, 3.0 |
//! | `mach = 0.2` (c0 halved) | 0.936, 1.010 | 0.6, 1.9, 2.3, 3.1, 2.8 |
//! | `mach = 0.05` (c0 doubled) | 0.947, 1.019 | 0.7, 1.7, 2.7, 2.5, 2.2 |
//! | `lattice = streamline`, no packing | 0.935, 1.020 | 1.3, 2.1, 3.1, 2.1, 2.0 |
//! | `shifting = 2` (free-surface region) | 0.943, 1.014 | 0.7, 1.9, 2.9, 2.9, 3.0 |
//! | `xsph = 0.5` | 0.930, 1.012 | 0.1, 0.4, 1.1, 1.2, 2.3 |
//! | `kernel = cubic-spline` | (stopped at 5 s: 0.881) | 0.8, 1.4, 2.4, 2.3 |
//! | `density_diffusion = molteni-colagrossi` | 0.967, 1.029 | 0.6, 1.5, 1.5, 0.6, 0.8 |
//! | `density_diffusion = antuono` (session 17) | 0.947, 1.015 | 0.5, 1.3, 2.4, 1.5, 1.0 |
//! | plain, re-run (session 18: the pair pass's sums since session 13) | 0.945, 1.020 | |
//! | `gradient_correction = renormalised` (weight 1, session 18) | (stopped at 4.7 s: 0.975, 1.122) | |
//! | `gradient_correction_weight = 0.75` (session 18) | 0.949, 1.135 | |
//! | `gradient_correction_weight = 0.5` (session 18) | 0.980, 1.007 | |
//! | `gradient_correction_weight = 0.25` (session 18) | 0.962, 1.010 | |
//! | weight 0.5, the wall pairs corrected too (session 19) | 0.978, 1.010 | |
//! | weight 0.5, and the floor 0.5 and wall taper 0.02 (session 19, the option's defaults since) | 0.975, 1.007 | |
//!
//! Antuono et al.'s delta-SPH (session 17, [`crate::sph::DensityDiffusion::Antuono`]: the
//! Molteni-Colagrossi term less the pair's renormalised density gradients, so that no
//! linear density field diffuses, at the free surface as inside) keeps the water column as
//! Fourtakas does (gravitational energy -0.82 J/m over the run, 1.32 J/m dissipated;
//! celerity -0.04 %; per period down to 0.989; 1,293 s CPU, 1.7 times Fourtakas's 767) and
//! halves the pattern's last two periods, but the lowest sample is the same: the last 0.45 s
//! fall from 0.985 to 0.948 of the first sample as the crest crosses x mod L = 1.3-1.9 m (the
//! low samples of the fourth period, 6.1-6.3 s, are over the same stretch). Read from the
//! frames, the top 3 dp under the crest there is water that started at x0 = 1.0-1.6 m, in
//! the initial trough and on the lower back face (under the higher crests of 6.8-7.2 s,
//! x0 = 0.2-0.8 m: the front face), its pressure 148-156 Pa against 143-149 Pa. The pattern is
//! localised rather than sinusoidal (second harmonic 0.2-0.55 % beside the first).
//!
//! The Molteni-Colagrossi row passes the band, and is not a fix: without the hydrostatic
//! part taken out, the diffusion moves the water (the particles' gravitational energy falls
//! by 28.3 J/m over the run, booked as dissipation, where the wave holds ~32 J/m and the
//! Fourtakas run's changes by 1 J/m; the top particles end 4 mm higher than there, 2.4 mm
//! above their start, and the surface layer's pressures at 100-120 Pa against 30-60 Pa), so
//! the heights it keeps are those of a wave on a water column the scheme is rearranging.
//! The same with the hydrostatic reference dropped only where a particle's pressure is under
//! `rho0 g 2h` (Fourtakas below; tried and not kept): samples [0.951, 1.019], celerity +0.16
//! %, per period 0.991, the gravitational energy +1.7 J/m, and the top particles 8.4 mm (a
//! spacing) above their start with the surface layer at 106-144 Pa: the surface layer
//! swells instead. Both say the lever is the pressure that holds the top rows up.
//!
//! The Mach runs test a mechanism worth ruling out: with the mass `rho0 dp^2` on a lattice
//! of area dp^2 and the density from the wave's pressure, the ratio of the water's density
//! to the solver's `rho` is a material field `rho0 / rho(p(0))` that varies along x under the
//! wave (first harmonic 0.8-2.9e-3 at Mach 0.1, from the top to the bed), a baroclinic
//! torque of `g d(rho0/rho)/dx` ~ 0.03-0.09 1/s^2 that scales as 1/c0^2: a fourfold change
//! either way leaves the pattern as it is. `lattice = streamline`
//! ([`super::streamline_lattice`]) lays the steady wave's own material lattice (particles on
//! its streamlines, evenly spaced in travel time), so that no material column starts
//! undeformed at its own phase: the pattern stays, the hump too (0.7, 1.4, 2.0 mm in periods
//! 1-3). What the frames do show tied to the initial crest is the surface layer: on the
//! packed lattice the top 1.5 dp under the crest starts at a mean nearest-neighbour distance of
//! 0.77 dp (0.95-1.02 dp elsewhere: the band's packing squeezes the convex crest), and by
//! 0.25 s 15-18 % of the top 3 dp of the water that started within L/8 of the crest has a
//! neighbour closer than dp/2, none elsewhere; by 2.5 s 25-64 % there against 4-15 %
//! elsewhere, and by the end 25-28 % of all the top 3 dp (0.4 % below it) in every run
//! above (the streamline lattice's clusters also form first in the initial crest's water,
//! later). Pressures there stay positive (under 4 % of the top 3 dp below zero, none under
//! -100 Pa, in the frames read at 0.25, 1 and 5 s), so this is not the tensile instability
//! of negative pressure. Nor is the clustering what the crest rides over: shifting keeps it
//! to 2-14 % of the top 3 dp at 2.5 s and 2-23 % at 5 s and leaves the pattern as it is.
//! XSPH (eps 0.5) is the one change that delays the pattern (0.1 % and 0.4 % in the first
//! two periods, no decay until then; the hump 0.2-0.8 mm), but the height then decays by
//! ~1 % a period and the pattern returns (2.3 % in the fifth), ending lower (0.930; celerity
//! -0.2 %); its clustering is delayed alike (3-33 % at 2.5 s, 22-55 % at 7.7 s). Nor is it
//! the initial state's surface imbalance: at t = 0 the top row's SPH acceleration is short
//! of the steady wave's by 0.11 g (crest) to 0.24 g (trough) in z, the rows from 3 dp down
//! hold it to 0.01 g (tests/sph_waves.rs,
//! `issue_6_cnoidal_channel_initial_acceleration_is_the_steady_waves_below_the_surface`);
//! setting the top 3 dp's pressures so that their acceleration is the theory's (300 Jacobi
//! passes on `p -= rho0 dp / 2 (a_sph - a_wave)`, to 0.001 g; tried and not kept) left the
//! pattern as it was to 3 digits over two periods (0.71, 1.77 %; on the streamline lattice
//! 1.27, 2.06 % against 1.27, 2.07 %).
//!
//! Session 18: the surface layer's continuity. The pattern follows the continuity operator
//! where the free surface cuts the kernel. On the initial state (the steady wave, whose flow
//! is divergence-free) the plain continuity reads the rows 1-3 dp under the surface as
//! compressing at 0.20-0.28 of the wave's strain rate du/dx (0.28-0.39 1/s; 0.13 in the top
//! row, under 1e-3 below 5 dp; `issue_6_renormalised_continuity_reads_the_wave_as_divergence_free_under_the_surface`
//! in tests/sph_waves.rs checks it at 20 per depth): a spurious vertical strain of the top
//! rows every period, which the pressure can only undo by moving the particles. With the
//! fluid pairs' gradients renormalised (`gradient_correction = renormalised`, Bonet and Lok's
//! correction in the continuity and the force paired with it, so the energy still closes:
//! [`crate::sph::equations::pairs`]) the bias goes (under 0.013 1/s at every depth) and the
//! pattern changes sign: the crest rises instead of dipping (1.017 at 2 s where the plain run
//! has 0.983) and grows as the plain run's did (1.12 by 4.7 s). The continuity alone
//! renormalised, with the plain force (not kept: the energy no longer closes, -0.35 J/m by
//! 2.5 s), rises alike (1.015 at 2 s): it is the continuity, not the force. At half weight
//! (`gradient_correction_weight = 0.5`, `L = I + (M^-1 - I)/2`) the pattern is gone: samples
//! [0.980, 1.007], per period down to 0.995, celerity -0.07 %, the total energy kept to 1e-9;
//! the wave keeps its kinetic energy (16.40 J/m at 6 s against 16.46 at the start; the plain
//! run 15.95), the column settles a little more (gravitational energy -1.37 J/m at 6 s
//! against -0.97, the mean top particle 2.0 mm down by 5 s against 1.6 mm; with H/h 0.05 the
//! plain run's top sinks 1.4 mm by 5 s too: the packed band lattice settling, not the wave),
//! at 2.0 times the plain run's CPU (844 s against 416 s, the two sharing the host's cores
//! with other runs part of the time). H/h 0.2 at half weight: [0.981, 1.011] (plain [0.962,
//! 1.006]), per period 0.994, celerity -0.05 %. The weight was picked on this case from 0,
//! 0.5 and 1, with 0.25 and 0.75 run to see how narrow the choice is (table above: 0.25 also
//! meets the band, [0.962, 1.010], per period 0.990; 0.75 does not, its rising pattern
//! growing to 1.135 by 7.3 s); there is no derivation of it here: about half the
//! correction is where the two opposite patterns cancel. Beside it, at weight 0.5 (CLI, 1
//! thread): the solitary tank at 10 per depth keeps 93.9 % of H/h 0.4 over 30 depths (plain
//! 92.6 %) and 97.5 % of H/h 0.2 (plain 95.5 %); the 1:15 beach's train plunges at 8.063 s,
//! x 5.119 m, H_b/h_b 1.017 (plain 8.025 s, 5.075 m, 1.030), bed layer 0.96; Synolakis' case
//! (d/20, extrapolated walls) diverges at 4.47 s with a swash particle through the bed (the
//! wall pairs keep the plain gradient while the fluid pairs beside them are corrected where
//! the swash is a few particles thick); the dam-break front is no nearer Martin and Moyce's
//! table (worst 16.6 % at weight 1, 18.1 % at 0.5, 17.3 % plain, a/54). So it is not the
//! default. Session 19 made the option safe in the swash (the fluid particle's L on its
//! wall pairs too, M's eigenvalues floored at 0.5, the weight tapered to zero next to a wall:
//! [`crate::sph::equations::pairs`]): Synolakis' case then runs to the end at d/20 and d/25
//! (`sph::cases::synolakis`), and this check gives [0.975, 1.007] at H/h 0.4 (per period
//! 0.994, celerity -0.07 %, 713 s CPU against the plain run's 416 s: 1.7x) and [0.981,
//! 1.012] at H/h 0.2 (per period 0.993, celerity -0.04 %, 665 s); the solitary tank at 10 per
//! depth keeps 97.5 % of H/h 0.2 (plain 95.5 %, celerity +0.64 % against +0.93 %) and 94.2 %
//! of H/h 0.4 (plain 92.6 %, -0.24 % against +0.07 %), 1.75x the CPU. It is still an option:
//! making it the wave cases' default means re-running every ignored wave test (about four
//! hours on this host's two cores). Also measured: the crest-to-trough height of the
//! plain run follows the crest (the trough rises as the crest dips: [0.950, 1.022] of the
//! start), so the pattern is in the wave's height, not in a mean level under it.
//!
//! Analysis: [`super::cnoidal_tank::CnoidalProbe`] with the crests unwrapped across the seam;
//! the window is `[T, T + periods T]` (the first period, the adjustment of the discrete
//! state, is left out as in the tank) and every crest is used. JSON and files as the tank's
//! (`crest.csv`, `crests.csv`, `crest_tracks.csv`), plus `channel_length_m`.

use super::cnoidal_tank::{CnoidalProbe, Generation, reference_wave};
use super::streamline_lattice::streamline_lattice;
use super::surface_fill::{Lattice, Packing, lattice_columns, push_columns};
use super::{
    Built, CaseKeys, CaseSpec, add_wall_line, finish_ids, hydrostatic_density, sound_speed,
    wall_layers,
};
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};
use crate::waves::WaveKinematics;

/// The case's registration.
pub(super) const SPEC: CaseSpec = CaseSpec {
    name: "cnoidal-channel",
    keys: &[
        "depth_m",
        "alpha",
        "wavelength_m",
        "wavelengths",
        "periods",
        "phase",
        "lattice",
        "pack",
        "pack_surface",
    ],
    defaults,
    build,
};

fn defaults(p: &mut SphParams) {
    // 20 particles over the 0.3 m depth, as the tank; t_end_s from the wave in `build`
    p.dp_m = 0.015;
    p.output_every_s = 0.05;
    p.t_end_s = 0.0;
    super::wave_defaults(p);
    // inviscid, as the tank (its module docs, "Viscosity") and this case's checks
    p.alpha = 0.0;
}

fn build(params: SphParams, k: &CaseKeys) -> Result<Built, SphError> {
    let depth = k.positive("depth_m", 0.3)?;
    let alpha = k.positive("alpha", 0.2)?;
    let wl = k.positive("wavelength_m", 2.0)?;
    let n_wl = k.positive("wavelengths", 2.0)?;
    let periods = k.positive("periods", 5.0)?;
    // where the first crest stands at t = 0, as a fraction of the wavelength (a diagnostic: a
    // pattern tied to the initial lattice moves with it, one tied to the channel does not);
    // the probe's unwrapping window starts from it (without that, at phase 0.5 the crest sat
    // on the window's edge and its track split at 4.55 s of 7.87 s)
    let phase = k.number("phase", 0.0)?;
    if !(0.0..1.0).contains(&phase) {
        return Err(SphError::invalid(
            "phase",
            format!("a fraction of the wavelength in [0, 1), got {phase}"),
        ));
    }
    if n_wl.fract() != 0.0 {
        return Err(SphError::invalid(
            "wavelengths",
            format!("a periodic channel holds a whole number of wavelengths, got {n_wl}"),
        ));
    }
    let wave = reference_wave(depth, alpha, wl)?;
    let (c, t_p) = (wave.celerity_m_s, wave.period_s);
    let length = n_wl * wl;
    let mut params = params;
    let dp = params.dp_m;
    let g = -params.gravity_m_s2[1];
    if params.t_end_s <= 0.0 {
        params.t_end_s = (1.0 + periods) * t_p;
    }
    let c0 = sound_speed(&params, (g * (depth + wave.height_m)).sqrt());
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let rho0 = eos.rho0;
    let x0 = phase * wl;
    let surface = |x: f64| depth + wave.eta(x - x0, 0.0);
    // the initial lattice (module docs)
    let state = |x: f64, z: f64| {
        let (u, w) = wave.velocity(x - x0, z - depth, 0.0);
        let p = rho0 * wave.pressure_over_density(x - x0, z - depth, 0.0);
        (u, w, eos.density(p.max(0.0)))
    };
    let streamline = k.raw("lattice").map(str::trim) == Some("streamline");
    let mut fluid = ParticleSet::default();
    let cols = if streamline {
        // the steady wave's own lattice ([`super::streamline_lattice`]), one wavelength
        // repeated
        let one = streamline_lattice(&wave, depth, wl, dp)?;
        for m in 0..n_wl as usize {
            for &(x, z) in &one {
                let x = (x + m as f64 * wl + x0).rem_euclid(length);
                let (u, w, rho) = state(x, z);
                let id = fluid.len() as u32;
                fluid.push_fluid(id, x, z, u, w, rho);
            }
        }
        Vec::new()
    } else {
        let lattice = Lattice::from_keys(k, Lattice::Still).map_err(|_| {
            SphError::invalid(
                "lattice",
                format!(
                    "expected square, still or streamline, got {:?}",
                    k.raw("lattice").unwrap_or_default()
                ),
            )
        })?;
        let cols = lattice_columns(lattice, 0.0, length, dp, |_| 0.0, surface, depth);
        push_columns(&mut fluid, &cols, state);
        cols
    };
    let nl = wall_layers(&params);
    let ext = nl as f64 * dp;
    let rho_w = |x: f64, z: f64| {
        if z < surface(x) {
            eos.density((rho0 * wave.pressure_over_density(x - x0, z - depth, 0.0)).max(0.0))
        } else {
            hydrostatic_density(&eos, g, surface(x), z)
        }
    };
    let mut bound = ParticleSet::default();
    // the bed over exactly one period (add_wall_line spaces round(L / dp) particles evenly)
    add_wall_line(
        &mut bound,
        [0.0, 0.0],
        [length, 0.0],
        [0.0, 1.0],
        nl,
        dp,
        0,
        rho_w,
    );
    finish_ids(&fluid, &mut bound);
    let top = depth + 2.0 * wave.crest_m + 4.0 * dp;
    let margin = 4.0 * params.h_m();
    let dom = [0.0, length, -ext - margin, top + margin + depth];
    // particle packing (module docs)
    let packing = Packing::from_keys(k)?;
    if streamline && packing.passes > 0 {
        return Err(SphError::invalid(
            "pack",
            "packing would undo the streamline lattice (lattice = streamline needs pack = 0)",
        ));
    }
    let packing_params = params.clone();
    let mut w = SphWorld::new(params, fluid, bound.clone(), dom, c0, Vec::new())?
        .with_periodic_x(0.0, length)?;
    if packing.passes > 0 {
        // pack against a ghost layer above the surface, in a world of its own (module docs);
        // `band`: no ghosts, the shifting's own-div-r surface band (session 7)
        let at = packing.positions(
            &packing_params,
            &w.fluid,
            &bound,
            &cols,
            dom,
            c0,
            Some(length),
        )?;
        // the periodic wrap, then the theory's state at the packed positions
        for i in 0..w.fluid.len() {
            let (x, z) = at[w.fluid.id[i] as usize];
            let x = x.rem_euclid(length);
            w.fluid.x[i] = x;
            w.fluid.z[i] = z;
            let (u, ww) = wave.velocity(x - x0, z - depth, 0.0);
            w.fluid.u[i] = u;
            w.fluid.w[i] = ww;
            w.fluid.rho[i] =
                eos.density((rho0 * wave.pressure_over_density(x - x0, z - depth, 0.0)).max(0.0));
        }
    }
    // parabola window: as the tank's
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
        profile_x0_m: 0.0,
        length_m: length,
        interior_m: [f64::NEG_INFINITY, f64::INFINITY],
        window_s: [t_p, (1.0 + periods) * t_p],
        made_after_s: f64::NEG_INFINITY,
        generation: Generation::Initial,
        stroke_m: 0.0,
        period_m: Some(length),
        first_crest_x_m: x0,
        harmonics_theory_m: super::cnoidal_tank::harmonics_theory(&wave),
    };
    Ok((w, Box::new(probe)))
}
