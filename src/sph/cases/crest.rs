//! Free-surface elevation and crests of wave cases, measured from the particles.
//!
//! The surface over a column of width `bin` is the top of the highest fluid particle in it,
//! `z_top + dp / 2` (the top particle of still or initialised water sits half a spacing under the
//! surface, [`super::surface_fill`]). A crest is the highest such point, refined by a
//! least-squares parabola through the columns within `window` of it, which averages the
//! particle-scale jitter of single columns (about 0.1 dp) over many columns.

use crate::sph::SphWorld;

/// Surface elevation on columns: `(x_centre_m, z_surface_m)` for every column of width
/// `bin_m` between `x0_m` and `x1_m` that holds a fluid particle.
pub fn surface_profile(w: &SphWorld, x0_m: f64, x1_m: f64, bin_m: f64) -> Vec<(f64, f64)> {
    let n = (((x1_m - x0_m) / bin_m).ceil().max(1.0)) as usize;
    let mut top = vec![f64::NEG_INFINITY; n];
    let f = &w.fluid;
    for i in 0..f.len() {
        let x = f.x[i];
        if x < x0_m || x >= x1_m {
            continue;
        }
        let k = (((x - x0_m) / bin_m) as usize).min(n - 1);
        top[k] = top[k].max(f.z[i]);
    }
    let half = 0.5 * w.params.dp_m;
    top.iter()
        .enumerate()
        .filter(|(_, z)| z.is_finite())
        .map(|(k, z)| (x0_m + (k as f64 + 0.5) * bin_m, z + half))
        .collect()
}

/// Surface elevation over a flat bed at `bed_m` from the water's volume: `z(x) = bed +
/// sum_i (m_i / rho0) G(x - x_i)` on bins of width `bin_m` over `[x0_m, x1_m)`, with `G` a
/// Gaussian of standard deviation `1.5 dp` (truncated at 4 sigma, each particle's weights
/// normalised on the bins, so the profile holds exactly the particles' volume).
/// Each particle stands for the area `m / rho0 = dp^2` of water (the lattice is laid out at
/// that area per particle; `m / rho` would read a column low by the weak compressibility's
/// mean `p / (rho c0^2)`, 0.5 % of the depth at Mach 0.1, which the positions do not show), so
/// this is the depth that holds the water above each point, independent of how the particles of a column are arranged: unlike
/// the top particle ([`surface_profile`]) it does not read a crest low where the wave has
/// stretched columns laid out for a trough (a surface-following lattice does not travel with
/// the wave). A sum over a lattice of column spacing <= 1.2 dp with sigma = 1.5 dp is uniform to
/// ~exp(-2 pi^2 1.5^2 / 1.2^2) ~ 1e-13; the smoothing lowers a crest of curvature `z''` by
/// `|z''| sigma^2 / 2` (for the study's trains at 20 particles per depth about 1 % of the crest
/// elevation, the same at every time, so ratios of heights are unaffected). Only for
/// single-valued surfaces (before overturning). With `period_m`, particles within 4 sigma of
/// one end also count at the other (a periodic channel).
pub fn volume_profile(
    w: &SphWorld,
    x0_m: f64,
    x1_m: f64,
    bin_m: f64,
    bed_m: f64,
    period_m: Option<f64>,
) -> Vec<(f64, f64)> {
    let n = (((x1_m - x0_m) / bin_m).ceil().max(1.0)) as usize;
    let sigma = 1.5 * w.params.dp_m;
    let reach = 4.0 * sigma;
    let nb = (reach / bin_m).ceil() as isize;
    // the Gaussian truncated at 4 sigma; each particle's weights are normalised on the bins
    // of its window (those outside the range included), so the profile holds exactly the
    // particles' volume: sum_k depth_k bin = N v
    let g = |d: f64| (-0.5 * (d / sigma).powi(2)).exp();
    let mut depth = vec![0.0; n];
    let mut count = vec![0u32; n];
    let f = &w.fluid;
    let v = w.consts.mass / w.params.rho0_kg_m3;
    let mut add = |x: f64, v: f64| {
        let kc = ((x - x0_m) / bin_m).floor() as isize;
        let weight = |k: isize| {
            let d = x0_m + (k as f64 + 0.5) * bin_m - x;
            if d.abs() <= reach { g(d) } else { 0.0 }
        };
        let total: f64 = ((kc - nb)..=(kc + nb)).map(weight).sum();
        for k in (kc - nb)..=(kc + nb) {
            if k < 0 || k >= n as isize {
                continue;
            }
            let wk = weight(k);
            if wk > 0.0 {
                depth[k as usize] += v * wk / (total * bin_m);
                count[k as usize] += 1;
            }
        }
    };
    for i in 0..f.len() {
        let x = f.x[i];
        add(x, v);
        if let Some(per) = period_m {
            if x - x0_m < reach {
                add(x + per, v);
            }
            if x1_m - x < reach {
                add(x - per, v);
            }
        }
    }
    depth
        .iter()
        .zip(&count)
        .enumerate()
        .filter(|(_, (_, c))| **c > 0)
        .map(|(k, (d, _))| (x0_m + (k as f64 + 0.5) * bin_m, bed_m + d))
        .collect()
}

