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
//! parameters; with `refine_camera`, the nine intrinsics too (OpenCV's flags apply).
//!
//! Robot noise, when given, enters as in the pose-level `ml`: each station's corners are weighed by
//! their covariance σ² I + Gᵢ Σ_robot Gᵢᵀ (Gᵢ their derivative with respect to the robot pose), and the
//! covariance of X is σ² (JᵀWJ)⁻¹ of that fit. When it is not given, the robot poses are taken as exact
//! in the fit, and how much whole pictures move beyond their pixel noise (the robot, a picture's
//! timing, a lens model slightly off) is estimated from the residuals and put into a sandwich
//! covariance. Without that, a picture's 54 corners would count as 54 independent looks at X: on the
//! stereo rig σ came out at 0.03 mm where X is 0.2 mm from stereoCalibrate's. Either covariance is
//! mapped to X's perturbation (δ_X = −R_X ω, as in `handeye`), in the same units and axes as the
//! pose-level report.
//!
//! Outlier pictures: one whose RMS exceeds [`OUTLIER_RMS_FACTOR`] × the median picture's (and 1 px) is
//! left out and the fit repeated; real pictures differ in RMS by a factor of a few (lens model, blur),
//! so the bound is relative, not a χ² test on a noise model that real lenses do not meet.

use crate::camera::Camera;
use crate::intrinsics::CalibrationFlags;
use handeye::geometry::{MAX_SWEEPS, exp_rotation, skew};
use handeye::lm::{self, Dense, FitStatus, LmOptions, Loss, Robust, median};
use handeye::{HeldDirection, RobotNoise, RobotShare, Setup, Transform};
use nalgebra::{DMatrix, DVector, Matrix6, Vector2, Vector3, Vector6};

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
    /// 1σ of the refined intrinsics in [`crate::PARAMETERS`] order (0 for those held fixed), with
    /// `refine_camera`.
    pub camera_sigma: Option<[f64; 9]>,
    /// Pixel noise σ used, pixels.
    pub pixel_noise: f64,
    /// Whether σ was estimated.
    pub noise_estimated: bool,
    /// Robot pose noise the stations were weighed by: given, or estimated from the pictures.
    pub robot_noise: PoseNoise,
    /// Whether `robot_noise` was given or estimated.
    pub robot_source: RobotNoise,
    /// The robot noise's share of X's variance.
    pub robot_share: RobotShare,
    /// When the robot noise was estimated and not zero, how well each model predicted left-out
    /// pictures; the fit is weighed by the robot noise only if that predicted them better.
    pub held_out: Option<HeldOut>,
    /// The robot noise the pictures show, whether or not it was given or weighed by.
    pub robot_shown: PoseNoise,
    /// How whole pictures move beyond their pixel noise and the robot's, estimated from the residuals
    /// when the robot noise is neither given nor seen (zero otherwise): it widens the covariance.
    pub picture_noise: PictureNoise,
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
    /// How the final fit stopped.
    pub status: FitStatus,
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
    /// Robot pose noise, if known: the stations are then weighed by it. When not, the robot poses are
    /// taken as exact in the fit, and what moves whole pictures is estimated from the residuals as
    /// picture pose noise, for the covariance.
    pub robot_noise: Option<PoseNoise>,
}

/// Pose noise σ per axis, rotation and translation. For the robot, `base_T_gripper` is perturbed as
/// `handeye` perturbs it (rotation `exp([δ]×) R`, translation `t + ε`, base axes); for a picture, the
/// board pose in the camera is perturbed about the board's centre, in the board's axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseNoise {
    /// Rotation σ, radians.
    pub rotation: f64,
    /// Translation σ, metres.
    pub translation: f64,
}

impl PoseNoise {
    /// Whether both levels are zero.
    pub fn is_zero(&self) -> bool {
        self.rotation == 0.0 && self.translation == 0.0
    }
}

struct HandEyeProblem<'a> {
    setup: Setup,
    stations: &'a [StationCorners],
    active: &'a [bool],
    refine_camera: bool,
    flags: CalibrationFlags,
    /// Robot noise and the pixel noise it is weighed against; `None`: robot poses taken as exact.
    robot: Option<(PoseNoise, f64)>,
    /// Directions the motions leave free, held at a value (a SCARA's, a gantry's).
    held: &'a [HeldDirection],
    /// The pixels a held row's σ counts as (the pixel noise given, else [`HELD_PIXELS`]).
    held_pixels: f64,
}

/// The pixels a held value's σ counts as when no pixel noise is given: a held row is weighed as
/// one residual of that many pixels per σ of the value.
pub const HELD_PIXELS: f64 = 0.3;

/// (W = X⁻¹, C, camera).
type State = (Transform, Transform, Camera);

/// One station's reprojection errors and, when asked, their Jacobian and their derivatives with
/// respect to the robot pose and to the board pose in the camera (pixels per radian and per metre).
struct StationRows {
    residuals: DVector<f64>,
    jacobian: DMatrix<f64>,
    robot: DMatrix<f64>,
    picture: DMatrix<f64>,
}

/// Which of a station's rows to compute beyond its residuals.
#[derive(Clone, Copy, Default)]
struct Want {
    jacobian: bool,
    robot: bool,
    picture: bool,
}

