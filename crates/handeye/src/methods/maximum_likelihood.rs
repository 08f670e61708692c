//! Maximum likelihood: the most accurate answer the data allow, the default method. Method name `ml`.
//!
//! 1. Start from the better (by median residual) of two closed forms that see the data differently
//!    (Park & Martin, from the motions, and Shah, from the absolute poses: [`crate::methods`] wires
//!    them in as [`MaximumLikelihood::starts`]).
//! 2. Refine X and the second constant together from the absolute poses ([`crate::refine`]),
//!    weighting each station by the sensor noise and the robot's.
//! 3. Noise: σ as given; otherwise estimated from the residuals, `σ_r² = Σ|δᵢ|² / (3n − 6)` and
//!    `σ_t² = Σ|εᵢ|² / (3n − 6)` over the inlier stations (the twelve parameters split evenly between
//!    rotation and translation), re-estimated once after refitting with the new weights. While outliers
//!    are sought a robust estimate is used instead, `σ² = median |·|² / 2.366` (2.366 is the median of
//!    χ² with 3 degrees of freedom). The robot's noise, unless given, is estimated with X
//!    ([`crate::variance_components`]: REML over the sensor's and the robot's variances), in up to
//!    two rounds of (levels, fit), a round skipped when no level moves by a per cent; with the
//!    robot's levels at zero the sensor's stay the estimate above, over every station. While the
//!    robot's noise is estimated, stations are screened against the data's own scatter, and given
//!    sensor noise is not checked against the data (what the residuals show beyond it is the
//!    robot's). Robot noise given is checked against what the data show of it.
//! 4. Outliers: more stations whose Mahalanobis residual `rᵀ Σ⁻¹ r` exceeds χ²₆(0.999) = 22.46
//!    under the robust noise estimate than chance allows, or one far beyond it, trigger a consensus
//!    search over stations: minimal samples of 3 stations (giving motions whose axes are not
//!    parallel, as Theorem 4 requires), each solved in closed form. Two scores are kept. The least
//!    median residual (least median of squares) picks one hypothesis, whose inliers are judged at
//!    the median's scale: the better start while most stations are good. It breaks down at half,
//!    so a noise scale also comes from the hypothesis with the least lower-quartile residual (least
//!    quantile of squares, good to three quarters bad stations), and every hypothesis is scored at
//!    that scale by MSAC, `Σ min(rᵢᵀ Σ⁻¹ rᵢ, 22.46)`, each by the stations outside its own sample.
//!    The least-median hypothesis is taken while MSAC scores it within one station of its best and
//!    its median scale keeps no more stations than the MSAC scale does; otherwise the MSAC one, so
//!    that the largest consistent set wins, below half of the stations too. The inliers are refined,
//!    the stations within the threshold at that optimum refined once more, and after a consensus the
//!    fit is repeated with the noise of its optimum, so that the answer does not depend on the
//!    noise at the three-station start. Stations above the threshold at the final estimate, under
//!    the noise the inliers show, are reported as outliers and left out of it. With no bad stations
//!    nothing is left out (except, by the test's nature, about one station in a thousand), so the
//!    robust path costs no accuracy.
//! 5. Uncertainty: the covariance at the optimum ([`crate::refine::uncertainty`]), with the noise as
//!    given or estimated.
//! 6. Given noise is checked against the data: solved first with the noise estimated, and if the
//!    noise given is below half the noise the inliers show, that solution's X and outliers are kept
//!    (noise given too low would leave good stations out), with the covariance under the noise
//!    given; the calibration warns of it with the noise shown.

use crate::consensus::{self, Consensus, Estimator, SCALE_FLOOR, SearchOptions};
use crate::freedom::{self, Gauge};
use crate::linear::translation_least_squares;
use crate::lm::median;
use crate::motion::{Motion, canonical_order};
use crate::one_equation::GeneralSolution;
use crate::refine::{self, NoiseModel, NoiseSpec, Observation, Refinement};
use crate::solver::{Problem, Solution, Solver, SolverError};
use crate::transform::Transform;
use crate::uniqueness::line_angle;
use crate::variance_components::{self, Components};
use nalgebra::Vector6;

