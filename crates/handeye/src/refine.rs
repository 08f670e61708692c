//! Maximum-likelihood refinement of X and the second constant from the absolute poses (the A X = Z B
//! form: no motion pairs), with its covariance.
//!
//! Model: station i predicts the sensor observation `Pᵢ = W Aᵢ Z`, with `W = X⁻¹`, `Aᵢ = T6ᵢ⁻¹` and Z
//! the second constant. The measured observation `Mᵢ = OBJᵢ` differs by the sensor's noise,
//! `R_M = exp([δᵢ]×) R_P` and `t_M = t_P + εᵢ`, with δ ~ N(0, σ_r² I) and ε ~ N(0, σ_t² I) (the model
//! `handeye::simulate` draws from). With robot-pose noise (`base_T_gripper` perturbed the same way,
//! σ_rr and σ_rt) each station's 6×6 residual covariance becomes `Σᵢ = diag(σ_r², σ_t²) + Gᵢ Σ_robot Gᵢᵀ`,
//! `Gᵢ` the residual's derivative with respect to the robot pose (by central differences). The
//! estimate minimises `Σᵢ wᵢ rᵢᵀ Σᵢ⁻¹ rᵢ` with `rᵢ = (δᵢ, εᵢ)` and station weights wᵢ: 1, or 0 for a
//! station left out as an outlier.
//!
//! Parametrisation: W is perturbed on the left, `W ← (exp[ω_r], ω_t) W`, and Z on the right,
//! `Z ← Z (exp[ζ_r], ζ_t)`: twelve parameters, each step a proper rotation, no Euler angles and no
//! singularities. The Jacobian is analytic: for the rotation residual `∂δ/∂(ω_r, ζ_r) = −J_r⁻¹(δ)
//! (I, R_P)` with `J_r` the right Jacobian of SO(3); for the translation residual
//! `∂ε/∂(ω_r, ω_t, ζ_t) = ([t_P]×, −I, −R_P)`. Levenberg–Marquardt on these twelve parameters is a
//! small, dependency-free loop; the maintained least-squares crates would need a dynamic-size residual
//! vector of 6n rows per iteration, where this accumulates the 12×12 normal equations station by
//! station, which is what makes 100,000 stations affordable.
//!
//! Covariance: `(Σᵢ Jᵢᵀ Σᵢ⁻¹ Jᵢ)⁻¹` at the optimum, whose (ω_r, ω_t) block maps to X by
//! `δ_X = −R_X ω_r`, `δt_X = −R_X ω_t` (a left perturbation of W is a right perturbation of X).
//! Reported as a rotation `R_true = exp([δ]×) R_est` and a translation offset, both in the axes of X's
//! parent frame (the gripper frame eye-in-hand, the base frame eye-to-hand), order
//! (δx, δy, δz, tx, ty, tz), units rad and m.

use crate::lm::{self, FitStatus, LeastSquares, Linearization, LmOptions};
use crate::rotation::{exp_rotation, log_rotation, skew};
use crate::station::{Frame, Setup, Station};
use crate::transform::Transform;
use nalgebra::{Const, Matrix3, Matrix6, SMatrix, SVector, Vector3, Vector6};

/// Given noise below this fraction of the noise the residuals show is warned of: χ² per degree of
/// freedom beyond 4, which 6 stations reach by chance less than once in a million.
pub const NOISE_BELOW_DATA_FRACTION: f64 = 0.5;

/// 12 × 12 normal matrix of the refinement.
pub(crate) type Normal = SMatrix<f64, 12, 12>;
/// 12-vector of parameters or gradient.
pub(crate) type Params = SVector<f64, 12>;
/// 6 × 12 Jacobian of one station's residual.
type Jacobian = SMatrix<f64, 6, 12>;

/// The noise the user gave: levels not given are estimated from the data with X
/// (restricted maximum likelihood over the variance components).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoiseSpec {
    /// Sensor rotation σ, radians, if known.
    pub sensor_rot: Option<f64>,
    /// Sensor translation σ, metres, if known.
    pub sensor_trans: Option<f64>,
    /// Robot rotation σ, radians, if known.
    pub robot_rot: Option<f64>,
    /// Robot translation σ, metres, if known.
    pub robot_trans: Option<f64>,
}

