//! Recordings as ROS writes them, read without ROS: rosbag2 folders (MCAP or sqlite3 files with
//! their `metadata.yaml`), single `.mcap` / `.db3` files and ROS 1 `.bag` files.
//!
//! [`Bag::open`] finds the storage; [`Bag::read`] streams the messages of the topics asked for, in
//! the order they were logged, to a visitor that decodes what it needs ([`Source::transforms`],
//! [`Source::image`], …); nothing but the record at hand is held. A file cut short is read up to
//! the damage, which the [`ReadEnd`] names. [`BagWriter`] writes all three formats (the project's
//! own bags, for its tests and simulated recordings).

mod listing;
mod mcap;
pub mod messages;
mod ros1;
mod source;
mod sqlite;
mod stream;
mod wire;

pub use messages::{CameraInfoMsg, ImageMsg, JointStateMsg, Pixels, TransformMsg};
pub use source::{BagError, Damage, MAX_RECORD_BYTES, Source, TopicSummary, Visit, seconds};
use source::{Found, bounded_name};
pub use stream::{StreamSide, read_pose_stream};
pub use wire::Encoding;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// How a bag is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BagFormat {
    /// MCAP (rosbag2's default since Iron).
    Mcap,
    /// rosbag2's sqlite3 (`.db3`).
    Sqlite3,
    /// A ROS 1 `.bag`.
    Ros1,
}

impl BagFormat {
    /// As `--list` names it.
    pub fn name(self) -> &'static str {
        match self {
            BagFormat::Mcap => "rosbag2 (MCAP)",
            BagFormat::Sqlite3 => "rosbag2 (sqlite3)",
            BagFormat::Ros1 => "ROS 1 bag",
        }
    }
}

/// A recording: its files (a rosbag2 folder may split into several) and their format.
#[derive(Debug, Clone)]
pub struct Bag {
    files: Vec<PathBuf>,
    format: BagFormat,
}

/// What reading a bag found.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadEnd {
    /// Every topic of the bag (those read or not), with counts and spans where they were read
    /// (sqlite3 counts them all without reading).
    pub topics: Vec<TopicSummary>,
    /// Where a file was cut short or damaged: what came before was read.
    pub damage: Option<Damage>,
}

fn format_of(file: &Path) -> Result<BagFormat, BagError> {
    let name = file.display().to_string();
    let mut head = [0u8; 16];
    let n = std::fs::File::open(file)
        .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
        .map_err(|e| BagError::whole(&name, format!("cannot read: {e}")))?;
    let head = &head[..n];
    if head.starts_with(mcap::MAGIC) {
        Ok(BagFormat::Mcap)
    } else if head.starts_with(ros1::MAGIC) {
        Ok(BagFormat::Ros1)
    } else if head.starts_with(sqlite::MAGIC) {
        Ok(BagFormat::Sqlite3)
    } else if head.starts_with(&[0x28, 0xb5, 0x2f, 0xfd]) {
        Err(BagError::whole(
            &name,
            "a zstd-compressed file (rosbag2's file compression), not read as it is: `zstd -d` it first".into(),
        ))
    } else if head.starts_with(b"#ROSBAG V") {
        Err(BagError::whole(
            &name,
            "a ROS bag of a format before 2.0; `rosbag reindex` or `rosbag fix` it".into(),
        ))
    } else {
        Err(BagError::whole(
            &name,
            "not a bag: neither MCAP, rosbag2 sqlite3 nor a ROS 1 bag (by its first bytes)".into(),
        ))
    }
}

impl Bag {
    /// The recording at `path`: a rosbag2 folder (its `metadata.yaml` names the files), or one
    /// `.mcap`, `.db3` or `.bag` file, told by its first bytes.
    pub fn open(path: &Path) -> Result<Bag, BagError> {
        let name = path.display().to_string();
        let meta = std::fs::metadata(path).map_err(|e| BagError::whole(&name, format!("cannot read: {e}")))?;
        let files = if meta.is_dir() {
            folder_files(path)?
        } else if meta.is_file() {
            vec![path.to_path_buf()]
        } else {
            return Err(BagError::whole(&name, "not a file or a folder".into()));
        };
        let format = format_of(&files[0])?;
        for f in &files[1..] {
            if format_of(f)? != format {
                return Err(BagError::whole(
                    &f.display().to_string(),
                    format!("not {} like the first file", format.name()),
                ));
            }
        }
        Ok(Bag { files, format })
    }

