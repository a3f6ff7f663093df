//! A helper of the suite, not a test: the CSV files a run writes, read back by header name.

use std::collections::HashMap;
use std::path::Path;

/// A CSV file as columns by header name (empty and text cells as NaN); every number is written
/// in its shortest round-trip form, so parsing gives the f64 the run computed.
pub(crate) fn columns(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut out: HashMap<String, Vec<f64>> = header.iter().map(|h| (h.clone(), vec![])).collect();
    for line in lines {
        for (h, cell) in header.iter().zip(line.split(',')) {
            out.get_mut(h)
                .unwrap()
                .push(cell.parse().unwrap_or(f64::NAN));
        }
    }
    out
}

/// The text column `name` of a CSV file (e.g. `passes.csv`'s `class`), one cell per row.
pub(crate) fn text_column(path: &Path, name: &str) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).expect(name);
    lines
        .map(|l| l.split(',').nth(i).unwrap_or("").to_string())
        .collect()
}

/// Row `k` (0 = the initial road) of the per-harmonic columns `prefix1 … prefixH` of a CSV
/// (`cascade.csv`'s `A`/`phi`, or a prediction's `hb1_A`), in harmonic order.
pub(crate) fn harmonics_row(table: &HashMap<String, Vec<f64>>, prefix: &str, k: usize) -> Vec<f64> {
    (1..)
        .map_while(|j| table.get(&format!("{prefix}{j}")).map(|c| c[k]))
        .collect()
}

/// A resumed multipass run equals the uninterrupted one bit for bit: the summary's
/// `harmonics`, `first_pass` and `results` (none of them missing) and `deposition`, and the
/// per-vehicle tables and the final road in the two folders.
pub(crate) fn assert_same_run(
    full: &serde_json::Value,
    resumed: &serde_json::Value,
    dir_full: &Path,
    dir_resumed: &Path,
) {
    for key in ["harmonics", "first_pass", "results", "deposition"] {
        assert!(!full[key].is_null(), "{key} is missing from the summary");
        assert_eq!(
            full[key], resumed[key],
            "{key} must be bit-identical after --resume"
        );
    }
    for file in ["cascade.csv", "passes.csv", "road_final.csv"] {
        let read = |d: &Path| {
            std::fs::read(d.join(file)).unwrap_or_else(|e| panic!("{}: {e}", d.display()))
        };
        assert!(
            read(dir_full) == read(dir_resumed),
            "{file} must be bit-identical after --resume"
        );
    }
}

/// Runs the scenario `v` the CLI's way into a fresh temporary folder (named by `tag`), and
/// returns `cascade.csv` by header name with the summary; the folder is removed.
pub(crate) fn run_cascade(
    v: serde_json::Value,
    tag: &str,
) -> (HashMap<String, Vec<f64>>, serde_json::Value) {
    let dir = std::env::temp_dir().join(format!("washboard-cascade-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let s = washboard::scenario::from_value(v, tag).expect("valid scenario");
    let options = washboard::runner::RunOptions {
        out: Some(dir.clone()),
        ..Default::default()
    };
    let report = washboard::runner::run(&s, &options).expect("run");
    let cascade = columns(&dir.join("cascade.csv"));
    let _ = std::fs::remove_dir_all(&dir);
    (cascade, report.summary)
}
