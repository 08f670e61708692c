//! Park & Martin, "Robot Sensor Calibration: Solving AX = XB on the Euclidean Group", IEEE Trans.
//! Robotics and Automation 10(5), 1994. Method name `park`.
//!
//! Rotation: with `αᵢ = log R_Aᵢ = θ k_A` and `βᵢ = log R_Bᵢ = θ k_B`, the rotation equation is
//! `αᵢ = R_X βᵢ`; the least-squares R_X is `(MᵀM)^{−1/2} Mᵀ` with `M = Σ βᵢ αᵢᵀ`. It is
//! computed as the orthogonal Procrustes solution by SVD, which is the same matrix when M is
//! well-conditioned and stays a proper rotation when it is not. Translation: `(R_A − I) t_X =
//! R_X t_B − t_A` stacked and solved by least squares.

use crate::linear::translation_least_squares;
use crate::rotation::procrustes;
use crate::solver::{LinearSystem, Problem, Solution, Solver, SolverError};
use crate::transform::Transform;

/// Park & Martin as a [`Solver`].
pub(super) struct ParkMartin;

impl Solver for ParkMartin {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let families = &problem.families;
        let r_x = procrustes(
            families
                .iter()
                .map(|f| (f.a.angle * f.a.axis, f.b.angle * f.b.axis, 1.0)),
        )
        .ok_or(SolverError::LogRotationsOnALine)?;
        let t = translation_least_squares(families, &r_x).ok_or(SolverError::Singular {
            system: LinearSystem::Translation,
        })?;
        Ok(Solution::from_transform(Transform::new(r_x, t)))
    }
}
