//! Issue 6: cnoidal trains in the study's tank (`cnoidal-tank`) and the piston wavemaker.
//! The fast tests run coarse; the verification runs of the issue (celerity within 2 % of the
//! stream-function celerity, interior crest heights within 5 % over 5 periods, H/h = 0.2 and
//! 0.4) are `#[ignore]` (`cargo test --release --test integration sph_waves -- --ignored`).

use surfbreak::sph::cases::cnoidal_tank::{CnoidalProbe, reference_wave};
use surfbreak::sph::cases::crest::volume_profile;
use surfbreak::sph::{Case, RunOptions, build_case, run};
use surfbreak::waves::{SolitaryOrder, SolitaryWave, WaveKinematics};

fn sets(kv: &[(&str, &str)]) -> Vec<(String, String)> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn case(kv: &[(&str, &str)]) -> Case {
    build_case("cnoidal-tank", &sets(kv)).expect("cnoidal-tank builds")
}

fn scalar(s: &serde_json::Map<String, serde_json::Value>, k: &str) -> f64 {
    s[k].as_f64().unwrap_or_else(|| panic!("{k} = {:?}", s[k]))
}

#[test]
fn issue_6_piston_moves_the_wall_rigidly_with_gorings_velocity() {
    // still water and the ramped piston (generation = piston), coarse: after 0.4 s every
    // paddle particle stands at its start plus the trajectory's displacement, moves with its
    // velocity, and that velocity is the ramp times c eta/(h + eta) of the stream-function
    // wave at the paddle (Goring 1978, BRIEF section 6)
    let mut c = case(&[
        ("generation", "piston"),
        ("alpha", "0.4"),
        ("dp_m", "0.03"),
        ("t_end_s", "0.4"),
        ("threads", "1"),
    ]);
    let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
    run(&mut c, &RunOptions::default(), None).expect("runs");
    let w = &c.world;
    let t = w.t_s;
    let b = &w.bound;
    let mut n = 0;
    let m = &w.motions[0];
    for i in 0..b.len() {
        if b.group[i] != 1 {
            continue;
        }
        n += 1;
        let p = m.position([b.x_ref[i], b.z_ref[i]], t);
        assert!((b.x[i] - p[0]).abs() < 1e-12 && (b.z[i] - b.z_ref[i]).abs() < 1e-12);
        assert!(
            b.x_ref[i] < 0.0,
            "the wall is behind the fluid's start x = 0"
        );
    }
    assert!(n > 0);
    let v = m.velocity([0.0, 0.0], t)[0];
    let x = m.position([0.0, 0.0], t)[0];
    let ramp = surfbreak::sph::cases::wavemaker::ramp(t, 2.0 * wave.period_s);
    let ue = ramp * wave.depth_averaged_velocity(x, t);
    // Hermite interpolation between samples T/400 apart: error ~ (dt)^3 u''' ~ 1e-7 m/s
    assert!((v - ue).abs() < 1e-6, "paddle speed {v} vs {ue}");
    // the fluid is never behind the paddle face
    let face = x;
    let behind = w
        .fluid
        .x
        .iter()
        .filter(|&&xf| xf < face - 0.5 * 0.03)
        .count();
    assert_eq!(behind, 0, "{behind} fluid particles behind the paddle");
}

#[test]
fn issue_6_cnoidal_tank_rejects_bad_keys() {
    let e = build_case("cnoidal-tank", &sets(&[("generation", "flap")])).unwrap_err();
    assert!(e.to_string().contains("generation"), "{e}");
    // 6 m with 1.5 wavelengths of damping leaves an interior [2, 2] m: too short
    let e = build_case("cnoidal-tank", &sets(&[("tank_length_m", "6")])).unwrap_err();
    assert!(e.to_string().contains("tank_length_m"), "{e}");
    assert!(build_case("cnoidal-tank", &sets(&[("alpha", "-1")])).is_err());
}

#[test]
fn issue_6_cnoidal_tank_tapers_the_initial_train_to_still_water_over_the_damping_zone() {
    // With `far_end = damping`, the default `initial_taper = damping`: outside the damping zone (x <= 11 m in the
    // default 14 m tank with 1.5 wavelengths of damping) every particle moves with the stream
    // function's velocity at its place, as without the taper; inside it with the velocity of
    // the stream function psi times the half cosine weight f = 0.5 (1 + cos(pi s)),
    // s = (x - 11) / 3: (f u, f w - f' psi), psi integrated here independently; the flow so
    // has no divergence, and the SPH density rate in the zone stays at the lattice's own
    // level (a taper of u and w alone gave a median |drho/dt| of 66 kg/m^3/s at 20 per depth,
    // 85 times the untapered train's 0.78); at the end wall the water is still and level and
    // its density the still tank's. (Without the taper the
    // damping zone stops the train it holds at t = 0 and sends a disturbance back along the
    // tank: session 23's x-t diagram of the surface at 40 per depth.) The columns are
    // stretched to span the tank, so the lattice outside the zone moves by a fraction of a
    // spacing with the zone's volume: it is compared by count only.
    let dp = 0.03;
    let kv = |taper: &str| {
        case(&[
            ("alpha", "0.4"),
            ("dp_m", "0.03"),
            ("far_end", "damping"),
            ("initial_taper", taper),
            ("threads", "1"),
        ])
    };
    let (on, off) = (kv("damping"), kv("none"));
    let default = case(&[
        ("alpha", "0.4"),
        ("dp_m", "0.03"),
        ("far_end", "damping"),
        ("threads", "1"),
    ]);
    assert_eq!(
        default.world.fluid.x, on.world.fluid.x,
        "damping is the default with a damping far end"
    );
    // the default far end (`train`) keeps the train up to the wall: untapered
    let window = case(&[("alpha", "0.4"), ("dp_m", "0.03"), ("threads", "1")]);
    assert_eq!(window.world.fluid.x, off.world.fluid.x);
    assert_eq!(window.world.fluid.u, off.world.fluid.u);
    for (kv, key) in [
        (
            [("far_end", "train"), ("initial_taper", "damping")],
            "initial_taper",
        ),
        ([("far_end", "train"), ("generation", "piston")], "far_end"),
        ([("far_end", "sponge"), ("alpha", "0.4")], "far_end"),
    ] {
        let e = build_case("cnoidal-tank", &sets(&kv)).unwrap_err();
        assert!(e.to_string().contains(key), "{e}");
    }
    let (a, b) = (&on.world.fluid, &off.world.fluid);
    let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
    let (x_damp, length) = (11.0, 14.0);
    let before =
        |f: &surfbreak::sph::ParticleSet| (0..f.len()).filter(|&i| f.x[i] < x_damp - dp).count();
    assert!(before(a) > 3000);
    assert!(
        before(a).abs_diff(before(b)) <= 10,
        "{} particles before the zone with the taper, {} without",
        before(a),
        before(b)
    );
    // without the taper the zone moves with the train
    let zone_speed = |f: &surfbreak::sph::ParticleSet| {
        (0..f.len())
            .filter(|&i| f.x[i] > length - 0.5)
            .map(|i| f.u[i].abs())
            .fold(0.0, f64::max)
    };
    assert!(zone_speed(b) > 0.2, "untapered end speed {}", zone_speed(b));
    // over the last 0.5 m the weight is at most 0.067 and the train's largest speed is
    // 0.50 m/s (measured 0.0069 and 0.496 m/s)
    assert!(zone_speed(a) < 0.034, "tapered end speed {}", zone_speed(a));
    let (mut n_zone, mut top_end) = (0, f64::NEG_INFINITY);
    for i in 0..a.len() {
        let s = ((a.x[i] - x_damp) / (length - x_damp)).clamp(0.0, 1.0);
        let f = 0.5 * (1.0 + (std::f64::consts::PI * s).cos());
        let slope =
            -0.5 * std::f64::consts::PI / (length - x_damp) * (std::f64::consts::PI * s).sin();
        n_zone += usize::from(s > 0.0);
        let (u, w) = wave.velocity(a.x[i], a.z[i] - 0.3, 0.0);
        // psi = int_bed^z u dz' by Simpson's rule on 400 intervals
        let psi = if s > 0.0 {
            let (z0, z1, n) = (-0.3, a.z[i] - 0.3, 400);
            let hz = (z1 - z0) / n as f64;
            (0..=n)
                .map(|j| {
                    let c = if j == 0 || j == n {
                        1.0
                    } else if j % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    c * wave.velocity(a.x[i], z0 + j as f64 * hz, 0.0).0
                })
                .sum::<f64>()
                * hz
                / 3.0
        } else {
            0.0
        };
        assert!(
            (a.u[i] - f * u).abs() < 1e-12 && (a.w[i] - (f * w - slope * psi)).abs() < 1e-9,
            "particle at ({}, {}): u {} w {} against {f} x ({u}, {w}) and psi {psi}",
            a.x[i],
            a.z[i],
            a.u[i],
            a.w[i],
        );
        if a.x[i] > length - dp {
            top_end = top_end.max(a.z[i]);
        }
    }
    assert!(n_zone > 500, "{n_zone} particles in the zone");
    // `initial_taper = steady`: the amplitude a linear wave keeps in the zone, exp(-I s^3)
    // rescaled to 0 at the wall, I = r0 l_z / (6 c_g) with r0 = 5 omega, l_z = 3 m and the
    // linear group velocity at k h = 0.6 pi (I = 9.9: the weight is 0.29 halfway, against the
    // cosine's 0.5)
    let steady = kv("steady");
    let st = &steady.world.fluid;
    let kh = 2.0 * std::f64::consts::PI / 2.0 * 0.3;
    let c_g = 0.5 * wave.celerity_m_s * (1.0 + 2.0 * kh / (2.0 * kh).sinh());
    let big_i = 5.0 * 2.0 * std::f64::consts::PI / wave.period_s * 3.0 / (6.0 * c_g);
    assert!((big_i - 9.9).abs() < 0.05, "I = {big_i}");
    let mut n_steady = 0;
    for i in 0..st.len() {
        let s = ((st.x[i] - x_damp) / (length - x_damp)).clamp(0.0, 1.0);
        let f = ((-big_i * s.powi(3)).exp() - (-big_i).exp()) / (1.0 - (-big_i).exp());
        let u = wave.velocity(st.x[i], st.z[i] - 0.3, 0.0).0;
        assert!(
            (st.u[i] - f * u).abs() < 1e-12,
            "steady taper at ({}, {}): u {} against {f} x {u}",
            st.x[i],
            st.z[i],
            st.u[i]
        );
        n_steady += usize::from(s > 0.4 && s < 0.6);
    }
    assert!(n_steady > 100);
    // the SPH density rate: median |drho/dt| at mid-depth in the zone against the interior's
    let mut fresh = kv("damping");
    fresh.world.eval();
    let f = &fresh.world.fluid;
    let median = |lo: f64, hi: f64| {
        let mut v: Vec<f64> = (0..f.len())
            .filter(|&i| f.x[i] > lo && f.x[i] < hi && f.z[i] > 0.05 && f.z[i] < 0.2)
            .map(|i| f.drho[i].abs())
            .collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (zone, inner) = (median(11.3, 13.7), median(5.0, 9.0));
    // measured 0.27 against 0.94 kg/m^3/s
    eprintln!("median |drho/dt|: zone {zone}, interior {inner} kg/m^3/s");
    assert!(
        zone < inner,
        "zone {zone} against the interior's {inner} kg/m^3/s"
    );
    // the last column's top particle stands half a spacing under the still level (+- the
    // weight's residual 0.5 (1 + cos(pi (1 - dp/2/3))) H < 1e-4 m)
    assert!(
        (top_end - (0.3 - 0.5 * dp)).abs() < 0.1 * dp,
        "top particle at the end wall {top_end}"
    );
    // ... and its densities are the still tank's (generation = piston: hydrostatic), to the
    // weight's residual (~1e-7 of rho0)
    let still = case(&[
        ("alpha", "0.4"),
        ("dp_m", "0.03"),
        ("generation", "piston"),
        ("threads", "1"),
    ]);
    let last = |f: &surfbreak::sph::ParticleSet| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = (0..f.len())
            .filter(|&i| f.x[i] > length - dp)
            .map(|i| (f.z[i], f.rho[i]))
            .collect();
        v.sort_by(|p, q| p.0.total_cmp(&q.0));
        v
    };
    let (la, ls) = (last(a), last(&still.world.fluid));
    assert_eq!(la.len(), ls.len());
    assert!(la.len() >= 9);
    for (p, q) in la.iter().zip(&ls) {
        assert!(
            (p.0 - q.0).abs() < 1e-4 && (p.1 / q.1 - 1.0).abs() < 1e-6,
            "end column z {} rho {} against the still tank's z {} rho {}",
            p.0,
            p.1,
            q.0,
            q.1
        );
    }
    let e = build_case("cnoidal-tank", &sets(&[("initial_taper", "yes")])).unwrap_err();
    assert!(e.to_string().contains("initial_taper"), "{e}");
}

