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
/// refused: exit 3, no transform, the undetermined direction and why ("parallel"), and the motion
/// to add; --allow-undetermined prints the answer with its σ.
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
        assert!(err.contains("not determined well enough"), "{err}");
        assert!(err.contains("parallel"), "{err}");
        assert!(err.contains("next station worth recording"), "{err}");
        assert!(err.contains("--allow-undetermined"), "{err}");
    }
    let out = handeye()
        .arg("solve")
        .arg(&file)
        .args(["--format", "json", "--allow-undetermined"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let sigma = v["uncertainty"]["translation_mm_1sigma"].as_array().unwrap();
    let worst = sigma.iter().map(|s| s.as_f64().unwrap()).fold(0.0, f64::max);
    assert!(worst > 25.0, "{sigma:?}");
    // Limits above its σ take it.
    let rot = v["uncertainty"]["rotation_deg_1sigma"].as_array().unwrap();
    let worst_rot = rot.iter().map(|s| s.as_f64().unwrap()).fold(0.0, f64::max);
    handeye()
        .arg("solve")
        .arg(&file)
        .args([
            "--max-rot-sigma-deg",
            &format!("{}", (worst_rot * 2.0).clamp(2.0, 45.0)),
        ])
        .args(["--max-trans-sigma-mm", &format!("{}", (worst * 2.0).min(1000.0))])
        .assert()
        .code(if worst * 2.0 <= 1000.0 && worst_rot * 2.0 <= 45.0 {
            0
        } else {
            3
        });
}

/// `report` drew an undetermined answer's transform like any other. The page is still written, for
/// its diagnosis, but with no transform on it (neither the result's nor any method's), and the
/// status is 3; --allow-undetermined draws it.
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
    assert!(err.contains("parallel") && err.contains("no transform"), "{err}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("id=\"undetermined\""), "{html}");
    assert!(html.contains("parallel"));
    assert!(!html.contains("id=\"result\""), "the result's table is drawn");
    assert!(html.contains("id=\"findings\"") && html.contains("id=\"methods\""));
    // No method's position either: each row says "not shown" where x, y, z were.
    let methods = &html[html.find("id=\"methods\"").unwrap()..];
    let methods = &methods[..methods.find("</table>").unwrap()];
    assert_eq!(
        methods.matches("not shown").count(),
        methods.matches("<tr><th>").count() - 1
    );
    handeye()
        .arg("report")
        .arg(&file)
        .arg("--html")
        .arg(&page)
        .args(["--force", "--allow-undetermined"])
        .assert()
        .success();
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("id=\"result\"") && !html.contains("id=\"undetermined\""));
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
