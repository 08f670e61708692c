//! CSV station files: a header naming the columns (any order, extra columns ignored), one station per
//! row, `#` comment lines; and robot and sensor poses in two such files.

use super::station_file::{ColumnNames, Columns, Join, Renamed, Rows, StationFile, finite, read_text};
use crate::error::{InputError, Reason};
use crate::layout::Layout;
use handeye::PoseSide;
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// What separates a table's fields, told from its header line: commas unless the header has none;
/// then tabs, semicolons or spaces, whichever it has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Separator {
    Comma,
    Tab,
    Semicolon,
    Spaces,
}

impl Separator {
    fn of(header: &str) -> Separator {
        if header.contains(',') {
            Separator::Comma
        } else if header.contains('\t') {
            Separator::Tab
        } else if header.contains(';') {
            Separator::Semicolon
        } else if header.trim().contains(' ') {
            Separator::Spaces
        } else {
            Separator::Comma
        }
    }

    fn byte(self) -> u8 {
        match self {
            Separator::Tab => b'\t',
            Separator::Semicolon => b';',
            Separator::Spaces => b' ',
            Separator::Comma => b',',
        }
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
    fn err(&self, line: Option<usize>, reason: Reason) -> InputError {
        InputError::new(&self.file, line, reason)
    }

    /// Reads CSV text: a header naming the columns, then rows of as many fields. Lines starting
    /// with `#` are comments; they and blank lines are skipped.
    fn read(file: &str, text: &str) -> Result<Table, InputError> {
        let err = |line: Option<usize>, reason| InputError::new(file, line, reason);
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // The rows are picked out here, each with its line, and only they reach the CSV reader: its
        // own line and byte counts skip comment lines and count `\r\n` apart, and were wrong after
        // either. So each data line is one record, and a record's index gives its line.
        let mut data = String::with_capacity(text.len());
        let mut line_of_record = Vec::new();
        // Lines end at `\n`, `\r\n` or a lone `\r` (old Mac files), as the CSV reader ends records.
        let lines = text
            .split('\n')
            .flat_map(|l| l.strip_suffix('\r').unwrap_or(l).split('\r'));
        for (i, line) in lines.enumerate() {
            let trimmed = line.trim_start();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            data.push_str(line);
            data.push('\n');
            line_of_record.push(i + 1);
        }
        let Some(&header_line) = line_of_record.first() else {
            return Err(err(Some(1), Reason::EmptyFile));
        };
        let line_at = |record: u64| line_of_record.get(record as usize).copied();
        let separator = Separator::of(data.lines().next().unwrap_or_default());
        if separator == Separator::Spaces {
            // A run of spaces is one separator, as UR's RTDE recorder and most space-separated
            // exports write them.
            data = data
                .lines()
                .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" ") + "\n")
                .collect();
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .delimiter(separator.byte())
            .trim(csv::Trim::All)
            .from_reader(data.as_bytes());
        let headers = reader
            .headers()
            .map_err(|e| err(Some(header_line), Reason::Header { error: e.to_string() }))?
            .clone();
        if headers.is_empty() || headers.iter().all(str::is_empty) {
            return Err(err(Some(header_line), Reason::EmptyFile));
        }
        let mut rows = Vec::new();
        for (k, record) in reader.records().enumerate() {
            // Record 0 is the header.
            let line = line_at(k as u64 + 1);
            let record = record.map_err(|e| err(line, Reason::Row { error: e.to_string() }))?;
            if record.iter().any(|f| f.contains('\n')) {
                return Err(err(
                    line,
                    Reason::Row {
                        error: "a quoted field runs over more than one line".into(),
                    },
                ));
            }
            rows.push((line.unwrap_or(header_line), record.iter().map(str::to_string).collect()));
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
                Reason::MissingColumn {
                    column: name.to_string(),
                    header: self.headers.clone(),
                },
            )),
            _ => Err(self.err(
                Some(self.header_line),
                Reason::DuplicateColumn {
                    column: name.to_string(),
                },
            )),
        }
    }

    fn columns(&self, names: &[String]) -> Result<Vec<usize>, InputError> {
        // Each header's positions, found once: a column at a time is quadratic in a wide header
        // (a chain of 100,000 joints).
        let mut positions: std::collections::HashMap<&str, Vec<usize>> = std::collections::HashMap::new();
        for (i, h) in self.headers.iter().enumerate() {
            positions.entry(h.as_str()).or_default().push(i);
        }
        names
            .iter()
            .map(|c| match positions.get(c.as_str()).map(Vec::as_slice) {
                Some([i]) => Ok(*i),
                _ => self.column(c),
            })
            .collect()
    }

    /// The first row with a different number of fields than the header, as an error. Checked after
    /// the columns, so that a header missing a column is reported as that.
    fn check_shape(&self) -> Result<(), InputError> {
        match self.rows.iter().find(|(_, r)| r.len() != self.headers.len()) {
            Some((line, r)) => Err(self.err(
                Some(*line),
                Reason::FieldCount {
                    fields: r.len(),
                    header: self.headers.len(),
                },
            )),
            None => Ok(()),
        }
    }

    fn last_line(&self) -> usize {
        self.rows.last().map_or(self.header_line, |r| r.0)
    }

    /// The numbers of one row in the given columns, or the first field's error (on that side).
    fn values(
        &self,
        (line, row): &(usize, Vec<String>),
        index: &[usize],
        names: &[String],
        side: impl Fn(usize) -> PoseSide,
    ) -> Result<Vec<f64>, InputError> {
        index
            .iter()
            .zip(names)
            .enumerate()
            .map(|(k, (&i, c))| {
                finite(&row[i], c).map_err(|reason| InputError {
                    side: Some(side(k)),
                    ..self.err(Some(*line), reason)
                })
            })
            .collect()
    }
}

