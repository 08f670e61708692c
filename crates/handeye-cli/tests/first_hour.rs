//! What a new user meets in the first hour (issue 18): the frames the ROS outputs publish X between
//! (defaults that follow the robot the poses came from, and the camera's body frame beside its
//! optical frame), a folder of pictures paired with a pose export, a board to print, detect's output
//! read back, the pendant's convention from fk, a pipe closed early, the report of a run from
//! pictures, and the README's commands run as a new user pastes them (every line of its `sh` blocks
//! that runs `target/release/handeye`, with the binary under test and `/tmp/` a fresh folder). One
//! file, so that the suite links one binary for them.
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

const BOARD: &str = "chessboard:9x6:0.025";

fn json_of(args: &[&std::ffi::OsStr]) -> Value {
    let out = handeye().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `solve FILE EXTRA… --format json`.
fn solve_json(file: &Path, extra: &[&str]) -> Value {
    let mut args: Vec<&std::ffi::OsStr> = vec![std::ffi::OsStr::new("solve"), file.as_os_str()];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    args.extend(["--format", "json"].map(std::ffi::OsStr::new));
    json_of(&args)
}

fn x_of(v: &Value) -> Matrix4<f64> {
    let rows = v["transform"]["matrix"].as_array().unwrap();
    Matrix4::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

/// A folder of pictures and a UR export (mm, rotation vectors, spaces, no image column): paired by
/// the natural order of the file names (img2 before img10), they give the answer the same stations
/// give with the pictures named in an image column; a folder with a picture too many is refused
/// with both counts.
#[test]
fn a_folder_of_pictures_pairs_with_a_pose_export() {
    let data = repo("tests/data/recipes/ur-pictures");
    let poses = data.join("poses.txt");
    let pictures = data.join("pictures");
    const UR: [&str; 7] = [
        "--robot-format",
        "ur",
        "--robot-units",
        "mm",
        "--target",
        BOARD,
        "--calibrate-camera",
    ];
    let folder = ["--images", pictures.to_str().unwrap()];
    let by_folder = solve_json(&poses, &[&UR[..], &folder[..]].concat());
    // The same stations with an image column, written as a person would: commas, names spelled out.
    let dir = TempDir::new().unwrap();
    let text = std::fs::read_to_string(&poses).unwrap();
    let mut lines = text.lines();
    let mut named = format!("{},image\n", lines.next().unwrap().replace(' ', ","));
    for (k, line) in lines.enumerate() {
        named.push_str(&format!(
            "{},{}\n",
            line.replace(' ', ","),
            pictures.join(format!("img{}.jpg", k + 1)).display()
        ));
    }
    let listed = dir.path().join("listed.csv");
    std::fs::write(&listed, named).unwrap();
    let by_name = solve_json(&listed, &UR);
    assert!((x_of(&by_folder) - x_of(&by_name)).abs().max() < 1e-12);
    let files: Vec<String> = by_folder["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["file"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(files[..3], ["img1.jpg", "img2.jpg", "img3.jpg"]);
    assert_eq!(files[11], "img12.jpg");
    // Near the truth the run was made with (its σ is a few tenths of a mm).
    let truth: Value = serde_json::from_str(&std::fs::read_to_string(data.join("truth.json")).unwrap()).unwrap();
    let t = truth["transform"]["translation"].as_array().unwrap();
    let x = x_of(&by_folder);
    for i in 0..3 {
        assert!((x[(i, 3)] - t[i].as_f64().unwrap()).abs() < 3e-3, "axis {i}");
    }
    // A picture too many: both counts, and the way out.
    let extra = dir.path().join("pictures");
    std::fs::create_dir(&extra).unwrap();
    for entry in std::fs::read_dir(&pictures).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), extra.join(entry.file_name())).unwrap();
    }
    std::fs::copy(pictures.join("img1.jpg"), extra.join("img13.jpg")).unwrap();
    let out = handeye()
        .arg("solve")
        .arg(&poses)
        .args(UR)
        .arg("--images")
        .arg(&extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("poses.txt: 12 stations but 13 pictures"), "{err}");
}

