//! What every storage hands on: a message as stored ([`Source`]), decoded on demand; the topics
//! seen; and the one error type, `FILE:PLACE: what`.

use super::messages::{CameraInfoMsg, ImageMsg, JointStateMsg, TransformMsg};
use super::wire::Encoding;
use std::collections::HashMap;
use std::fmt;

/// The largest record (or decompressed chunk) read: far beyond a 4K picture, far below the memory.
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// A bag that cannot be read, or a message in it that cannot be decoded: `FILE:PLACE: what`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct BagError {
    /// The file.
    pub file: String,
    /// Where in it: `byte N` (MCAP, ROS 1), `message N` (sqlite3), with the topic and stamp once
    /// a message is at fault.
    pub place: Option<String>,
    /// What is wrong.
    pub what: String,
}

impl fmt::Display for BagError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.place {
            Some(p) => write!(f, "{}:{}: {}", self.file, p, self.what),
            None => write!(f, "{}: {}", self.file, self.what),
        }
    }
}

impl BagError {
    pub(crate) fn whole(file: &str, what: String) -> Self {
        BagError {
            file: file.to_string(),
            place: None,
            what,
        }
    }

    pub(crate) fn at(file: &str, byte: u64, what: String) -> Self {
        BagError {
            file: file.to_string(),
            place: Some(format!("byte {byte}")),
            what,
        }
    }
}

/// Where a file stopped being readable: what was read before it stands.
pub type Damage = BagError;

impl Damage {
    pub(crate) fn new(file: &str, byte: u64, what: &str) -> Self {
        BagError::at(file, byte, what.to_string())
    }
}

/// A name from the file, bounded for a message.
/// A bag file opened for reading from the front, with its length.
pub(crate) fn open_file(
    file: &str,
    path: &std::path::Path,
) -> Result<(std::io::BufReader<std::fs::File>, u64), BagError> {
    let handle = std::fs::File::open(path).map_err(|e| BagError::whole(file, format!("cannot read: {e}")))?;
    let len = handle.metadata().map(|m| m.len()).unwrap_or(0);
    Ok((std::io::BufReader::with_capacity(1 << 16, handle), len))
}

/// A chunk of `compressed` bytes read through its `decoder`, refused beyond MAX_RECORD_BYTES or
/// other than the `size` it declares. What it declares is reserved only up to a plausible ratio to
/// what it holds (the rest grows as it comes), and no more than it declares is decompressed.
pub(crate) fn inflate(
    name: &str,
    compressed: usize,
    size: u64,
    decoder: impl std::io::Read,
) -> Result<Vec<u8>, String> {
    if size > MAX_RECORD_BYTES {
        return Err(format!(
            "a chunk of {size} bytes uncompressed, more than the {MAX_RECORD_BYTES} read"
        ));
    }
    let mut out = Vec::with_capacity((size as usize).min(compressed.saturating_mul(16)));
    std::io::Read::read_to_end(&mut std::io::Read::take(decoder, size + 1), &mut out)
        .map_err(|e| format!("{name}: {e}"))?;
    if out.len() as u64 != size {
        return Err(format!(
            "the chunk decompresses to {} bytes, not the {size} it declares",
            out.len()
        ));
    }
    Ok(out)
}

pub(crate) fn bounded_name(name: &str) -> String {
    crate::bounded(&name.escape_debug().to_string(), 60).into_owned()
}

/// One topic of a bag, as [`ReadEnd`](super::ReadEnd) sums it up.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicSummary {
    /// The topic.
    pub name: String,
    /// Its type, ROS 2's spelling (`sensor_msgs/msg/Image`).
    pub msg_type: String,
    /// How many messages it has.
    pub count: u64,
    /// Log time of the first and last, nanoseconds (0 without messages).
    pub first_ns: i64,
    /// See `first_ns`.
    pub last_ns: i64,
}

/// The topics seen while reading.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Found {
    pub(crate) topics: Vec<TopicSummary>,
    index: HashMap<String, usize>,
}

impl Found {
    fn entry(&mut self, name: &str, msg_type: &str) -> &mut TopicSummary {
        let i = *self.index.entry(name.to_string()).or_insert_with(|| {
            self.topics.push(TopicSummary {
                name: name.to_string(),
                msg_type: msg_type.to_string(),
                count: 0,
                first_ns: 0,
                last_ns: 0,
            });
            self.topics.len() - 1
        });
        &mut self.topics[i]
    }

    pub(crate) fn topic(&mut self, name: &str, msg_type: &str) {
        self.entry(name, msg_type);
    }

