//! The whole calibration: stations → motions → solvability and uniqueness → solver → estimate →
//! residuals. This is the entry point for callers that have stations in hand.
//!
//! One rule says how many motions a method gets ([`SolveOptions::motion_budget`]), and it holds for
//! [`calibrate`], for every row of [`calibrate_all`] and for the diagnosis: each row of
//! `calibrate_all` is computed exactly as `calibrate` computes that method alone. Preparations (the
//! motions, their checks, the uniqueness test) are shared between methods that get the same budget.

use crate::error::{HandEyeError, LargeUncertainty, Undetermined, Weakest};
use crate::lm::LmOptions;
use crate::methods::Method;
use crate::motion;
pub use crate::motion::MAX_ALL_PAIRS;
use crate::one_equation::{GeneralSolution, Solvability, align_half_turns};
use crate::refine::{NOISE_BELOW_DATA_FRACTION, NoiseSpec, Refinement};
use crate::rotation::rotation_defect;
use crate::solver::{MethodNote, Problem, SolverError};
use crate::station::{MAX_TRANSLATION_M, PoseSide, Setup, Station};
use crate::transform::Transform;
use crate::uniqueness::{self, PARALLEL_AXES_DEG, Uniqueness};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use std::sync::Arc;

/// Fewest stations that can give two motions.
pub const MIN_STATIONS: usize = 3;

/// Default for [`SolveOptions::min_motion_angle`]: 1°. An axis estimated from a rotation of θ is off by
/// about σ/θ for pose noise σ, so motions below a degree carry more noise than axis.
pub const DEFAULT_MIN_MOTION_ANGLE_DEG: f64 = 1.0;

/// RMS Lemma-4 angle mismatch (degrees) above which the pairing of poses is questioned.
pub const ANGLE_MISMATCH_WARN_DEG: f64 = 1.0;

/// RMS axial translation mismatch (metres) above which the units are questioned.
pub const AXIAL_MISMATCH_WARN_M: f64 = 0.01;

/// Motions formed for the `ml` method at most: its answer comes from the stations themselves, and
/// motions only start it and feed the diagnostics.
pub const ML_MAX_MOTIONS: usize = 2000;

/// Choices that change how a calibration is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// The solver.
    pub method: Method,
    /// Motions whose robot or sensor rotation is smaller than this (radians) are left out: their axis
    /// is undefined (Theorem 1 needs R_A ≠ I) or dominated by noise.
    pub min_motion_angle: f64,
    /// At most about this many motions are formed: every pair of stations up to it, a spread subset
    /// beyond ([`SolveOptions::motion_budget`] says how many each method gets).
    pub max_motions: usize,
    /// Noise levels, where known (the `ml` method estimates the sensor's otherwise).
    pub noise: NoiseSpec,
    /// When the `ml` method's Levenberg–Marquardt stops.
    pub lm: LmOptions,
}

impl SolveOptions {
    /// The motions formed for `method`, the one rule every entry point follows: methods that solve
    /// from the motions get [`SolveOptions::max_motions`]; `ml`, which solves from the absolute poses
    /// and needs motions only for its start and the diagnostics, at most [`ML_MAX_MOTIONS`].
    pub fn motion_budget(&self, method: Method) -> usize {
        match method {
            Method::Ml => self.max_motions.min(ML_MAX_MOTIONS),
            _ => self.max_motions,
        }
    }

    /// The options of a side-by-side comparison of every method next to the default one (the
    /// report's page): every method held to the default method's motion budget, so that the page
    /// costs what the default answer costs.
    pub fn side_by_side() -> SolveOptions {
        SolveOptions {
            max_motions: ML_MAX_MOTIONS,
            ..SolveOptions::default()
        }
    }
}

/// The default method's row of a [`calibrate_all`] result, wherever it stands in it.
pub fn default_row(rows: &[MethodResult]) -> Option<&Result<Calibration, HandEyeError>> {
    let default = SolveOptions::default().method;
    rows.iter().find(|(m, _)| *m == default).map(|(_, r)| r)
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            method: Method::Ml,
            min_motion_angle: DEFAULT_MIN_MOTION_ANGLE_DEG.to_radians(),
            max_motions: MAX_ALL_PAIRS,
            noise: NoiseSpec::default(),
            lm: LmOptions::default(),
        }
    }
}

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

