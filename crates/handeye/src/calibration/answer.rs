//! The answer of a calibration, what refines it, and when it is too uncertain to use.

use super::options::SigmaLimits;
use super::residuals::{Residuals, residuals};
use super::warnings::{MotionCheck, Warning, WarningKind, answer_warnings};
use crate::error::{LargeUncertainty, Undetermined, Weakest};
use crate::freedom::Freedom;
use crate::methods::Method;
use crate::refine::{NoiseSpec, Refinement};
use crate::solver::MethodNote;
use crate::station::{Setup, Station};
use crate::transform::Transform;
use crate::uniqueness::Uniqueness;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use std::sync::Arc;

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
    /// Motions left out because they rotate less than [`SolveOptions::min_motion_angle`](super::SolveOptions::min_motion_angle).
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
    /// What the motions determine of X, and what was held at a known value.
    pub freedom: Freedom,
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
