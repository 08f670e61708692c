//! A recording plan as reported: the stations to drive to, what they are predicted to give, and
//! the curve over N; and its writers: text, a station file `solve` reads once the pictures are
//! taken, and URScript.

use super::model::TransformReport;
use serde::Serialize;

/// X's predicted uncertainty with some number of stations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PredictedSigma {
    /// Stations (recorded and planned).
    pub stations: usize,
    /// The root-sum-square of the translation 1σ, millimetres.
    pub translation_mm: f64,
    /// The root-sum-square of the rotation 1σ, degrees.
    pub rotation_deg: f64,
    /// The translation 1σ along X's parent-frame axes, millimetres.
    pub translation_1sigma_mm: [f64; 3],
    /// The rotation 1σ about X's parent-frame axes, degrees.
    pub rotation_1sigma_deg: [f64; 3],
}

/// One planned station.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanStationReport {
    /// The picture's name to take there (the station file's `image` column).
    pub image: String,
    /// The joint values, in [`PlanReport::joint_names`] order: radians, or metres for prismatic joints.
    pub joints: Vec<f64>,
    /// Forward kinematics of the joints.
    pub base_t_gripper: TransformReport,
    /// The board pose the camera is expected to see (from the rough X and board pose).
    pub sensor_t_target: TransformReport,
}

/// How many candidate views were drawn, and why the unusable ones were.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CandidateCounts {
    /// Drawn.
    pub tried: usize,
    /// Usable.
    pub usable: usize,
    /// Part of the board out of the picture or its margin.
    pub out_of_view: usize,
    /// Squares below the size asked for.
    pub too_small: usize,
    /// Beyond the tilt asked for.
    pub too_tilted: usize,
    /// Out of the robot's reach within its limits.
    pub unreachable: usize,
    /// Below the floor or in the keep-out box.
    pub blocked: usize,
}

/// The noise a plan was made for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanNoise {
    /// Corner noise σ, pixels.
    pub pixel_px: f64,
    /// Robot rotation noise σ, degrees.
    pub robot_rot_deg: f64,
    /// Robot translation noise σ, millimetres.
    pub robot_trans_mm: f64,
}

/// A recording plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanReport {
    /// `eye-in-hand` or `eye-to-hand`.
    pub setup: &'static str,
    /// The robot (a built-in model's name, or the kinematics file).
    pub robot: String,
    /// The board.
    pub target: String,
    /// The X planned with (rough, or the recording's answer with `--next`).
    pub x: TransformReport,
    /// The board pose planned with: `base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand.
    pub board_pose: TransformReport,
    /// The joints' names, chain order.
    pub joint_names: Vec<String>,
    /// Whether each joint is prismatic (its values metres, else radians).
    pub prismatic: Vec<bool>,
    /// Stations recorded before the plan (`plan --next`), 0 for a plan from nothing.
    pub recorded: usize,
    /// The stations, in the order to drive to them.
    pub stations: Vec<PlanStationReport>,
    /// X's predicted 1σ with the recorded stations and the plan.
    pub predicted: Option<PredictedSigma>,
    /// X's predicted 1σ with the recorded stations alone.
    pub before: Option<PredictedSigma>,
    /// X's predicted 1σ for the best k stations, as the choice grows: when more is not worth it.
    pub curve: Vec<PredictedSigma>,
    /// The candidate views.
    pub candidates: CandidateCounts,
    /// The largest change of any joint between neighbouring stations (from the start to the
    /// first too), degrees (millimetres for a prismatic joint).
    pub largest_joint_step_deg: f64,
    /// The noise planned for.
    pub noise: PlanNoise,
}

