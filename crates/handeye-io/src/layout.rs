//! How a station file's columns are written: the core layout, a robot controller's own convention, or
//! generic layouts of rotations, units and angles, for the robot (`robot_`) and sensor (`sensor_`)
//! columns.

use crate::error::{MAX_ANGLE_RAD, PoseError, Reason};
use handeye::{PoseSide, Station, Transform};
use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use std::fmt;

/// The input columns of the core format, in the order the contract lists them.
pub const COLUMNS: [&str; 14] = [
    "robot_tx",
    "robot_ty",
    "robot_tz",
    "robot_qw",
    "robot_qx",
    "robot_qy",
    "robot_qz",
    "sensor_tx",
    "sensor_ty",
    "sensor_tz",
    "sensor_qw",
    "sensor_qx",
    "sensor_qy",
    "sensor_qz",
];

/// How the robot pose columns are written: the core format, or a controller's own convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RobotFormat {
    /// `robot_tx robot_ty robot_tz` (m) and `robot_qw robot_qx robot_qy robot_qz` (unit quaternion).
    Quaternion,
    /// Universal Robots: `robot_x robot_y robot_z` (m) and `robot_rx robot_ry robot_rz`, the rotation
    /// vector (axis times angle, rad) that the controller's TCP pose shows.
    Ur,
    /// KUKA: `robot_X robot_Y robot_Z` (mm) and `robot_A robot_B robot_C` (deg), R = Rz(A)·Ry(B)·Rx(C).
    Kuka,
    /// ABB: `robot_x robot_y robot_z` (mm) and `robot_q1 robot_q2 robot_q3 robot_q4`, the quaternion
    /// w x y z of RAPID's orient.
    Abb,
    /// FANUC: `robot_X robot_Y robot_Z` (mm) and `robot_W robot_P robot_R` (deg), rotations about the
    /// fixed X, Y and Z axes in that order: R = Rz(R)·Ry(P)·Rx(W).
    Fanuc,
}

impl RobotFormat {
    /// Every format, in the order the CLI lists them.
    pub const ALL: [RobotFormat; 5] = [
        RobotFormat::Quaternion,
        RobotFormat::Ur,
        RobotFormat::Kuka,
        RobotFormat::Abb,
        RobotFormat::Fanuc,
    ];

