//! Fidelity presets: one knob that sets resolution and output rate for every stage.
//!
//! | preset | grid (refraction) cell | profile spacing | SPH particles per wave height | SPH output every | kernel | h / dp | CFL | gradients |
//! |---|---|---|---|---|---|---|---|---|
//! | draft | 20 m | 2 m | 4 | 0.5 s | wendland-c2 | 2 | 0.4 | plain |
//! | standard | 10 m | 1 m | 10 | 0.25 s | wendland-c2 | 2 | 0.3 | plain |
//! | fine | 5 m | 0.5 m | 16 | 0.1 s | wendland-c2 | 2 | 0.25 | plain |
//!
//! The refraction field is computed on the site grid's nodes, so the grid cell is the
//! refraction cell. The study's SWAN profiles came at about 10 m spacing (BRIEF section 3): the
//! standard preset. The SPH keys go to the `profile` case; the CFL number is the factor of BRIEF
//! eq. 19 (the study used 0.3). Every preset uses the wave cases' smoothing length of 2 dp
//! ([`crate::sph::cases::wave_defaults`]: at 1.5 dp waves run about 6 % too fast); draft buys
//! its speed with 4 particles per height instead (measured, session 3, default site: 37.5 s
//! for the whole study; with 5 per height at 1.5 dp its scenario's swash particle left the
//! density range at 35 s). An explicit `site.cell_m` in the pipeline file overrides the
//! preset's cell.
//!
//! The gradients: every preset sets `gradient_correction = none`, the plain scheme, over the
//! wave cases' renormalised default ([`crate::sph::cases::wave_defaults`], session 20). Why:
//! the pipeline's product is the barrel, and under the renormalised gradients the default
//! study's SPH scenario (H2.0_T13_D90, standard) plunges as before (break x 121.2 m at 41.9 s
//! with outputs every 0.1 s, 120.3 m at 0.25 s, against the plain 121.9 m) but its lip never closes a tube the cubic can measure. Checked with outputs every
//! 0.1 s (session 21, `[sph.set] gradient_correction = "renormalised"`, 620 s of SPH on 2
//! threads): at 10 particles per wave height the lip is a jet one or two particles thick that
//! breaks into drops (42.6-43.0 s) before it touches down; every open cavity of the first
//! overturning (41.9-42.4 s) fails the barrel's agreement test ([`crate::barrel::agreement`]:
//! at best 0.64 of the loop near a point, against the 0.8 needed; the fits' l/w ranged 0.21
//! to 6.2), so the scenario has no barrel (`no-barrel`, with that note; in session 20, before
//! the test, the fit of one such mouth was reported as l/w 0.24). The plain run closes a tube
//! at 42.50 s (l/w 2.35, theta 32 degrees, fit rms 0.043 m, 0.88 of the loop and 0.94 of the
//! points agreeing; the field's l/w is 2.5-4.1); at fine (16 per height, 35.5 min of SPH on 2
//! threads) its tube closes at 42.20 s with l/w 2.76 and theta 40 degrees (agreement 0.97 /
//! 0.94; docs/barrel.md), where the renormalised run at fine (55.7 min) again thins its lip
//! into drops and has no barrel: its frames at 41.9-42.1 s fit l/w 2.87-3.08 but have 0.83-0.84
//! of their points near the loop, just short of the 0.85 needed (session 22, with the
//! colour grid anchored so that the crest window no longer moves it).
//! `[sph.set] gradient_correction = "renormalised"` in a pipeline file selects the option. `draft` would keep the plain scheme
//! anyway: its 4 particles per height are too few for the correction to be measured (the swash
//! is a film of 1-2 particles).

use serde::{Deserialize, Serialize};

/// A fidelity preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Fidelity {
    /// Quick look: the whole default study in under 2 minutes on 2 cores.
    Draft,
    /// The study's resolution.
    Standard,
    /// Twice the standard resolution.
    Fine,
}

