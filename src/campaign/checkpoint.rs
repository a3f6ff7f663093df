//! Checkpoints of a campaign: written after every passage, atomically, at a cost that does not
//! grow with the number of passages, and checked field by field on `--resume`.
//!
//! Two files in the output folder:
//! - `checkpoint.json` (the state, replaced atomically after every passage): `format`,
//!   `identity` (the run identity without `study.vehicles`, see [`crate::plan::identity`]),
//!   `passes` (vehicles driven), `road` (the samples after the last passage, bit for bit) and
//!   `warm` (the warm start for the next vehicle);
//! - `checkpoint_rows.jsonl` (append-only): line 0 `{"row": ...}` the initial road's harmonics,
//!   line k `{"row": ..., "pass": ..., "metrics": ...}` the harmonics after vehicle k, its
//!   record and its metrics ([`super::metrics`]); each row holds per harmonic
//!   `[amplitude, phase, re, im]`.
//!
//! A passage appends one line and rewrites the state (O(N), not O(k·H)). The line is written
//! before the state that counts it, so after a kill the rows file holds at least `passes + 1`
//! lines; extra lines (a kill between the two) are dropped on resume. Resuming gives the result
//! bit for bit identical to an uninterrupted run.

use super::metrics::PassMetrics;
use super::{CampaignState, Observer, PassRecord};
use crate::error::{Error, ScenarioError};
use crate::output::write_atomic;
use crate::plan::MultipassPlan;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use washboard_passage::WarmStart;
use washboard_spectrum::{Harmonic, Tracker};

/// Name of the state file in the output folder.
pub const CHECKPOINT: &str = "checkpoint.json";
/// Name of the append-only rows file in the output folder.
pub const CHECKPOINT_ROWS: &str = "checkpoint_rows.jsonl";
/// Version of the checkpoint format.
pub const FORMAT: u32 = 3;

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    format: u32,
    identity: String,
    passes: usize,
    road: Vec<f64>,
    warm: Option<WarmStart>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RowLine {
    row: Vec<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pass: Option<PassRecord>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    metrics: Option<PassMetrics>,
    /// The road after this vehicle, on the `study.snapshot_every`-th ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    road: Option<Vec<f64>>,
}

fn to_row(harmonics: &[Harmonic]) -> Vec<[f64; 4]> {
    harmonics
        .iter()
        .map(|h| [h.amplitude, h.phase, h.coefficient.re, h.coefficient.im])
        .collect()
}

fn from_row(row: &[[f64; 4]]) -> Vec<Harmonic> {
    row.iter()
        .map(|&[amplitude, phase, re, im]| Harmonic {
            amplitude,
            phase,
            coefficient: Complex64::new(re, im),
        })
        .collect()
}

fn line(
    row: &[Harmonic],
    pass: Option<(&PassRecord, &PassMetrics)>,
    road: Option<&[f64]>,
) -> Result<String, Error> {
    let mut text = serde_json::to_string(&RowLine {
        row: to_row(row),
        pass: pass.map(|p| p.0.clone()),
        metrics: pass.map(|p| p.1.clone()),
        road: road.map(<[f64]>::to_vec),
    })?;
    text.push('\n');
    Ok(text)
}

/// A message to the writer thread.
struct Update {
    /// Lines to append to the rows file.
    lines: String,
    /// The new state file (its text).
    state: String,
}

/// Writes checkpoints on a thread of its own, so the pass loop does not wait for the disk.
/// When it falls behind, every line is appended and only the newest state is written.
pub struct CheckpointObserver {
    dir: PathBuf,
    identity: String,
    sender: Option<std::sync::mpsc::Sender<Update>>,
    handle: Option<std::thread::JoinHandle<Result<(), Error>>>,
    /// Whether this run has (re)written the rows file yet.
    rows_started: bool,
}

impl CheckpointObserver {
    /// Checkpoints of `plan`'s campaign in `dir` (which exists), fresh or resumed by [`load`].
    pub fn new(dir: &Path, plan: &MultipassPlan) -> Self {
        Self {
            dir: dir.to_path_buf(),
            identity: plan.resume_identity.clone(),
            sender: None,
            handle: None,
            rows_started: false,
        }
    }

