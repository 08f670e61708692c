//! What reading a recording found (`handeye bag`, `handeye.read_bag`): the robot's track, the
//! clock offset, each frame's verdict and the stations written; and its text.

use serde::Serialize;

/// How a recording's clock offset was settled (`given`, `estimated`, `unmeasured` in JSON).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OffsetKind {
    /// The user gave it.
    Given,
    /// Estimated from the motion.
    Estimated,
    /// The motion did not pin it down: 0 is used.
    Unmeasured,
}

/// A recording read into stations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingReport {
    /// The recording (the bag, or the robot's stream).
    pub recording: String,
    /// Its format (`rosbag2 (MCAP)`, `rosbag2 (sqlite3)`, `ROS 1 bag`, `CSV streams`).
    pub format: String,
    /// The robot's frames, `base → gripper` (empty for streams).
    pub robot: String,
    /// How many samples its track has.
    pub robot_samples: usize,
    /// Its first and last stamps, seconds.
    pub robot_span_s: Option<[f64; 2]>,
    /// Where the sensor's poses came from.
    pub sensor: String,
    /// The clock offset used, seconds: robot time = sensor time + offset.
    pub offset_s: f64,
    /// Its 1σ, seconds, when estimated.
    pub offset_sigma_s: Option<f64>,
    /// How the offset was settled.
    pub offset_source: OffsetKind,
    /// The estimate from the angular speeds alone, seconds, before refining with X.
    pub offset_from_speeds_s: Option<f64>,
    /// Whether X refined it.
    pub offset_refined_with_x: bool,
    /// How many sensor samples the estimate rests on.
    pub offset_samples: usize,
    /// Why it was not estimated.
    pub offset_note: Option<String>,
    /// Frames in the sensor's stream.
    pub frames: usize,
    /// Frames kept (one per stop, or every one with all frames).
    pub kept: usize,
    /// Still frames of a stop another frame was kept for.
    pub same_stop: usize,
    /// Frames taken while the robot moved.
    pub moving: usize,
    /// Frames outside the robot's track.
    pub uncovered: usize,
    /// Each frame left out while the robot moved.
    pub left_out: Vec<LeftOutFrame>,
    /// The stations, in time order.
    pub stations: Vec<RecordingStation>,
    /// The station file written.
    pub stations_file: Option<String>,
    /// The camera file written.
    pub camera_file: Option<String>,
    /// Where the recording was damaged: what came before it was read.
    pub damage: Option<String>,
}

/// A frame taken while the robot moved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeftOutFrame {
    /// The frame, 1-based.
    pub frame: usize,
    /// Its stamp, seconds (the sensor's clock).
    pub stamp_s: f64,
    /// The robot's speed then, mm/s.
    pub speed_mm_s: f64,
    /// Its turning speed, degrees/s.
    pub speed_deg_s: f64,
}

/// A station read from the recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingStation {
    /// The frame it came from, 1-based.
    pub frame: usize,
    /// Its stamp, seconds (the sensor's clock).
    pub stamp_s: f64,
    /// Its picture, relative to the station file.
    pub image: Option<String>,
    /// Whether the target was found in it (pictures; always for poses).
    pub target_found: bool,
}

/// The most left-out frames the text lists one by one.
const LISTED: usize = 10;

/// The report as text.
pub fn recording_text(r: &RecordingReport) -> String {
    let mut out = format!("Recording: {} ({})\n", r.recording, r.format);
    if let Some([a, b]) = r.robot_span_s {
        out += &format!(
            "Robot: {}, {} samples from {a:.3} s to {b:.3} s\n",
            r.robot, r.robot_samples
        );
    }
    out += &format!("Sensor: {}\n", r.sensor);
    out += &match (r.offset_source, r.offset_sigma_s) {
        (OffsetKind::Estimated, Some(s)) => format!(
            "Clock offset: {:+.2} ms ± {:.2} ms (estimated from {} sensor samples{}; robot time = sensor time + offset)\n",
            r.offset_s * 1e3,
            s * 1e3,
            r.offset_samples,
            if r.offset_refined_with_x {
                ", refined with X"
            } else {
                ", from the angular speeds"
            }
        ),
        (OffsetKind::Given, _) => format!("Clock offset: {:+.2} ms (given)\n", r.offset_s * 1e3),
        _ => format!(
            "Clock offset: not estimated, {:+.2} ms used: {}\n",
            r.offset_s * 1e3,
            r.offset_note.as_deref().unwrap_or("")
        ),
    };
    out += &format!(
        "Frames: {}; kept {}, {} more at stops already kept, {} taken while the robot moved, {} outside the robot's track\n",
        r.frames, r.kept, r.same_stop, r.moving, r.uncovered
    );
    for f in r.left_out.iter().take(LISTED) {
        out += &format!(
            "  frame {} at {:.3} s left out: the robot moved at {:.1} mm/s, {:.2}°/s\n",
            f.frame, f.stamp_s, f.speed_mm_s, f.speed_deg_s
        );
    }
    if r.left_out.len() > LISTED {
        out += &format!("  … and {} more moving frames\n", r.left_out.len() - LISTED);
    }
    let missing = r.stations.iter().filter(|s| !s.target_found).count();
    if missing > 0 {
        out += &format!("{missing} kept pictures show no target here (solve will say which)\n");
    }
    if let Some(f) = &r.stations_file {
        out += &format!("Wrote {} ({} stations)\n", f, r.stations.len());
    }
    if let Some(f) = &r.camera_file {
        out += &format!("Wrote {f} (the camera, from camera_info)\n");
    }
    if let Some(d) = &r.damage {
        out += &format!("Warning: the recording is damaged; read up to it: {d}\n");
    }
    super::text::printable(&out).into_owned()
}

