//! A recording's timeline at the size of issue 23's long bag: ten minutes of a stop-and-go robot at
//! 500 Hz (300,001 samples, 2 s stops, 3 s moves) and a camera at 30 Hz (18,000 stamps, 31 ms
//! behind). The track's build, one lookup, the stillness verdict of every picture, and the clock
//! offset from 240 posed samples around the motion changes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a benchmark: a failed unwrap stops it, as it should

use criterion::{Criterion, criterion_group, criterion_main};
use handeye::Transform;
use handeye::geometry::exp_rotation;
use handeye::timeline::{
    DEFAULT_STILLNESS, NS, PoseTrack, around_motion_changes, interpolate, offset_from_speeds, stops,
};
use nalgebra::Vector3;
use std::hint::black_box;

const STOP_S: f64 = 2.0;
const MOVE_S: f64 = 3.0;

fn station(i: usize) -> Transform {
    let a = i as f64;
    Transform::new(
        exp_rotation(&Vector3::new(
            (a * 0.7).sin() * 0.4,
            (a * 1.3).cos() * 0.4,
            (a * 0.9).sin(),
        )),
        Vector3::new(0.5 + 0.1 * (a * 0.5).sin(), 0.1 * (a * 0.8).cos(), 0.4),
    )
}

fn robot_at(t: f64) -> Transform {
    let cycle = STOP_S + MOVE_S;
    let i = (t / cycle) as usize;
    let u = t - i as f64 * cycle;
    if u <= STOP_S {
        return station(i);
    }
    let s = (u - STOP_S) / MOVE_S;
    interpolate(&station(i), &station(i + 1), s * s * (3.0 - 2.0 * s))
}

fn timeline(c: &mut Criterion) {
    let samples: Vec<(i64, Transform)> = (0..=300_000)
        .map(|k| {
            let t = k as f64 / 500.0;
            ((t * NS) as i64, robot_at(t))
        })
        .collect();
    let offset = 0.031;
    let stamps: Vec<i64> = (0..18_000).map(|k| (k as f64 / 30.0 * NS) as i64).collect();
    let build = || {
        let mut track = PoseTrack::new();
        for (t, p) in &samples {
            track.push(*t, *p).unwrap();
        }
        track
    };
    let track = build();
    let mut group = c.benchmark_group("timeline (10 min, tf 500 Hz, camera 30 Hz)");
    group.sample_size(10);
    group.bench_function("build the track (300,001 samples)", |b| b.iter(|| black_box(build())));
    group.bench_function("one interpolated lookup", |b| {
        b.iter(|| black_box(track.at(black_box(123_456_789_012))))
    });
    group.bench_function("stillness of 18,000 pictures", |b| {
        b.iter(|| black_box(stops(&track, &stamps, (offset * NS) as i64, &DEFAULT_STILLNESS)))
    });
    let near = around_motion_changes(&track, &stamps, 800_000_000, 240);
    let sensor: Vec<(i64, Transform)> = near
        .iter()
        .map(|&i| (stamps[i], robot_at(stamps[i] as f64 / NS + offset)))
        .collect();
    group.bench_function("clock offset from 240 samples (±0.5 s, 1 ms grid)", |b| {
        b.iter(|| black_box(offset_from_speeds(&track, &sensor, 500_000_000)))
    });
    group.finish();
}

criterion_group!(benches, timeline);
criterion_main!(benches);