impl NoiseSpec {
    /// Whether both robot levels are given (nothing of the robot's to estimate).
    pub fn robot_given(&self) -> bool {
        self.robot_rot.is_some() && self.robot_trans.is_some()
    }
}

/// What the refinement of the `ml` method found beyond X and the second constant.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// The noise used for the weights and the covariance.
    pub noise: NoiseModel,
    /// The noise the inliers' residuals show at the optimum, whether or not noise was given: the
    /// sensor's (the dof-corrected estimate) and, when the robot's was given, the robot's as the
    /// variance components estimate it (0 where they cannot tell). Given noise far below it is a
    /// mistake worth naming.
    pub noise_shown: NoiseModel,
    /// Whether the sensor noise was estimated from the residuals (else given).
    pub noise_estimated: bool,
    /// Where the robot's noise levels in [`Refinement::noise`] came from.
    pub robot_noise: RobotNoise,
    /// How much of X's variance the robot's noise accounts for, under [`Refinement::noise`].
    pub robot_share: RobotShare,
    /// Covariance of X, if the final normal matrix is invertible.
    pub uncertainty: Option<Uncertainty>,
    /// 0-based indices of stations judged bad and left out.
    pub outliers: Vec<usize>,
    /// Whether RANSAC ran (some station looked bad at first).
    pub ransac: bool,
    /// Levenberg–Marquardt iterations of the final fit.
    pub iterations: usize,
    /// How the final fit ended.
    pub status: FitStatus,
}

/// Where the robot's noise levels came from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RobotNoise {
    /// As given (both levels), or taken as 0 where the data cannot tell.
    #[default]
    Given,
    /// Estimated from the residuals with X (restricted maximum likelihood).
    Estimated {
        /// Whether the data tell the robot's rotation noise from the sensor's; if not, it is
        /// reported as 0 and the sensor's level carries it.
        rotation_separable: bool,
        /// The same for the translation noise (never, from poses alone).
        translation_separable: bool,
    },
}

/// The robot's share of X's variance, rotation and translation each (0: the sensor limits X, 1:
/// the robot does).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotShare {
    /// Of the rotation's variance.
    pub rotation: f64,
    /// Of the translation's variance.
    pub translation: f64,
}

/// Noise levels, σ per axis: radians and metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoiseModel {
    /// Sensor rotation σ, radians.
    pub sensor_rot: f64,
    /// Sensor translation σ, metres.
    pub sensor_trans: f64,
    /// Robot rotation σ, radians (0: robot poses taken as exact).
    pub robot_rot: f64,
    /// Robot translation σ, metres.
    pub robot_trans: f64,
}

/// The covariance of X at the optimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uncertainty {
    /// 6×6 covariance of (δx, δy, δz, tx, ty, tz): rotation in rad, translation in m, parent-frame axes.
    pub covariance: Matrix6<f64>,
    /// 1σ of the rotation about each parent-frame axis, radians.
    pub rotation_1sigma: Vector3<f64>,
    /// 1σ of the translation along each parent-frame axis, metres.
    pub translation_1sigma: Vector3<f64>,
}

impl Uncertainty {
    /// The uncertainty a covariance of X (in [`Uncertainty::covariance`]'s order and units) states,
    /// with each axis's 1σ read off its diagonal.
    pub fn from_covariance(covariance: Matrix6<f64>) -> Uncertainty {
        let sd = |i: usize| covariance[(i, i)].max(0.0).sqrt();
        Uncertainty {
            covariance,
            rotation_1sigma: Vector3::new(sd(0), sd(1), sd(2)),
            translation_1sigma: Vector3::new(sd(3), sd(4), sd(5)),
        }
    }
}

/// One station as the refinement sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Observation {
    /// `Aᵢ = T6ᵢ⁻¹`.
    pub a: Transform,
    /// The measured `OBJᵢ`.
    pub measured: Transform,
    /// The robot pose `base_T_gripper` as recorded (its noise is what robot noise perturbs).
    pub base_t_gripper: Transform,
    /// Whether `Aᵢ` is the inverse of `base_T_gripper` (eye-in-hand) or equal to it (eye-to-hand).
    pub a_is_inverse: bool,
}