#[test]
fn issue_6_relaxation_zone_relaxes_velocities_to_the_stream_function() {
    // The default zone of the initial train: [0, 2] m, rate 5 omega at the paddle falling as
    // the square of the distance to the zone's end. From rest, one relaxation over dt gives
    // every particle in the zone v = v_target (1 - exp(-r s^2 dt)) with v_target the stream
    // function's velocity at the particle at the step's end (at the surface above it), leaves
    // the rest at rest, and books the kinetic energy given as work done on the fluid.
    let mut c = case(&[
        ("alpha", "0.4"),
        ("dp_m", "0.03"),
        ("far_end", "damping"),
        ("threads", "1"),
    ]);
    let w = &mut c.world;
    assert_eq!(w.relaxation.len(), 1);
    let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
    let rate = 5.0 * 2.0 * std::f64::consts::PI / wave.period_s;
    for v in w.fluid.u.iter_mut().chain(w.fluid.w.iter_mut()) {
        *v = 0.0;
    }
    let (t, dt) = (0.3, 2e-3);
    let work0 = w.wall_work_j;
    let given = w.apply_relaxation(t, dt);
    let f = &w.fluid;
    let m = w.consts.mass;
    let (mut n, mut ke) = (0, 0.0);
    for i in 0..f.len() {
        let s = ((2.0 - f.x[i]) / 2.0).clamp(0.0, 1.0);
        let a = 1.0 - (-rate * s * s * dt).exp();
        let zw = (f.z[i] - 0.3).min(wave.eta(f.x[i], t));
        let (u, v) = wave.velocity(f.x[i], zw, t);
        assert!(
            (f.u[i] - a * u).abs() < 1e-12 && (f.w[i] - a * v).abs() < 1e-12,
            "particle at ({}, {}): ({}, {}) against {a} x ({u}, {v})",
            f.x[i],
            f.z[i],
            f.u[i],
            f.w[i]
        );
        n += usize::from(s > 0.0);
        ke += 0.5 * m * (f.u[i] * f.u[i] + f.w[i] * f.w[i]);
    }
    assert!(n > 500, "{n} particles in the zone");
    assert!(
        ke > 0.0 && (given - ke).abs() < 1e-12 * ke,
        "{given} vs {ke}"
    );
    assert!((w.wall_work_j - work0 - given).abs() < 1e-12 * ke);
    let e = build_case("cnoidal-tank", &sets(&[("relaxation_wavelengths", "-1")])).unwrap_err();
    assert!(e.to_string().contains("relaxation_wavelengths"), "{e}");
    // the bare wavemaker has none unless asked
    let p = case(&[("generation", "piston"), ("dp_m", "0.03")]);
    assert!(p.world.relaxation.is_empty());
}

/// Build and run the tank with these keys.
fn run_case(kv: &[(&str, &str)]) -> (Case, surfbreak::sph::run::RunSummary) {
    let mut c = case(kv);
    let s = run(&mut c, &RunOptions::default(), None).expect("runs");
    (c, s)
}

fn cnoidal_probe(c: &Case) -> &CnoidalProbe {
    c.probe
        .as_any()
        .downcast_ref::<CnoidalProbe>()
        .expect("a cnoidal probe")
}

/// Mean heights (m) of the used samples of the crests that stood in the tank at t = 0 and of
/// those the wavemaker made.
fn initial_and_made_heights(kv: &[(&str, &str)]) -> (f64, f64) {
    let (c, s) = run_case(kv);
    let p = cnoidal_probe(&c);
    let summary = p.summary(&s.state.probe);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for tr in summary.tracks.iter().filter(|t| t.is_used()) {
        let v = if tr.samples[0].0 == 0.0 {
            &mut a
        } else {
            &mut b
        };
        v.extend(tr.used.iter().map(|&i| tr.samples[i].2));
    }
    assert!(
        a.len() > 20 && b.len() > 20,
        "{} and {} samples",
        a.len(),
        b.len()
    );
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    eprintln!(
        "cnoidal-tank {kv:?}: initial crests {:.5} m ({} samples), made {:.5} m ({} samples), theory {:.5} m",
        mean(&a),
        a.len(),
        mean(&b),
        b.len(),
        p.crest_theory_m
    );
    (mean(&a), mean(&b))
}

/// Surfaces (`crest::volume_profile`, m) over x in [x0, x1] of the tank of `kv` at `times_s`.
fn surfaces_at(kv: &[(&str, &str)], x0: f64, x1: f64, times_s: &[f64]) -> Vec<Vec<f64>> {
    let mut c = case(kv);
    let dp = c.world.params.dp_m;
    times_s
        .iter()
        .map(|&t| {
            while c.world.t_s < t {
                c.world.step().expect("steps");
            }
            volume_profile(&c.world, x0, x1, dp, 0.0, None)
                .iter()
                .map(|p| p.1)
                .collect()
        })
        .collect()
}

/// RMS difference (m) between two sets of surfaces.
fn rms_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let (mut ss, mut n) = (0.0, 0usize);
    for (p, q) in a.iter().zip(b) {
        assert_eq!(p.len(), q.len());
        ss += p.iter().zip(q).map(|(u, v)| (u - v).powi(2)).sum::<f64>();
        n += p.len();
    }
    (ss / n as f64).sqrt()
}

#[test]
fn issue_6_far_end_train_sends_nothing_back_up_the_tank() {
    // Absorbing the train at the far end is not neutral: the damping zone, however long or
    // gentle, sends a disturbance back up the tank at about the group velocity (session 24:
    // at 20 per depth, RMS 1 mm over x 6-10.5 m by 3.3 s, the same for a zone 3 wavelengths
    // long at half the rate, and for the steady-decay taper; untapered 1.4 mm, a long wave).
    // `far_end = train` (the default) closes the tank with a wall that moves with the
    // train's depth-averaged flow behind a zone that relaxes to the train: the tank is then
    // a window on an endless train and its far end sends little back (at 20 per depth 0.18
    // mm). H/h = 0.4 at 8 per depth in a 10 m tank with one wavelength at the far end (zone
    // from 8 m): the surface over x 4-8.5 m at 1.5, 2, ... 3.5 s against that of a 16 m tank
    // (the same lattice up to 10 m; what its far end sends reaches x 8.5 m after 5 s). At
    // this resolution the SPH wave itself decays by 10-30 % (`issue_6_cnoidal_train_coarse`),
    // which the far zone corrects and so partly reflects: measured 0.71 mm with `train`, 2.34
    // mm with `damping` (session 24); 0.72 and 2.52 mm under the inviscid default (session
    // 28); the bounds, half the damping's and 1.2 % of H, leave twice that.
    let times = [1.5, 2.0, 2.5, 3.0, 3.5];
    let kv = |end: &'static str, len: &'static str| {
        [
            ("alpha", "0.4"),
            ("dp_m", "0.0375"),
            ("damping_wavelengths", "1"),
            ("far_end", end),
            ("tank_length_m", len),
            ("threads", "1"),
        ]
    };
    let reference = surfaces_at(&kv("train", "16"), 4.0, 8.5, &times);
    let train = rms_difference(
        &surfaces_at(&kv("train", "10"), 4.0, 8.5, &times),
        &reference,
    );
    let damping = rms_difference(
        &surfaces_at(&kv("damping", "10"), 4.0, 8.5, &times),
        &reference,
    );
    eprintln!(
        "far end: RMS surface difference from a 16 m tank {train:.5} m with far_end = train, {damping:.5} m with damping (H 0.12 m)"
    );
    assert!(
        train < 0.5 * damping,
        "train {train} m, damping {damping} m"
    );
    assert!(train < 0.012 * 0.12, "train {train} m");
}

