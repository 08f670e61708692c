//! The command line: clap's view of the options, and their translation into the libraries' types.

use clap::builder::TypedValueParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use handeye::kinematics::RobotModel;
use handeye::{DEFAULT_MIN_MOTION_ANGLE_DEG, Method, Setup, SimulationConfig, SolveOptions, UnknownMethod};
use handeye_io::{Join, JointLayout, KinematicsSpec, Layout, PoseSpec, RobotFormat, RotationSpec, StationSource};
use handeye_request::{
    AngleUnit, CameraRequest, ColumnsRequest, DEFAULT_BLUR_PX, DEFAULT_IMAGE_NOISE, DEFAULT_MAX_ROT_SIGMA_DEG,
    DEFAULT_MAX_TRANS_SIGMA_MM, LengthUnit, NoiseRequest, Opt, OutOfRange, PictureRequest, Quantity, RequestError,
    SigmaRequest, SimulationRequest, SolveRequest, Spelling, StationCountError,
};
use handeye_vision::{CalibrationFlags, CameraFormat, CornerRefinement, PixelFitOptions, PoseNoise, Target};
use std::fmt;
use std::path::PathBuf;

const EXIT_HELP: &str = "Exit status: 0 success; 1 bad input (FILE:LINE: what is wrong) or other failure; \
2 bad command line; 3 the motions do not determine the answer (all rotation axes parallel, no rotation, \
fewer than 3 stations, or a 1σ beyond --max-rot-sigma-deg / --max-trans-sigma-mm).";

#[derive(Parser)]
#[command(name = "handeye", version, about = "Hand-eye calibration (AX = XB, Shiu & Ahmad)", after_help = EXIT_HELP)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum SetupArg {
    /// The sensor rides on the gripper; X = gripper_T_sensor.
    EyeInHand,
    /// The sensor is fixed, the target rides on the gripper; X = base_T_sensor.
    EyeToHand,
}

impl From<SetupArg> for Setup {
    fn from(s: SetupArg) -> Setup {
        match s {
            SetupArg::EyeInHand => Setup::EyeInHand,
            SetupArg::EyeToHand => Setup::EyeToHand,
        }
    }
}

/// The robot controllers whose conventions are known (see [`RobotFormat`]).
#[derive(Clone, Copy, ValueEnum)]
pub enum RobotFormatArg {
    /// `robot_tx robot_ty robot_tz` (m) and `robot_qw robot_qx robot_qy robot_qz` (unit quaternion).
    Quaternion,
    /// Universal Robots: `robot_x robot_y robot_z` (m) and `robot_rx robot_ry robot_rz`, the rotation
    /// vector (axis times angle, rad) that the controller's TCP pose shows.
    Ur,
    /// KUKA: `robot_X robot_Y robot_Z` (mm) and `robot_A robot_B robot_C` (deg), R = Rz(A)·Ry(B)·Rx(C).
    Kuka,
    /// ABB: `robot_x robot_y robot_z` (mm) and `robot_q1 robot_q2 robot_q3 robot_q4`, the quaternion
    /// w x y z of RAPID's orient.
    Abb,
    /// FANUC: `robot_X robot_Y robot_Z` (mm) and `robot_W robot_P robot_R` (deg), rotations about the
    /// fixed X, Y and Z axes in that order: R = Rz(R)·Ry(P)·Rx(W).
    Fanuc,
}

impl From<RobotFormatArg> for RobotFormat {
    fn from(f: RobotFormatArg) -> RobotFormat {
        match f {
            RobotFormatArg::Quaternion => RobotFormat::Quaternion,
            RobotFormatArg::Ur => RobotFormat::Ur,
            RobotFormatArg::Kuka => RobotFormat::Kuka,
            RobotFormatArg::Abb => RobotFormat::Abb,
            RobotFormatArg::Fanuc => RobotFormat::Fanuc,
        }
    }
}

/// Where joint angles' forward kinematics come from (for --robot-joints, and for fk).
#[derive(Args)]
pub struct KinematicsArgs {
    /// The robot's kinematics: a URDF (.urdf, .xml) or a DH table (YAML: standard or modified DH).
    #[arg(long)]
    kinematics: Option<PathBuf>,
    /// A built-in robot model: ur3e, ur5e, ur10e, ur16e (base to tool0) or panda (panda_link0 to
    /// panda_link8, the flange).
    #[arg(long, value_parser = parse_robot_model)]
    robot_model: Option<RobotModel>,
    /// URDF: the link the poses are in (default: the root link).
    #[arg(long, requires = "kinematics", conflicts_with = "robot_model")]
    base_link: Option<String>,
    /// URDF: the link the poses are of (default: the only leaf link below the base).
    #[arg(long, requires = "kinematics", conflicts_with = "robot_model")]
    tip_link: Option<String>,
    /// A tool fixed to the chain's tip, "x y z qw qx qy qz" (translation in --units): the poses, and X
    /// eye-in-hand, are then the tool's rather than the flange's.
    #[arg(long, value_parser = parse_tool)]
    tool: Option<ToolArg>,
}

/// The largest number `--tool` takes for a translation component.
const MAX_TOOL_NUMBER: f64 = 1e6;

/// `--tool`: a translation (in --units) and a unit quaternion.
#[derive(Clone, Copy)]
pub struct ToolArg(handeye::Transform);

fn parse_tool(s: &str) -> Result<ToolArg, ArgError> {
    let bad = || ArgError::OutOfRange {
        given: s.to_string(),
        range: "a tool is seven numbers \"x y z qw qx qy qz\": a translation and a unit quaternion",
    };
    let v: Vec<f64> = s
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|p| !p.is_empty())
        .map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    let [x, y, z, qw, qx, qy, qz] = v[..] else {
        return Err(bad());
    };
    // The number as written, in --units, which this parser does not know: 1e6 is 1,000 km in
    // metres (the kinematics files' bound) and 1 km in millimetres, both past any tool.
    if [x, y, z].iter().any(|t| t.abs() > MAX_TOOL_NUMBER) {
        return Err(ArgError::OutOfRange {
            given: s.to_string(),
            range: "a tool translation of at most 1e6 in --units (1,000 km in m, 1 km in mm)",
        });
    }
    handeye::Transform::from_quaternion(nalgebra::Vector3::new(x, y, z), [qw, qx, qy, qz])
        .map(ToolArg)
        .map_err(|_| bad())
}

fn parse_robot_model(s: &str) -> Result<RobotModel, RequestError> {
    handeye_request::robot_model(s)
}

impl KinematicsArgs {
    /// The joint layout, lengths in millimetres when `millimetres`, angles in degrees when `degrees`;
    /// `None` when no kinematics are named.
    fn layout(&self, millimetres: bool, degrees: bool) -> Option<JointLayout> {
        let kinematics = match (&self.kinematics, &self.robot_model) {
            (Some(path), _) => KinematicsSpec::File {
                path: path.clone(),
                base_link: self.base_link.clone(),
                tip_link: self.tip_link.clone(),
            },
            (None, Some(model)) => KinematicsSpec::Model(*model),
            (None, None) => return None,
        };
        let unit = if millimetres { 1e-3 } else { 1.0 };
        let tool = self
            .tool
            .map(|ToolArg(t)| handeye::Transform::new(t.rotation, t.translation * unit));
        Some(JointLayout {
            kinematics,
            degrees,
            millimetres,
            tool,
            dh_convention: None,
        })
    }
}

