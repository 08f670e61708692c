//! The toolkit from numpy: `solve`, `read_stations`, `check` and `simulate`, through the same
//! library calls and readers as the command line.

use crate::arrays::{poses, stack4};
use crate::errors::refused;
use crate::errors::{from_core, from_file, refuse_undetermined};
use crate::opencv::pair;
use crate::options::{Columns, Noise, method_named, setup_of, sigma_limits};
use crate::results::{Check, SolveResult};
use handeye::{Station, Transform, calibrate};
use handeye_io::{CheckReport, StationFile, StationSource, TruthReport};
use handeye_request::{Opt, SimulationRequest};
use numpy::PyArray3;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The robot and sensor poses, (N, 4, 4) each.
type PosePair<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>);

/// A simulated run: the robot and sensor poses, and the truth as a dict.
type SimulatedRun<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>, Bound<'py, PyAny>);

/// Where the stations came from: a calibration's refusal is then placed at the file's line, as the
/// command line places it, or at the arrays' index.
enum Origin {
    File(Box<ReadFile>),
    Arrays,
}

/// A station file as read, and where it was read from (for the diagnosis's other readings).
struct ReadFile {
    source: StationSource,
    file: StationFile,
}

impl Origin {
    fn refused(&self, e: handeye::HandEyeError) -> PyErr {
        match self {
            Origin::File(read) => from_file(read.file.locate(e)),
            Origin::Arrays => from_core(e, "robot_poses", "sensor_poses"),
        }
    }
}

/// Stations from two (N, 4, 4) arrays, or from a station file when `robot_poses` is a path.
fn stations_of(
    robot_poses: &Bound<'_, PyAny>,
    sensor_poses: Option<&Bound<'_, PyAny>>,
    columns: &Columns,
) -> PyResult<(Vec<Station>, Origin)> {
    // A path as bytes (as os.listdir(b".") gives it) is a path, not an array of its bytes.
    let decoded;
    let robot_poses = if robot_poses.is_instance_of::<pyo3::types::PyBytes>() {
        decoded = robot_poses
            .py()
            .import("os")?
            .call_method1("fsdecode", (robot_poses,))?;
        &decoded
    } else {
        robot_poses
    };
    if let Ok(path) = robot_poses.extract::<PathBuf>() {
        if sensor_poses.is_some() {
            return Err(PyValueError::new_err(
                "robot_poses names a station file, which holds the sensor poses too: give sensor_file= for \
                 a second file, not sensor_poses",
            ));
        }
        let source = columns.source(path)?;
        let file = source.read().map_err(from_file)?;
        return Ok((file.stations.clone(), Origin::File(Box::new(ReadFile { source, file }))));
    }
    let Some(sensor_poses) = sensor_poses else {
        return Err(PyValueError::new_err(
            "sensor_poses is needed with an array of robot poses",
        ));
    };
    let stations = pair(
        poses(robot_poses, "robot_poses")?,
        poses(sensor_poses, "sensor_poses")?,
        "robot_poses",
        "sensor_poses",
    )?;
    Ok((stations, Origin::Arrays))
}