#[test]
fn issue_6_relaxation_zone_makes_the_crests_the_piston_makes_too_low() {
    // Goring's piston moves the whole depth at the train's depth-averaged speed; at the
    // study's k h = 0.94 the train it makes has free waves besides the target and its crests
    // come out low (8-9 % at 40 per depth, session 22). A relaxation zone over the first
    // wavelength (`relaxation_wavelengths = 1`) gives the flow the stream function's vertical
    // structure: the crests made during the run are then as high as those that stood in the
    // tank at t = 0 (same places, same windows, same numerical decay), which they are not
    // without it. H/h = 0.4 at 8 per depth in a 10 m tank, three periods of analysis
    // (session 23: made over initial 1.012 with the zone, 0.877 without; session 28, the
    // inviscid default: 1.012 and 0.893; the band of 4 %
    // allows for the samples' jitter at this resolution, a third of the piston's deficit).
    let kv = |n: &'static str| {
        [
            ("generation", "initial"),
            ("alpha", "0.4"),
            ("dp_m", "0.0375"),
            ("tank_length_m", "10"),
            ("damping_wavelengths", "1"),
            ("periods", "3"),
            ("far_end", "damping"),
            ("relaxation_wavelengths", n),
            ("threads", "1"),
        ]
    };
    let (a1, b1) = initial_and_made_heights(&kv("1"));
    let (a0, b0) = initial_and_made_heights(&kv("0"));
    assert!(
        (b1 / a1 - 1.0).abs() < 0.04,
        "with the zone: made {b1} against {a1}"
    );
    assert!(b0 / a0 < 0.92, "piston alone: made {b0} against {a0}");
}

/// Run the case and return its scalars (and print the numbers a report needs).
fn train(kv: &[(&str, &str)]) -> serde_json::Map<String, serde_json::Value> {
    let (c, s) = run_case(kv);
    let p = cnoidal_probe(&c);
    eprintln!(
        "cnoidal-tank {kv:?}: {} fluid particles, c = {:?} vs {:.4} m/s (error {:?}), height ratio [{:?}, {:?}], {} of {} crests used, crest {:?} m vs theory {:.4} m",
        s.particles,
        s.scalars["celerity_m_s"],
        p.celerity_theory_m_s,
        s.scalars["celerity_error"],
        s.scalars["crest_height_ratio_min"],
        s.scalars["crest_height_ratio_max"],
        s.scalars["crests_used"],
        s.scalars["crests_tracked"],
        s.scalars["crest_height_mean_m"],
        p.crest_theory_m
    );
    eprintln!(
        "  harmonics over {:?}: amplitude / theory {:?}, relative phase (deg) {:?}",
        s.scalars["harmonics_window_m"],
        s.scalars["harmonic_amplitude_ratio"],
        s.scalars["harmonic_phase_deg"]
    );
    s.scalars
}

#[test]
fn issue_6_cnoidal_train_coarse() {
    // H/h = 0.4 at 8 particles per depth (H = 3.2 dp) in a 10 m tank with one wavelength at
    // the far end (interior [2, 7] m), 1.5 periods after the first: every crest is followed, the
    // two initial crests that cross the interior for a period are used, and the train travels
    // at the stream-function celerity within a coarse band. Band: the solver's waves are off
    // by 3-5 % at 15 particles per depth (the coordinator's seiche: period -3 % at 25 layers);
    // this run measured -1.8 % (2026-12-14), 5 % keeps the coordinator's bound. At this
    // resolution every crest's height changes by 10-30 % (measured [0.72, 1.11] of the start
    // with the top-particle surface; [0.770, 1.021] with the volume surface of
    // `crest::volume_profile`, 2026-12-14), so the heights are only checked to stay within
    // [0.6, 1.2]: the 5 % of the issue is for the verification runs (not met yet, see the
    // issue-6 note). Session 23, the renormalised default: untapered and without the
    // relaxation zone -0.01 %, [0.864, 1.031]; with the taper of the initial train over the
    // damping zone -0.23 %, [0.916, 1.042]; with the taper and the relaxation zone -0.06 %,
    // [0.904, 1.031]; with the taper applied to the stream function (divergence-free) and
    // the zone, -0.08 %, [0.898, 1.032]; session 24, with the default far end `train` (the
    // wall moves with the train behind a zone that relaxes to it; no taper): -0.17 %, [0.932,
    // 1.029]; session 28, inviscid (the case's default since): +0.006 %, [0.960, 1.043].
    let s = train(&[
        ("alpha", "0.4"),
        ("dp_m", "0.0375"),
        ("tank_length_m", "10"),
        ("damping_wavelengths", "1"),
        ("periods", "1.5"),
        ("threads", "1"),
    ]);
    assert!(scalar(&s, "crests_used") >= 2.0);
    assert!(scalar(&s, "crests_tracked") >= scalar(&s, "crests_used") + 3.0);
    let e = scalar(&s, "celerity_error");
    assert!(e.abs() < 0.05, "celerity error {e}");
    let (lo, hi) = (
        scalar(&s, "crest_height_ratio_min"),
        scalar(&s, "crest_height_ratio_max"),
    );
    assert!(lo > 0.6 && hi < 1.2, "height ratio [{lo}, {hi}]");
    // the harmonics over the interior's 2 whole wavelengths, [2, 6] m: the first within the
    // heights' coarse band, every range ordered
    assert_eq!(s["harmonics_window_m"], serde_json::json!([2.0, 6.0]));
    let amp = s["harmonic_amplitude_ratio"].as_array().expect("4 ranges");
    let phase = s["harmonic_phase_deg"].as_array().expect("3 ranges");
    assert_eq!((amp.len(), phase.len()), (4, 3));
    for r in amp.iter().chain(phase) {
        let (a, b) = (r[0].as_f64().unwrap(), r[1].as_f64().unwrap());
        assert!(a.is_finite() && a <= b, "{r}");
    }
    let a1 = (amp[0][0].as_f64().unwrap(), amp[0][1].as_f64().unwrap());
    assert!(a1.0 > 0.6 && a1.1 < 1.2, "first harmonic / theory {a1:?}");
}

#[test]
fn issue_6_solitary_tank_piston_generation_builds_a_still_tank_and_a_paddle() {
    let c = build_case(
        "solitary-tank",
        &sets(&[("generation", "piston"), ("dp_m", "0.03")]),
    )
    .expect("builds");
    let w = &c.world;
    assert_eq!(w.motions.len(), 1);
    assert!(w.fluid.u.iter().chain(&w.fluid.w).all(|v| *v == 0.0));
    let b = &w.bound;
    for i in 0..b.len() {
        // the only boundary above the bed behind x = 0 is the paddle
        if b.x[i] < 0.0 && b.z[i] > 0.0 {
            assert_eq!(b.group[i], 1);
        }
    }
    // Goring's paddle ends displaced by the wave's volume over the depth: with phi = X - c t,
    // dX = c eta/(h + eta) dt and dt = -(h + eta)/(c h) dphi, so X_end = int eta dx / h
    // exactly (sqrt(16 H h / 3) for the first-order sech^2 wave, BRIEF section 6); the case's
    // third-order wave (H = 0.06 m, h = 0.3 m) is integrated here by the midpoint rule on
    // 1 mm over +-20 m (error far below 1e-6), less the 1e-3 tail ahead of the paddle's start
    let m = &w.motions[0];
    let end = m.position([0.0, 0.0], w.params.t_end_s)[0];
    let wave = SolitaryWave::new(0.06, 0.3, SolitaryOrder::Third).unwrap();
    let vol: f64 = (0..40_000)
        .map(|i| wave.eta(-20.0 + (i as f64 + 0.5) * 1e-3, 0.0) * 1e-3)
        .sum();
    let first = (16.0f64 * 0.06 * 0.3 / 3.0).sqrt();
    eprintln!(
        "solitary paddle stroke {end:.5} m; volume / h {:.5} m; first order {first:.5} m",
        vol / 0.3
    );
    assert!(
        (end / (vol / 0.3) - 1.0).abs() < 3e-3,
        "stroke {end} vs {}",
        vol / 0.3
    );
    assert!(build_case("solitary-tank", &sets(&[("generation", "x")])).is_err());
}

