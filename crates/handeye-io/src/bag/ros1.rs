//! ROS 1 bags (format 2.0, <http://wiki.ros.org/Bags/Format/2.0>): read as a stream of records
//! from the front, one chunk in memory at a time (chunks uncompressed, `bz2` or `lz4`), and written
//! (uncompressed chunks) for the project's own bags.
//!
//! The `rosbag` crate is not used: it memory-maps the whole file and builds bzip2's and lz4's C
//! sources; the records are simple enough to read here, with pure-Rust `bzip2` and `lz4_flex`.
//!
//! Connection records are read from the index at the end first (where `rosbag` writes all of
//! them), so that a message inside a chunk whose connection record comes later is still known; a
//! bag cut short has no index, and its connections are taken from the chunks as they come.

use super::source::{BagError, Damage, Found, MAX_RECORD_BYTES, Source, Visit, bounded_name, inflate};
use super::wire::Encoding;
use std::collections::HashMap;
use std::io::{Read, Seek, SeekFrom, Write};

/// ROS 1 bag's magic line.
pub(crate) const MAGIC: &[u8; 13] = b"#ROSBAG V2.0\n";

const OP_MESSAGE: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_INDEX: u8 = 0x04;
const OP_CHUNK: u8 = 0x05;
const OP_CHUNK_INFO: u8 = 0x06;
const OP_CONNECTION: u8 = 0x07;

/// A record header's `name=value` fields.
fn fields(bytes: &[u8]) -> Result<HashMap<String, Vec<u8>>, String> {
    let mut out = HashMap::new();
    let mut i = 0usize;
    while i < bytes.len() {
        if bytes.len() - i < 4 {
            return Err("a record header ends inside a field's length".into());
        }
        let n = u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]) as usize;
        i += 4;
        if n > bytes.len() - i {
            return Err(format!("a header field of {n} bytes runs past its header"));
        }
        let field = &bytes[i..i + n];
        i += n;
        let eq = field
            .iter()
            .position(|&b| b == b'=')
            .ok_or("a header field without '='")?;
        out.insert(
            String::from_utf8_lossy(&field[..eq]).into_owned(),
            field[eq + 1..].to_vec(),
        );
    }
    Ok(out)
}

fn u32_field(f: &HashMap<String, Vec<u8>>, name: &str) -> Result<u32, String> {
    match f.get(name) {
        Some(v) if v.len() == 4 => Ok(u32::from_le_bytes([v[0], v[1], v[2], v[3]])),
        _ => Err(format!("a record without a 4-byte '{name}' field")),
    }
}

fn text_field(f: &HashMap<String, Vec<u8>>, name: &str) -> Result<String, String> {
    f.get(name)
        .map(|v| String::from_utf8_lossy(v).into_owned())
        .ok_or_else(|| format!("a record without a '{name}' field"))
}

struct Connection {
    topic: String,
    msg_type: String,
}

/// One record: its header fields and data, read from `r` with the bytes left checked first.
/// A record: its header's fields and its data.
type Record = (HashMap<String, Vec<u8>>, Vec<u8>);

fn next_record(r: &mut impl Read, left: u64) -> Result<Option<Record>, String> {
    let mut n = [0u8; 4];
    match r.read_exact(&mut n) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e.to_string()),
    }
    fn take(r: &mut impl Read, left: u64, n: [u8; 4], what: &str) -> Result<Vec<u8>, String> {
        let n = u64::from(u32::from_le_bytes(n));
        if n > left || n > MAX_RECORD_BYTES {
            return Err(format!(
                "a record's {what} of {n} bytes, but {left} are left (truncated?)"
            ));
        }
        let mut out = vec![0u8; n as usize];
        r.read_exact(&mut out)
            .map_err(|_| format!("the file ends inside a record's {what} (truncated)"))?;
        Ok(out)
    }
    let header = take(r, left.saturating_sub(4), n, "header")?;
    let mut n = [0u8; 4];
    r.read_exact(&mut n)
        .map_err(|_| "the file ends before a record's data (truncated)".to_string())?;
    let data = take(r, left.saturating_sub(8 + header.len() as u64), n, "data")?;
    Ok(Some((fields(&header)?, data)))
}

fn decompress(compression: &str, data: &[u8], size: u32) -> Result<Vec<u8>, String> {
    let size = u64::from(size);
    match compression {
        "none" => Ok(data.to_vec()),
        "bz2" => inflate("bz2", data.len(), size, bzip2::read::BzDecoder::new(data)),
        "lz4" => inflate("lz4", data.len(), size, lz4_flex::frame::FrameDecoder::new(data)),
        other => Err(format!(
            "chunk compression '{}' is not none, bz2 or lz4",
            bounded_name(other)
        )),
    }
}

