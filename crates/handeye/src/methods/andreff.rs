//! Andreff, Horaud & Espiau, "Robot Hand-Eye Calibration Using Structure-from-Motion", Int. J.
//! Robotics Research 20(3), 2001. Method name `andreff`.
//!
//! The linear formulation with Kronecker products (written here for column-major vec):
//! each motion gives `(I₃ ⊗ R_A − R_Bᵀ ⊗ I₃) vec R_X = 0` and
//! `(R_A − I) t_X − (t_Bᵀ ⊗ I₃) vec R_X = −t_A`: twelve equations in the twelve unknowns
//! (vec R_X, t_X), solved together by linear least squares over all motions. The estimated R_X is then
//! made a rotation (sign of its determinant fixed, SVD projection onto SO(3)), and — where this
//! departs from the paper — t_X is solved again with that rotation, since the linear t_X belongs to
//! the unprojected matrix; on exact data both are the same.

use crate::linear::translation_least_squares;
use crate::rotation::project_scaled_to_rotation;
use crate::solver::{LinearSystem, Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use nalgebra::{Matrix3, SMatrix, SVector};

/// Andreff et al. as a [`Solver`].
pub(super) struct Andreff;

impl Solver for Andreff {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let families = &problem.families;
        let id = Matrix3::<f64>::identity();
        let mut normal = SMatrix::<f64, 12, 12>::zeros();
        let mut rhs = SVector::<f64, 12>::zeros();
        for f in families {
            let mut m = SMatrix::<f64, 12, 12>::zeros();
            m.fixed_view_mut::<9, 9>(0, 0)
                .copy_from(&(id.kronecker(&f.r_a) - f.r_b.transpose().kronecker(&id)));
            m.fixed_view_mut::<3, 9>(9, 0)
                .copy_from(&-(f.p_b.transpose().kronecker(&id)));
            m.fixed_view_mut::<3, 3>(9, 9).copy_from(&(f.r_a - id));
            let mut d = SVector::<f64, 12>::zeros();
            d.fixed_rows_mut::<3>(9).copy_from(&-f.p_a);
            normal += m.transpose() * m;
            rhs += m.transpose() * d;
        }
        let x = normal
            .cholesky()
            .ok_or(SolverError::Singular {
                system: LinearSystem::Andreff,
            })?
            .solve(&rhs);
        let r = Matrix3::from_column_slice(&x.as_slice()[..9]);
        if !r.iter().all(|v| v.is_finite()) || r.determinant().abs() < 1e-12 {
            return Err(SolverError::NoRotation {
                system: LinearSystem::Andreff,
            });
        }
        let r_x = project_scaled_to_rotation(&r);
        let t = translation_least_squares(families, &r_x).ok_or(SolverError::Singular {
            system: LinearSystem::Translation,
        })?;
        Ok(Solution::from_transform(Transform::new(r_x, t)))
    }
}
