//! The sweep file: `{"base": "scenario.json" | {...}, "axes": [...], "combine": "product" |
//! "zip", "columns": [...], "description": "..."}`, parsed with errors that name the sweep field
//! (`axes[1].n: must be ≥ 1, got 0`).

use super::detmath;
use super::table::SummaryPath;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use washboard_error::{Error, ScenarioError};

/// The most cases one sweep may expand to (a product of a few long axes explodes quickly):
/// 10⁵. Each case holds its scenario tree while the sweep is validated (some 6 kB for fig7, so
/// 0.6 GB at the limit); a product above it is refused from the axes' lengths, before any case
/// is built.
pub const MAX_CASES: usize = 100_000;

/// How the axes combine into cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// Every combination of the axes' values (the first axis varies slowest).
    Product,
    /// The i-th values of all axes together (all axes have the same length).
    Zip,
}

impl Combine {
    /// The sweep file's spelling.
    pub fn name(self) -> &'static str {
        match self {
            Combine::Product => "product",
            Combine::Zip => "zip",
        }
    }
}

/// One swept field: its dotted scenario path and the values it takes (JSON, as for `--set`).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxis {
    /// Scenario field path as for `--set` ([`washboard_scenario::path`]), e.g.
    /// `vehicle.suspension.damping` or `traffic.classes[1].share`.
    pub path: String,
    /// The values, in order; ranges are expanded here.
    pub values: Vec<Value>,
    /// How the values were given, for error messages: `values` or a range `from`/`to`/`n`.
    pub ranged: bool,
}

/// A parsed sweep: the base scenario's JSON tree, the axes, how they combine, the summary
/// columns to tabulate.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The sweep file (named in errors; its stem is the default output folder).
    pub file: PathBuf,
    /// The base scenario's JSON tree, before any override.
    pub base: Value,
    /// The file the base came from (its stem is the scenario's default name, its folder resolves
    /// relative profile paths): the base file, or the sweep file for an inline base.
    pub origin: PathBuf,
    /// The swept fields.
    pub axes: Vec<SweepAxis>,
    /// Product or zip.
    pub combine: Combine,
    /// Summary paths tabulated in `sweep.csv`, as written.
    pub columns: Vec<String>,
    /// Which files the cases' scenarios may name (profile paths outside the base scenario's
    /// folder are refused unless allowed); not part of the sweep file.
    pub load: washboard_outputs::runner::LoadOptions,
}

fn bad(file: &Path, path: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Scenario {
        file: file.to_path_buf(),
        source: ScenarioError::new(path, message),
    }
}

/// Reads and parses a sweep file. Nothing is written.
pub fn load(file: &Path) -> Result<Sweep, Error> {
    let text = washboard_outputs::paths::read_input(file)
        .map_err(|e| bad(file, "", format!("cannot read the sweep file: {e}")))?;
    // Strict, as a scenario file is read: a key given twice is an error naming its path.
    let tree: Value = washboard_scenario::json::parse(&text)
        .map_err(|e| bad(file, &e.path, format!("not valid JSON: {}", e.message)))?;
    let folder = file.parent().unwrap_or(Path::new(""));
    from_value(tree, file, folder)
}

