//! Bad stations: those the default method finds beyond the noise and leaves out.

use super::findings::Finding;
use crate::calibration::{Preparations, solve_prepared};
use crate::methods::Method;
use crate::station::Setup;

/// The stations the default method leaves out, as prepared for `budget` motions.
pub(super) fn outlier_stations(preparations: &mut Preparations, setup: Setup, budget: usize) -> Option<Finding> {
    let cal = solve_prepared(preparations.get(setup, budget).ok()?, Method::Ml).ok()?;
    let outliers = cal.refinement?.outliers;
    (!outliers.is_empty()).then_some(Finding::OutlierStations { stations: outliers })
}
