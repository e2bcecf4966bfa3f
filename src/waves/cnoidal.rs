//! Cnoidal waves: first-order (Korteweg-de Vries) theory referred to the mean depth (BRIEF eq.
//! 25) and Fenton's (1999) higher-order theory referred to the trough depth, orders 1 to 5 with
//! optional Aitken enhancement.
//!
//! # Conventions
//!
//! * **First order** ([`CnoidalTheory::FirstOrder`], BRIEF eq. 25; REFERENCES.md 4.1): the mean
//!   depth d is the input depth, eta is measured from the mean water level,
//!   `eta = eta_t + H cn^2(2K (x - ct)/L | m)`, `eta_t = (H/m)(1 - m - E/K)`,
//!   `L = 4K sqrt(m d^3/(3H))`, `c = sqrt(gd)(1 + (H/(m d))(1 - m/2 - 3E/(2K)))` (zero mean
//!   Eulerian current). Kinematics at this order are the long-wave ones: depth-uniform
//!   `u = c eta/(d + eta)` (exact mass conservation, zero mean volume flux in the fixed frame),
//!   `w = -(z + d) du/dx` from continuity, and hydrostatic pressure `p = rho g (eta - z)`.
//! * **Fenton** ([`CnoidalTheory::Fenton`]; J. D. Fenton, "The cnoidal theory of water waves",
//!   in *Developments in Offshore Engineering*, Gulf, 1999, Appendix A; REFERENCES.md 4.2): the
//!   series are in ε = H/h with h the **trough depth**; the input depth is the **mean depth** d
//!   and h/d comes from Fenton's eq. A.8, so every result is referred to the mean level. Either
//!   mean-current condition can be imposed ([`MeanCurrent`]): c = c_E + Ubar or c = c_S + Q/d.
//!   Surface (A.1), wavelength (A.7), Ubar (A.6), Q (A.4), R (A.5) are summed to the requested
//!   order (and Aitken-enhanced if asked); the velocity field (A.3) is summed to second order in
//!   δ = 4α²/3 whatever the order (u from A.3, w from continuity so that the field is exactly
//!   divergence-free), and pressure from Bernoulli's equation in the wave's frame with R.
//!   Fenton's eta argument α x/h is replaced by 2K x/L (equal to the order of the theory) so that
//!   the surface is exactly periodic with the computed L.
//!
//! # Solving for m
//!
//! Given (H, T, d), m is the root of T(m) = T. m is parametrised by the logistic variable
//! s with m = 1/(1 + e^(-s)), m1 = 1 - m = 1/(1 + e^s): both m and m1 keep full relative precision
//! from m = 1e-300 to m1 = 1e-300, so the solitary limit (m -> 1) and the Airy limit (m -> 0) are
//! reached without cancellation. T(s) is scanned downwards from s = 700 (m1 = 1e-304) to the
//! first crossing on the branch with c > 0, then bisected to full precision. Given (H, L, d)
//! (the study's tank trains) the same is done on L(m).
//!
//! Coordinates as in [`crate::waves`]: z up from the mean water level, crest at x = c t.

use super::breaking::fenton_max_relative_height;
use super::elliptic::{ellipke_checked, jacobi_checked};
use super::error::check_relative_height;
use super::streamfunction::MeanCurrent;
use super::{WaveKinematics, WaveWarning, WavesError};
use crate::GRAVITY_M_S2;

/// Ursell number below which cnoidal theory is flagged as inaccurate (REFERENCES.md 4.1, as
/// USACE ACES checks).
pub const URSELL_THRESHOLD: f64 = 26.0;

/// Which cnoidal theory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CnoidalTheory {
    /// BRIEF eq. 25: first-order KdV referred to the mean depth, zero mean Eulerian current.
    FirstOrder,
    /// Fenton (1999), trough-depth series summed to `order` (1 to 5); with `aitken`, the Aitken
    /// transform of the 3rd to 5th partial sums (Fenton's "5th order + Aitken"; order ignored).
    Fenton {
        /// Order of the series, 1 to 5.
        order: u8,
        /// Aitken convergence enhancement of the 5th-order series.
        aitken: bool,
    },
}

