//! Reports of a calibration: JSON (the contract other programs read) and text (for a person).

use handeye::calibration::MotionCheck;
use handeye::{Calibration, HandEyeError, Setup, Transform};
use serde_json::{Value, json};
use std::fmt::Write;

/// At most this many motions are listed one by one in a report; beyond it, the worst ones.
pub const MOTIONS_LISTED: usize = 1000;

/// A transform as the contract shapes it: `matrix` (4×4 row-major), `translation`, `quaternion`.
pub fn transform_json(name: &str, t: &Transform) -> Value {
    let m = t.to_matrix();
    let rows: Vec<Vec<f64>> = (0..4).map(|i| (0..4).map(|j| m[(i, j)]).collect()).collect();
    let [w, x, y, z] = t.quaternion_wxyz();
    json!({
        "name": name,
        "matrix": rows,
        "translation": [t.translation.x, t.translation.y, t.translation.z],
        "quaternion": {"w": w, "x": x, "y": y, "z": z},
    })
}

fn severity(c: &MotionCheck) -> f64 {
    // A degree of angle mismatch weighs like 10 mm along the axis: both are gross on real data.
    c.solvability.angle_mismatch.abs().to_degrees() + c.solvability.axial_mismatch.abs() * 100.0
}

/// The motions to list: all when there are at most [`MOTIONS_LISTED`], else the worst by severity.
fn listed_motions(cal: &Calibration) -> Vec<&MotionCheck> {
    let mut v: Vec<&MotionCheck> = cal.motion_checks.iter().collect();
    if v.len() > MOTIONS_LISTED {
        v.sort_by(|a, b| severity(b).total_cmp(&severity(a)));
        v.truncate(MOTIONS_LISTED);
    }
    v
}

fn rms_max(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = values.clone().count().max(1) as f64;
    let rms = (values.clone().map(|v| v * v).sum::<f64>() / n).sqrt();
    (rms, values.map(f64::abs).fold(0.0, f64::max))
}

/// Solvability summary: (rms, max) of the angle mismatch in degrees and the axial mismatch in mm.
fn solvability_summary(cal: &Calibration) -> ((f64, f64), (f64, f64)) {
    let angle = rms_max(
        cal.motion_checks
            .iter()
            .map(|c| c.solvability.angle_mismatch.to_degrees()),
    );
    let axial = rms_max(cal.motion_checks.iter().map(|c| c.solvability.axial_mismatch * 1e3));
    (angle, axial)
}

/// The station pairs (1-based rows) of the best-conditioned pair of motions.
fn best_pair_stations(cal: &Calibration) -> [[usize; 2]; 2] {
    let (i, j) = cal.uniqueness.best_pair;
    let rows = |k: usize| cal.motion_checks.get(k).map_or([0, 0], |c| [c.from + 1, c.to + 1]);
    [rows(i), rows(j)]
}

/// `uncertainty`, `noise` and `outliers` of the report (null, null and [] for methods without them).
fn refinement_json(cal: &Calibration) -> (Value, Value, Value) {
    let Some(r) = &cal.refinement else {
        return (Value::Null, Value::Null, json!([]));
    };
    let uncertainty = r.uncertainty.map_or(Value::Null, |u| {
        let cov: Vec<Vec<f64>> = (0..6).map(|i| (0..6).map(|j| u.covariance[(i, j)]).collect()).collect();
        json!({
            "translation_mm_1sigma": (u.translation_1sigma * 1e3).as_slice(),
            "rotation_deg_1sigma": u.rotation_1sigma.map(f64::to_degrees).as_slice(),
            "covariance": cov,
            "covariance_order": ["rot_x", "rot_y", "rot_z", "t_x", "t_y", "t_z"],
            "covariance_units": "rad and m (rad², rad·m, m²); small rotation δ with R_true = exp([δ]×) R_est and translation offset, both in the parent frame's axes",
        })
    });
    let noise = json!({
        "sensor_rot_deg": r.noise.sensor_rot.to_degrees(),
        "sensor_trans_mm": r.noise.sensor_trans * 1e3,
        "robot_rot_deg": r.noise.robot_rot.to_degrees(),
        "robot_trans_mm": r.noise.robot_trans * 1e3,
        "estimated": r.noise_estimated,
    });
    let outliers: Vec<Value> = r
        .outliers
        .iter()
        .filter_map(|&i| cal.residuals.stations.get(i))
        .map(|s| json!({"station": s.station + 1, "rotation_deg": s.rotation.to_degrees(), "translation_mm": s.translation * 1e3}))
        .collect();
    (uncertainty, noise, Value::Array(outliers))
}

