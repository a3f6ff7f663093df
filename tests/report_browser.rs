//! `report.html` in a real browser: headless Chromium loads the report of every shipped
//! scenario (shrunk by `--set` where the shipped run is long) and of a small sweep, and the
//! checks are those a reviewer makes by eye — no console message, every picture drawn with a
//! non-zero size, the numbers shown equal `summary.json`, a screenshot that is not blank. The
//! checker itself is tested on a page with a broken picture and on a blank screenshot: it
//! must fail them.
//!
//! Needs Debian's `chromium` (`apt-get install -y chromium`; `./test.sh` installs it when
//! `/usr/bin/chromium` is missing); `WASHBOARD_CHROMIUM` names another binary.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use washboard::runner::{RunOptions, load, run};

/// The Chromium binary, or a failure that says how to install it.
fn chromium() -> PathBuf {
    let path = std::env::var_os("WASHBOARD_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    assert!(
        path.is_file(),
        "the report test needs headless Chromium and {} is missing: install it with \
         `apt-get install -y chromium` (Debian; ./test.sh does so), or set WASHBOARD_CHROMIUM",
        path.display()
    );
    path
}

fn fresh(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("washboard-report-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What the browser made of a page: the DOM after the page's script ran, every console line,
/// and a screenshot (PNG).
struct Loaded {
    dom: String,
    console: Vec<String>,
    screenshot: PathBuf,
}

/// One headless Chromium run on `page` with a fresh profile under `work`; `mode` is
/// `--dump-dom` or `--screenshot=<file>`. Returns (stdout, stderr).
fn chromium_run(page: &Path, work: &Path, tag: &str, mode: &str) -> (String, String) {
    let profile = work.join(format!("profile-{tag}"));
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
            "--window-size=1200,1600",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(mode)
        .arg(format!("file://{}", page.canonicalize().unwrap().display()))
        .output()
        .expect("chromium runs");
    let _ = std::fs::remove_dir_all(&profile);
    assert!(
        out.status.success(),
        "chromium failed on {}",
        page.display()
    );
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Loads `page` in headless Chromium (the DOM, then a screenshot).
fn load_page(page: &Path, work: &Path) -> Loaded {
    let (dom, log) = chromium_run(page, work, "dom", "--dump-dom");
    let screenshot = work.join("screenshot.png");
    let (_, log2) = chromium_run(
        page,
        work,
        "shot",
        &format!("--screenshot={}", screenshot.display()),
    );
    // Chromium logs the page's console (messages, uncaught errors, failed loads) as CONSOLE.
    let console = log
        .lines()
        .chain(log2.lines())
        .filter(|l| l.contains(":CONSOLE"))
        .map(String::from)
        .collect();
    Loaded {
        dom,
        console,
        screenshot,
    }
}

/// The value of attribute `name` in the start tag `tag` (text up to `>`).
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!("{name}=\""))? + name.len() + 2;
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

fn unescape(text: &str) -> String {
    text.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// The value at a report path (`results.iri_m_per_km.final`, `a[0].b`) of a summary.
fn lookup<'a>(summary: &'a Value, path: &str) -> Option<&'a Value> {
    let mut v = summary;
    for part in path.split('.') {
        let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        v = v.get(key)?;
        while let Some(close) = rest.find(']') {
            v = v.get(rest[1..close].parse::<usize>().ok()?)?;
            rest = &rest[close + 1..];
        }
    }
    Some(v)
}

/// What is wrong with a loaded report (empty: nothing): console lines, a script that did not
/// run, a figure drawn with zero size, fewer figures than `figures`, a number shown that is
/// not the summary's.
fn problems(loaded: &Loaded, summary: Option<&Value>, figures: usize) -> Vec<String> {
    let mut out: Vec<String> = loaded
        .console
        .iter()
        .map(|l| format!("console: {l}"))
        .collect();
    let dom = &loaded.dom;
    if !dom.contains("data-checked=\"yes\"") {
        out.push("the page's script did not run".into());
    }
    let mut drawn = 0;
    for (i, _) in dom.match_indices("<figure") {
        let tag = &dom[i..i + dom[i..].find('>').unwrap_or(0)];
        let file = attribute(tag, "data-file").unwrap_or("?");
        let size = attribute(tag, "data-rendered").unwrap_or("0x0");
        let (w, h) = size.split_once('x').unwrap_or(("0", "0"));
        let (w, h): (f64, f64) = (w.parse().unwrap_or(0.0), h.parse().unwrap_or(0.0));
        if w > 0.0 && h > 0.0 {
            drawn += 1;
        } else {
            out.push(format!("figure {file} is drawn at {size}"));
        }
    }
    if drawn < figures {
        out.push(format!("{drawn} figures drawn, {figures} expected"));
    }
    if let Some(summary) = summary {
        let mut shown = 0;
        for (i, _) in dom.match_indices("data-path=\"") {
            let rest = &dom[i..];
            let path = attribute(rest, "data-path").unwrap();
            let text = unescape(&rest[rest.find('>').unwrap() + 1..rest.find("</td>").unwrap()]);
            let expected = match lookup(summary, path) {
                Some(Value::Null) => "—".to_string(),
                Some(Value::String(s)) => s.clone(),
                Some(v) => v.to_string(),
                None => format!("(no field {path} in summary.json)"),
            };
            // numbers: the same f64 (the page writes summary.json's shortest form)
            let same = text == expected
                || matches!((text.parse::<f64>(), expected.parse::<f64>()), (Ok(a), Ok(b)) if a == b);
            if !same {
                out.push(format!(
                    "{path}: the page shows {text}, summary.json {expected}"
                ));
            }
            shown += 1;
        }
        if summary.get("results").is_some() && shown == 0 {
            out.push("no headline number shown".into());
        }
    }
    out
}

/// Whether a screenshot shows something: at least 1 % of its pixels differ from the first one
/// (the page background).
fn blank(png: &Path) -> Result<bool, String> {
    let pixmap = resvg::tiny_skia::Pixmap::load_png(png).map_err(|e| e.to_string())?;
    let pixels = pixmap.pixels();
    let background = pixels[0];
    let differ = pixels.iter().filter(|p| **p != background).count();
    Ok(differ * 100 < pixels.len())
}

/// `--set` overrides that keep a shipped scenario short (what the report shows does not need
/// the full-size run).
fn short(study: &Value) -> Vec<String> {
    match study["type"].as_str().unwrap_or_default() {
        "map" | "hb_validation" => vec!["study.x.n=6".into(), "study.y.n=5".into()],
        "multipass" => vec!["study.vehicles=4".into()],
        _ => Vec::new(),
    }
}

fn svg_count(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".svg"))
        .count()
}

