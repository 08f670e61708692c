//! How far each station is from an answer.

use crate::station::{Setup, Station};
use crate::transform::Transform;

/// How well one station agrees with the estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationResidual {
    /// 0-based station index.
    pub station: usize,
    /// Angle between this station's `T6ᵢ X OBJᵢ` and the estimated constant transform, radians.
    pub rotation: f64,
    /// Distance between them, metres.
    pub translation: f64,
}

/// Residuals of all stations.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// One per station, in the order given.
    pub stations: Vec<StationResidual>,
    /// RMS of the rotation residuals, radians.
    pub rms_rotation: f64,
    /// RMS of the translation residuals, metres.
    pub rms_translation: f64,
}

impl Residuals {
    /// The two RMS figures.
    pub fn rms(&self) -> RmsResiduals {
        RmsResiduals {
            rotation: self.rms_rotation,
            translation: self.rms_translation,
        }
    }
}

/// RMS residuals over the stations: how well they agree with one constant transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmsResiduals {
    /// Rotation, radians.
    pub rotation: f64,
    /// Translation, metres.
    pub translation: f64,
}

pub(crate) fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// The constant transform implied by X at each station: `T6ᵢ · X · OBJᵢ`.
pub(crate) fn implied_targets(stations: &[Station], setup: Setup, x: &Transform) -> Vec<Transform> {
    stations
        .iter()
        .map(|s| setup.robot_pose(s) * *x * s.sensor_T_target)
        .collect()
}

/// Per-station residuals of X against the constant transform `target`: how far each station's
/// `T6ᵢ · X · OBJᵢ` is from it.
pub fn residuals(stations: &[Station], setup: Setup, x: &Transform, target: &Transform) -> Residuals {
    let per: Vec<StationResidual> = implied_targets(stations, setup, x)
        .iter()
        .enumerate()
        .map(|(i, c)| StationResidual {
            station: i,
            rotation: c.rotation_distance(target),
            translation: c.translation_distance(target),
        })
        .collect();
    Residuals {
        rms_rotation: rms(per.iter().map(|r| r.rotation)),
        rms_translation: rms(per.iter().map(|r| r.translation)),
        stations: per,
    }
}
