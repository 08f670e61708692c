//! The report model: what a calibration, a comparison of methods, a diagnosis or a simulation's truth
//! says, in display units, with every warning and finding phrased.

use super::phrases;
use super::units::{Numbering, as_given, by_row, deg, mm};
use handeye::{
    Calibration, Diagnosis, FitStatus, Frame, Method, MethodResult, MotionCheck, RobotNoise, Setup, Simulation,
    SimulationConfig, StationResidual, Transform, Verdict, WarningKind,
};
use serde::{Serialize, Serializer};

/// At most this many motions are listed one by one in a report; beyond it, the worst ones.
pub const MOTIONS_LISTED: usize = 1000;

/// The core's enums as reports spell them.
pub(super) trait Named {
    fn name(&self) -> &'static str;
}

macro_rules! named {
    ($($t:ty),*) => {$(
        impl Named for $t {
            fn name(&self) -> &'static str {
                <$t>::name(*self)
            }
        }
    )*};
}
named!(
    Setup,
    Method,
    WarningKind,
    handeye::FindingKind,
    handeye::Severity,
    Verdict,
    FitStatus,
    Frame
);

pub(super) fn by_name<T: Named, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(value.name())
}

/// A transform as the contract shapes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransformReport {
    /// `a_T_b`: `gripper_T_sensor`, `base_T_sensor`, `base_T_target` or `gripper_T_target`.
    pub name: &'static str,
    /// 4×4, row-major, metres.
    pub matrix: [[f64; 4]; 4],
    /// [x, y, z], metres.
    pub translation: [f64; 3],
    /// The rotation as a unit quaternion with w ≥ 0.
    pub quaternion: QuaternionReport,
}

/// A unit quaternion, w ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QuaternionReport {
    /// Scalar part.
    pub w: f64,
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl TransformReport {
    /// The report of transform `t` named `name`.
    pub fn new(name: &'static str, t: &Transform) -> Self {
        let m = t.to_matrix();
        let [w, x, y, z] = t.quaternion_wxyz();
        Self {
            name,
            matrix: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            translation: [t.translation.x, t.translation.y, t.translation.z],
            quaternion: QuaternionReport { w, x, y, z },
        }
    }

    /// The transform again (the matrix holds its entries exactly).
    pub fn transform(&self) -> Transform {
        Transform::from_matrix(&nalgebra::Matrix4::from_fn(|i, j| self.matrix[i][j]))
    }
}

/// X's covariance, in display units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertaintyReport {
    /// 1σ along the parent frame's x, y, z, millimetres.
    pub translation_mm_1sigma: [f64; 3],
    /// 1σ about the parent frame's x, y, z, degrees.
    pub rotation_deg_1sigma: [f64; 3],
    /// 6×6, order [`UncertaintyReport::covariance_order`], rad and m.
    pub covariance: [[f64; 6]; 6],
    /// The order of the covariance's rows and columns.
    pub covariance_order: [&'static str; 6],
    /// The covariance's units and conventions, in words.
    pub covariance_units: &'static str,
}

/// The noise the `ml` fit used, σ per axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseReport {
    /// Sensor rotation, degrees.
    pub sensor_rot_deg: f64,
    /// Sensor translation, millimetres.
    pub sensor_trans_mm: f64,
    /// Robot rotation, degrees.
    pub robot_rot_deg: f64,
    /// Robot translation, millimetres.
    pub robot_trans_mm: f64,
    /// Whether the sensor noise was estimated from the residuals.
    pub estimated: bool,
    /// The sensor rotation noise the inliers' residuals show, degrees (equal to `sensor_rot_deg`
    /// when estimated).
    pub shown_rot_deg: f64,
    /// The sensor translation noise the inliers' residuals show, millimetres.
    pub shown_trans_mm: f64,
    /// Whether the robot noise was estimated from the residuals with X (else given).
    pub robot_estimated: bool,
    /// Whether the data tell the robot's rotation noise from the sensor's (when not, it is
    /// reported as 0 and the sensor's level carries it). True when given.
    pub robot_rot_separable: bool,
    /// The same for the translation noise: from poses alone, never (the flange's position error
    /// reaches the sensor's translation like the sensor's own); from pictures, yes.
    pub robot_trans_separable: bool,
    /// The robot noise's share of X's rotation variance, 0 to 1.
    pub robot_share_rot: f64,
    /// The robot noise's share of X's translation variance, 0 to 1.
    pub robot_share_trans: f64,
    /// Which source limits X: `robot`, `sensor`, or `both` (the robot the rotation and the sensor
    /// the translation, or the other way round).
    pub limited_by: LimitedBy,
}

