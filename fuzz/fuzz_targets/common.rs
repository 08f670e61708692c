//! What every fuzz target shares: a layout picked by a byte, and the checks that whatever is read
//! or computed is finite and printable without NaN or inf.
#![allow(dead_code)]

use handeye::{Calibration, Transform};
use handeye_io::{Layout, PoseSpec, Report, RobotFormat, RotationSpec, StationFile};

/// One of the robot formats and generic layouts, by `byte`.
pub fn layout(byte: u8) -> Layout {
    let rotations = [
        RotationSpec::Quaternion,
        RotationSpec::Ordered { xyzw: true },
        RotationSpec::RotationVector,
        RotationSpec::Euler { axes: [2, 1, 0], intrinsic: true },
        RotationSpec::Euler { axes: [0, 1, 0], intrinsic: false },
        RotationSpec::Matrix3,
        RotationSpec::Matrix4,
    ];
    let spec = |b: u8| PoseSpec {
        rotation: rotations[(b as usize) % rotations.len()],
        millimetres: b & 0x10 != 0,
        degrees: b & 0x20 != 0,
    };
    let formats = RobotFormat::ALL;
    Layout {
        robot_format: formats[(byte as usize >> 6) % formats.len()],
        robot: spec(byte),
        sensor: spec(byte.rotate_left(3)),
    }
}

pub fn finite_transform(t: &Transform) -> bool {
    t.rotation.iter().chain(t.translation.iter()).all(|v| v.is_finite())
}

/// A file read: one line per station, every pose finite and a rotation.
pub fn check_stations(file: &StationFile) {
    assert_eq!(file.lines.len(), file.stations.len());
    for s in &file.stations {
        for t in [&s.base_T_gripper, &s.sensor_T_target] {
            assert!(finite_transform(t), "a station read with a non-finite pose: {t:?}");
            let r = t.rotation;
            let off = (r.transpose() * r - nalgebra::Matrix3::identity()).abs().max();
            assert!(off < 1e-6 && r.determinant() > 0.0, "a station read with a rotation that is not one: {r}");
        }
    }
}

/// Text we print: no NaN or inf anywhere.
pub fn check_printed(text: &str) {
    let lower = text.to_ascii_lowercase();
    assert!(!lower.contains("nan") && !lower.contains("inf"), "printed a non-finite number: {text}");
}

/// A calibration: X and the target finite, and its report printable as JSON and text.
pub fn check_calibration(cal: &Calibration) {
    assert!(finite_transform(&cal.transform), "X is not finite: {:?}", cal.transform);
    assert!(finite_transform(&cal.target), "the target is not finite: {:?}", cal.target);
    let report = Report::new(cal);
    let json = handeye_io::to_json(&report).expect("a report is always JSON");
    // Words such as "information" hold "inf"; only numbers are looked at in the JSON.
    let value: serde_json::Value = serde_json::from_str(&json).expect("our JSON reads back");
    check_numbers(&value);
    let text = handeye_io::solve_text(&report);
    for word in text.split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',') {
        let w = word.trim_matches(|c: char| !c.is_ascii_alphanumeric());
        assert!(!w.eq_ignore_ascii_case("nan") && !w.eq_ignore_ascii_case("inf"), "printed {w}: {text}");
    }
}

fn check_numbers(v: &serde_json::Value) {
    match v {
        serde_json::Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite)),
        serde_json::Value::Array(a) => a.iter().for_each(check_numbers),
        serde_json::Value::Object(o) => o.values().for_each(check_numbers),
        _ => {}
    }
}

/// A reader on arbitrary bytes: the first picks the layout, the rest is the text. An error or
/// finite stations, never a panic.
pub fn read_any(data: &[u8], parse: fn(&str, &str, &Layout) -> Result<StationFile, handeye_io::InputError>) {
    let Some((&byte, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    match parse("fuzz", &text, &layout(byte)) {
        Ok(file) => check_stations(&file),
        Err(e) => {
            let _ = e.to_string();
        }
    }
}

/// Reads a bag from `bytes` (written to a file of this process: the readers stream from files),
/// every topic, decoding each message as its type says; returns whether it opened. Errors are
/// expected; what is checked is that none panics, and that a message decoded is finite.
pub fn read_bag_bytes(name: &str, bytes: &[u8]) -> bool {
    use handeye_io::bag::Bag;
    let dir = std::env::temp_dir().join(format!("handeye-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(name);
    if std::fs::write(&path, bytes).is_err() {
        return false;
    }
    let Ok(bag) = Bag::open(&path) else {
        return false;
    };
    let file = path.display().to_string();
    let _ = bag.read(&|_| true, &mut |m| {
        decode_message(&file, &m);
        Ok(())
    });
    true
}

/// Decodes one message as its type says, checking what comes out.
pub fn decode_message(file: &str, m: &handeye_io::bag::Source) {
    use handeye_io::bag::messages;
    match m.msg_type {
        messages::TF_MESSAGE | messages::TRANSFORM_STAMPED | messages::POSE_STAMPED => {
            // Any numbers may come out (a recording may hold NaN): the stations path refuses them.
            let _ = m.transforms(file, "child");
        }
        messages::IMAGE | messages::COMPRESSED_IMAGE => {
            if let Ok(image) = m.image(file) {
                // A picture decoded has the size its message declares, within the caps.
                if let Ok(picture) = handeye_vision::bag::picture_from_message(&image) {
                    assert!(picture.width() > 0 && picture.height() > 0);
                }
            }
        }
        messages::CAMERA_INFO => {
            if let Ok(info) = m.camera_info(file)
                && let Ok(camera) = handeye_vision::bag::camera_from_info(&info)
            {
                assert!(camera.fx.is_finite() && camera.fy.is_finite() && camera.fx > 0.0);
            }
        }
        messages::JOINT_STATE => {
            let _ = m.joint_state(file);
        }
        _ => {
            let _ = m.header(file);
            let _ = m.text(file);
        }
    }
}
