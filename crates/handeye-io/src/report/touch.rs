//! A board located in the base frame with a calibration (`locate`), and the touch test (`verify`),
//! in display units.

use super::accuracy::PointReport;
use super::model::TransformReport;
use serde::Serialize;

/// One corner of a located board.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerReport {
    /// The corner's id (the board's numbering, row by row from 0).
    pub id: usize,
    /// In the board's frame, metres.
    pub target_point: [f64; 3],
    /// Where it is in the base frame, with its 1σ.
    pub prediction: PointReport,
}

/// `handeye locate`: the board's pose and its corners in the base frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocateReport {
    /// The picture.
    pub image: String,
    /// The board's pose in the robot base frame.
    pub base_t_target: TransformReport,
    /// The board's pose in the camera frame, by PnP.
    pub sensor_t_target: TransformReport,
    /// RMS reprojection error of PnP, pixels.
    pub reprojection_rms_px: f64,
    /// Every corner found (or those asked for).
    pub corners: Vec<CornerReport>,
}

/// One touch of the touch test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TouchReport {
    /// 1-based line of the touches file.
    pub line: usize,
    /// The picture the corner was located from.
    pub image: String,
    /// The corner's id.
    pub corner: usize,
    /// Where the robot touched, metres, base frame.
    pub touched: [f64; 3],
    /// Where the calibration put the corner, metres, base frame.
    pub predicted: [f64; 3],
    /// touched − predicted, millimetres.
    pub residual_mm: [f64; 3],
    /// Its length, millimetres.
    pub distance_mm: f64,
    /// The predicted 1σ along the residual (calibration, sensor and the touching robot's own
    /// noise), millimetres.
    pub sigma_mm: f64,
    /// The residual in σ (Mahalanobis distance over the ellipsoid).
    pub sigmas: f64,
    /// Whether it is within `max_sigma`.
    pub within: bool,
}

/// `handeye verify`: the touch test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerifyReport {
    /// Every touch.
    pub touches: Vec<TouchReport>,
    /// RMS distance, millimetres.
    pub rms_mm: f64,
    /// Largest distance, millimetres.
    pub max_mm: f64,
    /// The share within 1σ and 2σ (a 3-D Gaussian's: 19.9 % and 73.9 %).
    pub within_1sigma: f64,
    /// Likewise, within 2σ.
    pub within_2sigma: f64,
    /// The limit, σ.
    pub max_sigma: f64,
    /// `consistent` (every touch within the limit) or `inconsistent`.
    pub verdict: TouchVerdict,
}

/// What the touch test says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TouchVerdict {
    /// Every touch within the limit of its prediction.
    Consistent,
    /// Some beyond it.
    Inconsistent,
}
