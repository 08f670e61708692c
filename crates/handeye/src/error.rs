//! Errors of the library. Station indices are 0-based positions in the slice the caller passed;
//! callers that read files map them back to line numbers.

use thiserror::Error;

/// Everything that can make a calibration refuse to give an answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HandEyeError {
    /// A number in a pose is NaN or infinite.
    #[error("station {station}: {what} contains a non-finite number")]
    NonFinite {
        /// 0-based station index.
        station: usize,
        /// Which pose: "robot pose" or "sensor pose".
        what: &'static str,
    },
    /// A rotation matrix is not orthonormal with determinant +1.
    #[error("station {station}: {what} rotation is not a rotation matrix: {reason}")]
    InvalidRotation {
        /// 0-based station index.
        station: usize,
        /// Which pose: "robot pose" or "sensor pose".
        what: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A quaternion is too far from unit length to be a rotation.
    #[error("quaternion has norm {norm}, more than {tolerance} away from 1")]
    NonUnitQuaternion {
        /// Its Euclidean norm.
        norm: f64,
        /// The tolerance that was exceeded.
        tolerance: f64,
    },
    /// Fewer stations than the method needs.
    #[error("{got} stations given; at least {need} are needed (two motions with non-parallel rotation axes)")]
    TooFewStations {
        /// Stations given.
        got: usize,
        /// Stations needed.
        need: usize,
    },
    /// No motion rotates enough to carry a rotation axis (Theorem 1 needs R_A ≠ I).
    #[error(
        "no motion rotates the robot by more than {min_angle_deg}° ({excluded} motions left out): \
         the rotation axes are undefined, so the mounting cannot be found; record stations that \
         differ by rotations of 20° or more"
    )]
    NoRotation {
        /// Motions left out for rotating too little.
        excluded: usize,
        /// The threshold, degrees.
        min_angle_deg: f64,
    },
    /// All motion axes are parallel or antiparallel: Theorem 4's condition fails.
    #[error(
        "the rotation axes of all motions are parallel (the largest angle between two of them is \
         {largest_angle_deg:.3}°, below {threshold_deg}°; common axis [{:.4}, {:.4}, {:.4}] in the {frame} frame): \
         the rotation of X about that axis and its translation along it are undetermined. Add stations \
         where the robot also rotates about an axis perpendicular to it (tilt the wrist by 20° or more \
         about another axis)",
        axis[0], axis[1], axis[2]
    )]
    ParallelAxes {
        /// The largest angle between two motion axes, degrees.
        largest_angle_deg: f64,
        /// The threshold below which axes count as parallel, degrees.
        threshold_deg: f64,
        /// The common axis.
        axis: [f64; 3],
        /// The frame the axis is expressed in ("gripper" or "base").
        frame: &'static str,
    },
    /// A method name that does not exist.
    #[error("unknown method '{name}'; valid methods: {valid}")]
    UnknownMethod {
        /// What was asked for.
        name: String,
        /// The valid names, comma separated.
        valid: String,
    },
    /// A method could not solve data that the shared checks accepted.
    #[error("method {method} failed: {reason}")]
    MethodFailed {
        /// The method's name.
        method: String,
        /// Why.
        reason: String,
    },
    /// A setup name that does not exist.
    #[error("unknown setup '{name}'; valid setups: eye-in-hand, eye-to-hand")]
    UnknownSetup {
        /// What was asked for.
        name: String,
    },
    /// A simulation was asked for with impossible parameters.
    #[error("invalid simulation: {0}")]
    InvalidSimulation(String),
}
