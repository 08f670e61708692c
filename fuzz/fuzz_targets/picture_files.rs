//! Picture files from arbitrary bytes (PNG and JPEG headers and data, seeded with small ones of
//! each): `PictureFile::from_bytes` then `decode`, as every picture a user names is read. An error,
//! or a picture of the size its header declared, never a panic or an allocation beyond its size.
#![no_main]

use handeye_vision::PictureFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(file) = PictureFile::from_bytes(data.to_vec()) else {
        return;
    };
    let (width, height) = (file.width(), file.height());
    assert!(width > 0 && height > 0);
    // A header may declare any size up to the cap; decoding more than a few megapixels per input
    // would only slow the fuzzer down (the cap itself is tested, and decode refuses beyond it).
    if u64::from(width) * u64::from(height) > 4_000_000 {
        return;
    }
    if let Ok(picture) = file.decode() {
        assert_eq!((picture.width(), picture.height()), (width, height));
    }
});
