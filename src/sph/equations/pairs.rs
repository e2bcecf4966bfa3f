//! The fluid-fluid half of the rate pass, each pair evaluated once: the kernel, the distance
//! and every pair term are computed for `(a, b)` with `b > a` in the cell-sorted order and
//! added to both particles with the sign each term has under the exchange of a and b (the
//! pressure, viscous, SPS and XSPH terms are antisymmetric, continuity and the viscous loss
//! symmetric, density diffusion and the shifting sums carry `1/rho_b` or `1/rho_a`). The
//! equations are those of [`super::rates`] (BRIEF eq. 8, 10, 11, 13; REFERENCES.md 5.4, 5.5).
//!
//! Per particle, the pairs' inputs are packed in one cache line (`State`); its neighbours
//! after it in the block are first collected without a branch on the distance test (each
//! candidate is written and kept by advancing the count), their square roots and kernel
//! factors taken in a loop of their own, and only then are the pairs evaluated: the
//! mispredicted distance tests and the square roots leave the pairs' dependency chain, and
//! a pair needs one division (`1/((r^2 + eta^2)(rho_a + rho_b))`, from which both reciprocals
//! follow). Measured on the 50k dam break, 1 thread, against the pass before (session 13):
//! 1.19 and 1.23x with the two binaries run at once on the two cores, 1.15x best of 4
//! alternating, 1.27x best of 3 in a quiet window (1.42 against 1.12 M particle-steps/s);
//! 8 % fewer instructions (callgrind, 10k, 20 steps). Cells of half the support (a 5x5 block, 25 % fewer candidates)
//! and the divisions moved into the collecting loop were tried and measured no faster.
//!
//! With Antuono et al.'s delta-SPH ([`DensityDiffusion::Antuono`]) each particle's
//! renormalised density gradient is gathered first, in a pass of its own
//! (`density_gradients`), and each pair's diffusion loses the linear part of its density
//! difference (REFERENCES.md 5.5). Measured on the cnoidal channel (10,700 particles, 1
//! thread): 1.7 times the CPU of the Fourtakas form.
//!
//! With `gradient_correction = renormalised` (`Constants::renormalised`) the fluid pairs'
//! continuity and pressure force use each particle's renormalised kernel gradient `L_a grad_a
//! W_ab`, `L_a = I + beta (M_a^-1 - I)`, `M_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab` over
//! the fluid and wall neighbours (Bonet and Lok 1999; `renormalisation_matrices`, a pass of
//! its own before the pairs, over the same strips with each fluid pair once, the walls' part
//! gathered per particle): `d rho_a/dt = sum_b m_b v_ab . L_a grad_a W_ab` is exact for a
//! linear velocity field at full weight, the free surface included, and the force `-sum_b
//! m_b (P_a/rho_a^2 L_a + P_b/rho_b^2 L_b) grad_a W_ab` is the one whose work is that
//! continuity's compressive energy (the pair stays antisymmetric: linear momentum is kept,
//! angular momentum is not exactly). Why: where the free surface cuts the support, M's zz
//! part falls faster than its xx part, so the plain continuity reads a divergence-free wave
//! as compressing the rows 1-3 dp below the surface by `(M_xx - M_zz) du/dx`; measured on
//! the cnoidal channel's initial state (H/h 0.4, 40 per depth, h = 2.5 dp): 0.20-0.28 of the
//! strain rate there (0.28-0.39 1/s at 1.4 1/s), 0.13 in the top row, 0.03 at 3-5 dp, under
//! 1e-3 deeper; renormalised, under 0.013 1/s at every depth (`sph::cases::cnoidal_channel`
//! docs for what it does to the waves). Artificial viscosity and density diffusion keep the
//! plain gradient; the dynamic wall pairs use the fluid particle's `L_a` on its side
//! ([`super::rates`] module doc). Two limits (session 19): M's eigenvalues are raised to at
//! least `gradient_correction_floor` (default 0.5) before it is inverted, so no direction is
//! stretched by more than `1/floor` (`clamped_inverse`), and the weight tapers to zero next
//! to a wall, `beta (1 - B_a/B_off)` with `B_a` the walls' kernel volume fraction and `B_off`
//! = `gradient_correction_wall_fraction` (default 0.02: the rows within ~1.5 dp of the bed
//! at h = 1.5 dp stay plain). Without them Synolakis' swash, a film thinner than the support
//! (the surface cuts it above, the wall completes it below), carried its stretching as
//! tension and its particles entered the bed (d/10: 8 inside it by 3.2 s; d/20: diverged at
//! 3.2-4.5 s); with them none do and d/20 and d/25 run to the end (tests/sph_beaches.rs
//! `issue_6_renormalised_swash_stays_on_the_bed`; the numbers in `sph::cases::synolakis`).
//! The cnoidal channel is unchanged by them within its band (H/h 0.4: [0.975, 1.007]
//! against [0.980, 1.007] without). Cost (session 20, `--bench` on the cnoidal channel at
//! H/h 0.4, 10,700 particles, h = 2.5 dp, 200 steps, 1 thread, best of 2 alternating): plain
//! 1.06-1.12 M particle-steps/s; renormalised with M gathered per particle (each pair from
//! both sides) 0.574 M, 1.86 times the plain cost; with M summed over the strips, each pair
//! once, 0.698 M, 1.6 times. The wave cases default to it since session 20
//! ([`crate::sph::cases::wave_defaults`]). Since session 27 the moments pass keeps each
//! strip's neighbour lists (`StripLists`: 4 bytes a pair) and the pair pass reads them
//! instead of scanning the cell block again; it recomputes the separations with the same
//! operations, so the numbers are the scan's bit for bit (test
//! `listed_pair_pass_equals_the_scan_bit_for_bit`; a 0.1 s cnoidal-tank run's tables and
//! frames are byte-identical). Measured: 5.0 % fewer instructions on the cnoidal channel's
//! `--bench` (callgrind, 5,340 particles, 200 steps: 23.76 against 25.01 G); `--bench`, 1
//! thread, four alternating runs each with the machine otherwise idle: the cnoidal tank
//! (18,660 particles) best 0.698 against 0.673 M particle-steps/s (+4 %, mean +6 %), the
//! channel (5,340, in cache) 0.739 against 0.763 M (within the runs' +-5 % spread).
//!
//! Determinism: the sorted particles are cut into strips of [`STRIP_ROWS`] cell rows. A strip
//! writes to its own particles and to the first row of the next strip (a pair's second
//! particle is at most one cell row above the first), so all even strips can run at once, then
//! all odd strips. Each particle then receives its sums in an order fixed by the strips and the
//! sorted order alone, so the numbers are the same for any thread count.

use super::Constants;
use crate::sph::ParticleSet;
use crate::sph::kernel::Kernel;
use crate::sph::neighbours::CellGrid;
use crate::sph::params::DensityDiffusion;

/// Cell rows per strip (fixed, so that the summation order does not depend on the threads).
pub const STRIP_ROWS: usize = 2;

/// The sums of one fluid particle over its fluid neighbours that every run needs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairCore {
    /// `-sum_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) F x_ab` plus the laminar and SPS terms,
    /// per unit particle mass (times the mass later), m^4/(kg s^2).
    pub ax: f64,
    /// The same, z.
    pub az: f64,
    /// `sum_b v_ab . r_ab F` (continuity over the mass).
    pub drho: f64,
    /// The density-diffusion sum (over `2 delta h c0 m`).
    pub dd: f64,
    /// The viscous loss sum (each pair met from both sides, halved later).
    pub lv: f64,
    /// max_b h |v_ab . r_ab| / (r^2 + eta^2), m/s.
    pub sig: f64,
    /// Fluid neighbours within the support.
    pub neighbours: u32,
}

/// The optional sums (XSPH, shifting, the shifting's Taylor gradients): the fluid
/// neighbours' parts of the [`super::FluidRate`] fields of the same names, over the mass.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[allow(missing_docs)]
pub struct PairExtra {
    pub xs_x: f64,
    pub xs_z: f64,
    pub gc_x: f64,
    pub gc_z: f64,
    pub gn_x: f64,
    pub gn_z: f64,
    pub div_r: f64,
    pub grad: [[f64; 2]; 3],
}

impl PairCore {
    /// Add another particle's (or pair's) sums to these.
    #[inline(always)]
    fn merge(&mut self, o: &PairCore) {
        self.ax += o.ax;
        self.az += o.az;
        self.drho += o.drho;
        self.dd += o.dd;
        self.lv += o.lv;
        self.sig = self.sig.max(o.sig);
        self.neighbours += o.neighbours;
    }
}

impl PairExtra {
    /// Add other sums to these.
    #[inline(always)]
    fn merge(&mut self, o: &PairExtra) {
        self.xs_x += o.xs_x;
        self.xs_z += o.xs_z;
        self.gc_x += o.gc_x;
        self.gc_z += o.gc_z;
        self.gn_x += o.gn_x;
        self.gn_z += o.gn_z;
        self.div_r += o.div_r;
        for (g, d) in self.grad.iter_mut().zip(o.grad) {
            g[0] += d[0];
            g[1] += d[1];
        }
    }
}

