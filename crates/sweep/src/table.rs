//! The case record each case folder holds (`case.json`), and `sweep.csv`, built from the case
//! folders alone — so a sweep, its shards merged, and a Dask run give the same table.

use super::cases::{Case, canonical_json};
use super::spec::Sweep;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};
use washboard_error::{Error, ScenarioError};
use washboard_outputs::output::{write_atomic, write_number};

/// Where a case stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Started and not finished (or killed): resumed on the next run.
    Running,
    /// Finished: `summary.json` is complete.
    Ok,
    /// The run failed; the record holds the exit code and the first error line.
    Failed,
}

/// `case.json`: which case this folder holds, the scenario it ran, and how it ended. Written
/// with status `running` before the run and rewritten after it (after `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// The case's stable id (its folder name).
    pub id: String,
    /// `[path, value]` per axis.
    pub overrides: Vec<(String, Value)>,
    /// The scenario tree that ran (base plus overrides).
    pub scenario: Value,
    /// Running, ok or failed.
    pub status: Status,
    /// CLI exit code of a failed case (1 a failed run, 101 a panic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exit_code: Option<i32>,
    /// First line of a failed case's error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The folder of case `id` in sweep folder `dir`.
pub fn case_dir(dir: &Path, id: &str) -> PathBuf {
    dir.join("cases").join(id)
}

/// Reads a case's record; `None` when absent or unreadable (the case counts as not run).
pub fn read_record(dir: &Path, id: &str) -> Option<CaseRecord> {
    let text = std::fs::read_to_string(case_dir(dir, id).join("case.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// Writes a case's record atomically.
pub fn write_record(dir: &Path, record: &CaseRecord) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(record)?;
    write_atomic(
        &case_dir(dir, &record.id).join("case.json"),
        text.as_bytes(),
    )
}

/// One step of a summary path: a field name or an array index (negative counts from the end).
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(i64),
}

/// A path into `summary.json`: dotted field names with array indices, e.g. `V`,
/// `predictions.hb1.final_difference[0]`, `amplitudes[-1][0]` (the last row's first column).
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryPath(Vec<Step>);

impl SummaryPath {
    /// Parses a path; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<SummaryPath, String> {
        let fail = || {
            format!("`{text}` is not a summary path (fields.like[0].this, indices may be negative)")
        };
        let mut steps = Vec::new();
        for segment in text.split('.') {
            let (name, mut rest) = segment.split_at(segment.find('[').unwrap_or(segment.len()));
            if name.is_empty() || name.contains(']') {
                return Err(fail());
            }
            steps.push(Step::Key(name.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(fail)?;
                let index = rest[1..close].parse::<i64>().map_err(|_| fail())?;
                steps.push(Step::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(fail());
                }
            }
        }
        Ok(SummaryPath(steps))
    }

    /// The value at this path, if there is one.
    pub fn lookup<'a>(&self, mut value: &'a Value) -> Option<&'a Value> {
        for step in &self.0 {
            value = match (step, value) {
                (Step::Key(k), Value::Object(map)) => map.get(k)?,
                (Step::Index(i), Value::Array(items)) => {
                    let n = items.len() as i64;
                    let i = if *i < 0 { n + i } else { *i };
                    items.get(usize::try_from(i).ok()?)?
                }
                _ => return None,
            };
        }
        Some(value)
    }
}

/// One cell: numbers in their shortest exact form, strings as they are, other JSON canonical;
/// quoted when it holds a comma, a quote or a line break.
pub fn cell(value: &Value) -> String {
    let text = match value {
        Value::Number(n) if n.is_f64() => {
            let mut s = String::new();
            write_number(&mut s, n.as_f64().unwrap_or(f64::NAN));
            s
        }
        Value::Number(n) => n.to_string(),
        Value::String(s) => s.clone(),
        Value::Null => String::new(),
        other => canonical_json(other),
    };
    quote(&text)
}

fn quote(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// One row of the table, as read back from a case folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The case.
    pub case: Case,
    /// `ok`, `failed` or `missing` (never finished, or finished another scenario).
    pub status: &'static str,
    /// The requested columns' values (`None`: not in the summary, or the case did not finish).
    pub columns: Vec<Option<Value>>,
    /// Exit code of a failed case.
    pub exit_code: Option<i32>,
    /// First error line of a failed case.
    pub error: Option<String>,
}

