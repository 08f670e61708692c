//! A recording's request: which frames, topics and clocks, checked once for both front ends.

use crate::error::{ErrorClass, Opt, RequestError, class_of_input};
use crate::quantity::Quantity;
use crate::request::checked;
use handeye::Setup;
use handeye::kinematics::{Chain, RobotModel};
use handeye::timeline::PoseTrack;
use handeye::timeline::Stillness;
use handeye_io::KinematicsSpec;
use handeye_io::bag::{Bag, BagError, StreamSide, read_pose_stream};
use handeye_io::{InputError, OutputError, RecordingReport};
use handeye_vision::bag::{BagRequest, BagSensor, BagStations, JointSource, stations_from_bag, stations_from_streams};
use handeye_vision::{Camera, Picture, Target};
use std::path::{Path, PathBuf};

/// A recording's options as a user gives them (user units: seconds, mm/s, degrees/s, ms).
#[derive(Debug, Clone, Default)]
pub struct BagOptions {
    /// The robot's base frame.
    pub base_frame: Option<String>,
    /// The robot's gripper frame.
    pub gripper_frame: Option<String>,
    /// The image topic (pictures).
    pub image_topic: Option<String>,
    /// The camera_info topic (default: beside the image topic).
    pub camera_info_topic: Option<String>,
    /// The target (pictures).
    pub target: Option<Target>,
    /// A camera instead of the recording's camera_info.
    pub camera: Option<Camera>,
    /// A tracker's sensor frame.
    pub sensor_frame: Option<String>,
    /// A tracker's tracked frame.
    pub tracked_frame: Option<String>,
    /// Eye-in-hand or eye-to-hand.
    pub setup: Option<Setup>,
    /// The clock offset, seconds.
    pub time_offset_s: Option<f64>,
    /// The largest offset searched, seconds.
    pub max_time_offset_s: Option<f64>,
    /// Every frame, not one a stop.
    pub all_frames: bool,
    /// A still robot's largest speed, mm/s.
    pub still_mm_s: Option<f64>,
    /// A still robot's largest turning speed, degrees/s.
    pub still_deg_s: Option<f64>,
    /// The window speeds are measured over, ms.
    pub still_window_ms: Option<f64>,
    /// The topic of the robot's joint states, to pose it from them rather than from tf.
    pub joint_states: Option<String>,
    /// The chain they go through ([`recording_chain`]); `None`: the recording's own URDF.
    pub chain: Option<Chain>,
    /// A topic of the robot's poses (`PoseStamped`, `TransformStamped`), rather than tf.
    pub robot_pose_topic: Option<String>,
    /// A topic of a tracker's poses of the target, rather than its tf frames.
    pub sensor_pose_topic: Option<String>,
}

/// The chain a recording's joint states go through: a URDF (from the base frame to the gripper
/// frame, when named) or a DH table, or a built-in model; `None` when neither is named.
pub fn recording_chain(
    kinematics: Option<&Path>,
    model: Option<RobotModel>,
    base_frame: Option<&str>,
    gripper_frame: Option<&str>,
) -> Result<Option<Chain>, InputError> {
    let spec = match (kinematics, model) {
        (Some(path), _) => KinematicsSpec::File {
            path: path.to_path_buf(),
            base_link: base_frame.map(|f| f.trim_start_matches('/').to_string()),
            tip_link: gripper_frame.map(|f| f.trim_start_matches('/').to_string()),
        },
        (None, Some(m)) => KinematicsSpec::Model(m),
        (None, None) => return Ok(None),
    };
    Ok(Some(spec.load(None)?.chain))
}

fn given(q: Quantity, option: Opt, v: Option<f64>) -> Result<f64, RequestError> {
    checked(q, option, v.or(q.default_value()).unwrap_or(0.0))
}

