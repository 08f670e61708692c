//! Stations from recordings as they are: a bag's tf tree and pictures (or a tracker's frames), or
//! two timestamped streams, paired in time with the clocks aligned.
//!
//! The flow, for a bag: one pass reads the tf tree, the camera's `camera_info` and the pictures'
//! stamps (not their pixels); the robot's track is `base_T_gripper` looked up through the tree at
//! every stamp its dynamic edges have. Unless an offset is given, a second pass poses the pictures
//! taken around the moments the robot starts and stops turning, and the offset between the clocks
//! is the one that makes the camera's angular speed match the wrist's ([`offset_from_speeds`]). The
//! pictures taken while the robot stood still are chosen, one a stop ([`stops`]); a last pass
//! decodes only those, poses them and hands them on. X solved from them refines the offset against
//! the moving pictures' poses ([`offset_with_x`]), and the stations' robot poses are read at the
//! refined offset.

use crate::camera::Camera;
use crate::detect::detect;
use crate::picture::{MAX_PIXELS, MAX_SIDE, Picture, PictureFile};
use crate::pnp::solve_pnp;
use crate::target::Target;
use handeye::kinematics::Chain;
use handeye::timeline::{
    ClockOffset, DEFAULT_STILLNESS, Fixed, NS, PoseTrack, Stillness, TfTree, Verdict, around_motion_changes,
    offset_from_speeds, offset_with_x, stops,
};
use handeye::{Setup, SolveOptions, Station, Transform};
use handeye_io::OffsetKind;
use handeye_io::bag::{Bag, BagError, CameraInfoMsg, ImageMsg, Pixels, seconds};
use std::collections::BTreeSet;

/// Where the sensor's poses come from.
#[derive(Debug, Clone)]
pub enum BagSensor {
    /// Pictures on a topic, posed by the target's corners.
    Pictures {
        /// The image topic (`sensor_msgs/Image` or `CompressedImage`).
        image_topic: String,
        /// The `camera_info` topic (default: the image topic's sibling `camera_info`).
        camera_info_topic: Option<String>,
        /// A camera to use instead of the bag's `camera_info`.
        camera: Option<Camera>,
        /// The target.
        target: Target,
    },
    /// A tracker's tf frames: `sensor_T_target` is the tracked frame in the sensor's.
    Tracker {
        /// The sensor's frame.
        sensor_frame: String,
        /// The tracked target's frame.
        tracked_frame: String,
    },
    /// A tracker's pose topic (`PoseStamped` or `TransformStamped`): each message is
    /// `sensor_T_target`, the sensor being the header's frame.
    PoseTopic {
        /// The topic.
        topic: String,
    },
}

/// What to read from a recording, and how.
#[derive(Debug, Clone)]
pub struct BagRequest {
    /// The robot's base frame.
    pub base_frame: String,
    /// The robot's gripper (flange, tool) frame.
    pub gripper_frame: String,
    /// The sensor.
    pub sensor: BagSensor,
    /// Eye-in-hand or eye-to-hand (for refining the offset with X).
    pub setup: Setup,
    /// The clock offset, seconds (`robot time = sensor time + offset`); estimated when `None`.
    pub time_offset_s: Option<f64>,
    /// The largest offset searched, seconds.
    pub max_offset_s: f64,
    /// Keep every frame the robot's track covers (continuous motion), not one a stop.
    pub all_frames: bool,
    /// How still a kept frame's robot must be.
    pub stillness: Stillness,
    /// The robot's poses from its joint states (through a chain), not from tf.
    pub joints: Option<JointSource>,
    /// The robot's poses from a pose topic (`PoseStamped` or `TransformStamped`, `base_T_gripper`),
    /// not from tf.
    pub robot_pose_topic: Option<String>,
}

/// Where the robot's poses come from when they come from its joints.
#[derive(Debug, Clone)]
pub struct JointSource {
    /// The topic of `sensor_msgs/JointState`.
    pub topic: String,
    /// The chain from the base frame to the gripper frame; `None`: the recording's own URDF, on
    /// `/robot_description`, from the base frame to the gripper frame.
    pub chain: Option<Chain>,
}

/// The topic a recording's URDF is on.
pub const ROBOT_DESCRIPTION: &str = "/robot_description";

/// The default largest clock offset searched, seconds.
pub const DEFAULT_MAX_OFFSET_S: f64 = 0.5;

impl BagRequest {
    /// A request with the defaults: offset estimated within ±0.5 s, one frame a stop.
    pub fn new(base_frame: &str, gripper_frame: &str, sensor: BagSensor) -> Self {
        BagRequest {
            base_frame: base_frame.to_string(),
            gripper_frame: gripper_frame.to_string(),
            sensor,
            setup: Setup::EyeInHand,
            time_offset_s: None,
            max_offset_s: DEFAULT_MAX_OFFSET_S,
            all_frames: false,
            stillness: DEFAULT_STILLNESS,
            joints: None,
            robot_pose_topic: None,
        }
    }
}

/// How the clock offset was settled.
#[derive(Debug, Clone, PartialEq)]
pub enum OffsetSource {
    /// Given by the user.
    Given,
    /// Estimated from the angular speeds, then (where X could be solved) refined with X.
    Estimated {
        /// From the speeds alone.
        speeds: ClockOffset,
        /// Refined with X.
        refined: Option<ClockOffset>,
    },
    /// Not estimated (why): zero is used.
    Unmeasured(String),
}

/// One frame of the sensor's stream and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameVerdict {
    /// Its place in the stream (0-based).
    pub index: usize,
    /// Its stamp, the sensor's clock, ns.
    pub stamp_ns: i64,
    /// Kept, or why not.
    pub verdict: Verdict,
}

/// A station read from a recording.
#[derive(Debug, Clone, PartialEq)]
#[allow(non_snake_case)] // the frames' names, as the core's Station spells them
pub struct BagStation {
    /// The frame it came from.
    pub index: usize,
    /// Its stamp, the sensor's clock, ns.
    pub stamp_ns: i64,
    /// The robot's pose at the stamp plus the offset.
    pub base_T_gripper: Transform,
    /// The sensor's pose of the target (a tracker's; or the picture's PnP pose, `None` where the
    /// target was not found in it).
    pub sensor_T_target: Option<Transform>,
}

