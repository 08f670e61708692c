//! What every method implements, and the list of methods.
//!
//! All methods share one motion selection ([`crate::motion`]), one exclusion of small rotations, one
//! alignment of half-turn axes ([`crate::one_equation::align_half_turns`]) and one degeneracy test
//! (Theorem 4, [`crate::uniqueness`]); [`crate::calibration`] does all of that before a solver runs, so
//! a degenerate run is refused the same way whatever the method. A solver then only solves.
//!
//! Methods of the form A X = X B read `Problem::families` (the motions); methods of the form A X = Z B
//! read `Problem::robot_poses` and the stations' sensor poses, and return the second constant too.

use crate::error::HandEyeError;
use crate::maximum_likelihood::{NoiseSpec, Refinement};
use crate::one_equation::GeneralSolution;
use crate::station::{Setup, Station};
use crate::transform::Transform;
use crate::{andreff, daniilidis, horaud_dornaika, li, maximum_likelihood, park_martin, shah, shiu_ahmad, tsai_lenz};
use nalgebra::Matrix3;
use std::fmt;
use std::str::FromStr;

/// Everything a solver may use, prepared once for all methods.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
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
}

/// What a solver found.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// X.
    pub transform: Transform,
    /// The second constant, for methods that solve for it (A X = Z B); the others leave it to the
    /// caller, who averages `T6ᵢ X OBJᵢ`.
    pub target: Option<Transform>,
    /// What the method did that the user should know (e.g. how it avoided its own singularity).
    pub notes: Vec<String>,
    /// Noise, uncertainty and outliers, for the method that estimates them (`ml`).
    pub refinement: Option<Refinement>,
}

impl Solution {
    /// A solution with X only and nothing to note.
    pub fn from_transform(transform: Transform) -> Self {
        Self {
            transform,
            target: None,
            notes: vec![],
            refinement: None,
        }
    }
}

/// A hand-eye method.
pub trait Solver: Sync {
    /// Solves the prepared problem, or says why this method cannot.
    fn solve(&self, problem: &Problem) -> Result<Solution, String>;
}

/// The methods, by the names users know them from (OpenCV's `calibrateHandEye` and
/// `calibrateRobotWorldHandEye` offer all but the first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Maximum likelihood from the absolute poses, with noise, uncertainty and outliers
    /// ([`crate::maximum_likelihood`]): the default.
    Ml,
    /// Shiu & Ahmad 1989 ([`crate::shiu_ahmad`]).
    ShiuAhmad,
    /// Tsai & Lenz 1989 ([`crate::tsai_lenz`]).
    Tsai,
    /// Park & Martin 1994 ([`crate::park_martin`]).
    Park,
    /// Horaud & Dornaika 1995 ([`crate::horaud_dornaika`]).
    Horaud,
    /// Andreff, Horaud & Espiau 2001 ([`crate::andreff`]).
    Andreff,
    /// Daniilidis 1999 ([`crate::daniilidis`]).
    Daniilidis,
    /// Shah 2013, A X = Z B ([`crate::shah`]).
    Shah,
    /// Li, Wang & Wu 2010, A X = Z B ([`crate::li`]).
    Li,
}

impl Method {
    /// Every method, in the order they are listed to users.
    pub const ALL: [Method; 9] = [
        Method::Ml,
        Method::ShiuAhmad,
        Method::Tsai,
        Method::Park,
        Method::Horaud,
        Method::Andreff,
        Method::Daniilidis,
        Method::Shah,
        Method::Li,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Ml => "ml",
            Method::ShiuAhmad => "shiu-ahmad",
            Method::Tsai => "tsai",
            Method::Park => "park",
            Method::Horaud => "horaud",
            Method::Andreff => "andreff",
            Method::Daniilidis => "daniilidis",
            Method::Shah => "shah",
            Method::Li => "li",
        }
    }

    /// The method's implementation.
    pub fn solver(self) -> &'static dyn Solver {
        match self {
            Method::Ml => &maximum_likelihood::MaximumLikelihood,
            Method::ShiuAhmad => &shiu_ahmad::ShiuAhmad,
            Method::Tsai => &tsai_lenz::TsaiLenz,
            Method::Park => &park_martin::ParkMartin,
            Method::Horaud => &horaud_dornaika::HoraudDornaika,
            Method::Andreff => &andreff::Andreff,
            Method::Daniilidis => &daniilidis::Daniilidis,
            Method::Shah => &shah::Shah,
            Method::Li => &li::Li,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = HandEyeError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| HandEyeError::UnknownMethod {
                name: s.to_string(),
                valid: Method::ALL.map(Method::name).join(", "),
            })
    }
}
