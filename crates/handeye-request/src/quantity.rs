//! Every bounded number a user can give, by what it is: its range, its default and the words of
//! its refusal, written once. The front ends name the option (`--rot-noise-deg`, `rot_noise_deg=`);
//! this module names the quantity.

use std::fmt;

/// A number a user gives, in the unit the user gives it in (degrees, millimetres, pixels, grey
/// levels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Quantity {
    /// The sensor's rotation noise σ for `ml`, degrees: above 0 (else estimated), at most 45.
    SensorRotationNoise,
    /// The sensor's translation noise σ for `ml`, millimetres: above 0, at most 1000.
    SensorTranslationNoise,
    /// The robot's rotation noise σ, degrees: 0 to 45.
    RobotRotationNoise,
    /// The robot's translation noise σ, millimetres: 0 to 1000.
    RobotTranslationNoise,
    /// A simulated rotation noise σ (sensor or robot), degrees: 0 to 45.
    SimulatedRotationNoise,
    /// A simulated translation noise σ (sensor or robot), millimetres: 0 to 1000.
    SimulatedTranslationNoise,
    /// The rotation 1σ beyond which an answer is refused, degrees: above 0, at most 45.
    MaxRotationSigma,
    /// The translation 1σ beyond which an answer is refused, millimetres: above 0, at most 1000.
    MaxTranslationSigma,
    /// The smallest rotation of a motion that is used, degrees: 0 to below 180.
    MinMotionRotation,
    /// The corners' noise σ, pixels: above 0, at most 100.
    PixelNoise,
    /// The blur of simulated pictures, pixels: 0 to 20.
    Blur,
    /// The noise of simulated pictures, grey levels: 0 to 255.
    ImageNoise,
    /// The share of simulated stations made outliers: 0 to 1.
    OutlierFraction,
    /// The half-size of OpenCV's corner window, pixels: a whole number from 1 to 100.
    SubpixHalfWindow,
    /// How many σ two answers, or a touch and its prediction, may differ by: above 0, at most 100.
    MaxSigma,
    /// The σ of a known height, offset or position, millimetres: above 0, at most 1000.
    KnownSigma,
    /// A simulated SCARA's tilt between its axes, degrees: 0 to 10.
    ScaraTilt,
    /// The translation σ a plan is to reach, millimetres: above 0, at most 1000.
    UntilSigma,
    /// How far inside the picture a planned view keeps every corner, pixels: 0 to 1000.
    ViewMargin,
    /// A planned view's largest tilt of the board from the line of sight, degrees: above 0, at most 85.
    MaxTilt,
    /// A planned view's smallest side of a square, pixels: above 0, at most 1000.
    MinSquare,
    /// The offset between a recording's clocks, seconds: −60 to 60.
    TimeOffset,
    /// The largest clock offset searched, seconds: above 0, at most 60.
    MaxTimeOffset,
    /// The robot's largest speed in a kept picture, mm/s: above 0, at most 1000.
    StillSpeed,
    /// The robot's largest turning speed in a kept picture, degrees/s: above 0, at most 180.
    StillTurn,
    /// The window the robot's speed is measured over, milliseconds: above 0, at most 10000.
    StillWindow,
}

/// The largest rotation noise σ taken, degrees: beyond it a pose says nothing about rotation.
pub const MAX_ROT_NOISE_DEG: f64 = 45.0;
/// The largest translation noise σ taken, millimetres (one metre).
pub const MAX_TRANS_NOISE_MM: f64 = 1000.0;

/// The rotation 1σ beyond which an answer is refused unless allowed, degrees.
pub const DEFAULT_MAX_ROT_SIGMA_DEG: f64 = 2.0;
/// The translation 1σ beyond which an answer is refused unless allowed, millimetres.
pub const DEFAULT_MAX_TRANS_SIGMA_MM: f64 = 25.0;
/// How many σ two answers, or a touch and its prediction, may differ by before they are called
/// different.
pub const DEFAULT_MAX_SIGMA: f64 = 3.0;
/// The blur of simulated pictures, pixels.
pub const DEFAULT_BLUR_PX: f64 = 0.7;
/// The noise of simulated pictures, grey levels.
pub const DEFAULT_IMAGE_NOISE: f64 = 2.0;

/// A planned view's largest tilt of the board from the line of sight, degrees: where corner
/// detectors still find a chessboard reliably.
pub const DEFAULT_MAX_TILT_DEG: f64 = 45.0;
/// A planned view's smallest side of a square, pixels: where corners are still told apart.
pub const DEFAULT_MIN_SQUARE_PX: f64 = 12.0;

/// Where a quantity's values lie.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The lower end (0 for every quantity but a clock offset's).
    pub low: f64,
    /// Whether the lower end itself is taken.
    pub low_taken: bool,
    /// The upper end.
    pub high: f64,
    /// Whether the upper end itself is taken.
    pub high_taken: bool,
}

