//! §2 of Shiu & Ahmad: rotation about an arbitrary axis, and the rotation helpers the rest of the
//! crate shares (the exponential and logarithm of SO(3), projection onto it, Procrustes, quaternions).
//!
//! A rotation matrix is written `[n o a]` (its columns, eq. 2.1). `Rot(k, θ)` is eq. 2.2; the inverse
//! map, from a matrix to its axis `k` and angle `θ ∈ [0, π]`, is eq. 2.5–2.8.
//!
//! Two departures from the printed text, both so that the numbers come out right:
//! - The printed eq. 2.4 and 2.6a read `o_x − a_y`; from eq. 2.2 the entry pair that carries `2 k_x sin θ`
//!   is `o_z − a_y`, and that is what is used (likewise the `θ = π` remark's `n_y − o_x = 0` is the
//!   eq. 2.8a pair, as printed).
//! - For `θ < π/2` the axis is the skew-symmetric part normalised, `k = w / |w|` with
//!   `w = (o_z − a_y, a_x − n_z, n_y − o_x) = 2 sin θ k`. In exact arithmetic it equals what eq. 2.6–2.8
//!   give, but it keeps full relative precision as `θ → 0`, where `(n_x − cos θ)/vers θ` is a ratio of two
//!   vanishing numbers. For `θ ≥ π/2` eq. 2.6–2.8 are used as printed (most positive diagonal element,
//!   `sgn(0) = +1`), which is accurate up to and at `θ = π`.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

/// The axis returned for the identity rotation (θ = 0), where every axis is correct: +z.
pub(crate) const IDENTITY_AXIS: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// Tolerance on `‖RᵀR − I‖_F` and `|det R − 1|` for a matrix to be accepted as a rotation. It admits
/// matrices printed with about seven significant digits.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// An axis–angle pair: a right-hand rotation of `angle` radians about the unit vector `axis`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisAngle {
    /// Unit rotation axis k.
    pub axis: Vector3<f64>,
    /// Rotation angle θ in [0, π] radians.
    pub angle: f64,
}

/// The paper's sgn: +1 for e ≥ 0 (so also for 0, unlike Paul's text), −1 otherwise.
pub(crate) fn sgn(e: f64) -> f64 {
    if e >= 0.0 { 1.0 } else { -1.0 }
}

/// The skew-symmetric matrix K of eq. 2.9, so that `K v = k × v`.
pub fn skew(k: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0)
}

/// `Rot(k, θ)`, eq. 2.2. `k` must be a unit vector.
pub(crate) fn rot(k: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    let v = 1.0 - c;
    let (kx, ky, kz) = (k.x, k.y, k.z);
    Matrix3::new(
        kx * kx * v + c,
        ky * kx * v - kz * s,
        kz * kx * v + ky * s,
        kx * ky * v + kz * s,
        ky * ky * v + c,
        kz * ky * v - kx * s,
        kx * kz * v - ky * s,
        ky * kz * v + kx * s,
        kz * kz * v + c,
    )
}

/// The vector `w = (o_z − a_y, a_x − n_z, n_y − o_x)`, which is `2 sin θ k` for `Rot(k, θ)`.
fn skew_part(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)])
}

/// The rotation angle alone, eq. 2.5: `θ = atan2(|w|, n_x + o_y + a_z − 1)` in [0, π].
pub(crate) fn angle(r: &Matrix3<f64>) -> f64 {
    skew_part(r).norm().atan2(r.trace() - 1.0)
}

