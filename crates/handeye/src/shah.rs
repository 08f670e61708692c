//! Shah, "Solving the Robot-World/Hand-Eye Calibration Problem Using the Kronecker Product", ASME J.
//! Mechanisms and Robotics 5(3), 2013. Method name `shah`. Form A X = Z B, from absolute poses.
//!
//! `T6ᵢ X OBJᵢ = C` (C the second constant: `base_T_target` eye-in-hand, `gripper_T_target`
//! eye-to-hand) is written `Aᵢ W = Y Bᵢ` with `Aᵢ = OBJᵢ`, `Bᵢ = T6ᵢ⁻¹`, `W = C⁻¹` and `Y = X⁻¹`, as
//! OpenCV's `calibrateRobotWorldHandEye` does: the noisy sensor pose is used as measured, not inverted,
//! so its translation noise is not mixed with its rotation noise times the working distance (with the
//! other choice, `Aᵢ = T6ᵢ`, `Bᵢ = OBJᵢ⁻¹`, the translation error grew by half on eye-to-hand runs).
//!
//! Rotation: `vec R_Y = (R_Bᵢ ⊗ R_Aᵢ) vec R_W` for every station, so `K = Σ R_Bᵢ ⊗ R_Aᵢ` has vec R_Y and
//! vec R_W as its leading left and right singular vectors; each is rescaled to det +1 and
//! projected onto SO(3). Translation: `R_A t_W − t_Y = R_Y t_B − t_A`, stacked and solved by least
//! squares.

use crate::rotation::project_scaled_to_rotation;
use crate::solver::{Problem, Solution, Solver};
use crate::transform::Transform;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// The `A W = Y B` pairs (Aᵢ, Bᵢ) = (OBJᵢ, T6ᵢ⁻¹) of a problem.
pub fn absolute_pairs(problem: &Problem) -> Vec<(Transform, Transform)> {
    problem
        .robot_poses
        .iter()
        .zip(problem.stations)
        .map(|(t6, s)| (s.sensor_T_target, t6.inverse()))
        .collect()
}

/// The solution of `A W = Y B` as X = Y⁻¹ and the second constant C = W⁻¹.
pub fn solution_from(w: Transform, y: Transform) -> Solution {
    Solution {
        transform: y.inverse(),
        target: Some(w.inverse()),
        notes: vec![],
        refinement: None,
    }
}

/// `R_A t_W − t_Y = R_Y t_B − t_A` by least squares, given R_Y: (t_W, t_Y). (Written with X for W and
/// Z for Y, the names of the general A X = Z B.)
pub fn translations_least_squares(
    pairs: &[(Transform, Transform)],
    r_z: &Matrix3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let mut normal = SMatrix::<f64, 6, 6>::zeros();
    let mut rhs = SVector::<f64, 6>::zeros();
    for (a, b) in pairs {
        let mut m = SMatrix::<f64, 3, 6>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a.rotation);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&-Matrix3::identity());
        normal += m.transpose() * m;
        rhs += m.transpose() * (r_z * b.translation - a.translation);
    }
    let x = normal.cholesky()?.solve(&rhs);
    Some((x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into()))
}

/// Shah as a [`Solver`].
pub struct Shah;

impl Solver for Shah {
    fn solve(&self, problem: &Problem) -> Result<Solution, String> {
        let pairs = absolute_pairs(problem);
        let k = pairs.iter().fold(SMatrix::<f64, 9, 9>::zeros(), |k, (a, b)| {
            k + b.rotation.kronecker(&a.rotation)
        });
        let svd = k.svd(true, true);
        let (u, v_t) = (svd.u.ok_or("SVD failed")?, svd.v_t.ok_or("SVD failed")?);
        let top = svd.singular_values.imax();
        let v = Matrix3::from_column_slice(v_t.row(top).transpose().as_slice());
        let u = Matrix3::from_column_slice(u.column(top).as_slice());
        let (r_x, r_z) = (project_scaled_to_rotation(&v), project_scaled_to_rotation(&u));
        let (t_x, t_z) = translations_least_squares(&pairs, &r_z).ok_or("the translation system is singular")?;
        Ok(solution_from(Transform::new(r_x, t_x), Transform::new(r_z, t_z)))
    }
}
