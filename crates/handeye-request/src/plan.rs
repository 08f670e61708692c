//! A plan as a user asks for it: the cell in rough words (degrees, millimetres, poses as seven
//! numbers), each option checked once, defaults filled in from the robot itself.

use crate::error::{Opt, RequestError};
use crate::quantity::Quantity;
use handeye::kinematics::{Chain, InverseKinematics, RobotModel};
use handeye::plan::Enough;
use handeye::{Setup, Transform};
use handeye_vision::{Camera, Cell, PlanSettings, Target, ViewLimits};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Stations planned when no count is given.
pub const DEFAULT_PLAN_STATIONS: usize = 12;
/// The most stations a plan has.
pub const MAX_PLAN_STATIONS: usize = 500;
/// Candidate views drawn.
pub const PLAN_ATTEMPTS: usize = 2000;
/// The expected corner noise when none is given, pixels: a good detector on a sharp picture.
pub const DEFAULT_PLAN_PIXEL_NOISE: f64 = 0.1;
/// The expected robot rotation noise when none is given, degrees (a real arm's 0.05–0.2°).
pub const DEFAULT_PLAN_ROBOT_ROT_DEG: f64 = 0.05;
/// The expected robot translation noise when none is given, millimetres (a real arm's 0.2–1 mm).
pub const DEFAULT_PLAN_ROBOT_TRANS_MM: f64 = 0.2;

/// What a user asks a plan for. Poses are `Transform`s already (parsed by [`crate::pose`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    /// The setup.
    pub setup: Setup,
    /// How many stations (default [`DEFAULT_PLAN_STATIONS`]).
    pub stations: Option<usize>,
    /// Plan as many as bring X's translation 1σ (root-sum-square) to this, millimetres.
    pub until_mm: Option<f64>,
    /// X, roughly (default: a camera 6 cm off the flange looking along it, eye-in-hand; one 1.2 m
    /// from the robot looking at its start pose, eye-to-hand).
    pub x: Option<Transform>,
    /// The board, roughly (default: on the table under the start pose, eye-in-hand; centred on the
    /// flange facing out of it, eye-to-hand).
    pub board_pose: Option<Transform>,
    /// The start configuration, degrees (prismatic joints: millimetres); default: the model's
    /// ready pose, or the middle of the limits.
    pub start_joints_deg: Option<Vec<f64>>,
    /// The board's largest tilt from the line of sight, degrees.
    pub max_tilt_deg: Option<f64>,
    /// The smallest side of a square in the picture, pixels.
    pub min_square_px: Option<f64>,
    /// How far inside the picture every corner is, pixels.
    pub margin_px: Option<f64>,
    /// The corners' expected noise, pixels.
    pub pixel_noise_px: Option<f64>,
    /// The robot's expected rotation noise, degrees.
    pub robot_rot_deg: Option<f64>,
    /// The robot's expected translation noise, millimetres.
    pub robot_trans_mm: Option<f64>,
    /// The floor's height, metres in the base frame (default: the table the board lies on, or the
    /// base's own plane, whichever is lower, eye-in-hand; the base's plane eye-to-hand).
    pub floor_z: Option<f64>,
    /// A keep-out box, `x0 y0 z0 x1 y1 z1` metres in the base frame.
    pub keep_out: Option<[f64; 6]>,
    /// The random seed of the candidate draw.
    pub seed: u64,
    /// A working point (sensor frame, metres) whose error the plan minimises.
    pub at: Option<Vector3<f64>>,
}

impl Default for PlanRequest {
    fn default() -> Self {
        PlanRequest {
            setup: Setup::EyeInHand,
            stations: None,
            until_mm: None,
            x: None,
            board_pose: None,
            start_joints_deg: None,
            max_tilt_deg: None,
            min_square_px: None,
            margin_px: None,
            pixel_noise_px: None,
            robot_rot_deg: None,
            robot_trans_mm: None,
            floor_z: None,
            keep_out: None,
            seed: 1,
            at: None,
        }
    }
}

/// `v`, or the quantity's default when not given, checked against its range.
fn checked(q: Quantity, option: Opt, v: Option<f64>) -> Result<f64, RequestError> {
    crate::request::checked(q, option, v.or(q.default_value()).unwrap_or(0.0))
}

