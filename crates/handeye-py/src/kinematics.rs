//! Forward and inverse kinematics from Python: `Kinematics` (a URDF, a DH table or a built-in
//! model), `forward_kinematics` and `inverse_kinematics`, through the readers the command line uses.

use crate::arrays::{joint_rows, matrix4, poses, stack4};
use crate::errors::{bad_array, from_file, input_error};
use handeye::Transform;
use handeye::kinematics::{Chain, InverseKinematics, JointKind};
use handeye_io::{JointLayout, KinematicsSpec};
use numpy::{IntoPyArray, ndarray::Array2};
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A robot's forward kinematics: `Kinematics("robot.urdf", base_link=..., tip_link=...)`, a DH
/// table in YAML (`Kinematics("table.yaml")`), or a built-in model (`Kinematics(robot_model="ur5e")`:
/// ur3e, ur5e, ur10e, ur16e from `base` to `tool0`; panda from `panda_link0` to the flange
/// `panda_link8`). `tool` (a 4×4 `tip_T_tool`, metres) is appended to the tip: the poses, and X
/// eye-in-hand, are then the tool's.
///
/// `forward(joints, angles="rad", units="m")` gives `base_T_tip`; pass it as `robot_joints=` to
/// `solve`, `check` and `read_stations` to read a station file whose robot columns are joints.
#[pyclass(module = "handeye", frozen, name = "Kinematics")]
pub(crate) struct PyKinematics {
    pub(crate) spec: KinematicsSpec,
    pub(crate) tool: Option<Transform>,
    chain: Chain,
}

impl PyKinematics {
    /// The chain.
    pub(crate) fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The built-in model, when it is one.
    pub(crate) fn model(&self) -> Option<handeye::kinematics::RobotModel> {
        match &self.spec {
            KinematicsSpec::Model(m) => Some(*m),
            _ => None,
        }
    }

    /// What the kinematics are, as reports name them: the model, or the file.
    pub(crate) fn origin(&self) -> String {
        match &self.spec {
            KinematicsSpec::Model(m) => m.name().to_string(),
            KinematicsSpec::File { path, .. } => path.display().to_string(),
            _ => "kinematics".to_string(),
        }
    }

    /// The joint layout of a station file read with these kinematics.
    pub(crate) fn layout(&self, degrees: bool, millimetres: bool) -> JointLayout {
        JointLayout {
            kinematics: self.spec.clone(),
            degrees,
            millimetres,
            tool: self.tool,
            dh_convention: None,
        }
    }
}

#[pymethods]
impl PyKinematics {
    #[new]
    #[pyo3(signature = (path=None, *, robot_model=None, base_link=None, tip_link=None, tool=None))]
    pub(crate) fn new(
        path: Option<PathBuf>,
        robot_model: Option<String>,
        base_link: Option<String>,
        tip_link: Option<String>,
        tool: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let spec = match (path, robot_model) {
            (Some(path), None) => KinematicsSpec::File {
                path,
                base_link,
                tip_link,
            },
            (None, Some(name)) if base_link.is_none() && tip_link.is_none() => {
                KinematicsSpec::Model(handeye_request::robot_model(&name).map_err(crate::errors::refused)?)
            }
            (None, Some(_)) => {
                return Err(PyValueError::new_err(
                    "base_link and tip_link choose a URDF's chain; a built-in model has its own",
                ));
            }
            _ => {
                return Err(PyValueError::new_err(
                    "give the path of a URDF or DH table, or robot_model= (one of them)",
                ));
            }
        };
        let tool = match tool {
            None => None,
            Some(t) => {
                let array = t.py().import("numpy")?.call_method1("asarray", (t, "float64"))?;
                let one = array
                    .call_method1("reshape", ((1, 4, 4),))
                    .map_err(|_| bad_array("tool: a 4×4 pose"))?;
                Some(poses(&one, "tool")?[0])
            }
        };
        if let Some(t) = &tool {
            if !t.rotation.iter().chain(t.translation.iter()).all(|v| v.is_finite()) {
                return Err(bad_array("tool: contains a non-finite number"));
            }
            if t.translation.amax() > handeye::MAX_TRANSLATION_M {
                return Err(bad_array(format!(
                    "tool: its translation is beyond the {} km any recording spans; check its units (metres)",
                    handeye::MAX_TRANSLATION_M / 1e3
                )));
            }
        }
        if let Some(t) = &tool
            && handeye::Transform::checked(t.rotation, t.translation).is_err()
        {
            return Err(bad_array("tool: its 3×3 part is not a rotation matrix"));
        }
        let layout = JointLayout {
            kinematics: spec.clone(),
            degrees: false,
            millimetres: false,
            tool,
            dh_convention: None,
        };
        let chain = layout.load().map_err(from_file)?.chain;
        Ok(Self { spec, tool, chain })
    }

