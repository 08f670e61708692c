//! Planning a recording: stations the robot can reach, where the camera sees the whole board well,
//! chosen to be as informative about X as the robot allows ([`handeye::plan`]), in a short joint
//! order.
//!
//! Candidate views are drawn in the camera's frame: the board's centre at a depth between where it
//! just fits the picture and where a square still spans `min_square_px`, anywhere in the middle of
//! the picture, turned up to `max_tilt` from the line of sight and at any roll. Each becomes a robot
//! pose through the rough X and board pose, then joint values by inverse kinematics (the solution
//! nearest the home configuration, so neighbours share a branch). A view is kept when it is reachable
//! within the limits, clear of the floor and the keep-out box, and the whole board lies in the picture
//! with the margin. Its sensor covariance is PnP's, σ² (JᵀJ)⁻¹ from the corners' pixels.

use crate::camera::Camera;
use crate::pnp::pose_covariance;
use crate::render::board_in_view;
use crate::target::Target;
use handeye::geometry::exp_rotation;
use handeye::kinematics::{InverseKinematics, joint_distance};
use handeye::plan::{Criterion, Enough, PlanModel, PlannedView, Selection, select};
use handeye::{Setup, Station, Transform, Uncertainty};
use nalgebra::{Matrix3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;

/// The cell as the user roughly describes it.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The setup.
    pub setup: Setup,
    /// The robot's inverse kinematics (chain and solver).
    pub ik: InverseKinematics,
    /// The configuration the robot starts from: the IK branch every station is taken nearest to.
    pub home: Vec<f64>,
    /// X, roughly: `gripper_T_sensor` eye-in-hand, `base_T_sensor` eye-to-hand.
    pub x: Transform,
    /// The board, roughly: `base_T_target` eye-in-hand (on the table), `gripper_T_target` eye-to-hand
    /// (on the flange).
    pub target_pose: Transform,
    /// The camera.
    pub camera: Camera,
    /// The board.
    pub target: Target,
    /// No joint, tip or camera may come below this height (base frame z, metres).
    pub floor_z: Option<f64>,
    /// No joint, tip or camera may come inside this box (base frame, lower and upper corner, metres).
    pub keep_out: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// What makes a view usable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewLimits {
    /// Every corner this many pixels inside the picture.
    pub margin_px: f64,
    /// The board turned at most this far from the line of sight, radians.
    pub max_tilt: f64,
    /// Every square's side at least this many pixels.
    pub min_square_px: f64,
}

/// How to plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSettings {
    /// How many stations.
    pub enough: Enough,
    /// What makes a view usable.
    pub limits: ViewLimits,
    /// The corners' pixel noise σ expected.
    pub pixel_sigma: f64,
    /// The robot's rotation noise σ expected, radians.
    pub robot_rot: f64,
    /// The robot's translation noise σ expected, metres.
    pub robot_trans: f64,
    /// How many candidate views to draw.
    pub attempts: usize,
    /// The random seed of the draw: the same seed gives the same plan.
    pub seed: u64,
    /// The prediction curve runs to this many stations.
    pub curve_to: usize,
    /// A working point (sensor frame, metres) whose error the choice minimises; `None`: points at
    /// the board's typical distance in every direction.
    pub at: Option<Vector3<f64>>,
}

/// One planned station.
#[derive(Debug, Clone, PartialEq)]
#[allow(non_snake_case)]
pub struct PlannedStation {
    /// The joint values, chain order (radians, metres).
    pub joints: Vec<f64>,
    /// Forward kinematics of the joints.
    pub base_T_gripper: Transform,
    /// The board pose the camera should see there (with the rough X and board pose).
    pub sensor_T_target: Transform,
}

