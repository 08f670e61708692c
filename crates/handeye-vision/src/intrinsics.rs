//! Intrinsic calibration from pictures of a planar board: Zhang's closed form from the homographies
//! (Z. Zhang, "A Flexible New Technique for Camera Calibration", PAMI 22(11), 2000: the constraints
//! h₁ᵀ B h₂ = 0 and h₁ᵀ B h₁ = h₂ᵀ B h₂ on B = K⁻ᵀ K⁻¹, with the skew dropped), the board poses from
//! K⁻¹ H, then Levenberg–Marquardt over the intrinsics, the distortion and every pose on the
//! reprojection error in pixels — what `cv2.calibrateCamera` minimizes, with the same options:
//! a fixed aspect ratio, no tangential distortion, no k3.

use crate::camera::Camera;
use crate::homography;
use crate::pnp::{PoseProblem, pose_from_homography};
use handeye::Transform;
use handeye::geometry::{MAX_SWEEPS, exp_rotation};
use handeye::lm::{self, Dense, LmOptions, Loss, Robust};
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, Vector2, Vector3};

/// Which intrinsics are estimated (OpenCV's `CALIB_FIX_ASPECT_RATIO`, `CALIB_ZERO_TANGENT_DIST`,
/// `CALIB_FIX_K3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CalibrationFlags {
    /// Keep fx / fy at 1.
    pub fix_aspect: bool,
    /// Keep p1 = p2 = 0.
    pub no_tangential: bool,
    /// Keep k3 = 0.
    pub no_k3: bool,
}

impl CalibrationFlags {
    /// The intrinsics that move, as indices into [`crate::PARAMETERS`]: f (fy standing for both under
    /// `fix_aspect`, else fx and fy), cx, cy, k1, k2, then p1, p2 and k3 unless held.
    pub(crate) fn free_parameters(&self) -> Vec<usize> {
        let mut f = if self.fix_aspect { vec![1] } else { vec![0, 1] };
        f.extend([2, 3, 4, 5]);
        if !self.no_tangential {
            f.extend([6, 7]);
        }
        if !self.no_k3 {
            f.push(8);
        }
        f
    }
}

/// One picture's corners: board points and their pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// Corner positions on the board, metres, z = 0.
    pub object: Vec<Vector3<f64>>,
    /// Their pixels.
    pub pixels: Vec<Vector2<f64>>,
}

/// An estimated camera with its uncertainty and fit.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraCalibration {
    /// The camera.
    pub camera: Camera,
    /// 1σ of each parameter in [`crate::PARAMETERS`] order; 0 for parameters held fixed.
    pub sigma: [f64; 9],
    /// Each view's board pose `sensor_T_target`.
    pub poses: Vec<Transform>,
    /// RMS reprojection error over all corners, pixels (OpenCV's `calibrateCamera` return value).
    pub rms: f64,
    /// Each view's RMS reprojection error, pixels.
    pub view_rms: Vec<f64>,
}

/// Why no camera came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// Zhang's closed form needs three views of the board at different tilts.
    #[error("{views} usable pictures; intrinsic calibration needs at least 3 of the board at different tilts")]
    TooFewViews {
        /// Views given.
        views: usize,
    },
    /// The homographies do not give a camera (the board seen square-on in every picture, say).
    #[error("the pictures do not determine the intrinsics (tilt the board in different directions)")]
    Degenerate,
    /// The refinement failed.
    #[error("the intrinsic refinement did not converge")]
    NotConverged,
}

/// Zhang's v_ij.
fn v(h: &Matrix3<f64>, i: usize, j: usize) -> SMatrix<f64, 6, 1> {
    let (a, b) = (h.column(i), h.column(j));
    SMatrix::<f64, 6, 1>::new(
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[1] * b[1],
        a[2] * b[0] + a[0] * b[2],
        a[2] * b[1] + a[1] * b[2],
        a[2] * b[2],
    )
}

/// K from the homographies by Zhang's closed form (skew dropped), or `None` when degenerate.
fn zhang(homographies: &[Matrix3<f64>]) -> Option<Matrix3<f64>> {
    let mut vtv = SMatrix::<f64, 6, 6>::zeros();
    for h in homographies {
        // Scale each H to unit norm so that every view weighs alike.
        let h = h / h.norm();
        for row in [v(&h, 0, 1), v(&h, 0, 0) - v(&h, 1, 1)] {
            vtv += row * row.transpose();
        }
    }
    let eig = nalgebra::SymmetricEigen::try_new(vtv, f64::EPSILON, MAX_SWEEPS)?;
    let b = eig.eigenvectors.column(eig.eigenvalues.imin());
    let (b11, b12, b22, b13, b23, b33) = (b[0], b[1], b[2], b[3], b[4], b[5]);
    let den = b11 * b22 - b12 * b12;
    let v0 = (b12 * b13 - b11 * b23) / den;
    let lambda = b33 - (b13 * b13 + v0 * (b12 * b13 - b11 * b23)) / b11;
    let alpha = (lambda / b11).sqrt();
    let beta = (lambda * b11 / den).sqrt();
    let gamma = -b12 * alpha * alpha * beta / lambda;
    let u0 = gamma * v0 / beta - b13 * alpha * alpha / lambda;
    let k = Matrix3::new(alpha, 0.0, u0, 0.0, beta, v0, 0.0, 0.0, 1.0);
    k.iter()
        .all(|x| x.is_finite())
        .then_some(k)
        .filter(|k| k[(0, 0)] > 0.0 && k[(1, 1)] > 0.0)
}

