//! `handeye report`: one self-contained HTML page (inline SVG and CSS, no script, no network) with the
//! result and its uncertainty, per-station residual bars with outliers marked (histograms and a sample
//! beyond 10,000 stations), the motion rotation
//! axes (their spread is Theorem 4's uniqueness condition), the methods side by side, and the diagnosis.

use super::model::{
    CheckReport, Comparison, ImageReport, Outcome, Report, StationReport, TransformReport, UncertaintyReport,
};
use super::ros::Frames;
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

// `write!` into a String cannot fail; its Result is dropped in one place.
macro_rules! put {
    ($out:expr, $($arg:tt)*) => {
        let _ = write!($out, $($arg)*);
    };
}

fn transform_rows(out: &mut String, name: &str, t: &TransformReport, sigma: Option<&UncertaintyReport>) {
    let (p, q) = (t.translation, t.quaternion);
    put!(
        out,
        "<tr><th>{}</th><td>{:.6}</td><td>{:.6}</td><td>{:.6}</td>",
        esc(name),
        p[0],
        p[1],
        p[2]
    );
    put!(
        out,
        "<td>{:.6}</td><td>{:.6}</td><td>{:.6}</td><td>{:.6}</td>",
        q.w,
        q.x,
        q.y,
        q.z
    );
    match sigma {
        Some(u) => {
            let (st, sr) = (u.translation_mm_1sigma, u.rotation_deg_1sigma);
            put!(
                out,
                "<td>±{:.3} / ±{:.3} / ±{:.3} mm<br>±{:.4} / ±{:.4} / ±{:.4}°</td></tr>",
                st[0],
                st[1],
                st[2],
                sr[0],
                sr[1],
                sr[2]
            );
        }
        None => out.push_str("<td>–</td></tr>"),
    }
}

/// Beyond this many stations the page shows histograms and a sample, not one bar each: a bar is
/// 200 bytes, and a million stations made a 227 MB page.
pub const MAX_STATION_BARS: usize = 10_000;
/// Stations in the sample shown beyond [`MAX_STATION_BARS`] (every outlier among them, up to half).
const SAMPLED_BARS: usize = 2_000;
/// Bins of the residual histograms.
const HISTOGRAM_BINS: usize = 40;

/// The residual section's figures: a bar per station, or beyond [`MAX_STATION_BARS`] a histogram
/// of each residual over all stations and bars for a sample of them, outliers first.
fn residual_figures(report: &Report) -> String {
    let stations = &report.residuals.stations;
    if stations.len() <= MAX_STATION_BARS {
        return residual_svg(report, stations);
    }
    let outliers: Vec<StationReport> = stations
        .iter()
        .filter(|s| report.is_outlier(s.station))
        .take(SAMPLED_BARS / 2)
        .copied()
        .collect();
    let step = stations.len().div_ceil(SAMPLED_BARS - outliers.len()).max(1);
    let mut sample: Vec<StationReport> = stations
        .iter()
        .step_by(step)
        .filter(|s| !report.is_outlier(s.station))
        .copied()
        .chain(outliers)
        .collect();
    sample.sort_by_key(|s| s.station);
    let mut out = String::new();
    for (label, values, unit) in residual_series(stations) {
        out.push_str(&histogram_svg(label, &values, unit));
    }
    put!(
        out,
        "<p>{} stations: the histograms above count them all; the bars below show {} of them, every {step}th \
         and the outliers.</p>",
        stations.len(),
        sample.len()
    );
    out + &residual_svg(report, &sample)
}

/// The two residuals of each station: name, values, unit.
fn residual_series(stations: &[StationReport]) -> [(&'static str, Vec<f64>, &'static str); 2] {
    [
        ("rotation", stations.iter().map(|s| s.rotation_deg).collect(), "°"),
        ("translation", stations.iter().map(|s| s.translation_mm).collect(), "mm"),
    ]
}

