//! What an answer means where the robot works: where a point the sensor sees lands in the robot
//! base frame, with its 1σ error ellipsoid and the term that dominates it; and how far X moved
//! between two calibrations, against their combined uncertainty.
//!
//! First-order propagation of the covariance of X ([`crate::Uncertainty`]'s convention: `R_true =
//! exp([δ]×) R_est`, translation offset, both in X's parent frame) and of the noise levels the fit
//! used ([`NoiseModel`]). A point `p` in the sensor frame lands at
//! - eye-in-hand: `q = T6 · X · p`, with T6 the robot pose the sensor saw it from. X contributes
//!   `R6 (−[R_X p]× δ + τ)`; the robot's reading (perturbed as `simulate` perturbs it, rotation ρ and
//!   offset ε in base axes) contributes `−[R6 X p]× ρ + ε`; the sensor's own noise (rotation δ_s
//!   about the sensed object's origin, offset ε_s) contributes `R6 R_X (−[ℓ]× δ_s + ε_s)`, ℓ the point
//!   relative to that origin;
//! - eye-to-hand: `q = X · p`, the same terms without the robot's.

use crate::calibration::Calibration;
use crate::refine::NoiseModel;
use crate::rotation::{MAX_SWEEPS, log_rotation, skew};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::{Matrix3, Matrix6, SMatrix, SymmetricEigen, Vector3};

/// One source of a predicted point's error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ErrorTerm {
    /// X's rotation (its error grows with the point's distance from the sensor: wider rotations
    /// between stations shrink it).
    XRotation,
    /// X's translation (more stations shrink it).
    XTranslation,
    /// The robot's own reading of its pose (its repeatability: nothing a calibration can fix).
    Robot,
    /// The sensor's own noise in locating the point.
    Sensor,
}

impl ErrorTerm {
    /// Every term, in the order [`PointPrediction::terms`] holds them.
    pub const ALL: [ErrorTerm; 4] = [
        ErrorTerm::XRotation,
        ErrorTerm::XTranslation,
        ErrorTerm::Robot,
        ErrorTerm::Sensor,
    ];

    /// `x-rotation`, `x-translation`, `robot` or `sensor`.
    pub fn name(self) -> &'static str {
        match self {
            ErrorTerm::XRotation => "x-rotation",
            ErrorTerm::XTranslation => "x-translation",
            ErrorTerm::Robot => "robot",
            ErrorTerm::Sensor => "sensor",
        }
    }
}

/// Where one point lands in the robot base frame, and how well that is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointPrediction {
    /// The point in the sensor frame, metres.
    pub sensor_point: Vector3<f64>,
    /// Where it lands in the robot base frame, metres.
    pub base_point: Vector3<f64>,
    /// Its 3×3 covariance in the base frame's axes, m².
    pub covariance: Matrix3<f64>,
    /// Each term's variance (the trace of its covariance, m²), in [`ErrorTerm::ALL`]'s order. X's
    /// rotation–translation correlation is in `covariance` and in neither of X's two terms.
    pub terms: [f64; 4],
}

/// One principal axis of an error ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipsoidAxis {
    /// Unit direction in the base frame (its largest component positive).
    pub direction: Vector3<f64>,
    /// 1σ along it, metres.
    pub sigma: f64,
}

impl PointPrediction {
    /// The term with the largest variance.
    pub fn dominant(&self) -> ErrorTerm {
        let k = (0..4).fold(0, |best, i| if self.terms[i] > self.terms[best] { i } else { best });
        ErrorTerm::ALL[k]
    }

