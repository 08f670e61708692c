//! The commands: read through `handeye-io`, compute with `handeye`, write through `handeye-io`.

use crate::args::{CheckFormat, Flags, Format, MethodChoice};
use crate::files::{refuse_overwrite, write_file};
use crate::progress::with_spinner;
use anyhow::{Context, bail};
use handeye::{
    Calibration, HandEyeError, Setup, SigmaLimits, SimulationConfig, SolveOptions, calibrate, calibrate_all,
};
use handeye_io::{
    CheckReport, Comparison, Fix, Frames, InputError, LinkRole, Report, StationFile, StationSource, TruthReport,
    WarningReport,
};
use handeye_request::{AccuracyRequest, ErrorClass, RequestError, class_of_input};
use std::io::Write;
use std::path::Path;

/// Exit status when the data do not determine X (parallel motion axes, no rotation, too few
/// stations, a σ beyond the limits).
const EXIT_NOT_UNIQUE: u8 = 3;
/// Exit status for bad input or any other failure.
const EXIT_FAILURE: u8 = 1;
/// Exit status for a command line that cannot be carried out (as clap uses for its own errors).
pub const EXIT_USAGE: u8 = 2;

/// The exit status of each class of error (the request layer classifies them).
pub(crate) fn exit_status(class: ErrorClass) -> u8 {
    match class {
        ErrorClass::Usage => EXIT_USAGE,
        ErrorClass::Undetermined => EXIT_NOT_UNIQUE,
        _ => EXIT_FAILURE,
    }
}

/// A failure with the exit status it deserves.
pub struct Failure {
    pub status: u8,
    pub message: String,
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure {
            status: EXIT_FAILURE,
            message: format!("{e:#}"),
        }
    }
}

/// The options that apply a fix, as the command line spells them.
pub(crate) fn flags_for(fix: Option<Fix>) -> &'static str {
    match fix {
        Some(Fix::NameLink(LinkRole::Base)) => " (--base-link)",
        Some(Fix::NameLink(LinkRole::Tip)) => " (--tip-link)",
        Some(Fix::AnglesInDegrees) => " (--angles deg)",
        Some(Fix::KnownAlongAxis) => {
            " (--target-height M or --sensor-offset M; --allow-undetermined answers with the target at 0 along k, marked free)"
        }
        Some(Fix::KnownPosition) => {
            " (--target-position \"X Y Z\" or --sensor-position \"X Y Z\"; --allow-undetermined answers with the target at the origin, marked free)"
        }
        _ => "",
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        // The library names what to set; the command names its option.
        Failure {
            status: exit_status(class_of_input(&e)),
            message: format!("{e}{}", flags_for(e.fix())),
        }
    }
}

impl From<RequestError> for Failure {
    fn from(e: RequestError) -> Self {
        Failure {
            status: exit_status(e.class()),
            message: e.message(&Flags),
        }
    }
}

pub(crate) fn usage(message: &str) -> Failure {
    Failure {
        status: EXIT_USAGE,
        message: message.into(),
    }
}

/// A calibration's refusal at the file and line it concerns.
fn refused(data: &StationFile) -> impl Fn(HandEyeError) -> Failure + '_ {
    |e| Failure::from(data.locate(e))
}

/// ROS 2 and URDF publish one transform, so they do not go with `--method all`.
pub fn refuse_all_with_one_transform(method: MethodChoice, format: Format) -> Result<(), Failure> {
    if matches!(method, MethodChoice::All) && matches!(format, Format::Ros2 | Format::Urdf) {
        return Err(usage(
            "--format ros2 and urdf publish one transform: pick one --method, not all",
        ));
    }
    Ok(())
}

/// Refuses an answer the data of `file` do not determine within `limits` (exit 3, no transform
/// printed).
pub(crate) fn refuse_undetermined(file: &str, cal: &Calibration, limits: Option<SigmaLimits>) -> Result<(), Failure> {
    match undetermined(file, cal, limits, "No transform is printed") {
        Some((_, failure)) => Err(failure),
        None => Ok(()),
    }
}

