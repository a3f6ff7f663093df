//! Cases of a sweep: the axes expanded (product or zip), each case's overrides, its stable id,
//! its scenario tree; and shard selection (`--shard I/N`, SLURM job arrays).

use super::spec::{Combine, Sweep};
use serde_json::Value;
use std::path::Path;
use washboard_error::{Error, ScenarioError};
use washboard_plan::identity;
use washboard_scenario as scenario;
use washboard_scenario::path::within;

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Position in the sweep's case order (the first axis varies slowest), 0-based.
    pub index: usize,
    /// Stable id: 16 hex digits of a 64-bit FNV-1a hash of the canonical JSON of the overrides
    /// (see [`case_id`]); the name of the case's folder.
    pub id: String,
    /// `(path, value)` per axis, in axis order.
    pub overrides: Vec<(String, Value)>,
    /// The base scenario's tree with the overrides applied (as `--set` would).
    pub tree: Value,
}

/// JSON text with sorted object keys, no whitespace, and one spelling per number: integral
/// floats below 2⁵³ as integers (`1.0` → `1`), other floats in their shortest round-trip form.
/// The same value gives the same text on every machine. The run identity's canonical text
/// ([`identity::canonical_text`]) of the value with [`identity::one_spelling_per_number`].
pub fn canonical_json(value: &Value) -> String {
    identity::canonical_text(&identity::one_spelling_per_number(value))
}

