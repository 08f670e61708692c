//! What the toolkit returns: `Result` (one calibration, its report built only when asked for) and
//! `Check` (a diagnosis).

use crate::arrays::matrix4;
use handeye::{Calibration, SolveOptions, Station, Transform};
use handeye_io::Report;
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::OnceLock;

/// Where a `Result`'s report comes from: built only when asked for, so that a call that wants X
/// alone pays for X alone.
enum Source {
    Calibration,
    Report(Box<Report>),
}

/// Each station's RMS corner error from its predicted pose (pictures), for the cross-validation.
pub(crate) type CornerErrors = Box<dyn Fn(&handeye::CrossValidation) -> Vec<Option<f64>> + Send + Sync>;

/// What predictions and cross-validation need of a solve: the answer, the stations it came from
/// (as the core took them) and how they were solved.
pub(crate) struct Solved {
    pub(crate) cal: Calibration,
    pub(crate) stations: Vec<Station>,
    pub(crate) options: SolveOptions,
    /// Each station's 1-based number in the file (the rows the pictures were found in).
    pub(crate) numbers: Vec<usize>,
    /// The working points asked for at the solve.
    pub(crate) points: Vec<nalgebra::Vector3<f64>>,
    /// What a run from pictures adds: the corners' cross-validation, and PnP's pose covariance.
    pub(crate) pictures: Option<(CornerErrors, nalgebra::Matrix6<f64>)>,
}

/// One calibration: `X` and `target` as 4×4 arrays, and the report the command line prints as JSON
/// (`to_dict()`, `to_json()`, and its parts as attributes).
///
/// `X` is `gripper_T_sensor` eye-in-hand and `base_T_sensor` eye-to-hand; `target` is
/// `base_T_target` eye-in-hand and `gripper_T_target` eye-to-hand (`a_T_b` maps points in frame b
/// into frame a).
#[pyclass(module = "handeye", frozen, name = "Result")]
pub(crate) struct SolveResult {
    x: Transform,
    target: Transform,
    source: Source,
    solved: Solved,
    /// The report without the cross-validation (which costs a solve per station).
    json: OnceLock<String>,
    /// The whole report, as `--format json` prints it.
    full: OnceLock<String>,
}

impl SolveResult {
    pub(crate) fn from_calibration(solved: Solved) -> Self {
        Self {
            x: solved.cal.transform,
            target: solved.cal.target,
            source: Source::Calibration,
            solved,
            json: OnceLock::new(),
            full: OnceLock::new(),
        }
    }

    pub(crate) fn from_report(solved: Solved, report: Report) -> Self {
        Self {
            x: solved.cal.transform,
            target: solved.cal.target,
            source: Source::Report(Box::new(report)),
            solved,
            json: OnceLock::new(),
            full: OnceLock::new(),
        }
    }
}

/// What the sensor's sighting adds beyond the fit's noise: PnP's pose covariance from pictures.
impl Solved {
    fn sighting(&self) -> nalgebra::Matrix6<f64> {
        self.pictures.as_ref().map_or(nalgebra::Matrix6::zeros(), |p| p.1)
    }
}

impl SolveResult {
    /// The answer, for `compare`.
    pub(crate) fn answer(&self) -> (&Calibration, Vec<nalgebra::Vector3<f64>>) {
        let s = &self.solved;
        let points = match (
            s.points.is_empty(),
            handeye::predict(&s.cal, &s.stations, &[], &s.sighting()),
        ) {
            (false, _) => s.points.clone(),
            (true, Some(p)) => p.points.iter().map(|q| q.sensor_point).collect(),
            (true, None) => vec![],
        };
        (&s.cal, points)
    }

    fn report(&self, cross_validation: bool) -> PyResult<Report> {
        let s = &self.solved;
        let report = match &self.source {
            Source::Calibration => crate::errors::spelled(Report::new(&s.cal)),
            Source::Report(report) => report.as_ref().clone(),
        };
        let accuracy = handeye_request::AccuracyRequest {
            points: s.points.clone(),
            cross_validation,
            cross_validation_always: false,
        };
        let numbers = &s.numbers;
        let pictures = s.pictures.as_ref().map(|(f, c)| handeye_request::PictureAccuracy {
            corner_errors: f.as_ref(),
            pose_covariance: *c,
        });
        handeye_request::with_accuracy(
            report,
            &s.cal,
            &s.stations,
            &s.options,
            &accuracy,
            &|i| numbers.get(i).copied().unwrap_or(i + 1),
            pictures.as_ref(),
        )
        .map_err(crate::errors::refused)
    }

