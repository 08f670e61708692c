//! Inverse kinematics: the joint values that put a chain's tip at a given `base_T_tip`.
//!
//! Two solvers:
//! - **Closed form** for arms shaped like the Universal Robots (standard DH with α = (π/2, 0, 0,
//!   π/2, −π/2, ·), a = (0, a₂, a₃, 0, 0, ·), d = (d₁, 0, 0, d₄, d₅, ·)): all eight branches
//!   (shoulder left/right × wrist up/down × elbow up/down). Derivation (ours, in this chain's
//!   notation, `F₁ = Rz(q₁) Tz(d₁) Rx(π/2)` and `M = F₁⁻¹ · base_T_frame6`): joints 2–4 turn about
//!   frame 1's z, so M's z row is that of `Tz(d₄) Ry(−q₅) Rz(q₆)` alone: `t_z(M) = d₄` gives q₁ (two
//!   roots), `R(M)₃₃ = cos q₅` gives q₅ (±), and `R(M)₃₁ = sin q₅ cos q₆`, `R(M)₃₂ = −sin q₅ sin q₆`
//!   give q₆; the remaining planar two-link arm gives q₃ (±) and q₂, and q₄ = q₂₃₄ − q₂ − q₃.
//!   Where sin q₅ = 0 (the wrist singularity) q₆ is free and taken from the seed.
//! - **Numeric** for every other chain (Panda, URDF, any DH table): damped least squares on the
//!   geometric Jacobian from several starts (the seed, the middle of the limits and fixed spreads
//!   about them), each step clamped to the joint limits, then Gauss–Newton to rounding.
//!
//! A pose no start reaches is reported with how far the best attempt stayed from it.

use super::{Chain, JointKind};
use crate::rotation::log_rotation;
use crate::transform::Transform;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Position error below which a pose counts as reached, metres.
pub const REACHED_M: f64 = 1e-10;
/// Rotation error below which a pose counts as reached, radians.
pub const REACHED_RAD: f64 = 1e-10;

/// The shape of a Universal Robots arm: the DH lengths its closed form needs (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrGeometry {
    /// d₁: the shoulder's height.
    pub d1: f64,
    /// a₂: the upper arm (negative in UR's tables).
    pub a2: f64,
    /// a₃: the forearm (negative in UR's tables).
    pub a3: f64,
    /// d₄: the wrist's offset from the arm's plane.
    pub d4: f64,
    /// d₅: wrist 1 to wrist 2.
    pub d5: f64,
}

/// Why a pose was not reached.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unreachable {
    /// The best attempt stayed this far from the pose.
    #[error(
        "out of reach: the nearest the arm comes within its joint limits is {:.1} mm and {:.2}° away",
        distance_m * 1e3,
        angle_rad.to_degrees()
    )]
    OutOfReach {
        /// Position distance, metres.
        distance_m: f64,
        /// Rotation distance, radians.
        angle_rad: f64,
    },
    /// The pose is not finite.
    #[error("the pose is not finite")]
    NonFinite,
    /// The pose's translation is beyond [`MAX_POSE_M`]: no arm reaches it, and its distance would
    /// not be a number.
    #[error("the pose is beyond 1000 km: no arm reaches it (check its units)")]
    Absurd,
}

/// The largest translation a pose asked of inverse kinematics may have, metres.
pub const MAX_POSE_M: f64 = 1e6;

fn checked_pose(t: &Transform) -> Result<(), Unreachable> {
    if !t.to_matrix().iter().all(|v| v.is_finite()) {
        return Err(Unreachable::NonFinite);
    }
    if t.translation.amax() > MAX_POSE_M {
        return Err(Unreachable::Absurd);
    }
    Ok(())
}

/// How hard the numeric solver tries.
#[derive(Debug, Clone, Copy)]
struct Effort {
    starts: usize,
    iterations: usize,
}

impl Effort {
    /// Every start, to the end: one pose asked for.
    const THOROUGH: Effort = Effort {
        starts: 12,
        iterations: 300,
    };
    /// The seed, the middle and two spreads: a planner drawing thousands of poses, most of which a
    /// good start reaches in a few steps.
    const QUICK: Effort = Effort {
        starts: 4,
        iterations: 60,
    };
}

/// Where a chain's inverse kinematics come from.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseKinematics {
    chain: Chain,
    closed_form: Option<UrGeometry>,
}

fn rz(q: f64) -> Transform {
    Transform::new(crate::rotation::rot(&Vector3::z(), q), Vector3::zeros())
}

