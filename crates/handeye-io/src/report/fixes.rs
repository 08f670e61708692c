//! The option setting that undoes what a finding or warning names: the setup, a side's units, a
//! side's quaternion order, the joints' angle unit. Named by role (`FixOption`), as the request
//! layer names options; each front end spells it (`--robot-units mm`, `robot_units='mm'`).

use handeye::{Finding, Mistake, PoseSide, Warning};
use serde::Serialize;

/// An option a fix sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FixOption {
    /// Eye-in-hand or eye-to-hand.
    Setup,
    /// The robot's translations' unit.
    RobotUnits,
    /// The sensor's translations' unit.
    SensorUnits,
    /// The robot's rotation columns.
    RobotRotation,
    /// The sensor's rotation columns.
    SensorRotation,
    /// The joints' angle unit.
    Angles,
}

impl FixOption {
    /// The role's name in reports (Python's keyword).
    pub fn name(self) -> &'static str {
        match self {
            FixOption::Setup => "setup",
            FixOption::RobotUnits => "robot_units",
            FixOption::SensorUnits => "sensor_units",
            FixOption::RobotRotation => "robot_rotation",
            FixOption::SensorRotation => "sensor_rotation",
            FixOption::Angles => "angles",
        }
    }
}

/// One option setting that fixes a finding or a warning.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct FixReport {
    /// The option, by role.
    #[serde(serialize_with = "option_name")]
    pub option: FixOption,
    /// Its value, as both front ends write it.
    pub value: String,
}

fn option_name<S: serde::Serializer>(o: &FixOption, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(o.name())
}

fn fix(option: FixOption, value: &str) -> FixReport {
    FixReport {
        option,
        value: value.to_string(),
    }
}

fn units(side: PoseSide) -> FixOption {
    match side {
        PoseSide::Robot => FixOption::RobotUnits,
        PoseSide::Sensor => FixOption::SensorUnits,
    }
}

fn rotation(side: PoseSide) -> FixOption {
    match side {
        PoseSide::Robot => FixOption::RobotRotation,
        PoseSide::Sensor => FixOption::SensorRotation,
    }
}

/// The settings that undo a convention mistake, when an option can (inverted poses and transposed
/// matrices are fixed in the data, as no option reads them so).
fn mistake(m: Mistake) -> Vec<FixReport> {
    match m {
        Mistake::TranslationsInMillimetres { side } => vec![fix(units(side), "mm")],
        Mistake::TranslationsTooSmall { side } => vec![fix(units(side), "m")],
        Mistake::QuaternionOrder { side } => vec![fix(rotation(side), "quaternion-xyzw")],
        Mistake::QuaternionOrderBoth => vec![
            fix(FixOption::RobotRotation, "quaternion-xyzw"),
            fix(FixOption::SensorRotation, "quaternion-xyzw"),
        ],
        Mistake::JointAngleUnit { degrees } => vec![fix(FixOption::Angles, if degrees { "deg" } else { "rad" })],
        _ => vec![],
    }
}

/// What fixes a finding.
pub(super) fn for_finding(f: &Finding) -> Vec<FixReport> {
    match f {
        Finding::Convention { mistake: m, .. } => mistake(*m),
        Finding::SetupMismatch { fits, .. } => vec![fix(FixOption::Setup, fits.name())],
        _ => vec![],
    }
}

/// What fixes a warning.
pub(super) fn for_warning(w: &Warning) -> Vec<FixReport> {
    match w {
        Warning::SetupMismatch { fits, .. } => vec![fix(FixOption::Setup, fits.name())],
        _ => vec![],
    }
}

/// Each message with fixes gets them appended, as `spell` writes them: ` (fix: --setup eye-to-hand)`.
pub(super) fn spelled(message: &mut String, fixes: &[FixReport], spell: &dyn Fn(&FixReport) -> String) {
    if !fixes.is_empty() {
        let words: Vec<String> = fixes.iter().map(spell).collect();
        message.push_str(&format!(" (fix: {})", words.join(" ")));
    }
}
