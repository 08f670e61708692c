//! `import handeye`: hand-eye calibration from Python.
//!
//! - Drop-ins for OpenCV: `calibrate_hand_eye` (`cv2.calibrateHandEye`) and
//!   `calibrate_robot_world_hand_eye` (`cv2.calibrateRobotWorldHandEye`), with their arguments and
//!   return shapes, our methods behind them (`ml` by default), and an exception where OpenCV would
//!   return a wrong answer silently.
//! - The toolkit: `solve` (from (N, 4, 4) arrays `base_T_gripper` and `sensor_T_target`, a station
//!   file, or pictures), `read_stations`, `check`, `simulate`, `detect` and `calibrate_camera`, through
//!   the libraries the `handeye` command uses, so that `Result.to_json()` is its `--format json`.
//! - What an answer means in millimetres: `Result.predict` (working points in the base frame, with
//!   their 1σ), `Result.cross_validation`, and `compare` (how far X moved between two calibrations).
//! - Forward kinematics: `Kinematics` (a URDF, a DH table, a built-in arm) and
//!   `forward_kinematics`, the robot poses from joint angles as `handeye fk` computes them; inverse
//!   kinematics, `Kinematics.inverse` and `inverse_kinematics`, as `handeye ik`.
//! - Planning: `plan`, the stations to record and what they are predicted to give, as `handeye plan`.
//! - Recordings: `read_bag`, stations from a ROS bag or two timestamped streams, as `handeye bag`;
//!   `list_bag`, what a bag holds, as `handeye bag --list`.
//!
//! `a_T_b` maps points in frame b into frame a. Eye-in-hand, X = `gripper_T_sensor`; eye-to-hand,
//! X = `base_T_sensor`.
#![deny(missing_docs)]

mod arrays;
mod errors;
mod kinematics;
mod opencv;
mod options;
mod pictures;
mod planning;
mod recordings;
mod results;
mod toolkit;

use pyo3::prelude::*;

/// Hand-eye calibration: a drop-in for cv2.calibrateHandEye, and the whole handeye toolkit from numpy.
///
/// `a_T_b` maps points in frame b into frame a. A robot pose is `base_T_gripper`, a sensor
/// observation `sensor_T_target`. Eye-in-hand, X = `gripper_T_sensor`; eye-to-hand, X =
/// `base_T_sensor`. See `help(handeye.solve)` and `help(handeye.calibrate_hand_eye)`.
#[pymodule(name = "handeye")]
mod handeye_module {
    #[pymodule_export]
    use super::errors::{DegenerateMotionError, HandEyeError, InputError, PictureError};
    #[pymodule_export]
    use super::kinematics::{PyKinematics, forward_kinematics, inverse_kinematics};
    #[pymodule_export]
    use super::opencv::{calibrate_hand_eye, calibrate_robot_world_hand_eye};
    #[pymodule_export]
    use super::pictures::{calibrate_camera, detect};
    #[pymodule_export]
    use super::planning::plan;
    #[pymodule_export]
    use super::recordings::{list_bag, read_bag};
    #[pymodule_export]
    use super::results::{Check, SolveResult};
    #[pymodule_export]
    use super::toolkit::{_time_calibrate, check, compare, read_stations, simulate, solve};

    use pyo3::prelude::*;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        let methods: Vec<&str> = handeye::Method::ALL.iter().map(|m| m.name()).collect();
        m.add("METHODS", pyo3::types::PyTuple::new(m.py(), methods)?)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        Ok(())
    }
}