impl CnoidalTheory {
    /// The CLI's `--order N`: 1 is BRIEF eq. 25, 2 to 5 are Fenton's series; `aitken` selects
    /// Fenton's 5th order with Aitken enhancement (order must then be 5).
    pub fn from_order(order: u32, aitken: bool) -> Result<Self, WavesError> {
        match (order, aitken) {
            (1, false) => Ok(CnoidalTheory::FirstOrder),
            (2..=5, false) => Ok(CnoidalTheory::Fenton {
                order: order as u8,
                aitken: false,
            }),
            (5, true) => Ok(CnoidalTheory::Fenton {
                order: 5,
                aitken: true,
            }),
            _ => Err(WavesError::InvalidInput {
                field: "order".into(),
                message: format!(
                    "cnoidal order must be 1 (BRIEF eq. 25) or 2-5 (Fenton 1999); Aitken needs order 5; got {order}{}",
                    if aitken { " with Aitken" } else { "" }
                ),
            }),
        }
    }

    fn validate(self) -> Result<(), WavesError> {
        if let CnoidalTheory::Fenton { order, .. } = self
            && !(1..=5).contains(&order)
        {
            return Err(WavesError::InvalidInput {
                field: "order".into(),
                message: format!("Fenton cnoidal order must be 1 to 5, got {order}"),
            });
        }
        Ok(())
    }
}

/// A cnoidal wave train.
#[derive(Debug, Clone, PartialEq)]
pub struct CnoidalWave {
    /// Theory used.
    pub theory: CnoidalTheory,
    /// Mean-current condition (FirstOrder: zero Eulerian current).
    pub current: MeanCurrent,
    /// Wave height H, m.
    pub height_m: f64,
    /// Mean depth d, m.
    pub depth_m: f64,
    /// Period T, s.
    pub period_s: f64,
    /// Wavelength L, m.
    pub wavelength_m: f64,
    /// Celerity c, m/s.
    pub celerity_m_s: f64,
    /// Elliptic parameter m.
    pub m: f64,
    /// Complementary parameter 1 - m (accurate near m = 1).
    pub m1: f64,
    /// K(m).
    pub k_elliptic: f64,
    /// E(m).
    pub e_elliptic: f64,
    /// Trough elevation relative to the mean level (negative), m.
    pub trough_m: f64,
    /// Crest elevation relative to the mean level, m.
    pub crest_m: f64,
    /// Trough depth h = d + trough, m.
    pub trough_depth_m: f64,
    /// Ursell number H L^2 / d^3.
    pub ursell: f64,
    /// Fenton's Bernoulli constant R (wave frame, heights above the bed), m^2/s^2; for
    /// FirstOrder `g d + c^2/2` (unused: pressure is hydrostatic).
    pub bernoulli_m2_s2: f64,
    /// Warnings: outside the range where the theory is accurate.
    pub warnings: Vec<WaveWarning>,
    /// Fenton: δ = 4α²/3 of the velocity series (0 for FirstOrder).
    delta: f64,
}

/// A term coef * m^i * e^j (or C^(2j) for the surface) of one order of a Fenton series.
type Term = (f64, i32, i32);

// Fenton (1999) Appendix A, as transcribed in the public C++ port noted in REFERENCES.md 4.2;
// checked here against Fenton's own program output (tests/waves.rs). Each order's polynomial is
// multiplied by (ε/m)^order.
const UBAR: [&[Term]; 5] = [
    &[(0.5, 0, 0), (-1.0, 0, 1)],
    &[
        (-13.0 / 120.0, 0, 0),
        (-1.0 / 60.0, 1, 0),
        (-1.0 / 40.0, 2, 0),
        (1.0 / 3.0, 0, 1),
        (1.0 / 12.0, 1, 1),
    ],
    &[
        (-361.0 / 2100.0, 0, 0),
        (1899.0 / 5600.0, 1, 0),
        (-2689.0 / 16800.0, 2, 0),
        (13.0 / 280.0, 3, 0),
        (7.0 / 75.0, 0, 1),
        (-103.0 / 300.0, 1, 1),
        (131.0 / 600.0, 2, 1),
    ],
    &[
        (2349.0 / 112000.0, 0, 0),
        (29053.0 / 168000.0, 1, 0),
        (-1181.0 / 2100.0, 2, 0),
        (11161.0 / 28000.0, 3, 0),
        (-273.0 / 3200.0, 4, 0),
        (1583.0 / 4200.0, 0, 1),
        (-5729.0 / 8400.0, 1, 1),
        (29369.0 / 28000.0, 2, 1),
        (-15867.0 / 28000.0, 3, 1),
    ],
    &[
        (1786123.0 / 16170000.0, 0, 0),
        (-32376301.0 / 103488000.0, 1, 0),
        (-87413873.0 / 776160000.0, 2, 0),
        (474001783.0 / 517440000.0, 3, 0),
        (-71678951.0 / 97020000.0, 4, 0),
        (97103.0 / 616000.0, 5, 0),
        (-691177.0 / 735000.0, 0, 1),
        (1196747.0 / 980000.0, 1, 1),
        (444959.0 / 1260000.0, 2, 1),
        (-61854593.0 / 35280000.0, 3, 1),
        (35498549.0 / 35280000.0, 4, 1),
    ],
];