impl NoiseReport {
    /// Which source limits X, in words: how far each source scatters and the robot's share of X's
    /// variance.
    pub fn in_words(&self, pixel_noise: Option<&PixelNoiseReport>) -> String {
        let n = self;
        let how = if n.robot_estimated { "estimated" } else { "as given" };
        let rot = if n.robot_rot_separable {
            format!("{:.4}°", n.robot_rot_deg)
        } else {
            "(rotation not told from the sensor's)".to_string()
        };
        let trans = if n.robot_trans_separable {
            format!("{:.3} mm", n.robot_trans_mm)
        } else {
            "(translation not told from the sensor's)".to_string()
        };
        let sensor = match pixel_noise {
            Some(p) => format!("the camera's corners by {:.3} px", p.px),
            None => format!(
                "the sensor's poses by {:.4}° / {:.3} mm",
                n.sensor_rot_deg, n.sensor_trans_mm
            ),
        };
        let limits = match n.limited_by {
            LimitedBy::Robot => "the robot limits X",
            LimitedBy::Sensor => "the sensor limits X",
            LimitedBy::Both => "both limit X",
        };
        format!(
            "Whose noise ({how}): the robot's poses scatter by {rot} / {trans}, {sensor}: {limits} ({:.0} % of its \
             rotation variance and {:.0} % of its translation variance are the robot's)",
            100.0 * n.robot_share_rot,
            100.0 * n.robot_share_trans
        )
    }
}

/// Which noise source limits X (a share of its variance above one half).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitedBy {
    /// The robot's poses, in rotation and translation.
    Robot,
    /// The sensor's observations (or the pictures' corners), in both.
    Sensor,
    /// One in rotation, the other in translation.
    Both,
}

impl LimitedBy {
    /// From the robot's shares of X's rotation and translation variance.
    pub fn from_shares(rotation: f64, translation: f64) -> Self {
        match (rotation > 0.5, translation > 0.5) {
            (true, true) => LimitedBy::Robot,
            (false, false) => LimitedBy::Sensor,
            _ => LimitedBy::Both,
        }
    }
}

/// One station's residual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StationReport {
    /// 1-based station (data row) number.
    pub station: usize,
    /// Degrees.
    pub rotation_deg: f64,
    /// Millimetres.
    pub translation_mm: f64,
}

impl StationReport {
    fn new(r: &StationResidual, number: &Numbering<'_>) -> Self {
        Self {
            station: number(r.station),
            rotation_deg: deg(r.rotation),
            translation_mm: mm(r.translation),
        }
    }
}

/// Theorem 4's measure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UniquenessReport {
    /// The largest angle between two motion rotation axes, as lines, degrees.
    pub largest_axis_angle_deg: f64,
    /// det(C′ᵀC′) of eq. 4.13 for that pair: 0 not unique, 12 perpendicular.
    pub det_ctc: f64,
    /// The two motions, as 1-based (from, to) stations.
    pub best_pair: [[usize; 2]; 2],
}

/// A warning, phrased.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarningReport {
    /// What it is about.
    #[serde(serialize_with = "by_name")]
    pub kind: WarningKind,
    /// For a person.
    pub message: String,
    /// The option settings that fix it, if any.
    pub fix: Vec<super::fixes::FixReport>,
}

/// One motion's solvability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MotionReport {
    /// 1-based (from, to) stations.
    pub stations: [usize; 2],
    /// θ_A, degrees.
    pub robot_angle_deg: f64,
    /// θ_B, degrees.
    pub sensor_angle_deg: f64,
    /// θ_A − θ_B, degrees (Lemma 4).
    pub angle_mismatch_deg: f64,
    /// k_A · P_A − k_B · P_B, millimetres.
    pub axial_mismatch_mm: f64,
}