    /// The ellipsoid's principal axes, largest σ first.
    pub fn axes(&self) -> [EllipsoidAxis; 3] {
        let eig = SymmetricEigen::try_new(self.covariance, f64::EPSILON, MAX_SWEEPS);
        let (values, vectors) = match eig {
            Some(e) => (e.eigenvalues, e.eigenvectors),
            None => (self.covariance.diagonal(), Matrix3::identity()),
        };
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| values[b].total_cmp(&values[a]));
        order.map(|k| {
            let d = vectors.column(k).into_owned();
            let sign = if d[d.iamax()] < 0.0 { -1.0 } else { 1.0 };
            EllipsoidAxis {
                direction: d * sign,
                sigma: values[k].max(0.0).sqrt(),
            }
        })
    }

    /// The largest 1σ, metres.
    pub fn largest_sigma(&self) -> f64 {
        self.axes()[0].sigma
    }

    /// How many σ `truth` lies from the predicted point, along the ellipsoid (the Mahalanobis
    /// distance); `extra` is added to the covariance first (the noise of what it is compared with).
    pub fn sigmas_to(&self, truth: &Vector3<f64>, extra: &Matrix3<f64>) -> Option<f64> {
        let d = truth - self.base_point;
        let inv = (self.covariance + extra).try_inverse()?;
        Some((d.transpose() * inv * d)[(0, 0)].max(0.0).sqrt())
    }
}

/// The covariance `J Σ Jᵀ` of a point moved by X's error, `J = [−[R_X p]×, I]` mapped by `frame`.
fn through_x(x: &Transform, covariance: &Matrix6<f64>, p: &Vector3<f64>, frame: &Matrix3<f64>) -> [Matrix3<f64>; 3] {
    let mut j = SMatrix::<f64, 3, 6>::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(frame * -skew(&(x.rotation * p))));
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(frame);
    let whole = j * covariance * j.transpose();
    let jr: Matrix3<f64> = j.fixed_view::<3, 3>(0, 0).into();
    let rot = jr * covariance.fixed_view::<3, 3>(0, 0) * jr.transpose();
    let trans = frame * covariance.fixed_view::<3, 3>(3, 3) * frame.transpose();
    [whole, rot, trans]
}

/// How well the sensor located a point: the covariance of the pose of what it located (perturbed
/// `R ← exp([δ]×) R`, `t ← t + ε`, sensor axes; rad and m), and the point relative to that pose's
/// origin (zero for the origin itself), in sensor axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// 6×6, order (δ, ε).
    pub pose_covariance: Matrix6<f64>,
    /// The point from the located origin, metres.
    pub lever: Vector3<f64>,
}

impl Sighting {
    /// A sighting with the sensor's noise of a fit (`noise.sensor_rot`, `noise.sensor_trans`).
    pub fn with_noise(noise: &NoiseModel, lever: Vector3<f64>) -> Self {
        let r = noise.sensor_rot.powi(2);
        let t = noise.sensor_trans.powi(2);
        Self {
            pose_covariance: Matrix6::from_diagonal(&nalgebra::Vector6::new(r, r, r, t, t, t)),
            lever,
        }
    }

    /// The point's covariance in the sensor frame, m².
    pub fn point_covariance(&self) -> Matrix3<f64> {
        let mut j = SMatrix::<f64, 3, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&-skew(&self.lever));
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
        j * self.pose_covariance * j.transpose()
    }
}

/// An answer as predictions read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Answer {
    /// The setup.
    pub setup: Setup,
    /// X.
    pub transform: Transform,
    /// X's covariance ([`crate::Uncertainty::covariance`]).
    pub covariance: Matrix6<f64>,
    /// The noise levels the fit used: its robot's enter every prediction eye-in-hand.
    pub noise: NoiseModel,
}

impl Answer {
    /// A calibration's answer, when it has a covariance (`ml`).
    pub fn of(cal: &Calibration) -> Option<Answer> {
        let r = cal.refinement.as_ref()?;
        Some(Answer {
            setup: cal.setup,
            transform: cal.transform,
            covariance: r.uncertainty?.covariance,
            noise: r.noise,
        })
    }
}

