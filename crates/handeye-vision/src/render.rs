//! Pictures of a board as a camera would take them, for simulated runs with known corners:
//! each pixel's colour is the board seen along the rays through a 3 × 3 grid of points inside it
//! (through the lens distortion, so straight edges bend as they do in a real lens), averaged
//! (anti-aliasing), then blurred (a Gaussian of σ pixels, as defocus and the lens do) and noised
//! (Gaussian, in grey levels).
//!
//! The board is printed on white paper with a margin of half a square around its outer squares, on
//! a mid-grey background; the square between corners 0, 1, COLS and COLS + 1 is black, as OpenCV's
//! labelling has it.

use crate::camera::Camera;
use crate::picture::Picture;
use crate::target::Target;
use calib_targets::image::{GrayImage, Luma, imageops};
use handeye::Transform;
use nalgebra::{Vector2, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Sub-samples per pixel along each axis.
const SUPERSAMPLE: usize = 3;

/// How a picture is degraded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rendering {
    /// Gaussian blur σ, pixels (0: none).
    pub blur_px: f64,
    /// Gaussian noise σ, grey levels (0: none).
    pub noise_grey: f64,
}

impl Default for Rendering {
    fn default() -> Self {
        Self {
            blur_px: 0.7,
            noise_grey: 2.0,
        }
    }
}

/// The most pixels a picture is rendered with: its rays take 72 bytes a pixel (nine sub-samples of
/// two f32), 1.4 GB at this size.
pub const MAX_RENDER_PIXELS: u64 = 20_000_000;

/// Undistorted normalized coordinates of a camera's sub-sample grid, computed once per camera. Held
/// as f32 (a 24-bit mantissa places a ray to 1e-7 of the focal length, a ten-thousandth of a pixel
/// at 4000 px) to halve the memory of a large camera's grid.
pub struct RayGrid {
    camera: Camera,
    rays: Vec<[f32; 2]>,
}

impl RayGrid {
    /// The rays of every sub-sample of `camera`'s pixels.
    pub fn new(camera: &Camera) -> Self {
        let (w, h) = (
            camera.width as usize * SUPERSAMPLE,
            camera.height as usize * SUPERSAMPLE,
        );
        let step = 1.0 / SUPERSAMPLE as f64;
        let rays = (0..h)
            .into_par_iter()
            .flat_map_iter(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let px = Vector2::new((x as f64 + 0.5) * step - 0.5, (y as f64 + 0.5) * step - 0.5);
                let ray = camera.undistort(&px);
                [ray.x as f32, ray.y as f32]
            })
            .collect();
        Self { camera: *camera, rays }
    }
}

const BLACK: f64 = 20.0;
const WHITE: f64 = 235.0;
const BACKGROUND: f64 = 110.0;

/// A board ready to be looked at: its target and, for ChArUco, its markers' codes.
pub(crate) struct Printed<'a> {
    target: &'a Target,
    /// Bits per marker side, and one code per marker (bit `y · n + x` set: cell (x, y) black).
    markers: Option<(usize, &'static [u64])>,
}

impl<'a> Printed<'a> {
    pub(crate) fn new(target: &'a Target) -> Self {
        let markers = match target {
            Target::Chessboard { .. } => None,
            Target::Charuco { dictionary, .. } => {
                calib_targets::aruco::builtins::builtin_dictionary(dictionary).map(|d| (d.marker_size(), d.codes()))
            }
        };
        Self { target, markers }
    }

    /// The grey level of the board at board coordinates (metres): the squares, the markers, a white
    /// margin of half a square, then the background.
    pub(crate) fn shade(&self, q: &Vector2<f64>) -> f64 {
        match *self.target {
            Target::Chessboard { cols, rows, square } => {
                // Squares from one square before corner 0 to one square after the last.
                let (i, j) = ((q.x / square).floor() as i64 + 1, (q.y / square).floor() as i64 + 1);
                if (0..=cols as i64).contains(&i) && (0..=rows as i64).contains(&j) {
                    return if (i + j) % 2 == 0 { BLACK } else { WHITE };
                }
                margin_or_background(q, paper(self.target))
            }
            Target::Charuco {
                cols,
                rows,
                square,
                marker,
                ..
            } => {
                let (i, j) = ((q.x / square).floor() as i64, (q.y / square).floor() as i64);
                if !((0..cols as i64).contains(&i) && (0..rows as i64).contains(&j)) {
                    return margin_or_background(q, paper(self.target));
                }
                if (i + j) % 2 == 0 {
                    return BLACK;
                }
                let Some((bits, codes)) = self.markers else {
                    return WHITE;
                };
                // The marker: centred in its square, a black border cell round `bits` × `bits` cells.
                let inset = 0.5 * (square - marker);
                let (u, v) = (q.x - i as f64 * square - inset, q.y - j as f64 * square - inset);
                if !(0.0..marker).contains(&u) || !(0.0..marker).contains(&v) {
                    return WHITE;
                }
                let cell = marker / (bits + 2) as f64;
                let (cx, cy) = ((u / cell) as usize, (v / cell) as usize);
                let id = charuco_marker_id(cols as usize, i as usize, j as usize);
                if marker_cell_black(codes.get(id).copied().unwrap_or(0), bits, cx, cy) {
                    BLACK
                } else {
                    WHITE
                }
            }
        }
    }
}

