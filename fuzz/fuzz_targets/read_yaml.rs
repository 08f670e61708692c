//! parse_yaml on arbitrary text with any layout: an error or finite stations, never a panic.
#![no_main]

#[path = "common.rs"]
mod common;

libfuzzer_sys::fuzz_target!(|data: &[u8]| common::read_any(data, handeye_io::parse_yaml));
