//! The stations read another way: the hypotheses of a convention mistake, each a rewrite of every
//! station, and the closed form that says how well a reading fits.

use super::findings::Mistake;
use crate::calibration::{Calibration, ML_MAX_MOTIONS, Preparations, RmsResiduals, SolveOptions, solve_prepared};
use crate::methods::Method;
use crate::station::{Setup, Station};
use crate::transform::Transform;
use nalgebra::{Quaternion, UnitQuaternion};

/// The diagnosis solves as the default method would, with the motion budget the rule gives it
/// ([`SolveOptions::motion_budget`]): at most [`ML_MAX_MOTIONS`], for the closed forms too.
pub(super) fn screening() -> SolveOptions {
    SolveOptions {
        max_motions: ML_MAX_MOTIONS,
        ..SolveOptions::default()
    }
}

/// The method that judges readings: a closed form, fast, and unbiased by any outlier logic.
pub(super) const JUDGE: Method = Method::Park;

/// One hypothesis: the mistake, and how to undo it on a station.
pub(super) struct Hypothesis {
    pub(super) mistake: Mistake,
    pub(super) undo: fn(&Station) -> Station,
}

/// The stations with a hypothesis' mistake undone.
pub(super) fn undone(stations: &[Station], hypothesis: &Hypothesis) -> Vec<Station> {
    stations.iter().map(hypothesis.undo).collect()
}

/// [`JUDGE`]'s calibration of stations, or `None` when they determine none.
pub(super) fn judged(stations: &[Station], setup: Setup) -> Option<Calibration> {
    let options = screening();
    let mut preparations = Preparations::new(stations, &options);
    solve_prepared(preparations.get(setup, options.motion_budget(JUDGE)).ok()?, JUDGE).ok()
}

/// [`judged`]'s residuals.
pub(super) fn judged_residuals(stations: &[Station], setup: Setup) -> Option<RmsResiduals> {
    judged(stations, setup).map(|c| c.residuals.rms())
}

/// The rotation as if its quaternion had been written x y z w but read as w x y z.
pub(super) fn reorder_quaternion(t: &Transform) -> Transform {
    let [w, x, y, z] = t.quaternion_wxyz();
    // Read (w, x, y, z) from columns that held (x, y, z, w): the true quaternion is (z, w, x, y).
    let q = UnitQuaternion::from_quaternion(Quaternion::new(z, w, x, y));
    Transform::new(*q.to_rotation_matrix().matrix(), t.translation)
}

/// The transform with its rotation matrix transposed, as a matrix written by columns and read by
/// rows would be (its translation as written).
pub(super) fn transposed(t: &Transform) -> Transform {
    Transform::new(t.rotation.transpose(), t.translation)
}

/// The transform with its translation scaled by `s`.
pub(super) fn scaled(t: &Transform, s: f64) -> Transform {
    Transform::new(t.rotation, t.translation * s)
}
