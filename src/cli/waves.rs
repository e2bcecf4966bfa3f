//! `surfbreak waves ...` (CONTRACT.md, stage commands).

use clap::{Args, Subcommand};
use serde_json::json;

use surfbreak::waves::cnoidal::{CnoidalTheory, CnoidalWave};
use surfbreak::waves::elliptic;
use surfbreak::waves::goring::SolitaryPaddle;
use surfbreak::waves::streamfunction::{
    MeanCurrent, StreamFunctionParams, StreamFunctionWave, WaveLength,
};
use surfbreak::waves::{SolitaryOrder, SolitaryWave, WaveWarning, linear_wave};

use super::CliError;
use super::common::print_json;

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
    #[arg(long, allow_hyphen_values = true)]
    pub period: f64,
    /// Still-water depth, m.
    #[arg(long, allow_hyphen_values = true)]
    pub depth: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves cnoidal`.
#[derive(Debug, Args)]
pub struct CnoidalArgs {
    /// Wave height, m.
    #[arg(long, allow_hyphen_values = true)]
    pub height: f64,
    /// Wave period, s.
    #[arg(long, allow_hyphen_values = true)]
    pub period: f64,
    /// Still-water depth, m.
    #[arg(long, allow_hyphen_values = true)]
    pub depth: f64,
    /// Theory order: 1 = BRIEF eq. 25 (first order, mean depth); 2-5 = Fenton (1999).
    #[arg(long, default_value_t = 1)]
    pub order: u32,
    /// With --order 5: Fenton's Aitken convergence enhancement.
    #[arg(long)]
    pub aitken: bool,
    /// Mean-current condition for Fenton's theory: eulerian or mass-transport (order 1 always
    /// has zero mean Eulerian current).
    #[arg(long, default_value = "eulerian")]
    pub current: String,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves streamfunction`.
#[derive(Debug, Args)]
pub struct StreamfunctionArgs {
    /// Wave height, m.
    #[arg(long, allow_hyphen_values = true)]
    pub height: f64,
    /// Wave period, s.
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "wavelength"
    )]
    pub period: Option<f64>,
    /// Wavelength, m (instead of --period; the study's tank trains are given this way).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "period")]
    pub wavelength: Option<f64>,
    /// Still-water depth, m.
    #[arg(long, allow_hyphen_values = true)]
    pub depth: f64,
    /// Mean-current condition: zero mean Eulerian current, or zero mass transport.
    #[arg(long, default_value = "eulerian")]
    pub current: String,
    /// Number of Fourier modes (default: chosen from L/h and H/H_max).
    #[arg(long)]
    pub modes: Option<usize>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `waves solitary`.
#[derive(Debug, Args)]
pub struct SolitaryArgs {
    /// Wave height, m.
    #[arg(long, allow_hyphen_values = true)]
    pub height: f64,
    /// Still-water depth, m.
    #[arg(long, allow_hyphen_values = true)]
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
    #[arg(long, allow_hyphen_values = true)]
    pub m: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Run a `waves` subcommand.
pub fn run(cmd: WavesCommand) -> Result<(), CliError> {
    match cmd {
        WavesCommand::Dispersion(a) => dispersion(a),
        WavesCommand::Cnoidal(a) => cnoidal(a),
        WavesCommand::Streamfunction(a) => streamfunction(a),
        WavesCommand::Solitary(a) => solitary(a),
        WavesCommand::Elliptic(a) => elliptic(a),
    }
}

fn positive(option: &str, v: f64) -> Result<(), CliError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "{option}: must be a finite number > 0, got {v}"
        )))
    }
}

fn relative_height(height: f64, depth: f64) -> Result<(), CliError> {
    positive("--height", height)?;
    positive("--depth", depth)?;
    if height / depth >= 1.0 {
        return Err(CliError::input(format!(
            "--height: H/h = {} must be < 1 (--height {height}, --depth {depth})",
            height / depth
        )));
    }
    Ok(())
}

fn current(arg: &str) -> Result<MeanCurrent, CliError> {
    match arg {
        "eulerian" => Ok(MeanCurrent::Eulerian(0.0)),
        "mass-transport" => Ok(MeanCurrent::MassTransport(0.0)),
        other => Err(CliError::input(format!(
            "--current: expected `eulerian` or `mass-transport`, got `{other}`"
        ))),
    }
}

fn report_warnings(w: &[WaveWarning]) {
    for w in w {
        eprintln!("warning: {w}");
    }
}

fn warnings_json(w: &[WaveWarning]) -> Vec<String> {
    w.iter().map(|w| w.to_string()).collect()
}

fn dispersion(a: DispersionArgs) -> Result<(), CliError> {
    positive("--period", a.period)?;
    positive("--depth", a.depth)?;
    let w = linear_wave(a.period, a.depth)?;
    if a.json {
        print_json(&json!({
            "k_per_m": w.k_per_m,
            "wavelength_m": w.wavelength_m,
            "celerity_m_s": w.celerity_m_s,
            "group_velocity_m_s": w.group_velocity_m_s,
            "kh": w.kh,
        }))
    } else {
        println!(
            "k = {:.6} rad/m, L = {:.4} m, c = {:.4} m/s, cg = {:.4} m/s, kh = {:.4}",
            w.k_per_m, w.wavelength_m, w.celerity_m_s, w.group_velocity_m_s, w.kh
        );
        Ok(())
    }
}

