//! Target specs (`chessboard:…`, `charuco:…`) from arbitrary text: an error or a board whose spec
//! prints and parses back to itself, and whose sheet to print (`handeye board`) has every black
//! area finite and on the sheet, never a panic.
#![no_main]

use handeye_vision::Target;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(target) = text.parse::<Target>() {
        let printed = target.to_string();
        let again: Target = printed.parse().expect("a printed spec parses");
        assert_eq!(again.to_string(), printed);
        let sheet = handeye_vision::sheet(&target);
        for r in &sheet.black {
            let inside = r.x >= 0.0 && r.y >= 0.0 && r.x + r.width <= sheet.width_mm + 1e-9
                && r.y + r.height <= sheet.height_mm + 1e-9;
            assert!(r.width > 0.0 && r.height > 0.0 && inside, "{printed}: {r:?}");
        }
        assert!(handeye_vision::sheet_pdf(&sheet).ends_with(b"%%EOF\n"));
    }
});