/// `handeye board` draws the spec at true scale in each format, refuses other extensions, and
/// replaces nothing without --force.
#[test]
fn a_board_to_print() {
    let dir = TempDir::new().unwrap();
    for spec in [BOARD, "charuco:7x5:0.03:0.022:DICT_4X4_50"] {
        for ext in ["svg", "pdf", "png"] {
            let out = dir.path().join(format!("board-{}.{ext}", spec.len()));
            handeye().args(["board", spec, "--out"]).arg(&out).assert().success();
            let bytes = std::fs::read(&out).unwrap();
            match ext {
                "svg" => {
                    let text = String::from_utf8(bytes).unwrap();
                    assert!(
                        text.contains("mm\" height=\"") && text.contains(&format!(">{spec}</text>")),
                        "{text}"
                    );
                }
                "pdf" => {
                    assert!(bytes.starts_with(b"%PDF-1.4"));
                    assert!(String::from_utf8_lossy(&bytes).contains(&format!("({spec}) Tj")));
                }
                _ => {
                    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
                    // 300 dpi recorded: 11811 pixels a metre, in the pHYs chunk.
                    let phys = bytes.windows(4).position(|w| w == b"pHYs").unwrap();
                    let per_metre = u32::from_be_bytes(bytes[phys + 4..phys + 8].try_into().unwrap());
                    assert_eq!(per_metre, 11811);
                }
            }
        }
    }
    // At 300 dpi the sheet of 11 × 8 squares of 25 mm (with its margins, bar and text) is
    // 295 mm wide: 3485 pixels.
    let png = dir.path().join(format!("board-{}.png", BOARD.len()));
    let picture = image_size(&png);
    assert_eq!(picture.0, (295.0f64 / 25.4 * 300.0).ceil() as u32, "{picture:?}");
    let wrong = dir.path().join("board.jpg");
    let out = handeye().args(["board", BOARD, "--out"]).arg(&wrong).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("name a .svg, .pdf or .png file"));
    let out = handeye().args(["board", BOARD, "--out"]).arg(&png).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("already exists"));
    let out = handeye()
        .args(["board", "chessboard:9x6", "--out"])
        .arg(&png)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Width and height of a PNG, from its header.
fn image_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let at = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (at(16), at(20))
}

/// detect's output kept the input's picture paths, relative to the input: written elsewhere, solve
/// could not find the pictures. They are relative to the output now.
#[test]
fn detect_output_reads_from_where_it_is_written() {
    let dir = TempDir::new().unwrap();
    let rig = repo("tests/data/opencv-stereo-chessboard");
    let out = dir.path().join("deeper").join("poses.csv");
    std::fs::create_dir(dir.path().join("deeper")).unwrap();
    handeye()
        .arg("detect")
        .arg(rig.join("stations.csv"))
        .args(["--target", BOARD, "--camera"])
        .arg(rig.join("right_intrinsics.yml"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let camera = rig.join("right_intrinsics.yml");
    let pictures = ["--target", BOARD, "--camera", camera.to_str().unwrap()];
    let from_detect = solve_json(&out, &pictures);
    let from_rig = solve_json(&rig.join("stations.csv"), &pictures);
    assert!((x_of(&from_detect) - x_of(&from_rig)).abs().max() < 1e-9);
}

/// fk printed only the core columns, while the README tells the user to compare with the pendant:
/// `--robot-format ur --robot-units mm` prints what the pendant shows, and solve reads it back to
/// the same answer.
#[test]
fn fk_prints_the_pendants_convention() {
    let dir = TempDir::new().unwrap();
    let joints = repo("tests/data/kinematics/ur5e-joints.csv");
    let fk = |extra: &[&str]| -> String {
        let out = handeye()
            .arg("fk")
            .arg(&joints)
            .args(["--robot-model", "ur5e", "--angles", "deg"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let core = fk(&[]);
    let pendant = fk(&["--robot-format", "ur", "--robot-units", "mm"]);
    assert!(
        pendant.starts_with("robot_x,robot_y,robot_z,robot_rx,robot_ry,robot_rz,sensor_tx"),
        "{pendant}"
    );
    // Row by row the same pose: mm for m, the rotation vector for the quaternion.
    for (c, p) in core.lines().skip(1).zip(pendant.lines().skip(1)) {
        let c: Vec<f64> = c.split(',').map(|v| v.parse().unwrap()).collect();
        let p: Vec<f64> = p.split(',').map(|v| v.parse().unwrap()).collect();
        for i in 0..3 {
            assert!((c[i] * 1e3 - p[i]).abs() < 1e-9);
        }
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(c[3], c[4], c[5], c[6]));
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(p[3], p[4], p[5]));
        assert!(q.angle_to(&r) < 1e-9);
    }
    let (a, b) = (dir.path().join("core.csv"), dir.path().join("pendant.csv"));
    std::fs::write(&a, &core).unwrap();
    std::fs::write(&b, &pendant).unwrap();
    let solved = |file: &Path, extra: &[&str]| x_of(&solve_json(file, extra));
    let d = solved(&a, &[]) - solved(&b, &["--robot-format", "ur", "--robot-units", "mm"]);
    assert!(d.abs().max() < 1e-9, "{d}");
}

/// `| head` ended with "writing to stdout: Broken pipe" and exit 1: the reader had what it wanted.
#[test]
fn a_pipe_closed_early_is_not_an_error() {
    let bin = assert_cmd::cargo::cargo_bin("handeye");
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("\"$0\" simulate --stations 20000 | head -n 2")
        .arg(&bin)
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 2);
    assert_eq!(String::from_utf8_lossy(&out.stderr), "", "stderr");
}

/// A tab in a cell was printed raw while every other control character was escaped.
#[test]
fn a_tab_in_a_message_is_shown_escaped() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("tab.csv");
    let header = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,\
                  sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    std::fs::write(&file, format!("{header}\n0\t5,0,0,1,0,0,0,0,0,0,1,0,0,0\n")).unwrap();
    let out = handeye().arg("solve").arg(&file).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("tab.csv:2:") && err.contains("'0\\t5'") && !err.contains('\t'),
        "{err:?}"
    );
}

