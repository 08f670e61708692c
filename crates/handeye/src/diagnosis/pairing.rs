//! Robot and sensor poses paired with the wrong station (rows shuffled, a file one row short, two
//! recordings joined on the wrong key): every motion then rotates the robot and the sensor by
//! different angles, which Lemma 4 forbids whatever X is, and which no reading of units, order or
//! inversion explains (inverting a pose keeps its motions' angles).

use super::findings::Finding;
use crate::calibration::ANGLE_MISMATCH_WARN_DEG;
use crate::motion::select_pairs;
use crate::rotation::angle;
use crate::station::Station;

/// Motions compared at most: every pair up to 64 stations, a spread sample beyond.
const MAX_PAIRS: usize = 2016;

/// The finding, when the RMS Lemma-4 mismatch over the motions is ten times what `solve` already
/// warns about: far beyond any noise (a robot and a camera agree on angles to a few hundredths of a
/// degree), and the mistake that makes the answer meaningless.
pub(super) fn mispaired(stations: &[Station]) -> Option<Finding> {
    let (mut sum, mut count) = (0.0, 0usize);
    let mut worst = (0.0f64, 0, 0);
    // The motions' own pairs (every pair up to the budget, a spread sample beyond): a loop over
    // every pair would be quadratic in a million stations.
    for (i, j) in select_pairs(stations, MAX_PAIRS) {
        let (si, sj) = (&stations[i], &stations[j]);
        let a = si.base_T_gripper.rotation.transpose() * sj.base_T_gripper.rotation;
        let b = si.sensor_T_target.rotation * sj.sensor_T_target.rotation.transpose();
        let d = (angle(&a) - angle(&b)).abs();
        sum += d * d;
        count += 1;
        if d > worst.0 {
            worst = (d, i.min(j), i.max(j));
        }
    }
    if count == 0 {
        return None;
    }
    let rms = (sum / count as f64).sqrt();
    (rms.to_degrees() > 10.0 * ANGLE_MISMATCH_WARN_DEG).then_some(Finding::MispairedPoses {
        rms,
        worst: worst.0,
        stations: (worst.1, worst.2),
    })
}
