//! What can be wrong with an input, as data: the file, the line, the side of the station and the
//! reason. [`InputError`]'s `Display` is the `FILE:LINE: what is wrong` users read.

use handeye::{HandEyeError, PoseSide, QuaternionNormError, RotationDefect};
use std::fmt;

/// Which end of a kinematic chain a link is named for. The front ends spell the option that names
/// it (`--tip-link`, `tip_link=`); this crate names the role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LinkRole {
    /// The link the poses are in.
    Base,
    /// The link the poses are of.
    Tip,
}

/// What a user sets to fix an input error, named by what it is; each front end spells its option.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Fix {
    /// Name the link at this end of the chain.
    NameLink(LinkRole),
    /// Declare the angles in degrees.
    AnglesInDegrees,
    /// Give a known height or offset along the axis every motion turns about.
    KnownAlongAxis,
    /// Give a known position (no motion turns).
    KnownPosition,
}

impl Fix {
    /// What to give when a calibration is refused: a known value where the motions leave part of X
    /// free.
    pub fn for_calibration(e: &HandEyeError) -> Option<Fix> {
        match e {
            HandEyeError::Undetermined(handeye::Undetermined::FreeAlongAxis { .. }) => Some(Fix::KnownAlongAxis),
            HandEyeError::Undetermined(handeye::Undetermined::FreeTranslation { .. }) => Some(Fix::KnownPosition),
            _ => None,
        }
    }
}

impl LinkRole {
    /// `base link` or `tip link`.
    pub fn words(self) -> &'static str {
        match self {
            LinkRole::Base => "base link",
            LinkRole::Tip => "tip link",
        }
    }
}

/// The largest rotation-vector or Euler angle read, radians (about 1,600 turns).
pub const MAX_ANGLE_RAD: f64 = 1e4;

/// The most characters of a value from the input a message quotes (a 200 MB header cell was
/// echoed whole).
pub(crate) const TEXT_CHARS: usize = 80;

/// The most characters of a parser's words a message quotes (they may quote the input themselves:
/// a whole file read as one YAML string).
const ERROR_CHARS: usize = 300;

/// The most items of a list (a header's columns) a message names.
const LIST_ITEMS: usize = 40;

/// `text` as a message quotes it: at most `most` characters, then how much was left out (the one
/// bound every front end's refusals use too).
pub fn bounded(text: &str, most: usize) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(most) {
        None => std::borrow::Cow::Borrowed(text),
        Some((cut, _)) => std::borrow::Cow::Owned(format!("{}… ({} more bytes)", &text[..cut], text.len() - cut)),
    }
}

/// Items joined with commas, each bounded, at most [`LIST_ITEMS`] of them.
fn listed(items: &[String]) -> String {
    let mut out: Vec<String> = items
        .iter()
        .take(LIST_ITEMS)
        .map(|i| bounded(i, TEXT_CHARS).into_owned())
        .collect();
    if items.len() > LIST_ITEMS {
        out.push(format!("… and {} more", items.len() - LIST_ITEMS));
    }
    out.join(", ")
}

/// The deepest nesting read (YAML flow collections, XML elements): far beyond any real file, far
/// below what a parser cannot take.
pub const MAX_NESTING: usize = 64;

/// What a text nested beyond [`MAX_NESTING`] is told.
pub(crate) fn too_deep_words() -> String {
    format!("nested more than {MAX_NESTING} levels deep (no file read here nests more than a few)")
}

/// An input problem, located.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line, when the problem has one.
    pub line: Option<usize>,
    /// The pose the problem is in, when it is in one.
    pub side: Option<PoseSide>,
    /// The 0-based station of a JSON or YAML list the problem is in, when it is in one (a compact
    /// file holds every station on one line).
    pub station: Option<u32>,
    /// What is wrong.
    pub reason: Reason,
}

/// The document shapes a station list comes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Document {
    /// A JSON array of objects, or `{"stations": [...]}`.
    Json,
    /// A YAML list of mappings, or `stations:` holding one.
    Yaml,
}

