//! The SPH stage of one scenario and the free-surface and barrel analysis of its frames.
//!
//! SPH: the `profile` case of [`crate::sph`] over the scenario's beach profile, with the
//! swell's height and period, the depth at the profile's seaward end and the fidelity preset's
//! keys. The run writes into the cache's working directory (`DIR/cache/sph/<hash>.partial/`),
//! whose `checkpoint.bin` lets an interrupted run resume ([`crate::sph::run::resume_case`]);
//! the directory becomes the cached result when the run completes. Any SPH error (the case
//! does not exist, bad keys, divergence) is returned as a diagnosis for the scenario's row.
//!
//! Surface and barrel: [`crate::surface::analyse_run`] on the frames (the first overturning
//! and the barrel frame, BRIEF section 7), the cubic of BRIEF eq. 27 fitted with
//! [`crate::barrel::fit_barrel`], the ratios with the wave height at breaking.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::cache::{Cache, InputHash};
use crate::barrel::BarrelFitParams;
use crate::output::write_atomic;
use crate::surface::{SurfaceMethod, SurfaceParams, list_frames, read_frame};

/// What the SPH stage returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphOutcome {
    /// The run directory (frames/, energy.csv, checkpoint.bin).
    pub run_dir: PathBuf,
    /// The input hash (the cache key).
    pub hash: String,
    /// The case's scalars (`broke`, `break_x_m`, `break_depth_m`, `break_height_m`,
    /// `overturned`, `setup`, ...).
    pub scalars: serde_json::Map<String, serde_json::Value>,
    /// Fluid particles.
    pub particles: usize,
    /// Steps (all invocations).
    pub steps: u64,
    /// Compute time (all invocations), s.
    pub wall_s: f64,
    /// Whether this result came from the cache.
    #[serde(skip)]
    pub cached: bool,
}

/// The SPH inputs of one scenario.
#[derive(Debug, Clone)]
pub struct SphInputs {
    /// The scenario's profile CSV.
    pub profile: PathBuf,
    /// Wave height, m.
    pub height_m: f64,
    /// Period, s.
    pub period_s: f64,
    /// Depth at the seaward end of the profile, m.
    pub seaward_depth_m: f64,
    /// Further case keys (the preset's, then the pipeline's), in order.
    pub keys: Vec<(String, String)>,
}

impl SphInputs {
    /// The overrides passed to `build_case("profile", ...)`.
    pub fn overrides(&self) -> Vec<(String, String)> {
        let mut o = vec![
            ("profile".to_string(), self.profile.display().to_string()),
            ("height_m".to_string(), self.height_m.to_string()),
            ("period_s".to_string(), self.period_s.to_string()),
            (
                "seaward_depth_m".to_string(),
                self.seaward_depth_m.to_string(),
            ),
        ];
        o.extend(self.keys.iter().cloned());
        o
    }

    /// The cache key: the profile's contents (not its path) and every other override.
    pub fn hash(&self) -> Result<String, String> {
        let bytes = std::fs::read(&self.profile)
            .map_err(|e| format!("cannot read {}: {e}", self.profile.display()))?;
        let mut h = InputHash::new();
        // the solver and breaking-tracker version: bump when they change the results
        // (v2, session 3: wave cases at h = 2 dp, overturning searched within half a
        // wavelength ahead of the crest; v3, session 5: the analysed crest followed on its
        // predicted path, peak_* scalars; v4, session 6: only an open lip is overturning,
        // bed_friction_cf key; v5, session 22: the breaking tracker's colour grid on whole
        // cells from the origin. Sessions 11-20 changed the solver without a bump: the
        // droplet rule, each pair evaluated once; v5 retires those caches too)
        h.str("sph/profile").str("v5").bytes(&bytes);
        for (k, v) in self.overrides().iter().skip(1) {
            h.str(k).str(v);
        }
        Ok(h.hex())
    }
}

const STAGE: &str = "sph";

