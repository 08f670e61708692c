//! The two serialisations ROS messages travel in, read and written by one cursor each way:
//!
//! - **ROS 1** (`.bag`, MCAP's `ros1` encoding): little-endian, packed, strings as a `u32` length
//!   and the bytes.
//! - **CDR** (rosbag2, MCAP's `cdr` encoding; OMG CDR as ROS 2's DDS middleware writes it): a
//!   four-byte encapsulation header (`00 01` little-endian, `00 00` big-endian), then each primitive
//!   aligned to its own size from the end of that header, strings as a `u32` length that counts a
//!   closing NUL.
//!
//! Every length is checked against the bytes left before anything is allocated, so a corrupt
//! length is an error, never a huge allocation.

/// Which serialisation a message is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// ROS 1's packed little-endian serialisation.
    Ros1,
    /// ROS 2's CDR.
    Cdr,
}

/// Why a message's bytes do not decode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct WireError(pub(crate) String);

pub(crate) type Wire<T> = Result<T, WireError>;

/// A cursor over one message's bytes.
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    /// Where alignment counts from (after CDR's encapsulation header).
    origin: usize,
    encoding: Encoding,
    big_endian: bool,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8], encoding: Encoding) -> Wire<Self> {
        let mut r = Reader {
            bytes,
            at: 0,
            origin: 0,
            encoding,
            big_endian: false,
        };
        if encoding == Encoding::Cdr {
            let header = r.take(4)?;
            r.big_endian = match header[1] {
                0 => true,
                1 => false,
                other => {
                    return Err(WireError(format!(
                        "not CDR: encapsulation kind {other} (expected 0 or 1)"
                    )));
                }
            };
            r.origin = 4;
        }
        Ok(r)
    }

    /// Whether this is ROS 1's serialisation (its headers carry a sequence number).
    pub(crate) fn is_ros1(&self) -> bool {
        self.encoding == Encoding::Ros1
    }

    fn take(&mut self, n: usize) -> Wire<&'a [u8]> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                WireError(format!(
                    "the message ends early: {n} bytes wanted at byte {}, {} left",
                    self.at,
                    self.bytes.len() - self.at
                ))
            })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    fn align(&mut self, size: usize) -> Wire<()> {
        if self.encoding == Encoding::Cdr {
            let off = (self.at - self.origin) % size;
            if off != 0 {
                self.take(size - off)?;
            }
        }
        Ok(())
    }

    fn fixed<const N: usize>(&mut self) -> Wire<[u8; N]> {
        self.align(N)?;
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N)?);
        if self.big_endian {
            out.reverse();
        }
        Ok(out)
    }

    pub(crate) fn u8(&mut self) -> Wire<u8> {
        Ok(self.take(1)?[0])
    }

    pub(crate) fn u32(&mut self) -> Wire<u32> {
        self.fixed::<4>().map(u32::from_le_bytes)
    }

    pub(crate) fn i32(&mut self) -> Wire<i32> {
        self.fixed::<4>().map(i32::from_le_bytes)
    }

    pub(crate) fn f64(&mut self) -> Wire<f64> {
        self.fixed::<8>().map(f64::from_le_bytes)
    }

    /// A sequence's or string's length, checked against the bytes left for `min_item` bytes each.
    fn length(&mut self, min_item: usize) -> Wire<usize> {
        let n = self.u32()? as usize;
        let left = self.bytes.len() - self.at;
        if n.saturating_mul(min_item) > left {
            return Err(WireError(format!(
                "a length of {n} at byte {} is more than the {left} bytes left",
                self.at - 4
            )));
        }
        Ok(n)
    }

    pub(crate) fn string(&mut self) -> Wire<String> {
        let n = self.length(1)?;
        let mut raw = self.take(n)?;
        if self.encoding == Encoding::Cdr {
            // The length counts the closing NUL (a writer that leaves it out is read too).
            if let Some((&0, rest)) = raw.split_last() {
                raw = rest;
            }
        }
        String::from_utf8(raw.to_vec()).map_err(|_| WireError(format!("a string before byte {} is not UTF-8", self.at)))
    }

    pub(crate) fn bytes(&mut self) -> Wire<&'a [u8]> {
        let n = self.length(1)?;
        self.take(n)
    }

    pub(crate) fn f64s(&mut self) -> Wire<Vec<f64>> {
        let n = self.length(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    pub(crate) fn f64_array<const N: usize>(&mut self) -> Wire<[f64; N]> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.f64()?;
        }
        Ok(out)
    }

    pub(crate) fn strings(&mut self) -> Wire<Vec<String>> {
        let n = self.length(4)?;
        (0..n).map(|_| self.string()).collect()
    }

    /// A sequence's count, for items of at least `min_item` bytes.
    pub(crate) fn count(&mut self, min_item: usize) -> Wire<usize> {
        self.length(min_item)
    }

    /// A `Header`'s stamp (nanoseconds) and frame.
    pub(crate) fn header(&mut self) -> Wire<(i64, String)> {
        if self.is_ros1() {
            self.u32()?;
            let sec = self.u32()?;
            let nsec = self.u32()?;
            Ok((i64::from(sec) * 1_000_000_000 + i64::from(nsec), self.string()?))
        } else {
            let sec = self.i32()?;
            let nsec = self.u32()?;
            Ok((i64::from(sec) * 1_000_000_000 + i64::from(nsec), self.string()?))
        }
    }
}

/// Writes one message in either serialisation (the project's own bags, for its tests and its
/// simulated recordings).
pub(crate) struct Writer {
    buf: Vec<u8>,
    origin: usize,
    encoding: Encoding,
}

impl Writer {
    pub(crate) fn new(encoding: Encoding) -> Self {
        let mut buf = Vec::new();
        if encoding == Encoding::Cdr {
            buf.extend_from_slice(&[0, 1, 0, 0]);
        }
        Writer {
            origin: buf.len(),
            buf,
            encoding,
        }
    }

    pub(crate) fn finish(self) -> Vec<u8> {
        self.buf
    }

    fn align(&mut self, size: usize) {
        if self.encoding == Encoding::Cdr {
            while !(self.buf.len() - self.origin).is_multiple_of(size) {
                self.buf.push(0);
            }
        }
    }

    pub(crate) fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    pub(crate) fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    pub(crate) fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    pub(crate) fn string(&mut self, s: &str) {
        if self.encoding == Encoding::Cdr {
            self.len(s.len() + 1);
            self.buf.extend_from_slice(s.as_bytes());
            self.buf.push(0);
        } else {
            self.len(s.len());
            self.buf.extend_from_slice(s.as_bytes());
        }
    }

    pub(crate) fn bytes(&mut self, b: &[u8]) {
        self.len(b.len());
        self.buf.extend_from_slice(b);
    }

    pub(crate) fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        for &x in v {
            self.f64(x);
        }
    }

    pub(crate) fn count(&mut self, n: usize) {
        self.len(n);
    }

    pub(crate) fn header(&mut self, stamp_ns: i64, frame: &str) {
        let sec = stamp_ns.div_euclid(1_000_000_000);
        let nsec = stamp_ns.rem_euclid(1_000_000_000) as u32;
        if self.encoding == Encoding::Ros1 {
            self.u32(0);
            self.u32(u32::try_from(sec).unwrap_or(0));
        } else {
            self.i32(i32::try_from(sec).unwrap_or(0));
        }
        self.u32(nsec);
        self.string(frame);
    }
}
