//! ChArUco boards against OpenCV: pictures OpenCV drew of its own board (tests/data/charuco-opencv,
//! SOURCE.md), whose corners and poses are known, and this crate's renders of the same board.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::Transform;
use handeye_vision::*;
use nalgebra::{Rotation3, Vector2, Vector3};
use rand::SeedableRng;
use std::collections::HashMap;
use std::path::PathBuf;

const BOARD: &str = "charuco:7x5:0.04:0.03:DICT_4X4_50";

fn data() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/charuco-opencv")
}

fn csv(name: &str) -> Vec<Vec<String>> {
    std::fs::read_to_string(data().join(name))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// OpenCV's corner ids and positions are found: at least 20 of the 24 corners of each picture, each
/// with OpenCV's id (a wrong id would put it a square or more away), 0.1 px RMS from the truth, and
/// the board's pose by PnP within 0.5 mm and 0.05° of the pose OpenCV drew it at.
#[test]
fn opencvs_own_charuco_pictures() {
    let target: Target = BOARD.parse().unwrap();
    let camera = Camera::pinhole(640, 480, 600.0, 600.0, 320.0, 240.0);
    let mut truth: HashMap<String, HashMap<usize, Vector2<f64>>> = HashMap::new();
    for row in csv("truth.csv") {
        truth.entry(row[0].clone()).or_default().insert(
            row[1].parse().unwrap(),
            Vector2::new(row[2].parse().unwrap(), row[3].parse().unwrap()),
        );
    }
    for row in csv("poses.csv") {
        let name = &row[0];
        let v: Vec<f64> = row[1..].iter().map(|x| x.parse().unwrap()).collect();
        let pose = Transform::new(
            *Rotation3::from_scaled_axis(Vector3::new(v[0], v[1], v[2])).matrix(),
            Vector3::new(v[3], v[4], v[5]),
        );
        let picture = Picture::open(&data().join(name)).unwrap();
        let d = detect(&picture, &target).unwrap_or_else(|e| panic!("{name}: {e}"));
        let t = &truth[name];
        assert!(d.ids.len() >= 20, "{name}: {} corners", d.ids.len());
        let mut sum = 0.0;
        for (id, p) in d.ids.iter().zip(&d.pixels) {
            let off = (p - t[id]).norm();
            assert!(off < 0.5, "{name}: corner {id} is {off} px from OpenCV's");
            sum += off * off;
        }
        let rms = (sum / d.ids.len() as f64).sqrt();
        eprintln!(
            "{name}: {} of {} corners, {rms:.3} px RMS from OpenCV's truth",
            d.ids.len(),
            t.len()
        );
        assert!(rms < 0.1, "{name}: {rms} px RMS");
        let object: Vec<Vector3<f64>> = d.ids.iter().map(|&k| target.object_point(k)).collect();
        let (found, _) = solve_pnp(&camera, &object, &d.pixels).unwrap();
        assert!(
            found.translation_distance(&pose) < 0.5e-3,
            "{name}: {} m",
            found.translation_distance(&pose)
        );
        assert!(found.rotation_distance(&pose).to_degrees() < 0.05, "{name}");
    }
}

/// This crate's renders of the same board are found with every corner where it projects: the
/// renderer draws OpenCV's layout and codes (else the markers would not decode, or decode as other
/// ids and put the corners elsewhere).
#[test]
fn rendered_charuco_boards_are_found_at_their_corners() {
    let target: Target = BOARD.parse().unwrap();
    let camera = Camera {
        distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
        ..Camera::pinhole(640, 480, 600.0, 600.0, 320.0, 240.0)
    };
    let grid = RayGrid::new(&camera);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let centre = target.centre();
    for turn in [
        Vector3::new(0.2, -0.3, 0.1),
        Vector3::new(-0.4, 0.1, 2.5),
        Vector3::new(0.3, 0.3, -1.2),
    ] {
        let r = *Rotation3::from_scaled_axis(turn).matrix();
        let pose = Transform::new(r, Vector3::new(0.0, 0.0, 0.55) - r * centre);
        assert!(board_in_view(&camera, &target, &pose, 10.0));
        let picture = render(&grid, &target, &pose, &Rendering::default(), &mut rng);
        let d = detect(&picture, &target).unwrap();
        assert_eq!(d.ids.len(), 24, "{turn:?}");
        let sum: f64 = d
            .ids
            .iter()
            .zip(&d.pixels)
            .map(|(&k, p)| {
                let o = target.object_point(k);
                (camera.project(&(pose.rotation * o + pose.translation)).unwrap() - p).norm_squared()
            })
            .sum();
        let rms = (sum / 24.0).sqrt();
        assert!(rms < 0.1, "{turn:?}: {rms} px RMS");
    }
}

/// A plain chessboard is no ChArUco board: not one of the 26 pictures of the OpenCV stereo sample is
/// taken for one (left to the detector's own gates, `left01`, `left11` and `right06` were).
#[test]
fn chessboard_pictures_are_not_charuco_boards() {
    let target: Target = BOARD.parse().unwrap();
    let rig = data().join("../opencv-stereo-chessboard");
    for side in ["left", "right"] {
        for k in [1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14] {
            let name = format!("{side}{k:02}.jpg");
            let picture = Picture::open(&rig.join(&name)).unwrap();
            assert!(detect(&picture, &target).is_err(), "{name} taken for a ChArUco board");
        }
    }
}
