//! The unit words users write for lengths and angles, parsed once for every front end.

use std::fmt;
use std::str::FromStr;

/// The unit of the translations in a file (and of prismatic joints and a tool).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LengthUnit {
    /// `m`.
    #[default]
    Metres,
    /// `mm`.
    Millimetres,
}

/// The unit of rotation vectors, Euler angles and revolute joints in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AngleUnit {
    /// `rad`.
    #[default]
    Radians,
    /// `deg`.
    Degrees,
}

impl LengthUnit {
    /// Every unit, in the order help lists them.
    pub const ALL: [LengthUnit; 2] = [LengthUnit::Metres, LengthUnit::Millimetres];

    /// `m` or `mm`.
    pub fn name(self) -> &'static str {
        match self {
            LengthUnit::Metres => "m",
            LengthUnit::Millimetres => "mm",
        }
    }

    /// Whether values are in millimetres, as the readers take it.
    pub fn is_millimetres(self) -> bool {
        self == LengthUnit::Millimetres
    }

    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::Metres => 1.0,
            LengthUnit::Millimetres => 1e-3,
        }
    }
}

impl AngleUnit {
    /// Every unit, in the order help lists them.
    pub const ALL: [AngleUnit; 2] = [AngleUnit::Radians, AngleUnit::Degrees];

    /// `rad` or `deg`.
    pub fn name(self) -> &'static str {
        match self {
            AngleUnit::Radians => "rad",
            AngleUnit::Degrees => "deg",
        }
    }

    /// Whether values are in degrees, as the readers take it.
    pub fn is_degrees(self) -> bool {
        self == AngleUnit::Degrees
    }
}

/// A unit word that is none of the known ones.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{given}' is not a unit of {what}: {}", .known.join(" or "))]
pub struct UnknownUnit {
    /// What was written.
    pub given: String,
    /// `length` or `angle`.
    pub what: &'static str,
    /// The words that are known.
    pub known: Vec<&'static str>,
}

impl FromStr for LengthUnit {
    type Err = UnknownUnit;
    fn from_str(s: &str) -> Result<Self, UnknownUnit> {
        LengthUnit::ALL
            .into_iter()
            .find(|u| u.name() == s)
            .ok_or_else(|| UnknownUnit {
                given: s.to_string(),
                what: "length",
                known: LengthUnit::ALL.iter().map(|u| u.name()).collect(),
            })
    }
}

impl FromStr for AngleUnit {
    type Err = UnknownUnit;
    fn from_str(s: &str) -> Result<Self, UnknownUnit> {
        AngleUnit::ALL
            .into_iter()
            .find(|u| u.name() == s)
            .ok_or_else(|| UnknownUnit {
                given: s.to_string(),
                what: "angle",
                known: AngleUnit::ALL.iter().map(|u| u.name()).collect(),
            })
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for AngleUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_parse_and_print_back() {
        for u in LengthUnit::ALL {
            assert_eq!(u.name().parse::<LengthUnit>(), Ok(u));
        }
        for u in AngleUnit::ALL {
            assert_eq!(u.name().parse::<AngleUnit>(), Ok(u));
        }
        assert_eq!(LengthUnit::Millimetres.metres(), 1e-3);
    }

    #[test]
    fn an_unknown_word_names_the_known_ones() {
        let e = "cm".parse::<LengthUnit>().unwrap_err();
        assert_eq!(e.to_string(), "'cm' is not a unit of length: m or mm");
        let e = "Deg".parse::<AngleUnit>().unwrap_err();
        assert_eq!(e.to_string(), "'Deg' is not a unit of angle: rad or deg");
    }
}
