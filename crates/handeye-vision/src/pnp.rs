//! The pose of a planar board in the camera, `sensor_T_target`, from its corners' pixels: a closed form
//! from the homography of the undistorted corners (Zhang's decomposition, H ∝ [r₁ r₂ t]), then
//! Levenberg–Marquardt on the reprojection error in pixels, what `cv2.solvePnP` (iterative) minimizes.

use crate::camera::Camera;
use crate::homography;
use handeye::geometry::{Transform, exp_rotation, nearest_rotation, skew};
use handeye::lm::{self, Dense, LmOptions, Loss, Robust};
use nalgebra::{DMatrix, DVector, Matrix3, Vector2, Vector3};

/// The board pose from the homography of (x, y) on the board to undistorted normalized coordinates.
pub(crate) fn pose_from_homography(h: &Matrix3<f64>) -> Option<Transform> {
    let (h1, h2, h3) = (h.column(0), h.column(1), h.column(2));
    let lambda = 2.0 / (h1.norm() + h2.norm());
    // The board is in front of the camera: t_z > 0.
    let sign = if h3[2] < 0.0 { -1.0 } else { 1.0 };
    let r1: Vector3<f64> = h1 * lambda * sign;
    let r2: Vector3<f64> = h2 * lambda * sign;
    let r = nearest_rotation(&Matrix3::from_columns(&[r1, r2, r1.cross(&r2)]))?;
    Some(Transform::new(r, h3 * lambda * sign))
}

/// A board pose fit to pixels.
pub(crate) struct PoseProblem<'a> {
    pub(crate) camera: &'a Camera,
    pub(crate) object: &'a [Vector3<f64>],
    pub(crate) pixels: &'a [Vector2<f64>],
}

impl Dense for PoseProblem<'_> {
    type State = Transform;
    const BLOCK: usize = 2;

    fn evaluate(&self, t: &Transform, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let n = self.object.len();
        let mut r = DVector::zeros(2 * n);
        let mut j = DMatrix::zeros(if jacobian { 2 * n } else { 0 }, 6);
        for (i, (o, px)) in self.object.iter().zip(self.pixels).enumerate() {
            let p = t.rotation * o + t.translation;
            let proj = self.camera.project_with_jacobians(&p)?;
            r.fixed_rows_mut::<2>(2 * i).copy_from(&(proj.pixel - px));
            if jacobian {
                // p = exp([ω]×) R o + t + τ: ∂p/∂ω = −[p − t]×, ∂p/∂τ = I.
                j.view_mut((2 * i, 0), (2, 3))
                    .copy_from(&(proj.d_point * -skew(&(p - t.translation))));
                j.view_mut((2 * i, 3), (2, 3)).copy_from(&proj.d_point);
            }
        }
        Some((r, j))
    }

    fn retract(&self, t: &Transform, d: &DVector<f64>) -> Transform {
        let w = Vector3::new(d[0], d[1], d[2]);
        let dt = Vector3::new(d[3], d[4], d[5]);
        let e = exp_rotation(&w);
        Transform::new(e * t.rotation, t.translation + dt)
    }
}

/// The pose `sensor_T_target` of board points `object` seen at `pixels`, and the RMS reprojection
/// error in pixels; `None` when fewer than four points or the fit fails.
pub fn solve_pnp(camera: &Camera, object: &[Vector3<f64>], pixels: &[Vector2<f64>]) -> Option<(Transform, f64)> {
    if object.len() != pixels.len() || object.len() < 4 || object.iter().any(|o| o.z.abs() > 1e-12) {
        return None;
    }
    let plane: Vec<Vector2<f64>> = object.iter().map(|o| Vector2::new(o.x, o.y)).collect();
    let undistorted: Vec<Vector2<f64>> = pixels.iter().map(|p| camera.undistort(p)).collect();
    let start = pose_from_homography(&homography::fit(&plane, &undistorted)?)?;
    let problem = PoseProblem { camera, object, pixels };
    let fit = lm::minimize(
        &Robust {
            problem: &problem,
            loss: Loss::Squared,
        },
        start,
        &LmOptions::PIXELS,
    );
    let cost = fit.cost();
    cost.is_finite()
        .then(|| (fit.state, (cost / object.len() as f64).sqrt()))
}

/// The covariance of a board pose found from its corners' pixels, each pixel coordinate with noise
/// σ `sigma_px`: σ² (JᵀJ)⁻¹, order (δ, ε) with `R ← exp([δ]×) R`, `t ← t + ε` (as
/// [`handeye::Sighting::pose_covariance`] takes it); `None` when fewer than four corners or singular.
pub fn pose_covariance(
    camera: &Camera,
    pose: &Transform,
    object: &[Vector3<f64>],
    pixels: &[Vector2<f64>],
    sigma_px: f64,
) -> Option<nalgebra::Matrix6<f64>> {
    if object.len() < 4 || object.len() != pixels.len() || !sigma_px.is_finite() {
        return None;
    }
    let (_, j) = PoseProblem { camera, object, pixels }.evaluate(pose, true)?;
    let jtj: nalgebra::Matrix6<f64> = (j.transpose() * &j).fixed_view::<6, 6>(0, 0).into();
    jtj.try_inverse().map(|c| c * sigma_px.powi(2))
}