/// What a recording gave.
#[derive(Debug, Clone)]
pub struct BagStations {
    /// The stations, in time order.
    pub stations: Vec<BagStation>,
    /// Every frame and its verdict.
    pub frames: Vec<FrameVerdict>,
    /// The offset used, seconds.
    pub offset_s: f64,
    /// How it was settled.
    pub offset: OffsetSource,
    /// The camera (pictures only).
    pub camera: Option<Camera>,
    /// Where the recording was damaged, if it was: what came before was used.
    pub damage: Option<BagError>,
    /// The robot's track span, ns.
    pub robot_span: Option<(i64, i64)>,
    /// How many samples the robot's track has.
    pub robot_samples: usize,
    /// The sensor's frame as the recording names it: the pictures' `frame_id` (an optical frame),
    /// or the tracker's sensor frame; `None` for streams or pictures with no frame named.
    pub sensor_frame_id: Option<String>,
}

fn strip(frame: &str) -> &str {
    frame.trim_start_matches('/')
}

/// A recording's joint states, their name lists kept once (a driver sends the same names each time).
#[derive(Debug, Default)]
struct Joints {
    names: Vec<Vec<String>>,
    /// Stamp, which name list, positions.
    samples: Vec<(i64, usize, Vec<f64>)>,
    urdf: Option<String>,
}

impl Joints {
    fn push(&mut self, stamp_ns: i64, state: handeye_io::bag::JointStateMsg) {
        let list = match self.names.iter().position(|n| *n == state.names) {
            Some(i) => i,
            None => {
                self.names.push(state.names);
                self.names.len() - 1
            }
        };
        self.samples.push((stamp_ns, list, state.positions));
    }
}

/// A track's samples, stamp and pose.
fn samples_of(track: &PoseTrack) -> Vec<(i64, Transform)> {
    track
        .stamps()
        .iter()
        .copied()
        .zip(track.poses().iter().copied())
        .collect()
}

/// A pose topic's track and frame, refused when it holds nothing.
fn topic_track<'a>(
    file: &str,
    pose_topics: &'a std::collections::BTreeMap<String, (PoseTrack, String)>,
    topic: &str,
) -> Result<&'a (PoseTrack, String), BagError> {
    match pose_topics.get(topic) {
        Some(t) if !t.0.is_empty() => Ok(t),
        _ => Err(whole(
            file,
            format!(
                "no poses on {} (its messages are PoseStamped or TransformStamped; --list shows the topics)",
                handeye_io::bounded(topic, 80)
            ),
        )),
    }
}

/// The robot's track from its joint states through the chain (given, or the recording's URDF
/// from `base` to `gripper`).
fn joint_track(
    file: &str,
    joints: &Joints,
    source: &JointSource,
    base: &str,
    gripper: &str,
) -> Result<PoseTrack, BagError> {
    let topic = handeye_io::bounded(&source.topic, 80);
    let chain = match &source.chain {
        Some(c) => c.clone(),
        None => {
            let text = joints.urdf.as_ref().ok_or_else(|| {
                whole(
                    file,
                    format!(
                        "no URDF on {ROBOT_DESCRIPTION} in the recording to turn {topic} into poses: give the robot's kinematics"
                    ),
                )
            })?;
            handeye_io::parse_urdf(&format!("{file}:{ROBOT_DESCRIPTION}"), text, Some(base), Some(gripper))
                .map_err(|e| BagError {
                    file: e.file.clone(),
                    place: e.line.map(|l| l.to_string()),
                    what: e.message(),
                })?
                .chain
        }
    };
    if joints.samples.is_empty() {
        return Err(whole(file, format!("no joint states on {topic}")));
    }
    let wanted = chain.joint_names();
    // Where each of the chain's joints is in each name list.
    let mut columns: Vec<Option<Vec<usize>>> = Vec::with_capacity(joints.names.len());
    for names in &joints.names {
        columns.push(
            wanted
                .iter()
                .map(|w| names.iter().position(|n| n == w))
                .collect::<Option<Vec<usize>>>(),
        );
    }
    let mut track = PoseTrack::new();
    let mut q = vec![0.0; wanted.len()];
    for &(stamp, list, ref positions) in &joints.samples {
        let at = || format!("the joint state on {topic} stamped {}", seconds(stamp));
        let names = &joints.names[list];
        let Some(columns) = &columns[list] else {
            let missing = wanted
                .iter()
                .find(|w| !names.iter().any(|n| n == *w))
                .copied()
                .unwrap_or("");
            return Err(whole(
                file,
                format!(
                    "{} has no position for joint '{}' (it names {})",
                    at(),
                    handeye_io::printable(&handeye_io::bounded(missing, 80)),
                    handeye_io::printable(&handeye_io::bounded(&names.join(", "), 200))
                ),
            ));
        };
        if positions.len() != names.len() {
            return Err(whole(
                file,
                format!("{} has {} names but {} positions", at(), names.len(), positions.len()),
            ));
        }
        for (slot, &c) in q.iter_mut().zip(columns) {
            *slot = positions[c];
        }
        if !q.iter().all(|v| v.is_finite()) {
            return Err(whole(file, format!("{} has a position that is not a number", at())));
        }
        let pose = chain
            .base_t_tip(&q)
            .map_err(|e| whole(file, format!("{}: {e}", at())))?;
        track
            .push(stamp, pose)
            .map_err(|e| whole(file, format!("{}: {e}", at())))?;
    }
    Ok(track)
}

fn whole(file: &str, what: String) -> BagError {
    BagError {
        file: file.to_string(),
        place: None,
        what,
    }
}

