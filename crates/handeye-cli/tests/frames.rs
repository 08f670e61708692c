//! The frames the ROS outputs publish X between: defaults that follow the robot the poses came
//! from, and the camera's body frame beside its optical frame.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use assert_cmd::Command;
use nalgebra::{Matrix4, Rotation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn handeye() -> Command {
    Command::cargo_bin("handeye").unwrap()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn stdout(args: &[&str], file: &Path) -> String {
    let out = handeye().arg("solve").arg(file).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Every `(parent, child, parent_T_child)` that a URDF snippet's fixed joints publish.
fn urdf_joints(urdf: &str) -> Vec<(String, String, Matrix4<f64>)> {
    let attr = |block: &str, tag: &str, name: &str| -> String {
        let at = block.find(&format!("<{tag} ")).unwrap();
        let rest = &block[at..];
        let start = rest.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        rest[start..start + rest[start..].find('"').unwrap()].to_string()
    };
    urdf.split("<joint ")
        .skip(1)
        .map(|block| {
            let numbers = |name: &str| -> Vec<f64> {
                attr(block, "origin", name)
                    .split(' ')
                    .map(|v| v.parse().unwrap())
                    .collect()
            };
            let (xyz, rpy) = (numbers("xyz"), numbers("rpy"));
            let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy[2])
                * Rotation3::from_axis_angle(&Vector3::y_axis(), rpy[1])
                * Rotation3::from_axis_angle(&Vector3::x_axis(), rpy[0]);
            let mut m = r.to_homogeneous();
            m.fixed_view_mut::<3, 1>(0, 3)
                .copy_from(&Vector3::new(xyz[0], xyz[1], xyz[2]));
            (attr(block, "parent", "link"), attr(block, "child", "link"), m)
        })
        .collect()
}

/// Every `(parent, child, parent_T_child)` of the `static_transform_publisher` commands.
fn ros2_links(text: &str) -> Vec<(String, String, Matrix4<f64>)> {
    text.lines()
        .filter(|l| l.starts_with("ros2 run tf2_ros static_transform_publisher"))
        .map(|line| {
            let words: Vec<&str> = line.split(' ').collect();
            let arg = |name: &str| words[words.iter().position(|w| *w == name).unwrap() + 1];
            let num = |name: &str| arg(name).parse::<f64>().unwrap();
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                num("--qw"),
                num("--qx"),
                num("--qy"),
                num("--qz"),
            ));
            let mut m = q.to_homogeneous();
            m.fixed_view_mut::<3, 1>(0, 3)
                .copy_from(&Vector3::new(num("--x"), num("--y"), num("--z")));
            (arg("--frame-id").to_string(), arg("--child-frame-id").to_string(), m)
        })
        .collect()
}

