//! The plots as a user gets them: a PNG beside every SVG, at the SVG's size, and validation
//! maps whose legend names every masked category with its count.

use serde_json::Value;
use std::path::{Path, PathBuf};
use washboard::runner::{RunOptions, load, run};

fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("washboard-plots-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_scenario(file: &str, sets: &[&str], out: &Path) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(file);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scenario = load(&path, &sets).unwrap();
    let options = RunOptions {
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    run(&scenario, &options).unwrap().summary
}

/// The `width="…" height="…"` of the root `<svg>` element.
fn svg_size(svg: &str) -> (u32, u32) {
    let head = &svg[..svg.find('>').unwrap()];
    let attr = |name: &str| -> u32 {
        let start = head.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        head[start..].split('"').next().unwrap().parse().unwrap()
    };
    (attr("width"), attr("height"))
}

/// Every SVG of a study has a PNG beside it that decodes to the same pixel size (1 px = 1 px)
/// and is not blank: it has dark pixels (axes, text) and coloured ones (the curves).
#[test]
fn every_svg_has_a_png_of_its_size() {
    let out = out_dir("force");
    run_scenario("fig5-bilinear-force.json", &[], &out);
    let svgs: Vec<PathBuf> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!(svgs.len(), 1);
    for svg in svgs {
        let png = std::fs::read(svg.with_extension("png")).unwrap();
        let pixmap = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), svg_size(&text));
        let px = pixmap.pixels();
        let dark = px
            .iter()
            .filter(|p| p.red().max(p.green()).max(p.blue()) < 80)
            .count();
        let red = px
            .iter()
            .filter(|p| p.red() > 180 && p.green() < 110 && p.blue() < 110)
            .count();
        assert!(dark > 1000 && red > 100, "dark {dark}, red {red}");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// The count in the legend entry `label (n)` of an SVG, if there is one (plotters writes each
/// text on a line of its own).
fn legend_count(svg: &str, label: &str) -> Option<usize> {
    let at = svg.find(&format!("\n{label} ("))? + label.len() + 3;
    svg[at..].split(')').next()?.parse().ok()
}

/// On a Coulomb grid that crosses the locking (η² ≤ r) and the HB1 existence (4r/π ≥ η²)
/// boundaries, each category that the summary reports has its legend entry, and the entries
/// count exactly the points without an HB1 error value (so no grey cell is unexplained).
#[test]
fn every_masked_category_of_a_validation_map_has_a_legend_entry() {
    let out = out_dir("coulomb");
    let s = run_scenario(
        "hb-validation-coulomb.json",
        &["study.x.n=7", "study.y.n=6"],
        &out,
    );
    let svg = std::fs::read_to_string(out.join("validation.svg")).unwrap();
    let points = s["points"].as_array().unwrap();
    let (mut failed, mut locked, mut no_hb1, mut stick, mut masked) = (0, 0, 0, 0, 0);
    for p in points {
        let status = p["status"].as_str().unwrap();
        let hb1 = p["hb1_status"].as_str().unwrap();
        // The categories in the map's order of precedence.
        if status == "failed" {
            failed += 1;
        } else if status == "locked" {
            locked += 1;
        } else if hb1 == "no_non_stop_solution" {
            no_hb1 += 1;
        } else if status == "stick_phases" {
            stick += 1;
        }
        if p["errors"]["hb1"]["a1"].is_null() || status != "non_stop" {
            masked += 1;
        }
    }
    assert!(
        locked > 0 && no_hb1 > 0,
        "the grid must cross both boundaries"
    );
    let mut listed = 0;
    for (label, n) in [
        ("time domain failed", failed),
        ("locked (η² ≤ r)", locked),
        ("no HB1 non-stop solution (4r/π ≥ η²)", no_hb1),
        ("stick phases", stick),
    ] {
        assert_eq!(legend_count(&svg, label), (n > 0).then_some(n), "{label}");
        listed += n;
    }
    assert_eq!(
        listed, masked,
        "legend entries must cover every masked point"
    );
    for f in ["validation.png", "validation_mhb.svg", "validation_mhb.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// Mixed traffic: each class's lap quantities are drawn as markers of that class's colour (one
/// legend entry per class), never one line zigzagging between the classes; the contact panel
/// is there.
#[test]
fn metrics_separate_the_traffic_classes_and_show_the_contact() {
    let out = out_dir("metrics-classes");
    run_scenario(
        "gravel-road-random.json",
        &["study.vehicles=30", "study.snapshot_every=30"],
        &out,
    );
    let svg = std::fs::read_to_string(out.join("metrics.svg")).unwrap();
    for label in [
        "car dynamic load coefficient",
        "truck dynamic load coefficient",
        "car in contact (fraction of the lap)",
        "truck lift-off (fraction of the ring)",
        "contact [-]",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    // the passes.csv classes: as many markers of each class in the DLC panel as its passes
    let passes = std::fs::read_to_string(out.join("passes.csv")).unwrap();
    let trucks = passes.lines().filter(|l| l.contains(",truck,")).count();
    let cars = passes.lines().filter(|l| l.contains(",car,")).count();
    assert_eq!(cars + trucks, 30);
    assert!(trucks > 0 && cars > 0, "both classes drove");
    // the classes' colours (palette 1 and 2: red, blue) as filled dots
    let dots = |colour: &str| svg.matches(&format!("fill=\"{colour}\"")).count();
    assert!(
        dots("#C82828") >= 2 * cars,
        "car markers: {}",
        dots("#C82828")
    );
    assert!(
        dots("#285AC8") >= 2 * trucks,
        "truck markers: {}",
        dots("#285AC8")
    );
}
