//! The shared part of every calibration: the stations validated, the motions formed, checked and
//! selected, then one method solved on them.

use super::answer::Calibration;
use super::options::{MIN_STATIONS, SolveOptions};
use super::residuals::{RmsResiduals, implied_targets, residuals};
use super::warnings::{MotionCheck, Warning, answer_warnings, warnings};
use crate::error::{HandEyeError, Undetermined};
use crate::freedom::{self, Freedom, Gauge, MotionClass};
use crate::methods::Method;
use crate::motion;
use crate::one_equation::{GeneralSolution, align_half_turns};
use crate::refine::Held;
use crate::rotation::rotation_defect;
use crate::solver::{Problem, SolverError};
use crate::station::{MAX_TRANSLATION_M, PoseSide, Setup, Station};
use crate::transform::Transform;
use crate::uniqueness::{self, NEAR_PARALLEL_AXES_DEG, PARALLEL_AXES_DEG, Uniqueness};
use std::sync::Arc;

/// Residuals above these (RMS; degrees, metres) make the other setup worth trying.
const SETUP_SUSPECT_DEG: f64 = 1.0;
const SETUP_SUSPECT_M: f64 = 0.01;

/// The other setup's residuals must be below this fraction of ours, in both rotation and translation,
/// for the setup to be questioned.
const SETUP_BETTER_FRACTION: f64 = 0.25;

/// Whether residuals this large make the other setup worth trying.
pub(crate) fn setup_suspect(r: RmsResiduals) -> bool {
    r.rotation.to_degrees() > SETUP_SUSPECT_DEG || r.translation > SETUP_SUSPECT_M
}

