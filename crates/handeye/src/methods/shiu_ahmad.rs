//! §4 of Shiu & Ahmad: a unique X from two or more motions. Method name `shiu-ahmad`.
//!
//! **Two motions, as printed.** Equating the two rotation families of §3,
//! `Rot(k_A1, β1) R_XP1 = Rot(k_A2, β2) R_XP2` (eq. 4.3), is linear in `Y = (cos β1, sin β1, cos β2,
//! sin β2)`: nine equations `C Y = D` (eq. 4.5), solved in the least-squares sense `Ŷ = (CᵀC)⁻¹ CᵀD`
//! (eq. 4.6); then `R_X = Rot(k_A1, β1) R_XP1` with `β1 = atan2(sin β1, cos β1)`. The translation
//! follows from `E P_X = F` (eq. 4.7), `P̂_X = (EᵀE)⁻¹ EᵀF` (eq. 4.8). The system of eq. 4.5 is
//! [`crate::linear::two_family_system`]; the tests solve two motions exactly as printed and check the
//! n-motion form below against it.
//!
//! **n motions: where this departs from the paper.** The paper stops at two motions. With n motions we
//! have unknowns β₁…βₙ and ask every pair of families to agree, in the least-squares sense of eq. 4.6:
//! minimise `Σ_{i<j} ‖Fᵢ(βᵢ) − Fⱼ(βⱼ)‖²`, where `Fᵢ(β) = cos β Mᵢ + sin β Nᵢ + Pᵢ` is family i written
//! linearly (see [`GeneralSolution::basis`]). Since `Σ_{i<j} ‖Fᵢ − Fⱼ‖² = n Σᵢ ‖Fᵢ − F̄‖²`, this is the
//! same as minimising `Σᵢ ‖R − Fᵢ(βᵢ)‖²` over the nine entries of a matrix R and all (cos βᵢ, sin βᵢ)
//! — all pairs at once, in O(n) work and independent of the order of the motions. For n = 2 it is
//! exactly eq. 4.6. Each family's basis is orthogonal with `‖Mᵢ‖² = ‖Nᵢ‖² = 2` and `Pᵢ ⊥ Mᵢ, Nᵢ`, so
//! the βᵢ eliminate in closed form and leave a 9×9 system `(Σᵢ Qᵢ) r = Σᵢ Pᵢ`, with `Qᵢ` the projector
//! off the plane of family i. Like eq. 4.6 it relaxes `cos² β + sin² β = 1`; the resulting R is then
//! projected onto SO(3) by SVD, where the paper takes `atan2` of a single β. The translation stacks
//! eq. 4.7 over all motions and solves it by eq. 4.8.
//!
//! Motions near a half-turn have an axis sign that noise can flip (see [`crate::one_equation`]); the
//! shared motion preparation puts them on the branch the other motions agree with before any solver runs.

use crate::linear::translation_least_squares;
use crate::one_equation::GeneralSolution;
use crate::rotation::project_to_rotation;
use crate::solver::{LinearSystem, Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use nalgebra::{Matrix3, SMatrix, SVector};

fn flat(m: &Matrix3<f64>) -> SVector<f64, 9> {
    SVector::<f64, 9>::from_column_slice(m.as_slice())
}

/// The nine entries of R that best agree with all families (see the module notes), or `None` when
/// the families do not pin it down.
fn rotation_least_squares<'a>(families: impl Iterator<Item = &'a GeneralSolution>) -> Option<Matrix3<f64>> {
    let mut gram = SMatrix::<f64, 9, 9>::zeros();
    let mut rhs = SVector::<f64, 9>::zeros();
    let mut count = 0.0;
    for f in families {
        let (m, n) = f.basis();
        let (m, n) = (flat(&m), flat(&n));
        gram.ger(1.0, &m, &m, 1.0);
        gram.ger(1.0, &n, &n, 1.0);
        rhs += flat(&f.axial_part());
        count += 1.0;
    }
    let system = SMatrix::<f64, 9, 9>::identity() * count - gram * 0.5;
    let r = system.cholesky()?.solve(&rhs);
    Some(project_to_rotation(&Matrix3::from_column_slice(r.as_slice())))
}

