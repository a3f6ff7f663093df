//! The studies a scenario can run (SCENARIOS.md): each takes a validated [`Scenario`] and
//! returns its summary fields and files; [`crate::runner`] adds the common fields and writes
//! them.

use crate::error::Error;
use crate::output::OutputFile;
use crate::scenario::{Scenario, StudySpec};
use serde_json::{Map, Value};
use std::path::PathBuf;

pub mod amplification;
pub mod hb_validation;
pub mod map;
pub mod multipass;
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

/// Runs the scenario's study.
pub fn run(scenario: &Scenario, ctx: &RunContext) -> Result<StudyOutput, Error> {
    match scenario.study {
        StudySpec::Amplification => amplification::run(scenario, ctx),
        StudySpec::Map { .. } => map::run(scenario, ctx),
        StudySpec::Multipass { .. } => multipass::run(scenario, ctx),
        StudySpec::SteadyState { .. } => steady_state::run(scenario, ctx),
        StudySpec::HbValidation { .. } => hb_validation::run(scenario, ctx),
    }
}
