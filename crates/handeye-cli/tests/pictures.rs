//! `handeye` from pictures: solve --target, detect, camera, simulate --images, and every error path.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn handeye() -> Command {
    Command::cargo_bin("handeye").unwrap()
}

fn rig() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/opencv-stereo-chessboard")
}

const BOARD: &str = "chessboard:9x6:0.025";

fn matrix(v: &Value) -> nalgebra::Matrix4<f64> {
    let rows = v["matrix"].as_array().unwrap();
    nalgebra::Matrix4::from_fn(|i, j| rows[i][j].as_f64().unwrap())
}

/// stereoCalibrate's left_T_right (SOURCE.md): translation (83.614, −0.698, −1.029) mm.
const LEFT_T_RIGHT_MM: [f64; 3] = [83.614, -0.698, -1.029];

/// `solve` on the rig's stations with `args` and `--format json`: the report.
fn solve_rig_json(args: &[&str]) -> Value {
    let out = handeye()
        .arg("solve")
        .arg(rig().join("stations.csv"))
        .args(["--target", BOARD])
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn rig_camera() -> String {
    rig().join("right_intrinsics.yml").display().to_string()
}

#[test]
fn the_rig_solved_from_its_pictures() {
    let got = solve_rig_json(&["--camera", &rig_camera()]);
    assert_eq!(got["method"], "ml");
    let t = matrix(&got["transform"]);
    let off = ((0..3)
        .map(|i| (t[(i, 3)] * 1e3 - LEFT_T_RIGHT_MM[i]).powi(2))
        .sum::<f64>())
    .sqrt();
    assert!(off < 0.3, "{off} mm from stereoCalibrate");
    assert_eq!(got["camera"]["source"], "file");
    assert_eq!(got["camera"]["model"], "plumb_bob");
    assert_eq!(got["corner_refiner"], serde_json::json!({"refiner": "saddle-point"}));
    assert_eq!(got["images"].as_array().unwrap().len(), 13);
    let first = &got["images"][0];
    assert_eq!(
        (
            first["station"].as_u64(),
            first["file"].as_str(),
            first["corners"].as_u64()
        ),
        (Some(1), Some("right01.jpg"), Some(54))
    );
    assert!(first["reprojection_rms_px"].as_f64().unwrap() < 1.0);
    assert!(first["sensor_T_target"]["matrix"].is_array());
    let rms = got["reprojection_rms_px"].as_f64().unwrap();
    assert!(rms > 0.1 && rms < 0.6, "{rms}");
    assert_eq!(got["pixel_noise"]["estimated"], true);
    // The reported uncertainty covers the distance from stereoCalibrate: whole pictures move (the
    // "robot" here is a PnP pose of the left camera), and the 1σ says so.
    assert!(got["pixel_noise"]["picture_rot_deg"].as_f64().unwrap() > 0.01);
    let sigma: Vec<f64> = (0..3)
        .map(|i| got["uncertainty"]["translation_mm_1sigma"][i].as_f64().unwrap())
        .collect();
    for i in 0..3 {
        assert!(
            (t[(i, 3)] * 1e3 - LEFT_T_RIGHT_MM[i]).abs() < 3.0 * sigma[i],
            "axis {i}: σ {sigma:?}"
        );
    }
    // Told the robot noise, the stations are weighed by it and no picture noise is estimated.
    let told = solve_rig_json(&[
        "--camera",
        &rig_camera(),
        "--robot-rot-noise-deg",
        "0.05",
        "--robot-trans-noise-mm",
        "0.3",
    ]);
    assert_eq!(told["pixel_noise"]["picture_rot_deg"], 0.0);
    assert_eq!(told["noise"]["robot_rot_deg"].as_f64().unwrap(), 0.05);
    // The noise block is the pixel fit's, not the pose-level start's: the picture noise it found,
    // whatever sensor noise was given for the start, and no warning about that start's noise.
    let given = solve_rig_json(&[
        "--camera",
        &rig_camera(),
        "--rot-noise-deg",
        "0.0001",
        "--trans-noise-mm",
        "0.001",
    ]);
    for (noise, picture) in [
        ("sensor_rot_deg", "picture_rot_deg"),
        ("sensor_trans_mm", "picture_trans_mm"),
    ] {
        assert_eq!(got["noise"][noise], got["pixel_noise"][picture]);
        assert_eq!(given["noise"][noise], given["pixel_noise"][picture]);
    }
    assert_eq!(told["noise"]["sensor_rot_deg"], 0.0);
    assert_eq!(given["diagnostics"]["warnings"], serde_json::json!([]));
    let moved = (0..3)
        .map(|i| (matrix(&told["transform"])[(i, 3)] - t[(i, 3)]).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-6, "the given robot noise changed nothing");
    // Text shows each picture's RMS.
    handeye()
        .arg("solve")
        .arg(rig().join("stations.csv"))
        .args(["--target", BOARD, "--camera"])
        .arg(rig().join("right_intrinsics.yml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("right01.jpg").and(predicate::str::contains("RMS [px]")));
    // Every method on the same detections; the closed forms from the PnP poses.
    let all = solve_rig_json(&["--calibrate-camera", "--method", "all"]);
    assert_eq!(all.as_array().unwrap().len(), 9);
    assert_eq!(all[0]["camera"]["source"], "estimated");
    assert!(all[0]["camera"]["sigma"]["fx"].as_f64().unwrap() > 0.0);
}

#[test]
fn detect_writes_the_sensor_poses_and_the_corners() {
    let dir = TempDir::new().unwrap();
    let (poses, corners) = (dir.path().join("poses.csv"), dir.path().join("corners.json"));
    handeye()
        .arg("detect")
        .arg(rig().join("stations.csv"))
        .args(["--target", BOARD, "--camera"])
        .arg(rig().join("right_intrinsics.yml"))
        .arg("--out")
        .arg(&poses)
        .arg("--corners")
        .arg(&corners)
        .assert()
        .success();
    let text = std::fs::read_to_string(&poses).unwrap();
    assert!(text.starts_with("robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,sensor_tx"));
    assert_eq!(text.lines().count(), 14);
    let list: Value = serde_json::from_str(&std::fs::read_to_string(&corners).unwrap()).unwrap();
    assert_eq!(list.as_array().unwrap().len(), 13);
    assert_eq!(list[0]["ids"].as_array().unwrap().len(), 54);
    // The posed stations solve at the pose level, near the pixel-level answer.
    let out = handeye()
        .arg("solve")
        .arg(&poses)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = matrix(&got["transform"]);
    let off = ((0..3)
        .map(|i| (t[(i, 3)] * 1e3 - LEFT_T_RIGHT_MM[i]).powi(2))
        .sum::<f64>())
    .sqrt();
    assert!(off < 1.0, "{off} mm");
    // Nothing is overwritten without --force.
    handeye()
        .arg("detect")
        .arg(rig().join("stations.csv"))
        .args(["--target", BOARD, "--camera"])
        .arg(rig().join("right_intrinsics.yml"))
        .arg("--out")
        .arg(&poses)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("already exists"));
}

#[test]
fn camera_estimates_intrinsics_in_both_formats() {
    let dir = TempDir::new().unwrap();
    let images: Vec<PathBuf> = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14]
        .iter()
        .map(|k| rig().join(format!("left{k:02}.jpg")))
        .collect();
    for format in ["opencv", "ros"] {
        let out = dir.path().join(format!("left-{format}.yml"));
        handeye()
            .arg("camera")
            .args(&images)
            .args(["--target", BOARD, "--format", format, "--out"])
            .arg(&out)
            .assert()
            .success()
            .stderr(predicate::str::contains("13 of 13 images"));
        // What is written is a camera file that solve reads.
        let cam = handeye_vision::read_camera(&out).unwrap();
        assert_eq!((cam.width, cam.height), (640, 480));
        assert!(
            (cam.fx - 533.16).abs() < 0.5 && (cam.cy - 233.74).abs() < 0.5,
            "{cam:?}"
        );
    }
}

/// `simulate --images` of `stations` stations with `board`, solved with the camera estimated from
/// the pictures: the JSON report and the truth.
fn simulate_and_solve(dir: &Path, setup: &str, board: &str, stations: &str, seed: &str) -> (Value, Value) {
    let (csv, truth) = (dir.join(format!("{setup}.csv")), dir.join(format!("{setup}.json")));
    handeye()
        .args([
            "simulate",
            "--stations",
            stations,
            "--seed",
            seed,
            "--setup",
            setup,
            "--target",
            board,
        ])
        .arg("--images")
        .arg(dir.join(setup))
        .arg("--out")
        .arg(&csv)
        .arg("--truth")
        .arg(&truth)
        .assert()
        .success();
    let out = handeye()
        .arg("solve")
        .arg(&csv)
        .args([
            "--setup",
            setup,
            "--target",
            board,
            "--calibrate-camera",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    let truth: Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
    (got, truth)
}

#[test]
fn simulated_pictures_solve_in_both_setups() {
    let dir = TempDir::new().unwrap();
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (got, truth) = simulate_and_solve(dir.path(), setup, BOARD, "8", "3");
        let err = (matrix(&got["transform"]) - matrix(&truth["transform"])).abs().max();
        // Eight pictures, the camera estimated from them too: about a millimetre.
        assert!(err < 2e-3, "{setup}: {err}");
        // The truth names the camera and the rendering, so that another tool can check itself.
        assert_eq!(truth["camera"]["source"], "simulated");
        assert_eq!(truth["camera"]["fx"], 610.0);
        assert_eq!(truth["rendering"]["target"], BOARD);
        let fx = got["camera"]["fx"].as_f64().unwrap();
        assert!(
            (fx - 610.0).abs() < 3.0 * got["camera"]["sigma"]["fx"].as_f64().unwrap().max(0.5),
            "{fx}"
        );
    }
}

/// ChArUco: simulated pictures of a 7 × 5 board in both setups, solved with the camera estimated
/// from them (and refined with X): X within 3σ of the truth on every axis and the camera within 1 px.
/// The chessboard rig seen as ChArUco has no board anywhere, and the error names the pictures.
#[test]
fn charuco_pictures_solve_in_both_setups() {
    let board = "charuco:7x5:0.04:0.03:DICT_4X4_50";
    let dir = TempDir::new().unwrap();
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (got, truth) = simulate_and_solve(dir.path(), setup, board, "12", "5");
        let (t, want) = (matrix(&got["transform"]), matrix(&truth["transform"]));
        for i in 0..3 {
            let sigma = got["uncertainty"]["translation_mm_1sigma"][i].as_f64().unwrap() * 1e-3;
            let off = (t[(i, 3)] - want[(i, 3)]).abs();
            assert!(off < 3.0 * sigma, "{setup} axis {i}: {off} m off, σ {sigma} m");
        }
        assert_eq!(got["images"][0]["corners"], 24);
        assert_eq!(got["camera"]["source"], "estimated");
        for key in ["fx", "fy", "cx", "cy"] {
            let (g, w) = (
                got["camera"][key].as_f64().unwrap(),
                truth["camera"][key].as_f64().unwrap(),
            );
            assert!((g - w).abs() < 1.0, "{setup} {key}: {g} against {w}");
        }
    }
    handeye()
        .arg("solve")
        .arg(rig().join("stations.csv"))
        .args(["--target", board, "--calibrate-camera"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("right01.jpg (no chessboard found)").not())
        .stderr(predicate::str::contains("right01.jpg (no ChArUco board found)"));
}

/// A blank picture: no board in it.
fn blank(path: &Path, width: u32, height: u32) {
    let picture = handeye_vision::Picture::from_gray(width, height, vec![128; (width * height) as usize]).unwrap();
    std::fs::write(path, picture.to_png().unwrap()).unwrap();
}

/// The rig's stations with some pictures swapped for others, in `dir`.
fn stations_with(dir: &Path, replace: &[(usize, &str)]) -> PathBuf {
    let text = std::fs::read_to_string(rig().join("stations.csv")).unwrap();
    let mut out = String::new();
    let mut row = 0;
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with("robot_") {
            out.push_str(&format!("{line}\n"));
            continue;
        }
        row += 1;
        let (poses, image) = line.rsplit_once(',').unwrap();
        let image = match replace.iter().find(|(r, _)| *r == row) {
            Some((_, other)) => other.to_string(),
            None => rig().join(image).display().to_string(),
        };
        out.push_str(&format!("{poses},{image}\n"));
    }
    let path = dir.join("stations.csv");
    std::fs::write(&path, out).unwrap();
    path
}

fn solve_fails(stations: &Path, camera: &Path, code: i32) -> String {
    let out = handeye()
        .arg("solve")
        .arg(stations)
        .args(["--target", BOARD, "--camera"])
        .arg(camera)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn picture_errors_name_file_line_and_picture() {
    let dir = TempDir::new().unwrap();
    let camera = rig().join("right_intrinsics.yml");
    // A missing picture: the station's line.
    let missing = stations_with(dir.path(), &[(2, "nowhere.png")]);
    let err = solve_fails(&missing, &camera, 1);
    assert!(err.contains("stations.csv:4: cannot read image 'nowhere.png'"), "{err}");
    // Pictures without a board are skipped and named; the rest still solves.
    blank(&dir.path().join("blank.png"), 640, 480);
    let blank_path = dir.path().join("blank.png").display().to_string();
    let some_blank = stations_with(dir.path(), &[(3, &blank_path)]);
    let out = handeye()
        .arg("solve")
        .arg(&some_blank)
        .args(["--target", BOARD, "--camera"])
        .arg(&camera)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("stations.csv:5: image") && err.contains("skipped: no chessboard found"),
        "{err}"
    );
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got["images"][2]["detected"], false);
    assert_eq!(got["stations"], 12);
    // Fewer than three left: an error naming the skipped pictures.
    // Each station its own picture (one picture named twice is refused as such).
    let paths: Vec<String> = (1..=11)
        .map(|r| {
            let path = dir.path().join(format!("blank{r}.png"));
            std::fs::copy(dir.path().join("blank.png"), &path).unwrap();
            path.display().to_string()
        })
        .collect();
    let blanks: Vec<(usize, &str)> = (1..=11).map(|r| (r, paths[r - 1].as_str())).collect();
    let mostly_blank = stations_with(dir.path(), &blanks);
    let err = solve_fails(&mostly_blank, &camera, 1);
    assert!(
        err.contains("only 2 of 13 images show a usable board") && err.contains("blank11.png (no chessboard found)"),
        "{err}"
    );
    // A picture of another size than the camera's: both sizes named.
    blank(&dir.path().join("small.png"), 320, 240);
    let small = dir.path().join("small.png").display().to_string();
    let err = solve_fails(&stations_with(dir.path(), &[(1, &small)]), &camera, 1);
    assert!(
        err.contains("stations.csv:3: image") && err.contains("is 320×240 pixels but the camera is 640×480"),
        "{err}"
    );
    // A camera file with a missing key.
    let broken = dir.path().join("camera.yml");
    std::fs::write(
        &broken,
        "image_width: 640\nimage_height: 480\ndistortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n",
    )
    .unwrap();
    let err = solve_fails(&rig().join("stations.csv"), &broken, 1);
    assert!(err.contains("camera.yml: missing key 'camera_matrix'"), "{err}");
}

