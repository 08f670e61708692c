//! The commands that use a calibration once it is made: `compare`, `locate` and `verify`.

use crate::args::CheckFormat;
use crate::commands::{Failure, usage, write_stdout};
use handeye::{Setup, Transform};
use handeye_io::{
    CornerReport, LocateReport, PointReport, SavedCalibration, StationSource, TouchReport, TouchVerdict,
    TransformReport, VerifyReport, read_calibration,
};
use handeye_request::{CompareError, Compared};
use handeye_vision::{CornerRefinement, Located, Target, locate_board};
use nalgebra::{Matrix6, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// Exit status when `compare` finds X moved, or `verify` a touch beyond its σ.
const EXIT_BEYOND: u8 = 4;

fn failed(message: String) -> Failure {
    Failure { status: 1, message }
}

fn print<T: serde::Serialize>(report: &T, format: CheckFormat, text: impl FnOnce(&T) -> String) -> Result<(), Failure> {
    let out = match format {
        CheckFormat::Json => handeye_io::to_json(report).map_err(anyhow::Error::from)?,
        CheckFormat::Yaml => handeye_io::to_yaml(report).map_err(anyhow::Error::from)?,
        CheckFormat::Text => text(report),
    };
    write_stdout(&out)?;
    Ok(())
}

/// The covariance of a calibration, which `compare`, `locate` and `verify` need.
fn covariance(cal: &SavedCalibration) -> Result<Matrix6<f64>, Failure> {
    cal.covariance.ok_or_else(|| {
        failed(format!(
            "{}: the calibration has no uncertainty (method {}): solve with the ml method, which gives X's covariance",
            cal.file,
            handeye_io::bounded(&cal.method, 40)
        ))
    })
}

/// `compare A B`.
pub fn compare(
    a: &Path,
    b: &Path,
    at: &[Vector3<f64>],
    max_sigma: Option<f64>,
    format: CheckFormat,
) -> Result<(), Failure> {
    let max_sigma = handeye_request::max_sigma(max_sigma)?;
    let ca = Compared::of_file(&read_calibration(a)?);
    let cb = Compared::of_file(&read_calibration(b)?);
    let report = handeye_request::compare(&ca, &cb, at, max_sigma).map_err(|e| match e {
        CompareError::NoPoint { .. } => usage(&format!("{e}: --at \"x y z\"")),
        e => failed(e.to_string()),
    })?;
    print(&report, format, handeye_io::shift_text)?;
    if report.verdict == handeye_io::ShiftVerdict::Moved {
        return Err(Failure {
            status: EXIT_BEYOND,
            message: report.summary,
        });
    }
    Ok(())
}

/// The robot pose a picture was taken at, which eye-in-hand needs.
fn pose_for(setup: Setup, robot_pose: Option<Transform>) -> Result<Transform, Failure> {
    match (setup, robot_pose) {
        (_, Some(p)) => Ok(p),
        (Setup::EyeToHand, None) => Ok(Transform::identity()),
        (Setup::EyeInHand, None) => Err(usage(
            "--robot-pose is needed eye-in-hand: the pose the picture was taken at, \"x y z qw qx qy qz\"",
        )),
    }
}

/// Where the corners `ids` of a board located in a picture are in the base frame.
fn corners_in_base(
    cal: &SavedCalibration,
    cov: &Matrix6<f64>,
    robot_pose: &Transform,
    located: &Located,
    target: &Target,
    ids: &[usize],
) -> Vec<handeye::PointPrediction> {
    let points: Vec<Vector3<f64>> = ids.iter().map(|&k| target.object_point(k)).collect();
    // The picture's own pose error, and what the calibration's pictures showed beyond it.
    let pose_covariance =
        located.pose_covariance + handeye::Sighting::with_noise(&cal.noise, Vector3::zeros()).pose_covariance;
    let answer = handeye::Answer {
        setup: cal.setup,
        transform: cal.transform,
        covariance: *cov,
        noise: cal.noise,
    };
    handeye::locate_points(&answer, robot_pose, &located.pose, &pose_covariance, &points)
}

/// The board's pose in the base frame.
fn board_in_base(cal: &SavedCalibration, robot_pose: &Transform, located: &Located) -> Transform {
    match cal.setup {
        Setup::EyeInHand => *robot_pose * cal.transform * located.pose,
        Setup::EyeToHand => cal.transform * located.pose,
    }
}

fn camera(path: &Path) -> Result<handeye_vision::Camera, Failure> {
    handeye_vision::read_camera(path).map_err(|e| failed(format!("{}: {e}", path.display())))
}

/// The pictures `locate` is asked for.
pub enum Pictures {
    /// One picture, and the robot pose it was taken at.
    One {
        /// The picture.
        image: std::path::PathBuf,
        /// `base_T_gripper` (eye-in-hand).
        robot_pose: Option<Transform>,
    },
    /// Every picture of a station file.
    File(Box<StationSource>),
}

/// Why one picture could not be located.
enum Unlocated {
    /// The picture, or the board in it.
    Picture(handeye_vision::PictureError),
    /// A corner asked for is not among those found.
    Corner { name: String, corner: usize },
}

impl std::fmt::Display for Unlocated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unlocated::Picture(e) => write!(f, "{e}"),
            Unlocated::Corner { name, corner } => write!(f, "{name}: corner {corner} was not found in the picture"),
        }
    }
}

