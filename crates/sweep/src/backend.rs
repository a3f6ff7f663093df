//! The sweep's only calls into the library's scenario/run API, in one place so that they can be
//! re-pointed when that API changes: validate a case's scenario tree, run it into its folder.

use serde_json::Value;
use std::path::Path;
use washboard_error::Error;
use washboard_outputs::runner::{self, LoadOptions, RunOptions};
use washboard_scenario::Scenario;

/// Validates a case's scenario tree (overrides already applied). `origin` is the base scenario's
/// file: its stem is the default name and its folder resolves relative profile paths, exactly as
/// `washboard run origin --set ...` would; `options` says which files it may name.
pub fn load(tree: Value, origin: &Path, options: LoadOptions) -> Result<Scenario, Error> {
    runner::load_value_with(tree, origin, &[], options)
}

/// Runs a validated case and writes its files (`summary.json` last) into `out`; `resume`
/// continues a multipass case from its checkpoint there. No progress bar: the sweep has its own.
pub fn run(scenario: &Scenario, out: &Path, resume: bool) -> Result<(), Error> {
    let options = RunOptions {
        out: Some(out.to_path_buf()),
        resume,
        ..Default::default()
    };
    runner::run(scenario, &options).map(|_| ())
}