/// Run (or resume, or take from the cache) the SPH stage. `Err` is the diagnosis.
pub fn run_sph(cache: &Cache, inputs: &SphInputs, progress: bool) -> Result<SphOutcome, String> {
    let hash = inputs.hash()?;
    if let Some(dir) = cache.get(STAGE, &hash) {
        let text = std::fs::read_to_string(dir.join("result.json"))
            .map_err(|e| format!("cached SPH result {}: {e}", dir.display()))?;
        let mut o: SphOutcome = serde_json::from_str(&text)
            .map_err(|e| format!("cached SPH result {}: {e}", dir.display()))?;
        o.run_dir = dir;
        o.cached = true;
        return Ok(o);
    }
    let work = cache.partial_dir(STAGE, &hash);
    let checkpoint = work.join("checkpoint.bin");
    let prior: PriorRun = std::fs::read_to_string(work.join("progress.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let t0 = Instant::now();
    let (mut case, resume) = if checkpoint.is_file() {
        match crate::sph::run::resume_case(&checkpoint, &[]) {
            Ok((c, rs)) => (c, Some(rs)),
            Err(e) => {
                // a checkpoint that cannot be read: start again
                eprintln!(
                    "surfbreak run: cannot resume {}: {e}; restarting",
                    checkpoint.display()
                );
                let _ = std::fs::remove_dir_all(&work);
                (build(inputs)?, None)
            }
        }
    } else {
        let _ = std::fs::remove_dir_all(&work);
        (build(inputs)?, None)
    };
    std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
    let opts = crate::sph::RunOptions {
        out_dir: Some(work.clone()),
        progress,
    };
    let resumed = resume.is_some();
    let run = crate::sph::run(&mut case, &opts, resume);
    let wall = prior.wall_s + t0.elapsed().as_secs_f64();
    let s = match run {
        Ok(s) => s,
        Err(e) => {
            let _ = write_atomic(
                work.join("progress.json"),
                serde_json::json!({"wall_s": wall, "steps": prior.steps})
                    .to_string()
                    .as_bytes(),
            );
            return Err(format!("stage sph: {e}"));
        }
    };
    let steps = if resumed { prior.steps } else { 0 } + s.steps;
    let o = SphOutcome {
        run_dir: cache.dir(STAGE, &hash),
        hash: hash.clone(),
        scalars: s.scalars,
        particles: s.particles,
        steps,
        wall_s: wall,
        cached: false,
    };
    let json = serde_json::to_string_pretty(&o).map_err(|e| e.to_string())?;
    write_atomic(work.join("result.json"), json.as_bytes()).map_err(|e| e.to_string())?;
    let dir = cache.commit(STAGE, &hash).map_err(|e| e.to_string())?;
    Ok(SphOutcome { run_dir: dir, ..o })
}

#[derive(Debug, Default, Deserialize)]
struct PriorRun {
    #[serde(default)]
    wall_s: f64,
    #[serde(default)]
    steps: u64,
}

fn build(inputs: &SphInputs) -> Result<crate::sph::Case, String> {
    crate::sph::build_case("profile", &inputs.overrides()).map_err(|e| format!("stage sph: {e}"))
}

/// The fitted barrel as the pipeline keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BarrelResult {
    /// Cubic parameter a, m (l = 6a).
    pub a_m: f64,
    /// Cubic parameter b, m.
    pub b_m: f64,
    /// Rotation of the cubic, rad.
    pub phi_rad: f64,
    /// Translation x, m.
    pub x0_m: f64,
    /// Translation z, m.
    pub z0_m: f64,
    /// Length l, m.
    pub length_m: f64,
    /// Width w, m.
    pub width_m: f64,
    /// Vortex angle, degrees (acute).
    pub theta_deg: f64,
    /// l/w.
    pub l_over_w: f64,
    /// RMS residual, m.
    pub rms_m: f64,
    /// Time of the fitted frame, s.
    pub t_s: f64,
    /// Whether the cavity was closed.
    pub closed: bool,
    /// Fraction of the loop's arc near a point ([`crate::barrel::loop_agreement`]).
    pub loop_covered: f64,
    /// Fraction of the points near the loop.
    pub points_on_loop: f64,
    /// l/w of the same frame with the colour grid half a cell off, when that fit passes
    /// ([`crate::surface::run::BarrelChecks`]).
    #[serde(default)]
    pub l_over_w_grid_shifted: Option<f64>,
    /// l/w of the overturned frame before, when its fit passes.
    #[serde(default)]
    pub l_over_w_previous_frame: Option<f64>,
    /// l/w of the overturned frame after, when its fit passes.
    #[serde(default)]
    pub l_over_w_next_frame: Option<f64>,
    /// The barrel points fitted.
    pub points: Vec<[f64; 2]>,
}

/// What the surface stage returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceOutcome {
    /// Frames analysed.
    pub frames: usize,
    /// Whether any frame overturned.
    pub broke: bool,
    /// Time of the first overturning, s.
    pub break_t_s: Option<f64>,
    /// Crest x at the first overturning, m.
    pub break_x_m: Option<f64>,
    /// Wave height (crest to trough) at the first overturning, m.
    pub break_height_m: Option<f64>,
    /// The fitted barrel.
    pub barrel: Option<BarrelResult>,
    /// Why no barrel was fitted although the wave overturned.
    pub note: Option<String>,
    /// Free-surface polylines of the snapshot frame (the barrel frame, else the last).
    pub snapshot_lines: Vec<Vec<[f64; 2]>>,
    /// Time of the snapshot, s.
    pub snapshot_t_s: Option<f64>,
    /// Crest track: (t_s, crest_x_m, crest_z_m, wave_height_m) per frame.
    pub crest_track: Vec<[f64; 4]>,
    /// Compute time, s.
    pub wall_s: f64,
}