    fn json(&self) -> PyResult<&str> {
        if let Some(j) = self.json.get() {
            return Ok(j);
        }
        let text = handeye_io::to_json(&self.report(false)?).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(self.json.get_or_init(|| text))
    }

    fn full_json(&self, py: Python<'_>) -> PyResult<&str> {
        if let Some(j) = self.full.get() {
            return Ok(j);
        }
        let report = py.detach(|| self.report(true))?;
        let text = handeye_io::to_json(&report).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(self.full.get_or_init(|| text))
    }

    fn key<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        // A key the report leaves out (`prediction` of a method without a covariance) is None.
        py.import("json")?
            .call_method1("loads", (self.json()?,))?
            .call_method1("get", (key,))
    }
}

#[pymethods]
impl SolveResult {
    /// X as a 4×4 array.
    #[getter(X)]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix4(py, &self.x)
    }

    /// The other constant transform as a 4×4 array.
    #[getter]
    fn target<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix4(py, &self.target)
    }

    /// `translation_mm_1sigma`, `rotation_deg_1sigma` (per axis of X's parent frame) and the 6×6
    /// `covariance` (rot x y z in rad, then t x y z in m); None for the closed-form methods.
    #[getter]
    fn uncertainty<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "uncertainty")
    }

    /// The stations left out: dicts of `station` (1-based), `rotation_deg`, `translation_mm`.
    #[getter]
    fn outliers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "outliers")
    }

    /// Each station's residual and their RMS.
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "residuals")
    }

    /// Uniqueness (Theorem 4), solvability, warnings, the fit's status.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "diagnostics")
    }

    /// The noise σ used (sensor, robot) and whether it was estimated.
    #[getter]
    fn noise<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "noise")
    }

    /// What was held where the motions leave X free (a SCARA's height, a gantry's position): dicts
    /// of `quantity`, `object`, `frame`, `direction`, `value_m`, `sigma_mm`, `source` (`user`, or
    /// `free` when held at 0 by `allow_undetermined=True`) and `used`; empty for a general run.
    #[getter]
    fn constraints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "constraints")
    }

    /// What the motions determine: `class` (`general`, `parallel-rotation-axes`,
    /// `translation-only`), `free_dof`, and for parallel axes their common axis in the base,
    /// gripper and sensor frames.
    #[getter]
    fn motion_class<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "motion_class")
    }

    /// The method's name.
    #[getter]
    fn method<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "method")
    }

    /// Where the working points land in the robot base frame, with their 1σ ellipsoids in mm and
    /// the term that dominates each (`ml`): the points given to `solve(at=...)`, or the board's
    /// mean position as the sensor saw it. `None` for the closed-form methods.
    #[getter]
    fn prediction<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "prediction")
    }

    /// Each station's sensor pose predicted by the answer of the other stations (leave-one-out; 10
    /// folds beyond 30 stations): `rms_translation_mm`, `rms_rotation_deg` (the accuracy to quote),
    /// per station, and where each station puts the constant transform (`spread`). Computed when
    /// first asked for (or by `to_dict()`): one solve per fold. Beyond 5,000 stations, as on the
    /// command line, it is not run (None; `to_dict()["cross_validation_skipped"]` says so).
    #[getter]
    fn cross_validation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.full_json(py)?,))?
            .call_method1("get", ("cross_validation",))
    }

    /// Where `points` (metres in the sensor frame: one (3,) or (N, 3)) land in the robot base
    /// frame, with their 1σ ellipsoids in mm and the dominant term, as `handeye solve --at` gives
    /// them. Eye-in-hand they are seen from `base_T_gripper` (4×4), or from the station nearest
    /// the mean gripper position. Raises `ValueError` for a method without a covariance.
    #[pyo3(signature = (points, base_T_gripper=None))]
    #[allow(non_snake_case)]
    fn predict<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        base_T_gripper: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.solved;
        let points = crate::arrays::points(points, "points")?;
        let refuse = || crate::errors::refused(handeye_request::RequestError::PointsNeedCovariance);
        let mut prediction = handeye::predict(&s.cal, &s.stations, &points, &s.sighting()).ok_or_else(refuse)?;
        if let Some(pose) = base_T_gripper {
            let pose = crate::arrays::single_pose(pose, "base_T_gripper")?;
            let answer = handeye::Answer::of(&s.cal).ok_or_else(refuse)?;
            let mut sighting = handeye::Sighting::with_noise(&answer.noise, nalgebra::Vector3::zeros());
            sighting.pose_covariance += s.sighting();
            prediction.station = None;
            prediction.points = points
                .iter()
                .map(|p| handeye::predict_point(&answer, &pose, p, &sighting))
                .collect();
        }
        let numbers = &s.numbers;
        let report =
            handeye_request::prediction_report(&s.cal, &prediction, &|i| numbers.get(i).copied().unwrap_or(i + 1));
        let text = handeye_io::to_json(&report).map_err(|e| PyValueError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The report as a dict: the command line's `--format json`, key for key (with the
    /// cross-validation, computed when first asked for).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.full_json(py)?,))
    }

    /// The report as the command line's `--format json` prints it.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        self.full_json(py).map(str::to_string)
    }

    /// What a person wants at a prompt: X's translation and roll-pitch-yaw, their 1σ, and how it
    /// was found.
    fn __repr__(&self) -> PyResult<String> {
        let t = self.x.translation * 1e3;
        let [r, p, y] = handeye_io::urdf_rpy(&self.x.rotation).map(f64::to_degrees);
        let v: serde_json::Value =
            serde_json::from_str(self.json()?).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let numbers = |key: &str| -> Option<Vec<f64>> {
            v["uncertainty"][key]
                .as_array()
                .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
        };
        let sigma = match (numbers("translation_mm_1sigma"), numbers("rotation_deg_1sigma")) {
            (Some(ts), Some(rs)) if ts.len() == 3 && rs.len() == 3 => format!(
                " ±[{:.2}, {:.2}, {:.2}] mm ±[{:.3}, {:.3}, {:.3}]°",
                ts[0], ts[1], ts[2], rs[0], rs[1], rs[2]
            ),
            _ => String::new(),
        };
        Ok(format!(
            "<handeye.Result {} translation [{:.3}, {:.3}, {:.3}] mm, roll-pitch-yaw [{:.3}, {:.3}, {:.3}]°{sigma}; \
             {} setup, method {}, {} stations, {} left out>",
            v["transform"]["name"].as_str().unwrap_or("X"),
            t.x,
            t.y,
            t.z,
            r,
            p,
            y,
            v["setup"].as_str().unwrap_or("?"),
            v["method"].as_str().unwrap_or("?"),
            v["stations"].as_u64().unwrap_or(0),
            v["outliers"].as_array().map_or(0, Vec::len)
        ))
    }
}

