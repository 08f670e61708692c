//! The exceptions, and how the libraries' errors become them. Messages are the command line's.

use handeye::{HandEyeError as CoreError, PoseSide};
use handeye_io::{Fix, InputError as FileError, LinkRole};
use handeye_request::{AngleUnit, ErrorClass, LengthUnit, Opt, RequestError, Spelling};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    handeye,
    HandEyeError,
    PyValueError,
    "Anything handeye refuses: a ValueError, so that code catching cv2's errors as ValueError still works."
);
pyo3::create_exception!(
    handeye,
    DegenerateMotionError,
    HandEyeError,
    "The motions do not determine X: all rotation axes parallel, no rotation at all, or too few stations. \
     OpenCV returns an answer here with no warning."
);
pyo3::create_exception!(
    handeye,
    InputError,
    HandEyeError,
    "Bad input: a file that cannot be read (`.file` and `.line` say where, None where unknown), or an \
     array of the wrong shape, with a non-finite number or a matrix that is not a rotation."
);
pyo3::create_exception!(
    handeye,
    PictureError,
    HandEyeError,
    "Pictures that give no calibration: too few show the board, or a picture or camera file is unusable."
);

/// An `InputError` with its place.
pub(crate) fn input_error(message: String, file: Option<String>, line: Option<usize>) -> PyErr {
    Python::attach(|py| {
        let err = InputError::new_err(message);
        let value = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail.
        let _ = value.setattr("file", file);
        let _ = value.setattr("line", line);
        err
    })
}

/// An array argument that is unusable: `what` names it, as the caller wrote it.
pub(crate) fn bad_array(what: impl std::fmt::Display) -> PyErr {
    input_error(what.to_string(), None, None)
}

/// The exception of each class of error (the request layer classifies them), with `message`.
pub(crate) fn exception(class: ErrorClass, message: String) -> PyErr {
    match class {
        ErrorClass::Undetermined => DegenerateMotionError::new_err(message),
        ErrorClass::Input => input_error(message, None, None),
        ErrorClass::Pictures => PictureError::new_err(message),
        ErrorClass::Usage => PyValueError::new_err(message),
        _ => HandEyeError::new_err(message),
    }
}

/// A file's error, with its file and line.
pub(crate) fn from_file(e: FileError) -> PyErr {
    let message = format!("{e}{}", keyword_for(&e));
    match handeye_request::class_of_input(&e) {
        ErrorClass::Input => input_error(message, Some(e.file.clone()), e.line),
        class => exception(class, message),
    }
}

/// The keyword that fixes `e`, as a hint after its message: the library names what to set, Python
/// names its keyword.
pub(crate) fn keyword_for(e: &FileError) -> &'static str {
    keyword_of(e.fix())
}

pub(crate) fn keyword_of(fix: Option<Fix>) -> &'static str {
    match fix {
        Some(Fix::NameLink(LinkRole::Base)) => " (base_link=)",
        Some(Fix::NameLink(LinkRole::Tip)) => " (tip_link=)",
        Some(Fix::AnglesInDegrees) => " (angles=\"deg\")",
        Some(Fix::KnownAlongAxis) => {
            " (target_height= or sensor_offset=, metres; allow_undetermined=True answers with the target at 0 along k, marked free)"
        }
        Some(Fix::KnownPosition) => {
            " (target_position= or sensor_position=, metres; allow_undetermined=True answers with the target at the origin, marked free)"
        }
        _ => "",
    }
}

/// A calibration's refusal of arrays: a bad pose is named by its argument and index.
pub(crate) fn from_core(e: CoreError, robot: &str, sensor: &str) -> PyErr {
    let name = |side: &PoseSide| match side {
        PoseSide::Robot => robot,
        PoseSide::Sensor => sensor,
    };
    match &e {
        CoreError::NonFinite { station, side } => {
            bad_array(format!("{}[{station}] contains a non-finite number", name(side)))
        }
        CoreError::AbsurdTranslation { station, side, metres } => bad_array(format!(
            "{}[{station}]: the translation is {metres:.3e} m long, beyond the {} km any recording spans; check its \
             units",
            name(side),
            handeye::MAX_TRANSLATION_M / 1e3
        )),
        CoreError::InvalidRotation { station, side, defect } => {
            bad_array(format!("{}[{station}] is not a rotation matrix: {defect}", name(side)))
        }
        CoreError::Undetermined(handeye::Undetermined::FreeAlongAxis { .. }) => exception(
            handeye_request::class_of(&e),
            format!("{e}{}", keyword_of(Some(Fix::KnownAlongAxis))),
        ),
        CoreError::Undetermined(handeye::Undetermined::FreeTranslation { .. }) => exception(
            handeye_request::class_of(&e),
            format!("{e}{}", keyword_of(Some(Fix::KnownPosition))),
        ),
        _ => exception(handeye_request::class_of(&e), e.to_string()),
    }
}

