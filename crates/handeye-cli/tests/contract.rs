//! The command's contract held against the previous release: every output recorded in
//! `tests/contract/outputs` (see its README) must come out again. JSON and YAML equal by value (numbers
//! to 1e-12, relative to their size when above 1), everything else byte for byte, with the same exit
//! status and stderr.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

mod common;

use assert_cmd::Command;
use common::METHODS;
use serde_json::Value;
use std::path::PathBuf;

/// Keys a build may print that the recorded release did not (dotted paths below the report's root):
/// additions to the contract, never renames.
const ADDED_KEYS: &[&str] = &[
    "diagnostics.fit",
    "noise.shown_rot_deg",
    "noise.shown_trans_mm",
    // Issue 17: whose noise it is.
    "noise.robot_estimated",
    "noise.robot_rot_separable",
    "noise.robot_trans_separable",
    "noise.robot_share_rot",
    "noise.robot_share_trans",
    "noise.limited_by",
    // Issue 21: what the motions determine, and what was held where they leave X free.
    "motion_class",
    "constraints",
    // Issue 20: what the answer means at the work, and each station predicted by the others.
    "prediction",
    "cross_validation",
];

/// Keys added to every element of an array (issue 18: the option settings that fix a warning or a
/// finding), named by the last part of their place.
const ADDED_LEAVES: &[&str] = &["fix"];

/// The starts of text lines a build prints that the recorded release did not (issue 17: which
/// noise source limits X).
const ADDED_LINES: &[&str] = &[
    "Whose noise (",
    // Issue 21: the motions' class and what was held, when they leave X free.
    "Motions: ",
    "Held: ",
    "Known ",
    // Issue 18: the angles as roll-pitch-yaw, and the answer again after the station table.
    "  roll-pitch-yaw [deg]",
    "Answer: ",
    // Issue 20: cross-validation and the prediction at the work.
    "Cross-validation (",
    "  worst predicted stations: ",
    "  where each station puts the ",
    "At the work (",
    "  sensor [",
    "    X rotation ",
    "  (the robot's translation noise ",
];

/// Sentences issue 18 rephrased on purpose, recorded → now: the setup-mismatch warning named
/// `setup eye-to-hand`, not the option; it says "solve it as" and names the option as each front end
/// spells it.
const REPHRASED: &[(&str, &str)] = &[
    (
        "If so, solve with setup eye-to-hand",
        "If so, solve it as eye-to-hand (fix: --setup eye-to-hand)",
    ),
    (
        "If so, solve with setup eye-in-hand",
        "If so, solve it as eye-in-hand (fix: --setup eye-in-hand)",
    ),
];

/// The recorded text as issue 18 rephrased it ([`REPHRASED`]).
fn rephrased(recorded: &str) -> String {
    REPHRASED
        .iter()
        .fold(recorded.to_string(), |text, (old, new)| text.replace(old, new))
}

/// Outputs issue 18 changed on purpose, with why; they are held to what the change makes them
/// instead ([`check_changed`]).
const CHANGED: &[(&str, &str)] = &[
    (
        "moveit-as-eye-in-hand.check.",
        "issue 18: eye-to-hand data checked as eye-in-hand headlined inverted-sensor-poses and advised a \
         station; the setup is named, with its fix, and no station is advised",
    ),
    (
        "moveit-as-eye-in-hand.report",
        "issue 18: the page's diagnosis, as check's (the rest of the page as recorded)",
    ),
];

fn changed(label: &str) -> bool {
    CHANGED.iter().any(|(prefix, _)| label.starts_with(prefix))
}

/// What a [`CHANGED`] check output must say now.
fn check_changed(label: &str, got: &Value) {
    assert_eq!(got["verdict"], "fail", "{label}: {got}");
    let first = &got["findings"][0];
    assert_eq!(first["kind"], "setup-mismatch", "{label}: {got}");
    assert_eq!(first["fix"][0]["option"], "setup", "{label}: {got}");
    assert_eq!(first["fix"][0]["value"], "eye-to-hand", "{label}: {got}");
    assert!(
        first["message"]
            .as_str()
            .unwrap()
            .contains("(fix: --setup eye-to-hand)"),
        "{label}: {got}"
    );
    assert!(got["next_motion"].is_null(), "{label}: {got}");
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn outputs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/contract/outputs")
}

