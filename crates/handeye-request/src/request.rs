//! Validated requests: what a front end asks for, in the user's units, turned into the libraries'
//! options in SI units. Each rule that both front ends apply (a range, a default, which camera,
//! which options go together) is here once.

use crate::error::{Opt, RequestError};
use crate::quantity::{DEFAULT_MAX_ROT_SIGMA_DEG, DEFAULT_MAX_TRANS_SIGMA_MM, Quantity, check_station_count};
use crate::units::{AngleUnit, LengthUnit};
use handeye::kinematics::RobotModel;
use handeye::{Method, NoiseModel, NoiseSpec, Setup, SigmaLimits, SimulationConfig, SolveOptions};
use handeye_io::{Join, JointLayout, Layout, PoseSpec, RobotFormat, RotationSpec, StationSource};
use handeye_vision::{CalibrationFlags, CameraChoice, CornerRefinement, PixelFitOptions, PoseNoise, read_camera};
use std::path::PathBuf;

/// `value` checked against `quantity`'s range, refused as `option`'s.
pub(crate) fn checked(quantity: Quantity, option: Opt, value: f64) -> Result<f64, RequestError> {
    quantity
        .check(value)
        .map_err(|error| RequestError::Value { option, error })
}

/// [`checked`] on a value that may be missing.
fn checked_optional(quantity: Quantity, option: Opt, value: Option<f64>) -> Result<Option<f64>, RequestError> {
    quantity
        .check_optional(value)
        .map_err(|error| RequestError::Value { option, error })
}

/// A simulated run as a user asks for it: noise in degrees and millimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationRequest {
    /// Stations.
    pub stations: usize,
    /// The setup.
    pub setup: Setup,
    /// The random seed.
    pub seed: u64,
    /// The sensor's rotation σ.
    pub sensor_rot_deg: f64,
    /// The sensor's translation σ.
    pub sensor_trans_mm: f64,
    /// The robot's rotation σ.
    pub robot_rot_deg: f64,
    /// The robot's translation σ.
    pub robot_trans_mm: f64,
    /// The share of sensor poses corrupted.
    pub outliers: f64,
    /// The kind of robot.
    pub robot: SimulatedRobotRequest,
    /// A SCARA's tilt between its axes, degrees.
    pub tilt_deg: f64,
}

/// The kind of robot a simulation drives, as users name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SimulatedRobotRequest {
    /// A six-axis arm.
    #[default]
    Arm,
    /// A SCARA.
    Scara,
    /// A gantry.
    Gantry,
}

impl SimulatedRobotRequest {
    /// From its name: `arm`, `scara` or `gantry`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "arm" => Some(Self::Arm),
            "scara" => Some(Self::Scara),
            "gantry" => Some(Self::Gantry),
            _ => None,
        }
    }
}

impl SimulationRequest {
    /// Each setting checked against its range, in the library's units.
    pub fn config(&self) -> Result<SimulationConfig, RequestError> {
        let rot = |option, v| checked(Quantity::SimulatedRotationNoise, option, v).map(f64::to_radians);
        let trans = |option, v| checked(Quantity::SimulatedTranslationNoise, option, v).map(|v| v * 1e-3);
        Ok(SimulationConfig {
            stations: check_station_count(self.stations)?,
            setup: self.setup,
            noise: NoiseModel {
                sensor_rot: rot(Opt::SensorRotationNoise, self.sensor_rot_deg)?,
                sensor_trans: trans(Opt::SensorTranslationNoise, self.sensor_trans_mm)?,
                robot_rot: rot(Opt::RobotRotationNoise, self.robot_rot_deg)?,
                robot_trans: trans(Opt::RobotTranslationNoise, self.robot_trans_mm)?,
            },
            seed: self.seed,
            outlier_fraction: checked(Quantity::OutlierFraction, Opt::OutlierFraction, self.outliers)?,
            robot: match self.robot {
                SimulatedRobotRequest::Arm => handeye::SimulatedRobot::Arm,
                SimulatedRobotRequest::Scara => handeye::SimulatedRobot::Scara {
                    tilt: checked(Quantity::ScaraTilt, Opt::ScaraTilt, self.tilt_deg)?.to_radians(),
                },
                SimulatedRobotRequest::Gantry => handeye::SimulatedRobot::Gantry,
            },
        })
    }
}

/// The noise a user gives, degrees and millimetres; `None` where not given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoiseRequest {
    /// The sensor's rotation σ (estimated when not given).
    pub sensor_rot_deg: Option<f64>,
    /// The sensor's translation σ (estimated when not given).
    pub sensor_trans_mm: Option<f64>,
    /// The robot's rotation σ (estimated when neither robot level is given, 0 when only the
    /// other is).
    pub robot_rot_deg: Option<f64>,
    /// The robot's translation σ (likewise).
    pub robot_trans_mm: Option<f64>,
}