/// A transform from a message, its quaternion normalised (tf allows a little slack).
fn transform_of(t: &handeye_io::bag::TransformMsg) -> Result<Transform, String> {
    let [x, y, z, w] = t.rotation_xyzw;
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if !(norm > 0.9 && norm < 1.1) || t.translation.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "the transform {} → {} at {} is not a pose (quaternion norm {norm:.3})",
            t.parent,
            t.child,
            seconds(t.stamp_ns)
        ));
    }
    Transform::from_quaternion(
        nalgebra::Vector3::from(t.translation),
        [w / norm, x / norm, y / norm, z / norm],
    )
    .map_err(|e| e.to_string())
}

/// The recording's tf tree as a listing shows it (`handeye bag --list`): every edge that reads as
/// a pose, as `stations_from_bag` reads it; an edge that does not (a quaternion far from unit, a
/// second parent, stamps going backwards) is left out, for `stations_from_bag` to name when a
/// request goes through it. With what the reading found (topics, damage).
pub fn listing_tree(bag: &Bag) -> Result<(TfTree, handeye_io::bag::ReadEnd), BagError> {
    let file = bag.files().first().map(|f| f.display().to_string()).unwrap_or_default();
    let mut tree = TfTree::new();
    let end = bag.read(&|t| t == "/tf" || t == "/tf_static", &mut |m| {
        for t in m.transforms(&file, "")? {
            let Ok(pose) = transform_of(&t) else {
                continue;
            };
            let (parent, child) = (strip(&t.parent), strip(&t.child));
            let _ = if m.topic == "/tf_static" {
                tree.insert_static(parent, child, pose)
            } else {
                tree.insert(parent, child, t.stamp_ns, pose)
            };
        }
        Ok(())
    })?;
    Ok((tree, end))
}

/// The topic `camera_info` is on by default: the image topic's sibling (`/camera/image_raw` →
/// `/camera/camera_info`; `…/image_raw/compressed` → `…/camera_info`).
pub fn camera_info_topic(image_topic: &str) -> String {
    let t = image_topic.strip_suffix("/compressed").unwrap_or(image_topic);
    match t.rsplit_once('/') {
        Some((dir, _)) => format!("{dir}/camera_info"),
        None => "camera_info".to_string(),
    }
}

/// A camera from a `CameraInfo` (plumb_bob, or rational_polynomial whose extra terms are zero).
pub fn camera_from_info(info: &CameraInfoMsg) -> Result<Camera, String> {
    let k = info.k;
    if k[0] <= 0.0 || k[4] <= 0.0 || !k.iter().all(|v| v.is_finite()) {
        return Err("its K matrix has no focal lengths: the camera is not calibrated (give a camera file)".into());
    }
    if info.width == 0 || info.height == 0 || info.width > MAX_SIDE || info.height > MAX_SIDE {
        return Err(format!("its size {} × {} is not a camera's", info.width, info.height));
    }
    let mut distortion = [0.0; 5];
    match info.distortion_model.as_str() {
        "plumb_bob" | "rational_polynomial" | "" => {
            for (i, d) in info.d.iter().enumerate() {
                if !d.is_finite() {
                    return Err("a distortion coefficient is not a number".into());
                }
                if i < 5 {
                    distortion[i] = *d;
                } else if *d != 0.0 {
                    return Err(format!(
                        "its {} distortion has terms beyond k3 ({} coefficients), which this camera model lacks",
                        info.distortion_model,
                        info.d.len()
                    ));
                }
            }
        }
        other => {
            return Err(format!(
                "its distortion model '{}' is not plumb_bob (give a camera file)",
                handeye_io::printable(&handeye_io::bounded(other, 40))
            ));
        }
    }
    let mut camera = Camera::pinhole(info.width, info.height, k[0], k[4], k[2], k[5]);
    camera.distortion = distortion;
    Ok(camera)
}

/// A picture from an image message: `mono8`, `mono16`, `rgb8`, `bgr8`, `rgba8`, `bgra8`, the
/// 8-bit Bayer patterns, or a compressed JPEG or PNG; in grey.
pub fn picture_from_message(image: &ImageMsg) -> Result<Picture, String> {
    match &image.pixels {
        Pixels::Compressed { data, .. } => PictureFile::from_bytes(data.clone())
            .and_then(PictureFile::decode)
            .map_err(|e| e.to_string()),
        Pixels::Raw {
            width,
            height,
            encoding,
            big_endian,
            step,
            data,
        } => {
            let (w, h) = (*width as usize, *height as usize);
            if *width == 0 || *height == 0 || *width > MAX_SIDE || *height > MAX_SIDE || (w * h) as u64 > MAX_PIXELS {
                return Err(format!("{width} × {height} pixels is not a picture this reads"));
            }
            let bytes_per_pixel = match encoding.as_str() {
                "mono8" | "8UC1" => 1,
                "mono16" | "16UC1" => 2,
                "rgb8" | "bgr8" | "8UC3" => 3,
                "rgba8" | "bgra8" | "8UC4" => 4,
                e if e.starts_with("bayer_") && e.ends_with('8') => 1,
                other => {
                    return Err(format!(
                        "the encoding '{}' is not mono8, mono16, rgb8, bgr8, rgba8, bgra8 or an 8-bit Bayer pattern",
                        handeye_io::printable(&handeye_io::bounded(other, 40))
                    ));
                }
            };
            let step = *step as usize;
            if step < w * bytes_per_pixel || data.len() < step * (h - 1) + w * bytes_per_pixel {
                return Err(format!(
                    "{} bytes in rows of {step} do not hold {width} × {height} pixels of {encoding}",
                    data.len()
                ));
            }
            let row = |y: usize| &data[y * step..y * step + w * bytes_per_pixel];
            let mut gray = Vec::with_capacity(w * h);
            match encoding.as_str() {
                "mono8" | "8UC1" => (0..h).for_each(|y| gray.extend_from_slice(row(y))),
                "mono16" | "16UC1" => {
                    let sample = |c: &[u8]| {
                        if *big_endian {
                            u16::from_be_bytes([c[0], c[1]])
                        } else {
                            u16::from_le_bytes([c[0], c[1]])
                        }
                    };
                    let max = (0..h)
                        .flat_map(|y| row(y).chunks_exact(2).map(sample))
                        .max()
                        .unwrap_or(0)
                        .max(1);
                    for y in 0..h {
                        gray.extend(
                            row(y)
                                .chunks_exact(2)
                                .map(|c| (u32::from(sample(c)) * 255 / u32::from(max)) as u8),
                        );
                    }
                }
                e @ ("rgb8" | "bgr8" | "8UC3" | "rgba8" | "bgra8" | "8UC4") => {
                    let rgb_first = e.starts_with("rgb");
                    for y in 0..h {
                        gray.extend(row(y).chunks_exact(bytes_per_pixel).map(|c| {
                            let (r, b) = if rgb_first { (c[0], c[2]) } else { (c[2], c[0]) };
                            ((299 * u32::from(r) + 587 * u32::from(c[1]) + 114 * u32::from(b)) / 1000) as u8
                        }));
                    }
                }
                _ => {
                    // A Bayer mosaic: the 3 × 3 binomial kernel weighs red, green and blue ¼, ½, ¼
                    // at every site whatever the pattern, so it gives luminance without shifting
                    // a corner (a 2 × 2 average would move it half a pixel).
                    let at = |x: isize, y: isize| -> u32 {
                        let x = x.clamp(0, w as isize - 1) as usize;
                        let y = y.clamp(0, h as isize - 1) as usize;
                        u32::from(data[y * step + x])
                    };
                    for y in 0..h as isize {
                        for x in 0..w as isize {
                            let v = 4 * at(x, y)
                                + 2 * (at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1))
                                + at(x - 1, y - 1)
                                + at(x + 1, y - 1)
                                + at(x - 1, y + 1)
                                + at(x + 1, y + 1);
                            gray.push((v / 16) as u8);
                        }
                    }
                }
            }
            Picture::from_gray(*width, *height, gray).ok_or_else(|| "the pixels do not fill the picture".to_string())
        }
    }
}

