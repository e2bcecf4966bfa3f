//! Issue 5: the SPH core. Verification against theory and published data; slow runs at the
//! study's resolution are `#[ignore]` (`cargo test --release -- --ignored sph`).

use std::path::Path;

use surfbreak::sph::cases::{MARTIN_MOYCE_SQUARE, MARTIN_MOYCE_SQUARE_HEIGHT};
use surfbreak::sph::diagnostics::{diagnostics, momentum};
use surfbreak::sph::energy::energy;
use surfbreak::sph::{Case, RunOptions, SphWorld, build_case, run};

use crate::util;

fn sets(kv: &[(&str, &str)]) -> Vec<(String, String)> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn case(name: &str, kv: &[(&str, &str)]) -> Case {
    build_case(name, &sets(kv)).expect("case builds")
}

/// Exact elliptic-drop ODE (REFERENCES.md 2, BRIEF eq. 22) by classical RK4 with 1e-7 s steps
/// (error ~ (dt A)^4 ~ 1e-20, far below the 0.5 % test): returns the semi-major axis b(t), m.
fn drop_exact(t_end: f64) -> f64 {
    let f = |y: [f64; 3]| {
        let (aa, a, b) = (y[0], y[1], y[2]);
        [aa * aa * (a * a - b * b) / (a * a + b * b), -aa * a, aa * b]
    };
    let n = (t_end / 1e-7).ceil() as usize;
    let h = t_end / n as f64;
    let mut y = [100.0, 1.0, 1.0];
    for _ in 0..n {
        let k1 = f(y);
        let k2 = f([0, 1, 2].map(|i| y[i] + 0.5 * h * k1[i]));
        let k3 = f([0, 1, 2].map(|i| y[i] + 0.5 * h * k2[i]));
        let k4 = f([0, 1, 2].map(|i| y[i] + h * k3[i]));
        y = [0, 1, 2].map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y[2]
}

#[test]
fn issue_5_exact_drop_ode_matches_references_table() {
    // REFERENCES.md 2 table (solve_ivp, rtol 1e-12): b = 1.083103 at 0.8 ms, 1.218285 at 2 ms,
    // 1.999302 at 8 ms; our RK4 must agree to the 7 digits printed.
    for (t, b) in [(0.0008, 1.083103), (0.002, 1.218285), (0.008, 1.999302)] {
        assert!((drop_exact(t) - b).abs() < 2e-6, "t={t}: {}", drop_exact(t));
    }
}

#[test]
fn issue_5_elliptic_drop_axis_momentum_energy() {
    // the study's resolution: 1884 particles (dp = sqrt(pi/1884)), c0 = 1400 m/s, no viscosity
    let mut c = case("elliptic-drop", &[]);
    let n = c.world.n_fluid();
    assert!((1850..=1920).contains(&n), "{n} particles, study used 1884");
    let e0 = energy(&c.world);
    let m = c.world.consts.mass;
    let scale_p: f64 = c
        .world
        .fluid
        .u
        .iter()
        .zip(&c.world.fluid.w)
        .map(|(u, w)| m * (u * u + w * w).sqrt())
        .sum();
    let summary = run(&mut c, &RunOptions::default(), None).expect("drop runs");
    let rows = &summary.state.probe;
    let last = rows.last().unwrap();
    assert!(last[0] >= 0.008 && last[0] < 0.00801);
    // semi-major axis within 0.5 % of the exact ODE at 8 ms (the issue's criterion); the worst
    // error over all outputs is printed for the record
    let mut worst: f64 = 0.0;
    for r in rows {
        let err = (r[1] - drop_exact(r[0])).abs() / drop_exact(r[0]);
        worst = worst.max(err);
    }
    let err8 = (last[1] - drop_exact(last[0])).abs() / drop_exact(last[0]);
    eprintln!(
        "elliptic drop: b({:.4} ms) = {:.6} (exact {:.6}), error {err8:.3e}, worst over outputs {worst:.3e}",
        last[0] * 1e3,
        last[1],
        drop_exact(last[0])
    );
    assert!(err8 < 0.005, "semi-major axis off by {err8}");
    // momentum: pair forces are exactly antisymmetric, so only rounding is left
    let (p, l) = momentum(&c.world);
    let scale_l: f64 = (0..n)
        .map(|i| {
            let f = &c.world.fluid;
            m * (f.x[i].hypot(f.z[i])) * (f.u[i].hypot(f.w[i]))
        })
        .sum();
    eprintln!(
        "momentum: |p|/sum m|v| = {:.3e}, |L|/sum m|r||v| = {:.3e}",
        p[0].hypot(p[1]) / scale_p,
        l.abs() / scale_l
    );
    assert!(p[0].hypot(p[1]) / scale_p < 1e-10);
    assert!(l.abs() / scale_l < 1e-10);
    // energy: total (kinetic + compressive + dissipated by density diffusion) drifts < 0.5 %
    let e1 = energy(&c.world);
    let drift = (e1.total_j - e0.total_j).abs() / e0.total_j;
    eprintln!(
        "energy drift {drift:.3e} (kinetic {:.6e} -> {:.6e} J/m)",
        e0.kinetic_j, e1.kinetic_j
    );
    assert!(drift < 0.005, "energy drift {drift}");
}

fn hydrostatic_check(c: &mut Case) {
    let eta = match c.probe.as_any().downcast_ref() {
        Some(surfbreak::sph::cases::Probe::Hydrostatic { eta_m, .. }) => *eta_m,
        _ => unreachable!(),
    };
    let e_start = energy(&c.world);
    let s = run(c, &RunOptions::default(), None).expect("runs");
    let w = &c.world;
    let err = surfbreak::sph::cases::hydrostatic_pressure_error(w, eta);
    let d = diagnostics(w);
    let ke: Vec<f64> = s.state.energy.iter().map(|r| r[1]).collect();
    eprintln!(
        "hydrostatic: t = {:.3} s, pressure error {:.4}, penetrated {}, KE first/max/last {:.3e}/{:.3e}/{:.3e} J/m, E_start {:.6e}",
        w.t_s,
        err,
        d.penetrated,
        ke[1],
        ke.iter().cloned().fold(0.0, f64::max),
        ke[ke.len() - 1],
        e_start.total_j
    );
    assert!(err < 0.02, "pressure error {err}");
    // the issue's literal reference rho0 g (eta - z), computed here independently (it differs
    // from the exact compressible column's pressure by at most ~rho0 g H / (14 B) = 0.5 %)
    let (eos, dp) = (w.eos(), w.params.dp_m);
    let mut err_lin: f64 = 0.0;
    for i in 0..w.fluid.len() {
        let z = w.fluid.z[i];
        if z < eta - 3.0 * dp {
            let want = eos.rho0 * 9.81 * (eta - z);
            err_lin = err_lin.max((eos.pressure(w.fluid.rho[i]) - want).abs() / want);
        }
    }
    eprintln!("hydrostatic: error against rho0 g (eta - z): {err_lin:.4}");
    assert!(
        err_lin < 0.02,
        "pressure error against rho0 g (eta - z): {err_lin}"
    );
    assert_eq!(d.penetrated, 0);
    // kinetic energy decaying: the last quarter's mean below the first quarter's
    let q = ke.len() / 4;
    let first: f64 = ke[1..=q].iter().sum::<f64>() / q as f64;
    let lastq: f64 = ke[ke.len() - q..].iter().sum::<f64>() / q as f64;
    assert!(
        lastq < first,
        "kinetic energy not decaying: {first} -> {lastq}"
    );
}

#[test]
fn issue_5_hydrostatic_tank_short() {
    // coarse and short for the default suite: dp = 0.05 m in a 1 m x 0.5 m tank for 1 s
    let mut c = case(
        "hydrostatic",
        &[
            ("dp_m", "0.05"),
            ("t_end_s", "1.0"),
            ("output_every_s", "0.02"),
        ],
    );
    hydrostatic_check(&mut c);
}

/// The issue's criterion: dp = 0.02 m, 1 m x 0.5 m, 2 s. Measured (session 2): pressure error
/// 0.35 % (0.67 % against rho0 g (eta - z); 2.46 % before the still-water column was placed
/// in SPH equilibrium), no
/// particle through a wall, largest speed below 1 mm/s from 0.5 s on.
#[test]
#[ignore]
fn issue_5_hydrostatic_tank_2s() {
    let mut c = case("hydrostatic", &[]);
    hydrostatic_check(&mut c);
}

#[test]
fn issue_5_fourtakas_diffusion_vanishes_in_hydrostatic_column() {
    // REFERENCES.md 5.5 unit test: at rest under gravity the Fourtakas term gives D ~ 0, the
    // Molteni-Colagrossi term does not.
    let rate = |kind: &str| {
        let mut c = case(
            "hydrostatic",
            &[
                ("dp_m", "0.05"),
                ("density_diffusion", kind),
                ("alpha", "0"),
            ],
        );
        c.world.eval();
        let w = &c.world;
        // interior fluid particles only (away from walls and surface)
        let mut m: f64 = 0.0;
        for i in 0..w.fluid.len() {
            let (x, z) = (w.fluid.x[i], w.fluid.z[i]);
            if x > 0.2 && x < 0.8 && z > 0.15 && z < 0.35 {
                m = m.max(w.fluid.drho[i].abs());
            }
        }
        m
    };
    let f = rate("fourtakas");
    let mc = rate("molteni-colagrossi");
    let none = rate("none");
    eprintln!("max |drho/dt| interior: fourtakas {f:.3e}, molteni {mc:.3e}, none {none:.3e}");
    // Molteni's rate is O(delta h c0 rho0 g / c0^2 / h) ~ 0.4 kg/m3/s here; Fourtakas (about
    // rho_a) cancels it to the second-order remainder of the series, x^2 ~ 1e-6 relative
    assert!(mc > 0.1, "molteni {mc}");
    assert!(f < 1e-4 * mc, "fourtakas not ~0: {f} vs molteni {mc}");
}

#[test]
fn issue_5_diffusion_lowers_a_lone_overdense_particle() {
    let mut c = case(
        "elliptic-drop",
        &[("c0_m_s", "1400"), ("a0_per_s", "0.001")],
    );
    let w = &mut c.world;
    // the particle nearest the centre
    let i = (0..w.fluid.len())
        .min_by(|&a, &b| {
            w.fluid.x[a]
                .hypot(w.fluid.z[a])
                .total_cmp(&w.fluid.x[b].hypot(w.fluid.z[b]))
        })
        .unwrap();
    for k in 0..w.fluid.len() {
        w.fluid.u[k] = 0.0;
        w.fluid.w[k] = 0.0;
        w.fluid.rho[k] = 1000.0;
    }
    w.fluid.rho[i] = 1010.0;
    w.eval();
    assert!(w.fluid.drho[i] < 0.0, "D_a = {}", w.fluid.drho[i]);
}

/// The dam break's `front.csv` rows in Martin and Moyce's variables for a = 2.25 in:
/// `[t sqrt(g/a), front / a, column height / a]`, with the clustering check of the issue.
fn dambreak_rows(c: &mut Case) -> Vec<[f64; 3]> {
    let a = 0.05715;
    let g = 9.81f64;
    let s = run(c, &RunOptions::default(), None).expect("dam break runs");
    let worst_cluster = s.state.diag.iter().map(|r| r[1]).fold(0.0, f64::max);
    eprintln!("dam break: worst clustering fraction {worst_cluster:.2e}");
    assert!(worst_cluster < 0.01, "clustering {worst_cluster}");
    s.state
        .probe
        .iter()
        .map(|r| [r[0] * (g / a).sqrt(), r[1] / a, r[2] / a])
        .collect()
}

fn dambreak_front(c: &mut Case) -> Vec<(f64, f64)> {
    dambreak_rows(c).iter().map(|r| (r[0], r[1])).collect()
}

/// Linear interpolation of `(x, y)` samples with x increasing; `None` outside.
fn interp(rows: &[(f64, f64)], x: f64) -> Option<f64> {
    rows.windows(2)
        .find(|w| w[0].0 <= x && x <= w[1].0)
        .map(|w| w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0))
}

