//! The pixel-level hand-eye fit, the default `ml` when pictures are given: X and the second constant
//! estimated from the corners' pixels themselves, not from per-picture board poses.
//!
//! Model: station i has the robot pose T6ᵢ (per setup, as in `handeye`), the board pose in the camera
//! is `OBJᵢ = X⁻¹ T6ᵢ⁻¹ C` (C = `base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand), and board
//! corner p projects to `camera(OBJᵢ p)`. The residual of each detected corner is its reprojection
//! error in pixels; the fit minimizes their Huber loss (quadratic up to [`HUBER_SIGMAS`] σ), σ the pixel
//! noise: given, or estimated from the residuals (Σ r² / (2N − p) over the corners within the Huber
//! bound), re-estimated once. Why pixels: a PnP pose is noisy mostly along the optical axis, and a fit
//! to poses weights every direction alike; the pixels weight each direction by what the picture
//! actually says about it.
//!
//! Parametrization as in `handeye`'s refinement: W = X⁻¹ perturbed on the left, C on the right, twelve
//! parameters; with `refine_camera`, the nine intrinsics too (OpenCV's flags apply). The covariance of X
//! is σ² (JᵀWJ)⁻¹ mapped to X's perturbation (δ_X = −R_X ω, as in `handeye`), in the same units and
//! axes as the pose-level report.
//!
//! Outlier pictures: one whose RMS exceeds [`OUTLIER_RMS_FACTOR`] × the median picture's (and 1 px) is
//! left out and the fit repeated; real pictures differ in RMS by a factor of a few (lens model, blur),
//! so the bound is relative, not a χ² test on a noise model that real lenses do not meet.

use crate::camera::Camera;
use crate::intrinsics::CalibrationFlags;
use crate::lm::{self, Loss, Problem, Stop};
use crate::pnp::exp_so3;
use handeye::{Setup, Transform};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector2, Vector3};

/// Residuals beyond this many σ count linearly (Huber).
pub const HUBER_SIGMAS: f64 = 3.0;

/// A picture whose RMS exceeds this multiple of the median picture's is an outlier.
pub const OUTLIER_RMS_FACTOR: f64 = 3.0;

/// One station's corners: board points and their pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct StationCorners {
    /// The robot pose `base_T_gripper`.
    pub base_t_gripper: Transform,
    /// Board points, metres.
    pub object: Vec<Vector3<f64>>,
    /// Their pixels.
    pub pixels: Vec<Vector2<f64>>,
}

/// What the pixel-level fit found.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelFit {
    /// X.
    pub transform: Transform,
    /// The second constant.
    pub target: Transform,
    /// The camera (refined with `refine_camera`, else as given).
    pub camera: Camera,
    /// Pixel noise σ used, pixels.
    pub pixel_noise: f64,
    /// Whether σ was estimated.
    pub noise_estimated: bool,
    /// 6×6 covariance of X: (rot x, rot y, rot z, t x, t y, t z), rad and m, parent-frame axes.
    pub covariance: Option<Matrix6<f64>>,
    /// RMS reprojection error of all inlier corners, pixels.
    pub rms: f64,
    /// Each station's RMS, pixels.
    pub station_rms: Vec<f64>,
    /// 0-based stations left out.
    pub outliers: Vec<usize>,
    /// Levenberg–Marquardt iterations of the final fit.
    pub iterations: usize,
    /// Whether the final fit converged.
    pub converged: bool,
}

/// Options of the fit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PixelFitOptions {
    /// Pixel noise σ, if known.
    pub pixel_noise: Option<f64>,
    /// Estimate the intrinsics with X.
    pub refine_camera: bool,
    /// Which intrinsics may move when they are refined.
    pub flags: CalibrationFlags,
}

struct HandEyeProblem<'a> {
    setup: Setup,
    stations: &'a [StationCorners],
    active: &'a [bool],
    refine_camera: bool,
    flags: CalibrationFlags,
}

/// (W = X⁻¹, C, camera).
type State = (Transform, Transform, Camera);

