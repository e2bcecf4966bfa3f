//! `summary.csv`: one row per scenario (CONTRACT.md, pipeline), and the comparison with the
//! field barrel table and Mead and Black's regression (BRIEF eq. 28).
//!
//! A value that does not exist (a scenario not simulated, a wave that did not break, a stage
//! that failed) is an empty field, and the row's `status` and `diagnosis` say why: no `NaN` is
//! ever written. A computed value that comes out non-finite is also written empty, with a note
//! in `diagnosis`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::PipelineError;
use crate::io::Table;

/// One scenario's row of `summary.csv`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SummaryRow {
    /// Scenario name, e.g. `H2.0_T13_D80`.
    pub scenario: String,
    /// Position in the swell matrix (height, then period, then direction).
    pub index: usize,
    /// Offshore wave height, m.
    pub height_m: f64,
    /// Period, s.
    pub period_s: f64,
    /// Nautical direction the swell comes from, degrees.
    pub direction_deg: f64,
    /// Water level above the datum, m.
    pub tide_m: f64,
    /// This swell's breaking peak (BRIEF section 3): x, m.
    pub peak_x_m: Option<f64>,
    /// Peak y, m.
    pub peak_y_m: Option<f64>,
    /// Depth at the peak, m.
    pub peak_depth_m: Option<f64>,
    /// Refracted wave height at the peak (H_b), m.
    pub peak_wave_height_m: Option<f64>,
    /// Length of the peak orthogonal (through the mean peak), m.
    pub orthogonal_length_m: Option<f64>,
    /// Distance of the mean peak along the orthogonal, m.
    pub peak_s_m: Option<f64>,
    /// Orthogonal seabed gradient at the mean peak, G of 1:G (BRIEF eq. 28).
    pub break_gradient: Option<f64>,
    /// Iribarren number at breaking, `xi_b = s / sqrt(H_b / L0)` (BRIEF eq. 7) with s = 1/G and
    /// H_b the swell's peak wave height.
    pub iribarren: Option<f64>,
    /// Breaker type of the Iribarren band (spilling, plunging, collapsing-surging).
    pub breaker_type: String,
    /// Whether the scenario went on to SPH (`run`, `not selected`).
    pub sph: String,
    /// SPH: whether the wave overturned.
    pub sim_broke: Option<bool>,
    /// SPH: crest x at the first overturning, m (the case's coordinates).
    pub sim_break_x_m: Option<f64>,
    /// SPH: still-water depth at the break, m (from the case).
    pub sim_break_depth_m: Option<f64>,
    /// SPH: wave height at breaking, m (the case's breaking crest; else the crest-to-trough
    /// height of the first overturned frame).
    pub sim_height_m: Option<f64>,
    /// Fitted barrel length l, m (BRIEF eq. 27).
    pub sim_l_m: Option<f64>,
    /// Fitted barrel width w, m.
    pub sim_w_m: Option<f64>,
    /// Vortex angle theta, degrees (acute, 0-90).
    pub sim_theta_deg: Option<f64>,
    /// l/w.
    pub sim_l_over_w: Option<f64>,
    /// l/H.
    pub sim_l_over_h: Option<f64>,
    /// w/H.
    pub sim_w_over_h: Option<f64>,
    /// RMS distance of the barrel points from the fitted cubic, m.
    pub sim_fit_rms_m: Option<f64>,
    /// Field barrels: mean l/w.
    pub field_l_over_w_mean: Option<f64>,
    /// Field barrels: smallest l/w.
    pub field_l_over_w_min: Option<f64>,
    /// Field barrels: largest l/w.
    pub field_l_over_w_max: Option<f64>,
    /// Field barrels: mean theta, degrees.
    pub field_theta_deg_mean: Option<f64>,
    /// Field barrels: smallest theta, degrees.
    pub field_theta_deg_min: Option<f64>,
    /// Field barrels: largest theta, degrees.
    pub field_theta_deg_max: Option<f64>,
    /// Whether the simulated l/w lies within the field range.
    pub sim_l_over_w_in_field_range: Option<bool>,
    /// Whether the simulated theta lies within the field range.
    pub sim_theta_in_field_range: Option<bool>,
    /// Fraction of the fitted loop's arc near a barrel point ([`crate::barrel::loop_agreement`]).
    pub sim_loop_covered: Option<f64>,
    /// Fraction of the barrel points near the fitted loop.
    pub sim_points_on_loop: Option<f64>,
    /// Smallest l/w over the barrel and its checks that passed (the grid half a cell off, the
    /// frames before and after: [`crate::surface::run::BarrelChecks`]).
    pub sim_l_over_w_lo: Option<f64>,
    /// Largest l/w over the barrel and its checks that passed.
    pub sim_l_over_w_hi: Option<f64>,
    /// How many of the three checks passed (0 to 3).
    pub sim_l_over_w_checks: Option<usize>,
    /// Mead and Black's l/w for `break_gradient` (BRIEF eq. 28): a reference, not a truth.
    pub mead_black_l_over_w: Option<f64>,
    /// `ok` (every stage, barrel fitted), `no-barrel` (overturned, no fit), `no-break` (SPH ran,
    /// no overturning), `profile-only` (not simulated) or `failed`.
    pub status: String,
    /// Why values are missing or what failed (stage and error).
    pub diagnosis: String,
    /// Compute time of this scenario's stages (as recorded when each was computed), s.
    pub runtime_s: f64,
}