#[test]
fn issue_6_cnoidal_tank_measures_the_surface_harmonics_of_its_train() {
    // The initial train is the stream function's: over the interior's 4 wavelengths the
    // surface's harmonics (the volume profile on dp columns, its Gaussian undone) are the
    // theory's, bound to the first (relative phases 0), at t = 0. For the
    // channel the same over its period.
    for (name, kv) in [
        ("cnoidal-tank", vec![("alpha", "0.4")]),
        ("cnoidal-channel", vec![("alpha", "0.4")]),
    ] {
        let c = build_case(name, &sets(&kv)).expect("builds");
        let p: &CnoidalProbe = c.probe.as_any().downcast_ref().expect("cnoidal probe");
        let win = p.harmonics_window_m().expect("a window");
        let hm = p.harmonics(&c.world).expect("harmonics");
        eprintln!(
            "{name}: window {win:?}, theory {:?}, measured {hm:?}",
            p.harmonics_theory_m
        );
        // row of the probe: the harmonics follow the crests
        let row = c.observe().expect("a row");
        assert_eq!(&row[row.len() - 8..], &hm[..]);
        // the lattice places the surface particles on the theory's surface; what is left is
        // the columns' sampling of it (measured: amplitudes within 0.09-0.23 %, 0.05 %,
        // 0.06-0.5 % and 0.2-1.2 % for n = 1..4, phases within 0.05 degrees)
        for n in 0..4 {
            let q = hm[2 * n] / p.harmonics_theory_m[n];
            let tol = if n < 2 { 0.005 } else { 0.02 };
            assert!((q - 1.0).abs() < tol, "{name}: A{} / theory {q}", n + 1);
            assert!(
                hm[2 * n + 1].abs() < 0.1,
                "{name}: phase {} {}",
                n + 1,
                hm[2 * n + 1]
            );
        }
    }
}

/// The issue's verification: celerity within 2 % of the stream-function celerity and interior
/// crest heights within 5 % of their start over 5 periods, in the study's tank under the
/// case's defaults (inviscid since session 28) at 30 per depth, with the channel check's
/// lattice: h = 2.5 dp, packed for 1,000 passes against the ghost layer.
fn verify(alpha: &str) {
    let s = train(&[
        ("alpha", alpha),
        ("dp_m", "0.01"),
        ("h_over_dp", "2.5"),
        ("pack", "1000"),
        ("threads", "1"),
    ]);
    assert!(scalar(&s, "crests_used") >= 3.0);
    let e = scalar(&s, "celerity_error");
    assert!(e.abs() < 0.02, "celerity error {e}");
    let (lo, hi) = (
        scalar(&s, "crest_height_ratio_min"),
        scalar(&s, "crest_height_ratio_max"),
    );
    assert!(lo > 0.95 && hi < 1.05, "height ratio [{lo}, {hi}]");
}

/// Session 23 (velocity taper, damping far end; CLI, 1 thread): +0.30 %, samples [0.905,
/// 1.027], per-period means [0.960, 1.0], 6 crests used. Session 24, the default far end
/// `train`: +0.26 %, [0.921, 1.005], [0.967, 1.0], 6 used, 962 s CPU: short on the decay at
/// this resolution. Session 27 at 30 per depth (dp 0.01 m, 42,000 particles, 2,649 s CPU):
/// +0.16 %, [0.945, 1.004], [0.972, 1.0], 6 used: still 0.5 % short, on crests tracked for 4
/// periods (about 1 % of height lost per second of travel). Session 28: that loss was the
/// artificial viscosity (alpha 0.01, the wave cases' default then); inviscid at 20 per depth
/// (h = 2 dp, no packing) [0.948, 1.015], per-period means 0.985, 898 s CPU; as this test
/// (inviscid, 30 per depth, h = 2.5 dp, packed; CLI, 1 thread, the other core busy): celerity
/// -0.08 %, samples [0.982, 1.013], per-period means [0.995, 1.0], 6 crests used, 3,018 s
/// CPU (each used crest's record: a trend of -0.14 to -0.23 % per second and a modulation of
/// 0.4-0.75 % with the wave's period).
#[test]
#[ignore = "slow: 42,000 particles for 7.7 s of waves (about 50 minutes of one core)"]
fn issue_6_cnoidal_train_alpha_0_2() {
    verify("0.2");
}

/// Session 22 (CLI, the renormalised default): 20 per depth as this test, celerity -0.08 %,
/// samples [0.873, 1.041] (short); 40 per depth (dp 0.0075 m, 74,680 particles, 5,546 s CPU),
/// -0.01 %, [0.895, 1.027], per-period means [0.951, 1.0]: the crests hardly decay there but
/// each dips once as a disturbance from the far end passes it (docs/verification.md).
/// Session 23, with the initial train's velocity tapered over the damping zone (the first
/// version of the taper; the default now tapers its stream function) and the relaxation zone
/// at the paddle, 20 per depth as this test: +0.22 %, samples
/// [0.852, 1.033], per-period means [0.950, 1.0], 8 crests used (the crests the paddle makes
/// now start as high as the initial ones, 0.075 m, and decay as they do: short on the
/// resolution, 931 s CPU). Session 24, the default far end `train` (a wall moving with the
/// train behind a zone relaxing to it, no taper; CLI, 1 thread): +0.05 %, [0.862, 1.024],
/// [0.961, 1.0], 8 used, 1,255 s CPU; at 40 per depth (dp 0.0075 m) the interior crests stay
/// in [0.953, 1.009] of their start to 5.95 s of 7.74 (the run did not finish in the session).
/// Session 27, 40 per depth to the end (~9,100 s CPU): +0.05 %, [0.935, 1.009], [0.972, 1.0],
/// 8 used: the crests tracked longest leave the band after 7 s, at the troughs of a 1.3 s
/// modulation on a decay of ~1 % per second. Session 28: the decay was the artificial
/// viscosity (alpha 0.01, the wave cases' default then: a trend of -0.9 to -1.1 %/s at 40 per
/// depth); inviscid at 20 per depth (h = 2 dp, no packing) the trend is -0.15 to -0.4 %/s,
/// per-period means 0.991, but the modulation grows to 3-4 % (samples [0.907, 1.053]; with
/// h = 2.5 dp and packed, [0.944, 1.025], 0.6 % short, 986 s CPU); as this
/// test (inviscid, 30 per depth, h = 2.5 dp, packed; CLI, 1 thread, the other core busy):
/// celerity -0.06 %, samples [0.963, 1.018], per-period means [0.996, 1.0], 7 crests used,
/// 3,431 s CPU (trend -0.08 to -0.19 %/s, modulation 1.4-1.8 % with a period of 1.38-1.43
/// s; docs/verification.md).
#[test]
#[ignore = "slow: 42,000 particles for 7.7 s of waves (about 60 minutes of one core)"]
fn issue_6_cnoidal_train_alpha_0_4() {
    verify("0.4");
}

fn channel(kv: &[(&str, &str)]) -> Case {
    build_case("cnoidal-channel", &sets(kv)).expect("cnoidal-channel builds")
}

/// Rates `(id, ax, az, drho)` of every fluid particle, by id.
fn rates_by_id(w: &mut surfbreak::sph::SphWorld) -> Vec<(u32, f64, f64, f64)> {
    w.eval();
    let f = &w.fluid;
    let mut v: Vec<(u32, f64, f64, f64)> = (0..f.len())
        .map(|i| (f.id[i], f.ax[i], f.az[i], f.drho[i]))
        .collect();
    v.sort_by_key(|r| r.0);
    v
}

#[test]
fn issue_6_periodic_channel_rates_do_not_depend_on_where_the_seam_is() {
    // The channel's physics must not know where its ends are: the same state moved along x
    // by a third of the period (not a multiple of the spacing, so every particle changes cell
    // and the pairs across the seam are different ones) gives every particle the same
    // acceleration and density rate, to round-off (the sums run in a different order:
    // 1e-9 of the largest value is ~1e6 times f64's epsilon over ~50 neighbours).
    let mut c = channel(&[("dp_m", "0.03"), ("threads", "1")]);
    let length = 4.0;
    let a = rates_by_id(&mut c.world);
    let mut w = c.world;
    for s in [&mut w.fluid, &mut w.bound] {
        for x in s.x.iter_mut() {
            *x += length / 3.0;
        }
    }
    let mut w = w.with_periodic_x(0.0, length).expect("still periodic");
    assert!(w.fluid.x.iter().all(|&x| (0.0..length).contains(&x)));
    let b = rates_by_id(&mut w);
    let scale_a = a.iter().map(|r| r.1.hypot(r.2)).fold(0.0, f64::max);
    let scale_d = a.iter().map(|r| r.3.abs()).fold(0.0, f64::max);
    assert!(scale_a > 1.0 && scale_d > 0.0, "{scale_a} {scale_d}");
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.0, q.0);
        assert!(
            (p.1 - q.1).abs() < 1e-9 * scale_a && (p.2 - q.2).abs() < 1e-9 * scale_a,
            "particle {}: a ({}, {}) vs ({}, {})",
            p.0,
            p.1,
            p.2,
            q.1,
            q.2
        );
        assert!((p.3 - q.3).abs() < 1e-9 * scale_d, "particle {}", p.0);
    }
}

fn channel_train(kv: &[(&str, &str)]) -> serde_json::Map<String, serde_json::Value> {
    let mut c = channel(kv);
    let s = run(&mut c, &RunOptions::default(), None).expect("runs");
    eprintln!(
        "cnoidal-channel {kv:?}: {} fluid particles, celerity error {:?}, height ratio [{:?}, {:?}] (per period [{:?}, {:?}]), {} of {} crests used, crest {:?} m vs theory {:?} m",
        s.particles,
        s.scalars["celerity_error"],
        s.scalars["crest_height_ratio_min"],
        s.scalars["crest_height_ratio_max"],
        s.scalars["crest_height_period_ratio_min"],
        s.scalars["crest_height_period_ratio_max"],
        s.scalars["crests_used"],
        s.scalars["crests_tracked"],
        s.scalars["crest_height_mean_m"],
        s.scalars["crest_height_theory_m"],
    );
    s.scalars
}