    fn spawn(&mut self) {
        let (sender, receiver) = std::sync::mpsc::channel::<Update>();
        let rows = self.dir.join(CHECKPOINT_ROWS);
        let state = self.dir.join(CHECKPOINT);
        let handle = std::thread::spawn(move || -> Result<(), Error> {
            while let Ok(first) = receiver.recv() {
                let mut lines = first.lines;
                let mut newest = first.state;
                while let Ok(next) = receiver.try_recv() {
                    lines.push_str(&next.lines);
                    newest = next.state;
                }
                let mut file = std::fs::OpenOptions::new()
                    .append(true)
                    .open(&rows)
                    .map_err(|e| Error::io(&rows, e))?;
                file.write_all(lines.as_bytes())
                    .and_then(|()| file.flush())
                    .map_err(|e| Error::io(&rows, e))?;
                write_atomic(&state, newest.as_bytes())?;
            }
            Ok(())
        });
        self.sender = Some(sender);
        self.handle = Some(handle);
    }

    fn join(&mut self) -> Result<(), Error> {
        drop(self.sender.take());
        match self.handle.take().map(std::thread::JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(Error::CheckpointWriter("panicked")),
            None => Ok(()),
        }
    }

    fn state_text(&self, state: &CampaignState) -> Result<String, Error> {
        Ok(serde_json::to_string(&StateFile {
            format: FORMAT,
            identity: self.identity.clone(),
            passes: state.passes.len(),
            road: state.ring.snapshot(),
            warm: state.warm.clone(),
        })?)
    }

    /// Starts the rows file with exactly `rows` and their `passes` (a fresh campaign, or a
    /// resumed one whose file may hold lines its state does not count: rewritten once).
    fn start_rows(
        &self,
        rows: &[Vec<Harmonic>],
        passes: &[PassRecord],
        metrics: &[PassMetrics],
        snapshots: &[(usize, Vec<f64>)],
    ) -> Result<(), Error> {
        let mut text = String::new();
        for (k, row) in rows.iter().enumerate() {
            let pass = k.checked_sub(1).map(|i| (&passes[i], &metrics[i]));
            let road = snapshots
                .iter()
                .find(|(v, _)| *v == k)
                .map(|(_, u)| u.as_slice());
            text.push_str(&line(row, pass, road)?);
        }
        write_atomic(&self.dir.join(CHECKPOINT_ROWS), text.as_bytes())
    }
}

impl Observer for CheckpointObserver {
    fn started(&mut self, _done: usize, _total: usize) {
        self.spawn();
    }

    fn passed(&mut self, state: &CampaignState) -> Result<(), Error> {
        let k = state.passes.len();
        if !self.rows_started {
            // At the first passage of this run (a campaign that fails before it writes
            // nothing): the rows before it.
            self.rows_started = true;
            self.start_rows(
                &state.tracker.rows()[..k],
                &state.passes[..k - 1],
                &state.metrics[..k - 1],
                &state.snapshots,
            )?;
        }
        let last = state.passes.last().zip(state.metrics.last());
        let road = state
            .snapshots
            .last()
            .filter(|(v, _)| *v == k)
            .map(|(_, u)| u.as_slice());
        let update = Update {
            lines: line(&state.tracker.rows()[k], last, road)?,
            state: self.state_text(state)?,
        };
        let sent = self.sender.as_ref().is_some_and(|s| s.send(update).is_ok());
        if sent {
            return Ok(());
        }
        match self.join() {
            Err(e) => Err(e),
            Ok(()) => Err(Error::CheckpointWriter("stopped")),
        }
    }

    fn finished(&mut self) -> Result<(), Error> {
        self.join()
    }
}

