//! Issue 11: hostile and careless input. Each test names a failure seen before it was fixed: an
//! option value that gave an absurd answer, text that would run in a shell or break XML, a message
//! that drove the terminal, a count that panicked.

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
        handeye()
            .args(["solve", file, "--setup", "eye-to-hand", option, value])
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

/// Tab- or semicolon-separated files got "missing column" with no hint about the separator.
#[test]
fn a_wrong_separator_is_named() {
    let dir = TempDir::new().unwrap();
    for (name, sep, word) in [("semi.csv", ";", "semicolons"), ("tab.csv", "\t", "tabs")] {
        let text = format!("{}\n{}\n", HEADER.replace(',', sep), GOOD.replace(',', sep));
        let err = solve_error(&dir, name, text.as_bytes());
        assert!(err.contains("missing column") && err.contains(word), "{err}");
    }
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
