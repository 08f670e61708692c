//! Solve time of `calibrate` on simulated runs: shiu-ahmad at 20, 1,000 and 10,000 stations,
//! every method at 20 stations, the default pipeline (ml) at 20, 1,000 and 100,000 stations, and
//! `calibrate_all` (every method, each as it runs alone) at 20 and 1,000 stations, and the accuracy
//! sections `solve` adds (cross-validation, prediction) at 20 and 1,000, and a SCARA's run with its
//! height given at 20 and 1,000.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a benchmark: a failed unwrap stops it, as it should

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use handeye::{Method, Setup, SimulationConfig, SolveOptions, Station, calibrate, calibrate_all, simulate};
use std::hint::black_box;

fn run(n: usize) -> Vec<Station> {
    simulate(&SimulationConfig {
        stations: n,
        setup: Setup::EyeInHand,
        noise: handeye::NoiseModel {
            sensor_rot: 0.1f64.to_radians(),
            sensor_trans: 1e-3,
            ..Default::default()
        },
        seed: 42,
        ..Default::default()
    })
    .expect("valid simulation")
    .stations
}

fn by_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("calibrate");
    for &n in &[20usize, 1000, 10_000] {
        let stations = run(n);
        if n >= 1000 {
            group.sample_size(10);
        }
        let options = SolveOptions {
            method: Method::ShiuAhmad,
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::new("shiu-ahmad", n), &stations, |b, stations| {
            b.iter(|| calibrate(black_box(stations), Setup::EyeInHand, &options))
        });
    }
    group.finish();
}

fn by_method(c: &mut Criterion) {
    let mut group = c.benchmark_group("method");
    let stations = run(20);
    for method in Method::ALL {
        let options = SolveOptions {
            method,
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::new(method.name(), 20), &stations, |b, stations| {
            b.iter(|| calibrate(black_box(stations), Setup::EyeInHand, &options))
        });
    }
    group.finish();
}

/// The default pipeline (ml): the targets are 1 ms for 20 stations, 50 ms for 1,000, 1 s for 100,000.
fn default_pipeline(c: &mut Criterion) {
    let mut group = c.benchmark_group("default");
    for &n in &[20usize, 1000, 100_000] {
        let stations = run(n);
        if n >= 1000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("ml", n), &stations, |b, stations| {
            b.iter(|| calibrate(black_box(stations), Setup::EyeInHand, &SolveOptions::default()))
        });
    }
    group.finish();
}

/// Every method side by side (`--method all`): the closed forms on all pairs of stations, `ml` on the
/// 2,000 motions it gets alone.
fn every_method(c: &mut Criterion) {
    let mut group = c.benchmark_group("calibrate_all");
    for &n in &[20usize, 1000] {
        let stations = run(n);
        if n >= 1000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("every method", n), &stations, |b, stations| {
            b.iter(|| calibrate_all(black_box(stations), Setup::EyeInHand, &SolveOptions::default()))
        });
    }
    group.finish();
}

/// What `solve` adds to the answer (issue 20): the cross-validation (20 stations: 20 solves; 1,000: ten
/// folds) and the prediction at the board.
fn accuracy(c: &mut Criterion) {
    let mut group = c.benchmark_group("accuracy");
    for &n in &[20usize, 1000] {
        let stations = run(n);
        if n >= 1000 {
            group.sample_size(10);
        }
        let cal = calibrate(&stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        let outliers = cal.refinement.as_ref().unwrap().outliers.clone();
        group.bench_with_input(BenchmarkId::new("cross-validation", n), &stations, |b, stations| {
            b.iter(|| {
                handeye::cross_validate(
                    black_box(stations),
                    Setup::EyeInHand,
                    &SolveOptions::default(),
                    (&cal.transform, &cal.target),
                    &outliers,
                )
            })
        });
        group.bench_with_input(BenchmarkId::new("prediction", n), &stations, |b, stations| {
            b.iter(|| handeye::predict(&cal, black_box(stations), &[], &nalgebra::Matrix6::zeros()))
        });
    }
    group.finish();
}

/// A SCARA's run: the default pipeline with the board's height given, at 20 and 1,000 stations.
fn low_dof(c: &mut Criterion) {
    let mut group = c.benchmark_group("low-dof");
    for &n in &[20usize, 1000] {
        let sim = simulate(&SimulationConfig {
            stations: n,
            setup: Setup::EyeInHand,
            noise: handeye::NoiseModel {
                sensor_rot: 0.05f64.to_radians(),
                sensor_trans: 0.3e-3,
                robot_rot: 0.05f64.to_radians(),
                robot_trans: 0.2e-3,
            },
            seed: 42,
            robot: handeye::SimulatedRobot::Scara {
                tilt: 0.05f64.to_radians(),
            },
            ..Default::default()
        })
        .expect("valid simulation");
        if n >= 1000 {
            group.sample_size(10);
        }
        let options = SolveOptions {
            constraint: Some(handeye::Constraint {
                known: handeye::Known::TargetHeight(sim.target.translation.z),
                sigma: None,
            }),
            ..Default::default()
        };
        group.bench_with_input(BenchmarkId::new("scara-ml", n), &sim.stations, |b, stations| {
            b.iter(|| calibrate(black_box(stations), Setup::EyeInHand, &options))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    by_size,
    by_method,
    default_pipeline,
    every_method,
    accuracy,
    low_dof
);
criterion_main!(benches);
