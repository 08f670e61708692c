//! Finding the board in a picture, with `calib-targets` (pure Rust, ChESS corners, saddle-point
//! refinement switched on: about twice as accurate as without), and what this crate adds around it:
//!
//! - **The whole board or nothing.** The detector labels a grid of corners; one window of COLS × ROWS
//!   (or ROWS × COLS) corners must be in it, else the picture is refused. Corners beyond the board (the
//!   detector sometimes adds one or two under noise, or mislabels one at a border) fall outside that
//!   window and are dropped. When the best window lacks at most [`MAX_REPAIRED_SHARE`] of its
//!   corners, each is predicted from its neighbours and refined on the picture by the same
//!   saddle-point refiner; if the refiner does not accept it, the picture is refused.
//! - **The same label for the same corner in every picture.** The grid is turned into OpenCV's
//!   labelling: corner k at column k % COLS, row k / COLS, with the square between corners 0, 1, COLS and
//!   COLS + 1 black (what `cv2.findChessboardCorners` returns on every picture of the OpenCV sample).
//!   A 180° turn changes that square's colour when COLS + ROWS is odd; when it is even the board is
//!   symmetric, and the labelling whose corner 0 is nearer the picture's top-left is taken.
//! - **Consistency.** Each corner is predicted from its neighbours in a 3 × 3 window by a local
//!   homography (local, so that lens distortion does not matter); a detection with a corner more than
//!   [`MAX_LOCAL_RESIDUAL_PX`] from its prediction is refused.
//! - **ChArUco.** The markers name the corners, so no labelling is needed and any part of the board
//!   with [`MIN_CHARUCO_CORNERS`] corners (not on one line) and [`MIN_CHARUCO_MARKERS`] agreeing
//!   markers will do; the same refiner and the same consistency check apply, over the neighbours that
//!   are present.
//! - **Speed, then retries.** Corners are first seeded on a 2× (large pictures: 4×) smaller copy
//!   and refined on the picture. When that does not give a whole board, full resolution, the
//!   detector's own sweep of three parameter sets and looser axis tolerances for steep views, then
//!   all of these on a 2× upscaled image, are tried.

use crate::homography;
use crate::picture::Picture;
use crate::target::Target;
use calib_targets::charuco::{CharucoBoardSpec, CharucoParams};
use calib_targets::chessboard::{ChessboardDetection, ChessboardParams};
use calib_targets::detect as ct;
use chess_corners::{ImageRefiner, MultiscaleConfig, UpscaleConfig};
use nalgebra::Vector2;
use std::collections::HashMap;
use thiserror::Error;

/// A corner this far (pixels) from where its neighbours put it makes a detection unusable.
pub const MAX_LOCAL_RESIDUAL_PX: f64 = 3.0;

/// At most this share of a board's corners (and at least two), missed by the detector, are filled
/// in: under strong perspective the far row is the one it loses.
pub const MAX_REPAIRED_SHARE: f64 = 0.2;

fn max_repaired(cols: u32, rows: u32) -> usize {
    ((MAX_REPAIRED_SHARE * (cols * rows) as f64) as usize).max(2)
}

/// The board's corners found in one picture, in the target's labelling.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Corner ids ([`Target::object_point`]), ascending.
    pub ids: Vec<usize>,
    /// Their pixels.
    pub pixels: Vec<Vector2<f64>>,
    /// The largest distance of a corner from where its neighbours put it, pixels.
    pub worst_local_residual: f64,
}