/// Parses CSV text: a header naming the columns (any order, extra columns ignored), one station per row.
/// Lines starting with `#` are comments.
pub fn parse_csv(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    csv_rows(file, text, layout).map(StationFile::from)
}

/// Rows of a CSV text read by `columns`.
pub(crate) fn csv_rows<C: Columns>(file: &str, text: &str, columns: &C) -> Result<Rows<C::Row>, InputError> {
    let table = Table::read(file, text)?;
    let robot = columns
        .robot_names(&table.headers)
        .map_err(|reason| table.err(Some(table.header_line), reason))?;
    let robot_count = robot.len();
    let names = [robot, columns.sensor_names()].concat();
    let index = table.columns(&names)?;
    table.check_shape()?;
    let mut out = Rows::empty(file, table.last_line());
    let side = |k: usize| {
        if k < robot_count {
            PoseSide::Robot
        } else {
            PoseSide::Sensor
        }
    };
    for row in &table.rows {
        let values = table.values(row, &index, &names, side)?;
        let read = columns
            .row(&values)
            .map_err(|pose| InputError::in_pose(file, Some(row.0), pose))?;
        out.push(read, row.0);
    }
    Ok(out)
}

/// Reads robot poses and sensor poses from two CSV files and joins them into stations. Errors name
/// the file and line they are in; station lines are the robot file's.
pub fn read_joined(robot: &Path, sensor: &Path, layout: &Layout, join: &Join) -> Result<StationFile, InputError> {
    joined_rows(robot, sensor, layout, join).map(StationFile::from)
}

