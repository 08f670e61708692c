//! Hand-eye calibration: finding where a sensor is mounted on a robot (eye-in-hand), or where a fixed
//! sensor stands relative to the robot base (eye-to-hand), from recorded robot and sensor poses.
//!
//! ```
//! use handeye::{NoiseModel, Setup, SimulationConfig, SolveOptions, calibrate, simulate};
//!
//! // A camera on the wrist, 20 stations, 0.1° / 1 mm of sensor noise (radians and metres).
//! let run = simulate(&SimulationConfig {
//!     stations: 20,
//!     setup: Setup::EyeInHand,
//!     noise: NoiseModel {
//!         sensor_rot: 0.1f64.to_radians(),
//!         sensor_trans: 0.001,
//!         ..NoiseModel::default()
//!     },
//!     seed: 7,
//!     ..SimulationConfig::default()
//! })?;
//! let cal = calibrate(&run.stations, Setup::EyeInHand, &SolveOptions::default())?;
//! // X = gripper_T_sensor, within millimetres of the truth, with its uncertainty.
//! assert!(cal.transform.translation_distance(&run.transform) < 0.005);
//! assert!(cal.transform.rotation_distance(&run.transform).to_degrees() < 0.2);
//! let sigma = cal.refinement.and_then(|r| r.uncertainty).expect("ml reports its covariance");
//! assert!(sigma.translation_1sigma.iter().all(|s| *s > 0.0 && *s < 0.005));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The method follows Y. C. Shiu and S. Ahmad, "Finding the Mounting Position of a Sensor by Solving a
//! Homogeneous Transform Equation of the Form AX = XB", whose section and equation numbers the code
//! cites. The default method is maximum likelihood from the absolute poses ([`Method::Ml`]); every
//! method users know from OpenCV is there too ([`Method::ALL`]).
//!
//! What a caller uses: [`Station`]s (a `base_T_gripper` and a `sensor_T_target` each) and a [`Setup`]
//! go into [`calibrate`] (one [`Method`], chosen in [`SolveOptions`]) or [`calibrate_all`] (every
//! method); a [`Calibration`] comes out, with X, the second constant, residuals, [`Warning`]s and, for
//! `ml`, a [`Refinement`] with noise, uncertainty and outliers. [`diagnose`] says what is wrong with a
//! recording; [`simulate()`] makes one with known truth. Errors are [`HandEyeError`]. Warnings and
//! findings carry figures, not sentences: the `handeye-io` crate phrases them.
//!
//! Inside, data flows one way, stations → motions → solver → estimate → refinement, and each module
//! depends only on those listed before it:
//!
//! 1. `rotation` — §2: `Rot(k, θ)` (eq. 2.2), axis–angle (eq. 2.5–2.8), exp/log, projections (public
//!    as [`geometry`]); [`lm`] — the one Levenberg–Marquardt driver of the workspace; [`consensus`] —
//!    the one consensus search over stations (RANSAC, least median, MSAC), for any [`consensus::Estimator`].
//! 2. `transform` — homogeneous transforms (eq. 2.1).
//! 3. `station` — a station (the paper's T6 and OBJ), the two setups; [`kinematics`] — T6 from joint
//!    angles (chains, DH tables, built-in arms).
//! 4. `motion` — §1: A = T6ᵢ⁻¹ T6ⱼ, B = OBJᵢ OBJⱼ⁻¹, which pairs of stations are used.
//! 5. `one_equation` — §3: the general solution of one A X = X B, solvability (Lemma 4).
//! 6. `linear` — least-squares systems several methods share (eq. 4.5, eq. 4.7–4.8, A X = Z B).
//! 7. `uniqueness` — Theorem 4, eq. 4.13–4.14.
//! 8. `refine` — maximum-likelihood refinement and its covariance; `simulate` — simulated runs;
//!    `freedom` — what parallel axes (a SCARA) or no rotation (a gantry) leave free, how a run is
//!    classified, and what the user fixes of it; [`plan`] — which stations to record: the information
//!    each would add about X under the fit's own model, and a D-optimal choice of them.
//! 9. `solver` — the trait every method implements.
//! 10. `methods` — one file per method, and the list of them ([`Method`]).
//! 11. `error` — what can go wrong.
//! 12. `calibration` — the pipeline; `diagnosis` — what is wrong with a recording, on top of it.
//! 13. `prediction` — what an answer means at a working point, in mm, and how two answers differ;
//!     `cross_validation` — each station predicted by the answer of the others.
//!
//! The library does no I/O and prints nothing.
#![deny(missing_docs)]
#![warn(unreachable_pub)]