#[test]
fn picture_options_are_checked() {
    let stations = rig().join("stations.csv");
    // A bad target spec is a bad command line.
    for bad in ["chessboard:9x6", "chessboard:0x6:0.025", "square:9x6:0.025"] {
        handeye()
            .arg("solve")
            .arg(&stations)
            .args(["--target", bad, "--calibrate-camera"])
            .assert()
            .code(2);
    }
    for (bad, says) in [
        ("charuco:7x5:0.04:0.05:DICT_4X4_50", "MARKER must be"),
        (
            "charuco:7x5:0.04:0.03:DICT_4X4_51",
            "no dictionary 'DICT_4X4_51'; the known ones are DICT_4X4_100",
        ),
        ("charuco:7x5:0.04:0.03", "charuco:COLSxROWS:SQUARE:MARKER:DICT"),
        (
            "charuco:12x12:0.04:0.03:DICT_4X4_50",
            "72 markers and DICT_4X4_50 only 50",
        ),
    ] {
        handeye()
            .arg("solve")
            .arg(&stations)
            .args(["--target", bad, "--calibrate-camera"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains(says));
    }
    // A board that looks the same turned half round is warned about (and still used).
    handeye()
        .arg("solve")
        .arg(&stations)
        .args(["--target", "chessboard:8x6:0.025", "--calibrate-camera"])
        .assert()
        .stderr(predicate::str::contains(
            "chessboard:8x6:0.025 looks the same turned half round",
        ));
    // --target needs a camera, from a file or estimated.
    handeye()
        .arg("solve")
        .arg(&stations)
        .args(["--target", BOARD])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--calibrate-camera"));
    // --camera without --target.
    handeye()
        .arg("solve")
        .arg(&stations)
        .args(["--camera", "x.yml"])
        .assert()
        .code(2);
    // Without --target the image stations lack sensor columns.
    handeye()
        .arg("solve")
        .arg(&stations)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("missing column 'sensor_tx'"));
}

fn left_pictures() -> Vec<PathBuf> {
    [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14]
        .iter()
        .map(|k| rig().join(format!("left{k:02}.jpg")))
        .collect()
}