fn cnoidal(a: CnoidalArgs) -> Result<(), CliError> {
    relative_height(a.height, a.depth)?;
    positive("--period", a.period)?;
    let theory = CnoidalTheory::from_order(a.order, a.aitken)
        .map_err(|e| CliError::input(format!("--order: {e}")))?;
    let cur = current(&a.current)?;
    let w = CnoidalWave::new(a.height, a.period, a.depth, theory, cur)?;
    report_warnings(&w.warnings);
    let theory_name = match theory {
        CnoidalTheory::FirstOrder => "first order KdV, mean depth (BRIEF eq. 25)".to_string(),
        CnoidalTheory::Fenton { order, aitken } => format!(
            "Fenton (1999) order {order}{}, trough-depth series referred to the mean depth",
            if aitken { " + Aitken" } else { "" }
        ),
    };
    let current_name = match w.current {
        MeanCurrent::Eulerian(_) => "eulerian",
        MeanCurrent::MassTransport(_) => "mass-transport",
    };
    if a.json {
        print_json(&json!({
            "m": w.m,
            "m1": w.m1,
            "wavelength_m": w.wavelength_m,
            "celerity_m_s": w.celerity_m_s,
            "trough_m": w.trough_m,
            "crest_m": w.crest_m,
            "ursell": w.ursell,
            "period_s": w.period_s,
            "K": w.k_elliptic,
            "E": w.e_elliptic,
            "theory": theory_name,
            "current": current_name,
            "warnings": warnings_json(&w.warnings),
        }))
    } else {
        println!(
            "{theory_name}, zero {current_name} current: m = {:.8} (1 - m = {:.3e}), L = {:.4} m, \
             c = {:.4} m/s, trough {:.4} m, crest {:.4} m, Ursell {:.2}",
            w.m, w.m1, w.wavelength_m, w.celerity_m_s, w.trough_m, w.crest_m, w.ursell
        );
        Ok(())
    }
}

fn streamfunction(a: StreamfunctionArgs) -> Result<(), CliError> {
    relative_height(a.height, a.depth)?;
    let length = match (a.period, a.wavelength) {
        (Some(t), _) => {
            positive("--period", t)?;
            WaveLength::Period(t)
        }
        (None, Some(l)) => {
            positive("--wavelength", l)?;
            WaveLength::Wavelength(l)
        }
        (None, None) => return Err(CliError::input("--period or --wavelength is required")),
    };
    let cur = current(&a.current)?;
    if let Some(n) = a.modes
        && !(2..=256).contains(&n)
    {
        return Err(CliError::input(format!(
            "--modes: must be in 2..=256, got {n}"
        )));
    }
    let params = StreamFunctionParams {
        modes: a.modes,
        ..StreamFunctionParams::default()
    };
    let w = StreamFunctionWave::solve(a.height, a.depth, length, cur, &params)?;
    report_warnings(&w.warnings);
    if a.json {
        print_json(&json!({
            "wavelength_m": w.wavelength_m,
            "celerity_m_s": w.celerity_m_s,
            "crest_m": w.crest_m,
            "trough_m": w.trough_m,
            "period_s": w.period_s,
            "k_per_m": w.k_per_m,
            "eulerian_current_m_s": w.eulerian_current_m_s,
            "mass_transport_m_s": w.mass_transport_m_s,
            "volume_flux_m2_s": w.volume_flux_m2_s,
            "bernoulli_m2_s2": w.bernoulli_m2_s2,
            "modes": w.modes,
            "surface_residual": w.surface_residual,
            "height_steps": w.height_steps,
            "iterations": w.iterations,
            "current": a.current,
            "warnings": warnings_json(&w.warnings),
        }))
    } else {
        println!(
            "Fourier stream function (N = {}), zero {} current: L = {:.4} m, c = {:.4} m/s, \
             crest {:.4} m, trough {:.4} m",
            w.modes, a.current, w.wavelength_m, w.celerity_m_s, w.crest_m, w.trough_m
        );
        Ok(())
    }
}

fn solitary(a: SolitaryArgs) -> Result<(), CliError> {
    relative_height(a.height, a.depth)?;
    let order =
        SolitaryOrder::from_order(a.order).map_err(|e| CliError::input(format!("--order: {e}")))?;
    let w = SolitaryWave::new(a.height, a.depth, order)?;
    let p = SolitaryPaddle::new(a.height, a.depth)?;
    report_warnings(&w.warnings);
    if a.json {
        print_json(&json!({
            "celerity_m_s": w.celerity_m_s,
            "stroke_m": p.stroke_m,
            "duration_s": p.duration_s,
            "order": a.order,
            "decay_per_m": w.decay_per_m,
            "peak_paddle_speed_m_s": p.peak_speed_m_s(),
            "warnings": warnings_json(&w.warnings),
        }))
    } else {
        println!(
            "order {} solitary wave: c = {:.5} m/s; Goring paddle stroke {:.5} m over {:.4} s",
            a.order, w.celerity_m_s, p.stroke_m, p.duration_s
        );
        Ok(())
    }
}

fn elliptic(a: EllipticArgs) -> Result<(), CliError> {
    if !a.u.is_finite() {
        return Err(CliError::input(format!("--u: must be finite, got {}", a.u)));
    }
    if !(a.m.is_finite() && (0.0..=1.0).contains(&a.m)) {
        return Err(CliError::input(format!(
            "--m: the parameter m must lie in [0, 1], got {}",
            a.m
        )));
    }
    let j = elliptic::jacobi(a.u, a.m)?;
    let k = elliptic::ellipk(a.m)?;
    let e = elliptic::ellipe(a.m)?;
    if a.json {
        // K is infinite at m = 1: JSON has no infinity, so it is written as null.
        let kv = if k.is_finite() { json!(k) } else { json!(null) };
        print_json(&json!({ "sn": j.sn, "cn": j.cn, "dn": j.dn, "K": kv, "E": e }))
    } else {
        println!(
            "sn = {:.17e}, cn = {:.17e}, dn = {:.17e}, K = {:.17e}, E = {:.17e}",
            j.sn, j.cn, j.dn, k, e
        );
        Ok(())
    }
}