mod calibration;
pub mod consensus;
mod cross_validation;
mod diagnosis;
mod error;
mod freedom;
pub mod kinematics;
mod linear;
pub mod lm;
mod methods;
mod motion;
mod one_equation;
pub mod plan;
mod prediction;
mod refine;
mod rotation;
mod scale;
mod simulate;
mod solver;
mod station;
#[cfg(test)]
mod testing;
pub mod timeline;
mod transform;
mod uniqueness;
mod variance_components;

pub use calibration::{
    ANGLE_MISMATCH_WARN_DEG, AXIAL_MISMATCH_WARN_M, Calibration, DEFAULT_MIN_MOTION_ANGLE_DEG, Implausible,
    MAX_ALL_PAIRS, MAX_PLAUSIBLE_MOUNTING_M, MAX_PLAUSIBLE_SENSOR_DISTANCE_M, MIN_STATIONS, ML_MAX_MOTIONS,
    MethodResult, MotionCheck, Residuals, RmsResiduals, SigmaLimits, SolveOptions, StationResidual, Warning,
    WarningKind, calibrate, calibrate_all, default_row, implausible, residuals, validate_stations,
};
pub use cross_validation::{CrossValidation, FOLDS, HeldOutStation, LEAVE_ONE_OUT_MAX, cross_validate};
pub use diagnosis::{Diagnosis, Finding, FindingKind, Mistake, Severity, Verdict, diagnose, joint_reading_mistake};
pub use error::{HandEyeError, LargeUncertainty, Undetermined, Weakest};
pub use freedom::{
    Constraint, FREE_SIGMA_RATIO, FREE_VALUE, Freedom, HeldBy, HeldDirection, Known, MotionClass, ParallelAxes,
    SNAP_DEG,
};
pub use lm::{FitStatus, LmOptions};
pub use methods::{Method, UnknownMethod};
pub use one_equation::Solvability;
pub use prediction::{
    Answer, EllipsoidAxis, ErrorTerm, PointPrediction, PointShift, Prediction, Shift, Sighting, board_point, compare,
    locate_points, predict, predict_point, reference_station, touch_sigmas,
};
pub use refine::{
    HeldObject, NOISE_BELOW_DATA_FRACTION, NoiseModel, NoiseSpec, Refinement, RobotNoise, RobotShare, Uncertainty,
};
pub use rotation::{ROTATION_TOLERANCE, RotationDefect};
pub use scale::{SensorScale, sensor_scale};
pub use simulate::{
    MAX_SIMULATED_STATIONS, OUTLIER_MAX_ROTATION, OUTLIER_MAX_TRANSLATION, SimulatedRobot, Simulation,
    SimulationConfig, SimulationError, simulate,
};
pub use solver::{LinearSystem, MethodNote, SolverError};
pub use station::{Frame, MAX_TRANSLATION_M, PoseSide, Setup, Station, UnknownSetup};
pub use transform::{QUATERNION_NORM_TOLERANCE, QuaternionNormError, Transform};
pub use uniqueness::{NEAR_PARALLEL_AXES_DEG, PARALLEL_AXES_DEG, Uniqueness};

/// SO(3) and SE(3) for the crates built on this one: the rotation functions every solver uses, with
/// the guards fuzzing forced on them (non-finite and subnormal input, bounded decompositions).
pub mod geometry {
    pub use crate::rotation::{MAX_SWEEPS, conditioned, exp_rotation, log_rotation, nearest_rotation, skew};
    pub use crate::transform::Transform;
}
