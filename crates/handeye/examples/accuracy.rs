//! Accuracy of the default pipeline on simulated runs: the figures in BENCHMARKS.md.
//!
//! `cargo run --release -p handeye --example accuracy`
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a example: a failed unwrap stops it, as it should

use handeye::{Setup, SimulationConfig, SolveOptions, calibrate, simulate};

fn main() {
    let cases = [
        ("clean", 20, 0.0, 0.0, 0.0, 0.0),
        ("clean, 3 stations", 3, 0.0, 0.0, 0.0, 0.0),
        ("sensor 0.1°/1 mm, robot 0.01°/0.1 mm", 20, 0.1, 1.0, 0.01, 0.1),
        ("sensor 0.2°/2 mm, robot 0.01°/0.1 mm", 10, 0.2, 2.0, 0.01, 0.1),
    ];
    println!(
        "| setup | data | stations | seeds | RMS rotation error [deg] | RMS translation error [mm] | max rotation [deg] | max translation [mm] |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for &(label, n, s_rot, s_trans, r_rot, r_trans) in &cases {
            let seeds = 200u64;
            let (mut r2, mut t2, mut rmax, mut tmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for seed in 0..seeds {
                let sim = simulate(&SimulationConfig {
                    stations: n,
                    setup,
                    noise: handeye::NoiseModel {
                        sensor_rot: f64::to_radians(s_rot),
                        sensor_trans: s_trans * 1e-3,
                        robot_rot: f64::to_radians(r_rot),
                        robot_trans: r_trans * 1e-3,
                    },
                    seed,
                    ..Default::default()
                })
                .expect("valid simulation");
                let Ok(cal) = calibrate(&sim.stations, setup, &SolveOptions::default()) else {
                    println!("| {setup} | {label} | {n} | seed {seed} refused |");
                    continue;
                };
                let r = cal.transform.rotation_distance(&sim.transform).to_degrees();
                let t = cal.transform.translation_distance(&sim.transform) * 1e3;
                r2 += r * r;
                t2 += t * t;
                rmax = rmax.max(r);
                tmax = tmax.max(t);
            }
            let k = seeds as f64;
            println!(
                "| {setup} | {label} | {n} | {seeds} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |",
                (r2 / k).sqrt(),
                (t2 / k).sqrt(),
                rmax,
                tmax
            );
        }
    }
}
