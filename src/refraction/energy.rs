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
        // Per axis: (coefficient of p_c, inflow) from the upwind neighbours, second order
        // (3 G_c - 4 G_1 + G_2) / (2 h) where two upwind nodes are solved, else first order.
        let axis =
            |u: f64, comp: &[f64], pos: usize, len: usize, stride: usize, h: f64| -> (f64, f64) {
                let a = u.abs();
                if a == 0.0 {
                    return (0.0, 0.0);
                }
                let sgn = u.signum();
                let up = |d: usize| -> Option<f64> {
                    let ok = if sgn > 0.0 { pos >= d } else { pos + d < len };
                    if !ok {
                        return None;
                    }
                    let nb = if sgn > 0.0 {
                        c - d * stride
                    } else {
                        c + d * stride
                    };
                    done[nb].then(|| p[nb] * (sgn * comp[nb]).max(0.0))
                };
                match (up(1), up(2)) {
                    (Some(g1), Some(g2)) if g2 > 0.0 && g1 > 0.0 => {
                        (1.5 * a / h, (2.0 * g1 - 0.5 * g2) / h)
                    }
                    (Some(g1), _) => (a / h, g1 / h),
                    _ => (a / h, 0.0),
                }
            };
        let (ax, fx) = axis(ux, inp.ux, i, nx, 1, dx);
        let (ay, fy) = axis(uy, inp.uy, j, ny, nx, dy);
        let mut den = ax + ay;
        let mut num = fx + fy;
        if num < 0.0 {
            // Second-order extrapolation overshot (a steep drop): first order instead.
            let a1 = |u: f64, h: f64| u.abs() / h;
            den = a1(ux, dx) + a1(uy, dy);
            let g1x = if ux > 0.0 && i > 0 && done[c - 1] {
                p[c - 1] * inp.ux[c - 1].max(0.0)
            } else if ux < 0.0 && i + 1 < nx && done[c + 1] {
                p[c + 1] * (-inp.ux[c + 1]).max(0.0)
            } else {
                0.0
            };
            let g1y = if uy > 0.0 && j > 0 && done[c - nx] {
                p[c - nx] * inp.uy[c - nx].max(0.0)
            } else if uy < 0.0 && j + 1 < ny && done[c + nx] {
                p[c + nx] * (-inp.uy[c + nx]).max(0.0)
            } else {
                0.0
            };
            num = g1x / dx + g1y / dy;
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
