//! Theorem 4 of Shiu & Ahmad: two motions determine X uniquely iff their rotation axes k_A1, k_A2 are
//! neither parallel nor antiparallel. The measure is det(C′ᵀC′) of eq. 4.13, whose closed form is
//! eq. 4.14: `4 sin²θ₁₂ (sin²θ₁₂ − 4)(k₁·k₂ + 1)(k₁·k₂ − 1)`.
//!
//! For n motions we report the pair of axes farthest from parallel: the largest angle between two
//! axes, taken as lines (so in [0°, 90°]; antiparallel counts as parallel), and det(C′ᵀC′) of that pair.
//! Up to [`EXACT_SEARCH_LIMIT`] axes every pair is compared. Beyond that the search starts from the axis
//! nearest the principal direction of `Σ k kᵀ` and alternates to the farthest axis three times; this
//! finds at least half the true largest angle (the farthest point from any point is at least half the
//! diameter away) and in practice the largest.

use crate::linear::two_family_system;
use nalgebra::{Matrix3, SMatrix, SymmetricEigen, Vector3};

/// Axes closer than this (degrees) count as parallel: X is then not unique and no answer is given.
pub const PARALLEL_AXES_DEG: f64 = 0.5;

/// Axes closer than this (degrees) are solved, with a warning that X is poorly determined.
pub const NEAR_PARALLEL_AXES_DEG: f64 = 5.0;

/// Above this many axes the farthest pair is searched for, not found by comparing every pair.
pub(crate) const EXACT_SEARCH_LIMIT: usize = 3000;

/// How well a set of motion axes determines X.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uniqueness {
    /// The largest angle between two axes, as lines, radians in [0, π/2].
    pub largest_axis_angle: f64,
    /// Indices (into the axes given) of the pair with that angle.
    pub best_pair: (usize, usize),
    /// det(C′ᵀC′) of eq. 4.13 for that pair; 0 for parallel axes, at most 4·1·3 = 12.
    pub det_ctc: f64,
    /// The principal direction of all axes (unit, largest component positive): the common axis when
    /// they are parallel.
    pub principal_axis: Vector3<f64>,
}

impl Uniqueness {
    /// Are all axes parallel (Theorem 4 fails)?
    pub fn is_parallel(&self) -> bool {
        self.largest_axis_angle.to_degrees() < PARALLEL_AXES_DEG
    }

    /// Are the axes so close to parallel that X is poorly determined?
    pub fn is_near_parallel(&self) -> bool {
        self.largest_axis_angle.to_degrees() < NEAR_PARALLEL_AXES_DEG
    }
}

/// C′ of eq. 4.13: eq. 4.5 with both particular solutions the identity. (Eq. 4.13 as printed is the
/// negative of that, which leaves C′ᵀC′ unchanged; its row 5 right-hand side `ky₂ − ky₁` is a misprint
/// of `ky₂² − ky₁²`.)
pub(crate) fn reduced_system(k1: &Vector3<f64>, k2: &Vector3<f64>) -> SMatrix<f64, 9, 4> {
    let id = Matrix3::identity();
    -two_family_system([k1, k2], [&id, &id]).0
}

/// det(C′ᵀC′) computed from the matrix of eq. 4.13.
pub(crate) fn det_ctc(k1: &Vector3<f64>, k2: &Vector3<f64>) -> f64 {
    let c = reduced_system(k1, k2);
    (c.transpose() * c).determinant()
}

/// det(C′ᵀC′) by the closed form of eq. 4.14.
#[cfg(test)]
pub(crate) fn det_ctc_closed_form(k1: &Vector3<f64>, k2: &Vector3<f64>) -> f64 {
    let s2 = k1.cross(k2).norm_squared();
    let d = k1.dot(k2);
    4.0 * s2 * (s2 - 4.0) * (d + 1.0) * (d - 1.0)
}

/// The angle between two axes taken as lines, radians in [0, π/2].
pub(crate) fn line_angle(k1: &Vector3<f64>, k2: &Vector3<f64>) -> f64 {
    k1.cross(k2).norm().atan2(k1.dot(k2).abs())
}

fn principal_direction(axes: &[Vector3<f64>]) -> Vector3<f64> {
    let scatter = axes.iter().fold(Matrix3::zeros(), |s, k| s + k * k.transpose());
    let Some(eig) = SymmetricEigen::try_new(scatter, f64::EPSILON, crate::rotation::MAX_SWEEPS) else {
        return Vector3::z();
    };
    let i = eig.eigenvalues.imax();
    let v: Vector3<f64> = eig.eigenvectors.column(i).into();
    let big = v.iamax();
    if v[big] < 0.0 { -v } else { v }
}

fn farthest_from(axes: &[Vector3<f64>], from: usize) -> (usize, f64) {
    axes.iter()
        .enumerate()
        .map(|(j, k)| (j, line_angle(&axes[from], k)))
        .fold((from, 0.0), |best, c| if c.1 > best.1 { c } else { best })
}

