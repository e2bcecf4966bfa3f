//! The rate pass: the fluid-fluid pairs are evaluated once each ([`super::pairs`], in cell
//! strips whose order fixes the sums, so the numbers do not depend on the thread count), then
//! each fluid particle gathers its boundary neighbours and its rates are finished here.
//!
//! Per fluid pair (a, b), with `F = (1/r) dW/dr` so that `grad_a W_ab = F r_ab`:
//! - continuity (BRIEF eq. 8): `d rho_a/dt = sum_b m_b v_ab . r_ab F`;
//! - density diffusion (REFERENCES.md 5.5): `D_a = 2 delta h c0 sum_b [(rho_b - rho_a) - drho^H_ab]
//!   (-F r^2)/(r^2 + eta^2) m_b/rho_b`, with `drho^H_ab` the hydrostatic difference (Fourtakas,
//!   taken about rho_a for the compressible column at rest: see the loop) or 0 (Molteni-Colagrossi); boundary neighbours are left
//!   out (DualSPHysics DDT=3);
//! - momentum (BRIEF eq. 10): `dv_a/dt = -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) F r_ab + g`;
//! - Monaghan viscosity (BRIEF eq. 11, REFERENCES.md 5.3, cbar = c0 as in DualSPHysics).
//!
//! - bed friction (`SphParams::bed_friction_cf`): with `B_a = sum_(b fixed wall) V_b W_ab` the
//!   wall's kernel volume fraction at particle a (1/2 on the wall's face, 0 beyond 2h) and
//!   `n_a` along `-sum_b V_b grad_a W_ab` (out of the wall), `dv_a/dt = -(C_f / l_B) B_a |u_t| u_t`
//!   on the tangential velocity `u_t = u_a - (u_a . n_a) n_a`. `l_B` (m, [`wall_fraction_length_m`])
//!   is the sum of `dp B` up a column of the still-water lattice over a flat wall, so that
//!   the forces on a column add up to the bed law's `tau = rho C_f |u_t| u_t` per metre of bed
//!   whatever the spacing (the stress is carried by the first 2h of water, not one layer).
//!
//! Energy (BRIEF eq. 14): the loss rate sums, per fluid pair, `-a_ab . v_ab` of the artificial,
//! laminar and SPS terms (halved: each pair is met twice), per wall pair `-a_ab . v_ab` of
//! the viscous terms, and the density-diffusion work `-P/rho^2 D`. The wall power
//! `sum_b a_ab . v_b` is the work the walls' forces do at the walls' velocity: for dynamic
//! boundary particles, pressure forces plus the wall particles' compressive energy change by
//! exactly this much (the pair terms at `v_a` cancel between the fluid's kinetic and
//! compressive energy and the wall's compressive energy), so `E - W_walls` is conserved.
//!
//! With `gradient_correction = renormalised` the fluid particle's side of a dynamic wall pair
//! uses its renormalisation matrix like its fluid pairs ([`super::pairs`]): continuity
//! `m_b v_ab . L_a grad_a W_ab` and force `-m_b (P_a/rho_a^2 L_a + P_b/rho_b^2 + Pi_ab)
//! grad_a W_ab`, while the wall particle's continuity stays plain. The P_a part's work is
//! then the fluid's compressive energy change and the P_b part's the wall's, as above, so the
//! balance holds term by term (unit test
//! `the_rates_book_every_watt_with_moving_dynamic_walls_renormalised_or_not`). Without it a
//! particle whose support the free surface cuts over a wall (a thin swash) had its fluid
//! pairs' vertical forces stretched by `L_zz` and the wall's repulsion not: Synolakis' case
//! at weight 0.5 put a swash particle through the bed at 4.47 s (session 18). The wall power
//! uses the wall pairs' own artificial viscosity (`alpha c0` times `visco_bound_factor`):
//! before session 19 it used the fluid's, which overstated the paddle's work in the wave
//! cases (their `visco_bound_factor` is 0) by the viscous force it does not exert.

use super::Tait;
use crate::sph::ParticleSet;
use crate::sph::kernel::Kernel;
use crate::sph::neighbours::CellGrid;
use crate::sph::params::{BoundaryKind, DensityDiffusion};

use super::pairs::{PairCore, PairExtra};

