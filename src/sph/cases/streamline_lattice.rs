//! The steady wave's own material lattice: particles on the streamlines of a permanent wave
//! (in the frame moving with it), evenly spaced in travel time along each (issue 6's cnoidal
//! channel, `lattice = streamline`).
//!
//! In the wave's frame the flow is steady, so the stream function psi and the travel time
//! tau along a streamline label the material: a particle keeps its psi, and its tau grows
//! at the rate of the clock. The map (tau, psi) -> (x, z) keeps area (dx dz = dtau dpsi for
//! a steady incompressible flow in 2D), so a lattice regular in (tau, psi) fills the water
//! at the nominal particle area dp^2, and it stays regular in (tau, psi) as the wave carries
//! it: every particle passes through the same sequence of lattice deformations, bunched
//! along the streamlines under the crest (where the water moves with the wave, the speed
//! relative to it `c - u` is least) and spread under the trough. A lattice laid square (or
//! packed) at t = 0 instead starts every material column undeformed at its own phase, and
//! the water that starts under the crest then carries a different lattice from the water
//! that starts under the trough: a material pattern with one cycle per wavelength (the
//! cnoidal channel's crest-height pattern, [`super::cnoidal_channel`]). The still lattice of
//! [`super::surface_fill::columns_counted`] is this one in the long-wave approximation (the
//! deformation uniform over the depth).
//!
//! Construction, over one wavelength L with the wave frame's relative speed `U = c - u`:
//! at `nx` stations x the volume flux `Psi(x, z) = int_bed^z U dz'` (trapezoid on `nz`
//! levels), its total `Q(x)` (the theory's, uniform in x to its truncation); `rows =
//! round(h / dp)` streamlines at `Psi = (j + 1/2) Q / rows`; along each, `tau(x) = int_0^x
//! dx' / U` and its period `T_j = tau(L)`; `n_j = round(T_j Q / (rows dp^2))` particles at
//! `tau = (k + o_j) T_j / n_j`, `o_j = 0` on even rows and `1/2` on odd ones. Each particle
//! then stands for the area `(T_j / n_j)(Q / rows)`, dp^2 to within `1 / (2 n_j)` (rounding).

use crate::sph::SphError;
use crate::waves::WaveKinematics;

/// Stations in x per particle spacing and levels in z per column for the quadratures.
const STATIONS_PER_DP: usize = 8;
const LEVELS: usize = 400;

