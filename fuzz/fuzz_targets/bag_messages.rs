//! Single messages from arbitrary bytes, in CDR (rosbag2) or ROS 1 serialisation, of each type the
//! readers decode (picked by the first byte): tf, poses, images (every encoding, JPEG and PNG
//! compressed), camera_info, joint states, strings; pictures and cameras made of them.
#![no_main]

mod common;
use handeye_io::bag::{Encoding, Source, messages};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let types = [
        messages::TF_MESSAGE,
        messages::TRANSFORM_STAMPED,
        messages::POSE_STAMPED,
        messages::IMAGE,
        messages::COMPRESSED_IMAGE,
        messages::CAMERA_INFO,
        messages::JOINT_STATE,
        messages::STRING,
    ];
    let source = Source {
        topic: "/fuzz",
        msg_type: types[(pick as usize & 0x7f) % types.len()],
        encoding: if pick & 0x80 != 0 { Encoding::Ros1 } else { Encoding::Cdr },
        log_time_ns: 0,
        data: rest,
        place: "message 1".into(),
    };
    common::decode_message("fuzz", &source);
});
