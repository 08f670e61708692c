//! §3 of Shiu & Ahmad: the general solution of one equation A X = X B.
//!
//! Rotation (Theorem 1, eq. 3.5 and 3.17): `R_X = Rot(k_A, β) R_XP` for any β, with the particular
//! solution `R_XP = Rot(v, ω)`, `v = k_B × k_A`, `ω = atan2(|k_B × k_A|, k_B · k_A)`, which maps k_B onto
//! k_A (Theorem 3).
//!
//! Translation (Theorem 2, eq. 3.9): `(R_A − I) P_X = R_X P_B − P_A` has, for each R_X, a line of
//! solutions `P_X = p₀ + t k_A`. The point p₀ is the minimum-norm solution; on the plane ⊥ k_A the matrix
//! `R_A − I` acts as multiplication by `e^{iθ} − 1`, so
//! `p₀ = −½ w⊥ − ½ cot(θ/2) k_A × w` with `w = R_X P_B − P_A`.
//!
//! Solvability (Lemma 4 and the component of eq. 3.9 along k_A): θ_A = θ_B, and
//! `k_A · P_A = k_B · P_B`. Neither involves X, so their mismatches on real data point at a wrong
//! pairing of robot and sensor poses, or mixed units, before any solving.
//!
//! At θ = π the printed Theorem 1 misses half the solutions: Rot(k, π) = Rot(−k, π), so the rotations
//! with `R k_B = −k_A` solve the equation too (Lemma 3 fails for half-turns). Near π the sign of an axis
//! estimated from noisy data is unreliable for the same reason. [`GeneralSolution::is_sign_ambiguous`]
//! marks such motions and [`GeneralSolution::align_to`] picks the branch that agrees with a rotation
//! known from other motions.

use crate::motion::Motion;
use crate::rotation::{AxisAngle, axis_angle, procrustes, rot, skew};
use nalgebra::{Matrix3, Vector3};

/// Motions whose rotation angle is within this of π (radians) have an axis whose sign is not reliable.
pub(crate) const AMBIGUOUS_SIGN_MARGIN: f64 = 0.1;

/// The two-degree-of-freedom family of solutions of one A X = X B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GeneralSolution {
    /// Axis k_A and angle θ_A of R_A.
    pub a: AxisAngle,
    /// Axis k_B and angle θ_B of R_B.
    pub b: AxisAngle,
    /// The particular solution R_XP of eq. 3.17.
    pub particular_rotation: Matrix3<f64>,
    /// The robot motion's translation P_A.
    pub p_a: Vector3<f64>,
    /// The sensor motion's translation P_B.
    pub p_b: Vector3<f64>,
    /// The robot motion's rotation R_A.
    pub r_a: Matrix3<f64>,
    /// The sensor motion's rotation R_B.
    pub r_b: Matrix3<f64>,
}

/// The translations that solve eq. 3.9 for one R_X: `point + t · direction` for every t.
// The family's members (eq. 3.5, Theorem 2) are formed only to check it: §4 and the methods use the
// family through `basis`, `axial_part` and the motion's own parts.
#[cfg(test)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TranslationLine {
    /// The minimum-norm solution p₀, metres.
    pub point: Vector3<f64>,
    /// The free direction, k_A (unit).
    pub direction: Vector3<f64>,
}

/// How far one motion is from being solvable; zero for exact data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solvability {
    /// θ_A − θ_B, radians (Lemma 4).
    pub angle_mismatch: f64,
    /// k_A · P_A − k_B · P_B, metres: the translations along the rotation axis must agree.
    pub axial_mismatch: f64,
}

/// R_XP of eq. 3.17: the rotation about k_B × k_A that maps k_B onto k_A.
pub(crate) fn particular_rotation(k_a: &Vector3<f64>, k_b: &Vector3<f64>) -> Matrix3<f64> {
    let v = k_b.cross(k_a);
    let vn = v.norm();
    let omega = vn.atan2(k_b.dot(k_a));
    if vn > 1e-300 {
        return rot(&(v / vn), omega);
    }
    if omega < 1.0 {
        return Matrix3::identity();
    }
    // k_B = −k_A: any half-turn about an axis perpendicular to k_B maps it onto k_A.
    let helper = if k_b.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    rot(&k_b.cross(&helper).normalize(), std::f64::consts::PI)
}

impl GeneralSolution {
    /// The general solution for one motion. Theorem 1 needs R_A ≠ I: the caller leaves out motions whose
    /// rotation is too small to carry an axis.
    pub(crate) fn new(motion: &Motion) -> Self {
        let a = axis_angle(&motion.a.rotation);
        let b = axis_angle(&motion.b.rotation);
        Self {
            a,
            b,
            particular_rotation: particular_rotation(&a.axis, &b.axis),
            p_a: motion.a.translation,
            p_b: motion.b.translation,
            r_a: motion.a.rotation,
            r_b: motion.b.rotation,
        }
    }

    /// A member of the rotation family, eq. 3.5: `Rot(k_A, β) R_XP`.
    #[cfg(test)]
    pub(crate) fn rotation(&self, beta: f64) -> Matrix3<f64> {
        rot(&self.a.axis, beta) * self.particular_rotation
    }

