//! Simulated calibration runs with known truth: the paper's §5 experiment, made realistic, and the
//! tests' data source.
//!
//! Eye-in-hand: a planar target lies on the table; the camera, rigidly mounted at an unknown
//! `gripper_T_sensor`, views it from a spherical cap (up to 45° off the target normal, 0.4–0.8 m away),
//! looking at the target centre within ±5°, with its roll about the optical axis anywhere in ±90°.
//! Eye-to-hand: the camera stands fixed at `base_T_sensor`, 1.2 m from the workspace; the target is
//! held by the gripper at an unknown `gripper_T_target`, 0.5–1.0 m in front of the camera and up to
//! 0.15 m off its axis, facing it within 45°, at any roll.
//!
//! The mounting (X in eye-in-hand, the target on the flange in eye-to-hand) has a random rotation and a
//! translation of 5–15 cm, so no axis is special. Noise is Gaussian, independent per axis:
//! `exp([δ]×) R` with δ ~ N(0, σ_rot²) per component, and `t + ε` with ε ~ N(0, σ_trans²) per
//! component, applied to the sensor observations and, separately, to the robot poses.

use crate::refine::NoiseModel;
use crate::rotation::{exp_rotation, rot};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::f64::consts::PI;
use thiserror::Error;

/// A simulation asked for with impossible parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// A noise level is negative, NaN or infinite.
    #[error("invalid simulation: noise levels must be finite and not negative")]
    Noise,
    /// The outlier fraction is outside [0, 1].
    #[error("invalid simulation: the outlier fraction must be between 0 and 1")]
    OutlierFraction,
    /// A SCARA's tilt that is negative, not finite or beyond 10°.
    #[error("invalid simulation: the SCARA's axis tilt must be between 0 and 10 degrees")]
    Tilt,
    /// No stations asked for.
    #[error("invalid simulation: at least one station is needed")]
    NoStations,
    /// More stations than [`MAX_SIMULATED_STATIONS`].
    #[error("invalid simulation: {0} stations asked for; at most {MAX_SIMULATED_STATIONS} are simulated")]
    TooManyStations(usize),
}

/// The most stations `simulate` makes: a million stations is a 200 MB file, far beyond any
/// recording, and a count beyond it is a slip (or an attempt to exhaust memory).
pub const MAX_SIMULATED_STATIONS: usize = 1_000_000;

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationConfig {
    /// Number of stations.
    pub stations: usize,
    /// The setup.
    pub setup: Setup,
    /// Noise σ per axis, radians and metres: the sensor's on each observation, the robot's on each
    /// pose.
    pub noise: NoiseModel,
    /// Seed of the random generator: the same seed gives the same run.
    pub seed: u64,
    /// Fraction of stations whose sensor pose is corrupted (a mis-detected target): rotated by up to
    /// [`OUTLIER_MAX_ROTATION`] about a random axis and shifted by up to [`OUTLIER_MAX_TRANSLATION`].
    pub outlier_fraction: f64,
    /// The kind of robot, which decides how the wrist may turn.
    pub robot: SimulatedRobot,
}

/// The kind of robot a simulation drives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SimulatedRobot {
    /// A six-axis arm: the wrist turns every way.
    #[default]
    Arm,
    /// A SCARA (or a 4-axis palletiser) over a table: the tool points down and turns about the
    /// vertical only, the shoulder and elbow about one axis and the wrist about another tilted from
    /// it by `tilt` (radians: a real arm's hundredths of a degree, or 0).
    Scara {
        /// The angle between the arm's axes, radians.
        tilt: f64,
    },
    /// A Cartesian gantry: the tool points down and never turns.
    Gantry,
}

impl SimulatedRobot {
    /// `arm`, `scara` or `gantry`.
    pub fn name(&self) -> &'static str {
        match self {
            SimulatedRobot::Arm => "arm",
            SimulatedRobot::Scara { .. } => "scara",
            SimulatedRobot::Gantry => "gantry",
        }
    }
}

/// Largest rotation of a corrupted sensor pose, radians (20°; uniform in 0 up to it).
pub const OUTLIER_MAX_ROTATION: f64 = 20f64.to_radians();
/// Largest shift of a corrupted sensor pose, metres (50 mm; uniform in 0 up to it).
pub const OUTLIER_MAX_TRANSLATION: f64 = 50.0 * 1e-3;

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            stations: 20,
            setup: Setup::EyeInHand,
            noise: NoiseModel::default(),
            seed: 1,
            outlier_fraction: 0.0,
            robot: SimulatedRobot::Arm,
        }
    }
}

