//! What a calibration is asked for: the options of a solve, and the σ limits beyond which its answer
//! is refused.

use crate::freedom::Constraint;
use crate::lm::LmOptions;
use crate::methods::Method;
use crate::motion::MAX_ALL_PAIRS;
use crate::refine::NoiseSpec;

/// Fewest stations that can give two motions.
pub const MIN_STATIONS: usize = 3;

/// Default for [`SolveOptions::min_motion_angle`]: 1°. An axis estimated from a rotation of θ is off by
/// about σ/θ for pose noise σ, so motions below a degree carry more noise than axis.
pub const DEFAULT_MIN_MOTION_ANGLE_DEG: f64 = 1.0;

/// Motions formed for the `ml` method at most: its answer comes from the stations themselves, and
/// motions only start it and feed the diagnostics.
pub const ML_MAX_MOTIONS: usize = 2000;

/// Choices that change how a calibration is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// The solver.
    pub method: Method,
    /// Motions whose robot or sensor rotation is smaller than this (radians) are left out: their axis
    /// is undefined (Theorem 1 needs R_A ≠ I) or dominated by noise.
    pub min_motion_angle: f64,
    /// At most about this many motions are formed: every pair of stations up to it, a spread subset
    /// beyond ([`SolveOptions::motion_budget`] says how many each method gets).
    pub max_motions: usize,
    /// Noise levels, where known (the `ml` method estimates the sensor's otherwise).
    pub noise: NoiseSpec,
    /// When the `ml` method's Levenberg–Marquardt stops.
    pub lm: LmOptions,
    /// What the user knows that fixes what the motions leave free (a SCARA's or a gantry's run);
    /// not used when they determine X.
    pub constraint: Option<Constraint>,
    /// With motions that leave part of X free and no constraint, answer anyway with the free part
    /// at [`crate::FREE_VALUE`] (marked free), instead of refusing.
    pub allow_undetermined: bool,
}

impl SolveOptions {
    /// The motions formed for `method`, the one rule every entry point follows: methods that solve
    /// from the motions get [`SolveOptions::max_motions`]; `ml`, which solves from the absolute poses
    /// and needs motions only for its start and the diagnostics, at most [`ML_MAX_MOTIONS`].
    pub fn motion_budget(&self, method: Method) -> usize {
        match method {
            Method::Ml => self.max_motions.min(ML_MAX_MOTIONS),
            _ => self.max_motions,
        }
    }

    /// The options of a side-by-side comparison of every method next to the default one (the
    /// report's page): every method held to the default method's motion budget, so that the page
    /// costs what the default answer costs.
    pub fn side_by_side() -> SolveOptions {
        SolveOptions {
            max_motions: ML_MAX_MOTIONS,
            ..SolveOptions::default()
        }
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            method: Method::Ml,
            min_motion_angle: DEFAULT_MIN_MOTION_ANGLE_DEG.to_radians(),
            max_motions: MAX_ALL_PAIRS,
            noise: NoiseSpec::default(),
            lm: LmOptions::default(),
            constraint: None,
            allow_undetermined: false,
        }
    }
}

/// The largest 1σ of X's rotation (about its least-determined axis) and translation (along its
/// least-determined direction) an answer may have to be used: beyond them the data do not
/// determine X, whatever a method prints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaLimits {
    /// Rotation 1σ, radians.
    pub rotation: f64,
    /// Translation 1σ, metres.
    pub translation: f64,
}

impl Default for SigmaLimits {
    /// 2° and 25 mm: far above what any usable recording shows (tenths of a degree, a millimetre
    /// or two), far below what one that cannot determine X shows (tens of degrees, metres).
    fn default() -> Self {
        Self {
            rotation: 2f64.to_radians(),
            translation: 0.025,
        }
    }
}
