//! ROS 1 bags (format 2.0) from arbitrary bytes after the version line: the header, connections,
//! chunks (none, bz2, lz4) and index records, every message decoded as its type says.
#![no_main]

mod common;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = b"#ROSBAG V2.0\n".to_vec();
    bytes.extend_from_slice(data);
    common::read_bag_bytes("fuzz.bag", &bytes);
});