/// Why the data of `file` do not determine `cal` within `limits`, and the refusal (exit 3) that
/// says so, its message starting with `what_happens`; `None` when they do, or no limits apply.
pub(crate) fn undetermined(
    file: &str,
    cal: &Calibration,
    limits: Option<SigmaLimits>,
    what_happens: &str,
) -> Option<(String, Failure)> {
    let u = limits.and_then(|l| cal.undetermined(&l))?;
    let why = HandEyeError::Undetermined(u).to_string();
    // What else the answer showed often names the cause (the other setup fitting far better, say).
    let report = spelled(Report::new(cal));
    let also: String = report
        .diagnostics
        .warnings
        .iter()
        .map(|w| format!("\nhandeye: warning: {}", w.message))
        .collect();
    let failure = Failure {
        status: EXIT_NOT_UNIQUE,
        message: format!(
            "{file}: {why}. {what_happens} (--allow-undetermined prints it, with its σ; --max-rot-sigma-deg and \
             --max-trans-sigma-mm set the limits){also}"
        ),
    };
    Some((why, failure))
}

pub fn solve(
    source: &StationSource,
    setup: Setup,
    method: MethodChoice,
    options: &SolveOptions,
    (format, output): (Format, Output<'_>),
    frames: &Frames,
    (limits, accuracy): (Option<SigmaLimits>, &AccuracyRequest),
) -> Result<(), Failure> {
    refuse_all_with_one_transform(method, format)?;
    refuse_points_with_all(method, accuracy)?;
    let data = read(source)?;
    let (text, warnings) = match method {
        MethodChoice::One(method) => {
            let options = SolveOptions { method, ..*options };
            let cal =
                with_spinner("calibrating", || calibrate(&data.stations, setup, &options)).map_err(refused(&data))?;
            refuse_undetermined(&data.file, &cal, limits)?;
            let report = with_spinner("cross-validating", || {
                handeye_request::with_accuracy(
                    spelled(Report::new(&cal)),
                    &cal,
                    &data.stations,
                    &options,
                    accuracy,
                    &handeye_io::by_row,
                    None,
                )
            })?;
            (render(&report, format, frames)?, report.diagnostics.warnings)
        }
        MethodChoice::All => {
            let rows = with_spinner("calibrating with every method", || {
                calibrate_all(&data.stations, setup, options)
            })
            .map_err(refused(&data))?;
            if let Some((_, Ok(cal))) = rows.first() {
                refuse_undetermined(&data.file, cal, limits)?;
            }
            // Each row as the method alone gives it, its prediction at the board too (the
            // cross-validation of every method would cost a solve per station each; working points
            // are refused with all).
            let predicted = AccuracyRequest::default();
            let reports = rows
                .iter()
                .map(|(m, r)| {
                    let report = r.as_ref().map_err(Clone::clone).map(|cal| {
                        let options = SolveOptions { method: *m, ..*options };
                        let report = Report::new(cal);
                        handeye_request::with_accuracy(
                            report.clone(),
                            cal,
                            &data.stations,
                            &options,
                            &predicted,
                            &handeye_io::by_row,
                            None,
                        )
                        // Without working points nothing is refused.
                        .unwrap_or(report)
                    });
                    (*m, report)
                })
                .collect();
            let comparison = Comparison::of_reports(reports);
            let warnings = comparison
                .first()
                .map(|r| r.diagnostics.warnings.clone())
                .unwrap_or_default();
            (render_comparison(&comparison, format)?, warnings)
        }
    };
    publish(&text, &warnings, format, output)
}

/// Working points are predicted from one answer's covariance, not from a table of methods.
pub fn refuse_points_with_all(method: MethodChoice, accuracy: &AccuracyRequest) -> Result<(), Failure> {
    if matches!(method, MethodChoice::All) && !accuracy.points.is_empty() {
        return Err(usage(
            "--at predicts from one answer: pick one --method (ml gives the covariance), not all",
        ));
    }
    Ok(())
}

/// `--method all` in the chosen format (ROS 2 and URDF, which publish one transform, get the table).
pub fn render_comparison(comparison: &Comparison, format: Format) -> Result<String, Failure> {
    Ok(match format {
        Format::Json => handeye_io::to_json(comparison).map_err(anyhow::Error::from)?,
        Format::Yaml => handeye_io::to_yaml(comparison).map_err(anyhow::Error::from)?,
        Format::Text | Format::Ros2 | Format::Urdf => handeye_io::comparison_text(comparison),
    })
}

/// Where a solve's output goes: a file (and whether it may be replaced), or stdout.
pub type Output<'a> = (Option<&'a Path>, bool);

