//! MCAP files (rosbag2's default storage) from arbitrary bytes after the magic: records, chunks
//! (zstd, lz4, none), schemas and channels, every message decoded as its type says.
#![no_main]

mod common;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = b"\x89MCAP0\r\n".to_vec();
    bytes.extend_from_slice(data);
    common::read_bag_bytes("fuzz.mcap", &bytes);
});
