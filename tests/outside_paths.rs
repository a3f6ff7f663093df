//! Files a scenario names must lie in its folder: a profile path outside the scenario file's
//! folder (by `..`, an absolute path or a link leading out) is refused by `check`, `run` and
//! `sweep` with exit 2 naming `road.profile.path`, unless `--allow-outside-paths` allows it; an
//! error about such a file's text echoes a short excerpt of it, never its content.

use super::cli::{TempDir, text, washboard};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// The shipped measured-profile scenario (one vehicle) with its profile at `path`.
fn measured(path: &str) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(root.join("measured-profile.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["road"]["profile"]["path"] = json!(path);
    v["study"]["vehicles"] = json!(1);
    v
}

/// The shipped profile copied to `dir/name`.
fn profile_in(dir: &Path, name: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let to = dir.join(name);
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(root.join("measured-profile.csv"), &to).unwrap();
    to
}

/// `washboard <args…> <file>` in `cwd`: exit code and stderr.
fn cli(cwd: &Path, args: &[&str]) -> (Option<i32>, String) {
    let out = washboard(cwd, args);
    (out.status.code(), text(&out.stderr))
}

#[test]
fn a_profile_outside_the_scenario_folder_is_refused_unless_allowed() {
    let tmp = TempDir::new("outside");
    let outside = profile_in(tmp.path(), "elsewhere/p.csv");
    profile_in(tmp.path(), "scen/inside/p.csv");
    let scen = tmp.path().join("scen");
    let out_dir = tmp.path().join("result");
    for path in ["../elsewhere/p.csv", outside.to_str().unwrap()] {
        let file = scen.join("s.json");
        std::fs::write(&file, measured(path).to_string()).unwrap();
        let f = file.to_str().unwrap();
        for args in [
            vec!["check", f],
            vec!["run", f, "--out", out_dir.to_str().unwrap()],
        ] {
            let (code, stderr) = cli(tmp.path(), &args);
            assert_eq!(code, Some(2), "{args:?}: {stderr}");
            assert!(stderr.contains("road.profile.path"), "{stderr}");
            assert!(stderr.contains("outside the scenario's folder"), "{stderr}");
            assert!(stderr.contains("--allow-outside-paths"), "{stderr}");
            assert!(!out_dir.exists(), "nothing written");
        }
        let (code, stderr) = cli(tmp.path(), &["check", f, "--allow-outside-paths"]);
        assert_eq!(code, Some(0), "allowed: {stderr}");
    }
    // A path below the scenario's folder needs no flag.
    let file = scen.join("ok.json");
    std::fs::write(&file, measured("inside/p.csv").to_string()).unwrap();
    let (code, stderr) = cli(tmp.path(), &["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
}

#[cfg(unix)]
#[test]
fn a_link_inside_the_folder_that_leads_out_is_refused() {
    let tmp = TempDir::new("outside-link");
    let outside = profile_in(tmp.path(), "elsewhere/p.csv");
    let scen = tmp.path().join("scen");
    std::fs::create_dir_all(&scen).unwrap();
    std::os::unix::fs::symlink(&outside, scen.join("p.csv")).unwrap();
    let file = scen.join("s.json");
    std::fs::write(&file, measured("p.csv").to_string()).unwrap();
    let (code, stderr) = cli(tmp.path(), &["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("road.profile.path") && stderr.contains("outside"),
        "{stderr}"
    );
}

#[test]
fn a_sweep_case_naming_a_profile_outside_is_refused_before_any_work() {
    let tmp = TempDir::new("outside-sweep");
    profile_in(tmp.path(), "elsewhere/p.csv");
    profile_in(tmp.path(), "scen/p.csv");
    let scen = tmp.path().join("scen");
    std::fs::write(scen.join("base.json"), measured("p.csv").to_string()).unwrap();
    let sweep = json!({ "base": "base.json",
        "axes": [{ "path": "road.profile.path", "values": ["p.csv", "../elsewhere/p.csv"] }] });
    let file = scen.join("sweep.json");
    std::fs::write(&file, sweep.to_string()).unwrap();
    let out_dir = tmp.path().join("sw");
    let (f, o) = (file.to_str().unwrap(), out_dir.to_str().unwrap());
    let (code, stderr) = cli(tmp.path(), &["sweep", f, "--out", o]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("road.profile.path") && stderr.contains("outside"),
        "{stderr}"
    );
    assert!(!out_dir.exists(), "nothing written before the refusal");
    let (code, stderr) = cli(
        tmp.path(),
        &["sweep", f, "--out", o, "--allow-outside-paths"],
    );
    assert_eq!(code, Some(0), "allowed: {stderr}");
}

#[test]
fn a_parse_error_echoes_a_short_excerpt_of_the_line_only() {
    let tmp = TempDir::new("excerpt");
    let secret = "s3cr3t".repeat(50);
    let rows = format!("x,u\n0,0\n0.1,0\n0.2,{secret}\n0.3,0\n");
    std::fs::write(tmp.path().join("p.csv"), rows).unwrap();
    let file = tmp.path().join("s.json");
    let mut v = measured("p.csv");
    v["road"]["profile"]["unit"] = json!("m");
    std::fs::write(&file, v.to_string()).unwrap();
    let (code, stderr) = cli(tmp.path(), &["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("p.csv:4:"),
        "names the file and line: {stderr}"
    );
    let echoed = stderr.matches("s3cr3t").count();
    assert!(
        (1..=80 / 6).contains(&echoed),
        "at most 80 characters of it: {stderr}"
    );
}
