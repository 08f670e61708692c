//! Calibration targets and their frame: OpenCV's object-point frame, x along the columns, y along the
//! rows, z = 0 on the board (and so z into the board, away from a camera that sees its face), so that
//! board poses agree with `cv2.solvePnP` on the same corners.

use calib_targets::aruco::builtins::{BUILTIN_DICTIONARY_NAMES, builtin_dictionary};
use nalgebra::Vector3;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The smallest square (or marker) side, metres: a microscope's calibration targets have squares of
/// some micrometres; below that a side is an exponent slip (1e-9 drew a sheet of nothing).
const MIN_SIDE_M: f64 = 1e-6;

/// A calibration board.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Target {
    /// A chessboard of `cols` × `rows` inner corners, squares of `square` metres. Corner `k` is at
    /// column `k % cols`, row `k / cols`: `(col · square, row · square, 0)`, as in
    /// `cv2.findChessboardCorners` with pattern size `(cols, rows)`.
    Chessboard {
        /// Inner corners along x.
        cols: u32,
        /// Inner corners along y.
        rows: u32,
        /// Square side, metres.
        square: f64,
    },
    /// A ChArUco board of `cols` × `rows` squares in OpenCV's layout (since 4.6): the top-left square
    /// black, a marker of side `marker` in every white square, numbered row by row from the top left.
    /// Corner id `i` is the inner corner at `((i % (cols − 1) + 1) · square, (i / (cols − 1) + 1) ·
    /// square, 0)`, origin at the board's outer top-left corner: `cv2.aruco.CharucoBoard((cols, rows),
    /// square, marker, dictionary).getChessboardCorners()[i]`. Any part of the board will do.
    Charuco {
        /// Squares along x.
        cols: u32,
        /// Squares along y.
        rows: u32,
        /// Square side, metres.
        square: f64,
        /// Marker side, metres.
        marker: f64,
        /// The marker dictionary, as OpenCV spells it (`DICT_4X4_50`, `DICT_APRILTAG_36h11`, …).
        dictionary: &'static str,
    },
}

/// A target spec that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum TargetError {
    /// Not `KIND:…`, or a kind that does not exist.
    #[error(
        "'{spec}' is not a target: use chessboard:COLSxROWS:SQUARE (inner corners, square in metres) or \
         charuco:COLSxROWS:SQUARE:MARKER:DICT (squares, sides in metres, DICT as OpenCV spells it)"
    )]
    Unknown {
        /// The spec as given.
        spec: String,
    },
    /// A spec with a bad field.
    #[error("'{spec}': {field}")]
    Field {
        /// The spec as given.
        spec: String,
        /// Which field, and so what it must be.
        field: Field,
    },
    /// A dictionary the detector does not know.
    #[error("'{spec}': no dictionary '{name}'; the known ones are {}", BUILTIN_DICTIONARY_NAMES.join(", "))]
    Dictionary {
        /// The spec as given.
        spec: String,
        /// The name given.
        name: String,
    },
    /// A dictionary with fewer markers than the board's white squares.
    #[error("'{spec}': the board has {needed} markers and {name} only {available}")]
    TooFewMarkers {
        /// The spec as given.
        spec: String,
        /// The dictionary.
        name: &'static str,
        /// Markers on the board.
        needed: usize,
        /// Markers in the dictionary.
        available: usize,
    },
}

/// The fields of a target spec.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Error)]
#[non_exhaustive]
pub enum Field {
    /// `COLSxROWS`.
    #[error("the size must be COLSxROWS, e.g. 9x6")]
    Size,
    /// The two counts.
    #[error("COLS and ROWS must be whole numbers of inner corners from 2 to 200")]
    Counts,
    /// The square side.
    #[error("SQUARE must be the square side in metres, from 1e-6 (a micrometre) to below 10")]
    Square,
    /// The two counts of a ChArUco board.
    #[error("COLS and ROWS must be whole numbers of squares from 3 to 200")]
    Squares,
    /// The marker side.
    #[error("MARKER must be the marker side in metres, from 1e-6 (a micrometre) to below SQUARE")]
    Marker,
    /// The field count of a ChArUco spec.
    #[error("a ChArUco board is charuco:COLSxROWS:SQUARE:MARKER:DICT, e.g. charuco:7x5:0.04:0.03:DICT_4X4_50")]
    CharucoFields,
}

