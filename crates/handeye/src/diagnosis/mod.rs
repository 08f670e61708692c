//! A diagnosis of a recording before anyone trusts an answer: too few stations, too little rotation,
//! parallel axes ([`coverage`]), the convention mistakes that give a wrong answer with no other sign —
//! mixed units ([`units`]), inverted poses and a swapped quaternion order ([`conventions`]) — and bad
//! stations ([`outliers`]).
//!
//! Convention mistakes are found by trying the alternatives ([`readings`]): the stations are
//! rewritten as if the mistake had been made, each version is solved in closed form (Park & Martin,
//! with the motion budget of the default method), and one whose residuals are far smaller than the
//! data's as given names the mistake.

mod conventions;
mod coverage;
mod findings;
mod outliers;
mod pairing;
mod readings;
mod units;

pub use findings::{Diagnosis, Finding, FindingKind, Mistake, Severity, Verdict};

use crate::calibration::{Preparations, solve_prepared};
use crate::methods::Method;
use crate::station::{Setup, Station};

/// Whether robot poses computed from joint angles fit far better read another way: `as_given` are
/// the stations as declared, `readings` the same stations with the robot poses computed under each
/// alternative (the other angle unit, the other DH convention), each with the [`Mistake`] it
/// undoes. The finding names the reading that fits, as [`diagnose`]'s convention findings do.
pub fn joint_reading_mistake(
    as_given: &[Station],
    readings: impl IntoIterator<Item = (Mistake, Vec<Station>)>,
    setup: Setup,
) -> Option<Finding> {
    let given = readings::judged_residuals(as_given, setup)?;
    conventions::best_reading(readings.into_iter(), setup, given)
}

/// Diagnoses a recording for a setup.
pub fn diagnose(stations: &[Station], setup: Setup) -> Diagnosis {
    if let Some(f) = coverage::too_few(stations.len()) {
        return Diagnosis {
            findings: vec![f],
            next_axis: None,
        };
    }
    let options = readings::screening();
    let mut preparations = Preparations::new(stations, &options);
    let coverage::Coverage {
        mut findings,
        next_axis,
    } = coverage::coverage(&mut preparations, setup, options.motion_budget(readings::JUDGE));
    let done = |findings| Diagnosis { findings, next_axis };
    // Where nothing is solved, angles that disagree beyond noise are still the first thing to name.
    let with_pairing = |mut findings: Vec<Finding>| match pairing::mispaired(stations) {
        Some(f) => {
            findings.push(f);
            Diagnosis {
                findings,
                next_axis: None,
            }
        }
        None => done(findings),
    };
    if findings.iter().any(|f| f.severity() == Severity::Fail) {
        return with_pairing(findings);
    }
    let judged = preparations
        .get(setup, options.motion_budget(readings::JUDGE))
        .ok()
        .and_then(|p| solve_prepared(p, readings::JUDGE).ok());
    let Some(judged) = judged else {
        return with_pairing(findings);
    };
    let as_given = judged.residuals.rms();
    // A mistake in the data is what no further station fixes: no next station is advised with one.
    let mistaken = |mut findings: Vec<Finding>, f: Finding| {
        findings.push(f);
        Diagnosis {
            findings,
            next_axis: None,
        }
    };
    if let Some(f) = other_setup(stations, setup, as_given) {
        return mistaken(findings, f);
    }
    // A quaternion order misread also breaks Lemma 4, and is tried first: it names its fix.
    let mistake = units::unit_mismatch(stations, setup, as_given)
        .or_else(|| conventions::convention_mistake(stations, setup, as_given))
        .or_else(|| pairing::mispaired(stations));
    if let Some(f) = mistake {
        // Units explain an implausibly long X, which is then no finding of its own.
        return mistaken(findings, f);
    }
    if let Some(i) = crate::calibration::implausible(setup, &judged.transform, stations) {
        findings.push(Finding::ImplausibleTranslation(i));
    }
    findings.extend(outliers::outlier_stations(
        &mut preparations,
        setup,
        options.motion_budget(Method::Ml),
    ));
    done(findings)
}

/// The other setup, when the stations fit it far better (as `solve`'s `setup-mismatch` warning
/// judges) with a plausible mounting: the most common mistake of all, which inverted poses on one
/// side would otherwise be named for.
fn other_setup(stations: &[Station], setup: Setup, as_given: crate::calibration::RmsResiduals) -> Option<Finding> {
    if !crate::calibration::setup_suspect(as_given) {
        return None;
    }
    let other = readings::judged(stations, setup.other())?;
    (crate::calibration::other_setup_fits(as_given, other.residuals.rms()) && conventions::plausible(&other)).then(
        || Finding::SetupMismatch {
            fits: setup.other(),
            as_given,
            read_so: other.residuals.rms(),
        },
    )
}