/// The columns of `summary.csv`, CONTRACT.md's first.
pub const COLUMNS: &[&str] = &[
    "scenario",
    "height_m",
    "period_s",
    "direction_deg",
    "tide_m",
    "peak_x_m",
    "peak_y_m",
    "peak_depth_m",
    "iribarren",
    "breaker_type",
    "sim_height_m",
    "sim_l_m",
    "sim_w_m",
    "sim_theta_deg",
    "sim_l_over_w",
    "field_l_over_w_mean",
    "field_l_over_w_min",
    "field_l_over_w_max",
    "runtime_s",
    "status",
    "diagnosis",
    "peak_wave_height_m",
    "orthogonal_length_m",
    "peak_s_m",
    "break_gradient",
    "mead_black_l_over_w",
    "sph",
    "sim_broke",
    "sim_break_x_m",
    "sim_break_depth_m",
    "sim_l_over_h",
    "sim_w_over_h",
    "sim_fit_rms_m",
    "field_theta_deg_mean",
    "field_theta_deg_min",
    "field_theta_deg_max",
    "sim_l_over_w_in_field_range",
    "sim_theta_in_field_range",
    "sim_loop_covered",
    "sim_points_on_loop",
    "sim_l_over_w_lo",
    "sim_l_over_w_hi",
    "sim_l_over_w_checks",
];

fn num(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x}"),
        _ => String::new(),
    }
}

fn flag(v: Option<bool>) -> String {
    v.map(|b| b.to_string()).unwrap_or_default()
}

impl SummaryRow {
    /// The row's fields in [`COLUMNS`] order.
    pub fn fields(&self) -> Vec<String> {
        vec![
            self.scenario.clone(),
            num(Some(self.height_m)),
            num(Some(self.period_s)),
            num(Some(self.direction_deg)),
            num(Some(self.tide_m)),
            num(self.peak_x_m),
            num(self.peak_y_m),
            num(self.peak_depth_m),
            num(self.iribarren),
            self.breaker_type.clone(),
            num(self.sim_height_m),
            num(self.sim_l_m),
            num(self.sim_w_m),
            num(self.sim_theta_deg),
            num(self.sim_l_over_w),
            num(self.field_l_over_w_mean),
            num(self.field_l_over_w_min),
            num(self.field_l_over_w_max),
            format!("{:.3}", self.runtime_s),
            self.status.clone(),
            self.diagnosis.clone(),
            num(self.peak_wave_height_m),
            num(self.orthogonal_length_m),
            num(self.peak_s_m),
            num(self.break_gradient),
            num(self.mead_black_l_over_w),
            self.sph.clone(),
            flag(self.sim_broke),
            num(self.sim_break_x_m),
            num(self.sim_break_depth_m),
            num(self.sim_l_over_h),
            num(self.sim_w_over_h),
            num(self.sim_fit_rms_m),
            num(self.field_theta_deg_mean),
            num(self.field_theta_deg_min),
            num(self.field_theta_deg_max),
            flag(self.sim_l_over_w_in_field_range),
            flag(self.sim_theta_in_field_range),
            num(self.sim_loop_covered),
            num(self.sim_points_on_loop),
            num(self.sim_l_over_w_lo),
            num(self.sim_l_over_w_hi),
            self.sim_l_over_w_checks
                .map_or(String::new(), |n| n.to_string()),
        ]
    }