impl HandEyeProblem<'_> {
    /// The same problem with its stations weighed by robot noise `robot` against pixel noise
    /// `sigma` (none when zero).
    fn weighed_by(&self, robot: PoseNoise, sigma: f64) -> Self {
        HandEyeProblem {
            robot: (!robot.is_zero()).then_some((robot, sigma)),
            ..*self
        }
    }

    /// The stations the fit uses.
    fn active_stations(&self) -> impl Iterator<Item = &StationCorners> {
        self.stations
            .iter()
            .zip(self.active)
            .filter(|(_, a)| **a)
            .map(|(s, _)| s)
    }

    /// The held rows at `state`: residuals in pixels (offset / σ × [`HeldDirection`]'s pixels) and
    /// their Jacobian.
    fn held_rows(&self, (w, c, _): &State) -> (DVector<f64>, DMatrix<f64>) {
        let cols = 12 + self.intrinsic_columns().len();
        let mut r = DVector::zeros(self.held.len());
        let mut j = DMatrix::zeros(self.held.len(), cols);
        for (k, h) in self.held.iter().enumerate() {
            let scale = self.held_pixels / h.fit_sigma();
            let (offset, grad) = h.offset(w, c);
            r[k] = offset * scale;
            for (col, g) in grad.iter().enumerate() {
                j[(k, col)] = g * scale;
            }
        }
        (r, j)
    }

    fn intrinsic_columns(&self) -> Vec<usize> {
        if !self.refine_camera {
            return vec![];
        }
        self.flags.free_parameters()
    }

    fn station_rows(&self, s: &StationCorners, (w, c, cam): &State, want: Want) -> Option<StationRows> {
        let jacobian = want.jacobian;
        let intrinsics = self.intrinsic_columns();
        let rows = 2 * s.object.len();
        let cols = if jacobian { 12 + intrinsics.len() } else { 0 };
        let mut out = StationRows {
            residuals: DVector::zeros(rows),
            jacobian: DMatrix::zeros(if jacobian { rows } else { 0 }, cols),
            robot: DMatrix::zeros(if want.robot || self.robot.is_some() { rows } else { 0 }, 6),
            picture: DMatrix::zeros(if want.picture { rows } else { 0 }, 6),
        };
        let centre = s.object.iter().sum::<Vector3<f64>>() / s.object.len().max(1) as f64;
        let t6 = &s.base_t_gripper;
        let a = self.setup.robot_pose_inverse(t6);
        // OBJ = W A C; a board point p is at q = R_W R_A (R_C p + t_C) + R_W t_A + t_W.
        let wa = *w * a;
        for (k, (o, px)) in s.object.iter().zip(&s.pixels).enumerate() {
            let row = 2 * k;
            let in_c = c.rotation * o + c.translation;
            let q = wa.rotation * in_c + wa.translation;
            let proj = cam.project_with_jacobians(&q)?;
            out.residuals.fixed_rows_mut::<2>(row).copy_from(&(proj.pixel - px));
            if jacobian {
                // W ← (exp[ω], τ) W: q ← exp[ω] q + τ, so ∂q/∂ω = −[q]×, ∂q/∂τ = I.
                // C ← C (exp[ζ], κ): in_c ← R_C (exp[ζ] p + κ) + t_C, so ∂q/∂ζ = −R_WA R_C [p]×,
                // ∂q/∂κ = R_WA R_C.
                let rwac = wa.rotation * c.rotation;
                let j = &mut out.jacobian;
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
            if out.robot.nrows() > 0 {
                // T6 ← (exp[ρ] R, t + ε). Eye-to-hand A = T6: q = R_W (exp[ρ] R_A in_c + t_A + ε) + t_W.
                // Eye-in-hand A = T6⁻¹: A in_c = R6ᵀ exp[−ρ] (in_c − t6 − ε).
                let (d_rho, d_eps) = match self.setup {
                    Setup::EyeToHand => (-(w.rotation * skew(&(a.rotation * in_c))), w.rotation),
                    Setup::EyeInHand => {
                        let back = w.rotation * t6.rotation.transpose();
                        (back * skew(&(in_c - t6.translation)), -back)
                    }
                };
                out.robot.view_mut((row, 0), (2, 3)).copy_from(&(proj.d_point * d_rho));
                out.robot.view_mut((row, 3), (2, 3)).copy_from(&(proj.d_point * d_eps));
            }
            if want.picture {
                // OBJ ← OBJ (about the centre: p ↦ exp[ρ] (p − p̄) + p̄ + ε): ∂q/∂ρ = −R_OBJ [p − p̄]×,
                // ∂q/∂ε = R_OBJ.
                let r_obj = wa.rotation * c.rotation;
                out.picture
                    .view_mut((row, 0), (2, 3))
                    .copy_from(&(proj.d_point * -(r_obj * skew(&(o - centre)))));
                out.picture
                    .view_mut((row, 3), (2, 3))
                    .copy_from(&(proj.d_point * r_obj));
            }
        }
        if let Some((noise, sigma)) = self.robot {
            whiten(&mut out, &noise, sigma);
        }
        Some(out)
    }
}

/// Weighs a station's rows by its residual covariance `Σ = σ² I + G Σ_robot Gᵀ` (G the rows'
/// derivative with respect to the robot pose), as `σ Σ^(−1/2)`, so that they stay in pixels and a
/// station's shared error (its robot pose) counts once, not once per corner. With `G Σ_robot^(1/2) =
/// U S Vᵀ`, `σ Σ^(−1/2) = I + U (diag(1/√(1 + s²/σ²)) − I) Uᵀ`: a rank-6 change, cheap for any
/// number of corners.
fn whiten(rows: &mut StationRows, noise: &PoseNoise, sigma: f64) {
    if noise.is_zero() {
        return;
    }
    let mut g = rows.robot.clone();
    for k in 0..6 {
        let scale = if k < 3 { noise.rotation } else { noise.translation };
        g.column_mut(k).scale_mut(scale);
    }
    let Some(svd) = nalgebra::SVD::try_new(g, true, false, 5.0 * f64::EPSILON, MAX_SWEEPS) else {
        return;
    };
    let Some(u) = svd.u else { return };
    let shrink = DVector::from_iterator(
        svd.singular_values.len(),
        svd.singular_values
            .iter()
            .map(|s| 1.0 / (1.0 + (s / sigma).powi(2)).sqrt() - 1.0),
    );
    let apply = |m: &DMatrix<f64>| -> DMatrix<f64> {
        let mut inner = u.transpose() * m;
        for (i, f) in shrink.iter().enumerate() {
            inner.row_mut(i).scale_mut(*f);
        }
        m + &u * inner
    };
    rows.residuals = apply(&DMatrix::from_column_slice(
        rows.residuals.len(),
        1,
        rows.residuals.as_slice(),
    ))
    .column(0)
    .into_owned();
    if rows.jacobian.nrows() > 0 {
        rows.jacobian = apply(&rows.jacobian);
    }
}

