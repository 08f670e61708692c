//! What a diagnosis can find, as data: each finding carries the figures that show it, and reports
//! phrase it.

use crate::calibration::RmsResiduals;
use crate::error::Undetermined;
use crate::station::PoseSide;
use nalgebra::Vector3;

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[non_exhaustive]
pub enum Severity {
    /// Worth knowing; the answer can still be trusted with care.
    Warning,
    /// The answer cannot be trusted.
    Fail,
}

impl Severity {
    /// `warning` or `fail`, as reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            Severity::Warning => "warning",
            Severity::Fail => "fail",
        }
    }
}

/// The diagnosis in one word: the worst severity found, or ok.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Verdict {
    /// Nothing found.
    Ok,
    /// Something worth reading before trusting the answer.
    Warning,
    /// Fix the data first.
    Fail,
}

impl Verdict {
    /// `ok`, `warning` or `fail`, as reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Ok => "ok",
            Verdict::Warning => "warning",
            Verdict::Fail => "fail",
        }
    }
}

impl From<Severity> for Verdict {
    fn from(s: Severity) -> Self {
        match s {
            Severity::Warning => Verdict::Warning,
            Severity::Fail => Verdict::Fail,
        }
    }
}

/// What a finding is about, for callers that act on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FindingKind {
    /// Fewer stations than any method needs.
    TooFewStations,
    /// The robot rotates little, or not at all, between stations.
    SmallRotations,
    /// The motion axes are parallel or nearly so (Theorem 4).
    ParallelAxes,
    /// Translations in the wrong unit on one side.
    UnitMismatch,
    /// `gripper_T_base` given for `base_T_gripper`.
    InvertedRobotPoses,
    /// `target_T_sensor` given for `sensor_T_target`.
    InvertedSensorPoses,
    /// Quaternions written x y z w, read w x y z.
    QuaternionOrder,
    /// Stations that disagree with the rest beyond the noise.
    OutlierStations,
    /// Rotation matrices transposed on one side or both.
    TransposedRotations,
    /// X's translation is implausibly long for a hand-eye set-up.
    ImplausibleTranslation,
    /// Joint angles in the other unit than declared (degrees for radians, or the reverse).
    JointAngleUnits,
    /// A DH table written in the other convention than declared.
    DhConvention,
    /// The stations fit the other setup far better.
    SetupMismatch,
    /// Robot and sensor rotate by different angles (Lemma 4): poses paired with the wrong station.
    MispairedPoses,
    /// Every motion turns about one direction (a SCARA): solvable with one known height or offset.
    ParallelRotationAxes,
    /// No motion rotates (a gantry): solvable with one known position.
    TranslationOnly,
}

impl FindingKind {
    /// The stable name reports use.
    pub fn name(self) -> &'static str {
        match self {
            FindingKind::TooFewStations => "too-few-stations",
            FindingKind::SmallRotations => "small-rotations",
            FindingKind::ParallelAxes => "parallel-axes",
            FindingKind::UnitMismatch => "unit-mismatch",
            FindingKind::InvertedRobotPoses => "inverted-robot-poses",
            FindingKind::InvertedSensorPoses => "inverted-sensor-poses",
            FindingKind::QuaternionOrder => "quaternion-order",
            FindingKind::OutlierStations => "outlier-stations",
            FindingKind::TransposedRotations => "transposed-rotations",
            FindingKind::ImplausibleTranslation => "implausible-translation",
            FindingKind::JointAngleUnits => "joint-angle-units",
            FindingKind::DhConvention => "dh-convention",
            FindingKind::SetupMismatch => "setup-mismatch",
            FindingKind::MispairedPoses => "mispaired-poses",
            FindingKind::ParallelRotationAxes => "parallel-rotation-axes",
            FindingKind::TranslationOnly => "translation-only",
        }
    }
}

/// A convention mistake that, undone, makes the stations agree far better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Mistake {
    /// That side's translations read as metres are millimetres (÷1000 fits).
    TranslationsInMillimetres {
        /// Which pose.
        side: PoseSide,
    },
    /// That side's translations are 1000× too small (×1000 fits).
    TranslationsTooSmall {
        /// Which pose.
        side: PoseSide,
    },
    /// That side's poses are inverted.
    InvertedPoses {
        /// Which pose.
        side: PoseSide,
    },
    /// That side's quaternions are in x y z w order, read as w x y z.
    QuaternionOrder {
        /// Which pose.
        side: PoseSide,
    },
    /// Both sides' quaternions are in x y z w order, read as w x y z.
    QuaternionOrderBoth,
    /// That side's rotation matrices are transposed (written column by column, read row by row).
    TransposedRotations {
        /// Which pose.
        side: PoseSide,
    },
    /// Both sides' rotation matrices are transposed.
    TransposedRotationsBoth,
    /// The joint angles are in degrees (`true`) or radians (`false`), not the unit declared.
    JointAngleUnit {
        /// The unit that fits is degrees.
        degrees: bool,
    },
    /// The DH table is in the modified (`true`) or standard (`false`) convention, not the one
    /// declared.
    DhConvention {
        /// The convention that fits is the modified one.
        modified: bool,
    },
}

impl Mistake {
    /// The kind of finding it makes.
    pub fn kind(self) -> FindingKind {
        match self {
            Mistake::TranslationsInMillimetres { .. } | Mistake::TranslationsTooSmall { .. } => {
                FindingKind::UnitMismatch
            }
            Mistake::InvertedPoses { side: PoseSide::Robot } => FindingKind::InvertedRobotPoses,
            Mistake::InvertedPoses { side: PoseSide::Sensor } => FindingKind::InvertedSensorPoses,
            Mistake::QuaternionOrder { .. } | Mistake::QuaternionOrderBoth => FindingKind::QuaternionOrder,
            Mistake::TransposedRotations { .. } | Mistake::TransposedRotationsBoth => FindingKind::TransposedRotations,
            Mistake::JointAngleUnit { .. } => FindingKind::JointAngleUnits,
            Mistake::DhConvention { .. } => FindingKind::DhConvention,
        }
    }
}