/// What one pair adds to one of its particles.
#[derive(Debug, Clone, Copy, Default)]
struct Side {
    core: PairCore,
    ex: PairExtra,
}

/// The state of one particle that its pairs read, packed in one cache line (one base
/// pointer in the pair loop instead of eight, and one bounds check per cell range).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct State {
    x: f64,
    z: f64,
    u: f64,
    w: f64,
    rho: f64,
    /// 1/rho, m^3/kg (precomputed: a pair then needs no division for the diffusion).
    inv_rho: f64,
    pt: f64,
    /// Fourtakas `rho |g| / (B + P)`, 1/m (0 unless Fourtakas).
    kf: f64,
}

/// The packed [`State`] of every fluid particle.
fn states(c: &Constants, f: &ParticleSet) -> Vec<State> {
    let fourtakas = c.diffusion == DensityDiffusion::Fourtakas;
    (0..f.len())
        .map(|i| State {
            x: f.x[i],
            z: f.z[i],
            u: f.u[i],
            w: f.w[i],
            rho: f.rho[i],
            inv_rho: 1.0 / f.rho[i],
            pt: f.pt[i],
            // Fourtakas' rho |g| / (B + P)
            kf: if fourtakas {
                c.fourtakas_k * (f.rho[i] / c.eos.rho0) / (c.eos.b + f.p[i])
            } else {
                0.0
            },
        })
        .collect()
}

/// The terms of pair (a, b) at separation `r_ab = (dx, dz)`, `r2 = |r_ab|^2` within the
/// support, `r = |r_ab|` and the kernel's `fac = (1/r) dW/dr` there, for a and for b (see
/// [`super::rates`] for each term). `ta` and `tb` are the SPS stresses over rho^2 of a and b
/// (read only with SPS on).
#[inline(always)]
/// `gr` is `(G_a + G_b) . r_ab / 2` of the particles' renormalised density gradients
/// (read only with [`DensityDiffusion::Antuono`]); `la` and `lb` are the particles'
/// renormalisation matrices `[L_xx, L_xz, L_zz]` (read only with `c.renormalised`).
#[allow(clippy::too_many_arguments)]
fn pair<K: Kernel, const EXTRA: bool>(
    k: &K,
    c: &Constants,
    a: &State,
    b: &State,
    ta: &[f64; 3],
    tb: &[f64; 3],
    dx: f64,
    dz: f64,
    r2: f64,
    r: f64,
    fac: f64,
    gr: f64,
    la: &[f64; 3],
    lb: &[f64; 3],
) -> (Side, Side) {
    let mut sa = Side::default();
    sa.core.neighbours = 1;
    let mut sb = sa;
    let h = c.h;
    let du = a.u - b.u;
    let dw = a.w - b.w;
    let vr = du * dx + dw * dz;
    let (ra, rb) = (a.rho, b.rho);
    // one division for 1/(r^2 + eta^2) and 1/(rho_a + rho_b)
    let (d, rsum) = (r2 + c.eta2, ra + rb);
    let q = 1.0 / (d * rsum);
    let inv = q * rsum;
    let cont = vr * fac;
    // renormalised: continuity d rho_a = m v_ab . L_a grad_a W, d rho_b = m v_ab . L_b grad_a W
    // (grad_b W_ba = -grad_a W_ab), and the pressure force below with P_a L_a + P_b L_b, the
    // pair whose work matches the continuity's (module doc)
    let (lax, laz, lbx, lbz) = if c.renormalised {
        (
            la[0] * dx + la[1] * dz,
            la[1] * dx + la[2] * dz,
            lb[0] * dx + lb[1] * dz,
            lb[1] * dx + lb[2] * dz,
        )
    } else {
        (dx, dz, dx, dz)
    };
    if c.renormalised {
        sa.core.drho = (du * lax + dw * laz) * fac;
        sb.core.drho = (du * lbx + dw * lbz) * fac;
    } else {
        sa.core.drho = cont;
        sb.core.drho = cont;
    }
    // Monaghan's Pi_ab = -alpha c0 h v.r / ((r^2 + eta^2) rho_bar), approaching pairs only
    let pi = if vr < 0.0 {
        -2.0 * c.alpha_c0 * h * vr * inv * (q * d)
    } else {
        0.0
    };
    let pij = a.pt + b.pt + pi;
    sa.core.lv = pi * cont;
    let s = h * vr.abs() * inv;
    sa.core.sig = s;
    sb.core.sig = s;
    let (fx, fz) = if c.renormalised {
        (
            (a.pt * lax + b.pt * lbx + pi * dx) * fac,
            (a.pt * laz + b.pt * lbz + pi * dz) * fac,
        )
    } else {
        (pij * fac * dx, pij * fac * dz)
    };
    sa.core.ax = -fx;
    sa.core.az = -fz;
    sb.core.ax = fx;
    sb.core.az = fz;
    if c.diffusion != DensityDiffusion::None {
        let (mut da, mut db) = (rb - ra, ra - rb);
        if c.diffusion == DensityDiffusion::Fourtakas {
            // hydrostatic density difference of the compressible column at rest
            // (dP = rho g dz with the Tait rho(P)), about the particle it is added to: (B +
            // P)^(6/7) is linear in z there, so rho_b - rho_a = rho_a [(1 + X)^(1/6) - 1] with
            // X = (6/7) x, x = rho_a |g| z_ab / (B + P_a); to second order,
            // rho_a (x/7) (1 - 5x/14) (|x| < 7 |g| 2h / c0^2 ~ 1e-3, so the dropped x^3 term
            // is ~1e-9 of it). About a rather than about rho0 (DualSPHysics, whose form
            // assumes dP = rho0 g dz): a tank at rest in SPH equilibrium (the still-water
            // lattice of cases/hydrostatic.rs) sees no diffusion at any depth.
            // (x/7) (1 - 5x/14) = x (1/7 - 5x/98), without a division
            const C1: f64 = 1.0 / 7.0;
            const C2: f64 = 5.0 / 98.0;
            let xa = a.kf * dz;
            da -= ra * xa * (C1 - C2 * xa);
            let xb = -b.kf * dz;
            db -= rb * xb * (C1 - C2 * xb);
        } else if c.diffusion == DensityDiffusion::Antuono {
            // psi_ab = 2 (rho_b - rho_a) r_ba / r^2 - (G_a + G_b): along r_ab, whose
            // gradient the pair term projects on, the linear part (G_a + G_b) . r_ab / 2 of
            // the density difference comes out, so a linear field gives no diffusion
            da += gr;
            db -= gr;
        }
        let g = -fac * r2 * inv;
        sa.core.dd = da * g * b.inv_rho;
        sb.core.dd = db * g * a.inv_rho;
    }
    if c.nu > 0.0 {
        let kf = 4.0 * c.nu * fac * r2 * q;
        sa.core.ax += kf * du;
        sa.core.az += kf * dw;
        sb.core.ax -= kf * du;
        sb.core.az -= kf * dw;
        sa.core.lv -= kf * (du * du + dw * dw);
    }
    if c.sps {
        let txx = ta[0] + tb[0];
        let txz = ta[1] + tb[1];
        let tzz = ta[2] + tb[2];
        let sx = (txx * dx + txz * dz) * fac;
        let sz = (txz * dx + tzz * dz) * fac;
        sa.core.ax += sx;
        sa.core.az += sz;
        sb.core.ax -= sx;
        sb.core.az -= sz;
        sa.core.lv -= sx * du + sz * dw;
    }
    // the loss a_ab . v_ab is the same seen from either particle
    sb.core.lv = sa.core.lv;
    if EXTRA && c.xsph_eps > 0.0 {
        let g = k.w(r) * 2.0 / (ra + rb);
        sa.ex.xs_x = -du * g;
        sa.ex.xs_z = -dw * g;
        sb.ex.xs_x = du * g;
        sb.ex.xs_z = dw * g;
    }
    if EXTRA && c.shift {
        let q = k.w(r) / c.w_dp;
        let q2 = q * q;
        let anti = 1.0 + 0.2 * q2 * q2;
        for (sd, v, sgn) in [
            (&mut sa, fac * b.inv_rho, 1.0),
            (&mut sb, fac * a.inv_rho, -1.0),
        ] {
            let (ex, ez) = (sgn * dx, sgn * dz);
            let g = v * anti;
            sd.ex.gc_x = g * ex;
            sd.ex.gc_z = g * ez;
            sd.ex.gn_x = v * ex;
            sd.ex.gn_z = v * ez;
            sd.ex.div_r = -v * r2;
            if c.shift_taylor {
                // (phi_other - phi_self) V_other grad_self W
                let d = [-sgn * du * v, -sgn * dw * v, sgn * (rb - ra) * v];
                for (gk, dk) in sd.ex.grad.iter_mut().zip(d) {
                    gk[0] = dk * ex;
                    gk[1] = dk * ez;
                }
            }
        }
    }
    (sa, sb)
}