impl BagOptions {
    /// The request for a bag (`streams` false: frames and a sensor are needed) or for two streams
    /// (which carry their own poses: no frames, topics or target).
    pub fn request(&self, streams: bool) -> Result<BagRequest, RequestError> {
        let time_offset_s = self
            .time_offset_s
            .map(|v| checked(Quantity::TimeOffset, Opt::TimeOffset, v))
            .transpose()?;
        let stillness = Stillness {
            max_speed_m_s: given(Quantity::StillSpeed, Opt::StillSpeed, self.still_mm_s)? * 1e-3,
            max_speed_rad_s: given(Quantity::StillTurn, Opt::StillTurn, self.still_deg_s)?.to_radians(),
            half_window_ns: (given(Quantity::StillWindow, Opt::StillWindow, self.still_window_ms)? * 1e6 / 2.0) as i64,
        };
        let max_offset_s = given(Quantity::MaxTimeOffset, Opt::MaxTimeOffset, self.max_time_offset_s)?;
        if self.robot_pose_topic.is_some() && self.joint_states.is_some() {
            return Err(RequestError::Conflict(Opt::RobotPoseTopic, Opt::JointStates));
        }
        let sensor = if streams {
            for (v, o) in [
                (self.image_topic.is_some(), Opt::ImageTopic),
                (self.sensor_frame.is_some(), Opt::SensorFrame),
                (self.base_frame.is_some(), Opt::BaseFrame),
                (self.joint_states.is_some(), Opt::JointStates),
                (self.robot_pose_topic.is_some(), Opt::RobotPoseTopic),
                (self.sensor_pose_topic.is_some(), Opt::SensorPoseTopic),
            ] {
                if v {
                    return Err(RequestError::Conflict(Opt::RobotStream, o));
                }
            }
            BagSensor::Tracker {
                sensor_frame: String::new(),
                tracked_frame: String::new(),
            }
        } else {
            match (&self.image_topic, &self.sensor_frame, &self.tracked_frame) {
                _ if self.sensor_pose_topic.is_some()
                    && (self.image_topic.is_some() || self.sensor_frame.is_some()) =>
                {
                    let other = if self.image_topic.is_some() {
                        Opt::ImageTopic
                    } else {
                        Opt::SensorFrame
                    };
                    return Err(RequestError::Conflict(Opt::SensorPoseTopic, other));
                }
                (None, None, _) if self.sensor_pose_topic.is_some() => BagSensor::PoseTopic {
                    topic: self.sensor_pose_topic.clone().unwrap_or_default(),
                },
                (Some(_), Some(_), _) => return Err(RequestError::Conflict(Opt::ImageTopic, Opt::SensorFrame)),
                (Some(topic), None, _) => BagSensor::Pictures {
                    image_topic: topic.clone(),
                    camera_info_topic: self.camera_info_topic.clone(),
                    camera: self.camera,
                    target: self.target.clone().ok_or(RequestError::Missing(
                        Opt::Target,
                        "it poses the pictures of the image topic",
                    ))?,
                },
                (None, Some(s), Some(t)) => BagSensor::Tracker {
                    sensor_frame: s.clone(),
                    tracked_frame: t.clone(),
                },
                (None, Some(_), None) => {
                    return Err(RequestError::Missing(
                        Opt::TrackedFrame,
                        "the tracker's target frame, with the sensor frame",
                    ));
                }
                (None, None, _) => {
                    return Err(RequestError::Missing(
                        Opt::ImageTopic,
                        "the sensor: an image topic (with the target), a tracker's sensor and tracked frames, or its pose topic",
                    ));
                }
            }
        };
        let frame = |v: &Option<String>, o: Opt, why: &'static str| -> Result<String, RequestError> {
            match v {
                Some(f) if !f.trim().is_empty() => Ok(f.clone()),
                _ if streams || self.robot_pose_topic.is_some() => Ok(String::new()),
                _ => Err(RequestError::Missing(o, why)),
            }
        };
        Ok(BagRequest {
            base_frame: frame(&self.base_frame, Opt::BaseFrame, "the frame the robot's poses are in")?,
            gripper_frame: frame(
                &self.gripper_frame,
                Opt::GripperFrame,
                "the frame the robot's poses are of",
            )?,
            sensor,
            setup: self.setup.unwrap_or(Setup::EyeInHand),
            time_offset_s,
            max_offset_s,
            all_frames: self.all_frames,
            stillness,
            robot_pose_topic: self.robot_pose_topic.clone(),
            joints: match (&self.joint_states, &self.chain) {
                (Some(topic), chain) => Some(JointSource {
                    topic: topic.clone(),
                    chain: chain.clone(),
                }),
                (None, Some(_)) => {
                    return Err(RequestError::Missing(
                        Opt::JointStates,
                        "the kinematics turn the robot's joint states into poses: name their topic",
                    ));
                }
                (None, None) => None,
            },
        })
    }
}

/// Where a recording is read from.
#[derive(Debug, Clone, Copy)]
pub enum Recording<'a> {
    /// A bag: a file, or a rosbag2 folder.
    Bag(&'a Path),
    /// Two timestamped CSV streams.
    Streams {
        /// The robot's poses.
        robot: &'a Path,
        /// The sensor's poses.
        sensor: &'a Path,
    },
}

