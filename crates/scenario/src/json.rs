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
/// the path of the field where it fails: the field being read, or for a syntax error the
/// nearest field before the error's position (never `?`).
pub fn parse(text: &str) -> Result<Value, ParseError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let StrictValue(value) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." {
            String::new()
        } else if path.contains('?') {
            nearest_path(text, e.inner().line(), e.inner().column())
        } else {
            path
        };
        ParseError {
            path,
            message: e.inner().to_string(),
        }
    })?;
    de.end().map_err(|e| ParseError {
        path: String::new(),
        message: e.to_string(),
    })?;
    Ok(value)
}

/// One open object or array while scanning JSON text: the object's last key (and whether a
/// key comes next), or the array's current index.
enum Frame {
    Object { key: Option<String>, want_key: bool },
    Array { index: usize },
}

/// The path of the field nearest before `line`:`column` (1-based, as serde_json reports them)
/// of `text`: the keys and indices of the objects and arrays open there, ending in the last key
/// read (`vehicle.mass` for `{"vehicle": {"mass": 1 "x": 2}}`). Empty at the top.
fn nearest_path(text: &str, line: usize, column: usize) -> String {
    let start = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum::<usize>();
    let end = (start + column).min(text.len());
    let mut stack: Vec<Frame> = Vec::new();
    let mut chars = text.as_bytes()[..end].iter();
    while let Some(&b) = chars.next() {
        match b {
            b'"' => {
                let mut word = Vec::new();
                while let Some(&c) = chars.next() {
                    match c {
                        // An escaped character stands for itself (`\\"` is `"`).
                        b'\\' => word.extend(chars.next()),
                        b'"' => break,
                        c => word.push(c),
                    }
                }
                if let Some(Frame::Object {
                    key,
                    want_key: true,
                }) = stack.last_mut()
                {
                    *key = Some(String::from_utf8_lossy(&word).into_owned());
                }
            }
            b'{' => stack.push(Frame::Object {
                key: None,
                want_key: true,
            }),
            b'[' => stack.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                stack.pop();
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object { want_key, .. }) => *want_key = true,
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            b':' => {
                if let Some(Frame::Object { want_key, .. }) = stack.last_mut() {
                    *want_key = false;
                }
            }
            _ => {}
        }
    }
    let mut segments = Vec::new();
    for frame in &stack {
        match frame {
            Frame::Object { key: Some(k), .. } => segments.push(crate::path::Segment::Key(k)),
            Frame::Object { key: None, .. } => {}
            Frame::Array { index } => segments.push(crate::path::Segment::Index(*index)),
        }
    }
    crate::path::render(&segments)
}

/// The scenario fields whose value is a list (paths without element indices); everywhere else
/// an array is an error, because serde's structs would read it positionally
/// (`solver = [1, 2]` as rtol, atol).
pub const LIST_FIELDS: &[&str] = &[
    "road.profile.wavelengths",
    "road.profile.x",
    "road.profile.u",
    "traffic.classes",
    "study.track",
];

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
    fn syntax_errors_name_the_nearest_field_never_a_question_mark() {
        for (text, path, line) in [
            ("{\"name\": \"x\",\n \"speed\": 3,, }", "speed", "line 2"),
            (
                r#"{"name": "x", "vehicle": {"mass": 1 "x": 2}}"#,
                "vehicle.mass",
                "line 1",
            ),
            (
                r#"{"traffic": {"classes": [{"share": 1}, {"name": "a" "b"}]}}"#,
                "traffic.classes[1].name",
                "line 1",
            ),
            (
                "{\"a\": {\"b\\\"c\": 1}, \"d\": [1,\n\n  ,]}",
                "d[1]",
                "line 3",
            ),
            ("{\"b\\\"c\": 1,, }", "b\"c", "line 1"),
        ] {
            let e = parse(text).unwrap_err();
            assert_eq!(e.path, path, "{text}: {e:?}");
            assert!(
                !e.path.contains('?') && e.message.contains(line),
                "{text}: {e:?}"
            );
        }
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