fn rx(q: f64) -> Transform {
    Transform::new(crate::rotation::rot(&Vector3::x(), q), Vector3::zeros())
}

fn shift(x: f64, y: f64, z: f64) -> Transform {
    Transform::new(Matrix3::identity(), Vector3::new(x, y, z))
}

fn same(a: &Transform, b: &Transform) -> bool {
    (a.to_matrix() - b.to_matrix()).abs().max() < 1e-12
}

/// Wraps an angle into (−π, π].
fn wrap(q: f64) -> f64 {
    let w = (q + PI).rem_euclid(TAU) - PI;
    if w <= -PI { w + TAU } else { w }
}

impl UrGeometry {
    /// The geometry of `chain` when it is shaped like a UR arm (six revolute joints about z, no
    /// offsets, origins as the closed form assumes), else `None`.
    pub fn of(chain: &Chain) -> Option<UrGeometry> {
        let j = &chain.joints;
        if j.len() != 6
            || j.iter()
                .any(|j| j.kind != JointKind::Revolute || j.offset != 0.0 || (j.axis - Vector3::z()).norm() > 1e-15)
        {
            return None;
        }
        let g = UrGeometry {
            d1: j[1].origin.translation.z,
            a2: j[2].origin.translation.x,
            a3: j[3].origin.translation.x,
            d4: j[4].origin.translation.z,
            d5: j[5].origin.translation.z,
        };
        let expected = [
            Transform::identity(),
            shift(0.0, 0.0, g.d1) * rx(FRAC_PI_2),
            shift(g.a2, 0.0, 0.0),
            shift(g.a3, 0.0, 0.0),
            shift(0.0, 0.0, g.d4) * rx(FRAC_PI_2),
            shift(0.0, 0.0, g.d5) * rx(-FRAC_PI_2),
        ];
        let planar = g.a2.abs() > 1e-6 && g.a3.abs() > 1e-6;
        (planar && j.iter().zip(&expected).all(|(j, e)| same(&j.origin, e))).then_some(g)
    }

    /// Every solution (up to eight) that puts frame 6 (the last joint's frame, before the tip) at
    /// `base_t_frame6`, angles in (−π, π]; `q6_free` is q₆ where the wrist is singular.
    pub fn solutions(&self, base_t_frame6: &Transform, q6_free: f64) -> Vec<[f64; 6]> {
        let p = base_t_frame6.translation;
        let r = p.x.hypot(p.y);
        // t_z(M) = p · z₁ with z₁ = (sin q₁, −cos q₁, 0): r sin(q₁ − φ) = d₄.
        if r < self.d4.abs() || r == 0.0 {
            return vec![];
        }
        let phi = p.y.atan2(p.x);
        let s = (self.d4 / r).asin();
        let mut out = vec![];
        for q1 in [phi + s, phi + PI - s] {
            let f1 = rz(q1) * shift(0.0, 0.0, self.d1) * rx(FRAC_PI_2);
            let m = f1.inverse() * *base_t_frame6;
            let c5 = m.rotation[(2, 2)].clamp(-1.0, 1.0);
            for q5 in [c5.acos(), -c5.acos()] {
                let s5 = q5.sin();
                let q6 = if s5.abs() < 1e-12 {
                    q6_free
                } else {
                    (-m.rotation[(2, 1)] / s5).atan2(m.rotation[(2, 0)] / s5)
                };
                // M = Rz(q₂₃₄)-planar arm · Tz(d₄) · Rx(π/2) Rz(q₅) Tz(d₅) Rx(−π/2) Rz(q₆).
                let wrist = shift(0.0, 0.0, self.d4)
                    * rx(FRAC_PI_2)
                    * rz(q5)
                    * shift(0.0, 0.0, self.d5)
                    * rx(-FRAC_PI_2)
                    * rz(q6);
                let arm = m * wrist.inverse();
                let q234 = arm.rotation[(1, 0)].atan2(arm.rotation[(0, 0)]);
                let (x, y) = (arm.translation.x, arm.translation.y);
                let c3 = (x * x + y * y - self.a2 * self.a2 - self.a3 * self.a3) / (2.0 * self.a2 * self.a3);
                if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c3) {
                    continue;
                }
                for q3 in [c3.clamp(-1.0, 1.0).acos(), -c3.clamp(-1.0, 1.0).acos()] {
                    let q2 = y.atan2(x) - (self.a3 * q3.sin()).atan2(self.a2 + self.a3 * q3.cos());
                    let q4 = q234 - q2 - q3;
                    out.push([q1, q2, q3, q4, q5, q6].map(wrap));
                }
            }
        }
        out
    }
}

