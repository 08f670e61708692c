//! Helpers shared by the command's integration tests.
#![allow(dead_code)]

use serde_json::Value;

/// Every method's name, in the order the contract lists them (`--method all`, the report's table).
pub const METHODS: [&str; 9] = [
    "ml",
    "shiu-ahmad",
    "tsai",
    "park",
    "horaud",
    "andreff",
    "daniilidis",
    "shah",
    "li",
];

/// The `kind` of every finding of a `handeye check --format json` answer.
pub fn finding_kinds(v: &Value) -> Vec<String> {
    v["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap().to_string())
        .collect()
}
