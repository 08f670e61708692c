//! The `handeye` command as other programs use it: its contract, and every error path.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

mod common;

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

const HEADER: &str = "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";

fn handeye() -> Command {
    Command::cargo_bin("handeye").unwrap()
}

fn simulate(dir: &Path, setup: &str, extra: &[&str]) -> (PathBuf, PathBuf) {
    let (out, truth) = (
        dir.join(format!("{setup}.csv")),
        dir.join(format!("{setup}.truth.json")),
    );
    handeye()
        .args(["simulate", "--setup", setup, "--seed", "5"])
        .args(if extra.contains(&"--stations") {
            &[][..]
        } else {
            &["--stations", "12"][..]
        })
        .args(extra)
        .arg("--out")
        .arg(&out)
        .arg("--truth")
        .arg(&truth)
        .assert()
        .success();
    (out, truth)
}

fn solve_json(file: &Path, setup: &str) -> Value {
    solve_with(file, &["--setup", setup])
}

fn matrix(v: &Value) -> nalgebra::Matrix4<f64> {
    let rows = v["matrix"].as_array().unwrap();
    nalgebra::Matrix4::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

#[test]
fn simulated_runs_are_solved_exactly_in_both_setups() {
    let dir = TempDir::new().unwrap();
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (csv, truth) = simulate(dir.path(), setup, &[]);
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(truth).unwrap()).unwrap();
        let got = solve_json(&csv, setup);
        assert_eq!(got["setup"], setup);
        assert_eq!(got["method"], "ml", "the default method");
        assert_eq!(got["stations"], 12);
        assert_eq!(got["motions_used"], 66);
        for key in ["transform", "target"] {
            let err = (matrix(&got[key]) - matrix(&truth[key])).abs().max();
            assert!(err < 1e-9, "{setup} {key}: {err:e}");
            assert_eq!(got[key]["name"], truth[key]["name"]);
        }
        let t = &got["transform"];
        let m = matrix(t);
        for i in 0..3 {
            assert_eq!(t["translation"][i].as_f64().unwrap(), m[(i, 3)]);
        }
        let q = &t["quaternion"];
        let n: f64 = ["w", "x", "y", "z"]
            .iter()
            .map(|k| q[k].as_f64().unwrap().powi(2))
            .sum();
        assert!((n - 1.0).abs() < 1e-12);
        assert!(got["residuals"]["rms_translation_mm"].as_f64().unwrap() < 1e-6);
        assert_eq!(got["residuals"]["stations"].as_array().unwrap().len(), 12);
        assert_eq!(
            got["diagnostics"]["solvability"]["motions"].as_array().unwrap().len(),
            66
        );
        let det = got["diagnostics"]["uniqueness"]["det_ctc"].as_f64().unwrap();
        assert!(det > 0.0 && det <= 12.0 + 1e-9);
    }
}

#[test]
fn text_output_names_frames_and_units() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-to-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--setup", "eye-to-hand"])
        .assert()
        .success()
        .stdout(predicate::str::contains("X = base_T_sensor"))
        .stdout(predicate::str::contains("gripper_T_target"))
        .stdout(predicate::str::contains("translation [m]"))
        .stdout(predicate::str::contains("Theorem 4"))
        .stdout(predicate::str::contains("NaN").not());
}

#[test]
fn json_input_gives_the_same_answer_as_csv() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Value> = lines
        .map(|l| {
            let obj: serde_json::Map<String, Value> = names
                .iter()
                .zip(l.split(','))
                .map(|(k, v)| (k.to_string(), Value::from(v.parse::<f64>().unwrap())))
                .collect();
            Value::Object(obj)
        })
        .collect();
    for (name, doc) in [
        ("list.json", Value::Array(rows.clone())),
        ("wrapped.json", serde_json::json!({"stations": rows})),
    ] {
        let json = dir.path().join(name);
        std::fs::write(&json, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        let a = solve_json(&csv, "eye-in-hand");
        let b = solve_json(&json, "eye-in-hand");
        assert_eq!(a["transform"], b["transform"]);
    }
}

/// Writes `body` after the header into a CSV and returns the failure's stderr, checking the exit code.
fn fails(dir: &TempDir, name: &str, content: &str, code: i32) -> String {
    let path = dir.path().join(name);
    std::fs::write(&path, content).unwrap();
    let err = fails_file(&path, &[], code);
    // NaN may appear only where the user wrote it.
    assert!(content.contains("NaN") || !err.contains("NaN"), "{err}");
    err
}