impl Range {
    const fn from_zero(high: f64) -> Range {
        Range {
            low: 0.0,
            low_taken: true,
            high,
            high_taken: true,
        }
    }

    const fn above_zero(high: f64) -> Range {
        Range {
            low: 0.0,
            low_taken: false,
            high,
            high_taken: true,
        }
    }

    /// Whether `x` is in the range (never for NaN or an infinity).
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && (x > self.low || (self.low_taken && x == self.low))
            && (x < self.high || (self.high_taken && x == self.high))
    }
}

impl Quantity {
    /// Every quantity.
    pub const ALL: [Quantity; 26] = [
        Quantity::SensorRotationNoise,
        Quantity::SensorTranslationNoise,
        Quantity::RobotRotationNoise,
        Quantity::RobotTranslationNoise,
        Quantity::SimulatedRotationNoise,
        Quantity::SimulatedTranslationNoise,
        Quantity::MaxRotationSigma,
        Quantity::MaxTranslationSigma,
        Quantity::MinMotionRotation,
        Quantity::PixelNoise,
        Quantity::Blur,
        Quantity::ImageNoise,
        Quantity::OutlierFraction,
        Quantity::SubpixHalfWindow,
        Quantity::MaxSigma,
        Quantity::KnownSigma,
        Quantity::ScaraTilt,
        Quantity::UntilSigma,
        Quantity::ViewMargin,
        Quantity::MaxTilt,
        Quantity::MinSquare,
        Quantity::TimeOffset,
        Quantity::MaxTimeOffset,
        Quantity::StillSpeed,
        Quantity::StillTurn,
        Quantity::StillWindow,
    ];

    /// The values taken.
    pub fn range(self) -> Range {
        match self {
            Quantity::SensorRotationNoise | Quantity::MaxRotationSigma => Range::above_zero(MAX_ROT_NOISE_DEG),
            Quantity::SensorTranslationNoise | Quantity::MaxTranslationSigma => Range::above_zero(MAX_TRANS_NOISE_MM),
            Quantity::RobotRotationNoise | Quantity::SimulatedRotationNoise => Range::from_zero(MAX_ROT_NOISE_DEG),
            Quantity::RobotTranslationNoise | Quantity::SimulatedTranslationNoise => {
                Range::from_zero(MAX_TRANS_NOISE_MM)
            }
            Quantity::MinMotionRotation => Range {
                high_taken: false,
                ..Range::from_zero(180.0)
            },
            Quantity::PixelNoise | Quantity::MaxSigma => Range::above_zero(100.0),
            Quantity::KnownSigma => Range::above_zero(MAX_TRANS_NOISE_MM),
            Quantity::ScaraTilt => Range::from_zero(10.0),
            Quantity::UntilSigma => Range::above_zero(MAX_TRANS_NOISE_MM),
            Quantity::ViewMargin => Range::from_zero(1000.0),
            Quantity::MaxTilt => Range::above_zero(85.0),
            Quantity::MinSquare => Range::above_zero(1000.0),
            Quantity::TimeOffset => Range {
                low: -60.0,
                ..Range::from_zero(60.0)
            },
            Quantity::MaxTimeOffset => Range::above_zero(60.0),
            Quantity::StillSpeed => Range::above_zero(1000.0),
            Quantity::StillTurn => Range::above_zero(180.0),
            Quantity::StillWindow => Range::above_zero(10_000.0),
            Quantity::Blur => Range::from_zero(20.0),
            Quantity::ImageNoise => Range::from_zero(255.0),
            Quantity::OutlierFraction => Range::from_zero(1.0),
            Quantity::SubpixHalfWindow => Range {
                low: 1.0,
                ..Range::from_zero(handeye_vision::MAX_SUBPIX_HALF as f64)
            },
        }
    }