/// χ²₆ at 0.999: residuals beyond it mark a station as an outlier.
pub(super) const OUTLIER_CHI2: f64 = 22.458;
/// Median of χ²₆, to turn a median residual into a scale.
const MEDIAN_CHI2_6: f64 = 5.348;
/// Median of χ²₃.
const MEDIAN_CHI2_3: f64 = 2.366;
/// Noise estimates never go below these (rad, m): residuals at rounding level are never outliers.
const NOISE_FLOOR: f64 = 1e-10;
/// RANSAC samples drawn, at most this many stations score each, and the seed of their draw.
const RANSAC_SAMPLES: usize = 200;
const RANSAC_SCORED: usize = 1000;
const RANSAC_SEED: u64 = 0x0a5a_c0de;
/// The quantile of the residuals whose least value picks the noise scale, and χ²₆ at it.
const SCALE_QUANTILE: f64 = 0.25;
const CHI2_6_AT_QUARTER: f64 = 3.455;
/// A single station this many times beyond the outlier threshold is gross enough to search for a
/// consensus (chance alone puts one in a thousand just past it, never this far).
const GROSS_FACTOR: f64 = 100.0;
/// The share of good stations beyond [`OUTLIER_CHI2`] (χ²₆ at 0.999).
const CHANCE_BEYOND_THRESHOLD: f64 = 1e-3;
/// How far (standard deviations of the binomial count) the stations beyond the threshold must
/// exceed chance, and how many there must be at least, to search for a consensus.
const BINOMIAL_SIGMAS: f64 = 3.0;
const MIN_SUSPECT_STATIONS: f64 = 2.0;
/// The median's inliers may exceed the MSAC scale's by one station in this many (at least one).
const MEDIAN_SLACK_PER: usize = 20;

fn observations(problem: &Problem) -> Vec<Observation> {
    refine::observations(&problem.robot_poses, problem.stations, problem.setup)
}

fn parts(r: &Vector6<f64>) -> (f64, f64) {
    (r.fixed_rows::<3>(0).norm_squared(), r.fixed_rows::<3>(3).norm_squared())
}

/// Noise from residuals: robust (medians) or by the dof-corrected mean over the active stations.
fn estimate(res: &[Vector6<f64>], active: &[bool], robust: bool, spec: &NoiseSpec) -> NoiseModel {
    let (rot, trans): (Vec<f64>, Vec<f64>) = res
        .iter()
        .zip(active)
        .filter(|(_, a)| **a)
        .map(|(r, _)| parts(r))
        .unzip();
    let n = rot.len() as f64;
    let (sr2, st2) = if robust {
        (median(rot) / MEDIAN_CHI2_3, median(trans) / MEDIAN_CHI2_3)
    } else {
        let dof = (3.0 * n - 6.0).max(1.0);
        (rot.iter().sum::<f64>() / dof, trans.iter().sum::<f64>() / dof)
    };
    NoiseModel {
        sensor_rot: spec.sensor_rot.unwrap_or(sr2.sqrt().max(NOISE_FLOOR)),
        sensor_trans: spec.sensor_trans.unwrap_or(st2.sqrt().max(NOISE_FLOOR)),
        robot_rot: spec.robot_rot.unwrap_or(0.0),
        robot_trans: spec.robot_trans.unwrap_or(0.0),
    }
}