/// A solve's output on stdout (or in its file), and its warnings on stderr unless the text already
/// shows them.
pub fn publish(
    text: &str,
    warnings: &[WarningReport],
    format: Format,
    (out, force): Output<'_>,
) -> Result<(), Failure> {
    match out {
        Some(path) => write_file(path, handeye_io::printable(text).as_bytes(), force)?,
        None => write_stdout(text)?,
    }
    if !matches!(format, Format::Text) {
        for w in warnings {
            crate::progress::say(format_args!("handeye: warning: {}", w.message));
        }
    }
    Ok(())
}

/// One report in a format.
pub(crate) fn render(report: &Report, format: Format, frames: &Frames) -> Result<String, Failure> {
    Ok(match format {
        Format::Json => handeye_io::to_json(report).map_err(anyhow::Error::from)?,
        Format::Yaml => handeye_io::to_yaml(report).map_err(anyhow::Error::from)?,
        Format::Text => handeye_io::solve_text(report),
        Format::Ros2 => handeye_io::ros2(report, frames),
        Format::Urdf => handeye_io::urdf(report, frames),
    })
}

pub fn report(
    source: &StationSource,
    setup: Setup,
    (html, force): (&Path, bool),
    options: &SolveOptions,
    (limits, accuracy): (Option<SigmaLimits>, &AccuracyRequest),
) -> Result<(), Failure> {
    refuse_overwrite(html, force)?;
    let data = read(source)?;
    let (page, refusal) = with_spinner("building the report", || -> Result<_, Failure> {
        // The page shows every method, and its result is the default method's. Motions that leave
        // part of X free with nothing known to fix it still get their page: the diagnosis, and no
        // transform (the answer is computed with the free part held, to draw the rest).
        let (rows, free) = match calibrate_all(&data.stations, setup, options) {
            Err(e) if handeye_io::Fix::for_calibration(&e).is_some() => {
                let held = SolveOptions {
                    allow_undetermined: true,
                    ..*options
                };
                let why = e.to_string();
                let failure = refused(&data)(e);
                let rows = calibrate_all(&data.stations, setup, &held).map_err(refused(&data))?;
                (rows, Some((why, failure)))
            }
            rows => (rows.map_err(refused(&data))?, None),
        };
        // calibrate_all has a row for every method; were the default's missing, it gave no start.
        let missing = || HandEyeError::MethodFailed {
            method: SolveOptions::default().method,
            source: handeye::SolverError::NoStart,
        };
        let cal = handeye::default_row(&rows)
            .ok_or_else(missing)
            .map_err(refused(&data))?
            .as_ref()
            .map_err(|e| refused(&data)(e.clone()))?;
        let refusal = match free {
            Some((why, failure)) => Some((
                why,
                Failure {
                    message: format!("{}. {UNDETERMINED_PAGE}", failure.message),
                    ..failure
                },
            )),
            None => undetermined(&data.file, cal, limits, UNDETERMINED_PAGE),
        };
        let default = spelled(Report::new(cal));
        let default = match refusal {
            Some(_) => default,
            None => handeye_request::with_accuracy(
                default,
                cal,
                &data.stations,
                options,
                accuracy,
                &handeye_io::by_row,
                None,
            )?,
        };
        let check = spelled_check(CheckReport::new(
            &handeye_io::diagnose_source(source, &data.stations, setup),
            setup,
        ));
        let comparison = Comparison::new(&rows);
        let (parent, child) = handeye_io::default_frames(setup, source.robot_frames().as_ref(), false);
        let frames = Frames {
            parent: &parent,
            child: &child,
            body: None,
        };
        let page = match &refusal {
            Some((why, _)) => {
                handeye_io::html_page_undetermined(&data.file, &default, &comparison, &check, &[], &frames, why)
            }
            None => handeye_io::html_page(&data.file, &default, &comparison, &check, &[], &frames),
        };
        Ok((page, refusal.map(|(_, failure)| failure)))
    })?;
    write_file(html, page.as_bytes(), force)?;
    refusal.map_or(Ok(()), Err)
}

/// A report with its fixes spelled as flags.
pub(crate) fn spelled(report: Report) -> Report {
    handeye_request::spelled(report, &Flags)
}

