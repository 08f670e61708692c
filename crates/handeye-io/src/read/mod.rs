//! Stations from files: CSV (one station per row, columns by name), JSON and YAML (a list of objects
//! keyed like the columns), or robot and sensor poses in two CSV files joined by row or by an id
//! column. Every error names the file and line.

mod calibration;
mod document;
mod joints;
pub(crate) mod nesting;
mod source;
pub(crate) mod station_file;
mod strict;
mod table;

pub use calibration::{SavedCalibration, parse_calibration, read_calibration};
pub use document::{parse_json, parse_yaml};
pub use joints::{JointFile, degrees_refusal, joint_values};
pub use source::{
    StationSource, diagnose_source, joint_readings, read_image_stations, read_joint_file,
    read_joint_file_with_any_sensor, read_robot_poses, read_stations,
};
pub use station_file::{
    ColumnNames, InputKind, Join, JointLimitWarning, StationFile, read_input_bytes, read_input_text,
};
pub use table::{IMAGE_COLUMN, ImageStationFile, parse_csv, parse_image_csv, read_joined, read_number_columns};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Layout, Reason};
    use nalgebra::Vector3;

    const HEADER: &str = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";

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
            "f.yaml:15: station 2: column robot_tx: 'abc' is not a number"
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
        assert_eq!(e.to_string(), "f.json:4: station 2: missing key 'robot_ty'");
        let wrapped = format!(
            "{{\"stations\": {}}}",
            text[..text.rfind(',').unwrap()].to_string() + "]"
        );
        assert_eq!(parse_json("f.json", &wrapped, &Layout::CORE).unwrap().lines, vec![2]);
    }

    /// Errors carry their side as data: a bad sensor field is on the sensor side.
    #[test]
    fn errors_carry_their_side() {
        let text = format!("{HEADER}\n0,0,0,1,0,0,0,0,0,0,1,0,x,0\n");
        let e = parse_csv("f.csv", &text, &Layout::CORE).unwrap_err();
        assert_eq!((e.line, e.side), (Some(2), Some(handeye::PoseSide::Sensor)));
        assert!(matches!(&e.reason, Reason::NotANumber { column, text } if column == "sensor_qy" && text == "x"));
        let text = format!("{HEADER}\n0,0,0,1,0.5,0,0,0,0,0,1,0,0,0\n");
        let e = parse_csv("f.csv", &text, &Layout::CORE).unwrap_err();
        assert_eq!(e.side, Some(handeye::PoseSide::Robot));
        assert!(
            e.to_string()
                .starts_with("f.csv:2: robot quaternion (robot_qw, robot_qx, robot_qy, robot_qz): quaternion has norm"),
            "{e}"
        );
    }

    /// A calibration's refusal is placed at the station it names, or at the file.
    #[test]
    fn refusals_are_located() {
        let text = format!("# c\n{HEADER}\n0,0,0,1,0,0,0,0,0,0,1,0,0,0\n0,0,0,1,0,0,0,0,0,0,1,0,0,0\n");
        let f = parse_csv("f.csv", &text, &Layout::CORE).unwrap();
        let bad = f.locate(handeye::HandEyeError::NonFinite {
            station: 1,
            side: handeye::PoseSide::Sensor,
        });
        assert_eq!(
            bad.to_string(),
            "f.csv:4: station 1: sensor pose contains a non-finite number"
        );
        let few = f.locate(handeye::HandEyeError::TooFewStations { got: 2, need: 3 });
        assert_eq!(
            few.to_string(),
            "f.csv:4: only 2 stations; at least 3 are needed (two motions with non-parallel rotation axes)"
        );
    }
}