#[test]
fn issue_6_cnoidal_channel_coarse() {
    // H/h = 0.2, two wavelengths, 7.5 particles per depth (H = 1.5 dp), two periods after the
    // first. Each crest crosses the seam more than once: the two crests must stay two tracks
    // (unwrapped across the ends). Celerity: the issue's 2 % (measured -0.18 %, 2026-12-14).
    // Heights: at H = 1.5 dp the train loses energy to particle noise (about 3 % of the height
    // per period at H/dp 2, see the issue-6 note); measured [0.854, 1.021] of the start
    // (session 28, inviscid, the case's default since: [0.974, 1.033], celerity +0.05 %),
    // bound [0.8, 1.05].
    let s = channel_train(&[("dp_m", "0.04"), ("periods", "2"), ("threads", "1")]);
    assert_eq!(scalar(&s, "crests_tracked"), 2.0);
    assert_eq!(scalar(&s, "crests_used"), 2.0);
    let e = scalar(&s, "celerity_error");
    assert!(e.abs() < 0.02, "celerity error {e}");
    let (lo, hi) = (
        scalar(&s, "crest_height_ratio_min"),
        scalar(&s, "crest_height_ratio_max"),
    );
    assert!(lo > 0.8 && hi < 1.05, "height ratio [{lo}, {hi}]");
}

#[test]
fn issue_6_volume_surface_of_the_initial_channel_is_the_stream_function_surface() {
    // The channel at t = 0 holds the stream-function surface on a surface-following lattice
    // (H/h 0.2, 20 particles per depth). The volume surface is compared with the theory's
    // surface smoothed by the same Gaussian (sigma = 1.5 dp, truncated at 4 sigma; quadrature
    // on the periodic wave), everywhere including across the seam:
    // - its mean must be the water the particles hold, N dp^2 / L, to 1e-7 m (normalisation
    //   and the periodic wrap: no volume lost or counted twice at the ends);
    // - pointwise within 1.5 mm. The fill's columns hold whole particles and are stretched by
    //   one common factor (1 +- dp / (2 L)) to tile the channel, with dz refitted to the depth
    //   at the shifted centres, so a column's area per particle differs from dp^2 by up to
    //   2 dp / L (surface_fill's own test): 0.75 % of the 0.33 m crest depth = 2.5 mm is the
    //   bound's scale; measured below (2026-12-14: 1.2 mm, and 0.5 mm mean deficit: the last
    //   half column that the stretch spreads over the channel).
    // The same with the first crest moved to 0.3 L (`phase`): the whole state moves with it;
    // and on both initial lattices (`still`, the default, and `square`): both hold the same
    // surface (session 6, measured worst: 0.8 mm still, 1.2 mm square).
    for (phase, lattice) in [(0.0, "still"), (0.3, "still"), (0.0, "square")] {
        volume_surface_against_theory(phase, lattice);
    }
    let e = build_case("cnoidal-channel", &sets(&[("phase", "1")])).unwrap_err();
    assert!(e.to_string().contains("phase"), "{e}");
    let e = build_case("cnoidal-channel", &sets(&[("lattice", "hex")])).unwrap_err();
    assert!(e.to_string().contains("lattice"), "{e}");
}

/// Mean nearest-neighbour distance of the fluid particles in each of `bins` equal bins over
/// the periodic channel `[0, length)`, over dp; and the top particle's height per bin, m.
fn lattice_stats(c: &Case, length: f64, bins: usize) -> (Vec<f64>, Vec<f64>) {
    let f = &c.world.fluid;
    let dp = c.world.params.dp_m;
    let n = f.len();
    let (mut sum, mut count, mut top) = (vec![0.0; bins], vec![0usize; bins], vec![f64::MIN; bins]);
    for i in 0..n {
        let mut best = f64::INFINITY;
        for j in 0..n {
            if i != j {
                let dx = (f.x[i] - f.x[j] + 1.5 * length).rem_euclid(length) - 0.5 * length;
                best = best.min(dx.hypot(f.z[i] - f.z[j]));
            }
        }
        let k = ((f.x[i].rem_euclid(length) / length * bins as f64) as usize).min(bins - 1);
        sum[k] += best / dp;
        count[k] += 1;
        top[k] = top[k].max(f.z[i]);
    }
    let mean = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
    (mean, top)
}

/// Mean nearest-neighbour spacing over dp of the fluid particles 0.5-3.5 dp below the top
/// particle of their 0.05 m column, and of those more than 5 dp below it.
fn spacing_by_depth(c: &Case, length: f64) -> (f64, f64) {
    let f = &c.world.fluid;
    let dp = c.world.params.dp_m;
    let n = f.len();
    let nb = (length / 0.05).round() as usize;
    let bin = |x: f64| ((x.rem_euclid(length) / 0.05) as usize).min(nb - 1);
    let mut top = vec![f64::MIN; nb];
    for i in 0..n {
        let k = bin(f.x[i]);
        top[k] = top[k].max(f.z[i]);
    }
    let (mut a, mut na, mut b, mut nb2) = (0.0, 0, 0.0, 0);
    for i in 0..n {
        let mut best = f64::INFINITY;
        for j in 0..n {
            if i != j {
                let dx = (f.x[i] - f.x[j] + 1.5 * length).rem_euclid(length) - 0.5 * length;
                best = best.min(dx.hypot(f.z[i] - f.z[j]));
            }
        }
        let d = (top[bin(f.x[i])] - f.z[i]) / dp;
        if (0.5..3.5).contains(&d) {
            a += best / dp;
            na += 1;
        } else if d > 5.0 {
            b += best / dp;
            nb2 += 1;
        }
    }
    (a / na as f64, b / nb2 as f64)
}

/// `pack` (cnoidal_channel module docs): the still lattice, stretched by the wave (columns
/// 0.84 dp apart under the crest, rows 0.86 dp apart under the trough at H/h 0.4), is evened
/// out to ~1 dp everywhere by 1,000 packing passes (0.99-1.03 dp in every 0.1 m, measured), the free surface stays where it was laid
/// (the top particle per 0.1 m within 0.2 dp of where it was laid: surface particles slide
/// along the surface, which moves a bin's top by up to 0.11 dp where the slope is steepest),
/// and the particles carry the theory's velocities
/// at their new positions.
#[test]
fn issue_6_cnoidal_channel_packing_evens_the_lattice_and_keeps_the_surface() {
    let base = [
        ("alpha", "0.4"),
        ("wavelengths", "1"),
        ("dp_m", "0.015"),
        ("threads", "1"),
    ];
    let laid = channel(&base);
    let mut kv = base.to_vec();
    kv.push(("pack", "1000"));
    let packed = channel(&kv);
    let (nn0, top0) = lattice_stats(&laid, 2.0, 20);
    let (nn1, top1) = lattice_stats(&packed, 2.0, 20);
    eprintln!("nearest neighbour / dp per 0.1 m, laid: {nn0:.3?}");
    eprintln!("packed: {nn1:.3?}");
    let lo0 = nn0.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(lo0 < 0.88, "the laid lattice is stretched: {lo0}");
    for (k, (&a, (&t0, &t1))) in nn1.iter().zip(top0.iter().zip(&top1)).enumerate() {
        assert!((0.97..=1.04).contains(&a), "bin {k}: {a}");
        assert!((t1 - t0).abs() < 0.2 * 0.015, "bin {k}: top {t0} -> {t1}");
    }
    // and even in depth: the rows just below the surface as far apart as those deep down
    // (packed without the ghost layer, their spacing fell to 0.84 dp while the interior's was
    // 1.01 dp: pushed up into the surface by the kernel's truncation, session 8)
    let (near, deep) = spacing_by_depth(&packed, 2.0);
    eprintln!("packed: spacing / dp 0.5-3.5 dp below the surface {near:.3}, below 5 dp {deep:.3}");
    assert!((near / deep - 1.0).abs() < 0.03, "{near} against {deep}");
    // the old packing (`pack_surface = band`) still does what it did
    kv.push(("pack_surface", "band"));
    let (near, deep) = spacing_by_depth(&channel(&kv), 2.0);
    eprintln!("band: spacing / dp near the surface {near:.3}, below 5 dp {deep:.3}");
    assert!(near / deep < 0.95, "{near} against {deep}");
    carries_the_theory_state(&packed, 97);
    assert_eq!(packed.world.fluid.len(), laid.world.fluid.len());
}

/// Every `step`-th fluid particle of `c` (an H/h 0.4 train over 0.3 m, first crest at x = 0)
/// carries the stream function's velocity and the density of its pressure at its position.
fn carries_the_theory_state(c: &Case, step: usize) {
    let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
    let f = &c.world.fluid;
    for i in (0..f.len()).step_by(step) {
        let (u, w) = wave.velocity(f.x[i], f.z[i] - 0.3, 0.0);
        assert!(
            (f.u[i] - u).abs() < 1e-12 && (f.w[i] - w).abs() < 1e-12,
            "particle {i}: ({}, {}) vs theory ({u}, {w})",
            f.u[i],
            f.w[i]
        );
        let p = 1000.0 * wave.pressure_over_density(f.x[i], f.z[i] - 0.3, 0.0);
        let r = c.world.consts.eos.density(p.max(0.0));
        assert!(
            (f.rho[i] - r).abs() < 1e-9,
            "particle {i}: rho {} vs {r}",
            f.rho[i]
        );
    }
}

/// Mean nearest-neighbour distance over dp of the tank's fluid particles in each 0.1 m of
/// `[x0, x1)` (neighbours searched over the bins either side too), and the top particle's
/// height per bin, m.
fn tank_lattice_stats(c: &Case, x0: f64, x1: f64) -> (Vec<f64>, Vec<f64>) {
    let f = &c.world.fluid;
    let dp = c.world.params.dp_m;
    let bins = ((x1 - x0) / 0.1).round() as usize;
    let near: Vec<usize> = (0..f.len())
        .filter(|&i| f.x[i] >= x0 - 0.1 && f.x[i] < x1 + 0.1)
        .collect();
    let (mut sum, mut count, mut top) = (vec![0.0; bins], vec![0usize; bins], vec![f64::MIN; bins]);
    for &i in &near {
        if f.x[i] < x0 || f.x[i] >= x1 {
            continue;
        }
        let best = near
            .iter()
            .filter(|&&j| j != i)
            .map(|&j| (f.x[i] - f.x[j]).hypot(f.z[i] - f.z[j]))
            .fold(f64::INFINITY, f64::min);
        let k = (((f.x[i] - x0) / 0.1) as usize).min(bins - 1);
        sum[k] += best / dp;
        count[k] += 1;
        top[k] = top[k].max(f.z[i]);
    }
    let mean = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
    (mean, top)
}

