//! The one report model ([`model`]): what a calibration, a comparison of methods, a diagnosis or a
//! simulation's truth says, in display units (degrees, millimetres, 1-based station numbers), with every
//! warning and finding phrased ([`phrases`]). JSON and YAML are its serde form; the text, ROS 2, URDF
//! and HTML writers read the same structs. Units are converted in one place ([`units`]), by the model
//! and the phrases, never by a writer.

mod accuracy;
mod fixes;
mod freedom;
mod html;
mod model;
mod phrases;
mod plan;
mod recording;
mod ros;
mod scene;
mod text;
mod touch;
mod units;

pub use accuracy::{
    AxisReport, CrossValidationReport, CrossValidationSkipped, PointReport, PointShiftReport, PointsFrom,
    PredictedStationReport, PredictionReport, ShiftReport, ShiftVerdict, SpreadReport, TermsReport, advice,
};
pub use fixes::{FixOption, FixReport};
pub use html::{Figure, MAX_STATION_BARS, html_page, html_page_undetermined};
pub use model::*;
pub use plan::{
    CandidateCounts, PlanNoise, PlanReport, PlanStationReport, PredictedSigma, plan_csv, plan_text, urscript,
};
pub use recording::{
    LeftOutFrame, ListedEdge, ListedTopic, OffsetKind, RecordingListing, RecordingReport, RecordingStation,
    listing_text, recording_text,
};
pub use ros::{FrameNameError, Frames, default_frames, frame_name, optical_t_body, ros2, urdf, urdf_rpy};
pub use text::{check_text, comparison_text, locate_text, printable, shift_text, solve_text, verify_text};
pub use touch::{CornerReport, LocateReport, TouchReport, TouchVerdict, VerifyReport};
pub use units::{Numbering, by_row};