/// How well one station agrees with the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationResidual {
    /// 0-based station index.
    pub station: usize,
    /// Angle between this station's `T6ᵢ X OBJᵢ` and the estimated constant transform, radians.
    pub rotation: f64,
    /// Distance between them, metres.
    pub translation: f64,
}

/// Residuals of all stations.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// One per station, in the order given.
    pub stations: Vec<StationResidual>,
    /// RMS of the rotation residuals, radians.
    pub rms_rotation: f64,
    /// RMS of the translation residuals, metres.
    pub rms_translation: f64,
}

impl Residuals {
    /// The two RMS figures.
    pub fn rms(&self) -> RmsResiduals {
        RmsResiduals {
            rotation: self.rms_rotation,
            translation: self.rms_translation,
        }
    }
}

/// RMS residuals over the stations: how well they agree with one constant transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmsResiduals {
    /// Rotation, radians.
    pub rotation: f64,
    /// Translation, metres.
    pub translation: f64,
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
        }
    }
}

/// Something the user should know about the answer, with the figures that show it (radians, metres,
/// 0-based stations); reports phrase it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// The largest angle between two motion axes is below
    /// [`uniqueness::NEAR_PARALLEL_AXES_DEG`]: the rotation about them and the translation along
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
}

/// The largest 1σ of X's rotation (about its least-determined axis) and translation (along its
/// least-determined direction) an answer may have to be used: beyond them the data do not
/// determine X, whatever a method prints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaLimits {
    /// Rotation 1σ, radians.
    pub rotation: f64,
    /// Translation 1σ, metres.
    pub translation: f64,
}

impl Default for SigmaLimits {
    /// 2° and 25 mm: far above what any usable recording shows (tenths of a degree, a millimetre
    /// or two), far below what one that cannot determine X shows (tens of degrees, metres).
    fn default() -> Self {
        Self {
            rotation: 2f64.to_radians(),
            translation: 0.025,
        }
    }
}

impl Calibration {
    /// Why this answer is not to be used, when its uncertainty exceeds `limits` along some
    /// direction (`ml`, whose covariance it reads; other methods have none and are not judged).
    pub fn undetermined(&self, limits: &SigmaLimits) -> Option<Undetermined> {
        let u = self.refinement.as_ref()?.uncertainty?;
        let worst = |block: usize| {
            let m: Matrix3<f64> = u.covariance.fixed_view::<3, 3>(block, block).into();
            let eig = SymmetricEigen::try_new(m, f64::EPSILON, crate::rotation::MAX_SWEEPS)?;
            let k = eig.eigenvalues.imax();
            let axis = eig.eigenvectors.column(k).into_owned();
            // A direction has no sign; the larger component is made positive, for a stable print.
            let sign = if axis[axis.iamax()] < 0.0 { -1.0 } else { 1.0 };
            Some(((axis * sign).into(), eig.eigenvalues[k].max(0.0).sqrt()))
        };
        let (rot_axis, rot_sigma): ([f64; 3], f64) = worst(0)?;
        let (trans_axis, trans_sigma): ([f64; 3], f64) = worst(3)?;
        let rotation = (rot_sigma > limits.rotation).then_some(Weakest {
            axis: rot_axis,
            sigma: rot_sigma,
            limit: limits.rotation,
        });
        let translation = (trans_sigma > limits.translation).then_some(Weakest {
            axis: trans_axis,
            sigma: trans_sigma,
            limit: limits.translation,
        });
        if rotation.is_none() && translation.is_none() {
            return None;
        }
        let scatter = self
            .motion_checks
            .iter()
            .fold(Matrix3::zeros(), |s, m| s + m.axis_a * m.axis_a.transpose());
        let next: Vector3<f64> = SymmetricEigen::try_new(scatter, f64::EPSILON, crate::rotation::MAX_SWEEPS)
            .map_or(Vector3::z(), |eig| {
                eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned()
            });
        Some(Undetermined::LargeUncertainty(Box::new(LargeUncertainty {
            rotation,
            translation,
            near_parallel: self
                .uniqueness
                .is_near_parallel()
                .then_some(self.uniqueness.largest_axis_angle),
            fits_other_setup: self.warnings.iter().find_map(|w| match w {
                Warning::SetupMismatch { fits, .. } => Some(*fits),
                _ => None,
            }),
            next_axis: next.into(),
            frame: self.setup.motion_frame(),
        })))
    }
}