impl NoiseRequest {
    /// Each level checked against its range.
    pub fn validated(self) -> Result<NoiseRequest, RequestError> {
        let check = |opt, q, v| checked_optional(q, opt, v);
        Ok(NoiseRequest {
            sensor_rot_deg: check(
                Opt::SensorRotationNoise,
                Quantity::SensorRotationNoise,
                self.sensor_rot_deg,
            )?,
            sensor_trans_mm: check(
                Opt::SensorTranslationNoise,
                Quantity::SensorTranslationNoise,
                self.sensor_trans_mm,
            )?,
            robot_rot_deg: check(
                Opt::RobotRotationNoise,
                Quantity::RobotRotationNoise,
                self.robot_rot_deg,
            )?,
            robot_trans_mm: check(
                Opt::RobotTranslationNoise,
                Quantity::RobotTranslationNoise,
                self.robot_trans_mm,
            )?,
        })
    }

    /// In the library's units, radians and metres.
    pub fn spec(&self) -> NoiseSpec {
        NoiseSpec {
            sensor_rot: self.sensor_rot_deg.map(f64::to_radians),
            sensor_trans: self.sensor_trans_mm.map(|v| v * 1e-3),
            robot_rot: self
                .robot_given()
                .then(|| self.robot_rot_deg.unwrap_or(0.0).to_radians()),
            robot_trans: self.robot_given().then(|| self.robot_trans_mm.unwrap_or(0.0) * 1e-3),
        }
    }

    /// Whether either robot level is given (the robot's noise is then not estimated).
    fn robot_given(&self) -> bool {
        self.robot_rot_deg.is_some() || self.robot_trans_mm.is_some()
    }

    /// The robot noise for the pixel-level fit, when either level is given (the other then 0); when
    /// neither is, the pixel fit estimates it.
    pub fn robot(&self) -> Option<PoseNoise> {
        let spec = self.spec();
        Some(PoseNoise {
            rotation: spec.robot_rot?,
            translation: spec.robot_trans?,
        })
    }
}

/// When an answer is too uncertain to hand over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaRequest {
    /// The largest rotation 1σ about the least-determined axis, degrees.
    pub max_rot_sigma_deg: f64,
    /// The largest translation 1σ along the least-determined direction, millimetres.
    pub max_trans_sigma_mm: f64,
    /// Hand the answer over whatever its σ.
    pub allow_undetermined: bool,
}

impl Default for SigmaRequest {
    fn default() -> Self {
        SigmaRequest {
            max_rot_sigma_deg: DEFAULT_MAX_ROT_SIGMA_DEG,
            max_trans_sigma_mm: DEFAULT_MAX_TRANS_SIGMA_MM,
            allow_undetermined: false,
        }
    }
}

impl SigmaRequest {
    /// The limits in radians and metres, or `None` when the answer is handed over whatever its σ.
    pub fn limits(&self) -> Result<Option<SigmaLimits>, RequestError> {
        let rotation = checked(
            Quantity::MaxRotationSigma,
            Opt::MaxRotationSigma,
            self.max_rot_sigma_deg,
        )?;
        let translation = checked(
            Quantity::MaxTranslationSigma,
            Opt::MaxTranslationSigma,
            self.max_trans_sigma_mm,
        )?;
        Ok((!self.allow_undetermined).then(|| SigmaLimits {
            rotation: rotation.to_radians(),
            translation: translation * 1e-3,
        }))
    }
}

/// What `solve` is asked to do, beyond where the stations come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveRequest {
    /// The method.
    pub method: Method,
    /// Motions rotating less than this are left out, degrees.
    pub min_rotation_deg: f64,
    /// The noise given.
    pub noise: NoiseRequest,
    /// What the user knows of what the motions may leave free.
    pub known: KnownRequest,
    /// Answer even when the motions leave part of X free and nothing known fixes it.
    pub allow_undetermined: bool,
}

impl Default for SolveRequest {
    fn default() -> Self {
        SolveRequest {
            method: Method::Ml,
            min_rotation_deg: handeye::DEFAULT_MIN_MOTION_ANGLE_DEG,
            noise: NoiseRequest::default(),
            known: KnownRequest::default(),
            allow_undetermined: false,
        }
    }
}

impl SolveRequest {
    /// The library's options, every number checked.
    pub fn options(&self) -> Result<SolveOptions, RequestError> {
        let min = checked(Quantity::MinMotionRotation, Opt::MinRotation, self.min_rotation_deg)?;
        Ok(SolveOptions {
            method: self.method,
            min_motion_angle: min.to_radians(),
            noise: self.noise.validated()?.spec(),
            constraint: self.known.constraint()?,
            allow_undetermined: self.allow_undetermined,
            ..SolveOptions::default()
        })
    }
}

/// The largest known height, offset or position coordinate, metres: beyond it the value is in
/// another unit (or a slip).
pub const MAX_KNOWN_M: f64 = 100.0;

