//! Stations (§1): one robot pose and one sensor observation taken at the same moment, the two
//! setups, and the words for the two sides of a station and the frames motions are seen in.

use crate::transform::Transform;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The farthest a pose may place its frame, metres: a thousand kilometres. Far beyond any robot
/// cell, even with millimetres read as metres (which `check` names), and far below where squares
/// of lengths overflow: a pose beyond it is an exponent slip or garbage.
pub const MAX_TRANSLATION_M: f64 = 1e6;

/// One station: where the robot's wrist was and where the sensor saw the target.
// The field names keep the frame notation `a_T_b` users read in papers and ROS, capital T included.
#[allow(non_snake_case)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// The wrist (flange, tool) pose in the robot base frame: the paper's T6.
    pub base_T_gripper: Transform,
    /// The target pose in the sensor frame: the paper's OBJ.
    pub sensor_T_target: Transform,
}

/// The two poses of a station.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PoseSide {
    /// `base_T_gripper`, from the robot controller.
    Robot,
    /// `sensor_T_target`, from the sensor.
    Sensor,
}

impl PoseSide {
    /// `robot` or `sensor`, as column prefixes and messages spell it.
    pub fn name(self) -> &'static str {
        match self {
            PoseSide::Robot => "robot",
            PoseSide::Sensor => "sensor",
        }
    }
}

impl fmt::Display for PoseSide {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A frame of the robot that motion rotation axes are expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Frame {
    /// The gripper (flange) frame.
    Gripper,
    /// The robot base frame.
    Base,
}

impl Frame {
    /// `gripper` or `base`.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Gripper => "gripper",
            Frame::Base => "base",
        }
    }
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A setup name that does not exist.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown setup '{name}'; valid setups: eye-in-hand, eye-to-hand")]
pub struct UnknownSetup {
    /// What was asked for.
    pub name: String,
}

/// Where the sensor is, and so what the unknown X is.
// Closed sets, not #[non_exhaustive]: there are two setups, two poses to a station, two frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Setup {
    /// The sensor rides on the gripper: X = `gripper_T_sensor`, and
    /// `base_T_gripperᵢ · X · sensor_T_targetᵢ = base_T_target` for every station.
    EyeInHand,
    /// The sensor is fixed and the target rides on the gripper: X = `base_T_sensor`, and
    /// `base_T_gripperᵢ · gripper_T_target = X · sensor_T_targetᵢ` for every station.
    EyeToHand,
}

impl Setup {
    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Setup::EyeInHand => "eye-in-hand",
            Setup::EyeToHand => "eye-to-hand",
        }
    }

    /// The name of the unknown X in this setup.
    pub fn transform_name(self) -> &'static str {
        match self {
            Setup::EyeInHand => "gripper_T_sensor",
            Setup::EyeToHand => "base_T_sensor",
        }
    }

    /// The name of the second constant transform found with X.
    pub fn target_name(self) -> &'static str {
        match self {
            Setup::EyeInHand => "base_T_target",
            Setup::EyeToHand => "gripper_T_target",
        }
    }

    /// The frame in which motion rotation axes k_A are expressed (see [`Setup::robot_pose`]).
    pub fn motion_frame(self) -> Frame {
        match self {
            Setup::EyeInHand => Frame::Gripper,
            Setup::EyeToHand => Frame::Base,
        }
    }

    /// The other setup: the one a mix-up would have meant.
    pub fn other(self) -> Setup {
        match self {
            Setup::EyeInHand => Setup::EyeToHand,
            Setup::EyeToHand => Setup::EyeInHand,
        }
    }

    /// The robot pose as the paper's T6 for this setup, so that in both setups
    /// `T6ᵢ · X · sensor_T_targetᵢ` is the same for every station and A X = X B holds with
    /// A = T6ᵢ⁻¹ T6ⱼ. Eye-in-hand: T6 = `base_T_gripper`. Eye-to-hand: T6 = `gripper_T_base`, since
    /// `gripper_T_baseᵢ · base_T_sensor · sensor_T_targetᵢ = gripper_T_target`.
    pub fn robot_pose(self, station: &Station) -> Transform {
        match self {
            Setup::EyeInHand => station.base_T_gripper,
            Setup::EyeToHand => station.base_T_gripper.inverse(),
        }
    }

    /// The sensor pose seen from `base_T_gripper` with X and the second constant `target`
    /// (`base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand): the setup's equation solved
    /// for `sensor_T_target`.
    #[allow(non_snake_case)]
    pub fn sensor_pose(self, base_T_gripper: &Transform, x: &Transform, target: &Transform) -> Transform {
        match self {
            // base_T_target = base_T_gripper · X · sensor_T_target.
            Setup::EyeInHand => (*base_T_gripper * *x).inverse() * *target,
            // X · sensor_T_target = base_T_gripper · gripper_T_target.
            Setup::EyeToHand => x.inverse() * *base_T_gripper * *target,
        }
    }

    /// The robot pose at which the sensor sees `sensor_T_target`: the same equation solved for
    /// `base_T_gripper`.
    #[allow(non_snake_case)]
    pub fn robot_pose_seeing(self, sensor_T_target: &Transform, x: &Transform, target: &Transform) -> Transform {
        match self {
            Setup::EyeInHand => *target * sensor_T_target.inverse() * x.inverse(),
            Setup::EyeToHand => *x * *sensor_T_target * target.inverse(),
        }
    }

    /// The inverse of [`robot_pose`](Setup::robot_pose) from a robot pose alone, T6⁻¹, formed
    /// without inverting twice: `gripper_T_base` eye-in-hand, `base_T_gripper` eye-to-hand.
    #[allow(non_snake_case)]
    pub fn robot_pose_inverse(self, base_T_gripper: &Transform) -> Transform {
        match self {
            Setup::EyeInHand => base_T_gripper.inverse(),
            Setup::EyeToHand => *base_T_gripper,
        }
    }
}

impl fmt::Display for Setup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Setup {
    type Err = UnknownSetup;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "eye-in-hand" => Ok(Setup::EyeInHand),
            "eye-to-hand" => Ok(Setup::EyeToHand),
            _ => Err(UnknownSetup { name: s.to_string() }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// T6⁻¹ from the robot pose alone is the inverse of T6, in both setups.
    #[test]
    fn robot_pose_inverse_inverts_robot_pose() {
        let station = Station {
            base_T_gripper: Transform::new(
                crate::rotation::rot(&nalgebra::Vector3::new(0.6, 0.0, 0.8), 0.7),
                nalgebra::Vector3::new(0.3, -0.2, 0.5),
            ),
            sensor_T_target: Transform::identity(),
        };
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let product = setup.robot_pose_inverse(&station.base_T_gripper) * setup.robot_pose(&station);
            assert!(product.rotation_distance(&Transform::identity()) < 1e-12, "{setup}");
            assert!(product.translation_distance(&Transform::identity()) < 1e-12, "{setup}");
        }
    }

    #[test]
    fn names_round_trip() {
        for s in [Setup::EyeInHand, Setup::EyeToHand] {
            assert_eq!(s.name().parse::<Setup>().unwrap(), s);
        }
        assert_eq!(
            "eye-on-hand".parse::<Setup>().unwrap_err().to_string(),
            "unknown setup 'eye-on-hand'; valid setups: eye-in-hand, eye-to-hand"
        );
        for s in [Setup::EyeInHand, Setup::EyeToHand] {
            assert_eq!(s.other().other(), s);
            assert_ne!(s.other(), s);
        }
    }
}