    /// The name users give it (`--robot-format`, `robot_format=`).
    pub fn name(self) -> &'static str {
        match self {
            RobotFormat::Quaternion => "quaternion",
            RobotFormat::Ur => "ur",
            RobotFormat::Kuka => "kuka",
            RobotFormat::Abb => "abb",
            RobotFormat::Fanuc => "fanuc",
        }
    }

    /// The format of that name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        RobotFormat::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The robot pose columns this format reads.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            RobotFormat::Quaternion => &COLUMNS[..7],
            RobotFormat::Ur => &["robot_x", "robot_y", "robot_z", "robot_rx", "robot_ry", "robot_rz"],
            RobotFormat::Kuka => &["robot_X", "robot_Y", "robot_Z", "robot_A", "robot_B", "robot_C"],
            RobotFormat::Abb => &[
                "robot_x", "robot_y", "robot_z", "robot_q1", "robot_q2", "robot_q3", "robot_q4",
            ],
            RobotFormat::Fanuc => &["robot_X", "robot_Y", "robot_Z", "robot_W", "robot_P", "robot_R"],
        }
    }

    /// `t` as this format writes it (in [`RobotFormat::columns`] order), the inverse of
    /// [`RobotFormat::pose`]; a UR pose's translation in millimetres when `millimetres` (the
    /// pendant's), else metres. Euler angles come out with the middle one in [−90°, 90°].
    pub fn values(self, t: &Transform, millimetres: bool) -> Vec<f64> {
        let r = Rotation3::from_matrix_unchecked(t.rotation);
        let mm = t.translation * 1e3;
        let xyz = |v: Vector3<f64>| [v.x, v.y, v.z];
        // nalgebra's euler angles are (roll, pitch, yaw) of R = Rz(yaw) Ry(pitch) Rx(roll).
        let (roll, pitch, yaw) = r.euler_angles();
        let [roll, pitch, yaw] = [roll, pitch, yaw].map(f64::to_degrees);
        let [w, x, y, z] = t.quaternion_wxyz();
        match self {
            RobotFormat::Quaternion => [xyz(t.translation).as_slice(), &[w, x, y, z]].concat(),
            RobotFormat::Ur => {
                let v = r.scaled_axis();
                let at = if millimetres { mm } else { t.translation };
                [xyz(at), [v.x, v.y, v.z]].concat()
            }
            RobotFormat::Kuka => [xyz(mm), [yaw, pitch, roll]].concat(),
            RobotFormat::Abb => [xyz(mm).as_slice(), &[w, x, y, z]].concat(),
            RobotFormat::Fanuc => [xyz(mm), [roll, pitch, yaw]].concat(),
        }
    }

    /// `base_T_gripper` from this format's values (in [`RobotFormat::columns`] order).
    pub fn pose(self, v: &[f64]) -> Result<Transform, Reason> {
        let mm = Vector3::new(v[0], v[1], v[2]) * 1e-3;
        let m = Vector3::new(v[0], v[1], v[2]);
        let euler_zyx = |z: f64, y: f64, x: f64| {
            *(Rotation3::from_axis_angle(&Vector3::z_axis(), z.to_radians())
                * Rotation3::from_axis_angle(&Vector3::y_axis(), y.to_radians())
                * Rotation3::from_axis_angle(&Vector3::x_axis(), x.to_radians()))
            .matrix()
        };
        let quaternion = |t, q: [f64; 4]| {
            Transform::from_quaternion(t, q).map_err(|error| Reason::Quaternion {
                columns: self.columns()[3..].iter().map(|c| c.to_string()).collect(),
                error,
            })
        };
        let radians = |k: usize| {
            if self == RobotFormat::Ur {
                v[k]
            } else {
                v[k].to_radians()
            }
        };
        match self {
            RobotFormat::Ur | RobotFormat::Kuka | RobotFormat::Fanuc
                if let Some(radians) = (3..6).map(radians).find(|a| a.abs() > MAX_ANGLE_RAD) =>
            {
                Err(Reason::AngleOutOfRange { radians })
            }
            RobotFormat::Quaternion => quaternion(m, [v[3], v[4], v[5], v[6]]),
            RobotFormat::Ur => Ok(Transform::new(
                *Rotation3::new(Vector3::new(v[3], v[4], v[5])).matrix(),
                m,
            )),
            RobotFormat::Kuka => Ok(Transform::new(euler_zyx(v[3], v[4], v[5]), mm)),
            RobotFormat::Abb => quaternion(mm, [v[3], v[4], v[5], v[6]]),
            RobotFormat::Fanuc => Ok(Transform::new(euler_zyx(v[5], v[4], v[3]), mm)),
        }
    }
}

/// How a pose's rotation is written in generic columns (prefix `robot_` or `sensor_`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum RotationSpec {
    /// `_qw _qx _qy _qz`: a unit quaternion, columns named by component.
    Quaternion,
    /// `_q1 _q2 _q3 _q4`: a unit quaternion in w x y z order (`false`) or x y z w order (`true`).
    Ordered {
        /// Scalar last.
        xyzw: bool,
    },
    /// `_rx _ry _rz`: a rotation vector (axis times angle).
    RotationVector,
    /// `_a1 _a2 _a3`: Euler angles about the axes given (0 = x, 1 = y, 2 = z), in that order, each
    /// about the rotated frame's axis (intrinsic, `R = R₁(a1)·R₂(a2)·R₃(a3)`) or about the fixed
    /// frame's (extrinsic, `R = R₃(a3)·R₂(a2)·R₁(a1)`).
    Euler {
        /// The three axes, in the order the rotations are named.
        axes: [usize; 3],
        /// About the moving axes.
        intrinsic: bool,
    },
    /// `_r11 … _r33`: the 3×3 rotation matrix, row by row.
    Matrix3,
    /// `_m11 … _m44`: the whole 4×4 homogeneous matrix, row by row (no `_t` columns).
    Matrix4,
}