const QFLUX: [&[Term]; 5] = [
    &[(-0.5, 0, 0), (1.0, 1, 0)],
    &[(9.0 / 40.0, 0, 0), (-7.0 / 20.0, 1, 0), (-1.0 / 40.0, 2, 0)],
    &[
        (-11.0 / 140.0, 0, 0),
        (69.0 / 1120.0, 1, 0),
        (11.0 / 224.0, 2, 0),
        (3.0 / 140.0, 3, 0),
    ],
    &[
        (133687.0 / 336000.0, 0, 0),
        (-123787.0 / 168000.0, 1, 0),
        (59321.0 / 84000.0, 2, 0),
        (-16109.0 / 42000.0, 3, 0),
        (-871.0 / 22400.0, 4, 0),
    ],
    &[
        (-4473257.0 / 5390000.0, 0, 0),
        (163246841.0 / 103488000.0, 1, 0),
        (-21859819.0 / 36960000.0, 2, 0),
        (-347331631.0 / 517440000.0, 3, 0),
        (7482007.0 / 16170000.0, 4, 0),
        (89101.0 / 1232000.0, 5, 0),
    ],
];

const RBERN: [&[Term]; 5] = [
    &[(-0.5, 0, 0), (1.0, 1, 0)],
    &[(7.0 / 20.0, 0, 0), (-7.0 / 20.0, 1, 0), (-1.0 / 40.0, 2, 0)],
    &[
        (-107.0 / 560.0, 0, 0),
        (25.0 / 224.0, 1, 0),
        (13.0 / 1120.0, 2, 0),
        (13.0 / 280.0, 3, 0),
    ],
    &[
        (1214.0 / 2625.0, 0, 0),
        (-30823.0 / 42000.0, 1, 0),
        (55331.0 / 84000.0, 2, 0),
        (-26833.0 / 84000.0, 3, 0),
        (-17.0 / 200.0, 4, 0),
    ],
    &[
        (-270759631.0 / 258720000.0, 0, 0),
        (198968527.0 / 103488000.0, 1, 0),
        (-864417.0 / 880000.0, 2, 0),
        (-202951241.0 / 517440000.0, 3, 0),
        (21098053.0 / 64680000.0, 4, 0),
        (24097.0 / 154000.0, 5, 0),
    ],
];