/// Which of the nine parameters move, and how the free ones map onto them.
struct Layout {
    flags: CalibrationFlags,
}

impl Layout {
    fn free(&self) -> Vec<usize> {
        self.flags.free_parameters()
    }

    /// The Jacobian columns of the free parameters from the full 2×9.
    fn columns(&self, full: &SMatrix<f64, 2, 9>) -> Vec<Vector2<f64>> {
        self.free()
            .iter()
            .map(|&k| {
                let mut c: Vector2<f64> = full.column(k).into();
                if self.flags.fix_aspect && k == 1 {
                    // fx = fy = f.
                    c += full.column(0);
                }
                c
            })
            .collect()
    }

    fn apply(&self, camera: &Camera, delta: &[f64]) -> Camera {
        let mut p = camera.parameters();
        for (&k, d) in self.free().iter().zip(delta) {
            p[k] += d;
        }
        if self.flags.fix_aspect {
            p[0] = p[1];
        }
        camera.with_parameters(&p)
    }
}

struct Bundle<'a> {
    views: &'a [View],
    layout: Layout,
}

impl Dense for Bundle<'_> {
    type State = (Camera, Vec<Transform>);
    const BLOCK: usize = 2;

    fn evaluate(&self, (camera, poses): &Self::State, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let free = self.layout.free().len();
        let rows: usize = self.views.iter().map(|v| 2 * v.object.len()).sum();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jacobian { rows } else { 0 }, free + 6 * poses.len());
        let mut row = 0;
        for (k, (view, pose)) in self.views.iter().zip(poses).enumerate() {
            let problem = PoseProblem {
                camera,
                object: &view.object,
                pixels: &view.pixels,
            };
            let (rv, jv) = problem.evaluate(pose, jacobian)?;
            r.rows_mut(row, rv.len()).copy_from(&rv);
            if jacobian {
                j.view_mut((row, free + 6 * k), (rv.len(), 6)).copy_from(&jv);
                for (i, o) in view.object.iter().enumerate() {
                    let p = pose.rotation * o + pose.translation;
                    let proj = camera.project_with_jacobians(&p)?;
                    for (c, col) in self.layout.columns(&proj.d_intrinsics).iter().enumerate() {
                        j.view_mut((row + 2 * i, c), (2, 1)).copy_from(col);
                    }
                }
            }
            row += rv.len();
        }
        Some((r, j))
    }

    fn retract(&self, (camera, poses): &Self::State, d: &DVector<f64>) -> Self::State {
        let free = self.layout.free().len();
        let camera = self.layout.apply(camera, &d.as_slice()[..free]);
        let poses = poses
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let s = &d.as_slice()[free + 6 * k..free + 6 * k + 6];
                Transform::new(
                    exp_rotation(&Vector3::new(s[0], s[1], s[2])) * t.rotation,
                    t.translation + Vector3::new(s[3], s[4], s[5]),
                )
            })
            .collect();
        (camera, poses)
    }
}

