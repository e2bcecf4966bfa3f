//! Dam break: collapse of a water column a wide against the back wall (Martin and Moyce
//! 1952; BRIEF section 5; REFERENCES.md 1). Keys: `width_m` (a, default 2.25 in), `height_ratio`
//! (Martin and Moyce's n^2: the column is n^2 a high; 1, the square column, by default; 2 is
//! their tall column, the one most SPH papers compare with), `tank_length_m` (default 6 a).

use super::hydrostatic::{fill_still_water, still_water_walls};
use super::{Probe, domain_around, finish_ids, sound_speed, tank};
use crate::sph::world::Container;
use crate::sph::{ParticleSet, SphError, SphParams, SphWorld, Tait};

/// Martin and Moyce (1952), square column (n^2 = 1): surge front Z = x/a against
/// T = t sqrt(g/a), as reproduced in jax-sph `validation/ref/dambreak_data.py` (and digitised
/// in TrixiParticles.jl `validation/dam_break_2d/exp_surge_front.csv`, agreeing to 0.01);
/// REFERENCES.md 1.2.
pub const MARTIN_MOYCE_SQUARE: [(f64, f64); 20] = [
    (0.43, 1.11),
    (0.62, 1.22),
    (0.80, 1.44),
    (0.97, 1.67),
    (1.14, 1.89),
    (1.29, 2.11),
    (1.45, 2.33),
    (1.62, 2.56),
    (1.76, 2.78),
    (1.93, 3.00),
    (2.07, 3.22),
    (2.24, 3.44),
    (2.40, 3.67),
    (2.54, 3.89),
    (2.71, 4.11),
    (2.87, 4.33),
    (3.04, 4.56),
    (3.21, 4.78),
    (3.29, 4.89),
    (3.32, 5.00),
];

/// Martin and Moyce (1952), square column (n^2 = 1): residual column height at the back
/// wall H = eta/a against tau = t sqrt(g/a), as reproduced in jax-sph
/// `validation/ref/dambreak_data.py` (`time_height`, `y_height`) and digitised independently
/// from Xie (2021), Fig. 7 (REFERENCES.md 1.3, which gives 6.29 and 6.30 for the last time).
/// H steps by 0.111 = 1/4 in over 2.25 in: the surface was timed as it passed quarter-inch
/// marks.
pub const MARTIN_MOYCE_SQUARE_HEIGHT: [(f64, f64); 9] = [
    (0.00, 1.00),
    (0.80, 0.89),
    (1.29, 0.78),
    (1.74, 0.67),
    (2.15, 0.56),
    (2.57, 0.44),
    (3.08, 0.33),
    (4.27, 0.22),
    (6.29, 0.11),
];

pub(super) fn defaults(p: &mut SphParams) {
    let a = 0.05715;
    // the study's 2916 = 54^2 particles
    p.dp_m = a / 54.0;
    // T = t sqrt(g/a) up to 3.2
    p.t_end_s = 3.2 * (a / crate::GRAVITY_M_S2).sqrt();
    p.output_every_s = 0.005;
}

/// The column: `a` wide, `height_ratio a` high (Martin and Moyce's n^2: 1 for the square
/// column, 2 for the tall one of REFERENCES.md 1.4), against the back wall of a tank
/// `tank_len` long.
pub(super) fn build(
    params: SphParams,
    a: f64,
    height_ratio: f64,
    tank_len: f64,
) -> Result<(SphWorld, Probe), SphError> {
    let dp = params.dp_m;
    let g = -params.gravity_m_s2[1];
    let height = height_ratio * a;
    // Mach 0.1 on v_max = sqrt(2 g n^2 a) (BRIEF section 4): c0 = 10.587 m/s for the square
    // column of a = 57.15 mm
    let c0 = sound_speed(&params, (2.0 * g * height).sqrt());
    let eos = Tait::new(params.rho0_kg_m3, c0);
    let n = (a / dp + 1e-9).floor() as usize;
    let rows = (height / dp).round().max(1.0) as usize;
    let top = n as f64 * dp;
    // the column at rest in SPH equilibrium (rows in mass coordinates, hydrostatic.rs)
    let mut fluid = ParticleSet::default();
    fill_still_water(&mut fluid, 0.0, top, 0.0, rows, dp, &eos, g);
    let mut bound = ParticleSet::default();
    tank(
        &mut bound,
        &params,
        &eos,
        tank_len,
        2.0 * a.max(height),
        rows as f64 * dp,
    );
    still_water_walls(&mut bound, 0.0, rows, dp, &eos, g);
    // the dry bed and the far wall carry no water: rho0 (zero pressure). Hydrostatic densities
    // there (as a tank of still water would have) never relax, because a wall particle's density
    // changes only by continuity with passing fluid: the surge would then ride on a bed at the
    // column's bed pressure (570 Pa for a = 57 mm under a layer of ~20 Pa).
    for i in 0..bound.len() {
        if bound.x[i] > top {
            bound.rho[i] = eos.rho0;
        }
    }
    finish_ids(&fluid, &mut bound);
    let dom = domain_around(&fluid, &bound, 4.0 * params.h_m(), 4.0 * a);
    let mut w = SphWorld::new(params, fluid, bound, dom, c0, Vec::new())?;
    w.container = Some(Container {
        x_min: 0.0,
        x_max: tank_len,
        z_min: 0.0,
    });
    Ok((w, Probe::DamBreak { a_m: a }))
}

/// The surge front, m from the back wall: the leading edge `x + dp/2` of the foremost fluid
/// particle within `0.1 a + 2.5 dp` of the bed (REFERENCES.md 1: measure at a small fixed
/// height; the 2.5 dp is [`super::breaking::WET_DP`]: the dynamic wall holds the water about
/// 1.6 dp off its face, so at a/8 a limit of `0.1 a + dp` missed the whole surge tongue and
/// read the front at the column's foot).
pub fn front_m(w: &SphWorld, a: f64) -> f64 {
    let dp = w.params.dp_m;
    let f = &w.fluid;
    let lim = 0.1 * a + super::breaking::WET_DP * dp;
    let mut front = f64::NEG_INFINITY;
    for i in 0..f.len() {
        if f.z[i] < lim {
            front = front.max(f.x[i] + 0.5 * dp);
        }
    }
    front
}

/// The residual column height at the back wall, m: the top `z + dp/2` of the highest fluid
/// particle whose centre is within `2 dp` of the wall's face (x = 0; the first two particle
/// columns), Martin and Moyce's `eta` at the wall (REFERENCES.md 1.3). 0 when there is none.
pub fn column_height_m(w: &SphWorld) -> f64 {
    let dp = w.params.dp_m;
    let f = &w.fluid;
    let mut top = 0.0f64;
    for i in 0..f.len() {
        if f.x[i] < 2.0 * dp {
            top = top.max(f.z[i] + 0.5 * dp);
        }
    }
    top
}