/// Axis and angle of a rotation matrix, eq. 2.5–2.8 (see the module notes on accuracy).
///
/// θ = 0 gives [`IDENTITY_AXIS`]. θ = π gives the one axis whose most positive diagonal component is
/// positive (sgn(0) = +1).
pub(crate) fn axis_angle(r: &Matrix3<f64>) -> AxisAngle {
    let w = skew_part(r);
    let wn = w.norm();
    let cos_arg = r.trace() - 1.0;
    let theta = wn.atan2(cos_arg);
    if wn == 0.0 && cos_arg > 0.0 {
        return AxisAngle {
            axis: IDENTITY_AXIS,
            angle: 0.0,
        };
    }
    if cos_arg > 0.0 {
        return AxisAngle {
            axis: w / wn,
            angle: theta,
        };
    }
    let c = theta.cos();
    let vers = 1.0 - c;
    let (nx, oy, az) = (r[(0, 0)], r[(1, 1)], r[(2, 2)]);
    let sym = |i: usize, j: usize| r[(i, j)] + r[(j, i)];
    let k = if nx >= oy && nx >= az {
        // eq. 2.6
        let kx = sgn(w.x) * ((nx - c) / vers).max(0.0).sqrt();
        Vector3::new(kx, sym(1, 0) / (2.0 * kx * vers), sym(0, 2) / (2.0 * kx * vers))
    } else if oy >= az {
        // eq. 2.7
        let ky = sgn(w.y) * ((oy - c) / vers).max(0.0).sqrt();
        Vector3::new(sym(1, 0) / (2.0 * ky * vers), ky, sym(2, 1) / (2.0 * ky * vers))
    } else {
        // eq. 2.8
        let kz = sgn(w.z) * ((az - c) / vers).max(0.0).sqrt();
        Vector3::new(sym(0, 2) / (2.0 * kz * vers), sym(2, 1) / (2.0 * kz * vers), kz)
    };
    AxisAngle {
        axis: k.normalize(),
        angle: theta,
    }
}

/// Why a matrix is not accepted as a rotation.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum RotationDefect {
    /// An entry is NaN or infinite.
    #[error("it contains a non-finite number")]
    NonFinite,
    /// `‖RᵀR − I‖_F` exceeds [`ROTATION_TOLERANCE`].
    #[error("its columns are not orthonormal (‖RᵀR − I‖ = {error:.3e}, tolerance {tolerance:e})", tolerance = ROTATION_TOLERANCE)]
    NotOrthonormal {
        /// `‖RᵀR − I‖_F`.
        error: f64,
    },
    /// Orthonormal, but the determinant is not +1.
    #[error("its determinant is {determinant:.6}, not +1 (a reflection, not a rotation)")]
    Reflection {
        /// det R.
        determinant: f64,
    },
}

/// Why a matrix is not accepted as a rotation, or `None` when it is one within [`ROTATION_TOLERANCE`].
pub(crate) fn rotation_defect(r: &Matrix3<f64>) -> Option<RotationDefect> {
    if r.iter().any(|x| !x.is_finite()) {
        return Some(RotationDefect::NonFinite);
    }
    let error = (r.transpose() * r - Matrix3::identity()).norm();
    if error > ROTATION_TOLERANCE {
        return Some(RotationDefect::NotOrthonormal { error });
    }
    let determinant = r.determinant();
    if (determinant - 1.0).abs() > ROTATION_TOLERANCE {
        return Some(RotationDefect::Reflection { determinant });
    }
    None
}

/// The rotation `exp([v]×)`: `angle = |v|` about `v / |v|`.
pub fn exp_rotation(v: &Vector3<f64>) -> Matrix3<f64> {
    let angle = v.norm();
    if angle == 0.0 {
        Matrix3::identity()
    } else {
        rot(&(v / angle), angle)
    }
}

/// The rotation vector log(R), in [0, π] about its axis (eq. 2.5–2.8).
pub fn log_rotation(r: &Matrix3<f64>) -> Vector3<f64> {
    let aa = axis_angle(r);
    aa.axis * aa.angle
}

/// The most sweeps an eigen or singular value decomposition may take. nalgebra's `new` iterates
/// until convergence, which a NaN or an overflow never reaches: a solve would hang. Well-posed
/// matrices of our sizes converge in tens.
pub const MAX_SWEEPS: usize = 1000;
// (The tolerances passed with it are nalgebra's own defaults: ε for eigen, 5ε for SVD.)

/// `m` made safe to decompose: `None` when it has a non-finite entry, and entries below 1e-150 of
/// its largest set to zero. nalgebra's SVD squares entries in its Givens rotations; subnormal
/// squares made a singular value NaN, which its sort then panicked on (found by fuzzing `calibrate`).
pub fn conditioned<const R: usize, const C: usize>(
    m: nalgebra::SMatrix<f64, R, C>,
) -> Option<nalgebra::SMatrix<f64, R, C>> {
    let scale = m.amax();
    if !scale.is_finite() {
        return None;
    }
    let floor = scale * 1e-150;
    Some(m.map(|x| if x.abs() < floor { 0.0 } else { x }))
}