// Wavelength factor (A.7), in powers of (H/d)/m; order n sums the first n - 1 corrections.
const LAMBDA: [&[Term]; 4] = [
    &[(1.25, 0, 0), (-0.625, 1, 0), (-1.5, 0, 1)],
    &[
        (-15.0 / 32.0, 0, 0),
        (15.0 / 32.0, 1, 0),
        (-21.0 / 128.0, 2, 0),
        (1.0 / 8.0, 0, 1),
        (-1.0 / 16.0, 1, 1),
        (3.0 / 8.0, 0, 2),
    ],
    &[
        (341227.0 / 336000.0, 0, 0),
        (-341227.0 / 224000.0, 1, 0),
        (984359.0 / 1344000.0, 2, 0),
        (-20127.0 / 179200.0, 3, 0),
        (-1471.0 / 1600.0, 0, 1),
        (1471.0 / 1600.0, 1, 1),
        (-409.0 / 6400.0, 2, 1),
        (7.0 / 32.0, 0, 2),
        (-7.0 / 64.0, 1, 2),
        (1.0 / 16.0, 0, 3),
    ],
    &[
        (-105363683.0 / 37632000.0, 0, 0),
        (105363683.0 / 18816000.0, 1, 0),
        (-306621467.0 / 75264000.0, 2, 0),
        (95894101.0 / 75264000.0, 3, 0),
        (-1575087.0 / 28672000.0, 4, 0),
        (820937.0 / 224000.0, 0, 1),
        (-2462811.0 / 448000.0, 1, 1),
        (2728241.0 / 896000.0, 2, 1),
        (-1086367.0 / 1792000.0, 3, 1),
        (-9501.0 / 6400.0, 0, 2),
        (9501.0 / 6400.0, 1, 2),
        (-2679.0 / 25600.0, 2, 2),
        (13.0 / 64.0, 0, 3),
        (-13.0 / 128.0, 1, 3),
        (3.0 / 128.0, 0, 4),
    ],
];

// Trough depth over mean depth h/d (A.8), in powers of (H/d)/m.
const HOVERD: [&[Term]; 5] = [
    &[(1.0, 0, 0), (-1.0, 1, 0), (-1.0, 0, 1)],
    &[(-0.5, 0, 0), (0.5, 1, 0), (0.5, 0, 1), (-0.25, 1, 1)],
    &[
        (133.0 / 200.0, 0, 0),
        (-399.0 / 400.0, 1, 0),
        (133.0 / 400.0, 2, 0),
        (-233.0 / 200.0, 0, 1),
        (233.0 / 200.0, 1, 1),
        (-1.0 / 25.0, 2, 1),
        (0.5, 0, 2),
        (-0.25, 1, 2),
    ],
    &[
        (-122.0 / 75.0, 0, 0),
        (244.0 / 75.0, 1, 0),
        (-1227.0 / 500.0, 2, 0),
        (1241.0 / 1500.0, 3, 0),
        (481.0 / 150.0, 0, 1),
        (-481.0 / 100.0, 1, 1),
        (6529.0 / 3000.0, 2, 1),
        (-573.0 / 2000.0, 3, 1),
        (-52.0 / 25.0, 0, 2),
        (52.0 / 25.0, 1, 2),
        (-57.0 / 400.0, 2, 2),
        (0.5, 0, 3),
        (-0.25, 1, 3),
    ],
    &[
        (57231077.0 / 11760000.0, 0, 0),
        (-57231077.0 / 4704000.0, 1, 0),
        (69379843.0 / 5880000.0, 2, 0),
        (-130123673.0 / 23520000.0, 3, 0),
        (123967.0 / 120000.0, 4, 0),
        (-126350477.0 / 11760000.0, 0, 1),
        (126350477.0 / 5880000.0, 1, 1),
        (-26893043.0 / 1680000.0, 2, 1),
        (2579201.0 / 490000.0, 3, 1),
        (-302159.0 / 1470000.0, 4, 1),
        (3449.0 / 400.0, 0, 2),
        (-10347.0 / 800.0, 1, 2),
        (24361.0 / 4000.0, 2, 2),
        (-1779.0 / 2000.0, 3, 2),
        (-649.0 / 200.0, 0, 3),
        (649.0 / 200.0, 1, 3),
        (-123.0 / 400.0, 2, 3),
        (0.5, 0, 4),
        (-0.25, 1, 4),
    ],
];

// α/sqrt(3ε/(4m)) (A.2); order n sums the first n - 1 corrections.
const ALPHA: [&[Term]; 4] = [
    &[(0.25, 0, 0), (-7.0 / 8.0, 1, 0)],
    &[
        (1.0 / 32.0, 0, 0),
        (-11.0 / 32.0, 1, 0),
        (111.0 / 128.0, 2, 0),
    ],
    &[
        (-126817.0 / 336000.0, 0, 0),
        (114567.0 / 224000.0, 1, 0),
        (184711.0 / 1344000.0, 2, 0),
        (-149273.0 / 179200.0, 3, 0),
    ],
    &[
        (509843.0 / 2508800.0, 0, 0),
        (2777099.0 / 6272000.0, 1, 0),
        (-34858533.0 / 25088000.0, 2, 0),
        (13618217.0 / 25088000.0, 3, 0),
        (22012297.0 / 28672000.0, 4, 0),
    ],
];

