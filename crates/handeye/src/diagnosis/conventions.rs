//! Convention mistakes other than units: inverted robot or sensor poses, and quaternions written
//! x y z w but read w x y z. Lemma 4 cannot see inverted poses (A and its inverse rotate by the same
//! angle), but the residuals can: a reading that fits must cut both residuals by half and one of them
//! fourfold, or one tenfold without raising the other by more than a fifth.

use super::findings::{Finding, Mistake};
use super::readings::{Hypothesis, judged, reorder_quaternion, transposed, undone};
use crate::calibration::{Calibration, RmsResiduals};
use crate::station::{PoseSide, Setup, Station};

/// The readings tried.
const HYPOTHESES: [Hypothesis; 8] = [
    Hypothesis {
        mistake: Mistake::InvertedPoses { side: PoseSide::Robot },
        undo: |s| Station {
            base_T_gripper: s.base_T_gripper.inverse(),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::InvertedPoses { side: PoseSide::Sensor },
        undo: |s| Station {
            sensor_T_target: s.sensor_T_target.inverse(),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::QuaternionOrder { side: PoseSide::Robot },
        undo: |s| Station {
            base_T_gripper: reorder_quaternion(&s.base_T_gripper),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::QuaternionOrder { side: PoseSide::Sensor },
        undo: |s| Station {
            sensor_T_target: reorder_quaternion(&s.sensor_T_target),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::QuaternionOrderBoth,
        undo: |s| Station {
            base_T_gripper: reorder_quaternion(&s.base_T_gripper),
            sensor_T_target: reorder_quaternion(&s.sensor_T_target),
        },
    },
    Hypothesis {
        mistake: Mistake::TransposedRotations { side: PoseSide::Robot },
        undo: |s| Station {
            base_T_gripper: transposed(&s.base_T_gripper),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::TransposedRotations { side: PoseSide::Sensor },
        undo: |s| Station {
            sensor_T_target: transposed(&s.sensor_T_target),
            ..*s
        },
    },
    Hypothesis {
        mistake: Mistake::TransposedRotationsBoth,
        undo: |s| Station {
            base_T_gripper: transposed(&s.base_T_gripper),
            sensor_T_target: transposed(&s.sensor_T_target),
        },
    },
];

/// Residuals at this level (radians, metres) are rounding: data that fit so have no mistake to
/// find, and any reading fits them as well (three exact stations fit several).
const EXACT_FIT: f64 = 1e-9;

/// Whether a solution looks like a real set-up: the transform on the gripper side (a mounting, within
/// reach of the flange) shorter than the one on the base side.
pub(super) fn plausible(cal: &Calibration) -> bool {
    let (gripper_side, base_side) = match cal.setup {
        Setup::EyeInHand => (&cal.transform, &cal.target),
        Setup::EyeToHand => (&cal.target, &cal.transform),
    };
    gripper_side.translation.norm() <= base_side.translation.norm()
}

/// A reading that fits, with how much better (the product of both residual ratios).
struct Fit {
    gain: f64,
    mistake: Mistake,
    read_so: RmsResiduals,
    plausible: bool,
}

/// The convention mistake that explains the data far better than they fit as given, if any.
pub(super) fn convention_mistake(stations: &[Station], setup: Setup, as_given: RmsResiduals) -> Option<Finding> {
    best_reading(
        HYPOTHESES.iter().map(|h| (h.mistake, undone(stations, h))),
        setup,
        as_given,
    )
}

/// Of the stations read other ways (each with the mistake it undoes), the one that fits far better
/// than `as_given`, if any.
pub(super) fn best_reading(
    readings: impl Iterator<Item = (Mistake, Vec<Station>)>,
    setup: Setup,
    as_given: RmsResiduals,
) -> Option<Finding> {
    let (r0, t0) = (as_given.rotation, as_given.translation);
    if r0 < EXACT_FIT && t0 < EXACT_FIT {
        return None;
    }
    let fitting: Vec<Fit> = readings
        .filter_map(|(mistake, stations)| {
            let cal = judged(&stations, setup)?;
            let (r1, t1) = (cal.residuals.rms_rotation, cal.residuals.rms_translation);
            // Both residuals halve and one falls fourfold; or one falls tenfold and the other grows
            // by a fifth at most (x y z w on both sides moves the translations only: the rotation
            // residuals stay as they are, to rounding).
            let fits = (r1 * 2.0 < r0 && t1 * 2.0 < t0 && (r1 * 4.0 < r0 || t1 * 4.0 < t0))
                || (r1 <= 1.2 * r0 && t1 <= 1.2 * t0 && (r1 * 10.0 < r0 || t1 * 10.0 < t0));
            fits.then(|| Fit {
                gain: (r0 / r1.max(1e-300)).min(1e12) * (t0 / t1.max(1e-300)).min(1e12),
                mistake,
                read_so: cal.residuals.rms(),
                plausible: plausible(&cal),
            })
        })
        .collect();
    // Inverted robot poses and inverted sensor poses explain the same data equally well, with X and
    // the second constant trading places (and both explain data of the other setup). The reading whose
    // gripper-side transform is the shorter, as mountings are, is taken; a near tie in fit is decided
    // by that.
    let top = fitting.iter().map(|f| f.gain).fold(0.0, f64::max);
    let near_top: Vec<&Fit> = fitting.iter().filter(|f| f.gain >= 0.5 * top).collect();
    // A near tie between readings that are not the inverted pair is no finding: the data cannot
    // tell which mistake, if any, was made.
    let inverted = |f: &&Fit| matches!(f.mistake, Mistake::InvertedPoses { .. });
    if near_top.len() > 1 && !near_top.iter().all(inverted) {
        return None;
    }
    let pick = near_top.iter().max_by(|a, b| {
        (a.plausible, a.gain)
            .partial_cmp(&(b.plausible, b.gain))
            .unwrap_or(std::cmp::Ordering::Equal)
    })?;
    Some(Finding::Convention {
        mistake: pick.mistake,
        others_fit_too: near_top.len() > 1 && matches!(pick.mistake, Mistake::InvertedPoses { .. }),
        as_given,
        read_so: pick.read_so,
    })
}