/// Half of Martin and Moyce's quarter-inch height marks (6.35 mm), m: they timed the column's
/// surface at the wall as it passed each mark (REFERENCES.md 1.3, 1.4), so a simulated height
/// within half a mark of the table at every tabulated time reads the marks the experiment read.
const HALF_HEIGHT_MARK_M: f64 = 0.5 * 0.25 * 0.0254;

/// Asserts that the simulated residual column height at the wall is within
/// [`HALF_HEIGHT_MARK_M`] of a table `(tau, eta / (n^2 a))` at each of its `points` times within
/// the run (printing each point and the worst).
fn assert_column_height(
    label: &str,
    rows: &[[f64; 3]],
    table: &[(f64, f64)],
    n2: f64,
    a: f64,
    points: usize,
) {
    let sim: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[2] * a)).collect();
    let (mut worst, mut used) = (0.0f64, 0usize);
    for &(tau, h) in table.iter().filter(|p| p.0 > 0.0) {
        if let Some(eta) = interp(&sim, tau) {
            let lab = h * n2 * a;
            eprintln!(
                "tau = {tau:.2}: eta {:.2} mm (Martin-Moyce {:.2} mm)",
                1e3 * eta,
                1e3 * lab
            );
            worst = worst.max((eta - lab).abs());
            used += 1;
        }
    }
    eprintln!(
        "{label} column: worst height error {:.2} mm over {used} points",
        1e3 * worst
    );
    assert_eq!(used, points, "tabulated times within the run");
    assert!(
        worst < HALF_HEIGHT_MARK_M,
        "{label} column: worst {worst} m"
    );
}

/// Martin and Moyce's square column, residual height at the back wall (REFERENCES.md 1.3,
/// two independent reproductions of their table): at a/36 to tau 3.2 the simulated column is
/// within half a quarter-inch mark (3.2 mm) of the table at every tabulated time. Measured
/// (session 12, 1 thread): eta/a 0.885, 0.776, 0.664, 0.553, 0.462, 0.368 against 0.89, 0.78,
/// 0.67, 0.56, 0.44, 0.33 at tau 0.80-3.08 (within 0.01 a, 0.6 mm, to tau 2.15, then 0.022 a
/// and 0.038 a: the column drains more slowly than the experiment's late on); a/54 the same to
/// 0.004 a. The collapse that drives the surge is the experiment's, while the front leads this
/// same table's surge by 10-17 % (`issue_5_dambreak_front_martin_moyce`): what the front
/// lacks is at its tip (the release, resistance there), not in the column. The height table
/// also settles the surge table's provenance question (REFERENCES.md 1.2: both come from the
/// same jax-sph file): a tall column's height would not fit the square one's.
#[test]
fn issue_5_dambreak_square_column_height() {
    let a = 0.05715f64;
    // a/36 (1,296 particles) to tau 3.2: about 20 s of one core
    let mut c = case(
        "dambreak",
        &[("dp_m", &format!("{}", a / 36.0)), ("threads", "1")],
    );
    let rows = dambreak_rows(&mut c);
    assert_column_height("square", &rows, &MARTIN_MOYCE_SQUARE_HEIGHT, 1.0, a, 6);
}

