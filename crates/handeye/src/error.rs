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
    /// A translation farther than [`MAX_TRANSLATION_M`](crate::station::MAX_TRANSLATION_M) from its frame's
    /// origin: no robot cell is that large, so its units (or its exponent) are wrong.
    #[error(
        "station {station}: {side} pose translation is {metres:.3e} m, beyond the {} km any recording spans; check its units",
        crate::station::MAX_TRANSLATION_M / 1e3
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
        "no motion rotates the robot by more than {}° ({excluded} motions left out): \
         the rotation axes are undefined, so the mounting cannot be found; record stations that \
         differ by rotations of 20° or more",
        as_typed(min_angle.to_degrees())
    )]
    NoRotation {
        /// Motions left out for rotating too little.
        excluded: usize,
        /// The threshold, radians.
        min_angle: f64,
    },
    /// All motion axes are parallel or antiparallel: Theorem 4's condition fails.
    #[error(
        "the rotation axes of all motions are parallel (the largest angle between two of them is \
         {:.3}°, below {}°; common axis [{:.4}, {:.4}, {:.4}] in the {frame} frame): \
         the rotation of X about that axis and its translation along it are undetermined. Add stations \
         where the robot also rotates about an axis perpendicular to it (tilt the wrist by 20° or more \
         about another axis)",
        largest_angle.to_degrees(), as_typed(threshold.to_degrees()), axis[0], axis[1], axis[2]
    )]
    ParallelAxes {
        /// The largest angle between two motion axes, radians.
        largest_angle: f64,
        /// The threshold below which axes count as parallel, radians.
        threshold: f64,
        /// The common axis.
        axis: [f64; 3],
        /// The frame the axis is expressed in.
        frame: Frame,
    },
    /// Every motion axis is parallel to one direction k and the translations fix the rotation
    /// about it: X's translation along k is free, and nothing the user knows fixes it.
    #[error(
        "every motion turns about one direction, k = [{:.4}, {:.4}, {:.4}] in the base frame \
         ([{:.4}, {:.4}, {:.4}] in the gripper frame; the largest angle between two motion axes is \
         {:.3}°): X's rotation is determined, but its translation along k is not (the data alone \
         give it a σ of {}). It is solvable with one known value: the {} height along k, or the {} \
         offset along it; or add stations that tilt the wrist about another axis",
        axes.axis_base[0], axes.axis_base[1], axes.axis_base[2],
        axes.axis_gripper[0], axes.axis_gripper[1], axes.axis_gripper[2],
        axes.largest_axis_angle.to_degrees(), metres(axes.free_sigma),
        if *setup == crate::Setup::EyeInHand { "target's (the board's, in the base frame)" } else { "target's (on the tool, in the gripper frame)" },
        if *setup == crate::Setup::EyeInHand { "sensor's (from the flange, in the gripper frame)" } else { "sensor's (the camera's height, in the base frame)" }
    )]
    FreeAlongAxis {
        /// The common axis.
        axes: crate::freedom::ParallelAxes,
        /// The setup.
        setup: crate::Setup,
    },
    /// No motion rotates, and the translations determine X's rotation, but not its translation
    /// (a gantry): nothing the user knows fixes it.
    #[error(
        "no motion rotates (by more than {}°), so X's rotation is found from the translations, but \
         its translation is not determined at all: give the target's position (its origin in the \
         frame it is fixed in, a point touched with the tool) or the sensor's",
        as_typed(min_angle.to_degrees())
    )]
    FreeTranslation {
        /// The smallest motion rotation used, radians.
        min_angle: f64,
    },
    /// An answer was found, but its uncertainty along some direction exceeds the limits asked
    /// for: the data do not pin X down (the covariance at the optimum says so, whatever the reason).
    #[error(transparent)]
    LargeUncertainty(Box<LargeUncertainty>),
}

/// What [`Undetermined::LargeUncertainty`] found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "X is not determined well enough to use: {}. {}",
    large_parts(rotation, translation),
    large_advice(*near_parallel, *fits_other_setup, next_axis, *frame)
)]
pub struct LargeUncertainty {
    /// The least-determined rotation: axis (X's parent frame), 1σ and the limit, radians; `None`
    /// when within the limit.
    pub rotation: Option<Weakest>,
    /// The least-determined translation: direction, 1σ and the limit, metres; `None` when within
    /// the limit.
    pub translation: Option<Weakest>,
    /// The largest angle between motion axes, radians, when they are nearly parallel (the usual
    /// cause).
    pub near_parallel: Option<f64>,
    /// The other setup, when the stations fit it far better (then the likely cause).
    pub fits_other_setup: Option<crate::Setup>,
    /// The rotation axis the motions cover least.
    pub next_axis: [f64; 3],
    /// The frame of the axes.
    pub frame: Frame,
}

/// One least-determined direction of X and its 1σ against a limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weakest {
    /// The unit direction, in X's parent frame.
    pub axis: [f64; 3],
    /// Its 1σ (radians for rotation, metres for translation).
    pub sigma: f64,
    /// The limit it exceeds, same unit.
    pub limit: f64,
}

fn large_parts(rotation: &Option<Weakest>, translation: &Option<Weakest>) -> String {
    let mut parts = vec![];
    if let Some(r) = rotation {
        parts.push(format!(
            "its rotation about [{:.2}, {:.2}, {:.2}] has 1σ {:.2}° (the limit is {}°)",
            r.axis[0],
            r.axis[1],
            r.axis[2],
            r.sigma.to_degrees(),
            as_typed(r.limit.to_degrees())
        ));
    }
    if let Some(t) = translation {
        parts.push(format!(
            "its translation along [{:.2}, {:.2}, {:.2}] has 1σ {:.1} mm (the limit is {} mm)",
            t.axis[0],
            t.axis[1],
            t.axis[2],
            t.sigma * 1e3,
            as_typed(t.limit * 1e3)
        ));
    }
    parts.join(", and ")
}

/// A limit or threshold set in degrees or millimetres, back in them and printed as it was set (to
/// 12 significant figures: the round trip through radians leaves the last bit, and 2° would print
/// as 2.0000000000000004).
fn as_typed(value: f64) -> f64 {
    format!("{value:.11e}").parse().unwrap_or(value)
}

/// Why, and what to do: the other setup when it fits far better (no station would help then), else
/// the cause and the next station worth recording.
fn large_advice(
    near_parallel: Option<f64>,
    fits_other_setup: Option<crate::Setup>,
    next_axis: &[f64; 3],
    frame: Frame,
) -> String {
    if let Some(setup) = fits_other_setup {
        return format!("The stations fit the {setup} setup far better: they were likely solved with the wrong one");
    }
    format!(
        "{}. The next station worth recording rotates the wrist by 30° or more about [{:.2}, {:.2}, {:.2}] in the \
         {frame} frame",
        large_reason(near_parallel),
        next_axis[0],
        next_axis[1],
        next_axis[2]
    )
}

fn large_reason(near_parallel: Option<f64>) -> String {
    match near_parallel.map(f64::to_degrees) {
        Some(a) => format!(
            "The rotation axes of all motions are nearly parallel (at most {a:.2}° apart): the rotation about \
             that axis and the translation along it are poorly determined"
        ),
        None => "The motions are too few or too small for the noise of the poses".to_string(),
    }
}

/// A length for a message: "unbounded" when infinite, else millimetres or metres.
fn metres(m: f64) -> String {
    if !m.is_finite() {
        "unbounded".into()
    } else if m < 1.0 {
        format!("{:.1} mm", m * 1e3)
    } else {
        format!("{m:.1} m")
    }
}