/// Poses a picture: the target's corners, then PnP.
fn pose_of(picture: &Picture, camera: &Camera, target: &Target) -> Option<Transform> {
    let detection = detect(picture, target).ok()?;
    let object: Vec<nalgebra::Vector3<f64>> = detection.ids.iter().map(|&k| target.object_point(k)).collect();
    solve_pnp(camera, &object, &detection.pixels).map(|(pose, _)| pose)
}

/// What the first pass of a bag found.
struct Index {
    tree: TfTree,
    /// The pose topics' tracks, and each one's first header frame.
    pose_topics: std::collections::BTreeMap<String, (PoseTrack, String)>,
    joints: Joints,
    stamps: Vec<i64>,
    image_frame: Option<String>,
    camera_info: Option<CameraInfoMsg>,
    damage: Option<BagError>,
}

fn index(bag: &Bag, file: &str, request: &BagRequest) -> Result<Index, BagError> {
    let (image_topic, info_topic) = match &request.sensor {
        BagSensor::Pictures {
            image_topic,
            camera_info_topic: info,
            ..
        } => (
            Some(image_topic.clone()),
            Some(info.clone().unwrap_or_else(|| camera_info_topic(image_topic))),
        ),
        BagSensor::Tracker { .. } | BagSensor::PoseTopic { .. } => (None, None),
    };
    let mut pose_topics: std::collections::BTreeMap<String, (PoseTrack, String)> = request
        .robot_pose_topic
        .iter()
        .chain(match &request.sensor {
            BagSensor::PoseTopic { topic } => Some(topic),
            _ => None,
        })
        .map(|t| (t.clone(), (PoseTrack::new(), String::new())))
        .collect();
    let pose_names: BTreeSet<String> = pose_topics.keys().cloned().collect();
    let mut tree = TfTree::new();
    let mut stamps: Vec<i64> = Vec::new();
    let mut image_frame: Option<String> = None;
    let mut camera_info = None;
    let mut joints = Joints::default();
    let joint_topic = request.joints.as_ref().map(|j| j.topic.as_str());
    let needs_urdf = request.joints.as_ref().is_some_and(|j| j.chain.is_none());
    let wanted = |t: &str| {
        t == "/tf"
            || t == "/tf_static"
            || Some(t) == image_topic.as_deref()
            || Some(t) == info_topic.as_deref()
            || Some(t) == joint_topic
            || (needs_urdf && t == ROBOT_DESCRIPTION)
            || pose_names.contains(t)
    };
    let end = bag.read(&wanted, &mut |m| {
        if let Some((track, frame)) = pose_topics.get_mut(m.topic) {
            let t = match m.transforms(file, "")?.as_slice() {
                [t] => t.clone(),
                many => {
                    return Err(place(
                        file,
                        &m,
                        format!(
                            "carries {} transforms, not one pose: name its frames instead",
                            many.len()
                        ),
                    ));
                }
            };
            let pose = transform_of(&t).map_err(|e| place(file, &m, e))?;
            if frame.is_empty() {
                *frame = strip(&t.parent).to_string();
            }
            track
                .push(t.stamp_ns, pose)
                .map_err(|e| place(file, &m, format!("{e} (at {})", seconds(t.stamp_ns))))?;
        } else if Some(m.topic) == joint_topic {
            let state = m.joint_state(file)?;
            // Some drivers leave the header empty: the recorder's clock is then the robot's.
            let stamp = if state.stamp_ns == 0 {
                m.log_time_ns
            } else {
                state.stamp_ns
            };
            joints.push(stamp, state);
        } else if m.topic == ROBOT_DESCRIPTION {
            if joints.urdf.is_none() {
                joints.urdf = Some(m.text(file)?);
            }
        } else if m.topic == "/tf" || m.topic == "/tf_static" {
            for t in m.transforms(file, "")? {
                let pose = transform_of(&t).map_err(|e| place(file, &m, e))?;
                let (parent, child) = (strip(&t.parent), strip(&t.child));
                let added = if m.topic == "/tf_static" {
                    tree.insert_static(parent, child, pose)
                } else {
                    tree.insert(parent, child, t.stamp_ns, pose)
                };
                added.map_err(|e| place(file, &m, format!("{e} (at {})", seconds(t.stamp_ns))))?;
            }
        } else if Some(m.topic) == image_topic.as_deref() {
            let (stamp, frame) = m.header(file)?;
            if image_frame.is_none() && !strip(&frame).is_empty() {
                image_frame = Some(strip(&frame).to_string());
            }
            if let Some(&last) = stamps.last()
                && stamp < last
            {
                return Err(place(
                    file,
                    &m,
                    format!(
                        "picture {} is stamped {}, before the one ahead of it ({}): stamps go backwards",
                        stamps.len() + 1,
                        seconds(stamp),
                        seconds(last)
                    ),
                ));
            }
            stamps.push(stamp);
        } else if camera_info.is_none() {
            camera_info = Some(m.camera_info(file)?);
        }
        Ok(())
    })?;
    Ok(Index {
        tree,
        pose_topics,
        joints,
        stamps,
        image_frame,
        camera_info,
        damage: end.damage,
    })
}