/// How many of `values` fall in each of [`HISTOGRAM_BINS`] equal bins from 0 to their largest.
fn histogram_svg(label: &str, values: &[f64], unit: &str) -> String {
    let max = values.iter().copied().fold(0.0, f64::max).max(1e-12);
    let mut counts = [0usize; HISTOGRAM_BINS];
    for v in values {
        let k = ((v / max) * HISTOGRAM_BINS as f64) as usize;
        counts[k.min(HISTOGRAM_BINS - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let (w, h, pad) = (760.0, 140.0, 30.0);
    let bin = (w - 2.0 * pad) / HISTOGRAM_BINS as f64;
    let mut svg = String::new();
    put!(
        svg,
        "<svg class=\"bars\" viewBox=\"0 0 {w} {}\" width=\"{w}\" height=\"{}\" role=\"img\" aria-label=\"{label} residual histogram\">\
         <text x=\"{pad}\" y=\"14\">{label} residual: stations per bin of {:.3} {unit} (max {max:.3} {unit})</text>",
        h + 30.0,
        h + 30.0,
        max / HISTOGRAM_BINS as f64
    );
    for (k, &c) in counts.iter().enumerate() {
        let bh = c as f64 / top * (h - 30.0);
        let (lo, hi) = (
            max * k as f64 / HISTOGRAM_BINS as f64,
            max * (k + 1) as f64 / HISTOGRAM_BINS as f64,
        );
        put!(
            svg,
            "<rect class=\"ok\" x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{bh:.2}\"><title>{c} stations from {lo:.4} to {hi:.4} {unit}</title></rect>",
            pad + k as f64 * bin,
            h - bh,
            bin * 0.9
        );
    }
    svg.push_str("</svg>");
    svg
}

/// One bar: its label under the axis, its value, whether it is an outlier, and its tooltip.
struct Bar {
    label: String,
    value: f64,
    outlier: bool,
    title: String,
}

/// A bar chart with a value axis (0, half and the largest value, in `unit`) and the bars' labels
/// under them, as many as fit (every k-th when they do not all), so that a bar can be named
/// without hovering over it.
fn bars_svg(id: &str, title: &str, bars: &[Bar], unit: &str) -> String {
    let n = bars.len().max(1) as f64;
    let (w, h, left, right, top) = (760.0, 170.0, 56.0, 10.0, 24.0);
    let base = h - 30.0;
    let bar = (w - left - right) / n;
    let max = bars.iter().map(|b| b.value).fold(0.0, f64::max).max(1e-12);
    let mut svg = String::new();
    let id = if id.is_empty() {
        String::new()
    } else {
        format!(" id=\"{id}\"")
    };
    put!(
        svg,
        "<svg class=\"bars\"{id} viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" role=\"img\" aria-label=\"{}\">",
        esc(title)
    );
    put!(svg, "<text x=\"{left}\" y=\"14\">{} [{unit}]</text>", esc(title));
    for (i, b) in bars.iter().enumerate() {
        let bh = (b.value / max) * (base - top);
        put!(
            svg,
            "<rect class=\"{}\" x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{bh:.2}\"><title>{}</title></rect>",
            if b.outlier { "outlier" } else { "ok" },
            left + i as f64 * bar,
            base - bh,
            (bar * 0.8).max(0.5),
            esc(&b.title)
        );
    }
    // The value axis.
    put!(
        svg,
        "<line x1=\"{left}\" y1=\"{top}\" x2=\"{left}\" y2=\"{base}\" stroke=\"#444\"/>\
         <line x1=\"{left}\" y1=\"{base}\" x2=\"{}\" y2=\"{base}\" stroke=\"#444\"/>",
        w - right
    );
    for f in [0.0, 0.5, 1.0] {
        let y = base - f * (base - top);
        put!(
            svg,
            "<text class=\"tick\" x=\"{}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"10\">{}</text>",
            left - 4.0,
            y + 3.0,
            tick(f * max)
        );
    }
    // Labels: every k-th, k so that they are at least 24 px apart.
    let every = (24.0 / bar).ceil().max(1.0) as usize;
    for (i, b) in bars.iter().enumerate().filter(|(i, _)| i % every == 0) {
        put!(
            svg,
            "<text class=\"label\" x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\" font-size=\"10\">{}</text>",
            left + (i as f64 + 0.4) * bar,
            base + 12.0,
            esc(&b.label)
        );
    }
    put!(
        svg,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"10\">station</text></svg>",
        left + (w - left - right) / 2.0,
        h - 4.0
    );
    svg
}

/// An axis value, to three significant figures.
fn tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

/// Bars of each station's rotation and translation residual; outliers in red.
fn residual_svg(report: &Report, stations: &[StationReport]) -> String {
    let mut svg = String::new();
    for (label, values, unit) in residual_series(stations) {
        let bars: Vec<Bar> = stations
            .iter()
            .zip(&values)
            .map(|(s, &v)| {
                let outlier = report.is_outlier(s.station);
                Bar {
                    label: s.station.to_string(),
                    value: v,
                    outlier,
                    title: format!(
                        "station {}: {v:.4} {unit}{}",
                        s.station,
                        if outlier { " (outlier)" } else { "" }
                    ),
                }
            })
            .collect();
        svg.push_str(&bars_svg("", &format!("{label} residual per station"), &bars, unit));
    }
    svg
}

/// The motion rotation axes k_A as points of the upper hemisphere (antipodal axes are the same line),
/// in an equal-area azimuthal projection: a tight cluster means nearly parallel axes.
fn axes_svg(axes: &[[f64; 3]], frame: &str) -> String {
    let (size, r) = (320.0, 140.0);
    let caption = format!("<p>Each dot is one motion's rotation axis in the {frame} frame, z up, seen from above.</p>");
    let c = size / 2.0;
    let mut svg = format!(
        "<svg class=\"axes\" viewBox=\"0 0 {size} {size}\" width=\"{size}\" height=\"{size}\" role=\"img\" aria-label=\"motion rotation axes\">\
         <circle cx=\"{c}\" cy=\"{c}\" r=\"{r}\" fill=\"none\" stroke=\"#888\"/>\
         <line x1=\"{}\" y1=\"{c}\" x2=\"{}\" y2=\"{c}\" stroke=\"#ccc\"/><line x1=\"{c}\" y1=\"{}\" x2=\"{c}\" y2=\"{}\" stroke=\"#ccc\"/>\
         <text x=\"{}\" y=\"{}\">x</text><text x=\"{}\" y=\"{}\">y</text>",
        c - r,
        c + r,
        c - r,
        c + r,
        c + r + 4.0,
        c + 4.0,
        c - 4.0,
        c - r - 6.0
    );
    let step = (axes.len() / 2000).max(1);
    for k in axes.iter().step_by(step) {
        let s = if k[2] < 0.0 { -1.0 } else { 1.0 };
        let (x, y, z) = (s * k[0], s * k[1], s * k[2]);
        // Lambert azimuthal equal-area: radius √2 sin(θ/2) for polar angle θ, scaled so the equator is r.
        let rho = (1.0 - z.min(1.0)).max(0.0).sqrt() * r;
        let norm = (x * x + y * y).sqrt().max(1e-12);
        put!(
            svg,
            "<circle class=\"axis\" cx=\"{:.2}\" cy=\"{:.2}\" r=\"2\"/>",
            c + rho * x / norm,
            c - rho * y / norm
        );
    }
    svg.push_str("</svg>");
    caption + &svg
}

/// Cross-validation (a bar per station of its predicted error), the working points, and the 3-D view.
fn accuracy_sections(out: &mut String, report: &Report) {
    if let Some(cv) = &report.cross_validation {
        out.push_str("<h2>Cross-validation</h2><div id=\"cross-validation\">");
        for line in super::text::cross_validation_lines(cv) {
            put!(out, "<p>{}.</p>", esc(line.trim()));
        }
        // Beyond what bars can show, every k-th station (and the histogram of all).
        let step = cv.stations.len().div_ceil(SAMPLED_BARS).max(1);
        if cv.stations.len() > MAX_STATION_BARS {
            let all: Vec<f64> = cv.stations.iter().filter_map(|s| s.translation_mm).collect();
            out.push_str(&histogram_svg("cross-validation", &all, "mm"));
        }
        let bars: Vec<Bar> = cv
            .stations
            .iter()
            .step_by(if cv.stations.len() > MAX_STATION_BARS { step } else { 1 })
            .filter_map(|s| {
                let v = s.translation_mm?;
                Some(Bar {
                    label: s.station.to_string(),
                    value: v,
                    outlier: s.outlier,
                    title: format!(
                        "station {}: predicted by the others to {v:.3} mm, {:.4}°{}",
                        s.station,
                        s.rotation_deg.unwrap_or(0.0),
                        if s.outlier { " (outlier)" } else { "" }
                    ),
                })
            })
            .collect();
        out.push_str(&bars_svg(
            "cross-validation-bars",
            "each station's sensor pose as the others predict it, error",
            &bars,
            "mm",
        ));
        out.push_str("</div>");
    }
    if let Some(s) = &report.cross_validation_skipped {
        put!(
            out,
            "<h2>Cross-validation</h2><p>{}.</p>",
            esc(&super::text::skipped_words(s))
        );
    }
    if let Some(p) = &report.prediction {
        out.push_str("<h2>At the work</h2><div id=\"prediction\">");
        for line in super::text::prediction_lines(p) {
            put!(out, "<p>{}</p>", esc(line.trim()));
        }
        out.push_str("</div>");
    }
    let scene = super::scene::scene_svg(report);
    if !scene.is_empty() {
        put!(out, "<h2>The cell in 3-D</h2>{scene}");
    }
}

/// A picture for the page: an image already encoded as a `data:image/png;base64,…` URI.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// What it shows.
    pub caption: String,
    /// The image.
    pub data_uri: String,
}

/// Bars of each picture's RMS reprojection error; skipped pictures have none, outliers are red.
fn pictures_svg(images: &[ImageReport]) -> String {
    let bars: Vec<Bar> = images
        .iter()
        .filter_map(|image| {
            let v = image.reprojection_rms_px?;
            Some(Bar {
                label: image.station.to_string(),
                value: v,
                outlier: image.outlier,
                title: format!("station {}, {}: {v:.3} px", image.station, image.file),
            })
        })
        .collect();
    bars_svg("image-rms", "reprojection RMS per picture", &bars, "px")
}

/// Whether a URI is a base64 PNG and nothing else: the page embeds it in an attribute.
fn is_png_data_uri(uri: &str) -> bool {
    uri.strip_prefix("data:image/png;base64,").is_some_and(|b| {
        b.bytes()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, b'+' | b'/' | b'='))
    })
}