/// The closest any fluid particle of `c` comes to a boundary particle, over dp.
fn closest_to_a_wall(c: &Case) -> f64 {
    let (f, b) = (&c.world.fluid, &c.world.bound);
    let mut wall = f64::INFINITY;
    for i in 0..f.len() {
        for j in 0..b.len() {
            wall = wall.min((f.x[i] - b.x[j]).hypot(f.z[i] - b.z[j]));
        }
    }
    wall / c.world.params.dp_m
}

/// `pack` in the tank (as the channel's, above): 1,000 passes even out the still lattice the
/// H/h 0.4 train stretches (here 10 per depth: 0.1 m bins from 0.80 dp laid to 0.97-1.04 dp packed, measured), keep the
/// surface where it was laid and the water off the bed, paddle and far wall (the walls held
/// as they stand at t = 0), and the particles carry the stream function's velocities and
/// pressure at their new positions. Bad `pack` and `pack_surface` values are refused.
#[test]
fn issue_6_cnoidal_tank_packing_evens_the_lattice_and_keeps_the_walls() {
    let base = [("alpha", "0.4"), ("dp_m", "0.03"), ("threads", "1")];
    let laid = case(&base);
    let mut kv = base.to_vec();
    kv.push(("pack", "1000"));
    let packed = case(&kv);
    assert_eq!(packed.world.fluid.len(), laid.world.fluid.len());
    let dp = 0.03;
    for (x0, x1) in [(0.0, 2.0), (6.0, 8.0), (12.0, 14.0)] {
        let (nn0, top0) = tank_lattice_stats(&laid, x0, x1);
        let (nn1, top1) = tank_lattice_stats(&packed, x0, x1);
        eprintln!("[{x0}, {x1}) m: nearest neighbour / dp per 0.1 m, laid {nn0:.3?}");
        eprintln!("packed {nn1:.3?}");
        let lo0 = nn0.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(lo0 < 0.88, "the laid lattice is stretched: {lo0}");
        for (k, (&a, (&t0, &t1))) in nn1.iter().zip(top0.iter().zip(&top1)).enumerate() {
            assert!((0.95..=1.05).contains(&a), "[{x0}, {x1}) bin {k}: {a}");
            assert!(
                (t1 - t0).abs() < 0.25 * dp,
                "[{x0}, {x1}) bin {k}: top {t0} -> {t1}"
            );
        }
    }
    // laid: 0.904 dp (the paddle's corner), packed 0.885 dp (measured)
    let (wall0, wall1) = (closest_to_a_wall(&laid), closest_to_a_wall(&packed));
    eprintln!("closest to a wall particle: laid {wall0:.3} dp, packed {wall1:.3} dp");
    assert!(
        wall1 > 0.8,
        "a fluid particle {wall1} dp from a wall particle"
    );
    carries_the_theory_state(&packed, 89);
    for bad in [("pack", "-1"), ("pack", "2.5"), ("pack_surface", "hex")] {
        let e = build_case("cnoidal-tank", &sets(&[bad])).unwrap_err();
        assert!(e.to_string().contains(bad.0), "{e}");
    }
}

fn volume_surface_against_theory(phase: f64, lattice: &str) {
    let c = channel(&[
        ("dp_m", "0.015"),
        ("threads", "1"),
        ("phase", &phase.to_string()),
        ("lattice", lattice),
    ]);
    let wave = reference_wave(0.3, 0.2, 2.0).unwrap();
    let (dp, length) = (0.015f64, 4.0f64);
    let x0 = phase * 2.0;
    // bins that tile the period exactly (the mean over them is then the mean over the period)
    let nbins = (length / dp).ceil();
    let prof = surfbreak::sph::cases::crest::volume_profile(
        &c.world,
        0.0,
        length,
        length / nbins,
        0.0,
        Some(length),
    );
    assert_eq!(prof.len() as f64, nbins);
    let sigma = 1.5 * dp;
    let smoothed = |x: f64| {
        let n = 400;
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..=n {
            let d = -4.0 * sigma + 8.0 * sigma * k as f64 / n as f64;
            let g = (-0.5 * (d / sigma).powi(2)).exp();
            num += g * wave.eta(x - x0 - d, 0.0);
            den += g;
        }
        num / den
    };
    let held = c.world.n_fluid() as f64 * dp * dp / length;
    let bins = prof.len() as f64;
    let mean_z = prof.iter().map(|p| p.1).sum::<f64>() / bins;
    assert!((mean_z - held).abs() < 1e-7, "mean {mean_z} vs held {held}");
    let mut worst: f64 = 0.0;
    for &(x, z) in &prof {
        let err = (z - 0.3 - smoothed(x)).abs();
        worst = worst.max(err);
        assert!(
            err < 1.5e-3,
            "x = {x}: volume surface {z}, smoothed theory {}",
            0.3 + smoothed(x)
        );
    }
    eprintln!(
        "volume surface (phase {phase}, lattice {lattice}): mean {mean_z:.6} m (water held {held:.6} m, still level 0.3), worst error against the smoothed theory {worst:.2e} m"
    );
}

/// The issue's cnoidal check (celerity within 2 % of the stream function, crest heights
/// within 5 % over 5 periods after the first) on the propagation alone: one wavelength of
/// periodic channel, 40 particles per depth, inviscid (delta-SPH density diffusion only: the
/// wave cases' default artificial viscosity alpha = 0.01 is a kinematic viscosity
/// alpha c0 h / 8 = 3.5e-4 m^2/s here, which by itself damps the height by 2 nu k^2 t = 4.5 %
/// over the run). Measured on the two-wavelength channel (2026-12-14, inviscid, height per
/// period relative to the first period): H/h 0.2: -14 % at 10 particles per depth, -10 % at
/// 20; H/h 0.4 at 20: -8 %. The decay is the train's energy going into particle noise
/// (it stays with delta = 0, where nothing is dissipated, and with the bed 1 m down), and it
/// falls fast with resolution. H/h 0.2 here (2026-12-14, 10,651 particles, 1 thread, 19 min
/// CPU): celerity -0.08 %; the height per period (mean over each period) 0.0312, 0.0312,
/// 0.0305, 0.0303, 0.0301 m (-3.5 % over the 5 periods), but single samples range over
/// [0.929, 1.016] of the start (the crest's jitter, about +-1.5 %, on top of the decay): fails
/// the 5 % band on the samples by 2 %. H/h 0.4 (10,671 particles, 899 s on 2 threads): celerity
/// -0.12 %, per period 0.0752, 0.0742, 0.0735, 0.0736, 0.0721 m (-4.1 %), samples [0.914,
/// 1.023]: fails on the samples by 3.6 %. Session 6, with the `still` initial lattice (now the
/// default; the numbers above are `square`'s): H/h 0.2 (1 thread, 1,205 s CPU) celerity
/// -0.01 %, per period -3.0 %, samples [0.938, 1.006]: still fails on the samples, by 1.2 %;
/// the residual is the decay (-0.84 % of the height per second, -5.5 % over the window) more
/// than the spread (+-1.5-1.9 %).
///
/// Session 7 (the settings now used): the laid lattice packed (`pack = 1000`, cnoidal_channel
/// docs) and a wider kernel (h = 2.5 dp), which together halve the decay (the wave's energy
/// going into particle noise) and its jitter, at 1.3 times the cost; measured, 1 thread:
/// H/h 0.2 (1,309 s CPU): celerity -0.02 %, per period down to 0.984, samples [0.963,
/// 1.005], decay -0.36 % per second: passes. H/h 0.4 (1,512 s CPU): celerity -0.05 %, per
/// period 0.987, samples [0.946, 1.016], decay -0.43 % per second: fails by 0.4 %, on a
/// pattern fixed in x that grows from +-0.5 % in the first period to +-2.5 % by the fourth
/// (its tested causes: cnoidal_channel docs). For comparison, 60 per depth at h = 2 dp
/// without packing (4,317 s): samples [0.913, 1.023], decay -0.64 % per second.
///
/// Session 8: `pack_surface = band` pins session 7's packing, which these numbers are of (the
/// default packing now uses a ghost layer above the surface and gives an even lattice at every
/// depth: at H/h 0.4, 40 per depth, h = 2.5 dp it measured the same, decay -0.44 % per second,
/// samples [0.940, 1.007], 1,431 s). Particle shifting does not help here: with the surface
/// rule fixed (shifting docs) it leaves the wave as it is without it. Re-run of the H/h 0.2
/// test after this session's changes (2 threads, 789 s): passes, samples [0.9625, 1.0052],
/// celerity -0.02 % (session 7: [0.9626, 1.0052]; the packing now runs in a world of its
/// own, which changes the particles' order and so the last digits).
///
/// Session 15 (CLI runs of these settings but for the one changed, 1 thread): neither
/// resolution nor kernel width closes H/h 0.4's 0.4 %. At 50 per depth (dp 6 mm, 16,650
/// particles, 1,541 s CPU): samples [0.942, 1.010], per period down to 0.989, celerity
/// -0.08 %; H/h 0.2 there [0.965, 1.010] (1,405 s), as at 40. At 40 per depth with h = 3 dp
/// (915 s): [0.943, 1.015]. The crest-height pattern fixed in the material (one cycle per
/// wavelength; amplitude of its first harmonic in x per period at H/h 0.4, 50 per depth:
/// 0.3, 1.2, 1.9, 2.6, 2.9 % of the height; at h = 3 dp 1.4, 2.6, 3.4, 3.2, 2.5 %; at H/h
/// 0.2 0.6-1.0 %, so about H^2) is the same to 0.5 % on the top-particle surface, and its
/// phase moves 60 degrees over the four periods, 6 cm/s, the order of the wave's surface
/// drift: it travels with the water, not with the lattice's spacing or the kernel. Without
/// density diffusion (`delta = 0`, 40 per depth, 888 s) it is there from the first period
/// (1.2, 2.4 %) and the train then falls apart (samples down to 0.70 by the fifth period):
/// the diffusion is not its source. Two wavelengths (21,320 particles, 1,618 s): both crests
/// [0.940, 1.017] with the pattern's period L and the same phase in both halves (1st harmonic
/// 0.6-0.7, 1.7-1.8, 2.7-2.8, 2.8-2.9, 2.9-3.1 % per period): each initial crest leaves the
/// same anomaly, tied to the wave's phase, not to the channel's length or seam. This H/h 0.2
/// test re-run as the test on the session-14 pair pass (470 s on 2 threads): passes, samples
/// [0.9622, 1.0056], per period down to 0.984, celerity -0.02 %.
fn verify_channel(alpha: &str) {
    verify_channel_with(alpha, &[]);
}

