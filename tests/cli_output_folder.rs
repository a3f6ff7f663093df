//! Output folders through the CLI: one run per folder (the lock), and a run replacing another
//! study's outputs.

use crate::cli::{TempDir, quarter_car, steady_car, text, washboard};
use serde_json::json;
use std::process::Command;

/// One run per folder: a folder whose lock names a live process is refused (exit 2, the pid
/// named, nothing changed); once that process is gone its lock is taken over, and a finished run
/// leaves no lock.
#[test]
fn a_held_output_folder_is_refused_and_a_stale_lock_taken_over() {
    let tmp = TempDir::new("lock");
    let file = tmp.scenario("ss.json", &steady_car());
    let out_dir = tmp.path().join("o");
    std::fs::create_dir_all(&out_dir).unwrap();
    let mut holder = Command::new("sleep").arg("60").spawn().unwrap();
    let lock = out_dir.join(".washboard.lock");
    // The place a lock records (host name, boot id, pid namespace): this test's, which the CLI
    // it starts shares; a lock is taken over only when its holder is gone from this place.
    let read = |p: &str| std::fs::read_to_string(p).unwrap().trim().to_string();
    let place = format!(
        "{} {} {}",
        read("/proc/sys/kernel/hostname"),
        read("/proc/sys/kernel/random/boot_id"),
        std::fs::read_link("/proc/self/ns/pid").unwrap().display()
    );
    std::fs::write(
        &lock,
        format!(
            "pid {}\nplace {place}\ncommand washboard run other.json\n",
            holder.id()
        ),
    )
    .unwrap();
    let args = [
        "run",
        &file.display().to_string(),
        "--out",
        &out_dir.display().to_string(),
    ];
    let out = washboard(tmp.path(), &args);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(&format!("pid {}", holder.id())), "{stderr}");
    assert!(!out_dir.join("summary.json").exists());
    holder.kill().unwrap();
    holder.wait().unwrap();
    let out = washboard(tmp.path(), &args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out_dir.join("summary.json").exists());
    assert!(!lock.exists(), "the lock is released");
}

/// A folder is complete only with every output in place: a run into a folder holding another
/// study's outputs (a multipass with its checkpoint) and a killed writer's temporary file
/// leaves exactly its own files, the summary among them.
#[test]
fn a_run_replaces_another_studys_outputs() {
    let tmp = TempDir::new("replace");
    let out_dir = tmp.path().join("o");
    let mut mp = quarter_car();
    mp["study"] = json!({ "type": "multipass", "vehicles": 2, "harmonics": 2 });
    mp["road"]["samples_per_wavelength"] = json!(32);
    let mp = tmp.scenario("mp.json", &mp);
    let ss = tmp.scenario("ss.json", &steady_car());
    let o = out_dir.display().to_string();
    let out = washboard(tmp.path(), &["run", &mp.display().to_string(), "--out", &o]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out_dir.join("checkpoint.json").exists());
    std::fs::write(out_dir.join("force.csv.99999.tmp"), b"trunc").unwrap();
    std::fs::write(out_dir.join("notes.txt"), b"mine").unwrap();
    let out = washboard(tmp.path(), &["run", &ss.display().to_string(), "--out", &o]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&out_dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "force.csv",
            "force.png",
            "force.svg",
            "notes.txt",
            "report.html",
            "summary.json"
        ]
    );
}