/// X's translation beyond what a hand-eye set-up has, with what the recording shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Implausible {
    /// X's translation length, metres.
    pub metres: f64,
    /// The plausible limit for the setup, metres.
    pub limit: f64,
    /// How far apart the robot's flange positions are at most, metres.
    pub robot_span: f64,
}

/// The farthest a sensor mounted on the gripper is from the flange (eye-in-hand), metres.
pub const MAX_PLAUSIBLE_MOUNTING_M: f64 = 1.0;
/// The farthest a fixed sensor is from the robot base (eye-to-hand), metres.
pub const MAX_PLAUSIBLE_SENSOR_DISTANCE_M: f64 = 10.0;

/// X's translation when it is implausible for the setup (mixed or wrong units, usually both sides
/// in millimetres): a mounting beyond a metre from the flange, a fixed sensor beyond ten metres
/// from the base.
pub fn implausible(setup: Setup, x: &Transform, stations: &[Station]) -> Option<Implausible> {
    let limit = match setup {
        Setup::EyeInHand => MAX_PLAUSIBLE_MOUNTING_M,
        Setup::EyeToHand => MAX_PLAUSIBLE_SENSOR_DISTANCE_M,
    };
    let metres = x.translation.norm();
    (metres > limit).then(|| {
        let positions: Vec<Vector3<f64>> = stations.iter().map(|s| s.base_T_gripper.translation).collect();
        let robot_span = positions
            .iter()
            .flat_map(|a| positions.iter().map(move |b| (a - b).norm()))
            .take(1_000_000)
            .fold(0.0, f64::max);
        Implausible {
            metres,
            limit,
            robot_span,
        }
    })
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
        }
    }
}

/// The result of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The setup it was solved for.
    pub setup: Setup,
    /// The solver used.
    pub method: Method,
    /// X: `gripper_T_sensor` (eye-in-hand) or `base_T_sensor` (eye-to-hand).
    pub transform: Transform,
    /// The other constant: `base_T_target` (eye-in-hand) or `gripper_T_target` (eye-to-hand).
    pub target: Transform,
    /// Stations given.
    pub stations: usize,
    /// Motions that went into the solution.
    pub motions_used: usize,
    /// Motions left out because they rotate less than [`SolveOptions::min_motion_angle`].
    pub motions_left_out: usize,
    /// Whether every pair of stations was formed into a motion.
    pub all_pairs: bool,
    /// Theorem 4's measure over the motions used.
    pub uniqueness: Uniqueness,
    /// Solvability of every motion used (shared by the calibrations of one preparation: half a
    /// million motions are not copied for every method).
    pub motion_checks: Arc<[MotionCheck]>,
    /// Per-station consistency of the constant transform.
    pub residuals: Residuals,
    /// What the user should know.
    pub warnings: Vec<Warning>,
    /// What the method did of its own that the user should know.
    pub method_notes: Vec<MethodNote>,
    /// Noise, uncertainty and outliers (the `ml` method).
    pub refinement: Option<Refinement>,
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// The constant transform implied by X at each station: `T6ᵢ · X · OBJᵢ`.
pub(crate) fn implied_targets(stations: &[Station], setup: Setup, x: &Transform) -> Vec<Transform> {
    stations
        .iter()
        .map(|s| setup.robot_pose(s) * *x * s.sensor_T_target)
        .collect()
}

/// Per-station residuals of X against the constant transform `target`: how far each station's
/// `T6ᵢ · X · OBJᵢ` is from it.
pub fn residuals(stations: &[Station], setup: Setup, x: &Transform, target: &Transform) -> Residuals {
    let per: Vec<StationResidual> = implied_targets(stations, setup, x)
        .iter()
        .enumerate()
        .map(|(i, c)| StationResidual {
            station: i,
            rotation: c.rotation_distance(target),
            translation: c.translation_distance(target),
        })
        .collect();
    Residuals {
        rms_rotation: rms(per.iter().map(|r| r.rotation)),
        rms_translation: rms(per.iter().map(|r| r.translation)),
        stations: per,
    }
}