// Surface eta/h (A.1): terms (coef, power of m, power of cn^2), times (ε/m)^order.
const ETA: [&[Term]; 5] = [
    &[(1.0, 1, 1)],
    &[(-0.75, 2, 1), (0.75, 2, 2)],
    &[
        (-61.0 / 80.0, 2, 1),
        (111.0 / 80.0, 3, 1),
        (61.0 / 80.0, 2, 2),
        (-53.0 / 20.0, 3, 2),
        (101.0 / 80.0, 3, 3),
    ],
    &[
        (-302.0 / 375.0, 2, 1),
        (59737.0 / 24000.0, 3, 1),
        (-4883.0 / 1600.0, 4, 1),
        (302.0 / 375.0, 2, 2),
        (-20791.0 / 4800.0, 3, 2),
        (35551.0 / 4800.0, 4, 2),
        (22109.0 / 12000.0, 3, 3),
        (-156611.0 / 24000.0, 4, 3),
        (17367.0 / 8000.0, 4, 4),
    ],
    &[
        (684317.0 / 1568000.0, 2, 1),
        (3014947.0 / 1568000.0, 3, 1),
        (-2209587.0 / 313600.0, 4, 1),
        (209511.0 / 32000.0, 5, 1),
        (-684317.0 / 1568000.0, 2, 2),
        (-114211.0 / 24500.0, 3, 2),
        (3910057.0 / 224000.0, 4, 2),
        (-2218593.0 / 112000.0, 5, 2),
        (4294557.0 / 1568000.0, 3, 3),
        (-490143.0 / 32000.0, 4, 3),
        (40547.0 / 1600.0, 5, 3),
        (7694543.0 / 1568000.0, 4, 4),
        (-12800441.0 / 784000.0, 5, 4),
        (1331817.0 / 313600.0, 5, 5),
    ],
];

fn poly(terms: &[Term], m: f64, e: f64) -> f64 {
    terms
        .iter()
        .map(|&(c, i, j)| c * m.powi(i) * e.powi(j))
        .sum()
}

/// Partial sums S_0..S_k of `lead + sum_i (x/m)^i P_i` and the result at `order` (1-based number of
/// correction terms `n`), Aitken-enhanced from the last three sums if asked.
fn series(lead: f64, terms: &[&[Term]], x: f64, m: f64, e: f64, n: usize, aitken: bool) -> f64 {
    let mut sums = Vec::with_capacity(terms.len() + 1);
    let mut s = lead;
    sums.push(s);
    let r = x / m;
    let mut p = 1.0;
    for t in terms.iter().take(if aitken { terms.len() } else { n }) {
        p *= r;
        s += p * poly(t, m, e);
        sums.push(s);
    }
    if aitken && sums.len() >= 3 {
        let k = sums.len() - 1;
        let den = sums[k] + sums[k - 2] - 2.0 * sums[k - 1];
        if den.abs() < 1e-6 {
            sums[k]
        } else {
            sums[k] - (sums[k] - sums[k - 1]).powi(2) / den
        }
    } else {
        s
    }
}

/// Dimensionless state of one m (all lengths over d, speeds over sqrt(g d)).
#[derive(Debug, Clone, Copy)]
struct State {
    m: f64,
    m1: f64,
    k: f64,
    e: f64,
    l_d: f64,
    c_nd: f64,
    /// Trough depth over mean depth.
    h_d: f64,
    /// Bernoulli constant R/(g d).
    r_nd: f64,
    delta: f64,
    eps: f64,
}

fn logistic(s: f64) -> (f64, f64) {
    // m = 1/(1+e^-s), m1 = 1/(1+e^s), both to full relative precision.
    (1.0 / (1.0 + (-s).exp()), 1.0 / (1.0 + s.exp()))
}

