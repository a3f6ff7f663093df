//! Writing results: every file goes to a temporary name first and is renamed into place, so a
//! crash never leaves a half-written `summary.json` or table behind.
//!
//! An output folder is used by one run at a time ([`OutputDir`]): the run holds an exclusive
//! lock file in it, removes the temporary files a killed run left behind, and writes its
//! outputs with [`OutputDir::write_outputs`]: the previous `summary.json` is removed first, the
//! files of other studies are removed, and `summary.json` is written last — **a folder holding a
//! `summary.json` is complete and from one run**.

use crate::lock::take_lock;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use washboard_error::Error;

/// One output file of a study: its name inside the output folder and its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputFile {
    /// File name, e.g. `map.csv`.
    pub name: String,
    /// Contents.
    pub contents: Vec<u8>,
}

impl OutputFile {
    /// A file from text.
    pub fn text(name: impl Into<String>, contents: String) -> Self {
        Self {
            name: name.into(),
            contents: contents.into_bytes(),
        }
    }
}

/// A plot's two output files: `<stem>.svg` and the same picture as `<stem>.png`.
pub fn svg_and_png(stem: &str, svg: String) -> Result<[OutputFile; 2], Error> {
    let png = washboard_plot::png::svg_to_png(&svg)?;
    Ok([
        OutputFile::text(format!("{stem}.svg"), svg),
        OutputFile {
            name: format!("{stem}.png"),
            contents: png,
        },
    ])
}

/// Suffix of the temporary files of [`write_atomic`]: `<name>.<pid>.tmp`.
pub const TMP_SUFFIX: &str = ".tmp";

/// Writes `contents` to `path` atomically: a sibling temporary file `<name>.<pid>.tmp`, then a
/// rename. The temporary file is removed whenever the write or the rename fails (a full disk
/// leaves nothing behind); one left by a killed process is removed by the next
/// [`OutputDir::open`] of that folder.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    write_atomic_with(path, |file| file.write_all(contents))
}

