//! Outputs to paste into ROS: a ROS 2 `static_transform_publisher` command and launch snippet, and a
//! URDF fixed joint, both publishing X between two named frames.

use super::model::{Report, TransformReport};
use crate::layout::RobotFrames;
use handeye::{Setup, Transform};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Frame names for the ROS outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frames<'a> {
    /// The parent frame (X maps child points into it).
    pub parent: &'a str,
    /// The child frame.
    pub child: &'a str,
    /// The camera's body frame (REP 103: x forward, y left, z up), when X's child is its optical
    /// frame (z forward, x right, y down) and the body frame is to be published too.
    pub body: Option<&'a str>,
}

/// X's frames in ROS when none are named: the robot's own (its base eye-to-hand, its flange
/// eye-in-hand) when the poses say which robot, else `base_link` and `tool0`; the child is the
/// camera's optical frame when X comes from pictures (the OpenCV frame, z forward), `camera`
/// otherwise (whatever frame the sensor reports its poses in).
pub fn default_frames(setup: Setup, robot: Option<&RobotFrames>, from_pictures: bool) -> (String, String) {
    let parent = match (setup, robot) {
        (Setup::EyeInHand, Some(r)) => r.gripper.clone(),
        (Setup::EyeToHand, Some(r)) => r.base.clone(),
        (Setup::EyeInHand, None) => "tool0".into(),
        (Setup::EyeToHand, None) => "base_link".into(),
    };
    let child = if from_pictures {
        "camera_optical_frame"
    } else {
        "camera"
    };
    (parent, child.into())
}

/// `optical_T_body`: REP 103's camera body frame (x forward, y left, z up) in the optical frame
/// (x right, y down, z forward); its inverse is ROS's usual body → optical rpy (−π/2, 0, −π/2).
pub fn optical_t_body() -> Transform {
    let r = Matrix3::new(0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0);
    Transform::new(r, Vector3::zeros())
}

/// One transform to publish: parent, child, translation and quaternion.
struct Link<'a> {
    parent: &'a str,
    child: &'a str,
    translation: [f64; 3],
    quaternion: UnitQuaternion<f64>,
}

impl<'a> Link<'a> {
    fn of(parent: &'a str, child: &'a str, t: &Transform) -> Self {
        let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(t.rotation));
        // w ≥ 0, as the report writes it.
        let q = if q.w < 0.0 {
            UnitQuaternion::new_unchecked(-q.into_inner())
        } else {
            q
        };
        Link {
            parent,
            child,
            translation: [t.translation.x, t.translation.y, t.translation.z],
            quaternion: q,
        }
    }

    /// The report's X, its numbers exactly as the report holds them.
    fn of_report(parent: &'a str, child: &'a str, x: &TransformReport) -> Self {
        let q = x.quaternion;
        Link {
            parent,
            child,
            translation: x.translation,
            quaternion: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
        }
    }
}

/// The transforms the outputs publish: X, or with a body frame, parent → body and body → optical.
fn links<'a>(report: &Report, frames: &Frames<'a>) -> Vec<Link<'a>> {
    match frames.body {
        None => vec![Link::of_report(frames.parent, frames.child, &report.transform)],
        Some(body) => {
            let parent_t_body = report.transform.transform() * optical_t_body();
            vec![
                Link::of(frames.parent, body, &parent_t_body),
                Link::of(body, frames.child, &optical_t_body().inverse()),
            ]
        }
    }
}

/// Why a name can't be a frame of the ROS outputs. ROS names: parts split by `/`, each a letter then
/// letters, digits and `_`; tf2 frame ids take no leading `/`. The outputs land in a shell, a Python
/// launch file and XML, so anything else is refused rather than escaped into a frame nobody meant.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameNameError {
    /// No name at all.
    #[error("a frame name can't be empty")]
    Empty,
    /// tf2 refuses frame ids that start with `/`.
    #[error("{0:?}: tf2 frame names don't start with '/' (write it without)")]
    LeadingSlash(String),
    /// Two slashes in a row, or one at the end.
    #[error("{0:?}: a frame name has no empty part between slashes")]
    EmptyPart(String),
    /// A part that starts with something other than a letter.
    #[error("{name:?}: each part of a ROS name starts with a letter, not {first:?}")]
    BadStart {
        /// The name given.
        name: String,
        /// The first character of the part.
        first: char,
    },
    /// A character outside letters, digits, `_` and `/`.
    #[error("{name:?}: {found:?} is not allowed in a ROS name (letters, digits, '_' and '/')")]
    BadCharacter {
        /// The name given.
        name: String,
        /// The first character that is not allowed.
        found: char,
    },
}

/// `name` if it is a valid ROS 2 frame name.
pub fn frame_name(name: &str) -> Result<&str, FrameNameError> {
    if name.is_empty() {
        return Err(FrameNameError::Empty);
    }
    if name.starts_with('/') {
        return Err(FrameNameError::LeadingSlash(name.to_string()));
    }
    if let Some(found) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '/'))
    {
        return Err(FrameNameError::BadCharacter {
            name: name.to_string(),
            found,
        });
    }
    for part in name.split('/') {
        match part.chars().next() {
            None => return Err(FrameNameError::EmptyPart(name.to_string())),
            Some(first) if !first.is_ascii_alphabetic() => {
                return Err(FrameNameError::BadStart {
                    name: name.to_string(),
                    first,
                });
            }
            Some(_) => {}
        }
    }
    Ok(name)
}