/// With OpenCV's corner window (`--subpix-window 11`, SOURCE.md's cornerSubPix 11 × 11),
/// `handeye camera` on the 13 left pictures lands on `cv2.calibrateCamera`'s figures in SOURCE.md:
/// fx 536.073, fy 536.016, cx 342.370, cy 235.537, RMS 0.409 px.
#[test]
fn camera_with_opencvs_corner_window_reproduces_calibrate_camera() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("left.yml");
    handeye()
        .arg("camera")
        .args(left_pictures())
        .args(["--target", BOARD, "--subpix-window", "11", "--out"])
        .arg(&out)
        .assert()
        .success()
        .stderr(predicate::str::contains("RMS 0.409 px"));
    let cam = handeye_vision::read_camera(&out).unwrap();
    for (got, want, what) in [
        (cam.fx, 536.073, "fx"),
        (cam.fy, 536.016, "fy"),
        (cam.cx, 342.370, "cx"),
        (cam.cy, 235.537, "cy"),
    ] {
        assert!((got - want).abs() < 0.05, "{what}: {got} against OpenCV's {want}");
    }
}

/// The rig with OpenCV's corner window: the corners `stereoCalibrate` was computed on, so X lands
/// within issue 9's 0.2 mm / 0.04° of its answer (SOURCE.md: right_T_left rotation vector
/// (0.0155°, 0.2023°, −0.2366°)).
#[test]
fn the_rig_with_opencvs_corner_window_lands_on_stereo_calibrate() {
    let got = solve_rig_json(&["--camera", &rig_camera(), "--subpix-window", "11"]);
    assert_eq!(
        got["corner_refiner"],
        serde_json::json!({"refiner": "subpix", "half_window": 11})
    );
    let t = matrix(&got["transform"]);
    let off = ((0..3)
        .map(|i| (t[(i, 3)] * 1e3 - LEFT_T_RIGHT_MM[i]).powi(2))
        .sum::<f64>())
    .sqrt();
    let right_t_left =
        nalgebra::Rotation3::from_scaled_axis(nalgebra::Vector3::new(0.0155, 0.2023, -0.2366).map(f64::to_radians));
    let r = nalgebra::Rotation3::from_matrix_unchecked(t.fixed_view::<3, 3>(0, 0).into_owned());
    let angle = (right_t_left * r).angle().to_degrees();
    assert!(
        off < 0.2 && angle < 0.04,
        "{off:.3} mm, {angle:.4}° from stereoCalibrate"
    );
}

#[test]
fn a_subpix_window_out_of_range_or_without_pictures_is_refused() {
    let camera = |n: &'static str| {
        vec![
            "camera",
            "x.jpg",
            "--target",
            BOARD,
            "--out",
            "o.yml",
            "--subpix-window",
            n,
        ]
    };
    let stations = rig().join("stations.csv").display().to_string();
    let cases = [
        (camera("0"), "--subpix-window"),
        (camera("101"), "--subpix-window"),
        (camera("5.5"), "--subpix-window"),
        (vec!["solve", &stations, "--subpix-window", "11"], "--target"),
    ];
    for (args, says) in cases {
        handeye()
            .args(&args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(says))
            .stdout(predicate::str::is_empty());
    }
}

