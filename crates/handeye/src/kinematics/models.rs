//! Built-in arms, by their makers' published kinematic parameters.

use super::JointLimits;
use super::dh::{DhConvention, DhJoint, DhKind, DhTable};
use std::f64::consts::{FRAC_PI_2, TAU};

/// A built-in arm, by its maker's published kinematic parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RobotModel {
    /// Universal Robots UR3e.
    Ur3e,
    /// Universal Robots UR5e.
    Ur5e,
    /// Universal Robots UR10e.
    Ur10e,
    /// Universal Robots UR16e.
    Ur16e,
    /// Franka Emika Panda.
    Panda,
}

/// A name that is no built-in model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{name}' is not a built-in robot model: use {}, or kinematics from a URDF or a DH table",
    RobotModel::ALL.map(RobotModel::name).join(", ")
)]
pub struct UnknownRobotModel {
    /// The name given.
    pub name: String,
}

impl RobotModel {
    /// Every built-in model.
    pub const ALL: [RobotModel; 5] = [
        RobotModel::Ur3e,
        RobotModel::Ur5e,
        RobotModel::Ur10e,
        RobotModel::Ur16e,
        RobotModel::Panda,
    ];

    /// The name users give it.
    pub fn name(self) -> &'static str {
        match self {
            RobotModel::Ur3e => "ur3e",
            RobotModel::Ur5e => "ur5e",
            RobotModel::Ur10e => "ur10e",
            RobotModel::Ur16e => "ur16e",
            RobotModel::Panda => "panda",
        }
    }

    /// Its DH table, in the convention its maker publishes it in.
    pub fn table(self) -> DhTable {
        match self {
            RobotModel::Ur3e => universal_robot(0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921),
            RobotModel::Ur5e => universal_robot(0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996),
            RobotModel::Ur10e => universal_robot(0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655),
            RobotModel::Ur16e => universal_robot(0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655),
            RobotModel::Panda => panda(),
        }
    }

    /// Where the parameters come from.
    pub fn source(self) -> &'static str {
        match self {
            RobotModel::Ur3e | RobotModel::Ur5e | RobotModel::Ur10e | RobotModel::Ur16e => {
                "Universal Robots, \"DH Parameters for calculations of kinematics and dynamics\" (standard DH); \
                 joint ranges ±360°, the e-Series hardware range"
            }
            RobotModel::Panda => "Franka Emika, \"Robot and interface specifications\" (modified DH and joint limits)",
        }
    }
}

impl std::str::FromStr for RobotModel {
    type Err = UnknownRobotModel;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        RobotModel::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownRobotModel { name: s.to_string() })
    }
}

impl std::fmt::Display for RobotModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The UR e-Series joint names, as ROS's `ur_description` and `/joint_states` name them.
const UR_JOINTS: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];

/// Universal Robots, "DH Parameters for calculations of kinematics and dynamics" (support article,
/// e-Series software 5.1): standard DH, θ = 0 and a, d, α per joint. The limits are ±360° on every
/// joint, the hardware range UR gives for the e-Series (`ur_description` narrows the elbow to ±180°
/// against self-collision; a value past ±180° there is still warned of only beyond ±360° here).
/// The chain runs from `base` (the controller's base
/// frame, the one the pendant shows poses in; `ur_description`'s `base`, rotated 180° about z from
/// its `base_link`) to `tool0` (the flange, DH frame 6, before any TCP offset set on the pendant).
fn universal_robot(d1: f64, a2: f64, a3: f64, d4: f64, d5: f64, d6: f64) -> DhTable {
    let a = [0.0, a2, a3, 0.0, 0.0, 0.0];
    let d = [d1, 0.0, 0.0, d4, d5, d6];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    DhTable {
        convention: DhConvention::Standard,
        joints: (0..6)
            .map(|k| DhJoint {
                name: UR_JOINTS[k].to_string(),
                kind: DhKind::Revolute,
                a: a[k],
                alpha: alpha[k],
                d: d[k],
                theta: 0.0,
                limits: Some(JointLimits {
                    lower: -TAU,
                    upper: TAU,
                }),
            })
            .collect(),
        base_frame: "base".into(),
        tip_frame: "tool0".into(),
    }
}

/// Franka Emika, "Robot and interface specifications" (Franka Control Interface documentation):
/// modified DH (Craig's), joints 1–7 and the flange (d = 0.107 m), with the joint limits of the
/// same page. The chain runs from `panda_link0` (the base) to `panda_link8` (the flange, before the
/// hand, whose TCP is 0.1034 m further along z).
fn panda() -> DhTable {
    // (a, d, α, lower, upper) of joints 1–7.
    let rows: [(f64, f64, f64, f64, f64); 7] = [
        (0.0, 0.333, 0.0, -2.8973, 2.8973),
        (0.0, 0.0, -FRAC_PI_2, -1.7628, 1.7628),
        (0.0, 0.316, FRAC_PI_2, -2.8973, 2.8973),
        (0.0825, 0.0, FRAC_PI_2, -3.0718, -0.0698),
        (-0.0825, 0.384, -FRAC_PI_2, -2.8973, 2.8973),
        (0.0, 0.0, FRAC_PI_2, -0.0175, 3.7525),
        (0.088, 0.0, FRAC_PI_2, -2.8973, 2.8973),
    ];
    let mut joints: Vec<DhJoint> = rows
        .iter()
        .enumerate()
        .map(|(k, &(a, d, alpha, lower, upper))| DhJoint {
            name: format!("panda_joint{}", k + 1),
            kind: DhKind::Revolute,
            a,
            alpha,
            d,
            theta: 0.0,
            limits: Some(JointLimits { lower, upper }),
        })
        .collect();
    joints.push(DhJoint {
        name: "panda_joint8".into(),
        kind: DhKind::Fixed,
        a: 0.0,
        alpha: 0.0,
        d: 0.107,
        theta: 0.0,
        limits: None,
    });
    DhTable {
        convention: DhConvention::Modified,
        joints,
        base_frame: "panda_link0".into(),
        tip_frame: "panda_link8".into(),
    }
}