impl Dense for HandEyeProblem<'_> {
    type State = State;
    const BLOCK: usize = 2;

    fn evaluate(&self, state: &State, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let blocks: Vec<StationRows> = self
            .active_stations()
            .map(|s| {
                self.station_rows(
                    s,
                    state,
                    Want {
                        jacobian,
                        ..Want::default()
                    },
                )
            })
            .collect::<Option<_>>()?;
        let (held_r, held_j) = self.held_rows(state);
        let rows: usize = blocks.iter().map(|b| b.residuals.len()).sum::<usize>() + held_r.len();
        let cols = 12 + self.intrinsic_columns().len();
        let mut r = DVector::zeros(rows);
        let mut j = DMatrix::zeros(if jacobian { rows } else { 0 }, cols);
        let mut at = 0;
        for b in &blocks {
            let n = b.residuals.len();
            r.rows_mut(at, n).copy_from(&b.residuals);
            if jacobian {
                j.view_mut((at, 0), (n, cols)).copy_from(&b.jacobian);
            }
            at += n;
        }
        // Last, after every station's pairs of rows (a held row is one residual).
        r.rows_mut(at, held_r.len()).copy_from(&held_r);
        if jacobian {
            j.view_mut((at, 0), (held_r.len(), cols)).copy_from(&held_j);
        }
        Some((r, j))
    }

    fn retract(&self, (w, c, cam): &State, d: &DVector<f64>) -> State {
        let v = |k: usize| Vector3::new(d[k], d[k + 1], d[k + 2]);
        let w = Transform::new(
            exp_rotation(&v(0)) * w.rotation,
            exp_rotation(&v(0)) * w.translation + v(3),
        );
        let c = *c * Transform::new(exp_rotation(&v(6)), v(9));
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

/// The pixel noise and the pictures' pose noise the residuals at `state` show (corners beyond `bound`
/// pixels left out), the pixel noise unless given. Each picture's residuals split into the part a
/// small move of the whole board explains, δᵢ = (GᵢᵀGᵢ)⁻¹ Gᵢᵀ rᵢ (Gᵢ: the rows' derivative with respect
/// to the board pose, about its centre), and the rest. The rest is pixel noise: σ² = Σ |rᵢ − Gᵢ δᵢ|² /
/// Σ (2Nᵢ − 6). The δᵢ scatter by the pose noise and by the pixel noise, E[δᵢ δᵢᵀ] = Σ_pose + σ²
/// (GᵢᵀGᵢ)⁻¹, so Σ_pose is the mean excess, scaled by n / (n − 2) for the twelve parameters the n
/// stations share, as a full 6×6 matrix: a robot's rotation error moves the board along with it,
/// and an isotropic estimate that ignored this covered the true X in 12 of 20 simulated runs. Whatever moves a whole picture at once (the robot, the picture's
/// timing, a lens model that is slightly off) shows up here; without it, the 54 corners of one picture
/// would count as 54 independent looks at X.
fn noise_components(
    problem: &HandEyeProblem,
    state: &State,
    bound: f64,
    pixel_noise: Option<f64>,
) -> Option<(f64, PictureNoise)> {
    let mut rest = 0.0;
    let mut dof = 0usize;
    let mut moments = vec![];
    let want = Want {
        picture: true,
        ..Want::default()
    };
    for s in problem.active_stations() {
        let all = problem.station_rows(s, state, want)?;
        // Corners beyond the Huber bound are left out of the split, as they are of the fit.
        let keep = rows_within(&all.residuals, bound);
        if keep.len() < 8 {
            continue;
        }
        let r = all.residuals.select_rows(keep.iter());
        let g = all.picture.select_rows(keep.iter());
        let inverse = (g.transpose() * &g).try_inverse()?;
        let delta = &inverse * (g.transpose() * &r);
        rest += (&r - &g * &delta).norm_squared();
        dof += r.len().saturating_sub(6);
        moments.push((delta, inverse));
    }
    let sigma = pixel_noise.unwrap_or((rest / dof.max(1) as f64).sqrt().max(1e-6));
    if moments.len() < 3 {
        return Some((sigma, PictureNoise::default()));
    }
    let n = moments.len() as f64;
    let mut excess = Matrix6::zeros();
    for (d, inverse) in &moments {
        excess += Matrix6::from_fn(|i, j| d[i] * d[j] - sigma * sigma * inverse[(i, j)]);
    }
    excess *= 1.0 / (n - 2.0).max(1.0);
    // The nearest covariance: negative directions (pixel noise alone explains them) set to zero.
    let eigen = nalgebra::SymmetricEigen::try_new(0.5 * (excess + excess.transpose()), f64::EPSILON, MAX_SWEEPS)?;
    let clipped = eigen.eigenvalues.map(|v| v.max(0.0));
    let covariance = eigen.eigenvectors * Matrix6::from_diagonal(&clipped) * eigen.eigenvectors.transpose();
    Some((sigma, PictureNoise { covariance }))
}

/// The rows of the corners whose reprojection error is within `bound` pixels (both of each).
fn rows_within(residuals: &DVector<f64>, bound: f64) -> Vec<usize> {
    (0..residuals.len() / 2)
        .filter(|&k| residuals.fixed_rows::<2>(2 * k).norm() <= bound)
        .flat_map(|k| [2 * k, 2 * k + 1])
        .collect()
}

/// How whole pictures move beyond their pixel noise: a 6×6 covariance of the board pose in the
/// camera (rotation about the board's centre, then translation; board axes; rad and m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PictureNoise {
    /// The covariance.
    pub covariance: Matrix6<f64>,
}

impl PictureNoise {
    /// The rotation σ per axis, radians (root mean of the rotation variances).
    pub fn rotation(&self) -> f64 {
        ((0..3).map(|k| self.covariance[(k, k)]).sum::<f64>() / 3.0).sqrt()
    }

    /// The translation σ per axis, metres.
    pub fn translation(&self) -> f64 {
        ((3..6).map(|k| self.covariance[(k, k)]).sum::<f64>() / 3.0).sqrt()
    }

    fn square_root(&self) -> Matrix6<f64> {
        match nalgebra::SymmetricEigen::try_new(self.covariance, 5.0 * f64::EPSILON, MAX_SWEEPS) {
            Some(eigen) => eigen.eigenvectors * Matrix6::from_diagonal(&eigen.eigenvalues.map(|v| v.max(0.0).sqrt())),
            // A covariance that does not decompose (non-finite) adds nothing.
            None => Matrix6::zeros(),
        }
    }
}