/// Finds X.
///
/// `robot_poses` are the robot's `base_T_gripper` and `sensor_poses` the sensor's `sensor_T_target`,
/// as (N, 4, 4) arrays (or lists of 4×4), one pair a station; or `robot_poses` is the path of a
/// station file (CSV, JSON or YAML) as the command line reads it, its columns named by
/// `robot_format`, `robot_rotation`, `sensor_rotation`, `units`, `angles`, `sensor_file` and `join`;
/// with `robot_joints=handeye.Kinematics(...)` the file's robot columns are joint values instead
/// (`joint_1` … or the joints' names; `angles` and `units` apply to them).
///
/// `setup` is `eye-in-hand` (X = `gripper_T_sensor`: `base_T_gripper_i · X · sensor_T_target_i` is
/// the same at every station) or `eye-to-hand` (X = `base_T_sensor`: `base_T_gripper_i ·
/// gripper_T_target = X · sensor_T_target_i`). `method` is one of `handeye.METHODS`; the default
/// `ml` estimates the noise unless `rot_noise_deg` / `trans_noise_mm` give it, and leaves out
/// stations that disagree. Motions rotating less than `min_rotation_deg` are left out.
///
/// With `target` (`chessboard:COLSxROWS:SQUARE` or `charuco:COLSxROWS:SQUARE:MARKER:DICT`) the
/// sensor poses come from pictures: `robot_poses` is then a station file with an `image` column,
/// and the camera is `camera` (an OpenCV, ROS or ViSP file) or, with `calibrate_camera=True`,
/// estimated from the pictures (`fix_aspect`, `no_tangential`, `no_k3` as OpenCV's flags);
/// `refine_camera` refines a camera file's intrinsics with X, `pixel_noise` gives the corners' σ.
/// `subpix_window=N` places the corners as OpenCV's `cornerSubPix` with `winSize` (N, N) does, to
/// reproduce a figure computed on OpenCV's corners (the default refiner is the more accurate).
///
/// An `ml` answer whose 1σ about its least-determined axis exceeds `max_rot_sigma_deg` (2°), or
/// along its least-determined direction `max_trans_sigma_mm` (25 mm), is refused as the command
/// line refuses it (exit 3 there), unless `allow_undetermined=True`.
///
/// Returns a `Result`. Raises `DegenerateMotionError` when the motions do not determine X,
/// `InputError` for an unreadable file or bad arrays (with `.file` and `.line` for files), and
/// `PictureError` when too few pictures show the board.
#[pyfunction]
#[pyo3(signature = (
    robot_poses, sensor_poses=None, *, setup="eye-in-hand", method="ml", rot_noise_deg=None,
    trans_noise_mm=None, robot_rot_noise_deg=None, robot_trans_noise_mm=None, min_rotation_deg=1.0,
    robot_format="quaternion", robot_rotation="quaternion", sensor_rotation="quaternion", units="m",
    angles="rad", sensor_file=None, join="row", target=None, camera=None, calibrate_camera=false,
    refine_camera=false, pixel_noise=None, fix_aspect=false, no_tangential=false, no_k3=false,
    max_rot_sigma_deg=2.0, max_trans_sigma_mm=25.0, allow_undetermined=false, robot_joints=None,
    subpix_window=None, robot_units=None, sensor_units=None, robot_model=None, columns=None, images=None,
    at=None, target_height=None, sensor_offset=None, target_position=None, sensor_position=None,
    known_sigma_mm=None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    py: Python<'_>,
    robot_poses: &Bound<'_, PyAny>,
    sensor_poses: Option<&Bound<'_, PyAny>>,
    setup: &str,
    method: &str,
    rot_noise_deg: Option<f64>,
    trans_noise_mm: Option<f64>,
    robot_rot_noise_deg: Option<f64>,
    robot_trans_noise_mm: Option<f64>,
    min_rotation_deg: f64,
    robot_format: &str,
    robot_rotation: &str,
    sensor_rotation: &str,
    units: &str,
    angles: &str,
    sensor_file: Option<PathBuf>,
    join: &str,
    target: Option<&str>,
    camera: Option<PathBuf>,
    calibrate_camera: bool,
    refine_camera: bool,
    pixel_noise: Option<f64>,
    fix_aspect: bool,
    no_tangential: bool,
    no_k3: bool,
    max_rot_sigma_deg: f64,
    max_trans_sigma_mm: f64,
    allow_undetermined: bool,
    robot_joints: Option<PyRef<'_, crate::kinematics::PyKinematics>>,
    #[pyo3(from_py_with = crate::errors::subpix_window)] subpix_window: Option<i64>,
    robot_units: Option<&str>,
    sensor_units: Option<&str>,
    robot_model: Option<&str>,
    columns: Option<std::collections::HashMap<String, String>>,
    images: Option<PathBuf>,
    at: Option<&Bound<'_, PyAny>>,
    target_height: Option<f64>,
    sensor_offset: Option<f64>,
    target_position: Option<[f64; 3]>,
    sensor_position: Option<[f64; 3]>,
    known_sigma_mm: Option<f64>,
) -> PyResult<SolveResult> {
    let setup = setup_of(setup)?;
    let known = handeye_request::KnownRequest {
        target_height,
        sensor_offset,
        target_position,
        sensor_position,
        sigma_mm: known_sigma_mm,
    };
    let points = at
        .map(|a| crate::arrays::points(a, "at"))
        .transpose()?
        .unwrap_or_default();
    let limits = sigma_limits(max_rot_sigma_deg, max_trans_sigma_mm, allow_undetermined)?;
    let noise = Noise {
        rot_noise_deg,
        trans_noise_mm,
        robot_rot_noise_deg,
        robot_trans_noise_mm,
        min_rotation_deg,
    };
    let options = noise.options(method_named(method)?, known, allow_undetermined)?;
    let columns = Columns {
        robot_format,
        robot_rotation,
        sensor_rotation,
        units,
        angles,
        sensor_file,
        join,
        robot_joints: robot_joints.as_deref(),
        robot_units,
        sensor_units,
        robot_model,
        images,
        columns,
    };
    if let Some(target) = target {
        let path: PathBuf = robot_poses.extract().map_err(|_| {
            PyValueError::new_err("with target=, robot_poses is the path of a station file with an image column")
        })?;
        let pictures = crate::pictures::PictureOptions {
            camera: handeye_request::CameraRequest {
                camera,
                calibrate_camera,
                flags: handeye_vision::CalibrationFlags {
                    fix_aspect,
                    no_tangential,
                    no_k3,
                },
            },
            picture: handeye_request::PictureRequest {
                refine_camera,
                pixel_noise,
                subpix_window,
            },
            refinement: crate::pictures::refinement_of(subpix_window)?,
            limits,
        };
        return crate::pictures::solve_pictures(
            py,
            &columns.source(path)?,
            setup,
            (&options, points),
            &noise,
            target,
            &pictures,
        );
    }
    handeye_request::picture_options_without_target(
        &[
            (Opt::Camera, camera.is_some()),
            (Opt::CalibrateCamera, calibrate_camera),
            (Opt::RefineCamera, refine_camera),
            (Opt::PixelNoise, pixel_noise.is_some()),
            (Opt::SubpixWindow, subpix_window.is_some()),
        ],
        &handeye_request::CameraRequest {
            camera: camera.clone(),
            calibrate_camera,
            ..Default::default()
        },
    )
    .map_err(crate::errors::refused)?;
    let (stations, origin) = stations_of(robot_poses, sensor_poses, &columns)?;
    let cal = py
        .detach(|| calibrate(&stations, setup, &options))
        .map_err(|e| origin.refused(e))?;
    refuse_undetermined(&cal, limits)?;
    if !points.is_empty() && handeye::Answer::of(&cal).is_none() {
        return Err(crate::errors::refused(
            handeye_request::RequestError::PointsNeedCovariance,
        ));
    }
    let numbers = (1..=stations.len()).collect();
    Ok(SolveResult::from_calibration(crate::results::Solved {
        cal,
        stations,
        options,
        numbers,
        points,
        pictures: None,
    }))
}