/// The white paper the board is printed on, `(x0, y0, x1, y1)` in the board's frame (metres): half
/// a square round its outer squares.
pub(crate) fn paper(target: &Target) -> [f64; 4] {
    match *target {
        Target::Chessboard { cols, rows, square } => [
            -1.5 * square,
            -1.5 * square,
            (cols as f64 + 0.5) * square,
            (rows as f64 + 0.5) * square,
        ],
        Target::Charuco { cols, rows, square, .. } => [
            -0.5 * square,
            -0.5 * square,
            (cols as f64 + 0.5) * square,
            (rows as f64 + 0.5) * square,
        ],
    }
}

/// Whether cell (cx, cy) of a marker of `bits` × `bits` code cells inside a one-cell border is
/// black: the border, and the code's set bits (bit `y · bits + x` for cell (x + 1, y + 1)).
pub(crate) fn marker_cell_black(code: u64, bits: usize, cx: usize, cy: usize) -> bool {
    cx == 0 || cy == 0 || cx > bits || cy > bits || code >> ((cy - 1) * bits + (cx - 1)) & 1 == 1
}

fn margin_or_background(q: &Vector2<f64>, [lo_x, lo_y, hi_x, hi_y]: [f64; 4]) -> f64 {
    if q.x >= lo_x && q.x <= hi_x && q.y >= lo_y && q.y <= hi_y {
        WHITE
    } else {
        BACKGROUND
    }
}

/// The marker in white square (i, j) of a ChArUco board `cols` squares wide: OpenCV numbers the white
/// squares row by row, and square (0, 0) is black.
pub(crate) fn charuco_marker_id(cols: usize, i: usize, j: usize) -> usize {
    // White squares in the rows above: half of each row, the odd rows one more when the width is odd.
    let above = if cols.is_multiple_of(2) {
        j * cols / 2
    } else {
        j.div_ceil(2) * (cols / 2) + (j / 2) * (cols / 2 + 1)
    };
    // White squares before column i in row j: the odd columns in an even row, the even ones in an odd.
    let before = if j.is_multiple_of(2) { i / 2 } else { i.div_ceil(2) };
    above + before
}

/// The picture `camera` takes of `target` at `sensor_T_target`.
pub fn render(
    grid: &RayGrid,
    target: &Target,
    sensor_t_target: &Transform,
    rendering: &Rendering,
    rng: &mut impl Rng,
) -> Picture {
    let cam = &grid.camera;
    let (w, h) = (cam.width as usize, cam.height as usize);
    let normal = sensor_t_target.rotation.column(2).into_owned();
    let along = normal.dot(&sensor_t_target.translation);
    let to_board = sensor_t_target.inverse();
    let printed = Printed::new(target);
    let mut sums = vec![0.0f64; w * h];
    let row_len = w * SUPERSAMPLE;
    for (k, ray) in grid.rays.iter().enumerate() {
        let (sx, sy) = (k % row_len, k / row_len);
        let d = Vector3::new(f64::from(ray[0]), f64::from(ray[1]), 1.0);
        let facing = normal.dot(&d);
        let grey = if facing.abs() > 1e-12 && along / facing > 0.0 {
            let p = d * (along / facing);
            let q = to_board.rotation * p + to_board.translation;
            printed.shade(&Vector2::new(q.x, q.y))
        } else {
            BACKGROUND
        };
        sums[(sy / SUPERSAMPLE) * w + sx / SUPERSAMPLE] += grey;
    }
    let n = (SUPERSAMPLE * SUPERSAMPLE) as f64;
    let mut img = GrayImage::from_fn(cam.width, cam.height, |x, y| {
        Luma([(sums[y as usize * w + x as usize] / n).round().clamp(0.0, 255.0) as u8])
    });
    if rendering.blur_px > 0.0 {
        img = imageops::blur(&img, rendering.blur_px as f32);
    }
    if rendering.noise_grey > 0.0 {
        for p in img.pixels_mut() {
            let v = p.0[0] as f64 + rendering.noise_grey * rng.sample::<f64, _>(StandardNormal);
            p.0[0] = v.round().clamp(0.0, 255.0) as u8;
        }
    }
    Picture(img)
}

