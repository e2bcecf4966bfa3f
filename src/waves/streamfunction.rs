//! Fourier stream-function waves: steady periodic waves of any height up to near breaking, at
//! any depth, by the method of Rienecker and Fenton (1981, J. Fluid Mech. 104, 119-137) in the
//! form of Fenton (1988, "The numerical solution of steady water wave problems", Computers &
//! Geosciences 14, 357-368). BRIEF section 6: the reference for every regular-wave check.
//!
//! In the frame moving with the wave (X = x - c t, Y height above the bed) the flow is steady and
//!
//! ```text
//! psi(X, Y) = -Ubar Y + sqrt(g/k^3) sum_{j=1}^{N} B_j sinh(j k Y)/cosh(j k d) cos(j k X)
//! ```
//!
//! satisfies Laplace's equation and the bed condition exactly. The unknowns (k d, k H,
//! T sqrt(g k), c, the Eulerian current c_E, the mass-transport velocity c_S, Ubar, the volume
//! flux Q, the Bernoulli constant R, the surface heights k eta_m at the N + 1 collocation points
//! X = m L/(2N), m = 0..N, and B_1..B_N, all made dimensionless with g and k) satisfy: the
//! kinematic (psi = -Q) and dynamic (Bernoulli, p = 0) conditions at every collocation point,
//! the mean depth d (trapezoidal mean of the surface), the height, the period or wavelength,
//! c = c_E + Ubar, c = c_S + Q/d, and one mean-current condition ([`MeanCurrent`]). The system is
//! solved by Newton's method with an analytic Jacobian. High waves are reached by height
//! stepping (Fenton 1988): a sequence of heights up to H, each started by extrapolating the two
//! previous solutions; a step that fails is retried at half the increment.
//!
//! Coordinates of the results as in [`crate::waves`]: z up from the mean water level (the
//! trapezoidal mean of the surface is exactly z = 0), crest at x = c t, fixed-frame velocities.

use nalgebra::{DMatrix, DVector};

use super::breaking::fenton_max_relative_height;
use super::dispersion::solve_kh;
use super::error::check_positive;
use super::{WaveKinematics, WaveWarning, WavesError};
use crate::GRAVITY_M_S2;

/// The mean-current condition that closes the problem (Fenton 1988): the wave's celerity in a
/// fixed frame depends on which mean velocity is prescribed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeanCurrent {
    /// The time-mean fluid velocity at any fixed point below the troughs, c_E, m/s (0: no
    /// current, as for waves entering still water in the open sea). The CLI's `eulerian`.
    Eulerian(f64),
    /// The depth-averaged mass-transport velocity c_S = c - Q/d, m/s (0: no net mass flux, as in
    /// a closed flume). The CLI's `mass-transport`.
    MassTransport(f64),
}

/// What fixes the wave's length: its period or its wavelength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WaveLength {
    /// Period T, s.
    Period(f64),
    /// Wavelength L, m.
    Wavelength(f64),
}

/// Numerical settings of the stream-function solver.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamFunctionParams {
    /// Number of Fourier modes N. Default `None`: chosen from the (linear) L/d and H/H_max,
    /// from 12 (short, low waves) to 48 (above about 50 modes the collocation system becomes
    /// ill-conditioned in double precision).
    pub modes: Option<usize>,
    /// Number of height steps. Default `None`: ceil(H/H_max / 0.15), at least 1.
    pub height_steps: Option<usize>,
    /// Maximum Newton iterations per height step. Default 40.
    pub max_iterations: usize,
    /// Convergence: the largest Newton correction of any dimensionless unknown. Default 1e-12.
    pub tolerance: f64,
}

impl Default for StreamFunctionParams {
    fn default() -> Self {
        Self {
            modes: None,
            height_steps: None,
            max_iterations: 40,
            tolerance: 1e-12,
        }
    }
}