/// The robot and sensor poses of a station file, as (N, 4, 4) arrays `base_T_gripper` and
/// `sensor_T_target`, through the command line's readers (the same columns, conventions and
/// `FILE:LINE:` errors, raised as `InputError`).
#[pyfunction]
#[pyo3(signature = (
    path, *, robot_format="quaternion", robot_rotation="quaternion", sensor_rotation="quaternion",
    units="m", angles="rad", sensor_file=None, join="row", robot_joints=None, robot_units=None, sensor_units=None, robot_model=None, columns=None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn read_stations<'py>(
    py: Python<'py>,
    path: PathBuf,
    robot_format: &str,
    robot_rotation: &str,
    sensor_rotation: &str,
    units: &str,
    angles: &str,
    sensor_file: Option<PathBuf>,
    join: &str,
    robot_joints: Option<PyRef<'py, crate::kinematics::PyKinematics>>,
    robot_units: Option<&str>,
    sensor_units: Option<&str>,
    robot_model: Option<&str>,
    columns: Option<std::collections::HashMap<String, String>>,
) -> PyResult<PosePair<'py>> {
    let columns = Columns {
        robot_format,
        robot_rotation,
        sensor_rotation,
        units,
        angles,
        sensor_file,
        join,
        robot_joints: robot_joints.as_deref(),
        robot_units,
        sensor_units,
        robot_model,
        images: None,
        columns,
    };
    let file = columns.source(path)?.read().map_err(from_file)?;
    let robot: Vec<Transform> = file.stations.iter().map(|s| s.base_T_gripper).collect();
    let sensor: Vec<Transform> = file.stations.iter().map(|s| s.sensor_T_target).collect();
    Ok((stack4(py, &robot), stack4(py, &sensor)))
}