/// What a user knows that fixes what a SCARA's or a gantry's motions leave free: metres in the
/// frame the target or the sensor is fixed in (see [`handeye::Known`]), σ in millimetres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KnownRequest {
    /// The target origin's height along the common axis.
    pub target_height: Option<f64>,
    /// The sensor origin's offset along it.
    pub sensor_offset: Option<f64>,
    /// The target origin's position.
    pub target_position: Option<[f64; 3]>,
    /// The sensor origin's position.
    pub sensor_position: Option<[f64; 3]>,
    /// Its σ, millimetres (exact when not given).
    pub sigma_mm: Option<f64>,
}

impl KnownRequest {
    /// The constraint, checked: one value at most, finite and within [`MAX_KNOWN_M`], its σ in range.
    pub fn constraint(&self) -> Result<Option<handeye::Constraint>, RequestError> {
        use handeye::Known;
        let mut given: Vec<(Opt, Known)> = vec![];
        if let Some(v) = self.target_height {
            given.push((Opt::TargetHeight, Known::TargetHeight(v)));
        }
        if let Some(v) = self.sensor_offset {
            given.push((Opt::SensorOffset, Known::SensorOffset(v)));
        }
        if let Some(p) = self.target_position {
            given.push((Opt::TargetPosition, Known::TargetPosition(p)));
        }
        if let Some(p) = self.sensor_position {
            given.push((Opt::SensorPosition, Known::SensorPosition(p)));
        }
        if let [(a, _), (b, _), ..] = given.as_slice() {
            return Err(RequestError::TwoKnown(*a, *b));
        }
        let sigma = checked_optional(Quantity::KnownSigma, Opt::KnownSigma, self.sigma_mm)?.map(|s| s * 1e-3);
        let Some(&(option, known)) = given.first() else {
            return match sigma {
                Some(_) => Err(RequestError::SigmaWithoutKnown),
                None => Ok(None),
            };
        };
        let values: Vec<f64> = match known {
            Known::TargetHeight(v) | Known::SensorOffset(v) => vec![v],
            Known::TargetPosition(p) | Known::SensorPosition(p) => p.to_vec(),
        };
        let refuse = |why| RequestError::Numbers {
            option,
            given: values.iter().map(f64::to_string).collect::<Vec<_>>().join(" "),
            why,
        };
        if !values.iter().all(|v| v.is_finite()) {
            return Err(refuse("has a number that is not finite"));
        }
        if values.iter().any(|v| v.abs() > MAX_KNOWN_M) {
            return Err(refuse("is beyond 100 m: the value is in metres"));
        }
        Ok(Some(handeye::Constraint { known, sigma }))
    }
}

/// A known position as written: `"x y z"`, metres in the frame the target or the sensor is fixed in.
pub fn known_position(option: Opt, text: &str) -> Result<[f64; 3], RequestError> {
    let v = numbers(
        option,
        text,
        &[3],
        "is not a position: three numbers x y z, metres in the frame it is fixed in",
    )?;
    Ok([v[0], v[1], v[2]])
}

/// How a station file's columns are written.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnsRequest {
    /// A controller's convention, or the core and generic columns.
    pub robot_format: RobotFormat,
    /// The robot's rotation columns when no controller is named.
    pub robot_rotation: RotationSpec,
    /// The sensor's rotation columns.
    pub sensor_rotation: RotationSpec,
    /// The unit of translations (and prismatic joints, and a tool).
    pub units: LengthUnit,
    /// The unit of the robot's translations (and prismatic joints), when not `units`.
    pub robot_units: Option<LengthUnit>,
    /// The unit of the sensor's translations, when not `units`.
    pub sensor_units: Option<LengthUnit>,
    /// The unit of rotation vectors, Euler angles and revolute joints.
    pub angles: AngleUnit,
    /// A second file holding the sensor poses.
    pub sensor_file: Option<PathBuf>,
    /// How the two files' rows are paired.
    pub join: Join,
    /// The robot columns are joint values, read with these kinematics (its units are set from
    /// `units` and `angles`).
    pub joints: Option<JointLayout>,
    /// The folder of the pictures, when not the station file's.
    pub pictures: Option<PathBuf>,
    /// The file's own names of some columns.
    pub columns: handeye_io::ColumnNames,
}

impl Default for ColumnsRequest {
    fn default() -> Self {
        ColumnsRequest {
            robot_format: RobotFormat::Quaternion,
            robot_rotation: RotationSpec::Quaternion,
            sensor_rotation: RotationSpec::Quaternion,
            units: LengthUnit::Metres,
            robot_units: None,
            sensor_units: None,
            angles: AngleUnit::Radians,
            sensor_file: None,
            join: Join::Row,
            joints: None,
            pictures: None,
            columns: handeye_io::ColumnNames::default(),
        }
    }
}

