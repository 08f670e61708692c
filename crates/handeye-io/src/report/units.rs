//! The display units of every report: degrees and millimetres from the library's radians and metres,
//! and station numbers (1-based data rows) from its 0-based indices.

/// Radians as degrees.
pub(super) fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Metres as millimetres.
pub(super) fn mm(m: f64) -> f64 {
    m * 1e3
}

/// A setting the user gave in display units, back from the library's units: to 12 significant
/// figures, so that the 0.21° typed is written as 0.21 and not as the 0.21000000000000002 that the
/// round trip through radians leaves.
pub(super) fn as_given(value: f64) -> f64 {
    format!("{value:.11e}").parse().unwrap_or(value)
}

/// The number a report gives station `i` (0-based in the stations the library saw).
pub type Numbering<'a> = dyn Fn(usize) -> usize + 'a;

/// Stations numbered as data rows: 1, 2, 3, …
pub fn by_row(i: usize) -> usize {
    i + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_come_back_as_typed() {
        // Every setting of 0.01 steps up to the limits, through the library's units and back.
        for i in 0..=4500 {
            let typed = f64::from(i) / 100.0;
            assert_eq!(as_given(deg(typed.to_radians())), typed);
        }
        for i in 0..=100_000 {
            let typed = f64::from(i) / 100.0;
            assert_eq!(as_given(mm(typed * 1e-3)), typed);
        }
        assert!(as_given(f64::NAN).is_nan());
    }
}
