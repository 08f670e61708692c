//! The layering of every crate of the workspace: each module depends only on modules below it (the
//! crates themselves only on those before them, which Cargo enforces). Read off the sources' `crate::`
//! and `super::` paths (outside comments and test modules), so that a new upward import fails here
//! rather than in a reader's head. The library's order is the one its lib.rs lists.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // a test: a failed unwrap stops it, as it should

use std::path::{Path, PathBuf};

/// `handeye`, bottom to top; a module may use only modules of a lower rank (siblings of one rank are
/// independent).
const CORE: &[(&str, u32)] = &[
    ("rotation", 0),
    ("lm", 0),
    ("consensus", 1),
    ("transform", 1),
    ("station", 2),
    ("testing", 2),
    ("kinematics", 2),
    ("kinematics::dh", 3),
    ("kinematics::models", 4),
    ("kinematics::ik", 3),
    ("motion", 3),
    ("timeline", 3),
    ("one_equation", 4),
    ("linear", 5),
    ("uniqueness", 6),
    ("refine", 7),
    ("simulate", 8),
    ("scale", 10),
    ("variance_components", 8),
    ("freedom", 8),
    ("plan", 8),
    ("solver", 9),
    ("methods::andreff", 10),
    ("methods::daniilidis", 10),
    ("methods::horaud_dornaika", 10),
    ("methods::li", 10),
    ("methods::maximum_likelihood", 10),
    ("methods::park_martin", 10),
    ("methods::shah", 10),
    ("methods::shiu_ahmad", 10),
    ("methods::tsai_lenz", 10),
    ("methods", 11),
    ("error", 12),
    ("calibration::options", 13),
    ("calibration::residuals", 13),
    ("calibration::plausibility", 13),
    ("calibration::warnings", 14),
    ("calibration::answer", 15),
    ("calibration::prepare", 16),
    ("calibration", 17),
    ("diagnosis::findings", 18),
    ("diagnosis::readings", 19),
    ("diagnosis::coverage", 20),
    ("diagnosis::units", 20),
    ("diagnosis::conventions", 20),
    ("diagnosis::outliers", 20),
    ("diagnosis::pairing", 20),
    ("diagnosis", 21),
    ("prediction", 18),
    ("cross_validation", 18),
];

/// `handeye-io`: errors and layouts, then readers and the report model, then the writers.
const IO: &[(&str, u32)] = &[
    ("error", 0),
    ("layout", 1),
    ("read::nesting", 1),
    ("read::station_file", 2),
    ("read::strict", 2),
    ("read::table", 3),
    ("read::document", 3),
    ("read::calibration", 3),
    ("kinematics::model", 2),
    ("kinematics::urdf", 3),
    ("kinematics::dh_file", 3),
    ("kinematics", 4),
    ("read::joints", 5),
    ("read::source", 6),
    ("read", 7),
    ("write", 2),
    ("output", 0),
    ("bag::wire", 0),
    ("bag::messages", 1),
    ("bag::source", 2),
    ("bag::mcap", 3),
    ("bag::ros1", 3),
    ("bag::sqlite", 3),
    ("bag::stream", 8),
    ("bag::listing", 8),
    ("bag", 9),
    ("report::units", 1),
    ("report::phrases", 2),
    ("report::fixes", 2),
    ("report::freedom", 2),
    ("report::model", 3),
    ("report::ros", 4),
    ("report::plan", 4),
    ("report::recording", 6),
    ("report::accuracy", 2),
    ("report::scene", 4),
    ("report::touch", 4),
    ("report::text", 5),
    ("report::html", 6),
    ("report", 7),
];

/// `handeye-vision`: the camera, the board, the picture and the solvers' loop, then poses, the
/// corner refiner and files, then detection, intrinsics, the pixel-level fit, and the pipeline over
/// all of them.
const VISION: &[(&str, u32)] = &[
    ("camera", 0),
    ("target", 0),
    ("homography", 0),
    ("picture", 0),
    ("pnp", 1),
    ("subpix", 1),
    ("detect", 2),
    ("camera_file", 1),
    ("overlay", 2),
    ("intrinsics", 2),
    ("render", 2),
    ("glyphs", 0),
    ("board", 3),
    ("simulation", 3),
    ("plan", 3),
    ("bag", 3),
    ("recording", 4),
    ("handeye_fit", 3),
    ("pipeline", 4),
    ("page", 5),
];

/// `handeye-request`: the unit words and the quantities, then the refusals and error classes, then
/// the requests.
const REQUEST: &[(&str, u32)] = &[
    ("units", 0),
    ("quantity", 0),
    ("error", 1),
    ("request", 2),
    ("plan", 3),
    ("bag", 3),
];