/// The result's table: X and the target, with X's 1σ.
fn result_table(out: &mut String, report: &Report) {
    out.push_str("<h2>Result</h2><table id=\"result\"><tr><th></th><th>x [m]</th><th>y [m]</th><th>z [m]</th><th>qw</th><th>qx</th><th>qy</th><th>qz</th><th>±1σ (parent-frame axes)</th></tr>");
    transform_rows(
        out,
        &format!("X = {}", report.transform.name),
        &report.transform,
        report.uncertainty.as_ref(),
    );
    transform_rows(out, report.target.name, &report.target, None);
    out.push_str("</table>");
}

/// The whole page for station file `file`: `report` is the default method's, the first of
/// `comparison`, and `check` the diagnosis of the same stations; `figures` are shown under the
/// pictures' section (runs from pictures).
pub fn html_page(
    file: &str,
    report: &Report,
    comparison: &Comparison,
    check: &CheckReport,
    figures: &[Figure],
    frames: &Frames,
) -> String {
    page(file, report, comparison, check, figures, frames, None)
}

/// The page of an answer the data do not determine: as [`html_page`], but in place of every
/// transform (the result's and each method's) it says `why`, so that a number that must not go
/// into a robot's configuration is not on the page to be copied. The diagnosis, the residuals and
/// the motion axes, which show why, stay.
pub fn html_page_undetermined(
    file: &str,
    report: &Report,
    comparison: &Comparison,
    check: &CheckReport,
    figures: &[Figure],
    frames: &Frames,
    why: &str,
) -> String {
    page(file, report, comparison, check, figures, frames, Some(why))
}

