//! The messages a hand-eye recording needs, decoded from either serialisation ([`Encoding`]) and
//! encoded for the project's own bags. Field order is the message definitions' (ROS 1's
//! `Header` carries a `seq` ROS 2's lacks; otherwise the layouts are the same).

use super::wire::{Encoding, Reader, Wire, WireError, Writer};

/// `tf2_msgs/TFMessage`.
pub const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";
/// `geometry_msgs/TransformStamped`.
pub const TRANSFORM_STAMPED: &str = "geometry_msgs/msg/TransformStamped";
/// `geometry_msgs/PoseStamped`.
pub const POSE_STAMPED: &str = "geometry_msgs/msg/PoseStamped";
/// `sensor_msgs/Image`.
pub const IMAGE: &str = "sensor_msgs/msg/Image";
/// `sensor_msgs/CompressedImage`.
pub const COMPRESSED_IMAGE: &str = "sensor_msgs/msg/CompressedImage";
/// `sensor_msgs/CameraInfo`.
pub const CAMERA_INFO: &str = "sensor_msgs/msg/CameraInfo";
/// `sensor_msgs/JointState`.
pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";
/// `std_msgs/String` (a bag's `/robot_description`).
pub const STRING: &str = "std_msgs/msg/String";

/// A message type in ROS 2's spelling (`pkg/msg/Name`), from either ROS 1's (`pkg/Name`) or ROS 2's.
pub fn ros2_type(name: &str) -> String {
    match name.split('/').collect::<Vec<_>>()[..] {
        [pkg, n] => format!("{pkg}/msg/{n}"),
        _ => name.to_string(),
    }
}

/// A message type in ROS 1's spelling (`pkg/Name`).
pub fn ros1_type(name: &str) -> String {
    name.replacen("/msg/", "/", 1)
}

/// One transform of a tf tree at a stamp (`geometry_msgs/TransformStamped`): `parent_T_child`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformMsg {
    /// The header's stamp, nanoseconds.
    pub stamp_ns: i64,
    /// The parent frame (`header.frame_id`).
    pub parent: String,
    /// The child frame.
    pub child: String,
    /// Translation, metres.
    pub translation: [f64; 3],
    /// Rotation as x, y, z, w (ROS's order).
    pub rotation_xyzw: [f64; 4],
}

/// A picture (`sensor_msgs/Image` or `CompressedImage`), its pixels still encoded.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageMsg {
    /// The header's stamp, nanoseconds.
    pub stamp_ns: i64,
    /// The camera's frame.
    pub frame: String,
    /// How the pixels are stored.
    pub pixels: Pixels,
}

/// An image message's payload.
#[derive(Debug, Clone, PartialEq)]
pub enum Pixels {
    /// `sensor_msgs/Image`.
    Raw {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// `mono8`, `rgb8`, `bayer_rggb8`, …
        encoding: String,
        /// Whether 16-bit samples are big-endian.
        big_endian: bool,
        /// Bytes per row.
        step: u32,
        /// The rows.
        data: Vec<u8>,
    },
    /// `sensor_msgs/CompressedImage`: `jpeg` or `png` (with what else the driver writes).
    Compressed {
        /// The `format` field.
        format: String,
        /// The file's bytes.
        data: Vec<u8>,
    },
}

/// `sensor_msgs/CameraInfo`: what a pinhole camera needs.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraInfoMsg {
    /// The header's stamp, nanoseconds.
    pub stamp_ns: i64,
    /// The camera's frame.
    pub frame: String,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `plumb_bob`, `rational_polynomial`, `equidistant`, …
    pub distortion_model: String,
    /// The distortion coefficients, in the model's order.
    pub d: Vec<f64>,
    /// The intrinsic matrix, row-major.
    pub k: [f64; 9],
}

/// `sensor_msgs/JointState`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStateMsg {
    /// The header's stamp, nanoseconds.
    pub stamp_ns: i64,
    /// Joint names.
    pub names: Vec<String>,
    /// Positions: radians, or metres for prismatic joints.
    pub positions: Vec<f64>,
}

fn transform_stamped(r: &mut Reader) -> Wire<TransformMsg> {
    let (stamp_ns, parent) = r.header()?;
    let child = r.string()?;
    let translation = r.f64_array::<3>()?;
    let rotation_xyzw = r.f64_array::<4>()?;
    Ok(TransformMsg {
        stamp_ns,
        parent,
        child,
        translation,
        rotation_xyzw,
    })
}

