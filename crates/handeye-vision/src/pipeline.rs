//! From pictures to X: every station's picture read and searched for the board (in parallel), the
//! camera taken from a file or estimated from the same pictures, each board pose by PnP, the
//! pose-level answer of `handeye` (its `ml` by default) as the start, and then — for `ml` — the
//! pixel-level fit. A picture without a whole board is skipped and named, never fatal; fewer than
//! three usable stations is an error that names the skipped ones.

use crate::camera::Camera;
use crate::detect::{CornerRefinement, DetectError, Detection, detect_with};
use crate::handeye_fit::{PixelFit, PixelFitOptions, StationCorners, fit_pixels};
use crate::intrinsics::{CalibrationError, CalibrationFlags, CameraCalibration, View, calibrate_camera};
use crate::picture::{PictureFile, PictureFileError};
use crate::pnp::solve_pnp;
use crate::target::Target;
use handeye::{
    Calibration, HandEyeError, MIN_STATIONS, Method, NoiseModel, NoiseSpec, Refinement, Setup, SolveOptions, Station,
    Transform, Uncertainty, calibrate,
};
use handeye_io::{
    CameraModel, CameraReport, CameraSigmaReport, CameraSource, CornerRefinerReport, HeldOutReport, ImageReport,
    ImageStationFile, InputError, PixelNoiseReport, Report, TransformReport, by_row,
};
use nalgebra::Vector2;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One station as a file gives it: the robot pose and the picture taken there.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureStation {
    /// `base_T_gripper`.
    pub base_t_gripper: Transform,
    /// Where the picture is.
    pub path: PathBuf,
    /// The picture as the file names it (for reports).
    pub name: String,
}

/// Where the camera comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraChoice {
    /// A calibrated camera (from a file).
    Given(Camera),
    /// Estimated from the pictures themselves, with these options.
    Estimate(CalibrationFlags),
}

/// What became of one station's picture.
#[derive(Debug, Clone, PartialEq)]
pub enum PictureOutcome {
    /// A whole board, and its pose by PnP.
    Detected {
        /// The corners.
        detection: Detection,
        /// `sensor_T_target` from this picture alone.
        pose: Transform,
    },
    /// No usable board: the station is left out.
    Skipped(DetectError),
}

/// Every picture searched and posed.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectedRun {
    /// One per station, in file order.
    pub outcomes: Vec<PictureOutcome>,
    /// The camera used.
    pub camera: Camera,
    /// How it was estimated, when it came from the pictures.
    pub camera_estimate: Option<CameraEstimate>,
    /// How the corners were placed.
    pub refinement: CornerRefinement,
}

/// A camera estimated from the boards of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraEstimate {
    /// The estimate, its 1σ and its fit (per-view figures in the order of `views`).
    pub calibration: CameraCalibration,
    /// The 0-based stations whose boards it was estimated from.
    pub views: Vec<usize>,
}

impl DetectedRun {
    /// The camera's 1σ when it was estimated from the pictures (fx, fy, cx, cy, k1, k2, p1, p2, k3).
    pub fn camera_sigma(&self) -> Option<&[f64; 9]> {
        self.camera_estimate.as_ref().map(|e| &e.calibration.sigma)
    }

    /// The stations with a detected board: 0-based station, corners, pose.
    pub fn detected(&self) -> Vec<(usize, &Detection, Transform)> {
        self.outcomes
            .iter()
            .enumerate()
            .filter_map(|(i, o)| match o {
                PictureOutcome::Detected { detection, pose } => Some((i, detection, *pose)),
                PictureOutcome::Skipped(_) => None,
            })
            .collect()
    }

    /// The stations with a detected board as the core takes them: each robot pose of `stations`
    /// (the run's, in file order) with the board's pose by PnP, in the order of [`used`](Self::used).
    pub fn posed(&self, stations: &[PictureStation]) -> Vec<Station> {
        self.detected()
            .iter()
            .map(|&(i, _, pose)| Station {
                base_T_gripper: stations[i].base_t_gripper,
                sensor_T_target: pose,
            })
            .collect()
    }

