//! The module layering lib.rs describes: every module depends only on modules below it. Read off the
//! sources' `crate::` and `super::` paths (outside comments and test modules), so that a new upward
//! import fails here rather than in a reader's head.

use std::path::{Path, PathBuf};

/// Bottom to top; a module may use only modules of a lower rank (siblings of one rank are independent).
const LAYERS: &[(&str, u32)] = &[
    ("rotation", 0),
    ("transform", 1),
    ("station", 2),
    ("testing", 2),
    ("motion", 3),
    ("one_equation", 4),
    ("linear", 5),
    ("uniqueness", 6),
    ("refine", 7),
    ("simulate", 7),
    ("solver", 8),
    ("methods::andreff", 9),
    ("methods::daniilidis", 9),
    ("methods::horaud_dornaika", 9),
    ("methods::li", 9),
    ("methods::maximum_likelihood", 9),
    ("methods::park_martin", 9),
    ("methods::shah", 9),
    ("methods::shiu_ahmad", 9),
    ("methods::tsai_lenz", 9),
    ("methods", 10),
    ("error", 11),
    ("calibration", 12),
    ("diagnosis::findings", 13),
    ("diagnosis::readings", 14),
    ("diagnosis::coverage", 15),
    ("diagnosis::units", 15),
    ("diagnosis::conventions", 15),
    ("diagnosis::outliers", 15),
    ("diagnosis", 16),
];

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rank(module: &str) -> Option<u32> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, r)| *r)
}

/// The module a source file defines, as a path below the crate root.
fn module_of(file: &Path) -> String {
    let rel = file.strip_prefix(src()).unwrap().with_extension("");
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).filter(|p| *p != "mod").collect();
    parts.join("::")
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") && path.file_name().unwrap() != "lib.rs" {
            out.push(path);
        }
    }
}

/// Module paths a piece of code refers to: `crate::a::b…` (the longest known prefix) and, in a
/// submodule, `super::x`.
fn references(code: &str, module: &str) -> Vec<String> {
    let parent = module.rsplit_once("::").map(|(p, _)| p);
    let mut found = vec![];
    for (prefix, base) in [("crate::", None), ("super::", parent)] {
        let mut rest = code;
        while let Some(i) = rest.find(prefix) {
            rest = &rest[i + prefix.len()..];
            let path: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':' || *c == '{' || *c == ',' || *c == ' ')
                .collect();
            // `crate::{a, b}` names several modules at once.
            let heads: Vec<String> = match path.split_once('{') {
                Some((before, group)) => group.split(',').map(|g| format!("{before}{}", g.trim())).collect(),
                None => vec![path],
            };
            for head in heads {
                let full = match base {
                    Some(b) => format!("{b}::{}", head.trim()),
                    None => head.trim().to_string(),
                };
                let segments: Vec<&str> = full.split("::").filter(|s| !s.is_empty()).collect();
                if let Some(known) = (1..=segments.len())
                    .rev()
                    .map(|n| segments[..n].join("::"))
                    .find(|m| rank(m).is_some())
                {
                    found.push(known);
                }
            }
        }
    }
    found
}

#[test]
fn no_module_depends_on_one_above_it() {
    let mut files = vec![];
    sources(&src(), &mut files);
    assert!(files.len() >= LAYERS.len(), "{} files", files.len());
    let mut violations = vec![];
    for file in &files {
        let module = module_of(file);
        let own = rank(&module).unwrap_or_else(|| panic!("{module} is not in LAYERS: place it"));
        let text = std::fs::read_to_string(file).unwrap();
        // Tests may reach anywhere; they sit at the end of each file.
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap();
        let code: String = code
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for used in references(&code, &module) {
            if used != module && !used.starts_with(&format!("{module}::")) && rank(&used).unwrap() >= own {
                violations.push(format!(
                    "{module} (layer {own}) uses {used} (layer {})",
                    rank(&used).unwrap()
                ));
            }
        }
    }
    assert!(violations.is_empty(), "upward dependencies:\n{}", violations.join("\n"));
}

/// The checker itself can fail: an upward path and a grouped import are both seen.
#[test]
fn the_check_sees_upward_paths() {
    assert_eq!(
        references("use crate::calibration::Calibration;", "rotation"),
        ["calibration"]
    );
    assert_eq!(
        references("use crate::{motion, methods::Method};", "linear"),
        ["motion", "methods"]
    );
    assert_eq!(
        references("use super::readings::judged;", "diagnosis::units"),
        ["diagnosis::readings"]
    );
    assert_eq!(
        references("crate::methods::park_martin::ParkMartin", "x"),
        ["methods::park_martin"]
    );
}
