//! Calibration files (`handeye solve --format json`, or YAML) read back by compare, locate and verify,
//! from arbitrary text: an error, or a calibration whose numbers are finite and whose comparison with
//! itself and predictions are finite too, never a panic.
#![no_main]

use handeye_io::parse_calibration;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(cal) = parse_calibration("fuzz.json", &text) else {
        return;
    };
    assert!(cal.transform.to_matrix().iter().all(|v| v.is_finite()), "{cal:?}");
    let points = if cal.points.is_empty() { vec![Vector3::new(0.0, 0.0, 0.5)] } else { cal.points.clone() };
    let shift = handeye::compare(&cal.transform, cal.covariance.as_ref(), &cal.transform, cal.covariance.as_ref(), &points);
    assert!(shift.points.iter().all(|p| p.displacement.iter().all(|v| v.is_finite())));
    if let Some(covariance) = cal.covariance {
        let answer = handeye::Answer {
            setup: cal.setup,
            transform: cal.transform,
            covariance,
            noise: cal.noise,
        };
        let sighting = handeye::Sighting::with_noise(&cal.noise, Vector3::zeros());
        for p in &points {
            let got = handeye::predict_point(&answer, &cal.target, p, &sighting);
            assert!(got.covariance.iter().all(|v| v.is_finite()), "{got:?}");
            assert!(got.largest_sigma().is_finite());
        }
    }
});