/// The inputs of capture.sh: (station file as named from the repository root, setup). The report
/// shows the name as given, so it is given the same way.
fn input(name: &str) -> (PathBuf, &'static str) {
    match name {
        "moveit" => ("tests/data/moveit-eye-to-hand/stations.csv".into(), "eye-to-hand"),
        "camodocal" => ("tests/data/camodocal-eye-to-hand/stations.csv".into(), "eye-to-hand"),
        "moveit-as-eye-in-hand" => ("tests/data/moveit-eye-to-hand/stations.csv".into(), "eye-in-hand"),
        "sim" => (
            "crates/handeye-cli/tests/contract/outputs/sim.csv".into(),
            "eye-in-hand",
        ),
        _ => unreachable!("no input {name}"),
    }
}

fn fixture(name: &str) -> String {
    std::fs::read_to_string(outputs().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn fixture_json(name: &str) -> Value {
    serde_json::from_str(&fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Runs `handeye ARGS` from the repository root and checks its status and stderr against
/// `NAME.status` (the status on the first line, stderr after it); returns stdout.
fn run_as_recorded(name: &str, args: &[&std::ffi::OsStr]) -> Option<String> {
    let out = Command::cargo_bin("handeye")
        .unwrap()
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    if let Some(words) = refused(name) {
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "{name}: refused on purpose: {err}");
        assert!(out.stdout.is_empty(), "{name}: a refusal prints nothing");
        for w in words {
            assert!(err.contains(w), "{name}: '{w}' not in: {err}");
        }
        return None;
    }
    let recorded = fixture(&format!("{name}.status"));
    let (status, stderr) = recorded.split_once('\n').unwrap_or((recorded.as_str(), ""));
    assert_eq!(out.status.code(), Some(status.parse().unwrap()), "{name}: exit status");
    assert_eq!(
        without_new_warnings(&String::from_utf8_lossy(&out.stderr)),
        rephrased(stderr),
        "{name}: stderr"
    );
    Some(without_new_warnings(&String::from_utf8(out.stdout).unwrap()))
}

/// Warning kinds added after the fixtures were recorded (issue 11), and the start of their
/// sentences: they are taken out of what is compared, each where it appears (the JSON's
/// `diagnostics.warnings`, the text's and stderr's warning lines).
const NEW_WARNINGS: &[(&str, &str)] = &[
    ("implausible-translation", "X places the sensor "),
    ("few-inliers", "only "),
    ("noise-below-data", "the sensor noise given "),
];

/// A page without the sections a build draws that the recorded release did not (issue 17: the
/// `Noise` section, which says which source limits X; issue 18: the `ROS 2` section, the snippet
/// that publishes X; issue 20: the accuracy sections).
fn without_added_sections(page: &str) -> String {
    let page = cut(page, "<h2>Noise</h2><p id=\"noise\">", "</p>");
    // Issue 20: cross-validation, the working point and the 3-D view of the cell.
    let page = cut(&page, "<h2>Cross-validation</h2>", "</div>");
    let page = cut(&page, "<h2>At the work</h2>", "</div>");
    let page = cut(&page, "<h2>The cell in 3-D</h2>", "</div>");
    without_charts(&cut(&page, "<h2>ROS 2</h2>", "</pre>"))
}

/// `page` without the first stretch from `start` to the next `end`, both included.
fn cut(page: &str, start: &str, end: &str) -> String {
    match page.find(start) {
        Some(at) => match page[at..].find(end) {
            Some(stop) => format!("{}{}", &page[..at], &page[at + stop + end.len()..]),
            None => page.to_string(),
        },
        None => page.to_string(),
    }
}

/// `page` without its bar charts, which issue 18 gave a value axis and station labels: the bars'
/// figures are the report's, held by the JSON outputs.
fn without_charts(page: &str) -> String {
    let mut page = page.to_string();
    while let Some(at) = page.find("<svg class=\"bars\"") {
        match page[at..].find("</svg>") {
            Some(stop) => page.replace_range(at..at + stop + "</svg>".len(), "[bars]"),
            None => break,
        }
    }
    page
}

/// `text` without the lines of [`NEW_WARNINGS`].
fn without_new_warnings(text: &str) -> String {
    text.split_inclusive('\n')
        .filter(|line| !ADDED_LINES.iter().any(|start| line.starts_with(start)))
        .filter(|line| {
            let l = line.trim_start_matches("handeye: ").trim_start();
            !NEW_WARNINGS
                .iter()
                .any(|(_, start)| l.strip_prefix("warning: ").is_some_and(|rest| rest.starts_with(start)))
        })
        .collect()
}

/// `report` without the warnings of [`NEW_WARNINGS`] kinds, at any depth.
fn without_new_warning_kinds(report: &Value) -> Value {
    match report {
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, v)| {
                    let v = match (k.as_str(), v) {
                        ("warnings", Value::Array(ws)) => Value::Array(
                            ws.iter()
                                .filter(|w| !NEW_WARNINGS.iter().any(|(kind, _)| w["kind"] == *kind))
                                .cloned()
                                .collect(),
                        ),
                        _ => without_new_warning_kinds(v),
                    };
                    (k.clone(), v)
                })
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(without_new_warning_kinds).collect()),
        other => other.clone(),
    }
}

