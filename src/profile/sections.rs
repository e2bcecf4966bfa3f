//! Piecewise-linear slope sections of a profile.
//!
//! The profile depth d(s) is split into contiguous sections, each fitted by a straight line in
//! least squares; the breakpoints are the global optimum for each number of sections (dynamic
//! programming over prefix sums, Bellman 1961, "On the approximation of curves by line
//! segments using dynamic programming", CACM 4(6), doi:10.1145/366573.366611), and the number of
//! sections is chosen by the Bayesian information criterion
//! `n ln(RSS/n) + (3K - 1) ln n` (two line parameters per section and K - 1 breakpoints).

/// One straight section of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeSection {
    /// Start, m along the profile.
    pub s_start_m: f64,
    /// End, m along the profile.
    pub s_end_m: f64,
    /// Depth at the start of the fitted line, m.
    pub depth_start_m: f64,
    /// Depth at the end of the fitted line, m.
    pub depth_end_m: f64,
    /// Seabed slope: rise of the bed per metre shoreward (positive when shoaling).
    pub slope: f64,
    /// Root-mean-square misfit of the section, m.
    pub rms_m: f64,
}

impl SlopeSection {
    /// The slope as the denominator N of "1:N" (BRIEF eq. 28's G); infinite on a flat bed,
    /// negative where the bed deepens shoreward.
    pub fn gradient_denominator(&self) -> f64 {
        1.0 / self.slope
    }
}

struct Prefix {
    n: Vec<f64>,
    s: Vec<f64>,
    d: Vec<f64>,
    ss: Vec<f64>,
    sd: Vec<f64>,
    dd: Vec<f64>,
}

impl Prefix {
    fn new(s: &[f64], d: &[f64]) -> Self {
        let m = s.len() + 1;
        let mut p = Prefix {
            n: vec![0.0; m],
            s: vec![0.0; m],
            d: vec![0.0; m],
            ss: vec![0.0; m],
            sd: vec![0.0; m],
            dd: vec![0.0; m],
        };
        // Centre s for conditioning.
        let s0 = s[0];
        for k in 0..s.len() {
            let (x, y) = (s[k] - s0, d[k]);
            p.n[k + 1] = p.n[k] + 1.0;
            p.s[k + 1] = p.s[k] + x;
            p.d[k + 1] = p.d[k] + y;
            p.ss[k + 1] = p.ss[k] + x * x;
            p.sd[k + 1] = p.sd[k] + x * y;
            p.dd[k + 1] = p.dd[k] + y * y;
        }
        p
    }

    /// Line fit of points a..b (exclusive b): (slope of d on s, intercept at s0, rss).
    fn fit(&self, a: usize, b: usize) -> (f64, f64, f64) {
        let n = self.n[b] - self.n[a];
        let sx = self.s[b] - self.s[a];
        let sy = self.d[b] - self.d[a];
        let sxx = self.ss[b] - self.ss[a];
        let sxy = self.sd[b] - self.sd[a];
        let syy = self.dd[b] - self.dd[a];
        let vxx = sxx - sx * sx / n;
        let vxy = sxy - sx * sy / n;
        let vyy = syy - sy * sy / n;
        if vxx <= 0.0 {
            return (0.0, sy / n, vyy.max(0.0));
        }
        let beta = vxy / vxx;
        let alpha = (sy - beta * sx) / n;
        (beta, alpha, (vyy - beta * vxy).max(0.0))
    }
}

