//! parse_csv on arbitrary text with any layout: an error or finite stations, never a panic.
#![no_main]

#[path = "common.rs"]
mod common;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&byte, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    match handeye_io::parse_csv("fuzz", &text, &common::layout(byte)) {
        Ok(file) => common::check_stations(&file),
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
