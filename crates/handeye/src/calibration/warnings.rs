//! What the user should know about a calibration: the motions' checks and the answer's.

use super::options::SolveOptions;
use super::plausibility::{Implausible, implausible};
use super::residuals::{RmsResiduals, rms};
use crate::one_equation::Solvability;
use crate::refine::{NOISE_BELOW_DATA_FRACTION, NoiseSpec, Refinement, RobotNoise};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use crate::uniqueness::Uniqueness;
use nalgebra::Vector3;

/// RMS Lemma-4 angle mismatch (degrees) above which the pairing of poses is questioned.
pub const ANGLE_MISMATCH_WARN_DEG: f64 = 1.0;

/// RMS axial translation mismatch (metres) above which the units are questioned.
pub const AXIAL_MISMATCH_WARN_M: f64 = 0.01;

/// The solvability of one motion used in the solution (Lemma 4 and eq. 3.9 along the axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionCheck {
    /// 0-based index of the first station.
    pub from: usize,
    /// 0-based index of the second station.
    pub to: usize,
    /// Robot rotation angle θ_A, radians.
    pub angle_a: f64,
    /// Robot rotation axis k_A (unit, in [`Setup::motion_frame`]), half-turns aligned.
    pub axis_a: Vector3<f64>,
    /// Sensor rotation angle θ_B, radians.
    pub angle_b: f64,
    /// The mismatches; zero for exact data.
    pub solvability: Solvability,
}

/// What a warning is about, for callers that act on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// The motion axes are close to parallel: the rotation about them is poorly determined.
    NearParallelAxes,
    /// More than a tenth of the motions rotate too little and were left out.
    SmallRotationsLeftOut,
    /// Robot and sensor rotation angles disagree (Lemma 4).
    AngleMismatch,
    /// Translations along the rotation axes disagree (eq. 3.9).
    AxialMismatch,
    /// The data fit the other setup (eye-in-hand vs eye-to-hand) far better.
    SetupMismatch,
    /// Fewer than half of the stations are consistent with the answer.
    FewInliers,
    /// X's translation is implausibly long for the setup.
    ImplausibleTranslation,
    /// The noise given is far below what the residuals show.
    NoiseBelowData,
    /// The robot noise given is far below what the residuals show of it.
    RobotNoiseBelowData,
}

impl WarningKind {
    /// A stable name for reports.
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::NearParallelAxes => "near-parallel-axes",
            WarningKind::SmallRotationsLeftOut => "small-rotations-left-out",
            WarningKind::AngleMismatch => "angle-mismatch",
            WarningKind::AxialMismatch => "axial-mismatch",
            WarningKind::SetupMismatch => "setup-mismatch",
            WarningKind::FewInliers => "few-inliers",
            WarningKind::ImplausibleTranslation => "implausible-translation",
            WarningKind::NoiseBelowData => "noise-below-data",
            WarningKind::RobotNoiseBelowData => "robot-noise-below-data",
        }
    }
}

/// Something the user should know about the answer, with the figures that show it (radians, metres,
/// 0-based stations); reports phrase it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// The largest angle between two motion axes is below
    /// [`NEAR_PARALLEL_AXES_DEG`](crate::uniqueness::NEAR_PARALLEL_AXES_DEG): the rotation about them and the translation along
    /// them are poorly determined.
    NearParallelAxes {
        /// That angle, radians.
        largest_axis_angle: f64,
    },
    /// More than a tenth of the motions rotate less than the minimum and were left out.
    SmallRotationsLeftOut {
        /// Motions left out.
        left_out: usize,
        /// Motions formed.
        formed: usize,
        /// The minimum rotation, radians.
        min_angle: f64,
    },
    /// Robot and sensor rotate by different angles (Lemma 4): poses paired wrongly, or inverted.
    AngleMismatch {
        /// RMS of θ_A − θ_B over the motions, radians.
        rms: f64,
        /// The largest |θ_A − θ_B|, radians.
        worst: f64,
        /// The motion with it: (from, to) stations.
        stations: (usize, usize),
    },
    /// Robot and sensor translate by different amounts along the rotation axes (eq. 3.9): units
    /// mixed, or poses paired wrongly.
    AxialMismatch {
        /// RMS of the mismatch over the motions, metres.
        rms: f64,
        /// The largest |mismatch|, metres.
        worst: f64,
        /// The motion with it: (from, to) stations.
        stations: (usize, usize),
    },
    /// The stations agree poorly with the setup asked for and far better with the other.
    SetupMismatch {
        /// The setup asked for.
        asked: Setup,
        /// Its residuals.
        asked_residuals: RmsResiduals,
        /// The other setup, solved with the same method.
        fits: Setup,
        /// Its residuals.
        fits_residuals: RmsResiduals,
    },
    /// X places the sensor implausibly far for the setup: units, usually.
    ImplausibleTranslation(Implausible),
    /// The answer rests on fewer than half of the stations (`ml`): the largest consistent set, but
    /// one a second consistent set of bad stations could outvote.
    FewInliers {
        /// Stations consistent with the answer.
        inliers: usize,
        /// Stations given.
        stations: usize,
    },
    /// The sensor noise given is far below what the inliers' residuals show (`ml`): the reported
    /// uncertainty, which uses the noise given, is too small. Outliers were judged under the noise
    /// shown.
    NoiseBelowData {
        /// The noise given, radians and metres (`None`: not given, estimated).
        given: (Option<f64>, Option<f64>),
        /// The noise the residuals show, radians and metres.
        shown: (f64, f64),
    },
    /// The robot noise given (rotation, translation; 0 for a level not given) is below
    /// [`NOISE_BELOW_DATA_FRACTION`] of what the residuals show of it: the robot's poses were
    /// weighed as better than they are, and the uncertainty is too small.
    RobotNoiseBelowData {
        /// The robot noise given, radians and metres.
        given: (f64, f64),
        /// The robot noise the residuals show, radians and metres.
        shown: (f64, f64),
    },
}

