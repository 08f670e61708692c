//! The camera: pinhole with Brown–Conrady distortion, exactly OpenCV's model (`cv::projectPoints`), so
//! that intrinsics move between the two without conversion.
//!
//! A point (X, Y, Z) in the camera frame (z along the optical axis, x right, y down in the image)
//! projects to x′ = X/Z, y′ = Y/Z, r² = x′² + y′², then
//! x″ = x′ (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x′y′ + p2 (r² + 2x′²),
//! y″ = y′ (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y′²) + 2 p2 x′y′,
//! and u = fx x″ + cx, v = fy y″ + cy (pixels; the centre of the top-left pixel is (0, 0)).
use nalgebra::{Matrix2, SMatrix, Vector2, Vector3};

/// The intrinsic parameters in the order reports and Jacobians use: fx, fy, cx, cy, k1, k2, p1, p2, k3.
pub const PARAMETERS: [&str; 9] = ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"];

/// A calibrated camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Focal length along x, pixels.
    pub fx: f64,
    /// Focal length along y, pixels.
    pub fy: f64,
    /// Principal point x, pixels.
    pub cx: f64,
    /// Principal point y, pixels.
    pub cy: f64,
    /// k1, k2, p1, p2, k3, in OpenCV's order.
    pub distortion: [f64; 5],
}

/// A projection and how it changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The pixel.
    pub pixel: Vector2<f64>,
    /// ∂pixel / ∂(X, Y, Z).
    pub d_point: SMatrix<f64, 2, 3>,
    /// ∂pixel / ∂(fx, fy, cx, cy, k1, k2, p1, p2, k3).
    pub d_intrinsics: SMatrix<f64, 2, 9>,
}

impl Camera {
    /// A camera without distortion.
    pub fn pinhole(width: u32, height: u32, fx: f64, fy: f64, cx: f64, cy: f64) -> Self {
        Self {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
            distortion: [0.0; 5],
        }
    }

    /// The camera matrix K, row by row (OpenCV's `camera_matrix`, ROS's `K`).
    pub fn matrix(&self) -> [f64; 9] {
        [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]
    }

    /// The parameters in [`PARAMETERS`] order.
    pub fn parameters(&self) -> [f64; 9] {
        let [k1, k2, p1, p2, k3] = self.distortion;
        [self.fx, self.fy, self.cx, self.cy, k1, k2, p1, p2, k3]
    }

    /// The same camera with parameters in [`PARAMETERS`] order.
    pub fn with_parameters(&self, p: &[f64; 9]) -> Self {
        Self {
            fx: p[0],
            fy: p[1],
            cx: p[2],
            cy: p[3],
            distortion: [p[4], p[5], p[6], p[7], p[8]],
            ..*self
        }
    }