/// The JSON report.
pub fn json_report(cal: &Calibration) -> Value {
    let (uncertainty, noise, outliers) = refinement_json(cal);
    let ((angle_rms, angle_max), (axial_rms, axial_max)) = solvability_summary(cal);
    let listed = listed_motions(cal);
    let motions: Vec<Value> = listed
        .iter()
        .map(|c| {
            json!({
                "stations": [c.from + 1, c.to + 1],
                "robot_angle_deg": c.angle_a.to_degrees(),
                "sensor_angle_deg": c.angle_b.to_degrees(),
                "angle_mismatch_deg": c.solvability.angle_mismatch.to_degrees(),
                "axial_mismatch_mm": c.solvability.axial_mismatch * 1e3,
            })
        })
        .collect();
    let residuals: Vec<Value> = cal
        .residuals
        .stations
        .iter()
        .map(|r| json!({"station": r.station + 1, "rotation_deg": r.rotation.to_degrees(), "translation_mm": r.translation * 1e3}))
        .collect();
    json!({
        "setup": cal.setup.name(),
        "method": cal.method.name(),
        "stations": cal.stations,
        "motions_used": cal.motions_used,
        "transform": transform_json(cal.setup.transform_name(), &cal.transform),
        "target": transform_json(cal.setup.target_name(), &cal.target),
        "uncertainty": uncertainty,
        "noise": noise,
        "outliers": outliers,
        "diagnostics": {
            "uniqueness": {
                "largest_axis_angle_deg": cal.uniqueness.largest_axis_angle.to_degrees(),
                "det_ctc": cal.uniqueness.det_ctc,
                "best_pair": best_pair_stations(cal),
            },
            "motions_left_out_small_rotation": cal.motions_left_out,
            "method_notes": cal.method_notes,
            "all_pairs": cal.all_pairs,
            "warnings": cal.warnings.iter().map(|w| json!({"kind": w.kind.name(), "message": w.message})).collect::<Vec<_>>(),
            "solvability": {
                "rms_angle_mismatch_deg": angle_rms,
                "max_angle_mismatch_deg": angle_max,
                "rms_axial_mismatch_mm": axial_rms,
                "max_axial_mismatch_mm": axial_max,
                "all_motions_listed": listed.len() == cal.motion_checks.len(),
                "motions": motions,
            },
        },
        "residuals": {
            "rms_rotation_deg": cal.residuals.rms_rotation.to_degrees(),
            "rms_translation_mm": cal.residuals.rms_translation * 1e3,
            "stations": residuals,
        },
    })
}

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

fn write_transform(out: &mut String, name: &str, meaning: &str, t: &Transform) {
    let [w, x, y, z] = t.quaternion_wxyz();
    let p = t.translation;
    let _ = writeln!(out, "{name} ({meaning}):");
    let _ = writeln!(
        out,
        "  translation [m]        {:>12.6} {:>12.6} {:>12.6}",
        p.x, p.y, p.z
    );
    let _ = writeln!(out, "  quaternion (w x y z)   {w:>12.8} {x:>12.8} {y:>12.8} {z:>12.8}");
    let _ = writeln!(out, "  matrix (rotation | translation [m]):");
    let m = t.to_matrix();
    for i in 0..3 {
        let _ = writeln!(
            out,
            "    {:>11.8} {:>11.8} {:>11.8} | {:>10.6}",
            m[(i, 0)],
            m[(i, 1)],
            m[(i, 2)],
            m[(i, 3)]
        );
    }
}