/// The checks of every motion that need no X.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolvabilityReport {
    /// Degrees.
    pub rms_angle_mismatch_deg: f64,
    /// Degrees.
    pub max_angle_mismatch_deg: f64,
    /// Millimetres.
    pub rms_axial_mismatch_mm: f64,
    /// Millimetres.
    pub max_axial_mismatch_mm: f64,
    /// False when only the worst [`MOTIONS_LISTED`] are listed.
    pub all_motions_listed: bool,
    /// The motions listed.
    pub motions: Vec<MotionReport>,
}

/// How the `ml` method's final fit ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitReport {
    /// `converged`, `iteration-limit`, `step-limit` or (a pixel-level fit whose start was not
    /// defined) `failed`.
    #[serde(serialize_with = "by_name")]
    pub status: FitStatus,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// The share of the stations the answer rests on (not left out as outliers).
    pub inlier_fraction: f64,
}

/// What was checked and noticed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagnosticsReport {
    /// Theorem 4.
    pub uniqueness: UniquenessReport,
    /// Motions left out for rotating too little.
    pub motions_left_out_small_rotation: usize,
    /// What the method did of its own, phrased.
    pub method_notes: Vec<String>,
    /// Whether every pair of stations was formed into a motion.
    pub all_pairs: bool,
    /// What the user should know.
    pub warnings: Vec<WarningReport>,
    /// Lemma 4 and the axial translation per motion.
    pub solvability: SolvabilityReport,
    /// `ml` only: how its fit ended.
    pub fit: Option<FitReport>,
}

/// The stations' agreement with the answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResidualsReport {
    /// Degrees.
    pub rms_rotation_deg: f64,
    /// Millimetres.
    pub rms_translation_mm: f64,
    /// Every station, in the order given.
    pub stations: Vec<StationReport>,
}

/// The report of one calibration: `handeye solve --format json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The setup solved for.
    #[serde(serialize_with = "by_name")]
    pub setup: Setup,
    /// The method.
    #[serde(serialize_with = "by_name")]
    pub method: Method,
    /// Stations given.
    pub stations: usize,
    /// Motions that went into the answer.
    pub motions_used: usize,
    /// X.
    pub transform: TransformReport,
    /// The other constant.
    pub target: TransformReport,
    /// `ml` only.
    pub uncertainty: Option<UncertaintyReport>,
    /// `ml` only.
    pub noise: Option<NoiseReport>,
    /// Stations left out as outliers (`ml`), with their residuals.
    pub outliers: Vec<StationReport>,
    /// Checks and warnings.
    pub diagnostics: DiagnosticsReport,
    /// Per-station residuals.
    pub residuals: ResidualsReport,
    /// The camera, when the sensor poses came from pictures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraReport>,
    /// Every station's picture, when the sensor poses came from pictures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub images: Option<Vec<ImageReport>>,
    /// RMS reprojection error of every corner of the stations kept, pixels (pictures only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reprojection_rms_px: Option<f64>,
    /// The pixel noise of the pixel-level fit (pictures only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pixel_noise: Option<PixelNoiseReport>,
    /// How the corners were placed on the pictures (pictures only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner_refiner: Option<CornerRefinerReport>,
    /// Where working points land in the base frame, with their 1σ ellipsoids (`ml`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prediction: Option<super::accuracy::PredictionReport>,
    /// Each station predicted by the answer of the others.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_validation: Option<super::accuracy::CrossValidationReport>,
    /// Every station's `base_T_gripper`, with its number (for the 3-D view; not in the JSON).
    #[serde(skip)]
    pub robot_poses: Vec<(usize, Transform)>,
    /// Why there is no cross-validation though one was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_validation_skipped: Option<super::accuracy::CrossValidationSkipped>,
    /// The rotation axis k_A of every motion used (for plotting; not in the JSON).
    #[serde(skip)]
    pub motion_axes: Vec<[f64; 3]>,
    /// What the motions determine of X: general, parallel rotation axes (with k), translation only.
    pub motion_class: super::freedom::MotionClassReport,
    /// What was held where the motions leave X free, and known values given but not needed.
    pub constraints: Vec<super::freedom::ConstraintReport>,
}