    /// The joints, in the order joint values are given.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joint_names().iter().map(|s| s.to_string()).collect()
    }

    /// The frame the poses are in.
    #[getter]
    fn base_frame(&self) -> String {
        self.chain.base_frame.clone()
    }

    /// The frame the poses are of.
    #[getter]
    fn tip_frame(&self) -> String {
        self.chain.tip_frame.clone()
    }

    /// `base_T_tip` at `joints`, (N, n) for N stations (an (N, 4, 4) array) or (n,) for one (a 4×4).
    /// Revolute joints in `angles` (rad or deg), prismatic ones in `units` (m or mm). Values that
    /// look like degrees while radians are declared raise `InputError`; values outside a joint's
    /// limits warn (`UserWarning`), naming the station and joint.
    #[pyo3(signature = (joints, angles="rad", units="m"))]
    fn forward<'py>(
        &self,
        py: Python<'py>,
        joints: &Bound<'py, PyAny>,
        angles: &str,
        units: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (degrees, millimetres) = (
            crate::errors::angle_unit(angles)?.is_degrees(),
            crate::errors::length_unit(units)?.is_millimetres(),
        );
        let (rows, one) = joint_rows(joints, "joints")?;
        let n = self.chain.joints.len();
        if let Some(k) = rows.iter().position(|r| r.len() != n) {
            return Err(bad_array(format!(
                "joints[{k}]: {} values for a chain of {n} joints ({})",
                rows[k].len(),
                self.chain.joint_names().join(", ")
            )));
        }
        // The readers' own conversion and checks, so that an array and a station file agree.
        let refused = |k: Option<usize>, reason| {
            let e = handeye_io::InputError::new("joints", None, reason);
            let hint = crate::errors::keyword_for(&e);
            input_error(
                match k {
                    Some(k) => format!("joints[{k}]: {}{hint}", e.message()),
                    None => format!("{}{hint}", e.message()),
                },
                None,
                None,
            )
        };
        let rows: Vec<Vec<f64>> = rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                handeye_io::joint_values(&self.chain, r, degrees, millimetres).map_err(|e| refused(Some(k), e))
            })
            .collect::<PyResult<_>>()?;
        if !degrees && let Some((_, reason)) = handeye_io::degrees_refusal(&self.chain, rows.iter().map(Vec::as_slice))
        {
            return Err(refused(None, reason));
        }
        let mut out = Vec::with_capacity(rows.len());
        for (k, q) in rows.iter().enumerate() {
            let pose = self
                .chain
                .base_t_tip(q)
                .map_err(|e| bad_array(format!("joints[{k}]: {e}")))?;
            for o in self.chain.outside_limits(q) {
                let j = &self.chain.joints[o.joint];
                let show = |v: f64| {
                    if degrees && j.kind == JointKind::Revolute {
                        v.to_degrees()
                    } else {
                        v
                    }
                };
                PyErr::warn(
                    py,
                    &py.get_type::<PyUserWarning>(),
                    &std::ffi::CString::new(format!(
                        "station {}: joint {} at {} is outside its limits {} … {}",
                        k + 1,
                        j.name,
                        show(o.value),
                        show(o.limits.lower),
                        show(o.limits.upper)
                    ))
                    .unwrap_or_default(),
                    1,
                )?;
            }
            out.push(pose);
        }
        Ok(if one {
            matrix4(py, &out[0]).into_any()
        } else {
            stack4(py, &out).into_any()
        })
    }

    /// Joint values putting the tip at `poses` (a 4×4, or (N, 4, 4)): (n,) or (N, n), in `angles`
    /// and `units`. Closed form for the UR e-Series, numeric otherwise, within the joint limits; each
    /// solution the one nearest the one before it (the first nearest `seed`, default the model's
    /// ready pose or the middle of the limits). A pose out of reach raises `InputError` naming it
    /// and how far out of reach it is.
    #[pyo3(signature = (poses, seed=None, angles="rad", units="m"))]
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        poses: &Bound<'py, PyAny>,
        seed: Option<Vec<f64>>,
        angles: &str,
        units: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let units = (
            crate::errors::angle_unit(angles)?.is_degrees(),
            crate::errors::length_unit(units)?.is_millimetres(),
        );
        self.solve_all(py, poses, seed, self.model(), units)
    }

    fn __repr__(&self) -> String {
        format!(
            "handeye.Kinematics({} joints, {} to {})",
            self.chain.joints.len(),
            self.chain.base_frame,
            self.chain.tip_frame
        )
    }
}