    /// The value when none is given, for the quantities that have one.
    pub fn default_value(self) -> Option<f64> {
        match self {
            Quantity::MaxRotationSigma => Some(DEFAULT_MAX_ROT_SIGMA_DEG),
            Quantity::MaxTranslationSigma => Some(DEFAULT_MAX_TRANS_SIGMA_MM),
            Quantity::MinMotionRotation => Some(handeye::DEFAULT_MIN_MOTION_ANGLE_DEG),
            Quantity::RobotRotationNoise
            | Quantity::RobotTranslationNoise
            | Quantity::SimulatedRotationNoise
            | Quantity::SimulatedTranslationNoise
            | Quantity::OutlierFraction
            | Quantity::ScaraTilt => Some(0.0),
            Quantity::Blur => Some(DEFAULT_BLUR_PX),
            Quantity::ImageNoise => Some(DEFAULT_IMAGE_NOISE),
            Quantity::MaxSigma => Some(DEFAULT_MAX_SIGMA),
            Quantity::ViewMargin => Some(handeye_vision::VIEW_MARGIN_PX),
            Quantity::MaxTilt => Some(DEFAULT_MAX_TILT_DEG),
            Quantity::MinSquare => Some(DEFAULT_MIN_SQUARE_PX),
            Quantity::MaxTimeOffset => Some(handeye_vision::bag::DEFAULT_MAX_OFFSET_S),
            Quantity::StillSpeed => Some(handeye::timeline::DEFAULT_STILLNESS.max_speed_m_s * 1e3),
            Quantity::StillTurn => Some(handeye::timeline::DEFAULT_STILLNESS.max_speed_rad_s.to_degrees()),
            Quantity::StillWindow => Some(handeye::timeline::DEFAULT_STILLNESS.half_window_ns as f64 * 2e-6),
            Quantity::SensorRotationNoise
            | Quantity::SensorTranslationNoise
            | Quantity::PixelNoise
            | Quantity::SubpixHalfWindow
            | Quantity::KnownSigma
            | Quantity::UntilSigma
            | Quantity::TimeOffset => None,
        }
    }

    /// The range in words, as a refusal states it.
    pub fn range_words(self) -> &'static str {
        match self {
            Quantity::SensorRotationNoise => "a rotation noise σ is above 0 and at most 45 degrees",
            Quantity::SensorTranslationNoise => "a translation noise σ is above 0 and at most 1000 mm",
            Quantity::RobotRotationNoise | Quantity::SimulatedRotationNoise => {
                "a rotation noise σ is from 0 to 45 degrees"
            }
            Quantity::RobotTranslationNoise | Quantity::SimulatedTranslationNoise => {
                "a translation noise σ is from 0 to 1000 mm"
            }
            Quantity::MaxRotationSigma => "a rotation σ limit is above 0 and at most 45 degrees",
            Quantity::MaxTranslationSigma => "a translation σ limit is above 0 and at most 1000 mm",
            Quantity::MinMotionRotation => "a motion's rotation is from 0 to below 180 degrees",
            Quantity::PixelNoise => "a corner noise σ is above 0 and at most 100 pixels",
            Quantity::Blur => "a blur σ is from 0 to 20 pixels",
            Quantity::ImageNoise => "an image noise σ is from 0 to 255 grey levels",
            Quantity::OutlierFraction => "a fraction is from 0 to 1",
            Quantity::SubpixHalfWindow => "a window's half-size is a whole number from 1 to 100 pixels",
            Quantity::MaxSigma => "a limit in σ is above 0 and at most 100",
            Quantity::KnownSigma => "a known value's σ is above 0 and at most 1000 mm",
            Quantity::ScaraTilt => "a SCARA's axis tilt is from 0 to 10 degrees",
            Quantity::UntilSigma => "a translation σ to reach is above 0 and at most 1000 mm",
            Quantity::ViewMargin => "a margin is from 0 to 1000 pixels",
            Quantity::MaxTilt => "a tilt is above 0 and at most 85 degrees",
            Quantity::MinSquare => "a square's side is above 0 and at most 1000 pixels",
            Quantity::TimeOffset => "a clock offset is from -60 to 60 seconds",
            Quantity::MaxTimeOffset => "the largest clock offset searched is above 0 and at most 60 seconds",
            Quantity::StillSpeed => "a still robot's speed is above 0 and at most 1000 mm/s",
            Quantity::StillTurn => "a still robot's turning speed is above 0 and at most 180 degrees/s",
            Quantity::StillWindow => "the window speed is measured over is above 0 and at most 10000 ms",
        }
    }

    /// `value` if it is in range, else the refusal.
    pub fn check(self, value: f64) -> Result<f64, OutOfRange> {
        if self.range().contains(value) {
            Ok(value)
        } else {
            Err(OutOfRange {
                quantity: self,
                given: number_words(value),
            })
        }
    }

    /// A whole number in range.
    pub fn check_whole(self, value: i64) -> Result<u32, OutOfRange> {
        u32::try_from(value)
            .ok()
            .filter(|v| self.range().contains(f64::from(*v)))
            .ok_or(OutOfRange {
                quantity: self,
                given: value.to_string(),
            })
    }

    /// [`check_whole`](Quantity::check_whole) on a number written in `text`.
    pub fn parse_whole(self, text: &str) -> Result<u32, OutOfRange> {
        text.trim()
            .parse::<i64>()
            .map_err(|_| OutOfRange {
                quantity: self,
                given: bounded(text),
            })
            .and_then(|v| {
                self.check_whole(v).map_err(|e| OutOfRange {
                    given: bounded(text),
                    ..e
                })
            })
    }

    /// [`check`](Quantity::check) on `value` when there is one.
    pub fn check_optional(self, value: Option<f64>) -> Result<Option<f64>, OutOfRange> {
        value.map(|v| self.check(v)).transpose()
    }

    /// The number written in `text` (surrounding spaces allowed), if it is in range.
    pub fn parse(self, text: &str) -> Result<f64, OutOfRange> {
        match text.trim().parse::<f64>() {
            Ok(x) if self.range().contains(x) => Ok(x),
            _ => Err(OutOfRange {
                quantity: self,
                given: bounded(text),
            }),
        }
    }
}