/// X from any number (≥ 2) of motion families, each of a motion whose rotation carries an axis, with
/// half-turns already on one branch ([`crate::one_equation::align_half_turns`]). `None` when the
/// motions do not determine X; the caller checks Theorem 4 first to say why.
fn solve(families: &[GeneralSolution]) -> Option<Transform> {
    let r_x = rotation_least_squares(families.iter())?;
    Some(Transform::new(r_x, translation_least_squares(families, &r_x)?))
}

/// The method as a [`Solver`].
pub(super) struct ShiuAhmad;

impl Solver for ShiuAhmad {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        solve(&problem.families)
            .map(Solution::from_transform)
            .ok_or(SolverError::Singular {
                system: LinearSystem::StackedRotation,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::two_family_system;
    use crate::motion::Motion;
    use crate::rotation::rot;
    use crate::testing::transform;
    use approx::assert_relative_eq;
    use nalgebra::{Vector3, Vector4};
    use proptest::prelude::*;

    /// C (9×4) and D (9) of eq. 4.5 for two motions' families ([`crate::linear::two_family_system`]).
    fn two_motion_system(f1: &GeneralSolution, f2: &GeneralSolution) -> (SMatrix<f64, 9, 4>, SVector<f64, 9>) {
        two_family_system(
            [&f1.a.axis, &f2.a.axis],
            [&f1.particular_rotation, &f2.particular_rotation],
        )
    }

    /// X from exactly two motions, as the paper prints it (eq. 4.5–4.8). `None` when CᵀC or EᵀE is
    /// singular (parallel axes, Theorem 4). The method itself uses the n-motion form ([`solve`]); this one
    /// is kept to check it against.
    fn solve_two_motions(m1: &Motion, m2: &Motion) -> Option<Transform> {
        let f1 = GeneralSolution::new(m1);
        let f2 = GeneralSolution::new(m2);
        let (c, d) = two_motion_system(&f1, &f2);
        // eq. 4.6
        let y: Vector4<f64> = (c.transpose() * c).try_inverse()? * c.transpose() * d;
        let beta1 = y[1].atan2(y[0]);
        let r_x = rot(&f1.a.axis, beta1) * f1.particular_rotation;
        // eq. 4.7–4.8
        let mut e = SMatrix::<f64, 6, 3>::zeros();
        let mut f = SVector::<f64, 6>::zeros();
        for (k, m) in [m1, m2].into_iter().enumerate() {
            e.fixed_view_mut::<3, 3>(3 * k, 0)
                .copy_from(&(m.a.rotation - Matrix3::identity()));
            f.fixed_view_mut::<3, 1>(3 * k, 0)
                .copy_from(&(r_x * m.b.translation - m.a.translation));
        }
        let p_x = (e.transpose() * e).try_inverse()? * e.transpose() * f;
        Some(Transform::new(r_x, p_x))
    }

    fn x_true() -> Transform {
        Transform::new(
            rot(&Vector3::new(0.4, -0.1, 0.9).normalize(), 1.3),
            Vector3::new(0.02, 0.07, -0.11),
        )
    }

    fn motion(x: &Transform, axis: Vector3<f64>, angle: f64, t: Vector3<f64>) -> Motion {
        let b = Transform::new(rot(&axis.normalize(), angle), t);
        Motion {
            from: 0,
            to: 1,
            a: *x * b * x.inverse(),
            b,
        }
    }

    fn two() -> (Motion, Motion) {
        let x = x_true();
        (
            motion(&x, Vector3::new(1.0, 0.2, 0.1), 0.8, Vector3::new(0.1, 0.0, 0.3)),
            motion(&x, Vector3::new(-0.1, 0.3, 1.0), 1.9, Vector3::new(-0.2, 0.4, 0.1)),
        )
    }

    #[test]
    fn true_betas_satisfy_eq_4_5() {
        let x = x_true();
        let (m1, m2) = two();
        let (f1, f2) = (GeneralSolution::new(&m1), GeneralSolution::new(&m2));
        let (b1, b2) = (f1.beta_nearest(&x.rotation), f2.beta_nearest(&x.rotation));
        let y = Vector4::new(b1.cos(), b1.sin(), b2.cos(), b2.sin());
        let (c, d) = two_motion_system(&f1, &f2);
        assert_relative_eq!(c * y, d, epsilon = 1e-14);
    }

    #[test]
    fn two_motions_as_printed_recover_x() {
        let (m1, m2) = two();
        let x = solve_two_motions(&m1, &m2).unwrap();
        assert_relative_eq!(x.to_matrix(), x_true().to_matrix(), epsilon = 1e-12);
    }

    #[test]
    fn n_motion_generalisation_equals_the_printed_one_for_two() {
        let (m1, m2) = two();
        let printed = solve_two_motions(&m1, &m2).unwrap();
        let fam = [GeneralSolution::new(&m1), GeneralSolution::new(&m2)];
        let general = solve(&fam).unwrap();
        assert_relative_eq!(general.to_matrix(), printed.to_matrix(), epsilon = 1e-12);
    }

    #[test]
    fn parallel_axes_are_singular() {
        let x = x_true();
        let m1 = motion(&x, Vector3::new(0.0, 0.0, 1.0), 0.8, Vector3::new(0.1, 0.0, 0.3));
        let m2 = motion(&x, Vector3::new(0.0, 0.0, -1.0), 1.9, Vector3::new(-0.2, 0.4, 0.1));
        let fam = [GeneralSolution::new(&m1), GeneralSolution::new(&m2)];
        assert!(solve(&fam).is_none());
    }

    #[test]
    fn half_turns_are_put_on_the_right_branch() {
        let x = x_true();
        let mut ms = vec![
            motion(&x, Vector3::new(1.0, 0.2, 0.1), 0.8, Vector3::new(0.1, 0.0, 0.3)),
            motion(&x, Vector3::new(-0.1, 0.3, 1.0), 1.9, Vector3::new(-0.2, 0.4, 0.1)),
        ];
        for axis in [
            Vector3::new(0.3, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 1.0),
            Vector3::new(-1.0, 0.1, 0.5),
        ] {
            ms.push(motion(&x, axis, std::f64::consts::PI, Vector3::new(0.1, 0.2, 0.3)));
        }
        let mut fam: Vec<_> = ms.iter().map(GeneralSolution::new).collect();
        crate::one_equation::align_half_turns(&mut fam).unwrap();
        let got = solve(&fam).unwrap();
        assert_relative_eq!(got.to_matrix(), x.to_matrix(), epsilon = 1e-12);
    }

    proptest! {
        /// §4: the true (cos β, sin β) of both families satisfy eq. 4.5, and eq. 4.6–4.8 give back X.
        #[test]
        fn two_motions_give_x(x in transform(), b1 in transform(), b2 in transform()) {
            use crate::rotation::axis_angle;
            use std::f64::consts::PI;
            let (a1, a2) = (axis_angle(&b1.rotation), axis_angle(&b2.rotation));
            prop_assume!(a1.angle > 0.1 && a2.angle > 0.1 && a1.angle < PI - 0.1 && a2.angle < PI - 0.1);
            prop_assume!(a1.axis.cross(&a2.axis).norm() > 0.1);
            let consistent = |b: Transform| Motion { from: 0, to: 1, a: x * b * x.inverse(), b };
            let (m1, m2) = (consistent(b1), consistent(b2));
            let (f1, f2) = (GeneralSolution::new(&m1), GeneralSolution::new(&m2));
            let (c1, c2) = (f1.beta_nearest(&x.rotation), f2.beta_nearest(&x.rotation));
            let y = Vector4::new(c1.cos(), c1.sin(), c2.cos(), c2.sin());
            let (c, d) = two_motion_system(&f1, &f2);
            prop_assert!((c * y - d).abs().max() < 1e-12);
            let got = solve_two_motions(&m1, &m2).unwrap();
            prop_assert!((got.to_matrix() - x.to_matrix()).abs().max() < 1e-9);
        }
    }
}