/// The rotation nearest to `m` in the Frobenius norm (SVD projection onto SO(3), det +1), or `None`
/// when `m` is not finite or its decomposition does not converge.
pub fn nearest_rotation(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let svd = nalgebra::SVD::try_new(conditioned(*m)?, true, true, 5.0 * f64::EPSILON, MAX_SWEEPS)?;
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = (u * v_t).determinant().signum();
    Some(u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * v_t)
}

/// [`nearest_rotation`], or the identity where there is none.
pub(crate) fn project_to_rotation(m: &Matrix3<f64>) -> Matrix3<f64> {
    nearest_rotation(m).unwrap_or_else(Matrix3::identity)
}

/// Whether `value` stands clearly above rounding noise relative to `scale` (false for NaN), as used to
/// decide the rank of small systems.
pub(crate) fn is_clearly_nonzero(value: f64, scale: f64) -> bool {
    value > 1e-12 * scale.abs().max(1e-300)
}

/// The rotation nearest to `m` after fixing the sign of its determinant: for a matrix known only up to
/// scale (a null vector of a linear system), `R ∝ m` with det R = +1.
pub(crate) fn project_scaled_to_rotation(m: &Matrix3<f64>) -> Matrix3<f64> {
    project_to_rotation(&(m * m.determinant().signum()))
}

/// The rotation R minimising `Σ wᵢ ‖aᵢ − R bᵢ‖²` (orthogonal Procrustes / Kabsch, by SVD), or `None`
/// when the vectors do not span a plane, which leaves R undetermined.
pub(crate) fn procrustes(pairs: impl Iterator<Item = (Vector3<f64>, Vector3<f64>, f64)>) -> Option<Matrix3<f64>> {
    let m = pairs.fold(Matrix3::zeros(), |m, (a, b, w)| m + w * a * b.transpose());
    let svd = nalgebra::SVD::try_new(conditioned(m)?, true, true, 5.0 * f64::EPSILON, MAX_SWEEPS)?;
    let mut s = svd.singular_values;
    s.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    if !is_clearly_nonzero(s[1], s[0]) {
        return None;
    }
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = (u * v_t).determinant().signum();
    Some(u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * v_t)
}

/// The unit quaternion (w, x, y, z) of an axis–angle, `(cos θ/2, sin θ/2 k)`: w ≥ 0 for θ ∈ [0, π], so
/// the quaternions of two rotations with equal angles and matching axes carry matching signs.
pub(crate) fn quaternion_of(aa: &AxisAngle) -> nalgebra::Quaternion<f64> {
    let (s, c) = (aa.angle / 2.0).sin_cos();
    nalgebra::Quaternion::new(c, s * aa.axis.x, s * aa.axis.y, s * aa.axis.z)
}

/// The rotation matrix of a (not necessarily unit) quaternion, normalised first.
pub(crate) fn rotation_of_quaternion(q: &nalgebra::Quaternion<f64>) -> Matrix3<f64> {
    *nalgebra::UnitQuaternion::from_quaternion(*q)
        .to_rotation_matrix()
        .matrix()
}

/// 4×4 matrices of quaternion multiplication in (w, x, y, z) order: `p q = left(p) q = right(q) p`.
pub(crate) fn quaternion_products(q: &nalgebra::Quaternion<f64>) -> (nalgebra::Matrix4<f64>, nalgebra::Matrix4<f64>) {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let left = nalgebra::Matrix4::new(w, -x, -y, -z, x, w, -z, y, y, z, w, -x, z, -y, x, w);
    let right = nalgebra::Matrix4::new(w, -x, -y, -z, x, w, z, -y, y, -z, w, x, z, y, -x, w);
    (left, right)
}