/// What is wrong with an input.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Reason {
    /// The file could not be read.
    CannotRead {
        /// The operating system's words.
        error: String,
    },
    /// Nothing but blank or comment lines.
    EmptyFile,
    /// A timestamped stream's row or header, in these words.
    Stream(String),
    /// A folder of pictures holds another number of them than there are stations.
    PictureCount {
        /// Stations in the file.
        stations: usize,
        /// Pictures in the folder.
        pictures: usize,
        /// The folder.
        folder: String,
    },
    /// The CSV header could not be read.
    Header {
        /// The CSV reader's words.
        error: String,
    },
    /// A CSV row could not be read.
    Row {
        /// The CSV reader's words.
        error: String,
    },
    /// A column the layout needs is not in the header.
    MissingColumn {
        /// The column.
        column: String,
        /// The header as it is.
        header: Vec<String>,
    },
    /// A column appears more than once.
    DuplicateColumn {
        /// The column.
        column: String,
    },
    /// A row with another number of fields than the header.
    FieldCount {
        /// Fields in the row.
        fields: usize,
        /// Fields in the header.
        header: usize,
    },
    /// A field that is not a number.
    NotANumber {
        /// Its column (or key).
        column: String,
        /// What it holds.
        text: String,
    },
    /// A field that must hold something and is empty.
    EmptyField {
        /// Its column.
        column: String,
    },
    /// A field that is NaN or infinite.
    NotFinite {
        /// Its column (or key).
        column: String,
        /// What it holds.
        text: String,
    },
    /// A JSON or YAML number that is not finite.
    KeyNotFinite {
        /// The key.
        key: String,
        /// The value as written.
        value: String,
    },
    /// A JSON or YAML value that is neither a number nor a string.
    KeyNotANumber {
        /// The key.
        key: String,
        /// The value as written.
        value: String,
    },
    /// A key given twice in one object: JSON and YAML readers would keep the last silently.
    DuplicateKey {
        /// The key.
        key: String,
    },
    /// A key the layout needs is missing from a station.
    MissingKey {
        /// The key.
        key: String,
    },
    /// The document is not a list of stations.
    NotAStationList {
        /// JSON or YAML.
        document: Document,
        /// The parser's words, when it has any.
        error: Option<String>,
    },
    /// An item of the station list is not an object (mapping).
    StationNotAnObject {
        /// JSON or YAML.
        document: Document,
    },
    /// A quaternion too far from unit length.
    Quaternion {
        /// Its columns, in the order read.
        columns: Vec<String>,
        /// Its norm.
        error: QuaternionNormError,
    },
    /// Rotation columns that are not a rotation matrix.
    NotARotation {
        /// What is wrong with it.
        defect: RotationDefect,
    },
    /// A rotation-vector or Euler angle beyond [`MAX_ANGLE_RAD`]: no pose
    /// is written so, and its sine and cosine are noise (or, for a vector, NaN).
    AngleOutOfRange {
        /// The angle, radians.
        radians: f64,
    },
    /// A 4×4 matrix whose bottom row is not 0 0 0 1.
    BottomRow {
        /// The row as given.
        row: [f64; 4],
    },
    /// Robot and sensor files of different lengths, joined by row.
    RowCounts {
        /// Rows in the sensor file.
        sensor_rows: usize,
        /// Rows in the robot file.
        robot_rows: usize,
        /// The robot file.
        robot_file: String,
    },
    /// A station id that appears twice in one file.
    DuplicateId {
        /// The join column.
        column: String,
        /// The id.
        id: String,
    },
    /// A station id with no row in the other file.
    UnmatchedId {
        /// The join column.
        column: String,
        /// The id.
        id: String,
        /// The other file (boxed, to keep every reader's error within clippy's size for errors).
        other_file: Box<str>,
    },
    /// Fewer stations than any method needs.
    TooFewStations {
        /// Stations read.
        got: usize,
        /// Stations needed.
        need: usize,
    },
    /// The calibration refused the stations (boxed: it is the largest reason by far, and every
    /// reader's error carries a reason).
    Calibration(Box<HandEyeError>),
    /// A station file of pictures written as JSON or YAML, which are read as poses only.
    PicturesNotCsv {
        /// Its extension.
        extension: String,
    },
    /// A YAML station file too large to read whole.
    YamlTooLarge {
        /// The most read, MiB.
        max_mib: u64,
    },
    /// YAML or XML nested deeper than any file read here (and than its parser can take).
    TooDeep,
    /// A calibration file (`handeye solve --format json`) that is not one, or holds no usable
    /// answer.
    NotACalibration {
        /// Why.
        why: String,
    },
    /// A robot description that is not well-formed XML.
    Xml {
        /// The XML parser's words.
        error: String,
    },
    /// A robot description the URDF reader refused.
    Urdf {
        /// Its words.
        error: String,
    },
    /// A robot description whose tree, or a joint on the chain, cannot be used.
    Chain(Box<ChainProblem>),
    /// A DH table file that could not be read.
    DhTable {
        /// What is wrong.
        error: String,
    },
    /// A robot pose no joint values reach within the limits.
    Unreachable {
        /// How far out of reach it is, in words.
        why: String,
    },
    /// A joint column named after no joint of the chain.
    UnknownJoint {
        /// The column.
        column: String,
        /// The chain's joints.
        joints: Vec<String>,
    },
    /// A joint column missing: neither every `joint_k` nor every joint name is there.
    MissingJointColumn {
        /// The first column missing.
        column: String,
        /// The chain's joints.
        joints: Vec<String>,
    },
    /// A joint value beyond any a joint takes: ±10,000 rad, or ±1,000 km for a prismatic joint.
    JointOutOfRange {
        /// The joint.
        joint: String,
        /// Its value, radians or metres.
        value: f64,
    },
    /// Joint angles declared as radians that look like degrees.
    LooksLikeDegrees {
        /// Revolute values beyond a full turn.
        beyond_a_turn: usize,
        /// Revolute values read.
        revolute_values: usize,
        /// The largest magnitude, as written.
        largest: f64,
    },
}

