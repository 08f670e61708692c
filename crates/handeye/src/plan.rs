//! Which stations to record: the information each candidate station would add about X, under the
//! same model the maximum-likelihood fit uses (the refinement's, [`crate::Refinement`]), and a
//! choice of N stations that maximises it.
//!
//! Each station contributes `Jᵢᵀ Λᵢ Jᵢ` to the 12 × 12 normal matrix of (W = X⁻¹, Z), with Jᵢ the
//! residual's Jacobian at the exact pose and `Λᵢ = (Σ_sensor,ᵢ + Gᵢ Σ_robot Gᵢᵀ)⁻¹`: the sensor's
//! covariance of that view (from the pixels, which the caller computes: it depends on the camera and
//! the board) and the robot's noise carried through Gᵢ. X's covariance is the (W, W) block of the
//! inverse, mapped to X as the fit reports it, once Z is marginalised (the Schur complement). The
//! choice minimises a [`Criterion`] of that covariance: by default the mean squared error of points
//! at the working distance (A-optimal in millimetres), or D-optimal, or one working point's error;
//! greedily, then exchanging chosen stations for unchosen ones while that gains (Fedorov's exchange).

use crate::refine::{self, Normal, Observation, Uncertainty};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::{Matrix3, Matrix6};

/// A station that could be recorded, as the planner sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct PlannedView {
    /// The robot pose.
    pub base_T_gripper: Transform,
    /// The sensor pose it would see, exactly.
    pub sensor_T_target: Transform,
    /// The sensor pose's covariance, rotation (rad) then translation (m), as the fit's residual
    /// `R_measured = exp([δ]×) R`, `t_measured = t + ε`.
    pub sensor_covariance: Matrix6<f64>,
}

/// The cell as the planner models it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanModel {
    /// The setup.
    pub setup: Setup,
    /// X, roughly.
    pub x: Transform,
    /// The second constant, roughly: `base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand.
    pub target: Transform,
    /// The robot's noise σ, rad and m (the sensor's comes with each view).
    pub robot_rot: f64,
    /// The robot's translation noise σ, m.
    pub robot_trans: f64,
}

/// A weak prior (1 rad, 1 m) that keeps the normal matrix invertible while the first stations are
/// chosen; data outweigh it by many orders of magnitude.
const PRIOR: f64 = 1.0;

impl PlanModel {
    fn w_z(&self) -> (Transform, Transform) {
        (self.x.inverse(), self.target)
    }

    /// The station's share of the normal matrix.
    pub(crate) fn information(&self, view: &PlannedView) -> Normal {
        let station = Station {
            base_T_gripper: view.base_T_gripper,
            sensor_T_target: view.sensor_T_target,
        };
        let t6 = self.setup.robot_pose(&station);
        let obs: Observation = refine::observations(&[t6], &[station], self.setup)[0];
        let (w, z) = self.w_z();
        let (r, p) = refine::residual(&obs, &obs.a, &w, &z);
        let j = refine::jacobian(&r, &p);
        let g = refine::robot_jacobian(&obs, &w, &z);
        let robot = Matrix6::from_diagonal(&nalgebra::Vector6::new(
            self.robot_rot.powi(2),
            self.robot_rot.powi(2),
            self.robot_rot.powi(2),
            self.robot_trans.powi(2),
            self.robot_trans.powi(2),
            self.robot_trans.powi(2),
        ));
        let sigma = view.sensor_covariance + g * robot * g.transpose();
        match sigma.try_inverse() {
            Some(lambda) => j.transpose() * lambda * j,
            None => Normal::zeros(),
        }
    }

    /// X's covariance from the stations' normal matrix, `None` where it is singular.
    pub fn uncertainty(&self, normal: &Normal) -> Option<Uncertainty> {
        let (w, _) = self.w_z();
        refine::uncertainty_of(normal, &w)
    }

    /// The predicted uncertainty of X from these stations.
    pub fn predict(&self, views: &[PlannedView]) -> Option<Uncertainty> {
        let h = views
            .iter()
            .map(|v| self.information(v))
            .fold(Normal::zeros(), |a, b| a + b);
        self.uncertainty(&h)
    }
}

/// What the choice maximises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// The determinant of X's information (D-optimal): the volume of its uncertainty, rotation and
    /// translation together.
    DOptimal,
    /// The mean squared error of points at `lever` metres from the sensor in every direction:
    /// `tr Σ_t + lever² tr Σ_r / 1.5`, A-optimal in millimetres at the working distance (a point
    /// at distance L in a random direction moves by `|δ × p|`, whose mean square is `2/3 L² tr Σ_r`
    /// for isotropic δ).
    Distance {
        /// Metres.
        lever: f64,
    },
    /// The mean squared error of one working point (sensor frame, metres) in X's parent frame: the
    /// `--at` point.
    At(nalgebra::Vector3<f64>),
}