impl RotationSpec {
    /// Parses `quaternion`, `quaternion-wxyz`, `quaternion-xyzw`, `rotvec`, `euler-zyx-intrinsic`
    /// (any three of x, y, z; `-extrinsic` for fixed axes), `matrix3`, `matrix4`.
    pub fn parse(s: &str) -> Result<Self, UnknownRotationLayout> {
        match s {
            "quaternion" => return Ok(RotationSpec::Quaternion),
            "quaternion-wxyz" => return Ok(RotationSpec::Ordered { xyzw: false }),
            "quaternion-xyzw" => return Ok(RotationSpec::Ordered { xyzw: true }),
            "rotvec" => return Ok(RotationSpec::RotationVector),
            "matrix3" => return Ok(RotationSpec::Matrix3),
            "matrix4" => return Ok(RotationSpec::Matrix4),
            _ => {}
        }
        let usage = || UnknownRotationLayout { name: s.to_string() };
        let parts: Vec<&str> = s.split('-').collect();
        let ["euler", seq, kind] = parts.as_slice() else {
            return Err(usage());
        };
        let intrinsic = match *kind {
            "intrinsic" => true,
            "extrinsic" => false,
            _ => return Err(usage()),
        };
        let axes: Vec<usize> = seq.chars().filter_map(|c| "xyz".find(c)).collect();
        if seq.len() != 3 || axes.len() != 3 || axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(usage());
        }
        Ok(RotationSpec::Euler {
            axes: [axes[0], axes[1], axes[2]],
            intrinsic,
        })
    }
}

/// A rotation layout name that does not exist.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownRotationLayout {
    /// What was asked for.
    pub name: String,
}

impl fmt::Display for UnknownRotationLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "'{}' is not a rotation layout: use quaternion, quaternion-wxyz, quaternion-xyzw, rotvec, \
             euler-<three of x y z>-intrinsic|extrinsic (e.g. euler-zyx-intrinsic), matrix3 or matrix4",
            self.name
        )
    }
}

impl std::error::Error for UnknownRotationLayout {}

/// A pose in generic columns: translation `_tx _ty _tz` (except for 4×4 matrices) and a rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PoseSpec {
    /// How the rotation is written.
    pub rotation: RotationSpec,
    /// Translations in millimetres (else metres).
    pub millimetres: bool,
    /// Angles (rotation vectors, Euler angles) in degrees (else radians).
    pub degrees: bool,
}

impl PoseSpec {
    /// The core format: metres and a `_qw _qx _qy _qz` quaternion.
    pub const CORE: PoseSpec = PoseSpec {
        rotation: RotationSpec::Quaternion,
        millimetres: false,
        degrees: false,
    };

    /// This layout's column names for one side.
    pub fn columns(&self, side: PoseSide) -> Vec<String> {
        let prefix = side.name();
        let names: Vec<String> = match self.rotation {
            RotationSpec::Quaternion => ["qw", "qx", "qy", "qz"].map(String::from).to_vec(),
            RotationSpec::Ordered { .. } => ["q1", "q2", "q3", "q4"].map(String::from).to_vec(),
            RotationSpec::RotationVector => ["rx", "ry", "rz"].map(String::from).to_vec(),
            RotationSpec::Euler { .. } => ["a1", "a2", "a3"].map(String::from).to_vec(),
            RotationSpec::Matrix3 => (1..=3).flat_map(|i| (1..=3).map(move |j| format!("r{i}{j}"))).collect(),
            RotationSpec::Matrix4 => (1..=4).flat_map(|i| (1..=4).map(move |j| format!("m{i}{j}"))).collect(),
        };
        let translation = if self.rotation == RotationSpec::Matrix4 {
            vec![]
        } else {
            vec!["tx", "ty", "tz"]
        };
        translation
            .into_iter()
            .map(String::from)
            .chain(names)
            .map(|n| format!("{prefix}_{n}"))
            .collect()
    }