/// A `TFMessage`'s transforms.
pub(crate) fn decode_tf(data: &[u8], encoding: Encoding) -> Wire<Vec<TransformMsg>> {
    let mut r = Reader::new(data, encoding)?;
    // A TransformStamped takes at least 68 bytes.
    let n = r.count(68)?;
    (0..n).map(|_| transform_stamped(&mut r)).collect()
}

/// A `TransformStamped`.
pub(crate) fn decode_transform(data: &[u8], encoding: Encoding) -> Wire<TransformMsg> {
    transform_stamped(&mut Reader::new(data, encoding)?)
}

/// A `PoseStamped`, as a transform from its frame to `child`.
pub(crate) fn decode_pose(data: &[u8], encoding: Encoding, child: &str) -> Wire<TransformMsg> {
    let mut r = Reader::new(data, encoding)?;
    let (stamp_ns, parent) = r.header()?;
    Ok(TransformMsg {
        stamp_ns,
        parent,
        child: child.to_string(),
        translation: r.f64_array::<3>()?,
        rotation_xyzw: r.f64_array::<4>()?,
    })
}

/// The stamp and frame of any stamped message (its header comes first), without the rest.
pub(crate) fn decode_header(data: &[u8], encoding: Encoding) -> Wire<(i64, String)> {
    Reader::new(data, encoding)?.header()
}

/// An `Image` (`compressed` false) or a `CompressedImage`.
pub(crate) fn decode_image(data: &[u8], encoding: Encoding, compressed: bool) -> Wire<ImageMsg> {
    let mut r = Reader::new(data, encoding)?;
    let (stamp_ns, frame) = r.header()?;
    let pixels = if compressed {
        let format = r.string()?;
        Pixels::Compressed {
            format,
            data: r.bytes()?.to_vec(),
        }
    } else {
        let height = r.u32()?;
        let width = r.u32()?;
        let encoding = r.string()?;
        let big_endian = r.u8()? != 0;
        let step = r.u32()?;
        Pixels::Raw {
            width,
            height,
            encoding,
            big_endian,
            step,
            data: r.bytes()?.to_vec(),
        }
    };
    Ok(ImageMsg {
        stamp_ns,
        frame,
        pixels,
    })
}

/// A `CameraInfo`.
pub(crate) fn decode_camera_info(data: &[u8], encoding: Encoding) -> Wire<CameraInfoMsg> {
    let mut r = Reader::new(data, encoding)?;
    let (stamp_ns, frame) = r.header()?;
    let height = r.u32()?;
    let width = r.u32()?;
    let distortion_model = r.string()?;
    let d = r.f64s()?;
    let k = r.f64_array::<9>()?;
    Ok(CameraInfoMsg {
        stamp_ns,
        frame,
        width,
        height,
        distortion_model,
        d,
        k,
    })
}

/// A `JointState`.
pub(crate) fn decode_joint_state(data: &[u8], encoding: Encoding) -> Wire<JointStateMsg> {
    let mut r = Reader::new(data, encoding)?;
    let (stamp_ns, _) = r.header()?;
    let names = r.strings()?;
    let positions = r.f64s()?;
    if positions.len() != names.len() {
        return Err(WireError(format!(
            "{} joint names but {} positions",
            names.len(),
            positions.len()
        )));
    }
    Ok(JointStateMsg {
        stamp_ns,
        names,
        positions,
    })
}

/// A `String`'s text.
pub(crate) fn decode_string(data: &[u8], encoding: Encoding) -> Wire<String> {
    Reader::new(data, encoding)?.string()
}

fn write_transform(w: &mut Writer, t: &TransformMsg) {
    w.header(t.stamp_ns, &t.parent);
    w.string(&t.child);
    for v in t.translation.iter().chain(&t.rotation_xyzw) {
        w.f64(*v);
    }
}

/// A `TFMessage` of these transforms.
pub fn encode_tf(transforms: &[TransformMsg], encoding: Encoding) -> Vec<u8> {
    let mut w = Writer::new(encoding);
    w.count(transforms.len());
    for t in transforms {
        write_transform(&mut w, t);
    }
    w.finish()
}

/// An `Image` or a `CompressedImage`, as its payload says.
pub fn encode_image(image: &ImageMsg, encoding: Encoding) -> Vec<u8> {
    let mut w = Writer::new(encoding);
    w.header(image.stamp_ns, &image.frame);
    match &image.pixels {
        Pixels::Raw {
            width,
            height,
            encoding,
            big_endian,
            step,
            data,
        } => {
            w.u32(*height);
            w.u32(*width);
            w.string(encoding);
            w.u8(u8::from(*big_endian));
            w.u32(*step);
            w.bytes(data);
        }
        Pixels::Compressed { format, data } => {
            w.string(format);
            w.bytes(data);
        }
    }
    w.finish()
}