    /// Its format.
    pub fn format(&self) -> BagFormat {
        self.format
    }

    /// Its files, in order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }

    /// Streams the messages of the topics `wanted` takes (by name) to `visit`, in log order within
    /// each file; a visitor's error stops the reading and is returned.
    pub fn read(&self, wanted: &dyn Fn(&str) -> bool, visit: &mut Visit) -> Result<ReadEnd, BagError> {
        let mut all = Found::default();
        for path in &self.files {
            let file = path.display().to_string();
            let mut filtered = |s: Source| if wanted(s.topic) { visit(s) } else { Ok(()) };
            let (found, damage) = match self.format {
                BagFormat::Mcap => mcap::read(&file, path, &mut filtered)?,
                BagFormat::Ros1 => ros1::read(&file, path, &mut filtered)?,
                BagFormat::Sqlite3 => sqlite::read(&file, path, wanted, &mut filtered)?,
            };
            all.merge(found);
            if damage.is_some() {
                return Ok(ReadEnd {
                    topics: all.topics,
                    damage,
                });
            }
        }
        Ok(ReadEnd {
            topics: all.topics,
            damage: None,
        })
    }
}

/// A rosbag2 folder's files: those `metadata.yaml` lists, else every `.mcap` / `.db3` in it.
fn folder_files(dir: &Path) -> Result<Vec<PathBuf>, BagError> {
    let metadata = dir.join("metadata.yaml");
    let name = metadata.display().to_string();
    if metadata.is_file() {
        let text = crate::read_input_text(&metadata, crate::InputKind::Calibration)
            .map_err(|e| BagError::whole(&name, e.to_string()))?;
        let doc: yaml_serde::Value =
            yaml_serde::from_str(&text).map_err(|e| BagError::whole(&name, format!("not YAML: {e}")))?;
        let paths = doc
            .get("rosbag2_bagfile_information")
            .and_then(|i| i.get("relative_file_paths"))
            .and_then(|p| p.as_sequence())
            .ok_or_else(|| BagError::whole(&name, "no rosbag2_bagfile_information.relative_file_paths".into()))?;
        let mut files = Vec::new();
        for p in paths {
            let p = p
                .as_str()
                .ok_or_else(|| BagError::whole(&name, "a relative file path that is not text".into()))?;
            let rel = Path::new(p);
            if rel.is_absolute() || rel.components().any(|c| matches!(c, std::path::Component::ParentDir)) {
                return Err(BagError::whole(
                    &name,
                    format!("the file path '{}' leaves the bag's folder", bounded_name(p)),
                ));
            }
            let f = dir.join(rel);
            if !f.is_file() {
                return Err(BagError::whole(
                    &name,
                    format!("names '{}', which is not in the folder", bounded_name(p)),
                ));
            }
            files.push(f);
        }
        if !files.is_empty() {
            return Ok(files);
        }
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| BagError::whole(&dir.display().to_string(), format!("cannot read: {e}")))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && matches!(p.extension().and_then(|e| e.to_str()), Some("mcap" | "db3")))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(BagError::whole(
            &dir.display().to_string(),
            "a folder with no metadata.yaml, .mcap or .db3 file: not a rosbag2 bag".into(),
        ));
    }
    Ok(files)
}

enum Sink {
    Mcap(mcap::McapWriter),
    Ros1(ros1::Ros1Writer),
    Sqlite(sqlite::SqliteWriter),
}

/// Writes a bag in any of the three formats: topics first, then messages in log order.
pub struct BagWriter {
    sink: Sink,
    topics: HashMap<String, u16>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> BagError + '_ {
    move |e| BagError::whole(&path.display().to_string(), format!("cannot write: {e}"))
}

