//! Stations (§1): one robot pose and one sensor observation taken at the same moment, and the two setups.

use crate::error::HandEyeError;
use crate::rotation::rotation_defect;
use crate::transform::Transform;
use std::fmt;
use std::str::FromStr;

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

/// Where the sensor is, and so what the unknown X is.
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
    pub fn motion_frame(self) -> &'static str {
        match self {
            Setup::EyeInHand => "gripper",
            Setup::EyeToHand => "base",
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
}

impl fmt::Display for Setup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Setup {
    type Err = HandEyeError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "eye-in-hand" => Ok(Setup::EyeInHand),
            "eye-to-hand" => Ok(Setup::EyeToHand),
            _ => Err(HandEyeError::UnknownSetup { name: s.to_string() }),
        }
    }
}

/// Checks that every pose is finite and every rotation a rotation matrix; names the first bad station.
pub fn validate(stations: &[Station]) -> Result<(), HandEyeError> {
    for (i, s) in stations.iter().enumerate() {
        for (what, t) in [("robot pose", &s.base_T_gripper), ("sensor pose", &s.sensor_T_target)] {
            if t.rotation.iter().chain(t.translation.iter()).any(|x| !x.is_finite()) {
                return Err(HandEyeError::NonFinite { station: i, what });
            }
            if let Some(reason) = rotation_defect(&t.rotation) {
                return Err(HandEyeError::InvalidRotation {
                    station: i,
                    what,
                    reason,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn names_round_trip() {
        for s in [Setup::EyeInHand, Setup::EyeToHand] {
            assert_eq!(s.name().parse::<Setup>().unwrap(), s);
        }
        assert!("eye-on-hand".parse::<Setup>().is_err());
    }

    #[test]
    fn validation_names_the_station() {
        let good = Station {
            base_T_gripper: Transform::identity(),
            sensor_T_target: Transform::identity(),
        };
        let mut bad = good;
        bad.sensor_T_target.rotation = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let err = validate(&[good, good, bad]).unwrap_err();
        assert!(
            matches!(
                err,
                HandEyeError::InvalidRotation {
                    station: 2,
                    what: "sensor pose",
                    ..
                }
            ),
            "{err}"
        );
        let mut nan = good;
        nan.base_T_gripper.translation.x = f64::NAN;
        assert!(matches!(
            validate(&[nan]),
            Err(HandEyeError::NonFinite {
                station: 0,
                what: "robot pose"
            })
        ));
    }
}
