//! `report.html`: one self-contained page per run (and per sweep) that a reviewer opens in a
//! browser — the headline table, every plot the run writes (inline SVG, each with one line on
//! what to look at), the warnings and the scenario. No network, no external asset, no
//! JavaScript library: a few lines of inline script only record each picture's rendered size
//! (`data-rendered="W×H"` on its `<figure>`, in CSS pixels) so a headless browser can check that
//! every picture is drawn. A study without plots gets the same page without figures.

use crate::output::OutputFile;
use serde_json::Value;
use std::fmt::Write as _;

/// The report's file name inside a run or sweep folder.
pub const REPORT_FILE: &str = "report.html";

/// The one line under a plot, by its file name: what to look at.
pub fn caption(svg_name: &str) -> &'static str {
    match svg_name {
        "cascade.svg" => {
            "Road harmonics per vehicle, each labelled with its wavelength: the base amplitude's growth or decay, and which harmonics the vehicles carve in (on a random or measured road the most unstable one and its neighbours; dashed: the predictions)."
        }
        "metrics.svg" => {
            "Per-pass metrics: how fast the IRI and the roughness grow, whether the contact force approaches zero, and how much of each lap the wheel spends on the road (one colour per traffic class)."
        }
        "spectrum.svg" => {
            "Road PSD per pass by third-octave band: which wavelengths gain energy; the lines mark the dominant and the most unstable wavelength."
        }
        "force.svg" => {
            "The wheel force over one period: the numerical steady state against the harmonic-balance approximations."
        }
        "map.svg" => {
            "The map over its two dimensionless groups: where the road grows (V > 1) and where it decays."
        }
        "validation.svg" => {
            "First-order harmonic balance against the time-domain steady state: where its error is small and where it fails."
        }
        "validation_mhb.svg" => {
            "Multi-harmonic balance against the time-domain steady state: its error over the grid."
        }
        "sweep.svg" => {
            "Each tabulated column against the first swept value, one line per case group."
        }
        _ => "A plot of this run.",
    }
}

