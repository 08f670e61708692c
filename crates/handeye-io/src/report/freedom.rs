//! What the motions determined of X and what was held at a known value (a SCARA's or a gantry's
//! run): the report's `motion_class` and `constraints`.

use super::units::{deg, mm};
use handeye::{Freedom, HeldBy, Known, MotionClass};
use serde::Serialize;

/// The class of the motions, and for parallel axes their common axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionClassReport {
    /// `general`, `parallel-rotation-axes` or `translation-only`.
    pub class: &'static str,
    /// Degrees of freedom of X the motions leave free (0, 1 or 3).
    pub free_dof: usize,
    /// The common axis k in the base frame (parallel axes only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis_base: Option<[f64; 3]>,
    /// k in the gripper frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis_gripper: Option<[f64; 3]>,
    /// k in the sensor's frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis_sensor: Option<[f64; 3]>,
    /// The largest angle between two motion axes, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub largest_axis_angle_deg: Option<f64>,
    /// The σ the data alone give X's translation along k, mm (null: unbounded).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_sigma_mm: Option<Option<f64>>,
    /// The largest σ of X's translation across k, mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub determined_sigma_mm: Option<f64>,
}

/// One value held where the motions leave X free, or a known value given and not needed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    /// `target_height`, `sensor_offset`, `target_position` or `sensor_position` as given; `free`
    /// when nothing was given and the value is the documented one.
    pub quantity: &'static str,
    /// `target` or `sensor`: whose origin.
    pub object: &'static str,
    /// The frame the direction is in (the one that object is fixed in): `base` or `gripper`;
    /// null when not used.
    pub frame: Option<&'static str>,
    /// Unit direction held along; null when not used.
    pub direction: Option<[f64; 3]>,
    /// The coordinate held along it, metres (a position's first coordinate when not used).
    pub value_m: f64,
    /// Its 1σ, mm, as the user gave it; null: taken as exact (or free).
    pub sigma_mm: Option<f64>,
    /// `user`, or `free`: not determined, held at 0 by `--allow-undetermined`; X means nothing
    /// along it.
    pub source: &'static str,
    /// Whether it was used (a known value is not used where the motions determine X).
    pub used: bool,
}

/// The report's `motion_class` and `constraints`.
pub(crate) fn freedom_report(f: &Freedom) -> (MotionClassReport, Vec<ConstraintReport>) {
    let mut class = MotionClassReport {
        class: f.class.name(),
        free_dof: f.class.free_dof(),
        axis_base: None,
        axis_gripper: None,
        axis_sensor: None,
        largest_axis_angle_deg: None,
        free_sigma_mm: None,
        determined_sigma_mm: None,
    };
    if let MotionClass::ParallelAxes(p) = f.class {
        class.axis_base = Some(p.axis_base);
        class.axis_gripper = Some(p.axis_gripper);
        class.axis_sensor = Some(p.axis_sensor);
        class.largest_axis_angle_deg = Some(deg(p.largest_axis_angle));
        class.free_sigma_mm = Some(p.free_sigma.is_finite().then(|| mm(p.free_sigma)));
        class.determined_sigma_mm = Some(mm(p.determined_sigma));
    }
    let mut held: Vec<ConstraintReport> = f
        .held
        .iter()
        .map(|h| ConstraintReport {
            quantity: h.known.map_or("free", |k| k.name()),
            object: h.object.name(),
            frame: Some(h.frame.name()),
            direction: Some(h.direction),
            value_m: h.value,
            sigma_mm: h.sigma.map(mm),
            source: match h.by {
                HeldBy::User => "user",
                HeldBy::Free => "free",
            },
            used: true,
        })
        .collect();
    if let Some(c) = f.unused {
        let (object, value) = match c.known {
            Known::TargetHeight(v) => ("target", vec![v]),
            Known::SensorOffset(v) => ("sensor", vec![v]),
            Known::TargetPosition(p) => ("target", p.to_vec()),
            Known::SensorPosition(p) => ("sensor", p.to_vec()),
        };
        held.push(ConstraintReport {
            quantity: c.known.name(),
            object,
            frame: None,
            direction: None,
            value_m: value[0],
            sigma_mm: c.sigma.map(mm),
            source: "user",
            used: false,
        });
    }
    (class, held)
}
