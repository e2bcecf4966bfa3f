//! Particles that follow a free surface instead of a staircase (issue 6).
//!
//! Water between a bed `z = bed(x)` and a free surface `z = eta(x)` is filled column by column:
//! a column whose water depth is `D` holds `n = round(D / dp)` particles at spacing
//! `dz = D / n`, so its top particle sits `dz / 2` under the surface and its bottom one `dz / 2`
//! over the bed, and the column is `dx = dp^2 / dz` wide. Every particle therefore keeps the
//! area `dp^2` (the solver's mass `rho0 dp^2` is the mass of the water it stands for) while the
//! lattice bends with the surface: no half-spacing steps, and no spurious pressure where the
//! SPH volume `m / rho` would otherwise disagree with the space a particle fills. The column
//! widths are finally scaled by a common factor (1 +- dp / (2 L)) so that the columns span
//! exactly `[x0, x1]`.

use super::{CaseKeys, finish_ids};
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld};

/// The initial lattice of a wave case (its `lattice` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lattice {
    /// Each column's count from its own depth ([`columns`]): square at t = 0 everywhere.
    Square,
    /// Each column's count from the still-water depth ([`columns_counted`]): the still lattice
    /// displaced by the wave.
    Still,
}

impl Lattice {
    /// The `lattice` key of `keys` (`square` or `still`), `default` when absent.
    pub fn from_keys(keys: &CaseKeys, default: Lattice) -> Result<Self, SphError> {
        match keys.raw("lattice") {
            None => Ok(default),
            Some("square") => Ok(Lattice::Square),
            Some("still") => Ok(Lattice::Still),
            Some(other) => Err(SphError::invalid(
                "lattice",
                format!("expected square or still, got {other:?}"),
            )),
        }
    }
}

/// The columns of `lattice` for water between `bed` and `surface` whose still level is
/// `still_level_m` (m); where the still water is under `dp / 2` deep (a beach above the
/// still shoreline) a `still` column falls back to its own depth.
pub fn lattice_columns(
    lattice: Lattice,
    x0: f64,
    x1: f64,
    dp: f64,
    bed: impl Fn(f64) -> f64,
    surface: impl Fn(f64) -> f64,
    still_level_m: f64,
) -> Vec<Column> {
    match lattice {
        Lattice::Square => columns(x0, x1, dp, bed, surface),
        Lattice::Still => columns_counted(x0, x1, dp, &bed, &surface, |x| still_level_m - bed(x)),
    }
}

/// One filled column: centre x, bed, spacing dz and particle count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Centre of the column, m.
    pub x_m: f64,
    /// Width of the column, m.
    pub width_m: f64,
    /// Bed under the centre, m.
    pub bed_m: f64,
    /// Vertical spacing of its particles, m.
    pub dz_m: f64,
    /// Number of particles.
    pub count: usize,
}

/// The columns that fill `[x0, x1]` between `bed` and `surface` at nominal spacing `dp` (m);
/// a column with less than `dp / 2` of water is left empty and is `dp` wide.
pub fn columns(
    x0: f64,
    x1: f64,
    dp: f64,
    bed: impl Fn(f64) -> f64,
    surface: impl Fn(f64) -> f64,
) -> Vec<Column> {
    let depth = |x: f64| surface(x) - bed(x);
    columns_counted(x0, x1, dp, &bed, &surface, depth)
}