/// Parses a sweep from its JSON tree. `file` is named in errors; a relative `base` path is
/// resolved against `folder`.
pub fn from_value(tree: Value, file: &Path, folder: &Path) -> Result<Sweep, Error> {
    let Value::Object(mut map) = tree else {
        return Err(bad(file, "", "a sweep must be a JSON object"));
    };
    let (base, origin) = match map.remove("base") {
        Some(Value::String(p)) => {
            let path = folder.join(&p);
            let text = washboard_outputs::paths::read_input(&path).map_err(|e| {
                bad(
                    file,
                    "base",
                    format!("cannot read the scenario `{}`: {e}", path.display()),
                )
            })?;
            let tree: Value = washboard_scenario::json::parse(&text).map_err(|e| {
                let at = if e.path.is_empty() {
                    String::new()
                } else {
                    format!(" at {}", e.path)
                };
                bad(
                    file,
                    "base",
                    format!("`{}` is not valid JSON{at}: {}", path.display(), e.message),
                )
            })?;
            (tree, path)
        }
        Some(tree @ Value::Object(_)) => (tree, file.to_path_buf()),
        Some(other) => {
            return Err(bad(
                file,
                "base",
                format!("must be a scenario file path or a scenario object, got {other}"),
            ));
        }
        None => return Err(bad(file, "base", "missing field")),
    };
    let combine = match map.remove("combine") {
        None => Combine::Product,
        Some(Value::String(s)) if s == "product" => Combine::Product,
        Some(Value::String(s)) if s == "zip" => Combine::Zip,
        Some(other) => {
            return Err(bad(
                file,
                "combine",
                format!("must be \"product\" or \"zip\", got {other}"),
            ));
        }
    };
    let axes = match map.remove("axes") {
        Some(Value::Array(list)) if !list.is_empty() => list
            .into_iter()
            .enumerate()
            .map(|(i, a)| axis(file, &format!("axes[{i}]"), a))
            .collect::<Result<Vec<_>, _>>()?,
        Some(Value::Array(_)) => return Err(bad(file, "axes", "must not be empty")),
        Some(other) => {
            return Err(bad(
                file,
                "axes",
                format!("must be an array of axes, got {other}"),
            ));
        }
        None => return Err(bad(file, "axes", "missing field")),
    };
    for (i, a) in axes.iter().enumerate() {
        if let Some(j) = axes[..i].iter().position(|b| b.path == a.path) {
            return Err(bad(
                file,
                format!("axes[{i}].path"),
                format!("`{}` is already swept by axes[{j}]", a.path),
            ));
        }
    }
    if combine == Combine::Zip {
        let n0 = axes[0].values.len();
        if let Some(i) = axes.iter().position(|a| a.values.len() != n0) {
            return Err(bad(
                file,
                format!("axes[{i}]"),
                format!(
                    "combine \"zip\" needs axes of equal length: axes[0] has {n0} values, axes[{i}] has {}",
                    axes[i].values.len()
                ),
            ));
        }
    } else {
        let total = axes
            .iter()
            .try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()));
        match total {
            Some(n) if n <= MAX_CASES => {}
            _ => {
                return Err(bad(
                    file,
                    "axes",
                    format!("the product has more than {MAX_CASES} cases"),
                ));
            }
        }
    }
    let columns = match map.remove("columns") {
        None => Vec::new(),
        Some(Value::Array(list)) => list
            .into_iter()
            .enumerate()
            .map(|(i, c)| match c {
                Value::String(s) => SummaryPath::parse(&s)
                    .map(|_| s)
                    .map_err(|m| bad(file, format!("columns[{i}]"), m)),
                other => Err(bad(
                    file,
                    format!("columns[{i}]"),
                    format!("must be a summary path string, got {other}"),
                )),
            })
            .collect::<Result<Vec<_>, _>>()?,
        Some(other) => {
            return Err(bad(
                file,
                "columns",
                format!("must be an array of summary paths, got {other}"),
            ));
        }
    };
    match map.remove("description") {
        None | Some(Value::String(_)) => {}
        Some(other) => {
            return Err(bad(
                file,
                "description",
                format!("must be a string, got {other}"),
            ));
        }
    }
    if let Some(key) = map.keys().next() {
        return Err(bad(
            file,
            key.clone(),
            "unknown field, expected one of `base`, `axes`, `combine`, `columns`, `description`",
        ));
    }
    Ok(Sweep {
        file: file.to_path_buf(),
        base,
        origin,
        axes,
        combine,
        columns,
        load: Default::default(),
    })
}

fn number(file: &Path, path: &str, map: &Map<String, Value>, key: &str) -> Result<f64, Error> {
    match map.get(key) {
        Some(v) => v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
            bad(
                file,
                format!("{path}.{key}"),
                format!("must be a number, got {v}"),
            )
        }),
        None => Err(bad(file, format!("{path}.{key}"), "missing field")),
    }
}

