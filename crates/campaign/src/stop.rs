//! The stop conditions of a campaign (`study.stop`, see [`washboard_scenario::stop`]) and the
//! warning for a run without them whose road grows by 10⁶: pure functions of the state, so a
//! resumed run stops where an uninterrupted one does.

use super::CampaignState;
use washboard_scenario::stop::StopSpec;

/// The base amplitude ratio at which a run without `study.stop` warns once.
pub const GROWTH_WARNING_RATIO: f64 = 1e6;

/// Why and when a campaign stopped before its last vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stopped {
    /// The vehicle whose pass crossed the condition (1-based).
    pub vehicle: usize,
    /// The condition's field name in `study.stop`.
    pub condition: &'static str,
    /// Its threshold.
    pub threshold: f64,
    /// The value that crossed it.
    pub value: f64,
}

/// The base harmonic's amplitude after vehicle `k` over its initial one.
pub fn amplitude_ratio(state: &CampaignState, k: usize) -> f64 {
    let rows = state.tracker.rows();
    rows[k][0].amplitude / rows[0][0].amplitude
}

/// The first condition of `stop` that the last passage of `state` crosses (in the order
/// amplitude_ratio, iri, lift_off_fraction), or `None` (also before any passage).
pub fn crossed(stop: &StopSpec, state: &CampaignState) -> Option<Stopped> {
    let k = state.passes.len();
    let metrics = state.metrics.get(k.checked_sub(1)?)?;
    let hit = |condition, threshold: f64, value: f64, crosses: bool| {
        crosses.then_some(Stopped {
            vehicle: k,
            condition,
            threshold,
            value,
        })
    };
    let ratio = amplitude_ratio(state, k);
    stop.amplitude_ratio
        .and_then(|r| {
            let crosses = if r > 1.0 { ratio >= r } else { ratio <= r };
            hit("amplitude_ratio", r, ratio, crosses)
        })
        .or_else(|| {
            stop.iri
                .and_then(|x| hit("iri", x, metrics.road.iri, metrics.road.iri >= x))
        })
        .or_else(|| {
            stop.lift_off_fraction.and_then(|f| {
                let value = metrics.contact.lift_off_fraction;
                hit("lift_off_fraction", f, value, value >= f)
            })
        })
}

/// The first vehicle after which the base amplitude ratio reached [`GROWTH_WARNING_RATIO`].
pub fn first_large_growth(state: &CampaignState) -> Option<usize> {
    (1..=state.passes.len()).find(|&k| amplitude_ratio(state, k) >= GROWTH_WARNING_RATIO)
}

/// The warning of a run without `study.stop` whose road grew by 10⁶ at `vehicle`.
pub fn growth_warning(vehicle: usize, ratio: f64) -> String {
    format!(
        "vehicle {vehicle}: the base amplitude has grown by {ratio:.3e} (≥ 1e6) and no study.stop is set: the road is far outside any linear law's validity; set study.stop (e.g. {{\"amplitude_ratio\": 100}}) to end the run there"
    )
}