/// Where `sensor_point` (metres, sensor frame) lands in the base frame by `answer`, with its
/// covariance: seen from the robot pose `base_T_gripper` (eye-in-hand; eye-to-hand does not read it)
/// as well as `sighting` says.
#[allow(non_snake_case)]
pub fn predict_point(
    answer: &Answer,
    base_T_gripper: &Transform,
    sensor_point: &Vector3<f64>,
    sighting: &Sighting,
) -> PointPrediction {
    let (setup, x, covariance, noise) = (answer.setup, &answer.transform, &answer.covariance, &answer.noise);
    let r6 = match setup {
        Setup::EyeInHand => base_T_gripper.rotation,
        Setup::EyeToHand => Matrix3::identity(),
    };
    let [from_x, x_rot, x_trans] = through_x(x, covariance, sensor_point, &r6);
    let to_base = r6 * x.rotation;
    let sensor = to_base * sighting.point_covariance() * to_base.transpose();
    let robot = match setup {
        Setup::EyeInHand => {
            let v = skew(&(r6 * x.transform_point(sensor_point)));
            v * v.transpose() * noise.robot_rot.powi(2) + Matrix3::identity() * noise.robot_trans.powi(2)
        }
        Setup::EyeToHand => Matrix3::zeros(),
    };
    let base_point = match setup {
        Setup::EyeInHand => base_T_gripper.transform_point(&x.transform_point(sensor_point)),
        Setup::EyeToHand => x.transform_point(sensor_point),
    };
    PointPrediction {
        sensor_point: *sensor_point,
        base_point,
        covariance: from_x + robot + sensor,
        terms: [x_rot.trace(), x_trans.trace(), robot.trace(), sensor.trace()],
    }
}

/// The mean position, in the sensor frame, at which the sensor saw the target over `stations`
/// (except those in `skip`): the working point when the user names none.
pub fn board_point(stations: &[Station], skip: &[usize]) -> Option<Vector3<f64>> {
    let kept: Vec<Vector3<f64>> = kept(stations, skip)
        .map(|(_, s)| s.sensor_T_target.translation)
        .collect();
    (!kept.is_empty()).then(|| kept.iter().sum::<Vector3<f64>>() / kept.len() as f64)
}

/// The stations not in `skip`, with their indices (a set: a list's `contains` is quadratic in a
/// hundred thousand stations with a thousand outliers).
fn kept<'a>(stations: &'a [Station], skip: &[usize]) -> impl Iterator<Item = (usize, &'a Station)> + 'a {
    let skip: std::collections::HashSet<usize> = skip.iter().copied().collect();
    stations.iter().enumerate().filter(move |(i, _)| !skip.contains(i))
}

/// The station (0-based, not in `skip`) whose gripper stands nearest the mean gripper position: the
/// typical pose eye-in-hand predictions are made from.
pub fn reference_station(stations: &[Station], skip: &[usize]) -> Option<usize> {
    let n = kept(stations, skip).count();
    if n == 0 {
        return None;
    }
    let mean = kept(stations, skip)
        .map(|(_, s)| s.base_T_gripper.translation)
        .sum::<Vector3<f64>>()
        / n as f64;
    kept(stations, skip)
        .min_by(|a, b| {
            let da = (a.1.base_T_gripper.translation - mean).norm();
            let db = (b.1.base_T_gripper.translation - mean).norm();
            da.total_cmp(&db)
        })
        .map(|(i, _)| i)
}

/// An answer's predictions at the working points.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Eye-in-hand: the 0-based station whose robot pose the points are seen from
    /// ([`reference_station`]); eye-to-hand, none.
    pub station: Option<usize>,
    /// Whether the points were named (else the one point is [`board_point`]).
    pub named: bool,
    /// One per point.
    pub points: Vec<PointPrediction>,
}

