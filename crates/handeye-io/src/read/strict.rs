//! JSON and YAML read into `serde_json::Value` with duplicate keys refused. Both parsers let a later
//! key silently replace an earlier one, so `{"robot_tx": 0, "robot_tx": 5}` read as 5; a station
//! written twice over is a mistake to name, not to guess at.

use serde::de::{DeserializeSeed, Error, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::cell::RefCell;
use std::fmt;

/// A deserializer seed that builds a `Value` and, at the first key seen twice in one object, notes
/// the key in `duplicate` and fails.
#[derive(Clone, Copy)]
pub(super) struct Strict<'a> {
    pub(super) duplicate: &'a RefCell<Option<String>>,
}

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;

    fn deserialize<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON or YAML value")
    }

    fn visit_bool<E: Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E: Error>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E: Error>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: Error>(self, v: f64) -> Result<Value, E> {
        // As serde_json's own Value: a non-finite number (YAML's .inf) has no JSON form.
        Ok(Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E: Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }

    fn visit_string<E: Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E: Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E: Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_some<D: serde::Deserializer<'de>>(self, deserializer: D) -> Result<Value, D::Error> {
        self.deserialize(deserializer)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element_seed(self)? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut object = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if object.contains_key(&key) {
                let message = format!("duplicate key '{key}'");
                *self.duplicate.borrow_mut() = Some(key);
                return Err(A::Error::custom(message));
            }
            let value = map.next_value_seed(self)?;
            object.insert(key, value);
        }
        Ok(Value::Object(object))
    }
}

/// JSON text as a `Value`; on a duplicate key, the key as well as the error.
pub(super) fn json(text: &str) -> Result<Value, (serde_json::Error, Option<String>)> {
    let duplicate = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_str(text);
    let value = Strict { duplicate: &duplicate }
        .deserialize(&mut de)
        .and_then(|v| de.end().map(|_| v));
    value.map_err(|e| (e, duplicate.take()))
}

/// YAML text as a `Value`; on a duplicate key, the key as well as the error (whose location is
/// the document's, not the key's: `parse_yaml` finds the key's line).
pub(super) fn yaml(text: &str) -> Result<Value, (yaml_serde::Error, Option<String>)> {
    let duplicate = RefCell::new(None);
    let value = Strict { duplicate: &duplicate }.deserialize(yaml_serde::Deserializer::from_str(text));
    value.map_err(|e| (e, duplicate.take()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_as_serde_json_reads_them_and_duplicates_refused() {
        let text = r#"{"a": [1, -2, 3.5, "x", null, true], "b": {"c": 1}}"#;
        assert_eq!(json(text).unwrap(), serde_json::from_str::<Value>(text).unwrap());
        let (e, key) = json("{\n\"a\": 1,\n\"b\": {\"c\": 1, \"c\": 2}}").unwrap_err();
        assert_eq!(key.as_deref(), Some("c"));
        assert_eq!(e.line(), 3);
        let (_, key) = json("{\"a\": 1} x").unwrap_err();
        assert_eq!(key, None);
        let yaml_text = "- a: 1\n  b: [1, 2]\n- a: .inf\n";
        assert_eq!(
            yaml(yaml_text).unwrap(),
            serde_json::json!([{"a": 1, "b": [1, 2]}, {"a": null}])
        );
        let (_, key) = yaml("- a: 1\n  b: 2\n  a: 3\n").unwrap_err();
        assert_eq!(key.as_deref(), Some("a"));
    }
}
