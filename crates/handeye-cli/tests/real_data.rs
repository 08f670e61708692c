//! Real recorded runs shipped in `tests/data` (see each SOURCE.md for provenance and conventions).
//! The CSVs there were written by `tests/data/convert.py`; these tests check them against the original
//! files first, with nalgebra's own quaternion conversion, so the script is not trusted.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use assert_cmd::Command;
use nalgebra::{Matrix3, Matrix4, Quaternion, Rotation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::PathBuf;

mod common;

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(path)
}

/// (robot, sensor) 4×4 matrices of each station in a shipped CSV.
fn csv_stations(path: &str) -> Vec<(Matrix4<f64>, Matrix4<f64>)> {
    let text = std::fs::read_to_string(data(path)).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    lines.next();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            let pose = |o: usize| {
                let q = UnitQuaternion::from_quaternion(Quaternion::new(v[o + 3], v[o + 4], v[o + 5], v[o + 6]));
                let mut m = Matrix4::identity();
                m.fixed_view_mut::<3, 3>(0, 0)
                    .copy_from(q.to_rotation_matrix().matrix());
                m.fixed_view_mut::<3, 1>(0, 3)
                    .copy_from(&Vector3::new(v[o], v[o + 1], v[o + 2]));
                m
            };
            (pose(0), pose(7))
        })
        .collect()
}

fn assert_same_stations(csv: &[(Matrix4<f64>, Matrix4<f64>)], source: &[(Matrix4<f64>, Matrix4<f64>)]) {
    assert_eq!(csv.len(), source.len());
    for (i, ((a, b), (c, d))) in csv.iter().zip(source).enumerate() {
        // The source rotations are orthonormal to about 1e-9 only; quaternions cannot carry that part.
        assert!(
            (a - c).abs().max() < 1e-7 && (b - d).abs().max() < 1e-7,
            "station {}",
            i + 1
        );
    }
}

fn solve(path: &str) -> Value {
    solve_as(path, "eye-to-hand")
}

fn solve_as(path: &str, setup: &str) -> Value {
    run(path, &["--setup", setup])
}

fn solve_as_method(path: &str, method: &str) -> Value {
    run(path, &["--setup", "eye-to-hand", "--method", method])
}

fn run(path: &str, args: &[&str]) -> Value {
    let out = Command::cargo_bin("handeye")
        .unwrap()
        .arg("solve")
        .arg(data(path))
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn rotation_of(v: &Value) -> Matrix3<f64> {
    let rows = v["matrix"].as_array().unwrap();
    Matrix3::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

fn translation_of(v: &Value) -> Vector3<f64> {
    Vector3::from_fn(|i, _| v["translation"][i].as_f64().unwrap())
}

/// Two reports' X agree entry by entry (an angle from acos near zero is itself only good to ~1e-8 rad).
fn assert_same_transform(got: &Value, want: &Value, tol: f64, label: &str) {
    let dr = (rotation_of(&got["transform"]) - rotation_of(&want["transform"]))
        .abs()
        .max();
    let dt = (translation_of(&got["transform"]) - translation_of(&want["transform"])).norm();
    assert!(dr < tol && dt < tol, "{label}: {dr:e} (rotation entries), {dt:e} m");
}

fn angle_deg(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    Rotation3::from_matrix_unchecked(a.transpose() * b).angle().to_degrees()
}

/// MoveIt Calibration's "EYE_TO_HAND from real data": base_T_camera t = (0.659, −0.249, 0.830),
/// Eigen eulerAngles(0,1,2) = (0.230, −2.540, 1.950), checked there to 1 % relative.
#[test]
fn moveit_eye_to_hand() {
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(data("moveit-eye-to-hand/pose_samples.json")).unwrap()).unwrap();
    let m4 = |v: &Value| Matrix4::from_fn(|i, j| v[i][j].as_f64().unwrap());
    let source: Vec<_> = json
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (m4(&s[0]), m4(&s[1])))
        .collect();
    assert_same_stations(&csv_stations("moveit-eye-to-hand/stations.csv"), &source);

    let got = solve("moveit-eye-to-hand/stations.csv");
    let t = translation_of(&got["transform"]);
    let t_ref = Vector3::new(0.659, -0.249, 0.830);
    assert!((t - t_ref).norm() <= 0.01 * t_ref.norm(), "t = {t:?}");
    // Eigen's intrinsic X-Y-Z: R = Rx(a) Ry(b) Rz(c).
    let (a, b, c) = (0.230, -2.540, 1.950);
    let r_ref = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), c);
    let off = angle_deg(&rotation_of(&got["transform"]), r_ref.matrix());
    // The reference is rounded to 0.01 rad per angle; OpenCV's methods land 0.32° from it.
    eprintln!(
        "moveit: t off {:.2} mm, rotation off {off:.3}°",
        (t - t_ref).norm() * 1e3
    );
    assert!(off < 1.0, "rotation {off:.3}° from the reference");
    // A clean dataset: object-in-eef consistency of a few mm (SOURCE.md: 4.3 mm mean, 0.2° max).
    let res = &got["residuals"];
    assert!(res["rms_translation_mm"].as_f64().unwrap() < 8.0, "{res}");
    assert!(res["rms_rotation_deg"].as_f64().unwrap() < 0.3, "{res}");
    assert!(
        got["diagnostics"]["warnings"].as_array().unwrap().is_empty(),
        "{}",
        got["diagnostics"]["warnings"]
    );
}

