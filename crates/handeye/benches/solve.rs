//! Solve time of the default pipeline on simulated runs.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use handeye::simulate::{SimulationConfig, simulate};
use handeye::{Setup, SolveOptions, calibrate};
use std::hint::black_box;

fn solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("calibrate");
    for &n in &[20usize, 1000, 10_000] {
        let sim = simulate(&SimulationConfig {
            stations: n,
            setup: Setup::EyeInHand,
            sensor_rot_noise_deg: 0.1,
            sensor_trans_noise_mm: 1.0,
            seed: 42,
            ..Default::default()
        })
        .expect("valid simulation");
        if n >= 1000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("shiu-ahmad", n), &sim.stations, |b, stations| {
            b.iter(|| calibrate(black_box(stations), Setup::EyeInHand, &SolveOptions::default()))
        });
    }
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
