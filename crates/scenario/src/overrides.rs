//! `--set PATH=VALUE` overrides applied to a scenario's JSON tree before it is validated.

use crate::join;
use crate::path;
use serde_json::{Map, Value};
use washboard_error::ScenarioError;

/// Applies one `PATH=VALUE` override to a JSON tree. `PATH` is a [`path::FieldPath`]: keys
/// joined by `.`, a list element by its index (`traffic.classes[1].share`,
/// `road.profile.wavelengths[0]`). `VALUE` is parsed as JSON (numbers, strings in quotes,
/// objects …); a bare word that is not JSON is taken as a string. Missing intermediate objects
/// are created (never list elements: an index must name an element the list has); the result is
/// validated like the file itself.
///
/// Errors (a [`ScenarioError`] naming the path): a malformed path (at `--set`), a field inside
/// something that is not an object, an index on something that is not a list, an index out of
/// range (`traffic.classes[9]: index 9 out of range (2 classes)`), a value that is not valid JSON.
pub fn apply_override(tree: &mut Value, assignment: &str) -> Result<(), ScenarioError> {
    let Some((path, raw)) = assignment.split_once('=') else {
        return Err(ScenarioError::new(
            "--set",
            format!("expected PATH=VALUE, got `{assignment}`"),
        ));
    };
    let path = path.trim();
    let parsed = path::FieldPath::parse(path)
        .map_err(|why| ScenarioError::new("--set", format!("bad field path `{path}`: {why}")))?;
    let raw = raw.trim();
    // JSON has no NaN or infinity: name them rather than report a string where a number belongs.
    if let Ok(number) = raw.parse::<f64>()
        && !number.is_finite()
    {
        return Err(ScenarioError::new(
            path,
            format!("must be a finite number, got {raw}"),
        ));
    }
    // JSON where it looks like JSON (strictly: duplicate keys are errors), else a bare word.
    let value: Value = match crate::json::parse(raw) {
        Ok(v) => v,
        Err(e) if raw.starts_with(['{', '[', '"']) => {
            return Err(ScenarioError::new(
                join(path, &e.path),
                format!("--set {path}: not valid JSON: {}", e.message),
            ));
        }
        Err(_) => Value::String(raw.to_string()),
    };
    let segments = &parsed.segments;
    let mut node = tree;
    for (i, segment) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        match *segment {
            path::Segment::Key(key) => {
                let Value::Object(map) = node else {
                    return Err(ScenarioError::new(
                        path::render(&segments[..i]),
                        format!("--set {path}: not an object, cannot set a field inside it"),
                    ));
                };
                if last {
                    map.insert(key.to_string(), value);
                    return Ok(());
                }
                node = match segments[i + 1] {
                    path::Segment::Index(j) => map.get_mut(key).ok_or_else(|| {
                        let list = path::render(&segments[..=i]);
                        ScenarioError::new(
                            format!("{list}[{j}]"),
                            format!("index {j} out of range ({list} is not given)"),
                        )
                    })?,
                    path::Segment::Key(_) => map
                        .entry(key.to_string())
                        .or_insert_with(|| Value::Object(Map::new())),
                };
            }
            path::Segment::Index(j) => {
                let items = match node {
                    Value::Array(items) => items,
                    other => {
                        return Err(ScenarioError::new(
                            path::render(&segments[..i]),
                            format!(
                                "--set {path}: not a list ({}), cannot take an element of it",
                                kind_of(other)
                            ),
                        ));
                    }
                };
                let n = items.len();
                let Some(item) = items.get_mut(j) else {
                    let noun = match segments[i - 1] {
                        path::Segment::Key(key) => plural(key, n),
                        path::Segment::Index(_) => plural("elements", n),
                    };
                    return Err(ScenarioError::new(
                        path::render(&segments[..=i]),
                        format!("index {j} out of range ({n} {noun})"),
                    ));
                };
                if last {
                    *item = value;
                    return Ok(());
                }
                node = item;
            }
        }
    }
    Ok(())
}

/// What a JSON value is, for messages: `a number`, `an object`, ….
fn kind_of(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// A list field's name as the noun for `n` of its elements: `2 classes`, `1 class`,
/// `1 wavelength`.
fn plural(list: &str, n: usize) -> &str {
    if n != 1 {
        list
    } else if let Some(stem) = list.strip_suffix("sses") {
        &list[..stem.len() + 2]
    } else {
        list.strip_suffix('s').unwrap_or(list)
    }
}
