//! Simulated runs with pictures: `handeye::simulate`'s stations (exact, the target frame turned to the
//! board's convention), each re-aimed when the board
//! would leave the picture — the camera turned towards the board's centre (eye-in-hand) or the board
//! moved onto the camera's axis (eye-to-hand), then drawn back until every corner is in view, as an
//! operator would — then rendered ([`crate::render`]), and the robot poses perturbed by the robot
//! noise asked for (the sensor's noise is the pictures' own: blur and grey-level noise).

use crate::camera::Camera;
use crate::picture::Picture;
use crate::render::{RayGrid, Rendering, board_in_view, render};
use crate::target::Target;
use handeye::geometry::exp_rotation;
use handeye::{NoiseModel, Setup, Simulation, SimulationConfig, SimulationError, Station, Transform, simulate};
use nalgebra::{Matrix3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

/// Corners must be this many pixels inside the picture.
pub const VIEW_MARGIN_PX: f64 = 8.0;

/// A simulated run with its pictures.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureSimulation {
    /// The stations (robot poses with robot noise; sensor poses exact) and the truth.
    pub simulation: Simulation,
    /// Each station's picture (empty from [`simulate_pictures_with`], which hands them over one by
    /// one).
    pub pictures: Vec<Picture>,
    /// The stations asked for (0-based) that no re-aiming brought the whole board into view of:
    /// left out of `simulation.stations`.
    pub left_out: Vec<usize>,
    /// Each station's true corner pixels, in id order.
    pub corners: Vec<Vec<Vector2<f64>>>,
}

/// The rotation that turns the z axis onto `d` (unit) by the shortest way.
fn turn_z_to(d: &Vector3<f64>) -> Matrix3<f64> {
    let z = Vector3::z();
    let axis = z.cross(d);
    let s = axis.norm();
    if s < 1e-15 {
        return Matrix3::identity();
    }
    exp_rotation(&(axis / s * s.atan2(z.dot(d))))
}

fn board_centre(target: &Target) -> Vector3<f64> {
    let points = target.object_points();
    points.iter().sum::<Vector3<f64>>() / points.len() as f64
}

/// The station re-aimed so that the whole board is in view, or `None` when that fails. A robot that
/// cannot turn every way (`turns`: false) is re-aimed by moving, never by turning.
fn reaim(
    (setup, turns): (Setup, bool),
    sim: &Simulation,
    s: &Station,
    camera: &Camera,
    target: &Target,
) -> Option<Station> {
    let mut obj = s.sensor_T_target;
    if board_in_view(camera, target, &obj, VIEW_MARGIN_PX) {
        return Some(*s);
    }
    let centre = obj.rotation * board_centre(target) + obj.translation;
    obj = match setup {
        // Turn the camera: camera′_T_target = R⁻¹ · camera_T_target.
        Setup::EyeInHand if turns => {
            let r = turn_z_to(&centre.normalize());
            Transform::new(r.transpose() * obj.rotation, r.transpose() * obj.translation)
        }
        // Move the board (eye-in-hand: the camera) onto the axis at the same depth.
        _ => Transform::new(obj.rotation, obj.translation + Vector3::new(-centre.x, -centre.y, 0.0)),
    };
    for _ in 0..40 {
        if board_in_view(camera, target, &obj, VIEW_MARGIN_PX) {
            return Some(Station {
                base_T_gripper: setup.robot_pose_seeing(&obj, &sim.transform, &sim.target),
                sensor_T_target: obj,
            });
        }
        obj.translation += Vector3::z() * 0.03;
    }
    None
}

fn perturb(t: &Transform, rot_sigma: f64, trans_sigma: f64, rng: &mut impl Rng) -> Transform {
    let mut g = || rng.sample::<f64, _>(StandardNormal);
    let delta = Vector3::new(g(), g(), g()) * rot_sigma;
    let eps = Vector3::new(g(), g(), g()) * trans_sigma;
    Transform::new(exp_rotation(&delta) * t.rotation, t.translation + eps)
}

