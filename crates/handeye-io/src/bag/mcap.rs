//! MCAP (<https://mcap.dev/spec>), rosbag2's default storage since Iron: read as a stream of
//! records from the front, one chunk in memory at a time, and written (uncompressed chunks) for the
//! project's own bags.
//!
//! The `mcap` crate is not used: its readers take the whole file as one slice (or memory-map it),
//! and its compression features build zstd's and lz4's C sources, a minute of the CI's budget; the
//! streaming reader here is a page of code, and decompresses with pure-Rust `ruzstd` and
//! `lz4_flex`.

use super::source::{BagError, Damage, Found, MAX_RECORD_BYTES, Source, Visit, bounded_name, inflate};
use super::wire::Encoding;
use std::collections::HashMap;
use std::io::{Read, Write};

/// MCAP's magic, at both ends of the file.
pub(crate) const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

const OP_HEADER: u8 = 0x01;
const OP_FOOTER: u8 = 0x02;
const OP_SCHEMA: u8 = 0x03;
const OP_CHANNEL: u8 = 0x04;
const OP_MESSAGE: u8 = 0x05;
const OP_CHUNK: u8 = 0x06;
const OP_DATA_END: u8 = 0x0F;

struct Channel {
    topic: String,
    msg_type: String,
    encoding: Option<Encoding>,
}

/// A cursor over one record's content.
struct Fields<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Fields<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "a record's field runs past its end ({n} bytes wanted, {} left)",
                    self.bytes.len() - self.at
                )
            })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }
    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes([self.take(1)?[0], self.take(1)?[0]]))
    }
    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn u64(&mut self) -> Result<u64, String> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(a))
    }
    fn string(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "a record's string is not UTF-8".to_string())
    }
    fn rest(&mut self) -> &'a [u8] {
        let out = &self.bytes[self.at..];
        self.at = self.bytes.len();
        out
    }
}

fn encoding_of(message_encoding: &str) -> Option<Encoding> {
    match message_encoding {
        "cdr" => Some(Encoding::Cdr),
        "ros1" => Some(Encoding::Ros1),
        _ => None,
    }
}

/// Reads the records of `bytes` (the data section or a chunk's content), handing on messages.
struct Records<'v> {
    schemas: HashMap<u16, String>,
    channels: HashMap<u16, Channel>,
    found: Found,
    visit: &'v mut Visit<'v>,
}

impl Records<'_> {
    fn record(&mut self, file: &str, op: u8, content: &[u8], at: u64) -> Result<(), BagError> {
        let bad = |what: String| BagError::at(file, at, what);
        let mut f = Fields { bytes: content, at: 0 };
        match op {
            OP_SCHEMA => {
                let id = f.u16().map_err(bad)?;
                let name = f.string().map_err(bad)?;
                self.schemas.insert(id, super::messages::ros2_type(&name));
            }
            OP_CHANNEL => {
                let id = f.u16().map_err(bad)?;
                let schema = f.u16().map_err(bad)?;
                let topic = f.string().map_err(bad)?;
                let message_encoding = f.string().map_err(bad)?;
                let msg_type = self.schemas.get(&schema).cloned().unwrap_or_default();
                self.found.topic(&topic, &msg_type);
                self.channels.insert(
                    id,
                    Channel {
                        topic,
                        msg_type,
                        encoding: encoding_of(&message_encoding),
                    },
                );
            }
            OP_MESSAGE => {
                let id = f.u16().map_err(bad)?;
                f.u32().map_err(bad)?;
                let log_time = f.u64().map_err(bad)?;
                f.u64().map_err(bad)?;
                let data = f.rest();
                let channel = self
                    .channels
                    .get(&id)
                    .ok_or_else(|| bad(format!("a message on channel {id}, which no channel record names")))?;
                let log_time_ns =
                    i64::try_from(log_time).map_err(|_| bad(format!("log time {log_time} ns is beyond 2262")))?;
                self.found.message(&channel.topic, log_time_ns);
                if let Some(encoding) = channel.encoding {
                    (self.visit)(Source {
                        topic: &channel.topic,
                        msg_type: &channel.msg_type,
                        encoding,
                        log_time_ns,
                        data,
                        place: format!("byte {at}"),
                    })?;
                }
            }
            _ => {}
        }
        Ok(())
    }
}