/// The middle of the sandwich covariance `N⁻¹ M N⁻¹` of a fit that counted every corner as
/// independent when whole pictures also move: `M = Σᵢ Aᵢᵀ (σ² I + Gᵢ Σ_pose Gᵢᵀ) Aᵢ`, `Aᵢ` station i's
/// Jacobian rows scaled by their Huber weights (bound `bound` pixels), `Gᵢ` their derivative with
/// respect to the board pose.
fn sandwich_middle(
    problem: &HandEyeProblem,
    state: &State,
    bound: f64,
    sigma: f64,
    pose: &PictureNoise,
) -> Option<DMatrix<f64>> {
    let params = 12 + problem.intrinsic_columns().len();
    let mut middle = DMatrix::zeros(params, params);
    let root = pose.square_root();
    let spread = DMatrix::from_fn(6, 6, |i, j| root[(i, j)]);
    let want = Want {
        jacobian: true,
        picture: true,
        ..Want::default()
    };
    for s in problem.active_stations() {
        let mut rows = problem.station_rows(s, state, want)?;
        for k in 0..rows.residuals.len() / 2 {
            let weight = Loss::Huber(bound).weight(rows.residuals.fixed_rows::<2>(2 * k).norm_squared());
            rows.jacobian.rows_mut(2 * k, 2).scale_mut(weight);
        }
        let shared = rows.jacobian.transpose() * &rows.picture * &spread;
        middle += rows.jacobian.transpose() * &rows.jacobian * (sigma * sigma) + &shared * shared.transpose();
    }
    // A held row's residual has the variance of its σ in pixels.
    let (_, held) = problem.held_rows(state);
    middle += held.transpose() * &held * problem.held_pixels.powi(2);
    Some(middle)
}

/// One fit of the pixel-level problem under `loss`, or `None` when its cost is not defined at the
/// start.
fn minimize(
    problem: &HandEyeProblem<'_>,
    state: State,
    loss: Loss,
) -> Option<lm::Fit<State, nalgebra::Dyn, DVector<f64>>> {
    let fit = lm::minimize(&Robust { problem, loss }, state, &LmOptions::PIXELS);
    (fit.status != FitStatus::Failed).then_some(fit)
}

/// Fits X and the second constant to the corners of every station, starting from `x0` and `target0`
/// (the pose-level answer).
pub fn fit_pixels(
    setup: Setup,
    stations: &[StationCorners],
    camera: &Camera,
    (x0, target0): (&Transform, &Transform),
    held: &[HeldDirection],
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
            robot: None,
            held,
            held_pixels: options.pixel_noise.unwrap_or(HELD_PIXELS),
        };
        let round = fit_round(&problem, state, options)?;
        // Per-station RMS over every station, left out or not, at this estimate.
        let everyone = HandEyeProblem {
            active: &vec![true; stations.len()],
            ..problem
        };
        let station_rms = station_rms(&everyone, &round.fit.state)?;
        let typical = median(station_rms.clone());
        let next: Vec<bool> = station_rms
            .iter()
            .map(|&r| r <= (OUTLIER_RMS_FACTOR * typical).max(1.0))
            .collect();
        let (w, c, cam) = round.fit.state;
        let x = w.inverse();
        let (covariance, camera_sigma) = covariances(&problem, &round, &x, options);
        result = Some(PixelFit {
            transform: x,
            target: c,
            camera: cam,
            camera_sigma,
            pixel_noise: round.sigma,
            noise_estimated: options.pixel_noise.is_none(),
            robot_noise: round.robot_noise,
            robot_source: match options.robot_noise {
                Some(_) => RobotNoise::Given,
                None => RobotNoise::Estimated {
                    rotation_separable: true,
                    translation_separable: true,
                },
            },
            robot_share: round.robot_share(),
            held_out: round.held_out,
            robot_shown: round.robot_shown,
            picture_noise: round.picture_noise,
            covariance,
            rms: inlier_rms(&station_rms, stations, &active),
            station_rms,
            outliers: active
                .iter()
                .enumerate()
                .filter(|(_, a)| !**a)
                .map(|(i, _)| i)
                .collect(),
            iterations: round.fit.iterations,
            status: round.fit.status,
        });
        if next == active {
            break;
        }
        active = next;
        state = (w, c, cam);
    }
    result
}

/// One round of the fit over the active stations, and the noise it found.
struct Round {
    fit: lm::Fit<State, nalgebra::Dyn, DVector<f64>>,
    /// The pixel noise σ.
    sigma: f64,
    /// The sandwich's middle, when the robot noise was neither given nor seen (else the fit is
    /// weighed by it).
    information: Option<DMatrix<f64>>,
    picture_noise: PictureNoise,
    /// The robot noise the fit was weighed by.
    robot_noise: PoseNoise,
    /// The normal matrix of the fit with the robot poses taken as exact, to tell the robot's share.
    exact_normal: Option<DMatrix<f64>>,
    /// The left-out test, when the robot noise was estimated and not zero.
    held_out: Option<HeldOut>,
    /// The robot noise the pictures show ([`robot_noise`]), whether or not it was given.
    robot_shown: PoseNoise,
}

