//! Forward kinematics: the seed's T6, "computed by the robot controller from the joint encoder
//! values", computed here instead, for users who recorded joint angles rather than flange poses.
//!
//! A [`Chain`] is a serial chain of one-degree-of-freedom joints, each a fixed transform from the
//! previous joint's frame followed by a motion about (revolute) or along (prismatic) a unit axis:
//! `base_T_tip(q) = Π (originᵢ · Motionᵢ(qᵢ + offsetᵢ)) · tip`. URDF chains map onto it directly;
//! Denavit–Hartenberg tables ([`DhTable`], standard or modified) are converted to it; the built-in
//! arms ([`RobotModel`]) are DH tables with their published parameters.
//!
//! Angles are radians and lengths metres here; the readers convert what users write.

mod dh;
mod ik;
mod models;

pub use dh::{DhConvention, DhJoint, DhKind, DhTable, UnknownDhConvention};
pub use ik::{
    InverseKinematics, MAX_POSE_M, REACHED_M, REACHED_RAD, Unreachable, UrGeometry, euclidean as joint_distance,
};
pub use models::{RobotModel, UnknownRobotModel};

use crate::rotation::rot;
use crate::transform::Transform;
use nalgebra::Vector3;
use thiserror::Error;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum JointKind {
    /// About its axis; its value is an angle (radians).
    Revolute,
    /// Along its axis; its value is a length (metres).
    Prismatic,
}

impl JointKind {
    /// `revolute` or `prismatic`, as files spell it.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// The range a joint's value may take, in the units of its value (radians or metres), as the
/// controller reports it (before any offset).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// The smallest value.
    pub lower: f64,
    /// The largest value.
    pub upper: f64,
}

impl JointLimits {
    /// Whether `value` lies within them, to rounding.
    pub fn contain(&self, value: f64) -> bool {
        let slack = 1e-9 * (1.0 + self.lower.abs().max(self.upper.abs()));
        value >= self.lower - slack && value <= self.upper + slack
    }
}

/// One movable joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its name: a URDF joint's, a DH row's, or a built-in model's (the names ROS's
    /// `/joint_states` uses).
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// The joint's frame at zero in the previous joint's frame (the base's for the first).
    pub origin: Transform,
    /// The unit axis it moves about or along, in its own frame.
    pub axis: Vector3<f64>,
    /// Added to the value read before moving (a DH θ or d offset; 0 for URDF joints).
    pub offset: f64,
    /// Its range, when known.
    pub limits: Option<JointLimits>,
}

impl Joint {
    /// The joint's motion at value `q` (radians or metres).
    fn motion(&self, q: f64) -> Transform {
        let v = q + self.offset;
        match self.kind {
            JointKind::Revolute => Transform::new(rot(&self.axis, v), Vector3::zeros()),
            JointKind::Prismatic => Transform::new(nalgebra::Matrix3::identity(), self.axis * v),
        }
    }
}

/// A serial chain from a base frame to a tip frame (the flange, or a tool).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The frame the poses are in (a URDF link, or a model's base frame).
    pub base_frame: String,
    /// The frame the poses are of: `base_T_gripper`'s gripper.
    pub tip_frame: String,
    /// The movable joints, base first.
    pub joints: Vec<Joint>,
    /// The tip in the last joint's frame (the base's, for a chain with no joint).
    pub tip: Transform,
}

/// Why forward kinematics gave no pose.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// Not one value per joint.
    #[error("{got} joint values for a chain of {need} joints")]
    JointCount {
        /// Values given.
        got: usize,
        /// Joints in the chain.
        need: usize,
    },
    /// A value is NaN or infinite.
    #[error("joint {joint} is not a finite number")]
    NonFinite {
        /// The joint's name.
        joint: String,
    },
}

/// A joint value outside its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct OutsideLimits {
    /// The joint's index in the chain.
    pub joint: usize,
    /// Its value, radians or metres.
    pub value: f64,
    /// Its limits.
    pub limits: JointLimits,
}

impl Chain {
    /// `base_T_tip` at joint values `q` (radians for revolute joints, metres for prismatic ones),
    /// one per joint in chain order.
    pub fn base_t_tip(&self, q: &[f64]) -> Result<Transform, KinematicsError> {
        if q.len() != self.joints.len() {
            return Err(KinematicsError::JointCount {
                got: q.len(),
                need: self.joints.len(),
            });
        }
        let mut t = Transform::identity();
        for (joint, &v) in self.joints.iter().zip(q) {
            if !v.is_finite() {
                return Err(KinematicsError::NonFinite {
                    joint: joint.name.clone(),
                });
            }
            t = t * joint.origin * joint.motion(v);
        }
        Ok(t * self.tip)
    }

    /// Where each joint's frame is (at its value, after its motion) and then the tip, base frame: the
    /// points a floor or a keep-out box is checked against.
    pub fn joint_frames(&self, q: &[f64]) -> Result<Vec<Transform>, KinematicsError> {
        self.base_t_tip(q)?;
        let mut t = Transform::identity();
        let mut frames = Vec::with_capacity(q.len() + 1);
        for (joint, &v) in self.joints.iter().zip(q) {
            t = t * joint.origin * joint.motion(v);
            frames.push(t);
        }
        frames.push(t * self.tip);
        Ok(frames)
    }

    /// The joints' names, in chain order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// The same chain ending at a tool fixed to its tip: `tip_T_tool` is appended, and the tip
    /// frame is named `tool`.
    pub fn with_tool(mut self, tip_t_tool: Transform, tool: &str) -> Chain {
        self.tip = self.tip * tip_t_tool;
        self.tip_frame = tool.to_string();
        self
    }