fn parse_opencv_yaml(text: &str) -> Vec<(String, Matrix4<f64>)> {
    let mut out = vec![];
    let mut rest = text;
    while let Some(tag) = rest.find(": !!opencv-matrix") {
        let name_start = rest[..tag].rfind('\n').map_or(0, |i| i + 1);
        let name = rest[name_start..tag].trim().to_string();
        let open = rest[tag..].find('[').unwrap() + tag;
        let close = rest[open..].find(']').unwrap() + open;
        let v: Vec<f64> = rest[open + 1..close]
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect();
        out.push((name, Matrix4::from_row_slice(&v)));
        rest = &rest[close..];
    }
    out
}

/// handeye_calib_camodocal's example: 42 noisy stations of an AR tag on the arm tip, one of them
/// (0-based 36) about 22° off. Reference ee_T_marker from camodocal; OpenCV's Park lands 7.9° / 20 mm
/// from it, so this is a robustness check, not a tight one.
#[test]
fn camodocal_eye_to_hand() {
    let text = std::fs::read_to_string(data("camodocal-eye-to-hand/TransformPairsInput.yml")).unwrap();
    let mats = parse_opencv_yaml(&text);
    let get = |name: String| mats.iter().find(|(n, _)| *n == name).unwrap().1;
    let source: Vec<_> = (0..42)
        .map(|i| (get(format!("T1_{i}")), get(format!("T2_{i}"))))
        .collect();
    assert_same_stations(&csv_stations("camodocal-eye-to-hand/stations.csv"), &source);

    let reference =
        parse_opencv_yaml(&std::fs::read_to_string(data("camodocal-eye-to-hand/CalibratedTransform.yml")).unwrap())[0]
            .1;
    let got = solve("camodocal-eye-to-hand/stations.csv");
    let target = &got["target"];
    assert_eq!(target["name"], "gripper_T_target");
    let r_ref: Matrix3<f64> = reference.fixed_view::<3, 3>(0, 0).into();
    let t_ref: Vector3<f64> = reference.fixed_view::<3, 1>(0, 3).into();
    let off_deg = angle_deg(&rotation_of(target), &r_ref);
    let off_mm = (translation_of(target) - t_ref).norm() * 1e3;
    eprintln!("camodocal: {off_deg:.2}° / {off_mm:.1} mm from the reference");
    assert!(
        off_deg < 10.0 && off_mm < 30.0,
        "{off_deg:.2}° / {off_mm:.1} mm from camodocal"
    );
    // The flipped tag pose stands out: station 37 (1-based) has the largest rotation residual.
    let per = got["residuals"]["stations"].as_array().unwrap();
    let worst = per
        .iter()
        .max_by(|a, b| {
            a["rotation_deg"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["rotation_deg"].as_f64().unwrap())
        })
        .unwrap();
    assert_eq!(worst["station"], 37, "{worst}");
    // The default method (ml) names it as an outlier and leaves it out.
    let outliers: Vec<&Value> = got["outliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| &o["station"])
        .collect();
    assert!(outliers.contains(&&Value::from(37)), "{outliers:?}");
    assert!(outliers.len() <= 4, "{outliers:?}");
    // And Lemma 4 is visibly broken for it: the solver says so.
    assert!(
        got["diagnostics"]["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["kind"] == "angle-mismatch"),
        "{}",
        got["diagnostics"]["warnings"]
    );
}

/// Both recordings are eye-to-hand; solved as eye-in-hand (the default) they must say so.
#[test]
fn the_default_setup_on_eye_to_hand_data_is_questioned() {
    for path in ["moveit-eye-to-hand/stations.csv", "camodocal-eye-to-hand/stations.csv"] {
        // Solved with the wrong setup the answer is undetermined, and refused, naming the setup.
        let out = Command::cargo_bin("handeye")
            .unwrap()
            .arg("solve")
            .arg(data(path))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "{path}: {err}");
        assert!(err.contains("(fix: --setup eye-to-hand)"), "{path}: {err}");
        let got = run(path, &["--setup", "eye-in-hand", "--allow-undetermined"]);
        let warnings = got["diagnostics"]["warnings"].as_array().unwrap();
        let w = warnings.iter().find(|w| w["kind"] == "setup-mismatch");
        assert!(
            w.is_some_and(|w| w["message"].as_str().unwrap().contains("eye-to-hand")),
            "{path}: {warnings:?}"
        );
    }
}

/// Every method on both recordings, within the same tolerances as the default method above.
#[test]
fn every_method_on_real_data() {
    let all = solve_as_method("moveit-eye-to-hand/stations.csv", "all");
    let items = all.as_array().unwrap();
    assert_eq!(items.len(), 9);
    let (a, b, c) = (0.230, -2.540, 1.950);
    let r_ref = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), c);
    let t_ref = Vector3::new(0.659, -0.249, 0.830);
    for item in items {
        let t = translation_of(&item["transform"]);
        let off = angle_deg(&rotation_of(&item["transform"]), r_ref.matrix());
        eprintln!(
            "moveit {}: {:.2} mm, {off:.3}°",
            item["method"],
            (t - t_ref).norm() * 1e3
        );
        assert!(
            (t - t_ref).norm() <= 0.01 * t_ref.norm() && off < 1.0,
            "{}: t = {t:?}, {off:.3}°",
            item["method"]
        );
    }
    let reference =
        parse_opencv_yaml(&std::fs::read_to_string(data("camodocal-eye-to-hand/CalibratedTransform.yml")).unwrap())[0]
            .1;
    let r_ref: Matrix3<f64> = reference.fixed_view::<3, 3>(0, 0).into();
    let t_ref: Vector3<f64> = reference.fixed_view::<3, 1>(0, 3).into();
    let all = solve_as_method("camodocal-eye-to-hand/stations.csv", "all");
    for item in all.as_array().unwrap() {
        let off_deg = angle_deg(&rotation_of(&item["target"]), &r_ref);
        let off_mm = (translation_of(&item["target"]) - t_ref).norm() * 1e3;
        eprintln!("camodocal {}: {off_deg:.2}° / {off_mm:.1} mm", item["method"]);
        assert!(
            off_deg < 10.0 && off_mm < 40.0,
            "{}: {off_deg:.2}° / {off_mm:.1} mm",
            item["method"]
        );
    }
}