/// Why a picture gave no usable board.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DetectError {
    /// No grid of corners at all.
    #[error("no chessboard found")]
    NoBoard,
    /// No ChArUco board.
    #[error("no ChArUco board found")]
    NoCharuco,
    /// A grid, but not one whole board.
    #[error("the board is not whole: {found} corners found, the grid holds no complete {cols}×{rows} window")]
    NotWhole {
        /// Corners the detector labelled.
        found: usize,
        /// Expected corners along x.
        cols: u32,
        /// Expected corners along y.
        rows: u32,
    },
    /// A grid of more corners than the target's, in both directions or one.
    #[error(
        "the board in the picture has {found_cols}×{found_rows} inner corners, more than the {cols}×{rows} the target \
         says: give the whole board (chessboard:{found_cols}x{found_rows}:SQUARE), counting inner corners"
    )]
    LargerBoard {
        /// Inner corners found along the target's first direction.
        found_cols: u32,
        /// Along its second.
        found_rows: u32,
        /// The target's.
        cols: u32,
        /// The target's.
        rows: u32,
    },
    /// Too few ChArUco corners (or all on one line) for a pose.
    #[error("{found} ChArUco corners found (not all on one line), at least {needed} needed")]
    TooFewCorners {
        /// Corners found.
        found: usize,
        /// Corners needed.
        needed: usize,
    },
    /// A picture too small for the corner detector (whose ring and search need a margin).
    #[error(
        "the picture is {width}×{height} px; the board is searched for in pictures of at least {MIN_PICTURE_SIDE}×{MIN_PICTURE_SIDE} px"
    )]
    TooSmall {
        /// Its width, pixels.
        width: u32,
        /// Its height, pixels.
        height: u32,
    },
    /// Corners that do not lie on a board.
    #[error("corner {id} is {residual:.1} px from where its neighbours put it (more than {MAX_LOCAL_RESIDUAL_PX} px)")]
    Inconsistent {
        /// The worst corner.
        id: usize,
        /// Its distance, pixels.
        residual: f64,
    },
}

/// How the corners are placed on the picture once the board is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CornerRefinement {
    /// `calib-targets`' saddle-point refiner: the default, and the most accurate here (on renders
    /// 0.20 px from the truth where OpenCV's `cornerSubPix` is 0.25 px with a 5 × 5 window and
    /// 0.6–1.5 px with 11 × 11; BENCHMARKS.md).
    #[default]
    SaddlePoint,
    /// The saddle-point corners moved on by OpenCV's `cornerSubPix` with `winSize` (`half`, `half`)
    /// ([`refine_subpix`](crate::refine_subpix)), to reproduce figures computed on OpenCV's corners.
    Subpix {
        /// OpenCV's `winSize`: the window is `2·half + 1` pixels a side.
        half: u32,
    },
}

/// The smallest picture side searched. `calib-targets` indexes past the picture's edge on a
/// picture narrower than its corner ring (found by fuzzing: a 1 × 17 px picture), and no board fits
/// in so few pixels anyway.
pub const MIN_PICTURE_SIDE: u32 = 32;

/// Finds `target` in `picture`, its corners placed by the saddle-point refiner.
pub fn detect(picture: &Picture, target: &Target) -> Result<Detection, DetectError> {
    if picture.width() < MIN_PICTURE_SIDE || picture.height() < MIN_PICTURE_SIDE {
        return Err(DetectError::TooSmall {
            width: picture.width(),
            height: picture.height(),
        });
    }
    match target {
        Target::Chessboard { .. } => detect_chessboard(picture, target),
        Target::Charuco { .. } => detect_charuco(picture, target),
    }
}

/// Finds `target` in `picture`, its corners placed by `refinement`. The board is found and checked
/// ([`MAX_LOCAL_RESIDUAL_PX`]) on the saddle-point corners; a `Subpix` window may then move a corner
/// further than that (OpenCV keeps such corners too), and `worst_local_residual` says how far.
pub fn detect_with(picture: &Picture, target: &Target, refinement: CornerRefinement) -> Result<Detection, DetectError> {
    let mut det = detect(picture, target)?;
    if let CornerRefinement::Subpix { half } = refinement {
        for p in &mut det.pixels {
            *p = crate::subpix::refine_subpix(picture, *p, half);
        }
        let (cols, rows) = target.grid();
        det.worst_local_residual = worst_local_residual(&det, cols as usize, rows as usize).1;
    }
    Ok(det)
}

/// Fewest ChArUco corners a picture must show: a pose needs four, and six keep a stray corner from
/// deciding it.
pub const MIN_CHARUCO_CORNERS: usize = 6;

