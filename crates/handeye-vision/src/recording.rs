//! Simulated recordings, written as bags: a robot that stops at each station and moves smoothly
//! between them, its tf at one rate, a camera at another with its clock offset, and the pictures
//! rendered at the true moment each frame was taken. The tests and benchmarks read them back.

use crate::camera::Camera;
use crate::render::{RayGrid, Rendering, render};
use crate::target::Target;
use handeye::geometry::exp_rotation;
use handeye::timeline::{NS, interpolate};
use handeye::{Setup, Transform};
use handeye_io::bag::{BagError, BagFormat, BagWriter, CameraInfoMsg, ImageMsg, Pixels, TransformMsg, messages};
use nalgebra::Vector3;
use rand::SeedableRng;

/// What to simulate.
#[derive(Debug, Clone)]
pub struct RecordingSpec {
    /// Where the sensor is.
    pub setup: Setup,
    /// The robot's poses at its stops, `base_T_gripper`.
    pub stops: Vec<Transform>,
    /// X.
    pub x: Transform,
    /// `base_T_target` (eye-in-hand) or `gripper_T_target` (eye-to-hand).
    pub target_pose: Transform,
    /// The camera.
    pub camera: Camera,
    /// The board.
    pub target: Target,
    /// How long each stop lasts, seconds.
    pub stop_s: f64,
    /// How long each move between stops takes, seconds.
    pub move_s: f64,
    /// tf's rate, Hz.
    pub tf_hz: f64,
    /// The camera's rate, Hz.
    pub camera_hz: f64,
    /// The camera clock's offset: robot time = camera stamp + offset, seconds.
    pub camera_offset_s: f64,
    /// The robot clock's first stamp, ns.
    pub start_ns: i64,
    /// How the pictures are rendered.
    pub rendering: Rendering,
    /// The noise's seed.
    pub seed: u64,
}

/// The frames and topics a simulated recording uses.
pub const SIM_BASE: &str = "base_link";
/// The dynamic edge's child: the flange.
pub const SIM_FLANGE: &str = "flange";
/// The gripper frame (a static offset from the flange).
pub const SIM_GRIPPER: &str = "tool0";
/// The image topic.
pub const SIM_IMAGES: &str = "/camera/image_raw";
/// The camera_info topic.
pub const SIM_CAMERA_INFO: &str = "/camera/camera_info";

/// What the simulation knows that a reader must find.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingTruth {
    /// Each stop's span in the robot's clock, ns.
    pub stops_ns: Vec<(i64, i64)>,
    /// How many pictures were written.
    pub frames: usize,
}

/// The flange's static offset to the gripper frame.
fn flange_t_gripper() -> Transform {
    Transform::new(nalgebra::Matrix3::identity(), nalgebra::Vector3::new(0.0, 0.0, 0.05))
}

/// `base_T_gripper` at robot time `t` (ns after the start): still at each stop, a smooth step
/// between them.
fn robot_at(spec: &RecordingSpec, t: i64) -> Transform {
    let cycle = spec.stop_s + spec.move_s;
    let s = (t as f64 / NS).max(0.0);
    let k = ((s / cycle).floor() as usize).min(spec.stops.len() - 1);
    let into = s - k as f64 * cycle;
    if k + 1 >= spec.stops.len() || into <= spec.stop_s {
        return spec.stops[k];
    }
    let f = ((into - spec.stop_s) / spec.move_s).clamp(0.0, 1.0);
    interpolate(&spec.stops[k], &spec.stops[k + 1], f * f * (3.0 - 2.0 * f))
}

fn transform_msg(stamp_ns: i64, parent: &str, child: &str, pose: &Transform) -> TransformMsg {
    let [w, x, y, z] = pose.quaternion_wxyz();
    TransformMsg {
        stamp_ns,
        parent: parent.into(),
        child: child.into(),
        translation: pose.translation.into(),
        rotation_xyzw: [x, y, z, w],
    }
}