/// Martin and Moyce's Z at T by linear interpolation of their table.
fn mm_z(t: f64) -> Option<f64> {
    interp(&MARTIN_MOYCE_SQUARE, t)
}

/// Martin and Moyce (1952) square column (n^2 = 1, a = 2.25 in = 57.15 mm). Reference table:
/// jax-sph `validation/ref/dambreak_data.py` (tumaer/jax-sph, `time_front`, `y_front`),
/// 20 points, reproduced to +-0.01 by the digitisation in TrixiParticles.jl
/// `validation/dam_break_2d/exp_surge_front.csv` (REFERENCES.md 1.2). Time scale: for the square
/// column T = n t sqrt(g/a) = t sqrt(g/a) (n = 1); t sqrt(2g/a) belongs to the n^2 = 2 column
/// of Koshizuka and Oka (REFERENCES.md 1.1: reading this table with sqrt(2g/a) would put the
/// square column ahead of the taller one, which is unphysical). Z steps by 0.222 = 1/2 in over
/// 2.25 in: the front was timed as it passed half-inch stations.
///
/// KNOWN FAILURE (measured, session 2). At the study's 54 x 54 particles the simulated front is
/// ahead of the table by 10-18 % for 1 <= T <= 3 (worst 17.8 % at T = 3.04: Z = 5.37 vs 4.56);
/// the simulated front speed dZ/dT over 1.5 < T < 3 is 1.77 against the experiment's 1.41
/// (shallow-water theory without resistance: 2). Session 5, with the front read within
/// 0.1 a + 2.5 dp of the bed (the 0.1 a + dp of before missed the surge at a/8): 9.6-17.3 %
/// ahead, worst at T = 2.95 (Z 5.20 vs 4.44); at a/20 (the standard preset's tradeoff row)
/// the worst is 2.6 %: the front moves ahead as dp shrinks. Checked, and ruled out as the cause:
/// - the front definition: the tip is a layer 2-3 particles thick; "furthest x where the layer
///   is at least 2 dp thick" gives the same Z to 0.2 %;
/// - resolution: the error grows as dp shrinks (worst 14.7 % at a/36, 17.8 % at a/54, 19.7 %
///   at a/80; speeds 1.71, 1.77, 1.82): the scheme converges to the resistance-free flow;
/// - viscosity: alpha = 0.1 gives 13.8 % (speed 1.70); laminar + SPS with nu = 1e-6 m^2/s on
///   the no-slip dynamic bed 18.4 % (the bed's boundary layer, sqrt(nu t) ~ 0.5 mm, is thinner
///   than dp = 1.06 mm, so the no-slip condition cannot act);
/// - a gate-opening delay (the experiment's finite release; Lethe adds T + 0.175 for n^2 = 2)
///   shifts the curve but cannot fix a 25 % speed difference (best shift 0.2: still 8.4 %);
/// - the dry bed's wall particles at hydrostatic density (a pressure cushion under the surge)
///   were set to rho0: no change (0.1 %).
///
/// - bed resistance (session 6, the quadratic bed law `bed_friction_cf`, which sums to
///   `rho C_f |u| u` per metre of bed): C_f 0.003 (Blasius for a smooth bed at the surge's
///   Reynolds numbers, 0.0025-0.004) moves the worst error from 17.3 % to 17.2 %; even 0.03
///   gives 16.1 % and 0.1 (rougher than any lab flume) 14.0 %. At T = 1 the front is already
///   10 % ahead, before friction can act.
///
/// - the kernel's truncation at the thin tip (session 20): with the gradients of the
///   continuity and pressure force renormalised (`gradient_correction = renormalised`, full
///   weight, `sph::equations::pairs`) the worst is 17.6 % at T = 2.95 and the mean over
///   1 <= T <= 3 12.5 % (plain: 17.3 %, 12.7 %; CLI runs of this test's case).
///
/// - the wall model and the study's options (session 30, CLI, 54 x 54): the study's ghost
///   Lennard-Jones and normal/tangential walls (once they held water,
///   `issue_5_study_force_walls_carry_the_still_water`) 16.1 % and 17.2 %; XSPH 0.25 and
///   0.5 18.5 % and 19.0 %; the study's set (cubic spline, predictor-corrector, XSPH 0.5)
///   18.7 %; no density diffusion 15.7 %; h = 2 dp 15.2 %; Mach 0.05 16.3 %.
///
/// - the solver on the tall column (session 7, `issue_5_dambreak_tall_column_front_speed`):
///   against Martin and Moyce's n^2 = 2 data (two independent reproductions) the same solver
///   at the same a/54 runs at the experiment's speed and leads it by a constant release delay
///   (0.215-0.292 in t sqrt(2g/a) over 1.5 <= Z <= 4). On this table the delay grows from 0.13
///   to 0.48 (a/54, 1.3 <= Z <= 4.6), and run on to T = 7 with a 15 a tank the simulated front
///   keeps dZ/dT 1.83 while the table's later points (REFERENCES.md 1.2, low confidence)
///   slow from 1.7 to 1.2. A 0.5 a high column (`height_ratio = 0.5`) is slower than the table
///   (dZ/dT 1.19): the table lies between the solver's half-height and square columns.
///
/// - the column (session 12, `issue_5_dambreak_square_column_height`): the residual height at
///   the back wall, from the same jax-sph file, is the experiment's to 0.6 mm through the
///   collapse (tau <= 2.15) and to 2.2 mm at tau 3.08: the water leaves the column as it did
///   in the experiment, and the lead is the tip's.
///
/// What is left is the release (the table starts at Z 1.11 at T 0.43; the gate's lift is not
/// modelled), surface tension at the tip, and this table's provenance (REFERENCES.md 1.2: its
/// attribution to the square column rests on a repository label). This test stays as the
/// record of that gap.
#[test]
#[ignore]
fn issue_5_dambreak_front_martin_moyce() {
    // the study's resolution (54 x 54 = 2916 particles), to T = 3.2. Tolerance 10 %
    // (REFERENCES.md 1: published solvers agree with these data to 5-10 % in Z).
    let mut c = case("dambreak", &[]);
    let rows = dambreak_front(&mut c);
    let mut worst: f64 = 0.0;
    for &(t, z) in &rows {
        if (1.0..=3.0).contains(&t) {
            let zr = mm_z(t).unwrap();
            eprintln!("T = {t:.3}: Z = {z:.3} (Martin-Moyce {zr:.3})");
            worst = worst.max((z - zr).abs() / zr);
        }
    }
    eprintln!("dam break worst relative front error {worst:.3}");
    assert!(
        worst < 0.10,
        "front {worst:.3} off Martin and Moyce (known: see the doc comment)"
    );
}

/// Martin and Moyce (1952), the tall column (n^2 = 2: a = 2.25 in wide, 2a high): surge front
/// (T = n t sqrt(g/a) = t sqrt(2g/a), Z = x/a) from Ocellaris `scripts/plot_dam_break.py`
/// ("Table 2 and 6"; Lethe's copy agrees to 0.02), REFERENCES.md 1.4.
const MARTIN_MOYCE_TALL: [(f64, f64); 15] = [
    (0.41, 1.11),
    (0.84, 1.22),
    (1.19, 1.44),
    (1.43, 1.67),
    (1.63, 1.89),
    (1.83, 2.11),
    (1.98, 2.33),
    (2.20, 2.56),
    (2.32, 2.78),
    (2.51, 3.00),
    (2.65, 3.22),
    (2.83, 3.44),
    (2.98, 3.67),
    (3.11, 3.89),
    (3.33, 4.11),
];