/// Fewest markers that must decode cleanly and agree on where the board is. The detector, left to
/// itself, found "ChArUco boards" in three plain chessboard pictures of the OpenCV sample: one to
/// three markers each, read with 4 to 6 wrong bits and half their border white. A marker counts
/// here only with at most the dictionary's correctable bits wrong (one at least) and
/// [`MIN_MARKER_BORDER`] of its border black; real ones, even blurred and far, read with 0 to 3 and
/// 0.8 or more.
pub const MIN_CHARUCO_MARKERS: usize = 2;

/// The share of a marker's border cells that must read black for it to count.
pub const MIN_MARKER_BORDER: f32 = 0.75;

/// A ChArUco board by `calib-targets` (its markers name the corners, so any part of the board
/// will do), the saddle-point refiner on, then the same consistency check as a chessboard's.
fn detect_charuco(picture: &Picture, target: &Target) -> Result<Detection, DetectError> {
    let Target::Charuco {
        cols,
        rows,
        square,
        marker,
        dictionary,
    } = *target
    else {
        return Err(DetectError::NoCharuco);
    };
    let dictionary = calib_targets::aruco::builtins::builtin_dictionary(dictionary).ok_or(DetectError::NoCharuco)?;
    let spec = CharucoBoardSpec::new(rows, cols, square as f32, (marker / square) as f32, dictionary);
    let (inner_cols, inner_rows) = target.grid();
    let mut best: Option<Detection> = None;
    for upscale in [false, true] {
        let mut params = CharucoParams::for_board(spec);
        params.chess = ct::default_chess_config().with_refiner(ImageRefiner::saddle_point());
        params.min_marker_inliers = MIN_CHARUCO_MARKERS;
        if upscale {
            params.chess = params.chess.with_upscale(UpscaleConfig::Fixed(2));
        }
        let Ok(found) = ct::detect_charuco(&picture.0, &params) else {
            continue;
        };
        // The detector keeps markers read with more wrong bits than the dictionary corrects, and
        // with half their border white; on a plain chessboard those are all it finds.
        let trusted = found
            .markers
            .iter()
            .filter(|m| {
                u32::from(m.hamming) <= u32::from(dictionary.max_correction_bits()).max(1)
                    && m.border_score >= MIN_MARKER_BORDER
            })
            .count();
        if trusted < MIN_CHARUCO_MARKERS {
            continue;
        }
        let mut corners: Vec<(usize, Vector2<f64>)> = found
            .corners
            .iter()
            .filter(|c| (c.id as usize) < target.corner_count())
            .map(|c| (c.id as usize, Vector2::new(c.position.x as f64, c.position.y as f64)))
            .collect();
        corners.sort_by_key(|c| c.0);
        corners.dedup_by_key(|c| c.0);
        if best.as_ref().is_some_and(|b| b.ids.len() >= corners.len()) {
            continue;
        }
        best = Some(Detection {
            ids: corners.iter().map(|c| c.0).collect(),
            pixels: corners.iter().map(|c| c.1).collect(),
            worst_local_residual: 0.0,
        });
        if best.as_ref().is_some_and(|b| b.ids.len() == target.corner_count()) {
            break;
        }
    }
    let det = best.ok_or(DetectError::NoCharuco)?;
    let columns: std::collections::HashSet<usize> = det.ids.iter().map(|k| k % inner_cols as usize).collect();
    let lines: std::collections::HashSet<usize> = det.ids.iter().map(|k| k / inner_cols as usize).collect();
    if det.ids.len() < MIN_CHARUCO_CORNERS || columns.len() < 2 || lines.len() < 2 {
        return Err(DetectError::TooFewCorners {
            found: det.ids.len(),
            needed: MIN_CHARUCO_CORNERS,
        });
    }
    check_consistency(det, inner_cols as usize, inner_rows as usize)
}

/// The shorter side, pixels, from which a picture is first searched on a copy shrunk by a whole
/// factor to about [`SEARCH_SIDE`]: the corner detector's ring is a few pixels wide, and the
/// corners of a 5 MP picture (squares of 100 px, edges blurred over several) are not corners to it.
pub(crate) const LARGE_PICTURE_SIDE: u32 = 1200;

/// The shorter side a large picture is shrunk to for the search (VGA's, where the detector works
/// best).
const SEARCH_SIDE: u32 = 480;

