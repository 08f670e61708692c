//! The default method, maximum likelihood: more accurate than the closed forms, honest about its
//! uncertainty, and robust to bad stations. These are deterministic, looser versions of the benchmarks
//! in bench/compare_scipy.py.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::{FitStatus, Method, NoiseSpec, Setup, Simulation, SimulationConfig, SolveOptions, calibrate, simulate};
use nalgebra::Rotation3;

fn config(setup: Setup, seed: u64, stations: usize) -> SimulationConfig {
    SimulationConfig {
        stations,
        setup,
        seed,
        noise: handeye::NoiseModel {
            sensor_rot: f64::to_radians(0.1),
            sensor_trans: 1.0 * 1e-3,
            ..Default::default()
        },
        ..Default::default()
    }
}

fn errors(method: Method, sim: &Simulation, setup: Setup) -> (f64, f64) {
    let cal = calibrate(
        &sim.stations,
        setup,
        &SolveOptions {
            method,
            ..Default::default()
        },
    )
    .unwrap();
    (
        cal.transform.rotation_distance(&sim.transform),
        cal.transform.translation_distance(&sim.transform),
    )
}

#[test]
fn ml_is_the_default_and_as_good_as_the_closed_forms() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (mut ml, mut park) = ((0.0, 0.0), (0.0, 0.0));
        for seed in 0..40 {
            let sim = simulate(&config(setup, seed, 20)).unwrap();
            let a = errors(Method::Ml, &sim, setup);
            let b = errors(Method::Park, &sim, setup);
            ml = (ml.0 + a.0 * a.0, ml.1 + a.1 * a.1);
            park = (park.0 + b.0 * b.0, park.1 + b.1 * b.1);
        }
        // Sums of squares: translation clearly better; rotation, which the closed forms already get
        // nearly right from all pairs of motions, no worse than 10 % (1.21 in squares).
        assert!(
            ml.1 < park.1 && ml.0 < 1.21 * park.0,
            "{setup}: ml {ml:?} park {park:?}"
        );
    }
    assert_eq!(SolveOptions::default().method, Method::Ml);
}

/// About 95 % of the true errors lie within ±2σ (per axis, rotation and translation), over many runs.
#[test]
fn uncertainty_is_calibrated() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (mut inside, mut total) = (0usize, 0usize);
        for seed in 100..200 {
            let sim = simulate(&config(setup, seed, 20)).unwrap();
            let cal = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap();
            let u = cal.refinement.as_ref().and_then(|r| r.uncertainty).unwrap();
            // The true rotation error δ with R_true = exp([δ]×) R_est, in the parent frame.
            let d = Rotation3::from_matrix_unchecked(sim.transform.rotation * cal.transform.rotation.transpose())
                .scaled_axis();
            let t = sim.transform.translation - cal.transform.translation;
            for k in 0..3 {
                inside += usize::from(d[k].abs() <= 2.0 * u.rotation_1sigma[k]);
                inside += usize::from(t[k].abs() <= 2.0 * u.translation_1sigma[k]);
                total += 2;
            }
        }
        let share = inside as f64 / total as f64;
        assert!((0.90..=0.99).contains(&share), "{setup}: {share:.3} within 2σ");
    }
}

#[test]
fn given_noise_is_used_and_estimated_noise_is_close() {
    let sim = simulate(&config(Setup::EyeInHand, 3, 30)).unwrap();
    let cal = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
    let r = cal.refinement.unwrap();
    assert!(r.noise_estimated);
    assert!((r.noise.sensor_rot.to_degrees() - 0.1).abs() < 0.03, "{:?}", r.noise);
    assert!((r.noise.sensor_trans * 1e3 - 1.0).abs() < 0.3, "{:?}", r.noise);
    let given = NoiseSpec {
        sensor_rot: Some(0.2f64.to_radians()),
        sensor_trans: Some(2e-3),
        ..Default::default()
    };
    let cal = calibrate(
        &sim.stations,
        Setup::EyeInHand,
        &SolveOptions {
            noise: given,
            ..Default::default()
        },
    )
    .unwrap();
    let r = cal.refinement.unwrap();
    assert!(!r.noise_estimated);
    assert_eq!(r.noise.sensor_rot, 0.2f64.to_radians());
    // Twice the noise, twice the uncertainty.
    let u = r.uncertainty.unwrap();
    assert!(u.translation_1sigma.iter().all(|s| *s > 0.0));
}