/// Calibrates: finds X and the second constant transform from the stations, with `options.method`.
///
/// Refuses (with the reason) when the poses are invalid, there are fewer than [`MIN_STATIONS`]
/// stations, no motion rotates, or all motion axes are parallel (Theorem 4) — the same for every
/// method.
pub fn calibrate(stations: &[Station], setup: Setup, options: &SolveOptions) -> Result<Calibration, HandEyeError> {
    Preparations::new(stations, options).calibrate(setup, options.method)
}

/// One method's row of [`calibrate_all`]: its calibration, or why it failed.
pub type MethodResult = (Method, Result<Calibration, HandEyeError>);

/// Calibrates with every method in [`Method::ALL`], each exactly as [`calibrate`] would (same
/// motions, same answer), sharing the preparations methods have in common. A method that fails on its
/// own (its system singular where the shared test passed) gives its error in its place; when every
/// method is refused for the same reason (the data themselves), that reason is the error.
pub fn calibrate_all(
    stations: &[Station],
    setup: Setup,
    options: &SolveOptions,
) -> Result<Vec<MethodResult>, HandEyeError> {
    let mut preparations = Preparations::new(stations, options);
    let rows: Vec<_> = Method::ALL
        .iter()
        .map(|&m| (m, preparations.calibrate(setup, m)))
        .collect();
    let refused =
        |r: &Result<Calibration, HandEyeError>| matches!(r, Err(e) if !matches!(e, HandEyeError::MethodFailed { .. }));
    match rows.first() {
        Some((_, Err(e))) if rows.iter().all(|(_, r)| refused(r)) => Err(e.clone()),
        _ => Ok(rows),
    }
}

/// Residuals above these (RMS; degrees, metres) make the other setup worth trying.
const SETUP_SUSPECT_DEG: f64 = 1.0;
const SETUP_SUSPECT_M: f64 = 0.01;

/// The other setup's residuals must be below this fraction of ours, in both rotation and translation,
/// for the setup to be questioned.
const SETUP_BETTER_FRACTION: f64 = 0.25;

/// The preparations of one set of stations, made once for each (setup, motion budget) asked of them.
pub(crate) struct Preparations<'a> {
    stations: &'a [Station],
    options: SolveOptions,
    made: Vec<(Setup, usize, Result<Prepared<'a>, HandEyeError>)>,
}

impl<'a> Preparations<'a> {
    pub(crate) fn new(stations: &'a [Station], options: &SolveOptions) -> Self {
        Self {
            stations,
            options: *options,
            made: vec![],
        }
    }

    /// The stations prepared for `setup` with `budget` motions.
    pub(crate) fn get(&mut self, setup: Setup, budget: usize) -> Result<&Prepared<'a>, HandEyeError> {
        let i = match self.made.iter().position(|(s, b, _)| (*s, *b) == (setup, budget)) {
            Some(i) => i,
            None => {
                let prepared = prepare(self.stations, setup, &self.options, budget);
                self.made.push((setup, budget, prepared));
                self.made.len() - 1
            }
        };
        self.made[i].2.as_ref().map_err(Clone::clone)
    }

    /// One method, as [`calibrate`] describes.
    pub(crate) fn calibrate(&mut self, setup: Setup, method: Method) -> Result<Calibration, HandEyeError> {
        let budget = self.options.motion_budget(method);
        let mut cal = solve_prepared(self.get(setup, budget)?, method)?;
        if let Some(w) = self.setup_warning(&cal, budget) {
            cal.warnings.push(w);
        }
        Ok(cal)
    }

    /// Mixing up eye-in-hand and eye-to-hand gives an answer with large residuals and no other sign:
    /// when the residuals are large, solve the other setup too (same method, same budget) and say so
    /// if it fits far better.
    fn setup_warning(&mut self, cal: &Calibration, budget: usize) -> Option<Warning> {
        let r = &cal.residuals;
        if r.rms_rotation.to_degrees() <= SETUP_SUSPECT_DEG && r.rms_translation <= SETUP_SUSPECT_M {
            return None;
        }
        let other = cal.setup.other();
        let alt = solve_prepared(self.get(other, budget).ok()?, cal.method)
            .ok()?
            .residuals;
        let far_better = alt.rms_rotation < SETUP_BETTER_FRACTION * r.rms_rotation
            && alt.rms_translation < SETUP_BETTER_FRACTION * r.rms_translation;
        far_better.then_some(Warning::SetupMismatch {
            asked: cal.setup,
            asked_residuals: r.rms(),
            fits: other,
            fits_residuals: alt.rms(),
        })
    }
}

