//! Whose noise it is: the sensor's and the robot's noise levels estimated with X, when they are not
//! given, by restricted maximum likelihood over the variance components (REML).
//!
//! Model ([`crate::refine`]): station i's residual (δᵢ, εᵢ) has the covariance
//! `Σᵢ(θ) = Σₖ θₖ Qᵢₖ` with θ = (σ_r², σ_t², σ_rr², σ_rt²), the sensor's and the robot's variances per
//! axis, `Qᵢ₀ = diag(I, 0)`, `Qᵢ₁ = diag(0, I)`, `Qᵢ₂ = Gᵢ diag(I, 0) Gᵢᵀ`, `Qᵢ₃ = Gᵢ diag(0, I) Gᵢᵀ` and
//! Gᵢ the residual's derivative with respect to the recorded robot pose. A robot's error moves the
//! board with the lever arm from the flange, so it shows in the translation residual together with
//! the rotation one; the sensor's does not. That coupling is what tells the two apart.
//!
//! Estimating equations (REML, which counts the twelve parameters the stations share, so that σ
//! holds at 8 stations as well as at 100): `rᵀ P Qₖ P r = tr(R Qₖ)` for every free component, with
//! `P = Σ⁻¹` (block diagonal) and `R = P − P J N⁻¹ Jᵀ P`, `N = Jᵀ P J`; only R's diagonal blocks
//! enter, so the cost is linear in the stations. Solved by Fisher scoring,
//! `θ ← θ + F⁻¹ (q − e)`, `F_kl = Σᵢ tr(Rᵢᵢ Qᵢₖ Rᵢᵢ Qᵢₗ)` (the cross-station blocks of R, O(1/n), are
//! left out of F: they change the steps, not the solution), a component that would go negative held
//! at zero. The residuals at each θ are those one Gauss–Newton step from the current fit under the
//! weights of θ, so that X and θ are estimated together, not one after the other.
//!
//! What the data cannot tell apart is said, not guessed: a robot component whose variance inflation
//! `F_kk (F⁻¹)_kk` exceeds [`MAX_INFLATION`] (its estimate correlated beyond 0.995 with the others')
//! is held at zero and named inseparable, the sensor's component taking its share. The robot's
//! translation noise at the pose level is always so: an isotropic error of the flange's position
//! reaches the sensor's translation residual as an isotropic error, like the sensor's own.
//!
//! Two rules keep the weights from trusting what the data barely show. A robot level below
//! [`SIGNIFICANCE`] standard errors (`√(2 (F⁻¹)_kk)`) is held at zero and the rest estimated
//! again: where the robot is exact its estimate is mostly noise, and weighing by it cost 24 % of
//! X's rotation accuracy on 8 eye-to-hand stations. And a sensor level is weighed at no less than
//! its standard error (the estimate itself is [`Components::shown`]): at zero the fit would read
//! the robot's rotation off the rotation residual as exact and correct the translation by it.
//!
//! Which source limits X: the covariance of X is `N⁻¹ = Σₖ N⁻¹ (Σᵢ Jᵢᵀ Pᵢ θₖ Qᵢₖ Pᵢ Jᵢ) N⁻¹`, one
//! term per component; [`Components::robot_share`] is the robot terms' share of its trace (rotation
//! and translation each relative to their own scale).

use crate::refine::{self, Held, NoiseModel, NoiseSpec, Observation, RobotNoise, RobotShare};
use crate::transform::Transform;
use nalgebra::{Matrix4, Matrix6, SMatrix, Vector4, Vector6};

/// A robot component whose estimate is this inflated by its correlation with the others (|ρ| >
/// 0.995) is not separable from them.
pub(crate) const MAX_INFLATION: f64 = 100.0;
/// A robot level below this many of its standard errors is held at zero.
const SIGNIFICANCE: f64 = 2.0;
/// Fisher-scoring iterations at most; relative change of every component below which it stops.
const MAX_ITERATIONS: usize = 30;
const TOLERANCE: f64 = 1e-3;
/// A sensor component never falls below this fraction of its start (variance), so that Σ stays
/// invertible where the robot's share covers everything.
const SENSOR_FLOOR: f64 = 1e-6;
/// At most this many stations (the first, in the canonical order) estimate the components: beyond
/// that their σ is known to a few per cent and more only costs time.
const MAX_STATIONS: usize = 200;

type Jacobian = SMatrix<f64, 6, 12>;
type Normal = SMatrix<f64, 12, 12>;

/// The noise levels the residuals show, and what they could not tell apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Components {
    /// The levels to weigh by (given levels as given; see [`estimate`]).
    pub noise: NoiseModel,
    /// The likelihood's estimate itself, sensor levels below their standard error not raised.
    pub shown: NoiseModel,
    /// Whether the robot's rotation / translation noise could be told from the sensor's (given
    /// levels count as separable).
    pub separable: [bool; 2],
    /// The robot's share of X's variance.
    pub robot_share: RobotShare,
}

