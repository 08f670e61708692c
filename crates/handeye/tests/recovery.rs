//! End-to-end properties of `calibrate` on exact and noisy data, both setups. The stations here are
//! built directly from the setup equations, not by `handeye::simulate`, so the two check each other.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::{
    Constraint, HandEyeError, Known, MIN_STATIONS, Setup, SimulationConfig, SolveOptions, Station, Transform,
    Undetermined, Warning, WarningKind, calibrate, simulate,
};
use nalgebra::Vector3;
use proptest::prelude::*;

mod common;
use common::{exact_run, random_rotation, random_transform, rot, station};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn assert_close(got: &Transform, want: &Transform, tol: f64, what: &str) {
    let r = got.rotation_distance(want);
    let t = got.translation_distance(want);
    assert!(r < tol && t < tol, "{what}: off by {r:e} rad and {t:e} m");
}

const SETUPS: [Setup; 2] = [Setup::EyeInHand, Setup::EyeToHand];

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn exact_data_is_recovered(seed in any::<u64>(), n in MIN_STATIONS..25, e2h in any::<bool>()) {
        let setup = if e2h { Setup::EyeToHand } else { Setup::EyeInHand };
        let (stations, x, c) = exact_run(seed, n, setup);
        let cal = calibrate(&stations, setup, &SolveOptions::default()).unwrap();
        assert_close(&cal.transform, &x, 1e-9, "X");
        assert_close(&cal.target, &c, 1e-9, "target");
        prop_assert!(cal.residuals.rms_translation < 1e-9 && cal.residuals.rms_rotation < 1e-9);
        for m in cal.motion_checks.iter() {
            prop_assert!(m.solvability.angle_mismatch.abs() < 1e-9);
            prop_assert!(m.solvability.axial_mismatch.abs() < 1e-9);
        }
    }

    #[test]
    fn row_order_does_not_matter(seed in any::<u64>(), n in 4usize..30) {
        let sim = simulate(&SimulationConfig {
            stations: n, seed, noise: handeye::NoiseModel { sensor_rot: 0.2f64.to_radians(), sensor_trans: 2e-3, ..Default::default() }, ..Default::default()
        }).unwrap();
        let a = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        let mut shuffled = sim.stations.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xabc);
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, rng.random_range(0..=i));
        }
        let b = calibrate(&shuffled, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        assert_close(&a.transform, &b.transform, 1e-9, "shuffled");
    }

    /// Motions with rotation angles at the special values, among random ones: 0 and tiny are left out,
    /// π/2, π − 1e-9 and π are used (the half-turns on the branch the others agree with).
    #[test]
    fn special_motion_angles(seed in any::<u64>(), which in 0usize..5, e2h in any::<bool>()) {
        let setup = if e2h { Setup::EyeToHand } else { Setup::EyeInHand };
        let theta = [0.0, 1e-8, PI / 2.0, PI - 1e-9, PI][which];
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let (mut stations, x, c) = exact_run(seed, 4, setup);
        let k = random_rotation(&mut rng).column(0).into_owned();
        let step = Transform::new(rot(&k, theta), Vector3::new(0.1, -0.2, 0.05));
        // The motion from station 0 to the new one is `step` in the frame the motions are taken in.
        let pose = match setup {
            Setup::EyeInHand => stations[0].base_T_gripper * step,
            Setup::EyeToHand => step.inverse() * stations[0].base_T_gripper,
        };
        stations.push(station(setup, &x, &c, pose));
        let cal = calibrate(&stations, setup, &SolveOptions::default()).unwrap();
        assert_close(&cal.transform, &x, 1e-9, "X");
        let special = cal.motion_checks.iter().find(|m| (m.from, m.to) == (0, 4) || (m.from, m.to) == (4, 0));
        if theta < 1e-3 {
            prop_assert!(special.is_none());
            prop_assert!(cal.motions_left_out >= 1);
        } else {
            let m = special.unwrap();
            prop_assert!((m.angle_a - theta).abs() < 1e-9, "{} vs {}", m.angle_a, theta);
        }
    }

    /// Turns about one axis k with translations: refused without a known value, naming k, and exact
    /// with X's translation along k given; turns about one line (no translation) leave the rotation
    /// about k free too, and are refused whatever is known.
    #[test]
    fn rotations_about_one_axis_need_one_known_value(seed in any::<u64>(), n in MIN_STATIONS..15, e2h in any::<bool>()) {
        let setup = if e2h { Setup::EyeToHand } else { Setup::EyeInHand };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = random_transform(&mut rng, 0.5);
        let c = random_transform(&mut rng, 1.0);
        let k = random_rotation(&mut rng).column(2).into_owned();
        let make = |rng: &mut ChaCha8Rng, moving: bool| -> Vec<Station> {
            (0..n)
                .map(|i| {
                    // Only rotations about k (in base for eye-in-hand ⇒ motions about k in the gripper
                    // frame too, since each A is conjugated by a rotation about k).
                    let r = rot(&k, 0.3 + 0.4 * i as f64);
                    let t = if moving { Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)) } else { Vector3::zeros() };
                    station(setup, &x, &c, Transform::new(r, t))
                })
                .collect()
        };
        let stations = make(&mut rng, true);
        let err = calibrate(&stations, setup, &SolveOptions::default()).unwrap_err();
        let HandEyeError::Undetermined(Undetermined::FreeAlongAxis { axes, .. }) = &err else {
            return Err(TestCaseError::fail(format!("{err}")));
        };
        let motion_axis = Vector3::from(if e2h { axes.axis_base } else { axes.axis_gripper });
        prop_assert!(motion_axis.cross(&k).norm() < 1e-6, "{err}");
        let known = SolveOptions {
            constraint: Some(Constraint { known: Known::SensorPosition(x.translation.into()), sigma: None }),
            ..SolveOptions::default()
        };
        let cal = calibrate(&stations, setup, &known).unwrap();
        prop_assert!(cal.transform.rotation_distance(&x) < 1e-9 && cal.transform.translation_distance(&x) < 1e-9);
        let turning = make(&mut rng, false);
        let err = calibrate(&turning, setup, &known).unwrap_err();
        prop_assert!(matches!(err, HandEyeError::Undetermined(Undetermined::ParallelAxes { .. })), "{err}");
        prop_assert!(err.to_string().contains("parallel"));
    }
}

