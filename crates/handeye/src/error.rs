//! Errors of the calibration. Station indices are 0-based positions in the slice the caller passed;
//! callers that read files map them back to line numbers.

use crate::methods::Method;
use crate::rotation::RotationDefect;
use crate::solver::SolverError;
use crate::station::{Frame, PoseSide};
use thiserror::Error;

/// Everything that can make a calibration refuse to give an answer.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum HandEyeError {
    /// A number in a pose is NaN or infinite.
    #[error("station {station}: {side} pose contains a non-finite number")]
    NonFinite {
        /// 0-based station index.
        station: usize,
        /// Which pose.
        side: PoseSide,
    },
    /// A translation farther than [`MAX_TRANSLATION_M`](crate::MAX_TRANSLATION_M) from its frame's
    /// origin: no robot cell is that large, so its units (or its exponent) are wrong.
    #[error(
        "station {station}: {side} pose translation is {metres:.3e} m, beyond the {} km any recording spans; check its units",
        crate::MAX_TRANSLATION_M / 1e3
    )]
    AbsurdTranslation {
        /// 0-based station index.
        station: usize,
        /// Which pose.
        side: PoseSide,
        /// Its length, metres.
        metres: f64,
    },
    /// A rotation matrix is not orthonormal with determinant +1.
    #[error("station {station}: {side} pose rotation is not a rotation matrix: {defect}")]
    InvalidRotation {
        /// 0-based station index.
        station: usize,
        /// Which pose.
        side: PoseSide,
        /// What is wrong with it.
        defect: RotationDefect,
    },
    /// Fewer stations than any method needs.
    #[error(
        "{got} station{} given; at least {need} are needed (two motions with non-parallel rotation axes)",
        if *got == 1 { "" } else { "s" }
    )]
    TooFewStations {
        /// Stations given.
        got: usize,
        /// Stations needed.
        need: usize,
    },
    /// The motions do not determine X, whatever the method.
    #[error(transparent)]
    Undetermined(#[from] Undetermined),
    /// A method could not solve data that the shared checks accepted.
    #[error("method {method} failed: {source}")]
    MethodFailed {
        /// The method.
        method: Method,
        /// Why.
        source: SolverError,
    },
}

/// Why the motions determine no X (Theorems 1 and 4): no method can answer, and more motions of the
/// right kind are what is missing.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Undetermined {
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
        /// The frame the axis is expressed in.
        frame: Frame,
    },
}