impl Warning {
    /// What the warning is about.
    pub fn kind(&self) -> WarningKind {
        match self {
            Warning::NearParallelAxes { .. } => WarningKind::NearParallelAxes,
            Warning::SmallRotationsLeftOut { .. } => WarningKind::SmallRotationsLeftOut,
            Warning::AngleMismatch { .. } => WarningKind::AngleMismatch,
            Warning::AxialMismatch { .. } => WarningKind::AxialMismatch,
            Warning::SetupMismatch { .. } => WarningKind::SetupMismatch,
            Warning::FewInliers { .. } => WarningKind::FewInliers,
            Warning::ImplausibleTranslation(_) => WarningKind::ImplausibleTranslation,
            Warning::NoiseBelowData { .. } => WarningKind::NoiseBelowData,
            Warning::RobotNoiseBelowData { .. } => WarningKind::RobotNoiseBelowData,
        }
    }
}

/// The warnings about an answer rather than about the motions: X implausibly far, and what its
/// refinement shows.
pub(super) fn answer_warnings(
    setup: Setup,
    stations: &[Station],
    x: &Transform,
    refinement: Option<&Refinement>,
    given: &NoiseSpec,
) -> Vec<Warning> {
    let mut out: Vec<Warning> = implausible(setup, x, stations)
        .map(Warning::ImplausibleTranslation)
        .into_iter()
        .collect();
    out.extend(refinement_warnings(refinement, stations.len(), given));
    out
}

impl WarningKind {
    /// Whether the warning judges one answer (and is computed again for another), rather than the
    /// stations and their motions.
    pub(super) fn is_about_the_answer(self) -> bool {
        matches!(
            self,
            WarningKind::ImplausibleTranslation
                | WarningKind::FewInliers
                | WarningKind::NoiseBelowData
                | WarningKind::RobotNoiseBelowData
        )
    }
}

/// What the `ml` refinement shows that the user should know: an answer on a minority of the
/// stations, or noise given far below the data's.
fn refinement_warnings(r: Option<&Refinement>, stations: usize, given: &NoiseSpec) -> Vec<Warning> {
    let Some(r) = r else {
        return vec![];
    };
    let mut out = vec![];
    let inliers = stations - r.outliers.len().min(stations);
    if 2 * inliers < stations {
        out.push(Warning::FewInliers { inliers, stations });
    }
    let below = |g: Option<f64>, shown: f64| g.is_some_and(|g| g < NOISE_BELOW_DATA_FRACTION * shown);
    if below(given.sensor_rot, r.noise_shown.sensor_rot) || below(given.sensor_trans, r.noise_shown.sensor_trans) {
        out.push(Warning::NoiseBelowData {
            given: (given.sensor_rot, given.sensor_trans),
            shown: (r.noise_shown.sensor_rot, r.noise_shown.sensor_trans),
        });
    }
    if r.robot_noise == RobotNoise::Given {
        let g = (r.noise.robot_rot, r.noise.robot_trans);
        let shown = (r.noise_shown.robot_rot, r.noise_shown.robot_trans);
        let low = |g: f64, shown: f64| g < NOISE_BELOW_DATA_FRACTION * shown;
        if low(g.0, shown.0) || low(g.1, shown.1) {
            out.push(Warning::RobotNoiseBelowData { given: g, shown });
        }
    }
    out
}

pub(super) fn warnings(
    u: &Uniqueness,
    left_out: usize,
    formed: usize,
    checks: &[MotionCheck],
    options: &SolveOptions,
) -> Vec<Warning> {
    let mut out = Vec::new();
    if u.is_near_parallel() {
        out.push(Warning::NearParallelAxes {
            largest_axis_angle: u.largest_axis_angle,
        });
    }
    // A few tiny motions among many are routine and stay in the counts; a large share is worth a word.
    if left_out * 10 > formed {
        out.push(Warning::SmallRotationsLeftOut {
            left_out,
            formed,
            min_angle: options.min_motion_angle,
        });
    }
    let worst = |key: fn(&MotionCheck) -> f64| {
        checks
            .iter()
            .max_by(|a, b| key(a).abs().total_cmp(&key(b).abs()))
            .copied()
    };
    let angle_rms = rms(checks.iter().map(|c| c.solvability.angle_mismatch));
    if angle_rms.to_degrees() > ANGLE_MISMATCH_WARN_DEG
        && let Some(w) = worst(|c| c.solvability.angle_mismatch)
    {
        out.push(Warning::AngleMismatch {
            rms: angle_rms,
            worst: w.solvability.angle_mismatch.abs(),
            stations: (w.from, w.to),
        });
    }
    let axial_rms = rms(checks.iter().map(|c| c.solvability.axial_mismatch));
    if axial_rms > AXIAL_MISMATCH_WARN_M
        && let Some(w) = worst(|c| c.solvability.axial_mismatch)
    {
        out.push(Warning::AxialMismatch {
            rms: axial_rms,
            worst: w.solvability.axial_mismatch.abs(),
            stations: (w.from, w.to),
        });
    }
    out
}
