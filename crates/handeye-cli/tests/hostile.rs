//! Issue 11: hostile and careless input. Each test names a failure seen before it was fixed: an
//! option value that gave an absurd answer, text that would run in a shell or break XML, a message
//! that drove the terminal, a count that panicked.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

mod common;

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn handeye() -> Command {
    Command::cargo_bin("handeye").unwrap()
}

fn moveit() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/moveit-eye-to-hand/stations.csv")
}

fn stderr_of(args: &[&str]) -> (i32, String) {
    let out = handeye().args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stderr).unwrap())
}

/// Absurd option values were taken: `--rot-noise-deg 1e300` printed a 300-digit σ,
/// `--robot-rot-noise-deg 1e300` ±0.000, `--min-rotation-deg 400` was accepted, and a negative
/// value after a space was read as an unknown argument instead of showing the range.
#[test]
fn absurd_option_values_are_refused_with_their_range() {
    let file = moveit();
    let file = file.to_str().unwrap();
    for (option, value, range) in [
        ("--rot-noise-deg", "1e300", "at most 45 degrees"),
        ("--rot-noise-deg", "-1", "above 0 and at most 45 degrees"),
        ("--rot-noise-deg", "0", "above 0"),
        ("--rot-noise-deg", "nan", "at most 45"),
        ("--trans-noise-mm", "inf", "at most 1000 mm"),
        ("--trans-noise-mm", "-0.5", "at most 1000 mm"),
        ("--robot-rot-noise-deg", "1e300", "from 0 to 45 degrees"),
        ("--robot-trans-noise-mm", "-1", "from 0 to 1000 mm"),
        ("--min-rotation-deg", "400", "below 180 degrees"),
        ("--min-rotation-deg", "180", "below 180 degrees"),
        ("--min-rotation-deg", "-3", "below 180 degrees"),
    ] {
        let (code, err) = stderr_of(&["solve", file, "--setup", "eye-to-hand", option, value]);
        assert_eq!(code, 2, "{option} {value}: {err}");
        assert!(
            err.contains("out of range") && err.contains(range),
            "{option} {value}: {err}"
        );
        assert!(!err.contains("unexpected argument"), "{option} {value}: {err}");
    }
    // The ends of the ranges are taken.
    for (option, value) in [
        ("--rot-noise-deg", "45"),
        ("--trans-noise-mm", "1000"),
        ("--robot-rot-noise-deg", "0"),
        ("--min-rotation-deg", "0"),
    ] {
        // A σ of a metre makes X undetermined, which is refused unless allowed.
        handeye()
            .args([
                "solve",
                file,
                "--setup",
                "eye-to-hand",
                "--allow-undetermined",
                option,
                value,
            ])
            .assert()
            .success();
    }
}

