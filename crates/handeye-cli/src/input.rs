//! Reading stations from CSV or JSON files. Every error names the file and line.

use handeye::{Station, Transform};
use nalgebra::{Rotation3, Vector3};
use serde_json::value::RawValue;
use std::fmt;
use std::path::Path;

/// The input columns of the core format, in the order the contract lists them.
pub const COLUMNS: [&str; 14] = [
    "robot_tx",
    "robot_ty",
    "robot_tz",
    "robot_qw",
    "robot_qx",
    "robot_qy",
    "robot_qz",
    "sensor_tx",
    "sensor_ty",
    "sensor_tz",
    "sensor_qw",
    "sensor_qx",
    "sensor_qy",
    "sensor_qz",
];

/// How the robot pose columns are written: the core format, or a controller's own convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RobotFormat {
    /// `robot_tx robot_ty robot_tz` (m) and `robot_qw robot_qx robot_qy robot_qz` (unit quaternion).
    Quaternion,
    /// Universal Robots: `robot_x robot_y robot_z` (m) and `robot_rx robot_ry robot_rz`, the rotation
    /// vector (axis times angle, rad) that the controller's TCP pose shows.
    Ur,
    /// KUKA: `robot_X robot_Y robot_Z` (mm) and `robot_A robot_B robot_C` (deg), R = Rz(A)·Ry(B)·Rx(C).
    Kuka,
    /// ABB: `robot_x robot_y robot_z` (mm) and `robot_q1 robot_q2 robot_q3 robot_q4`, the quaternion
    /// w x y z of RAPID's orient.
    Abb,
    /// FANUC: `robot_X robot_Y robot_Z` (mm) and `robot_W robot_P robot_R` (deg), rotations about the
    /// fixed X, Y and Z axes in that order: R = Rz(R)·Ry(P)·Rx(W).
    Fanuc,
}

impl RobotFormat {
    /// The robot pose columns this format reads.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            RobotFormat::Quaternion => &COLUMNS[..7],
            RobotFormat::Ur => &["robot_x", "robot_y", "robot_z", "robot_rx", "robot_ry", "robot_rz"],
            RobotFormat::Kuka => &["robot_X", "robot_Y", "robot_Z", "robot_A", "robot_B", "robot_C"],
            RobotFormat::Abb => &[
                "robot_x", "robot_y", "robot_z", "robot_q1", "robot_q2", "robot_q3", "robot_q4",
            ],
            RobotFormat::Fanuc => &["robot_X", "robot_Y", "robot_Z", "robot_W", "robot_P", "robot_R"],
        }
    }

    /// `base_T_gripper` from this format's values (in [`RobotFormat::columns`] order).
    pub fn pose(self, v: &[f64]) -> Result<Transform, String> {
        let mm = Vector3::new(v[0], v[1], v[2]) * 1e-3;
        let m = Vector3::new(v[0], v[1], v[2]);
        let euler_zyx = |z: f64, y: f64, x: f64| {
            *(Rotation3::from_axis_angle(&Vector3::z_axis(), z.to_radians())
                * Rotation3::from_axis_angle(&Vector3::y_axis(), y.to_radians())
                * Rotation3::from_axis_angle(&Vector3::x_axis(), x.to_radians()))
            .matrix()
        };
        let quaternion = |t, q: [f64; 4], names: &str| {
            Transform::from_quaternion(t, q).map_err(|e| format!("robot quaternion ({names}): {e}"))
        };
        match self {
            RobotFormat::Quaternion => {
                quaternion(m, [v[3], v[4], v[5], v[6]], "robot_qw, robot_qx, robot_qy, robot_qz")
            }
            RobotFormat::Ur => Ok(Transform::new(
                *Rotation3::new(Vector3::new(v[3], v[4], v[5])).matrix(),
                m,
            )),
            RobotFormat::Kuka => Ok(Transform::new(euler_zyx(v[3], v[4], v[5]), mm)),
            RobotFormat::Abb => quaternion(mm, [v[3], v[4], v[5], v[6]], "robot_q1, robot_q2, robot_q3, robot_q4"),
            RobotFormat::Fanuc => Ok(Transform::new(euler_zyx(v[5], v[4], v[3]), mm)),
        }
    }
}

