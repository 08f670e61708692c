//! The methods: one file per solver, named after its paper, and [`Method`], the list users pick from.
//!
//! Each file implements [`crate::solver::Solver`] and uses only the shared modules below it
//! (`rotation`, `one_equation`, `linear`, `uniqueness`, `motion`, `refine`). The default, `ml`, starts
//! from two closed forms; which ones is wired here ([`Method::solver`]), so that no method file
//! depends on another.
//!
//! To add a method: a file here whose doc comment cites its paper and equations, a [`Method`] variant
//! with its name, and its arm in [`Method::solver`]. The tests reach it through [`Method::ALL`].

mod andreff;
mod daniilidis;
mod horaud_dornaika;
mod li;
mod maximum_likelihood;
mod park_martin;
mod shah;
mod shiu_ahmad;
mod tsai_lenz;

use crate::solver::Solver;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The methods, by the names users know them from (OpenCV's `calibrateHandEye` and
/// `calibrateRobotWorldHandEye` offer all but the first two).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// Maximum likelihood from the absolute poses, with noise, uncertainty and outliers: the default.
    Ml,
    /// Shiu & Ahmad 1989, the seed paper, generalised from 2 to n motions.
    ShiuAhmad,
    /// Tsai & Lenz 1989.
    Tsai,
    /// Park & Martin 1994.
    Park,
    /// Horaud & Dornaika 1995.
    Horaud,
    /// Andreff, Horaud & Espiau 2001.
    Andreff,
    /// Daniilidis 1999 (dual quaternions).
    Daniilidis,
    /// Shah 2013, A X = Z B.
    Shah,
    /// Li, Wang & Wu 2010, A X = Z B.
    Li,
}

/// A method name that does not exist.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown method '{name}'; valid methods: {}", Method::ALL.map(Method::name).join(", "))]
pub struct UnknownMethod {
    /// What was asked for.
    pub name: String,
}

/// `ml` starts from the better of these two: Park & Martin sees the motions, Shah the absolute poses.
static MAXIMUM_LIKELIHOOD: maximum_likelihood::MaximumLikelihood = maximum_likelihood::MaximumLikelihood {
    starts: [&park_martin::ParkMartin, &shah::Shah],
};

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
    pub(crate) fn solver(self) -> &'static dyn Solver {
        match self {
            Method::Ml => &MAXIMUM_LIKELIHOOD,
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
    type Err = UnknownMethod;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod { name: s.to_string() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_ones_list_the_valid() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
        }
        assert_eq!(
            "magic".parse::<Method>().unwrap_err().to_string(),
            "unknown method 'magic'; valid methods: ml, shiu-ahmad, tsai, park, horaud, andreff, daniilidis, shah, li"
        );
    }
}
