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
            Source::Calibration(cal) => handeye_io::to_json(&Report::new(cal)),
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

    fn __repr__(&self) -> String {
        let t = self.x.translation * 1e3;
        format!("<handeye.Result X translation [{:.3}, {:.3}, {:.3}] mm>", t.x, t.y, t.z)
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

    fn __repr__(&self) -> String {
        "<handeye.Check>".to_string()
    }
}