/// A picture narrower than the corner detector's ring made it index past the picture (found by
/// fuzzing `detect`): it is now skipped, named, and never a panic.
#[test]
fn a_tiny_picture_is_skipped_not_a_panic() {
    let dir = TempDir::new().unwrap();
    let tiny = dir.path().join("tiny.png");
    blank(&tiny, 1, 17);
    let out = handeye()
        .arg("camera")
        .arg(&tiny)
        .args(["--target", BOARD, "--out"])
        .arg(dir.path().join("camera.yml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("tiny.png (the picture is 1×17 px"), "{err}");
    assert!(!dir.path().join("camera.yml").exists());
}

// Issue 19: pictures as hostile input.

/// CRC-32 (ISO-HDLC, PNG's), for a patched header to stay a valid chunk.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A small PNG whose header declares `width` × `height` (its pixels the small one's).
fn png_declaring(width: u32, height: u32) -> Vec<u8> {
    let picture = handeye_vision::Picture::from_gray(64, 48, vec![128; 64 * 48]).unwrap();
    let mut png = picture.to_png().unwrap();
    // Signature (8), IHDR's length (4) and type (4), then width and height, then its CRC at 29.
    png[16..20].copy_from_slice(&width.to_be_bytes());
    png[20..24].copy_from_slice(&height.to_be_bytes());
    let crc = crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    png
}

/// A rig JPEG whose start-of-frame declares `width` × `height`.
fn jpeg_declaring(width: u16, height: u16) -> Vec<u8> {
    let mut jpeg = std::fs::read(rig().join("right01.jpg")).unwrap();
    let sof = jpeg
        .windows(2)
        .position(|w| w[0] == 0xFF && (w[1] == 0xC0 || w[1] == 0xC2))
        .unwrap();
    jpeg[sof + 5..sof + 7].copy_from_slice(&height.to_be_bytes());
    jpeg[sof + 7..sof + 9].copy_from_slice(&width.to_be_bytes());
    jpeg
}

fn solve_fails_in_time(stations: &Path, extra: &[&str]) -> String {
    let out = handeye()
        .arg("solve")
        .arg(stations)
        .args(["--target", BOARD])
        .args(extra)
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A picture was decoded and searched in full before its size was compared with the camera's (a
/// 389 KB PNG declaring 20,000 × 20,000: 665 s and 8.2 GB); a FIFO named as a picture blocked
/// forever; a JPEG cut in half was decoded with grey fill and its corners used.
#[test]
fn pictures_are_checked_before_they_are_decoded() {
    let dir = TempDir::new().unwrap();
    let camera = rig_camera();
    let put = |name: &str, bytes: &[u8]| {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        path.display().to_string()
    };
    let png = put("huge.png", &png_declaring(20_000, 20_000));
    let err = solve_fails_in_time(&stations_with(dir.path(), &[(2, &png)]), &["--camera", &camera]);
    assert!(
        err.contains("stations.csv:4: image") && err.contains("is 20000×20000 pixels but the camera is 640×480"),
        "{err}"
    );
    let jpeg = put("patched.jpg", &jpeg_declaring(8000, 8000));
    let err = solve_fails_in_time(&stations_with(dir.path(), &[(1, &jpeg)]), &["--camera", &camera]);
    assert!(err.contains("is 8000×8000 pixels but the camera is 640×480"), "{err}");
    // Without a camera, a declared size beyond any picture is refused before it is decoded.
    let vast = put("vast.png", &png_declaring(40_000, 40_000));
    let err = solve_fails_in_time(&stations_with(dir.path(), &[(1, &vast)]), &["--calibrate-camera"]);
    assert!(
        err.contains("its header declares 40000 × 40000 pixels, beyond the largest picture read"),
        "{err}"
    );
    let whole = std::fs::read(rig().join("right02.jpg")).unwrap();
    let cut = put("cut.jpg", &whole[..whole.len() / 2]);
    let err = solve_fails_in_time(&stations_with(dir.path(), &[(2, &cut)]), &["--camera", &camera]);
    assert!(
        err.contains("stations.csv:4: cannot read image") && err.contains("cut short"),
        "{err}"
    );
    let fifo = dir.path().join("pipe.png");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let fifo = fifo.display().to_string();
    let err = solve_fails_in_time(&stations_with(dir.path(), &[(3, &fifo)]), &["--camera", &camera]);
    assert!(
        err.contains("not a regular file (a device, FIFO or socket); name a picture"),
        "{err}"
    );
}

/// `simulate --images --force` wrote a picture through a symbolic link, though the refusal promises
/// links are replaced, never followed; stations it could not aim were dropped without a word (20
/// asked, 7 written, the truth saying 20).
#[test]
fn simulated_pictures_are_written_as_every_output_is() {
    let dir = TempDir::new().unwrap();
    let pictures = dir.path().join("pictures");
    std::fs::create_dir(&pictures).unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "mine").unwrap();
    std::os::unix::fs::symlink(&victim, pictures.join("station001.png")).unwrap();
    let simulate = |force: bool, board: &str, truth: &Path| {
        let mut cmd = handeye();
        cmd.args(["simulate", "--stations", "20", "--target", board, "--images"])
            .arg(&pictures)
            .arg("--out")
            .arg(dir.path().join("stations.csv"))
            .arg("--truth")
            .arg(truth);
        if force {
            cmd.arg("--force");
        }
        cmd.output().unwrap()
    };
    let out = simulate(false, BOARD, &dir.path().join("truth.json"));
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a symbolic link"));
    let out = simulate(true, BOARD, &dir.path().join("truth.json"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "mine");
    let written = std::fs::symlink_metadata(pictures.join("station001.png")).unwrap();
    assert!(written.is_file());

    // A board too large to keep in view from some stations.
    let out = simulate(true, "chessboard:40x30:0.04", &dir.path().join("truth.json"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8(out.stderr).unwrap();
    let truth: Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("truth.json")).unwrap()).unwrap();
    let kept = truth["stations"].as_u64().unwrap();
    assert!(kept < 20, "{truth}");
    assert!(
        err.contains(&format!(
            "{} of the 20 stations asked for could not be aimed",
            20 - kept
        )),
        "{err}"
    );
    let rows = std::fs::read_to_string(dir.path().join("stations.csv")).unwrap();
    assert_eq!(
        rows.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("robot_"))
            .count() as u64,
        kept
    );
}

/// A square size of 0.001 m on the rig's 25 mm board was taken: X landed 0.3 m off with a σ of 7–10
/// mm, and the refusal blamed "motions too few or too small". The scale that makes the pictures
/// agree with the robot is named instead; 4 % off (a printer's "fit to page") is named too.
#[test]
fn a_wrong_square_size_is_named_as_such() {
    let camera = rig_camera();
    for (square, says) in [("0.001", "look 24.8"), ("0.024", "look 1.03")] {
        let out = handeye()
            .arg("solve")
            .arg(rig().join("stations.csv"))
            .args(["--target", &format!("chessboard:9x6:{square}"), "--camera", &camera])
            .output()
            .unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains(&format!("the board's squares {says}")) && err.contains("with squares of 0.0249 m"),
            "{square}: {err}"
        );
    }
}

/// Every row naming the same picture was refused as "the robot does not rotate" (it rotates 180°).
#[test]
fn one_picture_for_two_stations_is_named() {
    let dir = TempDir::new().unwrap();
    let same = rig().join("right01.jpg").display().to_string();
    let err = solve_fails_in_time(
        &stations_with(dir.path(), &[(1, &same), (4, &same)]),
        &["--camera", &rig_camera()],
    );
    assert!(
        err.contains("stations.csv:6: image") && err.contains("is named by station 1 too"),
        "{err}"
    );
}

/// A board spec smaller than the printed board said "the board is not whole".
#[test]
fn a_target_smaller_than_the_board_is_named() {
    let out = handeye()
        .arg("solve")
        .arg(rig().join("stations.csv"))
        .args(["--target", "chessboard:7x5:0.025", "--camera", &rig_camera()])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("the board in the picture has 9×6 inner corners, more than the 7×5 the target says"),
        "{err}"
    );
}

/// A camera file in OpenCV's FileStorage YAML, written here from the truth's camera (not by the
/// code under test).
fn opencv_camera_file(path: &Path, camera: &Value) {
    let f = |k: &str| camera[k].as_f64().unwrap();
    let d: Vec<String> = camera["distortion"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| format!("{:e}", v.as_f64().unwrap()))
        .collect();
    let text = format!(
        "%YAML:1.0\n---\nimage_width: {}\nimage_height: {}\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   \
         data: [ {:e}, 0., {:e}, 0., {:e}, {:e}, 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   \
         dt: d\n   data: [ {} ]\n",
        camera["width"],
        camera["height"],
        f("fx"),
        f("cx"),
        f("fy"),
        f("cy"),
        d.join(", ")
    );
    std::fs::write(path, text).unwrap();
}

/// Issue 20: `locate` on renders puts the board's corners where the truth has them, each coordinate
/// within 2σ in at least 90 % of cases (both setups); `verify` passes touches at the true corners
/// and exits 4 for touches 5 mm off.
#[test]
fn located_corners_are_where_the_truth_has_them_and_touches_verify() {
    let dir = TempDir::new().unwrap();
    let (mut inside, mut total) = (0, 0);
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (csv, truth) = (
            dir.path().join(format!("{setup}.csv")),
            dir.path().join(format!("{setup}.json")),
        );
        handeye()
            .args([
                "simulate",
                "--stations",
                "8",
                "--seed",
                "11",
                "--setup",
                setup,
                "--target",
                BOARD,
                "--images",
            ])
            .arg(dir.path().join(setup))
            .arg("--out")
            .arg(&csv)
            .arg("--truth")
            .arg(&truth)
            .assert()
            .success();
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
        let camera = dir.path().join(format!("{setup}-camera.yml"));
        opencv_camera_file(&camera, &truth["camera"]);
        let out = handeye()
            .arg("solve")
            .arg(&csv)
            .args(["--setup", setup, "--target", BOARD, "--camera"])
            .arg(&camera)
            .args(["--format", "json", "--no-cross-validation"])
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let calibration = dir.path().join(format!("{setup}-calibration.json"));
        std::fs::write(&calibration, &out.stdout).unwrap();
        let z = matrix(&truth["target"]);
        let stations = handeye_io::read_image_stations(&csv, &handeye_io::Layout::CORE).unwrap();
        let mut touches = String::from(
            "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image,corner,touch_x,touch_y,touch_z\n",
        );
        let mut off = touches.clone();
        for (k, (pose, image)) in stations.robot.iter().zip(&stations.images).enumerate() {
            let t = pose.translation;
            let [qw, qx, qy, qz] = pose.quaternion_wxyz();
            let robot_pose = format!("{} {} {} {qw} {qx} {qy} {qz}", t.x, t.y, t.z);
            let out = handeye()
                .arg("locate")
                .arg(&calibration)
                .arg("--image")
                .arg(dir.path().join(image))
                .args(["--robot-pose", &robot_pose, "--target", BOARD, "--camera"])
                .arg(&camera)
                .args(["--format", "json"])
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{setup} {image}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let got: Value = serde_json::from_slice(&out.stdout).unwrap();
            // The truth: the board where the true constant puts it (the robot poses are exact).
            let base_t_target = match setup {
                "eye-in-hand" => z,
                _ => pose.to_matrix() * z,
            };
            let corners = got["corners"].as_array().unwrap();
            assert_eq!(corners.len(), 54, "{setup} {image}");
            for c in corners {
                let q: Vec<f64> = (0..3).map(|i| c["target_point"][i].as_f64().unwrap()).collect();
                let want = base_t_target * nalgebra::Vector4::new(q[0], q[1], q[2], 1.0);
                let p = &c["prediction"];
                for i in 0..3 {
                    let err = (p["base_point"][i].as_f64().unwrap() - want[i]) * 1e3;
                    let sigma = p["covariance_mm2"][i][i].as_f64().unwrap().sqrt();
                    inside += usize::from(err.abs() <= 2.0 * sigma);
                    total += 1;
                }
            }
            // A touch at every fourth picture's corner k, where the truth has it, and 5 mm off.
            if k % 2 == 0 {
                let id = [0usize, 8, 45, 53][k / 2];
                let q = nalgebra::Vector4::new((id % 9) as f64 * 0.025, (id / 9) as f64 * 0.025, 0.0, 1.0);
                let at = base_t_target * q;
                let row = |dz: f64| {
                    format!(
                        "{},{},{},{qw},{qx},{qy},{qz},{image},{id},{},{},{}\n",
                        t.x,
                        t.y,
                        t.z,
                        at.x,
                        at.y,
                        at.z + dz
                    )
                };
                touches.push_str(&row(0.0));
                off.push_str(&row(0.005));
            }
        }
        let (good, bad) = (
            dir.path().join(format!("{setup}-touches.csv")),
            dir.path().join(format!("{setup}-off.csv")),
        );
        std::fs::write(&good, touches).unwrap();
        std::fs::write(&bad, off).unwrap();
        let verify = |file: &Path| {
            handeye()
                .arg("verify")
                .arg(&calibration)
                .arg(file)
                .args(["--target", BOARD, "--camera"])
                .arg(&camera)
                .args(["--format", "json"])
                .output()
                .unwrap()
        };
        let ok = verify(&good);
        assert_eq!(
            ok.status.code(),
            Some(0),
            "{setup}: {}",
            String::from_utf8_lossy(&ok.stderr)
        );
        let report: Value = serde_json::from_slice(&ok.stdout).unwrap();
        assert_eq!(report["verdict"], "consistent");
        assert_eq!(report["touches"].as_array().unwrap().len(), 4);
        assert!(report["rms_mm"].as_f64().unwrap() < 0.5, "{setup}: {report}");
        let off = verify(&bad);
        assert_eq!(off.status.code(), Some(4), "{setup}");
        let report: Value = serde_json::from_slice(&off.stdout).unwrap();
        assert_eq!(report["verdict"], "inconsistent");
        assert!((report["max_mm"].as_f64().unwrap() - 5.0).abs() < 0.5);
    }
    let share = inside as f64 / total as f64;
    assert!(share >= 0.9, "{inside} of {total} corner coordinates within 2σ");
}