/// The stations as the refinement sees them, `robot_poses` being each station's T6 for `setup`
/// ([`Setup::robot_pose`]): `Aᵢ = T6ᵢ⁻¹` and the measured `OBJᵢ`.
pub(crate) fn observations(robot_poses: &[Transform], stations: &[Station], setup: Setup) -> Vec<Observation> {
    robot_poses
        .iter()
        .zip(stations)
        .map(|(t6, s)| Observation {
            a: t6.inverse(),
            measured: s.sensor_T_target,
            base_t_gripper: s.base_T_gripper,
            a_is_inverse: setup == Setup::EyeInHand,
        })
        .collect()
}

/// The right-Jacobian inverse of SO(3) at φ: `log(exp(φ) exp(−u)) ≈ φ − J_r⁻¹(φ) u`.
fn right_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let k = skew(phi);
    let c = if theta < 1e-4 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    };
    Matrix3::identity() + 0.5 * k + c * k * k
}

/// Residual of one observation for given W and Z: (δ, ε) and the prediction.
pub(crate) fn residual(obs: &Observation, a: &Transform, w: &Transform, z: &Transform) -> (Vector6<f64>, Transform) {
    let p = *w * *a * *z;
    let delta = log_rotation(&(obs.measured.rotation * p.rotation.transpose()));
    let eps = obs.measured.translation - p.translation;
    (Vector6::new(delta.x, delta.y, delta.z, eps.x, eps.y, eps.z), p)
}

pub(crate) fn jacobian(r: &Vector6<f64>, p: &Transform) -> Jacobian {
    let jinv = right_jacobian_inverse(&Vector3::new(r[0], r[1], r[2]));
    let mut j = Jacobian::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&-jinv);
    j.fixed_view_mut::<3, 3>(0, 6).copy_from(&(-jinv * p.rotation));
    j.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&p.translation));
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&-Matrix3::identity());
    j.fixed_view_mut::<3, 3>(3, 9).copy_from(&-p.rotation);
    j
}

fn apply(w: &Transform, z: &Transform, d: &Params) -> (Transform, Transform) {
    let e = Transform::new(
        exp_rotation(&Vector3::new(d[0], d[1], d[2])),
        Vector3::new(d[3], d[4], d[5]),
    );
    let f = Transform::new(
        exp_rotation(&Vector3::new(d[6], d[7], d[8])),
        Vector3::new(d[9], d[10], d[11]),
    );
    (e * *w, *z * f)
}

/// The inverse residual covariance of every observation: one shared diagonal when only the sensor is
/// noisy (the common case, and the cheap one), or a full 6×6 matrix per station with robot noise.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Information {
    /// The same diagonal for every station.
    Shared(Vector6<f64>),
    /// One matrix per station.
    PerStation(Vec<Matrix6<f64>>),
}

impl Information {
    /// `rᵀ Λᵢ r`.
    pub(crate) fn quadratic(&self, i: usize, r: &Vector6<f64>) -> f64 {
        match self {
            Information::Shared(d) => r.component_mul(r).dot(d),
            Information::PerStation(m) => (r.transpose() * m[i] * r)[0],
        }
    }

    /// `Jᵀ Λᵢ`.
    fn weighted_transpose(&self, i: usize, j: &Jacobian) -> SMatrix<f64, 12, 6> {
        match self {
            Information::Shared(d) => {
                let mut t = j.transpose();
                for k in 0..6 {
                    t.column_mut(k).scale_mut(d[k]);
                }
                t
            }
            Information::PerStation(m) => j.transpose() * m[i],
        }
    }

    /// `rᵢᵀ Λᵢ rᵢ` for every station.
    pub(crate) fn mahalanobis(&self, res: &[Vector6<f64>]) -> Vec<f64> {
        res.iter().enumerate().map(|(i, r)| self.quadratic(i, r)).collect()
    }
}