/// How the station file's columns are written (shared by solve, check and report).
#[derive(Args)]
#[command(group(clap::ArgGroup::new("kin").args(["kinematics", "robot_model"]).requires("robot_joints")))]
pub struct ColumnArgs {
    /// The robot columns are joint values (joint_1 … joint_n, or the joints' names; --angles for
    /// revolute joints, --units for prismatic ones), turned into base_T_gripper by --kinematics or
    /// --robot-model.
    #[arg(long, requires = "kin")]
    robot_joints: bool,
    #[command(flatten)]
    kinematics_args: KinematicsArgs,
    /// How the robot pose columns are written: the core (or generic) columns, or a controller's own
    /// convention: ur, kuka, abb, fanuc (see README).
    #[arg(long, value_enum, default_value = "quaternion")]
    robot_format: RobotFormatArg,
    /// Rotation columns of the robot pose when no controller is named: quaternion (_qw _qx _qy _qz),
    /// quaternion-wxyz / quaternion-xyzw (_q1.._q4), rotvec (_rx _ry _rz), euler-zyx-intrinsic and the
    /// like (_a1 _a2 _a3), matrix3 (_r11.._r33), matrix4 (_m11.._m44).
    #[arg(long, default_value = "quaternion", value_parser = RotationSpec::parse)]
    robot_rotation: RotationSpec,
    #[command(flatten)]
    units: UnitArgs,
    /// Read the sensor poses from this CSV file instead; FILE then holds the robot poses.
    #[arg(long)]
    sensor_file: Option<PathBuf>,
    /// With --sensor-file: pair rows by position (row) or by the value of this column in both files
    /// (column:NAME for a column of any name, `row` included).
    #[arg(long, default_value = "row", value_parser = parse_join, requires = "sensor_file")]
    join: Join,
    /// From pictures (--target): the folder they are in. The image column's names are found there;
    /// without an image column, the folder's pictures (.png, .jpg, .bmp, .tif) are the stations', one
    /// each, in the order of their file names (img2 before img10).
    #[arg(long, value_name = "DIR")]
    images: Option<PathBuf>,
    /// The file's own name of a column, OURS=THEIRS (repeat it, or separate several by commas):
    /// --column robot_x=x reads robot_x from the file's column x, as an export's header has it.
    #[arg(long, value_name = "OURS=THEIRS", value_parser = parse_column)]
    column: Vec<String>,
}

/// One `--column`, checked alone (two naming the same column are refused when the source is made).
fn parse_column(s: &str) -> Result<String, RequestError> {
    handeye_request::column_names(&[s]).map(|_| s.to_string())
}

/// `--units`: the request layer's words, listed in help.
fn length_unit() -> impl TypedValueParser<Value = LengthUnit> {
    clap::builder::PossibleValuesParser::new(LengthUnit::ALL.map(LengthUnit::name)).try_map(|s| s.parse::<LengthUnit>())
}

/// `--angles`: the request layer's words, listed in help.
fn angle_unit() -> impl TypedValueParser<Value = AngleUnit> {
    clap::builder::PossibleValuesParser::new(AngleUnit::ALL.map(AngleUnit::name)).try_map(|s| s.parse::<AngleUnit>())
}

impl ColumnArgs {
    /// Where the stations of `file` come from.
    pub fn source(&self, file: PathBuf) -> Result<StationSource, RequestError> {
        Ok(ColumnsRequest {
            robot_format: self.robot_format.into(),
            robot_rotation: self.robot_rotation,
            sensor_rotation: self.units.sensor_rotation,
            units: self.units.units,
            robot_units: self.units.robot_units,
            sensor_units: self.units.sensor_units,
            angles: self.units.angles,
            sensor_file: self.sensor_file.clone(),
            join: self.join.clone(),
            joints: self
                .kinematics_args
                .layout(self.units.units.is_millimetres(), self.units.angles.is_degrees())
                .filter(|_| self.robot_joints),
            pictures: self.images.clone(),
            columns: handeye_request::column_names(&self.column)?,
        }
        .source(file))
    }
}

/// `fk`'s options: the kinematics, and how the joint (and any sensor) columns are written.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("kin").args(["kinematics", "robot_model"]).required(true)))]
pub struct FkArgs {
    #[command(flatten)]
    kinematics_args: KinematicsArgs,
    #[command(flatten)]
    units: UnitArgs,
}

/// The sensor's rotation columns and the units of every column (shared by the station readers and fk).
#[derive(Args)]
pub struct UnitArgs {
    /// Rotation columns of the sensor pose: quaternion (_qw _qx _qy _qz), quaternion-wxyz /
    /// quaternion-xyzw (_q1.._q4), rotvec (_rx _ry _rz), euler-zyx-intrinsic and the like (_a1 _a2
    /// _a3), matrix3 (_r11.._r33), matrix4 (_m11.._m44). fk: when the file has them, they are
    /// written too.
    #[arg(long, default_value = "quaternion", value_parser = RotationSpec::parse)]
    sensor_rotation: RotationSpec,
    /// Unit of translations in generic columns (the robot's unless a controller other than ur is
    /// named, and the sensor's), of prismatic joints and of --tool.
    #[arg(long, default_value = "m", value_parser = length_unit())]
    units: LengthUnit,
    /// Unit of the robot's translations (and prismatic joints and --tool) alone, in place of --units:
    /// a UR pendant's mm beside a camera's m.
    #[arg(long, value_parser = length_unit())]
    robot_units: Option<LengthUnit>,
    /// Unit of the sensor's translations alone, in place of --units.
    #[arg(long, value_parser = length_unit())]
    sensor_units: Option<LengthUnit>,
    /// Unit of rotation vectors and Euler angles in generic columns, and of revolute joints.
    #[arg(long, default_value = "rad", value_parser = angle_unit())]
    angles: AngleUnit,
}

impl FkArgs {
    /// Whether the robot's lengths are in millimetres.
    pub fn robot_millimetres(&self) -> bool {
        self.units.robot_units.unwrap_or(self.units.units).is_millimetres()
    }