/// A robot format's name, as users write it.
pub fn robot_format(name: &str) -> Result<RobotFormat, RequestError> {
    RobotFormat::from_name(name).ok_or_else(|| RequestError::RobotFormat {
        given: name.to_string(),
    })
}

/// A built-in robot model's name, as users write it.
pub fn robot_model(name: &str) -> Result<RobotModel, RequestError> {
    Ok(name.parse::<RobotModel>()?)
}

/// A rotation layout's name, as users write it, for the robot's or the sensor's columns.
pub fn rotation_layout(option: Opt, name: &str) -> Result<RotationSpec, RequestError> {
    RotationSpec::parse(name).map_err(|error| RequestError::RotationLayout { option, error })
}

/// How two files' rows are paired: `row`, or the name of a column both have. `column:NAME` names
/// a column whatever it is called, so that a column called `row` can be joined on too.
pub fn join(text: &str) -> Result<Join, RequestError> {
    match text.strip_prefix("column:").unwrap_or(text) {
        "" => Err(RequestError::EmptyJoin),
        _ if text == "row" => Ok(Join::Row),
        column => Ok(Join::Column(column.to_string())),
    }
}

impl ColumnsRequest {
    /// Where the stations of `file` come from.
    pub fn source(&self, file: PathBuf) -> StationSource {
        let degrees = self.angles.is_degrees();
        let robot_mm = self.robot_units.unwrap_or(self.units).is_millimetres();
        let sensor_mm = self.sensor_units.unwrap_or(self.units).is_millimetres();
        let spec = |rotation, millimetres| PoseSpec {
            rotation,
            millimetres,
            degrees,
        };
        StationSource {
            file,
            layout: Layout {
                robot_format: self.robot_format,
                robot: spec(self.robot_rotation, robot_mm),
                sensor: spec(self.sensor_rotation, sensor_mm),
            },
            sensor_file: self.sensor_file.clone(),
            join: self.join.clone(),
            joints: self.joints.clone().map(|j| JointLayout {
                degrees,
                millimetres: robot_mm,
                ..j
            }),
            pictures: self.pictures.clone(),
            columns: self.columns.clone(),
        }
    }
}

/// Where the camera of a picture run comes from.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraRequest {
    /// A camera file (OpenCV, ROS or ViSP).
    pub camera: Option<PathBuf>,
    /// Estimate the intrinsics from the same pictures.
    pub calibrate_camera: bool,
    /// Which intrinsics are held fixed when they are estimated or refined.
    pub flags: CalibrationFlags,
}

impl CameraRequest {
    /// The camera: read from its file, or to be estimated. A run from pictures needs one of them.
    pub fn choice(&self) -> Result<CameraChoice, RequestError> {
        match (&self.camera, self.calibrate_camera) {
            (Some(_), true) => Err(RequestError::Conflict(Opt::Camera, Opt::CalibrateCamera)),
            (Some(path), false) => read_camera(path)
                .map(CameraChoice::Given)
                .map_err(|error| RequestError::Camera {
                    path: path.clone(),
                    error,
                }),
            (None, true) => Ok(CameraChoice::Estimate(self.flags)),
            (None, false) => Err(RequestError::NoCamera),
        }
    }
}

/// Refuses options of picture runs given for poses (`given`: each option and whether it was set), and
/// a camera file given with estimating the camera, which exclude each other with or without pictures.
pub fn picture_options_without_target(given: &[(Opt, bool)], camera: &CameraRequest) -> Result<(), RequestError> {
    if camera.camera.is_some() && camera.calibrate_camera {
        return Err(RequestError::Conflict(Opt::Camera, Opt::CalibrateCamera));
    }
    match given.iter().find(|(_, set)| *set) {
        Some((option, _)) => Err(RequestError::NeedsTarget(*option)),
        None => Ok(()),
    }
}

/// What a run from pictures is asked to do, beyond the camera.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PictureRequest {
    /// Refine the camera file's intrinsics with X.
    pub refine_camera: bool,
    /// The corners' σ, pixels (estimated when not given).
    pub pixel_noise: Option<f64>,
    /// The half-size of OpenCV's corner window; `None`, the saddle-point refiner.
    pub subpix_window: Option<i64>,
}

/// How the corners are placed: OpenCV's window of `half` pixels either side, or the saddle-point
/// refiner.
pub fn corner_refinement(subpix_window: Option<i64>) -> Result<CornerRefinement, RequestError> {
    match subpix_window {
        None => Ok(CornerRefinement::SaddlePoint),
        Some(half) => Quantity::SubpixHalfWindow
            .check_whole(half)
            .map(|half| CornerRefinement::Subpix { half })
            .map_err(|error| RequestError::Value {
                option: Opt::SubpixWindow,
                error,
            }),
    }
}