/// The settings of the issue's channel check but the wave height (session 7: packed lattice,
/// h = 2.5 dp, 40 per depth, inviscid).
const CHANNEL_CHECK: [(&str, &str); 7] = [
    ("wavelengths", "1"),
    ("dp_m", "0.0075"),
    ("viscosity", "0"),
    ("pack", "1000"),
    ("pack_surface", "band"),
    ("h_over_dp", "2.5"),
    ("threads", "2"),
];

/// [`verify_channel`] with more settings.
fn verify_channel_with(alpha: &str, more: &[(&str, &str)]) {
    channel_check(alpha, more, "crest_height_ratio");
}

/// The channel check at H/h `alpha` with the settings `more`: one crest used, the celerity
/// within 2 % and the heights `{ratio}_min` and `{ratio}_max` (the samples or the
/// per-period means) within 5 % of the first.
fn channel_check(alpha: &str, more: &[(&str, &str)], ratio: &str) {
    let mut kv = CHANNEL_CHECK.to_vec();
    kv.push(("alpha", alpha));
    kv.extend_from_slice(more);
    let s = channel_train(&kv);
    assert_eq!(scalar(&s, "crests_used"), 1.0);
    let e = scalar(&s, "celerity_error");
    assert!(e.abs() < 0.02, "celerity error {e}");
    let (lo, hi) = (
        scalar(&s, &format!("{ratio}_min")),
        scalar(&s, &format!("{ratio}_max")),
    );
    assert!(lo > 0.95 && hi < 1.05, "{ratio} [{lo}, {hi}]");
}

#[test]
#[ignore = "slow: 10,700 particles for 8 s of waves (about 12 minutes of one core)"]
fn issue_6_cnoidal_channel_alpha_0_2() {
    verify_channel("0.2");
}

/// H/h 0.4 with the wave cases' default scheme since session 20: the fluid pairs' kernel
/// gradients renormalised at half weight (`gradient_correction = renormalised`,
/// `gradient_correction_weight = 0.5`, [`surfbreak::sph::cases::wave_defaults`],
/// [`surfbreak::sph::equations::pairs`]). The plain continuity reads the wave as
/// compressing the rows 1-3 dp under the free surface by 0.2-0.28 of its strain rate, and the
/// crest pattern of the plain run dips (samples [0.945, 1.020] in session 18, the `_plain`
/// test below); renormalised at full weight the pattern reverses and grows (up to 1.12 by
/// 4.7 s), at half weight it is gone. The weight was chosen on this H/h 0.4 case (session
/// 18, CLI runs of these settings, 1 thread: weight 0 [0.945, 1.020], 0.25 [0.962, 1.010],
/// 0.5 [0.980, 1.007] with per period 0.995 and celerity -0.07 % in 844 s of CPU, 0.75
/// [0.949, 1.135], 1 stopped at 1.12; the cnoidal_channel module docs); H/h 0.2 at 0.5 is the
/// check on another wave ([0.981, 1.011], per period 0.994, celerity -0.05 %). Run as the
/// test (session 18, 2 threads, 1,331 s sharing the machine): passes, the CLI run to the
/// digit ([0.98038, 1.00665], celerity -0.075 %). Session 19 added the option's floor under
/// M's eigenvalues and its taper at the walls (defaults 0.5 and 0.02) and corrected the wall
/// pairs too; CLI runs of these settings since: H/h 0.4 [0.975, 1.007], per period 0.994,
/// celerity -0.07 % (713 s CPU); H/h 0.2 [0.981, 1.012], per period 0.993, celerity -0.04 %
/// (665 s).
#[test]
#[ignore = "slow: 10,700 particles for 8 s of waves (about 12 minutes of one core)"]
fn issue_6_cnoidal_channel_alpha_0_4() {
    verify_channel("0.4");
}

/// The settings of [`verify_channel`] with the plain kernel gradients, the wave cases'
/// scheme up to session 19.
const PLAIN: [(&str, &str); 1] = [("gradient_correction", "none")];

/// H/h 0.2 with the plain gradients (session 14, as the test on 2 threads, 470 s: samples
/// [0.9622, 1.0056], per period down to 0.984, celerity -0.02 %): the issue's band holds
/// without the correction too.
#[test]
#[ignore = "slow: 10,700 particles for 8 s of waves (about 7 minutes of one core)"]
fn issue_6_cnoidal_channel_alpha_0_2_plain() {
    verify_channel_with("0.2", &PLAIN);
}

/// H/h 0.4 with the plain gradients: the celerity and the per-period mean crest heights
/// meet the issue's items (-0.04 %; per period down to 0.986, session 18, CLI, 416 s CPU),
/// the single samples do not (lowest 0.945 against 0.95: the reason the wave cases default
/// to the renormalised gradients since session 20). Asserted here is what the plain scheme
/// keeps: the per-period means within the issue's 5 %.
#[test]
#[ignore = "slow: 10,700 particles for 8 s of waves (about 7 minutes of one core)"]
fn issue_6_cnoidal_channel_alpha_0_4_plain() {
    channel_check("0.4", &PLAIN, "crest_height_period_ratio");
}

#[test]
fn issue_6_shifting_surface_region_keeps_the_water_from_swelling() {
    // Particle shifting with only the own-div-r surface band (`shifting_surface = div-r`)
    // pushes the rows just below it, whose kernel support the surface truncates, up towards
    // the surface at every step (src/sph/shifting.rs): on the cnoidal channel (H/h 0.4, 10
    // per depth, inviscid, 2.6 s) it raised the water's gravitational energy by 12.0 J/m (the
    // wave holds about 32 J/m; 2 mm on the centre of mass), booked as negative dissipation.
    // With the free-surface region (`region`) the change is within 0.5 J/m of the run without
    // shifting (measured -0.82 against -1.04 J/m, the wave's own decay). Bounds: the band's
    // rise at less than half its measured size; the region's difference at half the wave's
    // own change over the run (its shifts still move particles, tangentially).
    let d_pe = |kv: &[(&str, &str)]| {
        let mut base = vec![
            ("alpha", "0.4"),
            ("wavelengths", "1"),
            ("viscosity", "0"),
            ("dp_m", "0.03"),
            ("periods", "1"),
            ("threads", "1"),
            // the plain gradients these numbers are of (renormalised, the wave cases' default
            // since session 20: none -1.35, region -2.44 J/m)
            ("gradient_correction", "none"),
        ];
        base.extend_from_slice(kv);
        let mut c = channel(&base);
        let e0 = surfbreak::sph::energy::energy(&c.world).gravitational_j;
        run(&mut c, &RunOptions::default(), None).expect("runs");
        let e1 = surfbreak::sph::energy::energy(&c.world).gravitational_j;
        eprintln!("{kv:?}: gravitational energy change {} J/m", e1 - e0);
        e1 - e0
    };
    let none = d_pe(&[]);
    let band = d_pe(&[("shifting", "2"), ("shifting_surface", "div-r")]);
    let region = d_pe(&[("shifting", "2"), ("shifting_surface", "region")]);
    assert!(band > 5.0, "the div-r band's swelling: {band} J/m");
    assert!(
        (region - none).abs() < 0.5,
        "region {region} against {none} J/m"
    );
}

#[test]
fn issue_6_cnoidal_channel_streamline_lattice_builds_and_refuses_packing() {
    // the steady wave's own lattice (src/sph/cases/streamline_lattice.rs), 10 per depth
    let kv = [
        ("alpha", "0.4"),
        ("wavelengths", "2"),
        ("dp_m", "0.03"),
        ("lattice", "streamline"),
    ];
    let c = channel(&kv);
    let f = &c.world.fluid;
    // 10 streamlines of round(L / dp) = 67 particles each, per wavelength, to the rounding
    // of each row's count (a particle either way)
    assert!(
        (f.len() as i64 - 2 * 10 * 67).abs() <= 20,
        "{} particles",
        f.len()
    );
    // the theory's zero mass flux on particles of equal area: each row's count is rounded
    // (its particles' area off by up to 1/(2 * 67) = 0.75 %) and a row's mean u is at most
    // ~0.1 m/s, so the mean is within ~1e-3 m/s of zero (measured -1.2e-4)
    let mean_u = f.u.iter().sum::<f64>() / f.len() as f64;
    eprintln!(
        "streamline lattice: {} particles, mean u {mean_u} m/s",
        f.len()
    );
    assert!(mean_u.abs() < 1e-3, "mean u {mean_u}");
    // the two wavelengths are the same lattice shifted by L
    let mut a: Vec<(f64, f64)> = (0..f.len()).map(|i| (f.x[i], f.z[i])).collect();
    a.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    let half = a.len() / 2;
    assert_eq!(a.len() % 2, 0);
    for i in 0..half {
        assert!(
            (a[i].0 + 2.0 - a[i + half].0).abs() < 1e-9 && (a[i].1 - a[i + half].1).abs() < 1e-9,
            "{:?} and {:?}",
            a[i],
            a[i + half]
        );
    }
    let mut bad = kv.to_vec();
    bad.push(("pack", "10"));
    let e = build_case("cnoidal-channel", &sets(&bad)).unwrap_err();
    assert!(e.to_string().contains("pack"), "{e}");
}

