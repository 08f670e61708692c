//! The whole calibration: stations → motions → solvability and uniqueness → solver → estimate →
//! residuals. This is the entry point for callers that have stations in hand.

use crate::error::HandEyeError;
use crate::maximum_likelihood::{NoiseSpec, Refinement};
use crate::motion::{self, MAX_ALL_PAIRS};
use crate::one_equation::{GeneralSolution, Solvability, align_half_turns};
use crate::solver::{Method, Problem};
use crate::station::{self, Setup, Station};
use crate::transform::Transform;
use crate::uniqueness::{self, PARALLEL_AXES_DEG, Uniqueness};

/// Fewest stations that can give two motions.
pub const MIN_STATIONS: usize = 3;

/// Default for [`SolveOptions::min_motion_angle`]: 1°. An axis estimated from a rotation of θ is off by
/// about σ/θ for pose noise σ, so motions below a degree carry more noise than axis.
pub const DEFAULT_MIN_MOTION_ANGLE_DEG: f64 = 1.0;

/// RMS Lemma-4 angle mismatch (degrees) above which the pairing of poses is questioned.
pub const ANGLE_MISMATCH_WARN_DEG: f64 = 1.0;

/// RMS axial translation mismatch (metres) above which the units are questioned.
pub const AXIAL_MISMATCH_WARN_M: f64 = 0.01;

/// Choices that change how a calibration is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// The solver.
    pub method: Method,
    /// Motions whose robot or sensor rotation is smaller than this (radians) are left out: their axis
    /// is undefined (Theorem 1 needs R_A ≠ I) or dominated by noise.
    pub min_motion_angle: f64,
    /// At most about this many motions are formed ([`crate::motion`]). The `ml` method needs motions
    /// only for its starting point and the diagnostics, and forms at most [`ML_MAX_MOTIONS`].
    pub max_motions: usize,
    /// Noise levels, where known (the `ml` method estimates the sensor's otherwise).
    pub noise: NoiseSpec,
}

/// Motions formed for the `ml` method: its answer comes from the stations themselves.
pub const ML_MAX_MOTIONS: usize = 2000;

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            method: Method::Ml,
            min_motion_angle: DEFAULT_MIN_MOTION_ANGLE_DEG.to_radians(),
            max_motions: MAX_ALL_PAIRS,
            noise: NoiseSpec::default(),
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

/// What a warning is about, for callers that act on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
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
        }
    }
}

/// Something the user should know about the answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// What it is about.
    pub kind: WarningKind,
    /// What to tell a person.
    pub message: String,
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
    /// Solvability of every motion used.
    pub motion_checks: Vec<MotionCheck>,
    /// Per-station consistency of the constant transform.
    pub residuals: Residuals,
    /// What the user should know.
    pub warnings: Vec<Warning>,
    /// What the method did of its own that the user should know.
    pub method_notes: Vec<String>,
    /// Noise, uncertainty and outliers (the `ml` method).
    pub refinement: Option<Refinement>,
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// The constant transform implied by X at each station: `T6ᵢ · X · OBJᵢ`.
pub fn implied_targets(stations: &[Station], setup: Setup, x: &Transform) -> Vec<Transform> {
    stations
        .iter()
        .map(|s| setup.robot_pose(s) * *x * s.sensor_T_target)
        .collect()
}

/// Per-station residuals of X against the constant transform `target`.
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
    // ml needs motions only for its start and the diagnostics; the other setup, when tried, too.
    let budget = if options.method == Method::Ml {
        options.max_motions.min(ML_MAX_MOTIONS)
    } else {
        options.max_motions
    };
    let options = SolveOptions {
        max_motions: budget,
        ..*options
    };
    let prepared = prepare(stations, setup, &options)?;
    let mut cal = solve_prepared(&prepared, options.method)?;
    if let Some(w) = setup_warning(stations, &cal, &options) {
        cal.warnings.push(w);
    }
    Ok(cal)
}