/// The shared part of every calibration: validated stations, the motions formed and kept, their
/// solvability, the half-turn alignment and the uniqueness test. Methods solve from this.
#[derive(Debug, Clone)]
pub(crate) struct Prepared<'a> {
    /// What the solvers see.
    pub(crate) problem: Problem<'a>,
    /// Motions formed from station pairs.
    pub(crate) motions_formed: usize,
    /// Whether every pair of stations was formed into a motion.
    pub(crate) all_pairs: bool,
    /// Theorem 4's measure over the motions kept.
    pub(crate) uniqueness: Uniqueness,
    /// Solvability of every motion kept.
    pub(crate) motion_checks: Arc<[MotionCheck]>,
    /// Warnings that hold whatever the method.
    pub(crate) warnings: Vec<Warning>,
}

/// Checks that every pose is finite and every rotation a rotation matrix; names the first bad station.
fn validate(stations: &[Station]) -> Result<(), HandEyeError> {
    for (station, s) in stations.iter().enumerate() {
        for (side, t) in [
            (PoseSide::Robot, &s.base_T_gripper),
            (PoseSide::Sensor, &s.sensor_T_target),
        ] {
            if t.rotation.iter().chain(t.translation.iter()).any(|x| !x.is_finite()) {
                return Err(HandEyeError::NonFinite { station, side });
            }
            let metres = t.translation.norm();
            // Finite, as just checked.
            if metres > MAX_TRANSLATION_M {
                return Err(HandEyeError::AbsurdTranslation { station, side, metres });
            }
            if let Some(defect) = rotation_defect(&t.rotation) {
                return Err(HandEyeError::InvalidRotation { station, side, defect });
            }
        }
    }
    Ok(())
}

/// Validates the stations, forms and selects at most about `budget` motions, and refuses data that
/// determine no X.
fn prepare<'a>(
    stations: &'a [Station],
    setup: Setup,
    options: &SolveOptions,
    budget: usize,
) -> Result<Prepared<'a>, HandEyeError> {
    validate(stations)?;
    if stations.len() < MIN_STATIONS {
        return Err(HandEyeError::TooFewStations {
            got: stations.len(),
            need: MIN_STATIONS,
        });
    }
    let pairs = motion::select_pairs(stations, budget);
    let all_pairs = pairs.len() == stations.len() * (stations.len() - 1) / 2;
    let mut used = Vec::with_capacity(pairs.len());
    let mut families = Vec::with_capacity(pairs.len());
    for m in motion::motions(stations, setup, &pairs) {
        let f = GeneralSolution::new(&m);
        if f.a.angle.min(f.b.angle) >= options.min_motion_angle {
            used.push((m.from, m.to));
            families.push(f);
        }
    }
    let left_out = pairs.len() - used.len();
    if families.is_empty() {
        return Err(Undetermined::NoRotation {
            excluded: left_out,
            min_angle: options.min_motion_angle,
        }
        .into());
    }
    let axes: Vec<_> = families.iter().map(|f| f.a.axis).collect();
    let uniq = uniqueness::assess(&axes).ok_or(HandEyeError::TooFewStations {
        got: stations.len(),
        need: MIN_STATIONS,
    })?;
    if uniq.is_parallel() {
        return Err(parallel_error(&uniq, setup));
    }
    let reference_rotation = align_half_turns(&mut families);
    let motion_checks: Vec<MotionCheck> = used
        .iter()
        .zip(&families)
        .map(|(&(from, to), f)| MotionCheck {
            from,
            to,
            angle_a: f.a.angle,
            axis_a: f.a.axis,
            angle_b: f.b.angle,
            solvability: f.solvability(),
        })
        .collect();
    let warnings = warnings(&uniq, left_out, pairs.len(), &motion_checks, options);
    let robot_poses = stations.iter().map(|s| setup.robot_pose(s)).collect();
    Ok(Prepared {
        problem: Problem {
            stations,
            setup,
            robot_poses,
            families,
            reference_rotation,
            noise: options.noise,
            lm: options.lm,
        },
        motions_formed: pairs.len(),
        all_pairs,
        uniqueness: uniq,
        motion_checks: motion_checks.into(),
        warnings,
    })
}

