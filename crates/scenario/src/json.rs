//! Strict JSON for scenarios: a parser that rejects duplicate keys, and the check that no
//! array stands where the scenario format has an object or a value.
//!
//! serde_json keeps the last of two equal keys (`"speed": 0.8, "speed": 1.5` runs at 1.5), and
//! serde's derived structs accept a JSON array as a struct written positionally
//! (`--set 'solver=[1,2]'` would become rtol = 1, atol = 2). The scenario format has lists in
//! [`LIST_FIELDS`] only, so both are errors elsewhere, each naming the field path (and, for a
//! file, its line); list elements are named by index (`traffic.classes[1].speed`).

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::fmt;

/// A JSON value parsed strictly: duplicate keys in an object are an error.
pub struct StrictValue(pub Value);

impl<'de> serde::Deserialize<'de> for StrictValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(StrictVisitor).map(StrictValue)
    }
}

struct StrictVisitor;

/// Rejects the value of a key seen before. Raised inside `next_value_seed`, so that a
/// path-tracking deserializer reports the duplicated key's full path.
struct Duplicate<'k>(&'k str);

impl<'de> DeserializeSeed<'de> for Duplicate<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, _deserializer: D) -> Result<Value, D::Error> {
        Err(de::Error::custom(format!(
            "duplicate key `{}`: the field is given twice",
            self.0
        )))
    }
}

impl<'de> Visitor<'de> for StrictVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom(format!("number {v} is not finite")))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(StrictVisitor)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(StrictValue(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                map.next_value_seed(Duplicate(&key))?;
            } else {
                let StrictValue(v) = map.next_value()?;
                out.insert(key, v);
            }
        }
        Ok(Value::Object(out))
    }
}

/// Where a strict parse failed: the dotted field path (empty at the top) and serde_json's
/// message, which carries the line and column.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// Dotted path of the field being read.
    pub path: String,
    /// What is wrong, with `line L column C`.
    pub message: String,
}

/// Parses JSON text strictly (duplicate keys rejected, trailing characters rejected), naming
/// the path of the field where it fails.
pub fn parse(text: &str) -> Result<Value, ParseError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let StrictValue(value) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        ParseError {
            path: if path == "." { String::new() } else { path },
            message: e.inner().to_string(),
        }
    })?;
    de.end().map_err(|e| ParseError {
        path: String::new(),
        message: e.to_string(),
    })?;
    Ok(value)
}

/// The scenario fields whose value is a list (paths without element indices); everywhere else
/// an array is an error, because serde's structs would read it positionally
/// (`solver = [1, 2]` as rtol, atol).
pub const LIST_FIELDS: &[&str] = &["road.profile.wavelengths", "traffic.classes"];

/// The first array in `value` (depth first, keys in order) at a path that is not one of
/// [`LIST_FIELDS`], as `(path, the array's text)`; the elements of an allowed list are searched
/// too (their paths carry `[i]`).
pub fn first_array(value: &Value, path: &str) -> Option<(String, String)> {
    match value {
        Value::Array(items) => {
            if LIST_FIELDS.contains(&crate::path::without_indices(path).as_str()) {
                items
                    .iter()
                    .enumerate()
                    .find_map(|(i, v)| first_array(v, &format!("{path}[{i}]")))
            } else {
                Some((path.to_string(), value.to_string()))
            }
        }
        Value::Object(map) => map.iter().find_map(|(k, v)| {
            let child = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            first_array(v, &child)
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn duplicate_keys_are_errors_with_their_path_and_line() {
        let e = parse("{\n  \"speed\": 0.8,\n  \"speed\": 1.5\n}").unwrap_err();
        assert_eq!(e.path, "speed");
        assert!(
            e.message.contains("duplicate key `speed`") && e.message.contains("line 3"),
            "{e:?}"
        );
        let e = parse(r#"{"solver": {"rtol": 1e-9, "atol": 1, "rtol": 2}}"#).unwrap_err();
        assert_eq!(e.path, "solver.rtol");
    }

    #[test]
    fn strict_parse_equals_serde_json_without_duplicates() {
        let text = r#"{"a": [1, -2, 3.5e-300, 1e308], "b": {"c": null, "d": true, "e": "x"}}"#;
        let expected: Value = serde_json::from_str(text).unwrap();
        assert_eq!(parse(text).unwrap(), expected);
        assert!(parse("{} x").is_err());
        let e = parse(r#"{"speed": 1e999}"#).unwrap_err();
        assert_eq!(e.path, "speed");
    }

    #[test]
    fn arrays_are_found_with_their_path() {
        let v = json!({"speed": 1.0, "solver": {"rtol": [1, 2]}});
        assert_eq!(
            first_array(&v, ""),
            Some(("solver.rtol".into(), "[1,2]".into()))
        );
        assert_eq!(first_array(&json!({"a": {"b": 1}}), ""), None);
        // A list field is allowed, an array inside one of its elements is not.
        let v = json!({"road": {"profile": {"wavelengths": [0.5, 20.0]}}});
        assert_eq!(first_array(&v, ""), None);
        let v = json!({"traffic": {"classes": [{"speed": 1.0}, {"speed": [1, 2]}]}});
        assert_eq!(
            first_array(&v, ""),
            Some(("traffic.classes[1].speed".into(), "[1,2]".into()))
        );
    }
}