/// The angle of `r1ᵀ r2`, radians: how far apart two rotations are.
pub(crate) fn angle_between(r1: &Matrix3<f64>, r2: &Matrix3<f64>) -> f64 {
    angle(&(r1.transpose() * r2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::unit;
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Unit};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    /// Independent reference: nalgebra's own axis-angle constructor.
    fn reference(k: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
        *Rotation3::from_axis_angle(&Unit::new_normalize(*k), theta).matrix()
    }

    #[test]
    fn rot_matches_nalgebra() {
        let k = Vector3::new(0.3, -0.5, 0.8).normalize();
        for &t in &[0.0, 1e-8, 0.3, PI / 2.0, 2.5, PI - 1e-9, PI] {
            assert_relative_eq!(rot(&k, t), reference(&k, t), epsilon = 1e-15);
        }
    }

    #[test]
    fn recovers_axis_and_angle_at_both_ends() {
        let k = Vector3::new(0.3, -0.5, 0.8).normalize();
        for &t in &[1e-8, 1e-5, 0.3, PI / 2.0, 2.5, PI - 1e-6, PI - 1e-9] {
            let aa = axis_angle(&rot(&k, t));
            assert!((aa.angle - t).abs() <= 4e-16 * t.max(1.0), "θ = {t}: got {}", aa.angle);
            // The matrix itself carries only ~1e-16 absolute precision: the axis is known to ~1e-16/θ.
            let tol = (2e-16 / t).max(1e-14);
            assert!((aa.axis - k).norm() < tol, "θ = {t}: axis {:?}", aa.axis);
        }
    }

    #[test]
    fn naive_branch_formula_would_fail_near_zero() {
        // The paper's eq. 2.6a evaluated literally near θ = 0: shows why the skew form is used.
        let k = Vector3::new(0.3, -0.5, 0.8).normalize();
        let r = rot(&k, 1e-8);
        let c = (1e-8f64).cos();
        let naive = ((r[(2, 2)] - c) / (1.0 - c)).max(0.0).sqrt();
        assert!(
            (naive - k.z).abs() > 1e-3,
            "the naive formula happens to be accurate: {naive}"
        );
        assert!((axis_angle(&r).axis.z - k.z).abs() < 1e-7);
    }

    #[test]
    fn pi_has_one_axis() {
        let k = Vector3::new(0.3, -0.5, 0.8).normalize();
        // A half-turn built exactly symmetric (2kkᵀ − I), as Rot(k, π) and Rot(−k, π) are in exact
        // arithmetic; `rot` itself leaves sin(π) ≈ 1.2e-16 in the skew part, which picks a sign.
        let half_turn = |k: Vector3<f64>| 2.0 * k * k.transpose() - Matrix3::identity();
        let a = axis_angle(&half_turn(k));
        let b = axis_angle(&half_turn(-k));
        assert_eq!(a.angle, PI);
        assert_relative_eq!(a.axis, b.axis, epsilon = 1e-15);
        // The largest component is z; sgn(0) = +1 makes it positive.
        assert!(a.axis.z > 0.0);
        assert_relative_eq!(a.axis, k, epsilon = 1e-15);
    }

    #[test]
    fn identity_has_documented_axis() {
        let a = axis_angle(&Matrix3::identity());
        assert_eq!(a.angle, 0.0);
        assert_eq!(a.axis, IDENTITY_AXIS);
    }

    #[test]
    fn every_branch_is_taken_and_correct() {
        for k in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::y(),
            -Vector3::z(),
        ] {
            for &t in &[2.0, PI - 1e-9] {
                let aa = axis_angle(&rot(&k, t));
                assert_relative_eq!(aa.axis, k, epsilon = 1e-12);
                assert_relative_eq!(aa.angle, t, epsilon = 1e-15);
            }
        }
    }

    #[test]
    fn rejects_non_rotations() {
        assert!(rotation_defect(&Matrix3::identity()).is_none());
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert!(matches!(
            rotation_defect(&reflection),
            Some(RotationDefect::Reflection { determinant }) if (determinant + 1.0).abs() < 1e-15
        ));
        let stretched = rotation_defect(&(Matrix3::identity() * 1.01)).unwrap();
        assert!(matches!(stretched, RotationDefect::NotOrthonormal { .. }));
        assert!(stretched.to_string().contains("orthonormal"), "{stretched}");
        let mut nan = Matrix3::identity();
        nan[(0, 1)] = f64::NAN;
        assert_eq!(rotation_defect(&nan), Some(RotationDefect::NonFinite));
    }

    #[test]
    fn quaternion_product_matrices_match_nalgebra() {
        let p = nalgebra::Quaternion::new(0.3, -0.2, 0.9, 0.1);
        let q = nalgebra::Quaternion::new(-0.5, 0.4, 0.2, 0.7);
        let as_vec = |q: nalgebra::Quaternion<f64>| nalgebra::Vector4::new(q.w, q.i, q.j, q.k);
        let (lp, _) = quaternion_products(&p);
        let (_, rq) = quaternion_products(&q);
        assert_relative_eq!(lp * as_vec(q), as_vec(p * q), epsilon = 1e-15);
        assert_relative_eq!(rq * as_vec(p), as_vec(p * q), epsilon = 1e-15);
        let aa = AxisAngle {
            axis: Vector3::new(0.0, 0.6, 0.8),
            angle: 2.0,
        };
        assert_relative_eq!(
            rotation_of_quaternion(&quaternion_of(&aa)),
            rot(&aa.axis, aa.angle),
            epsilon = 1e-15
        );
    }

    #[test]
    fn procrustes_recovers_a_rotation() {
        let r = rot(&Vector3::new(1.0, -2.0, 0.5).normalize(), 2.9);
        let bs = [Vector3::x(), Vector3::new(0.3, 1.0, 0.0), Vector3::new(0.0, 0.2, 1.0)];
        let got = procrustes(bs.iter().map(|b| (r * b, *b, 1.0))).unwrap();
        assert_relative_eq!(got, r, epsilon = 1e-14);
        assert!(procrustes([(Vector3::x(), Vector3::y(), 1.0)].into_iter()).is_none());
    }

    #[test]
    fn projection_is_nearest_rotation() {
        let r = rot(&Vector3::new(1.0, 2.0, 3.0).normalize(), 1.0);
        let noisy = r + Matrix3::new(1e-3, 0.0, 0.0, 0.0, -1e-3, 0.0, 0.0, 0.0, 2e-3);
        let p = project_to_rotation(&noisy);
        assert!(rotation_defect(&p).is_none());
        assert!(angle_between(&p, &r) < 3e-3);
        assert_relative_eq!(project_to_rotation(&r), r, epsilon = 1e-14);
    }

    /// Exp and log invert each other, and exp is eq. 2.2 about the normalised vector.
    #[test]
    fn exp_and_log_invert_each_other() {
        for v in [
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1e-9, 0.0, 0.0),
            Vector3::new(0.0, 3.0, 0.1),
        ] {
            assert_relative_eq!(log_rotation(&exp_rotation(&v)), v, epsilon = 1e-13);
            assert_relative_eq!(exp_rotation(&v), reference(&v, v.norm()), epsilon = 1e-15);
        }
        assert_eq!(exp_rotation(&Vector3::zeros()), Matrix3::identity());
    }

    proptest! {
        #[test]
        fn rot_is_nalgebras_axis_angle(k in unit(), theta in 0.0..PI) {
            // Two roundings of entries up to 1 apart: a few ulps (2.2e-16 each), not one.
            prop_assert!((rot(&k, theta) - reference(&k, theta)).abs().max() < 4e-15);
        }

        #[test]
        fn axis_angle_inverts_rot(k in unit(), theta in prop_oneof![0.0..PI, 0.0..1e-6, (PI - 1e-6)..PI]) {
            let aa = axis_angle(&rot(&k, theta));
            prop_assert!((aa.angle - theta).abs() < 1e-15);
            // At θ the matrix determines its axis to about 1e-16/sin θ; near π only up to sign; at
            // θ = 0 not at all (the identity has every axis; `identity_has_documented_axis` checks
            // which one is returned).
            if theta > 0.0 {
                let tol = (4e-16 / theta.sin()).max(1e-14);
                let err = if theta > PI / 2.0 { (aa.axis - k).norm().min((aa.axis + k).norm()) } else { (aa.axis - k).norm() };
                prop_assert!(err < tol.min(1.0), "θ = {theta}: error {err:e}");
            }
            prop_assert!((rot(&aa.axis, aa.angle) - rot(&k, theta)).abs().max() < 1e-15);
        }
    }

    /// Decompositions of non-finite matrices end (nalgebra's own `new` has no bound on its
    /// sweeps), and give no rotation for them.
    #[test]
    fn decompositions_of_non_finite_matrices_end() {
        let pairs = [
            (Vector3::new(f64::NAN, 0.0, 1.0), Vector3::x(), 1.0),
            (Vector3::y(), Vector3::z(), 1.0),
        ];
        assert!(procrustes(pairs.into_iter()).is_none_or(|r| r.iter().any(|v| !v.is_finite())));
        let huge = Matrix3::from_element(1e300) * 1e300;
        let r = project_to_rotation(&huge);
        assert!(r == Matrix3::identity() || r.iter().any(|v| !v.is_finite()));
    }
}