/// A small eye-in-hand recording (the tests' and the README's): six stops where a 320 × 240
/// camera sees an 8 × 5 chessboard's middle from 0.40–0.50 m, tilted in turn; 0.6 s stops, 0.8 s moves, tf
/// at 250 Hz, the camera at 15 Hz, its clock `camera_offset_s` behind the robot's.
pub fn example(camera_offset_s: f64) -> RecordingSpec {
    let target = Target::Chessboard {
        cols: 8,
        rows: 5,
        square: 0.03,
    };
    let centre = Vector3::new(3.5 * 0.03, 2.0 * 0.03, 0.0);
    let x = Transform::new(
        exp_rotation(&Vector3::new(0.05, -0.1, 1.2)),
        Vector3::new(0.03, -0.06, 0.08),
    );
    let base_t_target = Transform::new(exp_rotation(&Vector3::new(0.0, 0.0, 0.3)), Vector3::new(0.6, 0.1, 0.0));
    let tilts = [
        (0.0, 0.0, 0.0),
        (0.35, 0.0, 0.4),
        (-0.3, 0.2, -0.5),
        (0.1, -0.35, 1.0),
        (0.25, 0.3, -1.2),
        (-0.2, -0.25, 0.7),
    ];
    let stops = tilts
        .iter()
        .zip([0.45, 0.40, 0.50, 0.42, 0.48, 0.44])
        .map(|(&(a, b, c), d)| {
            let r = exp_rotation(&Vector3::new(a, b, 0.0)) * exp_rotation(&Vector3::new(0.0, 0.0, c));
            let sensor = Transform::new(r, -(r * centre) + Vector3::new(0.01, -0.01, d));
            Setup::EyeInHand.robot_pose_seeing(&sensor, &x, &base_t_target)
        })
        .collect();
    RecordingSpec {
        setup: Setup::EyeInHand,
        stops,
        x,
        target_pose: base_t_target,
        camera: Camera::pinhole(320, 240, 300.0, 300.0, 160.0, 120.0),
        target,
        stop_s: 0.6,
        move_s: 0.8,
        tf_hz: 250.0,
        camera_hz: 15.0,
        camera_offset_s,
        start_ns: 1_700_000_000_000_000_000,
        rendering: Rendering {
            blur_px: 0.5,
            noise_grey: 1.0,
        },
        seed: 7,
    }
}