/// The table: a row per case in sweep order, read from the case folders under `dir`.
pub fn rows(dir: &Path, sweep: &Sweep, cases: &[Case]) -> Result<Vec<Row>, Error> {
    let paths: Vec<SummaryPath> = sweep
        .columns
        .iter()
        .enumerate()
        .map(|(i, c)| {
            SummaryPath::parse(c)
                .map_err(|m| Error::Invalid(ScenarioError::new(format!("columns[{i}]"), m)))
        })
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::with_capacity(cases.len());
    for case in cases {
        let record = read_record(dir, &case.id).filter(|r| r.scenario == case.tree);
        let mut row = Row {
            case: case.clone(),
            status: "missing",
            columns: vec![None; paths.len()],
            exit_code: None,
            error: None,
        };
        match record.as_ref().map(|r| r.status) {
            Some(Status::Ok) => {
                let file = case_dir(dir, &case.id).join("summary.json");
                let text = std::fs::read_to_string(&file).map_err(|e| Error::io(&file, e))?;
                let summary: Value =
                    serde_json::from_str(&text).map_err(|source| Error::JsonFile {
                        path: file.clone(),
                        source,
                    })?;
                row.status = "ok";
                row.columns = paths.iter().map(|p| p.lookup(&summary).cloned()).collect();
            }
            Some(Status::Failed) => {
                let record = record.as_ref();
                row.status = "failed";
                row.exit_code = record.and_then(|r| r.exit_code);
                row.error = record.and_then(|r| r.error.clone());
            }
            Some(Status::Running) | None => {}
        }
        rows.push(row);
    }
    Ok(rows)
}

/// `sweep.csv`: `case`, one column per axis (its path), the requested summary columns,
/// `status`, `exit_code`, `error`.
pub fn csv(sweep: &Sweep, rows: &[Row]) -> String {
    let mut header = vec!["case".to_string()];
    header.extend(sweep.axes.iter().map(|a| quote(&a.path)));
    header.extend(sweep.columns.iter().map(|c| quote(c)));
    header.extend(["status", "exit_code", "error"].map(String::from));
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        let mut cells = vec![row.case.id.clone()];
        cells.extend(row.case.overrides.iter().map(|(_, v)| cell(v)));
        cells.extend(
            row.columns
                .iter()
                .map(|v| v.as_ref().map(cell).unwrap_or_default()),
        );
        cells.push(row.status.to_string());
        cells.push(row.exit_code.map(|c| c.to_string()).unwrap_or_default());
        cells.push(row.error.as_deref().map(quote).unwrap_or_default());
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn summary_paths_find_fields_and_indices() {
        let s = json!({ "V": 1.5, "amplitudes": [[1.0, 0.0], [2.0, 0.5]], "p": { "hb1": { "d": [3] } } });
        let at = |p: &str| SummaryPath::parse(p).unwrap().lookup(&s).cloned();
        assert_eq!(at("V"), Some(json!(1.5)));
        assert_eq!(at("amplitudes[-1][1]"), Some(json!(0.5)));
        assert_eq!(at("amplitudes[0][0]"), Some(json!(1.0)));
        assert_eq!(at("p.hb1.d[0]"), Some(json!(3)));
        assert_eq!(at("amplitudes[2][0]"), None);
        assert_eq!(at("amplitudes[-3][0]"), None);
        assert_eq!(at("V.x"), None);
        for bad in ["", "a..b", "a[", "a[x]", "a[1]b", "[0]", "a]"] {
            assert!(SummaryPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn cells_round_trip_numbers_and_quote_text() {
        let x = 0.1 + 0.2;
        assert_eq!(cell(&json!(x)).parse::<f64>().unwrap(), x);
        assert_eq!(cell(&json!(3)), "3");
        assert_eq!(cell(&json!("a,b \"c\"")), "\"a,b \"\"c\"\"\"");
        assert_eq!(
            cell(&json!({ "b": 1, "a": 2 })),
            "\"{\"\"a\"\":2,\"\"b\"\":1}\""
        );
    }
}