    /// Distorted normalized coordinates of undistorted ones, and ∂(x″, y″)/∂(x′, y′).
    fn distort(&self, x: f64, y: f64) -> (Vector2<f64>, Matrix2<f64>) {
        let [k1, k2, p1, p2, k3] = self.distortion;
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
        let d_radial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2); // ∂radial/∂r²
        let xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
        let yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        let j = Matrix2::new(
            radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x,
            2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y,
            2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y,
            radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x,
        );
        (Vector2::new(xd, yd), j)
    }

    /// The pixel of a point in the camera frame, or `None` behind (or at) the camera.
    pub fn project(&self, p: &Vector3<f64>) -> Option<Vector2<f64>> {
        self.project_with_jacobians(p).map(|j| j.pixel)
    }

    /// The pixel of a point in the camera frame with its Jacobians, or `None` behind the camera.
    pub fn project_with_jacobians(&self, p: &Vector3<f64>) -> Option<Projection> {
        if p.z <= 0.0 || !p.z.is_finite() {
            return None;
        }
        let (x, y) = (p.x / p.z, p.y / p.z);
        let (d, jd) = self.distort(x, y);
        let pixel = Vector2::new(self.fx * d.x + self.cx, self.fy * d.y + self.cy);
        let focal = Matrix2::new(self.fx, 0.0, 0.0, self.fy);
        let d_norm = SMatrix::<f64, 2, 3>::new(1.0 / p.z, 0.0, -x / p.z, 0.0, 1.0 / p.z, -y / p.z);
        let d_point = focal * jd * d_norm;
        let r2 = x * x + y * y;
        let (fx, fy) = (self.fx, self.fy);
        #[rustfmt::skip]
        let d_intrinsics = SMatrix::<f64, 2, 9>::from_row_slice(&[
            d.x, 0.0, 1.0, 0.0, fx * x * r2, fx * x * r2 * r2, fx * 2.0 * x * y, fx * (r2 + 2.0 * x * x), fx * x * r2 * r2 * r2,
            0.0, d.y, 0.0, 1.0, fy * y * r2, fy * y * r2 * r2, fy * (r2 + 2.0 * y * y), fy * 2.0 * x * y, fy * y * r2 * r2 * r2,
        ]);
        Some(Projection {
            pixel,
            d_point,
            d_intrinsics,
        })
    }

    /// The undistorted normalized coordinates (x′, y′) of a pixel: the inverse of the distortion, by
    /// Gauss–Newton from the distorted coordinates (OpenCV's `undistortPoints` iterates a fixed five
    /// times; this stops at rounding level).
    pub fn undistort(&self, pixel: &Vector2<f64>) -> Vector2<f64> {
        let target = Vector2::new((pixel.x - self.cx) / self.fx, (pixel.y - self.cy) / self.fy);
        let mut x = target;
        for _ in 0..50 {
            let (d, j) = self.distort(x.x, x.y);
            let step = match j.try_inverse() {
                Some(inv) => inv * (target - d),
                None => break,
            };
            x += step;
            if step.norm() < 1e-15 * (1.0 + x.norm()) {
                break;
            }
        }
        x
    }

    /// Whether a pixel lies inside the image.
    pub fn contains(&self, pixel: &Vector2<f64>) -> bool {
        pixel.x >= -0.5 && pixel.y >= -0.5 && pixel.x < self.width as f64 - 0.5 && pixel.y < self.height as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    // The literals are OpenCV's own file, digit for digit.
    #![allow(clippy::excessive_precision)]

    use super::*;
    use approx::assert_relative_eq;

    /// OpenCV's left camera of the stereo sample (its own calibration, in shared/data).
    pub(crate) fn opencv_left() -> Camera {
        Camera {
            width: 640,
            height: 480,
            fx: 535.915733961632,
            fy: 535.915733961632,
            cx: 342.28315473308373,
            cy: 235.57082909788173,
            distortion: [
                -0.26637260909660682,
                -0.038588898922304653,
                0.0017831947042852964,
                -0.00028122100441115472,
                0.23839153080878486,
            ],
        }
    }

    /// Values worked by hand from OpenCV's formula (the module notes), not from the code.
    #[test]
    fn projection_matches_the_formula_worked_by_hand() {
        let cam = Camera {
            distortion: [0.1, -0.05, 0.001, 0.002, 0.01],
            ..Camera::pinhole(640, 480, 500.0, 510.0, 320.0, 240.0)
        };
        // x′ = 0.2, y′ = −0.1, r² = 0.05; radial = 1 + 0.1·0.05 − 0.05·0.0025 + 0.01·0.000125
        //   = 1.00487625; x″ = 0.2·1.00487625 + 2·0.001·0.2·(−0.1) + 0.002·(0.05 + 0.08) = 0.20119525;
        // y″ = −0.1·1.00487625 + 0.001·(0.05 + 0.02) + 2·0.002·0.2·(−0.1) = −0.100497625.
        let px = cam.project(&Vector3::new(0.4, -0.2, 2.0)).unwrap();
        assert_relative_eq!(px.x, 500.0 * 0.20119525 + 320.0, epsilon = 1e-9);
        assert_relative_eq!(px.y, 510.0 * -0.100497625 + 240.0, epsilon = 1e-9);
        assert!(cam.project(&Vector3::new(0.0, 0.0, -1.0)).is_none());
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let cam = opencv_left();
        let p = Vector3::new(0.12, -0.08, 0.6);
        let j = cam.project_with_jacobians(&p).unwrap();
        let h = 1e-7;
        for k in 0..3 {
            let mut d = Vector3::zeros();
            d[k] = h;
            let numeric = (cam.project(&(p + d)).unwrap() - cam.project(&(p - d)).unwrap()) / (2.0 * h);
            assert_relative_eq!(numeric, j.d_point.column(k).into_owned(), epsilon = 1e-5);
        }
        for k in 0..9 {
            let mut plus = cam.parameters();
            let mut minus = plus;
            let step = h * plus[k].abs().max(1.0);
            plus[k] += step;
            minus[k] -= step;
            let numeric = (cam.with_parameters(&plus).project(&p).unwrap()
                - cam.with_parameters(&minus).project(&p).unwrap())
                / (2.0 * step);
            assert_relative_eq!(numeric, j.d_intrinsics.column(k).into_owned(), epsilon = 1e-4);
        }
    }

    #[test]
    fn undistortion_inverts_projection() {
        let cam = opencv_left();
        for (x, y) in [(0.0, 0.0), (0.3, -0.2), (-0.5, 0.35), (0.55, 0.4)] {
            let px = cam.project(&Vector3::new(x, y, 1.0)).unwrap();
            let back = cam.undistort(&px);
            assert_relative_eq!(back, Vector2::new(x, y), epsilon = 1e-12);
        }
    }
}
