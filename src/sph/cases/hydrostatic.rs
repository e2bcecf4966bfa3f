//! Still water in a tank, started hydrostatic (no settling needed).

use super::{Probe, domain_around, fill_rect, finish_ids, hydrostatic_density, sound_speed, tank};
use crate::sph::world::Container;
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};

pub(super) fn defaults(p: &mut SphParams) {
    p.dp_m = 0.02;
    p.t_end_s = 2.0;
    p.output_every_s = 0.1;
    // still water: enough artificial viscosity to damp the start-up acoustic ringing of the
    // column (period 4 H / c0) within the run; alpha = 0.01 leaves +-3 % pressure swings
    p.alpha = 0.05;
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
    let eta = layers as f64 * dp;
    let mut fluid = ParticleSet::default();
    fill_rect(&mut fluid, 0.0, length, 0.0, eta, dp, |_, z| {
        hydrostatic_density(&eos, g, eta, z)
    });
    let mut bound = ParticleSet::default();
    tank(
        &mut bound,
        &params,
        &eos,
        length,
        eta + 0.2 * depth + 2.0 * dp,
        eta,
    );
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

/// Largest |P - rho0 g (eta - z)| / (rho0 g (eta - z)) over fluid particles below the top three
/// particle layers.
pub fn pressure_error(w: &SphWorld, eta: f64) -> f64 {
    let eos = w.eos();
    let g = -w.params.gravity_m_s2[1];
    let dp = w.params.dp_m;
    let f = &w.fluid;
    let mut e: f64 = 0.0;
    for i in 0..f.len() {
        if f.z[i] < eta - 3.0 * dp {
            let want = eos.rho0 * g * (eta - f.z[i]);
            e = e.max((eos.pressure(f.rho[i]) - want).abs() / want);
        }
    }
    e
}
