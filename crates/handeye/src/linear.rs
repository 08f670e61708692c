//! The linear least-squares systems that several methods (and the uniqueness test) share, so that each
//! method file depends on these and the [`crate::solver`] abstraction only.
//!
//! - eq. 4.5 of Shiu & Ahmad, `C Y = D`: two motions' rotation families made to agree
//!   ([`two_family_system`]; Theorem 4's C′ of eq. 4.13 is it with identity particular solutions);
//! - eq. 4.7–4.8 stacked over any number of motions: the translation of X once its rotation is known
//!   ([`translation_least_squares`]), which every A X = X B method but Daniilidis's ends with;
//! - the A X = Z B form of OpenCV's `calibrateRobotWorldHandEye`, `Aᵢ W = Y Bᵢ` with `Aᵢ = OBJᵢ` and
//!   `Bᵢ = T6ᵢ⁻¹` ([`absolute_pairs`]), and its translations given the rotations
//!   ([`ax_zb_translations`], [`ax_zb_solution`]), which Shah and Li share.

use crate::one_equation::GeneralSolution;
use crate::station::Station;
use crate::transform::Transform;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// C (9×4) and D (9) of eq. 4.5 from the two axes k_Aᵢ and particular solutions R_XPᵢ, rows in the
/// paper's order (n_x, o_x, a_x, n_y, o_y, a_y, n_z, o_z, a_z), where n, o, a are the columns of R_XPᵢ.
pub(crate) fn two_family_system(
    k: [&Vector3<f64>; 2],
    particular: [&Matrix3<f64>; 2],
) -> (SMatrix<f64, 9, 4>, SVector<f64, 9>) {
    let (k1, k2) = (k[0], k[1]);
    let mut c = SMatrix::<f64, 9, 4>::zeros();
    let mut d = SVector::<f64, 9>::zeros();
    for comp in 0..3 {
        for col in 0..3 {
            let row = 3 * comp + col;
            let v1: Vector3<f64> = particular[0].column(col).into();
            let v2: Vector3<f64> = particular[1].column(col).into();
            c[(row, 0)] = -v1[comp] + k1[comp] * v1.dot(k1);
            c[(row, 1)] = v1.cross(k1)[comp];
            c[(row, 2)] = v2[comp] - k2[comp] * v2.dot(k2);
            c[(row, 3)] = (-v2).cross(k2)[comp];
            d[row] = -k2[comp] * v2.dot(k2) + k1[comp] * v1.dot(k1);
        }
    }
    (c, d)
}

/// Eq. 4.7–4.8 stacked over all motions: the P_X that best solves `(R_A − I) P_X = R_X P_B − P_A`,
/// or `None` when the stacked EᵀE is singular.
pub(crate) fn translation_least_squares(families: &[GeneralSolution], r_x: &Matrix3<f64>) -> Option<Vector3<f64>> {
    let mut ete = Matrix3::zeros();
    let mut etf = Vector3::zeros();
    for f in families {
        let e = f.r_a - Matrix3::identity();
        ete += e.transpose() * e;
        etf += e.transpose() * (r_x * f.p_b - f.p_a);
    }
    Some(ete.cholesky()?.solve(&etf))
}

/// The `A W = Y B` pairs (Aᵢ, Bᵢ) = (OBJᵢ, T6ᵢ⁻¹) of stations with their T6 for the setup: then
/// `W = C⁻¹` (C the second constant) and `Y = X⁻¹`. The noisy sensor pose is used as measured, not
/// inverted, so that its translation noise is not mixed with its rotation noise times the working
/// distance.
pub(crate) fn absolute_pairs(robot_poses: &[Transform], stations: &[Station]) -> Vec<(Transform, Transform)> {
    robot_poses
        .iter()
        .zip(stations)
        .map(|(t6, s)| (s.sensor_T_target, t6.inverse()))
        .collect()
}

/// `R_A t_W − t_Y = R_Y t_B − t_A` over all pairs by least squares, given R_Y: (t_W, t_Y), or `None`
/// when the system is singular.
pub(crate) fn ax_zb_translations(
    pairs: &[(Transform, Transform)],
    r_y: &Matrix3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let mut normal = SMatrix::<f64, 6, 6>::zeros();
    let mut rhs = SVector::<f64, 6>::zeros();
    for (a, b) in pairs {
        let mut m = SMatrix::<f64, 3, 6>::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a.rotation);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&-Matrix3::identity());
        normal += m.transpose() * m;
        rhs += m.transpose() * (r_y * b.translation - a.translation);
    }
    let x = normal.cholesky()?.solve(&rhs);
    Some((x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into()))
}