/// A simulated run and its truth.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The stations, with noise.
    pub stations: Vec<Station>,
    /// The true X: `gripper_T_sensor` (eye-in-hand) or `base_T_sensor` (eye-to-hand).
    pub transform: Transform,
    /// The true second constant: `base_T_target` or `gripper_T_target`.
    pub target: Transform,
    /// 0-based indices of the corrupted stations, ascending.
    pub outliers: Vec<usize>,
}

/// A rotation drawn uniformly from SO(3) (a normalised 4-D Gaussian is a uniform unit quaternion).
fn random_rotation(rng: &mut impl Rng) -> Matrix3<f64> {
    let mut g = || rng.sample::<f64, _>(StandardNormal);
    let q = Quaternion::new(g(), g(), g(), g());
    *UnitQuaternion::from_quaternion(q).to_rotation_matrix().matrix()
}

fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn gaussian3(rng: &mut impl Rng, sigma: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| sigma * rng.sample::<f64, _>(StandardNormal))
}

/// `t` with Gaussian noise: rotation `exp([δ]×) R`, translation `t + ε` (σ in radians and metres).
fn perturb(t: &Transform, rot_sigma: f64, trans_sigma: f64, rng: &mut impl Rng) -> Transform {
    let delta = gaussian3(rng, rot_sigma);
    let eps = gaussian3(rng, trans_sigma);
    Transform::new(exp_rotation(&delta) * t.rotation, t.translation + eps)
}

/// A rotation whose z axis is `z` (unit), rolled by `roll` about it.
fn frame_with_z(z: &Vector3<f64>, roll: f64) -> Matrix3<f64> {
    let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = helper.cross(z).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, *z]) * rot(&Vector3::z(), roll)
}

/// A direction within `max_angle` of `axis` (uniform in angle and azimuth).
fn direction_near(rng: &mut impl Rng, axis: &Vector3<f64>, max_angle: f64) -> Vector3<f64> {
    let tilt = uniform(rng, 0.0, max_angle);
    let azimuth = uniform(rng, -PI, PI);
    frame_with_z(axis, azimuth) * Vector3::new(tilt.sin(), 0.0, tilt.cos())
}

fn random_mounting(rng: &mut impl Rng) -> Transform {
    let dir = direction_near(rng, &Vector3::z(), PI);
    Transform::new(random_rotation(rng), dir * uniform(rng, 0.05, 0.15))
}

/// A robot over a table whose tool points down and turns about the vertical only (a SCARA) or not
/// at all (a gantry). Eye-in-hand: a camera on the tool, within 10° of looking straight down,
/// 0.3–0.6 m above a board lying on the table 2–10 cm above the base's origin. Eye-to-hand: a camera
/// 1.0–1.2 m above the table looking down, the board on the tool facing it, 0.1–0.4 m above the
/// base's origin. The tool goes anywhere within ±0.15 m of the middle of the view, at any turn.
fn table_robot(rng: &mut ChaCha8Rng, config: &SimulationConfig, setup: Setup) -> (Transform, Transform, Vec<Station>) {
    let down = rot(&Vector3::x(), PI);
    // The shoulder's axis, and the wrist's tilted from it.
    let shoulder = Vector3::z();
    let wrist = match config.robot {
        SimulatedRobot::Scara { tilt } => {
            let azimuth = uniform(rng, -PI, PI);
            Vector3::new(tilt.sin() * azimuth.cos(), tilt.sin() * azimuth.sin(), tilt.cos())
        }
        _ => Vector3::z(),
    };
    let turning = matches!(config.robot, SimulatedRobot::Scara { .. });
    let tool = |rng: &mut ChaCha8Rng| {
        if turning {
            rot(&shoulder, uniform(rng, -PI, PI)) * rot(&wrist, uniform(rng, -PI / 2.0, PI / 2.0)) * down
        } else {
            down
        }
    };
    let offset = |rng: &mut ChaCha8Rng| direction_near(rng, &Vector3::z(), PI) * uniform(rng, 0.05, 0.15);
    let small = |rng: &mut ChaCha8Rng| {
        exp_rotation(&(direction_near(rng, &Vector3::z(), PI) * uniform(rng, 0.0, 10f64.to_radians())))
    };
    let middle = Vector3::new(uniform(rng, 0.35, 0.55), uniform(rng, -0.1, 0.1), 0.0);
    let near = |rng: &mut ChaCha8Rng, height: f64| {
        middle + Vector3::new(uniform(rng, -0.15, 0.15), uniform(rng, -0.15, 0.15), height)
    };
    match setup {
        Setup::EyeInHand => {
            let x = Transform::new(small(rng) * rot(&Vector3::z(), uniform(rng, -PI, PI)), offset(rng));
            let board = Transform::new(
                rot(&Vector3::z(), uniform(rng, -PI, PI)),
                middle + Vector3::new(0.0, 0.0, uniform(rng, 0.02, 0.1)),
            );
            let stations = (0..config.stations)
                .map(|_| {
                    let r6 = tool(rng);
                    let height = board.translation.z + uniform(rng, 0.3, 0.6);
                    let camera = near(rng, height);
                    let t6 = Transform::new(r6, camera - r6 * x.translation);
                    Station {
                        base_T_gripper: t6,
                        sensor_T_target: (t6 * x).inverse() * board,
                    }
                })
                .collect();
            (x, board, stations)
        }
        Setup::EyeToHand => {
            let x = Transform::new(
                small(rng) * down * rot(&Vector3::z(), uniform(rng, -PI, PI)),
                middle + Vector3::new(0.0, 0.0, uniform(rng, 1.0, 1.2)),
            );
            // The board faces up, against the tool's z.
            let on_tool = Transform::new(
                down * small(rng) * rot(&Vector3::z(), uniform(rng, -PI, PI)),
                offset(rng),
            );
            let stations = (0..config.stations)
                .map(|_| {
                    let r6 = tool(rng);
                    let height = uniform(rng, 0.1, 0.4);
                    let board = near(rng, height);
                    let t6 = Transform::new(r6, board - r6 * on_tool.translation);
                    Station {
                        base_T_gripper: t6,
                        sensor_T_target: x.inverse() * t6 * on_tool,
                    }
                })
                .collect();
            (x, on_tool, stations)
        }
    }
}

