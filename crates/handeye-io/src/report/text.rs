//! Reports for a person: the same facts as the JSON.

use super::model::{
    CameraReport, CameraSource, CheckReport, Comparison, CornerRefinerReport, ImageReport, Outcome, Report,
    TransformReport,
};
use handeye::{Setup, Verdict};
use std::borrow::Cow;
use std::fmt::Write;

/// `text` safe to print on a terminal: control characters other than newline (an escape sequence
/// in a file name or a cell, say) as `\u{..}` escapes and a tab as `\t`, so that a message can't
/// move the cursor, recolour or retitle the user's terminal, and a tab in a cell is seen as one.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| c.is_control() && c != '\n') {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c == '\t' {
            out.push_str("\\t");
        } else if c.is_control() && c != '\n' {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// What X and the second constant map, in words.
fn describe(setup: Setup) -> (&'static str, &'static str) {
    match setup {
        Setup::EyeInHand => (
            "maps points in the sensor frame into the gripper frame",
            "maps points in the target frame into the robot base frame",
        ),
        Setup::EyeToHand => (
            "maps points in the sensor frame into the robot base frame",
            "maps points in the target frame into the gripper frame",
        ),
    }
}

// `write!` into a String cannot fail; its Result is dropped in one place.
macro_rules! line {
    ($out:expr) => {
        let _ = writeln!($out);
    };
    ($out:expr, $($arg:tt)*) => {
        let _ = writeln!($out, $($arg)*);
    };
}

fn write_transform(out: &mut String, name: &str, meaning: &str, t: &TransformReport) {
    let (p, q, m) = (t.translation, t.quaternion, t.matrix);
    line!(out, "{name} ({meaning}):");
    line!(
        out,
        "  translation [m]        {:>12.6} {:>12.6} {:>12.6}",
        p[0],
        p[1],
        p[2]
    );
    line!(
        out,
        "  quaternion (w x y z)   {:>12.8} {:>12.8} {:>12.8} {:>12.8}",
        q.w,
        q.x,
        q.y,
        q.z
    );
    let [r, pitch, y] = super::ros::urdf_rpy(&t.transform().rotation).map(f64::to_degrees);
    line!(
        out,
        "  roll-pitch-yaw [deg]   {r:>12.6} {pitch:>12.6} {y:>12.6}  (fixed axes, as URDF: R = Rz(yaw) Ry(pitch) Rx(roll))"
    );
    line!(out, "  matrix (rotation | translation [m]):");
    for row in &m[..3] {
        line!(
            out,
            "    {:>11.8} {:>11.8} {:>11.8} | {:>10.6}",
            row[0],
            row[1],
            row[2],
            row[3]
        );
    }
}

/// `handeye solve` for a person.
pub fn solve_text(report: &Report) -> String {
    let mut out = String::new();
    let d = &report.diagnostics;
    let (x_meaning, target_meaning) = describe(report.setup);
    line!(
        out,
        "Hand-eye calibration, {} setup, method {}: {} stations, {} motions used{}",
        report.setup,
        report.method,
        report.stations,
        report.motions_used,
        if d.all_pairs {
            " (all pairs of stations)"
        } else {
            " (a spread subset of the station pairs)"
        }
    );
    line!(out);
    write_transform(
        &mut out,
        &format!("X = {}", report.transform.name),
        x_meaning,
        &report.transform,
    );
    if let Some(u) = &report.uncertainty {
        let (t, r) = (u.translation_mm_1sigma, u.rotation_deg_1sigma);
        line!(
            out,
            "  ± 1σ translation [mm]   {:>12.3} {:>12.3} {:>12.3}",
            t[0],
            t[1],
            t[2]
        );
        line!(
            out,
            "  ± 1σ rotation [deg]    {:>12.4} {:>12.4} {:>12.4}  (about the parent frame's x, y, z)",
            r[0],
            r[1],
            r[2]
        );
    }
    if report.camera.is_some() {
        line!(
            out,
            "  (the sensor frame is the camera's optical frame, as OpenCV's: x right, y down, z forward; ROS names \
             it *_optical_frame)"
        );
    }
    write_transform(&mut out, report.target.name, target_meaning, &report.target);
    line!(out);
    let u = &d.uniqueness;
    let [p1, p2] = u.best_pair;
    line!(
        out,
        "Uniqueness (Theorem 4): largest angle between motion rotation axes {:.2}° (motions {}→{} and {}→{}); \
         det(C′ᵀC′) = {:.4} (0 = not unique, 12 = perpendicular axes)",
        u.largest_axis_angle_deg,
        p1[0],
        p1[1],
        p2[0],
        p2[1],
        u.det_ctc
    );
    if d.motions_left_out_small_rotation > 0 {
        line!(
            out,
            "Motions left out for rotating too little: {}",
            d.motions_left_out_small_rotation
        );
    }
    let s = &d.solvability;
    line!(
        out,
        "Solvability (Lemma 4, eq. 3.9): robot vs sensor rotation angle differ by {:.4}° RMS, {:.4}° max; \
         translation along the axis by {:.3} mm RMS, {:.3} mm max",
        s.rms_angle_mismatch_deg,
        s.max_angle_mismatch_deg,
        s.rms_axial_mismatch_mm,
        s.max_axial_mismatch_mm
    );
    line!(
        out,
        "Residuals (each station's {} against the estimate): {:.4}° RMS rotation, {:.3} mm RMS translation",
        report.target.name,
        report.residuals.rms_rotation_deg,
        report.residuals.rms_translation_mm
    );
    if let Some(n) = &report.noise {
        line!(
            out,
            "Noise ({}): sensor {:.4}° / {:.3} mm, robot {:.4}° / {:.3} mm (σ per axis)",
            if n.estimated {
                "sensor estimated from the residuals"
            } else {
                "as given"
            },
            n.sensor_rot_deg,
            n.sensor_trans_mm,
            n.robot_rot_deg,
            n.robot_trans_mm
        );
        line!(out, "{}", n.in_words(report.pixel_noise.as_ref()));
        if report.outliers.is_empty() {
            line!(out, "Outliers: none");
        } else {
            let rows: Vec<String> = report.outliers.iter().map(|o| o.station.to_string()).collect();
            line!(
                out,
                "Outliers: stations {} disagree with the rest beyond the noise and were left out of the estimate",
                rows.join(", ")
            );
        }
    }
    line!(out, "  station  rotation [deg]  translation [mm]");
    for r in &report.residuals.stations {
        let mark = if report.is_outlier(r.station) { "  outlier" } else { "" };
        line!(
            out,
            "  {:>7}  {:>14.4}  {:>16.3}{mark}",
            r.station,
            r.rotation_deg,
            r.translation_mm
        );
    }
    if let (Some(camera), Some(images)) = (&report.camera, &report.images) {
        write_pictures(&mut out, report, camera, images);
    }
    for note in &d.method_notes {
        line!(out, "note: {note}");
    }
    if !d.warnings.is_empty() {
        line!(out);
        for w in &d.warnings {
            line!(out, "warning: {}", w.message);
        }
    }
    // The answer again, where a long station table has scrolled it away.
    let t = &report.transform;
    let [r, p, y] = super::ros::urdf_rpy(&t.transform().rotation).map(f64::to_degrees);
    let sigma = report.uncertainty.as_ref().map_or(String::new(), |u| {
        let (ts, rs) = (u.translation_mm_1sigma, u.rotation_deg_1sigma);
        format!(
            ", ±1σ [{:.2}, {:.2}, {:.2}] mm [{:.3}, {:.3}, {:.3}]°",
            ts[0], ts[1], ts[2], rs[0], rs[1], rs[2]
        )
    });
    line!(
        out,
        "Answer: {} translation [{:.2}, {:.2}, {:.2}] mm, roll-pitch-yaw [{r:.3}, {p:.3}, {y:.3}]°{sigma}",
        t.name,
        t.translation[0] * 1e3,
        t.translation[1] * 1e3,
        t.translation[2] * 1e3
    );
    out
}

/// The camera X was computed with (and its 1σ when estimated), the pictures' noise and the corner
/// refiner, a line each: what the text and the HTML page both say of a run from pictures.
pub(super) fn pictures_summary(report: &Report, camera: &CameraReport, images: &[ImageReport]) -> Vec<String> {
    let mut lines = Vec::new();
    let source = match camera.source {
        CameraSource::File => "from the camera file",
        _ => "estimated from the pictures",
    };
    lines.push(format!(
        "Camera ({source}): {}×{} px, fx {:.3} fy {:.3} cx {:.3} cy {:.3}, distortion k1 k2 p1 p2 k3 = {:.5} {:.5} {:.5} {:.5} {:.5}",
        camera.width,
        camera.height,
        camera.fx,
        camera.fy,
        camera.cx,
        camera.cy,
        camera.distortion[0],
        camera.distortion[1],
        camera.distortion[2],
        camera.distortion[3],
        camera.distortion[4]
    ));
    if let Some(s) = &camera.sigma {
        lines.push(format!(
            "Camera 1σ: fx {:.3} fy {:.3} cx {:.3} cy {:.3} px, k1 k2 p1 p2 k3 {:.5} {:.5} {:.5} {:.5} {:.5}",
            s.fx, s.fy, s.cx, s.cy, s.distortion[0], s.distortion[1], s.distortion[2], s.distortion[3], s.distortion[4]
        ));
    }
    let detected = images.iter().filter(|i| i.detected).count();
    match (report.reprojection_rms_px, &report.pixel_noise) {
        (Some(rms), Some(noise)) => {
            lines.push(format!(
                "Pictures: {detected} of {} with the board found; reprojection {rms:.3} px RMS; pixel noise {:.3} px ({})",
                images.len(),
                noise.px,
                if noise.estimated { "estimated" } else { "as given" }
            ));
            lines.push(format!(
                "Whole pictures move by {:.4}° / {:.3} mm (σ per axis) beyond their pixel noise; the uncertainty includes it",
                noise.picture_rot_deg, noise.picture_trans_mm,
            ));
            if let Some(h) = &noise.held_out {
                lines.push(format!(
                    "The pictures show robot noise of {:.4}° / {:.3} mm; left-out pictures are predicted to {:.3} px \
                     weighed by it and {:.3} px with the robot poses as exact: {}",
                    noise.robot_shown_rot_deg,
                    noise.robot_shown_trans_mm,
                    h.weighed_px,
                    h.exact_px,
                    if h.weighed {
                        "the fit is weighed by it"
                    } else {
                        "the robot poses are taken as exact (they err unlike an arm's: posed by another camera?)"
                    }
                ));
            }
        }
        _ => lines.push(format!("Pictures: {detected} of {} with the board found", images.len())),
    }
    lines.push(match report.corner_refiner {
        Some(CornerRefinerReport::Subpix { half_window: n }) => {
            format!("Corners placed as OpenCV's cornerSubPix places them, winSize ({n}, {n})")
        }
        _ => "Corners placed by the detector's saddle-point refiner".to_string(),
    });
    lines
}

/// The camera and every picture's reprojection error.
fn write_pictures(out: &mut String, report: &Report, camera: &CameraReport, images: &[ImageReport]) {
    line!(out);
    for l in pictures_summary(report, camera, images) {
        line!(out, "{l}");
    }
    line!(out, "  station  corners  RMS [px]  image");
    for i in images {
        let rms = i
            .reprojection_rms_px
            .map_or("       –".to_string(), |r| format!("{r:>8.3}"));
        let note = match (&i.skipped, i.outlier) {
            (Some(why), _) => format!("  skipped: {why}"),
            (None, true) => "  outlier".to_string(),
            (None, false) => String::new(),
        };
        line!(out, "  {:>7}  {:>7}  {rms}  {}{note}", i.station, i.corners, i.file);
    }
}

/// `--method all` for a person: the methods side by side, and how far each is from the first.
pub fn comparison_text(comparison: &Comparison) -> String {
    let mut out = String::new();
    let first = comparison.first();
    if let Some(f) = first {
        line!(
            out,
            "Hand-eye calibration, {} setup: {} stations, {} motions; X = {}, every method on the same motions\n",
            f.setup,
            f.stations,
            f.motions_used,
            f.transform.name
        );
    }
    line!(
        out,
        "{:<11} {:>10} {:>10} {:>10}  {:>9} {:>9} {:>9} {:>9}  {:>10} {:>10}  {:>10} {:>10}",
        "method",
        "tx [m]",
        "ty [m]",
        "tz [m]",
        "qw",
        "qx",
        "qy",
        "qz",
        "res [deg]",
        "res [mm]",
        "Δrot [deg]",
        "Δt [mm]"
    );
    for (outcome, distance) in comparison.outcomes.iter().zip(&comparison.from_first) {
        match outcome {
            Outcome::Solved(c) => {
                let (t, q) = (c.transform.translation, c.transform.quaternion);
                let (d_rot, d_t) = distance.map_or((0.0, 0.0), |d| (d.rotation_deg, d.translation_mm));
                line!(
                    out,
                    "{:<11} {:>10.6} {:>10.6} {:>10.6}  {:>9.6} {:>9.6} {:>9.6} {:>9.6}  {:>10.4} {:>10.3}  {d_rot:>10.4} {d_t:>10.3}",
                    c.method.name(),
                    t[0],
                    t[1],
                    t[2],
                    q.w,
                    q.x,
                    q.y,
                    q.z,
                    c.residuals.rms_rotation_deg,
                    c.residuals.rms_translation_mm
                );
            }
            Outcome::Failed { method, error } => {
                line!(out, "{:<11} failed: {error}", method.name());
            }
        }
    }
    if let Some(f) = first {
        line!(
            out,
            "\nres: RMS residuals of {} over the stations; Δ: distance from {}'s X.",
            f.target.name,
            f.method
        );
        for outcome in &comparison.outcomes {
            if let Outcome::Solved(c) = outcome {
                for note in &c.diagnostics.method_notes {
                    line!(out, "note: {note}");
                }
            }
        }
        for w in &f.diagnostics.warnings {
            line!(out, "warning: {}", w.message);
        }
    }
    out
}

/// `handeye check` for a person.
pub fn check_text(report: &CheckReport) -> String {
    let mut out = String::new();
    for f in &report.findings {
        line!(out, "{} [{}]: {}", f.severity.name(), f.kind.name(), f.message);
    }
    let verdict = match report.verdict {
        Verdict::Ok => "Verdict: ok — nothing found that would make the answer wrong or poorly determined.",
        Verdict::Warning => "Verdict: warning — an answer can be computed, but read the findings above first.",
        _ => "Verdict: fail — fix the data before trusting any answer.",
    };
    line!(out, "{verdict}");
    if let Some(next) = &report.next_motion {
        line!(out, "Next: {}.", next.message);
    }
    out
}