/// The positions (x, z), bed at z = 0 and still level at `depth_m`, of the streamline
/// lattice of `wave` over `[0, L)` for a crest at x = 0 (add the crest's position and wrap
/// for other phases). `wavelength_m` must be the wave's period in x. Fails (naming the
/// `lattice` key) where the water moves as fast as the wave somewhere (`c - u <= 0`: a wave
/// at its limit has no travel-time labels there).
pub fn streamline_lattice(
    wave: &impl WaveKinematics,
    depth_m: f64,
    wavelength_m: f64,
    dp_m: f64,
) -> Result<Vec<(f64, f64)>, SphError> {
    let c = wave.celerity_m_s();
    let relative = |x: f64, z: f64| -> Result<f64, SphError> {
        let u = c - wave.velocity(x, z - depth_m, 0.0).0;
        if u > 0.0 {
            Ok(u)
        } else {
            Err(SphError::invalid(
                "lattice",
                format!(
                    "streamline: the water at ({x:.4}, {z:.4}) m moves at the wave's celerity {c:.4} m/s or faster"
                ),
            ))
        }
    };
    let nx = ((wavelength_m / dp_m).ceil() as usize) * STATIONS_PER_DP;
    let xs: Vec<f64> = (0..=nx)
        .map(|i| wavelength_m * i as f64 / nx as f64)
        .collect();
    let rows = (depth_m / dp_m).round().max(1.0) as usize;
    // z of every streamline at every station
    let mut zr = vec![vec![0.0; nx + 1]; rows];
    let mut q_mean = 0.0;
    for (i, &x) in xs.iter().enumerate() {
        let top = depth_m + wave.eta(x, 0.0);
        let dz = top / LEVELS as f64;
        let mut psi = vec![0.0; LEVELS + 1];
        let mut u_prev = relative(x, 0.0)?;
        for l in 1..=LEVELS {
            let z = l as f64 * dz;
            let u = relative(x, z)?;
            psi[l] = psi[l - 1] + 0.5 * (u + u_prev) * dz;
            u_prev = u;
        }
        let q = psi[LEVELS];
        if i < nx {
            q_mean += q / nx as f64;
        }
        let mut l = 0;
        for (j, row) in zr.iter_mut().enumerate() {
            let target = (j as f64 + 0.5) / rows as f64 * q;
            while l + 1 < LEVELS && psi[l + 1] < target {
                l += 1;
            }
            let f = (target - psi[l]) / (psi[l + 1] - psi[l]);
            row[i] = (l as f64 + f) * dz;
        }
    }
    let mut out = Vec::new();
    for (j, row) in zr.iter().enumerate() {
        // travel time along the streamline (trapezoid in x)
        let mut tau = vec![0.0; nx + 1];
        let inv = |i: usize| relative(xs[i], row[i]).map(|u| 1.0 / u);
        let mut prev = inv(0)?;
        for i in 1..=nx {
            let cur = inv(i)?;
            tau[i] = tau[i - 1] + 0.5 * (prev + cur) * (xs[i] - xs[i - 1]);
            prev = cur;
        }
        let period = tau[nx];
        let n = (period * q_mean / (rows as f64 * dp_m * dp_m))
            .round()
            .max(1.0) as usize;
        let offset = if j % 2 == 1 { 0.5 } else { 0.0 };
        let mut i = 0;
        for k in 0..n {
            let t = (k as f64 + offset) * period / n as f64;
            while i + 1 < nx && tau[i + 1] < t {
                i += 1;
            }
            let f = (t - tau[i]) / (tau[i + 1] - tau[i]);
            let x = xs[i] + f * (xs[i + 1] - xs[i]);
            let z = row[i] + f * (row[i + 1] - row[i]);
            out.push((x, z));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::cases::cnoidal_tank::reference_wave;

    /// Integrate the wave frame's flow backwards (velocity `(c - u, -w)`, so x grows) from
    /// `(x, z)` until x reaches `x_end` (RK4 in x: dz/dx = -w / (c - u), dt/dx = 1 / (c - u)).
    /// Returns (z, elapsed time).
    fn follow(wave: &impl WaveKinematics, depth: f64, x: f64, z: f64, x_end: f64) -> (f64, f64) {
        let c = wave.celerity_m_s();
        let f = |x: f64, z: f64| {
            let (u, w) = wave.velocity(x, z - depth, 0.0);
            (-w / (c - u), 1.0 / (c - u))
        };
        let steps = 400;
        let hx = (x_end - x) / steps as f64;
        let (mut xx, mut zz, mut t) = (x, z, 0.0);
        for _ in 0..steps {
            let k1 = f(xx, zz);
            let k2 = f(xx + 0.5 * hx, zz + 0.5 * hx * k1.0);
            let k3 = f(xx + 0.5 * hx, zz + 0.5 * hx * k2.0);
            let k4 = f(xx + hx, zz + hx * k3.0);
            zz += hx / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            t += hx / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            xx += hx;
        }
        (zz, t)
    }

    #[test]
    fn the_lattice_is_carried_onto_itself_by_the_steady_wave() {
        // H/h 0.4 (the cnoidal channel's check), 20 per depth
        let (depth, wl, dp) = (0.3, 2.0, 0.015);
        let wave = reference_wave(depth, 0.4, wl).unwrap();
        let c = wave.celerity_m_s();
        let pts = streamline_lattice(&wave, depth, wl, dp).unwrap();
        // rows: a new one starts where x falls back
        let mut rows: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (i, &p) in pts.iter().enumerate() {
            if i > 0 && p.0 < pts[i - 1].0 {
                rows.push(Vec::new());
            }
            rows.last_mut().unwrap().push(p);
        }
        assert_eq!(rows.len(), 20);
        // each particle stands for dp^2: rows x (L / dp) particles to the rows' rounding
        let n: usize = rows.iter().map(Vec::len).sum();
        assert!((n as f64 - 20.0 * wl / dp).abs() <= 10.0, "{n} particles");
        for (j, row) in rows.iter().enumerate() {
            for &(x, z) in row {
                let top = depth + wave.eta(x, 0.0);
                assert!(z > 0.0 && z < top, "row {j}: ({x}, {z}) outside the water");
            }
            // the steady flow carries each particle onto the next one of its row in the same
            // time (the row's spacing in tau), independently of the lattice's quadratures
            let mut times = Vec::new();
            for w in row.windows(2).step_by(7) {
                let (z_end, t) = follow(&wave, depth, w[0].0, w[0].1, w[1].0);
                assert!(
                    (z_end - w[1].1).abs() < 1e-3 * dp,
                    "row {j}: the streamline from {:?} reaches {z_end} at x {}, the next particle is at {}",
                    w[0],
                    w[1].0,
                    w[1].1
                );
                times.push(t);
            }
            let mean = times.iter().sum::<f64>() / times.len() as f64;
            for t in &times {
                assert!(
                    (t - mean).abs() < 1e-3 * mean,
                    "row {j}: {t} against {mean}"
                );
            }
            // and that time is dp / c (area dp^2 = dtau dpsi with dpsi = c h / rows = c dp)
            // to the rounding of the row's count
            let tol = 0.5 / row.len() as f64 + 1e-3;
            assert!(
                (mean * c / dp - 1.0).abs() < tol,
                "row {j}: dtau c / dp = {}",
                mean * c / dp
            );
        }
    }

    /// A uniform current as fast as its "wave": no travel time to label the water by.
    struct Overtaking;
    impl WaveKinematics for Overtaking {
        fn depth_m(&self) -> f64 {
            0.3
        }
        fn celerity_m_s(&self) -> f64 {
            1.0
        }
        fn eta(&self, _x: f64, _t: f64) -> f64 {
            0.0
        }
        fn velocity(&self, _x: f64, _z: f64, _t: f64) -> (f64, f64) {
            (1.0, 0.0)
        }
        fn pressure_over_density(&self, _x: f64, _z: f64, _t: f64) -> f64 {
            0.0
        }
    }

    #[test]
    fn water_as_fast_as_the_wave_is_refused_with_the_key() {
        let e = streamline_lattice(&Overtaking, 0.3, 2.0, 0.03).unwrap_err();
        assert!(e.to_string().contains("lattice"), "{e}");
    }
}