/// Constants of the rate pass, derived once from [`crate::sph::SphParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct Constants {
    /// Smoothing length h, m.
    pub h: f64,
    /// Initial spacing dp, m.
    pub dp: f64,
    /// (2h)^2, m^2.
    pub support2: f64,
    /// eta^2 = 0.01 h^2, m^2.
    pub eta2: f64,
    /// Particle mass per metre of width, kg/m (rho0 dp^2).
    pub mass: f64,
    /// The equation of state.
    pub eos: Tait,
    /// alpha c0 of the artificial viscosity, m/s (0 when off).
    pub alpha_c0: f64,
    /// alpha c0 between fluid and wall particles (times `visco_bound_factor`), m/s.
    pub alpha_c0_bound: f64,
    /// Gravity (x, z), m/s^2.
    pub g: [f64; 2],
    /// Density diffusion kind.
    pub diffusion: DensityDiffusion,
    /// 2 delta h c0, m^2/s.
    pub delta_coef: f64,
    /// rho0 |g| of the Fourtakas hydrostatic term, Pa/m.
    pub fourtakas_k: f64,
    /// XSPH epsilon (0 off).
    pub xsph_eps: f64,
    /// Whether the shifting sums (`grad C`, `div r`) are gathered.
    pub shift: bool,
    /// Whether the gradients of u, w and rho are gathered too (the shifting's Taylor
    /// correction).
    pub shift_taylor: bool,
    /// W(dp), 1/m^2: the reference of the anti-pairing factor of the shifting gradient.
    pub w_dp: f64,
    /// Laminar kinematic viscosity, m^2/s (0 off).
    pub nu: f64,
    /// Bed friction `C_f / l_B`, 1/m (0 off; see the module doc).
    pub friction_k: f64,
    /// Whether SPS stresses are added.
    pub sps: bool,
    /// Whether the fluid pairs' continuity and pressure force use renormalised kernel
    /// gradients ([`super::pairs`]).
    pub renormalised: bool,
    /// The renormalisation's weight beta, `L = I + beta (M^-1 - I)` (1: the full correction).
    pub renormalisation_weight: f64,
    /// The smallest eigenvalue of M inverted as it is (smaller ones are raised to it).
    pub renormalisation_floor: f64,
    /// The walls' kernel volume fraction `B_a = sum_wall V_b W_ab` at which the weight has
    /// tapered to zero (`beta (1 - B_a/B_off)`, clamped; infinite: no taper).
    pub renormalisation_wall_fraction: f64,
    /// Wall model.
    pub boundary: BoundaryKind,
    /// Lennard-Jones strength D, m^2/s^2.
    pub lj_d: f64,
    /// beta of the normal/tangential wall.
    pub nt_beta: f64,
}

/// What the pass returns for one fluid particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FluidRate {
    /// Acceleration x, m/s^2.
    pub ax: f64,
    /// Acceleration z, m/s^2.
    pub az: f64,
    /// Density rate, kg/m^3/s.
    pub drho: f64,
    /// Energy loss rate per unit mass (viscous dissipation and density-diffusion work), W/kg.
    pub loss: f64,
    /// max_b h |v_ab . r_ab| / (r^2 + eta^2), m/s (for the time step).
    pub sig: f64,
    /// XSPH velocity correction x, m/s.
    pub xs_x: f64,
    /// XSPH velocity correction z, m/s.
    pub xs_z: f64,
    /// Wall potential energy per unit mass (Lennard-Jones walls), J/kg.
    pub pot: f64,
    /// Concentration gradient `sum_b V_b (1 + 0.2 (W_ab/W(dp))^4) grad_a W_ab` (fluid and
    /// boundary neighbours), x, 1/m (0 when shifting is off).
    pub gc_x: f64,
    /// The same, z, 1/m.
    pub gc_z: f64,
    /// Plain concentration gradient `sum_b V_b grad_a W_ab`, x, 1/m (the free-surface normal).
    pub gn_x: f64,
    /// The same, z, 1/m.
    pub gn_z: f64,
    /// Divergence of position `-sum_b V_b r_ab . grad_a W_ab` (2 inside the fluid in 2D,
    /// about 1 at a flat free surface; 0 when shifting is off).
    pub div_r: f64,
    /// Gradients `sum_b V_b (phi_b - phi_a) grad_a W_ab` over the fluid neighbours of
    /// `[u, w, rho]`, each `[d/dx, d/dz]` (1/s, 1/s, kg/m^4; 0 unless the shifting's Taylor
    /// correction is on).
    pub grad: [[f64; 2]; 3],
    /// No fluid neighbour within the kernel support (a droplet, [`crate::sph::droplets`]).
    pub lone: bool,
}

