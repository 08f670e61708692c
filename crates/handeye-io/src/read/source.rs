//! Where stations come from: one file read by its extension, or two joined.

use super::document::{json_rows, parse_json, parse_yaml, yaml_rows};
use super::joints::{JointFile, JointSource};
use super::station_file::{ColumnNames, Join, Renamed, StationFile, read_text};
use super::table::{ImageStationFile, csv_rows, joined_rows, parse_csv, parse_image_csv};
use crate::error::{InputError, Reason};
use crate::kinematics::{JointLayout, KinematicsSpec};
use crate::layout::Layout;
use std::path::{Path, PathBuf};

/// Where stations come from and how their columns are written.
#[derive(Debug, Clone, PartialEq)]
pub struct StationSource {
    /// The station file, or the robot file when there is a sensor file.
    pub file: PathBuf,
    /// How the columns are written.
    pub layout: Layout,
    /// Sensor poses from this CSV file instead; `file` then holds the robot poses.
    pub sensor_file: Option<PathBuf>,
    /// How robot and sensor rows pair up when they are in two files.
    pub join: Join,
    /// The robot columns hold joint values, read so, instead of poses.
    pub joints: Option<JointLayout>,
    /// The folder of the pictures (runs from pictures): the `image` column's names are found in it,
    /// or, without that column, its pictures are the stations', in the order of their file names.
    pub pictures: Option<PathBuf>,
    /// Columns the file names otherwise.
    pub columns: ColumnNames,
}

impl StationSource {
    /// The core layout from one file.
    pub fn file(file: impl Into<PathBuf>) -> Self {
        Self {
            file: file.into(),
            layout: Layout::CORE,
            sensor_file: None,
            join: Join::Row,
            joints: None,
            pictures: None,
            columns: ColumnNames::default(),
        }
    }

    /// The frames the robot's poses are given between, when the source says which robot: a
    /// kinematic chain's base and tip, or a UR controller's `base` and `tool0`.
    pub fn robot_frames(&self) -> Option<crate::RobotFrames> {
        if let Some(joints) = &self.joints {
            let chain = joints.load().ok()?.chain;
            return Some(crate::RobotFrames {
                base: chain.base_frame,
                gripper: chain.tip_frame,
            });
        }
        match self.layout.robot_format {
            crate::RobotFormat::Ur => Some(crate::RobotFrames {
                base: "base".into(),
                gripper: "tool0".into(),
            }),
            _ => None,
        }
    }

    /// Reads the stations.
    pub fn read(&self) -> Result<StationFile, InputError> {
        if let Some(joints) = &self.joints {
            let read = read_joint_file(self, joints, true)?;
            return Ok(StationFile {
                stations: read.stations(),
                joint_warnings: read.limit_warnings(),
                file: read.file,
                lines: read.lines,
                last_line: read.last_line,
            });
        }
        let columns = Renamed {
            inner: &self.layout,
            names: &self.columns,
        };
        match &self.sensor_file {
            Some(sensor) => joined_rows(&self.file, sensor, &columns, &self.join).map(StationFile::from),
            None => {
                let (file, text) = read_text(&self.file)?;
                match extension(&self.file).as_str() {
                    "yaml" | "yml" => yaml_rows(&file, &text, &columns),
                    "json" => json_rows(&file, &text, &columns),
                    _ => csv_rows(&file, &text, &columns),
                }
                .map(StationFile::from)
            }
        }
    }
}

/// A file's extension, in lower case.
fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

/// Reads a station file: `.json`, `.yaml` or `.yml` by its extension, CSV otherwise.
pub fn read_stations(path: &Path, layout: &Layout) -> Result<StationFile, InputError> {
    let (file, text) = read_text(path)?;
    match extension(path).as_str() {
        "yaml" | "yml" => parse_yaml(&file, &text, layout),
        "json" => parse_json(&file, &text, layout),
        _ => parse_csv(&file, &text, layout),
    }
}