/// Reads a ROS 1 bag from the front.
pub(crate) fn read(file: &str, path: &std::path::Path, visit: &mut Visit) -> Result<(Found, Option<Damage>), BagError> {
    let (mut r, len) = super::source::open_file(file, path)?;
    let mut magic = [0u8; 13];
    if r.read_exact(&mut magic).is_err() || &magic != MAGIC {
        return Err(BagError::whole(file, "not a ROS 1 bag (no '#ROSBAG V2.0' line)".into()));
    }
    let mut at = 13u64;
    let (header, _) = next_record(&mut r, len - at)
        .map_err(|e| BagError::at(file, at, e))?
        .ok_or_else(|| BagError::at(file, at, "the bag ends before its header".into()))?;
    if header.get("op").map(|v| v.as_slice()) != Some(&[OP_BAG_HEADER]) {
        return Err(BagError::at(file, at, "the first record is not the bag header".into()));
    }
    let index_pos = match header.get("index_pos") {
        Some(v) if v.len() == 8 => {
            let mut a = [0u8; 8];
            a.copy_from_slice(v);
            u64::from_le_bytes(a)
        }
        _ => 0,
    };
    at = r.stream_position().map_err(|e| BagError::at(file, at, e.to_string()))?;
    let data_start = at;
    let mut connections: HashMap<u32, Connection> = HashMap::new();
    let mut found = Found::default();
    let connection =
        |f: &HashMap<String, Vec<u8>>, data: &[u8], found: &mut Found| -> Result<(u32, Connection), String> {
            let id = u32_field(f, "conn")?;
            let topic = text_field(f, "topic")?;
            let inner = fields(data)?;
            let msg_type = super::messages::ros2_type(&text_field(&inner, "type")?);
            found.topic(&topic, &msg_type);
            Ok((id, Connection { topic, msg_type }))
        };
    // The index: every connection, where the bag was closed properly.
    if index_pos > data_start && index_pos < len {
        r.seek(SeekFrom::Start(index_pos))
            .map_err(|e| BagError::at(file, index_pos, e.to_string()))?;
        let mut i = index_pos;
        while let Ok(Some((f, data))) = next_record(&mut r, len - i) {
            if f.get("op").map(|v| v.as_slice()) == Some(&[OP_CONNECTION]) {
                let (id, c) = connection(&f, &data, &mut found).map_err(|e| BagError::at(file, i, e))?;
                connections.insert(id, c);
            }
            i = r.stream_position().map_err(|e| BagError::at(file, i, e.to_string()))?;
        }
        r.seek(SeekFrom::Start(data_start))
            .map_err(|e| BagError::at(file, data_start, e.to_string()))?;
    }
    let end = if index_pos > data_start {
        index_pos.min(len)
    } else {
        len
    };
    let mut handle = |f: &HashMap<String, Vec<u8>>,
                      data: &[u8],
                      at: u64,
                      connections: &mut HashMap<u32, Connection>,
                      found: &mut Found|
     -> Result<(), BagError> {
        match f.get("op").map(|v| v.as_slice()) {
            Some([OP_CONNECTION]) => {
                let (id, c) = connection(f, data, found).map_err(|e| BagError::at(file, at, e))?;
                connections.entry(id).or_insert(c);
            }
            Some([OP_MESSAGE]) => {
                let id = u32_field(f, "conn").map_err(|e| BagError::at(file, at, e))?;
                let time = match f.get("time") {
                    Some(v) if v.len() == 8 => {
                        i64::from(u32::from_le_bytes([v[0], v[1], v[2], v[3]])) * 1_000_000_000
                            + i64::from(u32::from_le_bytes([v[4], v[5], v[6], v[7]]))
                    }
                    _ => {
                        return Err(BagError::at(
                            file,
                            at,
                            "a message without an 8-byte 'time' field".into(),
                        ));
                    }
                };
                let c = connections.get(&id).ok_or_else(|| {
                    BagError::at(
                        file,
                        at,
                        format!("a message on connection {id}, which no connection record names"),
                    )
                })?;
                found.message(&c.topic, time);
                visit(Source {
                    topic: &c.topic,
                    msg_type: &c.msg_type,
                    encoding: Encoding::Ros1,
                    log_time_ns: time,
                    data,
                    place: format!("byte {at}"),
                })?;
            }
            _ => {}
        }
        Ok(())
    };
    while at < end {
        let record = match next_record(&mut r, end - at) {
            Ok(Some(record)) => record,
            Ok(None) => break,
            Err(e) => return Ok((found, Some(Damage::new(file, at, &format!("{e}; read up to here"))))),
        };
        let (f, data) = record;
        match f.get("op").map(|v| v.as_slice()) {
            Some([OP_CHUNK]) => {
                let compression = text_field(&f, "compression").map_err(|e| BagError::at(file, at, e))?;
                let size = u32_field(&f, "size").map_err(|e| BagError::at(file, at, e))?;
                let inner = match decompress(&compression, &data, size) {
                    Ok(inner) => inner,
                    Err(e) => return Ok((found, Some(Damage::new(file, at, &format!("a damaged chunk: {e}"))))),
                };
                let mut c = std::io::Cursor::new(&inner[..]);
                loop {
                    let pos = c.position();
                    match next_record(&mut c, inner.len() as u64 - pos) {
                        Ok(Some((f, data))) => handle(&f, &data, at, &mut connections, &mut found)?,
                        Ok(None) => break,
                        Err(e) => return Ok((found, Some(Damage::new(file, at, &format!("a damaged chunk: {e}"))))),
                    }
                }
            }
            Some([OP_INDEX]) | Some([OP_CHUNK_INFO]) => {}
            _ => handle(&f, &data, at, &mut connections, &mut found)?,
        }
        at = r.stream_position().map_err(|e| BagError::at(file, at, e.to_string()))?;
    }
    if index_pos == 0 {
        return Ok((
            found,
            Some(Damage::new(
                file,
                at,
                "the bag was not closed (no index): read to its end",
            )),
        ));
    }
    Ok((found, None))
}

