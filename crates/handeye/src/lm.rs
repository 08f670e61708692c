//! Levenberg–Marquardt on a manifold: the one least-squares driver of the workspace, for the
//! pose-level fit (12 parameters, fixed-size normal equations accumulated station by station) and the
//! pixel-level ones of `handeye-vision` (PnP, intrinsics, the pixel-level hand-eye fit: dense
//! residuals in blocks, with a Huber loss).
//!
//! Why not a least-squares crate: states here are poses, moved multiplicatively after every step
//! (`R ← exp([δ]×) R`), so that each Jacobian is taken at δ = 0, where it is the plain one, with no
//! Euler angles or rotation-vector singularities; and the pose-level fit accumulates its 12 × 12
//! normal equations station by station, where the maintained crates want the whole residual vector
//! of 6n rows per iteration (100,000 stations would not be affordable).
//!
//! A problem gives its normal equations `JᵀWJ δ = −JᵀWr` and cost at a state ([`LeastSquares`]), the
//! cost alone at a candidate, and how a step moves the state. The driver damps, solves, accepts or
//! rejects, and says how it stopped ([`FitStatus`]) by the tests of [`LmOptions`].

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector, U1};

/// When Levenberg–Marquardt stops, and how it damps. The defaults, for the pose-level fit, stop at
/// rounding level: the fit converges in a few iterations on any data the closed forms start well.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Iterations (steps tried) at most.
    pub max_iterations: usize,
    /// The first damping λ, relative to the normal matrix's diagonal.
    pub initial_damping: f64,
    /// λ is never lowered below this after a good step.
    pub min_damping: f64,
    /// Past this λ no step that lowers the cost is looked for any more.
    pub max_damping: f64,
    /// Converged when the decrease the linearised model predicts is below this fraction of the cost:
    /// nothing is left to gain, and costs that differ by rounding only cannot be compared.
    pub predicted_decrease: f64,
    /// Converged when an accepted step lowers the cost by less than this fraction of it.
    pub cost_decrease: f64,
    /// Converged when an accepted step is shorter than this times the problem's
    /// [`step_scale`](LeastSquares::step_scale).
    pub step: f64,
    /// The least diagonal entry damping is taken relative to, so that a parameter the data do not
    /// touch is still damped.
    pub diagonal_floor: f64,
}

impl LmOptions {
    /// The pose-level fit's settings ([`Default`]).
    pub const POSES: LmOptions = LmOptions {
        max_iterations: 100,
        initial_damping: 1e-6,
        min_damping: 1e-12,
        max_damping: 1e12,
        predicted_decrease: 1e-12,
        cost_decrease: 1e-15,
        step: 1e-14,
        diagonal_floor: 1e-300,
    };

    /// The pixel-level fits' settings: their starts are rougher (a PnP from a homography, intrinsics
    /// from Zhang's closed form), so damping starts higher and may fall further; their parameters
    /// mix pixels, radians and metres, so each diagonal entry is floored where the pose-level one is
    /// not. Iterations are set per fit.
    pub const PIXELS: LmOptions = LmOptions {
        max_iterations: 100,
        initial_damping: 1e-4,
        min_damping: 1e-15,
        max_damping: 1e14,
        predicted_decrease: 1e-14,
        cost_decrease: 1e-15,
        step: 1e-15,
        diagonal_floor: 1e-12,
    };

    /// These settings with at most `max_iterations` steps.
    pub const fn with_max_iterations(self, max_iterations: usize) -> LmOptions {
        LmOptions { max_iterations, ..self }
    }
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions::POSES
    }
}

/// How a fit ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FitStatus {
    /// A stopping test of [`LmOptions`] was met.
    Converged,
    /// [`LmOptions::max_iterations`] ran out first.
    IterationLimit,
    /// No step lowered the cost even at [`LmOptions::max_damping`].
    StepLimit,
    /// The cost could not be evaluated at the start (a point behind the camera): nothing was fitted.
    Failed,
}