/// A window that follows one crest: its track `(t_s, crest_x_m)` (time order) and how far
/// behind and ahead of it the particles are kept, m.
#[derive(Debug, Clone, PartialEq)]
pub struct CrestWindow {
    /// The crest's track.
    pub track: Vec<(f64, f64)>,
    /// Kept behind the crest, m.
    pub back_m: f64,
    /// Kept ahead of the crest, m.
    pub ahead_m: f64,
}

impl CrestWindow {
    /// The crest x at the track sample nearest `t_s`.
    fn crest_at(&self, t_s: f64) -> Option<f64> {
        self.track
            .iter()
            .min_by(|a, b| (a.0 - t_s).abs().total_cmp(&(b.0 - t_s).abs()))
            .map(|p| p.1)
    }

    /// The frame with only the particles inside the window at its time.
    fn clip(&self, mut f: crate::surface::ParticleFrame) -> crate::surface::ParticleFrame {
        if let Some(xc) = self.crest_at(f.t_s) {
            let (x0, x1) = (xc - self.back_m, xc + self.ahead_m);
            let keep: Vec<bool> = f
                .positions
                .iter()
                .map(|p| p[0] >= x0 && p[0] <= x1)
                .collect();
            let mut k = keep.iter();
            f.positions.retain(|_| *k.next().unwrap_or(&false));
            let mut k = keep.iter();
            f.kind.retain(|_| *k.next().unwrap_or(&false));
        }
        f
    }
}