/// A closed-form (W, Z) from three stations, or `None` if their motions do not determine one.
fn hypothesis(problem: &Problem, idx: [usize; 3]) -> Option<(Transform, Transform)> {
    if let Some(gauge) = &problem.gauge {
        return held_hypothesis(problem, gauge, idx);
    }
    let families: Vec<GeneralSolution> = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| {
            let (a, b) = (idx[i], idx[j]);
            let t6 = [&problem.robot_poses[a], &problem.robot_poses[b]];
            let obj = [
                &problem.stations[a].sensor_T_target,
                &problem.stations[b].sensor_T_target,
            ];
            GeneralSolution::new(&Motion::between(a, b, t6, obj))
        })
        .filter(|f| f.a.angle > 0.05 && f.b.angle > 0.05)
        .collect();
    let spread = families
        .iter()
        .enumerate()
        .flat_map(|(i, f)| families[i + 1..].iter().map(move |g| line_angle(&f.a.axis, &g.a.axis)))
        .fold(0.0, f64::max);
    if spread < 2f64.to_radians() {
        return None;
    }
    let r_x = crate::rotation::procrustes(
        families
            .iter()
            .map(|f| (f.a.angle * f.a.axis, f.b.angle * f.b.axis, 1.0)),
    )?;
    let x = Transform::new(r_x, translation_least_squares(&families, &r_x)?);
    let z = Transform::mean(&idx.map(|i| problem.robot_poses[i] * x * problem.stations[i].sensor_T_target))?;
    Some((x.inverse(), z))
}

/// The held start (see [`crate::freedom`]) from three stations, as (W, Z).
fn held_hypothesis(problem: &Problem, gauge: &Gauge, idx: [usize; 3]) -> Option<(Transform, Transform)> {
    let robot_poses = idx.map(|i| problem.robot_poses[i]);
    let stations = idx.map(|i| problem.stations[i]);
    let families: Vec<GeneralSolution> = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| {
            let t6 = [&robot_poses[i], &robot_poses[j]];
            let obj = [&stations[i].sensor_T_target, &stations[j].sensor_T_target];
            GeneralSolution::new(&Motion::between(idx[i], idx[j], t6, obj))
        })
        .filter(|f| f.a.angle > 0.05 && f.b.angle > 0.05)
        .collect();
    if gauge.axis.is_some() && families.is_empty() {
        return None;
    }
    let (x, z) = freedom::start(&families, &robot_poses, &stations, gauge, &problem.held)?;
    Some((x.inverse(), z))
}

/// The stations as a consensus search sees them: three propose a closed-form (W, Z)
/// ([`hypothesis`]); each scores it by its Mahalanobis cost under `noise` (χ²₆ for a good one).
struct Stations<'a> {
    problem: &'a Problem<'a>,
    obs: &'a [Observation],
    noise: &'a NoiseModel,
}

impl Estimator for Stations<'_> {
    type Model = (Transform, Transform);
    const SAMPLE: usize = 3;

    fn propose(&self, sample: &[usize]) -> Option<Self::Model> {
        hypothesis(self.problem, [sample[0], sample[1], sample[2]])
    }

    fn cost(&self, (w, z): &Self::Model, i: usize) -> f64 {
        let r = refine::residuals(&self.obs[i..=i], w, z)[0];
        let (a, b) = parts(&r);
        a / self.noise.sensor_rot.powi(2) + b / self.noise.sensor_trans.powi(2)
    }
}

/// The consensus search over the stations (see the module notes).
fn ransac(problem: &Problem, obs: &[Observation], noise: &NoiseModel) -> Option<Consensus<(Transform, Transform)>> {
    let stations = Stations { problem, obs, noise };
    let options = SearchOptions {
        samples: RANSAC_SAMPLES,
        scored: RANSAC_SCORED,
        seed: RANSAC_SEED,
        threshold: OUTLIER_CHI2,
        scale_quantile: (SCALE_QUANTILE, CHI2_6_AT_QUARTER),
        mean_cost: 6.0,
    };
    consensus::search(&stations, &canonical_order(problem.stations), &options)
}