/// One picture located: its board's pose and the corners `corners` (all when none) in the base
/// frame.
fn located_report(
    cal: &SavedCalibration,
    cov: &Matrix6<f64>,
    (image, name, pose): (&Path, &str, &Transform),
    (target, camera): (&Target, &handeye_vision::Camera),
    corners: &[usize],
    refinement: CornerRefinement,
) -> Result<LocateReport, Unlocated> {
    let located = locate_board(image, name, target, refinement, camera, cal.pixel_noise).map_err(Unlocated::Picture)?;
    if let Some(&corner) = corners.iter().find(|k| !located.detection.ids.contains(k)) {
        return Err(Unlocated::Corner {
            name: name.to_string(),
            corner,
        });
    }
    let ids: Vec<usize> = if corners.is_empty() {
        located.detection.ids.clone()
    } else {
        corners.to_vec()
    };
    let predictions = corners_in_base(cal, cov, pose, &located, target, &ids);
    Ok(LocateReport {
        image: name.to_string(),
        base_t_target: TransformReport::new("base_T_target", &board_in_base(cal, pose, &located)),
        sensor_t_target: TransformReport::new("sensor_T_target", &located.pose),
        reprojection_rms_px: located.rms_px,
        corners: ids
            .iter()
            .zip(&predictions)
            .map(|(&id, p)| {
                let q = target.object_point(id);
                CornerReport {
                    id,
                    target_point: [q.x, q.y, q.z],
                    prediction: PointReport::new(p),
                }
            })
            .collect(),
    })
}

/// `locate CALIBRATION (--image PICTURE | --stations FILE)`.
pub fn locate(
    calibration: &Path,
    pictures: &Pictures,
    (target, camera_file): (&Target, &Path),
    corners: &[usize],
    refinement: CornerRefinement,
    format: CheckFormat,
) -> Result<(), Failure> {
    let cal = read_calibration(calibration)?;
    let cov = covariance(&cal)?;
    if let Some(&k) = corners.iter().find(|&&k| k >= target.corner_count()) {
        return Err(usage(&format!(
            "--corner {k}: {target} has corners 0 to {}",
            target.corner_count() - 1
        )));
    }
    let camera = camera(camera_file)?;
    let both = (target, &camera);
    match pictures {
        Pictures::One { image, robot_pose } => {
            let pose = pose_for(cal.setup, *robot_pose)?;
            let name = image.display().to_string();
            let report = located_report(&cal, &cov, (image, &name, &pose), both, corners, refinement)
                .map_err(|e| failed(e.to_string()))?;
            print(&report, format, handeye_io::locate_text)
        }
        Pictures::File(source) => {
            handeye_request::picture_source(source)?;
            let (file, stations) = handeye_vision::read_picture_source(source)?;
            let mut reports = Vec::new();
            for (k, s) in stations.iter().enumerate() {
                let pose = match cal.setup {
                    Setup::EyeInHand => s.base_t_gripper,
                    Setup::EyeToHand => Transform::identity(),
                };
                match located_report(&cal, &cov, (&s.path, &s.name, &pose), both, corners, refinement) {
                    Ok(r) => reports.push(r),
                    // A picture without the board is named and left out, as solve leaves it out.
                    Err(why) => crate::progress::say(format_args!(
                        "handeye: {}:{}: skipped: {why}",
                        file.file,
                        file.lines.get(k).copied().unwrap_or(0)
                    )),
                }
            }
            if reports.is_empty() {
                return Err(failed(format!("{}: no picture shows the board", file.file)));
            }
            print(&reports, format, |r: &Vec<LocateReport>| {
                r.iter().map(handeye_io::locate_text).collect::<Vec<_>>().join("\n")
            })
        }
    }
}

