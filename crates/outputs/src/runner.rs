//! Loading a scenario file (with `--set` overrides) and running it into an output folder.

use crate::output::{OutputDir, OutputFile};
use crate::studies::{self, Compute, StudyResult};
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;
use washboard_error::{Error, ScenarioError};
use washboard_plan::{Plan, PlanOptions, StudyPlan};
use washboard_scenario::{self as scenario, ProfileSpec, Scenario};

/// How a scenario is loaded: which files it may name.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Accept profile paths outside the scenario file's folder (`--allow-outside-paths`);
    /// refused by default (see [`crate::paths`]).
    pub allow_outside_paths: bool,
}

/// Reads, overrides and validates a scenario file. Relative profile paths are resolved against
/// the scenario file's folder; paths outside it are refused ([`load_with`] can allow them).
pub fn load(path: &Path, overrides: &[String]) -> Result<Scenario, Error> {
    load_with(path, overrides, LoadOptions::default())
}

/// [`load`] with explicit [`LoadOptions`].
pub fn load_with(
    path: &Path,
    overrides: &[String],
    options: LoadOptions,
) -> Result<Scenario, Error> {
    let bad = |source: ScenarioError| Error::Scenario {
        file: path.to_path_buf(),
        source,
    };
    let text = crate::paths::read_input(path).map_err(|e| {
        bad(ScenarioError::new(
            "",
            format!("cannot read the scenario file: {e}"),
        ))
    })?;
    // Parsed strictly and with path tracking: a duplicate key, or a number JSON cannot hold
    // (`1e999` overflows f64), names its field and line; trailing characters are rejected.
    let tree: Value = washboard_scenario::json::parse(&text).map_err(|e| {
        bad(ScenarioError::new(
            e.path,
            format!("not valid JSON: {}", e.message),
        ))
    })?;
    load_value_with(tree, path, overrides, options)
}

/// Overrides and validates a scenario given as a JSON tree. `origin` is the file it came from
/// (or stands for): errors name it, its stem is the default `name`, and its folder resolves
/// relative profile paths; a profile outside that folder is refused ([`load_value_with`] can
/// allow it).
pub fn load_value(tree: Value, origin: &Path, overrides: &[String]) -> Result<Scenario, Error> {
    load_value_with(tree, origin, overrides, LoadOptions::default())
}

/// [`load_value`] with explicit [`LoadOptions`].
pub fn load_value_with(
    mut tree: Value,
    origin: &Path,
    overrides: &[String],
    options: LoadOptions,
) -> Result<Scenario, Error> {
    let path = origin;
    let bad = |source: ScenarioError| Error::Scenario {
        file: path.to_path_buf(),
        source,
    };
    for assignment in overrides {
        scenario::apply_override(&mut tree, assignment).map_err(bad)?;
    }
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario");
    let mut scenario = scenario::from_value(tree, stem).map_err(bad)?;
    if let ProfileSpec::File { path: profile, .. } = &mut scenario.road.profile
        && profile.is_relative()
        && let Some(folder) = path.parent()
    {
        *profile = folder.join(&*profile);
    }
    if let ProfileSpec::File { path: profile, .. } = &scenario.road.profile
        && !options.allow_outside_paths
        && let Some(message) =
            crate::paths::outside(profile, path.parent().unwrap_or(Path::new("")))
    {
        return Err(bad(ScenarioError::new("road.profile.path", message)));
    }
    if let ProfileSpec::File { path: profile, .. } = &scenario.road.profile {
        // Checked here so that `check` rejects it too; read (and checked again) by the study.
        washboard_road::io::check_profile_file(profile)
            .map_err(|e| bad(ScenarioError::new("road.profile.path", e.to_string())))?;
    }
    washboard_scenario::ignored::check_overrides(&scenario, overrides).map_err(bad)?;
    Ok(scenario)
}

/// How to run a scenario.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder (default `out/<name>/`).
    pub out: Option<PathBuf>,
    /// Continue a multipass run from its checkpoint.
    pub resume: bool,
    /// Show a progress bar.
    pub progress: bool,
    /// Run even where the plan's cost estimate exceeds its limit (`--force`).
    pub force: bool,
}

/// What a finished run wrote.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The output folder.
    pub out_dir: PathBuf,
    /// The full `summary.json` contents.
    pub summary: Value,
    /// Warnings (also in the summary).
    pub warnings: Vec<String>,
}

