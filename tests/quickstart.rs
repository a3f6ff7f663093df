//! docs/quickstart-road-engineer.md as a script: its scenario block is the shipped
//! `examples/road-engineer/my-road.json`, every command of its `sh` block runs (in a copy of
//! the example folder) and succeeds, and the numbers it quotes are the run's.

use super::cli::{TempDir, text, washboard};
use serde_json::Value;
use std::path::Path;

const DOC: &str = "docs/quickstart-road-engineer.md";
const PREFIX: &str = "cargo run --release -- ";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The contents of the doc's fenced blocks of `language`, in order.
fn blocks(doc: &str, language: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in doc.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l == format!("```{language}") => current = Some(String::new()),
            (Some(_), "```") => out.extend(current.take()),
            (Some(block), l) => {
                block.push_str(l);
                block.push('\n');
            }
            _ => {}
        }
    }
    out
}

/// A command line split into words: blanks separate, single quotes group (as the shell does).
fn words(line: &str) -> Vec<String> {
    let (mut out, mut word, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    for c in line.chars() {
        match c {
            '\'' => (quoted, any) = (!quoted, true),
            c if c.is_whitespace() && !quoted => {
                if any {
                    out.push(std::mem::take(&mut word));
                }
                any = false;
            }
            c => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(word);
    }
    out
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_road_engineer_quickstart_runs_as_written() {
    let doc = std::fs::read_to_string(root().join(DOC)).unwrap();
    let example = root().join("examples/road-engineer");
    // The scenario shown is the scenario shipped (less its description).
    let shown: Value = serde_json::from_str(&blocks(&doc, "json")[0]).unwrap();
    let mut shipped: Value =
        serde_json::from_str(&std::fs::read_to_string(example.join("my-road.json")).unwrap())
            .unwrap();
    shipped.as_object_mut().unwrap().remove("description");
    assert_eq!(shown, shipped, "{DOC}'s scenario differs from my-road.json");

    let tmp = TempDir::new("quickstart");
    let copy = tmp.path().join("examples/road-engineer");
    std::fs::create_dir_all(&copy).unwrap();
    for file in ["my-road.json", "survey.csv"] {
        std::fs::copy(example.join(file), copy.join(file)).unwrap();
    }
    let commands: Vec<String> = blocks(&doc, "sh")
        .concat()
        .lines()
        .map(|l| {
            l.strip_prefix(PREFIX)
                .expect("every command is the CLI's")
                .to_string()
        })
        .collect();
    assert_eq!(commands.len(), 4);
    for command in &commands {
        let done = washboard(tmp.path(), &words(command));
        assert_eq!(
            done.status.code(),
            Some(0),
            "{command}: {}",
            text(&done.stderr)
        );
    }

    // The numbers the page quotes.
    let out = tmp.path().join("out");
    let first = summary(&out.join("my-road"));
    assert_eq!(first["status"], "stopped");
    assert_eq!(first["stopped"]["condition"], "iri");
    assert!(first["stopped"]["value"].as_f64().unwrap() >= 8.0);
    let initial = first["results"]["iri_m_per_km"]["initial"]
        .as_f64()
        .unwrap();
    let quoted = [
        format!("starts at IRI {initial:.2} m/km"),
        format!(
            "`study.stop.iri` at vehicle {}",
            first["stopped"]["vehicle"]
        ),
        format!(
            "reached at vehicle {}",
            summary(&out.join("my-road-trucks"))["stopped"]["vehicle"]
        ),
    ];
    for q in &quoted {
        assert!(doc.contains(q.as_str()), "{DOC} does not say `{q}`");
    }
    assert!(out.join("my-road/report.html").is_file());
    // The right wheel path is another road: another initial IRI.
    let right = summary(&out.join("my-road-right"));
    assert_ne!(
        right["results"]["iri_m_per_km"]["initial"],
        first["results"]["iri_m_per_km"]["initial"]
    );
}

#[test]
fn a_column_the_survey_does_not_have_is_the_error_the_quickstart_shows() {
    let doc = std::fs::read_to_string(root().join(DOC)).unwrap();
    let example = root().join("examples/road-engineer/my-road.json");
    let done = washboard(
        root(),
        &[
            "check",
            example.to_str().unwrap(),
            "--set",
            "road.profile.columns.u=\"centre\"",
        ],
    );
    assert_eq!(done.status.code(), Some(2));
    let quoted = r#"road.profile.columns.u: no column named "centre" (header: x, left, right)"#;
    assert!(doc.contains(quoted));
    assert!(
        text(&done.stderr).contains(quoted),
        "{}",
        text(&done.stderr)
    );
}
