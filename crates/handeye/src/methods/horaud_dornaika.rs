//! Horaud & Dornaika, "Hand-Eye Calibration", Int. J. Robotics Research 14(3), 1995. Method name
//! `horaud`.
//!
//! Rotation: the unit quaternion q_X minimising `Σ ‖q_A q_X − q_X q_B‖²` (their linear
//! rotation-then-translation method): the eigenvector of the smallest eigenvalue of
//! `Σ (L(q_A) − R(q_B))ᵀ (L(q_A) − R(q_B))`, with L and R the matrices of left and right quaternion
//! multiplication. The quaternions are built from the aligned axes with `cos θ/2 ≥ 0`, so their signs
//! agree (the quaternion sign alignment OpenCV also does). Translation: `(R_A − I) t_X = R_X t_B − t_A`
//! by least squares.

use crate::linear::translation_least_squares;
use crate::rotation::{is_clearly_nonzero, quaternion_of, quaternion_products, rotation_of_quaternion};
use crate::solver::{LinearSystem, Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use nalgebra::{Matrix4, Quaternion, SymmetricEigen};

/// Horaud & Dornaika as a [`Solver`].
pub(super) struct HoraudDornaika;

impl Solver for HoraudDornaika {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let families = &problem.families;
        let mut normal = Matrix4::zeros();
        for f in families {
            let (left_a, _) = quaternion_products(&quaternion_of(&f.a));
            let (_, right_b) = quaternion_products(&quaternion_of(&f.b));
            let d = left_a - right_b;
            normal += d.transpose() * d;
        }
        let eig = SymmetricEigen::try_new(normal, f64::EPSILON, crate::rotation::MAX_SWEEPS)
            .ok_or(SolverError::QuaternionNotUnique)?;
        let mut order: Vec<usize> = (0..4).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let (smallest, next) = (eig.eigenvalues[order[0]], eig.eigenvalues[order[1]]);
        if !is_clearly_nonzero(next, eig.eigenvalues[order[3]]) || smallest.is_nan() {
            return Err(SolverError::QuaternionNotUnique);
        }
        let v = eig.eigenvectors.column(order[0]);
        let r_x = rotation_of_quaternion(&Quaternion::new(v[0], v[1], v[2], v[3]));
        let t = translation_least_squares(families, &r_x).ok_or(SolverError::Singular {
            system: LinearSystem::Translation,
        })?;
        Ok(Solution::from_transform(Transform::new(r_x, t)))
    }
}