/// How a pose's rotation is written in generic columns (prefix `robot_` or `sensor_`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationSpec {
    /// `_qw _qx _qy _qz`: a unit quaternion, columns named by component.
    Quaternion,
    /// `_q1 _q2 _q3 _q4`: a unit quaternion in w x y z order (`false`) or x y z w order (`true`).
    Ordered {
        /// Scalar last.
        xyzw: bool,
    },
    /// `_rx _ry _rz`: a rotation vector (axis times angle).
    RotationVector,
    /// `_a1 _a2 _a3`: Euler angles about the axes given (0 = x, 1 = y, 2 = z), in that order, each
    /// about the rotated frame's axis (intrinsic, `R = R₁(a1)·R₂(a2)·R₃(a3)`) or about the fixed
    /// frame's (extrinsic, `R = R₃(a3)·R₂(a2)·R₁(a1)`).
    Euler {
        /// The three axes, in the order the rotations are named.
        axes: [usize; 3],
        /// About the moving axes.
        intrinsic: bool,
    },
    /// `_r11 … _r33`: the 3×3 rotation matrix, row by row.
    Matrix3,
    /// `_m11 … _m44`: the whole 4×4 homogeneous matrix, row by row (no `_t` columns).
    Matrix4,
}

impl RotationSpec {
    /// Parses `quaternion`, `quaternion-wxyz`, `quaternion-xyzw`, `rotvec`, `euler-zyx-intrinsic`
    /// (any three of x, y, z; `-extrinsic` for fixed axes), `matrix3`, `matrix4`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "quaternion" => return Ok(RotationSpec::Quaternion),
            "quaternion-wxyz" => return Ok(RotationSpec::Ordered { xyzw: false }),
            "quaternion-xyzw" => return Ok(RotationSpec::Ordered { xyzw: true }),
            "rotvec" => return Ok(RotationSpec::RotationVector),
            "matrix3" => return Ok(RotationSpec::Matrix3),
            "matrix4" => return Ok(RotationSpec::Matrix4),
            _ => {}
        }
        let usage = || {
            format!(
                "'{s}' is not a rotation layout: use quaternion, quaternion-wxyz, quaternion-xyzw, rotvec, \
                 euler-<three of x y z>-intrinsic|extrinsic (e.g. euler-zyx-intrinsic), matrix3 or matrix4"
            )
        };
        let parts: Vec<&str> = s.split('-').collect();
        let ["euler", seq, kind] = parts.as_slice() else {
            return Err(usage());
        };
        let intrinsic = match *kind {
            "intrinsic" => true,
            "extrinsic" => false,
            _ => return Err(usage()),
        };
        let axes: Vec<usize> = seq.chars().filter_map(|c| "xyz".find(c)).collect();
        if seq.len() != 3 || axes.len() != 3 || axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(usage());
        }
        Ok(RotationSpec::Euler {
            axes: [axes[0], axes[1], axes[2]],
            intrinsic,
        })
    }
}

/// A pose in generic columns: translation `_tx _ty _tz` (except for 4×4 matrices) and a rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoseSpec {
    /// How the rotation is written.
    pub rotation: RotationSpec,
    /// Translations in millimetres (else metres).
    pub millimetres: bool,
    /// Angles (rotation vectors, Euler angles) in degrees (else radians).
    pub degrees: bool,
}

impl PoseSpec {
    /// The core format: metres and a `_qw _qx _qy _qz` quaternion.
    #[cfg(test)]
    pub const CORE: PoseSpec = PoseSpec {
        rotation: RotationSpec::Quaternion,
        millimetres: false,
        degrees: false,
    };

    fn columns(&self, prefix: &str) -> Vec<String> {
        let names: Vec<String> = match self.rotation {
            RotationSpec::Quaternion => ["qw", "qx", "qy", "qz"].map(String::from).to_vec(),
            RotationSpec::Ordered { .. } => ["q1", "q2", "q3", "q4"].map(String::from).to_vec(),
            RotationSpec::RotationVector => ["rx", "ry", "rz"].map(String::from).to_vec(),
            RotationSpec::Euler { .. } => ["a1", "a2", "a3"].map(String::from).to_vec(),
            RotationSpec::Matrix3 => (1..=3).flat_map(|i| (1..=3).map(move |j| format!("r{i}{j}"))).collect(),
            RotationSpec::Matrix4 => (1..=4).flat_map(|i| (1..=4).map(move |j| format!("m{i}{j}"))).collect(),
        };
        let translation = if self.rotation == RotationSpec::Matrix4 {
            vec![]
        } else {
            vec!["tx", "ty", "tz"]
        };
        translation
            .into_iter()
            .map(String::from)
            .chain(names)
            .map(|n| format!("{prefix}_{n}"))
            .collect()
    }

