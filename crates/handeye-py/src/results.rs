//! What the toolkit returns: `Result` (one calibration, its report built only when asked for) and
//! `Check` (a diagnosis).

use crate::arrays::matrix4;
use handeye::{Calibration, Transform};
use handeye_io::Report;
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::OnceLock;

/// Where a `Result`'s report comes from: built only when asked for, so that a call that wants X
/// alone pays for X alone.
enum Source {
    Calibration(Box<Calibration>),
    Report(Box<Report>),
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
    json: OnceLock<String>,
}

impl SolveResult {
    pub(crate) fn from_calibration(cal: Calibration) -> Self {
        Self {
            x: cal.transform,
            target: cal.target,
            source: Source::Calibration(Box::new(cal)),
            json: OnceLock::new(),
        }
    }

    pub(crate) fn from_report(x: Transform, target: Transform, report: Report) -> Self {
        Self {
            x,
            target,
            source: Source::Report(Box::new(report)),
            json: OnceLock::new(),
        }
    }

    fn json(&self) -> PyResult<&str> {
        if let Some(j) = self.json.get() {
            return Ok(j);
        }
        let text = match &self.source {
            Source::Calibration(cal) => handeye_io::to_json(&crate::errors::spelled(Report::new(cal))),
            Source::Report(report) => handeye_io::to_json(report.as_ref()),
        }
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(self.json.get_or_init(|| text))
    }

    fn key<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        self.to_dict(py)?.get_item(key)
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

    /// The method's name.
    #[getter]
    fn method<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.key(py, "method")
    }

    /// The report as a dict: the command line's `--format json`, key for key.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (self.json()?,))
    }

    /// The report as the command line's `--format json` prints it.
    fn to_json(&self) -> PyResult<String> {
        self.json().map(str::to_string)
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
