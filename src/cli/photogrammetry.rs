//! `surfbreak resect`, `project` and `rectify` (CONTRACT.md, stage commands).

use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::Vector3;
use surfbreak::io::Table;
use surfbreak::photogrammetry::{
    self as photo, ControlPoint, PhotogrammetryError, ResectParams, RobustLoss, Surface,
    pose_file::{read_pose, resection_json},
    read_camera,
    rectify::Orthogonal,
    rectify_point,
};

use super::CliError;
use super::common::print_json;

/// Arguments of `surfbreak resect`.
#[derive(Debug, Args)]
pub struct ResectArgs {
    /// Ground control points CSV `id,u_px,v_px,x_m,y_m,z_m`.
    #[arg(long)]
    pub gcp: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// Fix the camera position at X,Y,Z and solve the orientation only.
    #[arg(
        long = "fix-position",
        value_name = "X,Y,Z",
        allow_hyphen_values = true
    )]
    pub fix_position: Option<String>,
    /// Standard deviation of the fixed position, m: one value or SX,SY,SZ (propagated into
    /// the orientation's covariance).
    #[arg(
        long = "position-sigma",
        value_name = "S|SX,SY,SZ",
        requires = "fix_position"
    )]
    pub position_sigma: Option<String>,
    /// Robust loss: none, huber or cauchy.
    #[arg(long, default_value = "none")]
    pub robust: String,
    /// Pixel-noise scale for the robust weights, px (default: estimated from the residuals).
    #[arg(long = "robust-scale")]
    pub robust_scale: Option<f64>,
    /// Also write the pose JSON to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout (the pose; it is printed in any case).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `surfbreak project`.
#[derive(Debug, Args)]
pub struct ProjectArgs {
    /// Pose JSON from `resect`.
    #[arg(long)]
    pub pose: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// World points CSV `x_m,y_m,z_m` (optional `id`).
    #[arg(long)]
    pub points: PathBuf,
    /// Output CSV (default: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `surfbreak rectify`.
#[derive(Debug, Args)]
pub struct RectifyArgs {
    /// Pose JSON from `resect`.
    #[arg(long)]
    pub pose: PathBuf,
    /// Camera TOML.
    #[arg(long)]
    pub camera: PathBuf,
    /// Image points CSV `id,u_px,v_px`.
    #[arg(long)]
    pub points: PathBuf,
    /// Rectify onto the horizontal plane z = M.
    #[arg(long = "plane-z", allow_hyphen_values = true)]
    pub plane_z: Option<f64>,
    /// Rectify onto the vertical surface through this orthogonal CSV.
    #[arg(long)]
    pub orthogonal: Option<PathBuf>,
    /// Output CSV (default: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Standard deviation of each digitised pixel coordinate, px (for the uncertainty columns).
    #[arg(long = "pixel-sigma", default_value_t = 1.0)]
    pub pixel_sigma: f64,
}

fn parse_triple(text: &str, what: &str) -> Result<[f64; 3], CliError> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| CliError::input(format!("{what}: expected X,Y,Z numbers, got {text:?}")))?;
    if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
        return Err(CliError::input(format!(
            "{what}: expected three finite numbers X,Y,Z, got {text:?}"
        )));
    }
    Ok([v[0], v[1], v[2]])
}

/// Read a GCP CSV `id,u_px,v_px,x_m,y_m,z_m`; duplicate ids are reported with their lines.
fn read_gcps(path: &Path) -> Result<Vec<ControlPoint>, CliError> {
    let t = Table::read(path)?;
    let ci = t.require(&["id"])?;
    let cu = t.require(&["u_px", "u"])?;
    let cv = t.require(&["v_px", "v"])?;
    let cx = t.require(&["x_m", "x"])?;
    let cy = t.require(&["y_m", "y"])?;
    let cz = t.require(&["z_m", "z"])?;
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut out = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let id = t.text(r, ci).to_string();
        if id.is_empty() {
            return Err(t.error_at(r, "empty id").into());
        }
        if let Some(first) = seen.insert(id.clone(), t.line(r)) {
            return Err(t
                .error_at(
                    r,
                    format!("duplicate control point id {id:?} (first on line {first})"),
                )
                .into());
        }
        out.push(ControlPoint {
            id,
            pixel: [t.f64(r, cu)?, t.f64(r, cv)?],
            world_m: [t.f64(r, cx)?, t.f64(r, cy)?, t.f64(r, cz)?],
        });
    }
    Ok(out)
}