impl BagWriter {
    /// A new bag at `path` (a file, which must not exist yet; for sqlite3 the `.db3` file).
    pub fn create(path: &Path, format: BagFormat) -> Result<Self, BagError> {
        let name = path.display().to_string();
        let new_file = || {
            std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(path)
                .map_err(io(path))
        };
        let sink = match format {
            BagFormat::Mcap => Sink::Mcap(mcap::McapWriter::create(new_file()?, Encoding::Cdr).map_err(io(path))?),
            BagFormat::Ros1 => Sink::Ros1(ros1::Ros1Writer::create(new_file()?).map_err(io(path))?),
            BagFormat::Sqlite3 => {
                if path.exists() {
                    return Err(BagError::whole(&name, "already exists".into()));
                }
                Sink::Sqlite(sqlite::SqliteWriter::create(path).map_err(|e| BagError::whole(&name, e.to_string()))?)
            }
        };
        Ok(BagWriter {
            sink,
            topics: HashMap::new(),
        })
    }

    /// The serialisation its messages are in.
    pub fn encoding(&self) -> Encoding {
        match self.sink {
            Sink::Ros1(_) => Encoding::Ros1,
            _ => Encoding::Cdr,
        }
    }

    /// Declares a topic of a type (either spelling).
    pub fn topic(&mut self, name: &str, msg_type: &str) -> Result<(), BagError> {
        let id = u16::try_from(self.topics.len() + 1).map_err(|_| BagError::whole("bag", "too many topics".into()))?;
        let msg_type = messages::ros2_type(msg_type);
        match &mut self.sink {
            Sink::Mcap(w) => w.channel(id, name, &msg_type),
            Sink::Ros1(w) => w.channel(id, name, &msg_type),
            Sink::Sqlite(w) => w
                .channel(id, name, &msg_type)
                .map_err(|e| BagError::whole("bag", e.to_string()))?,
        }
        self.topics.insert(name.to_string(), id);
        Ok(())
    }

    /// One message's bytes, serialised as [`BagWriter::encoding`] says.
    pub fn write(&mut self, topic: &str, log_time_ns: i64, data: &[u8]) -> Result<(), BagError> {
        let fail = |what: String| BagError::whole("bag", what);
        let id = *self
            .topics
            .get(topic)
            .ok_or_else(|| fail(format!("topic {} was not declared", bounded_name(topic))))?;
        let t = u64::try_from(log_time_ns).map_err(|_| fail("a log time before 1970".into()))?;
        match &mut self.sink {
            Sink::Mcap(w) => w.message(id, t, data).map_err(|e| fail(e.to_string())),
            Sink::Ros1(w) => w.message(id, t, data).map_err(|e| fail(e.to_string())),
            Sink::Sqlite(w) => w.message(id, log_time_ns, data).map_err(|e| fail(e.to_string())),
        }
    }