impl PictureRequest {
    /// The pixel-level fit's options, with the robot noise the user gave (if any).
    pub fn pixel_options(
        &self,
        camera: &CameraRequest,
        robot_noise: Option<PoseNoise>,
    ) -> Result<PixelFitOptions, RequestError> {
        let pixel_noise = checked_optional(Quantity::PixelNoise, Opt::PixelNoise, self.pixel_noise)?;
        Ok(PixelFitOptions {
            pixel_noise,
            // Intrinsics estimated from the same pictures are refined with X: the maximum-likelihood
            // answer, and X's uncertainty then includes theirs. Held fixed, they left X 7σ off on a
            // simulated run.
            refine_camera: self.refine_camera || camera.calibrate_camera,
            flags: camera.flags,
            robot_noise,
        })
    }

    /// How the corners are placed.
    pub fn refinement(&self) -> Result<CornerRefinement, RequestError> {
        corner_refinement(self.subpix_window)
    }
}

/// The stations of a picture run come from the pictures: a second file of sensor poses does not
/// apply.
pub fn picture_source(source: &StationSource) -> Result<(), RequestError> {
    match source.sensor_file {
        Some(_) => Err(RequestError::SensorFileWithPictures),
        None => Ok(()),
    }
}

/// The file's own names of columns, each `OURS=THEIRS` (several in one, separated by commas):
/// `robot_x=x,robot_y=y` reads our `robot_x` from the file's `x`. A name given twice, on either
/// side, is refused.
pub fn column_names<S: AsRef<str>>(given: &[S]) -> Result<handeye_io::ColumnNames, RequestError> {
    let mut names: Vec<(String, String)> = Vec::new();
    for spec in given {
        for part in spec.as_ref().split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let refuse = |why| RequestError::ColumnName {
                given: part.to_string(),
                why,
            };
            let (ours, theirs) = part
                .split_once('=')
                .map(|(o, t)| (o.trim(), t.trim()))
                .filter(|(o, t)| !o.is_empty() && !t.is_empty())
                .ok_or_else(|| refuse("name a column as OURS=THEIRS, e.g. robot_x=x"))?;
            if names.iter().any(|(o, _)| o == ours) {
                return Err(refuse("that column is named twice"));
            }
            if names.iter().any(|(_, t)| t == theirs) {
                return Err(refuse("the file's column is given to two of ours"));
            }
            names.push((ours.to_string(), theirs.to_string()));
        }
    }
    Ok(handeye_io::ColumnNames(names))
}

/// A fix as a front end writes it: `--robot-units mm`, `robot_units='mm'`.
fn spell_fix(fix: &handeye_io::FixReport, spelling: &dyn crate::Spelling) -> String {
    let option = match fix.option {
        handeye_io::FixOption::Setup => Opt::Setup,
        handeye_io::FixOption::RobotUnits => Opt::RobotUnits,
        handeye_io::FixOption::SensorUnits => Opt::SensorUnits,
        handeye_io::FixOption::RobotRotation => Opt::RobotRotation,
        handeye_io::FixOption::SensorRotation => Opt::SensorRotation,
        _ => Opt::Angles,
    };
    spelling.with_value(option, &fix.value)
}

/// `report` with each warning's fixes spelled by `spelling` at the end of its message.
pub fn spelled(mut report: handeye_io::Report, spelling: &dyn crate::Spelling) -> handeye_io::Report {
    report.spell_fixes(&|f| spell_fix(f, spelling));
    report
}

