//! Boards under growing perspective, for `bench/keystone.py`: for each tilt of the board away from
//! the camera, 16 renders of the 9 × 6 board (640 × 480, blur 0.7 px, noise 2 grey levels, random
//! turn in the board's plane), written as PNG with their true corners, and whether this crate's
//! detector found the whole board and how far from the truth.
//!
//! Usage: cargo run --release -p handeye-vision --example keystone -- OUT_DIR
//! Prints CSV: file,tilt_deg,keystone,found,rms_px (keystone = 1 − shortest / longest board edge).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a example: a failed unwrap stops it, as it should

use handeye::Transform;
use handeye_vision::{Camera, RayGrid, Rendering, Target, board_in_view, detect, render};
use nalgebra::{Rotation3, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use std::io::Write;
use std::path::PathBuf;

const TILTS_DEG: [f64; 8] = [0.0, 20.0, 35.0, 45.0, 55.0, 60.0, 65.0, 70.0];
const PER_TILT: usize = 16;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(std::env::args().nth(1).ok_or("usage: keystone OUT_DIR")?);
    std::fs::create_dir_all(&out)?;
    let camera = Camera {
        distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
        ..Camera::pinhole(640, 480, 600.0, 600.0, 320.0, 240.0)
    };
    let target: Target = "chessboard:9x6:0.025".parse()?;
    let (w, h) = target.extent();
    let grid = RayGrid::new(&camera);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut truth_file = std::fs::File::create(out.join("truth.csv"))?;
    writeln!(truth_file, "file,corner,x,y")?;
    println!("file,tilt_deg,keystone,found,rms_px");
    for tilt in TILTS_DEG {
        let mut made = 0;
        while made < PER_TILT {
            // The board centred on the optical axis, turned in its plane, tilted about the
            // camera's x axis, at a distance that keeps it in view.
            let spin = Rotation3::from_axis_angle(&Vector3::z_axis(), rng.random_range(-0.4..0.4));
            let lean = Rotation3::from_axis_angle(&Vector3::x_axis(), tilt.to_radians());
            let r = lean * spin;
            let centre = Vector3::new(w / 2.0, h / 2.0, 0.0);
            let z = rng.random_range(0.28..0.42);
            let shift = Vector3::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02), z);
            let pose = Transform::new(*r.matrix(), shift - r * centre);
            if !board_in_view(&camera, &target, &pose, 8.0) {
                continue;
            }
            let truth: Vec<Vector2<f64>> = target
                .object_points()
                .iter()
                .map(|o| camera.project(&(pose.rotation * o + pose.translation)))
                .collect::<Option<_>>()
                .ok_or("corner behind the camera")?;
            let (cols, rows) = target.grid();
            let (c, r) = (cols as usize, rows as usize);
            let edges = [
                (truth[0] - truth[c - 1]).norm(),
                (truth[c * (r - 1)] - truth[c * r - 1]).norm(),
                (truth[0] - truth[c * (r - 1)]).norm() * (c - 1) as f64 / (r - 1) as f64,
                (truth[c - 1] - truth[c * r - 1]).norm() * (c - 1) as f64 / (r - 1) as f64,
            ];
            let keystone =
                1.0 - edges.iter().cloned().fold(f64::MAX, f64::min) / edges.iter().cloned().fold(0.0, f64::max);
            let picture = render(&grid, &target, &pose, &Rendering::default(), &mut rng);
            let name = format!("tilt{:02}_{made:02}.png", tilt as u32);
            std::fs::write(out.join(&name), picture.to_png()?)?;
            for (k, p) in truth.iter().enumerate() {
                writeln!(truth_file, "{name},{k},{},{}", p.x, p.y)?;
            }
            let (found, rms) = match detect(&picture, &target) {
                Ok(d) => {
                    let s: f64 = d.pixels.iter().zip(&truth).map(|(a, b)| (a - b).norm_squared()).sum();
                    (1, (s / truth.len() as f64).sqrt())
                }
                Err(_) => (0, f64::NAN),
            };
            println!("{name},{tilt},{keystone:.3},{found},{rms:.4}");
            made += 1;
        }
    }
    Ok(())
}