/// The MoveIt recording rewritten in each controller's convention gives the same X as the core CSV.
#[test]
fn every_robot_format_gives_the_core_answer() {
    let stations = csv_stations("moveit-eye-to-hand/stations.csv");
    let core = solve("moveit-eye-to-hand/stations.csv");
    let dir = tempfile::TempDir::new().unwrap();
    let sensor_header = "sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    for format in ["ur", "kuka", "abb", "fanuc"] {
        let header = match format {
            "ur" => "robot_x,robot_y,robot_z,robot_rx,robot_ry,robot_rz",
            "kuka" => "robot_X,robot_Y,robot_Z,robot_A,robot_B,robot_C",
            "abb" => "robot_x,robot_y,robot_z,robot_q1,robot_q2,robot_q3,robot_q4",
            _ => "robot_X,robot_Y,robot_Z,robot_W,robot_P,robot_R",
        };
        let mut csv = format!("{header},{sensor_header}\n");
        for (robot, sensor) in &stations {
            let r = Rotation3::from_matrix_unchecked(robot.fixed_view::<3, 3>(0, 0).into_owned());
            let t: Vector3<f64> = robot.fixed_view::<3, 1>(0, 3).into();
            let (roll, pitch, yaw) = r.euler_angles();
            let q = UnitQuaternion::from_rotation_matrix(&r);
            let robot_fields: Vec<f64> = match format {
                "ur" => [t.as_slice(), r.scaled_axis().as_slice()].concat(),
                "kuka" => vec![
                    t.x * 1e3,
                    t.y * 1e3,
                    t.z * 1e3,
                    yaw.to_degrees(),
                    pitch.to_degrees(),
                    roll.to_degrees(),
                ],
                "abb" => vec![t.x * 1e3, t.y * 1e3, t.z * 1e3, q.w, q.i, q.j, q.k],
                _ => vec![
                    t.x * 1e3,
                    t.y * 1e3,
                    t.z * 1e3,
                    roll.to_degrees(),
                    pitch.to_degrees(),
                    yaw.to_degrees(),
                ],
            };
            let s = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                sensor.fixed_view::<3, 3>(0, 0).into_owned(),
            ));
            let sensor_fields = [sensor[(0, 3)], sensor[(1, 3)], sensor[(2, 3)], s.w, s.i, s.j, s.k];
            let all: Vec<String> = robot_fields.iter().chain(&sensor_fields).map(f64::to_string).collect();
            csv.push_str(&(all.join(",") + "\n"));
        }
        let path = dir.path().join(format!("{format}.csv"));
        std::fs::write(&path, csv).unwrap();
        let out = Command::cargo_bin("handeye")
            .unwrap()
            .arg("solve")
            .arg(&path)
            .args(["--setup", "eye-to-hand", "--format", "json", "--robot-format", format])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{format}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let got: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_same_transform(&got, &core, 1e-12, format);
    }
}