/// The rates of fluid particle `i` (see the module doc): its fluid-fluid sums `core` and
/// `extra` (from [`super::pairs::all_pairs`]; `extra` is `None` unless XSPH or shifting is on)
/// plus its boundary neighbours, gathered here.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn fluid_rate<K: Kernel>(
    i: usize,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    f: &ParticleSet,
    core: &PairCore,
    extra: Option<&PairExtra>,
    l: Option<&[f64; 3]>,
    b: &ParticleSet,
    bstarts: &[u32],
) -> FluidRate {
    let xi = f.x[i];
    let zi = f.z[i];
    let ui = f.u[i];
    let wi = f.w[i];
    let ri = f.rho[i];
    let pti = f.pt[i];
    let h = c.h;
    let s2 = c.support2;
    let eta2 = c.eta2;
    let laminar = c.nu > 0.0;
    let (mut ax, mut az, mut drho, dd) = (core.ax, core.az, core.drho, core.dd);
    let (lv, mut lvb, mut sig) = (core.lv, 0.0, core.sig);
    let ex = extra.copied().unwrap_or_default();
    let (xs_x, xs_z, mut pot) = (ex.xs_x, ex.xs_z, 0.0);
    let shift = c.shift;
    let (mut gc_x, mut gc_z, mut div_r) = (ex.gc_x, ex.gc_z, ex.div_r);
    let (mut gn_x, mut gn_z) = (ex.gn_x, ex.gn_z);
    let grad = ex.grad;
    let fric = c.friction_k > 0.0;
    let (mut fb, mut fn_x, mut fn_z) = (0.0, 0.0, 0.0);
    // the study's force walls (BRIEF eqs. 20, 21) give accelerations, m/s^2, not sums of
    // m_b-weighted pair terms: they are kept apart from `ax`, `az`, which end times m_b
    let (mut wx, mut wz) = (0.0, 0.0);
    let lone = core.neighbours == 0;
    // the particle's renormalisation matrix [L_xx, L_xz, L_zz] (the identity unless
    // gradient_correction = renormalised): its wall pairs' continuity and the P_a part of
    // their pressure force use L_a grad_a W like its fluid pairs (see below)
    let la = l.copied().unwrap_or([1.0, 0.0, 1.0]);
    let renorm = l.is_some();

    // boundary neighbours
    if !b.is_empty() {
        for (a, e, ox) in grid.block(f.cell[i], bstarts) {
            for j in a..e {
                let dx = xi - ox - b.x[j];
                let dz = zi - b.z[j];
                let r2 = dx * dx + dz * dz;
                if !(r2 < s2 && r2 > 0.0) {
                    continue;
                }
                let du = ui - b.u[j];
                let dw = wi - b.w[j];
                let vr = du * dx + dw * dz;
                let inv = 1.0 / (r2 + eta2);
                if fric && b.group[j] == 0 {
                    let r = r2.sqrt();
                    let v = 1.0 / b.rho[j];
                    fb += k.w(r) * v;
                    let g = k.grad_factor(r) * v;
                    fn_x += g * dx;
                    fn_z += g * dz;
                }
                if shift {
                    // walls count as fluid for the concentration: no shifting into them
                    let r = r2.sqrt();
                    let fac = k.grad_factor(r);
                    let q = k.w(r) / c.w_dp;
                    let q2 = q * q;
                    let v = fac / b.rho[j];
                    let g = v * (1.0 + 0.2 * q2 * q2);
                    gc_x += g * dx;
                    gc_z += g * dz;
                    gn_x += v * dx;
                    gn_z += v * dz;
                    div_r -= v * r2;
                }
                match c.boundary {
                    BoundaryKind::Dynamic => {
                        let r = r2.sqrt();
                        let fac = k.grad_factor(r);
                        let rj = b.rho[j];
                        // renormalised, P_a/rho_a^2 enters with L_a below
                        let mut pij = if renorm { b.pt[j] } else { pti + b.pt[j] };
                        if vr < 0.0 {
                            let pi = -c.alpha_c0_bound * h * vr * inv * 2.0 / (ri + rj);
                            pij += pi;
                            lvb += pi * vr * fac;
                        }
                        let s = h * vr.abs() * inv;
                        if s > sig {
                            sig = s;
                        }
                        if renorm {
                            // continuity m_b v_ab . L_a grad_a W and the force -m_b (P_a/rho_a^2
                            // L_a + P_b/rho_b^2 + Pi_ab) grad_a W: with the wall's own
                            // continuity plain, the pair's work is the two compressive
                            // energies' change plus the wall power (module doc)
                            let (lx, lz) = (la[0] * dx + la[1] * dz, la[1] * dx + la[2] * dz);
                            drho += (du * lx + dw * lz) * fac;
                            ax -= (pti * lx + pij * dx) * fac;
                            az -= (pti * lz + pij * dz) * fac;
                        } else {
                            drho += vr * fac;
                            ax -= pij * fac * dx;
                            az -= pij * fac * dz;
                        }
                        if laminar {
                            let kf = 4.0 * c.nu * fac * r2 / ((ri + rj) * (r2 + eta2));
                            ax += kf * du;
                            az += kf * dw;
                            lvb -= kf * (du * du + dw * dw);
                        }
                    }
                    BoundaryKind::GhostLj => {
                        // BRIEF eq. 20 in Monaghan's (1994) force form, r0 = dp:
                        // f = D ((r0/r)^4 - (r0/r)^2) r_ab / r^2 for r < r0;
                        // potential D ((r0/r)^4/4 - (r0/r)^2/2 + 1/4), zero at r0.
                        let r02 = c.dp * c.dp;
                        if r2 < r02 {
                            let q2 = r02 / r2;
                            let q4 = q2 * q2;
                            let fm = c.lj_d * (q4 - q2) / r2;
                            wx += fm * dx;
                            wz += fm * dz;
                            pot += c.lj_d * (0.25 * q4 - 0.5 * q2 + 0.25);
                        }
                    }
                    BoundaryKind::NormalTangential => {
                        // BRIEF eq. 21 (Monaghan and Kos): f = n R(y) P(x) m_b/(m_a + m_b)
                        let (nx, nz) = (b.nx[j], b.nz[j]);
                        let y = dx * nx + dz * nz;
                        let two_dp = 2.0 * c.dp;
                        if y > 0.0 && y < two_dp && (nx != 0.0 || nz != 0.0) {
                            let tx = dx - y * nx;
                            let tz = dz - y * nz;
                            let xt2 = tx * tx + tz * tz;
                            if xt2 < c.dp * c.dp {
                                let c0 = c.eos.c0;
                                let vn = du * nx + dw * nz;
                                let a_coef = (0.01 * c0 * c0 - c.nt_beta * c0 * vn.min(0.0)) / h;
                                let q = y / two_dp;
                                let sq = q.sqrt();
                                let rr = a_coef * (1.0 / sq - sq);
                                let pp =
                                    0.5 * (1.0 + (std::f64::consts::PI * xt2.sqrt() / c.dp).cos());
                                let fm = 0.5 * rr * pp;
                                wx += fm * nx;
                                wz += fm * nz;
                            }
                        }
                    }
                }
            }
        }
    }

    let m = c.mass;
    let dterm = c.delta_coef * m * dd;
    let (mut fx, mut fz, mut floss) = (0.0, 0.0, 0.0);
    if fric && fb > 0.0 {
        // fn = sum V_b F r_ab = sum V_b grad_a W_ab points into the wall (F < 0); only its
        // line matters for the tangential velocity
        let nn = (fn_x * fn_x + fn_z * fn_z).sqrt();
        let (nx, nz) = if nn > 0.0 {
            (fn_x / nn, fn_z / nn)
        } else {
            (0.0, 0.0)
        };
        let un = ui * nx + wi * nz;
        let (ut, wt) = (ui - un * nx, wi - un * nz);
        let speed = (ut * ut + wt * wt).sqrt();
        let kf = c.friction_k * m * fb * speed;
        fx = -kf * ut;
        fz = -kf * wt;
        // the force's power on the particle, -a . u = kf |u_t|^2 (the wall is fixed)
        floss = kf * speed * speed;
    }
    FluidRate {
        ax: m * ax + wx + c.g[0] + fx,
        az: m * az + wz + c.g[1] + fz,
        drho: m * drho + dterm,
        loss: m * (0.5 * lv + lvb) - pti * dterm + floss,
        sig,
        xs_x: c.xsph_eps * m * xs_x,
        xs_z: c.xsph_eps * m * xs_z,
        pot,
        gc_x: m * gc_x,
        gc_z: m * gc_z,
        gn_x: m * gn_x,
        gn_z: m * gn_z,
        div_r: m * div_r,
        grad: grad.map(|g| [m * g[0], m * g[1]]),
        lone,
    }
}