/// What is wrong with a robot description's tree, or with a joint on the chain used.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ChainProblem {
    /// Every link is some joint's child: the tree has no root.
    NoRoot,
    /// More than one link is no joint's child.
    SeveralRoots {
        /// Those links.
        roots: Vec<String>,
    },
    /// A link that is the child of two joints.
    TwoParents {
        /// The link.
        link: String,
    },
    /// A link named for one end of the chain that the description does not have.
    UnknownLink {
        /// The link.
        link: String,
        /// The end it was named for.
        role: LinkRole,
        /// The links it has.
        links: Vec<String>,
    },
    /// The tree has several leaves below the base, and no tip was named.
    NoUniqueLeaf {
        /// The leaves.
        leaves: Vec<String>,
    },
    /// The tip is not below the base.
    NotBelow {
        /// The tip.
        tip: String,
        /// The base.
        base: String,
    },
    /// A joint on the chain of a type forward kinematics from one value cannot move.
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: UnsupportedJoint,
    },
    /// A mimic joint on the chain (its value follows another's).
    MimicJoint {
        /// The joint.
        joint: String,
    },
    /// A joint whose axis has no length.
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A joint with a non-finite origin, axis or limit.
    NotFinite {
        /// The joint.
        joint: String,
    },
    /// A joint whose origin or offset is beyond 1,000 km, or whose DH angle is beyond 10,000 rad.
    AbsurdLength {
        /// The joint.
        joint: String,
    },
    /// A joint whose lower limit is above its upper one.
    Limits {
        /// The joint.
        joint: String,
        /// Lower limit as written.
        lower: f64,
        /// Upper limit as written.
        upper: f64,
    },
    /// The chain has no joint that moves.
    NoJoints {
        /// The base.
        base: String,
        /// The tip.
        tip: String,
    },
}

/// The URDF joint types a chain of one-value joints cannot hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum UnsupportedJoint {
    /// Six degrees of freedom.
    Floating,
    /// Three, in a plane.
    Planar,
    /// Three rotations about a point.
    Spherical,
}