    /// The joint file `file`, read as these options say.
    pub fn source(&self, file: PathBuf) -> StationSource {
        let u = &self.units;
        let degrees = u.angles.is_degrees();
        let robot_mm = u.robot_units.unwrap_or(u.units).is_millimetres();
        StationSource {
            layout: Layout {
                sensor: PoseSpec {
                    rotation: u.sensor_rotation,
                    millimetres: u.sensor_units.unwrap_or(u.units).is_millimetres(),
                    degrees,
                },
                ..Layout::CORE
            },
            joints: self.kinematics_args.layout(robot_mm, degrees),
            ..StationSource::file(file)
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    /// For a person.
    Text,
    /// One JSON object on stdout.
    Json,
    /// The JSON report's keys, as YAML.
    Yaml,
    /// A ROS 2 static_transform_publisher command and launch snippet publishing X.
    Ros2,
    /// A URDF fixed joint placing the sensor by X.
    Urdf,
}

/// What `check` prints.
#[derive(Clone, Copy, ValueEnum)]
pub enum CheckFormat {
    /// For a person.
    Text,
    /// One JSON object on stdout.
    Json,
    /// The JSON report's keys, as YAML.
    Yaml,
}

/// When an answer is too uncertain to print.
#[derive(Args)]
pub struct DeterminationArgs {
    /// Refuse (exit 3) an answer whose rotation 1σ about its least-determined axis exceeds this,
    /// degrees (ml).
    #[arg(long, default_value_t = DEFAULT_MAX_ROT_SIGMA_DEG, value_parser = quantity(Quantity::MaxRotationSigma), allow_negative_numbers = true)]
    max_rot_sigma_deg: f64,
    /// Refuse (exit 3) an answer whose translation 1σ along its least-determined direction exceeds
    /// this, millimetres (ml).
    #[arg(long, default_value_t = DEFAULT_MAX_TRANS_SIGMA_MM, value_parser = quantity(Quantity::MaxTranslationSigma), allow_negative_numbers = true)]
    max_trans_sigma_mm: f64,
    /// Print the answer even when it exceeds those limits, with its σ; with motions that leave
    /// part of X free (a SCARA, a gantry) and nothing known given, with the target's origin held
    /// at 0 along what is free (marked free).
    #[arg(long)]
    allow_undetermined: bool,
    /// Where every motion turns about one axis k (a SCARA): the target origin's height along k,
    /// metres, in the frame the target is fixed in (the base eye-in-hand: the board's height, read
    /// along the base's z when k is within 2° of it; the gripper eye-to-hand: its offset on the
    /// tool along the tool's z).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    target_height: Option<f64>,
    /// Where every motion turns about one axis k: the sensor origin's offset along k, metres, in
    /// the frame it is fixed in (the gripper eye-in-hand: from the flange along the tool's z; the
    /// base eye-to-hand: the camera's height).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    sensor_offset: Option<f64>,
    /// Where no motion turns (a gantry), or every one about one axis: the target origin's position
    /// "x y z", metres, in the frame it is fixed in (eye-in-hand: the board's origin in the base
    /// frame, touched with the tool).
    #[arg(long, value_name = "\"X Y Z\"", value_parser = parse_target_position, allow_hyphen_values = true)]
    target_position: Option<[f64; 3]>,
    /// As --target-position, the sensor origin's position in the frame it is fixed in.
    #[arg(long, value_name = "\"X Y Z\"", value_parser = parse_sensor_position, allow_hyphen_values = true)]
    sensor_position: Option<[f64; 3]>,
    /// The 1σ of the known height, offset or position, millimetres (default: exact).
    #[arg(long, value_name = "MM", value_parser = quantity(Quantity::KnownSigma), allow_negative_numbers = true)]
    known_sigma_mm: Option<f64>,
}

fn parse_target_position(s: &str) -> Result<[f64; 3], RequestError> {
    handeye_request::known_position(Opt::TargetPosition, s)
}

fn parse_sensor_position(s: &str) -> Result<[f64; 3], RequestError> {
    handeye_request::known_position(Opt::SensorPosition, s)
}

impl DeterminationArgs {
    /// What the user knows of what the motions may leave free.
    pub fn known(&self) -> handeye_request::KnownRequest {
        handeye_request::KnownRequest {
            target_height: self.target_height,
            sensor_offset: self.sensor_offset,
            target_position: self.target_position,
            sensor_position: self.sensor_position,
            sigma_mm: self.known_sigma_mm,
        }
    }

    /// `options` with what is known, and whether to answer with what is free held.
    pub fn solve_options(&self, options: SolveOptions) -> Result<SolveOptions, RequestError> {
        Ok(SolveOptions {
            constraint: self.known().constraint()?,
            allow_undetermined: self.allow_undetermined,
            ..options
        })
    }

    /// The limits, or `None` when the answer is to be printed whatever its σ.
    pub fn limits(&self) -> Result<Option<handeye::SigmaLimits>, RequestError> {
        SigmaRequest {
            max_rot_sigma_deg: self.max_rot_sigma_deg,
            max_trans_sigma_mm: self.max_trans_sigma_mm,
            allow_undetermined: self.allow_undetermined,
        }
        .limits()
    }
}

/// The noise options of solve, in the units users give them.
#[derive(Args)]
pub struct NoiseArgs {
    /// Sensor rotation noise σ per axis, degrees (ml; estimated from the residuals if not given;
    /// at most 45).
    #[arg(long, value_parser = quantity(Quantity::SensorRotationNoise), allow_negative_numbers = true)]
    rot_noise_deg: Option<f64>,
    /// Sensor translation noise σ per axis, millimetres (ml; estimated if not given; at most 1000).
    #[arg(long, value_parser = quantity(Quantity::SensorTranslationNoise), allow_negative_numbers = true)]
    trans_noise_mm: Option<f64>,
    /// Robot rotation noise σ per axis, degrees (ml; 0 if not given; from pictures, estimated if
    /// neither robot noise is given, and then it widens the uncertainty only; at most 45).
    #[arg(long, value_parser = quantity(Quantity::RobotRotationNoise), allow_negative_numbers = true)]
    robot_rot_noise_deg: Option<f64>,
    /// Robot translation noise σ per axis, millimetres (ml; 0 if not given; from pictures, as
    /// --robot-rot-noise-deg; at most 1000).
    #[arg(long, value_parser = quantity(Quantity::RobotTranslationNoise), allow_negative_numbers = true)]
    robot_trans_noise_mm: Option<f64>,
}

impl NoiseArgs {
    /// The request the options make.
    pub fn request(&self) -> NoiseRequest {
        NoiseRequest {
            sensor_rot_deg: self.rot_noise_deg,
            sensor_trans_mm: self.trans_noise_mm,
            robot_rot_deg: self.robot_rot_noise_deg,
            robot_trans_mm: self.robot_trans_noise_mm,
        }
    }
}

#[derive(Subcommand)]
pub enum Command {
    /// Find X from a station file (CSV with a header, .json or .yaml), or from pictures (--target).
    #[command(after_help = EXIT_HELP)]
    Solve {
        /// Station file: one row per station with robot_tx robot_ty robot_tz robot_qw robot_qx robot_qy robot_qz
        /// (base_T_gripper) and sensor_tx … sensor_qz (sensor_T_target); metres, unit quaternions.
        file: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// The solver: ml (maximum likelihood, with uncertainty and outlier rejection), shiu-ahmad, tsai,
        /// park, horaud, andreff, daniilidis (A X = X B), shah, li (A X = Z B), or all of them side by side.
        #[arg(long, default_value = "ml", value_parser = parse_method)]
        method: MethodChoice,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        /// Parent frame name for --format ros2|urdf (default: the robot's flange eye-in-hand, its base
        /// eye-to-hand, as the poses name them: tool0 and base for UR, panda_link8 and panda_link0
        /// for panda, a URDF's tip and base links; else tool0 and base_link).
        #[arg(long, value_parser = parse_frame)]
        parent_frame: Option<String>,
        /// Child frame name for --format ros2|urdf (default: camera_optical_frame from pictures, as X
        /// is then the OpenCV optical frame, z forward; camera from sensor poses).
        #[arg(long, value_parser = parse_frame)]
        child_frame: Option<String>,
        /// Also publish the camera's body frame (REP 103: x forward, z up) under this name, between
        /// the parent and the optical child frame (--format ros2|urdf; e.g. camera_link).
        #[arg(long, value_parser = parse_frame)]
        body_frame: Option<String>,
        /// Leave out motions that rotate less than this, degrees.
        #[arg(long, default_value_t = DEFAULT_MIN_MOTION_ANGLE_DEG, value_parser = quantity(Quantity::MinMotionRotation), allow_negative_numbers = true)]
        min_rotation_deg: f64,
        #[command(flatten)]
        noise: NoiseArgs,
        #[command(flatten)]
        determination: DeterminationArgs,
        #[command(flatten)]
        pictures: PictureArgs,
        #[command(flatten)]
        accuracy: AccuracyArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Diagnose a station file before trusting an answer: coverage, parallel axes, unit and convention
    /// mistakes, bad stations. Exits 0 whatever the verdict (it is in the output); 1 on unreadable input.
    Check {
        /// Station file, as for solve.
        file: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: CheckFormat,
    },
    /// Write one self-contained HTML page with the result, its uncertainty, the residuals, the motion
    /// axes, every method side by side and the diagnosis.
    Report {
        /// Station file, as for solve.
        file: PathBuf,
        /// Where to write the page.
        #[arg(long)]
        html: PathBuf,
        /// Where the sensor is.
        #[arg(long, value_enum, default_value = "eye-in-hand")]
        setup: SetupArg,
        #[command(flatten)]
        columns: ColumnArgs,
        /// Replace the page if it exists.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        pictures: PictureArgs,
        #[command(flatten)]
        determination: DeterminationArgs,
        #[command(flatten)]
        accuracy: AccuracyArgs,
    },
    /// Print base_T_gripper from joint angles, in the robot_* columns of a station file, to compare with
    /// the pendant before calibrating. Sensor columns in the file are written too, so that the output
    /// is a station file solve reads.
    Fk {
        /// Joint file: one row per station, a column per joint (joint_1 … joint_n, or the joints' names).
        file: PathBuf,
        #[command(flatten)]
        args: FkArgs,
        /// Print the poses as this controller shows them (ur: x y z in --robot-units or --units, and
        /// the rotation vector in rad, as the pendant's TCP pose; kuka, abb, fanuc in their own
        /// units), instead of the core columns.
        #[arg(long, value_enum, default_value = "quaternion")]
        robot_format: RobotFormatArg,
        /// Write here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace --out if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Find the board in every station's picture and write the stations with their sensor poses
    /// (sensor_T_target by PnP) filled in.
    ///
    /// The output is a station file in the core layout (robot and sensor poses in metres and w x y z
    /// quaternions, whatever convention the robot columns came in), its `image` column relative to
    /// the output, so that solve reads it as it stands.
    Detect {
        /// Station file (CSV) with robot columns and an `image` column (paths relative to the file).
        file: PathBuf,
        /// The board: chessboard:COLSxROWS:SQUARE (inner corners, square in metres) or
        /// charuco:COLSxROWS:SQUARE:MARKER:DICT (squares; sides in metres; DICT as OpenCV names it).
        #[arg(long, value_parser = parse_target)]
        target: Target,
        /// The camera: OpenCV FileStorage YAML, ROS camera_info YAML or ViSP XML.
        #[arg(long)]
        camera: PathBuf,
        #[command(flatten)]
        refinement: CornerArgs,
        #[command(flatten)]
        columns: ColumnArgs,
        /// Where to write the stations.
        #[arg(long)]
        out: PathBuf,
        /// Also write every picture's corners here, as JSON.
        #[arg(long)]
        corners: Option<PathBuf>,
        /// Replace --out and --corners files that already exist.
        #[arg(long)]
        force: bool,
    },
    /// Estimate a camera's intrinsics from pictures of a board.
    Camera {
        /// The pictures.
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// The board: chessboard:COLSxROWS:SQUARE (inner corners, square in metres) or
        /// charuco:COLSxROWS:SQUARE:MARKER:DICT (squares; sides in metres; DICT as OpenCV names it).
        #[arg(long, value_parser = parse_target)]
        target: Target,
        /// Where to write the camera file.
        #[arg(long)]
        out: PathBuf,
        /// opencv (FileStorage YAML) or ros (camera_info YAML).
        #[arg(long, value_enum, default_value = "opencv")]
        format: CameraFormatArg,
        #[command(flatten)]
        flags: IntrinsicFlags,
        #[command(flatten)]
        refinement: CornerArgs,
        /// Replace --out if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Draw a board to print, at true scale, with a 100 mm check bar and its spec under it.
    Board {
        /// The board, as --target takes it: chessboard:COLSxROWS:SQUARE (inner corners, square in
        /// metres) or charuco:COLSxROWS:SQUARE:MARKER:DICT.
        #[arg(value_parser = parse_target)]
        target: Target,
        /// Where to write it: .svg, .pdf or .png (300 dpi), by its extension.
        #[arg(long)]
        out: PathBuf,
        /// Replace --out if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Plan a recording: the stations to drive to (reachable, the whole board in view, as
    /// informative about X as the robot allows, in a short joint order), with X's predicted 1σ for
    /// this plan and for more or fewer stations. --next RECORDING plans what to add to a recording.
    Plan {
        #[command(flatten)]
        args: Box<PlanArgs>,
    },
    /// Stations from a recording as it is: a ROS 2 bag (a rosbag2 folder, or an .mcap or .db3
    /// file), a ROS 1 .bag, or two timestamped CSV streams; no ROS installation needed.
    ///
    /// base_T_gripper is looked up through the tf tree (/tf and /tf_static, any chain, SLERP and
    /// linear between samples) at each picture's stamp. The sensor's poses come from the pictures
    /// of --image-topic (with --target, and the bag's camera_info or --camera), or from a tracker's
    /// tf frames (--sensor-frame, --tracked-frame). One picture is kept per stop of the robot; one
    /// taken while it moved is named and left out (--all-frames keeps every frame, for continuous
    /// motion). The offset between the camera's clock and the robot's is estimated from the motion
    /// (the camera's angular speed against the wrist's, then refined with X) unless --time-offset
    /// gives it. Writes OUT_DIR/stations.csv (and the pictures, and camera.yaml) for solve, or
    /// solves at once with --solve.
    #[command(after_help = EXIT_HELP)]
    Bag {
        #[command(flatten)]
        args: Box<BagArgs>,
    },
    /// Write a simulated recording as a bag, to try `bag` on: six stops of an eye-in-hand camera
    /// (320×240, 15 Hz, on /camera/image_raw with /camera/camera_info) over a
    /// chessboard:8x5:0.03, moving between them, tf (base_link → flange, static flange → tool0) at
    /// 250 Hz, the camera's clock behind the robot's by --time-offset.
    SimulateBag {
        /// The bag to write (an .mcap, .db3 or .bag file, as --storage says).
        out: PathBuf,
        /// How to store it.
        #[arg(long, value_enum, default_value = "mcap")]
        storage: StorageArg,
        /// The camera's clock offset, seconds: robot time = camera stamp + offset.
        #[arg(long, default_value_t = 0.037, value_parser = quantity(Quantity::TimeOffset), allow_negative_numbers = true)]
        time_offset: f64,
    },
    /// Joint values from robot poses (inverse kinematics), the mirror of fk: closed form for the UR
    /// e-Series (the branch nearest the previous station's), numeric for other arms. A pose out of
    /// reach is named with how far it is.
    Ik {
        /// A station file whose robot_* columns (or a controller's, --robot-format) hold the poses.
        file: PathBuf,
        #[command(flatten)]
        args: IkArgs,
        /// Write here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace --out if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Write a simulated run (the same CSV format) and its true transforms; or, with --plan, the
    /// pictures a plan's stations take.
    Simulate {
        #[command(flatten)]
        run: SimulationArgs,
        #[command(flatten)]
        plan: PlanTruthArgs,
        /// Write the stations here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the true transforms here, as JSON.
        #[arg(long)]
        truth: Option<PathBuf>,
        /// Replace --out and --truth files (and pictures) that already exist.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        pictures: SimulatedPictures,
    },
    /// How far X moved between two calibrations (solve --format json of each), at the working points
    /// and in degrees, against the two answers' combined uncertainty. Exit 0 the same within noise, 4
    /// moved beyond --max-sigma.
    Compare {
        /// The first calibration (the reference).
        a: PathBuf,
        /// The second.
        b: PathBuf,
        /// A working point "x y z" (metres, sensor frame), repeatable (default: the points A was
        /// predicted at, its board's mean position).
        #[arg(long, value_name = "\"X Y Z\"", value_parser = parse_at, allow_hyphen_values = true)]
        at: Vec<nalgebra::Vector3<f64>>,
        /// How many σ the working points may move before X is called moved (default 3).
        #[arg(long, value_parser = quantity(Quantity::MaxSigma), allow_negative_numbers = true)]
        max_sigma: Option<f64>,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: CheckFormat,
    },
    /// Locate the board of one picture in the robot base frame with a calibration: its pose and
    /// every corner's position, with 1σ, as the robot must touch them.
    Locate {
        /// The calibration (solve --format json).
        calibration: PathBuf,
        /// The picture.
        #[arg(long, required_unless_present = "stations", conflicts_with = "stations")]
        image: Option<PathBuf>,
        /// The robot pose the picture was taken at, base_T_gripper: "x y z qw qx qy qz" (metres, unit
        /// quaternion) or 16 numbers of the 4×4 matrix row by row (eye-in-hand; eye-to-hand does not
        /// need it).
        #[arg(long, value_parser = parse_robot_pose, allow_hyphen_values = true, conflicts_with = "stations")]
        robot_pose: Option<handeye::Transform>,
        /// Instead of one picture, every picture of a station file (CSV) with an `image` column and
        /// the robot pose each was taken at (any robot layout, as for solve).
        #[arg(long)]
        stations: Option<PathBuf>,
        #[command(flatten)]
        columns: ColumnArgs,
        /// The board: chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT.
        #[arg(long, value_parser = parse_target)]
        target: Target,
        /// The camera: OpenCV FileStorage YAML, ROS camera_info YAML or ViSP XML.
        #[arg(long)]
        camera: PathBuf,
        /// Only these corners (ids as the board numbers them, row by row from 0), repeatable.
        #[arg(long)]
        corner: Vec<usize>,
        #[command(flatten)]
        refinement: CornerArgs,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: CheckFormat,
    },
    /// The touch test: the TCP positions the robot reached touching board corners, against where the
    /// calibration puts them. TOUCHES is a station file (CSV) with an `image` column and the robot
    /// pose each picture was taken at (any robot layout, as for solve), and the columns `corner` and
    /// `touch_x touch_y touch_z` (metres, base frame). Exit 0 every touch within --max-sigma of its
    /// prediction, 4 if not.
    Verify {
        /// The calibration (solve --format json).
        calibration: PathBuf,
        /// The touches.
        touches: PathBuf,
        /// The board: chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT.
        #[arg(long, value_parser = parse_target)]
        target: Target,
        /// The camera: OpenCV FileStorage YAML, ROS camera_info YAML or ViSP XML.
        #[arg(long)]
        camera: PathBuf,
        #[command(flatten)]
        columns: ColumnArgs,
        #[command(flatten)]
        refinement: CornerArgs,
        /// How many σ a touch may be from its prediction (default 3).
        #[arg(long, value_parser = quantity(Quantity::MaxSigma), allow_negative_numbers = true)]
        max_sigma: Option<f64>,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: CheckFormat,
    },
}

/// Where `solve` writes.
#[derive(Args)]
pub struct OutputArgs {
    /// Write the output here instead of stdout (never through a symbolic link; a file that exists
    /// is replaced only with --force).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace --out if it exists.
    #[arg(long, requires = "out")]
    pub force: bool,
}

/// What an answer means where the robot works.
#[derive(Args)]
pub struct AccuracyArgs {
    /// A working point "x y z" (metres, sensor frame), repeatable: where it lands in the base frame,
    /// its 1σ ellipsoid in mm and the term that dominates it (ml; default: the board's mean position
    /// as the sensor saw it).
    #[arg(long, value_name = "\"X Y Z\"", value_parser = parse_at, allow_hyphen_values = true)]
    pub at: Vec<nalgebra::Vector3<f64>>,
    /// Skip the cross-validation (each station's sensor pose predicted by the answer of the others:
    /// one solve per station, 10 beyond 30 stations).
    #[arg(long)]
    pub no_cross_validation: bool,
    /// Cross-validate beyond 5,000 stations too (unasked, it is not run there: ten solves of nine
    /// tenths of the stations take about seven times the solve).
    #[arg(long, conflicts_with = "no_cross_validation")]
    pub cross_validation: bool,
}

impl AccuracyArgs {
    /// The request.
    pub fn request(&self) -> handeye_request::AccuracyRequest {
        handeye_request::AccuracyRequest {
            points: self.at.clone(),
            cross_validation: !self.no_cross_validation,
            cross_validation_always: self.cross_validation,
        }
    }
}

fn parse_at(s: &str) -> Result<nalgebra::Vector3<f64>, RequestError> {
    handeye_request::work_point(s)
}

fn parse_robot_pose(s: &str) -> Result<handeye::Transform, RequestError> {
    handeye_request::robot_pose(s)
}

/// `simulate --plan`: a plan's robot poses pictured with a true X and board pose.
#[derive(Args)]
pub struct PlanTruthArgs {
    /// Picture the stations of this plan (`handeye plan --out`) instead of drawing stations: its
    /// robot poses, seen with --x and --board-pose (needs --images).
    #[arg(long, requires_all = ["images", "x", "board_pose"])]
    pub plan: Option<PathBuf>,
    /// With --plan: the true X, "x y z qw qx qy qz" (metres): gripper_T_sensor eye-in-hand,
    /// base_T_sensor eye-to-hand (the plan's report prints the one it planned with).
    #[arg(long, value_parser = parse_x, requires = "plan", allow_hyphen_values = true)]
    pub x: Option<handeye::Transform>,
    /// With --plan: the true board pose, "x y z qw qx qy qz": base_T_target eye-in-hand,
    /// gripper_T_target eye-to-hand, in the board's frame (OpenCV's: z into the board).
    #[arg(long, value_parser = parse_board_pose, requires = "plan", allow_hyphen_values = true)]
    pub board_pose: Option<handeye::Transform>,
}

fn parse_x(s: &str) -> Result<handeye::Transform, RequestError> {
    handeye_request::pose(Opt::X, s)
}

fn parse_board_pose(s: &str) -> Result<handeye::Transform, RequestError> {
    handeye_request::pose(Opt::BoardPose, s)
}

fn parse_keep_out(s: &str) -> Result<[f64; 6], RequestError> {
    handeye_request::keep_out_box(s)
}

/// Joint values given as one argument, "q1 q2 …" (clap would read a bare `Vec` as many arguments).
#[derive(Clone, Debug)]
pub struct JointValues(pub Vec<f64>);

fn parse_start_joints(s: &str) -> Result<JointValues, RequestError> {
    handeye_request::joint_values(Opt::StartJoints, s).map(JointValues)
}

fn parse_joint_seed(s: &str) -> Result<JointValues, RequestError> {
    handeye_request::joint_values(Opt::JointSeed, s).map(JointValues)
}

/// A bag's storage.
#[derive(Clone, Copy, ValueEnum)]
pub enum StorageArg {
    /// rosbag2's MCAP.
    Mcap,
    /// rosbag2's sqlite3.
    Sqlite3,
    /// ROS 1's bag format 2.0.
    Ros1,
}

impl From<StorageArg> for handeye_io::bag::BagFormat {
    fn from(s: StorageArg) -> Self {
        match s {
            StorageArg::Mcap => handeye_io::bag::BagFormat::Mcap,
            StorageArg::Sqlite3 => handeye_io::bag::BagFormat::Sqlite3,
            StorageArg::Ros1 => handeye_io::bag::BagFormat::Ros1,
        }
    }
}

/// `bag`'s options.
#[derive(Args)]
pub struct BagArgs {
    /// The recording: a rosbag2 folder (metadata.yaml with .mcap or .db3 files), an .mcap, .db3
    /// or ROS 1 .bag file.
    #[arg(required_unless_present = "robot_stream", conflicts_with = "robot_stream")]
    pub recording: Option<PathBuf>,
    /// Show the recording's topics (types, counts, rates), its tf tree and its span, and stop
    /// (--format text, json or yaml).
    #[arg(long)]
    pub list: bool,
    /// The robot's base frame in the tf tree (e.g. base_link).
    #[arg(long)]
    pub base_frame: Option<String>,
    /// The robot's gripper frame in the tf tree (flange or tool, e.g. tool0).
    #[arg(long)]
    pub gripper_frame: Option<String>,
    /// The camera's image topic (sensor_msgs/Image: mono8, mono16, rgb8, bgr8, rgba8, bgra8, 8-bit
    /// Bayer; or sensor_msgs/CompressedImage: jpeg, png).
    #[arg(long, conflicts_with = "sensor_frame")]
    pub image_topic: Option<String>,
    /// The camera_info topic (default: the image topic's sibling camera_info).
    #[arg(long, requires = "image_topic")]
    pub camera_info_topic: Option<String>,
    /// The board in the pictures: chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT.
    #[arg(long, value_parser = parse_target)]
    pub target: Option<Target>,
    /// A camera file to use instead of the bag's camera_info (OpenCV or ROS YAML, ViSP XML).
    #[arg(long)]
    pub camera: Option<PathBuf>,
    /// Pose the robot from its joint states on this topic (sensor_msgs/JointState, e.g.
    /// /joint_states) through the bag's URDF on /robot_description (or --kinematics, --robot-model),
    /// from --base-frame to --gripper-frame, rather than from tf.
    #[arg(long)]
    pub joint_states: Option<String>,
    /// The robot's kinematics for --joint-states instead of the bag's URDF: a URDF (from
    /// --base-frame to --gripper-frame) or a DH table (YAML).
    #[arg(long, conflicts_with = "robot_model")]
    pub kinematics: Option<PathBuf>,
    /// A built-in robot model for --joint-states: ur3e, ur5e, ur10e, ur16e or panda.
    #[arg(long, value_parser = parse_robot_model)]
    pub robot_model: Option<RobotModel>,
    /// Pose the robot from this topic of base_T_gripper (geometry_msgs/PoseStamped or
    /// TransformStamped, e.g. a driver's tool pose) rather than from tf.
    #[arg(long, conflicts_with = "joint_states")]
    pub robot_pose_topic: Option<String>,
    /// A tracker's pose topic (geometry_msgs/PoseStamped or TransformStamped: sensor_T_target,
    /// e.g. a motion-capture body), rather than its tf frames.
    #[arg(long, conflicts_with_all = ["image_topic", "sensor_frame"])]
    pub sensor_pose_topic: Option<String>,
    /// A tracker's sensor frame in the tf tree (sensor_T_target is the tracked frame in it).
    #[arg(long, requires = "tracked_frame")]
    pub sensor_frame: Option<String>,
    /// A tracker's target frame in the tf tree.
    #[arg(long, requires = "sensor_frame")]
    pub tracked_frame: Option<String>,
    /// A controller's log instead of a bag: CSV with time (seconds) and robot_tx … robot_qz.
    #[arg(long, requires = "sensor_stream")]
    pub robot_stream: Option<PathBuf>,
    /// The sensor's log beside --robot-stream: CSV with time (seconds, its own clock) and
    /// sensor_tx … sensor_qz.
    #[arg(long, requires = "robot_stream")]
    pub sensor_stream: Option<PathBuf>,
    /// Where the sensor is (the offset's refinement with X needs it).
    #[arg(long, value_enum, default_value = "eye-in-hand")]
    pub setup: SetupArg,
    /// The offset between the clocks, seconds: robot time = sensor time + offset (default:
    /// estimated from the motion).
    #[arg(long, value_parser = quantity(Quantity::TimeOffset), allow_negative_numbers = true)]
    pub time_offset: Option<f64>,
    /// The largest offset the estimate searches, seconds.
    #[arg(long, value_parser = quantity(Quantity::MaxTimeOffset), allow_negative_numbers = true)]
    pub max_time_offset: Option<f64>,
    /// Keep every frame the robot's track covers (continuous motion), not one per stop.
    #[arg(long)]
    pub all_frames: bool,
    /// A still robot's largest speed, mm/s (default 1).
    #[arg(long, value_parser = quantity(Quantity::StillSpeed), allow_negative_numbers = true)]
    pub still_mm_s: Option<f64>,
    /// A still robot's largest turning speed, degrees/s (default 0.1).
    #[arg(long, value_parser = quantity(Quantity::StillTurn), allow_negative_numbers = true)]
    pub still_deg_s: Option<f64>,
    /// The window the speed is measured over around each frame's stamp (the exposure and a
    /// margin), milliseconds (default 100).
    #[arg(long, value_parser = quantity(Quantity::StillWindow), allow_negative_numbers = true)]
    pub still_window_ms: Option<f64>,
    /// Where to write stations.csv, the kept pictures (frame000123.png …) and camera.yaml.
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Solve at once (ml) and print solve's report for --format.
    #[arg(long)]
    pub solve: bool,
    /// Output format: of the summary, or with --solve of solve's report.
    #[arg(long, value_enum, default_value = "text")]
    pub format: Format,
    /// Replace files in --out-dir.
    #[arg(long)]
    pub force: bool,
}

/// `plan`'s options.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("kin").args(["kinematics", "robot_model"]).required(true)))]
pub struct PlanArgs {
    #[command(flatten)]
    pub kinematics_args: KinematicsArgs,
    /// Where the sensor is.
    #[arg(long, value_enum, default_value = "eye-in-hand")]
    pub setup: SetupArg,
    /// How many stations to plan (3 to 500; default 12).
    #[arg(long, conflicts_with = "until_mm")]
    pub stations: Option<usize>,
    /// Plan as many stations as bring X's predicted translation 1σ (root-sum-square over its axes)
    /// down to this, millimetres (at most 500 stations).
    #[arg(long, value_parser = quantity(Quantity::UntilSigma), allow_negative_numbers = true)]
    pub until_mm: Option<f64>,
    /// What has been recorded so far (a station file with sensor poses, as solve reads it, e.g.
    /// detect's output): plan the stations to add to it, and say what they gain. Its answer
    /// replaces --x and --board-pose.
    #[arg(long, value_name = "RECORDING")]
    pub next: Option<PathBuf>,
    /// The board: chessboard:COLSxROWS:SQUARE or charuco:COLSxROWS:SQUARE:MARKER:DICT.
    #[arg(long, value_parser = parse_target, default_value = "chessboard:9x6:0.025")]
    pub target: Target,
    /// The camera (OpenCV or ROS YAML; default 640×480, f = 610 px).
    #[arg(long, conflicts_with = "fov_deg")]
    pub camera: Option<PathBuf>,
    /// A pinhole camera by its horizontal field of view, degrees (with --resolution).
    #[arg(long, requires = "resolution")]
    pub fov_deg: Option<f64>,
    /// The pinhole camera's resolution, WIDTHxHEIGHT pixels (with --fov-deg).
    #[arg(long, requires = "fov_deg")]
    pub resolution: Option<String>,
    /// X roughly, "x y z qw qx qy qz" (metres): gripper_T_sensor eye-in-hand (default: 6 cm off the
    /// flange, looking along it), base_T_sensor eye-to-hand (default: 1.2 m out, looking at the start pose).
    #[arg(long, value_parser = parse_x, allow_hyphen_values = true)]
    pub x: Option<handeye::Transform>,
    /// The board roughly, "x y z qw qx qy qz", in its own frame (z into the board): base_T_target
    /// eye-in-hand (default: face up on the table under the start pose), gripper_T_target eye-to-hand
    /// (default: centred on the flange, facing out).
    #[arg(long, value_parser = parse_board_pose, allow_hyphen_values = true)]
    pub board_pose: Option<handeye::Transform>,
    /// The configuration to start from, degrees (mm for prismatic joints), one per joint: every
    /// station takes the IK branch nearest to it (default: the model's ready pose, or the middle of
    /// the limits).
    #[arg(long, value_parser = parse_start_joints, allow_hyphen_values = true)]
    pub start_joints_deg: Option<JointValues>,
    /// The board's largest tilt from the line of sight, degrees (default 45).
    #[arg(long, value_parser = quantity(Quantity::MaxTilt), allow_negative_numbers = true)]
    pub max_tilt_deg: Option<f64>,
    /// The smallest side of a square in the picture, pixels (default 12).
    #[arg(long, value_parser = quantity(Quantity::MinSquare), allow_negative_numbers = true)]
    pub min_square_px: Option<f64>,
    /// How far inside the picture every corner stays, pixels (default 8).
    #[arg(long, value_parser = quantity(Quantity::ViewMargin), allow_negative_numbers = true)]
    pub margin_px: Option<f64>,
    /// The corners' expected noise σ, pixels (default 0.1).
    #[arg(long, value_parser = quantity(Quantity::PixelNoise), allow_negative_numbers = true)]
    pub pixel_noise: Option<f64>,
    /// The robot's expected rotation noise σ per axis, degrees (default 0.05).
    #[arg(long, value_parser = quantity(Quantity::RobotRotationNoise), allow_negative_numbers = true)]
    pub robot_rot_noise_deg: Option<f64>,
    /// The robot's expected translation noise σ per axis, millimetres (default 0.2).
    #[arg(long, value_parser = quantity(Quantity::RobotTranslationNoise), allow_negative_numbers = true)]
    pub robot_trans_noise_mm: Option<f64>,
    /// No joint, the flange or the camera (the board, eye-to-hand) below this height, metres in
    /// the base frame.
    #[arg(long, allow_negative_numbers = true)]
    pub floor_z: Option<f64>,
    /// A box the robot keeps out of, "x0 y0 z0 x1 y1 z1" (metres, base frame; lower then upper corner).
    #[arg(long, value_parser = parse_keep_out, allow_hyphen_values = true)]
    pub keep_out: Option<[f64; 6]>,
    /// A working point "x y z" (metres, sensor frame) whose error the plan minimises (default:
    /// points at the board's typical distance in every direction).
    #[arg(long, value_name = "\"X Y Z\"", value_parser = parse_at, allow_hyphen_values = true)]
    pub at: Option<nalgebra::Vector3<f64>>,
    /// Random seed of the candidate views: the same seed gives the same plan.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the stations here (CSV: robot_* columns, image, one column per joint in radians).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the plan as a URScript program here (six-joint arms).
    #[arg(long)]
    pub urscript: Option<PathBuf>,
    /// Output format of the report.
    #[arg(long, value_enum, default_value = "text")]
    pub format: CheckFormat,
    /// Replace --out and --urscript if they exist.
    #[arg(long)]
    pub force: bool,
}

impl PlanArgs {
    /// The kinematics.
    pub fn kinematics(&self) -> Option<JointLayout> {
        self.kinematics_args.layout(false, false)
    }

    /// The built-in model, when one is named.
    pub fn model(&self) -> Option<RobotModel> {
        self.kinematics_args.robot_model
    }
}

/// `ik`'s options.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("kin").args(["kinematics", "robot_model"]).required(true)))]
pub struct IkArgs {
    #[command(flatten)]
    pub kinematics_args: KinematicsArgs,
    /// The joint values the first pose's solution is taken nearest to, in --angles (and --units for
    /// prismatic joints); each later pose's is taken nearest to the one before it (default: the
    /// model's ready pose, or the middle of the limits).
    #[arg(long, value_parser = parse_joint_seed, allow_hyphen_values = true)]
    pub seed: Option<JointValues>,
    /// How the robot pose columns are written: the core columns, or a controller's own convention.
    #[arg(long, value_enum, default_value = "quaternion")]
    pub robot_format: RobotFormatArg,
    /// Unit of the robot's translations (and of prismatic joints written).
    #[arg(long, default_value = "m", value_parser = length_unit())]
    pub units: LengthUnit,
    /// Unit of the joint angles written (and of --seed).
    #[arg(long, default_value = "rad", value_parser = angle_unit())]
    pub angles: AngleUnit,
}

impl IkArgs {
    /// The kinematics.
    pub fn kinematics(&self) -> Option<JointLayout> {
        self.kinematics_args
            .layout(self.units.is_millimetres(), self.angles.is_degrees())
    }

    /// The built-in model, when one is named.
    pub fn model(&self) -> Option<RobotModel> {
        self.kinematics_args.robot_model
    }
}

/// `simulate --images`: the pictures each station's camera takes of the board.
#[derive(Args)]
pub struct SimulatedPictures {
    /// Render each station's picture of the board into this folder (PNG); the stations then carry an
    /// `image` column instead of the sensor columns.
    #[arg(long)]
    pub images: Option<PathBuf>,
    /// The board to render (with --images): chessboard:COLSxROWS:SQUARE or
    /// charuco:COLSxROWS:SQUARE:MARKER:DICT.
    #[arg(long, value_parser = parse_target, requires = "images", default_value = "chessboard:9x6:0.025")]
    pub target: Target,
    /// The camera to render with (with --images; default 640×480, f = 610 px, mild barrel distortion).
    #[arg(long, requires = "images")]
    pub camera: Option<PathBuf>,
    /// Blur σ of the pictures, pixels (at most 20).
    #[arg(long, default_value_t = DEFAULT_BLUR_PX, value_parser = quantity(Quantity::Blur), requires = "images", allow_negative_numbers = true)]
    pub blur_px: f64,
    /// Gaussian noise σ of the pictures, grey levels (of 255; at most 255).
    #[arg(long, default_value_t = DEFAULT_IMAGE_NOISE, value_parser = quantity(Quantity::ImageNoise), requires = "images", allow_negative_numbers = true)]
    pub image_noise: f64,
}

/// The intrinsics held fixed, as OpenCV's calibrateCamera flags.
#[derive(Args, Clone, Copy)]
pub struct IntrinsicFlags {
    /// Keep fx = fy (CALIB_FIX_ASPECT_RATIO).
    #[arg(long)]
    fix_aspect: bool,
    /// No tangential distortion: p1 = p2 = 0 (CALIB_ZERO_TANGENT_DIST).
    #[arg(long)]
    no_tangential: bool,
    /// No k3 (CALIB_FIX_K3).
    #[arg(long)]
    no_k3: bool,
}

impl IntrinsicFlags {
    /// In the library's terms.
    pub fn flags(&self) -> CalibrationFlags {
        CalibrationFlags {
            fix_aspect: self.fix_aspect,
            no_tangential: self.no_tangential,
            no_k3: self.no_k3,
        }
    }
}

/// Camera file formats that can be written.
#[derive(Clone, Copy, ValueEnum)]
pub enum CameraFormatArg {
    /// OpenCV FileStorage YAML.
    Opencv,
    /// ROS camera_info YAML.
    Ros,
}

impl From<CameraFormatArg> for CameraFormat {
    fn from(f: CameraFormatArg) -> CameraFormat {
        match f {
            CameraFormatArg::Opencv => CameraFormat::Opencv,
            CameraFormatArg::Ros => CameraFormat::Ros,
        }
    }
}

/// `solve` from pictures.
#[derive(Args)]
pub struct PictureArgs {
    /// Take the sensor poses from the pictures in the station file's `image` column, of this board:
    /// chessboard:COLSxROWS:SQUARE (inner corners, square in metres) or
    /// charuco:COLSxROWS:SQUARE:MARKER:DICT (squares; sides in metres; DICT as OpenCV names it, e.g.
    /// DICT_4X4_50). The sensor_* columns are then not needed, and the default method fits the
    /// corners' pixels.
    #[arg(long, value_parser = parse_target)]
    pub target: Option<Target>,
    /// The camera (with --target): OpenCV FileStorage YAML, ROS camera_info YAML or ViSP XML.
    #[arg(long, requires = "target")]
    pub camera: Option<PathBuf>,
    /// Estimate the intrinsics from the same pictures instead of reading them (with --target); they
    /// are then refined with X, as with --refine-camera.
    #[arg(long, requires = "target", conflicts_with = "camera")]
    pub calibrate_camera: bool,
    /// Refine the intrinsics together with X in the pixel-level fit (the camera file's values are the
    /// start; the report gives the refined ones and their 1σ).
    #[arg(long, requires = "target")]
    pub refine_camera: bool,
    /// Corner noise σ per pixel coordinate, pixels (estimated from the residuals if not given; at
    /// most 100).
    #[arg(long, requires = "target", value_parser = quantity(Quantity::PixelNoise), allow_negative_numbers = true)]
    pub pixel_noise: Option<f64>,
    #[command(flatten)]
    pub flags: IntrinsicFlags,
    #[command(flatten)]
    pub refinement: CornerArgs,
}

/// How the corners are placed on the pictures.
#[derive(Args, Clone, Copy)]
pub struct CornerArgs {
    /// Place the corners as OpenCV's cornerSubPix does with winSize (N, N): a (2N+1)-pixel window,
    /// 30 rounds, 1e-3 px. For reproducing a figure computed on OpenCV's corners; the default
    /// saddle-point refiner is the more accurate (BENCHMARKS.md, "Intrinsics").
    #[arg(long, value_name = "N", requires = "target", value_parser = whole(Quantity::SubpixHalfWindow), allow_negative_numbers = true)]
    pub subpix_window: Option<u32>,
}

impl CornerArgs {
    /// The refinement the options name.
    pub fn refinement(&self) -> Result<CornerRefinement, RequestError> {
        handeye_request::corner_refinement(self.subpix_window.map(i64::from))
    }
}

impl PictureArgs {
    /// Where the camera comes from.
    pub fn camera_request(&self) -> CameraRequest {
        CameraRequest {
            camera: self.camera.clone(),
            calibrate_camera: self.calibrate_camera,
            flags: self.flags.flags(),
        }
    }

    /// The pixel-level fit's options, with the robot noise given (if any).
    pub fn pixel_options(&self, robot_noise: Option<PoseNoise>) -> Result<PixelFitOptions, RequestError> {
        PictureRequest {
            refine_camera: self.refine_camera,
            pixel_noise: self.pixel_noise,
            subpix_window: self.refinement.subpix_window.map(i64::from),
        }
        .pixel_options(&self.camera_request(), robot_noise)
    }
}

/// `solve`'s options in the library's terms.
pub fn solve_options(min_rotation_deg: f64, noise: &NoiseArgs) -> Result<SolveOptions, RequestError> {
    SolveRequest {
        min_rotation_deg,
        noise: noise.request(),
        ..SolveRequest::default()
    }
    .options()
}

/// What `simulate` simulates.
#[derive(Args)]
pub struct SimulationArgs {
    /// Number of stations (at most 1000000).
    #[arg(long, value_parser = parse_station_count, allow_negative_numbers = true, required_unless_present = "plan", conflicts_with = "plan")]
    stations: Option<usize>,
    /// Where the sensor is.
    #[arg(long, value_enum, default_value = "eye-in-hand")]
    setup: SetupArg,
    /// Sensor rotation noise σ per axis, degrees (at most 45).
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::SimulatedRotationNoise), allow_negative_numbers = true)]
    rot_noise_deg: f64,
    /// Sensor translation noise σ per axis, millimetres (at most 1000).
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::SimulatedTranslationNoise), allow_negative_numbers = true)]
    trans_noise_mm: f64,
    /// Robot rotation noise σ per axis, degrees (at most 45).
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::SimulatedRotationNoise), allow_negative_numbers = true)]
    robot_rot_noise_deg: f64,
    /// Robot translation noise σ per axis, millimetres (at most 1000).
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::SimulatedTranslationNoise), allow_negative_numbers = true)]
    robot_trans_noise_mm: f64,
    /// Fraction of stations whose sensor pose is corrupted (up to 20° and 50 mm off), as a
    /// mis-detected target would be; the truth file lists them.
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::OutlierFraction), allow_negative_numbers = true)]
    outliers: f64,
    /// Random seed: the same seed gives the same run.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The robot: arm (a six-axis wrist that turns every way), scara (the tool points down and
    /// turns about the vertical only: a camera over a table) or gantry (it never turns).
    #[arg(long, value_enum, default_value = "arm")]
    robot: RobotArg,
    /// A SCARA's tilt between its shoulder's and its wrist's axes, degrees (0 to 10; real arms:
    /// hundredths).
    #[arg(long, default_value_t = 0.0, value_parser = quantity(Quantity::ScaraTilt), allow_negative_numbers = true)]
    tilt_deg: f64,
}

