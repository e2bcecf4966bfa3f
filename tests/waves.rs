//! Issue 3: wave theory against independent values.
//!
//! Where each reference number comes from is written next to it:
//! * `mpmath`: tests/fixtures/elliptic_reference.py and tests/fixtures/waves_reference.py (mpmath
//!   1.3.0 at 30-40 digits, run with `python3 tests/fixtures/<script>.py`; output pasted here).
//! * `REFERENCES.md x.y`: the project's shared reference note (/work/shared/REFERENCES.md), whose
//!   numbers were computed independently by its author's own scripts.
//! * `Fenton program`: the output files of J. D. Fenton's programs as shipped in the public
//!   repository ChiaCheng-Tsai/FentonStokesClass (`Solution(Fourier).res`: Fenton's stream-function
//!   test case H/d = 0.2, T sqrt(g/d) = 3, N = 20; `Solution(Cnoidal).res`: Le Mehaute, Divoky and
//!   Lin's Fig. 8 case H/d = 0.492, T sqrt(g/d) = 22.47, 5th order + Aitken, zero Stokes current).
//! * `BRIEF section 6`: the study's tabulated (alpha, k^2) of its five tank trains.
// Reference values are pasted with all the digits mpmath printed.
#![allow(clippy::excessive_precision)]

use proptest::prelude::*;
use surfbreak::GRAVITY_M_S2;
use surfbreak::waves::breaking::fenton_max_relative_height;
use surfbreak::waves::cnoidal::{CnoidalTheory, CnoidalWave};
use surfbreak::waves::dispersion::solve_kh;
use surfbreak::waves::elliptic::{ellipe, ellipe_m1, ellipk, ellipk_m1, jacobi, jacobi_m1};
use surfbreak::waves::goring::{SolitaryPaddle, paddle_trajectory};
use surfbreak::waves::streamfunction::{
    MeanCurrent, StreamFunctionParams, StreamFunctionWave, WaveLength,
};
use surfbreak::waves::{SolitaryOrder, SolitaryWave, WaveKinematics, WaveWarning, linear_wave};

use crate::util;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------- dispersion

#[test]
fn dispersion_roots_match_mpmath() {
    // (x, y) with y tanh y = x, mpmath findroot at 30 digits (waves_reference.py).
    let cases = [
        (1.0e-12, 1.0000000000001666667e-6),
        (1.0e-6, 0.0010000001666666972222),
        (0.01, 0.1001669725590555071),
        (1.0, 1.1996786402577338339),
        (3.5, 3.5063088199241440391),
        (40.0, 40.0),
        (10000.0, 10000.0),
    ];
    for (x, y) in cases {
        let r = rel(solve_kh(x), y);
        assert!(r < 4e-16, "x = {x}: {} vs {y} (rel {r:e})", solve_kh(x));
    }
}

// ---------------------------------------------------------------- elliptic

#[test]
fn complete_integrals_match_mpmath_up_to_m1_1e_15() {
    // (m1, K, E), mpmath ellipk/ellipe at 40 digits (elliptic_reference.py).
    let cases = [
        (0.9, 1.6124413487202193982, 1.5307576368977632025),
        (0.5, 1.8540746773013719184, 1.3506438810476755025),
        (0.1, 2.5780921133481731882, 1.1047747327040733261),
        (0.001, 4.8411325605502970303, 1.0021707908344451659),
        (1.0e-8, 10.59663475708766032, 1.0000000504831738439),
        (1.0e-12, 15.201804919087715174, 1.0000000000073509025),
        (1.0e-15, 18.655682558575237663, 1.0000000000000090778),
    ];
    for (m1, k, e) in cases {
        let (kk, ee) = (ellipk_m1(m1).unwrap(), ellipe_m1(m1).unwrap());
        // 1e-13 relative is the target; Carlson's R_F, R_D reach a few ulp.
        assert!(rel(kk, k) < 1e-14, "K(m1={m1}) = {kk} vs {k}");
        assert!(rel(ee, e) < 1e-14, "E(m1={m1}) = {ee} vs {e}");
        if m1 >= 0.1 {
            assert!(rel(ellipk(1.0 - m1).unwrap(), k) < 1e-14);
            assert!(rel(ellipe(1.0 - m1).unwrap(), e) < 1e-14);
        }
    }
}

#[test]
fn jacobi_functions_match_mpmath_up_to_m1_1e_15() {
    // (u, m1, sn, cn, dn), mpmath ellipfun at 40 digits (elliptic_reference.py).
    let cases = [
        (
            0.3,
            0.7,
            0.29425484088736668308,
            0.95572699481303263882,
            0.98692665714545635377,
        ),
        (
            0.3,
            0.1,
            0.2917320478186184955,
            0.95650008482778259057,
            0.96093869265838169931,
        ),
        (
            0.3,
            1.0e-6,
            0.29131261664447189645,
            0.95662791062343092991,
            0.95662795497873235194,
        ),
        (
            0.3,
            1.0e-12,
            0.2913126124515950987,
            0.95662791190024701278,
            0.95662791190029136809,
        ),
        (
            0.3,
            1.0e-15,
            0.29131261245159091001,
            0.95662791190024828833,
            0.95662791190024833268,
        ),
        (
            1.7,
            0.7,
            0.99993247858755589043,
            0.011620596617518426771,
            0.83668423642358897033,
        ),
        (
            1.7,
            0.1,
            0.9522305421080186598,
            0.30538008231819720639,
            0.42887211987841085571,
        ),
        (
            1.7,
            1.0e-6,
            0.93540925132604754508,
            0.35356687137462867652,
            0.35356810874866908079,
        ),
        (
            1.7,
            1.0e-12,
            0.9354090706032797036,
            0.35356734950092392073,
            0.35356734950216129478,
        ),
        (
            1.7,
            1.0e-15,
            0.93540907060309916125,
            0.35356734950140156933,
            0.35356734950140280671,
        ),
        (
            -2.5,
            0.7,
            -0.77979738517088311534,
            -0.62603197848085473182,
            0.9041984358669262864,
        ),
        (
            -2.5,
            0.1,
            -0.99969453845058613495,
            0.024714971010898632614,
            0.31709580068626358868,
        ),
        (
            -2.5,
            1.0e-6,
            -0.98661452818385370167,
            0.16306984018067764628,
            0.16307282478935284949,
        ),
        (
            -2.5,
            1.0e-12,
            -0.98661429815166032231,
            0.16307123192858607674,
            0.16307123193157068586,
        ),
        (
            -2.5,
            1.0e-15,
            -0.98661429815143051891,
            0.16307123192997643429,
            0.1630712319299794189,
        ),
        (
            7.0,
            0.7,
            0.14379202330503422916,
            0.98960792945178268368,
            0.99689375372210721257,
        ),
        (
            7.0,
            0.1,
            -0.96861236298307042974,
            -0.24857612571675626048,
            0.39447570425657059951,
        ),
        (
            7.0,
            1.0e-6,
            0.99999857754255529137,
            0.0016866869496240463335,
            0.0019608442113332726928,
        ),
        (
            7.0,
            1.0e-12,
            0.99999833694419466549,
            0.0018237622775225965868,
            0.0018237625516802022828,
        ),
        (
            7.0,
            1.0e-15,
            0.99999833694394492173,
            0.0018237624144611322447,
            0.0018237624147352898504,
        ),
        (
            25.0,
            0.7,
            -0.82160622205515827829,
            -0.57005544982944417661,
            0.89302237640726281188,
        ),
        (
            25.0,
            0.1,
            0.65836797799473954788,
            -0.75269622395168035176,
            0.78095867047879449752,
        ),
        (
            25.0,
            1.0e-6,
            -0.99999999302400248076,
            0.00011811856327361930526,
            0.0010069518265725669846,
        ),
        (
            25.0,
            1.0e-12,
            0.99995949530864000403,
            -0.0090004301058321521259,
            0.0090004301613805524476,
        ),
        (
            25.0,
            1.0e-15,
            0.99999999995949473806,
            -9.0005846411031668645e-6,
            9.0006401928786233457e-6,
        ),
    ];
    let mut worst: f64 = 0.0;
    for (u, m1, sn, cn, dn) in cases {
        let j = jacobi_m1(u, m1).unwrap();
        // Absolute error: |u| eps amplification is unavoidable (the argument itself carries a
        // relative rounding error); 5e-14 for |u| <= 25 is what DEPENDENCIES.md measured.
        let tol = 5e-14;
        for (got, want, name) in [(j.sn, sn, "sn"), (j.cn, cn, "cn"), (j.dn, dn, "dn")] {
            let err = (got - want).abs();
            worst = worst.max(err);
            assert!(
                err < tol,
                "{name}({u} | m1 = {m1}) = {got} vs {want}: {err:e}"
            );
        }
    }
    eprintln!("worst absolute sn/cn/dn error: {worst:e}");
}

