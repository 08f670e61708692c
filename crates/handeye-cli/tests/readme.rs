//! The README's commands, run as a new user pastes them from the checkout's root: every line of its
//! `sh` blocks that runs `target/release/handeye` (with the binary under test, and `/tmp/` a fresh
//! folder), each of which must succeed, and each `--format ros2` one print a publisher to paste.
//! The other lines are the build and install commands, which `.ci/run` runs itself.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The lines of the README's ```sh blocks.
fn sh_lines(readme: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut inside = false;
    for line in readme.lines() {
        match line.trim() {
            "```sh" => inside = true,
            "```" => inside = false,
            l if inside && !l.is_empty() && !l.starts_with('#') => lines.push(l.to_string()),
            _ => {}
        }
    }
    lines
}

#[test]
fn every_readme_command_runs_as_pasted() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = sh_lines(&readme);
    let tmp = tempfile::TempDir::new().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("handeye");
    let mut ran = 0;
    let mut ros2 = 0;
    for line in &lines {
        let Some(args) = line.strip_prefix("target/release/handeye ") else {
            // Only the build, the tests and the Python package's install are run otherwise.
            assert!(
                ["cargo ", "pip ", "python "].iter().any(|p| line.starts_with(p)),
                "a README command that is neither handeye's nor a build's: {line}"
            );
            continue;
        };
        let args: Vec<String> = args
            .split_whitespace()
            .map(|a| a.replace("/tmp/", &format!("{}/", tmp.path().display())))
            .collect();
        let out = std::process::Command::new(&bin)
            .current_dir(root())
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{line}\nexit {:?}\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
        if args.windows(2).any(|w| w == ["--format", "ros2"]) {
            let text = String::from_utf8_lossy(&out.stdout);
            assert!(
                text.contains("ros2 run tf2_ros static_transform_publisher --x "),
                "{line}: {text}"
            );
            ros2 += 1;
        }
        ran += 1;
    }
    // The quick start's, the pictures', the joints' and the three recipes' commands.
    assert!(ran >= 10, "{ran} commands");
    assert!(ros2 >= 3, "{ros2} recipes end in a ROS 2 transform");
}
