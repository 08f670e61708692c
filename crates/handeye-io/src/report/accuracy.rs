//! What an answer means in millimetres: predictions at working points, cross-validation and how two
//! answers differ, in display units.

use super::units::{Numbering, deg, mm};
use handeye::{CrossValidation, ErrorTerm, Frame, PointPrediction, Prediction, Setup, Shift};
use serde::{Serialize, Serializer};

fn term_name<S: Serializer>(value: &ErrorTerm, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(value.name())
}

fn setup_name<S: Serializer>(value: &Setup, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(value.name())
}

fn frame_name<S: Serializer>(value: &Frame, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(value.name())
}

/// Where a prediction's points came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PointsFrom {
    /// Named by the user (`--at`).
    Given,
    /// The board's mean position as the sensor saw it.
    Board,
}

/// What `compare` says of two calibrations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShiftVerdict {
    /// Within the limit of the two answers' combined σ.
    Same,
    /// Beyond it.
    Moved,
}

fn array(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// One principal axis of a point's error ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisReport {
    /// Unit direction in the base frame.
    pub direction: [f64; 3],
    /// 1σ along it, millimetres.
    pub sigma_mm: f64,
}

/// Each term's share of a point's error, as a 1σ per axis (the RMS over the three axes, so that
/// isotropic terms compare with the ellipsoid's axes), millimetres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TermsReport {
    /// X's rotation.
    pub x_rotation_mm: f64,
    /// X's translation.
    pub x_translation_mm: f64,
    /// The robot's reading of its pose.
    pub robot_mm: f64,
    /// The sensor locating the point.
    pub sensor_mm: f64,
}

/// Where one point lands in the base frame, with its 1σ ellipsoid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointReport {
    /// The point in the sensor frame, metres.
    pub sensor_point: [f64; 3],
    /// Where it lands in the robot base frame, metres.
    pub base_point: [f64; 3],
    /// 3×3 covariance in the base frame's axes, mm².
    pub covariance_mm2: [[f64; 3]; 3],
    /// The ellipsoid's principal axes, largest first.
    pub axes: [AxisReport; 3],
    /// The largest 1σ, millimetres.
    pub largest_sigma_mm: f64,
    /// Each term's 1σ.
    pub terms: TermsReport,
    /// The term that dominates: `x-rotation`, `x-translation`, `robot` or `sensor`.
    #[serde(serialize_with = "term_name")]
    pub dominant: ErrorTerm,
    /// What would shrink it, in words.
    pub advice: &'static str,
}

/// What shrinks a point's error when `term` dominates it.
pub fn advice(term: ErrorTerm) -> &'static str {
    match term {
        ErrorTerm::XRotation => {
            "X's rotation dominates: record stations with wider rotations between them (the error grows with the \
             distance from the sensor)"
        }
        ErrorTerm::XTranslation => "X's translation dominates: record more stations",
        ErrorTerm::Robot => {
            "the robot's own repeatability dominates: more stations will not help, a calibration cannot fix it"
        }
        ErrorTerm::Sensor => {
            "the sensor's own noise dominates: the sensor locating the point limits it, not the calibration"
        }
    }
}

impl PointReport {
    /// The report of one prediction.
    pub fn new(p: &PointPrediction) -> Self {
        let c = p.covariance * 1e6;
        let sd = |v: f64| mm((v / 3.0).max(0.0).sqrt());
        Self {
            sensor_point: array(&p.sensor_point),
            base_point: array(&p.base_point),
            covariance_mm2: std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)])),
            axes: p.axes().map(|a| AxisReport {
                direction: array(&a.direction),
                sigma_mm: mm(a.sigma),
            }),
            largest_sigma_mm: mm(p.largest_sigma()),
            terms: TermsReport {
                x_rotation_mm: sd(p.terms[0]),
                x_translation_mm: sd(p.terms[1]),
                robot_mm: sd(p.terms[2]),
                sensor_mm: sd(p.terms[3]),
            },
            dominant: p.dominant(),
            advice: advice(p.dominant()),
        }
    }
}