/// X and the second constant C from the rotations R_W and R_Y of `A W = Y B` (W = C⁻¹, Y = X⁻¹), the
/// translations solved by [`ax_zb_translations`]; `None` when that system is singular.
pub(crate) fn ax_zb_solution(
    pairs: &[(Transform, Transform)],
    r_w: &Matrix3<f64>,
    r_y: &Matrix3<f64>,
) -> Option<(Transform, Transform)> {
    let (t_w, t_y) = ax_zb_translations(pairs, r_y)?;
    let (w, y) = (Transform::new(*r_w, t_w), Transform::new(*r_y, t_y));
    Some((y.inverse(), w.inverse()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Motion;
    use crate::rotation::rot;
    use approx::assert_relative_eq;

    /// An independent check of eq. 4.7–4.8: the stacked system solved by nalgebra's SVD.
    #[test]
    fn translation_matches_a_dense_solve() {
        let x = Transform::new(
            rot(&Vector3::new(0.2, 0.9, -0.3).normalize(), 1.7),
            Vector3::new(0.1, -0.05, 0.2),
        );
        let families: Vec<GeneralSolution> = [(Vector3::x(), 0.9), (Vector3::new(0.3, 1.0, 0.2), 2.0)]
            .iter()
            .map(|(k, a)| {
                let b = Transform::new(rot(&k.normalize(), *a), Vector3::new(0.3, -0.1, 0.4));
                GeneralSolution::new(&Motion {
                    from: 0,
                    to: 1,
                    a: x * b * x.inverse(),
                    b,
                })
            })
            .collect();
        let mut e = nalgebra::DMatrix::<f64>::zeros(6, 3);
        let mut f = nalgebra::DVector::<f64>::zeros(6);
        for (i, g) in families.iter().enumerate() {
            e.view_mut((3 * i, 0), (3, 3)).copy_from(&(g.r_a - Matrix3::identity()));
            f.rows_mut(3 * i, 3).copy_from(&(x.rotation * g.p_b - g.p_a));
        }
        let dense = e.svd(true, true).solve(&f, 1e-12).unwrap();
        let ours = translation_least_squares(&families, &x.rotation).unwrap();
        assert_relative_eq!(ours, Vector3::new(dense[0], dense[1], dense[2]), epsilon = 1e-12);
        assert_relative_eq!(ours, x.translation, epsilon = 1e-12);
    }

    /// `A W = Y B` holds for the pairs of exact stations, and the translations come back.
    #[test]
    fn ax_zb_pairs_and_translations() {
        let x = Transform::new(
            rot(&Vector3::new(0.5, -0.1, 0.8).normalize(), 2.4),
            Vector3::new(0.05, 0.1, -0.02),
        );
        let c = Transform::new(
            rot(&Vector3::new(-0.3, 0.7, 0.2).normalize(), 0.6),
            Vector3::new(0.6, 0.0, 0.1),
        );
        let poses: Vec<Transform> = (0..4)
            .map(|i| {
                let k = Vector3::new(1.0, i as f64, 0.5).normalize();
                Transform::new(rot(&k, 0.4 + 0.3 * i as f64), Vector3::new(0.1 * i as f64, 0.2, 0.3))
            })
            .collect();
        let stations: Vec<Station> = poses
            .iter()
            .map(|t6| Station {
                base_T_gripper: *t6,
                sensor_T_target: x.inverse() * t6.inverse() * c,
            })
            .collect();
        let pairs = absolute_pairs(&poses, &stations);
        let (w, y) = (c.inverse(), x.inverse());
        for (a, b) in &pairs {
            assert_relative_eq!((*a * w).to_matrix(), (y * *b).to_matrix(), epsilon = 1e-14);
        }
        let (t_w, t_y) = ax_zb_translations(&pairs, &y.rotation).unwrap();
        assert_relative_eq!(t_w, w.translation, epsilon = 1e-12);
        assert_relative_eq!(t_y, y.translation, epsilon = 1e-12);
        let (x_back, c_back) = ax_zb_solution(&pairs, &w.rotation, &y.rotation).unwrap();
        assert_relative_eq!(x_back.to_matrix(), x.to_matrix(), epsilon = 1e-12);
        assert_relative_eq!(c_back.to_matrix(), c.to_matrix(), epsilon = 1e-12);
    }
}