/// The information of each observation under a noise model at (W, Z).
pub(crate) fn information(obs: &[Observation], w: &Transform, z: &Transform, noise: &NoiseModel) -> Information {
    let (r2, t2) = (noise.sensor_rot.powi(2), noise.sensor_trans.powi(2));
    if noise.robot_rot == 0.0 && noise.robot_trans == 0.0 {
        return Information::Shared(Vector6::new(1.0 / r2, 1.0 / r2, 1.0 / r2, 1.0 / t2, 1.0 / t2, 1.0 / t2));
    }
    let sensor = Matrix6::from_diagonal(&Vector6::new(r2, r2, r2, t2, t2, t2));
    let (rr2, rt2) = (noise.robot_rot.powi(2), noise.robot_trans.powi(2));
    let robot = Matrix6::from_diagonal(&Vector6::new(rr2, rr2, rr2, rt2, rt2, rt2));
    Information::PerStation(
        obs.iter()
            .map(|o| {
                let g = robot_jacobian(o, w, z);
                (sensor + g * robot * g.transpose())
                    .try_inverse()
                    .unwrap_or_else(Matrix6::zeros)
            })
            .collect(),
    )
}

/// ∂(δ, ε)/∂(ρ, ε_robot), the residual's derivative with respect to the recorded robot pose
/// perturbed as `simulate` perturbs it, `base_T_gripper ← (exp([ρ]×) R, t + ε_robot)`. With
/// `u = ∂(log of P's rotation change)`, `log(exp(δ) exp(u)) ≈ δ + J_r⁻¹(δ) u`:
/// - eye-in-hand (`A = T6⁻¹`): `R_P ← exp(−R_W R6ᵀ ρ) R_P`, `t_P ← t_P − R_W R6ᵀ (ρ × (t_Z − t6) + ε)`;
/// - eye-to-hand (`A = T6`): `R_P ← exp(R_W ρ) R_P`, `t_P ← t_P + R_W (ρ × R6 t_Z + ε)`.
pub(crate) fn robot_jacobian(o: &Observation, w: &Transform, z: &Transform) -> Matrix6<f64> {
    let (r, _) = residual(o, &o.a, w, z);
    let jinv = right_jacobian_inverse(&Vector3::new(r[0], r[1], r[2]));
    let t6 = &o.base_t_gripper;
    let (to_p, lever) = if o.a_is_inverse {
        let back = w.rotation * t6.rotation.transpose();
        (back, -(z.translation - t6.translation))
    } else {
        (-w.rotation, -(t6.rotation * z.translation))
    };
    // Eye-in-hand: δ += J_r⁻¹ R_W R6ᵀ ρ, ε += −R_W R6ᵀ [v]× ρ + R_W R6ᵀ ε (v = t_Z − t6).
    // Eye-to-hand: δ += −J_r⁻¹ R_W ρ, ε += R_W [q]× ρ − R_W ε (q = R6 t_Z): to_p = −R_W, lever −q.
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(&(jinv * to_p));
    g.fixed_view_mut::<3, 3>(3, 0).copy_from(&(to_p * skew(&lever)));
    g.fixed_view_mut::<3, 3>(3, 3).copy_from(&to_p);
    g
}

/// Whose translation a held direction (a held row) fixes: the target's origin (the second
/// constant's translation) or the sensor's (X's), along a unit direction in the frame that thing is
/// fixed in ([`HeldObject::frame`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeldObject {
    /// The target's origin (the second constant's translation).
    Target,
    /// The sensor's origin (X's translation).
    Sensor,
}

impl HeldObject {
    /// `target` or `sensor`.
    pub fn name(self) -> &'static str {
        match self {
            HeldObject::Target => "target",
            HeldObject::Sensor => "sensor",
        }
    }

    /// The frame it is fixed in for `setup`.
    pub fn frame(self, setup: Setup) -> Frame {
        match (self, setup) {
            (HeldObject::Target, Setup::EyeInHand) | (HeldObject::Sensor, Setup::EyeToHand) => Frame::Base,
            _ => Frame::Gripper,
        }
    }
}

/// One pseudo-observation holding a direction the motions leave free (see [`crate::freedom`]):
/// `(direction · t − value) / sigma` is added to the residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HeldRow {
    /// Whose translation.
    pub object: HeldObject,
    /// Unit direction, in the frame the target (Z's parent) or the sensor (X's parent) is fixed in.
    pub direction: Vector3<f64>,
    /// The value held, metres.
    pub value: f64,
    /// Its σ, metres: the user's, or [`HELD_SIGMA`] for a value taken as exact.
    pub sigma: f64,
}