/// A number as a refusal quotes it: 1e300 as `1e300`, not its 301 digits.
fn number_words(value: f64) -> String {
    let a = value.abs();
    if value.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

/// What was written, as a refusal quotes it: at most 40 characters, and the length of the rest.
fn bounded(text: &str) -> String {
    handeye_io::bounded(text, 40).into_owned()
}

/// A number outside its quantity's range, or no number at all.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutOfRange {
    /// What the number was for.
    pub quantity: Quantity,
    /// What was given, as written (or as Python's float printed it).
    pub given: String,
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "'{}' is out of range: {}", self.given, self.quantity.range_words())
    }
}

impl std::error::Error for OutOfRange {}

/// The largest number of stations a simulated run has.
pub use handeye::MAX_SIMULATED_STATIONS;

/// A station count for a simulated run: 1 to [`MAX_SIMULATED_STATIONS`].
pub fn station_count(text: &str) -> Result<usize, StationCountError> {
    match text.trim().parse::<usize>() {
        Ok(n) => check_station_count(n),
        _ => Err(StationCountError { given: bounded(text) }),
    }
}

/// [`station_count`] on a number already read.
pub fn check_station_count(n: usize) -> Result<usize, StationCountError> {
    if (1..=MAX_SIMULATED_STATIONS).contains(&n) {
        Ok(n)
    } else {
        Err(StationCountError { given: n.to_string() })
    }
}

/// A station count that is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{given}' is out of range: a whole number of stations from 1 to 1000000")]
pub struct StationCountError {
    /// What was given.
    pub given: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_range_takes_its_ends_as_it_says() {
        use Quantity::*;
        for (q, taken, refused) in [
            (
                SensorRotationNoise,
                &[1e-9, 45.0][..],
                &[0.0, -1.0, 45.000001, f64::NAN, f64::INFINITY][..],
            ),
            (SensorTranslationNoise, &[1000.0], &[0.0, 1000.5]),
            (RobotRotationNoise, &[0.0, 45.0], &[-1e-12, 46.0]),
            (RobotTranslationNoise, &[0.0, 1000.0], &[-1.0, 1e300]),
            (MaxRotationSigma, &[45.0], &[0.0]),
            (MinMotionRotation, &[0.0, 179.9], &[180.0, -3.0, 400.0]),
            (PixelNoise, &[100.0], &[0.0, 101.0]),
            (Blur, &[0.0, 20.0], &[20.5]),
            (ImageNoise, &[0.0, 255.0], &[256.0]),
            (OutlierFraction, &[0.0, 1.0], &[1.01, -0.1]),
            (SubpixHalfWindow, &[1.0, 100.0], &[0.0, 101.0]),
            (MaxSigma, &[0.001, 100.0], &[0.0, 100.5]),
        ] {
            for &x in taken {
                assert_eq!(q.check(x), Ok(x), "{q:?} {x}");
            }
            for &x in refused {
                assert!(q.check(x).is_err(), "{q:?} {x}");
            }
        }
    }

    #[test]
    fn every_default_is_in_its_range() {
        for q in Quantity::ALL {
            if let Some(d) = q.default_value() {
                assert_eq!(q.check(d), Ok(d), "{q:?}");
            }
        }
    }

    #[test]
    fn a_refusal_says_what_was_given_and_the_range() {
        let e = Quantity::SensorRotationNoise.parse("1e300").unwrap_err();
        assert_eq!(
            e.to_string(),
            "'1e300' is out of range: a rotation noise σ is above 0 and at most 45 degrees"
        );
        assert_eq!(Quantity::Blur.parse(" 3 "), Ok(3.0));
        assert!(Quantity::Blur.parse("three").is_err());
        assert_eq!(Quantity::SubpixHalfWindow.parse_whole("11"), Ok(11));
        for bad in ["0", "101", "-1", "1.5", "x", "99999999999999999999"] {
            assert!(Quantity::SubpixHalfWindow.parse_whole(bad).is_err(), "{bad}");
        }
        assert_eq!(station_count("1000000"), Ok(1_000_000));
        for bad in ["0", "1000001", "-5", "1e9", "18446744073709551616"] {
            assert!(station_count(bad).is_err(), "{bad}");
        }
    }
}
