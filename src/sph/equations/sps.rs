//! Sub-particle-scale (SPS) turbulence stresses (Dalrymple and Rogers 2006; REFERENCES.md 5.4):
//! `tau/rho = nu_t (2 S - 2/3 S_kk I) - 2/3 C_I Delta^2 |S|^2 I`, `nu_t = (C_s Delta)^2 |S|`,
//! `|S| = sqrt(2 S_ij S_ij)`, `C_s = 0.12`, `C_I = 0.0066`, `Delta = dp/sqrt(2)`,
//! with the velocity gradient `dv_i/dx_j = -sum_b V_b v_ab,i dW/dx_j`.

use crate::sph::ParticleSet;
use crate::sph::kernel::Kernel;
use crate::sph::neighbours::CellGrid;

/// Smagorinsky constant C_s.
pub const C_S: f64 = 0.12;
/// Blin constant C_I.
pub const C_I: f64 = 0.0066;

/// SPS stress of fluid particle `i` divided by rho_i^2, as `[xx, xz, zz]` (m^5/(kg s^2)),
/// ready for the momentum sum `sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad W`.
#[allow(clippy::too_many_arguments)]
pub fn sps_tau<K: Kernel>(
    i: usize,
    k: &K,
    support2: f64,
    mass: f64,
    dp: f64,
    grid: &CellGrid,
    f: &ParticleSet,
    fstarts: &[u32],
) -> [f64; 3] {
    let (xi, zi, ui, wi) = (f.x[i], f.z[i], f.u[i], f.w[i]);
    let (mut gxx, mut gxz, mut gzx, mut gzz) = (0.0, 0.0, 0.0, 0.0);
    for (a, e, ox) in grid.block(f.cell[i], fstarts) {
        for j in a..e {
            let dx = xi - ox - f.x[j];
            let dz = zi - f.z[j];
            let r2 = dx * dx + dz * dz;
            if !(r2 < support2 && r2 > 0.0) {
                continue;
            }
            let fac = k.grad_factor(r2.sqrt());
            let v = mass / f.rho[j];
            let du = ui - f.u[j];
            let dw = wi - f.w[j];
            gxx -= v * du * fac * dx;
            gxz -= v * du * fac * dz;
            gzx -= v * dw * fac * dx;
            gzz -= v * dw * fac * dz;
        }
    }
    let sxx = gxx;
    let szz = gzz;
    let sxz = 0.5 * (gxz + gzx);
    let s_mod = (2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)).sqrt();
    let delta = dp / std::f64::consts::SQRT_2;
    let nu_t = (C_S * delta).powi(2) * s_mod;
    let skk = sxx + szz;
    let iso = (2.0 / 3.0) * C_I * delta * delta * s_mod * s_mod;
    let inv_r2 = 1.0 / f.rho[i];
    [
        (nu_t * (2.0 * sxx - (2.0 / 3.0) * skk) - iso) * inv_r2,
        nu_t * 2.0 * sxz * inv_r2,
        (nu_t * (2.0 * szz - (2.0 / 3.0) * skk) - iso) * inv_r2,
    ]
}
