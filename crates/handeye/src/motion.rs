//! Motions between stations (§1): A = T6ᵢ⁻¹ T6ⱼ (the wrist motion) and B = OBJᵢ OBJⱼ⁻¹ (the resulting
//! sensor motion), which satisfy A X = X B.
//!
//! Which pairs of stations become motions:
//! - The stations are first put in a canonical order (lexicographic on their pose values), and every
//!   motion goes from the earlier to the later station in that order. The answer therefore does not
//!   depend on the order of the rows, to the last bit, whenever the stations are distinct.
//! - Up to [`MAX_ALL_PAIRS`] motions, every pair of stations is used, as OpenCV does: n = 1,000
//!   stations give 499,500 motions.
//! - Beyond that, each station (in canonical order p) is paired with the stations `p + d (mod n)` for
//!   K distinct offsets d drawn from 1..=(n−1)/2 by a fixed-seed generator, K = ⌈budget / n⌉. Every
//!   unordered pair appears at most once, every station is in 2K motions, partners are spread over the
//!   whole run rather than neighbours in the order, and the work grows linearly with n.

use crate::station::{Setup, Station};
use crate::transform::Transform;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::cmp::Ordering;

/// Largest number of motions for which all pairs of stations are used.
pub const MAX_ALL_PAIRS: usize = 500_000;

/// One robot motion and the sensor motion it caused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Motion {
    /// 0-based index of the first station.
    pub from: usize,
    /// 0-based index of the second station.
    pub to: usize,
    /// A = T6_from⁻¹ · T6_to.
    pub a: Transform,
    /// B = OBJ_from · OBJ_to⁻¹.
    pub b: Transform,
}

impl Motion {
    /// The motion between two stations given as (T6, OBJ) pairs, §1.
    pub(crate) fn between(from: usize, to: usize, t6: [&Transform; 2], obj: [&Transform; 2]) -> Self {
        Self {
            from,
            to,
            a: t6[0].inverse() * *t6[1],
            b: *obj[0] * obj[1].inverse(),
        }
    }
}

fn pose_key(s: &Station) -> impl Iterator<Item = f64> + '_ {
    [&s.base_T_gripper, &s.sensor_T_target]
        .into_iter()
        .flat_map(|t| t.rotation.iter().chain(t.translation.iter()).copied())
}

/// Station indices in the canonical order described in the module notes.
pub(crate) fn canonical_order(stations: &[Station]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..stations.len()).collect();
    order.sort_by(|&i, &j| {
        pose_key(&stations[i])
            .zip(pose_key(&stations[j]))
            .map(|(a, b)| a.total_cmp(&b))
            .find(|o| *o != Ordering::Equal)
            .unwrap_or(Ordering::Equal)
    });
    order
}

/// The pairs of station indices (from, to) to turn into motions, at most about `budget` of them
/// (see the module notes).
pub(crate) fn select_pairs(stations: &[Station], budget: usize) -> Vec<(usize, usize)> {
    let order = canonical_order(stations);
    let n = order.len();
    let all = n * n.saturating_sub(1) / 2;
    let ordered = |p: usize, q: usize| (order[p.min(q)], order[p.max(q)]);
    if all <= budget.max(1) || n < 8 {
        let mut pairs = Vec::with_capacity(all);
        for p in 0..n {
            for q in p + 1..n {
                pairs.push(ordered(p, q));
            }
        }
        return pairs;
    }
    let max_offset = (n - 1) / 2;
    let k = budget.div_ceil(n).clamp(1, max_offset);
    let mut rng = ChaCha8Rng::seed_from_u64(0x5a17_a4ad);
    let mut offsets: Vec<usize> = rand::seq::index::sample(&mut rng, max_offset, k)
        .into_iter()
        .map(|d| d + 1)
        .collect();
    offsets.sort_unstable();
    let mut pairs = Vec::with_capacity(n * k);
    for p in 0..n {
        for &d in &offsets {
            pairs.push(ordered(p, (p + d) % n));
        }
    }
    pairs
}

/// The motions for the given pairs, with T6 taken per setup ([`Setup::robot_pose`]), formed one at a
/// time so that half a million of them need not be held at once.
pub(crate) fn motions<'a>(
    stations: &'a [Station],
    setup: Setup,
    pairs: &'a [(usize, usize)],
) -> impl Iterator<Item = Motion> + 'a {
    let t6: Vec<Transform> = stations.iter().map(|s| setup.robot_pose(s)).collect();
    let t6_inv: Vec<Transform> = t6.iter().map(Transform::inverse).collect();
    let obj_inv: Vec<Transform> = stations.iter().map(|s| s.sensor_T_target.inverse()).collect();
    pairs.iter().map(move |&(i, j)| Motion {
        from: i,
        to: j,
        a: t6_inv[i] * t6[j],
        b: stations[i].sensor_T_target * obj_inv[j],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::rot;
    use nalgebra::Vector3;
    use std::collections::HashSet;

    fn stations(n: usize) -> Vec<Station> {
        (0..n)
            .map(|i| {
                let t = Transform::new(
                    rot(&Vector3::new(1.0, 2.0, 3.0).normalize(), i as f64 * 0.01),
                    Vector3::zeros(),
                );
                Station {
                    base_T_gripper: t,
                    sensor_T_target: t.inverse(),
                }
            })
            .collect()
    }

    #[test]
    fn all_pairs_when_small() {
        let s = stations(10);
        let pairs = select_pairs(&s, MAX_ALL_PAIRS);
        assert_eq!(pairs.len(), 45);
        let set: HashSet<_> = pairs.iter().map(|&(i, j)| (i.min(j), i.max(j))).collect();
        assert_eq!(set.len(), 45);
    }

    #[test]
    fn sampled_pairs_are_distinct_cover_every_station_and_keep_to_budget() {
        let s = stations(1000);
        let pairs = select_pairs(&s, 20_000);
        assert!(pairs.len() >= 20_000 && pairs.len() < 21_000, "{}", pairs.len());
        let set: HashSet<_> = pairs.iter().map(|&(i, j)| (i.min(j), i.max(j))).collect();
        assert_eq!(set.len(), pairs.len());
        let mut degree = vec![0usize; 1000];
        for &(i, j) in &pairs {
            assert_ne!(i, j);
            degree[i] += 1;
            degree[j] += 1;
        }
        assert!(degree.iter().all(|&d| d == degree[0]));
    }

    #[test]
    fn pairs_follow_the_stations_not_the_rows() {
        let s = stations(50);
        let mut shuffled = s.clone();
        shuffled.reverse();
        shuffled.swap(3, 17);
        let as_poses = |st: &[Station], p: &[(usize, usize)]| -> Vec<(Station, Station)> {
            p.iter().map(|&(i, j)| (st[i], st[j])).collect()
        };
        for budget in [MAX_ALL_PAIRS, 300] {
            assert_eq!(
                as_poses(&s, &select_pairs(&s, budget)),
                as_poses(&shuffled, &select_pairs(&shuffled, budget))
            );
        }
    }

    #[test]
    fn motion_definition() {
        let s = stations(3);
        let m: Vec<Motion> = motions(&s, Setup::EyeInHand, &[(0, 2)]).collect();
        let expect = Motion::between(
            0,
            2,
            [&s[0].base_T_gripper, &s[2].base_T_gripper],
            [&s[0].sensor_T_target, &s[2].sensor_T_target],
        );
        assert_eq!(m[0], expect);
    }
}