/// Free surface, first overturning and barrel fit of the frames in `run_dir/frames/` at
/// simulated times `t >= t_min_s` (the `profile` case's `analysis_start_s`: the analysed
/// crest's window, so that the barrel is that crest's and not the ramp crest's ahead of it),
/// and, with a `window`, of the particles around the analysed crest only (the crest ahead,
/// breaking on the beach, is in the same frames).
pub fn analyse_frames(
    run_dir: &Path,
    params: &SurfaceParams,
    fit: &BarrelFitParams,
    t_min_s: f64,
    window: Option<&CrestWindow>,
) -> Result<SurfaceOutcome, crate::surface::SurfaceError> {
    let t0 = Instant::now();
    let files = list_frames(run_dir)?;
    let frames = files
        .into_iter()
        .map(|(n, p)| read_frame(&p).map(|f| (n, f)))
        .filter(|r| r.as_ref().map_or(true, |(_, f)| f.t_s >= t_min_s))
        .map(|r| {
            r.map(|(n, f)| match window {
                Some(w) => (n, w.clip(f)),
                None => (n, f),
            })
        });
    let res = crate::surface::run::analyse_frames(frames, SurfaceMethod::Contour, params, fit)?;
    let first = res.first_overturning.map(|i| &res.frames[i]);
    let (break_x_m, break_height_m) = match first.and_then(|f| f.measures.as_ref()) {
        Some(m) => (Some(m.crest[0]), Some(m.wave_height_m)),
        None => (None, None),
    };
    let barrel = match (&res.barrel, res.barrel_frame) {
        (Some(b), Some(i)) => {
            let f = &res.frames[i];
            let cav = f.measures.as_ref().and_then(|m| m.cavity.as_ref());
            let c = b.cubic();
            let checks = res.barrel_checks.unwrap_or_default();
            Some(BarrelResult {
                a_m: c.a_m,
                b_m: c.b_m,
                phi_rad: c.phi_rad,
                x0_m: c.x0_m,
                z0_m: c.z0_m,
                length_m: b.length_m,
                width_m: b.width_m,
                theta_deg: b.theta_deg,
                l_over_w: b.l_over_w,
                rms_m: b.rms_m,
                t_s: f.t_s,
                closed: cav.is_some_and(|c| c.closed),
                loop_covered: res.barrel_agreement.map_or(f64::NAN, |g| g.loop_covered),
                points_on_loop: res.barrel_agreement.map_or(f64::NAN, |g| g.points_on_loop),
                l_over_w_grid_shifted: checks.l_over_w_grid_shifted,
                l_over_w_previous_frame: checks.l_over_w_previous_frame,
                l_over_w_next_frame: checks.l_over_w_next_frame,
                points: cav.map(|c| c.points.clone()).unwrap_or_default(),
            })
        }
        _ => None,
    };
    let snap = res.barrel_frame.or(res.frames.len().checked_sub(1));
    let (snapshot_lines, snapshot_t_s) = match snap {
        Some(i) => (
            res.frames[i]
                .lines
                .iter()
                .map(|l| l.points.clone())
                .collect(),
            Some(res.frames[i].t_s),
        ),
        None => (Vec::new(), None),
    };
    let crest_track = res
        .frames
        .iter()
        .filter_map(|f| {
            f.measures
                .as_ref()
                .map(|m| [f.t_s, m.crest[0], m.crest[1], m.wave_height_m])
        })
        .collect();
    Ok(SurfaceOutcome {
        frames: res.frames.len(),
        broke: res.first_overturning.is_some(),
        break_t_s: first.map(|f| f.t_s),
        break_x_m,
        break_height_m,
        barrel,
        note: res.barrel_note.clone(),
        snapshot_lines,
        snapshot_t_s,
        crest_track,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

/// The surface stage, cached under the SPH hash and the analysis settings.
pub fn run_surface(cache: &Cache, sph: &SphOutcome) -> Result<(SurfaceOutcome, bool), String> {
    let params = SurfaceParams::default();
    let fit = BarrelFitParams::default();
    let mut h = InputHash::new();
    // frames from the analysed crest's window on (profile case `analysis_start_s`)
    let t_min_s = sph
        .scalars
        .get("analysis_start_s")
        .and_then(|v| v.as_f64())
        .unwrap_or(0.0);
    // the analysed crest's track (crest.csv) and the train's wavelength: a window from a
    // quarter wavelength behind the crest to half a wavelength ahead (as the SPH tracker)
    let wavelength = sph
        .scalars
        .get("setup")
        .and_then(|s| s.get("wavelength_m"))
        .and_then(|v| v.as_f64());
    let window = wavelength.and_then(|l| {
        let t = crate::io::Table::read(&sph.run_dir.join("crest.csv")).ok()?;
        let (ct, cx) = (t.column("t_s")?, t.column("crest_x_m")?);
        let track: Vec<(f64, f64)> = (0..t.len())
            .filter_map(|k| Some((t.f64(k, ct).ok()?, t.f64(k, cx).ok()?)))
            .filter(|p| p.0 >= t_min_s && p.1.is_finite())
            .collect();
        (!track.is_empty()).then_some(CrestWindow {
            track,
            back_m: 0.25 * l,
            ahead_m: 0.5 * l,
        })
    });
    h.str("surface-v6")
        .str(&sph.hash)
        .f64(t_min_s)
        .f64(window.as_ref().map_or(0.0, |w| w.ahead_m))
        .str(&serde_json::to_string(&params).unwrap_or_default())
        .str(&serde_json::to_string(&fit).unwrap_or_default());
    let hash = h.hex();
    let mut out = None;
    let (dir, cached) = cache
        .get_or_compute::<crate::output::OutputError>("surface", &hash, |work| {
            match analyse_frames(&sph.run_dir, &params, &fit, t_min_s, window.as_ref()) {
                Ok(o) => {
                    let json = serde_json::to_string(&o).unwrap_or_default();
                    write_atomic(work.join("result.json"), json.as_bytes())?;
                    out = Some(Ok(o));
                }
                Err(e) => {
                    out = Some(Err(format!("stage surface: {e}")));
                    return Err(crate::output::OutputError::Io {
                        path: sph.run_dir.clone(),
                        source: std::io::Error::other("surface analysis failed"),
                    });
                }
            }
            Ok(())
        })
        .map_err(|e| match out.take() {
            Some(Err(d)) => d,
            _ => e.to_string(),
        })?;
    if let Some(Ok(o)) = out {
        return Ok((o, cached));
    }
    let text = std::fs::read_to_string(dir.join("result.json"))
        .map_err(|e| format!("cached surface result {}: {e}", dir.display()))?;
    let o = serde_json::from_str(&text)
        .map_err(|e| format!("cached surface result {}: {e}", dir.display()))?;
    Ok((o, cached))
}
