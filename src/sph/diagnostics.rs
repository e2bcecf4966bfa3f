//! Diagnostics of a state: clustering (pairs closer than dp/2 among pairs within the kernel
//! support), density extremes, wall penetration, momentum.

use super::SphWorld;

/// Diagnostics of one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Diagnostics {
    /// Fluid-fluid pairs within the kernel support 2h.
    pub pairs: u64,
    /// Fluid-fluid pairs closer than dp/2.
    pub clustered_pairs: u64,
    /// clustered_pairs / pairs.
    pub clustering_fraction: f64,
    /// Lowest fluid density, kg/m^3.
    pub rho_min_kg_m3: f64,
    /// Highest fluid density, kg/m^3.
    pub rho_max_kg_m3: f64,
    /// Fluid particles outside the container's walls.
    pub penetrated: usize,
}

/// Compute the diagnostics (uses the cell list of the last sort).
pub fn diagnostics(w: &SphWorld) -> Diagnostics {
    let f = &w.fluid;
    let s2 = w.consts.support2;
    let c2 = 0.25 * w.consts.dp * w.consts.dp;
    let mut d = Diagnostics {
        rho_min_kg_m3: f64::INFINITY,
        rho_max_kg_m3: f64::NEG_INFINITY,
        ..Default::default()
    };
    for i in 0..f.len() {
        d.rho_min_kg_m3 = d.rho_min_kg_m3.min(f.rho[i]);
        d.rho_max_kg_m3 = d.rho_max_kg_m3.max(f.rho[i]);
        // cells from the last sort (one step old at most): pairs at the edge of the
        // support may be missed, which only lowers `pairs` by a hair
        for (a, e, ox) in w.grid.block(f.cell[i], &w.fstarts) {
            for j in a..e {
                if j <= i {
                    continue;
                }
                let r2 = (f.x[i] - ox - f.x[j]).powi(2) + (f.z[i] - f.z[j]).powi(2);
                if r2 < s2 {
                    d.pairs += 1;
                    if r2 < c2 {
                        d.clustered_pairs += 1;
                    }
                }
            }
        }
        if let Some(c) = w.container
            && (f.x[i] < c.x_min || f.x[i] > c.x_max || f.z[i] < c.z_min)
        {
            d.penetrated += 1;
        }
    }
    d.clustering_fraction = if d.pairs > 0 {
        d.clustered_pairs as f64 / d.pairs as f64
    } else {
        0.0
    };
    d
}

/// Linear momentum (x, z), kg m/s per metre, and angular momentum about the origin, of the fluid.
pub fn momentum(w: &SphWorld) -> ([f64; 2], f64) {
    let f = &w.fluid;
    let m = w.consts.mass;
    let (mut px, mut pz, mut l) = (0.0, 0.0, 0.0);
    for i in 0..f.len() {
        px += m * f.u[i];
        pz += m * f.w[i];
        l += m * (f.z[i] * f.u[i] - f.x[i] * f.w[i]);
    }
    ([px, pz], l)
}
