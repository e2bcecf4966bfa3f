//! The pipeline file (TOML), read in two phases: [`RawPipeline`] mirrors the file and rejects
//! unknown keys by name; [`Pipeline::from_raw`] validates values and resolves paths relative to
//! the file's directory.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::PipelineError;

/// `[site]`: where the bathymetry comes from.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSite {
    /// Soundings CSV to grid (relative to the pipeline file).
    pub soundings: Option<PathBuf>,
    /// A ready grid (.nc, .asc, .csv) instead of soundings.
    pub grid: Option<PathBuf>,
    /// Cell size for gridding soundings, m (default 10).
    pub cell_m: Option<f64>,
    /// Gridding method: linear, natural or idw (default linear).
    pub method: Option<String>,
}

/// `[tide]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTide {
    /// Water level above the datum (MHW for the default site), m.
    pub level_m: f64,
}

/// `[swells]`: the swell matrix, every combination of the lists.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSwells {
    /// Offshore wave heights, m.
    pub height_m: Vec<f64>,
    /// Periods, s.
    pub period_s: Vec<f64>,
    /// Nautical directions the swell comes FROM, degrees clockwise from north.
    pub direction_deg: Vec<f64>,
}

/// The whole pipeline file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPipeline {
    /// `[site]`.
    pub site: RawSite,
    /// `[tide]` (default level 0 m).
    pub tide: Option<RawTide>,
    /// `[swells]` (default: the study's 120 swells, BRIEF section 3).
    pub swells: Option<RawSwells>,
}

/// Where the bathymetry comes from, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum SiteSource {
    /// Grid these soundings.
    Soundings {
        /// The soundings CSV.
        path: PathBuf,
        /// Cell size, m.
        cell_m: f64,
        /// Gridding method name (linear, natural, idw).
        method: String,
    },
    /// Read this grid.
    Grid(PathBuf),
}

/// One swell scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Swell {
    /// Scenario name, e.g. `H1.6_T12_D80`.
    pub name: String,
    /// Offshore wave height, m.
    pub height_m: f64,
    /// Period, s.
    pub period_s: f64,
    /// Nautical direction the swell comes FROM, degrees.
    pub direction_deg: f64,
}

/// A validated pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Pipeline {
    /// The file it was read from.
    pub path: PathBuf,
    /// The bathymetry source.
    pub site: SiteSource,
    /// Water level above the datum, m.
    pub tide_m: f64,
    /// The swell scenarios, in matrix order (height, then period, then direction).
    pub swells: Vec<Swell>,
}

impl Pipeline {
    /// Read and validate a pipeline file.
    pub fn load(path: &Path) -> Result<Self, PipelineError> {
        let text = std::fs::read_to_string(path).map_err(|e| PipelineError::InvalidInput {
            field: path.display().to_string(),
            message: format!("cannot read the pipeline file: {e}"),
        })?;
        let raw: RawPipeline = toml::from_str(&text).map_err(|e| PipelineError::InvalidInput {
            field: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_raw(raw, path)
    }

    /// Validate a raw pipeline read from `path` (paths resolve relative to its directory).
    pub fn from_raw(raw: RawPipeline, path: &Path) -> Result<Self, PipelineError> {
        let base = path.parent().unwrap_or(Path::new("."));
        let bad = |field: &str, message: String| PipelineError::InvalidInput {
            field: format!("{}: {field}", path.display()),
            message,
        };
        let site = match (&raw.site.soundings, &raw.site.grid) {
            (Some(s), None) => {
                let cell_m = raw.site.cell_m.unwrap_or(10.0);
                if !(cell_m.is_finite() && cell_m > 0.0) {
                    return Err(bad("site.cell_m", format!("must be > 0, got {cell_m}")));
                }
                let method = raw.site.method.clone().unwrap_or_else(|| "linear".into());
                if !["linear", "natural", "idw"].contains(&method.as_str()) {
                    return Err(bad(
                        "site.method",
                        format!("expected linear, natural or idw, got {method:?}"),
                    ));
                }
                SiteSource::Soundings {
                    path: base.join(s),
                    cell_m,
                    method,
                }
            }
            (None, Some(g)) => SiteSource::Grid(base.join(g)),
            _ => {
                return Err(bad(
                    "site",
                    "give exactly one of site.soundings or site.grid".into(),
                ));
            }
        };
        let tide_m = raw.tide.map(|t| t.level_m).unwrap_or(0.0);
        if !tide_m.is_finite() {
            return Err(bad("tide.level_m", "must be a finite number".into()));
        }
        let s = raw.swells.unwrap_or_else(|| RawSwells {
            height_m: vec![1.0, 1.2, 1.4, 1.6, 1.8, 2.0],
            period_s: vec![10.0, 11.0, 12.0, 13.0],
            direction_deg: vec![60.0, 70.0, 80.0, 90.0, 100.0],
        });
        for (field, list) in [
            ("swells.height_m", &s.height_m),
            ("swells.period_s", &s.period_s),
        ] {
            if list.is_empty() {
                return Err(bad(field, "must list at least one value".into()));
            }
            if let Some(v) = list.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                return Err(bad(field, format!("values must be > 0, got {v}")));
            }
        }
        if s.direction_deg.is_empty() {
            return Err(bad(
                "swells.direction_deg",
                "must list at least one value".into(),
            ));
        }
        if let Some(v) = s.direction_deg.iter().find(|v| !v.is_finite()) {
            return Err(bad(
                "swells.direction_deg",
                format!("must be finite, got {v}"),
            ));
        }
        let mut swells = Vec::new();
        for &h in &s.height_m {
            for &t in &s.period_s {
                for &d in &s.direction_deg {
                    swells.push(Swell {
                        name: format!("H{h:.1}_T{t}_D{d}"),
                        height_m: h,
                        period_s: t,
                        direction_deg: d,
                    });
                }
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            site,
            tide_m,
            swells,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_matrix_is_the_studys_120_swells() {
        let raw: RawPipeline = toml::from_str("[site]\nsoundings = \"s.csv\"\n").unwrap();
        let p = Pipeline::from_raw(raw, Path::new("pipelines/x.toml")).unwrap();
        assert_eq!(p.swells.len(), 120);
        assert_eq!(p.swells[0].name, "H1.0_T10_D60");
        assert_eq!(
            p.site,
            SiteSource::Soundings {
                path: PathBuf::from("pipelines/s.csv"),
                cell_m: 10.0,
                method: "linear".into()
            }
        );
    }

    #[test]
    fn unknown_keys_are_named() {
        let e = toml::from_str::<RawPipeline>("[site]\nsoundings = \"s.csv\"\ncel_m = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cel_m"), "{e}");
    }
}
