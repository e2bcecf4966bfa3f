//! Diagnostics of a state: clustering (pairs closer than dp/2 among pairs within the kernel
//! support), density extremes, wall penetration, momentum.

use super::SphWorld;
use super::params::BoundaryKind;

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
    /// Fluid particles through a wall: outside the container's walls, or behind the face
    /// layer of any wall (see [`behind_a_wall_face`]). The container is the dynamic walls'
    /// inner faces; the study's force walls (BRIEF eqs. 20, 21) measure their force from the
    /// wall particles' line, half a spacing behind the face, so for them that line is the
    /// container's edge (their water rests between the two: 0.27 dp behind the face on the
    /// normal/tangential walls of the dp = 0.05 m still tank).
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
    let slack = if w.consts.boundary == BoundaryKind::Dynamic {
        0.0
    } else {
        0.5 * w.consts.dp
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
        let outside = w.container.is_some_and(|c| {
            f.x[i] < c.x_min - slack || f.x[i] > c.x_max + slack || f.z[i] < c.z_min - slack
        });
        if outside || behind_a_wall_face(w, i) {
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

/// Whether fluid particle `i` is inside a wall of boundary particles: within the footprint of
/// one of the wall's face-layer particles (those with a normal; half a spacing to either side
/// along the face) and more than a quarter spacing behind it (three quarters of a spacing
/// behind the wall's face, which is half a spacing in front of the face layer). Any wall
/// shape counts, the sloping beds of the beach cases included, where the container's box does
/// not reach; the search is the particle's cell block, so water that has fallen more than 2h
/// through is not seen here (the box, or the domain's edge, sees it).
pub fn behind_a_wall_face(w: &SphWorld, i: usize) -> bool {
    let (f, b) = (&w.fluid, &w.bound);
    if b.is_empty() || w.bstarts.is_empty() {
        return false;
    }
    let dp = w.consts.dp;
    for (a, e, ox) in w.grid.block(f.cell[i], &w.bstarts) {
        for j in a..e {
            let (nx, nz) = (b.nx[j], b.nz[j]);
            if nx == 0.0 && nz == 0.0 {
                continue;
            }
            let (dx, dz) = (f.x[i] - ox - b.x[j], f.z[i] - b.z[j]);
            let s = dx * nx + dz * nz;
            let t = -dx * nz + dz * nx;
            if s < -0.25 * dp && t.abs() <= 0.5 * dp {
                return true;
            }
        }
    }
    false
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::cases::{add_wall_line, fill_rect, finish_ids, wall_layers};
    use crate::sph::{ParticleSet, SphParams};

    /// Still water over a 1:4 slope of dynamic wall particles and a vertical back wall, with
    /// extra fluid particles at `extra` (x, z).
    fn slope_world(extra: &[(f64, f64)]) -> SphWorld {
        let dp = 0.01;
        let params = SphParams {
            dp_m: dp,
            threads: 1,
            ..SphParams::default()
        };
        let nl = wall_layers(&params);
        let mut fluid = ParticleSet::default();
        // water over the slope z = (x - 0.1)/4 from x = 0.1, flat before it
        let bed = |x: f64| ((x - 0.1) / 4.0).max(0.0);
        fill_rect(&mut fluid, 0.0, 0.4, 0.0, 0.1, dp, |_, _| 1000.0);
        let mut keep = ParticleSet::default();
        for i in 0..fluid.len() {
            if fluid.z[i] > bed(fluid.x[i]) + 0.5 * dp {
                keep.push_fluid(0, fluid.x[i], fluid.z[i], 0.0, 0.0, 1000.0);
            }
        }
        for &(x, z) in extra {
            keep.push_fluid(0, x, z, 0.0, 0.0, 1000.0);
        }
        keep.finish();
        let mut b = ParticleSet::default();
        let len = 0.1 * (17.0f64).sqrt() / 4.0 * 4.0;
        let n = [-1.0 / 17.0f64.sqrt(), 4.0 / 17.0f64.sqrt()];
        add_wall_line(
            &mut b,
            [-0.03, 0.0],
            [0.1, 0.0],
            [0.0, 1.0],
            nl,
            dp,
            0,
            |_, _| 1000.0,
        );
        add_wall_line(
            &mut b,
            [0.1, 0.0],
            [0.1 + 4.0 * len / 17.0f64.sqrt(), len / 17.0f64.sqrt()],
            n,
            nl,
            dp,
            0,
            |_, _| 1000.0,
        );
        add_wall_line(
            &mut b,
            [0.0, 0.0],
            [0.0, 0.2],
            [1.0, 0.0],
            nl,
            dp,
            0,
            |_, _| 1000.0,
        );
        finish_ids(&keep, &mut b);
        let mut w =
            SphWorld::new(params, keep, b, [-0.1, 0.6, -0.1, 0.4], 20.0, Vec::new()).unwrap();
        w.sort();
        w
    }

    #[test]
    fn a_particle_behind_a_sloping_face_is_counted_and_the_corner_and_the_water_are_not() {
        let dp = 0.01;
        // water alone, its corner against the back wall and its contact with the slope included
        let d = diagnostics(&slope_world(&[]));
        assert_eq!(d.penetrated, 0);
        // in the flat bed's layers (0.9 dp under its face), in the slope's (0.8 dp under its
        // face at x = 0.3, measured along the normal), and one in front of the slope's face
        // (0.4 dp above it): two counted
        let bed = |x: f64| (x - 0.1) / 4.0;
        let cos = 4.0 / 17.0f64.sqrt();
        let w = slope_world(&[
            (0.055, -0.9 * dp),
            (0.3, bed(0.3) - 0.8 * dp / cos),
            (0.35, bed(0.35) + 0.4 * dp / cos),
        ]);
        assert_eq!(diagnostics(&w).penetrated, 2);
        // a particle past the back wall's top edge, beside it, is not inside it
        let w = slope_world(&[(-0.02, 0.215)]);
        assert_eq!(diagnostics(&w).penetrated, 0);
    }
}