/// Calibrates a camera of `width` × `height` pixels from views of a planar board.
pub fn calibrate_camera(
    views: &[View],
    width: u32,
    height: u32,
    flags: CalibrationFlags,
) -> Result<CameraCalibration, CalibrationError> {
    if views.len() < 3 {
        return Err(CalibrationError::TooFewViews { views: views.len() });
    }
    let homographies: Vec<Matrix3<f64>> = views
        .iter()
        .map(|v| {
            let plane: Vec<Vector2<f64>> = v.object.iter().map(|o| Vector2::new(o.x, o.y)).collect();
            homography::fit(&plane, &v.pixels)
        })
        .collect::<Option<_>>()
        .ok_or(CalibrationError::Degenerate)?;
    let k = zhang(&homographies).ok_or(CalibrationError::Degenerate)?;
    let f = if flags.fix_aspect {
        (k[(0, 0)] + k[(1, 1)]) / 2.0
    } else {
        k[(0, 0)]
    };
    let fy = if flags.fix_aspect { f } else { k[(1, 1)] };
    let start_camera = Camera::pinhole(width, height, f, fy, k[(0, 2)], k[(1, 2)]);
    let k_inv = k.try_inverse().ok_or(CalibrationError::Degenerate)?;
    let poses: Vec<Transform> = homographies
        .iter()
        .map(|h| pose_from_homography(&(k_inv * h)))
        .collect::<Option<_>>()
        .ok_or(CalibrationError::Degenerate)?;
    let bundle = Bundle {
        views,
        layout: Layout { flags },
    };
    let fit = lm::minimize(
        &Robust {
            problem: &bundle,
            loss: Loss::Squared,
        },
        (start_camera, poses),
        &LmOptions::PIXELS.with_max_iterations(200),
    );
    let Some(end) = fit.end.filter(|end| end.cost.is_finite()) else {
        return Err(CalibrationError::NotConverged);
    };
    let (camera, poses) = fit.state;
    let points: usize = views.iter().map(|v| v.object.len()).sum();
    let free = bundle.layout.free();
    let dof = (2 * points).saturating_sub(free.len() + 6 * poses.len()).max(1);
    let variance = end.cost / dof as f64;
    let mut sigma = [0.0; 9];
    if let Some(cov) = end.normal.try_inverse() {
        for (c, &k) in free.iter().enumerate() {
            sigma[k] = (cov[(c, c)] * variance).max(0.0).sqrt();
        }
        if flags.fix_aspect {
            sigma[0] = sigma[1];
        }
    }
    let mut view_rms = Vec::with_capacity(views.len());
    let mut at = 0;
    for v in views {
        let n = v.object.len();
        let s: f64 = end.extra.rows(at, 2 * n).norm_squared();
        view_rms.push((s / n as f64).sqrt());
        at += 2 * n;
    }
    Ok(CameraCalibration {
        camera,
        sigma,
        poses,
        rms: (end.cost / points as f64).sqrt(),
        view_rms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Exact projections of a board in eight poses: the camera comes back exactly, with and without
    /// the options.
    #[test]
    fn recovers_a_known_camera() {
        let truth = Camera {
            distortion: [-0.25, 0.08, 0.001, -0.0005, -0.02],
            ..Camera::pinhole(640, 480, 540.0, 536.0, 330.0, 245.0)
        };
        let object: Vec<Vector3<f64>> = (0..54)
            .map(|k| Vector3::new((k % 9) as f64 * 0.025 - 0.1, (k / 9) as f64 * 0.025 - 0.06, 0.0))
            .collect();
        let views: Vec<View> = [
            (Vector3::new(0.3, 0.2, 0.05), Vector3::new(0.0, 0.0, 0.45)),
            (Vector3::new(-0.35, 0.1, 0.3), Vector3::new(0.05, -0.03, 0.5)),
            (Vector3::new(0.1, -0.4, -0.2), Vector3::new(-0.04, 0.02, 0.42)),
            (Vector3::new(-0.2, -0.3, 1.2), Vector3::new(0.06, 0.05, 0.55)),
            (Vector3::new(0.45, 0.0, -0.8), Vector3::new(-0.05, -0.04, 0.48)),
            (Vector3::new(0.0, 0.5, 0.1), Vector3::new(0.0, 0.06, 0.4)),
            (Vector3::new(-0.1, 0.15, 2.0), Vector3::new(0.09, 0.0, 0.38)),
            (Vector3::new(0.25, -0.25, -1.5), Vector3::new(-0.08, 0.07, 0.5)),
        ]
        .iter()
        .map(|(w, t)| {
            let pose = Transform::new(exp_rotation(w), *t);
            View {
                object: object.clone(),
                pixels: object
                    .iter()
                    .map(|o| truth.project(&(pose.rotation * o + pose.translation)).unwrap())
                    .collect(),
            }
        })
        .collect();
        let cal = calibrate_camera(&views, 640, 480, CalibrationFlags::default()).unwrap();
        assert!(cal.rms < 1e-8, "{}", cal.rms);
        for (got, want) in cal.camera.parameters().iter().zip(truth.parameters()) {
            assert_relative_eq!(*got, want, epsilon = 1e-7, max_relative = 1e-7);
        }
        let square = Camera {
            fx: 536.0,
            distortion: [-0.25, 0.08, 0.0, 0.0, 0.0],
            ..truth
        };
        let square_views: Vec<View> = views
            .iter()
            .zip(&cal.poses)
            .map(|(v, pose)| View {
                object: v.object.clone(),
                pixels: v
                    .object
                    .iter()
                    .map(|o| square.project(&(pose.rotation * o + pose.translation)).unwrap())
                    .collect(),
            })
            .collect();
        let flags = CalibrationFlags {
            fix_aspect: true,
            no_tangential: true,
            no_k3: true,
        };
        let cal = calibrate_camera(&square_views, 640, 480, flags).unwrap();
        assert!(cal.rms < 1e-8, "{}", cal.rms);
        assert_relative_eq!(cal.camera.fx, 536.0, epsilon = 1e-6);
        assert_eq!(cal.camera.fx, cal.camera.fy);
        assert_eq!(cal.camera.distortion[2..], [0.0; 3]);
        assert!(matches!(
            calibrate_camera(&views[..2], 640, 480, flags),
            Err(CalibrationError::TooFewViews { views: 2 })
        ));
    }
}
