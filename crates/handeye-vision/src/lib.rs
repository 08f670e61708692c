//! Images for `handeye`: the camera model, calibration targets and their detection, board poses
//! (PnP), intrinsic calibration, and the pixel-level hand-eye refinement. `handeye` itself stays free
//! of image crates; this crate meets the detector (`calib-targets`) only at plain arrays and pixels.
#![deny(missing_docs)]
#![warn(unreachable_pub)]

pub mod bag;
mod board;
mod camera;
mod camera_file;
mod detect;
mod glyphs;
mod handeye_fit;
mod homography;
mod intrinsics;
mod overlay;
mod page;
mod picture;
mod pipeline;
mod plan;
mod pnp;
pub mod recording;
mod render;
mod simulation;
mod subpix;
mod target;

pub use board::{CHECK_BAR_MM, MAX_PNG_SIDE, PNG_DPI, Rect, Sheet, SheetError, sheet, sheet_pdf, sheet_png, sheet_svg};
pub use camera::{Camera, PARAMETERS, Projection};
pub use camera_file::{
    CameraFileError, CameraFormat, CameraNotes, ValueProblem, parse_camera, read_camera, write_camera,
};
pub use detect::{
    CornerRefinement, DetectError, Detection, MAX_LOCAL_RESIDUAL_PX, MAX_REPAIRED_SHARE, MIN_CHARUCO_CORNERS,
    MIN_CHARUCO_MARKERS, MIN_MARKER_BORDER, MIN_PICTURE_SIDE, detect, detect_with,
};
pub use handeye_fit::{
    HELD_PIXELS, HUBER_SIGMAS, OUTLIER_RMS_FACTOR, PictureNoise, PixelFit, PixelFitOptions, PoseNoise, StationCorners,
    fit_pixels,
};
pub use intrinsics::{CalibrationError, CalibrationFlags, CameraCalibration, View, calibrate_camera};
pub use overlay::overlay_data_uri;
pub use page::{PicturePage, WORST_SHOWN, picture_page};
pub use picture::{MAX_PIXELS, MAX_SIDE, Picture, PictureFile, PictureFileError};
pub use pipeline::{
    BOARD_SCALE_TOLERANCE, CameraChoice, CameraEstimate, DetectedRun, Located, PictureCalibration, PictureCamera,
    PictureError, PictureOutcome, PictureStation, calibrate_detected, calibrate_pictures, camera_from_pictures,
    camera_report, detect_run, locate_board, picture_pose_covariance, picture_report, predicted_corner_rms,
    read_picture_source,
};
pub use plan::{Cell, Plan, PlanError, PlanSettings, PlannedStation, Rejections, ViewLimits, plan};
pub use pnp::{pixel_sigma, pose_covariance, solve_pnp};
pub use render::{MAX_RENDER_PIXELS, RayGrid, Rendering, board_in_view, render};
pub use simulation::{
    PictureSimulation, PictureSimulationError, VIEW_MARGIN_PX, simulate_pictures, simulate_pictures_with,
    simulate_plan_pictures, simulation_camera,
};
pub use subpix::{MAX_SUBPIX_HALF, SUBPIX_EPS_PX, SUBPIX_ITERATIONS, refine_subpix};
pub use target::{Field, Target, TargetError};