/// The board's corners as `camera` sees them from `obj` (`sensor_T_target`), in id order, those
/// behind it left out.
fn corner_pixels(camera: &Camera, target: &Target, obj: &Transform) -> Vec<Vector2<f64>> {
    target
        .object_points()
        .iter()
        .filter_map(|o| camera.project(&(obj.rotation * o + obj.translation)))
        .collect()
}

/// The camera simulated pictures are taken with when none is named: 640 × 480 pixels, f = 610 px,
/// mild barrel distortion.
pub fn simulation_camera() -> Camera {
    Camera {
        distortion: [-0.12, 0.03, 0.0, 0.0, 0.0],
        ..Camera::pinhole(640, 480, 610.0, 610.0, 320.0, 240.0)
    }
}

/// What stops a simulation with pictures.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PictureSimulationError {
    /// The stations could not be simulated.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// What was to be done with a picture failed (its file could not be written).
    #[error("{0}")]
    Picture(String),
    /// A camera too large to render pictures with.
    #[error(
        "the camera's pictures are {width} × {height} pixels; pictures are rendered with at most {} megapixels",
        crate::render::MAX_RENDER_PIXELS / 1_000_000
    )]
    TooLarge {
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
    },
}

/// Simulates `config` with pictures taken by `camera` of `target`, every picture kept.
pub fn simulate_pictures(
    config: &SimulationConfig,
    camera: &Camera,
    target: &Target,
    rendering: &Rendering,
) -> Result<PictureSimulation, PictureSimulationError> {
    let mut pictures = vec![];
    let run = simulate_pictures_with(config, camera, target, rendering, |_, p| {
        pictures.push(p);
        Ok(())
    })?;
    Ok(PictureSimulation { pictures, ..run })
}

/// The same, each picture handed to `each` (with its index among the stations kept) as soon as it
/// is drawn, and dropped after: a long run's pictures never sit in memory together.
pub fn simulate_pictures_with(
    config: &SimulationConfig,
    camera: &Camera,
    target: &Target,
    rendering: &Rendering,
    each: impl FnMut(usize, Picture) -> Result<(), String>,
) -> Result<PictureSimulation, PictureSimulationError> {
    renderable(camera)?;
    let mut exact = simulate(&SimulationConfig {
        noise: NoiseModel::default(),
        outlier_fraction: 0.0,
        ..*config
    })?;
    // `simulate`'s target frame has z out of the target, towards the camera; a board's frame (OpenCV's)
    // has z into it. A half-turn about x makes one the other, and keeps every station's equation.
    let flip = Transform::new(
        exp_rotation(&Vector3::new(std::f64::consts::PI, 0.0, 0.0)),
        Vector3::zeros(),
    );
    exact.target = exact.target * flip;
    for s in &mut exact.stations {
        s.sensor_T_target = s.sensor_T_target * flip;
    }
    let turns = matches!(config.robot, handeye::SimulatedRobot::Arm);
    let aimed = exact
        .stations
        .iter()
        .map(|s| reaim((config.setup, turns), &exact, s, camera, target));
    let noise = (config.noise.robot_rot, config.noise.robot_trans, config.seed);
    let (stations, left_out, corners) = pictured(aimed, (camera, target, rendering), noise, each)?;
    Ok(PictureSimulation {
        simulation: Simulation {
            stations,
            outliers: vec![],
            ..exact
        },
        pictures: vec![],
        left_out,
        corners,
    })
}

/// Refuses a camera too large to render with.
fn renderable(camera: &Camera) -> Result<(), PictureSimulationError> {
    if u64::from(camera.width) * u64::from(camera.height) > crate::render::MAX_RENDER_PIXELS {
        return Err(PictureSimulationError::TooLarge {
            width: camera.width,
            height: camera.height,
        });
    }
    Ok(())
}