/// Theorem 4's measure for a set of unit axes; `None` for an empty set.
pub(crate) fn assess(axes: &[Vector3<f64>]) -> Option<Uniqueness> {
    if axes.is_empty() {
        return None;
    }
    let principal_axis = principal_direction(axes);
    let mut best = ((0, 0), 0.0);
    if axes.len() <= EXACT_SEARCH_LIMIT {
        // |k₁ × k₂|² orders pairs as their line angle does, at a fraction of the cost of the angle.
        let mut best_sin2 = -1.0;
        for i in 0..axes.len() {
            for j in i + 1..axes.len() {
                let s2 = axes[i].cross(&axes[j]).norm_squared();
                if s2 > best_sin2 {
                    best_sin2 = s2;
                    best.0 = (i, j);
                }
            }
        }
        best.1 = line_angle(&axes[best.0.0], &axes[best.0.1]);
    } else {
        let mut from = axes
            .iter()
            .enumerate()
            .map(|(i, k)| (i, k.dot(&principal_axis).abs()))
            .fold((0, -1.0), |b, c| if c.1 > b.1 { c } else { b })
            .0;
        for _ in 0..3 {
            let (to, a) = farthest_from(axes, from);
            if a > best.1 {
                best = ((from.min(to), from.max(to)), a);
            }
            from = to;
        }
    }
    let (i, j) = best.0;
    Some(Uniqueness {
        largest_axis_angle: best.1,
        best_pair: best.0,
        det_ctc: det_ctc(&axes[i], &axes[j]),
        principal_axis,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::unit;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// Eq. 4.13 typed out entry by entry from the paper (row 5 right-hand side corrected).
    fn printed_4_13(k1: &Vector3<f64>, k2: &Vector3<f64>) -> SMatrix<f64, 9, 4> {
        let (x1, y1, z1, x2, y2, z2) = (k1.x, k1.y, k1.z, k2.x, k2.y, k2.z);
        SMatrix::<f64, 9, 4>::from_row_slice(&[
            1.0 - x1 * x1,
            0.0,
            x2 * x2 - 1.0,
            0.0,
            -x1 * y1,
            -z1,
            x2 * y2,
            z2,
            -x1 * z1,
            y1,
            x2 * z2,
            -y2,
            -x1 * y1,
            z1,
            x2 * y2,
            -z2,
            1.0 - y1 * y1,
            0.0,
            y2 * y2 - 1.0,
            0.0,
            -y1 * z1,
            -x1,
            y2 * z2,
            x2,
            -x1 * z1,
            -y1,
            x2 * z2,
            y2,
            -y1 * z1,
            x1,
            y2 * z2,
            -x2,
            1.0 - z1 * z1,
            0.0,
            z2 * z2 - 1.0,
            0.0,
        ])
    }

    #[test]
    fn reduced_system_is_eq_4_13() {
        let k1 = Vector3::new(0.2, -0.7, 0.5).normalize();
        let k2 = Vector3::new(0.9, 0.1, -0.3).normalize();
        assert_relative_eq!(reduced_system(&k1, &k2), printed_4_13(&k1, &k2), epsilon = 1e-15);
    }

    #[test]
    fn determinant_matches_closed_form_4_14() {
        for (a, b) in [
            (Vector3::new(0.2, -0.7, 0.5), Vector3::new(0.9, 0.1, -0.3)),
            (Vector3::x(), Vector3::y()),
            (Vector3::new(1.0, 1.0, 0.0), Vector3::new(1.0, 1.01, 0.0)),
            (Vector3::z(), -Vector3::z()),
        ] {
            let (k1, k2) = (a.normalize(), b.normalize());
            let numeric = det_ctc(&k1, &k2);
            assert_relative_eq!(
                numeric,
                det_ctc_closed_form(&k1, &k2),
                epsilon = 1e-12,
                max_relative = 1e-9
            );
        }
        // Perpendicular axes: sin² = 1, k1·k2 = 0 → 4·1·(−3)·1·(−1) = 12.
        assert_relative_eq!(det_ctc(&Vector3::x(), &Vector3::y()), 12.0, epsilon = 1e-12);
        assert_relative_eq!(det_ctc(&Vector3::z(), &-Vector3::z()), 0.0, epsilon = 1e-12);
    }

    #[test]
    fn finds_the_farthest_pair_and_treats_antiparallel_as_parallel() {
        let axes = [
            Vector3::z(),
            -Vector3::z(),
            Vector3::new(0.0, 0.1, 1.0).normalize(),
            Vector3::new(0.3, 0.0, 1.0).normalize(),
        ];
        let u = assess(&axes).unwrap();
        assert_relative_eq!(u.largest_axis_angle, line_angle(&axes[2], &axes[3]), epsilon = 1e-15);
        assert_eq!(u.best_pair, (2, 3));
        let parallel = assess(&[Vector3::z(), -Vector3::z(), Vector3::z()]).unwrap();
        assert!(parallel.is_parallel());
        assert_relative_eq!(parallel.principal_axis, Vector3::z(), epsilon = 1e-12);
    }

    #[test]
    fn large_sets_are_searched_well() {
        // Axes spread within 10° of z, plus one at 60°.
        let mut axes: Vec<Vector3<f64>> = (0..5000)
            .map(|i| {
                let a = i as f64 * 0.7;
                Vector3::new(0.17 * a.cos(), 0.17 * a.sin(), 1.0).normalize()
            })
            .collect();
        axes.push(Vector3::new(1.0, 0.0, 0.6).normalize());
        let u = assess(&axes).unwrap();
        let exact = axes.iter().map(|k| line_angle(k, &axes[5000])).fold(0.0, f64::max);
        assert!(
            u.largest_axis_angle >= exact - 1e-12,
            "{} < {}",
            u.largest_axis_angle,
            exact
        );
    }

    proptest! {
        /// Theorem 4: det(C′ᵀC′) of the matrix equals the closed form of eq. 4.14.
        #[test]
        fn determinant_closed_form(k1 in unit(), k2 in unit()) {
            let numeric = det_ctc(&k1, &k2);
            let closed = det_ctc_closed_form(&k1, &k2);
            prop_assert!((numeric - closed).abs() < 1e-11 * closed.abs().max(1.0), "{numeric} vs {closed}");
            prop_assert!((-1e-12..=12.0 + 1e-9).contains(&numeric));
        }
    }
}