/// Why candidate views were turned down, counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rejections {
    /// Part of the board outside the picture (or its margin).
    pub out_of_view: usize,
    /// Squares smaller than asked for.
    pub too_small: usize,
    /// Beyond the tilt asked for.
    pub too_tilted: usize,
    /// No joint values reach the pose within the limits.
    pub unreachable: usize,
    /// Below the floor or inside the keep-out box.
    pub blocked: usize,
}

/// A plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The stations, in the order to drive to them.
    pub stations: Vec<PlannedStation>,
    /// X's predicted 1σ with the recorded stations and the plan.
    pub uncertainty: Option<Uncertainty>,
    /// X's predicted 1σ with the recorded stations alone (`None` for a plan from nothing).
    pub before: Option<Uncertainty>,
    /// X's predicted 1σ for the best k stations, k from 1 up (as the greedy choice grows).
    pub curve: Vec<(usize, Uncertainty)>,
    /// Candidate views drawn.
    pub tried: usize,
    /// Candidate views usable.
    pub usable: usize,
    /// Why the others were not.
    pub rejections: Rejections,
}

/// Why no plan was made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// Fewer usable views than stations asked for.
    #[error(
        "only {usable} of {tried} candidate views are usable, {wanted} needed: {} out of view, {} with squares below the size asked for, {} beyond the tilt, {} out of the robot's reach, {} below the floor or in the keep-out box",
        rejections.out_of_view,
        rejections.too_small,
        rejections.too_tilted,
        rejections.unreachable,
        rejections.blocked
    )]
    TooFewViews {
        /// Usable views.
        usable: usize,
        /// Drawn.
        tried: usize,
        /// Needed.
        wanted: usize,
        /// Why the others were not.
        rejections: Rejections,
    },
    /// The home configuration does not fit the chain.
    #[error("the start configuration has {got} joint values; the robot has {need} joints")]
    Home {
        /// Given.
        got: usize,
        /// Needed.
        need: usize,
    },
}

/// The rotation whose z axis is `z` (unit), turned by `roll` about it.
fn frame_with_z(z: &Vector3<f64>, roll: f64) -> Matrix3<f64> {
    let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = helper.cross(z).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, *z]) * exp_rotation(&(Vector3::z() * roll))
}

impl Cell {
    /// The robot pose at which the camera sees the board at `sensor_t_target`.
    pub fn robot_pose(&self, sensor_t_target: &Transform) -> Transform {
        self.setup
            .robot_pose_seeing(sensor_t_target, &self.x, &self.target_pose)
    }

    /// The board pose the camera sees from robot pose `base_t_gripper`.
    pub fn sensor_pose(&self, base_t_gripper: &Transform) -> Transform {
        self.setup.sensor_pose(base_t_gripper, &self.x, &self.target_pose)
    }

    /// The planner's model of the cell under `settings`' noise.
    pub fn model(&self, settings: &PlanSettings) -> PlanModel {
        PlanModel {
            setup: self.setup,
            x: self.x,
            target: self.target_pose,
            robot_rot: settings.robot_rot,
            robot_trans: settings.robot_trans,
        }
    }

    /// The sensor covariance of a view of the board at `sensor_t_target`, from its corners' pixels.
    pub fn view_covariance(&self, sensor_t_target: &Transform, pixel_sigma: f64) -> Option<nalgebra::Matrix6<f64>> {
        let object = self.target.object_points();
        let pixels: Vec<Vector2<f64>> = object
            .iter()
            .map(|o| self.camera.project(&sensor_t_target.transform_point(o)))
            .collect::<Option<_>>()?;
        pose_covariance(&self.camera, sensor_t_target, &object, &pixels, pixel_sigma)
    }