/// A diagnosis with its fixes spelled as flags.
pub(crate) fn spelled_check(report: CheckReport) -> CheckReport {
    handeye_request::spelled_check(report, &Flags)
}

/// What `report` does with an answer the data do not determine.
pub(crate) const UNDETERMINED_PAGE: &str = "The page is written with the diagnosis and no transform";

pub fn check(source: &StationSource, setup: Setup, format: CheckFormat) -> Result<(), Failure> {
    let data = read(source)?;
    let diagnosis = with_spinner("checking", || {
        handeye_io::diagnose_source(source, &data.stations, setup)
    });
    let report = spelled_check(CheckReport::new(&diagnosis, setup));
    let text = match format {
        CheckFormat::Json => handeye_io::to_json(&report).map_err(anyhow::Error::from)?,
        CheckFormat::Yaml => handeye_io::to_yaml(&report).map_err(anyhow::Error::from)?,
        CheckFormat::Text => handeye_io::check_text(&report),
    };
    write_stdout(&text)?;
    Ok(())
}

pub fn simulate(
    config: &SimulationConfig,
    out: Option<&Path>,
    truth: Option<&Path>,
    force: bool,
) -> anyhow::Result<()> {
    if let (Some(o), Some(t)) = (out, truth)
        && crate::files::same_file(o, t)
    {
        bail!("--out and --truth name the same file {}", o.display());
    }
    for p in [out, truth].into_iter().flatten() {
        refuse_overwrite(p, force)?;
    }
    let sim = handeye::simulate(config)?;
    let csv = handeye_io::stations_csv(&sim.stations);
    match out {
        Some(p) => write_file(p, csv.as_bytes(), force)?,
        None => write_stdout(&csv)?,
    }
    if let Some(p) = truth {
        let doc = handeye_io::to_json(&TruthReport::new(config, &sim))?;
        write_file(p, doc.as_bytes(), force)?;
    }
    Ok(())
}

/// The stations of `source`, its joints' limit warnings said on stderr.
pub(crate) fn read(source: &StationSource) -> Result<StationFile, InputError> {
    let data = source.read()?;
    for w in &data.joint_warnings {
        crate::progress::say(format_args!("handeye: warning: {w}"));
    }
    Ok(data)
}

/// `fk`: `base_T_gripper` from the joints of `source`, as the robot columns of a station file, with
/// the sensor columns when the file has them.
pub fn fk(
    source: &StationSource,
    (format, millimetres): (handeye_io::RobotFormat, bool),
    out: Option<&Path>,
    force: bool,
) -> Result<(), Failure> {
    if let Some(p) = out {
        refuse_overwrite(p, force)?;
    }
    let Some(joints) = &source.joints else {
        return Err(usage("fk needs --kinematics or --robot-model"));
    };
    let read = handeye_io::read_joint_file_with_any_sensor(source, joints)?;
    for w in read.limit_warnings() {
        crate::progress::say(format_args!("handeye: warning: {w}"));
    }
    let with_sensor = read.sensor.iter().all(Option::is_some) && !read.sensor.is_empty();
    let csv = match format {
        handeye_io::RobotFormat::Quaternion if with_sensor => handeye_io::stations_csv(&read.stations()),
        handeye_io::RobotFormat::Quaternion => handeye_io::robot_poses_csv(&read.robot_poses()),
        format => {
            let sensor: Vec<handeye::Transform> = read.sensor.iter().flatten().copied().collect();
            handeye_io::robot_format_csv(
                format,
                millimetres,
                &read.robot_poses(),
                with_sensor.then_some(sensor.as_slice()),
            )
        }
    };
    match out {
        Some(p) => write_file(p, csv.as_bytes(), force)?,
        None => write_stdout(&csv)?,
    }
    Ok(())
}

pub(crate) fn write_stdout(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out
        .write_all(handeye_io::printable(text).as_bytes())
        .and_then(|_| out.flush())
    {
        // The reader stopped reading (`| head`): what it wanted, it has.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.context("writing to stdout"),
    }
}

/// A refusal of the pictures, at the file and line it concerns.
pub(crate) fn picture_failure(file: &handeye_io::ImageStationFile, e: handeye_vision::PictureError) -> Failure {
    Failure {
        status: exit_status(handeye_request::class_of_pictures(&e)),
        message: format!("{}{}", e.located(file), flags_for(e.fix())),
    }
}