/// `solve FILE ARGS` fails with `code`, printing nothing on stdout and no panic; its stderr.
fn fails_file(path: &Path, args: &[&str], code: i32) -> String {
    let out = handeye().arg("solve").arg(path).args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stdout.is_empty(),
        "printed a result: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Each (file name, content, expected `:LINE: message` after the path) fails with status 1.
fn expect_located_errors(dir: &TempDir, cases: &[(&str, String, &str)]) {
    for (name, content, expect) in cases {
        // Too few stations leave X undetermined, whatever the file: the status of undetermined
        // answers (3), still at the file's line.
        let code = if expect.contains("at least 3 are needed") || expect.contains(" only 2 stations") {
            3
        } else {
            1
        };
        let err = fails(dir, name, content, code);
        let want = format!("{}{expect}", dir.path().join(name).display());
        assert!(err.contains(&want), "{name}: wanted '{want}' in: {err}");
    }
}

const ROW: &str = "0.1,0.2,0.3,1,0,0,0,0.4,0.5,0.6,0,1,0,0";

#[test]
fn bad_input_names_file_and_line() {
    let dir = TempDir::new().unwrap();
    let rows = format!("{ROW}\n{ROW}\n{ROW}\n");
    let cases = [
        (
            "missing.csv",
            format!("{}\n{rows}", HEADER.replace(",robot_qz", "")),
            ":1: missing column 'robot_qz'",
        ),
        (
            "word.csv",
            format!("{HEADER}\n{ROW}\n{}\n", ROW.replacen("0.5", "abc", 1)),
            ":3: column sensor_ty: 'abc' is not a number",
        ),
        (
            "nan.csv",
            format!("{HEADER}\n{ROW}\n{ROW}\n{}\n", ROW.replacen("0.4", "NaN", 1)),
            ":4: column sensor_tx: 'NaN' is not a finite number",
        ),
        (
            "inf.csv",
            format!("{HEADER}\n{}\n", ROW.replacen("0.1", "inf", 1)),
            ":2: column robot_tx: 'inf' is not a finite number",
        ),
        (
            "quat.csv",
            format!("{HEADER}\n{ROW}\n{}\n", ROW.replacen("1,0,0,0", "1,0.1,0,0", 1)),
            ":3: robot quaternion",
        ),
        (
            "ragged.csv",
            format!("{HEADER}\n{ROW}\n{ROW},7\n{ROW}\n"),
            ":3: this row has 15 fields but the header has 14",
        ),
        (
            "short.csv",
            format!("{HEADER}\n{ROW}\n0.1,0.2\n"),
            ":3: this row has 2 fields",
        ),
        (
            "few.csv",
            format!("{HEADER}\n{ROW}\n{ROW}\n"),
            ":3: only 2 stations; at least 3 are needed",
        ),
        ("empty.csv", String::new(), ":1: empty file"),
        (
            "dup.csv",
            format!("{HEADER},robot_tx\n{ROW},0\n"),
            ":1: column 'robot_tx' appears more than once",
        ),
    ];
    expect_located_errors(&dir, &cases);
    let nonunit = fails(
        &dir,
        "norm.csv",
        &format!(
            "{HEADER}\n{ROW}\n{ROW}\n{}\n",
            ROW.replacen("0,1,0,0", "0,1.00001,0,0", 1)
        ),
        1,
    );
    assert!(
        nonunit.contains(":4: sensor quaternion") && nonunit.contains("norm"),
        "{nonunit}"
    );
}

#[test]
fn bad_json_names_file_and_line() {
    let dir = TempDir::new().unwrap();
    let station = |tx: &str| {
        format!(
            "{{\"robot_tx\": {tx}, \"robot_ty\": 0, \"robot_tz\": 0, \"robot_qw\": 1, \"robot_qx\": 0, \"robot_qy\": 0, \"robot_qz\": 0, \
             \"sensor_tx\": 0, \"sensor_ty\": 0, \"sensor_tz\": 0, \"sensor_qw\": 1, \"sensor_qx\": 0, \"sensor_qy\": 0, \"sensor_qz\": 0}}"
        )
    };
    let cases = [
        (
            "syntax.json",
            format!("[\n{},\n{}\n", station("0"), station("0")),
            ":4: not a station list",
        ),
        (
            "word.json",
            format!("[\n{},\n{}\n]", station("0"), station("\"x\"")),
            ":3: station 2: column robot_tx: 'x' is not a number",
        ),
        (
            "nan.json",
            format!("[\n{},\n{}\n]", station("0"), station("NaN")),
            ":3:",
        ),
        (
            "few.json",
            format!("[\n{},\n{}\n]", station("0"), station("1")),
            ":3: only 2 stations",
        ),
        ("shape.json", "{\"poses\": []}".to_string(), ":1: not a station list"),
    ];
    expect_located_errors(&dir, &cases);
}

#[test]
fn unreadable_file() {
    handeye()
        .args(["solve", "/nonexistent/stations.csv"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("/nonexistent/stations.csv: cannot read"));
}

#[test]
fn parallel_axes_are_refused_with_their_own_status() {
    let dir = TempDir::new().unwrap();
    // Every robot pose rotates about base z only; the sensor poses are consistent with X = identity
    // and base_T_target = identity, so OBJ = T6⁻¹.
    let mut csv = format!("{HEADER}\n");
    for i in 0..5 {
        let half = 0.3 * i as f64;
        let (s, c) = half.sin_cos();
        let (tx, ty, tz) = (0.1 * i as f64, 0.05, 0.2);
        // inverse of (Rz(2·half), t): rotation Rz(−2·half), translation −Rᵀt
        let ang = 2.0 * half;
        let (sa, ca) = ang.sin_cos();
        let (ix, iy, iz) = (-(ca * tx + sa * ty), -(-sa * tx + ca * ty), -tz);
        csv.push_str(&format!("{tx},{ty},{tz},{c},0,0,{s},{ix},{iy},{iz},{c},0,0,{}\n", -s));
    }
    // Turns about z with translations: the rotation is determined, the height is not.
    let err = fails(&dir, "parallel.csv", &csv, 3);
    assert!(err.contains("every motion turns about one direction"), "{err}");
    assert!(
        err.contains("translation along k is not") && err.contains("--target-height M"),
        "{err}"
    );
    // Without rotation at all, the same status and a message that says so.
    let mut still = format!("{HEADER}\n");
    for i in 0..4 {
        still.push_str(&format!(
            "{},0,0,1,0,0,0,{},0,0,1,0,0,0\n",
            0.1 * i as f64,
            -0.1 * i as f64
        ));
    }
    let err = fails(&dir, "still.csv", &still, 3);
    assert!(err.contains("no motion rotates"), "{err}");
}

#[test]
fn unknown_method_and_setup_list_the_valid_ones() {
    handeye()
        .args(["solve", "x.csv", "--method", "magic"])
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("unknown method 'magic'").and(predicate::str::contains(
                "ml, shiu-ahmad, tsai, park, horaud, andreff, daniilidis, shah, li, all",
            )),
        );
    handeye()
        .args(["solve", "x.csv", "--setup", "eye-on-hand"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("eye-in-hand").and(predicate::str::contains("eye-to-hand")));
    handeye()
        .args(["simulate", "--stations", "5", "--rot-noise-deg", "-1"])
        .assert()
        .code(2);
    handeye()
        .args(["simulate", "--stations", "5", "--rot-noise-deg", "nan"])
        .assert()
        .code(2);
}

/// A link is never written through: without --force it is refused like any existing file (a
/// dangling one too, which `exists()` would call free); with --force the link itself is replaced by
/// the new file, and what it points to is left alone. No temporary file is left behind.
#[cfg(unix)]
#[test]
fn outputs_are_never_written_through_a_symbolic_link() {
    let dir = TempDir::new().unwrap();
    let precious = dir.path().join("precious.csv");
    std::fs::write(&precious, "precious").unwrap();
    let data = simulate(dir.path(), "eye-in-hand", &[]).0;
    let make_links = || {
        let link = dir.path().join("link.csv");
        let dangling = dir.path().join("dangling.csv");
        for l in [&link, &dangling] {
            let _ = std::fs::remove_file(l);
        }
        std::os::unix::fs::symlink(&precious, &link).unwrap();
        std::os::unix::fs::symlink(dir.path().join("nowhere.csv"), &dangling).unwrap();
        [link, dangling]
    };
    type Arguments<'a> = &'a dyn Fn(&Path) -> Vec<std::ffi::OsString>;
    let writers: [Arguments; 4] = [
        &|out| {
            vec![
                "simulate".into(),
                "--stations".into(),
                "5".into(),
                "--out".into(),
                out.into(),
            ]
        },
        &|out| {
            let fresh = dir.path().join("fresh.csv");
            let _ = std::fs::remove_file(&fresh);
            vec![
                "simulate".into(),
                "--stations".into(),
                "5".into(),
                "--out".into(),
                fresh.into(),
                "--truth".into(),
                out.into(),
            ]
        },
        &|out| vec!["report".into(), data.clone().into(), "--html".into(), out.into()],
        &|out| vec!["solve".into(), data.clone().into(), "--out".into(), out.into()],
    ];
    for args in writers {
        for out in make_links() {
            handeye()
                .args(args(&out))
                .assert()
                .code(1)
                .stderr(predicate::str::contains("is a symbolic link"));
            assert!(std::fs::symlink_metadata(&out).unwrap().file_type().is_symlink());
            handeye().args(args(&out)).arg("--force").assert().success();
            let meta = std::fs::symlink_metadata(&out).unwrap();
            assert!(meta.is_file(), "{} is still a link", out.display());
            assert!(std::fs::read(&out).unwrap().len() > 100);
        }
        assert_eq!(std::fs::read_to_string(&precious).unwrap(), "precious");
        assert!(!dir.path().join("nowhere.csv").exists());
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".handeye-"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// A folder is not a file to write, with --force or without.
#[test]
fn a_folder_is_not_overwritten() {
    let dir = TempDir::new().unwrap();
    for force in [false, true] {
        handeye()
            .args(["simulate", "--stations", "5", "--out"])
            .arg(dir.path())
            .args(force.then_some("--force"))
            .assert()
            .code(1)
            .stderr(predicate::str::contains("is a folder"));
    }
}

#[test]
fn simulate_never_overwrites_without_force() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("mine.csv");
    std::fs::write(&out, "precious").unwrap();
    handeye()
        .args(["simulate", "--stations", "5", "--out"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("already exists"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    let truth = dir.path().join("truth.json");
    std::fs::write(&truth, "precious").unwrap();
    let fresh = dir.path().join("fresh.csv");
    handeye()
        .args(["simulate", "--stations", "5", "--out"])
        .arg(&fresh)
        .arg("--truth")
        .arg(&truth)
        .assert()
        .code(1);
    assert_eq!(std::fs::read_to_string(&truth).unwrap(), "precious");
    assert!(!fresh.exists(), "wrote --out although --truth was refused");
    handeye()
        .args(["simulate", "--stations", "5", "--out"])
        .arg(&out)
        .arg("--truth")
        .arg(&out)
        .assert()
        .code(1);
    handeye()
        .args(["simulate", "--stations", "5", "--force", "--out"])
        .arg(&out)
        .assert()
        .success();
    assert!(std::fs::read_to_string(&out).unwrap().starts_with(HEADER));
}

#[test]
fn simulate_to_stdout_is_reproducible() {
    let run = || {
        handeye()
            .args(["simulate", "--stations", "4", "--seed", "9", "--rot-noise-deg", "0.1"])
            .output()
            .unwrap()
            .stdout
    };
    let a = run();
    assert_eq!(a, run());
    let text = String::from_utf8(a).unwrap();
    assert_eq!(text.lines().count(), 5);
    assert_eq!(text.lines().next().unwrap(), HEADER);
}

/// Rotations about base z, and one about an axis `tilt_deg` off it; X and the target as in
/// the tests below, the target at height 0.
fn near_parallel_run(dir: &Path, tilt_deg: f64) -> (PathBuf, handeye::Transform) {
    use handeye::Transform;
    use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
    let rot = |k: &Vector3<f64>, theta: f64| -> Matrix3<f64> {
        *Rotation3::from_axis_angle(&Unit::new_normalize(*k), theta).matrix()
    };
    let x = Transform::new(
        rot(&Vector3::new(0.3, -0.8, 0.5).normalize(), 2.2),
        Vector3::new(0.05, -0.02, 0.1),
    );
    let target = Transform::new(
        rot(&Vector3::new(-0.6, 0.1, 0.8).normalize(), 1.1),
        Vector3::new(0.6, 0.1, 0.0),
    );
    let tilted = Vector3::new(tilt_deg.to_radians().sin(), 0.0, tilt_deg.to_radians().cos());
    let mut csv = format!("{HEADER}\n");
    for i in 0..6 {
        let r = if i == 5 {
            rot(&tilted, 2.8)
        } else {
            rot(&Vector3::z(), 0.5 * i as f64)
        };
        let robot = Transform::new(r, Vector3::new(0.1 * i as f64, 0.0, 0.3));
        let sensor = x.inverse() * robot.inverse() * target;
        let mut fields = vec![];
        for t in [robot, sensor] {
            fields.extend(t.translation.iter().map(f64::to_string));
            fields.extend(t.quaternion_wxyz().iter().map(f64::to_string));
        }
        csv.push_str(&(fields.join(",") + "\n"));
    }
    let path = dir.join(format!("near-{tilt_deg}.csv"));
    std::fs::write(&path, csv).unwrap();
    (path, x)
}

#[test]
fn axes_a_few_degrees_apart_are_solved_as_they_are() {
    // One axis 2.5° off the others (motion axes up to 6° apart): the data determine every
    // direction, and nothing is held.
    let dir = TempDir::new().unwrap();
    let (path, x) = near_parallel_run(dir.path(), 2.5);
    let got = solve_json(&path, "eye-in-hand");
    assert_eq!(got["motion_class"]["class"], "general");
    assert_eq!(got["constraints"], serde_json::json!([]));
    let err = (matrix(&got["transform"]) - x.to_matrix()).abs().max();
    assert!(err < 1e-8, "{err:e}");
}

#[test]
fn axes_a_degree_apart_need_the_height_and_are_exact_with_it() {
    // One axis a degree off the others: the data determine X's height 30 times less well than the
    // rest, so it is named free; given the target's height (0), X is exact.
    let dir = TempDir::new().unwrap();
    let (path, x) = near_parallel_run(dir.path(), 1.0);
    let err = fails_file(&path, &[], 3);
    assert!(
        err.contains("translation along k is not") && err.contains("--target-height"),
        "{err}"
    );
    let out = handeye()
        .arg("solve")
        .arg(&path)
        .args(["--target-height", "0", "--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got["motion_class"]["class"], "parallel-rotation-axes");
    assert_eq!(got["constraints"][0]["quantity"], "target_height");
    assert_eq!(got["constraints"][0]["source"], "user");
    let err = (matrix(&got["transform"]) - x.to_matrix()).abs().max();
    assert!(err < 1e-8, "{err:e}");
}

#[test]
fn method_all_compares_every_method() {
    let dir = TempDir::new().unwrap();
    let (csv, truth) = simulate(dir.path(), "eye-to-hand", &[]);
    let truth: Value = serde_json::from_str(&std::fs::read_to_string(truth).unwrap()).unwrap();
    let out = handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--setup", "eye-to-hand", "--method", "all", "--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let all: Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = all
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["method"].as_str().unwrap())
        .collect();
    assert_eq!(names, common::METHODS);
    for r in all.as_array().unwrap() {
        assert!(
            (matrix(&r["transform"]) - matrix(&truth["transform"])).abs().max() < 1e-9,
            "{}",
            r["method"]
        );
        assert!(r["residuals"]["rms_translation_mm"].as_f64().unwrap() < 1e-6);
    }
    let text = handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--setup", "eye-to-hand", "--method", "all"])
        .output()
        .unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    for name in names {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "{name} missing from:\n{text}"
        );
    }
    // Every single method by name gives the same X as in the comparison.
    for r in all.as_array().unwrap() {
        let one = handeye()
            .arg("solve")
            .arg(&csv)
            .args([
                "--setup",
                "eye-to-hand",
                "--format",
                "json",
                "--method",
                r["method"].as_str().unwrap(),
            ])
            .output()
            .unwrap();
        let one: Value = serde_json::from_slice(&one.stdout).unwrap();
        assert_eq!(one["transform"], r["transform"]);
        assert_eq!(one["method"], r["method"]);
    }
}

/// `--method all` computes every row as `--method NAME` alone computes it: on 100 stations (4,950
/// station pairs) the ml row forms the 2,000 motions `solve` forms for it, the others every pair, and
/// each row's whole report is the single method's.
#[test]
fn method_all_rows_are_the_methods_alone() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--stations", "100", "--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let run = |method: &str| -> Value {
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--method", method, "--format", "json", "--no-cross-validation"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let all = run("all");
    for row in all.as_array().unwrap() {
        let method = row["method"].as_str().unwrap();
        assert_eq!(*row, run(method), "{method}");
        let formed = row["motions_used"].as_u64().unwrap()
            + row["diagnostics"]["motions_left_out_small_rotation"].as_u64().unwrap();
        assert_eq!(formed, if method == "ml" { 2000 } else { 4950 }, "{method}");
    }
}

#[test]
fn every_method_refuses_parallel_axes() {
    let dir = TempDir::new().unwrap();
    let mut csv = format!("{HEADER}\n");
    for i in 0..4 {
        let half = 0.2 * (i + 1) as f64;
        let (s, c) = half.sin_cos();
        csv.push_str(&format!("0.1,0,0,{c},0,0,{s},0,0,0,{c},0,0,{}\n", -s));
    }
    let path = dir.path().join("parallel.csv");
    std::fs::write(&path, csv).unwrap();
    for method in [
        "shiu-ahmad",
        "tsai",
        "park",
        "horaud",
        "andreff",
        "daniilidis",
        "shah",
        "li",
        "all",
    ] {
        let out = handeye()
            .arg("solve")
            .arg(&path)
            .args(["--method", method])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(3), "{method}");
        assert!(out.stdout.is_empty());
        assert!(String::from_utf8_lossy(&out.stderr).contains("parallel"), "{method}");
    }
}

/// The default method's report: uncertainty, noise and outliers, with the stations the simulation
/// corrupted named as outliers.
#[test]
fn default_method_reports_uncertainty_and_outliers() {
    let dir = TempDir::new().unwrap();
    let (csv, truth) = simulate(
        dir.path(),
        "eye-in-hand",
        &[
            "--stations",
            "20",
            "--rot-noise-deg",
            "0.1",
            "--trans-noise-mm",
            "1",
            "--outliers",
            "0.2",
        ],
    );
    let truth: Value = serde_json::from_str(&std::fs::read_to_string(truth).unwrap()).unwrap();
    let planted: Vec<u64> = truth["outliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(planted.len(), 4);
    let got = solve_json(&csv, "eye-in-hand");
    assert_eq!(got["method"], "ml");
    let u = &got["uncertainty"];
    for key in ["translation_mm_1sigma", "rotation_deg_1sigma"] {
        let v: Vec<f64> = u[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(
            v.len() == 3 && v.iter().all(|s| *s > 0.0 && s.is_finite()),
            "{key}: {v:?}"
        );
    }
    let cov = u["covariance"].as_array().unwrap();
    assert_eq!(cov.len(), 6);
    for (i, row) in cov.iter().enumerate() {
        assert_eq!(row.as_array().unwrap().len(), 6);
        // The 1σ figures are the square roots of the diagonal (translation in mm, rotation in deg).
        let d = row[i].as_f64().unwrap().sqrt();
        let shown = if i < 3 {
            u["rotation_deg_1sigma"][i].as_f64().unwrap().to_radians()
        } else {
            u["translation_mm_1sigma"][i - 3].as_f64().unwrap() * 1e-3
        };
        assert!((d - shown).abs() <= 1e-12 + 1e-9 * d, "{i}: {d} vs {shown}");
    }
    let found: Vec<u64> = got["outliers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["station"].as_u64().unwrap())
        .collect();
    let caught = planted.iter().filter(|p| found.contains(p)).count();
    assert!(caught >= 3, "planted {planted:?}, found {found:?}");
    assert!(found.len() <= planted.len() + 1, "planted {planted:?}, found {found:?}");
    assert_eq!(got["noise"]["estimated"], true);
    let fit = &got["diagnostics"]["fit"];
    assert_eq!(fit["status"], "converged", "{fit}");
    assert!((1..100).contains(&fit["iterations"].as_u64().unwrap()), "{fit}");
    let text = String::from_utf8(handeye().arg("solve").arg(&csv).output().unwrap().stdout).unwrap();
    assert!(
        text.contains("± 1σ translation [mm]") && text.contains("Outliers: stations"),
        "{text}"
    );
    assert!(text.lines().filter(|l| l.ends_with("outlier")).count() == found.len());
}

#[test]
fn noise_levels_can_be_given() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-to-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let out = handeye()
        .arg("solve")
        .arg(&csv)
        .args([
            "--setup",
            "eye-to-hand",
            "--format",
            "json",
            "--rot-noise-deg",
            "0.1",
            "--trans-noise-mm",
            "1",
        ])
        .args(["--robot-rot-noise-deg", "0.01", "--robot-trans-noise-mm", "0.1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got["noise"]["estimated"], false);
    assert!((got["noise"]["sensor_rot_deg"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert!((got["noise"]["robot_trans_mm"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    for bad in [
        ["--rot-noise-deg", "0"],
        ["--trans-noise-mm", "-1"],
        ["--robot-rot-noise-deg", "nan"],
    ] {
        handeye().arg("solve").arg(&csv).args(bad).assert().code(2);
    }
    handeye()
        .args(["simulate", "--stations", "5", "--outliers", "1.5"])
        .assert()
        .code(2);
}

#[test]
fn other_methods_report_no_uncertainty() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(dir.path(), "eye-in-hand", &["--rot-noise-deg", "0.1"]);
    let out = handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--method", "park", "--format", "json"])
        .output()
        .unwrap();
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(got["uncertainty"].is_null() && got["noise"].is_null() && got["diagnostics"]["fit"].is_null());
    assert_eq!(got["outliers"], serde_json::json!([]));
}

/// YAML, ROS 2 and URDF carry the same numbers as the JSON report.
#[test]
fn every_output_format_carries_the_same_transform() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-to-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let run = |args: &[&str]| {
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", "eye-to-hand"])
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let json: Value = serde_json::from_str(&run(&["--format", "json"])).unwrap();
    let x = matrix(&json["transform"]);
    // YAML: the same keys and the same values.
    let yaml: Value = yaml_serde::from_str(&run(&["--format", "yaml"])).unwrap();
    assert_eq!(yaml, json);
    // ROS 2: translation and quaternion in the static_transform_publisher arguments.
    let ros = run(&["--format", "ros2", "--parent-frame", "world", "--child-frame", "cam0"]);
    let line = ros
        .lines()
        .find(|l| l.starts_with("ros2 run tf2_ros static_transform_publisher"))
        .unwrap();
    let words: Vec<&str> = line.split(' ').collect();
    let arg = |name: &str| words[words.iter().position(|w| *w == name).unwrap() + 1];
    let num = |name: &str| arg(name).parse::<f64>().unwrap();
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        num("--qw"),
        num("--qx"),
        num("--qy"),
        num("--qz"),
    ));
    let r = q.to_rotation_matrix();
    for i in 0..3 {
        assert!((num(["--x", "--y", "--z"][i]) - x[(i, 3)]).abs() < 1e-15);
        for j in 0..3 {
            assert!((r[(i, j)] - x[(i, j)]).abs() < 1e-12);
        }
    }
    assert_eq!((arg("--frame-id"), arg("--child-frame-id")), ("world", "cam0"));
    assert!(ros.contains("executable='static_transform_publisher'"));
    // URDF: xyz and fixed-axis rpy, R = Rz(yaw) Ry(pitch) Rx(roll).
    let urdf = run(&["--format", "urdf"]);
    let attr = |name: &str| -> Vec<f64> {
        let start = urdf.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        let end = start + urdf[start..].find('"').unwrap();
        urdf[start..end].split(' ').map(|v| v.parse().unwrap()).collect()
    };
    let (xyz, rpy) = (attr("xyz"), attr("rpy"));
    let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), rpy[2])
        * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), rpy[1])
        * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), rpy[0]);
    for i in 0..3 {
        assert!((xyz[i] - x[(i, 3)]).abs() < 1e-15);
        for j in 0..3 {
            assert!((r[(i, j)] - x[(i, j)]).abs() < 1e-12, "rpy {rpy:?}");
        }
    }
    assert!(urdf.contains("<parent link=\"base_link\"/>") && urdf.contains("<child link=\"camera\"/>"));
    // One transform per ROS output: not with --method all.
    handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--method", "all", "--format", "urdf"])
        .assert()
        .code(2);
    let all: Value = yaml_serde::from_str(&run(&["--method", "all", "--format", "yaml"])).unwrap();
    assert_eq!(all.as_array().unwrap().len(), 9);
}

#[test]
fn robot_formats_name_their_own_columns() {
    let dir = TempDir::new().unwrap();
    let path = dir.path().join("core.csv");
    std::fs::write(&path, format!("{HEADER}\n{ROW}\n{ROW}\n{ROW}\n")).unwrap();
    for (format, column) in [
        ("ur", "robot_x"),
        ("kuka", "robot_X"),
        ("abb", "robot_x"),
        ("fanuc", "robot_X"),
    ] {
        let out = handeye()
            .arg("solve")
            .arg(&path)
            .args(["--robot-format", format])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{format}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!(":1: missing column '{column}'")),
            "{format}: {err}"
        );
    }
    handeye()
        .arg("solve")
        .arg(&path)
        .args(["--robot-format", "staubli"])
        .assert()
        .code(2);
}

#[test]
fn check_reports_coverage_problems() {
    let dir = TempDir::new().unwrap();
    let run = |name: &str, content: String| -> Value {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let out = handeye()
            .arg("check")
            .arg(&path)
            .args(["--format", "json"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let kinds = common::finding_kinds;
    let few = run("few.csv", format!("{HEADER}\n{ROW}\n{ROW}\n"));
    assert_eq!(few["verdict"], "fail");
    assert_eq!(kinds(&few), ["too-few-stations"]);
    // Rotations about one axis only.
    let mut parallel = format!("{HEADER}\n");
    for i in 0..5 {
        let (s, c) = (0.2 * (i + 1) as f64).sin_cos();
        parallel.push_str(&format!("0.1,0,0,{c},0,0,{s},0,0,0.5,{c},0,0,{}\n", -s));
    }
    let p = run("parallel.csv", parallel);
    assert_eq!(p["verdict"], "fail");
    assert_eq!(kinds(&p), ["parallel-axes"]);
    // The motion to add rotates about an axis perpendicular to the one all motions share (z here).
    let next: Vec<f64> = p["next_motion"]["axis"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        next[2].abs() < 1e-9 && (next[0].hypot(next[1]) - 1.0).abs() < 1e-9,
        "{next:?}"
    );
    // Small rotations: consistent stations (X and the target both identity) within a few degrees of
    // each other, about varied axes.
    let mut small = format!("{HEADER}\n");
    for i in 1..9 {
        let f = i as f64;
        let k = nalgebra::Vector3::new(f.cos(), f.sin(), 0.5).normalize();
        let robot = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(0.05 * f, 0.0, 0.4),
            nalgebra::UnitQuaternion::from_scaled_axis(k * 0.008 * f),
        );
        let sensor = robot.inverse();
        let row: Vec<String> = [robot, sensor]
            .iter()
            .flat_map(|p| {
                let (t, q) = (p.translation.vector, p.rotation);
                [t.x, t.y, t.z, q.w, q.i, q.j, q.k]
            })
            .map(|v| v.to_string())
            .collect();
        small.push_str(&(row.join(",") + "\n"));
    }
    let sm = run("small.csv", small);
    assert!(kinds(&sm).contains(&"small-rotations".to_string()), "{sm}");
    assert_ne!(sm["verdict"], "ok");
    // A good simulated run: ok, and the text says so in words.
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--stations", "20", "--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let out = handeye().arg("check").arg(&csv).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Verdict: ok"), "{text}");
    let j: Value = serde_json::from_slice(
        &handeye()
            .arg("check")
            .arg(&csv)
            .args(["--format", "json"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert_eq!(j["verdict"], "ok");
    assert!(j["findings"].as_array().unwrap().is_empty());
    handeye()
        .arg("check")
        .arg(&csv)
        .args(["--format", "urdf"])
        .assert()
        .code(2);
    handeye()
        .args(["check", "/nonexistent.csv"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("/nonexistent.csv: cannot read"));
}

#[test]
fn yaml_input_gives_the_same_answer_as_csv() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut yaml = String::from("stations:\n");
    for l in lines {
        for (k, (name, v)) in names.iter().zip(l.split(',')).enumerate() {
            yaml.push_str(&format!("{}{name}: {v}\n", if k == 0 { "  - " } else { "    " }));
        }
    }
    let path = dir.path().join("stations.yaml");
    std::fs::write(&path, yaml).unwrap();
    assert_eq!(
        solve_json(&path, "eye-in-hand")["transform"],
        solve_json(&csv, "eye-in-hand")["transform"]
    );
}

/// Robot and sensor poses in separate files, paired by row or by a station id column.
#[test]
fn separate_robot_and_sensor_files() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "1"],
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let (robot_header, sensor_header) = (
        HEADER.split(',').take(7).collect::<Vec<_>>(),
        HEADER.split(',').skip(7).collect::<Vec<_>>(),
    );
    let mut robot = format!("id,{}\n", robot_header.join(","));
    let mut sensor = format!("{},id\n", sensor_header.join(","));
    let mut sensor_by_row = format!("{}\n", sensor_header.join(","));
    for (i, r) in rows.iter().enumerate() {
        robot.push_str(&format!("s{i},{}\n", r[..7].join(",")));
        sensor_by_row.push_str(&format!("{}\n", r[7..].join(",")));
    }
    // The sensor file in another order: joined by id it must not matter.
    for (i, r) in rows.iter().enumerate().rev() {
        sensor.push_str(&format!("{},s{i}\n", r[7..].join(",")));
    }
    let write = |name: &str, content: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, content).unwrap();
        p
    };
    let (rp, sp, sr) = (
        write("robot.csv", &robot),
        write("sensor.csv", &sensor),
        write("sensor_rows.csv", &sensor_by_row),
    );
    let run = |args: &[&std::ffi::OsStr]| {
        handeye()
            .arg("solve")
            .arg(&rp)
            .args(args)
            .args(["--format", "json"])
            .output()
            .unwrap()
    };
    let want = solve_json(&csv, "eye-in-hand")["transform"].clone();
    let by_id = run(&[
        "--sensor-file".as_ref(),
        sp.as_os_str(),
        "--join".as_ref(),
        "id".as_ref(),
    ]);
    assert!(by_id.status.success(), "{}", String::from_utf8_lossy(&by_id.stderr));
    let got: Value = serde_json::from_slice(&by_id.stdout).unwrap();
    assert!((matrix(&got["transform"]) - matrix(&want)).abs().max() < 1e-12);
    let by_row = run(&["--sensor-file".as_ref(), sr.as_os_str()]);
    let got: Value = serde_json::from_slice(&by_row.stdout).unwrap();
    assert!((matrix(&got["transform"]) - matrix(&want)).abs().max() < 1e-12);
    // A station id column called `row` is joined on as `column:row`; plain `row` pairs by position,
    // which in the shuffled file pairs the wrong poses.
    let (rp_named, sp_named) = (
        write("robot_row.csv", &robot.replacen("id,", "row,", 1)),
        write("sensor_row.csv", &sensor.replacen(",id\n", ",row\n", 1)),
    );
    let named = |join: &str| {
        handeye()
            .arg("solve")
            .arg(&rp_named)
            .arg("--sensor-file")
            .arg(&sp_named)
            .args(["--join", join, "--format", "json"])
            .output()
            .unwrap()
    };
    let by_column = named("column:row");
    assert!(
        by_column.status.success(),
        "{}",
        String::from_utf8_lossy(&by_column.stderr)
    );
    let got: Value = serde_json::from_slice(&by_column.stdout).unwrap();
    assert!((matrix(&got["transform"]) - matrix(&want)).abs().max() < 1e-12);
    let by_position = named("row");
    assert_ne!(
        by_position.status.code(),
        Some(0),
        "the shuffled rows paired by position solved"
    );
    // Errors name the right file and line.
    let short = write(
        "short.csv",
        &sensor_by_row.lines().take(5).collect::<Vec<_>>().join("\n"),
    );
    let out = run(&["--sensor-file".as_ref(), short.as_os_str()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("short.csv:5: 4 sensor rows but 12 robot rows"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let missing = write("missing.csv", &sensor.replace(",s3\n", ",s99\n"));
    let out = run(&[
        "--sensor-file".as_ref(),
        missing.as_os_str(),
        "--join".as_ref(),
        "id".as_ref(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.code() == Some(1) && err.contains("robot.csv:5: id 's3' has no row in"),
        "{err}"
    );
    let out = run(&[
        "--sensor-file".as_ref(),
        sp.as_os_str(),
        "--join".as_ref(),
        "station".as_ref(),
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("robot.csv:1: missing column 'station'"));
    // A ragged sensor row: an extra field at the start of the first data row.
    let bad = write("bad.csv", &sensor_by_row.replacen("\n", "\nnan,", 1));
    let out = run(&["--sensor-file".as_ref(), bad.as_os_str()]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("bad.csv:2:"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn generic_layout_errors() {
    let dir = TempDir::new().unwrap();
    let path = dir.path().join("m.csv");
    let header = "robot_tx,robot_ty,robot_tz,robot_r11,robot_r12,robot_r13,robot_r21,robot_r22,robot_r23,robot_r31,robot_r32,robot_r33,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz";
    let good = "0,0,0,1,0,0,0,1,0,0,0,1,0,0,0,1,0,0,0";
    let reflection = "0,0,0,1,0,0,0,1,0,0,0,-1,0,0,0,1,0,0,0";
    std::fs::write(&path, format!("{header}\n{good}\n{reflection}\n{good}\n")).unwrap();
    let out = handeye()
        .arg("solve")
        .arg(&path)
        .args(["--robot-rotation", "matrix3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("m.csv:3: robot rotation columns are not a rotation matrix"),
        "{err}"
    );
    handeye()
        .arg("solve")
        .arg(&path)
        .args(["--robot-rotation", "euler-xx-intrinsic"])
        .assert()
        .code(2);
    handeye()
        .arg("solve")
        .arg(&path)
        .args(["--units", "cm"])
        .assert()
        .code(2);
    // The generic columns are named by the layout: a missing one is reported as such.
    let out = handeye()
        .arg("solve")
        .arg(&path)
        .args(["--robot-rotation", "rotvec"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("m.csv:1: missing column 'robot_rx'"));
}

/// Outputs were 0600 whatever the umask (the temporary file's mode): a camera file or a report
/// could not be read by another user or a ROS node. Their mode follows the umask, as any tool's.
#[test]
fn written_files_follow_the_umask() {
    use std::os::unix::fs::PermissionsExt;
    let dir = TempDir::new().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("handeye");
    for (umask, mode) in [("022", 0o644), ("077", 0o600), ("002", 0o664)] {
        let (out, truth) = (
            dir.path().join(format!("{umask}.csv")),
            dir.path().join(format!("{umask}.json")),
        );
        let status = std::process::Command::new("sh")
            .arg("-c")
            .arg(format!(
                "umask {umask} && exec \"$0\" simulate --stations 5 --out \"$1\" --truth \"$2\""
            ))
            .arg(&bin)
            .arg(&out)
            .arg(&truth)
            .status()
            .unwrap();
        assert!(status.success());
        for file in [&out, &truth] {
            let got = std::fs::metadata(file).unwrap().permissions().mode() & 0o777;
            assert_eq!(got, mode, "umask {umask}: {} is {got:o}", file.display());
        }
    }
}

/// Issue 20: `--at` gives each point's place in the base frame and its 1σ ellipsoid, and the JSON's
/// `prediction` and `cross_validation` keys are as the contract names them; exact data predict every
/// station exactly.
#[test]
fn working_points_and_cross_validation() {
    let dir = TempDir::new().unwrap();
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (csv, truth) = simulate(dir.path(), setup, &[]);
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args([
                "--setup",
                setup,
                "--format",
                "json",
                "--at",
                "0 0 0.5",
                "--at",
                "0.1,-0.05,0.6",
            ])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let got: Value = serde_json::from_slice(&out.stdout).unwrap();
        let p = &got["prediction"];
        assert_eq!(p["points_from"], "given", "{setup}");
        assert_eq!(p["station"].is_null(), setup == "eye-to-hand", "{setup}");
        let points = p["points"].as_array().unwrap();
        assert_eq!(points.len(), 2);
        // Where the true X puts the point (eye-in-hand, from the station the prediction names).
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
        let x = matrix(&truth["transform"]);
        let stations = handeye_io::read_stations(&csv, &handeye_io::Layout::CORE)
            .unwrap()
            .stations;
        let t6 = match p["station"].as_u64() {
            Some(k) => stations[k as usize - 1].base_T_gripper.to_matrix(),
            None => nalgebra::Matrix4::identity(),
        };
        let q = t6 * x * nalgebra::Vector4::new(0.1, -0.05, 0.6, 1.0);
        for i in 0..3 {
            assert!(
                (points[1]["base_point"][i].as_f64().unwrap() - q[i]).abs() < 1e-9,
                "{setup}"
            );
        }
        for key in [
            "covariance_mm2",
            "axes",
            "largest_sigma_mm",
            "terms",
            "dominant",
            "advice",
        ] {
            assert!(!points[0][key].is_null(), "{setup}: {key}");
        }
        let cv = &got["cross_validation"];
        assert_eq!(cv["scheme"], "leave-one-out");
        assert_eq!(cv["stations"].as_array().unwrap().len(), 12);
        assert!(cv["rms_translation_mm"].as_f64().unwrap() < 1e-6, "{setup}: {cv}");
        assert_eq!(
            cv["spread_frame"],
            if setup == "eye-in-hand" { "base" } else { "gripper" }
        );
        // The text says both.
        let text = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", setup, "--at", "0 0 0.5"])
            .output()
            .unwrap();
        let text = String::from_utf8(text.stdout).unwrap();
        assert!(text.contains("Cross-validation (leave-one-out, 12 solves)"), "{text}");
        assert!(text.contains("At the work (the points given"), "{text}");
        // Without it, no cross-validation, and the board's mean position is the point.
        let plain = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", setup, "--format", "json", "--no-cross-validation"])
            .output()
            .unwrap();
        let plain: Value = serde_json::from_slice(&plain.stdout).unwrap();
        assert!(plain["cross_validation"].is_null());
        assert_eq!(plain["prediction"]["points_from"], "board");
    }
}

/// `compare`: exit 0 for the same answer, 4 for one moved beyond `--max-sigma`, and each refusal
/// names its cause (FILE:LINE for a file that is not a calibration).
#[test]
fn compare_exits_by_its_verdict_and_refuses_what_it_cannot_compare() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(
        dir.path(),
        "eye-in-hand",
        &["--rot-noise-deg", "0.1", "--trans-noise-mm", "0.5"],
    );
    let save = |name: &str, args: &[&str]| {
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--format", "json"])
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success());
        let path = dir.path().join(name);
        std::fs::write(&path, &out.stdout).unwrap();
        path
    };
    let a = save("a.json", &[]);
    let ok = handeye()
        .arg("compare")
        .arg(&a)
        .arg(&a)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert_eq!(ok.status.code(), Some(0));
    let same: Value = serde_json::from_slice(&ok.stdout).unwrap();
    assert_eq!(same["verdict"], "same");
    for key in [
        "rotation_deg",
        "rotation_sigmas",
        "translation_mm",
        "points",
        "worst_sigmas",
        "summary",
    ] {
        assert!(!same[key].is_null(), "{key}");
    }
    let mut moved: Value = serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    let t = moved["transform"]["matrix"][1][3].as_f64().unwrap();
    moved["transform"]["matrix"][1][3] = serde_json::json!(t + 0.02);
    let b = dir.path().join("b.json");
    std::fs::write(&b, moved.to_string()).unwrap();
    handeye()
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .assert()
        .code(4)
        .stdout(predicate::str::contains("moved 20.0"))
        .stderr(predicate::str::contains("beyond 3σ"));
    // Far beyond the limit given, the same.
    handeye()
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .args(["--max-sigma", "100"])
        .assert()
        .code(0);
    let tsai = save("tsai.json", &["--method", "tsai"]);
    let eth = {
        let (csv, _) = simulate(dir.path(), "eye-to-hand", &[]);
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", "eye-to-hand", "--format", "json"])
            .output()
            .unwrap();
        let p = dir.path().join("eth.json");
        std::fs::write(&p, &out.stdout).unwrap();
        p
    };
    let all = save("all.json", &["--method", "all"]);
    let garbage = dir.path().join("garbage.json");
    std::fs::write(&garbage, "{\n  \"setup\": \"eye-in-hand\",\n  \"method\": 1\n}").unwrap();
    let not_rigid = dir.path().join("scaled.json");
    let mut scaled: Value = serde_json::from_str(&std::fs::read_to_string(&a).unwrap()).unwrap();
    scaled["transform"]["matrix"][0][0] = serde_json::json!(2.0);
    std::fs::write(&not_rigid, serde_json::to_string_pretty(&scaled).unwrap()).unwrap();
    let g = garbage.display().to_string();
    for (other, code, words) in [
        (&tsai, 1, "no uncertainty (method tsai)".to_string()),
        (&eth, 1, "two calibrations of one cell share their setup".to_string()),
        (&all, 1, "the comparison of every method".to_string()),
        (&garbage, 1, format!("{g}:3: not a calibration")),
        (&not_rigid, 1, "not a calibration: transform's matrix".to_string()),
    ] {
        handeye()
            .arg("compare")
            .arg(&a)
            .arg(other)
            .assert()
            .code(code)
            .stderr(predicate::str::contains(words));
    }
    for bad in ["0 0", "0 0 nan", "0 0 1e9", "x y z"] {
        handeye()
            .arg("compare")
            .arg(&a)
            .arg(&a)
            .args(["--at", bad])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--at"));
    }
    handeye()
        .arg("compare")
        .arg(&a)
        .arg(&a)
        .args(["--max-sigma", "0"])
        .assert()
        .code(2);
}

/// `--at` asks for a covariance: refused with a method that has none, and with `--method all`.
#[test]
fn working_points_need_one_answer_with_a_covariance() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(dir.path(), "eye-in-hand", &[]);
    handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--method", "tsai", "--at", "0 0 0.5"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "--at: working points need the answer's covariance",
        ));
    handeye()
        .arg("solve")
        .arg(&csv)
        .args(["--method", "all", "--at", "0 0 0.5"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("pick one --method"));
}

/// `solve FILE ARGS --format json`, which must succeed.
fn solve_with(file: &Path, args: &[&str]) -> Value {
    let out = handeye()
        .arg("solve")
        .arg(file)
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A SCARA's and a gantry's exact runs, both setups: refused without a known value, naming the
/// options; exact with the truth's; `check` names the class as a warning; an arm's run keeps a
/// known value given as unused.
#[test]
fn robots_that_cannot_turn_every_way_are_solved_with_one_known_value() {
    let dir = TempDir::new().unwrap();
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let d = dir.path().join(format!("scara-{setup}"));
        std::fs::create_dir_all(&d).unwrap();
        let (csv, truth) = simulate(&d, setup, &["--robot", "scara", "--tilt-deg", "0.05"]);
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(truth).unwrap()).unwrap();
        let err = fails_file(&csv, &["--setup", setup], 3);
        assert!(err.contains("--target-height M or --sensor-offset M"), "{err}");
        // The truth's target height (eye-in-hand, base z) or camera height (eye-to-hand, base z).
        let (flag, value) = match setup {
            "eye-in-hand" => ("--target-height", matrix(&truth["target"])[(2, 3)]),
            _ => ("--sensor-offset", matrix(&truth["transform"])[(2, 3)]),
        };
        let value = value.to_string();
        let got = solve_with(&csv, &["--setup", setup, flag, &value]);
        assert_eq!(got["motion_class"]["class"], "parallel-rotation-axes");
        assert!(got["motion_class"]["axis_base"][2].as_f64().unwrap() > 0.9999);
        assert_eq!(got["constraints"][0]["source"], "user");
        assert_eq!(got["constraints"][0]["used"], true);
        for key in ["transform", "target"] {
            let err = (matrix(&got[key]) - matrix(&truth[key])).abs().max();
            assert!(err < 1e-8, "{setup} {key}: {err:e}");
        }
        let text = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", setup, flag, &value])
            .output()
            .unwrap();
        let text = String::from_utf8(text.stdout).unwrap();
        assert!(
            text.contains("Motions: parallel-rotation-axes") && text.contains("Held: the "),
            "{text}"
        );
        let check = handeye()
            .arg("check")
            .arg(&csv)
            .args(["--setup", setup, "--format", "json"])
            .output()
            .unwrap();
        assert!(check.status.success());
        let check: Value = serde_json::from_slice(&check.stdout).unwrap();
        assert_eq!(check["verdict"], "warning");
        assert_eq!(check["findings"][0]["kind"], "parallel-rotation-axes");
        assert!(
            check["findings"][0]["message"]
                .as_str()
                .unwrap()
                .contains("solvable with one known value")
        );

        let g = d.join("gantry");
        std::fs::create_dir_all(&g).unwrap();
        let (csv, truth) = simulate(&g, setup, &["--robot", "gantry"]);
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(truth).unwrap()).unwrap();
        let err = fails_file(&csv, &["--setup", setup], 3);
        assert!(err.contains("--target-position"), "{err}");
        // A height does not fix three free directions.
        fails_file(&csv, &["--setup", setup, "--target-height", "0.1"], 3);
        let t = matrix(&truth["target"]);
        let position = format!("{},{},{}", t[(0, 3)], t[(1, 3)], t[(2, 3)]);
        let got = solve_with(&csv, &["--setup", setup, "--target-position", &position]);
        assert_eq!(got["motion_class"]["class"], "translation-only");
        assert_eq!(got["constraints"].as_array().unwrap().len(), 3);
        let err = (matrix(&got["transform"]) - matrix(&truth["transform"])).abs().max();
        assert!(err < 1e-8, "gantry {setup}: {err:e}");
    }
    let (csv, _) = simulate(dir.path(), "eye-in-hand", &[]);
    let got = solve_with(&csv, &["--target-height", "0.1"]);
    assert_eq!(got["motion_class"]["class"], "general");
    assert_eq!(got["constraints"][0]["used"], false);
}

/// Known values that are not values, or two at once, or a σ without one: exit 2, naming the flag.
#[test]
fn bad_known_values_are_refused_by_name() {
    let dir = TempDir::new().unwrap();
    let (csv, _) = simulate(dir.path(), "eye-in-hand", &["--robot", "scara"]);
    for (args, names) in [
        (
            &["--target-height", "0.1", "--sensor-offset", "0.2"][..],
            "--target-height and --sensor-offset",
        ),
        (&["--known-sigma-mm", "1"][..], "--known-sigma-mm"),
        (
            &["--known-sigma-mm", "0", "--target-height", "0"][..],
            "--known-sigma-mm",
        ),
        (&["--target-height", "NaN"][..], "--target-height"),
        (&["--target-height", "1e6"][..], "--target-height"),
        (&["--target-position", "1,2"][..], "--target-position"),
        (&["--sensor-position", "1,2,inf"][..], "--sensor-position"),
    ] {
        let err = fails_file(&csv, args, 2);
        assert!(err.contains(names), "{args:?}: {err}");
    }
    handeye()
        .args(["simulate", "--stations", "5", "--robot", "scara", "--tilt-deg", "20"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("tilt"));
}