/// The σ of a value held as exact: far below any data's, far above rounding at the scale of a
/// robot (the normal matrix stays within 10¹⁰ of its data part's scale).
pub(crate) const HELD_SIGMA: f64 = 1e-8;

impl HeldRow {
    /// The held quantity at (W, Z) and its derivative in the refinement's twelve parameters. Z's
    /// right perturbation moves `t_Z` by `R_Z ζ_t`; W's left one moves `t_X = −R_Wᵀ t_W` by `−R_Wᵀ ω_t`
    /// (to first order).
    pub(crate) fn linearize(&self, w: &Transform, z: &Transform) -> (f64, Params) {
        let mut c = Params::zeros();
        match self.object {
            HeldObject::Target => {
                c.fixed_rows_mut::<3>(9)
                    .copy_from(&(z.rotation.transpose() * self.direction));
                (self.direction.dot(&z.translation), c)
            }
            HeldObject::Sensor => {
                let t_x = -(w.rotation.transpose() * w.translation);
                c.fixed_rows_mut::<3>(3).copy_from(&-(w.rotation * self.direction));
                (self.direction.dot(&t_x), c)
            }
        }
    }
}

/// The held rows of a problem: none for motions that determine X.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Held {
    /// The rows.
    pub rows: Vec<HeldRow>,
}

impl Held {
    /// The rows' part of the normal matrix, the gradient and the cost at (W, Z).
    pub(crate) fn linearize(&self, w: &Transform, z: &Transform) -> (Normal, Params, f64) {
        let mut h = Normal::zeros();
        let mut g = Params::zeros();
        let mut cost = 0.0;
        for row in &self.rows {
            let (value, c) = row.linearize(w, z);
            let r = (value - row.value) / row.sigma;
            let c = c / row.sigma;
            h += c * c.transpose();
            g += c * r;
            cost += r * r;
        }
        (h, g, cost)
    }
}

/// The result of a refinement.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fit {
    /// W = X⁻¹.
    pub w: Transform,
    /// Z, the second constant.
    pub z: Transform,
    /// The final cost `Σ wᵢ rᵢᵀ Σᵢ⁻¹ rᵢ`.
    pub cost: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Why it stopped.
    pub status: FitStatus,
    /// The 12×12 normal matrix at the optimum.
    pub normal: Normal,
}

/// The pose-level problem as the driver sees it: (W, Z) over the stations with `weight > 0`.
struct Poses<'a> {
    obs: &'a [Observation],
    info: &'a Information,
    weights: &'a [f64],
    held: &'a Held,
}

impl Poses<'_> {
    fn accumulate(&self, w: &Transform, z: &Transform, want_normal: bool) -> (Normal, Params, f64) {
        let (mut h, mut g, mut cost) = self.held.linearize(w, z);
        for (i, (o, &wt)) in self.obs.iter().zip(self.weights).enumerate() {
            if wt <= 0.0 {
                continue;
            }
            let (r, p) = residual(o, &o.a, w, z);
            cost += wt * self.info.quadratic(i, &r);
            if want_normal {
                let j = jacobian(&r, &p);
                let jt_lam = self.info.weighted_transpose(i, &j) * wt;
                h += jt_lam * j;
                g += jt_lam * r;
            }
        }
        (h, g, cost)
    }
}

impl LeastSquares for Poses<'_> {
    type State = (Transform, Transform);
    type Dim = Const<12>;
    type Extra = ();

    fn linearize(&self, (w, z): &(Transform, Transform)) -> Option<Linearization<Const<12>, ()>> {
        let (normal, gradient, cost) = self.accumulate(w, z, true);
        Some(Linearization {
            normal,
            gradient,
            cost,
            extra: (),
        })
    }

    fn cost(&self, (w, z): &(Transform, Transform)) -> Option<f64> {
        Some(self.accumulate(w, z, false).2)
    }

    fn retract(&self, (w, z): &(Transform, Transform), step: &Params) -> (Transform, Transform) {
        apply(w, z, step)
    }

    /// A step of rounding size grows with the translations.
    fn step_scale(&self, (w, z): &(Transform, Transform)) -> f64 {
        1.0 + w.translation.norm() + z.translation.norm()
    }
}

