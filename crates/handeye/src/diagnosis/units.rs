//! Unit mix-ups: one side's translations in millimetres where metres are read, or the other way.
//!
//! Scaling translations leaves rotation residuals unchanged, so a reading that fits must cut the
//! translation residual fourfold without worsening the rotation's. Which side is off is ambiguous
//! (sensor ÷ 1000 and robot × 1000 fit alike), so translation residuals are compared relative to the
//! sensor's translations, and the reading that leaves sensor distances plausible in metres (2 cm to
//! 10 m) is preferred.

use super::findings::{Finding, Mistake};
use super::readings::{Hypothesis, judged_residuals, scaled, undone};
use crate::calibration::RmsResiduals;
use crate::station::{PoseSide, Setup, Station};

/// The four readings tried.
const HYPOTHESES: [Hypothesis; 4] = [
    Hypothesis {
        mistake: Mistake::TranslationsInMillimetres { side: PoseSide::Sensor },
        undo: |s| Station {
            sensor_T_target: scaled(&s.sensor_T_target, 1e-3),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::TranslationsTooSmall { side: PoseSide::Sensor },
        undo: |s| Station {
            sensor_T_target: scaled(&s.sensor_T_target, 1e3),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::TranslationsInMillimetres { side: PoseSide::Robot },
        undo: |s| Station {
            base_T_gripper: scaled(&s.base_T_gripper, 1e-3),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::TranslationsTooSmall { side: PoseSide::Robot },
        undo: |s| Station {
            base_T_gripper: scaled(&s.base_T_gripper, 1e3),
            ..*s
        },
    },
];

/// Sensor distances in metres this far apart are plausible (2 cm to 10 m).
const PLAUSIBLE_SENSOR_M: std::ops::RangeInclusive<f64> = 0.02..=10.0;

fn sensor_scale(stations: &[Station]) -> f64 {
    (stations
        .iter()
        .map(|s| s.sensor_T_target.translation.norm_squared())
        .sum::<f64>()
        / stations.len() as f64)
        .sqrt()
}

/// The unit mix-up that explains the data far better than they fit as given, if any.
pub(super) fn unit_mismatch(stations: &[Station], setup: Setup, as_given: RmsResiduals) -> Option<Finding> {
    let t0_rel = as_given.translation / sensor_scale(stations).max(1e-300);
    let mut best: Option<(f64, Mistake, RmsResiduals)> = None;
    for hypothesis in &HYPOTHESES {
        let rewritten = undone(stations, hypothesis);
        let Some(read_so) = judged_residuals(&rewritten, setup) else {
            continue;
        };
        let scale = sensor_scale(&rewritten);
        let t1_rel = read_so.translation / scale.max(1e-300);
        if t1_rel * 4.0 < t0_rel && read_so.rotation <= 1.2 * as_given.rotation + 1e-12 {
            let score = t1_rel * if PLAUSIBLE_SENSOR_M.contains(&scale) { 1.0 } else { 1e3 };
            if best.is_none_or(|b| score < b.0) {
                best = Some((score, hypothesis.mistake, read_so));
            }
        }
    }
    best.map(|(_, mistake, read_so)| Finding::Convention {
        mistake,
        others_fit_too: false,
        as_given,
        read_so,
    })
}