/// Maximum likelihood as a [`Solver`].
pub(super) struct MaximumLikelihood {
    /// The closed forms whose better answer starts the refinement.
    pub starts: [&'static dyn Solver; 2],
}

impl Solver for MaximumLikelihood {
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError> {
        // Work in the canonical station order, so that sums, samples and stopping points, and so the
        // answer, do not depend on the order of the rows.
        let order = canonical_order(problem.stations);
        let stations: Vec<_> = order.iter().map(|&i| problem.stations[i]).collect();
        let canonical = Problem {
            stations: &stations,
            robot_poses: order.iter().map(|&i| problem.robot_poses[i]).collect(),
            ..problem.clone()
        };
        let mut solution = self.solve_checking_given_noise(&canonical)?;
        if let Some(r) = solution.refinement.as_mut() {
            r.outliers = r.outliers.iter().map(|&k| order[k]).collect();
            r.outliers.sort_unstable();
        }
        Ok(solution)
    }
}

impl MaximumLikelihood {
    /// With noise given, the data are first solved with it estimated. If the noise given is far
    /// below what they show, X, the second constant and the outliers are that solution's (noise
    /// given too low would leave good stations out), with the covariance under the noise given and
    /// the noise shown beside it, which the calibration warns of. Otherwise the noise given is used
    /// throughout.
    fn solve_checking_given_noise(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let spec = problem.noise;
        // With the robot's noise estimated too, whatever the residuals show beyond the sensor
        // noise given is the robot's: there is nothing to check the given levels against.
        if (spec.sensor_rot.is_none() && spec.sensor_trans.is_none()) || !spec.robot_given() {
            return self.solve_in_order(problem);
        }
        let estimating = Problem {
            noise: NoiseSpec {
                sensor_rot: None,
                sensor_trans: None,
                ..spec
            },
            ..problem.clone()
        };
        let mut estimated = self.solve_in_order(&estimating)?;
        let Some(r) = estimated.refinement.as_mut() else {
            return self.solve_in_order(problem);
        };
        let below = |g: Option<f64>, shown: f64| g.is_some_and(|g| g < refine::NOISE_BELOW_DATA_FRACTION * shown);
        if !below(spec.sensor_rot, r.noise_shown.sensor_rot) && !below(spec.sensor_trans, r.noise_shown.sensor_trans) {
            return self.solve_in_order(problem);
        }
        let noise = NoiseModel {
            sensor_rot: spec.sensor_rot.unwrap_or(r.noise.sensor_rot),
            sensor_trans: spec.sensor_trans.unwrap_or(r.noise.sensor_trans),
            ..r.noise
        };
        let (w, z) = (
            estimated.transform.inverse(),
            estimated.target.unwrap_or_else(Transform::identity),
        );
        let obs = observations(problem);
        let weights: Vec<f64> = (0..obs.len())
            .map(|k| if r.outliers.contains(&k) { 0.0 } else { 1.0 })
            .collect();
        let info = refine::information(&obs, &w, &z, &noise);
        let normal = refine::normal_matrix(&obs, &info, &weights, &problem.held, &w, &z);
        r.uncertainty = refine::uncertainty(&refine::Fit {
            w,
            z,
            cost: 0.0,
            iterations: r.iterations,
            status: r.status,
            normal,
        });
        r.noise = noise;
        r.noise_estimated = spec.sensor_rot.is_none() || spec.sensor_trans.is_none();
        Ok(estimated)
    }

