//! Forward kinematics: one `base_T_tip` of each built-in arm's chain (UR5e, 6 joints, standard DH;
//! Panda, 7 joints and the flange, modified DH), and building a chain from its DH table.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a benchmark: a failed unwrap stops it, as it should

use criterion::{Criterion, criterion_group, criterion_main};
use handeye::kinematics::RobotModel;
use std::hint::black_box;

fn forward(c: &mut Criterion) {
    let mut group = c.benchmark_group("forward_kinematics");
    for name in ["ur5e", "panda"] {
        let table = name.parse::<RobotModel>().expect("a built-in model").table();
        let chain = table.chain();
        let q: Vec<f64> = (0..chain.joints.len()).map(|k| 0.3 - 0.1 * k as f64).collect();
        group.bench_function(format!("{name}_pose"), |b| b.iter(|| chain.base_t_tip(black_box(&q))));
        group.bench_function(format!("{name}_chain_from_table"), |b| {
            b.iter(|| black_box(&table).chain())
        });
    }
    group.finish();
}

criterion_group!(benches, forward);
criterion_main!(benches);