/// As [`columns`], but a column holds `n = round(count_depth(x) / dp)` particles (at least
/// one where the water is `dp / 2` deep), spread evenly over the water depth `D`: `dz = D / n`,
/// width `dp^2 / dz`. With `count_depth` the still-water depth this is the still lattice
/// displaced by the wave in the long-wave (depth-uniform) approximation: every column keeps
/// the particles it has at rest, narrower and taller under a crest, wider under a trough, as
/// the wave's passage itself deforms the lattice. The plain [`columns`] (count from the local
/// depth) starts the lattice square everywhere instead; the material under the initial crest
/// and trough then carries different lattices, a pattern fixed in x that the crest meets
/// once per wavelength (issue 6's cnoidal channel).
pub fn columns_counted(
    x0: f64,
    x1: f64,
    dp: f64,
    bed: impl Fn(f64) -> f64,
    surface: impl Fn(f64) -> f64,
    count_depth: impl Fn(f64) -> f64,
) -> Vec<Column> {
    let mut cols = Vec::new();
    let depth_at = |x: f64| surface(x) - bed(x);
    let count_at = |x: f64, d: f64| -> usize {
        let n = (count_depth(x) / dp).round();
        if n >= 1.0 {
            n as usize
        } else {
            (d / dp).round().max(1.0) as usize
        }
    };
    let layout = |x: f64| -> (usize, f64, f64) {
        let d = depth_at(x);
        if d < 0.5 * dp {
            (0, dp, dp)
        } else {
            let n = count_at(x, d);
            let dz = d / n as f64;
            (n, dz, dp * dp / dz)
        }
    };
    let mut e = x0;
    while e < x1 - 1e-9 * dp {
        // one fixed-point pass: the width from the depth at the provisional centre, then the
        // layout at the column's own centre
        let (_, _, w0) = layout(e + 0.5 * dp);
        let xc = e + 0.5 * w0;
        let (n, dz, w) = layout(xc);
        cols.push(Column {
            x_m: e + 0.5 * w,
            width_m: w,
            bed_m: 0.0,
            dz_m: dz,
            count: n,
        });
        e += w;
    }
    // span exactly [x0, x1]; drop a last column that sticks out by more than half its width
    if let Some(last) = cols.last()
        && e - x1 > 0.5 * last.width_m
    {
        e -= last.width_m;
        cols.pop();
    }
    let scale = (x1 - x0) / (e - x0);
    let mut left = x0;
    for c in cols.iter_mut() {
        c.width_m *= scale;
        c.x_m = left + 0.5 * c.width_m;
        left += c.width_m;
        let d = depth_at(c.x_m);
        if c.count > 0 {
            c.dz_m = d / c.count as f64;
        }
        c.bed_m = bed(c.x_m);
    }
    cols
}

/// Fill the water between `bed` and `surface` over `[x0, x1]` (see the module doc) with
/// particles whose velocity and density come from `state(x, z) -> (u, w, rho)`. Returns the
/// columns used. Ids follow the set's length.
pub fn fill_under_surface(
    set: &mut ParticleSet,
    x0: f64,
    x1: f64,
    dp: f64,
    bed: impl Fn(f64) -> f64,
    surface: impl Fn(f64) -> f64,
    state: impl Fn(f64, f64) -> (f64, f64, f64),
) -> Vec<Column> {
    let cols = columns(x0, x1, dp, bed, surface);
    push_columns(set, &cols, state);
    cols
}

/// Push the particles of `cols` (bottom to top, `dz / 2` off bed and surface) with
/// `state(x, z) -> (u, w, rho)`; ids follow the set's length.
pub fn push_columns(
    set: &mut ParticleSet,
    cols: &[Column],
    state: impl Fn(f64, f64) -> (f64, f64, f64),
) {
    for c in cols {
        for j in 0..c.count {
            let z = c.bed_m + (j as f64 + 0.5) * c.dz_m;
            let (u, w, rho) = state(c.x_m, z);
            let id = set.len() as u32;
            set.push_fluid(id, c.x_m, z, u, w, rho);
        }
    }
}

/// Boundary particles continuing each column above its surface (`layers` of them at the
/// column's own spacing, the first `dz / 2` above the column's top particle plus `dz / 2`),
/// at rho0: a stand-in for the water beyond the free surface while a laid lattice is packed
/// ([`crate::sph::SphWorld::pack`]), so that the rows below the surface see a full kernel
/// support and the top row is packed against a surface of the right shape. Not for a run.
pub fn ghost_layer(cols: &[Column], layers: usize, rho0: f64) -> ParticleSet {
    let mut set = ParticleSet::default();
    for c in cols.iter().filter(|c| c.count > 0) {
        let top = c.bed_m + c.count as f64 * c.dz_m;
        for k in 0..layers {
            set.push_boundary(
                0,
                c.x_m,
                top + (k as f64 + 0.5) * c.dz_m,
                rho0,
                [0.0, 0.0],
                0,
            );
        }
    }
    set
}