/// Levenberg–Marquardt from (W, Z) over the stations with `weight > 0`, stopping as `options` say.
pub(crate) fn fit(
    obs: &[Observation],
    info: &Information,
    weights: &[f64],
    held: &Held,
    (w0, z0): (Transform, Transform),
    options: &LmOptions,
) -> Fit {
    let problem = Poses {
        obs,
        info,
        weights,
        held,
    };
    let fit = lm::minimize(&problem, (w0, z0), options);
    let (w, z) = fit.state;
    let (normal, cost) = fit.end.map_or((Normal::zeros(), f64::INFINITY), |l| (l.normal, l.cost));
    Fit {
        w,
        z,
        cost,
        iterations: fit.iterations,
        status: fit.status,
        normal,
    }
}

/// The normal matrix `Σᵢ wᵢ Jᵢᵀ Λᵢ Jᵢ` at (W, Z), with the held rows'.
pub(crate) fn normal_matrix(
    obs: &[Observation],
    info: &Information,
    weights: &[f64],
    held: &Held,
    w: &Transform,
    z: &Transform,
) -> Normal {
    let mut h = held.linearize(w, z).0;
    for (i, (o, &wt)) in obs.iter().zip(weights).enumerate() {
        if wt > 0.0 {
            let (r, p) = residual(o, &o.a, w, z);
            let j = jacobian(&r, &p);
            h += info.weighted_transpose(i, &j) * j * wt;
        }
    }
    h
}

/// Per-station residuals (δ, ε) at (W, Z).
pub(crate) fn residuals(obs: &[Observation], w: &Transform, z: &Transform) -> Vec<Vector6<f64>> {
    obs.iter().map(|o| residual(o, &o.a, w, z).0).collect()
}

/// The covariance of X from a fit's normal matrix (see the module notes), `None` if singular.
pub(crate) fn uncertainty(fit: &Fit) -> Option<Uncertainty> {
    uncertainty_of(&fit.normal, &fit.w)
}

