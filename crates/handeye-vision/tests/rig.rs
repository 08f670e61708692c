//! The OpenCV stereo sample as a hand-eye problem (tests/data/opencv-stereo-chessboard, SOURCE.md):
//! the left camera is the robot, the right camera the sensor, X = left_T_right, which
//! `cv2.stereoCalibrate` measured.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::{Setup, SolveOptions, Transform};
use handeye_io::{Layout, read_image_stations};
use handeye_vision::*;
use nalgebra::{Rotation3, Vector3};
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/opencv-stereo-chessboard")
}

fn stations() -> Vec<PictureStation> {
    let file = read_image_stations(&data().join("stations.csv"), &Layout::CORE).unwrap();
    file.robot
        .iter()
        .zip(&file.images)
        .map(|(r, name)| PictureStation {
            base_t_gripper: *r,
            path: data().join(name),
            name: name.clone(),
        })
        .collect()
}

/// stereoCalibrate's right_T_left (SOURCE.md), inverted.
fn left_t_right() -> Transform {
    let r = Rotation3::from_scaled_axis(Vector3::new(0.0155, 0.2023, -0.2366).map(f64::to_radians));
    let right_t_left = Transform::new(*r.matrix(), Vector3::new(-83.606, 1.043, 1.324) * 1e-3);
    right_t_left.inverse()
}

#[test]
fn the_rig_as_hand_eye() {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let camera = read_camera(&data().join("right_intrinsics.yml")).unwrap();
    let pc = calibrate_pictures(
        Setup::EyeInHand,
        &stations(),
        &target,
        CornerRefinement::SaddlePoint,
        &CameraChoice::Given(camera),
        &SolveOptions::default(),
        &PixelFitOptions::default(),
    )
    .unwrap();
    let x = pc.calibration.transform;
    let truth = left_t_right();
    let dt = x.translation_distance(&truth) * 1e3;
    let dr = x.rotation_distance(&truth).to_degrees();
    let f = pc.pixel.as_ref().unwrap();
    eprintln!(
        "rig: X t = {:?} mm, {dt:.3} mm / {dr:.4}° from stereoCalibrate; rms {:.3} px, σ {:.3} px, robot {:?}, outliers {:?}",
        x.translation * 1e3,
        f.rms,
        f.pixel_noise,
        f.robot_noise,
        f.outliers
    );
    assert_eq!(pc.run.used().len(), 13);
    assert!(dt < 1.0 && dr < 0.2, "{dt:.3} mm / {dr:.4}°");
}

/// On OpenCV's own corners of the 13 left pictures (`left_corners_opencv.csv`, written by
/// `make_stations.py`), the intrinsic calibration lands where `cv2.calibrateCamera` does on them
/// (SOURCE.md: fx 536.073, fy 536.016, cx 342.370, cy 235.537, RMS 0.409 px): the solver is OpenCV's
/// model and fit, whatever the corners.
#[test]
fn intrinsics_on_opencvs_corners_match_calibrate_camera() {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let views: Vec<View> = opencv_corners()
        .into_iter()
        .map(|(_, pixels)| View {
            object: (0..pixels.len()).map(|k| target.object_point(k)).collect(),
            pixels,
        })
        .collect();
    assert_eq!(views.len(), 13);
    let c = calibrate_camera(&views, 640, 480, CalibrationFlags::default()).unwrap();
    let cam = c.camera;
    for (got, want, what) in [
        (cam.fx, 536.073, "fx"),
        (cam.fy, 536.016, "fy"),
        (cam.cx, 342.370, "cx"),
        (cam.cy, 235.537, "cy"),
    ] {
        assert!((got - want).abs() < 0.01, "{what}: {got} against OpenCV's {want}");
    }
    for (got, want) in cam
        .distortion
        .iter()
        .zip([-0.26509, -0.04674, 0.00183, -0.00031, 0.25232])
    {
        assert!((got - want).abs() < 1e-4, "distortion {:?}", cam.distortion);
    }
    assert!((c.rms - 0.409).abs() < 0.001, "RMS {}", c.rms);
}

/// OpenCV's corners of the 13 left pictures (`left_corners_opencv.csv`), by picture, in OpenCV's
/// labelling (which is ours).
fn opencv_corners() -> Vec<(String, Vec<nalgebra::Vector2<f64>>)> {
    let text = std::fs::read_to_string(data().join("left_corners_opencv.csv")).unwrap();
    let mut out: Vec<(String, Vec<nalgebra::Vector2<f64>>)> = vec![];
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if out.last().is_none_or(|(name, _)| name != f[0]) {
            out.push((f[0].to_string(), vec![]));
        }
        let corner: usize = f[1].parse().unwrap();
        let pixels = &mut out.last_mut().unwrap().1;
        assert_eq!(corner, pixels.len());
        pixels.push(nalgebra::Vector2::new(f[2].parse().unwrap(), f[3].parse().unwrap()));
    }
    out
}

