//! Levenberg–Marquardt on a manifold, for the pixel-level fits (PnP, intrinsics, hand-eye).
//!
//! Why not the `levenberg-marquardt` crate: it moves additive parameter vectors, and here poses are
//! updated multiplicatively (`R ← exp([δ]×) R`) after every step, so that each Jacobian is taken at
//! δ = 0, where it is the plain one, with no Euler angles or rotation-vector singularities. The
//! problem supplies residuals in blocks of two (one image point each), their Jacobian and a retraction;
//! this loop damps, solves the normal equations, accepts or rejects, and reports how it stopped.
//! A Huber loss on each block's norm (in units of the noise σ) makes a fit robust to a few bad points.

use nalgebra::{DMatrix, DVector};

/// How residual blocks are weighted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Loss {
    /// Least squares.
    Squared,
    /// Huber: quadratic up to `k` (in residual units), linear beyond.
    Huber(f64),
}

impl Loss {
    /// ρ(s) for a block of squared norm s, scaled so that ρ(s) = s where the loss is quadratic.
    fn cost(self, s: f64) -> f64 {
        match self {
            Loss::Squared => s,
            Loss::Huber(k) => {
                let r = s.sqrt();
                if r <= k { s } else { 2.0 * k * r - k * k }
            }
        }
    }

    /// The weight of a block in the normal equations, ρ′(s) · 2 / 2: 1 inside, k / r beyond.
    pub(crate) fn weight(self, s: f64) -> f64 {
        match self {
            Loss::Squared => 1.0,
            Loss::Huber(k) => {
                let r = s.sqrt();
                if r <= k { 1.0 } else { k / r }
            }
        }
    }
}

/// How a fit ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    /// The predicted decrease fell to rounding level, or the step or decrease became negligible.
    Converged,
    /// The iteration limit came first.
    IterationLimit,
    /// No step lowered the cost even at the largest damping.
    StepLimit,
    /// The residuals could not be evaluated at the start.
    Failed,
}

/// The result of a fit.
#[derive(Debug, Clone)]
pub(crate) struct Fit<S> {
    /// The state at the end.
    pub(crate) state: S,
    /// Σ ρ(|rᵢ|²) at the end.
    pub(crate) cost: f64,
    /// JᵀWJ at the end (for the covariance).
    pub(crate) normal: DMatrix<f64>,
    /// Residuals at the end, unweighted.
    pub(crate) residuals: DVector<f64>,
    /// Steps tried.
    pub(crate) iterations: usize,
    /// Why it stopped.
    pub(crate) stop: Stop,
}

/// A least-squares problem over a state `S`: residuals (in blocks of two) and their Jacobian with
/// respect to a local perturbation, and how a perturbation moves the state.
pub(crate) trait Problem {
    /// The state.
    type State: Clone;
    /// Residuals and Jacobian at `state`, or `None` where they are not defined (a point behind the
    /// camera).
    fn evaluate(&self, state: &Self::State, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)>;
    /// The state moved by `delta`.
    fn retract(&self, state: &Self::State, delta: &DVector<f64>) -> Self::State;
}

fn robust(loss: Loss, r: &DVector<f64>) -> (f64, Vec<f64>) {
    let mut cost = 0.0;
    let weights = r
        .as_slice()
        .chunks(2)
        .map(|b| {
            let s = b.iter().map(|v| v * v).sum::<f64>();
            cost += loss.cost(s);
            loss.weight(s)
        })
        .collect();
    (cost, weights)
}

fn normal_equations(r: &DVector<f64>, j: &DMatrix<f64>, weights: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let mut wj = j.clone();
    let mut wr = r.clone();
    for (b, w) in weights.iter().enumerate() {
        let s = w.sqrt();
        for row in 2 * b..(2 * b + 2).min(r.len()) {
            wj.row_mut(row).scale_mut(s);
            wr[row] *= s;
        }
    }
    (wj.transpose() * &wj, wj.transpose() * wr)
}