impl Round {
    /// The robot's share of X's variance: one less the share the pixels alone would leave (the
    /// covariance with the robot taken as exact, σ² N₀⁻¹, against the fit's).
    fn robot_share(&self) -> RobotShare {
        let (Some(exact), Some(end)) = (&self.exact_normal, &self.fit.end) else {
            return RobotShare::default();
        };
        if self.robot_noise.is_zero() {
            return RobotShare::default();
        }
        let (Some(e), Some(w)) = (exact.clone().try_inverse(), end.normal.clone().try_inverse()) else {
            return RobotShare::default();
        };
        let tr = |m: &DMatrix<f64>, from: usize| (from..from + 3).map(|k| m[(k, k)]).sum::<f64>();
        let share = |from: usize| {
            let (alone, all) = (tr(&e, from), tr(&w, from));
            if all > 0.0 {
                (1.0 - alone / all).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        RobotShare {
            rotation: share(0),
            translation: share(3),
        }
    }
}

/// A least-squares pass for the noise scale the Huber bound is measured in, the Huber fit, and
/// the robot noise given (or estimated for the covariance).
fn fit_round(problem: &HandEyeProblem, state: State, options: &PixelFitOptions) -> Option<Round> {
    let first = minimize(problem, state, Loss::Squared)?;
    let first_end = first.end.as_ref()?;
    let corners = first_end.extra.len() / 2;
    let params = 12 + problem.intrinsic_columns().len();
    let dof = (2 * corners).saturating_sub(params).max(1) as f64;
    let sigma0 = options.pixel_noise.unwrap_or((first_end.cost / dof).sqrt().max(1e-6));
    let mut fit = minimize(problem, first.state, Loss::Huber(HUBER_SIGMAS * sigma0))?;
    // Robot noise the user gave weighs the stations: the maximum-likelihood fit under it, as the
    // pose-level `ml` does.
    let bound = HUBER_SIGMAS * sigma0;
    let (sigma, picture_noise) = noise_components(problem, &fit.state, bound, options.pixel_noise)?;
    let exact_normal = fit.end.as_ref().map(|e| e.normal.clone());
    // Otherwise the robot noise is what the pictures show of it ([`robot_noise`]), re-estimated
    // once at the fit it weighs, and weighed by only if that fit predicts left-out pictures
    // better than the fit that takes the robot poses as exact ([`held_out_rms`]). An arm's pose
    // errs alike at every station, and weighing by it is worth up to ten times in X's accuracy;
    // a "robot" whose poses come from another camera's PnP (the stereo rig) errs along its own
    // optical axis, and an arm's model of it moved the rig's X five times further from
    // stereoCalibrate's. The left-out pictures tell the two apart ([`EXACT_MARGIN`]).
    let mut held_out = None;
    let mut shown = PoseNoise::default();
    let robot = match options.robot_noise {
        Some(r) => {
            // What the pictures show of the robot's noise, to check the noise given against.
            shown = robot_noise(problem, &fit.state, bound, sigma)?;
            r
        }
        None => {
            let first = robot_noise(problem, &fit.state, bound, sigma)?;
            if first.is_zero() {
                first
            } else {
                let exact = fit.clone();
                fit = minimize(
                    &problem.weighed_by(first, sigma),
                    fit.state,
                    Loss::Huber(HUBER_SIGMAS * sigma),
                )?;
                let robot = robot_noise(problem, &fit.state, bound, sigma)?;
                shown = robot;
                let scores = (
                    held_out_rms(problem, &exact.state),
                    held_out_rms(&problem.weighed_by(robot, sigma), &fit.state),
                );
                held_out = Some(HeldOut {
                    exact: scores.0.unwrap_or(f64::INFINITY),
                    weighed: scores.1.unwrap_or(f64::INFINITY),
                    robot,
                });
                match scores {
                    (Some(e), Some(w)) if e >= (1.0 - EXACT_MARGIN) * w || e > EXACT_MAX_PIXEL_SIGMAS * sigma => robot,
                    // The test tells an arm's pose error from a camera's PnP posing the "robot"
                    // (the stereo rig). A robot whose motions leave part of X free is an arm, and
                    // its pictures, all taken from one side, tell the two apart badly: on 60
                    // SCARA eye-in-hand runs it took the poses as exact twice, X 1.5 mm off where
                    // weighing put it within 0.2 mm.
                    _ if !problem.held.is_empty() => robot,
                    _ => {
                        fit = exact;
                        PoseNoise::default()
                    }
                }
            }
        }
    };
    let weighed = problem.weighed_by(robot, sigma);
    let (information, picture_noise) = if !robot.is_zero() {
        fit = minimize(&weighed, fit.state, Loss::Huber(HUBER_SIGMAS * sigma))?;
        (None, PictureNoise::default())
    } else if options.robot_noise.is_some() {
        (None, PictureNoise::default())
    } else {
        // Nothing of the robot's shows: what moves whole pictures beyond the pixels' noise only
        // widens the covariance (a sandwich). Weighing by that estimate instead moved the stereo
        // rig's X five times further from stereoCalibrate's: an estimate of a picture's move in
        // the board's frame says how much it moves, not which source moved it.
        let middle = sandwich_middle(&weighed, &fit.state, bound, sigma, &picture_noise)?;
        (Some(middle), picture_noise)
    };
    Some(Round {
        fit,
        sigma,
        information,
        picture_noise,
        robot_noise: robot,
        exact_normal,
        held_out,
        robot_shown: shown,
    })
}

/// The left-out test of an estimated robot noise: the RMS reprojection error of each picture
/// predicted by a fit of the others, with the robot poses taken as exact and weighed by the
/// robot noise the pictures show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldOut {
    /// With the robot poses taken as exact, pixels.
    pub exact: f64,
    /// Weighed by [`HeldOut::robot`], pixels.
    pub weighed: f64,
    /// The robot noise the pictures show.
    pub robot: PoseNoise,
}

/// The RMS reprojection error of each active station predicted by a fit of the others, pixels,
/// the fit of the others one Gauss–Newton step from `state` (the fit of all): with `Nᵢ`, `gᵢ`
/// station i's share of the normal matrix and gradient (weighed as the problem weighs), the others'
/// optimum is `state + δ`, `δ = −(N − Nᵢ)⁻¹ (g − gᵢ)`, and station i's plain reprojection error
/// there `rᵢ + Jᵢ δ`. Exact for a linear problem; here a step of a few microradians from an
/// optimum, and a hundred times cheaper than refitting every fold.
fn held_out_rms(problem: &HandEyeProblem, state: &State) -> Option<f64> {
    let exact = HandEyeProblem {
        robot: None,
        ..*problem
    };
    let want = Want {
        jacobian: true,
        ..Want::default()
    };
    let mut shares = vec![];
    for s in problem.active_stations() {
        let fitted = problem.station_rows(s, state, want)?;
        let plain = exact.station_rows(s, state, want)?;
        let normal = fitted.jacobian.transpose() * &fitted.jacobian;
        let gradient = fitted.jacobian.transpose() * &fitted.residuals;
        shares.push((normal, gradient, plain));
    }
    if shares.len() < 4 {
        return None;
    }
    let (held_r, held_j) = problem.held_rows(state);
    let (mut normal, mut gradient) = (held_j.transpose() * &held_j, held_j.transpose() * &held_r);
    for (n, g, _) in &shares {
        normal += n;
        gradient += g;
    }
    let (mut sum, mut count) = (0.0, 0usize);
    for (n, g, plain) in &shares {
        let others = (&normal - n).cholesky()?;
        let step = -others.solve(&(&gradient - g));
        sum += (&plain.residuals + &plain.jacobian * step).norm_squared();
        count += plain.residuals.len() / 2;
    }
    Some((sum / count.max(1) as f64).sqrt())
}

/// The robot's noise the pictures show at `state`, σ per axis, by maximum likelihood over its two
/// variance components. Each picture's residuals (corners beyond `bound` pixels left out) give the
/// robot move that best explains them, δᵢ = (GᵢᵀGᵢ)⁻¹ Gᵢᵀ rᵢ (Gᵢ: the rows' derivative with respect
/// to the robot pose), which scatters by `Cᵢ + D`: `Cᵢ = σ² (GᵢᵀGᵢ)⁻¹` from the pixel noise and
/// `D = diag(σ_rr² I, σ_rt² I)` from the robot. D solves the likelihood equations
/// `Σᵢ δᵢᵀ Pᵢ Eₖ Pᵢ δᵢ · n / (n − 2) = Σᵢ tr(Pᵢ Eₖ)` (Pᵢ = (Cᵢ + D)⁻¹, Eₖ the rotation or
/// translation block; n / (n − 2) for the twelve parameters the n stations share, as in
/// [`noise_components`]) by Fisher scoring, each level held at zero where the pixels explain
/// the moves alone. Unlike a picture's move in the board's frame, the robot's is the same kind of
/// error at every station, so weighing by it is a model of the cell, not of one recording.
fn robot_noise(problem: &HandEyeProblem, state: &State, bound: f64, sigma: f64) -> Option<PoseNoise> {
    let exact = HandEyeProblem {
        robot: None,
        ..*problem
    };
    let want = Want {
        robot: true,
        ..Want::default()
    };
    let mut moves = vec![];
    for s in problem.active_stations() {
        let all = exact.station_rows(s, state, want)?;
        let keep = rows_within(&all.residuals, bound);
        if keep.len() < 8 {
            continue;
        }
        let r = all.residuals.select_rows(keep.iter());
        let g = all.robot.select_rows(keep.iter());
        let gtg = Matrix6::from_fn(|i, j| g.column(i).dot(&g.column(j)));
        let Some(inverse) = gtg.try_inverse() else { continue };
        let gtr = Vector6::from_fn(|i, _| g.column(i).dot(&r));
        moves.push((inverse * gtr, inverse * (sigma * sigma)));
    }
    if moves.len() < 4 {
        return Some(PoseNoise::default());
    }
    let n = moves.len() as f64;
    let inflation = n / (n - 2.0);
    let block = |k: usize| Matrix6::from_fn(|i, j| if i == j && i / 3 == k { 1.0 } else { 0.0 });
    let e = [block(0), block(1)];
    // Start where the moves' excess over the pixels' share says, per block.
    let mut theta = [0.0f64; 2];
    for (k, ek) in e.iter().enumerate() {
        let excess: f64 = moves
            .iter()
            .map(|(d, c)| (ek * d).norm_squared() * inflation - (ek * c).trace())
            .sum();
        theta[k] = (excess / (3.0 * n)).max(0.0);
    }
    for _ in 0..ROBOT_NOISE_ITERATIONS {
        let (mut q, mut tr, mut fisher) = ([0.0f64; 2], [0.0f64; 2], nalgebra::Matrix2::<f64>::zeros());
        for (d, c) in &moves {
            let p = (c + e[0] * theta[0] + e[1] * theta[1]).try_inverse()?;
            let pd = p * d;
            let pe = [p * e[0], p * e[1]];
            for k in 0..2 {
                q[k] += (pd.transpose() * e[k] * pd)[0] * inflation;
                tr[k] += pe[k].trace();
                for l in 0..2 {
                    fisher[(k, l)] += pe[k].component_mul(&pe[l].transpose()).sum();
                }
            }
        }
        // Levels at zero that their equation pulls below it take no step.
        let active: Vec<usize> = (0..2).filter(|&k| theta[k] > 0.0 || q[k] > tr[k]).collect();
        let mut change: f64 = 0.0;
        match active.as_slice() {
            [] => break,
            [k] => {
                let step = (q[*k] - tr[*k]) / fisher[(*k, *k)];
                let before = theta[*k];
                theta[*k] = (before + step).max(0.0);
                change = (theta[*k] - before).abs() / before.max(theta[*k]).max(f64::MIN_POSITIVE);
            }
            _ => {
                let step = fisher.try_inverse()? * nalgebra::Vector2::new(q[0] - tr[0], q[1] - tr[1]);
                for k in 0..2 {
                    let before = theta[k];
                    theta[k] = (before + step[k]).max(0.0);
                    change = change.max((theta[k] - before).abs() / before.max(theta[k]).max(f64::MIN_POSITIVE));
                }
            }
        }
        if change < 1e-6 {
            break;
        }
    }
    Some(PoseNoise {
        rotation: theta[0].sqrt(),
        translation: theta[1].sqrt(),
    })
}

/// The robot poses are taken as exact after all only when that predicts left-out pictures better
/// by more than this fraction: where the robot's noise is real the held-out error is mostly that
/// noise's, and both models predict within a few per cent of each other (0.5 % apart on a
/// simulated run where weighing is worth 3× in X), while the stereo rig's camera-posed "robot"
/// predicts 1.9× worse weighed.
const EXACT_MARGIN: f64 = 0.1;

/// ... and only when, taken as exact, they predict left-out pictures within this many times the
/// pixels' noise. Exact robot poses predict a left-out picture to about the pixels' noise (the
/// stereo rig's camera-posed "robot": 2.8–3.1 σ); an arm's 0.1° and 0.5 mm put it 88 σ off on
/// ten planned stations (issue 22), where chance had the exact model predict 1.22× better and X
/// came out 6 mm off instead of 0.4 mm weighed. A margin alone cannot tell those from the rig with
/// OpenCV's corner window (1.28× better exact, and exact is right there).
const EXACT_MAX_PIXEL_SIGMAS: f64 = 10.0;

/// Fisher-scoring iterations of [`robot_noise`] at most.
const ROBOT_NOISE_ITERATIONS: usize = 30;

/// Each station's RMS reprojection error at `state`, pixels.
fn station_rms(problem: &HandEyeProblem, state: &State) -> Option<Vec<f64>> {
    let (all, _) = problem.evaluate(state, false)?;
    let mut rms = Vec::with_capacity(problem.stations.len());
    let mut at = 0;
    for s in problem.stations {
        let n = s.object.len();
        rms.push((all.rows(at, 2 * n).norm_squared() / n as f64).sqrt());
        at += 2 * n;
    }
    Some(rms)
}

/// The covariance of X and the 1σ of the intrinsics that moved (in `PARAMETERS` order; fx follows
/// fy under fix_aspect). Of (ω_W, τ_W): σ² N⁻¹ from the (weighed) normal matrix N, or N⁻¹ M N⁻¹
/// with the estimated robot noise in M; then onto X: δ_X = −R_X ω, δt_X = −R_X τ.
fn covariances(
    problem: &HandEyeProblem,
    round: &Round,
    x: &Transform,
    options: &PixelFitOptions,
) -> (Option<Matrix6<f64>>, Option<[f64; 9]>) {
    let sigma = round.sigma;
    let full = round
        .fit
        .end
        .as_ref()
        .and_then(|end| end.normal.clone().try_inverse())
        .map(|inverse| match &round.information {
            None => &inverse * (sigma * sigma),
            Some(middle) => &inverse * middle * &inverse,
        });
    let covariance = full.as_ref().map(|cov| {
        let omega = Matrix6::from_fn(|i, j| cov[(i, j)]);
        let mut conv = Matrix6::zeros();
        conv.fixed_view_mut::<3, 3>(0, 0).copy_from(&-x.rotation);
        conv.fixed_view_mut::<3, 3>(3, 3).copy_from(&-x.rotation);
        conv * omega * conv.transpose()
    });
    let camera_sigma = full.as_ref().filter(|_| options.refine_camera).map(|cov| {
        let mut sd = [0.0; 9];
        for (k, &p) in problem.intrinsic_columns().iter().enumerate() {
            sd[p] = cov[(12 + k, 12 + k)].max(0.0).sqrt();
        }
        if options.flags.fix_aspect {
            sd[0] = sd[1];
        }
        sd
    });
    (covariance, camera_sigma)
}

/// The RMS over the active stations' corners, pixels.
fn inlier_rms(station_rms: &[f64], stations: &[StationCorners], active: &[bool]) -> f64 {
    let (sum, n) = station_rms
        .iter()
        .zip(stations)
        .zip(active)
        .filter(|(_, a)| **a)
        .fold((0.0, 0usize), |(s, n), ((r, st), _)| {
            (s + r * r * st.object.len() as f64, n + st.object.len())
        });
    (sum / n.max(1) as f64).sqrt()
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
        corners_with_robot_noise(setup, seed, noise_px, 0.0, 0.0)
    }