/// The robot a simulation drives.
#[derive(Clone, Copy, ValueEnum)]
pub enum RobotArg {
    /// A six-axis arm.
    Arm,
    /// A SCARA.
    Scara,
    /// A gantry.
    Gantry,
}

impl SimulationArgs {
    /// In the library's terms.
    pub fn config(&self) -> Result<SimulationConfig, RequestError> {
        SimulationRequest {
            // With --plan the plan's poses are the stations, and the count is not used.
            stations: self.stations.unwrap_or(1),
            setup: self.setup.into(),
            seed: self.seed,
            sensor_rot_deg: self.rot_noise_deg,
            sensor_trans_mm: self.trans_noise_mm,
            robot_rot_deg: self.robot_rot_noise_deg,
            robot_trans_mm: self.robot_trans_noise_mm,
            outliers: self.outliers,
            robot: match self.robot {
                RobotArg::Arm => handeye_request::SimulatedRobotRequest::Arm,
                RobotArg::Scara => handeye_request::SimulatedRobotRequest::Scara,
                RobotArg::Gantry => handeye_request::SimulatedRobotRequest::Gantry,
            },
            tilt_deg: self.tilt_deg,
        }
        .config()
    }
}

/// One method, or every method for comparison.
#[derive(Clone, Copy)]
pub enum MethodChoice {
    One(Method),
    All,
}

