//! Truth-free accuracy: each station's sensor pose predicted by an answer solved without it.
//!
//! Residuals shrink as a fit bends to its own data; a station the fit never saw does not. Station j,
//! left out, is predicted from the answer (X, and the second constant Z) of the others: its target
//! pose `OBJⱼ = X⁻¹ · T6ⱼ⁻¹ · Z` (T6 as [`Setup::robot_pose`] gives it), compared with what the sensor
//! measured. Up to [`LEAVE_ONE_OUT_MAX`] stations each is left out alone; beyond, the stations are
//! dealt into [`FOLDS`] folds (station i into fold i mod 10), each solved without its fold.

use crate::calibration::residuals::rms;
use crate::calibration::{SolveOptions, calibrate};
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::Vector3;

/// Up to this many stations, every station is left out on its own.
pub const LEAVE_ONE_OUT_MAX: usize = 30;
/// Folds beyond [`LEAVE_ONE_OUT_MAX`] stations.
pub const FOLDS: usize = 10;

/// One station as the others predict it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldOutStation {
    /// 0-based station.
    pub station: usize,
    /// Its `sensor_T_target` as predicted without it (`None`: the others did not solve).
    pub predicted: Option<Transform>,
    /// Angle between prediction and measurement, radians.
    pub rotation: Option<f64>,
    /// Distance between them, metres.
    pub translation: Option<f64>,
    /// Whether the answer on every station left it out as an outlier (its error is then no
    /// measure of the answer, and is not in the RMS).
    pub outlier: bool,
}

/// Every station's prediction error, and their RMS over the stations the answer kept.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossValidation {
    /// How many solves: the number of stations (leave-one-out) or [`FOLDS`].
    pub folds: usize,
    /// One per station, in the order given.
    pub stations: Vec<HeldOutStation>,
    /// RMS rotation error, radians, over the stations predicted and not outliers.
    pub rms_rotation: f64,
    /// RMS translation error, metres.
    pub rms_translation: f64,
    /// How far each station's constant transform (`T6ᵢ · X · OBJᵢ`, with the answer on every
    /// station) lies from the answer's, metres, in its parent frame (the base eye-in-hand, the
    /// gripper eye-to-hand): where each station puts the board.
    pub spread: Vec<Vector3<f64>>,
}

/// Which fold each station goes to, and how many folds.
fn folds(n: usize) -> (usize, Vec<usize>) {
    if n <= LEAVE_ONE_OUT_MAX {
        (n, (0..n).collect())
    } else {
        (FOLDS, (0..n).map(|i| i % FOLDS).collect())
    }
}

/// Cross-validates `stations` as [`calibrate`] with `options` solves them; `x` and `target` are the
/// answer on every station and `outliers` the stations it left out.
pub fn cross_validate(
    stations: &[Station],
    setup: Setup,
    options: &SolveOptions,
    (x, target): (&Transform, &Transform),
    outliers: &[usize],
) -> CrossValidation {
    let (count, fold_of) = folds(stations.len());
    let solve_fold = |f: usize| {
        let kept: Vec<Station> = stations
            .iter()
            .zip(&fold_of)
            .filter(|&(_, &g)| g != f)
            .map(|(s, _)| *s)
            .collect();
        calibrate(&kept, setup, options).ok().map(|c| (c.transform, c.target))
    };
    let answers: Vec<Option<(Transform, Transform)>> = {
        use rayon::prelude::*;
        (0..count).into_par_iter().map(solve_fold).collect()
    };
    let outliers: std::collections::HashSet<usize> = outliers.iter().copied().collect();
    let held: Vec<HeldOutStation> = stations
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let predicted = answers[fold_of[i]].map(|(x, z)| x.inverse() * setup.robot_pose(s).inverse() * z);
            HeldOutStation {
                station: i,
                predicted,
                rotation: predicted.map(|p| p.rotation_distance(&s.sensor_T_target)),
                translation: predicted.map(|p| p.translation_distance(&s.sensor_T_target)),
                outlier: outliers.contains(&i),
            }
        })
        .collect();
    let counted = || held.iter().filter(|h| !h.outlier);
    let spread = crate::calibration::residuals::implied_targets(stations, setup, x)
        .iter()
        .map(|c| c.translation - target.translation)
        .collect();
    CrossValidation {
        folds: count,
        rms_rotation: rms(counted().filter_map(|h| h.rotation)),
        rms_translation: rms(counted().filter_map(|h| h.translation)),
        stations: held,
        spread,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::refine::NoiseModel;
    use crate::simulate::{SimulationConfig, simulate};

    #[test]
    fn clean_stations_are_predicted_exactly_and_a_bad_one_is_named() {
        for setup in [Setup::EyeInHand, Setup::EyeToHand] {
            let mut sim = simulate(&SimulationConfig {
                stations: 12,
                setup,
                seed: 4,
                ..SimulationConfig::default()
            })
            .unwrap();
            let cv = cross_validate(
                &sim.stations,
                setup,
                &SolveOptions::default(),
                (&sim.transform, &sim.target),
                &[],
            );
            assert_eq!(cv.folds, 12);
            assert!(cv.rms_translation < 1e-9 && cv.rms_rotation < 1e-9, "{cv:?}");
            assert!(cv.spread.iter().all(|s| s.norm() < 1e-9));
            // One station's sensor pose 5 mm off: it is the one the others predict worst.
            sim.stations[5].sensor_T_target.translation.x += 0.005;
            let cv = cross_validate(
                &sim.stations,
                setup,
                &SolveOptions::default(),
                (&sim.transform, &sim.target),
                &[],
            );
            let worst = cv
                .stations
                .iter()
                .max_by(|a, b| a.translation.unwrap().total_cmp(&b.translation.unwrap()))
                .unwrap();
            assert_eq!(worst.station, 5);
            assert!(worst.translation.unwrap() > 0.004);
        }
    }

    #[test]
    fn many_stations_go_into_ten_folds() {
        let sim = simulate(&SimulationConfig {
            stations: 45,
            noise: NoiseModel {
                sensor_rot: 1e-3,
                sensor_trans: 1e-3,
                ..NoiseModel::default()
            },
            seed: 9,
            ..SimulationConfig::default()
        })
        .unwrap();
        let cv = cross_validate(
            &sim.stations,
            Setup::EyeInHand,
            &SolveOptions::default(),
            (&sim.transform, &sim.target),
            &[3],
        );
        assert_eq!(cv.folds, FOLDS);
        assert!(cv.stations.iter().all(|h| h.predicted.is_some()));
        assert!(cv.stations[3].outlier && !cv.stations[4].outlier);
        // Predicted from ~40 others, a station's error is about its own noise: √3 mm in all.
        assert!(
            cv.rms_translation > 1e-3 && cv.rms_translation < 3e-3,
            "{}",
            cv.rms_translation
        );
    }
}