/// Fit at most `max_sections` straight sections, each at least `min_points` points long, to
/// depth `d` against distance `s` (increasing). The number of sections is the fewest whose
/// overall rms misfit is within `tolerance_m` (use the survey accuracy, e.g. 0.05 m: a smooth
/// curve is not cut into pieces finer than the data can show); when no number reaches it, the
/// one the BIC prefers. Returns the sections in order; empty when there are fewer than
/// `min_points` points.
pub fn fit_sections(
    s: &[f64],
    d: &[f64],
    max_sections: usize,
    min_points: usize,
    tolerance_m: f64,
) -> Vec<SlopeSection> {
    let n = s.len().min(d.len());
    let min_points = min_points.max(2);
    if n < min_points || max_sections == 0 {
        return Vec::new();
    }
    let pre = Prefix::new(&s[..n], &d[..n]);
    let kmax = max_sections.min(n / min_points);
    // cost[k][b]: best rss of the first b points in k sections; arg[k][b]: start of the last.
    let inf = f64::INFINITY;
    let mut cost = vec![vec![inf; n + 1]; kmax + 1];
    let mut arg = vec![vec![0usize; n + 1]; kmax + 1];
    cost[0][0] = 0.0;
    #[allow(clippy::needless_range_loop)] // k indexes both the previous and the current row
    for k in 1..=kmax {
        for b in (k * min_points)..=n {
            let mut best = inf;
            let mut best_a = 0;
            for a in ((k - 1) * min_points)..=(b - min_points) {
                let c0 = cost[k - 1][a];
                if !c0.is_finite() {
                    continue;
                }
                let c = c0 + pre.fit(a, b).2;
                if c < best {
                    best = c;
                    best_a = a;
                }
            }
            cost[k][b] = best;
            arg[k][b] = best_a;
        }
    }
    // Model selection by BIC; a floor on the rss keeps noise-free data from always
    // preferring more sections.
    let nf = n as f64;
    let scale = {
        let (_, _, rss) = pre.fit(0, n);
        (rss / nf).max(1e-300)
    };
    let mut best_k = 1;
    let mut best_bic = inf;
    let within = (1..=kmax).find(|&k| (cost[k][n] / nf).sqrt() <= tolerance_m);
    for (k, row) in cost.iter().enumerate().skip(1) {
        let rss = row[n].max(1e-12 * scale * nf);
        let bic = nf * (rss / nf).ln() + (3 * k - 1) as f64 * nf.ln();
        if bic < best_bic - 1e-9 {
            best_bic = bic;
            best_k = k;
        }
    }
    if let Some(k) = within {
        best_k = k;
    }
    // Backtrack.
    let mut bounds = Vec::with_capacity(best_k);
    let mut b = n;
    for k in (1..=best_k).rev() {
        let a = arg[k][b];
        bounds.push((a, b));
        b = a;
    }
    bounds.reverse();
    let s0 = s[0];
    bounds
        .into_iter()
        .map(|(a, b)| {
            let (beta, alpha, rss) = pre.fit(a, b);
            let (sa, sb) = (s[a], s[b - 1]);
            SlopeSection {
                s_start_m: sa,
                s_end_m: sb,
                depth_start_m: alpha + beta * (sa - s0),
                depth_end_m: alpha + beta * (sb - s0),
                slope: -beta,
                rms_m: (rss / (b - a) as f64).sqrt(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random noise in [-1, 1] (a fixed LCG; reproducible).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// A synthetic profile shaped like the study's (BRIEF section 3): 8.5 m deep, 1:320 over
    /// 600 m, then 1:22 and 1:77 to the shore, sampled every 2 m with +-5 cm uniform noise
    /// (the survey's RTK accuracy). The fit must find three sections with the breakpoints
    /// within 10 m and the slope denominators within 10 % (the 1:320 section loses only 1.9 m
    /// of depth over 600 m, so its slope is the least certain: about +-2 % from noise alone).
    #[test]
    fn three_sections_are_recovered_from_a_noisy_profile() {
        let (b1, b2) = (600.0, 700.0);
        let depth = |s: f64| {
            let d1 = 8.5 - s / 320.0;
            if s <= b1 {
                d1
            } else if s <= b2 {
                (8.5 - b1 / 320.0) - (s - b1) / 22.0
            } else {
                (8.5 - b1 / 320.0) - (b2 - b1) / 22.0 - (s - b2) / 77.0
            }
        };
        let mut seed = 42;
        let s: Vec<f64> = (0..=500).map(|q| q as f64 * 2.0).collect();
        let d: Vec<f64> = s
            .iter()
            .map(|&x| depth(x) + 0.05 * noise(&mut seed))
            .collect();
        let sec = fit_sections(&s, &d, 5, 5, 0.0);
        assert_eq!(sec.len(), 3, "{sec:#?}");
        let g: Vec<f64> = sec.iter().map(|x| x.gradient_denominator()).collect();
        for (got, want) in g.iter().zip([320.0, 22.0, 77.0]) {
            assert!((got / want - 1.0).abs() < 0.10, "{g:?}");
        }
        assert!((sec[0].s_end_m - b1).abs() <= 10.0, "{sec:#?}");
        assert!((sec[2].s_start_m - b2).abs() <= 10.0, "{sec:#?}");
        // A single straight line is one section.
        let d1: Vec<f64> = s
            .iter()
            .map(|&x| 5.0 - x / 100.0 + 0.01 * noise(&mut seed))
            .collect();
        let one = fit_sections(&s, &d1, 5, 5, 0.0);
        assert_eq!(one.len(), 1, "{one:#?}");
        assert!((one[0].slope - 0.01).abs() < 1e-4);
    }
}