/// The pixel noise σ per coordinate a pose's residuals show, `sqrt(Σ r² / (2n − 6))`, pixels.
pub fn pixel_sigma(camera: &Camera, pose: &Transform, object: &[Vector3<f64>], pixels: &[Vector2<f64>]) -> Option<f64> {
    if object.len() < 4 || object.len() != pixels.len() {
        return None;
    }
    let (r, _) = PoseProblem { camera, object, pixels }.evaluate(pose, false)?;
    Some((r.norm_squared() / (2 * object.len() - 6) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn camera() -> Camera {
        Camera {
            distortion: [-0.26, -0.04, 0.0018, -0.0003, 0.24],
            ..Camera::pinhole(640, 480, 536.0, 535.0, 342.0, 235.0)
        }
    }

    /// Known poses come back exactly from exact pixels, and to the noise level from noisy ones.
    #[test]
    fn recovers_known_poses() {
        let cam = camera();
        let object: Vec<Vector3<f64>> = (0..54)
            .map(|k| Vector3::new((k % 9) as f64 * 0.025, (k / 9) as f64 * 0.025, 0.0))
            .collect();
        for (w, t) in [
            (Vector3::new(0.2, -0.3, 0.1), Vector3::new(-0.08, -0.05, 0.45)),
            (Vector3::new(-0.5, 0.4, 2.8), Vector3::new(0.05, -0.1, 0.6)),
            (Vector3::new(2.9, 0.1, -0.2), Vector3::new(-0.1, 0.02, 0.5)),
        ] {
            let truth = Transform::new(exp_rotation(&w), t);
            let pixels: Vec<Vector2<f64>> = object
                .iter()
                .map(|o| cam.project(&(truth.rotation * o + truth.translation)).unwrap())
                .collect();
            let (got, rms) = solve_pnp(&cam, &object, &pixels).unwrap();
            assert!(rms < 1e-9, "{rms}");
            assert_relative_eq!(got.to_matrix(), truth.to_matrix(), epsilon = 1e-9);
        }
        assert!(solve_pnp(&cam, &object[..3], &[Vector2::zeros(); 3]).is_none());
    }

    /// The pose covariance against the spread of poses fit to noisy pixels.
    #[test]
    fn the_pose_covariance_is_the_spread_of_fits() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let cam = camera();
        let object: Vec<Vector3<f64>> = (0..54)
            .map(|k| Vector3::new((k % 9) as f64 * 0.025, (k / 9) as f64 * 0.025, 0.0))
            .collect();
        let truth = Transform::new(
            exp_rotation(&Vector3::new(0.2, -0.3, 0.1)),
            Vector3::new(-0.08, -0.05, 0.45),
        );
        let exact: Vec<Vector2<f64>> = object
            .iter()
            .map(|o| cam.project(&(truth.rotation * o + truth.translation)).unwrap())
            .collect();
        let predicted = pose_covariance(&cam, &truth, &object, &exact, 0.5).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let g = Normal::new(0.0, 0.5).unwrap();
        let n = 2000;
        let mut sum = nalgebra::Matrix6::zeros();
        let mut sigmas = 0.0;
        for _ in 0..n {
            let pixels: Vec<Vector2<f64>> = exact
                .iter()
                .map(|p| p + Vector2::new(g.sample(&mut rng), g.sample(&mut rng)))
                .collect();
            let (got, _) = solve_pnp(&cam, &object, &pixels).unwrap();
            let w = handeye::geometry::log_rotation(&(got.rotation * truth.rotation.transpose()));
            let e = nalgebra::Vector6::new(w.x, w.y, w.z, 0.0, 0.0, 0.0)
                + nalgebra::Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0) * (got.translation.x - truth.translation.x)
                + nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0) * (got.translation.y - truth.translation.y)
                + nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0) * (got.translation.z - truth.translation.z);
            sum += e * e.transpose();
            sigmas += pixel_sigma(&cam, &got, &object, &pixels).unwrap();
        }
        let spread = sum / n as f64;
        for i in 0..6 {
            let (p, s) = (predicted[(i, i)].sqrt(), spread[(i, i)].sqrt());
            assert!((p / s - 1.0).abs() < 0.08, "axis {i}: predicted {p}, spread {s}");
        }
        assert!((sigmas / n as f64 / 0.5 - 1.0).abs() < 0.03);
    }
}