/// A large picture's board: found on a copy shrunk by a whole factor, each corner then placed on
/// the picture itself, by the saddle-point refiner where it accepts the corner and by OpenCV's
/// `cornerSubPix` with a window scaled by the factor where it does not (the refiner's window is a
/// few pixels, narrower than a blurred edge of a large picture).
fn detect_large_chessboard(picture: &Picture, target: &Target) -> Option<Detection> {
    let side = picture.width().min(picture.height());
    // VGA's side first, then a copy a little larger and one a little smaller: which one keeps a
    // board's squares best depends on how far away it is.
    let mut factors: Vec<u32> = [SEARCH_SIDE, SEARCH_SIDE * 4 / 3, SEARCH_SIDE * 3 / 4]
        .iter()
        .map(|s| (side / s).max(2))
        .collect();
    factors.dedup();
    factors
        .into_iter()
        .find_map(|factor| placed_on_picture(picture, target, factor))
}

/// The board found on `picture` shrunk by `factor`, its corners placed on `picture`.
fn placed_on_picture(picture: &Picture, target: &Target, factor: u32) -> Option<Detection> {
    let small = picture.shrunk(factor);
    let (cols, rows) = target.grid();
    let coarse = detect_chessboard_at(&small, target, false).ok()?;
    let f = f64::from(factor);
    let mut pixels = Vec::with_capacity(coarse.pixels.len());
    for p in &coarse.pixels {
        // Pixel centres at integers at both scales: small pixel i covers full pixels f·i … f·i + f − 1.
        let seed = (p.add_scalar(0.5)) * f - Vector2::repeat(0.5);
        let placed = refine_corner(picture, &seed)
            .filter(|q| (q - seed).norm() <= f)
            .unwrap_or_else(|| {
                crate::subpix::refine_subpix(picture, seed, (2 * factor + 1).min(crate::MAX_SUBPIX_HALF))
            });
        if !placed.iter().all(|v| v.is_finite()) || (placed - seed).norm() > 2.0 * f {
            return None;
        }
        pixels.push(placed);
    }
    let det = Detection {
        ids: coarse.ids,
        pixels,
        worst_local_residual: 0.0,
    };
    // The local check at the picture's scale, its bound scaled as the picture was.
    let (_, residual) = worst_local_residual(&det, cols as usize, rows as usize);
    if residual > MAX_LOCAL_RESIDUAL_PX * f {
        return None;
    }
    Some(Detection {
        worst_local_residual: residual,
        ..det
    })
}

fn detect_chessboard(picture: &Picture, target: &Target) -> Result<Detection, DetectError> {
    let large = picture.width().min(picture.height()) >= LARGE_PICTURE_SIDE;
    if large && let Some(det) = detect_large_chessboard(picture, target) {
        return Ok(det);
    }
    detect_chessboard_at(picture, target, large)
}