    /// The same with the recorded robot poses off by σ per axis (degrees, millimetres).
    fn corners_with_robot_noise(
        setup: Setup,
        seed: u64,
        noise_px: f64,
        robot_deg: f64,
        robot_mm: f64,
    ) -> (Vec<StationCorners>, handeye::Simulation) {
        let sim = simulate(&SimulationConfig {
            stations: 15,
            setup,
            seed,
            noise: handeye::NoiseModel {
                robot_rot: robot_deg.to_radians(),
                robot_trans: robot_mm * 1e-3,
                ..Default::default()
            },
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

    /// X's error as its covariance states it: (δ, t_true − t_est), `R_true = exp([δ]×) R_est`.
    fn error_of(fit: &PixelFit, sim: &handeye::Simulation) -> Vector6<f64> {
        let dr =
            nalgebra::Rotation3::from_matrix_unchecked(sim.transform.rotation * fit.transform.rotation.transpose())
                .scaled_axis();
        let dt = sim.transform.translation - fit.transform.translation;
        Vector6::new(dr.x, dr.y, dr.z, dt.x, dt.y, dt.z)
    }

    /// The fit from a start a little off the truth.
    fn fit_near_truth(
        setup: Setup,
        stations: &[StationCorners],
        sim: &handeye::Simulation,
        options: &PixelFitOptions,
    ) -> PixelFit {
        fit_pixels(
            setup,
            stations,
            &camera(),
            (&nudged(&sim.transform), &nudged(&sim.target)),
            &[],
            options,
        )
        .unwrap()
    }

    fn nudged(t: &Transform) -> Transform {
        Transform::new(
            exp_rotation(&Vector3::new(0.01, -0.02, 0.015)) * t.rotation,
            t.translation + Vector3::new(0.003, -0.002, 0.004),
        )
    }

    #[test]
    fn exact_pixels_give_x_exactly_in_both_setups() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let (stations, sim) = corners(setup, 3, 0.0);
            let fit = fit_near_truth(setup, &stations, &sim, &PixelFitOptions::default());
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
        let fit = fit_near_truth(setup, &stations, &sim, &PixelFitOptions::default());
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
        let fit = fit_near_truth(setup, &stations, &sim, &PixelFitOptions::default());
        assert_eq!(fit.outliers, vec![4]);
        assert!(fit.transform.translation_distance(&sim.transform) < 1e-3);
    }

    /// The rows' derivative with respect to the robot pose against central differences of the
    /// reprojection with `base_T_gripper` perturbed as `handeye` perturbs it.
    #[test]
    fn robot_derivative_matches_finite_differences() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let (stations, sim) = corners(setup, 4, 0.0);
            let active = vec![true; stations.len()];
            let problem = HandEyeProblem {
                setup,
                stations: &stations,
                active: &active,
                refine_camera: false,
                flags: CalibrationFlags::default(),
                robot: None,
                held: &[],
                held_pixels: HELD_PIXELS,
            };
            let state = (nudged(&sim.transform).inverse(), nudged(&sim.target), camera());
            let s = &stations[2];
            let rows = problem
                .station_rows(
                    s,
                    &state,
                    Want {
                        robot: true,
                        ..Want::default()
                    },
                )
                .unwrap();
            let h = 1e-7;
            for k in 0..6 {
                let shifted = |sign: f64| {
                    let mut d = [0.0; 6];
                    d[k] = sign * h;
                    let t = &s.base_t_gripper;
                    let moved = StationCorners {
                        base_t_gripper: Transform::new(
                            exp_rotation(&Vector3::new(d[0], d[1], d[2])) * t.rotation,
                            t.translation + Vector3::new(d[3], d[4], d[5]),
                        ),
                        ..s.clone()
                    };
                    problem.station_rows(&moved, &state, Want::default()).unwrap().residuals
                };
                let numeric = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
                let analytic = rows.robot.column(k);
                let scale = numeric.amax().max(1.0);
                assert!(
                    (&numeric - analytic).amax() < 1e-4 * scale,
                    "{setup} column {k}: {} vs {}",
                    numeric.amax(),
                    analytic.amax()
                );
            }
        }
    }