/// Write CSV text to a file (atomically) or stdout.
fn emit(out: Option<&Path>, text: &str) -> Result<(), CliError> {
    match out {
        Some(p) => surfbreak::output::write_atomic(p, text.as_bytes())?,
        None => {
            let mut so = std::io::stdout().lock();
            so.write_all(text.as_bytes())
                .map_err(|e| CliError::failed(format!("stdout: {e}")))?;
        }
    }
    Ok(())
}

/// `surfbreak resect`.
pub fn resect(args: ResectArgs) -> Result<(), CliError> {
    let (camera, guess) = read_camera(&args.camera)?;
    let gcps = read_gcps(&args.gcp)?;
    let fixed = args
        .fix_position
        .as_deref()
        .map(|t| parse_triple(t, "--fix-position"))
        .transpose()?;
    let sigma = match args.position_sigma.as_deref() {
        None => None,
        Some(t) if !t.contains(',') => {
            let s: f64 = t.trim().parse().map_err(|_| {
                CliError::input(format!("--position-sigma: expected a number, got {t:?}"))
            })?;
            Some([s; 3])
        }
        Some(t) => Some(parse_triple(t, "--position-sigma")?),
    };
    if let Some(s) = sigma
        && s.iter().any(|v| !(v.is_finite() && *v >= 0.0))
    {
        return Err(CliError::input(
            "--position-sigma: expected non-negative values",
        ));
    }
    let robust = match args.robust.to_ascii_lowercase().as_str() {
        "none" => RobustLoss::None,
        "huber" => RobustLoss::Huber,
        "cauchy" => RobustLoss::Cauchy,
        other => {
            return Err(CliError::input(format!(
                "--robust: expected none, huber or cauchy, got {other:?}"
            )));
        }
    };
    if let Some(s) = args.robust_scale
        && !(s.is_finite() && s > 0.0)
    {
        return Err(CliError::input(
            "--robust-scale: expected a positive number of pixels",
        ));
    }
    let params = ResectParams {
        robust,
        robust_scale_px: args.robust_scale,
        fixed_position_m: fixed,
        fixed_position_sigma_m: sigma,
        guess,
    };
    let file = args.gcp.display().to_string();
    let r = photo::resect(&camera, &gcps, &params).map_err(|e| match e {
        PhotogrammetryError::InvalidInput { field, message } => {
            CliError::input(format!("{file}: {field}: {message}"))
        }
        other => CliError::from(other),
    })?;
    let value = resection_json(&r, &gcps);
    if let Some(out) = &args.out {
        let text = serde_json::to_string_pretty(&value)
            .map_err(|e| CliError::failed(format!("could not encode JSON: {e}")))?;
        surfbreak::output::write_atomic(out, format!("{text}\n").as_bytes())?;
    }
    if !args.json {
        let p = &r.pose;
        eprintln!(
            "resect: {} points, camera at ({:.2}, {:.2}, {:.2}) m +- ({:.2}, {:.2}, {:.2}), \
             omega {:.3} phi {:.3} kappa {:.3} deg, rms {:.2} px, condition {:.3e}",
            r.n_points,
            p.position_m.x,
            p.position_m.y,
            p.position_m.z,
            r.sigma[0],
            r.sigma[1],
            r.sigma[2],
            p.omega_rad.to_degrees(),
            p.phi_rad.to_degrees(),
            p.kappa_rad.to_degrees(),
            r.rms_px,
            r.condition_number
        );
        for w in &r.warnings {
            eprintln!("resect: warning: {w}");
        }
    }
    print_json(&value)
}

