//! Every integration test of this crate in one binary (one link instead of one per file).
//! Each file below is a module of its own; the root's `tests/suite.rs` checks that none is left
//! out (`autotests = false`).

mod auto_rates;
mod exact_flight;
mod exact_wheeled;
mod passage;
mod transient;
mod wheeled;