/// The bed-friction length `l_B` (m) of the module doc: `dp sum_k B(y_k)` up a column of
/// fluid particles at `y_k = (k + 1/2) dp` over a flat wall of particles at `-(l + 1/2) dp`
/// (the still-water lattice of the cases), `B = sum_wall dp^2 W`. The continuum's
/// `int_0^inf B dy` is `2h/(3 pi)` for Wendland C2; the lattice sum is 14 % lower at
/// h = 1.5 dp (the half-spacing gap at the wall face), 0.8 % at 6 dp (see the tests), and it
/// is the lattice sum that makes a column's forces add up to the bed law.
pub fn wall_fraction_length_m<K: Kernel>(k: &K, h_m: f64, dp_m: f64) -> f64 {
    let support = 2.0 * h_m;
    let n = (support / dp_m).ceil() as i64 + 1;
    let mut sum = 0.0;
    for kf in 0..n {
        for lw in 0..n {
            let dz = (kf + lw + 1) as f64 * dp_m;
            if dz >= support {
                continue;
            }
            for mx in -n..=n {
                let dx = mx as f64 * dp_m;
                let r = (dx * dx + dz * dz).sqrt();
                if r < support {
                    sum += k.w(r);
                }
            }
        }
    }
    sum * dp_m * dp_m * dp_m
}