impl FitStatus {
    /// `converged`, `iteration-limit`, `step-limit` or `failed`, as reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            FitStatus::Converged => "converged",
            FitStatus::IterationLimit => "iteration-limit",
            FitStatus::StepLimit => "step-limit",
            FitStatus::Failed => "failed",
        }
    }
}

/// The normal equations of a problem at one state, and what the problem keeps from them.
#[derive(Debug, Clone)]
pub struct Linearization<D: Dim, E>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// JᵀWJ.
    pub normal: OMatrix<f64, D, D>,
    /// JᵀWr.
    pub gradient: OVector<f64, D>,
    /// The cost Σ ρ(rᵢ) at the state.
    pub cost: f64,
    /// Whatever else the problem computed there (the residuals, for a pixel fit).
    pub extra: E,
}

/// A least-squares problem over a state that is moved, not added to.
pub trait LeastSquares {
    /// The state.
    type State: Clone;
    /// The number of parameters: `Const<N>` for fixed-size normal equations, [`Dyn`] for dense ones.
    type Dim: Dim;
    /// What [`Linearization::extra`] holds.
    type Extra;
    /// The normal equations at `state`, or `None` where they are not defined.
    fn linearize(&self, state: &Self::State) -> Option<Linearization<Self::Dim, Self::Extra>>
    where
        DefaultAllocator: Allocator<Self::Dim, Self::Dim> + Allocator<Self::Dim>;
    /// The cost alone at `state`, or `None` where it is not defined.
    fn cost(&self, state: &Self::State) -> Option<f64>;
    /// The state moved by `step`.
    fn retract(&self, state: &Self::State, step: &OVector<f64, Self::Dim>) -> Self::State
    where
        DefaultAllocator: Allocator<Self::Dim>;
    /// What a step's length is compared with ([`LmOptions::step`]): 1, or the size of the state's
    /// translations where a step of rounding size grows with them.
    fn step_scale(&self, _state: &Self::State) -> f64 {
        1.0
    }
}

/// The result of [`minimize`].
#[derive(Debug, Clone)]
pub struct Fit<S, D: Dim, E>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// The state at the end (the start when the fit [`Failed`](FitStatus::Failed)).
    pub state: S,
    /// The normal equations, cost and extra at the end; `None` when the fit failed.
    pub end: Option<Linearization<D, E>>,
    /// Steps tried.
    pub iterations: usize,
    /// Why it stopped.
    pub status: FitStatus,
}

impl<S, D: Dim, E> Fit<S, D, E>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// The cost at the end; infinite when the fit failed.
    pub fn cost(&self) -> f64 {
        self.end.as_ref().map_or(f64::INFINITY, |l| l.cost)
    }
}

/// Minimises the problem's cost from `start`, as `options` say.
pub fn minimize<P: LeastSquares>(problem: &P, start: P::State, options: &LmOptions) -> Fit<P::State, P::Dim, P::Extra>
where
    DefaultAllocator: Allocator<P::Dim, P::Dim> + Allocator<P::Dim> + Allocator<U1, P::Dim>,
{
    let Some(mut at) = problem.linearize(&start) else {
        return Fit {
            state: start,
            end: None,
            iterations: 0,
            status: FitStatus::Failed,
        };
    };
    let mut state = start;
    let mut lambda = options.initial_damping;
    let mut iterations = 0;
    let mut status = FitStatus::IterationLimit;
    while iterations < options.max_iterations {
        iterations += 1;
        let mut damped = at.normal.clone();
        for i in 0..damped.nrows() {
            damped[(i, i)] += lambda * at.normal[(i, i)].max(options.diagonal_floor);
        }
        let Some(cholesky) = damped.cholesky() else {
            lambda *= 10.0;
            if lambda > options.max_damping {
                status = FitStatus::StepLimit;
                break;
            }
            continue;
        };
        let step = -cholesky.solve(&at.gradient);
        // The decrease of the cost the linearised model predicts for this step; once it is below
        // rounding level of the cost there is nothing left to gain, and comparing costs that differ
        // only by rounding would reject good steps forever.
        let predicted = -(2.0 * at.gradient.dot(&step) + (step.transpose() * &at.normal * &step)[0]);
        if predicted <= options.predicted_decrease * at.cost.max(1e-300) {
            status = FitStatus::Converged;
            break;
        }
        let candidate = problem.retract(&state, &step);
        match problem.cost(&candidate).filter(|c| *c <= at.cost) {
            Some(c1) => {
                let small = step.norm() < options.step * problem.step_scale(&state);
                let converged = small || at.cost - c1 <= options.cost_decrease * at.cost;
                state = candidate;
                if let Some(next) = problem.linearize(&state) {
                    at = next;
                }
                lambda = (lambda / 10.0).max(options.min_damping);
                if converged {
                    status = FitStatus::Converged;
                    break;
                }
            }
            None => {
                lambda *= 10.0;
                if lambda > options.max_damping {
                    status = FitStatus::StepLimit;
                    break;
                }
            }
        }
    }
    Fit {
        state,
        end: Some(at),
        iterations,
        status,
    }
}

