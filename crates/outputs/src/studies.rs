//! The studies a scenario can run: [`compute`] runs a [`Plan`] in memory into a typed
//! [`StudyResult`]; [`StudyResult::outputs`] turns it into the summary fields and files, which
//! [`crate::runner`] completes with the common fields and writes. Each study file is the adapter
//! of one study (its result's outputs).

use crate::checkpoint::{self, CheckpointObserver};
use crate::output::OutputFile;
use serde_json::{Map, Value};
use std::path::PathBuf;
use washboard_campaign::{Campaign, MultipassResult, Observer, Observers, ProgressObserver};
use washboard_error::Error;
use washboard_plan::{Plan, StudyPlan};
use washboard_scenario::Scenario;

pub mod amplification;
pub mod hb_validation;
pub mod map;
pub mod multipass;
pub mod multipass_cascade;
pub mod multipass_metrics;
pub mod multipass_panels;
pub mod multipass_results;
pub mod multipass_traffic;
pub mod road_crg;
pub mod stability;
pub mod steady_state;

/// What a study produces: the study-specific fields of `summary.json` and the other files.
#[derive(Debug, Clone, Default)]
pub struct StudyOutput {
    /// Study-specific summary fields (the runner adds `study`, `name`, `groups`, `elapsed_s`).
    pub summary: Map<String, Value>,
    /// Tables and plots written beside `summary.json`.
    pub files: Vec<OutputFile>,
    /// Warnings to print on stderr (they also belong in `summary`).
    pub warnings: Vec<String>,
}

/// Where and how a study runs.
#[derive(Debug, Clone)]
pub struct RunContext {
    /// The output folder (exists when the study runs); long studies checkpoint here.
    pub out_dir: PathBuf,
    /// Continue from a checkpoint in `out_dir` (multipass).
    pub resume: bool,
    /// Show a progress bar (only on a terminal).
    pub progress: bool,
}

/// The typed result of a study, one variant per study.
#[derive(Debug, Clone)]
pub enum StudyResult {
    /// `amplification`.
    Amplification(amplification::AmplificationResult),
    /// `map`.
    Map(map::MapResult),
    /// `steady_state`.
    SteadyState(Box<steady_state::SteadyStateResult>),
    /// `hb_validation`.
    HbValidation(hb_validation::ValidationGrid),
    /// `multipass`.
    Multipass(Box<MultipassResult>),
    /// `stability`.
    Stability(Box<washboard_compute::stability::StabilityResult>),
}

impl StudyResult {
    /// The study's summary fields and files (`scenario` names the plots).
    pub fn outputs(&self, scenario: &Scenario) -> Result<StudyOutput, Error> {
        match self {
            StudyResult::Amplification(r) => Ok(amplification::outputs(r)),
            StudyResult::Map(r) => map::result_outputs(r, scenario),
            StudyResult::SteadyState(r) => steady_state::outputs(r, &scenario.name),
            StudyResult::HbValidation(g) => hb_validation::outputs(g, &scenario.name),
            StudyResult::Multipass(r) => multipass::outputs(r, scenario),
            StudyResult::Stability(r) => stability::outputs(r, &scenario.name),
        }
    }
}

/// A few lines for the end of a run (stderr) from its summary: the study's headline answer,
/// why it stopped and the count of warnings; `None` for a study without a `results` block.
pub fn console_lines(summary: &Value) -> Option<Vec<String>> {
    match summary.get("study")?.as_str()? {
        "multipass" => multipass_results::console_lines(summary),
        "stability" => stability::console_lines(summary),
        _ => None,
    }
}

/// How a study is computed: the progress bar, and for `multipass` the checkpoint folder.
#[derive(Debug, Clone, Default)]
pub struct Compute {
    /// Show a progress bar (only on a terminal).
    pub progress: bool,
    /// Write checkpoints of a multipass campaign into this folder (opt-in; the CLI always does).
    pub checkpoint_dir: Option<PathBuf>,
    /// Continue from the checkpoint in `checkpoint_dir` (an error when there is none).
    pub resume: bool,
}

/// A study that failed: the error, and for a multipass run the result of the vehicles done
/// before it (its `failure` set), which the CLI writes beside the error.
#[derive(Debug)]
pub struct Failure {
    /// Why the study failed.
    pub error: Error,
    /// What it computed before the failure, where anything was.
    pub partial: Option<StudyResult>,
}

impl From<Error> for Box<Failure> {
    fn from(error: Error) -> Self {
        Box::new(Failure {
            error,
            partial: None,
        })
    }
}

/// Computes the plan's study in memory.
pub fn compute(plan: &Plan, how: &Compute) -> Result<StudyResult, Error> {
    compute_keeping(plan, how).map_err(|f| f.error)
}

/// [`compute`], keeping what a failed multipass run computed before its error.
pub fn compute_keeping(plan: &Plan, how: &Compute) -> Result<StudyResult, Box<Failure>> {
    let s = &plan.scenario;
    Ok(match &plan.study {
        StudyPlan::Amplification { linear, passage } => {
            StudyResult::Amplification(amplification::compute(linear, passage)?)
        }
        StudyPlan::Map { passage } => StudyResult::Map(map::compute_result(&s.study, passage)?),
        StudyPlan::SteadyState { car, road } => {
            StudyResult::SteadyState(Box::new(washboard_compute::steady::compute(s, car, road)?))
        }
        StudyPlan::HbValidation { car, road } => {
            StudyResult::HbValidation(hb_validation::compute_study(s, *car, *road, how.progress)?)
        }
        StudyPlan::Stability(st) => StudyResult::Stability(Box::new(
            washboard_compute::stability::compute(st, washboard_compute::Execution::Parallel),
        )),
        StudyPlan::Multipass(m) => {
            let campaign = match (&how.checkpoint_dir, how.resume) {
                (Some(dir), true) => Campaign::from_state(m, checkpoint::load(dir, m)?)?,
                (None, true) => {
                    return Err(Error::Needs {
                        what: "resume".into(),
                        needs: "a checkpoint folder",
                    }
                    .into());
                }
                (_, false) => Campaign::new(m)?,
            };
            let mut progress = ProgressObserver::new(&s.name, how.progress);
            let mut checkpoints = how
                .checkpoint_dir
                .as_ref()
                .map(|dir| CheckpointObserver::new(dir, m));
            // The library computes silently; the CLI (a checkpoint folder) shows the bar and
            // prints warnings as they happen.
            let mut list: Vec<&mut dyn Observer> = Vec::new();
            if how.progress || how.checkpoint_dir.is_some() {
                list.push(&mut progress);
            }
            if let Some(c) = checkpoints.as_mut() {
                list.push(c);
            }
            match campaign.finish_keeping(&mut Observers(list)) {
                Ok(result) => StudyResult::Multipass(Box::new(result)),
                Err(failed) => {
                    return Err(Box::new(Failure {
                        error: failed.error,
                        partial: failed.partial.map(StudyResult::Multipass),
                    }));
                }
            }
        }
    })
}

/// Runs the scenario's study the CLI's way (plan, compute with checkpoints in `ctx.out_dir`,
/// outputs).
pub fn run(scenario: &Scenario, ctx: &RunContext) -> Result<StudyOutput, Error> {
    let plan = Plan::new(scenario)?;
    let how = Compute {
        progress: ctx.progress,
        checkpoint_dir: Some(ctx.out_dir.clone()),
        resume: ctx.resume && matches!(plan.study, StudyPlan::Multipass(_)),
    };
    compute(&plan, &how)?.outputs(scenario)
}