/// Power the forces of moving boundary particles deliver to the fluid at the walls' velocity,
/// `sum_(a fluid, b moving) m_a a_ab . v_b`, W per metre of width (see the module doc; the
/// pair accelerations `a_ab` are those of [`fluid_rate`] for the wall model). A separate
/// pass over the moving boundary particles only, in a fixed order (so the hot loop of
/// [`fluid_rate`] carries no extra work and the sum is the same for any thread count).
#[allow(clippy::too_many_arguments)]
pub fn wall_power<K: Kernel>(
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    b: &ParticleSet,
    f: &ParticleSet,
    fstarts: &[u32],
    lm: &[[f64; 3]],
) -> f64 {
    let h = c.h;
    let mut total = 0.0;
    for j in 0..b.len() {
        let (ub, wb) = (b.u[j], b.w[j]);
        if b.group[j] == 0 || (ub == 0.0 && wb == 0.0) {
            continue;
        }
        let mut pj = 0.0;
        for (s, e, ox) in grid.block(b.cell[j], fstarts) {
            for a in s..e {
                let dx = f.x[a] + ox - b.x[j];
                let dz = f.z[a] - b.z[j];
                let r2 = dx * dx + dz * dz;
                if !(r2 < c.support2 && r2 > 0.0) {
                    continue;
                }
                let du = f.u[a] - ub;
                let dw = f.w[a] - wb;
                let vr = du * dx + dw * dz;
                let inv = 1.0 / (r2 + c.eta2);
                let (ax, az) = match c.boundary {
                    BoundaryKind::Dynamic => {
                        let fac = k.grad_factor(r2.sqrt());
                        let (ri, rj) = (f.rho[a], b.rho[j]);
                        let la = lm.get(a);
                        let mut pij = if la.is_some() {
                            b.pt[j]
                        } else {
                            f.pt[a] + b.pt[j]
                        };
                        if vr < 0.0 {
                            pij += -c.alpha_c0_bound * h * vr * inv * 2.0 / (ri + rj);
                        }
                        let (mut ax, mut az) = match la {
                            // the P_a part with the fluid particle's L_a (as in fluid_rate)
                            Some(l) => {
                                let (lx, lz) = (l[0] * dx + l[1] * dz, l[1] * dx + l[2] * dz);
                                let pa = f.pt[a];
                                (-(pa * lx + pij * dx) * fac, -(pa * lz + pij * dz) * fac)
                            }
                            None => (-pij * fac * dx, -pij * fac * dz),
                        };
                        if c.nu > 0.0 {
                            let kf = 4.0 * c.nu * fac * r2 / ((ri + rj) * (r2 + c.eta2));
                            ax += kf * du;
                            az += kf * dw;
                        }
                        (ax, az)
                    }
                    BoundaryKind::GhostLj => {
                        let r02 = c.dp * c.dp;
                        if r2 < r02 {
                            let q2 = r02 / r2;
                            let fm = c.lj_d * (q2 * q2 - q2) / r2;
                            (fm * dx, fm * dz)
                        } else {
                            (0.0, 0.0)
                        }
                    }
                    BoundaryKind::NormalTangential => {
                        let (nx, nz) = (b.nx[j], b.nz[j]);
                        let y = dx * nx + dz * nz;
                        let two_dp = 2.0 * c.dp;
                        let (tx, tz) = (dx - y * nx, dz - y * nz);
                        let xt2 = tx * tx + tz * tz;
                        if y > 0.0 && y < two_dp && (nx != 0.0 || nz != 0.0) && xt2 < c.dp * c.dp {
                            let c0 = c.eos.c0;
                            let vn = du * nx + dw * nz;
                            let a_coef = (0.01 * c0 * c0 - c.nt_beta * c0 * vn.min(0.0)) / h;
                            let sq = (y / two_dp).sqrt();
                            let pp = 0.5 * (1.0 + (std::f64::consts::PI * xt2.sqrt() / c.dp).cos());
                            let fm = 0.5 * a_coef * (1.0 / sq - sq) * pp;
                            (fm * nx, fm * nz)
                        } else {
                            (0.0, 0.0)
                        }
                    }
                };
                pj += ax * ub + az * wb;
            }
        }
        total += pj;
    }
    // dynamic walls' pair terms are m_b-weighted sums (times m_b = m here), the force walls'
    // accelerations (fluid_rate); either way times the fluid particle's mass m_a = m
    let per_pair = if c.boundary == BoundaryKind::Dynamic {
        c.mass
    } else {
        1.0
    };
    c.mass * per_pair * total
}

/// Density rate of dynamic boundary particle `i` from its fluid neighbours (continuity,
/// BRIEF eq. 8), kg/m^3/s.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn boundary_drho<K: Kernel>(
    i: usize,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    b: &ParticleSet,
    f: &ParticleSet,
    fstarts: &[u32],
) -> f64 {
    let (xi, zi, ui, wi) = (b.x[i], b.z[i], b.u[i], b.w[i]);
    let mut drho = 0.0;
    for (a, e, ox) in grid.block(b.cell[i], fstarts) {
        for j in a..e {
            let dx = xi - ox - f.x[j];
            let dz = zi - f.z[j];
            let r2 = dx * dx + dz * dz;
            if !(r2 < c.support2 && r2 > 0.0) {
                continue;
            }
            let fac = k.grad_factor(r2.sqrt());
            drho += ((ui - f.u[j]) * dx + (wi - f.w[j]) * dz) * fac;
        }
    }
    c.mass * drho
}