/// Diagnoses a recording before anyone trusts an answer, as `handeye check` does: too few stations,
/// small rotations, parallel axes, unit and convention mistakes, outlier stations. Takes the poses
/// as `solve` does (arrays, or a station file's path). Returns a `Check`.
#[pyfunction]
#[pyo3(signature = (
    robot_poses, sensor_poses=None, *, setup="eye-in-hand", robot_format="quaternion",
    robot_rotation="quaternion", sensor_rotation="quaternion", units="m", angles="rad",
    sensor_file=None, join="row", robot_joints=None, robot_units=None, sensor_units=None, robot_model=None, columns=None
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn check(
    py: Python<'_>,
    robot_poses: &Bound<'_, PyAny>,
    sensor_poses: Option<&Bound<'_, PyAny>>,
    setup: &str,
    robot_format: &str,
    robot_rotation: &str,
    sensor_rotation: &str,
    units: &str,
    angles: &str,
    sensor_file: Option<PathBuf>,
    join: &str,
    robot_joints: Option<PyRef<'_, crate::kinematics::PyKinematics>>,
    robot_units: Option<&str>,
    sensor_units: Option<&str>,
    robot_model: Option<&str>,
    columns: Option<std::collections::HashMap<String, String>>,
) -> PyResult<Check> {
    let setup = setup_of(setup)?;
    let columns = Columns {
        robot_format,
        robot_rotation,
        sensor_rotation,
        units,
        angles,
        sensor_file,
        join,
        robot_joints: robot_joints.as_deref(),
        robot_units,
        sensor_units,
        robot_model,
        images: None,
        columns,
    };
    let (stations, origin) = stations_of(robot_poses, sensor_poses, &columns)?;
    // Arrays are checked as `solve` checks them (a file's reader has): a diagnosis of NaNs or of
    // reflections would say nothing true.
    handeye::validate_stations(&stations).map_err(|e| origin.refused(e))?;
    // A file is diagnosed as the command line's check diagnoses it (joint angles read the other
    // ways too); arrays as they are.
    let diagnosis = py.detach(|| match &origin {
        Origin::File(read) => handeye_io::diagnose_source(&read.source, &stations, setup),
        Origin::Arrays => handeye::diagnose(&stations, setup),
    });
    let json = handeye_io::to_json(&crate::errors::spelled_check(CheckReport::new(&diagnosis, setup)))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(Check::new(json))
}

/// A simulated run, as `handeye simulate` writes it: a camera viewing a target from varied
/// directions, with Gaussian noise per axis on the sensor (`rot_noise_deg`, `trans_noise_mm`) and the
/// robot (`robot_rot_noise_deg`, `robot_trans_noise_mm`), and a fraction `outliers` of sensor poses
/// corrupted (by up to 20° and 50 mm). The same seed gives the same run. `robot="scara"` (the tool
/// turns about the vertical only; `tilt_deg` between its axes) or `"gantry"` (it never turns) make
/// runs whose motions leave part of X free.
///
/// Returns `(robot_poses, sensor_poses, truth)`: two (N, 4, 4) arrays and the truth as a dict (`transform`,
/// `target`, the 1-based `outliers`, and the settings).
#[pyfunction]
#[pyo3(signature = (
    stations, *, setup="eye-in-hand", seed=1, rot_noise_deg=0.0, trans_noise_mm=0.0,
    robot_rot_noise_deg=0.0, robot_trans_noise_mm=0.0, outliers=0.0, robot="arm", tilt_deg=0.0
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = crate::errors::station_count)] stations: usize,
    setup: &str,
    #[pyo3(from_py_with = crate::errors::seed)] seed: u64,
    rot_noise_deg: f64,
    trans_noise_mm: f64,
    robot_rot_noise_deg: f64,
    robot_trans_noise_mm: f64,
    outliers: f64,
    robot: &str,
    tilt_deg: f64,
) -> PyResult<SimulatedRun<'py>> {
    let robot = handeye_request::SimulatedRobotRequest::from_name(robot)
        .ok_or_else(|| PyValueError::new_err(format!("robot={robot:?}: one of 'arm', 'scara', 'gantry'")))?;
    let config = SimulationRequest {
        stations,
        setup: setup_of(setup)?,
        seed,
        sensor_rot_deg: rot_noise_deg,
        sensor_trans_mm: trans_noise_mm,
        robot_rot_deg: robot_rot_noise_deg,
        robot_trans_mm: robot_trans_noise_mm,
        outliers,
        robot,
        tilt_deg,
    }
    .config()
    .map_err(refused)?;
    let sim = handeye::simulate(&config).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let robot: Vec<Transform> = sim.stations.iter().map(|s| s.base_T_gripper).collect();
    let sensor: Vec<Transform> = sim.stations.iter().map(|s| s.sensor_T_target).collect();
    let truth =
        handeye_io::to_json(&TruthReport::new(&config, &sim)).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let truth = py.import("json")?.call_method1("loads", (truth,))?;
    Ok((stack4(py, &robot), stack4(py, &sensor), truth))
}

