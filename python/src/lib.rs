//! `washboard._native`: the Rust side of the Python package. Scenarios and results cross the
//! boundary as JSON text (parsed by Python's `json`, which reads every float back exactly), the
//! final road as NumPy arrays; the Python layer (`washboard/__init__.py`) builds the result
//! objects. Every study runs with the GIL released.

use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use washboard::Error;
use washboard::scenario::Scenario;
use washboard::sweep::{self, Case, Outcome, ProgressMode, Shard, SweepOptions};

create_exception!(
    washboard,
    ScenarioError,
    PyValueError,
    "A bad scenario or sweep (the CLI's exit code 2): the message names the file and the field path, as the CLI prints it; `.path` is the field path alone."
);
create_exception!(
    washboard,
    RunError,
    PyRuntimeError,
    "A study that failed while running (the CLI's exit code 1): solver failure, no steady state, an unwritable folder."
);

/// The Python exception for a library error.
fn to_py(py: Python<'_>, e: Error) -> PyErr {
    match &e {
        Error::Scenario { source, .. } => {
            let err = ScenarioError::new_err(e.to_string());
            let _ = err.value(py).setattr("path", source.path.clone());
            err
        }
        _ => RunError::new_err(e.to_string()),
    }
}

/// The label a scenario given as JSON text carries in errors, and its default name.
const INLINE: &str = "scenario";

/// Reads a scenario: `source` is a file path when `is_file`, else JSON text (relative profile
/// paths then resolve against the working folder). `overrides` are `PATH=VALUE` as for `--set`;
/// `allow_outside` accepts profile paths outside the scenario's folder (`--allow-outside-paths`).
fn load(
    source: &str,
    is_file: bool,
    overrides: &[String],
    allow_outside: bool,
) -> Result<Scenario, Error> {
    let options = washboard::runner::LoadOptions {
        allow_outside_paths: allow_outside,
    };
    if is_file {
        return washboard::runner::load_with(Path::new(source), overrides, options);
    }
    // Parsed as strictly as a scenario file: duplicate keys are errors naming their path.
    let tree: Value = washboard::json::parse(source).map_err(|e| Error::Scenario {
        file: PathBuf::from(INLINE),
        source: washboard::ScenarioError::new(e.path, format!("not valid JSON: {}", e.message)),
    })?;
    washboard::runner::load_value_with(tree, Path::new(INLINE), overrides, options)
}

/// The final road: sample positions x [m] and elevations u [m].
type RoadArrays = (Vec<f64>, Vec<f64>);

/// The tables a study writes that the Python result holds, as text (from the output folder, or
/// from memory without one): multipass `cascade.csv`, `passes.csv`, `spectrum.csv`; steady state
/// `force.csv`; HB validation `validation.csv`. A study writes some of them.
const TABLES: [&str; 5] = [
    "cascade.csv",
    "passes.csv",
    "spectrum.csv",
    "force.csv",
    "validation.csv",
];

/// What a run returns to Python: the summary, the final road, and the text of each of
/// [`TABLES`] the study wrote.
type RunOutput = (Value, Option<RoadArrays>, Vec<Option<String>>);

/// The final road from the text of `road_final.csv` (`x,u` per line after the header; every
/// float in its shortest round-trip form, so parsing gives the bits); `path` names it in errors.
fn road_of(text: &str, path: &Path) -> Result<RoadArrays, Error> {
    let mut x = Vec::new();
    let mut u = Vec::new();
    for line in text.lines().skip(1).filter(|l| !l.is_empty()) {
        let mut cells = line.split(',').map(str::parse::<f64>);
        match (cells.next(), cells.next()) {
            (Some(Ok(xi)), Some(Ok(ui))) => {
                x.push(xi);
                u.push(ui);
            }
            _ => {
                return Err(Error::RoadLine {
                    path: path.to_path_buf(),
                    line: line.to_string(),
                });
            }
        }
    }
    Ok((x, u))
}

/// The summary, the final road and [`TABLES`] of a run, from a way to read a file's text.
fn run_output(summary: Value, read: impl Fn(&str) -> Option<String>) -> Result<RunOutput, Error> {
    let road = read("road_final.csv")
        .map(|text| road_of(&text, Path::new("road_final.csv")))
        .transpose()?;
    let tables = TABLES.iter().map(|name| read(name)).collect();
    Ok((summary, road, tables))
}