/// The summary's common fields and the study's own (written in the documented order by
/// [`crate::summary_json`]).
fn summary(
    scenario: &Scenario,
    elapsed_s: f64,
    fields: Map<String, Value>,
    warnings: &[String],
) -> Value {
    let mut map = Map::new();
    map.insert("study".into(), scenario.study.kind().into());
    map.insert("name".into(), scenario.name.clone().into());
    if let Some(d) = &scenario.description {
        map.insert("description".into(), d.clone().into());
    }
    map.insert(
        "groups".into(),
        washboard_scenario::groups::dimensionless_groups(scenario),
    );
    map.insert("elapsed_s".into(), elapsed_s.into());
    // A study that cannot stop early or fail part-way has completed when it has a summary.
    map.insert("status".into(), "completed".into());
    map.extend(fields);
    map.insert(
        "warnings".into(),
        warnings.iter().cloned().map(Value::from).collect(),
    );
    Value::Object(map)
}

/// The plan of a validated scenario (what `washboard check` builds): everything `run` would
/// reject is rejected here, as bad input (exit 2).
pub fn plan(scenario: &Scenario, force: bool) -> Result<Plan, Error> {
    Plan::with_options(scenario, PlanOptions { force })
}

/// Runs a validated scenario and writes its outputs (the CLI's path: plan, compute with
/// checkpoints in the output folder, then write) into a folder held by this run alone
/// ([`OutputDir`]: a lock, stale temporaries removed, the previous `summary.json` removed before
/// and the new one written after every other file). A folder this run created is removed
/// again if the run fails before writing anything.
pub fn run(scenario: &Scenario, options: &RunOptions) -> Result<RunReport, Error> {
    // Planned before anything is written: bad input leaves no folder behind.
    let plan = plan(scenario, options.force)?;
    let out_dir = options
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scenario.name));
    let folder = OutputDir::open(&out_dir)?;
    let how = Compute {
        progress: options.progress,
        checkpoint_dir: Some(out_dir.clone()),
        resume: options.resume && matches!(plan.study, StudyPlan::Multipass(_)),
    };
    let start = Instant::now();
    let result = match studies::compute_keeping(&plan, &how) {
        Ok(result) => result,
        Err(failure) => {
            let studies::Failure { error, partial } = *failure;
            match partial {
                // A failed run keeps what it computed: every table and plot of the vehicles
                // done, and a summary with `"status": "failed"`; the checkpoint stays for
                // `--resume`. The run's error is what the caller gets (exit code 1), also if
                // writing fails.
                Some(partial) => {
                    let _ = write_into(scenario, &partial, &folder, start.elapsed().as_secs_f64());
                }
                // Only removes an empty folder: checkpoints of a long run are kept.
                None => folder.abandon(),
            }
            return Err(error);
        }
    };
    write_into(scenario, &result, &folder, start.elapsed().as_secs_f64())
}

/// Writes a computed result into `out_dir` (created if needed, locked while writing): the
/// study's files first, `summary.json` last, each atomically; `elapsed_s` [s] goes into the
/// summary.
pub fn write(
    scenario: &Scenario,
    result: &StudyResult,
    out_dir: &Path,
    elapsed_s: f64,
) -> Result<RunReport, Error> {
    let folder = OutputDir::open(out_dir)?;
    write_into(scenario, result, &folder, elapsed_s)
}

/// A computed result as its output folder holds it, made in memory: the summary, every file
/// (the report page included; `summary.json` is [`crate::summary_json::to_text`] of `summary`)
/// and the warnings.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The full `summary.json` contents.
    pub summary: Value,
    /// The study's files and `report.html`, in writing order.
    pub files: Vec<OutputFile>,
    /// Warnings (also in the summary).
    pub warnings: Vec<String>,
}

/// Makes what [`write`] writes, without touching the disk; `elapsed_s` [s] goes into the
/// summary. The library's in-memory path (`washboard::run`, the Python package without `out`)
/// and the CLI's folder get the same bytes from it.
pub fn render(
    scenario: &Scenario,
    result: &StudyResult,
    elapsed_s: f64,
) -> Result<Rendered, Error> {
    let output = result.outputs(scenario)?;
    // Fields the study ignores come first (washboard_scenario::ignored), then the study's own warnings.
    let mut warnings = washboard_scenario::ignored::warnings(scenario);
    warnings.extend(output.warnings);
    let summary = summary(scenario, elapsed_s, output.summary, &warnings);
    let mut files = output.files;
    let page = crate::report::run_page(
        &summary,
        &files,
        &washboard_plan::identity::canonical(scenario, None),
    );
    files.push(OutputFile::text(crate::report::REPORT_FILE, page));
    Ok(Rendered {
        summary,
        files,
        warnings,
    })
}

fn write_into(
    scenario: &Scenario,
    result: &StudyResult,
    folder: &OutputDir,
    elapsed_s: f64,
) -> Result<RunReport, Error> {
    let Rendered {
        summary,
        files,
        warnings,
    } = render(scenario, result, elapsed_s)?;
    let text = crate::summary_json::to_text(&summary);
    folder.write_outputs(scenario.study.kind(), &files, text.as_bytes())?;
    Ok(RunReport {
        out_dir: folder.path().to_path_buf(),
        summary,
        warnings,
    })
}
