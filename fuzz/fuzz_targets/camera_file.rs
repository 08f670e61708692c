//! Camera files (OpenCV YAML, ROS camera_info, ViSP XML) from arbitrary text: an error or a camera
//! of finite parameters that writes and reads back, never a panic.
#![no_main]

use handeye_vision::{CameraFormat, CameraNotes, parse_camera, write_camera};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(camera) = parse_camera(&text) {
        let numbers = [camera.fx, camera.fy, camera.cx, camera.cy];
        assert!(numbers.iter().all(|v| v.is_finite()), "{camera:?}");
        let notes = CameraNotes { sigma: &[0.0; 9], rms: 0.0, views: &[] };
        for format in [CameraFormat::Opencv, CameraFormat::Ros] {
            let written = write_camera(&camera, format, &notes);
            assert!(parse_camera(&written).is_ok(), "{format:?} did not read back: {written}");
        }
    }
});
