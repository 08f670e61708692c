//! A consensus search over stations, for any model that a minimal sample of stations proposes and
//! every station scores: RANSAC's sampling, a least-median hypothesis, a noise scale from the least
//! lower quantile (least quantile of squares) and MSAC scores at that scale. `ml` searches its
//! stations with it (see its module notes for why both scores are kept); a fit whose stations are
//! pictures can search them the same way, through the same [`Estimator`].

use crate::lm::median;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a consensus search needs of a problem.
pub trait Estimator {
    /// What a sample proposes.
    type Model: Clone;
    /// The stations in a minimal sample.
    const SAMPLE: usize;
    /// The model the stations `sample` determine, or `None` if they do not.
    fn propose(&self, sample: &[usize]) -> Option<Self::Model>;
    /// Station `i`'s cost under `model`: a squared residual in units of the noise, χ²-distributed
    /// for a good station.
    fn cost(&self, model: &Self::Model, i: usize) -> f64;
}

/// How the search runs, and the χ² figures of the cost's degrees of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Samples drawn.
    pub samples: usize,
    /// At most this many stations score each sample (every k-th in the order given).
    pub scored: usize,
    /// The random generator's seed: the same seed gives the same search.
    pub seed: u64,
    /// The cost beyond which a station is an outlier.
    pub threshold: f64,
    /// The quantile whose least value over the samples gives the noise scale, and χ² at it.
    pub scale_quantile: (f64, f64),
    /// The mean of the cost over good stations (the degrees of freedom).
    pub mean_cost: f64,
}

/// What the search found: the least-median model; the best model by MSAC, with the noise scale (a
/// factor on the cost) at which its inliers are judged; and whether the first scores as well as
/// the second by MSAC (within one station's share).
#[derive(Debug, Clone, PartialEq)]
pub struct Consensus<M> {
    /// The least-median model.
    pub median: M,
    /// The best model by MSAC, and the scale.
    pub msac: (M, f64),
    /// Whether the least-median model scores within one station of the best by MSAC.
    pub median_holds: bool,
}

/// Scales never go below this: a perfect fit divides by it, never by zero.
pub const SCALE_FLOOR: f64 = 1e-300;

/// The `q`-quantile of `v` (nearest rank).
pub fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1;
    *v.select_nth_unstable_by(k, f64::total_cmp).1
}

