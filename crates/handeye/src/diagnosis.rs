//! A diagnosis of a recording before anyone trusts an answer: too few stations, too little rotation,
//! parallel axes, and the convention mistakes that give a wrong answer with no other sign — mixed
//! units, inverted poses, a swapped quaternion order — and bad stations.
//!
//! Convention errors are found by trying the alternatives: the stations are rewritten as if the
//! mistake had been made (sensor or robot translations ×1000 or ÷1000, robot or sensor poses inverted,
//! quaternions read as x y z w), each version is solved in closed form (Park & Martin on at most
//! 2,000 motions), and one whose residuals are far smaller than the data's as given names the mistake.
//! Scaling translations leaves rotation residuals unchanged, so a unit mix-up must cut the translation
//! residual fourfold without worsening the rotation's; the other mistakes must cut both by half and
//! one of them fourfold. Lemma 4 cannot see inverted poses (A and its inverse rotate by the same
//! angle), but the residuals can.

use crate::calibration::{self, SolveOptions, prepare, solve_prepared};
use crate::error::HandEyeError;
use crate::solver::Method;
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::{Matrix3, Quaternion, SymmetricEigen, UnitQuaternion, Vector3};

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Worth knowing; the answer can still be trusted with care.
    Warning,
    /// The answer cannot be trusted.
    Fail,
}

impl Severity {
    /// `warning` or `fail`, as reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            Severity::Warning => "warning",
            Severity::Fail => "fail",
        }
    }
}

/// One thing found wrong with the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// `too-few-stations`, `small-rotations`, `parallel-axes`, `unit-mismatch`, `inverted-robot-poses`,
    /// `inverted-sensor-poses`, `quaternion-order` or `outlier-stations`.
    pub kind: &'static str,
    /// 0-based stations concerned (empty: all of them).
    pub stations: Vec<usize>,
    /// What to tell a person.
    pub message: String,
    /// How bad it is.
    pub severity: Severity,
}

/// The diagnosis of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnosis {
    /// Everything found.
    pub findings: Vec<Finding>,
    /// The rotation axis (unit, in [`Setup::motion_frame`]) least covered by the motions: rotating
    /// about it would shrink the uncertainty most.
    pub next_axis: Option<Vector3<f64>>,
}

impl Diagnosis {
    /// `ok`, `warning` or `fail`.
    pub fn verdict(&self) -> &'static str {
        self.findings
            .iter()
            .map(|f| f.severity)
            .max()
            .map_or("ok", Severity::name)
    }
}

fn closed_form(stations: &[Station], setup: Setup) -> Option<calibration::Calibration> {
    let options = SolveOptions {
        method: Method::Park,
        max_motions: 2000,
        ..Default::default()
    };
    solve_prepared(&prepare(stations, setup, &options).ok()?, Method::Park).ok()
}

fn closed_form_residuals(stations: &[Station], setup: Setup) -> Option<(f64, f64)> {
    closed_form(stations, setup).map(|c| (c.residuals.rms_rotation, c.residuals.rms_translation))
}

/// Whether a solution looks like a real set-up: the transform on the gripper side (a mounting, within
/// reach of the flange) shorter than the one on the base side.
fn plausible(cal: &calibration::Calibration) -> bool {
    let (gripper_side, base_side) = match cal.setup {
        Setup::EyeInHand => (&cal.transform, &cal.target),
        Setup::EyeToHand => (&cal.target, &cal.transform),
    };
    gripper_side.translation.norm() <= base_side.translation.norm()
}

fn rewrite(stations: &[Station], f: impl Fn(&Station) -> Station) -> Vec<Station> {
    stations.iter().map(f).collect()
}

/// The rotation as if its quaternion had been written x y z w but read as w x y z.
fn reorder_quaternion(t: &Transform) -> Transform {
    let [w, x, y, z] = t.quaternion_wxyz();
    // Read (w, x, y, z) from columns that held (x, y, z, w): the true quaternion is (z, w, x, y).
    let q = UnitQuaternion::from_quaternion(Quaternion::new(z, w, x, y));
    Transform::new(*q.to_rotation_matrix().matrix(), t.translation)
}

fn scaled(t: &Transform, s: f64) -> Transform {
    Transform::new(t.rotation, t.translation * s)
}