/// Minimizes Σ ρ(|rᵢ|²) from `start`, at most `max_iterations` steps.
pub(crate) fn minimize<P: Problem>(problem: &P, start: P::State, loss: Loss, max_iterations: usize) -> Fit<P::State> {
    let Some((mut r, mut j)) = problem.evaluate(&start, true) else {
        return Fit {
            state: start,
            cost: f64::INFINITY,
            normal: DMatrix::zeros(0, 0),
            residuals: DVector::zeros(0),
            iterations: 0,
            stop: Stop::Failed,
        };
    };
    let mut state = start;
    let (mut cost, mut weights) = robust(loss, &r);
    let (mut h, mut g) = normal_equations(&r, &j, &weights);
    let mut lambda = 1e-4;
    let mut iterations = 0;
    let mut stop = Stop::IterationLimit;
    while iterations < max_iterations {
        iterations += 1;
        let mut damped = h.clone();
        for i in 0..damped.nrows() {
            damped[(i, i)] += lambda * h[(i, i)].max(1e-12);
        }
        let Some(step) = damped.cholesky().map(|c| -c.solve(&g)) else {
            lambda *= 10.0;
            if lambda > 1e14 {
                stop = Stop::StepLimit;
                break;
            }
            continue;
        };
        // The decrease the linearized model predicts: once at rounding level, nothing is left.
        let predicted = -(2.0 * g.dot(&step) + (step.transpose() * &h * &step)[0]);
        if predicted <= 1e-14 * cost.max(1e-300) {
            stop = Stop::Converged;
            break;
        }
        let candidate = problem.retract(&state, &step);
        let accepted = problem.evaluate(&candidate, false).and_then(|(r1, _)| {
            let (c1, _) = robust(loss, &r1);
            (c1 <= cost).then_some(c1)
        });
        match accepted {
            Some(c1) => {
                let negligible = cost - c1 <= 1e-15 * cost || step.norm() < 1e-15;
                state = candidate;
                if let Some((r1, j1)) = problem.evaluate(&state, true) {
                    (r, j) = (r1, j1);
                }
                (cost, weights) = robust(loss, &r);
                (h, g) = normal_equations(&r, &j, &weights);
                lambda = (lambda / 10.0).max(1e-15);
                if negligible {
                    stop = Stop::Converged;
                    break;
                }
            }
            None => {
                lambda *= 10.0;
                if lambda > 1e14 {
                    stop = Stop::StepLimit;
                    break;
                }
            }
        }
    }
    Fit {
        state,
        cost,
        normal: h,
        residuals: r,
        iterations,
        stop,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Fitting a line y = a x + b in blocks of (residual, 0): converges to the least-squares line, and
    /// a Huber loss keeps one wild point from pulling it.
    struct Line(Vec<(f64, f64)>);

    impl Problem for Line {
        type State = (f64, f64);
        fn evaluate(&self, s: &(f64, f64), _: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
            let n = self.0.len();
            let mut r = DVector::zeros(2 * n);
            let mut j = DMatrix::zeros(2 * n, 2);
            for (i, (x, y)) in self.0.iter().enumerate() {
                r[2 * i] = s.0 * x + s.1 - y;
                j[(2 * i, 0)] = *x;
                j[(2 * i, 1)] = 1.0;
            }
            Some((r, j))
        }
        fn retract(&self, s: &(f64, f64), d: &DVector<f64>) -> (f64, f64) {
            (s.0 + d[0], s.1 + d[1])
        }
    }

    #[test]
    fn fits_a_line_and_resists_an_outlier() {
        let mut pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 2.0 * i as f64 + 1.0)).collect();
        let f = minimize(&Line(pts.clone()), (0.0, 0.0), Loss::Squared, 50);
        assert_eq!(f.stop, Stop::Converged);
        assert_relative_eq!(f.state.0, 2.0, epsilon = 1e-9);
        assert_relative_eq!(f.state.1, 1.0, epsilon = 1e-9);
        pts[4].1 += 100.0;
        let plain = minimize(&Line(pts.clone()), (0.0, 0.0), Loss::Squared, 50);
        let huber = minimize(&Line(pts), (0.0, 0.0), Loss::Huber(1.0), 200);
        assert!((huber.state.0 - 2.0).abs() < 0.05 * (plain.state.0 - 2.0).abs().max(0.01) + 0.02);
        assert!((huber.state.1 - 1.0).abs() < (plain.state.1 - 1.0).abs());
    }
}