/// A solved stream-function wave. Dimensional quantities are in SI units; `b` holds the
/// dimensionless Fourier coefficients B_j (scaled by sqrt(g/k^3)).
#[derive(Debug, Clone, PartialEq)]
pub struct StreamFunctionWave {
    /// Wave height H (crest to trough), m.
    pub height_m: f64,
    /// Mean depth d, m.
    pub depth_m: f64,
    /// Period T, s.
    pub period_s: f64,
    /// Wavelength L, m.
    pub wavelength_m: f64,
    /// Wavenumber k = 2 pi / L, rad/m.
    pub k_per_m: f64,
    /// Celerity c in the fixed frame, m/s.
    pub celerity_m_s: f64,
    /// Mean Eulerian current c_E, m/s.
    pub eulerian_current_m_s: f64,
    /// Depth-averaged mass-transport velocity c_S, m/s.
    pub mass_transport_m_s: f64,
    /// Mean fluid speed in the wave's frame Ubar, m/s.
    pub mean_speed_in_wave_frame_m_s: f64,
    /// Volume flux under the wave in its own frame Q, m^2/s.
    pub volume_flux_m2_s: f64,
    /// Bernoulli constant R (p/rho + g Y + |u|^2/2 in the wave frame, Y above the bed), m^2/s^2.
    pub bernoulli_m2_s2: f64,
    /// Crest elevation above the mean level, m.
    pub crest_m: f64,
    /// Trough elevation relative to the mean level (negative), m.
    pub trough_m: f64,
    /// Number of Fourier modes N.
    pub modes: usize,
    /// Dimensionless coefficients B_1..B_N.
    pub b: Vec<f64>,
    /// Cosine coefficients of the surface k eta_bed(X) = sum_j e_j cos(j k X) (j = 0..N, heights
    /// above the bed, endpoint weights already applied).
    pub surface_cosines: Vec<f64>,
    /// Height steps used.
    pub height_steps: usize,
    /// Newton iterations in total.
    pub iterations: usize,
    /// Warnings (near breaking, poorly decaying Fourier series, surface residual).
    pub warnings: Vec<WaveWarning>,
    /// Accuracy estimate: max |p|/(rho g d) on the free surface midway between the collocation
    /// nodes, where the dynamic condition is not imposed (zero for an exact solution).
    pub surface_residual: f64,
}

// Layout of the unknown vector.
const KD: usize = 0;
const KH: usize = 1;
const TAU: usize = 2; // T sqrt(g k)
const C: usize = 3;
const CE: usize = 4;
const CS: usize = 5;
const UBAR: usize = 6;
const Q: usize = 7;
const R: usize = 8;
const ETA0: usize = 9;