/// Martin and Moyce (1952), the tall column (n^2 = 2): residual height at the back wall
/// H = eta/(2a) against tau = t sqrt(g/a), from Ocellaris `scripts/plot_dam_break.py`
/// ("Table 2 and 6"), REFERENCES.md 1.4; quarter-inch marks over 4.5 in (steps of 0.056).
const MARTIN_MOYCE_TALL_HEIGHT: [(f64, f64); 17] = [
    (0.56, 0.94),
    (0.77, 0.89),
    (0.93, 0.83),
    (1.08, 0.78),
    (1.28, 0.72),
    (1.46, 0.67),
    (1.66, 0.61),
    (1.84, 0.56),
    (2.00, 0.50),
    (2.21, 0.44),
    (2.45, 0.39),
    (2.70, 0.33),
    (3.06, 0.28),
    (3.44, 0.22),
    (4.20, 0.17),
    (5.25, 0.11),
    (7.40, 0.06),
];

/// The same data, digitised independently from Martin and Moyce's Fig. 3 in pypr/pysph
/// `pysph/examples/db_exp_data.py` (a = 2.25 in), REFERENCES.md 1.4.
const MARTIN_MOYCE_TALL_PYSPH: [(f64, f64); 5] = [
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
];

/// T at which a table (T, Z), Z increasing, reaches `z`.
fn table_t_at(table: &[(f64, f64)], z: f64) -> Option<f64> {
    table
        .windows(2)
        .find(|w| w[0].1 <= z && z <= w[1].1)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (z - w[0].1) / (w[1].1 - w[0].1))
}

/// For every simulated front sample with `z_lo <= Z <= z_hi`: how much later the table
/// reaches the same Z (in the table's T).
fn front_delays(rows: &[(f64, f64)], table: &[(f64, f64)], z_lo: f64, z_hi: f64) -> Vec<f64> {
    rows.iter()
        .filter(|&&(_, z)| (z_lo..=z_hi).contains(&z))
        .filter_map(|&(t, z)| table_t_at(table, z).map(|td| td - t))
        .collect()
}

/// Martin and Moyce's tall column (n^2 = 2), which two independent reproductions agree on
/// (Ocellaris' table and PySPH's digitisation of Fig. 3 differ by <= 0.04 in T): the
/// simulated front runs at the experiment's speed, and leads it by a constant time, the
/// experiment's release (the gate is not modelled; Lethe adds 0.175 in this T for it,
/// REFERENCES.md 1). Measured (session 7, 1 thread) over 1.5 <= Z <= 4 (REFERENCES.md 1: the
/// release dominates below Z 1.5): at a/36 the delay is 0.186-0.276 (mean 0.225; PySPH's
/// digitisation 0.247); at a/54 0.215-0.292 (mean 0.247). Unshifted, the front leads the
/// table by 10-18 % in Z, as on the square column (`issue_5_dambreak_front_martin_moyce`);
/// there, however, the delay is not constant: over the same Z at a/54 it runs 0.130-0.315
/// (in t sqrt(g/a)), and grows to 0.48 by Z 4.6 (a 20 % difference in speed, which fails
/// check 2), while this solver gives the tall column's speed to 5 %.
/// Checks: (1) the delay is a release delay: positive and under 0.35 (twice Lethe's); (2) it
/// is constant: every sample within 0.06 of the mean (0.06 in T is 5 % of the front's travel
/// time from Z 1.3 to 4), i.e. the front, shifted by the one delay, is on the table to 0.06 in
/// T; (3) the second reproduction gives the same delay to 0.05; (4) the residual height.
#[test]
fn issue_5_dambreak_tall_column_front_speed() {
    let a = 0.05715f64;
    let g = 9.81f64;
    let n = 2f64.sqrt();
    // a/36 to T = 3.4 (2,592 fluid particles; about 25 s of one core)
    let t_end = 3.4 / n * (a / g).sqrt();
    let mut c = case(
        "dambreak",
        &[
            ("height_ratio", "2"),
            ("dp_m", &format!("{}", a / 36.0)),
            ("t_end_s", &format!("{t_end}")),
        ],
    );
    let all = dambreak_rows(&mut c);
    let rows: Vec<(f64, f64)> = all.iter().map(|r| (n * r[0], r[1])).collect();
    let delays = front_delays(&rows, &MARTIN_MOYCE_TALL, 1.5, 4.0);
    assert!(delays.len() > 20, "{} samples", delays.len());
    let mean = delays.iter().sum::<f64>() / delays.len() as f64;
    let (lo, hi) = delays
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &d| {
            (l.min(d), h.max(d))
        });
    let pysph = front_delays(&rows, &MARTIN_MOYCE_TALL_PYSPH, 1.5, 4.0);
    let mean_py = pysph.iter().sum::<f64>() / pysph.len() as f64;
    eprintln!(
        "tall column: delay of the table behind the front {mean:.3} (range {lo:.3}..{hi:.3}, {} samples); PySPH digitisation {mean_py:.3}",
        delays.len()
    );
    assert!(mean > 0.0 && mean < 0.35, "delay {mean}");
    assert!(
        lo > mean - 0.06 && hi < mean + 0.06,
        "delay not constant: {lo}..{hi} around {mean}"
    );
    assert!((mean_py - mean).abs() < 0.05, "{mean_py} vs {mean}");
    // (4) the residual column at the wall is the experiment's to half a quarter-inch mark at
    // every tabulated time to tau 2.40 (Table 6's heights, REFERENCES.md 1.4). Measured
    // (session 12, a/36): eta/2a within 0.008 of the table to tau 1.84, then 0.017 and 0.022
    // at tau 2.00 and 2.21 (2.5 mm; run on to tau 3.44 the gap grows to 0.049, 5.6 mm: the
    // column drains more slowly than the experiment's late on, as the square one does).
    assert_column_height("tall", &all, &MARTIN_MOYCE_TALL_HEIGHT, 2.0, a, 10);
}

#[test]
fn issue_5_dambreak_coarse_front() {
    // 20 x 20 particles to T = 2: a smoke check of the whole chain with a looser 15 % band
    // (at this resolution the column is only 20 particles high).
    let a = 0.05715f64;
    let t_end = 2.0 * (a / 9.81).sqrt();
    let mut c = case(
        "dambreak",
        &[
            ("dp_m", &format!("{}", a / 20.0)),
            ("t_end_s", &format!("{t_end}")),
        ],
    );
    let rows = dambreak_front(&mut c);
    for &(t, z) in &rows {
        if (1.0..=2.0).contains(&t) {
            let zr = mm_z(t).unwrap();
            assert!((z - zr).abs() / zr < 0.15, "T = {t}: Z = {z} vs {zr}");
        }
    }
}

/// The lowest fluid particle of the surge's tip (its last 10 spacings) over the floor's face,
/// in spacings, after a coarse dam break (a/28.6, to t = 0.2 s, T = 2.6) with `wall_pressure`.
fn surge_tip_height_over_floor(wall_pressure: &str) -> f64 {
    let dp = 0.002;
    let mut c = case(
        "dambreak",
        &[
            ("dp_m", "0.002"),
            ("t_end_s", "0.2"),
            ("wall_pressure", wall_pressure),
            ("threads", "1"),
        ],
    );
    run(&mut c, &RunOptions::default(), None).expect("dam break runs");
    let (f, b) = (&c.world.fluid, &c.world.bound);
    let front = f.x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // the floor's top row under the surge (the tank's walls are at x = 0 and far beyond it)
    let face = (0..b.len())
        .filter(|&j| b.x[j] > 0.1 && b.x[j] < front && b.z[j] < 0.01)
        .map(|j| b.z[j])
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.5 * dp;
    let low = (0..f.len())
        .filter(|&i| f.x[i] > front - 10.0 * dp)
        .map(|i| f.z[i])
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "{wall_pressure} walls: front {front:.4} m, tip's lowest particle {:.2} dp over the floor face",
        (low - face) / dp
    );
    (low - face) / dp
}