/// The board at the picture's own scale; `large` leaves out the retry on a copy upscaled 2×, which on
/// a large picture costs seconds and finds nothing the shrunk copy did not.
fn detect_chessboard_at(picture: &Picture, target: &Target, large: bool) -> Result<Detection, DetectError> {
    let (cols, rows) = target.grid();
    let base = ct::default_chess_config().with_refiner(ImageRefiner::saddle_point());
    let validate = |d: &ChessboardDetection| {
        label(picture, d, cols, rows).and_then(|det| check_consistency(det, cols as usize, rows as usize))
    };
    let mut last = DetectError::NoBoard;
    // Seeds from a coarser copy of the picture, refined on the picture itself: the same corners
    // to 1e-4 px on the rig's pictures at half the time. Full resolution is the first retry, for
    // squares too small to survive the coarse copy.
    let levels = if picture.width().min(picture.height()) >= 960 {
        3
    } else {
        2
    };
    let mut coarse = base;
    coarse.multiscale = MultiscaleConfig::pyramid(levels, 128, 3);
    for chess in [coarse, base] {
        if let Ok(d) = ct::detect_chessboard(&picture.0, &chess, &ChessboardParams::default()) {
            match validate(&d) {
                Ok(det) => return Ok(det),
                Err(e) => last = e,
            }
        }
    }
    // The retries, the detections with the most corners first: a smaller board elsewhere in the
    // picture (a monitor showing one) is taken only when nothing larger is a board.
    let retries: &[_] = if large {
        &[base]
    } else {
        &[base, base.with_upscale(UpscaleConfig::Fixed(2))]
    };
    let mut found: Vec<ChessboardDetection> = retries
        .iter()
        .flat_map(|chess| {
            ChessboardParams::sweep_default()
                .into_iter()
                .chain([steep_params()])
                .filter_map(|p| ct::detect_chessboard(&picture.0, chess, &p).ok())
                .collect::<Vec<_>>()
        })
        .collect();
    found.sort_by_key(|d| std::cmp::Reverse(d.corners.len()));
    for d in &found {
        match validate(d) {
            Ok(det) => return Ok(det),
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// Grid tolerances for steep views: the square's two axes are seen far from perpendicular and
/// change direction quickly along the board, so the axis tolerances are loosened beyond the
/// detector's own loosest sweep (16° / 18°). Measured on renders (`bench/keystone.py`): at 65° of
/// tilt it doubles the boards found.
fn steep_params() -> ChessboardParams {
    let base = ChessboardParams::default();
    let mut tuning = base.effective_tuning().into_owned();
    tuning.cluster_tol_deg = 20.0;
    tuning.weak_cluster_tol_deg = 25.0;
    tuning.attach_axis_tol_deg = 25.0;
    tuning.edge_axis_tol_deg = 25.0;
    base.with_advanced(tuning)
}

/// A corner refined on the picture from a seed, by the detector's saddle-point refiner.
fn refine_corner(picture: &Picture, seed: &Vector2<f64>) -> Option<Vector2<f64>> {
    use chess_corners_core::{
        CornerRefiner, ImageView, RefineContext, RefineStatus, SaddlePointConfig, SaddlePointRefiner,
    };
    let view = ImageView::from_u8_slice(picture.width() as usize, picture.height() as usize, picture.0.as_raw())?;
    let mut refiner = SaddlePointRefiner::new(SaddlePointConfig::default());
    let r = refiner.refine([seed.x as f32, seed.y as f32], RefineContext::new(Some(view), None));
    (r.status == RefineStatus::Accepted).then(|| Vector2::new(r.x as f64, r.y as f64))
}

/// Fills the grid cell `(u, v)` from the local homography of its present neighbours inside the window
/// (two cells around, so that a corner of the window has enough), refined on the picture. The
/// refiner moves at most 1.5 px from its seed and an extrapolated prediction can be further off
/// than that, so seeds a pixel apart around the prediction are tried, and the refined corner nearest
/// the prediction is taken if it is within [`MAX_LOCAL_RESIDUAL_PX`].
fn repair(
    picture: &Picture,
    grid: &HashMap<(i32, i32), Vector2<f64>>,
    (u, v): (i32, i32),
    inside: impl Fn(i32, i32) -> bool,
) -> Option<Vector2<f64>> {
    let (src, dst): (Vec<Vector2<f64>>, Vec<Vector2<f64>>) = (-2..=2)
        .flat_map(|du| (-2..=2).map(move |dv| (du, dv)))
        .filter(|&d| d != (0, 0) && inside(u + d.0, v + d.1))
        .filter_map(|(du, dv)| {
            grid.get(&(u + du, v + dv))
                .map(|p| (Vector2::new(du as f64, dv as f64), *p))
        })
        .unzip();
    let h = homography::fit(&src, &dst)?;
    let predicted = homography::apply(&h, &Vector2::zeros());
    (-2..=2)
        .flat_map(|dx| (-2..=2).map(move |dy| Vector2::new(dx as f64, dy as f64)))
        .filter_map(|d| refine_corner(picture, &(predicted + d)))
        .map(|p| ((p - predicted).norm(), p))
        .filter(|(off, _)| *off <= MAX_LOCAL_RESIDUAL_PX)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| p)
}

/// A rotation of the detector's grid (a right, b down) onto the board's (col, row).
#[derive(Debug, Clone, Copy)]
enum Turn {
    None,
    Quarter,
    Half,
    ThreeQuarters,
}

impl Turn {
    /// (col, row) of grid cell (a, b) on a board of `c` × `r` corners.
    fn apply(self, a: i32, b: i32, c: i32, r: i32) -> (i32, i32) {
        match self {
            Turn::None => (a, b),
            Turn::Half => (c - 1 - a, r - 1 - b),
            Turn::Quarter => (b, r - 1 - a),
            Turn::ThreeQuarters => (c - 1 - b, a),
        }
    }
}

/// The detection's corners in OpenCV's labelling (module notes).
fn label(picture: &Picture, d: &ChessboardDetection, cols: u32, rows: u32) -> Result<Detection, DetectError> {
    let grid: HashMap<(i32, i32), Vector2<f64>> = d
        .corners
        .iter()
        .map(|c| {
            (
                (c.grid.u, c.grid.v),
                Vector2::new(c.position.x as f64, c.position.y as f64),
            )
        })
        .collect();
    let not_whole = DetectError::NotWhole {
        found: grid.len(),
        cols,
        rows,
    };
    let (umin, umax) = grid
        .keys()
        .map(|k| k.0)
        .fold((i32::MAX, i32::MIN), |(a, b), u| (a.min(u), b.max(u)));
    let (vmin, vmax) = grid
        .keys()
        .map(|k| k.1)
        .fold((i32::MAX, i32::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let (c, r) = (cols as i32, rows as i32);
    let shapes: &[(i32, i32)] = if c == r { &[(c, r)] } else { &[(c, r), (r, c)] };
    // Every window of the board's shape, with how many of its corners are there.
    let mut windows = vec![];
    for &(w, h) in shapes {
        for u0 in umin..=umax - w + 1 {
            for v0 in vmin..=vmax - h + 1 {
                let present = (0..w)
                    .flat_map(|a| (0..h).map(move |b| (a, b)))
                    .filter(|&(a, b)| grid.contains_key(&(u0 + a, v0 + b)))
                    .count();
                windows.push((present, (u0, v0, w, h)));
            }
        }
    }
    let most = windows.iter().map(|w| w.0).max().unwrap_or(0);
    let best: Vec<_> = windows.iter().filter(|w| w.0 == most).map(|w| w.1).collect();
    let [(u0, v0, w, h)] = best[..] else {
        // Several whole windows: the board in the picture is larger than the target says.
        if most == (cols * rows) as usize {
            let (across, down) = ((umax - umin + 1) as u32, (vmax - vmin + 1) as u32);
            let (larger, smaller) = (across.max(down), across.min(down));
            let (found_cols, found_rows) = if cols >= rows {
                (larger, smaller)
            } else {
                (smaller, larger)
            };
            return Err(DetectError::LargerBoard {
                found_cols,
                found_rows,
                cols,
                rows,
            });
        }
        return Err(not_whole);
    };
    if most + max_repaired(cols, rows) < (w * h) as usize {
        return Err(not_whole);
    }
    // The missing corners with the most neighbours first, so that a gap along a border fills in
    // from the inside and each repaired corner helps predict the next.
    let inside = |x: i32, y: i32| (u0..u0 + w).contains(&x) && (v0..v0 + h).contains(&y);
    let mut grid = grid;
    loop {
        let neighbours = |(u, v): (i32, i32)| {
            (-1..=1)
                .flat_map(|du| (-1..=1).map(move |dv| (u + du, v + dv)))
                .filter(|&n| n != (u, v) && inside(n.0, n.1) && grid.contains_key(&n))
                .count()
        };
        let next = (0..w)
            .flat_map(|a| (0..h).map(move |b| (u0 + a, v0 + b)))
            .filter(|cell| !grid.contains_key(cell))
            .max_by_key(|&cell| (neighbours(cell), std::cmp::Reverse(cell)));
        let Some(cell) = next else { break };
        let p = repair(picture, &grid, cell, inside).ok_or(not_whole.clone())?;
        grid.insert(cell, p);
    }
    // The labellings that keep the board's handedness: (a, b) ↦ (col, row) by a rotation of 0° or
    // 180° when the window lies along the board, 90° or 270° when across.
    let turns: [Turn; 2] = if w == c {
        [Turn::None, Turn::Half]
    } else {
        [Turn::Quarter, Turn::ThreeQuarters]
    };
    let labelled: Vec<Vec<Vector2<f64>>> = turns
        .iter()
        .map(|turn| {
            let mut pixels = vec![Vector2::zeros(); (cols * rows) as usize];
            for a in 0..w {
                for b in 0..h {
                    let (col, row) = turn.apply(a, b, c, r);
                    pixels[(row * c + col) as usize] = grid[&(u0 + a, v0 + b)];
                }
            }
            pixels
        })
        .collect();
    // How much darker the square at corner 0 is than the square beside it.
    let darkness = |p: &[Vector2<f64>]| {
        let cell = |k: usize| {
            let centre = (p[k] + p[k + 1] + p[k + cols as usize] + p[k + cols as usize + 1]) / 4.0;
            let spread = (p[k + cols as usize + 1] - p[k]) * 0.15;
            let across = Vector2::new(-spread.y, spread.x);
            [Vector2::zeros(), spread, -spread, across, -across]
                .iter()
                .map(|d| picture.sample(&(centre + d)))
                .sum::<f64>()
                / 5.0
        };
        cell(1) - cell(0)
    };
    let scores: Vec<f64> = labelled.iter().map(|p| darkness(p)).collect();
    let pick = if (scores[0] > 0.0) != (scores[1] > 0.0) {
        if scores[0] > 0.0 { 0 } else { 1 }
    } else {
        // A symmetric board: corner 0 nearer the top-left of the picture.
        let corner = |p: &[Vector2<f64>]| p[0].x + p[0].y;
        if corner(&labelled[0]) <= corner(&labelled[1]) {
            0
        } else {
            1
        }
    };
    Ok(Detection {
        ids: (0..(cols * rows) as usize).collect(),
        pixels: labelled[pick].clone(),
        worst_local_residual: 0.0,
    })
}

/// Refuses a detection (`cols` × `rows` corners a board, any of them present) with a corner far from
/// the local homography of its present neighbours (its 3 × 3 window, moved inside the board at the
/// borders; five neighbours at least). Boards narrower than three corners have no neighbourhood to
/// check.
fn check_consistency(mut det: Detection, cols: usize, rows: usize) -> Result<Detection, DetectError> {
    let worst = worst_local_residual(&det, cols, rows);
    det.worst_local_residual = worst.1;
    if worst.1 > MAX_LOCAL_RESIDUAL_PX {
        return Err(DetectError::Inconsistent {
            id: worst.0,
            residual: worst.1,
        });
    }
    Ok(det)
}

/// The corner farthest from the local homography of its neighbours ([`check_consistency`]), and
/// how far, pixels; (0, 0) on a board narrower than three corners.
fn worst_local_residual(det: &Detection, cols: usize, rows: usize) -> (usize, f64) {
    if cols < 3 || rows < 3 {
        return (0, 0.0);
    }
    let at: HashMap<(usize, usize), Vector2<f64>> = det
        .ids
        .iter()
        .zip(&det.pixels)
        .map(|(&k, p)| ((k % cols, k / cols), *p))
        .collect();
    let mut worst = (0usize, 0.0f64);
    for (&id, pixel) in det.ids.iter().zip(&det.pixels) {
        let (col, row) = (id % cols, id / cols);
        let c0 = col.saturating_sub(1).min(cols - 3);
        let r0 = row.saturating_sub(1).min(rows - 3);
        let mut src = vec![];
        let mut dst = vec![];
        for rr in r0..r0 + 3 {
            for cc in c0..c0 + 3 {
                if let Some(p) = at.get(&(cc, rr)).filter(|_| (cc, rr) != (col, row)) {
                    src.push(Vector2::new(cc as f64, rr as f64));
                    dst.push(*p);
                }
            }
        }
        if src.len() < 5 {
            continue;
        }
        let Some(h) = homography::fit(&src, &dst) else {
            continue;
        };
        let residual = (homography::apply(&h, &Vector2::new(col as f64, row as f64)) - pixel).norm();
        if residual > worst.1 {
            worst = (id, residual);
        }
    }
    worst
}