struct Problem {
    n: usize,
    relative_height: f64,
    length: WaveLength,
    depth_m: f64,
    current: MeanCurrent,
    // cos(i j pi / N), sin(i j pi / N) for i = 0..=N, j = 0..=N.
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Problem {
    fn nunk(&self) -> usize {
        2 * self.n + 10
    }
    fn b_index(&self, i: usize) -> usize {
        ETA0 + self.n + i // i = 1..=N
    }

    /// Residuals and (optionally) the Jacobian.
    fn evaluate(&self, z: &DVector<f64>, jac: Option<&mut DMatrix<f64>>) -> DVector<f64> {
        let n = self.n;
        let nu = self.nunk();
        let mut f = DVector::zeros(nu);
        let mut jm = jac;
        if let Some(j) = jm.as_deref_mut() {
            j.fill(0.0);
        }
        let kd = z[KD];
        let g_d = GRAVITY_M_S2 * self.depth_m;
        // 0: height.
        f[0] = z[KH] - self.relative_height * kd;
        // 1: period or wavelength.
        match self.length {
            WaveLength::Period(t) => {
                let tnd = t * (GRAVITY_M_S2 / self.depth_m).sqrt();
                f[1] = z[TAU] - tnd * kd.sqrt();
                if let Some(j) = jm.as_deref_mut() {
                    j[(1, TAU)] = 1.0;
                    j[(1, KD)] = -0.5 * tnd / kd.sqrt();
                }
            }
            WaveLength::Wavelength(l) => {
                f[1] = kd - 2.0 * std::f64::consts::PI * self.depth_m / l;
                if let Some(j) = jm.as_deref_mut() {
                    j[(1, KD)] = 1.0;
                }
            }
        }
        // 2: c k T = 2 pi.
        f[2] = z[TAU] * z[C] - 2.0 * std::f64::consts::PI;
        // 3: c = c_E + Ubar. 4: c = c_S + Q/d.
        f[3] = z[CE] + z[UBAR] - z[C];
        f[4] = z[CS] + z[Q] / kd - z[C];
        // 5: current condition (dimensional value made dimensionless with sqrt(k/g)).
        let (idx, value) = match self.current {
            MeanCurrent::Eulerian(v) => (CE, v),
            MeanCurrent::MassTransport(v) => (CS, v),
        };
        let scale = (kd / g_d).sqrt();
        f[5] = z[idx] - value * scale;
        // 6: mean level. 7: crest - trough = H.
        let mut mean = 0.5 * (z[ETA0] + z[ETA0 + n]);
        for m in 1..n {
            mean += z[ETA0 + m];
        }
        f[6] = mean / n as f64 - kd;
        f[7] = z[ETA0] - z[ETA0 + n] - z[KH];
        if let Some(j) = jm.as_deref_mut() {
            j[(0, KH)] = 1.0;
            j[(0, KD)] = -self.relative_height;
            j[(2, TAU)] = z[C];
            j[(2, C)] = z[TAU];
            j[(3, CE)] = 1.0;
            j[(3, UBAR)] = 1.0;
            j[(3, C)] = -1.0;
            j[(4, CS)] = 1.0;
            j[(4, Q)] = 1.0 / kd;
            j[(4, KD)] = -z[Q] / (kd * kd);
            j[(4, C)] = -1.0;
            j[(5, idx)] = 1.0;
            j[(5, KD)] = -value * 0.5 / (kd * g_d).sqrt();
            for m in 0..=n {
                let w = if m == 0 || m == n { 0.5 } else { 1.0 };
                j[(6, ETA0 + m)] = w / n as f64;
            }
            j[(6, KD)] = -1.0;
            j[(7, ETA0)] = 1.0;
            j[(7, ETA0 + n)] = -1.0;
            j[(7, KH)] = -1.0;
        }
        // Collocation: rows 8 + 2m (kinematic), 9 + 2m (dynamic).
        let mut ch = vec![0.0; n + 1];
        let mut sh = vec![0.0; n + 1];
        let mut tanh_id = vec![0.0; n + 1];
        for (i, t) in tanh_id.iter_mut().enumerate().skip(1) {
            *t = (i as f64 * kd).tanh();
        }
        for m in 0..=n {
            let y = z[ETA0 + m];
            hyperbolic_ratios(y, kd, n, &mut ch, &mut sh);
            let mut psi = -z[UBAR] * y + z[Q];
            let mut u = -z[UBAR];
            let mut v = 0.0;
            let (mut du_dy, mut dv_dy, mut dpsi_dd, mut du_dd, mut dv_dd) =
                (0.0, 0.0, 0.0, 0.0, 0.0);
            for i in 1..=n {
                let b = z[self.b_index(i)];
                let fi = i as f64;
                let co = self.cos[i * (n + 1) + m];
                let si = self.sin[i * (n + 1) + m];
                psi += b * sh[i] * co;
                u += fi * b * ch[i] * co;
                v += fi * b * sh[i] * si;
                du_dy += fi * fi * b * sh[i] * co;
                dv_dy += fi * fi * b * ch[i] * si;
                let td = -fi * tanh_id[i];
                dpsi_dd += b * td * sh[i] * co;
                du_dd += fi * b * td * ch[i] * co;
                dv_dd += fi * b * td * sh[i] * si;
            }
            let rk = 8 + 2 * m;
            let rd = rk + 1;
            f[rk] = psi;
            f[rd] = 0.5 * (u * u + v * v) + y - z[R];
            if let Some(j) = jm.as_deref_mut() {
                // kinematic
                j[(rk, ETA0 + m)] = u; // d psi / dY = u
                j[(rk, UBAR)] = -y;
                j[(rk, Q)] = 1.0;
                j[(rk, KD)] = dpsi_dd;
                // dynamic
                j[(rd, ETA0 + m)] = u * du_dy + v * dv_dy + 1.0;
                j[(rd, UBAR)] = -u;
                j[(rd, R)] = -1.0;
                j[(rd, KD)] = u * du_dd + v * dv_dd;
                for i in 1..=n {
                    let fi = i as f64;
                    let co = self.cos[i * (n + 1) + m];
                    let si = self.sin[i * (n + 1) + m];
                    let bi = self.b_index(i);
                    j[(rk, bi)] = sh[i] * co;
                    j[(rd, bi)] = u * fi * ch[i] * co + v * fi * sh[i] * si;
                }
            }
        }
        f
    }
}

/// cosh(i y)/cosh(i d) and sinh(i y)/cosh(i d) for i = 1..=n, without overflow at large i d.
fn hyperbolic_ratios(y: f64, d: f64, n: usize, ch: &mut [f64], sh: &mut [f64]) {
    for i in 1..=n {
        let fi = i as f64;
        let e = (fi * (y - d)).exp();
        let den = 1.0 + (-2.0 * fi * d).exp();
        let a = (-2.0 * fi * y).exp();
        let b = -(-2.0 * fi * y).exp_m1();
        ch[i] = e * (1.0 + a) / den;
        sh[i] = e * b / den;
    }
}

impl StreamFunctionWave {
    /// Solve for the wave of height H (m) on mean depth d (m) with the given period or wavelength
    /// and mean-current condition.
    pub fn solve(
        height_m: f64,
        depth_m: f64,
        length: WaveLength,
        current: MeanCurrent,
        params: &StreamFunctionParams,
    ) -> Result<Self, WavesError> {
        check_positive("height_m", height_m)?;
        check_positive("depth_m", depth_m)?;
        match length {
            WaveLength::Period(t) => check_positive("period_s", t)?,
            WaveLength::Wavelength(l) => check_positive("wavelength_m", l)?,
        }
        let cv = match current {
            MeanCurrent::Eulerian(v) | MeanCurrent::MassTransport(v) => v,
        };
        if !cv.is_finite() {
            return Err(WavesError::InvalidInput {
                field: "current".into(),
                message: format!("mean current must be finite, got {cv}"),
            });
        }
        // Linear first guess of kd (period given: dispersion; wavelength given: exact).
        let kd_lin = match length {
            WaveLength::Period(t) => {
                let om = 2.0 * std::f64::consts::PI / t;
                solve_kh(om * om * depth_m / GRAVITY_M_S2)
            }
            WaveLength::Wavelength(l) => 2.0 * std::f64::consts::PI * depth_m / l,
        };
        let l_over_d = 2.0 * std::f64::consts::PI / kd_lin;
        let hmax = fenton_max_relative_height(l_over_d);
        let rel = height_m / depth_m;
        // The linear L underestimates the nonlinear one (by up to ~20 % near breaking in deep
        // water), so refuse a priori only well above the limit; the final check uses the
        // computed L.
        let exact_l = matches!(length, WaveLength::Wavelength(_));
        if rel >= hmax * if exact_l { 1.0 } else { 1.2 } {
            return Err(WavesError::NoSolution {
                theory: "stream-function".into(),
                message: format!(
                    "H/d = {rel:.4} exceeds the highest wave H_max/d = {hmax:.4} for L/d = {l_over_d:.3} \
                     (Fenton 1990{}): the wave would break",
                    if exact_l {
                        ""
                    } else {
                        "; L/d from linear theory"
                    }
                ),
            });
        }
        let frac = rel / hmax;
        let n = params.modes.unwrap_or_else(|| {
            let base = 8.0 + 1.2 * l_over_d + 16.0 * frac.powi(4);
            (base.ceil() as usize).clamp(12, 48)
        });
        if !(2..=256).contains(&n) {
            return Err(WavesError::InvalidInput {
                field: "modes".into(),
                message: format!("number of Fourier modes must be in 2..=256, got {n}"),
            });
        }
        let steps = params
            .height_steps
            .unwrap_or_else(|| ((frac / 0.15).ceil() as usize).max(1));
        let mut cos = vec![0.0; (n + 1) * (n + 1)];
        let mut sin = vec![0.0; (n + 1) * (n + 1)];
        for i in 0..=n {
            for m in 0..=n {
                let a = (i * m) as f64 * std::f64::consts::PI / n as f64;
                cos[i * (n + 1) + m] = a.cos();
                sin[i * (n + 1) + m] = a.sin();
            }
        }
        let mut prob = Problem {
            n,
            relative_height: 0.0,
            length,
            depth_m,
            current,
            cos,
            sin,
        };
        let nu = prob.nunk();
        // Linear solution at the first height.
        let linear_guess = |rel_h: f64| {
            let mut z = DVector::zeros(nu);
            let kd = kd_lin;
            let kh = rel_h * kd;
            let c = kd.tanh().sqrt();
            z[KD] = kd;
            z[KH] = kh;
            z[TAU] = 2.0 * std::f64::consts::PI / c;
            z[C] = c;
            z[UBAR] = c;
            z[Q] = c * kd;
            z[R] = kd + 0.5 * c * c;
            for m in 0..=n {
                z[ETA0 + m] = kd + 0.5 * kh * (m as f64 * std::f64::consts::PI / n as f64).cos();
            }
            z[ETA0 + n + 1] = 0.5 * kh / kd.tanh().sqrt();
            z
        };
        // Height schedule: the first height is in the linear regime (Ursell number
        // H L^2/d^3 <= 2, since the linear first guess is poor for long waves and Newton can
        // otherwise land on a spurious branch with L/3 or L/2 periodicity), heights then double up
        // to the uniform step H/steps, then go up uniformly to H.
        let target = rel;
        let uniform = target / steps as f64;
        let ursell_per_rel = l_over_d * l_over_d;
        let mut schedule = Vec::new();
        let mut h = uniform.min(2.0 / ursell_per_rel);
        while h < uniform * 0.999 {
            schedule.push(h);
            h *= 2.0;
        }
        for k in 1..=steps {
            schedule.push(if k == steps {
                target
            } else {
                uniform * k as f64
            });
        }
        let mut total_iter = 0;
        let mut prev: Option<(f64, DVector<f64>)> = None;
        let mut cur: Option<(f64, DVector<f64>)> = None;
        let mut jac = DMatrix::zeros(nu, nu);
        let mut idx = 0;
        let mut step_no = 0;
        let mut halvings = 0;
        while idx < schedule.len() {
            step_no += 1;
            let h_next = schedule[idx];
            prob.relative_height = h_next;
            let guess = match (&prev, &cur) {
                (Some((h0, z0)), Some((h1, z1))) => {
                    let s = (h_next - h1) / (h1 - h0);
                    z1 + (z1 - z0) * s
                }
                (None, Some((h1, z1))) => {
                    let mut z = z1.clone();
                    let s = h_next / h1;
                    // Scale the wave part of a single previous solution.
                    z[KH] *= s;
                    for i in 1..=n {
                        let bi = prob.b_index(i);
                        z[bi] *= s;
                    }
                    for m in 0..=n {
                        z[ETA0 + m] = z[KD] + (z1[ETA0 + m] - z1[KD]) * s;
                    }
                    z
                }
                _ => linear_guess(h_next),
            };
            let outcome = match newton(&prob, guess, params, &mut jac) {
                Ok((z, it)) => {
                    // A solution whose first harmonic has vanished is a spurious branch
                    // (a wave of length L/2, L/3, ... fitted into L): reject it.
                    let b1 = z[prob.b_index(1)].abs();
                    let bmax = (1..=n).fold(0.0f64, |a, i| a.max(z[prob.b_index(i)].abs()));
                    if b1 >= 0.2 * bmax {
                        Ok((z, it))
                    } else {
                        Err((it, 0.0, 0.0))
                    }
                }
                Err(e) => Err(e),
            };
            match outcome {
                Ok((z, it)) => {
                    total_iter += it;
                    prev = cur.take();
                    cur = Some((h_next, z));
                    idx += 1;
                }
                Err((it, corr, res)) => {
                    total_iter += it;
                    halvings += 1;
                    if halvings > 12 {
                        if let Some((_, z)) = &cur {
                            let hm = fenton_max_relative_height(2.0 * std::f64::consts::PI / z[KD]);
                            if rel > 0.97 * hm {
                                return Err(WavesError::NoSolution {
                                    theory: "stream-function".into(),
                                    message: format!(
                                        "H/d = {rel:.4} is at or above the highest wave H_max/d = {hm:.4} \
                                         (Fenton 1990, at the last converged L); the solution could \
                                         only be continued to H/d = {:.4}",
                                        z[KH] / z[KD]
                                    ),
                                });
                            }
                        }
                        return Err(WavesError::NotConverged {
                            solver: "stream-function Newton".into(),
                            message: format!(
                                "H/d = {rel:.4}, N = {n}, stuck at H/d = {h_next:.4} after {halvings} step halvings"
                            ),
                            height_step: step_no,
                            height_steps: schedule.len(),
                            iterations: it,
                            last_correction: corr,
                            residual: res,
                        });
                    }
                    let base = cur.as_ref().map(|c| c.0).unwrap_or(0.0);
                    schedule.insert(idx, 0.5 * (base + h_next));
                }
            }
        }
        let (_, z) = cur.expect("at least one converged step");
        let l_final = 2.0 * std::f64::consts::PI / z[KD];
        let hmax_final = fenton_max_relative_height(l_final);
        if rel > hmax_final {
            return Err(WavesError::NoSolution {
                theory: "stream-function".into(),
                message: format!(
                    "H/d = {rel:.4} exceeds the highest wave H_max/d = {hmax_final:.4} for the computed \
                     L/d = {l_final:.3} (Fenton 1990): the wave would break"
                ),
            });
        }
        Ok(Self::from_solution(
            &prob, &z, height_m, step_no, total_iter, frac, hmax,
        ))
    }

