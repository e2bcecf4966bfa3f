//! Variable time step (BRIEF eq. 19; REFERENCES.md 5.7, the DualSPHysics form):
//! `dt = CFL min( sqrt(h / max|a|), h / (max(c0, 10 v_max) + max_ab h |v_ab . r_ab|/(r^2+eta^2)) )`.

/// The CFL step, s, from the largest acceleration (m/s^2), the largest viscous signal
/// `h |v.r|/(r^2+eta^2)` (m/s) and the largest speed (m/s).
pub fn cfl_step(cfl: f64, h: f64, c0: f64, a_max: f64, sig_max: f64, v_max: f64) -> f64 {
    let dt_f = if a_max > 0.0 {
        (h / a_max).sqrt()
    } else {
        f64::INFINITY
    };
    let dt_cv = h / (c0.max(10.0 * v_max) + sig_max);
    cfl * dt_f.min(dt_cv)
}

/// The preferred (acoustic) step `CFL h / c0`, s: a run whose step falls below 1/16 of it is
/// declared diverged.
pub fn preferred_step(cfl: f64, h: f64, c0: f64) -> f64 {
    cfl * h / c0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cfl_step_picks_the_binding_limit() {
        // fluid at rest under gravity: acoustic limit h/c0 = 1e-3 beats sqrt(h/g) = 0.0319
        let dt = cfl_step(0.2, 0.01, 10.0, 9.81, 0.0, 0.0);
        assert!((dt - 0.2 * 0.01 / 10.0).abs() < 1e-15);
        // a huge acceleration binds
        let dt = cfl_step(0.2, 0.01, 10.0, 1e6, 0.0, 0.0);
        assert!((dt - 0.2 * (0.01f64 / 1e6).sqrt()).abs() < 1e-15);
        // fast flow: 10 v_max replaces c0
        let dt = cfl_step(0.2, 0.01, 10.0, 9.81, 5.0, 2.0);
        assert!((dt - 0.2 * 0.01 / (20.0 + 5.0)).abs() < 1e-15);
    }
}