#[test]
fn elliptic_identities_hold_to_1e_14() {
    for i in 0..200 {
        let u = -30.0 + 0.3 * i as f64;
        for m in [0.0, 1e-10, 0.2, 0.5, 0.9, 0.999999, 1.0] {
            let j = jacobi(u, m).unwrap();
            assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() < 1e-14);
            assert!((j.dn * j.dn + m * j.sn * j.sn - 1.0).abs() < 1e-14);
        }
    }
}

// ---------------------------------------------------------------- cnoidal

#[test]
fn study_tank_trains_reproduce_their_k2_under_first_order_theory() {
    // BRIEF section 6: h = 0.3 m, L = 2 m, (alpha, k^2). The study's k^2 are reproduced to the
    // 5 printed digits by the first-order wavelength L = 4 K sqrt(m h^3/(3H)) of BRIEF eq. 25c with
    // the given depth (equally, the leading-order trough-depth form: at this order they are the
    // same formula). Fenton's second-order wavelength (1 + (H/d)/m (5/4 - 5m/8 - 3E/(2K)))
    // gives 0.52895 for alpha = 0.2, so the study used first-order relations for m.
    let trains = [
        (0.2, 0.48948),
        (0.3, 0.63315),
        (0.4, 0.73472),
        (0.5, 0.80669),
        (0.6, 0.85792),
    ];
    for (alpha, k2) in trains {
        let w = CnoidalWave::from_wavelength(
            alpha * 0.3,
            2.0,
            0.3,
            CnoidalTheory::FirstOrder,
            MeanCurrent::Eulerian(0.0),
        )
        .unwrap();
        // One unit in the 5th decimal: alpha = 0.6 gives 0.857927 where the study printed
        // 0.85792 (truncated, or a looser iteration); the other four round exactly.
        assert!(
            (w.m - k2).abs() <= 1e-5,
            "alpha {alpha}: m = {} vs study {k2}",
            w.m
        );
        assert!(rel(w.wavelength_m, 2.0) < 1e-13);
        // Ursell numbers 9-27 (BRIEF section 6): flagged for alpha <= 0.5.
        assert!((8.8..28.0).contains(&w.ursell), "U = {}", w.ursell);
    }
}