fn state(theory: CnoidalTheory, current: MeanCurrent, rel: f64, depth_m: f64, s: f64) -> State {
    let (m, m1) = logistic(s);
    let (k, e_int) = ellipke_checked(m, m1);
    let e = e_int / k;
    match theory {
        CnoidalTheory::FirstOrder => {
            let l_d = 4.0 * k * (m / (3.0 * rel)).sqrt();
            let c_nd = 1.0 + rel / m * (1.0 - 0.5 * m - 1.5 * e);
            State {
                m,
                m1,
                k,
                e: e_int,
                l_d,
                c_nd,
                h_d: 1.0 + rel / m * (m1 - e),
                r_nd: 1.0 + 0.5 * c_nd * c_nd,
                delta: 0.0,
                eps: rel,
            }
        }
        CnoidalTheory::Fenton { order, aitken } => {
            let n = order as usize;
            let h_d = series(1.0, &HOVERD, rel, m, e, n, aitken);
            let eps = rel / h_d;
            let lam = series(1.0, &LAMBDA, rel, m, e, n - 1, aitken);
            let l_d = 4.0 * k * (m / (3.0 * rel)).sqrt() * lam;
            let sgd = (GRAVITY_M_S2 * depth_m).sqrt();
            let c_nd = match current {
                MeanCurrent::Eulerian(ce) => {
                    ce / sgd + series(1.0, &UBAR, eps, m, e, n, aitken) * h_d.sqrt()
                }
                MeanCurrent::MassTransport(cs) => {
                    cs / sgd + series(1.0, &QFLUX, eps, m, e, n, aitken) * h_d.powf(1.5)
                }
            };
            let alpha = (0.75 * eps / m).sqrt() * series(1.0, &ALPHA, eps, m, e, n - 1, aitken);
            let r_nd = series(1.5, &RBERN, eps, m, e, n, aitken) * h_d;
            State {
                m,
                m1,
                k,
                e: e_int,
                l_d,
                c_nd,
                h_d,
                r_nd,
                delta: 4.0 / 3.0 * alpha * alpha,
                eps,
            }
        }
    }
}

/// What fixes the wave: its period or its wavelength.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    Period(f64),
    Wavelength(f64),
}

impl CnoidalWave {
    /// The cnoidal wave of height H (m) and period T (s) on mean depth d (m). `current` is used by
    /// Fenton's theory; FirstOrder always has zero mean Eulerian current.
    pub fn new(
        height_m: f64,
        period_s: f64,
        depth_m: f64,
        theory: CnoidalTheory,
        current: MeanCurrent,
    ) -> Result<Self, WavesError> {
        super::error::check_positive("period_s", period_s)?;
        Self::build(height_m, Target::Period(period_s), depth_m, theory, current)
    }

    /// The cnoidal wave of height H (m) and wavelength L (m) on mean depth d (m) (the study's
    /// tank trains are specified this way; BRIEF section 6).
    pub fn from_wavelength(
        height_m: f64,
        wavelength_m: f64,
        depth_m: f64,
        theory: CnoidalTheory,
        current: MeanCurrent,
    ) -> Result<Self, WavesError> {
        super::error::check_positive("wavelength_m", wavelength_m)?;
        Self::build(
            height_m,
            Target::Wavelength(wavelength_m),
            depth_m,
            theory,
            current,
        )
    }

