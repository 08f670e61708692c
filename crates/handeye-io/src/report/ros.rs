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
    let args = format!(
        "--x {} --y {} --z {} --qx {} --qy {} --qz {} --qw {} --frame-id {p} --child-frame-id {c}",
        t[0], t[1], t[2], q.x, q.y, q.z, q.w
    );
    let quoted: Vec<String> = args.split(' ').map(|a| format!("'{a}'")).collect();
    format!(
        "# {} from handeye ({} setup, method {}): {} → {}\nros2 run tf2_ros static_transform_publisher {args}\n\n\
         # In a ROS 2 Python launch file:\n\
         from launch import LaunchDescription\nfrom launch_ros.actions import Node\n\n\
         def generate_launch_description():\n    return LaunchDescription([\n        Node(\n            package='tf2_ros',\n\
         \x20           executable='static_transform_publisher',\n            name='handeye_{c}',\n\
         \x20           arguments=[{}],\n        ),\n    ])\n",
        report.transform.name,
        report.setup,
        report.method,
        p,
        c,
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
        parent = frames.parent,
        child = frames.child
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
}