fn page(
    file: &str,
    report: &Report,
    comparison: &Comparison,
    check: &CheckReport,
    figures: &[Figure],
    frames: &Frames,
    undetermined: Option<&str>,
) -> String {
    let mut out = String::new();
    put!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>handeye report: {}</title>\n<style>\
         body{{font-family:sans-serif;margin:2em;max-width:60em;color:#222}} table{{border-collapse:collapse;margin:1em 0}}\
         td,th{{border:1px solid #ccc;padding:.3em .6em;text-align:right}} th{{background:#f4f4f4}}\
         rect.ok{{fill:#4a7ebb}} rect.outlier{{fill:#d33}} circle.axis{{fill:#4a7ebb;opacity:.6}}\
         .fail{{color:#b00}} .warning{{color:#a60}} .ok{{color:#070}} svg{{display:block;margin:.5em 0}}\
         </style></head><body>\n",
        esc(file)
    );
    put!(
        out,
        "<h1>Hand-eye calibration</h1><p>{} — {} setup, method {}, {} stations, {} motions.</p>",
        esc(file),
        report.setup,
        report.method,
        report.stations,
        report.motions_used
    );
    let verdict = check.verdict.name();
    put!(
        out,
        "<h2>Diagnosis: <span class=\"{verdict}\" id=\"verdict\">{verdict}</span></h2><ul id=\"findings\">"
    );
    for f in &check.findings {
        put!(
            out,
            "<li class=\"{}\"><b>{}</b>: {}</li>",
            f.severity.name(),
            f.kind.name(),
            esc(&f.message)
        );
    }
    if check.findings.is_empty() {
        out.push_str("<li class=\"ok\">nothing found that would make the answer wrong or poorly determined</li>");
    }
    out.push_str("</ul>");
    match undetermined {
        Some(why) => {
            put!(
                out,
                "<h2>Result</h2><p class=\"fail\" id=\"undetermined\"><b>Not determined</b>: {}. No transform is shown.</p>",
                esc(why)
            );
        }
        None => {
            result_table(&mut out, report);
            put!(
                out,
                "<h2>ROS 2</h2><p>X published between {} and {}:</p><pre id=\"ros2\">{}</pre>",
                esc(frames.parent),
                esc(frames.child),
                esc(&super::ros::ros2(report, frames))
            );
        }
    }
    put!(
        out,
        "<h2>Residuals</h2><p>Each station's {} against the estimate: {:.4}° / {:.3} mm RMS.</p>{}",
        report.target.name,
        report.residuals.rms_rotation_deg,
        report.residuals.rms_translation_mm,
        residual_figures(report)
    );
    if let Some(n) = &report.noise {
        put!(
            out,
            "<h2>Noise</h2><p id=\"noise\">{}.</p>",
            esc(&n.in_words(report.pixel_noise.as_ref()))
        );
    }
    if undetermined.is_none() {
        accuracy_sections(&mut out, report);
    }
    let u = &report.diagnostics.uniqueness;
    put!(
        out,
        "<h2>Motion rotation axes</h2><p>Theorem 4: X is unique only if the axes are not all parallel. Largest angle between two axes: {:.2}°; det(C′ᵀC′) = {:.3} (0 to 12).</p>{}",
        u.largest_axis_angle_deg,
        u.det_ctc,
        axes_svg(&report.motion_axes, report.setup.motion_frame().name())
    );
    let freedom = super::text::freedom_lines(report);
    if !freedom.is_empty() {
        put!(out, "<p id=\"constraints\">{}</p>", esc(&freedom).replace('\n', "<br>"));
    }
    if let Some(images) = &report.images {
        put!(
            out,
            "<h2>Pictures</h2><p>{} of {} pictures show the board; reprojection error {} px RMS.</p>{}",
            images.iter().filter(|i| i.detected).count(),
            images.len(),
            report
                .reprojection_rms_px
                .map_or("–".to_string(), |r| format!("{r:.3}")),
            pictures_svg(images)
        );
        if let Some(camera) = &report.camera {
            out.push_str("<div id=\"camera\">");
            for line in super::text::pictures_summary(report, camera, images) {
                put!(out, "<p>{}.</p>", esc(&line));
            }
            out.push_str("</div>");
        }
        for f in figures.iter().filter(|f| is_png_data_uri(&f.data_uri)) {
            put!(
                out,
                "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
                f.data_uri,
                esc(&f.caption),
                esc(&f.caption)
            );
        }
    }
    out.push_str("<h2>Methods side by side</h2><table id=\"methods\"><tr><th>method</th><th>x [m]</th><th>y [m]</th><th>z [m]</th><th>residual [deg]</th><th>residual [mm]</th><th>Δ from this result [deg / mm]</th></tr>");
    for (outcome, distance) in comparison.outcomes.iter().zip(&comparison.from_first) {
        match outcome {
            Outcome::Solved(c) if undetermined.is_some() => {
                put!(
                    out,
                    "<tr><th>{}</th><td colspan=\"3\">not shown</td><td>{:.4}</td><td>{:.3}</td><td>–</td></tr>",
                    c.method.name(),
                    c.residuals.rms_rotation_deg,
                    c.residuals.rms_translation_mm
                );
            }
            Outcome::Solved(c) => {
                let p = c.transform.translation;
                let (d_rot, d_t) = distance.map_or((0.0, 0.0), |d| (d.rotation_deg, d.translation_mm));
                put!(
                    out,
                    "<tr><th>{}</th><td>{:.6}</td><td>{:.6}</td><td>{:.6}</td><td>{:.4}</td><td>{:.3}</td><td>{:.4} / {:.3}</td></tr>",
                    c.method.name(),
                    p[0],
                    p[1],
                    p[2],
                    c.residuals.rms_rotation_deg,
                    c.residuals.rms_translation_mm,
                    d_rot,
                    d_t
                );
            }
            Outcome::Failed { method, error } => {
                put!(
                    out,
                    "<tr><th>{}</th><td colspan=\"6\">{}</td></tr>",
                    method.name(),
                    esc(error)
                );
            }
        }
    }
    out.push_str("</table>");
    if !report.diagnostics.warnings.is_empty() {
        out.push_str("<h2>Warnings</h2><ul>");
        for w in &report.diagnostics.warnings {
            put!(out, "<li class=\"warning\">{}</li>", esc(&w.message));
        }
        out.push_str("</ul>");
    }
    out.push_str("</body></html>\n");
    out
}