/// Where a recording's stations go.
#[derive(Debug, Clone, Copy, Default)]
pub struct Destination<'a> {
    /// The folder for `stations.csv`, the pictures (`frameNNNNNN.png`) and `camera.yaml`.
    pub folder: Option<&'a Path>,
    /// Replace what is there.
    pub replace: bool,
    /// Keep the kept pictures in memory as well.
    pub keep_pictures: bool,
}

/// A recording read into stations.
pub struct Extracted {
    /// The stations and what was found.
    pub found: BagStations,
    /// The report (`handeye bag`'s output).
    pub report: RecordingReport,
    /// The kept pictures, by station, when asked to keep them.
    pub pictures: Vec<Picture>,
    /// The stations file written, if any.
    pub stations_file: Option<PathBuf>,
    /// The camera file written (from the recording's camera_info), if any.
    pub camera_file: Option<PathBuf>,
}

/// What a bag holds, to find the right names in it: its topics, span and tf tree (as
/// `stations_from_bag` reads each transform).
pub fn list_recording(path: &std::path::Path) -> Result<handeye_io::RecordingListing, BagError> {
    let bag = Bag::open(path)?;
    let (tree, end) = handeye_vision::bag::listing_tree(&bag)?;
    Ok(handeye_io::RecordingListing::new(
        &path.display().to_string(),
        bag.format().name(),
        bag.files(),
        &end.topics,
        &tree,
        end.damage.as_ref(),
    ))
}