/// Escapes text for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A JSON leaf as the report shows it: numbers in their shortest round-trip form (as
/// `summary.json` writes them), strings as they are, `null` as an em dash.
pub fn cell_text(value: &Value) -> String {
    match value {
        Value::Null => "—".into(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The leaves of `value` as `(path, value)` rows, paths dotted from `prefix` (list items as
/// `[i]`), in the order `summary.json` writes them (the headline order of
/// [`crate::summary_json::RESULTS_ORDER`], IRI levels by value).
pub fn leaves<'a>(value: &'a Value, prefix: &str, out: &mut Vec<(String, &'a Value)>) {
    match value {
        Value::Object(map) => {
            for k in crate::summary_json::ordered(map, crate::summary_json::RESULTS_ORDER) {
                leaves(&map[k], &format!("{prefix}.{k}"), out);
            }
        }
        Value::Array(items) if items.iter().any(|v| v.is_object() || v.is_array()) => {
            for (i, v) in items.iter().enumerate() {
                leaves(v, &format!("{prefix}[{i}]"), out);
            }
        }
        other => out.push((prefix.to_string(), other)),
    }
}

/// The headline rows of a summary: its `results` block where it has one, else its top-level
/// numbers, booleans and short strings (a study without a `results` block).
fn headline(summary: &Value) -> Vec<(String, &Value)> {
    let mut rows = Vec::new();
    match summary.get("results") {
        Some(results) => leaves(results, "results", &mut rows),
        None => {
            if let Some(map) = summary.as_object() {
                for (k, v) in map {
                    let short = matches!(v, Value::Number(_) | Value::Bool(_))
                        || v.as_str().is_some_and(|s| s.len() <= 40);
                    if short && !["study", "name", "description", "status"].contains(&k.as_str()) {
                        rows.push((k.clone(), v));
                    }
                }
            }
        }
    }
    rows
}

/// The page's style and the script that records each picture's rendered size.
const HEAD: &str = r#"<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
body { font-family: sans-serif; margin: 1.5em auto; max-width: 70em; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
td.n { font-family: monospace; text-align: right; }
figure { margin: 1em 0 2em; }
figure svg { max-width: 100%; height: auto; display: block; border: 1px solid #eee; }
figcaption { color: #444; margin-top: 0.3em; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
.warn { color: #8a4b00; }
</style>
<script>
window.addEventListener("load", function () {
  document.querySelectorAll("figure").forEach(function (f) {
    var pic = f.querySelector("svg, img");
    var r = pic ? pic.getBoundingClientRect() : { width: 0, height: 0 };
    var drawn = pic && (pic.tagName.toLowerCase() !== "img" || (pic.complete && pic.naturalWidth > 0));
    f.setAttribute("data-rendered", drawn ? Math.round(r.width) + "x" + Math.round(r.height) : "0x0");
  });
  document.body.setAttribute("data-checked", "yes");
});
</script>
"#;

/// An SVG file's text ready to sit inside HTML: without its XML declaration and doctype.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(start) => &svg[start..],
        None => svg,
    }
}

/// Appends the headline table.
fn write_table(out: &mut String, rows: &[(String, &Value)]) {
    if rows.is_empty() {
        return;
    }
    out.push_str(
        "<h2>Results</h2>\n<table id=\"results\">\n<tr><th>field</th><th>value</th></tr>\n",
    );
    for (path, value) in rows {
        let class = if value.is_number() {
            " class=\"n\""
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td{class} data-path=\"{}\">{}</td></tr>",
            escape(path),
            escape(path),
            escape(&cell_text(value))
        );
    }
    out.push_str("</table>\n");
}

/// Appends each SVG of `files` as a figure with its caption.
fn write_figures(out: &mut String, files: &[OutputFile]) {
    let svgs: Vec<&OutputFile> = files.iter().filter(|f| f.name.ends_with(".svg")).collect();
    if svgs.is_empty() {
        return;
    }
    out.push_str("<h2>Plots</h2>\n");
    for f in svgs {
        let text = String::from_utf8_lossy(&f.contents);
        let _ = writeln!(
            out,
            "<figure data-file=\"{}\">\n{}\n<figcaption><b>{}</b>: {}</figcaption>\n</figure>",
            escape(&f.name),
            inline_svg(&text),
            escape(&f.name),
            escape(caption(&f.name))
        );
    }
}

/// Appends the warnings (where there are any).
fn write_warnings(out: &mut String, warnings: &[String]) {
    if warnings.is_empty() {
        return;
    }
    out.push_str("<h2>Warnings</h2>\n<ul>\n");
    for w in warnings {
        let _ = writeln!(out, "<li class=\"warn\">{}</li>", escape(w));
    }
    out.push_str("</ul>\n");
}

/// The page of one run: `summary` (as written to `summary.json`), the study's files (its SVGs
/// become the figures, in the order written) and the scenario (shown as pretty JSON).
pub fn run_page(summary: &Value, files: &[OutputFile], scenario: &Value) -> String {
    let text = |key: &str| summary.get(key).and_then(Value::as_str).unwrap_or("");
    let mut out = String::with_capacity(
        files
            .iter()
            .filter(|f| f.name.ends_with(".svg"))
            .map(|f| f.contents.len())
            .sum::<usize>()
            + 16_384,
    );
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<title>{} — washboard report</title>\n{HEAD}</head>\n<body>\n<h1>{}</h1>\n<p>study <b>{}</b>, status <b id=\"status\">{}</b></p>\n",
        escape(text("name")),
        escape(text("name")),
        escape(text("study")),
        escape(text("status")),
    );
    if !text("description").is_empty() {
        let _ = writeln!(out, "<p>{}</p>", escape(text("description")));
    }
    write_table(&mut out, &headline(summary));
    let warnings: Vec<String> = summary
        .get("warnings")
        .and_then(Value::as_array)
        .map(|w| w.iter().map(cell_text).collect())
        .unwrap_or_default();
    write_warnings(&mut out, &warnings);
    write_figures(&mut out, files);
    let scenario_text = serde_json::to_string_pretty(scenario).unwrap_or_default();
    let _ = write!(
        out,
        "<h2>Scenario</h2>\n<p>The scenario as the run read it, in canonical form (the fields that define the run, defaults filled in).</p>\n<pre id=\"scenario\">{}</pre>\n</body>\n</html>\n",
        escape(&scenario_text)
    );
    out
}

/// The page of a sweep: its table (`sweep.csv`'s text: a header row and one row per case) and
/// its plot (`sweep.svg`'s text, where it drew one).
pub fn sweep_page(name: &str, table_csv: &str, svg: Option<&str>) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<title>{} — washboard sweep report</title>\n{HEAD}</head>\n<body>\n<h1>{}</h1>\n<h2>Cases</h2>\n<table id=\"sweep\">\n",
        escape(name),
        escape(name)
    );
    let mut rows = table_csv.lines();
    if let Some(header) = rows.next() {
        out.push_str("<tr>");
        for h in split_csv(header) {
            let _ = write!(out, "<th>{}</th>", escape(&h));
        }
        out.push_str("</tr>\n");
    }
    for row in rows {
        out.push_str("<tr>");
        for c in split_csv(row) {
            let _ = write!(out, "<td>{}</td>", escape(&c));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    if let Some(svg) = svg {
        let _ = writeln!(
            out,
            "<h2>Plot</h2>\n<figure data-file=\"sweep.svg\">\n{}\n<figcaption><b>sweep.svg</b>: {}</figcaption>\n</figure>",
            inline_svg(svg),
            escape(caption("sweep.svg"))
        );
    }
    out.push_str("</body>\n</html>\n");
    out
}

/// The cells of one CSV line (a quoted cell may hold commas and doubled quotes).
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                cells.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(String::new()),
            (c, _) => cells.last_mut().unwrap().push(c),
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_page_holds_every_headline_number_as_written_and_each_svg_inline() {
        let summary = json!({ "study": "multipass", "name": "a<b", "status": "completed",
            "results": { "iri_m_per_km": { "final": 0.1, "max_at": 3 }, "most_unstable": null },
            "warnings": ["w & x"] });
        let files = vec![
            OutputFile::text(
                "cascade.svg",
                "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\"></svg>".into(),
            ),
            OutputFile::text("cascade.csv", "vehicle\n0\n".into()),
        ];
        let page = run_page(&summary, &files, &json!({ "speed": 0.8 }));
        assert!(page.contains("data-path=\"results.iri_m_per_km.final\">0.1<"));
        assert!(page.contains("data-path=\"results.iri_m_per_km.max_at\">3<"));
        assert!(page.contains("data-path=\"results.most_unstable\">—<"));
        // the headline order, not the alphabet: IRI before the most unstable mode
        assert!(page.find("iri_m_per_km.final").unwrap() < page.find("most_unstable").unwrap());
        assert!(page.contains("<h1>a&lt;b</h1>") && page.contains("w &amp; x"));
        assert_eq!(
            page.matches("<figure").count(),
            1,
            "one SVG, the CSV is no figure"
        );
        assert!(!page.contains("<?xml"), "the XML declaration is left out");
        assert!(page.contains("&quot;speed&quot;: 0.8"));
        assert!(
            !page.contains(" src=") && !page.contains(" href="),
            "nothing to fetch"
        );
    }

    #[test]
    fn a_study_without_plots_or_results_still_gets_a_page_with_its_numbers() {
        let summary = json!({ "study": "stability", "name": "s", "status": "completed",
            "margin": 0.25, "stable": true, "values": [1, 2] });
        let page = run_page(&summary, &[], &json!({}));
        assert!(page.contains("data-path=\"margin\">0.25<"));
        assert!(page.contains("data-path=\"stable\">true<"));
        assert!(!page.contains("<figure") && !page.contains("data-path=\"values\""));
    }

    #[test]
    fn the_sweep_page_splits_quoted_cells() {
        assert_eq!(split_csv("a,\"b,c\",\"d\"\"e\""), ["a", "b,c", "d\"e"]);
        let page = sweep_page("sw", "case,speed\nc1,0.8\n", Some("<svg></svg>"));
        assert!(page.contains("<td>c1</td><td>0.8</td>"));
        assert!(page.contains("<figure data-file=\"sweep.svg\">"));
    }
}