/// Whether the other setup's residuals `alt` are far below ours, `asked`.
pub(crate) fn other_setup_fits(asked: RmsResiduals, alt: RmsResiduals) -> bool {
    alt.rotation < SETUP_BETTER_FRACTION * asked.rotation && alt.translation < SETUP_BETTER_FRACTION * asked.translation
}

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
        if !setup_suspect(r.rms()) {
            return None;
        }
        let other = cal.setup.other();
        let alt = solve_prepared(self.get(other, budget).ok()?, cal.method)
            .ok()?
            .residuals;
        other_setup_fits(r.rms(), alt.rms()).then_some(Warning::SetupMismatch {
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
    /// What the motions determine and what was held.
    pub(crate) freedom: Freedom,
}

/// Checks that every pose is finite, every translation within [`MAX_TRANSLATION_M`] and every
/// rotation a rotation matrix; names the first bad station. `calibrate` checks so before anything
/// else; a diagnosis of stations from elsewhere than the readers should too.
pub fn validate_stations(stations: &[Station]) -> Result<(), HandEyeError> {
    for (station, s) in stations.iter().enumerate() {
        for (side, t) in [
            (PoseSide::Robot, &s.base_T_gripper),
            (PoseSide::Sensor, &s.sensor_T_target),
        ] {
            if t.rotation.iter().chain(t.translation.iter()).any(|x| !x.is_finite()) {
                return Err(HandEyeError::NonFinite { station, side });
            }
            // Scaled first: the norm of 1e300 overflows to inf, which the message would print.
            let largest = t.translation.amax();
            let metres = if largest > 0.0 {
                largest * (t.translation / largest).norm()
            } else {
                0.0
            };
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
    validate_stations(stations)?;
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
    let robot_poses: Vec<Transform> = stations.iter().map(|s| setup.robot_pose(s)).collect();
    let (class, uniq) = if families.is_empty() {
        if !freedom::translations_span_a_plane(&robot_poses) {
            return Err(Undetermined::NoRotation {
                excluded: left_out,
                min_angle: options.min_motion_angle,
            }
            .into());
        }
        let none = Uniqueness {
            largest_axis_angle: 0.0,
            best_pair: (0, 0),
            det_ctc: 0.0,
            principal_axis: nalgebra::Vector3::z(),
        };
        (MotionClass::TranslationOnly, none)
    } else {
        let axes: Vec<_> = families.iter().map(|f| f.a.axis).collect();
        let uniq = uniqueness::assess(&axes).ok_or(HandEyeError::TooFewStations {
            got: stations.len(),
            need: MIN_STATIONS,
        })?;
        // Rotation vectors this far apart determine every direction (σ along the worst within about
        // 1/sin 5° of the others'); closer, the data decide.
        let class = match freedom::weighted_axis(&families) {
            Some((axis, spread)) if spread < NEAR_PARALLEL_AXES_DEG.to_radians() => {
                match freedom::classify_parallel(
                    &families,
                    &robot_poses,
                    stations,
                    setup,
                    axis,
                    uniq.largest_axis_angle,
                ) {
                    Some(class) => class,
                    // No parallel-axis start: the axes are not parallel enough for one, or they are
                    // and the translations leave the rotation about them free too.
                    None if uniq.is_parallel() => return Err(parallel_error(&uniq, setup)),
                    None => MotionClass::General,
                }
            }
            _ => MotionClass::General,
        };
        (class, uniq)
    };
    let (gauge, held, freedom) = held_for(class, setup, options, &robot_poses)?;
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
    let mut warnings = warnings(&uniq, left_out, pairs.len(), &motion_checks, options);
    if gauge.is_some() {
        // What near-parallel axes, or no turn at all, leave undetermined is held and said so, not
        // warned of.
        let no_turn = class == MotionClass::TranslationOnly;
        warnings.retain(|w| match w {
            Warning::NearParallelAxes { .. } => false,
            Warning::SmallRotationsLeftOut { .. } => !no_turn,
            _ => true,
        });
    }
    Ok(Prepared {
        problem: Problem {
            stations,
            setup,
            robot_poses,
            families,
            reference_rotation,
            noise: options.noise,
            lm: options.lm,
            held,
            gauge,
        },
        freedom,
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
    if problem.gauge.is_some() && method != Method::Ml {
        return Err(failed(SolverError::HeldDirections));
    }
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
        freedom: prepared.freedom.clone(),
    })
}

/// What is held for a run of `class`: nothing for a general one (a constraint given is kept as
/// unused); else the user's constraint, or the documented value when asked to answer anyway, or the
/// refusal that names what is free.
fn held_for(
    class: MotionClass,
    setup: Setup,
    options: &SolveOptions,
    robot_poses: &[Transform],
) -> Result<(Option<Gauge>, Held, Freedom), HandEyeError> {
    let gauge = match class {
        MotionClass::General => {
            let freedom = Freedom {
                unused: options.constraint,
                ..Freedom::default()
            };
            return Ok((None, Held::default(), freedom));
        }
        MotionClass::ParallelAxes(p) => {
            if options.constraint.is_none() && !options.allow_undetermined {
                return Err(Undetermined::FreeAlongAxis { axes: p, setup }.into());
            }
            let (k, k_target) = freedom::common_axes(
                match setup {
                    Setup::EyeInHand => p.axis_gripper.into(),
                    Setup::EyeToHand => p.axis_base.into(),
                },
                setup,
                robot_poses,
            );
            Gauge::parallel(k, k_target)
        }
        MotionClass::TranslationOnly => {
            if options.constraint.is_none() && !options.allow_undetermined {
                return Err(Undetermined::FreeTranslation {
                    min_angle: options.min_motion_angle,
                }
                .into());
            }
            Gauge::translation_only(robot_poses)
        }
    };
    let Some((held, report)) = gauge.held(setup, options.constraint.as_ref()) else {
        return Err(Undetermined::FreeTranslation {
            min_angle: options.min_motion_angle,
        }
        .into());
    };
    let freedom = Freedom {
        class,
        held: report,
        unused: None,
    };
    Ok((Some(gauge), held, freedom))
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