/// What a preset sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// Site grid (and refraction) cell, m.
    pub grid_cell_m: f64,
    /// Spacing of the beach profile along the orthogonal, m.
    pub profile_spacing_m: f64,
    /// SPH particles per wave height (`particles_per_height` of the `profile` case).
    pub particles_per_height: f64,
    /// SPH output interval, s (`output_every_s`).
    pub output_every_s: f64,
    /// SPH kernel (`kernel`).
    pub kernel: &'static str,
    /// SPH smoothing length over particle spacing (`h_over_dp`).
    pub h_over_dp: f64,
    /// CFL factor of the SPH time step (`cfl`, BRIEF eq. 19).
    pub cfl: f64,
    /// SPH kernel gradients (`gradient_correction`: `none` or `renormalised`).
    pub gradient_correction: &'static str,
    /// Lowest and highest Mach number targets this preset allows (the speed of sound is
    /// `v_max / mach`, BRIEF eq. 9; Mach <= 0.1 keeps density within about 1 %): the stability
    /// matrix runs both ends.
    pub mach_range: (f64, f64),
}

impl Fidelity {
    /// All presets, coarsest first.
    pub const ALL: [Fidelity; 3] = [Fidelity::Draft, Fidelity::Standard, Fidelity::Fine];

    /// Parse `draft`, `standard` or `fine`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "draft" => Some(Fidelity::Draft),
            "standard" => Some(Fidelity::Standard),
            "fine" => Some(Fidelity::Fine),
            _ => None,
        }
    }

    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Draft => "draft",
            Fidelity::Standard => "standard",
            Fidelity::Fine => "fine",
        }
    }

    /// The values this preset sets.
    pub fn preset(self) -> Preset {
        match self {
            Fidelity::Draft => Preset {
                grid_cell_m: 20.0,
                profile_spacing_m: 2.0,
                particles_per_height: 4.0,
                output_every_s: 0.5,
                kernel: "wendland-c2",
                h_over_dp: 2.0,
                cfl: 0.4,
                gradient_correction: "none",
                mach_range: (0.05, 0.1),
            },
            Fidelity::Standard => Preset {
                grid_cell_m: 10.0,
                profile_spacing_m: 1.0,
                particles_per_height: 10.0,
                output_every_s: 0.25,
                kernel: "wendland-c2",
                h_over_dp: 2.0,
                cfl: 0.3,
                gradient_correction: "none",
                mach_range: (0.05, 0.1),
            },
            Fidelity::Fine => Preset {
                grid_cell_m: 5.0,
                profile_spacing_m: 0.5,
                particles_per_height: 16.0,
                output_every_s: 0.1,
                kernel: "wendland-c2",
                h_over_dp: 2.0,
                cfl: 0.25,
                gradient_correction: "none",
                mach_range: (0.05, 0.1),
            },
        }
    }
}

impl Preset {
    /// The SPH `profile` case keys this preset sets, in a fixed order.
    pub fn sph_keys(&self) -> Vec<(String, String)> {
        vec![
            (
                "particles_per_height".into(),
                self.particles_per_height.to_string(),
            ),
            ("output_every_s".into(), self.output_every_s.to_string()),
            ("kernel".into(), self.kernel.to_string()),
            ("h_over_dp".into(), self.h_over_dp.to_string()),
            ("cfl".into(), self.cfl.to_string()),
            (
                "gradient_correction".into(),
                self.gradient_correction.to_string(),
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_refine_monotonically_and_parse() {
        for w in Fidelity::ALL.windows(2) {
            let (a, b) = (w[0].preset(), w[1].preset());
            assert!(b.grid_cell_m < a.grid_cell_m);
            assert!(b.profile_spacing_m < a.profile_spacing_m);
            assert!(b.particles_per_height > a.particles_per_height);
            assert!(b.output_every_s < a.output_every_s);
            assert!(b.cfl <= a.cfl);
            assert!(b.h_over_dp >= a.h_over_dp);
        }
        for f in Fidelity::ALL {
            assert_eq!(Fidelity::from_name(f.name()), Some(f));
            // Every SPH key is one the solver or the profile case accepts.
            let mut p = crate::sph::SphParams::default();
            crate::sph::cases::wave_defaults(&mut p);
            for (k, v) in f.preset().sph_keys() {
                if k != "particles_per_height" {
                    assert!(p.set(&k, &v).unwrap(), "{k}");
                }
            }
            // over the wave cases' default gradients: plain at every preset (module docs)
            assert!(!p.gradient_correction, "{}", f.name());
        }
        assert_eq!(Fidelity::from_name("ultra"), None);
    }
}