    /// Whether every point the robot and its sensor occupy is above the floor and outside the box.
    fn clear(&self, q: &[f64], base_t_gripper: &Transform) -> bool {
        // The first joint's frame turns about the base and stays where the robot stands.
        let Ok(mut points): Result<Vec<Vector3<f64>>, _> = self
            .ik
            .chain()
            .joint_frames(q)
            .map(|f| f.iter().skip(1).map(|t| t.translation).collect())
        else {
            return false;
        };
        points.push(match self.setup {
            Setup::EyeInHand => (*base_t_gripper * self.x).translation,
            Setup::EyeToHand => (*base_t_gripper * self.target_pose).transform_point(&self.target.centre()),
        });
        points.iter().all(|p| {
            self.floor_z.is_none_or(|z| p.z >= z)
                && self.keep_out.is_none_or(|(lo, hi)| {
                    !(p.x > lo.x && p.y > lo.y && p.z > lo.z && p.x < hi.x && p.y < hi.y && p.z < hi.z)
                })
        })
    }

    /// The smallest side of a square in the picture, pixels.
    fn smallest_square_px(&self, sensor_t_target: &Transform) -> f64 {
        let (cols, rows) = self.target.grid();
        let (cols, rows) = (cols as usize, rows as usize);
        let px: Vec<Option<Vector2<f64>>> = self
            .target
            .object_points()
            .iter()
            .map(|o| self.camera.project(&sensor_t_target.transform_point(o)))
            .collect();
        let mut smallest = f64::INFINITY;
        for r in 0..rows {
            for c in 0..cols {
                let here = px[r * cols + c];
                for next in [
                    (c + 1 < cols).then(|| px[r * cols + c + 1]),
                    (r + 1 < rows).then(|| px[(r + 1) * cols + c]),
                ]
                .into_iter()
                .flatten()
                {
                    match (here, next) {
                        (Some(a), Some(b)) => smallest = smallest.min((a - b).norm()),
                        _ => return 0.0,
                    }
                }
            }
        }
        smallest
    }

    /// A random view of the board in the camera's frame.
    fn draw_view(&self, limits: &ViewLimits, rng: &mut impl Rng) -> Transform {
        let cam = &self.camera;
        let f = cam.fx.min(cam.fy);
        let (w, h) = self.target.extent();
        let fits = f * w.hypot(h) / (cam.width.min(cam.height) as f64 - 2.0 * limits.margin_px).max(1.0);
        let small = f * self.target.square() / limits.min_square_px;
        let (lo, hi) = (0.6 * fits, small.max(0.6 * fits * 1.01));
        let depth = rng.random_range(lo..hi);
        let px = Vector2::new(
            cam.cx + (rng.random::<f64>() - 0.5) * 0.5 * cam.width as f64,
            cam.cy + (rng.random::<f64>() - 0.5) * 0.5 * cam.height as f64,
        );
        let ray = cam.undistort(&px);
        let centre = Vector3::new(ray.x, ray.y, 1.0) * depth;
        let sight = centre.normalize();
        // Tilt uniform over the cap's area, so steep views are drawn as often as they are many.
        let cos_max = limits.max_tilt.cos();
        let tilt = (1.0 - rng.random::<f64>() * (1.0 - cos_max)).acos();
        let azimuth = rng.random_range(-PI..PI);
        let normal = frame_with_z(&sight, azimuth) * Vector3::new(tilt.sin(), 0.0, tilt.cos());
        let r = frame_with_z(&normal, rng.random_range(-PI..PI));
        Transform::new(r, centre - r * self.target.centre())
    }

    /// The view's station, or why it is not usable.
    fn station(&self, obj: &Transform, limits: &ViewLimits, why: &mut Rejections) -> Option<PlannedStation> {
        if !board_in_view(&self.camera, &self.target, obj, limits.margin_px) {
            why.out_of_view += 1;
            return None;
        }
        let centre = obj.transform_point(&self.target.centre());
        if obj.rotation.column(2).dot(&centre.normalize()) < limits.max_tilt.cos() - 1e-12 {
            why.too_tilted += 1;
            return None;
        }
        if self.smallest_square_px(obj) < limits.min_square_px {
            why.too_small += 1;
            return None;
        }
        let pose = self.robot_pose(obj);
        let Some(q) = self.ik.reach(&pose, &self.home) else {
            why.unreachable += 1;
            return None;
        };
        let Ok(base_t_gripper) = self.ik.chain().base_t_tip(&q) else {
            why.unreachable += 1;
            return None;
        };
        if !self.clear(&q, &base_t_gripper) {
            why.blocked += 1;
            return None;
        }
        Some(PlannedStation {
            joints: q,
            sensor_T_target: self.sensor_pose(&base_t_gripper),
            base_T_gripper: base_t_gripper,
        })
    }
}

