//! Still water in a tank, started hydrostatic (no settling needed).
//!
//! A weakly compressible column at rest is denser at depth, `rho(P) = rho0 (1 + P/B)^(1/7)`
//! (BRIEF eq. 9). With one particle mass `m = rho0 dp^2` everywhere, a particle of density rho
//! must occupy the volume `m/rho < dp^2`, so the rows are closer together at depth. A uniform
//! lattice carrying hydrostatic densities is not an SPH equilibrium: the symmetric pressure
//! gradient (BRIEF eq. 10) on a uniform lattice sums to `rho0 d(P/rho^2)/dz`, which lacks the
//! `P/rho^2 d rho/dz` part, so every particle is pulled down by about `4 P/(rho0 c0^2) g`
//! (2 % of g at mid-depth of the default tank, 4 % at the bed). That column creeps, its
//! density drifts and the pressure ends about 2 % high at depth (measured: 2.46 % after 2 s at
//! dp = 0.02 m). [`fill_still_water`] places the rows in mass coordinates instead: row k
//! (from the top) carries the weight of the `k + 1/2` rows above it, `P_k = rho0 g dp (k + 1/2)`
//! exactly, and sits at the height of that pressure in the compressible column,
//! `eta - z = zeta(P)`, `zeta(P) = 7 B / (6 rho0 g) ((1 + P/B)^(6/7) - 1)`, the integral of
//! `dP / (rho g)`.

use super::{Probe, domain_around, finish_ids, sound_speed, tank};
use crate::sph::world::Container;
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};

pub(super) fn defaults(p: &mut SphParams) {
    p.dp_m = 0.02;
    p.t_end_s = 2.0;
    p.output_every_s = 0.1;
    // The square lattice is not a stable arrangement of Wendland C2 particles at h = 1.5 dp:
    // neighbouring columns slide vertically against each other (pairs moving side by side,
    // v_ab . r_ab = 0 for the nearest neighbours, so the artificial viscosity of BRIEF eq. 11
    // hardly damps it). Measured at dp = 0.02 m: with alpha = 0.05 the mode grows from about
    // 1 s (e-folding about 0.14 s) to 1.8 cm/s at 2 s; with alpha = 0.1 it starts at 1.5 s;
    // with alpha = 0.2 the largest speed stays below 1 mm/s to 2.2 s, then the lattice
    // rearranges (5 mm/s at 3.5 s) and the motion decays again (3 mm/s at 5 s). alpha = 0.2
    // does not touch the state at rest (the term acts on approaching pairs only).
    p.alpha = 0.2;
}

/// Depth below the surface, m, at which a compressible column at rest reaches the pressure
/// `p_pa`: `zeta(P) = int_0^P dP' / (rho(P') g) = 7 B / (6 rho0 g) ((1 + P/B)^(6/7) - 1)` for
/// the Tait EOS (BRIEF eq. 9).
pub fn still_water_depth(eos: &Tait, g_m_s2: f64, p_pa: f64) -> f64 {
    7.0 * eos.b / (6.0 * eos.rho0 * g_m_s2) * ((1.0 + p_pa / eos.b).powf(6.0 / 7.0) - 1.0)
}

/// Exact hydrostatic pressure of the compressible column (the inverse of
/// [`still_water_depth`]), Pa, at `depth_m` below the surface (0 above it):
/// `P = B ((1 + 6 rho0 g d / (7 B))^(7/6) - 1)`. It exceeds `rho0 g d` by the weight of the
/// compression, about `rho0 g d * rho0 g d / (14 B)` (0.5 % at the bed of the default tank).
pub fn still_water_pressure(eos: &Tait, g_m_s2: f64, depth_m: f64) -> f64 {
    if depth_m <= 0.0 {
        return 0.0;
    }
    eos.b * ((1.0 + 6.0 * eos.rho0 * g_m_s2 * depth_m / (7.0 * eos.b)).powf(7.0 / 6.0) - 1.0)
}

/// Heights of `rows` still-water particle rows over the bed `z_bed` (bottom row first) and the
/// free-surface level eta, m (see the module doc): row k from the top at
/// `eta - zeta(rho0 g dp (k + 1/2))`, with eta `zeta(rho0 g dp rows)` above the bed, which lies
/// below `z_bed + rows dp` by the compression of the column.
pub fn still_water_rows(
    rows: usize,
    dp: f64,
    eos: &Tait,
    g_m_s2: f64,
    z_bed: f64,
) -> (f64, Vec<f64>) {
    let w_row = eos.rho0 * g_m_s2 * dp;
    let eta = z_bed + still_water_depth(eos, g_m_s2, w_row * rows as f64);
    let z = (0..rows)
        .map(|j| eta - still_water_depth(eos, g_m_s2, w_row * ((rows - 1 - j) as f64 + 0.5)))
        .collect();
    (eta, z)
}

/// Fill still water of `rows` particle rows over the bed `z = z_bed` and `x` in `[x0, x1]`
/// (columns at `x0 + (i + 1/2) dp`) in hydrostatic SPH equilibrium (see the module doc); ids
/// follow the set's length. Returns the free-surface level eta, m.
#[allow(clippy::too_many_arguments)]
pub fn fill_still_water(
    set: &mut ParticleSet,
    x0: f64,
    x1: f64,
    z_bed: f64,
    rows: usize,
    dp: f64,
    eos: &Tait,
    g_m_s2: f64,
) -> f64 {
    let nx = ((x1 - x0) / dp + 1e-9).floor() as usize;
    let (eta, zs) = still_water_rows(rows, dp, eos, g_m_s2, z_bed);
    for z in zs {
        let rho = eos.density(still_water_pressure(eos, g_m_s2, eta - z));
        for i in 0..nx {
            let id = set.len() as u32;
            set.push_fluid(id, x0 + (i as f64 + 0.5) * dp, z, 0.0, 0.0, rho);
        }
    }
    eta
}