/// `CornerRefinement::Subpix { half: 11 }` is OpenCV's `cornerSubPix` with SOURCE.md's 11 × 11
/// window: from our seeds it lands on the corners OpenCV wrote from its own seeds (a different
/// detector), every corner of the 13 left pictures. The saddle-point corners are not those (up to
/// several pixels apart on the steep views), so the test also says the window does something.
#[test]
fn subpix_window_reproduces_opencvs_corners() {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let (mut worst, mut sq, mut n) = (0.0f64, 0.0, 0);
    let mut saddle_worst = 0.0f64;
    for (name, want) in opencv_corners() {
        let picture = Picture::open(&data().join(&name)).unwrap();
        let got = detect_with(&picture, &target, CornerRefinement::Subpix { half: 11 }).unwrap();
        let saddle = detect(&picture, &target).unwrap();
        assert_eq!(got.pixels.len(), want.len(), "{name}");
        for ((g, w), s) in got.pixels.iter().zip(&want).zip(&saddle.pixels) {
            let d = (g - w).norm();
            worst = worst.max(d);
            sq += d * d;
            n += 1;
            saddle_worst = saddle_worst.max((s - w).norm());
        }
    }
    let rms = (sq / n as f64).sqrt();
    assert_eq!(n, 702);
    assert!(
        rms < 0.005 && worst < 0.05,
        "RMS {rms:.4} px, worst {worst:.4} px from OpenCV's"
    );
    assert!(
        saddle_worst > 1.0,
        "the saddle-point corners are within {saddle_worst} px of OpenCV's"
    );
}

/// A picture enlarged by `k` (bilinear, pixel centres at integers at both sizes): what a
/// higher-resolution camera would see of the same scene, blurred as an upscale is.
fn enlarged(picture: &Picture, k: f64) -> Picture {
    let (w, h) = (
        (f64::from(picture.width()) * k) as u32,
        (f64::from(picture.height()) * k) as u32,
    );
    let mut pixels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        let sy = (f64::from(y) + 0.5) / k - 0.5;
        let (y0, fy) = (sy.floor(), sy - sy.floor());
        for x in 0..w {
            let sx = (f64::from(x) + 0.5) / k - 0.5;
            let (x0, fx) = (sx.floor(), sx - sx.floor());
            let g = |dx: i64, dy: i64| {
                let (xi, yi) = (
                    (x0 as i64 + dx).clamp(0, i64::from(picture.width()) - 1),
                    (y0 as i64 + dy).clamp(0, i64::from(picture.height()) - 1),
                );
                f64::from(picture.at(xi, yi))
            };
            let v = (1.0 - fy) * ((1.0 - fx) * g(0, 0) + fx * g(1, 0)) + fy * ((1.0 - fx) * g(0, 1) + fx * g(1, 1));
            pixels.push(v.round() as u8);
        }
    }
    Picture::from_gray(w, h, pixels).unwrap()
}

/// Issue 19: the rig's pictures enlarged 4× (2560 × 1920, a 5 MP camera) were found in 2 of 13,
/// after 87 s. Every board is now found, and X from them (the camera file scaled with them) is as
/// near stereoCalibrate's as at their own size; at 12 MP (6.4×: 4096 × 3072) every board is found,
/// each corner within a pixel or two (of the original's) of where the picture at its own size puts
/// it, the enlargement's blur spread over six pixels.
#[test]
fn large_pictures_find_every_board() {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let dir = tempfile::TempDir::new().unwrap();
    let k = 4.0;
    let enlarged_stations: Vec<PictureStation> = stations()
        .into_iter()
        .map(|s| {
            let path = dir.path().join(&s.name).with_extension("png");
            let picture = enlarged(&Picture::open(&s.path).unwrap(), k);
            std::fs::write(&path, picture.to_png().unwrap()).unwrap();
            PictureStation { path, ..s }
        })
        .collect();
    let c = read_camera(&data().join("right_intrinsics.yml")).unwrap();
    let camera = Camera {
        width: c.width * 4,
        height: c.height * 4,
        fx: c.fx * k,
        fy: c.fy * k,
        cx: (c.cx + 0.5) * k - 0.5,
        cy: (c.cy + 0.5) * k - 0.5,
        ..c
    };
    let pc = calibrate_pictures(
        Setup::EyeInHand,
        &enlarged_stations,
        &target,
        CornerRefinement::SaddlePoint,
        &CameraChoice::Given(camera),
        &SolveOptions::default(),
        &PixelFitOptions::default(),
    )
    .unwrap();
    assert_eq!(pc.run.used().len(), 13);
    let x = pc.calibration.transform;
    let truth = left_t_right();
    let (dt, dr) = (
        x.translation_distance(&truth) * 1e3,
        x.rotation_distance(&truth).to_degrees(),
    );
    assert!(dt < 1.0 && dr < 0.2, "×4: {dt:.3} mm / {dr:.4}° from stereoCalibrate");

    let k = 6.4;
    for (name, _) in opencv_corners().into_iter().step_by(4) {
        let picture = Picture::open(&data().join(&name)).unwrap();
        let at_size = detect(&picture, &target).unwrap();
        let found = detect(&enlarged(&picture, k), &target).unwrap_or_else(|e| panic!("{name} ×{k}: {e}"));
        assert_eq!(found.ids, at_size.ids, "{name} ×{k}");
        let worst = found
            .pixels
            .iter()
            .zip(&at_size.pixels)
            .map(|(p, q)| ((p.add_scalar(0.5)) / k - q.add_scalar(0.5)).norm())
            .fold(0.0, f64::max);
        assert!(
            worst < 2.0,
            "{name} ×{k}: a corner {worst:.3} original pixels from the original's"
        );
    }
}