    fn from_solution(
        prob: &Problem,
        z: &DVector<f64>,
        height_m: f64,
        steps: usize,
        iterations: usize,
        frac: f64,
        hmax: f64,
    ) -> Self {
        let n = prob.n;
        let d = prob.depth_m;
        let k = z[KD] / d;
        let vs = (GRAVITY_M_S2 / k).sqrt();
        let b: Vec<f64> = (1..=n).map(|i| z[prob.b_index(i)]).collect();
        // Cosine coefficients of the collocated surface.
        let mut e = vec![0.0; n + 1];
        for (j, ej) in e.iter_mut().enumerate() {
            let mut s = 0.0;
            for m in 0..=n {
                let w = if m == 0 || m == n { 0.5 } else { 1.0 };
                s += w * z[ETA0 + m] * prob.cos[j * (n + 1) + m];
            }
            let mut c = 2.0 * s / n as f64;
            if j == 0 || j == n {
                c *= 0.5;
            }
            *ej = c;
        }
        let bmax = b.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let mut warnings = Vec::new();
        let tail = b[n - 1].abs() / bmax.max(f64::MIN_POSITIVE);
        if tail > 1e-5 {
            warnings.push(WaveWarning::FourierTail { ratio: tail });
        }
        let _ = (frac, hmax);
        let hmax_final = fenton_max_relative_height(2.0 * std::f64::consts::PI / z[KD]);
        if height_m / d > 0.95 * hmax_final {
            warnings.push(WaveWarning::NearBreakingLimit {
                relative_height: height_m / d,
                limit: hmax_final,
            });
        }
        let mut w = Self {
            height_m,
            depth_m: d,
            period_s: z[TAU] / (GRAVITY_M_S2 * k).sqrt(),
            wavelength_m: 2.0 * std::f64::consts::PI / k,
            k_per_m: k,
            celerity_m_s: z[C] * vs,
            eulerian_current_m_s: z[CE] * vs,
            mass_transport_m_s: z[CS] * vs,
            mean_speed_in_wave_frame_m_s: z[UBAR] * vs,
            volume_flux_m2_s: z[Q] * vs / k,
            bernoulli_m2_s2: z[R] * GRAVITY_M_S2 / k,
            crest_m: z[ETA0] / k - d,
            trough_m: z[ETA0 + n] / k - d,
            modes: n,
            b,
            surface_cosines: e,
            height_steps: steps,
            iterations,
            warnings,
            surface_residual: 0.0,
        };
        // Accuracy estimate: the dynamic condition between the nodes (where it is not imposed).
        let mut worst: f64 = 0.0;
        for m in 0..n {
            let x = (m as f64 + 0.5) * w.wavelength_m / (2.0 * n as f64);
            let eta = w.eta(x, 0.0);
            worst = worst.max((w.pressure_over_density(x, eta, 0.0) / (GRAVITY_M_S2 * d)).abs());
        }
        w.surface_residual = worst;
        if worst > 1e-4 {
            w.warnings.push(WaveWarning::SurfaceResidual {
                pressure_over_rho_g_d: worst,
            });
        }
        w
    }