/// The text report: the same facts as the JSON, for a person.
pub fn text_report(cal: &Calibration) -> String {
    let mut out = String::new();
    let (x_meaning, target_meaning) = describe(cal.setup);
    let _ = writeln!(
        out,
        "Hand-eye calibration, {} setup, method {}: {} stations, {} motions used{}",
        cal.setup,
        cal.method,
        cal.stations,
        cal.motions_used,
        if cal.all_pairs {
            " (all pairs of stations)"
        } else {
            " (a spread subset of the station pairs)"
        }
    );
    let _ = writeln!(out);
    write_transform(
        &mut out,
        &format!("X = {}", cal.setup.transform_name()),
        x_meaning,
        &cal.transform,
    );
    if let Some(u) = cal.refinement.as_ref().and_then(|r| r.uncertainty) {
        let t = u.translation_1sigma * 1e3;
        let r = u.rotation_1sigma.map(f64::to_degrees);
        let _ = writeln!(
            out,
            "  ± 1σ translation [mm]   {:>12.3} {:>12.3} {:>12.3}",
            t.x, t.y, t.z
        );
        let _ = writeln!(
            out,
            "  ± 1σ rotation [deg]    {:>12.4} {:>12.4} {:>12.4}  (about the parent frame's x, y, z)",
            r.x, r.y, r.z
        );
    }
    write_transform(&mut out, cal.setup.target_name(), target_meaning, &cal.target);
    let _ = writeln!(out);
    let [p1, p2] = best_pair_stations(cal);
    let _ = writeln!(
        out,
        "Uniqueness (Theorem 4): largest angle between motion rotation axes {:.2}° (motions {}→{} and {}→{}); \
         det(C′ᵀC′) = {:.4} (0 = not unique, 12 = perpendicular axes)",
        cal.uniqueness.largest_axis_angle.to_degrees(),
        p1[0],
        p1[1],
        p2[0],
        p2[1],
        cal.uniqueness.det_ctc
    );
    if cal.motions_left_out > 0 {
        let _ = writeln!(
            out,
            "Motions left out for rotating too little: {}",
            cal.motions_left_out
        );
    }
    let ((angle_rms, angle_max), (axial_rms, axial_max)) = solvability_summary(cal);
    let _ = writeln!(
        out,
        "Solvability (Lemma 4, eq. 3.9): robot vs sensor rotation angle differ by {angle_rms:.4}° RMS, {angle_max:.4}° max; \
         translation along the axis by {axial_rms:.3} mm RMS, {axial_max:.3} mm max"
    );
    let _ = writeln!(
        out,
        "Residuals (each station's {} against the estimate): {:.4}° RMS rotation, {:.3} mm RMS translation",
        cal.setup.target_name(),
        cal.residuals.rms_rotation.to_degrees(),
        cal.residuals.rms_translation * 1e3
    );
    let outliers = cal.refinement.as_ref().map(|r| r.outliers.clone()).unwrap_or_default();
    if let Some(r) = &cal.refinement {
        let _ = writeln!(
            out,
            "Noise ({}): sensor {:.4}° / {:.3} mm, robot {:.4}° / {:.3} mm (σ per axis)",
            if r.noise_estimated {
                "sensor estimated from the residuals"
            } else {
                "as given"
            },
            r.noise.sensor_rot.to_degrees(),
            r.noise.sensor_trans * 1e3,
            r.noise.robot_rot.to_degrees(),
            r.noise.robot_trans * 1e3
        );
        if outliers.is_empty() {
            let _ = writeln!(out, "Outliers: none");
        } else {
            let rows: Vec<String> = outliers.iter().map(|i| (i + 1).to_string()).collect();
            let _ = writeln!(
                out,
                "Outliers: stations {} disagree with the rest beyond the noise and were left out of the estimate",
                rows.join(", ")
            );
        }
    }
    let _ = writeln!(out, "  station  rotation [deg]  translation [mm]");
    for r in &cal.residuals.stations {
        let mark = if outliers.contains(&r.station) { "  outlier" } else { "" };
        let _ = writeln!(
            out,
            "  {:>7}  {:>14.4}  {:>16.3}{mark}",
            r.station + 1,
            r.rotation.to_degrees(),
            r.translation * 1e3
        );
    }
    for note in &cal.method_notes {
        let _ = writeln!(out, "note: {note}");
    }
    if !cal.warnings.is_empty() {
        let _ = writeln!(out);
        for w in &cal.warnings {
            let _ = writeln!(out, "warning: {}", w.message);
        }
    }
    out
}

/// `--method all` as JSON: one full report per method, or `{"method", "error"}` for a method that failed.
pub fn json_comparison(all: &[Result<Calibration, HandEyeError>]) -> Value {
    let items = all.iter().zip(handeye::Method::ALL).map(|(r, m)| match r {
        Ok(cal) => json_report(cal),
        Err(e) => json!({"method": m.name(), "error": e.to_string()}),
    });
    Value::Array(items.collect())
}

