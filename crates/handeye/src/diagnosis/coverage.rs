//! Coverage: are there enough stations, do they rotate enough, about axes far enough apart (Theorem 4),
//! and which rotation axis would help most next.

use super::findings::Finding;
use crate::calibration::{DEFAULT_MIN_MOTION_ANGLE_DEG, MIN_STATIONS, Preparations};
use crate::error::{HandEyeError, Undetermined};
use crate::station::Setup;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Below this largest motion rotation (degrees) the robot is said to rotate little.
const SMALL_ROTATION_DEG: f64 = 10.0;

/// What the coverage check found.
pub(super) struct Coverage {
    pub(super) findings: Vec<Finding>,
    /// The rotation axis the motions cover least.
    pub(super) next_axis: Option<Vector3<f64>>,
}

/// Too few stations for any method, as a finding.
pub(super) fn too_few(stations: usize) -> Option<Finding> {
    (stations < MIN_STATIONS).then_some(Finding::TooFewStations {
        got: stations,
        need: MIN_STATIONS,
    })
}

/// Rotation and axis coverage of the stations as prepared for `budget` motions. Invalid poses give no
/// finding: the reader or `calibrate` reports those, with their station.
pub(super) fn coverage(preparations: &mut Preparations, setup: Setup, budget: usize) -> Coverage {
    let p = match preparations.get(setup, budget) {
        Ok(p) => p,
        Err(HandEyeError::Undetermined(u)) => {
            // All axes along one line: any rotation about a perpendicular axis is the motion to add.
            let next_axis = match &u {
                Undetermined::ParallelAxes { axis, .. } => {
                    let k = Vector3::from(*axis);
                    let helper = if k.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                    Some(k.cross(&helper).normalize())
                }
                _ => None,
            };
            return Coverage {
                findings: vec![Finding::Undetermined(u)],
                next_axis,
            };
        }
        Err(_) => {
            return Coverage {
                findings: vec![],
                next_axis: None,
            };
        }
    };
    let families = &p.problem.families;
    let scatter = families
        .iter()
        .fold(Matrix3::zeros(), |s, f| s + f.a.axis * f.a.axis.transpose());
    let next_axis = SymmetricEigen::try_new(scatter, f64::EPSILON, crate::rotation::MAX_SWEEPS)
        .map(|eig| eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned());
    let mut findings = vec![];
    if p.uniqueness.is_near_parallel() {
        findings.push(Finding::NearParallelAxes {
            largest_axis_angle: p.uniqueness.largest_axis_angle,
        });
    }
    let largest_angle = families.iter().map(|f| f.a.angle).fold(0.0, f64::max);
    let left_out = p.motions_formed - families.len();
    if largest_angle.to_degrees() < SMALL_ROTATION_DEG || left_out * 4 > p.motions_formed {
        findings.push(Finding::SmallRotations {
            largest_angle,
            left_out,
            formed: p.motions_formed,
            min_angle: DEFAULT_MIN_MOTION_ANGLE_DEG.to_radians(),
        });
    }
    Coverage { findings, next_axis }
}
