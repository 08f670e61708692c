//! JSON and YAML station files: a list of objects keyed like the CSV columns, or that list under
//! `stations`. A station's line is where its object starts.

use super::station_file::{Columns, LineIndex, Rows, StationFile, finite};
use super::strict;
use crate::error::{Document, InputError, Reason};
use crate::layout::Layout;
use handeye::PoseSide;
use serde_json::value::RawValue;

/// A row from one JSON or YAML object keyed by the columns' names, the first `robot_count` of them
/// the robot's.
fn row_from_object<C: Columns>(
    object: &serde_json::Map<String, serde_json::Value>,
    reader: &C,
    columns: &[String],
    robot_count: usize,
) -> Result<C::Row, (PoseSide, Reason)> {
    let mut values = vec![0.0; columns.len()];
    for (k, name) in columns.iter().enumerate() {
        let side = if k < robot_count {
            PoseSide::Robot
        } else {
            PoseSide::Sensor
        };
        let key = || name.clone();
        values[k] = match object.get(name.as_str()) {
            None => return Err((side, Reason::MissingKey { key: key() })),
            Some(serde_json::Value::Number(n)) => n.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                (
                    side,
                    Reason::KeyNotFinite {
                        key: key(),
                        value: n.to_string(),
                    },
                )
            })?,
            Some(serde_json::Value::String(s)) => finite(s, name).map_err(|r| (side, r))?,
            Some(other) => {
                return Err((
                    side,
                    Reason::KeyNotANumber {
                        key: key(),
                        value: other.to_string(),
                    },
                ));
            }
        };
    }
    reader.row(&values).map_err(|pose| (pose.side, pose.reason))
}

/// The columns to read and how many are the robot's, named from the first station's keys (at
/// `line`, station `i`) and kept in `columns` for the rest.
fn named<'c, C: Columns>(
    columns: &'c mut Option<(Vec<String>, usize)>,
    reader: &C,
    first: &serde_json::Map<String, serde_json::Value>,
    file: &str,
    line: usize,
    i: usize,
) -> Result<&'c (Vec<String>, usize), InputError> {
    let named = match columns.take() {
        Some(named) => named,
        None => {
            let available: Vec<String> = first.keys().cloned().collect();
            let robot = reader
                .robot_names(&available)
                .map_err(|r| in_station(file, line, i, r))?;
            let count = robot.len();
            ([robot, reader.sensor_names()].concat(), count)
        }
    };
    Ok(columns.insert(named))
}

fn located(file: &str, line: usize, station: usize, (side, reason): (PoseSide, Reason)) -> InputError {
    InputError {
        side: Some(side),
        ..in_station(file, line, station, reason)
    }
}

/// A problem of one station of a list, at its line.
fn in_station(file: &str, line: usize, station: usize, reason: Reason) -> InputError {
    InputError {
        station: u32::try_from(station).ok(),
        ..InputError::new(file, Some(line), reason)
    }
}

/// Parses YAML text: a list of mappings with the layout's columns as keys, or `stations:` holding one.
/// A station's line is the line of its `- ` item.
pub fn parse_yaml(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    yaml_rows(file, text, layout).map(StationFile::from)
}

/// The largest YAML station file read, bytes. Its parser holds the whole document's events and
/// values at once, about 15 times the text (a 200 MB file took 3.1 GB), where JSON and CSV are read
/// a station at a time.
pub(crate) const MAX_YAML_BYTES: u64 = 64 << 20;

