//! Elliptic drop (Monaghan 1994; BRIEF eq. 22, REFERENCES.md 2): a circle of radius R with
//! velocity (-A0 x, A0 z), no gravity, started with its exact pressure field
//! `p = p0 (1 - r^2/R^2)`, `p0 = rho A0^2 R^2 / 2`.

use super::{Probe, domain_around, set_kinematics};
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};

pub(super) fn defaults(p: &mut SphParams) {
    // the study's 1884 particles on a square lattice in a unit circle: dp = sqrt(pi/1884)
    p.dp_m = (std::f64::consts::PI / 1884.0).sqrt();
    p.t_end_s = 0.008;
    p.output_every_s = 0.0002;
    p.gravity_m_s2 = [0.0, 0.0];
    p.alpha = 0.0;
    p.c0_m_s = Some(1400.0);
}

pub(super) fn build(
    params: SphParams,
    radius: f64,
    a0: f64,
) -> Result<(SphWorld, Probe), SphError> {
    let dp = params.dp_m;
    let c0 = super::sound_speed(&params, a0 * radius);
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let mut fluid = ParticleSet::default();
    let n = (radius / dp).ceil() as i64 + 1;
    for j in -n..n {
        for i in -n..n {
            let x = (i as f64 + 0.5) * dp;
            let z = (j as f64 + 0.5) * dp;
            if x * x + z * z < radius * radius {
                let id = fluid.len() as u32;
                fluid.push_fluid(id, x, z, 0.0, 0.0, eos.rho0);
            }
        }
    }
    let p0 = 0.5 * eos.rho0 * a0 * a0 * radius * radius;
    set_kinematics(&mut fluid, &eos, |x, z| {
        (
            -a0 * x,
            a0 * z,
            p0 * (1.0 - (x * x + z * z) / (radius * radius)),
        )
    });
    let z2_0 = fluid.z.iter().map(|z| z * z).sum::<f64>() / fluid.len() as f64;
    let bound = ParticleSet::default();
    // room for the drop to stretch to b = 4 R (t about 20 ms at A0 = 100/s)
    let mut dom = domain_around(&fluid, &bound, 0.5 * radius, 0.0);
    dom[2] = -4.0 * radius;
    dom[3] = 4.0 * radius;
    let w = SphWorld::new(params, fluid, bound, dom, c0, Vec::new())?;
    Ok((w, Probe::EllipticDrop { z2_0 }))
}
