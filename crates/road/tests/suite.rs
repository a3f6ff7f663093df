//! Every integration test of this crate in one binary (one link instead of one per file).
//! Each file below is a module of its own; the root's `tests/suite.rs` checks that none is left
//! out (`autotests = false`).

mod crg;
mod deformation;
mod deposition;
mod envelope;
mod hardening;
mod import;
mod io;
mod iri;
mod iso8608;
mod patch;
mod relaxation;
mod slope;
mod spline;
mod transport;
