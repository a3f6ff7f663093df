//! What the studies compute, apart from how they write it: the linear passage quantities
//! ([`linear`]), the quarter car's steady state three ways ([`steady`]) and the harmonic-balance
//! validation grid ([`validation`]). The multipass computation is the campaign
//! (the `washboard-campaign` crate).

pub use washboard_plan::linear;
pub mod map;
pub mod stability;
pub mod steady;
pub mod validation;

/// How the rows are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Execution {
    /// One thread.
    Serial,
    /// Rows in parallel on the current rayon pool (same result, bit for bit).
    Parallel,
}