    fn build(
        height_m: f64,
        target: Target,
        depth_m: f64,
        theory: CnoidalTheory,
        current: MeanCurrent,
    ) -> Result<Self, WavesError> {
        check_relative_height(height_m, depth_m)?;
        theory.validate()?;
        let current = match theory {
            CnoidalTheory::FirstOrder => MeanCurrent::Eulerian(0.0),
            _ => current,
        };
        let rel = height_m / depth_m;
        let tq = |st: &State| -> f64 {
            match target {
                Target::Period(_) => st.l_d / st.c_nd,
                Target::Wavelength(_) => st.l_d,
            }
        };
        let goal = match target {
            Target::Period(t) => t * (GRAVITY_M_S2 / depth_m).sqrt(),
            Target::Wavelength(l) => l / depth_m,
        };
        let no_solution = |why: String| WavesError::NoSolution {
            theory: "cnoidal".into(),
            message: why,
        };
        // Scan down from the solitary end.
        let s_top = 700.0;
        let st = state(theory, current, rel, depth_m, s_top);
        let mut f_hi = tq(&st) - goal;
        if f_hi.is_nan() || f_hi <= 0.0 {
            return Err(no_solution(format!(
                "the {} is longer than a cnoidal wave of m1 = 1e-304 allows",
                match target {
                    Target::Period(_) => "period",
                    Target::Wavelength(_) => "wavelength",
                }
            )));
        }
        let mut bracket = None;
        let mut s = s_top;
        while s > -700.0 {
            let s_next = s - if s > 40.0 { 4.0 } else { 0.25 };
            let st = state(theory, current, rel, depth_m, s_next);
            let f = tq(&st) - goal;
            if !(st.c_nd > 0.0 && st.l_d > 0.0 && f.is_finite()) || f > f_hi {
                // Left the branch (celerity through zero or T(m) turning) before crossing.
                break;
            }
            if f <= 0.0 {
                bracket = Some((s_next, s));
                break;
            }
            f_hi = f;
            s = s_next;
        }
        let Some((mut lo, mut hi)) = bracket else {
            return Err(no_solution(format!(
                "H/d = {rel:.4}: the {} is below the minimum this cnoidal theory gives at this height \
                 and depth (short wave, small Ursell number): use the stream-function wave",
                match target {
                    Target::Period(_) => "period",
                    Target::Wavelength(_) => "wavelength",
                }
            )));
        };
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let st = state(theory, current, rel, depth_m, mid);
            if tq(&st) - goal > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let st = state(theory, current, rel, depth_m, 0.5 * (lo + hi));
        Ok(Self::from_state(st, theory, current, height_m, depth_m))
    }

    fn from_state(
        st: State,
        theory: CnoidalTheory,
        current: MeanCurrent,
        height_m: f64,
        depth_m: f64,
    ) -> Self {
        let sgd = (GRAVITY_M_S2 * depth_m).sqrt();
        let l = st.l_d * depth_m;
        let c = st.c_nd * sgd;
        let trough = (st.h_d - 1.0) * depth_m;
        let mut w = Self {
            theory,
            current,
            height_m,
            depth_m,
            period_s: l / c,
            wavelength_m: l,
            celerity_m_s: c,
            m: st.m,
            m1: st.m1,
            k_elliptic: st.k,
            e_elliptic: st.e,
            trough_m: trough,
            crest_m: trough + height_m,
            trough_depth_m: st.h_d * depth_m,
            ursell: height_m * l * l / depth_m.powi(3),
            bernoulli_m2_s2: st.r_nd * GRAVITY_M_S2 * depth_m,
            warnings: Vec::new(),
            delta: st.delta,
        };
        if let CnoidalTheory::Fenton { .. } = theory {
            w.crest_m = w.eta_from_cn2(1.0);
        }
        let _ = st.eps;
        if w.ursell < URSELL_THRESHOLD {
            w.warnings.push(WaveWarning::UrsellTooSmall {
                ursell: w.ursell,
                threshold: URSELL_THRESHOLD,
            });
        }
        let hmax = fenton_max_relative_height(st.l_d);
        if height_m / depth_m > hmax {
            w.warnings.push(WaveWarning::AboveBreakingLimit {
                relative_height: height_m / depth_m,
                limit: hmax,
            });
        }
        w
    }

    /// Phase argument 2K (x - c t)/L of cn.
    fn arg(&self, x_m: f64, t_s: f64) -> f64 {
        2.0 * self.k_elliptic * (x_m - self.celerity_m_s * t_s) / self.wavelength_m
    }

    fn cn_sn_dn(&self, x_m: f64, t_s: f64) -> (f64, f64, f64) {
        let j = jacobi_checked(self.arg(x_m, t_s), self.m, self.m1);
        (j.cn, j.sn, j.dn)
    }

    fn eps_trough(&self) -> f64 {
        self.height_m / self.trough_depth_m
    }

    fn fenton_order(&self) -> (usize, bool) {
        match self.theory {
            CnoidalTheory::Fenton { order, aitken } => (order as usize, aitken),
            CnoidalTheory::FirstOrder => (1, false),
        }
    }

    fn eta_from_cn2(&self, c2: f64) -> f64 {
        match self.theory {
            CnoidalTheory::FirstOrder => self.trough_m + self.height_m * c2,
            CnoidalTheory::Fenton { .. } => {
                let (n, aitken) = self.fenton_order();
                let m = self.m;
                // eta/h = 1 + sum (ε/m)^i P_i(m, cn^2): reuse `series` with e := cn^2.
                let eta_h = series(1.0, &ETA, self.eps_trough(), m, c2, n, aitken);
                eta_h * self.trough_depth_m - self.depth_m
            }
        }
    }