/// Rows of a YAML text read by `reader`.
pub(crate) fn yaml_rows<C: Columns>(file: &str, text: &str, reader: &C) -> Result<Rows<C::Row>, InputError> {
    if text.len() as u64 > MAX_YAML_BYTES {
        return Err(InputError::new(
            file,
            None,
            Reason::YamlTooLarge {
                max_mib: MAX_YAML_BYTES >> 20,
            },
        ));
    }
    crate::check_yaml_nesting(text).map_err(|e| InputError::new(file, Some(e.line), Reason::TooDeep))?;
    let mut columns = None;
    let not_a_list = |line: Option<usize>, error: Option<String>| {
        InputError::new(
            file,
            line,
            Reason::NotAStationList {
                document: Document::Yaml,
                error,
            },
        )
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
    let doc = strict::yaml(text).map_err(|(e, duplicate)| match duplicate {
        Some(key) => {
            let (line, station) = second_mention(text, &key, &item_lines);
            InputError {
                station: station.and_then(|k| u32::try_from(k).ok()),
                ..InputError::new(file, line, Reason::DuplicateKey { key })
            }
        }
        None => not_a_list(e.location().map(|l| l.line()), Some(e.to_string())),
    })?;

    let items = match doc {
        serde_json::Value::Array(a) => a,
        serde_json::Value::Object(mut o) => match o.remove("stations") {
            Some(serde_json::Value::Array(a)) => a,
            _ => return Err(not_a_list(Some(1), None)),
        },
        _ => return Err(not_a_list(Some(1), None)),
    };
    let mut out = Rows::empty(file, 1);
    for (i, item) in items.iter().enumerate() {
        let line = item_lines.get(i).copied().unwrap_or(out.last_line);
        let object = item.as_object().ok_or_else(|| {
            in_station(
                file,
                line,
                i,
                Reason::StationNotAnObject {
                    document: Document::Yaml,
                },
            )
        })?;
        let (names, robot_count) = named(&mut columns, reader, object, file, line, i)?;
        let row = row_from_object(object, reader, names, *robot_count).map_err(|e| located(file, line, i, e))?;
        out.push(row, line);
        out.last_line = line;
    }
    Ok(out)
}

/// The line where `key` is written a second time within one item of a YAML list, and that item's
/// index (the parser places the error at the document, not at the key).
fn second_mention(text: &str, key: &str, item_lines: &[usize]) -> (Option<usize>, Option<usize>) {
    // The item of the latest mention (None: before the first item).
    let mut seen: Option<Option<usize>> = None;
    for (i, l) in text.lines().enumerate() {
        let line = i + 1;
        let item = item_lines.partition_point(|&s| s <= line).checked_sub(1);
        // Each mention on the line: at its start (after `- `) as a block mapping writes it, or after
        // `{` or `,` as a flow mapping does.
        let mentions = [key.to_string(), format!("\"{key}\""), format!("'{key}'")]
            .iter()
            .map(|k| {
                l.match_indices(k.as_str())
                    .filter(|(at, k)| {
                        let before = l[..*at].trim_end();
                        let starts = before.is_empty() || before.ends_with(['{', ',', '-']);
                        starts && l[at + k.len()..].trim_start().starts_with(':')
                    })
                    .count()
            })
            .sum::<usize>();
        for _ in 0..mentions {
            if seen == Some(item) {
                return (Some(line), item);
            }
            seen = Some(item);
        }
    }
    (None, None)
}

/// Parses JSON text: an array of objects with the layout's columns as keys, or `{"stations": [...]}`.
pub fn parse_json(file: &str, text: &str, layout: &Layout) -> Result<StationFile, InputError> {
    json_rows(file, text, layout).map(StationFile::from)
}

/// Rows of a JSON text read by `reader`.
pub(crate) fn json_rows<C: Columns>(file: &str, text: &str, reader: &C) -> Result<Rows<C::Row>, InputError> {
    let mut columns = None;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines = LineIndex::new(text);
    let line_of = |raw: &RawValue| lines.line((raw.get().as_ptr() as usize).saturating_sub(text.as_ptr() as usize));
    #[derive(serde::Deserialize)]
    struct Wrapped<'a> {
        #[serde(borrow)]
        stations: Vec<&'a RawValue>,
    }
    let shape_error = |e: serde_json::Error| {
        let line = (e.line() > 0).then_some(e.line());
        InputError::new(
            file,
            line,
            Reason::NotAStationList {
                document: Document::Json,
                error: Some(e.to_string()),
            },
        )
    };
    let items: Vec<&RawValue> = if text.trim_start().starts_with('{') {
        serde_json::from_str::<Wrapped>(text).map_err(shape_error)?.stations
    } else {
        serde_json::from_str(text).map_err(shape_error)?
    };
    let mut out = Rows::empty(file, 1);
    for (i, raw) in items.into_iter().enumerate() {
        let line = line_of(raw);
        let not_an_object = || {
            in_station(
                file,
                line,
                i,
                Reason::StationNotAnObject {
                    document: Document::Json,
                },
            )
        };
        let object = match strict::json(raw.get()) {
            Ok(serde_json::Value::Object(o)) => o,
            Ok(_) => return Err(not_an_object()),
            // The error's line counts from the station's first line.
            Err((e, Some(key))) => {
                return Err(in_station(
                    file,
                    line + e.line().max(1) - 1,
                    i,
                    Reason::DuplicateKey { key },
                ));
            }
            Err(_) => return Err(not_an_object()),
        };
        let (names, robot_count) = named(&mut columns, reader, &object, file, line, i)?;
        let row = row_from_object(&object, reader, names, *robot_count).map_err(|e| located(file, line, i, e))?;
        out.push(row, line);
        out.last_line = line;
    }
    Ok(out)
}