/// Diagnoses a recording for a setup.
pub fn diagnose(stations: &[Station], setup: Setup) -> Diagnosis {
    let mut findings = Vec::new();
    let mut next_axis = None;
    if stations.len() < calibration::MIN_STATIONS {
        findings.push(Finding {
            kind: "too-few-stations",
            stations: vec![],
            message: format!(
                "{} stations: at least {} are needed, and 15 or more give a trustworthy answer",
                stations.len(),
                calibration::MIN_STATIONS
            ),
            severity: Severity::Fail,
        });
        return Diagnosis { findings, next_axis };
    }
    let options = SolveOptions {
        max_motions: 2000,
        ..Default::default()
    };
    let mut as_given = None;
    match prepare(stations, setup, &options) {
        Err(e @ (HandEyeError::ParallelAxes { .. } | HandEyeError::NoRotation { .. })) => {
            let kind = if matches!(e, HandEyeError::NoRotation { .. }) {
                "small-rotations"
            } else {
                "parallel-axes"
            };
            // All axes along one line: any rotation about a perpendicular axis is the motion to add.
            if let HandEyeError::ParallelAxes { axis, .. } = &e {
                let k = Vector3::from(*axis);
                let helper = if k.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                next_axis = Some(k.cross(&helper).normalize());
            }
            findings.push(Finding {
                kind,
                stations: vec![],
                message: e.to_string(),
                severity: Severity::Fail,
            });
        }
        // Invalid poses: the caller's parser or `calibrate` reports those, with their station.
        Err(_) => return Diagnosis { findings, next_axis },
        Ok(p) => {
            as_given = solve_prepared(&p, Method::Park)
                .ok()
                .map(|c| (c.residuals.rms_rotation, c.residuals.rms_translation));
            let axes: Vec<Vector3<f64>> = p.problem.families.iter().map(|f| f.a.axis).collect();
            let scatter = axes.iter().fold(Matrix3::zeros(), |s, k| s + k * k.transpose());
            let eig = SymmetricEigen::new(scatter);
            let i = eig.eigenvalues.imin();
            next_axis = Some(eig.eigenvectors.column(i).into_owned());
            if p.uniqueness.is_near_parallel() {
                findings.push(Finding {
                    kind: "parallel-axes",
                    stations: vec![],
                    message: format!(
                        "the motion rotation axes are nearly parallel (at most {:.1}° apart): the rotation about them \
                         and the translation along them are poorly determined",
                        p.uniqueness.largest_axis_angle.to_degrees()
                    ),
                    severity: Severity::Warning,
                });
            }
            let largest = p
                .problem
                .families
                .iter()
                .map(|f| f.a.angle)
                .fold(0.0, f64::max)
                .to_degrees();
            let left_out = p.motions_formed - p.problem.families.len();
            if largest < 10.0 || left_out * 4 > p.motions_formed {
                findings.push(Finding {
                    kind: "small-rotations",
                    stations: vec![],
                    message: format!(
                        "the robot rotates little between stations (at most {largest:.1}°; {left_out} of {} motions \
                         below {:.1}°): rotations of 20° to 90° between stations determine X far better",
                        p.motions_formed,
                        calibration::DEFAULT_MIN_MOTION_ANGLE_DEG
                    ),
                    severity: Severity::Warning,
                });
            }
        }
    }
    if findings.iter().any(|f| f.severity == Severity::Fail) {
        return Diagnosis { findings, next_axis };
    }
    let Some((r0, t0)) = as_given else {
        return Diagnosis { findings, next_axis };
    };
    type Rewrite = fn(&Station) -> Station;
    // Unit mix-ups: which side is off is ambiguous (sensor ÷ 1000 and robot × 1000 fit alike), so
    // translation residuals are compared relative to the sensor's translations, and the reading that
    // leaves sensor distances plausible in metres (2 cm to 10 m) is preferred.
    let units: [(&str, Rewrite); 4] = [
        ("the sensor translations look like millimetres, not metres", |s| {
            Station {
                sensor_T_target: scaled(&s.sensor_T_target, 1e-3),
                ..*s
            }
        }),
        (
            "the sensor translations look 1000× too small (millimetres expected as metres?)",
            |s| Station {
                sensor_T_target: scaled(&s.sensor_T_target, 1e3),
                ..*s
            },
        ),
        ("the robot translations look like millimetres, not metres", |s| {
            Station {
                base_T_gripper: scaled(&s.base_T_gripper, 1e-3),
                ..*s
            }
        }),
        ("the robot translations look 1000× too small", |s| Station {
            base_T_gripper: scaled(&s.base_T_gripper, 1e3),
            ..*s
        }),
    ];
    let sensor_scale = |st: &[Station]| {
        (st.iter()
            .map(|s| s.sensor_T_target.translation.norm_squared())
            .sum::<f64>()
            / st.len() as f64)
            .sqrt()
    };
    let t0_rel = t0 / sensor_scale(stations).max(1e-300);
    let mut best: Option<(f64, &str, f64, f64)> = None;
    for (what, f) in units {
        let rewritten = rewrite(stations, f);
        let Some((r1, t1)) = closed_form_residuals(&rewritten, setup) else {
            continue;
        };
        let scale = sensor_scale(&rewritten);
        let t1_rel = t1 / scale.max(1e-300);
        let plausible = (0.02..=10.0).contains(&scale);
        if t1_rel * 4.0 < t0_rel && r1 <= 1.2 * r0 + 1e-12 {
            let score = t1_rel * if plausible { 1.0 } else { 1e3 };
            if best.is_none_or(|b| score < b.0) {
                best = Some((score, what, r1, t1));
            }
        }
    }
    let mut best = best.map(|(_, what, r1, t1)| (f64::INFINITY, "unit-mismatch", what, r1, t1));
    let others: [(&str, &str, Rewrite); 4] = [
        (
            "inverted-robot-poses",
            "the robot poses are inverted (gripper_T_base instead of base_T_gripper) — or the setup is the other one",
            |s| Station {
                base_T_gripper: s.base_T_gripper.inverse(),
                ..*s
            },
        ),
        (
            "inverted-sensor-poses",
            "the sensor poses are inverted (target_T_sensor instead of sensor_T_target)",
            |s| Station {
                sensor_T_target: s.sensor_T_target.inverse(),
                ..*s
            },
        ),
        (
            "quaternion-order",
            "the robot quaternions are in x y z w order, not w x y z",
            |s| Station {
                base_T_gripper: reorder_quaternion(&s.base_T_gripper),
                ..*s
            },
        ),
        (
            "quaternion-order",
            "the sensor quaternions are in x y z w order, not w x y z",
            |s| Station {
                sensor_T_target: reorder_quaternion(&s.sensor_T_target),
                ..*s
            },
        ),
    ];
    if best.is_none() {
        let mut fitting = Vec::new();
        for (kind, what, f) in others {
            let Some(cal) = closed_form(&rewrite(stations, f), setup) else {
                continue;
            };
            let (r1, t1) = (cal.residuals.rms_rotation, cal.residuals.rms_translation);
            let fits = r1 * 2.0 < r0 && t1 * 2.0 < t0 && (r1 * 4.0 < r0 || t1 * 4.0 < t0);
            let gain = (r0 / r1.max(1e-300)).min(1e12) * (t0 / t1.max(1e-300)).min(1e12);
            if fits {
                fitting.push((gain, kind, what, r1, t1, plausible(&cal)));
            }
        }
        // Inverted robot poses and inverted sensor poses explain the same data equally well, with X and
        // the second constant trading places (and both explain data of the other setup). The reading
        // whose gripper-side transform is the shorter, as mountings are, is taken; a near tie in fit
        // is decided by that.
        let top = fitting.iter().map(|f| f.0).fold(0.0, f64::max);
        let pick = fitting
            .iter()
            .filter(|f| f.0 >= 0.5 * top)
            .max_by(|a, b| (a.5, a.0).partial_cmp(&(b.5, b.0)).unwrap_or(std::cmp::Ordering::Equal));
        best = pick.map(|f| (f.0, f.1, f.2, f.3, f.4));
        if let Some(b) = &mut best
            && fitting.iter().filter(|f| f.0 >= 0.5 * top).count() > 1
            && b.1.starts_with("inverted")
        {
            b.2 = "the poses look inverted: either the robot poses (gripper_T_base instead of base_T_gripper) or the \
                   sensor poses (target_T_sensor instead of sensor_T_target), or the setup is the other one — the data \
                   fit all of these; this reading gives the shorter mounting";
        }
    }
    if let Some((_, kind, what, r1, t1)) = best {
        findings.push(Finding {
            kind,
            stations: vec![],
            message: format!(
                "{what}: read that way the stations agree to {:.3}° / {:.2} mm RMS, as given only to {:.3}° / {:.2} mm",
                r1.to_degrees(),
                t1 * 1e3,
                r0.to_degrees(),
                t0 * 1e3
            ),
            severity: Severity::Fail,
        });
        return Diagnosis { findings, next_axis };
    }
    if let Ok(cal) = calibration::calibrate(stations, setup, &SolveOptions::default())
        && let Some(r) = &cal.refinement
        && !r.outliers.is_empty()
    {
        let rows: Vec<String> = r.outliers.iter().map(|i| (i + 1).to_string()).collect();
        findings.push(Finding {
            kind: "outlier-stations",
            stations: r.outliers.clone(),
            message: format!(
                "stations {} disagree with the others beyond the noise (a mis-detected target, a pose read before \
                 the robot settled, or robot and sensor poses paired with the wrong station); the default method \
                 leaves them out",
                rows.join(", ")
            ),
            severity: Severity::Warning,
        });
    }
    Diagnosis { findings, next_axis }
}