/// `report` with each finding's fixes spelled by `spelling` at the end of its message.
pub fn spelled_check(mut report: handeye_io::CheckReport, spelling: &dyn crate::Spelling) -> handeye_io::CheckReport {
    report.spell_fixes(&|f| spell_fix(f, spelling));
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_checked_and_turned_into_si() {
        let asked = NoiseRequest {
            sensor_rot_deg: Some(0.1),
            sensor_trans_mm: Some(1.0),
            robot_rot_deg: None,
            robot_trans_mm: Some(0.5),
        };
        let spec = asked.validated().unwrap().spec();
        assert_eq!(spec.sensor_rot, Some(0.1f64.to_radians()));
        assert_eq!(spec.sensor_trans, Some(1e-3));
        assert_eq!((spec.robot_rot, spec.robot_trans), (Some(0.0), Some(0.5e-3)));
        assert_eq!(
            asked.robot(),
            Some(PoseNoise {
                rotation: 0.0,
                translation: 0.5e-3
            })
        );
        assert_eq!(NoiseRequest::default().robot(), None);
        let absurd = NoiseRequest {
            sensor_rot_deg: Some(46.0),
            ..asked
        };
        assert!(matches!(
            absurd.validated(),
            Err(RequestError::Value {
                option: Opt::SensorRotationNoise,
                ..
            })
        ));
    }

    #[test]
    fn sigma_limits_default_and_refuse_alike() {
        let limits = SigmaRequest::default().limits().unwrap().unwrap();
        assert_eq!((limits.rotation, limits.translation), (2f64.to_radians(), 0.025));
        let allowed = SigmaRequest {
            allow_undetermined: true,
            ..SigmaRequest::default()
        };
        assert_eq!(allowed.limits().unwrap(), None);
        let zero = SigmaRequest {
            max_trans_sigma_mm: 0.0,
            ..allowed
        };
        assert!(zero.limits().is_err(), "refused even when allowed");
    }

    #[test]
    fn a_camera_is_needed_once() {
        assert!(matches!(CameraRequest::default().choice(), Err(RequestError::NoCamera)));
        let estimate = CameraRequest {
            calibrate_camera: true,
            ..CameraRequest::default()
        };
        assert!(matches!(estimate.choice(), Ok(CameraChoice::Estimate(_))));
        let both = CameraRequest {
            camera: Some("c.yaml".into()),
            ..estimate.clone()
        };
        assert!(matches!(both.choice(), Err(RequestError::Conflict(..))));
        let pixel = PictureRequest::default().pixel_options(&estimate, None).unwrap();
        assert!(pixel.refine_camera, "estimated intrinsics are refined with X");
    }

    #[test]
    fn columns_carry_their_units_to_the_joints() {
        let asked = ColumnsRequest {
            units: LengthUnit::Millimetres,
            angles: AngleUnit::Degrees,
            ..ColumnsRequest::default()
        };
        let source = asked.source("s.csv".into());
        assert!(source.layout.robot.millimetres && source.layout.sensor.degrees);
        assert_eq!(join("row").unwrap(), Join::Row);
        assert!(matches!(join(""), Err(RequestError::EmptyJoin)));
        assert!(matches!(join("column:"), Err(RequestError::EmptyJoin)));
        assert_eq!(join("column:row").unwrap(), Join::Column("row".into()));
        assert_eq!(join("station").unwrap(), Join::Column("station".into()));
        assert_eq!(join("column:column:x").unwrap(), Join::Column("column:x".into()));
        assert!(matches!(robot_format("yaskawa"), Err(RequestError::RobotFormat { .. })));
    }
}

/// The farthest a working point may lie from the sensor, metres: beyond any sensor's range.
pub const MAX_WORK_POINT_M: f64 = 1000.0;

/// Numbers written in `text`, separated by spaces or commas.
fn numbers(option: Opt, text: &str, count: &[usize], why: &'static str) -> Result<Vec<f64>, RequestError> {
    let refuse = |why| RequestError::Numbers {
        option,
        given: handeye_io::bounded(text, 40).into_owned(),
        why,
    };
    let values: Vec<f64> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|w| !w.is_empty())
        .map(|w| w.parse::<f64>().map_err(|_| refuse(why)))
        .collect::<Result<_, _>>()?;
    if !count.contains(&values.len()) {
        return Err(refuse(why));
    }
    if !values.iter().all(|v| v.is_finite()) {
        return Err(refuse("has a number that is not finite"));
    }
    Ok(values)
}

/// Joint values as written: numbers separated by spaces or commas (their units the caller's), at
/// most 64 of them.
pub fn joint_values(option: Opt, text: &str) -> Result<Vec<f64>, RequestError> {
    numbers(
        option,
        text,
        &(1..=64).collect::<Vec<_>>(),
        "is not joint values: one number per joint, separated by spaces or commas",
    )
}

/// A keep-out box as written: `"x0 y0 z0 x1 y1 z1"`, metres in the base frame.
pub fn keep_out_box(text: &str) -> Result<[f64; 6], RequestError> {
    let v = numbers(
        Opt::KeepOut,
        text,
        &[6],
        "is not a box: six numbers x0 y0 z0 x1 y1 z1, metres in the base frame",
    )?;
    Ok([v[0], v[1], v[2], v[3], v[4], v[5]])
}

/// A working point as written: `"x y z"`, metres in the sensor frame.
pub fn work_point(text: &str) -> Result<nalgebra::Vector3<f64>, RequestError> {
    let v = numbers(
        Opt::At,
        text,
        &[3],
        "is not a point: three numbers x y z, metres in the sensor frame",
    )?;
    checked_work_point(text, [v[0], v[1], v[2]])
}

/// A working point given as numbers (Python's arrays), checked as [`work_point`] checks one.
pub fn checked_work_point(given: &str, p: [f64; 3]) -> Result<nalgebra::Vector3<f64>, RequestError> {
    let refuse = |why| RequestError::Numbers {
        option: Opt::At,
        given: handeye_io::bounded(given, 40).into_owned(),
        why,
    };
    if !p.iter().all(|v| v.is_finite()) {
        return Err(refuse("has a number that is not finite"));
    }
    if p.iter().any(|v| v.abs() > MAX_WORK_POINT_M) {
        return Err(refuse("is beyond 1000 m of the sensor: the point is in metres"));
    }
    Ok(nalgebra::Vector3::from(p))
}