/// Outputs whose numbers a later issue moved on purpose, with why: they are held to the recorded
/// ones within [`moved_tolerance`] (by quantity, in the report's units), and their text outputs
/// to the recorded ones with every number masked, so that every key, word, station and exit
/// status is still the recorded one.
const MOVED: &[(&str, &str)] = &[
    // Issue 11: after a consensus search the fit is repeated once with the noise of its optimum,
    // so that the answer no longer depends on the noise at the three-station start. The same
    // stations are left out; X moves by 0.07 mm at most (camodocal; 1σ 1.2 mm). On 100 simulated
    // runs with 20 % bad stations the error of X fell from 0.0783° / 0.902 mm to 0.0776° / 0.898 mm.
    ("sim.ml.", "issue 11: one more fit after the consensus"),
    ("sim.all.", "issue 11: one more fit after the consensus (the ml row)"),
    (
        "sim.report",
        "issue 11: one more fit after the consensus (the page shows ml)",
    ),
    ("camodocal.ml.", "issue 11: one more fit after the consensus"),
    (
        "camodocal.all.",
        "issue 11: one more fit after the consensus (the ml row)",
    ),
    (
        "camodocal.report",
        "issue 11: one more fit after the consensus (the page shows ml)",
    ),
    // Issue 17: the robot's noise is estimated with X. On MoveIt's recording the data cannot tell it
    // from the sensor's, so it is held at zero, and X moves by rounding only (1e-8 on a quaternion
    // component, from the variance components' own sensor estimate, REML's, in the weights).
    ("moveit.ml.", "issue 17: the robot's noise estimated with X"),
    (
        "moveit.all.",
        "issue 17: the robot's noise estimated with X (the ml row)",
    ),
    (
        "moveit.report",
        "issue 17: the robot's noise estimated with X (the page shows ml)",
    ),
    // The wrong setup's answer (residuals 32° / 276 mm, 1σ 40 mm, drawn only with
    // --allow-undetermined) means nothing; with the robot's noise estimated it is another
    // meaningless answer, 20° from the recorded one.
    (
        "moveit-as-eye-in-hand.report",
        "issue 17: the robot's noise estimated with X (an undetermined answer)",
    ),
];

/// How far a number of a [`MOVED`] output may be from the recorded one, by the quantity its place
/// in the report names, in that quantity's unit. Each is about twice the largest move measured when
/// the fixtures' moves were last reviewed (issue 16, on both moved recordings): 0.011 mm, 0.0053°,
/// 6.5e-5 m, 7.5e-5 on a quaternion or matrix component. Anything else (counts, stations, the
/// diagnostics computed before the fit) did not move, and is held to 1e-12.
fn moved_tolerance(path: &str) -> f64 {
    let last = path.rsplit('.').next().unwrap_or(path);
    let key = last.split('[').next().unwrap_or(last);
    if key.ends_with("_mm") || key.ends_with("_mm_1sigma") {
        0.02
    } else if key.ends_with("_deg") || key.ends_with("_deg_1sigma") {
        0.01
    } else if matches!(key, "translation" | "w" | "x" | "y" | "z" | "matrix") {
        // Metres, and the unitless components of a rotation (1e-4 is about 0.006°).
        1e-4
    } else {
        0.0
    }
}