fn x_of(json: &str) -> Matrix4<f64> {
    let v: Value = serde_json::from_str(json).unwrap();
    let rows = v["transform"]["matrix"].as_array().unwrap();
    Matrix4::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

/// UR's poses are in `base`, turned 180° about z from `base_link`: publishing an eye-to-hand X
/// under `base_link` put the camera half a turn off. The defaults are the frames the poses are in.
#[test]
fn default_frames_follow_the_robot() {
    let dir = TempDir::new().unwrap();
    // A simulated eye-to-hand run, its robot columns rewritten as a UR export (rotation vectors).
    let sim = dir.path().join("sim.csv");
    handeye()
        .args(["simulate", "--stations", "10", "--setup", "eye-to-hand", "--out"])
        .arg(&sim)
        .assert()
        .success();
    let text = std::fs::read_to_string(&sim).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut ur = String::from(
        "robot_x,robot_y,robot_z,robot_rx,robot_ry,robot_rz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz\n",
    );
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            v[col("robot_qw")],
            v[col("robot_qx")],
            v[col("robot_qy")],
            v[col("robot_qz")],
        ));
        let r = q.scaled_axis();
        let mut row = vec![
            v[col("robot_tx")],
            v[col("robot_ty")],
            v[col("robot_tz")],
            r.x,
            r.y,
            r.z,
        ];
        for s in ["tx", "ty", "tz", "qw", "qx", "qy", "qz"] {
            row.push(v[col(&format!("sensor_{s}"))]);
        }
        ur.push_str(&row.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        ur.push('\n');
    }
    let ur_file = dir.path().join("ur.csv");
    std::fs::write(&ur_file, ur).unwrap();
    let ros = stdout(
        &["--setup", "eye-to-hand", "--robot-format", "ur", "--format", "ros2"],
        &ur_file,
    );
    assert!(ros.contains("--frame-id base --child-frame-id camera"), "{ros}");
    let ros = stdout(
        &["--robot-format", "ur", "--format", "ros2", "--allow-undetermined"],
        &ur_file,
    );
    assert!(ros.contains("--frame-id tool0 "), "{ros}");
    // Core columns say no robot: the old defaults.
    let ros = stdout(&["--setup", "eye-to-hand", "--format", "ros2"], &sim);
    assert!(ros.contains("--frame-id base_link --child-frame-id camera"), "{ros}");
    // Joint angles: the chain's own base and flange.
    let joints = repo("tests/data/kinematics/ur5e-joints.csv");
    let model = [
        "--robot-joints",
        "--robot-model",
        "ur5e",
        "--angles",
        "deg",
        "--format",
        "urdf",
    ];
    let urdf = stdout(&model, &joints);
    assert!(urdf.contains("<parent link=\"tool0\"/>"), "{urdf}");
    let urdf = stdout(
        &[&model[..], &["--setup", "eye-to-hand", "--allow-undetermined"]].concat(),
        &joints,
    );
    assert!(urdf.contains("<parent link=\"base\"/>"), "{urdf}");
    let ur5e_urdf = repo("tests/data/kinematics/ur5e.urdf");
    let urdf_args = [
        "--robot-joints",
        "--kinematics",
        ur5e_urdf.to_str().unwrap(),
        "--base-link",
        "base",
    ];
    let urdf = stdout(
        &[
            &urdf_args[..],
            &["--tip-link", "tool0", "--angles", "deg", "--format", "urdf"],
        ]
        .concat(),
        &joints,
    );
    assert!(urdf.contains("<parent link=\"tool0\"/>"), "{urdf}");
    // Given names win.
    let urdf = stdout(&[&model[..], &["--parent-frame", "flange"]].concat(), &joints);
    assert!(urdf.contains("<parent link=\"flange\"/>"), "{urdf}");
}

/// From pictures X is the OpenCV optical frame (z forward); naming it `camera` invited attaching it
/// to `camera_link` (x forward), 90° off. It is named for what it is, and the body frame can be
/// published as well: the two links compose to X, and the body → optical one is REP 103's.
#[test]
fn pictures_publish_the_optical_frame_and_on_request_the_body_frame() {
    let rig = repo("tests/data/opencv-stereo-chessboard/stations.csv");
    let camera = repo("tests/data/opencv-stereo-chessboard/right_intrinsics.yml");
    let pictures = ["--target", "chessboard:9x6:0.025", "--camera", camera.to_str().unwrap()];
    let x = x_of(&stdout(&[&pictures[..], &["--format", "json"]].concat(), &rig));
    let ros = stdout(&[&pictures[..], &["--format", "ros2"]].concat(), &rig);
    let links = ros2_links(&ros);
    assert_eq!(links.len(), 1);
    assert_eq!(
        (links[0].0.as_str(), links[0].1.as_str()),
        ("tool0", "camera_optical_frame")
    );
    assert!((links[0].2 - x).abs().max() < 1e-12);

    for format in ["ros2", "urdf"] {
        let text = stdout(
            &[&pictures[..], &["--format", format, "--body-frame", "camera_link"]].concat(),
            &rig,
        );
        let links = if format == "ros2" {
            ros2_links(&text)
        } else {
            urdf_joints(&text)
        };
        assert_eq!(links.len(), 2, "{text}");
        assert_eq!(
            (links[0].0.as_str(), links[0].1.as_str()),
            ("tool0", "camera_link"),
            "{text}"
        );
        assert_eq!(
            (links[1].0.as_str(), links[1].1.as_str()),
            ("camera_link", "camera_optical_frame"),
            "{text}"
        );
        assert!((links[0].2 * links[1].2 - x).abs().max() < 1e-9, "{format}: {text}");
        // REP 103: the optical frame's z is the body's x, its x the body's −y, its y the body's −z.
        let r = links[1].2.fixed_view::<3, 3>(0, 0).into_owned();
        let expected = nalgebra::Matrix3::new(0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0);
        assert!((r - expected).abs().max() < 1e-12, "{r}");
        assert!(links[1].2.fixed_view::<3, 1>(0, 3).norm() == 0.0);
        if format == "ros2" {
            // The launch snippet starts both.
            assert_eq!(
                text.matches("executable='static_transform_publisher'").count(),
                2,
                "{text}"
            );
        }
    }
    let out = handeye()
        .arg("solve")
        .arg(&rig)
        .args(pictures)
        .args(["--format", "ros2", "--body-frame", "camera_optical_frame"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--body-frame camera_optical_frame must differ"));
}