impl UnsupportedJoint {
    /// Its URDF type name.
    pub fn name(self) -> &'static str {
        match self {
            UnsupportedJoint::Floating => "floating",
            UnsupportedJoint::Planar => "planar",
            UnsupportedJoint::Spherical => "spherical",
        }
    }
}

impl fmt::Display for ChainProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |names: &[String]| {
            let shown: Vec<&str> = names.iter().take(20).map(String::as_str).collect();
            let more = names.len().saturating_sub(shown.len());
            let more = if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            };
            format!("{}{more}", shown.join(", "))
        };
        match self {
            ChainProblem::NoRoot => write!(f, "every link is the child of a joint: the tree has no root link"),
            ChainProblem::SeveralRoots { roots } => write!(
                f,
                "several links are no joint's child ({}): a robot description is one tree",
                list(roots)
            ),
            ChainProblem::TwoParents { link } => write!(f, "link '{link}' is the child of two joints"),
            ChainProblem::UnknownLink { link, role, links } => {
                write!(
                    f,
                    "the {} '{link}' is not a link of the description (its links: {})",
                    role.words(),
                    list(links)
                )
            }
            ChainProblem::NoUniqueLeaf { leaves } => write!(
                f,
                "the tree has several leaf links ({}): name the tip link, the one the poses are of",
                list(leaves)
            ),
            ChainProblem::NotBelow { tip, base } => write!(f, "link '{tip}' is not below link '{base}'"),
            ChainProblem::UnsupportedJoint { joint, kind } => write!(
                f,
                "joint '{joint}' is {}: only revolute, continuous, prismatic and fixed joints can be on the chain",
                kind.name()
            ),
            ChainProblem::MimicJoint { joint } => write!(
                f,
                "joint '{joint}' mimics another: mimic joints on the chain are not supported"
            ),
            ChainProblem::ZeroAxis { joint } => write!(f, "joint '{joint}' has an axis of length zero"),
            ChainProblem::NotFinite { joint } => {
                write!(
                    f,
                    "joint '{joint}' has a non-finite number in its origin, axis or limits"
                )
            }
            ChainProblem::AbsurdLength { joint } => write!(
                f,
                "joint '{joint}' has a length beyond {} m or an angle beyond {} rad: no robot is built so (units, or \
                 an exponent slip?)",
                handeye::MAX_TRANSLATION_M,
                MAX_ANGLE_RAD
            ),
            ChainProblem::Limits { joint, lower, upper } => {
                write!(f, "joint '{joint}': lower limit {lower} is above upper limit {upper}")
            }
            ChainProblem::NoJoints { base, tip } => {
                write!(f, "no joint moves between '{base}' and '{tip}'")
            }
        }
    }
}

/// A problem in one pose of a station: which pose, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseError {
    /// The pose.
    pub side: PoseSide,
    /// What is wrong.
    pub reason: Reason,
}

impl InputError {
    /// A problem of the whole file, or at a line.
    pub fn new(file: impl Into<String>, line: Option<usize>, reason: Reason) -> Self {
        Self {
            file: file.into(),
            line,
            side: None,
            station: None,
            reason,
        }
    }

    /// A problem in one pose, at a line.
    pub fn in_pose(file: impl Into<String>, line: Option<usize>, pose: PoseError) -> Self {
        Self {
            file: file.into(),
            line,
            side: Some(pose.side),
            station: None,
            reason: pose.reason,
        }
    }

    /// What the user should set to fix it, for a front end to say with which of its options.
    pub fn fix(&self) -> Option<Fix> {
        match &self.reason {
            Reason::Chain(p) => match &**p {
                ChainProblem::UnknownLink { role, .. } => Some(Fix::NameLink(*role)),
                ChainProblem::NoUniqueLeaf { .. } => Some(Fix::NameLink(LinkRole::Tip)),
                _ => None,
            },
            Reason::LooksLikeDegrees { .. } => Some(Fix::AnglesInDegrees),
            Reason::Calibration(e) => Fix::for_calibration(e),
            _ => None,
        }
    }

