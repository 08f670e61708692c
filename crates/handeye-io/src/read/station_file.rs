//! Stations as read from a file, with their lines, and what every reader shares: how to read a
//! file's text, a field's number, how two files' rows pair up.

use crate::error::{InputError, Reason};
use handeye::{HandEyeError, Station};
use std::path::Path;

/// Stations read from a file, with the line each came from.
#[derive(Debug, Clone, PartialEq)]
pub struct StationFile {
    /// The file as the user named it.
    pub file: String,
    /// The stations, in file order.
    pub stations: Vec<Station>,
    /// The 1-based line of each station.
    pub lines: Vec<usize>,
    /// The last line of the file that holds data (for errors about the whole file).
    pub last_line: usize,
}

impl StationFile {
    pub(super) fn empty(file: &str, last_line: usize) -> Self {
        Self {
            file: file.to_string(),
            stations: vec![],
            lines: vec![],
            last_line,
        }
    }

    /// A calibration's refusal, located: a bad pose at its station's line, too few stations at the
    /// last line, anything else at the file.
    pub fn locate(&self, error: HandEyeError) -> InputError {
        match error {
            HandEyeError::NonFinite { station, side } | HandEyeError::InvalidRotation { station, side, .. } => {
                InputError {
                    file: self.file.clone(),
                    line: self.lines.get(station).copied(),
                    side: Some(side),
                    reason: Reason::Calibration(error),
                }
            }
            HandEyeError::TooFewStations { got, need } => {
                InputError::new(&self.file, Some(self.last_line), Reason::TooFewStations { got, need })
            }
            other => InputError::new(&self.file, None, Reason::Calibration(other)),
        }
    }
}

/// How the rows of separate robot and sensor files belong together.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Join {
    /// Row k of one with row k of the other.
    Row,
    /// Rows with the same value in this column, present in both files.
    Column(String),
}

/// The text of a file, or the error that says why not.
pub(super) fn read_text(path: &Path) -> Result<(String, String), InputError> {
    let file = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((file, text)),
        Err(e) => Err(InputError::new(file, None, Reason::CannotRead { error: e.to_string() })),
    }
}

/// A field's number: finite, or the reason it is not.
pub(super) fn finite(text: &str, column: &str) -> Result<f64, Reason> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(Reason::NotFinite {
            column: column.to_string(),
            text: text.to_string(),
        }),
        Err(_) => Err(Reason::NotANumber {
            column: column.to_string(),
            text: text.to_string(),
        }),
    }
}