    /// Robot poses off by 0.1° / 0.5 mm, which the fit is not told: it estimates the robot's noise
    /// from the pictures (within half of the truth in every run, the mean within 15 %: at 15 stations the translation comes out 12 % low), and X's
    /// error is within 1.15× that of the fit told the truth, over 12 runs of both setups, and
    /// less than half the error of the fit that takes the robot as exact (0.35× measured).
    #[test]
    fn the_robot_noise_is_estimated_from_the_pictures() {
        let (mut est, mut told, mut exact, mut rot, mut trans) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let runs = 12;
        for seed in 0..runs {
            let setup = if seed % 2 == 0 {
                Setup::EyeInHand
            } else {
                Setup::EyeToHand
            };
            let (stations, sim) = corners_with_robot_noise(setup, 300 + seed, 0.1, 0.1, 0.5);
            let error = |robot_noise| {
                let options = PixelFitOptions {
                    robot_noise,
                    ..PixelFitOptions::default()
                };
                let fit = fit_near_truth(setup, &stations, &sim, &options);
                (fit.transform.translation_distance(&sim.transform).powi(2), fit)
            };
            let (e, fit) = error(None);
            assert!(matches!(fit.robot_source, RobotNoise::Estimated { .. }));
            let (r, t) = (
                fit.robot_noise.rotation.to_degrees() / 0.1,
                fit.robot_noise.translation / 0.5e-3,
            );
            assert!(
                (0.5..1.5).contains(&r) && (0.5..1.5).contains(&t),
                "seed {seed}: {r} {t} {:?}",
                fit.held_out
            );
            rot += r / runs as f64;
            trans += t / runs as f64;
            est += e;
            told += error(Some(PoseNoise {
                rotation: 0.1f64.to_radians(),
                translation: 0.5e-3,
            }))
            .0;
            exact += error(Some(PoseNoise::default())).0;
        }
        assert!((rot - 1.0).abs() < 0.15 && (trans - 1.0).abs() < 0.15, "{rot} {trans}");
        let (est, told, exact) = (est.sqrt(), told.sqrt(), exact.sqrt());
        assert!(est < 1.15 * told, "{est} vs told {told}");
        assert!(est < 0.5 * exact, "{est} vs exact {exact}");
    }