/// A distortion-free pinhole camera by its horizontal field of view (degrees, above 1 and below
/// 179) and resolution (`WIDTHxHEIGHT`, 16 to 20000 pixels each), its principal point in the middle.
pub fn pinhole_camera(fov_deg: f64, resolution: &str) -> Result<Camera, RequestError> {
    if !(fov_deg.is_finite() && fov_deg > 1.0 && fov_deg < 179.0) {
        return Err(RequestError::Numbers {
            option: Opt::FieldOfView,
            given: fov_deg.to_string(),
            why: "is not a field of view: degrees, above 1 and below 179",
        });
    }
    let refuse = || RequestError::Numbers {
        option: Opt::Resolution,
        given: handeye_io::bounded(resolution, 40).into_owned(),
        why: "is not a resolution: WIDTHxHEIGHT, 16 to 20000 pixels each (640x480)",
    };
    let (w, h) = resolution.split_once(['x', 'X']).ok_or_else(refuse)?;
    let side = |s: &str| s.trim().parse::<u32>().ok().filter(|v| (16..=20000).contains(v));
    let (w, h) = (side(w).ok_or_else(refuse)?, side(h).ok_or_else(refuse)?);
    let f = 0.5 * f64::from(w) / (0.5 * fov_deg.to_radians()).tan();
    Ok(Camera::pinhole(
        w,
        h,
        f,
        f,
        0.5 * f64::from(w - 1),
        0.5 * f64::from(h - 1),
    ))
}

/// A plan's camera: a camera file, or a pinhole by field of view and resolution, or the camera
/// simulations render with (640 × 480, f = 610 px) when neither is given.
pub fn plan_camera(
    file: Option<&std::path::Path>,
    fov_deg: Option<f64>,
    resolution: Option<&str>,
) -> Result<Camera, RequestError> {
    match (file, fov_deg, resolution) {
        (Some(_), Some(_), _) => Err(RequestError::Conflict(Opt::Camera, Opt::FieldOfView)),
        (Some(path), None, _) => handeye_vision::read_camera(path).map_err(|error| RequestError::Camera {
            path: path.to_path_buf(),
            error,
        }),
        (None, Some(fov), Some(res)) => pinhole_camera(fov, res),
        (None, Some(_), None) => Err(RequestError::Numbers {
            option: Opt::Resolution,
            given: String::new(),
            why: "is needed with a field of view: WIDTHxHEIGHT",
        }),
        (None, None, Some(_)) => Err(RequestError::Numbers {
            option: Opt::FieldOfView,
            given: String::new(),
            why: "is needed with a resolution: degrees",
        }),
        (None, None, None) => Ok(handeye_vision::simulation_camera()),
    }
}

/// Why a recording could not be read for `plan --next`.
#[derive(Debug)]
pub enum RecordingError {
    /// The file (as a station file with sensor poses, and as one with pictures).
    Input(handeye_io::InputError),
    /// Its pictures.
    Pictures(Box<handeye_io::ImageStationFile>, handeye_vision::PictureError),
}

/// What has been recorded so far: a station file with sensor poses, or with pictures (an `image`
/// column and no sensor columns), whose boards are then found with `camera`. Pictures whose board
/// is not found are left out.
pub fn read_recording(
    path: &std::path::Path,
    target: &Target,
    camera: &Camera,
) -> Result<Vec<handeye::Station>, RecordingError> {
    let source = handeye_io::StationSource::file(path);
    let poses_error = match source.read() {
        Ok(file) => return Ok(file.stations),
        Err(e) => e,
    };
    let Ok((file, stations)) = handeye_vision::read_picture_source(&source) else {
        return Err(RecordingError::Input(poses_error));
    };
    let run = handeye_vision::detect_run(
        &stations,
        target,
        handeye_vision::CornerRefinement::default(),
        &handeye_vision::CameraChoice::Given(*camera),
    )
    .map_err(|e| RecordingError::Pictures(Box::new(file), e))?;
    Ok(run.posed(&stations))
}