impl FromStr for Target {
    type Err = TargetError;

    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        let field = |field| TargetError::Field {
            spec: spec.to_string(),
            field,
        };
        let parts: Vec<&str> = spec.split(':').collect();
        let size = |size: &str, range: std::ops::RangeInclusive<u32>, bad: Field| {
            let (cols, rows) = size.split_once('x').ok_or(field(Field::Size))?;
            let count = |s: &str| s.parse::<u32>().ok().filter(|n| range.contains(n));
            match (count(cols), count(rows)) {
                (Some(cols), Some(rows)) => Ok((cols, rows)),
                _ => Err(field(bad)),
            }
        };
        let length = |s: &str, below: f64, bad: Field| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= MIN_SIDE_M && *v < below)
                .ok_or(field(bad))
        };
        match parts.as_slice() {
            ["chessboard", dims, square] => {
                let (cols, rows) = size(dims, 2..=200, Field::Counts)?;
                let square = length(square, 10.0, Field::Square)?;
                Ok(Target::Chessboard { cols, rows, square })
            }
            ["charuco", dims, square, marker, dictionary] => {
                let (cols, rows) = size(dims, 3..=200, Field::Squares)?;
                let square = length(square, 10.0, Field::Square)?;
                let marker = length(marker, square, Field::Marker)?;
                let dictionary = BUILTIN_DICTIONARY_NAMES
                    .iter()
                    .find(|n| **n == *dictionary)
                    .ok_or_else(|| TargetError::Dictionary {
                        spec: spec.to_string(),
                        name: dictionary.to_string(),
                    })?;
                let needed = (cols * rows / 2) as usize;
                let available = builtin_dictionary(dictionary).map_or(0, |d| d.codes().len());
                if available < needed {
                    return Err(TargetError::TooFewMarkers {
                        spec: spec.to_string(),
                        name: dictionary,
                        needed,
                        available,
                    });
                }
                Ok(Target::Charuco {
                    cols,
                    rows,
                    square,
                    marker,
                    dictionary,
                })
            }
            ["charuco", ..] => Err(field(Field::CharucoFields)),
            _ => Err(TargetError::Unknown { spec: spec.to_string() }),
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Target::Chessboard { cols, rows, square } => write!(f, "chessboard:{cols}x{rows}:{square}"),
            Target::Charuco {
                cols,
                rows,
                square,
                marker,
                dictionary,
            } => write!(f, "charuco:{cols}x{rows}:{square}:{marker}:{dictionary}"),
        }
    }
}

impl Target {
    /// The side of its squares, metres.
    pub fn square(&self) -> f64 {
        match *self {
            Target::Chessboard { square, .. } | Target::Charuco { square, .. } => square,
        }
    }

    /// How many corners the whole board has.
    pub fn corner_count(&self) -> usize {
        let (c, r) = self.grid();
        (c * r) as usize
    }

    /// Inner corners along x and y.
    pub fn grid(&self) -> (u32, u32) {
        match self {
            Target::Chessboard { cols, rows, .. } => (*cols, *rows),
            Target::Charuco { cols, rows, .. } => (cols - 1, rows - 1),
        }
    }

    /// Corner `id` in the board frame, metres.
    pub fn object_point(&self, id: usize) -> Vector3<f64> {
        let (c, _) = self.grid();
        let (col, row) = ((id % c as usize) as f64, (id / c as usize) as f64);
        match self {
            Target::Chessboard { square, .. } => Vector3::new(col * square, row * square, 0.0),
            Target::Charuco { square, .. } => Vector3::new((col + 1.0) * square, (row + 1.0) * square, 0.0),
        }
    }

    /// Every corner in the board frame, in id order.
    pub fn object_points(&self) -> Vec<Vector3<f64>> {
        (0..self.corner_count()).map(|k| self.object_point(k)).collect()
    }