/// `handeye-cli`: the options, the spinner and stderr, and the output files, then the commands over
/// them.
const CLI: &[(&str, u32)] = &[
    ("args", 0),
    ("progress", 0),
    ("files", 0),
    ("commands", 1),
    ("pictures", 2),
    ("accuracy", 2),
    ("planning", 2),
    ("recordings", 2),
];

/// `handeye-py`: the exceptions and the array conversions, then the drop-ins, the options and the
/// results, the pictures, and the toolkit over them all.
const PY: &[(&str, u32)] = &[
    ("errors", 0),
    ("arrays", 1),
    ("kinematics", 2),
    ("opencv", 2),
    ("options", 3),
    ("results", 2),
    ("pictures", 4),
    ("planning", 3),
    ("recordings", 4),
    ("toolkit", 5),
];

const CRATES: [(&str, &[(&str, u32)]); 6] = [
    ("handeye", CORE),
    ("handeye-io", IO),
    ("handeye-vision", VISION),
    ("handeye-request", REQUEST),
    ("handeye-cli", CLI),
    ("handeye-py", PY),
];

fn src(krate: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(krate)
        .join("src")
}

fn rank(layers: &[(&str, u32)], module: &str) -> Option<u32> {
    layers.iter().find(|(m, _)| *m == module).map(|(_, r)| *r)
}

/// The module a source file below `src` defines, as a path below the crate root.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).filter(|p| *p != "mod").collect();
    parts.join("::")
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs")
            && !["lib.rs", "main.rs"].contains(&path.file_name().unwrap().to_str().unwrap())
        {
            out.push(path);
        }
    }
}

/// The paths a use tree names, `a::{b, c::{d, e as f}}` giving `a::b`, `a::c::d` and `a::c::e`,
/// each with the name it is known by (`f` for the last).
fn expand(tree: &str) -> Vec<(String, String)> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let (path, alias) = match tree.split_once(" as ") {
            Some((p, a)) => (p.trim(), a.trim()),
            None => (tree, tree.rsplit("::").next().unwrap_or(tree)),
        };
        return vec![(path.to_string(), alias.to_string())];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut depth, mut from, mut parts) = (0, 0, vec![]);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[from..i]);
                from = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[from..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(expand)
        .map(|(path, alias)| (format!("{prefix}{path}"), alias))
        .collect()
}

/// What the crate root re-exports from its own modules: the name used after `crate::`, and the module
/// it is defined in. Without this, `crate::NAME` would hide an upward import behind the root.
fn reexports(layers: &[(&str, u32)], root: &str) -> Vec<(String, String)> {
    let mut found = vec![];
    for statement in root.split(';') {
        let statement = statement.trim();
        let Some(i) = statement.find("pub use ").or_else(|| statement.find("pub(crate) use ")) else {
            continue;
        };
        let tree = statement[i..].split_once("use ").map_or("", |(_, t)| t);
        for (path, alias) in expand(tree) {
            let path = path.trim_start_matches("crate::").trim_start_matches("self::");
            if let Some(module) = known_prefix(layers, path) {
                found.push((alias, module));
            }
        }
    }
    found
}

/// The longest prefix of `path` that is a module of `layers`.
fn known_prefix(layers: &[(&str, u32)], path: &str) -> Option<String> {
    let segments: Vec<&str> = path.split("::").map(str::trim).filter(|s| !s.is_empty()).collect();
    (1..=segments.len())
        .rev()
        .map(|n| segments[..n].join("::"))
        .find(|m| rank(layers, m).is_some())
}

/// Module paths a piece of code refers to: `crate::a::b…` (the longest known prefix, or the module a
/// re-exported `crate::NAME` comes from) and, in a submodule, `super::x`.
fn references(layers: &[(&str, u32)], reexported: &[(String, String)], code: &str, module: &str) -> Vec<String> {
    let parent = module.rsplit_once("::").map(|(p, _)| p);
    let mut found = vec![];
    for (prefix, base) in [("crate::", None), ("super::", parent)] {
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            rest = &rest[i + prefix.len()..];
            let path: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || "_:{}, ".contains(*c))
                .collect();
            let path = match path.find('{') {
                // Up to the group's close, so that what follows it is not read as part of it.
                Some(_) => {
                    let mut depth = 0;
                    let end = path
                        .char_indices()
                        .find(|&(_, c)| {
                            depth += (c == '{') as i32 - (c == '}') as i32;
                            c == '}' && depth == 0
                        })
                        .map_or(path.len(), |(i, _)| i + 1);
                    path[..end].to_string()
                }
                None => path.split([' ', ',', '}']).next().unwrap_or("").to_string(),
            };
            for (head, _) in expand(&path) {
                let full = match base {
                    Some(b) => format!("{b}::{}", head.trim()),
                    None => head.trim().to_string(),
                };
                if let Some(known) = known_prefix(layers, &full) {
                    found.push(known);
                } else if base.is_none() {
                    let first = full.split("::").next().unwrap_or("");
                    if let Some((_, module)) = reexported.iter().find(|(name, _)| name == first) {
                        found.push(module.clone());
                    }
                }
            }
        }
    }
    found
}

