//! What every method implements: a [`Solver`] gets a prepared [`Problem`] and returns a [`Solution`] or
//! a [`SolverError`]. The list of methods is [`crate::methods`].
//!
//! All methods share one motion selection ([`crate::motion`]), one exclusion of small rotations, one
//! alignment of half-turn axes ([`crate::one_equation::align_half_turns`]) and one degeneracy test
//! (Theorem 4, [`crate::uniqueness`]); [`crate::calibration`] does all of that before a solver runs, so
//! a degenerate run is refused the same way whatever the method. A solver then only solves.
//!
//! Methods of the form A X = X B read `Problem::families` (the motions); methods of the form A X = Z B
//! read `Problem::robot_poses` and the stations' sensor poses, and return the second constant too.

use crate::freedom::Gauge;
use crate::lm::LmOptions;
use crate::one_equation::GeneralSolution;
use crate::refine::{Held, NoiseSpec, Refinement};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::Matrix3;
use std::fmt;
use thiserror::Error;

/// Everything a solver may use, prepared once for all methods.
#[derive(Debug, Clone)]
pub(crate) struct Problem<'a> {
    /// The stations as given.
    pub stations: &'a [Station],
    /// The setup.
    pub setup: Setup,
    /// T6 of each station for this setup ([`Setup::robot_pose`]), so that `T6ᵢ X OBJᵢ` is constant.
    pub robot_poses: Vec<Transform>,
    /// The motions used, as §3 families, half-turn axes aligned.
    pub families: Vec<GeneralSolution>,
    /// A rough R_X from the motion axes alone (Procrustes on k_A ≈ R_X k_B).
    pub reference_rotation: Option<Matrix3<f64>>,
    /// The noise levels the user gave.
    pub noise: NoiseSpec,
    /// When iterative refinement stops.
    pub lm: LmOptions,
    /// Directions the motions leave free, held at a value (empty when they determine X).
    pub held: Held,
    /// What the motions leave free, when they leave something.
    pub gauge: Option<Gauge>,
}

/// What a method did of its own accord that the user should know.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MethodNote {
    /// Tsai's tan(θ/2) parametrisation fails at θ = 180°: X rotates by `mounting_angle` (radians), so
    /// the rotation was solved in a sensor frame pre-rotated by the motion-axis estimate.
    TsaiPreRotated {
        /// The rotation angle of that estimate, radians.
        mounting_angle: f64,
    },
}

/// What a solver found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Solution {
    /// X.
    pub transform: Transform,
    /// The second constant, for methods that solve for it (A X = Z B); the others leave it to the
    /// caller, who averages `T6ᵢ X OBJᵢ`.
    pub target: Option<Transform>,
    /// What the method did that the user should know.
    pub notes: Vec<MethodNote>,
    /// Noise, uncertainty and outliers, for the method that estimates them (`ml`).
    pub refinement: Option<Refinement>,
}

impl Solution {
    /// A solution with X only and nothing to note.
    pub(crate) fn from_transform(transform: Transform) -> Self {
        Self {
            transform,
            target: None,
            notes: vec![],
            refinement: None,
        }
    }

    /// A solution with X and the second constant, for methods of the form A X = Z B.
    pub(crate) fn with_target(transform: Transform, target: Transform) -> Self {
        Self {
            target: Some(target),
            ..Self::from_transform(transform)
        }
    }
}

/// The linear systems methods solve, for naming the one that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LinearSystem {
    /// Shiu & Ahmad's eq. 4.5 stacked over all motions.
    StackedRotation,
    /// Tsai's rotation step (modified Rodrigues vectors).
    TsaiRotation,
    /// Eq. 4.7–4.8, or the A X = Z B translations.
    Translation,
    /// Andreff's Kronecker system.
    Andreff,
    /// Li's Kronecker system.
    Li,
}

impl fmt::Display for LinearSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LinearSystem::StackedRotation => "the stacked system of eq. 4.5",
            LinearSystem::TsaiRotation => "Tsai's rotation system",
            LinearSystem::Translation => "the translation system",
            LinearSystem::Andreff => "Andreff's linear system",
            LinearSystem::Li => "Li's linear system",
        })
    }
}

/// Why a method could not solve data that the shared checks accepted.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A linear system has no unique solution.
    #[error("{system} is singular")]
    Singular {
        /// Which one.
        system: LinearSystem,
    },
    /// A linear system's solution is too far from a rotation to be projected onto one.
    #[error("{system} gives no rotation")]
    NoRotation {
        /// Which one.
        system: LinearSystem,
    },
    /// Park & Martin: the log-rotation vectors lie on a line.
    #[error("the log-rotation vectors do not span a plane")]
    LogRotationsOnALine,
    /// Horaud & Dornaika: the smallest eigenvalue is not single.
    #[error("the quaternion system does not single out a rotation")]
    QuaternionNotUnique,
    /// Daniilidis: more than two singular values vanish.
    #[error("the dual-quaternion system has more than a two-dimensional null space")]
    DualQuaternionNullSpace,
    /// Daniilidis: no combination of the two null vectors is a unit dual quaternion.
    #[error("the dual-quaternion constraints have no solution")]
    DualQuaternionConstraints,
    /// Shah: the SVD did not return its factors.
    #[error("SVD failed")]
    Svd,
    /// `ml`: neither closed form gave a starting point.
    #[error("no closed form to start from")]
    NoStart,
    /// The motions leave part of X free, which only `ml` holds at what the user knows.
    #[error("the motions leave part of X free: only ml holds it at a known value")]
    HeldDirections,
    /// `ml`: fewer than three stations agree with each other.
    #[error("fewer than 3 stations agree with each other")]
    NoConsensus,
    /// The answer contains NaN or infinity.
    #[error("non-finite result")]
    NonFinite,
    /// The answer places X or the target beyond any pose read (ten times the largest translation
    /// taken): an ill-conditioned system's answer, not a set-up.
    #[error("its answer lies beyond 10,000 km (an ill-conditioned system)")]
    AbsurdTranslation,
}

/// A hand-eye method.
pub(crate) trait Solver: Sync {
    /// Solves the prepared problem, or says why this method cannot.
    fn solve(&self, problem: &Problem) -> Result<Solution, SolverError>;
}