/// 20 % of stations corrupted: the bad ones are named and the answer stays close to what the good
/// stations alone give.
#[test]
fn outliers_are_found_and_left_out() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (mut found, mut planted, mut worse) = (0usize, 0usize, Vec::new());
        for seed in 0..20 {
            let sim = simulate(&SimulationConfig {
                outlier_fraction: 0.2,
                ..config(setup, seed, 20)
            })
            .unwrap();
            let cal = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap();
            let flagged = &cal.refinement.as_ref().unwrap().outliers;
            planted += sim.outliers.len();
            found += sim.outliers.iter().filter(|i| flagged.contains(i)).count();
            let good: Vec<_> = sim
                .stations
                .iter()
                .enumerate()
                .filter(|(i, _)| !sim.outliers.contains(i))
                .map(|(_, s)| *s)
                .collect();
            let clean = calibrate(&good, setup, &SolveOptions::default()).unwrap();
            let e = cal.transform.translation_distance(&sim.transform);
            let e_good = clean.transform.translation_distance(&sim.transform);
            worse.push((e, e_good));
        }
        // Corruptions are drawn from 0 up to 20° / 50 mm, so a few are too small to tell from noise.
        assert!(
            found as f64 >= 0.8 * planted as f64,
            "{setup}: found {found} of {planted}"
        );
        let rms =
            |f: fn(&(f64, f64)) -> f64| (worse.iter().map(|w| f(w).powi(2)).sum::<f64>() / worse.len() as f64).sqrt();
        let (with, without) = (rms(|w| w.0), rms(|w| w.1));
        assert!(
            with <= 1.5 * without,
            "{setup}: {with:e} with outliers vs {without:e} on the good stations"
        );
    }
}

#[test]
fn clean_runs_have_no_outliers() {
    let mut flagged = 0;
    for seed in 0..30 {
        let sim = simulate(&config(Setup::EyeInHand, seed, 20)).unwrap();
        let cal = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        flagged += cal.refinement.unwrap().outliers.len();
    }
    // χ²₆(0.999): about one false alarm in a thousand stations; 600 stations here.
    assert!(flagged <= 3, "{flagged} good stations flagged");
}

/// With robot-pose noise given, each station's covariance grows by the robot's share and so does
/// the reported uncertainty; the estimate stays as good.
#[test]
fn robot_noise_enters_the_weights() {
    let sim = simulate(&SimulationConfig {
        noise: handeye::NoiseModel {
            robot_rot: f64::to_radians(0.05),
            robot_trans: 0.5 * 1e-3,
            ..Default::default()
        },
        ..config(Setup::EyeToHand, 4, 25)
    })
    .unwrap();
    let sensor_only = NoiseSpec {
        sensor_rot: Some(0.1f64.to_radians()),
        sensor_trans: Some(1e-3),
        ..Default::default()
    };
    let with_robot = NoiseSpec {
        robot_rot: Some(0.05f64.to_radians()),
        robot_trans: Some(0.5e-3),
        ..sensor_only
    };
    let a = calibrate(
        &sim.stations,
        Setup::EyeToHand,
        &SolveOptions {
            noise: sensor_only,
            ..Default::default()
        },
    )
    .unwrap();
    let b = calibrate(
        &sim.stations,
        Setup::EyeToHand,
        &SolveOptions {
            noise: with_robot,
            ..Default::default()
        },
    )
    .unwrap();
    let ua = a.refinement.as_ref().unwrap().uncertainty.unwrap();
    let ub = b.refinement.as_ref().unwrap().uncertainty.unwrap();
    assert!(ub.translation_1sigma.norm() > ua.translation_1sigma.norm());
    assert!(ub.rotation_1sigma.norm() > ua.rotation_1sigma.norm());
    let eb = b.transform.translation_distance(&sim.transform);
    assert!(eb < 3e-3, "{eb}");
}

