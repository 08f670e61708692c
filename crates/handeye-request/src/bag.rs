//! A recording's request: which frames, topics and clocks, checked once for both front ends.

use crate::error::{Opt, RequestError};
use crate::quantity::Quantity;
use crate::request::checked;
use handeye::Setup;
use handeye::timeline::{NS, Stillness};
use handeye_vision::bag::{BagRequest, BagSensor};
use handeye_vision::{Camera, Target};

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
        let sensor = if streams {
            for (v, o) in [
                (self.image_topic.is_some(), Opt::ImageTopic),
                (self.sensor_frame.is_some(), Opt::SensorFrame),
                (self.base_frame.is_some(), Opt::BaseFrame),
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
                        "the sensor: an image topic (with the target), or a tracker's sensor and tracked frames",
                    ));
                }
            }
        };
        let frame = |v: &Option<String>, o: Opt, why: &'static str| -> Result<String, RequestError> {
            match v {
                Some(f) if !f.trim().is_empty() => Ok(f.clone()),
                _ if streams => Ok(String::new()),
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
        })
    }
}

/// Seconds as nanoseconds (a stream's stamps).
pub fn nanoseconds(seconds: f64) -> i64 {
    (seconds * NS).round() as i64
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
