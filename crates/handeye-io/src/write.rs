//! Stations written in the core CSV layout, as `handeye simulate` prints them, and station files
//! with an `image` column, as `simulate --images` and `detect` write them.

use crate::layout::COLUMNS;
use handeye::Station;

/// The stations as CSV: the header of [`COLUMNS`], then one row per station, translations in metres,
/// quaternions w x y z with w ≥ 0, every number as Rust prints it (shortest round-trip form).
pub fn stations_csv(stations: &[Station]) -> String {
    let mut csv = COLUMNS.join(",");
    csv.push('\n');
    for s in stations {
        let mut fields = Vec::with_capacity(COLUMNS.len());
        for t in [&s.base_T_gripper, &s.sensor_T_target] {
            fields.extend(t.translation.iter().copied());
            fields.extend(t.quaternion_wxyz());
        }
        csv.push_str(&fields.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        csv.push('\n');
    }
    csv
}

/// Robot poses as a controller writes them: `format`'s columns (UR's translation in mm when
/// `millimetres`), followed by the core sensor columns of `sensor` when there are some for every
/// pose (what `handeye fk --robot-format` prints, to compare with the pendant).
pub fn robot_format_csv(
    format: crate::RobotFormat,
    millimetres: bool,
    poses: &[handeye::Transform],
    sensor: Option<&[handeye::Transform]>,
) -> String {
    let mut header: Vec<&str> = format.columns().to_vec();
    if sensor.is_some() {
        header.extend(&COLUMNS[7..]);
    }
    let mut csv = header.join(",");
    csv.push('\n');
    for (k, t) in poses.iter().enumerate() {
        let mut fields = format.values(t, millimetres);
        if let Some(s) = sensor.and_then(|s| s.get(k)) {
            fields.extend(s.translation.iter().copied());
            fields.extend(s.quaternion_wxyz());
        }
        csv.push_str(&fields.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        csv.push('\n');
    }
    csv
}

/// Robot poses alone as CSV, in the core layout's robot columns (what `handeye fk` prints when the
/// joint file has no sensor columns).
pub fn robot_poses_csv(poses: &[handeye::Transform]) -> String {
    let mut csv = COLUMNS[..7].join(",");
    csv.push('\n');
    for t in poses {
        let fields: Vec<f64> = t.translation.iter().copied().chain(t.quaternion_wxyz()).collect();
        csv.push_str(&fields.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        csv.push('\n');
    }
    csv
}

/// Stations with pictures as CSV: the robot columns of [`COLUMNS`], the sensor columns when each
/// row has a sensor pose, and `image`, the picture's name (quoted when it holds a comma, a quote or
/// a line break, as CSV quotes).
pub fn picture_stations_csv<'a>(rows: impl IntoIterator<Item = PictureRow<'a>>) -> String {
    let rows: Vec<PictureRow> = rows.into_iter().collect();
    let with_sensor = !rows.is_empty() && rows.iter().all(|r| r.sensor_t_target.is_some());
    let columns = if with_sensor { &COLUMNS[..] } else { &COLUMNS[..7] };
    let mut csv = columns.join(",") + ",image\n";
    for r in rows {
        let mut fields: Vec<String> = vec![];
        let sensor = r.sensor_t_target.filter(|_| with_sensor);
        for t in std::iter::once(r.base_t_gripper).chain(sensor) {
            fields.extend(t.translation.iter().map(f64::to_string));
            fields.extend(t.quaternion_wxyz().iter().map(f64::to_string));
        }
        fields.push(csv_field(r.image));
        csv.push_str(&(fields.join(",") + "\n"));
    }
    csv
}

/// One row of [`picture_stations_csv`].
#[derive(Debug, Clone, Copy)]
pub struct PictureRow<'a> {
    /// The robot pose.
    pub base_t_gripper: &'a handeye::Transform,
    /// The board's pose in the picture, when it was found.
    pub sensor_t_target: Option<&'a handeye::Transform>,
    /// The picture, as the station file names it.
    pub image: &'a str,
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Layout, parse_csv};
    use handeye::Transform;
    use nalgebra::Vector3;

    /// What is written reads back to the same stations.
    #[test]
    fn written_stations_read_back() {
        let t = Transform::from_quaternion(Vector3::new(0.1, -0.2, 0.3), [0.5, 0.5, -0.5, 0.5]).unwrap();
        let stations = vec![
            Station {
                base_T_gripper: t,
                sensor_T_target: t.inverse(),
            };
            3
        ];
        let text = stations_csv(&stations);
        let back = parse_csv("s.csv", &text, &Layout::CORE).unwrap();
        assert_eq!(back.lines, vec![2, 3, 4]);
        for (a, b) in back.stations.iter().zip(&stations) {
            assert!(
                (a.base_T_gripper.to_matrix() - b.base_T_gripper.to_matrix())
                    .abs()
                    .max()
                    < 1e-15
            );
            assert!(
                (a.sensor_T_target.to_matrix() - b.sensor_T_target.to_matrix())
                    .abs()
                    .max()
                    < 1e-15
            );
        }
    }

    /// Stations with pictures read back by our reader, and their names by the csv crate's.
    #[test]
    fn picture_stations_read_back() {
        let t = Transform::from_quaternion(Vector3::new(0.1, -0.2, 0.3), [0.5, 0.5, -0.5, 0.5]).unwrap();
        let u = t.inverse();
        // No line break: the reader refuses a field over two lines (its errors name one line), and
        // the names written are the reader's or `stationNNN.png`.
        let names = ["a.png", "with,comma \"and quote\".png", "b.png"];
        let rows = |sensor: Option<&Transform>| {
            picture_stations_csv(names.iter().map(|image| PictureRow {
                base_t_gripper: &t,
                sensor_t_target: sensor,
                image,
            }))
        };
        for (text, columns) in [(rows(None), 8), (rows(Some(&u)), 15)] {
            let mut reader = csv::Reader::from_reader(text.as_bytes());
            assert_eq!(reader.headers().unwrap().len(), columns);
            let images: Vec<String> = reader.records().map(|r| r.unwrap()[columns - 1].to_string()).collect();
            assert_eq!(images, names);
            let back = crate::parse_image_csv("s.csv", &text, &Layout::CORE).unwrap();
            assert_eq!(back.images, names);
            for r in &back.robot {
                assert!((r.to_matrix() - t.to_matrix()).abs().max() < 1e-15);
            }
        }
        let text = rows(Some(&u));
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let first = reader.records().next().unwrap().unwrap();
        let sensor: Vec<f64> = (7..14).map(|k| first[k].parse().unwrap()).collect();
        let back = Transform::from_quaternion(
            Vector3::new(sensor[0], sensor[1], sensor[2]),
            [sensor[3], sensor[4], sensor[5], sensor[6]],
        )
        .unwrap();
        assert!((back.to_matrix() - u.to_matrix()).abs().max() < 1e-15);
    }
}