/// How residual blocks are weighted in a [`Dense`] problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Loss {
    /// Least squares.
    Squared,
    /// Huber: quadratic up to `k` (in residual units), linear beyond.
    Huber(f64),
}

impl Loss {
    /// ρ(s) for a block of squared norm s, scaled so that ρ(s) = s where the loss is quadratic.
    pub fn cost(self, s: f64) -> f64 {
        match self {
            Loss::Squared => s,
            Loss::Huber(k) => {
                let r = s.sqrt();
                if r <= k { s } else { 2.0 * k * r - k * k }
            }
        }
    }

    /// The weight of a block of squared norm s in the normal equations: 1 inside, k / r beyond.
    pub fn weight(self, s: f64) -> f64 {
        match self {
            Loss::Squared => 1.0,
            Loss::Huber(k) => {
                let r = s.sqrt();
                if r <= k { 1.0 } else { k / r }
            }
        }
    }
}

/// A problem given as a dense residual vector, in blocks of [`Dense::BLOCK`] rows (one image point
/// each, for the pixel fits), and its Jacobian with respect to a local perturbation.
pub trait Dense {
    /// The state.
    type State: Clone;
    /// Rows per residual block: the loss weighs each block by its norm.
    const BLOCK: usize;
    /// Residuals and, when `jacobian`, their Jacobian at `state` (an empty matrix otherwise), or
    /// `None` where they are not defined.
    fn evaluate(&self, state: &Self::State, jacobian: bool) -> Option<(DVector<f64>, DMatrix<f64>)>;
    /// The state moved by `delta`.
    fn retract(&self, state: &Self::State, delta: &DVector<f64>) -> Self::State;
}

/// A [`Dense`] problem under a [`Loss`], as the driver sees it: iteratively reweighted normal
/// equations, with the unweighted residuals kept at each linearisation.
#[derive(Debug, Clone, Copy)]
pub struct Robust<'a, P> {
    /// The problem.
    pub problem: &'a P,
    /// How its blocks are weighted.
    pub loss: Loss,
}

impl<P: Dense> Robust<'_, P> {
    fn cost_and_weights(&self, r: &DVector<f64>) -> (f64, Vec<f64>) {
        let mut cost = 0.0;
        let weights = r
            .as_slice()
            .chunks(P::BLOCK)
            .map(|b| {
                let s = b.iter().map(|v| v * v).sum::<f64>();
                cost += self.loss.cost(s);
                self.loss.weight(s)
            })
            .collect();
        (cost, weights)
    }
}

impl<P: Dense> LeastSquares for Robust<'_, P> {
    type State = P::State;
    type Dim = Dyn;
    type Extra = DVector<f64>;

    fn linearize(&self, state: &P::State) -> Option<Linearization<Dyn, DVector<f64>>> {
        let (r, j) = self.problem.evaluate(state, true)?;
        let (cost, weights) = self.cost_and_weights(&r);
        let mut wj = j;
        let mut wr = r.clone();
        for (b, w) in weights.iter().enumerate() {
            let s = w.sqrt();
            for row in P::BLOCK * b..(P::BLOCK * (b + 1)).min(r.len()) {
                wj.row_mut(row).scale_mut(s);
                wr[row] *= s;
            }
        }
        Some(Linearization {
            normal: wj.transpose() * &wj,
            gradient: wj.transpose() * wr,
            cost,
            extra: r,
        })
    }

    fn cost(&self, state: &P::State) -> Option<f64> {
        let (r, _) = self.problem.evaluate(state, false)?;
        Some(self.cost_and_weights(&r).0)
    }

    fn retract(&self, state: &P::State, step: &DVector<f64>) -> P::State {
        self.problem.retract(state, step)
    }
}

