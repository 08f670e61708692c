//! Homogeneous transforms (eq. 2.1), kept as a rotation matrix and a translation vector.
//!
//! `a_T_b` maps points in frame b into frame a: `p_a = R p_b + t`.

use crate::rotation::{self, RotationDefect, project_to_rotation, rotation_defect};
use nalgebra::{Matrix3, Matrix4, Quaternion, Rotation3, UnitQuaternion, Vector3};
use std::ops::Mul;
use thiserror::Error;

/// How far a quaternion's norm may be from 1 before it is refused rather than normalised.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// A quaternion too far from unit length to be taken for a rotation.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("quaternion has norm {norm}, more than {tolerance} away from 1", tolerance = QUATERNION_NORM_TOLERANCE)]
pub struct QuaternionNormError {
    /// Its Euclidean norm.
    pub norm: f64,
}

/// A rigid transform: rotation `R` (3×3, orthonormal, det +1) and translation `t` (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// The rotational submatrix `[n o a]`.
    pub rotation: Matrix3<f64>,
    /// The translation `p`, metres.
    pub translation: Vector3<f64>,
}

impl Transform {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A transform from its parts; the rotation is taken as given (see [`Transform::checked`]).
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self { rotation, translation }
    }

    /// A transform from its parts, if `rotation` is a rotation matrix to within
    /// [`rotation::ROTATION_TOLERANCE`] (orthonormal, determinant +1).
    pub fn checked(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Result<Self, RotationDefect> {
        match rotation_defect(&rotation) {
            None => Ok(Self::new(rotation, translation)),
            Some(defect) => Err(defect),
        }
    }

    /// A transform from a translation and a quaternion `[w, x, y, z]`. A quaternion whose norm is within
    /// [`QUATERNION_NORM_TOLERANCE`] of 1 is normalised; one farther away is an error, since it is more
    /// likely a mistyped or mis-ordered value than a rounding error.
    pub fn from_quaternion(translation: Vector3<f64>, wxyz: [f64; 4]) -> Result<Self, QuaternionNormError> {
        let q = Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
        let norm = q.norm();
        if !norm.is_finite() || (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(QuaternionNormError { norm });
        }
        let r = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
        Ok(Self {
            rotation: *r.matrix(),
            translation,
        })
    }

    /// The rotation as a unit quaternion `[w, x, y, z]` with `w ≥ 0`.
    pub fn quaternion_wxyz(&self) -> [f64; 4] {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.rotation));
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.w, s * q.i, s * q.j, s * q.k]
    }

    /// The 4×4 homogeneous matrix.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// From a 4×4 homogeneous matrix; the bottom row is ignored.
    pub fn from_matrix(m: &Matrix4<f64>) -> Self {
        Self {
            rotation: m.fixed_view::<3, 3>(0, 0).into(),
            translation: m.fixed_view::<3, 1>(0, 3).into(),
        }
    }

    /// The inverse transform `b_T_a` of `a_T_b`.
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point of frame b into frame a.
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Rotation angle between two transforms, radians.
    pub fn rotation_distance(&self, other: &Self) -> f64 {
        rotation::angle_between(&self.rotation, &other.rotation)
    }

    /// Translation distance between two transforms, metres.
    pub fn translation_distance(&self, other: &Self) -> f64 {
        (self.translation - other.translation).norm()
    }

    /// The mean of several transforms: the chordal mean of the rotations (SVD projection of their sum)
    /// and the arithmetic mean of the translations. `None` for an empty slice.
    pub fn mean(transforms: &[Transform]) -> Option<Self> {
        if transforms.is_empty() {
            return None;
        }
        let (r, t) = transforms
            .iter()
            .fold((Matrix3::zeros(), Vector3::zeros()), |(r, t), x| {
                (r + x.rotation, t + x.translation)
            });
        Some(Self {
            rotation: project_to_rotation(&r),
            translation: t / transforms.len() as f64,
        })
    }
}

impl Mul for Transform {
    type Output = Transform;
    /// Composition: `a_T_b * b_T_c = a_T_c`.
    fn mul(self, rhs: Transform) -> Transform {
        Transform {
            rotation: self.rotation * rhs.rotation,
            translation: self.rotation * rhs.translation + self.translation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sample() -> Transform {
        Transform::from_quaternion(Vector3::new(0.1, -0.2, 0.3), [0.5, 0.5, -0.5, 0.5]).unwrap()
    }

    #[test]
    fn composition_matches_4x4_product() {
        let a = sample();
        let b = Transform::new(crate::rotation::rot(&Vector3::y(), 0.4), Vector3::new(1.0, 2.0, 3.0));
        assert_relative_eq!((a * b).to_matrix(), a.to_matrix() * b.to_matrix(), epsilon = 1e-15);
        assert_relative_eq!((a * a.inverse()).to_matrix(), Matrix4::identity(), epsilon = 1e-15);
    }

    #[test]
    fn quaternion_round_trip_and_sign() {
        let t = sample();
        let q = t.quaternion_wxyz();
        assert!(q[0] >= 0.0);
        let back = Transform::from_quaternion(t.translation, q).unwrap();
        assert_relative_eq!(back.rotation, t.rotation, epsilon = 1e-15);
        let neg = Transform::from_quaternion(t.translation, [-0.5, -0.5, 0.5, -0.5]).unwrap();
        assert_eq!(neg.quaternion_wxyz(), q);
    }

    #[test]
    fn quaternion_norm_tolerance() {
        let z = Vector3::zeros();
        assert!(Transform::from_quaternion(z, [1.0 + 0.9e-6, 0.0, 0.0, 0.0]).is_ok());
        let err = Transform::from_quaternion(z, [1.0 + 2e-6, 0.0, 0.0, 0.0]).unwrap_err();
        assert!((err.norm - (1.0 + 2e-6)).abs() < 1e-15);
        assert_eq!(
            err.to_string(),
            format!("quaternion has norm {}, more than 0.000001 away from 1", 1.0 + 2e-6)
        );
        assert!(Transform::from_quaternion(z, [f64::NAN, 0.0, 0.0, 0.0]).is_err());
    }

    #[test]
    fn checked_refuses_what_is_not_a_rotation() {
        let t = Vector3::new(1.0, 2.0, 3.0);
        assert_eq!(
            Transform::checked(Matrix3::identity(), t),
            Ok(Transform::new(Matrix3::identity(), t))
        );
        let flip = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        assert!(matches!(
            Transform::checked(flip, t),
            Err(RotationDefect::Reflection { .. })
        ));
    }

    #[test]
    fn matrix_round_trip() {
        let t = sample();
        assert_eq!(Transform::from_matrix(&t.to_matrix()), t);
    }
}