/// Rows of two CSV files, the robot's and the sensor's, joined and read by `columns`.
pub(crate) fn joined_rows<C: Columns>(
    robot: &Path,
    sensor: &Path,
    columns: &C,
    join: &Join,
) -> Result<Rows<C::Row>, InputError> {
    let read = |p: &Path| read_text(p).and_then(|(file, text)| Table::read(&file, &text));
    let (rt, st) = (read(robot)?, read(sensor)?);
    let robot_cols = columns
        .robot_names(&rt.headers)
        .map_err(|reason| rt.err(Some(rt.header_line), reason))?;
    let sensor_cols = columns.sensor_names();
    let ri = rt.columns(&robot_cols)?;
    let si = st.columns(&sensor_cols)?;
    rt.check_shape()?;
    st.check_shape()?;
    let pairs: Vec<(usize, usize)> = match join {
        Join::Row => {
            if rt.rows.len() != st.rows.len() {
                return Err(st.err(
                    Some(st.last_line()),
                    Reason::RowCounts {
                        sensor_rows: st.rows.len(),
                        robot_rows: rt.rows.len(),
                        robot_file: rt.file.clone(),
                    },
                ));
            }
            (0..rt.rows.len()).map(|k| (k, k)).collect()
        }
        Join::Column(name) => {
            let (rc, sc) = (rt.column(name)?, st.column(name)?);
            let duplicate = |t: &Table, line: usize, id: &str| {
                t.err(
                    Some(line),
                    Reason::DuplicateId {
                        column: name.clone(),
                        id: id.to_string(),
                    },
                )
            };
            let unmatched = |t: &Table, line: usize, id: &str, other: &Table| {
                t.err(
                    Some(line),
                    Reason::UnmatchedId {
                        column: name.clone(),
                        id: id.to_string(),
                        other_file: other.file.as_str().into(),
                    },
                )
            };
            let mut by_id = HashMap::new();
            for (k, (line, row)) in st.rows.iter().enumerate() {
                if by_id.insert(row[sc].clone(), k).is_some() {
                    return Err(duplicate(&st, *line, &row[sc]));
                }
            }
            let mut seen = HashSet::new();
            let mut pairs = Vec::new();
            for (k, (line, row)) in rt.rows.iter().enumerate() {
                let id = &row[rc];
                if !seen.insert(id.clone()) {
                    return Err(duplicate(&rt, *line, id));
                }
                let Some(&j) = by_id.get(id) else {
                    return Err(unmatched(&rt, *line, id, &st));
                };
                pairs.push((k, j));
            }
            if let Some((line, row)) = st.rows.iter().find(|(_, row)| !seen.contains(&row[sc])) {
                return Err(unmatched(&st, *line, &row[sc], &rt));
            }
            pairs
        }
    };
    let mut out = Rows::empty(&rt.file, rt.last_line());
    for (k, j) in pairs {
        let (robot_row, sensor_row) = (&rt.rows[k], &st.rows[j]);
        let mut values = rt.values(robot_row, &ri, &robot_cols, |_| PoseSide::Robot)?;
        values.extend(st.values(sensor_row, &si, &sensor_cols, |_| PoseSide::Sensor)?);
        // The pose a problem is in says which file, and so which line, it belongs to.
        let read = columns.row(&values).map_err(|pose| {
            let (table, line) = match pose.side {
                PoseSide::Robot => (&rt, robot_row.0),
                PoseSide::Sensor => (&st, sensor_row.0),
            };
            InputError::in_pose(&table.file, Some(line), pose)
        })?;
        out.push(read, robot_row.0);
    }
    Ok(out)
}

/// The column that names a station's picture, relative to the station file.
pub const IMAGE_COLUMN: &str = "image";

/// Robot poses and the picture taken at each, read from a CSV station file with an `image` column.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageStationFile {
    /// The file as the user named it.
    pub file: String,
    /// `base_T_gripper` of each station, in file order.
    pub robot: Vec<handeye::Transform>,
    /// Each station's picture as written in the file.
    pub images: Vec<String>,
    /// The 1-based line of each station.
    pub lines: Vec<usize>,
    /// Joint values outside their limits, when the robot columns are joints.
    pub joint_warnings: Vec<super::station_file::JointLimitWarning>,
}