/// Runs the study the CLI's way: writes its files into `out` (with its checkpoint), and
/// returns the summary, the final road when the study makes one and the tables, read back.
fn run_into(scenario: &Scenario, out: &Path) -> Result<RunOutput, Error> {
    let options = washboard::runner::RunOptions {
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    let report = washboard::runner::run(scenario, &options)?;
    let dir = report.out_dir;
    run_output(report.summary, |name| {
        std::fs::read_to_string(dir.join(name)).ok()
    })
}

/// Runs the study in memory ([`washboard::run`]: no folder, no checkpoint): the same summary
/// and files as [`run_into`] writes ([`washboard::runner::render`]), taken from memory;
/// `elapsed_s` includes the plan.
fn run_in_memory(scenario: &Scenario) -> Result<RunOutput, Error> {
    let start = std::time::Instant::now();
    let result = washboard::run(scenario)?;
    let rendered = washboard::runner::render(scenario, &result, start.elapsed().as_secs_f64())?;
    let files = rendered.files;
    run_output(rendered.summary, |name| {
        files
            .iter()
            .find(|f| f.name == name)
            .and_then(|f| String::from_utf8(f.contents.clone()).ok())
    })
}

/// Runs a scenario (GIL released). Returns `(summary JSON text, road x or None, road u or None,
/// output folder or None, [the text of each of TABLES or None], the profile's base wavelength
/// λ [m])`; without `out` the study runs in memory and nothing is written.
#[pyfunction]
#[pyo3(signature = (source, is_file, overrides, out=None, allow_outside_paths=false))]
#[allow(clippy::type_complexity)]
fn run<'py>(
    py: Python<'py>,
    source: &str,
    is_file: bool,
    overrides: Vec<String>,
    out: Option<PathBuf>,
    allow_outside_paths: bool,
) -> PyResult<(
    String,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<Bound<'py, PyArray1<f64>>>,
    Option<PathBuf>,
    Vec<Option<String>>,
    f64,
)> {
    let result = py.detach(|| {
        let scenario = load(source, is_file, &overrides, allow_outside_paths)?;
        let (summary, road, tables) = match &out {
            Some(folder) => run_into(&scenario, folder)?,
            None => run_in_memory(&scenario)?,
        };
        let text = serde_json::to_string(&summary)?;
        Ok::<_, Error>((text, road, tables, scenario.road.profile.wavelength()))
    });
    let (text, road, tables, wavelength) = result.map_err(|e| to_py(py, e))?;
    let (x, u) = match road {
        Some((x, u)) => (
            Some(PyArray1::from_vec(py, x)),
            Some(PyArray1::from_vec(py, u)),
        ),
        None => (None, None),
    };
    Ok((text, x, u, out, tables, wavelength))
}

/// Validates a scenario; returns JSON text `{"study", "name", "groups"}`.
#[pyfunction]
#[pyo3(signature = (source, is_file, overrides, allow_outside_paths=false))]
fn check(
    py: Python<'_>,
    source: &str,
    is_file: bool,
    overrides: Vec<String>,
    allow_outside_paths: bool,
) -> PyResult<String> {
    let scenario =
        load(source, is_file, &overrides, allow_outside_paths).map_err(|e| to_py(py, e))?;
    let info = serde_json::json!({
        "study": scenario.study.kind(),
        "name": scenario.name,
        "groups": washboard::groups::dimensionless_groups(&scenario),
    });
    Ok(info.to_string())
}

/// Reads a sweep: a file path when `is_file`, else JSON text (a relative `base` path resolves
/// against the working folder); `allow_outside` as for [`load`].
fn load_sweep(source: &str, is_file: bool, allow_outside: bool) -> Result<sweep::Sweep, Error> {
    let mut sweep = load_sweep_file(source, is_file)?;
    sweep.load.allow_outside_paths = allow_outside;
    Ok(sweep)
}

/// The sweep `source` holds, with the default [`sweep::LoadOptions`].
fn load_sweep_file(source: &str, is_file: bool) -> Result<sweep::Sweep, Error> {
    if is_file {
        return sweep::spec::load(Path::new(source));
    }
    let file = Path::new("sweep");
    let tree: Value = serde_json::from_str(source).map_err(|e| Error::Scenario {
        file: file.to_path_buf(),
        source: washboard::ScenarioError::new("", format!("not valid JSON: {e}")),
    })?;
    sweep::spec::from_value(tree, file, Path::new(""))
}

fn shard_of(shard: Option<&str>) -> Result<Option<Shard>, Error> {
    shard.map(Shard::parse).transpose()
}