/// A `CameraInfo` (R the identity, P from K, no binning, no region of interest).
pub fn encode_camera_info(info: &CameraInfoMsg, encoding: Encoding) -> Vec<u8> {
    let mut w = Writer::new(encoding);
    w.header(info.stamp_ns, &info.frame);
    w.u32(info.height);
    w.u32(info.width);
    w.string(&info.distortion_model);
    w.f64s(&info.d);
    for v in info.k {
        w.f64(v);
    }
    for v in [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] {
        w.f64(v);
    }
    let k = info.k;
    for v in [k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0] {
        w.f64(v);
    }
    for _ in 0..6 {
        w.u32(0);
    }
    w.u8(0);
    w.finish()
}

/// A `JointState` with positions only.
pub fn encode_joint_state(state: &JointStateMsg, encoding: Encoding) -> Vec<u8> {
    let mut w = Writer::new(encoding);
    w.header(state.stamp_ns, "");
    w.count(state.names.len());
    for n in &state.names {
        w.string(n);
    }
    w.f64s(&state.positions);
    w.f64s(&[]);
    w.f64s(&[]);
    w.finish()
}

/// A `String`.
pub fn encode_string(text: &str, encoding: Encoding) -> Vec<u8> {
    let mut w = Writer::new(encoding);
    w.string(text);
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tf() -> TransformMsg {
        TransformMsg {
            stamp_ns: 1_700_000_000_123_456_789,
            parent: "base_link".into(),
            child: "tool0".into(),
            translation: [0.1, -0.2, 0.3],
            rotation_xyzw: [0.0, 0.0, 0.6, 0.8],
        }
    }

    #[test]
    fn both_serialisations_round_trip_every_message() {
        for enc in [Encoding::Ros1, Encoding::Cdr] {
            let t = tf();
            assert_eq!(
                decode_tf(&encode_tf(&[t.clone(), t.clone()], enc), enc).unwrap(),
                vec![t.clone(), t]
            );
            let image = ImageMsg {
                stamp_ns: 5,
                frame: "camera".into(),
                pixels: Pixels::Raw {
                    width: 2,
                    height: 1,
                    encoding: "mono8".into(),
                    big_endian: false,
                    step: 2,
                    data: vec![7, 9],
                },
            };
            assert_eq!(decode_image(&encode_image(&image, enc), enc, false).unwrap(), image);
            let info = CameraInfoMsg {
                stamp_ns: 3,
                frame: "camera".into(),
                width: 640,
                height: 480,
                distortion_model: "plumb_bob".into(),
                d: vec![0.1, 0.0, 0.0, 0.0, 0.0],
                k: [500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0],
            };
            assert_eq!(decode_camera_info(&encode_camera_info(&info, enc), enc).unwrap(), info);
            let joints = JointStateMsg {
                stamp_ns: 1,
                names: vec!["a".into(), "b".into()],
                positions: vec![0.5, -0.5],
            };
            assert_eq!(
                decode_joint_state(&encode_joint_state(&joints, enc), enc).unwrap(),
                joints
            );
        }
    }

    #[test]
    fn cdr_is_aligned_from_the_encapsulation_header() {
        // Known bytes, written out by hand from the CDR rules: a Header with sec 1, nanosec 2 and
        // frame "ab" (length 3 with its NUL), child "c", then the translation aligned to 8 counted
        // from after the header (byte 36 of the message, 32 of the body).
        let bytes = encode_tf(
            &[TransformMsg {
                stamp_ns: 1_000_000_002,
                parent: "ab".into(),
                child: "c".into(),
                translation: [1.0, 0.0, 0.0],
                rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
            }],
            Encoding::Cdr,
        );
        let mut expected = vec![
            0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0, b'a', b'b', 0, 0,
        ];
        expected.extend_from_slice(&[2, 0, 0, 0, b'c', 0, 0, 0, 0, 0, 0, 0]);
        expected.extend_from_slice(&1.0f64.to_le_bytes());
        assert_eq!(&bytes[..expected.len()], &expected[..]);
    }

    #[test]
    fn corrupt_lengths_are_errors_not_allocations() {
        let mut bytes = encode_tf(&[tf()], Encoding::Cdr);
        bytes[4..8].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(decode_tf(&bytes, Encoding::Cdr).unwrap_err().0.contains("more than"));
        let bytes = encode_tf(&[tf()], Encoding::Ros1);
        for cut in 0..bytes.len() {
            assert!(decode_tf(&bytes[..cut], Encoding::Ros1).is_err(), "cut at {cut}");
        }
    }
}