/// Whether every corner of `target` at `sensor_T_target` projects inside `camera`'s picture with
/// `margin` pixels to spare, and the board faces the camera.
pub fn board_in_view(camera: &Camera, target: &Target, sensor_t_target: &Transform, margin: f64) -> bool {
    let facing = sensor_t_target.rotation.column(2).dot(&sensor_t_target.translation) > 0.0;
    facing
        && target.object_points().iter().all(|o| {
            camera
                .project(&(sensor_t_target.rotation * o + sensor_t_target.translation))
                .is_some_and(|p| {
                    p.x >= margin
                        && p.y >= margin
                        && p.x <= camera.width as f64 - 1.0 - margin
                        && p.y <= camera.height as f64 - 1.0 - margin
                })
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::detect;
    use handeye::geometry::exp_rotation;
    use rand::SeedableRng;

    /// A clean render is found with corners within 0.05 px RMS of where they project.
    #[test]
    fn clean_renders_are_detected_at_the_true_corners() {
        let camera = Camera {
            distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
            ..Camera::pinhole(640, 480, 600.0, 600.0, 320.0, 240.0)
        };
        let target: Target = "chessboard:9x6:0.025".parse().unwrap();
        let grid = RayGrid::new(&camera);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let pose = Transform::new(
            exp_rotation(&Vector3::new(0.3, -0.25, 0.2)),
            Vector3::new(-0.1, -0.06, 0.45),
        );
        assert!(board_in_view(&camera, &target, &pose, 10.0));
        let picture = render(
            &grid,
            &target,
            &pose,
            &Rendering {
                blur_px: 0.7,
                noise_grey: 0.0,
            },
            &mut rng,
        );
        let d = detect(&picture, &target).unwrap();
        let truth: Vec<Vector2<f64>> = target
            .object_points()
            .iter()
            .map(|o| camera.project(&(pose.rotation * o + pose.translation)).unwrap())
            .collect();
        let rms = (d
            .pixels
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).norm_squared())
            .sum::<f64>()
            / 54.0)
            .sqrt();
        assert!(rms < 0.05, "{rms} px RMS");
    }

    /// A board tilted 65° away from the camera (its far edge 55 % shorter than its near one): the
    /// detector loses corners along the far row, and the repair must put them back where they
    /// project, not merely somewhere the refiner accepts.
    #[test]
    fn steep_views_are_found_with_their_far_corners_in_place() {
        let camera = Camera {
            distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
            ..Camera::pinhole(640, 480, 600.0, 600.0, 320.0, 240.0)
        };
        let target: Target = "chessboard:9x6:0.025".parse().unwrap();
        let grid = RayGrid::new(&camera);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (w, h) = target.extent();
        let centre = Vector3::new(w / 2.0, h / 2.0, 0.0);
        let mut found = 0;
        for spin in [-0.3, -0.1, 0.1, 0.3] {
            let r =
                exp_rotation(&Vector3::new(65f64.to_radians(), 0.0, 0.0)) * exp_rotation(&Vector3::new(0.0, 0.0, spin));
            let pose = Transform::new(r, Vector3::new(0.0, 0.0, 0.33) - r * centre);
            assert!(board_in_view(&camera, &target, &pose, 8.0));
            let picture = render(&grid, &target, &pose, &Rendering::default(), &mut rng);
            let Ok(d) = detect(&picture, &target) else { continue };
            found += 1;
            for (k, p) in d.pixels.iter().enumerate() {
                let o = target.object_point(k);
                let truth = camera.project(&(pose.rotation * o + pose.translation)).unwrap();
                assert!(
                    (p - truth).norm() < 0.3,
                    "spin {spin}: corner {k} is {} px off",
                    (p - truth).norm()
                );
            }
        }
        assert!(found >= 3, "{found} of 4 steep boards found");
    }

    /// The markers sit where OpenCV's `CharucoBoard((cols, rows), …).getObjPoints()` puts them: (id,
    /// column, row) as OpenCV 5.1 printed them for a 7 × 5 and an 8 × 6 board.
    #[test]
    fn charuco_markers_are_numbered_as_opencv_numbers_them() {
        for (id, i, j) in [(0, 1, 0), (2, 5, 0), (3, 0, 1), (6, 6, 1), (7, 1, 2), (9, 5, 2)] {
            assert_eq!(charuco_marker_id(7, i, j), id, "7×5 ({i}, {j})");
        }
        for (id, i, j) in [
            (0, 1, 0),
            (3, 7, 0),
            (4, 0, 1),
            (7, 6, 1),
            (8, 1, 2),
            (17, 3, 4),
            (23, 6, 5),
        ] {
            assert_eq!(charuco_marker_id(8, i, j), id, "8×6 ({i}, {j})");
        }
    }
}