#[test]
fn near_parallel_axes_solve_with_a_warning() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let x = random_transform(&mut rng, 0.5);
    let c = random_transform(&mut rng, 1.0);
    // Five rotations about z, one about an axis 1.5° off z by a larger angle, so that every motion's
    // axis is within a few degrees of z.
    let tilted = Vector3::new(1.5f64.to_radians().sin(), 0.0, 1.5f64.to_radians().cos());
    let stations: Vec<Station> = (0..6)
        .map(|i| {
            let r = if i == 5 {
                rot(&tilted, 2.8)
            } else {
                rot(&Vector3::z(), 0.5 * i as f64)
            };
            station(
                Setup::EyeInHand,
                &x,
                &c,
                Transform::new(r, Vector3::new(0.1 * i as f64, 0.0, 0.3)),
            )
        })
        .collect();
    let cal = calibrate(&stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
    assert!(
        cal.uniqueness.is_near_parallel() && !cal.uniqueness.is_parallel(),
        "{:?}",
        cal.uniqueness
    );
    assert!(cal.warnings.iter().any(|w| w.kind() == WarningKind::NearParallelAxes));
    assert_close(&cal.transform, &x, 1e-8, "X");
}

#[test]
fn pure_translations_are_refused() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let x = random_transform(&mut rng, 0.5);
    let c = random_transform(&mut rng, 1.0);
    let stations: Vec<Station> = (0..5)
        .map(|i| {
            station(
                Setup::EyeInHand,
                &x,
                &c,
                Transform::new(nalgebra::Matrix3::identity(), Vector3::new(0.1 * i as f64, 0.0, 0.0)),
            )
        })
        .collect();
    let err = calibrate(&stations, Setup::EyeInHand, &SolveOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            HandEyeError::Undetermined(Undetermined::NoRotation { excluded: 10, .. })
        ),
        "{err}"
    );
}

#[test]
fn too_few_stations() {
    let (stations, _, _) = exact_run(1, 2, Setup::EyeInHand);
    assert_eq!(
        calibrate(&stations, Setup::EyeInHand, &SolveOptions::default()).unwrap_err(),
        HandEyeError::TooFewStations { got: 2, need: 3 }
    );
}

/// Found by fuzzing `calibrate`: translations near 1e296 m overflowed to inf mm in the residuals and
/// the report printed them. A translation beyond a kilometre is refused, at its station, by every
/// method.
#[test]
fn absurd_translations_are_refused_at_their_station() {
    let (mut stations, _, _) = exact_run(4, 6, Setup::EyeToHand);
    stations[3].sensor_T_target.translation *= 2e295;
    for method in handeye::Method::ALL {
        let options = SolveOptions {
            method,
            ..SolveOptions::default()
        };
        let err = calibrate(&stations, Setup::EyeToHand, &options).unwrap_err();
        assert!(
            matches!(
                err,
                HandEyeError::AbsurdTranslation {
                    station: 3,
                    side: handeye::PoseSide::Sensor,
                    ..
                }
            ),
            "{method}: {err}"
        );
    }
    // A kilometre exactly is taken (the bound is on the length).
    let (mut stations, _, _) = exact_run(4, 6, Setup::EyeToHand);
    let t = stations[0].base_T_gripper.translation;
    stations[0].base_T_gripper.translation = t / t.norm() * handeye::MAX_TRANSLATION_M;
    assert!(!matches!(
        calibrate(&stations, Setup::EyeToHand, &SolveOptions::default()),
        Err(HandEyeError::AbsurdTranslation { .. })
    ));
}