/// A value on the command line that clap cannot take.
#[derive(Debug)]
pub enum ArgError {
    Method(UnknownMethod),
    Target(handeye_vision::TargetError),
    /// A number outside the range an option can take, which is named.
    OutOfRange {
        given: String,
        range: &'static str,
    },
    FrameName(handeye_io::FrameNameError),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Method(e) => write!(f, "{e}, all"),
            ArgError::Target(e) => write!(f, "{e}"),
            ArgError::OutOfRange { given, range } => write!(f, "'{given}' is out of range: {range}"),
            ArgError::FrameName(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ArgError {}

fn parse_method(s: &str) -> Result<MethodChoice, ArgError> {
    if s == "all" {
        return Ok(MethodChoice::All);
    }
    s.parse::<Method>().map(MethodChoice::One).map_err(ArgError::Method)
}

fn parse_target(s: &str) -> Result<Target, ArgError> {
    s.parse().map_err(ArgError::Target)
}

/// A clap parser for a quantity: its range and refusal are the request layer's.
fn quantity(q: Quantity) -> impl Fn(&str) -> Result<f64, OutOfRange> + Clone {
    move |s| q.parse(s)
}

/// A clap parser for a whole-number quantity.
fn whole(q: Quantity) -> impl Fn(&str) -> Result<u32, OutOfRange> + Clone {
    move |s| q.parse_whole(s)
}

fn parse_station_count(s: &str) -> Result<usize, StationCountError> {
    handeye_request::station_count(s)
}

fn parse_frame(s: &str) -> Result<String, ArgError> {
    handeye_io::frame_name(s)
        .map(str::to_string)
        .map_err(ArgError::FrameName)
}

/// clap names the option before the refusal ("invalid value '' for '--join <JOIN>'").
fn parse_join(s: &str) -> Result<Join, RequestError> {
    handeye_request::join(s)
}

/// How the command line writes the options a refusal names.
pub(crate) struct Flags;

impl Spelling for Flags {
    fn name(&self, option: Opt) -> String {
        let flag = match option {
            Opt::SensorRotationNoise => "rot-noise-deg",
            Opt::SensorTranslationNoise => "trans-noise-mm",
            Opt::RobotRotationNoise => "robot-rot-noise-deg",
            Opt::RobotTranslationNoise => "robot-trans-noise-mm",
            Opt::MaxRotationSigma => "max-rot-sigma-deg",
            Opt::MaxTranslationSigma => "max-trans-sigma-mm",
            Opt::MinRotation => "min-rotation-deg",
            Opt::PixelNoise => "pixel-noise",
            Opt::SubpixWindow => "subpix-window",
            Opt::Target => "target",
            Opt::Camera => "camera",
            Opt::CalibrateCamera => "calibrate-camera",
            Opt::RefineCamera => "refine-camera",
            Opt::SensorFile => "sensor-file",
            Opt::Join => "join",
            Opt::RobotFormat => "robot-format",
            Opt::RobotRotation => "robot-rotation",
            Opt::SensorRotation => "sensor-rotation",
            Opt::Units => "units",
            Opt::RobotUnits => "robot-units",
            Opt::SensorUnits => "sensor-units",
            Opt::Setup => "setup",
            Opt::Angles => "angles",
            Opt::OutlierFraction => "outliers",
            Opt::Stations => "stations",
            Opt::RobotModel => "robot-model",
            Opt::Column => "column",
            Opt::At => "at",
            Opt::RobotPose => "robot-pose",
            Opt::MaxSigma => "max-sigma",
            Opt::TargetHeight => "target-height",
            Opt::SensorOffset => "sensor-offset",
            Opt::TargetPosition => "target-position",
            Opt::SensorPosition => "sensor-position",
            Opt::KnownSigma => "known-sigma-mm",
            Opt::ScaraTilt => "tilt-deg",
            Opt::AllowUndetermined => "allow-undetermined",
            Opt::UntilSigma => "until-mm",
            Opt::StartJoints => "start-joints-deg",
            Opt::ViewMargin => "margin-px",
            Opt::MaxTilt => "max-tilt-deg",
            Opt::MinSquare => "min-square-px",
            Opt::KeepOut => "keep-out",
            Opt::Floor => "floor-z",
            Opt::X => "x",
            Opt::BoardPose => "board-pose",
            Opt::JointSeed => "seed",
            Opt::FieldOfView => "fov-deg",
            Opt::Resolution => "resolution",
            Opt::BaseFrame => "base-frame",
            Opt::GripperFrame => "gripper-frame",
            Opt::ImageTopic => "image-topic",
            Opt::CameraInfoTopic => "camera-info-topic",
            Opt::SensorFrame => "sensor-frame",
            Opt::TrackedFrame => "tracked-frame",
            Opt::TimeOffset => "time-offset",
            Opt::MaxTimeOffset => "max-time-offset",
            Opt::StillSpeed => "still-mm-s",
            Opt::StillTurn => "still-deg-s",
            Opt::StillWindow => "still-window-ms",
            Opt::RobotStream => "robot-stream",
            Opt::SensorStream => "sensor-stream",
            Opt::JointStates => "joint-states",
            Opt::Kinematics => "kinematics",
            Opt::RobotPoseTopic => "robot-pose-topic",
            Opt::SensorPoseTopic => "sensor-pose-topic",
            _ => "?",
        };
        format!("--{flag}")
    }

    fn with_value(&self, option: Opt, value: &str) -> String {
        format!("{} {value}", self.name(option))
    }

    fn switched_on(&self, option: Opt) -> String {
        self.name(option)
    }
}