/// The answer's predictions: `prediction` in the JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PredictionReport {
    /// Eye-in-hand: the 1-based station whose robot pose the points are seen from.
    pub station: Option<usize>,
    /// `given` (the points named with `--at`) or `board` (the board's mean position as the sensor
    /// saw it).
    pub points_from: PointsFrom,
    /// Whether the fit could not tell the robot's translation noise from the sensor's (from poses it
    /// never can): the sensor term then carries both, and eye-to-hand the ellipsoid is larger than
    /// the error.
    pub sensor_includes_robot: bool,
    /// One per point.
    pub points: Vec<PointReport>,
}

impl PredictionReport {
    /// The report of a prediction, its station numbered by `number`.
    pub fn new(p: &Prediction, sensor_includes_robot: bool, number: &Numbering<'_>) -> Self {
        Self {
            station: p.station.map(number),
            points_from: if p.named { PointsFrom::Given } else { PointsFrom::Board },
            sensor_includes_robot,
            points: p.points.iter().map(PointReport::new).collect(),
        }
    }
}

/// One station as the others predict it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PredictedStationReport {
    /// 1-based station.
    pub station: usize,
    /// Angle between the predicted and the measured sensor pose, degrees (`null`: the other
    /// stations did not solve).
    pub rotation_deg: Option<f64>,
    /// Distance between them, millimetres.
    pub translation_mm: Option<f64>,
    /// RMS distance of the board's corners as predicted from where they were found, pixels
    /// (pictures only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reprojection_px: Option<f64>,
    /// Whether the answer left it out as an outlier (not in the RMS).
    pub outlier: bool,
}

/// Where one station puts the constant transform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpreadReport {
    /// 1-based station.
    pub station: usize,
    /// Its `T6ᵢ · X · OBJᵢ` origin less the answer's, millimetres, in the parent frame.
    pub offset_mm: [f64; 3],
}

/// Truth-free accuracy: `cross_validation` in the JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossValidationReport {
    /// `leave-one-out`, or `10-fold` beyond 30 stations.
    pub scheme: String,
    /// Solves made.
    pub folds: usize,
    /// RMS rotation error of the stations predicted (outliers aside), degrees.
    pub rms_rotation_deg: f64,
    /// RMS translation error, millimetres.
    pub rms_translation_mm: f64,
    /// RMS corner error, pixels (pictures only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_reprojection_px: Option<f64>,
    /// How each fold was solved: at pose level, with the options of the answer.
    pub solved: &'static str,
    /// Every station.
    pub stations: Vec<PredictedStationReport>,
    /// The frame the spread is in: `base` (eye-in-hand: where each station puts the board) or
    /// `gripper`.
    #[serde(serialize_with = "frame_name")]
    pub spread_frame: Frame,
    /// RMS length of the spread's offsets, outliers aside, millimetres.
    pub spread_rms_mm: f64,
    /// Where each station puts the constant transform.
    pub spread: Vec<SpreadReport>,
}

impl CrossValidationReport {
    /// The report of a cross-validation, stations numbered by `number`; `px` the pictures' RMS
    /// corner errors per station when there are pictures.
    pub fn new(cv: &CrossValidation, setup: Setup, number: &Numbering<'_>, px: Option<&[Option<f64>]>) -> Self {
        let stations: Vec<PredictedStationReport> = cv
            .stations
            .iter()
            .map(|h| PredictedStationReport {
                station: number(h.station),
                rotation_deg: h.rotation.map(deg),
                translation_mm: h.translation.map(mm),
                reprojection_px: px.and_then(|p| p.get(h.station).copied().flatten()),
                outlier: h.outlier,
            })
            .collect();
        let rms_px = px.map(|_| {
            let v: Vec<f64> = stations
                .iter()
                .filter(|s| !s.outlier)
                .filter_map(|s| s.reprojection_px)
                .collect();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
        });
        let kept: Vec<f64> = cv
            .spread
            .iter()
            .zip(&cv.stations)
            .filter(|(_, h)| !h.outlier)
            .map(|(s, _)| s.norm_squared())
            .collect();
        Self {
            scheme: if cv.folds == cv.stations.len() {
                "leave-one-out".into()
            } else {
                format!("{}-fold", cv.folds)
            },
            folds: cv.folds,
            rms_rotation_deg: deg(cv.rms_rotation),
            rms_translation_mm: mm(cv.rms_translation),
            rms_reprojection_px: rms_px,
            solved: "at pose level, with the options of the answer",
            stations,
            spread_frame: match setup {
                Setup::EyeInHand => Frame::Base,
                Setup::EyeToHand => Frame::Gripper,
            },
            spread_rms_mm: mm((kept.iter().sum::<f64>() / kept.len().max(1) as f64).sqrt()),
            spread: cv
                .spread
                .iter()
                .enumerate()
                .map(|(i, s)| SpreadReport {
                    station: number(i),
                    offset_mm: array(&(s * 1e3)),
                })
                .collect(),
        }
    }
}