    /// The refinement of the module notes, step by step: the better closed form, a first fit of
    /// every station, a consensus search when some look bad, then fits of the inliers.
    fn solve_in_order(&self, problem: &Problem) -> Result<Solution, SolverError> {
        let obs = observations(problem);
        let spec = problem.noise;
        // Stations are screened against the scatter the data show when the robot's noise is not
        // given: sensor noise given alone cannot say how far a good station may lie.
        let screening = if spec.robot_given() {
            spec
        } else {
            NoiseSpec {
                sensor_rot: None,
                sensor_trans: None,
                ..spec
            }
        };
        let all = vec![true; obs.len()];
        let (w0, z0) = self.best_start(problem, &obs)?;
        // A first fit of all stations under a robust noise estimate.
        let noise0 = estimate(&refine::residuals(&obs, &w0, &z0), &all, true, &screening);
        let info0 = refine::information(&obs, &w0, &z0, &noise0);
        let first = refine::fit(
            &obs,
            &info0,
            &vec![1.0; obs.len()],
            &problem.held,
            (w0, z0),
            &problem.lm,
        );
        let res1 = refine::residuals(&obs, &first.w, &first.z);
        let robust = estimate(&res1, &all, true, &screening);
        let costs1 = refine::information(&obs, &first.w, &first.z, &robust).mahalanobis(&res1);
        let consensus = if looks_bad(&costs1) && obs.len() > 3 {
            ransac(problem, &obs, &robust).map(|found| consensus_inliers(&obs, &found, &robust, &screening))
        } else {
            None
        };
        let used_ransac = consensus.is_some();
        let (w, z, mut inliers) = consensus.unwrap_or((first.w, first.z, all));
        // The stations within the threshold at the inliers' optimum are the inliers of one more
        // round, if they differ (more rounds peel good stations off one by one, each tightening
        // the noise).
        let fit = |inliers: &[bool], w, z| fit_inliers(problem, &obs, inliers, w, z);
        let mut found = fit(&inliers, w, z)?;
        if found.next != inliers && found.next.iter().filter(|&&i| i).count() >= 3 {
            inliers = found.next.clone();
            found = fit(&inliers, found.fit.w, found.fit.z)?;
        }
        // From a consensus start the weights were set by the noise at a three-station hypothesis,
        // whose rotation-to-translation balance can be far off; one more fit with the noise of the
        // optimum makes the answer the likelihood's, not the start's.
        if used_ransac {
            found = fit(&inliers, found.fit.w, found.fit.z)?;
        }
        let f = found.fit;
        let refinement = Refinement {
            noise: found.noise,
            noise_shown: found.shown,
            noise_estimated: spec.sensor_rot.is_none() || spec.sensor_trans.is_none(),
            robot_noise: found.components.robot_noise(&spec),
            robot_share: found.components.robot_share,
            uncertainty: refine::uncertainty(&f),
            outliers: inliers
                .iter()
                .enumerate()
                .filter(|(_, i)| !**i)
                .map(|(k, _)| k)
                .collect(),
            ransac: used_ransac,
            iterations: f.iterations,
            status: f.status,
        };
        Ok(Solution {
            transform: f.w.inverse(),
            target: Some(f.z),
            notes: vec![],
            refinement: Some(refinement),
        })
    }

    /// The closed form whose answer the robust noise estimate scores best (the median of the
    /// stations' Mahalanobis costs), as (W, Z) = (X⁻¹, the second constant).
    fn best_start(&self, problem: &Problem, obs: &[Observation]) -> Result<(Transform, Transform), SolverError> {
        if let Some(gauge) = &problem.gauge {
            let (x, z) = freedom::start(
                &problem.families,
                &problem.robot_poses,
                problem.stations,
                gauge,
                &problem.held,
            )
            .ok_or(SolverError::NoStart)?;
            return Ok((x.inverse(), z));
        }
        let all = vec![true; obs.len()];
        let score = |w: &Transform, z: &Transform| {
            let res = refine::residuals(obs, w, z);
            let noise = estimate(&res, &all, true, &problem.noise);
            let info = refine::information(obs, w, z, &noise);
            median(info.mahalanobis(&res))
        };
        self.starts
            .iter()
            .flat_map(|start| start.solve(problem))
            .map(|s| {
                let z = s.target.or_else(|| {
                    Transform::mean(
                        &problem
                            .robot_poses
                            .iter()
                            .zip(problem.stations)
                            .map(|(t6, st)| *t6 * s.transform * st.sensor_T_target)
                            .collect::<Vec<_>>(),
                    )
                });
                (s.transform.inverse(), z.unwrap_or_else(Transform::identity))
            })
            .map(|(w, z)| (score(&w, &z), w, z))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, w, z)| (w, z))
            .ok_or(SolverError::NoStart)
    }
}

/// Whether the first fit's costs show bad stations: one gross one, or more beyond the threshold
/// than chance allows. Good data exceed it by chance in one station of a thousand; only more than
/// that (three standard deviations of the binomial count, and at least two) is suspicious enough
/// to search for a consensus.
fn looks_bad(costs: &[f64]) -> bool {
    let exceeding = costs.iter().filter(|&&s| s > OUTLIER_CHI2).count() as f64;
    let chance = CHANCE_BEYOND_THRESHOLD * costs.len() as f64;
    let gross = costs.iter().any(|&s| s > GROSS_FACTOR * OUTLIER_CHI2);
    gross || (exceeding >= MIN_SUSPECT_STATIONS && exceeding > chance + BINOMIAL_SIGMAS * chance.sqrt())
}