/// `simulate --stations 18446744073709551615` panicked (capacity overflow), and 1e9 aborted on
/// allocation.
#[test]
fn simulate_caps_its_station_count() {
    for n in ["18446744073709551615", "1000000000", "1000001", "0", "-5", "1e9"] {
        let (code, err) = stderr_of(&["simulate", "--stations", n]);
        assert_eq!(code, 2, "--stations {n}: {err}");
        assert!(err.contains("from 1 to 1000000"), "--stations {n}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    for (option, value) in [
        ("--rot-noise-deg", "1e300"),
        ("--outliers", "-0.1"),
        ("--trans-noise-mm", "-1"),
    ] {
        let (code, err) = stderr_of(&["simulate", "--stations", "5", option, value]);
        assert_eq!(code, 2, "{option} {value}: {err}");
        assert!(!err.contains("unexpected argument"), "{option} {value}: {err}");
    }
}

/// `--join` without `--sensor-file` was silently ignored.
#[test]
fn join_needs_a_sensor_file() {
    let file = moveit();
    let (code, err) = stderr_of(&["solve", file.to_str().unwrap(), "--join", "stamp"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--sensor-file"), "{err}");
}

/// ros2 output put frame names unquoted into a shell command and a Python string:
/// `--parent-frame 'base; rm -rf ~ #'` ran. Names outside ROS's rules are refused.
#[test]
fn frame_names_outside_ros_rules_are_refused() {
    let file = moveit();
    let file = file.to_str().unwrap();
    for (option, name, why) in [
        ("--parent-frame", "base; rm -rf ~ #", "not allowed in a ROS name"),
        ("--child-frame", "cam'era", "not allowed in a ROS name"),
        ("--child-frame", "cam\"><joint", "not allowed in a ROS name"),
        ("--child-frame", "/camera", "don't start with '/'"),
        ("--child-frame", "robot//camera", "no empty part"),
        ("--child-frame", "1camera", "starts with a letter"),
        ("--parent-frame", "", "can't be empty"),
    ] {
        for format in ["ros2", "urdf"] {
            let (code, err) = stderr_of(&[
                "solve",
                file,
                "--setup",
                "eye-to-hand",
                "--format",
                format,
                option,
                name,
            ]);
            assert_eq!(code, 2, "{option} {name:?}: {err}");
            assert!(err.contains(why), "{option} {name:?}: {err}");
        }
    }
}

/// The printed ROS 2 command, run by a POSIX shell with `ros2` standing in as a function, passes
/// exactly the arguments meant, a namespaced frame name included.
#[cfg(unix)]
#[test]
fn the_ros2_command_runs_as_printed() {
    let out = handeye()
        .args(["solve"])
        .arg(moveit())
        .args([
            "--setup",
            "eye-to-hand",
            "--format",
            "ros2",
            "--parent-frame",
            "robot_1/base_link",
            "--child-frame",
            "robot_1/camera",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let command = text.lines().find(|l| l.starts_with("ros2 run")).unwrap();
    let dir = TempDir::new().unwrap();
    let script = dir.path().join("run.sh");
    std::fs::write(&script, format!("ros2() {{ printf '%s\\n' \"$@\"; }}\n{command}\n")).unwrap();
    let ran = std::process::Command::new("sh").arg(&script).output().unwrap();
    let args = String::from_utf8(ran.stdout).unwrap();
    let args: Vec<&str> = args.lines().collect();
    assert_eq!(&args[..3], ["run", "tf2_ros", "static_transform_publisher"]);
    assert_eq!(
        &args[args.len() - 4..],
        ["--frame-id", "robot_1/base_link", "--child-frame-id", "robot_1/camera"]
    );
    assert_eq!(args.len(), 3 + 14 + 4);
    // The node name is a valid ROS node name: no slash.
    assert!(text.contains("name='handeye_robot_1_camera'"), "{text}");
}

/// Error messages echoed raw control characters from the input: an escape sequence in a cell
/// reached the terminal. They are shown escaped.
#[test]
fn control_characters_in_input_are_escaped_in_messages() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("bad.csv");
    let header = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,\
                  sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    std::fs::write(
        &file,
        format!("{header}\n\x1b[2J\x1b]0;owned\x07,0,0,1,0,0,0,0,0,0,1,0,0,0\n"),
    )
    .unwrap();
    let (code, err) = stderr_of(&["solve", file.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(!err.contains('\x1b') && !err.contains('\x07'), "{err:?}");
    assert!(err.contains("\\u{1b}"), "{err:?}");
    assert!(err.contains("bad.csv:2"), "{err:?}");
}

/// "only 1 stations".
#[test]
fn one_station_is_one_station() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("one.csv");
    let text = std::fs::read_to_string(moveit()).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    std::fs::write(&file, format!("{}\n{}\n", lines.next().unwrap(), lines.next().unwrap())).unwrap();
    let (code, err) = stderr_of(&["solve", file.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(err.contains("only 1 station;"), "{err}");
    assert!(!err.contains("1 stations"), "{err}");
}

const HEADER: &str = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,\
                      sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
const GOOD: &str = "0,0,0,1,0,0,0,0,0,0,1,0,0,0";
const BAD: &str = "0,0,0,1,0,0,0,0,0,x,1,0,0,0";

/// Writes `text` to `name` in `dir` and returns the error `solve` gives on it.
fn solve_error(dir: &TempDir, name: &str, text: &[u8]) -> String {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    let (code, err) = stderr_of(&["solve", path.to_str().unwrap()]);
    assert_ne!(code, 0, "{name}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// CRLF files reported one line too early, and a comment or blank line before a bad row shifted
/// its number.
#[test]
fn lines_are_counted_as_an_editor_counts_them() {
    let dir = TempDir::new().unwrap();
    let cases = [
        ("crlf.csv", format!("{HEADER}\r\n{GOOD}\r\n{GOOD}\r\n{BAD}\r\n"), 4),
        ("comment.csv", format!("{HEADER}\n{GOOD}\n# note\n\n{GOOD}\n{BAD}\n"), 6),
        ("leading.csv", format!("# top\n\n{HEADER}\n{GOOD}\n\n\n# x\n{BAD}\n"), 8),
        (
            "crlf-comments.csv",
            format!("# a\r\n{HEADER}\r\n# b\r\n\r\n{GOOD}\r\n{BAD}\r\n"),
            6,
        ),
    ];
    for (name, text, line) in cases {
        let err = solve_error(&dir, name, text.as_bytes());
        assert!(
            err.contains(&format!("{name}:{line}: column sensor_tz")),
            "{name}: {err}"
        );
    }
}

fn json_station(tz: &str) -> String {
    format!(
        "{{\"robot_tx\": 0, \"robot_ty\": 0, \"robot_tz\": 0, \"robot_qw\": 1, \"robot_qx\": 0, \"robot_qy\": 0, \
         \"robot_qz\": 0, \"sensor_tx\": 0, \"sensor_ty\": 0, \"sensor_tz\": {tz}, \"sensor_qw\": 1, \
         \"sensor_qx\": 0, \"sensor_qy\": 0, \"sensor_qz\": 0}}"
    )
}

/// JSON errors in a compact file gave no station index; a BOM made JSON unreadable while CSV took
/// it; duplicate keys in JSON or YAML were silently last-wins.
#[test]
fn json_and_yaml_errors_name_the_station_and_duplicates() {
    let dir = TempDir::new().unwrap();
    let compact = format!(
        "[{},{},{}]",
        json_station("0"),
        json_station("0"),
        json_station("\"x\"")
    );
    let err = solve_error(&dir, "compact.json", compact.as_bytes());
    assert!(err.contains("compact.json:1: station 3: column sensor_tz"), "{err}");

    let two = format!("\u{feff}[{},\n{}]", json_station("0"), json_station("0"));
    let err = solve_error(&dir, "bom.json", two.as_bytes());
    assert!(err.contains("only 2 stations"), "the BOM was not taken: {err}");
    let err = solve_error(
        &dir,
        "bom.csv",
        format!("\u{feff}{HEADER}\n{GOOD}\n{GOOD}\n").as_bytes(),
    );
    assert!(err.contains("only 2 stations"), "{err}");

    let twice = format!(
        "[{},\n{}]",
        json_station("0"),
        json_station("0").replace("\"robot_ty\": 0,", "\"robot_ty\": 0,\n\"robot_tx\": 5,")
    );
    let err = solve_error(&dir, "dup.json", twice.as_bytes());
    assert!(
        err.contains("dup.json:3: station 2: key 'robot_tx' appears twice"),
        "{err}"
    );

    let yaml = "- robot_tx: 0\n  robot_ty: 0\n- robot_tx: 1\n  robot_ty: 2\n  robot_tx: 5\n";
    let err = solve_error(&dir, "dup.yaml", yaml.as_bytes());
    assert!(
        err.contains("dup.yaml:5: station 2: key 'robot_tx' appears twice"),
        "{err}"
    );
}

/// Tab- or semicolon-separated files got "missing column" with a hint, and space-separated ones
/// (UR's RTDE recorder) with none. All three are read as the comma-separated file, with the same
/// answer; a separator that is none of them still gets the hint, and a decimal comma is named.
#[test]
fn tab_semicolon_and_space_separated_files_are_read() {
    let dir = TempDir::new().unwrap();
    let sim = dir.path().join("sim.csv");
    handeye()
        .args(["simulate", "--stations", "8", "--rot-noise-deg", "0.1", "--out"])
        .arg(&sim)
        .assert()
        .success();
    let text = std::fs::read_to_string(&sim).unwrap();
    let solve = |path: &std::path::Path| {
        let out = handeye()
            .arg("solve")
            .arg(path)
            .args(["--format", "json"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["transform"]["matrix"].clone()
    };
    let expected = solve(&sim);
    for (name, sep) in [
        ("semi.csv", ";"),
        ("tab.csv", "\t"),
        ("spaces.txt", "   "),
        ("space.csv", " "),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, text.replace(',', sep)).unwrap();
        assert_eq!(solve(&path), expected, "{name}");
    }
    let text = format!("{}\n{}\n", HEADER.replace(',', "|"), GOOD.replace(',', "|"));
    let err = solve_error(&dir, "bars.csv", text.as_bytes());
    assert!(err.contains("missing column") && err.contains("bars"), "{err}");
    let text = format!("{}\n{}\n", HEADER.replace(',', ";"), "0,5;0;0;1;0;0;0;0;0;0;1;0;0;0");
    let err = solve_error(&dir, "decimal.csv", text.as_bytes());
    assert!(
        err.contains("decimal.csv:2: ") && err.contains("decimal comma"),
        "{err}"
    );
}

/// `handeye solve /dev/zero` read without limit (7 GB in 20 s). Devices, FIFOs, folders and files
/// over the size limit are refused before they are read.
#[cfg(unix)]
#[test]
fn only_regular_files_of_bounded_size_are_read() {
    let dir = TempDir::new().unwrap();
    for path in ["/dev/zero", "/dev/null"] {
        let (code, err) = stderr_of(&["solve", path]);
        assert_eq!(code, 1, "{path}: {err}");
        assert!(err.contains("not a regular file"), "{path}: {err}");
    }
    let fifo = dir.path().join("pipe.csv");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let (code, err) = stderr_of(&["solve", fifo.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not a regular file"), "{err}");
    let (code, err) = stderr_of(&["solve", dir.path().to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("a folder"), "{err}");
    // A sparse file takes no room on disk.
    let big = dir.path().join("big.csv");
    std::fs::File::create(&big).unwrap().set_len(513 << 20).unwrap();
    let (code, err) = stderr_of(&["solve", big.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("larger than 512 MiB"), "{err}");
    let (code, err) = stderr_of(&[
        "solve",
        "--sensor-file",
        big.to_str().unwrap(),
        moveit().to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("larger than 512 MiB"), "{err}");
}

/// A recording that rotates the wrist about one axis only, with noise on both sides (so that its
/// motion axes are not exactly parallel), as a CSV: (quaternion w x y z, translation) per pose.
fn one_axis_csv(dir: &TempDir) -> PathBuf {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let mut state = 12345u64;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let x = Isometry3::from_parts(
        Translation3::new(0.05, -0.02, 0.11),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.2, 0.4)),
    );
    let base_t_target = Isometry3::from_parts(Translation3::new(0.6, 0.1, 0.0), UnitQuaternion::identity());
    let start = Isometry3::from_parts(
        Translation3::new(0.5, 0.0, 0.5),
        UnitQuaternion::from_scaled_axis(Vector3::new(3.0, 0.0, 0.0)),
    );
    let axis = Vector3::new(0.2, -0.1, 1.0).normalize();
    let mut noise = |rot_deg: f64, trans_m: f64| {
        let r = Vector3::new(uniform(), uniform(), uniform()) * rot_deg.to_radians() * 1.7;
        let t = Vector3::new(uniform(), uniform(), uniform()) * trans_m * 1.7;
        Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r))
    };
    let mut rows = vec![HEADER.replace(char::is_whitespace, "")];
    for k in 0..20 {
        let angle = -1.0 + 2.0 * k as f64 / 19.0;
        let shift = Vector3::new(0.01 * k as f64, -0.005 * k as f64, 0.004 * (k % 5) as f64);
        let step = Isometry3::from_parts(
            Translation3::from(shift),
            UnitQuaternion::from_scaled_axis(axis * angle),
        );
        let robot = start * step * noise(0.05, 1e-4);
        let sensor = noise(0.1, 1e-3) * ((robot * x).inverse() * base_t_target);
        let pose = |p: &Isometry3<f64>| {
            let (t, q) = (p.translation.vector, p.rotation);
            format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.w, q.i, q.j, q.k)
        };
        rows.push(format!("{},{}", pose(&robot), pose(&sensor)));
    }
    let path = dir.path().join("one-axis.csv");
    std::fs::write(&path, rows.join("\n") + "\n").unwrap();
    path
}

/// Noisy one-axis recordings were solved with a warning and exit 0, X up to 1.9 m off. They are
/// refused: exit 3, no transform, what is free (X's translation along the axis) and the options
/// that fix it; --allow-undetermined prints the answer with it held at 0 and marked free, and the
/// truth's height gives X.
#[test]
fn what_the_data_cannot_determine_is_refused() {
    let dir = TempDir::new().unwrap();
    let file = one_axis_csv(&dir);
    for format in ["text", "json", "ros2"] {
        let out = handeye()
            .arg("solve")
            .arg(&file)
            .args(["--format", format])
            .output()
            .unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(3), "{format}: {err}");
        assert!(
            out.stdout.is_empty(),
            "{format}: printed {}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(err.contains("every motion turns about one direction"), "{err}");
        assert!(err.contains("translation along k is not"), "{err}");
        assert!(err.contains("--target-height M or --sensor-offset M"), "{err}");
        assert!(err.contains("--allow-undetermined"), "{err}");
    }
    let json = |args: &[&str]| -> serde_json::Value {
        let out = handeye()
            .arg("solve")
            .arg(&file)
            .args(["--format", "json"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = json(&["--allow-undetermined"]);
    assert_eq!(v["constraints"][0]["source"], "free");
    assert_eq!(v["constraints"][0]["value_m"], 0.0);
    // The board lies at height 0 in the base frame, but the axis is tilted 11° from the base's z:
    // what is free is along k, and the answer with the truth's position given is within millimetres.
    let v = json(&["--target-position", "0.6,0.1,0"]);
    assert_eq!(v["constraints"][0]["quantity"], "target_position");
    let t: Vec<f64> = (0..3)
        .map(|i| v["transform"]["matrix"][i][3].as_f64().unwrap())
        .collect();
    let off = ((t[0] - 0.05).powi(2) + (t[1] + 0.02).powi(2) + (t[2] - 0.11).powi(2)).sqrt();
    assert!(off < 0.01, "{t:?}");
}

/// `report` drew an undetermined answer's transform like any other. The page is still written, for
/// its diagnosis, but with no transform on it (neither the result's nor any method's), and the
/// status is 3; a known height draws it.
#[test]
fn the_report_of_what_the_data_cannot_determine_shows_no_transform() {
    let dir = TempDir::new().unwrap();
    let file = one_axis_csv(&dir);
    let page = dir.path().join("page.html");
    let out = handeye()
        .arg("report")
        .arg(&file)
        .arg("--html")
        .arg(&page)
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("every motion turns about one direction") && err.contains("no transform"),
        "{err}"
    );
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("id=\"undetermined\""), "{html}");
    assert!(html.contains("parallel-rotation-axes"));
    assert!(!html.contains("id=\"result\""), "the result's table is drawn");
    assert!(html.contains("id=\"findings\"") && html.contains("id=\"methods\""));
    // No method's position either: ml's row says "not shown" where x, y, z were, the others that
    // only ml holds what is free.
    let methods = &html[html.find("id=\"methods\"").unwrap()..];
    let methods = &methods[..methods.find("</table>").unwrap()];
    assert_eq!(
        methods.matches("not shown").count() + methods.matches("only ml holds it").count(),
        methods.matches("<tr><th>").count() - 1,
        "{methods}"
    );
    handeye()
        .arg("report")
        .arg(&file)
        .arg("--html")
        .arg(&page)
        .args(["--force", "--target-height", "0"])
        .assert()
        .success();
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("id=\"result\"") && !html.contains("id=\"undetermined\""));
    assert!(
        html.contains("id=\"constraints\"") && html.contains("Held: the target"),
        "{html}"
    );
}

/// The recordings we ship, and simulate's runs, are not refused.
#[test]
fn ordinary_recordings_are_not_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    for name in ["moveit-eye-to-hand", "camodocal-eye-to-hand"] {
        handeye()
            .arg("solve")
            .arg(root.join(name).join("stations.csv"))
            .args(["--setup", "eye-to-hand"])
            .assert()
            .success();
    }
    let dir = TempDir::new().unwrap();
    let sim = dir.path().join("sim.csv");
    for (seed, noise) in [("1", "0"), ("2", "0.2")] {
        handeye()
            .args([
                "simulate",
                "--stations",
                "10",
                "--seed",
                seed,
                "--rot-noise-deg",
                noise,
                "--force",
                "--out",
            ])
            .arg(&sim)
            .assert()
            .success();
        handeye().arg("solve").arg(&sim).assert().success();
    }
}

/// A simulated recording's rows: (robot translation, robot quaternion w x y z, sensor translation,
/// sensor quaternion), as `simulate` writes them.
fn simulated_rows(dir: &TempDir, stations: &str, noise: &str) -> Vec<[f64; 14]> {
    let path = dir.path().join(format!("sim-{stations}-{noise}.csv"));
    handeye()
        .args([
            "simulate",
            "--stations",
            stations,
            "--seed",
            "4",
            "--rot-noise-deg",
            noise,
            "--out",
        ])
        .arg(&path)
        .arg("--trans-noise-mm")
        .arg(if noise == "0" { "0" } else { "1" })
        .assert()
        .success();
    std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            std::array::from_fn(|i| v[i])
        })
        .collect()
}

fn write_rows(dir: &TempDir, name: &str, header: &str, rows: &[Vec<f64>]) -> PathBuf {
    let path = dir.path().join(name);
    let body: Vec<String> = rows
        .iter()
        .map(|r| r.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","))
        .collect();
    std::fs::write(&path, format!("{header}\n{}\n", body.join("\n"))).unwrap();
    path
}

fn check_json(file: &Path, extra: &[&str]) -> serde_json::Value {
    let out = handeye()
        .arg("check")
        .arg(file)
        .args(extra)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `check` said "fail [inverted-robot-poses]" on perfect 3-station data, two readings tying.
#[test]
fn exact_data_has_no_convention_mistake() {
    let dir = TempDir::new().unwrap();
    let rows: Vec<Vec<f64>> = simulated_rows(&dir, "3", "0").iter().map(|r| r.to_vec()).collect();
    let file = write_rows(&dir, "three.csv", HEADER, &rows);
    let v = check_json(&file, &[]);
    assert_ne!(v["verdict"], "fail", "{v}");
}

/// x y z w quaternions on both sides, and transposed rotation matrices, passed as "ok".
#[test]
fn both_sides_misread_are_named() {
    let dir = TempDir::new().unwrap();
    let rows = simulated_rows(&dir, "15", "0.1");
    // Written x y z w, in the columns read as w x y z.
    let xyzw: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            let mut v = r.to_vec();
            for q in [3, 10] {
                let (w, x, y, z) = (r[q], r[q + 1], r[q + 2], r[q + 3]);
                v[q..q + 4].copy_from_slice(&[x, y, z, w]);
            }
            v
        })
        .collect();
    let file = write_rows(&dir, "xyzw.csv", HEADER, &xyzw);
    let v = check_json(&file, &[]);
    assert_eq!(v["verdict"], "fail", "{v}");
    assert!(
        common::finding_kinds(&v).contains(&"quaternion-order".to_string()),
        "{v}"
    );

    use nalgebra::{Quaternion, UnitQuaternion};
    let matrix_header = ["robot", "sensor"]
        .iter()
        .map(|side| {
            let mut cols = vec![format!("{side}_tx"), format!("{side}_ty"), format!("{side}_tz")];
            cols.extend((1..=3).flat_map(|i| (1..=3).map(move |j| format!("{side}_r{i}{j}"))));
            cols.join(",")
        })
        .collect::<Vec<_>>()
        .join(",");
    for (name, transpose) in [
        ("rows.csv", [false, false]),
        ("transposed.csv", [true, true]),
        ("robot-t.csv", [true, false]),
    ] {
        let written: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| {
                let mut v = vec![];
                for (k, (t, q)) in [(0, 3), (7, 10)].into_iter().enumerate() {
                    let m = UnitQuaternion::from_quaternion(Quaternion::new(r[q], r[q + 1], r[q + 2], r[q + 3]))
                        .to_rotation_matrix()
                        .into_inner();
                    let m = if transpose[k] { m.transpose() } else { m };
                    v.extend_from_slice(&r[t..t + 3]);
                    v.extend((0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])));
                }
                v
            })
            .collect();
        let file = write_rows(&dir, name, &matrix_header, &written);
        let v = check_json(&file, &["--robot-rotation", "matrix3", "--sensor-rotation", "matrix3"]);
        if transpose == [false, false] {
            assert_eq!(v["verdict"], "ok", "{name}: {v}");
        } else {
            assert_eq!(v["verdict"], "fail", "{name}: {v}");
            assert!(
                common::finding_kinds(&v).contains(&"transposed-rotations".to_string()),
                "{name}: {v}"
            );
        }
    }
}

/// Both sides in millimetres gave a camera 44 m from the flange with no warning, and `check` said
/// "ok". Both now say "units?".
#[test]
fn an_implausible_mounting_is_questioned() {
    let dir = TempDir::new().unwrap();
    let rows: Vec<Vec<f64>> = simulated_rows(&dir, "15", "0.1")
        .iter()
        .map(|r| {
            let mut v = r.to_vec();
            for t in [0, 1, 2, 7, 8, 9] {
                v[t] *= 1000.0;
            }
            v
        })
        .collect();
    let file = write_rows(&dir, "mm.csv", HEADER, &rows);
    let v = check_json(&file, &[]);
    assert!(
        common::finding_kinds(&v).contains(&"implausible-translation".to_string()),
        "{v}"
    );
    assert_ne!(v["verdict"], "ok");
    let out = handeye()
        .arg("solve")
        .arg(&file)
        .args(["--format", "json", "--allow-undetermined"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["diagnostics"]["warnings"].as_array().unwrap();
    let found = w.iter().find(|w| w["kind"] == "implausible-translation");
    assert!(
        found.is_some_and(|w| w["message"].as_str().unwrap().contains("units?")),
        "{w:?}"
    );
}

// Issue 19: hostile input, round two (camera files, URDF and DH files, YAML depth and size).

fn write(dir: &TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn ur5e_joints() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/kinematics/ur5e-joints.csv")
}

/// A URDF of `n` revolute joints in a chain, each `joint` written by `joint(k)` (or the default).
fn chain_urdf(n: usize, joint: impl Fn(usize) -> Option<String>) -> String {
    let mut s = String::from("<robot name=\"r\">\n<link name=\"l0\"/>\n");
    for k in 1..=n {
        s.push_str(&format!("<link name=\"l{k}\"/>\n"));
        s.push_str(&joint(k).unwrap_or_else(|| {
            format!(
                "<joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{k}\"/>\
                 <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/></joint>\n",
                k - 1
            )
        }));
    }
    s.push_str("</robot>\n");
    s
}

fn fk(dir: &TempDir, urdf: &str, joints: &str) -> (i32, String, String) {
    let kinematics = write(dir, "robot.urdf", urdf);
    let angles = write(dir, "joints.csv", joints);
    let out = handeye()
        .args([
            "fk",
            angles.to_str().unwrap(),
            "--kinematics",
            kinematics.to_str().unwrap(),
        ])
        .timeout(std::time::Duration::from_secs(120))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Deeply nested XML overflowed the stack (SIGABRT) in the URDF and camera readers; deep YAML flow
/// collections took quadratic time in the station, DH and camera readers.
#[test]
fn deep_nesting_is_refused_at_its_line() {
    let dir = TempDir::new().unwrap();
    let deep_xml = format!(
        "<robot name=\"r\">\n{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let (code, _, err) = fk(&dir, &deep_xml, "joint_1\n0\n");
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("robot.urdf:2: nested more than 64 levels deep"), "{err}");

    let camera = write(
        &dir,
        "camera.xml",
        &format!("{}{}", "<a>".repeat(20_000), "</a>".repeat(20_000)),
    );
    let (code, err) = stderr_of(&[
        "simulate",
        "--stations",
        "3",
        "--images",
        dir.path().join("pictures").to_str().unwrap(),
        "--camera",
        camera.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("camera.xml") && err.contains("nested more than 64 levels deep"),
        "{err}"
    );

    let deep_yaml = format!("- robot_tx: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    let stations = write(&dir, "stations.yaml", &deep_yaml);
    let out = handeye()
        .args(["solve", stations.to_str().unwrap()])
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("stations.yaml:1: nested more than 64 levels deep"),
        "{err}"
    );

    let dh = write(
        &dir,
        "table.yaml",
        &format!("convention: standard\njoints: {}\n", "{".repeat(50_000)),
    );
    let out = handeye()
        .args([
            "fk",
            ur5e_joints().to_str().unwrap(),
            "--kinematics",
            dh.to_str().unwrap(),
        ])
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("table.yaml:2: nested more than 64 levels deep"), "{err}");
}

/// Reading a URDF, and the joint columns of a chain that long, was quadratic in its length (100,000
/// joints: 292 s): a line number was found by counting from the start for every joint, and each
/// column and link was looked up in a list. 50,000 joints now take a few seconds; before, minutes.
#[test]
fn a_long_chain_is_read_in_linear_time() {
    let dir = TempDir::new().unwrap();
    let n = 50_000;
    let header: Vec<String> = (1..=n).map(|k| format!("joint_{k}")).collect();
    let values = vec!["0.001"; n];
    let joints = format!("{}\n{}\n", header.join(","), values.join(","));
    let kinematics = write(&dir, "robot.urdf", &chain_urdf(n, |_| None));
    let angles = write(&dir, "joints.csv", &joints);
    let out = handeye()
        .args([
            "fk",
            angles.to_str().unwrap(),
            "--kinematics",
            kinematics.to_str().unwrap(),
        ])
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // A chain of 0.1 m links along z, each turned 0.001 rad about it: the tip 5 km up.
    let text = String::from_utf8(out.stdout).unwrap();
    let row: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((row[2] - 0.1 * n as f64).abs() < 1e-6, "{row:?}");
}

/// URDF numbers were not checked: an axis of 1e200 overflowed its norm (fk printed non-rotations),
/// an origin of 1e300 printed a 301-digit translation, a joint named twice was driven by one column,
/// and a joint column beyond the chain was ignored.
#[test]
fn urdf_numbers_and_names_are_checked() {
    let dir = TempDir::new().unwrap();
    let with = |k: usize, axis: &str, xyz: &str| {
        (k == 2).then(|| {
            format!(
                "<joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/><origin xyz=\"{xyz}\"/>\
                 <axis xyz=\"{axis}\"/></joint>\n"
            )
        })
    };
    let joints = "joint_1,joint_2\n0.3,0.4\n";
    let (code, huge_axis, err) = fk(&dir, &chain_urdf(2, |k| with(k, "0 0 1e200", "0 0 0.1")), joints);
    assert_eq!(code, 0, "{err}");
    let (_, unit_axis, _) = fk(&dir, &chain_urdf(2, |k| with(k, "0 0 1", "0 0 0.1")), joints);
    assert_eq!(huge_axis, unit_axis);

    let (code, out, err) = fk(&dir, &chain_urdf(2, |k| with(k, "0 0 1", "0 0 1e300")), joints);
    assert_eq!(code, 1, "{out}{err}");
    assert!(err.contains("robot.urdf:6: joint 'j2' has a length beyond"), "{err}");

    let twice = chain_urdf(2, |k| {
        (k == 2).then(|| {
            "<joint name=\"j1\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/><axis xyz=\"0 0 1\"/>\
             </joint>\n"
                .to_string()
        })
    });
    let (code, _, err) = fk(&dir, &twice, "j1\n0.1\n");
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("robot.urdf:6: not a URDF robot description: a second joint named 'j1'"),
        "{err}"
    );

    let (code, _, err) = fk(&dir, &chain_urdf(2, |_| None), "joint_1,joint_2,joint_3\n0.1,0.2,0.3\n");
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("column 'joint_3' names no joint of the chain"), "{err}");
}

/// A camera file had the station files' 512 MiB cap (a 100 MB YAML reached 8.8 GB and aborted), no
/// upper bound on a ViSP picture's size (4e9 × 4e9 aborted on a 192 GB allocation), and any focal
/// length or distortion; its faults were called a station file's ("cannot read: cannot read: … name
/// a station file").
#[test]
fn camera_files_are_bounded_and_their_values_checked() {
    let dir = TempDir::new().unwrap();
    let simulate_with = |camera: &Path| {
        let out = handeye()
            .args(["simulate", "--stations", "3", "--images"])
            .arg(dir.path().join("pictures"))
            .arg("--camera")
            .arg(camera)
            .timeout(std::time::Duration::from_secs(60))
            .output()
            .unwrap();
        (out.status.code().unwrap_or(-1), String::from_utf8(out.stderr).unwrap())
    };
    let yaml = |w: &str, h: &str, k: &str, d: &str| {
        format!(
            "image_width: {w}\nimage_height: {h}\ncamera_matrix: {{rows: 3, cols: 3, data: [{k}]}}\n\
             distortion_coefficients: {{rows: 1, cols: 5, data: [{d}]}}\n"
        )
    };
    let visp = |w: &str| {
        format!(
            "<root><camera><image_width>{w}</image_width><image_height>{w}</image_height><model>\
             <type>perspectiveProjWithoutDistortion</type><px>600</px><py>600</py><u0>320</u0><v0>240</v0></model>\
             </camera></root>"
        )
    };
    let fine = "610, 0, 320, 0, 610, 240, 0, 0, 1";
    for (name, text, says) in [
        (
            "visp.xml",
            visp("4000000000"),
            "image_width: beyond the largest picture read",
        ),
        (
            "huge.yml",
            yaml("100000", "100000", fine, "0, 0, 0, 0, 0"),
            "image_width: beyond the largest picture read",
        ),
        (
            "tiny-focal.yml",
            yaml("640", "480", "1e-300, 0, 320, 0, 1e-300, 240, 0, 0, 1", "0, 0, 0, 0, 0"),
            "camera_matrix: the focal lengths (fx, fy) must be between",
        ),
        (
            "wild-k1.yml",
            yaml("640", "480", fine, "1e30, 0, 0, 0, 0"),
            "distortion_coefficients: k1 k2 k3 beyond",
        ),
        (
            "skew.yml",
            yaml("640", "480", "610, 5, 320, 0, 610, 240, 0, 0, 1", "0, 0, 0, 0, 0"),
            "camera_matrix: not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1]",
        ),
        (
            "far-centre.yml",
            yaml("640", "480", "610, 0, 5000, 0, 610, 240, 0, 0, 1", "0, 0, 0, 0, 0"),
            "camera_matrix: the principal point",
        ),
    ] {
        let (code, err) = simulate_with(&write(&dir, name, &text));
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains(&format!("{name}: {says}")), "{name}: {err}");
    }
    // A file far beyond any camera's few hundred bytes, a folder and a FIFO: named as a camera file's faults.
    let big = dir.path().join("big.yml");
    std::fs::File::create(&big).unwrap().set_len(100 << 20).unwrap();
    let (code, err) = simulate_with(&big);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("big.yml: cannot read: larger than 1 MiB, the most a camera file may be"),
        "{err}"
    );
    let (code, err) = simulate_with(dir.path());
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cannot read: a folder; name a camera file"), "{err}");
    assert!(
        !err.contains("cannot read: cannot read") && !err.contains("station"),
        "{err}"
    );
}

/// A YAML station file is read whole at about 15 times its size (500,000 stations: 3.1 GB):
/// beyond 64 MiB it is refused, with the formats that are read a station at a time.
#[test]
fn a_yaml_station_file_has_a_cap_of_its_own() {
    let dir = TempDir::new().unwrap();
    let big = dir.path().join("big.yaml");
    let mut text = String::with_capacity(65 << 20);
    while text.len() <= 64 << 20 {
        text.push_str("# padding, as a long recording's YAML would be long\n");
    }
    std::fs::write(&big, text).unwrap();
    let (code, err) = stderr_of(&["solve", big.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("at most 64 MiB") && err.contains("as CSV or JSON"),
        "{err}"
    );
}

/// `check` said "ok" on poses paired with the wrong stations (sensor rows shuffled) where `solve`
/// found a 56° RMS Lemma-4 mismatch; so with joints.
#[test]
fn check_names_mispaired_poses() {
    let dir = TempDir::new().unwrap();
    // The sensor rows turned one place: each robot pose paired with the next station's sensor pose.
    let shift = |text: &str, sensor_from: usize| {
        let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        let (header, rows) = (lines[0], &lines[1..]);
        let split = |l: &str| -> (String, String) {
            let fields: Vec<&str> = l.split(',').collect();
            (fields[..sensor_from].join(","), fields[sensor_from..].join(","))
        };
        let mut out = format!("{header}\n");
        for k in 0..rows.len() {
            let (robot, _) = split(rows[k]);
            let (_, sensor) = split(rows[(k + 1) % rows.len()]);
            out.push_str(&format!("{robot},{sensor}\n"));
        }
        out
    };
    let moveit_text = std::fs::read_to_string(moveit()).unwrap();
    let shifted = write(&dir, "shifted.csv", &shift(&moveit_text, 7));
    let report = check_json(&shifted, &["--setup", "eye-to-hand"]);
    assert_eq!(report["verdict"], "fail", "{report}");
    assert_eq!(report["findings"][0]["kind"], "mispaired-poses", "{report}");
    // As recorded, no such finding.
    let report = check_json(&moveit(), &["--setup", "eye-to-hand"]);
    assert!(!report.to_string().contains("mispaired"), "{report}");

    let joints_text = std::fs::read_to_string(ur5e_joints()).unwrap();
    let shifted = write(&dir, "joints.csv", &shift(&joints_text, 6));
    let report = check_json(
        &shifted,
        &["--robot-joints", "--robot-model", "ur5e", "--angles", "deg"],
    );
    assert_eq!(report["verdict"], "fail", "{report}");
    assert!(
        report["findings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["kind"] == "mispaired-poses"),
        "{report}"
    );
}

/// Two outputs naming one file through two spellings overwrote each other.
#[test]
fn one_file_under_two_spellings_is_refused() {
    let dir = TempDir::new().unwrap();
    std::fs::create_dir(dir.path().join("out")).unwrap();
    let a = dir.path().join("out/a.csv");
    let b = dir.path().join("out/../out/a.csv");
    let (code, err) = stderr_of(&[
        "simulate",
        "--stations",
        "5",
        "--out",
        a.to_str().unwrap(),
        "--truth",
        b.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--out and --truth name the same file"), "{err}");
    assert!(!a.exists());
}

/// Values the argument parser checks (`--method`, `--target`, `--robot-model`, `--robot-rotation`,
/// `--robot-format`) were echoed with raw control characters.
#[test]
fn values_the_parser_refuses_are_escaped() {
    for option in [
        "--method",
        "--robot-model",
        "--robot-rotation",
        "--robot-format",
        "--setup",
    ] {
        let (code, err) = stderr_of(&["solve", moveit().to_str().unwrap(), option, "x\u{1b}[31my\u{7}"]);
        assert_eq!(code, 2, "{option}: {err}");
        assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{option}: {err:?}");
        assert!(err.contains("x\\u{1b}[31my\\u{7}"), "{option}: {err:?}");
    }
    let (code, err) = stderr_of(&["solve", moveit().to_str().unwrap(), "--target", "chessboard:\u{1b}[2J"]);
    assert_eq!(code, 2, "{err}");
    assert!(!err.contains('\u{1b}'), "{err:?}");
}

/// A 200 MB header cell was echoed whole in the error (1.2 GB RSS); `--kinematics /etc/passwd`
/// echoed the file; CR-only line endings were all line 1; a duplicate key in a YAML flow mapping
/// had no line.
#[test]
fn messages_quote_little_and_place_what_they_quote() {
    let dir = TempDir::new().unwrap();
    let cell = "x".repeat(2_000_000);
    let long = write(&dir, "long.csv", &format!("{cell},robot_ty\n1,2\n"));
    let (code, err) = stderr_of(&["solve", long.to_str().unwrap()]);
    assert_eq!(code, 1, "{}", &err[..200.min(err.len())]);
    assert!(err.len() < 2_000, "{} bytes", err.len());
    assert!(err.contains("more bytes)"), "{err}");

    let (code, err) = stderr_of(&["fk", ur5e_joints().to_str().unwrap(), "--kinematics", "/etc/passwd"]);
    assert_eq!(code, 1, "{err}");
    assert!(!err.contains("root:") && err.contains("not a DH table"), "{err}");

    let header = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    let row = "0,0,0,1,0,0,0,0,0,0,1,0,0,0";
    let cr = write(
        &dir,
        "cr.csv",
        &format!("{header}\r{row}\r{row}\r0,0,x,1,0,0,0,0,0,0,1,0,0,0\r"),
    );
    let (code, err) = stderr_of(&["solve", cr.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("cr.csv:4: column robot_tz: 'x' is not a number"), "{err}");

    let flow = write(
        &dir,
        "flow.yaml",
        &format!(
            "- {{{}}}\n- {{robot_tx: 0, robot_tx: 1}}\n",
            header
                .split(',')
                .map(|k| format!("{k}: 0"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    );
    let (code, err) = stderr_of(&["solve", flow.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("flow.yaml:2: station 2: key 'robot_tx' appears twice"),
        "{err}"
    );
}

/// A JSON station file given with pictures was read as CSV, and its first line called a joint column.
#[test]
fn pictures_come_with_a_csv_station_file() {
    let dir = TempDir::new().unwrap();
    let json = write(&dir, "joints.json", "[{\"shoulder_pan_joint\": 1}]\n");
    let (code, err) = stderr_of(&[
        "solve",
        json.to_str().unwrap(),
        "--robot-joints",
        "--robot-model",
        "ur5e",
        "--target",
        "chessboard:9x6:0.025",
        "--calibrate-camera",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("joints.json: stations with pictures are read from CSV"),
        "{err}"
    );
}