/// How far a moved covariance entry may be, as a fraction of `sqrt(cᵢᵢ cⱼⱼ)` (its correlation's
/// scale): twice the 0.0158 measured (issue 17: the sensor's noise is the variance components'
/// REML estimate, which counts the twelve shared parameters per residual axis where the estimate
/// before split them evenly; camodocal's variances grew by 1.7 %).
const MOVED_COVARIANCE: f64 = 0.032;

/// Outputs a later issue turned into refusals on purpose, with why: they must now exit 3 with no
/// output and a message holding each of the words given.
const REFUSED: &[(&str, &str, &[&str])] = &[
    // Issue 11: an answer whose 1σ exceeds 2° or 25 mm is refused. MoveIt's eye-to-hand recording
    // solved as eye-in-hand gives 4.7° and 60 mm (its residuals are 32° and 276 mm), and says why.
    (
        "moveit-as-eye-in-hand.ml.",
        "issue 11: undetermined answers refused",
        &[
            "not determined well enough",
            "eye-to-hand setup far better",
            "(fix: --setup eye-to-hand)",
        ],
    ),
    (
        "moveit-as-eye-in-hand.all.",
        "issue 11: undetermined answers refused (the ml row)",
        &["not determined well enough", "eye-to-hand setup far better"],
    ),
    // The page is still written, for its diagnosis, but with no transform; --allow-undetermined
    // draws the page as recorded.
    (
        "moveit-as-eye-in-hand.report",
        "issue 11: the page of an undetermined answer shows no transform, and the status is 3",
        &["not determined well enough", "no transform"],
    ),
];

/// The words a [`REFUSED`] output's message must hold, or `None` for the rest (and for the outputs
/// that were refusals already, which stay as recorded).
fn refused(label: &str) -> Option<&'static [&'static str]> {
    let recorded_success =
        fixture(&format!("{label}.status")).starts_with("0\n") || fixture(&format!("{label}.status")) == "0";
    REFUSED
        .iter()
        .find(|(prefix, _, _)| label.starts_with(prefix))
        .filter(|_| recorded_success)
        .map(|r| r.2)
}

fn moved(label: &str) -> bool {
    MOVED.iter().any(|(prefix, _)| label.starts_with(prefix))
}

fn close(a: f64, b: f64, label: &str, path: &str) -> bool {
    let exact = 1e-12 * a.abs().max(b.abs()).max(1.0);
    let tolerance = if moved(label) && (path.starts_with("noise.") || path.contains("].noise.")) {
        // Issue 17: the noise levels are REML's estimate (see MOVED_COVARIANCE): 1.1 % on
        // camodocal's, twice that allowed.
        (0.022 * b.abs()).max(moved_tolerance(path)).max(exact)
    } else if moved(label) {
        moved_tolerance(path).max(exact)
    } else {
        exact
    };
    (a - b).abs() <= tolerance
}

/// A moved covariance (6 × 6, rows of numbers) against the recorded one, entry by entry on its
/// correlation scale.
fn same_covariance(got: &[Value], want: &[Value], label: &str, path: &str) {
    let matrix = |m: &[Value]| -> Vec<Vec<f64>> {
        m.iter()
            .map(|row| row.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect())
            .collect()
    };
    let (g, w) = (matrix(got), matrix(want));
    assert_eq!((g.len(), w.len()), (6, 6), "{label}: {path}");
    for i in 0..6 {
        for j in 0..6 {
            let scale = (w[i][i] * w[j][j]).sqrt();
            assert!(
                (g[i][j] - w[i][j]).abs() <= MOVED_COVARIANCE * scale,
                "{label}: {path}[{i}][{j}]: {} vs {}",
                g[i][j],
                w[i][j]
            );
        }
    }
}

/// `text` with every number replaced by `#`.
fn masked(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_number = false;
    for c in text.chars() {
        let part = c.is_ascii_digit() || (in_number && (c == '.' || c == 'e'));
        if part {
            if !in_number {
                out.push('#');
            }
        } else {
            out.push(c);
        }
        in_number = part;
    }
    out.replace("-#", "#")
}