fn place(file: &str, m: &handeye_io::bag::Source, what: String) -> BagError {
    BagError {
        file: file.to_string(),
        place: Some(m.place.clone()),
        what: format!("{} (logged at {}): {what}", m.topic, seconds(m.log_time_ns)),
    }
}

/// Decodes the pictures at `wanted` (indices into the topic), in order, and hands each on.
fn pictures(
    bag: &Bag,
    file: &str,
    topic: &str,
    wanted: &BTreeSet<usize>,
    each: &mut dyn FnMut(usize, Picture) -> Result<(), BagError>,
) -> Result<(), BagError> {
    if wanted.is_empty() {
        return Ok(());
    }
    let last = wanted.iter().next_back().copied().unwrap_or(0);
    let mut i = 0usize;
    let stop = "(all wanted pictures read)";
    let read = bag.read(&|t| t == topic, &mut |m| {
        let k = i;
        i += 1;
        if wanted.contains(&k) {
            let image = m.image(file)?;
            let picture =
                picture_from_message(&image).map_err(|e| place(file, &m, format!("picture {}: {e}", k + 1)))?;
            each(k, picture)?;
        }
        if k >= last {
            // Nothing after the last wanted picture is read.
            return Err(whole(file, stop.into()));
        }
        Ok(())
    });
    match read {
        Err(e) if e.what == stop => Ok(()),
        other => other.map(|_| ()),
    }
}

/// Stations from a bag, as the request says; `each_kept` is handed every kept picture (with its
/// station) once, as it is decoded, to write it.
pub fn stations_from_bag(
    bag: &Bag,
    request: &BagRequest,
    each_kept: &mut dyn FnMut(&BagStation, &Picture) -> Result<(), BagError>,
) -> Result<BagStations, BagError> {
    let file = bag.files().first().map(|f| f.display().to_string()).unwrap_or_default();
    let found = index(bag, &file, request)?;
    let (base, gripper) = (strip(&request.base_frame), strip(&request.gripper_frame));
    let lookup_error = |e: handeye::timeline::LookupError| whole(&file, format!("looking up {base} → {gripper}: {e}"));
    let robot = match (&request.joints, &request.robot_pose_topic) {
        (Some(source), _) => joint_track(&file, &found.joints, source, base, gripper)?,
        (None, Some(topic)) => topic_track(&file, &found.pose_topics, topic)?.0.clone(),
        (None, None) => found.tree.track(base, gripper).map_err(lookup_error)?,
    };
    if robot.len() < 2 {
        return Err(whole(
            &file,
            format!("{base} → {gripper} does not move in the recording (fewer than two dynamic samples on its path)"),
        ));
    }
    let mut out = BagStations {
        damage: found.damage,
        sensor_frame_id: match &request.sensor {
            BagSensor::Tracker { sensor_frame, .. } => Some(strip(sensor_frame).to_string()),
            BagSensor::Pictures { .. } => found.image_frame.clone(),
            BagSensor::PoseTopic { topic } => found
                .pose_topics
                .get(topic)
                .map(|(_, frame)| frame.clone())
                .filter(|f| !f.is_empty()),
        },
        ..BagStations::of_track(&robot)
    };
    match &request.sensor {
        BagSensor::PoseTopic { topic } => {
            let sensor = &topic_track(&file, &found.pose_topics, topic)?.0;
            pair_poses(&robot, &samples_of(sensor), request, &mut out);
            Ok(out)
        }
        BagSensor::Tracker {
            sensor_frame,
            tracked_frame,
        } => {
            let (s, t) = (strip(sensor_frame), strip(tracked_frame));
            let sensor = found
                .tree
                .track(s, t)
                .map_err(|e| whole(&file, format!("looking up {s} → {t}: {e}")))?;
            pair_poses(&robot, &samples_of(&sensor), request, &mut out);
            Ok(out)
        }
        BagSensor::Pictures {
            image_topic,
            camera,
            target,
            ..
        } => {
            let camera = match camera {
                Some(c) => *c,
                None => {
                    let info = found.camera_info.as_ref().ok_or_else(|| {
                        whole(
                            &file,
                            format!("no camera_info for {image_topic} in the recording: give a camera file"),
                        )
                    })?;
                    camera_from_info(info).map_err(|e| whole(&file, format!("the camera_info: {e}")))?
                }
            };
            out.camera = Some(camera);
            if found.stamps.is_empty() {
                return Err(whole(&file, format!("no pictures on {image_topic}")));
            }
            let stamps = found.stamps;
            // The offset from the pictures around the robot's starts and stops.
            let reach = (request.max_offset_s * NS) as i64 + 300_000_000;
            let mut moving_samples: Vec<(i64, Transform)> = Vec::new();
            if request.time_offset_s.is_none() {
                let near: BTreeSet<usize> = around_motion_changes(&robot, &stamps, reach, 240).into_iter().collect();
                pictures(bag, &file, image_topic, &near, &mut |k, p| {
                    if let Some(pose) = pose_of(&p, &camera, target) {
                        moving_samples.push((stamps[k], pose));
                    }
                    Ok(())
                })?;
            }
            settle_offset(&robot, &moving_samples, request, &mut out);
            let verdicts = verdicts(&robot, &stamps, out.offset_s, request);
            let kept: BTreeSet<usize> = verdicts
                .iter()
                .enumerate()
                .filter(|(_, v)| **v == Verdict::Kept)
                .map(|(i, _)| i)
                .collect();
            out.frames = frames(&stamps, &verdicts);
            let offset_ns = (out.offset_s * NS) as i64;
            let mut stations = Vec::new();
            pictures(bag, &file, image_topic, &kept, &mut |k, p| {
                let Some(robot_pose) = robot.at(stamps[k] + offset_ns) else {
                    return Ok(());
                };
                let station = BagStation {
                    index: k,
                    stamp_ns: stamps[k],
                    base_T_gripper: robot_pose,
                    sensor_T_target: pose_of(&p, &camera, target),
                };
                each_kept(&station, &p)?;
                stations.push(station);
                Ok(())
            })?;
            out.stations = stations;
            refine_with_x(&robot, &moving_samples, request, &mut out);
            Ok(out)
        }
    }
}

