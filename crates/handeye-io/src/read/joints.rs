//! Station files whose robot columns are joint values: one column per joint, `joint_1` …
//! `joint_n` or the joints' own names, turned into `base_T_gripper` by forward kinematics.

use super::document::{json_rows, yaml_rows};
use super::station_file::{Columns, JointLimitWarning, Rows, read_text};
use super::table::{csv_rows, joined_rows};
use crate::error::{InputError, PoseError, Reason};
use crate::kinematics::{JointLayout, Kinematics, generic_joint_columns};
use crate::layout::PoseSpec;
use handeye::kinematics::{Chain, JointKind, looks_like_degrees};
use handeye::{PoseSide, Station, Transform};

/// How a reader reads joint columns (and, when `sensor` is given, the sensor's pose columns).
struct JointColumns<'a> {
    chain: &'a Chain,
    sensor: Option<PoseSpec>,
    degrees: bool,
    millimetres: bool,
}

impl<'a> JointColumns<'a> {
    fn new(chain: &'a Chain, sensor: Option<PoseSpec>, joints: &JointLayout) -> Self {
        Self {
            chain,
            sensor,
            degrees: joints.degrees,
            millimetres: joints.millimetres,
        }
    }
}

/// Whether a column looks meant as a joint's: named like one, or like the generic ones.
fn looks_like_a_joint(column: &str) -> bool {
    let c = column.to_ascii_lowercase();
    c.starts_with("joint") || c.ends_with("joint") || c.contains("_joint")
}

impl Columns for JointColumns<'_> {
    type Row = (Vec<f64>, Option<Transform>);

    fn robot_names(&self, available: &[String]) -> Result<Vec<String>, Reason> {
        let named: Vec<String> = self.chain.joint_names().iter().map(|s| s.to_string()).collect();
        let generic = generic_joint_columns(named.len());
        // Sets, not lists: a chain of 100,000 joints made these checks quadratic.
        let present: std::collections::HashSet<&str> = available.iter().map(String::as_str).collect();
        let has = |c: &String| present.contains(c.as_str());
        // A joint column beyond the chain (`joint_7` of a six-joint arm) is a file for another
        // robot, or a chain cut short: refused, not ignored.
        let chosen = if named.iter().all(has) {
            Some(&named)
        } else if generic.iter().all(has) {
            Some(&generic)
        } else {
            None
        };
        let outside = |names: &[String]| {
            let names: std::collections::HashSet<&str> = names.iter().map(String::as_str).collect();
            available
                .iter()
                .find(|c| looks_like_a_joint(c) && !names.contains(c.as_str()))
                .cloned()
        };
        let unknown = match chosen {
            Some(names) => outside(names),
            None => outside(&[named.clone(), generic.clone()].concat()),
        };
        if let Some(column) = unknown {
            return Err(Reason::UnknownJoint { column, joints: named });
        }
        if let Some(names) = chosen {
            return Ok(names.clone());
        }
        // The missing column of whichever naming the file mostly uses.
        let present = |names: &[String]| names.iter().filter(|c| has(c)).count();
        let names = if present(&generic) > present(&named) {
            &generic
        } else {
            &named
        };
        let column = names.iter().find(|c| !has(c)).cloned().unwrap_or_default();
        Err(Reason::MissingJointColumn { column, joints: named })
    }

    fn sensor_names(&self) -> Vec<String> {
        self.sensor.map(|s| s.columns(PoseSide::Sensor)).unwrap_or_default()
    }

    fn row(&self, values: &[f64]) -> Result<Self::Row, PoseError> {
        let n = self.chain.joints.len();
        let joints =
            joint_values(self.chain, &values[..n], self.degrees, self.millimetres).map_err(|reason| PoseError {
                side: PoseSide::Robot,
                reason,
            })?;
        let sensor = match self.sensor {
            Some(spec) => Some(spec.pose(PoseSide::Sensor, &values[n..]).map_err(|reason| PoseError {
                side: PoseSide::Sensor,
                reason,
            })?),
            None => None,
        };
        Ok((joints, sensor))
    }
}

/// One station's joint values in radians and metres, in chain order, from the values as written
/// (revolute ones in degrees when `degrees`, prismatic ones in millimetres when `millimetres`); a
/// value beyond any joint's range (±[`MAX_ANGLE_RAD`](crate::MAX_ANGLE_RAD) rad,
/// ±[`MAX_TRANSLATION_M`](handeye::MAX_TRANSLATION_M) m) is refused.
pub fn joint_values(chain: &Chain, written: &[f64], degrees: bool, millimetres: bool) -> Result<Vec<f64>, Reason> {
    chain
        .joints
        .iter()
        .zip(written)
        .map(|(j, &v)| {
            let (value, limit) = match j.kind {
                JointKind::Revolute if degrees => (v.to_radians(), crate::MAX_ANGLE_RAD),
                JointKind::Prismatic if millimetres => (v * 1e-3, handeye::MAX_TRANSLATION_M),
                JointKind::Prismatic => (v, handeye::MAX_TRANSLATION_M),
                _ => (v, crate::MAX_ANGLE_RAD),
            };
            if value.abs() > limit {
                return Err(Reason::JointOutOfRange {
                    joint: j.name.clone(),
                    value,
                });
            }
            Ok(value)
        })
        .collect()
}

/// The refusal of joint values (radians declared) that look like degrees, with the first station
/// (0-based) that shows it; `None` when they do not.
pub fn degrees_refusal<'a>(chain: &Chain, rows: impl IntoIterator<Item = &'a [f64]>) -> Option<(usize, Reason)> {
    looks_like_degrees(chain, rows).map(|found| {
        (
            found.first_station,
            Reason::LooksLikeDegrees {
                beyond_a_turn: found.beyond_a_turn,
                revolute_values: found.revolute_values,
                largest: found.largest,
            },
        )
    })
}

