//! Calibration targets and their frame: OpenCV's object-point frame, x along the columns, y along the
//! rows, z = 0 on the board (and so z into the board, away from a camera that sees its face), so that
//! board poses agree with `cv2.solvePnP` on the same corners.

use nalgebra::Vector3;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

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
}

/// A target spec that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum TargetError {
    /// Not `KIND:…`, or a kind that does not exist.
    #[error("'{spec}' is not a target: use chessboard:COLSxROWS:SQUARE (inner corners, square in metres)")]
    Unknown {
        /// The spec as given.
        spec: String,
    },
    /// A chessboard spec with a bad field.
    #[error("'{spec}': {field}")]
    Field {
        /// The spec as given.
        spec: String,
        /// Which field, and so what it must be.
        field: Field,
    },
    /// ChArUco boards are named but not detected yet.
    #[error("'{spec}': ChArUco boards are not supported yet; use a chessboard")]
    Charuco {
        /// The spec as given.
        spec: String,
    },
}

/// The fields of a chessboard spec.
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
    #[error("SQUARE must be the square side in metres, above 0 and below 10")]
    Square,
}

impl FromStr for Target {
    type Err = TargetError;

    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        let field = |field| TargetError::Field {
            spec: spec.to_string(),
            field,
        };
        let parts: Vec<&str> = spec.split(':').collect();
        match parts.as_slice() {
            ["chessboard", size, square] => {
                let (cols, rows) = size.split_once('x').ok_or(field(Field::Size))?;
                let count = |s: &str| s.parse::<u32>().ok().filter(|n| (2..=200).contains(n));
                let (Some(cols), Some(rows)) = (count(cols), count(rows)) else {
                    return Err(field(Field::Counts));
                };
                let square = square
                    .parse::<f64>()
                    .ok()
                    .filter(|s| s.is_finite() && *s > 0.0 && *s < 10.0)
                    .ok_or(field(Field::Square))?;
                Ok(Target::Chessboard { cols, rows, square })
            }
            ["charuco", ..] => Err(TargetError::Charuco { spec: spec.to_string() }),
            _ => Err(TargetError::Unknown { spec: spec.to_string() }),
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Target::Chessboard { cols, rows, square } => write!(f, "chessboard:{cols}x{rows}:{square}"),
        }
    }
}

impl Target {
    /// How many corners the whole board has.
    pub fn corner_count(&self) -> usize {
        match self {
            Target::Chessboard { cols, rows, .. } => (cols * rows) as usize,
        }
    }

    /// Corners along x and y.
    pub fn grid(&self) -> (u32, u32) {
        match self {
            Target::Chessboard { cols, rows, .. } => (*cols, *rows),
        }
    }

    /// Corner `id` in the board frame, metres.
    pub fn object_point(&self, id: usize) -> Vector3<f64> {
        match self {
            Target::Chessboard { cols, square, .. } => {
                let (col, row) = (id % *cols as usize, id / *cols as usize);
                Vector3::new(col as f64 * square, row as f64 * square, 0.0)
            }
        }
    }

    /// Every corner in the board frame, in id order.
    pub fn object_points(&self) -> Vec<Vector3<f64>> {
        (0..self.corner_count()).map(|k| self.object_point(k)).collect()
    }

    /// The board's size along x and y, metres (outer corners, plus one square of border each side).
    pub fn extent(&self) -> (f64, f64) {
        match self {
            Target::Chessboard { cols, rows, square } => ((*cols + 1) as f64 * square, (*rows + 1) as f64 * square),
        }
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
        assert!(matches!(
            "charuco:5x7:0.04:0.03:DICT_4X4_50".parse::<Target>(),
            Err(TargetError::Charuco { .. })
        ));
    }
}
