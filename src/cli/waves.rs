//! `surfbreak waves ...` (CONTRACT.md, stage commands).

use clap::{Args, Subcommand};

use super::CliError;

/// `surfbreak waves` subcommands.
#[derive(Debug, Subcommand)]
pub enum WavesCommand {
    /// Linear dispersion: k, wavelength, celerity and group velocity.
    Dispersion(DispersionArgs),
    /// Cnoidal wave from H, T and h.
    Cnoidal(CnoidalArgs),
    /// Fourier stream-function wave from H, T and h.
    Streamfunction(StreamfunctionArgs),
    /// Solitary wave from H and h.
    Solitary(SolitaryArgs),
    /// Jacobi elliptic functions and complete integrals.
    Elliptic(EllipticArgs),
}

/// Arguments of `waves dispersion`.
#[derive(Debug, Args)]
pub struct DispersionArgs {
    /// Wave period, s.
    #[arg(long)]
    pub period: f64,
    /// Still-water depth, m.
    #[arg(long)]
    pub depth: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves cnoidal`.
#[derive(Debug, Args)]
pub struct CnoidalArgs {
    /// Wave height, m.
    #[arg(long)]
    pub height: f64,
    /// Wave period, s.
    #[arg(long)]
    pub period: f64,
    /// Still-water depth, m.
    #[arg(long)]
    pub depth: f64,
    /// Theory order (1 = BRIEF eq. 25).
    #[arg(long, default_value_t = 1)]
    pub order: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves streamfunction`.
#[derive(Debug, Args)]
pub struct StreamfunctionArgs {
    /// Wave height, m.
    #[arg(long)]
    pub height: f64,
    /// Wave period, s.
    #[arg(long)]
    pub period: f64,
    /// Still-water depth, m.
    #[arg(long)]
    pub depth: f64,
    /// Mean-current condition: zero mean Eulerian current, or zero mass transport.
    #[arg(long, default_value = "eulerian")]
    pub current: String,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves solitary`.
#[derive(Debug, Args)]
pub struct SolitaryArgs {
    /// Wave height, m.
    #[arg(long)]
    pub height: f64,
    /// Still-water depth, m.
    #[arg(long)]
    pub depth: f64,
    /// Theory order (1 or 3).
    #[arg(long, default_value_t = 3)]
    pub order: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves elliptic`.
#[derive(Debug, Args)]
pub struct EllipticArgs {
    /// Argument u.
    #[arg(long, allow_hyphen_values = true)]
    pub u: f64,
    /// Parameter m = k^2 in [0, 1].
    #[arg(long)]
    pub m: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Run a `waves` subcommand.
pub fn run(_cmd: WavesCommand) -> Result<(), CliError> {
    Err(CliError::not_implemented("waves", 3))
}