/// The page of a run from pictures said "stations 4, 8, 10 disagree" from the per-picture poses
/// while its own fit kept all of them: the diagnosis is of the answer shown. It also gives the
/// camera with its σ, the pixel noise, the corner refiner and a ROS snippet.
#[test]
fn the_page_of_a_picture_run_diagnoses_the_answer_it_shows() {
    let dir = TempDir::new().unwrap();
    let (csv, page) = (dir.path().join("stations.csv"), dir.path().join("page.html"));
    handeye()
        .args(["simulate", "--stations", "14", "--seed", "4", "--images"])
        .arg(dir.path().join("pictures"))
        .arg("--out")
        .arg(&csv)
        .assert()
        .success();
    let solved = solve_json(&csv, &["--target", BOARD, "--calibrate-camera"]);
    handeye()
        .arg("report")
        .arg(&csv)
        .args(["--target", BOARD, "--calibrate-camera", "--html"])
        .arg(&page)
        .assert()
        .success();
    let html = std::fs::read_to_string(&page).unwrap();
    let left_out: Vec<u64> = solved["images"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|i| i["outlier"] == true)
        .map(|i| i["station"].as_u64().unwrap())
        .collect();
    assert_eq!(
        left_out.is_empty(),
        !html.contains("<b>outlier-stations</b>"),
        "{left_out:?}"
    );
    for part in [
        "Camera (estimated from the pictures)",
        "Camera 1σ: fx ",
        "pixel noise ",
        "Corners placed by the detector's saddle-point refiner",
        "<h2>ROS 2</h2>",
        "--child-frame-id camera_optical_frame",
        "<text class=\"label\"",
        "<text class=\"tick\"",
    ] {
        assert!(html.contains(part), "{part}");
    }
}