fn verdicts(robot: &PoseTrack, stamps: &[i64], offset_s: f64, request: &BagRequest) -> Vec<Verdict> {
    let offset_ns = (offset_s * NS) as i64;
    if request.all_frames {
        stamps
            .iter()
            .map(|&s| {
                if robot.at(s + offset_ns).is_some() {
                    Verdict::Kept
                } else {
                    Verdict::Uncovered
                }
            })
            .collect()
    } else {
        stops(robot, stamps, offset_ns, &request.stillness)
    }
}

fn frames(stamps: &[i64], verdicts: &[Verdict]) -> Vec<FrameVerdict> {
    stamps
        .iter()
        .zip(verdicts)
        .enumerate()
        .map(|(index, (&stamp_ns, &verdict))| FrameVerdict {
            index,
            stamp_ns,
            verdict,
        })
        .collect()
}

/// The offset: given, or estimated from the samples' angular speeds.
fn settle_offset(robot: &PoseTrack, samples: &[(i64, Transform)], request: &BagRequest, out: &mut BagStations) {
    if let Some(given) = request.time_offset_s {
        out.offset_s = given;
        out.offset = OffsetSource::Given;
        return;
    }
    match offset_from_speeds(robot, samples, (request.max_offset_s * NS) as i64) {
        Some(speeds) if speeds.sigma_s.is_finite() => {
            out.offset_s = speeds.offset_s;
            out.offset = OffsetSource::Estimated { speeds, refined: None };
        }
        _ => {
            out.offset_s = 0.0;
            out.offset = OffsetSource::Unmeasured(format!(
                "{} posed sensor samples around the robot's motions did not pin it down (the robot must turn while the sensor sees the target); 0 is used",
                samples.len()
            ));
        }
    }
}

/// Refines an estimated offset with X solved from the stations, then reads the stations' robot
/// poses at it.
fn refine_with_x(robot: &PoseTrack, moving: &[(i64, Transform)], request: &BagRequest, out: &mut BagStations) {
    let OffsetSource::Estimated { speeds, .. } = out.offset.clone() else {
        return;
    };
    let stations: Vec<Station> = out
        .stations
        .iter()
        .filter_map(|s| {
            Some(Station {
                base_T_gripper: s.base_T_gripper,
                sensor_T_target: s.sensor_T_target?,
            })
        })
        .collect();
    let Ok(cal) = handeye::calibrate(&stations, request.setup, &SolveOptions::default()) else {
        return;
    };
    let mut distances: Vec<f64> = stations.iter().map(|s| s.sensor_T_target.translation.norm()).collect();
    distances.sort_by(f64::total_cmp);
    let lever = distances.get(distances.len() / 2).copied().unwrap_or(1.0);
    let fixed = Fixed {
        eye_in_hand: request.setup == Setup::EyeInHand,
        x: cal.transform,
    };
    let range = ((4.0 * speeds.sigma_s).max(0.01) * NS) as i64;
    if let Some(mut refined) = offset_with_x(robot, moving, &fixed, speeds.offset_s, range, lever) {
        // Within the range the user allowed, as the speeds' estimate is.
        refined.offset_s = refined.offset_s.clamp(-request.max_offset_s, request.max_offset_s);
        out.offset_s = refined.offset_s;
        out.offset = OffsetSource::Estimated {
            speeds,
            refined: Some(refined),
        };
        let offset_ns = (out.offset_s * NS) as i64;
        for s in &mut out.stations {
            if let Some(p) = robot.at(s.stamp_ns + offset_ns) {
                s.base_T_gripper = p;
            }
        }
    }
}

/// Pairs a sensor's pose samples (a tracker's, or a stream's) with the robot's track.
fn pair_poses(robot: &PoseTrack, samples: &[(i64, Transform)], request: &BagRequest, out: &mut BagStations) {
    let stamps: Vec<i64> = samples.iter().map(|s| s.0).collect();
    let near = around_motion_changes(robot, &stamps, (request.max_offset_s * NS) as i64 + 300_000_000, 4000);
    let moving: Vec<(i64, Transform)> = near.iter().map(|&i| samples[i]).collect();
    settle_offset(robot, &moving, request, out);
    let verdicts = verdicts(robot, &stamps, out.offset_s, request);
    out.frames = frames(&stamps, &verdicts);
    let offset_ns = (out.offset_s * NS) as i64;
    out.stations = verdicts
        .iter()
        .enumerate()
        .filter(|(_, v)| **v == Verdict::Kept)
        .filter_map(|(i, _)| {
            Some(BagStation {
                index: i,
                stamp_ns: stamps[i],
                base_T_gripper: robot.at(stamps[i] + offset_ns)?,
                sensor_T_target: Some(samples[i].1),
            })
        })
        .collect();
    refine_with_x(robot, &moving, request, out);
}

/// Stations from two timestamped streams: the robot's poses and the sensor's, each at its own
/// rate and clock (stamps in ns).
pub fn stations_from_streams(robot: &PoseTrack, sensor: &[(i64, Transform)], request: &BagRequest) -> BagStations {
    let mut out = BagStations::of_track(robot);
    pair_poses(robot, sensor, request, &mut out);
    out
}