/// Runs a sweep on threads (GIL released), as `washboard sweep` does. Returns JSON text
/// `{"dir", "table", "total", "selected", "skipped", "failed"}`.
#[pyfunction]
#[pyo3(signature = (source, is_file, out=None, jobs=None, shard=None, allow_outside_paths=false))]
fn sweep_run(
    py: Python<'_>,
    source: &str,
    is_file: bool,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    shard: Option<&str>,
    allow_outside_paths: bool,
) -> PyResult<String> {
    py.detach(|| {
        let shard = shard_of(shard)?;
        let plan = sweep::plan(
            load_sweep(source, is_file, allow_outside_paths)?,
            out.as_deref(),
        )?;
        let options = SweepOptions {
            jobs,
            shard,
            progress: ProgressMode::Quiet,
        };
        let report = sweep::run(&plan, &options)?;
        Ok(serde_json::json!({
            "dir": report.dir,
            "table": report.table.as_ref().map(|t| &t.path),
            "warnings": report.table.as_ref().map(|t| t.warnings.clone()).unwrap_or_default(),
            "total": report.total,
            "selected": report.selected,
            "skipped": report.skipped,
            "failed": report.failed,
        })
        .to_string())
    })
    .map_err(|e| to_py(py, e))
}

/// Validates a sweep and writes its `sweep.json` (for the Dask path). Returns JSON text
/// `{"dir" (absolute), "origin", "total", "cases": [{"index", "id", "overrides", "tree"}]}` for the
/// cases of `shard` (all without one).
#[pyfunction]
#[pyo3(signature = (source, is_file, out=None, shard=None, allow_outside_paths=false))]
fn sweep_plan(
    py: Python<'_>,
    source: &str,
    is_file: bool,
    out: Option<PathBuf>,
    shard: Option<&str>,
    allow_outside_paths: bool,
) -> PyResult<String> {
    py.detach(|| {
        let shard = shard_of(shard)?;
        let mut plan = sweep::plan(
            load_sweep(source, is_file, allow_outside_paths)?,
            out.as_deref(),
        )?;
        plan.dir = std::path::absolute(&plan.dir).map_err(|e| Error::io(&plan.dir, e))?;
        let origin = std::path::absolute(&plan.sweep.origin)
            .map_err(|e| Error::io(&plan.sweep.origin, e))?;
        sweep::prepare(&plan)?;
        let base_id = sweep::cases::base_id(&plan.sweep.base);
        let cases: Vec<Value> = plan
            .cases
            .iter()
            .filter(|c| shard.is_none_or(|s| s.contains(c.index)))
            .map(|c| {
                serde_json::json!({
                    "index": c.index, "id": c.id, "overrides": c.overrides, "tree": c.tree,
                    "base_id": base_id,
                })
            })
            .collect();
        Ok(serde_json::json!({
            "dir": plan.dir, "origin": origin, "total": plan.cases.len(), "cases": cases,
        })
        .to_string())
    })
    .map_err(|e| to_py(py, e))
}

/// Runs one case of a planned sweep (a Dask task; GIL released). `case` is one entry of
/// [`sweep_plan`]'s `cases` as JSON text; `allow_outside_paths` as the plan was made. Returns
/// `(status, exit_code, error)`, status `ok`, `skipped` or `failed`.
#[pyfunction]
#[pyo3(signature = (dir, origin, case, allow_outside_paths=false))]
fn sweep_case(
    py: Python<'_>,
    dir: PathBuf,
    origin: PathBuf,
    case: &str,
    allow_outside_paths: bool,
) -> PyResult<(String, Option<i32>, Option<String>)> {
    let bad = |m: String| RunError::new_err(format!("sweep case: {m}"));
    let v: Value = serde_json::from_str(case).map_err(|e| bad(e.to_string()))?;
    let overrides: Vec<(String, Value)> =
        serde_json::from_value(v["overrides"].clone()).map_err(|e| bad(e.to_string()))?;
    let case = Case {
        index: v["index"].as_u64().unwrap_or(0) as usize,
        id: sweep::cases::case_id(v["base_id"].as_str().unwrap_or_default(), &overrides),
        overrides,
        tree: v["tree"].clone(),
    };
    if v["id"].as_str() != Some(case.id.as_str()) {
        return Err(bad(format!(
            "id {} does not match its overrides (expected {})",
            v["id"], case.id
        )));
    }
    let outcome = py.detach(|| {
        let options = sweep::LoadOptions {
            allow_outside_paths,
        };
        sweep::run_case(&dir, &case, &origin, options)
    });
    Ok(match outcome {
        Outcome::Ok => ("ok".into(), None, None),
        Outcome::Skipped => ("skipped".into(), None, None),
        Outcome::Failed(code, line) => ("failed".into(), Some(code), Some(line)),
    })
}

/// `washboard merge DIR`: writes `sweep.csv`/`sweep.svg` from the case folders. Returns
/// `(table path, cases, missing)`.
#[pyfunction]
fn sweep_merge(py: Python<'_>, dir: PathBuf) -> PyResult<(PathBuf, usize, usize)> {
    py.detach(|| sweep::merge(&dir))
        .map(|(table, total)| (table.path, total, table.missing))
        .map_err(|e| to_py(py, e))
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add("RunError", m.py().get_type::<RunError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_case, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_merge, m)?)?;
    Ok(())
}