/// The start and inliers a consensus gives. The least-median hypothesis, its inliers judged at
/// the median's scale, while MSAC scores it as well as its own best (with a majority of good
/// stations it is the better start: its scale sees them all); otherwise the median has broken down,
/// and the MSAC hypothesis is taken at its own scale.
fn consensus_inliers(
    obs: &[Observation],
    found: &Consensus<(Transform, Transform)>,
    robust: &NoiseModel,
    spec: &NoiseSpec,
) -> (Transform, Transform, Vec<bool>) {
    let n = obs.len();
    let all = vec![true; n];
    let given = spec.sensor_rot.is_some() && spec.sensor_trans.is_some();
    let (wh, zh) = found.median;
    let res = refine::residuals(obs, &wh, &zh);
    let s_noise = estimate(&res, &all, true, spec);
    let costs = refine::information(obs, &wh, &zh, &s_noise).mahalanobis(&res);
    let scale = if given {
        1.0
    } else {
        (median(costs.clone()) / MEDIAN_CHI2_6).max(SCALE_FLOOR)
    };
    let by_median: Vec<bool> = costs.iter().map(|&s| s / scale <= OUTLIER_CHI2).collect();
    // Bad stations inflate the median's scale: it must keep no more stations than the MSAC scale
    // keeps of the same hypothesis (but one in twenty).
    let msac_scale = if given { found.msac.1.max(1.0) } else { found.msac.1 };
    let by_msac = refine::information(obs, &wh, &zh, robust)
        .mahalanobis(&res)
        .iter()
        .filter(|&&s| s / msac_scale <= OUTLIER_CHI2)
        .count();
    let kept = by_median.iter().filter(|&&i| i).count();
    if found.median_holds && kept <= by_msac + (n / MEDIAN_SLACK_PER).max(1) {
        return (wh, zh, by_median);
    }
    let ((wh, zh), scale) = found.msac;
    let res = refine::residuals(obs, &wh, &zh);
    let costs = refine::information(obs, &wh, &zh, robust).mahalanobis(&res);
    // Noise given is never judged tighter than given; looser when the data show more.
    let scale = if given { scale.max(1.0) } else { scale };
    (wh, zh, costs.iter().map(|&s| s / scale <= OUTLIER_CHI2).collect())
}

/// Rounds of (noise levels, fit) when the robot's noise is estimated with X: the first fit's weights
/// take the robot as exact, the second's are close to the optimum's, the third's change X by a
/// small fraction of its σ.
const JOINT_ROUNDS: usize = 2;
/// A noise level that moves by less than this fraction between rounds does not call for a refit.
const REFIT_CHANGE: f64 = 0.01;

/// What [`fit_inliers`] found.
struct InlierFit {
    fit: refine::Fit,
    /// The noise used for the weights and the covariance.
    noise: NoiseModel,
    /// The sensor noise the inliers show (estimated, whatever was given).
    shown: NoiseModel,
    /// The components of `noise` as estimated (or given).
    components: Components,
    /// The stations within the threshold at the optimum.
    next: Vec<bool>,
}

