//! The commands that read pictures: `solve --target`, `detect` and `camera`.

use crate::args::{Format, MethodChoice, PictureArgs, SimulatedPictures};
use crate::commands::{Failure, write_stdout};
use crate::files::refuse_overwrite;
use crate::progress::with_spinner;
use anyhow::Context;
use handeye::{Method, Setup, SimulationConfig, SolveOptions};
use handeye_io::{
    CameraReport, CameraSource, Comparison, CornersReport, Frames, ImageStationFile, PictureRow, RenderingReport,
    Report, StationSource, TruthReport, picture_stations_csv,
};
use handeye_request::{AccuracyRequest, CameraRequest};
use handeye_vision::{
    CalibrationFlags, CameraChoice, CameraFormat, CameraNotes, CornerRefinement, PictureCalibration, PictureError,
    PictureStation, PixelFitOptions, Rendering, Target, calibrate_detected, camera_from_pictures, camera_report,
    detect_run, picture_report, read_camera, simulate_pictures_with, write_camera,
};
use std::path::{Path, PathBuf};

fn failed(message: String) -> Failure {
    Failure { status: 1, message }
}

/// The stations of a station file with an `image` column, pictures found beside it.
fn picture_stations(source: &StationSource) -> Result<(ImageStationFile, Vec<PictureStation>), Failure> {
    handeye_request::picture_source(source)?;
    let read = handeye_vision::read_picture_source(source)?;
    for w in &read.0.joint_warnings {
        crate::progress::say(format_args!("handeye: warning: {w}"));
    }
    Ok(read)
}

/// The camera `solve --target` and `report --target` are given.
use crate::commands::picture_failure;

fn pictures_camera(pictures: &PictureArgs) -> Result<CameraChoice, Failure> {
    Ok(pictures.camera_request().choice()?)
}

/// Says on stderr when the board cannot tell its corner 0 from its last.
fn warn_if_symmetric(target: &Target) {
    if target.half_turn_symmetric() {
        crate::progress::say(format_args!(
            "handeye: warning: {target} looks the same turned half round (COLS + ROWS even): corner 0 is taken \
             as the one nearer each picture's top-left, which changes if the camera rolls past 90° between \
             pictures; a board with COLS + ROWS odd (9x6, 8x5) or a ChArUco board has no such doubt"
        ));
    }
}

/// Names the pictures that were skipped, on stderr.
fn report_skipped(file: &ImageStationFile, skipped: &[(usize, &handeye_vision::DetectError)]) {
    for (i, e) in skipped {
        crate::progress::say(format_args!(
            "handeye: {}:{}: image '{}' skipped: {e}",
            file.file,
            file.lines.get(*i).copied().unwrap_or(0),
            file.images[*i]
        ));
    }
}

/// `solve --target`.
#[allow(clippy::too_many_arguments)]
pub fn solve_pictures(
    source: &StationSource,
    setup: Setup,
    method: MethodChoice,
    options: &SolveOptions,
    format: Format,
    frames: &Frames,
    pixel: &PixelFitOptions,
    pictures: &PictureArgs,
    target: &Target,
    (limits, accuracy): (Option<handeye::SigmaLimits>, &AccuracyRequest),
    output: crate::commands::Output<'_>,
) -> Result<(), Failure> {
    crate::commands::refuse_all_with_one_transform(method, format)?;
    crate::commands::refuse_points_with_all(method, accuracy)?;
    let (file, stations) = picture_stations(source)?;
    let camera = pictures_camera(pictures)?;
    let refinement = pictures.refinement.refinement()?;
    warn_if_symmetric(target);
    let run = with_spinner("finding the board", || {
        detect_run(&stations, target, refinement, &camera)
    })
    .map_err(|e| picture_failure(&file, e))?;
    report_skipped(&file, &run.skipped());
    let solved = |method: Method| {
        let options = SolveOptions { method, ..*options };
        calibrate_detected(setup, &stations, target, run.clone(), &options, pixel)
    };
    let one = |method: Method| solved(method).map(|pc| crate::commands::spelled(picture_report(&pc, &stations)));
    let (text, warnings) = match method {
        MethodChoice::One(m) => {
            let pc = with_spinner("calibrating", || solved(m)).map_err(|e| picture_failure(&file, e))?;
            crate::commands::refuse_undetermined(&file.file, &pc.calibration, limits)?;
            let report = crate::commands::spelled(picture_report(&pc, &stations));
            let options = SolveOptions { method: m, ..*options };
            let report = with_spinner("cross-validating", || {
                with_picture_accuracy(report, &pc, &stations, target, &options, accuracy)
            })?;
            let text = crate::commands::render(&report, format, frames)?;
            (text, report.diagnostics.warnings)
        }
        MethodChoice::All => {
            let rows: Vec<(Method, Result<Report, PictureError>)> =
                with_spinner("calibrating with every method", || {
                    Method::ALL.iter().map(|&m| (m, one(m))).collect()
                });
            let comparison = Comparison::of_reports(rows);
            let Some(first) = comparison.first() else {
                return Err(failed(format!("{}: no method could solve the stations", file.file)));
            };
            let warnings = first.diagnostics.warnings.clone();
            (crate::commands::render_comparison(&comparison, format)?, warnings)
        }
    };
    crate::commands::publish(&text, &warnings, format, output)
}

