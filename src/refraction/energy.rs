//! Wave height from conservation of wave energy flux along the direction field.
//!
//! Stationary, without currents, the wave energy `E = rho g H^2 / 8` travels with the group
//! velocity along the wave direction `u = grad S / |grad S|`, so that
//! `div(E cg u) = -D` with D the breaking dissipation. Between breaking this is the grid form of
//! BRIEF eq. 4 (`H = H0 sqrt(cg0 / cg) sqrt(b0 / b)`): the ray-tube spacing b is implicit in the
//! divergence. The equation is discretised with a conservative first-order upwind
//! finite-volume scheme and solved node by node in order of increasing phase S (the fast-marching
//! acceptance order), so every upwind node is final before it is used: one pass, no iteration.
//! For a field that is uniform along one axis the scheme telescopes to `E cg u_x = const`
//! exactly, which is eq. 4 with `b0/b = cos(theta0)/cos(theta)`.
//!
//! Breaking (BRIEF eq. 5): where the transported height exceeds `gamma h` the node is flagged
//! and its height is capped at `gamma h` (the energy above the cap is dissipated), so the surf
//! zone shoreward of the break is saturated.

use super::eikonal::Mesh;

/// Inputs of the energy pass, all row-major of length `nx * ny`.
pub(crate) struct EnergyInputs<'a> {
    pub mesh: Mesh,
    /// Node order of increasing S.
    pub order: &'a [usize],
    /// Seed nodes whose flux is fixed by the boundary condition.
    pub seed: &'a [bool],
    /// Direction components (unit), NaN where undefined.
    pub ux: &'a [f64],
    pub uy: &'a [f64],
    /// Group velocity, m/s.
    pub cg: &'a [f64],
    /// Depth, m.
    pub depth: &'a [f64],
    /// Breaker index.
    pub gamma: f64,
}

/// Solve for the wave height. `h` holds the heights of the seeds on entry and every reached
/// node on exit; `breaking` is set where the cap acted. Returns the number of breaking nodes.
pub(crate) fn transport(inp: &EnergyInputs<'_>, h: &mut [f64], breaking: &mut [bool]) -> usize {
    let Mesh { nx, ny, dx, dy } = inp.mesh;
    let n = nx * ny;
    // p = H^2 cg (proportional to the energy flux); `done` marks nodes already solved.
    let mut p = vec![0.0; n];
    let mut done = vec![false; n];
    let mut n_break = 0;
    for &c in inp.order {
        if inp.seed[c] {
            let cap = inp.gamma * inp.depth[c];
            if h[c] > cap {
                h[c] = cap;
                breaking[c] = true;
                n_break += 1;
            }
            p[c] = h[c] * h[c] * inp.cg[c];
            done[c] = true;
            continue;
        }
        let (ux, uy) = (inp.ux[c], inp.uy[c]);
        if !ux.is_finite() || !uy.is_finite() {
            h[c] = 0.0;
            done[c] = true;
            continue;
        }
        let (j, i) = (c / nx, c % nx);
        let den = ux.abs() / dx + uy.abs() / dy;
        let mut num = 0.0;
        // x: the upwind neighbour and the component of its direction pointing at c.
        if ux > 0.0 && i > 0 {
            let nb = c - 1;
            if done[nb] {
                num += p[nb] * inp.ux[nb].max(0.0) / dx;
            }
        } else if ux < 0.0 && i + 1 < nx {
            let nb = c + 1;
            if done[nb] {
                num += p[nb] * (-inp.ux[nb]).max(0.0) / dx;
            }
        }
        if uy > 0.0 && j > 0 {
            let nb = c - nx;
            if done[nb] {
                num += p[nb] * inp.uy[nb].max(0.0) / dy;
            }
        } else if uy < 0.0 && j + 1 < ny {
            let nb = c + nx;
            if done[nb] {
                num += p[nb] * (-inp.uy[nb]).max(0.0) / dy;
            }
        }
        let mut pc = if den > 0.0 { num / den } else { 0.0 };
        if !pc.is_finite() || pc < 0.0 {
            pc = 0.0;
        }
        let mut hc = (pc / inp.cg[c]).sqrt();
        let cap = inp.gamma * inp.depth[c];
        if hc > cap {
            hc = cap;
            pc = hc * hc * inp.cg[c];
            breaking[c] = true;
            n_break += 1;
        }
        h[c] = hc;
        p[c] = pc;
        done[c] = true;
    }
    n_break
}