/// Refuses, as the command line does with exit 3, an answer whose uncertainty exceeds `limits`
/// (`None`: the caller allowed it). The message says how to have it anyway.
pub(crate) fn refuse_undetermined(cal: &handeye::Calibration, limits: Option<handeye::SigmaLimits>) -> PyResult<()> {
    match limits.and_then(|l| cal.undetermined(&l)) {
        None => Ok(()),
        Some(u) => Err(DegenerateMotionError::new_err(format!(
            "{}. No transform is returned (allow_undetermined=True returns it, with its σ; \
             max_rot_sigma_deg and max_trans_sigma_mm set the limits)",
            CoreError::Undetermined(u)
        ))),
    }
}

/// A report with its fixes spelled as keyword arguments.
pub(crate) fn spelled(report: handeye_io::Report) -> handeye_io::Report {
    handeye_request::spelled(report, &Keywords)
}

/// A diagnosis with its fixes spelled as keyword arguments.
pub(crate) fn spelled_check(report: handeye_io::CheckReport) -> handeye_io::CheckReport {
    handeye_request::spelled_check(report, &Keywords)
}

/// How Python writes the options a refusal names: its keyword arguments.
pub(crate) struct Keywords;

impl Spelling for Keywords {
    fn name(&self, option: Opt) -> String {
        match option {
            Opt::SensorRotationNoise => "rot_noise_deg",
            Opt::SensorTranslationNoise => "trans_noise_mm",
            Opt::RobotRotationNoise => "robot_rot_noise_deg",
            Opt::RobotTranslationNoise => "robot_trans_noise_mm",
            Opt::MaxRotationSigma => "max_rot_sigma_deg",
            Opt::MaxTranslationSigma => "max_trans_sigma_mm",
            Opt::MinRotation => "min_rotation_deg",
            Opt::PixelNoise => "pixel_noise",
            Opt::SubpixWindow => "subpix_window",
            Opt::Target => "target",
            Opt::Camera => "camera",
            Opt::CalibrateCamera => "calibrate_camera",
            Opt::RefineCamera => "refine_camera",
            Opt::SensorFile => "sensor_file",
            Opt::Join => "join",
            Opt::RobotFormat => "robot_format",
            Opt::RobotRotation => "robot_rotation",
            Opt::SensorRotation => "sensor_rotation",
            Opt::Units => "units",
            Opt::RobotUnits => "robot_units",
            Opt::SensorUnits => "sensor_units",
            Opt::Setup => "setup",
            Opt::Angles => "angles",
            Opt::OutlierFraction => "outliers",
            Opt::Stations => "stations",
            Opt::RobotModel => "robot_model",
            Opt::Column => "columns",
            Opt::At => "at",
            Opt::RobotPose => "base_T_gripper",
            Opt::MaxSigma => "max_sigma",
            Opt::TargetHeight => "target_height",
            Opt::SensorOffset => "sensor_offset",
            Opt::TargetPosition => "target_position",
            Opt::SensorPosition => "sensor_position",
            Opt::KnownSigma => "known_sigma_mm",
            Opt::ScaraTilt => "tilt_deg",
            Opt::AllowUndetermined => "allow_undetermined",
            Opt::UntilSigma => "until_mm",
            Opt::StartJoints => "start_joints_deg",
            Opt::ViewMargin => "margin_px",
            Opt::MaxTilt => "max_tilt_deg",
            Opt::MinSquare => "min_square_px",
            Opt::KeepOut => "keep_out",
            Opt::Floor => "floor_z",
            Opt::X => "x",
            Opt::BoardPose => "board_pose",
            Opt::JointSeed => "seed",
            Opt::FieldOfView => "fov_deg",
            Opt::Resolution => "resolution",
            Opt::BaseFrame => "base_frame",
            Opt::GripperFrame => "gripper_frame",
            Opt::ImageTopic => "image_topic",
            Opt::CameraInfoTopic => "camera_info_topic",
            Opt::SensorFrame => "sensor_frame",
            Opt::TrackedFrame => "tracked_frame",
            Opt::TimeOffset => "time_offset",
            Opt::MaxTimeOffset => "max_time_offset",
            Opt::StillSpeed => "still_mm_s",
            Opt::StillTurn => "still_deg_s",
            Opt::StillWindow => "still_window_ms",
            Opt::RobotStream => "robot_stream",
            Opt::SensorStream => "sensor_stream",
            Opt::JointStates => "joint_states",
            Opt::Kinematics => "kinematics",
            Opt::RobotPoseTopic => "robot_pose_topic",
            Opt::SensorPoseTopic => "sensor_pose_topic",
            _ => "?",
        }
        .to_string()
    }