    /// Closes the bag (its index, footer or transaction).
    pub fn finish(self) -> Result<(), BagError> {
        let fail = |e: String| BagError::whole("bag", e);
        match self.sink {
            Sink::Mcap(w) => w.finish().map_err(|e| fail(e.to_string())),
            Sink::Ros1(w) => w.finish().map_err(|e| fail(e.to_string())),
            Sink::Sqlite(w) => w.finish().map_err(|e| fail(e.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(path: &Path, format: BagFormat) {
        let mut w = BagWriter::create(path, format).unwrap();
        let enc = w.encoding();
        w.topic("/tf", "tf2_msgs/TFMessage").unwrap();
        w.topic("/camera/image_raw", "sensor_msgs/Image").unwrap();
        for i in 0..3000i64 {
            let t = TransformMsg {
                stamp_ns: 1_000_000_000 + i * 2_000_000,
                parent: "base_link".into(),
                child: "tool0".into(),
                translation: [i as f64 * 1e-3, 0.0, 0.5],
                rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
            };
            w.write("/tf", t.stamp_ns, &messages::encode_tf(&[t], enc)).unwrap();
            if i % 100 == 0 {
                let image = ImageMsg {
                    stamp_ns: 1_000_000_000 + i * 2_000_000,
                    frame: "camera".into(),
                    pixels: Pixels::Raw {
                        width: 640,
                        height: 480,
                        encoding: "mono8".into(),
                        big_endian: false,
                        step: 640,
                        data: vec![(i / 100) as u8; 640 * 480],
                    },
                };
                w.write(
                    "/camera/image_raw",
                    image.stamp_ns,
                    &messages::encode_image(&image, enc),
                )
                .unwrap();
            }
        }
        w.finish().unwrap();
    }

    fn read_back(path: &Path) -> (Vec<f64>, Vec<u8>, ReadEnd) {
        let bag = Bag::open(path).unwrap();
        let (mut xs, mut pixels) = (Vec::new(), Vec::new());
        let end = bag
            .read(&|_| true, &mut |s| {
                if s.topic == "/tf" {
                    xs.extend(s.transforms("bag", "").unwrap().iter().map(|t| t.translation[0]));
                } else if let Pixels::Raw { data, .. } = s.image("bag").unwrap().pixels {
                    pixels.push(data[0]);
                }
                Ok(())
            })
            .unwrap();
        (xs, pixels, end)
    }

    #[test]
    fn every_format_reads_back_what_was_written_in_order() {
        let dir = tempfile::tempdir().unwrap();
        for (format, name) in [
            (BagFormat::Mcap, "a.mcap"),
            (BagFormat::Ros1, "a.bag"),
            (BagFormat::Sqlite3, "a.db3"),
        ] {
            let path = dir.path().join(name);
            write(&path, format);
            let bag = Bag::open(&path).unwrap();
            assert_eq!(bag.format(), format);
            let (xs, pixels, end) = read_back(&path);
            assert_eq!(xs, (0..3000).map(|i| i as f64 * 1e-3).collect::<Vec<_>>(), "{name}");
            assert_eq!(pixels, (0..30).collect::<Vec<u8>>(), "{name}");
            assert_eq!(end.damage, None, "{name}");
            let tf = end.topics.iter().find(|t| t.name == "/tf").unwrap();
            assert_eq!(
                (tf.count, tf.first_ns, tf.last_ns),
                (3000, 1_000_000_000, 1_000_000_000 + 2999 * 2_000_000)
            );
            assert_eq!(tf.msg_type, "tf2_msgs/msg/TFMessage");
        }
    }

    #[test]
    fn a_bag_cut_short_is_read_up_to_the_damage_and_says_where() {
        let dir = tempfile::tempdir().unwrap();
        for (format, name) in [(BagFormat::Mcap, "a.mcap"), (BagFormat::Ros1, "a.bag")] {
            let path = dir.path().join(name);
            write(&path, format);
            let bytes = std::fs::read(&path).unwrap();
            let cut = dir.path().join(format!("cut-{name}"));
            std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
            let (xs, _, end) = read_back(&cut);
            let damage = end.damage.expect("the damage is named");
            assert!(damage.to_string().contains("byte "), "{damage}");
            // Whole chunks before the cut were read, in order, and nothing after it.
            assert!(xs.len() > 1000 && xs.len() < 3000, "{name}: {}", xs.len());
            assert_eq!(xs, (0..xs.len()).map(|i| i as f64 * 1e-3).collect::<Vec<_>>());
        }
    }

    #[test]
    fn what_is_not_a_bag_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.bag");
        std::fs::write(&path, b"hello").unwrap();
        assert!(Bag::open(&path).unwrap_err().to_string().contains("not a bag"));
        // A rosbag2 file compressed whole: its zstd frame's magic.
        let zstd = dir.path().join("x.mcap.zstd");
        std::fs::write(&zstd, [0x28, 0xb5, 0x2f, 0xfd, 0, 0]).unwrap();
        assert!(Bag::open(&zstd).unwrap_err().to_string().contains("`zstd -d` it first"));
        assert!(
            Bag::open(dir.path())
                .unwrap_err()
                .to_string()
                .contains("not a rosbag2 bag")
        );
        std::fs::write(
            dir.path().join("metadata.yaml"),
            "rosbag2_bagfile_information:\n  relative_file_paths: [../x.db3]\n",
        )
        .unwrap();
        assert!(
            Bag::open(dir.path())
                .unwrap_err()
                .to_string()
                .contains("leaves the bag's folder")
        );
    }
}
