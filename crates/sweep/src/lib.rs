//! Parameter sweeps: a sweep file names a base scenario and axes of field values; each case (one
//! combination) runs into its own folder `DIR/cases/<id>/`, named by a stable id of its
//! overrides, and `DIR/sweep.csv` tabulates them.
//!
//! Layout of a sweep folder: `sweep.json` (the sweep with its axes expanded: merge and Dask
//! workers read it), `cases/<id>/case.json` (the case's overrides, scenario and status) beside
//! the case's own outputs, `sweep.csv`, `sweep.svg`, `report.html`.
//!
//! A case whose `case.json` says `ok` for the same scenario tree is skipped, one that says
//! `running` (interrupted) is resumed (multipass from its checkpoint), anything else is run
//! afresh; so rerunning an interrupted sweep finishes the missing cases only. The table is built
//! from the folders alone, so it does not depend on `--jobs`, on shards or on who ran the cases.

pub mod backend;
pub mod cases;
pub use washboard_plan::detmath;
pub mod plot;
pub mod progress;
pub mod spec;
pub mod table;

pub use cases::{Case, Shard};
pub use progress::ProgressMode;
pub use spec::Sweep;

use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use table::{CaseRecord, Status};
use washboard_error::Error;
use washboard_outputs::output::write_atomic;
pub use washboard_outputs::runner::LoadOptions;
use washboard_scenario::Scenario;

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Cases run at once [default: the available cores].
    pub jobs: Option<usize>,
    /// Run only this shard's cases (and write no table: `merge` does, once all shards ran).
    pub shard: Option<Shard>,
    /// Progress display.
    pub progress: ProgressMode,
}

/// A validated sweep, ready to run: every case's scenario has been checked.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The sweep.
    pub sweep: Sweep,
    /// The sweep folder.
    pub dir: PathBuf,
    /// All cases, in sweep order.
    pub cases: Vec<Case>,
}

/// How one case ended in this run.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Already finished for the same scenario: nothing ran.
    Skipped,
    /// Ran and finished.
    Ok,
    /// Ran and failed: exit code and first error line (also in `case.json`).
    Failed(i32, String),
}

/// What a sweep run did.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The sweep folder.
    pub dir: PathBuf,
    /// Cases in the sweep.
    pub total: usize,
    /// Cases of this shard (all without a shard).
    pub selected: usize,
    /// Of those, already finished (skipped).
    pub skipped: usize,
    /// Of those, failed in this run.
    pub failed: usize,
    /// The table, when written (not by a shard).
    pub table: Option<Table>,
}

/// Validates every case of `sweep` (nothing is written): bad overrides exit 2 naming the sweep
/// field. `out` is the sweep folder [default `out/<sweep file stem>/`].
pub fn plan(sweep: Sweep, out: Option<&Path>) -> Result<Plan, Error> {
    let cases = cases::expand(&sweep)?;
    for case in &cases {
        validate(&sweep, case)?;
    }
    let dir = match out {
        Some(dir) => dir.to_path_buf(),
        None => {
            let stem = sweep
                .file
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("sweep");
            Path::new("out").join(stem)
        }
    };
    Ok(Plan { sweep, dir, cases })
}

fn validate(sweep: &Sweep, case: &Case) -> Result<Scenario, Error> {
    backend::load(case.tree.clone(), &sweep.origin, sweep.load).map_err(|e| match e {
        Error::Scenario { source, .. } => cases::attribute_error(sweep, case, &source),
        other => other,
    })
}

/// The sweep as `sweep.json` stores it: a sweep file with the base inline and every axis as
/// explicit values (so merge and workers on other machines see the same cases).
pub fn expanded_json(sweep: &Sweep) -> Value {
    json!({
        "base": sweep.base,
        "axes": sweep.axes.iter().map(|a| json!({ "path": a.path, "values": a.values })).collect::<Vec<_>>(),
        "combine": sweep.combine.name(),
        "columns": sweep.columns,
    })
}