/// 64-bit FNV-1a of `text` as 16 hex digits.
fn fnv1a(text: &str) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in text.bytes() {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// The identity of a sweep's base scenario in its case ids: the 64-bit FNV-1a hash of its
/// canonical JSON, as 16 hex digits.
pub fn base_id(base: &Value) -> String {
    fnv1a(&canonical_json(base))
}

/// The stable id of a case: the 64-bit FNV-1a hash of its base's [`base_id`] followed by the
/// canonical JSON of its overrides as one object `{path: value}` (so the order of the axes does
/// not matter, and the same overrides of another base scenario get another id), as 16 hex digits.
pub fn case_id(base_id: &str, overrides: &[(String, Value)]) -> String {
    let object: serde_json::Map<String, Value> = overrides.iter().cloned().collect();
    fnv1a(&format!(
        "{base_id}{}",
        canonical_json(&Value::Object(object))
    ))
}

/// The `--set` spelling of one override.
pub fn assignment(path: &str, value: &Value) -> String {
    format!("{path}={}", canonical_json(value))
}

/// Expands the axes into cases and applies each case's overrides to the base tree. Checks only
/// that the overrides apply (a path through a non-object names the axis); the scenarios are
/// validated by the caller.
pub fn expand(sweep: &Sweep) -> Result<Vec<Case>, Error> {
    let picks: Vec<Vec<usize>> = match sweep.combine {
        Combine::Zip => (0..sweep.axes[0].values.len())
            .map(|i| vec![i; sweep.axes.len()])
            .collect(),
        Combine::Product => {
            let mut picks = vec![Vec::new()];
            for axis in &sweep.axes {
                picks = picks
                    .into_iter()
                    .flat_map(|p| {
                        (0..axis.values.len()).map(move |i| {
                            let mut q = p.clone();
                            q.push(i);
                            q
                        })
                    })
                    .collect();
            }
            picks
        }
    };
    let base = base_id(&sweep.base);
    let mut cases = Vec::with_capacity(picks.len());
    let mut seen = std::collections::HashMap::new();
    for (index, pick) in picks.into_iter().enumerate() {
        let mut tree = sweep.base.clone();
        let mut overrides = Vec::with_capacity(pick.len());
        for (a, (axis, &i)) in sweep.axes.iter().zip(&pick).enumerate() {
            let value = axis.values[i].clone();
            scenario::apply_override(&mut tree, &assignment(&axis.path, &value)).map_err(|e| {
                bad(
                    &sweep.file,
                    format!("axes[{a}].path"),
                    format!("`{}` is not a scenario field: {e}", axis.path),
                )
            })?;
            overrides.push((axis.path.clone(), value));
        }
        let id = case_id(&base, &overrides);
        if let Some(other) = seen.insert(id.clone(), index) {
            return Err(bad(
                &sweep.file,
                "axes",
                format!(
                    "cases {other} and {index} hash to the same id {id}; rename nothing, report this"
                ),
            ));
        }
        cases.push(Case {
            index,
            id,
            overrides,
            tree,
        });
    }
    Ok(cases)
}

fn bad(file: &Path, path: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Scenario {
        file: file.to_path_buf(),
        source: ScenarioError::new(path, message),
    }
}

/// Which sweep field a scenario error of one case belongs to: the axis whose path the error is
/// at or inside (`axes[i].path` when the field does not exist, else the value:
/// `axes[i].values[j]`), or `axes` for an error elsewhere (a combination of values).
pub fn attribute_error(sweep: &Sweep, case: &Case, error: &ScenarioError) -> Error {
    let at_or_above = |axis: &str| within(axis, &error.path) || error.path.is_empty();
    let unknown =
        error.message.starts_with("unknown field") || error.message.starts_with("unknown variant");
    let described = case
        .overrides
        .iter()
        .map(|(p, v)| assignment(p, v))
        .collect::<Vec<_>>()
        .join(" ");
    for (a, axis) in sweep.axes.iter().enumerate() {
        let inside = within(&error.path, &axis.path);
        if unknown && at_or_above(&axis.path) && !error.path.is_empty() {
            return bad(
                &sweep.file,
                format!("axes[{a}].path"),
                format!("`{}` is not a field of the scenario: {error}", axis.path),
            );
        }
        if inside {
            let value = &case.overrides[a].1;
            let field = match axis.values.iter().position(|v| v == value) {
                Some(j) if !axis.ranged => format!("axes[{a}].values[{j}]"),
                Some(0) => format!("axes[{a}].from"),
                Some(j) if j + 1 == axis.values.len() => format!("axes[{a}].to"),
                _ => format!("axes[{a}]"),
            };
            return bad(
                &sweep.file,
                field,
                format!("the case {described} is not a valid scenario: {error}"),
            );
        }
    }
    bad(
        &sweep.file,
        "axes",
        format!("the case {described} is not a valid scenario: {error}"),
    )
}

/// Which part of the cases one process runs: every `count`-th case from `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// I, 0-based, below `count`.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (0 ≤ I < N); errors name `--shard`.
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let fail = |m: String| bad(Path::new("--shard"), "", m);
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| fail(format!("expected I/N (e.g. 0/4), got `{text}`")))?;
        let parse = |s: &str| s.trim().parse::<usize>().ok();
        match (parse(i), parse(n)) {
            (Some(index), Some(count)) if index < count => Ok(Shard { index, count }),
            (Some(_), Some(_)) => Err(fail(format!("needs 0 ≤ I < N, got `{text}`"))),
            _ => Err(fail(format!(
                "expected I/N with non-negative integers, got `{text}`"
            ))),
        }
    }

    /// The shard of a SLURM job-array task: I = (`SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN`)
    /// / `SLURM_ARRAY_TASK_STEP` (MIN 0 and STEP 1 when unset), N = `SLURM_ARRAY_TASK_COUNT`.
    /// `None` when ID or COUNT is unset. `var` reads the environment (a parameter for tests).
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, Error> {
        let (Some(id), Some(count)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let number = |name: &str, text: &str| {
            text.trim().parse::<i64>().map_err(|_| {
                bad(
                    Path::new(name),
                    "",
                    format!("must be an integer, got `{text}`"),
                )
            })
        };
        let id = number("SLURM_ARRAY_TASK_ID", &id)?;
        let count = number("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = var("SLURM_ARRAY_TASK_MIN")
            .map(|t| number("SLURM_ARRAY_TASK_MIN", &t))
            .transpose()?
            .unwrap_or(0);
        let step = var("SLURM_ARRAY_TASK_STEP")
            .map(|t| number("SLURM_ARRAY_TASK_STEP", &t))
            .transpose()?
            .unwrap_or(1);
        if count < 1 {
            return Err(bad(
                Path::new("SLURM_ARRAY_TASK_COUNT"),
                "",
                format!("must be ≥ 1 (the number of tasks in the array), got {count}"),
            ));
        }
        let offset = id.checked_sub(min).ok_or_else(|| {
            bad(
                Path::new("SLURM_ARRAY_TASK_MIN"),
                "",
                format!("ID − MIN overflows (ID {id}, MIN {min})"),
            )
        })?;
        if step < 1 || offset % step != 0 {
            return Err(bad(
                Path::new("SLURM_ARRAY_TASK_STEP"),
                "",
                format!("task {id} is not on the array's grid (min {min}, step {step})"),
            ));
        }
        let index = offset / step;
        if index < 0 || index >= count {
            return Err(bad(
                Path::new("SLURM_ARRAY_TASK_ID"),
                "",
                format!(
                    "task {id} gives shard {index} of {count}: needs 0 ≤ ID − MIN < COUNT (use --array=0-{})",
                    count - 1
                ),
            ));
        }
        Ok(Some(Shard {
            index: index as usize,
            count: count as usize,
        }))
    }

    /// Whether this shard runs the case at `index`.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn canonical_json_is_order_and_spelling_independent() {
        let a: Value =
            serde_json::from_str(r#"{"b": [1.0, 2.5, "x"], "a": {"z": null, "y": true}}"#).unwrap();
        let b: Value =
            serde_json::from_str(r#"{"a": {"y": true, "z": null}, "b": [1, 2.5, "x"]}"#).unwrap();
        assert_eq!(canonical_json(&a), canonical_json(&b));
        assert_eq!(
            canonical_json(&a),
            r#"{"a":{"y":true,"z":null},"b":[1,2.5,"x"]}"#
        );
        // Shortest round trip: the text parses back to the same bits.
        for x in [0.1f64 + 0.2, 1e-300, -2.5e17, 0.8] {
            let text = canonical_json(&json!(x));
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
        }
        assert_eq!(canonical_json(&json!(-0.0)), "-0.0");
    }

    #[test]
    fn case_ids_depend_on_the_base_and_the_overrides_only() {
        let o1 = vec![
            ("speed".to_string(), json!(0.8)),
            ("gravity".to_string(), json!(9)),
        ];
        let o2 = vec![
            ("gravity".to_string(), json!(9.0)),
            ("speed".to_string(), json!(0.8)),
        ];
        let base = base_id(&json!({ "speed": 1.0 }));
        assert_eq!(case_id(&base, &o1), case_id(&base, &o2));
        assert_eq!(case_id(&base, &o1).len(), 16);
        // The same overrides of another base scenario are another case.
        let other = base_id(&json!({ "speed": 2.0 }));
        assert_ne!(case_id(&base, &o1), case_id(&other, &o1));
        let o3 = vec![
            ("speed".to_string(), json!(0.8000000000000002)),
            ("gravity".to_string(), json!(9)),
        ];
        assert_ne!(case_id(&base, &o1), case_id(&base, &o3));
        // FNV-1a 64 by hand from the published offset basis and prime, over the bytes: the base
        // `{}` gives the hash of "{}", the case of no overrides the hash of that hex and "{}".
        let fnv = |bytes: &[u8]| {
            let mut h: u64 = 0xcbf29ce484222325;
            for &b in bytes {
                h = (h ^ u64::from(b)).wrapping_mul(0x100000001b3);
            }
            format!("{h:016x}")
        };
        let empty = fnv(b"{}");
        assert_eq!(base_id(&json!({})), empty);
        assert_eq!(case_id(&empty, &[]), fnv(format!("{empty}{{}}").as_bytes()));
    }

    #[test]
    fn shards_partition_the_cases_and_slurm_agrees() {
        for n in 1..5 {
            for case in 0..20 {
                let owners = (0..n)
                    .filter(|&i| Shard { index: i, count: n }.contains(case))
                    .count();
                assert_eq!(owners, 1);
            }
        }
        assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 1, count: 3 });
        for bad in ["3/3", "1", "a/3", "-1/3", "0/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_slurm(env(&[])).unwrap(), None);
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "3")
            ]))
            .unwrap(),
            Some(Shard::parse("2/3").unwrap())
        );
        // --array=1-3: ids 1..3, MIN 1.
        assert_eq!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1")
            ]))
            .unwrap(),
            Some(Shard::parse("0/3").unwrap())
        );
        assert!(
            Shard::from_slurm(env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "3")
            ]))
            .is_err()
        );
    }

    /// Each bad variable is the one the error names: a COUNT of 0 is the count's fault, not
    /// the task id's; ID − MIN past the integers is refused, not a panic.
    #[test]
    fn a_bad_slurm_variable_is_the_one_named() {
        let named = |vars: &[(&str, &str)]| {
            let var = |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            };
            match Shard::from_slurm(var).unwrap_err() {
                Error::Scenario { file, .. } => file.display().to_string(),
                other => panic!("{other}"),
            }
        };
        let count_zero = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "0"),
        ];
        assert_eq!(named(&count_zero), "SLURM_ARRAY_TASK_COUNT");
        let min = i64::MIN.to_string();
        let overflow = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", min.as_str()),
        ];
        assert_eq!(named(&overflow), "SLURM_ARRAY_TASK_MIN");
        let past = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert_eq!(named(&past), "SLURM_ARRAY_TASK_ID");
    }
}
