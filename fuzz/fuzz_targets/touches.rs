//! The touch test's columns (`corner`, `touch_x` …) read beside a station file's, from arbitrary
//! text: an error, or rows of finite numbers each with its line, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(rows) = handeye_io::read_number_columns("fuzz.csv", &text, &["corner", "touch_x", "touch_y", "touch_z"]) {
        let lines = text.split(['\n', '\r']).count().max(1);
        for (line, values) in rows {
            assert!(line >= 1 && line <= lines, "line {line} of {lines}");
            assert_eq!(values.len(), 4);
            assert!(values.iter().all(|v| v.is_finite()));
        }
    }
});