/// Calibrates with every method in [`Method::ALL`] on the same prepared motions. A method that fails on
/// its own (its system singular where the shared test passed) gives its error in its place.
pub fn calibrate_all(
    stations: &[Station],
    setup: Setup,
    options: &SolveOptions,
) -> Result<Vec<Result<Calibration, HandEyeError>>, HandEyeError> {
    let prepared = prepare(stations, setup, options)?;
    let mut all: Vec<_> = Method::ALL.iter().map(|&m| solve_prepared(&prepared, m)).collect();
    let setup_note = all
        .iter()
        .flatten()
        .next()
        .and_then(|c| setup_warning(stations, c, options));
    if let Some(w) = setup_note {
        for c in all.iter_mut().flatten() {
            c.warnings.push(w.clone());
        }
    }
    Ok(all)
}

/// Residuals above these (RMS; degrees, metres) make the other setup worth trying.
const SETUP_SUSPECT_DEG: f64 = 1.0;
const SETUP_SUSPECT_M: f64 = 0.01;

/// The other setup's residuals must be below this fraction of ours, in both rotation and translation,
/// for the setup to be questioned.
const SETUP_BETTER_FRACTION: f64 = 0.25;

/// Mixing up eye-in-hand and eye-to-hand gives an answer with large residuals and no other sign: when
/// the residuals are large, solve the other setup too (same method) and say so if it fits far better.
fn setup_warning(stations: &[Station], cal: &Calibration, options: &SolveOptions) -> Option<Warning> {
    let r = &cal.residuals;
    if r.rms_rotation.to_degrees() <= SETUP_SUSPECT_DEG && r.rms_translation <= SETUP_SUSPECT_M {
        return None;
    }
    let other = match cal.setup {
        Setup::EyeInHand => Setup::EyeToHand,
        Setup::EyeToHand => Setup::EyeInHand,
    };
    let alt = solve_prepared(&prepare(stations, other, options).ok()?, cal.method)
        .ok()?
        .residuals;
    let far_better = alt.rms_rotation < SETUP_BETTER_FRACTION * r.rms_rotation
        && alt.rms_translation < SETUP_BETTER_FRACTION * r.rms_translation;
    far_better.then(|| Warning {
        kind: WarningKind::SetupMismatch,
        message: format!(
            "the stations agree poorly with the {} setup ({:.2}° / {:.1} mm RMS residuals) but well with the {} \
             setup ({:.2}° / {:.1} mm): is the sensor {}? If so, solve with setup {}",
            cal.setup,
            r.rms_rotation.to_degrees(),
            r.rms_translation * 1e3,
            other,
            alt.rms_rotation.to_degrees(),
            alt.rms_translation * 1e3,
            match other {
                Setup::EyeToHand => "fixed, with the target on the gripper",
                Setup::EyeInHand => "on the gripper, with the target fixed",
            },
            other
        ),
    })
}

/// The shared part of every calibration: validated stations, the motions formed and kept, their
/// solvability, the half-turn alignment and the uniqueness test. Methods solve from this.
#[derive(Debug, Clone)]
pub struct Prepared<'a> {
    /// What the solvers see.
    pub problem: Problem<'a>,
    /// Motions formed from station pairs.
    pub motions_formed: usize,
    /// Whether every pair of stations was formed into a motion.
    pub all_pairs: bool,
    /// Theorem 4's measure over the motions kept.
    pub uniqueness: Uniqueness,
    /// Solvability of every motion kept.
    pub motion_checks: Vec<MotionCheck>,
    /// Warnings that hold whatever the method.
    pub warnings: Vec<Warning>,
}

/// Validates the stations, forms and selects motions, and refuses data that determine no X.
pub fn prepare<'a>(
    stations: &'a [Station],
    setup: Setup,
    options: &SolveOptions,
) -> Result<Prepared<'a>, HandEyeError> {
    station::validate(stations)?;
    if stations.len() < MIN_STATIONS {
        return Err(HandEyeError::TooFewStations {
            got: stations.len(),
            need: MIN_STATIONS,
        });
    }
    let pairs = motion::select_pairs(stations, options.max_motions);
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
        return Err(HandEyeError::NoRotation {
            excluded: left_out,
            min_angle_deg: options.min_motion_angle.to_degrees(),
        });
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
        },
        motions_formed: pairs.len(),
        all_pairs,
        uniqueness: uniq,
        motion_checks,
        warnings,
    })
}