/// The configuration to start from when none is given: a built-in model's ready pose, else the
/// middle of each joint's limits (0 where it has none).
pub fn start_configuration(chain: &Chain, model: Option<RobotModel>) -> Vec<f64> {
    match model {
        Some(m) => ready_pose(m),
        None => chain
            .joints
            .iter()
            .map(|j| j.limits.map_or(0.0, |l| 0.5 * (l.lower + l.upper)))
            .collect(),
    }
}

/// What each joint's value is multiplied by to be written in degrees (revolute, when `degrees`)
/// or millimetres (prismatic, when `millimetres`); 1 for radians and metres.
pub fn joint_scales(chain: &Chain, degrees: bool, millimetres: bool) -> Vec<f64> {
    chain
        .joints
        .iter()
        .map(|j| match (j.kind, degrees, millimetres) {
            (handeye::kinematics::JointKind::Revolute, true, _) => 180.0 / PI,
            (handeye::kinematics::JointKind::Prismatic, _, true) => 1e3,
            _ => 1.0,
        })
        .collect()
}

/// Inverse kinematics' first seed: the values given (written as `scales` says) when there is one
/// per joint, else [`start_configuration`]; `None` for a count that does not fit the chain.
pub fn joint_seed(chain: &Chain, model: Option<RobotModel>, given: Option<&[f64]>, scales: &[f64]) -> Option<Vec<f64>> {
    match given {
        Some(q) if q.len() == chain.joints.len() && q.iter().all(|v| v.is_finite()) => {
            Some(q.iter().zip(scales).map(|(v, s)| v / s).collect())
        }
        Some(_) => None,
        None => Some(start_configuration(chain, model)),
    }
}