/// `locate` and `verify` refuse what they cannot do, each saying why and where.
#[test]
fn locate_and_verify_refuse_bad_requests() {
    let dir = TempDir::new().unwrap();
    let rig_stations = rig().join("stations.csv");
    let out = handeye()
        .arg("solve")
        .arg(&rig_stations)
        .args([
            "--target",
            BOARD,
            "--camera",
            &rig_camera(),
            "--format",
            "json",
            "--no-cross-validation",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let calibration = dir.path().join("rig.json");
    std::fs::write(&calibration, &out.stdout).unwrap();
    let picture = rig().join("right01.jpg");
    let locate = |extra: &[&str]| {
        let mut cmd = handeye();
        cmd.arg("locate").arg(&calibration).arg("--image").arg(&picture);
        cmd.args(["--target", BOARD, "--camera", &rig_camera()]).args(extra);
        cmd.assert()
    };
    locate(&[])
        .code(2)
        .stderr(predicate::str::contains("--robot-pose is needed eye-in-hand"));
    let pose = "0 0 0 1 0 0 0";
    locate(&["--robot-pose", pose, "--corner", "54"])
        .code(2)
        .stderr(predicate::str::contains("corners 0 to 53"));
    locate(&["--robot-pose", "0 0 0 2 0 0 0"])
        .code(2)
        .stderr(predicate::str::contains("quaternion that is not of unit length"));
    locate(&["--robot-pose", "1 2 3"])
        .code(2)
        .stderr(predicate::str::contains("is not a pose"));
    locate(&["--robot-pose", pose, "--corner", "0"])
        .success()
        .stdout(predicate::str::contains("board found"));
    // Every picture of a station file at once, each from its own robot pose.
    let all = handeye()
        .arg("locate")
        .arg(&calibration)
        .arg("--stations")
        .arg(&rig_stations)
        .args([
            "--target",
            BOARD,
            "--camera",
            &rig_camera(),
            "--corner",
            "0",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(all.status.success(), "{}", String::from_utf8_lossy(&all.stderr));
    let all: Value = serde_json::from_slice(&all.stdout).unwrap();
    assert_eq!(all.as_array().unwrap().len(), 13);
    assert_eq!(all[0]["corners"].as_array().unwrap().len(), 1);
    handeye()
        .arg("locate")
        .arg(&calibration)
        .arg("--stations")
        .arg(&rig_stations)
        .arg("--image")
        .arg(&picture)
        .args(["--target", BOARD, "--camera", &rig_camera()])
        .assert()
        .code(2);
    // A picture of another size than the camera's, and a board that is not in it.
    let small = dir.path().join("small.png");
    std::fs::write(
        &small,
        handeye_vision::Picture::from_gray(32, 24, vec![128; 32 * 24])
            .unwrap()
            .to_png()
            .unwrap(),
    )
    .unwrap();
    handeye()
        .arg("locate")
        .arg(&calibration)
        .arg("--image")
        .arg(&small)
        .args(["--robot-pose", pose, "--target", BOARD, "--camera", &rig_camera()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("is 32×24 pixels but the camera is 640×480"));
    handeye()
        .arg("locate")
        .arg(&calibration)
        .arg("--image")
        .arg(&picture)
        .args([
            "--robot-pose",
            pose,
            "--target",
            "chessboard:7x4:0.025",
            "--camera",
            &rig_camera(),
        ])
        .assert()
        .code(1);
    // Touches: a corner id that is not the board's, at its line; a missing column, at the header.
    let header =
        "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image,corner,touch_x,touch_y,touch_z\n";
    let image = picture.display().to_string();
    let cases = [
        (
            format!("{header}0,0,0,1,0,0,0,{image},2.5,0,0,0\n"),
            ":2: corner 2.5 is not one of",
        ),
        (
            format!("{header}0,0,0,1,0,0,0,{image},0,0,0,0\n0,0,0,1,0,0,0,{image},99,0,0,0\n"),
            ":3: corner 99",
        ),
        (format!("{header}0,0,0,1,0,0,0,{image},0,0,nan,0\n"), ":2:"),
        (
            "robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz,image,corner\n".to_string()
                + &format!("0,0,0,1,0,0,0,{image},0\n"),
            ":1: ",
        ),
    ];
    for (text, words) in cases {
        let file = dir.path().join("touches.csv");
        std::fs::write(&file, text).unwrap();
        handeye()
            .arg("verify")
            .arg(&calibration)
            .arg(&file)
            .args(["--target", BOARD, "--camera", &rig_camera()])
            .assert()
            .code(1)
            .stderr(predicate::str::contains(format!("touches.csv{words}")));
    }
}

/// A SCARA's pictures (the tool turns about the vertical only), both setups, 8 stations, the true
/// camera given: refused without a known value, naming the options; with the truth's height, the
/// pixel-level fit holds it and lands within a millimetre, marked in the JSON.
#[test]
fn a_scaras_pictures_solve_with_a_known_height() {
    let dir = TempDir::new().unwrap();
    let camera = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/recipes/touch-test/camera.yml");
    for setup in ["eye-in-hand", "eye-to-hand"] {
        let (csv, truth) = (
            dir.path().join(format!("{setup}.csv")),
            dir.path().join(format!("{setup}.json")),
        );
        handeye()
            .args([
                "simulate",
                "--stations",
                "8",
                "--seed",
                "4",
                "--setup",
                setup,
                "--target",
                BOARD,
            ])
            .args(["--robot", "scara", "--tilt-deg", "0.05", "--camera"])
            .arg(&camera)
            .arg("--images")
            .arg(dir.path().join(setup))
            .arg("--out")
            .arg(&csv)
            .arg("--truth")
            .arg(&truth)
            .assert()
            .success();
        let truth: Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
        let solve = |extra: &[&str]| {
            handeye()
                .arg("solve")
                .arg(&csv)
                .args(["--setup", setup, "--target", BOARD, "--camera"])
                .arg(&camera)
                .args(["--format", "json", "--no-cross-validation"])
                .args(extra)
                .output()
                .unwrap()
        };
        let out = solve(&[]);
        assert_eq!(out.status.code(), Some(3), "{setup}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--target-height M or --sensor-offset M"));
        let (flag, value) = match setup {
            "eye-in-hand" => ("--target-height", matrix(&truth["target"])[(2, 3)]),
            _ => ("--sensor-offset", matrix(&truth["transform"])[(2, 3)]),
        };
        let out = solve(&[flag, &value.to_string()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let got: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(got["motion_class"]["class"], "parallel-rotation-axes");
        assert_eq!(got["constraints"][0]["source"], "user");
        assert!(
            got["reprojection_rms_px"].as_f64().unwrap() < 0.5,
            "{setup}: the pixel-level fit ran"
        );
        let x = matrix(&got["transform"]) - matrix(&truth["transform"]);
        let off = x.fixed_view::<3, 1>(0, 3).norm();
        assert!(off < 1e-3, "{setup}: {off}");
    }
}

fn pose_words(v: &Value) -> String {
    let t = v["translation"].as_array().unwrap();
    let q = &v["quaternion"];
    [
        t[0].clone(),
        t[1].clone(),
        t[2].clone(),
        q["w"].clone(),
        q["x"].clone(),
        q["y"].clone(),
        q["z"].clone(),
    ]
    .iter()
    .map(|x| x.as_f64().unwrap().to_string())
    .collect::<Vec<_>>()
    .join(" ")
}

fn plan_json(dir: &Path, args: &[&str]) -> Value {
    let out = handeye()
        .current_dir(dir)
        .arg("plan")
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Issue 22, end to end on both cells: a plan's stations are reachable (fk of its joint columns is
/// its robot columns), within the limits (fk warns of none), rendered with no station left out and
/// every picture's board found, and solved to the X it was planned with; --next on that recording
/// predicts a gain, and --until-mm stops where the σ asked for is reached.
#[test]
fn a_plan_is_reachable_renders_and_solves() {
    let dir = TempDir::new().unwrap();
    let camera = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/recipes/touch-test/camera.yml");
    let camera = camera.to_str().unwrap();
    for (model, setup) in [("ur5e", "eye-in-hand"), ("panda", "eye-to-hand")] {
        let plan = plan_json(
            dir.path(),
            &[
                "--robot-model",
                model,
                "--setup",
                setup,
                "--stations",
                "8",
                "--camera",
                camera,
                "--out",
                "plan.csv",
                "--force",
            ],
        );
        assert_eq!(plan["stations"].as_array().unwrap().len(), 8, "{model}");
        let p = plan["predicted"]["translation_mm"].as_f64().unwrap();
        assert!(p > 0.0 && p < 5.0, "{model}: {p}");
        let curve = plan["curve"].as_array().unwrap();
        assert!(curve.len() >= 15, "{model}");
        // fk of the joint columns, against the robot columns written beside them.
        let fk = handeye()
            .current_dir(dir.path())
            .args(["fk", "plan.csv", "--robot-model", model])
            .output()
            .unwrap();
        assert!(
            fk.status.success() && fk.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&fk.stderr)
        );
        let written = std::fs::read_to_string(dir.path().join("plan.csv")).unwrap();
        let fk_rows: Vec<Vec<f64>> = String::from_utf8(fk.stdout)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        for (row, line) in fk_rows.iter().zip(written.lines().skip(1)) {
            let robot: Vec<f64> = line.split(',').take(7).map(|x| x.parse().unwrap()).collect();
            // The same rotation: q and −q alike.
            let sign = if robot[3] * row[3] + robot[4] * row[4] < 0.0 {
                -1.0
            } else {
                1.0
            };
            for k in 0..7 {
                let (a, b) = (row[k], if k >= 3 { sign * robot[k] } else { robot[k] });
                assert!((a - b).abs() < 1e-9, "{model}: {row:?} against {robot:?}");
            }
        }
        let out = handeye()
            .current_dir(dir.path())
            .args([
                "simulate", "--plan", "plan.csv", "--setup", setup, "--images", "pics", "--out", "rec.csv",
            ])
            .args([
                "--x",
                &pose_words(&plan["x"]),
                "--board-pose",
                &pose_words(&plan["board_pose"]),
            ])
            .args(["--camera", camera, "--force"])
            .output()
            .unwrap();
        assert!(
            out.status.success() && out.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let solved = handeye()
            .current_dir(dir.path())
            .args([
                "solve", "rec.csv", "--setup", setup, "--target", BOARD, "--camera", camera, "--format", "json",
            ])
            .output()
            .unwrap();
        assert!(solved.status.success(), "{}", String::from_utf8_lossy(&solved.stderr));
        let got: Value = serde_json::from_slice(&solved.stdout).unwrap();
        let images = got["images"].as_array().unwrap();
        assert_eq!(images.len(), 8);
        assert!(
            images.iter().all(|i| i["detected"] == true && i["corners"] == 54),
            "{model}"
        );
        let (x, truth) = (matrix(&got["transform"]), matrix(&plan["x"]));
        let off = (x.fixed_view::<3, 1>(0, 3) - truth.fixed_view::<3, 1>(0, 3)).norm();
        assert!(off < 1e-3, "{model}: {off} m");
        // What to add to that recording: its answer replaces the rough guess, and the plan gains.
        let next = plan_json(
            dir.path(),
            &[
                "--robot-model",
                model,
                "--setup",
                setup,
                "--stations",
                "3",
                "--camera",
                camera,
                "--next",
                "rec.csv",
            ],
        );
        let solved_rec = handeye()
            .current_dir(dir.path())
            .args([
                "detect",
                "rec.csv",
                "--target",
                BOARD,
                "--camera",
                camera,
                "--out",
                "poses.csv",
                "--force",
            ])
            .output()
            .unwrap();
        assert!(
            solved_rec.status.success(),
            "{}",
            String::from_utf8_lossy(&solved_rec.stderr)
        );
        let next_poses = plan_json(
            dir.path(),
            &[
                "--robot-model",
                model,
                "--setup",
                setup,
                "--stations",
                "3",
                "--camera",
                camera,
                "--next",
                "poses.csv",
            ],
        );
        for n in [&next, &next_poses] {
            if n["recorded"] == 0 {
                continue;
            }
            let (before, after) = (
                n["before"]["translation_mm"].as_f64().unwrap(),
                n["predicted"]["translation_mm"].as_f64().unwrap(),
            );
            assert!(after < before, "{model}: {before} → {after}");
            assert_eq!(n["predicted"]["stations"], 11);
        }
        assert_eq!(next_poses["recorded"], 8);
    }
    let until = plan_json(dir.path(), &["--robot-model", "ur5e", "--until-mm", "0.2"]);
    let n = until["stations"].as_array().unwrap().len();
    assert!(until["predicted"]["translation_mm"].as_f64().unwrap() <= 0.2);
    let fewer = plan_json(dir.path(), &["--robot-model", "ur5e", "--until-mm", "0.4"]);
    assert!(fewer["stations"].as_array().unwrap().len() < n);
}

/// Every way a plan can be asked for wrongly is refused by name, before anything is written; a
/// cell with no usable view says why the views were turned down.
#[test]
fn plan_mistakes_are_named() {
    let dir = TempDir::new().unwrap();
    let refused = |args: &[&str], code: i32, says: &str| {
        let out = handeye()
            .current_dir(dir.path())
            .arg("plan")
            .args(args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    };
    refused(&["--stations", "5"], 2, "--robot-model");
    refused(&["--robot-model", "ur5e", "--stations", "2"], 2, "--stations");
    refused(
        &["--robot-model", "ur5e", "--stations", "5", "--until-mm", "0.3"],
        2,
        "--until-mm",
    );
    refused(&["--robot-model", "ur5e", "--max-tilt-deg", "95"], 2, "--max-tilt-deg");
    refused(&["--robot-model", "ur5e", "--until-mm", "-1"], 2, "--until-mm");
    refused(&["--robot-model", "ur5e", "--keep-out", "1 0 0 0 1 1"], 2, "--keep-out");
    refused(&["--robot-model", "ur5e", "--keep-out", "1 0 0"], 2, "--keep-out");
    refused(
        &["--robot-model", "ur5e", "--start-joints-deg", "0 0 0"],
        2,
        "--start-joints-deg",
    );
    refused(
        &["--robot-model", "ur5e", "--start-joints-deg", "0 0 0 0 0 900"],
        2,
        "--start-joints-deg",
    );
    refused(&["--robot-model", "ur5e", "--x", "0 0 0 2 0 0 0"], 2, "--x");
    refused(
        &["--robot-model", "ur5e", "--board-pose", "nan 0 0 1 0 0 0"],
        2,
        "--board-pose",
    );
    refused(&["--robot-model", "ur5e", "--fov-deg", "60"], 2, "--resolution");
    refused(
        &["--robot-model", "ur5e", "--fov-deg", "200", "--resolution", "640x480"],
        2,
        "--fov-deg",
    );
    refused(
        &["--robot-model", "ur5e", "--fov-deg", "60", "--resolution", "640"],
        2,
        "--resolution",
    );
    refused(&["--robot-model", "ur5e", "--floor-z", "inf"], 2, "--floor-z");
    refused(&["--robot-model", "ur5e", "--at", "0 0"], 2, "--at");
    refused(&["--robot-model", "ur5e", "--camera", "missing.yml"], 1, "missing.yml");
    refused(&["--robot-model", "ur5e", "--next", "missing.csv"], 1, "missing.csv");
    refused(
        &["--robot-model", "ur5e", "--min-square-px", "900"],
        1,
        "candidate views are usable",
    );
    refused(&["--robot-model", "panda", "--urscript", "p.script"], 2, "--urscript");
    assert!(!dir.path().join("p.script").exists());
    std::fs::write(dir.path().join("taken.csv"), "mine").unwrap();
    refused(&["--robot-model", "ur5e", "--out", "taken.csv"], 1, "taken.csv");
    assert_eq!(std::fs::read_to_string(dir.path().join("taken.csv")).unwrap(), "mine");
    // simulate --plan needs the truth it pictures the plan with.
    let out = handeye()
        .current_dir(dir.path())
        .args(["simulate", "--plan", "taken.csv", "--images", "pics"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = handeye()
        .current_dir(dir.path())
        .args([
            "simulate",
            "--plan",
            "taken.csv",
            "--images",
            "pics",
            "--x",
            "0 0 0 1 0 0 0",
        ])
        .args(["--board-pose", "0 0 0 1 0 0 0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("taken.csv"));
}

/// Ten planned stations of a UR5e with a real arm's 0.1° and 0.5 mm of noise (bench/plan.py's
/// seed 4): the left-out pictures once favoured taking the robot poses as exact by 1.22×, which put
/// X 6 mm off. Taken as exact they predict left-out pictures ~90 times the pixels' noise, which
/// exact poses never do: the fit weighs the robot's noise, and X is within a millimetre.
#[test]
fn an_arm_with_real_noise_is_weighed_on_a_planned_recording() {
    let dir = TempDir::new().unwrap();
    let camera = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/recipes/touch-test/camera.yml");
    let camera = camera.to_str().unwrap();
    let noise = ["--robot-rot-noise-deg", "0.1", "--robot-trans-noise-mm", "0.5"];
    let out = handeye()
        .current_dir(dir.path())
        .args([
            "plan",
            "--robot-model",
            "ur5e",
            "--camera",
            camera,
            "--stations",
            "10",
            "--seed",
            "4",
        ])
        .args(noise)
        .args(["--pixel-noise", "0.027", "--out", "plan.csv"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let x = "0.003805591 0.050523388 0.059969959 0.999836357 -0.006567522 -0.001760471 0.016763872";
    let board = "-0.590504129 -0.069441028 0.009096881 0.006282115 0.999847844 -0.016204345 -0.001497634";
    let out = handeye()
        .current_dir(dir.path())
        .args([
            "simulate",
            "--plan",
            "plan.csv",
            "--x",
            x,
            "--board-pose",
            board,
            "--images",
            "pics",
        ])
        .args(["--out", "rec.csv", "--camera", camera, "--seed", "4"])
        .args(noise)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = handeye()
        .current_dir(dir.path())
        .args([
            "solve", "rec.csv", "--target", BOARD, "--camera", camera, "--format", "json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got["pixel_noise"]["held_out"]["weighed"], true);
    let t = matrix(&got["transform"]);
    let truth = [0.003805591, 0.050523388, 0.059969959];
    let off = (0..3).map(|i| (t[(i, 3)] - truth[i]).powi(2)).sum::<f64>().sqrt();
    assert!(off < 1e-3, "{off} m");
}

/// The example recording's truth (`handeye_vision::recording::example`): X's translation, metres.
const EXAMPLE_X_M: [f64; 3] = [0.03, -0.06, 0.08];
const EXAMPLE_BOARD: &str = "chessboard:8x5:0.03";

fn bag_json(bag: &Path, out: &Path, extra: &[&str]) -> Value {
    let run = handeye()
        .arg("bag")
        .arg(bag)
        .args(["--base-frame", "base_link", "--gripper-frame", "tool0"])
        .args(["--image-topic", "/camera/image_raw", "--target", EXAMPLE_BOARD])
        .arg("--out-dir")
        .arg(out)
        .args(["--format", "json"])
        .args(extra)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    serde_json::from_slice(&run.stdout).unwrap()
}

/// A simulated stop-and-go recording in each storage, its camera clock offset by tens of
/// milliseconds either way: every stop found once and no moving frame kept, the offset within
/// 2 ms, and X from the written stations within 3σ of the truth on every axis.
#[test]
fn a_bag_in_each_storage_gives_its_stops_its_clock_offset_and_x() {
    let dir = TempDir::new().unwrap();
    for (storage, name, offset) in [
        ("mcap", "rec.mcap", 0.037),
        ("ros1", "rec.bag", -0.021),
        ("sqlite3", "rec.db3", 0.012),
    ] {
        let bag = dir.path().join(name);
        handeye()
            .args(["simulate-bag"])
            .arg(&bag)
            .args(["--storage", storage, "--time-offset", &offset.to_string()])
            .assert()
            .success();
        handeye().arg("bag").arg(&bag).arg("--list").assert().success().stdout(
            predicate::str::contains("flange (1901 samples")
                .and(predicate::str::contains("tool0 (static)"))
                .and(predicate::str::contains(
                    "/camera/image_raw [sensor_msgs/msg/Image]: 114 messages, 15.0 Hz",
                )),
        );
        // The same listing for a program: keys, not lines.
        let run = handeye()
            .arg("bag")
            .arg(&bag)
            .args(["--list", "--format", "json"])
            .output()
            .unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let listing: Value = serde_json::from_slice(&run.stdout).unwrap();
        let topics = listing["topics"].as_array().unwrap();
        let images = topics.iter().find(|t| t["name"] == "/camera/image_raw").unwrap();
        assert_eq!(images["type"], "sensor_msgs/msg/Image");
        assert_eq!(images["messages"], 114);
        assert!((images["rate_hz"].as_f64().unwrap() - 15.0).abs() < 0.05, "{images}");
        let edges = listing["tf"].as_array().unwrap();
        let edge = |child: &str| {
            edges
                .iter()
                .find(|e| e["child"] == child)
                .unwrap_or_else(|| panic!("{listing}"))
        };
        assert_eq!(edge("flange")["static"], false);
        assert_eq!(edge("flange")["samples"], 1901);
        assert_eq!(edge("tool0")["static"], true);
        assert_eq!(edge("tool0")["parent"], "flange");
        let [a, b] = [0, 1].map(|i| listing["span_s"][i].as_f64().unwrap());
        assert!(b - a > 7.0, "{listing}");
        handeye()
            .arg("bag")
            .arg(&bag)
            .args(["--list", "--format", "ros2"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--list prints text, json or yaml"));
        let out = dir.path().join(format!("{storage}-out"));
        let got = bag_json(&bag, &out, &[]);
        let estimated = got["offset_s"].as_f64().unwrap();
        assert!(
            (estimated - offset).abs() < 2e-3,
            "{storage}: {estimated} against {offset}"
        );
        assert_eq!(got["offset_source"], "estimated");
        assert_eq!(got["kept"], 6, "{storage}");
        assert_eq!(got["stations"].as_array().unwrap().len(), 6);
        assert!(got["moving"].as_u64().unwrap() > 50);
        // Every left-out frame was taken while the robot moved faster than a still one may.
        for f in got["left_out"].as_array().unwrap() {
            assert!(
                f["speed_mm_s"].as_f64().unwrap() > 1.0 || f["speed_deg_s"].as_f64().unwrap() > 0.1,
                "{f}"
            );
        }
        let solved = handeye()
            .arg("solve")
            .arg(out.join("stations.csv"))
            .args(["--target", EXAMPLE_BOARD, "--camera"])
            .arg(out.join("camera.yaml"))
            .args(["--format", "json"])
            .output()
            .unwrap();
        assert!(solved.status.success(), "{}", String::from_utf8_lossy(&solved.stderr));
        let solved: Value = serde_json::from_slice(&solved.stdout).unwrap();
        let t = &solved["transform"]["translation"];
        let sigma = &solved["uncertainty"]["translation_mm_1sigma"];
        for i in 0..3 {
            let err_mm = (t[i].as_f64().unwrap() - EXAMPLE_X_M[i]).abs() * 1e3;
            assert!(
                err_mm < 3.0 * sigma[i].as_f64().unwrap(),
                "{storage}: axis {i} off by {err_mm} mm"
            );
        }
    }
}

/// --solve gives solve's report at once; a given --time-offset is used as it is.
#[test]
fn a_bag_solves_at_once_and_takes_a_given_offset() {
    let dir = TempDir::new().unwrap();
    let bag = dir.path().join("rec.mcap");
    handeye().arg("simulate-bag").arg(&bag).assert().success();
    let run = handeye()
        .arg("bag")
        .arg(&bag)
        .args(["--base-frame", "base_link", "--gripper-frame", "tool0"])
        .args(["--image-topic", "/camera/image_raw", "--target", EXAMPLE_BOARD])
        .args(["--solve", "--format", "json", "--time-offset", "0.037"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(report["transform"]["name"], "gripper_T_sensor");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("Clock offset: +37.00 ms (given)"), "{stderr}");
    // The ROS 2 transform joins the frames the recording names: the gripper and the pictures' frame.
    let bag_ros2 = |solve: bool| {
        let mut c = handeye();
        c.arg("bag")
            .arg(&bag)
            .args(["--base-frame", "base_link", "--gripper-frame", "tool0"])
            .args(["--image-topic", "/camera/image_raw", "--target", EXAMPLE_BOARD])
            .args(["--format", "ros2", "--time-offset", "0.037"]);
        if solve {
            c.arg("--solve");
        } else {
            c.arg("--out-dir").arg(dir.path().join("out"));
        }
        c
    };
    bag_ros2(true).assert().success().stdout(predicate::str::contains(
        "--frame-id tool0 --child-frame-id camera_optical_frame",
    ));
    bag_ros2(false)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--format ros2 prints X: it needs --solve"));
}

/// Every way a recording or its request is wrong is named, with the exit status of its class.
#[test]
fn bag_mistakes_are_named() {
    let dir = TempDir::new().unwrap();
    let bag = dir.path().join("rec.mcap");
    handeye().arg("simulate-bag").arg(&bag).assert().success();
    let out = dir.path().join("out");
    let bag_args = |extra: &[&str]| {
        let mut c = handeye();
        c.arg("bag").arg(&bag).arg("--out-dir").arg(&out).args(extra);
        c
    };
    // Each request, its exit status and what the message names (the args split on spaces).
    let board = format!("--image-topic /camera/image_raw --target {EXAMPLE_BOARD}");
    let cases: [(String, i32, &[&str]); 6] = [
        // A frame the tree does not have: the tree is listed.
        (
            format!("--base-frame base_link --gripper-frame camera_link {board}"),
            1,
            &["no transform names the frame 'camera_link'", "tool0 (static)"],
        ),
        // Pictures without a target; no sensor at all; no base frame.
        (
            "--base-frame base_link --gripper-frame tool0 --image-topic /camera/image_raw".into(),
            2,
            &["--target is needed"],
        ),
        (
            "--base-frame base_link --gripper-frame tool0".into(),
            2,
            &["--image-topic is needed"],
        ),
        (format!("--gripper-frame tool0 {board}"), 2, &["--base-frame is needed"]),
        (
            format!("--base-frame base_link --gripper-frame tool0 --image-topic /nothing --target {EXAMPLE_BOARD}"),
            1,
            &["no camera_info for /nothing"],
        ),
        (
            format!("--base-frame base_link --gripper-frame tool0 {board} --time-offset 99"),
            2,
            &["--time-offset", "-60 to 60 seconds"],
        ),
    ];
    for (args, code, names) in &cases {
        let args: Vec<&str> = args.split(' ').collect();
        let run = bag_args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(*code), "{args:?}: {stderr}");
        for n in *names {
            assert!(stderr.contains(n), "{args:?}: {stderr}");
        }
    }
    // Not a bag; not there.
    let text = dir.path().join("notes.bag");
    std::fs::write(&text, "hello").unwrap();
    handeye()
        .arg("bag")
        .arg(&text)
        .arg("--list")
        .assert()
        .code(1)
        .stderr(predicate::str::contains("not a bag"));
    handeye()
        .arg("bag")
        .arg(dir.path().join("missing.mcap"))
        .arg("--list")
        .assert()
        .code(1)
        .stderr(predicate::str::contains("cannot read"));
    // Cut short: read up to the damage, which is named, and what came before is used.
    let bytes = std::fs::read(&bag).unwrap();
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let run = handeye()
        .arg("bag")
        .arg(&cut)
        .args([
            "--base-frame",
            "base_link",
            "--gripper-frame",
            "tool0",
            "--image-topic",
            "/camera/image_raw",
        ])
        .args(["--target", EXAMPLE_BOARD, "--time-offset", "0.037", "--out-dir"])
        .arg(dir.path().join("cut-out"))
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("the recording is damaged; read up to it") && stderr.contains("cut.mcap:byte "),
        "{stderr}"
    );
    // Nothing is written through a link, and an earlier run's stations are not replaced unasked.
    let good = format!("--base-frame base_link --gripper-frame tool0 {board} --time-offset 0.037");
    let good: Vec<&str> = good.split(' ').collect();
    bag_args(&good).assert().success();
    bag_args(&good)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("already exists"));
    // A picture of that run, left where the next one writes: named, with how to replace it.
    std::fs::remove_file(out.join("stations.csv")).unwrap();
    bag_args(&good)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("camera.yaml: already exists").and(predicate::str::contains("--force")));
    std::fs::remove_file(out.join("camera.yaml")).unwrap();
    let run = bag_args(&good).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(".png: already exists") && stderr.contains("--force"),
        "{stderr}"
    );
    bag_args(&good).arg("--force").assert().success();
    #[cfg(unix)]
    {
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&out, &link).unwrap();
        handeye()
            .arg("bag")
            .arg(&bag)
            .args(&good)
            .arg("--out-dir")
            .arg(&link)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("is a symbolic link"));
    }
}

/// The shipped streams (written by numpy and scipy, tests/data/streams/SOURCE.md): the offset
/// within 2 ms of the −42 ms truth, one station a stop, and X within 3σ of the truth.
#[test]
fn the_shipped_streams_give_their_offset_and_x() {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/streams");
    let run = handeye()
        .arg("bag")
        .arg("--robot-stream")
        .arg(data.join("robot.csv"))
        .arg("--sensor-stream")
        .arg(data.join("sensor.csv"))
        .args(["--solve", "--format", "json"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stderr = String::from_utf8_lossy(&run.stderr);
    let offset: f64 = stderr
        .split("Clock offset: ")
        .nth(1)
        .and_then(|r| r.split(" ms").next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("{stderr}"));
    assert!((offset + 42.0).abs() < 2.0, "{offset} ms");
    assert!(stderr.contains("kept 6,"), "{stderr}");
    let report: Value = serde_json::from_slice(&run.stdout).unwrap();
    let t = &report["transform"]["translation"];
    let sigma = &report["uncertainty"]["translation_mm_1sigma"];
    for (k, truth) in [0.03, -0.06, 0.08].iter().enumerate() {
        let error_mm = (t[k].as_f64().unwrap() - truth).abs() * 1e3;
        assert!(error_mm < 3.0 * sigma[k].as_f64().unwrap(), "axis {k}: {error_mm} mm");
    }
}

/// Two timestamped streams at their own rates and clocks: the stops and the offset from them.
#[test]
fn timestamped_streams_are_paired_with_their_clock_offset() {
    let dir = TempDir::new().unwrap();
    // A robot that turns about z and moves along x for 1 s, then stands for 1 s, five times, logged
    // at 125 Hz; a tracker at 30 Hz whose clock runs 40 ms behind, seeing a fixed target.
    let robot_at = |t: f64| {
        let k = (t / 2.0).floor().clamp(0.0, 4.0);
        let f = (t - 2.0 * k).clamp(0.0, 1.0);
        let s = f * f * (3.0 - 2.0 * f);
        let a = 0.4 * (k + s) + 0.3 * (k + s).sin();
        let r = nalgebra::Rotation3::from_euler_angles(0.2 * (k + s).cos(), 0.1 * (k + s), a);
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(0.1 * (k + s), 0.05 * (k + s).sin(), 0.5),
            r.into(),
        )
    };
    let x = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.02, 0.03, 0.1),
        nalgebra::Vector3::new(0.1, -0.2, 0.3),
    );
    let target = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(0.7, 0.0, 0.0),
        nalgebra::Vector3::new(0.0, 0.1, 0.0),
    );
    let row = |time: f64, p: &nalgebra::Isometry3<f64>| {
        let q = p.rotation;
        let t = p.translation.vector;
        format!("{time:.6},{},{},{},{},{},{},{}\n", t.x, t.y, t.z, q.w, q.i, q.j, q.k)
    };
    let mut robot = "time,robot_tx,robot_ty,robot_tz,robot_qw,robot_qx,robot_qy,robot_qz\n".to_string();
    for i in 0..=1250 {
        let t = i as f64 / 125.0;
        robot += &row(100.0 + t, &robot_at(t));
    }
    let mut sensor = "time,sensor_tx,sensor_ty,sensor_tz,sensor_qw,sensor_qx,sensor_qy,sensor_qz\n".to_string();
    for i in 0..290 {
        let stamp = i as f64 / 30.0;
        let truth = stamp + 0.04;
        sensor += &row(100.0 + stamp, &((robot_at(truth) * x).inverse() * target));
    }
    let (r, s) = (dir.path().join("robot.csv"), dir.path().join("sensor.csv"));
    std::fs::write(&r, robot).unwrap();
    std::fs::write(&s, &sensor).unwrap();
    let out = handeye()
        .arg("bag")
        .arg("--robot-stream")
        .arg(&r)
        .arg("--sensor-stream")
        .arg(&s)
        .arg("--out-dir")
        .arg(dir.path().join("out"))
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((got["offset_s"].as_f64().unwrap() - 0.04).abs() < 1e-3, "{got}");
    assert_eq!(got["offset_refined_with_x"], true);
    // Five stops (the last one runs to the end of the log).
    assert_eq!(got["kept"], 5, "{got}");
    let solved = handeye()
        .arg("solve")
        .arg(dir.path().join("out/stations.csv"))
        .args(["--format", "json", "--method", "shiu-ahmad"])
        .output()
        .unwrap();
    assert!(solved.status.success(), "{}", String::from_utf8_lossy(&solved.stderr));
    let solved: Value = serde_json::from_slice(&solved.stdout).unwrap();
    let t = &solved["transform"]["translation"];
    for (i, want) in [0.02, 0.03, 0.1].iter().enumerate() {
        assert!((t[i].as_f64().unwrap() - want).abs() < 1e-6, "{t}");
    }
    // A stream whose stamps go backwards is named at its line.
    let backwards = sensor.replacen("\n100.033333,", "\n99.000000,", 1);
    std::fs::write(&s, backwards).unwrap();
    handeye()
        .arg("bag")
        .arg("--robot-stream")
        .arg(&r)
        .arg("--sensor-stream")
        .arg(&s)
        .arg("--solve")
        .assert()
        .code(1)
        .stderr(predicate::str::contains("sensor.csv:3:").and(predicate::str::contains("stamps go backwards")));
}