/// Solves prepared motions with one method and reports the estimate with its residuals.
pub fn solve_prepared(prepared: &Prepared, method: Method) -> Result<Calibration, HandEyeError> {
    let problem = &prepared.problem;
    let solution = method
        .solver()
        .solve(problem)
        .map_err(|reason| HandEyeError::MethodFailed {
            method: method.name().to_string(),
            reason,
        })?;
    let x = solution.transform;
    if !x.rotation.iter().chain(x.translation.iter()).all(|v| v.is_finite()) {
        return Err(HandEyeError::MethodFailed {
            method: method.name().to_string(),
            reason: "non-finite result".into(),
        });
    }
    let stations = problem.stations;
    let target = solution
        .target
        .or_else(|| Transform::mean(&implied_targets(stations, problem.setup, &x)))
        .unwrap_or_else(Transform::identity);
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
        warnings: prepared.warnings.clone(),
        method_notes: solution.notes,
        refinement: solution.refinement,
    })
}

fn parallel_error(u: &Uniqueness, setup: Setup) -> HandEyeError {
    let a = u.principal_axis;
    HandEyeError::ParallelAxes {
        largest_angle_deg: u.largest_axis_angle.to_degrees(),
        threshold_deg: PARALLEL_AXES_DEG,
        axis: [a.x, a.y, a.z],
        frame: setup.motion_frame(),
    }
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
        out.push(Warning {
            kind: WarningKind::NearParallelAxes,
            message: format!(
                "the motion rotation axes are nearly parallel (largest angle between them {:.2}°, below {}°): \
                 the rotation about that axis and the translation along it are poorly determined; add \
                 stations that rotate the wrist about a perpendicular axis",
                u.largest_axis_angle.to_degrees(),
                uniqueness::NEAR_PARALLEL_AXES_DEG
            ),
        });
    }
    // A few tiny motions among many are routine and stay in the counts; a large share is worth a word.
    if left_out * 10 > formed {
        out.push(Warning {
            kind: WarningKind::SmallRotationsLeftOut,
            message: format!(
                "{left_out} of {formed} motions rotate less than {:.2}° and were left out (their rotation axis is \
                 undefined or dominated by noise)",
                options.min_motion_angle.to_degrees()
            ),
        });
    }
    let worst = |key: fn(&MotionCheck) -> f64| {
        checks
            .iter()
            .max_by(|a, b| key(a).abs().total_cmp(&key(b).abs()))
            .copied()
    };
    let angle_rms = rms(checks.iter().map(|c| c.solvability.angle_mismatch)).to_degrees();
    if angle_rms > ANGLE_MISMATCH_WARN_DEG
        && let Some(w) = worst(|c| c.solvability.angle_mismatch)
    {
        out.push(Warning {
            kind: WarningKind::AngleMismatch,
            message: format!(
                "robot and sensor rotate by different angles: {angle_rms:.2}° RMS over the motions, up to {:.2}° \
                 between stations {} and {} (they must be equal, Lemma 4): check that each robot pose is paired \
                 with the sensor pose taken at the same moment, and that neither pose is inverted",
                w.solvability.angle_mismatch.abs().to_degrees(),
                w.from + 1,
                w.to + 1
            ),
        });
    }
    let axial_rms = rms(checks.iter().map(|c| c.solvability.axial_mismatch));
    if axial_rms > AXIAL_MISMATCH_WARN_M
        && let Some(w) = worst(|c| c.solvability.axial_mismatch)
    {
        out.push(Warning {
            kind: WarningKind::AxialMismatch,
            message: format!(
                "robot and sensor translate by different amounts along the rotation axes: {:.1} mm RMS, up to \
                 {:.1} mm between stations {} and {} (they must be equal, eq. 3.9): check that both are in \
                 metres, and the pairing of the poses",
                axial_rms * 1e3,
                w.solvability.axial_mismatch.abs() * 1e3,
                w.from + 1,
                w.to + 1
            ),
        });
    }
    out
}
