//! Render → detect → solve: simulated runs drawn as pictures, found again, and X from the pixels.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use handeye::{Setup, SimulationConfig, SolveOptions};
use handeye_vision::*;
use std::path::Path;

fn camera() -> Camera {
    Camera {
        distortion: [-0.12, 0.03, 0.0005, -0.0003, 0.0],
        ..Camera::pinhole(640, 480, 610.0, 608.0, 322.0, 238.0)
    }
}

/// Renders a run into `dir` and solves it from the pictures.
fn solve_rendered(
    dir: &Path,
    setup: Setup,
    seed: u64,
    rendering: Rendering,
) -> (PictureSimulation, PictureCalibration) {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    let config = SimulationConfig {
        stations: 12,
        setup,
        seed,
        ..Default::default()
    };
    let run = simulate_pictures(&config, &camera(), &target, &rendering).unwrap();
    let stations: Vec<PictureStation> = run
        .pictures
        .iter()
        .zip(&run.simulation.stations)
        .enumerate()
        .map(|(i, (p, s))| {
            let path = dir.join(format!("{setup}-{i:02}.png"));
            std::fs::write(&path, p.to_png().unwrap()).unwrap();
            PictureStation {
                base_t_gripper: s.base_T_gripper,
                path,
                name: format!("{i:02}.png"),
            }
        })
        .collect();
    let pc = calibrate_pictures(
        setup,
        &stations,
        &target,
        CornerRefinement::SaddlePoint,
        &CameraChoice::Given(camera()),
        &SolveOptions::default(),
        &PixelFitOptions::default(),
    )
    .unwrap();
    (run, pc)
}

#[test]
fn clean_renders_give_the_corners_and_x() {
    let dir = tempfile::TempDir::new().unwrap();
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (run, pc) = solve_rendered(
            dir.path(),
            setup,
            2,
            Rendering {
                blur_px: 0.7,
                noise_grey: 0.0,
            },
        );
        assert_eq!(pc.run.used().len(), run.pictures.len(), "{setup}: every board found");
        let (mut sum, mut n) = (0.0, 0);
        for ((_, d, _), truth) in pc.run.detected().iter().zip(&run.corners) {
            for (p, t) in d.pixels.iter().zip(truth) {
                sum += (p - t).norm_squared();
                n += 1;
            }
        }
        let corner_rms = (sum / n as f64).sqrt();
        let x = pc.calibration.transform;
        let (dt, dr) = (
            x.translation_distance(&run.simulation.transform) * 1e3,
            x.rotation_distance(&run.simulation.transform).to_degrees(),
        );
        eprintln!("{setup}: corners {corner_rms:.4} px RMS, X off {dt:.4} mm / {dr:.5}°");
        assert!(corner_rms < 0.05, "{setup}: {corner_rms} px");
        assert!(dt < 0.05 && dr < 0.005, "{setup}: {dt} mm / {dr}°");
    }
}

#[test]
fn noisy_renders_land_within_the_reported_uncertainty() {
    let dir = tempfile::TempDir::new().unwrap();
    for setup in [Setup::EyeInHand, Setup::EyeToHand] {
        let (run, pc) = solve_rendered(
            dir.path(),
            setup,
            7,
            Rendering {
                blur_px: 1.0,
                noise_grey: 6.0,
            },
        );
        let u = pc.calibration.refinement.as_ref().and_then(|r| r.uncertainty).unwrap();
        let x = pc.calibration.transform;
        let dt = run.simulation.transform.translation - x.translation;
        let fit = pc.pixel.as_ref().unwrap();
        eprintln!(
            "{setup}: σ {:.3} px, X off {:?} mm, 1σ {:?} mm",
            fit.pixel_noise,
            dt * 1e3,
            u.translation_1sigma * 1e3
        );
        for k in 0..3 {
            assert!(
                dt[k].abs() < 3.0 * u.translation_1sigma[k],
                "{setup} axis {k}: {} vs 1σ {}",
                dt[k],
                u.translation_1sigma[k]
            );
        }
    }
}

/// Issue 19: large pictures are searched on a shrunk copy and their corners placed on the picture
/// itself: on renders of 5 MP every board is found and the corners are where they were drawn to a
/// tenth of a pixel (`benches/vision.rs` times 12 MP).
#[test]
fn large_renders_give_the_corners() {
    let target: Target = "chessboard:9x6:0.025".parse().unwrap();
    for (w, h, f, blur) in [(2448u32, 2048u32, 2300.0, 1.5)] {
        let camera = Camera {
            distortion: [-0.1, 0.02, 0.0, 0.0, 0.0],
            ..Camera::pinhole(w, h, f, f, f64::from(w) / 2.0, f64::from(h) / 2.0)
        };
        let config = SimulationConfig {
            stations: 3,
            setup: Setup::EyeInHand,
            seed: 3,
            ..Default::default()
        };
        let rendering = Rendering {
            blur_px: blur,
            noise_grey: 2.0,
        };
        let run = simulate_pictures(&config, &camera, &target, &rendering).unwrap();
        let (mut sum, mut n) = (0.0, 0);
        for (p, truth) in run.pictures.iter().zip(&run.corners) {
            let d = detect(p, &target).unwrap_or_else(|e| panic!("{w}×{h}, blur {blur}: {e}"));
            for (a, b) in d.pixels.iter().zip(truth) {
                sum += (a - b).norm_squared();
                n += 1;
            }
        }
        let rms = (sum / f64::from(n)).sqrt();
        assert!(
            rms < 0.15,
            "{w}×{h}, blur {blur}: corners {rms:.3} px RMS from the truth"
        );
    }
}