    /// What is wrong, in words (without the file and line), after the station it is in if it is in
    /// one of a list.
    pub fn message(&self) -> String {
        match self.station {
            Some(k) => format!("station {}: {}", k + 1, self.reason_message()),
            None => self.reason_message(),
        }
    }

    fn reason_message(&self) -> String {
        let side = self.side.map_or("", PoseSide::name);
        match &self.reason {
            Reason::CannotRead { error } => format!("cannot read: {}", bounded(error, ERROR_CHARS)),
            Reason::EmptyFile => "empty file: expected a header line naming the columns".into(),
            Reason::Stream(what) => bounded(what, ERROR_CHARS).into_owned(),
            Reason::PictureCount {
                stations,
                pictures,
                folder,
            } => format!(
                "{stations} stations but {pictures} pictures (.png, .jpg, .bmp, .tif) in {folder}: the pictures are \
                 paired with the stations in the order of their file names, one each (or name each station's \
                 picture in an image column)"
            ),
            Reason::Header { error } => format!("cannot read the header: {}", bounded(error, ERROR_CHARS)),
            Reason::Row { error } => format!("cannot read the row: {}", bounded(error, ERROR_CHARS)),
            Reason::MissingColumn { column, header } => {
                format!(
                    "missing column '{}' (the header has: {}){}",
                    bounded(column, TEXT_CHARS),
                    listed(header),
                    separator_hint(header)
                )
            }
            Reason::DuplicateColumn { column } => {
                format!("column '{}' appears more than once", bounded(column, TEXT_CHARS))
            }
            Reason::FieldCount { fields, header } => {
                format!("this row has {fields} fields but the header has {header}")
            }
            Reason::NotANumber { column, text } => {
                let hint = if text.contains(',') && text.replacen(',', ".", 1).parse::<f64>().is_ok() {
                    " (a decimal comma? write the number with a point)"
                } else {
                    ""
                };
                format!(
                    "column {}: '{}' is not a number{hint}",
                    bounded(column, TEXT_CHARS),
                    bounded(text, TEXT_CHARS)
                )
            }
            Reason::NotFinite { column, text } => format!(
                "column {}: '{}' is not a finite number",
                bounded(column, TEXT_CHARS),
                bounded(text, TEXT_CHARS)
            ),
            Reason::EmptyField { column } => format!("column {column}: empty"),
            Reason::KeyNotFinite { key, value } => format!(
                "key {}: {} is not a finite number",
                bounded(key, TEXT_CHARS),
                bounded(value, TEXT_CHARS)
            ),
            Reason::KeyNotANumber { key, value } => format!(
                "key {}: {} is not a number",
                bounded(key, TEXT_CHARS),
                bounded(value, TEXT_CHARS)
            ),
            Reason::MissingKey { key } => format!("missing key '{}'", bounded(key, TEXT_CHARS)),
            Reason::DuplicateKey { key } => format!(
                "key '{}' appears twice in one object; give it once",
                bounded(key, TEXT_CHARS)
            ),
            Reason::NotAStationList { document, error } => {
                let error = error
                    .as_ref()
                    .map_or(String::new(), |e| format!(": {}", bounded(e, ERROR_CHARS)));
                match document {
                    Document::Json => format!(
                        "not a station list{error} (expected an array of objects with keys robot_tx … sensor_qz, \
                         or {{\"stations\": [...]}})"
                    ),
                    Document::Yaml => format!("not a station list{error} ({YAML_SHAPE})"),
                }
            }
            Reason::StationNotAnObject { document } => match document {
                Document::Json => "a station must be an object with keys robot_tx … sensor_qz".into(),
                Document::Yaml => format!("a station must be a mapping ({YAML_SHAPE})"),
            },
            Reason::Quaternion { columns, error } => format!("{side} quaternion ({}): {error}", columns.join(", ")),
            Reason::NotARotation { defect } => {
                format!("{side} rotation columns are not a rotation matrix: {defect}")
            }
            Reason::AngleOutOfRange { radians } => format!(
                "{side} rotation angle {radians:.3e} rad is beyond ±{} rad (wrong columns, or an exponent slip?)",
                MAX_ANGLE_RAD
            ),
            Reason::BottomRow { row } => format!("{side} matrix bottom row is {row:?}, not [0, 0, 0, 1]"),
            Reason::RowCounts {
                sensor_rows,
                robot_rows,
                robot_file,
            } => format!(
                "{sensor_rows} sensor rows but {robot_rows} robot rows in {robot_file}: joined by row they must match"
            ),
            Reason::DuplicateId { column, id } => format!(
                "{} '{}' appears more than once",
                bounded(column, TEXT_CHARS),
                bounded(id, TEXT_CHARS)
            ),
            Reason::UnmatchedId { column, id, other_file } => format!(
                "{} '{}' has no row in {other_file}",
                bounded(column, TEXT_CHARS),
                bounded(id, TEXT_CHARS)
            ),
            Reason::TooFewStations { got, need } => {
                format!(
                    "only {got} station{}; at least {need} are needed (two motions with non-parallel rotation axes)",
                    if *got == 1 { "" } else { "s" }
                )
            }
            Reason::Calibration(e) => e.to_string(),
            Reason::PicturesNotCsv { extension } => format!(
                "stations with pictures are read from CSV (the robot columns and an image column, or the robot \
                 columns alone beside a folder of pictures); this file is .{}",
                bounded(extension, TEXT_CHARS)
            ),
            Reason::YamlTooLarge { max_mib } => format!(
                "a YAML station file is read whole, at about 15 times its size in memory, and may be at most \
                 {max_mib} MiB: write a recording this long as CSV or JSON"
            ),
            Reason::TooDeep => too_deep_words(),
            Reason::NotACalibration { why } => format!("not a calibration: {}", bounded(why, ERROR_CHARS)),
            Reason::Xml { error } => format!("not well-formed XML: {}", bounded(error, ERROR_CHARS)),
            Reason::Urdf { error } => {
                format!("not a URDF robot description: {}", bounded(error, ERROR_CHARS))
            }
            Reason::Chain(problem) => problem.to_string(),
            Reason::DhTable { error } => format!("not a DH table: {}", bounded(error, ERROR_CHARS)),
            Reason::Unreachable { why } => format!("the robot pose is {why}"),
            Reason::UnknownJoint { column, joints } => format!(
                "column '{}' names no joint of the chain: its joints are {}",
                bounded(column, TEXT_CHARS),
                listed(joints)
            ),
            Reason::MissingJointColumn { column, joints } => format!(
                "missing joint column '{column}': give one column per joint, joint_1 … joint_{} or the joints' names \
                 ({})",
                joints.len(),
                joints.join(", ")
            ),
            Reason::JointOutOfRange { joint, value } => format!(
                "joint {joint}: {value:.3e} is beyond any joint's range (±{} rad, ±{} m): wrong column, or an \
                 exponent slip?",
                MAX_ANGLE_RAD,
                handeye::MAX_TRANSLATION_M
            ),
            Reason::LooksLikeDegrees {
                beyond_a_turn,
                revolute_values,
                largest,
            } => format!(
                "{beyond_a_turn} of {revolute_values} joint angles are beyond a full turn (up to {largest:.1}): they look \
                 like degrees, read as radians: declare the angles in degrees"
            ),
        }
    }
}

/// A hint when a header read as one column looks split by another separator than the comma.
fn separator_hint(header: &[String]) -> String {
    let [only] = header else {
        return String::new();
    };
    [(';', "semicolons"), ('\t', "tabs"), ('|', "bars")]
        .iter()
        .find(|(c, _)| only.contains(*c))
        .map_or(String::new(), |(_, name)| {
            format!("; the header looks separated by {name}, and station files are comma-separated")
        })
}

const YAML_SHAPE: &str = "expected a list of mappings with keys robot_tx … sensor_qz, or stations: holding one";

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message()),
            None => write!(f, "{}: {}", self.file, self.message()),
        }
    }
}

impl std::error::Error for InputError {}
