//! The whole calibration: stations → motions → solvability and uniqueness → solver → estimate →
//! residuals. This is the entry point for callers that have stations in hand.
//!
//! One rule says how many motions a method gets ([`SolveOptions::motion_budget`]), and it holds for
//! [`calibrate`], for every row of [`calibrate_all`] and for the diagnosis: each row of
//! `calibrate_all` is computed exactly as `calibrate` computes that method alone. Preparations (the
//! motions, their checks, the uniqueness test) are shared between methods that get the same budget.

mod answer;
mod options;
mod plausibility;
mod prepare;
pub(crate) mod residuals;
mod warnings;

pub use crate::motion::MAX_ALL_PAIRS;
pub use answer::Calibration;
pub use options::{DEFAULT_MIN_MOTION_ANGLE_DEG, MIN_STATIONS, ML_MAX_MOTIONS, SigmaLimits, SolveOptions};
pub use plausibility::{Implausible, MAX_PLAUSIBLE_MOUNTING_M, MAX_PLAUSIBLE_SENSOR_DISTANCE_M, implausible};
pub use prepare::validate_stations;
pub(crate) use prepare::{Preparations, other_setup_fits, setup_suspect, solve_prepared};
pub use residuals::{Residuals, RmsResiduals, StationResidual, residuals};
pub use warnings::{ANGLE_MISMATCH_WARN_DEG, AXIAL_MISMATCH_WARN_M, MotionCheck, Warning, WarningKind};

use crate::error::HandEyeError;
use crate::methods::Method;
use crate::station::{Setup, Station};

/// The default method's row of a [`calibrate_all`] result, wherever it stands in it.
pub fn default_row(rows: &[MethodResult]) -> Option<&Result<Calibration, HandEyeError>> {
    let default = SolveOptions::default().method;
    rows.iter().find(|(m, _)| *m == default).map(|(_, r)| r)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lm::FitStatus;
    use crate::refine::{NoiseModel, NoiseSpec, Refinement, Uncertainty};
    use crate::simulate::{SimulationConfig, simulate};
    use crate::transform::Transform;
    use nalgebra::Matrix6;
    use nalgebra::Vector3;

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
            robot_noise: crate::refine::RobotNoise::Given,
            robot_share: crate::refine::RobotShare::default(),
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
