//! # surfbreak
//!
//! How waves break at a real site, from survey soundings to the barrel of a plunging wave.
//! The science and every equation cited as "BRIEF eq. N" are in the project's `BRIEF.md`
//! (shared with the project); the command-line and file contract is `CONTRACT.md`.
//!
//! Stages, in order (data flows one way; a stage depends only on the output types of the
//! stages before it, never on the CLI):
//!
//! | stage | input | output | module |
//! |---|---|---|---|
//! | gridding | soundings CSV | [`bathymetry::Grid`] | [`bathymetry`] |
//! | wave theory | H, T, h | dispersion, cnoidal, solitary, stream-function waves | [`waves`] |
//! | refraction | `Grid` + swell | refraction field, peak, orthogonal | [`refraction`] |
//! | profile | `Grid` + orthogonal | 2D beach profile | [`profile`] |
//! | SPH | profile + wave | particle frames, energy, diagnostics | [`sph`] |
//! | free surface | particle frames | polylines, crest track, overturning | [`surface`] |
//! | barrel | surface points | Longuet-Higgins cubic fit | [`barrel`] |
//! | photogrammetry | photo points + control points | rectified field barrels | [`photogrammetry`] |
//! | pipeline | `pipelines/*.toml` | `summary.csv`, report | [`pipeline`] |
//!
//! Library code returns typed errors ([`Error`] and one error type per stage); only the
//! binary turns them into messages and exit codes.
#![warn(missing_docs)]

pub mod error;
pub mod io;
pub mod output;
pub mod rng;

pub mod barrel;
pub mod bathymetry;
pub mod photogrammetry;
pub mod pipeline;
pub mod profile;
pub mod refraction;
pub mod sph;
pub mod surface;
pub mod waves;

pub use error::{Error, ErrorClass, Result};

/// Standard gravity used everywhere in surfbreak, m/s^2 (REFERENCES.md conventions).
pub const GRAVITY_M_S2: f64 = 9.81;