/// One axis: `{"path", "values": [...]}` or `{"path", "from", "to", "n", "scale"}`.
fn axis(file: &Path, at: &str, value: Value) -> Result<SweepAxis, Error> {
    let Value::Object(map) = value else {
        return Err(bad(file, at, format!("must be an object, got {value}")));
    };
    for key in map.keys() {
        if !["path", "values", "from", "to", "n", "scale"].contains(&key.as_str()) {
            return Err(bad(
                file,
                format!("{at}.{key}"),
                "unknown field, expected one of `path`, `values`, `from`, `to`, `n`, `scale`",
            ));
        }
    }
    let path = match map.get("path") {
        Some(Value::String(p)) => match washboard_scenario::path::FieldPath::parse(p) {
            Ok(_) => p.clone(),
            Err(why) => {
                return Err(bad(
                    file,
                    format!("{at}.path"),
                    format!(
                        "`{p}` is not a scenario field path (keys joined by `.`, list elements as `[i]`): {why}"
                    ),
                ));
            }
        },
        Some(other) => {
            return Err(bad(
                file,
                format!("{at}.path"),
                format!("must be a dotted scenario field path, got {other}"),
            ));
        }
        None => return Err(bad(file, format!("{at}.path"), "missing field")),
    };
    let ranged = ["from", "to", "n", "scale"]
        .iter()
        .any(|k| map.contains_key(*k));
    let values = match (map.get("values"), ranged) {
        (Some(_), true) => {
            return Err(bad(
                file,
                at,
                "give either `values` or `from`/`to`/`n`, not both",
            ));
        }
        (Some(Value::Array(list)), false) => {
            if list.is_empty() {
                return Err(bad(file, format!("{at}.values"), "must not be empty"));
            }
            list.clone()
        }
        (Some(other), false) => {
            return Err(bad(
                file,
                format!("{at}.values"),
                format!("must be an array, got {other}"),
            ));
        }
        (None, false) => {
            return Err(bad(file, at, "needs `values` or a range `from`, `to`, `n`"));
        }
        (None, true) => range(file, at, &map)?,
    };
    // One look-up per value (a long axis must not cost its length squared).
    let mut first = std::collections::HashMap::with_capacity(values.len());
    for (j, value) in values.iter().enumerate() {
        let c = super::cases::canonical_json(value);
        if let Some(k) = first.get(&c) {
            return Err(bad(
                file,
                format!("{at}.values[{j}]"),
                format!("repeats values[{k}] ({c}): the case would run twice"),
            ));
        }
        first.insert(c, j);
    }
    Ok(SweepAxis {
        path,
        values,
        ranged,
    })
}