/// Where `points` (sensor frame, metres; none: the board's mean position) land in the base frame
/// by `cal`, over the `stations` it was solved from; `None` when `cal` has no covariance (methods
/// other than `ml`). `sensor_pose` is how well the sensor locates what it sees beyond the noise the
/// fit found (a pose covariance as [`Sighting::pose_covariance`]: from pictures, PnP's at the pixel
/// noise; from poses, zero).
pub fn predict(
    cal: &Calibration,
    stations: &[Station],
    points: &[Vector3<f64>],
    sensor_pose: &Matrix6<f64>,
) -> Option<Prediction> {
    let answer = Answer::of(cal)?;
    let skip = &cal.refinement.as_ref()?.outliers;
    let station = match cal.setup {
        Setup::EyeInHand => Some(reference_station(stations, skip)?),
        Setup::EyeToHand => None,
    };
    let pose = station.map_or(Transform::identity(), |i| stations[i].base_T_gripper);
    let named = !points.is_empty();
    let points = if named {
        points.to_vec()
    } else {
        vec![board_point(stations, skip)?]
    };
    let mut sighting = Sighting::with_noise(&answer.noise, Vector3::zeros());
    sighting.pose_covariance += sensor_pose;
    let points = points
        .iter()
        .map(|p| predict_point(&answer, &pose, p, &sighting))
        .collect();
    Some(Prediction { station, named, points })
}

/// Where points of a located target (`target_points`, in the target's frame, metres) are in the
/// base frame by `answer`, with their 1σ: the target seen at `sensor_T_target`, with that pose's covariance
/// `pose_covariance` (as [`Sighting::pose_covariance`]), from the robot pose `base_T_gripper`
/// (eye-in-hand; eye-to-hand does not read it). The pose's error turns about the target's origin,
/// so that a corner far from it is less well placed than the origin.
#[allow(non_snake_case)]
pub fn locate_points(
    answer: &Answer,
    base_T_gripper: &Transform,
    sensor_T_target: &Transform,
    pose_covariance: &Matrix6<f64>,
    target_points: &[Vector3<f64>],
) -> Vec<PointPrediction> {
    target_points
        .iter()
        .map(|q| {
            let sighting = Sighting {
                pose_covariance: *pose_covariance,
                lever: sensor_T_target.rotation * q,
            };
            let p = sensor_T_target.transform_point(q);
            predict_point(answer, base_T_gripper, &p, &sighting)
        })
        .collect()
}

/// A touch against its prediction: how many σ the touched point lies from the predicted one (the
/// Mahalanobis distance), with the touching robot's own translation noise `robot_trans` (σ per
/// axis, metres) added; and the 1σ along the residual, metres.
pub fn touch_sigmas(prediction: &PointPrediction, touched: &Vector3<f64>, robot_trans: f64) -> (Option<f64>, f64) {
    let extra = Matrix3::identity() * robot_trans.powi(2);
    let along = sigma_along(&(prediction.covariance + extra), &(touched - prediction.base_point))
        .unwrap_or_else(|| prediction.largest_sigma());
    (prediction.sigmas_to(touched, &extra), along)
}

/// The 1σ of covariance `c` along `d`, in `d`'s unit; `None` for a zero `d`, which has no direction.
fn sigma_along(c: &Matrix3<f64>, d: &Vector3<f64>) -> Option<f64> {
    let n = d.norm();
    (n > 0.0).then(|| {
        let u = d / n;
        (u.transpose() * c * u)[(0, 0)].max(0.0).sqrt()
    })
}

/// A length in σ: zero for no length, `None` without a positive σ to measure it by.
fn in_sigmas(length: f64, sigma: Option<f64>) -> Option<f64> {
    match sigma {
        _ if length == 0.0 => Some(0.0),
        Some(s) if s > 0.0 => Some(length / s),
        _ => None,
    }
}

/// How one point moved between two calibrations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointShift {
    /// The point in the sensor frame, metres.
    pub sensor_point: Vector3<f64>,
    /// `X_b p − X_a p`, metres, in X's parent frame (the gripper eye-in-hand, the base eye-to-hand).
    pub displacement: Vector3<f64>,
    /// The combined 1σ of the two answers along the displacement, metres (`None` without
    /// covariances, or when they are singular there).
    pub sigma: Option<f64>,
}

impl PointShift {
    /// The displacement in σ of the two answers combined.
    pub fn sigmas(&self) -> Option<f64> {
        in_sigmas(self.displacement.norm(), self.sigma)
    }
}

