//! The display units of every report: degrees and millimetres, from the library's radians and metres.

/// Radians as degrees.
pub(super) fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Metres as millimetres.
pub(super) fn mm(m: f64) -> f64 {
    m * 1e3
}