    /// The board's size along x and y, metres: a chessboard's outer corners plus one square of border
    /// each side, a ChArUco board's squares.
    pub fn extent(&self) -> (f64, f64) {
        match self {
            Target::Chessboard { cols, rows, square } => ((*cols + 1) as f64 * square, (*rows + 1) as f64 * square),
            Target::Charuco { cols, rows, square, .. } => (*cols as f64 * square, *rows as f64 * square),
        }
    }

    /// Whether the board looks the same turned half round, so that no picture can tell corner 0 from
    /// the last: a chessboard with COLS + ROWS even (its first and last squares both black). ChArUco
    /// markers always tell.
    pub fn half_turn_symmetric(&self) -> bool {
        match self {
            Target::Chessboard { cols, rows, .. } => (cols + rows) % 2 == 0,
            Target::Charuco { .. } => false,
        }
    }

    /// The middle of the board's corners, board frame, metres.
    pub fn centre(&self) -> Vector3<f64> {
        let points = self.object_points();
        points.iter().sum::<Vector3<f64>>() / points.len().max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_print() {
        let t: Target = "chessboard:9x6:0.025".parse().unwrap();
        assert_eq!(
            t,
            Target::Chessboard {
                cols: 9,
                rows: 6,
                square: 0.025
            }
        );
        assert_eq!(t.to_string(), "chessboard:9x6:0.025");
        assert_eq!(t.corner_count(), 54);
        // OpenCV's object points: x along the 9 columns, then the next row.
        assert_eq!(t.object_point(0), Vector3::zeros());
        assert_eq!(t.object_point(1), Vector3::new(0.025, 0.0, 0.0));
        assert_eq!(t.object_point(9), Vector3::new(0.0, 0.025, 0.0));
        assert_eq!(t.object_point(53), Vector3::new(8.0 * 0.025, 5.0 * 0.025, 0.0));
        for bad in [
            "chessboard:9x6",
            "chessboard:9*6:0.025",
            "chessboard:1x6:0.025",
            "chessboard:9x6:-1",
            "chessboard:9x6:nan",
            "board:9x6:0.025",
            "",
        ] {
            assert!(bad.parse::<Target>().is_err(), "{bad}");
        }
        assert!(!t.half_turn_symmetric());
        assert!("chessboard:8x6:0.025".parse::<Target>().unwrap().half_turn_symmetric());
        let c: Target = "charuco:7x5:0.04:0.03:DICT_4X4_50".parse().unwrap();
        assert!(!c.half_turn_symmetric());
        assert_eq!(c.to_string(), "charuco:7x5:0.04:0.03:DICT_4X4_50");
        assert_eq!(c.corner_count(), 24);
        // cv2.aruco.CharucoBoard((7, 5), 0.04, 0.03, …).getChessboardCorners(): the first inner corner
        // one square in from the top-left, six a row.
        assert_eq!(c.object_point(0), Vector3::new(0.04, 0.04, 0.0));
        assert_eq!(c.object_point(1), Vector3::new(0.08, 0.04, 0.0));
        assert_eq!(c.object_point(6), Vector3::new(0.04, 0.08, 0.0));
        assert_eq!(c.object_point(23), Vector3::new(0.24, 0.16, 0.0));
        assert!("charuco:7x5:0.04:0.03:DICT_APRILTAG_36h11".parse::<Target>().is_ok());
        for (bad, what) in [
            ("charuco:7x5:0.04:0.05:DICT_4X4_50", "MARKER"),
            ("charuco:7x5:0.04:0.03", "charuco:COLSxROWS"),
            ("charuco:2x5:0.04:0.03:DICT_4X4_50", "squares"),
            ("charuco:7x5:0.04:0.03:DICT_4X4_51", "no dictionary"),
            ("charuco:7x5:0.04:0.03:4x4_50", "no dictionary"),
            ("charuco:11x11:0.04:0.03:DICT_4X4_50", "60 markers"),
        ] {
            let e = bad.parse::<Target>().unwrap_err().to_string();
            assert!(e.contains(what), "{bad}: {e}");
        }
    }
}