/// Loads and checks the checkpoint in `dir` against `plan`. Everything that does not fit —
/// no checkpoint, one that does not parse, another scenario, a field of the wrong size or a
/// non-finite value — is bad input (exit 2) naming the checkpoint file and the field.
pub fn load(dir: &Path, plan: &MultipassPlan) -> Result<CampaignState, Error> {
    let path = dir.join(CHECKPOINT);
    let refuse = |file: &Path, field: &str, message: String| Error::Scenario {
        file: file.to_path_buf(),
        source: ScenarioError::new(format!("--resume: {field}").trim_end_matches(": "), message),
    };
    if !path.exists() {
        return Err(refuse(
            &path,
            "",
            format!(
                "no checkpoint in {}: nothing to resume (run without --resume to start afresh)",
                dir.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let state: StateFile = serde_json::from_str(&text)
        .map_err(|e| refuse(&path, "", format!("not a checkpoint: {e}")))?;
    if state.format != FORMAT {
        return Err(refuse(
            &path,
            "format",
            format!("format {} is not this release's {FORMAT}", state.format),
        ));
    }
    if state.identity != plan.resume_identity {
        return Err(refuse(
            &path,
            "identity",
            "the checkpoint belongs to another scenario (only study.vehicles may change on --resume)".into(),
        ));
    }
    if state.passes > plan.vehicles {
        return Err(refuse(
            &path,
            "passes",
            format!(
                "the checkpoint holds {} passages, more than study.vehicles = {}",
                state.passes, plan.vehicles
            ),
        ));
    }
    let n = plan.ring.len();
    if state.road.len() != n {
        return Err(refuse(
            &path,
            "road",
            format!("holds {} samples, the ring has {n}", state.road.len()),
        ));
    }
    if let Some(i) = state.road.iter().position(|u| !u.is_finite()) {
        return Err(refuse(&path, "road", format!("sample {i} is not finite")));
    }
    match (&state.warm, state.passes) {
        (None, 0) => {}
        (None, _) => {
            return Err(refuse(
                &path,
                "warm",
                "missing after a finished passage".into(),
            ));
        }
        (Some(_), 0) => {
            return Err(refuse(&path, "warm", "present before any passage".into()));
        }
        (Some(w), _) => plan
            .passage
            .accepts(w)
            .map_err(|m| refuse(&path, "warm", m))?,
    }
    let rows_path = dir.join(CHECKPOINT_ROWS);
    let rows_text = std::fs::read_to_string(&rows_path)
        .map_err(|e| refuse(&rows_path, "", format!("cannot read: {e}")))?;
    let mut tracker = Tracker::new(plan.harmonics);
    let mut passes = Vec::with_capacity(state.passes);
    let mut metrics = Vec::with_capacity(state.passes);
    let mut snapshots = Vec::new();
    let mut lines = rows_text.lines();
    for k in 0..=state.passes {
        let field = format!("line {}", k + 1);
        let text = lines.next().ok_or_else(|| {
            refuse(
                &rows_path,
                &field,
                format!(
                    "missing: the state counts {} passages, so {} lines are needed",
                    state.passes,
                    state.passes + 1
                ),
            )
        })?;
        let parsed: RowLine = serde_json::from_str(text)
            .map_err(|e| refuse(&rows_path, &field, format!("not a checkpoint row: {e}")))?;
        if parsed.row.len() != plan.harmonics {
            return Err(refuse(
                &rows_path,
                &format!("{field}.row"),
                format!(
                    "holds {} harmonics, study.harmonics = {}",
                    parsed.row.len(),
                    plan.harmonics
                ),
            ));
        }
        if parsed.row.iter().flatten().any(|v| !v.is_finite()) {
            return Err(refuse(
                &rows_path,
                &format!("{field}.row"),
                "a value is not finite".into(),
            ));
        }
        let snapshot_due = k > 0 && plan.snapshot_every.is_some_and(|every| k % every == 0);
        match (snapshot_due, parsed.road) {
            (false, None) => {}
            (true, Some(road)) if road.len() == n && road.iter().all(|u| u.is_finite()) => {
                snapshots.push((k, road));
            }
            (true, _) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.road"),
                    format!("a snapshot of {n} finite samples is due after vehicle {k}"),
                ));
            }
            (false, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.road"),
                    "no snapshot is due here".into(),
                ));
            }
        }
        match (k, parsed.metrics) {
            (0, None) => {}
            (0, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    "line 1.metrics",
                    "the initial row has no passage".into(),
                ));
            }
            (_, None) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.metrics"),
                    "missing".into(),
                ));
            }
            (_, Some(m)) => metrics.push(m),
        }
        match (k, parsed.pass) {
            (0, None) => {
                if from_row(&parsed.row) != plan.initial {
                    return Err(refuse(
                        &rows_path,
                        "line 1.row",
                        "is not the harmonics of this scenario's initial road".into(),
                    ));
                }
            }
            (0, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    "line 1.pass",
                    "the initial row has no passage".into(),
                ));
            }
            (_, None) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.pass"),
                    "missing".into(),
                ));
            }
            (_, Some(p)) => {
                if p.vehicle != k {
                    return Err(refuse(
                        &rows_path,
                        &format!("{field}.pass.vehicle"),
                        format!("is {}, expected {k}", p.vehicle),
                    ));
                }
                passes.push(p);
            }
        }
        tracker.push(from_row(&parsed.row))?;
    }
    let mut ring = plan.ring.clone();
    ring.samples_mut().copy_from_slice(&state.road);
    Ok(CampaignState {
        ring,
        tracker,
        warm: state.warm,
        passes,
        metrics,
        snapshots,
    })
}