/// A fit of the inliers with the noise they show, and the stations within the threshold at its
/// optimum. The covariance is taken with the noise given, or else the noise the inliers show at the
/// optimum.
fn fit_inliers(
    problem: &Problem,
    obs: &[Observation],
    inliers: &[bool],
    w: Transform,
    z: Transform,
) -> Result<InlierFit, SolverError> {
    let spec = problem.noise;
    let unknown_sensor = NoiseSpec {
        sensor_rot: None,
        sensor_trans: None,
        ..spec
    };
    if inliers.iter().filter(|&&i| i).count() < 3 {
        return Err(SolverError::NoConsensus);
    }
    let weights: Vec<f64> = inliers.iter().map(|&i| if i { 1.0 } else { 0.0 }).collect();
    let fit = |noise: &NoiseModel, w: Transform, z: Transform| {
        refine::fit(
            obs,
            &refine::information(obs, &w, &z, noise),
            &weights,
            &problem.held,
            (w, z),
            &problem.lm,
        )
    };
    let mut noise = estimate(&refine::residuals(obs, &w, &z), inliers, false, &spec);
    let mut f = fit(&noise, w, z);
    let mut res = refine::residuals(obs, &f.w, &f.z);
    // The cheap estimate ([`estimate`]) puts all of the residuals down to the sensor: right only
    // when the robot is exact.
    let robot_exact = spec.robot_rot == Some(0.0) && spec.robot_trans == Some(0.0);
    let mut known = None;
    // The last estimate, while it was made at the fit's optimum (no refit after it).
    let mut current = None;
    if !spec.robot_given() {
        for _ in 0..JOINT_ROUNDS {
            let mut c = variance_components::estimate(obs, &weights, &problem.held, &f.w, &f.z, &spec, &noise, known);
            known = Some(c.separable);
            // With the robot's levels at zero the sensor's are those of every station, as before
            // (the components see at most a few hundred).
            if c.noise.robot_rot == 0.0 && c.noise.robot_trans == 0.0 {
                c.noise = estimate(&res, inliers, false, &spec);
                c.shown = c.noise;
            }
            let next = c.noise;
            // Weights within a per cent of those of the fit change X by far less than its σ.
            let changed = |a: f64, b: f64| (a - b).abs() > REFIT_CHANGE * a.max(b);
            let refit = changed(next.sensor_rot, noise.sensor_rot)
                || changed(next.sensor_trans, noise.sensor_trans)
                || changed(next.robot_rot, noise.robot_rot)
                || changed(next.robot_trans, noise.robot_trans);
            noise = next;
            if !refit {
                current = Some(c);
                break;
            }
            f = fit(&noise, f.w, f.z);
            res = refine::residuals(obs, &f.w, &f.z);
        }
    }
    let (components, shown) = if !robot_exact {
        let c = current.unwrap_or_else(|| {
            variance_components::estimate(obs, &weights, &problem.held, &f.w, &f.z, &spec, &noise, known)
        });
        let shown = match (spec.sensor_rot, spec.sensor_trans) {
            (None, None) => c.shown,
            _ => {
                let start = estimate(&res, inliers, false, &unknown_sensor);
                variance_components::estimate(obs, &weights, &problem.held, &f.w, &f.z, &unknown_sensor, &start, None)
                    .shown
            }
        };
        (c, shown)
    } else {
        let noise = estimate(&res, inliers, false, &spec);
        let c = Components {
            noise,
            shown: noise,
            separable: [true, true],
            robot_share: variance_components::robot_share(obs, &weights, &problem.held, &f.w, &f.z, &noise),
        };
        (c, estimate(&res, inliers, false, &unknown_sensor))
    };
    // Robot noise given is checked against what the data show of it (a warning when far below).
    let mut shown = shown;
    if spec.robot_given() {
        let free_robot = NoiseSpec {
            robot_rot: None,
            robot_trans: None,
            ..spec
        };
        let robot = variance_components::estimate(
            obs,
            &weights,
            &problem.held,
            &f.w,
            &f.z,
            &free_robot,
            &components.noise,
            None,
        )
        .shown;
        shown.robot_rot = robot.robot_rot;
        shown.robot_trans = robot.robot_trans;
    }
    let noise = components.noise;
    let judged = NoiseModel {
        sensor_rot: noise.sensor_rot.max(shown.sensor_rot),
        sensor_trans: noise.sensor_trans.max(shown.sensor_trans),
        ..noise
    };
    let next: Vec<bool> = refine::information(obs, &f.w, &f.z, &judged)
        .mahalanobis(&res)
        .iter()
        .map(|&v| v <= OUTLIER_CHI2)
        .collect();
    let info = refine::information(obs, &f.w, &f.z, &noise);
    let normal = refine::normal_matrix(obs, &info, &weights, &problem.held, &f.w, &f.z);
    Ok(InlierFit {
        fit: refine::Fit { normal, ..f },
        noise,
        shown,
        components,
        next,
    })
}