    /// The values of `q` outside their joint's limits.
    pub fn outside_limits(&self, q: &[f64]) -> Vec<OutsideLimits> {
        self.joints
            .iter()
            .zip(q)
            .enumerate()
            .filter_map(|(k, (j, &value))| {
                let limits = j.limits?;
                (!limits.contain(value)).then_some(OutsideLimits {
                    joint: k,
                    value,
                    limits,
                })
            })
            .collect()
    }
}

/// How many revolute joint values beyond a full turn (2π) make a recording look like degrees read as
/// radians: a fifth of them. In radians only continuous joints wound past a turn go there; in
/// degrees nearly every value above 6.3° does.
pub const DEGREES_FRACTION: f64 = 0.2;

/// Evidence that joint angles declared as radians are degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LooksLikeDegrees {
    /// Revolute values beyond 2π in magnitude.
    pub beyond_a_turn: usize,
    /// Revolute values in all.
    pub revolute_values: usize,
    /// The largest magnitude seen, as read (radians declared).
    pub largest: f64,
    /// The first station (0-based) with a value beyond a turn.
    pub first_station: usize,
}

/// Whether the revolute values of `rows` (one slice per station, in chain order) look like degrees:
/// more than [`DEGREES_FRACTION`] of them beyond a full turn.
pub fn looks_like_degrees<'a>(chain: &Chain, rows: impl IntoIterator<Item = &'a [f64]>) -> Option<LooksLikeDegrees> {
    let (mut beyond, mut total, mut largest, mut first) = (0usize, 0usize, 0.0f64, None);
    for (k, row) in rows.into_iter().enumerate() {
        for (j, v) in chain.joints.iter().zip(row) {
            if j.kind == JointKind::Revolute {
                total += 1;
                largest = largest.max(v.abs());
                if v.abs() > std::f64::consts::TAU {
                    beyond += 1;
                    first.get_or_insert(k);
                }
            }
        }
    }
    let first_station = first?;
    (beyond as f64 > DEGREES_FRACTION * total as f64).then_some(LooksLikeDegrees {
        beyond_a_turn: beyond,
        revolute_values: total,
        largest,
        first_station,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn revolute(name: &str, origin: Transform, axis: Vector3<f64>) -> Joint {
        Joint {
            name: name.into(),
            kind: JointKind::Revolute,
            origin,
            axis,
            offset: 0.0,
            limits: Some(JointLimits {
                lower: -1.0,
                upper: 1.0,
            }),
        }
    }

    /// A planar two-link arm, whose tip position is known in closed form.
    #[test]
    fn a_planar_arm_reaches_where_trigonometry_says() {
        let (l1, l2) = (0.4, 0.3);
        let along_x = |l: f64| Transform::new(nalgebra::Matrix3::identity(), Vector3::new(l, 0.0, 0.0));
        let chain = Chain {
            base_frame: "base".into(),
            tip_frame: "tip".into(),
            joints: vec![
                revolute("a", Transform::identity(), Vector3::z()),
                revolute("b", along_x(l1), Vector3::z()),
            ],
            tip: along_x(l2),
        };
        let (q1, q2) = (0.3, -0.7);
        let t = chain.base_t_tip(&[q1, q2]).unwrap();
        let expected = Vector3::new(
            l1 * q1.cos() + l2 * (q1 + q2).cos(),
            l1 * q1.sin() + l2 * (q1 + q2).sin(),
            0.0,
        );
        assert!((t.translation - expected).norm() < 1e-15, "{}", t.translation);
        assert!((t.rotation - rot(&Vector3::z(), q1 + q2)).abs().max() < 1e-15);
        assert_eq!(
            chain.base_t_tip(&[0.1]),
            Err(KinematicsError::JointCount { got: 1, need: 2 })
        );
        assert!(
            matches!(chain.base_t_tip(&[0.1, f64::NAN]), Err(KinematicsError::NonFinite { joint }) if joint == "b")
        );
        let outside = chain.outside_limits(&[0.5, FRAC_PI_2]);
        assert_eq!(outside.len(), 1);
        assert_eq!(outside[0].joint, 1);
        // A tool 0.1 m further along the last link.
        let tooled = chain.clone().with_tool(along_x(0.1), "tcp");
        let t2 = tooled.base_t_tip(&[q1, q2]).unwrap();
        assert!(
            (t2.translation - t.translation - 0.1 * Vector3::new((q1 + q2).cos(), (q1 + q2).sin(), 0.0)).norm() < 1e-15
        );
        assert_eq!(tooled.tip_frame, "tcp");
    }

    #[test]
    fn degrees_are_told_from_radians_by_how_many_values_pass_a_turn() {
        let chain = Chain {
            base_frame: "b".into(),
            tip_frame: "t".into(),
            joints: vec![revolute("a", Transform::identity(), Vector3::z()); 2],
            tip: Transform::identity(),
        };
        let radians = [[0.5, -2.0], [3.0, 1.0]];
        assert_eq!(looks_like_degrees(&chain, radians.iter().map(|r| &r[..])), None);
        let degrees = [[30.0, -120.0], [3.0, 45.0]];
        let found = looks_like_degrees(&chain, degrees.iter().map(|r| &r[..])).unwrap();
        assert_eq!(
            (found.beyond_a_turn, found.revolute_values, found.largest),
            (3, 4, 120.0)
        );
        // One continuous joint wound past a turn, among many values, is radians.
        let wound = [[7.0, 0.1], [0.2, 0.3], [0.1, 0.2]];
        assert_eq!(looks_like_degrees(&chain, wound.iter().map(|r| &r[..])), None);
    }
}