/// 1σ of estimated intrinsics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CameraSigmaReport {
    /// Pixels.
    pub fx: f64,
    /// Pixels.
    pub fy: f64,
    /// Pixels.
    pub cx: f64,
    /// Pixels.
    pub cy: f64,
    /// k1 k2 p1 p2 k3.
    pub distortion: [f64; 5],
}

/// Where the camera came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum CameraSource {
    /// A camera file.
    File,
    /// Estimated from the pictures.
    Estimated,
    /// The camera a simulation rendered its pictures with (a truth file).
    Simulated,
}

/// A camera's distortion model, by the name OpenCV's and ROS's camera files give it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[non_exhaustive]
pub enum CameraModel {
    /// Pinhole with k1 k2 p1 p2 k3: `plumb_bob`.
    #[serde(rename = "plumb_bob")]
    PlumbBob,
}

impl CameraModel {
    /// Every model the toolkit reads and writes.
    pub const ALL: [CameraModel; 1] = [CameraModel::PlumbBob];

    /// Its name in camera files (`distortion_model`).
    pub fn name(self) -> &'static str {
        match self {
            CameraModel::PlumbBob => "plumb_bob",
        }
    }

    /// The model a camera file names.
    pub fn from_name(name: &str) -> Option<CameraModel> {
        CameraModel::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The camera of a run from pictures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraReport {
    /// Its distortion model.
    pub model: CameraModel,
    /// Pixels.
    pub width: u32,
    /// Pixels.
    pub height: u32,
    /// Pixels.
    pub fx: f64,
    /// Pixels.
    pub fy: f64,
    /// Pixels.
    pub cx: f64,
    /// Pixels.
    pub cy: f64,
    /// k1 k2 p1 p2 k3.
    pub distortion: [f64; 5],
    /// `file` or `estimated`.
    pub source: CameraSource,
    /// 1σ, when estimated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<CameraSigmaReport>,
}

/// One station's picture.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImageReport {
    /// 1-based station (data row) number.
    pub station: usize,
    /// The picture as the station file names it.
    pub file: String,
    /// Whether a usable board was found (a whole chessboard; six ChArUco corners or more).
    pub detected: bool,
    /// Corners found.
    pub corners: usize,
    /// Its corners' RMS reprojection error at the answer, pixels (null when not detected).
    pub reprojection_rms_px: Option<f64>,
    /// The board pose in the camera from this picture alone (PnP), null when not detected.
    #[serde(rename = "sensor_T_target")]
    pub sensor_t_target: Option<TransformReport>,
    /// Why the picture was skipped, when it was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
    /// Whether the fit left it out as an outlier.
    pub outlier: bool,
}

/// One picture's corners, as `handeye detect --corners` writes them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornersReport {
    /// 1-based station (data row) number.
    pub station: usize,
    /// The picture as the station file names it.
    pub image: String,
    /// Corner ids: k is the board's column k % COLS, row k / COLS.
    pub ids: Vec<usize>,
    /// Their pixels, [x, y], the centre of the top-left pixel at (0, 0).
    pub pixels: Vec<[f64; 2]>,
}

/// How the corners of a run from pictures were placed: `{"refiner": "saddle-point"}` or
/// `{"refiner": "subpix", "half_window": N}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "refiner", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum CornerRefinerReport {
    /// The detector's saddle-point refiner (the default).
    SaddlePoint,
    /// OpenCV's `cornerSubPix` with `winSize` (`half_window`, `half_window`) (`--subpix-window`).
    Subpix {
        /// OpenCV's `winSize`: the window is `2·half_window + 1` pixels a side.
        half_window: u32,
    },
}