/// A header `x,y,z,rx,ry,rz` had to be edited before it read: `--column OURS=THEIRS` names the
/// columns as they stand, the answer that of the same file with our names; a mistaken name is
/// refused before anything is read, and a name the header lacks at the header's line.
#[test]
fn an_exports_own_column_names_read_as_they_stand() {
    let dir = TempDir::new().unwrap();
    let ours = repo("tests/data/recipes/ur-pictures/poses.txt");
    let text = std::fs::read_to_string(&ours).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(header, "robot_x robot_y robot_z robot_rx robot_ry robot_rz");
    let theirs = dir.path().join("export.csv");
    let mut renamed = String::from("x,y,z,rx,ry,rz\n");
    for l in lines {
        renamed.push_str(&(l.replace(' ', ",") + "\n"));
    }
    std::fs::write(&theirs, renamed).unwrap();
    let pictures = repo("tests/data/recipes/ur-pictures/pictures");
    let solve = |file: &Path, extra: &[&str]| -> std::process::Output {
        handeye()
            .arg("solve")
            .arg(file)
            .args([
                "--robot-format",
                "ur",
                "--robot-units",
                "mm",
                "--target",
                BOARD,
                "--calibrate-camera",
                "--images",
            ])
            .arg(&pictures)
            .args(extra)
            .args(["--format", "json"])
            .output()
            .unwrap()
    };
    let json = |out: std::process::Output| -> Value {
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let want = json(solve(&ours, &[]));
    let got = json(solve(
        &theirs,
        &[
            "--column",
            "robot_x=x,robot_y=y,robot_z=z",
            "--column",
            "robot_rx=rx",
            "--column",
            "robot_ry=ry,robot_rz=rz",
        ],
    ));
    assert_eq!(x_of(&got), x_of(&want));
    for (args, code, says) in [
        (vec!["--column", "robot_x"], 2, "OURS=THEIRS"),
        (vec!["--column", "robot_x=x", "--column", "robot_x=y"], 2, "named twice"),
        (vec!["--column", "robot_x=x,robot_y=x"], 2, "given to two of ours"),
        (vec!["--column", "robot_x=X"], 1, "export.csv:1: missing column 'X'"),
    ] {
        let out = solve(&theirs, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// `--column` names keys in JSON and YAML station files as it names CSV columns.
#[test]
fn column_names_apply_to_json_and_yaml_keys() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("sim.csv");
    handeye()
        .args(["simulate", "--stations", "8", "--rot-noise-deg", "0.1", "--out"])
        .arg(&csv)
        .assert()
        .success();
    let want = solve_json(&csv, &[]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.replace("sensor_", "cam_"))
        .collect();
    let rows: Vec<serde_json::Map<String, Value>> = lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.clone(), Value::from(v.parse::<f64>().unwrap())))
                .collect()
        })
        .collect();
    let names: Vec<String> = ["tx", "ty", "tz", "qw", "qx", "qy", "qz"]
        .iter()
        .map(|c| format!("sensor_{c}=cam_{c}"))
        .collect();
    let names = names.join(",");
    let json = dir.path().join("renamed.json");
    std::fs::write(&json, serde_json::to_string(&rows).unwrap()).unwrap();
    let yaml = dir.path().join("renamed.yaml");
    std::fs::write(&yaml, yaml_serde::to_string(&rows).unwrap()).unwrap();
    for file in [&json, &yaml] {
        let got = solve_json(file, &["--column", &names]);
        assert!((x_of(&got) - x_of(&want)).abs().max() < 1e-12, "{}", file.display());
    }
}

// The ROS frames.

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
    let x = x_of_text(&stdout(&[&pictures[..], &["--format", "json"]].concat(), &rig));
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

fn x_of_text(json: &str) -> Matrix4<f64> {
    x_of(&serde_json::from_str(json).unwrap())
}

// The README.

fn root() -> PathBuf {
    repo("")
}

/// The lines of the README's ```sh blocks.
fn sh_lines(readme: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut inside = false;
    for line in readme.lines() {
        match line.trim() {
            "```sh" => inside = true,
            "```" => inside = false,
            l if inside && !l.is_empty() && !l.starts_with('#') => lines.push(l.to_string()),
            _ => {}
        }
    }
    lines
}

#[test]
fn every_readme_command_runs_as_pasted() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = sh_lines(&readme);
    let tmp = tempfile::TempDir::new().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("handeye");
    let mut ran = 0;
    let mut ros2 = 0;
    for line in &lines {
        let Some(args) = line.strip_prefix("target/release/handeye ") else {
            // Only the build, the tests and the Python package's install are run otherwise.
            assert!(
                ["cargo ", "pip ", "python "].iter().any(|p| line.starts_with(p)),
                "a README command that is neither handeye's nor a build's: {line}"
            );
            continue;
        };
        let args: Vec<String> = args
            .split_whitespace()
            .map(|a| a.replace("/tmp/", &format!("{}/", tmp.path().display())))
            .collect();
        let out = std::process::Command::new(&bin)
            .current_dir(root())
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{line}\nexit {:?}\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
        if args.windows(2).any(|w| w == ["--format", "ros2"]) {
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(
                text.contains("ros2 run tf2_ros static_transform_publisher --x "),
                "{line}: {text}"
            );
            ros2 += 1;
        }
        ran += 1;
    }
    // The quick start's, the pictures', the joints' and the three recipes' commands.
    assert!(ran >= 10, "{ran} commands");
    assert!(ros2 >= 3, "{ros2} recipes end in a ROS 2 transform");
}