    /// The 0-based stations with a detected board.
    pub fn used(&self) -> Vec<usize> {
        self.detected().iter().map(|d| d.0).collect()
    }

    /// The stations skipped, with why.
    pub fn skipped(&self) -> Vec<(usize, &DetectError)> {
        self.outcomes
            .iter()
            .enumerate()
            .filter_map(|(i, o)| match o {
                PictureOutcome::Skipped(e) => Some((i, e)),
                PictureOutcome::Detected { .. } => None,
            })
            .collect()
    }
}

/// How far (as a share) the board's scale may be off before the pictures are refused: a printer's
/// "fit to page" shrinks a board by 3–6 %, and that biases X's translation by as much.
pub const BOARD_SCALE_TOLERANCE: f64 = 0.02;

/// Why pictures gave no answer. Stations are 0-based in the file's order.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PictureError {
    /// A picture could not be read.
    #[error("cannot read image '{name}': {error}")]
    Unreadable {
        /// The station.
        station: usize,
        /// The picture as named.
        name: String,
        /// Why.
        error: String,
    },
    /// A picture of another size than the camera's.
    #[error("image '{name}' is {width}×{height} pixels but the camera is {camera_width}×{camera_height}")]
    WrongSize {
        /// The station.
        station: usize,
        /// The picture as named.
        name: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The camera's width.
        camera_width: u32,
        /// The camera's height.
        camera_height: u32,
    },
    /// Fewer than three stations with a usable board.
    #[error(
        "only {usable} of {stations} images show a usable board; at least {MIN_STATIONS} are needed. Skipped: {}",
        list(skipped)
    )]
    TooFewBoards {
        /// Usable stations.
        usable: usize,
        /// All stations.
        stations: usize,
        /// The skipped pictures, with why.
        skipped: Vec<(String, DetectError)>,
    },
    /// The board's squares are not the size the target says: the pictures' translations and the
    /// robot's motions agree only scaled.
    #[error(
        "the board's squares look {scale:.3}× as large as the target says ({square} m; ±{sigma:.3}): with squares of \
         {:.4} m the pictures and the robot's motions agree. Measure the printed board (a printer may scale it) and \
         give its square size",
        square * scale
    )]
    BoardScale {
        /// The factor the sensor's translations are short by.
        scale: f64,
        /// Its 1σ.
        sigma: f64,
        /// The square size given, metres.
        square: f64,
    },
    /// A picture without a usable board where one is needed.
    #[error("image '{name}': {error}")]
    NoBoard {
        /// The station.
        station: usize,
        /// The picture as named.
        name: String,
        /// Why.
        error: DetectError,
    },
    /// Two stations name the same picture.
    #[error("image '{name}' is named by station {} too: each station is its own picture", first + 1)]
    SamePicture {
        /// The later station.
        station: usize,
        /// The earlier one.
        first: usize,
        /// The picture as named.
        name: String,
    },
    /// The intrinsics could not be estimated.
    #[error("{0}")]
    Camera(#[from] CalibrationError),
    /// The calibration refused the posed stations.
    #[error("{0}")]
    Calibration(HandEyeError),
}