    /// Add a note to the diagnosis.
    pub fn note(&mut self, text: impl AsRef<str>) {
        if !self.diagnosis.is_empty() {
            self.diagnosis.push_str("; ");
        }
        self.diagnosis.push_str(text.as_ref());
    }

    /// `Some(v)` for a finite value; `None` with a note naming the quantity otherwise.
    pub fn finite(&mut self, name: &str, v: f64) -> Option<f64> {
        if v.is_finite() {
            Some(v)
        } else {
            self.note(format!("{name} came out non-finite ({v})"));
            None
        }
    }

    /// Fill the field columns and the comparisons from the field statistics.
    pub fn compare_with_field(&mut self, field: Option<&FieldStats>) {
        if let Some(g) = self.break_gradient {
            self.mead_black_l_over_w = crate::barrel::mead_black_l_over_w(g).ok();
        }
        let Some(f) = field else {
            return;
        };
        self.field_l_over_w_mean = Some(f.l_over_w.mean);
        self.field_l_over_w_min = Some(f.l_over_w.min);
        self.field_l_over_w_max = Some(f.l_over_w.max);
        self.field_theta_deg_mean = Some(f.theta_deg.mean);
        self.field_theta_deg_min = Some(f.theta_deg.min);
        self.field_theta_deg_max = Some(f.theta_deg.max);
        self.sim_l_over_w_in_field_range = self.sim_l_over_w.map(|v| f.l_over_w.contains(v));
        self.sim_theta_in_field_range = self.sim_theta_deg.map(|v| f.theta_deg.contains(v));
    }
}

