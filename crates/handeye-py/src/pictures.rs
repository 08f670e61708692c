//! Pictures from Python: `solve(..., target=...)`, `detect` and `calibrate_camera`, over the same
//! pipeline as `handeye solve --target`, `handeye detect` and `handeye camera`.

use crate::arrays::matrix4;
use crate::errors::{PictureError as PicturesRefused, from_file, refused, refused_pictures};
use crate::options::{Columns, Noise};
use crate::results::SolveResult;
use handeye::{Setup, SolveOptions};
use handeye_io::{ImageStationFile, StationSource};
use handeye_request::{CameraRequest, PictureRequest};
use handeye_vision::{
    CalibrationFlags, CornerRefinement, PictureOutcome, Target, calibrate_detected, camera_from_pictures, detect_run,
    picture_report,
};
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// The picture options of `solve`.
pub(crate) struct PictureOptions {
    pub(crate) camera: CameraRequest,
    pub(crate) picture: PictureRequest,
    pub(crate) refinement: CornerRefinement,
    /// The σ beyond which the answer is refused, `None` when allowed.
    pub(crate) limits: Option<handeye::SigmaLimits>,
}

/// `subpix_window=N`: OpenCV's `cornerSubPix` with `winSize` (N, N); `None`, the saddle-point refiner.
pub(crate) fn refinement_of(subpix_window: Option<i64>) -> PyResult<CornerRefinement> {
    handeye_request::corner_refinement(subpix_window).map_err(refused)
}

fn target_of(spec: &str) -> PyResult<Target> {
    spec.parse()
        .map_err(|e: handeye_vision::TargetError| PyValueError::new_err(e.to_string()))
}

fn picture_stations(source: &StationSource) -> PyResult<(ImageStationFile, Vec<handeye_vision::PictureStation>)> {
    handeye_request::picture_source(source).map_err(refused)?;
    handeye_vision::read_picture_source(source).map_err(from_file)
}

pub(crate) fn solve_pictures(
    py: Python<'_>,
    source: &StationSource,
    setup: Setup,
    (options, points): (&SolveOptions, Vec<nalgebra::Vector3<f64>>),
    noise: &Noise,
    target: &str,
    pictures: &PictureOptions,
) -> PyResult<SolveResult> {
    let target = target_of(target)?;
    let (file, stations) = picture_stations(source)?;
    let camera = pictures.camera.choice().map_err(refused)?;
    let pixel = pictures
        .picture
        .pixel_options(&pictures.camera, noise.robot())
        .map_err(refused)?;
    let pc = py
        .detach(|| {
            let run = detect_run(&stations, &target, pictures.refinement, &camera)?;
            calibrate_detected(setup, &stations, &target, run, options, &pixel)
        })
        .map_err(|e| refused_pictures(&file, e))?;
    crate::errors::refuse_undetermined(&pc.calibration, pictures.limits)?;
    let report = crate::errors::spelled(picture_report(&pc, &stations));
    if !points.is_empty() && handeye::Answer::of(&pc.calibration).is_none() {
        return Err(refused(handeye_request::RequestError::PointsNeedCovariance));
    }
    let used = pc.run.used();
    let camera = pc.camera();
    let pose_covariance = pc.picture_pose_covariance(&target);
    let run = pc.run.clone();
    let corner_errors: crate::results::CornerErrors =
        Box::new(move |cv: &handeye::CrossValidation| handeye_vision::predicted_corner_rms(&run, &target, &camera, cv));
    Ok(SolveResult::from_report(
        crate::results::Solved {
            stations: pc.run.posed(&stations),
            numbers: used.iter().map(|&i| handeye_io::by_row(i)).collect(),
            cal: pc.calibration,
            options: *options,
            points,
            pictures: Some((corner_errors, pose_covariance)),
        },
        report,
    ))
}