/// Simulates a calibration run.
pub fn simulate(config: &SimulationConfig) -> Result<Simulation, SimulationError> {
    let n = &config.noise;
    let noise = [n.sensor_rot, n.sensor_trans, n.robot_rot, n.robot_trans];
    if noise.iter().any(|s| !s.is_finite() || *s < 0.0) {
        return Err(SimulationError::Noise);
    }
    if !(0.0..=1.0).contains(&config.outlier_fraction) {
        return Err(SimulationError::OutlierFraction);
    }
    if config.stations == 0 {
        return Err(SimulationError::NoStations);
    }
    if config.stations > MAX_SIMULATED_STATIONS {
        return Err(SimulationError::TooManyStations(config.stations));
    }
    if let SimulatedRobot::Scara { tilt } = config.robot
        && !(0.0..=10f64.to_radians()).contains(&tilt)
    {
        return Err(SimulationError::Tilt);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mounting = random_mounting(&mut rng);
    let (transform, target, exact): (Transform, Transform, Vec<Station>) = match (config.robot, config.setup) {
        (SimulatedRobot::Scara { .. } | SimulatedRobot::Gantry, setup) => table_robot(&mut rng, config, setup),
        (_, Setup::EyeInHand) => {
            let x = mounting;
            let base_t_target = Transform::new(
                rot(&Vector3::z(), uniform(&mut rng, -PI, PI)),
                Vector3::new(uniform(&mut rng, 0.4, 0.7), uniform(&mut rng, -0.2, 0.2), 0.0),
            );
            let normal = base_t_target.rotation.column(2).into_owned();
            let stations = (0..config.stations)
                .map(|_| {
                    let view = direction_near(&mut rng, &normal, 45f64.to_radians());
                    let centre = base_t_target.translation + view * uniform(&mut rng, 0.4, 0.8);
                    let look = direction_near(&mut rng, &-view, 5f64.to_radians());
                    let base_t_camera =
                        Transform::new(frame_with_z(&look, uniform(&mut rng, -PI / 2.0, PI / 2.0)), centre);
                    Station {
                        base_T_gripper: base_t_camera * x.inverse(),
                        sensor_T_target: base_t_camera.inverse() * base_t_target,
                    }
                })
                .collect();
            (x, base_t_target, stations)
        }
        (_, Setup::EyeToHand) => {
            let gripper_t_target = mounting;
            let workspace = Vector3::new(0.5, 0.0, 0.3);
            let position = workspace + direction_near(&mut rng, &Vector3::new(1.0, 0.0, 0.6).normalize(), 0.3) * 1.2;
            let look = (workspace - position).normalize();
            let x = Transform::new(frame_with_z(&look, uniform(&mut rng, -PI, PI)), position);
            let stations = (0..config.stations)
                .map(|_| {
                    let p = Vector3::new(
                        uniform(&mut rng, -0.15, 0.15),
                        uniform(&mut rng, -0.15, 0.15),
                        uniform(&mut rng, 0.5, 1.0),
                    );
                    let facing = direction_near(&mut rng, &-Vector3::z(), 45f64.to_radians());
                    let sensor_t_target = Transform::new(frame_with_z(&facing, uniform(&mut rng, -PI, PI)), p);
                    let base_t_target = x * sensor_t_target;
                    Station {
                        base_T_gripper: base_t_target * gripper_t_target.inverse(),
                        sensor_T_target: sensor_t_target,
                    }
                })
                .collect();
            (x, gripper_t_target, stations)
        }
    };
    let [s_rot, s_trans, r_rot, r_trans] = noise;
    let mut stations: Vec<Station> = exact
        .iter()
        .map(|s| Station {
            base_T_gripper: perturb(&s.base_T_gripper, r_rot, r_trans, &mut rng),
            sensor_T_target: perturb(&s.sensor_T_target, s_rot, s_trans, &mut rng),
        })
        .collect();
    let count = (config.outlier_fraction * config.stations as f64).round() as usize;
    let mut outliers: Vec<usize> = rand::seq::index::sample(&mut rng, config.stations, count).into_vec();
    outliers.sort_unstable();
    for &i in &outliers {
        let axis = direction_near(&mut rng, &Vector3::z(), PI);
        let angle = uniform(&mut rng, 0.0, OUTLIER_MAX_ROTATION);
        let shift = direction_near(&mut rng, &Vector3::z(), PI) * uniform(&mut rng, 0.0, OUTLIER_MAX_TRANSLATION);
        let s = &mut stations[i].sensor_T_target;
        *s = Transform::new(rot(&axis, angle) * s.rotation, s.translation + shift);
    }
    Ok(Simulation {
        stations,
        transform,
        target,
        outliers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_runs_satisfy_the_setup_equations() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let sim = simulate(&SimulationConfig {
                stations: 10,
                setup,
                seed: 7,
                ..Default::default()
            })
            .unwrap();
            // The written-out relations of each setup, not through Setup::robot_pose.
            for s in &sim.stations {
                let (lhs, rhs) = match setup {
                    Setup::EyeInHand => (s.base_T_gripper * sim.transform * s.sensor_T_target, sim.target),
                    Setup::EyeToHand => (s.base_T_gripper * sim.target, sim.transform * s.sensor_T_target),
                };
                assert!((lhs.to_matrix() - rhs.to_matrix()).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn the_target_is_in_front_of_the_camera() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let sim = simulate(&SimulationConfig {
                stations: 50,
                setup,
                seed: 3,
                ..Default::default()
            })
            .unwrap();
            for s in &sim.stations {
                let t = s.sensor_T_target.translation;
                assert!(t.z > 0.3 && t.z < 1.05, "{t:?}");
            }
        }
    }

    #[test]
    fn noise_has_the_requested_size() {
        let base = SimulationConfig {
            stations: 2000,
            seed: 5,
            ..Default::default()
        };
        let clean = simulate(&base).unwrap();
        let noisy = simulate(&SimulationConfig {
            noise: NoiseModel {
                sensor_rot: 0.1f64.to_radians(),
                sensor_trans: 1e-3,
                ..NoiseModel::default()
            },
            ..base
        })
        .unwrap();
        let n = clean.stations.len() as f64;
        let (mut r2, mut t2) = (0.0, 0.0);
        for (c, s) in clean.stations.iter().zip(&noisy.stations) {
            r2 += c.sensor_T_target.rotation_distance(&s.sensor_T_target).powi(2);
            t2 += c.sensor_T_target.translation_distance(&s.sensor_T_target).powi(2);
        }
        // Three independent components: RMS of the norm is √3 σ.
        let r = (r2 / n).sqrt().to_degrees() / 3f64.sqrt();
        let t = (t2 / n).sqrt() * 1e3 / 3f64.sqrt();
        assert!((r - 0.1).abs() < 0.01, "{r}");
        assert!((t - 1.0).abs() < 0.1, "{t}");
    }

    #[test]
    fn bad_configs_are_refused() {
        let refused = |config: SimulationConfig| simulate(&config).unwrap_err();
        assert_eq!(
            refused(SimulationConfig {
                stations: 0,
                ..Default::default()
            }),
            SimulationError::NoStations
        );
        assert_eq!(
            refused(SimulationConfig {
                noise: NoiseModel {
                    sensor_rot: -1.0,
                    ..NoiseModel::default()
                },
                ..Default::default()
            }),
            SimulationError::Noise
        );
        assert_eq!(
            refused(SimulationConfig {
                noise: NoiseModel {
                    robot_trans: f64::NAN,
                    ..NoiseModel::default()
                },
                ..Default::default()
            }),
            SimulationError::Noise
        );
        assert_eq!(
            refused(SimulationConfig {
                outlier_fraction: 1.5,
                ..Default::default()
            }),
            SimulationError::OutlierFraction
        );
    }
}
