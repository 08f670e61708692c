//! Outputs to paste into ROS: a ROS 2 `static_transform_publisher` command and launch snippet, and a
//! URDF fixed joint, both publishing X between two named frames.

use super::model::Report;
use nalgebra::Matrix3;

/// Frame names for the ROS outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frames<'a> {
    /// The parent frame (X maps child points into it).
    pub parent: &'a str,
    /// The child frame.
    pub child: &'a str,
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

/// A `static_transform_publisher` command and a ROS 2 launch snippet publishing X.
pub fn ros2(report: &Report, frames: &Frames) -> String {
    let t = report.transform.translation;
    let q = report.transform.quaternion;
    let (p, c) = (frames.parent, frames.child);
    let args: Vec<String> = [
        "--x",
        &t[0].to_string(),
        "--y",
        &t[1].to_string(),
        "--z",
        &t[2].to_string(),
        "--qx",
        &q.x.to_string(),
        "--qy",
        &q.y.to_string(),
        "--qz",
        &q.z.to_string(),
        "--qw",
        &q.w.to_string(),
        "--frame-id",
        p,
        "--child-frame-id",
        c,
    ]
    .iter()
    .map(|a| a.to_string())
    .collect();
    // Names are meant to be checked by `frame_name` first; quoted all the same, so that no name can
    // run in a shell or end a Python string.
    let shell: Vec<String> = args
        .iter()
        .map(|a| {
            if a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./".contains(c)) {
                a.clone()
            } else {
                shell_word(a)
            }
        })
        .collect();
    let quoted: Vec<String> = args.iter().map(|a| python_string(a)).collect();
    let node: String = c
        .chars()
        .map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' })
        .collect();
    let comment = |name: &str| {
        name.chars()
            .map(|ch| if ch.is_control() { '\u{fffd}' } else { ch })
            .collect::<String>()
    };
    format!(
        "# {} from handeye ({} setup, method {}): {} → {}\nros2 run tf2_ros static_transform_publisher {}\n\n\
         # In a ROS 2 Python launch file:\n\
         from launch import LaunchDescription\nfrom launch_ros.actions import Node\n\n\
         def generate_launch_description():\n    return LaunchDescription([\n        Node(\n            package='tf2_ros',\n\
         \x20           executable='static_transform_publisher',\n            name='handeye_{node}',\n\
         \x20           arguments=[{}],\n        ),\n    ])\n",
        report.transform.name,
        report.setup,
        report.method,
        comment(p),
        comment(c),
        shell.join(" "),
        quoted.join(", ")
    )
}

/// A URDF fixed `<joint>` placing the child frame in the parent frame by X.
pub fn urdf(report: &Report, frames: &Frames) -> String {
    let t = report.transform.translation;
    let [r, p, y] = urdf_rpy(&report.transform.transform().rotation);
    format!(
        "<!-- {} from handeye ({} setup, method {}); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->\n\
         <joint name=\"{parent}_to_{child}\" type=\"fixed\">\n  <parent link=\"{parent}\"/>\n  <child link=\"{child}\"/>\n\
         \x20 <origin xyz=\"{} {} {}\" rpy=\"{r} {p} {y}\"/>\n</joint>\n",
        report.transform.name,
        report.setup,
        report.method,
        t[0],
        t[1],
        t[2],
        parent = xml_text(frames.parent),
        child = xml_text(frames.child)
    )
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