/// `one(scratch, i)` for every particle `i < n`, in parallel on `pool` when given (each
/// particle's value depends on it alone, so the numbers do not depend on the threads).
fn per_particle<T, F>(pool: Option<&rayon::ThreadPool>, n: usize, one: F) -> Vec<T>
where
    T: Send,
    F: Fn(&mut Neighbours, usize) -> T + Sync + Send,
{
    use rayon::prelude::*;
    match pool {
        None => {
            let mut nb = Neighbours::default();
            (0..n).map(|i| one(&mut nb, i)).collect()
        }
        Some(p) => p.install(|| {
            (0..n)
                .into_par_iter()
                .map_init(Neighbours::default, one)
                .collect()
        }),
    }
}

/// A renormalisation matrix whose determinant is under this is taken as singular (a
/// particle with neighbours on one side only, a droplet): its gradient is set to zero, so
/// its pairs diffuse as Molteni-Colagrossi's. With the full support the matrix is the
/// identity to the lattice's discretisation error (determinant ~1), half a support (a flat
/// free surface) gives ~0.25, a quarter (a corner) ~0.06.
pub const RENORMALISATION_MIN_DET: f64 = 0.01;

/// The inverse of the symmetric 2x2 matrix `[m_xx, m_xz, m_zz]` with its eigenvalues raised
/// to at least `floor`, as `[xx, xz, zz]`: `V diag(1/max(lambda_i, floor)) V^T` (the
/// renormalisation's cap on the stretch, `Constants::renormalisation_floor`: the correction
/// stiffens the pressure force by up to the stretch, which the time step, a CFL condition on
/// c0 and h, does not know; a swash a few particles thick or a splash with few neighbours
/// would otherwise take stretches of 10 or more). Called only where det M is positive.
fn clamped_inverse(m: [f64; 3], floor: f64) -> [f64; 3] {
    let [a, b, c] = m;
    let mean = 0.5 * (a + c);
    let half = 0.5 * (a - c);
    let rad = (half * half + b * b).sqrt();
    let (l1, l2) = (mean + rad, mean - rad);
    if l2 >= floor {
        let det = a * c - b * b;
        return [c / det, -b / det, a / det];
    }
    // the unit eigenvector of l1: (cos t, sin t) with tan 2t = 2b / (a - c)
    let t = 0.5 * b.atan2(half);
    let (cs, sn) = (t.cos(), t.sin());
    let (i1, i2) = (1.0 / l1.max(floor), 1.0 / l2.max(floor));
    // V diag(i1, i2) V^T with V = [[cs, -sn], [sn, cs]]
    [
        i1 * cs * cs + i2 * sn * sn,
        (i1 - i2) * cs * sn,
        i1 * sn * sn + i2 * cs * cs,
    ]
}

/// Each fluid particle's renormalised density gradient over its fluid neighbours (Antuono et
/// al. 2010, REFERENCES.md 5.5): `G_a = L_a sum_b (rho_b - rho_a) grad_a W_ab V_b` with `L_a =
/// [sum_b (x_b - x_a) (x) grad_a W_ab V_b]^-1`, exact for a linear field wherever `L_a`
/// exists (zero where its determinant is under [`RENORMALISATION_MIN_DET`]). Gathered per
/// particle (each particle's sums in the sorted order of its cell block), so the numbers do
/// not depend on the thread count. The mass cancels between the two sums.
fn density_gradients<K: Kernel>(
    pool: Option<&rayon::ThreadPool>,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    cell: &[u32],
    fstarts: &[u32],
    st: &[State],
) -> Vec<[f64; 2]> {
    let s2 = c.support2;
    let one = |nb: &mut Neighbours, i: usize| -> [f64; 2] {
        let si = &st[i];
        let ranges = grid.block(cell[i], fstarts);
        let n = nb.collect(k, s2, si, st, &ranges, None);
        // m = sum V (-F) r r^T (symmetric), g = sum V (rho_b - rho_a) F r, r = x_a - x_b
        let (mut mxx, mut mxz, mut mzz, mut gx, mut gz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (nc, &(_, fac)) in nb.near[..n].iter().zip(&nb.rf[..n]) {
            let sj = &st[nc.j];
            let v = sj.inv_rho;
            let w = -fac * v;
            mxx += w * nc.dx * nc.dx;
            mxz += w * nc.dx * nc.dz;
            mzz += w * nc.dz * nc.dz;
            let d = (sj.rho - si.rho) * fac * v;
            gx += d * nc.dx;
            gz += d * nc.dz;
        }
        // the volumes above carry 1/rho only: scale the matrix to the mass's units for the
        // determinant test (V = m / rho)
        let det = mxx * mzz - mxz * mxz;
        let m2 = c.mass * c.mass;
        if (det * m2).is_nan() || det * m2 < RENORMALISATION_MIN_DET {
            return [0.0, 0.0];
        }
        [(mzz * gx - mxz * gz) / det, (mxx * gz - mxz * gx) / det]
    };
    per_particle(pool, st.len(), one)
}

/// Each fluid particle's renormalisation matrix `L_a = M_a^-1`, `M_a = sum_b V_b (x_b - x_a)
/// (x) grad_a W_ab` over its fluid and boundary neighbours (Bonet and Lok 1999), as `[L_xx,
/// L_xz, L_zz]` (M is symmetric: the kernel's gradient is radial). With the full support M
/// is the identity to the lattice's discretisation error; where the free surface cuts the
/// support its zz part falls first (module doc). The identity where the determinant of M is
/// under [`RENORMALISATION_MIN_DET`] (a droplet, a particle with neighbours on one side only).
/// Boundary neighbours count, so that next to a wall, whose particles complete the support,
/// the fluid pairs are not corrected for the part the wall pairs supply. The fluid part is
/// summed over the strips with each pair once ([`strip_moments`]: a pair's `r r^T F` is the
/// same from either side, only the volume differs), the wall part gathered per particle; the
/// orders are fixed by the strips and the sorted order, so the numbers do not depend on the
/// thread count.
#[allow(clippy::too_many_arguments)]
fn renormalisation_matrices<K: Kernel>(
    pool: Option<&rayon::ThreadPool>,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    cell: &[u32],
    fstarts: &[u32],
    st: &[State],
    b: &ParticleSet,
    bstarts: &[u32],
    lists: &mut StripLists,
) -> Vec<[f64; 3]> {
    use rayon::prelude::*;
    let s2 = c.support2;
    let beta = c.renormalisation_weight;
    // m = sum V (-F) r r^T, r = x_a - x_b, over the fluid pairs
    let mut moments = vec![[0.0f64; 3]; st.len()];
    lists.resize_with(strips(grid), Vec::new);
    for phase in 0..2 {
        let jobs: Vec<_> = strip_jobs(grid, fstarts, phase, &mut moments)
            .into_iter()
            .zip(strip_slots(grid, fstarts, phase, lists))
            .collect();
        type Job<'a> = (([usize; 2], usize, &'a mut [[f64; 3]]), &'a mut Vec<u32>);
        let run = |((own, lo, out), list): Job| {
            strip_moments(k, s2, grid, cell, fstarts, st, own, lo, out, list)
        };
        match pool {
            None => jobs.into_iter().for_each(run),
            Some(p) => p.install(|| jobs.into_par_iter().for_each(run)),
        }
    }
    let one = |_: &mut Neighbours, i: usize| -> [f64; 3] {
        let si = &st[i];
        let [mut mxx, mut mxz, mut mzz] = moments[i];
        // the walls' kernel volume fraction B = sum_wall V_b W_ab (0 beyond 2h of the wall)
        let mut bw = 0.0;
        if !b.is_empty() {
            for (a, e, ox) in grid.block(cell[i], bstarts) {
                for j in a..e {
                    let dx = si.x - ox - b.x[j];
                    let dz = si.z - b.z[j];
                    let r2 = dx * dx + dz * dz;
                    if r2 < s2 && r2 > 0.0 {
                        let r = r2.sqrt();
                        let v = 1.0 / b.rho[j];
                        let w = -k.grad_factor(r) * v;
                        mxx += w * dx * dx;
                        mxz += w * dx * dz;
                        mzz += w * dz * dz;
                        bw += k.w(r) * v;
                    }
                }
            }
        }
        let m = c.mass;
        let (mxx, mxz, mzz) = (m * mxx, m * mxz, m * mzz);
        let det = mxx * mzz - mxz * mxz;
        if det.is_nan() || det < RENORMALISATION_MIN_DET {
            return [1.0, 0.0, 1.0];
        }
        // tapered to the plain gradient next to a wall (see RENORMALISATION_WALL_FRACTION)
        let beta = beta * (1.0 - m * bw / c.renormalisation_wall_fraction).clamp(0.0, 1.0);
        if beta == 0.0 {
            return [1.0, 0.0, 1.0];
        }
        let [ixx, ixz, izz] = clamped_inverse([mxx, mxz, mzz], c.renormalisation_floor);
        [
            1.0 + beta * (ixx - 1.0),
            beta * ixz,
            1.0 + beta * (izz - 1.0),
        ]
    };
    per_particle(pool, st.len(), one)
}