fn decompress(compression: &str, data: &[u8], size: usize) -> Result<Vec<u8>, String> {
    let size = size as u64;
    match compression {
        "" => Ok(data.to_vec()),
        "zstd" => inflate(
            "zstd",
            data.len(),
            size,
            ruzstd::decoding::StreamingDecoder::new(data).map_err(|e| format!("zstd: {e}"))?,
        ),
        "lz4" => inflate("lz4", data.len(), size, lz4_flex::frame::FrameDecoder::new(data)),
        other => Err(format!(
            "chunk compression '{}' is not zstd, lz4 or none",
            bounded_name(other)
        )),
    }
}

/// Reads an MCAP file from the front.
pub(crate) fn read(file: &str, path: &std::path::Path, visit: &mut Visit) -> Result<(Found, Option<Damage>), BagError> {
    let (mut r, len) = super::source::open_file(file, path)?;
    let mut magic = [0u8; 8];
    r.read_exact(&mut magic)
        .map_err(|_| BagError::whole(file, "shorter than MCAP's magic".into()))?;
    if &magic != MAGIC {
        return Err(BagError::whole(file, "not an MCAP file (no magic)".into()));
    }
    let mut records = Records {
        schemas: HashMap::new(),
        channels: HashMap::new(),
        found: Found::default(),
        visit,
    };
    let mut at = 8u64;
    loop {
        let mut head = [0u8; 9];
        match r.read_exact(&mut head) {
            Ok(()) => {}
            Err(_) => {
                return Ok((
                    records.found,
                    Some(Damage::new(
                        file,
                        at,
                        "the file ends without MCAP's footer (truncated: read up to here)",
                    )),
                ));
            }
        }
        let op = head[0];
        let mut n = [0u8; 8];
        n.copy_from_slice(&head[1..]);
        let length = u64::from_le_bytes(n);
        if op == OP_DATA_END || op == OP_FOOTER {
            return Ok((records.found, None));
        }
        let left = len.saturating_sub(at + 9);
        if length > left {
            return Ok((
                records.found,
                Some(Damage::new(
                    file,
                    at,
                    &format!("a record of {length} bytes, but {left} are left (truncated: read up to here)"),
                )),
            ));
        }
        if op != OP_CHUNK && op != OP_MESSAGE && op != OP_SCHEMA && op != OP_CHANNEL {
            r.seek_relative(length as i64)
                .map_err(|e| BagError::at(file, at, format!("cannot read: {e}")))?;
            at += 9 + length;
            continue;
        }
        if length > MAX_RECORD_BYTES {
            return Err(BagError::at(
                file,
                at,
                format!("a record of {length} bytes, more than the {MAX_RECORD_BYTES} read"),
            ));
        }
        // Not allocated beyond what the file holds: a damaged length is a truncation, not a gigabyte.
        if len > 0 && at.saturating_add(9).saturating_add(length) > len {
            return Ok((
                records.found,
                Some(Damage::new(file, at, "the file ends inside a record (truncated)")),
            ));
        }
        let mut content = vec![0u8; length as usize];
        if r.read_exact(&mut content).is_err() {
            return Ok((
                records.found,
                Some(Damage::new(file, at, "the file ends inside a record (truncated)")),
            ));
        }
        if op == OP_CHUNK {
            let mut f = Fields { bytes: &content, at: 0 };
            let bad = |what: String| BagError::at(file, at, what);
            f.u64().map_err(bad)?;
            f.u64().map_err(bad)?;
            let size = f.u64().map_err(bad)?;
            f.u32().map_err(bad)?;
            let compression = f.string().map_err(bad)?;
            let records_len = f.u64().map_err(bad)?;
            let data = f.take(records_len as usize).map_err(bad)?;
            if size > MAX_RECORD_BYTES {
                return Err(bad(format!(
                    "a chunk of {size} bytes, more than the {MAX_RECORD_BYTES} read"
                )));
            }
            let inner = match decompress(&compression, data, size as usize) {
                Ok(inner) => inner,
                Err(what) => {
                    return Ok((
                        records.found,
                        Some(Damage::new(file, at, &format!("a damaged chunk: {what}"))),
                    ));
                }
            };
            let mut i = 0usize;
            while i < inner.len() {
                if inner.len() - i < 9 {
                    return Ok((
                        records.found,
                        Some(Damage::new(file, at, "a chunk ends inside a record")),
                    ));
                }
                let op = inner[i];
                let mut n = [0u8; 8];
                n.copy_from_slice(&inner[i + 1..i + 9]);
                let length = u64::from_le_bytes(n);
                if length > (inner.len() - i - 9) as u64 {
                    return Ok((
                        records.found,
                        Some(Damage::new(file, at, "a chunk ends inside a record")),
                    ));
                }
                let body = &inner[i + 9..i + 9 + length as usize];
                records.record(file, op, body, at)?;
                i += 9 + length as usize;
            }
        } else {
            records.record(file, op, &content, at)?;
        }
        at += 9 + length;
    }
}

