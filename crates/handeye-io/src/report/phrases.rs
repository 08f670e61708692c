//! Warnings, findings and method notes in words: the library hands over figures (radians, metres,
//! 0-based stations), and these sentences are what every report prints.

use handeye::{Finding, Frame, MethodNote, Mistake, NEAR_PARALLEL_AXES_DEG, PoseSide, Setup, Warning};
use nalgebra::Vector3;

use super::units::{Numbering, deg, mm};

/// A calibration warning, stations numbered by `number`.
pub(super) fn warning(w: &Warning, number: &Numbering<'_>) -> String {
    match *w {
        Warning::NearParallelAxes { largest_axis_angle } => format!(
            "the motion rotation axes are nearly parallel (largest angle between them {:.2}°, below {}°): the \
             rotation about that axis and the translation along it are poorly determined; add stations that rotate \
             the wrist about a perpendicular axis",
            deg(largest_axis_angle),
            NEAR_PARALLEL_AXES_DEG
        ),
        Warning::SmallRotationsLeftOut {
            left_out,
            formed,
            min_angle,
        } => format!(
            "{left_out} of {formed} motions rotate less than {:.2}° and were left out (their rotation axis is \
             undefined or dominated by noise)",
            deg(min_angle)
        ),
        Warning::AngleMismatch {
            rms,
            worst,
            stations: (from, to),
        } => format!(
            "robot and sensor rotate by different angles: {:.2}° RMS over the motions, up to {:.2}° between stations \
             {} and {} (they must be equal, Lemma 4): check that each robot pose is paired with the sensor pose \
             taken at the same moment, and that neither pose is inverted",
            deg(rms),
            deg(worst),
            number(from),
            number(to)
        ),
        Warning::AxialMismatch {
            rms,
            worst,
            stations: (from, to),
        } => format!(
            "robot and sensor translate by different amounts along the rotation axes: {:.1} mm RMS, up to {:.1} mm \
             between stations {} and {} (they must be equal, eq. 3.9): check that both are in metres, and the \
             pairing of the poses",
            mm(rms),
            mm(worst),
            number(from),
            number(to)
        ),
        Warning::SetupMismatch {
            asked,
            asked_residuals,
            fits,
            fits_residuals,
        } => format!(
            "the stations agree poorly with the {asked} setup ({:.2}° / {:.1} mm RMS residuals) but well with the \
             {fits} setup ({:.2}° / {:.1} mm): is the sensor {}? If so, solve it as {fits}",
            deg(asked_residuals.rotation),
            mm(asked_residuals.translation),
            deg(fits_residuals.rotation),
            mm(fits_residuals.translation),
            match fits {
                Setup::EyeToHand => "fixed, with the target on the gripper",
                Setup::EyeInHand => "on the gripper, with the target fixed",
            },
        ),
        Warning::ImplausibleTranslation(i) => implausible(&i),
        Warning::FewInliers { inliers, stations } => format!(
            "only {inliers} of {stations} stations agree with the answer, fewer than half: it is the largest \
             consistent set, but check the stations left out (a mis-detected target, a swapped pose file, poses \
             recorded while moving) before trusting it"
        ),
        Warning::NoiseBelowData { given, shown } => {
            let given_text = |g: Option<f64>, f: fn(f64) -> f64, unit: &str| {
                g.map_or("estimated".to_string(), |v| format!("{:.3}{unit}", f(v)))
            };
            format!(
                "the sensor noise given ({} / {}) is far below what the residuals show ({:.3}° / {:.3} mm): the \
                 uncertainty reported, which uses the noise given, is too small by about that factor; stations were \
                 judged under the noise shown. Give the noise the data show, or leave it out to have it estimated",
                given_text(given.0, deg, "°"),
                given_text(given.1, mm, " mm"),
                deg(shown.0),
                mm(shown.1)
            )
        }
        Warning::RobotNoiseBelowData { given, shown } => format!(
            "the robot noise given ({:.3}° / {:.3} mm) is far below what the residuals show of it ({:.3}° / {:.3} mm): \
             the robot's poses were weighed as better than they are, and the uncertainty reported is too small. Give \
             the noise the data show, or leave it out to have it estimated",
            deg(given.0),
            mm(given.1),
            deg(shown.0),
            mm(shown.1)
        ),
        _ => format!("{w:?}"),
    }
}