#[test]
fn every_shipped_scenario_s_report_renders_in_chromium_with_the_summary_s_numbers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("scenarios"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    let work = fresh("shipped");
    let mut failures = Vec::new();
    for file in &files {
        let raw: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
        let scenario = load(file, &short(&raw["study"])).expect("a shipped scenario loads");
        let out = work.join(file.file_stem().unwrap());
        run(
            &scenario,
            &RunOptions {
                out: Some(out.clone()),
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let page = out.join("report.html");
        let loaded = load_page(&page, &out);
        let mut found = problems(&loaded, Some(&summary), svg_count(&out));
        if blank(&loaded.screenshot).unwrap() {
            found.push("the screenshot is blank".into());
        }
        failures.extend(
            found
                .into_iter()
                .map(|p| format!("{}: {p}", file.display())),
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn a_sweep_s_report_renders_its_table_and_plot() {
    let work = fresh("sweep");
    let sweep = serde_json::json!({
        "base": format!("{}/scenarios/fig7-bilinear.json", env!("CARGO_MANIFEST_DIR")),
        "axes": [
            { "path": "speed", "values": [0.8, 1.5] },
            { "path": "study.vehicles", "values": [3] },
            { "path": "road.ring_wavelengths", "values": [2] }
        ],
        "columns": ["results.iri_m_per_km.final", "harmonics.final.amplitudes[0]"]
    });
    let file = work.join("sweep.json");
    std::fs::write(&file, sweep.to_string()).unwrap();
    let out = work.join("out");
    let done = Command::new(env!("CARGO_BIN_EXE_washboard"))
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let loaded = load_page(&out.join("report.html"), &work);
    let found = problems(&loaded, None, 1);
    assert!(found.is_empty(), "{found:#?}");
    // every case of sweep.csv is a row of the page's table, cell for cell
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    for line in csv.lines().skip(1) {
        let row: String = line.split(',').map(|c| format!("<td>{c}</td>")).collect();
        assert!(loaded.dom.contains(&row), "{row} not on the page");
    }
    assert!(!blank(&loaded.screenshot).unwrap(), "blank screenshot");
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn the_check_fails_on_a_broken_picture_a_wrong_number_and_a_blank_page() {
    let work = fresh("broken");
    // A report whose one figure is a picture that does not load, and a number the summary
    // does not hold.
    let page = work.join("report.html");
    let good = washboard::report::run_page(
        &serde_json::json!({ "study": "x", "name": "broken", "status": "completed",
            "results": { "iri": 1.5 } }),
        &[],
        &serde_json::json!({}),
    );
    let broken = good.replace(
        "<h2>Scenario</h2>",
        "<figure data-file=\"missing.png\"><img src=\"missing.png\"></figure><h2>Scenario</h2>",
    );
    std::fs::write(&page, &broken).unwrap();
    let loaded = load_page(&page, &work);
    let summary = serde_json::json!({ "results": { "iri": 2.5 } });
    let found = problems(&loaded, Some(&summary), 1);
    assert!(
        found
            .iter()
            .any(|p| p.contains("figure missing.png is drawn at 0x0")),
        "{found:#?}"
    );
    assert!(
        found
            .iter()
            .any(|p| p.contains("results.iri: the page shows 1.5")),
        "{found:#?}"
    );
    // An empty page: the screenshot is one colour.
    std::fs::write(&page, "<!DOCTYPE html><html><body></body></html>").unwrap();
    let loaded = load_page(&page, &work);
    assert!(blank(&loaded.screenshot).unwrap(), "an empty page is blank");
    assert!(
        problems(&loaded, None, 0)
            .iter()
            .any(|p| p.contains("script did not run")),
        "a page without its script fails"
    );
    let _ = std::fs::remove_dir_all(&work);
}
