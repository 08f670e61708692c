//! A calibration as `solve` wrote it (JSON, or YAML), read back for `compare`, `locate` and
//! `verify`: the setup, X and the second constant, X's covariance, the noise, the working points.
//! Only these keys are read; the rest of the report is skipped. Every value is checked as a station
//! file's are: finite, a rotation that is one, a covariance that is one.

use super::nesting;
use super::station_file::{InputKind, LineIndex, read_input_text};
use crate::error::{InputError, Reason};
use handeye::{MAX_TRANSLATION_M, NoiseModel, Setup, Transform};
use nalgebra::{Matrix3, Matrix4, Matrix6, SymmetricEigen, Vector3};
use serde::Deserialize;
use std::path::Path;

/// What a calibration file holds that other commands use.
#[derive(Debug, Clone, PartialEq)]
pub struct SavedCalibration {
    /// The file as the user named it.
    pub file: String,
    /// The setup it was solved for.
    pub setup: Setup,
    /// The method's name.
    pub method: String,
    /// X.
    pub transform: Transform,
    /// The second constant.
    pub target: Transform,
    /// X's covariance ([`handeye::Uncertainty::covariance`]'s order and units), when the method
    /// gives one.
    pub covariance: Option<Matrix6<f64>>,
    /// The noise levels the fit used, radians and metres (zero when the method gives none).
    pub noise: NoiseModel,
    /// The working points the calibration was predicted at (sensor frame, metres), when named.
    pub points: Vec<Vector3<f64>>,
    /// The board's mean position the calibration was predicted at, when no points were named.
    pub board_point: Option<Vector3<f64>>,
    /// The corners' pixel noise σ, pixels, when it was solved from pictures.
    pub pixel_noise: Option<f64>,
}

#[derive(Deserialize)]
struct Saved {
    setup: String,
    method: String,
    transform: SavedTransform,
    target: SavedTransform,
    uncertainty: Option<SavedUncertainty>,
    noise: Option<SavedNoise>,
    prediction: Option<SavedPrediction>,
    pixel_noise: Option<SavedPixelNoise>,
}

#[derive(Deserialize)]
struct SavedPixelNoise {
    px: f64,
}

#[derive(Deserialize)]
struct SavedTransform {
    name: String,
    matrix: [[f64; 4]; 4],
}

#[derive(Deserialize)]
struct SavedUncertainty {
    covariance: [[f64; 6]; 6],
}

#[derive(Deserialize)]
struct SavedNoise {
    sensor_rot_deg: f64,
    sensor_trans_mm: f64,
    robot_rot_deg: f64,
    robot_trans_mm: f64,
}

#[derive(Deserialize)]
struct SavedPrediction {
    points_from: String,
    points: Vec<SavedPoint>,
}

#[derive(Deserialize)]
struct SavedPoint {
    sensor_point: [f64; 3],
}

/// Reads a calibration file.
pub fn read_calibration(path: &Path) -> Result<SavedCalibration, InputError> {
    let text = read_input_text(path, InputKind::Calibration)?;
    parse_calibration(&path.display().to_string(), &text)
}

/// A key's line: where `"key"` (JSON) or `key:` (YAML) first appears, else the first line.
fn line_of(text: &str, index: &LineIndex, key: &str) -> usize {
    let at = text
        .find(&format!("\"{key}\""))
        .or_else(|| text.find(&format!("{key}:")))
        .unwrap_or(0);
    index.line(at)
}

