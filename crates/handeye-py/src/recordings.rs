//! Recordings from Python: `read_bag`, over the same path as `handeye bag`.

use crate::arrays::stack4;
use crate::errors::{exception, input_error, refused};
use crate::options::setup_of;
use handeye::Transform;
use handeye_io::OutputError;
use handeye_request::{BagOptions, Destination, ExtractError, Recording, RequestError};
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

fn failed(e: ExtractError) -> PyErr {
    match e {
        ExtractError::Bag(b) => input_error(b.to_string(), Some(b.file.clone()), None),
        ExtractError::Stream(s) => crate::errors::from_file(s),
        ExtractError::Output(o @ OutputError::Exists { .. }) => exception(
            handeye_request::ErrorClass::Failure,
            format!("{o} (force=True replaces it)"),
        ),
        e => exception(e.class(), e.to_string()),
    }
}

/// Reads a recording into stations, as `handeye bag` does: a ROS bag (rosbag2 MCAP or sqlite3,
/// ROS 1 `.bag`) or two timestamped CSV streams (`robot_stream=`, `sensor_stream=`).
///
/// The robot's pose `base_T_gripper` is looked up in the tf tree (`base_frame` → `gripper_frame`,
/// interpolated) at each picture's stamp, corrected by the clock offset (estimated from the motion
/// unless `time_offset=` seconds gives it); or it comes from the joint states (`joint_states=` a
/// topic) through the recording's URDF on `/robot_description`, `kinematics=` a URDF or DH file,
/// or `robot_model=`; or from a pose topic (`robot_pose_topic=`, `PoseStamped` or
/// `TransformStamped`). The sensor is pictures (`image_topic=` with `target=`, and the bag's
/// camera_info or `camera=` a camera file), a tracker's tf frames (`sensor_frame=`,
/// `tracked_frame=`) or its pose topic (`sensor_pose_topic=`). One station is kept per stop of the
/// robot (speed below `still_mm_s` and `still_deg_s` over `still_window_ms`), or every frame with
/// `all_frames=True`.
///
/// Returns a dict: `report` (the command line's `--format json`, key for key), `base_T_gripper`
/// (N, 4, 4), `sensor_T_target` (N, 4, 4) for a tracker or streams, None for pictures (they are
/// posed when solved), `pictures` (a list of (H, W) uint8 arrays for pictures, else None),
/// `camera` (dict with `camera_matrix` (3, 3), `dist_coeffs`, `width`, `height`, as
/// `calibrate_camera` gives it, or None), `stamps_s` (N,) each station's stamp in the sensor's
/// clock (the robot's is `report["offset_s"]` later), and `stations_file`/`camera_file` (paths,
/// with `out_dir=`: `solve` reads them).
#[pyfunction]
#[pyo3(signature = (recording=None, *, base_frame=None, gripper_frame=None, image_topic=None, camera_info_topic=None, target=None, camera=None, sensor_frame=None, tracked_frame=None, joint_states=None, kinematics=None, robot_model=None, robot_pose_topic=None, sensor_pose_topic=None, robot_stream=None, sensor_stream=None, setup="eye-in-hand", time_offset=None, max_time_offset=None, all_frames=false, still_mm_s=None, still_deg_s=None, still_window_ms=None, out_dir=None, force=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn read_bag<'py>(
    py: Python<'py>,
    recording: Option<PathBuf>,
    base_frame: Option<String>,
    gripper_frame: Option<String>,
    image_topic: Option<String>,
    camera_info_topic: Option<String>,
    target: Option<&str>,
    camera: Option<PathBuf>,
    sensor_frame: Option<String>,
    tracked_frame: Option<String>,
    joint_states: Option<String>,
    kinematics: Option<PathBuf>,
    robot_model: Option<&str>,
    robot_pose_topic: Option<String>,
    sensor_pose_topic: Option<String>,
    robot_stream: Option<PathBuf>,
    sensor_stream: Option<PathBuf>,
    setup: &str,
    time_offset: Option<f64>,
    max_time_offset: Option<f64>,
    all_frames: bool,
    still_mm_s: Option<f64>,
    still_deg_s: Option<f64>,
    still_window_ms: Option<f64>,
    out_dir: Option<PathBuf>,
    force: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let target = target
        .map(|t| {
            t.parse::<handeye_vision::Target>()
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })
        .transpose()?;
    let camera_model = camera
        .as_ref()
        .map(|path| {
            handeye_vision::read_camera(path).map_err(|error| {
                refused(RequestError::Camera {
                    path: path.clone(),
                    error,
                })
            })
        })
        .transpose()?;
    let model = robot_model
        .map(handeye_request::robot_model)
        .transpose()
        .map_err(refused)?;
    if kinematics.is_some() && model.is_some() {
        return Err(PyValueError::new_err("kinematics= or robot_model=, not both"));
    }
    let chain = handeye_request::recording_chain(
        kinematics.as_deref(),
        model,
        base_frame.as_deref(),
        gripper_frame.as_deref(),
    )
    .map_err(crate::errors::from_file)?;
    let streams = robot_stream.is_some() || sensor_stream.is_some();
    let options = BagOptions {
        joint_states,
        chain,
        robot_pose_topic,
        sensor_pose_topic,
        base_frame,
        gripper_frame,
        image_topic,
        camera_info_topic,
        target,
        camera: camera_model,
        sensor_frame,
        tracked_frame,
        setup: Some(setup_of(setup)?),
        time_offset_s: time_offset,
        max_time_offset_s: max_time_offset,
        all_frames,
        still_mm_s,
        still_deg_s,
        still_window_ms,
    };
    let request = options.request(streams).map_err(refused)?;
    let source = match (&robot_stream, &sensor_stream, &recording) {
        (Some(robot), Some(sensor), None) => Recording::Streams { robot, sensor },
        (None, None, Some(path)) => Recording::Bag(path),
        (Some(_), Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "a recording or two streams (robot_stream=, sensor_stream=), not both",
            ));
        }
        (Some(_), None, _) | (None, Some(_), _) => {
            return Err(PyValueError::new_err(
                "robot_stream= and sensor_stream= go together: the robot's poses and the sensor's",
            ));
        }
        (None, None, None) => return Err(PyValueError::new_err("a recording is needed: its path")),
    };
    let destination = Destination {
        folder: out_dir.as_deref(),
        replace: force,
        keep_pictures: true,
    };
    let extracted = py
        .detach(|| handeye_request::extract(source, &request, &destination))
        .map_err(failed)?;
    let found = &extracted.found;
    let out = PyDict::new(py);
    let text = handeye_io::to_json(&extracted.report).map_err(|e| PyValueError::new_err(e.to_string()))?;
    out.set_item("report", py.import("json")?.call_method1("loads", (text,))?)?;
    let robot: Vec<Transform> = found.stations.iter().map(|s| s.base_T_gripper).collect();
    out.set_item("base_T_gripper", stack4(py, &robot))?;
    let sensor: Option<Vec<Transform>> = found.stations.iter().map(|s| s.sensor_T_target).collect();
    match sensor {
        Some(s) if found.camera.is_none() => out.set_item("sensor_T_target", stack4(py, &s))?,
        _ => out.set_item("sensor_T_target", py.None())?,
    }
    let stamps: Vec<f64> = found
        .stations
        .iter()
        .map(|s| s.stamp_ns as f64 / handeye::timeline::NS)
        .collect();
    out.set_item("stamps_s", stamps.into_pyarray(py))?;
    match &found.camera {
        Some(c) => {
            let pictures = PyList::empty(py);
            for p in &extracted.pictures {
                let (w, h) = (p.width() as usize, p.height() as usize);
                let a = Array2::from_shape_vec((h, w), p.pixels().to_vec())
                    .map_err(|e| PyValueError::new_err(e.to_string()))?;
                pictures.append(a.into_pyarray(py))?;
            }
            out.set_item("pictures", pictures)?;
            out.set_item("camera", crate::arrays::camera_dict(py, c)?)?;
        }
        None => {
            out.set_item("pictures", py.None())?;
            out.set_item("camera", py.None())?;
        }
    }
    let path = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    out.set_item("stations_file", path(&extracted.stations_file))?;
    out.set_item("camera_file", path(&extracted.camera_file))?;
    Ok(out)
}

/// What a ROS bag holds, as `handeye bag --list --format json` reports it, key for key: `format`,
/// `files`, `span_s`, `topics` (each `name`, `type`, `messages`, `rate_hz`), `tf` (each edge
/// `parent`, `child`, `static`, `samples`, `span_s`) and `damage`: the names to pass to
/// `read_bag`.
#[pyfunction]
pub(crate) fn list_bag<'py>(py: Python<'py>, recording: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let listing = py
        .detach(|| handeye_request::list_recording(&recording))
        .map_err(|b| failed(ExtractError::Bag(b)))?;
    let text = handeye_io::to_json(&listing).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