    /// Is this a motion near a half-turn, where the axis sign cannot be trusted?
    pub(crate) fn is_sign_ambiguous(&self) -> bool {
        self.a.angle > std::f64::consts::PI - AMBIGUOUS_SIGN_MARGIN
    }

    /// Chooses the sign of k_B so that `r_x k_B` points along k_A, for a rotation `r_x` known from other
    /// motions. Returns whether it flipped.
    pub(crate) fn align_to(&mut self, r_x: &Matrix3<f64>) -> bool {
        if (r_x * self.b.axis).dot(&self.a.axis) >= 0.0 {
            return false;
        }
        self.b.axis = -self.b.axis;
        self.particular_rotation = particular_rotation(&self.a.axis, &self.b.axis);
        true
    }

    /// The β of the family member nearest (Frobenius) to `r_x`.
    #[cfg(test)]
    pub(crate) fn beta_nearest(&self, r_x: &Matrix3<f64>) -> f64 {
        let (m, n) = self.basis();
        let d = r_x - self.axial_part();
        d.dot(&n).atan2(d.dot(&m))
    }

    /// The family as an affine plane in the 9 matrix entries: `Rot(k_A, β) R_XP = cos β M + sin β N + P`
    /// with `M = (I − k kᵀ) R_XP` and `N = K R_XP` (K of eq. 2.9). This is what makes eq. 4.5 linear in
    /// (cos β, sin β).
    pub(crate) fn basis(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        let k = self.a.axis;
        let m = (Matrix3::identity() - k * k.transpose()) * self.particular_rotation;
        let n = skew(&k) * self.particular_rotation;
        (m, n)
    }

    /// The constant part `P = k kᵀ R_XP` of the family (see [`GeneralSolution::basis`]).
    pub(crate) fn axial_part(&self) -> Matrix3<f64> {
        let k = self.a.axis;
        k * k.transpose() * self.particular_rotation
    }

    /// The translations that solve eq. 3.9 for a rotation `r_x` of the family (Theorem 2).
    #[cfg(test)]
    pub(crate) fn translation(&self, r_x: &Matrix3<f64>) -> TranslationLine {
        let k = self.a.axis;
        let w = r_x * self.p_b - self.p_a;
        let w_perp = w - k * k.dot(&w);
        let (s, c) = self.a.angle.sin_cos();
        // cot(θ/2) = (1 + cos θ) / sin θ; written so that θ = π gives 0 rather than 0/0.
        let cot_half = if s.abs() > 0.0 { (1.0 + c) / s } else { 0.0 };
        TranslationLine {
            point: -0.5 * w_perp - 0.5 * cot_half * k.cross(&w),
            direction: k,
        }
    }

    /// Lemma 4 and the axial translation condition for this motion.
    pub(crate) fn solvability(&self) -> Solvability {
        let along_a = self.a.axis.dot(&self.p_a);
        let along_b = self.b.axis.dot(&self.p_b);
        let mut axial = along_a - along_b;
        if self.is_sign_ambiguous() && (along_a + along_b).abs() < axial.abs() {
            axial = along_a + along_b;
        }
        Solvability {
            angle_mismatch: self.a.angle - self.b.angle,
            axial_mismatch: axial,
        }
    }
}

