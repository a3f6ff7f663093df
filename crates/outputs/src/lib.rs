//! # washboard-outputs
//!
//! Everything a run writes, in one crate: the run folder ([`output`]: the lock, atomic writes,
//! every file name), the multipass checkpoint files ([`checkpoint`]: the campaign hands its
//! state over as data, this crate writes and reads it), each study's files and summary
//! ([`studies`]), the report page `report.html` ([`report`]), the text of `summary.json` in its documented key order ([`summary_json`]) and
//! the CLI's path from a scenario to a written folder ([`runner`]).

pub mod checkpoint;
mod lock;
pub mod output;
pub mod paths;
pub mod report;
pub mod runner;
pub mod studies;
pub mod summary_json;