/// The packing passes' diffusion coefficient over h^2 ([`SphWorld::pack`]): 0.5, with the
/// per-pass cap of 0.2 dp; 1,000 passes even out the still lattice's stretch (session 7).
pub const PACK_D_OVER_H2: f64 = 0.5;

/// How a laid lattice is packed before a wave run: the `pack` (passes) and `pack_surface`
/// (`ghosts` or `band`) keys of the cnoidal channel and tank. Module docs of
/// [`super::cnoidal_channel`] say what each does and what it was measured to change.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Packing {
    /// Packing passes ([`SphWorld::pack`]); 0 packs nothing.
    pub passes: usize,
    /// Pack against a ghost layer continuing every column above the surface
    /// ([`ghost_layer`]); `false`: no ghosts, the shifting's own-`div r` surface band.
    pub ghosts: bool,
}

impl Packing {
    /// The `pack` (default 0) and `pack_surface` (default `ghosts`) keys of `keys`.
    pub fn from_keys(keys: &CaseKeys) -> Result<Self, SphError> {
        let pack = keys.number("pack", 0.0)?;
        if !(pack >= 0.0 && pack.fract() == 0.0 && pack <= 1e6) {
            return Err(SphError::invalid(
                "pack",
                format!("a whole number of packing passes (0 to 1e6), got {pack}"),
            ));
        }
        let ghosts = match keys.raw("pack_surface").unwrap_or("ghosts").trim() {
            "ghosts" => true,
            "band" => false,
            other => {
                return Err(SphError::invalid(
                    "pack_surface",
                    format!("expected one of ghosts, band, got {other:?}"),
                ));
            }
        };
        Ok(Self {
            passes: pack as usize,
            ghosts,
        })
    }

