//! Timestamped pose streams (`handeye bag --robot-stream/--sensor-stream`) from arbitrary bytes: the
//! header, the `time` column, the seven pose columns, stamps that go backwards. Every pose read is
//! finite and a rotation, and the stamps increase.
#![no_main]

use handeye_io::bag::{StreamSide, read_pose_stream};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("handeye-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("stream.csv");
    if std::fs::write(&path, rest).is_err() {
        return;
    }
    let side = if pick & 1 == 0 { StreamSide::Robot } else { StreamSide::Sensor };
    let Ok(samples) = read_pose_stream(&path, side) else {
        return;
    };
    for w in samples.windows(2) {
        assert!(w[1].0 >= w[0].0, "stamps went backwards");
    }
    for (_, t) in &samples {
        assert!(t.rotation.iter().chain(t.translation.iter()).all(|v| v.is_finite()));
        assert!((t.rotation.determinant() - 1.0).abs() < 1e-6);
    }
});
