//! What the report page of a run from pictures shows: every method side by side on the same
//! detections, the diagnosis of the answer shown, and the worst pictures with their corners drawn
//! (detected, and where the answer puts them). The front ends decide what to do with an answer the
//! data do not determine, and write the page.

use crate::handeye_fit::PixelFitOptions;
use crate::overlay::overlay_data_uri;
use crate::picture::Picture;
use crate::pipeline::{
    DetectedRun, PictureCalibration, PictureError, PictureStation, calibrate_detected, picture_report,
};
use crate::target::Target;
use handeye::{Diagnosis, Finding, FindingKind, Method, Setup, SolveOptions, diagnose};
use handeye_io::{CheckReport, Comparison, Figure, Report, by_row};

/// How many of the worst pictures the page draws.
pub const WORST_SHOWN: usize = 3;

/// The parts of a picture run's report page.
#[derive(Debug, Clone)]
pub struct PicturePage {
    /// The default method's calibration (the page's answer).
    pub calibration: PictureCalibration,
    /// Its report.
    pub report: Report,
    /// Every method side by side, each held to the default method's motion budget.
    pub comparison: Comparison,
    /// The diagnosis of the answer shown (outliers as the pixel-level fit left them out), numbered as
    /// the file's stations.
    pub check: CheckReport,
    /// The [`WORST_SHOWN`] pictures of the largest reprojection error, drawn.
    pub figures: Vec<Figure>,
}

/// The diagnosis of the answer the page shows: the robot's data and the coverage as the pictures
/// pose the stations, but the stations that disagree as the pixel-level fit found them (the
/// per-picture poses, noisy along each optical axis, would name others than the fit leaves out).
fn pictures_diagnosis(run: &DetectedRun, stations: &[PictureStation], setup: Setup, report: &Report) -> Diagnosis {
    let mut diagnosis = diagnose(&run.posed(stations), setup);
    diagnosis.findings.retain(|f| f.kind() != FindingKind::OutlierStations);
    let used = run.used();
    let left_out: Vec<usize> = report
        .images
        .iter()
        .flatten()
        .filter(|im| im.outlier)
        .filter_map(|im| used.iter().position(|&u| u + 1 == im.station))
        .collect();
    if !left_out.is_empty() {
        diagnosis.findings.push(Finding::OutlierStations { stations: left_out });
    }
    diagnosis
}

/// The page of `run`: every method solved on its detections, the default one first.
pub fn picture_page(
    setup: Setup,
    stations: &[PictureStation],
    target: &Target,
    run: DetectedRun,
    budget: &SolveOptions,
    pixel: &PixelFitOptions,
) -> Result<PicturePage, PictureError> {
    let used = run.used();
    let solve = |method: Method| {
        calibrate_detected(
            setup,
            stations,
            target,
            run.clone(),
            &SolveOptions { method, ..*budget },
            pixel,
        )
    };
    let default = solve(budget.method)?;
    let report = picture_report(&default, stations);
    let rows: Vec<(Method, Result<Report, PictureError>)> = Method::ALL
        .iter()
        .map(|&m| match m {
            m if m == budget.method => (m, Ok(report.clone())),
            _ => (m, solve(m).map(|pc| picture_report(&pc, stations))),
        })
        .collect();
    let check = CheckReport::numbered(&pictures_diagnosis(&run, stations, setup, &report), setup, &|i| {
        by_row(used[i])
    });
    let mut worst: Vec<(usize, f64)> = report
        .images
        .iter()
        .flatten()
        .filter_map(|im| im.reprojection_rms_px.map(|r| (im.station - 1, r)))
        .collect();
    worst.sort_by(|a, b| b.1.total_cmp(&a.1));
    let figures: Vec<Figure> = worst
        .iter()
        .take(WORST_SHOWN)
        .filter_map(|&(i, rms)| {
            let picture = Picture::open(&stations[i].path).ok()?;
            let (_, detection, _) = default.run.detected().into_iter().find(|d| d.0 == i)?;
            let reprojected = default.reprojected(setup, stations, target, i)?;
            Some(Figure {
                caption: format!(
                    "station {}, {}: {rms:.3} px RMS (green: detected corners, red: where the answer puts them)",
                    by_row(i),
                    stations[i].name
                ),
                data_uri: overlay_data_uri(&picture, &detection.pixels, &reprojected)?,
            })
        })
        .collect();
    Ok(PicturePage {
        calibration: default,
        report,
        comparison: Comparison::of_reports(rows),
        check,
        figures,
    })
}