    fn with_value(&self, option: Opt, value: &str) -> String {
        format!("{}='{value}'", self.name(option))
    }

    fn switched_on(&self, option: Opt) -> String {
        format!("{}=True", self.name(option))
    }
}

/// A refused request as Python raises it: `InputError` for a file that cannot be read, else
/// `ValueError`.
pub(crate) fn refused(e: RequestError) -> PyErr {
    let message = e.message(&Keywords);
    match (&e, e.class()) {
        (RequestError::Camera { path, .. }, _) => input_error(message, Some(path.display().to_string()), None),
        (_, ErrorClass::Input) => input_error(message, None, None),
        _ => PyValueError::new_err(message),
    }
}

/// A unit of length as Python names it.
pub(crate) fn length_unit(units: &str) -> PyResult<LengthUnit> {
    unit_of(Opt::Units, units)
}

/// The unit of length `option` names.
pub(crate) fn unit_of(option: Opt, units: &str) -> PyResult<LengthUnit> {
    units
        .parse()
        .map_err(|error| refused(RequestError::Unit { option, error }))
}

/// A unit of angle as Python names it.
pub(crate) fn angle_unit(angles: &str) -> PyResult<AngleUnit> {
    angles.parse().map_err(|error| {
        refused(RequestError::Unit {
            option: Opt::Angles,
            error,
        })
    })
}

/// What a Python int beyond 64 bits reads as in a refusal: its digits, at most 40.
fn int_words(obj: &Bound<'_, PyAny>) -> String {
    let text = obj.str().map(|s| s.to_string()).unwrap_or_default();
    match text.char_indices().nth(40) {
        None => text,
        Some((cut, _)) => format!("{}… ({} digits)", &text[..cut], text.len()),
    }
}

/// A whole-number argument. pyo3 names the argument of a TypeError only, so an int too large for
/// 64 bits raised a bare "OverflowError: int too big to convert"; `out_of_range` words the refusal
/// of such a number as the option's own range would.
pub(crate) fn whole(obj: &Bound<'_, PyAny>, name: &str, out_of_range: impl FnOnce(String) -> String) -> PyResult<i64> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "argument '{name}': a whole number, not a bool"
        )));
    }
    obj.extract::<i64>().map_err(|e| {
        if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
            PyValueError::new_err(format!("{name}: {}", out_of_range(int_words(obj))))
        } else {
            pyo3::exceptions::PyTypeError::new_err(format!("argument '{name}': {}", e.value(obj.py())))
        }
    })
}

/// `simulate`'s `stations`, named when it is no count.
pub(crate) fn station_count(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let words = |given| handeye_request::StationCountError { given }.to_string();
    let n = whole(obj, "stations", words)?;
    usize::try_from(n).map_err(|_| PyValueError::new_err(format!("stations: {}", words(n.to_string()))))
}

/// `simulate`'s `seed`: any 64-bit whole number.
pub(crate) fn seed(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    let words = |given| {
        format!(
            "'{given}' is out of range: a seed is a whole number from 0 to {}",
            u64::MAX
        )
    };
    if !obj.is_instance_of::<pyo3::types::PyBool>()
        && let Ok(seed) = obj.extract::<u64>()
    {
        return Ok(seed);
    }
    let n = whole(obj, "seed", words)?;
    Err(PyValueError::new_err(format!("seed: {}", words(n.to_string()))))
}

/// `subpix_window`, its range the request layer's.
pub(crate) fn subpix_window(obj: &Bound<'_, PyAny>) -> PyResult<Option<i64>> {
    if obj.is_none() {
        return Ok(None);
    }
    whole(obj, "subpix_window", |given| {
        handeye_request::OutOfRange {
            quantity: handeye_request::Quantity::SubpixHalfWindow,
            given,
        }
        .to_string()
    })
    .map(Some)
}

/// A refusal of the pictures, as its class says, with the command line's `FILE:LINE:` message.
pub(crate) fn refused_pictures(file: &handeye_io::ImageStationFile, e: handeye_vision::PictureError) -> PyErr {
    exception(
        handeye_request::class_of_pictures(&e),
        format!("{}{}", e.located(file), keyword_of(e.fix())),
    )
}