impl Components {
    /// Where the robot's levels came from.
    pub(crate) fn robot_noise(&self, spec: &NoiseSpec) -> RobotNoise {
        if spec.robot_given() {
            RobotNoise::Given
        } else {
            RobotNoise::Estimated {
                rotation_separable: self.separable[0],
                translation_separable: self.separable[1],
            }
        }
    }
}

struct Station {
    r: Vector6<f64>,
    j: Jacobian,
    q: [Matrix6<f64>; 4],
}

fn station(o: &Observation, w: &Transform, z: &Transform) -> Station {
    let (r, p) = refine::residual(o, &o.a, w, z);
    let j = refine::jacobian(&r, &p);
    let g = refine::robot_jacobian(o, w, z);
    let part = |from: usize| {
        let mut e = Matrix6::zeros();
        for k in from..from + 3 {
            e[(k, k)] = 1.0;
        }
        e
    };
    let (er, et) = (part(0), part(3));
    Station {
        r,
        j,
        q: [er, et, g * er * g.transpose(), g * et * g.transpose()],
    }
}

/// The stations as the estimate sees them, and the held rows' part of the normal equations (a
/// direction the motions leave free counts as a parameter fixed, not as one estimated).
struct Stations {
    list: Vec<Station>,
    held_normal: Normal,
    held_gradient: SMatrix<f64, 12, 1>,
}

/// The stations with `weight > 0` at (W, Z), at most [`MAX_STATIONS`] of them.
fn stations(obs: &[Observation], weights: &[f64], held: &Held, w: &Transform, z: &Transform) -> Stations {
    let (held_normal, held_gradient, _) = held.linearize(w, z);
    Stations {
        list: obs
            .iter()
            .zip(weights)
            .filter(|(_, wt)| **wt > 0.0)
            .take(MAX_STATIONS)
            .map(|(o, _)| station(o, w, z))
            .collect(),
        held_normal,
        held_gradient,
    }
}

/// `tr(A B)` for square matrices.
fn trace_product(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    a.component_mul(&b.transpose()).sum()
}

/// What one pass over the stations gives at θ: the REML equations' two sides and their Fisher
/// matrix, and the robot's share of X's variance.
struct Pass {
    q: Vector4<f64>,
    e: Vector4<f64>,
    fisher: Matrix4<f64>,
    robot_share: RobotShare,
}

/// One pass at θ over the components with a level or `free` to take one (the robot's held at zero
/// cost nothing); with `share`, the robot's share of X's variance too.
fn pass(stations: &Stations, theta: &Vector4<f64>, free: &[usize], share: bool) -> Option<Pass> {
    let wanted: Vec<usize> = (0..4)
        .filter(|&k| k < 2 || theta[k] > 0.0 || free.contains(&k))
        .collect();
    let mut inverses = Vec::with_capacity(stations.list.len());
    let mut normal = stations.held_normal;
    let mut gradient = stations.held_gradient;
    for s in &stations.list {
        let sigma: Matrix6<f64> = (0..4).filter(|&k| theta[k] != 0.0).map(|k| s.q[k] * theta[k]).sum();
        let p = sigma.cholesky()?.inverse();
        let pj = p * s.j;
        normal += pj.transpose() * s.j;
        gradient += pj.transpose() * s.r;
        inverses.push((p, pj));
    }
    let n_inv = normal.try_inverse()?;
    let step = -(n_inv * gradient);
    let (mut q, mut e, mut fisher) = (Vector4::zeros(), Vector4::zeros(), Matrix4::zeros());
    let mut parts = [Normal::zeros(), Normal::zeros()];
    for (s, (p, pj)) in stations.list.iter().zip(&inverses) {
        let pr = p * (s.r + s.j * step);
        let r_ii = p - (pj * n_inv) * pj.transpose();
        // R Qₖ: the sensor's Qₖ picks a block of columns, the robot's takes a product.
        let rq: [Matrix6<f64>; 4] = std::array::from_fn(|k| match k {
            0 | 1 if wanted.contains(&k) => {
                let mut m = r_ii;
                m.columns_mut(3 - 3 * k, 3).fill(0.0);
                m
            }
            _ if wanted.contains(&k) => r_ii * s.q[k],
            _ => Matrix6::zeros(),
        });
        for (a, &k) in wanted.iter().enumerate() {
            q[k] += match k {
                0 | 1 => pr.fixed_rows::<3>(3 * k).norm_squared(),
                _ => (pr.transpose() * s.q[k] * pr)[0],
            };
            e[k] += rq[k].trace();
            for &l in &wanted[a..] {
                let f = trace_product(&rq[k], &rq[l]);
                fisher[(k, l)] += f;
                fisher[(l, k)] = fisher[(k, l)];
            }
        }
        if share {
            parts[0] += pj.transpose() * (s.q[2] * theta[2] + s.q[3] * theta[3]) * pj;
            parts[1] += pj.transpose() * (s.q[0] * theta[0] + s.q[1] * theta[1]) * pj;
        }
    }
    // X's covariance is the (ω_r, ω_t) block of N⁻¹ = N⁻¹ (robot + sensor) N⁻¹.
    let robot = n_inv * parts[0] * n_inv;
    let sensor = n_inv * parts[1] * n_inv;
    let share = |from: usize| {
        let tr = |m: &Normal| (from..from + 3).map(|k| m[(k, k)]).sum::<f64>();
        let (rb, sn) = (tr(&robot), tr(&sensor));
        if rb + sn > 0.0 { rb / (rb + sn) } else { 0.0 }
    };
    Some(Pass {
        q,
        e,
        fisher,
        robot_share: RobotShare {
            rotation: share(0),
            translation: share(3),
        },
    })
}

