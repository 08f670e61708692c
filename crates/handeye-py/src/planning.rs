//! Recording plans from Python: `plan`, through the request layer the command line uses.

use crate::arrays::stack4;
use crate::errors::{bad_array, exception, from_file, refused};
use crate::kinematics::PyKinematics;
use crate::kinematics::pose_list;
use handeye_request::{ErrorClass, PlanRequest};
use numpy::{IntoPyArray, ndarray::Array2};
use pyo3::prelude::*;
use std::path::PathBuf;

fn one_pose(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<handeye::Transform>> {
    let Some(obj) = obj else { return Ok(None) };
    let (p, one) = pose_list(obj, what)?;
    if !one {
        return Err(bad_array(format!("{what}: one 4×4 pose")));
    }
    Ok(p.first().copied())
}

/// A recording plan, as `handeye plan --format json` reports it (a dict), with `joints` (N, n,
/// radians or metres), `base_T_gripper` (N, 4, 4), `stations_csv` (the station file `solve` reads
/// once the pictures are taken) and `urscript` (a movej program, six-joint arms; else None).
///
/// The robot is `robot_model=` or `kinematics=` (a URDF or DH table); `x` (X, a 4×4) and
/// `board_pose` (`base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand) roughly; `recorded`,
/// a station file of what has been recorded, plans the stations to add (its answer replaces `x`
/// and `board_pose`). Every other keyword is the command's option of the same name.
#[pyfunction]
#[pyo3(signature = (robot_model=None, kinematics=None, *, setup="eye-in-hand", stations=None, until_mm=None, recorded=None, target="chessboard:9x6:0.025", camera=None, fov_deg=None, resolution=None, x=None, board_pose=None, start_joints_deg=None, max_tilt_deg=None, min_square_px=None, margin_px=None, pixel_noise=None, robot_rot_noise_deg=None, robot_trans_noise_mm=None, floor_z=None, keep_out=None, at=None, seed=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan<'py>(
    py: Python<'py>,
    robot_model: Option<String>,
    kinematics: Option<PathBuf>,
    setup: &str,
    stations: Option<&Bound<'py, PyAny>>,
    until_mm: Option<f64>,
    recorded: Option<PathBuf>,
    target: &str,
    camera: Option<PathBuf>,
    fov_deg: Option<f64>,
    resolution: Option<String>,
    x: Option<&Bound<'py, PyAny>>,
    board_pose: Option<&Bound<'py, PyAny>>,
    start_joints_deg: Option<Vec<f64>>,
    max_tilt_deg: Option<f64>,
    min_square_px: Option<f64>,
    margin_px: Option<f64>,
    pixel_noise: Option<f64>,
    robot_rot_noise_deg: Option<f64>,
    robot_trans_noise_mm: Option<f64>,
    floor_z: Option<f64>,
    keep_out: Option<Vec<f64>>,
    at: Option<[f64; 3]>,
    seed: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let kin = PyKinematics::new(kinematics, robot_model, None, None, None)?;
    let setup: handeye::Setup = setup
        .parse()
        .map_err(|e: handeye::UnknownSetup| pyo3::exceptions::PyValueError::new_err(format!("setup: {e}")))?;
    let target: handeye_vision::Target = target
        .parse()
        .map_err(|e: handeye_vision::TargetError| pyo3::exceptions::PyValueError::new_err(format!("target: {e}")))?;
    let camera = handeye_request::plan_camera(camera.as_deref(), fov_deg, resolution.as_deref()).map_err(refused)?;
    let keep_out = match keep_out {
        None => None,
        Some(b) => Some(<[f64; 6]>::try_from(b.as_slice()).map_err(|_| {
            pyo3::exceptions::PyValueError::new_err("keep_out: six numbers x0 y0 z0 x1 y1 z1, metres in the base frame")
        })?),
    };
    let stations = match stations {
        None => None,
        Some(s) => Some(crate::errors::station_count(s)?),
    };
    let recorded_stations = match &recorded {
        Some(path) => {
            handeye_io::StationSource::file(path.clone())
                .read()
                .map_err(from_file)?
                .stations
        }
        None => vec![],
    };
    let request = PlanRequest {
        setup,
        stations,
        until_mm,
        x: one_pose(x, "x")?,
        board_pose: one_pose(board_pose, "board_pose")?,
        start_joints_deg,
        max_tilt_deg,
        min_square_px,
        margin_px,
        pixel_noise_px: pixel_noise,
        robot_rot_deg: robot_rot_noise_deg,
        robot_trans_mm: robot_trans_noise_mm,
        floor_z,
        keep_out,
        seed: seed.map(crate::errors::seed).transpose()?.unwrap_or(1),
        at: match at {
            Some(p) => Some(handeye_request::checked_work_point("at", p).map_err(refused)?),
            None => None,
        },
    };
    let (mut cell, settings) = request
        .cell(kin.chain(), kin.model(), camera, target)
        .map_err(refused)?;
    if !recorded_stations.is_empty()
        && let Ok(cal) = handeye::calibrate(&recorded_stations, setup, &handeye::SolveOptions::default())
    {
        cell.x = cal.transform;
        cell.target_pose = cal.target;
    }
    let made = handeye_vision::plan(&cell, &settings, &recorded_stations)
        .map_err(|e| exception(ErrorClass::Failure, e.to_string()))?;
    let report = made.report(&cell, &settings, &kin.origin(), recorded_stations.len());
    let json = handeye_io::to_json(&report).map_err(|e| exception(ErrorClass::Failure, e.to_string()))?;
    let dict = py.import("json")?.call_method1("loads", (json,))?;
    let n = cell.ik.chain().joints.len();
    let joints = Array2::from_shape_fn((made.stations.len(), n), |(i, j)| made.stations[i].joints[j]).into_pyarray(py);
    let poses: Vec<handeye::Transform> = made.stations.iter().map(|s| s.base_T_gripper).collect();
    dict.set_item("joints", joints)?;
    dict.set_item("base_T_gripper", stack4(py, &poses))?;
    dict.set_item("stations_csv", handeye_io::plan_csv(&report))?;
    dict.set_item("urscript", handeye_io::urscript(&report))?;
    Ok(dict)
}