    /// The positions, indexed by particle id, that `self.passes` packing passes give the
    /// `fluid` laid on `cols` between the fixed `walls` (their particles held where they are
    /// and in group 0, so that moving walls pack as they stand at t = 0), in a world of their
    /// own over `dom` (periodic in x over `[0, period_m)` if given). Positions are not wrapped.
    #[allow(clippy::too_many_arguments)]
    pub fn positions(
        &self,
        params: &SphParams,
        fluid: &ParticleSet,
        walls: &ParticleSet,
        cols: &[Column],
        dom: [f64; 4],
        c0_m_s: f64,
        period_m: Option<f64>,
    ) -> Result<Vec<(f64, f64)>, SphError> {
        let mut packing_params = params.clone();
        let mut walls = walls.clone();
        walls.group.iter_mut().for_each(|g| *g = 0);
        if self.ghosts {
            let layers = (2.0 * params.h_m() / params.dp_m).ceil() as usize + 1;
            let ghosts = ghost_layer(cols, layers, params.rho0_kg_m3);
            for i in 0..ghosts.len() {
                walls.push_boundary(
                    0,
                    ghosts.x[i],
                    ghosts.z[i],
                    params.rho0_kg_m3,
                    [0.0, 0.0],
                    0,
                );
            }
        } else {
            packing_params.shifting_region = false;
        }
        let fluid = fluid.clone();
        finish_ids(&fluid, &mut walls);
        let mut pw = SphWorld::new(packing_params, fluid, walls, dom, c0_m_s, Vec::new())?;
        if let Some(period) = period_m {
            pw = pw.with_periodic_x(0.0, period)?;
        }
        pw.pack(self.passes, PACK_D_OVER_H2);
        let mut at = vec![(f64::NAN, f64::NAN); pw.fluid.len()];
        for i in 0..pw.fluid.len() {
            at[pw.fluid.id[i] as usize] = (pw.fluid.x[i], pw.fluid.z[i]);
        }
        Ok(at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_follow_the_surface_and_keep_the_particle_area() {
        let dp = 0.01;
        let (x0, x1) = (0.0, 2.0);
        let bed = |x: f64| 0.02 * x; // 1:50
        let eta = |x: f64| 0.3 + 0.05 * (3.0 * x).sin();
        let cols = columns(x0, x1, dp, bed, eta);
        // columns tile [x0, x1] exactly
        let total: f64 = cols.iter().map(|c| c.width_m).sum();
        assert!((total - (x1 - x0)).abs() < 1e-12);
        assert!((cols[0].x_m - 0.5 * cols[0].width_m - x0).abs() < 1e-12);
        let scale = (x1 - x0) / cols.iter().map(|c| dp * dp / c.dz_m).sum::<f64>();
        // the common stretch is within dp / (2 L) of 1 (the last partial column)
        assert!((scale - 1.0).abs() < dp / (x1 - x0));
        let mut water = 0.0;
        for c in &cols {
            // the top particle is dz/2 under the surface, the bottom one dz/2 over the bed
            let d = eta(c.x_m) - bed(c.x_m);
            assert!((c.count as f64 * c.dz_m - d).abs() < 1e-12);
            // dz within dp (1 +- 1/(2n)), plus the depth change from the final shift of the
            // centres (at most dp/2 times the surface-minus-bed slope 0.17, so 0.1 dp / n)
            let n = c.count as f64;
            assert!((c.dz_m / dp - 1.0).abs() <= 0.6 / n + 1e-12);
            // area per particle dp^2 up to the common stretch
            assert!((c.width_m * c.dz_m / (dp * dp) - 1.0).abs() < 2.0 * dp / (x1 - x0));
            water += c.width_m * d;
        }
        // the particles stand for the water between bed and surface: the sum of column areas
        // is the integral (midpoint rule on columns ~dp wide, error O(dp^2) per unit length)
        let exact = 0.3 * 2.0 + 0.05 * (1.0 - (6.0f64).cos()) / 3.0 - 0.01 * 4.0;
        assert!((water - exact).abs() < 1e-4, "{water} vs {exact}");
        let n_particles: usize = cols.iter().map(|c| c.count).sum();
        // and their count times dp^2 is the same area to the stretch factor
        assert!((n_particles as f64 * dp * dp / exact - 1.0).abs() < 2.0 * dp / (x1 - x0));
    }

    #[test]
    fn still_counted_columns_are_the_still_lattice_displaced_by_the_wave() {
        // a 0.3 m deep channel under a wave of +-0.05 m with mean level 0.3 m over [0, 2]
        // (sin(pi x) averages to zero): every column holds the still count 30, spread over its
        // own depth, so the columns are narrower where the water is deep
        let dp = 0.01;
        let eta = |x: f64| 0.3 + 0.05 * (std::f64::consts::PI * x).sin();
        let cols = columns_counted(0.0, 2.0, dp, |_| 0.0, eta, |_| 0.3);
        let total: f64 = cols.iter().map(|c| c.width_m).sum();
        assert!((total - 2.0).abs() < 1e-12);
        for c in &cols {
            assert_eq!(c.count, 30);
            let d = eta(c.x_m);
            assert!((c.count as f64 * c.dz_m - d).abs() < 1e-12);
            // width D-inverse: dp * (0.3 / D) up to the common stretch (last column) and the
            // centre's shift within the column
            assert!((c.width_m * d / (dp * 0.3) - 1.0).abs() < 0.02, "{c:?}");
        }
        // as many particles as the still water of the same volume holds (2 x 0.3 / dp^2),
        // to the last column
        let n: usize = cols.iter().map(|c| c.count).sum();
        assert!((n as f64 - 6000.0).abs() <= 30.0, "{n}");
        // the plain columns count from the local depth: 25 to 35 particles
        let plain = columns(0.0, 2.0, dp, |_| 0.0, eta);
        let (lo, hi) = plain.iter().fold((usize::MAX, 0), |(a, b), c| {
            (a.min(c.count), b.max(c.count))
        });
        assert_eq!((lo, hi), (25, 35));
    }

    #[test]
    fn dry_columns_are_empty() {
        // a beach that emerges at x = 1: no particles where the water is under dp/2 deep
        let cols = columns(0.0, 2.0, 0.02, |x| 0.1 * x, |_| 0.1);
        for c in &cols {
            let d = 0.1 - 0.1 * c.x_m;
            if d < 0.0 {
                assert_eq!(c.count, 0);
            }
            if c.count > 0 {
                assert!(d > 0.25 * 0.02);
            }
        }
        assert!(cols.iter().any(|c| c.count == 0));
    }
}