/// A robot pose as written: `"x y z qw qx qy qz"` (metres, a unit quaternion, as a station file's
/// default columns), or the 16 numbers of a 4×4 matrix row by row.
pub fn robot_pose(text: &str) -> Result<handeye::Transform, RequestError> {
    pose(Opt::RobotPose, text)
}

/// A pose given to `option` as written, as [`robot_pose`] reads one.
pub fn pose(option: Opt, text: &str) -> Result<handeye::Transform, RequestError> {
    const WHY: &str = "is not a pose: x y z qw qx qy qz (metres, a unit quaternion), or the 16 numbers of a 4×4 \
                       matrix row by row";
    let v = numbers(option, text, &[7, 16], WHY)?;
    let refuse = |why| RequestError::Numbers {
        option,
        given: handeye_io::bounded(text, 40).into_owned(),
        why,
    };
    let pose = if v.len() == 7 {
        handeye::Transform::from_quaternion(nalgebra::Vector3::new(v[0], v[1], v[2]), [v[3], v[4], v[5], v[6]])
            .map_err(|_| refuse("has a quaternion that is not of unit length"))?
    } else {
        let m = nalgebra::Matrix4::from_row_slice(&v);
        if (m.fixed_view::<1, 4>(3, 0) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).amax() > 1e-9 {
            return Err(refuse("is a matrix whose bottom row is not 0 0 0 1"));
        }
        handeye::Transform::checked(m.fixed_view::<3, 3>(0, 0).into(), m.fixed_view::<3, 1>(0, 3).into())
            .map_err(|_| refuse("is a matrix whose rotation is not one"))?
    };
    if pose.translation.amax() > handeye::MAX_TRANSLATION_M {
        return Err(refuse("is beyond 1000 km: the pose is in metres"));
    }
    Ok(pose)
}

/// The σ limit of `compare` and `verify`.
pub fn max_sigma(value: Option<f64>) -> Result<f64, RequestError> {
    match value {
        Some(v) => checked(Quantity::MaxSigma, Opt::MaxSigma, v),
        None => Ok(crate::quantity::DEFAULT_MAX_SIGMA),
    }
}

/// Beyond this many stations the cross-validation (ten solves of nine tenths of them) is run only
/// when asked for: at 20,000 stations it takes seven times the solve.
pub const CROSS_VALIDATION_MAX_STATIONS: usize = 5_000;

/// What a front end asks of an answer's accuracy: the working points (none: the board's mean
/// position) and whether to cross-validate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AccuracyRequest {
    /// Working points, sensor frame, metres (checked by [`work_point`]).
    pub points: Vec<nalgebra::Vector3<f64>>,
    /// Whether to cross-validate (each station predicted by the answer of the others), up to
    /// [`CROSS_VALIDATION_MAX_STATIONS`].
    pub cross_validation: bool,
    /// Cross-validate beyond [`CROSS_VALIDATION_MAX_STATIONS`] too.
    pub cross_validation_always: bool,
}

/// A prediction of `cal`'s as reports give it: its stations numbered by `number`, and whether its
/// sensor term carries the robot's translation noise too (estimated from poses, never separable).
pub fn prediction_report(
    cal: &handeye::Calibration,
    prediction: &handeye::Prediction,
    number: &handeye_io::Numbering<'_>,
) -> handeye_io::PredictionReport {
    let inseparable = cal.refinement.as_ref().is_some_and(|r| {
        matches!(
            r.robot_noise,
            handeye::RobotNoise::Estimated {
                translation_separable: false,
                ..
            }
        )
    });
    handeye_io::PredictionReport::new(prediction, inseparable, number)
}

/// Each station's RMS corner error, pixels, from the poses a cross-validation predicted.
pub type CornerErrors<'a> = dyn Fn(&handeye::CrossValidation) -> Vec<Option<f64>> + 'a;

/// What a run from pictures adds to its accuracy: the corners' error of each station predicted by
/// the others, and how well a picture locates the board (PnP's pose covariance at the pixel noise,
/// over the run's pictures).
pub struct PictureAccuracy<'a> {
    /// The cross-validation's corner errors.
    pub corner_errors: &'a CornerErrors<'a>,
    /// The board pose's covariance from one picture ([`handeye::Sighting::pose_covariance`]).
    pub pose_covariance: nalgebra::Matrix6<f64>,
}