/// The covariance of X from a normal matrix at W, `None` if singular.
pub(crate) fn uncertainty_of(normal: &Normal, w: &Transform) -> Option<Uncertainty> {
    let cov = normal.try_inverse()?;
    let omega: Matrix6<f64> = cov.fixed_view::<6, 6>(0, 0).into();
    let r_x = w.rotation.transpose();
    let mut conv = Matrix6::zeros();
    conv.fixed_view_mut::<3, 3>(0, 0).copy_from(&-r_x);
    conv.fixed_view_mut::<3, 3>(3, 3).copy_from(&-r_x);
    Some(Uncertainty::from_covariance(conv * omega * conv.transpose()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::rot;
    use approx::assert_relative_eq;

    fn sample() -> (Observation, Transform, Transform) {
        let w = Transform::new(
            rot(&Vector3::new(0.3, 0.2, 0.9).normalize(), 1.1),
            Vector3::new(0.1, -0.2, 0.05),
        );
        let z = Transform::new(
            rot(&Vector3::new(-0.5, 0.8, 0.1).normalize(), 2.0),
            Vector3::new(0.6, 0.1, -0.3),
        );
        let t = Transform::new(rot(&Vector3::new(0.0, 0.6, 0.8), 0.7), Vector3::new(0.3, 0.4, 0.5));
        let a = t.inverse();
        let exact = w * a * z;
        let measured = Transform::new(
            exp_rotation(&Vector3::new(0.01, -0.02, 0.015)) * exact.rotation,
            exact.translation + Vector3::new(0.003, 0.0, -0.002),
        );
        (
            Observation {
                a,
                measured,
                base_t_gripper: t,
                a_is_inverse: true,
            },
            w,
            z,
        )
    }

    /// The analytic Jacobian against central differences of the residual.
    #[test]
    fn jacobian_matches_finite_differences() {
        let (o, w, z) = sample();
        let (r, p) = residual(&o, &o.a, &w, &z);
        let j = jacobian(&r, &p);
        let h = 1e-7;
        for k in 0..12 {
            let mut d = Params::zeros();
            d[k] = h;
            let (w1, z1) = apply(&w, &z, &d);
            let (w2, z2) = apply(&w, &z, &(-d));
            let numeric = (residual(&o, &o.a, &w1, &z1).0 - residual(&o, &o.a, &w2, &z2).0) / (2.0 * h);
            let err = (numeric - j.column(k)).norm();
            assert!(err < 1e-7, "column {k}: {err:e}\n{numeric}\n{}", j.column(k));
        }
    }

    /// The analytic robot Jacobian against central differences of the residual, both setups.
    #[test]
    fn robot_jacobian_matches_finite_differences() {
        let (o, w, z) = sample();
        for a_is_inverse in [true, false] {
            let t = o.base_t_gripper;
            let o = Observation {
                a: if a_is_inverse { t.inverse() } else { t },
                measured: o.measured,
                base_t_gripper: t,
                a_is_inverse,
            };
            let g = robot_jacobian(&o, &w, &z);
            let h = 1e-7;
            for k in 0..6 {
                let moved = |sign: f64| {
                    let mut d = Vector6::zeros();
                    d[k] = sign * h;
                    let p = Transform::new(
                        exp_rotation(&Vector3::new(d[0], d[1], d[2])) * t.rotation,
                        t.translation + Vector3::new(d[3], d[4], d[5]),
                    );
                    let a = if a_is_inverse { p.inverse() } else { p };
                    residual(&o, &a, &w, &z).0
                };
                let numeric = (moved(1.0) - moved(-1.0)) / (2.0 * h);
                let err = (numeric - g.column(k)).norm();
                assert!(
                    err < 1e-6,
                    "a_is_inverse {a_is_inverse}, column {k}: {err:e}\n{numeric}\n{}",
                    g.column(k)
                );
            }
        }
    }

    #[test]
    fn right_jacobian_inverse_is_the_log_derivative() {
        let phi = Vector3::new(0.4, -0.3, 1.2);
        let j = right_jacobian_inverse(&phi);
        let h = 1e-7;
        for k in 0..3 {
            let mut u = Vector3::zeros();
            u[k] = h;
            let plus = log_rotation(&(exp_rotation(&phi) * exp_rotation(&-u)));
            let minus = log_rotation(&(exp_rotation(&phi) * exp_rotation(&u)));
            let numeric = -(plus - minus) / (2.0 * h);
            assert!((numeric - j.column(k)).norm() < 1e-7);
        }
    }

    /// Exact observations from a perturbed start: the fit converges back to the truth, and says so;
    /// with no iterations allowed it says that instead.
    #[test]
    fn fit_converges_and_reports_how_it_stopped() {
        let (_, w, z) = sample();
        let obs: Vec<Observation> = (0..6)
            .map(|i| {
                let k = Vector3::new(1.0, 0.3 * i as f64, -0.5).normalize();
                let t = Transform::new(rot(&k, 0.3 + 0.4 * i as f64), Vector3::new(0.1 * i as f64, 0.2, -0.1));
                let a = t.inverse();
                Observation {
                    a,
                    measured: w * a * z,
                    base_t_gripper: t,
                    a_is_inverse: true,
                }
            })
            .collect();
        let noise = NoiseModel {
            sensor_rot: 1e-3,
            sensor_trans: 1e-3,
            robot_rot: 0.0,
            robot_trans: 0.0,
        };
        let nudge = Transform::new(
            exp_rotation(&Vector3::new(0.02, -0.01, 0.03)),
            Vector3::new(0.01, 0.0, -0.02),
        );
        let info = information(&obs, &w, &z, &noise);
        let ones = vec![1.0; obs.len()];
        let f = fit(
            &obs,
            &info,
            &ones,
            &Held::default(),
            (nudge * w, z),
            &LmOptions::default(),
        );
        assert_eq!(f.status, FitStatus::Converged);
        assert!(f.iterations > 1 && f.iterations < 20, "{}", f.iterations);
        assert_relative_eq!(f.w.to_matrix(), w.to_matrix(), epsilon = 1e-10);
        assert_relative_eq!(f.z.to_matrix(), z.to_matrix(), epsilon = 1e-10);
        let none = LmOptions {
            max_iterations: 1,
            ..LmOptions::default()
        };
        let g = fit(&obs, &info, &ones, &Held::default(), (nudge * w, z), &none);
        assert_eq!((g.status, g.iterations), (FitStatus::IterationLimit, 1));
        assert!(g.cost < f64::MAX && g.cost > f.cost);
    }
}