/// Solves prepared motions with one method and reports the estimate with its residuals.
pub(crate) fn solve_prepared(prepared: &Prepared, method: Method) -> Result<Calibration, HandEyeError> {
    let problem = &prepared.problem;
    let failed = |source| HandEyeError::MethodFailed { method, source };
    let solution = method.solver().solve(problem).map_err(failed)?;
    let x = solution.transform;
    if !x.rotation.iter().chain(x.translation.iter()).all(|v| v.is_finite()) {
        return Err(failed(SolverError::NonFinite));
    }
    let stations = problem.stations;
    let target = solution
        .target
        .or_else(|| Transform::mean(&implied_targets(stations, problem.setup, &x)))
        .unwrap_or_else(Transform::identity);
    // Inputs are refused beyond MAX_TRANSLATION_M; an answer far beyond that is the method's
    // numerics (found by fuzzing: Daniilidis put X at 1e155 m from three stations, and the
    // residuals overflowed to inf).
    if x.translation.norm().max(target.translation.norm()) > 10.0 * MAX_TRANSLATION_M {
        return Err(failed(SolverError::AbsurdTranslation));
    }
    let residuals = residuals(stations, problem.setup, &x, &target);
    Ok(Calibration {
        setup: problem.setup,
        method,
        transform: x,
        target,
        stations: stations.len(),
        motions_used: problem.families.len(),
        motions_left_out: prepared.motions_formed - problem.families.len(),
        all_pairs: prepared.all_pairs,
        uniqueness: prepared.uniqueness,
        motion_checks: prepared.motion_checks.clone(),
        residuals,
        warnings: [
            prepared.warnings.clone(),
            answer_warnings(
                problem.setup,
                stations,
                &x,
                solution.refinement.as_ref(),
                &problem.noise,
            ),
        ]
        .concat(),
        method_notes: solution.notes,
        refinement: solution.refinement,
    })
}

/// The warnings about an answer rather than about the motions: X implausibly far, and what its
/// refinement shows.
fn answer_warnings(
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
    fn is_about_the_answer(self) -> bool {
        matches!(
            self,
            WarningKind::ImplausibleTranslation | WarningKind::FewInliers | WarningKind::NoiseBelowData
        )
    }
}