/// A pose as `--x` and `--board-pose` take it: x y z qw qx qy qz.
fn pose_words(t: &TransformReport) -> String {
    let q = &t.quaternion;
    [t.translation[0], t.translation[1], t.translation[2], q.w, q.x, q.y, q.z]
        .iter()
        .map(|v| format!("{v:.6}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn sigma_line(p: &PredictedSigma) -> String {
    format!(
        "{} stations: {:.3} mm, {:.4}° (1σ of X, root-sum-square over its axes)",
        p.stations, p.translation_mm, p.rotation_deg
    )
}

/// The plan in words.
pub fn plan_text(r: &PlanReport) -> String {
    let mut out = String::new();
    let n = r.stations.len();
    out += &format!("Plan: {n} stations for {} ({}), board {}\n", r.robot, r.setup, r.target);
    out += &format!(
        "Planned for corner noise {:.3} px and robot noise {:.3}° / {:.2} mm\n",
        r.noise.pixel_px, r.noise.robot_rot_deg, r.noise.robot_trans_mm
    );
    out += &format!("X planned with ({}): \"{}\"\n", r.x.name, pose_words(&r.x));
    out += &format!(
        "Board planned with ({}): \"{}\"\n",
        r.board_pose.name,
        pose_words(&r.board_pose)
    );
    if let Some(b) = &r.before {
        out += &format!("Recorded so far: {}\n", sigma_line(b));
    }
    match &r.predicted {
        Some(p) => out += &format!("Predicted with the plan: {}\n", sigma_line(p)),
        None => out += "Predicted with the plan: not determined\n",
    }
    if let (Some(b), Some(p)) = (&r.before, &r.predicted) {
        out += &format!(
            "Gain: {:.3} mm to {:.3} mm ({:.0}% less)\n",
            b.translation_mm,
            p.translation_mm,
            100.0 * (1.0 - p.translation_mm / b.translation_mm)
        );
    }
    if !r.curve.is_empty() {
        out += "More or fewer stations (the best k of the candidates):\n";
        let shown: Vec<&PredictedSigma> = r
            .curve
            .iter()
            .filter(|c| c.stations <= 6 || c.stations % 2 == 0 || c.stations == n)
            .collect();
        for c in shown {
            out += &format!(
                "  {:>3}: {:.3} mm  {:.4}°\n",
                c.stations, c.translation_mm, c.rotation_deg
            );
        }
    }
    let c = &r.candidates;
    out += &format!(
        "Candidate views: {} usable of {} drawn ({} out of view, {} squares too small, {} too tilted, {} out of reach, {} blocked)\n",
        c.usable, c.tried, c.out_of_view, c.too_small, c.too_tilted, c.unreachable, c.blocked
    );
    out += &format!(
        "Largest joint step between neighbouring stations: {:.1}°\n",
        r.largest_joint_step_deg
    );
    out += "Stations (joints in degrees):\n";
    for s in &r.stations {
        let joints: Vec<String> = s
            .joints
            .iter()
            .zip(&r.prismatic)
            .map(|(v, p)| {
                if *p {
                    format!("{:.1}mm", v * 1e3)
                } else {
                    format!("{:.2}", v.to_degrees())
                }
            })
            .collect();
        out += &format!("  {}: {}\n", s.image, joints.join(" "));
    }
    out
}

/// The plan as a station file: the core robot columns, `image` (the picture to take there), and
/// one column per joint under its name (radians, or metres), which `fk` and `--robot-joints` read.
pub fn plan_csv(r: &PlanReport) -> String {
    let mut header: Vec<String> = crate::layout::COLUMNS[..7].iter().map(|c| c.to_string()).collect();
    header.push("image".into());
    header.extend(r.joint_names.iter().cloned());
    let mut csv = header
        .iter()
        .map(|h| crate::write::csv_field(h))
        .collect::<Vec<_>>()
        .join(",")
        + "\n";
    for s in &r.stations {
        let t = &s.base_t_gripper;
        let q = &t.quaternion;
        let mut fields: Vec<String> = t
            .translation
            .iter()
            .chain(&[q.w, q.x, q.y, q.z])
            .map(f64::to_string)
            .collect();
        fields.push(crate::write::csv_field(&s.image));
        fields.extend(s.joints.iter().map(f64::to_string));
        csv += &(fields.join(",") + "\n");
    }
    csv
}

/// The plan as a URScript program: one `movej` per station in order, each followed by a pause for
/// the picture. `None` for a robot that is not a six-joint arm.
pub fn urscript(r: &PlanReport) -> Option<String> {
    if r.joint_names.len() != 6 || r.prismatic.iter().any(|p| *p) {
        return None;
    }
    let mut s = String::from(
        "# handeye plan: drive to each station, stop, take the picture named in the comment.\n\
         # Joint values in radians, as movej takes them. Check the path is clear before running.\n\
         def handeye_plan():\n",
    );
    for st in &r.stations {
        let q: Vec<String> = st.joints.iter().map(|v| format!("{v:.6}")).collect();
        // The image name goes into a comment: only characters that cannot end it or start code.
        let name: String = st
            .image
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._-/".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        s += &format!("  # {name}\n  movej([{}], a=0.8, v=0.5)\n  sleep(1.0)\n", q.join(", "));
    }
    s += "end\nhandeye_plan()\n";
    Some(s)
}
