//! The keyword arguments Python passes, as the request layer's requests: every range, default and
//! rule is `handeye-request`'s, the same the command line applies. This module only spells the
//! options as Python writes them.

use crate::errors::{angle_unit, length_unit, refused};
use handeye::{Method, Setup, SolveOptions};
use handeye_io::StationSource;
use handeye_request::{ColumnsRequest, NoiseRequest, Opt, SigmaRequest, SolveRequest};
use handeye_vision::PoseNoise;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

pub(crate) fn setup_of(setup: &str) -> PyResult<Setup> {
    setup
        .parse()
        .map_err(|e: handeye::UnknownSetup| PyValueError::new_err(e.to_string()))
}

pub(crate) fn method_named(method: &str) -> PyResult<Method> {
    method
        .parse()
        .map_err(|e: handeye::UnknownMethod| PyValueError::new_err(e.to_string()))
}

/// The σ beyond which an answer is refused, or `None` when `allow_undetermined`.
pub(crate) fn sigma_limits(
    max_rot_sigma_deg: f64,
    max_trans_sigma_mm: f64,
    allow_undetermined: bool,
) -> PyResult<Option<handeye::SigmaLimits>> {
    SigmaRequest {
        max_rot_sigma_deg,
        max_trans_sigma_mm,
        allow_undetermined,
    }
    .limits()
    .map_err(refused)
}

/// The noise and the small-rotation bound, as given.
pub(crate) struct Noise {
    pub(crate) rot_noise_deg: Option<f64>,
    pub(crate) trans_noise_mm: Option<f64>,
    pub(crate) robot_rot_noise_deg: Option<f64>,
    pub(crate) robot_trans_noise_mm: Option<f64>,
    pub(crate) min_rotation_deg: f64,
}

impl Noise {
    fn request(&self) -> NoiseRequest {
        NoiseRequest {
            sensor_rot_deg: self.rot_noise_deg,
            sensor_trans_mm: self.trans_noise_mm,
            robot_rot_deg: self.robot_rot_noise_deg,
            robot_trans_mm: self.robot_trans_noise_mm,
        }
    }

    pub(crate) fn options(
        &self,
        method: Method,
        known: handeye_request::KnownRequest,
        allow_undetermined: bool,
    ) -> PyResult<SolveOptions> {
        SolveRequest {
            method,
            min_rotation_deg: self.min_rotation_deg,
            noise: self.request(),
            known,
            allow_undetermined,
        }
        .options()
        .map_err(refused)
    }

    /// The robot noise for the pixel-level fit, when either level is given.
    pub(crate) fn robot(&self) -> Option<PoseNoise> {
        self.request().robot()
    }
}

/// How a station file's columns are written: the `--robot-format`, `--robot-rotation`,
/// `--sensor-rotation`, `--units`, `--angles`, `--sensor-file` and `--join` of the command line.
pub(crate) struct Columns<'a> {
    pub(crate) robot_format: &'a str,
    pub(crate) robot_rotation: &'a str,
    pub(crate) sensor_rotation: &'a str,
    pub(crate) units: &'a str,
    pub(crate) angles: &'a str,
    pub(crate) sensor_file: Option<PathBuf>,
    pub(crate) join: &'a str,
    /// The robot columns are joints, read with these kinematics.
    pub(crate) robot_joints: Option<&'a crate::kinematics::PyKinematics>,
    /// The robot's and the sensor's translation units, when not `units`.
    pub(crate) robot_units: Option<&'a str>,
    pub(crate) sensor_units: Option<&'a str>,
    /// The robot columns are joints of this built-in model (`robot_joints` names any other).
    pub(crate) robot_model: Option<&'a str>,
    /// The folder of the pictures, when not the station file's.
    pub(crate) images: Option<PathBuf>,
    /// The file's own names of columns: ours to theirs.
    pub(crate) columns: Option<std::collections::HashMap<String, String>>,
}

impl Columns<'_> {
    pub(crate) fn source(&self, file: PathBuf) -> PyResult<StationSource> {
        let (units, angles) = (length_unit(self.units)?, angle_unit(self.angles)?);
        let side = |option, u: Option<&str>| u.map(|u| crate::errors::unit_of(option, u)).transpose();
        let robot_units = side(Opt::RobotUnits, self.robot_units)?;
        let sensor_units = side(Opt::SensorUnits, self.sensor_units)?;
        let robot_mm = robot_units.unwrap_or(units).is_millimetres();
        let joints = match (self.robot_joints, self.robot_model) {
            (Some(_), Some(_)) => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "robot_joints= and robot_model= both name the kinematics: give one",
                ));
            }
            (Some(k), None) => Some(k.layout(angles.is_degrees(), robot_mm)),
            (None, Some(name)) => Some(handeye_io::JointLayout {
                kinematics: handeye_io::KinematicsSpec::Model(
                    handeye_request::robot_model(name).map_err(crate::errors::refused)?,
                ),
                degrees: angles.is_degrees(),
                millimetres: robot_mm,
                tool: None,
                dh_convention: None,
            }),
            (None, None) => None,
        };
        let request = ColumnsRequest {
            robot_format: handeye_request::robot_format(self.robot_format).map_err(refused)?,
            robot_rotation: handeye_request::rotation_layout(Opt::RobotRotation, self.robot_rotation)
                .map_err(refused)?,
            sensor_rotation: handeye_request::rotation_layout(Opt::SensorRotation, self.sensor_rotation)
                .map_err(refused)?,
            units,
            robot_units,
            sensor_units,
            angles,
            sensor_file: self.sensor_file.clone(),
            join: handeye_request::join(self.join).map_err(refused)?,
            joints,
            pictures: self.images.clone(),
            columns: {
                let mut given: Vec<String> = self
                    .columns
                    .iter()
                    .flatten()
                    .map(|(ours, theirs)| format!("{ours}={theirs}"))
                    .collect();
                given.sort();
                handeye_request::column_names(&given).map_err(refused)?
            },
        };
        Ok(request.source(file))
    }
}