    /// Fenton's velocity series (A.3) to second order in δ: returns (u, du/d(cn^2)) coefficients
    /// as polynomials in Y^2: a_p(C2) and a_p'(C2) for p = 0, 1.
    fn u_coeffs(&self, c2: f64) -> ([f64; 2], [f64; 2]) {
        let m = self.m;
        let d = self.delta;
        let m2 = m * m;
        let a0 = -1.0
            + d * (0.5 - m + m * c2)
            + d * d
                * (-79.0 / 40.0 * m2 - 19.0 / 40.0 + 79.0 / 40.0 * m + c2 * (-1.5 * m + 3.0 * m2)
                    - m2 * c2 * c2);
        let a0p = d * m + d * d * (-1.5 * m + 3.0 * m2 - 2.0 * m2 * c2);
        let a1 = d * d * (-0.75 * m + 0.75 * m2 + c2 * (-3.0 * m2 + 1.5 * m) + 2.25 * m2 * c2 * c2);
        let a1p = d * d * (-3.0 * m2 + 1.5 * m + 4.5 * m2 * c2);
        ([a0, a1], [a0p, a1p])
    }

    /// Fenton kinematics in the wave frame over sqrt(g h), and Y = height above bed over h.
    fn fenton_frame(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64, f64) {
        let (cn, sn, dn) = self.cn_sn_dn(x_m, t_s);
        let c2 = cn * cn;
        let h = self.trough_depth_m;
        let y = (z_m + self.depth_m) / h;
        let (a, ap) = self.u_coeffs(c2);
        let y2 = y * y;
        let u = a[0] + a[1] * y2;
        // d(cn^2)/dX with X = x/h: -2 cn sn dn * 2K h / L.
        let dc2 = -2.0 * cn * sn * dn * 2.0 * self.k_elliptic * h / self.wavelength_m;
        let v = -dc2 * (ap[0] * y + ap[1] * y2 * y / 3.0);
        (u, v, y)
    }
}

impl WaveKinematics for CnoidalWave {
    fn depth_m(&self) -> f64 {
        self.depth_m
    }
    fn celerity_m_s(&self) -> f64 {
        self.celerity_m_s
    }
    fn eta(&self, x_m: f64, t_s: f64) -> f64 {
        let (cn, _, _) = self.cn_sn_dn(x_m, t_s);
        self.eta_from_cn2(cn * cn)
    }
    fn velocity(&self, x_m: f64, z_m: f64, t_s: f64) -> (f64, f64) {
        match self.theory {
            CnoidalTheory::FirstOrder => {
                let (cn, sn, dn) = self.cn_sn_dn(x_m, t_s);
                let eta = self.trough_m + self.height_m * cn * cn;
                let d = self.depth_m;
                let c = self.celerity_m_s;
                let u = c * eta / (d + eta);
                let deta_dx =
                    -2.0 * self.height_m * cn * sn * dn * 2.0 * self.k_elliptic / self.wavelength_m;
                let du_dx = c * d / (d + eta).powi(2) * deta_dx;
                (u, -(z_m + d) * du_dx)
            }
            CnoidalTheory::Fenton { .. } => {
                let (u, v, _) = self.fenton_frame(x_m, z_m, t_s);
                let s = (GRAVITY_M_S2 * self.trough_depth_m).sqrt();
                (self.celerity_m_s + u * s, v * s)
            }
        }
    }
    fn pressure_over_density(&self, x_m: f64, z_m: f64, t_s: f64) -> f64 {
        match self.theory {
            CnoidalTheory::FirstOrder => GRAVITY_M_S2 * (self.eta(x_m, t_s) - z_m),
            CnoidalTheory::Fenton { .. } => {
                let (u, v, y) = self.fenton_frame(x_m, z_m, t_s);
                let h = self.trough_depth_m;
                self.bernoulli_m2_s2
                    - GRAVITY_M_S2 * h * y
                    - 0.5 * GRAVITY_M_S2 * h * (u * u + v * v)
            }
        }
    }
}