/// Parses a CSV station file whose sensor poses are pictures: the layout's robot columns and
/// [`IMAGE_COLUMN`]; `sensor_*` columns are not needed (and ignored if present).
pub fn parse_image_csv(file: &str, text: &str, layout: &Layout) -> Result<ImageStationFile, InputError> {
    image_csv(file, text, layout, true, &ColumnNames::default())
}

/// [`parse_image_csv`], the `image` column optional unless `need_image` (each name then empty), and
/// columns read under the names `names` gives them.
pub(crate) fn image_csv(
    file: &str,
    text: &str,
    layout: &Layout,
    need_image: bool,
    names: &ColumnNames,
) -> Result<ImageStationFile, InputError> {
    let columns = Renamed {
        inner: &RobotOnly(layout),
        names,
    };
    let (rows, images) = image_rows(file, text, &columns, need_image)?;
    Ok(ImageStationFile {
        file: rows.file,
        robot: rows.rows,
        images,
        lines: rows.lines,
        joint_warnings: vec![],
    })
}

/// A layout's robot columns alone.
struct RobotOnly<'a>(&'a Layout);

impl Columns for RobotOnly<'_> {
    type Row = handeye::Transform;
    fn robot_names(&self, _: &[String]) -> Result<Vec<String>, Reason> {
        Ok(self.0.robot_columns())
    }
    fn sensor_names(&self) -> Vec<String> {
        vec![]
    }
    fn row(&self, values: &[f64]) -> Result<handeye::Transform, crate::error::PoseError> {
        self.0.robot_pose(values)
    }
}

/// Rows of a CSV text read by `columns`, and each row's [`IMAGE_COLUMN`].
pub(crate) fn image_rows<C: Columns>(
    file: &str,
    text: &str,
    columns: &C,
    need_image: bool,
) -> Result<(Rows<C::Row>, Vec<String>), InputError> {
    let table = Table::read(file, text)?;
    let names = columns
        .robot_names(&table.headers)
        .map_err(|reason| table.err(Some(table.header_line), reason))?;
    let index = table.columns(&names)?;
    let image = match table.column(IMAGE_COLUMN) {
        Ok(i) => Some(i),
        Err(_) if !need_image && !table.headers.iter().any(|h| h == IMAGE_COLUMN) => None,
        Err(e) => return Err(e),
    };
    table.check_shape()?;
    let mut out = Rows::empty(file, table.last_line());
    let mut images = Vec::with_capacity(table.rows.len());
    for row in &table.rows {
        let values = table.values(row, &index, &names, |_| PoseSide::Robot)?;
        let read = columns
            .row(&values)
            .map_err(|pose| InputError::in_pose(file, Some(row.0), pose))?;
        let Some(image) = image else {
            out.push(read, row.0);
            images.push(String::new());
            continue;
        };
        let name = row.1[image].trim();
        if name.is_empty() {
            return Err(InputError::new(
                file,
                Some(row.0),
                Reason::EmptyField {
                    column: IMAGE_COLUMN.into(),
                },
            ));
        }
        out.push(read, row.0);
        images.push(name.to_string());
    }
    Ok((out, images))
}

/// The numbers of the named columns of a CSV table (extra columns ignored), each row with its line:
/// the columns a command reads beside a station file's own (a touch test's `corner` and `touch_*`).
pub fn read_number_columns(file: &str, text: &str, names: &[&str]) -> Result<Vec<(usize, Vec<f64>)>, InputError> {
    let table = Table::read(file, text)?;
    let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    let index = table.columns(&names)?;
    table.check_shape()?;
    table
        .rows
        .iter()
        .map(|(line, row)| {
            index
                .iter()
                .zip(&names)
                .map(|(&i, c)| finite(&row[i], c).map_err(|reason| table.err(Some(*line), reason)))
                .collect::<Result<Vec<f64>, InputError>>()
                .map(|v| (*line, v))
        })
        .collect()
}