/// A picture run's report with its accuracy sections: predictions at the working points, and each
/// station cross-validated at pose level, its corners' error in pixels too.
fn with_picture_accuracy(
    report: Report,
    pc: &PictureCalibration,
    stations: &[PictureStation],
    target: &Target,
    options: &SolveOptions,
    accuracy: &AccuracyRequest,
) -> Result<Report, handeye_request::RequestError> {
    let used = pc.run.used();
    let posed = pc.run.posed(stations);
    let camera = pc.camera();
    let px = |cv: &handeye::CrossValidation| handeye_vision::predicted_corner_rms(&pc.run, target, &camera, cv);
    let pictures = handeye_request::PictureAccuracy {
        corner_errors: &px,
        pose_covariance: pc.picture_pose_covariance(target),
    };
    handeye_request::with_accuracy(
        report,
        &pc.calibration,
        &posed,
        options,
        accuracy,
        &|i| handeye_io::by_row(used[i]),
        Some(&pictures),
    )
}

/// `detect`: the stations with their sensor poses filled in from the pictures.
pub fn detect(
    source: &StationSource,
    target: &Target,
    refinement: CornerRefinement,
    camera: &Path,
    out: &Path,
    corners: Option<&Path>,
    force: bool,
) -> Result<(), Failure> {
    if let Some(c) = corners
        && crate::files::same_file(c, out)
    {
        return Err(failed(format!(
            "--out and --corners name the same file {}",
            out.display()
        )));
    }
    for p in [Some(out), corners].into_iter().flatten() {
        refuse_overwrite(p, force)?;
    }
    let (file, stations) = picture_stations(source)?;
    let choice = CameraRequest {
        camera: Some(camera.to_path_buf()),
        ..CameraRequest::default()
    }
    .choice()?;
    warn_if_symmetric(target);
    let run = with_spinner("finding the board", || {
        detect_run(&stations, target, refinement, &choice)
    })
    .map_err(|e| picture_failure(&file, e))?;
    report_skipped(&file, &run.skipped());
    let detected = run.detected();
    // The pictures as seen from where the output is, so that it reads from there.
    let out_dir = out.parent().unwrap_or(Path::new(""));
    let images: Vec<String> = stations
        .iter()
        .map(|s| relative_to(&s.path, out_dir).display().to_string())
        .collect();
    let csv = picture_stations_csv(detected.iter().map(|(i, _, pose)| PictureRow {
        base_t_gripper: &stations[*i].base_t_gripper,
        sensor_t_target: Some(pose),
        image: &images[*i],
    }));
    let mut listed = vec![];
    for &(i, detection, _) in &detected {
        listed.push(CornersReport {
            station: handeye_io::by_row(i),
            image: stations[i].name.clone(),
            ids: detection.ids.clone(),
            pixels: detection.pixels.iter().map(|p| [p.x, p.y]).collect(),
        });
    }
    crate::files::write_file(out, csv.as_bytes(), force)?;
    if let Some(c) = corners {
        let text = handeye_io::to_json(&listed).map_err(anyhow::Error::from)?;
        crate::files::write_file(c, text.as_bytes(), force)?;
    }
    Ok(())
}