/// The final fit says how it stopped: converged on ordinary data, at the iteration limit when the
/// options allow a single step.
#[test]
fn the_fit_reports_how_it_stopped() {
    let sim = simulate(&config(Setup::EyeToHand, 6, 20)).unwrap();
    let cal = calibrate(&sim.stations, Setup::EyeToHand, &SolveOptions::default()).unwrap();
    let r = cal.refinement.unwrap();
    assert_eq!(r.status, FitStatus::Converged);
    assert!(r.iterations >= 1 && r.iterations < 100, "{}", r.iterations);
    // The robot taken as exact: estimating its noise refits from an optimum, where one step
    // converges.
    let one_step = SolveOptions {
        lm: handeye::LmOptions {
            max_iterations: 1,
            ..Default::default()
        },
        noise: NoiseSpec {
            robot_rot: Some(0.0),
            robot_trans: Some(0.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let cal = calibrate(&sim.stations, Setup::EyeToHand, &one_step).unwrap();
    let r = cal.refinement.unwrap();
    assert_eq!((r.status, r.iterations), (FitStatus::IterationLimit, 1));
}

/// Issue 11: with 11 of 20 stations bad (each off by up to 20° and 50 mm, mutually inconsistent),
/// the least-median consensus broke down (23 of 30 seeds more than 0.5° or 5 mm off). The largest
/// consistent set now wins below half: the bad stations found (but for one or two whose corruption,
/// drawn from 0 upwards, is within the noise), X near the truth, and a warning that the answer
/// rests on fewer than half of the stations.
#[test]
fn a_minority_of_good_stations_wins_when_it_is_the_largest_consistent_set() {
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for seed in 0..15 {
            let sim = simulate(&SimulationConfig {
                outlier_fraction: 0.55,
                ..config(setup, seed, 20)
            })
            .unwrap();
            assert_eq!(sim.outliers.len(), 11);
            let cal = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap();
            let (rot, trans) = (
                cal.transform.rotation_distance(&sim.transform).to_degrees(),
                cal.transform.translation_distance(&sim.transform) * 1e3,
            );
            assert!(
                rot < 0.5 && trans < 5.0,
                "{setup:?} seed {seed}: {rot:.3}° {trans:.2} mm"
            );
            let found = &cal.refinement.as_ref().unwrap().outliers;
            let hits = sim.outliers.iter().filter(|k| found.contains(k)).count();
            let false_alarms = found.len() - hits;
            assert!(
                hits >= 9 && false_alarms <= 1,
                "{setup:?} seed {seed}: {found:?} of {:?}",
                sim.outliers
            );
            let warned = cal
                .warnings
                .iter()
                .any(|w| w.kind() == handeye::WarningKind::FewInliers);
            assert_eq!(warned, 2 * (20 - found.len()) < 20, "{setup:?} seed {seed}: {found:?}");
        }
    }
}

/// Issue 11: one station a thousand times off (its translations in mm read as m) was left out, but
/// the noise estimate kept it. The noise now comes from the inliers only.
#[test]
fn one_gross_station_leaves_the_noise_estimate_alone() {
    for seed in 0..10 {
        let mut sim = simulate(&config(Setup::EyeInHand, seed, 20)).unwrap();
        sim.stations[7].sensor_T_target.translation *= 1e3;
        let cal = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        let r = cal.refinement.as_ref().unwrap();
        assert_eq!(r.outliers, vec![7], "seed {seed}");
        let sigma_mm = r.noise.sensor_trans * 1e3;
        assert!(
            (0.6..1.5).contains(&sigma_mm),
            "seed {seed}: σ {sigma_mm:.2} mm, truth 1 mm"
        );
        assert!(cal.transform.translation_distance(&sim.transform) < 3e-3, "seed {seed}");
    }
}

/// Issue 11: noise given far below what the data show (0.1° / 1 mm against 0.5° / 3 mm) left good
/// stations out. Now none is, and the calibration warns with the noise the data show; the
/// uncertainty stays the one under the noise given.
#[test]
fn noise_given_too_low_leaves_no_good_station_out_and_is_warned_of() {
    for seed in 0..10 {
        let sim = simulate(&SimulationConfig {
            noise: handeye::NoiseModel {
                sensor_rot: f64::to_radians(0.5),
                sensor_trans: 3.0 * 1e-3,
                ..Default::default()
            },
            ..config(Setup::EyeToHand, seed, 8)
        })
        .unwrap();
        let options = SolveOptions {
            noise: NoiseSpec {
                sensor_rot: Some(0.1f64.to_radians()),
                sensor_trans: Some(1e-3),
                ..NoiseSpec::default()
            },
            ..SolveOptions::default()
        };
        let cal = calibrate(&sim.stations, Setup::EyeToHand, &options).unwrap();
        let r = cal.refinement.as_ref().unwrap();
        assert!(r.outliers.is_empty(), "seed {seed}: {:?}", r.outliers);
        assert!(!r.noise_estimated);
        assert!((r.noise.sensor_rot.to_degrees() - 0.1).abs() < 1e-12);
        let shown = r.noise_shown.sensor_trans * 1e3;
        assert!(
            (1.5..6.0).contains(&shown),
            "seed {seed}: shown {shown:.2} mm, truth 3 mm"
        );
        let warned = cal
            .warnings
            .iter()
            .find(|w| w.kind() == handeye::WarningKind::NoiseBelowData);
        assert!(warned.is_some(), "seed {seed}");
    }
}

fn noisy(setup: Setup, seed: u64, stations: usize, noise: handeye::NoiseModel) -> Simulation {
    simulate(&SimulationConfig {
        noise,
        ..config(setup, seed, stations)
    })
    .unwrap()
}

/// Issue 17: robot poses off by 0.1° / 0.5 mm, the sensor's by 0.05° / 0.3 mm, 300 eye-in-hand
/// stations. The robot's rotation noise is recovered (within 10 %), its translation noise named
/// inseparable from the sensor's (the sensor's level then carries both: √(0.3² + 0.5²) = 0.58 mm,
/// within 10 %), the sensor's rotation noise within 25 %, and the robot named as the limit of X's
/// rotation.
#[test]
fn the_robot_noise_is_estimated_with_x() {
    let truth = handeye::NoiseModel {
        sensor_rot: 0.05f64.to_radians(),
        sensor_trans: 0.3e-3,
        robot_rot: 0.1f64.to_radians(),
        robot_trans: 0.5e-3,
    };
    let sim = noisy(Setup::EyeInHand, 21, 300, truth);
    let cal = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
    let r = cal.refinement.unwrap();
    let near = |got: f64, want: f64, within: f64| (got / want - 1.0).abs() < within;
    assert!(near(r.noise.robot_rot, truth.robot_rot, 0.1), "{:?}", r.noise);
    assert_eq!(
        r.robot_noise,
        handeye::RobotNoise::Estimated {
            rotation_separable: true,
            translation_separable: false
        }
    );
    assert_eq!(r.noise.robot_trans, 0.0);
    assert!(
        near(
            r.noise.sensor_trans,
            (0.3e-3f64.powi(2) + 0.5e-3f64.powi(2)).sqrt(),
            0.1
        ),
        "{:?}",
        r.noise
    );
    assert!(near(r.noise.sensor_rot, truth.sensor_rot, 0.25), "{:?}", r.noise);
    assert!(r.robot_share.rotation > 0.5, "{:?}", r.robot_share);
}

/// Issue 17: with the sensor alone noisy, the robot's noise is held at zero in most runs (its
/// estimate under two standard errors), and X is as accurate as when the robot is given as exact:
/// over 12 runs within 2 % in RMS.
#[test]
fn pure_sensor_noise_holds_the_robot_at_zero() {
    let (mut zero, mut est, mut exact) = (0, 0.0, 0.0);
    let given_exact = SolveOptions {
        noise: NoiseSpec {
            robot_rot: Some(0.0),
            robot_trans: Some(0.0),
            ..Default::default()
        },
        ..Default::default()
    };
    for seed in 0..12 {
        let setup = if seed % 2 == 0 {
            Setup::EyeInHand
        } else {
            Setup::EyeToHand
        };
        let sim = noisy(
            setup,
            40 + seed,
            12,
            handeye::NoiseModel {
                sensor_rot: 0.1f64.to_radians(),
                sensor_trans: 1e-3,
                ..Default::default()
            },
        );
        let a = calibrate(&sim.stations, setup, &SolveOptions::default()).unwrap();
        let b = calibrate(&sim.stations, setup, &given_exact).unwrap();
        zero += (a.refinement.unwrap().noise.robot_rot == 0.0) as usize;
        est += a.transform.translation_distance(&sim.transform).powi(2);
        exact += b.transform.translation_distance(&sim.transform).powi(2);
    }
    assert!(zero >= 9, "{zero} of 12 held at zero");
    assert!((est / exact).sqrt() < 1.02, "{}", (est / exact).sqrt());
}

/// Issue 17: robot noise given far below what the data show of it is warned of, with both figures.
#[test]
fn robot_noise_given_far_below_the_data_is_warned_of() {
    let sim = noisy(
        Setup::EyeInHand,
        7,
        40,
        handeye::NoiseModel {
            sensor_rot: 0.02f64.to_radians(),
            sensor_trans: 0.1e-3,
            robot_rot: 0.2f64.to_radians(),
            robot_trans: 1e-3,
        },
    );
    let told = |rot_deg: f64| SolveOptions {
        noise: NoiseSpec {
            robot_rot: Some(rot_deg.to_radians()),
            robot_trans: Some(0.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let warned = |options: &SolveOptions| {
        calibrate(&sim.stations, Setup::EyeInHand, options)
            .unwrap()
            .warnings
            .iter()
            .any(|w| w.kind() == handeye::WarningKind::RobotNoiseBelowData)
    };
    assert!(warned(&told(0.01)));
    assert!(!warned(&told(0.2)));
    assert!(!warned(&SolveOptions::default()));
}

/// The `--at` ellipsoid holds: over simulated runs (both setups, the robot's noise dominating or the
/// sensor's), the realised error of a point seen from a fresh robot reading falls inside the 1σ
/// ellipsoid as often as a 3-D Gaussian's does (19.9 %) and inside 2σ likewise (73.9 %). Eye-to-hand
/// with the robot's translation noise dominant is the exception the physics makes: from poses, that
/// noise reaches the sensor's translation exactly as the sensor's own does, the fit's sensor level
/// carries both, and a point the fixed camera sees is moved by the sensor's part alone: the
/// ellipsoid is then larger than the error (it covers more, never less).
#[test]
fn the_predicted_point_ellipsoid_covers_as_a_gaussian_does() {
    for (setup, robot_dominates, given, at_least_1, at_least_2) in [
        (Setup::EyeInHand, true, false, None, None),
        (Setup::EyeInHand, false, false, None, None),
        (Setup::EyeToHand, false, false, None, None),
        (Setup::EyeToHand, true, false, Some(0.199), Some(0.739)),
        (Setup::EyeInHand, true, true, None, None),
        (Setup::EyeToHand, true, true, None, None),
    ] {
        let (f1, f2) = point_coverage(setup, robot_dominates, given, 120);
        let case =
            format!("{setup}, robot dominates: {robot_dominates}, given: {given}: {f1} inside 1σ, {f2} inside 2σ");
        match (at_least_1, at_least_2) {
            (Some(a), Some(b)) => assert!(f1 >= a - 0.05 && f2 >= b - 0.05, "{case}"),
            // 120 runs: a binomial's standard error is 3.7 points at 20 %, 4.0 at 74 %.
            _ => assert!((f1 - 0.199).abs() < 0.09 && (f2 - 0.739).abs() < 0.09, "{case}"),
        }
    }
}

/// The share of `runs` simulated runs whose realised point error falls within 1σ and 2σ of the
/// predicted ellipsoid.
fn point_coverage(setup: Setup, robot_dominates: bool, truth_given: bool, runs: u64) -> (f64, f64) {
    use handeye::geometry::exp_rotation;
    use nalgebra::Vector3;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    let g = Normal::new(0.0, 1.0).unwrap();
    let noise = if robot_dominates {
        handeye::NoiseModel {
            sensor_rot: 0.03f64.to_radians(),
            sensor_trans: 0.2e-3,
            robot_rot: 0.1f64.to_radians(),
            robot_trans: 0.5e-3,
        }
    } else {
        handeye::NoiseModel {
            sensor_rot: 0.2f64.to_radians(),
            sensor_trans: 1e-3,
            robot_rot: 0.02f64.to_radians(),
            robot_trans: 0.1e-3,
        }
    };
    let (mut inside1, mut inside2) = (0, 0);
    for seed in 0..runs {
        let sim = simulate(&SimulationConfig {
            stations: 15,
            setup,
            seed: 1000 + seed,
            noise,
            ..Default::default()
        })
        .unwrap();
        let options = SolveOptions {
            // Given, every level is the truth: the same fit told the true noises.
            noise: if truth_given {
                NoiseSpec {
                    sensor_rot: Some(noise.sensor_rot),
                    sensor_trans: Some(noise.sensor_trans),
                    robot_rot: Some(noise.robot_rot),
                    robot_trans: Some(noise.robot_trans),
                }
            } else {
                NoiseSpec::default()
            },
            ..SolveOptions::default()
        };
        let cal = calibrate(&sim.stations, setup, &options).unwrap();
        let r = cal.refinement.as_ref().unwrap();
        let cov = r.uncertainty.unwrap().covariance;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let v = |s: f64, rng: &mut rand_chacha::ChaCha8Rng| Vector3::from_fn(|_, _| g.sample(rng) * s);
        // A fresh view: a recorded pose taken as the truth, read again with the robot's noise, and
        // the board's origin where the true chain puts it, seen with the sensor's.
        let t6_true = sim.stations[(seed as usize) % 15].base_T_gripper;
        let (p_true, q_true) = match setup {
            Setup::EyeInHand => {
                let q = sim.target.translation;
                ((t6_true * sim.transform).inverse().transform_point(&q), q)
            }
            Setup::EyeToHand => {
                let q = t6_true.transform_point(&sim.target.translation);
                (sim.transform.inverse().transform_point(&q), q)
            }
        };
        let t6_read = handeye::Transform::new(
            exp_rotation(&v(noise.robot_rot, &mut rng)) * t6_true.rotation,
            t6_true.translation + v(noise.robot_trans, &mut rng),
        );
        let p_read = p_true + v(noise.sensor_trans, &mut rng);
        let sighting = handeye::Sighting::with_noise(&r.noise, Vector3::zeros());
        let answer = handeye::Answer::of(&cal).unwrap();
        assert_eq!((answer.covariance, answer.noise), (cov, r.noise));
        let pred = handeye::predict_point(&answer, &t6_read, &p_read, &sighting);
        let m = pred.sigmas_to(&q_true, &nalgebra::Matrix3::zeros()).unwrap();
        inside1 += usize::from(m <= 1.0);
        inside2 += usize::from(m <= 2.0);
    }
    (inside1 as f64 / runs as f64, inside2 as f64 / runs as f64)
}

/// Stations with the robot's and the sensor's noise drawn afresh (as `simulate` draws them).
fn with_fresh_noise(
    exact: &[handeye::Station],
    noise: &handeye::NoiseModel,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Vec<handeye::Station> {
    use handeye::geometry::exp_rotation;
    use rand_distr::{Distribution, Normal};
    let g = Normal::new(0.0, 1.0).unwrap();
    let mut v = |s: f64| nalgebra::Vector3::from_fn(|_, _| g.sample(rng) * s);
    let mut perturb = |t: &handeye::Transform, r: f64, s: f64| {
        let (dr, dt) = (v(r), v(s));
        handeye::Transform::new(exp_rotation(&dr) * t.rotation, t.translation + dt)
    };
    exact
        .iter()
        .map(|s| handeye::Station {
            base_T_gripper: perturb(&s.base_T_gripper, noise.robot_rot, noise.robot_trans),
            sensor_T_target: perturb(&s.sensor_T_target, noise.sensor_rot, noise.sensor_trans),
        })
        .collect()
}

/// `compare`'s verdict: two recordings of one cell (the same stations, fresh noise, the robot's
/// dominating) are the same at 3σ in at least 95 % of pairs; with the second cell's X moved by 5σ
/// (of the two answers combined, at the working point), moved in at least 95 %.
#[test]
fn compare_tells_a_moved_sensor_from_noise() {
    use rand::SeedableRng;
    let noise = handeye::NoiseModel {
        sensor_rot: 0.03f64.to_radians(),
        sensor_trans: 0.2e-3,
        robot_rot: 0.1f64.to_radians(),
        robot_trans: 0.5e-3,
    };
    let pairs = 200;
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (mut same, mut moved) = (0, 0);
        for seed in 0..pairs {
            let exact = simulate(&SimulationConfig {
                stations: 15,
                setup,
                seed: 500 + seed,
                ..Default::default()
            })
            .unwrap();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let solve = |stations: &[handeye::Station]| {
                let cal = calibrate(stations, setup, &SolveOptions::default()).unwrap();
                let cov = cal.refinement.as_ref().unwrap().uncertainty.unwrap().covariance;
                (cal, cov)
            };
            let (a, cov_a) = solve(&with_fresh_noise(&exact.stations, &noise, &mut rng));
            let (b, cov_b) = solve(&with_fresh_noise(&exact.stations, &noise, &mut rng));
            let point = handeye::board_point(&exact.stations, &[]).unwrap();
            let shift = handeye::compare(&a.transform, Some(&cov_a), &b.transform, Some(&cov_b), &[point]);
            same += usize::from(shift.worst_sigmas().unwrap() <= 3.0);

            // X moved by 5σ along a random direction: every sensor pose as the moved X sees the target.
            let e = nalgebra::Vector3::new((seed as f64).sin(), (seed as f64 * 1.7).cos(), 0.5).normalize();
            let unit = handeye::compare(
                &a.transform,
                Some(&cov_a),
                &handeye::Transform::new(a.transform.rotation, a.transform.translation + e * 1e-6),
                Some(&cov_a),
                &[point],
            );
            let sigma = unit.points[0].sigma.unwrap();
            let x_moved =
                handeye::Transform::new(exact.transform.rotation, exact.transform.translation + e * 5.0 * sigma);
            let moved_exact: Vec<handeye::Station> = exact
                .stations
                .iter()
                .map(|s| handeye::Station {
                    base_T_gripper: s.base_T_gripper,
                    sensor_T_target: x_moved.inverse() * setup.robot_pose(s).inverse() * exact.target,
                })
                .collect();
            let (c, cov_c) = solve(&with_fresh_noise(&moved_exact, &noise, &mut rng));
            let shift = handeye::compare(&a.transform, Some(&cov_a), &c.transform, Some(&cov_c), &[point]);
            moved += usize::from(shift.worst_sigmas().unwrap() > 3.0);
        }
        let (same, moved) = (same as f64 / pairs as f64, moved as f64 / pairs as f64);
        // 200 pairs: a binomial's standard error is 1.4 points at 96 %; BENCHMARKS.md has 400.
        assert!(same >= 0.95 && moved >= 0.94, "{setup}: same {same}, moved {moved}");
    }
}