/// What a recording holds, for finding the right names in it (`handeye bag --list`,
/// `handeye.list_bag`): its files, span, topics and tf tree.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordingListing {
    /// The recording as named.
    pub recording: String,
    /// Its format (`rosbag2 (MCAP)`, `rosbag2 (sqlite3)`, `ROS 1 bag`).
    pub format: String,
    /// Its files.
    pub files: Vec<String>,
    /// The first and last message's log time, seconds.
    pub span_s: Option<[f64; 2]>,
    /// The topics, with their types, counts and rates.
    pub topics: Vec<ListedTopic>,
    /// Every tf edge, by child frame.
    pub tf: Vec<ListedEdge>,
    /// Where the recording was cut short or damaged (what came before was read).
    pub damage: Option<String>,
}

/// One topic of a [`RecordingListing`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ListedTopic {
    /// The topic.
    pub name: String,
    /// Its message type, ROS 2's spelling (`sensor_msgs/msg/Image`).
    #[serde(rename = "type")]
    pub msg_type: String,
    /// How many messages.
    pub messages: u64,
    /// Messages a second over its span, with two or more.
    pub rate_hz: Option<f64>,
}

/// One tf edge of a [`RecordingListing`]: `parent_T_child`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ListedEdge {
    /// The parent frame.
    pub parent: String,
    /// The child frame.
    pub child: String,
    /// From `/tf_static`.
    #[serde(rename = "static")]
    pub is_static: bool,
    /// A dynamic edge's samples (0 for a static one).
    pub samples: usize,
    /// A dynamic edge's first and last stamp, seconds.
    pub span_s: Option<[f64; 2]>,
}

/// The listing as `handeye bag --list` prints it: the tf tree one frame a line, under its parent.
pub fn listing_text(l: &RecordingListing) -> String {
    let mut out = format!("Recording: {} ({})\n", l.recording, l.format);
    for f in &l.files {
        out += &format!("  file {f}\n");
    }
    if let Some([a, b]) = l.span_s {
        out += &format!("Span: {a:.3} s to {b:.3} s ({:.3} s)\n", b - a);
    }
    out += "Topics:\n";
    for t in &l.topics {
        let rate = t.rate_hz.map(|r| format!(", {r:.1} Hz")).unwrap_or_default();
        out += &format!("  {} [{}]: {} messages{rate}\n", t.name, t.msg_type, t.messages);
    }
    out += "tf tree:\n";
    // Children by parent, so that a recording of many frames is listed in n log n, not n².
    let mut below: std::collections::BTreeMap<&str, Vec<&ListedEdge>> = std::collections::BTreeMap::new();
    for e in &l.tf {
        below.entry(e.parent.as_str()).or_default().push(e);
    }
    let children: std::collections::BTreeSet<&str> = l.tf.iter().map(|e| e.child.as_str()).collect();
    // Depth-first from each root; a tree read from a bag has no cycles (a frame has one parent),
    // and the depth is bounded all the same.
    let mut stack: Vec<(&str, Option<&ListedEdge>, usize)> = below
        .keys()
        .rev()
        .filter(|p| !children.contains(*p))
        .map(|r| (*r, None, 0))
        .collect();
    while let Some((frame, edge, depth)) = stack.pop() {
        let what = match edge {
            Some(e) if e.is_static => " (static)".to_string(),
            Some(ListedEdge {
                samples,
                span_s: Some([a, b]),
                ..
            }) => format!(" ({samples} samples, {a:.3} s to {b:.3} s)"),
            _ => String::new(),
        };
        out += &format!("{}{frame}{what}\n", "  ".repeat(depth + 1));
        if depth < 64
            && let Some(next) = below.get(frame)
        {
            stack.extend(next.iter().rev().map(|e| (e.child.as_str(), Some(*e), depth + 1)));
        }
    }
    if let Some(d) = &l.damage {
        out += &format!("Warning: the recording is damaged; read up to it: {d}\n");
    }
    super::text::printable(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(parent: &str, child: &str, samples: usize) -> ListedEdge {
        ListedEdge {
            parent: parent.into(),
            child: child.into(),
            is_static: samples == 0,
            samples,
            span_s: (samples > 0).then_some([1.0, 2.5]),
        }
    }

    #[test]
    fn the_listing_prints_each_frame_under_its_parent() {
        let listing = RecordingListing {
            recording: "rec".into(),
            format: "ROS 1 bag".into(),
            files: vec!["rec.bag".into()],
            span_s: Some([1.0, 2.5]),
            topics: vec![ListedTopic {
                name: "/tf".into(),
                msg_type: "tf2_msgs/msg/TFMessage".into(),
                messages: 4,
                rate_hz: Some(2.0),
            }],
            // By child, as the tree gives them: two roots, a chain under one.
            tf: vec![
                edge("world", "base", 0),
                edge("tracker", "marker", 3),
                edge("tool0", "tcp", 0),
                edge("base", "tool0", 7),
            ],
            damage: None,
        };
        let want = "Recording: rec (ROS 1 bag)\n  file rec.bag\nSpan: 1.000 s to 2.500 s (1.500 s)\nTopics:\n  \
                    /tf [tf2_msgs/msg/TFMessage]: 4 messages, 2.0 Hz\ntf tree:\n  tracker\n    marker (3 samples, \
                    1.000 s to 2.500 s)\n  world\n    base (static)\n      tool0 (7 samples, 1.000 s to 2.500 s)\n        \
                    tcp (static)\n";
        assert_eq!(listing_text(&listing), want);
    }
}