    /// Velocities in the wave frame and the height above the bed, all dimensionless (k, g).
    ///
    /// The modes' factors come from powers and a rotation instead of a transcendental per
    /// mode: cos(j kX), sin(j kX) by the angle-addition recurrence, and the ratios
    /// cosh(j Y)/cosh(j kd), sinh(j Y)/cosh(j kd) as q^j (1 +- a^j) / (1 + r^j) with
    /// q = e^(Y - kd), a = e^(-2Y), r = e^(-2 kd) (no overflow at large j kd, as in
    /// [`hyperbolic_ratios`]). Round-off grows as j epsilon: 1e-14 at the series' lengths used
    /// (test `fast_kinematics_match_the_direct_series`). The relaxation zones evaluate this at
    /// every particle in them, every step.
    fn frame_velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64, f64) {
        let k = self.k_per_m;
        let kx = k * (x_m - self.celerity_m_s * t_s);
        let y = k * (z_m + self.depth_m);
        let kd = k * self.depth_m;
        let yc = y.max(0.0);
        let q = (yc - kd).exp();
        let a = (-2.0 * yc).exp();
        let r = (-2.0 * kd).exp();
        let (s1, c1) = kx.sin_cos();
        let vs = (GRAVITY_M_S2 / k).sqrt();
        let mut u = -self.mean_speed_in_wave_frame_m_s / vs;
        let mut v = 0.0;
        let (mut qj, mut aj, mut rj) = (1.0, 1.0, 1.0);
        let (mut sj, mut cj) = (0.0, 1.0);
        for (i, bj) in self.b.iter().enumerate() {
            qj *= q;
            aj *= a;
            rj *= r;
            (sj, cj) = (sj * c1 + cj * s1, cj * c1 - sj * s1);
            let f = (i + 1) as f64 * bj * qj / (1.0 + rj);
            u += f * (1.0 + aj) * cj;
            v += f * (1.0 - aj) * sj;
        }
        (u, v, y)
    }