#[test]
fn whangamata_first_order_matches_mpmath() {
    // mpmath (waves_reference.py): m = 0.968909103084967, L = 122.00528078972 m,
    // c = 9.17332938268574 m/s, trough = -0.651604420306452 m; REFERENCES.md 4.3 row
    // "Consistent 1st-order KdV" agrees (0.968909, 122.005, 9.1733, -0.6516).
    let w = CnoidalWave::new(
        2.1,
        13.3,
        8.5,
        CnoidalTheory::FirstOrder,
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    assert!((w.m - 0.968909103084967).abs() < 1e-12, "{}", w.m);
    assert!(rel(w.wavelength_m, 122.00528078972) < 1e-12);
    assert!(rel(w.celerity_m_s, 9.17332938268574) < 1e-12);
    assert!(rel(w.trough_m, -0.651604420306452) < 1e-11);
    assert!(rel(w.period_s, 13.3) < 1e-13);
    assert!((w.ursell - 50.90023356).abs() < 1e-6);
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    // Mean of the surface over a wavelength is zero (mean-level convention).
    let n = 4000;
    let mean: f64 = (0..n)
        .map(|i| w.eta(w.wavelength_m * i as f64 / n as f64, 0.0))
        .sum::<f64>()
        / n as f64;
    assert!(mean.abs() < 1e-10, "mean eta {mean}");
    assert!(rel(w.eta(0.0, 0.0), w.crest_m) < 1e-14);
}

#[test]
fn first_order_cnoidal_near_solitary_and_other_cases_match_mpmath() {
    // mpmath (waves_reference.py).
    for (h, t, d, m1, l, c) in [
        (
            0.05,
            2.0,
            0.3,
            0.227212300799714,
            3.28128227258921,
            1.6406411362946,
        ),
        (
            0.5,
            30.0,
            2.0,
            2.77548496522182e-13,
            146.348452590545,
            4.87828175301818,
        ),
    ] {
        let w = CnoidalWave::new(
            h,
            t,
            d,
            CnoidalTheory::FirstOrder,
            MeanCurrent::Eulerian(0.0),
        )
        .unwrap();
        assert!(rel(w.m1, m1) < 1e-9, "m1 {} vs {m1}", w.m1);
        assert!(rel(w.wavelength_m, l) < 1e-12);
        assert!(rel(w.celerity_m_s, c) < 1e-12);
    }
}

#[test]
fn whangamata_fenton_orders_match_references() {
    // REFERENCES.md 4.3 (its author's transcription of Fenton 1999, checked against Fenton's
    // program): n = 1 Eulerian: m 0.969110, L 122.14, c 9.1835; 5th + Aitken Eulerian:
    // m 0.963219, L 122.055, c 9.1770, trough -0.6223; mass transport: m 0.961741, L 121.118,
    // c 9.1066, trough -0.6256. Tolerances: the printed digits.
    let cases = [
        (
            1,
            false,
            MeanCurrent::Eulerian(0.0),
            0.969110,
            122.14,
            9.1835,
            None,
        ),
        (
            5,
            true,
            MeanCurrent::Eulerian(0.0),
            0.963219,
            122.055,
            9.1770,
            Some(-0.6223),
        ),
        (
            5,
            true,
            MeanCurrent::MassTransport(0.0),
            0.961741,
            121.118,
            9.1066,
            Some(-0.6256),
        ),
    ];
    for (order, aitken, cur, m, l, c, trough) in cases {
        let w =
            CnoidalWave::new(2.1, 13.3, 8.5, CnoidalTheory::Fenton { order, aitken }, cur).unwrap();
        assert!((w.m - m).abs() < 1e-6, "order {order}: m = {} vs {m}", w.m);
        assert!(
            (w.wavelength_m - l).abs() < 0.006,
            "L = {} vs {l}",
            w.wavelength_m
        );
        assert!(
            (w.celerity_m_s - c).abs() < 1e-4,
            "c = {} vs {c}",
            w.celerity_m_s
        );
        if let Some(tr) = trough {
            assert!(
                (w.trough_m - tr).abs() < 1e-4,
                "trough {} vs {tr}",
                w.trough_m
            );
        }
    }
    // Every order lands in the BRIEF's band: m 0.96-0.97, L 121-122.2 m, c 9.1-9.2 m/s.
    for order in 1..=5u8 {
        for cur in [MeanCurrent::Eulerian(0.0), MeanCurrent::MassTransport(0.0)] {
            let w = CnoidalWave::new(
                2.1,
                13.3,
                8.5,
                CnoidalTheory::Fenton {
                    order,
                    aitken: false,
                },
                cur,
            )
            .unwrap();
            assert!((0.955..0.975).contains(&w.m), "order {order}: m {}", w.m);
            assert!(
                (120.5..122.3).contains(&w.wavelength_m),
                "L {}",
                w.wavelength_m
            );
            assert!(
                (9.05..9.2).contains(&w.celerity_m_s),
                "c {}",
                w.celerity_m_s
            );
        }
    }
}

#[test]
fn fenton_cnoidal_matches_fentons_program() {
    // Fenton program, Solution(Cnoidal).res: H/d = 0.492, T sqrt(g/d) = 22.47, zero Stokes
    // (mass-transport) current, 5th order + Aitken: m = 0.9999600, L/d = 24.9115,
    // c/sqrt(gd) = 1.1087, Eulerian current -0.0160, R/(gd) = 1.6371. Take d = 1 m.
    let d = 1.0;
    let t = 22.47 / (GRAVITY_M_S2 / d).sqrt();
    let w = CnoidalWave::new(
        0.492,
        t,
        d,
        CnoidalTheory::Fenton {
            order: 5,
            aitken: true,
        },
        MeanCurrent::MassTransport(0.0),
    )
    .unwrap();
    let sgd = (GRAVITY_M_S2 * d).sqrt();
    assert!((w.m - 0.99996).abs() < 5e-7, "m = {}", w.m);
    assert!(
        (w.wavelength_m / d - 24.9115).abs() < 6e-4,
        "L/d {}",
        w.wavelength_m
    );
    assert!(
        (w.celerity_m_s / sgd - 1.1087).abs() < 6e-5,
        "c {}",
        w.celerity_m_s / sgd
    );
    assert!((w.bernoulli_m2_s2 / (GRAVITY_M_S2 * d) - 1.6371).abs() < 6e-5);
}

#[test]
fn cnoidal_tends_to_airy_as_m_goes_to_zero() {
    // H = 1e-5 m on 1 m with T = 20 s (kh = 0.1): the KdV celerity is the long-wave expansion
    // of linear dispersion, c = sqrt(gh)(1 - (kh)^2/6), so L agrees with Airy to O((kh)^4) ~ 1e-5
    // plus O(H/h).
    let lin = linear_wave(20.0, 1.0).unwrap();
    let w = CnoidalWave::new(
        1e-5,
        20.0,
        1.0,
        CnoidalTheory::FirstOrder,
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    assert!(w.m < 1e-2, "m = {}", w.m);
    assert!(
        rel(w.wavelength_m, lin.wavelength_m) < 2e-5,
        "{} vs {}",
        w.wavelength_m,
        lin.wavelength_m
    );
    // The profile becomes (H/2) cos(kx).
    for i in 0..10 {
        let x = w.wavelength_m * i as f64 / 10.0;
        let airy = 0.5e-5 * (2.0 * std::f64::consts::PI * x / w.wavelength_m).cos();
        assert!((w.eta(x, 0.0) - airy).abs() < 1e-5 * 0.02, "x {x}");
    }
    assert!(matches!(w.warnings[0], WaveWarning::UrsellTooSmall { .. }));
}

#[test]
fn cnoidal_tends_to_solitary_as_m_goes_to_one() {
    // T = 200 s on 1 m, H = 0.2 m: m1 is tiny; the crest region is the first-order solitary
    // wave H sech^2(sqrt(3H/(4h^3)) x) (the trough tends to zero).
    let w = CnoidalWave::new(
        0.2,
        200.0,
        1.0,
        CnoidalTheory::FirstOrder,
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    assert!(w.m1 < 1e-30, "m1 = {}", w.m1);
    let s = SolitaryWave::new(0.2, 1.0, SolitaryOrder::First).unwrap();
    for i in 0..20 {
        let x = 0.5 * i as f64;
        assert!((w.eta(x, 0.0) - s.eta(x, 0.0)).abs() < 2e-3, "x {x}");
    }
}

#[test]
fn cnoidal_bad_and_impossible_inputs_are_errors() {
    let fo = CnoidalTheory::FirstOrder;
    let e = MeanCurrent::Eulerian(0.0);
    assert!(CnoidalWave::new(-1.0, 10.0, 5.0, fo, e).is_err());
    assert!(CnoidalWave::new(1.0, 0.0, 5.0, fo, e).is_err());
    assert!(CnoidalWave::new(5.0, 10.0, 5.0, fo, e).is_err());
    assert!(CnoidalWave::new(1.0, 10.0, -5.0, fo, e).is_err());
    // Deep water: no first-order cnoidal wave exists (c would go through zero).
    let r = CnoidalWave::new(0.5, 2.0, 50.0, fo, e);
    assert!(
        matches!(r, Err(surfbreak::waves::WavesError::NoSolution { .. })),
        "{r:?}"
    );
}

#[test]
fn fenton_cnoidal_kinematics_satisfy_the_surface_conditions() {
    // Whangamata, Fenton 5th order (velocities at second order): Bernoulli pressure at the surface
    // and the kinematic condition hold to the theory's order. Scales: p/(g h) and the
    // velocity relative to sqrt(g h).
    let w = CnoidalWave::new(
        2.1,
        13.3,
        8.5,
        CnoidalTheory::Fenton {
            order: 5,
            aitken: false,
        },
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    let gh = GRAVITY_M_S2 * 8.5;
    for i in 0..32 {
        let x = w.wavelength_m * i as f64 / 32.0;
        let eta = w.eta(x, 0.0);
        let p = w.pressure_over_density(x, eta, 0.0) / gh;
        assert!(p.abs() < 0.01, "x {x}: p/(g h) = {p}");
        // Bed: w = 0 exactly.
        assert!(w.velocity(x, -8.5, 0.0).1.abs() < 1e-12);
    }
}

// ---------------------------------------------------------------- stream function

fn sf(h: f64, d: f64, len: WaveLength, cur: MeanCurrent, n: Option<usize>) -> StreamFunctionWave {
    StreamFunctionWave::solve(
        h,
        d,
        len,
        cur,
        &StreamFunctionParams {
            modes: n,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn stream_function_reproduces_fentons_test_case() {
    // Fenton program, Solution(Fourier).res: H/d = 0.2, T sqrt(g/d) = 3, zero Eulerian current,
    // N = 20: kd = 3.8021, L/d = 1.6526, c sqrt(k/g) = 1.0741, Stokes current 0.0166,
    // Q = 4.0208, R = 4.3790 (g, k units), B_1..B_3 = 3.3379590e-1, 1.0903272e-2, 1.4006866e-3.
    // REFERENCES.md 4.2 gives the same kd, L/d, c/sqrt(gd) = 0.5509.
    let d = 1.0;
    let t = 3.0 / (GRAVITY_M_S2 / d).sqrt();
    let w = sf(
        0.2,
        d,
        WaveLength::Period(t),
        MeanCurrent::Eulerian(0.0),
        Some(20),
    );
    let k = w.k_per_m;
    let vs = (GRAVITY_M_S2 / k).sqrt();
    assert!((k * d - 3.8021).abs() < 6e-5, "kd {}", k * d);
    assert!((w.wavelength_m / d - 1.6526).abs() < 6e-5);
    assert!((w.celerity_m_s / (GRAVITY_M_S2 * d).sqrt() - 0.5509).abs() < 6e-5);
    assert!((w.celerity_m_s / vs - 1.0741).abs() < 6e-5);
    assert!((w.mass_transport_m_s / vs - 0.0166).abs() < 6e-5);
    assert!((w.volume_flux_m2_s * k / vs - 4.0208).abs() < 6e-5);
    assert!((w.bernoulli_m2_s2 * k / GRAVITY_M_S2 - 4.3790).abs() < 6e-5);
    for (b, want) in w.b.iter().zip([3.3379590e-1, 1.0903272e-2, 1.4006866e-3]) {
        assert!(rel(*b, want) < 1e-6, "B = {b} vs {want}");
    }
    assert!(w.eulerian_current_m_s.abs() < 1e-12);
}

#[test]
fn stream_function_whangamata_matches_references() {
    // REFERENCES.md 4.3 (its author's own Fourier solver, N = 24-48): Eulerian current 0:
    // L 122.056, c 9.1771, trough -0.6221, crest +1.4779; mass transport 0: L 121.120,
    // c 9.1068, trough -0.6255, crest +1.4745. Printed digits as tolerances.
    let e = sf(
        2.1,
        8.5,
        WaveLength::Period(13.3),
        MeanCurrent::Eulerian(0.0),
        None,
    );
    assert!(
        (e.wavelength_m - 122.056).abs() < 6e-4,
        "L {}",
        e.wavelength_m
    );
    assert!(
        (e.celerity_m_s - 9.1771).abs() < 6e-5,
        "c {}",
        e.celerity_m_s
    );
    assert!((e.trough_m + 0.6221).abs() < 6e-5, "trough {}", e.trough_m);
    assert!((e.crest_m - 1.4779).abs() < 6e-5, "crest {}", e.crest_m);
    let m = sf(
        2.1,
        8.5,
        WaveLength::Period(13.3),
        MeanCurrent::MassTransport(0.0),
        None,
    );
    assert!(
        (m.wavelength_m - 121.120).abs() < 6e-4,
        "L {}",
        m.wavelength_m
    );
    assert!(
        (m.celerity_m_s - 9.1068).abs() < 6e-5,
        "c {}",
        m.celerity_m_s
    );
    assert!((m.trough_m + 0.6255).abs() < 6e-5);
    assert!((m.crest_m - 1.4745).abs() < 6e-5);
    // Surface profile, REFERENCES.md 4.3 (Fourier, Eulerian): eta/d at x/L.
    for (xl, eta_d) in [
        (0.0, 0.17387),
        (1.0 / 32.0, 0.16277),
        (1.0 / 16.0, 0.13371),
        (3.0 / 32.0, 0.09587),
        (1.0 / 8.0, 0.05765),
        (3.0 / 16.0, -0.00329),
        (0.25, -0.03967),
        (0.375, -0.06797),
        (0.5, -0.07319),
    ] {
        let got = e.eta(xl * e.wavelength_m, 0.0) / 8.5;
        assert!((got - eta_d).abs() < 6e-6, "x/L {xl}: {got} vs {eta_d}");
    }
    assert!(e.warnings.is_empty(), "{:?}", e.warnings);
}

#[test]
fn stream_function_tends_to_linear_theory() {
    // H/d = 1e-6: c and L within O((kH)^2) of Airy (BRIEF eq. 1), over shallow to deep. The
    // second-order (Stokes) correction to u scales with the Ursell number: 4e-3 at H/d = 1e-4 for
    // T = 20 s on 1 m (U = 0.4), so the height here is 1e-6 d (U = 0.004, correction ~5e-5).
    for (t, d) in [(20.0, 1.0), (3.0, 2.0), (1.5, 10.0)] {
        let lin = linear_wave(t, d).unwrap();
        let w = sf(
            1e-6 * d,
            d,
            WaveLength::Period(t),
            MeanCurrent::Eulerian(0.0),
            None,
        );
        assert!(rel(w.celerity_m_s, lin.celerity_m_s) < 1e-6, "T {t} d {d}");
        assert!(rel(w.wavelength_m, lin.wavelength_m) < 1e-6);
        // u at the surface crest ~ a omega coth(kh).
        let a = 0.5e-6 * d;
        let om = 2.0 * std::f64::consts::PI / t;
        let u = w.velocity(0.0, 0.0, 0.0).0;
        assert!(rel(u, a * om / (lin.kh).tanh()) < 1e-3, "u {u}");
    }
}

#[test]
fn stream_function_kinematics_satisfy_bernoulli_and_continuity() {
    // A high wave, 90 % of H_max, on the study's tank (L = 2 m, d = 0.3 m): the surface pressure
    // between the collocation nodes is the Fourier truncation error, which falls fast with N;
    // the velocity field is divergence-free (central differences, h = 1e-5 m).
    let hmax = fenton_max_relative_height(2.0 / 0.3) * 0.3;
    let scale = GRAVITY_M_S2 * 0.3;
    let mut worst = Vec::new();
    for n in [None, Some(48)] {
        let w = sf(
            0.9 * hmax,
            0.3,
            WaveLength::Wavelength(2.0),
            MeanCurrent::MassTransport(0.0),
            n,
        );
        assert!(rel(w.wavelength_m, 2.0) < 1e-14);
        let mut p_max: f64 = 0.0;
        for i in 0..50 {
            let x = 2.0 * (i as f64 + 0.37) / 50.0;
            let eta = w.eta(x, 0.0);
            p_max = p_max.max((w.pressure_over_density(x, eta, 0.0) / scale).abs());
            let z = 0.5 * (eta - 0.3);
            let h = 1e-5;
            let dudx = (w.velocity(x + h, z, 0.0).0 - w.velocity(x - h, z, 0.0).0) / (2.0 * h);
            let dwdz = (w.velocity(x, z + h, 0.0).1 - w.velocity(x, z - h, 0.0).1) / (2.0 * h);
            assert!(
                (dudx + dwdz).abs() < 1e-6 * (1.0 + dudx.abs()),
                "div {}",
                dudx + dwdz
            );
        }
        // Mass transport zero as asked.
        assert!(w.mass_transport_m_s.abs() < 1e-12);
        eprintln!(
            "N = {}: max |p|/(rho g d) at the surface between nodes {p_max:e}",
            w.modes
        );
        worst.push(p_max);
    }
    assert!(worst[0] < 3e-5, "{worst:?}");
    assert!(worst[1] < 0.1 * worst[0], "{worst:?}");
}

#[test]
fn stream_function_refuses_waves_above_the_breaking_limit() {
    let r = StreamFunctionWave::solve(
        0.29,
        0.3,
        WaveLength::Wavelength(2.0),
        MeanCurrent::Eulerian(0.0),
        &StreamFunctionParams::default(),
    );
    assert!(r.is_err());
}

// ---------------------------------------------------------------- solitary and Goring

#[test]
fn solitary_celerities_match_references_md() {
    // REFERENCES.md 3.4 table: c_B = sqrt(g(h+H)) and c_Grimshaw for (H, h).
    for (h_, d, cb, cg) in [
        (0.10, 1.00, 3.284966, 3.284155),
        (0.30, 1.00, 3.571134, 3.563356),
        (0.05, 0.14, 1.365247, 1.361051),
        (0.00555, 0.30, 1.731313, 1.731298),
        (0.045, 0.15, 1.383094, 1.380082),
    ] {
        let w1 = SolitaryWave::new(h_, d, SolitaryOrder::First).unwrap();
        let w3 = SolitaryWave::new(h_, d, SolitaryOrder::Third).unwrap();
        assert!((w1.celerity_m_s - cb).abs() < 6e-7, "{}", w1.celerity_m_s);
        assert!((w3.celerity_m_s - cg).abs() < 6e-7, "{}", w3.celerity_m_s);
    }
}

#[test]
fn grimshaw_kinematics_satisfy_the_free_surface_conditions_to_fourth_order() {
    // REFERENCES.md 3.3: the third-order set satisfies the dynamic condition with residuals
    // scaling as ε^4 (8.9e-5 at ε = 0.08, 1.3e-3 at 0.16, in units of g h). Check the scaling
    // and the kinematic condition w = (u - c) d eta/dx at the surface.
    let mut res = Vec::new();
    for eps in [0.04, 0.08] {
        let w = SolitaryWave::new(eps, 1.0, SolitaryOrder::Third).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..80 {
            let x = -8.0 + 0.2 * i as f64;
            let eta = w.eta(x, 0.0);
            worst = worst.max((w.pressure_over_density(x, eta, 0.0) / GRAVITY_M_S2).abs());
            let h = 1e-5;
            let deta = (w.eta(x + h, 0.0) - w.eta(x - h, 0.0)) / (2.0 * h);
            let (u, ww) = w.velocity(x, eta, 0.0);
            let kin = (ww - (u - w.celerity_m_s) * deta) / GRAVITY_M_S2.sqrt();
            assert!(
                kin.abs() < 3.0 * eps.powi(4),
                "eps {eps} x {x}: kinematic {kin}"
            );
        }
        res.push(worst);
    }
    let order = (res[1] / res[0]).log2();
    assert!(order > 3.5, "dynamic residual order {order} ({res:?})");
    assert!(res[1] < 2e-4, "{res:?}");
}

#[test]
fn goring_solitary_paddle_matches_references_md() {
    // REFERENCES.md 3.4 (S, T_gen) and mpmath (waves_reference.py) for X(t).
    for (h_, d, s, tg) in [
        (0.10, 1.00, 0.730297, 8.670280),
        (0.30, 1.00, 1.264911, 4.840792),
        (0.05, 0.14, 0.193218, 1.647366),
        (0.00555, 0.30, 0.094234, 11.234452),
        (0.045, 0.15, 0.189737, 1.874831),
    ] {
        let p = SolitaryPaddle::new(h_, d).unwrap();
        assert!((p.stroke_m - s).abs() < 6e-7);
        assert!((p.stroke_m - (16.0 * h_ * d / 3.0).sqrt()).abs() < 1e-15);
        assert!((p.duration_s - tg).abs() < 6e-6, "{}", p.duration_s);
    }
    let p = SolitaryPaddle::new(0.1, 1.0).unwrap();
    assert!((p.t0_s - 4.33514001814534).abs() < 1e-12);
    for (dt, x, u) in [
        (-3.25136, -0.362592136700861, 0.00457682095163553),
        (-1.08379, -0.262125897963656, 0.151854120077683),
        (2.16757, 0.347692142483234, 0.0303739032991402),
    ] {
        assert!((p.position_m(p.t0_s + dt) - x).abs() < 1e-13);
        assert!((p.velocity_m_s(p.t0_s + dt) - u).abs() < 1e-13);
    }
    assert!((p.velocity_m_s(p.t0_s) - 0.298633).abs() < 1e-6);
    // The velocity is the derivative of the position.
    for i in 0..50 {
        let t = p.duration_s * i as f64 / 50.0;
        let h = 1e-5;
        let fd = (p.position_m(t + h) - p.position_m(t - h)) / (2.0 * h);
        assert!((fd - p.velocity_m_s(t)).abs() < 1e-8);
    }
}

#[test]
fn goring_generic_paddle_reproduces_the_solitary_solution() {
    // RK4 on dX/dt = c eta/(h + eta) for the first-order solitary wave shifted so that its crest
    // reaches x = 0 at t0: the same trajectory as the implicit solution.
    struct Shifted(SolitaryWave, f64);
    impl WaveKinematics for Shifted {
        fn depth_m(&self) -> f64 {
            self.0.depth_m
        }
        fn celerity_m_s(&self) -> f64 {
            self.0.celerity_m_s
        }
        fn eta(&self, x: f64, t: f64) -> f64 {
            self.0.eta(x, t - self.1)
        }
        fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
            self.0.velocity(x, z, t - self.1)
        }
        fn pressure_over_density(&self, x: f64, z: f64, t: f64) -> f64 {
            self.0.pressure_over_density(x, z, t - self.1)
        }
    }
    let p = SolitaryPaddle::new(0.1, 1.0).unwrap();
    let w = Shifted(
        SolitaryWave::new(0.1, 1.0, SolitaryOrder::First).unwrap(),
        p.t0_s,
    );
    let x0 = p.position_m(0.0);
    let tr = paddle_trajectory(&w, x0, p.duration_s, 4000).unwrap();
    // RK4 with dt = 2.2 ms: global error well below 1e-9 m.
    for s in tr.samples.iter().step_by(200) {
        assert!((s.x_m - p.position_m(s.t_s)).abs() < 1e-9, "t {}", s.t_s);
        assert!(
            (s.u_m_s - p.velocity_m_s(s.t_s)).abs() < 1e-9,
            "t {}",
            s.t_s
        );
    }
    assert!((tr.stroke_m - (p.position_m(p.duration_s) - x0)).abs() < 1e-9);
}

#[test]
fn goring_cnoidal_paddle_oscillates_without_drift() {
    // Study tank train alpha = 0.4: over 10 periods the paddle returns to its start each period
    // (zero mean volume flux), with a stroke close to the long-wave estimate
    // integral of c eta/h dt over the positive half.
    let w = CnoidalWave::from_wavelength(
        0.12,
        2.0,
        0.3,
        CnoidalTheory::FirstOrder,
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    let t = w.period_s;
    let tr = paddle_trajectory(&w, 0.0, 10.0 * t, 4000).unwrap();
    for p in 1..=10 {
        let x = tr.samples[400 * p].x_m;
        assert!(x.abs() < 0.02 * tr.stroke_m, "period {p}: X = {x}");
    }
    assert!(
        tr.stroke_m > 0.05 && tr.stroke_m < 0.5,
        "stroke {}",
        tr.stroke_m
    );
}

// ---------------------------------------------------------------- properties

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn prop_elliptic_identities(u in -50.0f64..50.0, lm1 in -15.0f64..0.0) {
        let m1 = 10f64.powf(lm1);
        let j = jacobi_m1(u, m1).unwrap();
        let m = 1.0 - m1;
        prop_assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() < 1e-14);
        prop_assert!((j.dn * j.dn + m * j.sn * j.sn - 1.0).abs() < 1e-14);
        prop_assert!(j.sn.is_finite() && j.cn.is_finite() && j.dn.is_finite());
    }

    #[test]
    fn prop_k_increases_and_e_decreases_with_m(a in 0.0f64..1.0, b in 0.0f64..1.0) {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        prop_assume!(hi - lo > 1e-9);
        prop_assert!(ellipk(lo).unwrap() < ellipk(hi).unwrap());
        prop_assert!(ellipe(lo).unwrap() > ellipe(hi).unwrap());
    }

    #[test]
    fn prop_cnoidal_round_trip(rel_h in 0.01f64..0.6, tnd in 8.0f64..200.0, d in 0.1f64..20.0) {
        // Solve m from (H, T, d), then recompute T = L/c: round trip to 1e-12.
        let t = tnd / (GRAVITY_M_S2 / d).sqrt();
        let w = CnoidalWave::new(rel_h * d, t, d, CnoidalTheory::FirstOrder, MeanCurrent::Eulerian(0.0)).unwrap();
        prop_assert!(w.m.is_finite() && w.wavelength_m.is_finite() && w.celerity_m_s > 0.0);
        prop_assert!(((w.wavelength_m / w.celerity_m_s) / t - 1.0).abs() < 1e-12);
        prop_assert!((w.m + w.m1 - 1.0).abs() < 1e-15);
        // The same m from the wavelength.
        let w2 = CnoidalWave::from_wavelength(rel_h * d, w.wavelength_m, d, CnoidalTheory::FirstOrder, MeanCurrent::Eulerian(0.0)).unwrap();
        prop_assert!((w2.m1 / w.m1 - 1.0).abs() < 1e-8 || (w2.m - w.m).abs() < 1e-13);
        prop_assert!(w.trough_m < 0.0 && w.crest_m > 0.0);
        prop_assert!((w.crest_m - w.trough_m - rel_h * d).abs() < 1e-12 * d);
    }

    #[test]
    fn prop_cnoidal_m_increases_with_period(rel_h in 0.02f64..0.5, tnd in 8.0f64..100.0) {
        let a = CnoidalWave::new(rel_h, tnd / GRAVITY_M_S2.sqrt(), 1.0, CnoidalTheory::FirstOrder, MeanCurrent::Eulerian(0.0)).unwrap();
        let b = CnoidalWave::new(rel_h, 1.1 * tnd / GRAVITY_M_S2.sqrt(), 1.0, CnoidalTheory::FirstOrder, MeanCurrent::Eulerian(0.0)).unwrap();
        prop_assert!(b.m1 < a.m1);
        prop_assert!(b.wavelength_m > a.wavelength_m);
    }

    #[test]
    fn prop_solitary_fields_are_finite(rel_h in 0.001f64..0.75, x in -100.0f64..100.0, y in 0.0f64..1.0) {
        for order in [SolitaryOrder::First, SolitaryOrder::Third] {
            let w = SolitaryWave::new(rel_h, 1.0, order).unwrap();
            let eta = w.eta(x, 0.0);
            let z = -1.0 + y * (1.0 + eta);
            let (u, ww) = w.velocity(x, z, 0.0);
            prop_assert!(eta.is_finite() && u.is_finite() && ww.is_finite());
            prop_assert!(w.pressure_over_density(x, z, 0.0).is_finite());
        }
        // Grimshaw's celerity is below the study's sqrt(g h / (1 - alpha)) (BRIEF section 6).
        let w = SolitaryWave::new(rel_h, 1.0, SolitaryOrder::Third).unwrap();
        prop_assert!(w.celerity_m_s < (GRAVITY_M_S2 / (1.0 - rel_h)).sqrt());
    }
}

#[test]
fn stream_function_over_a_range_of_waves_converges() {
    // No NaN, convergence, and the small-Ursell and deep cases: H from 10 % to 85 % of H_max.
    for (l_d, frac) in [
        (1.0, 0.85),
        (3.0, 0.6),
        (6.67, 0.8),
        (15.0, 0.5),
        (25.0, 0.3),
    ] {
        let d = 1.0;
        let hmax = fenton_max_relative_height(l_d) * d;
        let w = sf(
            frac * hmax,
            d,
            WaveLength::Wavelength(l_d * d),
            MeanCurrent::Eulerian(0.0),
            None,
        );
        assert!(w.celerity_m_s.is_finite() && w.celerity_m_s > 0.0);
        assert!(rel(w.crest_m - w.trough_m, frac * hmax) < 1e-12);
    }
}

// ---------------------------------------------------------------- CLI

#[test]
fn cli_waves_commands_print_the_contract_keys() {
    let o = util::run(&[
        "waves",
        "dispersion",
        "--period",
        "10",
        "--depth",
        "8.5",
        "--json",
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let j = util::json(&o);
    let lin = linear_wave(10.0, 8.5).unwrap();
    assert_eq!(j["k_per_m"].as_f64().unwrap(), lin.k_per_m);
    for k in ["wavelength_m", "celerity_m_s", "group_velocity_m_s"] {
        assert!(j[k].is_f64(), "{k}");
    }

    let o = util::run(&[
        "waves", "cnoidal", "--height", "2.1", "--period", "13.3", "--depth", "8.5", "--json",
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert!((j["m"].as_f64().unwrap() - 0.968909103084967).abs() < 1e-12);
    assert!((j["wavelength_m"].as_f64().unwrap() - 122.00528078972).abs() < 1e-9);
    for k in ["celerity_m_s", "trough_m", "ursell"] {
        assert!(j[k].is_f64(), "{k}");
    }

    let o = util::run(&[
        "waves",
        "streamfunction",
        "--height",
        "2.1",
        "--period",
        "13.3",
        "--depth",
        "8.5",
        "--current",
        "mass-transport",
        "--json",
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert!((j["celerity_m_s"].as_f64().unwrap() - 9.1068).abs() < 6e-5);
    for k in ["wavelength_m", "crest_m", "trough_m"] {
        assert!(j[k].is_f64(), "{k}");
    }

    let o = util::run(&[
        "waves", "solitary", "--height", "0.1", "--depth", "1", "--json",
    ]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let j = util::json(&o);
    assert!((j["celerity_m_s"].as_f64().unwrap() - 3.284155).abs() < 6e-7);
    assert!((j["stroke_m"].as_f64().unwrap() - 0.730297).abs() < 6e-7);
    assert!((j["duration_s"].as_f64().unwrap() - 8.670280).abs() < 6e-6);

    let o = util::run(&["waves", "elliptic", "--u", "-2.5", "--m", "0.3", "--json"]);
    assert!(o.status.success(), "{}", util::stderr(&o));
    let j = util::json(&o);
    // mpmath (elliptic_reference.py): u = -2.5, m = 0.3 (m1 = 0.7).
    assert!((j["sn"].as_f64().unwrap() + 0.77979738517088311534).abs() < 1e-14);
    assert!((j["cn"].as_f64().unwrap() + 0.62603197848085473182).abs() < 1e-14);
    assert!((j["dn"].as_f64().unwrap() - 0.9041984358669262864).abs() < 1e-14);
    for k in ["K", "E"] {
        assert!(j[k].is_f64(), "{k}");
    }
}

#[test]
fn cli_waves_bad_input_exits_2_naming_the_option() {
    for (args, option) in [
        (
            &["waves", "dispersion", "--period", "10", "--depth", "-1"][..],
            "--depth",
        ),
        (
            &["waves", "dispersion", "--period", "0", "--depth", "5"][..],
            "--period",
        ),
        (&["waves", "elliptic", "--u", "1", "--m", "1.5"][..], "--m"),
        (&["waves", "elliptic", "--u", "1", "--m", "-0.1"][..], "--m"),
        (
            &["waves", "solitary", "--height", "1", "--depth", "1"][..],
            "--height",
        ),
        (
            &[
                "waves", "cnoidal", "--height", "2", "--period", "10", "--depth", "1",
            ][..],
            "--height",
        ),
        (
            &[
                "waves",
                "streamfunction",
                "--height",
                "0.1",
                "--period",
                "0",
                "--depth",
                "1",
            ][..],
            "--period",
        ),
        (
            &[
                "waves",
                "streamfunction",
                "--height",
                "0.1",
                "--period",
                "3",
                "--depth",
                "1",
                "--current",
                "x",
            ][..],
            "--current",
        ),
        (
            &[
                "waves", "cnoidal", "--height", "0.1", "--period", "10", "--depth", "1", "--order",
                "7",
            ][..],
            "--order",
        ),
    ] {
        let o = util::run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", util::stderr(&o));
        assert!(
            util::stderr(&o).contains(option),
            "{args:?}: {}",
            util::stderr(&o)
        );
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn cnoidal_kinematics_agree_with_the_stream_function_at_whangamata() {
    // Independent cross-check of two theories on the same wave (H 2.1 m, T 13.3 s, d 8.5 m, zero
    // Eulerian current): Fenton's 5th-order cnoidal surface against the fully nonlinear solution,
    // and its (second-order) velocities and Bernoulli pressure against the exact ones.
    let s = sf(
        2.1,
        8.5,
        WaveLength::Period(13.3),
        MeanCurrent::Eulerian(0.0),
        None,
    );
    let c = CnoidalWave::new(
        2.1,
        13.3,
        8.5,
        CnoidalTheory::Fenton {
            order: 5,
            aitken: false,
        },
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    let f = CnoidalWave::new(
        2.1,
        13.3,
        8.5,
        CnoidalTheory::FirstOrder,
        MeanCurrent::Eulerian(0.0),
    )
    .unwrap();
    let (mut de, mut du, mut dw, mut dp, mut du1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let sgd = (GRAVITY_M_S2 * 8.5).sqrt();
    for i in 0..40 {
        let xl = i as f64 / 40.0;
        de = de.max((c.eta(xl * c.wavelength_m, 0.0) - s.eta(xl * s.wavelength_m, 0.0)).abs());
        for zf in [0.0, 0.5, 0.95] {
            let zc = -8.5 + zf * (8.5 + c.eta(xl * c.wavelength_m, 0.0));
            let zs = -8.5 + zf * (8.5 + s.eta(xl * s.wavelength_m, 0.0));
            let (uc, wc) = c.velocity(xl * c.wavelength_m, zc, 0.0);
            let (us, ws) = s.velocity(xl * s.wavelength_m, zs, 0.0);
            let (u1, _) = f.velocity(xl * f.wavelength_m, zc, 0.0);
            du = du.max((uc - us).abs());
            dw = dw.max((wc - ws).abs());
            du1 = du1.max((u1 - us).abs());
            let pc = c.pressure_over_density(xl * c.wavelength_m, zc, 0.0);
            let ps = s.pressure_over_density(xl * s.wavelength_m, zs, 0.0);
            dp = dp.max((pc - ps).abs() / (GRAVITY_M_S2 * 8.5));
        }
    }
    eprintln!(
        "Whangamata, Fenton 5 vs Fourier: max |d eta| {de:.4} m, |du| {du:.4} m/s, |dw| {dw:.4} m/s, \
         |dp|/(rho g d) {dp:.4}; first-order |du| {du1:.4} m/s (sqrt(gd) = {sgd:.3})"
    );
    // Measured: 0.0003 m, 0.040 m/s, 0.024 m/s, 0.0047, and 0.33 m/s for first order; the
    // bounds leave a factor of about 2 to 3 and still separate the orders.
    assert!(de < 0.001, "eta {de}");
    assert!(du < 0.01 * sgd, "u {du}");
    assert!(dw < 0.005 * sgd, "w {dw}");
    assert!(dp < 0.01, "p {dp}");
    assert!(du1 < 0.05 * sgd, "first-order u {du1}");
}

#[test]
fn stream_function_long_waves_stay_on_the_primary_branch_and_match_fenton_cnoidal() {
    // Regression: T sqrt(g/d) = 40, H/d = 0.3 once converged to a spurious solution with only
    // B_3, B_6, ... non-zero (a wave of length L/3). For such long waves Fenton's 5th-order
    // cnoidal theory (+ Aitken, zero Eulerian current) is accurate, so the two independent
    // methods must agree: measured 1e-5 relative in c at T sqrt(g/d) = 40.
    for (tnd, tol) in [(40.0, 1e-4), (80.0, 1e-3)] {
        let t = tnd / GRAVITY_M_S2.sqrt();
        let s = sf(
            0.3,
            1.0,
            WaveLength::Period(t),
            MeanCurrent::Eulerian(0.0),
            None,
        );
        let c = CnoidalWave::new(
            0.3,
            t,
            1.0,
            CnoidalTheory::Fenton {
                order: 5,
                aitken: true,
            },
            MeanCurrent::Eulerian(0.0),
        )
        .unwrap();
        assert!(s.b[0].abs() > s.b[1].abs(), "B = {:?}", &s.b[..3]);
        assert!(
            rel(s.celerity_m_s, c.celerity_m_s) < tol,
            "T sqrt(g/d) {tnd}: c {} vs cnoidal {}",
            s.celerity_m_s,
            c.celerity_m_s
        );
        assert!(rel(s.wavelength_m, c.wavelength_m) < tol);
    }
}

#[test]
#[ignore]
fn stream_function_sweep_converges_everywhere() {
    // Slow sweep (`cargo test --release -- --ignored`): L/d from 0.5 to 60, H from 5 % to 95 % of
    // Fenton's H_max, both current conditions; every case must converge on the primary branch
    // with a surface-pressure residual that the solver reports and flags honestly.
    let mut worst: f64 = 0.0;
    let mut slowest = (0.0f64, 0.0, 0.0);
    for l_d in [0.5, 1.0, 2.0, 4.0, 7.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0] {
        for frac in [0.05, 0.3, 0.6, 0.8, 0.9, 0.95] {
            for cur in [MeanCurrent::Eulerian(0.0), MeanCurrent::MassTransport(0.0)] {
                let hmax = fenton_max_relative_height(l_d);
                let t0 = std::time::Instant::now();
                let w = StreamFunctionWave::solve(
                    frac * hmax,
                    1.0,
                    WaveLength::Wavelength(l_d),
                    cur,
                    &StreamFunctionParams::default(),
                )
                .unwrap_or_else(|e| panic!("L/d {l_d}, H/Hmax {frac}, {cur:?}: {e}"));
                let dt = t0.elapsed().as_secs_f64();
                if dt > slowest.0 {
                    slowest = (dt, l_d, frac);
                }
                assert!(
                    w.b[0].abs() >= w.b[1].abs() || frac > 0.9,
                    "L/d {l_d} {frac}: {:?}",
                    &w.b[..3]
                );
                let mut p_max: f64 = 0.0;
                for i in 0..64 {
                    let x = l_d * (i as f64 + 0.5) / 64.0;
                    let eta = w.eta(x, 0.0);
                    p_max = p_max.max((w.pressure_over_density(x, eta, 0.0) / GRAVITY_M_S2).abs());
                }
                worst = worst.max(p_max);
                // The solver's own estimate (midpoints) tracks this check within a factor 3.
                assert!(
                    p_max <= 3.0 * w.surface_residual + 1e-12,
                    "{p_max} vs {}",
                    w.surface_residual
                );
                assert_eq!(
                    w.surface_residual > 1e-4,
                    w.warnings
                        .iter()
                        .any(|x| matches!(x, WaveWarning::SurfaceResidual { .. }))
                );
                eprintln!(
                    "L/d {l_d:5} H/Hmax {frac:4} N {:2} steps {:2} it {:3} |p|max {p_max:.1e} {:.3} s {:?}",
                    w.modes, w.height_steps, w.iterations, dt, w.warnings
                );
            }
        }
    }
    // Up to 1.5e-2 rho g d for L/d = 60 at 95 % of H_max with the automatic N = 48 (flagged by
    // the SurfaceResidual warning); below 1e-4 for H <= 0.9 H_max and L/d <= 7.
    eprintln!("worst surface pressure {worst:e}; slowest {slowest:?}");
    assert!(worst < 0.03);
}
