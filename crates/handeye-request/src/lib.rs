//! The one layer between the handeye libraries and their two front ends, the `handeye` command
//! (clap) and the `handeye` Python package (pyo3). Each rule a front end applies before calling a
//! library is written here once: an option's range, default and refusal ([`Quantity`]), the unit
//! words ([`LengthUnit`], [`AngleUnit`]), the validated requests that become the libraries' options
//! in SI units ([`SolveRequest`], [`NoiseRequest`], [`SigmaRequest`], [`ColumnsRequest`],
//! [`CameraRequest`], [`PictureRequest`]), and the one classification of every error
//! ([`ErrorClass`]), which the command line maps to exit statuses and Python to exception classes.
//!
//! A front end parses its arguments, builds a request, calls the library, and writes. Refusals
//! name options by role ([`Opt`]) and each front end spells them ([`Spelling`]): no library here
//! or below knows a flag.
#![deny(missing_docs)]
#![warn(unreachable_pub)]

mod bag;
mod error;
mod plan;
mod quantity;
mod request;
mod units;

pub use bag::{
    BagOptions, Destination, ExtractError, Extracted, Recording, extract, list_recording, picture_name, recording_chain,
};
pub use error::{ErrorClass, Opt, RequestError, Spelling, class_of, class_of_input, class_of_pictures};
pub use plan::{
    DEFAULT_PLAN_PIXEL_NOISE, DEFAULT_PLAN_ROBOT_ROT_DEG, DEFAULT_PLAN_ROBOT_TRANS_MM, DEFAULT_PLAN_STATIONS,
    MAX_PLAN_STATIONS, PLAN_ATTEMPTS, PlanRequest, RecordingError, joint_scales, joint_seed, pinhole_camera,
    plan_camera, read_recording, ready_pose, start_configuration,
};
pub use quantity::{
    DEFAULT_BLUR_PX, DEFAULT_IMAGE_NOISE, DEFAULT_MAX_ROT_SIGMA_DEG, DEFAULT_MAX_SIGMA, DEFAULT_MAX_TILT_DEG,
    DEFAULT_MAX_TRANS_SIGMA_MM, DEFAULT_MIN_SQUARE_PX, MAX_ROT_NOISE_DEG, MAX_SIMULATED_STATIONS, MAX_TRANS_NOISE_MM,
    OutOfRange, Quantity, Range, StationCountError, check_station_count, station_count,
};
pub use request::{
    AccuracyRequest, CROSS_VALIDATION_MAX_STATIONS, CameraRequest, ColumnsRequest, CompareError, Compared,
    CornerErrors, KnownRequest, MAX_KNOWN_M, MAX_WORK_POINT_M, NoiseRequest, PictureAccuracy, PictureRequest,
    SigmaRequest, SimulatedRobotRequest, SimulationRequest, SolveRequest, checked_work_point, column_names, compare,
    corner_refinement, join, joint_values, keep_out_box, known_position, max_sigma, picture_options_without_target,
    picture_source, pose, prediction_report, robot_format, robot_model, robot_pose, rotation_layout, spelled,
    spelled_check, with_accuracy, work_point,
};
pub use units::{AngleUnit, LengthUnit, UnknownUnit};