impl StationSource {
    /// Reads a CSV station file whose sensor poses are pictures: robot columns (poses, or joints)
    /// and `image`. A sensor file does not apply.
    pub fn read_images(&self) -> Result<ImageStationFile, InputError> {
        let extension = self
            .file
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if matches!(extension.as_str(), "json" | "yaml" | "yml") {
            return Err(InputError::new(
                self.file.display().to_string(),
                None,
                Reason::PicturesNotCsv { extension },
            ));
        }
        let need_image = self.pictures.is_none();
        let mut read = match &self.joints {
            Some(joints) => super::joints::joint_image_stations(&self.file, joints, need_image, &self.columns)?,
            None => {
                let (file, text) = read_text(&self.file)?;
                super::table::image_csv(&file, &text, &self.layout, need_image, &self.columns)?
            }
        };
        if let Some(folder) = &self.pictures
            && read.images.iter().all(String::is_empty)
        {
            read.images = paired_pictures(folder, &read)?;
        }
        Ok(read)
    }

    /// The folder the pictures are found in: the one named, else the station file's.
    pub fn picture_folder(&self) -> PathBuf {
        match &self.pictures {
            Some(folder) => folder.clone(),
            None => self.file.parent().map(Path::to_path_buf).unwrap_or_default(),
        }
    }
}

/// The extensions of the pictures a folder's listing takes.
const PICTURE_EXTENSIONS: [&str; 6] = ["png", "jpg", "jpeg", "bmp", "tif", "tiff"];

/// The pictures of `folder`, in natural order of their names (`img2` before `img10`), one for each
/// station of `read`: as many as there are stations, or an error that gives both counts.
fn paired_pictures(folder: &Path, read: &ImageStationFile) -> Result<Vec<String>, InputError> {
    let shown = folder.display().to_string();
    let entries = std::fs::read_dir(folder).map_err(|e| {
        InputError::new(
            &shown,
            None,
            Reason::CannotRead {
                error: format!("{e}; name the folder of the pictures"),
            },
        )
    })?;
    let mut names: Vec<String> = entries
        .filter_map(Result::ok)
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| e.file_name().into_string().ok())
        .filter(|n| {
            Path::new(n)
                .extension()
                .is_some_and(|x| PICTURE_EXTENSIONS.contains(&x.to_string_lossy().to_ascii_lowercase().as_str()))
        })
        .collect();
    names.sort_by(|a, b| natural_order(a, b));
    if names.len() != read.robot.len() {
        return Err(InputError::new(
            &read.file,
            None,
            Reason::PictureCount {
                stations: read.robot.len(),
                pictures: names.len(),
                folder: shown,
            },
        ));
    }
    Ok(names)
}

/// Names compared with their runs of digits as numbers: `img2.png` before `img10.png`.
fn natural_order(a: &str, b: &str) -> std::cmp::Ordering {
    fn parts(s: &str) -> Vec<(bool, String)> {
        let mut out: Vec<(bool, String)> = Vec::new();
        for c in s.chars() {
            let digit = c.is_ascii_digit();
            match out.last_mut() {
                Some((d, run)) if *d == digit => run.push(c),
                _ => out.push((digit, c.to_string())),
            }
        }
        out
    }
    let key = |(digit, run): &(bool, String)| {
        if *digit {
            let trimmed = run.trim_start_matches('0');
            (0, trimmed.len(), trimmed.to_string(), run.len())
        } else {
            (1, 0, run.to_lowercase(), 0)
        }
    };
    let (pa, pb) = (parts(a), parts(b));
    pa.iter().map(key).cmp(pb.iter().map(key)).then_with(|| a.cmp(b))
}

/// Reads a CSV station file whose sensor poses are pictures (robot columns and `image`).
pub fn read_image_stations(path: &Path, layout: &Layout) -> Result<ImageStationFile, InputError> {
    let (file, text) = read_text(path)?;
    parse_image_csv(&file, &text, layout)
}

