//! Proptest strategies the unit tests share: unit vectors and rigid transforms.

use crate::rotation::rot;
use crate::transform::Transform;
use nalgebra::Vector3;
use proptest::prelude::*;

/// A unit vector, from a cube of directions away from the origin.
pub(crate) fn unit() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.01)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

/// A transform rotating by 0 to π about a unit axis, translating by up to 1 m per axis.
pub(crate) fn transform() -> impl Strategy<Value = Transform> {
    (
        unit(),
        0.0..std::f64::consts::PI,
        -1.0..1.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
    )
        .prop_map(|(k, a, x, y, z)| Transform::new(rot(&k, a), Vector3::new(x, y, z)))
}