/// Add the fluid pairs' moment sums `sum_b V_b (-F) r r^T` (as `[xx, xz, zz]`, the volume
/// `1/rho`: the mass is applied by the caller) of strip `own`'s particles to `out`, which
/// holds the strip's write range starting at index `lo`; each pair once, with the neighbours
/// after the particle in the sorted order, as [`strip_pairs`]. The strip's neighbour lists
/// replace `list`'s content ([`StripLists`]).
#[allow(clippy::too_many_arguments)]
fn strip_moments<K: Kernel>(
    k: &K,
    s2: f64,
    grid: &CellGrid,
    cell: &[u32],
    fstarts: &[u32],
    st: &[State],
    own: [usize; 2],
    lo: usize,
    out: &mut [[f64; 3]],
    list: &mut Vec<u32>,
) {
    let mut nb = Neighbours::default();
    list.clear();
    for i in own[0]..own[1] {
        let si = &st[i];
        let mut ranges = grid.block(cell[i], fstarts);
        for r in ranges.iter_mut() {
            r.0 = r.0.max(i + 1).min(r.1);
        }
        let n = nb.collect(k, s2, si, st, &ranges, Some(&mut *list));
        let mut acc = [0.0f64; 3];
        for (nc, &(_, fac)) in nb.near[..n].iter().zip(&nb.rf[..n]) {
            let (xx, xz, zz) = (
                -fac * nc.dx * nc.dx,
                -fac * nc.dx * nc.dz,
                -fac * nc.dz * nc.dz,
            );
            let vb = st[nc.j].inv_rho;
            acc[0] += vb * xx;
            acc[1] += vb * xz;
            acc[2] += vb * zz;
            let o = &mut out[nc.j - lo];
            o[0] += si.inv_rho * xx;
            o[1] += si.inv_rho * xz;
            o[2] += si.inv_rho * zz;
        }
        let o = &mut out[i - lo];
        o[0] += acc[0];
        o[1] += acc[1];
        o[2] += acc[2];
    }
}

/// The strips of one phase (`phase` 0: the even strips, 1: the odd ones) with the part of
/// `data` (indexed like the fluid) each writes: `(own, lo, slice)`, the strip's particles,
/// the first index of its write range and that range of `data`. The write ranges of a
/// phase's strips are disjoint, so the jobs may run at once. With `data` empty every slice
/// is empty (the optional sums of [`all_pairs`]).
fn strip_jobs<'a, T>(
    grid: &CellGrid,
    fstarts: &[u32],
    phase: usize,
    data: &'a mut [T],
) -> Vec<([usize; 2], usize, &'a mut [T])> {
    let empty = data.is_empty();
    let mut jobs = Vec::new();
    let mut rest = data;
    let mut base = 0;
    for s in (phase..strips(grid)).step_by(2) {
        let (own, write) = strip_ranges(grid, fstarts, s);
        if own[0] == own[1] {
            continue;
        }
        if empty {
            jobs.push((own, write[0], &mut [][..]));
            continue;
        }
        let (_, tail) = std::mem::take(&mut rest).split_at_mut(write[0] - base);
        let (mine, tail) = tail.split_at_mut(write[1] - write[0]);
        jobs.push((own, write[0], mine));
        rest = tail;
        base = write[1];
    }
    jobs
}

/// The elements of `slots` (one per strip) of the strips of one phase that [`strip_jobs`]
/// gives jobs to, in its order.
fn strip_slots<'a, T>(
    grid: &CellGrid,
    fstarts: &[u32],
    phase: usize,
    slots: &'a mut [T],
) -> Vec<&'a mut T> {
    slots
        .iter_mut()
        .enumerate()
        .skip(phase)
        .step_by(2)
        .filter(|(s, _)| {
            let (own, _) = strip_ranges(grid, fstarts, *s);
            own[0] != own[1]
        })
        .map(|(_, t)| t)
        .collect()
}

/// Whether the optional sums are needed.
pub fn needs_extra(c: &Constants) -> bool {
    c.xsph_eps > 0.0 || c.shift
}

/// The index range of the fluid particles of strip `s` and the range it writes to (its own
/// particles and the next strip's first row), for cell starts `fstarts`.
pub fn strip_ranges(grid: &CellGrid, fstarts: &[u32], s: usize) -> ([usize; 2], [usize; 2]) {
    let ncx = grid.ncx;
    let row0 = (s * STRIP_ROWS).min(grid.ncz);
    let row1 = ((s + 1) * STRIP_ROWS).min(grid.ncz);
    let row2 = (row1 + 1).min(grid.ncz);
    let own = [fstarts[row0 * ncx] as usize, fstarts[row1 * ncx] as usize];
    (own, [own[0], fstarts[row2 * ncx] as usize])
}

/// Number of strips of a grid.
pub fn strips(grid: &CellGrid) -> usize {
    grid.ncz.div_ceil(STRIP_ROWS)
}

/// A candidate neighbour: index, separation and squared distance.
#[derive(Debug, Clone, Copy, Default)]
struct Candidate {
    dx: f64,
    dz: f64,
    r2: f64,
    j: usize,
}

/// Bits of a listed neighbour's index in a [`StripLists`] entry; the bits above hold the
/// index of its cell range in [`CellGrid::block`] (0-5), whose periodic offset it takes.
const LIST_INDEX_BITS: u32 = 29;

/// Each strip's fluid neighbour lists, as found by the moments pass of the renormalised
/// scheme and read again by the pair pass at the same positions: per particle of the strip
/// in the sorted order, its count, then each neighbour as `j | range << LIST_INDEX_BITS`.
/// The pair pass then reads its ~25 neighbours instead of scanning the block's ~150
/// candidates, and recomputes their separations with the same operations, so the numbers
/// are those of a scan.
type StripLists = Vec<Vec<u32>>;

/// One particle's fluid neighbours after it in the sorted order (scratch reused between
/// particles): the neighbours, and the distance and kernel factor `(r, F)` of each.
#[derive(Debug, Default)]
struct Neighbours {
    near: Vec<Candidate>,
    rf: Vec<(f64, f64)>,
}

impl Neighbours {
    /// Collect the neighbours of `si` among the candidates `st[a..e]` of each range (shifted
    /// by the range's periodic offset), then their distances and kernel factors. The
    /// candidates are written unconditionally and kept by advancing the count (no branch to
    /// mispredict on the distance test), and the square roots and kernel factors are taken
    /// in a separate loop, off the pairs' dependency chain. Returns the number of neighbours.
    /// With `list`, the count and the neighbours are also appended to it (the format of
    /// [`StripLists`]).
    fn collect<K: Kernel>(
        &mut self,
        k: &K,
        s2: f64,
        si: &State,
        st: &[State],
        ranges: &[(usize, usize, f64)],
        list: Option<&mut Vec<u32>>,
    ) -> usize {
        let n = self.scan(s2, si, st, ranges, list);
        self.factors(k, n);
        n
    }

    #[inline(always)]
    /// The candidates' scan of [`Self::collect`]: the neighbours into `near`, their count
    /// returned; with `list`, the count and each neighbour's index and range appended.
    fn scan(
        &mut self,
        s2: f64,
        si: &State,
        st: &[State],
        ranges: &[(usize, usize, f64)],
        list: Option<&mut Vec<u32>>,
    ) -> usize {
        let cand: usize = ranges.iter().map(|&(a, e, _)| e - a).sum();
        if self.near.len() < cand {
            self.near.resize(cand, Candidate::default());
            self.rf.resize(cand, (0.0, 0.0));
        }
        let near = &mut self.near[..cand];
        let mut n = 0;
        let mut ends = [0usize; 6];
        for (q, &(a, e, ox)) in ranges.iter().enumerate() {
            for (j, sj) in (a..e).zip(&st[a..e]) {
                let dx = si.x - ox - sj.x;
                let dz = si.z - sj.z;
                let r2 = dx * dx + dz * dz;
                // n < cand: at most one slot per candidate so far
                near[n] = Candidate { dx, dz, r2, j };
                n += ((r2 < s2) & (r2 > 0.0)) as usize;
            }
            if q < ends.len() {
                ends[q] = n;
            }
        }
        if let Some(list) = list {
            debug_assert!(ranges.len() <= ends.len());
            list.push(n as u32);
            let mut start = 0;
            for (q, &end) in ends.iter().enumerate().take(ranges.len()) {
                let tag = (q as u32) << LIST_INDEX_BITS;
                list.extend(near[start..end].iter().map(|c| c.j as u32 | tag));
                start = end;
            }
        }
        n
    }