impl BagStations {
    /// Nothing found yet but the robot's track.
    fn of_track(robot: &PoseTrack) -> Self {
        BagStations {
            stations: Vec::new(),
            frames: Vec::new(),
            offset_s: 0.0,
            offset: OffsetSource::Given,
            camera: None,
            damage: None,
            robot_span: robot.span(),
            robot_samples: robot.len(),
            sensor_frame_id: None,
        }
    }

    /// The report of what was read: `recording` and `format` name the source, `sensor` the
    /// sensor's, `images` each station's picture file (relative to the station file) where pictures
    /// were written.
    pub fn report(
        &self,
        recording: &str,
        format: &str,
        request: &BagRequest,
        images: &dyn Fn(&BagStation) -> Option<String>,
        files: (Option<String>, Option<String>),
    ) -> handeye_io::RecordingReport {
        let count = |f: &dyn Fn(&Verdict) -> bool| self.frames.iter().filter(|v| f(&v.verdict)).count();
        let (offset_source, sigma, speeds_s, refined, samples, note) = match &self.offset {
            OffsetSource::Given => (OffsetKind::Given, None, None, false, 0, None),
            OffsetSource::Estimated { speeds, refined } => {
                let best = refined.unwrap_or(*speeds);
                (
                    OffsetKind::Estimated,
                    Some(best.sigma_s),
                    Some(speeds.offset_s),
                    refined.is_some(),
                    best.samples,
                    None,
                )
            }
            OffsetSource::Unmeasured(why) => (OffsetKind::Unmeasured, None, None, false, 0, Some(why.clone())),
        };
        let sensor = match &request.sensor {
            BagSensor::Pictures { image_topic, .. } => format!("pictures on {image_topic}"),
            BagSensor::Tracker {
                sensor_frame,
                tracked_frame,
            } if !sensor_frame.is_empty() => format!("tracker, {sensor_frame} → {tracked_frame}"),
            BagSensor::Tracker { .. } => "the sensor's stream".to_string(),
            BagSensor::PoseTopic { topic } => format!("tracker, poses on {topic}"),
        };
        handeye_io::RecordingReport {
            recording: recording.to_string(),
            format: format.to_string(),
            robot: match (&request.robot_pose_topic, &request.joints) {
                (Some(topic), _) => format!("poses on {topic}"),
                (None, Some(j)) => format!(
                    "{} → {}, from the joint states on {}",
                    request.base_frame, request.gripper_frame, j.topic
                ),
                _ if request.base_frame.is_empty() => "the robot's stream".to_string(),
                _ => format!("{} → {}", request.base_frame, request.gripper_frame),
            },
            robot_samples: self.robot_samples,
            robot_span_s: self.robot_span.map(|(a, b)| [a as f64 / NS, b as f64 / NS]),
            sensor,
            offset_s: self.offset_s,
            offset_sigma_s: sigma,
            offset_source,
            offset_from_speeds_s: speeds_s,
            offset_refined_with_x: refined,
            offset_samples: samples,
            offset_note: note,
            frames: self.frames.len(),
            kept: count(&|v| *v == Verdict::Kept),
            same_stop: count(&|v| *v == Verdict::SameStop),
            moving: count(&|v| matches!(v, Verdict::Moving(..))),
            uncovered: count(&|v| *v == Verdict::Uncovered),
            left_out: self
                .frames
                .iter()
                .filter_map(|f| match f.verdict {
                    Verdict::Moving(v, w) => Some(handeye_io::LeftOutFrame {
                        frame: f.index + 1,
                        stamp_s: f.stamp_ns as f64 / NS,
                        speed_mm_s: v * 1e3,
                        speed_deg_s: w.to_degrees(),
                    }),
                    _ => None,
                })
                .collect(),
            stations: self
                .stations
                .iter()
                .map(|s| handeye_io::RecordingStation {
                    frame: s.index + 1,
                    stamp_s: s.stamp_ns as f64 / NS,
                    image: images(s),
                    target_found: s.sensor_T_target.is_some(),
                })
                .collect(),
            stations_file: files.0,
            camera_file: files.1,
            damage: self.damage.as_ref().map(|d| d.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_raw_encoding_turns_grey_as_it_should() {
        let raw = |encoding: &str, step: u32, data: Vec<u8>| ImageMsg {
            stamp_ns: 0,
            frame: String::new(),
            pixels: Pixels::Raw {
                width: 2,
                height: 2,
                encoding: encoding.into(),
                big_endian: false,
                step,
                data,
            },
        };
        let grey = |m: &ImageMsg| {
            let p = picture_from_message(m).unwrap();
            vec![p.at(0, 0), p.at(1, 0), p.at(0, 1), p.at(1, 1)]
        };
        assert_eq!(grey(&raw("mono8", 3, vec![1, 2, 0, 3, 4, 0])), vec![1, 2, 3, 4]);
        assert_eq!(
            grey(&raw("rgb8", 6, vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 10, 10])),
            vec![76, 149, 29, 10]
        );
        assert_eq!(
            grey(&raw("bgr8", 6, vec![0, 0, 255, 0, 255, 0, 255, 0, 0, 10, 10, 10])),
            vec![76, 149, 29, 10]
        );
        let sixteen: Vec<u8> = [0u16, 1000, 2000, 4000].iter().flat_map(|v| v.to_le_bytes()).collect();
        assert_eq!(grey(&raw("mono16", 4, sixteen)), vec![0, 63, 127, 255]);
        // A flat grey scene through any Bayer pattern stays that grey.
        assert_eq!(grey(&raw("bayer_rggb8", 2, vec![80; 4])), vec![80; 4]);
        assert!(
            picture_from_message(&raw("yuv422", 4, vec![0; 8]))
                .unwrap_err()
                .contains("yuv422")
        );
        assert!(
            picture_from_message(&raw("mono8", 2, vec![0; 3]))
                .unwrap_err()
                .contains("do not hold")
        );
    }

    #[test]
    fn a_camera_comes_from_camera_info() {
        let info = CameraInfoMsg {
            stamp_ns: 0,
            frame: "c".into(),
            width: 640,
            height: 480,
            distortion_model: "plumb_bob".into(),
            d: vec![0.1, -0.2, 0.001, 0.002, 0.03],
            k: [500.0, 0.0, 320.0, 0.0, 510.0, 240.0, 0.0, 0.0, 1.0],
        };
        let c = camera_from_info(&info).unwrap();
        assert_eq!((c.fx, c.fy, c.cx, c.cy), (500.0, 510.0, 320.0, 240.0));
        assert_eq!(c.distortion, [0.1, -0.2, 0.001, 0.002, 0.03]);
        let uncalibrated = CameraInfoMsg {
            k: [0.0; 9],
            ..info.clone()
        };
        assert!(camera_from_info(&uncalibrated).unwrap_err().contains("not calibrated"));
        let fisheye = CameraInfoMsg {
            distortion_model: "equidistant".into(),
            ..info
        };
        assert!(camera_from_info(&fisheye).unwrap_err().contains("equidistant"));
        assert_eq!(
            camera_info_topic("/camera/color/image_raw/compressed"),
            "/camera/color/camera_info"
        );
    }

    /// A two-joint arm posed only by its joint states, through the URDF the recording carries; the
    /// stations' robot poses are the chain's at the stops (z turn, then y turn, 0.3 m apart).
    #[test]
    fn joint_states_pose_the_robot_through_the_recordings_urdf() {
        use handeye::geometry::exp_rotation;
        use handeye_io::bag::{BagFormat, BagWriter, JointStateMsg, TransformMsg, messages};
        use nalgebra::Vector3;
        let urdf = r#"<robot name="r"><link name="base_link"/><link name="l1"/><link name="tool0"/>
            <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/><axis xyz="0 0 1"/>
            <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            <joint name="j2" type="revolute"><parent link="l1"/><child link="tool0"/><origin xyz="0.3 0 0"/>
            <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#;
        let fk = |q: [f64; 2]| {
            Transform::new(exp_rotation(&Vector3::new(0.0, 0.0, q[0])), Vector3::zeros())
                * Transform::new(exp_rotation(&Vector3::new(0.0, q[1], 0.0)), Vector3::new(0.3, 0.0, 0.0))
        };
        let x = Transform::new(
            exp_rotation(&Vector3::new(0.2, 0.1, 0.4)),
            Vector3::new(0.02, 0.01, 0.05),
        );
        let target = Transform::new(exp_rotation(&Vector3::new(0.0, 0.3, 0.0)), Vector3::new(0.8, 0.0, 0.2));
        let stops = [[0.0, 0.0], [0.6, -0.3], [-0.4, 0.5], [0.2, 0.9], [-0.8, -0.6]];
        let (stop_s, move_s) = (0.6, 0.8);
        let q_at = |t: f64| {
            let cycle = stop_s + move_s;
            let i = ((t / cycle) as usize).min(stops.len() - 1);
            let u = t - i as f64 * cycle;
            if u <= stop_s || i == stops.len() - 1 {
                return stops[i];
            }
            let s = (u - stop_s) / move_s;
            let s = s * s * (3.0 - 2.0 * s);
            [0, 1].map(|k| (1.0 - s) * stops[i][k] + s * stops[i + 1][k])
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("joints.mcap");
        let mut w = BagWriter::create(&path, BagFormat::Mcap).unwrap();
        let enc = w.encoding();
        w.topic("/joint_states", messages::JOINT_STATE).unwrap();
        w.topic(ROBOT_DESCRIPTION, messages::STRING).unwrap();
        w.topic("/tf", messages::TF_MESSAGE).unwrap();
        w.write(ROBOT_DESCRIPTION, 0, &messages::encode_string(urdf, enc))
            .unwrap();
        let duration = (stop_s + move_s) * 4.0 + stop_s;
        let offset = 0.02;
        let (mut k, mut c) = (0, 0);
        loop {
            let (t_joint, t_cam) = (k as f64 / 200.0, c as f64 / 50.0 + offset);
            if t_joint > duration && t_cam > duration {
                break;
            }
            if t_joint <= t_cam {
                let q = q_at(t_joint);
                let ns = (t_joint * NS) as i64;
                let state = JointStateMsg {
                    stamp_ns: ns,
                    names: vec!["j2".into(), "j1".into()],
                    positions: vec![q[1], q[0]],
                };
                w.write("/joint_states", ns, &messages::encode_joint_state(&state, enc))
                    .unwrap();
                k += 1;
            } else {
                let seen = x.inverse() * fk(q_at(t_cam)).inverse() * target;
                let q = nalgebra::UnitQuaternion::from_matrix(&seen.rotation);
                let stamp = (c as f64 / 50.0 * NS) as i64;
                let m = TransformMsg {
                    stamp_ns: stamp,
                    parent: "cam".into(),
                    child: "tag".into(),
                    translation: seen.translation.into(),
                    rotation_xyzw: [q.i, q.j, q.k, q.w],
                };
                w.write("/tf", (t_cam * NS) as i64, &messages::encode_tf(&[m], enc))
                    .unwrap();
                c += 1;
            }
        }
        w.finish().unwrap();
        let bag = Bag::open(&path).unwrap();
        let mut request = BagRequest::new(
            "base_link",
            "tool0",
            BagSensor::Tracker {
                sensor_frame: "cam".into(),
                tracked_frame: "tag".into(),
            },
        );
        // Without the joints the tree has no robot in it.
        assert!(stations_from_bag(&bag, &request, &mut |_, _| Ok(())).is_err());
        request.joints = Some(JointSource {
            topic: "/joint_states".into(),
            chain: None,
        });
        let got = stations_from_bag(&bag, &request, &mut |_, _| Ok(())).unwrap();
        assert!((got.offset_s - offset).abs() < 2e-3, "{}", got.offset_s);
        assert_eq!(got.stations.len(), stops.len());
        for (s, q) in got.stations.iter().zip(stops) {
            let want = fk(q);
            assert!(s.base_T_gripper.translation_distance(&want) < 1e-9);
            assert!(s.base_T_gripper.rotation_distance(&want) < 1e-9);
        }
    }
}
