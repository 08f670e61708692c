//! Li, Wang & Wu, "Simultaneous robot-world and hand-eye calibration using dual-quaternions and
//! Kronecker product", Int. J. Physical Sciences 5(10), 2010. Method name `li`. Form A X = Z B, from
//! absolute poses, written as Shah's is ([`crate::linear::absolute_pairs`]: `Aᵢ = OBJᵢ`,
//! `Bᵢ = T6ᵢ⁻¹`; the unknowns here named X and Z are W = C⁻¹ and Y = X⁻¹ there).
//!
//! The Kronecker formulation, written for column-major vec: each station gives
//! `(I₃ ⊗ R_A) vec R_X − (R_Bᵀ ⊗ I₃) vec R_Z = 0` and
//! `R_A t_X − (t_Bᵀ ⊗ I₃) vec R_Z − t_Z = −t_A`: twelve equations in 24 unknowns
//! (vec R_X, vec R_Z, t_X, t_Z), solved together by linear least squares. Both rotations are then
//! rescaled to det +1 and projected onto SO(3), and — departing from the paper — the translations are
//! solved again with the projected rotations (on exact data they are the same).

use crate::linear::{absolute_pairs, ax_zb_solution};
use crate::rotation::project_scaled_to_rotation;
use crate::solver::{LinearSystem, Problem, Solution, Solver, SolverError};
use nalgebra::{Matrix3, SMatrix, SVector};

/// Li et al. as a [`Solver`].
pub(super) struct Li;

impl Solver for Li {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let pairs = absolute_pairs(&problem.robot_poses, problem.stations);
        let id = Matrix3::<f64>::identity();
        let mut normal = SMatrix::<f64, 24, 24>::zeros();
        let mut rhs = SVector::<f64, 24>::zeros();
        for (a, b) in &pairs {
            let mut m = SMatrix::<f64, 12, 24>::zeros();
            m.fixed_view_mut::<9, 9>(0, 0).copy_from(&id.kronecker(&a.rotation));
            m.fixed_view_mut::<9, 9>(0, 9)
                .copy_from(&-(b.rotation.transpose().kronecker(&id)));
            m.fixed_view_mut::<3, 9>(9, 9)
                .copy_from(&-(b.translation.transpose().kronecker(&id)));
            m.fixed_view_mut::<3, 3>(9, 18).copy_from(&a.rotation);
            m.fixed_view_mut::<3, 3>(9, 21).copy_from(&-id);
            let mut d = SVector::<f64, 12>::zeros();
            d.fixed_rows_mut::<3>(9).copy_from(&-a.translation);
            normal += m.transpose() * m;
            rhs += m.transpose() * d;
        }
        let x = normal
            .cholesky()
            .ok_or(SolverError::Singular {
                system: LinearSystem::Li,
            })?
            .solve(&rhs);
        let r_x = Matrix3::from_column_slice(&x.as_slice()[..9]);
        let r_z = Matrix3::from_column_slice(&x.as_slice()[9..18]);
        if r_x.determinant().abs() < 1e-12 || r_z.determinant().abs() < 1e-12 {
            return Err(SolverError::NoRotation {
                system: LinearSystem::Li,
            });
        }
        let (r_x, r_z) = (project_scaled_to_rotation(&r_x), project_scaled_to_rotation(&r_z));
        let (x, target) = ax_zb_solution(&pairs, &r_x, &r_z).ok_or(SolverError::Singular {
            system: LinearSystem::Translation,
        })?;
        Ok(Solution::with_target(x, target))
    }
}
