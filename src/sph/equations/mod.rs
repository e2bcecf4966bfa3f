//! The governing equations: Tait EOS (BRIEF eq. 9), the per-particle rate pass that sums
//! continuity (eq. 8) with density diffusion (REFERENCES.md 5.5), momentum (eq. 10) with
//! artificial viscosity (eq. 11) or laminar + SPS viscosity (REFERENCES.md 5.4), XSPH (eq. 13)
//! and the study's wall forces (eq. 20-21): one pass over the fluid pairs, each evaluated once
//! ([`pairs`]), then one over each particle's boundary neighbours ([`rates`]).

pub mod eos;
pub mod pairs;
pub mod rates;
pub mod sps;

pub use eos::Tait;
pub use rates::{Constants, FluidRate};
