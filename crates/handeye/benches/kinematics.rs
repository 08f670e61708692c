//! Forward kinematics: one `base_T_tip` of each built-in arm's chain (UR5e, 6 joints, standard DH;
//! Panda, 7 joints and the flange, modified DH), and building a chain from its DH table. Inverse
//! kinematics (issue 22): one pose of a UR5e by the closed form (all eight branches, the nearest
//! kept) and of a Panda by damped least squares from the ready pose.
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

fn inverse(c: &mut Criterion) {
    use handeye::kinematics::InverseKinematics;
    let mut group = c.benchmark_group("inverse_kinematics");
    let ur = RobotModel::Ur5e.table().chain();
    let ik = InverseKinematics::new(&ur);
    let q = [0.4, -1.1, 1.3, -1.7, -1.4, 0.6];
    let pose = ur.base_t_tip(&q).unwrap();
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let seed = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
    group.bench_function("ur5e_closed_form", |b| {
        b.iter(|| ik.solve(black_box(&pose), &seed).unwrap())
    });
    let panda = RobotModel::Panda.table().chain();
    let ik = InverseKinematics::new(&panda);
    let pose = panda.base_t_tip(&[0.3, -0.4, 0.2, -2.1, 0.1, 1.9, 0.7]).unwrap();
    let seed = [0.0, -FRAC_PI_4, 0.0, -3.0 * FRAC_PI_4, 0.0, FRAC_PI_2, FRAC_PI_4];
    group.bench_function("panda_numeric", |b| {
        b.iter(|| ik.solve(black_box(&pose), &seed).unwrap())
    });
    group.finish();
}

criterion_group!(benches, forward, inverse);
criterion_main!(benches);