/// One thing found wrong with the data, with the figures that show it (radians, metres, 0-based
/// stations).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Finding {
    /// Fewer stations than any method needs.
    TooFewStations {
        /// Stations given.
        got: usize,
        /// Stations needed.
        need: usize,
    },
    /// The motions determine no X (no rotation, or parallel axes).
    Undetermined(Undetermined),
    /// The motion axes are at most `largest_axis_angle` apart: X is poorly determined about them.
    NearParallelAxes {
        /// The largest angle between two motion axes, radians.
        largest_axis_angle: f64,
    },
    /// The robot rotates little between stations.
    SmallRotations {
        /// The largest motion rotation, radians.
        largest_angle: f64,
        /// Motions left out for rotating less than `min_angle`.
        left_out: usize,
        /// Motions formed.
        formed: usize,
        /// The smallest rotation a motion must have to be used, radians.
        min_angle: f64,
    },
    /// Read with `mistake` undone, the stations agree far better.
    Convention {
        /// The reading that fits.
        mistake: Mistake,
        /// Other readings fit about as well (inverted robot poses, inverted sensor poses and the other
        /// setup explain the same data); `mistake` is the one with the shorter mounting.
        others_fit_too: bool,
        /// Residuals of the data as given (Park & Martin's closed form).
        as_given: RmsResiduals,
        /// Residuals of the data read that way.
        read_so: RmsResiduals,
    },
    /// These stations disagree with the others beyond the noise; the default method leaves them out.
    OutlierStations {
        /// 0-based stations, ascending.
        stations: Vec<usize>,
    },
    /// X places the sensor implausibly far (units?).
    ImplausibleTranslation(crate::calibration::Implausible),
    /// The stations fit the other setup far better than the one asked for.
    SetupMismatch {
        /// The setup that fits.
        fits: crate::station::Setup,
        /// Residuals as asked (Park & Martin's closed form).
        as_given: RmsResiduals,
        /// Residuals in the setup that fits.
        read_so: RmsResiduals,
    },
    /// Robot and sensor rotate by different angles between stations, far beyond noise (Lemma 4
    /// holds for any X): the poses are paired with the wrong stations.
    MispairedPoses {
        /// RMS of θ_A − θ_B over the motions, radians.
        rms: f64,
        /// The largest, radians.
        worst: f64,
        /// Between these stations (0-based).
        stations: (usize, usize),
    },
}

impl Finding {
    /// What it is about.
    pub fn kind(&self) -> FindingKind {
        match self {
            Finding::TooFewStations { .. } => FindingKind::TooFewStations,
            Finding::Undetermined(Undetermined::NoRotation { .. }) | Finding::SmallRotations { .. } => {
                FindingKind::SmallRotations
            }
            Finding::Undetermined(Undetermined::ParallelAxes { .. }) | Finding::NearParallelAxes { .. } => {
                FindingKind::ParallelAxes
            }
            Finding::Undetermined(Undetermined::LargeUncertainty(u)) => {
                if u.near_parallel.is_some() {
                    FindingKind::ParallelAxes
                } else {
                    FindingKind::SmallRotations
                }
            }
            Finding::Undetermined(Undetermined::FreeAlongAxis { .. }) => FindingKind::ParallelRotationAxes,
            Finding::Undetermined(Undetermined::FreeTranslation { .. }) => FindingKind::TranslationOnly,
            Finding::Convention { mistake, .. } => mistake.kind(),
            Finding::OutlierStations { .. } => FindingKind::OutlierStations,
            Finding::ImplausibleTranslation(_) => FindingKind::ImplausibleTranslation,
            Finding::SetupMismatch { .. } => FindingKind::SetupMismatch,
            Finding::MispairedPoses { .. } => FindingKind::MispairedPoses,
        }
    }

    /// How bad it is.
    pub fn severity(&self) -> Severity {
        match self {
            // Solvable with what the user knows: a warning that says what to give.
            Finding::Undetermined(Undetermined::FreeAlongAxis { .. } | Undetermined::FreeTranslation { .. }) => {
                Severity::Warning
            }
            Finding::TooFewStations { .. }
            | Finding::Undetermined(_)
            | Finding::Convention { .. }
            | Finding::SetupMismatch { .. }
            | Finding::MispairedPoses { .. } => Severity::Fail,
            Finding::NearParallelAxes { .. }
            | Finding::SmallRotations { .. }
            | Finding::OutlierStations { .. }
            | Finding::ImplausibleTranslation(_) => Severity::Warning,
        }
    }

    /// The 0-based stations concerned (empty: all of them).
    pub fn stations(&self) -> &[usize] {
        match self {
            Finding::OutlierStations { stations } => stations,
            _ => &[],
        }
    }
}

/// The diagnosis of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// Everything found.
    pub findings: Vec<Finding>,
    /// The rotation axis (unit, in [`crate::Setup::motion_frame`]) least covered by the motions: rotating
    /// about it would shrink the uncertainty most.
    pub next_axis: Option<Vector3<f64>>,
}

impl Diagnosis {
    /// The worst severity found, or ok.
    pub fn verdict(&self) -> Verdict {
        self.findings
            .iter()
            .map(Finding::severity)
            .max()
            .map_or(Verdict::Ok, Verdict::from)
    }
}
