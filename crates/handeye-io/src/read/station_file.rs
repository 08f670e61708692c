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
    /// Joint values outside their limits, when the robot columns are joints.
    pub joint_warnings: Vec<JointLimitWarning>,
}

impl StationFile {
    /// A calibration's refusal, located: a bad pose at its station's line, too few stations at the
    /// last line, anything else at the file.
    pub fn locate(&self, error: HandEyeError) -> InputError {
        match error {
            HandEyeError::NonFinite { station, side }
            | HandEyeError::AbsurdTranslation { station, side, .. }
            | HandEyeError::InvalidRotation { station, side, .. } => InputError {
                file: self.file.clone(),
                line: self.lines.get(station).copied(),
                side: Some(side),
                station: None,
                reason: Reason::Calibration(Box::new(error)),
            },
            HandEyeError::TooFewStations { got, need } => {
                InputError::new(&self.file, Some(self.last_line), Reason::TooFewStations { got, need })
            }
            other => InputError::new(&self.file, None, Reason::Calibration(Box::new(other))),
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

/// The largest station file read, bytes: a million stations as CSV take about 200 MB, and beyond
/// this a file is a mistake (or `/dev/zero`-like) rather than a recording.
pub(crate) const MAX_INPUT_BYTES: u64 = 512 * 1024 * 1024;

/// What an input file is meant to be: what its errors call it, and the most of it that is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum InputKind {
    /// Robot and sensor poses, joint angles, or picture rows.
    Stations,
    /// A camera's intrinsics (OpenCV, ROS or ViSP): a few hundred bytes.
    Camera,
    /// A URDF or a DH table.
    Kinematics,
    /// A picture (PNG, JPEG, …).
    Picture,
    /// A calibration `handeye solve --format json` wrote.
    Calibration,
}

impl InputKind {
    /// What a user would call it, with its article.
    pub fn noun(self) -> &'static str {
        match self {
            InputKind::Stations => "a station file",
            InputKind::Camera => "a camera file",
            InputKind::Kinematics => "a URDF or DH table",
            InputKind::Picture => "a picture",
            InputKind::Calibration => "a calibration file",
        }
    }

    /// The most bytes read: what no real file of the kind comes near. A camera file of 1 MiB is
    /// a thousand times the largest written; the largest URDFs published (with every link's
    /// inertia and collision meshes inline) are a few MiB.
    pub fn max_bytes(self) -> u64 {
        match self {
            InputKind::Stations | InputKind::Picture | InputKind::Calibration => MAX_INPUT_BYTES,
            InputKind::Camera => 1 << 20,
            InputKind::Kinematics => 32 << 20,
        }
    }
}

/// The bytes of a file, or the error that says why not: only regular files (not devices, FIFOs or
/// folders, which may never end, and which are refused before they are opened) of at most
/// `kind`'s [`InputKind::max_bytes`].
pub fn read_input_bytes(path: &Path, kind: InputKind) -> Result<Vec<u8>, InputError> {
    let file = path.display().to_string();
    let cannot = |error: String| InputError::new(&file, None, Reason::CannotRead { error });
    let meta = std::fs::metadata(path).map_err(|e| cannot(e.to_string()))?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(cannot(format!("{what}; name {}", kind.noun())));
    }
    let max = kind.max_bytes();
    let too_big = || {
        let size = if max >= 1 << 20 {
            format!("{} MiB", max >> 20)
        } else {
            format!("{} KiB", max >> 10)
        };
        cannot(format!("larger than {size}, the most {} may be", kind.noun()))
    };
    if meta.len() > max {
        return Err(too_big());
    }
    // Read through a limit as well: the file may grow after its size was read.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| std::io::Read::read_to_end(&mut std::io::Read::take(f, max + 1), &mut bytes))
        .map_err(|e| cannot(e.to_string()))?;
    if bytes.len() as u64 > max {
        return Err(too_big());
    }
    Ok(bytes)
}

/// The text of a file, or the error that says why not: [`read_input_bytes`], in UTF-8, a byte
/// order mark dropped.
pub(super) fn read_text(path: &Path) -> Result<(String, String), InputError> {
    read_text_of(path, InputKind::Stations)
}