/// `verify CALIBRATION TOUCHES`.
pub fn verify(
    calibration: &Path,
    source: &StationSource,
    target: &Target,
    camera_file: &Path,
    refinement: CornerRefinement,
    max_sigma: Option<f64>,
    format: CheckFormat,
) -> Result<(), Failure> {
    let max_sigma = handeye_request::max_sigma(max_sigma)?;
    let cal = read_calibration(calibration)?;
    let cov = covariance(&cal)?;
    let camera = camera(camera_file)?;
    handeye_request::picture_source(source)?;
    let (file, stations) = handeye_vision::read_picture_source(source)?;
    let text = handeye_io::read_input_text(&source.file, handeye_io::InputKind::Stations)?;
    let touches = handeye_io::read_number_columns(&file.file, &text, &["corner", "touch_x", "touch_y", "touch_z"])?;
    if touches.len() != stations.len() {
        return Err(failed(format!(
            "{}: {} touch rows for {} picture rows",
            file.file,
            touches.len(),
            stations.len()
        )));
    }
    let mut found: HashMap<std::path::PathBuf, Located> = HashMap::new();
    let mut rows = Vec::new();
    for (station, (line, v)) in stations.iter().zip(&touches) {
        let at = |why: String| failed(format!("{}:{line}: {why}", file.file));
        let corner = v[0];
        if corner.fract() != 0.0 || corner < 0.0 || corner >= target.corner_count() as f64 {
            return Err(at(format!(
                "corner {corner} is not one of {target}'s, 0 to {}",
                target.corner_count() - 1
            )));
        }
        let corner = corner as usize;
        let touched = Vector3::new(v[1], v[2], v[3]);
        if touched.amax() > handeye::MAX_TRANSLATION_M {
            return Err(at("the touch is beyond 1000 km: it is in metres".into()));
        }
        if !found.contains_key(&station.path) {
            let located = locate_board(
                &station.path,
                &station.name,
                target,
                refinement,
                &camera,
                cal.pixel_noise,
            )
            .map_err(|e| at(e.to_string()))?;
            found.insert(station.path.clone(), located);
        }
        let Some(located) = found.get(&station.path) else {
            continue;
        };
        if !located.detection.ids.contains(&corner) {
            return Err(at(format!("corner {corner} was not found in image '{}'", station.name)));
        }
        let pose = match cal.setup {
            Setup::EyeInHand => station.base_t_gripper,
            Setup::EyeToHand => Transform::identity(),
        };
        let [p] = corners_in_base(&cal, &cov, &pose, located, target, &[corner])[..] else {
            continue;
        };
        let (sigmas, sigma) = handeye::touch_sigmas(&p, &touched, cal.noise.robot_trans);
        let sigmas = sigmas.unwrap_or(f64::INFINITY);
        let r = (touched - p.base_point) * 1e3;
        rows.push(TouchReport {
            line: *line,
            image: station.name.clone(),
            corner,
            touched: [touched.x, touched.y, touched.z],
            predicted: [p.base_point.x, p.base_point.y, p.base_point.z],
            residual_mm: [r.x, r.y, r.z],
            distance_mm: r.norm(),
            sigma_mm: sigma * 1e3,
            sigmas,
            within: sigmas <= max_sigma,
        });
    }
    let n = rows.len().max(1) as f64;
    let share = |k: f64| rows.iter().filter(|t| t.sigmas <= k).count() as f64 / n;
    let all_within = rows.iter().all(|t| t.within);
    let report = VerifyReport {
        rms_mm: (rows.iter().map(|t| t.distance_mm.powi(2)).sum::<f64>() / n).sqrt(),
        max_mm: rows.iter().map(|t| t.distance_mm).fold(0.0, f64::max),
        within_1sigma: share(1.0),
        within_2sigma: share(2.0),
        max_sigma,
        verdict: if all_within {
            TouchVerdict::Consistent
        } else {
            TouchVerdict::Inconsistent
        },
        touches: rows,
    };
    print(&report, format, handeye_io::verify_text)?;
    if !all_within {
        return Err(Failure {
            status: EXIT_BEYOND,
            message: format!(
                "{}: touches beyond {max_sigma}σ of where the calibration puts the corners",
                file.file
            ),
        });
    }
    Ok(())
}