    /// Robot poses off by 0.05° / 0.2 mm, which the fit is not told: the robot's noise (or the
    /// pictures' pose noise) is estimated, and X lands within the reported 3σ on every axis in at least 18 of 20 runs (and so it
    /// does when the fit is told the robot noise). Counting
    /// every corner as independent (the covariance σ² N⁻¹ alone) the same runs fall outside 3σ most of
    /// the time, which is what this test is here to catch.
    #[test]
    fn unmodelled_robot_noise_widens_the_uncertainty_to_cover_the_error() {
        let (mut covered, mut naive_covered, mut told_covered) = (0, 0, 0);
        for seed in 0..20 {
            let setup = if seed % 2 == 0 {
                Setup::EyeInHand
            } else {
                Setup::EyeToHand
            };
            let (stations, sim) = corners_with_robot_noise(setup, 100 + seed, 0.1, 0.05, 0.2);
            // Whether X lands within 3σ on every axis of what a fit with `robot_noise` reports.
            let covers = |robot_noise: Option<PoseNoise>| {
                let options = PixelFitOptions {
                    robot_noise,
                    ..PixelFitOptions::default()
                };
                let fit = fit_near_truth(setup, &stations, &sim, &options);
                if robot_noise.is_none() {
                    // Either the robot's noise is weighed by, or what moves whole pictures widens σ.
                    let weighed = !fit.robot_noise.is_zero();
                    assert!(weighed || (fit.picture_noise.rotation() > 0.0 && fit.picture_noise.translation() > 0.0));
                }
                let c = fit.covariance.unwrap();
                let error = error_of(&fit, &sim);
                (0..6).all(|k| error[k].abs() < 3.0 * c[(k, k)].sqrt()) as usize
            };
            covered += covers(None);
            // The covariance a fit with no picture noise reports on the same pixels.
            naive_covered += covers(Some(PoseNoise::default()));
            // Told the robot noise, the fit weighs the stations by it, and its own covariance covers.
            told_covered += covers(Some(PoseNoise {
                rotation: 0.05f64.to_radians(),
                translation: 0.2e-3,
            }));
        }
        assert!(covered >= 18, "{covered} of 20 within 3σ");
        assert!(
            told_covered >= 18,
            "{told_covered} of 20 within 3σ when told the robot noise"
        );
        assert!(naive_covered <= 10, "{naive_covered} of 20 within the pixel-only 3σ");
    }

    /// Issue 17: the covariance holds with the robot's noise estimated. Robot poses off by 0.1° /
    /// 0.5 mm, corners by 0.1 px, 20 runs of both setups: the median |error| / σ over the six axes of X
    /// is within 0.5–0.85 (a Gaussian's is 0.674; 0.637 measured over 30 runs), and the fit is
    /// weighed by the robot noise in at least 18 of the 20.
    #[test]
    fn the_uncertainty_holds_with_the_robot_noise_estimated() {
        let (mut ratios, mut weighed) = (vec![], 0);
        for seed in 0..20 {
            let setup = if seed % 2 == 0 {
                Setup::EyeInHand
            } else {
                Setup::EyeToHand
            };
            let (stations, sim) = corners_with_robot_noise(setup, 500 + seed, 0.1, 0.1, 0.5);
            let fit = fit_near_truth(setup, &stations, &sim, &PixelFitOptions::default());
            weighed += !fit.robot_noise.is_zero() as usize;
            let c = fit.covariance.unwrap();
            let e = error_of(&fit, &sim);
            ratios.extend((0..6).map(|k| e[k].abs() / c[(k, k)].sqrt()));
        }
        ratios.sort_by(f64::total_cmp);
        let median = ratios[ratios.len() / 2];
        assert!((0.5..0.85).contains(&median), "median |e|/σ {median}");
        // The left-out test keeps the robot poses exact in a run or two where both predict alike.
        assert!(weighed >= 18, "{weighed} of 20 weighed by the robot noise");
    }
}