/// What a method did of its own.
pub(super) fn note(n: &MethodNote) -> String {
    match *n {
        MethodNote::TsaiPreRotated { mounting_angle } => format!(
            "tsai: X rotates by {:.0}°, near the 180° where Tsai's tan(θ/2) parametrisation fails; solved in a sensor \
             frame pre-rotated by the motion-axis estimate",
            deg(mounting_angle)
        ),
        _ => format!("{n:?}"),
    }
}

/// The reading a convention mistake names.
fn mistake(m: Mistake) -> &'static str {
    match m {
        Mistake::TranslationsInMillimetres { side: PoseSide::Sensor } => {
            "the sensor translations look like millimetres, not metres"
        }
        Mistake::TranslationsTooSmall { side: PoseSide::Sensor } => {
            "the sensor translations look 1000× too small (millimetres expected as metres?)"
        }
        Mistake::TranslationsInMillimetres { side: PoseSide::Robot } => {
            "the robot translations look like millimetres, not metres"
        }
        Mistake::TranslationsTooSmall { side: PoseSide::Robot } => "the robot translations look 1000× too small",
        Mistake::InvertedPoses { side: PoseSide::Robot } => {
            "the robot poses are inverted (gripper_T_base instead of base_T_gripper) — or the setup is the other one"
        }
        Mistake::InvertedPoses { side: PoseSide::Sensor } => {
            "the sensor poses are inverted (target_T_sensor instead of sensor_T_target)"
        }
        Mistake::QuaternionOrder { side: PoseSide::Robot } => "the robot quaternions are in x y z w order, not w x y z",
        Mistake::QuaternionOrder { side: PoseSide::Sensor } => {
            "the sensor quaternions are in x y z w order, not w x y z"
        }
        Mistake::QuaternionOrderBoth => {
            "the robot and the sensor quaternions are in x y z w order, not w x y z (both rotations declared \
             quaternion-xyzw read them so)"
        }
        Mistake::TransposedRotations { side: PoseSide::Robot } => {
            "the robot rotation matrices are transposed (written by columns, read by rows)"
        }
        Mistake::TransposedRotations { side: PoseSide::Sensor } => {
            "the sensor rotation matrices are transposed (written by columns, read by rows)"
        }
        Mistake::TransposedRotationsBoth => {
            "the robot and the sensor rotation matrices are transposed (written by columns, read by rows)"
        }
        Mistake::JointAngleUnit { degrees: true } => {
            "the joint angles look like degrees, not radians (declared in degrees, they read so)"
        }
        Mistake::JointAngleUnit { degrees: false } => {
            "the joint angles look like radians, not degrees (declared in radians, they read so)"
        }
        Mistake::DhConvention { modified: true } => {
            "the DH table fits as modified DH (Craig's: Rot x α · Trans x a · Rot z θ · Trans z d), not standard \
             (convention: modified in the table)"
        }
        Mistake::DhConvention { modified: false } => {
            "the DH table fits as standard DH (Paul's: Rot z θ · Trans z d · Trans x a · Rot x α), not modified \
             (convention: standard in the table)"
        }
        _ => "the data read another way fit far better",
    }
}