/// The median of `v` (the upper one of an even count), 0 for none: the robust scale of residuals.
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Fitting a line y = a x + b in blocks of (residual, 0).
    struct Line(Vec<(f64, f64)>);

    impl Dense for Line {
        type State = (f64, f64);
        const BLOCK: usize = 2;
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

    fn fit(points: &[(f64, f64)], loss: Loss, iterations: usize) -> Fit<(f64, f64), Dyn, DVector<f64>> {
        let line = Line(points.to_vec());
        minimize(
            &Robust { problem: &line, loss },
            (0.0, 0.0),
            &LmOptions::PIXELS.with_max_iterations(iterations),
        )
    }

    /// Converges to the least-squares line, and a Huber loss keeps one wild point from pulling it.
    #[test]
    fn fits_a_line_and_resists_an_outlier() {
        let mut pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 2.0 * i as f64 + 1.0)).collect();
        let f = fit(&pts, Loss::Squared, 50);
        assert_eq!(f.status, FitStatus::Converged);
        assert_relative_eq!(f.state.0, 2.0, epsilon = 1e-9);
        assert_relative_eq!(f.state.1, 1.0, epsilon = 1e-9);
        pts[4].1 += 100.0;
        let plain = fit(&pts, Loss::Squared, 50);
        let huber = fit(&pts, Loss::Huber(1.0), 200);
        assert!((huber.state.0 - 2.0).abs() < 0.05 * (plain.state.0 - 2.0).abs().max(0.01) + 0.02);
        assert!((huber.state.1 - 1.0).abs() < (plain.state.1 - 1.0).abs());
        // The least-squares line of the spoiled points, worked by hand: x̄ = 4.5, Σ(x − x̄)² = 82.5,
        // and the outlier adds 100 · (4 − 4.5) / 82.5 to the slope. (The fit stops when what is left
        // to gain is 1e-14 of its cost, which the outlier makes large: 1e-6, not rounding.)
        assert_relative_eq!(plain.state.0, 2.0 - 50.0 / 82.5, epsilon = 1e-6);
        assert_relative_eq!(plain.state.1, 1.0 + 10.0 - 4.5 * (-50.0 / 82.5), epsilon = 1e-6);
    }

    /// A problem whose cost cannot be evaluated at the start is reported as such, not fitted.
    #[test]
    fn an_undefined_start_fails() {
        struct Nowhere;
        impl Dense for Nowhere {
            type State = f64;
            const BLOCK: usize = 1;
            fn evaluate(&self, _: &f64, _: bool) -> Option<(DVector<f64>, DMatrix<f64>)> {
                None
            }
            fn retract(&self, s: &f64, d: &DVector<f64>) -> f64 {
                s + d[0]
            }
        }
        let f = minimize(
            &Robust {
                problem: &Nowhere,
                loss: Loss::Squared,
            },
            3.0,
            &LmOptions::PIXELS,
        );
        assert_eq!((f.status, f.iterations, f.state), (FitStatus::Failed, 0, 3.0));
        assert!(f.cost().is_infinite());
    }

    /// One iteration allowed and not enough: the limit is named.
    #[test]
    fn the_iteration_limit_is_named() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 2.0 * i as f64 + 1.0)).collect();
        let f = fit(&pts, Loss::Huber(0.1), 1);
        assert_eq!((f.status, f.iterations), (FitStatus::IterationLimit, 1));
    }

    #[test]
    fn median_is_the_upper_middle() {
        assert_eq!(median(vec![]), 0.0);
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 3.0);
    }
}