    /// The neighbours of `si` listed in `list` (the entries after a count in [`StripLists`]),
    /// with their separations computed as [`Self::collect`] computes them, then their
    /// distances and kernel factors. Returns the number of neighbours.
    fn read_list<K: Kernel>(
        &mut self,
        k: &K,
        si: &State,
        st: &[State],
        ranges: &[(usize, usize, f64)],
        list: &[u32],
    ) -> usize {
        let n = list.len();
        if self.near.len() < n {
            self.near.resize(n, Candidate::default());
            self.rf.resize(n, (0.0, 0.0));
        }
        const MASK: u32 = (1 << LIST_INDEX_BITS) - 1;
        for (c, &e) in self.near[..n].iter_mut().zip(list) {
            let j = (e & MASK) as usize;
            let ox = ranges[(e >> LIST_INDEX_BITS) as usize].2;
            let sj = &st[j];
            let dx = si.x - ox - sj.x;
            let dz = si.z - sj.z;
            *c = Candidate {
                dx,
                dz,
                r2: dx * dx + dz * dz,
                j,
            };
        }
        self.factors(k, n);
        n
    }

    /// The distances and kernel factors of the first `n` neighbours, in a loop of their own
    /// (off the pairs' dependency chain).
    fn factors<K: Kernel>(&mut self, k: &K, n: usize) {
        for (c, rf) in self.near[..n].iter().zip(&mut self.rf[..n]) {
            let r = c.r2.sqrt();
            *rf = (r, k.grad_factor(r));
        }
    }
}

/// Add the pair sums of the particles of strip `own` (index range) to `core` and `extra`,
/// which hold the strip's write range starting at index `lo`. `extra` is empty unless
/// [`needs_extra`]. `tau` holds the SPS stresses over rho^2 or is empty, `st` the packed
/// state of every fluid particle. `EXTRA` is [`needs_extra`]: without it the optional sums
/// are compiled out of the loop (they would otherwise hold registers in every pair).
/// `list`, when given, is the strip's neighbour lists from the moments pass at these
/// positions ([`StripLists`]), read instead of scanning the cell block.
#[allow(clippy::too_many_arguments)]
fn strip_pairs<K: Kernel, const EXTRA: bool>(
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    cell: &[u32],
    fstarts: &[u32],
    tau: &[[f64; 3]],
    st: &[State],
    grad: &[[f64; 2]],
    lm: &[[f64; 3]],
    own: [usize; 2],
    lo: usize,
    core: &mut [PairCore],
    extra: &mut [PairExtra],
    list: Option<&[u32]>,
) {
    const NO_TAU: [f64; 3] = [0.0; 3];
    const IDENTITY: [f64; 3] = [1.0, 0.0, 1.0];
    let antuono = c.diffusion == DensityDiffusion::Antuono;
    let s2 = c.support2;
    debug_assert_eq!(EXTRA, !extra.is_empty());
    let mut nb = Neighbours::default();
    let mut pos = 0;
    for i in own[0]..own[1] {
        let si = st[i];
        let ta = if c.sps { &tau[i] } else { &NO_TAU };
        let mut ranges = grid.block(cell[i], fstarts);
        for r in ranges.iter_mut() {
            r.0 = r.0.max(i + 1).min(r.1);
        }
        let n = match list {
            Some(l) => {
                let m = l[pos] as usize;
                let n = nb.read_list(k, &si, st, &ranges, &l[pos + 1..pos + 1 + m]);
                pos += 1 + m;
                n
            }
            None => nb.collect(k, s2, &si, st, &ranges, None),
        };
        let mut acc = PairCore::default();
        let mut acc_ex = PairExtra::default();
        for (nc, &(r, fac)) in nb.near[..n].iter().zip(&nb.rf[..n]) {
            let j = nc.j;
            let tb = if c.sps { &tau[j] } else { &NO_TAU };
            let gr = if antuono {
                let (ga, gb) = (grad[i], grad[j]);
                0.5 * ((ga[0] + gb[0]) * nc.dx + (ga[1] + gb[1]) * nc.dz)
            } else {
                0.0
            };
            let (la, lb) = if c.renormalised {
                (&lm[i], &lm[j])
            } else {
                (&IDENTITY, &IDENTITY)
            };
            let (sa, sb) = pair::<K, EXTRA>(
                k, c, &si, &st[j], ta, tb, nc.dx, nc.dz, nc.r2, r, fac, gr, la, lb,
            );
            core[j - lo].merge(&sb.core);
            acc.merge(&sa.core);
            if EXTRA {
                acc_ex.merge(&sa.ex);
                extra[j - lo].merge(&sb.ex);
            }
        }
        let il = i - lo;
        core[il].merge(&acc);
        if EXTRA {
            extra[il].merge(&acc_ex);
        }
    }
}