/// `report` with its accuracy sections: the predictions at the working points (`ml`, which has a
/// covariance), and the cross-validation of `stations` solved with `options`. `number` numbers the
/// stations as the report does; `pictures` is what a run from pictures adds.
pub fn with_accuracy(
    mut report: handeye_io::Report,
    cal: &handeye::Calibration,
    stations: &[handeye::Station],
    options: &SolveOptions,
    accuracy: &AccuracyRequest,
    number: &handeye_io::Numbering<'_>,
    pictures: Option<&PictureAccuracy<'_>>,
) -> Result<handeye_io::Report, RequestError> {
    // The 3-D view draws every station's gripper; a million of them would only blot the page.
    let step = (stations.len() / 2000).max(1);
    report.robot_poses = stations
        .iter()
        .enumerate()
        .step_by(step)
        .map(|(i, s)| (number(i), s.base_T_gripper))
        .collect();
    let sighting = pictures.map_or(nalgebra::Matrix6::zeros(), |p| p.pose_covariance);
    match handeye::predict(cal, stations, &accuracy.points, &sighting) {
        Some(p) => report.prediction = Some(prediction_report(cal, &p, number)),
        None if !accuracy.points.is_empty() => return Err(RequestError::PointsNeedCovariance),
        None => {}
    }
    let too_many = stations.len() > CROSS_VALIDATION_MAX_STATIONS && !accuracy.cross_validation_always;
    if accuracy.cross_validation && too_many {
        report.cross_validation_skipped = Some(handeye_io::CrossValidationSkipped {
            stations: stations.len(),
            most: CROSS_VALIDATION_MAX_STATIONS,
        });
    }
    if accuracy.cross_validation && !too_many {
        let outliers = cal.refinement.as_ref().map_or(&[][..], |r| r.outliers.as_slice());
        let options = SolveOptions {
            method: cal.method,
            ..*options
        };
        let cv = handeye::cross_validate(stations, cal.setup, &options, (&cal.transform, &cal.target), outliers);
        let px = pictures.map(|p| (p.corner_errors)(&cv));
        report.cross_validation = Some(handeye_io::CrossValidationReport::new(
            &cv,
            cal.setup,
            number,
            px.as_deref(),
        ));
    }
    Ok(report)
}

/// One side of a comparison: a calibration as a file or a front end holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// What the user calls it (the file, or `a`).
    pub name: String,
    /// Its setup.
    pub setup: Setup,
    /// Its method's name.
    pub method: String,
    /// X.
    pub transform: handeye::Transform,
    /// X's covariance (`ml`).
    pub covariance: Option<nalgebra::Matrix6<f64>>,
    /// The working points it was predicted at (its board's mean position when none were named).
    pub points: Vec<nalgebra::Vector3<f64>>,
}

impl Compared {
    /// A calibration file's side.
    pub fn of_file(saved: &handeye_io::SavedCalibration) -> Self {
        Self {
            name: saved.file.clone(),
            setup: saved.setup,
            method: saved.method.clone(),
            transform: saved.transform,
            covariance: saved.covariance,
            points: if saved.points.is_empty() {
                saved.board_point.into_iter().collect()
            } else {
                saved.points.clone()
            },
        }
    }
}

/// Why two calibrations cannot be compared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// Not the same setup.
    #[error("{a} is {a_setup} and {b} is {b_setup}: two calibrations of one cell share their setup")]
    Setups {
        /// The first's name.
        a: String,
        /// Its setup.
        a_setup: Setup,
        /// The second's name.
        b: String,
        /// Its setup.
        b_setup: Setup,
    },
    /// One has no covariance.
    #[error(
        "{name}: the calibration has no uncertainty (method {method}): solve with the ml method, which gives X's \
         covariance"
    )]
    NoCovariance {
        /// Its name.
        name: String,
        /// Its method.
        method: String,
    },
    /// No working point to compare at.
    #[error("{name} holds no working point: name one (metres, sensor frame)")]
    NoPoint {
        /// The first's name.
        name: String,
    },
}

/// How far X moved from `a` to `b` at the working points (`at`, else `a`'s, else `b`'s), judged
/// against `max_sigma` of the two answers' combined uncertainty.
pub fn compare(
    a: &Compared,
    b: &Compared,
    at: &[nalgebra::Vector3<f64>],
    max_sigma: f64,
) -> Result<handeye_io::ShiftReport, CompareError> {
    if a.setup != b.setup {
        return Err(CompareError::Setups {
            a: a.name.clone(),
            a_setup: a.setup,
            b: b.name.clone(),
            b_setup: b.setup,
        });
    }
    let covariance = |c: &Compared| {
        c.covariance.ok_or_else(|| CompareError::NoCovariance {
            name: c.name.clone(),
            method: handeye_io::bounded(&c.method, 40).into_owned(),
        })
    };
    let (ca, cb) = (covariance(a)?, covariance(b)?);
    let points = [at, &a.points, &b.points]
        .into_iter()
        .find(|p| !p.is_empty())
        .ok_or_else(|| CompareError::NoPoint { name: a.name.clone() })?;
    let shift = handeye::compare(&a.transform, Some(&ca), &b.transform, Some(&cb), points);
    // A displacement against no σ at all (two exact answers) is beyond any limit.
    let worst = shift.worst_sigmas().unwrap_or(f64::INFINITY);
    Ok(handeye_io::ShiftReport::new(
        [a.name.clone(), b.name.clone()],
        a.setup,
        &shift,
        worst,
        max_sigma,
    ))
}
