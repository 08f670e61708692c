//! Stations from an MCAP recording of arbitrary bytes (seeded with a small stop-and-go recording
//! of frames `base` → `tool` and a tracker `cam` → `tag`): the tf tree, the lookups, stillness, the
//! clock offset and its refinement with X. Every station is finite; the offset is within its range.
#![no_main]

use handeye_io::bag::Bag;
use handeye_vision::bag::{BagRequest, BagSensor, stations_from_bag};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("handeye-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("stations.mcap");
    let mut bytes = b"\x89MCAP0\r\n".to_vec();
    bytes.extend_from_slice(data);
    if std::fs::write(&path, &bytes).is_err() {
        return;
    }
    let Ok(bag) = Bag::open(&path) else {
        return;
    };
    let request = BagRequest::new(
        "base",
        "tool",
        BagSensor::Tracker {
            sensor_frame: "cam".into(),
            tracked_frame: "tag".into(),
        },
    );
    let Ok(found) = stations_from_bag(&bag, &request, &mut |_, _| Ok(())) else {
        return;
    };
    assert!(found.offset_s.is_finite() && found.offset_s.abs() <= request.max_offset_s + 1e-9);
    for s in &found.stations {
        let t = &s.base_T_gripper;
        assert!(t.rotation.iter().chain(t.translation.iter()).all(|v| v.is_finite()));
        if let Some(p) = &s.sensor_T_target {
            assert!(p.rotation.iter().chain(p.translation.iter()).all(|v| v.is_finite()));
        }
    }
});
