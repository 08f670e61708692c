//! Whether an answer places the sensor where a hand-eye set-up can have it.

use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::Vector3;

/// X's translation beyond what a hand-eye set-up has, with what the recording shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Implausible {
    /// X's translation length, metres.
    pub metres: f64,
    /// The plausible limit for the setup, metres.
    pub limit: f64,
    /// How far apart the robot's flange positions are at most, metres.
    pub robot_span: f64,
}

/// The farthest a sensor mounted on the gripper is from the flange (eye-in-hand), metres.
pub const MAX_PLAUSIBLE_MOUNTING_M: f64 = 1.0;
/// The farthest a fixed sensor is from the robot base (eye-to-hand), metres.
pub const MAX_PLAUSIBLE_SENSOR_DISTANCE_M: f64 = 10.0;

/// X's translation when it is implausible for the setup (mixed or wrong units, usually both sides
/// in millimetres): a mounting beyond a metre from the flange, a fixed sensor beyond ten metres
/// from the base.
pub fn implausible(setup: Setup, x: &Transform, stations: &[Station]) -> Option<Implausible> {
    let limit = match setup {
        Setup::EyeInHand => MAX_PLAUSIBLE_MOUNTING_M,
        Setup::EyeToHand => MAX_PLAUSIBLE_SENSOR_DISTANCE_M,
    };
    let metres = x.translation.norm();
    (metres > limit).then(|| {
        let positions: Vec<Vector3<f64>> = stations.iter().map(|s| s.base_T_gripper.translation).collect();
        let robot_span = positions
            .iter()
            .flat_map(|a| positions.iter().map(move |b| (a - b).norm()))
            .take(1_000_000)
            .fold(0.0, f64::max);
        Implausible {
            metres,
            limit,
            robot_span,
        }
    })
}