    fn pose(&self, prefix: &str, v: &[f64]) -> Result<Transform, String> {
        let unit = if self.millimetres { 1e-3 } else { 1.0 };
        let angle = |a: f64| if self.degrees { a.to_radians() } else { a };
        let t = Vector3::new(v[0], v[1], v[2]) * unit;
        let checked = |r: nalgebra::Matrix3<f64>, t: Vector3<f64>| match handeye::rotation::rotation_defect(&r) {
            None => Ok(Transform::new(r, t)),
            Some(why) => Err(format!("{prefix} rotation columns are not a rotation matrix: {why}")),
        };
        let names = self.columns(prefix).join(", ");
        match self.rotation {
            RotationSpec::Quaternion | RotationSpec::Ordered { .. } => {
                let scalar_last = self.rotation == RotationSpec::Ordered { xyzw: true };
                let wxyz = if scalar_last {
                    [v[6], v[3], v[4], v[5]]
                } else {
                    [v[3], v[4], v[5], v[6]]
                };
                Transform::from_quaternion(t, wxyz).map_err(|e| format!("{prefix} quaternion ({names}): {e}"))
            }
            RotationSpec::RotationVector => {
                let r = Vector3::new(angle(v[3]), angle(v[4]), angle(v[5]));
                Ok(Transform::new(*Rotation3::new(r).matrix(), t))
            }
            RotationSpec::Euler { axes, intrinsic } => {
                let unit_axes = [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()];
                let r = |k: usize| Rotation3::from_axis_angle(&unit_axes[axes[k]], angle(v[3 + k]));
                let m = if intrinsic {
                    r(0) * r(1) * r(2)
                } else {
                    r(2) * r(1) * r(0)
                };
                Ok(Transform::new(*m.matrix(), t))
            }
            RotationSpec::Matrix3 => checked(nalgebra::Matrix3::from_row_slice(&v[3..12]), t),
            RotationSpec::Matrix4 => {
                let m = nalgebra::Matrix4::from_row_slice(&v[..16]);
                let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
                if (bottom[0].abs() + bottom[1].abs() + bottom[2].abs() + (bottom[3] - 1.0).abs()) > 1e-9 {
                    return Err(format!("{prefix} matrix bottom row is {bottom:?}, not [0, 0, 0, 1]"));
                }
                let t = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]) * unit;
                checked(m.fixed_view::<3, 3>(0, 0).into_owned(), t)
            }
        }
    }
}

/// Every column of a station file and how to read them: the robot pose (a controller's convention,
/// or generic columns) and the sensor pose (generic columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// A controller's convention for the robot pose; `Quaternion` means the generic `robot` spec.
    pub robot_format: RobotFormat,
    /// The robot pose's generic columns, when `robot_format` is `Quaternion`.
    pub robot: PoseSpec,
    /// The sensor pose's generic columns.
    pub sensor: PoseSpec,
}

impl Layout {
    /// The core format.
    #[cfg(test)]
    pub const CORE: Layout = Layout {
        robot_format: RobotFormat::Quaternion,
        robot: PoseSpec::CORE,
        sensor: PoseSpec::CORE,
    };

    /// The robot pose columns.
    pub fn robot_columns(&self) -> Vec<String> {
        match self.robot_format {
            RobotFormat::Quaternion => self.robot.columns("robot"),
            f => f.columns().iter().map(|c| c.to_string()).collect(),
        }
    }

    /// The sensor pose columns.
    pub fn sensor_columns(&self) -> Vec<String> {
        self.sensor.columns("sensor")
    }

    /// All columns: the robot's, then the sensor's.
    pub fn columns(&self) -> Vec<String> {
        [self.robot_columns(), self.sensor_columns()].concat()
    }

    /// A station from the values of [`Layout::columns`], in that order.
    pub fn station(&self, v: &[f64]) -> Result<Station, String> {
        let n = self.robot_columns().len();
        let robot = match self.robot_format {
            RobotFormat::Quaternion => self.robot.pose("robot", &v[..n])?,
            f => f.pose(&v[..n])?,
        };
        Ok(Station {
            base_T_gripper: robot,
            sensor_T_target: self.sensor.pose("sensor", &v[n..])?,
        })
    }
}

/// An input problem: `FILE:LINE: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line, when the problem has one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for InputError {}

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
    /// An error at a station's line (0-based station index).
    pub fn error_at(&self, station: usize, message: impl Into<String>) -> InputError {
        InputError {
            file: self.file.clone(),
            line: self.lines.get(station).copied(),
            message: message.into(),
        }
    }
}

