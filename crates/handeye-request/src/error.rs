//! What a request can be refused for, and the one classification of every error the libraries
//! return: the command line maps a class to its exit status, Python to its exception class.
//!
//! A refusal names options by their role ([`Opt`]); each front end spells them its own way
//! ([`Spelling`]): `--calibrate-camera` on the command line, `calibrate_camera=True` in Python.

use crate::quantity::OutOfRange;
use crate::units::UnknownUnit;
use handeye::HandEyeError;
use handeye_io::{InputError, Reason, UnknownRotationLayout};
use handeye_vision::{CameraFileError, PictureError};
use std::path::PathBuf;

/// An option, by what it sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Opt {
    /// The sensor's rotation noise.
    SensorRotationNoise,
    /// The sensor's translation noise.
    SensorTranslationNoise,
    /// The robot's rotation noise.
    RobotRotationNoise,
    /// The robot's translation noise.
    RobotTranslationNoise,
    /// The refusal limit on the rotation σ.
    MaxRotationSigma,
    /// The refusal limit on the translation σ.
    MaxTranslationSigma,
    /// The smallest motion rotation used.
    MinRotation,
    /// The corners' noise.
    PixelNoise,
    /// OpenCV's corner window.
    SubpixWindow,
    /// The board seen in the pictures.
    Target,
    /// The camera file.
    Camera,
    /// Estimating the camera from the pictures.
    CalibrateCamera,
    /// Refining a camera file's intrinsics with X.
    RefineCamera,
    /// The file of sensor poses.
    SensorFile,
    /// How two files' rows are paired.
    Join,
    /// The robot pose columns' controller convention.
    RobotFormat,
    /// The robot's rotation columns.
    RobotRotation,
    /// The sensor's rotation columns.
    SensorRotation,
    /// The unit of lengths.
    Units,
    /// The unit of the robot's lengths.
    RobotUnits,
    /// The unit of the sensor's lengths.
    SensorUnits,
    /// Which setup: eye-in-hand or eye-to-hand.
    Setup,
    /// The unit of angles.
    Angles,
    /// The share of simulated outliers.
    OutlierFraction,
    /// The number of simulated stations.
    Stations,
    /// A built-in robot model.
    RobotModel,
    /// The file's own names of the columns.
    Column,
    /// A working point in the sensor frame.
    At,
    /// A robot pose given on the command line.
    RobotPose,
    /// How many σ two answers (or a touch and its prediction) may differ by.
    MaxSigma,
    /// The target's height (or offset) along a SCARA's axis.
    TargetHeight,
    /// The sensor's offset (or height) along a SCARA's axis.
    SensorOffset,
    /// The target's position, for a gantry.
    TargetPosition,
    /// The sensor's position, for a gantry.
    SensorPosition,
    /// The σ of a known height, offset or position.
    KnownSigma,
    /// A simulated SCARA's axis tilt.
    ScaraTilt,
    /// Answering with what the motions leave free held at a documented value, or beyond the σ
    /// limits.
    AllowUndetermined,
    /// Planning as many stations as bring X's translation σ to a value.
    UntilSigma,
    /// The configuration a plan starts from.
    StartJoints,
    /// How far inside the picture a planned view keeps the board.
    ViewMargin,
    /// A planned view's largest tilt.
    MaxTilt,
    /// A planned view's smallest square.
    MinSquare,
    /// A box the robot keeps out of.
    KeepOut,
    /// The floor the robot keeps above.
    Floor,
    /// X given: roughly for a plan, exactly for a simulation.
    X,
    /// The board's pose given: roughly for a plan, exactly for a simulation.
    BoardPose,
    /// The joint values inverse kinematics starts from.
    JointSeed,
    /// A pinhole camera's horizontal field of view.
    FieldOfView,
    /// A pinhole camera's resolution.
    Resolution,
    /// A recording's robot base frame.
    BaseFrame,
    /// A recording's gripper frame.
    GripperFrame,
    /// A recording's image topic.
    ImageTopic,
    /// A recording's camera_info topic.
    CameraInfoTopic,
    /// A tracker's sensor frame in a recording.
    SensorFrame,
    /// A tracker's tracked frame in a recording.
    TrackedFrame,
    /// The recording's clock offset.
    TimeOffset,
    /// The largest clock offset searched.
    MaxTimeOffset,
    /// A still robot's largest speed.
    StillSpeed,
    /// A still robot's largest turning speed.
    StillTurn,
    /// The window speeds are measured over.
    StillWindow,
    /// A timestamped stream of robot poses.
    RobotStream,
    /// A timestamped stream of sensor poses.
    SensorStream,
    /// The topic of the robot's joint states.
    JointStates,
    /// The robot's kinematics file.
    Kinematics,
    /// A topic of the robot's poses.
    RobotPoseTopic,
    /// A topic of the sensor's (a tracker's) poses.
    SensorPoseTopic,
}

