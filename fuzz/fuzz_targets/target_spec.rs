//! Target specs (`chessboard:…`, `charuco:…`) from arbitrary text: an error or a board whose spec
//! prints and parses back to itself, never a panic.
#![no_main]

use handeye_vision::Target;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(target) = text.parse::<Target>() {
        let printed = target.to_string();
        let again: Target = printed.parse().expect("a printed spec parses");
        assert_eq!(again.to_string(), printed);
    }
});