/// The values of a range axis: `n` points from `from` to `to` (both included), equally spaced
/// (`linear`) or equally spaced in the logarithm (`log`, both bounds > 0). The points are
/// computed with basic IEEE operations only ([`detmath`]), so every machine gets the same bits
/// and so the same case ids.
fn range(file: &Path, at: &str, map: &Map<String, Value>) -> Result<Vec<Value>, Error> {
    let from = number(file, at, map, "from")?;
    let to = number(file, at, map, "to")?;
    let n = match map.get("n") {
        Some(v) => match v.as_i64() {
            Some(n) if n >= 1 => n as usize,
            _ => {
                return Err(bad(
                    file,
                    format!("{at}.n"),
                    format!("must be an integer ≥ 1, got {v}"),
                ));
            }
        },
        None => return Err(bad(file, format!("{at}.n"), "missing field")),
    };
    if n > MAX_CASES {
        return Err(bad(
            file,
            format!("{at}.n"),
            format!("must be at most {MAX_CASES}, got {n}"),
        ));
    }
    let log = match map.get("scale") {
        None => false,
        Some(Value::String(s)) if s == "linear" => false,
        Some(Value::String(s)) if s == "log" => true,
        Some(other) => {
            return Err(bad(
                file,
                format!("{at}.scale"),
                format!("must be \"linear\" or \"log\", got {other}"),
            ));
        }
    };
    if log {
        for (key, v) in [("from", from), ("to", to)] {
            if v <= 0.0 {
                return Err(bad(
                    file,
                    format!("{at}.{key}"),
                    format!("a log scale needs bounds > 0, got {v}"),
                ));
            }
        }
    }
    if n > 1 && from == to {
        return Err(bad(
            file,
            format!("{at}.to"),
            format!("equals `from` ({from}): all {n} values would be the same case"),
        ));
    }
    let points: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                return from;
            }
            let t = i as f64 / (n - 1) as f64;
            if log {
                // The end points exactly; between them exp of the interpolated logarithm.
                if i == 0 {
                    from
                } else if i == n - 1 {
                    to
                } else {
                    let (la, lb) = (detmath::ln(from), detmath::ln(to));
                    detmath::exp(la * (1.0 - t) + lb * t)
                }
            } else {
                // Exact at both ends (t = 0 gives from, t = 1 gives to).
                from * (1.0 - t) + to * t
            }
        })
        .collect();
    Ok(points.into_iter().map(Value::from).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn parse(v: Value) -> Result<Sweep, ScenarioError> {
        from_value(v, Path::new("s.json"), Path::new(".")).map_err(|e| match e {
            Error::Scenario { source, .. } => source,
            other => panic!("not a scenario error: {other}"),
        })
    }

    fn base() -> Value {
        json!({ "base": { "speed": 1.0 }, "axes": [{ "path": "speed", "values": [1, 2] }] })
    }

    #[test]
    fn ranges_are_exact_at_both_ends_and_evenly_spaced() {
        let mut v = base();
        v["axes"] = json!([{ "path": "speed", "from": 0.1, "to": 0.7, "n": 7 }]);
        let s = parse(v).unwrap();
        let x: Vec<f64> = s.axes[0]
            .values
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!((x[0], x[6]), (0.1, 0.7));
        for (i, xi) in x.iter().enumerate() {
            // lerp error: a few ulps of the bounds.
            assert!((xi - (0.1 + 0.1 * i as f64)).abs() < 1e-15, "{xi}");
        }
        let mut v = base();
        v["axes"] = json!([{ "path": "speed", "from": 1e-3, "to": 1e3, "n": 7, "scale": "log" }]);
        let x: Vec<f64> = parse(v).unwrap().axes[0]
            .values
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        for (i, xi) in x.iter().enumerate() {
            let exact = 10f64.powi(i as i32 - 3);
            // Decades: relative error of ln/exp, a few ulps.
            assert!((xi / exact - 1.0).abs() < 1e-14, "{xi} vs {exact}");
        }
    }

    #[test]
    fn bad_sweeps_name_the_field() {
        let cases = [
            (json!([{ "path": "speed", "values": [] }]), "axes[0].values"),
            (
                json!([{ "path": "speed", "from": 1, "to": 2, "n": 0 }]),
                "axes[0].n",
            ),
            (
                json!([{ "path": "speed", "from": 0, "to": 2, "n": 3, "scale": "log" }]),
                "axes[0].from",
            ),
            (
                json!([{ "path": "speed", "from": 1, "to": -2, "n": 3, "scale": "log" }]),
                "axes[0].to",
            ),
            (
                json!([{ "path": "speed", "values": [1, 1.0] }]),
                "axes[0].values[1]",
            ),
            (json!([{ "path": "", "values": [1] }]), "axes[0].path"),
            (
                json!([{ "path": "traffic.classes[01].share", "values": [1] }]),
                "axes[0].path",
            ),
            (
                json!([{ "path": "traffic.classes[].share", "values": [1] }]),
                "axes[0].path",
            ),
            (json!([]), "axes"),
            (
                json!([{ "path": "speed", "values": [1] }, { "path": "speed", "values": [2] }]),
                "axes[1].path",
            ),
        ];
        for (axes, path) in cases {
            let mut v = base();
            v["axes"] = axes.clone();
            assert_eq!(parse(v).unwrap_err().path, path, "{axes}");
        }
        let mut v = base();
        v["combine"] = json!("zip");
        v["axes"] =
            json!([{ "path": "speed", "values": [1, 2] }, { "path": "gravity", "values": [1] }]);
        assert_eq!(parse(v).unwrap_err().path, "axes[1]");
        let mut v = base();
        v["columns"] = json!(["V", "a[x]"]);
        assert_eq!(parse(v).unwrap_err().path, "columns[1]");
        let mut v = base();
        v["colums"] = json!([]);
        assert_eq!(parse(v).unwrap_err().path, "colums");
    }
}