/// A finding of the diagnosis, stations numbered by `number`.
pub(super) fn finding(f: &Finding, number: &Numbering<'_>) -> String {
    match f {
        Finding::TooFewStations { got, need } => {
            format!("{got} stations: at least {need} are needed, and 15 or more give a trustworthy answer")
        }
        Finding::Undetermined(u) => u.to_string(),
        Finding::NearParallelAxes { largest_axis_angle } => format!(
            "the motion rotation axes are nearly parallel (at most {:.1}° apart): the rotation about them and the \
             translation along them are poorly determined",
            deg(*largest_axis_angle)
        ),
        Finding::SmallRotations {
            largest_angle,
            left_out,
            formed,
            min_angle,
        } => format!(
            "the robot rotates little between stations (at most {:.1}°; {left_out} of {formed} motions below \
             {:.1}°): rotations of 20° to 90° between stations determine X far better",
            deg(*largest_angle),
            deg(*min_angle)
        ),
        Finding::Convention {
            mistake: m,
            others_fit_too,
            as_given,
            read_so,
        } => {
            let what = if *others_fit_too {
                "the poses look inverted: either the robot poses (gripper_T_base instead of base_T_gripper) or the \
                 sensor poses (target_T_sensor instead of sensor_T_target), or the setup is the other one — the data \
                 fit all of these; this reading gives the shorter mounting"
            } else {
                mistake(*m)
            };
            format!(
                "{what}: read that way the stations agree to {:.3}° / {:.2} mm RMS, as given only to {:.3}° / {:.2} mm",
                deg(read_so.rotation),
                mm(read_so.translation),
                deg(as_given.rotation),
                mm(as_given.translation)
            )
        }
        Finding::OutlierStations { stations } => {
            let rows: Vec<String> = stations.iter().map(|&i| number(i).to_string()).collect();
            format!(
                "stations {} disagree with the others beyond the noise (a mis-detected target, a pose read before the \
                 robot settled, or robot and sensor poses paired with the wrong station); the default method leaves \
                 them out",
                rows.join(", ")
            )
        }
        Finding::ImplausibleTranslation(i) => implausible(i),
        Finding::SetupMismatch {
            fits,
            as_given,
            read_so,
        } => format!(
            "the stations fit the {fits} setup far better (the sensor {}) — or, what reads the same, the sensor \
             poses are inverted (target_T_sensor given for sensor_T_target): solved so they agree to {:.3}° / {:.2} mm \
             RMS, as asked only to {:.3}° / {:.2} mm",
            match fits {
                Setup::EyeToHand => "fixed, with the target on the gripper",
                Setup::EyeInHand => "on the gripper, with the target fixed",
            },
            deg(read_so.rotation),
            mm(read_so.translation),
            deg(as_given.rotation),
            mm(as_given.translation)
        ),
        Finding::MispairedPoses { rms, worst, stations } => format!(
            "robot and sensor rotate by different angles: {:.2}° RMS over the motions, up to {:.2}° between stations \
             {} and {} (they must be equal whatever X is, Lemma 4): the robot and sensor poses are paired with the \
             wrong stations (rows shuffled or shifted, or joined on the wrong column), and no answer from them means \
             anything",
            deg(*rms),
            deg(*worst),
            number(stations.0),
            number(stations.1)
        ),
        _ => format!("{f:?}"),
    }
}

/// X implausibly far, in words.
fn implausible(i: &handeye::Implausible) -> String {
    format!(
        "X places the sensor {:.1} m away, beyond the {} m any set-up of this kind spans (the robot moves over {:.1} m): \
         units? Millimetres read as metres on both sides fit exactly as metres do, only 1000× larger, so nothing else \
         shows it; millimetres on one side only, the check names as unit-mismatch, with its fix",
        i.metres, i.limit, i.robot_span
    )
}

/// The next station worth recording.
pub(super) fn next_motion(axis: &Vector3<f64>, frame: Frame) -> String {
    format!(
        "the next station worth recording rotates the wrist by 30° or more about [{:.2}, {:.2}, {:.2}] in the {frame} \
         frame, the axis the motions so far cover least",
        axis.x, axis.y, axis.z
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::units::by_row;
    use handeye::RmsResiduals;

    /// The figures go where the words say: stations 1-based, radians as degrees, metres as millimetres.
    #[test]
    fn figures_are_converted_once_and_placed() {
        let w = warning(
            &Warning::AngleMismatch {
                rms: 2f64.to_radians(),
                worst: 10f64.to_radians(),
                stations: (0, 4),
            },
            &by_row,
        );
        assert!(
            w.contains("2.00° RMS") && w.contains("up to 10.00° between stations 1 and 5"),
            "{w}"
        );
        let f = finding(
            &Finding::Convention {
                mistake: Mistake::TranslationsInMillimetres { side: PoseSide::Sensor },
                others_fit_too: false,
                as_given: RmsResiduals {
                    rotation: 0.01,
                    translation: 0.5,
                },
                read_so: RmsResiduals {
                    rotation: 0.01,
                    translation: 0.002,
                },
            },
            &by_row,
        );
        assert!(f.starts_with("the sensor translations look like millimetres"), "{f}");
        assert!(
            f.contains("agree to 0.573° / 2.00 mm RMS, as given only to 0.573° / 500.00 mm"),
            "{f}"
        );
        let outliers = finding(&Finding::OutlierStations { stations: vec![2, 9] }, &by_row);
        assert!(outliers.starts_with("stations 3, 10 disagree"), "{outliers}");
    }
}