/// Reads the robot poses of a CSV station file (its robot columns; an `image` column and sensor
/// columns may be there and are not needed): what `ik` turns into joint values.
pub fn read_robot_poses(path: &Path, layout: &Layout) -> Result<ImageStationFile, InputError> {
    let (file, text) = read_text(path)?;
    super::table::image_csv(&file, &text, layout, false, &ColumnNames::default())
}

/// Reads the joint values of `source` by `joints` (its file, or its robot file when the sensor poses
/// are in another), and the sensor poses with them when `with_sensor`. `source.joints` is not used:
/// `joints` says how to read them.
pub fn read_joint_file(
    source: &StationSource,
    joints: &JointLayout,
    with_sensor: bool,
) -> Result<JointFile, InputError> {
    super::joints::read_joint_rows(
        &JointSource {
            file: &source.file,
            sensor: with_sensor.then_some(source.layout.sensor),
            sensor_file: source.sensor_file.as_deref(),
            join: &source.join,
            names: &source.columns,
        },
        joints,
    )
}

/// [`read_joint_file`] with the sensor poses when the file has their columns, and without them when
/// it has none (what `fk` prints: robot columns, and the sensor's when there are any).
pub fn read_joint_file_with_any_sensor(source: &StationSource, joints: &JointLayout) -> Result<JointFile, InputError> {
    let sensor_missing = |e: &InputError| match &e.reason {
        Reason::MissingColumn { column, .. } | Reason::MissingKey { key: column } => column.starts_with("sensor_"),
        _ => false,
    };
    match read_joint_file(source, joints, true) {
        Err(e) if sensor_missing(&e) => read_joint_file(source, joints, false),
        other => other,
    }
}

/// The diagnosis of `stations` read from `source`: for joint angles, with the other unit and the
/// other DH convention tried too ([`joint_readings`]), so that a finding names the reading that
/// fits.
pub fn diagnose_source(
    source: &StationSource,
    stations: &[handeye::Station],
    setup: handeye::Setup,
) -> handeye::Diagnosis {
    let mut d = handeye::diagnose(stations, setup);
    let readings = joint_readings(source);
    if !readings.is_empty()
        && let Some(f) = handeye::joint_reading_mistake(stations, readings, setup)
    {
        d.findings.push(f);
    }
    d
}

/// The stations of a joint source read the other ways a joint recording is commonly mistaken: the
/// other angle unit, and for a DH table file the other convention; each with the mistake it would
/// undo. Readings that fail (values that cannot be the other unit) are left out. Empty for a source
/// of poses.
pub fn joint_readings(source: &StationSource) -> Vec<(handeye::Mistake, Vec<handeye::Station>)> {
    let Some(joints) = &source.joints else {
        return vec![];
    };
    let mut readings = vec![(
        handeye::Mistake::JointAngleUnit {
            degrees: !joints.degrees,
        },
        JointLayout {
            degrees: !joints.degrees,
            ..joints.clone()
        },
    )];
    let table_file = matches!(joints.kinematics, KinematicsSpec::File { .. });
    if let Some(table) = joints.load().ok().and_then(|k| k.table).filter(|_| table_file) {
        let other = table.convention.other();
        readings.push((
            handeye::Mistake::DhConvention {
                modified: other == handeye::kinematics::DhConvention::Modified,
            },
            JointLayout {
                dh_convention: Some(other),
                ..joints.clone()
            },
        ));
    }
    readings
        .into_iter()
        .filter_map(|(mistake, layout)| Some((mistake, read_joint_file(source, &layout, true).ok()?.stations())))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::natural_order;

    #[test]
    fn pictures_sort_as_people_number_them() {
        let mut names = vec![
            "img10.png",
            "img2.png",
            "IMG1.png",
            "img02.png",
            "b.png",
            "a10b.png",
            "a9b.png",
        ];
        names.sort_by(|a, b| natural_order(a, b));
        assert_eq!(
            names,
            [
                "a9b.png",
                "a10b.png",
                "b.png",
                "IMG1.png",
                "img2.png",
                "img02.png",
                "img10.png"
            ]
        );
    }
}