/// How far X moved between two calibrations of the same cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Shift {
    /// The rotation from A's X to B's, `R_b = exp([δ]×) R_a`, radians, in X's parent frame.
    pub rotation: Vector3<f64>,
    /// The combined 1σ about `rotation`'s axis, radians (`None` without covariances).
    pub rotation_sigma: Option<f64>,
    /// `t_b − t_a`, metres.
    pub translation: Vector3<f64>,
    /// Each point's displacement.
    pub points: Vec<PointShift>,
}

impl Shift {
    /// The rotation's angle in σ of the two answers combined.
    pub fn rotation_sigmas(&self) -> Option<f64> {
        in_sigmas(self.rotation.norm(), self.rotation_sigma)
    }

    /// The largest displacement of a point in σ: what says whether X moved where the work is.
    pub fn worst_sigmas(&self) -> Option<f64> {
        self.points
            .iter()
            .map(PointShift::sigmas)
            .try_fold(0.0f64, |w, s| s.map(|s| w.max(s)))
    }
}

/// How far X moved from `a` to `b` (each with its covariance, when it has one), at `points` (sensor
/// frame, metres). The two answers are taken as independent: their covariances add.
pub fn compare(
    a: &Transform,
    a_cov: Option<&Matrix6<f64>>,
    b: &Transform,
    b_cov: Option<&Matrix6<f64>>,
    points: &[Vector3<f64>],
) -> Shift {
    let combined = a_cov.zip(b_cov).map(|(a, b)| a + b);
    let rotation = log_rotation(&(b.rotation * a.rotation.transpose()));
    let rotation_sigma = combined
        .as_ref()
        .and_then(|c| sigma_along(&c.fixed_view::<3, 3>(0, 0).into(), &rotation));
    let points = points
        .iter()
        .map(|p| {
            let displacement = b.transform_point(p) - a.transform_point(p);
            let sigma = combined.as_ref().and_then(|c| {
                let [whole, _, _] = through_x(a, c, p, &Matrix3::identity());
                sigma_along(&whole, &displacement)
            });
            PointShift {
                sensor_point: *p,
                displacement,
                sigma,
            }
        })
        .collect();
    Shift {
        rotation,
        rotation_sigma,
        translation: b.translation - a.translation,
        points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::{exp_rotation, rot};
    use approx::assert_relative_eq;

    fn x() -> Transform {
        Transform::new(
            rot(&Vector3::new(0.2, -0.5, 0.8).normalize(), 0.7),
            Vector3::new(0.03, -0.05, 0.12),
        )
    }

    /// The first-order covariance against a brute-force one: a million draws of X, robot and sensor
    /// errors pushed through the exact chain.
    #[test]
    fn the_ellipsoid_is_the_chains_own_spread() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let g = Normal::new(0.0, 1.0).unwrap();
        let x = x();
        // A full covariance with rotation–translation correlation.
        let l = Matrix6::from_fn(|i, j| {
            if j <= i {
                1e-3 * ((i * 7 + j * 3) % 5) as f64 + 2e-3 * u8::from(i == j) as f64
            } else {
                0.0
            }
        });
        let cov = l * l.transpose();
        let noise = NoiseModel {
            sensor_rot: 1e-3,
            sensor_trans: 4e-4,
            robot_rot: 2e-3,
            robot_trans: 5e-4,
        };
        let t6 = Transform::new(
            rot(&Vector3::new(1.0, 0.3, -0.2).normalize(), 2.0),
            Vector3::new(0.4, 0.1, 0.5),
        );
        let p = Vector3::new(0.05, -0.02, 0.6);
        let lever = Vector3::new(0.08, 0.02, 0.0);
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let answer = Answer {
                setup,
                transform: x,
                covariance: cov,
                noise,
            };
            let pred = predict_point(&answer, &t6, &p, &Sighting::with_noise(&noise, lever));
            let n = 200_000;
            let mut sum = Matrix3::zeros();
            for _ in 0..n {
                let e: nalgebra::Vector6<f64> = l * nalgebra::Vector6::from_fn(|_, _| g.sample(&mut rng));
                let xe = Transform::new(
                    exp_rotation(&Vector3::new(e[0], e[1], e[2])) * x.rotation,
                    x.translation + Vector3::new(e[3], e[4], e[5]),
                );
                let v = |s: f64, rng: &mut rand_chacha::ChaCha8Rng| Vector3::from_fn(|_, _| g.sample(rng) * s);
                let ds = v(noise.sensor_rot, &mut rng);
                let pe = p + exp_rotation(&ds) * lever - lever + v(noise.sensor_trans, &mut rng);
                let q = match setup {
                    Setup::EyeInHand => {
                        let t6e = Transform::new(
                            exp_rotation(&v(noise.robot_rot, &mut rng)) * t6.rotation,
                            t6.translation + v(noise.robot_trans, &mut rng),
                        );
                        t6e.transform_point(&xe.transform_point(&pe))
                    }
                    Setup::EyeToHand => xe.transform_point(&pe),
                };
                let d = q - pred.base_point;
                sum += d * d.transpose();
            }
            let brute = sum / n as f64;
            assert_relative_eq!(pred.covariance, brute, max_relative = 0.02, epsilon = 2e-8);
        }
    }

    #[test]
    fn the_dominant_term_follows_the_lever() {
        let x = x();
        // X's rotation known to 0.1°, its translation to 0.1 mm: far points are ruled by the rotation.
        let cov = Matrix6::from_diagonal(&nalgebra::Vector6::new(3e-6, 3e-6, 3e-6, 1e-8, 1e-8, 1e-8));
        let noise = NoiseModel::default();
        let none = Sighting::with_noise(&noise, Vector3::zeros());
        let answer = Answer {
            setup: Setup::EyeToHand,
            transform: x,
            covariance: cov,
            noise,
        };
        let at = |z: f64| predict_point(&answer, &Transform::identity(), &Vector3::new(0.0, 0.0, z), &none);
        assert_eq!(at(2.0).dominant(), ErrorTerm::XRotation);
        assert_eq!(at(0.0).dominant(), ErrorTerm::XTranslation);
        let noisy = NoiseModel {
            robot_trans: 1e-3,
            ..noise
        };
        let answer = Answer {
            setup: Setup::EyeInHand,
            noise: noisy,
            ..answer
        };
        let p = predict_point(&answer, &Transform::identity(), &Vector3::zeros(), &none);
        assert_eq!(p.dominant(), ErrorTerm::Robot);
        let axes = p.axes();
        assert!(axes[0].sigma >= axes[1].sigma && axes[1].sigma >= axes[2].sigma);
        assert_relative_eq!(axes[2].sigma, (1e-6f64 + 1e-8).sqrt(), max_relative = 1e-9);
    }

    #[test]
    fn a_shift_is_measured_at_the_point_against_both_answers() {
        let a = x();
        let b = Transform::new(a.rotation, a.translation + Vector3::new(0.003, 0.0, 0.004));
        let cov = Matrix6::identity() * 1e-6;
        let s = compare(&a, Some(&cov), &b, Some(&cov), &[Vector3::new(0.0, 0.0, 1.0)]);
        assert_relative_eq!(s.points[0].displacement.norm(), 0.005, epsilon = 1e-12);
        assert_eq!(s.rotation_sigmas(), Some(0.0));
        // Along the shift the combined variance is 2e-6 from the translation plus the rotation's
        // lever: [R p]× moves the point across it by up to |p| = 1 m.
        let sigma = s.points[0].sigma.unwrap();
        assert!(sigma > 2e-6f64.sqrt() && sigma < 4e-6f64.sqrt(), "{sigma}");
        assert_eq!(
            compare(&a, None, &b, Some(&cov), &[Vector3::zeros()]).worst_sigmas(),
            None
        );
    }
}