/// The crest of a surface profile: the highest point refined by a least-squares parabola
/// through the points within `window_m` of it (at least three points; otherwise the highest
/// point itself). Returns `(x_m, z_m)`.
pub fn crest(profile: &[(f64, f64)], window_m: f64) -> Option<(f64, f64)> {
    let &(xm, zm) = profile.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    let pts: Vec<(f64, f64)> = profile
        .iter()
        .filter(|(x, _)| (x - xm).abs() <= window_m)
        .map(|&(x, z)| (x - xm, z))
        .collect();
    if pts.len() < 3 {
        return Some((xm, zm));
    }
    match fit_parabola(&pts) {
        Some((a, b, c)) if a < 0.0 => {
            let xv = (-b / (2.0 * a)).clamp(-window_m, window_m);
            Some((xm + xv, c + b * xv + a * xv * xv))
        }
        _ => Some((xm, zm)),
    }
}

/// Least-squares `z = c + b x + a x^2`; returns `(a, b, c)`.
fn fit_parabola(pts: &[(f64, f64)]) -> Option<(f64, f64, f64)> {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for &(x, z) in pts {
        let v = nalgebra::Vector3::new(1.0, x, x * x);
        m += v * v.transpose();
        r += v * z;
    }
    let s = m.lu().solve(&r)?;
    Some((s[2], s[1], s[0]))
}

/// Straight-line least-squares fit `y = a + b x`; returns `(a, b)`.
pub fn line_fit(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return None;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let b = sxy / sxx;
    Some((my - b * mx, b))
}