/// Puts the half-turn motions of a set on one branch: a rough R_X from the axes of the other motions
/// (orthogonal Procrustes on k_A ≈ R_X k_B), then each half-turn's k_B is signed to agree with it
/// ([`GeneralSolution::align_to`]). Every solver then sees consistent axes, and quaternions built from
/// them (`cos θ/2 ≥ 0`) carry consistent signs. Returns the rough R_X, `None` when the axes do not
/// determine one.
pub(crate) fn align_half_turns(families: &mut [GeneralSolution]) -> Option<Matrix3<f64>> {
    let firm = |f: &&GeneralSolution| !f.is_sign_ambiguous();
    let reference = procrustes(families.iter().filter(firm).map(|f| (f.a.axis, f.b.axis, 1.0)))
        .or_else(|| procrustes(families.iter().map(|f| (f.a.axis, f.b.axis, 1.0))))?;
    for f in families.iter_mut().filter(|f| f.is_sign_ambiguous()) {
        f.align_to(&reference);
    }
    Some(reference)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::transform;
    use crate::transform::Transform;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// A consistent motion: A = X B X⁻¹ for a known X.
    fn consistent_motion(x: &Transform, b: Transform) -> Motion {
        Motion {
            from: 0,
            to: 1,
            a: *x * b * x.inverse(),
            b,
        }
    }

    fn sample_x() -> Transform {
        Transform::new(
            rot(&Vector3::new(-0.2, 0.9, 0.4).normalize(), 2.1),
            Vector3::new(0.05, -0.1, 0.2),
        )
    }

    #[test]
    fn particular_rotation_maps_kb_onto_ka() {
        for (ka, kb) in [
            (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-3.0, 0.5, 1.0)),
            (Vector3::z(), Vector3::z()),
            (Vector3::z(), -Vector3::z()),
            (Vector3::x(), -Vector3::x()),
        ] {
            let (ka, kb) = (ka.normalize(), kb.normalize());
            let r = particular_rotation(&ka, &kb);
            assert_relative_eq!(r * kb, ka, epsilon = 1e-15);
            assert!(crate::rotation::rotation_defect(&r).is_none());
        }
    }

    #[test]
    fn every_family_member_solves_ax_eq_xb() {
        let x = sample_x();
        let b = Transform::new(
            rot(&Vector3::new(0.3, 0.3, -0.9).normalize(), 0.7),
            Vector3::new(0.3, 0.1, -0.2),
        );
        let m = consistent_motion(&x, b);
        let g = GeneralSolution::new(&m);
        for &beta in &[-3.0, -1.0, 0.0, 0.5, 2.0, 3.1] {
            let r_x = g.rotation(beta);
            let line = g.translation(&r_x);
            for &t in &[-1.0, 0.0, 0.37] {
                let cand = Transform::new(r_x, line.point + t * line.direction);
                let lhs = (m.a * cand).to_matrix();
                let rhs = (cand * m.b).to_matrix();
                assert_relative_eq!(lhs, rhs, epsilon = 1e-14);
            }
        }
        // The true X is in the family.
        let beta = g.beta_nearest(&x.rotation);
        assert_relative_eq!(g.rotation(beta), x.rotation, epsilon = 1e-13);
        let line = g.translation(&x.rotation);
        let off = x.translation - line.point;
        assert_relative_eq!(off.cross(&line.direction).norm(), 0.0, epsilon = 1e-14);
    }

    #[test]
    fn minimum_norm_point_matches_svd_pseudo_inverse() {
        let x = sample_x();
        for angle in [0.01, 1.0, 3.0, std::f64::consts::PI] {
            let b = Transform::new(rot(&Vector3::new(0.6, 0.0, 0.8), angle), Vector3::new(0.3, 0.1, -0.2));
            let g = GeneralSolution::new(&consistent_motion(&x, b));
            let r_x = g.rotation(0.4);
            let w = r_x * g.p_b - g.p_a;
            let pinv = (g.r_a - Matrix3::identity()).pseudo_inverse(1e-9).unwrap();
            assert_relative_eq!(g.translation(&r_x).point, pinv * w, epsilon = 1e-12);
        }
    }

    #[test]
    fn basis_reproduces_the_family() {
        let x = sample_x();
        let b = Transform::new(rot(&Vector3::new(0.0, 0.6, 0.8), 1.2), Vector3::zeros());
        let g = GeneralSolution::new(&consistent_motion(&x, b));
        let (m, n) = g.basis();
        for &beta in &[0.0, 1.0, -2.5] {
            assert_relative_eq!(
                g.rotation(beta),
                beta.cos() * m + beta.sin() * n + g.axial_part(),
                epsilon = 1e-15
            );
        }
    }

    #[test]
    fn solvability_is_zero_for_exact_data_and_sees_a_unit_mix_up() {
        let x = sample_x();
        let b = Transform::new(rot(&Vector3::new(0.0, 0.6, 0.8), 1.2), Vector3::new(0.1, 0.2, 0.3));
        let m = consistent_motion(&x, b);
        let s = GeneralSolution::new(&m).solvability();
        assert!(
            s.angle_mismatch.abs() < 1e-14 && s.axial_mismatch.abs() < 1e-14,
            "{s:?}"
        );
        let mut mm = m;
        mm.b.translation *= 1000.0;
        assert!(GeneralSolution::new(&mm).solvability().axial_mismatch.abs() > 0.1);
    }

    #[test]
    fn half_turn_branch_is_chosen_by_alignment() {
        let x = sample_x();
        let b = Transform::new(
            rot(&Vector3::new(0.0, 0.6, 0.8), std::f64::consts::PI),
            Vector3::zeros(),
        );
        let mut g = GeneralSolution::new(&consistent_motion(&x, b));
        assert!(g.is_sign_ambiguous());
        g.align_to(&x.rotation);
        assert_relative_eq!(x.rotation * g.b.axis, g.a.axis, epsilon = 1e-12);
    }

    proptest! {
        /// §3: every member of the two-parameter family solves A X = X B (checked on the 4×4 products),
        /// and R_XP maps k_B onto k_A.
        #[test]
        fn the_family_solves_the_equation(x in transform(), b in transform(), beta in -3.2..3.2f64, t in -2.0..2.0f64) {
            prop_assume!(axis_angle(&b.rotation).angle > 1e-3);
            let m = consistent_motion(&x, b);
            let g = GeneralSolution::new(&m);
            prop_assert!((g.particular_rotation * g.b.axis - g.a.axis).norm() < 1e-12);
            let r = g.rotation(beta);
            let line = g.translation(&r);
            let cand = Transform::new(r, line.point + t * line.direction);
            let err = ((m.a * cand).to_matrix() - (cand * m.b).to_matrix()).abs().max();
            prop_assert!(err < 1e-11, "residual {err:e}");
            let s = g.solvability();
            prop_assert!(s.angle_mismatch.abs() < 1e-12 && s.axial_mismatch.abs() < 1e-12);
        }
    }
}
