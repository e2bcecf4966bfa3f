//! `surfbreak surface` (CONTRACT.md, stage commands).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use serde_json::{Value, json};
use surfbreak::barrel::BarrelFitParams;
use surfbreak::output::write_atomic;
use surfbreak::surface::{SurfaceMethod, SurfaceParams, analyse_run};

use super::CliError;
use super::barrel::barrel_json;
use super::common::print_json;

/// Arguments of `surfbreak surface`.
#[derive(Debug, Args)]
pub struct SurfaceArgs {
    /// An SPH run directory (with frames/).
    #[arg(long)]
    pub run: PathBuf,
    /// Output directory (default: the run directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How to find the surface: contour (colour field + marching squares, sees overturning)
    /// or bins (the study's highest particle per bin).
    #[arg(long, default_value = "contour")]
    pub method: String,
    /// Bin width of the bins method, m.
    #[arg(long, default_value_t = 0.1)]
    pub bin: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak surface`.
pub fn run(args: SurfaceArgs) -> Result<(), CliError> {
    let method = match args.method.as_str() {
        "contour" => SurfaceMethod::Contour,
        "bins" => SurfaceMethod::Bins,
        m => {
            return Err(CliError::input(format!(
                "--method: expected contour or bins, got {m:?}"
            )));
        }
    };
    if !(args.bin.is_finite() && args.bin > 0.0) {
        return Err(CliError::input(format!(
            "--bin: expected a positive width in metres, got {}",
            args.bin
        )));
    }
    let params = SurfaceParams {
        bin_m: args.bin,
        ..SurfaceParams::default()
    };
    let out = args.out.clone().unwrap_or_else(|| args.run.clone());
    let res = analyse_run(&args.run, method, &params, &BarrelFitParams::default())?;
    eprintln!(
        "surface: {} frames from {}",
        res.frames.len(),
        args.run.display()
    );

    // Polylines.
    let mut s = String::from(
        "# free-surface polylines (colour field 1/2 contour); closed=1 for a whole ring, hole=1 for an air pocket\nframe,t_s,ring,x_m,z_m,closed,hole\n",
    );
    for f in &res.frames {
        for (i, l) in f.lines.iter().enumerate() {
            for p in &l.points {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{},{},{}",
                    f.frame, f.t_s, i, p[0], p[1], l.closed as u8, l.hole as u8
                );
            }
        }
    }
    write_atomic(out.join("surface.csv"), s.as_bytes())?;

    // Crest track.
    let mut s = String::from(
        "frame,t_s,crest_x_m,crest_z_m,trough_x_m,trough_z_m,wave_height_m,overturned,cavity\n",
    );
    for f in &res.frames {
        if let Some(m) = &f.measures {
            let cavity = match &m.cavity {
                Some(c) if c.closed => "closed",
                Some(_) => "open",
                None => "",
            };
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{}",
                f.frame,
                f.t_s,
                m.crest[0],
                m.crest[1],
                m.trough[0],
                m.trough[1],
                m.wave_height_m,
                m.overturning.is_some() as u8,
                cavity
            );
        }
    }
    write_atomic(out.join("crest_track.csv"), s.as_bytes())?;

    // First overturning.
    let mut s = String::from(
        "frame,t_s,crest_x_m,crest_z_m,wave_height_m,overhang_start_x_m,overhang_end_x_m,lip_length_m\n",
    );
    let mut broke = json!({"broke": false, "break_t_s": null, "break_x_m": null});
    let mut break_height = None;
    if let Some(i) = res.first_overturning {
        let f = &res.frames[i];
        if let Some(m) = &f.measures
            && let Some(o) = &m.overturning
        {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{}",
                f.frame,
                f.t_s,
                m.crest[0],
                m.crest[1],
                m.wave_height_m,
                o.x_start_m,
                o.x_end_m,
                o.lip_length_m
            );
            broke = json!({
                "broke": true,
                "break_t_s": f.t_s,
                "break_x_m": m.crest[0],
                "break_frame": f.frame,
                "break_height_m": m.wave_height_m,
                "overhang_start_x_m": o.x_start_m,
                "overhang_end_x_m": o.x_end_m,
            });
            break_height = Some(m.wave_height_m);
        }
    }
    write_atomic(out.join("overturning.csv"), s.as_bytes())?;

    let mut barrel = Value::Null;
    if let (Some(fit), Some(i)) = (&res.barrel, res.barrel_frame) {
        let f = &res.frames[i];
        let c = f.measures.as_ref().and_then(|m| m.cavity.as_ref());
        let mut s = String::from("x_m,z_m\n");
        for p in c.map(|c| c.points.as_slice()).unwrap_or(&[]) {
            let _ = writeln!(s, "{},{}", p[0], p[1]);
        }
        write_atomic(out.join("barrel_points.csv"), s.as_bytes())?;
        let mut b = barrel_json(fit, break_height);
        b["frame"] = json!(f.frame);
        b["t_s"] = json!(f.t_s);
        b["cavity"] = json!(if c.is_some_and(|c| c.closed) {
            "closed"
        } else {
            "open"
        });
        if let Some(g) = &res.barrel_agreement {
            b["loop_covered"] = json!(g.loop_covered);
            b["points_on_loop"] = json!(g.points_on_loop);
        }
        if let Some(k) = &res.barrel_checks {
            let (lo, hi) = k.range(fit.l_over_w);
            b["checks"] = json!({
                "l_over_w_grid_shifted": k.l_over_w_grid_shifted,
                "l_over_w_previous_frame": k.l_over_w_previous_frame,
                "l_over_w_next_frame": k.l_over_w_next_frame,
                "l_over_w_lo": lo,
                "l_over_w_hi": hi,
                "passed": k.passed().len(),
            });
        }
        barrel = b;
    }
    if let Some(note) = &res.barrel_note {
        eprintln!("surface: no barrel fitted: {note}");
    }
    broke["barrel"] = barrel;
    broke["barrel_note"] = json!(res.barrel_note);
    broke["frames"] = json!(res.frames.len());
    if args.json {
        print_json(&broke)
    } else {
        if broke["broke"] == json!(true) {
            println!(
                "first overturning at t = {} s, x = {} m",
                broke["break_t_s"], broke["break_x_m"]
            );
        } else {
            println!("no overturning in {} frames", res.frames.len());
        }
        if !broke["barrel"].is_null() {
            println!(
                "barrel: length {} m, width {} m, theta {} deg",
                broke["barrel"]["length_m"],
                broke["barrel"]["width_m"],
                broke["barrel"]["theta_deg"]
            );
            if let (Some(fit), Some(k)) = (&res.barrel, &res.barrel_checks) {
                let (lo, hi) = k.range(fit.l_over_w);
                println!(
                    "barrel l/w {:.3}: {:.3} to {:.3} over the {} of 3 checks that pass \
                     (grid half a cell off, frames before and after)",
                    fit.l_over_w,
                    lo,
                    hi,
                    k.passed().len()
                );
            }
        }
        println!(
            "wrote surface.csv, crest_track.csv, overturning.csv in {}",
            out.display()
        );
        Ok(())
    }
}