impl HandEyeProblem<'_> {
    fn intrinsic_columns(&self) -> Vec<usize> {
        if !self.refine_camera {
            return vec![];
        }
        let mut f = if self.flags.fix_aspect { vec![1] } else { vec![0, 1] };
        f.extend([2, 3, 4, 5]);
        if !self.flags.no_tangential {
            f.extend([6, 7]);
        }
        if !self.flags.no_k3 {
            f.push(8);
        }
        f
    }
}

impl Problem for HandEyeProblem<'_> {
    type State = State;

    fn evaluate(&self, (w, c, cam): &State, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let intrinsics = self.intrinsic_columns();
        let rows: usize = self
            .stations
            .iter()
            .zip(self.active)
            .filter(|(_, a)| **a)
            .map(|(s, _)| 2 * s.object.len())
            .sum();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jacobian { rows } else { 0 }, 12 + intrinsics.len());
        let mut row = 0;
        for (s, _) in self.stations.iter().zip(self.active).filter(|(_, a)| **a) {
            let a = match self.setup {
                Setup::EyeInHand => s.base_t_gripper.inverse(),
                Setup::EyeToHand => s.base_t_gripper,
            };
            // OBJ = W A C; a board point p is at q = R_W R_A (R_C p + t_C) + R_W t_A + t_W.
            let wa = *w * a;
            for (o, px) in s.object.iter().zip(&s.pixels) {
                let in_c = c.rotation * o + c.translation;
                let q = wa.rotation * in_c + wa.translation;
                let proj = cam.project_with_jacobians(&q)?;
                r.fixed_rows_mut::<2>(row).copy_from(&(proj.pixel - px));
                if jacobian {
                    // W ← (exp[ω], τ) W: q ← exp[ω] q + τ, so ∂q/∂ω = −[q]×, ∂q/∂τ = I.
                    let skew = |v: &Vector3<f64>| Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0);
                    // C ← C (exp[ζ], κ): in_c ← R_C (exp[ζ] p + κ) + t_C, so ∂q/∂ζ = −R_WA R_C [p]×,
                    // ∂q/∂κ = R_WA R_C.
                    let rwac = wa.rotation * c.rotation;
                    j.view_mut((row, 0), (2, 3)).copy_from(&(proj.d_point * -skew(&q)));
                    j.view_mut((row, 3), (2, 3)).copy_from(&proj.d_point);
                    j.view_mut((row, 6), (2, 3))
                        .copy_from(&(proj.d_point * -(rwac * skew(o))));
                    j.view_mut((row, 9), (2, 3)).copy_from(&(proj.d_point * rwac));
                    for (k, &p) in intrinsics.iter().enumerate() {
                        let mut col: Vector2<f64> = proj.d_intrinsics.column(p).into();
                        if self.flags.fix_aspect && p == 1 {
                            col += proj.d_intrinsics.column(0);
                        }
                        j.view_mut((row, 12 + k), (2, 1)).copy_from(&col);
                    }
                }
                row += 2;
            }
        }
        Some((r, j))
    }

    fn retract(&self, (w, c, cam): &State, d: &DVector<f64>) -> State {
        let v = |k: usize| Vector3::new(d[k], d[k + 1], d[k + 2]);
        let w = Transform::new(exp_so3(&v(0)) * w.rotation, exp_so3(&v(0)) * w.translation + v(3));
        let c = *c * Transform::new(exp_so3(&v(6)), v(9));
        let mut p = cam.parameters();
        for (k, &i) in self.intrinsic_columns().iter().enumerate() {
            p[i] += d[12 + k];
        }
        if self.flags.fix_aspect && self.refine_camera {
            p[0] = p[1];
        }
        (w, c, cam.with_parameters(&p))
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Fits X and the second constant to the corners of every station, starting from `x0` and `target0`
/// (the pose-level answer).
pub fn fit_pixels(
    setup: Setup,
    stations: &[StationCorners],
    camera: &Camera,
    x0: &Transform,
    target0: &Transform,
    options: &PixelFitOptions,
) -> Option<PixelFit> {
    let mut active = vec![true; stations.len()];
    let mut state: State = (x0.inverse(), *target0, *camera);
    let mut result = None;
    for _round in 0..2 {
        if active.iter().filter(|a| **a).count() < 3 {
            return None;
        }
        let problem = HandEyeProblem {
            setup,
            stations,
            active: &active,
            refine_camera: options.refine_camera,
            flags: options.flags,
        };
        // A first least-squares pass gives the noise scale the Huber bound is measured in.
        let first = lm::minimize(&problem, state, Loss::Squared, 100);
        if first.stop == Stop::Failed {
            return None;
        }
        let corners = first.residuals.len() / 2;
        let params = 12 + problem.intrinsic_columns().len();
        let dof = (2 * corners).saturating_sub(params).max(1) as f64;
        let sigma0 = options.pixel_noise.unwrap_or((first.cost / dof).sqrt().max(1e-6));
        let fit = lm::minimize(&problem, first.state, Loss::Huber(HUBER_SIGMAS * sigma0), 100);
        if fit.stop == Stop::Failed {
            return None;
        }
        let inside: Vec<f64> = fit
            .residuals
            .as_slice()
            .chunks(2)
            .map(|b| b[0] * b[0] + b[1] * b[1])
            .filter(|s| s.sqrt() <= HUBER_SIGMAS * sigma0)
            .collect();
        let sigma = options.pixel_noise.unwrap_or(
            (inside.iter().sum::<f64>() / (inside.len() as f64 * 2.0 - params as f64).max(1.0))
                .sqrt()
                .max(1e-6),
        );
        // Per-station RMS over every station, left out or not, at this estimate.
        let everyone = HandEyeProblem {
            active: &vec![true; stations.len()],
            ..problem
        };
        let (all, _) = everyone.evaluate(&fit.state, false)?;
        let mut station_rms = Vec::with_capacity(stations.len());
        let mut at = 0;
        for s in stations {
            let n = s.object.len();
            station_rms.push((all.rows(at, 2 * n).norm_squared() / n as f64).sqrt());
            at += 2 * n;
        }
        let typical = median(station_rms.clone());
        let next: Vec<bool> = station_rms
            .iter()
            .map(|&r| r <= (OUTLIER_RMS_FACTOR * typical).max(1.0))
            .collect();
        let (w, c, cam) = fit.state;
        let x = w.inverse();
        // Covariance of (ω_W, τ_W) from the normal matrix, then onto X: δ_X = −R_X ω, δt_X = −R_X τ.
        let covariance = fit.normal.clone().try_inverse().map(|cov| {
            let omega = Matrix6::from_fn(|i, j| cov[(i, j)]);
            let mut conv = Matrix6::zeros();
            conv.fixed_view_mut::<3, 3>(0, 0).copy_from(&-x.rotation);
            conv.fixed_view_mut::<3, 3>(3, 3).copy_from(&-x.rotation);
            conv * omega * conv.transpose() * (sigma * sigma)
        });
        let inlier_rms = {
            let (sum, n) = station_rms
                .iter()
                .zip(stations)
                .zip(&active)
                .filter(|(_, a)| **a)
                .fold((0.0, 0usize), |(s, n), ((r, st), _)| {
                    (s + r * r * st.object.len() as f64, n + st.object.len())
                });
            (sum / n.max(1) as f64).sqrt()
        };
        result = Some(PixelFit {
            transform: x,
            target: c,
            camera: cam,
            pixel_noise: sigma,
            noise_estimated: options.pixel_noise.is_none(),
            covariance,
            rms: inlier_rms,
            station_rms,
            outliers: active
                .iter()
                .enumerate()
                .filter(|(_, a)| !**a)
                .map(|(i, _)| i)
                .collect(),
            iterations: fit.iterations,
            converged: fit.stop == Stop::Converged,
        });
        if next == active {
            break;
        }
        active = next;
        state = (w, c, cam);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use handeye::{SimulationConfig, simulate};
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn camera() -> Camera {
        Camera {
            distortion: [-0.2, 0.05, 0.0, 0.0, 0.0],
            ..Camera::pinhole(1280, 960, 1000.0, 1000.0, 640.0, 480.0)
        }
    }

    /// Stations of a simulated run, the board's corners projected (the board centred on the target).
    fn corners(setup: Setup, seed: u64, noise_px: f64) -> (Vec<StationCorners>, handeye::Simulation) {
        let sim = simulate(&SimulationConfig {
            stations: 15,
            setup,
            seed,
            ..Default::default()
        })
        .unwrap();
        let cam = camera();
        let object: Vec<Vector3<f64>> = (0..54)
            .map(|k| Vector3::new((k % 9) as f64 * 0.025 - 0.1, (k / 9) as f64 * 0.025 - 0.0625, 0.0))
            .collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let normal = Normal::new(0.0, noise_px.max(1e-300)).unwrap();
        let stations = sim
            .stations
            .iter()
            .map(|s| {
                let t = s.sensor_T_target;
                let pixels = object
                    .iter()
                    .map(|o| {
                        let px = cam.project(&(t.rotation * o + t.translation)).unwrap();
                        if noise_px > 0.0 {
                            px + Vector2::new(normal.sample(&mut rng), normal.sample(&mut rng))
                        } else {
                            px
                        }
                    })
                    .collect();
                StationCorners {
                    base_t_gripper: s.base_T_gripper,
                    object: object.clone(),
                    pixels,
                }
            })
            .collect();
        (stations, sim)
    }

    fn nudged(t: &Transform) -> Transform {
        Transform::new(
            exp_so3(&Vector3::new(0.01, -0.02, 0.015)) * t.rotation,
            t.translation + Vector3::new(0.003, -0.002, 0.004),
        )
    }

    #[test]
    fn exact_pixels_give_x_exactly_in_both_setups() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let (stations, sim) = corners(setup, 3, 0.0);
            let fit = fit_pixels(
                setup,
                &stations,
                &camera(),
                &nudged(&sim.transform),
                &nudged(&sim.target),
                &PixelFitOptions::default(),
            )
            .unwrap();
            assert!(fit.transform.translation_distance(&sim.transform) < 1e-9, "{setup}");
            assert!(fit.transform.rotation_distance(&sim.transform) < 1e-9, "{setup}");
            assert!(fit.rms < 1e-6 && fit.outliers.is_empty());
        }
    }

    /// With 0.2 px of noise, X lands within the reported 3σ, and one garbled picture is left out.
    #[test]
    fn noisy_pixels_within_the_reported_uncertainty_and_a_bad_picture_left_out() {
        let setup = Setup::EyeInHand;
        let (mut stations, sim) = corners(setup, 5, 0.2);
        let fit = fit_pixels(
            setup,
            &stations,
            &camera(),
            &nudged(&sim.transform),
            &nudged(&sim.target),
            &PixelFitOptions::default(),
        )
        .unwrap();
        let cov = fit.covariance.unwrap();
        let dt = sim.transform.translation - fit.transform.translation;
        for k in 0..3 {
            assert!(
                dt[k].abs() < 3.0 * cov[(k + 3, k + 3)].sqrt(),
                "axis {k}: {} vs σ {}",
                dt[k],
                cov[(k + 3, k + 3)].sqrt()
            );
        }
        assert!((fit.pixel_noise - 0.2).abs() < 0.03, "{}", fit.pixel_noise);
        for p in stations[4].pixels.iter_mut() {
            *p += Vector2::new(6.0, -4.0);
        }
        let fit = fit_pixels(
            setup,
            &stations,
            &camera(),
            &nudged(&sim.transform),
            &nudged(&sim.target),
            &PixelFitOptions::default(),
        )
        .unwrap();
        assert_eq!(fit.outliers, vec![4]);
        assert!(fit.transform.translation_distance(&sim.transform) < 1e-3);
    }
}