/// Every upward import of the crate whose sources are below `src`, as lines to print.
fn violations(krate: &str, src: &Path, layers: &[(&str, u32)]) -> Vec<String> {
    let root = ["lib.rs", "main.rs"]
        .iter()
        .find_map(|f| std::fs::read_to_string(src.join(f)).ok())
        .unwrap_or_default();
    let reexported = reexports(layers, &root);
    let mut files = vec![];
    sources(src, &mut files);
    assert!(files.len() >= layers.len(), "{krate}: {} files", files.len());
    let mut found = vec![];
    for file in &files {
        let module = module_of(src, file);
        let own = rank(layers, &module).unwrap_or_else(|| panic!("{krate}: {module} is not in its layers: place it"));
        let text = std::fs::read_to_string(file).unwrap();
        // Tests may reach anywhere; they sit at the end of each file.
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap();
        let code: String = code
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for used in references(layers, &reexported, &code, &module) {
            let theirs = rank(layers, &used).unwrap();
            if used != module && !used.starts_with(&format!("{module}::")) && theirs >= own {
                found.push(format!("{krate}: {module} (layer {own}) uses {used} (layer {theirs})"));
            }
        }
    }
    found
}

#[test]
fn no_module_depends_on_one_above_it() {
    let found: Vec<String> = CRATES
        .iter()
        .flat_map(|(krate, layers)| violations(krate, &src(krate), layers))
        .collect();
    assert!(found.is_empty(), "upward dependencies:\n{}", found.join("\n"));
}

/// The checker itself can fail: an upward path and a grouped import are both seen.
#[test]
fn the_check_sees_upward_paths() {
    let refs = |code, module| references(CORE, &[], code, module);
    assert_eq!(
        refs("use crate::calibration::Calibration;", "rotation"),
        ["calibration"]
    );
    assert_eq!(
        refs("use crate::{motion, methods::Method};", "linear"),
        ["motion", "methods"]
    );
    assert_eq!(
        refs("use super::readings::judged;", "diagnosis::units"),
        ["diagnosis::readings"]
    );
    assert_eq!(
        refs("crate::methods::park_martin::ParkMartin", "x"),
        ["methods::park_martin"]
    );
    assert_eq!(
        references(IO, &[], "use super::model::Report;", "report::text"),
        ["report::model"]
    );
}

/// A name the root re-exports is traced to the module that defines it, however it is imported.
#[test]
fn the_check_sees_through_the_crate_root() {
    let root = "mod calibration;\npub use calibration::{Calibration, LIMIT as MAX};\npub use rotation::exp;";
    let reexported = reexports(CORE, root);
    assert_eq!(
        reexported,
        [
            ("Calibration".to_string(), "calibration".to_string()),
            ("MAX".to_string(), "calibration".to_string()),
            ("exp".to_string(), "rotation".to_string()),
        ]
    );
    let refs = |code| references(CORE, &reexported, code, "refine");
    assert_eq!(refs("let m = crate::MAX * 2.0;"), ["calibration"]);
    assert_eq!(refs("use crate::{exp, Calibration};"), ["rotation", "calibration"]);
    assert_eq!(
        refs("use crate::{rotation::{exp, log}, MAX};"),
        ["rotation", "rotation", "calibration"]
    );
}

/// The whole check, planted on a crate of two files with an upward import through the root, fails;
/// the same crate without it passes.
#[test]
fn a_planted_violation_fails_the_check() {
    let dir = std::env::temp_dir().join(format!("handeye-layers-{}", std::process::id()));
    let src = dir.join("src");
    std::fs::create_dir_all(&src).unwrap();
    let layers: &[(&str, u32)] = &[("low", 0), ("high", 1)];
    std::fs::write(src.join("lib.rs"), "mod high;\nmod low;\npub use high::LIMIT;\n").unwrap();
    std::fs::write(src.join("high.rs"), "pub const LIMIT: f64 = 1.0;\n").unwrap();
    std::fs::write(src.join("low.rs"), "pub fn f() -> f64 { crate::LIMIT }\n").unwrap();
    let planted = violations("planted", &src, layers);
    std::fs::write(src.join("low.rs"), "pub fn f() -> f64 { 1.0 }\n").unwrap();
    let clean = violations("planted", &src, layers);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(planted, ["planted: low (layer 0) uses high (layer 1)"]);
    assert!(clean.is_empty(), "{clean:?}");
}
