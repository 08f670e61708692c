//! Whose noise it is (issue 17): the default `ml`, which estimates the sensor's and the robot's noise
//! with X, against the same fit given the true noise levels and against Park & Martin, on simulated
//! runs where the robot's noise dominates, the sensor's does, or both are there. Also how well the
//! reported covariance holds: the share of runs whose error falls inside the 95 % ellipsoid (χ²₆ <
//! 12.59) and the median |error| / σ per axis (a Gaussian's is 0.674). The figures in BENCHMARKS.md.
//!
//! `cargo run --release -p handeye --example noise_sources [SEEDS]`
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // an example: a failed unwrap stops it, as it should

use handeye::geometry::log_rotation;
use handeye::{Method, NoiseModel, NoiseSpec, Setup, SimulationConfig, SolveOptions, calibrate, simulate};
use nalgebra::Vector6;

/// χ²₆ at 0.95.
const CHI2_6_95: f64 = 12.592;

struct Tally {
    rot2: f64,
    trans2: f64,
    inside: usize,
    ratios: Vec<f64>,
    robot_rot: f64,
    robot_trans: f64,
    runs: usize,
}

impl Tally {
    fn new() -> Self {
        Tally {
            rot2: 0.0,
            trans2: 0.0,
            inside: 0,
            ratios: vec![],
            robot_rot: 0.0,
            robot_trans: 0.0,
            runs: 0,
        }
    }

    fn add(&mut self, cal: &handeye::Calibration, truth: &handeye::Transform) {
        let d = log_rotation(&(truth.rotation * cal.transform.rotation.transpose()));
        let t = truth.translation - cal.transform.translation;
        let e = Vector6::new(d.x, d.y, d.z, t.x, t.y, t.z);
        self.rot2 += d.norm_squared();
        self.trans2 += t.norm_squared();
        self.runs += 1;
        if let Some(r) = &cal.refinement {
            self.robot_rot += r.noise.robot_rot.to_degrees();
            self.robot_trans += r.noise.robot_trans * 1e3;
            if let Some(u) = &r.uncertainty {
                if u.covariance
                    .try_inverse()
                    .is_some_and(|inv| (e.transpose() * inv * e)[0] < CHI2_6_95)
                {
                    self.inside += 1;
                }
                for k in 0..6 {
                    self.ratios.push(e[k].abs() / u.covariance[(k, k)].sqrt());
                }
            }
        }
    }

    fn rms(&self) -> (f64, f64) {
        let n = self.runs.max(1) as f64;
        ((self.rot2 / n).sqrt().to_degrees(), (self.trans2 / n).sqrt() * 1e3)
    }

    fn median_ratio(&self) -> f64 {
        let mut r = self.ratios.clone();
        r.sort_by(f64::total_cmp);
        r.get(r.len() / 2).copied().unwrap_or(f64::NAN)
    }
}

fn main() {
    let seeds: u64 = std::env::args().nth(1).map_or(100, |s| s.parse().unwrap());
    // (label, sensor °, sensor mm, robot °, robot mm)
    let cases = [
        ("robot 0.1°/0.5 mm, sensor 0.02°/0.1 mm", 0.02, 0.1, 0.1, 0.5),
        ("robot 0.2°/1 mm, sensor 0.05°/0.2 mm", 0.05, 0.2, 0.2, 1.0),
        ("robot 0.05°/0.2 mm, sensor 0.1°/1 mm", 0.1, 1.0, 0.05, 0.2),
        ("sensor 0.1°/1 mm only", 0.1, 1.0, 0.0, 0.0),
        ("sensor 0.2°/2 mm, robot 0.2°/1 mm", 0.2, 2.0, 0.2, 1.0),
    ];
    println!(
        "| setup | noise | stations | default rot [°] | given rot [°] | park rot [°] | default trans [mm] | given trans [mm] | park trans [mm] | default/given | robot as exact rot [°] / trans [mm] | in 95 % (default) | median \\|e\\|/σ | in 95 % (given) | robot noise estimated (mean) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        for &(label, s_rot, s_trans, r_rot, r_trans) in &cases {
            for n in [8usize, 20] {
                let (mut default, mut given, mut park, mut exact) =
                    (Tally::new(), Tally::new(), Tally::new(), Tally::new());
                for seed in 0..seeds {
                    let truth = NoiseModel {
                        sensor_rot: f64::to_radians(s_rot),
                        sensor_trans: s_trans * 1e-3,
                        robot_rot: f64::to_radians(r_rot),
                        robot_trans: r_trans * 1e-3,
                    };
                    let sim = simulate(&SimulationConfig {
                        stations: n,
                        setup,
                        noise: truth,
                        seed,
                        ..Default::default()
                    })
                    .unwrap();
                    let told = SolveOptions {
                        noise: NoiseSpec {
                            sensor_rot: Some(truth.sensor_rot),
                            sensor_trans: Some(truth.sensor_trans),
                            robot_rot: Some(truth.robot_rot),
                            robot_trans: Some(truth.robot_trans),
                        },
                        ..Default::default()
                    };
                    let closed = SolveOptions {
                        method: Method::Park,
                        ..Default::default()
                    };
                    // The default before the robot's noise was estimated: robot poses taken as exact.
                    let robot_exact = SolveOptions {
                        noise: NoiseSpec {
                            robot_rot: Some(0.0),
                            robot_trans: Some(0.0),
                            ..NoiseSpec::default()
                        },
                        ..Default::default()
                    };
                    let (Ok(a), Ok(b), Ok(c), Ok(d)) = (
                        calibrate(&sim.stations, setup, &SolveOptions::default()),
                        calibrate(&sim.stations, setup, &told),
                        calibrate(&sim.stations, setup, &closed),
                        calibrate(&sim.stations, setup, &robot_exact),
                    ) else {
                        continue;
                    };
                    exact.add(&d, &sim.transform);
                    default.add(&a, &sim.transform);
                    given.add(&b, &sim.transform);
                    park.add(&c, &sim.transform);
                }
                let (dr, dt) = default.rms();
                let (gr, gt) = given.rms();
                let (pr, pt) = park.rms();
                let (er, et) = exact.rms();
                let k = default.runs.max(1) as f64;
                println!(
                    "| {setup} | {label} | {n} | {dr:.4} | {gr:.4} | {pr:.4} | {dt:.3} | {gt:.3} | {pt:.3} | {:.3} / {:.3} | {er:.4} / {et:.3} | {:.0} % | {:.3} | {:.0} % | {:.3}° / {:.3} mm |",
                    dr / gr,
                    dt / gt,
                    100.0 * default.inside as f64 / k,
                    default.median_ratio(),
                    100.0 * given.inside as f64 / given.runs.max(1) as f64,
                    default.robot_rot / k,
                    default.robot_trans / k,
                );
            }
        }
    }
}