fn finite(text: &str, column: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("column {column}: '{text}' is not a finite number")),
        Err(_) => Err(format!("column {column}: '{text}' is not a number")),
    }
}

/// Reads a station file: `.json` by its extension, CSV otherwise.
pub fn read_stations(path: &Path, layout: &Layout) -> Result<StationFile, InputError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| InputError {
        file: file.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext == "yaml" || ext == "yml" {
        return parse_yaml(&file, &text, layout);
    }
    let is_json = ext == "json";
    if is_json {
        parse_json(&file, &text, layout)
    } else {
        parse_csv(&file, &text, layout)
    }
}

/// A CSV file read into rows of text, each with its line.
struct Table {
    file: String,
    header_line: usize,
    headers: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    fn err(&self, line: Option<usize>, message: String) -> InputError {
        InputError {
            file: self.file.clone(),
            line,
            message,
        }
    }

    /// Reads CSV text: a header naming the columns, then rows of as many fields. Lines starting
    /// with `#` are comments.
    fn read(file: &str, text: &str) -> Result<Table, InputError> {
        let err = |line: Option<usize>, message: String| InputError {
            file: file.to_string(),
            line,
            message,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        // The header is the first line that is neither blank nor a comment; the reader skips those too.
        let header_line = text
            .lines()
            .position(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .map_or(1, |i| i + 1);
        let headers = reader
            .headers()
            .map_err(|e| err(Some(header_line), format!("cannot read the header: {e}")))?
            .clone();
        if headers.is_empty() || headers.iter().all(str::is_empty) {
            return Err(err(
                Some(header_line),
                "empty file: expected a header line naming the columns".into(),
            ));
        }
        let mut rows = Vec::new();
        let mut last = header_line;
        for record in reader.records() {
            let record = record.map_err(|e| {
                err(
                    e.position().map(|p| p.line() as usize),
                    format!("cannot read the row: {e}"),
                )
            })?;
            let line = record.position().map_or(last + 1, |p| p.line() as usize);
            rows.push((line, record.iter().map(str::to_string).collect()));
            last = line;
        }
        Ok(Table {
            file: file.to_string(),
            header_line,
            headers: headers.iter().map(str::to_string).collect(),
            rows,
        })
    }

    /// The index of a column, which must appear exactly once.
    fn column(&self, name: &str) -> Result<usize, InputError> {
        let found: Vec<usize> = self
            .headers
            .iter()
            .enumerate()
            .filter(|(_, h)| *h == name)
            .map(|(i, _)| i)
            .collect();
        match found.as_slice() {
            [i] => Ok(*i),
            [] => Err(self.err(
                Some(self.header_line),
                format!("missing column '{name}' (the header has: {})", self.headers.join(", ")),
            )),
            _ => Err(self.err(
                Some(self.header_line),
                format!("column '{name}' appears more than once"),
            )),
        }
    }

    /// The first row with a different number of fields than the header, as an error. Checked after
    /// the columns, so that a header missing a column is reported as that.
    fn check_shape(&self) -> Result<(), InputError> {
        match self.rows.iter().find(|(_, r)| r.len() != self.headers.len()) {
            Some((line, r)) => Err(self.err(
                Some(*line),
                format!(
                    "this row has {} fields but the header has {}",
                    r.len(),
                    self.headers.len()
                ),
            )),
            None => Ok(()),
        }
    }

    fn last_line(&self) -> usize {
        self.rows.last().map_or(self.header_line, |r| r.0)
    }
}

/// Parses CSV text: a header naming the columns (any order, extra columns ignored), one station per row.
/// Lines starting with `#` are comments.
pub fn parse_csv(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    let table = Table::read(file, text)?;
    let columns = layout.columns();
    let index = columns.iter().map(|c| table.column(c)).collect::<Result<Vec<_>, _>>()?;
    table.check_shape()?;
    let mut out = StationFile {
        file: file.to_string(),
        stations: vec![],
        lines: vec![],
        last_line: table.last_line(),
    };
    for (line, row) in &table.rows {
        let values = index
            .iter()
            .zip(&columns)
            .map(|(&i, c)| finite(&row[i], c))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|m| table.err(Some(*line), m))?;
        out.stations
            .push(layout.station(&values).map_err(|m| table.err(Some(*line), m))?);
        out.lines.push(*line);
    }
    Ok(out)
}

/// How the rows of separate robot and sensor files belong together.
#[derive(Debug, Clone, PartialEq)]
pub enum Join {
    /// Row k of one with row k of the other.
    Row,
    /// Rows with the same value in this column, present in both files.
    Column(String),
}

/// Reads robot poses and sensor poses from two CSV files and joins them into stations. Errors name
/// the file and line they are in; station lines are the robot file's.
pub fn read_joined(robot: &Path, sensor: &Path, layout: &Layout, join: &Join) -> Result<StationFile, InputError> {
    let read = |p: &Path| {
        let file = p.display().to_string();
        let text = std::fs::read_to_string(p).map_err(|e| InputError {
            file: file.clone(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        Table::read(&file, &text)
    };
    let (rt, st) = (read(robot)?, read(sensor)?);
    let (robot_cols, sensor_cols) = (layout.robot_columns(), layout.sensor_columns());
    let ri = robot_cols.iter().map(|c| rt.column(c)).collect::<Result<Vec<_>, _>>()?;
    let si = sensor_cols
        .iter()
        .map(|c| st.column(c))
        .collect::<Result<Vec<_>, _>>()?;
    rt.check_shape()?;
    st.check_shape()?;
    let pairs: Vec<(usize, usize)> = match join {
        Join::Row => {
            if rt.rows.len() != st.rows.len() {
                return Err(st.err(
                    Some(st.last_line()),
                    format!(
                        "{} sensor rows but {} robot rows in {}: joined by row they must match",
                        st.rows.len(),
                        rt.rows.len(),
                        rt.file
                    ),
                ));
            }
            (0..rt.rows.len()).map(|k| (k, k)).collect()
        }
        Join::Column(name) => {
            let (rc, sc) = (rt.column(name)?, st.column(name)?);
            let mut by_id = std::collections::HashMap::new();
            for (k, (line, row)) in st.rows.iter().enumerate() {
                if by_id.insert(row[sc].clone(), k).is_some() {
                    return Err(st.err(Some(*line), format!("{name} '{}' appears more than once", row[sc])));
                }
            }
            let mut seen = std::collections::HashSet::new();
            let mut pairs = Vec::new();
            for (k, (line, row)) in rt.rows.iter().enumerate() {
                let id = &row[rc];
                if !seen.insert(id.clone()) {
                    return Err(rt.err(Some(*line), format!("{name} '{id}' appears more than once")));
                }
                let Some(&j) = by_id.get(id) else {
                    return Err(rt.err(Some(*line), format!("{name} '{id}' has no row in {}", st.file)));
                };
                pairs.push((k, j));
            }
            if let Some((line, row)) = st.rows.iter().find(|(_, row)| !seen.contains(&row[sc])) {
                return Err(st.err(Some(*line), format!("{name} '{}' has no row in {}", row[sc], rt.file)));
            }
            pairs
        }
    };
    let mut out = StationFile {
        file: rt.file.clone(),
        stations: vec![],
        lines: vec![],
        last_line: rt.last_line(),
    };
    for (k, j) in pairs {
        let ((rl, rrow), (sl, srow)) = (&rt.rows[k], &st.rows[j]);
        let mut values = Vec::with_capacity(ri.len() + si.len());
        for (&i, c) in ri.iter().zip(&robot_cols) {
            values.push(finite(&rrow[i], c).map_err(|m| rt.err(Some(*rl), m))?);
        }
        for (&i, c) in si.iter().zip(&sensor_cols) {
            values.push(finite(&srow[i], c).map_err(|m| st.err(Some(*sl), m))?);
        }
        let station = layout.station(&values).map_err(|m| {
            if m.starts_with("sensor") {
                st.err(Some(*sl), m)
            } else {
                rt.err(Some(*rl), m)
            }
        })?;
        out.stations.push(station);
        out.lines.push(*rl);
    }
    Ok(out)
}

/// A station from one JSON or YAML object keyed by the format's columns.
fn station_from_object(
    object: &serde_json::Map<String, serde_json::Value>,
    layout: &Layout,
    columns: &[String],
) -> Result<Station, String> {
    let mut values = vec![0.0; columns.len()];
    for (k, name) in columns.iter().enumerate() {
        values[k] = match object.get(name.as_str()) {
            None => return Err(format!("missing key '{name}'")),
            Some(serde_json::Value::Number(n)) => n
                .as_f64()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("key {name}: {n} is not a finite number"))?,
            Some(serde_json::Value::String(s)) => finite(s, name)?,
            Some(other) => return Err(format!("key {name}: {other} is not a number")),
        };
    }
    layout.station(&values)
}

/// Parses YAML text: a list of mappings with the format's columns as keys, or `stations:` holding one.
/// A station's line is the line of its `- ` item.
pub fn parse_yaml(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    let columns = layout.columns();
    let err = |line: Option<usize>, message: String| InputError {
        file: file.to_string(),
        line,
        message,
    };
    let shape = "expected a list of mappings with keys robot_tx … sensor_qz, or stations: holding one";
    let doc: serde_json::Value = yaml_serde::from_str(text).map_err(|e| {
        err(
            e.location().map(|l| l.line()),
            format!("not a station list: {e} ({shape})"),
        )
    })?;
    let items = match doc {
        serde_json::Value::Array(a) => a,
        serde_json::Value::Object(mut o) => match o.remove("stations") {
            Some(serde_json::Value::Array(a)) => a,
            _ => return Err(err(Some(1), format!("not a station list ({shape})"))),
        },
        _ => return Err(err(Some(1), format!("not a station list ({shape})"))),
    };
    // Items of the station list are the `- ` lines at the shallowest indentation any `- ` line has.
    let dashes: Vec<(usize, usize)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("- ") || l.trim() == "-")
        .map(|(i, l)| (i + 1, l.len() - l.trim_start().len()))
        .collect();
    let indent = dashes.iter().map(|d| d.1).min().unwrap_or(0);
    let item_lines: Vec<usize> = dashes.iter().filter(|d| d.1 == indent).map(|d| d.0).collect();
    let mut out = StationFile {
        file: file.to_string(),
        stations: vec![],
        lines: vec![],
        last_line: 1,
    };
    for (i, item) in items.iter().enumerate() {
        let line = item_lines.get(i).copied().unwrap_or(out.last_line);
        let object = item
            .as_object()
            .ok_or_else(|| err(Some(line), format!("a station must be a mapping ({shape})")))?;
        out.stations
            .push(station_from_object(object, layout, &columns).map_err(|m| err(Some(line), m))?);
        out.lines.push(line);
        out.last_line = line;
    }
    Ok(out)
}

/// Parses JSON text: an array of objects with the format's columns as keys, or `{"stations": [...]}`.
pub fn parse_json(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    let columns = layout.columns();
    let err = |line: Option<usize>, message: String| InputError {
        file: file.to_string(),
        line,
        message,
    };
    let line_of = |raw: &RawValue| {
        let offset = (raw.get().as_ptr() as usize).saturating_sub(text.as_ptr() as usize);
        text[..offset.min(text.len())].matches('\n').count() + 1
    };
    #[derive(serde::Deserialize)]
    struct Wrapped<'a> {
        #[serde(borrow)]
        stations: Vec<&'a RawValue>,
    }
    let shape_error = |e: serde_json::Error| {
        let line = (e.line() > 0).then_some(e.line());
        err(
            line,
            format!(
                "not a station list: {e} (expected an array of objects with keys robot_tx … sensor_qz, \
                 or {{\"stations\": [...]}})"
            ),
        )
    };
    let items: Vec<&RawValue> = if text.trim_start().starts_with('{') {
        serde_json::from_str::<Wrapped>(text).map_err(shape_error)?.stations
    } else {
        serde_json::from_str(text).map_err(shape_error)?
    };
    let mut out = StationFile {
        file: file.to_string(),
        stations: vec![],
        lines: vec![],
        last_line: 1,
    };
    for raw in items {
        let line = line_of(raw);
        let object: serde_json::Map<String, serde_json::Value> = serde_json::from_str(raw.get()).map_err(|_| {
            err(
                Some(line),
                "a station must be an object with keys robot_tx … sensor_qz".into(),
            )
        })?;
        out.stations
            .push(station_from_object(&object, layout, &columns).map_err(|m| err(Some(line), m))?);
        out.lines.push(line);
        out.last_line = line;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";

    /// Worked examples, one per controller convention: a rotation of 90° about base z, then one
    /// whose axis and angle are known in closed form.
    #[test]
    fn vendor_conventions() {
        let rz90 = nalgebra::Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let close = |t: &Transform, r: &nalgebra::Matrix3<f64>, p: [f64; 3]| {
            assert!((t.rotation - r).abs().max() < 1e-15, "{}", t.rotation);
            assert!((t.translation - Vector3::from(p)).norm() < 1e-15, "{}", t.translation);
        };
        let h = std::f64::consts::FRAC_PI_2;
        close(
            &RobotFormat::Ur.pose(&[0.1, 0.2, 0.3, 0.0, 0.0, h]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        close(
            &RobotFormat::Kuka.pose(&[100.0, 200.0, 300.0, 90.0, 0.0, 0.0]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        let s = 0.5f64.sqrt();
        close(
            &RobotFormat::Abb.pose(&[100.0, 200.0, 300.0, s, 0.0, 0.0, s]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        close(
            &RobotFormat::Fanuc.pose(&[100.0, 200.0, 300.0, 0.0, 0.0, 90.0]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        // KUKA A, B, C = 0, 90, 0 is a quarter turn about y; FANUC W, P, R = 90, 0, 0 one about x.
        let ry90 = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
        let rx90 = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        close(
            &RobotFormat::Kuka.pose(&[0.0, 0.0, 0.0, 0.0, 90.0, 0.0]).unwrap(),
            &ry90,
            [0.0; 3],
        );
        close(
            &RobotFormat::Fanuc.pose(&[0.0, 0.0, 0.0, 90.0, 0.0, 0.0]).unwrap(),
            &rx90,
            [0.0; 3],
        );
        // Order matters: KUKA (A, B, C) = (90, 90, 0) is Rz(90)·Ry(90), not Ry(90)·Rz(90).
        close(
            &RobotFormat::Kuka.pose(&[0.0, 0.0, 0.0, 90.0, 90.0, 0.0]).unwrap(),
            &(rz90 * ry90),
            [0.0; 3],
        );
        // UR: the rotation vector (1, 1, 1)·(2π/3)/√3 is the cyclic permutation x → y → z.
        let a = 2.0 * std::f64::consts::PI / 3.0 / 3f64.sqrt();
        let cyclic = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        close(
            &RobotFormat::Ur.pose(&[0.0, 0.0, 0.0, a, a, a]).unwrap(),
            &cyclic,
            [0.0; 3],
        );
        assert!(
            RobotFormat::Abb
                .pose(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
                .unwrap_err()
                .contains("robot_q1")
        );
    }

    #[test]
    fn yaml_stations_and_their_lines() {
        let station = |tx: &str| {
            format!(
                "- robot_tx: {tx}\n  robot_ty: 0\n  robot_tz: 0\n  robot_qw: 1\n  robot_qx: 0\n  robot_qy: 0\n  robot_qz: 0\n  \
                 sensor_tx: 0\n  sensor_ty: 0\n  sensor_tz: 0\n  sensor_qw: 1\n  sensor_qx: 0\n  sensor_qy: 0\n  sensor_qz: 0\n"
            )
        };
        let text = format!("# comment\n{}{}", station("0.1"), station("0.2"));
        let f = parse_yaml("f.yaml", &text, &Layout::CORE).unwrap();
        assert_eq!(f.lines, vec![2, 16]);
        assert_eq!(f.stations[1].base_T_gripper.translation.x, 0.2);
        let wrapped = format!(
            "stations:\n{}",
            station("0.1").lines().map(|l| format!("  {l}\n")).collect::<String>()
        );
        assert_eq!(parse_yaml("f.yaml", &wrapped, &Layout::CORE).unwrap().lines, vec![2]);
        let bad = format!("{}{}", station("0.1"), station("abc"));
        assert_eq!(
            parse_yaml("f.yaml", &bad, &Layout::CORE).unwrap_err().to_string(),
            "f.yaml:15: column robot_tx: 'abc' is not a number"
        );
        let syntax = parse_yaml("f.yaml", "- robot_tx: [1, 2\n", &Layout::CORE).unwrap_err();
        assert!(
            syntax.to_string().starts_with("f.yaml:") && syntax.to_string().contains("not a station list"),
            "{syntax}"
        );
        assert!(
            parse_yaml("f.yaml", "42\n", &Layout::CORE)
                .unwrap_err()
                .to_string()
                .starts_with("f.yaml:1: not a station list")
        );
    }

    #[test]
    fn generic_rotation_layouts() {
        assert_eq!(
            RotationSpec::parse("euler-zyx-intrinsic"),
            Ok(RotationSpec::Euler {
                axes: [2, 1, 0],
                intrinsic: true
            })
        );
        assert_eq!(
            RotationSpec::parse("euler-zxz-extrinsic"),
            Ok(RotationSpec::Euler {
                axes: [2, 0, 2],
                intrinsic: false
            })
        );
        for bad in [
            "euler-zzx-intrinsic",
            "euler-zy-intrinsic",
            "euler-zyx",
            "euler-abc-intrinsic",
            "quat",
            "",
        ] {
            assert!(RotationSpec::parse(bad).is_err(), "{bad}");
        }
        // Intrinsic z-y-x equals extrinsic x-y-z with the angles reversed.
        let spec = |rotation| PoseSpec {
            rotation,
            millimetres: false,
            degrees: true,
        };
        let a = spec(RotationSpec::parse("euler-zyx-intrinsic").unwrap())
            .pose("robot", &[0.0, 0.0, 0.0, 30.0, 20.0, 10.0])
            .unwrap();
        let b = spec(RotationSpec::parse("euler-xyz-extrinsic").unwrap())
            .pose("robot", &[0.0, 0.0, 0.0, 10.0, 20.0, 30.0])
            .unwrap();
        assert!((a.rotation - b.rotation).abs().max() < 1e-15);
        // Matrices must be rotations, and a 4×4 must end in 0 0 0 1.
        let m3 = spec(RotationSpec::Matrix3);
        let err = m3
            .pose("sensor", &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0])
            .unwrap_err();
        assert!(
            err.contains("sensor rotation columns are not a rotation matrix") && err.contains("determinant"),
            "{err}"
        );
        let m4 = PoseSpec {
            rotation: RotationSpec::Matrix4,
            millimetres: true,
            degrees: false,
        };
        let mut v = [
            1.0, 0.0, 0.0, 100.0, 0.0, 1.0, 0.0, 200.0, 0.0, 0.0, 1.0, 300.0, 0.0, 0.0, 0.0, 1.0,
        ];
        assert_eq!(m4.pose("robot", &v).unwrap().translation, Vector3::new(0.1, 0.2, 0.3));
        v[15] = 2.0;
        assert!(m4.pose("robot", &v).unwrap_err().contains("bottom row"));
        let xyzw = PoseSpec {
            rotation: RotationSpec::Ordered { xyzw: true },
            millimetres: false,
            degrees: false,
        };
        let s = 0.5f64.sqrt();
        let q = xyzw.pose("robot", &[0.0, 0.0, 0.0, 0.0, 0.0, s, s]).unwrap();
        assert!(
            (q.rotation - nalgebra::Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0))
                .abs()
                .max()
                < 1e-15
        );
    }

    #[test]
    fn columns_in_any_order_and_extra_ignored() {
        let text = "note,sensor_qz,sensor_qy,sensor_qx,sensor_qw,sensor_tz,sensor_ty,sensor_tx,robot_qz,robot_qy,robot_qx,robot_qw,robot_tz,robot_ty,robot_tx\n\
                    a,0,0,0,1,3,2,1,0,0,0,1,0.3,0.2,0.1\n";
        let f = parse_csv("f.csv", text, &Layout::CORE).unwrap();
        assert_eq!(f.lines, vec![2]);
        assert_eq!(f.stations[0].base_T_gripper.translation, Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(f.stations[0].sensor_T_target.translation, Vector3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn line_numbers_count_comments_and_blank_lines() {
        let text = format!("# comment\n{HEADER}\n\n0,0,0,1,0,0,0,0,0,0,1,0,0,0\n0,0,0,1,0,0,0,0,0,0,1,0,nan,0\n");
        let e = parse_csv("f.csv", &text, &Layout::CORE).unwrap_err();
        assert_eq!(e.to_string(), "f.csv:5: column sensor_qy: 'nan' is not a finite number");
    }

    #[test]
    fn json_lines_point_at_the_station() {
        let text = "[\n {\"robot_tx\":0,\"robot_ty\":0,\"robot_tz\":0,\"robot_qw\":1,\"robot_qx\":0,\"robot_qy\":0,\"robot_qz\":0,\n  \"sensor_tx\":0,\"sensor_ty\":0,\"sensor_tz\":0,\"sensor_qw\":1,\"sensor_qx\":0,\"sensor_qy\":0,\"sensor_qz\":0},\n {\"robot_tx\":0}\n]";
        let e = parse_json("f.json", text, &Layout::CORE).unwrap_err();
        assert_eq!(e.to_string(), "f.json:4: missing key 'robot_ty'");
        let wrapped = format!(
            "{{\"stations\": {}}}",
            text[..text.rfind(',').unwrap()].to_string() + "]"
        );
        assert_eq!(parse_json("f.json", &wrapped, &Layout::CORE).unwrap().lines, vec![2]);
    }
}