/// `handeye check`: every convention error injected into the MoveIt recording is named with the right
/// kind, and the recording as shipped raises none of them.
#[test]
fn check_names_each_injected_mistake() {
    let stations = csv_stations("moveit-eye-to-hand/stations.csv");
    let dir = tempfile::TempDir::new().unwrap();
    let header = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    let fields = |m: &Matrix4<f64>, xyzw: bool, scale: f64| -> Vec<String> {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            m.fixed_view::<3, 3>(0, 0).into_owned(),
        ));
        let t = [m[(0, 3)] * scale, m[(1, 3)] * scale, m[(2, 3)] * scale];
        let q = if xyzw {
            [q.i, q.j, q.k, q.w]
        } else {
            [q.w, q.i, q.j, q.k]
        };
        t.iter().chain(&q).map(f64::to_string).collect()
    };
    type Edit = fn(usize, &Matrix4<f64>, &Matrix4<f64>) -> (Matrix4<f64>, Matrix4<f64>);
    let write = |name: &str, robot_xyzw: bool, sensor_scale: f64, edit: Edit, swap: Option<(usize, usize)>| {
        let mut rows: Vec<(Matrix4<f64>, Matrix4<f64>)> =
            stations.iter().enumerate().map(|(i, (r, s))| edit(i, r, s)).collect();
        if let Some((a, b)) = swap {
            let (sa, sb) = (rows[a].1, rows[b].1);
            rows[a].1 = sb;
            rows[b].1 = sa;
        }
        let mut csv = format!("{header}\n");
        for (r, s) in &rows {
            let line = [fields(r, robot_xyzw, 1.0), fields(s, false, sensor_scale)]
                .concat()
                .join(",");
            csv.push_str(&(line + "\n"));
        }
        let path = dir.path().join(name);
        std::fs::write(&path, csv).unwrap();
        path
    };
    let same: Edit = |_, r, s| (*r, *s);
    let check = |path: &std::path::Path| -> Value {
        let out = Command::cargo_bin("handeye")
            .unwrap()
            .arg("check")
            .arg(path)
            .args(["--setup", "eye-to-hand", "--format", "json"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let kinds = common::finding_kinds;
    // As shipped: no convention or outlier finding.
    let clean = check(&write("clean.csv", false, 1.0, same, None));
    let conventions = [
        "unit-mismatch",
        "inverted-robot-poses",
        "inverted-sensor-poses",
        "quaternion-order",
        "outlier-stations",
    ];
    assert!(
        kinds(&clean).iter().all(|k| !conventions.contains(&k.as_str())),
        "{clean}"
    );
    assert_eq!(clean["verdict"], "ok", "{clean}");
    /// File name, robot quaternions as x y z w, sensor translation scale, pose edit, sensor poses to
    /// swap, the kind `check` must name.
    type Case<'a> = (&'a str, bool, f64, Edit, Option<(usize, usize)>, &'a str);
    let cases: [Case; 5] = [
        ("mm.csv", false, 1e3, same, None, "unit-mismatch"),
        (
            "inverted-robot.csv",
            false,
            1.0,
            |_, r, s| (r.try_inverse().unwrap(), *s),
            None,
            "inverted-robot-poses",
        ),
        // Eye-to-hand with sensor poses inverted reads exactly as eye-in-hand: the setup, the
        // commoner mistake, is named, with the inversion that reads the same.
        (
            "inverted-sensor.csv",
            false,
            1.0,
            |_, r, s| (*r, s.try_inverse().unwrap()),
            None,
            "setup-mismatch",
        ),
        ("xyzw.csv", true, 1.0, same, None, "quaternion-order"),
        ("swapped.csv", false, 1.0, same, Some((10, 30)), "outlier-stations"),
    ];
    for (name, xyzw, scale, edit, swap, kind) in cases {
        let got = check(&write(name, xyzw, scale, edit, swap));
        assert!(
            kinds(&got).contains(&kind.to_string()),
            "{name}: wanted {kind}, got {got}"
        );
        assert_ne!(got["verdict"], "ok", "{name}");
        // A mistake in the data is fixed by no further station, and the finding names the option
        // that fixes it when one does.
        if kind != "outlier-stations" {
            assert!(got["next_motion"].is_null(), "{name}: {got}");
        }
        let fix = |kind: &str| -> Vec<(String, String)> {
            let found = got["findings"]
                .as_array()
                .unwrap()
                .iter()
                .find(|f| f["kind"] == kind)
                .unwrap();
            found["fix"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| {
                    (
                        f["option"].as_str().unwrap().into(),
                        f["value"].as_str().unwrap().into(),
                    )
                })
                .collect()
        };
        let named = |option: &str, value: &str| vec![(option.to_string(), value.to_string())];
        match name {
            "mm.csv" => assert_eq!(fix(kind), named("sensor_units", "mm"), "{got}"),
            "inverted-sensor.csv" => {
                assert_eq!(fix(kind), named("setup", "eye-in-hand"), "{got}");
                let message = got["findings"][0]["message"].as_str().unwrap();
                assert!(
                    message.contains("sensor poses are inverted") && message.contains("(fix: --setup eye-in-hand)"),
                    "{message}"
                );
            }
            "xyzw.csv" => assert_eq!(fix(kind), named("robot_rotation", "quaternion-xyzw"), "{got}"),
            _ => {}
        }
        if kind == "outlier-stations" {
            let f = got["findings"]
                .as_array()
                .unwrap()
                .iter()
                .find(|f| f["kind"] == kind)
                .unwrap();
            let rows: Vec<u64> = f["stations"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| s.as_u64().unwrap())
                .collect();
            assert!(rows.contains(&11) && rows.contains(&31), "{rows:?}");
        }
    }
}

/// The MoveIt recording rewritten in each generic layout (units, angles, quaternion order, Euler
/// sequences spelled out, rotation vectors, 3×3 and 4×4 matrices) gives the core X.
#[test]
fn every_generic_layout_gives_the_core_answer() {
    let stations = csv_stations("moveit-eye-to-hand/stations.csv");
    let core = solve("moveit-eye-to-hand/stations.csv");
    let dir = tempfile::TempDir::new().unwrap();
    // (rotation layout, units, angles, column suffixes, values from (R, t in the file's unit))
    type Fields = fn(&Rotation3<f64>, Vector3<f64>, bool) -> Vec<f64>;
    let layouts: [(&str, &str, &str, &[&str], Fields); 6] = [
        (
            "rotvec",
            "mm",
            "deg",
            &["tx", "ty", "tz", "rx", "ry", "rz"],
            |r, t, deg| {
                let v = r.scaled_axis() * if deg { 180.0 / std::f64::consts::PI } else { 1.0 };
                vec![t.x, t.y, t.z, v.x, v.y, v.z]
            },
        ),
        (
            "euler-zyx-intrinsic",
            "m",
            "deg",
            &["tx", "ty", "tz", "a1", "a2", "a3"],
            |r, t, _| {
                let (roll, pitch, yaw) = r.euler_angles();
                vec![t.x, t.y, t.z, yaw.to_degrees(), pitch.to_degrees(), roll.to_degrees()]
            },
        ),
        (
            "euler-xyz-extrinsic",
            "mm",
            "rad",
            &["tx", "ty", "tz", "a1", "a2", "a3"],
            |r, t, _| {
                let (roll, pitch, yaw) = r.euler_angles();
                vec![t.x, t.y, t.z, roll, pitch, yaw]
            },
        ),
        (
            "quaternion-xyzw",
            "m",
            "rad",
            &["tx", "ty", "tz", "q1", "q2", "q3", "q4"],
            |r, t, _| {
                let q = UnitQuaternion::from_rotation_matrix(r);
                vec![t.x, t.y, t.z, q.i, q.j, q.k, q.w]
            },
        ),
        (
            "matrix3",
            "m",
            "rad",
            &[
                "tx", "ty", "tz", "r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33",
            ],
            |r, t, _| {
                let m = r.matrix();
                [t.x, t.y, t.z]
                    .into_iter()
                    .chain((0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])))
                    .collect()
            },
        ),
        (
            "matrix4",
            "mm",
            "rad",
            &[
                "m11", "m12", "m13", "m14", "m21", "m22", "m23", "m24", "m31", "m32", "m33", "m34", "m41", "m42",
                "m43", "m44",
            ],
            |r, t, _| {
                let mut m = Matrix4::identity();
                m.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
                m.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
                (0..4).flat_map(|i| (0..4).map(move |j| m[(i, j)])).collect()
            },
        ),
    ];
    for (rotation, units, angles, names, fields) in layouts {
        let header: Vec<String> = ["robot", "sensor"]
            .iter()
            .flat_map(|p| names.iter().map(move |n| format!("{p}_{n}")))
            .collect();
        let mut csv = header.join(",") + "\n";
        let scale = if units == "mm" { 1e3 } else { 1.0 };
        for (robot, sensor) in &stations {
            let mut row = Vec::new();
            for m in [robot, sensor] {
                let r = Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
                let t: Vector3<f64> = m.fixed_view::<3, 1>(0, 3).into_owned() * scale;
                row.extend(fields(&r, t, angles == "deg").iter().map(f64::to_string));
            }
            csv.push_str(&(row.join(",") + "\n"));
        }
        let path = dir.path().join(format!("{rotation}.csv"));
        std::fs::write(&path, csv).unwrap();
        let out = Command::cargo_bin("handeye")
            .unwrap()
            .arg("solve")
            .arg(&path)
            .args([
                "--setup",
                "eye-to-hand",
                "--format",
                "json",
                "--units",
                units,
                "--angles",
                angles,
            ])
            .args(["--robot-rotation", rotation, "--sensor-rotation", rotation])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{rotation}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let got: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_same_transform(&got, &core, 1e-10, rotation);
    }
}
