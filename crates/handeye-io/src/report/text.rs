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
    write_freedom(&mut out, report);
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
    if let Some(cv) = &report.cross_validation {
        write_cross_validation(&mut out, cv);
    }
    if let Some(s) = &report.cross_validation_skipped {
        line!(out, "{}", skipped_words(s));
    }
    if let Some(p) = &report.prediction {
        write_prediction(&mut out, p);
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

/// Cross-validation, as `solve` and `report` say it: the RMS first (the figure to quote), then the
/// worst stations.
pub(super) fn cross_validation_lines(cv: &super::accuracy::CrossValidationReport) -> Vec<String> {
    let px = cv.rms_reprojection_px.map_or(String::new(), |p| format!(", {p:.3} px"));
    let mut lines = vec![format!(
        "Cross-validation ({}, {} solves): each station's sensor pose predicted by the others to {:.3} mm, {:.4}° RMS{px} \
         (the accuracy to quote: unlike the residuals, it does not shrink by overfitting)",
        cv.scheme, cv.folds, cv.rms_translation_mm, cv.rms_rotation_deg
    )];
    let unsolved = cv.stations.iter().filter(|s| s.translation_mm.is_none()).count();
    if unsolved > 0 {
        lines.push(format!(
            "  {unsolved} stations could not be predicted: the others did not solve without them"
        ));
    }
    let mut worst: Vec<_> = cv.stations.iter().filter(|s| s.translation_mm.is_some()).collect();
    worst.sort_by(|a, b| {
        b.translation_mm
            .unwrap_or(0.0)
            .total_cmp(&a.translation_mm.unwrap_or(0.0))
    });
    let listed: Vec<String> = worst
        .iter()
        .take(3)
        .map(|s| {
            format!(
                "{} ({:.3} mm, {:.4}°{})",
                s.station,
                s.translation_mm.unwrap_or(0.0),
                s.rotation_deg.unwrap_or(0.0),
                if s.outlier { ", outlier" } else { "" }
            )
        })
        .collect();
    if !listed.is_empty() {
        lines.push(format!("  worst predicted stations: {}", listed.join(", ")));
    }
    lines.push(format!(
        "  where each station puts the {}: {:.3} mm RMS from the answer's",
        if cv.spread_frame == handeye::Frame::Base {
            "target in the base frame"
        } else {
            "target on the gripper"
        },
        cv.spread_rms_mm
    ));
    lines
}

fn write_cross_validation(out: &mut String, cv: &super::accuracy::CrossValidationReport) {
    for l in cross_validation_lines(cv) {
        line!(out, "{l}");
    }
}

/// The predictions at the working points, a few lines each.
pub(super) fn prediction_lines(p: &super::accuracy::PredictionReport) -> Vec<String> {
    let from = match p.station {
        Some(s) => format!(", seen from station {s}'s robot pose"),
        None => String::new(),
    };
    let what = if p.points_from == super::accuracy::PointsFrom::Board {
        "the board's mean position as the sensor saw it"
    } else {
        "the points given"
    };
    let mut lines = vec![format!("At the work ({what}{from}), 1σ in the base frame:")];
    for pt in &p.points {
        let (s, b) = (pt.sensor_point, pt.base_point);
        lines.push(format!(
            "  sensor [{:.3}, {:.3}, {:.3}] m → base [{:.4}, {:.4}, {:.4}] m: ±{:.3} mm largest ({:.3}, {:.3} mm on the \
             other axes)",
            s[0], s[1], s[2], b[0], b[1], b[2], pt.largest_sigma_mm, pt.axes[1].sigma_mm, pt.axes[2].sigma_mm
        ));
        let t = pt.terms;
        lines.push(format!(
            "    X rotation {:.3} mm, X translation {:.3} mm, robot {:.3} mm, sensor {:.3} mm: {}",
            t.x_rotation_mm, t.x_translation_mm, t.robot_mm, t.sensor_mm, pt.advice
        ));
    }
    if p.sensor_includes_robot {
        lines.push(
            "  (the robot's translation noise cannot be told from the sensor's in poses: the sensor term carries both)"
                .into(),
        );
    }
    lines
}

fn write_prediction(out: &mut String, p: &super::accuracy::PredictionReport) {
    for l in prediction_lines(p) {
        line!(out, "{l}");
    }
}

/// `handeye compare`, for a person.
pub fn shift_text(r: &super::accuracy::ShiftReport) -> String {
    let mut out = String::new();
    line!(out, "{} → {} ({}): {}", r.files[0], r.files[1], r.setup, r.summary);
    let sig = |v: Option<f64>| v.map_or("n/a".to_string(), |v| format!("{v:.1}σ"));
    line!(
        out,
        "  X rotation moved {:.4}° ({}), translation [{:.3}, {:.3}, {:.3}] mm",
        r.rotation_deg,
        sig(r.rotation_sigmas),
        r.translation_mm[0],
        r.translation_mm[1],
        r.translation_mm[2]
    );
    for p in &r.points {
        let s = p.sensor_point;
        line!(
            out,
            "  at sensor [{:.3}, {:.3}, {:.3}] m: moved {:.3} mm ({}, 1σ {})",
            s[0],
            s[1],
            s[2],
            p.distance_mm,
            sig(p.sigmas),
            p.sigma_mm.map_or("n/a".into(), |v| format!("{v:.3} mm"))
        );
    }
    out
}

/// `handeye locate`, for a person.
pub fn locate_text(r: &super::touch::LocateReport) -> String {
    let mut out = String::new();
    line!(out, "{}: board found, PnP {:.3} px RMS", r.image, r.reprojection_rms_px);
    write_transform(
        &mut out,
        r.base_t_target.name,
        "the board in the robot base frame",
        &r.base_t_target,
    );
    line!(out, "  corner  base x [m]   base y [m]   base z [m]   ±1σ largest [mm]");
    for c in &r.corners {
        let b = c.prediction.base_point;
        line!(
            out,
            "  {:>6}  {:>11.5}  {:>11.5}  {:>11.5}  {:>16.3}",
            c.id,
            b[0],
            b[1],
            b[2],
            c.prediction.largest_sigma_mm
        );
    }
    out
}

/// `handeye verify`, for a person.
pub fn verify_text(r: &super::touch::VerifyReport) -> String {
    let mut out = String::new();
    line!(
        out,
        "Touch test: {} touches, {:.3} mm RMS, {:.3} mm largest; {:.0} % within 1σ and {:.0} % within 2σ (a \
         Gaussian's: 20 % and 74 %): {}",
        r.touches.len(),
        r.rms_mm,
        r.max_mm,
        r.within_1sigma * 100.0,
        r.within_2sigma * 100.0,
        if r.verdict == super::touch::TouchVerdict::Consistent {
            format!("every touch within {}σ of the prediction", r.max_sigma)
        } else {
            format!(
                "touches beyond {}σ: the calibration, the touches or the board are off",
                r.max_sigma
            )
        }
    );
    line!(
        out,
        "  line  image  corner  residual [mm] (x y z)         distance [mm]  σ [mm]  σs"
    );
    for t in &r.touches {
        line!(
            out,
            "  {:>4}  {}  {:>6}  {:>8.3} {:>8.3} {:>8.3}  {:>13.3}  {:>6.3}  {:>4.1}{}",
            t.line,
            t.image,
            t.corner,
            t.residual_mm[0],
            t.residual_mm[1],
            t.residual_mm[2],
            t.distance_mm,
            t.sigma_mm,
            t.sigmas,
            if t.within { "" } else { "  beyond" }
        );
    }
    out
}

/// Why the cross-validation was not run, for a person.
pub(super) fn skipped_words(s: &super::accuracy::CrossValidationSkipped) -> String {
    format!(
        "Cross-validation: not run for {} stations (beyond {} it runs only when asked: ten solves of nine tenths \
         of them)",
        s.stations, s.most
    )
}

/// [`write_freedom`]'s lines, for the page.
pub(super) fn freedom_lines(report: &Report) -> String {
    let mut out = String::new();
    write_freedom(&mut out, report);
    out.trim_end().to_string()
}

/// The class of the motions when they leave part of X free, and each value held or not used.
fn write_freedom(out: &mut String, report: &Report) {
    let c = &report.motion_class;
    if let Some(k) = c.axis_base {
        line!(
            out,
            "Motions: {} (every motion turns about k = [{:.4}, {:.4}, {:.4}] in the base frame; X's translation \
             along k is not determined by them, the data alone give it {})",
            c.class,
            k[0],
            k[1],
            k[2],
            match c.free_sigma_mm.flatten() {
                Some(s) => format!("a σ of {s:.1} mm"),
                None => "no bound".into(),
            }
        );
    } else if c.free_dof > 0 {
        line!(
            out,
            "Motions: {} (no motion turns: X's rotation comes from the translations, its translation is not \
             determined by them)",
            c.class
        );
    }
    for h in &report.constraints {
        let Some(d) = h.direction else {
            line!(out, "Known {} not used: the motions determine X without it", h.quantity);
            continue;
        };
        let how = match (h.source, h.sigma_mm) {
            ("free", _) => "FREE: nothing known fixes it; X along it means nothing".to_string(),
            (_, Some(s)) => format!("as given, 1σ {s:.3} mm"),
            _ => "as given, exact (X has no σ of its own along it)".to_string(),
        };
        line!(
            out,
            "Held: the {}'s origin along [{:.4}, {:.4}, {:.4}] ({} frame) at {:.6} m, {how}",
            h.object,
            d[0],
            d[1],
            d[2],
            h.frame.unwrap_or(""),
            h.value_m
        );
    }
}