/// The pixel noise of a fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PixelNoiseReport {
    /// σ per pixel coordinate, pixels.
    pub px: f64,
    /// Whether it was estimated from the residuals (else given).
    pub estimated: bool,
    /// How much whole pictures move beyond their pixel noise, σ per axis, degrees (about the board's
    /// centre): the robot, the picture's timing, a lens model slightly off. Estimated from the
    /// residuals when no robot noise is given, 0 when it is; it widens the uncertainty.
    pub picture_rot_deg: f64,
    /// The same, millimetres.
    pub picture_trans_mm: f64,
    /// The robot's pose noise the pictures show, σ per axis, degrees (whether or not the fit was
    /// weighed by it).
    pub robot_shown_rot_deg: f64,
    /// The same, millimetres.
    pub robot_shown_trans_mm: f64,
    /// When the robot noise was estimated and not zero, the left-out test that decides whether the
    /// fit is weighed by it: each picture's RMS reprojection error predicted from the others.
    pub held_out: Option<HeldOutReport>,
}

/// The left-out test of an estimated robot noise (pixels).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HeldOutReport {
    /// With the robot poses taken as exact.
    pub exact_px: f64,
    /// Weighed by the robot noise the pictures show.
    pub weighed_px: f64,
    /// Whether the fit was weighed by it.
    pub weighed: bool,
}

impl PixelNoiseReport {
    /// The pixel noise `px`, and how whole pictures move: `picture` (rotation radians, translation
    /// metres, σ per axis); what the pictures show of the robot's noise, `robot_shown` (the same
    /// units); and the left-out test, if it ran.
    pub fn new(
        px: f64,
        estimated: bool,
        picture: (f64, f64),
        robot_shown: (f64, f64),
        held_out: Option<HeldOutReport>,
    ) -> Self {
        Self {
            px,
            estimated,
            picture_rot_deg: deg(picture.0),
            picture_trans_mm: mm(picture.1),
            robot_shown_rot_deg: deg(robot_shown.0),
            robot_shown_trans_mm: mm(robot_shown.1),
            held_out,
        }
    }
}

fn severity(c: &MotionCheck) -> f64 {
    // A degree of angle mismatch weighs like 10 mm along the axis: both are gross on real data.
    c.solvability.angle_mismatch.abs().to_degrees() + c.solvability.axial_mismatch.abs() * 100.0
}

fn rms_max(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = values.clone().count().max(1) as f64;
    let rms = (values.clone().map(|v| v * v).sum::<f64>() / n).sqrt();
    (rms, values.map(f64::abs).fold(0.0, f64::max))
}

fn solvability(cal: &Calibration, number: &Numbering<'_>) -> SolvabilityReport {
    let mut listed: Vec<&MotionCheck> = cal.motion_checks.iter().collect();
    if listed.len() > MOTIONS_LISTED {
        listed.sort_by(|a, b| severity(b).total_cmp(&severity(a)));
        listed.truncate(MOTIONS_LISTED);
    }
    let (rms_angle, max_angle) = rms_max(cal.motion_checks.iter().map(|c| deg(c.solvability.angle_mismatch)));
    let (rms_axial, max_axial) = rms_max(cal.motion_checks.iter().map(|c| mm(c.solvability.axial_mismatch)));
    SolvabilityReport {
        rms_angle_mismatch_deg: rms_angle,
        max_angle_mismatch_deg: max_angle,
        rms_axial_mismatch_mm: rms_axial,
        max_axial_mismatch_mm: max_axial,
        all_motions_listed: listed.len() == cal.motion_checks.len(),
        motions: listed
            .iter()
            .map(|c| MotionReport {
                stations: [number(c.from), number(c.to)],
                robot_angle_deg: deg(c.angle_a),
                sensor_angle_deg: deg(c.angle_b),
                angle_mismatch_deg: deg(c.solvability.angle_mismatch),
                axial_mismatch_mm: mm(c.solvability.axial_mismatch),
            })
            .collect(),
    }
}

impl Report {
    /// The report of a calibration, stations numbered as data rows.
    pub fn new(cal: &Calibration) -> Self {
        Self::numbered(cal, &by_row)
    }