/// Writes the recording to `path` in `format`.
pub fn write_recording(
    path: &std::path::Path,
    format: BagFormat,
    spec: &RecordingSpec,
) -> Result<RecordingTruth, BagError> {
    let mut w = BagWriter::create(path, format)?;
    let enc = w.encoding();
    w.topic("/tf_static", messages::TF_MESSAGE)?;
    w.topic("/tf", messages::TF_MESSAGE)?;
    w.topic(SIM_CAMERA_INFO, messages::CAMERA_INFO)?;
    w.topic(SIM_IMAGES, messages::IMAGE)?;
    let cycle = spec.stop_s + spec.move_s;
    let duration_ns = ((cycle * (spec.stops.len() - 1) as f64 + spec.stop_s) * NS) as i64;
    let start = spec.start_ns;
    let gripper_t_flange = flange_t_gripper().inverse();
    w.write(
        "/tf_static",
        start,
        &messages::encode_tf(
            &[transform_msg(start, SIM_FLANGE, SIM_GRIPPER, &flange_t_gripper())],
            enc,
        ),
    )?;
    let c = &spec.camera;
    w.write(
        SIM_CAMERA_INFO,
        start,
        &messages::encode_camera_info(
            &CameraInfoMsg {
                stamp_ns: start,
                frame: "camera_optical_frame".into(),
                width: c.width,
                height: c.height,
                distortion_model: "plumb_bob".into(),
                d: c.distortion.to_vec(),
                k: c.matrix(),
            },
            enc,
        ),
    )?;
    let grid = RayGrid::new(&spec.camera);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
    let tf_step = (NS / spec.tf_hz) as i64;
    let cam_step = (NS / spec.camera_hz) as i64;
    let offset = (spec.camera_offset_s * NS) as i64;
    let (mut next_tf, mut k) = (0i64, 0i64);
    let mut frames = 0;
    loop {
        // The camera's k-th frame is stamped k·step in its clock: taken at robot time stamp + offset.
        let cam_robot_time = k * cam_step + offset;
        let frame_due = cam_robot_time >= 0 && cam_robot_time <= duration_ns;
        if next_tf > duration_ns && (cam_robot_time > duration_ns) {
            break;
        }
        if next_tf <= cam_robot_time || cam_robot_time > duration_ns {
            let pose = robot_at(spec, next_tf) * gripper_t_flange;
            let m = transform_msg(start + next_tf, SIM_BASE, SIM_FLANGE, &pose);
            w.write("/tf", start + next_tf, &messages::encode_tf(&[m], enc))?;
            next_tf += tf_step;
            continue;
        }
        if frame_due {
            let robot = robot_at(spec, cam_robot_time);
            let sensor = spec.setup.sensor_pose(&robot, &spec.x, &spec.target_pose);
            let picture = render(&grid, &spec.target, &sensor, &spec.rendering, &mut rng);
            let (width, height) = (picture.width(), picture.height());
            let data: Vec<u8> = (0..height as i64)
                .flat_map(|y| (0..width as i64).map(move |x| (x, y)))
                .map(|(x, y)| picture.at(x, y))
                .collect();
            let stamp = start + k * cam_step;
            let image = ImageMsg {
                stamp_ns: stamp,
                frame: "camera_optical_frame".into(),
                pixels: Pixels::Raw {
                    width,
                    height,
                    encoding: "mono8".into(),
                    big_endian: false,
                    step: width,
                    data,
                },
            };
            // Logged when it arrived: 5 ms after it was taken, in the robot's (the recorder's) clock.
            w.write(
                SIM_IMAGES,
                start + cam_robot_time + 5_000_000,
                &messages::encode_image(&image, enc),
            )?;
            frames += 1;
        }
        k += 1;
    }
    w.finish()?;
    let stops_ns = (0..spec.stops.len())
        .map(|i| {
            let a = (i as f64 * cycle * NS) as i64;
            (start + a, start + a + (spec.stop_s * NS) as i64)
        })
        .collect();
    Ok(RecordingTruth { stops_ns, frames })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bag::{BagRequest, BagSensor, OffsetSource, stations_from_bag};
    use handeye::timeline::Verdict;

    #[test]
    fn a_simulated_bag_gives_every_stop_once_and_the_clock_offset() {
        let dir = tempfile::tempdir().unwrap();
        let spec = example(0.037);
        let path = dir.path().join("rec.mcap");
        let truth = write_recording(&path, BagFormat::Mcap, &spec).unwrap();
        let bag = handeye_io::bag::Bag::open(&path).unwrap();
        let request = BagRequest::new(
            SIM_BASE,
            SIM_GRIPPER,
            BagSensor::Pictures {
                image_topic: SIM_IMAGES.into(),
                camera_info_topic: None,
                camera: None,
                target: spec.target.clone(),
            },
        );
        let mut handed = 0;
        let got = stations_from_bag(&bag, &request, &mut |_, _| {
            handed += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!(got.frames.len(), truth.frames);
        let OffsetSource::Estimated {
            refined: Some(refined), ..
        } = got.offset
        else {
            panic!("{:?}", got.offset);
        };
        assert!(
            (got.offset_s - 0.037).abs() < 2e-3,
            "{} ± {}",
            got.offset_s,
            refined.sigma_s
        );
        // One station a stop, each inside its stop, and no frame kept while the robot moved.
        assert_eq!(got.stations.len(), spec.stops.len());
        assert_eq!(handed, spec.stops.len());
        let offset = (0.037 * NS) as i64;
        for (s, (a, b)) in got.stations.iter().zip(&truth.stops_ns) {
            let t = s.stamp_ns + offset;
            assert!(t >= *a && t <= *b, "station at {} not in its stop", t as f64 / NS);
            assert!(s.sensor_T_target.is_some());
        }
        let moving = got
            .frames
            .iter()
            .filter(|f| matches!(f.verdict, Verdict::Moving(..)))
            .count();
        assert!(moving > got.frames.len() / 3, "{moving} of {} moving", got.frames.len());
        // The robot poses are the stops' own (exact: the robot stood still).
        for (s, stop) in got.stations.iter().zip(&spec.stops) {
            assert!(
                s.base_T_gripper.translation_distance(stop) < 1e-9 && s.base_T_gripper.rotation_distance(stop) < 1e-9
            );
            // PnP's own error at 320 × 240 (1.8 mm in depth on the frontal stop) bounds this.
            let seen = spec.setup.sensor_pose(stop, &spec.x, &spec.target_pose);
            let posed = s.sensor_T_target.unwrap();
            assert!(
                posed.translation_distance(&seen) < 5e-3 && posed.rotation_distance(&seen) < 0.5f64.to_radians(),
                "posed {posed:?}, seen {seen:?}"
            );
        }
    }
}