    pub(crate) fn message(&mut self, name: &str, log_time_ns: i64) {
        let t = self.entry(name, "");
        if t.count == 0 {
            t.first_ns = log_time_ns;
            t.last_ns = log_time_ns;
        }
        t.count += 1;
        t.first_ns = t.first_ns.min(log_time_ns);
        t.last_ns = t.last_ns.max(log_time_ns);
    }

    pub(crate) fn span(&mut self, name: &str, count: u64, first_ns: i64, last_ns: i64) {
        let t = self.entry(name, "");
        t.count = count;
        t.first_ns = first_ns;
        t.last_ns = last_ns;
    }

    pub(crate) fn merge(&mut self, other: Found) {
        for t in other.topics {
            let e = self.entry(&t.name, &t.msg_type);
            if e.count == 0 {
                e.first_ns = t.first_ns;
                e.last_ns = t.last_ns;
            } else if t.count > 0 {
                e.first_ns = e.first_ns.min(t.first_ns);
                e.last_ns = e.last_ns.max(t.last_ns);
            }
            e.count += t.count;
        }
    }
}

/// One message as stored: decoded on demand.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    /// Its topic.
    pub topic: &'a str,
    /// Its type, ROS 2's spelling.
    pub msg_type: &'a str,
    /// Its serialisation.
    pub encoding: Encoding,
    /// When the recorder logged it, nanoseconds.
    pub log_time_ns: i64,
    /// Its bytes.
    pub data: &'a [u8],
    /// Where it is in the file (`byte N`, `message N`).
    pub place: String,
}

impl Source<'_> {
    fn fail(&self, file: &str, what: String) -> BagError {
        BagError {
            file: file.to_string(),
            place: Some(self.place.clone()),
            what: format!(
                "{} on {} (logged at {}): {what}",
                bounded_name(self.msg_type),
                bounded_name(self.topic),
                seconds(self.log_time_ns)
            ),
        }
    }

    fn decoded<T>(&self, file: &str, r: Result<T, super::wire::WireError>) -> Result<T, BagError> {
        r.map_err(|e| self.fail(file, e.0))
    }

    /// The transforms of a `TFMessage`, a `TransformStamped`, or a `PoseStamped` (as the pose of
    /// `pose_child` in its header's frame).
    pub fn transforms(&self, file: &str, pose_child: &str) -> Result<Vec<TransformMsg>, BagError> {
        match self.msg_type {
            super::messages::TF_MESSAGE => self.decoded(file, super::messages::decode_tf(self.data, self.encoding)),
            super::messages::TRANSFORM_STAMPED => self
                .decoded(file, super::messages::decode_transform(self.data, self.encoding))
                .map(|t| vec![t]),
            super::messages::POSE_STAMPED => self
                .decoded(file, super::messages::decode_pose(self.data, self.encoding, pose_child))
                .map(|t| vec![t]),
            other => Err(self.fail(file, format!("not a transform message ({})", bounded_name(other)))),
        }
    }

    /// The header's stamp and frame, without decoding the rest.
    pub fn header(&self, file: &str) -> Result<(i64, String), BagError> {
        self.decoded(file, super::messages::decode_header(self.data, self.encoding))
    }

    /// An `Image` or `CompressedImage`.
    pub fn image(&self, file: &str) -> Result<ImageMsg, BagError> {
        match self.msg_type {
            super::messages::IMAGE => {
                self.decoded(file, super::messages::decode_image(self.data, self.encoding, false))
            }
            super::messages::COMPRESSED_IMAGE => {
                self.decoded(file, super::messages::decode_image(self.data, self.encoding, true))
            }
            other => Err(self.fail(file, format!("not an image message ({})", bounded_name(other)))),
        }
    }

    /// A `CameraInfo`.
    pub fn camera_info(&self, file: &str) -> Result<CameraInfoMsg, BagError> {
        self.decoded(file, super::messages::decode_camera_info(self.data, self.encoding))
    }

    /// A `JointState`.
    pub fn joint_state(&self, file: &str) -> Result<JointStateMsg, BagError> {
        self.decoded(file, super::messages::decode_joint_state(self.data, self.encoding))
    }

    /// A `String`'s text.
    pub fn text(&self, file: &str) -> Result<String, BagError> {
        self.decoded(file, super::messages::decode_string(self.data, self.encoding))
    }
}

/// Seconds with nanoseconds, as a stamp is shown.
pub fn seconds(ns: i64) -> String {
    format!("{}.{:09} s", ns.div_euclid(1_000_000_000), ns.rem_euclid(1_000_000_000))
}

/// What a visitor is handed, one message at a time.
pub type Visit<'a> = dyn FnMut(Source) -> Result<(), BagError> + 'a;
