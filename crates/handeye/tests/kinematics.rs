//! Forward kinematics against what is known without it: the built-in arms' zero poses worked out by
//! hand, and every chain against the DH matrices written out in closed form (Paul's and Craig's
//! textbook forms), for the built-in tables and for random ones.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::kinematics::{DhConvention, DhJoint, DhKind, DhTable, RobotModel};
use nalgebra::{Matrix3, Matrix4, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Paul's standard DH matrix, as the textbooks print it.
fn standard(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct, //
        st,
        ct * ca,
        -ct * sa,
        a * st, //
        0.0,
        sa,
        ca,
        d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Craig's modified DH matrix, as "Introduction to Robotics" (eq. 3.6) prints it.
fn modified(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st,
        0.0,
        a, //
        st * ca,
        ct * ca,
        -sa,
        -sa * d, //
        st * sa,
        ct * sa,
        ca,
        ca * d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The table's pose at `q` by multiplying the closed-form matrices.
fn closed_form(table: &DhTable, q: &[f64]) -> Matrix4<f64> {
    let mut values = q.iter();
    table.joints.iter().fold(Matrix4::identity(), |t, row| {
        let (mut theta, mut d) = (row.theta, row.d);
        match row.kind {
            DhKind::Revolute => theta += values.next().unwrap(),
            DhKind::Prismatic => d += values.next().unwrap(),
            _ => {}
        }
        t * match table.convention {
            DhConvention::Standard => standard(theta, d, row.a, row.alpha),
            _ => modified(theta, d, row.a, row.alpha),
        }
    })
}

fn assert_same(table: &DhTable, q: &[f64], tolerance: f64) {
    let chain = table.chain().base_t_tip(q).unwrap().to_matrix();
    let expected = closed_form(table, q);
    let gap = (chain - expected).abs().max();
    assert!(gap <= tolerance, "{gap:e} at {q:?}\n{chain}{expected}");
}

#[test]
fn every_built_in_model_matches_the_closed_form_on_random_joints() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for name in RobotModel::ALL.map(RobotModel::name) {
        let model = name.parse::<RobotModel>().unwrap();
        let n = model.table().chain().joints.len();
        for _ in 0..200 {
            let q: Vec<f64> = (0..n).map(|_| rng.random_range(-6.3..6.3)).collect();
            assert_same(&model.table(), &q, 1e-12);
            assert_same(&model.table().in_other_convention(), &q, 1e-12);
        }
    }
}

/// The zero poses, worked out by hand from the published tables. UR (standard DH, θ = 0): frame 1
/// is frame 0 raised by d1 and turned +90° about x; a2 and a3 run along x; d4 along −y; α4 = +90°
/// makes z point down, so d5 runs along −z; α5 = −90° makes z point along −y, so d6 does too.
/// The flange sits at (a2 + a3, −(d4 + d6), d1 − d5) with axes x = x₀, y = z₀, z = −y₀.
#[test]
fn the_universal_robots_at_zero() {
    for (name, [d1, a2, a3, d4, d5, d6]) in [
        ("ur3e", [0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921]),
        ("ur5e", [0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996]),
        ("ur10e", [0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655]),
        ("ur16e", [0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655]),
    ] {
        let model = name.parse::<RobotModel>().unwrap();
        let t = model.table().chain().base_t_tip(&[0.0; 6]).unwrap();
        let p = Vector3::new(a2 + a3, -(d4 + d6), d1 - d5);
        assert!((t.translation - p).norm() < 1e-15, "{name}: {}", t.translation);
        let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        assert!((t.rotation - r).abs().max() < 1e-15, "{name}: {}", t.rotation);
        assert_eq!(
            (model.table().base_frame.as_str(), model.table().tip_frame.as_str()),
            ("base", "tool0")
        );
    }
    // UR5e with the shoulder at −90° (a turn about z₁ = −y₀ that takes x₂ to −z₀): a2 and a3, both
    // negative, run up along x₂, to z = d1 − (a2 + a3); d4 and d6 still run along −y, and d5, along
    // the wrist's z₄ = −x₀, to x = −d5.
    let ur5e = "ur5e".parse::<RobotModel>().unwrap().table().chain();
    let up = ur5e
        .base_t_tip(&[0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    let expected = Vector3::new(-0.0997, -(0.1333 + 0.0996), 0.1625 + 0.425 + 0.3922);
    assert!((up.translation - expected).norm() < 1e-15, "{}", up.translation);
}

/// Franka's table at zero (modified DH): the links stack up to z = 0.333 + 0.316 + 0.384 = 1.033,
/// joint 4's a = 0.0825 and joint 5's −0.0825 cancel, joint 7's a = 0.088 runs along x, and the flange
/// (d = 0.107) points down: (0.088, 0, 0.926), axes diag(1, −1, −1).
#[test]
fn the_panda_at_zero() {
    let model = "panda".parse::<RobotModel>().unwrap();
    let chain = model.table().chain();
    assert_eq!(chain.joints.len(), 7);
    let t = chain.base_t_tip(&[0.0; 7]).unwrap();
    assert!(
        (t.translation - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-15,
        "{}",
        t.translation
    );
    assert!(
        (t.rotation - Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0)))
            .abs()
            .max()
            < 1e-15
    );
    assert_eq!(chain.tip_frame, "panda_link8");
    // Its limits are the published ones: joint 4 never reaches zero.
    let outside = chain.outside_limits(&[0.0; 7]);
    assert_eq!(outside.iter().map(|o| o.joint).collect::<Vec<_>>(), vec![3]);
}

/// The two conventions are not the same: reading a table in the wrong one moves the flange.
#[test]
fn the_wrong_convention_moves_the_flange() {
    for name in RobotModel::ALL.map(RobotModel::name) {
        let table = name.parse::<RobotModel>().unwrap().table();
        let q = [0.3, -1.1, 0.8, -0.4, 0.9, 0.2, 0.5];
        let n = table.chain().joints.len();
        let right = table.chain().base_t_tip(&q[..n]).unwrap();
        let wrong = table.in_other_convention().chain().base_t_tip(&q[..n]).unwrap();
        assert!(right.translation_distance(&wrong) > 0.05, "{name}");
    }
}

fn row_strategy() -> impl Strategy<Value = DhJoint> {
    (0u8..3, -1.0..1.0f64, -3.2..3.2f64, -1.0..1.0f64, -3.2..3.2f64).prop_map(|(k, a, alpha, d, theta)| DhJoint {
        name: "j".into(),
        kind: [DhKind::Revolute, DhKind::Prismatic, DhKind::Fixed][k as usize],
        a,
        alpha,
        d,
        theta,
        limits: None,
    })
}

proptest! {
    /// Any table, in either convention, with revolute, prismatic and fixed rows.
    #[test]
    fn any_table_matches_the_closed_form(
        rows in proptest::collection::vec(row_strategy(), 0..9),
        modified in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let table = DhTable {
            convention: if modified { DhConvention::Modified } else { DhConvention::Standard },
            joints: rows,
            base_frame: "b".into(),
            tip_frame: "t".into(),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = table.chain().joints.len();
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        assert_same(&table, &q, 1e-12);
    }
}