/// `base_T_tip` from joint values, as `handeye fk` computes it: `Kinematics(kinematics,
/// robot_model=..., base_link=..., tip_link=..., tool=...).forward(joints, angles, units)`.
#[pyfunction]
#[pyo3(signature = (joints, kinematics=None, *, robot_model=None, base_link=None, tip_link=None, tool=None, angles="rad", units="m"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward_kinematics<'py>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    kinematics: Option<PathBuf>,
    robot_model: Option<String>,
    base_link: Option<String>,
    tip_link: Option<String>,
    tool: Option<&Bound<'py, PyAny>>,
    angles: &str,
    units: &str,
) -> PyResult<Bound<'py, PyAny>> {
    PyKinematics::new(kinematics, robot_model, base_link, tip_link, tool)?.forward(py, joints, angles, units)
}

/// Poses given as one 4×4 or an (N, 4, 4) array, and whether it was one.
pub(crate) fn pose_list(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Vec<handeye::Transform>, bool)> {
    let array = obj.py().import("numpy")?.call_method1("asarray", (obj, "float64"))?;
    let one = array.getattr("ndim")?.extract::<usize>()? == 2;
    let stacked = if one {
        array
            .call_method1("reshape", ((1, 4, 4),))
            .map_err(|_| bad_array(format!("{what}: a 4×4 pose or an (N, 4, 4) array")))?
    } else {
        array
    };
    Ok((poses(&stacked, what)?, one))
}

impl PyKinematics {
    fn solve_all<'py>(
        &self,
        py: Python<'py>,
        poses: &Bound<'py, PyAny>,
        seed: Option<Vec<f64>>,
        model: Option<handeye::kinematics::RobotModel>,
        (degrees, millimetres): (bool, bool),
    ) -> PyResult<Bound<'py, PyAny>> {
        let chain = self.chain();
        let (list, one) = pose_list(poses, "poses")?;
        let n = chain.joints.len();
        let scales = handeye_request::joint_scales(chain, degrees, millimetres);
        let Some(mut seed) = handeye_request::joint_seed(chain, model, seed.as_deref(), &scales) else {
            return Err(bad_array(format!(
                "seed: {} values for a chain of {n} joints, each a finite number",
                seed.map_or(0, |s| s.len())
            )));
        };
        let ik = InverseKinematics::new(chain);
        let mut rows = Vec::with_capacity(list.len());
        for (k, pose) in list.iter().enumerate() {
            let q = ik
                .solve(pose, &seed)
                .map_err(|e| input_error(format!("poses[{k}]: the robot pose is {e}"), None, None))?;
            rows.push(q.iter().zip(&scales).map(|(v, s)| v * s).collect::<Vec<f64>>());
            seed = q;
        }
        let array = Array2::from_shape_fn((rows.len(), n), |(i, j)| rows[i][j]).into_pyarray(py);
        Ok(if one {
            array.call_method1("reshape", (n,))?
        } else {
            array.into_any()
        })
    }
}

/// Joint values from robot poses, as `handeye ik` computes them: `Kinematics(kinematics,
/// robot_model=..., ...).inverse(poses, seed, angles, units)`.
#[pyfunction]
#[pyo3(signature = (poses, kinematics=None, *, robot_model=None, base_link=None, tip_link=None, tool=None, seed=None, angles="rad", units="m"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_kinematics<'py>(
    py: Python<'py>,
    poses: &Bound<'py, PyAny>,
    kinematics: Option<PathBuf>,
    robot_model: Option<String>,
    base_link: Option<String>,
    tip_link: Option<String>,
    tool: Option<&Bound<'py, PyAny>>,
    seed: Option<Vec<f64>>,
    angles: &str,
    units: &str,
) -> PyResult<Bound<'py, PyAny>> {
    PyKinematics::new(kinematics, robot_model, base_link, tip_link, tool)?.inverse(py, poses, seed, angles, units)
}
