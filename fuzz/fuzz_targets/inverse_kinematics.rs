//! Inverse kinematics of any pose (issue 22): the UR5e's closed form and the Panda's numeric
//! solver, on a pose built from the input's numbers (a translation within 3 m and a rotation
//! vector, or raw and possibly non-finite ones). Either refused as out of reach or not finite, or
//! joint values within the limits whose forward kinematics is the pose: never a panic, a NaN or a
//! hang.
#![no_main]

use handeye::Transform;
use handeye::kinematics::{InverseKinematics, RobotModel, Unreachable};
use libfuzzer_sys::fuzz_target;
use nalgebra::{Matrix3, Vector3};

fuzz_target!(|data: &[u8]| {
    if data.len() < 1 + 6 * 8 {
        return;
    }
    let model = if data[0] & 1 == 0 { RobotModel::Ur5e } else { RobotModel::Panda };
    let v: Vec<f64> = data[1..49]
        .chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect();
    let raw = data[0] & 2 != 0;
    let squash = |x: f64| if raw { x } else { (x.fract() * 2.0).clamp(-1.0, 1.0) };
    let t = Vector3::new(squash(v[0]) * 3.0, squash(v[1]) * 3.0, squash(v[2]) * 3.0);
    let w = Vector3::new(squash(v[3]) * 4.0, squash(v[4]) * 4.0, squash(v[5]) * 4.0);
    let rotation = if w.iter().all(|x| x.is_finite()) && w.norm() < 1e3 {
        handeye::geometry::exp_rotation(&w)
    } else {
        Matrix3::from_element(f64::NAN)
    };
    let pose = Transform::new(rotation, t);
    let chain = model.table().chain();
    let ik = InverseKinematics::new(&chain);
    let seed = vec![0.1; chain.joints.len()];
    match ik.solve(&pose, &seed) {
        Ok(q) => {
            assert!(q.iter().all(|x| x.is_finite()));
            assert!(chain.outside_limits(&q).is_empty());
            let back = chain.base_t_tip(&q).unwrap();
            assert!((back.to_matrix() - pose.to_matrix()).amax() < 1e-8);
        }
        Err(Unreachable::OutOfReach { distance_m, angle_rad }) => {
            assert!(distance_m.is_finite() && angle_rad.is_finite());
        }
        Err(_) => {}
    }
});