/// The consensus search over the stations of `order` (which also fixes the order samples are
/// drawn in, so that the answer does not depend on the order of the rows). `None` when no sample
/// proposes a model.
pub fn search<E: Estimator>(estimator: &E, order: &[usize], options: &SearchOptions) -> Option<Consensus<E::Model>> {
    let n = order.len();
    if n < E::SAMPLE {
        return None;
    }
    let step = n.div_ceil(options.scored).max(1);
    let scored: Vec<usize> = order.iter().step_by(step).copied().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut hypotheses: Vec<(E::Model, Vec<f64>)> = Vec::new();
    let mut least_median: Option<(f64, usize)> = None;
    for _ in 0..options.samples {
        let pick = rand::seq::index::sample(&mut rng, n, E::SAMPLE);
        let sample: Vec<usize> = (0..E::SAMPLE).map(|k| order[pick.index(k)]).collect();
        let Some(model) = estimator.propose(&sample) else {
            continue;
        };
        let all: Vec<(usize, f64)> = scored.iter().map(|&i| (i, estimator.cost(&model, i))).collect();
        let m = median(all.iter().map(|c| c.1).collect());
        if least_median.as_ref().is_none_or(|b| m < b.0) {
            least_median = Some((m, hypotheses.len()));
        }
        // The sample's own stations fit by construction; they would pull the low quantiles to 0
        // on short recordings, so for MSAC each hypothesis is judged by the others only.
        let costs: Vec<f64> = all.iter().filter(|c| !sample.contains(&c.0)).map(|c| c.1).collect();
        hypotheses.push((model, costs));
    }
    // The scale: from the hypothesis whose lower quantile is least, refined once over its inliers
    // (truncation at the threshold is ignored, a few per cent).
    let (q, chi2_at_q) = options.scale_quantile;
    let lqs = hypotheses
        .iter()
        .map(|h| quantile(h.1.clone(), q))
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let mut scale = (lqs.1 / chi2_at_q).max(SCALE_FLOOR);
    let inlier_costs: Vec<f64> = hypotheses[lqs.0]
        .1
        .iter()
        .filter(|&&c| c / scale <= options.threshold)
        .copied()
        .collect();
    if !inlier_costs.is_empty() {
        scale = (inlier_costs.iter().sum::<f64>() / (options.mean_cost * inlier_costs.len() as f64)).max(SCALE_FLOOR);
    }
    let msac = |costs: &[f64]| costs.iter().map(|&c| (c / scale).min(options.threshold)).sum::<f64>();
    let (best_score, best) = hypotheses
        .iter()
        .map(|h| (msac(&h.1), h))
        .min_by(|a, b| a.0.total_cmp(&b.0))?;
    let (_, k) = least_median?;
    let lm = &hypotheses[k];
    Some(Consensus {
        median: lm.0.clone(),
        msac: (best.0.clone(), scale),
        median_holds: msac(&lm.1) <= best_score + options.threshold,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line through the origin, y = a x, from one point; the cost is the squared residual in
    /// units of σ = 0.01, so that good points are χ²₁.
    struct Slope<'a>(&'a [(f64, f64)]);

    impl Estimator for Slope<'_> {
        type Model = f64;
        const SAMPLE: usize = 1;

        fn propose(&self, sample: &[usize]) -> Option<f64> {
            let (x, y) = self.0[sample[0]];
            (x.abs() > 1e-9).then(|| y / x)
        }

        fn cost(&self, a: &f64, i: usize) -> f64 {
            let (x, y) = self.0[i];
            ((y - a * x) / 0.01).powi(2)
        }
    }

    const CHI2_1: SearchOptions = SearchOptions {
        samples: 50,
        scored: 1000,
        seed: 3,
        threshold: 10.83,
        scale_quantile: (0.25, 0.1015),
        mean_cost: 1.0,
    };

    #[test]
    fn the_largest_consistent_set_wins_below_half_too() {
        // 12 points on y = 2x; 18 on y = -x + noise-free scatter of other slopes, pairwise
        // inconsistent: the 12 are the largest consistent set though a minority.
        let mut points: Vec<(f64, f64)> = (1..=12).map(|k| (k as f64, 2.0 * k as f64)).collect();
        points.extend((1..=18).map(|k| (k as f64, (3.0 + k as f64) * k as f64)));
        let order: Vec<usize> = (0..points.len()).collect();
        let found = search(&Slope(&points), &order, &CHI2_1).unwrap();
        assert_eq!(found.msac.0, 2.0);
        // The median has broken down (most points are bad), and says so.
        assert!(!found.median_holds || found.median == 2.0);
    }

    #[test]
    fn with_most_points_good_the_median_holds() {
        let mut points: Vec<(f64, f64)> = (1..=20).map(|k| (k as f64, 0.5 * k as f64)).collect();
        points.extend([(1.0, 9.0), (2.0, -4.0), (3.0, 30.0)]);
        let order: Vec<usize> = (0..points.len()).collect();
        let found = search(&Slope(&points), &order, &CHI2_1).unwrap();
        assert_eq!((found.median, found.msac.0), (0.5, 0.5));
        assert!(found.median_holds);
        // The scale of exact points is the floor, not zero.
        assert_eq!(found.msac.1, SCALE_FLOOR);
    }

    #[test]
    fn too_few_stations_or_no_proposal_give_nothing() {
        assert!(search(&Slope(&[]), &[], &CHI2_1).is_none());
        let vertical = [(0.0, 1.0), (0.0, 2.0)];
        assert!(search(&Slope(&vertical), &[0, 1], &CHI2_1).is_none());
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        assert_eq!(quantile(vec![4.0, 1.0, 3.0, 2.0], 0.25), 1.0);
        assert_eq!(quantile(vec![4.0, 1.0, 3.0, 2.0], 0.5), 2.0);
        assert_eq!(quantile(vec![], 0.5), 0.0);
    }
}