/// The diagnosis of a recording: `verdict` (`ok`, `warning`, `fail`), `findings` (dicts of `kind`,
/// `stations`, `message`, `severity`) and `next_motion`, as `handeye check --format json` prints them.
#[pyclass(module = "handeye", frozen)]
pub(crate) struct Check {
    json: String,
}

impl Check {
    pub(crate) fn new(json: String) -> Self {
        Self { json }
    }
}

#[pymethods]
impl Check {
    /// `ok`, `warning` or `fail`.
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item("verdict")
    }

    /// What was found, most severe first.
    #[getter]
    fn findings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item("findings")
    }

    /// The rotation axis the motions cover least, when the verdict is not ok.
    #[getter]
    fn next_motion<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item("next_motion")
    }

    /// The diagnosis as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.json.as_str(),))
    }

    /// The diagnosis as JSON.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The verdict and the kinds found.
    fn __repr__(&self) -> String {
        let v: serde_json::Value = serde_json::from_str(&self.json).unwrap_or_default();
        let kinds: Vec<&str> = v["findings"]
            .as_array()
            .map(|a| a.iter().filter_map(|f| f["kind"].as_str()).collect())
            .unwrap_or_default();
        format!(
            "<handeye.Check verdict {}{}>",
            v["verdict"].as_str().unwrap_or("?"),
            if kinds.is_empty() {
                String::new()
            } else {
                format!(": {}", kinds.join(", "))
            }
        )
    }
}
