//! File formats, robot conventions and reports for `handeye`: everything that turns files into
//! [`handeye::Station`]s and calibrations into text. The `handeye` command, the Python package and
//! the image pipeline read and write through this crate, so that they agree.
//!
//! - Reading: [`StationSource`] (or [`read_stations`], [`read_joined`], [`parse_csv`],
//!   [`parse_json`], [`parse_yaml`]) with a [`Layout`] of columns: the core layout, a robot
//!   controller's convention ([`RobotFormat`]) or a generic one ([`RotationSpec`], [`PoseSpec`]).
//!   Errors are [`InputError`]s: file, line, side and [`Reason`] as data; their `Display` is
//!   `FILE:LINE: what is wrong`. [`StationFile::locate`] places a calibration's refusal the same way.
//! - Reporting: [`Report`] (one calibration), [`Comparison`] (every method), [`CheckReport`] (the
//!   diagnosis) and [`TruthReport`] (a simulation), in display units with every message phrased; JSON
//!   and YAML by serde ([`to_json`], [`to_yaml`]), and [`solve_text`], [`comparison_text`],
//!   [`check_text`], [`ros2`], [`urdf`] and [`html_page`] reading the same structs.
//! - Joint angles: a [`JointLayout`] on a [`StationSource`] reads the robot columns as joints
//!   (`joint_1` … or the joints' names) through forward kinematics from a [`KinematicsSpec`]: a URDF
//!   ([`parse_urdf`]), a DH table in YAML ([`parse_dh_table`]) or a built-in model
//!   ([`handeye::kinematics::RobotModel`]); [`read_joint_file`] gives the joint values themselves and
//!   [`joint_readings`] the stations read the other ways joints are commonly mistaken.
//! - Writing stations: [`stations_csv`], [`robot_poses_csv`]; writing any output: [`write_new`]
//!   (never through a link, never half-written, nothing replaced unless asked).
//!
//! To add a file format: a parser in `read/` returning a [`StationFile`]. To add an output format: a
//! writer in `report/` that reads [`Report`].
#![deny(missing_docs)]
#![warn(unreachable_pub)]

pub mod bag;
mod error;
mod kinematics;
mod layout;
mod output;
mod read;
mod report;
mod write;

pub use error::{
    ChainProblem, Document, Fix, InputError, LinkRole, MAX_ANGLE_RAD, PoseError, Reason, UnsupportedJoint, bounded,
};
pub use kinematics::{JointLayout, Kinematics, KinematicsSpec, generic_joint_columns, parse_dh_table, parse_urdf};
pub use layout::{COLUMNS, Layout, PoseSpec, RobotFormat, RobotFrames, RotationSpec, UnknownRotationLayout};
pub use output::{OutputError, output_folder, refuse_overwrite, write_new};
pub use read::nesting::{MAX_NESTING, TooDeep, check_xml_nesting, check_yaml_nesting};
pub use read::{
    ColumnNames, IMAGE_COLUMN, ImageStationFile, InputKind, Join, JointFile, JointLimitWarning, SavedCalibration,
    StationFile, StationSource, degrees_refusal, diagnose_source, joint_readings, joint_values, parse_calibration,
    parse_csv, parse_image_csv, parse_json, parse_yaml, read_calibration, read_image_stations, read_input_bytes,
    read_input_text, read_joined, read_joint_file, read_joint_file_with_any_sensor, read_number_columns,
    read_robot_poses, read_stations,
};
pub use report::{
    AxisReport, CameraModel, CameraReport, CameraSigmaReport, CameraSource, CandidateCounts, CheckReport, Comparison,
    CornerRefinerReport, CornerReport, CornersReport, CrossValidationReport, CrossValidationSkipped, DiagnosticsReport,
    Distance, Figure, FindingReport, FitReport, FixOption, FixReport, FormatError, FrameNameError, Frames,
    HeldOutReport, ImageReport, LeftOutFrame, LimitedBy, ListedEdge, ListedTopic, LocateReport, MAX_STATION_BARS,
    MOTIONS_LISTED, MotionReport, NextMotion, NoiseReport, Numbering, OffsetKind, Outcome, PixelNoiseReport, PlanNoise,
    PlanReport, PlanStationReport, PointReport, PointShiftReport, PointsFrom, PredictedSigma, PredictedStationReport,
    PredictionReport, QuaternionReport, RecordingListing, RecordingReport, RecordingStation, RenderingReport, Report,
    ResidualsReport, ShiftReport, ShiftVerdict, SolvabilityReport, SpreadReport, StationReport, TermsReport,
    TouchReport, TouchVerdict, TransformReport, TruthReport, UncertaintyReport, UniquenessReport, VerifyReport,
    WarningReport, advice, by_row, check_text, comparison_text, default_frames, frame_name, html_page,
    html_page_undetermined, listing_text, locate_text, optical_t_body, plan_csv, plan_text, printable, recording_text,
    ros2, shift_text, solve_text, to_json, to_yaml, urdf, urdf_rpy, urscript, verify_text,
};
pub use write::{PictureRow, picture_stations_csv, robot_format_csv, robot_poses_csv, stations_csv};