/// `camera`: intrinsics from pictures.
pub fn camera(
    images: &[PathBuf],
    target: &Target,
    refinement: CornerRefinement,
    out: &Path,
    format: CameraFormat,
    flags: CalibrationFlags,
    force: bool,
) -> Result<(), Failure> {
    refuse_overwrite(out, force)?;
    let names: Vec<String> = images.iter().map(|p| p.display().to_string()).collect();
    let cam = with_spinner("calibrating the camera", || {
        camera_from_pictures(images, &names, target, refinement, flags)
    })
    .map_err(|e| failed(e.to_string()))?;
    for (i, e) in &cam.skipped {
        crate::progress::say(format_args!("handeye: image '{}' skipped: {e}", names[*i]));
    }
    let views: Vec<(String, f64)> = cam
        .used
        .iter()
        .zip(&cam.calibration.view_rms)
        .map(|(&i, &r)| (names[i].clone(), r))
        .collect();
    let notes = CameraNotes {
        sigma: &cam.calibration.sigma,
        rms: cam.calibration.rms,
        views: &views,
    };
    let text = write_camera(&cam.calibration.camera, format, &notes);
    crate::files::write_file(out, text.as_bytes(), force)?;
    let c = &cam.calibration.camera;
    crate::progress::say(format_args!(
        "handeye: {} of {} images; RMS {:.3} px; fx {:.3} fy {:.3} cx {:.3} cy {:.3}; written to {}",
        cam.used.len(),
        images.len(),
        cam.calibration.rms,
        c.fx,
        c.fy,
        c.cx,
        c.cy,
        out.display()
    ));
    Ok(())
}

/// `simulate --images`: a run, its pictures, its stations (robot columns and `image`) and its truth.
/// With `plan` (`simulate --plan`), its robot poses are the stations, seen with its true X and
/// board pose; `config` then gives the setup, the robot noise and the seed.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    config: &SimulationConfig,
    plan: Option<(&[handeye::Transform], (handeye::Transform, handeye::Transform))>,
    dir: &Path,
    options: &SimulatedPictures,
    out: Option<&Path>,
    truth: Option<&Path>,
    force: bool,
) -> Result<(), Failure> {
    if let (Some(o), Some(t)) = (out, truth)
        && crate::files::same_file(o, t)
    {
        return Err(failed(format!("--out and --truth name the same file {}", o.display())));
    }
    for p in [out, truth].into_iter().flatten() {
        refuse_overwrite(p, force)?;
    }
    let camera = match &options.camera {
        Some(path) => read_camera(path).map_err(|e| failed(format!("{}: {e}", path.display())))?,
        None => handeye_vision::simulation_camera(),
    };
    let rendering = Rendering {
        blur_px: options.blur_px,
        noise_grey: options.image_noise,
    };
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    // Pictures are named from the station files' point of view: relative to the stations file's folder
    // when the folder of pictures is inside it, else as given.
    let base = out.and_then(Path::parent).filter(|p| !p.as_os_str().is_empty());
    let mut names = vec![];
    // Each picture is written as soon as it is drawn, through the writer every output uses (a link
    // is replaced, never followed), and dropped.
    let run = with_spinner("rendering", || {
        let each = |k: usize, picture: handeye_vision::Picture| {
            let path = dir.join(format!("station{:03}.png", k + 1));
            refuse_overwrite(&path, force).map_err(|e| e.to_string())?;
            let png = picture
                .to_png()
                .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
            crate::files::write_file(&path, &png, force).map_err(|e| format!("{e:#}"))?;
            let named = match base {
                Some(b) => path
                    .strip_prefix(b)
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|_| path.clone()),
                None => path.clone(),
            };
            names.push(named.display().to_string());
            Ok(())
        };
        match plan {
            Some((poses, truth)) => handeye_vision::simulate_plan_pictures(
                config.setup,
                poses,
                truth,
                &camera,
                &options.target,
                &rendering,
                (config.noise.robot_rot, config.noise.robot_trans, config.seed),
                each,
            ),
            None => simulate_pictures_with(config, &camera, &options.target, &rendering, each),
        }
    })
    .map_err(anyhow::Error::from)?;
    if !run.left_out.is_empty() && plan.is_some() {
        let rows: Vec<String> = run.left_out.iter().map(|i| (i + 1).to_string()).collect();
        crate::progress::say(format_args!(
            "handeye: warning: station(s) {} of the plan do not show the whole board with this X and board pose, and were left out",
            rows.join(", ")
        ));
    } else if !run.left_out.is_empty() {
        let asked = run.left_out.len() + run.simulation.stations.len();
        crate::progress::say(format_args!(
            "handeye: warning: {} of the {asked} stations asked for could not be aimed so that the whole board is in view, and were left \
             out: {} pictures written, and the stations file and truth list those {}",
            run.left_out.len(),
            run.simulation.stations.len(),
            run.simulation.stations.len()
        ));
    }
    let csv = picture_stations_csv(run.simulation.stations.iter().zip(&names).map(|(s, image)| PictureRow {
        base_t_gripper: &s.base_T_gripper,
        sensor_t_target: None,
        image,
    }));
    match out {
        Some(p) => crate::files::write_file(p, csv.as_bytes(), force)?,
        None => write_stdout(&csv)?,
    }
    if let Some(p) = truth {
        let truth = TruthReport {
            camera: Some(CameraReport {
                source: CameraSource::Simulated,
                ..camera_report(&camera, None)
            }),
            rendering: Some(RenderingReport {
                target: options.target.to_string(),
                blur_px: options.blur_px,
                image_noise: options.image_noise,
            }),
            ..TruthReport::new(
                &SimulationConfig {
                    stations: run.simulation.stations.len(),
                    ..*config
                },
                &run.simulation,
            )
        };
        let doc = handeye_io::to_json(&truth).map_err(anyhow::Error::from)?;
        crate::files::write_file(p, doc.as_bytes(), force)?;
    }
    Ok(())
}