/// Writes an MCAP file: a header, then the messages in uncompressed chunks of about a megabyte,
/// each channel's schema and channel records ahead of its first message, then the data end and
/// an empty summary.
pub(crate) struct McapWriter {
    out: std::io::BufWriter<std::fs::File>,
    chunk: Vec<u8>,
    chunk_start: u64,
    chunk_end: u64,
    encoding: Encoding,
}

fn record(out: &mut Vec<u8>, op: u8, content: &[u8]) {
    out.push(op);
    out.extend_from_slice(&(content.len() as u64).to_le_bytes());
    out.extend_from_slice(content);
}

fn string(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

impl McapWriter {
    pub(crate) fn create(file: std::fs::File, encoding: Encoding) -> std::io::Result<Self> {
        let mut out = std::io::BufWriter::new(file);
        out.write_all(MAGIC)?;
        let mut header = Vec::new();
        string(&mut header, "ros2");
        string(&mut header, "handeye");
        let mut rec = Vec::new();
        record(&mut rec, OP_HEADER, &header);
        out.write_all(&rec)?;
        Ok(McapWriter {
            out,
            chunk: Vec::new(),
            chunk_start: u64::MAX,
            chunk_end: 0,
            encoding,
        })
    }

    pub(crate) fn channel(&mut self, id: u16, topic: &str, msg_type: &str) {
        let mut schema = Vec::new();
        schema.extend_from_slice(&id.to_le_bytes());
        string(&mut schema, msg_type);
        string(
            &mut schema,
            if self.encoding == Encoding::Cdr {
                "ros2msg"
            } else {
                "ros1msg"
            },
        );
        string(&mut schema, "");
        record(&mut self.chunk, OP_SCHEMA, &schema);
        let mut channel = Vec::new();
        channel.extend_from_slice(&id.to_le_bytes());
        channel.extend_from_slice(&id.to_le_bytes());
        string(&mut channel, topic);
        string(
            &mut channel,
            if self.encoding == Encoding::Cdr { "cdr" } else { "ros1" },
        );
        channel.extend_from_slice(&0u32.to_le_bytes());
        record(&mut self.chunk, OP_CHANNEL, &channel);
    }

    pub(crate) fn message(&mut self, channel: u16, log_time_ns: u64, data: &[u8]) -> std::io::Result<()> {
        let mut m = Vec::with_capacity(22 + data.len());
        m.extend_from_slice(&channel.to_le_bytes());
        m.extend_from_slice(&0u32.to_le_bytes());
        m.extend_from_slice(&log_time_ns.to_le_bytes());
        m.extend_from_slice(&log_time_ns.to_le_bytes());
        m.extend_from_slice(data);
        record(&mut self.chunk, OP_MESSAGE, &m);
        self.chunk_start = self.chunk_start.min(log_time_ns);
        self.chunk_end = self.chunk_end.max(log_time_ns);
        if self.chunk.len() > 1 << 20 {
            self.flush_chunk()?;
        }
        Ok(())
    }

    fn flush_chunk(&mut self) -> std::io::Result<()> {
        if self.chunk.is_empty() {
            return Ok(());
        }
        let mut c = Vec::with_capacity(self.chunk.len() + 40);
        c.extend_from_slice(&self.chunk_start.min(self.chunk_end).to_le_bytes());
        c.extend_from_slice(&self.chunk_end.to_le_bytes());
        c.extend_from_slice(&(self.chunk.len() as u64).to_le_bytes());
        c.extend_from_slice(&0u32.to_le_bytes());
        string(&mut c, "");
        c.extend_from_slice(&(self.chunk.len() as u64).to_le_bytes());
        c.extend_from_slice(&self.chunk);
        let mut rec = Vec::new();
        record(&mut rec, OP_CHUNK, &c);
        self.out.write_all(&rec)?;
        self.chunk.clear();
        self.chunk_start = u64::MAX;
        self.chunk_end = 0;
        Ok(())
    }

    pub(crate) fn finish(mut self) -> std::io::Result<()> {
        self.flush_chunk()?;
        let mut rec = Vec::new();
        record(&mut rec, OP_DATA_END, &0u32.to_le_bytes());
        record(&mut rec, OP_FOOTER, &[0u8; 20]);
        self.out.write_all(&rec)?;
        self.out.write_all(MAGIC)?;
        self.out.flush()
    }
}