/// Why a recording was not read into stations.
#[derive(Debug, thiserror::Error)]
pub enum ExtractError {
    /// The bag (or a picture in it).
    #[error(transparent)]
    Bag(#[from] BagError),
    /// A stream.
    #[error(transparent)]
    Stream(#[from] InputError),
    /// An output.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl ExtractError {
    /// Its class (exit status, exception).
    pub fn class(&self) -> ErrorClass {
        match self {
            ExtractError::Bag(_) => ErrorClass::Input,
            ExtractError::Stream(e) => class_of_input(e),
            ExtractError::Output(OutputError::LinkedFolder(_)) => ErrorClass::Usage,
            ExtractError::Output(_) => ErrorClass::Failure,
        }
    }
}

/// A kept picture's file name in the output folder.
pub fn picture_name(index: usize) -> String {
    format!("frame{:06}.png", index + 1)
}

/// Reads a recording into stations as `request` says, writing them (and the pictures and the
/// recording's camera) into the destination's folder: the one path of `handeye bag` and
/// `handeye.read_bag`.
pub fn extract(recording: Recording, request: &BagRequest, to: &Destination) -> Result<Extracted, ExtractError> {
    let camera_given = matches!(request.sensor, BagSensor::Pictures { camera: Some(_), .. });
    let stations_path = to.folder.map(|d| d.join("stations.csv"));
    if let Some(d) = to.folder {
        handeye_io::output_folder(d)?;
    }
    if let Some(p) = &stations_path {
        handeye_io::refuse_overwrite(p, to.replace)?;
    }
    // camera.yaml is written last, from camera_info: refused before any picture is written.
    if let (Some(d), BagSensor::Pictures { camera: None, .. }) = (to.folder, &request.sensor) {
        handeye_io::refuse_overwrite(&d.join("camera.yaml"), to.replace)?;
    }
    let mut pictures = Vec::new();
    let (found, name, format) = match recording {
        Recording::Streams { robot, sensor } => {
            let robot_samples = read_pose_stream(robot, StreamSide::Robot)?;
            let sensor_samples = read_pose_stream(sensor, StreamSide::Sensor)?;
            let mut track = PoseTrack::new();
            for (t, p) in robot_samples {
                // Stamps were checked to increase as they were read.
                let _ = track.push(t, p);
            }
            (
                stations_from_streams(&track, &sensor_samples, request),
                robot.display().to_string(),
                "CSV streams".to_string(),
            )
        }
        Recording::Bag(path) => {
            let bag = Bag::open(path)?;
            // A picture that cannot be written stops the reading; its error is kept whole, so
            // that a front end can say how to replace what is there.
            let mut unwritten: Option<OutputError> = None;
            let found = stations_from_bag(&bag, request, &mut |station, picture| {
                if let Some(d) = to.folder {
                    let png = picture.to_png().map_err(|e| BagError {
                        file: d.display().to_string(),
                        place: None,
                        what: e.to_string(),
                    })?;
                    let target = d.join(picture_name(station.index));
                    if let Err(e) = handeye_io::refuse_overwrite(&target, to.replace)
                        .and_then(|_| handeye_io::write_new(&target, &png, to.replace))
                    {
                        let what = e.to_string();
                        unwritten = Some(e);
                        return Err(BagError {
                            file: target.display().to_string(),
                            place: None,
                            what,
                        });
                    }
                }
                if to.keep_pictures {
                    pictures.push(picture.clone());
                }
                Ok(())
            });
            let found = found.map_err(|e| unwritten.map_or(ExtractError::Bag(e), ExtractError::Output))?;
            (found, path.display().to_string(), bag.format().name().to_string())
        }
    };
    let with_pictures = found.camera.is_some();
    if let Some(p) = &stations_path {
        handeye_io::write_new(p, stations_file(&found, with_pictures).as_bytes(), to.replace)?;
    }
    let camera_file = match (to.folder, &found.camera) {
        (Some(d), Some(camera)) if !camera_given => {
            let path = d.join("camera.yaml");
            let text = handeye_vision::write_camera(
                camera,
                handeye_vision::CameraFormat::Ros,
                &handeye_vision::CameraNotes {
                    sigma: &[0.0; 9],
                    rms: 0.0,
                    views: &[],
                },
            );
            // The notes of an estimated camera do not apply to one read from camera_info.
            let text: String = text
                .lines()
                .filter(|l| !l.starts_with('#'))
                .map(|l| format!("{l}\n"))
                .collect();
            handeye_io::refuse_overwrite(&path, to.replace)?;
            handeye_io::write_new(&path, text.as_bytes(), to.replace)?;
            Some(path)
        }
        _ => None,
    };
    let written = to.folder.is_some() && with_pictures;
    let report = found.report(
        &name,
        &format,
        request,
        &|s| written.then(|| picture_name(s.index)),
        (
            stations_path.as_ref().map(|p| p.display().to_string()),
            camera_file.as_ref().map(|p| p.display().to_string()),
        ),
    );
    Ok(Extracted {
        found,
        report,
        pictures,
        stations_file: stations_path,
        camera_file,
    })
}

/// The station file: pictures (robot poses and `image`) for `solve --target`, or the core layout.
fn stations_file(found: &BagStations, pictures: bool) -> String {
    if pictures {
        let names: Vec<String> = found.stations.iter().map(|s| picture_name(s.index)).collect();
        handeye_io::picture_stations_csv(
            found
                .stations
                .iter()
                .zip(&names)
                .map(|(s, name)| handeye_io::PictureRow {
                    base_t_gripper: &s.base_T_gripper,
                    sensor_t_target: None,
                    image: name,
                }),
        )
    } else {
        let stations: Vec<handeye::Station> = found
            .stations
            .iter()
            .filter_map(|s| {
                Some(handeye::Station {
                    base_T_gripper: s.base_T_gripper,
                    sensor_T_target: s.sensor_T_target?,
                })
            })
            .collect();
        handeye_io::stations_csv(&stations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bag_needs_its_frames_and_one_sensor() {
        let target: Target = "chessboard:9x6:0.025".parse().unwrap();
        let mut o = BagOptions {
            base_frame: Some("base_link".into()),
            gripper_frame: Some("tool0".into()),
            ..BagOptions::default()
        };
        assert!(matches!(
            o.request(false),
            Err(RequestError::Missing(Opt::ImageTopic, _))
        ));
        o.image_topic = Some("/camera/image_raw".into());
        assert!(matches!(o.request(false), Err(RequestError::Missing(Opt::Target, _))));
        o.target = Some(target);
        let r = o.request(false).unwrap();
        assert_eq!(r.stillness.half_window_ns, 50_000_000);
        assert!((r.stillness.max_speed_m_s - 1e-3).abs() < 1e-15);
        o.sensor_frame = Some("tracker".into());
        assert!(matches!(
            o.request(false),
            Err(RequestError::Conflict(Opt::ImageTopic, Opt::SensorFrame))
        ));
        o.sensor_frame = None;
        o.time_offset_s = Some(-61.0);
        assert!(matches!(
            o.request(false),
            Err(RequestError::Value {
                option: Opt::TimeOffset,
                ..
            })
        ));
        o.time_offset_s = Some(-0.04);
        assert_eq!(o.request(false).unwrap().time_offset_s, Some(-0.04));
        assert!(matches!(
            o.request(true),
            Err(RequestError::Conflict(Opt::RobotStream, Opt::ImageTopic))
        ));
        o.gripper_frame = None;
        assert!(matches!(
            o.request(false),
            Err(RequestError::Missing(Opt::GripperFrame, _))
        ));
    }
}
