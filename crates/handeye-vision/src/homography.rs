//! Plane-to-image homographies by the normalized direct linear transform (Hartley's normalization:
//! both point sets moved to their centroid and scaled to a mean distance of √2 before the SVD, which is
//! what makes the DLT well conditioned in pixel units).

use handeye::geometry::MAX_SWEEPS;
use nalgebra::{Matrix3, SMatrix, Vector2, Vector3};

/// The similarity that moves points to their centroid with mean distance √2.
fn normalizer(points: &[Vector2<f64>]) -> Option<Matrix3<f64>> {
    let n = points.len() as f64;
    let c = points.iter().fold(Vector2::zeros(), |s, p| s + p) / n;
    let mean = points.iter().map(|p| (p - c).norm()).sum::<f64>() / n;
    if !(mean > 0.0 && mean.is_finite()) {
        return None;
    }
    let s = std::f64::consts::SQRT_2 / mean;
    Some(Matrix3::new(s, 0.0, -s * c.x, 0.0, s, -s * c.y, 0.0, 0.0, 1.0))
}

fn apply_matrix(m: &Matrix3<f64>, p: &Vector2<f64>) -> Vector2<f64> {
    let q = m * Vector3::new(p.x, p.y, 1.0);
    Vector2::new(q.x / q.z, q.y / q.z)
}

/// H with `dst ≈ H src` (in homogeneous coordinates), from four or more correspondences; `None` when
/// they are degenerate (collinear, coincident).
pub(crate) fn fit(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Option<Matrix3<f64>> {
    if src.len() != dst.len() || src.len() < 4 {
        return None;
    }
    let (ns, nd) = (normalizer(src)?, normalizer(dst)?);
    let mut ata = SMatrix::<f64, 9, 9>::zeros();
    for (s, d) in src.iter().zip(dst) {
        let (s, d) = (apply_matrix(&ns, s), apply_matrix(&nd, d));
        let rows = [
            [-s.x, -s.y, -1.0, 0.0, 0.0, 0.0, d.x * s.x, d.x * s.y, d.x],
            [0.0, 0.0, 0.0, -s.x, -s.y, -1.0, d.y * s.x, d.y * s.y, d.y],
        ];
        for r in rows {
            let v = SMatrix::<f64, 9, 1>::from_row_slice(&r);
            ata += v * v.transpose();
        }
    }
    let eig = nalgebra::SymmetricEigen::try_new(ata, f64::EPSILON, MAX_SWEEPS)?;
    let mut order: Vec<usize> = (0..9).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    // A second (near-)zero eigenvalue: the points do not pin H down.
    if eig.eigenvalues[order[1]] <= 1e-12 * eig.eigenvalues[order[8]].abs() {
        return None;
    }
    let h = eig.eigenvectors.column(order[0]);
    let hn = Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
    let h = nd.try_inverse()? * hn * ns;
    let scale = h[(2, 2)];
    (scale.abs() > 1e-300 && h.iter().all(|v| v.is_finite())).then(|| h / scale)
}

/// `H p` in inhomogeneous coordinates.
pub(crate) fn apply(h: &Matrix3<f64>, p: &Vector2<f64>) -> Vector2<f64> {
    apply_matrix(h, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn recovers_an_exact_homography_and_refuses_collinear_points() {
        let h = Matrix3::new(520.0, 12.0, 300.0, -8.0, 515.0, 220.0, 0.05, -0.02, 1.0);
        let src: Vec<Vector2<f64>> = (0..20)
            .map(|k| Vector2::new((k % 5) as f64 * 0.03, (k / 5) as f64 * 0.03))
            .collect();
        let dst: Vec<Vector2<f64>> = src.iter().map(|p| apply(&h, p)).collect();
        let got = fit(&src, &dst).unwrap();
        assert_relative_eq!(got, h, epsilon = 1e-6, max_relative = 1e-9);
        let line: Vec<Vector2<f64>> = (0..6).map(|k| Vector2::new(k as f64, 2.0 * k as f64)).collect();
        assert!(fit(&line, &line).is_none());
    }
}
