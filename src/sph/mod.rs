//! Weakly compressible SPH in 2D (BRIEF section 4, eq. 8-21; REFERENCES.md 5).
//!
//! Defaults are the modern choices that avoid the study's failures: Wendland C2 kernel
//! (h = 1.5 dp), continuity density with Fourtakas delta-SPH diffusion, Tait EOS with c0 from
//! a Mach target, Monaghan artificial viscosity, symplectic position-Verlet with an adaptive
//! CFL step, several layers of dynamic boundary particles, and hydrostatic initial states.
//! The study's options (cubic spline, Thomas-Couchman, its own kernel, predictor-corrector,
//! ghost Lennard-Jones and normal/tangential walls, laminar + SPS, XSPH, Shepard, VMOSS-like
//! settling) are enum choices in [`SphParams`].
//!
//! Layout: [`ParticleSet`] (structure-of-arrays), [`neighbours`] (cell-linked list with
//! particles sorted by cell), [`kernel`], [`equations`] (EOS, the fluid pairs evaluated once
//! each in cell strips, then the per-particle boundary gather),
//! [`integrator`], [`timestep`], [`boundary`] (moving walls), [`energy`], [`diagnostics`],
//! [`cases`], [`vtk`], [`checkpoint`], [`run`](mod@run) (the driver), [`SphWorld`].

pub mod boundary;
pub mod cases;
pub mod checkpoint;
pub mod damping;
pub mod diagnostics;
pub mod droplets;
pub mod energy;
pub mod equations;
mod error;
pub mod integrator;
pub mod kernel;
pub mod neighbours;
pub mod params;
pub mod particles;
pub mod relaxation;
pub mod run;
pub mod shifting;
pub mod timestep;
pub mod vtk;
pub mod world;

pub use boundary::{BoundaryMotion, SampledPath, Translation};
pub use cases::{Case, build_case};
pub use damping::DampingZone;
pub use equations::Tait;
pub use error::{DivergenceKind, ParticleState, SphError};
pub use params::{
    BoundaryKind, DensityDiffusion, IntegratorKind, KernelKind, SphParams, ViscosityKind,
    WallPressure,
};
pub use particles::{ParticleKind, ParticleSet};
pub use relaxation::RelaxationZone;
pub use run::{RunOptions, RunSummary, run};
pub use world::SphWorld;