/// The surge's tip over the dry floor rides on the dynamic boundary's pressure cushion: the
/// continuity density of the wall particles it passes is compressed by the approaching water
/// and the tip's few particles are held ~1.5 dp over the face (a resting lattice's first row
/// is at 0.5 dp). The bed friction (`bed_friction_cf`), carried by the wall's kernel fraction,
/// then barely reaches it (Wendland C2, h = 1.5 dp: W at 2.25 dp from the top wall row is 3 % of
/// its value at 1 dp). With the pressure extrapolated from the fluid (Adami et al. 2012) the
/// wall follows the thin layer and the tip rests on the face. Measured (session 9, this set-up):
/// continuity 1.46-1.67 dp from t = 0.05 to 0.21 s, extrapolated 0.28-0.56 dp; the same front
/// (0.263 against 0.264 m at 0.21 s: the cushion does not change the frictionless surge). The
/// Synolakis swash showed the same (1.72-1.85 dp against 0.0-0.8 dp), which is why that case
/// uses the extrapolated walls (cases/synolakis.rs).
#[test]
fn issue_5_surge_tip_hovers_on_continuity_walls_and_rests_on_extrapolated_ones() {
    let cont = surge_tip_height_over_floor("continuity");
    let extr = surge_tip_height_over_floor("extrapolated");
    assert!(cont > 1.2, "continuity walls: tip {cont} dp over the face");
    assert!(
        extr > 0.0 && extr < 0.8,
        "extrapolated walls: tip {extr} dp"
    );
}

fn seiche_period(kv: &[(&str, &str)]) -> (f64, f64) {
    let mut c = case("seiche", kv);
    let s = run(&mut c, &RunOptions::default(), None).expect("seiche runs");
    let p = s.scalars["period_s"].as_f64().expect("a period");
    let lin = s.scalars["linear_period_s"].as_f64().unwrap();
    (p, lin)
}

/// The default run (dp = 0.01 m, 10,000 particles, 4.6 s: about 7 min of one core).
/// Measured (session 2): 1.9468 s against 1.97652 s, -1.50 %.
#[test]
#[ignore]
fn issue_5_seiche_period() {
    // L = 2 m, h = 0.5 m: T = 1.97652 s from full linear dispersion (REFERENCES.md 7 table)
    let (p, lin) = seiche_period(&[]);
    eprintln!("seiche period {p:.4} s vs linear {lin:.5} s");
    assert!((lin - 1.97652).abs() < 1e-4);
    assert!((p - lin).abs() / lin < 0.02, "period {p} vs {lin}");
}

fn frames_equal(a: &Path, b: &Path) {
    let fa = std::fs::read_to_string(a).unwrap();
    let fb = std::fs::read_to_string(b).unwrap();
    assert!(fa == fb, "{} and {} differ", a.display(), b.display());
}

#[test]
fn issue_5_resume_is_bit_for_bit() {
    // the plain gradients and the renormalised ones (the wave cases' default), whose
    // matrices are recomputed from the state at every evaluation and so need no checkpoint
    for (tag, gradients) in [
        ("plain", "gradient_correction=none"),
        ("renormalised", "gradient_correction=renormalised"),
    ] {
        resume_is_bit_for_bit(tag, gradients);
    }
}

fn resume_is_bit_for_bit(tag: &str, gradients: &str) {
    let a = 0.05715f64;
    let dp = format!("dp_m={}", a / 12.0);
    let base = [
        "sph",
        "--case",
        "dambreak",
        "--set",
        &dp,
        "--set",
        "output_every_s=0.01",
        "--set",
        gradients,
    ];
    resumed_run_is_the_uninterrupted_one(
        &format!("sph-resume-{tag}"),
        &base,
        ("t_end_s=0.03", "t_end_s=0.06"),
        7,
        &["energy.csv", "front.csv", "diagnostics.csv"],
    );
}