/// The pair sums of every fluid particle (strips in two phases, in parallel on `pool` when
/// given). `core` and `extra` are resized to the fluid's length (`extra` to 0 unless
/// [`needs_extra`]) and overwritten; `lm` receives the renormalisation matrices (empty
/// unless `c.renormalised`), which the wall pairs use too.
#[allow(clippy::too_many_arguments)]
pub fn all_pairs<K: Kernel>(
    pool: Option<&rayon::ThreadPool>,
    k: &K,
    c: &Constants,
    grid: &CellGrid,
    f: &ParticleSet,
    fstarts: &[u32],
    b: &ParticleSet,
    bstarts: &[u32],
    tau: &[[f64; 3]],
    core: &mut Vec<PairCore>,
    extra: &mut Vec<PairExtra>,
    lm: &mut Vec<[f64; 3]>,
) {
    use rayon::prelude::*;
    let n = f.len();
    core.clear();
    core.resize(n, PairCore::default());
    extra.clear();
    if needs_extra(c) {
        extra.resize(n, PairExtra::default());
    }
    let st = states(c, f);
    let grad = if c.diffusion == DensityDiffusion::Antuono {
        density_gradients(pool, k, c, grid, &f.cell, fstarts, &st)
    } else {
        Vec::new()
    };
    let mut lists = StripLists::new();
    if c.renormalised {
        *lm = renormalisation_matrices(
            pool, k, c, grid, &f.cell, fstarts, &st, b, bstarts, &mut lists,
        );
    } else {
        lm.clear();
    }
    let lm = &lm[..];
    for phase in 0..2 {
        // empty unless renormalised: every job then scans
        let mut phase_lists = strip_slots(grid, fstarts, phase, &mut lists).into_iter();
        let jobs: Vec<_> = strip_jobs(grid, fstarts, phase, &mut core[..])
            .into_iter()
            .zip(strip_jobs(grid, fstarts, phase, &mut extra[..]))
            .map(|((own, lo, cc), (_, _, ee))| {
                (own, lo, cc, ee, phase_lists.next().map(|l| &l[..]))
            })
            .collect();
        type Job<'a> = (
            [usize; 2],
            usize,
            &'a mut [PairCore],
            &'a mut [PairExtra],
            Option<&'a [u32]>,
        );
        let run = |(own, lo, cc, ee, l): Job| {
            let cell = &f.cell;
            if ee.is_empty() {
                strip_pairs::<K, false>(
                    k, c, grid, cell, fstarts, tau, &st, &grad, lm, own, lo, cc, ee, l,
                )
            } else {
                strip_pairs::<K, true>(
                    k, c, grid, cell, fstarts, tau, &st, &grad, lm, own, lo, cc, ee, l,
                )
            }
        };
        match pool {
            None => jobs.into_iter().for_each(run),
            Some(p) => p.install(|| jobs.into_par_iter().for_each(run)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference: each particle's sums gathered over every other particle (brute force,
    /// minimum image), taking only the first particle's side of `pair(a, b)`. Agreement with
    /// the strips checks both the bookkeeping and the second particle's side, which the
    /// gather never uses.
    fn gather<K: Kernel>(
        k: &K,
        c: &Constants,
        grid: &CellGrid,
        f: &ParticleSet,
        tau: &[[f64; 3]],
        grad: &[[f64; 2]],
        lm: &[[f64; 3]],
    ) -> (Vec<PairCore>, Vec<PairExtra>) {
        let n = f.len();
        let mut core = vec![PairCore::default(); n];
        let mut extra = vec![PairExtra::default(); n];
        let st = states(c, f);
        for i in 0..n {
            for j in 0..n {
                let mut dx = f.x[i] - f.x[j];
                if grid.is_periodic_x() {
                    let p = grid.period_x_m;
                    dx -= p * (dx / p).round();
                }
                let dz = f.z[i] - f.z[j];
                let r2 = dx * dx + dz * dz;
                if i == j || !(r2 < c.support2 && r2 > 0.0) {
                    continue;
                }
                let r = r2.sqrt();
                let (sa, _) = pair::<K, true>(
                    k,
                    c,
                    &st[i],
                    &st[j],
                    &tau[i],
                    &tau[j],
                    dx,
                    dz,
                    r2,
                    r,
                    k.grad_factor(r),
                    match grad {
                        [] => 0.0,
                        g => 0.5 * ((g[i][0] + g[j][0]) * dx + (g[i][1] + g[j][1]) * dz),
                    },
                    lm.get(i).unwrap_or(&[1.0, 0.0, 1.0]),
                    lm.get(j).unwrap_or(&[1.0, 0.0, 1.0]),
                );
                core[i].merge(&sa.core);
                extra[i].merge(&sa.ex);
            }
        }
        (core, extra)
    }

    /// [`all_pairs`] of a scene without walls.
    fn no_walls(
        pool: Option<&rayon::ThreadPool>,
        k: &WendlandC2,
        c: &Constants,
        grid: &CellGrid,
        f: &ParticleSet,
        starts: &[u32],
        tau: &[[f64; 3]],
    ) -> (Vec<PairCore>, Vec<PairExtra>) {
        let (mut core, mut extra) = (Vec::new(), Vec::new());
        let nob = ParticleSet::default();
        all_pairs(
            pool,
            k,
            c,
            grid,
            f,
            starts,
            &nob,
            &[],
            tau,
            &mut core,
            &mut extra,
            &mut Vec::new(),
        );
        (core, extra)
    }

    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a - b).abs() <= 1e-12 * scale
    }

    use crate::sph::equations::Tait;
    use crate::sph::kernel::WendlandC2;
    use crate::sph::neighbours::CellSorter;
    use crate::sph::params::{BoundaryKind, DensityDiffusion};

    /// A disordered block of water with every optional term on.
    fn scene(periodic: bool) -> (WendlandC2, Constants, CellGrid, ParticleSet, Vec<[f64; 3]>) {
        let dp = 0.01;
        let h = 1.3 * dp;
        let mut f = ParticleSet::default();
        // a deterministic scramble (no RNG crate needed): positions jittered by 0.3 dp,
        // velocities and densities varied, so that every term is non-trivial
        let mut id = 0u32;
        let frac = |s: f64| s - s.floor();
        for iz in 0..14 {
            for ix in 0..20 {
                let t = id as f64;
                let jx = 0.3 * (frac(t * 0.618_034) - 0.5) * dp;
                let jz = 0.3 * (frac(t * 0.414_214) - 0.5) * dp;
                let x = (ix as f64 + 0.5) * dp + jx;
                let z = (iz as f64 + 0.5) * dp + jz;
                let u = 0.3 * (frac(t * 0.732_051) - 0.5);
                let w = 0.3 * (frac(t * 0.236_068) - 0.5);
                let rho = 1000.0 + 5.0 * (frac(t * 0.302_776) - 0.5);
                f.push_fluid(id, x, z, u, w, rho);
                id += 1;
            }
        }
        f.finish();
        let eos = Tait::new(1000.0, 20.0);
        for i in 0..f.len() {
            f.p[i] = eos.pressure(f.rho[i]);
            f.pt[i] = f.p[i] / (f.rho[i] * f.rho[i]);
        }
        let k = WendlandC2::with_h(h);
        let c = Constants {
            h,
            dp,
            support2: 4.0 * h * h,
            eta2: 0.01 * h * h,
            mass: 1000.0 * dp * dp,
            eos,
            alpha_c0: 0.02 * 20.0,
            alpha_c0_bound: 0.02 * 20.0,
            g: [0.0, -9.81],
            diffusion: DensityDiffusion::Fourtakas,
            delta_coef: 2.0 * 0.1 * h * 20.0,
            fourtakas_k: 1000.0 * 9.81,
            xsph_eps: 0.5,
            shift: true,
            shift_taylor: true,
            w_dp: k.w(dp),
            nu: 1e-6,
            friction_k: 0.0,
            sps: true,
            renormalised: false,
            renormalisation_weight: 1.0,
            renormalisation_floor: 0.0,
            renormalisation_wall_fraction: f64::INFINITY,
            boundary: BoundaryKind::Dynamic,
            lj_d: 0.0,
            nt_beta: 0.0,
        };
        let grid = if periodic {
            CellGrid::periodic_x(0.0, 0.2, -0.02, 0.2, 2.0 * h).unwrap()
        } else {
            CellGrid::new(-0.02, 0.25, -0.02, 0.2, 2.0 * h)
        };
        let tau = (0..f.len())
            .map(|i| {
                let t = i as f64;
                [
                    1e-6 * (frac(t * 0.1) - 0.5),
                    1e-6 * (frac(t * 0.2) - 0.5),
                    1e-6 * (frac(t * 0.3) - 0.5),
                ]
            })
            .collect();
        (k, c, grid, f, tau)
    }

    /// Sort the scene by cell; returns the cell starts and `tau0` in the sorted order (the
    /// ids record the permutation, so each stress follows its particle).
    fn sort(grid: &CellGrid, f: &mut ParticleSet, tau0: &[[f64; 3]]) -> (Vec<u32>, Vec<[f64; 3]>) {
        let mut starts = Vec::new();
        CellSorter::default().sort(grid, f, &mut starts);
        let tau = f.id.iter().map(|&id| tau0[id as usize]).collect();
        (starts, tau)
    }

    /// The renormalisation matrices of a sorted scene without walls, its neighbour lists
    /// into `lists`.
    fn no_wall_matrices(
        k: &WendlandC2,
        c: &Constants,
        grid: &CellGrid,
        f: &ParticleSet,
        starts: &[u32],
        lists: &mut StripLists,
    ) -> Vec<[f64; 3]> {
        let st = states(c, f);
        let nob = ParticleSet::default();
        renormalisation_matrices(None, k, c, grid, &f.cell, starts, &st, &nob, &[], lists)
    }

    #[test]
    fn strips_equal_the_gather_on_open_and_periodic_grids_and_any_thread_count() {
        for (periodic, renormalised) in [(false, false), (true, false), (false, true), (true, true)]
        {
            let (k, mut c, grid, mut f, tau0) = scene(periodic);
            c.renormalised = renormalised;
            let (starts, tau) = sort(&grid, &mut f, &tau0);
            let lm = if renormalised {
                no_wall_matrices(&k, &c, &grid, &f, &starts, &mut StripLists::new())
            } else {
                Vec::new()
            };
            // the strips' moment sums against each particle's brute-force gather of M
            for (i, l) in lm.iter().enumerate() {
                let mut m = [0.0f64; 3];
                for j in 0..f.len() {
                    let mut dx = f.x[i] - f.x[j];
                    if grid.is_periodic_x() {
                        dx -= grid.period_x_m * (dx / grid.period_x_m).round();
                    }
                    let dz = f.z[i] - f.z[j];
                    let r2 = dx * dx + dz * dz;
                    if i != j && r2 < c.support2 {
                        let w = -k.grad_factor(r2.sqrt()) * c.mass / f.rho[j];
                        m = [m[0] + w * dx * dx, m[1] + w * dx * dz, m[2] + w * dz * dz];
                    }
                }
                let e = clamped_inverse(m, c.renormalisation_floor);
                let scale = e[0].abs().max(e[2].abs());
                assert!(
                    (0..3).all(|q| (l[q] - e[q]).abs() < 1e-12 * scale),
                    "{i}: {l:?} {e:?}"
                );
            }
            let (gc, ge) = gather(&k, &c, &grid, &f, &tau, &[], &lm);
            let (core, extra) = no_walls(None, &k, &c, &grid, &f, &starts, &tau);
            let scale_a = gc.iter().map(|r| r.ax.abs()).fold(0.0, f64::max);
            let scale_d = gc.iter().map(|r| r.drho.abs()).fold(0.0, f64::max);
            let scale_dd = gc.iter().map(|r| r.dd.abs()).fold(0.0, f64::max);
            let scale_l = gc.iter().map(|r| r.lv.abs()).fold(0.0, f64::max);
            let scale_g = ge.iter().map(|r| r.gc_x.abs()).fold(0.0, f64::max);
            let scale_x = ge.iter().map(|r| r.xs_x.abs()).fold(0.0, f64::max);
            let scale_t = ge.iter().map(|r| r.grad[2][0].abs()).fold(0.0, f64::max);
            assert!(scale_a > 0.0 && scale_dd > 0.0 && scale_l > 0.0 && scale_g > 0.0);
            assert!(scale_x > 0.0 && scale_t > 0.0);
            for i in 0..f.len() {
                let (a, b) = (&gc[i], &core[i]);
                assert_eq!(a.neighbours, b.neighbours, "particle {i}");
                assert!(a.neighbours > 0);
                assert!(
                    close(a.ax, b.ax, scale_a) && close(a.az, b.az, scale_a),
                    "{i}: {a:?} {b:?}"
                );
                assert!(close(a.drho, b.drho, scale_d), "{i}: {a:?} {b:?}");
                assert!(close(a.dd, b.dd, scale_dd), "{i}: {a:?} {b:?}");
                assert!(close(a.lv, b.lv, scale_l), "{i}: {a:?} {b:?}");
                assert!(a.sig == b.sig, "{i}");
                let (a, b) = (&ge[i], &extra[i]);
                assert!(close(a.xs_x, b.xs_x, scale_x) && close(a.xs_z, b.xs_z, scale_x));
                assert!(close(a.gc_x, b.gc_x, scale_g) && close(a.gc_z, b.gc_z, scale_g));
                assert!(close(a.gn_x, b.gn_x, scale_g) && close(a.gn_z, b.gn_z, scale_g));
                assert!(close(a.div_r, b.div_r, scale_g * c.h));
                for m in 0..3 {
                    let s = ge.iter().map(|r| r.grad[m][0].abs()).fold(0.0, f64::max);
                    assert!(close(a.grad[m][0], b.grad[m][0], s), "{i} grad {m}");
                    assert!(close(a.grad[m][1], b.grad[m][1], s), "{i} grad {m}");
                }
            }
            // the same numbers, bit for bit, on 2 and 3 threads
            for threads in [2, 3] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let (c2, e2) = no_walls(Some(&pool), &k, &c, &grid, &f, &starts, &tau);
                assert!(c2 == core && e2 == extra, "{threads} threads");
            }
        }
    }

    #[test]
    fn listed_pair_pass_equals_the_scan_bit_for_bit() {
        // the pair pass reading the moments pass's neighbour lists must give the numbers of
        // the scan it replaces, on an open and a periodic grid (the lists carry the
        // periodic offset by range)
        for periodic in [false, true] {
            let (k, mut c, grid, mut f, tau0) = scene(periodic);
            c.renormalised = true;
            let (starts, tau) = sort(&grid, &mut f, &tau0);
            let st = states(&c, &f);
            let mut lists = StripLists::new();
            let lm = no_wall_matrices(&k, &c, &grid, &f, &starts, &mut lists);
            let entries: usize = lists.iter().map(|l| l.len()).sum();
            // one count per particle plus each pair once
            let pairs = entries - f.len();
            assert!(
                pairs > 4 * f.len(),
                "{pairs} pairs for {} particles",
                f.len()
            );
            let n = f.len();
            let (mut scanned, mut listed) =
                (vec![PairCore::default(); n], vec![PairCore::default(); n]);
            let (mut ex_s, mut ex_l) =
                (vec![PairExtra::default(); n], vec![PairExtra::default(); n]);
            for phase in 0..2 {
                let slots = strip_slots(&grid, &starts, phase, &mut lists);
                let jobs_s = strip_jobs(&grid, &starts, phase, &mut scanned[..]);
                let jobs_l = strip_jobs(&grid, &starts, phase, &mut listed[..]);
                let ex_js = strip_jobs(&grid, &starts, phase, &mut ex_s[..]);
                let ex_jl = strip_jobs(&grid, &starts, phase, &mut ex_l[..]);
                assert_eq!(slots.len(), jobs_s.len());
                for ((((js, jl), es), el), l) in jobs_s
                    .into_iter()
                    .zip(jobs_l)
                    .zip(ex_js)
                    .zip(ex_jl)
                    .zip(slots)
                {
                    let runs = [(js, es.2, None), (jl, el.2, Some(&l[..]))];
                    for ((own, lo, cc), ee, list) in runs {
                        strip_pairs::<WendlandC2, true>(
                            &k,
                            &c,
                            &grid,
                            &f.cell,
                            &starts,
                            &tau,
                            &st,
                            &[],
                            &lm,
                            own,
                            lo,
                            cc,
                            ee,
                            list,
                        );
                    }
                }
            }
            assert!(scanned.iter().any(|r| r.ax != 0.0));
            assert!(scanned == listed && ex_s == ex_l, "periodic {periodic}");
        }
    }

    /// The scene with the density set to a linear field, sorted.
    fn linear_scene(
        periodic: bool,
        diffusion: DensityDiffusion,
    ) -> (WendlandC2, Constants, CellGrid, ParticleSet, Vec<u32>) {
        let (k, mut c, grid, mut f, _) = scene(periodic);
        c.diffusion = diffusion;
        let mut starts = Vec::new();
        CellSorter::default().sort(&grid, &mut f, &mut starts);
        for i in 0..f.len() {
            // periodic in x: a linear field in z only (x would jump at the seam)
            let gx = if periodic { 0.0 } else { 30.0 };
            f.rho[i] = 1000.0 + gx * f.x[i] + 50.0 * f.z[i];
            f.p[i] = c.eos.pressure(f.rho[i]);
            f.pt[i] = f.p[i] / (f.rho[i] * f.rho[i]);
        }
        (k, c, grid, f, starts)
    }

    #[test]
    fn renormalised_gradient_is_exact_for_a_linear_density_edges_included() {
        // 20 x 14 jittered particles: every particle, the block's edges and corners included
        // (their supports a half and a quarter full), has the field's gradient to rounding
        for periodic in [false, true] {
            let (k, c, grid, f, starts) = linear_scene(periodic, DensityDiffusion::Antuono);
            let st = states(&c, &f);
            let g = density_gradients(None, &k, &c, &grid, &f.cell, &starts, &st);
            let gx = if periodic { 0.0 } else { 30.0 };
            for (i, gi) in g.iter().enumerate() {
                assert!(
                    (gi[0] - gx).abs() < 1e-8 && (gi[1] - 50.0).abs() < 1e-8,
                    "particle {i} at ({}, {}): {gi:?}",
                    f.x[i],
                    f.z[i]
                );
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap();
            let g2 = density_gradients(Some(&pool), &k, &c, &grid, &f.cell, &starts, &st);
            assert!(g2 == g, "2 threads");
        }
    }

    #[test]
    fn antuono_diffusion_leaves_a_linear_density_alone_where_molteni_colagrossi_does_not() {
        for periodic in [false, true] {
            let (k, c, grid, f, starts) = linear_scene(periodic, DensityDiffusion::Antuono);
            let tau = vec![[0.0; 3]; f.len()];
            let (core, _) = no_walls(None, &k, &c, &grid, &f, &starts, &tau);
            let mut mc = c.clone();
            mc.diffusion = DensityDiffusion::MolteniColagrossi;
            let (core_mc, _) = no_walls(None, &k, &mc, &grid, &f, &starts, &tau);
            // MC diffuses the linear field where the support is cut (the block's top, bottom
            // and, open, its sides): the scale of the term
            let scale = core_mc.iter().map(|r| r.dd.abs()).fold(0.0, f64::max);
            assert!(scale > 0.0);
            let worst = core.iter().map(|r| r.dd.abs()).fold(0.0, f64::max);
            assert!(
                worst < 1e-9 * scale,
                "Antuono {worst:e} against MC {scale:e}"
            );
            // the strips against the gather, with the gradients
            let st = states(&c, &f);
            let g = density_gradients(None, &k, &c, &grid, &f.cell, &starts, &st);
            let (gc, _) = gather(&k, &c, &grid, &f, &tau, &g, &[]);
            for i in 0..f.len() {
                assert!(close(gc[i].dd, core[i].dd, scale), "{i}");
            }
        }
    }

    /// The scene with a uniform density and pressure-only terms (no viscosity, diffusion,
    /// SPS, XSPH or shifting), renormalised or not, sorted.
    fn pressure_scene(
        periodic: bool,
        renormalised: bool,
    ) -> (WendlandC2, Constants, CellGrid, ParticleSet, Vec<u32>) {
        let (k, mut c, grid, mut f, _) = scene(periodic);
        c.renormalised = renormalised;
        c.alpha_c0 = 0.0;
        c.diffusion = DensityDiffusion::None;
        c.nu = 0.0;
        c.sps = false;
        c.xsph_eps = 0.0;
        c.shift = false;
        c.shift_taylor = false;
        let mut starts = Vec::new();
        CellSorter::default().sort(&grid, &mut f, &mut starts);
        (k, c, grid, f, starts)
    }

    fn pairs_of(
        k: &WendlandC2,
        c: &Constants,
        grid: &CellGrid,
        f: &ParticleSet,
        starts: &[u32],
    ) -> Vec<PairCore> {
        let tau = vec![[0.0; 3]; f.len()];
        no_walls(None, k, c, grid, f, starts, &tau).0
    }

    #[test]
    fn renormalised_continuity_is_exact_for_a_linear_velocity_edges_included() {
        // a uniform density and v = G x: d rho/dt = -rho tr(G) at every particle of the
        // jittered block, its edges and corners included; the plain continuity misses it
        // where the support is cut (by a quarter to a half of it at the edges)
        for periodic in [false, true] {
            // periodic in x: a field of z only (x would jump at the seam)
            let g = if periodic {
                [[0.0, 0.3], [0.0, 0.4]]
            } else {
                [[0.7, 0.3], [-0.2, 0.4]]
            };
            let exact = -1000.0 * (g[0][0] + g[1][1]);
            let mut worst = [0.0f64; 2];
            for (r, renormalised) in [false, true].into_iter().enumerate() {
                let (k, c, grid, mut f, starts) = pressure_scene(periodic, renormalised);
                for i in 0..f.len() {
                    f.rho[i] = 1000.0;
                    f.u[i] = g[0][0] * f.x[i] + g[0][1] * f.z[i];
                    f.w[i] = g[1][0] * f.x[i] + g[1][1] * f.z[i];
                }
                let core = pairs_of(&k, &c, &grid, &f, &starts);
                for r_i in &core {
                    worst[r] = worst[r].max((c.mass * r_i.drho - exact).abs());
                }
            }
            assert!(worst[1] < 1e-9 * exact.abs(), "renormalised: {worst:?}");
            assert!(worst[0] > 0.2 * exact.abs(), "plain: {worst:?}");
        }
    }

    #[test]
    fn renormalised_pressure_force_does_the_work_its_continuity_books_and_keeps_momentum() {
        // sum_a m P_a/rho_a^2 d rho_a/dt + sum_a m v_a . a_a = 0 over the pair terms (the
        // compressive energy's rate against the kinetic energy's), and the forces sum to
        // zero, on the scrambled block (velocities, densities and pressures all varied)
        for periodic in [false, true] {
            for (renormalised, beta) in [(false, 1.0), (true, 1.0), (true, 0.5)] {
                let (k, mut c, grid, f, starts) = pressure_scene(periodic, renormalised);
                c.renormalisation_weight = beta;
                let core = pairs_of(&k, &c, &grid, &f, &starts);
                let m = c.mass;
                let (mut comp, mut kin, mut scale) = (0.0, 0.0, 0.0);
                let (mut px, mut pz, mut pscale) = (0.0, 0.0, 0.0);
                for (i, r) in core.iter().enumerate() {
                    let e = m * f.pt[i] * m * r.drho;
                    let w = m * (f.u[i] * m * r.ax + f.w[i] * m * r.az);
                    comp += e;
                    kin += w;
                    scale += e.abs() + w.abs();
                    px += m * r.ax;
                    pz += m * r.az;
                    pscale += (m * r.ax).abs() + (m * r.az).abs();
                }
                assert!(scale > 0.0 && pscale > 0.0);
                assert!(
                    (comp + kin).abs() < 1e-12 * scale,
                    "renormalised {renormalised}: {comp} + {kin}"
                );
                assert!(
                    px.abs() < 1e-12 * pscale && pz.abs() < 1e-12 * pscale,
                    "momentum {px} {pz}"
                );
            }
        }
    }

    #[test]
    fn clamped_inverse_is_the_inverse_above_the_floor_and_caps_the_stretch_below() {
        // above the floor: the exact inverse (M M^-1 = I)
        let m = [1.3, 0.2, 0.7];
        let i = clamped_inverse(m, 0.5);
        let p = [
            m[0] * i[0] + m[1] * i[1],
            m[0] * i[1] + m[1] * i[2],
            m[1] * i[1] + m[2] * i[2],
        ];
        assert!((p[0] - 1.0).abs() < 1e-14 && p[1].abs() < 1e-14 && (p[2] - 1.0).abs() < 1e-14);
        // a rotated diag(1.2, 0.1): the eigenvector of 1.2 keeps 1/1.2, the other gets 1/0.5
        for t in [0.0f64, 0.3, 1.1, -0.7, std::f64::consts::FRAC_PI_2] {
            let (c, s) = (t.cos(), t.sin());
            let (l1, l2) = (1.2, 0.1);
            let m = [
                l1 * c * c + l2 * s * s,
                (l1 - l2) * c * s,
                l1 * s * s + l2 * c * c,
            ];
            let i = clamped_inverse(m, 0.5);
            let (j1, j2) = (1.0 / 1.2, 2.0);
            let e = [
                j1 * c * c + j2 * s * s,
                (j1 - j2) * c * s,
                j1 * s * s + j2 * c * c,
            ];
            for k in 0..3 {
                assert!((i[k] - e[k]).abs() < 1e-12, "t {t}: {i:?} against {e:?}");
            }
        }
        // both under the floor: (1/floor) I
        let i = clamped_inverse([0.2, 0.05, 0.1], 0.5);
        assert!((i[0] - 2.0).abs() < 1e-12 && i[1].abs() < 1e-12 && (i[2] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn renormalisation_matrix_is_the_identity_inside_and_stretches_the_cut_direction() {
        // a regular lattice: inside, L = I to the lattice's error; on the block's top row
        // (half a support) L_zz is about 2 and L_xx under it; boundary neighbours complete
        // the support (a wall of particles under the block: its bottom row is corrected by
        // no more than the interior)
        let dp = 0.01;
        let h = 1.3 * dp;
        let (k, mut c, _, _, _) = scene(false);
        c.h = h;
        c.support2 = 4.0 * h * h;
        let mut f = ParticleSet::default();
        let mut b = ParticleSet::default();
        let mut id = 0;
        for iz in 0..12 {
            for ix in 0..24 {
                f.push_fluid(
                    id,
                    (ix as f64 + 0.5) * dp,
                    (iz as f64 + 0.5) * dp,
                    0.0,
                    0.0,
                    1000.0,
                );
                id += 1;
            }
        }
        f.finish();
        for iz in 1..=3 {
            for ix in -3..27 {
                b.push_fluid(
                    id,
                    (ix as f64 + 0.5) * dp,
                    (0.5 - iz as f64) * dp,
                    0.0,
                    0.0,
                    1000.0,
                );
                id += 1;
            }
        }
        b.finish();
        let grid = CellGrid::new(-0.05, 0.3, -0.05, 0.2, 2.0 * h);
        let mut starts = Vec::new();
        CellSorter::default().sort(&grid, &mut f, &mut starts);
        let mut bstarts = Vec::new();
        CellSorter::default().sort(&grid, &mut b, &mut bstarts);
        let st = states(&c, &f);
        let matrices = |c: &Constants| {
            let mut lists = StripLists::new();
            renormalisation_matrices(
                None, &k, c, &grid, &f.cell, &starts, &st, &b, &bstarts, &mut lists,
            )
        };
        let lm = matrices(&c);
        let (mut inner, mut top, mut bottom) = (0.0f64, Vec::new(), 0.0f64);
        for (i, l) in lm.iter().enumerate() {
            let (x, z) = (f.x[i], f.z[i]);
            let far_x = x > 3.0 * dp && x < 21.0 * dp;
            if far_x && z > 3.0 * dp && z < 8.0 * dp {
                inner = inner.max((l[0] - 1.0).abs().max(l[1].abs()).max((l[2] - 1.0).abs()));
            }
            if far_x && z > 11.0 * dp {
                top.push(*l);
            }
            if far_x && z < dp {
                bottom = bottom.max((l[0] - 1.0).abs().max(l[1].abs()).max((l[2] - 1.0).abs()));
            }
        }
        eprintln!("|L - I|: interior {inner:.4}, bottom row {bottom:.4}; top rows {top:?}");
        // the lattice sum of the Wendland C2 moments at h = 1.3 dp is 2.7 % off the continuum
        assert!(inner < 0.05, "interior |L - I| {inner}");
        assert!(
            bottom < 2.0 * inner,
            "bottom row over the wall |L - I| {bottom}"
        );
        for l in &top {
            assert!(
                l[2] > 1.6 && l[2] < 2.6 && l[0] < l[2] && l[1].abs() < 0.05,
                "top {l:?}"
            );
        }
        // the defaults' floor (0.5) caps every stretch at 2, and their wall taper (0.02)
        // leaves the rows next to the wall plain and the rows beyond 2h of it as they were
        let mut d = c.clone();
        d.renormalisation_floor = 0.5;
        d.renormalisation_wall_fraction = 0.02;
        let ld = matrices(&d);
        let mut capped = 0;
        for (i, (l, l0)) in ld.iter().zip(&lm).enumerate() {
            let z = f.z[i];
            // the largest eigenvalue of L
            let (m, r) = (
                0.5 * (l[0] + l[2]),
                (0.25 * (l[0] - l[2]).powi(2) + l[1] * l[1]).sqrt(),
            );
            assert!(m + r <= 2.0 + 1e-12, "{i}: {l:?}");
            if z < dp {
                assert_eq!(*l, [1.0, 0.0, 1.0], "row by the wall {i}");
            }
            let (m0, r0) = (
                0.5 * (l0[0] + l0[2]),
                (0.25 * (l0[0] - l0[2]).powi(2) + l0[1] * l0[1]).sqrt(),
            );
            if z > 3.0 * dp && m0 + r0 <= 2.0 {
                assert_eq!(l, l0, "{i} beyond 2h of the wall, under the floor's cap");
            }
            if m0 + r0 > 2.0 {
                capped += 1;
            }
        }
        // the block's corners and some of its edges are capped
        assert!(capped >= 4, "{capped} capped");
    }
}