impl InverseKinematics {
    /// The inverse kinematics of `chain`: closed form when it is shaped like a UR arm, else numeric.
    pub fn new(chain: &Chain) -> InverseKinematics {
        InverseKinematics {
            closed_form: UrGeometry::of(chain),
            chain: chain.clone(),
        }
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Whether the closed form is used.
    pub fn is_closed_form(&self) -> bool {
        self.closed_form.is_some()
    }

    /// Every closed-form solution within the joint limits, each joint taken at the turn (q, q ± 2π)
    /// nearest the seed's value; empty for a numeric chain.
    pub fn all_solutions(&self, base_t_tip: &Transform, seed: &[f64]) -> Vec<Vec<f64>> {
        let Some(g) = self.closed_form else {
            return vec![];
        };
        let frame6 = *base_t_tip * self.chain.tip.inverse();
        let q6_free = seed.get(5).copied().unwrap_or(0.0);
        g.solutions(&frame6, q6_free)
            .into_iter()
            .filter_map(|q| self.nearest_turns(&q, seed))
            .collect()
    }

    /// Each revolute value moved by whole turns to lie nearest the seed within the limits, `None`
    /// when some joint has no turn within them.
    fn nearest_turns(&self, q: &[f64], seed: &[f64]) -> Option<Vec<f64>> {
        self.chain
            .joints
            .iter()
            .zip(q)
            .enumerate()
            .map(|(k, (j, &v))| {
                let s = seed.get(k).copied().unwrap_or(0.0);
                let candidates = if j.kind == JointKind::Revolute {
                    let base = v + TAU * ((s - v) / TAU).round();
                    vec![base, base - TAU, base + TAU]
                } else {
                    vec![v]
                };
                candidates
                    .into_iter()
                    .filter(|c| j.limits.is_none_or(|l| l.contain(*c)))
                    .min_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()))
            })
            .collect()
    }

    /// The joint values nearest `seed` (radians and metres, chain order) that put the tip at
    /// `base_t_tip` within the joint limits.
    pub fn solve(&self, base_t_tip: &Transform, seed: &[f64]) -> Result<Vec<f64>, Unreachable> {
        checked_pose(base_t_tip)?;
        if self.closed_form.is_some() {
            return self.closed(base_t_tip, seed).ok_or_else(|| self.miss(base_t_tip, seed));
        }
        self.numeric(base_t_tip, seed, Effort::THOROUGH)
    }

    /// The same, `None` for a pose out of reach, without working out how far (which takes a
    /// numeric search even for a closed-form arm): what a planner drawing many poses wants.
    pub fn reach(&self, base_t_tip: &Transform, seed: &[f64]) -> Option<Vec<f64>> {
        checked_pose(base_t_tip).ok()?;
        if self.closed_form.is_some() {
            return self.closed(base_t_tip, seed);
        }
        self.numeric(base_t_tip, seed, Effort::QUICK).ok()
    }

    fn closed(&self, base_t_tip: &Transform, seed: &[f64]) -> Option<Vec<f64>> {
        self.all_solutions(base_t_tip, seed)
            .into_iter()
            .filter(|q| self.reaches(q, base_t_tip))
            .min_by(|a, b| euclidean(a, seed).total_cmp(&euclidean(b, seed)))
    }

    fn error(&self, q: &[f64], target: &Transform) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let t = self.chain.base_t_tip(q).ok()?;
        Some((
            log_rotation(&(target.rotation * t.rotation.transpose())),
            target.translation - t.translation,
        ))
    }

    fn reaches(&self, q: &[f64], target: &Transform) -> bool {
        self.error(q, target)
            .is_some_and(|(r, t)| r.norm() < REACHED_RAD && t.norm() < REACHED_M)
    }

    /// The reason a pose was missed: how far the numeric solver's best attempt stayed.
    fn miss(&self, target: &Transform, seed: &[f64]) -> Unreachable {
        self.miss_from(&self.best_attempt(target, seed, Effort::THOROUGH).0, target)
    }

    fn numeric(&self, target: &Transform, seed: &[f64], effort: Effort) -> Result<Vec<f64>, Unreachable> {
        let (q, reached) = self.best_attempt(target, seed, effort);
        if reached {
            Ok(q)
        } else {
            Err(self.miss_from(&q, target))
        }
    }

    fn miss_from(&self, q: &[f64], target: &Transform) -> Unreachable {
        match self.error(q, target) {
            Some((r, t)) => Unreachable::OutOfReach {
                distance_m: t.norm(),
                angle_rad: r.norm(),
            },
            None => Unreachable::NonFinite,
        }
    }

    /// The starts: the seed, the middle of the limits, and spreads about each.
    fn starts(&self, seed: &[f64]) -> Vec<Vec<f64>> {
        let n = self.chain.joints.len();
        let mid: Vec<f64> = self
            .chain
            .joints
            .iter()
            .map(|j| j.limits.map_or(0.0, |l| 0.5 * (l.lower + l.upper)))
            .collect();
        let seed: Vec<f64> = (0..n).map(|k| seed.get(k).copied().unwrap_or(mid[k])).collect();
        let mut starts = vec![seed.clone(), mid.clone()];
        // A fixed low-discrepancy spread (golden-ratio steps), so results never depend on a clock.
        for s in 1..=10 {
            let centre = if s % 2 == 0 { &mid } else { &seed };
            let q = (0..n)
                .map(|k| {
                    let u = ((s * (k + 1)) as f64 * 0.618_033_988_749_895).fract() - 0.5;
                    let span = self.chain.joints[k]
                        .limits
                        .map_or(PI, |l| (l.upper - l.lower).min(TAU) * 0.5);
                    self.clamp(k, centre[k] + u * span)
                })
                .collect();
            starts.push(q);
        }
        starts
    }

    fn clamp(&self, k: usize, v: f64) -> f64 {
        match self.chain.joints[k].limits {
            Some(l) => v.clamp(l.lower, l.upper),
            None => v,
        }
    }

    /// The best of the starts, and whether it reached the pose; the first start that reaches it
    /// ends the search, so the answer is the one nearest the seed in the common case.
    fn best_attempt(&self, target: &Transform, seed: &[f64], effort: Effort) -> (Vec<f64>, bool) {
        let mut best: Option<(Vec<f64>, f64)> = None;
        for start in self.starts(seed).into_iter().take(effort.starts) {
            let q = self.descend(start, target, effort.iterations);
            if self.reaches(&q, target) {
                return (q, true);
            }
            let cost = self
                .error(&q, target)
                .map_or(f64::INFINITY, |(r, t)| r.norm() + t.norm());
            if best.as_ref().is_none_or(|(_, c)| cost < *c) {
                best = Some((q, cost));
            }
        }
        (best.map(|b| b.0).unwrap_or_default(), false)
    }

    /// Damped least squares from `q`, each step clamped to the limits: `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`,
    /// the 6 × 6 system whatever the number of joints.
    fn descend(&self, mut q: Vec<f64>, target: &Transform, iterations: usize) -> Vec<f64> {
        let n = q.len();
        let mut lambda = 1e-2;
        let Some((mut er, mut et)) = self.error(&q, target) else {
            return q;
        };
        let mut cost = er.norm_squared() + et.norm_squared();
        let mut columns = vec![Vector6::zeros(); n];
        let mut trial = q.clone();
        for _ in 0..iterations {
            if er.norm() < REACHED_RAD * 1e-2 && et.norm() < REACHED_M * 1e-2 {
                break;
            }
            if !self.jacobian(&q, &mut columns) {
                break;
            }
            let e = Vector6::new(er.x, er.y, er.z, et.x, et.y, et.z);
            let jjt = columns
                .iter()
                .fold(Matrix6::identity() * lambda * lambda, |a, c| a + c * c.transpose());
            let Some(step) = jjt.lu().solve(&e) else { break };
            for k in 0..n {
                trial[k] = self.clamp(k, q[k] + columns[k].dot(&step));
            }
            match self.error(&trial, target) {
                Some((r, t)) if r.norm_squared() + t.norm_squared() < cost => {
                    q.copy_from_slice(&trial);
                    (er, et) = (r, t);
                    cost = r.norm_squared() + t.norm_squared();
                    lambda = (lambda * 0.3).max(1e-9);
                }
                _ => {
                    lambda *= 4.0;
                    if lambda > 1e3 {
                        break;
                    }
                }
            }
        }
        q
    }

    /// The geometric Jacobian's columns (rotation, then translation) of the tip at `q`; false where
    /// it is not finite.
    fn jacobian(&self, q: &[f64], columns: &mut [Vector6<f64>]) -> bool {
        let chain = &self.chain;
        let mut t = Transform::identity();
        let mut axes = Vec::with_capacity(q.len());
        for (joint, &v) in chain.joints.iter().zip(q) {
            t = t * joint.origin;
            axes.push((t.rotation * joint.axis, t.translation));
            t = t * joint.motion(v);
        }
        let tip = (t * chain.tip).translation;
        for (k, joint) in chain.joints.iter().enumerate() {
            let (w, p) = axes[k];
            let (ang, lin) = match joint.kind {
                JointKind::Revolute => (w, w.cross(&(tip - p))),
                JointKind::Prismatic => (Vector3::zeros(), w),
            };
            columns[k] = Vector6::new(ang.x, ang.y, ang.z, lin.x, lin.y, lin.z);
        }
        columns.iter().all(|c| c.iter().all(|v| v.is_finite()))
    }
}