/// `surfbreak project`.
pub fn project(args: ProjectArgs) -> Result<(), CliError> {
    let (camera, _) = read_camera(&args.camera)?;
    let pose = read_pose(&args.pose)?.pose;
    let t = Table::read(&args.points)?;
    let ci = t.column("id");
    let cx = t.require(&["x_m", "x"])?;
    let cy = t.require(&["y_m", "y"])?;
    let cz = t.require(&["z_m", "z"])?;
    let mut s = String::new();
    if ci.is_some() {
        s.push_str("id,");
    }
    s.push_str("x_m,y_m,z_m,u_px,v_px,in_frame\n");
    let mut behind = 0;
    for r in 0..t.len() {
        let w = Vector3::new(t.f64(r, cx)?, t.f64(r, cy)?, t.f64(r, cz)?);
        if let Some(c) = ci {
            let _ = write!(s, "{},", t.text(r, c));
        }
        let _ = write!(s, "{},{},{},", w.x, w.y, w.z);
        match pose.project(&w, camera.focal_px) {
            Some(xy) => {
                let px = camera.ideal_to_pixel(xy);
                let _ = writeln!(
                    s,
                    "{},{},{}",
                    px[0],
                    px[1],
                    u8::from(camera.in_frame(px[0], px[1]))
                );
            }
            None => {
                behind += 1;
                s.push_str(",,0\n");
            }
        }
    }
    if behind > 0 {
        eprintln!("project: {behind} point(s) behind the camera (empty u_px, v_px)");
    }
    emit(args.out.as_deref(), &s)
}

/// `surfbreak rectify`.
pub fn rectify(args: RectifyArgs) -> Result<(), CliError> {
    let (camera, _) = read_camera(&args.camera)?;
    let rec = read_pose(&args.pose)?;
    if !(args.pixel_sigma.is_finite() && args.pixel_sigma >= 0.0) {
        return Err(CliError::input(
            "--pixel-sigma: expected a non-negative number",
        ));
    }
    let surface = match (args.plane_z, &args.orthogonal) {
        (Some(z), None) if z.is_finite() => Surface::Plane { z_m: z },
        (None, Some(p)) => Surface::Orthogonal(Orthogonal::read(p)?),
        (Some(_), Some(_)) => {
            return Err(CliError::input(
                "give either --plane-z or --orthogonal, not both",
            ));
        }
        (Some(z), None) => return Err(CliError::input(format!("--plane-z: not finite: {z}"))),
        (None, None) => return Err(CliError::input("give --plane-z M or --orthogonal FILE.csv")),
    };
    let ortho = matches!(surface, Surface::Orthogonal(_));
    let t = Table::read(&args.points)?;
    let ci = t.require(&["id"])?;
    let cu = t.require(&["u_px", "u"])?;
    let cv = t.require(&["v_px", "v"])?;
    let mut s = String::from(if ortho {
        "id,x_m,y_m,z_m,s_m,sigma_x_m,sigma_y_m,sigma_z_m,sigma_s_m\n"
    } else {
        "id,x_m,y_m,z_m,sigma_x_m,sigma_y_m,sigma_z_m\n"
    });
    let mut missed = 0;
    for r in 0..t.len() {
        let id = t.text(r, ci);
        let px = [t.f64(r, cu)?, t.f64(r, cv)?];
        if !camera.in_frame(px[0], px[1]) {
            return Err(t
                .error_at(
                    r,
                    format!(
                        "image point {id:?} at ({}, {}) lies outside the {} x {} px frame",
                        px[0], px[1], camera.width_px, camera.height_px
                    ),
                )
                .into());
        }
        match rectify_point(
            &camera,
            &rec.pose,
            rec.covariance.as_ref(),
            px,
            args.pixel_sigma,
            &surface,
        ) {
            Ok(q) => {
                let sg = q.sigma_m();
                let w = q.world_m;
                if ortho {
                    let _ = writeln!(
                        s,
                        "{id},{},{},{},{},{},{},{},{}",
                        w[0],
                        w[1],
                        w[2],
                        q.s_m.unwrap_or(f64::NAN),
                        sg[0],
                        sg[1],
                        sg[2],
                        q.sigma_s_m.unwrap_or(f64::NAN)
                    );
                } else {
                    let _ = writeln!(
                        s,
                        "{id},{},{},{},{},{},{}",
                        w[0], w[1], w[2], sg[0], sg[1], sg[2]
                    );
                }
            }
            Err(PhotogrammetryError::Failed(msg)) => {
                missed += 1;
                eprintln!("rectify: {id}: {msg}");
                s.push_str(id);
                s.push_str(if ortho { ",,,,,,,,\n" } else { ",,,,,,\n" });
            }
            Err(e) => return Err(e.into()),
        }
    }
    if missed > 0 && missed == t.len() {
        return Err(CliError::failed(format!(
            "rectify: no ray met the surface ({missed} points)"
        )));
    }
    emit(args.out.as_deref(), &s)
}
