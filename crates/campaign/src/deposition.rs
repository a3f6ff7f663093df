//! What a campaign reports about how the loads deformed the road: the load basis, the decay,
//! the pass scaling with its error estimate, the clamped negative total loads, and the mean
//! settlement beside its momentum prediction.
//!
//! **Mean settlement from momentum** (linear law). Over a periodic lap the wheel force's mean is
//! the static load (the body returns to its state, so `∫ F dt = 0` for the dynamic force). With
//! point contact the window of sample i is cell i, the windows tile the lap and the window means
//! telescope: `Σ_i load_i = (1/Δt)·∫_lap F dt = 0` exactly (to round-off), for each wheel.
//! Hence per represented pass of weight 1:
//! - dynamic load: `Σ_i Δu_i = p Σ_i load_i = 0`: the mean does not move;
//! - total load: `Σ_i Δu_i = −p Σ_i (Σ_w S_w − load_i) = −p·n·Σ_w S_w`, a mean settlement of
//!   `p·Σ_w S_w` per pass (the whole weight for a half car, `m g` for a quarter car),
//!   independent of speed, spacing and road (while no negative total load is clamped).
//!
//! Over the run the passes' weights add up, so the prediction is `p·Σ_w S_w·Σ_k w_k` with
//! `Σ_k w_k = Σ_{n ≤ K·M} n^(b−1)` (dynamic: 0). A contact patch makes the windows overlap: their
//! sum is then the lap's integral only up to the aliasing of the force at the sample rate, so
//! the prediction holds closely but not to round-off.

use super::PassRecord;
use super::metrics::PassMetrics;
use washboard_plan::scaling::ScalingError;
use washboard_plan::{MultipassPlan, TheoryError};
use washboard_road::{DeformationLaw, LoadBasis};

/// How the loads deformed the road, for the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct DepositionReport {
    /// Which force the law read.
    pub load: LoadBasis,
    /// Decay exponent b (1: none).
    pub decay: f64,
    /// Represented passes per simulated passage M.
    pub passes_per_vehicle: usize,
    /// Represented passes of the passages driven, K·M.
    pub represented_passes: usize,
    /// The static loads of every wheel, summed, Σ S_w [N].
    pub static_load: f64,
    /// The weights of the passages driven, summed: `Σ_{n ≤ K·M} n^(b−1)` [-].
    pub total_weight: f64,
    /// Mean settlement of the final road since the initial one [m] (positive down).
    pub settlement: f64,
    /// The momentum prediction of `settlement` for the linear law [m] (`None` for the power
    /// law, whose mean settlement depends on the load's distribution).
    pub predicted_settlement: Option<f64>,
    /// Samples whose negative total load was set to zero, over all passages.
    pub clamped_samples: usize,
    /// Passages that clamped at least one sample.
    pub clamped_passes: usize,
    /// The pass-scaling error estimate (M > 1), or why there is none.
    pub scaling: Option<Result<ScalingError, TheoryError>>,
}

/// The report of a campaign's passages.
pub fn report(
    plan: &MultipassPlan,
    passes: &[PassRecord],
    metrics: &[PassMetrics],
) -> DepositionReport {
    let d = &plan.deposition;
    let steps = passes.len();
    let total_weight =
        washboard_road::deposition::decay_weight(1, steps * plan.passes_per_vehicle, d.decay);
    let predicted_settlement = match (d.law, d.basis) {
        (DeformationLaw::Linear { .. }, LoadBasis::Dynamic) => Some(0.0),
        (DeformationLaw::Linear { p }, LoadBasis::Total) => Some(p * d.static_load * total_weight),
        (DeformationLaw::Power { .. }, _) => None,
    };
    DepositionReport {
        load: d.basis,
        decay: d.decay,
        passes_per_vehicle: plan.passes_per_vehicle,
        represented_passes: steps * plan.passes_per_vehicle,
        static_load: d.static_load,
        total_weight,
        settlement: metrics.last().map_or(0.0, |m| m.road.settlement),
        predicted_settlement,
        clamped_samples: passes.iter().map(|p| p.clamped_loads).sum(),
        clamped_passes: passes.iter().filter(|p| p.clamped_loads > 0).count(),
        scaling: plan.scaling.clone(),
    }
}

/// The warning for passages whose negative total loads were set to zero, if any.
pub fn clamped_warning(passes: &[PassRecord], samples: usize) -> Option<String> {
    let clamped: Vec<&PassRecord> = passes.iter().filter(|p| p.clamped_loads > 0).collect();
    let worst = clamped.iter().max_by_key(|p| p.clamped_loads)?;
    let list: Vec<usize> = clamped.iter().take(10).map(|p| p.vehicle).collect();
    Some(format!(
        "deformation.load = \"total\": {} of {} passages had a negative total load (a glued wheel pulling the road up) at some samples, set to zero there (no settlement); vehicles {list:?}{}; at most {} of {samples} samples (vehicle {})",
        clamped.len(),
        passes.len(),
        if clamped.len() > 10 { ", ..." } else { "" },
        worst.clamped_loads,
        worst.vehicle
    ))
}