    /// The report of a calibration of a subset of a file's stations: `number` gives station i's
    /// number in the file.
    pub fn numbered(cal: &Calibration, number: &Numbering<'_>) -> Self {
        let r = cal.refinement.as_ref();
        let uncertainty = r.and_then(|r| r.uncertainty).map(|u| UncertaintyReport {
            translation_mm_1sigma: std::array::from_fn(|i| mm(u.translation_1sigma[i])),
            rotation_deg_1sigma: std::array::from_fn(|i| deg(u.rotation_1sigma[i])),
            covariance: std::array::from_fn(|i| std::array::from_fn(|j| u.covariance[(i, j)])),
            covariance_order: ["rot_x", "rot_y", "rot_z", "t_x", "t_y", "t_z"],
            covariance_units: "rad and m (rad², rad·m, m²); small rotation δ with R_true = exp([δ]×) R_est and \
                               translation offset, both in the parent frame's axes",
        });
        let noise = r.map(|r| NoiseReport {
            sensor_rot_deg: deg(r.noise.sensor_rot),
            sensor_trans_mm: mm(r.noise.sensor_trans),
            robot_rot_deg: deg(r.noise.robot_rot),
            robot_trans_mm: mm(r.noise.robot_trans),
            estimated: r.noise_estimated,
            shown_rot_deg: deg(r.noise_shown.sensor_rot),
            shown_trans_mm: mm(r.noise_shown.sensor_trans),
            robot_estimated: matches!(r.robot_noise, RobotNoise::Estimated { .. }),
            robot_rot_separable: !matches!(
                r.robot_noise,
                RobotNoise::Estimated {
                    rotation_separable: false,
                    ..
                }
            ),
            robot_trans_separable: !matches!(
                r.robot_noise,
                RobotNoise::Estimated {
                    translation_separable: false,
                    ..
                }
            ),
            robot_share_rot: r.robot_share.rotation,
            robot_share_trans: r.robot_share.translation,
            limited_by: LimitedBy::from_shares(r.robot_share.rotation, r.robot_share.translation),
        });
        let outliers = r.map_or(vec![], |r| {
            r.outliers
                .iter()
                .filter_map(|&i| cal.residuals.stations.get(i))
                .map(|r| StationReport::new(r, number))
                .collect()
        });
        let (motion_class, constraints) = super::freedom::freedom_report(&cal.freedom);
        let (i, j) = cal.uniqueness.best_pair;
        let rows = |k: usize| {
            cal.motion_checks
                .get(k)
                .map_or([0, 0], |c| [number(c.from), number(c.to)])
        };
        Self {
            setup: cal.setup,
            method: cal.method,
            stations: cal.stations,
            motions_used: cal.motions_used,
            transform: TransformReport::new(cal.setup.transform_name(), &cal.transform),
            target: TransformReport::new(cal.setup.target_name(), &cal.target),
            uncertainty,
            noise,
            outliers,
            diagnostics: DiagnosticsReport {
                uniqueness: UniquenessReport {
                    largest_axis_angle_deg: deg(cal.uniqueness.largest_axis_angle),
                    det_ctc: cal.uniqueness.det_ctc,
                    best_pair: [rows(i), rows(j)],
                },
                motions_left_out_small_rotation: cal.motions_left_out,
                method_notes: cal.method_notes.iter().map(phrases::note).collect(),
                all_pairs: cal.all_pairs,
                warnings: cal
                    .warnings
                    .iter()
                    .map(|w| WarningReport {
                        kind: w.kind(),
                        message: phrases::warning(w, number),
                        fix: super::fixes::for_warning(w),
                    })
                    .collect(),
                solvability: solvability(cal, number),
                fit: r.map(|r| FitReport {
                    status: r.status,
                    iterations: r.iterations,
                    inlier_fraction: 1.0 - r.outliers.len() as f64 / cal.stations.max(1) as f64,
                }),
            },
            residuals: ResidualsReport {
                rms_rotation_deg: deg(cal.residuals.rms_rotation),
                rms_translation_mm: mm(cal.residuals.rms_translation),
                stations: cal
                    .residuals
                    .stations
                    .iter()
                    .map(|r| StationReport::new(r, number))
                    .collect(),
            },
            camera: None,
            images: None,
            reprojection_rms_px: None,
            pixel_noise: None,
            corner_refiner: None,
            prediction: None,
            cross_validation: None,
            cross_validation_skipped: None,
            robot_poses: vec![],
            motion_axes: cal.motion_checks.iter().map(|c| c.axis_a.into()).collect(),
            motion_class,
            constraints,
        }
    }