/// Noise of 0.1° / 1 mm on the sensor gives an answer of that order: the solver is not just exact.
#[test]
fn noisy_runs_are_close() {
    for setup in SETUPS {
        let mut worst = (0.0f64, 0.0f64);
        for seed in 0..20 {
            let sim = simulate(&SimulationConfig {
                stations: 20,
                setup,
                seed,
                noise: handeye::NoiseModel {
                    sensor_rot: f64::to_radians(0.1),
                    sensor_trans: 1.0 * 1e-3,
                    ..Default::default()
                },
                ..Default::default()
            })
            .unwrap();
            let cal = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap();
            worst.0 = worst
                .0
                .max(cal.transform.rotation_distance(&sim.transform).to_degrees());
            worst.1 = worst.1.max(cal.transform.translation_distance(&sim.transform) * 1e3);
        }
        assert!(
            worst.0 < 0.5 && worst.1 < 10.0,
            "{setup}: worst {:.3}° {:.2} mm",
            worst.0,
            worst.1
        );
    }
}

#[test]
fn large_runs_use_a_subset_of_pairs() {
    let (stations, x, _) = exact_run(4, 1200, Setup::EyeInHand);
    let cal = calibrate(
        &stations,
        Setup::EyeInHand,
        &SolveOptions {
            max_motions: 20_000,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!cal.all_pairs);
    assert!(cal.motions_used <= 21_000);
    assert_close(&cal.transform, &x, 1e-9, "X");
}

/// Solving with the wrong setup gives an answer with no other sign of trouble; the warning names
/// the setup that fits.
#[test]
fn the_wrong_setup_is_named() {
    for (truth, asked) in [
        (Setup::EyeToHand, Setup::EyeInHand),
        (Setup::EyeInHand, Setup::EyeToHand),
    ] {
        let sim = simulate(&SimulationConfig {
            stations: 15,
            setup: truth,
            seed: 11,
            noise: handeye::NoiseModel {
                sensor_rot: f64::to_radians(0.1),
                sensor_trans: 1.0 * 1e-3,
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
        let wrong = calibrate(&sim.stations, asked, &SolveOptions::default()).unwrap();
        let w = wrong.warnings.iter().find(|w| w.kind() == WarningKind::SetupMismatch);
        assert!(
            matches!(w, Some(Warning::SetupMismatch { asked: a, fits, asked_residuals, fits_residuals })
                if *a == asked && *fits == truth && fits_residuals.translation < 0.25 * asked_residuals.translation),
            "{truth}: {:?}",
            wrong.warnings
        );
        let right = calibrate(&sim.stations, truth, &SolveOptions::default()).unwrap();
        assert!(
            right.warnings.iter().all(|w| w.kind() != WarningKind::SetupMismatch),
            "{:?}",
            right.warnings
        );
    }
}

/// Stations as the `calibrate` fuzz target makes them: a translation and a quaternion each side,
/// the quaternion normalised.
fn fuzzed_stations(raw: &[([f64; 7], [f64; 7])]) -> Vec<Station> {
    let pose = |v: &[f64; 7]| {
        let q = [v[3], v[4], v[5], v[6]];
        let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        Transform::from_quaternion(Vector3::new(v[0], v[1], v[2]), q.map(|x| x / norm)).unwrap()
    };
    raw.iter()
        .map(|(r, s)| Station {
            base_T_gripper: pose(r),
            sensor_T_target: pose(s),
        })
        .collect()
}

/// Found by fuzzing `calibrate` (crash-4c4250c4): stations whose quaternions had one component near
/// 5e83 and the rest subnormal, eye-to-hand, method ml. nalgebra's SVD panicked ("Singular value was
/// NaN") inside Shah's initial guess. Any answer or a refusal is right; a panic is not.
#[test]
#[allow(clippy::excessive_precision)]
fn extreme_quaternion_components_do_not_panic() {
    let raw: [([f64; 7], [f64; 7]); 4] = [
        (
            [
                4.483138506657991e-120,
                3.0442726489993172e-173,
                1.3075051467559279e-163,
                -2.629085172442182e-250,
                1.831982626216173e-309,
                5.256633473058935e83,
                -2.6290851724421977e-250,
            ],
            [
                1.83198665046464e-309,
                -1.1289875402982644e-119,
                2.097115677250873e-163,
                1.3075051467559279e-163,
                1.3075051467559279e-163,
                2.2150708810461168e83,
                -39593726443520.01,
            ],
        ),
        (
            [
                1.3075051467559279e-163,
                1.3075051467559279e-163,
                7.8897326462073e-75,
                5.160214245067694e83,
                1.3075661144651548e-163,
                1.202904735010324e-162,
                1.3075051467579495e-163,
            ],
            [
                1.3075051467559279e-163,
                1.1617773695759677e-119,
                1.3075051467562847e-163,
                1.3075051467559279e-163,
                1.3076321787738799e-163,
                2.2150708810461168e83,
                1.135352641923035e-119,
            ],
        ),
        (
            [
                1.3090374384695437e-163,
                1.2206786331951399e-163,
                1.3075051467559279e-163,
                7.770519659924978e-75,
                7.1627758886e-312,
                5.256633473081297e83,
                1.3075051467638247e-163,
            ],
            [
                1.3075051467559279e-163,
                1.1291025793729464e-119,
                1.3075051467562833e-163,
                1.3075052792426736e-163,
                1.5624686503733339e-161,
                2.5138384902372787e-302,
                5.256633467334351e83,
            ],
        ),
        (
            [
                -3.1897683950625448e-248,
                2.795389786e-314,
                1.2029047350154536e-162,
                1.3075051467559279e-163,
                -2.629085172442182e-250,
                1.83198665046464e-309,
                -0.1240195631980896,
            ],
            [
                -0.12401960784313724,
                -0.12401960784313724,
                -0.12401960784313724,
                -0.12401960784272158,
                -0.12401960784313724,
                -0.12401960784131826,
                1.31063079373046e-163,
            ],
        ),
    ];
    let stations = fuzzed_stations(&raw);
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for method in handeye::Method::ALL {
            let options = SolveOptions {
                method,
                ..SolveOptions::default()
            };
            if let Ok(cal) = calibrate(&stations, setup, &options) {
                assert!(
                    cal.transform
                        .rotation
                        .iter()
                        .chain(cal.transform.translation.iter())
                        .all(|v| v.is_finite())
                );
            }
        }
    }
}

/// Found by fuzzing `calibrate` (crash-c64bc0c7): three stations, eye-to-hand, for which Daniilidis'
/// system is so ill-conditioned that X came out 1.9e155 m away; the residuals overflowed and the
/// report printed `inf mm`. An answer beyond 10,000 km is refused as the method's failure.
#[test]
#[allow(clippy::excessive_precision)]
fn answers_beyond_any_input_are_refused() {
    let raw: [([f64; 7], [f64; 7]); 3] = [
        (
            [
                4.2203142754698327e-303,
                3.0442726489993424e-173,
                1.3075051467559291e-163,
                -2.629085172442182e-250,
                -595821443.5078125,
                6.897728961372477e-307,
                1.3075051467559233e-163,
            ],
            [
                1.3075051467559279e-163,
                1.0857261127214e-311,
                2.0838403022446307e-163,
                1.3075051467559279e-163,
                1.3075051467559279e-163,
                1.6447767315606573e-193,
                -68741562368.00188,
            ],
        ),
        (
            [
                2.010289279597738e-163,
                1.220678633104167e-163,
                4.1883743218959084e-308,
                5.45352918405e-312,
                8.86e-321,
                -1.1199501917892943e-77,
                0.12401960784313724,
            ],
            [
                -5.977060821724023e-250,
                1.586346001252163e-161,
                2.513836265178009e-302,
                -570425534.0,
                4.111512472154e-312,
                1.20157e-319,
                1.807872510037101e-308,
            ],
        ),
        (
            [
                1.3075111319788565e-163,
                1.307503821888471e-163,
                1.3075051467559279e-163,
                -3.168568948738506e-248,
                4.614795360020069e-303,
                5.256633467334351e83,
                1.3075051467579495e-163,
            ],
            [
                1.3075052787264502e-163,
                4.1883743550520927e-308,
                1.5863460008569368e-161,
                2.513836265178009e-302,
                -570425534.0,
                1.565117522995e-312,
                4.091738259887332e149,
            ],
        ),
    ];
    let stations = fuzzed_stations(&raw);
    for method in handeye::Method::ALL {
        let options = SolveOptions {
            method,
            ..SolveOptions::default()
        };
        match calibrate(&stations, Setup::EyeToHand, &options) {
            Ok(cal) => {
                assert!(cal.transform.translation.norm() <= 1e7, "{method}");
                assert!(cal.residuals.rms().translation.is_finite(), "{method}");
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    let daniilidis = SolveOptions {
        method: handeye::Method::Daniilidis,
        ..SolveOptions::default()
    };
    assert!(matches!(
        calibrate(&stations, Setup::EyeToHand, &daniilidis),
        Err(HandEyeError::MethodFailed {
            source: handeye::SolverError::AbsurdTranslation,
            ..
        })
    ));
}