    /// [`Self::frame_velocity`] summed mode by mode with [`hyperbolic_ratios`] and a sine and
    /// cosine per mode: the reference the fast sum is tested against.
    #[cfg(test)]
    fn frame_velocity_direct(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64, f64) {
        let k = self.k_per_m;
        let kx = k * (x_m - self.celerity_m_s * t_s);
        let y = k * (z_m + self.depth_m);
        let kd = k * self.depth_m;
        let n = self.modes;
        let mut ch = vec![0.0; n + 1];
        let mut sh = vec![0.0; n + 1];
        hyperbolic_ratios(y.max(0.0), kd, n, &mut ch, &mut sh);
        let vs = (GRAVITY_M_S2 / k).sqrt();
        let mut u = -self.mean_speed_in_wave_frame_m_s / vs;
        let mut v = 0.0;
        for i in 1..=n {
            let fi = i as f64;
            let (s, c) = (fi * kx).sin_cos();
            u += fi * self.b[i - 1] * ch[i] * c;
            v += fi * self.b[i - 1] * sh[i] * s;
        }
        (u, v, y)
    }
}

impl WaveKinematics for StreamFunctionWave {
    fn depth_m(&self) -> f64 {
        self.depth_m
    }
    fn celerity_m_s(&self) -> f64 {
        self.celerity_m_s
    }
    fn eta(&self, x_m: f64, t_s: f64) -> f64 {
        // cos(j kX) by the angle-addition recurrence (see `frame_velocity`)
        let kx = self.k_per_m * (x_m - self.celerity_m_s * t_s);
        let (s1, c1) = kx.sin_cos();
        let (mut sj, mut cj) = (0.0, 1.0);
        let mut s = 0.0;
        for e in &self.surface_cosines {
            s += e * cj;
            (sj, cj) = (sj * c1 + cj * s1, cj * c1 - sj * s1);
        }
        s / self.k_per_m - self.depth_m
    }
    fn velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64) {
        let (u, v, _) = self.frame_velocity(x_m, z_m, t_s);
        let vs = (GRAVITY_M_S2 / self.k_per_m).sqrt();
        (self.celerity_m_s + u * vs, v * vs)
    }
    fn pressure_over_density(&self, x_m: f64, z_m: f64, t_s: f64) -> f64 {
        let (u, v, y) = self.frame_velocity(x_m, z_m, t_s);
        let r = self.bernoulli_m2_s2 * self.k_per_m / GRAVITY_M_S2;
        (r - y - 0.5 * (u * u + v * v)) * GRAVITY_M_S2 / self.k_per_m
    }
}