/// How a front end writes its options.
pub trait Spelling {
    /// The option's name (`--camera`, `camera`).
    fn name(&self, option: Opt) -> String;
    /// The option given a value (`--camera FILE`, `camera='FILE'`).
    fn with_value(&self, option: Opt, value: &str) -> String;
    /// A switch turned on (`--calibrate-camera`, `calibrate_camera=True`).
    fn switched_on(&self, option: Opt) -> String;
}

/// A request that cannot be carried out as asked.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RequestError {
    /// A number outside its range.
    #[error("{error}")]
    Value {
        /// The option.
        option: Opt,
        /// Why.
        error: OutOfRange,
    },
    /// A unit word that is not one.
    #[error("{error}")]
    Unit {
        /// The option.
        option: Opt,
        /// Why.
        error: UnknownUnit,
    },
    /// A rotation layout that is not one.
    #[error("{error}")]
    RotationLayout {
        /// The option.
        option: Opt,
        /// Why.
        error: UnknownRotationLayout,
    },
    /// A robot format that is not one.
    #[error("'{given}' is not a robot format: one of {}", handeye_io::RobotFormat::ALL.iter().map(|f| f.name()).collect::<Vec<_>>().join(", "))]
    RobotFormat {
        /// What was given.
        given: String,
    },
    /// A number of stations to simulate that is out of range.
    #[error("{0}")]
    Stations(#[from] crate::quantity::StationCountError),
    /// A robot model that is not built in.
    #[error("{0}")]
    RobotModel(#[from] handeye::kinematics::UnknownRobotModel),
    /// A join on nothing.
    #[error("the join needs 'row' or a column name")]
    EmptyJoin,
    /// A column's name given that is not `OURS=THEIRS`, or names a column twice.
    #[error("'{given}': {why}")]
    ColumnName {
        /// What was given.
        given: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// Two options that exclude each other.
    #[error("these two options exclude each other")]
    Conflict(Opt, Opt),
    /// An option that must be given, and what it is for.
    #[error("an option is missing: {1}")]
    Missing(Opt, &'static str),
    /// Sensor poses from a file and from pictures at once.
    #[error("the sensor poses come from the pictures; a sensor file does not apply")]
    SensorFileWithPictures,
    /// An option of picture runs given without the pictures' target.
    #[error("this option applies to pictures, and needs the target")]
    NeedsTarget(Opt),
    /// Pictures without a camera.
    #[error("pictures need the camera: a camera file, or estimating it")]
    NoCamera,
    /// More than one known value, where one fixes what the motions leave free.
    #[error("give one known height, offset or position, not two")]
    TwoKnown(Opt, Opt),
    /// A σ for a known value that was not given.
    #[error("a σ for a known value needs the value")]
    SigmaWithoutKnown,
    /// Working points asked of an answer without a covariance.
    #[error("working points need the answer's covariance, which only the ml method gives")]
    PointsNeedCovariance,
    /// A point or pose that is not one.
    #[error("'{given}' {why}")]
    Numbers {
        /// The option.
        option: Opt,
        /// What was given, bounded.
        given: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// A camera file that cannot be read.
    #[error("{}: {error}", .path.display())]
    Camera {
        /// The file.
        path: PathBuf,
        /// Why.
        error: CameraFileError,
    },
}

impl RequestError {
    /// The refusal in a front end's words.
    pub fn message(&self, spell: &dyn Spelling) -> String {
        match self {
            RequestError::Value { option, .. }
            | RequestError::Numbers { option, .. }
            | RequestError::Unit { option, .. }
            | RequestError::RotationLayout { option, .. } => format!("{}: {self}", spell.name(*option)),
            RequestError::RobotFormat { .. } => format!("{}: {self}", spell.name(Opt::RobotFormat)),
            RequestError::RobotModel(_) => format!("{}: {self}", spell.name(Opt::RobotModel)),
            RequestError::Stations(_) => format!("{}: {self}", spell.name(Opt::Stations)),
            RequestError::EmptyJoin => format!("{} needs 'row' or a column name", spell.name(Opt::Join)),
            RequestError::ColumnName { .. } => format!("{}: {self}", spell.name(Opt::Column)),
            RequestError::Conflict(a, b) => format!("{} and {} exclude each other", spell.name(*a), spell.name(*b)),
            RequestError::Missing(option, why) => format!("{} is needed: {why}", spell.name(*option)),
            RequestError::TwoKnown(a, b) => format!(
                "{} and {}: give one known height, offset or position (one fixes what the motions leave free)",
                spell.name(*a),
                spell.name(*b)
            ),
            RequestError::SigmaWithoutKnown => format!(
                "{} is the σ of a known height, offset or position: give one too",
                spell.name(Opt::KnownSigma)
            ),
            RequestError::SensorFileWithPictures => format!(
                "{} reads the sensor poses from the pictures; {} does not apply",
                spell.name(Opt::Target),
                spell.name(Opt::SensorFile)
            ),
            RequestError::NeedsTarget(option) => format!(
                "{} applies to pictures (a station file with an image column): give {} too, or leave it out",
                spell.name(*option),
                spell.with_value(Opt::Target, "SPEC")
            ),
            RequestError::NoCamera => format!(
                "{} needs the camera: {}, or {} to estimate it",
                spell.name(Opt::Target),
                spell.with_value(Opt::Camera, "FILE"),
                spell.switched_on(Opt::CalibrateCamera)
            ),
            RequestError::PointsNeedCovariance => format!("{}: {self}", spell.name(Opt::At)),
            RequestError::Camera { .. } => self.to_string(),
        }
    }

    /// Its class: a camera file that cannot be read, or kinematics that name no known robot, are
    /// bad input; the rest are requests that cannot be carried out.
    pub fn class(&self) -> ErrorClass {
        match self {
            RequestError::Camera { .. } | RequestError::RobotModel(_) => ErrorClass::Input,
            _ => ErrorClass::Usage,
        }
    }
}

/// What kind of failure an error is, for every front end alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorClass {
    /// The request itself cannot be carried out (an option out of range, options that exclude each
    /// other): the command line's exit 2, Python's `ValueError`.
    Usage,
    /// Input that cannot be used: a file, a line, an array (exit 1, `InputError`).
    Input,
    /// The motions do not determine X: parallel axes, no rotation, too few stations, or a σ beyond
    /// the limits (exit 3, `DegenerateMotionError`).
    Undetermined,
    /// Pictures that give no calibration (exit 1, `PictureError`).
    Pictures,
    /// Anything else: a method that failed on its own (exit 1, `HandEyeError`).
    Failure,
}

/// The class of a calibration's error.
pub fn class_of(e: &HandEyeError) -> ErrorClass {
    match e {
        HandEyeError::Undetermined(_) | HandEyeError::TooFewStations { .. } => ErrorClass::Undetermined,
        HandEyeError::NonFinite { .. }
        | HandEyeError::InvalidRotation { .. }
        | HandEyeError::AbsurdTranslation { .. } => ErrorClass::Input,
        _ => ErrorClass::Failure,
    }
}

/// The class of a file's error: the calibration's class when the file's stations were refused
/// by it, else bad input.
pub fn class_of_input(e: &InputError) -> ErrorClass {
    match &e.reason {
        Reason::Calibration(c) => match class_of(c) {
            // The file's line is named; a pose the calibration refused is the file's fault.
            ErrorClass::Failure => ErrorClass::Input,
            class => class,
        },
        Reason::TooFewStations { .. } => ErrorClass::Undetermined,
        _ => ErrorClass::Input,
    }
}

/// The class of a picture run's error.
pub fn class_of_pictures(e: &PictureError) -> ErrorClass {
    match e {
        PictureError::Calibration(c) => class_of(c),
        _ => ErrorClass::Pictures,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A front end that spells options in capitals, to see that messages take its spelling.
    struct Shouting;
    impl Spelling for Shouting {
        fn name(&self, option: Opt) -> String {
            format!("{option:?}").to_uppercase()
        }
        fn with_value(&self, option: Opt, value: &str) -> String {
            format!("{}<{value}>", self.name(option))
        }
        fn switched_on(&self, option: Opt) -> String {
            format!("{}!", self.name(option))
        }
    }

    #[test]
    fn messages_are_in_the_front_ends_words() {
        assert_eq!(
            RequestError::NoCamera.message(&Shouting),
            "TARGET needs the camera: CAMERA<FILE>, or CALIBRATECAMERA! to estimate it"
        );
        let e = RequestError::Value {
            option: Opt::PixelNoise,
            error: crate::Quantity::PixelNoise.check(0.0).unwrap_err(),
        };
        assert_eq!(
            e.message(&Shouting),
            "PIXELNOISE: '0' is out of range: a corner noise σ is above 0 and at most 100 pixels"
        );
        assert_eq!(e.class(), ErrorClass::Usage);
    }

    #[test]
    fn too_few_stations_is_undetermined_everywhere() {
        let few = HandEyeError::TooFewStations { got: 2, need: 3 };
        assert_eq!(class_of(&few), ErrorClass::Undetermined);
        assert_eq!(
            class_of_pictures(&PictureError::Calibration(few)),
            ErrorClass::Undetermined
        );
    }
}
