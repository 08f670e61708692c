//! rosbag2 sqlite3 files from arbitrary bytes (seeded with small `.db3` files): SQLite's own
//! reading of a damaged database, then the topics and messages tables as the reader queries them.
#![no_main]

mod common;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    common::read_bag_bytes("fuzz.db3", data);
});