    /// Whether a 1-based station was left out as an outlier.
    pub fn is_outlier(&self, station: usize) -> bool {
        self.outliers.iter().any(|o| o.station == station)
    }
}

/// One method's outcome in a comparison: its report, or why it failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Outcome {
    /// It solved.
    Solved(Box<Report>),
    /// It could not.
    Failed {
        /// The method.
        #[serde(serialize_with = "by_name")]
        method: Method,
        /// Why.
        error: String,
    },
}

/// How far a method's X is from the first method's that solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distance {
    /// Rotation angle between the two, degrees.
    pub rotation_deg: f64,
    /// Translation between the two, millimetres.
    pub translation_mm: f64,
}

/// `--method all`: every method's outcome in [`Method::ALL`] order; the JSON is the array of outcomes.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Comparison {
    /// One per method.
    pub outcomes: Vec<Outcome>,
    /// For each outcome, its distance from the first method that solved (`None` for failures).
    #[serde(skip)]
    pub from_first: Vec<Option<Distance>>,
}

impl Comparison {
    /// The comparison of the rows `calibrate_all` returns.
    pub fn new(rows: &[MethodResult]) -> Self {
        Self::of_reports(
            rows.iter()
                .map(|(method, r)| (*method, r.as_ref().map(Report::new)))
                .collect(),
        )
    }

    /// The comparison of one report (or failure, phrased by its `Display`) per method.
    pub fn of_reports<E: std::fmt::Display>(rows: Vec<(Method, Result<Report, E>)>) -> Self {
        let first = rows
            .iter()
            .find_map(|(_, r)| r.as_ref().ok())
            .map(|r| r.transform.transform());
        let from_first = rows
            .iter()
            .map(|(_, r)| {
                let (f, c) = (first?, r.as_ref().ok()?.transform.transform());
                Some(Distance {
                    rotation_deg: deg(f.rotation_distance(&c)),
                    translation_mm: mm(f.translation_distance(&c)),
                })
            })
            .collect();
        Self {
            outcomes: rows
                .into_iter()
                .map(|(method, r)| match r {
                    Ok(report) => Outcome::Solved(Box::new(report)),
                    Err(error) => Outcome::Failed {
                        method,
                        error: error.to_string(),
                    },
                })
                .collect(),
            from_first,
        }
    }

    /// The first method that solved.
    pub fn first(&self) -> Option<&Report> {
        self.outcomes.iter().find_map(|o| match o {
            Outcome::Solved(r) => Some(r.as_ref()),
            Outcome::Failed { .. } => None,
        })
    }
}

/// One finding of `check`, phrased.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FindingReport {
    /// What it is about.
    #[serde(serialize_with = "by_name")]
    pub kind: handeye::FindingKind,
    /// 1-based stations concerned (empty: all).
    pub stations: Vec<usize>,
    /// For a person.
    pub message: String,
    /// `warning` or `fail`.
    #[serde(serialize_with = "by_name")]
    pub severity: handeye::Severity,
    /// The option settings that fix it, if any.
    pub fix: Vec<super::fixes::FixReport>,
}

/// The next station worth recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NextMotion {
    /// The rotation axis the motions cover least (unit).
    pub axis: [f64; 3],
    /// The frame it is in.
    #[serde(serialize_with = "by_name")]
    pub frame: Frame,
    /// For a person.
    pub message: String,
}

/// `handeye check`'s report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// `ok`, `warning` or `fail`.
    #[serde(serialize_with = "by_name")]
    pub verdict: Verdict,
    /// Everything found.
    pub findings: Vec<FindingReport>,
    /// When the verdict is not ok.
    pub next_motion: Option<NextMotion>,
}

impl CheckReport {
    /// The report of a diagnosis for a setup, stations numbered as data rows.
    pub fn new(d: &Diagnosis, setup: Setup) -> Self {
        Self::numbered(d, setup, &by_row)
    }

