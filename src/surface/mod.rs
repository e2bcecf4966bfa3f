//! Free surface from SPH particles: colour field, marching squares, overturning (BRIEF
//! sections 4, 5 and 7).
//!
//! - [`vtk`]: the shared particle-frame format (reader, and a writer for synthetic frames).
//! - [`colour`]: the smoothed colour field on a fine grid, contoured at 1/2 by marching squares
//!   into closed rings ([`FreeSurface`]), split into free-surface polylines where they leave the
//!   walls and bed; the study's bin method ([`bin_surface`]) for comparison.
//! - [`analysis`]: crest, trough, wave height, the overturning test and the barrel cavity with
//!   the rule that picks the barrel's points ([`measure`]).
//! - [`run`]: a whole SPH run: every frame, the crest track, the first overturning and the
//!   barrel fitted with [`crate::barrel::fit_barrel`] ([`analyse_run`]).

pub mod analysis;
pub mod colour;
mod error;
pub mod run;
pub mod vtk;

pub use analysis::{Cavity, FrameMeasures, Overturning, measure};
pub use colour::{
    ColourField, FreeSurface, Ring, SurfaceLine, SurfaceParams, bin_surface, colour_field,
    extract_surface,
};
pub use error::SurfaceError;
pub use run::{FrameResult, RunAnalysis, SurfaceMethod, analyse_run};
pub use vtk::{ParticleFrame, list_frames, read_frame};