/// The initial state of the cnoidal channel in the discrete scheme: the SPH acceleration of
/// every particle at t = 0 against the steady wave's Lagrangian acceleration `(u - c) grad u`
/// (H/h 0.4), mean per depth band and per eighth of the wavelength. Measured (session 16,
/// `still` lattice packed, 40 per depth, h = 2.5 dp; x / z in g): the top row (within 1 dp of
/// the surface) -0.11 g in z under the crest and -0.24 g under the trough (the kernel's
/// truncation: the theory's small pressure there does not hold the row up), +-0.04 g in x;
/// the second row +0.04 to +0.09 g; the third -0.04 to +0.02 g; from 3 dp down -0.005 to
/// -0.011 g everywhere. Setting the top 3 dp's pressures so that their vertical acceleration
/// is the theory's (300 Jacobi passes, to 0.001 g) left the crest-height pattern as it was
/// to 3 digits over two periods (0.71 and 1.77 % against 0.7 and 1.7 %), so that imbalance
/// is not its seed (src/sph/cases/cnoidal_channel.rs). Here at 20 per depth on the laid
/// lattice (fast; measured: from 3 dp down -0.014 to -0.020 g in z, under 0.003 g in x; the
/// top row -0.135 g under the crest to -0.275 g under the trough): the rows from 3 dp down
/// hold the theory's acceleration to 0.03 g in every bin (the interior's error halves from
/// 20 to 40 per depth; a state with the pressure or velocity of the wrong phase would be off
/// by up to the wave's own acceleration there, 0.19 g), and the top row is short of it by
/// 0.1-0.4 g in z. With the wave cases' default since session 20, the gradients renormalised
/// at half weight (`sph::equations::pairs`): the top row's shortfall is 0.04-0.42 of the
/// plain one in every bin (-0.005 g under the crest to -0.116 g under the trough), the rows
/// from 3 dp down are off by a nearly uniform -0.026 to -0.029 g in z (plain -0.014 to
/// -0.020 g; not traced; under 0.003 g in x), hence the looser 0.04 g there: still a fifth
/// of a wrong phase's error.
#[test]
fn issue_6_cnoidal_channel_initial_acceleration_is_the_steady_waves_below_the_surface() {
    let plain = initial_acceleration_bins(&PLAIN);
    let renormalised = initial_acceleration_bins(&[]);
    for k in 0..plain[0].len() {
        for (b, name, tol) in [
            (&plain, "plain", 0.03),
            (&renormalised, "renormalised", 0.04),
        ] {
            let (ex, ez) = b[2][k];
            assert!(
                ex.abs() < tol && ez.abs() < tol,
                "{name}: bin {k} below 3 dp: {ex}, {ez} g"
            );
        }
        let (_, ez) = plain[0][k];
        assert!(
            (-0.4..=-0.1).contains(&ez),
            "plain: bin {k}, top row: {ez} g"
        );
        let (_, er) = renormalised[0][k];
        assert!(
            er <= 0.0 && er.abs() < 0.5 * ez.abs(),
            "renormalised: bin {k}, top row: {er} g against plain {ez} g"
        );
    }
}

/// The mean `(a_sph - a_wave)/g` (x, z) of the cnoidal channel's initial state (H/h 0.4, 20
/// per depth, h = 2.5 dp, the settings `more` added) per depth band (the top row, 1-3 dp,
/// below 3 dp) and per eighth of the wavelength from the crest.
fn initial_acceleration_bins(more: &[(&str, &str)]) -> Vec<Vec<(f64, f64)>> {
    let mut kv = vec![
        ("alpha", "0.4"),
        ("wavelengths", "1"),
        ("dp_m", "0.015"),
        ("viscosity", "0"),
        ("h_over_dp", "2.5"),
    ];
    kv.extend_from_slice(more);
    let mut c = channel(&kv);
    let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
    let cw = wave.celerity_m_s();
    let w = &mut c.world;
    w.eval();
    let f = &w.fluid;
    let (l, dp, g) = (2.0f64, 0.015f64, 9.81f64);
    // the steady wave's Du/Dt = (u - c) u_x + w u_z (x from the crest; central differences)
    let acc = |x: f64, z: f64| {
        let e = 1e-5;
        let (u, ww) = wave.velocity(x, z, 0.0);
        let d = |dx: f64, dz: f64| {
            let (a, b) = wave.velocity(x + dx, z + dz, 0.0);
            let (c, d) = wave.velocity(x - dx, z - dz, 0.0);
            ((a - c) / (2.0 * e), (b - d) / (2.0 * e))
        };
        let ((ux, wx), (uz, wz)) = (d(e, 0.0), d(0.0, e));
        ((u - cw) * ux + ww * uz, (u - cw) * wx + ww * wz)
    };
    let nb = 8usize;
    // depth below the surface in dp: [0, 1), [1, 3), [3, inf)
    let bands = [0.0, 1.0, 3.0, 1e9];
    let mut sum = vec![vec![(0.0, 0.0, 0usize); nb]; 3];
    let mut a_max = 0.0f64;
    for i in 0..f.len() {
        let x = f.x[i].rem_euclid(l);
        let z = f.z[i] - 0.3;
        let depth = (wave.eta(x, 0.0) - z) / dp;
        let Some(b) = (0..3).find(|&b| depth >= bands[b] && depth < bands[b + 1]) else {
            continue;
        };
        // bins centred on the crest: bin 0 = [-L/16, L/16)
        let k = (((x / l + 0.5 / nb as f64) * nb as f64).floor() as usize) % nb;
        let (tx, tz) = acc(x, z);
        if b == 2 {
            a_max = a_max.max(tx.hypot(tz) / g);
        }
        let s = &mut sum[b][k];
        s.0 += (f.ax[i] - tx) / g;
        s.1 += (f.az[i] - tz) / g;
        s.2 += 1;
    }
    let mean = |b: usize, k: usize| {
        let s = sum[b][k];
        (s.0 / s.2 as f64, s.1 / s.2 as f64)
    };
    for (b, name) in ["top row", "1-3 dp", "below 3 dp"].iter().enumerate() {
        let row: Vec<String> = (0..nb)
            .map(|k| format!("{:+.3}/{:+.3}", mean(b, k).0, mean(b, k).1))
            .collect();
        eprintln!(
            "{more:?} {name}: (a_sph - a_wave)/g, x/z, crest first: {}",
            row.join(" ")
        );
    }
    eprintln!("the wave's own acceleration below 3 dp: up to {a_max:.3} g");
    (0..3)
        .map(|b| (0..nb).map(|k| mean(b, k)).collect())
        .collect()
}

/// The continuity rate of the steady wave's initial state (H/h 0.4, 20 per depth, h = 2.5
/// dp), regressed on the wave's own strain rate du/dx in the rows 1-3 dp under the free
/// surface: the theory's flow is divergence-free, so any d rho/dt there is the operator's.
/// The plain continuity reads -(M_xx - M_zz) du/dx with the cut support's moments (measured:
/// slope 0.20-0.28 at 40 per depth, `sph::equations::pairs` docs); renormalised at full
/// weight it reads the divergence-free flow (slope under 0.03, what is left being the
/// theory's curvature over the kernel), at half weight half the plain slope.
#[test]
fn issue_6_renormalised_continuity_reads_the_wave_as_divergence_free_under_the_surface() {
    let slope = |more: &[(&str, &str)]| -> f64 {
        let mut kv = vec![
            ("alpha", "0.4"),
            ("wavelengths", "1"),
            ("dp_m", "0.015"),
            ("viscosity", "0"),
            ("h_over_dp", "2.5"),
        ];
        kv.extend_from_slice(more);
        let mut c = channel(&kv);
        let wave = reference_wave(0.3, 0.4, 2.0).unwrap();
        let w = &mut c.world;
        w.eval();
        let f = &w.fluid;
        let (l, dp) = (2.0f64, 0.015f64);
        // least-squares slope of (d rho/dt)/rho on du/dx through the origin
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for i in 0..f.len() {
            let x = f.x[i].rem_euclid(l);
            let z = f.z[i] - 0.3;
            let depth = (wave.eta(x, 0.0) - z) / dp;
            if !(0.5..2.5).contains(&depth) {
                continue;
            }
            let e = 1e-5;
            let ux = (wave.velocity(x + e, z, 0.0).0 - wave.velocity(x - e, z, 0.0).0) / (2.0 * e);
            sxy += ux * f.drho[i] / f.rho[i];
            sxx += ux * ux;
        }
        sxy / sxx
    };
    let plain = slope(&PLAIN);
    let full = slope(&[
        ("gradient_correction", "renormalised"),
        ("gradient_correction_weight", "1"),
    ]);
    let half = slope(&[]);
    eprintln!(
        "d rho/rho / (du/dx) 1-3 dp under the surface: plain {plain:.4}, renormalised {full:.4}, half {half:.4}"
    );
    assert!(plain < -0.1, "plain {plain}");
    assert!(full.abs() < 0.03, "renormalised {full}");
    assert!(
        (half / plain - 0.5).abs() < 0.15,
        "half {half} against plain {plain}"
    );
}
