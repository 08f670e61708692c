//! Detection time per picture (the rig's 640×480 JPEG decoded once, OpenCV's drawing of a ChArUco
//! board, and a rendered 2448×2048 picture) on one core, and the pixel-level fit of the rig (13 pictures, 702 corners).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a benchmark: a failed unwrap stops it, as it should

use criterion::{Criterion, criterion_group, criterion_main};
use handeye::{Setup, SolveOptions, Transform};
use handeye_io::{Layout, read_image_stations};
use handeye_vision::*;
use nalgebra::Vector3;
use std::hint::black_box;
use std::path::PathBuf;

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/opencv-stereo-chessboard")
}

fn detection(c: &mut Criterion) {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let small = Picture::open(&data().join("left01.jpg")).unwrap();
    let big_camera = Camera {
        distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
        ..Camera::pinhole(2448, 2048, 2300.0, 2300.0, 1224.0, 1024.0)
    };
    let pose = Transform::new(
        *nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -0.2, 0.1)).matrix(),
        Vector3::new(-0.1, -0.06, 0.5),
    );
    let big = render(
        &RayGrid::new(&big_camera),
        &target,
        &pose,
        &Rendering::default(),
        &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1),
    );
    let huge_camera = Camera {
        distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
        ..Camera::pinhole(4096, 3000, 3800.0, 3800.0, 2048.0, 1500.0)
    };
    let huge = render(
        &RayGrid::new(&huge_camera),
        &target,
        &pose,
        &Rendering::default(),
        &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1),
    );
    let mut group = c.benchmark_group("detect");
    group.bench_function("640x480 (rig left01)", |b| {
        b.iter(|| detect(black_box(&small), &target))
    });
    group.bench_function("640x480 (rig left01), --subpix-window 11", |b| {
        b.iter(|| detect_with(black_box(&small), &target, CornerRefinement::Subpix { half: 11 }))
    });
    let charuco: Target = "charuco:7x5:0.04:0.03:DICT_4X4_50".parse().unwrap();
    let drawn = Picture::open(&data().join("../charuco-opencv/picture1.png")).unwrap();
    group.bench_function("640x480 ChArUco (OpenCV's picture1)", |b| {
        b.iter(|| detect(black_box(&drawn), &charuco))
    });
    group.sample_size(10);
    group.bench_function("2448x2048 (rendered)", |b| b.iter(|| detect(black_box(&big), &target)));
    group.bench_function("4096x3000 (rendered)", |b| b.iter(|| detect(black_box(&huge), &target)));
    group.finish();
}

fn rig_solve(c: &mut Criterion) {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let file = read_image_stations(&data().join("stations.csv"), &Layout::CORE).unwrap();
    let stations: Vec<PictureStation> = file
        .robot
        .iter()
        .zip(&file.images)
        .map(|(r, n)| PictureStation {
            base_t_gripper: *r,
            path: data().join(n),
            name: n.clone(),
        })
        .collect();
    let camera = CameraChoice::Given(read_camera(&data().join("right_intrinsics.yml")).unwrap());
    let run = detect_run(&stations, &target, CornerRefinement::SaddlePoint, &camera).unwrap();
    let mut group = c.benchmark_group("rig");
    group.sample_size(20);
    group.bench_function("pixel-level ml from detections", |b| {
        b.iter(|| {
            calibrate_detected(
                Setup::EyeInHand,
                &stations,
                &target,
                run.clone(),
                &SolveOptions::default(),
                &PixelFitOptions::default(),
            )
        })
    });
    group.bench_function("intrinsics of 13 pictures from detections", |b| {
        let views: Vec<View> = run
            .detected()
            .iter()
            .map(|(_, d, _)| View {
                object: d.ids.iter().map(|&k| target.object_point(k)).collect(),
                pixels: d.pixels.clone(),
            })
            .collect();
        b.iter(|| calibrate_camera(black_box(&views), 640, 480, CalibrationFlags::default()))
    });
    group.finish();
}

/// Issue 22: a 20-station plan of a UR5e with its camera on the wrist (the board on the table under
/// its ready pose, the command's defaults), and a 10-station one of a Panda holding the board before
/// a camera 1.2 m away: 2000 candidate views drawn, reached, scored and chosen, on one core.
fn planning(c: &mut Criterion) {
    use handeye::kinematics::{InverseKinematics, RobotModel};
    use handeye::plan::Enough;
    use std::f64::consts::PI;
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let flip = *nalgebra::Rotation3::from_scaled_axis(Vector3::x() * PI).matrix();
    let settings = |n| PlanSettings {
        enough: Enough::Count(n),
        limits: ViewLimits {
            margin_px: 8.0,
            max_tilt: 45f64.to_radians(),
            min_square_px: 12.0,
        },
        pixel_sigma: 0.1,
        robot_rot: 0.05f64.to_radians(),
        robot_trans: 0.0002,
        attempts: 2000,
        seed: 1,
        curve_to: 2 * n,
        at: None,
    };
    let ur = RobotModel::Ur5e.table().chain();
    let home = vec![0.0, -PI / 2.0, PI / 2.0, -PI / 2.0, -PI / 2.0, 0.0];
    let flange = ur.base_t_tip(&home).unwrap().translation;
    let ur_cell = Cell {
        setup: Setup::EyeInHand,
        ik: InverseKinematics::new(&ur),
        home,
        x: Transform::new(nalgebra::Matrix3::identity(), Vector3::new(0.0, 0.06, 0.06)),
        target_pose: Transform::new(flip, Vector3::new(flange.x, flange.y, 0.0) - flip * target.centre()),
        camera: simulation_camera(),
        target: target.clone(),
        floor_z: Some(0.0),
        keep_out: None,
    };
    let panda = RobotModel::Panda.table().chain();
    let home = vec![0.0, -PI / 4.0, 0.0, -3.0 * PI / 4.0, 0.0, PI / 2.0, PI / 4.0];
    let p = panda.base_t_tip(&home).unwrap().translation;
    let camera_at = p + Vector3::new(p.x, p.y, 0.0).normalize() * 1.2 + Vector3::z() * 0.3;
    let look = (p - camera_at).normalize();
    let side = look.cross(&Vector3::z()).normalize();
    let panda_cell = Cell {
        setup: Setup::EyeToHand,
        ik: InverseKinematics::new(&panda),
        home,
        x: Transform::new(
            nalgebra::Matrix3::from_columns(&[side, look.cross(&side), look]),
            camera_at,
        ),
        target_pose: Transform::new(flip, Vector3::new(0.0, 0.0, 0.01) - flip * target.centre()),
        camera: simulation_camera(),
        target,
        floor_z: Some(0.0),
        keep_out: None,
    };
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    group.bench_function("ur5e_eye_in_hand_20", |b| {
        b.iter(|| plan(black_box(&ur_cell), &settings(20), &[]).unwrap())
    });
    group.bench_function("panda_eye_to_hand_10", |b| {
        b.iter(|| plan(black_box(&panda_cell), &settings(10), &[]).unwrap())
    });
    group.finish();
}

criterion_group!(benches, detection, rig_solve, planning);
criterion_main!(benches);