/// The time, µs, of each of `repeat` calls of the Rust library's `calibrate` on these poses
/// (eye-in-hand, `method`), timed inside Rust: `bench/python_speed.py` times the package against it
/// in the same process. Not part of the API.
#[pyfunction]
pub(crate) fn _time_calibrate(
    py: Python<'_>,
    robot_poses: &Bound<'_, PyAny>,
    sensor_poses: &Bound<'_, PyAny>,
    method: &str,
    repeat: usize,
) -> PyResult<Vec<f64>> {
    let stations = pair(
        poses(robot_poses, "robot_poses")?,
        poses(sensor_poses, "sensor_poses")?,
        "robot_poses",
        "sensor_poses",
    )?;
    let options = Noise {
        rot_noise_deg: None,
        trans_noise_mm: None,
        robot_rot_noise_deg: None,
        robot_trans_noise_mm: None,
        min_rotation_deg: handeye::DEFAULT_MIN_MOTION_ANGLE_DEG,
    }
    .options(method_named(method)?, handeye_request::KnownRequest::default(), false)?;
    Ok(py.detach(|| {
        (0..repeat)
            .map(|_| {
                let start = std::time::Instant::now();
                let result = calibrate(&stations, handeye::Setup::EyeInHand, &options);
                let elapsed = start.elapsed().as_secs_f64() * 1e6;
                drop(result);
                elapsed
            })
            .collect()
    }))
}

/// One side of `compare`: a `Result`, or the path of a calibration `handeye solve --format json`
/// wrote.
fn compared(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<handeye_request::Compared> {
    if let Ok(result) = obj.cast::<SolveResult>() {
        let (cal, points) = result.get().answer();
        return Ok(handeye_request::Compared {
            name: name.to_string(),
            setup: cal.setup,
            method: cal.method.name().to_string(),
            transform: cal.transform,
            covariance: handeye::Answer::of(cal).map(|a| a.covariance),
            points,
        });
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: a Result, or the path of a calibration (handeye solve --format json)"
        ))
    })?;
    let saved = handeye_io::read_calibration(&path).map_err(from_file)?;
    Ok(handeye_request::Compared::of_file(&saved))
}

/// How far X moved between two calibrations of one cell, `a` and `b` (each a `Result`, or the path
/// of a calibration `handeye solve --format json` wrote), at the working points `at` (metres, sensor
/// frame: (3,) or (N, 3); default `a`'s), against the two answers' combined uncertainty, as
/// `handeye compare` says it.
///
/// Returns a dict: `verdict` (`same` or `moved`, beyond `max_sigma` σ), `summary`, `worst_sigmas`,
/// each point's `displacement_mm` and `sigmas`, and the rotation between the two X. Raises
/// `ValueError` when the two cannot be compared (other setups, no covariance), `InputError` for an
/// unreadable file.
#[pyfunction]
#[pyo3(signature = (a, b, *, at=None, max_sigma=3.0))]
pub(crate) fn compare<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    at: Option<&Bound<'py, PyAny>>,
    max_sigma: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let max_sigma = handeye_request::max_sigma(Some(max_sigma)).map_err(refused)?;
    let points = at
        .map(|p| crate::arrays::points(p, "at"))
        .transpose()?
        .unwrap_or_default();
    let (ca, cb) = (compared(a, "a")?, compared(b, "b")?);
    let report =
        handeye_request::compare(&ca, &cb, &points, max_sigma).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let text = handeye_io::to_json(&report).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
