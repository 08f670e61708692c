//! Hand-eye calibration: finding where a sensor is mounted on a robot (eye-in-hand), or where a fixed
//! sensor stands relative to the robot base (eye-to-hand), from recorded robot and sensor poses.
//!
//! The method follows Y. C. Shiu and S. Ahmad, "Finding the Mounting Position of a Sensor by Solving a
//! Homogeneous Transform Equation of the Form AX = XB". Module names follow the paper's sections and
//! the code cites its equation numbers:
//!
//! - [`rotation`]: §2, `Rot(k, θ)` (eq. 2.2) and the axis–angle of a rotation matrix (eq. 2.5–2.8).
//! - [`transform`]: homogeneous transforms (eq. 2.1) as rotation + translation.
//! - [`station`]: one robot pose `base_T_gripper` (the paper's T6) and one sensor observation
//!   `sensor_T_target` (the paper's OBJ), and the two setups.
//! - [`motion`]: §1, a motion between two stations, A = T6ᵢ⁻¹ T6ⱼ and B = OBJᵢ OBJⱼ⁻¹, and which pairs
//!   of stations are used.
//! - [`one_equation`]: §3, the two-degree-of-freedom general solution of one A X = X B and its
//!   solvability (Lemma 4).
//! - [`shiu_ahmad`]: §4, the unique solution from two or more motions (eq. 4.5–4.8).
//! - [`solver`]: the abstraction every method implements, and the other methods users know:
//!   [`tsai_lenz`], [`park_martin`], [`horaud_dornaika`], [`andreff`], [`daniilidis`] (A X = X B) and
//!   [`shah`], [`li`] (A X = Z B).
//! - [`uniqueness`]: Theorem 4 and eq. 4.13–4.14.
//! - [`refine`] and [`maximum_likelihood`]: the default method, maximum likelihood from the absolute
//!   poses, with noise estimation, covariance and outlier rejection.
//! - [`diagnosis`]: what is wrong with a recording (conventions, coverage, bad stations).
//! - [`calibration`]: the whole pipeline, stations → motions → solver → estimate → residuals.
//! - [`simulate`]: realistic simulated runs with known truth.
//!
//! Data flows one way: stations → motions → solver → estimate → report. The library does no I/O.
#![deny(missing_docs)]

pub mod andreff;
pub mod calibration;
pub mod daniilidis;
pub mod diagnosis;
pub mod error;
pub mod horaud_dornaika;
pub mod li;
pub mod maximum_likelihood;
pub mod motion;
pub mod one_equation;
pub mod park_martin;
pub mod refine;
pub mod rotation;
pub mod shah;
pub mod shiu_ahmad;
pub mod simulate;
pub mod solver;
pub mod station;
pub mod transform;
pub mod tsai_lenz;
pub mod uniqueness;

pub use calibration::{
    Calibration, Residuals, SolveOptions, StationResidual, Warning, WarningKind, calibrate, calibrate_all,
};
pub use error::HandEyeError;
pub use solver::{Method, Solver};
pub use station::{Setup, Station};
pub use transform::Transform;