/// `text` as one word for a POSIX shell: in single quotes, each `'` closed, escaped and reopened.
fn shell_word(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

/// `text` as a Python string literal in single quotes, with `\`, `'` and every non-printable
/// character escaped.
fn python_string(text: &str) -> String {
    let mut out = String::from("'");
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\'' => out.push_str("\\'"),
            c if c.is_control() => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('\'');
    out
}

/// `text` for an XML attribute or comment: markup characters as entities, control characters
/// (which XML 1.0 does not allow) as U+FFFD, and `--` (which ends no comment but is not allowed in
/// one) broken up.
fn xml_text(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '-' if out.ends_with('-') => out.push_str("&#45;"),
            c if c.is_control() && c != '\n' && c != '\t' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// Roll, pitch and yaw of URDF's fixed-axis convention, `R = Rz(yaw) Ry(pitch) Rx(roll)`, radians. At
/// pitch = ±90° only roll ± yaw is defined; yaw is then reported as 0.
pub fn urdf_rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let pitch = (-r[(2, 0)]).atan2((r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt());
    if pitch.cos() > 1e-9 {
        [r[(2, 1)].atan2(r[(2, 2)]), pitch, r[(1, 0)].atan2(r[(0, 0)])]
    } else {
        let sign = -r[(2, 0)].signum();
        [(sign * r[(0, 1)]).atan2(r[(1, 1)]), pitch, 0.0]
    }
}

/// The arguments of one `static_transform_publisher`.
fn publisher_args(link: &Link) -> Vec<String> {
    let t = link.translation;
    let q = link.quaternion.quaternion();
    [
        "--x".to_string(),
        t[0].to_string(),
        "--y".into(),
        t[1].to_string(),
        "--z".into(),
        t[2].to_string(),
        "--qx".into(),
        q.i.to_string(),
        "--qy".into(),
        q.j.to_string(),
        "--qz".into(),
        q.k.to_string(),
        "--qw".into(),
        q.w.to_string(),
        "--frame-id".into(),
        link.parent.to_string(),
        "--child-frame-id".into(),
        link.child.to_string(),
    ]
    .into()
}

/// `name` for a comment: control characters replaced.
fn comment(name: &str) -> String {
    name.chars()
        .map(|ch| if ch.is_control() { '\u{fffd}' } else { ch })
        .collect()
}

/// A `static_transform_publisher` command and a ROS 2 launch snippet publishing X (and, with a body
/// frame, the camera's body and optical frames).
pub fn ros2(report: &Report, frames: &Frames) -> String {
    let links = links(report, frames);
    // Names are meant to be checked by `frame_name` first; quoted all the same, so that no name can
    // run in a shell or end a Python string.
    let shell = |args: &[String]| -> String {
        args.iter()
            .map(|a| {
                if a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./".contains(c)) {
                    a.clone()
                } else {
                    shell_word(a)
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let node = |name: &str| -> String {
        name.chars()
            .map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' })
            .collect()
    };
    let mut out = format!(
        "# {} from handeye ({} setup, method {}): {} → {}\n",
        report.transform.name,
        report.setup,
        report.method,
        comment(frames.parent),
        comment(frames.child)
    );
    for note in held_notes(report) {
        out.push_str(&format!("# {note}\n"));
    }
    if let Some(body) = frames.body {
        out.push_str(&format!(
            "# Published as {} → {} (the camera's body frame, x forward, z up) and {} → {} (its optical frame, \
             z forward). A camera driver that publishes {} → {} itself (RealSense's does) needs only the first.\n",
            comment(frames.parent),
            comment(body),
            comment(body),
            comment(frames.child),
            comment(body),
            comment(frames.child)
        ));
    }
    for link in &links {
        out.push_str(&format!(
            "ros2 run tf2_ros static_transform_publisher {}\n",
            shell(&publisher_args(link))
        ));
    }
    out.push_str(
        "\n# In a ROS 2 Python launch file:\nfrom launch import LaunchDescription\nfrom launch_ros.actions import Node\n\n\
         def generate_launch_description():\n    return LaunchDescription([\n",
    );
    for link in &links {
        let quoted: Vec<String> = publisher_args(link).iter().map(|a| python_string(a)).collect();
        out.push_str(&format!(
            "        Node(\n            package='tf2_ros',\n            executable='static_transform_publisher',\n\
             \x20           name='handeye_{}',\n            arguments=[{}],\n        ),\n",
            node(link.child),
            quoted.join(", ")
        ));
    }
    out.push_str("    ])\n");
    out
}

/// What the motions left free and the value it was held at, a line each: numbers and fixed words
/// only, so that they are safe in a shell comment and an XML one.
fn held_notes(report: &Report) -> Vec<String> {
    report
        .constraints
        .iter()
        .filter_map(|h| {
            let d = h.direction?;
            let frame = h.frame.unwrap_or("");
            let what = format!(
                "the {}'s origin along [{:.4}, {:.4}, {:.4}] ({frame} frame) at {:.6} m",
                h.object, d[0], d[1], d[2], h.value_m
            );
            Some(if h.source == "free" {
                format!(
                    "FREE: the motions do not determine X there, and nothing known fixed it: {what}; X means nothing along it"
                )
            } else {
                format!("held, as given (the motions do not determine it): {what}")
            })
        })
        .collect()
}

/// A URDF fixed `<joint>` placing the child frame in the parent frame by X (with a body frame, two
/// joints and the body's link).
pub fn urdf(report: &Report, frames: &Frames) -> String {
    let mut out = format!(
        "<!-- {} from handeye ({} setup, method {}); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->\n",
        report.transform.name, report.setup, report.method
    );
    for note in held_notes(report) {
        out.push_str(&format!("<!-- {note} -->\n"));
    }
    let joint = |parent: &str, child: &str, t: [f64; 3], r: &Matrix3<f64>| {
        let [roll, pitch, yaw] = urdf_rpy(r);
        format!(
            "<joint name=\"{parent}_to_{child}\" type=\"fixed\">\n  <parent link=\"{parent}\"/>\n  <child link=\"{child}\"/>\n\
             \x20 <origin xyz=\"{} {} {}\" rpy=\"{roll} {pitch} {yaw}\"/>\n</joint>\n",
            t[0],
            t[1],
            t[2],
            parent = xml_text(parent),
            child = xml_text(child)
        )
    };
    match frames.body {
        None => out.push_str(&joint(
            frames.parent,
            frames.child,
            report.transform.translation,
            &report.transform.transform().rotation,
        )),
        Some(body) => {
            out.push_str(&format!(
                "<!-- {} is the camera's body frame (x forward, z up), {} its optical frame (z forward) -->\n\
                 <link name=\"{}\"/>\n",
                xml_text(body),
                xml_text(frames.child),
                xml_text(body)
            ));
            for link in links(report, frames) {
                let r = *link.quaternion.to_rotation_matrix().matrix();
                out.push_str(&joint(link.parent, link.child, link.translation, &r));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    fn from_rpy([r, p, y]: [f64; 3]) -> Matrix3<f64> {
        *(Rotation3::from_axis_angle(&Vector3::z_axis(), y)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), r))
        .matrix()
    }

    #[test]
    fn rpy_round_trips_including_gimbal_lock() {
        let h = std::f64::consts::FRAC_PI_2;
        for rpy in [
            [0.1, 0.2, 0.3],
            [-2.0, 1.0, 3.0],
            [0.5, h, 0.0],
            [0.5, -h, 0.0],
            [3.0, -0.3, -2.9],
            [0.0, 0.0, 0.0],
        ] {
            let m = from_rpy(rpy);
            let back = from_rpy(urdf_rpy(&m));
            assert!((back - m).abs().max() < 1e-12, "{rpy:?}");
        }
        // nalgebra's own euler_angles uses the same convention away from gimbal lock.
        let m = from_rpy([0.1, 0.2, 0.3]);
        let (r, p, y) = Rotation3::from_matrix_unchecked(m).euler_angles();
        let ours = urdf_rpy(&m);
        assert!((ours[0] - r).abs() < 1e-12 && (ours[1] - p).abs() < 1e-12 && (ours[2] - y).abs() < 1e-12);
    }

    #[test]
    fn ros_names_are_told_apart() {
        for ok in ["camera", "tool0", "robot_1/base_link", "a/b/c_9"] {
            assert_eq!(frame_name(ok), Ok(ok));
        }
        assert_eq!(frame_name(""), Err(FrameNameError::Empty));
        assert!(matches!(frame_name("/base"), Err(FrameNameError::LeadingSlash(_))));
        assert!(matches!(frame_name("a//b"), Err(FrameNameError::EmptyPart(_))));
        assert!(matches!(frame_name("a/"), Err(FrameNameError::EmptyPart(_))));
        assert!(matches!(
            frame_name("a/_b"),
            Err(FrameNameError::BadStart { first: '_', .. })
        ));
        assert!(matches!(
            frame_name("9a"),
            Err(FrameNameError::BadStart { first: '9', .. })
        ));
        for bad in ["a b", "a;b", "a'b", "a\"b", "a<b", "a\nb", "kamera\u{e4}", "a-b", "a.b"] {
            assert!(
                matches!(frame_name(bad), Err(FrameNameError::BadCharacter { .. })),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn quoting_for_shell_python_and_xml() {
        assert_eq!(shell_word("it's"), r"'it'\''s'");
        assert_eq!(shell_word("$(rm -rf ~)"), "'$(rm -rf ~)'");
        assert_eq!(python_string("a'b\\c\n"), r"'a\'b\\c\u000a'");
        assert_eq!(xml_text(r#"a"b<c>&'d"#), "a&quot;b&lt;c&gt;&amp;&apos;d");
        assert_eq!(xml_text("x--y\u{1}"), "x-&#45;y\u{fffd}");
    }
}