/// Creates the sweep folder and writes `sweep.json` (the same bytes from every shard; left
/// alone when it already holds them, and a shard that lost a race to write them is fine).
///
/// **A folder holds one sweep.** The folder belongs to the sweep of its base scenario: another
/// sweep over another base scenario into the same folder is refused (exit 2, nothing written),
/// so two sweeps never mix their cases and tables; the shards, SLURM tasks and Dask workers of
/// one sweep (the same base) share it, each case locked by its run as any run folder. Changing
/// only the axes or columns of a sweep keeps the folder (cases already finished for the same
/// scenario are reused).
pub fn prepare(plan: &Plan) -> Result<(), Error> {
    let expanded = expanded_json(&plan.sweep);
    let text = serde_json::to_string_pretty(&expanded)?;
    let file = plan.dir.join("sweep.json");
    if let Some(held) = std::fs::read(&file)
        .ok()
        .and_then(|bytes| serde_json::from_slice::<Value>(&bytes).ok())
        && held.get("base") != Some(&expanded["base"])
    {
        return Err(Error::Scenario {
            file: plan.sweep.file.clone(),
            source: washboard_error::ScenarioError::new(
                "--out",
                format!(
                    "{} holds another sweep (its sweep.json has another base scenario): choose another --out, or remove that folder",
                    plan.dir.display()
                ),
            ),
        });
    }
    std::fs::create_dir_all(plan.dir.join("cases")).map_err(|e| Error::io(&plan.dir, e))?;
    let same = || std::fs::read(&file).is_ok_and(|bytes| bytes == text.as_bytes());
    if same() {
        return Ok(());
    }
    write_atomic(&file, text.as_bytes()).or_else(|e| if same() { Ok(()) } else { Err(e) })
}

/// Runs one case into `dir/cases/<id>/` unless it already finished for the same scenario. A
/// failure (or a panic) is recorded in `case.json` and returned, never propagated: the other
/// cases go on. `origin` is the base scenario's file and `options` which files the case may
/// name (see [`backend::load`]).
pub fn run_case(dir: &Path, case: &Case, origin: &Path, options: LoadOptions) -> Outcome {
    let folder = table::case_dir(dir, &case.id);
    let previous = table::read_record(dir, &case.id).filter(|r| r.scenario == case.tree);
    let resume = match previous.as_ref().map(|r| r.status) {
        Some(Status::Ok) if folder.join("summary.json").is_file() => return Outcome::Skipped,
        Some(Status::Running) => true,
        _ => false,
    };
    let mut record = CaseRecord {
        id: case.id.clone(),
        overrides: case.overrides.clone(),
        scenario: case.tree.clone(),
        status: Status::Running,
        exit_code: None,
        error: None,
    };
    let result = (|| {
        if !resume && folder.exists() {
            // Another scenario's or a failed run's files: start clean.
            std::fs::remove_dir_all(&folder).map_err(|e| Error::io(&folder, e))?;
        }
        std::fs::create_dir_all(&folder).map_err(|e| Error::io(&folder, e))?;
        table::write_record(dir, &record)?;
        let scenario = backend::load(case.tree.clone(), origin, options)?;
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            backend::run(&scenario, &folder, resume)
        })) {
            Ok(result) => result,
            Err(panic) => {
                let message = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown panic".into());
                Err(Error::Panicked(message))
            }
        }
    })();
    let (outcome, status) = match result {
        Ok(()) => (Outcome::Ok, Status::Ok),
        Err(e) => {
            let code = match &e {
                Error::Panicked(_) => 101,
                other => other.exit_code(),
            };
            let line = e.to_string().lines().next().unwrap_or_default().to_string();
            record.exit_code = Some(code);
            record.error = Some(line.clone());
            (Outcome::Failed(code, line), Status::Failed)
        }
    };
    record.status = status;
    if let Err(e) = table::write_record(dir, &record) {
        return Outcome::Failed(1, format!("cannot record the case: {e}"));
    }
    outcome
}

/// Runs the plan's cases (those of `options.shard`) on `options.jobs` threads; without a shard,
/// writes `sweep.csv` and `sweep.svg`.
pub fn run(plan: &Plan, options: &SweepOptions) -> Result<SweepReport, Error> {
    prepare(plan)?;
    let selected: Vec<&Case> = plan
        .cases
        .iter()
        .filter(|c| options.shard.is_none_or(|s| s.contains(c.index)))
        .collect();
    let jobs = options
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|source| Error::Threads { jobs, source })?;
    let outcomes: Vec<Outcome> =
        progress::with_progress(options.progress, selected.len(), |tracker| {
            pool.install(|| {
                selected
                    .par_iter()
                    .with_max_len(1)
                    .map(|case| {
                        let outcome =
                            run_case(&plan.dir, case, &plan.sweep.origin, plan.sweep.load);
                        tracker.finished(!matches!(outcome, Outcome::Failed(..)));
                        outcome
                    })
                    .collect()
            })
        });
    let table = match options.shard {
        Some(_) => None,
        None => Some(finish(&plan.dir, &plan.sweep, &plan.cases)?),
    };
    Ok(SweepReport {
        dir: plan.dir.clone(),
        total: plan.cases.len(),
        selected: selected.len(),
        skipped: outcomes.iter().filter(|o| **o == Outcome::Skipped).count(),
        failed: outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Failed(..)))
            .count(),
        table,
    })
}