/// X's covariance (in the refinement's W parameters, rotation then translation) from a normal
/// matrix with the prior, Z marginalised: the inverse of the Schur complement.
fn x_covariance(h: &Normal) -> Option<Matrix6<f64>> {
    let h = h + Normal::identity() * PRIOR;
    let a: Matrix6<f64> = h.fixed_view::<6, 6>(0, 0).into();
    let b: Matrix6<f64> = h.fixed_view::<6, 6>(0, 6).into();
    let d: Matrix6<f64> = h.fixed_view::<6, 6>(6, 6).into();
    let d_inv = d.cholesky()?.inverse();
    (a - b * d_inv * b.transpose()).cholesky().map(|c| c.inverse())
}

impl Criterion {
    /// The value to maximise, from a normal matrix (NaN never: a failed inverse is −∞).
    fn value(&self, h: &Normal) -> f64 {
        let Some(c) = x_covariance(h) else {
            return f64::NEG_INFINITY;
        };
        let tr = |k: usize| (0..3).map(|i| c[(k + i, k + i)]).sum::<f64>();
        let v = match self {
            Criterion::DOptimal => -c.determinant().max(f64::MIN_POSITIVE).ln(),
            Criterion::Distance { lever } => -(tr(3) + lever * lever * tr(0) * 2.0 / 3.0),
            Criterion::At(p) => {
                // In W's parameters X moves by δ = −R_X ω_r, δt = −R_X ω_t; the point R_X p + t_X
                // by −[R_X p]× δ + δt = R_X ([p]× ω_r − ω_t).
                let mut j = nalgebra::SMatrix::<f64, 3, 6>::zeros();
                j.fixed_view_mut::<3, 3>(0, 0).copy_from(&crate::rotation::skew(p));
                j.fixed_view_mut::<3, 3>(0, 3).copy_from(&-Matrix3::identity());
                -(j * c * j.transpose()).trace()
            }
        };
        if v.is_nan() { f64::NEG_INFINITY } else { v }
    }
}

/// A choice of stations.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// The chosen candidates, by index, in the order chosen.
    pub chosen: Vec<usize>,
    /// X's predicted uncertainty with the recorded stations and the first k chosen, for every k
    /// from 1 (as the greedy pass added them: the curve over N).
    pub curve: Vec<Option<Uncertainty>>,
    /// X's predicted uncertainty with the recorded stations and all chosen.
    pub uncertainty: Option<Uncertainty>,
}

/// When to stop adding stations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Enough {
    /// This many stations.
    Count(usize),
    /// As many as bring the root-sum-square 1σ of X's translation to this (metres), at most `most`.
    TranslationSigma {
        /// The σ wanted, metres.
        sigma: f64,
        /// The most stations to add.
        most: usize,
    },
}

/// The root-sum-square of X's translation 1σ, metres.
pub fn translation_sigma(u: &Uncertainty) -> f64 {
    u.translation_1sigma.norm()
}

/// The root-sum-square of X's rotation 1σ, radians.
pub fn rotation_sigma(u: &Uncertainty) -> f64 {
    u.rotation_1sigma.norm()
}

/// Chooses stations among `candidates` to add to `recorded` (either may be empty), best by
/// `criterion`: greedily, then (for a count) by exchange; `curve_to` extends the greedy curve past
/// the count.
pub fn select(
    model: &PlanModel,
    recorded: &[PlannedView],
    candidates: &[PlannedView],
    (enough, criterion): (Enough, Criterion),
    curve_to: usize,
) -> Selection {
    let value = |h: &Normal| criterion.value(h);
    let info: Vec<Normal> = candidates.iter().map(|c| model.information(c)).collect();
    let base = recorded
        .iter()
        .map(|v| model.information(v))
        .fold(Normal::zeros(), |a, b| a + b);
    let (count, stop) = match enough {
        Enough::Count(n) => (n.min(candidates.len()), None),
        Enough::TranslationSigma { sigma, most } => (most.min(candidates.len()), Some(sigma)),
    };
    let longest = count.max(curve_to).min(candidates.len());
    let mut used = vec![false; candidates.len()];
    let mut h = base;
    let mut order = vec![];
    let mut curve = vec![];
    for _ in 0..longest {
        let best = (0..candidates.len())
            .filter(|&i| !used[i])
            .map(|i| (i, value(&(h + info[i]))))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((i, _)) = best else { break };
        used[i] = true;
        h += info[i];
        order.push(i);
        let u = model.uncertainty(&h);
        curve.push(u);
        if order.len() <= count
            && let (Some(s), Some(u)) = (stop, u)
            && translation_sigma(&u) <= s
        {
            break;
        }
    }
    let take = match stop {
        Some(_) => order.len().min(count),
        None => count.min(order.len()),
    };
    let mut chosen: Vec<usize> = order[..take].to_vec();
    if stop.is_none() {
        exchange(&info, &base, &mut chosen, &value);
    }
    let h = chosen.iter().fold(base, |a, &i| a + info[i]);
    Selection {
        uncertainty: model.uncertainty(&h),
        chosen,
        curve,
    }
}

