//! How often the default pipeline refuses to answer (issue 11), the figures in BENCHMARKS.md:
//! recordings that rotate the wrist about one axis only, which cannot determine X (refused: all of
//! them, we want), and ordinary simulated recordings, which can (refused: none, we want).
//!
//! `cargo run --release -p handeye --example refusals`
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a example: a failed unwrap stops it, as it should

use handeye::{
    HandEyeError, Setup, SigmaLimits, SimulationConfig, SolveOptions, Station, Transform, Undetermined, calibrate,
    simulate,
};
use nalgebra::{Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// A small rotation and shift, σ per axis (radians, metres).
fn noise(rng: &mut ChaCha8Rng, rot: f64, trans: f64) -> Transform {
    let mut g = |s: f64| s * rng.sample::<f64, _>(StandardNormal);
    let r = Vector3::new(g(rot), g(rot), g(rot));
    let t = Vector3::new(g(trans), g(trans), g(trans));
    Transform::new(*Rotation3::new(r).matrix(), t)
}

/// Eye-in-hand stations whose wrist rotates about one gripper axis only (by up to ±60°, moving
/// 30 cm about), the sensor seeing a fixed target with 0.1° / 1 mm noise, the robot's pose with
/// 0.05° / 0.1 mm.
fn one_axis_run(seed: u64, stations: usize) -> (Vec<Station>, Transform) {
    let truth = simulate(&SimulationConfig {
        stations: 3,
        seed,
        ..SimulationConfig::default()
    })
    .expect("valid simulation");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let axis = Unit::new_normalize(Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        1.0,
    ));
    let start = truth.stations[0].base_T_gripper;
    let x = truth.transform;
    let base_t_target = truth.target;
    let run = (0..stations)
        .map(|_| {
            let step = Transform::new(
                *Rotation3::from_axis_angle(&axis, rng.random_range(-1.0..1.0)).matrix(),
                Vector3::new(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.1..0.1),
                ),
            );
            let base_t_gripper = start * step;
            let exact = (base_t_gripper * x).inverse() * base_t_target;
            // The robot's own noise (0.05° / 0.1 mm) keeps its axes from being exactly parallel,
            // as a real recording's never are.
            Station {
                base_T_gripper: base_t_gripper * noise(&mut rng, 0.05f64.to_radians(), 1e-4),
                sensor_T_target: noise(&mut rng, 0.1f64.to_radians(), 1e-3) * exact,
            }
        })
        .collect();
    (run, x)
}

fn main() {
    let limits = SigmaLimits::default();
    let options = SolveOptions::default();
    let (mut refused, mut parallel, mut answered_far) = (0, 0, 0);
    let runs = 200;
    for seed in 0..runs {
        let (stations, x) = one_axis_run(seed, 20);
        match calibrate(&stations, Setup::EyeInHand, &options) {
            Err(HandEyeError::Undetermined(_)) => parallel += 1,
            Err(e) => panic!("seed {seed}: {e}"),
            Ok(cal) => match cal.undetermined(&limits) {
                Some(Undetermined::LargeUncertainty(_)) => refused += 1,
                _ => {
                    if cal.transform.translation_distance(&x) > 5e-3 {
                        answered_far += 1;
                    }
                }
            },
        }
    }
    println!(
        "one-axis recordings (20 stations, sensor 0.1° / 1 mm, robot 0.05° / 0.1 mm): {} of {runs} refused ({parallel} as parallel axes by \
         Theorem 4, {refused} by their uncertainty); answered more than 5 mm off: {answered_far}",
        parallel + refused
    );
    let mut alarms = 0;
    let mut worst = (0.0f64, 0.0f64);
    let ordinary = 1000;
    for seed in 0..ordinary {
        let setup = if seed % 2 == 0 {
            Setup::EyeInHand
        } else {
            Setup::EyeToHand
        };
        let sim = simulate(&SimulationConfig {
            stations: 8 + (seed as usize % 23),
            setup,
            noise: handeye::NoiseModel {
                sensor_rot: 0.2f64.to_radians(),
                sensor_trans: 2e-3,
                ..Default::default()
            },
            seed,
            ..SimulationConfig::default()
        })
        .expect("valid simulation");
        let cal = calibrate(&sim.stations, setup, &options).expect("an ordinary recording solves");
        if cal.undetermined(&limits).is_some() {
            alarms += 1;
        }
        if let Some(u) = cal.refinement.as_ref().and_then(|r| r.uncertainty) {
            worst.0 = worst.0.max(u.rotation_1sigma.max().to_degrees());
            worst.1 = worst.1.max(u.translation_1sigma.max() * 1e3);
        }
    }
    println!(
        "ordinary recordings (8–30 stations, 0.2° / 2 mm, both setups): {alarms} of {ordinary} refused; largest 1σ \
         {:.3}° and {:.2} mm (limits {}° and {} mm)",
        worst.0,
        worst.1,
        limits.rotation.to_degrees(),
        limits.translation * 1e3
    );
}
