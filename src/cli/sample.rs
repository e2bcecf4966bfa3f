//! `surfbreak sample` (CONTRACT.md, stage commands).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use surfbreak::bathymetry::read_grid;
use surfbreak::io::Table;

use super::CliError;
use super::common::print_json;

/// Arguments of `surfbreak sample`.
#[derive(Debug, Args)]
pub struct SampleArgs {
    /// Grid file: .nc, .asc or .csv.
    #[arg(long, value_name = "GRID")]
    pub grid: PathBuf,
    /// Points CSV with a header `x,y`.
    #[arg(long, value_name = "FILE.csv")]
    pub points: PathBuf,
    /// Print one JSON object on stdout instead of CSV: `points` (`x`, `y`, `elevation` or
    /// null), `nx`, `ny`, `dx_m`, `dy_m`, `coordinate_system`, `projection_note`.
    #[arg(long)]
    pub json: bool,
}

/// `surfbreak sample`: bilinear elevation at each point (CONTRACT.md); empty outside the grid
/// or where a node that carries weight is no-data.
pub fn sample(args: SampleArgs) -> Result<(), CliError> {
    let grid = read_grid(&args.grid)?;
    if let Some(note) = &grid.crs.projection_note {
        eprintln!("surfbreak sample: {note}");
    }
    let table = Table::read(&args.points)?;
    let cx = table.require(&["x", "x_m"])?;
    let cy = table.require(&["y", "y_m"])?;
    let mut rows = Vec::with_capacity(table.len());
    for r in 0..table.len() {
        let x = table.f64(r, cx)?;
        let y = table.f64(r, cy)?;
        rows.push((x, y, grid.sample(x, y)));
    }
    let outside = rows.iter().filter(|r| r.2.is_none()).count();
    eprintln!(
        "surfbreak sample: {} points from {} ({} x {} nodes); {outside} outside the grid or on no-data",
        rows.len(),
        args.grid.display(),
        grid.nx(),
        grid.ny()
    );
    if args.json {
        let points: Vec<serde_json::Value> = rows
            .iter()
            .map(|&(x, y, z)| serde_json::json!({ "x": x, "y": y, "elevation": z }))
            .collect();
        return print_json(&serde_json::json!({
            "points": points,
            "nx": grid.nx(),
            "ny": grid.ny(),
            "dx_m": grid.dx_m,
            "dy_m": grid.dy_m,
            "coordinate_system": grid.crs.name,
            "projection_note": grid.crs.projection_note,
        }));
    }
    let mut out = String::from("x,y,elevation\n");
    for (x, y, z) in rows {
        match z {
            Some(z) => {
                let _ = writeln!(out, "{x},{y},{z}");
            }
            None => {
                let _ = writeln!(out, "{x},{y},");
            }
        }
    }
    std::io::stdout()
        .lock()
        .write_all(out.as_bytes())
        .map_err(|e| CliError::failed(format!("cannot write to stdout: {e}")))
}
