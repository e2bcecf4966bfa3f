//! Regenerate the default site in `data/`: the SYNTHETIC Whangamata-like ebb-tidal delta.
//!
//! ```sh
//! cargo run --release --example make_default_site
//! ```
//!
//! Writes `data/whangamata_soundings.csv` (the simulated survey, deterministic) and then grids
//! exactly that file at 10 m onto `data/whangamata_grid.nc` (CF NetCDF). See `data/README.md`.

use std::path::Path;
use std::process::ExitCode;

use surfbreak::bathymetry::{
    self, Bounds, CoordinateSystem, DEFAULT_SITE_COMMAND, GridAttributes, GridParams,
    SyntheticDelta,
};

fn main() -> ExitCode {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let csv_path = data.join("whangamata_soundings.csv");
    let nc_path = data.join("whangamata_grid.nc");

    /* Survey */
    let csv = SyntheticDelta::default_soundings_csv();
    if let Err(e) = surfbreak::output::write_atomic(&csv_path, csv.as_bytes()) {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    eprintln!("wrote {} ({} bytes)", csv_path.display(), csv.len());

    /* Grid */
    let site = SyntheticDelta::default();
    let soundings = match bathymetry::read_soundings(&csv_path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let params = GridParams {
        cell_m: 10.0,
        bounds: Some(Bounds {
            xmin_m: 0.0,
            ymin_m: 0.0,
            xmax_m: site.x_sea_m,
            ymax_m: site.y_max_m,
        }),
        ..GridParams::default()
    };
    let mut gridded = match bathymetry::grid_soundings(&soundings, &params) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    gridded.grid.crs = CoordinateSystem {
        name: "local projected metres of the synthetic Whangamata-like site (x east, y north)"
            .into(),
        projection_note: None,
    };
    let r = &gridded.report;
    eprintln!(
        "gridded {} soundings onto {} x {} nodes at {} m: {} interpolated, {} extrapolated, {} no-data",
        r.soundings,
        r.nx,
        r.ny,
        r.cell_m,
        r.interpolated_cells,
        r.extrapolated_cells,
        r.nodata_cells
    );
    let attrs = GridAttributes {
        title: "Whangamata-like ebb-tidal delta (SYNTHETIC: not field data)".into(),
        source: format!(
            "SYNTHETIC site: surfbreak::bathymetry::SyntheticDelta (default geometry), surveyed by SyntheticDelta::survey (default SurveyPlan, seed 2005), gridded linearly on a Delaunay triangulation at 10 m; regenerate with `{DEFAULT_SITE_COMMAND}`"
        ),
        history: format!(
            "{} interpolated, {} extrapolated, {} no-data nodes (outside the soundings' hull or in Delaunay triangles with an edge over {:.1} m); elevation m relative to MHW, positive up",
            r.interpolated_cells, r.extrapolated_cells, r.nodata_cells, r.max_edge_m
        ),
    };
    match bathymetry::write_grid(&nc_path, &gridded.grid, &attrs) {
        Ok(()) => {
            eprintln!("wrote {}", nc_path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("soundings written, but the grid was NOT written: {e}");
            ExitCode::FAILURE
        }
    }
}