/// The Euclidean distance between two configurations: what picks the branch nearest a seed (the
/// largest step alone would let a branch flip through where every joint moves a little less), and
/// what a planner orders stations by.
pub fn euclidean(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::RobotModel;

    /// The largest joint step between two configurations.
    fn distance(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
    }

    /// Every solution reaches the pose, the configuration the pose came from is among them, and
    /// most poses of the workspace have all eight branches.
    #[test]
    fn every_ur_branch_reaches_the_pose() {
        for model in [RobotModel::Ur3e, RobotModel::Ur5e, RobotModel::Ur10e, RobotModel::Ur16e] {
            let chain = model.table().chain();
            let ik = InverseKinematics::new(&chain);
            assert!(ik.is_closed_form(), "{model}");
            let mut counts = [0usize; 9];
            for k in 0..300 {
                let u = |j: usize| ((k * 7 + j * 13 + 1) as f64 * 0.618_033_988_749_895).fract() * TAU - PI;
                let q: Vec<f64> = (0..6).map(u).collect();
                let pose = chain.base_t_tip(&q).unwrap();
                let all = ik.all_solutions(&pose, &q);
                counts[all.len()] += 1;
                for s in &all {
                    assert!(same_pose(&chain.base_t_tip(s).unwrap(), &pose, 1e-9), "{model}: {s:?}");
                }
                assert!(
                    all.iter().any(|s| distance(s, &q) < 1e-7),
                    "{model}: {q:?} not among {all:?}"
                );
                let nearest = ik.solve(&pose, &q).unwrap();
                assert!(distance(&nearest, &q) < 1e-7, "{model}: {nearest:?}");
            }
            assert!(counts[8] > 150, "{model}: {counts:?}");
            assert!(
                counts.iter().enumerate().all(|(n, c)| n % 2 == 0 || *c == 0),
                "{model}: {counts:?}"
            );
        }
    }

    fn same_pose(a: &Transform, b: &Transform, tol: f64) -> bool {
        (a.to_matrix() - b.to_matrix()).abs().max() < tol
    }

    #[test]
    fn the_panda_is_solved_numerically_within_its_limits() {
        let chain = RobotModel::Panda.table().chain();
        let ik = InverseKinematics::new(&chain);
        assert!(!ik.is_closed_form());
        let q = [0.3, -0.4, 0.2, -2.1, 0.1, 1.9, 0.7];
        let pose = chain.base_t_tip(&q).unwrap();
        let seed = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let s = ik.solve(&pose, &seed).unwrap();
        assert!(same_pose(&chain.base_t_tip(&s).unwrap(), &pose, 1e-9));
        assert!(chain.outside_limits(&s).is_empty());
    }

    /// Found by fuzzing: a finite pose 1e300 m away had an infinite distance out of reach.
    #[test]
    fn an_absurd_pose_is_refused_as_such() {
        let ik = InverseKinematics::new(&RobotModel::Ur5e.table().chain());
        let far = Transform::new(Matrix3::identity(), Vector3::new(1e300, 0.0, 0.0));
        assert_eq!(ik.solve(&far, &[0.0; 6]), Err(Unreachable::Absurd));
        assert_eq!(ik.reach(&far, &[0.0; 6]), None);
    }

    #[test]
    fn a_pose_out_of_reach_says_how_far() {
        for model in [RobotModel::Ur5e, RobotModel::Panda] {
            let chain = model.table().chain();
            let ik = InverseKinematics::new(&chain);
            let far = Transform::new(Matrix3::identity(), Vector3::new(3.0, 0.0, 0.5));
            match ik.solve(&far, &[0.0; 7]) {
                Err(Unreachable::OutOfReach { distance_m, .. }) => assert!(distance_m > 1.0, "{model}: {distance_m}"),
                other => panic!("{model}: {other:?}"),
            }
        }
    }
}