/// [`write_atomic`] with the bytes produced by `write` into the temporary file.
fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), Error> {
    let tmp: PathBuf = {
        let mut name = path.file_name().unwrap_or_default().to_os_string();
        name.push(format!(".{}{TMP_SUFFIX}", std::process::id()));
        path.with_file_name(name)
    };
    // A temporary of this name left behind (a killed run of the same pid, or one planted as a
    // symbolic link to another file) is removed, never followed: `remove_file` unlinks the
    // link itself, and `create_new` refuses to open anything that exists (a link included,
    // dangling or not), so the bytes go into a fresh regular file or nowhere.
    match std::fs::symlink_metadata(&tmp) {
        Ok(meta) if !meta.is_dir() => {
            std::fs::remove_file(&tmp).map_err(|e| Error::io(&tmp, e))?;
        }
        _ => {}
    }
    let written = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .and_then(|mut file| {
            write(&mut file)?;
            file.flush()
        });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(&tmp, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Name of the lock file inside an output folder.
pub const LOCK_FILE: &str = ".washboard.lock";

/// Name of the file that marks a folder complete; written last.
pub const SUMMARY_FILE: &str = "summary.json";

/// Every file name any study writes into its output folder (besides [`SUMMARY_FILE`]). A run
/// removes those of this list that it does not write itself, so that a folder never mixes the
/// outputs of two studies; files not in this list are never touched.
pub const STUDY_FILES: &[&str] = &[
    "map.csv",
    "map.svg",
    "map.png",
    "force.csv",
    "force.svg",
    "force.png",
    "validation.csv",
    "validation.svg",
    "validation.png",
    "validation_mhb.svg",
    "validation_mhb.png",
    "cascade.csv",
    "cascade.svg",
    "cascade.png",
    "road_final.csv",
    "passes.csv",
    "metrics.svg",
    "metrics.png",
    "spectrum.csv",
    "spectrum.svg",
    "spectrum.png",
    "roads.csv",
    "stability.csv",
    "stability.svg",
    "stability.png",
    crate::report::REPORT_FILE,
    crate::studies::road_crg::FINAL,
    crate::checkpoint::CHECKPOINT,
    crate::checkpoint::CHECKPOINT_ROWS,
];

/// Numbered output files (`<prefix><digits><suffix>`, e.g. the road snapshots
/// `road_000500.crg`): stale ones — those this run does not write — are removed like the
/// [`STUDY_FILES`]; files that do not match exactly are never touched.
pub const NUMBERED_STUDY_FILES: &[(&str, &str)] = &[(
    crate::studies::road_crg::SNAPSHOT_PREFIX,
    crate::studies::road_crg::SNAPSHOT_SUFFIX,
)];

/// True when `name` is `<prefix><one or more digits><suffix>` for one of
/// [`NUMBERED_STUDY_FILES`].
pub fn is_numbered_study_file(name: &str) -> bool {
    NUMBERED_STUDY_FILES.iter().any(|(prefix, suffix)| {
        name.strip_prefix(prefix)
            .and_then(|rest| rest.strip_suffix(suffix))
            .is_some_and(|digits| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// Files a study writes into the folder itself while it runs (not through
/// [`OutputDir::write_outputs`]): kept when the outputs are written.
pub fn written_during_run(study_kind: &str) -> &'static [&'static str] {
    match study_kind {
        "multipass" => &[
            crate::checkpoint::CHECKPOINT,
            crate::checkpoint::CHECKPOINT_ROWS,
        ],
        _ => &[],
    }
}

/// An output folder held by this run: created if needed, locked against other runs, cleared of
/// stale temporary files. The lock is released when the value is dropped.
///
/// **The lock.** [`LOCK_FILE`] is created with `create_new` (atomic on local file systems) and
/// holds the process id, its place (host name, boot id and pid namespace: see [`place`]), the
/// command line and the start time (Unix seconds). A second run into the same folder fails with
/// [`Error::OutputInUse`] (exit code 2) naming that run. A lock is taken over only when its
/// holder is proven gone: recorded at this process's place, and its pid absent from `/proc`. A
/// lock from another host of a shared file system, another boot or another container (or with
/// no place) is never taken over (delete the file by hand once you know that run is dead). Two runs taking over the same stale lock at the same instant are told apart by
/// `create_new`: one of them gets the folder, the other exits 2.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    lock: PathBuf,
    created: bool,
}

impl OutputDir {
    /// Creates (if needed) and locks `dir`, then removes the temporary files (`*.<pid>.tmp`)
    /// that a killed run left there.
    ///
    /// Errors: [`Error::OutputInUse`] while another live run holds the folder, [`Error::Io`].
    pub fn open(dir: &Path) -> Result<Self, Error> {
        let created = !dir.exists();
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let lock = dir.join(LOCK_FILE);
        let held = Self {
            dir: dir.to_path_buf(),
            lock: lock.clone(),
            created,
        };
        match take_lock(&lock) {
            Ok(()) => {}
            Err(e) => {
                // Not ours: leave the lock alone, remove only a folder this call created.
                std::mem::forget(held);
                if created {
                    let _ = std::fs::remove_dir(dir);
                }
                return Err(e);
            }
        }
        held.remove_stale_temporaries()?;
        Ok(held)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Removes `<name>.<digits>.tmp` entries of any type but a folder (the pattern of
    /// [`write_atomic`]; links are unlinked, not followed); the lock guarantees that no live
    /// writer owns one.
    fn remove_stale_temporaries(&self) -> Result<(), Error> {
        let entries = std::fs::read_dir(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(name) = name.to_str() else { continue };
            let Some(stem) = name.strip_suffix(TMP_SUFFIX) else {
                continue;
            };
            let is_ours = stem
                .rsplit_once('.')
                .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()));
            // any file type but a folder: a stale temporary may be a symbolic link (removing
            // a link never touches its target)
            if is_ours && entry.file_type().is_ok_and(|t| !t.is_dir()) {
                std::fs::remove_file(entry.path()).map_err(|e| Error::io(entry.path(), e))?;
            }
        }
        Ok(())
    }

    /// Writes a finished study's outputs: removes the previous [`SUMMARY_FILE`] first (from
    /// here on the folder reads as incomplete), removes the [`STUDY_FILES`] that this study does
    /// not write (stale outputs of another study), writes `files` atomically, and
    /// `summary_json` last.
    pub fn write_outputs(
        &self,
        study_kind: &str,
        files: &[OutputFile],
        summary_json: &[u8],
    ) -> Result<(), Error> {
        let summary = self.dir.join(SUMMARY_FILE);
        remove_if_present(&summary)?;
        let kept = written_during_run(study_kind);
        for &stale in STUDY_FILES {
            if !kept.contains(&stale) && !files.iter().any(|f| f.name == stale) {
                remove_if_present(&self.dir.join(stale))?;
            }
        }
        let entries = std::fs::read_dir(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(name) = name.to_str() else { continue };
            if is_numbered_study_file(name)
                && !files.iter().any(|f| f.name == name)
                && entry.file_type().is_ok_and(|t| t.is_file())
            {
                remove_if_present(&entry.path())?;
            }
        }
        for file in files {
            write_atomic(&self.dir.join(&file.name), &file.contents)?;
        }
        write_atomic(&summary, summary_json)
    }

    /// Gives the folder up after a failed run: releases the lock and removes the folder if this
    /// run created it and nothing else is in it (a long run's checkpoint is kept).
    pub fn abandon(self) {
        let (dir, created) = (self.dir.clone(), self.created);
        drop(self);
        if created {
            let _ = std::fs::remove_dir(&dir);
        }
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.lock);
    }
}

fn remove_if_present(path: &Path) -> Result<(), Error> {
    match std::fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(Error::io(path, e)),
    }
}

/// Appends `v` in its shortest text that reads back exactly; scientific outside [1e-4, 1e15) so
/// tiny and huge values stay short (Display never uses an exponent).
pub fn write_number(out: &mut String, v: f64) {
    let magnitude = v.abs();
    if magnitude == 0.0 || (1e-4..1e15).contains(&magnitude) || !v.is_finite() {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

/// A CSV table: a header row and numeric rows, written with full round-trip precision.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    /// An empty table with these column names.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    ///
    /// # Panics
    /// When the row's length differs from the header's (a programming error).
    pub fn push(&mut self, row: Vec<f64>) {
        assert_eq!(
            row.len(),
            self.header.len(),
            "CSV row length must match the header"
        );
        self.rows.push(row);
    }

    /// The table as CSV text; every f64 is written in its shortest form that reads back exactly.
    pub fn to_text(&self) -> String {
        let mut out = self.header.join(",");
        out.push('\n');
        for row in &self.rows {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_number(&mut out, *v);
            }
            out.push('\n');
        }
        out
    }

    /// The table as an output file.
    pub fn into_file(self, name: &str) -> OutputFile {
        OutputFile::text(name, self.to_text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lock::{lock_pid, lock_place, place};

    #[test]
    fn csv_round_trips_floats_exactly() {
        let mut csv = Csv::new(["x", "u"]);
        let x = 0.1 + 0.2;
        csv.push(vec![x, -1e-300]);
        let text = csv.to_text();
        let line = text.lines().nth(1).unwrap();
        let parsed: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(parsed, vec![x, -1e-300]);
    }

    fn fresh_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "washboard-out-{tag}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut n: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    }

    /// A write that fails half-way (a full disk) leaves neither the temporary file nor a
    /// target behind.
    #[test]
    fn a_failed_write_removes_its_temporary() {
        let dir = fresh_dir("failwrite");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("map.csv");
        let err = write_atomic_with(&path, |f| {
            f.write_all(b"half a tab")?;
            Err(std::io::Error::other("no space left on device"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("no space left"), "{err}");
        assert!(names(&dir).is_empty(), "{:?}", names(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The next run removes the temporaries a killed run left, and nothing else.
    #[test]
    fn opening_a_folder_removes_stale_temporaries_only() {
        let dir = fresh_dir("stale");
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["summary.json.4242.tmp", "notes.tmp", "keep.csv"] {
            std::fs::write(dir.join(name), b"x").unwrap();
        }
        let out = OutputDir::open(&dir).unwrap();
        assert_eq!(names(&dir), vec![LOCK_FILE, "keep.csv", "notes.tmp"]);
        drop(out);
        assert_eq!(names(&dir), vec!["keep.csv", "notes.tmp"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// One run per folder: a live holder (this process) makes the second open fail with the
    /// holder named; a lock of a dead process of this place is taken over, one from another
    /// place (host, boot, pid namespace) or without a place never.
    #[test]
    fn a_folder_is_locked_and_a_stale_lock_is_taken_over() {
        let dir = fresh_dir("lock");
        let first = OutputDir::open(&dir).unwrap();
        let err = OutputDir::open(&dir).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        let text = err.to_string();
        assert!(
            text.contains(&format!("pid {}", std::process::id())),
            "{text}"
        );
        drop(first);
        // A process that has exited: its pid is free (reuse within the test is negligible).
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let here = place().expect("Linux: /proc tells the place");
        // The same dead pid on another host (or boot, or container) proves nothing: refused.
        for elsewhere in [String::from("other-host 0 pid:[1]"), String::new()] {
            let text = if elsewhere.is_empty() {
                format!("pid {dead}\ncommand an older washboard without a place\n")
            } else {
                format!("pid {dead}\nplace {elsewhere}\ncommand elsewhere\n")
            };
            std::fs::write(dir.join(LOCK_FILE), &text).unwrap();
            let err = OutputDir::open(&dir).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{text}");
            assert_eq!(std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap(), text);
        }
        std::fs::write(
            dir.join(LOCK_FILE),
            format!("pid {dead}\nplace {here}\ncommand killed\n"),
        )
        .unwrap();
        let taken = OutputDir::open(&dir).unwrap();
        let now = std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap();
        assert_eq!(lock_pid(&now), Some(std::process::id()));
        assert_eq!(lock_place(&now), Some(here.as_str()));
        drop(taken);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Outputs: the previous summary goes first, another study's files are removed, the
    /// summary is written last; unknown files stay.
    #[test]
    fn writing_outputs_replaces_another_studys_folder() {
        let dir = fresh_dir("outputs");
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["summary.json", "cascade.csv", "checkpoint.json", "mine.txt"] {
            std::fs::write(dir.join(name), b"old").unwrap();
        }
        let out = OutputDir::open(&dir).unwrap();
        let files = vec![OutputFile::text("map.csv", "x\n".into())];
        out.write_outputs("map", &files, b"{}").unwrap();
        drop(out);
        assert_eq!(names(&dir), vec!["map.csv", "mine.txt", "summary.json"]);
        assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), b"{}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("washboard-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("summary.json");
        write_atomic(&path, b"{}").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"{}");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A temporary planted as a symbolic link to another file is removed, not followed: the
    /// write lands in the output file and the link's target keeps its bytes.
    #[cfg(unix)]
    #[test]
    fn a_planted_temporary_link_is_never_followed() {
        let dir = std::env::temp_dir().join(format!("washboard-tmp-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("precious.txt");
        std::fs::write(&target, b"keep me").unwrap();
        let out = dir.join("summary.json");
        let tmp = dir.join(format!("summary.json.{}{TMP_SUFFIX}", std::process::id()));
        std::os::unix::fs::symlink(&target, &tmp).unwrap();
        write_atomic(&out, b"{}").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"keep me");
        assert_eq!(std::fs::read(&out).unwrap(), b"{}");
        assert!(std::fs::symlink_metadata(&tmp).is_err(), "the link is gone");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