fn field(out: &mut Vec<u8>, name: &str, value: &[u8]) {
    out.extend_from_slice(&((name.len() + 1 + value.len()) as u32).to_le_bytes());
    out.extend_from_slice(name.as_bytes());
    out.push(b'=');
    out.extend_from_slice(value);
}

fn write_record(out: &mut Vec<u8>, header: &[u8], data: &[u8]) {
    out.extend_from_slice(&(header.len() as u32).to_le_bytes());
    out.extend_from_slice(header);
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
}

/// Writes a ROS 1 bag: the header (padded to 4096 bytes, as `rosbag` does), the messages in
/// uncompressed chunks with each connection's record ahead of its first message, then the
/// connection records again as the index (chunk infos and index records are left out: readers
/// that need them rebuild them, `rosbag reindex`).
pub(crate) struct Ros1Writer {
    out: std::io::BufWriter<std::fs::File>,
    chunk: Vec<u8>,
    connections: Vec<Vec<u8>>,
    written: u64,
}

fn bag_header(index_pos: u64, connections: u32) -> Vec<u8> {
    let mut h = Vec::new();
    field(&mut h, "op", &[OP_BAG_HEADER]);
    field(&mut h, "index_pos", &index_pos.to_le_bytes());
    field(&mut h, "conn_count", &connections.to_le_bytes());
    field(&mut h, "chunk_count", &0u32.to_le_bytes());
    let pad = 4096 - 4 - h.len() - 4;
    let mut out = Vec::new();
    write_record(&mut out, &h, &vec![b' '; pad]);
    out
}

impl Ros1Writer {
    pub(crate) fn create(file: std::fs::File) -> std::io::Result<Self> {
        let mut out = std::io::BufWriter::new(file);
        out.write_all(MAGIC)?;
        out.write_all(&bag_header(0, 0))?;
        Ok(Ros1Writer {
            out,
            chunk: Vec::new(),
            connections: Vec::new(),
            written: (MAGIC.len() + 4096) as u64,
        })
    }

    pub(crate) fn channel(&mut self, id: u16, topic: &str, msg_type: &str) {
        let mut h = Vec::new();
        field(&mut h, "op", &[OP_CONNECTION]);
        field(&mut h, "conn", &u32::from(id).to_le_bytes());
        field(&mut h, "topic", topic.as_bytes());
        let mut d = Vec::new();
        field(&mut d, "topic", topic.as_bytes());
        field(&mut d, "type", super::messages::ros1_type(msg_type).as_bytes());
        field(&mut d, "md5sum", b"*");
        field(&mut d, "message_definition", b"");
        let mut rec = Vec::new();
        write_record(&mut rec, &h, &d);
        self.chunk.extend_from_slice(&rec);
        self.connections.push(rec);
    }

    pub(crate) fn message(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> std::io::Result<()> {
        let mut h = Vec::new();
        field(&mut h, "op", &[OP_MESSAGE]);
        field(&mut h, "conn", &u32::from(channel).to_le_bytes());
        let sec = (log_time_ns / 1_000_000_000) as u32;
        let nsec = (log_time_ns % 1_000_000_000) as u32;
        let mut time = sec.to_le_bytes().to_vec();
        time.extend_from_slice(&nsec.to_le_bytes());
        field(&mut h, "time", &time);
        write_record(&mut self.chunk, &h, data);
        if self.chunk.len() > 1 << 20 {
            self.flush_chunk()?;
        }
        Ok(())
    }

    fn flush_chunk(&mut self) -> std::io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let mut h = Vec::new();
        field(&mut h, "op", &[OP_CHUNK]);
        field(&mut h, "compression", b"none");
        field(&mut h, "size", &(self.chunk.len() as u32).to_le_bytes());
        let mut rec = Vec::new();
        write_record(&mut rec, &h, &self.chunk);
        self.out.write_all(&rec)?;
        self.written += rec.len() as u64;
        self.chunk.clear();
        Ok(())
    }

    pub(crate) fn finish(mut self) -> std::io::Result<()> {
        self.flush_chunk()?;
        let index_pos = self.written;
        for c in &self.connections {
            self.out.write_all(c)?;
        }
        let mut file = self.out.into_inner().map_err(|e| e.into_error())?;
        file.seek(SeekFrom::Start(MAGIC.len() as u64))?;
        file.write_all(&bag_header(index_pos, self.connections.len() as u32))?;
        file.flush()
    }
}
