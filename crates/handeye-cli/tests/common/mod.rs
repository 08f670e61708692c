//! Helpers shared by the command's integration tests.
#![allow(dead_code)]

use serde_json::Value;

/// The `kind` of every finding of a `handeye check --format json` answer.
pub fn finding_kinds(v: &Value) -> Vec<String> {
    v["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap().to_string())
        .collect()
}