    /// The report of a diagnosis of a subset of a file's stations: `number` gives station i's number
    /// in the file.
    pub fn numbered(d: &Diagnosis, setup: Setup, number: &Numbering<'_>) -> Self {
        let verdict = d.verdict();
        let frame = setup.motion_frame();
        Self {
            verdict,
            findings: d
                .findings
                .iter()
                .map(|f| FindingReport {
                    kind: f.kind(),
                    stations: f.stations().iter().map(|&i| number(i)).collect(),
                    message: phrases::finding(f, number),
                    severity: f.severity(),
                    fix: super::fixes::for_finding(f),
                })
                .collect(),
            next_motion: d.next_axis.filter(|_| verdict != Verdict::Ok).map(|k| NextMotion {
                axis: [k.x, k.y, k.z],
                frame,
                message: phrases::next_motion(&k, frame),
            }),
        }
    }
}

/// The truth of a simulated run, as `handeye simulate --truth` writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthReport {
    /// The setup.
    #[serde(serialize_with = "by_name")]
    pub setup: Setup,
    /// Stations simulated.
    pub stations: usize,
    /// The random seed.
    pub seed: u64,
    /// σ per axis, degrees.
    pub sensor_rot_noise_deg: f64,
    /// σ per axis, millimetres.
    pub sensor_trans_noise_mm: f64,
    /// σ per axis, degrees.
    pub robot_rot_noise_deg: f64,
    /// σ per axis, millimetres.
    pub robot_trans_noise_mm: f64,
    /// 1-based stations whose sensor pose was corrupted.
    pub outliers: Vec<usize>,
    /// The true X.
    pub transform: TransformReport,
    /// The true second constant.
    pub target: TransformReport,
    /// The camera the pictures were rendered with (`simulate --images` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraReport>,
    /// How the pictures were rendered (`simulate --images` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rendering: Option<RenderingReport>,
}

/// How a simulation's pictures were rendered.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RenderingReport {
    /// The board, as `--target` spells it.
    pub target: String,
    /// Gaussian blur σ, pixels.
    pub blur_px: f64,
    /// Gaussian noise σ, grey levels of 255.
    pub image_noise: f64,
}

impl TruthReport {
    /// The truth of a simulation made from `config`.
    pub fn new(config: &SimulationConfig, sim: &Simulation) -> Self {
        Self {
            setup: config.setup,
            stations: config.stations,
            seed: config.seed,
            sensor_rot_noise_deg: as_given(deg(config.noise.sensor_rot)),
            sensor_trans_noise_mm: as_given(mm(config.noise.sensor_trans)),
            robot_rot_noise_deg: as_given(deg(config.noise.robot_rot)),
            robot_trans_noise_mm: as_given(mm(config.noise.robot_trans)),
            outliers: sim.outliers.iter().map(|&i| by_row(i)).collect(),
            transform: TransformReport::new(config.setup.transform_name(), &sim.transform),
            target: TransformReport::new(config.setup.target_name(), &sim.target),
            camera: None,
            rendering: None,
        }
    }
}

/// A report that could not be put into words of a format.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FormatError {
    /// JSON.
    #[error("formatting the JSON report: {0}")]
    Json(#[from] serde_json::Error),
    /// YAML.
    #[error("formatting the YAML report: {0}")]
    Yaml(#[from] yaml_serde::Error),
}

/// A report as pretty JSON, with a final newline.
pub fn to_json<T: Serialize>(report: &T) -> Result<String, FormatError> {
    Ok(serde_json::to_string_pretty(report)? + "\n")
}

/// A report as YAML: the JSON's keys and values.
pub fn to_yaml<T: Serialize>(report: &T) -> Result<String, FormatError> {
    // Through JSON's value, so that YAML says exactly what the JSON says (non-finite numbers as null).
    Ok(yaml_serde::to_string(&serde_json::to_value(report)?)?)
}

impl Report {
    /// Appends to each warning the fixes it has, as `spell` writes them.
    pub fn spell_fixes(&mut self, spell: &dyn Fn(&super::fixes::FixReport) -> String) {
        for w in &mut self.diagnostics.warnings {
            super::fixes::spelled(&mut w.message, &w.fix, spell);
        }
    }
}

impl CheckReport {
    /// Appends to each finding the fixes it has, as `spell` writes them.
    pub fn spell_fixes(&mut self, spell: &dyn Fn(&super::fixes::FixReport) -> String) {
        for f in &mut self.findings {
            super::fixes::spelled(&mut f.message, &f.fix, spell);
        }
    }
}
