//! `handeye report`: one self-contained HTML page, checked as text and, where Debian's chromium is
//! installed (`.ci/run` installs it), rendered headless without console errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

mod common;

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(path)
}

fn report(out: &Path) -> String {
    Command::cargo_bin("handeye")
        .unwrap()
        .arg("report")
        .arg(data("camodocal-eye-to-hand/stations.csv"))
        .args(["--setup", "eye-to-hand", "--html"])
        .arg(out)
        .assert()
        .success();
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn the_page_is_self_contained_and_complete() {
    let dir = TempDir::new().unwrap();
    let page = report(&dir.path().join("r.html"));
    assert!(page.starts_with("<!DOCTYPE html>"));
    for needle in [
        "id=\"verdict\"",
        "id=\"result\"",
        "id=\"methods\"",
        "<svg class=\"bars\"",
        "<svg class=\"axes\"",
        "±",
    ] {
        assert!(page.contains(needle), "missing {needle}");
    }
    // No network: nothing loaded from elsewhere.
    for banned in ["http://", "https://", "<script", "<link", "src="] {
        assert!(!page.contains(banned), "found {banned}");
    }
    // Every method has a row; the outliers the default method found are the red bars (two plots).
    for m in common::METHODS {
        assert!(page.contains(&format!("<tr><th>{m}</th>")), "no row for {m}");
    }
    assert!(page.contains("station 37: ") && page.contains("(outlier)"));
    let red = page.matches("class=\"outlier\"").count();
    assert!(red >= 2 && red.is_multiple_of(2), "{red}");
    assert!(!page.contains("NaN"));
}

#[test]
fn an_existing_page_is_not_replaced_without_force() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("mine.html");
    std::fs::write(&out, "precious").unwrap();
    Command::cargo_bin("handeye")
        .unwrap()
        .arg("report")
        .arg(data("camodocal-eye-to-hand/stations.csv"))
        .arg("--html")
        .arg(&out)
        .assert()
        .code(1);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
}

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

#[test]
fn the_page_renders_in_headless_chromium_without_console_errors() {
    let Some(browser) = chromium() else {
        println!("skipping: chromium is not installed (.ci/run installs Debian's chromium)");
        return;
    };
    let dir = TempDir::new().unwrap();
    let page = dir.path().join("r.html");
    report(&page);
    let profile = dir.path().join("profile");
    let out = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(
        dom.contains("id=\"verdict\"") && dom.contains("<svg"),
        "chromium did not render the page:\n{log}"
    );
    let console: Vec<&str> = log
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
        .collect();
    assert!(console.is_empty(), "console messages: {console:?}");
}

/// From pictures, the page adds each picture's RMS and the worst three drawn with their corners,
/// embedded (still nothing loaded from elsewhere).
#[test]
fn the_page_from_pictures_shows_the_worst_pictures() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("rig.html");
    let rig = data("opencv-stereo-chessboard");
    Command::cargo_bin("handeye")
        .unwrap()
        .arg("report")
        .arg(rig.join("stations.csv"))
        .args(["--target", "chessboard:9x6:0.025", "--camera"])
        .arg(rig.join("right_intrinsics.yml"))
        .arg("--html")
        .arg(&out)
        .assert()
        .success();
    let page = std::fs::read_to_string(&out).unwrap();
    assert!(page.contains("id=\"image-rms\"") && page.contains("<h2>Pictures</h2>"));
    assert_eq!(page.matches("<img src=\"data:image/png;base64,").count(), 3);
    assert!(page.contains("right02.jpg: 0."), "the worst picture is named");
    for banned in ["http://", "https://", "<script", "<link"] {
        assert!(!page.contains(banned), "found {banned}");
    }
}

/// `report` on a million stations wrote a 227 MB page, a bar a station. Beyond 10,000 stations the
/// page shows histograms over all of them and bars for a sample, the outliers among it.
#[test]
fn a_long_recording_gets_histograms_and_a_sample() {
    let dir = TempDir::new().unwrap();
    let csv = dir.path().join("long.csv");
    Command::cargo_bin("handeye")
        .unwrap()
        .args([
            "simulate",
            "--stations",
            "20000",
            "--seed",
            "3",
            "--rot-noise-deg",
            "0.1",
        ])
        .args(["--trans-noise-mm", "1", "--outliers", "0.01", "--out"])
        .arg(&csv)
        .assert()
        .success();
    let page_path = dir.path().join("long.html");
    Command::cargo_bin("handeye")
        .unwrap()
        .arg("report")
        .arg(&csv)
        .arg("--html")
        .arg(&page_path)
        .assert()
        .success();
    let page = std::fs::read_to_string(&page_path).unwrap();
    let bars = page.matches("<rect").count();
    assert!(
        page.contains("residual histogram") && page.contains("20000 stations"),
        "no histogram"
    );
    assert!(bars < 2 * (2_000 + 40) + 100, "{bars} bars");
    assert!(page.len() < 3_000_000, "{} bytes", page.len());
    assert!(page.contains("(outlier)"), "the sample shows no outlier");
    // Beyond 5,000 stations the cross-validation runs only when asked, and the page says so.
    assert!(
        page.contains("Cross-validation: not run for 20000 stations"),
        "no word of the cross-validation"
    );
}

/// Issue 20: the page draws the cell in 3-D from three sides and names every frame it draws (the
/// base, the gripper, the sensor, the target, each working point), a gripper per station; it has the
/// cross-validation's bars and the working points' lines.
#[test]
fn the_page_names_every_frame_it_draws() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("r.html");
    Command::cargo_bin("handeye")
        .unwrap()
        .arg("report")
        .arg(data("moveit-eye-to-hand/stations.csv"))
        .args([
            "--setup",
            "eye-to-hand",
            "--at",
            "0,0,0.8",
            "--at",
            "0.1,0,0.8",
            "--html",
        ])
        .arg(&out)
        .assert()
        .success();
    let page = std::fs::read_to_string(&out).unwrap();
    let start = page.find("<div id=\"scene\">").expect("a 3-D view");
    let scene = &page[start..start + page[start..].find("</div>").unwrap()];
    let views: Vec<&str> = scene.split("<svg class=\"scene\"").skip(1).collect();
    assert_eq!(views.len(), 3, "three viewpoints");
    for (view, name) in views.iter().zip(["top", "front", "side"]) {
        assert!(view.contains(&format!("aria-label=\"{name}")), "{name}");
        let labels: Vec<&str> = view
            .split("class=\"frame\"")
            .skip(1)
            .filter_map(|t| t.split_once('>').map(|(_, rest)| rest.split('<').next().unwrap_or("")))
            .collect();
        for frame in ["base", "gripper", "sensor", "target", "point 1", "point 2"] {
            assert!(labels.contains(&frame), "{name}: {frame} not labelled in {labels:?}");
        }
        // The view's axes are named, and every station's gripper is drawn.
        assert!(view.contains("→ ") && view.contains("↑ "), "{name}");
        assert_eq!(view.matches("<g class=\"gripper\">").count(), 50, "{name}");
        // Each point with its ellipse.
        assert_eq!(view.matches("<ellipse").count(), 2, "{name}");
    }
    assert!(page.contains("id=\"cross-validation-bars\""));
    assert!(page.contains("<h2>At the work</h2>"));
    assert!(!page.contains("NaN"));
}