fn list(skipped: &[(String, DetectError)]) -> String {
    skipped
        .iter()
        .map(|(n, e)| format!("{n} ({e})"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The stations of a station file with an `image` column (its robot columns poses or joints), each
/// picture found beside the file (or in the source's folder of pictures, which may also pair them
/// by name order).
pub fn read_picture_source(
    source: &handeye_io::StationSource,
) -> Result<(ImageStationFile, Vec<PictureStation>), InputError> {
    Ok(with_pictures(&source.picture_folder(), source.read_images()?))
}

/// The file's stations, each picture found in `dir`.
fn with_pictures(dir: &Path, file: ImageStationFile) -> (ImageStationFile, Vec<PictureStation>) {
    let stations = file
        .robot
        .iter()
        .zip(&file.images)
        .map(|(r, name)| PictureStation {
            base_t_gripper: *r,
            path: dir.join(name),
            name: name.clone(),
        })
        .collect();
    (file, stations)
}

impl PictureError {
    /// What to give to have an answer, as a calibration's refusal names it (a known value where the
    /// motions leave part of X free).
    pub fn fix(&self) -> Option<handeye_io::Fix> {
        match self {
            PictureError::Calibration(c) => handeye_io::Fix::for_calibration(c),
            _ => None,
        }
    }

    /// The refusal's message at the file and line of `file` it concerns: a picture's problem at its
    /// station's line, the rest at the file.
    pub fn located(&self, file: &ImageStationFile) -> String {
        match self {
            PictureError::Unreadable { station, .. }
            | PictureError::WrongSize { station, .. }
            | PictureError::NoBoard { station, .. }
            | PictureError::SamePicture { station, .. } => match file.lines.get(*station) {
                Some(line) => format!("{}:{line}: {self}", file.file),
                None => format!("{}: {self}", file.file),
            },
            PictureError::Calibration(HandEyeError::Undetermined(u)) => format!("{}: {u}", file.file),
            other => format!("{}: {other}", file.file),
        }
    }
}

/// Reads every picture, finds the board (its corners placed by `corners`), settles the camera and
/// poses each board.
pub fn detect_run(
    stations: &[PictureStation],
    target: &Target,
    corners: CornerRefinement,
    camera: &CameraChoice,
) -> Result<DetectedRun, PictureError> {
    let unreadable = |i: usize, e: PictureFileError| PictureError::Unreadable {
        station: i,
        name: stations[i].name.clone(),
        error: e.to_string(),
    };
    let mut seen: std::collections::HashMap<&Path, usize> = std::collections::HashMap::new();
    for (i, s) in stations.iter().enumerate() {
        if let Some(&first) = seen.get(s.path.as_path()) {
            return Err(PictureError::SamePicture {
                station: i,
                first,
                name: s.name.clone(),
            });
        }
        seen.insert(&s.path, i);
    }
    // Every picture must be of the camera's size (or of the first picture's, when estimating),
    // which each header tells before its pixels are decoded.
    let (width, height) = match camera {
        CameraChoice::Given(c) => (c.width, c.height),
        CameraChoice::Estimate(_) => match stations.first() {
            Some(s) => {
                let first = PictureFile::read(&s.path).map_err(|e| unreadable(0, e))?;
                (first.width(), first.height())
            }
            None => (0, 0),
        },
    };
    // A picture at a time per thread, dropped once searched: a run's pictures never sit in memory
    // together.
    let detections: Vec<Result<Detection, DetectError>> = stations
        .par_iter()
        .enumerate()
        .map(|(i, s)| {
            let file = PictureFile::read(&s.path).map_err(|e| unreadable(i, e))?;
            if (file.width(), file.height()) != (width, height) {
                return Err(PictureError::WrongSize {
                    station: i,
                    name: s.name.clone(),
                    width: file.width(),
                    height: file.height(),
                    camera_width: width,
                    camera_height: height,
                });
            }
            let picture = file.decode().map_err(|e| unreadable(i, e))?;
            Ok(detect_with(&picture, target, corners))
        })
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    let usable = detections.iter().filter(|d| d.is_ok()).count();
    if usable < MIN_STATIONS {
        return Err(PictureError::TooFewBoards {
            usable,
            stations: stations.len(),
            skipped: detections
                .iter()
                .zip(stations)
                .filter_map(|(d, s)| d.as_ref().err().map(|e| (s.name.clone(), e.clone())))
                .collect(),
        });
    }
    let views = |d: &Detection| View {
        object: d.ids.iter().map(|&k| target.object_point(k)).collect(),
        pixels: d.pixels.clone(),
    };
    let (camera, camera_estimate) = match camera {
        CameraChoice::Given(c) => (*c, None),
        CameraChoice::Estimate(flags) => {
            let all: Vec<View> = detections.iter().flatten().map(views).collect();
            let calibration = calibrate_camera(&all, width, height, *flags)?;
            let views = (0..detections.len()).filter(|&i| detections[i].is_ok()).collect();
            (calibration.camera, Some(CameraEstimate { calibration, views }))
        }
    };
    let outcomes = detections
        .into_iter()
        .map(|d| match d {
            Ok(detection) => {
                let v = views(&detection);
                match solve_pnp(&camera, &v.object, &v.pixels) {
                    Some((pose, _)) => PictureOutcome::Detected { detection, pose },
                    None => PictureOutcome::Skipped(DetectError::NoBoard),
                }
            }
            Err(e) => PictureOutcome::Skipped(e),
        })
        .collect();
    Ok(DetectedRun {
        outcomes,
        camera,
        camera_estimate,
        refinement: corners,
    })
}

/// A calibration from pictures.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureCalibration {
    /// The pictures, the camera, the boards.
    pub run: DetectedRun,
    /// The answer over the stations with a board (`run.used()`, in that order): for `ml` the
    /// pixel-level fit's, for the other methods the pose-level one.
    pub calibration: Calibration,
    /// The pixel-level fit (`ml` only).
    pub pixel: Option<PixelFit>,
}

/// Calibrates from pictures: `options.method` on the PnP poses, then, for `ml`, the pixel-level fit.
pub fn calibrate_pictures(
    setup: Setup,
    stations: &[PictureStation],
    target: &Target,
    corners: CornerRefinement,
    camera: &CameraChoice,
    options: &SolveOptions,
    pixel: &PixelFitOptions,
) -> Result<PictureCalibration, PictureError> {
    let run = detect_run(stations, target, corners, camera)?;
    calibrate_detected(setup, stations, target, run, options, pixel)
}

/// [`calibrate_pictures`] on pictures already searched ([`detect_run`]), so that several methods can
/// share one detection.
pub fn calibrate_detected(
    setup: Setup,
    stations: &[PictureStation],
    target: &Target,
    run: DetectedRun,
    options: &SolveOptions,
    pixel: &PixelFitOptions,
) -> Result<PictureCalibration, PictureError> {
    let detected = run.detected();
    let posed = run.posed(stations);
    let mut cal = calibrate(&posed, setup, options).map_err(PictureError::Calibration)?;
    if let Some(s) = handeye::sensor_scale(&posed, setup, &cal.transform.rotation)
        && (s.scale - 1.0).abs() > BOARD_SCALE_TOLERANCE
        && (s.scale - 1.0).abs() > 5.0 * s.sigma
    {
        return Err(PictureError::BoardScale {
            scale: s.scale,
            sigma: s.sigma,
            square: target.square(),
        });
    }
    if options.method != Method::Ml {
        return Ok(PictureCalibration {
            run,
            calibration: cal,
            pixel: None,
        });
    }
    let corners: Vec<StationCorners> = detected
        .iter()
        .map(|&(i, detection, _)| StationCorners {
            base_t_gripper: stations[i].base_t_gripper,
            object: detection.ids.iter().map(|&k| target.object_point(k)).collect(),
            pixels: detection.pixels.clone(),
        })
        .collect();
    let fit = fit_pixels(
        setup,
        &corners,
        &run.camera,
        (&cal.transform, &cal.target),
        &cal.freedom.held,
        pixel,
    );
    if let Some(fit) = &fit {
        // The pose-level noise given does not apply to corners; the picture noise is what the
        // pixel fit found beyond its pixel noise.
        let given = NoiseSpec {
            sensor_rot: None,
            sensor_trans: None,
            ..options.noise
        };
        let picture = NoiseModel {
            sensor_rot: fit.picture_noise.rotation(),
            sensor_trans: fit.picture_noise.translation(),
            robot_rot: fit.robot_noise.rotation,
            robot_trans: fit.robot_noise.translation,
        };
        let refinement = Refinement {
            noise: picture,
            noise_shown: NoiseModel {
                robot_rot: fit.robot_shown.rotation,
                robot_trans: fit.robot_shown.translation,
                ..picture
            },
            noise_estimated: fit.noise_estimated,
            robot_noise: fit.robot_source,
            robot_share: fit.robot_share,
            uncertainty: fit.covariance.map(Uncertainty::from_covariance),
            outliers: fit.outliers.clone(),
            ransac: false,
            iterations: fit.iterations,
            status: fit.status,
        };
        cal = cal.refined(&posed, fit.transform, fit.target, refinement, &given);
    }
    Ok(PictureCalibration {
        run,
        calibration: cal,
        pixel: fit,
    })
}

/// The camera as a report.
pub fn camera_report(camera: &Camera, sigma: Option<&[f64; 9]>) -> CameraReport {
    CameraReport {
        model: CameraModel::PlumbBob,
        width: camera.width,
        height: camera.height,
        fx: camera.fx,
        fy: camera.fy,
        cx: camera.cx,
        cy: camera.cy,
        distortion: camera.distortion,
        source: if sigma.is_some() {
            CameraSource::Estimated
        } else {
            CameraSource::File
        },
        sigma: sigma.map(|s| CameraSigmaReport {
            fx: s[0],
            fy: s[1],
            cx: s[2],
            cy: s[3],
            distortion: [s[4], s[5], s[6], s[7], s[8]],
        }),
    }
}

/// The report of a calibration from pictures: the pose-level report's keys, the stations numbered as
/// the file's rows, and the camera, the pictures, the reprojection error and the pixel noise.
pub fn picture_report(pc: &PictureCalibration, stations: &[PictureStation]) -> Report {
    let used = pc.run.used();
    let mut report = Report::numbered(&pc.calibration, &|i| by_row(used[i]));
    let pixel = pc.pixel.as_ref();
    let rms_of = |i: usize| {
        let k = used.iter().position(|&u| u == i)?;
        pixel.map(|f| f.station_rms[k])
    };
    let outlier = |i: usize| {
        used.iter()
            .position(|&u| u == i)
            .is_some_and(|k| pixel.is_some_and(|f| f.outliers.contains(&k)))
    };
    report.camera = Some(match pixel.filter(|f| f.camera_sigma.is_some()) {
        // Refined with X: the camera X was computed with, and its 1σ from the same fit.
        Some(f) => camera_report(&f.camera, f.camera_sigma.as_ref()),
        None => camera_report(&pc.run.camera, pc.run.camera_sigma()),
    });
    report.images = Some(
        pc.run
            .outcomes
            .iter()
            .zip(stations)
            .enumerate()
            .map(|(i, (o, s))| match o {
                PictureOutcome::Detected { detection, pose } => ImageReport {
                    station: by_row(i),
                    file: s.name.clone(),
                    detected: true,
                    corners: detection.ids.len(),
                    reprojection_rms_px: rms_of(i),
                    sensor_t_target: Some(TransformReport::new("sensor_T_target", pose)),
                    skipped: None,
                    outlier: outlier(i),
                },
                PictureOutcome::Skipped(e) => ImageReport {
                    station: by_row(i),
                    file: s.name.clone(),
                    detected: false,
                    corners: 0,
                    reprojection_rms_px: None,
                    sensor_t_target: None,
                    skipped: Some(e.to_string()),
                    outlier: false,
                },
            })
            .collect(),
    );
    report.corner_refiner = Some(match pc.run.refinement {
        CornerRefinement::SaddlePoint => CornerRefinerReport::SaddlePoint,
        CornerRefinement::Subpix { half } => CornerRefinerReport::Subpix { half_window: half },
    });
    if let Some(f) = pixel {
        report.reprojection_rms_px = Some(f.rms);
        report.pixel_noise = Some(PixelNoiseReport::new(
            f.pixel_noise,
            f.noise_estimated,
            (f.picture_noise.rotation(), f.picture_noise.translation()),
            (f.robot_shown.rotation, f.robot_shown.translation),
            f.held_out.map(|h| HeldOutReport {
                exact_px: h.exact,
                weighed_px: h.weighed,
                weighed: !f.robot_noise.is_zero(),
            }),
        ));
    }
    report
}

/// A camera estimated from pictures alone.
#[derive(Debug, Clone, PartialEq)]
pub struct PictureCamera {
    /// The estimate, its 1σ and its fit (per-view figures in the order of `used`).
    pub calibration: crate::intrinsics::CameraCalibration,
    /// The pictures used, 0-based.
    pub used: Vec<usize>,
    /// The pictures skipped, with why.
    pub skipped: Vec<(usize, DetectError)>,
}

/// Estimates the intrinsics from pictures of `target` (`names` for messages, in the order of `paths`),
/// the corners placed by `corners`.
pub fn camera_from_pictures(
    paths: &[PathBuf],
    names: &[String],
    target: &Target,
    corners: CornerRefinement,
    flags: CalibrationFlags,
) -> Result<PictureCamera, PictureError> {
    let stations: Vec<PictureStation> = paths
        .iter()
        .zip(names)
        .map(|(p, n)| PictureStation {
            base_t_gripper: Transform::identity(),
            path: p.clone(),
            name: n.clone(),
        })
        .collect();
    let run = detect_run(&stations, target, corners, &CameraChoice::Estimate(flags))?;
    // The camera comes out of the run: estimated once, from every picture with a whole board.
    let Some(estimate) = run.camera_estimate.clone() else {
        return Err(PictureError::Camera(CalibrationError::TooFewViews { views: 0 }));
    };
    let skipped = run
        .skipped()
        .into_iter()
        .filter(|(i, _)| !estimate.views.contains(i))
        .map(|(i, e)| (i, e.clone()))
        .collect();
    Ok(PictureCamera {
        calibration: estimate.calibration,
        used: estimate.views,
        skipped,
    })
}

impl PictureCalibration {
    /// Where the answer puts station `i`'s corners (0-based in the file), for the pictures with a board.
    pub fn reprojected(
        &self,
        setup: Setup,
        stations: &[PictureStation],
        target: &Target,
        i: usize,
    ) -> Option<Vec<nalgebra::Vector2<f64>>> {
        let (_, detection, _) = self.run.detected().into_iter().find(|d| d.0 == i)?;
        let camera = self.pixel.as_ref().map_or(self.run.camera, |f| f.camera);
        let t6_inverse = setup.robot_pose_inverse(&stations[i].base_t_gripper);
        let obj = self.calibration.transform.inverse() * t6_inverse * self.calibration.target;
        detection
            .ids
            .iter()
            .map(|&k| {
                let o = target.object_point(k);
                camera.project(&(obj.rotation * o + obj.translation))
            })
            .collect()
    }
}

/// Each detected station's RMS corner error, pixels, when its board is placed where the answer of
/// the other stations predicts it (`cv`'s stations, in the order of [`DetectedRun::used`]):
/// cross-validation in the pictures' own unit.
pub fn predicted_corner_rms(
    run: &DetectedRun,
    target: &Target,
    camera: &Camera,
    cv: &handeye::CrossValidation,
) -> Vec<Option<f64>> {
    run.detected()
        .iter()
        .zip(&cv.stations)
        .map(|(&(_, detection, _), held)| predicted_rms(detection_pixels(detection), target, camera, &held.predicted?))
        .collect()
}

impl PictureCalibration {
    /// The camera X was computed with: the pixel fit's when it refined the intrinsics, else the
    /// run's.
    pub fn camera(&self) -> Camera {
        self.pixel
            .as_ref()
            .filter(|f| f.camera_sigma.is_some())
            .map_or(self.run.camera, |f| f.camera)
    }

    /// How well one picture of the run locates the board: PnP's pose covariance at the pixel noise
    /// the pixel fit found ([`picture_pose_covariance`]; zero without a pixel fit).
    pub fn picture_pose_covariance(&self, target: &Target) -> nalgebra::Matrix6<f64> {
        self.pixel.as_ref().map_or(nalgebra::Matrix6::zeros(), |f| {
            picture_pose_covariance(&self.run, target, &self.camera(), f.pixel_noise)
        })
    }
}

fn detection_pixels(d: &Detection) -> impl Iterator<Item = (usize, &Vector2<f64>)> {
    d.ids.iter().copied().zip(&d.pixels)
}

/// The RMS distance of corners from where `pose` projects them, pixels (`None` if one falls
/// behind the camera).
fn predicted_rms<'a>(
    corners: impl Iterator<Item = (usize, &'a Vector2<f64>)>,
    target: &Target,
    camera: &Camera,
    pose: &Transform,
) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for (id, pixel) in corners {
        let seen = camera.project(&pose.transform_point(&target.object_point(id)))?;
        sum += (seen - pixel).norm_squared();
        n += 1;
    }
    Some((sum / n.max(1) as f64).sqrt())
}

/// How well one picture of the run locates the board: PnP's pose covariance at the pixel noise
/// `pixel_sigma` (σ per coordinate), averaged over the run's pictures (zero when none gives one).
pub fn picture_pose_covariance(
    run: &DetectedRun,
    target: &Target,
    camera: &Camera,
    pixel_sigma: f64,
) -> nalgebra::Matrix6<f64> {
    let all: Vec<nalgebra::Matrix6<f64>> = run
        .detected()
        .iter()
        .filter_map(|&(_, d, pose)| {
            let object: Vec<nalgebra::Vector3<f64>> = d.ids.iter().map(|&k| target.object_point(k)).collect();
            crate::pnp::pose_covariance(camera, &pose, &object, &d.pixels, pixel_sigma)
        })
        .collect();
    if all.is_empty() {
        return nalgebra::Matrix6::zeros();
    }
    all.iter().sum::<nalgebra::Matrix6<f64>>() / all.len() as f64
}

/// A board located in one picture: its pose by PnP, how well it is known, and its corners.
#[derive(Debug, Clone, PartialEq)]
pub struct Located {
    /// `sensor_T_target`.
    pub pose: Transform,
    /// The pose's covariance from the corners' pixel noise ([`crate::pose_covariance`]), zero when
    /// singular.
    pub pose_covariance: nalgebra::Matrix6<f64>,
    /// The pixel noise σ it was computed with, pixels.
    pub pixel_sigma: f64,
    /// The corners found.
    pub detection: Detection,
    /// PnP's RMS reprojection error, pixels.
    pub rms_px: f64,
}

/// Finds the board in one picture (read header first, as [`detect_run`] reads them) and its pose,
/// with the pose's covariance for the pixel noise `pixel_noise` (σ per coordinate; none: what the
/// fit's residuals show).
pub fn locate_board(
    path: &Path,
    name: &str,
    target: &Target,
    corners: CornerRefinement,
    camera: &Camera,
    pixel_noise: Option<f64>,
) -> Result<Located, PictureError> {
    let unreadable = |e: PictureFileError| PictureError::Unreadable {
        station: 0,
        name: name.to_string(),
        error: e.to_string(),
    };
    let no_board = |error| PictureError::NoBoard {
        station: 0,
        name: name.to_string(),
        error,
    };
    let file = PictureFile::read(path).map_err(unreadable)?;
    if (file.width(), file.height()) != (camera.width, camera.height) {
        return Err(PictureError::WrongSize {
            station: 0,
            name: name.to_string(),
            width: file.width(),
            height: file.height(),
            camera_width: camera.width,
            camera_height: camera.height,
        });
    }
    let picture = file.decode().map_err(unreadable)?;
    let detection = detect_with(&picture, target, corners).map_err(no_board)?;
    let object: Vec<nalgebra::Vector3<f64>> = detection.ids.iter().map(|&k| target.object_point(k)).collect();
    let (pose, _) = solve_pnp(camera, &object, &detection.pixels).ok_or_else(|| no_board(DetectError::NoBoard))?;
    let rms_px = predicted_rms(detection_pixels(&detection), target, camera, &pose).unwrap_or(f64::INFINITY);
    let pixel_sigma = pixel_noise
        .or_else(|| crate::pnp::pixel_sigma(camera, &pose, &object, &detection.pixels))
        .unwrap_or(0.0);
    let pose_covariance = crate::pnp::pose_covariance(camera, &pose, &object, &detection.pixels, pixel_sigma)
        .unwrap_or_else(nalgebra::Matrix6::zeros);
    Ok(Located {
        pose,
        pose_covariance,
        pixel_sigma,
        detection,
        rms_px,
    })
}