/// A station file's joint values, and its sensor poses when read with them.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFile {
    /// The file as the user named it.
    pub file: String,
    /// The kinematics used.
    pub kinematics: Kinematics,
    /// Each station's joint values (radians, metres), in chain order.
    pub joints: Vec<Vec<f64>>,
    /// Each station's sensor pose, when the sensor columns were read.
    pub sensor: Vec<Option<Transform>>,
    /// The 1-based line of each station.
    pub lines: Vec<usize>,
    /// The last line that holds data.
    pub last_line: usize,
    /// Angles were given in degrees (for messages).
    pub degrees: bool,
}

impl JointFile {
    /// `base_T_gripper` of every station.
    pub fn robot_poses(&self) -> Vec<Transform> {
        self.joints
            .iter()
            // Rows were read with one value per joint, each finite.
            .map(|q| {
                self.kinematics
                    .chain
                    .base_t_tip(q)
                    .unwrap_or_else(|_| Transform::identity())
            })
            .collect()
    }

    /// Every joint value outside its limits.
    pub fn limit_warnings(&self) -> Vec<JointLimitWarning> {
        let chain = &self.kinematics.chain;
        self.joints
            .iter()
            .enumerate()
            .flat_map(|(i, q)| {
                chain.outside_limits(q).into_iter().map(move |o| JointLimitWarning {
                    file: self.file.clone(),
                    line: self.lines[i],
                    station: i,
                    joint: chain.joints[o.joint].name.clone(),
                    kind: chain.joints[o.joint].kind,
                    value: o.value,
                    limits: o.limits,
                    degrees: self.degrees,
                })
            })
            .collect()
    }

    /// The stations, when the sensor poses were read.
    pub fn stations(&self) -> Vec<Station> {
        self.robot_poses()
            .into_iter()
            .zip(&self.sensor)
            .filter_map(|(robot, sensor)| {
                Some(Station {
                    base_T_gripper: robot,
                    sensor_T_target: (*sensor)?,
                })
            })
            .collect()
    }
}

/// Where a joint file's rows are: the file, and the sensor's columns (in it, or in a second file
/// joined to it) when they are to be read.
pub(super) struct JointSource<'a> {
    pub(super) file: &'a std::path::Path,
    pub(super) sensor: Option<PoseSpec>,
    pub(super) sensor_file: Option<&'a std::path::Path>,
    pub(super) join: &'a super::station_file::Join,
    pub(super) names: &'a super::station_file::ColumnNames,
}

/// Reads the joint values of `source`, and its sensor poses when it names their columns, by `joints`.
pub(super) fn read_joint_rows(source: &JointSource<'_>, joints: &JointLayout) -> Result<JointFile, InputError> {
    let kinematics = joints.load()?;
    let joint_columns = JointColumns::new(&kinematics.chain, source.sensor, joints);
    let reader = super::station_file::Renamed {
        inner: &joint_columns,
        names: source.names,
    };
    let rows: Rows<(Vec<f64>, Option<Transform>)> = match (source.sensor_file, source.sensor) {
        (Some(sensor), Some(_)) => joined_rows(source.file, sensor, &reader, source.join)?,
        _ => {
            let (file, text) = read_text(source.file)?;
            let ext = source
                .file
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .unwrap_or_default();
            match ext.as_str() {
                "yaml" | "yml" => yaml_rows(&file, &text, &reader)?,
                "json" => json_rows(&file, &text, &reader)?,
                _ => csv_rows(&file, &text, &reader)?,
            }
        }
    };
    finish(rows, kinematics, joints.degrees)
}

/// The joint file of rows read, refused when angles declared as radians look like degrees.
fn finish(
    rows: Rows<(Vec<f64>, Option<Transform>)>,
    kinematics: Kinematics,
    degrees: bool,
) -> Result<JointFile, InputError> {
    let mut file = JointFile {
        file: rows.file,
        joints: vec![],
        sensor: vec![],
        lines: rows.lines,
        last_line: rows.last_line,
        degrees,
        kinematics,
    };
    for (q, s) in rows.rows {
        file.joints.push(q);
        file.sensor.push(s);
    }
    if !degrees
        && let Some((station, reason)) = degrees_refusal(&file.kinematics.chain, file.joints.iter().map(Vec::as_slice))
    {
        return Err(InputError {
            side: Some(PoseSide::Robot),
            ..InputError::new(&file.file, file.lines.get(station).copied(), reason)
        });
    }
    Ok(file)
}

/// The robot poses and pictures of a station file with an `image` column whose robot columns are
/// joints (CSV).
pub(super) fn joint_image_stations(
    path: &std::path::Path,
    joints: &JointLayout,
    need_image: bool,
    names: &super::station_file::ColumnNames,
) -> Result<super::table::ImageStationFile, InputError> {
    let kinematics = joints.load()?;
    let joint_columns = JointColumns::new(&kinematics.chain, None, joints);
    let reader = super::station_file::Renamed {
        inner: &joint_columns,
        names,
    };
    let (file, text) = read_text(path)?;
    let (rows, images) = super::table::image_rows(&file, &text, &reader, need_image)?;
    let read = finish(rows, kinematics, joints.degrees)?;
    Ok(super::table::ImageStationFile {
        robot: read.robot_poses(),
        images,
        joint_warnings: read.limit_warnings(),
        file: read.file,
        lines: read.lines,
    })
}