/// Run `base` to the second end time, and to the first then resumed from its checkpoint to
/// the second: every frame (at least `min_frames`) and every one of `tables` is identical
/// (VTK numbers are shortest round-trip decimals). Returns the uninterrupted run's directory.
fn resumed_run_is_the_uninterrupted_one(
    tag: &str,
    base: &[&str],
    (half_end, full_end): (&str, &str),
    min_frames: usize,
    tables: &[&str],
) -> std::path::PathBuf {
    let dir = util::temp_dir(tag);
    let (full, half) = (dir.join("full"), dir.join("half"));
    for (out, t_end) in [(&full, full_end), (&half, half_end)] {
        let o = util::run(&[base, &["--set", t_end, "--out", out.to_str().unwrap()]].concat());
        assert!(o.status.success(), "{}", util::stderr(&o));
    }
    let ck = half.join("checkpoint.bin");
    let o = util::run(&[
        "sph",
        "--resume",
        ck.to_str().unwrap(),
        "--set",
        full_end,
        "--out",
        half.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let frames: Vec<_> = std::fs::read_dir(full.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(frames.len() >= min_frames, "{} frames", frames.len());
    for f in &frames {
        frames_equal(&full.join("frames").join(f), &half.join("frames").join(f));
    }
    for t in tables {
        frames_equal(&full.join(t), &half.join(t));
    }
    full
}

/// A checkpoint that is missing, not one, or cut short is refused as bad input (exit 2) with
/// the file's name and what is wrong, and nothing is run: a good checkpoint's first 100 bytes
/// (its header cut), its first half (the particle data cut), a text file, a missing path.
/// `sph --case dambreak` at a/8 to 0.01 s into `out` (a few steps: frames, tables, a
/// checkpoint); it must succeed.
fn small_dambreak(out: &Path) {
    let a = 0.05715f64;
    let o = util::run(&[
        "sph",
        "--case",
        "dambreak",
        "--set",
        &format!("dp_m={}", a / 8.0),
        "--set",
        "t_end_s=0.01",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
}

#[test]
fn issue_5_resume_refuses_a_bad_checkpoint_by_name() {
    let dir = util::temp_dir("sph-bad-checkpoint");
    let good = dir.join("good");
    small_dambreak(&good);
    let bytes = std::fs::read(good.join("checkpoint.bin")).unwrap();
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("header_cut.bin", bytes[..100].to_vec(), "truncated header"),
        (
            "data_cut.bin",
            bytes[..bytes.len() / 2].to_vec(),
            "truncated data",
        ),
        ("text.bin", b"case = \"dambreak\"\n".to_vec(), "wrong magic"),
        ("missing.bin", Vec::new(), "bad checkpoint"),
    ];
    for (name, content, why) in cases {
        let path = dir.join(name);
        if name != "missing.bin" {
            std::fs::write(&path, content).unwrap();
        }
        let out = dir.join(format!("out-{name}"));
        let o = util::run(&[
            "sph",
            "--resume",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = util::stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(name) && err.contains(why), "{name}: {err}");
        assert!(!out.join("energy.csv").exists(), "{name}: it ran");
    }
}

#[test]
fn issue_5_resume_keeps_probe_rows_of_any_length() {
    // a crest probe's rows hold as many crests as each output found (cnoidal-tank: 7 or 8 in
    // session 24's 40 per depth run, whose checkpoint then read back as truncated); the tank's
    // default far end also moves a second wall, and the resumed run asks for a later end than
    // the first half did (the piston's trajectory must not depend on it). Resumed half-way,
    // every frame and table is the uninterrupted run's.
    let base = [
        "sph",
        "--case",
        "cnoidal-tank",
        "--set",
        "alpha=0.4",
        "--set",
        "dp_m=0.0375",
        "--set",
        "output_every_s=0.1",
        "--set",
        "threads=1",
    ];
    let full = resumed_run_is_the_uninterrupted_one(
        "sph-resume-crests",
        &base,
        ("t_end_s=0.6", "t_end_s=1.2"),
        12,
        &[
            "energy.csv",
            "diagnostics.csv",
            "crests.csv",
            "crest_tracks.csv",
        ],
    );
    // the crests per output (crests.csv: t_s, crest_id, ...) are not all the same number
    let crests = std::fs::read_to_string(full.join("crests.csv")).unwrap();
    let mut per_t = std::collections::BTreeMap::<String, usize>::new();
    for line in crests.lines().skip(1) {
        *per_t
            .entry(line.split(',').next().unwrap().to_string())
            .or_default() += 1;
    }
    let counts: std::collections::BTreeSet<usize> = per_t.values().copied().collect();
    assert!(counts.len() > 1, "crests per output {counts:?}");
    // every crest has a row of 10 fields; what a short track cannot have is left empty, never NaN
    let tracks = std::fs::read_to_string(full.join("crest_tracks.csv")).unwrap();
    assert!(!tracks.contains("NaN"), "{tracks}");
    for line in tracks.lines() {
        assert_eq!(line.split(',').count(), 10, "{line}");
    }
}

fn state_bits(w: &SphWorld) -> Vec<u64> {
    let f = &w.fluid;
    let mut order: Vec<usize> = (0..f.len()).collect();
    order.sort_by_key(|&i| f.id[i]);
    order
        .iter()
        .flat_map(|&i| [f.x[i], f.z[i], f.u[i], f.w[i], f.rho[i]].map(f64::to_bits))
        .collect()
}

#[test]
fn issue_5_same_numbers_for_any_thread_count() {
    let a = 0.05715f64;
    let dp = format!("{}", a / 30.0);
    for gradients in ["none", "renormalised"] {
        let mut out = Vec::new();
        for threads in ["1", "2", "3"] {
            let mut c = case(
                "dambreak",
                &[
                    ("dp_m", &dp),
                    ("threads", threads),
                    ("gradient_correction", gradients),
                ],
            );
            for _ in 0..60 {
                c.world.step().unwrap();
            }
            out.push(state_bits(&c.world));
        }
        assert!(out[0] == out[1] && out[1] == out[2], "{gradients}");
    }
}

#[test]
fn issue_5_every_option_runs() {
    // each of the study's alternatives runs a few steps of a small dam break and stays sane
    let a = 0.05715f64;
    let dp = format!("{}", a / 12.0);
    for (k, v) in [
        ("kernel", "cubic-spline"),
        ("kernel", "cubic-spline-tc"),
        ("kernel", "vaughan"),
        ("integrator", "predictor-corrector"),
        ("boundary", "ghost-lj"),
        ("boundary", "normal-tangential"),
        ("viscosity", "laminar-sps"),
        ("xsph", "0.5"),
        ("shepard_every", "10"),
        ("settling_steps", "20"),
        ("density_diffusion", "molteni-colagrossi"),
        ("density_diffusion", "antuono"),
        ("gradient_correction", "renormalised"),
    ] {
        // to 0.1 s (T = 1.3): water its walls do not hold falls 5 cm, a whole column's
        // height, by then, and the run stops (the study's walls did, up to session 30)
        let mut c = case("dambreak", &[("dp_m", &dp), (k, v), ("t_end_s", "0.1")]);
        let s =
            run(&mut c, &RunOptions::default(), None).unwrap_or_else(|e| panic!("{k}={v}: {e}"));
        assert!(s.steps > 10, "{k}={v}");
        let front = s.state.probe.last().unwrap()[1];
        assert!(front > a && front < 3.0 * a, "{k}={v}: front {front}");
        let d = diagnostics(&c.world);
        assert_eq!(d.penetrated, 0, "{k}={v}");
        let lowest = c
            .world
            .fluid
            .z
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        // the bed's face is z = 0, its particle row (where the study's force walls act from)
        // half a spacing below
        assert!(
            lowest > -0.5 * a / 12.0,
            "{k}={v}: a fluid particle at z = {lowest} m, under the bed"
        );
    }
}

/// The study's force walls (BRIEF eqs. 20, 21) carry the water. Up to session 30 their
/// accelerations were scaled by the particle mass (kg per metre, 0.001-0.02 in the cases)
/// with the dynamic walls' `m_b`-weighted pair sums, and the ghost walls' strength D was 0
/// unless given: with either option the still tank fell through its bed in free fall (the
/// bottom row at w = -g t) and stopped with "particles left the domain" at 0.04 s in the
/// study's dam break. Here the tank at dp = 0.05 m (10 rows) rests for 1 s on one row of
/// force-wall particles: no particle through a wall (for these walls, behind the wall
/// particles' line: `Diagnostics::penetrated`), the walls' force on the water equals its
/// weight over the run (the time mean of the net force per kg, the fluid's mean vertical
/// velocity over the time, is 0 against -g for water the walls do not hold: measured
/// -0.0011 g on both, session 30; at the last step -0.012 g and -0.022 g as the water still
/// rocks), and the water settles by less than the bottom row's room (its centre of mass falls
/// 0.40 dp on the ghost walls, whose potential the energy balance books: total energy within
/// 0.22 J/m of its start against 23 J/m in the walls' potential at the peak; 0.96 dp on the
/// normal/tangential walls, which have no potential and, with A = 0.01 c0^2 / h, let the
/// bottom row settle to 0.2 dp from the wall row; the bound is the row's dp to the wall
/// row plus a quarter spacing for the lattice's rearrangement).
/// What they do to the pressure (20 % and 53 % off rho g (eta - z) at this resolution, from
/// the near-wall rows, against 0.4 % on dynamic walls) is the study's result, not asserted.
#[test]
fn issue_5_study_force_walls_carry_the_still_water() {
    for wall in ["ghost-lj", "normal-tangential"] {
        let mut c = case(
            "hydrostatic",
            &[
                ("dp_m", "0.05"),
                ("t_end_s", "1.0"),
                ("output_every_s", "0.02"),
                ("boundary", wall),
            ],
        );
        let e0 = energy(&c.world);
        let mean_z = |w: &SphWorld| w.fluid.z.iter().sum::<f64>() / w.fluid.len() as f64;
        let z0 = mean_z(&c.world);
        let s = run(&mut c, &RunOptions::default(), None).unwrap_or_else(|e| panic!("{wall}: {e}"));
        let w = &c.world;
        let d = diagnostics(w);
        let g = 9.81;
        let mean_az = w.fluid.az.iter().sum::<f64>() / w.fluid.len() as f64;
        // the time mean of the net force over the run, as an acceleration: the fluid's mean
        // vertical velocity (it starts at rest) over the time
        let mean_w = w.fluid.w.iter().sum::<f64>() / w.fluid.len() as f64;
        let net = mean_w / w.t_s;
        let drop_dp = (z0 - mean_z(w)) / w.params.dp_m;
        let e1 = energy(w);
        let wall_pot_max = s.state.energy.iter().map(|r| r[5]).fold(0.0, f64::max);
        eprintln!(
            "{wall}: t {:.3} s, penetrated {}, mean a_z {:.3e} m/s2 ({:.4} g; over the run {:.5} g), centre of mass down {drop_dp:.3} dp, total energy {:.4} -> {:.4} J/m (wall potential peak {wall_pot_max:.3} J/m)",
            w.t_s,
            d.penetrated,
            mean_az,
            mean_az / g,
            net / g,
            e0.total_j,
            e1.total_j
        );
        assert!(w.t_s > 0.999, "{wall}: stopped at {}", w.t_s);
        assert_eq!(d.penetrated, 0, "{wall}");
        // the walls carry the weight: water in free fall has mean a_z = -g
        assert!(net.abs() < 0.01 * g, "{wall}: net force {net} m/s2 per kg");
        assert!(
            drop_dp > 0.0 && drop_dp < 1.25,
            "{wall}: settled {drop_dp} dp"
        );
        if wall == "ghost-lj" {
            // the Lennard-Jones potential is in the balance (BRIEF eq. 20): without it the
            // total would be off by the walls' potential, 23 J/m at its peak here
            assert!(wall_pot_max > 1.0, "wall potential {wall_pot_max}");
            let dev = s
                .state
                .energy
                .iter()
                .map(|r| (r[6] - e0.total_j).abs())
                .fold(0.0, f64::max);
            assert!(dev < 0.05 * wall_pot_max, "energy off by {dev} J/m");
        }
    }
}

/// Each way a run can diverge (issue 5: NaN, a density outside the equation of state's
/// range, a particle out of the domain, the step below 1/16 of the preferred step) stops the
/// step with its own diagnosis, names the particle that caused it (by id, with its state;
/// for a NaN, which reaches its neighbours within the step, among them) and leaves the world
/// as it was before the step (so the last good frame is what is written). One fluid particle
/// of a small dam break is spoiled each time: its velocity made NaN; its density doubled (the
/// accepted range is 0.8-1.25 rho0); put 1 m along, past the domain's edge (a particle fast
/// enough to get there in a step would collapse the step first); given 500 m/s upward (c0 is
/// 10.6 m/s), for which the CFL condition asks 2.5e-7 s against the preferred 1.35e-4 s
/// (session 30).
#[test]
fn issue_5_each_divergence_is_diagnosed_with_the_particle_that_caused_it() {
    use surfbreak::sph::{DivergenceKind, SphError};
    let a = 0.05715f64;
    let dp = format!("{}", a / 12.0);
    type Spoil = fn(&mut SphWorld, usize);
    let spoils: [(&str, Spoil); 4] = [
        ("nan", |w, i| w.fluid.u[i] = f64::NAN),
        ("density", |w, i| w.fluid.rho[i] *= 2.0),
        ("escaped", |w, i| w.fluid.x[i] += 1.0),
        ("step", |w, i| w.fluid.w[i] = 500.0),
    ];
    for (tag, spoil) in spoils {
        let mut c = case("dambreak", &[("dp_m", &dp), ("threads", "1")]);
        for _ in 0..5 {
            c.world.step().unwrap();
        }
        let w = &mut c.world;
        // a NaN reaches every neighbour within the step, and the report lists the lowest
        // ids of those at fault: spoil the particle of id 0 there, one inside the column else
        let i = if tag == "nan" {
            w.fluid.id.iter().position(|&k| k == 0).unwrap()
        } else {
            w.fluid.len() / 2
        };
        let id = w.fluid.id[i];
        spoil(w, i);
        let (t0, step0) = (w.t_s, w.step);
        // positions by id (the step begins by sorting the particles into cell order)
        let by_id = |w: &SphWorld| {
            let mut v: Vec<(u32, u64, u64)> = (0..w.fluid.len())
                .map(|k| {
                    (
                        w.fluid.id[k],
                        w.fluid.x[k].to_bits(),
                        w.fluid.z[k].to_bits(),
                    )
                })
                .collect();
            v.sort_unstable();
            v
        };
        let x0 = by_id(w);
        let err = w.step().expect_err(tag);
        let SphError::Diverged {
            step,
            t_s,
            kind,
            count,
            particles,
        } = &err
        else {
            panic!("{tag}: {err}");
        };
        eprintln!("{tag}: {err}");
        let want = match tag {
            "nan" => matches!(kind, DivergenceKind::NotFinite),
            "density" => matches!(kind, DivergenceKind::DensityOutOfRange { .. }),
            "escaped" => matches!(kind, DivergenceKind::Escaped),
            _ => {
                matches!(kind, DivergenceKind::StepCollapsed { dt_s, preferred_s } if dt_s < &(preferred_s / 16.0))
            }
        };
        assert!(want, "{tag}: {kind:?}");
        assert!(
            *count >= 1 && particles.iter().any(|p| p.id == id),
            "{tag}: {err}"
        );
        assert_eq!((*step, *t_s), (step0, t0), "{tag}");
        // the state before the step is kept: time, step and positions
        assert_eq!((w.t_s, w.step), (t0, step0), "{tag}");
        assert!(by_id(w) == x0, "{tag}: positions changed");
    }
}

/// `sph --case dambreak --bench --json` for 20 steps at `dp` with the `--set` pairs `extra`.
fn dambreak_bench_json(dp: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["sph", "--case", "dambreak", "--set", dp, "--bench"];
    for e in extra {
        args.extend(["--set", e]);
    }
    args.extend(["--set", "max_steps=20", "--json"]);
    let o = util::run(&args);
    assert!(o.status.success(), "{}", util::stderr(&o));
    util::json(&o)
}

#[test]
fn issue_5_cli_json_unknown_key_and_divergence() {
    let a = 0.05715f64;
    let dp = format!("dp_m={}", a / 10.0);
    let j = dambreak_bench_json(&dp, &[]);
    for k in ["particles", "steps", "wall_s", "particle_steps_per_s"] {
        assert!(j.get(k).is_some(), "missing {k}");
    }
    assert_eq!(j["particles"], 100);
    assert_eq!(j["steps"], 20);
    // the symplectic step evaluates the rates twice (at the start and at the half step)
    assert_eq!(j["evaluations"], 40);
    // the predictor-corrector once (at the half step), after one evaluation to start
    let j = dambreak_bench_json(&dp, &["integrator=predictor-corrector"]);
    assert_eq!(j["steps"], 20);
    assert_eq!(j["evaluations"], 21);
    let o = util::run(&["sph", "--case", "dambreak", "--set", "bogus_key=3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        util::stderr(&o).contains("bogus_key"),
        "{}",
        util::stderr(&o)
    );
    let o = util::run(&["sph", "--case", "dambreak", "--set", "kernel=gauss"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(util::stderr(&o).contains("kernel"));
    // a far too small speed of sound (1.5 m/s for surges of 1 m/s): the column compresses
    // beyond the EOS's range during the run -> exit 1 with a report
    let dir = util::temp_dir("sph-diverge");
    let o = util::run(&[
        "sph",
        "--case",
        "dambreak",
        "--set",
        &dp,
        "--set",
        "c0_m_s=1.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", util::stderr(&o));
    let err = util::stderr(&o);
    assert!(
        err.contains("diverged") && err.contains("offending particles") && err.contains("rho="),
        "{err}"
    );
    assert!(dir.join("frames/last_good.vtk").exists());
    assert!(dir.join("divergence.txt").exists());
}

#[test]
fn issue_5_vtk_frame_format() {
    let dir = util::temp_dir("sph-vtk");
    small_dambreak(&dir);
    let t = std::fs::read_to_string(dir.join("frames/frame_00000.vtk")).unwrap();
    let lines: Vec<&str> = t.lines().collect();
    assert!(
        lines[1].starts_with("surfbreak sph frame t_s=")
            && lines[1].contains(" dp_m=")
            && lines[1].contains(" h_m=")
    );
    assert_eq!(lines[2], "ASCII");
    assert_eq!(lines[3], "DATASET POLYDATA");
    let n: usize = lines[4].split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(lines[5].split_whitespace().nth(1) == Some("0"));
    for key in [
        "SCALARS kind int 1",
        "SCALARS id int 1",
        "SCALARS density_kg_m3 double 1",
        "SCALARS pressure_pa double 1",
        "VECTORS velocity_m_s double",
    ] {
        assert!(t.contains(key), "missing {key}");
    }
    assert!(t.contains(&format!("VERTICES {n} {}", 2 * n)));
    let e = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    assert!(e.starts_with(
        "t_s,kinetic_j,gravitational_j,compressive_j,dissipated_j,boundary_j,total_j\n"
    ));
    assert!(
        std::fs::read_to_string(dir.join("front.csv"))
            .unwrap()
            .starts_with("t_s,front_m,column_height_m\n")
    );
}

/// Largest |total(t) - total(0)| over the run and the final row, of an energy table.
fn energy_drift(rows: &[[f64; 7]]) -> f64 {
    rows.iter()
        .map(|r| (r[6] - rows[0][6]).abs())
        .fold(0.0, f64::max)
}

/// A 1 m x 0.5 m still-water tank at dp = 0.05 m whose left wall is a piston pushed in by
/// `d(t) = A (1 - cos(2 pi t / T))/2` (A = 0.05 m, T = 0.5 s: in and back out, at rest at
/// both ends), run for one period at CFL number `cfl`. Returns the energy table.
fn piston_tank(cfl: &str) -> Vec<[f64; 7]> {
    piston_tank_with(cfl, &[])
}

fn piston_tank_with(cfl: &str, extra: &[(&str, &str)]) -> Vec<[f64; 7]> {
    use surfbreak::sph::Translation;
    let mut keys = vec![
        ("dp_m", "0.05"),
        ("t_end_s", "0.5"),
        ("output_every_s", "0.01"),
        ("alpha", "0.05"),
        ("cfl", cfl),
    ];
    keys.extend_from_slice(extra);
    let mut c = case("hydrostatic", &keys);
    let w = &mut c.world;
    for i in 0..w.bound.len() {
        // the left wall's particles (behind x = 0, above the bed) move; the bed stays
        if w.bound.x[i] < 0.0 && w.bound.z[i] > 0.0 {
            w.bound.group[i] = 1;
        }
    }
    let (a, om) = (0.05, 2.0 * std::f64::consts::PI / 0.5);
    w.motions = vec![Box::new(Translation::new(
        move |t| [0.5 * a * (1.0 - (om * t).cos()), 0.0],
        move |t| [0.5 * a * om * (om * t).sin(), 0.0],
    ))];
    let s = run(&mut c, &RunOptions::default(), None).expect("piston tank runs");
    s.state.energy
}

#[test]
fn issue_5_energy_closes_with_a_moving_wall() {
    // The piston does work on the water (W, recovered from the table as the five energy
    // columns minus the total); the total, which counts W, must be conserved up to the
    // symplectic scheme's second-order time error: halving the step must cut the drift
    // by about 4 (we ask for 2.5). A missing term (the wall work, a viscous loss) would not
    // shrink with the step. The drift must also be small against the work done.
    let rows = piston_tank("0.2");
    let work: f64 = rows
        .iter()
        .map(|r| (r[1] + r[2] + r[3] + r[4] + r[5] - r[6]).abs())
        .fold(0.0, f64::max);
    let d1 = energy_drift(&rows);
    let d2 = energy_drift(&piston_tank("0.1"));
    eprintln!(
        "piston tank: max wall work {work:.4e} J/m, total drift {d1:.3e} (cfl 0.2), {d2:.3e} (cfl 0.1) J/m"
    );
    assert!(work > 1.0, "the piston must do work: {work}");
    assert!(d1 < 1e-3 * work, "drift {d1} vs work {work}");
    assert!(d2 < d1 / 2.5, "drift does not converge: {d1} -> {d2}");
}

#[test]
fn particle_shifting_keeps_the_energy_balance_closed() {
    // The same piston tank with particle shifting (the wave cases' A = 2): the shifts move
    // particles without a force, and their gravitational energy is booked with the
    // dissipated energy, so the total must stay conserved to the time-stepping error as
    // without shifting (drift < 1e-3 of the work, converging with the step). Without that
    // booking the drift would not shrink with the step.
    let rows = piston_tank_with("0.2", &[("shifting", "2")]);
    let work: f64 = rows
        .iter()
        .map(|r| (r[1] + r[2] + r[3] + r[4] + r[5] - r[6]).abs())
        .fold(0.0, f64::max);
    let d1 = energy_drift(&rows);
    let d2 = energy_drift(&piston_tank_with("0.1", &[("shifting", "2")]));
    eprintln!(
        "piston tank with shifting: work {work:.4e}, drift {d1:.3e} (cfl 0.2), {d2:.3e} (0.1)"
    );
    assert!(work > 1.0, "the piston must do work: {work}");
    assert!(d1 < 1e-3 * work, "drift {d1} vs work {work}");
    assert!(d2 < d1 / 2.5, "drift does not converge: {d1} -> {d2}");
}

/// A 20 x 20 particle dam break with laminar + SPS viscosity to T = t sqrt(g/a) = 1.5 at CFL
/// number `cfl`: (energy table, energy dissipated by the end).
fn sps_dambreak(cfl: &str) -> (Vec<[f64; 7]>, f64) {
    let a = 0.05715f64;
    let t_end = 1.5 * (a / 9.81).sqrt();
    let mut c = case(
        "dambreak",
        &[
            ("dp_m", &format!("{}", a / 20.0)),
            ("t_end_s", &format!("{t_end}")),
            ("output_every_s", "0.002"),
            ("viscosity", "laminar-sps"),
            ("cfl", cfl),
        ],
    );
    let s = run(&mut c, &RunOptions::default(), None).expect("dam break runs");
    let diss = c.world.dissipated_j;
    (s.state.energy, diss)
}

#[test]
fn issue_5_energy_closes_with_sps_viscosity() {
    // Laminar + SPS viscosity (and Fourtakas diffusion) in a collapsing column: the SPS
    // stresses' work is part of dissipated_j; the total must then be conserved up to the
    // symplectic scheme's second-order time error (halving the step cuts the drift by about
    // 4; we ask for 2.5) and stay small against the energy dissipated. Leaving the SPS work
    // out of the budget would leave a drift of the size of that work at any step.
    let (rows, diss) = sps_dambreak("0.2");
    let d1 = energy_drift(&rows);
    let (rows2, _) = sps_dambreak("0.1");
    let d2 = energy_drift(&rows2);
    let ke_max = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    eprintln!(
        "SPS dam break: dissipated {diss:.4e} J/m, max kinetic {ke_max:.4e} J/m, drift {d1:.3e} (cfl 0.2), {d2:.3e} (cfl 0.1)"
    );
    assert!(diss > 0.0);
    assert!(d1 < 0.02 * diss, "drift {d1} vs dissipated {diss}");
    assert!(d2 < d1 / 2.5, "drift does not converge: {d1} -> {d2}");
}