    /// One side's pose from the values of [`PoseSpec::columns`], in that order.
    pub fn pose(&self, side: PoseSide, v: &[f64]) -> Result<Transform, Reason> {
        let unit = if self.millimetres { 1e-3 } else { 1.0 };
        let angle = |a: f64| if self.degrees { a.to_radians() } else { a };
        let t = Vector3::new(v[0], v[1], v[2]) * unit;
        let checked = |r: Matrix3<f64>, t| Transform::checked(r, t).map_err(|defect| Reason::NotARotation { defect });
        match self.rotation {
            RotationSpec::Quaternion | RotationSpec::Ordered { .. } => {
                let scalar_last = self.rotation == RotationSpec::Ordered { xyzw: true };
                let wxyz = if scalar_last {
                    [v[6], v[3], v[4], v[5]]
                } else {
                    [v[3], v[4], v[5], v[6]]
                };
                Transform::from_quaternion(t, wxyz).map_err(|error| Reason::Quaternion {
                    columns: self.columns(side).split_off(3),
                    error,
                })
            }
            RotationSpec::RotationVector | RotationSpec::Euler { .. }
                if let Some(radians) = (3..6).map(|k| angle(v[k])).find(|a| a.abs() > MAX_ANGLE_RAD) =>
            {
                Err(Reason::AngleOutOfRange { radians })
            }
            RotationSpec::RotationVector => {
                let r = Vector3::new(angle(v[3]), angle(v[4]), angle(v[5]));
                Ok(Transform::new(*Rotation3::new(r).matrix(), t))
            }
            RotationSpec::Euler { axes, intrinsic } => {
                let unit_axes = [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()];
                let r = |k: usize| Rotation3::from_axis_angle(&unit_axes[axes[k]], angle(v[3 + k]));
                let m = if intrinsic {
                    r(0) * r(1) * r(2)
                } else {
                    r(2) * r(1) * r(0)
                };
                Ok(Transform::new(*m.matrix(), t))
            }
            RotationSpec::Matrix3 => checked(Matrix3::from_row_slice(&v[3..12]), t),
            RotationSpec::Matrix4 => {
                let m = Matrix4::from_row_slice(&v[..16]);
                let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
                if (bottom[0].abs() + bottom[1].abs() + bottom[2].abs() + (bottom[3] - 1.0).abs()) > 1e-9 {
                    return Err(Reason::BottomRow { row: bottom });
                }
                let t = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]) * unit;
                checked(m.fixed_view::<3, 3>(0, 0).into_owned(), t)
            }
        }
    }
}

/// The frames a robot's poses are given between: its base and its flange (or tool).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotFrames {
    /// The frame the poses are in.
    pub base: String,
    /// The frame the poses are of.
    pub gripper: String,
}

/// Every column of a station file and how to read them: the robot pose (a controller's convention,
/// or generic columns) and the sensor pose (generic columns).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Layout {
    /// A controller's convention for the robot pose; `Quaternion` means the generic `robot` spec.
    pub robot_format: RobotFormat,
    /// The robot pose's generic columns, when `robot_format` is `Quaternion`.
    pub robot: PoseSpec,
    /// The sensor pose's generic columns.
    pub sensor: PoseSpec,
}

impl Layout {
    /// The core format.
    pub const CORE: Layout = Layout {
        robot_format: RobotFormat::Quaternion,
        robot: PoseSpec::CORE,
        sensor: PoseSpec::CORE,
    };

    /// The robot pose columns.
    pub fn robot_columns(&self) -> Vec<String> {
        match self.robot_format {
            RobotFormat::Quaternion => self.robot.columns(PoseSide::Robot),
            f => f.columns().iter().map(|c| c.to_string()).collect(),
        }
    }