/// Harmonics of a wave train's surface over whole wavelengths: for n = 1..=`n_max`, the
/// amplitude `A_n` (m) of `cos(n k x)` in `z(x) - mean_level_m` (k = 2 pi / `wavelength_m`,
/// the discrete Fourier sum over the columns `prof`, which must cover whole wavelengths at a
/// uniform spacing) and its phase `phi_n` relative to n times the first harmonic's, in
/// (-pi, pi]: the harmonic is `A_n cos(n k (x - x_c) + phi_n)` with `x_c` the first
/// harmonic's crest (a harmonic shifted towards +x has a negative phase).
///
/// A wave of permanent form, `sum_n A_n cos(n k (x - x_c))`, has every relative phase 0 at
/// every time: its harmonics are bound to the first. A free harmonic (one that travels at its
/// own linear speed, released where a wave is made or a numerical wave is not the theory's)
/// beats with the bound one, so the measured harmonic's amplitude and relative phase swing:
/// a free part of ratio r to the bound one swings the phase by up to asin(r) either side.
///
/// `sigma_m` undoes a Gaussian smoothing of that standard deviation (the
/// [`volume_profile`]'s 1.5 dp): a Gaussian multiplies `cos(n k x)` by
/// `exp(-(n k sigma)^2 / 2)`, so the amplitudes are divided by it (0 for none).
pub fn surface_harmonics(
    prof: &[(f64, f64)],
    mean_level_m: f64,
    wavelength_m: f64,
    sigma_m: f64,
    n_max: usize,
) -> Vec<(f64, f64)> {
    let k = 2.0 * std::f64::consts::PI / wavelength_m;
    let np = prof.len().max(1) as f64;
    let coeff: Vec<(f64, f64)> = (1..=n_max)
        .map(|n| {
            let kn = n as f64 * k;
            let (mut re, mut im) = (0.0, 0.0);
            for &(x, z) in prof {
                let (sn, cn) = (kn * x).sin_cos();
                re += (z - mean_level_m) * cn;
                im -= (z - mean_level_m) * sn;
            }
            let gain = (-0.5 * (kn * sigma_m).powi(2)).exp();
            (2.0 * re / np / gain, 2.0 * im / np / gain)
        })
        .collect();
    let p1 = coeff[0].1.atan2(coeff[0].0);
    coeff
        .iter()
        .enumerate()
        .map(|(j, &(re, im))| {
            let rel = im.atan2(re) - (j + 1) as f64 * p1;
            // wrap to (-pi, pi]
            let tau = 2.0 * std::f64::consts::PI;
            let w = rel - tau * ((rel + std::f64::consts::PI) / tau).ceil() + tau;
            (re.hypot(im), if j == 0 { 0.0 } else { w })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn harmonics_of_a_steady_train_are_bound_and_a_free_one_swings_the_phase() {
        // 4 wavelengths of 2 m on 800 columns, a steady train with its crest at x_c = 0.37 m
        let (l, xc, mean) = (2.0, 0.37, 0.3);
        let k = 2.0 * std::f64::consts::PI / l;
        let a = [0.054, 0.015, 0.004, 0.0013];
        let xs: Vec<f64> = (0..800).map(|i| (i as f64 + 0.5) * 0.01).collect();
        let steady = |x: f64| {
            mean + a
                .iter()
                .enumerate()
                .map(|(j, an)| an * ((j + 1) as f64 * k * (x - xc)).cos())
                .sum::<f64>()
        };
        let prof: Vec<(f64, f64)> = xs.iter().map(|&x| (x, steady(x))).collect();
        let h = surface_harmonics(&prof, mean, l, 0.0, 4);
        for (j, &(amp, ph)) in h.iter().enumerate() {
            // exact discrete orthogonality on whole wavelengths: round-off only
            assert!((amp - a[j]).abs() < 1e-12, "A{} {amp} vs {}", j + 1, a[j]);
            assert!(ph.abs() < 1e-9, "phase {} {ph}", j + 1);
        }
        // a free third harmonic of a fifth of the bound one, a quarter period ahead of it:
        // amplitude sqrt(1.04) A3, relative phase -atan(0.2) = -11.31 degrees (shifted to +x)
        let free = |x: f64| 0.2 * a[2] * (3.0 * k * (x - xc) - 0.5 * std::f64::consts::PI).cos();
        let prof: Vec<(f64, f64)> = xs.iter().map(|&x| (x, steady(x) + free(x))).collect();
        let h = surface_harmonics(&prof, mean, l, 0.0, 4);
        assert!((h[2].0 - 1.04f64.sqrt() * a[2]).abs() < 1e-12);
        assert!((h[2].1.to_degrees() + 0.2f64.atan().to_degrees()).abs() < 1e-9);
        assert!((h[1].0 - a[1]).abs() < 1e-12 && h[1].1.abs() < 1e-9);
        // a Gaussian smoothing of sigma is undone: cos(n k x) exp(-(n k sigma)^2 / 2)
        let sigma = 0.0225;
        let prof: Vec<(f64, f64)> = xs
            .iter()
            .map(|&x| {
                let z = a
                    .iter()
                    .enumerate()
                    .map(|(j, an)| {
                        let kn = (j + 1) as f64 * k;
                        an * (-0.5 * (kn * sigma).powi(2)).exp() * (kn * (x - xc)).cos()
                    })
                    .sum::<f64>();
                (x, mean + z)
            })
            .collect();
        let h = surface_harmonics(&prof, mean, l, sigma, 4);
        for (j, &(amp, _)) in h.iter().enumerate() {
            assert!(
                (amp - a[j]).abs() < 1e-12,
                "smoothed A{} {amp} vs {}",
                j + 1,
                a[j]
            );
        }
    }

    use super::*;

    #[test]
    fn crest_of_a_sampled_sech2_is_found_between_columns() {
        // eta = H sech^2(k (x - xc)) sampled on 1 cm columns, crest between two columns
        let (h, k, xc) = (0.06, 1.3, 2.0037);
        let prof: Vec<(f64, f64)> = (0..400)
            .map(|i| {
                let x = 0.005 + 0.01 * i as f64;
                (x, 0.3 + h / (k * (x - xc)).cosh().powi(2))
            })
            .collect();
        let (x, z) = crest(&prof, 0.17).unwrap();
        assert!((x - xc).abs() < 1e-4, "{x}");
        // the parabola through +-0.17 m of a sech^2 with k = 1.3 undershoots by < 0.5 %
        assert!((z - 0.36).abs() < 0.005 * h, "{z}");
        let (a, b) = line_fit(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]).unwrap();
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12);
    }
}
