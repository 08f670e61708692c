//! Issue 12: robot poses from joint angles. The recording `ur5e-joints.csv` was made by
//! `make_joints.py` with Universal Robots' DH table multiplied out in numpy, so the X solved from
//! its joint columns checks our forward kinematics end to end; the rest are the mistakes users make
//! with joints, each refused or named.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use assert_cmd::Command;
use nalgebra::{Matrix4, Rotation3, Vector3};
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn handeye() -> Command {
    Command::cargo_bin("handeye").unwrap()
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/kinematics")
        .join(name)
}

fn joints() -> PathBuf {
    data("ur5e-joints.csv")
}

/// X as solved, a 4×4 from `--format json`.
fn solved(args: &[&str], file: &Path) -> Matrix4<f64> {
    let out = handeye()
        .arg("solve")
        .arg(file)
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m: Vec<f64> = v["transform"]["matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    Matrix4::from_row_slice(&m)
}

/// The truth `make_joints.py` states: translation (0.03, −0.05, 0.08), rpy (0.1, −0.2, 1.3).
fn truth() -> Matrix4<f64> {
    let r = Rotation3::from_euler_angles(0.1, -0.2, 1.3);
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
    m.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&Vector3::new(0.03, -0.05, 0.08));
    m
}

const MODEL: [&str; 5] = ["--robot-joints", "--robot-model", "ur5e", "--angles", "deg"];

#[test]
fn joint_angles_recover_x_exactly_by_every_kinematics() {
    let by_model = solved(&MODEL, &joints());
    assert!((by_model - truth()).abs().max() < 1e-9, "{by_model}");
    let urdf = data("ur5e.urdf");
    let table = data("ur5e-dh.yaml");
    for kinematics in [
        vec![
            "--kinematics",
            urdf.to_str().unwrap(),
            "--base-link",
            "base",
            "--tip-link",
            "tool0",
        ],
        vec!["--kinematics", table.to_str().unwrap()],
    ] {
        let args = [&["--robot-joints", "--angles", "deg"][..], &kinematics].concat();
        let x = solved(&args, &joints());
        assert!((x - by_model).abs().max() < 1e-12, "{kinematics:?}: {x}");
    }
}

/// `fk` prints the station file solve would read, and solving it gives the same X.
#[test]
fn solve_on_joints_equals_solve_on_fk_output() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("poses.csv");
    let fk = || {
        handeye()
            .arg("fk")
            .arg(joints())
            .args(["--robot-model", "ur5e", "--angles", "deg", "--out"])
            .arg(&out)
            .assert()
    };
    fk().success();
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx"),
        "{text}"
    );
    let from_fk = solved(&[], &out);
    let from_joints = solved(&MODEL, &joints());
    assert!((from_fk - from_joints).abs().max() < 1e-12, "{from_fk}\n{from_joints}");
    // An existing --out is not replaced without --force.
    fk().code(1).stderr(predicates::str::contains("exists"));
}

/// Joint columns alone: fk prints the robot columns only, and the first row is the flange pose
/// at those angles (UR5e at zero: (a2 + a3, −(d4 + d6), d1 − d5), worked out by hand).
#[test]
fn fk_of_joints_alone_prints_the_robot_columns() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("j.csv");
    std::fs::write(&file, "joint_1,joint_2,joint_3,joint_4,joint_5,joint_6\n0,0,0,0,0,0\n").unwrap();
    let out = handeye()
        .arg("fk")
        .arg(&file)
        .args(["--robot-model", "ur5e"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz")
    );
    let v: Vec<f64> = lines.next().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    let expected = [-0.8172, -0.2329, 0.0628];
    for k in 0..3 {
        assert!((v[k] - expected[k]).abs() < 1e-12, "{v:?}");
    }
    // R = [[1,0,0],[0,0,−1],[0,1,0]], a quarter turn about x: q = (cos 45°, sin 45°, 0, 0).
    let h = 0.5f64.sqrt();
    for (k, q) in [h, h, 0.0, 0.0].iter().enumerate() {
        assert!((v[3 + k] - q).abs() < 1e-12, "{v:?}");
    }
}