/// `got` is the recorded text: byte for byte, or with numbers masked for a [`MOVED`] output.
fn assert_text(got: &str, want: &str, label: &str) {
    let want = &rephrased(want);
    if moved(label) {
        assert_eq!(masked(got), masked(want), "{label} (numbers masked)");
    } else {
        assert_eq!(got, want, "{label}");
    }
}

/// `got` equals `want` by value (warnings of kinds added since left out); `label` names the output
/// in messages.
fn assert_same(got: &Value, want: &Value, label: &str) {
    same(&without_new_warning_kinds(got), want, label, "");
}

/// [`assert_same`] below `path`, the dotted place in the report ([`ADDED_KEYS`] are named so).
fn same(got: &Value, want: &Value, label: &str, path: &str) {
    let below = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            for (k, wv) in w {
                let gv = g.get(k).unwrap_or_else(|| panic!("{label}: {}: missing", below(k)));
                same(gv, wv, label, &below(k));
            }
            for k in g.keys().filter(|k| !w.contains_key(*k)) {
                let p = below(k);
                // Inside `--method all`'s array the place is relative to each report.
                let relative = p.split_once("].").map_or(p.as_str(), |(_, rest)| rest);
                let leaf = p.rsplit('.').next().unwrap_or_default();
                assert!(
                    ADDED_KEYS.contains(&relative) || ADDED_LEAVES.contains(&leaf),
                    "{label}: {p}: not in the recorded output"
                );
            }
        }
        (Value::Array(g), Value::Array(w)) if moved(label) && path.ends_with("covariance") => {
            same_covariance(g, w, label, path)
        }
        (Value::Array(g), Value::Array(w)) => {
            assert_eq!(g.len(), w.len(), "{label}: {path}: length");
            for (i, (gv, wv)) in g.iter().zip(w).enumerate() {
                same(gv, wv, label, &format!("{path}[{i}]"));
            }
        }
        (Value::Number(g), Value::Number(w)) => match (g.as_i64(), w.as_i64()) {
            (Some(a), Some(b)) => assert_eq!(a, b, "{label}: {path}"),
            _ => {
                let (a, b) = (g.as_f64().unwrap(), w.as_f64().unwrap());
                assert!(close(a, b, label, path), "{label}: {path}: {a} vs {b}");
            }
        },
        (Value::String(g), Value::String(w)) => assert_eq!(g, &rephrased(w), "{label}: {path}"),
        _ => assert_eq!(got, want, "{label}: {path}"),
    }
}

/// The recorded JSON for `name`; `--method all` as the array of the nine single-method reports.
fn want_json(input: &str, method: &str) -> Value {
    if method == "all" {
        Value::Array(
            METHODS
                .iter()
                .map(|m| fixture_json(&format!("{input}.{m}.json")))
                .collect(),
        )
    } else {
        fixture_json(&format!("{input}.{method}.json"))
    }
}