    /// The sensor pose columns.
    pub fn sensor_columns(&self) -> Vec<String> {
        self.sensor.columns(PoseSide::Sensor)
    }

    /// All columns: the robot's, then the sensor's.
    pub fn columns(&self) -> Vec<String> {
        [self.robot_columns(), self.sensor_columns()].concat()
    }

    /// The robot pose `base_T_gripper` from the values of [`Layout::robot_columns`], in that order.
    pub fn robot_pose(&self, v: &[f64]) -> Result<Transform, PoseError> {
        let robot = match self.robot_format {
            RobotFormat::Quaternion => self.robot.pose(PoseSide::Robot, v),
            // The pendant shows millimetres where the controller's scripts use metres: the UR
            // format's translation is in `--units`.
            RobotFormat::Ur if self.robot.millimetres => {
                let mut metres = v.to_vec();
                metres.iter_mut().take(3).for_each(|t| *t *= 1e-3);
                RobotFormat::Ur.pose(&metres)
            }
            f => f.pose(v),
        };
        robot.map_err(|reason| PoseError {
            side: PoseSide::Robot,
            reason,
        })
    }

    /// A station from the values of [`Layout::columns`], in that order.
    pub fn station(&self, v: &[f64]) -> Result<Station, PoseError> {
        let n = self.robot_columns().len();
        let robot = self.robot_pose(&v[..n])?;
        let sensor = self
            .sensor
            .pose(PoseSide::Sensor, &v[n..])
            .map_err(|reason| PoseError {
                side: PoseSide::Sensor,
                reason,
            })?;
        Ok(Station {
            base_T_gripper: robot,
            sensor_T_target: sensor,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::InputError;

    /// Worked examples, one per controller convention: a rotation of 90° about base z, then one
    /// whose axis and angle are known in closed form.
    #[test]
    fn vendor_conventions() {
        let rz90 = nalgebra::Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let close = |t: &Transform, r: &nalgebra::Matrix3<f64>, p: [f64; 3]| {
            assert!((t.rotation - r).abs().max() < 1e-15, "{}", t.rotation);
            assert!((t.translation - Vector3::from(p)).norm() < 1e-15, "{}", t.translation);
        };
        let h = std::f64::consts::FRAC_PI_2;
        close(
            &RobotFormat::Ur.pose(&[0.1, 0.2, 0.3, 0.0, 0.0, h]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        close(
            &RobotFormat::Kuka.pose(&[100.0, 200.0, 300.0, 90.0, 0.0, 0.0]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        let s = 0.5f64.sqrt();
        close(
            &RobotFormat::Abb.pose(&[100.0, 200.0, 300.0, s, 0.0, 0.0, s]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        close(
            &RobotFormat::Fanuc.pose(&[100.0, 200.0, 300.0, 0.0, 0.0, 90.0]).unwrap(),
            &rz90,
            [0.1, 0.2, 0.3],
        );
        // KUKA A, B, C = 0, 90, 0 is a quarter turn about y; FANUC W, P, R = 90, 0, 0 one about x.
        let ry90 = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
        let rx90 = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        close(
            &RobotFormat::Kuka.pose(&[0.0, 0.0, 0.0, 0.0, 90.0, 0.0]).unwrap(),
            &ry90,
            [0.0; 3],
        );
        close(
            &RobotFormat::Fanuc.pose(&[0.0, 0.0, 0.0, 90.0, 0.0, 0.0]).unwrap(),
            &rx90,
            [0.0; 3],
        );
        // Order matters: KUKA (A, B, C) = (90, 90, 0) is Rz(90)·Ry(90), not Ry(90)·Rz(90).
        close(
            &RobotFormat::Kuka.pose(&[0.0, 0.0, 0.0, 90.0, 90.0, 0.0]).unwrap(),
            &(rz90 * ry90),
            [0.0; 3],
        );
        // UR: the rotation vector (1, 1, 1)·(2π/3)/√3 is the cyclic permutation x → y → z.
        let a = 2.0 * std::f64::consts::PI / 3.0 / 3f64.sqrt();
        let cyclic = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        close(
            &RobotFormat::Ur.pose(&[0.0, 0.0, 0.0, a, a, a]).unwrap(),
            &cyclic,
            [0.0; 3],
        );
        let err = RobotFormat::Abb.pose(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(
            matches!(&err, Reason::Quaternion { columns, error } if columns[0] == "robot_q1" && error.norm == 2.0),
            "{err:?}"
        );
    }

    #[test]
    fn generic_rotation_layouts() {
        assert_eq!(
            RotationSpec::parse("euler-zyx-intrinsic"),
            Ok(RotationSpec::Euler {
                axes: [2, 1, 0],
                intrinsic: true
            })
        );
        assert_eq!(
            RotationSpec::parse("euler-zxz-extrinsic"),
            Ok(RotationSpec::Euler {
                axes: [2, 0, 2],
                intrinsic: false
            })
        );
        for bad in [
            "euler-zzx-intrinsic",
            "euler-zy-intrinsic",
            "euler-zyx",
            "euler-abc-intrinsic",
            "quat",
            "",
        ] {
            assert!(RotationSpec::parse(bad).is_err(), "{bad}");
        }
        // Intrinsic z-y-x equals extrinsic x-y-z with the angles reversed.
        let spec = |rotation| PoseSpec {
            rotation,
            millimetres: false,
            degrees: true,
        };
        let a = spec(RotationSpec::parse("euler-zyx-intrinsic").unwrap())
            .pose(PoseSide::Robot, &[0.0, 0.0, 0.0, 30.0, 20.0, 10.0])
            .unwrap();
        let b = spec(RotationSpec::parse("euler-xyz-extrinsic").unwrap())
            .pose(PoseSide::Robot, &[0.0, 0.0, 0.0, 10.0, 20.0, 30.0])
            .unwrap();
        assert!((a.rotation - b.rotation).abs().max() < 1e-15);
        // Matrices must be rotations, and a 4×4 must end in 0 0 0 1.
        let m3 = spec(RotationSpec::Matrix3);
        let err = m3
            .pose(
                PoseSide::Sensor,
                &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0],
            )
            .unwrap_err();
        let message = InputError::in_pose(
            "f.csv",
            Some(2),
            PoseError {
                side: PoseSide::Sensor,
                reason: err,
            },
        )
        .to_string();
        assert!(
            message.starts_with("f.csv:2: sensor rotation columns are not a rotation matrix")
                && message.contains("determinant"),
            "{message}"
        );
        let m4 = PoseSpec {
            rotation: RotationSpec::Matrix4,
            millimetres: true,
            degrees: false,
        };
        let mut v = [
            1.0, 0.0, 0.0, 100.0, 0.0, 1.0, 0.0, 200.0, 0.0, 0.0, 1.0, 300.0, 0.0, 0.0, 0.0, 1.0,
        ];
        assert_eq!(
            m4.pose(PoseSide::Robot, &v).unwrap().translation,
            Vector3::new(0.1, 0.2, 0.3)
        );
        v[15] = 2.0;
        assert_eq!(
            m4.pose(PoseSide::Robot, &v).unwrap_err(),
            Reason::BottomRow {
                row: [0.0, 0.0, 0.0, 2.0]
            }
        );
        let xyzw = PoseSpec {
            rotation: RotationSpec::Ordered { xyzw: true },
            millimetres: false,
            degrees: false,
        };
        let s = 0.5f64.sqrt();
        let q = xyzw.pose(PoseSide::Robot, &[0.0, 0.0, 0.0, 0.0, 0.0, s, s]).unwrap();
        assert!(
            (q.rotation - nalgebra::Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0))
                .abs()
                .max()
                < 1e-15
        );
    }

    #[test]
    fn unknown_layouts_say_what_is_valid() {
        let e = RotationSpec::parse("quat").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("'quat' is not a rotation layout: use quaternion,"),
            "{e}"
        );
    }

    /// A quaternion's error names its own columns, not the translation's.
    #[test]
    fn quaternion_errors_name_the_quaternion_columns() {
        let err = PoseSpec::CORE
            .pose(PoseSide::Sensor, &[0.0, 0.0, 0.0, 1.1, 0.0, 0.0, 0.0])
            .unwrap_err();
        let Reason::Quaternion { columns, .. } = err else {
            panic!("{err:?}")
        };
        assert_eq!(columns, ["sensor_qw", "sensor_qx", "sensor_qy", "sensor_qz"]);
    }

    /// Every controller's convention writes what it reads: `values` undoes `pose` (UR in m and in
    /// mm), away from and at Euler angles' gimbal lock.
    #[test]
    fn each_format_writes_what_it_reads() {
        let h = std::f64::consts::FRAC_PI_2;
        for (axis, angle) in [
            (Vector3::new(0.3, -0.5, 0.8), 2.1),
            (Vector3::new(1.0, 0.0, 0.0), 0.0),
            (Vector3::new(0.0, 1.0, 0.0), h),
            (Vector3::new(0.2, 0.1, -1.0), 3.1),
        ] {
            let t = Transform::new(
                *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).matrix(),
                Vector3::new(0.4, -0.25, 0.9),
            );
            for format in RobotFormat::ALL {
                for millimetres in [false, true] {
                    let mut v = format.values(&t, millimetres);
                    if format == RobotFormat::Ur && millimetres {
                        v.iter_mut().take(3).for_each(|x| *x *= 1e-3);
                    }
                    let back = format.pose(&v).unwrap();
                    assert!(
                        (back.rotation - t.rotation).abs().max() < 1e-9,
                        "{format:?} {axis} {angle}"
                    );
                    assert!((back.translation - t.translation).norm() < 1e-12, "{format:?}");
                }
            }
        }
    }

    /// UR pendant values are in mm; `--units mm` was silently ignored with the UR format.
    #[test]
    fn ur_translations_follow_the_units() {
        let v = [100.0, -250.0, 400.0, 0.1, 0.2, 0.3];
        let layout = |millimetres| Layout {
            robot_format: RobotFormat::Ur,
            robot: PoseSpec {
                millimetres,
                ..PoseSpec::CORE
            },
            ..Layout::CORE
        };
        let mm = layout(true).robot_pose(&v).unwrap();
        let m = layout(false).robot_pose(&[0.1, -0.25, 0.4, 0.1, 0.2, 0.3]).unwrap();
        assert!((mm.translation - m.translation).norm() < 1e-15);
        assert_eq!(mm.rotation, m.rotation);
        assert_eq!(layout(false).robot_pose(&v).unwrap().translation.x, 100.0);
    }

    /// Found by fuzzing: a rotation vector of 1.8e280 rad (UR's, or generic in degrees) gave a NaN
    /// rotation matrix. Angles beyond ±10,000 rad are refused, for every convention with angles.
    #[test]
    fn absurd_angles_are_refused() {
        let mut v = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0];
        v[5] = 1.8e280;
        for format in [RobotFormat::Ur, RobotFormat::Kuka, RobotFormat::Fanuc] {
            assert!(
                matches!(format.pose(&v), Err(Reason::AngleOutOfRange { .. })),
                "{format:?}"
            );
        }
        for rotation in [
            RotationSpec::RotationVector,
            RotationSpec::Euler {
                axes: [2, 1, 0],
                intrinsic: true,
            },
        ] {
            for degrees in [false, true] {
                let spec = PoseSpec {
                    rotation,
                    millimetres: false,
                    degrees,
                };
                assert!(matches!(
                    spec.pose(PoseSide::Sensor, &v),
                    Err(Reason::AngleOutOfRange { .. })
                ));
                let fine = spec.pose(PoseSide::Sensor, &[0.0, 0.0, 0.0, 9999.0, 0.0, 0.0]);
                assert!(
                    fine.is_ok(),
                    "{rotation:?} {degrees}: 9999 is within the bound either way"
                );
            }
        }
    }
}