/// A tool on the flange: the poses are the tool's, and X (eye-in-hand) is then tool_T_sensor =
/// tool⁻¹ · flange_T_sensor.
#[test]
fn a_tool_moves_x_to_the_tool() {
    let tool = "0.01 0.02 0.15 0.9238795325112867 0 0 0.3826834323650898";
    let with_tool = solved(&[&MODEL[..], &["--tool", tool]].concat(), &joints());
    let mut t = Matrix4::identity();
    t.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4).matrix());
    t.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&Vector3::new(0.01, 0.02, 0.15));
    let expected = t.try_inverse().unwrap() * truth();
    assert!((with_tool - expected).abs().max() < 1e-9, "{with_tool}\n{expected}");
    // In millimetres with --units mm, the same tool.
    let mm = "10 20 150 0.9238795325112867 0 0 0.3826834323650898";
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("mm.csv");
    // The sensor columns are then millimetres too.
    let text = std::fs::read_to_string(joints()).unwrap();
    let scaled: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with('#') || l.starts_with("shoulder") {
                return l.to_string();
            }
            let mut v: Vec<String> = l.split(',').map(str::to_string).collect();
            for x in &mut v[6..9] {
                *x = (x.parse::<f64>().unwrap() * 1000.0).to_string();
            }
            v.join(",")
        })
        .collect();
    std::fs::write(&file, scaled.join("\n") + "\n").unwrap();
    let in_mm = solved(&[&MODEL[..], &["--tool", mm, "--units", "mm"]].concat(), &file);
    assert!((in_mm - expected).abs().max() < 1e-9, "{in_mm}");
}

/// The same recording as JSON, its joints named joint_1 … joint_6.
#[test]
fn json_stations_with_generic_joint_names() {
    let text = std::fs::read_to_string(joints()).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .enumerate()
        .map(|(k, h)| {
            if k < 6 {
                format!("joint_{}", k + 1)
            } else {
                h.to_string()
            }
        })
        .collect();
    let stations: Vec<serde_json::Value> = lines
        .map(|l| {
            let object: serde_json::Map<String, serde_json::Value> = header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.clone(), serde_json::json!(v.parse::<f64>().unwrap())))
                .collect();
            serde_json::Value::Object(object)
        })
        .collect();
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("s.json");
    std::fs::write(&file, serde_json::to_string_pretty(&stations).unwrap()).unwrap();
    let x = solved(&MODEL, &file);
    assert!((x - truth()).abs().max() < 1e-9);
}

fn fails(args: &[&str], file: &Path) -> (i32, String) {
    let out = handeye().arg("solve").arg(file).args(args).output().unwrap();
    assert!(out.stdout.is_empty());
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stderr).unwrap())
}

fn rewritten(dir: &TempDir, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, edit(&std::fs::read_to_string(joints()).unwrap())).unwrap();
    path
}

