//! Every method, on the same data: exact on clean data in both setups (3 stations included), close on
//! noisy data, and refused alike on degenerate data.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::{
    HandEyeError, Method, MethodNote, Setup, SimulationConfig, SolveOptions, Station, Transform, Undetermined,
    calibrate, calibrate_all, simulate,
};
use nalgebra::Vector3;
use proptest::prelude::*;

mod common;
use common::{random_transform, rot, station};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn with(method: Method) -> SolveOptions {
    SolveOptions {
        method,
        ..Default::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_method_is_exact_on_clean_data(seed in any::<u64>(), n in 3usize..12, e2h in any::<bool>()) {
        let setup = if e2h { Setup::EyeToHand } else { Setup::EyeInHand };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = random_transform(&mut rng, 0.5);
        let c = random_transform(&mut rng, 1.0);
        let stations: Vec<Station> = (0..n).map(|_| station(setup, &x, &c, random_transform(&mut rng, 1.0))).collect();
        for (method, result) in calibrate_all(&stations, setup, &SolveOptions::default()).unwrap() {
            let cal = result.unwrap();
            prop_assert_eq!(cal.method, method);
            let (r, t) = (cal.transform.rotation_distance(&x), cal.transform.translation_distance(&x));
            prop_assert!(r < 1e-9 && t < 1e-9, "{}: {r:e} rad, {t:e} m", cal.method);
            let (r, t) = (cal.target.rotation_distance(&c), cal.target.translation_distance(&c));
            prop_assert!(r < 1e-9 && t < 1e-9, "{} target: {r:e} rad, {t:e} m", cal.method);
        }
    }
}

#[test]
fn every_method_is_exact_on_three_simulated_stations() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for seed in 0..40 {
            let sim = simulate(&SimulationConfig {
                stations: 3,
                setup,
                seed,
                ..Default::default()
            })
            .unwrap();
            for method in Method::ALL {
                let cal = calibrate(&sim.stations, setup, &with(method)).unwrap();
                let r = cal.transform.rotation_distance(&sim.transform);
                let t = cal.transform.translation_distance(&sim.transform);
                assert!(r < 1e-9 && t < 1e-9, "{method} {setup} seed {seed}: {r:e} rad {t:e} m");
            }
        }
    }
}

/// Tsai's tan(θ/2) is infinite at θ_X = 180°; the method must still be exact there, and say what it did.
#[test]
fn tsai_near_a_half_turn_mounting() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for angle in [std::f64::consts::PI, std::f64::consts::PI - 1e-6, 2.5] {
        let x = Transform::new(
            rot(&Vector3::new(0.2, 0.9, -0.4).normalize(), angle),
            Vector3::new(0.1, 0.0, 0.05),
        );
        let c = random_transform(&mut rng, 1.0);
        let stations: Vec<Station> = (0..8)
            .map(|_| station(Setup::EyeInHand, &x, &c, random_transform(&mut rng, 1.0)))
            .collect();
        let cal = calibrate(&stations, Setup::EyeInHand, &with(Method::Tsai)).unwrap();
        assert!(cal.transform.rotation_distance(&x) < 1e-9 && cal.transform.translation_distance(&x) < 1e-9);
        assert!(
            cal.method_notes.iter().any(
                |n| matches!(n, MethodNote::TsaiPreRotated { mounting_angle } if (mounting_angle - angle).abs() < 0.01)
            ),
            "{:?}",
            cal.method_notes
        );
    }
}

#[test]
fn noisy_runs_agree_across_methods() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let sim = simulate(&SimulationConfig {
            stations: 20,
            setup,
            seed: 3,
            noise: handeye::NoiseModel {
                sensor_rot: f64::to_radians(0.1),
                sensor_trans: 1.0 * 1e-3,
                robot_rot: f64::to_radians(0.01),
                robot_trans: 0.1 * 1e-3,
            },
            ..Default::default()
        })
        .unwrap();
        for (_, result) in calibrate_all(&sim.stations, setup, &SolveOptions::default()).unwrap() {
            let cal = result.unwrap();
            let r = cal.transform.rotation_distance(&sim.transform).to_degrees();
            let t = cal.transform.translation_distance(&sim.transform) * 1e3;
            assert!(r < 0.5 && t < 8.0, "{} {setup}: {r:.3}° {t:.2} mm", cal.method);
        }
    }
}

#[test]
fn every_method_refuses_parallel_axes_with_the_same_error() {
    // Turns about z with translations: X's rotation is fixed, its translation along z is not, and
    // without a known height every method is refused alike, naming what is free.
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let x = random_transform(&mut rng, 0.5);
    let c = random_transform(&mut rng, 1.0);
    let stations: Vec<Station> = (0..6)
        .map(|i| {
            station(
                Setup::EyeInHand,
                &x,
                &c,
                Transform::new(
                    rot(&Vector3::z(), 0.4 * i as f64),
                    Vector3::new(0.1 * i as f64, 0.2, 0.0),
                ),
            )
        })
        .collect();
    let errors: Vec<HandEyeError> = Method::ALL
        .iter()
        .map(|&m| calibrate(&stations, Setup::EyeInHand, &with(m)).unwrap_err())
        .collect();
    assert!(
        matches!(
            errors[0],
            HandEyeError::Undetermined(Undetermined::FreeAlongAxis { .. })
        ),
        "{}",
        errors[0]
    );
    assert!(errors.iter().all(|e| *e == errors[0]));
    assert_eq!(
        calibrate_all(&stations, Setup::EyeInHand, &SolveOptions::default()).unwrap_err(),
        errors[0]
    );
}

/// Each row of `calibrate_all` is what `calibrate` gives for that method alone — the same motions,
/// the same answer, the same warnings — including where the methods get different motion budgets
/// (`ml` at most 2,000 motions, the others all 4,950 pairs here) and where the wrong setup is asked
/// for, so that every method questions it with its own residuals.
#[test]
fn every_row_of_calibrate_all_is_the_method_alone() {
    let sim = simulate(&SimulationConfig {
        stations: 100,
        setup: Setup::EyeToHand,
        seed: 2,
        noise: handeye::NoiseModel {
            sensor_rot: f64::to_radians(0.1),
            sensor_trans: 1.0 * 1e-3,
            ..Default::default()
        },
        ..Default::default()
    })
    .unwrap();
    let options = SolveOptions::default();
    for setup in [Setup::EyeToHand, Setup::EyeInHand] {
        let rows = calibrate_all(&sim.stations, setup, &options).unwrap();
        assert_eq!(rows.iter().map(|r| r.0).collect::<Vec<_>>(), Method::ALL);
        for (method, row) in rows {
            let alone = calibrate(&sim.stations, setup, &with(method));
            assert_eq!(row, alone, "{setup} {method}");
            let cal = row.unwrap();
            let expected = if method == Method::Ml { 2000 } else { 4950 };
            assert_eq!(cal.motions_used + cal.motions_left_out, expected, "{method}");
            let questioned = cal
                .warnings
                .iter()
                .any(|w| w.kind() == handeye::WarningKind::SetupMismatch);
            assert_eq!(questioned, setup == Setup::EyeInHand, "{setup} {method}");
        }
    }
}