/// `summary.csv` text (RFC 4180 quoting where a diagnosis holds commas or quotes).
pub fn summary_csv(rows: &[SummaryRow]) -> String {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = w.write_record(COLUMNS);
    for r in rows {
        let _ = w.write_record(r.fields());
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// Mean, smallest and largest of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Mean.
    pub mean: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Range {
    /// Of a non-empty sample.
    pub fn of(v: &[f64]) -> Option<Self> {
        (!v.is_empty()).then(|| Range {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            min: v.iter().copied().fold(f64::INFINITY, f64::min),
            max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }

    /// Whether `v` is within [min, max].
    pub fn contains(&self, v: f64) -> bool {
        (self.min..=self.max).contains(&v)
    }
}

/// One field barrel of the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldBarrelRow {
    /// Wave number.
    pub wave: String,
    /// Wave height, m.
    pub height_m: f64,
    /// Barrel length, m.
    pub l_m: f64,
    /// Barrel width, m.
    pub w_m: f64,
    /// Vortex angle, degrees.
    pub theta_deg: f64,
    /// l/w.
    pub l_over_w: f64,
}

/// The field barrel table and its statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldStats {
    /// The table file.
    pub path: PathBuf,
    /// Its barrels.
    pub barrels: Vec<FieldBarrelRow>,
    /// l/w.
    pub l_over_w: Range,
    /// theta, degrees.
    pub theta_deg: Range,
    /// H, m.
    pub height_m: Range,
}

/// Read a field barrel table (`wave, height_m, w_m, l_m, theta_deg, l_over_w`, as
/// `data/field/rectified/<option>/barrels.csv`); errors name the file, line and column.
pub fn read_field_table(path: &Path) -> Result<FieldStats, PipelineError> {
    let t = Table::read(path).map_err(|e| PipelineError::Stage {
        stage: "field table".into(),
        source: Box::new(e.into()),
    })?;
    let err = |e: crate::io::TableError| PipelineError::Stage {
        stage: "field table".into(),
        source: Box::new(e.into()),
    };
    let wave = t.require(&["wave"]).map_err(err)?;
    let h = t.require(&["height_m"]).map_err(err)?;
    let l = t.require(&["l_m"]).map_err(err)?;
    let w = t.require(&["w_m"]).map_err(err)?;
    let th = t.require(&["theta_deg"]).map_err(err)?;
    let lw = t.require(&["l_over_w"]).map_err(err)?;
    let mut barrels = Vec::new();
    for r in 0..t.len() {
        barrels.push(FieldBarrelRow {
            wave: t.text(r, wave).to_string(),
            height_m: t.f64(r, h).map_err(err)?,
            l_m: t.f64(r, l).map_err(err)?,
            w_m: t.f64(r, w).map_err(err)?,
            theta_deg: t.f64(r, th).map_err(err)?,
            l_over_w: t.f64(r, lw).map_err(err)?,
        });
    }
    let col = |f: fn(&FieldBarrelRow) -> f64| barrels.iter().map(f).collect::<Vec<_>>();
    let (Some(lwr), Some(thr), Some(hr)) = (
        Range::of(&col(|b| b.l_over_w)),
        Range::of(&col(|b| b.theta_deg)),
        Range::of(&col(|b| b.height_m)),
    ) else {
        return Err(PipelineError::InvalidInput {
            field: path.display().to_string(),
            message: "the field barrel table has no rows".into(),
        });
    };
    Ok(FieldStats {
        path: path.to_path_buf(),
        barrels,
        l_over_w: lwr,
        theta_deg: thr,
        height_m: hr,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contract_columns_come_first_and_missing_values_are_empty() {
        let contract = "scenario,height_m,period_s,direction_deg,tide_m,peak_x_m,peak_y_m,peak_depth_m,iribarren,breaker_type,sim_height_m,sim_l_m,sim_w_m,sim_theta_deg,sim_l_over_w,field_l_over_w_mean,field_l_over_w_min,field_l_over_w_max,runtime_s";
        assert!(COLUMNS.join(",").starts_with(contract));
        let mut r = SummaryRow {
            scenario: "A".into(),
            status: "failed".into(),
            ..Default::default()
        };
        let v = r.finite("sim_l_m", f64::NAN);
        assert_eq!(v, None);
        r.sim_l_m = v;
        r.note("stage sph: unknown case, with a comma");
        let text = summary_csv(&[r.clone()]);
        assert!(!text.to_lowercase().contains(",nan"), "{text}");
        let mut rd = csv::Reader::from_reader(text.as_bytes());
        let rec = rd.records().next().unwrap().unwrap();
        assert_eq!(rec.len(), COLUMNS.len());
        assert_eq!(&rec[11], "");
        assert!(rec[20].contains("non-finite") && rec[20].contains("with a comma"));
        // BRIEF eq. 28 at 1:22: 0.065 * 22 + 0.821 = 2.251.
        r.break_gradient = Some(22.0);
        r.compare_with_field(None);
        assert!((r.mead_black_l_over_w.unwrap() - 2.251).abs() < 1e-12);
    }

    #[test]
    fn field_table_statistics_match_the_committed_table() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/field/rectified/mean_position/barrels.csv");
        let f = read_field_table(&p).unwrap();
        assert_eq!(f.barrels.len(), 9);
        // The table's own l/w column: 2.4961 (wave 3) to 4.1213 (wave 2).
        assert_eq!(f.l_over_w.min, 2.4961);
        assert_eq!(f.l_over_w.max, 4.1213);
        // The mean of the nine rows, by hand: 29.9298 / 9.
        assert!((f.l_over_w.mean - 29.9298 / 9.0).abs() < 1e-12);
        // Close to BRIEF section 7's field mean 3.31 (the synthetic campaign imitates it).
        assert!((f.l_over_w.mean - 3.31).abs() < 0.1);
        let mut r = SummaryRow {
            sim_l_over_w: Some(3.45),
            sim_theta_deg: Some(31.0),
            ..Default::default()
        };
        r.compare_with_field(Some(&f));
        // The study's breaking simulation (BRIEF section 7): l/w 3.45 inside the field range,
        // theta 31 degrees below it (36.84-60.16).
        assert_eq!(r.sim_l_over_w_in_field_range, Some(true));
        assert_eq!(r.sim_theta_in_field_range, Some(false));
    }
}
