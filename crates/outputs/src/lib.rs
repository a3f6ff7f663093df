//! # washboard-outputs
//!
//! Everything a run writes, in one crate: the run folder ([`output`]: the lock, atomic writes,
//! every file name), the multipass checkpoint files ([`checkpoint`]: the campaign hands its
//! state over as data, this crate writes and reads it), each study's files and summary
//! ([`studies`]) and the CLI's path from a scenario to a written folder ([`runner`]).

pub mod checkpoint;
pub mod output;
pub mod paths;
pub mod runner;
pub mod studies;