/// Finds the board in every picture of a station file with an `image` column, as `handeye detect`
/// does, and poses it with the camera (`camera`: an OpenCV, ROS or ViSP file).
///
/// Returns one dict per station: `station` (1-based), `image`, `detected`, and when detected `ids`
/// (corner ids, OpenCV's numbering), `pixels` (a (K, 2) array) and `sensor_T_target` (4×4, by PnP);
/// when not, `skipped` says why. `subpix_window=N` places the corners as OpenCV's `cornerSubPix`
/// with `winSize` (N, N).
#[pyfunction]
#[pyo3(signature = (stations, *, target, camera, robot_format="quaternion", robot_rotation="quaternion", units="m", angles="rad", robot_joints=None, subpix_window=None, robot_units=None, sensor_units=None, robot_model=None, columns=None, images=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect<'py>(
    py: Python<'py>,
    stations: PathBuf,
    target: &str,
    camera: PathBuf,
    robot_format: &str,
    robot_rotation: &str,
    units: &str,
    angles: &str,
    robot_joints: Option<PyRef<'py, crate::kinematics::PyKinematics>>,
    #[pyo3(from_py_with = crate::errors::subpix_window)] subpix_window: Option<i64>,
    robot_units: Option<&str>,
    sensor_units: Option<&str>,
    robot_model: Option<&str>,
    columns: Option<std::collections::HashMap<String, String>>,
    images: Option<PathBuf>,
) -> PyResult<Bound<'py, PyList>> {
    let target = target_of(target)?;
    let refinement = refinement_of(subpix_window)?;
    let columns = Columns {
        robot_format,
        robot_rotation,
        sensor_rotation: "quaternion",
        units,
        angles,
        sensor_file: None,
        join: "row",
        robot_joints: robot_joints.as_deref(),
        robot_units,
        sensor_units,
        robot_model,
        images,
        columns,
    };
    let (file, stations) = picture_stations(&columns.source(stations)?)?;
    let camera = CameraRequest {
        camera: Some(camera),
        ..CameraRequest::default()
    }
    .choice()
    .map_err(refused)?;
    let run = py
        .detach(|| detect_run(&stations, &target, refinement, &camera))
        .map_err(|e| refused_pictures(&file, e))?;
    let list = PyList::empty(py);
    for (i, (outcome, station)) in run.outcomes.iter().zip(&stations).enumerate() {
        let d = PyDict::new(py);
        d.set_item("station", i + 1)?;
        d.set_item("image", &station.name)?;
        match outcome {
            PictureOutcome::Detected { detection, pose } => {
                d.set_item("detected", true)?;
                d.set_item("ids", detection.ids.clone())?;
                let pixels = Array2::from_shape_fn((detection.pixels.len(), 2), |(k, c)| detection.pixels[k][c]);
                d.set_item("pixels", pixels.into_pyarray(py))?;
                d.set_item("sensor_T_target", matrix4(py, pose))?;
            }
            PictureOutcome::Skipped(e) => {
                d.set_item("detected", false)?;
                d.set_item("skipped", e.to_string())?;
            }
        }
        list.append(d)?;
    }
    Ok(list)
}

/// Estimates a camera's intrinsics from pictures of the board, as `handeye camera` does: Zhang's
/// closed form, then Levenberg–Marquardt over the intrinsics, OpenCV's five distortion terms and
/// every picture's pose (`fix_aspect`, `no_tangential`, `no_k3` as OpenCV's flags).
///
/// Returns a dict: `camera_matrix` (3×3) and `dist_coeffs` (k1 k2 p1 p2 k3) as arrays, as
/// `cv2.calibrateCamera` returns them, `width`, `height`, `rms` (px, `calibrateCamera`'s return
/// value), `sigma` (1σ of fx fy cx cy k1 k2 p1 p2 k3), `per_image_rms` and `used` / `skipped` (the
/// pictures, by index). `subpix_window=N` places the corners as OpenCV's `cornerSubPix` with
/// `winSize` (N, N), to reproduce `calibrateCamera` on OpenCV's corners.
#[pyfunction]
#[pyo3(signature = (images, *, target, fix_aspect=false, no_tangential=false, no_k3=false, subpix_window=None))]
pub(crate) fn calibrate_camera<'py>(
    py: Python<'py>,
    images: Vec<PathBuf>,
    target: &str,
    fix_aspect: bool,
    no_tangential: bool,
    no_k3: bool,
    #[pyo3(from_py_with = crate::errors::subpix_window)] subpix_window: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let target = target_of(target)?;
    let refinement = refinement_of(subpix_window)?;
    let names: Vec<String> = images.iter().map(|p| p.display().to_string()).collect();
    let flags = CalibrationFlags {
        fix_aspect,
        no_tangential,
        no_k3,
    };
    let found = py
        .detach(|| camera_from_pictures(&images, &names, &target, refinement, flags))
        .map_err(|e| PicturesRefused::new_err(e.to_string()))?;
    let c = &found.calibration;
    let d = crate::arrays::camera_dict(py, &c.camera)?;
    d.set_item("rms", c.rms)?;
    d.set_item("sigma", c.sigma.to_vec())?;
    d.set_item("per_image_rms", c.view_rms.clone())?;
    d.set_item("used", found.used.clone())?;
    let skipped: Vec<(usize, String)> = found.skipped.iter().map(|(i, e)| (*i, e.to_string())).collect();
    d.set_item("skipped", skipped)?;
    Ok(d)
}