/// `--method all` as text: the methods side by side, and how far each is from the first.
pub fn text_comparison(all: &[Result<Calibration, HandEyeError>]) -> String {
    let mut out = String::new();
    let first = all.iter().flatten().next();
    if let Some(c) = first {
        let _ = writeln!(
            out,
            "Hand-eye calibration, {} setup: {} stations, {} motions; X = {}, every method on the same motions\n",
            c.setup,
            c.stations,
            c.motions_used,
            c.setup.transform_name()
        );
    }
    let _ = writeln!(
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
    for (r, m) in all.iter().zip(handeye::Method::ALL) {
        match r {
            Ok(c) => {
                let t = c.transform.translation;
                let [w, x, y, z] = c.transform.quaternion_wxyz();
                let (d_rot, d_t) = first.map_or((0.0, 0.0), |f| {
                    (
                        f.transform.rotation_distance(&c.transform).to_degrees(),
                        f.transform.translation_distance(&c.transform) * 1e3,
                    )
                });
                let _ = writeln!(
                    out,
                    "{:<11} {:>10.6} {:>10.6} {:>10.6}  {w:>9.6} {x:>9.6} {y:>9.6} {z:>9.6}  {:>10.4} {:>10.3}  {d_rot:>10.4} {d_t:>10.3}",
                    m.name(),
                    t.x,
                    t.y,
                    t.z,
                    c.residuals.rms_rotation.to_degrees(),
                    c.residuals.rms_translation * 1e3
                );
            }
            Err(e) => {
                let _ = writeln!(out, "{:<11} failed: {e}", m.name());
            }
        }
    }
    if let Some(f) = first {
        let _ = writeln!(
            out,
            "\nres: RMS residuals of {} over the stations; Δ: distance from {}'s X.",
            f.setup.target_name(),
            f.method
        );
        for note in all.iter().flatten().flat_map(|c| &c.method_notes) {
            let _ = writeln!(out, "note: {note}");
        }
        for w in &f.warnings {
            let _ = writeln!(out, "warning: {}", w.message);
        }
    }
    out
}

/// Roll, pitch and yaw of URDF's fixed-axis convention, `R = Rz(yaw) Ry(pitch) Rx(roll)`, radians. At
/// pitch = ±90° only roll ± yaw is defined; yaw is then reported as 0.
pub fn urdf_rpy(r: &nalgebra::Matrix3<f64>) -> [f64; 3] {
    let pitch = (-r[(2, 0)]).atan2((r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt());
    if pitch.cos() > 1e-9 {
        [r[(2, 1)].atan2(r[(2, 2)]), pitch, r[(1, 0)].atan2(r[(0, 0)])]
    } else {
        let sign = -r[(2, 0)].signum();
        [(sign * r[(0, 1)]).atan2(r[(1, 1)]), pitch, 0.0]
    }
}

/// Frame names for the ROS outputs.
pub struct Frames<'a> {
    /// The parent frame (X maps child points into it).
    pub parent: &'a str,
    /// The child frame.
    pub child: &'a str,
}

/// A `static_transform_publisher` command and a ROS 2 launch snippet publishing X.
pub fn ros2_report(cal: &Calibration, frames: &Frames) -> String {
    let t = cal.transform.translation;
    let [w, x, y, z] = cal.transform.quaternion_wxyz();
    let (p, c) = (frames.parent, frames.child);
    let args = format!(
        "--x {} --y {} --z {} --qx {x} --qy {y} --qz {z} --qw {w} --frame-id {p} --child-frame-id {c}",
        t.x, t.y, t.z
    );
    let quoted: Vec<String> = args.split(' ').map(|a| format!("'{a}'")).collect();
    format!(
        "# {} from handeye ({} setup, method {}): {} → {}\nros2 run tf2_ros static_transform_publisher {args}\n\n\
         # In a ROS 2 Python launch file:\n\
         from launch import LaunchDescription\nfrom launch_ros.actions import Node\n\n\
         def generate_launch_description():\n    return LaunchDescription([\n        Node(\n            package='tf2_ros',\n\
         \x20           executable='static_transform_publisher',\n            name='handeye_{c}',\n\
         \x20           arguments=[{}],\n        ),\n    ])\n",
        cal.setup.transform_name(),
        cal.setup,
        cal.method,
        p,
        c,
        quoted.join(", ")
    )
}

/// A URDF fixed `<joint>` placing the child frame in the parent frame by X.
pub fn urdf_report(cal: &Calibration, frames: &Frames) -> String {
    let t = cal.transform.translation;
    let [r, p, y] = urdf_rpy(&cal.transform.rotation);
    format!(
        "<!-- {} from handeye ({} setup, method {}); rpy is URDF's fixed-axis roll-pitch-yaw, radians -->\n\
         <joint name=\"{parent}_to_{child}\" type=\"fixed\">\n  <parent link=\"{parent}\"/>\n  <child link=\"{child}\"/>\n\
         \x20 <origin xyz=\"{} {} {}\" rpy=\"{r} {p} {y}\"/>\n</joint>\n",
        cal.setup.transform_name(),
        cal.setup,
        cal.method,
        t.x,
        t.y,
        t.z,
        parent = frames.parent,
        child = frames.child
    )
}

fn next_motion_text(d: &handeye::diagnosis::Diagnosis, setup: Setup) -> Option<String> {
    let k = d.next_axis?;
    Some(format!(
        "the next station worth recording rotates the wrist by 30° or more about [{:.2}, {:.2}, {:.2}] in the {} \
         frame, the axis the motions so far cover least",
        k.x,
        k.y,
        k.z,
        setup.motion_frame()
    ))
}

/// `handeye check` as JSON: `verdict`, `findings` (`kind`, `stations` 1-based, `message`) and, when the
/// verdict is not ok, `next_motion`.
pub fn check_json(d: &handeye::diagnosis::Diagnosis, setup: Setup) -> Value {
    let findings: Vec<Value> = d
        .findings
        .iter()
        .map(|f| {
            json!({
                "kind": f.kind,
                "stations": f.stations.iter().map(|i| i + 1).collect::<Vec<_>>(),
                "message": f.message,
                "severity": f.severity.name(),
            })
        })
        .collect();
    let next = if d.verdict() == "ok" {
        Value::Null
    } else {
        d.next_axis.map_or(
            Value::Null,
            |k| json!({"axis": [k.x, k.y, k.z], "frame": setup.motion_frame(), "message": next_motion_text(d, setup)}),
        )
    };
    json!({"verdict": d.verdict(), "findings": findings, "next_motion": next})
}

/// `handeye check` for a person.
pub fn check_text(d: &handeye::diagnosis::Diagnosis, setup: Setup) -> String {
    let mut out = String::new();
    for f in &d.findings {
        let level = f.severity.name();
        let _ = writeln!(out, "{level} [{}]: {}", f.kind, f.message);
    }
    let verdict = match d.verdict() {
        "ok" => "Verdict: ok — nothing found that would make the answer wrong or poorly determined.",
        "warning" => "Verdict: warning — an answer can be computed, but read the findings above first.",
        _ => "Verdict: fail — fix the data before trusting any answer.",
    };
    let _ = writeln!(out, "{verdict}");
    if d.verdict() != "ok"
        && let Some(t) = next_motion_text(d, setup)
    {
        let _ = writeln!(out, "Next: {t}.");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    fn from_rpy([r, p, y]: [f64; 3]) -> nalgebra::Matrix3<f64> {
        *(Rotation3::from_axis_angle(&Vector3::z_axis(), y)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), r))
        .matrix()
    }

    #[test]
    fn rpy_round_trips_including_gimbal_lock() {
        let h = std::f64::consts::FRAC_PI_2;
        for rpy in [
            [0.1, 0.2, 0.3],
            [-2.0, 1.0, 3.0],
            [0.5, h, 0.0],
            [0.5, -h, 0.0],
            [3.0, -0.3, -2.9],
            [0.0, 0.0, 0.0],
        ] {
            let m = from_rpy(rpy);
            let back = from_rpy(urdf_rpy(&m));
            assert!((back - m).abs().max() < 1e-12, "{rpy:?}");
        }
        // nalgebra's own euler_angles uses the same convention away from gimbal lock.
        let m = from_rpy([0.1, 0.2, 0.3]);
        let (r, p, y) = Rotation3::from_matrix_unchecked(m).euler_angles();
        let ours = urdf_rpy(&m);
        assert!((ours[0] - r).abs() < 1e-12 && (ours[1] - p).abs() < 1e-12 && (ours[2] - y).abs() < 1e-12);
    }
}
