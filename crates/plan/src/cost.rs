//! A study's cost estimated from its plan, and the documented limits above which a run is
//! refused unless forced (`--force`).
//!
//! The proxies and what they bound (measured on the development machine):
//! - `map`: grid points `x.n · y.n`; a point keeps ~210 bytes through the outputs (a 4001 × 4001
//!   map took 3.4 GB), so the limit of 2 000 000 points is ~0.4 GB;
//! - `hb_validation`: grid points × (`harmonics` + `mhb_harmonics`), each point one time-domain
//!   steady state and one Newton solve of the multi-harmonic balance (milliseconds each): the
//!   limit of 1 000 000 is minutes on two cores;
//! - `multipass`: ring samples (memory: at most [`RING_BYTES_PER_SAMPLE`] = 950 bytes a sample
//!   held at once by the plan, the campaign and the output files — 686 measured by
//!   `tests/memory_limits.rs` on a wheel that stays on the road, of which the exact path's road
//!   table of each steady search takes 88, and 864 on one that flies, whose exact flight mode
//!   holds its lap's loads and probes too; limit 2²¹ = 2 097 152 samples, ~2.0 GB) and ring
//!   samples × sub-steps per sample × vehicles
//!   (time: the fig7 study runs 2·10⁵ in ~0.1 s on the exact path, the general path ~20 times
//!   slower; limit 10⁹). The exact path's sub-steps per sample exceed 1 only where it splits a
//!   half knot interval that is long against the car's periods (very low speed or very long
//!   waves); the field named is then `speed`. With a `deformation.decay`, vehicles ×
//!   `passes_per_vehicle` (the decay factors summed one by one; limit 10⁹).
//! - `stability`: speeds × wavelengths × classes, each one passage gain (well under a
//!   microsecond; the grid keeps 8 bytes a point and ~40 in `stability.csv`): limit 2·10⁷,
//!   seconds and 0.8 GB of CSV at most.

use washboard_error::ScenarioError;

/// Most grid points of a `map`.
pub const MAP_POINTS_MAX: u64 = 2_000_000;
/// Most grid points × harmonics of an `hb_validation`.
pub const VALIDATION_WORK_MAX: u64 = 1_000_000;
/// Most ring samples of a `multipass`.
pub const RING_SAMPLES_MAX: u64 = 1 << 21;
/// Peak bytes a multipass run holds per ring sample: the plan, the campaign's state and
/// buffers (the exact path's road table of 11 numbers a knot included, and where the wheel
/// flies the exact flight mode's lap) and the output files in memory (686 measured by
/// `tests/memory_limits.rs` on the road, 864 in flight; the test fails above this figure).
pub const RING_BYTES_PER_SAMPLE: u64 = 950;
/// Peak bytes a multipass run holds per snapshot sample: the snapshot itself (8), its columns
/// of `roads.csv` and its OpenCRG file in memory (97 measured by `tests/memory_limits.rs`,
/// which fails above this figure).
pub const SNAPSHOT_BYTES_PER_SAMPLE: u64 = 110;
/// Most ring samples × sub-steps per sample × vehicles of a `multipass`.
pub const PASS_WORK_MAX: u64 = 1_000_000_000;
/// Most pieces per half knot interval of the exact path's event search: each lap then costs
/// that many times a normal one (1 at ordinary speeds and sampling).
pub const EXACT_PIECES_MAX: u64 = 10_000;
/// Most represented passes (`study.vehicles` × `study.passes_per_vehicle`) whose decay factors
/// `n^(b−1)` are summed one by one (one `powf` each, ~20 ns: 10⁹ is ~20 s); without a decay
/// the weights are M and cost nothing.
pub const DECAY_TERMS_MAX: u64 = 1_000_000_000;
/// Largest number of road samples kept as snapshots (`study.snapshot_every`): at most
/// [`SNAPSHOT_BYTES_PER_SAMPLE`] = 110 bytes each held at once (the samples, their `roads.csv`
/// columns and OpenCRG files), so 2·10⁷ is ~2.2 GB at the limit, about 1 GB of it written.
pub const SNAPSHOT_SAMPLES_MAX: u64 = 20_000_000;

/// Most speeds × wavelengths × classes of a `stability` study.
pub const STABILITY_POINTS_MAX: u64 = 20_000_000;

/// One cost proxy of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct CostItem {
    /// The scenario field that sets it (the one to lower).
    pub field: &'static str,
    /// What is counted.
    pub what: &'static str,
    /// The estimate.
    pub estimate: u64,
    /// The documented limit.
    pub limit: u64,
}

/// The cost estimate of a plan: every proxy with its limit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Cost {
    /// The proxies of this study.
    pub items: Vec<CostItem>,
}

impl Cost {
    /// Adds a proxy (`estimate` saturating at `u64::MAX`).
    pub fn push(&mut self, field: &'static str, what: &'static str, estimate: u128, limit: u64) {
        self.items.push(CostItem {
            field,
            what,
            estimate: u64::try_from(estimate).unwrap_or(u64::MAX),
            limit,
        });
    }

    /// The first proxy above its limit as an error naming its field and the estimate.
    pub fn check(&self) -> Result<(), ScenarioError> {
        match self.items.iter().find(|c| c.estimate > c.limit) {
            Some(c) => Err(ScenarioError::new(
                c.field,
                format!(
                    "the study needs {} {}, above the limit of {} (an estimate of its memory and time); lower it, or pass --force to run anyway",
                    c.estimate, c.what, c.limit
                ),
            )),
            None => Ok(()),
        }
    }
}