/// The ready pose of a built-in model: UR's tool pointing down, the Panda's documented ready pose.
pub fn ready_pose(model: RobotModel) -> Vec<f64> {
    match model {
        RobotModel::Panda => vec![0.0, -FRAC_PI_4, 0.0, -3.0 * FRAC_PI_4, 0.0, FRAC_PI_2, FRAC_PI_4],
        _ => vec![0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
    }
}

fn rx(a: f64) -> Matrix3<f64> {
    handeye::geometry::exp_rotation(&(Vector3::x() * a))
}

/// The rotation whose z axis points along `look` with x level (perpendicular to the base's z).
fn looking(look: &Vector3<f64>) -> Matrix3<f64> {
    let z = look.normalize();
    let x = z.cross(&Vector3::z());
    let x = if x.norm() < 1e-6 { Vector3::x() } else { x.normalize() };
    Matrix3::from_columns(&[x, z.cross(&x), z])
}

impl PlanRequest {
    /// The cell and the settings, every option checked, defaults filled in: `chain` the robot's
    /// kinematics, `model` the built-in model it came from (for its ready pose).
    pub fn cell(
        &self,
        chain: &Chain,
        model: Option<RobotModel>,
        camera: Camera,
        target: Target,
    ) -> Result<(Cell, PlanSettings), RequestError> {
        let enough = match (self.stations, self.until_mm) {
            (Some(_), Some(_)) => return Err(RequestError::Conflict(Opt::Stations, Opt::UntilSigma)),
            (_, Some(mm)) => Enough::TranslationSigma {
                sigma: checked(Quantity::UntilSigma, Opt::UntilSigma, Some(mm))? * 1e-3,
                most: MAX_PLAN_STATIONS,
            },
            (n, None) => {
                let n = n.unwrap_or(DEFAULT_PLAN_STATIONS);
                if !(3..=MAX_PLAN_STATIONS).contains(&n) {
                    return Err(RequestError::Numbers {
                        option: Opt::Stations,
                        given: n.to_string(),
                        why: "is not a plan's size: from 3 to 500 stations",
                    });
                }
                Enough::Count(n)
            }
        };
        let home = match &self.start_joints_deg {
            Some(q) => {
                if q.len() != chain.joints.len() || !q.iter().all(|v| v.is_finite()) {
                    return Err(RequestError::Numbers {
                        option: Opt::StartJoints,
                        given: format!("{} values", q.len()),
                        why: "is not one finite value per joint of the robot",
                    });
                }
                chain
                    .joints
                    .iter()
                    .zip(q)
                    .map(|(j, v)| match j.kind {
                        handeye::kinematics::JointKind::Prismatic => v * 1e-3,
                        _ => v.to_radians(),
                    })
                    .collect()
            }
            None => start_configuration(chain, model),
        };
        if !chain.outside_limits(&home).is_empty() {
            return Err(RequestError::Numbers {
                option: Opt::StartJoints,
                given: "the start".into(),
                why: "is outside the robot's joint limits",
            });
        }
        let flange = chain.base_t_tip(&home).map_err(|_| RequestError::Numbers {
            option: Opt::StartJoints,
            given: "the start".into(),
            why: "does not fit the robot",
        })?;
        let (x, board_pose) = self.rough(&flange, &target);
        let limits = ViewLimits {
            margin_px: checked(Quantity::ViewMargin, Opt::ViewMargin, self.margin_px)?,
            max_tilt: checked(Quantity::MaxTilt, Opt::MaxTilt, self.max_tilt_deg)?.to_radians(),
            min_square_px: checked(Quantity::MinSquare, Opt::MinSquare, self.min_square_px)?,
        };
        let settings = PlanSettings {
            enough,
            limits,
            pixel_sigma: checked(
                Quantity::PixelNoise,
                Opt::PixelNoise,
                Some(self.pixel_noise_px.unwrap_or(DEFAULT_PLAN_PIXEL_NOISE)),
            )?,
            robot_rot: checked(
                Quantity::RobotRotationNoise,
                Opt::RobotRotationNoise,
                Some(self.robot_rot_deg.unwrap_or(DEFAULT_PLAN_ROBOT_ROT_DEG)),
            )?
            .to_radians(),
            robot_trans: checked(
                Quantity::RobotTranslationNoise,
                Opt::RobotTranslationNoise,
                Some(self.robot_trans_mm.unwrap_or(DEFAULT_PLAN_ROBOT_TRANS_MM)),
            )? * 1e-3,
            attempts: PLAN_ATTEMPTS,
            seed: self.seed,
            at: self.at,
            curve_to: match enough {
                Enough::Count(n) => (2 * n).clamp(20, MAX_PLAN_STATIONS),
                Enough::TranslationSigma { .. } => 0,
            },
        };
        let keep_out = match self.keep_out {
            Some(b) => {
                let (lo, hi) = (Vector3::new(b[0], b[1], b[2]), Vector3::new(b[3], b[4], b[5]));
                if !(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z) || b.iter().any(|v| !v.is_finite() || v.abs() > 100.0) {
                    return Err(RequestError::Numbers {
                        option: Opt::KeepOut,
                        given: format!("{b:?}"),
                        why: "is not a box: x0 y0 z0 x1 y1 z1 with each lower corner below the upper, metres",
                    });
                }
                Some((lo, hi))
            }
            None => None,
        };
        if let Some(z) = self.floor_z
            && (!z.is_finite() || z.abs() > 100.0)
        {
            return Err(RequestError::Numbers {
                option: Opt::Floor,
                given: z.to_string(),
                why: "is not a floor height: metres in the base frame, within 100 m",
            });
        }
        let floor_z = self.floor_z.unwrap_or(match self.setup {
            Setup::EyeInHand => board_pose.transform_point(&target.centre()).z.min(0.0),
            Setup::EyeToHand => 0.0,
        });
        Ok((
            Cell {
                setup: self.setup,
                ik: InverseKinematics::new(chain),
                home,
                x,
                target_pose: board_pose,
                camera,
                target,
                floor_z: Some(floor_z),
                keep_out,
            },
            settings,
        ))
    }

    /// X and the board pose given, or the defaults about the start pose `flange`.
    fn rough(&self, flange: &Transform, target: &Target) -> (Transform, Transform) {
        let centre = target.centre();
        let p = flange.translation;
        match self.setup {
            Setup::EyeInHand => {
                let x = self
                    .x
                    .unwrap_or_else(|| Transform::new(Matrix3::identity(), Vector3::new(0.0, 0.06, 0.06)));
                let board = self.board_pose.unwrap_or_else(|| {
                    // Face up on the table under the start pose, at least 0.45 m below the flange.
                    let r = rx(PI);
                    let at = Vector3::new(p.x, p.y, (p.z - 0.45).min(0.0));
                    Transform::new(r, at - r * centre)
                });
                (x, board)
            }
            Setup::EyeToHand => {
                let board = self.board_pose.unwrap_or_else(|| {
                    // On the flange, facing out of it, its centre 1 cm in front.
                    let r = rx(PI);
                    Transform::new(r, Vector3::new(0.0, 0.0, 0.01) - r * centre)
                });
                let x = self.x.unwrap_or_else(|| {
                    let out = Vector3::new(p.x, p.y, 0.0);
                    let out = if out.norm() < 1e-3 {
                        Vector3::x()
                    } else {
                        out.normalize()
                    };
                    let camera = p + out * 1.2 + Vector3::z() * 0.3;
                    Transform::new(looking(&(p - camera)), camera)
                });
                (x, board)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ur5e() -> Chain {
        RobotModel::Ur5e.table().chain()
    }

    fn board() -> Target {
        "chessboard:9x6:0.025".parse().unwrap()
    }

    #[test]
    fn defaults_give_a_plan_in_both_setups() {
        for (model, setup) in [
            (RobotModel::Ur5e, Setup::EyeInHand),
            (RobotModel::Panda, Setup::EyeToHand),
            (RobotModel::Panda, Setup::EyeInHand),
            (RobotModel::Ur5e, Setup::EyeToHand),
        ] {
            let req = PlanRequest {
                setup,
                stations: Some(8),
                ..PlanRequest::default()
            };
            let chain = model.table().chain();
            let (cell, settings) = req
                .cell(&chain, Some(model), handeye_vision::simulation_camera(), board())
                .unwrap();
            let plan = handeye_vision::plan(&cell, &settings, &[]).unwrap();
            assert_eq!(plan.stations.len(), 8, "{model} {setup}");
        }
    }

    #[test]
    fn bad_requests_name_the_option() {
        let cam = handeye_vision::simulation_camera;
        let bad = |req: PlanRequest| req.cell(&ur5e(), Some(RobotModel::Ur5e), cam(), board()).unwrap_err();
        let e = bad(PlanRequest {
            stations: Some(2),
            ..PlanRequest::default()
        });
        assert!(
            matches!(
                e,
                RequestError::Numbers {
                    option: Opt::Stations,
                    ..
                }
            ),
            "{e:?}"
        );
        let e = bad(PlanRequest {
            stations: Some(5),
            until_mm: Some(0.3),
            ..PlanRequest::default()
        });
        assert!(
            matches!(e, RequestError::Conflict(Opt::Stations, Opt::UntilSigma)),
            "{e:?}"
        );
        let e = bad(PlanRequest {
            max_tilt_deg: Some(95.0),
            ..PlanRequest::default()
        });
        assert!(
            matches!(
                e,
                RequestError::Value {
                    option: Opt::MaxTilt,
                    ..
                }
            ),
            "{e:?}"
        );
        let e = bad(PlanRequest {
            start_joints_deg: Some(vec![0.0; 5]),
            ..PlanRequest::default()
        });
        assert!(
            matches!(
                e,
                RequestError::Numbers {
                    option: Opt::StartJoints,
                    ..
                }
            ),
            "{e:?}"
        );
        let e = bad(PlanRequest {
            keep_out: Some([1.0, 0.0, 0.0, 0.0, 1.0, 1.0]),
            ..PlanRequest::default()
        });
        assert!(
            matches!(
                e,
                RequestError::Numbers {
                    option: Opt::KeepOut,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(matches!(
            pinhole_camera(60.0, "640by480"),
            Err(RequestError::Numbers {
                option: Opt::Resolution,
                ..
            })
        ));
        assert!(matches!(
            pinhole_camera(180.0, "640x480"),
            Err(RequestError::Numbers {
                option: Opt::FieldOfView,
                ..
            })
        ));
        let c = pinhole_camera(90.0, "640x480").unwrap();
        assert!((c.fx - 320.0).abs() < 1e-9 && c.width == 640 && c.height == 480);
        let e = bad(PlanRequest {
            floor_z: Some(f64::NAN),
            ..PlanRequest::default()
        });
        assert!(matches!(e, RequestError::Numbers { option: Opt::Floor, .. }), "{e:?}");
    }
}
