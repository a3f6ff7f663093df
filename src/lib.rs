//! # washboard
//!
//! A simulator of vehicle–road interaction in which every passing vehicle leaves a permanent
//! imprint (Vogt, Hetzler & Seemann, PAMM 11, 2011). The walk of a run, top-down:
//! [`scenario`] (the validated input) → [`plan`] (everything resolved and checked once,
//! [`Plan::new`]) → [`compute`] / [`campaign`] (the work, in memory: [`run`] returns a typed
//! [`StudyResult`]) → [`studies`] (each study's outputs) → [`runner`] (the CLI's path: compute,
//! then write). The physics lives in the member crates, re-exported here: [`integrator`],
//! [`road`], [`vehicle`], [`passage`] (one vehicle's steady lap), [`spectrum`], [`harmonic`].

pub use washboard_campaign as campaign;
pub use washboard_campaign::progress;
pub use washboard_compute as compute;
pub use washboard_error as error;
pub use washboard_outputs::{output, report, runner, studies, summary_json};
pub use washboard_plan as plan;
pub use washboard_plot as plot;
pub use washboard_scenario as scenario;
pub use washboard_scenario::{groups, ignored, json, limits};
pub use washboard_sweep as sweep;

pub use error::{Error, ScenarioError};
pub use scenario::Scenario;
pub use serde_json;
pub use washboard_harmonic as harmonic;
pub use washboard_integrator as integrator;
pub use washboard_passage as passage;
pub use washboard_road as road;
pub use washboard_spectrum as spectrum;
pub use washboard_vehicle as vehicle;

pub use plan::Plan;
pub use studies::StudyResult;

/// Runs a validated scenario's study in memory (plan, then compute; no files, no checkpoints,
/// nothing printed) and returns its typed result. [`runner::write`] writes it as the CLI does.
///
/// # Errors
/// Bad input the plan rejects ([`Error::Invalid`], [`Error::Scenario`]: exit code 2), or a run
/// that fails (exit code 1).
pub fn run(scenario: &Scenario) -> Result<StudyResult, Error> {
    let plan = Plan::new(scenario)?;
    studies::compute(&plan, &studies::Compute::default())
}

/// The README's Rust example, compiled and run as a doctest so it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
