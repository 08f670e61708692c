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

/// The number a report gives station `i` (0-based in the stations the library saw).
pub type Numbering<'a> = dyn Fn(usize) -> usize + 'a;

/// Stations numbered as data rows: 1, 2, 3, …
pub fn by_row(i: usize) -> usize {
    i + 1
}
