//! Every integration test of this crate in one binary (one link instead of one per file).
//! Each file below is a module of its own; the root's `tests/suite.rs` checks that none is left
//! out (`autotests = false`).

mod hb_cascade;
mod hb_hb1;
mod hb_mhb;
mod hb_mhb_time_domain;
mod hb_sweep;
mod linear_response;