/// Fedorov's exchange: swap a chosen station for an unchosen one while that raises the criterion.
fn exchange(info: &[Normal], base: &Normal, chosen: &mut [usize], criterion: &impl Fn(&Normal) -> f64) {
    let total = |c: &[usize]| c.iter().fold(*base, |a, &i| a + info[i]);
    let mut h = total(chosen);
    let mut value = criterion(&h);
    for _pass in 0..6 {
        let mut improved = false;
        for slot in 0..chosen.len() {
            let without = h - info[chosen[slot]];
            let best = (0..info.len())
                .filter(|i| !chosen.contains(i))
                .map(|i| (i, criterion(&(without + info[i]))))
                .max_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((i, v)) = best
                && v > value + 1e-9
            {
                chosen[slot] = i;
                h = without + info[i];
                value = v;
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::{SimulationConfig, simulate};

    fn views(setup: Setup, n: usize, seed: u64) -> (PlanModel, Vec<PlannedView>) {
        let run = simulate(&SimulationConfig {
            stations: n,
            setup,
            seed,
            ..Default::default()
        })
        .unwrap();
        let cov = Matrix6::from_diagonal(&nalgebra::Vector6::new(1e-6, 1e-6, 1e-6, 1e-8, 1e-8, 1e-8));
        let model = PlanModel {
            setup,
            x: run.transform,
            target: run.target,
            robot_rot: 0.001,
            robot_trans: 0.0005,
        };
        let v = run
            .stations
            .iter()
            .map(|s| PlannedView {
                base_T_gripper: s.base_T_gripper,
                sensor_T_target: s.sensor_T_target,
                sensor_covariance: cov,
            })
            .collect();
        (model, v)
    }

    /// The prediction is the fit's own covariance: ml's 1σ on the same stations with the same noise
    /// given, at the exact answer.
    #[test]
    fn the_prediction_is_the_fits_covariance() {
        use crate::{NoiseSpec, SolveOptions, calibrate};
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let (model, v) = views(setup, 12, 3);
            let predicted = model.predict(&v).unwrap();
            let stations: Vec<Station> = v
                .iter()
                .map(|v| Station {
                    base_T_gripper: v.base_T_gripper,
                    sensor_T_target: v.sensor_T_target,
                })
                .collect();
            let options = SolveOptions {
                noise: NoiseSpec {
                    sensor_rot: Some(1e-3),
                    sensor_trans: Some(1e-4),
                    robot_rot: Some(0.001),
                    robot_trans: Some(0.0005),
                },
                ..SolveOptions::default()
            };
            let cal = calibrate(&stations, setup, &options).unwrap();
            let fitted = cal.refinement.unwrap().uncertainty.unwrap();
            for k in 0..3 {
                let (a, b) = (predicted.translation_1sigma[k], fitted.translation_1sigma[k]);
                assert!((a / b - 1.0).abs() < 1e-3, "{setup}: {a} against {b}");
                let (a, b) = (predicted.rotation_1sigma[k], fitted.rotation_1sigma[k]);
                assert!((a / b - 1.0).abs() < 1e-3, "{setup}: {a} against {b}");
            }
        }
    }

    /// The chosen stations beat the first ones, the curve falls, and a σ asked for stops the count.
    #[test]
    fn chosen_stations_beat_arbitrary_ones() {
        let (model, v) = views(Setup::EyeInHand, 200, 5);
        let s = select(
            &model,
            &[],
            &v,
            (Enough::Count(10), Criterion::Distance { lever: 0.5 }),
            20,
        );
        assert_eq!(s.chosen.len(), 10);
        let chosen: Vec<PlannedView> = s.chosen.iter().map(|&i| v[i]).collect();
        let mine = translation_sigma(&model.predict(&chosen).unwrap());
        let first = translation_sigma(&model.predict(&v[..10]).unwrap());
        assert!(mine < first / 1.3, "{mine} against {first}");
        assert_eq!(s.curve.len(), 20);
        let sig: Vec<f64> = s.curve.iter().skip(3).map(|u| translation_sigma(&u.unwrap())).collect();
        assert!(sig.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)), "{sig:?}");
        let target = sig[10];
        let until = select(
            &model,
            &[],
            &v,
            (
                Enough::TranslationSigma {
                    sigma: target,
                    most: 100,
                },
                Criterion::DOptimal,
            ),
            0,
        );
        assert!(until.chosen.len() <= 14, "{}", until.chosen.len());
        assert!(translation_sigma(&until.uncertainty.unwrap()) <= target);
    }
}