/// Plans stations for `cell` under `settings`, after the `recorded` ones (none for a plan from
/// nothing).
pub fn plan(cell: &Cell, settings: &PlanSettings, recorded: &[Station]) -> Result<Plan, PlanError> {
    let need = cell.ik.chain().joints.len();
    if cell.home.len() != need {
        return Err(PlanError::Home {
            got: cell.home.len(),
            need,
        });
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
    let mut rejections = Rejections::default();
    let mut stations = vec![];
    let mut views = vec![];
    for _ in 0..settings.attempts {
        let obj = cell.draw_view(&settings.limits, &mut rng);
        let Some(s) = cell.station(&obj, &settings.limits, &mut rejections) else {
            continue;
        };
        let Some(cov) = cell.view_covariance(&s.sensor_T_target, settings.pixel_sigma) else {
            rejections.out_of_view += 1;
            continue;
        };
        views.push(PlannedView {
            base_T_gripper: s.base_T_gripper,
            sensor_T_target: s.sensor_T_target,
            sensor_covariance: cov,
        });
        stations.push(s);
    }
    let wanted = match settings.enough {
        Enough::Count(n) => n,
        Enough::TranslationSigma { .. } => 1,
    };
    if views.len() < wanted {
        return Err(PlanError::TooFewViews {
            usable: views.len(),
            tried: settings.attempts,
            wanted,
            rejections,
        });
    }
    let model = cell.model(settings);
    let recorded_views: Vec<PlannedView> = recorded
        .iter()
        .filter_map(|s| {
            Some(PlannedView {
                base_T_gripper: s.base_T_gripper,
                sensor_T_target: s.sensor_T_target,
                sensor_covariance: cell.view_covariance(&s.sensor_T_target, settings.pixel_sigma)?,
            })
        })
        .collect();
    // The lever of rotation errors: the board's median distance over the usable views.
    let mut depths: Vec<f64> = stations
        .iter()
        .map(|s| s.sensor_T_target.transform_point(&cell.target.centre()).norm())
        .collect();
    depths.sort_by(f64::total_cmp);
    let criterion = match settings.at {
        Some(p) => Criterion::At(p),
        None => Criterion::Distance {
            lever: depths[depths.len() / 2],
        },
    };
    let Selection {
        chosen,
        curve,
        uncertainty,
    } = select(
        &model,
        &recorded_views,
        &views,
        (settings.enough, criterion),
        settings.curve_to,
    );
    let start = recorded
        .last()
        .and_then(|s| cell.ik.solve(&s.base_T_gripper, &cell.home).ok())
        .unwrap_or_else(|| cell.home.clone());
    let order = joint_order(
        &start,
        &chosen.iter().map(|&i| stations[i].joints.clone()).collect::<Vec<_>>(),
    );
    let ordered: Vec<PlannedStation> = order.iter().map(|&k| stations[chosen[k]].clone()).collect();
    Ok(Plan {
        stations: ordered,
        uncertainty,
        before: (!recorded_views.is_empty())
            .then(|| model.predict(&recorded_views))
            .flatten(),
        curve: curve
            .into_iter()
            .enumerate()
            .filter_map(|(k, u)| Some((k + 1, u?)))
            .filter(|(_, u)| u.translation_1sigma.iter().all(|v| v.is_finite()))
            .collect(),
        tried: settings.attempts,
        usable: views.len(),
        rejections,
    })
}

fn predicted(stations: usize, u: &Uncertainty) -> handeye_io::PredictedSigma {
    let t = u.translation_1sigma * 1e3;
    let r = u.rotation_1sigma.map(f64::to_degrees);
    handeye_io::PredictedSigma {
        stations,
        translation_mm: t.norm(),
        rotation_deg: r.norm(),
        translation_1sigma_mm: [t.x, t.y, t.z],
        rotation_1sigma_deg: [r.x, r.y, r.z],
    }
}

impl Plan {
    /// The plan as reported, `robot` naming the robot, after `recorded` stations (their pictures
    /// numbered first).
    pub fn report(&self, cell: &Cell, settings: &PlanSettings, robot: &str, recorded: usize) -> handeye_io::PlanReport {
        let chain = cell.ik.chain();
        let prismatic: Vec<bool> = chain
            .joints
            .iter()
            .map(|j| j.kind == handeye::kinematics::JointKind::Prismatic)
            .collect();
        let n = self.stations.len();
        let degrees = |k: usize| if prismatic[k] { 1e3 } else { 180.0 / PI };
        let mut previous = cell.home.clone();
        let mut largest = 0.0f64;
        for s in &self.stations {
            for (k, (a, b)) in previous.iter().zip(&s.joints).enumerate() {
                largest = largest.max((a - b).abs() * degrees(k));
            }
            previous = s.joints.clone();
        }
        handeye_io::PlanReport {
            setup: cell.setup.name(),
            robot: robot.to_string(),
            target: cell.target.to_string(),
            x: handeye_io::TransformReport::new(cell.setup.transform_name(), &cell.x),
            board_pose: handeye_io::TransformReport::new(cell.setup.target_name(), &cell.target_pose),
            joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
            prismatic,
            recorded,
            stations: self
                .stations
                .iter()
                .enumerate()
                .map(|(k, s)| handeye_io::PlanStationReport {
                    image: format!("station{:03}.png", recorded + k + 1),
                    joints: s.joints.clone(),
                    base_t_gripper: handeye_io::TransformReport::new("base_T_gripper", &s.base_T_gripper),
                    sensor_t_target: handeye_io::TransformReport::new("sensor_T_target", &s.sensor_T_target),
                })
                .collect(),
            predicted: self.uncertainty.as_ref().map(|u| predicted(recorded + n, u)),
            before: self.before.as_ref().map(|u| predicted(recorded, u)),
            curve: self
                .curve
                .iter()
                .filter(|(k, _)| recorded + k >= 3)
                .map(|(k, u)| predicted(recorded + k, u))
                .collect(),
            candidates: handeye_io::CandidateCounts {
                tried: self.tried,
                usable: self.usable,
                out_of_view: self.rejections.out_of_view,
                too_small: self.rejections.too_small,
                too_tilted: self.rejections.too_tilted,
                unreachable: self.rejections.unreachable,
                blocked: self.rejections.blocked,
            },
            largest_joint_step_deg: largest,
            noise: handeye_io::PlanNoise {
                pixel_px: settings.pixel_sigma,
                robot_rot_deg: settings.robot_rot.to_degrees(),
                robot_trans_mm: settings.robot_trans * 1e3,
            },
        }
    }
}

/// An order of `joints` from `start` with a short joint-space path: nearest neighbour, then 2-opt.
fn joint_order(start: &[f64], joints: &[Vec<f64>]) -> Vec<usize> {
    let n = joints.len();
    let mut left: Vec<usize> = (0..n).collect();
    let mut order = Vec::with_capacity(n);
    let mut here = start.to_vec();
    while !left.is_empty() {
        let (k, _) = left
            .iter()
            .enumerate()
            .map(|(k, &i)| (k, joint_distance(&here, &joints[i])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        let i = left.swap_remove(k);
        here = joints[i].clone();
        order.push(i);
    }
    let at = |order: &[usize], k: usize| -> &[f64] { if k == 0 { start } else { &joints[order[k - 1]] } };
    let mut improved = true;
    let mut rounds = 0;
    while improved && rounds < 50 {
        improved = false;
        rounds += 1;
        for i in 1..n {
            for j in i + 1..=n {
                // Reverse order[i-1..j]: edges (i-1 → i) and (j → j+1) become (i-1 → j) and (i → j+1).
                let a = at(&order, i - 1);
                let b = &joints[order[i - 1]];
                let c = &joints[order[j - 1]];
                let before = joint_distance(a, b)
                    + if j < n {
                        joint_distance(c, &joints[order[j]])
                    } else {
                        0.0
                    };
                let after = joint_distance(a, c)
                    + if j < n {
                        joint_distance(b, &joints[order[j]])
                    } else {
                        0.0
                    };
                if after + 1e-12 < before {
                    order[i - 1..j].reverse();
                    improved = true;
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use handeye::kinematics::RobotModel;
    use handeye::plan::translation_sigma;

    fn rx(a: f64) -> Matrix3<f64> {
        exp_rotation(&(Vector3::x() * a))
    }

    pub(crate) fn ur5e_cell() -> Cell {
        let target: Target = "chessboard:9x6:0.03".parse().unwrap();
        let r = rx(PI);
        Cell {
            setup: Setup::EyeInHand,
            ik: InverseKinematics::new(&RobotModel::Ur5e.table().chain()),
            home: vec![0.0, -PI / 2.0, PI / 2.0, -PI / 2.0, -PI / 2.0, 0.0],
            x: Transform::new(Matrix3::identity(), Vector3::new(0.0, 0.05, 0.06)),
            target_pose: Transform::new(r, Vector3::new(0.45, 0.1, 0.0) - r * target.centre()),
            camera: crate::simulation::simulation_camera(),
            target,
            floor_z: Some(0.02),
            keep_out: None,
        }
    }

    fn settings(n: usize) -> PlanSettings {
        PlanSettings {
            enough: Enough::Count(n),
            limits: ViewLimits {
                margin_px: 8.0,
                max_tilt: 45f64.to_radians(),
                min_square_px: 12.0,
            },
            pixel_sigma: 0.1,
            robot_rot: 0.05f64.to_radians(),
            robot_trans: 0.0002,
            attempts: 1500,
            seed: 1,
            curve_to: 20,
            at: None,
        }
    }

    /// Every planned station is reachable, within the limits and shows the whole board, and
    /// together they predict X within half a millimetre (the choice against arbitrary stations is
    /// the core's `chosen_stations_beat_arbitrary_ones`).
    #[test]
    fn a_ur5e_plan_is_reachable_and_shows_the_board() {
        let cell = ur5e_cell();
        let s = settings(10);
        let p = plan(&cell, &s, &[]).unwrap();
        assert_eq!(p.stations.len(), 10);
        for st in &p.stations {
            let fk = cell.ik.chain().base_t_tip(&st.joints).unwrap();
            assert!((fk.to_matrix() - st.base_T_gripper.to_matrix()).abs().max() < 1e-12);
            assert!(cell.ik.chain().outside_limits(&st.joints).is_empty());
            assert!(board_in_view(&cell.camera, &cell.target, &st.sensor_T_target, 8.0));
        }
        let sigma = translation_sigma(&p.uncertainty.unwrap());
        assert!(sigma < 0.5e-3, "{sigma}");
    }

    #[test]
    fn two_opt_untangles_a_crossed_path() {
        let pts: Vec<Vec<f64>> = [[1.0, 0.0], [3.0, 0.0], [2.0, 0.0], [4.0, 0.0]]
            .iter()
            .map(|p| p.to_vec())
            .collect();
        let order = joint_order(&[0.0, 0.0], &pts);
        assert_eq!(order, vec![0, 2, 1, 3]);
    }
}