#[test]
fn joint_column_mistakes_are_named() {
    let dir = TempDir::new().unwrap();
    // A joint name with a typo.
    let typo = rewritten(&dir, "typo.csv", |t| t.replace("elbow_joint", "elbw_joint"));
    let (code, err) = fails(&MODEL, &typo);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("typo.csv:2: column 'elbw_joint' names no joint of the chain"),
        "{err}"
    );
    assert!(
        err.contains("shoulder_pan_joint, shoulder_lift_joint, elbow_joint"),
        "{err}"
    );
    // A joint column missing.
    let missing = rewritten(&dir, "missing.csv", |t| {
        t.lines()
            .map(|l| {
                let v: Vec<&str> = l.split(',').collect();
                if l.starts_with('#') {
                    l.to_string()
                } else {
                    [&v[..5], &v[6..]].concat().join(",")
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let (code, err) = fails(&MODEL, &missing);
    assert_eq!(code, 1);
    assert!(
        err.contains("missing.csv:2: missing joint column 'wrist_3_joint'"),
        "{err}"
    );
    assert!(err.contains("joint_1 … joint_6"), "{err}");
    // A value no joint takes (an exponent slip).
    let slip = rewritten(&dir, "slip.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let mut v: Vec<String> = lines[2].split(',').map(str::to_string).collect();
        v[1] = "1e300".into();
        lines[2] = v.join(",");
        lines.join("\n") + "\n"
    });
    let (code, err) = fails(&MODEL, &slip);
    assert_eq!(code, 1);
    assert!(
        err.contains("slip.csv:3: joint shoulder_lift_joint") && err.contains("beyond any joint's range"),
        "{err}"
    );
    // Degrees declared as radians.
    let (code, err) = fails(&["--robot-joints", "--robot-model", "ur5e"], &joints());
    assert_eq!(code, 1);
    assert!(
        err.contains("ur5e-joints.csv:3:") && err.contains("declare the angles in degrees (--angles deg)"),
        "{err}"
    );
}

/// `solve` of the joint recording with `--kinematics file`, its status and stderr.
fn solve_with_kinematics(file: &Path) -> (i32, String) {
    fails(
        &[
            "--robot-joints",
            "--angles",
            "deg",
            "--kinematics",
            file.to_str().unwrap(),
        ],
        &joints(),
    )
}

#[test]
fn kinematics_file_mistakes_are_named() {
    let dir = TempDir::new().unwrap();
    let urdf = data("ur5e.urdf");
    // No unique leaf: the leaves are listed.
    let (code, err) = solve_with_kinematics(&urdf);
    assert_eq!(code, 1);
    assert!(
        err.contains("several leaf links (base, tool0)") && err.contains("--tip-link"),
        "{err}"
    );
    // Malformed XML: its line.
    let broken = dir.path().join("broken.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(&broken, text.replacen("</joint>", "</joint", 3)).unwrap();
    let (code, err) = solve_with_kinematics(&broken);
    assert_eq!(code, 1);
    let line = err.split(':').nth(2).and_then(|l| l.parse::<usize>().ok());
    assert!(
        line.is_some_and(|l| l > 10) && err.contains("not well-formed XML"),
        "{err}"
    );
    // A DH table with an unknown key: its line.
    let table = dir.path().join("t.yaml");
    std::fs::write(&table, "convention: standard\njoints:\n  - {a: 0, alpha: 0, dd: 1}\n").unwrap();
    let (code, err) = solve_with_kinematics(&table);
    assert_eq!(code, 1);
    assert!(err.contains("t.yaml:3:") && err.contains("dd"), "{err}");
    // A DH table with a link a kilometre-scale slip makes absurd.
    std::fs::write(&table, "convention: standard\njoints:\n  - {a: 2e9, alpha: 0}\n").unwrap();
    let (code, err) = solve_with_kinematics(&table);
    assert_eq!(code, 1);
    assert!(err.contains("joint 'joint_1' has a length beyond"), "{err}");
    // A kinematics file that is not there.
    let (code, err) = solve_with_kinematics(Path::new("/nonexistent/robot.urdf"));
    assert_eq!(code, 1);
    assert!(err.contains("robot.urdf: cannot read"), "{err}");
}

#[test]
fn joint_options_must_go_together() {
    for (args, says) in [
        (vec!["--robot-joints"], "--kinematics"),
        (vec!["--robot-model", "ur5e"], "--robot-joints"),
        (
            vec!["--robot-joints", "--robot-model", "ur6"],
            "not a built-in robot model",
        ),
        (
            vec!["--robot-joints", "--robot-model", "ur5e", "--tool", "1 2 3"],
            "seven numbers",
        ),
        (
            vec!["--robot-joints", "--robot-model", "ur5e", "--tool", "0 0 0 2 0 0 0"],
            "unit quaternion",
        ),
        (
            vec!["--robot-joints", "--robot-model", "ur5e", "--tool", "0 0 2e6 1 0 0 0"],
            "at most 1e6",
        ),
        (
            vec!["--robot-joints", "--robot-model", "ur5e", "--tip-link", "tool0"],
            "cannot be used",
        ),
        (
            vec!["--robot-joints", "--robot-model", "ur5e", "--kinematics", "x.urdf"],
            "cannot be used",
        ),
    ] {
        let (code, err) = fails(&args, &joints());
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let out = handeye().arg("fk").arg(joints()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn joint_values_outside_their_limits_are_warned_by_station_and_joint() {
    let dir = TempDir::new().unwrap();
    let file = rewritten(&dir, "far.csv", |t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let mut v: Vec<String> = lines[3].split(',').map(str::to_string).collect();
        v[2] = "400".into();
        lines[3] = v.join(",");
        lines.join("\n") + "\n"
    });
    let out = handeye().arg("solve").arg(&file).args(MODEL).output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("far.csv:4: station 2: joint elbow_joint at 400.000° is outside its limits -360.000° … 360.000°"),
        "{err}"
    );
}

/// `check` with joints tries the other DH convention and the other angle unit.
#[test]
fn check_names_the_wrong_convention_and_the_wrong_unit() {
    let dir = TempDir::new().unwrap();
    let table = dir.path().join("modified.yaml");
    let text = std::fs::read_to_string(data("ur5e-dh.yaml")).unwrap();
    std::fs::write(&table, text.replace("convention: standard", "convention: modified")).unwrap();
    let out = handeye()
        .arg("check")
        .arg(joints())
        .args(["--robot-joints", "--angles", "deg", "--kinematics"])
        .arg(&table)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let kinds: Vec<&str> = v["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"dh-convention"), "{v}");
    assert_eq!(v["verdict"], "fail");
    // The same table as published: nothing to say.
    let out = handeye()
        .arg("check")
        .arg(joints())
        .args(["--robot-joints", "--angles", "deg", "--kinematics"])
        .arg(data("ur5e-dh.yaml"))
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&out.get_output().stdout).contains("Verdict: ok"));
    // Radians declared as degrees: all rotations tiny, and the other unit fits.
    let radians = rewritten(&dir, "rad.csv", |t| {
        t.lines()
            .map(|l| {
                if l.starts_with('#') || l.starts_with("shoulder") {
                    return l.to_string();
                }
                let v: Vec<String> = l
                    .split(',')
                    .enumerate()
                    .map(|(k, x)| {
                        if k < 6 {
                            x.parse::<f64>().unwrap().to_radians().to_string()
                        } else {
                            x.to_string()
                        }
                    })
                    .collect();
                v.join(",")
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let out = handeye().arg("check").arg(&radians).args(MODEL).assert().success();
    let text = String::from_utf8_lossy(&out.get_output().stdout).to_string();
    assert!(
        text.contains("fail [joint-angle-units]") && text.contains("declared in radians"),
        "{text}"
    );
}

/// `--tool` is bounded in the unit it is written in: a 1.5 m tool is 1500 with `--units mm`, and
/// gives the same poses as 1.5 in metres.
#[test]
fn a_long_tool_in_millimetres_is_the_same_tool() {
    let robot_columns = |args: &[&str]| -> Vec<String> {
        let out = handeye()
            .arg("fk")
            .arg(joints())
            .args(["--robot-model", "ur5e", "--angles", "deg"])
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(|l| l.split(',').take(7).collect::<Vec<_>>().join(","))
            .collect()
    };
    let metres = robot_columns(&["--tool", "0.2 0 1.5 1 0 0 0"]);
    let millimetres = robot_columns(&["--tool", "200 0 1500 1 0 0 0", "--units", "mm"]);
    assert!(metres.len() > 10);
    assert_eq!(metres, millimetres);
    assert_ne!(metres, robot_columns(&[]));
}

/// The numbers of a CSV printed by the command: every row after the header.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn run_ok(args: &[&std::ffi::OsStr]) -> String {
    let out = handeye().args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Issue 22: `ik` is `fk`'s mirror. The UR5e recording's poses (fk, itself checked against numpy by
/// the test above) come back to its own joint values through the closed form, and the poses of
/// those to 1e-9; a Panda's through the numeric solver, within its limits.
#[test]
fn ik_gives_back_the_joints_fk_was_given() {
    let dir = TempDir::new().unwrap();
    let poses = dir.path().join("poses.csv");
    let os = |s: &str| std::ffi::OsString::from(s);
    let fk = run_ok(&[
        &os("fk"),
        joints().as_os_str(),
        &os("--robot-model"),
        &os("ur5e"),
        &os("--angles"),
        &os("deg"),
    ]);
    // The robot columns alone (fk writes the sensor's too).
    let robot: String = fk
        .lines()
        .map(|l| l.split(',').take(7).collect::<Vec<_>>().join(","))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&poses, robot + "\n").unwrap();
    let ik = run_ok(&[
        &os("ik"),
        poses.as_os_str(),
        &os("--robot-model"),
        &os("ur5e"),
        &os("--angles"),
        &os("deg"),
    ]);
    assert!(
        ik.starts_with(
            "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
        )
    );
    let original: Vec<Vec<f64>> = std::fs::read_to_string(joints())
        .unwrap()
        .lines()
        .skip(2)
        .map(|l| l.split(',').take(6).map(|x| x.parse().unwrap()).collect())
        .collect();
    let solved = rows(&ik);
    assert_eq!(solved.len(), original.len());
    for (a, b) in solved.iter().zip(&original) {
        for (x, y) in a.iter().zip(b) {
            let d = (x - y + 180.0).rem_euclid(360.0) - 180.0;
            assert!(d.abs() < 1e-7, "{a:?} against {b:?}");
        }
    }
    let back = dir.path().join("back.csv");
    std::fs::write(&back, &ik).unwrap();
    let again = run_ok(&[
        &os("fk"),
        back.as_os_str(),
        &os("--robot-model"),
        &os("ur5e"),
        &os("--angles"),
        &os("deg"),
    ]);
    for (a, b) in rows(&again).iter().zip(rows(&std::fs::read_to_string(&poses).unwrap())) {
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9, "{a:?} against {b:?}");
        }
    }
    // A Panda: joint values spread inside its limits, their poses, and back.
    let q = [
        [0.3, -0.4, 0.2, -2.1, 0.1, 1.9, 0.7],
        [-0.8, 0.5, -0.3, -1.2, 0.6, 2.6, -1.1],
        [1.2, -1.1, 0.9, -2.6, -0.7, 1.2, 2.0],
    ];
    let panda = dir.path().join("panda.csv");
    let mut text = (1..=7).map(|k| format!("panda_joint{k}")).collect::<Vec<_>>().join(",") + "\n";
    for r in &q {
        text += &(r.map(|v| v.to_string()).join(",") + "\n");
    }
    std::fs::write(&panda, text).unwrap();
    let fk = run_ok(&[&os("fk"), panda.as_os_str(), &os("--robot-model"), &os("panda")]);
    let panda_poses = dir.path().join("panda-poses.csv");
    std::fs::write(&panda_poses, &fk).unwrap();
    let ik = run_ok(&[&os("ik"), panda_poses.as_os_str(), &os("--robot-model"), &os("panda")]);
    let back = dir.path().join("panda-back.csv");
    std::fs::write(&back, &ik).unwrap();
    // fk warns of values outside the limits on stderr, which run_ok refuses.
    let again = run_ok(&[&os("fk"), back.as_os_str(), &os("--robot-model"), &os("panda")]);
    for (a, b) in rows(&again).iter().zip(rows(&fk)) {
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9, "{a:?} against {b:?}");
        }
    }
}

/// A pose out of reach is named by file and line with how far it is; a seed of the wrong length
/// and a missing robot are refused by name.
#[test]
fn ik_mistakes_are_named() {
    let dir = TempDir::new().unwrap();
    let poses = dir.path().join("poses.csv");
    std::fs::write(
        &poses,
        "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n0.4,0.1,0.3,0,1,0,0\n3,0,0.5,1,0,0,0\n",
    )
    .unwrap();
    for model in ["ur5e", "panda"] {
        let out = handeye()
            .arg("ik")
            .arg(&poses)
            .args(["--robot-model", model])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{model}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains("poses.csv:3: the robot pose is out of reach"),
            "{model}: {err}"
        );
        assert!(err.contains(" mm and "), "{err}");
        assert!(out.stdout.is_empty());
    }
    let out = handeye()
        .arg("ik")
        .arg(&poses)
        .args(["--robot-model", "ur5e", "--seed", "0 0 0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--seed: 3 values for a robot of 6 joints"));
    let out = handeye().arg("ik").arg(&poses).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = handeye()
        .arg("ik")
        .arg(dir.path().join("missing.csv"))
        .args(["--robot-model", "ur5e"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}