/// Pressure of boundary particle `i` extrapolated from its fluid neighbours (Adami, Hu and
/// Adams 2012, eq. 27, for a wall at rest):
///
/// `p_w = (sum_f p_f W_wf + g . sum_f rho_f (r_w - r_f) W_wf) / sum_f W_wf`, Pa,
///
/// the Shepard mean of the fluid's pressure plus the hydrostatic difference between the wall
/// particle and each neighbour. `None` where no fluid particle is within the support (a dry
/// wall keeps what it has). The dynamic boundary's continuity density (`boundary_drho`)
/// remembers the state a wall particle started from: under a progressive wave its
/// period-mean pressure is then not uniform along the bed but carries the initial wave's
/// imprint (measured, session 7: +-100-150 Pa, one cycle per wavelength, fixed in x for the
/// whole run, on the cnoidal channel at H/h 0.4), which acts on the water as a bed of
/// +-1 cm bumps. The extrapolated pressure follows the fluid at every step.
pub fn wall_pressure_extrapolated<K: Kernel>(
    i: usize,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    b: &ParticleSet,
    f: &ParticleSet,
    fstarts: &[u32],
) -> Option<f64> {
    let (xi, zi) = (b.x[i], b.z[i]);
    let (mut sw, mut sp) = (0.0, 0.0);
    for (a, e, ox) in grid.block(b.cell[i], fstarts) {
        for j in a..e {
            let dx = xi - ox - f.x[j];
            let dz = zi - f.z[j];
            let r2 = dx * dx + dz * dz;
            if r2 >= c.support2 {
                continue;
            }
            let wk = k.w(r2.sqrt());
            sw += wk;
            sp += (f.p[j] + f.rho[j] * (c.g[0] * dx + c.g[1] * dz)) * wk;
        }
    }
    (sw > 0.0).then(|| sp / sw)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::cases::{add_wall_line, fill_rect, finish_ids};
    use crate::sph::kernel::WendlandC2;
    use crate::sph::{SphParams, SphWorld};

    #[test]
    fn wall_fraction_length_tends_to_the_continuum_two_h_over_three_pi() {
        // continuum: int_0^inf B dy = int_(z>0) z W dA = 2 int_0^2h r^2 W dr = 2h/(3 pi) for
        // Wendland C2 (int_0^2 q^2 (1 - q/2)^4 (2q + 1) dq = 4/21). The lattice sum falls short
        // by the half-spacing gap between the first fluid row and the wall face: -14 % at
        // h = 1.5 dp, -7.7 % at 2 dp, -0.8 % at 6 dp (an (dp/h)^2-like approach).
        let dp = 0.01;
        for (h_over_dp, lo, hi) in [(1.5, -0.16, -0.12), (2.0, -0.09, -0.065), (6.0, -0.01, 0.0)] {
            let h = h_over_dp * dp;
            let l = wall_fraction_length_m(&WendlandC2::with_h(h), h, dp);
            let rel = l / (2.0 * h / (3.0 * std::f64::consts::PI)) - 1.0;
            assert!(rel > lo && rel < hi, "h/dp {h_over_dp}: {rel}");
        }
    }

    /// A periodic channel (period 40 dp, depth 12 dp) of uniform water at rho0 (no gravity, so
    /// the lattice is exact) over a fixed bed, all moving at (u, w); returns the world.
    fn sliding_layer(cf: f64, u: f64, w: f64) -> SphWorld {
        let dp = 0.005;
        let (length, depth) = (40.0 * dp, 12.0 * dp);
        let params = SphParams {
            dp_m: dp,
            h_over_dp: 1.5,
            gravity_m_s2: [0.0, 0.0],
            bed_friction_cf: cf,
            visco_bound_factor: 0.0,
            threads: 1,
            ..SphParams::default()
        };
        let mut fluid = crate::sph::ParticleSet::default();
        fill_rect(&mut fluid, 0.0, length, 0.0, depth, dp, |_, _| 1000.0);
        for i in 0..fluid.len() {
            fluid.u[i] = u;
            fluid.w[i] = w;
        }
        let mut bound = crate::sph::ParticleSet::default();
        add_wall_line(
            &mut bound,
            [0.0, 0.0],
            [length, 0.0],
            [0.0, 1.0],
            crate::sph::cases::wall_layers(&params),
            dp,
            0,
            |_, _| 1000.0,
        );
        finish_ids(&fluid, &mut bound);
        let dom = [0.0, length, -0.05, depth + 0.05];
        SphWorld::new(params, fluid, bound, dom, 20.0, Vec::new())
            .unwrap()
            .with_periodic_x(0.0, length)
            .unwrap()
    }

    fn momentum_rate_x(w: &SphWorld) -> f64 {
        let m = w.consts.mass;
        (0..w.fluid.len()).map(|i| m * w.fluid.ax[i]).sum()
    }

    #[test]
    fn bed_friction_sums_to_the_bed_law_and_its_work_is_booked() {
        // the friction forces on the water over a bed of length L add up to -rho C_f U^2 L
        // (the shallow-water bed law), independently of how the kernel spreads them; the
        // difference from the frictionless run isolates them (same state, same pressures)
        let (cf, u) = (0.004, 0.8);
        let mut a = sliding_layer(cf, u, 0.0);
        let mut b = sliding_layer(0.0, u, 0.0);
        let (sa, sb) = (a.eval(), b.eval());
        let force = momentum_rate_x(&a) - momentum_rate_x(&b);
        let law = -1000.0 * cf * u * u * (40.0 * 0.005);
        assert!(
            (force / law - 1.0).abs() < 1e-9,
            "friction force {force} N/m against the bed law {law}"
        );
        // the loss rate grows by the friction's power -F . U = rho C_f U^3 L
        let extra_loss = sa.loss_w - sb.loss_w;
        assert!((extra_loss / (-law * u) - 1.0).abs() < 1e-9, "{extra_loss}");
        // only the tangential velocity is resisted: water moving straight off the bed feels none
        let mut c = sliding_layer(cf, 0.0, 0.8);
        let mut d = sliding_layer(0.0, 0.0, 0.8);
        c.eval();
        d.eval();
        let m = c.consts.mass;
        let fz: f64 = (0..c.fluid.len())
            .map(|i| m * (c.fluid.az[i] - d.fluid.az[i]))
            .sum();
        assert!(fz.abs() < 1e-9 * law.abs(), "normal friction {fz}");
    }

    /// Water in a tank whose left wall moves (dynamic walls; artificial viscosity at the
    /// walls scaled by `visco_bound_factor`), positions jittered, velocities and densities
    /// varied, plain or renormalised at weight `beta`: the world after one evaluation.
    fn piston_tank(renormalised: bool, beta: f64, visco_bound_factor: f64) -> SphWorld {
        piston_tank_on(
            BoundaryKind::Dynamic,
            renormalised,
            beta,
            visco_bound_factor,
        )
    }

    fn piston_tank_on(
        boundary: BoundaryKind,
        renormalised: bool,
        beta: f64,
        visco_bound_factor: f64,
    ) -> SphWorld {
        let dp = 0.01;
        let (length, depth) = (0.3, 0.15);
        let params = SphParams {
            dp_m: dp,
            h_over_dp: 1.5,
            visco_bound_factor,
            gradient_correction: renormalised,
            gradient_correction_weight: beta,
            boundary,
            threads: 1,
            ..SphParams::default()
        };
        let mut fluid = crate::sph::ParticleSet::default();
        fill_rect(&mut fluid, 0.0, length, 0.0, depth, dp, |_, _| 1000.0);
        // a fixed jitter of a tenth of the spacing, smooth velocities, a density ripple
        for i in 0..fluid.len() {
            let s = i as f64;
            fluid.x[i] += 0.1 * dp * (1.7 * s).sin();
            fluid.z[i] += 0.1 * dp * (2.3 * s).cos();
            let (x, z) = (fluid.x[i], fluid.z[i]);
            fluid.u[i] = 0.3 * (7.0 * x).cos() * (5.0 * z).sin() + 0.1;
            fluid.w[i] = -0.2 * (4.0 * x).sin() * (9.0 * z).cos();
            fluid.rho[i] = 1000.0 + 1.5 * (11.0 * x + 3.0 * z).sin() + 1.0;
        }
        let mut bound = crate::sph::ParticleSet::default();
        // the tank's walls (to z = 0.25 m), the left one moving (group 1), the wall
        // densities varied
        let eos = crate::sph::Tait::new(1000.0, 20.0);
        crate::sph::cases::tank(&mut bound, &params, &eos, length, 0.25, depth);
        for i in 0..bound.len() {
            let (x, z) = (bound.x[i], bound.z[i]);
            bound.rho[i] = 1000.0 + 0.8 * (5.0 * x - 13.0 * z).cos() + 0.5;
            if x < 0.0 && z > 0.0 {
                bound.group[i] = 1;
            }
        }
        finish_ids(&fluid, &mut bound);
        let motion = crate::sph::boundary::Translation::new(|t| [0.25 * t, 0.0], |_| [0.25, 0.0]);
        let dom = [-0.1, length + 0.1, -0.1, 0.4];
        let mut w = SphWorld::new(params, fluid, bound, dom, 20.0, vec![Box::new(motion)]).unwrap();
        w.move_boundaries(0.0);
        w.sort();
        w
    }

    #[test]
    fn the_rates_book_every_watt_with_moving_dynamic_walls_renormalised_or_not() {
        // d/dt (kinetic + gravitational + fluid and wall compressive) + dissipation = the
        // power of the moving wall's forces on the fluid, term by term of one evaluation: the
        // wall pairs' forces must be the ones their continuity books (renormalised, the
        // fluid particle's L_a on both), and the wall power must use the wall pairs' own
        // artificial viscosity (alpha c0 times visco_bound_factor)
        for (renormalised, beta, vbf) in [
            (false, 1.0, 1.0),
            (false, 1.0, 0.0),
            (true, 1.0, 1.0),
            (true, 0.5, 0.0),
        ] {
            let mut w = piston_tank(renormalised, beta, vbf);
            let s = w.eval();
            let m = w.consts.mass;
            let g = w.consts.g;
            let (f, b) = (&w.fluid, &w.bound);
            let mut terms = [0.0f64; 3];
            for i in 0..f.len() {
                terms[0] += m * (f.u[i] * (f.ax[i] - g[0]) + f.w[i] * (f.az[i] - g[1]));
                terms[1] += m * f.pt[i] * f.drho[i];
            }
            for i in 0..b.len() {
                terms[2] += m * b.pt[i] * b.drho[i];
            }
            let balance = terms.iter().sum::<f64>() + s.loss_w - s.wall_power_w;
            let scale = terms.iter().map(|t| t.abs()).sum::<f64>() + s.loss_w.abs();
            assert!(s.wall_power_w.abs() > 1e-3 * scale, "{s:?}");
            assert!(
                balance.abs() < 1e-10 * scale,
                "renormalised {renormalised} beta {beta} vbf {vbf}: {terms:?} loss {} wall {} \
                 -> {balance:e} of {scale:e}",
                s.loss_w,
                s.wall_power_w
            );
        }
    }

    #[test]
    fn the_rates_book_every_watt_with_moving_lennard_jones_walls() {
        // the study's ghost walls (BRIEF eq. 20): d/dt (kinetic + gravitational + fluid
        // compressive + the walls' Lennard-Jones potential) + dissipation = the moving wall's
        // power. The potential's rate is a central difference of `wall_pot_j` over the
        // velocities (+-eps s; the potential is C1 at r0, so the error is O(eps^2)). Up to
        // session 30 the walls' accelerations were scaled by the particle mass (0.1 kg/m
        // here) and the wall power by it once more: the balance was off by the walls' whole
        // work.
        let eps = 1e-6;
        let advanced = |sign: f64| {
            let mut w = piston_tank_on(BoundaryKind::GhostLj, false, 1.0, 1.0);
            for i in 0..w.fluid.len() {
                w.fluid.x[i] += sign * eps * w.fluid.u[i];
                w.fluid.z[i] += sign * eps * w.fluid.w[i];
            }
            w.move_boundaries(sign * eps);
            w.sort();
            w.eval().wall_pot_j
        };
        let dpot = (advanced(1.0) - advanced(-1.0)) / (2.0 * eps);
        let mut w = piston_tank_on(BoundaryKind::GhostLj, false, 1.0, 1.0);
        let s = w.eval();
        assert!(w.consts.lj_d > 0.0 && s.wall_pot_j > 0.0, "{s:?}");
        let m = w.consts.mass;
        let g = w.consts.g;
        let f = &w.fluid;
        let mut terms = [0.0f64; 3];
        for i in 0..f.len() {
            terms[0] += m * (f.u[i] * (f.ax[i] - g[0]) + f.w[i] * (f.az[i] - g[1]));
            terms[1] += m * f.pt[i] * f.drho[i];
        }
        terms[2] = dpot;
        let balance = terms.iter().sum::<f64>() + s.loss_w - s.wall_power_w;
        let scale = terms.iter().map(|t| t.abs()).sum::<f64>() + s.loss_w.abs();
        assert!(s.wall_power_w.abs() > 1e-3 * scale, "{s:?}");
        assert!(dpot.abs() > 1e-3 * scale, "{dpot} of {scale}");
        assert!(
            balance.abs() < 1e-6 * scale,
            "{terms:?} loss {} wall {} -> {balance:e} of {scale:e}",
            s.loss_w,
            s.wall_power_w
        );
    }

    #[test]
    fn extrapolated_wall_pressure_recovers_the_hydrostatic_bed_pressure() {
        // still water with its walls at the hydrostatic pressure (the case's set-up); wipe the
        // walls to rho0 and let one evaluation extrapolate them back from the fluid
        let sets = [("wall_pressure".to_string(), "extrapolated".to_string())];
        let mut c = crate::sph::cases::build_case("hydrostatic", &sets).expect("builds");
        let w = &mut c.world;
        w.update_pressure();
        let reference = w.bound.p.clone();
        for r in w.bound.rho.iter_mut() {
            *r = w.consts.eos.rho0;
        }
        w.sort();
        w.eval();
        let (mut n, mut worst) = (0, 0.0f64);
        let scale = reference.iter().cloned().fold(0.0, f64::max);
        for (&p, &r) in w.bound.p.iter().zip(&reference) {
            if p > 0.0 {
                n += 1;
                worst = worst.max((p - r).abs() / scale);
            }
        }
        assert!(n > 10, "{n} walls extrapolated");
        assert!(worst < 0.03, "worst {worst}");
        assert!(w.bound.drho.iter().all(|&d| d == 0.0));
    }
}