impl Calibration {
    /// This calibration with another answer for the same `stations`: one refined past the pose level
    /// (the pixel-level fit), with its own `refinement`. The motions, their checks and the warnings
    /// about them stay; the residuals and the warnings about the answer (plausibility, inliers, noise
    /// below the data's, judged against the noise `given` to that refinement) are computed for the
    /// new answer, never kept from the one it replaces.
    pub fn refined(
        self,
        stations: &[Station],
        transform: Transform,
        target: Transform,
        refinement: Refinement,
        given: &NoiseSpec,
    ) -> Calibration {
        // In the order `calibrate` gives: the motions', the answer's, then the other setup's.
        let at = self
            .warnings
            .iter()
            .position(|w| w.kind().is_about_the_answer() || w.kind() == WarningKind::SetupMismatch)
            .unwrap_or(self.warnings.len());
        let mut warnings: Vec<Warning> = self
            .warnings
            .into_iter()
            .filter(|w| !w.kind().is_about_the_answer())
            .collect();
        let answer = answer_warnings(self.setup, stations, &transform, Some(&refinement), given);
        warnings.splice(at..at, answer);
        Calibration {
            residuals: residuals(stations, self.setup, &transform, &target),
            transform,
            target,
            warnings,
            refinement: Some(refinement),
            ..self
        }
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
    out
}

fn parallel_error(u: &Uniqueness, setup: Setup) -> HandEyeError {
    let a = u.principal_axis;
    Undetermined::ParallelAxes {
        largest_angle: u.largest_axis_angle,
        threshold: PARALLEL_AXES_DEG.to_radians(),
        axis: [a.x, a.y, a.z],
        frame: setup.motion_frame(),
    }
    .into()
}

fn warnings(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lm::FitStatus;
    use crate::refine::{NoiseModel, Uncertainty};
    use crate::simulate::{SimulationConfig, simulate};
    use nalgebra::Matrix6;

    fn noisy_run() -> crate::simulate::Simulation {
        simulate(&SimulationConfig {
            stations: 12,
            noise: NoiseModel {
                sensor_rot: 0.05f64.to_radians(),
                sensor_trans: 0.2e-3,
                ..NoiseModel::default()
            },
            seed: 11,
            ..Default::default()
        })
        .unwrap()
    }

    fn refinement(outliers: Vec<usize>, shown: f64) -> Refinement {
        let noise = NoiseModel {
            sensor_rot: shown,
            sensor_trans: shown,
            robot_rot: 0.0,
            robot_trans: 0.0,
        };
        Refinement {
            noise,
            noise_shown: noise,
            noise_estimated: false,
            uncertainty: Some(Uncertainty::from_covariance(Matrix6::identity() * 1e-8)),
            outliers,
            ransac: false,
            iterations: 7,
            status: FitStatus::StepLimit,
        }
    }

    #[test]
    fn a_refined_answer_gets_its_own_residuals_and_answer_warnings() {
        let sim = noisy_run();
        let cal = calibrate(&sim.stations, Setup::EyeInHand, &SolveOptions::default()).unwrap();
        assert!(cal.warnings.iter().all(|w| !w.kind().is_about_the_answer()));
        // An answer 10 m off, resting on 4 of 12 stations, whose data show 100× the noise given.
        let far = Transform::new(
            sim.transform.rotation,
            sim.transform.translation + Vector3::new(10.0, 0.0, 0.0),
        );
        let given = NoiseSpec {
            sensor_rot: Some(1e-4),
            sensor_trans: Some(1e-4),
            ..NoiseSpec::default()
        };
        let refined = cal.clone().refined(
            &sim.stations,
            far,
            sim.target,
            refinement((0..8).collect(), 1e-2),
            &given,
        );
        assert_eq!(refined.transform, far);
        assert_eq!(
            refined.residuals,
            residuals(&sim.stations, Setup::EyeInHand, &far, &sim.target)
        );
        assert!(refined.residuals.rms_translation > 1.0);
        let kinds: Vec<WarningKind> = refined.warnings.iter().map(|w| w.kind()).collect();
        assert_eq!(
            kinds,
            [
                WarningKind::ImplausibleTranslation,
                WarningKind::FewInliers,
                WarningKind::NoiseBelowData
            ]
        );
        let r = refined.refinement.as_ref().unwrap();
        assert_eq!((r.status, r.iterations), (FitStatus::StepLimit, 7));
        assert_eq!(r.outliers.len(), 8);
        // The motions and what was said of them are kept.
        assert_eq!(refined.motion_checks, cal.motion_checks);
        assert_eq!(refined.motions_used, cal.motions_used);

        // Refined back to a sound answer, the answer's warnings go.
        let sound = refined.refined(
            &sim.stations,
            cal.transform,
            cal.target,
            refinement(vec![], 1e-3),
            &NoiseSpec::default(),
        );
        assert!(sound.warnings.is_empty(), "{:?}", sound.warnings);
        assert_eq!(sound.residuals, cal.residuals);
    }

    #[test]
    fn the_motions_warnings_stay_in_front_of_the_answers() {
        let sim = noisy_run();
        // A 30° minimum leaves many motions out, which is a warning about the motions.
        let options = SolveOptions {
            min_motion_angle: 30f64.to_radians(),
            ..SolveOptions::default()
        };
        let cal = calibrate(&sim.stations, Setup::EyeInHand, &options).unwrap();
        assert!(
            cal.warnings
                .iter()
                .any(|w| w.kind() == WarningKind::SmallRotationsLeftOut)
        );
        let far = Transform::new(sim.transform.rotation, Vector3::new(0.0, 30.0, 0.0));
        let refined = cal.refined(
            &sim.stations,
            far,
            sim.target,
            refinement(vec![], 1e-3),
            &NoiseSpec::default(),
        );
        let kinds: Vec<WarningKind> = refined.warnings.iter().map(|w| w.kind()).collect();
        assert_eq!(
            kinds,
            [WarningKind::SmallRotationsLeftOut, WarningKind::ImplausibleTranslation]
        );
    }

    #[test]
    fn an_uncertainty_reads_its_sigmas_off_the_diagonal() {
        let c = Matrix6::from_diagonal(&nalgebra::Vector6::new(1.0, 4.0, 9.0, 16.0, 25.0, -1.0));
        let u = Uncertainty::from_covariance(c);
        assert_eq!(u.rotation_1sigma, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(u.translation_1sigma, Vector3::new(4.0, 5.0, 0.0));
    }
}