/// Newton's method; Ok((z, iterations)) or Err((iterations, last correction, residual)).
fn newton(
    prob: &Problem,
    mut z: DVector<f64>,
    params: &StreamFunctionParams,
    jac: &mut DMatrix<f64>,
) -> Result<(DVector<f64>, usize), (usize, f64, f64)> {
    let mut last = f64::INFINITY;
    // Residuals are O(1) dimensionless quantities (heights k eta ~ kd): at 1e-13 (1 + kd) the
    // equations hold to round-off, whatever the conditioning of the Jacobian at large N.
    let res_tol = 1e-13 * (1.0 + z[KD]);
    for it in 1..=params.max_iterations {
        let f = prob.evaluate(&z, Some(jac));
        let res = f.amax();
        if !res.is_finite() {
            return Err((it, last, res));
        }
        if it > 1 && res <= res_tol {
            return Ok((z, it - 1));
        }
        let lu = jac.clone().lu();
        let dz = match lu.solve(&(-&f)) {
            Some(d) => d,
            None => return Err((it, last, res)),
        };
        last = dz.amax();
        if !last.is_finite() {
            return Err((it, last, res));
        }
        z += &dz;
        if z[KD] <= 0.0 {
            return Err((it, last, res));
        }
        if last <= params.tolerance * (1.0 + z[KD]) {
            let f = prob.evaluate(&z, None);
            if f.amax() < 1e-9 {
                return Ok((z, it));
            }
            return Err((it, last, f.amax()));
        }
    }
    // Newton stalled at round-off above the tolerance: accept a tiny residual.
    let f = prob.evaluate(&z, None);
    if f.amax() < 1e-11 && last < 1e-8 {
        return Ok((z, params.max_iterations));
    }
    Err((params.max_iterations, last, f.amax()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_kinematics_match_the_direct_series() {
        // the study's tank wave (H/h 0.4, L 2 m on 0.3 m), a long high one with the most modes
        // the default picks, and a short deep-water one
        let cases = [
            (0.12, 0.3, WaveLength::Wavelength(2.0), None),
            (0.18, 0.3, WaveLength::Wavelength(6.0), Some(48)),
            (0.1, 2.0, WaveLength::Period(1.5), None),
        ];
        for (h, d, len, modes) in cases {
            let params = StreamFunctionParams {
                modes,
                ..StreamFunctionParams::default()
            };
            let w = StreamFunctionWave::solve(h, d, len, MeanCurrent::Eulerian(0.0), &params)
                .expect("solves");
            let vs = (GRAVITY_M_S2 / w.k_per_m).sqrt();
            let mut worst_u: f64 = 0.0;
            let mut worst_eta: f64 = 0.0;
            for ix in 0..41 {
                let x = w.wavelength_m * ix as f64 / 40.0;
                let eta = w.eta(x, 0.3);
                let kx = w.k_per_m * (x - w.celerity_m_s * 0.3);
                let direct: f64 = w
                    .surface_cosines
                    .iter()
                    .enumerate()
                    .map(|(j, e)| e * (j as f64 * kx).cos())
                    .sum::<f64>()
                    / w.k_per_m
                    - d;
                worst_eta = worst_eta.max((eta - direct).abs() / h);
                for iz in 0..=20 {
                    // bed to the surface, and a little above it
                    let z = -d + (eta + d) * 1.05 * iz as f64 / 20.0;
                    let (u, v, _) = w.frame_velocity(x, z, 0.3);
                    let (ur, vr, _) = w.frame_velocity_direct(x, z, 0.3);
                    worst_u = worst_u.max((u - ur).abs().max((v - vr).abs()));
                }
            }
            // velocities in units of sqrt(g/k); the wave's own orbital speeds are 0.1-1 of it
            assert!(
                worst_u < 1e-12,
                "H {h} d {d}: velocity differs by {worst_u} sqrt(g/k), vs {vs}"
            );
            assert!(
                worst_eta < 1e-12,
                "H {h} d {d}: eta differs by {worst_eta} H"
            );
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let n = 6;
        let mut cos = vec![0.0; (n + 1) * (n + 1)];
        let mut sin = vec![0.0; (n + 1) * (n + 1)];
        for i in 0..=n {
            for m in 0..=n {
                let a = (i * m) as f64 * std::f64::consts::PI / n as f64;
                cos[i * (n + 1) + m] = a.cos();
                sin[i * (n + 1) + m] = a.sin();
            }
        }
        for current in [MeanCurrent::Eulerian(0.1), MeanCurrent::MassTransport(-0.2)] {
            let prob = Problem {
                n,
                relative_height: 0.2,
                length: WaveLength::Period(3.0),
                depth_m: 1.5,
                current,
                cos: cos.clone(),
                sin: sin.clone(),
            };
            let nu = prob.nunk();
            let z = DVector::from_fn(nu, |i, _| 0.3 + 0.11 * ((i * 7) % 5) as f64);
            let mut j = DMatrix::zeros(nu, nu);
            let f0 = prob.evaluate(&z, Some(&mut j));
            for c in 0..nu {
                let h = 1e-6;
                let mut zp = z.clone();
                zp[c] += h;
                let mut zm = z.clone();
                zm[c] -= h;
                let fd = (prob.evaluate(&zp, None) - prob.evaluate(&zm, None)) / (2.0 * h);
                for r in 0..nu {
                    let err = (fd[r] - j[(r, c)]).abs();
                    assert!(
                        err < 1e-6 * (1.0 + fd[r].abs()),
                        "d f{r} / d z{c}: analytic {} vs fd {} (f = {})",
                        j[(r, c)],
                        fd[r],
                        f0[r]
                    );
                }
            }
        }
    }
}