/// Match the walls of a tank built on the uniform lattice (wall particles above the bed at
/// `z_bed + (j + 1/2) dp`) to still water of `rows` rows from [`fill_still_water`]: wall
/// particle j takes the height of fluid row j (those above the water keep their spacing,
/// shifted with the top row), so that a fluid particle next to a wall sees the same
/// compressed lattice as in the interior; then every wall particle takes the density of the
/// still-water pressure at its height (rho0 above the level).
pub fn still_water_walls(
    bound: &mut ParticleSet,
    z_bed: f64,
    rows: usize,
    dp: f64,
    eos: &Tait,
    g_m_s2: f64,
) {
    let (eta, zs) = still_water_rows(rows, dp, eos, g_m_s2, z_bed);
    let shift = zs
        .last()
        .map_or(0.0, |zt| zt - (z_bed + (rows as f64 - 0.5) * dp));
    for i in 0..bound.len() {
        let z = bound.z[i];
        if z > z_bed {
            let j = ((z - z_bed) / dp - 0.5).round();
            let nz = if j >= 0.0 && (j as usize) < rows {
                zs[j as usize]
            } else {
                z + shift
            };
            bound.z[i] = nz;
            bound.z_ref[i] = nz;
        }
        let p = still_water_pressure(eos, g_m_s2, eta - bound.z[i]);
        bound.rho[i] = eos.density(p);
    }
}

pub(super) fn build(
    params: SphParams,
    length: f64,
    depth: f64,
) -> Result<(SphWorld, Probe), SphError> {
    let dp = params.dp_m;
    let g = -params.gravity_m_s2[1];
    // Mach target on the long-wave speed sqrt(g H): density varies by g H / c0^2 = 1 %
    let c0 = sound_speed(&params, (g * depth).sqrt().max(1e-3));
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let layers = (depth / dp + 1e-9).floor() as usize;
    let mut fluid = ParticleSet::default();
    let eta = fill_still_water(&mut fluid, 0.0, length, 0.0, layers, dp, &eos, g);
    let mut bound = ParticleSet::default();
    tank(
        &mut bound,
        &params,
        &eos,
        length,
        layers as f64 * dp + 0.2 * depth + 2.0 * dp,
        eta,
    );
    still_water_walls(&mut bound, 0.0, layers, dp, &eos, g);
    finish_ids(&fluid, &mut bound);
    let dom = domain_around(&fluid, &bound, 4.0 * params.h_m(), 0.5 * depth);
    let mut w = SphWorld::new(params, fluid, bound, dom, c0, Vec::new())?;
    w.container = Some(Container {
        x_min: 0.0,
        x_max: length,
        z_min: 0.0,
    });
    Ok((w, Probe::Hydrostatic { eta_m: eta, layers }))
}

/// Largest |P - P_h(z)| / P_h(z) over fluid particles below the top three particle layers
/// (z < eta - 3 dp), with `P_h` the exact still-water pressure of the compressible column
/// (`still_water_pressure`; it is within 0.5 % of `rho0 g (eta - z)` in the default tank).
pub fn pressure_error(w: &SphWorld, eta: f64) -> f64 {
    let eos = w.eos();
    let g = -w.params.gravity_m_s2[1];
    let dp = w.params.dp_m;
    let f = &w.fluid;
    let mut e: f64 = 0.0;
    for i in 0..f.len() {
        if f.z[i] < eta - 3.0 * dp {
            let want = still_water_pressure(&eos, g, eta - f.z[i]);
            e = e.max((eos.pressure(f.rho[i]) - want).abs() / want);
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn still_water_depth_and_pressure_are_inverse_and_integrate_dp_over_rho_g() {
        let eos = Tait::new(1000.0, 22.0);
        let g = 9.81;
        for d in [0.0, 0.01, 0.3, 0.5] {
            let p = still_water_pressure(&eos, g, d);
            assert!((still_water_depth(&eos, g, p) - d).abs() < 1e-12, "d={d}");
        }
        // zeta(P) = int dP / (rho g) by the midpoint rule (1e5 intervals: error ~1e-12 m)
        let p_end = 5000.0;
        let n = 100_000;
        let dpp = p_end / n as f64;
        let num: f64 = (0..n)
            .map(|i| dpp / (eos.density((i as f64 + 0.5) * dpp) * g))
            .sum();
        assert!((num - still_water_depth(&eos, g, p_end)).abs() < 1e-9);
    }

    #[test]
    fn still_water_rows_carry_the_weight_above_them() {
        let eos = Tait::new(1000.0, 22.0);
        let (g, dp) = (9.81, 0.02);
        let mut s = ParticleSet::default();
        let eta = fill_still_water(&mut s, 0.0, 0.1, 0.0, 25, dp, &eos, g);
        assert_eq!(still_water_rows(25, dp, &eos, g, 0.0).0, eta);
        assert_eq!(s.len(), 5 * 25);
        // the column is shorter than 25 dp by its compression, ~ P_bed / (14 B) of the depth
        let short = 25.0 * dp - eta;
        assert!(short > 0.0 && short < 0.01 * 25.0 * dp, "{short}");
        // mass per unit width between consecutive rows' mid-planes equals rho dz (volume m/rho)
        let m = eos.rho0 * dp * dp;
        for j in 1..24 {
            let (zb, z, za) = (s.z[5 * (j - 1)], s.z[5 * j], s.z[5 * (j + 1)]);
            let vol = dp * 0.5 * (za - zb);
            assert!((vol * s.rho[5 * j] / m - 1.0).abs() < 1e-4, "row {j}");
            assert!(z > zb && za > z);
        }
    }
}