fn read_text_of(path: &Path, kind: InputKind) -> Result<(String, String), InputError> {
    let file = path.display().to_string();
    let bytes = read_input_bytes(path, kind)?;
    let mut text = String::from_utf8(bytes).map_err(|e| {
        let line = e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        InputError::new(
            &file,
            Some(line),
            Reason::CannotRead {
                error: "not UTF-8 text".into(),
            },
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok((file, text))
}

/// The text of an input file of `kind`: only a regular file of at most its
/// [`InputKind::max_bytes`], in UTF-8, without its byte order mark.
pub fn read_input_text(path: &Path, kind: InputKind) -> Result<String, InputError> {
    read_text_of(path, kind).map(|(_, text)| text)
}

/// The 1-based line of a byte offset of a text, in logarithmic time: line numbers of many stations
/// in a long file cost no more than reading it.
pub(crate) struct LineIndex {
    /// The offset of each line's first byte.
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        // A lone `\r` ends a line too (old Mac files; the CSV reader takes it so), a `\r\n` once.
        starts.extend(
            bytes
                .iter()
                .enumerate()
                .filter(|&(i, &b)| b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n')))
                .map(|(i, _)| i + 1),
        );
        Self { starts }
    }

    /// The line holding byte `offset` (a `\r\n` ends a line as `\n` does).
    pub(crate) fn line(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset)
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

/// What a reader needs of the columns it reads and how a row's numbers become what it returns:
/// the pose layouts give stations, joint layouts joint values and a sensor pose.
pub(crate) trait Columns {
    /// What one row becomes.
    type Row;
    /// The robot side's columns, given those the file has (a CSV header, or a station's keys).
    fn robot_names(&self, available: &[String]) -> Result<Vec<String>, Reason>;
    /// The sensor side's columns.
    fn sensor_names(&self) -> Vec<String>;
    /// A row from the values of the robot's then the sensor's columns, in that order.
    fn row(&self, values: &[f64]) -> Result<Self::Row, crate::error::PoseError>;
}

/// The user's names of some columns: each `(ours, theirs)` reads our column `ours` from the file's
/// column (or key) `theirs`, so that an export's own header (`x,y,z,rx,ry,rz`) reads without editing.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ColumnNames(pub Vec<(String, String)>);

impl ColumnNames {
    fn theirs<'a>(&'a self, ours: &'a str) -> &'a str {
        self.0.iter().find(|(o, _)| o == ours).map_or(ours, |(_, t)| t.as_str())
    }

    fn ours<'a>(&'a self, theirs: &'a str) -> &'a str {
        self.0
            .iter()
            .find(|(_, t)| t == theirs)
            .map_or(theirs, |(o, _)| o.as_str())
    }

    /// Whether no column is renamed.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// `inner`'s columns, each read under the name the user gave it.
pub(crate) struct Renamed<'a, C> {
    pub(crate) inner: &'a C,
    pub(crate) names: &'a ColumnNames,
}

impl<C: Columns> Columns for Renamed<'_, C> {
    type Row = C::Row;
    fn robot_names(&self, available: &[String]) -> Result<Vec<String>, Reason> {
        let ours: Vec<String> = available.iter().map(|a| self.names.ours(a).to_string()).collect();
        Ok(self
            .inner
            .robot_names(&ours)?
            .iter()
            .map(|n| self.names.theirs(n).to_string())
            .collect())
    }
    fn sensor_names(&self) -> Vec<String> {
        self.inner
            .sensor_names()
            .iter()
            .map(|n| self.names.theirs(n).to_string())
            .collect()
    }
    fn row(&self, values: &[f64]) -> Result<Self::Row, crate::error::PoseError> {
        self.inner.row(values)
    }
}

impl Columns for crate::layout::Layout {
    type Row = Station;
    fn robot_names(&self, _: &[String]) -> Result<Vec<String>, Reason> {
        Ok(self.robot_columns())
    }
    fn sensor_names(&self) -> Vec<String> {
        self.sensor_columns()
    }
    fn row(&self, values: &[f64]) -> Result<Station, crate::error::PoseError> {
        self.station(values)
    }
}

/// Rows read from a file, with the line each came from.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Rows<T> {
    pub(crate) file: String,
    pub(crate) rows: Vec<T>,
    pub(crate) lines: Vec<usize>,
    pub(crate) last_line: usize,
}

impl<T> Rows<T> {
    pub(super) fn empty(file: &str, last_line: usize) -> Self {
        Self {
            file: file.to_string(),
            rows: vec![],
            lines: vec![],
            last_line,
        }
    }

    pub(super) fn push(&mut self, row: T, line: usize) {
        self.rows.push(row);
        self.lines.push(line);
    }
}

impl From<Rows<Station>> for StationFile {
    fn from(r: Rows<Station>) -> Self {
        StationFile {
            file: r.file,
            stations: r.rows,
            lines: r.lines,
            last_line: r.last_line,
            joint_warnings: vec![],
        }
    }
}

/// A joint value outside its joint's limits.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitWarning {
    /// The file.
    pub file: String,
    /// The station's line.
    pub line: usize,
    /// The 0-based station.
    pub station: usize,
    /// The joint.
    pub joint: String,
    /// How it moves (for the unit).
    pub kind: handeye::kinematics::JointKind,
    /// Its value, radians or metres.
    pub value: f64,
    /// Its limits, radians or metres.
    pub limits: handeye::kinematics::JointLimits,
    /// Show angles in degrees.
    pub degrees: bool,
}

impl std::fmt::Display for JointLimitWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let show = |v: f64| match self.kind {
            handeye::kinematics::JointKind::Revolute if self.degrees => format!("{:.3}°", v.to_degrees()),
            handeye::kinematics::JointKind::Revolute => format!("{v:.4} rad"),
            _ => format!("{:.4} m", v),
        };
        write!(
            f,
            "{}:{}: station {}: joint {} at {} is outside its limits {} … {}",
            self.file,
            self.line,
            self.station + 1,
            self.joint,
            show(self.value),
            show(self.limits.lower),
            show(self.limits.upper)
        )
    }
}