fn check_solve(input_name: &str) {
    let (file, setup) = input(input_name);
    for method in METHODS.iter().copied().chain(["all"]) {
        for format in ["text", "json", "yaml", "ros2", "urdf"] {
            let name = format!("{input_name}.{method}.{format}");
            let Some(stdout) = run_as_recorded(
                &name,
                &[
                    "solve".as_ref(),
                    file.as_os_str(),
                    "--setup".as_ref(),
                    setup.as_ref(),
                    "--method".as_ref(),
                    method.as_ref(),
                    "--format".as_ref(),
                    format.as_ref(),
                ],
            ) else {
                continue;
            };
            match format {
                "json" => assert_same(
                    &serde_json::from_str(&stdout).unwrap(),
                    &want_json(input_name, method),
                    &name,
                ),
                "yaml" => assert_same(
                    &yaml_serde::from_str(&stdout).unwrap(),
                    &want_json(input_name, method),
                    &name,
                ),
                _ => assert_text(&stdout, &fixture(&name), &name),
            }
        }
    }
    for format in ["text", "json", "yaml"] {
        let name = format!("{input_name}.check.{format}");
        let Some(stdout) = run_as_recorded(
            &name,
            &[
                "check".as_ref(),
                file.as_os_str(),
                "--setup".as_ref(),
                setup.as_ref(),
                "--format".as_ref(),
                format.as_ref(),
            ],
        ) else {
            continue;
        };
        if changed(&name) {
            if format != "text" {
                let got: Value = match format {
                    "json" => serde_json::from_str(&stdout).unwrap(),
                    _ => yaml_serde::from_str(&stdout).unwrap(),
                };
                check_changed(&name, &got);
            } else {
                assert!(
                    stdout.starts_with("fail [setup-mismatch]: ") && !stdout.contains("\nNext: "),
                    "{stdout}"
                );
            }
            continue;
        }
        match format {
            "json" => assert_same(&serde_json::from_str(&stdout).unwrap(), &fixture_json(&name), &name),
            "yaml" => assert_same(
                &yaml_serde::from_str(&stdout).unwrap(),
                &fixture_json(&format!("{input_name}.check.json")),
                &name,
            ),
            _ => assert_eq!(stdout, rephrased(&fixture(&name)), "{name}"),
        }
    }
    let dir = tempfile::TempDir::new().unwrap();
    let page = dir.path().join("report.html");
    let label = format!("{input_name}.report");
    let report = |extra: &[&str]| {
        Command::cargo_bin("handeye")
            .unwrap()
            .current_dir(root())
            .arg("report")
            .arg(&file)
            .args(["--setup", setup, "--html"])
            .arg(&page)
            .args(extra)
            .assert()
    };
    if let Some((_, _, words)) = REFUSED.iter().find(|(prefix, _, _)| label.starts_with(prefix)) {
        let out = report(&[]).code(3).get_output().clone();
        let err = String::from_utf8(out.stderr).unwrap();
        for word in *words {
            assert!(err.contains(word), "{label}: {err}");
        }
        assert!(std::fs::read_to_string(&page).unwrap().contains("id=\"undetermined\""));
        report(&["--force", "--allow-undetermined"]).success();
    } else {
        report(&[]).success();
    }
    let mut got = without_added_sections(&std::fs::read_to_string(&page).unwrap());
    let mut want = without_charts(&fixture(&format!("{input_name}.report.html")));
    if changed(&label) {
        assert!(got.contains("<li class=\"fail\"><b>setup-mismatch</b>: "), "{label}");
        let findings = |page: &str| cut(page, "<ul id=\"findings\">", "</ul>");
        (got, want) = (findings(&got), findings(&want));
    }
    assert_text(&got, &want, &label);
}

#[test]
fn moveit_outputs_are_as_recorded() {
    check_solve("moveit");
}

#[test]
fn camodocal_outputs_are_as_recorded() {
    check_solve("camodocal");
}

#[test]
fn wrong_setup_outputs_are_as_recorded() {
    check_solve("moveit-as-eye-in-hand");
}

#[test]
fn simulated_run_outputs_are_as_recorded() {
    check_solve("sim");
}

#[test]
fn simulate_writes_the_recorded_run() {
    let dir = tempfile::TempDir::new().unwrap();
    let (csv, truth) = (dir.path().join("sim.csv"), dir.path().join("sim.truth.json"));
    Command::cargo_bin("handeye")
        .unwrap()
        .args([
            "simulate",
            "--stations",
            "20",
            "--seed",
            "5",
            "--rot-noise-deg",
            "0.1",
            "--trans-noise-mm",
            "1",
            "--outliers",
            "0.1",
            "--out",
        ])
        .arg(&csv)
        .arg("--truth")
        .arg(&truth)
        .assert()
        .success();
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), fixture("sim.csv"));
    let got: Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
    assert_same(&got, &fixture_json("sim.truth.json"), "truth");
}

/// The fixtures themselves are whole: a missing or empty one would make a check above vacuous.
#[test]
fn every_recorded_output_is_there() {
    let count = |suffix: &str| {
        std::fs::read_dir(outputs())
            .unwrap()
            .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(suffix))
            .count()
    };
    // 4 inputs × (10 methods × 5 formats + 3 check formats) status files; reports; 9 JSON + 1 check each.
    assert_eq!(count(".status"), 4 * (10 * 5 + 3));
    assert_eq!(count(".report.html"), 4);
    assert_eq!(count(".json"), 4 * 10 + 1);
    for input in ["moveit", "camodocal", "moveit-as-eye-in-hand", "sim"] {
        for m in METHODS {
            assert!(fixture(&format!("{input}.{m}.json")).len() > 1000, "{input}.{m}.json");
        }
    }
}