/// The free components' Fisher matrix, scaled to unit diagonal, and its inverse; `None` if singular.
fn scaled_inverse(fisher: &Matrix4<f64>, free: &[usize]) -> Option<(Vec<f64>, nalgebra::DMatrix<f64>)> {
    let scale: Vec<f64> = free
        .iter()
        .map(|&k| fisher[(k, k)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let m = nalgebra::DMatrix::from_fn(free.len(), free.len(), |a, b| {
        fisher[(free[a], free[b])] / (scale[a] * scale[b])
    });
    let inverse = m.try_inverse()?;
    (0..free.len())
        .all(|a| inverse[(a, a)].is_finite() && inverse[(a, a)] > 0.0)
        .then_some((scale, inverse))
}

/// The noise levels of `spec` that are not given, estimated from the stations with `weight > 0` at
/// (W, Z), starting from `start` (its sensor levels must be positive; its robot levels, 0 or a
/// previous estimate, start the robot's). `known`: which robot levels an earlier estimate of the same
/// stations found separable, so that it is not judged again.
#[allow(clippy::too_many_arguments)]
pub(crate) fn estimate(
    obs: &[Observation],
    weights: &[f64],
    held: &Held,
    w: &Transform,
    z: &Transform,
    spec: &NoiseSpec,
    start: &NoiseModel,
    known: Option<[bool; 2]>,
) -> Components {
    let stations = stations(obs, weights, held, w, z);
    let given = [spec.sensor_rot, spec.sensor_trans, spec.robot_rot, spec.robot_trans];
    let mut theta = Vector4::new(
        start.sensor_rot.powi(2),
        start.sensor_trans.powi(2),
        spec.robot_rot.unwrap_or(start.robot_rot).powi(2),
        spec.robot_trans.unwrap_or(start.robot_trans).powi(2),
    );
    let floor = [theta[0] * SENSOR_FLOOR, theta[1] * SENSOR_FLOOR];
    let mut separable = [true, true];
    // Too few stations to tell anything apart: 6n residuals, twelve parameters.
    let mut free: Vec<usize> = (0..4).filter(|&k| given[k].is_none()).collect();
    if stations.list.len() < 4 {
        free.retain(|&k| k < 2);
        separable = [given[2].is_some(), given[3].is_some()];
    }
    match known {
        Some(known) => {
            separable = known;
            free.retain(|&k| k < 2 || known[k - 2]);
        }
        None => separate(&stations, &theta, &mut free, &mut separable),
    }
    // A robot level the data do not show above [`SIGNIFICANCE`] standard errors is held at zero and
    // the rest estimated again: weighing by a level that is mostly its own estimate's noise cost
    // accuracy where the robot was exact (eye-to-hand, 8 stations: 1.24× the rotation error).
    let mut last = None;
    for _ in 0..2 {
        last = scoring(&stations, &mut theta, &free, &floor);
        let Some((scale, inverse)) = last.as_ref().and_then(|p| scaled_inverse(&p.fisher, &free)) else {
            break;
        };
        let weak: Vec<usize> = free
            .iter()
            .enumerate()
            .filter(|&(a, &k)| k >= 2 && theta[k] < SIGNIFICANCE * (2.0 * inverse[(a, a)]).sqrt() / scale[a])
            .map(|(_, &k)| k)
            .collect();
        if weak.is_empty() {
            break;
        }
        for k in weak {
            free.retain(|&f| f != k);
            theta[k] = 0.0;
        }
        last = None;
    }
    let levels = |theta: &Vector4<f64>| {
        let sd = |k: usize| theta[k].max(0.0).sqrt();
        NoiseModel {
            sensor_rot: given[0].unwrap_or(sd(0)),
            sensor_trans: given[1].unwrap_or(sd(1)),
            robot_rot: given[2].unwrap_or(sd(2)),
            robot_trans: given[3].unwrap_or(sd(3)),
        }
    };
    let shown = levels(&theta);
    // A sensor level the data cannot tell from zero is weighed at its standard error, not at zero:
    // at zero the fit would take the robot's rotation, read off the rotation residual, as exact
    // and correct the translations by it, which the data do not support (on 20 eye-in-hand
    // stations with the robot's noise dominant, X's translation error was 1.26× that with this
    // floor).
    let last = last.or_else(|| pass(&stations, &theta, &free, false));
    if let Some((scale, inverse)) = last.and_then(|p| scaled_inverse(&p.fisher, &free)) {
        for (a, &k) in free.iter().enumerate().filter(|(_, k)| **k < 2) {
            let standard_error = (2.0 * inverse[(a, a)]).sqrt() / scale[a];
            theta[k] = theta[k].max(standard_error);
        }
    }
    Components {
        noise: levels(&theta),
        shown,
        separable,
        robot_share: pass(&stations, &theta, &[], true).map_or_else(RobotShare::default, |p| p.robot_share),
    }
}

/// Fisher scoring of the `free` components from θ (see the module notes); the last pass.
fn scoring(stations: &Stations, theta: &mut Vector4<f64>, free: &[usize], floor: &[f64; 2]) -> Option<Pass> {
    let mut last = None;
    for _ in 0..MAX_ITERATIONS {
        let Some(pass) = pass(stations, theta, free, false) else {
            break;
        };
        // Components held at zero whose equation still pulls them below it take no step.
        let active: Vec<usize> = free
            .iter()
            .copied()
            .filter(|&k| k < 2 || theta[k] > 0.0 || pass.q[k] > pass.e[k])
            .collect();
        let Some((scale, inverse)) = scaled_inverse(&pass.fisher, &active) else {
            break;
        };
        let rhs: Vec<f64> = active
            .iter()
            .zip(&scale)
            .map(|(&k, s)| (pass.q[k] - pass.e[k]) / s)
            .collect();
        let mut largest: f64 = 0.0;
        for (a, &k) in active.iter().enumerate() {
            let step = (0..active.len()).map(|b| inverse[(a, b)] * rhs[b]).sum::<f64>() / scale[a];
            let before = theta[k];
            theta[k] = if k < 2 {
                (before + step).max(floor[k])
            } else {
                (before + step).max(0.0)
            };
            let reference = if k < 2 { before } else { before.max(theta[k - 2] * 1e-3) };
            largest = largest.max((theta[k] - before).abs() / reference.max(f64::MIN_POSITIVE));
        }
        last = Some(pass);
        if largest < TOLERANCE {
            break;
        }
    }
    last
}

/// The robot's share of X's variance under `noise`, at (W, Z).
pub(crate) fn robot_share(
    obs: &[Observation],
    weights: &[f64],
    held: &Held,
    w: &Transform,
    z: &Transform,
    noise: &NoiseModel,
) -> RobotShare {
    let stations = stations(obs, weights, held, w, z);
    let theta = Vector4::new(
        noise.sensor_rot.powi(2),
        noise.sensor_trans.powi(2),
        noise.robot_rot.powi(2),
        noise.robot_trans.powi(2),
    );
    pass(&stations, &theta, &[], true).map_or_else(RobotShare::default, |p| p.robot_share)
}

/// Leaves out of `free` the robot components the data cannot tell from the others, judged at a
/// trial point where each free robot level equals the sensor's (the estimate's start has them at 0,
/// where nothing is told apart): the most inflated first, while any exceeds [`MAX_INFLATION`], or
/// the translation first while the free components' Fisher matrix is singular (exactly
/// confounded).
fn separate(stations: &Stations, theta: &Vector4<f64>, free: &mut Vec<usize>, separable: &mut [bool; 2]) {
    let mut trial = *theta;
    for &k in free.iter().filter(|&&k| k >= 2) {
        trial[k] = trial[k - 2];
    }
    while free.iter().any(|&k| k >= 2) {
        let Some(pass) = pass(stations, &trial, free, false) else {
            return;
        };
        let worst = match scaled_inverse(&pass.fisher, free) {
            None => [3, 2].into_iter().find(|k| free.contains(k)),
            Some((_, inverse)) => free
                .iter()
                .enumerate()
                .filter(|&(a, &k)| k >= 2 && inverse[(a, a)] > MAX_INFLATION)
                .max_by(|x, y| inverse[(x.0, x.0)].total_cmp(&inverse[(y.0, y.0)]))
                .map(|(_, &k)| k),
        };
        let Some(k) = worst else { return };
        free.retain(|&f| f != k);
        separable[k - 2] = false;
        trial[k] = 0.0;
    }
}