/// What [`finish`] wrote.
#[derive(Debug, Clone)]
pub struct Table {
    /// `sweep.csv`.
    pub path: PathBuf,
    /// Cases that never finished (status `missing`).
    pub missing: usize,
    /// Requested columns found in no finished case's summary (a typo, or another study's field).
    pub warnings: Vec<String>,
    /// The first cell of a finished case whose summary lacks the requested column (left blank
    /// in the table): [`merge`] refuses such a table, naming the file and the column.
    /// (The case's `summary.json`, the column and why.)
    pub unreadable: Option<(PathBuf, washboard_error::ScenarioError)>,
}

/// Writes `sweep.csv` (and `sweep.svg` with `sweep.png` when there are columns) from the case
/// folders, then `report.html` (the table and the plot on one self-contained page).
pub fn finish(dir: &Path, sweep: &Sweep, cases: &[Case]) -> Result<Table, Error> {
    let rows = table::rows(dir, sweep, cases)?;
    let path = dir.join("sweep.csv");
    let csv = table::csv(sweep, &rows);
    write_atomic(&path, csv.as_bytes())?;
    let svg = plot::svg(sweep, &rows)?;
    if let Some(svg) = &svg {
        for file in washboard_outputs::output::svg_and_png("sweep", svg.clone())? {
            write_atomic(&dir.join(&file.name), &file.contents)?;
        }
    }
    let name = dir
        .file_name()
        .map_or_else(|| "sweep".into(), |n| n.to_string_lossy().into_owned());
    let page = washboard_outputs::report::sweep_page(&name, &csv, svg.as_deref());
    write_atomic(
        &dir.join(washboard_outputs::report::REPORT_FILE),
        page.as_bytes(),
    )?;
    let finished: Vec<&table::Row> = rows.iter().filter(|r| r.status == "ok").collect();
    let warnings = sweep
        .columns
        .iter()
        .enumerate()
        .filter(|(i, _)| !finished.is_empty() && finished.iter().all(|r| r.columns[*i].is_none()))
        .map(|(i, c)| {
            format!("columns[{i}]: `{c}` is in no finished case's summary (empty column)")
        })
        .collect();
    let unreadable = finished.iter().find_map(|r| {
        let i = r.columns.iter().position(Option::is_none)?;
        let file = table::case_dir(dir, &r.case.id).join("summary.json");
        let source = washboard_error::ScenarioError::new(
            format!("columns[{i}]"),
            format!(
                "`{}` is not in this finished case's summary (its cell in sweep.csv is blank)",
                sweep.columns[i]
            ),
        );
        Some((file, source))
    });
    Ok(Table {
        path,
        missing: rows.iter().filter(|r| r.status == "missing").count(),
        warnings,
        unreadable,
    })
}

/// Reads the sweep that `dir/sweep.json` describes (bad input names it).
pub fn load_expanded(dir: &Path) -> Result<(Sweep, Vec<Case>), Error> {
    let file = dir.join("sweep.json");
    let sweep = spec::load(&file)?;
    let cases = cases::expand(&sweep)?;
    Ok((sweep, cases))
}

/// `washboard merge DIR`: builds `sweep.csv` and `sweep.svg` from the case folders, whichever
/// machines wrote them. Returns the table and the number of cases; a requested column that a
/// finished case's summary lacks is an error naming that `summary.json` and `columns[i]` (exit
/// 2; the table is written, its cell blank).
pub fn merge(dir: &Path) -> Result<(Table, usize), Error> {
    let (sweep, cases) = load_expanded(dir)?;
    let mut table = finish(dir, &sweep, &cases)?;
    match table.unreadable.take() {
        Some((file, source)) => Err(Error::Scenario { file, source }),
        None => Ok((table, cases.len())),
    }
}