/// Parses a calibration's text (`file` names it in errors).
pub fn parse_calibration(file: &str, text: &str) -> Result<SavedCalibration, InputError> {
    let index = LineIndex::new(text);
    let fail = |line: usize, why: String| InputError::new(file, Some(line), Reason::NotACalibration { why });
    let trimmed = text.trim_start();
    let saved: Saved = if trimmed.starts_with('{') {
        serde_json::from_str(text).map_err(|e| fail(e.line().max(1), e.to_string()))?
    } else if trimmed.starts_with('[') {
        return Err(fail(
            1,
            "a list: the comparison of every method; save one method's answer".into(),
        ));
    } else {
        nesting::check_yaml_nesting(text).map_err(|e| InputError::new(file, Some(e.line), Reason::TooDeep))?;
        yaml_serde::from_str(text).map_err(|e| {
            let line = e.location().map_or(1, |l| l.line());
            fail(line, e.to_string())
        })?
    };
    let at = |key: &str| line_of(text, &index, key);
    let setup: Setup = saved.setup.parse().map_err(|_| {
        fail(
            at("setup"),
            format!(
                "setup '{}' is neither eye-in-hand nor eye-to-hand",
                crate::bounded(&saved.setup, crate::error::TEXT_CHARS)
            ),
        )
    })?;
    let transform = rigid(&saved.transform, setup.transform_name(), "transform")
        .map_err(|w| fail(at("transform"), w.to_string()))?;
    let target = rigid(&saved.target, setup.target_name(), "target").map_err(|w| fail(at("target"), w.to_string()))?;
    let covariance = saved
        .uncertainty
        .map(|u| covariance(&u.covariance).map_err(|w| fail(at("covariance"), w.to_string())))
        .transpose()?;
    let noise = match saved.noise {
        Some(n) => {
            let levels = [n.sensor_rot_deg, n.sensor_trans_mm, n.robot_rot_deg, n.robot_trans_mm];
            if levels.iter().any(|v| !v.is_finite() || *v < 0.0 || *v > 1e3) {
                return Err(fail(
                    at("noise"),
                    "a noise level is negative, not finite or beyond 1000".into(),
                ));
            }
            NoiseModel {
                sensor_rot: n.sensor_rot_deg.to_radians(),
                sensor_trans: n.sensor_trans_mm * 1e-3,
                robot_rot: n.robot_rot_deg.to_radians(),
                robot_trans: n.robot_trans_mm * 1e-3,
            }
        }
        None => NoiseModel::default(),
    };
    let mut points = Vec::new();
    let mut board_point = None;
    if let Some(p) = saved.prediction {
        let pts: Vec<Vector3<f64>> = p.points.iter().map(|q| Vector3::from(q.sensor_point)).collect();
        if pts
            .iter()
            .any(|q| !q.iter().all(|v| v.is_finite() && v.abs() <= MAX_TRANSLATION_M))
        {
            return Err(fail(
                at("prediction"),
                "a working point is not finite or beyond 1000 km".into(),
            ));
        }
        if p.points_from == "board" {
            board_point = pts.first().copied();
        } else {
            points = pts;
        }
    }
    let pixel_noise = match saved.pixel_noise {
        Some(p) if !(p.px.is_finite() && p.px > 0.0 && p.px <= 100.0) => {
            return Err(fail(
                at("pixel_noise"),
                "the pixel noise is not above 0 and at most 100 pixels".into(),
            ));
        }
        p => p.map(|p| p.px),
    };
    Ok(SavedCalibration {
        file: file.to_string(),
        pixel_noise,
        setup,
        method: saved.method,
        transform,
        target,
        covariance,
        noise,
        points,
        board_point,
    })
}

/// What is wrong with a saved transform or covariance.
#[derive(Debug, thiserror::Error)]
enum Defect {
    #[error("{key} is '{found}', where the setup's is {want}")]
    WrongName {
        key: &'static str,
        found: String,
        want: &'static str,
    },
    #[error("{key}'s matrix has an entry that is not finite")]
    NotFinite { key: &'static str },
    #[error("{key}'s matrix: the bottom row is not 0 0 0 1")]
    BottomRow { key: &'static str },
    #[error("{key}'s translation is beyond 1000 km")]
    TooFar { key: &'static str },
    #[error("{key}'s matrix: {defect}")]
    NotARotation {
        key: &'static str,
        defect: handeye::RotationDefect,
    },
    #[error("the covariance has an entry that is not finite")]
    CovarianceNotFinite,
    #[error("the covariance is not symmetric")]
    NotSymmetric,
    #[error("the covariance's σ are beyond 180° or 1000 km")]
    CovarianceTooLarge,
    #[error("the covariance's eigenvalues do not converge")]
    NoEigenvalues,
    #[error("the covariance is not positive semi-definite")]
    NotPositive,
}

/// The transform a saved matrix holds, if it is one, and named as `setup` names it.
fn rigid(t: &SavedTransform, want: &'static str, key: &'static str) -> Result<Transform, Defect> {
    if t.name != want {
        return Err(Defect::WrongName {
            key,
            found: crate::bounded(&t.name, crate::error::TEXT_CHARS).into_owned(),
            want,
        });
    }
    let m = Matrix4::from_fn(|i, j| t.matrix[i][j]);
    if !m.iter().all(|v| v.is_finite()) {
        return Err(Defect::NotFinite { key });
    }
    if (m.fixed_view::<1, 4>(3, 0) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).amax() > 1e-9 {
        return Err(Defect::BottomRow { key });
    }
    let translation: Vector3<f64> = m.fixed_view::<3, 1>(0, 3).into();
    if translation.amax() > MAX_TRANSLATION_M {
        return Err(Defect::TooFar { key });
    }
    let rotation: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
    Transform::checked(rotation, translation).map_err(|defect| Defect::NotARotation { key, defect })
}

/// A covariance, if it is one: finite, symmetric, positive semi-definite, its σ below 180° and
/// 1000 km.
fn covariance(c: &[[f64; 6]; 6]) -> Result<Matrix6<f64>, Defect> {
    let m = Matrix6::from_fn(|i, j| c[i][j]);
    if !m.iter().all(|v| v.is_finite()) {
        return Err(Defect::CovarianceNotFinite);
    }
    let scale = m.amax().max(f64::MIN_POSITIVE);
    if (m - m.transpose()).amax() > 1e-9 * scale {
        return Err(Defect::NotSymmetric);
    }
    let limits = [std::f64::consts::PI.powi(2); 3]
        .into_iter()
        .chain([MAX_TRANSLATION_M.powi(2); 3]);
    if m.diagonal().iter().zip(limits).any(|(v, l)| *v > l) {
        return Err(Defect::CovarianceTooLarge);
    }
    let eig = SymmetricEigen::try_new(m, f64::EPSILON, handeye::geometry::MAX_SWEEPS).ok_or(Defect::NoEigenvalues)?;
    if eig.eigenvalues.min() < -1e-9 * scale {
        return Err(Defect::NotPositive);
    }
    Ok(m)
}