/// Each exact station's picture rendered and handed to `each`, its corners' true pixels, and its
/// robot pose perturbed by the robot noise (σ rad, m; drawn after the picture's own noise, from
/// the seed); a station given as `None` is left out (its index listed).
#[allow(clippy::type_complexity)]
fn pictured(
    exact: impl Iterator<Item = Option<Station>>,
    (camera, target, rendering): (&Camera, &Target, &Rendering),
    (robot_rot, robot_trans, seed): (f64, f64, u64),
    mut each: impl FnMut(usize, Picture) -> Result<(), String>,
) -> Result<(Vec<Station>, Vec<usize>, Vec<Vec<Vector2<f64>>>), PictureSimulationError> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let grid = RayGrid::new(camera);
    let (mut stations, mut left_out, mut corners) = (vec![], vec![], vec![]);
    for (i, s) in exact.enumerate() {
        let Some(s) = s else {
            left_out.push(i);
            continue;
        };
        let obj = s.sensor_T_target;
        each(stations.len(), render(&grid, target, &obj, rendering, &mut rng))
            .map_err(PictureSimulationError::Picture)?;
        corners.push(corner_pixels(camera, target, &obj));
        stations.push(Station {
            base_T_gripper: perturb(&s.base_T_gripper, robot_rot, robot_trans, &mut rng),
            sensor_T_target: obj,
        });
    }
    Ok((stations, left_out, corners))
}

/// The pictures a given list of robot poses (a plan) takes with the true X and board pose `truth`
/// (`gripper_T_sensor` or `base_T_sensor`; `base_T_target` or `gripper_T_target`, the board's
/// frame), each handed to `each`; the robot poses then perturbed by `robot_noise` (σ rad, m), as
/// the controller would report them. A pose that does not show the whole board is left out.
#[allow(clippy::too_many_arguments)]
pub fn simulate_plan_pictures(
    setup: Setup,
    robot_poses: &[Transform],
    truth: (Transform, Transform),
    camera: &Camera,
    target: &Target,
    rendering: &Rendering,
    (robot_rot, robot_trans, seed): (f64, f64, u64),
    each: impl FnMut(usize, Picture) -> Result<(), String>,
) -> Result<PictureSimulation, PictureSimulationError> {
    renderable(camera)?;
    if ![robot_rot, robot_trans].iter().all(|v| v.is_finite() && *v >= 0.0) {
        return Err(PictureSimulationError::Simulation(SimulationError::Noise));
    }
    let (x, c) = truth;
    let seen = robot_poses.iter().map(|t| {
        let obj = setup.sensor_pose(t, &x, &c);
        board_in_view(camera, target, &obj, 0.0).then_some(Station {
            base_T_gripper: *t,
            sensor_T_target: obj,
        })
    });
    let (stations, left_out, corners) =
        pictured(seen, (camera, target, rendering), (robot_rot, robot_trans, seed), each)?;
    Ok(PictureSimulation {
        simulation: Simulation {
            stations,
            transform: x,
            target: c,
            outliers: vec![],
        },
        pictures: vec![],
        left_out,
        corners,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_station_shows_the_whole_board_and_keeps_the_setup_equations() {
        let camera = Camera {
            distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
            ..Camera::pinhole(320, 240, 300.0, 300.0, 160.0, 120.0)
        };
        let target: Target = "chessboard:9x6:0.025".parse().unwrap();
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let config = SimulationConfig {
                stations: 6,
                setup,
                seed: 4,
                ..Default::default()
            };
            let run = simulate_pictures(&config, &camera, &target, &Rendering::default()).unwrap();
            assert_eq!(run.pictures.len(), 6, "{setup}");
            for (s, c) in run.simulation.stations.iter().zip(&run.corners) {
                assert!(board_in_view(&camera, &target, &s.sensor_T_target, VIEW_MARGIN_PX));
                assert_eq!(c.len(), 54);
                let (lhs, rhs) = match setup {
                    Setup::EyeInHand => (
                        s.base_T_gripper * run.simulation.transform * s.sensor_T_target,
                        run.simulation.target,
                    ),
                    Setup::EyeToHand => (
                        s.base_T_gripper * run.simulation.target,
                        run.simulation.transform * s.sensor_T_target,
                    ),
                };
                assert!((lhs.to_matrix() - rhs.to_matrix()).abs().max() < 1e-9, "{setup}");
            }
        }
    }
}