/// How one point moved between two calibrations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointShiftReport {
    /// The point in the sensor frame, metres.
    pub sensor_point: [f64; 3],
    /// Its displacement, millimetres, in X's parent frame.
    pub displacement_mm: [f64; 3],
    /// Its length, millimetres.
    pub distance_mm: f64,
    /// The two answers' combined 1σ along it, millimetres.
    pub sigma_mm: Option<f64>,
    /// The distance in σ.
    pub sigmas: Option<f64>,
}

/// `handeye compare A B`: how far X moved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShiftReport {
    /// The two files.
    pub files: [String; 2],
    /// The setup of both.
    #[serde(serialize_with = "setup_name")]
    pub setup: Setup,
    /// The rotation between the two X, degrees.
    pub rotation_deg: f64,
    /// Its combined 1σ about its own axis, degrees.
    pub rotation_sigma_deg: Option<f64>,
    /// The rotation in σ.
    pub rotation_sigmas: Option<f64>,
    /// The translation between the two X, millimetres.
    pub translation_mm: [f64; 3],
    /// Each working point's displacement.
    pub points: Vec<PointShiftReport>,
    /// The largest displacement of a point in σ: what the verdict reads.
    pub worst_sigmas: f64,
    /// The limit, σ.
    pub max_sigma: f64,
    /// `same` or `moved`.
    pub verdict: ShiftVerdict,
    /// In words.
    pub summary: String,
}

impl ShiftReport {
    /// The report of a shift, judged against `max_sigma` (both answers must have covariances:
    /// `worst` is the shift's [`Shift::worst_sigmas`]).
    pub fn new(files: [String; 2], setup: Setup, shift: &Shift, worst: f64, max_sigma: f64) -> Self {
        let points: Vec<PointShiftReport> = shift
            .points
            .iter()
            .map(|p| PointShiftReport {
                sensor_point: array(&p.sensor_point),
                displacement_mm: array(&(p.displacement * 1e3)),
                distance_mm: mm(p.displacement.norm()),
                sigma_mm: p.sigma.map(mm),
                sigmas: p.sigmas(),
            })
            .collect();
        let moved = worst > max_sigma;
        let far = points
            .iter()
            .max_by(|a, b| a.sigmas.unwrap_or(0.0).total_cmp(&b.sigmas.unwrap_or(0.0)))
            .map_or(0.0, |p| p.distance_mm);
        let summary = if moved {
            format!("moved {far:.2} mm ({worst:.1}σ) at the working point, beyond {max_sigma}σ")
        } else {
            format!("the same within noise ({worst:.1}σ at the working point, {far:.2} mm)")
        };
        Self {
            files,
            setup,
            rotation_deg: deg(shift.rotation.norm()),
            rotation_sigma_deg: shift.rotation_sigma.map(deg),
            rotation_sigmas: shift.rotation_sigmas(),
            translation_mm: array(&(shift.translation * 1e3)),
            points,
            worst_sigmas: worst,
            max_sigma,
            verdict: if moved { ShiftVerdict::Moved } else { ShiftVerdict::Same },
            summary,
        }
    }
}

/// Why a report has no cross-validation though one was asked for: too many stations for it to run
/// unasked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CrossValidationSkipped {
    /// Stations.
    pub stations: usize,
    /// The most it runs for unless asked.
    pub most: usize,
}