/// `report --target`: the page, with every picture's RMS and the worst pictures drawn.
pub fn report(
    source: &StationSource,
    setup: Setup,
    (html, force): (&Path, bool),
    pictures: &PictureArgs,
    target: &Target,
    options: &SolveOptions,
    (limits, accuracy): (Option<handeye::SigmaLimits>, &AccuracyRequest),
) -> Result<(), Failure> {
    refuse_overwrite(html, force)?;
    let (file, stations) = picture_stations(source)?;
    let camera = pictures_camera(pictures)?;
    let refinement = pictures.refinement.refinement()?;
    let pixel = pictures.pixel_options(None)?;
    let (page, refusal) = with_spinner("building the report", || -> Result<_, Failure> {
        warn_if_symmetric(target);
        let run = detect_run(&stations, target, refinement, &camera).map_err(|e| picture_failure(&file, e))?;
        let mut parts = handeye_vision::picture_page(setup, &stations, target, run, options, &pixel)
            .map_err(|e| picture_failure(&file, e))?;
        parts.report = crate::commands::spelled(parts.report);
        parts.check = crate::commands::spelled_check(parts.check);
        let refusal = crate::commands::undetermined(
            &file.file,
            &parts.calibration.calibration,
            limits,
            crate::commands::UNDETERMINED_PAGE,
        );
        if refusal.is_none() {
            parts.report =
                with_picture_accuracy(parts.report, &parts.calibration, &stations, target, options, accuracy)?;
        }
        let (report, comparison, check, figures) = (&parts.report, &parts.comparison, &parts.check, &parts.figures);
        let (parent, child) = handeye_io::default_frames(setup, source.robot_frames().as_ref(), true);
        let frames = handeye_io::Frames {
            parent: &parent,
            child: &child,
            body: None,
        };
        let page = match &refusal {
            Some((why, _)) => {
                handeye_io::html_page_undetermined(&file.file, report, comparison, check, figures, &frames, why)
            }
            None => handeye_io::html_page(&file.file, report, comparison, check, figures, &frames),
        };
        Ok((page, refusal.map(|(_, failure)| failure)))
    })?;
    crate::files::write_file(html, page.as_bytes(), force)?;
    refusal.map_or(Ok(()), Err)
}

/// `board`: the sheet of `target`, in the format `out`'s extension names.
pub fn board(target: &Target, out: &Path, force: bool) -> Result<(), Failure> {
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if !matches!(ext.as_str(), "svg" | "pdf" | "png") {
        return Err(crate::commands::usage(&format!(
            "--out {}: name a .svg, .pdf or .png file",
            out.display()
        )));
    }
    crate::files::refuse_overwrite(out, force)?;
    let sheet = handeye_vision::sheet(target);
    let bytes = match ext.as_str() {
        "svg" => handeye_vision::sheet_svg(&sheet).into_bytes(),
        "pdf" => handeye_vision::sheet_pdf(&sheet),
        _ => handeye_vision::sheet_png(&sheet).map_err(|e| failed(format!("{}: {e}", out.display())))?,
    };
    crate::files::write_file(out, &bytes, force)?;
    Ok(())
}

/// `path` relative to the folder `dir` (both as absolute paths), or absolute when they share no
/// root.
fn relative_to(path: &Path, dir: &Path) -> PathBuf {
    let (Ok(path), Ok(dir)) = (std::path::absolute(path), std::path::absolute(dir)) else {
        return path.to_path_buf();
    };
    let (p, d): (Vec<_>, Vec<_>) = (path.components().collect(), dir.components().collect());
    let common = p.iter().zip(&d).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return path;
    }
    let mut out = PathBuf::new();
    for _ in common..d.len() {
        out.push("..");
    }
    for c in &p[common..] {
        out.push(c);
    }
    out
}
